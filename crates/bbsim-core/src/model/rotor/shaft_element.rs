//! Timoshenko beam shaft element (thesis 3.6; Nelson 1980; the formulation of RotFE and ROSS).
//!
//! Each element has two nodes with four lateral DOF each, ordered (x, y, θx, θy)
//! (docs/conventions.md#axes): θx is the rotation about +x (so dy/dz = −θx for a slender beam),
//! θy the rotation about +y (dx/dz = θy). Bending in the x–z plane uses (x, θy); in the y–z
//! plane (y, −θx).
//!
//! The matrices are integrated with the Timoshenko shape functions of constant shear parameter
//! Φ = 12 E I_m / (κ G A_m L²) (mid-length section, κ from the mean diameters) over the element,
//! with the section area A(z) and second moment I(z) of the actual (cylindrical or conical)
//! geometry, by Gauss–Legendre quadrature that is exact for the polynomial integrands. This is
//! the conical element of Genta & Gugliotta (1988) used by ROSS (checked entry by entry against
//! ROSS in `tests/ross_import.rs`); for a cylinder it is the closed form of Friswell et al.,
//! *Dynamics of Rotating Machines*, eq. (5.110)–(5.117).

use super::material::Material;
use crate::plausible::Plausible;

/// How the shear coefficient κ of a circular (hollow) section is found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ShearCoefficient {
    /// Cowper (1966): κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²), m = ri/ro.
    Cowper,
    /// Hutchinson (2001): κ = 6(1+ν)²(1+m²)² / ((7+12ν+4ν²)(1+m²)² + 4(5+6ν+2ν²)m²).
    Hutchinson,
    /// The variant ROSS 3.1 calls "hutchinson": as Hutchinson but with (1+ν) for (1+ν)² in the
    /// numerator. Used to reproduce imported ROSS rotors exactly.
    HutchinsonRoss,
    /// A fixed value.
    Fixed(f64),
}

impl ShearCoefficient {
    /// κ for Poisson ratio ν and inner/outer radius ratio m.
    pub fn value(&self, nu: f64, m: f64) -> f64 {
        let m2 = m * m;
        let a = (1.0 + m2) * (1.0 + m2);
        match *self {
            ShearCoefficient::Cowper => 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m2),
            ShearCoefficient::Hutchinson => {
                6.0 * (1.0 + nu) * (1.0 + nu) * a
                    / ((7.0 + 12.0 * nu + 4.0 * nu * nu) * a + 4.0 * (5.0 + 6.0 * nu + 2.0 * nu * nu) * m2)
            }
            ShearCoefficient::HutchinsonRoss => {
                6.0 * (1.0 + nu) * a
                    / ((7.0 + 12.0 * nu + 4.0 * nu * nu) * a + 4.0 * (5.0 + 6.0 * nu + 2.0 * nu * nu) * m2)
            }
            ShearCoefficient::Fixed(k) => k,
        }
    }
}

/// A shaft element: a cylinder or a cone frustum, solid or hollow.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaftElement {
    /// Axial length L, m.
    pub length: f64,
    /// Outer diameter at the left (lower z) node, m.
    pub outer_diameter_left: f64,
    /// Outer diameter at the right node, m.
    pub outer_diameter_right: f64,
    /// Inner (bore) diameter at the left node, m (0 for a solid shaft).
    pub inner_diameter_left: f64,
    /// Inner diameter at the right node, m.
    pub inner_diameter_right: f64,
    /// Material.
    pub material: Material,
    /// Include shear deformation (Timoshenko); `false` gives Euler–Bernoulli stiffness. Default true.
    pub shear: bool,
    /// Include rotary inertia of the cross-sections. Default true.
    pub rotary_inertia: bool,
    /// Include the gyroscopic matrix. Default true.
    pub gyroscopic: bool,
    /// Shear coefficient κ. Default Cowper.
    pub shear_coefficient: ShearCoefficient,
    /// Element Rayleigh damping C_e = α M_e + β K_e: α in 1/s. Default 0.
    pub damping_alpha: f64,
    /// Element Rayleigh damping β, s. Default 0.
    pub damping_beta: f64,
    /// Axial force P carried by the element, N, tension positive (ROSS `axial_force`). Its
    /// geometric stiffness stiffens the bending modes under tension, softens them under
    /// compression ([`ShaftElement::axial_force_stiffness`]). Default 0.
    pub axial_force: f64,
    /// Torque T carried by the element, N·m (ROSS `torque`). Adds the circulatory (non-symmetric)
    /// stiffness of a shaft under torque ([`ShaftElement::torque_stiffness`]). Default 0.
    pub torque: f64,
}

/// Element matrices over the 8 DOF (x₁, y₁, θx₁, θy₁, x₂, y₂, θx₂, θy₂).
#[derive(Debug, Clone, PartialEq)]
pub struct ElementMatrices {
    pub mass: [[f64; 8]; 8],
    pub stiffness: [[f64; 8]; 8],
    /// Gyroscopic matrix G in M q̈ + Ω G q̇ + K q = f (skew-symmetric).
    pub gyroscopic: [[f64; 8]; 8],
}

/// A 4×4 planar element matrix.
pub type Mat4 = [[f64; 4]; 4];

/// 6-point Gauss–Legendre nodes and weights on [0, 1] (exact to degree 11).
const GAUSS: [(f64, f64); 6] = [
    (0.033765242898423975, 0.08566224618958517),
    (0.16939530676686776, 0.1803807865240693),
    (0.38069040695840156, 0.23395696728634552),
    (0.6193095930415985, 0.23395696728634552),
    (0.8306046932331322, 0.1803807865240693),
    (0.966234757101576, 0.08566224618958517),
];

/// Area and second moment of area of an annulus of outer/inner diameter.
fn section(od: f64, id: f64) -> (f64, f64) {
    let pi = std::f64::consts::PI;
    (pi * (od * od - id * id) / 4.0, pi * (od.powi(4) - id.powi(4)) / 64.0)
}

impl ShaftElement {
    /// Length of a `[[shaft]]` entry: 10 µm … 100 m; typically 0.5 mm … 5 m.
    pub const LENGTH: Plausible =
        Plausible { what: "a length", unit: ("mm", 1e-3), min: 1e-5, max: 100.0, typical: (5e-4, 5.0) };
    /// A shaft or disk diameter: 0.1 mm … 10 m; typically 2 mm … 2 m.
    pub const DIAMETER: Plausible =
        Plausible { what: "a diameter", unit: ("mm", 1e-3), min: 1e-4, max: 10.0, typical: (2e-3, 2.0) };
    /// Rayleigh damping's mass-proportional α (C = α·M + β·K): up to 10⁴ 1/s (ζ = α/(2ω) = 80 at
    /// 10 Hz); above 100 1/s (ζ 0.8 at 10 Hz) is unusual. ROSS's examples use 1–3 1/s.
    pub const RAYLEIGH_ALPHA: Plausible = Plausible {
        what: "a mass-proportional damping α",
        unit: ("1/s", 1.0),
        min: 0.0,
        max: 1e4,
        typical: (0.0, 100.0),
    };
    /// Rayleigh damping's stiffness-proportional β: up to 0.01 s (ζ = β·ω/2 = 3 at 100 Hz);
    /// above 10⁻⁴ s (ζ 0.9 at 3 kHz) is unusual. ROSS's examples use 1e-5–2e-5 s.
    pub const RAYLEIGH_BETA: Plausible = Plausible {
        what: "a stiffness-proportional damping β",
        unit: ("s", 1.0),
        min: 0.0,
        max: 1e-2,
        typical: (0.0, 1e-4),
    };
    /// Magnitude of an element's axial force: up to 1 GN (the thrust of the largest turbine
    /// trains is ~10 MN); above 10 MN is unusual.
    pub const AXIAL_FORCE: Plausible = Plausible {
        what: "the magnitude of an axial force",
        unit: ("kN", 1e3),
        min: 0.0,
        max: 1e9,
        typical: (0.0, 1e7),
    };
    /// Magnitude of an element's torque: up to 100 MN·m (a 1.5 GW turbine-generator at 3 000 r/min
    /// carries ~5 MN·m); above 10 MN·m is unusual.
    pub const TORQUE: Plausible =
        Plausible { what: "the magnitude of a torque", unit: ("kN*m", 1e3), min: 0.0, max: 1e8, typical: (0.0, 1e7) };
}

impl ShaftElement {
    /// A solid or hollow cylinder with default flags.
    pub fn cylinder(length: f64, outer_diameter: f64, inner_diameter: f64, material: Material) -> Self {
        ShaftElement {
            length,
            outer_diameter_left: outer_diameter,
            outer_diameter_right: outer_diameter,
            inner_diameter_left: inner_diameter,
            inner_diameter_right: inner_diameter,
            material,
            shear: true,
            rotary_inertia: true,
            gyroscopic: true,
            shear_coefficient: ShearCoefficient::Cowper,
            damping_alpha: 0.0,
            damping_beta: 0.0,
            axial_force: 0.0,
            torque: 0.0,
        }
    }

    /// Diameters (outer, inner) at fraction ξ ∈ [0, 1] of the length (linear taper).
    pub fn diameters_at(&self, xi: f64) -> (f64, f64) {
        (
            self.outer_diameter_left + (self.outer_diameter_right - self.outer_diameter_left) * xi,
            self.inner_diameter_left + (self.inner_diameter_right - self.inner_diameter_left) * xi,
        )
    }

    /// Mass of the element, kg.
    pub fn mass(&self) -> f64 {
        GAUSS
            .iter()
            .map(|&(xi, w)| {
                let (od, id) = self.diameters_at(xi);
                w * section(od, id).0
            })
            .sum::<f64>()
            * self.material.density
            * self.length
    }

    /// Polar moment of inertia about the axis, kg·m² (ρ ∫ 2I dz).
    pub fn polar_inertia(&self) -> f64 {
        GAUSS
            .iter()
            .map(|&(xi, w)| {
                let (od, id) = self.diameters_at(xi);
                w * 2.0 * section(od, id).1
            })
            .sum::<f64>()
            * self.material.density
            * self.length
    }

    /// Axial position of the centre of mass from the left node, m.
    pub fn centre_of_mass(&self) -> f64 {
        let (mut m, mut mz) = (0.0, 0.0);
        for &(xi, w) in &GAUSS {
            let (od, id) = self.diameters_at(xi);
            let a = section(od, id).0;
            m += w * a;
            mz += w * a * xi;
        }
        mz / m * self.length
    }

    /// The shear parameter Φ = 12 E I / (κ G A L²) with the mean section (0 without shear).
    pub fn shear_parameter(&self) -> f64 {
        if !self.shear {
            return 0.0;
        }
        let (od, id) = self.diameters_at(0.5);
        let (a, i) = section(od, id);
        let od_mean = (self.outer_diameter_left + self.outer_diameter_right) / 2.0;
        let id_mean = (self.inner_diameter_left + self.inner_diameter_right) / 2.0;
        let kappa = self.shear_coefficient.value(self.material.poisson_ratio(), id_mean / od_mean);
        12.0 * self.material.youngs_modulus * i / (kappa * self.material.shear_modulus * a * self.length * self.length)
    }

    /// Planar 4×4 matrices over (w₁, φ₁, w₂, φ₂) with φ = dw/dz: (translational mass,
    /// rotary mass ρI-weighted, stiffness).
    ///
    /// Shape functions (ξ = z/L, Φ the shear parameter, D = 1 + Φ):
    /// N = [1 − 3ξ² + 2ξ³ + Φ(1−ξ), L(ξ − 2ξ² + ξ³ + Φ(ξ−ξ²)/2), 3ξ² − 2ξ³ + Φξ, L(−ξ² + ξ³ − Φ(ξ−ξ²)/2)] / D,
    /// Ψ = [6(ξ² − ξ)/L, 1 − 4ξ + 3ξ² + Φ(1−ξ), 6(ξ − ξ²)/L, −2ξ + 3ξ² + Φξ] / D.
    /// Strain energy ½∫ E I Ψ'² + κ G A (w' − Ψ)² dz, κ and Φ from the mid-length section.
    pub fn planar_matrices(&self) -> (Mat4, Mat4, Mat4) {
        let l = self.length;
        let phi = self.shear_parameter();
        let d = 1.0 + phi;
        let e = self.material.youngs_modulus;
        let rho = self.material.density;
        let (_, i_mid) = {
            let (od, id) = self.diameters_at(0.5);
            section(od, id)
        };
        // κG consistent with Φ at mid-length: Φ = 12 E I_m / (κ G A_m L²); the shear stiffness
        // κ G A(z) then follows the section (Genta & Gugliotta 1988, as ROSS).
        let a_mid = {
            let (od, id) = self.diameters_at(0.5);
            section(od, id).0
        };
        let kg = if phi > 0.0 { 12.0 * e * i_mid / (phi * l * l * a_mid) } else { 0.0 };
        let mut mt = [[0.0; 4]; 4];
        let mut mr = [[0.0; 4]; 4];
        let mut k = [[0.0; 4]; 4];
        for &(xi, w) in &GAUSS {
            let (od, id) = self.diameters_at(xi);
            let (a, i) = section(od, id);
            let x2 = xi * xi;
            let x3 = x2 * xi;
            let n = [
                (1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi)) / d,
                l * (xi - 2.0 * x2 + x3 + phi * (xi - x2) / 2.0) / d,
                (3.0 * x2 - 2.0 * x3 + phi * xi) / d,
                l * (-x2 + x3 - phi * (xi - x2) / 2.0) / d,
            ];
            let psi = [
                6.0 * (x2 - xi) / (l * d),
                (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - xi)) / d,
                6.0 * (xi - x2) / (l * d),
                (-2.0 * xi + 3.0 * x2 + phi * xi) / d,
            ];
            // d/dz = (1/L) d/dξ
            let dn = [
                (-6.0 * xi + 6.0 * x2 - phi) / (l * d),
                (1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - 2.0 * xi) / 2.0) / d,
                (6.0 * xi - 6.0 * x2 + phi) / (l * d),
                (-2.0 * xi + 3.0 * x2 - phi * (1.0 - 2.0 * xi) / 2.0) / d,
            ];
            let dpsi = [
                6.0 * (2.0 * xi - 1.0) / (l * l * d),
                (-4.0 + 6.0 * xi - phi) / (l * d),
                6.0 * (1.0 - 2.0 * xi) / (l * l * d),
                (-2.0 + 6.0 * xi + phi) / (l * d),
            ];
            let wl = w * l;
            for r in 0..4 {
                for c in r..4 {
                    mt[r][c] += wl * rho * a * n[r] * n[c];
                    mr[r][c] += wl * rho * i * psi[r] * psi[c];
                    k[r][c] += wl * e * i * dpsi[r] * dpsi[c];
                    if phi > 0.0 {
                        k[r][c] += wl * kg * a * (dn[r] - psi[r]) * (dn[c] - psi[c]);
                    }
                }
            }
        }
        // exact symmetry: mirror the upper triangle
        for r in 0..4 {
            for c in 0..r {
                mt[r][c] = mt[c][r];
                mr[r][c] = mr[c][r];
                k[r][c] = k[c][r];
            }
        }
        if !self.rotary_inertia {
            mr = [[0.0; 4]; 4];
        }
        (mt, mr, k)
    }

    /// The element's mass, stiffness and gyroscopic matrices over its 8 DOF.
    ///
    /// x–z plane: (x₁, θy₁, x₂, θy₂) = (w₁, φ₁, w₂, φ₂); y–z plane: (y₁, −θx₁, y₂, −θx₂).
    /// Gyroscopic coupling from the rotary kinetic energy of the sections, ρ·2I per length:
    /// `G[x-plane a, y-plane b] = 2·Mr[a][b]·s_b`, `G[y-plane b, x-plane a] = −G[a, b]`, with
    /// s = (1, −1, 1, −1) the sign of the y-plane rotation mapping.
    pub fn matrices(&self) -> ElementMatrices {
        let (mt, mr, k) = self.planar_matrices();
        // global indices of the planar DOF of each plane, and their signs
        const XP: [usize; 4] = [0, 3, 4, 7];
        const YP: [usize; 4] = [1, 2, 5, 6];
        const S: [f64; 4] = [1.0, -1.0, 1.0, -1.0];
        let mut m = [[0.0; 8]; 8];
        let mut kk = [[0.0; 8]; 8];
        let mut g = [[0.0; 8]; 8];
        for a in 0..4 {
            for b in 0..4 {
                m[XP[a]][XP[b]] = mt[a][b] + mr[a][b];
                m[YP[a]][YP[b]] = (mt[a][b] + mr[a][b]) * S[a] * S[b];
                kk[XP[a]][XP[b]] = k[a][b];
                kk[YP[a]][YP[b]] = k[a][b] * S[a] * S[b];
                if self.gyroscopic {
                    // Uses the rotary inertia even if rotary_inertia is off in the mass matrix.
                    let gab = 2.0 * self.rotary_mass_unflagged(&mr, a, b) * S[b];
                    g[XP[a]][YP[b]] = gab;
                    g[YP[b]][XP[a]] = -gab;
                }
            }
        }
        if self.axial_force != 0.0 {
            let kp = self.axial_force_stiffness();
            for a in 0..4 {
                for b in 0..4 {
                    kk[XP[a]][XP[b]] += kp[a][b];
                    kk[YP[a]][YP[b]] += kp[a][b] * S[a] * S[b];
                }
            }
        }
        if self.torque != 0.0 {
            let kt = self.torque_stiffness();
            for (r, row) in kt.iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    kk[r][c] += v;
                }
            }
        }
        ElementMatrices { mass: m, stiffness: kk, gyroscopic: g }
    }

    /// Planar geometric stiffness of the axial force P over (w₁, φ₁, w₂, φ₂), as ROSS 3.1's
    /// `ShaftElement.K` (`Kaf`, the Timoshenko form of Przemieniecki's P/(30L)·[36, 3L, …]):
    ///
    /// P / (30 L (1+Φ)²) · [[a, 3L, −a, 3L], [3L, b, −3L, −c], [−a, −3L, a, −3L], [3L, −c, −3L, b]]
    ///
    /// with a = 36 + 60Φ + 30Φ², b = (4 + 5Φ + 2.5Φ²)L², c = (1 + 5Φ + 2.5Φ²)L², Φ the shear
    /// parameter (0 without shear, the Euler–Bernoulli geometric stiffness).
    pub fn axial_force_stiffness(&self) -> Mat4 {
        let (l, phi) = (self.length, self.shear_parameter());
        let f = self.axial_force / (30.0 * l * (1.0 + phi) * (1.0 + phi));
        let a = 36.0 + 60.0 * phi + 30.0 * phi * phi;
        let b = (4.0 + 5.0 * phi + 2.5 * phi * phi) * l * l;
        let c = (1.0 + 5.0 * phi + 2.5 * phi * phi) * l * l;
        let k = 3.0 * l;
        [[a, k, -a, k], [k, b, -k, -c], [-a, -k, a, -k], [k, -c, -k, b]].map(|r| r.map(|v| v * f))
    }

    /// Stiffness of the torque T over the 8 DOF (x₁, y₁, θx₁, θy₁, x₂, y₂, θx₂, θy₂), ROSS 3.1's
    /// `ShaftElement.Ktq()·torque` restricted to the lateral DOF (the same axes: θx = ROSS α,
    /// θy = ROSS β). It couples the two bending planes and is not symmetric (a follower
    /// torque does work in a whirl): T/L times
    ///
    /// x₁: θx₁ 1, θx₂ −1;  y₁: θy₁ 1, θy₂ −1;  θx₁: x₁ 1, θy₁ −L/2, x₂ −1, θy₂ L/2;
    /// θy₁: y₁ 1, θx₁ L/2, y₂ −1, θx₂ −L/2;  row x₂ = −row x₁, row y₂ = −row y₁;
    /// θx₂: x₁ −1, θy₁ −L/2, x₂ 1, θy₂ L/2;  θy₂: y₁ −1, θx₁ L/2, y₂ 1, θx₂ −L/2.
    pub fn torque_stiffness(&self) -> [[f64; 8]; 8] {
        let (l, t) = (self.length, self.torque / self.length);
        let h = l / 2.0;
        let rows: [[f64; 8]; 8] = [
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0],
            [1.0, 0.0, 0.0, -h, -1.0, 0.0, 0.0, h],
            [0.0, 1.0, h, 0.0, 0.0, -1.0, -h, 0.0],
            [0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0],
            [-1.0, 0.0, 0.0, -h, 1.0, 0.0, 0.0, h],
            [0.0, -1.0, h, 0.0, 0.0, 1.0, -h, 0.0],
        ];
        rows.map(|r| r.map(|v| v * t))
    }

    fn rotary_mass_unflagged(&self, mr: &[[f64; 4]; 4], a: usize, b: usize) -> f64 {
        if self.rotary_inertia {
            mr[a][b]
        } else {
            let full = ShaftElement { rotary_inertia: true, ..self.clone() };
            full.planar_matrices().1[a][b]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> Material {
        Material { name: "s".into(), youngs_modulus: 210e9, shear_modulus: 210e9 / 2.6, density: 7850.0 }
    }

    /// The quadrature reproduces the closed-form cylinder matrices (Friswell 5.110–5.117).
    #[test]
    fn cylinder_matches_closed_form() {
        let el = ShaftElement::cylinder(0.1, 0.05, 0.0, steel());
        let (mt, mr, k) = el.planar_matrices();
        let l = el.length;
        let phi = el.shear_parameter();
        let (a, i) = section(0.05, 0.0);
        let e = 210e9;
        let rho = 7850.0;
        let d = 1.0 + phi;
        let kf = e * i / (d * l.powi(3));
        let kc = [
            [12.0, 6.0 * l, -12.0, 6.0 * l],
            [6.0 * l, (4.0 + phi) * l * l, -6.0 * l, (2.0 - phi) * l * l],
            [-12.0, -6.0 * l, 12.0, -6.0 * l],
            [6.0 * l, (2.0 - phi) * l * l, -6.0 * l, (4.0 + phi) * l * l],
        ];
        let mf = rho * a * l / (840.0 * d * d);
        let (m1, m2, m3) = (
            312.0 + 588.0 * phi + 280.0 * phi * phi,
            (44.0 + 77.0 * phi + 35.0 * phi * phi) * l,
            108.0 + 252.0 * phi + 140.0 * phi * phi,
        );
        let m4 = -(26.0 + 63.0 * phi + 35.0 * phi * phi) * l;
        let m5 = (8.0 + 14.0 * phi + 7.0 * phi * phi) * l * l;
        let m6 = -(6.0 + 14.0 * phi + 7.0 * phi * phi) * l * l;
        let mc = [[m1, m2, m3, m4], [m2, m5, -m4, m6], [m3, -m4, m1, -m2], [m4, m6, -m2, m5]];
        let rf = rho * i / (30.0 * d * d * l);
        let (r1, r2) = (36.0, (3.0 - 15.0 * phi) * l);
        let r3 = (4.0 + 5.0 * phi + 10.0 * phi * phi) * l * l;
        let r4 = (-1.0 - 5.0 * phi + 5.0 * phi * phi) * l * l;
        let rc = [[r1, r2, -r1, r2], [r2, r3, -r2, r4], [-r1, -r2, r1, -r2], [r2, r4, -r2, r3]];
        for r in 0..4 {
            for c in 0..4 {
                let close = |x: f64, y: f64, s: f64| (x - y).abs() <= 1e-12 * s;
                assert!(close(k[r][c], kf * kc[r][c], kf * l * l * 12.0), "K[{r}][{c}]");
                assert!(close(mt[r][c], mf * mc[r][c], mf * 312.0), "Mt[{r}][{c}]");
                assert!(close(mr[r][c], rf * rc[r][c], rf * 36.0), "Mr[{r}][{c}]");
            }
        }
    }

    /// Rigid-body motions produce no elastic forces; G is skew; M and K symmetric.
    #[test]
    fn rigid_body_and_symmetry() {
        let mut el = ShaftElement::cylinder(0.2, 0.06, 0.02, steel());
        el.outer_diameter_right = 0.04;
        el.inner_diameter_right = 0.01;
        let m = el.matrices();
        let l = el.length;
        // translation in x, and rotation about y (x = θy·z, θy const), about x (y = −θx·z)
        let modes: [[f64; 8]; 3] = [
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, l, 0.0, 0.0, 1.0],
            [0.0, 0.0, 1.0, 0.0, 0.0, -l, 1.0, 0.0],
        ];
        let scale = m.stiffness.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        for q in &modes {
            for r in 0..8 {
                let f: f64 = (0..8).map(|c| m.stiffness[r][c] * q[c]).sum();
                assert!(f.abs() < 1e-9 * scale, "K·rigid ≠ 0 at row {r}: {f}");
            }
        }
        for r in 0..8 {
            for c in 0..8 {
                assert_eq!(m.mass[r][c], m.mass[c][r]);
                assert!((m.stiffness[r][c] - m.stiffness[c][r]).abs() <= 1e-12 * scale);
                assert_eq!(m.gyroscopic[r][c], -m.gyroscopic[c][r]);
            }
        }
        // total translational mass
        let mt: f64 = (0..8).map(|r| (0..8).map(|c| modes[0][r] * m.mass[r][c] * modes[0][c]).sum::<f64>()).sum();
        assert!((mt - el.mass()).abs() < 1e-12 * mt);
    }
}
