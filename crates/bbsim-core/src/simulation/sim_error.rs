//! Why a run could not be set up, or stopped early: what happened and where.

use crate::error::AnalysisError;
use crate::metrics::WhirlDiagnosis;

/// Why a run could not be set up, or stopped early.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The rotor's matrices or its modal reduction failed (a massless DOF, an eigensolver
    /// that did not converge, a reduction setting out of range).
    #[error("rotor: {0}")]
    Rotor(#[from] AnalysisError),
    /// The model has no backup bearing to drop into.
    #[error("the model has no [[backup_bearings]]: nothing to drop into")]
    NoBackupBearings,
    /// A state or its derivative became NaN or infinite at time `t`: the state's index and
    /// the sub-model it belongs to ("backup bearing bb1 (race)").
    #[error("the simulation diverged at t = {t:.6} s in {owner}")]
    NotFinite { t: f64, state: usize, owner: String },
    /// The step size fell below `solver.min_step` at time `t` with the state still finite:
    /// the integrator is stuck (`h` the last step tried, s).
    #[error(
        "the integrator got stuck at t = {t:.6} s: the step fell to {h:.1e} s, below solver.min_step, with the \
         state still finite (try solver.method = \"rosw\", or a larger solver.rtol)"
    )]
    StepTooSmall { t: f64, h: f64 },
    /// The rotor was driven into backup bearing `bearing` by more than its journal radius at
    /// time `t`: it has passed through the bearing, so the state is growing without bound (a
    /// contact far too soft for the loads, or a blow-up).
    #[error(
        "the simulation diverged at t = {t:.6} s in backup bearing {bearing} (penetration {:.0} µm, more than the \
         journal radius: the rotor has passed through the bearing; the contact is far too soft for the loads)",
        depth_m * 1e6
    )]
    Penetration { t: f64, bearing: String, depth_m: f64, journal_radius_m: f64 },
    /// The rotor was driven through a backup bearing (penetration beyond the journal radius) by a
    /// growing dry-friction backward whirl or whip in contact: the orbit's diagnosis
    /// ([`WhirlDiagnosis`], `metrics::whirl`) instead of "the contact is too soft".
    #[error(
        "the simulation diverged at t = {t:.6} s in backup bearing {bearing} (penetration {penetration_um:.0} µm, \
         more than the journal radius) by {diagnosis}"
    )]
    Whirl { t: f64, bearing: String, penetration_um: f64, diagnosis: WhirlDiagnosis },
    /// A sub-model stopped the run after the step that ended at `t`, for the reason it gives
    /// ([`SubModel::stop`](crate::simulation::SubModel::stop)): an event it owns, such as a
    /// seizure, not a divergence.
    #[error("{owner} stopped the run at t = {t:.6} s: {reason}")]
    Stopped { t: f64, owner: String, reason: String },
    /// The caller asked the run to stop ([`Simulation::run_interruptible`]'s `interrupt`), at
    /// the end of the step that ended at `t`: not a fault of the model.
    ///
    /// [`Simulation::run_interruptible`]: crate::simulation::Simulation::run_interruptible
    #[error("the run was interrupted at t = {t:.6} s")]
    Interrupted { t: f64 },
}
