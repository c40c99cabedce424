//! A measured record compared sample by sample with a simulated channel: the RMS of the
//! difference over a time window (the simulated channel interpolated linearly at the
//! measured times). Reading the file is the caller's (bbsim-output's `record`); this holds
//! the samples, SI.

use super::observation::{quantity, string};
use super::spec::CalibrationError;
use crate::model::Model;
use crate::simulation::Simulation;
use crate::units::Dim;

/// The comparison of a record column with a simulated channel.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordComparison {
    /// The record file, as written (relative to the calibration file).
    pub file: String,
    pub column: String,
    /// The simulated channel (`bb1_x_m`).
    pub channel: String,
    /// The window, s (default: the whole overlap).
    pub from: Option<f64>,
    pub to: Option<f64>,
    /// The measured times and values (SI), loaded by the caller.
    pub samples: Option<(Vec<f64>, Vec<f64>)>,
}

impl RecordComparison {
    pub(super) fn parse(t: &toml::Table, path: &str) -> Result<Self, CalibrationError> {
        let time = |k: &str| t.contains_key(k).then(|| quantity(t, k, Dim::TIME, path).map(|q| q.0)).transpose();
        Ok(RecordComparison {
            file: string(t, "file", path, "a record file (CSV or Parquet)")?,
            column: string(t, "column", path, "the record's column, e.g. \"x_um\"")?,
            channel: string(t, "channel", path, "a simulated channel, e.g. \"bb1_x_m\"")?,
            from: time("from")?,
            to: time("to")?,
            samples: None,
        })
    }

    /// The RMS difference simulated − measured over the window, in the channel's SI unit.
    pub fn rms(&self, model: &Model) -> Result<f64, String> {
        let (tm, ym) = self.samples.as_ref().ok_or_else(|| format!("{}: the record is not loaded", self.file))?;
        let mut sim = Simulation::new(model).map_err(|e| e.to_string())?;
        let c = sim
            .channels()
            .iter()
            .position(|n| n == &self.channel)
            .ok_or_else(|| format!("no simulated channel `{}`", self.channel))?;
        let (mut ts, mut ys) = (Vec::new(), Vec::new());
        sim.run(
            |row| {
                ts.push(row[0]);
                ys.push(row[c]);
            },
            |_, _| {},
        )
        .map_err(|e| e.to_string())?;
        let (lo, hi) = (self.from.unwrap_or(f64::NEG_INFINITY), self.to.unwrap_or(f64::INFINITY));
        let (mut sum, mut n) = (0.0, 0usize);
        let mut k = 0;
        for (&t, &y) in tm.iter().zip(ym) {
            if !(t >= lo && t <= hi && y.is_finite()) || ts.len() < 2 || t < ts[0] || t > ts[ts.len() - 1] {
                continue;
            }
            while k + 2 < ts.len() && ts[k + 1] < t {
                k += 1;
            }
            let f = if ts[k + 1] > ts[k] { ((t - ts[k]) / (ts[k + 1] - ts[k])).clamp(0.0, 1.0) } else { 0.0 };
            let s = ys[k] + f * (ys[k + 1] - ys[k]);
            sum += (s - y) * (s - y);
            n += 1;
        }
        if n < 2 {
            return Err(format!("{}: {n} measured samples overlap the simulated window", self.file));
        }
        Ok((sum / n as f64).sqrt())
    }
}
