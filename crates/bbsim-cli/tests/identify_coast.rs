//! `bbsim identify friction | windage | bearing-friction` on the example records of
//! examples/identify/coast/ (made by bbsim from known parameters: see
//! crates/bbsim-core/tests/identify_coast.rs `write_example_records`): the JSON gives the known
//! values back within 3σ, --apply writes a valid model, and the edge cases are clear errors.

use std::path::{Path, PathBuf};
use std::process::Command;

const IP: &str = "5.74008e-3 kg*m^2";

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify/coast").join(name)
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-idcoast-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bbsim(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().unwrap();
    (o.status.success(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

fn json(args: &[&str]) -> serde_json::Value {
    let (ok, out, err) = bbsim(args);
    assert!(ok, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

/// μ = 0.204 on both locked bearings; the fit gives 0.2100 ± 0.0007: the 3 % excess of the
/// rotor's rocking in the bush (crates/bbsim-core/tests/identify_coast.rs), within 3× the total
/// σ (0.0070, with the method uncertainty 0.75·μ³ measured on other drops), and the key goes
/// to both bearings. A window with one reading is a clear error.
#[test]
fn friction_from_a_locked_drop() {
    let d = out_dir("friction");
    let rec = example("locked_drop_300rpm.csv");
    let base = [
        "identify",
        "friction",
        rec.to_str().unwrap(),
        "--inertia",
        IP,
        "--mass",
        "7.07978 kg",
        "--journal-radius",
        "12.221 mm",
        "--windage",
        "thesis",
        "--no-plots",
        "--json",
        "-o",
        d.to_str().unwrap(),
    ];
    let v = json(&[&base[..], &["--pulses-per-rev", "30"]].concat());
    let mu = v["mu"].as_f64().unwrap();
    assert!((mu - 0.204).abs() < 0.04 * 0.204 && v["mu_std"].as_f64().unwrap() > 0.0, "{v}");
    let (method, total) = (v["mu_method_std"].as_f64().unwrap(), v["mu_total_std"].as_f64().unwrap());
    assert!(method > v["mu_std"].as_f64().unwrap() && (mu - 0.204).abs() <= 3.0 * total, "{v}");
    assert_eq!(v["keys"]["backup_bearings[1].friction"].as_str().unwrap(), format!("{mu:.4}"));
    assert_eq!(v["window_s"].as_array().unwrap().len(), 2);
    // a window of 10 ms holds one reading: too few points, naming the file and column
    let (ok, _, err) = bbsim(&[&base[..], &["--pulses-per-rev", "30", "--from", "0.1 s", "--to", "0.11 s"]].concat());
    assert!(!ok && err.contains("usable points") && err.contains("rotor_speed_rpm"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// The rig's own windage (the refit of 4.6: a = 1.351 rad/s², b = 5.949e-3 1/s, c = 1.031e-6
/// 1/rad, ω_t = 50 rad/s) by `--form quadratic`, each within 3σ; --apply onto the thesis rig
/// writes the quadratic windage and warns that the rig's drop speed (4 119 r/min, 431 rad/s) is
/// beyond the measured range (3 000 r/min, 314 rad/s).
#[test]
fn windage_from_a_levitated_coast_down() {
    let d = out_dir("windage");
    let rig = d.join("rig.toml");
    std::fs::write(&rig, bbsim_core::THESIS_RIG_TOML).unwrap();
    let new = d.join("new.toml");
    let rec = example("levitated_coast_down.csv");
    let v = json(&[
        "identify",
        "windage",
        rec.to_str().unwrap(),
        "--inertia",
        IP,
        "--form",
        "quadratic",
        "--json",
        "--no-plots",
        "--apply",
        rig.to_str().unwrap(),
        "-o",
        new.to_str().unwrap(),
    ]);
    for (k, truth) in [("a_rad_s2", 1.351), ("b_per_s", 5.949e-3), ("c_per_rad", 1.031e-6)] {
        let (x, s) = (v["coefficients"][k].as_f64().unwrap(), v["coefficients_std"][k].as_f64().unwrap());
        assert!((x - truth).abs() < 3.0 * s, "{k}: {x} ± {s}, rig {truth}");
    }
    assert_eq!(v["coefficients_covariance"].as_array().unwrap().len(), 3);
    assert_eq!(v["transition_speed_rad_s"].as_f64().unwrap(), 50.0);
    assert!(v["rms_residual_n_m"].as_f64().unwrap() > 0.0 && v["form"].as_str().unwrap().contains("alpha"));
    let w = v["warnings"].to_string();
    assert!(w.contains("beyond the measured range"), "{w}");
    let m = bbsim_core::io::load_model(&new).unwrap();
    assert!(matches!(m.rotor_drag.windage, bbsim_core::model::drag::Windage::Quadratic { .. }));
    std::fs::remove_dir_all(&d).ok();
}

/// The rig's own sleeved coast-down: the bearings' rotor-level torque is the rig's Palmgren race
/// drag at the static load referred to the rotor, 2.397e-3 N·m, speed independent
/// (crates/bbsim-core/tests/identify_coast.rs `bearing_friction_is_the_rigs_race_drag`): a
/// within 3σ of it and b within 3σ of 0, with the windage identified from the levitated
/// coast-down (identified.toml) removed, its torque on the rotor's inertia (--rotor-inertia)
/// while the rotor and its races spin (--inertia); --per-race 2 --load with the radii gives
/// a·q/2 per race as a linear race_drag for both bearings, and --per-race without --load is an
/// error.
#[test]
fn bearing_friction_from_a_sleeved_coast_down() {
    let d = out_dir("bearing");
    let wd = d.join("windage");
    let (ok, _, err) = bbsim(&[
        "identify",
        "windage",
        example("levitated_coast_down.csv").to_str().unwrap(),
        "--inertia",
        IP,
        "--form",
        "quadratic",
        "--no-plots",
        "-o",
        wd.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let fragment = wd.join("identified.toml");
    let rec = example("sleeved_coast_down.csv");
    let base = [
        "identify",
        "bearing-friction",
        rec.to_str().unwrap(),
        "--inertia",
        "5.77832e-3 kg*m^2",
        "--windage",
        fragment.to_str().unwrap(),
        "--rotor-inertia",
        IP,
        "--journal-radius",
        "12.221 mm",
        "--race-radius",
        "12.5 mm",
        "--json",
        "--no-plots",
        "-o",
        d.to_str().unwrap(),
        "--per-race",
        "2",
    ];
    let v = json(&[&base[..], &["--load", "34.7 N"]].concat());
    let c = &v["coefficients"];
    let s = &v["coefficients_std"];
    let (a, b) = (c["a_n_m"].as_f64().unwrap(), c["b_n_m_s_rad"].as_f64().unwrap());
    assert!((a - 2.397e-3).abs() < 3.0 * s["a_n_m"].as_f64().unwrap(), "{v}");
    assert!(b.abs() < 3.0 * s["b_n_m_s_rad"].as_f64().unwrap(), "{v}");
    assert_eq!(v["breakaway_n_m"].as_f64().unwrap(), a);
    let key = v["keys"]["backup_bearings[1].race_drag"].as_str().unwrap();
    assert!(key.starts_with("{ linear = { a = "), "{key}");
    let q = 12.5 / 12.221;
    assert!((v["per_race"]["a_n_m"].as_f64().unwrap() - a * q / 2.0).abs() < 1e-12 * a, "{v}");
    let (ok, _, err) = bbsim(&base);
    assert!(!ok && err.contains("--load"), "{err}");
    // a windage that is not one
    let (ok, _, err) = bbsim(&[&base[..6], &["--windage", "{ cubic = 1 }"]].concat());
    assert!(!ok && err.contains("--windage"), "{err}");
    std::fs::remove_dir_all(&d).ok();
}

/// Issue 25, part 4: a fitting window that holds none of the record's readings is named by its
/// flags, with where the readings are, instead of "0 usable points".
#[test]
fn a_window_beside_the_record_is_named_by_its_flags() {
    let rec = example("levitated_coast_down.csv");
    let r = rec.to_str().unwrap();
    let (ok, _, err) = bbsim(&["identify", "windage", r, "--inertia", "0.0225 kg*m^2", "--from", "500 s", "--to", "600 s"]);
    assert!(!ok && err.contains("--from 500 s --to 600 s: the window holds none of the record's"), "{err}");
    assert!(err.contains("they span") && !err.contains("usable points"), "{err}");
}
