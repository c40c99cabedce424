//! The files of an identification: the fit plots, `identified.toml` and, with `apply`, the
//! model with the identified keys set.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::io::overrides::apply_overrides;

use super::Identified;
use crate::plot::write_line_plot;

/// Where an identification's files go.
#[derive(Debug, Clone)]
pub struct IdentifyOutputs {
    /// A folder for the fit plots and identified.toml; with `apply`, the new model file
    /// (NEW.toml), the plots and identified.toml going beside it.
    pub out: PathBuf,
    /// A model to write a copy of, with the identified keys set (every other line and comment
    /// kept), to `out`.
    pub apply: Option<PathBuf>,
    /// Write the fit plots.
    pub plots: bool,
}

/// Writes identified.toml, the plots (PNG and SVG) and the model with the keys set; the files
/// written, in order (each plot by its PNG).
pub fn write_identified(id: &Identified, o: &IdentifyOutputs) -> Result<Vec<PathBuf>> {
    let (dir, new_model) = match &o.apply {
        Some(_) => {
            if o.out.extension().is_none_or(|e| e != "toml") {
                bail!("--apply MODEL needs --out NEW.toml (the model to write), not {}", o.out.display());
            }
            (o.out.parent().map(Path::to_path_buf).unwrap_or_default(), Some(o.out.clone()))
        }
        None => (o.out.clone(), None),
    };
    if !dir.as_os_str().is_empty() {
        std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    }
    let mut written = Vec::new();
    let fragment = dir.join("identified.toml");
    std::fs::write(&fragment, id.fragment_text()).with_context(|| format!("{}: cannot write", fragment.display()))?;
    written.push(fragment);
    if o.plots {
        for (stem, plot) in &id.plots {
            let (png, svg) = (dir.join(format!("{stem}.png")), dir.join(format!("{stem}.svg")));
            write_line_plot(plot, &png, &svg)?;
            written.push(png);
        }
    }
    if let (Some(model), Some(new)) = (&o.apply, &new_model) {
        let text = super::model_text(model)?;
        let sets: Vec<String> = id.keys.iter().map(|k| format!("{}={}", k.key, k.value)).collect();
        let out = apply_overrides(&text, &sets).with_context(|| format!("{}: cannot apply", model.display()))?;
        // the result must still be a valid model
        bbsim_core::io::parse_model(&out, &new.display().to_string())
            .map_err(|e| anyhow::anyhow!("the model with the identified values is not valid:\n{e}"))?;
        std::fs::write(new, out).with_context(|| format!("{}: cannot write", new.display()))?;
        written.push(new.clone());
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `apply` writes the model with the keys set and every comment kept, and refuses an
    /// `out` that is not a .toml file.
    #[test]
    fn apply_keeps_the_rest_of_the_model() {
        let dir = std::env::temp_dir().join(format!("bbsim-identify-apply-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let model = dir.join("rig.toml");
        std::fs::write(&model, bbsim_core::THESIS_RIG_TOML).unwrap();
        let mut id = crate::identify::identified::tests::sample();
        id.keys.pop();
        let new = dir.join("new.toml");
        let o = IdentifyOutputs { out: new.clone(), apply: Some(model.clone()), plots: false };
        let written = write_identified(&id, &o).unwrap();
        assert_eq!(written, vec![dir.join("identified.toml"), new.clone()]);
        let text = std::fs::read_to_string(&new).unwrap();
        let m = bbsim_core::io::parse_model(&text, "new").unwrap();
        assert!((m.backup_bearings[0].1.contact.clearance - 291.3e-6).abs() < 1e-12);
        let comments = |t: &str| t.lines().filter(|l| l.trim_start().starts_with('#')).count();
        assert_eq!(comments(&text), comments(bbsim_core::THESIS_RIG_TOML));
        assert!(dir.join("identified.toml").exists());
        let bad = IdentifyOutputs { out: dir.join("folder"), ..o };
        assert!(write_identified(&id, &bad).unwrap_err().to_string().contains("--out NEW.toml"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
