//! `bbsim bench`: timings of the core computations ([`modal`]: assembly, modal analysis,
//! Campbell diagram) and of whole drops ([`drops`]); the CLI prints them.

pub mod drops;
pub mod modal;

pub use drops::{bench_drops, DropTiming, BENCH_SPEEDS_RPM};
pub use modal::{bench_modal, ModalTiming};

/// The median of `v` (the upper one of an even count); NaN for none.
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}
