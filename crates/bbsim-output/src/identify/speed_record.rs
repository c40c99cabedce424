//! The speed record of a spin-down identification (friction, windage, bearing friction): its
//! speed readings, from a speed column or a keyphasor, and the fitting window.

use std::path::PathBuf;

use anyhow::{bail, Result};
use bbsim_core::identify::coast::{speed_from_keyphasor, speed_from_samples};
use bbsim_core::identify::SpeedRecord;
use bbsim_core::units::Dim;

use super::{column_si, quantity_arg};
use crate::record::Record;

/// The speed record: which columns, and the window.
#[derive(Debug, Clone, Default)]
pub struct SpeedInput {
    /// The record (CSV or Parquet, units in the column names).
    pub record: PathBuf,
    /// The time column (default `t_s`, or `t` with any time unit).
    pub time_col: Option<String>,
    /// The speed column (default `rotor_speed_rpm`, or `rotor_speed` with any speed unit).
    pub speed_col: Option<String>,
    /// Read the speed from this once-per-revolution pulse column instead (2π/period).
    pub keyphasor: Option<String>,
    /// Marks per revolution of the pickup (keyphasor or held speed signal).
    pub pulses_per_rev: usize,
    /// Start of the fitting window (e.g. "0.2 s"); default automatic.
    pub from: Option<String>,
    /// End of the fitting window; default automatic.
    pub to: Option<String>,
}

/// The speed readings of the record and a description for the comments.
pub fn read_speed(a: &SpeedInput) -> Result<(SpeedRecord, String)> {
    let rec = Record::read(&a.record)?;
    let tcol = a.time_col.clone().unwrap_or_else(|| rec.resolve("t_s", "t", Dim::TIME));
    let t = column_si(&rec, &tcol, Dim::TIME)?;
    let file = a.record.display().to_string();
    let (sr, what) = match &a.keyphasor {
        Some(k) => {
            let p = rec.finite_column(k, 1.0)?;
            let s =
                speed_from_keyphasor(&t, &p, a.pulses_per_rev).map_err(|e| anyhow::anyhow!("{file}: `{k}`: {e}"))?;
            (s, format!("{file} (keyphasor `{k}`, {} per rev)", a.pulses_per_rev))
        }
        None => {
            let c = a
                .speed_col
                .clone()
                .unwrap_or_else(|| rec.resolve("rotor_speed_rpm", "rotor_speed", Dim::ANGULAR_SPEED));
            let w = column_si(&rec, &c, Dim::ANGULAR_SPEED)?;
            let s = speed_from_samples(&t, &w, a.pulses_per_rev).map_err(|e| anyhow::anyhow!("{file}: `{c}`: {e}"))?;
            (s, format!("{file} (`{c}`)"))
        }
    };
    Ok((sr, what))
}

/// The fitting window `from`–`to` asks for, if any; an error naming the flags when it holds
/// none of the record's speed readings (a fit would only say "0 usable points").
pub fn window(a: &SpeedInput, rec: &SpeedRecord) -> Result<Option<(f64, f64)>> {
    let from = a.from.as_deref().map(|s| quantity_arg("--from", s, Dim::TIME)).transpose()?;
    let to = a.to.as_deref().map(|s| quantity_arg("--to", s, Dim::TIME)).transpose()?;
    let w = match (from, to) {
        (None, None) => return Ok(None),
        (f, t) => (f.unwrap_or(f64::NEG_INFINITY), t.unwrap_or(f64::INFINITY)),
    };
    let inside = rec.t.iter().filter(|&&t| t >= w.0 && t <= w.1).count();
    if inside == 0 {
        let flags: Vec<String> = [("--from", &a.from), ("--to", &a.to)]
            .iter()
            .filter_map(|(f, v)| v.as_ref().map(|v| format!("{f} {v}")))
            .collect();
        let span = match (rec.t.first(), rec.t.last()) {
            (Some(a), Some(b)) => format!("they span {} … {} s", bbsim_core::units::short(*a), bbsim_core::units::short(*b)),
            _ => "there are none".into(),
        };
        bail!(
            "{}: the window holds none of the record's {} speed readings ({span}): move it onto them",
            flags.join(" "),
            rec.t.len()
        );
    }
    Ok(Some(w))
}
