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
