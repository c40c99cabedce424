//! The delevitation simulation (thesis chapter 3): rotor, AMBs, backup bearings in housings,
//! friction, inner-race spin-up and rotor coast-down, integrated in time.

mod modal_rotor;

pub use modal_rotor::{ModalRotor, ReductionSettings};
