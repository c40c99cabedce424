//! `bbsim import-ross`: a ROSS rotor file (`Rotor.save`) converted by `bbsim_core::io::ross`
//! and written as a bbsim model file, once the converted model is known to load.

use std::path::Path;

use anyhow::{Context, Result};
use bbsim_core::io::parse_model;
use bbsim_core::io::ross::RossImport;
use bbsim_core::model::Model;

/// Converts the ROSS file `ross` and writes the model file `output` (an existing one only with
/// `force`): the conversion (its notes and what was not converted) and the model it loads as.
pub fn import_ross_file(ross: &Path, output: &Path, force: bool) -> Result<(RossImport, Model)> {
    let text = std::fs::read_to_string(ross).with_context(|| format!("reading {}", ross.display()))?;
    let name = ross.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let imported =
        bbsim_core::io::ross::import_ross(&text, &name).map_err(|e| anyhow::anyhow!("{}: {e}", ross.display()))?;
    let stem = output.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let model = parse_model(&imported.model_toml, &stem).map_err(|e| {
        // each error's table in the converted text names its ROSS element in its header's comment
        let lines: Vec<&str> = imported.model_toml.lines().collect();
        let mut from: Vec<String> = e
            .errors
            .iter()
            .filter_map(|m| {
                let (line, _) = m.line?;
                let header = lines[..line.min(lines.len())].iter().rev().find(|l| l.starts_with('['))?;
                let comment = header.split_once('#').map(|c| c.1.trim().to_string());
                Some(comment.unwrap_or_else(|| header.trim().to_string()))
            })
            .collect();
        from.dedup();
        anyhow::anyhow!(
            "{}: a ROSS value that bbsim refuses ({}): {}",
            ross.display(),
            if from.is_empty() { "see the errors".to_string() } else { format!("in {}", from.join(", ")) },
            e.errors.iter().map(|m| m.body()).collect::<Vec<_>>().join("; ")
        )
    })?;
    crate::files::write_new(output, &imported.model_toml, force)?;
    Ok((imported, model))
}
