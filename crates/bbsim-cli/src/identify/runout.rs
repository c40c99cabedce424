//! `bbsim identify runout`'s arguments: a probe's run-out trace against the rotor angle from a
//! slow roll and a keyphasor (thesis §4.7, Figure 24; `bbsim_output::identify::runout`).

use std::path::PathBuf;

use bbsim_output::analyze::Spin;
use bbsim_output::identify::{Probe, RunoutInput};

use super::Common;

/// The arguments of `bbsim identify runout`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// The slow-roll record (CSV with a header line, or Parquet): time, the probe's reading and
    /// the keyphasor, sampled together.
    #[arg(value_name = "REC")]
    pub record: PathBuf,
    /// The probe: the table's `probe = "x"|"y"` (the trace adds to that probe's reading only).
    #[arg(long, value_parser = crate::value_parsers::probe())]
    pub probe: Probe,
    /// Column of the keyphasor (one pulse per revolution; a pulse is a rising edge through
    /// half the signal's height).
    #[arg(long, value_name = "COL")]
    pub keyphasor: String,
    /// Column of the probe's reading [default: x_m or y_m (any length unit), or
    /// AMB_sensor_x_m (or AMB_sensor_x with any length unit) with --amb].
    #[arg(long, value_name = "COL")]
    pub column: Option<String>,
    /// The AMB whose sensor column (AMB_sensor_x_m, AMB_sensor_y_m) to read.
    #[arg(long, value_name = "AMB")]
    pub amb: Option<String>,
    /// Time column [default: t_s]; a unit in the name (`t_ms`) is honoured.
    #[arg(long, value_name = "COL")]
    pub t: Option<String>,
    /// Unit of the probe column when its name does not say it, e.g. "um" (default m).
    #[arg(long)]
    pub length_unit: Option<String>,
    /// The station(s) the table is at (the sensor), e.g. sensor1; repeatable.
    #[arg(long, required = true, value_name = "NAME")]
    pub station: Vec<String>,
    /// Spin direction, looking along −z with y up [default: the --apply model's].
    #[arg(long, value_parser = crate::value_parsers::spin())]
    pub spin: Option<Spin>,
    /// The rotor angle θ at a keyphasor pulse (the mark's angle from the rotor's zero mark).
    #[arg(long, default_value = "0 deg", value_name = "ANGLE")]
    pub keyphasor_angle: String,
    /// Angle bins per revolution (the table's points), 4 to 3 600 (0.1°).
    #[arg(long, default_value_t = 72, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(4..=3600))]
    pub bins: usize,
    /// Subtract the trace's mean 1× component: it is the rotor's orbit (a levitated or not so
    /// slow roll), not run-out. Default: kept (at slow roll the rotor's own 1× is negligible).
    #[arg(long = "remove-1x")]
    pub remove_1x: bool,
    #[command(flatten)]
    pub common: Common,
}

impl Args {
    /// What the identification is given.
    pub fn input(&self) -> RunoutInput {
        RunoutInput {
            record: self.record.clone(),
            probe: self.probe,
            keyphasor: self.keyphasor.clone(),
            column: self.column.clone(),
            amb: self.amb.clone(),
            t: self.t.clone(),
            length_unit: self.length_unit.clone(),
            station: self.station.clone(),
            spin: self.spin,
            keyphasor_angle: self.keyphasor_angle.clone(),
            bins: self.bins,
            remove_1x: self.remove_1x,
            apply: self.common.apply.clone(),
        }
    }
}
