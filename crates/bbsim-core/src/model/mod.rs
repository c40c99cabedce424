//! The machine description: rotor, stations, environment. Later modules attach AMBs, backup
//! bearings and events to the named stations.

pub mod amb;
pub mod backup_bearing;
pub mod drag;
pub mod event;
pub mod rotor;
mod station;
pub mod unbalance;

pub use event::{Event, Failure, Method, Solver};
pub use station::Station;
pub use unbalance::Unbalance;

use rotor::Rotor;

/// Direction of spin about +z (DESIGN.md §2: positive Ω is counter-clockwise looking along −z).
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
    /// Radial AMBs.
    pub ambs: Vec<PlacedAmbModel>,
    /// Backup bearings, each at a node.
    pub backup_bearings: Vec<(usize, backup_bearing::BackupBearing)>,
    /// Drag on the rotor spin (braking torque, windage).
    pub rotor_drag: drag::RotorDrag,
    /// The delevitation event.
    pub event: Event,
    /// Numerical settings of a run.
    pub solver: Solver,
}

impl Model {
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

    /// The station with this name.
    pub fn station(&self, name: &str) -> Option<&Station> {
        self.stations.iter().find(|s| s.name == name)
    }
}
