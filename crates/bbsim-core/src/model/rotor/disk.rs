//! Rigid disks on the shaft.

use crate::plausible::{Issue, Plausible};

/// A rigid disk attached to one node (thesis 3.6: mass, polar and diametral inertia).
#[derive(Debug, Clone, PartialEq)]
pub struct Disk {
    /// Optional name (for summaries).
    pub name: Option<String>,
    /// Node index.
    pub node: usize,
    /// Mass m, kg.
    pub mass: f64,
    /// Polar moment of inertia Ip about the spin axis, kg·m².
    pub polar_inertia: f64,
    /// Diametral (transverse) moment of inertia Id about a diameter through the centre, kg·m².
    pub diametral_inertia: f64,
}

impl Disk {
    /// Disk mass: 1 mg … 1e6 kg; typically 1 g … 1e4 kg.
    pub const MASS: Plausible =
        Plausible { what: "a mass", unit: ("kg", 1.0), min: 1e-6, max: 1e6, typical: (1e-3, 1e4) };

    /// Disk inertias: 0 … 1e6 kg·m²; typically up to 1e4 kg·m².
    pub const INERTIA: Plausible =
        Plausible { what: "an inertia", unit: ("kg*m^2", 1.0), min: 0.0, max: 1e6, typical: (0.0, 1e4) };

    /// What is impossible (errors) or unusual (warnings) in this disk, per key as in the model
    /// file: its mass, and its inertias, for which Ip ≤ 2·Id holds for any body symmetric about
    /// its axis (Ip = ∫(x²+y²)dm ≤ ∫(x²+y²+2z²)dm = 2·Id).
    pub fn validate(&self) -> Vec<Issue> {
        let mut issues: Vec<Issue> = [
            Self::MASS.check("mass", self.mass),
            Self::INERTIA.check("polar_inertia", self.polar_inertia),
            Self::INERTIA.check("diametral_inertia", self.diametral_inertia),
        ]
        .into_iter()
        .flatten()
        .collect();
        if self.polar_inertia > 2.0 * self.diametral_inertia * (1.0 + 1e-9) {
            issues.push(Issue::error(
                "polar_inertia",
                format!(
                    "a polar inertia at most twice the diametral inertia (2 Id = {} kg*m^2): no body has Ip > 2 Id",
                    crate::units::short(2.0 * self.diametral_inertia)
                ),
            ));
        }
        issues
    }

    /// A disk from geometry: annulus of outer/inner diameter and axial width, density ρ.
    ///
    /// m = ρπ(ro² − ri²)w, Ip = m(ro² + ri²)/2, Id = m(3(ro² + ri²) + w²)/12.
    pub fn from_geometry(node: usize, density: f64, outer_diameter: f64, inner_diameter: f64, width: f64) -> Self {
        let (ro, ri) = (outer_diameter / 2.0, inner_diameter / 2.0);
        let mass = density * std::f64::consts::PI * (ro * ro - ri * ri) * width;
        Disk {
            name: None,
            node,
            mass,
            polar_inertia: mass * (ro * ro + ri * ri) / 2.0,
            diametral_inertia: mass * (3.0 * (ro * ro + ri * ri) + width * width) / 12.0,
        }
    }

    /// Lumped 4×4 mass matrix over (x, y, θx, θy).
    pub fn mass_matrix(&self) -> [[f64; 4]; 4] {
        let (m, id) = (self.mass, self.diametral_inertia);
        [[m, 0.0, 0.0, 0.0], [0.0, m, 0.0, 0.0], [0.0, 0.0, id, 0.0], [0.0, 0.0, 0.0, id]]
    }

    /// Gyroscopic 4×4 matrix over (x, y, θx, θy), in M q̈ + Ω G q̇ + K q = f:
    /// Mx = Id θ̈x + Ip Ω θ̇y, My = Id θ̈y − Ip Ω θ̇x (angular momentum Ip Ω along the tilted axis).
    pub fn gyroscopic_matrix(&self) -> [[f64; 4]; 4] {
        let ip = self.polar_inertia;
        [[0.0; 4], [0.0; 4], [0.0, 0.0, 0.0, ip], [0.0, 0.0, -ip, 0.0]]
    }
}
