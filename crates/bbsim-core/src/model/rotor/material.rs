//! Shaft and disk materials.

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
    /// Poisson's ratio ν = E/(2G) − 1.
    pub fn poisson_ratio(&self) -> f64 {
        self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0
    }

    /// Structural steel (E 211 GPa, G 81.2 GPa, ρ 7810 kg/m³), the ROSS example material.
    pub fn steel() -> Self {
        Material { name: "steel".into(), youngs_modulus: 211e9, shear_modulus: 81.2e9, density: 7810.0 }
    }
}
