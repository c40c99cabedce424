//! `bbsim export-ross`: a model's rotor as a ROSS rotor file (the way back of `import-ross`).

use std::path::Path;

use anyhow::{bail, Context, Result};

/// Writes the rotor of `model` (or the built-in rig) to `output` for `ross.Rotor.load`.
pub fn run(model: Option<&Path>, output: &Path, force: bool) -> Result<()> {
    let m = bbsim_output::model_input::load(model)?;
    let text = bbsim_core::io::ross_export::export_ross(&m.rotor, &m.name)
        .map_err(|e| anyhow::anyhow!("cannot export to ROSS: {e}"))?;
    if output.exists() && !force {
        bail!("{} exists; pass --force to overwrite it", output.display());
    }
    std::fs::write(output, text).with_context(|| format!("writing {}", output.display()))?;
    let r = &m.rotor;
    println!(
        "exported {} → {}: {} shaft elements ({} layered), {} couplings, {} disks, {} point masses, {} bearings; load with ross.Rotor.load",
        m.name,
        output.display(),
        r.elements.len() + r.layers.len(),
        r.layers.len(),
        r.couplings.len(),
        r.disks.len(),
        r.point_masses.len(),
        r.supports.len()
    );
    Ok(())
}
