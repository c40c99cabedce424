//! No nonsense accepted (issue 12): errors that keep their place, `analyze` that refuses
//! nonsense inputs, a sweep journal checked before it is trusted, and warnings in summary.json.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bbsim(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().unwrap();
    (o.status.success(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-no-nonsense-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Part 6: `--set` names what is wrong with an index; `run --set` keeps the line and column of
/// a TOML syntax error in the model file.
#[test]
fn set_errors_name_the_index_and_toml_errors_keep_their_line() {
    for (set, want) in [
        ("backup_bearings[-1].friction=0.1", "no negative index"),
        ("backup_bearings[a].friction=0.1", "`a` is not a whole number"),
        ("backup_bearings[].friction=0.1", "the index is empty"),
        ("backup_bearings[99999999999999999999].friction=0.1", "far beyond"),
    ] {
        let (ok, _, err) = bbsim(&["check", "--set", set]);
        assert!(!ok && err.contains(want) && !err.contains("KEY=VALUE"), "{set}: {err}");
    }
    let dir = temp("toml");
    let model = dir.join("broken.toml");
    std::fs::write(&model, "version = 1\n\n[event\ndrop_speed = 1\n").unwrap();
    let out = dir.join("out");
    let m = model.to_str().unwrap();
    for args in [
        vec!["check", m],
        vec!["check", m, "--set", "event.end_time=0.01"],
        vec!["run", m, "--set", "event.end_time=0.01", "--out", out.to_str().unwrap()],
    ] {
        let (ok, _, err) = bbsim(&args);
        let at_line_3 = err.contains("broken.toml:3:") || err.contains("line 3, column");
        assert!(!ok && at_line_3 && err.contains("not valid TOML"), "{args:?}: {err}");
    }
}

/// Part 6: a folder that cannot be written is named in the error.
#[test]
fn an_unwritable_out_is_named() {
    let dir = temp("readonly");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // a file where the folder should be: no permissions needed to make it fail, also as root
    let blocked = out.join("blocked");
    std::fs::write(&blocked, "a file, not a folder").unwrap();
    let (ok, _, err) = bbsim(&[
        "run",
        "--set",
        "event.end_time=0.01",
        "--set",
        "event.failure_time=0.005",
        "--no-plots",
        "--out",
        blocked.join("drop").to_str().unwrap(),
    ]);
    assert!(!ok && err.contains(blocked.join("drop").to_str().unwrap()), "{err}");
}

/// Part 7: `analyze` refuses what would give NaN or a confident number from nonsense.
#[test]
fn analyze_refuses_nonsense() {
    let dir = temp("analyze");
    let rec = dir.join("rec.csv");
    let mut csv = String::from("t_s,x_m,y_m\n");
    for i in 0..2000 {
        let t = i as f64 * 1e-4;
        csv += &format!("{t},{},{}\n", 2e-4 * (300.0 * t).cos(), 2e-4 * (300.0 * t).sin());
    }
    std::fs::write(&rec, csv).unwrap();
    let r = rec.to_str().unwrap();
    let base = ["analyze", r, "--clearance", "290 um"];
    let with = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        bbsim(&a)
    };
    let rdq = ["--speed", "4119 rpm", "--stiffness", "1e8 N/m", "--damping", "2000 N*s/m", "--mass", "3.5 kg"];
    let (ok, _, err) = with(&[&rdq[..], &["--max-force", "10 kN", "--rated-speed", "14000 rpm"]].concat());
    assert!(ok, "{err}");
    for (extra, want) in [
        (vec!["--window", "0"], "--window 0"),
        (vec!["--fs", "0"], "--fs 0"),
        ([&rdq[..], &["--max-force", "0 N", "--rated-speed", "14000 rpm"]].concat(), "--max-force 0 N"),
        ([&rdq[..], &["--max-force", "10 kN", "--rated-speed", "0 rpm"]].concat(), "--rated-speed 0 rpm"),
        (
            [
                "--speed",
                "4119 rpm",
                "--stiffness",
                "1e8",
                "--damping",
                "0",
                "--mass",
                "0 kg",
                "--max-force",
                "1e4",
                "--rated-speed",
                "14000 rpm",
            ]
            .to_vec(),
            "--mass 0 kg",
        ),
        // a negative number without `=`: read as the value, then refused for what it is
        (
            [
                "--speed",
                "4119 rpm",
                "--stiffness",
                "-1e8",
                "--damping",
                "0",
                "--mass",
                "3 kg",
                "--max-force",
                "1e4",
                "--rated-speed",
                "14000 rpm",
            ]
            .to_vec(),
            "--stiffness -1e8",
        ),
    ] {
        let (ok, out, err) = with(&extra);
        assert!(!ok && err.contains(want) && !out.contains("NaN"), "{extra:?}: {err}");
    }
    let one = dir.join("one.csv");
    std::fs::write(&one, "t_s,x_m,y_m\n0,1e-4,0\n").unwrap();
    let (ok, _, err) = bbsim(&["analyze", one.to_str().unwrap(), "--clearance", "290 um"]);
    assert!(!ok && err.contains("at least two samples"), "{err}");
}

fn tiny_sweep(dir: &Path) -> PathBuf {
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        "version = 1\nname = \"tiny\"\nbase = \"thesis_rig\"\n\
         set = [\"rotor.kind=\\\"rigid\\\"\", \"event.end_time=0.03\", \"event.failure_time=0.01\"]\n\
         [[axes]]\nkeys = [\"backup_bearings[0].friction\"]\nname = \"mu\"\nvalues = [0.1, 0.2, 0.3]\n",
    )
    .unwrap();
    p
}

/// The tiny sweep, run to its end in a fresh folder: (sweep file, out folder).
fn finished_tiny_sweep(name: &str) -> (PathBuf, PathBuf) {
    let dir = temp(name);
    let file = tiny_sweep(&dir);
    let out = dir.join("out");
    let (ok, _, err) = bbsim(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    (file, out)
}

/// A results.csv's lines without their last column (`wall_s`, the only one that differs
/// between identical runs).
fn without_wall_column(csv: &str) -> Vec<String> {
    csv.lines().map(|l| l.rsplit_once(',').map_or(l, |(a, _)| a).to_string()).collect()
}

/// The journal's records, without their checksums (a record edited by a test is then an
/// unsealed one, checked on its contents alone).
fn journal_lines(out: &Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(out.join("runs.jsonl"))
        .unwrap()
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("crc32");
            v
        })
        .collect()
}

/// Part 8: each journal record is checked against the design before it is trusted; a bad one
/// is reported, dropped and rerun, and the valid records after a garbage line are kept.
#[test]
fn a_resumed_sweep_checks_its_journal() {
    let (file, out) = finished_tiny_sweep("journal");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let good = journal_lines(&out);
    assert_eq!(good.len(), 3);
    let csv0 = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let by_id = |id: u64| good.iter().find(|v| v["run"] == id).unwrap().clone();
    // run 0 with run 1's params, a duplicate of run 2, a run out of range, garbage in the
    // middle, then the valid record of run 1
    let mut wrong = by_id(0);
    wrong["params"] = by_id(1)["params"].clone();
    let mut out_of_range = by_id(2);
    out_of_range["run"] = serde_json::json!(99);
    let text = [wrong.to_string(), by_id(2).to_string(), by_id(2).to_string(), out_of_range.to_string()].join("\n")
        + "\n{ this is not json\n"
        + &by_id(1).to_string()
        + "\n";
    std::fs::write(out.join("runs.jsonl"), text).unwrap();
    let (ok, stdout, err) = bbsim(&["sweep", f, "--out", o, "--resume"]);
    assert!(ok, "{err}");
    assert!(err.contains("line 1: run 0's params"), "{err}");
    assert!(err.contains("line 3: a second record of run 2"), "{err}");
    assert!(err.contains("line 4: run 99 is out of range"), "{err}");
    assert!(err.contains("line 5: not a JSON record"), "{err}");
    // runs 1 and 2 kept (run 1 after the garbage line), run 0 done again
    assert!(stdout.contains("2 done before, 1 to run"), "{stdout}");
    let lines = journal_lines(&out);
    assert_eq!(lines.len(), 3);
    let mut ids: Vec<u64> = lines.iter().map(|v| v["run"].as_u64().unwrap()).collect();
    ids.sort();
    assert_eq!(ids, [0, 1, 2]);
    // the tables are those of the first sweep, wall times aside
    assert_eq!(
        without_wall_column(&std::fs::read_to_string(out.join("results.csv")).unwrap()),
        without_wall_column(&csv0)
    );
}

/// Part 6: `--resume` into a folder whose runs.jsonl is empty (killed before the first run
/// finished) continues the sweep instead of calling it another sweep's.
#[test]
fn resume_with_an_empty_journal_starts_the_sweep() {
    let dir = temp("empty");
    let file = tiny_sweep(&dir);
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("runs.jsonl"), "").unwrap();
    let (ok, stdout, err) = bbsim(&["sweep", file.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume"]);
    assert!(ok && stdout.contains("0 done before, 3 to run"), "{stdout}{err}");
}

/// Part 9: the doubts of a run are in summary.json (`{code, message, key}`), on the terminal
/// and in report.html: a soft contact (deep penetration) and a drop above the rated speed.
#[test]
fn warnings_reach_summary_terminal_and_report() {
    let dir = temp("warnings");
    let out = dir.join("drop");
    let (ok, _, err) = bbsim(&[
        "run",
        "--set",
        "rotor.kind=\"rigid\"",
        "--set",
        "event.end_time=0.1",
        "--set",
        "event.failure_time=0.02",
        "--set",
        "backup_bearings[0].stiffness=\"1e5 N/m\"",
        "--set",
        "backup_bearings[1].rated_speed=\"3000 rpm\"",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let ws = s["warnings"].as_array().unwrap();
    let find = |code: &str| ws.iter().find(|w| w["code"] == code).unwrap_or_else(|| panic!("no {code} in {ws:?}"));
    assert_eq!(find("deep-penetration")["key"], "backup_bearings[0].stiffness");
    assert_eq!(find("above-rated-speed")["key"], "event.drop_speed");
    assert!(
        err.contains("warning: backup_bearings[0].stiffness: the rotor went") && err.contains("[deep-penetration]"),
        "{err}"
    );
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("<h2>Warnings</h2>") && report.contains("[deep-penetration]"));
}

/// The corpus's bad records for `analyze`: each refused with the file (and the column or row
/// where there is one), none panics, none prints NaN.
#[test]
fn analyze_refuses_every_bad_record_of_the_corpus() {
    let dir = temp("records");
    let good: String = (0..200).map(|i| format!("{},{},{}\n", i as f64 * 1e-4, 1e-4, -1e-4)).collect();
    let cases: Vec<(&str, String, &str)> = vec![
        ("empty", String::new(), "empty.csv"),
        ("header only", "t_s,x_m,y_m\n".into(), "no data rows"),
        ("one row", "t_s,x_m,y_m\n0,1e-4,0\n".into(), "at least two samples"),
        ("no x column", format!("t_s,q_m,y_m\n{good}"), "x_m"),
        ("NaN", format!("t_s,x_m,y_m\n{good}0.03,NaN,0\n"), "x_m"),
        ("inf", format!("t_s,x_m,y_m\n{good}0.03,inf,0\n"), "x_m"),
        ("a word", format!("t_s,x_m,y_m\n{good}0.03,abc,0\n"), "x_m"),
        ("time backwards", format!("t_s,x_m,y_m\n{good}0.001,0,0\n"), "time must increase"),
        ("uneven time", format!("t_s,x_m,y_m\n{good}0.5,0,0\n"), "not evenly spaced"),
        ("short row", format!("t_s,x_m,y_m\n{good}0.03,0\n"), "bad.csv"),
        ("random bytes", "\u{1}\u{2}\u{fffd}t_s,,\n\u{0}\n".into(), "bad.csv"),
    ];
    for (what, text, want) in cases {
        let name = if what == "empty" { "empty.csv" } else { "bad.csv" };
        let p = dir.join(name);
        std::fs::write(&p, &text).unwrap();
        let (ok, out, err) = bbsim(&["analyze", p.to_str().unwrap(), "--clearance", "290 um"]);
        assert!(!ok, "{what}: accepted: {out}");
        assert!(err.contains(want), "{what}: {err}");
        assert!(!err.contains("panicked") && !out.contains("NaN"), "{what}: {err}");
    }
}

/// The ids of the runs a resumed sweep trusts from its journal as it stands (the journal is
/// rewritten without the lines it rejects, as `--resume` reads it), or the error that refuses it.
fn trusted(sw: &bbsim_output::sweep::Sweep) -> Result<Vec<usize>, String> {
    Ok(sw.read_journal().map_err(|e| format!("{e:#}"))?.records.into_keys().collect())
}

/// Issue 25, part 1: a byte-level corpus on a real journal (three runs). Every line cut at every
/// byte (the rest of the file after it), every byte changed to 0xff and every bit 0 flipped,
/// 0xff inserted before every byte, and the journal re-encoded as UTF-16 or UTF-32. Each case:
/// the journal rewritten by the resume holds only lines of the original, every run whose line is
/// untouched is kept (a cut line runs into the next one, so that one is lost too), and
/// a wide encoding is refused by name with the file left as it was. Then the issue's own
/// reproduction and two more cases resume end to end to the uninterrupted results.csv, and a
/// results.csv is never replaced by a shorter table.
#[test]
fn no_damaged_journal_loses_or_hides_a_result() {
    let (file, out) = finished_tiny_sweep("corpus");
    let (f, o) = (file.to_str().unwrap(), out.to_str().unwrap());
    let journal = out.join("runs.jsonl");
    let original = std::fs::read(&journal).unwrap();
    let csv0 = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&[u8]> = original.split_inclusive(|&b| b == b'\n').collect();
    assert_eq!(lines.len(), 3);
    let id_of = |l: &[u8]| -> usize {
        let v: serde_json::Value = serde_json::from_slice(l).unwrap();
        v["run"].as_u64().unwrap() as usize
    };
    let ids: Vec<usize> = lines.iter().map(|l| id_of(l)).collect();
    // the line (index) each byte of the file belongs to
    let line_of: Vec<usize> = lines.iter().enumerate().flat_map(|(i, l)| std::iter::repeat(i).take(l.len())).collect();
    let sw = bbsim_output::sweep::open(&file, &out, true, None).unwrap();
    let mut cases = 0;
    let mut check = |bytes: Vec<u8>, lost: &[usize], what: &str| {
        std::fs::write(&journal, &bytes).unwrap();
        let kept = trusted(&sw).unwrap_or_else(|e| panic!("{what}: {e}"));
        for (i, id) in ids.iter().enumerate() {
            assert!(lost.contains(&i) || kept.contains(id), "{what}: run {id} (line {}) lost; kept {kept:?}", i + 1);
        }
        let after = std::fs::read(&journal).unwrap();
        for l in after.split_inclusive(|&b| b == b'\n') {
            assert!(
                lines.contains(&l),
                "{what}: the journal keeps a line that is not the original's: {:?}",
                String::from_utf8_lossy(l)
            );
        }
        assert_eq!(after.split_inclusive(|&b| b == b'\n').count(), kept.len(), "{what}");
        cases += 1;
    };
    // every line cut at every byte, the rest of the file after it
    for (i, l) in lines.iter().enumerate() {
        for k in 0..l.len() {
            let bytes =
                [&original[..line_of.iter().position(|&x| x == i).unwrap() + k], &lines[i + 1..].concat()[..]].concat();
            let lost: Vec<usize> = if k == 0 { vec![i] } else { vec![i, i + 1] };
            check(bytes, &lost, &format!("line {} cut at byte {k}", i + 1));
        }
    }
    // every byte changed to 0xff, or its lowest bit flipped; 0xff inserted before every byte
    for p in 0..original.len() {
        let i = line_of[p];
        let lost = if original[p] == b'\n' { vec![i, i + 1] } else { vec![i] };
        for new in [0xff, original[p] ^ 1] {
            let mut b = original.clone();
            b[p] = new;
            check(b, &lost, &format!("byte {p} set to 0x{new:02x}"));
        }
        let mut b = original.clone();
        b.insert(p, 0xff);
        check(b, &[i], &format!("0xff inserted at byte {p}"));
    }
    // the journal re-encoded: refused by name, nothing changed
    let text = String::from_utf8(original.clone()).unwrap();
    let wide: [(&str, Vec<u8>); 4] = [
        ("UTF-16LE", [vec![0xff, 0xfe], text.encode_utf16().flat_map(|u| u.to_le_bytes()).collect()].concat()),
        ("UTF-16BE", text.encode_utf16().flat_map(|u| u.to_be_bytes()).collect()),
        ("UTF-16LE", text.encode_utf16().flat_map(|u| u.to_le_bytes()).collect()),
        ("UTF-32LE", text.chars().flat_map(|c| (c as u32).to_le_bytes()).collect()),
    ];
    for (enc, bytes) in wide {
        std::fs::write(&journal, &bytes).unwrap();
        let e = trusted(&sw).expect_err(enc);
        assert!(e.contains(enc) && e.contains("nothing was changed"), "{e}");
        assert_eq!(std::fs::read(&journal).unwrap(), bytes, "{enc}: the file was changed");
    }
    assert_eq!(cases, 4 * original.len(), "a cut at every byte, two changes of it and an insertion before it");

    // end to end: the reproduction (a 0xff line appended to a finished sweep), a record
    // cut in the middle, a digit changed; each resumes to the uninterrupted tables
    let digit = original.iter().position(|b| b.is_ascii_digit() && b != &b'0').unwrap();
    let mut changed = original.clone();
    changed[digit] = if changed[digit] == b'9' { b'8' } else { changed[digit] + 1 };
    for (what, bytes) in [
        ("0xff appended", [original.clone(), b"\xff\n".to_vec()].concat()),
        ("line 2 cut", [lines[0], &lines[1][..40], lines[2]].concat()),
        ("a digit changed", changed),
    ] {
        std::fs::write(&journal, &bytes).unwrap();
        let (ok, stdout, err) = bbsim(&["sweep", f, "--out", o, "--resume"]);
        assert!(ok, "{what}: {err}");
        assert!(err.contains("warning:") && !stdout.contains("0 done before"), "{what}: {stdout}{err}");
        assert_eq!(
            without_wall_column(&std::fs::read_to_string(out.join("results.csv")).unwrap()),
            without_wall_column(&csv0),
            "{what}"
        );
        assert_eq!(std::fs::read(&journal).unwrap().split(|&b| b == b'\n').filter(|l| !l.is_empty()).count(), 3);
    }

    // a results.csv with more runs than the journal is not replaced by the shorter table
    let before = std::fs::read(out.join("results.csv")).unwrap();
    std::fs::write(&journal, lines[0]).unwrap();
    let sw = bbsim_output::sweep::open(&file, &out, true, None).unwrap();
    let e = sw.finish().err().expect("refused");
    assert!(format!("{e:#}").contains("results.csv holds 3 runs but the journal only 1"), "{e:#}");
    assert_eq!(std::fs::read(out.join("results.csv")).unwrap(), before, "results.csv was changed");
}

/// Issue 25, part 1: a sweep whose runs all fail exits non-zero and says so (the tables with
/// the errors are still written).
#[test]
fn a_sweep_whose_runs_all_fail_exits_non_zero() {
    let dir = temp("allfail");
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        "version = 1\nname = \"all fail\"\nbase = \"thesis_rig\"\n\
         set = [\"rotor.kind=\\\"rigid\\\"\", \"event.end_time=0.05\", \"event.failure_time=0.01\", \
         \"solver.method=\\\"dopri5\\\"\", \"solver.max_step=\\\"0.2 ms\\\"\", \"solver.min_step=\\\"0.15 ms\\\"\", \
         \"solver.initial_step=\\\"0.2 ms\\\"\"]\n\
         [[axes]]\nkeys = [\"backup_bearings[0].friction\"]\nname = \"mu\"\nvalues = [0.1, 0.2]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, _, err) = bbsim(&["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok && err.contains("every one of the 2 runs failed"), "{err}");
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.contains("error: the integrator got stuck")).count(), 2, "{csv}");
}

/// Issue 25, part 1: a validation study whose drops all fail exits non-zero and says so (its
/// table, with the errors, is still written).
#[test]
fn a_validation_whose_drops_all_fail_exits_non_zero() {
    let dir = temp("validate-fail");
    let rig =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis_rig.toml")).unwrap();
    // a smallest step just under the largest: the integrator is stuck from the start
    let rig = rig
        + "\n[solver]\nmethod = \"dopri5\"\nmax_step = \"0.2 ms\"\nmin_step = \"0.15 ms\"\ninitial_step = \"0.2 ms\"\n";
    std::fs::write(dir.join("rig.toml"), rig).unwrap();
    let study = dir.join("study.toml");
    std::fs::write(
        &study,
        "version = 1\nname = \"all fail\"\nbase = \"rig.toml\"\ninstants = 2\nfirst_failure = \"0.02 s\"\ndrop = \"0.02 s\"\n\
         [[speeds]]\nspeed = \"1173 rpm\"\nfigure = \"Figure 34\"\nthesis = \"rocking\"\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, stdout, err) = bbsim(&["validate", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok && err.contains("every one of the 2 drops failed"), "{stdout}{err}");
    assert!(std::fs::read_to_string(out.join("validation.csv")).unwrap().contains("stuck"));
}

/// Issue 25, part 4: `check` of a rotor without backup bearings no longer says "valid" as if
/// `run` would take it: it is valid for `modes` and `campbell`, and not a drop, which `run`
/// then refuses too.
#[test]
fn check_says_a_rotor_alone_is_not_a_drop() {
    let m = concat!(env!("CARGO_MANIFEST_DIR"), "/../bbsim-core/tests/fixtures/models/good/conical_hollow.toml");
    let (ok, out, _) = bbsim(&["check", m]);
    assert!(ok && out.contains("valid for `modes` and `campbell`; not a drop: no [[backup_bearings]]"), "{out}");
    let dir = temp("no-bearings");
    let (ok, _, err) = bbsim(&["run", m, "--no-plots", "--out", dir.join("o").to_str().unwrap()]);
    assert!(!ok && err.contains("backup"), "{err}");
}

/// Issue 25, part 4: `analyze --clearance 290` (metres, while a bare speed is rpm) is refused
/// with the unit asked for; a single sample glitched to 1e300 m is warned about by its row,
/// and the table prints its figures short, not with 300 digits.
#[test]
fn analyze_asks_for_the_clearance_unit_and_names_a_glitch() {
    let dir = temp("glitch");
    let rec = dir.join("rec.csv");
    let mut csv = String::from("t_s,x_m,y_m\n");
    for i in 0..2000 {
        let t = i as f64 * 1e-4;
        let (x, y) = if i == 700 { (1e300, 0.0) } else { (2e-4 * (300.0 * t).cos(), 2e-4 * (300.0 * t).sin()) };
        csv += &format!("{t},{x},{y}\n");
    }
    std::fs::write(&rec, csv).unwrap();
    let r = rec.to_str().unwrap();
    let (ok, _, err) = bbsim(&["analyze", r, "--clearance", "290"]);
    assert!(!ok && err.contains("--clearance 290: give its unit, e.g. --clearance \"290 um\""), "{err}");
    let (ok, out, err) = bbsim(&["analyze", r, "--clearance", "290 um"]);
    assert!(ok, "{err}");
    assert!(out.contains("clearances out at row 701 (line 702)") && out.contains("a glitch or a unit slip"), "{out}");
    assert!(out.lines().all(|l| l.len() < 400), "a number printed in full: {out}");
    let (ok, json, _) = bbsim(&["analyze", r, "--clearance", "290 um", "--json"]);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(ok && doc["files"][0]["warnings"][0].as_str().unwrap().contains("glitch"), "{json}");
}

/// Issue 25, part 4: a `set` that makes every run fail at its setup (here 700 s, over `run`'s
/// 600 s rule) is caught before any run, as the sweep docs promise: no run starts, no journal
/// is written.
#[test]
fn a_sweep_whose_runs_cannot_be_set_up_is_refused_before_any_run() {
    let dir = temp("setup-fail");
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        "version = 1\nname = \"too long\"\nbase = \"thesis_rig\"\nset = [\"event.end_time=\\\"700 s\\\"\"]\n\
         [[axes]]\nkeys = [\"backup_bearings[0].friction\"]\nvalues = [0.1, 0.2]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let (ok, _, err) = bbsim(&["sweep", p.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok && err.contains("its runs cannot be set up") && err.contains("more than 600 s"), "{err}");
    assert!(!out.join("runs.jsonl").exists(), "a run started");
}
