//! The integration tests of bbsim-core, one test binary: each file below is a module, so that
//! cargo compiles and links one executable instead of one per file (each linked the whole
//! dependency tree with its debug info). Run one file's tests by its module path, e.g.
//! `cargo test -p bbsim-core --test suite amb::`.

#[path = "amb.rs"]
mod amb;
#[path = "campaign.rs"]
mod campaign;
#[path = "contact.rs"]
mod contact;
#[path = "coupling.rs"]
mod coupling;
#[path = "drive.rs"]
mod drive;
#[path = "drop.rs"]
mod drop;
#[path = "failure_modes.rs"]
mod failure_modes;
#[path = "identify_clearance.rs"]
mod identify_clearance;
#[path = "identify_honesty.rs"]
mod identify_honesty;
#[path = "identify_coast.rs"]
mod identify_coast;
#[path = "identify_runout.rs"]
mod identify_runout;
#[path = "identify_unbalance.rs"]
mod identify_unbalance;
#[path = "loads.rs"]
mod loads;
#[path = "metrics.rs"]
mod metrics;
#[path = "model_files.rs"]
mod model_files;
#[path = "module_graph.rs"]
mod module_graph;
#[path = "mutation_corpus.rs"]
mod mutation_corpus;
#[path = "ross_elements.rs"]
mod ross_elements;
#[path = "ross_export.rs"]
mod ross_export;
#[path = "ross_import.rs"]
mod ross_import;
#[path = "ross_rubbing.rs"]
mod ross_rubbing;
#[path = "rotor_closed_forms.rs"]
mod rotor_closed_forms;
#[path = "run_loop.rs"]
mod run_loop;
#[path = "runout.rs"]
mod runout;
#[path = "sweep.rs"]
mod sweep;
#[path = "thermal.rs"]
mod thermal;
#[path = "thesis_ch6.rs"]
mod thesis_ch6;
#[path = "whip.rs"]
mod whip;
