//! Time integration: the explicit adaptive Dormand–Prince 5(4) method with dense output and
//! event location.

mod dopri5;

pub use dopri5::{locate_root, Dopri5, Dopri5Settings, Dopri5Stats, OdeSystem, StepError};
