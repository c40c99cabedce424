//! `bbsim calibrate` (bbsim_output::calibrate): a synthetic round trip on a cheap model (the
//! thesis rig reduced to a rigid rotor on linear AMBs), a parameter the observations do not
//! see flagged, a resumed calibration after a journal cut short, and the bad files.

use std::path::{Path, PathBuf};

use bbsim_output::calibrate::{load_spec, open, report};

/// The thesis rig as a rigid rotor on linear AMBs (k 4e5 N/m, c 300 N·s/m), never failing. A
/// test bed: it sets its own AMBs and unbalance (163 g·mm at 0°, 128 g·mm at 29.71°, the values
/// these tests were written for), not the built-in rig's calibrated gains and unbalance.
fn rig_text() -> String {
    let mut out = String::new();
    let mut unbalance = 0;
    for line in bbsim_core::THESIS_RIG_TOML.lines() {
        let l = line.trim_start();
        if l.starts_with("[[unbalance]]") {
            unbalance += 1;
        }
        if l.starts_with("model = \"controller\"") {
            out += "model = \"linear\"\nstiffness = \"4e5 N/m\"\ndamping = \"300 N*s/m\"\n";
        } else if l.starts_with("coil_resistance") || l.starts_with("kp =") || l.starts_with("kd =") {
        } else if l.starts_with("magnitude =") && unbalance > 0 {
            out += if unbalance == 1 { "magnitude = \"163 g*mm\"\n" } else { "magnitude = \"128 g*mm\"\n" };
        } else if l.starts_with("phase =") && unbalance > 0 {
            out += if unbalance == 1 { "phase = \"0 deg\"\n" } else { "phase = \"29.71 deg\"\n" };
        } else if l.starts_with("kind = \"flexible\"") {
            out += "kind = \"rigid\"\n";
        } else {
            out += line;
            out.push('\n');
        }
    }
    out
}

fn temp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-calibrate-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("rig.toml"), rig_text()).unwrap();
    d
}

const SPEEDS: &str = r#"speeds = ["1000 rpm", "2000 rpm", "3000 rpm"]
settle = "0.1 s"
duration = "0.3 s"
balance = "model""#;

/// The observations of the round trip with these targets (g·mm, g·mm, deg, um).
fn observations(t: [f64; 4]) -> String {
    format!(
        r#"
[[observations]]
name = "u1"
kind = "unbalance"
{SPEEDS}
figure = "magnitude"
plane = "amb1"
target = "{} g*mm"
tolerance = "2 g*mm"

[[observations]]
name = "u2"
kind = "unbalance"
{SPEEDS}
figure = "magnitude"
plane = "amb2"
target = "{} g*mm"
tolerance = "2 g*mm"

[[observations]]
name = "phase"
kind = "unbalance"
{SPEEDS}
figure = "phase_difference"
target = "{} deg"
tolerance = "1 deg"

[[observations]]
name = "orbit"
kind = "levitated_orbit"
station = "bb1"
speed = "2500 rpm"
settle = "0.1 s"
duration = "0.3 s"
target = "{} um"
tolerance = "5 um"
"#,
        t[0], t[1], t[2], t[3]
    )
}

const PARAMETERS: &str = r#"
[[parameters]]
key = "unbalance[0].magnitude"
name = "m1"
start = "100 g*mm"
bounds = ["50 g*mm", "400 g*mm"]
scale = "log"

[[parameters]]
key = "unbalance[1].magnitude"
name = "m2"
start = "250 g*mm"
bounds = ["50 g*mm", "400 g*mm"]
scale = "log"

[[parameters]]
key = "unbalance[1].phase"
name = "phi2"
start = "0 deg"
bounds = ["-90 deg", "150 deg"]
"#;

/// The round trip's file: observations simulated at the known values (163, 128 g·mm, 29.71°)
/// become the targets; the fit starts at 100, 250 g·mm and 0°.
fn round_trip_file(dir: &Path) -> PathBuf {
    let probe = dir.join("probe.toml");
    std::fs::write(
        &probe,
        format!("version = 1\nbase = \"rig.toml\"\n{PARAMETERS}{}", observations([1.0, 1.0, 1.0, 1.0])),
    )
    .unwrap();
    let (spec, _) = load_spec(&probe).unwrap();
    let truth = bbsim_core::calibrate::evaluate(&spec, &[163.0, 128.0, 29.71]);
    let v: Vec<f64> = truth.into_iter().map(|r| r.unwrap()).collect();
    let targets = [v[0] * 1e6, v[1] * 1e6, v[2].to_degrees(), v[3] * 1e6];
    eprintln!("targets at the known values: {targets:?}");
    let file = dir.join("round_trip.toml");
    std::fs::write(
        &file,
        format!(
            "version = 1\nname = \"round trip\"\nbase = \"rig.toml\"\n{PARAMETERS}{}\n[fit]\nmax_evaluations = 60\n",
            observations(targets)
        ),
    )
    .unwrap();
    file
}

#[test]
fn round_trip_recovers_the_known_values_and_resumes() {
    let dir = temp("round-trip");
    let file = round_trip_file(&dir);
    let out = dir.join("out");
    let cal = open(&file, &out, false).unwrap();
    let res = cal.run(None, |_| {}).unwrap();
    let (files, plot_error) = report::write(&cal, &res).unwrap();
    assert!(plot_error.is_none(), "{plot_error:?}");
    let o = &res.outcome;
    let values = cal.values(&o.u);
    let truth = [163.0, 128.0, 29.71];
    for (j, p) in cal.spec.parameters.iter().enumerate() {
        let sigma = res.identifiability.sigma_u[j].unwrap() * p.slope(o.u[j]).abs();
        eprintln!("{}: {} ± {sigma} (true {}, start {})", p.name, values[j], truth[j], p.start);
        assert!((values[j] - truth[j]).abs() < sigma, "{}: {} ± {sigma}, true {}", p.name, values[j], truth[j]);
        // the start is far outside the stated uncertainty: the fit moved it there
        assert!((p.start - truth[j]).abs() > 10.0 * sigma, "{}", p.name);
    }
    assert!(o.residuals.iter().all(|r| r.abs() < 0.05), "{:?}", o.residuals);
    assert!(o.start_residuals.iter().any(|r| r.abs() > 10.0), "{:?}", o.start_residuals);
    assert!(res.identifiability.loose.is_empty() && res.identifiability.no_effect.is_empty());
    for f in ["calibration.json", "calibration.md", "calibrated.toml", "residuals.png", "sensitivity.png"] {
        assert!(files.iter().any(|p| p.ends_with(f)), "{f} not written");
    }
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("calibration.json")).unwrap()).unwrap();
    assert!(!std::fs::read_to_string(out.join("calibration.json")).unwrap().contains("NaN"));
    // calibrated.toml: the rig with the fitted values, its comments kept, loading
    let calibrated = std::fs::read_to_string(out.join("calibrated.toml")).unwrap();
    assert!(calibrated.contains("# Calibration of") || calibrated.contains("[thesis §4.4]"));
    let m = bbsim_core::io::parse_model(&calibrated, "calibrated").unwrap();
    assert!((m.unbalance[0].magnitude * 1e6 - values[0]).abs() < 1e-9 * values[0]);

    // resume: the journal cut short in its last line and a line dropped: the same result, bit
    // for bit, with only the lost evaluations run again
    let journal = std::fs::read_to_string(out.join("evaluations.jsonl")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    let keep = lines.len() / 2;
    let mut cut: String = lines[..keep].iter().map(|l| format!("{l}\n")).collect();
    cut += &lines[keep][..lines[keep].len() / 2];
    let out2 = dir.join("out2");
    std::fs::create_dir_all(&out2).unwrap();
    std::fs::write(out2.join("evaluations.jsonl"), cut).unwrap();
    std::fs::copy(out.join("calibrate.json"), out2.join("calibrate.json")).unwrap();
    assert!(open(&file, &out2, false).is_err(), "a folder with evaluations needs --resume");
    let cal2 = open(&file, &out2, true).unwrap();
    assert_eq!(cal2.journalled, keep);
    let res2 = cal2.run(None, |_| {}).unwrap();
    assert_eq!(res2.outcome, res.outcome);
    assert_eq!(res2.reused, keep, "every journalled evaluation reused");
    assert_eq!(res2.simulated + keep, res.simulated);
    report::write(&cal2, &res2).unwrap();
    let mut doc2: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out2.join("calibration.json")).unwrap()).unwrap();
    for k in ["simulated", "reused"] {
        doc2[k] = doc[k].clone();
    }
    assert_eq!(doc2, doc);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A parameter no observation sees (bearing one's friction, levitated: no contact) is flagged
/// as without effect and named among those the observations do not fix.
#[test]
fn a_parameter_without_effect_is_flagged() {
    let dir = temp("no-effect");
    let file = dir.join("no_effect.toml");
    std::fs::write(
        &file,
        r#"version = 1
base = "rig.toml"
[[parameters]]
key = "unbalance[0].magnitude"
name = "m1"
start = "150 g*mm"
bounds = ["50 g*mm", "400 g*mm"]
[[parameters]]
key = "backup_bearings[0].friction"
name = "mu"
start = 0.2
bounds = [0.1, 0.3]
[[observations]]
name = "u1"
kind = "unbalance"
speeds = ["1000 rpm", "2000 rpm", "3000 rpm"]
settle = "0.1 s"
duration = "0.3 s"
balance = "model"
figure = "magnitude"
plane = "amb1"
target = "163 g*mm"
tolerance = "2 g*mm"
[[observations]]
name = "orbit"
kind = "levitated_orbit"
station = "bb1"
speed = "2500 rpm"
settle = "0.1 s"
duration = "0.3 s"
target = "50 um"
tolerance = "5 um"
[fit]
max_evaluations = 30
"#,
    )
    .unwrap();
    let cal = open(&file, &dir.join("out"), false).unwrap();
    let res = cal.run(Some(1), |_| {}).unwrap();
    let id = &res.identifiability;
    assert_eq!(id.no_effect, vec![1], "{id:?}");
    assert!(id.sigma_u[1].is_none() && id.sigma_u[0].is_some(), "{id:?}");
    let text = report::identifiability_text(&cal, &res).join("\n");
    assert!(text.contains("these parameters are not fixed by the observations: mu"), "{text}");
    assert!(text.contains("mu: no observation depends on it"), "{text}");
    let (_, plot_error) = report::write(&cal, &res).unwrap();
    assert!(plot_error.is_none());
    let json = std::fs::read_to_string(dir.join("out/calibration.json")).unwrap();
    assert!(!json.contains("NaN") && json.contains("\"no_effect\": true"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each bad file carries its expected errors as `# ERROR: <text>` comments beside the bad line;
/// every text must be in the message, and no bad file may load.
#[test]
fn bad_files_name_the_key_the_value_and_what_was_expected() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/calibration/bad");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let expected: Vec<&str> =
            text.lines().filter_map(|l| l.split_once("# ERROR:").map(|(_, e)| e.trim())).collect();
        assert!(!expected.is_empty(), "{}: no # ERROR: comment", f.display());
        let e = match load_spec(&f) {
            Ok(_) => panic!("{} loads", f.display()),
            Err(e) => format!("{e:#}"),
        };
        for x in expected {
            assert!(e.contains(x), "{}: `{x}` not in\n{e}", f.display());
        }
    }
}

/// The sleeved coast-down (§4.6) on the thesis rig: the bearing torque is the rig's Palmgren
/// race drag at the contact loads (2.4e-3 N·m at the static loads, docs/identify/coast.md; the
/// unbalance's rotating force raises the mean load at 431 rad/s), and proportional to Z.
#[test]
fn the_sleeved_coast_down_gives_the_race_drag() {
    let dir = temp("coast");
    let file = dir.join("coast.toml");
    std::fs::write(
        &file,
        r#"version = 1
base = "thesis_rig"
[[parameters]]
keys = ["backup_bearings[0].race_drag.palmgren.z", "backup_bearings[1].race_drag.palmgren.z"]
name = "Z"
start = 0.001
bounds = [1e-4, 0.1]
scale = "log"
[[observations]]
name = "torque"
kind = "coast_down"
speed = "431 rad/s"
window = "0.3 s"
target = "0.29 N*m"
tolerance = "0.02 N*m"
"#,
    )
    .unwrap();
    let (spec, _) = load_spec(&file).unwrap();
    let t1 = bbsim_core::calibrate::evaluate(&spec, &[0.001])[0].clone().unwrap();
    let t2 = bbsim_core::calibrate::evaluate(&spec, &[0.002])[0].clone().unwrap();
    eprintln!("bearing torque: Z 0.001 → {t1:.4e} N·m, Z 0.002 → {t2:.4e} N·m");
    assert!(t1 > 2.3e-3 && t1 < 3.0e-3, "{t1}");
    assert!((t2 / t1 - 2.0).abs() < 0.05, "{t1} {t2}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured record against a simulated channel: the record made by the model itself at
/// 163 g·mm (bearing one's x in µm) gives an RMS difference of 0 there and more elsewhere (a
/// short drop: 0.2 s levitated, 0.2 s in the bearings).
#[test]
fn a_record_compares_sample_by_sample() {
    let dir = temp("record");
    let sets = ["event.failure_time=\"0.2 s\"".to_string(), "event.end_time=\"0.4 s\"".to_string()];
    let text = bbsim_core::io::overrides::apply_overrides(&rig_text(), &sets).unwrap();
    let model = bbsim_core::io::parse_model(&text, "rig").unwrap();
    let mut sim = bbsim_core::simulation::Simulation::new(&model).unwrap();
    let c = sim.channels().iter().position(|n| n == "bb1_x_m").unwrap();
    let mut csv = String::from("t_s,x_um\n");
    sim.run(|row| csv += &format!("{:?},{:?}\n", row[0], row[c] * 1e6), |_, _| {}).unwrap();
    std::fs::write(dir.join("measured.csv"), csv).unwrap();
    let file = dir.join("record.toml");
    std::fs::write(
        &file,
        r#"version = 1
base = "rig.toml"
set = ['event.failure_time="0.2 s"', 'event.end_time="0.4 s"']
[[parameters]]
key = "unbalance[0].magnitude"
start = "163 g*mm"
bounds = ["50 g*mm", "400 g*mm"]
[[observations]]
name = "bb1 x"
kind = "record"
file = "measured.csv"
column = "x_um"
channel = "bb1_x_m"
from = "0.1 s"
tolerance = 1e-6
"#,
    )
    .unwrap();
    let (spec, _) = load_spec(&file).unwrap();
    let same = bbsim_core::calibrate::evaluate(&spec, &[163.0])[0].clone().unwrap();
    let other = bbsim_core::calibrate::evaluate(&spec, &[300.0])[0].clone().unwrap();
    eprintln!("RMS: {same:e} m at the record's own values, {other:e} m at 300 g·mm");
    assert!(same < 1e-12, "{same}");
    assert!(other > 1e-6, "{other}");
    let _ = std::fs::remove_dir_all(&dir);
}
