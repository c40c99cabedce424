//! The machine's own parameters from its own measurements (thesis chapter 4): each
//! identification takes measured samples (SI units) and returns its estimate with an
//! uncertainty, the fit's residuals, and warnings. No I/O here: the CLI reads the records and
//! writes the results.
//!
//! Each fit states its uncertainty as one standard deviation from the residuals (the
//! covariance of the least-squares estimate scaled by the residual variance), unless its
//! docs say otherwise, widened for residuals that are correlated in record order, and checked
//! for outliers and misfit ([`ResidualCheck`]).

mod circle;
pub mod coast;
mod error;
mod least_squares;
mod residual_check;
mod slow_roll;
pub mod unbalance;

pub use circle::{fit_circle, CircleFit};
pub use coast::{fit_coast_down, friction_factor, steady_deceleration, CoastFit, CoastTerms, SpeedRecord};
pub use error::IdentifyError;
pub use least_squares::{linear_least_squares, LeastSquares};
pub use residual_check::ResidualCheck;
pub use slow_roll::{keyphasor_pulses, slow_roll_trace, Harmonic1, Pulses, SlowRoll, SlowRollOptions};
