//! Linear least squares with the estimate's covariance, on faer's QR factorisation.

use faer::Mat;

use super::{IdentifyError, ResidualCheck};

/// The solution of min ‖A·x − b‖₂ and what it says about its own accuracy.
#[derive(Debug, Clone, PartialEq)]
pub struct LeastSquares {
    /// The coefficients x.
    pub coefficients: Vec<f64>,
    /// One standard deviation of each coefficient: √diag(σ²·(AᵀA)⁻¹), σ² = ‖r‖²/(m − n).
    pub std: Vec<f64>,
    /// The covariance σ²·(AᵀA)⁻¹, row-major n×n.
    pub covariance: Vec<f64>,
    /// Residuals r = b − A·x, one per row.
    pub residuals: Vec<f64>,
    /// RMS of the residuals, √(‖r‖²/m).
    pub rms: f64,
}

impl LeastSquares {
    /// Checks the residuals (record order) and widens the covariance and σ for their
    /// correlation ([`ResidualCheck::widen`]); `a` is the m×n design the fit was made with.
    pub fn check_residuals(&mut self, a: &[f64]) -> ResidualCheck {
        let mut c = ResidualCheck::of(&self.residuals);
        c.widen(a, &self.residuals, &mut self.covariance, &mut self.std);
        c
    }
}

/// Solves min ‖A·x − b‖₂ for the m×n matrix `a` (row-major) by QR; `what` names the fit in
/// errors. Needs m > n (so that σ² is defined) and A of full column rank.
pub fn linear_least_squares(what: &str, a: &[f64], n: usize, b: &[f64]) -> Result<LeastSquares, IdentifyError> {
    let m = b.len();
    assert_eq!(a.len(), m * n, "A is m×n");
    if m <= n {
        return Err(IdentifyError::TooFewPoints { what: what.into(), needed: n + 1, got: m });
    }
    if a.iter().chain(b).any(|v| !v.is_finite()) {
        return Err(IdentifyError::Degenerate { what: what.into(), why: "a sample is not finite".into() });
    }
    // column scaling: the conditioning of R is then that of the problem, not of the units
    let scale: Vec<f64> = (0..n)
        .map(|j| (0..m).map(|i| a[i * n + j] * a[i * n + j]).sum::<f64>().sqrt())
        .map(|s| if s > 0.0 { s } else { 1.0 })
        .collect();
    let am = Mat::from_fn(m, n, |i, j| a[i * n + j] / scale[j]);
    let qr = am.qr();
    let r = qr.R();
    let rmax = (0..n).map(|j| r[(j, j)].abs()).fold(0.0f64, f64::max);
    if let Some(j) = (0..n).find(|&j| r[(j, j)].abs().is_nan() || r[(j, j)].abs() <= 1e-12 * rmax) {
        return Err(IdentifyError::Degenerate {
            what: what.into(),
            why: format!("column {j} of the design matrix is a combination of the others"),
        });
    }
    // x = R⁻¹ Qᵀ b
    let q = qr.compute_thin_Q();
    let qtb: Vec<f64> = (0..n).map(|j| (0..m).map(|i| q[(i, j)] * b[i]).sum()).collect();
    let mut y = qtb.clone();
    for j in (0..n).rev() {
        let mut s = y[j];
        for k in j + 1..n {
            s -= r[(j, k)] * y[k];
        }
        y[j] = s / r[(j, j)];
    }
    let coefficients: Vec<f64> = (0..n).map(|j| y[j] / scale[j]).collect();
    let residuals: Vec<f64> =
        (0..m).map(|i| b[i] - (0..n).map(|j| a[i * n + j] * coefficients[j]).sum::<f64>()).collect();
    let ss: f64 = residuals.iter().map(|r| r * r).sum();
    let sigma2 = ss / (m - n) as f64;
    // (AᵀA)⁻¹ = S⁻¹ R⁻¹ R⁻ᵀ S⁻¹: invert R by back substitution
    let mut rinv = vec![0.0; n * n];
    for c in 0..n {
        for j in (0..=c).rev() {
            let mut s = if j == c { 1.0 } else { 0.0 };
            for k in j + 1..=c {
                s -= r[(j, k)] * rinv[k * n + c];
            }
            rinv[j * n + c] = s / r[(j, j)];
        }
    }
    let mut covariance = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let s: f64 = (0..n).map(|k| rinv[i * n + k] * rinv[j * n + k]).sum();
            covariance[i * n + j] = sigma2 * s / (scale[i] * scale[j]);
        }
    }
    let std = (0..n).map(|i| covariance[i * n + i].max(0.0).sqrt()).collect();
    Ok(LeastSquares { coefficients, std, covariance, residuals, rms: (ss / m as f64).sqrt() })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight line through noisy points: the coefficients within their stated standard
    /// deviations (3σ), the standard deviation of the slope against the closed form
    /// σ/√Σ(x − x̄)².
    #[test]
    fn straight_line_with_its_uncertainty() {
        let mut seed = 7u64;
        let mut noise = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.2
        };
        let xs: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let a: Vec<f64> = xs.iter().flat_map(|&x| [1.0, x]).collect();
        let b: Vec<f64> = xs.iter().map(|&x| 2.0 + 3.0 * x + noise()).collect();
        let f = linear_least_squares("line", &a, 2, &b).unwrap();
        assert!((f.coefficients[0] - 2.0).abs() < 3.0 * f.std[0], "{f:?}");
        assert!((f.coefficients[1] - 3.0).abs() < 3.0 * f.std[1], "{f:?}");
        let xm = xs.iter().sum::<f64>() / 50.0;
        let sxx: f64 = xs.iter().map(|x| (x - xm) * (x - xm)).sum();
        let sigma = (f.residuals.iter().map(|r| r * r).sum::<f64>() / 48.0).sqrt();
        assert!(
            (f.std[1] - sigma / sxx.sqrt()).abs() < 1e-12 * f.std[1].max(1.0),
            "{} vs {}",
            f.std[1],
            sigma / sxx.sqrt()
        );
    }

    #[test]
    fn degenerate_and_short_data_are_errors() {
        let a = [1.0, 2.0, 1.0, 2.0, 1.0, 2.0];
        assert!(matches!(linear_least_squares("c", &a, 2, &[1.0, 2.0, 3.0]), Err(IdentifyError::Degenerate { .. })));
        assert!(matches!(linear_least_squares("c", &[1.0, 2.0], 2, &[1.0]), Err(IdentifyError::TooFewPoints { .. })));
    }
}
