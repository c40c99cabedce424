//! `bbsim identify`: the machine's own parameters from its own measurements (thesis chapter 4).
//! Each subcommand reads records (CSV or Parquet, units in the column names, the readers of
//! `analyze`), calls its fit in `bbsim_core::identify`, and hands an [`Identified`] to
//! [`finish`], which prints the table (or one JSON document with `--json`), writes the fit
//! plots (data, fit, residuals) and `identified.toml` (the model-file keys, each with a comment
//! on where it came from), and with `--apply MODEL` a copy of MODEL with those keys set.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::io::overrides::apply_overrides;
use bbsim_core::units::{parse_quantity, Dim};
use serde_json::Value;

use bbsim_output::plot::{write_line_plot, LinePlot, PlotColor, Series};
use bbsim_output::record::{unit_factor, Record};

pub mod clearance;
pub mod coast;
pub mod runout;
pub mod unbalance;

/// The subcommands.
#[derive(clap::Subcommand)]
pub enum IdentifyCommand {
    /// Backup-bearing clearance and centre offset from the rotor pushed round the clearance
    /// while delevitated (thesis §4.2): a least-squares circle fit.
    Clearance(clearance::Args),
    /// Friction factor μ from a slow drop into locked races (thesis §4.3, 4.1–4.2).
    Friction(Box<coast::FrictionArgs>),
    /// Unbalance m·e and phase per plane from levitated runs at several speeds (thesis §4.4).
    Unbalance(unbalance::Args),
    /// Windage from a levitated coast-down (thesis §4.5, 4.5–4.6).
    Windage(Box<coast::WindageArgs>),
    /// The bearings' drag torque from a sleeved coast-down (thesis §4.6, 4.7–4.8).
    BearingFriction(Box<coast::BearingArgs>),
    /// A probe's run-out trace from a slow roll and a keyphasor (thesis §4.7, Figure 24): a
    /// `[[runout]]` table with `probe = "x"|"y"`.
    Runout(runout::Args),
}

/// Runs one subcommand.
pub fn identify(cmd: IdentifyCommand) -> Result<()> {
    match cmd {
        IdentifyCommand::Clearance(a) => finish(&clearance::identify(&a)?, &a.common),
        IdentifyCommand::Friction(a) => coast::friction(*a),
        IdentifyCommand::Unbalance(a) => unbalance::run(&a),
        IdentifyCommand::Windage(a) => coast::windage(*a),
        IdentifyCommand::BearingFriction(a) => coast::bearing_friction(*a),
        IdentifyCommand::Runout(a) => finish(&runout::identify(&a)?, &a.common),
    }
}

/// The arguments every subcommand takes.
#[derive(clap::Args, Debug, Clone)]
pub struct Common {
    /// Output: a folder for the fit plots and identified.toml; with --apply, the new model
    /// file (NEW.toml), the plots and identified.toml going beside it.
    #[arg(long, short = 'o', default_value = "bbsim-out/identify")]
    pub out: PathBuf,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Write a copy of MODEL with the identified keys set (every other line and comment kept)
    /// to --out.
    #[arg(long, value_name = "MODEL")]
    pub apply: Option<PathBuf>,
    /// Skip the plots.
    #[arg(long)]
    pub no_plots: bool,
}

/// One row of the printed table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// What it is, e.g. "radial clearance".
    pub quantity: String,
    /// The value with its unit, e.g. "291.3 µm".
    pub value: String,
    /// One standard deviation with its unit, or empty.
    pub uncertainty: String,
}

impl Row {
    pub fn new(quantity: impl Into<String>, value: impl Into<String>, uncertainty: impl Into<String>) -> Row {
        Row { quantity: quantity.into(), value: value.into(), uncertainty: uncertainty.into() }
    }
}

/// One model-file key the identification sets.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelKey {
    /// Its path, as for `--set`: `backup_bearings[0].clearance`.
    pub key: String,
    /// Its value as TOML: `"291.3 um"`, `0.21`, `[{ order = 1, amplitude = "3 um" }]`.
    pub value: String,
    /// Where it came from, for the comment above it: "circle fit of rec.csv, 1 200 points,
    /// ±0.4 µm (1σ)".
    pub comment: String,
}

/// What an identification found.
#[derive(Debug, Clone)]
pub struct Identified {
    /// The subcommand, e.g. "clearance" (the JSON's `what`, the files' stem).
    pub what: &'static str,
    pub rows: Vec<Row>,
    /// The JSON document's fields (an object), without `what`, `warnings` and `keys`.
    pub json: Value,
    pub keys: Vec<ModelKey>,
    /// The plots, each with its file stem (`clearance_fit` → clearance_fit.png, .svg).
    pub plots: Vec<(String, LinePlot)>,
    pub warnings: Vec<String>,
}

/// Prints, writes and applies what an identification found (see the module docs).
pub fn finish(id: &Identified, common: &Common) -> Result<()> {
    let (dir, new_model) = match &common.apply {
        Some(_) => {
            if common.out.extension().is_none_or(|e| e != "toml") {
                bail!("--apply MODEL needs --out NEW.toml (the model to write), not {}", common.out.display());
            }
            (common.out.parent().map(Path::to_path_buf).unwrap_or_default(), Some(common.out.clone()))
        }
        None => (common.out.clone(), None),
    };
    if !dir.as_os_str().is_empty() {
        std::fs::create_dir_all(&dir).with_context(|| format!("{}: cannot create the folder", dir.display()))?;
    }
    let mut written = Vec::new();
    let fragment = dir.join("identified.toml");
    std::fs::write(&fragment, fragment_text(id)).with_context(|| format!("{}: cannot write", fragment.display()))?;
    written.push(fragment);
    if !common.no_plots {
        for (stem, plot) in &id.plots {
            let (png, svg) = (dir.join(format!("{stem}.png")), dir.join(format!("{stem}.svg")));
            write_line_plot(plot, &png, &svg)?;
            written.push(png);
        }
    }
    if let (Some(model), Some(new)) = (&common.apply, &new_model) {
        let text = std::fs::read_to_string(model).with_context(|| format!("{}: cannot read", model.display()))?;
        let sets: Vec<String> = id.keys.iter().map(|k| format!("{}={}", k.key, k.value)).collect();
        let out = apply_overrides(&text, &sets).with_context(|| format!("{}: cannot apply", model.display()))?;
        // the result must still be a valid model
        bbsim_core::io::parse_model(&out, &new.display().to_string())
            .map_err(|e| anyhow::anyhow!("the model with the identified values is not valid:\n{e}"))?;
        std::fs::write(new, out).with_context(|| format!("{}: cannot write", new.display()))?;
        written.push(new.clone());
    }
    if common.json {
        let mut doc = match &id.json {
            Value::Object(m) => m.clone(),
            other => {
                let mut m = serde_json::Map::new();
                m.insert("result".into(), other.clone());
                m
            }
        };
        doc.insert("what".into(), Value::from(id.what));
        doc.insert("warnings".into(), Value::from(id.warnings.clone()));
        let keys: serde_json::Map<String, Value> =
            id.keys.iter().map(|k| (k.key.clone(), Value::from(k.value.clone()))).collect();
        doc.insert("keys".into(), Value::Object(keys));
        println!("{}", serde_json::to_string_pretty(&Value::Object(doc))?);
    } else {
        print!("{}", table(id));
        for f in &written {
            println!("wrote {}", f.display());
        }
    }
    Ok(())
}

/// The printed table: one line per row, the warnings after it.
pub fn table(id: &Identified) -> String {
    let w = id.rows.iter().map(|r| r.quantity.chars().count()).max().unwrap_or(0);
    let v = id.rows.iter().map(|r| r.value.chars().count()).max().unwrap_or(0);
    let mut s = format!("identify {}\n", id.what);
    for r in &id.rows {
        let pad = |t: &str, n: usize| format!("{t}{}", " ".repeat(n.saturating_sub(t.chars().count())));
        let unc = if r.uncertainty.is_empty() { String::new() } else { format!("  ± {}", r.uncertainty) };
        s += format!("  {}  {}{unc}\n", pad(&r.quantity, w), pad(&r.value, v)).trim_end();
        s.push('\n');
    }
    for warning in &id.warnings {
        s += &format!("  warning: {warning}\n");
    }
    s
}

/// identified.toml: each key under a comment saying where it came from.
pub fn fragment_text(id: &Identified) -> String {
    let mut s = format!(
        "# bbsim identify {}: model-file keys from measurements (apply with --apply MODEL --out NEW.toml,\n\
         # or --set KEY=VALUE for each)\n",
        id.what
    );
    for w in &id.warnings {
        s += &format!("# warning: {w}\n");
    }
    for k in &id.keys {
        for line in k.comment.lines() {
            s += &format!("# {line}\n");
        }
        s += &format!("# {} = {}\n", k.key, k.value);
        s += &format!("{}\n", dotted_assignment(&k.key, &k.value));
    }
    s
}

/// `a[0].b = v` is not TOML; the fragment spells a key path as a comment and the assignment in
/// `--set` form below it, commented when it has an index (apply it with --apply or --set).
fn dotted_assignment(key: &str, value: &str) -> String {
    if key.contains('[') {
        format!("#   --set '{key}={value}'")
    } else {
        format!("{key} = {value}")
    }
}

/// The column `name` of `rec` in SI units of `dim`: the unit its name states (`x_um`,
/// `t [ms]`), or SI when it states none.
pub fn column_si(rec: &Record, name: &str, dim: Dim) -> Result<Vec<f64>> {
    rec.finite_column(name, unit_factor(name, dim).unwrap_or(1.0))
}

/// A quantity argument (`"290 um"`, `"0.0225 kg*m^2"`) in SI units of `dim`; `what` names
/// the option in errors.
pub fn quantity_arg(what: &str, s: &str, dim: Dim) -> Result<f64> {
    let v = parse_quantity(s, dim).map_err(|e| anyhow::anyhow!("{what} = {s:?}: {e}"))?;
    if !v.is_finite() {
        bail!("{what} = {s:?}: expected a finite value");
    }
    Ok(v)
}

/// The fit plot and the residual plot of y(x): the data as markers, the fit as a line.
pub fn fit_plots(
    stem: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    fit: &[(f64, f64)],
) -> Vec<(String, LinePlot)> {
    let mut p = LinePlot::new(title, x_label, y_label);
    p.series.push(Series::new("data", points.to_vec(), PlotColor::Palette(0)).markers_only());
    p.series.push(Series::new("fit", fit.to_vec(), PlotColor::Palette(1)));
    let mut r = LinePlot::new(format!("{title}: residuals"), x_label, y_label);
    let resid: Vec<(f64, f64)> = points
        .iter()
        .map(|&(x, y)| {
            // the fit line's value at x by linear interpolation (the fit is sampled densely)
            let f = interpolate(fit, x);
            (x, y - f)
        })
        .collect();
    r.series.push(Series::new("data − fit", resid, PlotColor::Palette(0)).markers_only());
    r.series.push(Series::new("0", vec![(first_x(points), 0.0), (last_x(points), 0.0)], PlotColor::Gray).dashed());
    vec![(format!("{stem}_fit"), p), (format!("{stem}_residuals"), r)]
}

fn first_x(p: &[(f64, f64)]) -> f64 {
    p.iter().map(|q| q.0).fold(f64::INFINITY, f64::min)
}

fn last_x(p: &[(f64, f64)]) -> f64 {
    p.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max)
}

/// Linear interpolation in a curve sorted by x (clamped at its ends).
fn interpolate(curve: &[(f64, f64)], x: f64) -> f64 {
    match curve.iter().position(|p| p.0 >= x) {
        None => curve.last().map_or(0.0, |p| p.1),
        Some(0) => curve[0].1,
        Some(i) => {
            let ((x0, y0), (x1, y1)) = (curve[i - 1], curve[i]);
            if x1 == x0 {
                y1
            } else {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Identified {
        Identified {
            what: "clearance",
            rows: vec![Row::new("radial clearance", "291.3 µm", "0.4 µm"), Row::new("points", "1200", "")],
            json: serde_json::json!({ "radius_m": 291.3e-6 }),
            keys: vec![
                ModelKey {
                    key: "backup_bearings[0].clearance".into(),
                    value: "\"291.3 um\"".into(),
                    comment: "circle fit of rec.csv".into(),
                },
                ModelKey { key: "name".into(), value: "\"fitted\"".into(), comment: "a test".into() },
            ],
            plots: Vec::new(),
            warnings: vec!["few points".into()],
        }
    }

    #[test]
    fn table_and_fragment_say_what_and_where_from() {
        let id = sample();
        let t = table(&id);
        assert!(t.contains("radial clearance  291.3 µm  ± 0.4 µm"), "{t}");
        assert!(t.contains("warning: few points"), "{t}");
        let f = fragment_text(&id);
        assert!(f.contains("# circle fit of rec.csv\n# backup_bearings[0].clearance = \"291.3 um\"\n"), "{f}");
        assert!(f.contains("\nname = \"fitted\"\n"), "{f}");
        // the fragment is TOML (the indexed keys are comments)
        f.parse::<toml::Table>().unwrap();
    }

    /// --apply writes the model with the keys set and every comment kept, and refuses an
    /// --out that is not a .toml file.
    #[test]
    fn apply_keeps_the_rest_of_the_model() {
        let dir = std::env::temp_dir().join(format!("bbsim-identify-apply-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let model = dir.join("rig.toml");
        std::fs::write(&model, bbsim_core::THESIS_RIG_TOML).unwrap();
        let mut id = sample();
        id.keys.pop();
        let new = dir.join("new.toml");
        let common = Common { out: new.clone(), json: true, apply: Some(model.clone()), no_plots: true };
        finish(&id, &common).unwrap();
        let text = std::fs::read_to_string(&new).unwrap();
        let m = bbsim_core::io::parse_model(&text, "new").unwrap();
        assert!((m.backup_bearings[0].1.contact.clearance - 291.3e-6).abs() < 1e-12);
        let comments = |t: &str| t.lines().filter(|l| l.trim_start().starts_with('#')).count();
        assert_eq!(comments(&text), comments(bbsim_core::THESIS_RIG_TOML));
        assert!(dir.join("identified.toml").exists());
        let bad = Common { out: dir.join("folder"), ..common };
        assert!(finish(&id, &bad).unwrap_err().to_string().contains("--out NEW.toml"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
