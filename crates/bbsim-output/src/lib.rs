//! bbsim's output layer, shared by the command-line program (`bbsim-cli`) and the Python package
//! (`bbsim-py`): the files and figures of drops, records, sweeps and validation studies. The
//! physics is bbsim-core's; the front ends parse arguments, convert and print.
//!
//! | module | what it is |
//! | --- | --- |
//! | [`model_input`] | a model file (or the built-in rig) with `--set` overrides |
//! | [`check`] | `bbsim check`'s summary of a model, as text |
//! | [`modes`] | complex modes at speeds and `bbsim modes --json` |
//! | [`campbell`] | a Campbell diagram and its critical speeds: CSV files and plots |
//! | [`speed_arg`] | a speed as the command line writes it (a bare number is rpm) |
//! | [`drop`] | a drop and its files: summary.json, time series, plots, report.html |
//! | [`timeseries`] | streaming timeseries.parquet and timeseries.csv |
//! | [`record`] | reading a record (CSV or Parquet) with units in column names |
//! | [`analyze`] | the severity figures of records (`bbsim analyze`) |
//! | [`identify`] | the machine's parameters from its records (`bbsim identify`): fits, plots, identified.toml, `--apply` |
//! | [`ross_import`], [`ross_export`] | ROSS rotor files converted and written (`import-ross`, `export-ross`) |
//! | [`bench`] | the timings of `bbsim bench` |
//! | [`sweep`] | sweeps: journal runs.jsonl, resume, shards, merge; results tables ([`results_table`]) and plots ([`sweep_plot`]) |
//! | [`validate`] | validation studies (thesis chapter 6) |
//! | [`report`], [`describe`] | report.html; one-line descriptions of model parts |
//! | [`files`] | file-system calls whose errors name the path |
//! | [`number`] | numbers as the terminal (and the summaries) show them |
//! | [`plot`] | PNG/SVG line plots, heat maps and Campbell diagrams with an embedded font |

pub mod analyze;
pub mod bench;
pub mod calibrate;
pub mod campaign;
pub mod campbell;
pub mod check;
pub mod describe;
pub mod drop;
pub mod figures;
pub mod files;
pub mod identify;
pub mod interactive;
pub mod journal_lines;
pub mod model_input;
pub mod modes;
pub mod number;
pub mod plot;
pub mod record;
pub mod report;
pub mod results_table;
pub mod ross_export;
pub mod ross_import;
pub mod speed_arg;
pub mod sweep;
pub mod sweep_plot;
pub mod timeseries;
pub mod validate;
