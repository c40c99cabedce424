//! Model updating from measurements (`bbsim calibrate`): a calibration file names a base model,
//! the parameters to fit (model keys, start, bounds, scale) and observations, each a simulated
//! measurement procedure of thesis chapter 4 with a target and tolerance; the fit adjusts the
//! parameters until the simulated observations meet their targets, and says what the
//! observations fix. This module reads and checks the file, simulates the observations and
//! fits; the journal, parallel runs, reports and records are bbsim-output's.

mod coast_down;
mod drop;
mod eigen;
mod evaluate;
mod fit;
mod identifiability;
mod levitated;
mod observation;
mod parameter;
mod record;
mod spec;

pub use coast_down::CoastDown;
pub use drop::{figure as drop_figure, figure_names as drop_figure_names};
pub use eigen::symmetric_eigen;
pub use evaluate::evaluate;
pub use fit::{fit, Batch, FitOutcome, Iteration, MAX_STEP};
pub use identifiability::{identifiability, Identifiability, LooseDirection, LOOSE};
pub use levitated::{
    unbalance_figure, Balance, LevitatedRecord, LevitatedRun, OrbitFigure, UnbalanceFigure, DURATION, SETTLE,
};
pub use observation::{Observation, ObservationKind};
pub use parameter::Parameter;
pub use record::RecordComparison;
pub use spec::{CalibrationError, CalibrationSpec, FitSettings, Method};
