//! The machine description: rotor, stations, environment. Later modules attach AMBs, backup
//! bearings and events to the named stations.

pub mod amb;
pub mod backup_bearing;
pub mod drag;
pub mod drive;
pub mod event;
pub mod load;
pub mod rotor;
pub mod runout;
mod station;
pub mod unbalance;

pub use drive::{Drive, SpeedProfile};
pub use event::{Event, Failure, Method, MetricsSpan, Solver};
pub use station::Station;
pub use unbalance::Unbalance;

use crate::warning::{codes, Warning};
use rotor::Rotor;

/// Direction of spin about +z (docs/conventions.md#spin: positive Ω is counter-clockwise looking
/// along −z).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpinDirection {
    /// Counter-clockwise, Ω > 0.
    #[default]
    Ccw,
    /// Clockwise (the thesis rig, section 5.2.1.3), Ω < 0.
    Cw,
}

impl SpinDirection {
    /// +1 for counter-clockwise, −1 for clockwise.
    pub fn sign(self) -> f64 {
        match self {
            SpinDirection::Ccw => 1.0,
            SpinDirection::Cw => -1.0,
        }
    }
}

/// A radial AMB of the model: actuator and sensor nodes and its model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedAmbModel {
    /// Name (e.g. `amb1`).
    pub name: String,
    /// Node of the actuator (where the force acts).
    pub actuator: usize,
    /// Node of the position sensor (non-collocated, Figure 15).
    pub sensor: usize,
    /// Linear or controller model.
    pub model: amb::AmbModel,
}

impl Model {
    /// A component of gravity: ±10⁴ m/s² (a thousand g: a shock test's most); typically up to
    /// 100 m/s² (a ship's or a vehicle's machine under load).
    pub const GRAVITY: crate::plausible::Plausible = crate::plausible::Plausible {
        what: "a gravity component",
        unit: ("m/s^2", 1.0),
        min: -1e4,
        max: 1e4,
        typical: (-100.0, 100.0),
    };
}

/// A validated model, in SI units.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Model {
    /// Model name (file `name`, default the file stem).
    pub name: String,
    /// Free text.
    pub description: String,
    /// The rotor.
    pub rotor: Rotor,
    /// Spin direction. Default counter-clockwise.
    pub spin_direction: SpinDirection,
    /// Gravity vector (x, y, z), m/s². Default (0, −9.81, 0): horizontal machine, y up.
    pub gravity: [f64; 3],
    /// Named stations (nodes that components attach to).
    pub stations: Vec<Station>,
    /// Unbalance planes.
    pub unbalance: Vec<Unbalance>,
    /// External loads, static or harmonic (`[[loads]]`).
    pub loads: Vec<load::ExternalLoad>,
    /// Radial AMBs.
    pub ambs: Vec<PlacedAmbModel>,
    /// Backup bearings, each at a node.
    pub backup_bearings: Vec<(usize, backup_bearing::BackupBearing)>,
    /// Sensor run-out and surface non-circularity profiles (`[[runout]]`).
    pub runout: Vec<runout::Runout>,
    /// Drag on the rotor spin (braking torque, windage).
    pub rotor_drag: drag::RotorDrag,
    /// The delevitation event.
    pub event: Event,
    /// Numerical settings of a run.
    pub solver: Solver,
    /// What the model file reader found possible but doubtful (values near the edge of
    /// their plausible range), and [`Model::physics_warnings`].
    pub warnings: Vec<crate::warning::Warning>,
    /// What sets the rotor speed (`[drive]`). Default: held until the AMBs fail.
    pub drive: Drive,
    /// Which part of the record the severity figures cover (`[metrics]`).
    pub metrics: MetricsSpan,
    /// The campaign of repeated drops (`[campaign]`, [`crate::campaign`]), if any.
    pub campaign: Option<crate::campaign::CampaignParams>,
}

/// How the rotor mass of a bearing's RDQ (5.4) was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassShare {
    /// One backup bearing: the whole rotor.
    Total,
    /// Two backup bearings: the static share of each by the lever rule about the centre of
    /// mass (clamped to 0 … total when the centre of mass lies outside the bearings).
    LeverRule,
    /// Three or more: the rotor mass over the number of bearings.
    Equal,
}

impl MassShare {
    pub fn describe(self) -> &'static str {
        match self {
            MassShare::Total => "total rotor mass (one backup bearing)",
            MassShare::LeverRule => "static share of the rotor mass (lever rule about the centre of mass)",
            MassShare::Equal => "rotor mass over the number of backup bearings",
        }
    }
}

/// A backup bearing's race drag against the friction torque its static load lets the contact
/// transmit (`bbsim check`; docs/physics.md#race).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RaceDragCheck {
    /// Index into [`Model::backup_bearings`].
    pub bearing: usize,
    /// Static load F on the bearing: its share of the rotor weight under the radial gravity, N.
    pub static_load_n: f64,
    /// Race speed when it rolls with the rotor at the drop speed, |Ω|·R_journal/R_race, rad/s.
    pub race_speed_rad_s: f64,
    /// Race drag magnitude at that speed under F, N·m.
    pub drag_torque_n_m: f64,
    /// The most friction torque the contact gives the race under F: μ·F·R_race, N·m.
    pub friction_torque_n_m: f64,
}

impl RaceDragCheck {
    /// The drag exceeds what the static load's friction can give the race: the race cannot
    /// reach the rotor's speed under gravity alone, and the endless slip drives whirl.
    /// Only under a static load (a vertical machine has none: no check).
    pub fn drag_exceeds_friction(&self) -> bool {
        self.static_load_n > 0.0 && self.drag_torque_n_m > self.friction_torque_n_m
    }
}

impl Model {
    /// For each backup bearing with a free race, its drag at the drop speed beside μ·F·R_race
    /// with F its static load (the race is locked: no entry).
    pub fn race_drag_checks(&self) -> Vec<RaceDragCheck> {
        let (shares, _) = self.bearing_mass_shares();
        let g_radial = self.gravity[0].hypot(self.gravity[1]);
        self.backup_bearings
            .iter()
            .enumerate()
            .filter(|(_, (_, b))| !b.race_locked())
            .map(|(i, (_, b))| {
                let f = shares[i] * g_radial;
                let w = self.event.drop_speed.abs() * b.contact.journal_radius / b.contact.race_radius;
                RaceDragCheck {
                    bearing: i,
                    static_load_n: f,
                    race_speed_rad_s: w,
                    drag_torque_n_m: b.race_drag_torque(w, f).torque.abs(),
                    friction_torque_n_m: b.contact.friction * f * b.contact.race_radius,
                }
            })
            .collect()
    }

    /// What is physically doubtful in the model before any run: a drop speed above a backup
    /// bearing's rated speed, and a race drag above the friction torque its static load lets
    /// the contact transmit (the rotor cannot spin the race up).
    pub fn physics_warnings(&self) -> Vec<Warning> {
        let mut w = Vec::new();
        let rpm = |v: f64| crate::units::short(v / crate::units::RPM);
        for (i, (_, b)) in self.backup_bearings.iter().enumerate() {
            if self.event.drop_speed.abs() > b.rated_speed {
                w.push(Warning::at(
                    codes::ABOVE_RATED_SPEED,
                    "event.drop_speed",
                    format!(
                        "the drop speed {} rpm is above the rated speed {} rpm of backup bearing {} \
                         (backup_bearings[{i}].rated_speed): its races would spin faster than rated",
                        rpm(self.event.drop_speed.abs()),
                        rpm(b.rated_speed),
                        b.name
                    ),
                ));
            }
        }
        for c in self.race_drag_checks() {
            if c.drag_exceeds_friction() {
                let b = &self.backup_bearings[c.bearing].1;
                w.push(Warning::at(
                    codes::RACE_DRAG_EXCEEDS_FRICTION,
                    format!("backup_bearings[{}].race_drag", c.bearing),
                    format!(
                        "the race drag of {} at the drop speed, {:.3} N·m, is larger than the {:.3} N·m friction \
                         torque that the static load lets the contact give the race (μ·F·R = {} × {:.1} N × {:.2} mm). \
                         The race cannot reach the rotor's speed under gravity, and the endless slip drives whirl. A \
                         drag curve measured on the whole rotor (such as the thesis' 4.8) is not a per-race law: give \
                         this race its share, or use the Palmgren law (race_drag = {{ palmgren = {{ … }} }}).",
                        b.name,
                        c.drag_torque_n_m,
                        c.friction_torque_n_m,
                        b.contact.friction,
                        c.static_load_n,
                        b.contact.race_radius * 1e3
                    ),
                ));
            }
        }
        w
    }

    /// The rotor mass each backup bearing carries, kg, for the centripetal force of RDQ (5.4),
    /// and how it was chosen (docs/severity.md#rotor-mass: the output says which mass).
    pub fn bearing_mass_shares(&self) -> (Vec<f64>, MassShare) {
        let m = self.rotor.total_mass();
        let nb = self.backup_bearings.len();
        match nb {
            0 => (vec![], MassShare::Total),
            1 => (vec![m], MassShare::Total),
            2 => {
                let z = self.rotor.node_positions();
                let (z1, z2) = (z[self.backup_bearings[0].0], z[self.backup_bearings[1].0]);
                let zc = self.rotor.centre_of_mass();
                if (z2 - z1).abs() < 1e-12 {
                    return (vec![0.5 * m; 2], MassShare::LeverRule);
                }
                let share1 = (m * (z2 - zc) / (z2 - z1)).clamp(0.0, m);
                (vec![share1, m - share1], MassShare::LeverRule)
            }
            _ => (vec![m / nb as f64; nb], MassShare::Equal),
        }
    }

    /// The rotor with the AMBs added as linear supports (their linear model, or the
    /// proportional–derivative equivalent k = ki·kp − ks, c = ki·kd of the controller model),
    /// for the linear analyses of the levitated machine.
    pub fn levitated_rotor(&self) -> rotor::Rotor {
        let mut r = self.rotor.clone();
        for a in &self.ambs {
            let (k, c) = match &a.model {
                amb::AmbModel::Linear { stiffness, damping } => (*stiffness, *damping),
                amb::AmbModel::Controller(p) => (p.effective_stiffness(), p.effective_damping()),
            };
            r.supports.push(rotor::LinearSupport::constant(
                a.name.clone(),
                a.actuator,
                [k, 0.0, 0.0, k],
                [c, 0.0, 0.0, c],
            ));
        }
        r
    }

    /// Rotor speed at t = 0, rad/s (magnitude): the drive's profile at 0, or `event.drop_speed`.
    pub fn initial_speed(&self) -> f64 {
        self.drive.profile().map_or(self.event.drop_speed, |p| p.speed(0.0))
    }

    /// The largest speed the drive prescribes (or `event.drop_speed`), rad/s: the scale of Ω's
    /// tolerance.
    pub fn speed_scale(&self) -> f64 {
        self.drive.profile().map_or(self.event.drop_speed, |p| p.speeds.iter().fold(0.0, |a: f64, w| a.max(*w)))
    }

    /// The station with this name.
    pub fn station(&self, name: &str) -> Option<&Station> {
        self.stations.iter().find(|s| s.name == name)
    }
}
