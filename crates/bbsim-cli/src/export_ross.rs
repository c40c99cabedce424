//! `bbsim export-ross`: a model's rotor as a ROSS rotor file (the way back of `import-ross`),
//! written by `bbsim_output::ross_export`.

use std::path::Path;

use anyhow::Result;

/// Writes the rotor of `model` (or the built-in rig) to `output` for `ross.Rotor.load`.
pub fn run(model: Option<&Path>, output: &Path, force: bool) -> Result<()> {
    let m = bbsim_output::model_input::load(model)?;
    bbsim_output::ross_export::export_ross_file(&m, output, force)?;
    let r = &m.rotor;
    outln!(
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
