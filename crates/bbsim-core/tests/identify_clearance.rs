//! `identify::fit_circle` (thesis §4.2): closed forms, edge cases, and the round trip through a
//! bbsim run of the thesis rig with its rotor pushed round the clearance.

use std::f64::consts::TAU;

use bbsim_core::identify::{fit_circle, IdentifyError};
use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

mod common;
use common::noise::Gauss;

/// Points on a circle at angles `phi` with isotropic noise `sigma`.
fn noisy_circle(c: [f64; 2], r: f64, phi: &[f64], sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut g = Gauss(seed);
    phi.iter().map(|p| (c[0] + r * p.cos() + sigma * g.next(), c[1] + r * p.sin() + sigma * g.next())).unzip()
}

/// Full circle, N points, noise σ: the geometric fit's σ_R → σ/√N and σ_a = σ_b → σ·√(2/N)
/// (Fisher information of evenly spread points). The stated σ agrees with that to 10 %, and
/// over 20 seeds the estimates scatter as stated (their RMS normalised error within 0.6–1.45:
/// √(χ²/20) between its 0.5 % and 99.5 % points, 7.4 and 40, for the radius' 20 samples, a
/// little narrower for the centre's 40) about the truth (the mean within 3σ/√20).
#[test]
fn full_circle_closed_form_and_scatter() {
    let (c, r, sigma, n) = ([20e-6, -15e-6], 290e-6, 2e-6, 400);
    let phi: Vec<f64> = (0..n).map(|i| TAU * i as f64 / n as f64).collect();
    let (mut zr, mut za) = (Vec::new(), Vec::new());
    for seed in 1..=20 {
        let (x, y) = noisy_circle(c, r, &phi, sigma, seed);
        let f = fit_circle(&x, &y, false).unwrap();
        let sr = sigma / (n as f64).sqrt();
        assert!((f.radius_std / sr - 1.0).abs() < 0.1, "σ_R {} vs {sr}", f.radius_std);
        assert!((f.centre_std[0] / (sr * 2f64.sqrt()) - 1.0).abs() < 0.1, "σ_a {}", f.centre_std[0]);
        assert!((f.rms_residual / sigma - 1.0).abs() < 0.1, "rms {}", f.rms_residual);
        assert!(f.arc_deg > 355.0 && f.warnings.is_empty(), "{}° {:?}", f.arc_deg, f.warnings);
        zr.push((f.radius - r) / f.radius_std);
        za.push((f.centre[0] - c[0]) / f.centre_std[0]);
        za.push((f.centre[1] - c[1]) / f.centre_std[1]);
    }
    for z in [&zr, &za] {
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
        assert!(mean.abs() < 3.0 / (z.len() as f64).sqrt(), "bias {mean} σ");
        assert!((0.6..1.45).contains(&rms), "scatter {rms} σ: {z:?}");
    }
}

/// A 60° arc: warned (the arc reported), the radius still within its (large) σ; the algebraic
/// fit alone is biased on such an arc, the geometric one is not.
#[test]
fn short_arc_is_warned() {
    let (c, r) = ([0.0, 0.0], 290e-6);
    let phi: Vec<f64> = (0..200).map(|i| -1.9 + 1.047 * i as f64 / 199.0).collect();
    let (x, y) = noisy_circle(c, r, &phi, 2e-6, 5);
    let f = fit_circle(&x, &y, false).unwrap();
    assert!((f.arc_deg - 60.0).abs() < 1.5, "{}", f.arc_deg);
    assert!(f.warnings.iter().any(|w| w.contains("only 59°") && w.contains("poorly determined")), "{:?}", f.warnings);
    assert!((f.radius - r).abs() < 3.0 * f.radius_std, "{} ± {}", f.radius, f.radius_std);
    assert!(f.radius_std > 10.0 * 2e-6 / (200f64).sqrt(), "a short arc's σ_R is large: {}", f.radius_std);
}

/// 5 % outliers 60 µm outside the circle (probe glitches): the plain fit is pulled off by many
/// σ, the robust one rejects them and recovers the circle within 3σ.
#[test]
fn robust_fit_rejects_outliers() {
    let (c, r, n) = ([20e-6, -15e-6], 290e-6, 400);
    let phi: Vec<f64> = (0..n).map(|i| TAU * i as f64 / n as f64).collect();
    let (mut x, mut y) = noisy_circle(c, r, &phi, 2e-6, 11);
    for i in (0..n).filter(|i| i % 20 == 3) {
        x[i] += 60e-6 * phi[i].cos();
        y[i] += 60e-6 * phi[i].sin();
    }
    let plain = fit_circle(&x, &y, false).unwrap();
    let robust = fit_circle(&x, &y, true).unwrap();
    let off = |f: &bbsim_core::identify::CircleFit| {
        [(f.radius - r) / f.radius_std, (f.centre[0] - c[0]) / f.centre_std[0], (f.centre[1] - c[1]) / f.centre_std[1]]
    };
    // the plain fit's own σ grows with the outliers: measure its error in the robust σ
    assert!((plain.radius - r).abs() > 10.0 * robust.radius_std, "plain {:?}", off(&plain));
    assert!(off(&robust).iter().all(|z| z.abs() < 3.0), "robust {:?}", off(&robust));
    assert_eq!(robust.rejected, 20, "{:?}", robust.warnings);
    assert!((robust.rms_residual / 2e-6 - 1.0).abs() < 0.15);
}

#[test]
fn too_few_and_collinear_points_are_errors() {
    let e = fit_circle(&[0.0, 1.0, 0.0, -1.0], &[1.0, 0.0, -1.0, 0.0], false).unwrap_err();
    assert_eq!(e, IdentifyError::TooFewPoints { what: "clearance circle fit".into(), needed: 5, got: 4 });
    let t: Vec<f64> = (0..10).map(f64::from).collect();
    let y: Vec<f64> = t.iter().map(|v| 2.0 * v + 1.0).collect();
    assert!(matches!(fit_circle(&t, &y, false), Err(IdentifyError::Degenerate { .. })));
    assert!(matches!(fit_circle(&[1.0; 6], &[2.0; 6], false), Err(IdentifyError::Degenerate { .. })));
    assert!(matches!(fit_circle(&[0.0, 1.0, f64::NAN, 3.0, 4.0], &[0.0; 5], true), Err(IdentifyError::Invalid { .. })));
    assert!(matches!(fit_circle(&[0.0; 5], &[0.0; 6], false), Err(IdentifyError::Invalid { .. })));
}

/// The thesis rig, AMBs off at 20 ms, no spin: a 100 N load at the Pelton wheel rotating
/// counter-clockwise at 1 Hz pushes the rotor round both bearings (50 N each, more than the
/// 35 N of gravity on each, so it never leaves the wall). The probe at bb1 reads the rotor's
/// position in the machine frame (the channel bb1_x_m is relative to the bearing centre: the
/// offset is added back), 2 s after 0.5 s of settling, 500 Hz. The contact is stiffened to
/// 1e10 N/m so that its deflection F/K (≤ 0.009 µm) is 7× below the radius' σ (0.06 µm); at the
/// rig's 1e8 N/m it would be 0.5 µm (pass `--deflection` then).
pub fn pushed_round(offset_um: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let sets: Vec<String> = [
        "event.drop_speed=\"0 rpm\"".to_string(),
        "event.failure_time=\"0.02 s\"".into(),
        "event.end_time=\"2.5 s\"".into(),
        "solver.sample_rate=\"500 Hz\"".into(),
        format!("backup_bearings[0].offset=[\"{} um\", \"{} um\"]", offset_um[0], offset_um[1]),
        "backup_bearings[0].friction=0.05".into(),
        "backup_bearings[1].friction=0.05".into(),
        "backup_bearings[0].stiffness=\"1e10 N/m\"".into(),
        "backup_bearings[1].stiffness=\"1e10 N/m\"".into(),
    ]
    .into();
    let mut text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap();
    text +=
        "\n[[loads]]\nz = \"275 mm\"\nforce = [\"100 N\", \"100 N\"]\nfrequency = \"1 Hz\"\nphase_y = \"-90 deg\"\n";
    let model = parse_model(&text, "pushed").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let col = |n: &str| ch.iter().position(|c| c == n).unwrap();
    let (it, ix, iy, ip) = (col("t_s"), col("bb1_x_m"), col("bb1_y_m"), col("bb1_penetration_m"));
    let (mut x, mut y) = (Vec::new(), Vec::new());
    sim.run(
        |r| {
            if r[it] >= 0.5 {
                assert!(r[ip] > 0.0 && r[ip] < 1e-8, "in contact, deflection below 0.01 µm: {}", r[ip]);
                x.push(r[ix] + offset_um[0] * 1e-6);
                y.push(r[iy] + offset_um[1] * 1e-6);
            }
        },
        |_, _| {},
    )
    .unwrap();
    (x, y)
}

/// Round trip: 290 µm and the offset (20, −15) µm recovered from 1 000 points with 2 µm RMS
/// probe noise, each seed within 3σ, unbiased over 8 seeds (the mean within 3σ/√8, σ as
/// stated: the deflection's 0.006 µm mean is the only systematic error, 0.1σ).
#[test]
fn round_trip_thesis_rig() {
    let offset = [20.0, -15.0];
    let (x0, y0) = pushed_round(offset);
    assert!(x0.len() >= 1000, "{}", x0.len());
    let clean = fit_circle(&x0, &y0, false).unwrap();
    assert!((clean.radius - 290e-6).abs() < 0.01e-6, "noise-free: {}", clean.radius);
    let mut g = Gauss(99);
    let mut z = [Vec::new(), Vec::new(), Vec::new()];
    for seed in 0..8 {
        g.0 = 1000 + seed;
        let x: Vec<f64> = x0.iter().map(|v| v + 2e-6 * g.next()).collect();
        let y: Vec<f64> = y0.iter().map(|v| v + 2e-6 * g.next()).collect();
        let f = fit_circle(&x, &y, false).unwrap();
        let e = [
            (f.radius - 290e-6) / f.radius_std,
            (f.centre[0] - 20e-6) / f.centre_std[0],
            (f.centre[1] + 15e-6) / f.centre_std[1],
        ];
        assert!(e.iter().all(|v| v.abs() < 3.0), "seed {seed}: {e:?} σ, {f:?}");
        assert!(f.radius_std < 0.1e-6 && f.radius_std > 0.05e-6, "σ_R {}", f.radius_std);
        for k in 0..3 {
            z[k].push(e[k]);
        }
    }
    for zk in &z {
        let mean = zk.iter().sum::<f64>() / 8.0;
        assert!(mean.abs() < 3.0 / 8f64.sqrt(), "bias {mean} σ: {zk:?}");
    }
}
