//! Shaft and disk materials.

use crate::plausible::{Issue, Plausible};

/// An isotropic elastic material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name used by shaft elements and disks to refer to it.
    pub name: String,
    /// Young's modulus E, Pa.
    pub youngs_modulus: f64,
    /// Shear modulus G, Pa (from ν by G = E / (2(1 + ν)) when ν is given).
    pub shear_modulus: f64,
    /// Density ρ, kg/m³.
    pub density: f64,
}

impl Material {
    /// Young's modulus: 1 Pa … 1.5 TPa (diamond is 1.05–1.2 TPa); typically 10 GPa (below:
    /// polymers) … 700 GPa (tungsten carbide). The low end is open on purpose: a sleeve layered
    /// on a shaft for its mass alone is given a token modulus (ROSS's compressor_example uses
    /// 1 psi = 6 895 Pa), which is a warning, not an error.
    pub const YOUNGS_MODULUS: Plausible =
        Plausible { what: "a Young's modulus", unit: ("GPa", 1e9), min: 1.0, max: 1.5e12, typical: (1e10, 7e11) };
    /// Density: 100 … 25 000 kg/m³ (osmium is 22 600); typically 1 000 (below: foams) …
    /// 20 000 kg/m³ (tungsten 19 300).
    pub const DENSITY: Plausible =
        Plausible { what: "a density", unit: ("kg/m^3", 1.0), min: 100.0, max: 25_000.0, typical: (1e3, 2e4) };
    /// Poisson's ratio ν = E/(2G) − 1: (−1, 0.5) is what elasticity allows; typically 0.1 …
    /// 0.45 (steels 0.27–0.30, polymers up to 0.45).
    pub const POISSON_RATIO: Plausible =
        Plausible { what: "a Poisson ratio", unit: ("", 1.0), min: -0.999, max: 0.4999, typical: (0.1, 0.45) };

    /// What is impossible (errors) or unusual (warnings) in this material, per key as in the
    /// model file (`poisson_ratio` covers a `shear_modulus` given instead).
    pub fn validate(&self) -> Vec<Issue> {
        [
            Self::YOUNGS_MODULUS.check("youngs_modulus", self.youngs_modulus),
            Self::DENSITY.check("density", self.density),
            Self::POISSON_RATIO.check("poisson_ratio", self.poisson_ratio()),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// Poisson's ratio ν = E/(2G) − 1.
    pub fn poisson_ratio(&self) -> f64 {
        self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0
    }

    /// Structural steel (E 211 GPa, G 81.2 GPa, ρ 7810 kg/m³), the ROSS example material.
    pub fn steel() -> Self {
        Material { name: "steel".into(), youngs_modulus: 211e9, shear_modulus: 81.2e9, density: 7810.0 }
    }
}
