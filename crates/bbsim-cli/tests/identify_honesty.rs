//! The identification honesty cases of issue 25 (part 3) that live in the example records: a
//! misfit or a corrupted record is warned in the table and flagged in the JSON
//! (`residual_check`), and what cannot give a σ is refused. The synthetic suite over seeds is
//! crates/bbsim-core/tests/identify_honesty.rs.

use std::path::{Path, PathBuf};
use std::process::Command;

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-honesty-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn bbsim(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let o = bbsim(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

fn warnings(doc: &serde_json::Value) -> Vec<String> {
    doc["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap().to_string()).collect()
}

/// examples/identify/clearance/pushed_round.csv with every fifth point pulled 10–60 µm inside
/// (the 282.05 ± 0.57 µm against 290, unwarned): the plain fit warns of outliers and
/// names `--robust`; the robust fit gives the clean record's radius back within 3σ.
#[test]
fn points_pulled_inside_the_clearance_are_warned() {
    let d = tmp("pulled");
    let text = std::fs::read_to_string(examples().join("clearance/pushed_round.csv")).unwrap();
    let mut out = String::new();
    let mut row = 0usize;
    for line in text.lines() {
        let cells: Vec<f64> = line.split(',').filter_map(|c| c.trim().parse().ok()).collect();
        if cells.len() != 3 || line.starts_with('#') {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        let (t, mut x, mut y) = (cells[0], cells[1], cells[2]);
        if row % 5 == 0 {
            // a deterministic pull of 10–60 µm towards the centre
            let pull = 10.0 + 50.0 * ((row * 7919) % 101) as f64 / 100.0;
            let r = x.hypot(y);
            (x, y) = (x * (r - pull) / r, y * (r - pull) / r);
        }
        row += 1;
        out.push_str(&format!("{t},{x},{y}\n"));
    }
    let rec = d.join("pulled.csv");
    std::fs::write(&rec, out).unwrap();
    let rec = rec.to_str().unwrap();
    let plain = json(&["identify", "clearance", rec, "--json", "--no-plots", "-o", d.to_str().unwrap()]);
    let w = warnings(&plain);
    assert!(w.iter().any(|w| w.contains("heavier tails") && w.contains("--robust")), "{w:?}");
    assert_eq!(plain["residual_check"]["outliers"], true, "{plain}");
    let robust = json(&["identify", "clearance", rec, "--robust", "--json", "--no-plots", "-o", d.to_str().unwrap()]);
    let (r, s) = (robust["radius_m"].as_f64().unwrap(), robust["radius_std_m"].as_f64().unwrap());
    assert!((r - 290e-6).abs() < 3.0 * s, "{r} ± {s}");
}

/// The default windage form (no constant term) on examples/identify/coast/levitated_coast_down.csv,
/// whose law has one (the issue: b 112σ off, warned only "c held at 0"): the residuals are
/// flagged as not white, σ is widened, and the warning names `--form quadratic`. The quadratic
/// form's residuals are white enough that σ is not widened.
#[test]
fn a_windage_law_without_its_constant_term_is_warned() {
    let rec = examples().join("coast/levitated_coast_down.csv");
    let d = tmp("windage");
    let args = |form: &'static str| {
        vec![
            "identify".to_string(),
            "windage".into(),
            rec.to_str().unwrap().into(),
            "--inertia".into(),
            "5.74008e-3 kg*m^2".into(),
            "--form".into(),
            form.into(),
            "--json".into(),
            "--no-plots".into(),
            "-o".into(),
            d.to_str().unwrap().into(),
        ]
    };
    let run = |form| {
        let a = args(form);
        json(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let lq = run("linear-quadratic");
    let w = warnings(&lq);
    assert!(w.iter().any(|w| w.contains("not white noise") && w.contains("--form quadratic")), "{w:?}");
    assert_eq!(lq["residual_check"]["correlated"], true);
    assert!(lq["residual_check"]["sigma_widening"].as_f64().unwrap() > 3.0, "{}", lq["residual_check"]);
    let q = run("quadratic");
    assert_eq!(q["residual_check"]["correlated"], false, "{}", q["residual_check"]);
}

/// One levitated record given three times is one speed: refused (it gave 164.42 ± 1.4e-14 g·mm,
/// r² 1), naming the distinct speeds needed.
#[test]
fn one_speed_three_times_is_not_three_speeds() {
    let r = examples().join("unbalance/linear/levitated_1000rpm.csv");
    let r = r.to_str().unwrap();
    let model = examples().join("unbalance/rig_linear_amb.toml");
    let o = bbsim(&["identify", "unbalance", r, r, r, "--model", model.to_str().unwrap(), "--keyphasor", "keyphasor"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains("distinct speeds") && err.contains("at least 3"), "{err}");
}
