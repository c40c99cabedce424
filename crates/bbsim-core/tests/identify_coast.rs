//! Round trips of the spin-down identifications (thesis §4.3, §4.5, §4.6): bbsim generates the
//! record from known parameters, the speed goes through a model of an optical pickup, and the
//! fit must give the parameters back within its stated uncertainty, unbiased over noise seeds.

use bbsim_core::identify::coast::speed_from_samples;
use bbsim_core::identify::{fit_coast_down, friction_factor, steady_deceleration, CoastTerms, IdentifyError};
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::model::Model;
use bbsim_core::simulation::Simulation;
use bbsim_core::units::RPM;

fn rig(sets: &[&str]) -> Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap();
    parse_model(&text, "rig").unwrap()
}

/// The run's samples: time and the named channels.
fn simulate(model: &Model, names: &[&str]) -> Vec<Vec<f64>> {
    let mut sim = Simulation::new(model).unwrap();
    let ch = sim.channels();
    let idx: Vec<usize> =
        names.iter().map(|n| ch.iter().position(|c| c == n).unwrap_or_else(|| panic!("{n}"))).collect();
    let mut out = vec![Vec::new(); names.len()];
    sim.run(
        |row| {
            for (o, &i) in out.iter_mut().zip(&idx) {
                o.push(row[i]);
            }
        },
        |_, _| {},
    )
    .unwrap();
    out
}

/// A deterministic uniform number in [0, 1) (the LCG of tests/run_loop.rs).
fn lcg(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// An optical pickup with `n` marks per revolution: the speed |Ω| (rad/s) sampled at t is
/// integrated to the angle, each mark is seen at the first sample after it passes (plus a
/// trigger jitter of up to `jitter` s, uniform, from `seed`), and the output is 2π/(n·period)
/// of the last period, held until the next mark; before the second mark it is the first speed.
fn pickup(t: &[f64], omega: &[f64], n: usize, jitter: f64, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let (mut theta, mut next, mut last_mark, mut held) = (0.0, step, None::<f64>, omega[0].abs());
    let mut out = Vec::with_capacity(t.len());
    for i in 0..t.len() {
        if i > 0 {
            theta += 0.5 * (omega[i].abs() + omega[i - 1].abs()) * (t[i] - t[i - 1]);
        }
        while theta >= next {
            next += step;
            let seen = t[i] + jitter * lcg(&mut s);
            if let Some(l) = last_mark {
                held = step / (seen - l);
            }
            last_mark = Some(seen);
        }
        out.push(held);
    }
    out
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let s = (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64).sqrt();
    (m, s)
}

/// The slow drop of §4.3: the rig (rigid, its contact damping raised to 20 000 N·s/m so that
/// the first bounces die out) at 300 r/min into locked races on both bearings, failing at 0.1 s.
const LOCKED_DROP: [&str; 7] = [
    "rotor.kind=\"rigid\"",
    "backup_bearings[0].race_drag=\"locked\"",
    "backup_bearings[1].race_drag=\"locked\"",
    "backup_bearings[0].damping=\"20000 N*s/m\"",
    "backup_bearings[1].damping=\"20000 N*s/m\"",
    "event.drop_speed=\"300 rpm\"",
    "event.failure_time=\"0.1 s\"",
];

/// The rig dropped at 300 r/min into locked races (plain bushes, §4.3) on both bearings with
/// μ = 0.204, the speed read by an optical pickup, the windage (the model's default) removed.
///
/// A once-per-revolution pickup sees only ~2.6 revolutions of the 1 s slide: two readings, a
/// clear TooFewPoints. With 30 marks per revolution (pulses on the 0.1 ms sample grid plus a
/// 0.1 ms trigger jitter), five jitter seeds: μ within 4 % of 0.204, the seeds' spread within
/// 3× the stated σ. The 4 % is physics of the drop, not noise: the rotor rocks in the bushes
/// (normal force ±15 % at a 0.1 s period), and the mean normal force of the slide is 69.9 N,
/// 2.6 % above the W/√(1+μ²) = 68.1 N of a steady slide at the friction angle that the fit
/// assumes; the estimate comes out 3 % high (0.210 ± 0.0007), the bias stated in the docs.
#[test]
fn friction_round_trip_locked_drop() {
    let model = rig(&[&LOCKED_DROP[..], &["event.end_time=\"1.3 s\""]].concat());
    let r = simulate(&model, &["t_s", "rotor_speed_rpm"]);
    let (m, ip) = (model.rotor.total_mass(), model.rotor.polar_inertia());
    let radius = 0.5 * (12.21e-3 + 12.232e-3);
    let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
    let wind = |x: f64| model.rotor_drag.torque(ip, x).torque / ip;
    // once per revolution: too few readings
    let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 1, 1e-4, 1), 1).unwrap();
    assert!(matches!(steady_deceleration(&rec, None, Some(&wind)), Err(IdentifyError::TooFewPoints { .. })));
    let mut mus = Vec::new();
    for seed in 1..=5u64 {
        let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 30, 1e-4, seed), 30).unwrap();
        let s = steady_deceleration(&rec, None, Some(&wind)).unwrap();
        assert!(s.window.0 > 0.05 && s.window.1 - s.window.0 > 0.6, "{:?}", s.window);
        let f = friction_factor(s.deceleration, s.std, ip, radius, m * 9.81).unwrap();
        assert!((f.mu - 0.204).abs() < 0.04 * 0.204, "seed {seed}: {f:?}");
        mus.push((f.mu, f.mu_std));
    }
    let (mean, spread) = mean_std(&mus.iter().map(|p| p.0).collect::<Vec<_>>());
    let stated = mus.iter().map(|p| p.1).sum::<f64>() / mus.len() as f64;
    assert!(spread < 3.0 * stated, "spread {spread} against σ {stated}");
    eprintln!("friction: μ = {mean:.4} (seeds' spread {spread:.5}, stated σ {stated:.5}), true 0.204");
}

/// A levitated coast-down (§4.5): failure mode 0 releases the motor only, the AMBs keep the
/// rotor centred, and a known windage α = −(b·ω + c·ω²), b = 0.2 1/s, c = 2e-4 1/rad, spins it
/// down from 3 000 r/min; a once-per-revolution pickup with 0.1 ms trigger jitter. Five seeds:
/// b and c each within 3σ, and their means over the seeds within 2σ/√5·… of the truth (bias).
#[test]
fn windage_round_trip_levitated_coast_down() {
    let model = rig(&[
        "rotor.kind=\"rigid\"",
        "drag.windage={ quadratic = { b = 0.2, c = 2e-4 } }",
        "event.drop_speed=\"3000 rpm\"",
        "event.failure_time=\"0.2 s\"",
        "event.failure_mode=0",
        "event.end_time=\"4 s\"",
        "solver.sample_rate=\"5 kHz\"",
    ]);
    let r = simulate(&model, &["t_s", "rotor_speed_rpm", "bb1_normal_force_n"]);
    assert!(r[2].iter().all(|&n| n == 0.0), "the rotor stays levitated");
    let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
    let terms = CoastTerms { fit: [false, true, true], transition_speed: 0.1 };
    let (mut bs, mut cs, mut sb, mut sc) = (Vec::new(), Vec::new(), 0.0, 0.0);
    for seed in 1..=5u64 {
        let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 1, 1e-4, seed), 1).unwrap();
        let f = fit_coast_down(&rec, terms, None, None).unwrap();
        let [_, b, c] = f.coefficients;
        assert!((b - 0.2).abs() < 3.0 * f.std[1], "seed {seed}: {f:?}");
        assert!((c - 2e-4).abs() < 3.0 * f.std[2], "seed {seed}: {:?} ± {:?}", f.coefficients, f.std);
        assert!(f.range.1 > 300.0 && f.range.0 < 130.0, "{:?}", f.range);
        bs.push(b);
        cs.push(c);
        sb += f.std[1] / 5.0;
        sc += f.std[2] / 5.0;
    }
    let ((mb, _), (mc, _)) = (mean_std(&bs), mean_std(&cs));
    // the mean of 5 seeds: its σ is σ/√5 (the seeds' noise is independent)
    assert!((mb - 0.2).abs() < 3.0 * sb / 5f64.sqrt(), "b mean {mb} σ {sb}");
    assert!((mc - 2e-4).abs() < 3.0 * sc / 5f64.sqrt(), "c mean {mc} σ {sc}");
    eprintln!("windage: b = {mb:.5} ± {sb:.5} (0.2), c = {mc:.3e} ± {sc:.1e} (2e-4)");
}

/// The bearings' drag (§4.6) by the rotor-level path: a levitated coast-down whose rotor drag
/// is the known windage (b = 0.2 1/s, c = 2e-4 1/rad) plus a bearing-like torque
/// τ = 0.02 N·m + 2e-4 N·m·s/rad·ω (a breakaway braking torque and a viscous part folded into
/// the model's windage). Given the windage, the fit of a + b·ω must return the bearing torque
/// within 3σ for each of five seeds, and its mean within 3σ/√5.
#[test]
fn bearing_friction_round_trip_rotor_level() {
    let ip = rig(&[]).rotor.polar_inertia();
    let (t0, t1) = (0.02, 2e-4);
    let model = rig(&[
        "rotor.kind=\"rigid\"",
        &format!("drag.windage={{ quadratic = {{ b = {}, c = 2e-4 }} }}", 0.2 + t1 / ip),
        &format!("drag.braking_torque=\"{t0} N*m\""),
        "event.drop_speed=\"3000 rpm\"",
        "event.failure_time=\"0.2 s\"",
        "event.failure_mode=0",
        "event.end_time=\"5 s\"",
        "solver.sample_rate=\"5 kHz\"",
    ]);
    assert!((model.rotor.polar_inertia() - ip).abs() < 1e-15);
    let r = simulate(&model, &["t_s", "rotor_speed_rpm"]);
    let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
    let windage = |x: f64| -(0.2 * x + 2e-4 * x * x);
    let terms = CoastTerms { fit: [true, true, false], transition_speed: 0.1 };
    let (mut a_s, mut b_s, mut sa, mut sb) = (Vec::new(), Vec::new(), 0.0, 0.0);
    for seed in 1..=5u64 {
        let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 1, 1e-4, seed), 1).unwrap();
        let f = fit_coast_down(&rec, terms, Some(&windage), None).unwrap();
        let (a, b) = (f.coefficients[0] * ip, f.coefficients[1] * ip);
        let (ea, eb) = (f.std[0] * ip, f.std[1] * ip);
        assert!((a - t0).abs() < 3.0 * ea, "seed {seed}: breakaway {a} ± {ea}");
        assert!((b - t1).abs() < 3.0 * eb, "seed {seed}: viscous {b} ± {eb}");
        a_s.push(a);
        b_s.push(b);
        sa += ea / 5.0;
        sb += eb / 5.0;
    }
    let ((ma, _), (mb, _)) = (mean_std(&a_s), mean_std(&b_s));
    assert!((ma - t0).abs() < 3.0 * sa / 5f64.sqrt(), "breakaway mean {ma} σ {sa}");
    assert!((mb - t1).abs() < 3.0 * sb / 5f64.sqrt(), "viscous mean {mb} σ {sb}");
    eprintln!("bearing: a = {ma:.5} ± {sa:.5} N·m ({t0}), b = {mb:.3e} ± {sb:.1e} N·m·s/rad ({t1})");
}

/// The failure mode 0 and the windage table of the model file: a coast-down fixture loads
/// with its law.
#[test]
fn coast_down_fixture() {
    use bbsim_core::model::drag::Windage;
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/models/good/coast_down.toml");
    let m = bbsim_core::io::load_model(&path).unwrap();
    assert_eq!(m.rotor_drag.windage, Windage::Quadratic { a: 0.5, b: 0.02, c: 3e-5, transition_speed: 10.0 });
    assert_eq!(m.event.failure_mode.number(), 0);
    assert!(m.event.failure_mode.switches().controller_on);
}

/// Writes the example records of examples/identify/coast/ (run with `cargo test -p bbsim-core
/// --test identify_coast -- --ignored write_example_records`): the three spin-downs of the round
/// trips above through a pickup (seed 1), CSV `t_s,rotor_speed_rpm`.
#[test]
#[ignore]
fn write_example_records() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify/coast");
    std::fs::create_dir_all(&dir).unwrap();
    let ip = rig(&[]).rotor.polar_inertia();
    let common = [
        "rotor.kind=\"rigid\"",
        "event.failure_mode=0",
        "event.drop_speed=\"3000 rpm\"",
        "event.failure_time=\"0.2 s\"",
    ];
    let bearing_windage = format!("drag.windage={{ quadratic = {{ b = {}, c = 2e-4 }} }}", 0.2 + 2e-4 / ip);
    let cases: [(&str, Vec<&str>, usize); 3] = [
        ("locked_drop_300rpm.csv", [&LOCKED_DROP[..], &["event.end_time=\"1.2 s\""]].concat(), 30),
        (
            "levitated_coast_down.csv",
            [
                &common[..],
                &[
                    "drag.windage={ quadratic = { b = 0.2, c = 2e-4 } }",
                    "event.end_time=\"3 s\"",
                    "solver.sample_rate=\"5 kHz\"",
                ],
            ]
            .concat(),
            1,
        ),
        (
            "sleeved_coast_down.csv",
            [
                &common[..],
                &[
                    bearing_windage.as_str(),
                    "drag.braking_torque=\"0.02 N*m\"",
                    "event.end_time=\"4 s\"",
                    "solver.sample_rate=\"4 kHz\"",
                ],
            ]
            .concat(),
            1,
        ),
    ];
    for (name, sets, ppr) in cases {
        let r = simulate(&rig(&sets), &["t_s", "rotor_speed_rpm"]);
        let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
        let q = pickup(&r[0], &w, ppr, 1e-4, 1);
        let mut s = String::from("t_s,rotor_speed_rpm\n");
        for (t, v) in r[0].iter().zip(&q) {
            s += &format!("{t:.5},{:.3}\n", v / RPM);
        }
        std::fs::write(dir.join(name), s).unwrap();
    }
}
