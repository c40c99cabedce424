//! The delevitation simulation (thesis chapter 3): rotor, AMBs, backup bearings in housings,
//! friction, inner-race spin-up and rotor coast-down, integrated in time.

mod jacobian;
mod modal_rotor;
mod run;
mod system;

pub use modal_rotor::{ModalRotor, ReductionSettings};
pub use run::{BearingSummary, LoadSharing, RunSummary, SimError, Simulation};
pub use system::{DropSystem, PlacedAmb, PlacedBearing, ProbeRunout, BB_STATES};
