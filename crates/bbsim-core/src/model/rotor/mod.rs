//! The rotor: shaft elements and couplings in a chain, disks, point masses, linear supports and
//! shaft damping (thesis 3.6), and its assembly into global matrices.

mod assembly;
mod coupling;
mod disk;
mod material;
mod point_mass;
pub mod setup_cost;
mod shaft_element;
mod support;

pub use assembly::{RotorMatrices, DOF_PER_NODE};
pub use coupling::{Coupling, CouplingMatrices};
pub use disk::Disk;
pub use material::Material;
pub use point_mass::PointMass;
pub use setup_cost::SetupCost;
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
    /// ROSS's `modal_damping_ratio` on the lateral model: the undamped modes of the whole model
    /// on its supports at speed 0 (M₀ = M + M_s(0) and K + K_s(0), pedestals included; the
    /// support stiffness must be symmetric there), ascending; modes below 1 rpm get no damping
    /// and are not counted; the i-th counted mode gets ζᵢ = `zeta[i]`, those past the list
    /// `default`. C = M₀ Φ diag(2 ζᵢ ωᵢ) Φᵀ M₀ with Φᵀ M₀ Φ = I (ROSS's `_compute_modal_damping`; ROSS
    /// counts its axial and torsional modes in the same list, which the import accounts for).
    Supported { zeta: Vec<f64>, default: f64 },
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

/// An entry of the shaft chain: entry i joins nodes i and i + 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ChainEntry<'a> {
    /// `elements[index]`.
    Shaft { index: usize, element: &'a ShaftElement },
    /// A coupling.
    Coupling(&'a Coupling),
}

impl ChainEntry<'_> {
    /// Axial length, m.
    pub fn length(&self) -> f64 {
        match self {
            ChainEntry::Shaft { element, .. } => element.length,
            ChainEntry::Coupling(c) => c.length,
        }
    }
}

/// A rotor model. The shaft chain is the shaft elements and the couplings, merged by node:
/// coupling c joins nodes c.node and c.node + 1, the shaft elements fill the other places in
/// order. Without couplings element i joins nodes i and i + 1. Node i sits at z0 + the lengths
/// of chain entries 0 … i − 1.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rotor {
    /// Flexible or rigid. Default flexible.
    pub kind: RotorKind,
    /// Axial position of node 0, m. Default 0.
    pub z0: f64,
    /// Shaft elements, left to right.
    pub elements: Vec<ShaftElement>,
    /// Layers on those elements (same nodes, matrices added). Default none.
    pub layers: Vec<ShaftLayer>,
    /// Couplings in the shaft chain, each placed by its left node (distinct nodes, below the
    /// number of chain entries; [`Rotor::check_chain`]). Default none.
    pub couplings: Vec<Coupling>,
    pub disks: Vec<Disk>,
    pub point_masses: Vec<PointMass>,
    pub supports: Vec<LinearSupport>,
    /// Off-shaft masses; each adds two DOF (x, y) after the shaft DOF.
    pub pedestals: Vec<Pedestal>,
    pub damping: ShaftDamping,
}

impl Rotor {
    /// Number of nodes (chain entries + 1; a rotor with no element has one node).
    pub fn n_nodes(&self) -> usize {
        self.elements.len() + self.couplings.len() + 1
    }

    /// The shaft chain, left to right: entry i joins nodes i and i + 1. Couplings whose nodes
    /// are not distinct or out of range ([`Rotor::check_chain`] refuses them) are placed at the
    /// first free place after their node, so that this never fails.
    pub fn chain(&self) -> Vec<ChainEntry<'_>> {
        let mut couplings: Vec<&Coupling> = self.couplings.iter().collect();
        couplings.sort_by_key(|c| c.node);
        let (mut c, mut e) = (couplings.into_iter().peekable(), self.elements.iter().enumerate());
        let mut out = Vec::with_capacity(self.n_nodes() - 1);
        for i in 0..self.n_nodes() - 1 {
            let entry = match c.peek() {
                Some(cp) if cp.node <= i => c.next().map(ChainEntry::Coupling),
                _ => e.next().map(|(index, element)| ChainEntry::Shaft { index, element }),
            };
            out.extend(entry.or_else(|| c.next().map(ChainEntry::Coupling)));
        }
        out
    }

    /// Errors in the placement of the couplings: two at one node, or one past the chain.
    pub fn check_chain(&self) -> Result<(), String> {
        let n = self.n_nodes() - 1;
        for (k, c) in self.couplings.iter().enumerate() {
            if c.node >= n {
                return Err(format!("coupling {k} at node {} is past the shaft chain (nodes 0 … {n})", c.node));
            }
            if self.couplings[..k].iter().any(|o| o.node == c.node) {
                return Err(format!("two couplings start at node {}", c.node));
            }
        }
        Ok(())
    }

    /// Left node of each shaft element (`elements[i]` joins `nodes[i]` and `nodes[i] + 1`).
    pub fn element_nodes(&self) -> Vec<usize> {
        let mut nodes = vec![0; self.elements.len()];
        for (i, entry) in self.chain().iter().enumerate() {
            if let ChainEntry::Shaft { index, .. } = entry {
                nodes[*index] = i;
            }
        }
        nodes
    }

    /// Axial node positions, m.
    pub fn node_positions(&self) -> Vec<f64> {
        let mut z = Vec::with_capacity(self.n_nodes());
        let mut acc = self.z0;
        z.push(acc);
        for e in self.chain() {
            acc += e.length();
            z.push(acc);
        }
        z
    }

    /// Total mass, kg (shaft, couplings, disks, and the mean of x/y point masses).
    pub fn total_mass(&self) -> f64 {
        self.elements.iter().chain(self.layers.iter().map(|l| &l.shaft)).map(|e| e.mass()).sum::<f64>()
            + self.couplings.iter().map(|c| c.mass()).sum::<f64>()
            + self.disks.iter().map(|d| d.mass).sum::<f64>()
            + self.point_masses.iter().map(|p| 0.5 * (p.mass_x + p.mass_y)).sum::<f64>()
    }

    /// Polar moment of inertia about the spin axis, kg·m².
    pub fn polar_inertia(&self) -> f64 {
        self.elements.iter().chain(self.layers.iter().map(|l| &l.shaft)).map(|e| e.polar_inertia()).sum::<f64>()
            + self.couplings.iter().map(|c| c.polar_inertia()).sum::<f64>()
            + self.disks.iter().map(|d| d.polar_inertia).sum::<f64>()
    }

    /// Axial position of the centre of mass, m.
    pub fn centre_of_mass(&self) -> f64 {
        let z = self.node_positions();
        let nodes = self.element_nodes();
        let mut m = 0.0;
        let mut mz = 0.0;
        let laid = self.layers.iter().filter_map(|l| Some((*nodes.get(l.element)?, &l.shaft)));
        for (i, e) in nodes.iter().copied().zip(&self.elements).chain(laid) {
            m += e.mass();
            mz += e.mass() * (z[i] + e.centre_of_mass());
        }
        let hubs = self.couplings.iter().flat_map(|c| [(c.node, c.mass_left), (c.node + 1, c.mass_right)]);
        let lumped = self.disks.iter().map(|d| (d.node, d.mass));
        let points = self.point_masses.iter().map(|p| (p.node, 0.5 * (p.mass_x + p.mass_y)));
        for (node, pm) in hubs.chain(lumped).chain(points) {
            m += pm;
            mz += pm * z.get(node).copied().unwrap_or(self.z0);
        }
        if m > 0.0 {
            mz / m
        } else {
            self.z0
        }
    }

    /// Overall length, m.
    pub fn length(&self) -> f64 {
        self.chain().iter().map(|e| e.length()).sum()
    }
}
