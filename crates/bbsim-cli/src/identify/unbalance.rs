//! `bbsim identify unbalance`'s arguments: the unbalance of each plane from levitated runs at
//! several speeds (thesis §4.4, eq. 4.3–4.4; `bbsim_output::identify::unbalance`).

use std::path::PathBuf;

use bbsim_output::identify::UnbalanceInput;

use super::Common;

/// Unbalance m·e and phase per plane from levitated runs at several speeds (thesis §4.4).
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    /// Records (CSV or Parquet), one per speed, at least 3.
    #[arg(required = true, value_name = "REC")]
    pub records: Vec<PathBuf>,
    /// Equivalent AMB stiffness K of (4.3), e.g. "4e5 N/m" (with --model: replaces the model's
    /// AMBs by this linear one).
    #[arg(long, value_name = "K")]
    pub amb_stiffness: Option<String>,
    /// Equivalent AMB damping C of (4.3), e.g. "300 N*s/m".
    #[arg(long, value_name = "C")]
    pub amb_damping: Option<String>,
    /// The machine's model: its rotor and AMBs give the exact force balance (the rotor's
    /// inertia included; the controller AMB's dynamic stiffness).
    #[arg(long, value_name = "MODEL")]
    pub model: Option<PathBuf>,
    /// A plane NAME:XCOL:YCOL[:SENSOR]: its station (with --model) or name, the orbit columns,
    /// and (with --model) the station the columns measure at. Repeatable; default the AMBs'
    /// `<amb>_sensor_x_m`, `<amb>_sensor_y_m` of a bbsim record.
    #[arg(long = "plane", value_name = "NAME:XCOL:YCOL[:SENSOR]")]
    pub planes: Vec<String>,
    /// Keyphasor column: one pulse per revolution, θ = 0 at each pulse.
    #[arg(long, value_name = "COL")]
    pub keyphasor: Option<String>,
    /// Speed column (e.g. `rotor_speed_rpm`): θ = ∫Ω dt with θ = 0 at t = 0.
    #[arg(long, value_name = "COL")]
    pub speed_col: Option<String>,
    /// Rotor angle column (e.g. `theta_rad`).
    #[arg(long, value_name = "COL")]
    pub angle_col: Option<String>,
    /// Time column.
    #[arg(long, default_value = "t_s", value_name = "COL")]
    pub time_col: String,
    /// Spin direction, `cw` or `ccw` (default: the model's, else the direction the 1× orbits
    /// whirl in, as an unbalance whirls forward).
    #[arg(long, value_name = "DIR")]
    pub spin: Option<String>,
    /// Radial clearance: a record whose orbit reaches 95 % of it is left out (the bbsim
    /// records' `*_normal_force_n` contact channels are checked without it).
    #[arg(long, value_name = "C")]
    pub clearance: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

impl Args {
    /// What the identification is given.
    pub fn input(&self) -> UnbalanceInput {
        UnbalanceInput {
            records: self.records.clone(),
            amb_stiffness: self.amb_stiffness.clone(),
            amb_damping: self.amb_damping.clone(),
            model: self.model.clone(),
            planes: self.planes.clone(),
            keyphasor: self.keyphasor.clone(),
            speed_col: self.speed_col.clone(),
            angle_col: self.angle_col.clone(),
            time_col: self.time_col.clone(),
            spin: self.spin.clone(),
            clearance: self.clearance.clone(),
        }
    }
}
