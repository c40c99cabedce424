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

/// The thesis rig with each of its eight [[shaft]] entries cut into `elements` elements (or the
/// first entry alone, `all = false`).
fn rig_cut(elements: usize, all: bool) -> String {
    let mut text = String::new();
    let mut first = true;
    for block in bbsim_core::THESIS_RIG_TOML.split("\n\n") {
        let cut = block.trim_start().starts_with("[[shaft]]") && (all || first);
        if block.trim_start().starts_with("[[shaft]]") {
            first = false;
        }
        if cut {
            for line in block.lines().filter(|l| !l.starts_with("elements")) {
                text += line;
                text += "\n";
            }
            text += &format!("elements = {elements}\n\n");
        } else {
            text += block;
            text += "\n\n";
        }
    }
    text
}

/// Issue 25, part 2's table, under a memory cap (the address space limited to 2 GB, as
/// `ulimit -v 2000000`): each command that aborted, panicked, hung or ran for minutes exits
/// non-zero, by itself (no signal), in seconds, with an error naming its flag or key, never a
/// panic. The rig with 8 × 1 000 shaft elements panicked in faer (`AllocError` unwrapped) and a
/// single 1 000-element entry made `check` take 268 s; both are refused by their estimate, and
/// past it (`--allow-large`) the 32 004 DOF rig is refused by the memory it would need.
#[cfg(unix)]
#[test]
fn the_resource_corpus_fails_cleanly_under_a_memory_cap() {
    use std::os::unix::process::CommandExt;
    use std::time::{Duration, Instant};
    let dir = std::env::temp_dir().join(format!("bbsim-limits-corpus-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let big = file("rig_8x1000.toml", &rig_cut(1000, true));
    let one = file("rig_1x1000.toml", &rig_cut(1000, false));
    let head = "version = 1\nname = \"t\"\nbase = \"thesis_rig\"\n";
    let axis = "[[axes]]\nkey = \"event.drop_speed\"\nfrom = \"1 rpm\"\nto = \"2 rpm\"\n";
    let steps = file("steps.toml", &format!("{head}{axis}steps = 1000000000\n"));
    let samples =
        file("samples.toml", &format!("{head}[design]\nkind = \"monte_carlo\"\nsamples = 1000000000000\n{axis}"));
    let study = |first: &str| {
        format!(
            "version = 1\nname = \"long\"\nbase = \"thesis_rig\"\ninstants = 1\nfirst_failure = \"{first}\"\ndrop = \"6 s\"\n\
             [[speeds]]\nspeed = \"1173 rpm\"\nfigure = \"Figure 34\"\nthesis = \"rocking\"\n"
        )
    };
    let (v700, v1e300) = (file("v700.toml", &study("700 s")), file("v1e300.toml", &study("1e300 s")));
    let csv = file("x.csv", "t_s,x_m,y_m\n0,0,0\n");
    let out: Vec<String> = (0..6).map(|i| dir.join(format!("out{i}")).to_str().unwrap().to_string()).collect();
    let max = "18446744073709551615";
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        (vec!["sweep", &steps, "--out", &out[0]], &["steps"]),
        (vec!["sweep", &samples, "--out", &out[1]], &["samples"]),
        (vec!["campbell", "--steps", "1000000000", "-o", &out[2]], &["--steps"]),
        (vec!["campbell", "--steps", max, "-o", &out[2]], &["--steps"]),
        (vec!["campbell", "--steps", "100000", "-o", &out[2]], &["--steps"]),
        (vec!["identify", "runout", &csv, "--bins", "100000000"], &["--bins"]),
        (vec!["identify", "runout", &csv, "--bins", max], &["--bins"]),
        (vec!["identify", "bearing-friction", &csv, "--windage", "0", "--per-race", "1000000000"], &["--per-race"]),
        (vec!["identify", "bearing-friction", &csv, "--windage", "0", "--per-race", "1000000"], &["--per-race"]),
        (vec!["check", &big], &["[[shaft]] elements", "8000 elements", "32004 degrees of freedom", "--allow-large"]),
        (vec!["run", &big, "--out", &out[3]], &["[[shaft]] elements", "--allow-large"]),
        (vec!["check", &big, "--allow-large"], &["8000 shaft elements", "more than can be allocated"]),
        (vec!["run", &big, "--allow-large", "--out", &out[3]], &["8000 shaft elements", "more than can be allocated"]),
        (vec!["check", &one], &["[[shaft]] elements", "1016 elements", "--allow-large"]),
        (vec!["validate", &v700, "--out", &out[4]], &["first_failure", "600 s"]),
        (vec!["validate", &v1e300, "--out", &out[5]], &["first_failure", "600 s"]),
    ];
    for (args, expected) in cases {
        let t0 = Instant::now();
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_bbsim"));
        cmd.args(&args).stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped());
        // SAFETY: setrlimit is async-signal-safe; nothing else runs between fork and exec
        unsafe {
            cmd.pre_exec(|| {
                let cap = libc::rlimit { rlim_cur: 2_000_000 * 1024, rlim_max: 2_000_000 * 1024 };
                if libc::setrlimit(libc::RLIMIT_AS, &cap) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let mut child = cmd.spawn().unwrap();
        // a hang is a failure, not a wait (every case ends in well under a second)
        while child.try_wait().unwrap().is_none() && t0.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(20));
        }
        let hung = child.try_wait().unwrap().is_none();
        if hung {
            child.kill().ok();
        }
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!hung, "{args:?}: still running after 60 s under the cap");
        assert!(o.status.code().is_some_and(|c| c != 0), "{args:?}: {:?} (a signal, or success): {err}", o.status);
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        for e in expected {
            assert!(err.contains(e), "{args:?}: `{e}` not in {err}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The setup's estimate, before anything is set up: a rotor cut fine enough to take more than
/// 10 s is warned of (`slow-setup`, at `shaft`), one over 60 s or 2 GB refused with the
/// elements, the DOF, the estimate and `--allow-large`, which lifts it.
#[test]
fn the_setup_is_estimated_warned_of_and_refused_by_its_size() {
    use bbsim_output::drop::check_setup;
    let model = |text: &str| bbsim_core::io::parse_model(text, "rig").unwrap();
    let (cost, warning) = check_setup(&model(bbsim_core::THESIS_RIG_TOML), false).unwrap();
    assert!(cost.dof == 84 && cost.seconds() < 0.01 && warning.is_none(), "{cost:?}");
    let (cost, warning) = check_setup(&model(&rig_cut(520, false)), false).unwrap();
    let w = warning.expect("a warning");
    assert!(cost.dof == 2148 && (10.0..60.0).contains(&cost.seconds()), "{cost:?}");
    assert!(w.code == "slow-setup" && w.key.as_deref() == Some("shaft") && w.message.contains("2148 degrees"), "{w}");
    let big = model(&rig_cut(1000, false));
    let err = check_setup(&big, false).unwrap_err().to_string();
    assert!(err.contains("1016 elements in all (4068 degrees of freedom)") && err.contains("--allow-large"), "{err}");
    assert!(check_setup(&big, true).is_ok());
}
