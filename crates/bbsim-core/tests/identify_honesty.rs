//! The identifications' honesty suite (issue 25, part 3): seeded synthetic records with a known
//! truth, one set per `bbsim identify` subcommand (clearance, friction, windage,
//! bearing-friction, unbalance, runout). For each scenario the honesty z = (estimate − truth)/σ
//! over the seeds must have an RMS in [0.5, 2], **or** every result that misses by more than 3σ
//! must carry a warning: a stated σ that cannot be trusted is never silent. Scenarios with
//! white noise and the matching law must also pass without warnings (in at most 10 % of the
//! seeds, a false alarm).
//!
//! The first content is the table of failures: points pulled inside the clearance,
//! spikes, correlated noise, a drift, a glitch, a tach ripple, a missing constant term.

use std::f64::consts::TAU;

use bbsim_core::identify::coast::{speed_from_samples, SpeedRecord};
use bbsim_core::identify::unbalance::{fit_unbalance, synchronous_orbit, ForceBalance, SpeedPoint};
use bbsim_core::identify::{
    fit_circle, fit_coast_down, friction_factor, slow_roll_trace, steady_deceleration, CoastTerms, IdentifyError,
    SlowRollOptions,
};
use bbsim_core::model::amb::AmbModel;

mod common;
use common::noise::Gauss;

const SEEDS: u64 = 30;

/// One result: its z and whether it was warned.
#[derive(Clone, Copy)]
struct Outcome {
    z: f64,
    warned: bool,
}

/// The suite's rule (module docs); `clean`: the white-noise, matching-law scenarios, which must
/// also be honest and quiet. Prints the scenario's line for the record.
fn judge(name: &str, clean: bool, out: &[Outcome]) {
    let rms = (out.iter().map(|o| o.z * o.z).sum::<f64>() / out.len() as f64).sqrt();
    let warned = out.iter().filter(|o| o.warned).count();
    let silent_misses = out.iter().filter(|o| o.z.abs() > 3.0 && !o.warned).count();
    eprintln!("honesty {name:<58} RMS z {rms:8.2}, warned {warned:2}/{}, silent > 3σ {silent_misses}", out.len());
    if clean {
        assert!((0.5..=2.0).contains(&rms), "{name}: RMS z {rms:.2} outside [0.5, 2] on white noise");
        assert!(warned * 10 <= out.len(), "{name}: {warned} of {} clean results warned", out.len());
    } else {
        assert!(
            (0.5..=2.0).contains(&rms) || silent_misses == 0,
            "{name}: RMS z {rms:.2} and {silent_misses} results more than 3σ off without a warning"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// clearance: the rotor pushed round the clearance (§4.2), R = 268 µm about (20, −15) µm

const R: f64 = 268e-6;
const CENTRE: [f64; 2] = [20e-6, -15e-6];
const NOISE: f64 = 1e-6;

/// 400 points once round in record order, the radius's error `dr(i, g)` added to each.
fn pushed(seed: u64, mut dr: impl FnMut(usize, &mut Gauss) -> f64) -> (Vec<f64>, Vec<f64>) {
    let mut g = Gauss(seed * 7919 + 1);
    (0..400)
        .map(|i| {
            let phi = TAU * i as f64 / 400.0;
            let r = R + dr(i, &mut g);
            (CENTRE[0] + r * phi.cos(), CENTRE[1] + r * phi.sin())
        })
        .unzip()
}

fn clearance(name: &str, clean: bool, robust: bool, dr: impl Fn(usize, &mut Gauss) -> f64) {
    let out: Vec<Outcome> = (1..=SEEDS)
        .map(|seed| {
            let (x, y) = pushed(seed, &dr);
            let f = fit_circle(&x, &y, robust).unwrap();
            Outcome { z: (f.radius - R) / f.radius_std, warned: !f.warnings.is_empty() }
        })
        .collect();
    judge(name, clean, &out);
}

#[test]
fn clearance_honesty() {
    clearance("clearance, white noise", true, false, |_, g| NOISE * g.next());
    clearance("clearance, white noise, --robust", true, true, |_, g| NOISE * g.next());
    let inside = |i: usize, g: &mut Gauss| {
        let pull = g.uniform();
        NOISE * g.next() - if (i * 37) % 100 < 20 { 10e-6 + 50e-6 * pull } else { 0.0 }
    };
    clearance("clearance, 20 % of points 10–60 µm inside", false, false, inside);
    clearance("clearance, 20 % of points 10–60 µm inside, --robust", false, true, inside);
    let spikes =
        |i: usize, g: &mut Gauss| NOISE * g.next() + if i % 20 == 3 { 30e-6 * g.uniform() + 10e-6 } else { 0.0 };
    clearance("clearance, 5 % outward spikes", false, false, spikes);
    clearance("clearance, 5 % outward spikes, --robust", false, true, spikes);
    // AR(1) of ρ = 0.98 with a marginal σ of 1 µm: one state per seed
    for robust in [false, true] {
        let out: Vec<Outcome> = (1..=SEEDS)
            .map(|seed| {
                let mut e = 0.0;
                let (x, y) = pushed(seed, |_, g| {
                    e = 0.98 * e + (1.0f64 - 0.98 * 0.98).sqrt() * NOISE * g.next();
                    e
                });
                let f = fit_circle(&x, &y, robust).unwrap();
                Outcome { z: (f.radius - R) / f.radius_std, warned: !f.warnings.is_empty() }
            })
            .collect();
        judge(&format!("clearance, AR(1) noise ρ 0.98{}", if robust { ", --robust" } else { "" }), false, &out);
    }
    clearance("clearance, a 10 µm drift of the radius over the record", false, false, |i, g| {
        NOISE * g.next() + 10e-6 * (i as f64 / 400.0 - 0.5)
    });
    clearance("clearance, one sample glitched to 10 mm", false, false, |i, g| {
        NOISE * g.next() + if i == 123 { 10e-3 } else { 0.0 }
    });
    // the robust fit is not captured by the glitch: it is honest, not merely warned
    let out: Vec<Outcome> = (1..=SEEDS)
        .map(|seed| {
            let (x, y) = pushed(seed, |i, g| NOISE * g.next() + if i == 123 { 10e-3 } else { 0.0 });
            let f = fit_circle(&x, &y, true).unwrap();
            assert_eq!(f.rejected, 1, "the glitch alone is rejected: {:?}", f.warnings);
            Outcome { z: (f.radius - R) / f.radius_std, warned: false }
        })
        .collect();
    judge("clearance, one sample glitched to 10 mm, --robust", true, &out);
}

// ---------------------------------------------------------------------------------------------
// friction: a slow drop into locked races (§4.3), the steady slide of the rig's rotor

const MASS: f64 = 7.0;
const INERTIA: f64 = 5.8e-3;
const JOURNAL: f64 = 12.2e-3;
const MU: f64 = 0.204;

/// The slide's deceleration for μ (the friction-angle form that `friction_factor` inverts).
fn slide() -> f64 {
    MU * MASS * 9.81 * JOURNAL / (INERTIA * (1.0 + MU * MU).sqrt())
}

/// A 1 kHz speed signal: held at 31.4 rad/s for 0.2 s, then the slide; `err(t, ω, θ, g)` is the
/// measurement's error.
fn locked_drop(seed: u64, mut err: impl FnMut(f64, f64, f64, &mut Gauss) -> f64) -> SpeedRecord {
    let mut g = Gauss(seed * 104_729 + 3);
    let alpha = slide();
    let (w0, t0) = (31.4, 0.2);
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-3).collect();
    let omega: Vec<f64> = t
        .iter()
        .map(|&x| {
            let (w, theta) =
                if x < t0 { (w0, w0 * x) } else { (w0 - alpha * (x - t0), w0 * x - 0.5 * alpha * (x - t0).powi(2)) };
            w + err(x, w, theta, &mut g)
        })
        .collect();
    speed_from_samples(&t, &omega, 1).unwrap()
}

fn friction(name: &str, clean: bool, err: impl Fn(f64, f64, f64, &mut Gauss) -> f64) {
    let out: Vec<Outcome> = (1..=SEEDS)
        .map(|seed| {
            let rec = locked_drop(seed, &err);
            match steady_deceleration(&rec, None, None) {
                Ok(s) => {
                    let f = friction_factor(s.deceleration, s.std, INERTIA, JOURNAL, MASS * 9.81).unwrap();
                    Outcome { z: (f.mu - MU) / f.mu_std, warned: !s.warnings.is_empty() }
                }
                // no window found is an answer that says so: not a silent miss
                Err(IdentifyError::NoValidWindow { .. }) => Outcome { z: 0.0, warned: true },
                Err(e) => panic!("{name}: {e}"),
            }
        })
        .collect();
    judge(name, clean, &out);
}

#[test]
fn friction_honesty() {
    friction("friction, white noise 0.05 rad/s", true, |_, _, _, g| 0.05 * g.next());
    // a once-per-revolution ripple of the pickup, 0.5 % of the speed, and its noise
    friction("friction, once-per-revolution tach ripple 0.5 %", false, |_, w, th, g| {
        0.005 * w * th.sin() + 0.05 * g.next()
    });
    // (a drift of the pickup's gain linear in time is a change of the slope itself: no residual
    // shows it, and no suite can ask for a warning)
}

// ---------------------------------------------------------------------------------------------
// coast-downs (§4.5, §4.6): dω/dt = −(a + b·ω + c·ω²)·S(ω/ω_t) − known(ω), integrated by RK4
// on a 0.1 ms grid and sampled at 100 Hz

const TS: f64 = 0.1;

fn coast(seed: u64, law: [f64; 3], known: &dyn Fn(f64) -> f64, w0: f64, duration: f64, noise: &dyn Fn(f64) -> f64) -> SpeedRecord {
    let [a, b, c] = law;
    let rhs = |w: f64| -(a + b * w + c * w * w) * bbsim_core::contact::smooth_sign(w, TS) + known(w);
    let mut g = Gauss(seed * 15_485_863 + 5);
    let (mut w, h) = (w0, 1e-4);
    let (mut t, mut om) = (Vec::new(), Vec::new());
    let per = 100;
    let steps = (duration / h).round() as usize;
    for k in 0..=steps {
        if k % per == 0 {
            t.push(k as f64 * h);
            om.push(w + noise(w) * g.next());
        }
        let k1 = rhs(w);
        let k2 = rhs(w + 0.5 * h * k1);
        let k3 = rhs(w + 0.5 * h * k2);
        let k4 = rhs(w + h * k3);
        w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    SpeedRecord { t, omega: om, warnings: Vec::new() }
}

/// z of each fitted term against the truth; a term left out is not judged. White noise of
/// 0.05 rad/s.
fn coast_case(
    name: &str,
    clean: bool,
    law: [f64; 3],
    fit: [bool; 3],
    known: &dyn Fn(f64) -> f64,
    w0: f64,
    duration: f64,
) {
    coast_noise_case(name, clean, law, fit, known, w0, duration, &|_| 0.05)
}

#[allow(clippy::too_many_arguments)]
fn coast_noise_case(
    name: &str,
    clean: bool,
    law: [f64; 3],
    fit: [bool; 3],
    known: &dyn Fn(f64) -> f64,
    w0: f64,
    duration: f64,
    noise: &dyn Fn(f64) -> f64,
) {
    for (k, term) in ["a", "b", "c"].iter().enumerate() {
        if !fit[k] {
            continue;
        }
        let out: Vec<Outcome> = (1..=SEEDS)
            .map(|seed| {
                let rec = coast(seed, law, known, w0, duration, noise);
                let terms = CoastTerms { fit, transition_speed: TS };
                let f = fit_coast_down(&rec, terms, Some(known), None).unwrap();
                Outcome {
                    z: (f.coefficients[k] - law[k]) / f.std[k].max(f64::MIN_POSITIVE),
                    warned: !f.warnings.is_empty(),
                }
            })
            .collect();
        judge(&format!("{name}: {term}"), clean, &out);
    }
}

#[test]
fn windage_honesty() {
    let none = |_: f64| 0.0;
    // the default form, linear-quadratic: α = −(b·ω + c·ω²)
    coast_case("windage, default form, white noise", true, [0.0, 0.02, 2e-5], [false, true, true], &none, 1000.0, 60.0);
    // the same form on a law with a constant term (eddy currents or a seal's rub)
    coast_case(
        "windage, default form on a law with a constant term",
        false,
        [2.0, 0.02, 2e-5],
        [false, true, true],
        &none,
        1000.0,
        60.0,
    );
    // the quadratic form on it fits
    coast_case(
        "windage, quadratic form, white noise",
        true,
        [2.0, 0.02, 2e-5],
        [true, true, true],
        &none,
        1000.0,
        60.0,
    );    // a once-per-revolution pickup's trigger jitter: the speed's error grows as ω² (0.01 rad/s
    // at 50 rad/s, 4 rad/s at 1 000)
    coast_noise_case(
        "windage, quadratic form, a pickup's jitter (noise ∝ ω²)",
        false,
        [2.0, 0.02, 2e-5],
        [true, true, true],
        &none,
        1000.0,
        60.0,
        &|w| 4e-6 * w * w,
    );
}

#[test]
fn bearing_friction_honesty() {
    // the windage known, the bearings' drag a + b·ω (degree 1)
    let windage = |w: f64| -(0.02 * w + 2e-5 * w * w);
    coast_case(
        "bearing-friction, degree 1, white noise",
        true,
        [5.0, 0.05, 0.0],
        [true, true, false],
        &windage,
        600.0,
        40.0,
    );
    // degree 1 on a drag with a quadratic part
    coast_case(
        "bearing-friction, degree 1 on a drag with a ω² part",
        false,
        [5.0, 0.05, 1e-4],
        [true, true, false],
        &windage,
        600.0,
        40.0,
    );
}

// ---------------------------------------------------------------------------------------------
// unbalance (§4.4): linear AMBs (the force balance 4.3 is then exact for a massless rotor), the
// orbit A = Ω²·u/Z(Ω), 2 µm probe noise, 3 s per speed at 5 kHz

const ME: f64 = 163e-6;

fn orbit_record(seed: u64, rpm: f64, amb: &AmbModel, noise: f64) -> bbsim_core::identify::unbalance::SyncOrbit {
    let w = rpm * TAU / 60.0;
    let z = bbsim_core::identify::unbalance::amb_dynamic_stiffness(amb, w);
    let a = faer::c64::new(ME * w * w, 0.0) / z;
    let mut g = Gauss(seed * 32_452_843 + rpm as u64);
    let t: Vec<f64> = (0..15_000).map(|k| k as f64 / 5000.0).collect();
    let theta: Vec<f64> = t.iter().map(|&x| w * x).collect();
    let x: Vec<f64> = theta.iter().map(|&th| (a * faer::c64::new(th.cos(), th.sin())).re + noise * g.next()).collect();
    let y: Vec<f64> = theta.iter().map(|&th| (a * faer::c64::new(th.cos(), th.sin())).im + noise * g.next()).collect();
    synchronous_orbit("plane", &t, &x, &y, &theta, &vec![true; t.len()]).unwrap()
}

#[test]
fn unbalance_honesty() {
    let amb = AmbModel::Linear { stiffness: 2e5, damping: 200.0 };
    let balance = ForceBalance::AmbForce(vec![amb.clone()]);
    let speeds = [600.0, 900.0, 1200.0, 1500.0, 1800.0];
    let out: Vec<Outcome> = (1..=SEEDS)
        .map(|seed| {
            let points: Vec<SpeedPoint> = speeds
                .iter()
                .map(|&rpm| {
                    let o = orbit_record(seed, rpm, &amb, 2e-6);
                    SpeedPoint {
                        label: format!("{rpm} rpm"),
                        speed: o.speed,
                        orbits: vec![o.forward],
                        orbit_std: vec![o.forward_std],
                    }
                })
                .collect();
            let fit = fit_unbalance(&points, &balance).unwrap();
            let p = &fit.planes[0];
            // the AMB-force balance's own warning is about real rotors, not this one
            let warned = fit.warnings.iter().any(|w| !w.contains("neglects the rotor's inertia"));
            Outcome { z: (p.magnitude - ME) / p.magnitude_std, warned }
        })
        .collect();
    judge("unbalance, 5 speeds, white noise", true, &out);
    // one speed given three times: refused, not 164.42 ± 1.4e-14 g·mm
    let o = orbit_record(1, 1200.0, &amb, 2e-6);
    let point = SpeedPoint {
        label: "1200 rpm".into(),
        speed: o.speed,
        orbits: vec![o.forward],
        orbit_std: vec![o.forward_std],
    };
    let three = vec![point.clone(), point.clone(), point];
    let e = fit_unbalance(&three, &balance).unwrap_err();
    assert!(e.to_string().contains("distinct speeds"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// runout (§4.7): a slow roll at 200 r/min with a keyphasor, a 2× and 5× surface pattern

#[test]
fn runout_honesty() {
    let w = 200.0 * TAU / 60.0;
    let fs = 10_000.0;
    let surface = |th: f64| 3e-6 * (2.0 * th).cos() + 1e-6 * (5.0 * th + 0.3).sin();
    let opts = SlowRollOptions { bins: 36, ..SlowRollOptions::default() };
    let mut out = Vec::new();
    for seed in 1..=SEEDS {
        let mut g = Gauss(seed * 49_979_687 + 11);
        let t: Vec<f64> = (0..(fs * 3.0) as usize).map(|k| k as f64 / fs).collect();
        let trace: Vec<f64> = t.iter().map(|&x| 50e-6 + surface(w * x) + 1e-6 * g.next()).collect();
        let kp: Vec<f64> = t.iter().map(|&x| if (w * x).rem_euclid(TAU) < 0.05 { 1.0 } else { 0.0 }).collect();
        let r = slow_roll_trace(&t, &trace, &kp, &opts).unwrap();
        // the truth: the surface averaged over each bin (the trace's bin means), its mean removed
        let width = TAU / opts.bins as f64;
        let truth: Vec<f64> = r
            .angles
            .iter()
            .map(|&c| {
                (0..100).map(|k| surface(c - 0.5 * width + width * (k as f64 + 0.5) / 100.0)).sum::<f64>() / 100.0
            })
            .collect();
        let mean = truth.iter().sum::<f64>() / truth.len() as f64;
        let warned = !r.warnings.is_empty();
        for (j, &o) in r.offsets.iter().enumerate() {
            out.push(Outcome { z: (o - (truth[j] - mean)) / r.offset_std, warned });
        }
    }
    judge("runout, white noise, every bin", true, &out);
}
