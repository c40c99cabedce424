//! Standard normal samples for the identification tests: Box–Muller on a 64-bit LCG
//! (deterministic, no dependency). Also included by crates/bbsim-cli/tests/identify_geometry.rs.

use std::f64::consts::TAU;

/// A deterministic source of N(0, 1) samples; the seed is the LCG state.
pub struct Gauss(pub u64);

impl Gauss {
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// One standard normal sample.
    pub fn next(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (TAU * v).cos()
    }
}
