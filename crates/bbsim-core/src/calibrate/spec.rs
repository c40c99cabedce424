//! The calibration file (TOML, `version = 1`, docs/calibration-file.md): a base model, fixed
//! overrides, the parameters to fit and the observations to fit them to, and the fit's
//! settings. [`CalibrationSpec::parse`] checks everything against the base model before any
//! run: every parameter at its start and at both bounds (the others at their starts), and
//! every observation's station, plane, figure or channel.

use std::path::PathBuf;

use super::observation::{Observation, ObservationKind};
use super::parameter::Parameter;
use crate::io::overrides::apply_overrides;
use crate::io::parse_model_in;
use crate::model::Model;
use crate::sweep::{number_unit, Scale};

/// A problem with a calibration file: where (key path), the value, what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct CalibrationError {
    pub path: String,
    pub message: String,
}

pub(super) fn err(path: impl Into<String>, message: impl Into<String>) -> CalibrationError {
    CalibrationError { path: path.into(), message: message.into() }
}

/// The fit's method.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Bounded Levenberg–Marquardt on the normalised residuals (the default).
    LevenbergMarquardt,
    /// Nelder–Mead simplex on the sum of squared normalised residuals (no derivatives).
    NelderMead,
}

/// `[fit]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitSettings {
    pub method: Method,
    /// Most evaluations (one parameter vector, all observations), Jacobians included.
    pub max_evaluations: usize,
    /// Finite-difference step in the normalised parameters (fraction of each range).
    pub step: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        FitSettings { method: Method::LevenbergMarquardt, max_evaluations: 200, step: 0.01 }
    }
}

/// A checked calibration.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationSpec {
    pub name: String,
    /// The base model's text with `set` applied, its label and folder.
    pub base_text: String,
    pub base_label: String,
    pub base_dir: Option<PathBuf>,
    pub parameters: Vec<Parameter>,
    pub observations: Vec<Observation>,
    pub fit: FitSettings,
}

const TOP: [&str; 7] = ["version", "name", "base", "set", "parameters", "observations", "fit"];

impl CalibrationSpec {
    /// Reads a calibration file's text; `resolve_base` gives the base model (text, label,
    /// folder) for `base`, as for a sweep file. All problems found are returned together.
    pub fn parse(
        text: &str,
        resolve_base: impl Fn(&str) -> Result<(String, String, Option<PathBuf>), String>,
    ) -> Result<CalibrationSpec, Vec<CalibrationError>> {
        let doc: toml::Table =
            text.parse().map_err(|e: toml::de::Error| vec![err("calibration file", e.message().to_string())])?;
        let mut errors = Vec::new();
        for k in doc.keys() {
            if !TOP.contains(&k.as_str()) {
                errors.push(err(k.clone(), format!("unknown key (expected {})", TOP.join(", "))));
            }
        }
        match doc.get("version").and_then(|v| v.as_integer()) {
            Some(1) => {}
            Some(v) => errors.push(err("version", format!("{v}: expected 1"))),
            None => errors.push(err("version", "missing: expected version = 1")),
        }
        let name = doc.get("name").and_then(|v| v.as_str()).unwrap_or("calibration").to_string();
        let (base_text, base_label, base_dir) = match doc.get("base").and_then(|v| v.as_str()) {
            Some(b) => resolve_base(b).map_err(|e| vec![err("base", e)])?,
            None => return Err(vec![err("base", "missing: the base model (\"thesis_rig\" or a model file)")]),
        };
        let set: Vec<String> = match doc.get("set") {
            None => vec![],
            Some(toml::Value::Array(a)) if a.iter().all(|v| v.is_str()) => {
                a.iter().filter_map(|v| v.as_str().map(String::from)).collect()
            }
            Some(_) => return Err(vec![err("set", "expected a list of KEY=VALUE strings")]),
        };
        let base_text = apply_overrides(&base_text, &set).map_err(|e| vec![err("set", e.to_string())])?;
        let fit = match Self::fit(doc.get("fit")) {
            Ok(f) => f,
            Err(e) => {
                errors.push(e);
                FitSettings::default()
            }
        };
        let mut parameters = Vec::new();
        match doc.get("parameters") {
            Some(toml::Value::Array(a)) if !a.is_empty() => {
                for (i, p) in a.iter().enumerate() {
                    match Self::parameter(i, p) {
                        Ok(p) => parameters.push(p),
                        Err(e) => errors.push(e),
                    }
                }
            }
            _ => errors.push(err("parameters", "missing: at least one [[parameters]] table")),
        }
        let mut observations = Vec::new();
        match doc.get("observations") {
            Some(toml::Value::Array(a)) if !a.is_empty() => {
                for (i, o) in a.iter().enumerate() {
                    match Observation::parse(i, o) {
                        Ok(o) => observations.push(o),
                        Err(e) => errors.push(e),
                    }
                }
            }
            _ => errors.push(err("observations", "missing: at least one [[observations]] table")),
        }
        for (i, o) in observations.iter().enumerate() {
            if observations[..i].iter().any(|p| p.name == o.name) {
                errors.push(err(
                    format!("observations[{i}].name"),
                    format!("`{}` is the name of an earlier observation", o.name),
                ));
            }
        }
        for (i, p) in parameters.iter().enumerate() {
            if parameters[..i].iter().any(|q| q.name == p.name) {
                errors.push(err(
                    format!("parameters[{i}].name"),
                    format!("`{}` is the name of an earlier parameter", p.name),
                ));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        if fit.method == Method::LevenbergMarquardt && observations.len() < parameters.len() {
            errors.push(err(
                "observations",
                format!(
                    "{} observations for {} parameters: least squares needs at least as many",
                    observations.len(),
                    parameters.len()
                ),
            ));
        }
        let spec = CalibrationSpec { name, base_text, base_label, base_dir, parameters, observations, fit };
        // the base at the starts, and each parameter at both bounds
        let start: Vec<f64> = spec.parameters.iter().map(|p| p.start).collect();
        let model = match spec.model(&start) {
            Ok(m) => Some(m),
            Err(e) => {
                errors.push(err("parameters (all at start)", e));
                None
            }
        };
        for (i, p) in spec.parameters.iter().enumerate() {
            for (which, v) in [("lower bound", p.lower), ("upper bound", p.upper)] {
                let mut vals = start.clone();
                vals[i] = v;
                if let Err(e) = spec.model(&vals) {
                    errors.push(err(
                        format!("parameters[{i}] ({}), {which} {}", p.name, format!("{v} {}", p.unit).trim()),
                        e,
                    ));
                }
            }
        }
        if let Some(m) = &model {
            errors.extend(spec.check_observations(m));
        }
        if errors.is_empty() {
            Ok(spec)
        } else {
            Err(errors)
        }
    }

    fn fit(v: Option<&toml::Value>) -> Result<FitSettings, CalibrationError> {
        let mut f = FitSettings::default();
        let Some(v) = v else { return Ok(f) };
        let t = v.as_table().ok_or_else(|| err("fit", "expected a table"))?;
        for (k, v) in t {
            match k.as_str() {
                "method" => {
                    f.method = match v.as_str() {
                        Some("levenberg_marquardt") => Method::LevenbergMarquardt,
                        Some("nelder_mead") => Method::NelderMead,
                        _ => {
                            return Err(err(
                                "fit.method",
                                format!("`{v}`: expected \"levenberg_marquardt\" or \"nelder_mead\""),
                            ))
                        }
                    }
                }
                "max_evaluations" => match v.as_integer() {
                    Some(n) if (1..=100_000).contains(&n) => f.max_evaluations = n as usize,
                    _ => {
                        return Err(err(
                            "fit.max_evaluations",
                            format!("`{v}`: expected a whole number from 1 to 100000"),
                        ))
                    }
                },
                "step" => match v.as_float().or(v.as_integer().map(|n| n as f64)) {
                    Some(s) if s > 0.0 && s <= 0.25 => f.step = s,
                    _ => {
                        return Err(err(
                            "fit.step",
                            format!("`{v}`: expected a fraction of the parameter range, 0 < step ≤ 0.25"),
                        ))
                    }
                },
                _ => return Err(err(format!("fit.{k}"), "unknown key (expected method, max_evaluations, step)")),
            }
        }
        Ok(f)
    }

    fn parameter(i: usize, v: &toml::Value) -> Result<Parameter, CalibrationError> {
        let path = format!("parameters[{i}]");
        let p = |k: &str| format!("{path}.{k}");
        let t = v.as_table().ok_or_else(|| err(&path, "expected a table"))?;
        for k in t.keys() {
            if !["key", "keys", "name", "start", "bounds", "scale", "comment"].contains(&k.as_str()) {
                return Err(err(p(k), "unknown key (expected key or keys, name, start, bounds, scale)"));
            }
        }
        let keys: Vec<String> = match (t.get("key"), t.get("keys")) {
            (Some(toml::Value::String(k)), None) => vec![k.trim().to_string()],
            (None, Some(toml::Value::Array(a))) if !a.is_empty() && a.iter().all(|v| v.is_str()) => {
                a.iter().filter_map(|v| v.as_str().map(|s| s.trim().to_string())).collect()
            }
            (Some(_), Some(_)) => return Err(err(p("keys"), "give `key` or `keys`, not both")),
            (None, Some(v)) => return Err(err(p("keys"), format!("`{v}`: expected a list of model keys"))),
            (Some(v), None) => return Err(err(p("key"), format!("`{v}`: expected a model key, e.g. \"ambs[0].kp\""))),
            (None, None) => {
                return Err(err(
                    p("key"),
                    "missing: the model key this parameter sets, e.g. key = \"unbalance[0].magnitude\"",
                ))
            }
        };
        let name = match t.get("name") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(v) => return Err(err(p("name"), format!("`{v}`: expected a string"))),
            None => keys[0].clone(),
        };
        let path = format!("{path} ({name})");
        let p = |k: &str| format!("{path}.{k}");
        let num = |v: &toml::Value, at: String| -> Result<(f64, String), CalibrationError> {
            let text = match v {
                toml::Value::String(s) => s.clone(),
                toml::Value::Integer(n) => n.to_string(),
                toml::Value::Float(f) => format!("{f:?}"),
                _ => return Err(err(at, format!("`{v}`: expected a number with its unit, e.g. \"4e5 N/m\""))),
            };
            number_unit(&text)
                .ok_or_else(|| err(at, format!("`{text}`: expected a number with its unit, e.g. \"4e5 N/m\"")))
        };
        let (lower, upper) = match t.get("bounds") {
            Some(toml::Value::Array(a)) if a.len() == 2 => (num(&a[0], p("bounds[0]"))?, num(&a[1], p("bounds[1]"))?),
            Some(v) => {
                return Err(err(
                    p("bounds"),
                    format!("`{v}`: expected [lower, upper], e.g. [\"1e5 N/m\", \"1e6 N/m\"]"),
                ))
            }
            None => return Err(err(p("bounds"), "missing: expected [lower, upper], e.g. [\"1e5 N/m\", \"1e6 N/m\"]")),
        };
        let start =
            num(t.get("start").ok_or_else(|| err(p("start"), "missing: the fit's starting value"))?, p("start"))?;
        if lower.1 != upper.1 || start.1 != lower.1 {
            return Err(err(
                p("bounds"),
                format!(
                    "units `{}`, `{}` (bounds) and `{}` (start) differ: write them in one unit",
                    lower.1, upper.1, start.1
                ),
            ));
        }
        let scale = match t.get("scale").map(|v| v.as_str()) {
            None | Some(Some("linear")) => Scale::Linear,
            Some(Some("log")) => Scale::Log,
            Some(_) => return Err(err(p("scale"), format!("`{}`: expected \"linear\" or \"log\"", t["scale"]))),
        };
        if lower.0 >= upper.0 {
            return Err(err(p("bounds"), format!("[{}, {}]: expected lower < upper", lower.0, upper.0)));
        }
        if scale == Scale::Log && lower.0 <= 0.0 {
            return Err(err(p("bounds"), format!("[{}, {}]: a log scale needs positive bounds", lower.0, upper.0)));
        }
        if !(lower.0..=upper.0).contains(&start.0) {
            return Err(err(
                p("start"),
                format!("{} {}: expected within the bounds [{}, {}]", start.0, start.1, lower.0, upper.0),
            ));
        }
        Ok(Parameter { name, keys, start: start.0, lower: lower.0, upper: upper.0, unit: start.1, scale })
    }

    /// The overrides of parameter values `values` (in each parameter's unit).
    pub fn sets(&self, values: &[f64]) -> Vec<String> {
        self.parameters.iter().zip(values).flat_map(|(p, v)| p.sets(*v)).collect()
    }

    /// The model text at `values`.
    pub fn model_text(&self, values: &[f64]) -> Result<String, String> {
        apply_overrides(&self.base_text, &self.sets(values)).map_err(|e| e.to_string())
    }

    /// The validated model at `values`.
    pub fn model(&self, values: &[f64]) -> Result<Model, String> {
        let text = self.model_text(values)?;
        parse_model_in(&text, &self.base_label, self.base_dir.as_deref()).map_err(|e| e.to_string())
    }

    /// What each observation needs of the model (its station, plane, figure, channel).
    fn check_observations(&self, m: &Model) -> Vec<CalibrationError> {
        let (channels, figures) = match crate::simulation::Simulation::new(m) {
            Ok(s) => (s.channels(), super::drop::figure_names(&s)),
            Err(e) => return vec![err("base", format!("cannot be simulated: {e}"))],
        };
        let bearings: Vec<String> = m.backup_bearings.iter().map(|(_, b)| b.name.clone()).collect();
        let mut errors = Vec::new();
        for (i, o) in self.observations.iter().enumerate() {
            let at = |k: &str| format!("observations[{i}] ({}).{k}", o.name);
            let problem = match &o.kind {
                ObservationKind::LevitatedOrbit { station, .. } => {
                    super::levitated::LevitatedRecord::xy_channels(&channels, station).is_none().then(|| {
                        (
                            at("station"),
                            format!(
                                "`{station}` has no x, y channels (a backup bearing or an AMB of the model: {}, {})",
                                bearings.join(", "),
                                m.ambs.iter().map(|a| a.name.as_str()).collect::<Vec<_>>().join(", ")
                            ),
                        )
                    })
                }
                ObservationKind::Unbalance { figure, .. } => {
                    if m.ambs.is_empty() {
                        Some((at("kind"), "the model has no AMBs to levitate it".to_string()))
                    } else {
                        figure.check(m).err().map(|e| (at("plane"), e))
                    }
                }
                ObservationKind::CoastDown(c) => c.model(m).err().map(|e| (at("kind"), e)),
                ObservationKind::Drop { figure } => (!figures.contains(figure)).then(|| {
                    (
                        at("figure"),
                        format!(
                            "`{figure}` is not a drop figure (e.g. {}_vval, {}_rdq, final_speed_rpm)",
                            bearings.first().map_or("bb1", |s| s),
                            bearings.first().map_or("bb1", |s| s)
                        ),
                    )
                }),
                ObservationKind::Record(r) => (!channels.contains(&r.channel)).then(|| {
                    (
                        at("channel"),
                        format!(
                            "`{}` is not a simulated channel (e.g. {})",
                            r.channel,
                            channels.iter().skip(1).take(4).cloned().collect::<Vec<_>>().join(", ")
                        ),
                    )
                }),
            };
            if let Some((p, m)) = problem {
                errors.push(err(p, m));
            }
        }
        errors
    }
}
