//! `bbsim identify friction | windage | bearing-friction`'s arguments: the spin-down
//! identifications of thesis §4.3, §4.5 and §4.6 from a speed record (`bbsim_output::identify`'s
//! `friction`, `windage`, `bearing_friction`; docs/identify/coast.md).

use std::path::PathBuf;

use bbsim_output::identify::{BearingFrictionInput, FrictionInput, SpeedInput, WindageInput};

use super::Common;

/// The speed record: which columns, and the window.
#[derive(clap::Args, Debug, Clone)]
pub struct SpeedArgs {
    /// The record (CSV or Parquet, units in the column names).
    pub record: PathBuf,
    /// The time column (default `t_s`, or `t` with any time unit).
    #[arg(long)]
    pub time_col: Option<String>,
    /// The speed column (default `rotor_speed_rpm`, or `rotor_speed` with any speed unit); a
    /// signal held between pickup pulses is reduced to one reading per pulse.
    #[arg(long)]
    pub speed_col: Option<String>,
    /// Read the speed from this once-per-revolution pulse column instead (2π/period).
    #[arg(long, value_name = "COL")]
    pub keyphasor: Option<String>,
    /// Marks per revolution of the pickup (keyphasor or held speed signal).
    #[arg(long, default_value_t = 1)]
    pub pulses_per_rev: usize,
    /// Start of the fitting window (e.g. "0.2 s"); default automatic.
    #[arg(long)]
    pub from: Option<String>,
    /// End of the fitting window; default automatic.
    #[arg(long)]
    pub to: Option<String>,
}

/// `bbsim identify friction`: μ from a slow drop into locked races (§4.3, 4.1–4.2).
#[derive(clap::Args, Debug, Clone)]
pub struct FrictionArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia of the rotor, e.g. "5.74e-3 kg*m^2".
    #[arg(long)]
    pub inertia: String,
    /// Mass of the rotor (all of it, when it rests in several bearings), e.g. "7.08 kg".
    #[arg(long)]
    pub mass: Option<String>,
    /// Radius of the journal at the bearings, e.g. "12.22 mm".
    #[arg(long)]
    pub journal_radius: String,
    /// The weight the bearings carry instead of mass·g (a machine that is not horizontal).
    #[arg(long)]
    pub normal_force: Option<String>,
    /// Gravity for mass·g.
    #[arg(long, default_value = "9.81 m/s^2")]
    pub gravity: String,
    /// Windage to remove: `none`, `thesis`, `thesis-printed`, a `{ quadratic = … }` table, or
    /// the output of `identify windage` (its JSON, or identified.toml), or a model file.
    #[arg(long)]
    pub windage: Option<String>,
    /// The bearing(s) whose friction is set (repeat); default all of --apply MODEL's, or 0 and 1.
    #[arg(long = "bearing-index")]
    pub bearing_index: Vec<usize>,
    #[command(flatten)]
    pub common: Common,
}

/// `bbsim identify windage`: the levitated coast-down (§4.5, 4.5–4.6).
#[derive(clap::Args, Debug, Clone)]
pub struct WindageArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia Ip of the rotor.
    #[arg(long)]
    pub inertia: String,
    /// The law: `linear-quadratic` α = −(b·ω + c·ω²), or `quadratic` with a constant term
    /// α = −(a + b·ω + c·ω²)·S(ω/ω_t) (the thesis refit's form).
    #[arg(long, default_value = "linear-quadratic")]
    pub form: String,
    /// ω_t of the constant term's regularised sign.
    #[arg(long)]
    pub transition_speed: Option<String>,
    /// Draw the fit up to this speed (a warning: beyond the measured range).
    #[arg(long)]
    pub extrapolate_to: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// `bbsim identify bearing-friction`: the sleeved coast-down (§4.6, 4.7–4.8).
#[derive(clap::Args, Debug, Clone)]
pub struct BearingArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia of what spins: the rotor plus its races' inertia seen at the rotor
    /// (N·J·(R_journal/R_race)²).
    #[arg(long)]
    pub inertia: String,
    /// The windage, as for `identify friction --windage` (required: `none` to skip).
    #[arg(long)]
    pub windage: String,
    /// Polar inertia of the rotor alone, which the windage law (a deceleration, measured
    /// levitated) acts on: its torque is rotor inertia·α_w; default --inertia.
    #[arg(long)]
    pub rotor_inertia: Option<String>,
    /// Degree of the bearings' torque in ω: 1 (breakaway + viscous) or 2.
    #[arg(long, default_value_t = 1)]
    pub degree: usize,
    /// Convert to a per-race law for N races sharing the torque (needs --load), 1 to 64.
    #[arg(long, value_name = "N", value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=64))]
    pub per_race: Option<usize>,
    /// The load (per race) the coast-down was measured at, stated with the law.
    #[arg(long)]
    pub load: Option<String>,
    /// Journal and race radii for the race speed (ω_race = Ω·R_journal/R_race); default equal.
    #[arg(long)]
    pub journal_radius: Option<String>,
    #[arg(long)]
    pub race_radius: Option<String>,
    /// The bearings whose race_drag is set (repeat); default 0 … N−1.
    #[arg(long = "bearing-index")]
    pub bearing_index: Vec<usize>,
    #[command(flatten)]
    pub common: Common,
}

impl SpeedArgs {
    fn input(&self) -> SpeedInput {
        SpeedInput {
            record: self.record.clone(),
            time_col: self.time_col.clone(),
            speed_col: self.speed_col.clone(),
            keyphasor: self.keyphasor.clone(),
            pulses_per_rev: self.pulses_per_rev,
            from: self.from.clone(),
            to: self.to.clone(),
        }
    }
}

impl FrictionArgs {
    /// What the identification is given.
    pub fn input(&self) -> FrictionInput {
        FrictionInput {
            speed: self.speed.input(),
            inertia: self.inertia.clone(),
            mass: self.mass.clone(),
            journal_radius: self.journal_radius.clone(),
            normal_force: self.normal_force.clone(),
            gravity: self.gravity.clone(),
            windage: self.windage.clone(),
            bearing_index: self.bearing_index.clone(),
            apply: self.common.apply.clone(),
        }
    }
}

impl WindageArgs {
    /// What the identification is given.
    pub fn input(&self) -> WindageInput {
        WindageInput {
            speed: self.speed.input(),
            inertia: self.inertia.clone(),
            form: self.form.clone(),
            transition_speed: self.transition_speed.clone(),
            extrapolate_to: self.extrapolate_to.clone(),
            apply: self.common.apply.clone(),
        }
    }
}

impl BearingArgs {
    /// What the identification is given.
    pub fn input(&self) -> BearingFrictionInput {
        BearingFrictionInput {
            speed: self.speed.input(),
            inertia: self.inertia.clone(),
            windage: self.windage.clone(),
            rotor_inertia: self.rotor_inertia.clone(),
            degree: self.degree,
            per_race: self.per_race,
            load: self.load.clone(),
            journal_radius: self.journal_radius.clone(),
            race_radius: self.race_radius.clone(),
            bearing_index: self.bearing_index.clone(),
            apply: self.common.apply.clone(),
        }
    }
}
