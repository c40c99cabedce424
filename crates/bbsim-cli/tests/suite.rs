//! The integration tests of the bbsim program, one test binary: each file below is a module, so that
//! cargo compiles and links one executable instead of one per file (each linked the whole
//! dependency tree with its debug info). Run one file's tests by its module path, e.g.
//! `cargo test -p bbsim-cli --test suite calibrate::`.

#[path = "calibrate.rs"]
mod calibrate;
#[path = "campaign.rs"]
mod campaign;
#[path = "cli.rs"]
mod cli;
#[path = "identify_coast.rs"]
mod identify_coast;
#[path = "identify_geometry.rs"]
mod identify_geometry;
#[path = "identify_honesty.rs"]
mod identify_honesty;
#[path = "identify_unbalance.rs"]
mod identify_unbalance;
#[path = "identify_walkthrough.rs"]
mod identify_walkthrough;
#[path = "limits.rs"]
mod limits;
#[path = "no_nonsense.rs"]
mod no_nonsense;
#[path = "readme_figures.rs"]
mod readme_figures;
#[path = "ross_values.rs"]
mod ross_values;
