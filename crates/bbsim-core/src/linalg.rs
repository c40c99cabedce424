//! Dense linear-algebra helpers on faer matrices.

use faer::linalg::solvers::Llt;
use faer::{Mat, MatRef, Side};

use crate::error::AnalysisError;
use crate::progress::Progress;

/// Cholesky factor of a mass matrix; a failure names the first DOF without positive mass.
pub fn mass_cholesky(m: MatRef<'_, f64>) -> Result<Llt<f64>, AnalysisError> {
    m.llt(Side::Lower).map_err(|_| {
        let dof = (0..m.nrows()).find(|&i| m[(i, i)] <= 0.0).unwrap_or(0);
        AnalysisError::SingularMass { dof, node: dof / 4 }
    })
}

/// Mass-normalised solution of the symmetric generalised eigenproblem K φ = ω² M φ
/// (M symmetric positive definite): eigenvalues ω² ascending and Φ with Φᵀ M Φ = I.
///
/// Solved in shift-inverted form, (K + σM)⁻¹ M φ = φ/(ω² + σ) with σ = 1e-8·max(Kᵢᵢ/Mᵢᵢ), so
/// that the absolute error of ω² is about ε·σ rather than ε·ω²_max: the low modes of a finely
/// meshed shaft keep full relative accuracy. Falls back to the M-Cholesky form when K + σM is
/// not positive definite (negative stiffness).
pub fn symmetric_generalized_eigen(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
) -> Result<(Vec<f64>, Mat<f64>), AnalysisError> {
    crate::progress::unreported(|p| symmetric_generalized_eigen_with(k, m, p))
}

/// Shares of [`symmetric_generalized_eigen`]'s time done after its factorisation and
/// triangular solves, and after the symmetric eigenproblem (the rest: the back-substitution),
/// measured with `model::rotor::setup_cost`'s times: 0.29 and 0.91 at 708 DOF, 0.13–0.15 and
/// 0.94–0.96 from 2 308 to 4 068 DOF, where the time is long enough to show.
const EIGEN_STEPS: [f64; 2] = [0.15, 0.95];

/// [`symmetric_generalized_eigen`], reporting the fraction done to `progress` between its steps.
pub fn symmetric_generalized_eigen_with(
    k: MatRef<'_, f64>,
    m: MatRef<'_, f64>,
    progress: &mut Progress<'_>,
) -> Result<(Vec<f64>, Mat<f64>), AnalysisError> {
    let n = m.nrows();
    let mass_llt = mass_cholesky(m)?;
    let ratio = (0..n).map(|i| k[(i, i)].abs() / m[(i, i)]).fold(0.0f64, f64::max);
    let sigma = 1e-8 * ratio.max(1e-300);
    let b = Mat::from_fn(n, n, |i, j| k[(i, j)] + sigma * m[(i, j)]);
    if let Ok(b_llt) = b.llt(Side::Lower) {
        let l = b_llt.L();
        let mut x = m.to_owned();
        l.solve_lower_triangular_in_place(x.as_mut());
        let mut a = x.transpose().to_owned();
        l.solve_lower_triangular_in_place(a.as_mut());
        symmetrise(&mut a);
        progress.set(EIGEN_STEPS[0]);
        let (mu, u) = symmetric_eigen(a.as_ref())?;
        progress.set(EIGEN_STEPS[1]);
        // μ ascending ⇒ ω² = 1/μ − σ descending: reverse
        let mut phi = u;
        l.transpose().solve_upper_triangular_in_place(phi.as_mut());
        let mut w2 = Vec::with_capacity(n);
        let mut out = Mat::<f64>::zeros(n, n);
        for (col, i) in (0..n).rev().enumerate() {
            let mu_i = mu[i].max(f64::MIN_POSITIVE);
            w2.push(1.0 / mu_i - sigma);
            // Φᵀ B Φ = I ⇒ Φᵀ M Φ = μ: rescale to unit modal mass
            let s = 1.0 / mu_i.sqrt();
            for r in 0..n {
                out[(r, col)] = phi[(r, i)] * s;
            }
        }
        progress.set(1.0);
        return Ok((w2, out));
    }
    let l = mass_llt.L();
    // A = L⁻¹ K L⁻ᵀ
    let mut x = k.to_owned();
    l.solve_lower_triangular_in_place(x.as_mut());
    let mut a = x.transpose().to_owned();
    l.solve_lower_triangular_in_place(a.as_mut());
    symmetrise(&mut a);
    progress.set(EIGEN_STEPS[0]);
    let (w, mut phi) = symmetric_eigen(a.as_ref())?;
    progress.set(EIGEN_STEPS[1]);
    l.transpose().solve_upper_triangular_in_place(phi.as_mut());
    progress.set(1.0);
    Ok((w, phi))
}

fn symmetrise(a: &mut Mat<f64>) {
    for i in 0..a.nrows() {
        for j in 0..i {
            let v = 0.5 * (a[(i, j)] + a[(j, i)]);
            a[(i, j)] = v;
            a[(j, i)] = v;
        }
    }
}

/// Eigenvalues (ascending) and orthonormal eigenvectors of a symmetric matrix (lower triangle read).
///
/// faer's divide-and-conquer tridiagonal solver (used from n = 128 up by default) lost accuracy
/// here (relative residuals of 1e-8 instead of 1e-15 on stiffness matrices); the implicit QR
/// path is forced for every size. `tests/rotor_closed_forms.rs` checks the residual.
pub fn symmetric_eigen(a: MatRef<'_, f64>) -> Result<(Vec<f64>, Mat<f64>), AnalysisError> {
    use faer::diag::Diag;
    use faer::dyn_stack::{MemBuffer, MemStack};
    use faer::linalg::evd::{self, ComputeEigenvectors, SelfAdjointEvdParams};
    use faer::{Auto, Par};
    let n = a.nrows();
    let params =
        SelfAdjointEvdParams { recursion_threshold: usize::MAX, ..<SelfAdjointEvdParams as Auto<f64>>::auto() };
    let mut u = Mat::<f64>::zeros(n, n);
    let mut s = Diag::<f64>::zeros(n);
    let mut buf =
        MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, params.into()));
    evd::self_adjoint_evd(a, s.as_mut(), Some(u.as_mut()), Par::Seq, MemStack::new(&mut buf), params.into())
        .map_err(|_| AnalysisError::EigenNoConvergence { what: "symmetric eigenproblem" })?;
    let w = (0..n).map(|i| s.column_vector()[i]).collect();
    Ok((w, u))
}

/// Tᵀ A T.
pub fn congruence(t: MatRef<'_, f64>, a: MatRef<'_, f64>) -> Mat<f64> {
    let at = a * t;
    t.transpose() * at
}

/// Copy of a row-major fixed array into a matrix.
pub fn mat_from<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> Mat<f64> {
    Mat::from_fn(R, C, |i, j| a[i][j])
}

/// Balances a square matrix in place by a diagonal similarity A ← D⁻¹ A D with D a power of
/// two per row (Parlett & Reinsch 1969, the scaling step of LAPACK's `gebal`), so that each
/// row and column have comparable norms; returns D. Eigenvalues are unchanged, eigenvectors
/// of the original are x = D y.
pub fn balance(a: &mut Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    const RADIX: f64 = 2.0;
    loop {
        let mut done = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut cc = c;
            let mut rr = r;
            while cc < rr / RADIX {
                cc *= RADIX;
                rr /= RADIX;
                f *= RADIX;
            }
            while cc >= rr * RADIX {
                cc /= RADIX;
                rr *= RADIX;
                f /= RADIX;
            }
            if (cc + rr) < 0.95 * s {
                done = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                }
                for j in 0..n {
                    a[(j, i)] *= f;
                }
            }
        }
        if done {
            return d;
        }
    }
}
