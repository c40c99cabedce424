//! `bbsim run`: load the model, run the drop with a progress bar (bbsim_output::drop writes the
//! files), print its summary.

use bbsim_output::number::{figure, fixed};
use std::path::Path;

use anyhow::Result;
use bbsim_core::simulation::{RunSummary, FINAL_RACE_SPEED, MAX_PENETRATION, PEAK_CONTACT_FORCE};
use bbsim_output::drop::{run_drop, RunOutputs};
use bbsim_output::model_input::{load_with, model_label};

use crate::commands::progress_bar;

pub fn run(model_path: Option<&Path>, set: &[String], out: &Path, outputs: RunOutputs) -> Result<()> {
    let model = load_with(model_path, set)?;
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    // a setup too large is refused by run_drop, by the model's name
    if let Ok((_, Some(w))) = bbsim_output::drop::check_setup(&model, outputs.allow_large) {
        eprintln!("warning: {w}");
    }
    // the setup (assembly, modal reduction) shows its bar until the run's first progress
    let setup = crate::commands::setup_bar(&model);
    let bar = progress_bar((model.event.end_time * 1000.0) as u64, "ms simulated");
    let mut started = false;
    let done = run_drop(
        &model,
        &model_label(model_path),
        out,
        outputs,
        (&mut |f| setup.set(f), |t, rpm| {
            if !started {
                setup.finish();
                started = true;
            }
            bar.set_position((t * 1000.0) as u64);
            bar.set_message(format!("{rpm:.0} rpm"));
        }),
    );
    setup.finish();
    bar.finish_and_clear();
    let done = done?;
    print_summary(&model.name, &done.summary, done.wall_s, out, outputs);
    Ok(())
}

fn print_summary(name: &str, s: &RunSummary, wall: f64, out: &Path, outputs: RunOutputs) {
    outln!(
        "{name}: {:.3} s simulated in {:.2} s ({:.1}× real time), {} steps, {} contact events",
        s.simulated_s,
        wall,
        s.simulated_s / wall.max(1e-9),
        s.stats.accepted,
        s.stats.events
    );
    if let Some(tf) = s.failure_s {
        outln!("  AMBs off at {tf:.3} s");
    }
    outln!("  rotor speed {} → {} rpm", fixed(s.initial_speed_rpm(), 0), fixed(s.final_speed_rpm(), 0));
    if let (Some(a), Some(b)) = (s.metrics_span.from_s, s.metrics_span.to_s) {
        outln!("  figures over {a:.3}–{b:.3} s (from the {})", s.metrics_span.basis.name());
    }
    for b in &s.bearings {
        let part = |f| s.part_value(&b.name, f).unwrap_or(0.0);
        let first = b.first_contact_s.map(|t| format!("{t:.4} s")).unwrap_or_else(|| "never".into());
        outln!(
            "  {:<8} first contact {first}, max penetration {:.1} µm, peak force {:.0} N, in contact {:.0} % of the span, race {} rpm at the end",
            b.name,
            part(&MAX_PENETRATION) * 1e6,
            part(&PEAK_CONTACT_FORCE),
            100.0 * b.contact_fraction,
            fixed(part(&FINAL_RACE_SPEED), 0)
        );
        if let Some(sv) = &b.severity {
            let rdq = sv.rdq.map_or("—".to_string(), |r| format!("{} ({})", figure(r.rdq), r.class().describe().0));
            outln!(
                "           impulse {:.2} N·s ({:.0} N per second), RDQ {rdq}, Vval {:.0} ({}), Vvala {:.0}, {} (max whirl {:.1} Hz)",
                sv.impulse_n_s.unwrap_or(0.0),
                sv.impulse_per_second_n.unwrap_or(0.0),
                sv.vval.vval,
                sv.vval_class.describe().0,
                sv.vvala.vval,
                sv.whirl.dominant.key().replace('_', " "),
                sv.whirl.max_whirl_frequency_hz
            );
            outln!("           regimes {}", timeline_text(&sv.whirl.timeline, 8));
            for n in bbsim_core::metrics::ClassCheck::of(sv).notes {
                outln!("           note: {n}");
            }
        }
    }
    for w in &s.warnings {
        eprintln!("warning: {w}");
    }
    let mut files = vec!["summary.json", "timeseries.parquet"];
    if outputs.csv {
        files.push("timeseries.csv");
    }
    if outputs.plots {
        files.extend(["orbit_*.png/svg", "orbit_spans_*.png/svg", "full_spectrum_*.png/svg", "speeds.png/svg", "contact_forces.png/svg", "report.html"]);
    }
    outln!("wrote {} in {}", files.join(", "), out.display());
}

/// `bouncing 1.00–1.40 s, rocking 1.40–7.00 s`: the first `max` spans of a regime timeline.
pub(crate) fn timeline_text(spans: &[bbsim_core::metrics::RegimeSpan], max: usize) -> String {
    let mut parts: Vec<String> = spans
        .iter()
        .take(max)
        .map(|s| {
            let lean = if s.regime == bbsim_core::metrics::Regime::Bouncing && s.net_revolutions.abs() >= 1.0 {
                format!(" ({:+.0} rev)", s.net_revolutions)
            } else {
                String::new()
            };
            format!("{} {:.2}–{:.2} s{lean}", s.label(), s.start_s, s.end_s)
        })
        .collect();
    if spans.len() > max {
        parts.push(format!("… {} more spans", spans.len() - max));
    }
    if parts.is_empty() {
        "—".into()
    } else {
        parts.join(", ")
    }
}
