//! `bbsim identify unbalance` on the example records of examples/identify/unbalance/ (the thesis
//! rig as a test bed, `levitated_rig::rig_text`: its own AMB gains, kp 6 700 A/m and kd 4 A·s/m
//! or linear 4e5 N/m, not the built-in rig's calibrated ones, levitated at 10 speeds with
//! 163 and 128 g·mm, 29.71° apart; written by the ignored
//! `generate_unbalance_examples` below): the m·e within 3σ, the JSON keys, --apply, and the
//! edge cases (too few speeds, a touching orbit, a dropped keyphasor pulse).

#[path = "../../bbsim-core/tests/common/levitated_rig.rs"]
mod levitated_rig;
use levitated_rig::rig_text;
use std::path::{Path, PathBuf};
use std::process::Command;

use bbsim_core::io::parse_model;
use bbsim_core::simulation::Simulation;

const TRUE_ME: [f64; 2] = [163e-6, 128e-6];
const TRUE_PHASE: [f64; 2] = [0.0, 0.518_537_3];

fn bbsim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_bbsim"))
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify/unbalance")
}

fn records(dir: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(examples().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "csv"))
        .collect();
    v.sort();
    v
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-idunb-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_json(args: &[&str], recs: &[PathBuf]) -> serde_json::Value {
    let out = bbsim().arg("identify").arg("unbalance").args(recs).args(args).arg("--json").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn check_planes(doc: &serde_json::Value, tag: &str) {
    for (j, p) in doc["planes"].as_array().unwrap().iter().enumerate() {
        let (me, s) = (p["magnitude_kg_m"].as_f64().unwrap(), p["magnitude_std_kg_m"].as_f64().unwrap());
        let (ph, ps) = (p["phase_rad"].as_f64().unwrap(), p["phase_std_rad"].as_f64().unwrap());
        eprintln!("{tag} {}: {:.3} ± {:.3} g·mm, {:.4} ± {:.4} rad", p["station"], me * 1e6, s * 1e6, ph, ps);
        assert!((me - TRUE_ME[j]).abs() < 3.0 * s, "{tag} plane {j}: {me} ± {s}");
        // 3σ plus half a 10 kHz keyphasor sample at 1 000 r/min
        assert!((ph - TRUE_PHASE[j]).abs() < 3.0 * ps + 0.0053, "{tag} plane {j}: {ph} ± {ps}");
    }
}

/// Linear AMBs, the model's balance: both planes within 3σ, the JSON and the model keys.
#[test]
fn linear_amb_records_recover_the_rig_unbalance() {
    let ex = examples();
    let model = ex.join("rig_linear_amb.toml");
    let out = tmp("linear");
    let recs = records("linear");
    let doc = run_json(
        &["--model", model.to_str().unwrap(), "--keyphasor", "keyphasor", "--out", out.to_str().unwrap()],
        &recs,
    );
    check_planes(&doc, "linear");
    assert_eq!(doc["amb_model"], "constant");
    assert_eq!(doc["balance"], "model");
    assert_eq!(doc["speeds_rad_s"].as_array().unwrap().len(), 10);
    assert_eq!(doc["planes"][0]["station"], "amb1");
    assert!(doc["keys"]["unbalance[1].magnitude"].as_str().unwrap().ends_with("g*mm\""));
    assert!(doc["keys"]["unbalance[1].phase"].as_str().unwrap().ends_with("deg\""));
    assert!(out.join("identified.toml").exists() && out.join("unbalance_amb1_fit.png").exists());
    // the same with the speed column as the phase reference (θ = 0 at t = 0 in a bbsim record)
    let doc = run_json(
        &[
            "--model",
            model.to_str().unwrap(),
            "--speed-col",
            "rotor_speed_rpm",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
        &recs,
    );
    check_planes(&doc, "speed column");
    // --apply: the thesis rig with the identified unbalance
    let new = out.join("rig_identified.toml");
    let st = bbsim()
        .args(["identify", "unbalance"])
        .args(&recs)
        .args(["--model", model.to_str().unwrap(), "--keyphasor", "keyphasor", "--no-plots"])
        .args(["--apply", ex.join("../../thesis_rig.toml").to_str().unwrap(), "--out", new.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(st.status.success(), "{}", String::from_utf8_lossy(&st.stderr));
    let m = parse_model(&std::fs::read_to_string(&new).unwrap(), "new").unwrap();
    for (u, want) in m.unbalance.iter().zip(TRUE_ME) {
        assert!((u.magnitude / want - 1.0).abs() < 1e-3, "{}", u.magnitude);
    }
    std::fs::remove_dir_all(&out).ok();
}

/// The controller AMBs of the test-bed rig (`rig_controller_amb.toml`: kp 6 700 A/m,
/// kd 4 A·s/m, the gains the records were made with, not the built-in rig's calibrated ones),
/// with the model's dynamic stiffness.
#[test]
fn controller_amb_records_recover_the_rig_unbalance() {
    let rig = examples().join("rig_controller_amb.toml");
    let out = tmp("controller");
    let doc = run_json(
        &["--model", rig.to_str().unwrap(), "--keyphasor", "keyphasor", "--no-plots", "--out", out.to_str().unwrap()],
        &records("controller"),
    );
    check_planes(&doc, "controller");
    assert_eq!(doc["amb_model"], "controller");
    std::fs::remove_dir_all(&out).ok();
}

/// Without the model, the thesis' balance (4.3) with the constant K, C: it runs, and says that it
/// neglects the rotor's inertia.
#[test]
fn amb_force_balance_warns_about_the_rotor_inertia() {
    let out = tmp("thesis");
    let doc = run_json(
        &[
            "--amb-stiffness",
            "4e5 N/m",
            "--amb-damping",
            "300 N*s/m",
            "--keyphasor",
            "keyphasor",
            "--spin",
            "cw",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
        &records("linear"),
    );
    assert_eq!(doc["balance"], "amb_force");
    assert!(doc["warnings"].as_array().unwrap().iter().any(|w| w.as_str().unwrap().contains("inertia")), "{doc}");
    std::fs::remove_dir_all(&out).ok();
}

/// The thesis' (4.3) by hand on one record: the keyphasor's mean period over its whole
/// revolutions gives Ω; the forward 1× orbit of a clockwise rotor A = mean of z·e^{iΩ(t − t₀)}
/// over them (z = x + iy, t₀ the first pulse); |F| = |K + iΩC|·|A| and the per-speed
/// m·e = |F|/Ω², kg·m, per plane.
fn by_hand_4_3(path: &Path, k: f64, c: f64) -> (f64, [f64; 2]) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let (t, kp) = (col("t_s"), col("keyphasor"));
    let pulses: Vec<usize> = (1..rows.len()).filter(|&i| rows[i - 1][kp] < 0.5 && rows[i][kp] >= 0.5).collect();
    let (i0, i1) = (pulses[0], *pulses.last().unwrap());
    let w = std::f64::consts::TAU * (pulses.len() - 1) as f64 / (rows[i1][t] - rows[i0][t]);
    let z = (k * k + (w * c).powi(2)).sqrt();
    let me = ["amb1", "amb2"].map(|a| {
        let (cx, cy) = (col(&format!("{a}_sensor_x_um")), col(&format!("{a}_sensor_y_um")));
        let (mut re, mut im) = (0.0, 0.0);
        for r in &rows[i0..i1] {
            let (x, y) = (r[cx] * 1e-6, r[cy] * 1e-6);
            let (s, co) = (w * (r[t] - rows[i0][t])).sin_cos();
            // (x + iy)·(cos + i sin)
            re += x * co - y * s;
            im += x * s + y * co;
        }
        let n = (i1 - i0) as f64;
        z * (re / n).hypot(im / n) / (w * w)
    });
    (w, me)
}

/// Issue 22 (part 5), the README's command without --model or --spin on the controller
/// records: the thesis' (4.3)/(4.4). It reported 1.55 ± 0.77 g·mm at amb1 (r² 0.31): θ was
/// taken counter-clockwise on a clockwise rig, and its "forward" orbit was the backward part.
/// Now the spin follows from the orbits (cw), each speed's |F|/Ω² is the by-hand (4.3) value
/// (37–387 g·mm at amb1), m·e lies within their range, (4.4)'s misfit is stated, and σ covers
/// the unweighted mean of the per-speed values within 2σ.
#[test]
fn amb_force_balance_on_the_controller_records_is_the_thesis_method() {
    let out = tmp("issue22");
    let recs = records("controller");
    let (k, c) = (4.012e5, 594.4);
    let doc = run_json(
        &[
            "--keyphasor",
            "keyphasor",
            "--amb-stiffness",
            "4.012e5 N/m",
            "--amb-damping",
            "594.4 N*s/m",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
        &recs,
    );
    let hand: Vec<(f64, [f64; 2])> = recs.iter().map(|r| by_hand_4_3(r, k, c)).collect();
    // first what the old code got wrong (1.55 g·mm at amb1): m·e among the by-hand values
    for (j, p) in doc["planes"].as_array().unwrap().iter().enumerate() {
        let (lo, hi) = hand.iter().fold((f64::INFINITY, 0.0f64), |(a, b), h| (a.min(h.1[j]), b.max(h.1[j])));
        let me = p["magnitude_kg_m"].as_f64().unwrap();
        assert!(me > lo && me < hi && me > 10.0 * 1.55e-6, "plane {j}: {me} outside the per-speed {lo}–{hi}");
    }
    assert_eq!(doc["spin"], "cw", "{doc}");
    assert_eq!(doc["spin_source"], "orbits");
    let speeds: Vec<f64> = doc["speeds_rad_s"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let warnings: Vec<&str> = doc["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    for (j, p) in doc["planes"].as_array().unwrap().iter().enumerate() {
        let est: Vec<f64> = p["per_speed_kg_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        for (i, (w, h)) in hand.iter().enumerate() {
            eprintln!(
                "plane {j} {:.0} r/min: bbsim {:.2} g·mm, by hand {:.2} g·mm",
                w * 30.0 / std::f64::consts::PI,
                est[i] * 1e6,
                h[j] * 1e6
            );
            assert!((speeds[i] / w - 1.0).abs() < 1e-3, "{} vs {w}", speeds[i]);
            // the keyphasor's timing (half a sample) and the revolutions used differ a little
            assert!((est[i] / h[j] - 1.0).abs() < 0.01, "plane {j} speed {i}: {} vs {}", est[i], h[j]);
        }
        let (lo, hi) = hand.iter().fold((f64::INFINITY, 0.0f64), |(a, b), h| (a.min(h.1[j]), b.max(h.1[j])));
        let (me, s) = (p["magnitude_kg_m"].as_f64().unwrap(), p["magnitude_std_kg_m"].as_f64().unwrap());
        let mean = est.iter().sum::<f64>() / est.len() as f64;
        eprintln!(
            "{}: {:.2} ± {:.2} g·mm, r² {:.3}, per speed {:.1}–{:.1}, mean {:.1}",
            p["station"],
            me * 1e6,
            s * 1e6,
            p["r2"],
            lo * 1e6,
            hi * 1e6,
            mean * 1e6
        );
        assert!(me > lo && me < hi, "plane {j}: {me} outside {lo}–{hi}");
        assert!(me > 10.0 * 1.55e-6, "plane {j}: {me}");
        assert!((me - mean).abs() < 2.0 * s, "plane {j}: {me} ± {s} vs the mean {mean}");
        // the fit over the by-hand forces: |F| = m·e·Ω² by least squares
        let (num, den) = hand.iter().fold((0.0, 0.0), |(a, b), (w, h)| (a + h[j] * w.powi(4), b + w.powi(4)));
        assert!((me / (num / den) - 1.0).abs() < 0.01, "plane {j}: {me} vs {}", num / den);
        assert_eq!(p["shape_holds"], false);
        let tag = format!("plane {}: the shape |F| = m·e·Ω² (4.4) does not hold", j + 1);
        assert!(warnings.iter().any(|w| w.contains(&tag)), "{warnings:?}");
    }
    // --spin ccw against these clockwise orbits: the tiny backward part, with a warning
    let doc = run_json(
        &[
            "--keyphasor",
            "keyphasor",
            "--amb-stiffness",
            "4.012e5 N/m",
            "--spin",
            "ccw",
            "--no-plots",
            "--out",
            out.to_str().unwrap(),
        ],
        &recs,
    );
    let w: Vec<&str> = doc["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(w.iter().any(|w| w.contains("whirl mostly against the spin (ccw)") && w.contains("--spin")), "{w:?}");
    std::fs::remove_dir_all(&out).ok();
}

/// Fewer than 3 speeds: an error; a record with contact: left out with a warning naming it; a
/// keyphasor with a dropped pulse: a warning naming the time; a bad --plane: an error.
#[test]
fn edge_cases_say_what_is_wrong() {
    let ex = examples();
    let model = ex.join("rig_linear_amb.toml");
    let out = tmp("edges");
    let recs = records("linear");
    let base = [
        "--model",
        model.to_str().unwrap(),
        "--keyphasor",
        "keyphasor",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ];
    let o = bbsim().args(["identify", "unbalance"]).args(&recs[..2]).args(base).output().unwrap();
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("speeds") && e.contains("at least 3"), "{e}");
    // the touching record at 7 000 r/min
    let touch = ex.join("touch_7000rpm.csv");
    let mut with = recs.clone();
    with.push(touch.clone());
    let doc = run_json(&base[..base.len() - 1], &with);
    let w: Vec<&str> = doc["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(w.iter().any(|w| w.contains("touch_7000rpm.csv") && w.contains("left out")), "{w:?}");
    assert_eq!(doc["speeds_rad_s"].as_array().unwrap().len(), 10);
    check_planes(&doc, "with the touching record");
    // a dropped pulse
    let text = std::fs::read_to_string(&recs[5]).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let kp = lines[0].split(',').position(|c| c == "keyphasor").unwrap();
    let pulses: Vec<usize> = (1..lines.len()).filter(|&i| lines[i].split(',').nth(kp) == Some("1")).collect();
    let mut cells: Vec<String> = lines[pulses[3]].split(',').map(String::from).collect();
    cells[kp] = "0".into();
    lines[pulses[3]] = cells.join(",");
    let dropped = out.join("dropped.csv");
    std::fs::write(&dropped, lines.join("\n")).unwrap();
    let mut with = recs.clone();
    with[5] = dropped;
    let doc = run_json(&base[..base.len() - 1], &with);
    let w: Vec<&str> = doc["warnings"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
    assert!(w.iter().any(|w| w.contains("dropped.csv") && w.contains("drops 1 pulse")), "{w:?}");
    check_planes(&doc, "with a dropped pulse");
    let o =
        bbsim().args(["identify", "unbalance"]).args(&recs).args(base).args(["--plane", "amb1:nope"]).output().unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("--plane \"amb1:nope\""));
    std::fs::remove_dir_all(&out).ok();
}

// ---- the example records ------------------------------------------------------------------

/// One record: 0.3 s after a 0.3 s settle, sensor columns in µm with 2 µm RMS noise, a
/// one-sample keyphasor pulse when θ = Ω·t passes a whole turn (the rig turns clockwise:
/// θ = −|Ω|·t), the speed and the contact forces.
fn write_record(path: &Path, text: &str, rpm: f64, seed: u64) {
    let model = parse_model(text, "rig").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let names = sim.channels();
    let col = |n: &str| names.iter().position(|c| c == n).unwrap();
    let cols = [col("amb1_sensor_x_m"), col("amb1_sensor_y_m"), col("amb2_sensor_x_m"), col("amb2_sensor_y_m")];
    let (f1, f2, sp) = (col("bb1_normal_force_n"), col("bb2_normal_force_n"), col("rotor_speed_rpm"));
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15).wrapping_add(1);
    let mut u = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss = move || (-2.0 * u().ln()).sqrt() * (std::f64::consts::TAU * u()).cos();
    let w = rpm * std::f64::consts::TAU / 60.0;
    let turn = |t: f64| (w * t / std::f64::consts::TAU).floor();
    let mut csv = String::from("t_s,amb1_sensor_x_um,amb1_sensor_y_um,amb2_sensor_x_um,amb2_sensor_y_um,keyphasor,rotor_speed_rpm,bb1_normal_force_n,bb2_normal_force_n\n");
    let mut prev = None;
    sim.run(
        |r| {
            if r[0] < 0.3 - 1e-12 {
                prev = Some(r[0]);
                return;
            }
            let pulse = prev.is_some_and(|p| turn(r[0]) > turn(p));
            prev = Some(r[0]);
            csv += &format!("{:.4}", r[0]);
            for &c in &cols {
                csv += &format!(",{:.2}", (r[c] + 2e-6 * gauss()) * 1e6);
            }
            csv += &format!(",{},{:.1},{:.4},{:.4}\n", u8::from(pulse), r[sp], r[f1], r[f2]);
        },
        |_, _| {},
    )
    .unwrap();
    std::fs::write(path, csv).unwrap();
}

/// Writes examples/identify/unbalance/: `linear/` (10 speeds, 1 000–6 000 r/min, linear AMBs),
/// `controller/` (the same with the rig's controller AMBs), `rig_linear_amb.toml` (the model
/// of the linear records) and `touch_7000rpm.csv` (the rig with 4× its unbalance at
/// 7 000 r/min: the orbit touches BB1, the thesis' case). Run with
/// `cargo test -p bbsim-cli --test suite -- --ignored identify_unbalance::generate_unbalance_examples`.
#[test]
#[ignore]
fn generate_unbalance_examples() {
    let ex = examples();
    for (dir, linear) in [("linear", true), ("controller", false)] {
        std::fs::create_dir_all(ex.join(dir)).unwrap();
        for i in 0..10 {
            let rpm = (1000.0 + 5000.0 * i as f64 / 9.0).round();
            let path = ex.join(dir).join(format!("levitated_{rpm:04}rpm.csv"));
            write_record(&path, &rig_text(linear, rpm, 0.6), rpm, 100 + i as u64 + if linear { 0 } else { 50 });
        }
    }
    for (name, linear) in [("rig_linear_amb.toml", true), ("rig_controller_amb.toml", false)] {
        let model = rig_text(linear, 4119.0, 7.0).replace("never_fail = true", "failure_time = \"1 s\"");
        std::fs::write(ex.join(name), model).unwrap();
    }
    let touch =
        rig_text(true, 7000.0, 0.6).replace("\"163 g*mm\"", "\"652 g*mm\"").replace("\"128 g*mm\"", "\"512 g*mm\"");
    write_record(&ex.join("touch_7000rpm.csv"), &touch, 7000.0, 99);
}
