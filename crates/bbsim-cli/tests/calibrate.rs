//! `bbsim calibrate --check`: the example's plan, a bad file's errors, no folder written.

use std::process::Command;

fn bbsim(args: &[&str]) -> (bool, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn repo(p: &str) -> String {
    format!("{}/../../{p}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn check_prints_the_plan_of_the_example() {
    let out = std::env::temp_dir().join(format!("bbsim-calibrate-check-{}", std::process::id()));
    let (ok, stdout, stderr) =
        bbsim(&["calibrate", &repo("examples/calibration/thesis_ch4.toml"), "--check", "--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("5 parameters, 8 observations"), "{stdout}");
    assert!(stdout.contains("12 simulations per evaluation"), "{stdout}");
    assert!(stdout.contains(": ok"), "{stdout}");
    assert!(!out.exists(), "--check writes nothing");
}

#[test]
fn a_bad_file_is_refused_with_its_key_path() {
    let (ok, _, stderr) = bbsim(&[
        "calibrate",
        &repo("crates/bbsim-output/tests/fixtures/calibration/bad/start_outside_bounds.toml"),
        "--check",
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("parameters[0] (unbalance[0].magnitude).start: 500 g*mm: expected within the bounds"),
        "{stderr}"
    );
}
