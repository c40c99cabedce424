//! `bbsim identify`: the machine's own parameters from its own measurements (thesis chapter 4).
//! Each subcommand's file holds its clap arguments; `bbsim_output::identify` reads the records,
//! fits, and writes the fit plots (data, fit, residuals), `identified.toml` (the model-file
//! keys, each with a comment on where it came from) and with `--apply MODEL` a copy of MODEL
//! with those keys set; [`finish`] then prints the table (or one JSON document with `--json`).

use std::path::PathBuf;

use anyhow::Result;
use bbsim_output::identify::{self as id, write_identified, Identified, IdentifyOutputs};

pub mod clearance;
pub mod coast;
pub mod runout;
pub mod unbalance;

/// The subcommands.
#[derive(clap::Subcommand)]
pub enum IdentifyCommand {
    /// Backup-bearing clearance and centre offset from the rotor pushed round the clearance
    /// while delevitated (thesis §4.2): a least-squares circle fit.
    Clearance(clearance::Args),
    /// Friction factor μ from a slow drop into locked races (thesis §4.3, 4.1–4.2).
    Friction(Box<coast::FrictionArgs>),
    /// Unbalance m·e and phase per plane from levitated runs at several speeds (thesis §4.4).
    Unbalance(unbalance::Args),
    /// Windage from a levitated coast-down (thesis §4.5, 4.5–4.6).
    Windage(Box<coast::WindageArgs>),
    /// The bearings' drag torque from a sleeved coast-down (thesis §4.6, 4.7–4.8).
    BearingFriction(Box<coast::BearingArgs>),
    /// A probe's run-out trace from a slow roll and a keyphasor (thesis §4.7, Figure 24): a
    /// `[[runout]]` table with `probe = "x"|"y"`.
    Runout(runout::Args),
}

/// Runs one subcommand.
pub fn identify(cmd: IdentifyCommand) -> Result<()> {
    match cmd {
        IdentifyCommand::Clearance(a) => finish(&id::identify_clearance(&a.input())?, &a.common),
        IdentifyCommand::Friction(a) => finish(&id::identify_friction(&a.input())?, &a.common),
        IdentifyCommand::Unbalance(a) => finish(&id::identify_unbalance(&a.input())?, &a.common),
        IdentifyCommand::Windage(a) => finish(&id::identify_windage(&a.input())?, &a.common),
        IdentifyCommand::BearingFriction(a) => finish(&id::identify_bearing_friction(&a.input())?, &a.common),
        IdentifyCommand::Runout(a) => finish(&id::identify_runout(&a.input())?, &a.common),
    }
}

/// The arguments every subcommand takes.
#[derive(clap::Args, Debug, Clone)]
pub struct Common {
    /// Output: a folder for the fit plots and identified.toml; with --apply, the new model
    /// file (NEW.toml), the plots and identified.toml going beside it.
    #[arg(long, short = 'o', default_value = "bbsim-out/identify")]
    pub out: PathBuf,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write a copy of MODEL with the identified keys set (every other line and comment kept)
    /// to --out.
    #[arg(long, value_name = "MODEL")]
    pub apply: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

/// Writes what an identification found (bbsim_output::identify), then prints its table and
/// the files written, or its JSON document.
pub fn finish(found: &Identified, common: &Common) -> Result<()> {
    let outputs = IdentifyOutputs { out: common.out.clone(), apply: common.apply.clone(), plots: !common.no_plots };
    let written = write_identified(found, &outputs)?;
    if common.json {
        crate::commands::print_out(&(serde_json::to_string_pretty(&found.json_document())? + "\n"))?;
    } else {
        crate::commands::print_out(&table(found))?;
        for f in &written {
            println!("wrote {}", f.display());
        }
    }
    Ok(())
}

/// The printed table: one line per row, the warnings after it.
pub fn table(id: &Identified) -> String {
    let w = id.rows.iter().map(|r| r.quantity.chars().count()).max().unwrap_or(0);
    let v = id.rows.iter().map(|r| r.value.chars().count()).max().unwrap_or(0);
    let mut s = format!("identify {}\n", id.what);
    for r in &id.rows {
        let pad = |t: &str, n: usize| format!("{t}{}", " ".repeat(n.saturating_sub(t.chars().count())));
        let unc = if r.uncertainty.is_empty() { String::new() } else { format!("  ± {}", r.uncertainty) };
        s += format!("  {}  {}{unc}\n", pad(&r.quantity, w), pad(&r.value, v)).trim_end();
        s.push('\n');
    }
    for warning in &id.warnings {
        s += &format!("  warning: {warning}\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use bbsim_output::identify::Row;

    #[test]
    fn the_table_aligns_the_rows_and_ends_with_the_warnings() {
        let found = Identified {
            what: "clearance",
            rows: vec![Row::new("radial clearance", "291.3 µm", "0.4 µm"), Row::new("points", "1200", "")],
            json: serde_json::json!({}),
            keys: Vec::new(),
            plots: Vec::new(),
            warnings: vec!["few points".into()],
        };
        assert_eq!(
            table(&found),
            "identify clearance\n  radial clearance  291.3 µm  ± 0.4 µm\n  points            1200\n  warning: few points\n"
        );
    }
}
