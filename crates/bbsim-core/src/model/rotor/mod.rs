//! The rotor: shaft elements in a chain, disks, point masses, linear supports and shaft damping
//! (thesis 3.6), and its assembly into global matrices.

mod assembly;
mod disk;
mod material;
mod point_mass;
mod shaft_element;
mod support;

pub use assembly::{RotorMatrices, DOF_PER_NODE};
pub use disk::Disk;
pub use material::Material;
pub use point_mass::PointMass;
pub use shaft_element::{ElementMatrices, ShaftElement, ShearCoefficient};
pub use support::{Attachment, Extrapolation, Interpolation, LinearSupport, SupportTables};

/// Flexible (finite elements) or rigid rotor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RotorKind {
    /// Timoshenko finite elements, 4 DOF per node.
    #[default]
    Flexible,
    /// The same mass and inertia reduced to rigid-body motion (4 DOF: x, y, θx, θy at the
    /// centre of mass).
    Rigid,
}

/// Internal (material) damping of the shaft.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum ShaftDamping {
    /// No shaft damping.
    #[default]
    None,
    /// C = α M + β K (shaft mass and stiffness, without supports). α in 1/s, β in s.
    Rayleigh { alpha: f64, beta: f64 },
    /// Damping ratio ζᵢ of the i-th pair of free–free bending modes of the shaft (the last value
    /// applies to all higher modes); rigid-body modes are undamped.
    Modal { zeta: Vec<f64> },
}

/// A mass off the shaft (bearing housing, pedestal, foundation block) with its own x and y
/// motion, connected to the rotor and to ground by [`LinearSupport`]s.
#[derive(Debug, Clone, PartialEq)]
pub struct Pedestal {
    /// Unique name.
    pub name: String,
    /// Mass in x, kg.
    pub mass_x: f64,
    /// Mass in y, kg.
    pub mass_y: f64,
}

/// A shaft element laid onto a chain element, on the same two nodes (a sleeve or a layer of
/// another material, ROSS's elements sharing an `n`): its matrices add to the element's.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftLayer {
    /// Index of the chain element in [`Rotor::elements`] whose nodes it shares.
    pub element: usize,
    /// The layer; its length is the element's.
    pub shaft: ShaftElement,
}

/// A rotor model. Node i sits at `z0 + Σ_{j<i} elements[j].length`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rotor {
    /// Flexible or rigid. Default flexible.
    pub kind: RotorKind,
    /// Axial position of node 0, m. Default 0.
    pub z0: f64,
    /// Shaft elements, left to right; element i joins nodes i and i + 1.
    pub elements: Vec<ShaftElement>,
    /// Layers on those elements (same nodes, matrices added). Default none.
    pub layers: Vec<ShaftLayer>,
    pub disks: Vec<Disk>,
    pub point_masses: Vec<PointMass>,
    pub supports: Vec<LinearSupport>,
    /// Off-shaft masses; each adds two DOF (x, y) after the shaft DOF.
    pub pedestals: Vec<Pedestal>,
    pub damping: ShaftDamping,
}

impl Rotor {
    /// Number of nodes (elements + 1; a rotor with no element has one node).
    pub fn n_nodes(&self) -> usize {
        self.elements.len() + 1
    }

    /// Axial node positions, m.
    pub fn node_positions(&self) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.n_nodes());
        let mut acc = self.z0;
        z.push(acc);
        for e in &self.elements {
            acc += e.length;
            z.push(acc);
        }
        z
    }

    /// Total mass, kg (shaft, disks, and the mean of x/y point masses).
    pub fn total_mass(&self) -> f64 {
        self.elements.iter().chain(self.layers.iter().map(|l| &l.shaft)).map(|e| e.mass()).sum::<f64>()
            + self.disks.iter().map(|d| d.mass).sum::<f64>()
            + self.point_masses.iter().map(|p| 0.5 * (p.mass_x + p.mass_y)).sum::<f64>()
    }

    /// Polar moment of inertia about the spin axis, kg·m².
    pub fn polar_inertia(&self) -> f64 {
        self.elements.iter().chain(self.layers.iter().map(|l| &l.shaft)).map(|e| e.polar_inertia()).sum::<f64>()
            + self.disks.iter().map(|d| d.polar_inertia).sum::<f64>()
    }

    /// Axial position of the centre of mass, m.
    pub fn centre_of_mass(&self) -> f64 {
        let z = self.node_positions();
        let mut m = 0.0;
        let mut mz = 0.0;
        let laid = self.layers.iter().map(|l| (l.element, &l.shaft));
        for (i, e) in self.elements.iter().enumerate().chain(laid) {
            m += e.mass();
            mz += e.mass() * (z[i] + e.centre_of_mass());
        }
        for d in &self.disks {
            m += d.mass;
            mz += d.mass * z[d.node];
        }
        for p in &self.point_masses {
            let pm = 0.5 * (p.mass_x + p.mass_y);
            m += pm;
            mz += pm * z[p.node];
        }
        if m > 0.0 {
            mz / m
        } else {
            self.z0
        }
    }

    /// Overall length, m.
    pub fn length(&self) -> f64 {
        self.elements.iter().map(|e| e.length).sum()
    }
}
