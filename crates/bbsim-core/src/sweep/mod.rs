//! Parametric studies (thesis chapter 7): a sweep file names a base model and axes over any
//! model key (the paths of `bbsim run --set`); a design (full grid, Monte Carlo or Latin
//! hypercube with a seed) expands them into runs. Running them is the CLI's job; this module
//! only reads, checks and expands, so every parameter error is found before a run starts.

mod design;
mod spec;

pub use design::{expand, Run, SplitMix64};
pub(crate) use spec::literal;
pub use spec::{number_unit, Axis, AxisValues, Design, Scale, SweepError, SweepSpec};
