//! Levitated runs (the AMBs never fail, the motor holds the speed) and the figures chapter 4
//! measured on them: a station's forward 1× orbit, and the unbalance of (4.3)/(4.4) from the
//! AMB sensors' orbits at several speeds.

use faer::c64;

use super::observation::{quantity, quantity_or, string};
use super::spec::{err, CalibrationError};
use crate::identify::unbalance::{fit_unbalance, synchronous_orbit, ForceBalance, ModelPlane, SpeedPoint, SyncOrbit};
use crate::model::amb::AmbModel;
use crate::model::event::Failure;
use crate::model::Model;
use crate::simulation::Simulation;
use crate::units::Dim;

/// One levitated run: held at `speed` (rad/s, magnitude) for `settle + duration` s; the
/// figures use the samples after `settle`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LevitatedRun {
    pub speed: f64,
    pub settle: f64,
    pub duration: f64,
}

/// Default settling time before the measuring window, s.
pub const SETTLE: f64 = 0.3;
/// Default measuring window, s.
pub const DURATION: f64 = 0.3;

impl LevitatedRun {
    /// The run's identity (the same run for every observation that asks for it).
    pub fn key(&self) -> [u64; 3] {
        [self.speed.to_bits(), self.settle.to_bits(), self.duration.to_bits()]
    }

    /// `speed` (or speed `j` of `speeds`), `settle`, `duration` of table `t`.
    pub(super) fn parse(
        t: &toml::Table,
        path: &str,
        speed: Option<(usize, &toml::Value)>,
    ) -> Result<Self, CalibrationError> {
        let speed = match speed {
            None => quantity(t, "speed", Dim::ANGULAR_SPEED, path)?.0,
            Some((j, v)) => {
                let one: toml::Table = [("speed".to_string(), v.clone())].into_iter().collect();
                quantity(&one, "speed", Dim::ANGULAR_SPEED, &format!("{path}.speeds[{j}]"))
                    .map_err(|mut e| {
                        e.path = format!("{path}.speeds[{j}]");
                        e
                    })?
                    .0
            }
        };
        if speed.is_nan() || speed <= 0.0 {
            return Err(err(format!("{path}.speed"), format!("{speed} rad/s: expected a positive speed")));
        }
        let settle = quantity_or(t, "settle", Dim::TIME, path, SETTLE)?;
        let duration = quantity_or(t, "duration", Dim::TIME, path, DURATION)?;
        if settle.is_nan() || settle < 0.0 || duration.is_nan() || duration <= 0.0 || settle + duration > 60.0 {
            return Err(err(
                format!("{path}.duration"),
                format!("settle {settle} s, duration {duration} s: expected settle ≥ 0, duration > 0, together at most 60 s"),
            ));
        }
        // at least 3 whole revolutions in the window (the 1× fit's minimum), with margin
        if speed * duration < 4.0 * std::f64::consts::TAU {
            return Err(err(
                format!("{path}.duration"),
                format!(
                    "{duration} s at {speed:.1} rad/s is {:.1} revolutions: expected at least 4",
                    speed * duration / std::f64::consts::TAU
                ),
            ));
        }
        Ok(LevitatedRun { speed, settle, duration })
    }

    /// The model of this run: never failing, at the speed, ending after the window.
    pub fn model(&self, base: &Model) -> Model {
        let mut m = base.clone();
        m.event.failure = Failure::Never;
        m.event.drop_speed = self.speed;
        m.event.end_time = self.settle + self.duration;
        m
    }

    /// Simulates the run: the channels' samples after the settle.
    pub fn simulate(&self, base: &Model) -> Result<LevitatedRecord, String> {
        let model = self.model(base);
        let mut sim = Simulation::new(&model).map_err(|e| e.to_string())?;
        let names = sim.channels();
        let mut cols = vec![Vec::new(); names.len()];
        let settle = self.settle;
        sim.run(
            |row| {
                if row[0] >= settle - 1e-12 {
                    for (c, v) in cols.iter_mut().zip(row) {
                        c.push(*v);
                    }
                }
            },
            |_, _| {},
        )
        .map_err(|e| format!("levitated at {:.1} rad/s: {e}", self.speed))?;
        Ok(LevitatedRecord { speed: self.speed, spin_sign: model.spin_direction.sign(), names, cols })
    }
}

/// The samples of a levitated run after its settle.
#[derive(Debug, Clone)]
pub struct LevitatedRecord {
    pub speed: f64,
    pub spin_sign: f64,
    pub names: Vec<String>,
    /// One column per channel (the first is t).
    pub cols: Vec<Vec<f64>>,
}

impl LevitatedRecord {
    fn column(&self, name: &str) -> Option<&[f64]> {
        self.names.iter().position(|n| n == name).map(|i| self.cols[i].as_slice())
    }

    /// The (x, y) channels of `station`: a backup bearing's or a station's `NAME_x_m`, or an
    /// AMB's sensor `NAME_sensor_x_m`.
    pub fn xy_channels(names: &[String], station: &str) -> Option<(String, String)> {
        [("_x_m", "_y_m"), ("_sensor_x_m", "_sensor_y_m")].iter().find_map(|(x, y)| {
            let (x, y) = (format!("{station}{x}"), format!("{station}{y}"));
            (names.contains(&x) && names.contains(&y)).then_some((x, y))
        })
    }

    /// The largest radius √(x² + y²) of `station` over the window, m: how close the orbit
    /// comes to a clearance (an elliptic orbit reaches further than its forward 1× radius).
    pub fn max_radius(&self, station: &str) -> Result<f64, String> {
        let (cx, cy) = Self::xy_channels(&self.names, station)
            .ok_or_else(|| format!("no x, y channels of `{station}` (a backup bearing or an AMB)"))?;
        let (x, y) = (self.column(&cx).unwrap_or(&[]), self.column(&cy).unwrap_or(&[]));
        let r = x.iter().zip(y).map(|(x, y)| x.hypot(*y)).fold(f64::NEG_INFINITY, f64::max);
        if r.is_finite() {
            Ok(r)
        } else {
            Err(format!("no samples of `{station}` in the window"))
        }
    }

    /// The 1× orbit of `station`, locked to θ = s·Ω·t.
    pub fn orbit(&self, station: &str) -> Result<SyncOrbit, String> {
        let (cx, cy) = Self::xy_channels(&self.names, station)
            .ok_or_else(|| format!("no x, y channels of `{station}` (a backup bearing or an AMB)"))?;
        let (t, x, y) = (&self.cols[0], self.column(&cx).unwrap_or(&[]), self.column(&cy).unwrap_or(&[]));
        let theta: Vec<f64> = t.iter().map(|t| self.spin_sign * self.speed * t).collect();
        synchronous_orbit(station, t, x, y, &theta, &vec![true; t.len()]).map_err(|e| e.to_string())
    }
}

/// Which figure of a levitated orbit is observed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitFigure {
    /// The forward 1× radius |A| (`figure = "forward"`, the default).
    Forward,
    /// The largest radius over the window (`figure = "max_radius"`): whether the orbit reaches
    /// a clearance.
    MaxRadius,
}

impl OrbitFigure {
    pub(super) fn parse(t: &toml::Table, path: &str) -> Result<Self, CalibrationError> {
        match t.get("figure").map(|v| v.as_str()) {
            None | Some(Some("forward")) => Ok(OrbitFigure::Forward),
            Some(Some("max_radius")) => Ok(OrbitFigure::MaxRadius),
            Some(f) => Err(err(
                format!("{path}.figure"),
                format!("{}: expected \"forward\" (the 1× radius) or \"max_radius\"", f.unwrap_or("not a string")),
            )),
        }
    }
}

/// The force balance of an unbalance observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Balance {
    /// The thesis' (4.3) with the AMB constants as the experimenter knew them (every AMB).
    AmbForce { stiffness: f64, damping: f64 },
    /// The thesis' (4.3) with each AMB's own equivalent constants in the model evaluated (a
    /// controller AMB's k_eff = ki·kp − ks and c = ki·kd, a linear AMB's k and c): the
    /// experimenter who knows the AMBs as the model has them (`amb_constants = "model"`).
    AmbForceOwn,
    /// The model's own levitated receptance.
    Model,
}

impl Balance {
    pub(super) fn parse(t: &toml::Table, path: &str) -> Result<Self, CalibrationError> {
        match t.get("balance").and_then(|v| v.as_str()) {
            Some("model") => {
                if t.contains_key("amb_stiffness") || t.contains_key("amb_damping") {
                    return Err(err(format!("{path}.amb_stiffness"), "the model balance uses the model's AMBs: give amb_stiffness/amb_damping only with balance = \"amb_force\""));
                }
                Ok(Balance::Model)
            }
            None | Some("amb_force") if t.get("amb_constants").and_then(|v| v.as_str()) == Some("model") => {
                if t.contains_key("amb_stiffness") || t.contains_key("amb_damping") {
                    return Err(err(
                        format!("{path}.amb_constants"),
                        "amb_constants = \"model\" takes each AMB's own constants: give it or amb_stiffness/amb_damping, not both",
                    ));
                }
                Ok(Balance::AmbForceOwn)
            }
            None | Some("amb_force") => Ok(Balance::AmbForce {
                stiffness: quantity(t, "amb_stiffness", Dim::STIFFNESS, path)?.0,
                damping: quantity(t, "amb_damping", Dim::DAMPING, path)?.0,
            }),
            Some(b) => {
                Err(err(format!("{path}.balance"), format!("`{b}`: expected \"amb_force\" (the default) or \"model\"")))
            }
        }
    }
}

/// Which figure of the unbalance fit is observed.
#[derive(Debug, Clone, PartialEq)]
pub enum UnbalanceFigure {
    /// m·e of the plane of the AMB named, kg·m.
    Magnitude { plane: String },
    /// φ₂ − φ₁ at the lowest speed (the second AMB's plane minus the first's), rad in (−π, π].
    PhaseDifference,
}

impl UnbalanceFigure {
    pub(super) fn parse(t: &toml::Table, path: &str) -> Result<Self, CalibrationError> {
        match t.get("figure").and_then(|v| v.as_str()) {
            Some("magnitude") => {
                Ok(UnbalanceFigure::Magnitude { plane: string(t, "plane", path, "an AMB name, e.g. \"amb1\"")? })
            }
            Some("phase_difference") => {
                if t.contains_key("plane") {
                    return Err(err(
                        format!("{path}.plane"),
                        "the phase difference is of the second AMB's plane minus the first's: no plane",
                    ));
                }
                Ok(UnbalanceFigure::PhaseDifference)
            }
            Some(f) => {
                Err(err(format!("{path}.figure"), format!("`{f}`: expected \"magnitude\" or \"phase_difference\"")))
            }
            None => Err(err(format!("{path}.figure"), "missing: expected \"magnitude\" or \"phase_difference\"")),
        }
    }

    /// Checks the figure against the model: the plane is an AMB, two AMBs for a difference.
    pub(super) fn check(&self, model: &Model) -> Result<(), String> {
        match self {
            UnbalanceFigure::Magnitude { plane } => {
                if model.ambs.iter().any(|a| &a.name == plane) {
                    Ok(())
                } else {
                    let names: Vec<&str> = model.ambs.iter().map(|a| a.name.as_str()).collect();
                    Err(format!("plane `{plane}` is not an AMB of the model (AMBs: {})", names.join(", ")))
                }
            }
            UnbalanceFigure::PhaseDifference if model.ambs.len() >= 2 => Ok(()),
            UnbalanceFigure::PhaseDifference => {
                Err(format!("a phase difference needs two AMBs; the model has {}", model.ambs.len()))
            }
        }
    }
}

/// The unbalance figure from the levitated records (one per speed) of `model`: each AMB's
/// sensor 1× orbit, [`fit_unbalance`] in the balance.
pub fn unbalance_figure(
    model: &Model,
    records: &[&LevitatedRecord],
    balance: Balance,
    figure: &UnbalanceFigure,
) -> Result<f64, String> {
    let points: Vec<SpeedPoint> = records
        .iter()
        .map(|r| {
            let orbits: Vec<SyncOrbit> = model.ambs.iter().map(|a| r.orbit(&a.name)).collect::<Result<_, _>>()?;
            Ok(SpeedPoint {
                label: format!("{:.1} rad/s", r.speed),
                speed: orbits.first().map_or(r.spin_sign * r.speed, |o| o.speed),
                orbits: orbits.iter().map(|o| o.forward).collect::<Vec<c64>>(),
                orbit_std: orbits.iter().map(|o| o.forward_std).collect(),
            })
        })
        .collect::<Result<_, String>>()?;
    let balance = match balance {
        Balance::AmbForce { stiffness, damping } => {
            ForceBalance::AmbForce(model.ambs.iter().map(|_| AmbModel::Linear { stiffness, damping }).collect())
        }
        Balance::AmbForceOwn => ForceBalance::AmbForce(
            model
                .ambs
                .iter()
                .map(|a| match &a.model {
                    AmbModel::Controller(p) => {
                        AmbModel::Linear { stiffness: p.effective_stiffness(), damping: p.effective_damping() }
                    }
                    linear => linear.clone(),
                })
                .collect(),
        ),
        Balance::Model => ForceBalance::Model {
            model,
            planes: model
                .ambs
                .iter()
                .map(|a| ModelPlane {
                    unbalance_node: a.actuator,
                    // the `ambN_sensor_*` channels read at the sensor for a controller AMB, at
                    // the actuator for a linear one
                    sensor_node: if matches!(a.model, AmbModel::Linear { .. }) { a.actuator } else { a.sensor },
                })
                .collect(),
        },
    };
    let fit = fit_unbalance(&points, &balance).map_err(|e| e.to_string())?;
    let v = match figure {
        UnbalanceFigure::Magnitude { plane } => {
            let j = model.ambs.iter().position(|a| &a.name == plane).ok_or_else(|| format!("no AMB `{plane}`"))?;
            fit.planes[j].magnitude
        }
        UnbalanceFigure::PhaseDifference => {
            let tau = std::f64::consts::TAU;
            let d = fit.planes[1].phase - fit.planes[0].phase;
            let r = d - tau * (d / tau).round();
            if r <= -std::f64::consts::PI {
                r + tau
            } else {
                r
            }
        }
    };
    if v.is_finite() {
        Ok(v)
    } else {
        Err("the unbalance fit gave no finite figure".into())
    }
}
