//! `bbsim campaign`: bbsim_output::campaign runs, journals and writes; this prints.

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use bbsim_output::model_input::load_with;

/// On the built-in rig, the rig's networks on both bearings (before the user's `--set`s).
const RIG_NETWORKS: [&str; 2] = ["backup_bearings[0].thermal=\"thesis\"", "backup_bearings[1].thermal=\"thesis\""];

pub fn campaign(model_path: Option<&Path>, set: &[String], out: &Path, resume: bool) -> Result<()> {
    let sets: Vec<String> = match model_path {
        Some(_) => set.to_vec(),
        None => RIG_NETWORKS.iter().map(|s| s.to_string()).chain(set.iter().cloned()).collect(),
    };
    let model = load_with(model_path, &sets)?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    let mut run = bbsim_output::campaign::open(&model, out, resume)?;
    for r in &run.rejected {
        eprintln!("warning: {r}");
    }
    let p = run.campaign.params.clone();
    let (pending, before) = (run.pending(), run.done.len());
    outln!(
        "{}: a campaign of {} drops {} s apart ({} s each), {} done before, {} to run",
        model.name,
        p.drops,
        p.interval,
        model.event.end_time,
        run.done.len(),
        pending
    );
    let bar = crate::commands::progress_bar(pending as u64, "drops");
    let t0 = Instant::now();
    let end = model.event.end_time;
    let ran = run.run(
        |drop, t, rpm| bar.set_message(format!("drop {}: {:.0} % ({rpm:.0} rpm)", drop + 1, 100.0 * t / end)),
        |line| {
            bar.inc(1);
            if line["status"] != "ok" {
                bar.println(format!("drop {}: {}", line["drop"], line["status"].as_str().unwrap_or("")));
            }
        },
    );
    bar.finish_and_clear();
    ran?;
    let wall = t0.elapsed().as_secs_f64();
    let fin = run.finish()?;
    outln!("{} drops in {wall:.1} s; {} in the table", fin.drops - before, fin.drops);
    let bearings: Vec<String> = model
        .backup_bearings
        .iter()
        .filter(|(_, b)| b.thermal.is_some())
        .map(|(_, b)| b.name.clone())
        .collect();
    for b in &bearings {
        let last = run.done.last().map(|l| &l["figures"]);
        let get = |k: &str| last.and_then(|f| f[format!("{b}_{k}")].as_f64());
        let peak = |k: &str| {
            run.done.iter().filter_map(|l| l["figures"][format!("{b}_{k}")].as_f64()).fold(f64::NEG_INFINITY, f64::max)
        };
        outln!(
            "  {b:<8} peaks over the campaign: journal {:.2} °C, inner race {:.2} °C; last drop: heat {:.2} J, RDQ {}",
            peak("max_journal_temp_c"),
            peak("max_race_temp_c"),
            get("heat_j").unwrap_or(f64::NAN),
            get("rdq").map_or("—".into(), |r| format!("{r:.2}"))
        );
    }
    match &fin.over_limit {
        Some(l) => outln!(
            "  the limit of {:.0} °C is first passed at drop {} ({} {} at {:.1} °C)",
            p.temperature_limit - bbsim_core::units::ZERO_CELSIUS,
            l["drop"],
            l["bearing"].as_str().unwrap_or(""),
            l["part"].as_str().unwrap_or(""),
            l["temperature_c"].as_f64().unwrap_or(f64::NAN)
        ),
        None => outln!("  no drop passes the limit of {:.0} °C", p.temperature_limit - bbsim_core::units::ZERO_CELSIUS),
    }
    if !fin.rdq_rising.is_empty() {
        outln!("  RDQ rises over the drops at {} (§5.2.3.1: the bearings degrade)", fin.rdq_rising.join(", "));
    }
    if let Some(why) = &fin.ended_early {
        outln!("  the campaign ended early, at {why}");
    }
    let plots = match fin.plots {
        Ok(files) => format!(", {} plot files", files.len()),
        Err(e) => format!(" (no plots: {e:#})"),
    };
    outln!("wrote campaign.csv, campaign.parquet, campaign.json and drops.jsonl in {}{plots}", out.display());
    Ok(())
}
