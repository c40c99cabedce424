//! What a rotor's dense matrices cost before any of them is allocated: the memory of its
//! assembly and modal reduction (a drop's setup, `modes`, `campbell`), and the time of a drop's
//! setup, from the number of degrees of freedom. The reduction is dense: memory grows as DOF²,
//! time as about DOF³ (one symmetric eigenproblem per reduction, one more for modal shaft
//! damping, and the modal damping's sum over the modes).

use super::{Rotor, RotorKind, ShaftDamping};
use crate::error::AnalysisError;

// Measured 2025-12-25 on the project's development machine (2 cores, x86-64 without
// `target-cpu`, so SSE2; 23 GB; release build; a concurrent build on the other core), on the thesis
// rig with its first [[shaft]] entry cut into 80 … 1 000 elements (388 … 4 068 DOF), the
// minimum of three runs (one at 3 108 and 4 068 DOF), by a scratch example timing
// `symmetric_generalized_eigen` and the assembly with and without modal damping:
//
//   DOF                        708    1 028   1 348   1 668   1 988   2 308   3 108   4 068
//   eigenproblem, s           0.17    0.56    1.34    2.47    4.35    7.84    20.8    56.9
//   modal damping's sum, s    0.09    0.40    1.00    1.48    4.12    4.98    16.9    23.3
//
// fitted as c·(n/1000)^p by least squares on the logarithms over those eight sizes (within 10 %
// of each from 1 000 DOF up, 20 % below). The whole setup of the rig (modal damping: two
// eigenproblems and the sum) is then 1.5 s at 1 028 DOF, 21 s at 2 308, 137 s at 4 068 (that
// last one measured; it was 268 s before the sum was ordered by columns). Memory: the peak
// address space (VmPeak, what `ulimit -v` limits) was 85, 262 and 615 MB at 708, 1 348 and
// 2 308 DOF, about 100 bytes per DOF² at the larger sizes; the estimate keeps a margin.

/// Seconds of one generalised symmetric eigenproblem (shift-inverted Cholesky form, implicit QR)
/// of 1 000 DOF: `EIGEN_S · (n/1000)^EIGEN_POWER`.
pub const EIGEN_S: f64 = 0.50;
/// Exponent of the eigenproblem's time.
pub const EIGEN_POWER: f64 = 3.30;
/// Seconds of the modal damping's sum M Φ diag(d) Φᵀ M at 1 000 DOF.
pub const MODAL_SUM_S: f64 = 0.34;
/// Exponent of the modal sum's time.
pub const MODAL_SUM_POWER: f64 = 3.25;
/// Peak memory per DOF², bytes: 16 dense n×n matrices of f64 at once (the assembled M, K, C, G
/// and their embedding, the eigenproblem's factor, its two triangular solves, eigenvectors);
/// 100 were measured.
pub const BYTES_PER_DOF2: f64 = 128.0;
/// Memory the setup needs besides its matrices, bytes (15 MB were measured for a small rotor).
pub const BASE_BYTES: f64 = 64e6;

/// The estimated cost of a rotor's setup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SetupCost {
    /// Degrees of freedom assembled (4 per node, 2 per pedestal).
    pub dof: usize,
    /// Shaft elements (layers not counted: they add no node).
    pub elements: usize,
    /// Seconds of the shaft's modal damping's eigenproblem; 0 without modal damping.
    pub damping_eigen_s: f64,
    /// Seconds of the shaft's modal damping's sum over the modes; 0 without.
    pub damping_sum_s: f64,
    /// Seconds of the modal reduction's eigenproblem; 0 for a rigid rotor.
    pub reduction_s: f64,
    /// Peak memory of the assembly and reduction, bytes.
    pub bytes: f64,
}

impl SetupCost {
    /// The cost of assembling and reducing `rotor`.
    pub fn of(rotor: &Rotor) -> SetupCost {
        // 4 DOF per node (x, y, θx, θy: the assembly's DOF_PER_NODE, not imported from it,
        // which imports this)
        let ns = rotor.n_nodes() * 4;
        let dof = ns + 2 * rotor.pedestals.len();
        let eigen = |n: usize| EIGEN_S * (n as f64 / 1000.0).powf(EIGEN_POWER);
        let sum = |n: usize| MODAL_SUM_S * (n as f64 / 1000.0).powf(MODAL_SUM_POWER);
        let (damping_eigen_s, damping_sum_s) = match rotor.damping {
            ShaftDamping::None | ShaftDamping::Rayleigh { .. } => (0.0, 0.0),
            ShaftDamping::Modal { .. } => (eigen(ns), sum(ns)),
            ShaftDamping::Supported { .. } => (eigen(dof), sum(dof)),
        };
        let reduction_s = match rotor.kind {
            RotorKind::Flexible => eigen(dof),
            RotorKind::Rigid => 0.0,
        };
        let bytes = BYTES_PER_DOF2 * (dof as f64).powi(2) + BASE_BYTES;
        SetupCost { dof, elements: rotor.elements.len(), damping_eigen_s, damping_sum_s, reduction_s, bytes }
    }

    /// Estimated seconds of the whole setup.
    pub fn seconds(&self) -> f64 {
        self.damping_eigen_s + self.damping_sum_s + self.reduction_s
    }

    /// The shares of the setup's time done after the shaft's modal damping's eigenproblem and
    /// after its modal sum (the rest is the reduction): where a progress report splits the work.
    pub fn shares(&self) -> [f64; 2] {
        let t = self.seconds();
        if t > 0.0 {
            [self.damping_eigen_s / t, (self.damping_eigen_s + self.damping_sum_s) / t]
        } else {
            [0.0, 0.0]
        }
    }

    /// Asks the allocator for the estimated peak memory at once and gives it back, so that a
    /// rotor too large for the memory there is (a `ulimit -v`, or more than the machine has) is
    /// an error here, naming its size, and not a failed allocation inside the linear algebra,
    /// which cannot report one. Nothing is written to the memory: it costs no time.
    pub fn reserve(&self) -> Result<(), AnalysisError> {
        let mut probe: Vec<u8> = Vec::new();
        let bytes =
            if self.bytes.is_finite() && self.bytes < isize::MAX as f64 { self.bytes as usize } else { usize::MAX };
        probe.try_reserve_exact(bytes).map_err(|_| AnalysisError::TooLarge {
            dof: self.dof,
            elements: self.elements,
            bytes: self.bytes,
        })
    }
}
