//! The machine description: rotor, stations, environment. Later modules attach AMBs, backup
//! bearings and events to the named stations.

pub mod event;
pub mod rotor;
mod station;
pub mod unbalance;

pub use event::{Event, Failure, Solver};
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
    /// The delevitation event.
    pub event: Event,
    /// Numerical settings of a run.
    pub solver: Solver,
}

impl Model {
    /// The station with this name.
    pub fn station(&self, name: &str) -> Option<&Station> {
        self.stations.iter().find(|s| s.name == name)
    }
}
