//! `identify::slow_roll_trace` (thesis §4.7, Figure 24): closed forms, the keyphasor's edge
//! cases, and the round trip through a bbsim slow roll of the thesis rig with a known trace.

use std::f64::consts::TAU;

use bbsim_core::identify::{keyphasor_pulses, slow_roll_trace, IdentifyError, SlowRollOptions};
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

mod common;
use common::noise::Gauss;

/// The known trace: 8 µm 1×, 4 µm 2× at 30°, 3 µm 3× at 40° (zero mean).
fn truth(theta: f64) -> f64 {
    8e-6 * theta.cos()
        + 4e-6 * (2.0 * theta - 30f64.to_radians()).cos()
        + 3e-6 * (3.0 * theta - 40f64.to_radians()).cos()
}

/// The bin average of `truth` over [θ − w/2, θ + w/2] (each harmonic k scaled by sinc(k·w/2)).
fn truth_binned(theta: f64, w: f64) -> f64 {
    let s = |k: f64| (k * w / 2.0).sin() / (k * w / 2.0);
    8e-6 * s(1.0) * theta.cos()
        + 4e-6 * s(2.0) * (2.0 * theta - 30f64.to_radians()).cos()
        + 3e-6 * s(3.0) * (3.0 * theta - 40f64.to_radians()).cos()
}

/// A keyphasor from the rotor angle θ (cw: θ decreases): 5 V for 20° after each mark, its
/// rising edge a ramp over two samples' angle so that the half-height instant is exact.
fn keyphasor(theta: &[f64], spin_sign: f64) -> Vec<f64> {
    let step = theta.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    theta
        .iter()
        .map(|&th| {
            let past = (spin_sign * th + TAU * 0.5).rem_euclid(TAU) - TAU * 0.5; // angle past the mark
            if past < 20f64.to_radians() {
                5.0 * (past / (2.0 * step) + 0.5).clamp(0.0, 1.0)
            } else {
                0.0
            }
        })
        .collect()
}

/// Closed form: a trace on a rotor at steady deceleration, no noise, clockwise: the bins
/// reproduce the bin-averaged truth to 0.02 µm (the samples in a bin are not centred on it:
/// at most half a sample's angle, 0.003 rad, times the slope, ≤ 25 µm/rad, on one revolution,
/// averaging out over the 11), the repeatability is ~0, the 1× is 8 µm at 0°.
#[test]
fn steady_deceleration_closed_form() {
    let (w0, a, fs) = (12.0, -0.5, 2000.0);
    let t: Vec<f64> = (0..(8.0 * fs) as usize).map(|i| i as f64 / fs).collect();
    let theta: Vec<f64> = t.iter().map(|t| -(w0 * t + 0.5 * a * t * t)).collect();
    let m: Vec<f64> = theta.iter().map(|&th| truth(th)).collect();
    let kp = keyphasor(&theta, -1.0);
    let o = SlowRollOptions { spin_sign: -1.0, ..SlowRollOptions::default() };
    let s = slow_roll_trace(&t, &m, &kp, &o).unwrap();
    // 80 rad: marks at 2π·1 … 2π·12 (the one at t = 0 is no rising edge): 11 revolutions
    assert_eq!(s.revolutions, 11);
    let w = TAU / 72.0;
    for (th, v) in s.angles.iter().zip(&s.offsets) {
        assert!((v - truth_binned(*th, w)).abs() < 0.02e-6, "θ {th}: {v} vs {}", truth_binned(*th, w));
    }
    assert!(s.repeatability < 0.02e-6, "{}", s.repeatability); // the same sampling, per revolution
    assert!((s.first_harmonic.amplitude - 8e-6).abs() < 0.01e-6, "{:?}", s.first_harmonic);
    assert!(s.first_harmonic.phase.abs() < 1e-3, "{:?}", s.first_harmonic);
    // --remove-1x takes it out
    let r = slow_roll_trace(&t, &m, &kp, &SlowRollOptions { remove_1x: true, ..o }).unwrap();
    for (th, v) in r.angles.iter().zip(&r.offsets) {
        let expect = truth_binned(*th, w) - 8e-6 * (w / 2.0).sin() / (w / 2.0) * th.cos();
        assert!((v - expect).abs() < 0.02e-6);
    }
    // the spin sign matters: read as counter-clockwise the trace is mirrored
    let ccw = slow_roll_trace(&t, &m, &kp, &SlowRollOptions { spin_sign: 1.0, ..o }).unwrap();
    assert!(ccw.offsets.iter().zip(&s.offsets).any(|(a, b)| (a - b).abs() > 1e-6));
}

/// A missed pulse: the long revolution is split (warned) and the trace is as without the miss;
/// fewer than 3 revolutions, a constant keyphasor, too many bins: errors.
#[test]
fn keyphasor_edge_cases() {
    let fs = 2000.0;
    let t: Vec<f64> = (0..(4.7 * fs) as usize).map(|i| i as f64 / fs).collect();
    // 1 rev/s, ccw, marks at 0.30025 s, 1.30025 s, … (between samples: no sample on a bin edge)
    let theta: Vec<f64> = t.iter().map(|t| TAU * (t - 0.30025)).collect();
    let m: Vec<f64> = theta.iter().map(|&th| truth(th)).collect();
    let mut kp = keyphasor(&theta, 1.0);
    let o = SlowRollOptions::default();
    let full = slow_roll_trace(&t, &m, &kp, &o).unwrap();
    assert_eq!(full.revolutions, 4);
    // drop the pulse at 2.3 s
    for (v, ti) in kp.iter_mut().zip(&t) {
        if (2.2..2.4).contains(ti) {
            *v = 0.0;
        }
    }
    let p = keyphasor_pulses(&t, &kp).unwrap();
    assert_eq!(p.inserted, vec![2]);
    assert!((p.times[2] - 2.30025).abs() < 1e-9, "{:?}", p.times);
    assert!(p.warnings[0].contains("2.00× its neighbours"), "{:?}", p.warnings);
    let s = slow_roll_trace(&t, &m, &kp, &o).unwrap();
    assert_eq!(s.revolutions, 4);
    let d = s.offsets.iter().zip(&full.offsets).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(d < 1e-15, "{d}");
    assert!(!s.warnings.is_empty());
    // 2 revolutions only
    let n = (2.5 * fs) as usize;
    let e = slow_roll_trace(&t[..n], &m[..n], &keyphasor(&theta[..n], 1.0), &o).unwrap_err();
    assert!(matches!(e, IdentifyError::TooFewPoints { needed: 3, got: 2, .. }), "{e}");
    let e = slow_roll_trace(&t, &m, &vec![1.0; t.len()], &o).unwrap_err();
    assert!(e.to_string().contains("constant"), "{e}");
    let e = slow_roll_trace(&t, &m, &keyphasor(&theta, 1.0), &SlowRollOptions { bins: 5000, ..o }).unwrap_err();
    assert!(e.to_string().contains("fewer bins"), "{e}");
}

/// The thesis rig in slow roll: the AMBs off at 50 ms and the rotor held by two stiff
/// supports (2e7 N/m, 2 000 N·s/m at the bearings: a rotor turning in its bearings, as the
/// thesis' delevitated slow roll; levitated, the controller would act on the run-out it reads
/// and move the rotor by more than it), from 120 r/min coasting down by windage to ~88 r/min
/// (clockwise: the keyphasor's angle interpolation follows the deceleration). The trace
/// acts on amb1's x probe; θ = −∫|Ω|dt from the record's speed, 1 µm RMS probe noise.
fn slow_roll() -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let sets: Vec<String> = [
        "event.drop_speed=\"120 rpm\"",
        "event.failure_time=\"0.05 s\"",
        "event.end_time=\"6.3 s\"",
        "solver.sample_rate=\"2 kHz\"",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let mut text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap();
    text +=
        "\n[[supports]]\nz = \"15 mm\"\nkxx = 2e7\ncxx = 2000\n\n[[supports]]\nz = \"535 mm\"\nkxx = 2e7\ncxx = 2000\n";
    text += "\n[[runout]]\nstation = \"sensor1\"\nacts_on = \"sensor\"\nprobe = \"x\"\n\
             harmonics = [{ order = 1, amplitude = \"8 um\" }, { order = 2, amplitude = \"4 um\", phase = \"30 deg\" }, \
             { order = 3, amplitude = \"3 um\", phase = \"40 deg\" }]\n";
    let model = parse_model(&text, "slow roll").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let col = |n: &str| ch.iter().position(|c| c == n).unwrap();
    let (it, iw, ix) = (col("t_s"), col("rotor_speed_rpm"), col("amb1_sensor_x_m"));
    let mut rows = Vec::new();
    sim.run(|r| rows.push([r[it], r[iw], r[ix]]), |_, _| {}).unwrap();
    let (mut t, mut theta, mut x) = (Vec::new(), Vec::new(), Vec::new());
    let mut th = 0.0;
    for (i, r) in rows.iter().enumerate() {
        if i > 0 {
            let p = rows[i - 1];
            th -= 0.5 * (p[1] + r[1]) * TAU / 60.0 * (r[0] - p[0]);
        }
        // the record from 0.3 s (the coils have let go)
        if r[0] >= 0.3 {
            t.push(r[0]);
            theta.push(th);
            x.push(r[2]);
        }
    }
    (t, theta, x)
}

/// Round trip: over 5 noise seeds each bin within 4σ (the pooled σ) of the bin-averaged truth
/// (72 bins: a 4σ excursion somewhere has 0.5 % odds), the RMS error below half the stated
/// repeatability (σ = repeatability/√revolutions: a single bin may exceed the repeatability,
/// at ~3σ, once in ~400 bins), the normalised RMS error 0.7–1.3, and the mean error over the seeds per bin within 4σ/√5 (unbiased).
#[test]
fn round_trip_thesis_rig() {
    let (t, theta, x0) = slow_roll();
    let kp = keyphasor(&theta, -1.0);
    let o = SlowRollOptions { spin_sign: -1.0, ..SlowRollOptions::default() };
    // noise-free: the rotor's own motion and the angle from the integrated speed are below 0.02 µm
    let clean = slow_roll_trace(&t, &x0, &kp, &o).unwrap();
    let w = TAU / 72.0;
    let err = |s: &bbsim_core::identify::SlowRoll| -> Vec<f64> {
        s.angles.iter().zip(&s.offsets).map(|(th, v)| v - truth_binned(*th, w)).collect()
    };
    let e0 = err(&clean).iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(e0 < 0.02e-6, "noise-free error {e0}");
    assert!(clean.revolutions >= 9, "{}", clean.revolutions);
    let mut sum = vec![0.0; 72];
    let mut sig = vec![0.0; 72];
    for seed in 0..5u64 {
        let mut g = Gauss(77 + seed);
        let x: Vec<f64> = x0.iter().map(|v| v + 1e-6 * g.next()).collect();
        let s = slow_roll_trace(&t, &x, &kp, &o).unwrap();
        let e = err(&s);
        let z: Vec<f64> = e.iter().map(|e| e / s.offset_std).collect();
        assert!(z.iter().all(|z| z.abs() < 4.0), "seed {seed}: {z:?}");
        let rms = (z.iter().map(|z| z * z).sum::<f64>() / 72.0).sqrt();
        let rms_e = (e.iter().map(|e| e * e).sum::<f64>() / 72.0).sqrt();
        assert!(rms_e < 0.5 * s.repeatability, "seed {seed}: RMS error {rms_e} vs repeatability {}", s.repeatability);
        assert!((0.7..1.3).contains(&rms), "seed {seed}: normalised RMS error {rms}");
        // ~14 samples per bin and revolution: the repeatability is 1 µm/√14 ≈ 0.27 µm
        assert!((0.2e-6..0.35e-6).contains(&s.repeatability), "{}", s.repeatability);
        for j in 0..72 {
            sum[j] += e[j];
            sig[j] = s.offset_std;
        }
    }
    for j in 0..72 {
        assert!((sum[j] / 5.0).abs() < 4.0 * sig[j] / 5f64.sqrt(), "bin {j}: bias {}", sum[j] / 5.0);
    }
}
