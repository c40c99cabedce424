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

/// The thesis rig's levitated coast-down (§4.5): rigid, held at 3 000 r/min by the motor until
/// 0.2 s, then `failure_mode = 0` releases the motor only and the rig's own windage
/// (`[drag] windage = "thesis"`) spins it down to 5 % in 137 s; sampled at 10 kHz.
fn levitated_rig() -> Model {
    rig(&[
        "rotor.kind=\"rigid\"",
        "event.failure_mode=0",
        "event.drop_speed=\"3000 rpm\"",
        "event.failure_time=\"0.2 s\"",
        "event.end_time=\"140 s\"",
        "solver.sample_rate=\"10 kHz\"",
    ])
}

/// The thesis rig sleeved into its bearings (§4.6): no AMBs, the clearances closed to 1 µm (the
/// sleeve), the rotor resting in both bearings, the rig's Palmgren race drag, unbalance and
/// windage; held at `rpm` until 0.2 s (the races spin up by friction and roll with the rotor),
/// then coasting down; sampled at 10 kHz.
fn sleeved_rig(rpm: f64, end: f64) -> Model {
    let mut m = rig(&[
        "rotor.kind=\"rigid\"",
        &format!("event.drop_speed=\"{rpm} rpm\""),
        "event.failure_time=\"0.2 s\"",
        &format!("event.end_time=\"{end} s\""),
        "solver.sample_rate=\"10 kHz\"",
        "backup_bearings[0].clearance=\"1 um\"",
        "backup_bearings[1].clearance=\"1 um\"",
    ]);
    m.ambs.clear();
    // at rest on the sleeve: the clearance plus the contact's static deflection
    m.event.initial_position = [0.0, -1.35e-6];
    m
}

/// What spins in the sleeved coast-down: the rotor and its races rolling with it,
/// Ip + Σ J_race·(R_journal/R_race)².
fn sleeved_inertia(m: &Model) -> f64 {
    m.rotor.polar_inertia()
        + m.backup_bearings
            .iter()
            .map(|(_, b)| b.race_inertia * (b.contact.journal_radius / b.contact.race_radius).powi(2))
            .sum::<f64>()
}

/// An example record of examples/identify/coast/ (`t_s,rotor_speed_rpm`), as the CLI reads it.
fn read_example(name: &str) -> bbsim_core::identify::SpeedRecord {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify/coast").join(name);
    let text = std::fs::read_to_string(path).unwrap();
    let (mut t, mut w) = (Vec::new(), Vec::new());
    for line in text.lines().skip(1) {
        let (a, b) = line.split_once(',').unwrap();
        t.push(a.parse::<f64>().unwrap());
        w.push(b.parse::<f64>().unwrap() * RPM);
    }
    speed_from_samples(&t, &w, 1).unwrap()
}

/// The rig dropped at 300 r/min into locked races (plain bushes, §4.3) on both bearings with
/// μ = 0.204, the speed read by an optical pickup, the windage (the model's default) removed.
///
/// A once-per-revolution pickup sees only ~2.6 revolutions of the 1 s slide: two readings, a
/// clear TooFewPoints. With 30 marks per revolution (pulses on the 0.1 ms sample grid plus a
/// 0.1 ms trigger jitter), five jitter seeds: μ within 4 % of 0.204, the seeds' spread within
/// 3× the stated σ. The 4 % is physics of the drop, not noise: the rotor rocks in the bushes
/// (normal force ±15 % at a 0.1 s period), and the mean normal force of the slide is 69.9 N,
/// 2.6 % above the W/√(1+μ²) = 68.1 N of a steady slide at the friction angle that the fit
/// assumes; the estimate comes out 3 % high (0.2103 ± 0.0006), the bias stated in the docs,
/// within 3σ_total: the method uncertainty 0.75·μ̂³ = 0.0070 (σ_total 0.0070), measured on other drops.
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
        // the method's uncertainty (measured on other drops: friction_method_uncertainty) covers the bias
        assert!((f.mu - 0.204).abs() <= 3.0 * f.mu_total_std, "seed {seed}: {f:?}");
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

/// The locked drop of [`LOCKED_DROP`] at other speeds and friction factors than the round trip's
/// (300 r/min, μ = 0.204): the measurement behind the method uncertainty
/// [`FRICTION_METHOD_KAPPA`]·μ³ of `friction_factor`, so that the round trip's check against
/// σ_total is not derived from its own outcome. Measured (mean of two seeds): μ̂ − μ =
/// 0.71·μ̂³ (μ = 0.15, 300 r/min), 0.67·μ̂³ (0.204, 400 r/min), 0.65·μ̂³ (0.25, 250 r/min),
/// 0.66·μ̂³ (0.3, 500 r/min): always high, within κ = 0.75.
#[test]
fn friction_method_uncertainty() {
    use bbsim_core::identify::coast::FRICTION_METHOD_KAPPA;
    for (rpm, mu, end) in [(300.0, 0.15, 1.6), (400.0, 0.204, 1.6), (250.0, 0.25, 1.2), (500.0, 0.3, 1.4)] {
        let sets = [
            format!("event.drop_speed=\"{rpm} rpm\""),
            format!("event.end_time=\"{end} s\""),
            format!("backup_bearings[0].friction={mu}"),
            format!("backup_bearings[1].friction={mu}"),
        ];
        let sets: Vec<&str> = LOCKED_DROP[..5]
            .iter()
            .copied()
            .chain(["event.failure_time=\"0.1 s\""])
            .chain(sets.iter().map(|s| s.as_str()))
            .collect();
        let model = rig(&sets);
        let r = simulate(&model, &["t_s", "rotor_speed_rpm"]);
        let (m, ip) = (model.rotor.total_mass(), model.rotor.polar_inertia());
        let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
        let wind = |x: f64| model.rotor_drag.torque(ip, x).torque / ip;
        let mut est = Vec::new();
        for seed in 1..=2u64 {
            let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 30, 1e-4, seed), 30).unwrap();
            let s = steady_deceleration(&rec, None, Some(&wind)).unwrap();
            est.push(friction_factor(s.deceleration, s.std, ip, 0.5 * (12.21e-3 + 12.232e-3), m * 9.81).unwrap().mu);
        }
        let e = est.iter().sum::<f64>() / est.len() as f64;
        let kappa = (e - mu) / e.powi(3);
        eprintln!("friction method: {rpm} r/min, μ = {mu}: μ̂ = {e:.4}, (μ̂ − μ)/μ̂³ = {kappa:.3}");
        assert!(kappa > 0.0 && kappa <= FRICTION_METHOD_KAPPA, "{rpm} r/min μ {mu}: κ = {kappa}");
    }
}

/// The thesis rig's own levitated coast-down (examples/identify/coast/levitated_coast_down.csv,
/// from [`levitated_rig`]): the quadratic form with ω_t = 50 rad/s (`--form quadratic`) fitted
/// to it against the rig's windage (`RotorDrag` default, the refit of the thesis curve 4.6) at
/// 20 speeds across the measured range (16–314 rad/s). The rig's law has the same form, so there
/// is no model error: the largest difference is 3.7e-5 rad/s² (at 141 rad/s: 0.06σ of the fit's
/// band there, 5.9e-4 rad/s², σ from the coefficients' covariance).
#[test]
fn windage_fit_follows_the_rig_curve() {
    let rec = read_example("levitated_coast_down.csv");
    let f = fit_coast_down(&rec, CoastTerms { fit: [true, true, true], transition_speed: 50.0 }, None, None).unwrap();
    let model = rig(&[]);
    assert!(f.range.0 < 20.0 && f.range.1 > 310.0, "{:?}", f.range);
    let (mut worst, mut at) = (0.0f64, (0.0, 0.0, 0.0));
    for k in 0..20 {
        let w = f.range.0 + (f.range.1 - f.range.0) * k as f64 / 19.0;
        let truth = -model.rotor_drag.windage.deceleration(w, model.rotor_drag.speed_regularisation).0;
        let (d, s) = (f.magnitude(w) - truth, f.magnitude_std(w));
        if (d / s).abs() > worst {
            (worst, at) = ((d / s).abs(), (w, d, s));
        }
    }
    eprintln!(
        "windage: a = {:.4} ± {:.4}, b = {:.4e} ± {:.1e}, c = {:.3e} ± {:.1e}; largest |fit − rig| {:.2e} rad/s² at {:.0} rad/s = {worst:.2}σ (σ {:.1e})",
        f.coefficients[0], f.std[0], f.coefficients[1], f.std[1], f.coefficients[2], f.std[2], at.1.abs(), at.0, at.2
    );
    assert!(worst < 3.0, "{worst}σ at {at:?}");
}

/// The thesis rig's own sleeved coast-down (examples/identify/coast/sleeved_coast_down.csv, from
/// [`sleeved_rig`]): the rotor rests in both bearings, the races roll with it, Palmgren (3.18)
/// race drag. The bearing torque at the rotor the model gives: Σ τ_race(F_i)·R_journal/R_race at
/// the static loads F_i (34.69 and 34.71 N), 2.397e-3 N·m, speed independent. Fitted a + b·ω
/// with the rig's windage removed (its torque Ip·α_w over the rotor-and-races inertia): a
/// within 3σ of that torque (2.387e-3 ± 9e-6: −1.1σ), b within 3σ of 0 (9.9e-8 ± 5.3e-8). The
/// small b is real, a model effect the static load leaves out: the unbalance's rotating force
/// (16 N at 3 000 r/min) raises the mean contact load to 36.6 and 36.1 N at the top speed, and
/// the Palmgren drag by 1.6 % there (falling as ω⁴).
#[test]
fn bearing_friction_is_the_rigs_race_drag() {
    // the static loads: the sleeved rig at 300 r/min, where the unbalance's force is 0.2 N
    let model = sleeved_rig(300.0, 0.6);
    let r = simulate(&model, &["t_s", "bb1_normal_force_n", "bb2_normal_force_n"]);
    let i0 = r[0].partition_point(|&t| t < 0.3);
    let mut truth = 0.0;
    for (k, (_, b)) in model.backup_bearings.iter().enumerate() {
        let f = r[k + 1][i0..].iter().sum::<f64>() / (r[0].len() - i0) as f64;
        eprintln!("bearing {k}: static load {f:.3} N");
        truth += -b.race_drag.torque(100.0, f, 0.1).torque * b.contact.journal_radius / b.contact.race_radius;
    }
    let ip = model.rotor.polar_inertia();
    let ipe = sleeved_inertia(&model);
    let rec = read_example("sleeved_coast_down.csv");
    let known = |w: f64| model.rotor_drag.torque(ip, w).torque / ipe;
    let f = fit_coast_down(&rec, CoastTerms { fit: [true, true, false], transition_speed: 0.1 }, Some(&known), None)
        .unwrap();
    let (a, b, sa, sb) = (f.coefficients[0] * ipe, f.coefficients[1] * ipe, f.std[0] * ipe, f.std[1] * ipe);
    eprintln!(
        "bearing: a = {a:.4e} ± {sa:.1e} N·m, b = {b:.2e} ± {sb:.1e} N·m·s/rad over {:.0}–{:.0} rad/s; model {truth:.4e} N·m",
        f.range.0, f.range.1
    );
    assert!((truth - 2.397e-3).abs() < 2e-6, "{truth}");
    assert!((a - truth).abs() < 3.0 * sa && b.abs() < 3.0 * sb, "a {a} ± {sa}, b {b} ± {sb}");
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
/// --test suite -- --ignored identify_coast::write_example_records`), CSV `t_s,rotor_speed_rpm`, the
/// pickup with seed 1: the locked drop of the friction round trip (30 marks, the held signal
/// sampled at 10 kHz); the rig's own levitated coast-down ([`levitated_rig`]) and sleeved
/// coast-down ([`sleeved_rig`] from 3 000 r/min, 110 s), once-per-revolution pickup, written as
/// one reading per revolution at the middle of the revolution it measured (what the CLI makes of
/// a held signal; the 10 kHz held signal of a 140 s coast-down would be 25 MB).
#[test]
#[ignore]
fn write_example_records() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify/coast");
    std::fs::create_dir_all(&dir).unwrap();
    let r = simulate(&rig(&[&LOCKED_DROP[..], &["event.end_time=\"1.2 s\""]].concat()), &["t_s", "rotor_speed_rpm"]);
    let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
    let mut s = String::from("t_s,rotor_speed_rpm\n");
    for (t, v) in r[0].iter().zip(&pickup(&r[0], &w, 30, 1e-4, 1)) {
        s += &format!("{t:.5},{:.3}\n", v / RPM);
    }
    std::fs::write(dir.join("locked_drop_300rpm.csv"), s).unwrap();
    for (name, model) in
        [("levitated_coast_down.csv", levitated_rig()), ("sleeved_coast_down.csv", sleeved_rig(3000.0, 110.0))]
    {
        let r = simulate(&model, &["t_s", "rotor_speed_rpm"]);
        let w: Vec<f64> = r[1].iter().map(|x| x.abs() * RPM).collect();
        let rec = speed_from_samples(&r[0], &pickup(&r[0], &w, 1, 1e-4, 1), 1).unwrap();
        let mut s = String::from("t_s,rotor_speed_rpm\n");
        for (t, v) in rec.t.iter().zip(&rec.omega) {
            s += &format!("{t:.6},{:.3}\n", v / RPM);
        }
        std::fs::write(dir.join(name), s).unwrap();
    }
}

/// Issue 25, part 4: a time that does not increase, or a sample that is not finite, is named
/// by its sample (the record's data row) and its values, not only "time = not increasing".
#[test]
fn bad_samples_are_named_by_their_row() {
    let t = [0.0, 0.1, 0.1, 0.3];
    let e = speed_from_samples(&t, &[100.0, 99.0, 98.0, 97.0], 1).unwrap_err().to_string();
    assert!(e.contains("time of sample 3 (data row 3) = 0.1 s") && e.contains("after the sample before's 0.1 s"), "{e}");
    let e = speed_from_samples(&[0.0, 0.1, 0.2], &[100.0, f64::NAN, 98.0], 1).unwrap_err().to_string();
    assert!(e.contains("sample 2 (data row 2) is not finite"), "{e}");
}
