//! What a fit's residuals say about the fit and about its own σ (issue 25, part 3).
//!
//! A least-squares σ (σ²·(AᵀA)⁻¹) is honest when the residuals are independent, of one
//! scale, and the law fits. A careful analyst checks all three on every fit:
//!
//! - **Outliers.** The RMS against a robust scale s = 1.4826·median|r − median r| (the MAD,
//!   σ for Gaussian noise): a few far points inflate the RMS, not s.
//! - **Correlation.** The lag-1 autocorrelation ρ̂ = Σ rᵢ·rᵢ₋₁ / Σ rᵢ² (white noise: ρ̂ ≈ 0 ±
//!   1/√m), the Durbin–Watson statistic d = Σ(rᵢ − rᵢ₋₁)²/Σ rᵢ² ≈ 2(1 − ρ̂), and the
//!   Wald–Wolfowitz runs test on the residuals' signs (a law that misses the data leaves long
//!   runs of one sign: z well below 0).
//! - **σ for correlated residuals.** When ρ̂ is significant the residuals are modelled as AR(1),
//!   Σᵢⱼ = σ²·ρ̂^|i−j|, and the covariance becomes the sandwich
//!   (AᵀA)⁻¹·AᵀΣA·(AᵀA)⁻¹ (for a mean: σ²/m·(1 + ρ)/(1 − ρ), the effective sample size
//!   m·(1 − ρ)/(1 + ρ)). A regressor that oscillates fast (a 1× cos θ) averages a slow
//!   correlation out, and the sandwich keeps that; a constant does not.
//! - **σ for a noise of changing size** (heavy tails, no correlation): White's sandwich
//!   (AᵀA)⁻¹·Aᵀdiag(rᵢ²)·A·(AᵀA)⁻¹, never narrower than the plain σ (a pickup's trigger jitter gives a
//!   speed error ∝ ω², hundreds of times larger at the top of a coast-down than at its end).
//!
//! The residuals must be in record (time) order.

/// Below this many residuals the statistics are too rough to judge: no check.
pub const MIN_CHECKED: usize = 12;

/// A correlation is significant above this many standard errors 1/√m of ρ̂ (0.13 % one-sided
/// for white noise).
pub const RHO_SIGNIFICANT: f64 = 3.0;

/// Outliers: the RMS above max(1.2, 1 + 5.5/√m) robust scales. For Gaussian noise the ratio
/// RMS/s has a standard deviation of about 1.36/√m (the MAD's variance 1.35σ²/m, the RMS's
/// 0.5σ²/m, positively correlated): 5.5/√m is four of them. Uniform noise gives 0.78,
/// Laplace 1.38, a 5 % contamination at 20σ about 4.
pub const OUTLIER_RATIO_FLOOR: f64 = 1.2;

/// The runs test's z below which the residuals' signs run too long (3σ).
pub const RUNS_Z: f64 = -3.0;

/// The largest ρ the covariance takes (an effective sample size of at least m/2000).
pub const RHO_MAX: f64 = 0.999;

/// The residual diagnostics of one fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualCheck {
    /// Residuals checked (0: too few to check, every flag false).
    pub points: usize,
    /// RMS of the residuals.
    pub rms: f64,
    /// 1.4826·MAD of the residuals about their median.
    pub robust_scale: f64,
    /// Lag-1 autocorrelation ρ̂.
    pub lag1: f64,
    /// Durbin–Watson d (2 for white noise, towards 0 for positive correlation).
    pub durbin_watson: f64,
    /// Wald–Wolfowitz runs test z of the residuals' signs (0 for white noise; ≪ 0: long runs).
    pub runs_z: f64,
    /// The ρ the covariance was widened with: ρ̂ when significant, clamped to `RHO_MAX`, else 0.
    pub rho: f64,
    /// The largest factor by which a coefficient's σ was widened for ρ (1: not widened).
    pub widening: f64,
}

impl ResidualCheck {
    /// The diagnostics of `r` (record order).
    pub fn of(r: &[f64]) -> ResidualCheck {
        let m = r.len();
        let none = ResidualCheck {
            points: 0,
            rms: 0.0,
            robust_scale: 0.0,
            lag1: 0.0,
            durbin_watson: 2.0,
            runs_z: 0.0,
            rho: 0.0,
            widening: 1.0,
        };
        if m < MIN_CHECKED || r.iter().any(|v| !v.is_finite()) {
            return none;
        }
        let ss: f64 = r.iter().map(|v| v * v).sum();
        let rms = (ss / m as f64).sqrt();
        let robust_scale = 1.4826 * mad(r);
        if !(ss > 0.0) {
            return ResidualCheck { points: m, ..none };
        }
        let lag: f64 = r.windows(2).map(|w| w[0] * w[1]).sum();
        let diff: f64 = r.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum();
        let lag1 = lag / ss;
        let rho = if lag1 > RHO_SIGNIFICANT / (m as f64).sqrt() { lag1.min(RHO_MAX) } else { 0.0 };
        ResidualCheck {
            points: m,
            rms,
            robust_scale,
            lag1,
            durbin_watson: diff / ss,
            runs_z: runs_z(r),
            rho,
            widening: 1.0,
        }
    }

    /// The RMS that flags outliers, in robust scales, for `m` residuals.
    pub fn outlier_ratio(m: usize) -> f64 {
        OUTLIER_RATIO_FLOOR.max(1.0 + 5.5 / (m.max(1) as f64).sqrt())
    }

    /// The RMS is larger than the robust scale explains: outliers (or a heavy-tailed noise).
    pub fn outliers(&self) -> bool {
        self.points > 0 && self.rms > Self::outlier_ratio(self.points) * self.robust_scale
    }

    /// The residuals are correlated from sample to sample, or run too long in one sign.
    pub fn correlated(&self) -> bool {
        self.points > 0 && (self.rho > 0.0 || self.runs_z < RUNS_Z)
    }

    /// Widens `covariance` (n×n, row-major: σ²·(AᵀA)⁻¹ of the rows `a`, m×n, whose residuals
    /// these are) for what the residuals show; `std` gets the new square roots and
    /// [`ResidualCheck::widening`] the largest ratio:
    /// - correlated ([`ResidualCheck::rho`] > 0): the AR(1) sandwich (module docs);
    /// - else, heavy-tailed ([`ResidualCheck::outliers`]): White's heteroscedasticity-consistent
    ///   sandwich (AᵀA)⁻¹·Aᵀdiag(rᵢ²)·A·(AᵀA)⁻¹ (a noise whose size changes along the record,
    ///   or outliers).
    ///
    /// No σ comes out narrower than the plain one: where the sandwich's diagonal is smaller, the
    /// plain variance is kept (the sandwich plus a non-negative diagonal, still positive
    /// semi-definite). Nothing changes for white residuals of one scale.
    pub fn widen(&mut self, a: &[f64], residuals: &[f64], covariance: &mut [f64], std: &mut [f64]) {
        let m = self.points;
        let n = std.len();
        if n == 0 || a.len() != m * n || residuals.len() != m || covariance.len() != n * n {
            return;
        }
        let sigma2 = self.rms * self.rms * m as f64 / (m as f64 - n as f64).max(1.0);
        if !(sigma2 > 0.0) {
            return;
        }
        // the middle of the sandwich, Aᵀ·Σ·A / σ² (Σ its model of the residuals' covariance)
        let mut middle = vec![0.0; n * n];
        if self.rho > 0.0 {
            // R·A column by column: (R·x)ᵢ = fᵢ + bᵢ − xᵢ, fᵢ = xᵢ + ρ·fᵢ₋₁, bᵢ = xᵢ + ρ·bᵢ₊₁
            let rho = self.rho;
            let (mut f, mut b) = (vec![0.0; m], vec![0.0; m]);
            for j in 0..n {
                let col = |i: usize| a[i * n + j];
                for i in 0..m {
                    f[i] = col(i) + if i > 0 { rho * f[i - 1] } else { 0.0 };
                }
                for i in (0..m).rev() {
                    b[i] = col(i) + if i + 1 < m { rho * b[i + 1] } else { 0.0 };
                }
                for k in 0..n {
                    middle[k * n + j] = (0..m).map(|i| a[i * n + k] * (f[i] + b[i] - col(i))).sum();
                }
            }
        } else if self.outliers() {
            for k in 0..n {
                for j in 0..n {
                    middle[k * n + j] =
                        (0..m).map(|i| a[i * n + k] * a[i * n + j] * residuals[i] * residuals[i]).sum::<f64>() / sigma2;
                }
            }
        } else {
            return;
        }
        // (AᵀA)⁻¹ = C/σ²: the sandwich (AᵀA)⁻¹·AᵀΣA·(AᵀA)⁻¹ = C·(AᵀΣA/σ²)·C/σ²
        let c = covariance.to_vec();
        let wide: Vec<f64> = (0..n * n)
            .map(|pq| {
                let (p, q) = (pq / n, pq % n);
                let mut s = 0.0;
                for k in 0..n {
                    for l in 0..n {
                        s += c[p * n + k] * middle[k * n + l] * c[l * n + q];
                    }
                }
                s / sigma2
            })
            .collect();
        if wide.iter().any(|v| !v.is_finite()) {
            return;
        }
        // never narrower than the plain σ: the sandwich plus the diagonal it falls short by
        // (a non-negative diagonal keeps the matrix positive semi-definite)
        let mut widening = 1.0f64;
        covariance.copy_from_slice(&wide);
        for p in 0..n {
            let d = p * n + p;
            covariance[d] = wide[d].max(c[d]);
            if c[d] > 0.0 {
                widening = widening.max((covariance[d] / c[d]).sqrt());
            }
            std[p] = covariance[d].max(0.0).sqrt();
        }
        self.widening = widening;
    }

    /// The warnings a careful analyst would write beside the fit `what`; `advice` says what to
    /// try on a misfit (", or try --robust").
    pub fn warnings(&self, what: &str, outlier_advice: &str, misfit_advice: &str) -> Vec<String> {
        let mut out = Vec::new();
        if self.outliers() {
            let widened = if self.rho == 0.0 && self.widening >= 1.05 {
                format!("; σ is widened ×{:.1} to White's heteroscedasticity-consistent covariance", self.widening)
            } else {
                String::new()
            };
            out.push(format!(
                "{what}: the residuals have heavier tails than Gaussian noise: their RMS is {:.1}× their robust \
                 scale (1.4826·MAD), where Gaussian noise gives 1 (± {:.2}). Outliers pull the estimate, and a noise \
                 whose size changes along the record makes the least-squares σ approximate{widened}{outlier_advice}",
                self.rms / self.robust_scale.max(f64::MIN_POSITIVE),
                1.36 / (self.points as f64).sqrt()
            ));
        }
        if self.correlated() {
            let widened = if self.rho > 0.0 && self.widening >= 1.05 {
                format!(
                    "; σ is widened ×{:.1} for residuals correlated as AR(1) with ρ = {:.3} (an effective sample \
                     size of {:.0} of {})",
                    self.widening,
                    self.rho,
                    self.points as f64 * (1.0 - self.rho) / (1.0 + self.rho),
                    self.points
                )
            } else {
                String::new()
            };
            out.push(format!(
                "{what}: the residuals are not white noise: lag-1 correlation {:.3} (white noise: 0 ± {:.3}), \
                 Durbin–Watson {:.3} (white: 2), runs test z = {:.1} (white: 0 ± 1). The law misses part of the \
                 record, or the noise is correlated (a drift, a ripple){widened}{misfit_advice}",
                self.lag1,
                1.0 / (self.points as f64).sqrt(),
                self.durbin_watson,
                self.runs_z
            ));
        }
        out
    }
}

/// median|r − median r|.
fn mad(r: &[f64]) -> f64 {
    let med = median(r.to_vec());
    median(r.iter().map(|v| (v - med).abs()).collect())
}

fn median(mut a: Vec<f64>) -> f64 {
    a.sort_by(f64::total_cmp);
    let n = a.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => a[n / 2],
        _ => 0.5 * (a[n / 2 - 1] + a[n / 2]),
    }
}

/// The Wald–Wolfowitz runs test z of the signs of `r` about its median (zeros left out):
/// (R − μ)/σ, μ = 2n₁n₂/n + 1, σ² = 2n₁n₂(2n₁n₂ − n)/(n²(n − 1)).
fn runs_z(r: &[f64]) -> f64 {
    let med = median(r.to_vec());
    let signs: Vec<bool> = r.iter().filter(|&&v| v != med).map(|&v| v > med).collect();
    let n = signs.len() as f64;
    let n1 = signs.iter().filter(|&&s| s).count() as f64;
    let n2 = n - n1;
    if n1 == 0.0 || n2 == 0.0 || n < 3.0 {
        return 0.0;
    }
    let runs = 1.0 + signs.windows(2).filter(|w| w[0] != w[1]).count() as f64;
    let mu = 2.0 * n1 * n2 / n + 1.0;
    let var = 2.0 * n1 * n2 * (2.0 * n1 * n2 - n) / (n * n * (n - 1.0));
    if var > 0.0 {
        (runs - mu) / var.sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal by Box–Muller.
    fn gauss(seed: &mut u64) -> f64 {
        let (u, v) = (lcg(seed).max(1e-300), lcg(seed));
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }

    /// White noise passes every check; AR(1) noise of ρ = 0.9 is flagged, and the σ of its mean
    /// is widened to the closed form √((1 + ρ)/(1 − ρ)) = 4.36 (within the ρ̂ error: ±10 %).
    #[test]
    fn white_noise_passes_and_ar1_is_widened_to_the_closed_form() {
        let mut seed = 11;
        let w: Vec<f64> = (0..4000).map(|_| gauss(&mut seed)).collect();
        let c = ResidualCheck::of(&w);
        assert!(!c.outliers() && !c.correlated(), "{c:?}");
        assert!((c.durbin_watson - 2.0).abs() < 0.15 && c.runs_z.abs() < 3.0, "{c:?}");
        let mut e = 0.0;
        let ar: Vec<f64> = w
            .iter()
            .map(|&g| {
                e = 0.9 * e + g;
                e
            })
            .collect();
        let mut c = ResidualCheck::of(&ar);
        assert!(c.correlated() && !c.outliers(), "{c:?}");
        // the mean: A = a column of ones, C = σ²/m
        let m = ar.len() as f64;
        let mean = ar.iter().sum::<f64>() / m;
        let r: Vec<f64> = ar.iter().map(|v| v - mean).collect();
        let mut c2 = ResidualCheck::of(&r);
        let s2 = r.iter().map(|v| v * v).sum::<f64>() / (m - 1.0);
        let mut cov = [s2 / m];
        let mut std = [cov[0].sqrt()];
        c2.widen(&vec![1.0; r.len()], &r, &mut cov, &mut std);
        let expect = (1.9f64 / 0.1).sqrt();
        assert!((c2.widening / expect - 1.0).abs() < 0.1, "{} vs {expect}", c2.widening);
        // the widened σ is the finite-sample variance of a mean of AR(1) to rounding
        let rho = c2.rho;
        let n = r.len();
        // Σᵢⱼ ρ^|i−j| = n + 2·Σₖ (n − k)·ρᵏ
        let exact = n as f64 + 2.0 * (1..n).map(|k| (n - k) as f64 * rho.powi(k as i32)).sum::<f64>();
        assert!((std[0] / (s2 * exact / (m * m)).sqrt() - 1.0).abs() < 1e-9, "{} {}", std[0], exact);
        c.widen(&[], &[], &mut [1.0], &mut [1.0]);
        assert_eq!(c.widening, 1.0, "mismatched rows leave it alone");
    }

    /// A line through noise whose σ grows 30× along the record (a pickup's jitter on a
    /// coast-down): flagged as heavy-tailed, and the slope's σ widened to the exact
    /// heteroscedastic covariance (AᵀA)⁻¹·Aᵀdiag(σᵢ²)·A·(AᵀA)⁻¹ within 10 % (White's estimate
    /// from 4 000 residuals).
    #[test]
    fn a_noise_of_growing_size_widens_to_the_exact_covariance() {
        let mut seed = 5;
        let m = 4000;
        let x: Vec<f64> = (0..m).map(|i| i as f64 / m as f64).collect();
        let sd: Vec<f64> = x.iter().map(|&x| 0.01 + 0.3 * x.powi(4)).collect();
        let a: Vec<f64> = x.iter().flat_map(|&x| [1.0, x]).collect();
        let b: Vec<f64> = x.iter().zip(&sd).map(|(&x, &s)| 1.0 + 2.0 * x + s * gauss(&mut seed)).collect();
        let mut f = crate::identify::linear_least_squares("line", &a, 2, &b).unwrap();
        let plain = f.std[1];
        let c = f.check_residuals(&a);
        assert!(c.outliers() && !c.correlated(), "{c:?}");
        // the exact covariance of the slope
        let (s0, s1, s2) = x.iter().fold((0.0, 0.0, 0.0), |(p, q, r), &x| (p + 1.0, q + x, r + x * x));
        let det = s0 * s2 - s1 * s1;
        let inv = [s2 / det, -s1 / det, -s1 / det, s0 / det];
        let g: Vec<f64> = x.iter().map(|&x| inv[2] + inv[3] * x).collect();
        let exact = g.iter().zip(&sd).map(|(g, s)| g * g * s * s).sum::<f64>().sqrt();
        assert!((f.std[1] / exact - 1.0).abs() < 0.1, "{} vs exact {exact} (plain {plain})", f.std[1]);
        assert!(c.widening > 1.3 && (c.widening - f.std[1] / plain).abs() < 1e-9, "{c:?}");
        assert!(c.warnings("line", "", "")[0].contains("White's"), "{:?}", c.warnings("line", "", ""));
    }

    /// 5 % of points 20σ out are outliers; a sine's residuals (a misfit) run long.
    #[test]
    fn outliers_and_a_misfit_are_flagged() {
        let mut seed = 3;
        let r: Vec<f64> = (0..1000).map(|i| gauss(&mut seed) + if i % 20 == 7 { 20.0 } else { 0.0 }).collect();
        let c = ResidualCheck::of(&r);
        assert!(c.outliers(), "{c:?}");
        assert!(c.warnings("fit", "; try --robust", "")[0].contains("try --robust"));
        let s: Vec<f64> = (0..1000).map(|i| (i as f64 * 0.01).sin() + 0.1 * gauss(&mut seed)).collect();
        let c = ResidualCheck::of(&s);
        assert!(c.correlated() && c.runs_z < -10.0, "{c:?}");
        // too few to judge
        assert_eq!(ResidualCheck::of(&[1.0, -1.0, 3.0]).points, 0);
    }
}
