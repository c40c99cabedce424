//! Reading and writing model files.

pub mod model_file;
pub mod overrides;
pub mod ross;
pub mod ross_export;
mod runout_csv;
pub mod toml_reader;

pub use model_file::{load_model, parse_model, parse_model_in};
