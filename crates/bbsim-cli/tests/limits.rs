//! Runs that would grow without bound are refused before they start, by `check` as by `run`,
//! with the keys and the estimate (issue 12, part 1); `--allow-large` lifts the limits.

use std::process::Command;

fn bbsim(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().unwrap();
    (o.status.success(), String::from_utf8_lossy(&o.stdout).into(), String::from_utf8_lossy(&o.stderr).into())
}

#[test]
fn unbounded_runs_are_refused_with_the_keys_and_the_estimate() {
    let dir = std::env::temp_dir().join(format!("bbsim-limits-{}", std::process::id()));
    // 1e300 s: refused by check and by run, before any output is written
    for cmd in ["check", "run"] {
        let out = dir.join(cmd);
        let mut args = vec![cmd, "--set", "event.end_time=1e300"];
        if cmd == "run" {
            args.extend(["--out", out.to_str().unwrap()]);
        }
        let (ok, _, err) = bbsim(&args);
        assert!(!ok && err.contains("event.end_time = 1e300 s") && err.contains("--allow-large"), "{cmd}: {err}");
        assert!(!out.exists(), "{cmd} wrote {}", out.display());
    }
    // a sample rate that would fill the disk
    let (ok, _, err) =
        bbsim(&["run", "--set", "solver.sample_rate=\"1e300 Hz\"", "--out", dir.join("fs").to_str().unwrap()]);
    assert!(!ok && err.contains("solver.sample_rate = 1e300 Hz") && err.contains("bytes"), "{err}");
    // 700 s: over the time limit, accepted with --allow-large (check only: not run here)
    let (ok, _, err) = bbsim(&["check", "--set", "event.end_time=\"700 s\""]);
    assert!(!ok && err.contains("more than 600 s simulated"), "{err}");
    let (ok, out, err) = bbsim(&["check", "--set", "event.end_time=\"700 s\"", "--allow-large"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("drop record  7000001 samples × 32 channels (1792.0 MB of time series), 700 s simulated"),
        "{out}"
    );
    // the default: the estimate is shown
    let (ok, out, _) = bbsim(&["check"]);
    assert!(ok && out.contains("drop record  70001 samples × 32 channels (17.9 MB"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Issue 25, part 2 (in part): counts a user types are bounded before anything is allocated,
/// with the flag named; a full disk under `--json` is an error, not a panic; a validation study
/// whose drops would run past `run`'s 600 s is refused with its keys.
#[test]
fn typed_counts_are_bounded_and_output_errors_are_errors() {
    for (args, flag) in [
        (vec!["campbell", "--steps", "1000000000"], "--steps"),
        (vec!["campbell", "--steps", "18446744073709551615"], "--steps"),
        (vec!["campbell", "--steps", "1"], "--steps"),
        (vec!["identify", "runout", "x.csv", "--bins", "100000000"], "--bins"),
        (vec!["identify", "runout", "x.csv", "--bins", "18446744073709551615"], "--bins"),
        (vec!["identify", "bearing-friction", "x.csv", "--windage", "0", "--per-race", "1000000000"], "--per-race"),
    ] {
        let (ok, _, err) = bbsim(&args);
        assert!(!ok && err.contains(flag) && err.contains("is not in"), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    // stdout on a full device
    if std::path::Path::new("/dev/full").exists() {
        // every command's printing: the report, not a panic (issue 25, part 2: `println!` of
        // check, campbell, analyze and run panicked)
        let out = std::env::temp_dir().join(format!("bbsim-limits-full-{}", std::process::id()));
        let (o1, o2) = (out.join("campbell"), out.join("run"));
        let rec = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/identify/clearance/pushed_round.csv");
        let cases: Vec<Vec<&str>> = vec![
            vec!["modes", "--json"],
            vec!["modes"],
            vec!["check"],
            vec!["campbell", "--steps", "3", "-o", o1.to_str().unwrap()],
            vec!["analyze", rec, "--clearance", "290 um"],
            vec!["run", "--set", "event.end_time=0.05", "--set", "event.failure_time=0.01", "--no-plots", "-o", o2.to_str().unwrap()],
        ];
        for args in cases {
            let full = std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
            let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(&args).stdout(full).output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success() && err.contains("writing to standard output"), "{args:?}: {err}");
            assert!(!err.contains("panicked"), "{args:?}: {err}");
        }
    }
    // a validation study past 600 s of simulation per drop
    let dir = std::env::temp_dir().join(format!("bbsim-limits-validate-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for first in ["700 s", "1e300 s"] {
        let study = dir.join("study.toml");
        std::fs::write(
            &study,
            format!(
                "version = 1\nname = \"long\"\nbase = \"thesis_rig\"\ninstants = 1\nfirst_failure = \"{first}\"\ndrop = \"6 s\"\n\
                 [[speeds]]\nspeed = \"1173 rpm\"\nfigure = \"Figure 34\"\nthesis = \"rocking\"\n"
            ),
        )
        .unwrap();
        let (ok, _, err) = bbsim(&["validate", study.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
        assert!(!ok && err.contains("first_failure") && err.contains("600 s"), "{first}: {err}");
        assert!(!dir.join("out").join("validation.csv").exists(), "{first}: ran");
    }
}
