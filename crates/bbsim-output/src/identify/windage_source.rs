//! The windage a `--windage` value names: `none`, `thesis`, `thesis-printed`, a
//! `{ quadratic = … }` table, the output of `identify windage` (its JSON, or identified.toml),
//! or a model file.

use std::path::Path;

use anyhow::{Context, Result};
use bbsim_core::model::drag::RotorDrag;

/// The rotor drag a `--windage` value names (`identify friction --windage`, `identify bearing-friction --windage`), as TOML text of
/// `drag.windage` (and `drag.braking_torque`) read through the model-file reader.
pub fn windage_arg(s: &str) -> Result<(RotorDrag, String)> {
    let path = Path::new(s);
    let (windage, brake): (String, Option<String>) = if path.is_file() {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
        if path.extension().is_some_and(|e| e == "json") {
            let doc: serde_json::Value =
                serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
            let w = doc["keys"]["drag.windage"].as_str().with_context(|| {
                format!("{}: no keys.\"drag.windage\" (the output of identify windage --json)", path.display())
            })?;
            (w.to_string(), None)
        } else if let Ok(m) = bbsim_core::io::parse_model(&text, s) {
            return Ok((m.rotor_drag, format!("the [drag] of {s}")));
        } else {
            // identified.toml: the `drag.windage = …` line
            let line = |key: &str| {
                text.lines()
                    .map(str::trim)
                    .find(|l| l.starts_with(key) && l[key.len()..].trim_start().starts_with('='))
                    .map(|l| l[key.len()..].trim_start()[1..].trim().to_string())
            };
            let w = line("drag.windage").with_context(|| {
                format!("{}: neither a model file nor a fragment with `drag.windage = …`", path.display())
            })?;
            (w, line("drag.braking_torque"))
        }
    } else if ["none", "thesis", "thesis-printed"].contains(&s) {
        (format!("\"{s}\""), None)
    } else {
        (s.to_string(), None)
    };
    let mut sets = vec![format!("drag.windage={windage}")];
    sets.extend(brake.iter().map(|b| format!("drag.braking_torque={b}")));
    let text = bbsim_core::io::overrides::apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets)
        .map_err(|e| anyhow::anyhow!("--windage {s:?}: {e}"))?;
    let m = bbsim_core::io::parse_model(&text, "--windage")
        .map_err(|e| anyhow::anyhow!("--windage {s:?}: not a windage of the model file:\n{e}"))?;
    Ok((m.rotor_drag, format!("windage {windage}")))
}
