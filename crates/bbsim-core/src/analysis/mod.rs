//! Linear analyses of the rotor: complex modes and the Campbell diagram.

pub mod campbell;
pub mod modal;

pub use campbell::{Branch, Campbell, CriticalSpeed};
pub use modal::{ModalAnalysis, ModalResult, ModalSettings, Mode, ModeShape, Reduction, Whirl};
