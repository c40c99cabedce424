//! Severity of a drop (thesis chapter 5, docs/severity.md): impulse (5.1–5.2), the rotor drop
//! quality RDQ (5.3–5.9), the non-dimensional path speeds Dval, Vval and Vvala (5.13–5.15), and
//! the whirl of the orbit.
//!
//! Every figure is computed from a sampled record (default fs = 10 kHz, as on the thesis rig)
//! of the rotor centre relative to the backup-bearing centre, by accumulators that take one
//! sample at a time with constant work and memory: the same code serves a simulation while it
//! runs, a measured record read from a file, and a live test. Batch functions push a whole
//! record through them.

mod class_check;
mod expectation;
mod full_spectrum;
mod impulse;
mod rdq;
mod severity;
mod trend;
mod vval;
mod whirl;

pub use class_check::{observed_regime, rdq_level, vval_level, ClassCheck};
pub use expectation::{ends_rocking, forward_whirl_then_settles, median, BearingOutcome, Expectation, Verdict};
pub use full_spectrum::{FullSpectrum, SpectrumError, SpectrumSettings};
pub use impulse::Impulse;
pub use rdq::{bouncing_weight, sector_angle, Rdq, RdqClass, RdqParams, RdqResult};
pub use severity::{
    severity_figures, BearingSeverity, Severity, SeverityParams, DOMINANT_REGIME, IMPULSE, IMPULSE_PER_SECOND,
    MAX_WHIRL_FREQUENCY, RDQ, RDQ_CLASS, REGIME_FRACTIONS, VVAL, VVALA, VVAL_CLASS,
};
pub use trend::trend;
pub use vval::{vval, Vval, VvalClass, VvalResult};
pub use whirl::{Lock, Regime, RegimeSpan, Whirl, WhirlDiagnosis, WhirlParams, WhirlSummary, REGIMES};
