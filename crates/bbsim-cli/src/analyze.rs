//! `bbsim analyze`: the figures of records (bbsim_output::analyze), printed as a table and
//! the trend across them, or as one JSON document.

use anyhow::Result;
use bbsim_output::analyze::{analysis_json, clearance, trend, Analysis, AnalyzeArgs};

pub fn analyze(a: &AnalyzeArgs, json: bool) -> Result<()> {
    let clearance = clearance(a)?;
    let results = bbsim_output::analyze::analyze(a, clearance)?;
    if json {
        outln!("{}", serde_json::to_string_pretty(&analysis_json(&results, clearance))?);
        return Ok(());
    }
    print_table(&results, clearance);
    Ok(())
}

/// `v` to `decimals`, or in exponent form when it would print more than 8 digits (a glitch's
/// 1e300 is not 300 digits).
fn short(v: f64, decimals: usize) -> String {
    if v.is_finite() && v.abs() >= 1e7 {
        format!("{v:.3e}")
    } else {
        format!("{v:.decimals$}")
    }
}

fn print_table(rs: &[Analysis], clearance: f64) {
    outln!(
        "{:<32} {:>8} {:>9} {:>8} {:>8} {:>9}  {:<16} {:>9} {:>8}",
        "record", "rows", "fs (Hz)", "Vval", "Vvala", "Dval", "whirl", "whirl Hz", "RDQ"
    );
    for r in rs {
        let s = &r.severity;
        let name = r.path.file_name().map(|f| f.to_string_lossy().to_string()).unwrap_or_default();
        let rdq = s.rdq.map_or("—".to_string(), |q| short(q.rdq, 1));
        outln!(
            "{:<32} {:>8} {:>9.0} {:>8} {:>8} {:>9}  {:<16} {:>9} {:>8}",
            name,
            r.rows,
            r.fs,
            short(s.vval.vval, 1),
            short(s.vvala.vval, 1),
            short(s.vval.dval, 2),
            s.whirl.dominant.key().replace('_', " "),
            short(s.whirl.max_whirl_frequency_hz, 1),
            rdq
        );
    }
    outln!("clearance {:.1} µm", clearance * 1e6);
    for r in rs {
        let s = &r.severity;
        let mut notes = Vec::new();
        if s.vval.short_record {
            notes.push("shorter than the Vval window: Vval is over the whole record".to_string());
        }
        if s.vvala.short_record {
            notes.push("shorter than the Vvala window: Vvala is over the whole record".to_string());
        }
        if !r.rdq_missing.is_empty() {
            notes.push(format!("no RDQ: it needs {}", r.rdq_missing.join(", ")));
        }
        notes.extend(r.warnings.iter().cloned());
        let (motion, degradation) = s.vval_class.describe();
        let mut line = format!("  {}: Vval class: {motion} (degradation {degradation})", r.path.display());
        if let Some(q) = &s.rdq {
            let (m, d) = q.class().describe();
            line += &format!("; RDQ class: {m} (degradation {d})");
        }
        if let Some(i) = s.impulse_per_second_n {
            line += &format!("; impulse per second {i:.0} N");
        }
        for (f, t) in &r.temperatures {
            line += &format!("; {} {:.2} °C", f.label, t - bbsim_core::units::ZERO_CELSIUS);
        }
        outln!("{line}");
        outln!("    regimes {}", crate::run::timeline_text(&s.whirl.timeline, 6));
        for n in notes {
            outln!("    note: {n}");
        }
    }
    if rs.len() >= 2 {
        let vval: Vec<f64> = rs.iter().map(|r| r.severity.vval.vval).collect();
        if let Some((_, rise, up)) = trend(&vval) {
            if up {
                outln!(
                    "upward trend in Vval across the {} records ({:+.0} % of the mean, least squares): the bearings may be degrading (thesis §5.2.3.1)",
                    rs.len(),
                    100.0 * rise
                );
            } else {
                outln!(
                    "no upward trend in Vval across the {} records ({:+.0} % of the mean)",
                    rs.len(),
                    100.0 * rise
                );
            }
        }
        let rdq: Option<Vec<f64>> = rs.iter().map(|r| r.severity.rdq.map(|q| q.rdq)).collect();
        if let Some((_, rise, up)) = rdq.as_deref().and_then(trend) {
            if up {
                outln!(
                    "upward trend in RDQ across the records ({:+.0} % of the mean): the bearings may be degrading",
                    100.0 * rise
                );
            }
        }
    }
}
