//! bbsim core: rotor models, modal analysis, the delevitation simulation of an AMB-supported
//! rotor dropping into its backup bearings ([`simulation`]), the severity figures of a drop
//! ([`metrics`]) and parametric studies ([`sweep`]).
//!
//! The library has no CLI, plotting or Python code; I/O of model files is in [`io`].

// Index loops are the clearest form of the matrix arithmetic here.
#![allow(clippy::needless_range_loop)]

pub mod analysis;
pub mod calibrate;
pub mod campaign;
pub mod contact;
pub mod error;
pub mod figures;
pub mod identify;
pub mod integrate;
pub mod io;
pub mod linalg;
pub mod metrics;
pub mod model;
pub mod plausible;
pub mod progress;
pub mod simulation;
pub mod sweep;
pub mod thermal;
pub mod units;
pub mod warning;

pub use error::{AnalysisError, ModelError, ModelErrors};
pub use model::Model;

/// The built-in thesis-rig model (`examples/thesis_rig.toml`).
pub const THESIS_RIG_TOML: &str = include_str!("../../../examples/thesis_rig.toml");
