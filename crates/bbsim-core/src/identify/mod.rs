//! The machine's own parameters from its own measurements (thesis chapter 4): each
//! identification takes measured samples (SI units) and returns its estimate with an
//! uncertainty, the fit's residuals, and warnings. No I/O here: the CLI reads the records and
//! writes the results.
//!
//! Each fit states its uncertainty as one standard deviation from the residuals (the
//! covariance of the least-squares estimate scaled by the residual variance), unless its
//! docs say otherwise.

pub mod coast;
mod error;
mod least_squares;
pub mod unbalance;

pub use coast::{fit_coast_down, friction_factor, steady_deceleration, CoastFit, CoastTerms, SpeedRecord};
pub use error::IdentifyError;
pub use least_squares::{linear_least_squares, LeastSquares};
