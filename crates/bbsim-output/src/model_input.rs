//! The model a front end was given: a model file or the built-in thesis rig, with `--set`
//! overrides (bbsim_core::io::overrides) applied before validation.

use std::path::Path;

use anyhow::{Context, Result};
use bbsim_core::io::{load_model, parse_model_in};
use bbsim_core::Model;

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
    let (text, name, label, dir) = match model {
        Some(p) => (
            std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
            p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
            p.display().to_string(),
            p.parent(),
        ),
        None => {
            (bbsim_core::THESIS_RIG_TOML.to_string(), "thesis_rig".to_string(), "built-in thesis rig".to_string(), None)
        }
    };
    let text = bbsim_core::io::overrides::apply_overrides(&text, set).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    parse_model_in(&text, &name, dir).map_err(|mut e| {
        e.file = Some(if set.is_empty() { label.clone() } else { format!("{label} (with --set)") });
        anyhow::anyhow!("{e}")
    })
}

pub fn model_label(model: Option<&Path>) -> String {
    model.map(|p| p.display().to_string()).unwrap_or_else(|| "built-in thesis rig (examples/thesis_rig.toml)".into())
}
