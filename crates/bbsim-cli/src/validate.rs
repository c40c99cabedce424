//! `bbsim validate`: runs a validation study (bbsim_output::validate) with a progress bar and
//! prints its table.

use std::path::Path;

use anyhow::Result;
use bbsim_output::validate::{lean, regime_shares, Study};

pub fn validate(file: Option<&Path>, out: &Path, jobs: Option<usize>) -> Result<()> {
    // the number of drops is known once the study is read
    let bar = crate::commands::progress_bar(0, "drops");
    let study = bbsim_output::validate::validate(file, out, jobs, |drops| {
        bar.set_length(drops as u64);
        bar.inc(1);
    });
    bar.finish_and_clear();
    let study = study?;
    print_table(&study);
    print_checks(&study);
    outln!("wrote validation.html, orbit_grid.png, validation.csv, validation.json in {}", out.display());
    let failed = study.drops.iter().filter(|d| d.error.is_some()).count();
    if !study.drops.is_empty() && failed == study.drops.len() {
        anyhow::bail!("every one of the {failed} drops failed (their errors are above and in validation.csv)");
    }
    Ok(())
}

fn print_table(s: &Study) {
    let (study, drops) = (&s.file, &s.drops);
    outln!("{}: {} drops", study.name, drops.len());
    outln!(
        "{:>9} {:>10}  {:<6} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7} {:>7}",
        "speed", "failure", "bearing", "rock %", "bounce %", "rub %", "fwd %", "bwd %", "lean", "Vval", "Vvala"
    );
    for d in drops {
        let sp = &study.speeds[d.speed].speed;
        if let Some(e) = &d.error {
            outln!("{sp:>9} {:>10.6}  failed: {e}", d.failure_s);
            continue;
        }
        for (name, _, sv) in &d.bearings {
            let [r, b, pr, fw, bw] = regime_shares(sv).map(|x| 100.0 * x);
            outln!(
                "{sp:>9} {:>10.6}  {name:<6} {r:>7.0} {b:>7.0} {pr:>7.0} {fw:>7.0} {bw:>7.0} {:>+7.1} {:>7.0} {:>7.0}",
                d.failure_s,
                lean(sv),
                sv.vval.vval,
                sv.vvala.vval
            );
        }
    }
}

/// The expectations of the study's speeds, met or not.
fn print_checks(s: &Study) {
    let checks = s.verdicts();
    if checks.is_empty() {
        return;
    }
    let met = checks.iter().filter(|(_, v)| v.pass).count();
    outln!("the thesis' words as numbers: {met} of {} criteria met", checks.len());
    outln!("{:>9}  {:<20} {:<7} {:<10} {:<28} ", "speed", "criterion", "bearing", "expected", "measured");
    for (i, v) in &checks {
        outln!(
            "{:>9}  {:<20} {:<7} {:<10} {:<28} {}",
            s.file.speeds[*i].speed,
            v.criterion,
            v.bearing,
            v.expected,
            v.measured,
            if v.pass { "met" } else { "NOT MET" }
        );
    }
}
