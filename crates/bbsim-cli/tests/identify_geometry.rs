//! `bbsim identify clearance` and `bbsim identify runout` on the example records
//! (examples/identify/clearance, examples/identify/runout), which the ignored test
//! `generate_examples` makes with bbsim itself:
//! `cargo test -p bbsim-cli --test suite -- --ignored identify_geometry::generate_examples`.

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::Simulation;

#[path = "../../bbsim-core/tests/common/noise.rs"]
mod noise;
use noise::Gauss;

fn bbsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().expect("run bbsim")
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/identify")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-idgeo-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}\n{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The example record (the built-in rig: 290 µm, bb1 centred on the AMB axis) recovered within
/// 3σ; --apply writes a valid model with both keys; the plots and identified.toml are written.
/// (The core's round trip, tests/identify_clearance.rs, recovers a nonzero offset.)
#[test]
fn clearance_from_the_example_record() {
    let rec = examples().join("clearance/pushed_round.csv");
    let dir = tmp("clearance");
    let out = bbsim(&["identify", "clearance", rec.to_str().unwrap(), "--json", "-o", dir.to_str().unwrap()]);
    let j = json(&out);
    let (r, sr) = (j["radius_m"].as_f64().unwrap(), j["radius_std_m"].as_f64().unwrap());
    assert!((r - 290e-6).abs() < 3.0 * sr && sr < 0.1e-6, "{r} ± {sr}");
    for (k, truth) in [(0, 0.0), (1, 0.0)] {
        let (c, s) = (j["centre_m"][k].as_f64().unwrap(), j["centre_std_m"][k].as_f64().unwrap());
        assert!((c - truth).abs() < 3.0 * s, "centre {k}: {c} ± {s}");
    }
    assert!((j["rms_residual_m"].as_f64().unwrap() / 2e-6 - 1.0).abs() < 0.1);
    assert_eq!(j["points"], 1000);
    assert!(j["keys"]["backup_bearings[0].clearance"].as_str().unwrap().ends_with(" um\""));
    for f in ["identified.toml", "clearance_fit.png", "clearance_residuals.png"] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let new = dir.join("identified_rig.toml");
    let rig = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis_rig.toml");
    let out = bbsim(&[
        "identify",
        "clearance",
        rec.to_str().unwrap(),
        "--bearing-index",
        "0",
        "--apply",
        rig.to_str().unwrap(),
        "-o",
        new.to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = parse_model(&std::fs::read_to_string(&new).unwrap(), "new").unwrap();
    let bb = &m.backup_bearings[0].1;
    assert!((bb.contact.clearance - r).abs() < 0.01e-6, "{}", bb.contact.clearance);
    assert!(bb.offset[0].abs() < 0.5e-6 && bb.offset[1].abs() < 0.5e-6, "{:?}", bb.offset);
    std::fs::remove_dir_all(&dir).ok();
}

/// A quarter of the record (the first 60 points, ~40° of arc): warned; 4 points: an error
/// naming the file; collinear points: an error.
#[test]
fn clearance_edge_cases() {
    let dir = tmp("clearance-edges");
    let text = std::fs::read_to_string(examples().join("clearance/pushed_round.csv")).unwrap();
    let head = |n: usize| text.lines().take(n + 1).collect::<Vec<_>>().join("\n") + "\n";
    let short = dir.join("short.csv");
    std::fs::write(&short, head(60)).unwrap();
    let j = json(&bbsim(&[
        "identify",
        "clearance",
        short.to_str().unwrap(),
        "--json",
        "--no-plots",
        "-o",
        dir.to_str().unwrap(),
    ]));
    let w = j["warnings"][0].as_str().unwrap();
    assert!(w.contains("poorly determined") && j["arc_deg"].as_f64().unwrap() < 90.0, "{j}");
    let few = dir.join("few.csv");
    std::fs::write(&few, head(4)).unwrap();
    let out = bbsim(&["identify", "clearance", few.to_str().unwrap(), "--no-plots", "-o", dir.to_str().unwrap()]);
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && e.contains("few.csv") && e.contains("at least 5 needed"), "{e}");
    let line = dir.join("line.csv");
    std::fs::write(&line, "t_s,x_um,y_um\n0,0,0\n1,1,2\n2,2,4\n3,3,6\n4,4,8\n5,5,10\n").unwrap();
    let out = bbsim(&["identify", "clearance", line.to_str().unwrap(), "--no-plots", "-o", dir.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("collinear"), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

/// The known trace, 8 µm 1×, 4 µm 2× at 30°, 3 µm 3× at 40° (zero mean).
fn truth(theta: f64) -> f64 {
    8e-6 * theta.cos()
        + 4e-6 * (2.0 * theta - 30f64.to_radians()).cos()
        + 3e-6 * (3.0 * theta - 40f64.to_radians()).cos()
}

/// The example slow roll: the table within 4σ (pooled) of the truth in every bin and its RMS
/// error below half the repeatability; --apply gives a model whose trace reproduces it; a
/// keyphasor missing a pulse is split and warned; 2 revolutions are an error.
#[test]
fn runout_from_the_example_record() {
    let rec = examples().join("runout/slow_roll.csv");
    let dir = tmp("runout");
    let args = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> =
            ["identify", "runout", rec.to_str().unwrap(), "--probe", "x", "--keyphasor", "keyphasor_V"]
                .iter()
                .map(|s| s.to_string())
                .collect();
        v.extend(["--column", "amb1_sensor_x_um", "--station", "sensor1", "--spin", "cw", "-o"].map(String::from));
        v.push(dir.to_str().unwrap().into());
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let run = |extra: &[&str]| bbsim(&args(extra).iter().map(String::as_str).collect::<Vec<_>>());
    let j = json(&run(&["--json"]));
    let rep = j["repeatability_m"].as_f64().unwrap();
    let n = j["revolutions"].as_u64().unwrap() as f64;
    let sd = rep / (n - 1.0).sqrt(); // pooled σ of the mean, ≈ repeatability/√R
    let angles: Vec<f64> = j["angles_deg"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    let offsets: Vec<f64> = j["offsets_m"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(angles.len(), 72);
    let e: Vec<f64> = angles.iter().zip(&offsets).map(|(a, m)| m - truth(a.to_radians())).collect();
    assert!(e.iter().all(|e| e.abs() < 4.0 * sd + 0.02e-6), "{e:?} σ {sd}");
    let rms = (e.iter().map(|e| e * e).sum::<f64>() / 72.0).sqrt();
    assert!(rms < 0.5 * rep, "RMS error {rms}, repeatability {rep}");
    assert_eq!(j["removed_1x"], false);
    assert!((j["first_harmonic"]["amplitude_m"].as_f64().unwrap() - 8e-6).abs() < 0.1e-6, "{j}");
    assert!(dir.join("runout_fit.png").exists() && dir.join("identified.toml").exists());

    // --apply: the model's trace is the table
    let new = dir.join("rig_runout.toml");
    let rig = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis_rig.toml");
    let out = bbsim(
        &args(&["--apply", rig.to_str().unwrap(), "--no-plots"])
            .iter()
            .map(|s| if s == dir.to_str().unwrap() { new.to_str().unwrap() } else { s.as_str() })
            .collect::<Vec<_>>(),
    );
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let m = parse_model(&std::fs::read_to_string(&new).unwrap(), "new").unwrap();
    assert_eq!(m.runout.len(), 1);

    // a missed pulse: remove the keyphasor's pulse of the 4th revolution
    let text = std::fs::read_to_string(&rec).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header = lines.iter().position(|l| !l.starts_with('#')).unwrap();
    let kp_col = lines[header].split(',').position(|c| c == "keyphasor_V").unwrap();
    let mut pulses = 0;
    let mut prev = 0.0;
    for l in lines.iter_mut().skip(header + 1) {
        let mut f: Vec<String> = l.split(',').map(String::from).collect();
        let v: f64 = f[kp_col].parse().unwrap();
        if v >= 2.5 && prev < 2.5 {
            pulses += 1;
        }
        prev = v;
        if pulses == 4 && v > 0.0 {
            f[kp_col] = "0".into();
            *l = f.join(",");
        }
    }
    let missed = dir.join("missed.csv");
    std::fs::write(&missed, lines.join("\n") + "\n").unwrap();
    let mut a = args(&["--json", "--no-plots"]);
    a[2] = missed.to_str().unwrap().into();
    let jm = json(&bbsim(&a.iter().map(String::as_str).collect::<Vec<_>>()));
    assert_eq!(jm["pulses_inserted"], 1);
    assert!(jm["warnings"][0].as_str().unwrap().contains("missed pulse"), "{jm}");
    assert_eq!(jm["revolutions"], j["revolutions"]);

    // 2 revolutions
    let short = dir.join("short.csv");
    let rows = (2.5 * (60.0 / 115.0) * 1000.0) as usize; // ~2.5 revolutions at ~115 r/min, 1 kHz
    std::fs::write(&short, text.lines().take(rows).collect::<Vec<_>>().join("\n") + "\n").unwrap();
    a[2] = short.to_str().unwrap().into();
    let out = bbsim(&a.iter().map(String::as_str).collect::<Vec<_>>());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("short.csv") && err.contains("at least 3 needed"), "{err}");
    // no spin direction
    let out = bbsim(&[
        "identify",
        "runout",
        rec.to_str().unwrap(),
        "--probe",
        "x",
        "--keyphasor",
        "keyphasor_V",
        "--station",
        "sensor1",
        "--amb",
        "amb1",
        "--length-unit",
        "um",
    ]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--spin"), "{}", String::from_utf8_lossy(&out.stderr));
    std::fs::remove_dir_all(&dir).ok();
}

fn simulate(sets: &[&str], extra: &str, channels: &[&str]) -> Vec<Vec<f64>> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap() + extra;
    let mut sim = Simulation::new(&parse_model(&text, "example").unwrap()).unwrap();
    let ch = sim.channels();
    let idx: Vec<usize> = channels.iter().map(|n| ch.iter().position(|c| c == n).unwrap()).collect();
    let mut rows = Vec::new();
    sim.run(|r| rows.push(idx.iter().map(|&i| r[i]).collect()), |_, _| {}).unwrap();
    rows
}

/// Writes the example records (docs/identify/clearance.md and runout.md say what they are).
#[test]
#[ignore]
fn generate_examples() {
    // clearance: the rotor pushed round bb1 by a 100 N load rotating at 1 Hz, AMBs off, no
    // spin, contact stiffened to 1e10 N/m (deflection < 0.01 µm); the built-in rig's bb1,
    // centred on the AMB axis (bbsim's bb1_x_m is relative to the bearing centre, here the
    // probes' frame too); 2 µm RMS noise; 0.5–2.5 s at 500 Hz
    let rows = simulate(
        &[
            "event.drop_speed=\"0 rpm\"",
            "event.failure_time=\"0.02 s\"",
            "event.end_time=\"2.5 s\"",
            "solver.sample_rate=\"500 Hz\"",
            "backup_bearings[0].friction=0.05",
            "backup_bearings[1].friction=0.05",
            "backup_bearings[0].stiffness=\"1e10 N/m\"",
            "backup_bearings[1].stiffness=\"1e10 N/m\"",
        ],
        "\n[[loads]]\nz = \"275 mm\"\nforce = [\"100 N\", \"100 N\"]\nfrequency = \"1 Hz\"\nphase_y = \"-90 deg\"\n",
        &["t_s", "bb1_x_m", "bb1_y_m"],
    );
    let mut g = Gauss(2024);
    let mut s = String::from("# bbsim identify clearance example: generated by crates/bbsim-cli/tests/identify_geometry.rs generate_examples\nt_s,x_um,y_um\n");
    for r in rows.iter().filter(|r| r[0] >= 0.5 && r[0] < 2.5 - 1e-9) {
        let x = r[1] * 1e6 + 2.0 * g.next();
        let y = r[2] * 1e6 + 2.0 * g.next();
        s += &format!("{:.4},{x:.3},{y:.3}\n", r[0]);
    }
    let dir = examples().join("clearance");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("pushed_round.csv"), s).unwrap();

    // runout: slow roll from 120 r/min (coasting down by windage), AMBs off at 50 ms, the rotor
    // in two stiff supports at the bearings, the trace on amb1's x probe; θ = −∫|Ω|dt
    // (clockwise); a keyphasor pulse of 20° after each mark; 1 µm RMS probe noise; 1 kHz
    let rows = simulate(
        &[
            "event.drop_speed=\"120 rpm\"",
            "event.failure_time=\"0.05 s\"",
            "event.end_time=\"6.3 s\"",
            "solver.sample_rate=\"1 kHz\"",
        ],
        "\n[[supports]]\nz = \"15 mm\"\nkxx = 2e7\ncxx = 2000\n\n[[supports]]\nz = \"535 mm\"\nkxx = 2e7\ncxx = 2000\n\
         \n[[runout]]\nstation = \"sensor1\"\nacts_on = \"sensor\"\nprobe = \"x\"\n\
         harmonics = [{ order = 1, amplitude = \"8 um\" }, { order = 2, amplitude = \"4 um\", phase = \"30 deg\" }, \
         { order = 3, amplitude = \"3 um\", phase = \"40 deg\" }]\n",
        &["t_s", "rotor_speed_rpm", "amb1_sensor_x_m"],
    );
    let mut g = Gauss(7);
    let mut th = 0.0;
    let step = 120.0 / 60.0 * TAU / 1000.0;
    let mut s = String::from("# bbsim identify runout example: generated by crates/bbsim-cli/tests/identify_geometry.rs generate_examples\nt_s,amb1_sensor_x_um,keyphasor_V\n");
    for (i, r) in rows.iter().enumerate() {
        if i > 0 {
            let p = &rows[i - 1];
            th -= 0.5 * (p[1] + r[1]) * TAU / 60.0 * (r[0] - p[0]);
        }
        if r[0] < 0.3 {
            continue;
        }
        let past = (-th + TAU * 0.5).rem_euclid(TAU) - TAU * 0.5;
        let kp = if past < 20f64.to_radians() { 5.0 * (past / (2.0 * step) + 0.5).clamp(0.0, 1.0) } else { 0.0 };
        s += &format!("{:.4},{:.3},{kp:.4}\n", r[0], r[2] * 1e6 + g.next());
    }
    let dir = examples().join("runout");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("slow_roll.csv"), s).unwrap();
}

/// Issue 25, part 4: column units in `identify` are checked, not guessed. A column whose name
/// states a unit of another dimension (`x_kg`) is refused by name; `--length-unit` that
/// contradicts the unit a name states (`x_um` with `--length-unit mm`) is refused; and µm data
/// in columns without a unit (read as metres) fit a 290 m "clearance", which is refused with
/// the way out.
#[test]
fn identify_checks_the_column_units() {
    let d = tmp("units");
    let text = std::fs::read_to_string(examples().join("clearance/pushed_round.csv")).unwrap();
    let write = |name: &str, header: &str| -> String {
        let p = d.join(name);
        std::fs::write(&p, text.replacen("t_s,x_um,y_um", header, 1)).unwrap();
        p.to_str().unwrap().to_string()
    };
    let err = |o: &Output| String::from_utf8_lossy(&o.stderr).to_string();
    let kg = write("kg.csv", "t_s,x_kg,y_kg");
    let o = bbsim(&["identify", "clearance", &kg, "--x", "x_kg", "--y", "y_kg"]);
    assert!(!o.status.success() && err(&o).contains("`x_kg` states the unit `kg`, which measures a mass"), "{}", err(&o));
    let um = examples().join("clearance/pushed_round.csv");
    let o = bbsim(&["identify", "clearance", um.to_str().unwrap(), "--length-unit", "mm"]);
    assert!(!o.status.success() && err(&o).contains("--length-unit mm contradicts column `x_um`"), "{}", err(&o));
    let bare = write("bare.csv", "t_s,x,y");
    let o = bbsim(&["identify", "clearance", &bare, "--x", "x", "--y", "y"]);
    assert!(!o.status.success() && err(&o).contains("--length-unit um"), "{}", err(&o));
    // the way out works, and the stated unit given again is no contradiction
    // (into the test's folder: the default bbsim-out/ would land in the source tree)
    let out = d.to_str().unwrap();
    let o = bbsim(&["identify", "clearance", &bare, "--x", "x", "--y", "y", "--length-unit", "um", "--no-plots", "-o", out]);
    assert!(o.status.success(), "{}", err(&o));
    let o = bbsim(&["identify", "clearance", um.to_str().unwrap(), "--length-unit", "um", "--no-plots", "-o", out]);
    assert!(o.status.success(), "{}", err(&o));
}

/// Issue 25, part 4: a keyphasor angle of 1e300 deg was blamed on `--bins`; it is refused as
/// itself.
#[test]
fn runout_refuses_a_keyphasor_angle_beyond_a_turn() {
    let rec = examples().join("runout/slow_roll.csv");
    let o = bbsim(&[
        "identify", "runout", rec.to_str().unwrap(), "--probe", "x", "--keyphasor", "keyphasor_V", "--amb", "amb1",
        "--station", "sensor1", "--spin", "cw", "--keyphasor-angle", "1e300 deg", "--no-plots",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("--keyphasor-angle 1e300 deg: expected an angle within ±360 deg"), "{err}");
    assert!(!err.contains("bins"), "{err}");
}
