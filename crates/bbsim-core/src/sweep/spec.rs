//! The sweep file (TOML, `version = 1`).
//!
//! ```toml
//! version = 1
//! name = "stiffness x damping"
//! base = "thesis_rig"              # the built-in rig, or a model file relative to this file
//! unset = ["event.failure_time"]   # keys removed from the base (optional)
//! set = ["event.failure_bearing=\"bb1\""]  # fixed overrides of every run (optional)
//! [design]
//! kind = "grid"                    # "grid" (default), "monte_carlo", "latin_hypercube"
//! samples = 100                    # monte_carlo / latin_hypercube
//! seed = 1
//! [[axes]]
//! keys = ["backup_bearings[0].stiffness", "backup_bearings[1].stiffness"]  # or key = "…"
//! name = "stiffness"               # the column name (default: the first key)
//! from = "1e7 N/m"                 # a range: from, to, steps, scale = "linear" | "log"
//! to = "1e9 N/m"
//! steps = 5
//! scale = "log"
//! [[axes]]
//! key = "backup_bearings[0].friction"
//! factors = [0.5, 1, 2]            # multipliers on the base model's value (Figures 58–60)
//! [[axes]]
//! key = "event.drop_speed"
//! values = ["2692 rpm", "4119 rpm", "5543 rpm"]
//! ```

use crate::io::overrides::{apply_overrides, read_value, remove_keys};
use std::path::PathBuf;

use crate::io::parse_model_in;

/// A problem with a sweep file: where, the value, what was expected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SweepError {
    /// Key path in the sweep file (`axes[1].to`) or the file.
    pub path: String,
    pub message: String,
}

/// The most runs a sweep lays out: a million drops, days of work on a large machine (the 1 200
/// of the thesis' section 7.1 take minutes); more is a typing slip, refused before any
/// allocation.
pub const MAX_RUNS: usize = 1_000_000;

fn err(path: impl Into<String>, message: impl Into<String>) -> SweepError {
    SweepError { path: path.into(), message: message.into() }
}

/// Spacing of a range axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    Linear,
    Log,
}

/// The values of one axis.
#[derive(Debug, Clone, PartialEq)]
pub enum AxisValues {
    /// Listed values: TOML literals as written (`"5e7 N/m"`, `0.2`).
    List(Vec<String>),
    /// A range `from`…`to` in `unit` (the text after the number, the same at both ends).
    Range { from: f64, to: f64, steps: usize, scale: Scale, unit: String },
    /// Multipliers of the base model's value `base` (in `unit`).
    /// Multipliers, each key scaled from its own base value (number, unit), in key order.
    Factors { factors: Vec<f64>, bases: Vec<(f64, String)> },
}

/// One axis: the keys it sets (all to the same value) and its values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    pub name: String,
    pub keys: Vec<String>,
    pub values: AxisValues,
}

/// How the axes combine into runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Design {
    /// Every combination (full factorial), the first axis slowest.
    Grid,
    /// `samples` independent uniform draws (log-uniform on log axes).
    MonteCarlo { samples: usize, seed: u64 },
    /// `samples` runs, each axis cut into `samples` strata used once each.
    LatinHypercube { samples: usize, seed: u64 },
}

/// A checked sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSpec {
    pub name: String,
    /// The base model's text and where it came from.
    pub base_text: String,
    pub base_label: String,
    /// The directory of the base model file, for the file names in it (run-out tables); `None`
    /// for the built-in rig.
    pub base_dir: Option<PathBuf>,
    pub design: Design,
    pub axes: Vec<Axis>,
    /// Write each run's time series.
    pub timeseries: bool,
}

/// Splits `"1e7 N/m"` into (1e7, "N/m"); a bare number has unit "".
pub fn number_unit(text: &str) -> Option<(f64, String)> {
    let t = text.trim();
    let end = t
        .char_indices()
        .take_while(|(i, c)| {
            c.is_ascii_digit()
                || *c == '.'
                || *c == 'e'
                || *c == 'E'
                || ((*c == '-' || *c == '+') && (*i == 0 || t[..*i].ends_with(['e', 'E'])))
        })
        .map(|(i, c)| i + c.len_utf8())
        .last()?;
    let v: f64 = t[..end].parse().ok()?;
    v.is_finite().then(|| (v, t[end..].trim().to_string()))
}

/// A value as the TOML literal an override takes: a string with its unit, or a bare number.
pub(crate) fn literal(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        format!("{v:?}")
    } else {
        format!("\"{v:?} {unit}\"")
    }
}

impl SweepSpec {
    /// Reads a sweep file's text. `resolve_base` turns `base` into (model text, label, the
    /// model file's directory): the built-in rig or a file relative to the sweep file. Every axis value is applied to the
    /// base model and checked as a model file would be, so a wrong key, unit or range is
    /// reported here, before any run.
    pub fn parse(
        text: &str,
        resolve_base: impl Fn(&str) -> Result<(String, String, Option<PathBuf>), String>,
    ) -> Result<SweepSpec, Vec<SweepError>> {
        let doc: toml::Table =
            text.parse().map_err(|e: toml::de::Error| vec![err("sweep file", e.message().to_string())])?;
        let mut errors = Vec::new();
        for k in doc.keys() {
            if !["version", "name", "base", "unset", "set", "design", "axes", "outputs"].contains(&k.as_str()) {
                errors.push(err(
                    k.clone(),
                    "unknown key (expected version, name, base, unset, set, design, axes, outputs)",
                ));
            }
        }
        match doc.get("version").and_then(|v| v.as_integer()) {
            Some(1) => {}
            Some(v) => errors.push(err("version", format!("{v}: expected 1"))),
            None => errors.push(err("version", "missing: expected version = 1")),
        }
        let name = doc.get("name").and_then(|v| v.as_str()).unwrap_or("sweep").to_string();
        let (base_text, base_label, base_dir) = match doc.get("base").and_then(|v| v.as_str()) {
            Some(b) => match resolve_base(b) {
                Ok(x) => x,
                Err(e) => return Err(vec![err("base", e)]),
            },
            None => return Err(vec![err("base", "missing: the base model (\"thesis_rig\" or a model file)")]),
        };
        if let Err(e) = parse_model_in(&base_text, &base_label, base_dir.as_deref()) {
            return Err(vec![err("base", format!("{base_label} is not a valid model: {e}"))]);
        }
        // the base as every run starts from it: keys removed, fixed overrides applied
        let strings = |k: &str| -> Result<Vec<String>, SweepError> {
            match doc.get(k) {
                None => Ok(vec![]),
                Some(toml::Value::Array(a)) => a
                    .iter()
                    .map(|v| v.as_str().map(String::from).ok_or_else(|| err(k, "expected a list of strings")))
                    .collect(),
                Some(_) => Err(err(k, "expected a list of strings")),
            }
        };
        let (unset, set) = match (strings("unset"), strings("set")) {
            (Ok(u), Ok(s)) => (u, s),
            (a, b) => return Err([a.err(), b.err()].into_iter().flatten().collect()),
        };
        let base_text = match remove_keys(&base_text, &unset) {
            Ok(t) => t,
            Err(e) => return Err(vec![err("unset", e.to_string())]),
        };
        let base_text = match apply_overrides(&base_text, &set) {
            Ok(t) => t,
            Err(e) => return Err(vec![err("set", e.to_string())]),
        };
        // (the base with `unset`/`set` alone need not be a valid model, e.g. an angle failure
        // whose angle an axis gives: each axis value is checked below with the others)
        // design
        let mut design = Design::Grid;
        if let Some(d) = doc.get("design") {
            let Some(d) = d.as_table() else { return Err(vec![err("design", "expected a table")]) };
            let kind = d.get("kind").and_then(|v| v.as_str()).unwrap_or("grid");
            let samples = d.get("samples").and_then(|v| v.as_integer());
            let seed = d.get("seed").and_then(|v| v.as_integer()).unwrap_or(1);
            let need_samples = |errors: &mut Vec<SweepError>| match samples {
                Some(n) if n as u64 > MAX_RUNS as u64 => {
                    errors.push(err("design.samples", format!("{n}: expected at most {MAX_RUNS} samples")));
                    0
                }
                Some(n) if n > 0 => n as usize,
                _ => {
                    errors.push(err("design.samples", "expected a positive number of samples"));
                    0
                }
            };
            design = match kind {
                "grid" => Design::Grid,
                "monte_carlo" => Design::MonteCarlo { samples: need_samples(&mut errors), seed: seed as u64 },
                "latin_hypercube" => Design::LatinHypercube { samples: need_samples(&mut errors), seed: seed as u64 },
                k => {
                    errors.push(err(
                        "design.kind",
                        format!("`{k}`: expected \"grid\", \"monte_carlo\" or \"latin_hypercube\""),
                    ));
                    Design::Grid
                }
            };
        }
        let timeseries = match doc.get("outputs").and_then(|o| o.as_table()).and_then(|o| o.get("timeseries")) {
            None => false,
            Some(v) => v.as_bool().unwrap_or_else(|| {
                errors.push(err("outputs.timeseries", format!("{v}: expected true or false")));
                false
            }),
        };
        // axes
        let mut axes = Vec::new();
        let empty = Vec::new();
        let list = match doc.get("axes") {
            Some(toml::Value::Array(a)) if a.is_empty() => {
                errors.push(err("axes", "empty: at least one [[axes]] table"));
                &empty
            }
            Some(toml::Value::Array(a)) => a,
            Some(_) => {
                errors.push(err("axes", "expected [[axes]] tables"));
                &empty
            }
            None => {
                errors.push(err("axes", "missing: at least one [[axes]] table"));
                &empty
            }
        };
        for (i, a) in list.iter().enumerate() {
            match Self::axis(i, a, &base_text, &design) {
                Ok(ax) => axes.push(ax),
                Err(e) => errors.extend(e),
            }
        }
        // one name and one key per axis: a column or a key given twice would hide a value
        for (i, ax) in axes.iter().enumerate() {
            if let Some(j) = axes[..i].iter().position(|o| o.name == ax.name) {
                errors.push(err(format!("axes[{i}].name"), format!("`{}` is axes[{j}]'s name too: give each axis its own", ax.name)));
            }
            for k in &ax.keys {
                if let Some(j) = axes[..i].iter().position(|o| o.keys.contains(k)) {
                    errors.push(err(format!("axes[{i}].keys"), format!("`{k}` is set by axes[{j}] too: the later axis would overwrite it")));
                }
            }
        }
        // a design of more runs than any study takes is refused before it is laid out
        if matches!(design, Design::Grid) {
            let runs = axes.iter().map(|a| a.len() as f64).product::<f64>();
            if runs > MAX_RUNS as f64 {
                errors.push(err("axes", format!("a grid of {runs:e} runs: expected at most {MAX_RUNS} (fewer steps or values, or a sampled design)")));
            }
        }
        // each value of each axis must make a valid model, together with the first values of
        // the other axes (keys can depend on each other: end_time and failure_time)
        let first: Vec<(String, f64)> =
            axes.iter().map(|ax| ax.check_values().into_iter().next().unwrap_or_default()).collect();
        for (i, ax) in axes.iter().enumerate() {
            for v in ax.check_values() {
                let sets: Vec<String> = axes
                    .iter()
                    .enumerate()
                    .flat_map(|(j, other)| other.sets(if j == i { &v } else { &first[j] }))
                    .collect();
                let checked = apply_overrides(&base_text, &sets).map_err(|e| e.to_string()).and_then(|t| {
                    parse_model_in(&t, &base_label, base_dir.as_deref()).map(|_| ()).map_err(|e| e.to_string())
                });
                if let Err(e) = checked {
                    errors.push(err(format!("axes[{i}] ({}), value {}", ax.name, v.0), e));
                    break;
                }
            }
        }
        if errors.is_empty() {
            Ok(SweepSpec { name, base_text, base_label, base_dir, design, axes, timeseries })
        } else {
            Err(errors)
        }
    }

    fn axis(i: usize, a: &toml::Value, base_text: &str, design: &Design) -> Result<Axis, Vec<SweepError>> {
        let p = |k: &str| format!("axes[{i}].{k}");
        let Some(t) = a.as_table() else { return Err(vec![err(format!("axes[{i}]"), "expected a table")]) };
        let mut errors = Vec::new();
        for k in t.keys() {
            if !["key", "keys", "name", "values", "from", "to", "steps", "scale", "factors"].contains(&k.as_str()) {
                errors.push(err(p(k), "unknown key (expected key(s), name, values, from/to/steps/scale, factors)"));
            }
        }
        let keys: Vec<String> = match (t.get("key"), t.get("keys")) {
            (Some(k), None) => k.as_str().map(|s| vec![s.to_string()]).unwrap_or_default(),
            (None, Some(ks)) => ks
                .as_array()
                .map(|a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect())
                .unwrap_or_default(),
            (Some(_), Some(_)) => {
                errors.push(err(p("keys"), "give `key` or `keys`, not both"));
                vec![]
            }
            (None, None) => vec![],
        };
        if keys.is_empty() {
            errors.push(err(
                p("key"),
                "missing: the model key this axis sets, e.g. key = \"backup_bearings[0].stiffness\"",
            ));
            return Err(errors);
        }
        let name = t.get("name").and_then(|v| v.as_str()).map(String::from).unwrap_or_else(|| keys[0].clone());
        // one form of values per axis: a list, a range or factors, never two (the other would
        // be ignored)
        let forms: Vec<&str> = [
            ("values", t.contains_key("values")),
            ("from/to/steps", ["from", "to", "steps", "scale"].iter().any(|k| t.contains_key(*k))),
            ("factors", t.contains_key("factors")),
        ]
        .into_iter()
        .filter_map(|(f, given)| given.then_some(f))
        .collect();
        if forms.len() > 1 {
            errors.push(err(
                format!("axes[{i}]"),
                format!("give one of {}, not both: the axis would ignore one", forms.join(" and ")),
            ));
            return Err(errors);
        }
        let literal_of = |v: &toml::Value| -> Option<String> {
            match v {
                toml::Value::String(s) => Some(format!("{s:?}")),
                toml::Value::Integer(n) => Some(n.to_string()),
                toml::Value::Float(f) => Some(format!("{f:?}")),
                toml::Value::Boolean(b) => Some(b.to_string()),
                _ => None,
            }
        };
        let values = if let Some(v) = t.get("values") {
            let Some(arr) = v.as_array() else { return Err(vec![err(p("values"), "expected a list of values")]) };
            if arr.is_empty() {
                return Err(vec![err(p("values"), "empty axis: give at least one value")]);
            }
            let lits: Vec<String> = arr.iter().filter_map(literal_of).collect();
            if lits.len() != arr.len() {
                return Err(vec![err(p("values"), "expected strings with units, numbers or booleans")]);
            }
            // the axis' column holds each value's number in the first one's unit: one unit for all
            let units: Vec<Option<String>> = lits.iter().map(|l| number_unit(l.trim_matches('"')).map(|x| x.1)).collect();
            if let Some(Some(first)) = units.first() {
                if let Some((i, Some(other))) = units.iter().enumerate().find(|(_, u)| u.as_ref().is_some_and(|u| u != first)) {
                    return Err(vec![err(
                        p("values"),
                        format!(
                            "value {} is in `{other}`, the first in `{first}`: write every value of a list in one unit (the axis' column is in it)",
                            i + 1
                        ),
                    )]);
                }
            }
            AxisValues::List(lits)
        } else if let Some(f) = t.get("factors") {
            let factors: Vec<f64> = match f {
                toml::Value::Array(a) => {
                    a.iter().filter_map(|v| v.as_float().or(v.as_integer().map(|n| n as f64))).collect()
                }
                _ => return Err(vec![err(p("factors"), "expected a list of multipliers, e.g. [0.5, 1, 2]")]),
            };
            if factors.is_empty() {
                return Err(vec![err(p("factors"), "empty axis: give at least one multiplier")]);
            }
            let mut bases = Vec::with_capacity(keys.len());
            for key in &keys {
                let base = match read_value(base_text, key) {
                    Ok(Some(v)) => v,
                    Ok(None) => {
                        return Err(vec![err(
                            p("factors"),
                            format!(
                                "`{key}` is not set in the base model: multipliers need a base value (use values or from/to)"
                            ),
                        )])
                    }
                    Err(e) => return Err(vec![err(p("key"), e.to_string())]),
                };
                let text = base.as_str().map(String::from).unwrap_or_else(|| base.to_string());
                let Some(b) = number_unit(&text) else {
                    return Err(vec![err(p("factors"), format!("the base value `{text}` of `{key}` is not a number"))]);
                };
                bases.push(b);
            }
            AxisValues::Factors { factors, bases }
        } else if t.contains_key("from") || t.contains_key("to") {
            let end = |k: &str| -> Result<(f64, String), SweepError> {
                let v = t.get(k).ok_or_else(|| err(p(k), "missing: a range needs from and to"))?;
                let text = v.as_str().map(String::from).unwrap_or_else(|| v.to_string());
                number_unit(&text)
                    .ok_or_else(|| err(p(k), format!("`{text}`: expected a number with its unit, e.g. \"1e7 N/m\"")))
            };
            let (from, to) = match (end("from"), end("to")) {
                (Ok(a), Ok(b)) => (a, b),
                (a, b) => return Err([a.err(), b.err()].into_iter().flatten().collect()),
            };
            if from.1 != to.1 {
                return Err(vec![err(p("to"), format!("unit `{}` differs from the unit `{}` of from", to.1, from.1))]);
            }
            let scale = match t.get("scale").and_then(|v| v.as_str()).unwrap_or("linear") {
                "linear" => Scale::Linear,
                "log" => Scale::Log,
                s => return Err(vec![err(p("scale"), format!("`{s}`: expected \"linear\" or \"log\""))]),
            };
            if scale == Scale::Log && (from.0 <= 0.0 || to.0 <= 0.0) {
                return Err(vec![err(p("from"), "a log range needs positive ends")]);
            }
            let steps = match (t.get("steps").and_then(|v| v.as_integer()), design) {
                (Some(n), _) if n as u64 > MAX_RUNS as u64 => {
                    return Err(vec![err(p("steps"), format!("{n}: expected at most {MAX_RUNS} steps"))])
                }
                (Some(n), _) if n >= 1 => n as usize,
                (Some(n), _) => return Err(vec![err(p("steps"), format!("{n}: expected at least 1"))]),
                (None, Design::Grid) => return Err(vec![err(p("steps"), "missing: a grid range needs steps")]),
                (None, _) => 0,
            };
            if steps == 0 && *design == Design::Grid {
                return Err(vec![err(p("steps"), "empty axis")]);
            }
            AxisValues::Range { from: from.0, to: to.0, steps, scale, unit: from.1 }
        } else {
            return Err(vec![err(format!("axes[{i}]"), "empty axis: give values, from/to (a range) or factors")]);
        };
        if errors.is_empty() {
            Ok(Axis { name, keys, values })
        } else {
            Err(errors)
        }
    }
}

impl Axis {
    /// The number of values of a grid axis (without laying them out).
    pub fn len(&self) -> usize {
        match &self.values {
            AxisValues::List(l) => l.len(),
            AxisValues::Range { steps, .. } => *steps,
            AxisValues::Factors { factors, .. } => factors.len(),
        }
    }

    /// Whether the axis has no values (never, once read).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The values of a grid axis, as (override literal, number in the axis unit).
    pub fn grid_values(&self) -> Vec<(String, f64)> {
        match &self.values {
            AxisValues::List(l) => l
                .iter()
                .map(|s| {
                    let n = number_unit(s.trim_matches('"')).map(|x| x.0).unwrap_or(f64::NAN);
                    (s.clone(), n)
                })
                .collect(),
            AxisValues::Range { from, to, steps, scale, unit } => (0..*steps)
                .map(|k| {
                    let u = if *steps == 1 { 0.0 } else { k as f64 / (*steps - 1) as f64 };
                    let v = self.at(u, *from, *to, *scale);
                    (literal(v, unit), v)
                })
                .collect(),
            AxisValues::Factors { factors, bases } => {
                factors.iter().map(|f| (literal(f * bases[0].0, &bases[0].1), *f)).collect()
            }
        }
    }

    /// The value at fraction `u` ∈ [0, 1] of a range.
    pub(super) fn at(&self, u: f64, from: f64, to: f64, scale: Scale) -> f64 {
        // the ends exactly as written (exp(ln x) is not always x)
        if u <= 0.0 {
            return from;
        }
        if u >= 1.0 {
            return to;
        }
        match scale {
            Scale::Linear => from + u * (to - from),
            Scale::Log => from * (to / from).powf(u),
        }
    }

    /// The values to check against the model before running: every listed one, the ends of a
    /// range.
    fn check_values(&self) -> Vec<(String, f64)> {
        match &self.values {
            AxisValues::Range { from, to, unit, .. } => vec![(literal(*from, unit), *from), (literal(*to, unit), *to)],
            _ => self.grid_values(),
        }
    }

    /// The `KEY=VALUE` overrides of one value of this axis, (literal, number) as
    /// [`Axis::grid_values`] gives it: every key set to the literal, or for a factors axis each
    /// key to the multiplier times its own base value (two unbalance planes of 163 and 128 g·mm
    /// scale to 2·163 and 2·128).
    pub fn sets(&self, value: &(String, f64)) -> Vec<String> {
        match &self.values {
            AxisValues::Factors { bases, .. } => self
                .keys
                .iter()
                .zip(bases)
                .map(|(k, (b, unit))| format!("{k}={}", literal(value.1 * b, unit)))
                .collect(),
            _ => self.keys.iter().map(|k| format!("{k}={}", value.0)).collect(),
        }
    }
}
