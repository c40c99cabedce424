//! Exploration of the thesis rig's chapter-4 calibration in the frequency domain (the model's
//! levitated receptance, the controller AMBs linearised): the levitated 1× orbits at the
//! bearings (§6.3) and the thesis' AMB-force method (4.3)/(4.4) on the sensor orbits (§4.4),
//! with the AMBs' own equivalent K = ki·kp − ks, C = ki·kd, fitted over 1 000 r/min to FITMAX.
//! Without `fit`: the table for the rig (with `--set`-style overrides). With `fit FITMAX_RPM`: a
//! Nelder–Mead fit of kp, kd (and their amb2/amb1 ratios, start KPR, KDR, bounded to 0.5–2),
//! the unbalance magnitudes and plane 2's phase (start KP, KD, PH from the environment) to
//! O1 and O2 (docs/validation.md#calibration-against-chapter-4). A fast first look: the
//! calibration itself is `bbsim calibrate examples/calibration/thesis_ch4.toml`, on the
//! simulated procedures in the time domain, where the force law's nonlinearity and the
//! contact matter.
//!
//! ```text
//! cargo run --release -p bbsim-core --example rig_levitated -- [fit FITMAX_RPM] [KEY=VALUE ...]
//! ```
use bbsim_core::identify::unbalance::{levitated_receptance, ModelPlane};
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::model::amb::AmbModel;
use bbsim_core::model::Model;
use faer::c64;

const RPM: f64 = std::f64::consts::TAU / 60.0;

struct Obs {
    /// (4.4) fits of plane 1 and 2, g·mm
    u_est: [f64; 2],
    /// phase of sensor 2's orbit minus sensor 1's at 1 000 r/min, deg
    dphase: f64,
    /// bb1's orbit at 6 000 r/min, µm
    bb1_6000: f64,
    /// first speed ≥ 3 000 r/min at which bb1's orbit reaches 290 µm
    touch1: Option<f64>,
    /// largest bb2 orbit up to 7 000 r/min, µm
    max2: f64,
    max1: f64,
    /// bb1's orbit at 5 700 and 7 000 r/min, µm
    bb1_5700: f64,
    bb1_7000: f64,
}

fn observe(model: &Model, fit_max: f64, print: bool) -> Option<Obs> {
    let node = |s: &str| model.station(s).unwrap().node;
    let u: Vec<c64> = model.unbalance.iter().map(|u| c64::from_polar(u.magnitude, u.phase)).collect();
    let un: Vec<usize> = model.unbalance.iter().map(|u| u.node).collect();
    let probe = ["bb1", "bb2", "sensor1", "sensor2"];
    let (k, c) = match &model.ambs[0].model {
        AmbModel::Controller(p) => (p.effective_stiffness(), p.effective_damping()),
        AmbModel::Linear { stiffness, damping } => (*stiffness, *damping),
    };
    if print {
        println!("method K {k:.4e} N/m, C {c:.4e} N*s/m");
        println!("rpm    |bb1|um |bb2|um  |s1|um |s2|um   U1est  U2est g.mm  dphase deg");
    }
    let (mut o, mut rows) = (
        Obs {
            u_est: [0.0; 2],
            dphase: 0.0,
            bb1_6000: 0.0,
            touch1: None,
            max2: 0.0,
            max1: 0.0,
            bb1_5700: 0.0,
            bb1_7000: 0.0,
        },
        vec![],
    );
    for rpm in (500..=7000).step_by(100).filter(|r| r % 250 == 0 || *r >= 5000 || print) {
        let rpm = rpm as f64;
        let w = -rpm * RPM;
        let mut orb = [c64::new(0.0, 0.0); 4];
        // planes (unbalance node, probe): H[s][p] for p < 2 is the orbit at probe s per unit
        // unbalance at plane p
        let planes: Vec<ModelPlane> =
            (0..4).map(|s| ModelPlane { unbalance_node: un[s % 2], sensor_node: node(probe[s]) }).collect();
        let h = levitated_receptance(model, &planes, w).ok()?;
        for s in 0..4 {
            orb[s] = h[s * 4] * u[0] + h[s * 4 + 1] * u[1];
        }
        let z = c64::new(k, w * c);
        let (f1, f2) = ((z * orb[2]).norm(), (z * orb[3]).norm());
        let dph = (orb[3] / orb[2]).arg().to_degrees();
        if print && (rpm as i64) % 250 == 0 {
            println!(
                "{rpm:5} {:7.1} {:7.1} {:7.1} {:7.1} {:7.1} {:7.1} {:8.2}",
                orb[0].norm() * 1e6,
                orb[1].norm() * 1e6,
                orb[2].norm() * 1e6,
                orb[3].norm() * 1e6,
                f1 / (w * w) * 1e6,
                f2 / (w * w) * 1e6,
                dph
            );
        }
        if rpm == 1000.0 {
            o.dphase = dph;
        }
        if rpm == 6000.0 {
            o.bb1_6000 = orb[0].norm() * 1e6;
        }
        if rpm == 5700.0 {
            o.bb1_5700 = orb[0].norm() * 1e6;
        }
        if rpm == 7000.0 {
            o.bb1_7000 = orb[0].norm() * 1e6;
        }
        if rpm >= 3000.0 && orb[0].norm() >= 290e-6 && o.touch1.is_none() {
            o.touch1 = Some(rpm);
        }
        o.max1 = o.max1.max(orb[0].norm() * 1e6);
        o.max2 = o.max2.max(orb[1].norm() * 1e6);
        if (1000.0..=fit_max).contains(&rpm) && (rpm as i64) % 500 == 0 {
            rows.push((w * w, f1, f2));
        }
    }
    let fit = |f: &dyn Fn(&(f64, f64, f64)) -> f64| {
        let num: f64 = rows.iter().map(|r| r.0 * f(r)).sum();
        let den: f64 = rows.iter().map(|r| r.0 * r.0).sum();
        num / den * 1e6
    };
    o.u_est = [fit(&|r| r.1), fit(&|r| r.2)];
    Some(o)
}

fn report(tag: &str, o: &Obs) {
    println!(
        "{tag} | bb1 5700 {:.0} 7000 {:.0} | U1 {:.1} U2 {:.1} g.mm, dphase(1000) {:.2} deg | bb1 at 6000 {:.0} um, touches at {:?} rpm, max bb1 {:.0}, max bb2 {:.0} um",
        o.bb1_5700, o.bb1_7000, o.u_est[0], o.u_est[1], o.dphase, o.bb1_6000, o.touch1, o.max1, o.max2
    );
}

/// Nelder–Mead on f over x (n dims), simplex of size `step`.
fn nelder_mead(f: &dyn Fn(&[f64]) -> f64, x0: &[f64], step: &[f64], iters: usize) -> Vec<f64> {
    let n = x0.len();
    let mut s: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step[i];
        s.push(x);
    }
    let mut fs: Vec<f64> = s.iter().map(|x| f(x)).collect();
    for _ in 0..iters {
        let mut idx: Vec<usize> = (0..=n).collect();
        idx.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]));
        s = idx.iter().map(|&i| s[i].clone()).collect();
        fs = idx.iter().map(|&i| fs[i]).collect();
        let cen: Vec<f64> = (0..n).map(|j| s[..n].iter().map(|x| x[j]).sum::<f64>() / n as f64).collect();
        let pt = |t: f64| -> Vec<f64> { (0..n).map(|j| cen[j] + t * (s[n][j] - cen[j])).collect() };
        let xr = pt(-1.0);
        let fr = f(&xr);
        if fr < fs[0] {
            let xe = pt(-2.0);
            let fe = f(&xe);
            if fe < fr {
                s[n] = xe;
                fs[n] = fe
            } else {
                s[n] = xr;
                fs[n] = fr
            }
        } else if fr < fs[n - 1] {
            s[n] = xr;
            fs[n] = fr;
        } else {
            let xc = pt(0.5);
            let fc = f(&xc);
            if fc < fs[n] {
                s[n] = xc;
                fs[n] = fc;
            } else {
                for i in 1..=n {
                    s[i] = (0..n).map(|j| s[0][j] + 0.5 * (s[i][j] - s[0][j])).collect();
                    fs[i] = f(&s[i]);
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap();
    s[best].clone()
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let fit_max = if args.first().map(|a| a == "fit").unwrap_or(false) {
        args.remove(0);
        Some(args.remove(0).parse::<f64>().unwrap())
    } else {
        None
    };
    let base = apply_overrides(bbsim_core::THESIS_RIG_TOML, &args).expect("overrides");
    let make = |x: &[f64]| -> Option<Model> {
        let sets = vec![
            format!("ambs[0].kp={}", x[0].exp()),
            format!("ambs[1].kp={}", x[0].exp() * x[5].exp()),
            format!("ambs[0].kd={}", x[1].exp()),
            format!("ambs[1].kd={}", x[1].exp() * x[6].exp()),
            format!("unbalance[0].magnitude=\"{} g*mm\"", x[2].exp()),
            format!("unbalance[1].magnitude=\"{} g*mm\"", x[3].exp()),
            format!("unbalance[1].phase=\"{} deg\"", x[4]),
        ];
        parse_model(&apply_overrides(&base, &sets).ok()?, "rig").ok()
    };
    let Some(fm) = fit_max else {
        let model = parse_model(&base, "rig").expect("model");
        let o = observe(&model, 6000.0, true).unwrap();
        report(&args.join(" "), &o);
        return;
    };
    let cost = |x: &[f64]| -> f64 {
        let Some(m) = make(x) else { return 1e9 };
        let Some(o) = observe(&m, fm, false) else { return 1e9 };
        let bound = |v: f64, lo: f64, hi: f64| ((lo - v).max(0.0) + (v - hi).max(0.0)) * 20.0;
        let r = [
            bound(x[5], 0.5f64.ln(), 2f64.ln()),
            bound(x[6], 0.5f64.ln(), 2f64.ln()),
            bound(x[1], 0.5f64.ln(), 20f64.ln()),
            (o.u_est[0] - 163.0) / 5.0,
            (o.u_est[1] - 128.0) / 5.0,
            (o.dphase.abs() - 29.71) / 1.0,
            ((290.0 - o.bb1_6000) / 15.0).max(0.0),
            ((290.0 - o.bb1_7000) / 15.0).max(0.0),
            ((o.bb1_5700 - 290.0) / 15.0).max(0.0),
            ((o.max2 - 240.0) / 10.0).max(0.0),
        ];
        r.iter().map(|r| r * r).sum()
    };
    let x0 = [
        std::env::var("KP").map(|v| v.parse::<f64>().unwrap()).unwrap_or(16000.0).ln(),
        std::env::var("KD").map(|v| v.parse::<f64>().unwrap()).unwrap_or(3.0).ln(),
        163f64.ln(),
        128f64.ln(),
        std::env::var("PH").map(|v| v.parse::<f64>().unwrap()).unwrap_or(-29.71),
        std::env::var("KPR").map(|v| v.parse::<f64>().unwrap()).unwrap_or(1.0).ln(),
        std::env::var("KDR").map(|v| v.parse::<f64>().unwrap()).unwrap_or(1.0).ln(),
    ];
    let mut x = x0.to_vec();
    for _ in 0..4 {
        x = nelder_mead(&cost, &x, &[0.2, 0.2, 0.2, 0.2, 5.0, 0.2, 0.2], 300);
    }
    println!("amb2/amb1: kp x{:.3} kd x{:.3}", x[5].exp(), x[6].exp());
    println!(
        "fit to {fm} rpm: kp {:.1} kd {:.3} U1 {:.1} U2 {:.1} g.mm phase {:.2} deg, cost {:.3}",
        x[0].exp(),
        x[1].exp(),
        x[2].exp(),
        x[3].exp(),
        x[4],
        cost(&x)
    );
    let m = make(&x).unwrap();
    let o = observe(&m, fm, true).unwrap();
    report("fitted", &o);
}
