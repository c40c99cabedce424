//! The delevitation simulation (thesis chapter 3): rotor, AMBs, backup bearings in housings,
//! friction, inner-race spin-up and rotor coast-down, integrated in time.
//!
//! The equations ([`DropSystem`]) are assembled from sub-models that keep one contract
//! ([`SubModel`]): [`PlacedBearing`], [`PlacedAmb`], [`RotorSpeed`], [`Forcing`], and the later
//! sub-models a feature registers ([`DropSystem::add_submodel`], such as
//! [`crate::thermal`]'s network). The run
//! ([`Simulation`]) drives an integrator over them, stopping at events.

mod events;
mod forcing;
mod forward_difference;
mod jacobian;
mod modal_rotor;
mod placed_amb;
mod placed_bearing;
mod recorder;
mod rotor_speed;
mod row_matrix;
mod run;
mod sim_error;
pub mod submodel;
mod summary;
pub mod system;

pub use events::EventKind;
pub use forcing::Forcing;
pub use modal_rotor::{ModalRotor, ReductionSettings};
pub use placed_amb::{PlacedAmb, ReadingRunout, PEAK_FORCE};
pub use placed_bearing::{
    BearingStates, ContactPeaks, PlacedBearing, BB_STATES, FINAL_RACE_SPEED, MAX_PENETRATION, PEAK_CONTACT_FORCE,
};
pub use recorder::{Recorder, SummaryRecorder};
pub use rotor_speed::{RotorSpeed, FINAL_SPEED, INITIAL_SPEED};
pub use row_matrix::RowMatrix;
pub use run::{Simulation, Stop};
pub use sim_error::SimError;
pub use submodel::{
    BearingAdjustment, Channels, Jac, Offered, Point, Stage, StateLayout, SubModel, ToleranceScales, EXPLICIT,
};
pub use summary::{
    BearingSummary, LoadSharing, MetricsBasis, MetricsSpanReport, RunSummary, CONTACT_FRACTION, FAILURE, FIRST_CONTACT,
    SIMULATED, STEPS,
};
pub use system::{DropSystem, ProbeRunout};
