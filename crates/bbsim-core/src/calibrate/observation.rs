//! One observation of a calibration file: a simulated measurement procedure, its target and
//! tolerance (SI), read from an `[[observations]]` table.

use super::coast_down::CoastDown;
use super::levitated::{Balance, LevitatedRun, OrbitFigure, UnbalanceFigure};
use super::record::RecordComparison;
use super::spec::{err, CalibrationError};
use crate::units::{parse_quantity, Dim};

/// What is simulated and which figure of it is compared with the target.
#[derive(Debug, Clone, PartialEq)]
pub enum ObservationKind {
    /// The forward 1× orbit radius at a station, levitated at one speed, m.
    LevitatedOrbit { station: String, run: LevitatedRun, figure: OrbitFigure },
    /// The thesis' unbalance identification (4.3)/(4.4) on levitated runs at several speeds.
    Unbalance { runs: Vec<LevitatedRun>, balance: Balance, figure: UnbalanceFigure },
    /// The sleeved coast-down (§4.6): the bearings' torque on the rotor at a speed, N·m.
    CoastDown(CoastDown),
    /// A drop and one of its summary figures (a sweep's results column, e.g. `bb1_vval`).
    Drop { figure: String },
    /// A measured record against a simulated channel: the RMS difference.
    Record(RecordComparison),
}

impl ObservationKind {
    /// The kind's name in the file.
    pub fn key(&self) -> &'static str {
        match self {
            ObservationKind::LevitatedOrbit { .. } => "levitated_orbit",
            ObservationKind::Unbalance { .. } => "unbalance",
            ObservationKind::CoastDown(_) => "coast_down",
            ObservationKind::Drop { .. } => "drop",
            ObservationKind::Record(_) => "record",
        }
    }
}

/// An observation: its procedure, target and tolerance (SI), and the unit its target was
/// written in (for the report).
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    pub name: String,
    pub kind: ObservationKind,
    /// Target, SI.
    pub target: f64,
    /// Tolerance (one σ of the residual), SI, > 0.
    pub tolerance: f64,
    /// The unit the target is written in (`"um"`), empty for a bare number.
    pub unit: String,
    /// SI per one `unit`.
    pub unit_factor: f64,
}

/// A quantity of `dim` at `t[k]`: (SI value, unit text, SI per unit).
pub(super) fn quantity(t: &toml::Table, k: &str, dim: Dim, path: &str) -> Result<(f64, String, f64), CalibrationError> {
    let p = format!("{path}.{k}");
    let v =
        t.get(k).ok_or_else(|| err(&p, format!("missing: expected {}, e.g. \"{}\"", dim.describe(), dim.example())))?;
    let text = match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Integer(n) => n.to_string(),
        toml::Value::Float(f) => format!("{f:?}"),
        other => return Err(err(&p, format!("`{other}`: expected {}, e.g. \"{}\"", dim.describe(), dim.example()))),
    };
    let si = parse_quantity(&text, dim)
        .map_err(|e| err(&p, format!("`{text}`: {e} (expected {}, e.g. \"{}\")", dim.describe(), dim.example())))?;
    let (number, unit) = crate::sweep::number_unit(&text).unwrap_or((si, String::new()));
    let factor = if number != 0.0 && (si / number).is_finite() {
        si / number
    } else {
        parse_quantity(&format!("1 {unit}"), dim).unwrap_or(1.0)
    };
    Ok((si, unit, factor))
}

/// An optional quantity with a default (SI).
pub(super) fn quantity_or(
    t: &toml::Table,
    k: &str,
    dim: Dim,
    path: &str,
    default: f64,
) -> Result<f64, CalibrationError> {
    if t.contains_key(k) {
        quantity(t, k, dim, path).map(|q| q.0)
    } else {
        Ok(default)
    }
}

pub(super) fn string(t: &toml::Table, k: &str, path: &str, what: &str) -> Result<String, CalibrationError> {
    match t.get(k) {
        Some(toml::Value::String(s)) if !s.trim().is_empty() => Ok(s.trim().to_string()),
        Some(v) => Err(err(format!("{path}.{k}"), format!("`{v}`: expected {what}"))),
        None => Err(err(format!("{path}.{k}"), format!("missing: expected {what}"))),
    }
}

/// The keys every observation may have, besides its kind's.
const COMMON: [&str; 5] = ["name", "kind", "target", "tolerance", "comment"];

impl Observation {
    /// Reads `[[observations]]` table `i`.
    pub(super) fn parse(i: usize, v: &toml::Value) -> Result<Observation, CalibrationError> {
        let path = format!("observations[{i}]");
        let t = v.as_table().ok_or_else(|| err(&path, "expected a table"))?;
        let kind =
            string(t, "kind", &path, "\"levitated_orbit\", \"unbalance\", \"coast_down\", \"drop\" or \"record\"")?;
        let name = match t.get("name") {
            None => format!("{kind} {i}"),
            Some(_) => string(t, "name", &path, "a name")?,
        };
        let path = format!("{path} ({name})");
        let own: &[&str] = match kind.as_str() {
            "levitated_orbit" => &["station", "speed", "settle", "duration", "figure"],
            "unbalance" => &[
                "speeds",
                "settle",
                "duration",
                "figure",
                "plane",
                "balance",
                "amb_stiffness",
                "amb_damping",
                "amb_constants",
            ],
            "coast_down" => &["speed", "sleeve_clearance", "hold", "window", "rigid"],
            "drop" => &["figure"],
            "record" => &["file", "column", "channel", "from", "to"],
            k => {
                return Err(err(
                    format!("{path}.kind"),
                    format!(
                        "`{k}`: expected \"levitated_orbit\", \"unbalance\", \"coast_down\", \"drop\" or \"record\""
                    ),
                ))
            }
        };
        for k in t.keys() {
            if !COMMON.contains(&k.as_str()) && !own.contains(&k.as_str()) {
                return Err(err(
                    format!("{path}.{k}"),
                    format!("unknown key for kind `{kind}` (expected {}, {})", COMMON.join(", "), own.join(", ")),
                ));
            }
        }
        let (kind, dim) = match kind.as_str() {
            "levitated_orbit" => {
                let station = string(t, "station", &path, "a station name, e.g. \"bb1\"")?;
                (
                    ObservationKind::LevitatedOrbit {
                        station,
                        run: LevitatedRun::parse(t, &path, None)?,
                        figure: OrbitFigure::parse(t, &path)?,
                    },
                    Dim::LENGTH,
                )
            }
            "unbalance" => {
                let speeds = match t.get("speeds") {
                    Some(toml::Value::Array(a)) if a.len() >= 3 => a,
                    Some(toml::Value::Array(a)) => {
                        return Err(err(format!("{path}.speeds"), format!("{} speeds: expected at least 3", a.len())))
                    }
                    _ => {
                        return Err(err(
                            format!("{path}.speeds"),
                            "missing: expected a list of speeds, e.g. [\"1000 rpm\", \"2000 rpm\", \"3000 rpm\"]",
                        ))
                    }
                };
                let mut runs = Vec::new();
                for (j, s) in speeds.iter().enumerate() {
                    runs.push(LevitatedRun::parse(t, &path, Some((j, s)))?);
                }
                let balance = Balance::parse(t, &path)?;
                let figure = UnbalanceFigure::parse(t, &path)?;
                let dim = match figure {
                    UnbalanceFigure::Magnitude { .. } => Dim::MASS_LENGTH,
                    UnbalanceFigure::PhaseDifference => Dim::ANGLE,
                };
                (ObservationKind::Unbalance { runs, balance, figure }, dim)
            }
            "coast_down" => (ObservationKind::CoastDown(CoastDown::parse(t, &path)?), Dim::TORQUE),
            "drop" => {
                let figure = string(t, "figure", &path, "a summary figure, e.g. \"bb1_vval\"")?;
                (ObservationKind::Drop { figure }, Dim::NONE)
            }
            _ => {
                let r = RecordComparison::parse(t, &path)?;
                (ObservationKind::Record(r), Dim::NONE)
            }
        };
        // a record's channel may be of any dimension: its target and tolerance are SI numbers
        let read = |k: &str| -> Result<(f64, String, f64), CalibrationError> {
            match (&kind, t.get(k)) {
                (ObservationKind::Drop { .. } | ObservationKind::Record(_), Some(toml::Value::String(s))) => {
                    let p = format!("{path}.{k}");
                    Err(err(p, format!("`{s}`: expected a number in the figure's own unit (as its name says: _m, _n, _rpm, or none)")))
                }
                (ObservationKind::Record(_), None) if k == "target" => Ok((0.0, String::new(), 1.0)),
                _ => quantity(t, k, dim, &path),
            }
        };
        let (target, unit, unit_factor) = read("target")?;
        let (tolerance, _, _) = read("tolerance")?;
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(err(format!("{path}.tolerance"), format!("{tolerance}: expected a positive tolerance")));
        }
        Ok(Observation { name, kind, target, tolerance, unit, unit_factor })
    }

    /// `v` (SI) in the target's unit.
    pub fn display(&self, v: f64) -> f64 {
        v / self.unit_factor
    }
}
