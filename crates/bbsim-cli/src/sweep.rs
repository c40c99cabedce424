//! `bbsim sweep` and `bbsim sweep merge`: bbsim_output::sweep runs and writes; this prints.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::Result;

/// What `bbsim sweep` was asked.
pub struct SweepArgs {
    pub file: PathBuf,
    pub out: PathBuf,
    pub jobs: Option<usize>,
    pub resume: bool,
    /// (I, N): the I-th (1-based) of N shards.
    pub shard: Option<(usize, usize)>,
}

pub fn sweep(a: &SweepArgs) -> Result<()> {
    let sw = bbsim_output::sweep::open(&a.file, &a.out, a.resume, a.shard)?;
    let (shard_i, shard_n) = sw.shard;
    let mine = sw.mine().len();
    let pending = sw.pending();
    for r in &sw.journal_rejected {
        eprintln!("warning: {r}");
    }
    outln!(
        "{}: {} runs{}, {} done before, {} to run",
        sw.spec.name,
        mine,
        if shard_n > 1 { format!(" (shard {shard_i}/{shard_n} of {})", sw.all.len()) } else { String::new() },
        mine - pending.len(),
        pending.len()
    );
    let bar = crate::commands::progress_bar(pending.len() as u64, "runs");
    let failed = AtomicUsize::new(0);
    let t0 = Instant::now();
    let ran = sw.run_local(&pending, a.jobs, |line| {
        if line["status"] != "ok" {
            failed.fetch_add(1, Ordering::Relaxed);
        }
        bar.inc(1);
        bar.set_message(format!("{} failed", failed.load(Ordering::Relaxed)));
    });
    bar.finish_and_clear();
    ran?;
    let wall = t0.elapsed().as_secs_f64();
    let fin = sw.finish()?;
    let plots = match fin.plots {
        Ok(files) => format!(", {} plot files in plots/", files.len()),
        Err(e) => format!(" (no plots: {e:#})"),
    };
    outln!(
        "{} runs in {:.1} s ({:.2} runs/s), {} failed; wrote results.csv, results.parquet and runs.jsonl in {}{plots}",
        pending.len(),
        wall,
        pending.len() as f64 / wall.max(1e-9),
        fin.failed,
        a.out.display()
    );
    if fin.rows > 0 && fin.failed == fin.rows {
        anyhow::bail!(
            "every one of the {} runs failed (their errors are in results.csv's status column and in runs.jsonl)",
            fin.rows
        );
    }
    Ok(())
}

/// `bbsim sweep merge DIR... --out DIR`: joins shard folders; reports runs that are missing or
/// present twice.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let m = bbsim_output::sweep::merge(dirs, out)?;
    outln!("merged {} runs of {} from {} folders into {}", m.runs, m.total, dirs.len(), out.display());
    let list = |v: &[usize]| {
        v.iter().take(20).map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
            + if v.len() > 20 { ", …" } else { "" }
    };
    if !m.duplicates.is_empty() {
        outln!("  duplicated runs ({}, the first kept): {}", m.duplicates.len(), list(&m.duplicates));
    }
    if !m.missing.is_empty() {
        outln!("  missing runs ({}): {}", m.missing.len(), list(&m.missing));
    }
    for r in &m.rejected {
        outln!("  left out: {r}");
    }
    if m.missing.is_empty() && m.duplicates.is_empty() {
        outln!("  complete: no run missing or duplicated");
    }
    Ok(())
}
