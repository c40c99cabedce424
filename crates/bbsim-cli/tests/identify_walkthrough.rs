//! The walkthrough of examples/identify/README.md, run as written: records → identify →
//! apply → drop. Each command must succeed, each model it writes must load, and the last model
//! must carry the built-in rig's parameters the records were made with, within the uncertainty
//! each subcommand states (its `--json` σ; 3σ).

use std::path::{Path, PathBuf};
use std::process::Command;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

/// The commands of the README's first `sh` block, continuation lines joined.
fn walkthrough() -> Vec<String> {
    let md = std::fs::read_to_string(repo().join("examples/identify/README.md")).unwrap();
    let block = md.split("```sh\n").nth(1).and_then(|b| b.split("```").next()).expect("a sh block");
    block.replace("\\\n", " ").lines().map(str::trim).filter(|l| l.starts_with("bbsim ")).map(String::from).collect()
}

/// Shell words: whitespace-separated, double quotes grouping; `*` in the last path component
/// expanded against the repository (sorted), `out/` moved into `tmp`.
fn words(cmd: &str, tmp: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let (mut w, mut quoted, mut any) = (String::new(), false, false);
    for c in cmd.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any || !w.is_empty() {
                    out.push(std::mem::take(&mut w));
                }
                any = false;
            }
            c => w.push(c),
        }
    }
    if any || !w.is_empty() {
        out.push(w);
    }
    let mut expanded = Vec::new();
    for w in out.into_iter().skip(1) {
        if let Some(rest) = w.strip_prefix("out/") {
            expanded.push(tmp.join(rest).display().to_string());
        } else if w.contains('*') && w.contains('/') && !w.contains(' ') {
            let p = Path::new(&w);
            let (dir, pat) = (p.parent().unwrap(), p.file_name().unwrap().to_str().unwrap());
            let (pre, post) = pat.split_once('*').unwrap();
            let mut hits: Vec<String> = std::fs::read_dir(repo().join(dir))
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
                .filter(|n| n.starts_with(pre) && n.ends_with(post))
                .map(|n| dir.join(n).display().to_string())
                .collect();
            hits.sort();
            assert!(!hits.is_empty(), "{w} matches nothing");
            expanded.extend(hits);
        } else {
            expanded.push(w);
        }
    }
    expanded
}

fn bbsim(args: &[String]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).current_dir(repo()).output().unwrap();
    (o.status.success(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

/// The value after `--flag` in `args`.
fn flag<'a>(args: &'a [String], name: &str) -> &'a str {
    &args[args.iter().position(|a| a == name).unwrap_or_else(|| panic!("no {name} in {args:?}")) + 1]
}

#[test]
fn the_identify_walkthrough_runs_and_recovers_the_rig() {
    let tmp = std::env::temp_dir().join(format!("bbsim-identify-walkthrough-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let cmds = walkthrough();
    assert!(cmds.iter().filter(|c| c.starts_with("bbsim identify")).count() >= 4, "{cmds:?}");
    let mut json = std::collections::HashMap::new();
    let mut last_model = None;
    for cmd in &cmds {
        let mut args = words(cmd, &tmp);
        if args[0] == "run" {
            // the drop, shortened: the identified model simulates
            args.extend(["--no-plots".into(), "--set".into(), "event.end_time=\"1.2 s\"".into()]);
        }
        let (ok, stdout, stderr) = bbsim(&args);
        assert!(ok, "`{cmd}` failed:\n{stdout}\n{stderr}");
        if args[0] == "identify" {
            let mut j: Vec<String> = args.clone();
            if let Some(i) = j.iter().position(|a| a == "--apply") {
                let out = PathBuf::from(flag(&args, "--out"));
                let text = std::fs::read_to_string(&out).unwrap();
                bbsim_core::io::parse_model(&text, "step").unwrap_or_else(|e| panic!("{}: {e}", out.display()));
                last_model = Some(out.clone());
                j.drain(i..i + 2);
            }
            // the same identification as JSON, for its σ
            let o = j.iter().position(|a| a == "--out").unwrap();
            j[o + 1] = tmp.join(format!("{}_json", args[1])).display().to_string();
            j.push("--json".into());
            let (ok, stdout, stderr) = bbsim(&j);
            assert!(ok, "{j:?}: {stderr}");
            let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
            json.insert(args[1].clone(), v);
        }
    }
    let model = bbsim_core::io::load_model(last_model.as_ref().unwrap()).unwrap();
    let within = |what: &str, got: f64, truth: f64, sigma: f64| {
        assert!(sigma > 0.0 && (got - truth).abs() <= 3.0 * sigma, "{what}: {got} vs {truth} (σ {sigma})");
    };
    let c = &json["clearance"];
    let bb1 = &model.backup_bearings[0].1;
    within("clearance", bb1.contact.clearance, 290e-6, c["radius_std_m"].as_f64().unwrap());
    within("offset x", bb1.offset[0], 0.0, c["centre_std_m"][0].as_f64().unwrap());
    within("offset y", bb1.offset[1], 0.0, c["centre_std_m"][1].as_f64().unwrap());
    let planes = json["unbalance"]["planes"].as_array().unwrap();
    for (u, (p, truth)) in model.unbalance.iter().zip(planes.iter().zip([163e-6, 128e-6])) {
        within("unbalance", u.magnitude, truth, p["magnitude_std_kg_m"].as_f64().unwrap());
    }
    let f = &json["friction"];
    for (_, b) in &model.backup_bearings {
        within("friction", b.contact.friction, 0.204, f["mu_total_std"].as_f64().unwrap());
    }
    // the windage: α(ω) against the rig's own at speeds across the measured range, σ from the
    // coefficients' covariance
    let rig = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
    let w = &json["windage"];
    let cov: Vec<Vec<f64>> = serde_json::from_value(w["coefficients_covariance"].clone()).unwrap();
    let (lo, hi) = (w["range_rad_s"][0].as_f64().unwrap(), w["range_rad_s"][1].as_f64().unwrap());
    for k in 0..10 {
        let om = lo + (hi - lo) * (k as f64 + 0.5) / 10.0;
        let alpha = |m: &bbsim_core::model::Model| m.rotor_drag.torque(1.0, om).torque;
        let g = [1.0, om, om * om];
        let var: f64 = (0..3).map(|i| (0..3).map(|j| g[i] * cov[i][j] * g[j]).sum::<f64>()).sum();
        within("windage α", alpha(&model), alpha(&rig), var.sqrt());
    }
    // the bearings' rotor-level torque against the rig's Palmgren races at their static loads
    // (34.7 N each, half the rotor's weight), referred to the rotor by the rolling ratio
    let rig_torque: f64 = rig
        .backup_bearings
        .iter()
        .map(|(_, b)| b.race_drag_torque(100.0, 34.7).torque.abs() * b.contact.journal_radius / b.contact.race_radius)
        .sum();
    assert!((rig_torque - 2.397e-3).abs() < 2e-6, "{rig_torque}");
    let bf = &json["bearing-friction"];
    let (a, sa) = (bf["coefficients"]["a_n_m"].as_f64().unwrap(), bf["coefficients_std"]["a_n_m"].as_f64().unwrap());
    within("bearing torque", a, rig_torque, sa);
    let r = &json["runout"];
    assert!(r["revolutions"].as_u64().unwrap() >= 3 && r["repeatability_m"].as_f64().unwrap() < 1e-6, "{r}");
    std::fs::remove_dir_all(&tmp).ok();
}
