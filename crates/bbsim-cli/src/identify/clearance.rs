//! `bbsim identify clearance`'s arguments: the backup-bearing clearance and centre from the
//! rotor pushed round it while delevitated (thesis §4.2, `bbsim_output::identify::clearance`).

use std::path::PathBuf;

use bbsim_output::identify::ClearanceInput;

use super::Common;

/// The arguments of `bbsim identify clearance`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Records (CSV with a header line, or Parquet) of the rotor pushed round the clearance;
    /// the points of several are fitted together.
    #[arg(required = true, value_name = "REC")]
    pub records: Vec<PathBuf>,
    /// Column of the probe's x, in the machine frame (not relative to the bearing centre)
    /// [default: x_m (or x with any length unit), or NAME_x_m with --bearing].
    #[arg(long)]
    pub x: Option<String>,
    /// Column of y [default: y_m, or NAME_y_m with --bearing].
    #[arg(long)]
    pub y: Option<String>,
    /// The columns NAME_x_m, NAME_y_m (as `analyze --bearing`). bbsim's own time series give
    /// the rotor relative to the bearing centre there (its offset removed): add the offset
    /// back to fit one.
    #[arg(long, value_name = "NAME")]
    pub bearing: Option<String>,
    /// Unit of the x and y columns when their names do not say it, e.g. "um" (default m).
    #[arg(long)]
    pub length_unit: Option<String>,
    /// The bearing whose keys identified.toml sets: backup_bearings[INDEX].clearance, .offset.
    #[arg(long, default_value_t = 0, value_name = "INDEX")]
    pub bearing_index: usize,
    /// Downweight outliers (Huber then Tukey IRLS on the distances): probe glitches, bounces.
    #[arg(long)]
    pub robust: bool,
    /// The contact's deflection while pushed, F/K (e.g. "0.5 um"), subtracted from the fitted
    /// radius to give the clearance [default 0].
    #[arg(long, value_name = "LENGTH")]
    pub deflection: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

impl Args {
    /// What the identification is given.
    pub fn input(&self) -> ClearanceInput {
        ClearanceInput {
            records: self.records.clone(),
            x: self.x.clone(),
            y: self.y.clone(),
            bearing: self.bearing.clone(),
            length_unit: self.length_unit.clone(),
            bearing_index: self.bearing_index,
            robust: self.robust,
            deflection: self.deflection.clone(),
        }
    }
}
