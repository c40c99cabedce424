//! The velocity rows of a second-order system's approximate Jacobian, at its position and
//! velocity columns, as diagonals plus rank-one terms: the structure a large modal rotor has
//! once its own coupling is left to the explicit part (issue 23, part 4).
//!
//! On mass-normalised undamped modes the rotor's ∂q̈/∂q = −M⁻¹K and ∂q̈/∂q̇ = −M⁻¹(C + ΩG)
//! are a diagonal (ω_i² and the modal damping) and a dense remainder: the gyroscopic coupling
//! and the off-diagonal damping and cross-coupled stiffness of seals and supports. What is
//! stiff is the diagonal and the contacts and actuators, each a force at a node read from
//! the position there: u·pᵀ with u = M⁻¹Φᵀ at the node and p a combination of Φ's rows. A
//! W-method keeps its order, and its embedded error estimate its meaning, for any
//! approximation of the Jacobian ([`super::RosW`]), so the dense remainder may be left out: a
//! poor approximation would show as smaller steps, never as an error that is not controlled.
//! Measured on ROSS's compressor at 30 kHz (128 modes; BENCHMARKS.md), where the remainder is
//! not small (the seals' damping, ‖N_v‖₂ = 9.1e3 1/s, hγ·‖N_v‖₂ ≈ 0.4 at 0.1 ms), the steps
//! do not change (44 536 against 44 495).

/// Ã_vq = diag(`dq`) + Σ u_j·p_jᵀ over the position terms, Ã_vv = diag(`dv`) + Σ u_j·p_jᵀ over
/// the velocity terms, for m velocity rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SecondOrderBlock {
    m: usize,
    /// Diagonal of ∂q̈/∂q (1/s²).
    pub dq: Vec<f64>,
    /// Diagonal of ∂q̈/∂q̇ (1/s).
    pub dv: Vec<f64>,
    /// The rank-one terms' u (row-major, one row of m per term).
    u: Vec<f64>,
    /// The rank-one terms' p (row-major, one row of m per term).
    p: Vec<f64>,
    /// Per term: at the velocity columns (true) or the position columns.
    velocity: Vec<bool>,
}

impl SecondOrderBlock {
    /// Empties the block for m rows (keeps the buffers).
    pub fn clear(&mut self, m: usize) {
        self.m = m;
        self.dq.clear();
        self.dq.resize(m, 0.0);
        self.dv.clear();
        self.dv.resize(m, 0.0);
        self.u.clear();
        self.p.clear();
        self.velocity.clear();
    }

    /// Number of velocity rows.
    pub fn rows(&self) -> usize {
        self.m
    }

    /// Number of rank-one terms.
    pub fn terms(&self) -> usize {
        self.velocity.len()
    }

    /// Adds u·pᵀ at the position (`velocity` false) or velocity columns.
    pub fn push(&mut self, u: &[f64], velocity: bool, p: &[f64]) {
        debug_assert!(u.len() == self.m && p.len() == self.m);
        self.u.extend_from_slice(u);
        self.p.extend_from_slice(p);
        self.velocity.push(velocity);
    }

    /// Term j: (u, p, at the velocity columns).
    pub fn term(&self, j: usize) -> (&[f64], &[f64], bool) {
        let m = self.m;
        (&self.u[j * m..(j + 1) * m], &self.p[j * m..(j + 1) * m], self.velocity[j])
    }

    /// Adds Ã_vq·x (the position terms and `dq`) to `out` (both of length m).
    pub fn add_position_product(&self, x: &[f64], out: &mut [f64]) {
        for ((o, d), xi) in out.iter_mut().zip(&self.dq).zip(x) {
            *o += d * xi;
        }
        for j in 0..self.terms() {
            let (u, p, velocity) = self.term(j);
            if velocity {
                continue;
            }
            let s: f64 = p.iter().zip(x).map(|(a, b)| a * b).sum();
            if s != 0.0 {
                for (o, ui) in out.iter_mut().zip(u) {
                    *o += ui * s;
                }
            }
        }
    }
}
