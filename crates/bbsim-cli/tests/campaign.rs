//! `bbsim campaign` end to end: the files, a resume after a cut journal giving the
//! uninterrupted results, a resume with more drops, and a seizure ending the campaign.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bbsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().expect("run bbsim")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-campaign-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// The built-in rig's campaign, its drops cut to 1.3 s (0.3 s in the bearings), `drops` of them
/// 60 s apart, the rotor spun up again over 20 s with 5 W into each rotor section at speed (a
/// resume then also carries the drops' speeds), into `out`.
fn campaign(out: &Path, drops: usize, extra: &[&str]) -> Output {
    let drops = format!(
        "campaign={{ drops = {drops}, interval = \"60 s\", spin_up = {{ time = \"20 s\", rotor_loss = \"5 W\" }} }}"
    );
    let mut args = vec!["campaign", "-o", out.to_str().unwrap(), "--set", "event.end_time=\"1.3 s\"", "--set", &drops];
    args.extend(extra);
    bbsim(&args)
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn read(p: PathBuf) -> String {
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn a_campaign_writes_its_table_and_resumes_to_the_same_results() {
    let whole = tmp("whole");
    let o = campaign(&whole, 3, &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("no drop passes the limit of 150 °C"), "{}", text(&o));
    for f in ["campaign.csv", "campaign.parquet", "campaign.json", "drops.jsonl", "campaign_temperatures.png", "campaign_rdq.svg"] {
        assert!(whole.join(f).exists(), "{f}");
    }
    let csv = read(whole.join("campaign.csv"));
    let header = csv.lines().next().unwrap();
    for col in ["drop", "start_s", "status", "bb1_vval", "bb1_rdq", "bb1_impulse_n_s", "bb1_heat_j", "bb1_max_journal_temp_c", "bb2_max_race_temp_c"] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    assert_eq!(csv.lines().count(), 4, "{csv}");
    let summary: serde_json::Value = serde_json::from_str(&read(whole.join("campaign.json"))).unwrap();
    assert_eq!(summary["drops_run"], 3);
    assert_eq!(summary["ended"], "after its last drop");
    assert!(summary["trend"]["rdq"]["bb1"]["upward"].is_boolean(), "{summary}");

    // two drops, then resumed to three: the same table, bit for bit
    let part = tmp("part");
    assert!(campaign(&part, 2, &[]).status.success());
    let o = campaign(&part, 3, &[]);
    assert!(!o.status.success() && text(&o).contains("--resume"), "{}", text(&o));
    let o = campaign(&part, 3, &["--resume"]);
    assert!(o.status.success() && text(&o).contains("2 done before, 1 to run"), "{}", text(&o));
    assert_eq!(read(part.join("campaign.csv")), csv);

    // a journal cut inside its last line and a byte that is not UTF-8 after the first: the
    // first drop is kept, the others run again, the same results
    let journal = part.join("drops.jsonl");
    let lines = read(journal.clone());
    let first = lines.lines().next().unwrap();
    let mut damaged = format!("{first}\n").into_bytes();
    damaged.extend(b"\xff\n");
    damaged.extend(&lines.lines().nth(2).unwrap().as_bytes()[..40]);
    std::fs::write(&journal, damaged).unwrap();
    let o = campaign(&part, 3, &["--resume"]);
    assert!(o.status.success() && text(&o).contains("1 done before, 2 to run"), "{}", text(&o));
    assert!(text(&o).contains("run again"), "{}", text(&o));
    assert_eq!(read(part.join("campaign.csv")), csv);

    // another campaign in the same folder is refused
    let o = bbsim(&["campaign", "-o", part.to_str().unwrap(), "--resume", "--set", "campaign.interval=\"1 s\""]);
    assert!(!o.status.success() && text(&o).contains("another campaign"), "{}", text(&o));
}

/// A seizure ends the campaign at its drop, said and journalled; the limit is named. BB1's
/// journal layer of 10 mJ/K, cut from the rotor, takes all the contact's heat: the first drop
/// heats it past 150 °C, and, keeping its heat, the second closes the clearance.
#[test]
fn a_seizure_ends_the_campaign() {
    let out = tmp("seize");
    let hot = "backup_bearings[0].thermal={ journal_share = 1, capacity = { journal = \"0.01 J/K\" }, conductance = { journal_rotor = 0 }, growth = { expansion = \"1e-4 1/K\", layer_share = 1 } }";
    let o = campaign(&out, 3, &["--set", hot]);
    assert!(o.status.success(), "{}", text(&o));
    let t = text(&o);
    assert!(t.contains("ended early") && t.contains("seized"), "{t}");
    assert!(t.contains("the limit of 150 °C is first passed at drop 1 (bb1 journal"), "{t}");
    let summary: serde_json::Value = serde_json::from_str(&read(out.join("campaign.json"))).unwrap();
    assert_eq!(summary["drops_run"], 2);
    assert!(summary["ended"].as_str().unwrap().starts_with("early, at drop 2"), "{summary}");
    assert_eq!(summary["first_over_limit"]["drop"], 1);
}

/// Campaigns are sweep axes: a sweep whose base has a `[campaign]` runs a campaign per point,
/// its columns the last drop's figures and the campaign's own, the same as `bbsim campaign`'s.
#[test]
fn a_campaign_is_a_sweep_run() {
    let d = tmp("sweep");
    std::fs::create_dir_all(&d).unwrap();
    let rig = std::fs::read_to_string(format!("{}/../../examples/thesis_rig.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let rig = rig.replacen("[[backup_bearings]]\nname = \"bb1\"\n", "[[backup_bearings]]\nname = \"bb1\"\nthermal = \"thesis\"\n", 1);
    std::fs::write(d.join("rig.toml"), rig + "\n[campaign]\ndrops = 3\n").unwrap();
    std::fs::write(
        d.join("sweep.toml"),
        r#"version = 1
name = "campaigns"
base = "rig.toml"
[[axes]]
keys = ["event.end_time"]
values = ["1.3 s"]
[[axes]]
keys = ["campaign.interval"]
values = ["60 s", "600 s"]
"#,
    )
    .unwrap();
    let out = d.join("out");
    let o = bbsim(&["sweep", d.join("sweep.toml").to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = read(out.join("results.csv"));
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|c| *c == name).unwrap_or_else(|| panic!("{name} in {header:?}"));
    let rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(str::to_string).collect()).collect();
    assert_eq!(rows.len(), 2);
    for r in &rows {
        assert_eq!(r[col("campaign_drops_run")], "3");
        assert_eq!(r[col("campaign_first_over_limit")], "");
    }
    let peak = |r: &Vec<String>| r[col("bb1_campaign_max_race_temp_c")].parse::<f64>().unwrap();
    assert!(peak(&rows[0]) > peak(&rows[1]), "a shorter interval leaves the race warmer");

    // the 60 s point is `bbsim campaign`'s
    let c = tmp("sweep-campaign");
    let o = bbsim(&[
        "campaign",
        d.join("rig.toml").to_str().unwrap(),
        "-o",
        c.to_str().unwrap(),
        "--set",
        "event.end_time=\"1.3 s\"",
        "--set",
        "campaign.interval=\"60 s\"",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let summary: serde_json::Value = serde_json::from_str(&read(c.join("campaign.json"))).unwrap();
    assert_eq!(summary["peaks"]["bb1"]["max_race_temp_c"].as_f64().unwrap(), peak(&rows[0]));
}
