//! Couplings: a flexible joint between two shafts in the shaft line (ROSS's `CouplingElement`).

use crate::plausible::{Issue, Plausible};

use super::Disk;

/// A coupling between nodes `node` and `node + 1` of the shaft line: a lumped mass and inertia
/// at each of its two nodes (the two hubs), joined by translational and rotational springs and
/// dampers (ROSS 3.1's `CouplingElement`, `ross/coupling_element.py`).
///
/// The springs act on the differences of the two nodes' DOF: a force kx·(x₁ − x₂) in x, a
/// moment krx·(θx₁ − θx₂) about x, and so on, x and θ uncoupled. As in ROSS the translational
/// springs do not see the lever arm of the length, so a rigid tilt θ of the whole rotor
/// stretches them by θ·L: the element is the limit of a short coupling, and `length` only
/// places the nodes. bbsim's model is lateral (x, y, θx, θy per node): ROSS's axial and
/// torsional terms (`kt_z`, `kr_z`, `ct_z`, `cr_z`) have no counterpart.
///
/// A coupling is an entry of the shaft chain like a shaft element but lives in its own list,
/// [`super::Rotor::couplings`], placed by its left node: code that builds a rotor of shaft
/// elements only (`Rotor { elements: vec![…], .. }`) and indexes `elements` (layers) is
/// unchanged, and a rotor without couplings is numbered as before.
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// Optional name (for summaries and the ROSS tag).
    pub name: Option<String>,
    /// Left node; the coupling joins it to `node + 1`.
    pub node: usize,
    /// Axial length L between its two nodes, m. Places the nodes only (see above).
    pub length: f64,
    /// Mass of the left hub (at `node`), kg.
    pub mass_left: f64,
    /// Mass of the right hub (at `node + 1`), kg.
    pub mass_right: f64,
    /// Polar moment of inertia of the left hub, kg·m².
    pub polar_inertia_left: f64,
    /// Polar moment of inertia of the right hub, kg·m².
    pub polar_inertia_right: f64,
    /// Diametral moment of inertia of the left hub, kg·m². Model-file default Ip/2 (ROSS's).
    pub diametral_inertia_left: f64,
    /// Diametral moment of inertia of the right hub, kg·m². Model-file default Ip/2.
    pub diametral_inertia_right: f64,
    /// Translational stiffness in x and in y, N/m. Default 0.
    pub stiffness: [f64; 2],
    /// Rotational (bending) stiffness about x and about y (on θx, θy), N·m/rad. Default 0.
    pub rotational_stiffness: [f64; 2],
    /// Translational damping in x and in y, N·s/m. Default 0.
    pub damping: [f64; 2],
    /// Rotational damping about x and about y, N·m·s/rad. Default 0.
    pub rotational_damping: [f64; 2],
}

/// The 8×8 matrices of a coupling over (x₁, y₁, θx₁, θy₁, x₂, y₂, θx₂, θy₂).
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingMatrices {
    pub mass: [[f64; 8]; 8],
    pub stiffness: [[f64; 8]; 8],
    pub damping: [[f64; 8]; 8],
    /// Gyroscopic matrix G in M q̈ + (C + Ω G) q̇ + K q = f (skew-symmetric).
    pub gyroscopic: [[f64; 8]; 8],
}

/// [[k, −k], [−k, k]] on DOF `d` of the two nodes, for each of the four lateral DOF.
fn between(k: [f64; 4]) -> [[f64; 8]; 8] {
    let mut a = [[0.0; 8]; 8];
    for (d, &v) in k.iter().enumerate() {
        a[d][d] = v;
        a[d + 4][d + 4] = v;
        a[d][d + 4] = -v;
        a[d + 4][d] = -v;
    }
    a
}

impl Coupling {
    /// Hub masses: 0 … 1e6 kg; typically up to 1e4 kg.
    pub const MASS: Plausible =
        Plausible { what: "a mass", unit: ("kg", 1.0), min: 0.0, max: 1e6, typical: (0.0, 1e4) };
    /// Translational stiffness: 0 … 1e13 N/m; typically up to 1e11 N/m.
    pub const STIFFNESS: Plausible =
        Plausible { what: "a stiffness", unit: ("N/m", 1.0), min: 0.0, max: 1e13, typical: (0.0, 1e11) };
    /// Rotational stiffness: 0 … 1e11 N·m/rad; typically up to 1e9 N·m/rad (a rigid flange of
    /// a large machine).
    pub const ROTATIONAL_STIFFNESS: Plausible =
        Plausible { what: "a tilt stiffness", unit: ("N*m/rad", 1.0), min: 0.0, max: 1e11, typical: (0.0, 1e9) };
    /// Translational damping: 0 … 1e9 N·s/m; typically up to 1e6 N·s/m.
    pub const DAMPING: Plausible =
        Plausible { what: "a damping coefficient", unit: ("N*s/m", 1.0), min: 0.0, max: 1e9, typical: (0.0, 1e6) };
    /// Rotational damping: 0 … 1e7 N·m·s/rad; typically up to 1e4 N·m·s/rad.
    pub const ROTATIONAL_DAMPING: Plausible =
        Plausible { what: "a tilt damping", unit: ("N*m*s/rad", 1.0), min: 0.0, max: 1e7, typical: (0.0, 1e4) };

    /// Total mass of the two hubs, kg.
    pub fn mass(&self) -> f64 {
        self.mass_left + self.mass_right
    }

    /// Total polar inertia of the two hubs, kg·m².
    pub fn polar_inertia(&self) -> f64 {
        self.polar_inertia_left + self.polar_inertia_right
    }

    /// What is impossible (errors) or unusual (warnings), per key as in the model file: masses,
    /// inertias (as a disk's, Ip ≤ 2·Id for each hub), stiffnesses and dampings.
    pub fn validate(&self) -> Vec<Issue> {
        let mut issues: Vec<Issue> = [
            Self::MASS.check("mass_left", self.mass_left),
            Self::MASS.check("mass_right", self.mass_right),
            Disk::INERTIA.check("polar_inertia_left", self.polar_inertia_left),
            Disk::INERTIA.check("polar_inertia_right", self.polar_inertia_right),
            Disk::INERTIA.check("diametral_inertia_left", self.diametral_inertia_left),
            Disk::INERTIA.check("diametral_inertia_right", self.diametral_inertia_right),
            Self::STIFFNESS.check("stiffness_x", self.stiffness[0]),
            Self::STIFFNESS.check("stiffness_y", self.stiffness[1]),
            Self::ROTATIONAL_STIFFNESS.check("rotational_stiffness_x", self.rotational_stiffness[0]),
            Self::ROTATIONAL_STIFFNESS.check("rotational_stiffness_y", self.rotational_stiffness[1]),
            Self::DAMPING.check("damping_x", self.damping[0]),
            Self::DAMPING.check("damping_y", self.damping[1]),
            Self::ROTATIONAL_DAMPING.check("rotational_damping_x", self.rotational_damping[0]),
            Self::ROTATIONAL_DAMPING.check("rotational_damping_y", self.rotational_damping[1]),
        ]
        .into_iter()
        .flatten()
        .collect();
        for (key, ip, id) in [
            ("polar_inertia_left", self.polar_inertia_left, self.diametral_inertia_left),
            ("polar_inertia_right", self.polar_inertia_right, self.diametral_inertia_right),
        ] {
            if ip > 2.0 * id * (1.0 + 1e-9) {
                issues.push(Issue::error(
                    key,
                    format!(
                        "a polar inertia at most twice the diametral inertia of the same hub (2 Id = {} kg*m^2): no body has Ip > 2 Id",
                        crate::units::short(2.0 * id)
                    ),
                ));
            }
        }
        issues
    }

    /// The element matrices (ROSS's `CouplingElement.M/K/C/G` restricted to x, y, α = θx,
    /// β = θy): M = diag(m₁, m₁, Id₁, Id₁, m₂, m₂, Id₂, Id₂); K and C the springs and dampers
    /// between the nodes; G = Ip on (θx, θy) of each hub, as a disk's.
    pub fn matrices(&self) -> CouplingMatrices {
        let mut mass = [[0.0; 8]; 8];
        let mut gyroscopic = [[0.0; 8]; 8];
        for (base, m, id, ip) in [
            (0, self.mass_left, self.diametral_inertia_left, self.polar_inertia_left),
            (4, self.mass_right, self.diametral_inertia_right, self.polar_inertia_right),
        ] {
            for (d, v) in [m, m, id, id].into_iter().enumerate() {
                mass[base + d][base + d] = v;
            }
            gyroscopic[base + 2][base + 3] = ip;
            gyroscopic[base + 3][base + 2] = -ip;
        }
        let (k, kr, c, cr) = (self.stiffness, self.rotational_stiffness, self.damping, self.rotational_damping);
        CouplingMatrices {
            mass,
            stiffness: between([k[0], k[1], kr[0], kr[1]]),
            damping: between([c[0], c[1], cr[0], cr[1]]),
            gyroscopic,
        }
    }
}
