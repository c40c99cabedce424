//! `bbsim calibrate`: bbsim_output::calibrate fits and writes; this shows the progress and
//! prints the table.

use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Result;
use bbsim_output::number::significant;

pub fn calibrate(file: &Path, out: &Path, jobs: Option<usize>, resume: bool, check: bool) -> Result<()> {
    if check {
        let (spec, _) = bbsim_output::calibrate::load_spec(file)?;
        // the plan only: no folder is written
        out!("{}", bbsim_output::calibrate::Calibration::plan_of(&spec));
        outln!("{}: ok", file.display());
        return Ok(());
    }
    let cal = bbsim_output::calibrate::open(file, out, resume)?;
    for r in &cal.journal_rejected {
        eprintln!("warning: {r}");
    }
    out!("{}", cal.plan());
    if cal.journalled > 0 {
        outln!("  {} evaluations in the journal", cal.journalled);
    }
    let bar = crate::commands::progress_bar(cal.spec.fit.max_evaluations as u64, "evaluations");
    let failed = AtomicUsize::new(0);
    let res = cal.run(jobs, |line| {
        if line["status"] != "ok" {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        bar.inc(1);
        bar.set_message(format!("{} failed", failed.load(Ordering::Relaxed)));
    });
    bar.finish_and_clear();
    let res = res?;
    let (files, plot_error) = bbsim_output::calibrate::report::write(&cal, &res)?;
    let o = &res.outcome;
    outln!(
        "{} evaluations ({} simulated, {} from the journal); stopped: {}",
        o.evaluations, res.simulated, res.reused, o.stop
    );
    let values = cal.values(&o.u);
    for (j, p) in cal.spec.parameters.iter().enumerate() {
        let sigma = res.identifiability.sigma_u[j]
            .map_or("not identifiable".to_string(), |s| format!("± {}", significant(s * p.slope(o.u[j]).abs(), 2)));
        outln!(
            "  {:<24} {} {} {sigma} (start {})",
            p.name,
            significant(values[j], 5),
            p.unit,
            significant(p.start, 5)
        );
    }
    for (i, ob) in cal.spec.observations.iter().enumerate() {
        let v = res.fitted_values[i].map_or("—".to_string(), |v| significant(ob.display(v), 4));
        outln!(
            "  {:<24} {v} {u} (target {} ± {} {u}), residual {} → {}",
            ob.name,
            significant(ob.display(ob.target), 4),
            significant(ob.display(ob.tolerance), 3),
            significant(o.start_residuals[i], 3),
            significant(o.residuals[i], 3),
            u = ob.unit
        );
    }
    outln!(
        "  singular values: {}",
        res.identifiability.singular_values.iter().map(|v| significant(*v, 3)).collect::<Vec<_>>().join(", ")
    );
    for t in bbsim_output::calibrate::report::identifiability_text(&cal, &res) {
        outln!("  note: {t}");
    }
    for w in &o.warnings {
        eprintln!("warning: {w}");
    }
    if let Some(e) = plot_error {
        eprintln!("warning: no plots: {e:#}");
    }
    outln!("wrote {} files in {}", files.len(), out.display());
    Ok(())
}
