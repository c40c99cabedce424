//! Round trip of the unbalance identification (thesis §4.4): the thesis rig as a test bed
//! (`common::levitated_rig`: its text sets its own AMB gains, kp 6 700 A/m and kd 4 A·s/m, and
//! unbalance, not the built-in rig's calibrated ones, so this tests what it always did),
//! levitated at 10 speeds with two unbalance planes (163 and 128 g·mm, 29.71° apart), 2 µm RMS probe noise
//! and a one-sample keyphasor pulse per revolution; the fit with the model's balance recovers
//! both planes' m·e within the stated σ, unbiased over 5 seeds; the thesis' AMB-force balance
//! (4.3), which neglects the rotor's inertia, is far off on this rig (its rigid-body modes,
//! 53 and 68 Hz, lie inside the speed range).

use bbsim_core::identify::unbalance::{
    fit_unbalance, keyphasor_angle, synchronous_orbit, ForceBalance, ModelPlane, SpeedPoint, UnbalanceFit,
};
use bbsim_core::io::parse_model;
use bbsim_core::model::amb::AmbModel;
use bbsim_core::model::Model;
use bbsim_core::simulation::Simulation;

mod common;
use common::column;
use common::levitated_rig::rig_text;

const RPM: f64 = std::f64::consts::TAU / 60.0;
/// The rig's planes: 163 g·mm at 0°, 128 g·mm at 29.71°.
const TRUE_ME: [f64; 2] = [163e-6, 128e-6];
const TRUE_PHASE: [f64; 2] = [0.0, 0.518_537_3];
/// Half a 10 kHz sample of the keyphasor at 1 000 r/min, rad: the most its timing can shift the
/// low-speed phase.
const KEY_TIMING: f64 = 0.5 * 1000.0 * RPM * 1e-4;

struct Run {
    rpm: f64,
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

/// Levitated runs of `settle + duration` s; the rows after the settle.
fn levitated(linear: bool, speeds_rpm: &[f64], settle: f64, duration: f64) -> (Model, Vec<Run>) {
    let mut runs = Vec::new();
    for &rpm in speeds_rpm {
        let model = parse_model(&rig_text(linear, rpm, settle + duration), "rig").unwrap();
        let mut sim = Simulation::new(&model).unwrap();
        let names = sim.channels();
        let mut rows = Vec::new();
        sim.run(
            |r| {
                if r[0] >= settle - 1e-12 {
                    rows.push(r.to_vec())
                }
            },
            |_, _| {},
        )
        .unwrap();
        runs.push(Run { rpm, names, rows });
    }
    (parse_model(&rig_text(linear, 1000.0, 1.0), "rig").unwrap(), runs)
}

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

/// Gaussian noise of σ (Box–Muller).
fn gauss(r: &mut impl FnMut() -> f64, sigma: f64) -> f64 {
    sigma * (-2.0 * r().ln()).sqrt() * (std::f64::consts::TAU * r()).cos()
}

/// The orbits of both planes from the sensor columns with noise, locked to a keyphasor of one
/// sample per revolution at θ = Ω·t (Ω < 0: the rig turns clockwise).
fn speed_points(runs: &[Run], seed: u64, noise: f64) -> (Vec<SpeedPoint>, Vec<String>) {
    let mut r = lcg(seed);
    let mut warnings = Vec::new();
    let points = runs
        .iter()
        .map(|run| {
            let t: Vec<f64> = run.rows.iter().map(|row| row[0]).collect();
            let w = run.rpm * RPM;
            let turn = |t: f64| (w * t / std::f64::consts::TAU).floor();
            let kp: Vec<f64> = (0..t.len()).map(|i| f64::from(i > 0 && turn(t[i]) > turn(t[i - 1]))).collect();
            let key = keyphasor_angle("kp", &t, &kp, -1.0).unwrap();
            warnings.extend(key.warnings.clone());
            let orbits: Vec<_> = ["amb1", "amb2"]
                .iter()
                .map(|a| {
                    let cx = column(&run.names, &format!("{a}_sensor_x_m"));
                    let cy = column(&run.names, &format!("{a}_sensor_y_m"));
                    let x: Vec<f64> = run.rows.iter().map(|row| row[cx] + gauss(&mut r, noise)).collect();
                    let y: Vec<f64> = run.rows.iter().map(|row| row[cy] + gauss(&mut r, noise)).collect();
                    synchronous_orbit(a, &t, &x, &y, &key.theta, &key.valid).unwrap()
                })
                .collect();
            SpeedPoint {
                label: format!("{} rpm", run.rpm),
                speed: -key.speed,
                orbits: orbits.iter().map(|o| o.forward).collect(),
                orbit_std: orbits.iter().map(|o| o.forward_std).collect(),
            }
        })
        .collect();
    (points, warnings)
}

/// The planes at the AMBs, each measured where its `ambN_sensor_*` channel reads: the sensor
/// node for the controller model, the actuator for the linear one.
fn model_balance(model: &Model) -> ForceBalance<'_> {
    let planes = model
        .ambs
        .iter()
        .map(|a| ModelPlane {
            unbalance_node: a.actuator,
            sensor_node: if matches!(a.model, AmbModel::Linear { .. }) { a.actuator } else { a.sensor },
        })
        .collect();
    ForceBalance::Model { model, planes }
}

fn report(tag: &str, fit: &UnbalanceFit) {
    for (j, p) in fit.planes.iter().enumerate() {
        eprintln!(
            "{tag} plane {}: m·e = {:.3} ± {:.3} g·mm (true {:.0}), φ = {:.4} ± {:.4} rad (true {:.4}), spread {:.4}, r² = {:.6}, χ²/ν = {:.3}",
            j + 1,
            p.magnitude * 1e6,
            p.magnitude_std * 1e6,
            TRUE_ME[j] * 1e6,
            p.phase,
            p.phase_std,
            TRUE_PHASE[j],
            p.phase_spread,
            p.r2,
            p.chi2_reduced
        );
    }
}

/// Linear AMBs, the model's balance: each seed within 3σ of the truth, and the mean over 5
/// seeds within 3σ/√5 of it (no bias larger than the noise can explain); the noise-free fit
/// within 0.2 % (what is left: the simulation's modal truncation at 3 kHz and its tolerance).
/// The phases at 1 000 r/min within 3σ (the noise) plus half a 10 kHz sample (the keyphasor's
/// timing, 5 mrad at 1 000 r/min). The thesis' balance
/// (4.3) on the same records is off by more than 20 % in at least one plane: the test shows
/// why the model's balance is the default when a model is given.
#[test]
fn rig_unbalance_round_trip_linear_amb() {
    let speeds: Vec<f64> = (0..10).map(|i| 1000.0 + 5000.0 * i as f64 / 9.0).collect();
    let (model, runs) = levitated(true, &speeds, 0.2, 0.3);
    for run in &runs {
        for b in ["bb1", "bb2"] {
            let c = column(&run.names, &format!("{b}_normal_force_n"));
            assert!(run.rows.iter().all(|r| r[c] == 0.0), "{} rpm: {b} touches", run.rpm);
        }
    }
    let balance = model_balance(&model);
    let (clean, _) = speed_points(&runs, 0, 0.0);
    let fit = fit_unbalance(&clean, &balance).unwrap();
    report("noise-free", &fit);
    for (j, p) in fit.planes.iter().enumerate() {
        assert!((p.magnitude / TRUE_ME[j] - 1.0).abs() < 2e-3, "plane {j}: {}", p.magnitude);
        assert!((p.phase - TRUE_PHASE[j]).abs() < KEY_TIMING, "plane {j}: {}", p.phase);
    }
    let seeds = 5;
    let mut sum = [0.0; 2];
    let mut sigma = [0.0; 2];
    for seed in 1..=seeds {
        let (pts, warnings) = speed_points(&runs, seed, 2e-6);
        assert!(warnings.is_empty(), "{warnings:?}");
        let fit = fit_unbalance(&pts, &balance).unwrap();
        report(&format!("seed {seed}"), &fit);
        for (j, p) in fit.planes.iter().enumerate() {
            assert!((p.magnitude - TRUE_ME[j]).abs() < 3.0 * p.magnitude_std, "seed {seed} plane {j}");
            let tol = 3.0 * p.phase_std + KEY_TIMING;
            assert!((p.phase - TRUE_PHASE[j]).abs() < tol, "seed {seed} plane {j}: {} ± {}", p.phase, p.phase_std);
            sum[j] += p.magnitude;
            sigma[j] += p.magnitude_std / seeds as f64;
        }
    }
    for j in 0..2 {
        let mean = sum[j] / seeds as f64;
        eprintln!(
            "plane {}: mean {:.3} g·mm, σ {:.3}, bias {:.3}",
            j + 1,
            mean * 1e6,
            sigma[j] * 1e6,
            (mean - TRUE_ME[j]) * 1e6
        );
        assert!((mean - TRUE_ME[j]).abs() < 3.0 * sigma[j] / (seeds as f64).sqrt(), "plane {j}: bias");
    }
    // the thesis' balance: F_AMB = K·r + C·ṙ as the unbalance force
    let amb = AmbModel::Linear { stiffness: 4e5, damping: 300.0 };
    let thesis = fit_unbalance(&clean, &ForceBalance::AmbForce(vec![amb.clone(), amb])).unwrap();
    report("thesis (4.3)", &thesis);
    let worst = (0..2).map(|j| (thesis.planes[j].magnitude / TRUE_ME[j] - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst > 0.2, "{worst}");
}

/// The rig's controller AMBs (PID, amplifiers, the force law 3.22, non-collocated sensors),
/// one noisy seed, the model's balance with each AMB's dynamic stiffness: both planes within
/// 3σ; the thesis' balance (4.3): its σ covers its misfit. (Without the static load's share in ks, ks·(1 + (i_c/i0)²) on the vertical axis, the
/// balance was 0.3 % and 0.6 % low: 4σ in plane 2.)
#[test]
fn rig_unbalance_round_trip_controller_amb() {
    let speeds: Vec<f64> = (0..10).map(|i| 1000.0 + 5000.0 * i as f64 / 9.0).collect();
    let (model, runs) = levitated(false, &speeds, 0.3, 0.3);
    let balance = model_balance(&model);
    let (clean, _) = speed_points(&runs, 0, 0.0);
    report("controller noise-free", &fit_unbalance(&clean, &balance).unwrap());
    let (pts, _) = speed_points(&runs, 11, 2e-6);
    let fit = fit_unbalance(&pts, &balance).unwrap();
    report("controller seed 11", &fit);
    for (j, p) in fit.planes.iter().enumerate() {
        assert!((p.magnitude - TRUE_ME[j]).abs() < 3.0 * p.magnitude_std, "plane {j}");
        assert!((p.phase - TRUE_PHASE[j]).abs() < 3.0 * p.phase_std + KEY_TIMING, "plane {j}: {}", p.phase);
    }
    // The thesis' balance (4.3) on the same records, with the equivalent K and C of
    // examples/identify/README's command: the per-speed |F|/Ω² vary 10× across the rigid-body
    // modes, the fit says (4.4) does not hold, and its σ (the fit-weighted spread of the
    // per-speed values) covers both their unweighted mean and the true m·e within 2σ.
    let amb = AmbModel::Linear { stiffness: 4.012e5, damping: 594.4 };
    let thesis = fit_unbalance(&pts, &ForceBalance::AmbForce(vec![amb.clone(), amb])).unwrap();
    report("controller thesis (4.3)", &thesis);
    for (j, p) in thesis.planes.iter().enumerate() {
        let n = p.estimates.len() as f64;
        let mean = p.estimates.iter().sum::<f64>() / n;
        let (lo, hi) = p.estimates.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
        eprintln!("plane {}: per-speed {:.1}–{:.1} g·mm, mean {:.1}", j + 1, lo * 1e6, hi * 1e6, mean * 1e6);
        assert!(!p.shape_holds && hi > 3.0 * lo, "plane {j}: {lo}–{hi}");
        assert!(p.magnitude > lo && p.magnitude < hi, "plane {j}: {}", p.magnitude);
        assert!((p.magnitude_std / p.fit_std - (n - 1.0).sqrt()).abs() < 1e-9, "plane {j}");
        assert!(
            (p.magnitude - mean).abs() < 2.0 * p.magnitude_std,
            "plane {j}: {} ± {} vs mean {mean}",
            p.magnitude,
            p.magnitude_std
        );
        assert!(
            (p.magnitude - TRUE_ME[j]).abs() < 2.0 * p.magnitude_std,
            "plane {j}: {} ± {}",
            p.magnitude,
            p.magnitude_std
        );
        let tag = format!("plane {}: the shape |F| = m·e·Ω² (4.4) does not hold", j + 1);
        assert!(thesis.warnings.iter().any(|w| w.contains(&tag)), "{:?}", thesis.warnings);
    }
}
