//! The model a front end was given: a model file or the built-in thesis rig, with `--set`
//! overrides (bbsim_core::io::overrides) applied before validation.

use std::path::{Path, PathBuf};

use anyhow::Result;
use bbsim_core::error::ModelErrors;
use bbsim_core::io::overrides::{apply_overrides, OverrideError};
use bbsim_core::io::{load_model, parse_model_in};
use bbsim_core::Model;

/// Model-file text and where it came from.
#[derive(Debug, Clone)]
pub struct ModelSource {
    pub text: String,
    /// The model's name when the file gives none (the file's stem).
    pub name: String,
    /// The file (or "built-in thesis rig"), for messages.
    pub label: String,
    /// The folder the file names in the model are relative to.
    pub dir: Option<PathBuf>,
}

/// Why a model could not be loaded.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be read.
    Read(String),
    /// An override could not be applied (`--set key: message`).
    Override { label: String, key: String, message: String, error: OverrideError },
    /// The model (with its overrides) is not valid: every problem, at its key.
    Model(ModelErrors),
}

impl std::fmt::Display for LoadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LoadError::Read(s) => write!(f, "{s}"),
            LoadError::Override { label, error, .. } => write!(f, "{label}: {error}"),
            LoadError::Model(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LoadError {}

impl ModelSource {
    /// The model file at `p`.
    pub fn file(p: &Path) -> Result<ModelSource, LoadError> {
        Ok(ModelSource {
            text: std::fs::read_to_string(p).map_err(|e| LoadError::Read(format!("reading {}: {e}", p.display())))?,
            name: p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            label: p.display().to_string(),
            dir: p.parent().map(Path::to_path_buf),
        })
    }

    /// The built-in thesis rig (examples/thesis_rig.toml).
    pub fn thesis_rig() -> ModelSource {
        ModelSource {
            text: bbsim_core::THESIS_RIG_TOML.to_string(),
            name: "thesis_rig".to_string(),
            label: "built-in thesis rig".to_string(),
            dir: None,
        }
    }

    /// The text with `set` (`KEY=VALUE`) applied.
    pub fn text_with(&self, set: &[String]) -> Result<String, LoadError> {
        apply_overrides(&self.text, set).map_err(|error| {
            let (key, message) = match &error {
                OverrideError::Path { key, message } => (key.clone(), message.clone()),
                OverrideError::Syntax(s) => (s.clone(), error.to_string()),
                OverrideError::Toml { .. } => (String::new(), error.to_string()),
            };
            LoadError::Override { label: self.label.clone(), key, message, error }
        })
    }

    /// The validated model with `set` applied; its errors name the file (and the overrides).
    pub fn parse(&self, set: &[String]) -> Result<Model, LoadError> {
        let text = self.text_with(set)?;
        parse_model_in(&text, &self.name, self.dir.as_deref()).map_err(|mut e| {
            e.file = Some(if set.is_empty() { self.label.clone() } else { format!("{} (with --set)", self.label) });
            LoadError::Model(e)
        })
    }
}

/// The model file, or the built-in thesis rig.
pub fn load(model: Option<&Path>) -> Result<Model> {
    load_with(model, &[])
}

/// The model file (or the built-in thesis rig) with `--set KEY=VALUE` overrides applied.
pub fn load_with(model: Option<&Path>, set: &[String]) -> Result<Model> {
    if set.is_empty() {
        if let Some(p) = model {
            return load_model(p).map_err(|e| anyhow::anyhow!("{e}"));
        }
    }
    let source = match model {
        Some(p) => ModelSource::file(p).map_err(|e| anyhow::anyhow!("{e}"))?,
        None => ModelSource::thesis_rig(),
    };
    source.parse(set).map_err(|e| anyhow::anyhow!("{e}"))
}

pub fn model_label(model: Option<&Path>) -> String {
    model.map(|p| p.display().to_string()).unwrap_or_else(|| "built-in thesis rig (examples/thesis_rig.toml)".into())
}
