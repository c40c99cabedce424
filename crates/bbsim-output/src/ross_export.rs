//! `bbsim export-ross`: a model's rotor written as a ROSS rotor file (`ross.Rotor.load`) by
//! `bbsim_core::io::ross_export`, the way back of `import-ross`.

use std::path::Path;

use anyhow::Result;
use bbsim_core::model::Model;

/// Writes the rotor of `model` to `output` (an existing file only with `force`).
pub fn export_ross_file(model: &Model, output: &Path, force: bool) -> Result<()> {
    let text = bbsim_core::io::ross_export::export_ross(&model.rotor, &model.name)
        .map_err(|e| anyhow::anyhow!("cannot export to ROSS: {e}"))?;
    crate::files::write_new(output, text, force)
}
