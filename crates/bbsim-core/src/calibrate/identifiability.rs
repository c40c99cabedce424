//! What the observations fix at the optimum: the parameters' one-σ uncertainties from
//! (JᵀJ)⁻¹ of the normalised Jacobian (the tolerances taken as the observations' one σ), its
//! singular values and the parameter combinations they leave free, and per parameter whether
//! its column is about zero or it sits at a bound.

use super::eigen::symmetric_eigen;

/// A direction of the normalised parameters that the observations hardly change.
#[derive(Debug, Clone, PartialEq)]
pub struct LooseDirection {
    pub singular_value: f64,
    /// Unit vector over the parameters (normalised units).
    pub direction: Vec<f64>,
    /// The parameters with a component of at least 0.3 in it.
    pub parameters: Vec<usize>,
}

/// The identifiability at the optimum.
#[derive(Debug, Clone, PartialEq)]
pub struct Identifiability {
    /// Singular values of the normalised Jacobian, descending.
    pub singular_values: Vec<f64>,
    /// The right singular vectors (`directions[k]` belongs to `singular_values[k]`).
    pub directions: Vec<Vec<f64>>,
    /// One σ of each normalised parameter; `None` when a loose direction involves it.
    pub sigma_u: Vec<Option<f64>>,
    /// Correlation of the normalised parameters (row-major), `None` where a σ is.
    pub correlation: Vec<Option<f64>>,
    pub loose: Vec<LooseDirection>,
    /// ‖column j‖ of the Jacobian: how many tolerances the whole range of j moves the
    /// observations (root sum of squares).
    pub column_norms: Vec<f64>,
    /// Parameters whose column is about zero (no effect on any observation).
    pub no_effect: Vec<usize>,
    /// Parameters at (within 1e-6 of) a bound.
    pub at_bound: Vec<usize>,
}

/// Singular values below this (tolerances per whole range) leave their direction free: moving
/// the combination over its whole range changes the observations by less than 1/20 tolerance.
pub const LOOSE: f64 = 0.05;

/// The analysis of the normalised Jacobian `jac` (m × n, row-major) at `u`.
pub fn identifiability(jac: &[f64], m: usize, n: usize, u: &[f64]) -> Identifiability {
    let mut a = vec![0.0; n * n];
    for i in 0..m {
        for j in 0..n {
            for k in 0..n {
                a[j * n + k] += jac[i * n + j] * jac[i * n + k];
            }
        }
    }
    let (values, vectors) = symmetric_eigen(&a, n);
    let singular_values: Vec<f64> = values.iter().map(|l| l.max(0.0).sqrt()).collect();
    let smax = singular_values.first().copied().unwrap_or(0.0);
    let is_loose = |s: f64| s < LOOSE || s < 1e-8 * smax;
    let loose: Vec<LooseDirection> = singular_values
        .iter()
        .zip(&vectors)
        .filter(|(s, _)| is_loose(**s))
        .map(|(s, v)| LooseDirection {
            singular_value: *s,
            direction: v.clone(),
            parameters: (0..n).filter(|&j| v[j].abs() >= 0.3).collect(),
        })
        .collect();
    // covariance in u over the determined directions; a parameter in a loose one has none
    let mut cov = vec![0.0; n * n];
    for (s, v) in singular_values.iter().zip(&vectors) {
        if !is_loose(*s) {
            for j in 0..n {
                for k in 0..n {
                    cov[j * n + k] += v[j] * v[k] / (s * s);
                }
            }
        }
    }
    let undetermined: Vec<bool> =
        (0..n).map(|j| singular_values.iter().zip(&vectors).any(|(s, v)| is_loose(*s) && v[j].abs() >= 0.1)).collect();
    let sigma_u: Vec<Option<f64>> =
        (0..n).map(|j| (!undetermined[j]).then(|| cov[j * n + j].sqrt()).filter(|x| x.is_finite())).collect();
    let correlation = (0..n * n)
        .map(|jk| {
            let (j, k) = (jk / n, jk % n);
            match (sigma_u[j], sigma_u[k]) {
                (Some(a), Some(b)) if a > 0.0 && b > 0.0 => Some(cov[jk] / (a * b)),
                _ => None,
            }
        })
        .collect();
    let column_norms: Vec<f64> = (0..n).map(|j| (0..m).map(|i| jac[i * n + j].powi(2)).sum::<f64>().sqrt()).collect();
    let cmax = column_norms.iter().copied().fold(0.0, f64::max);
    let no_effect = (0..n).filter(|&j| column_norms[j] < LOOSE || column_norms[j] < 1e-8 * cmax).collect();
    let at_bound = (0..n).filter(|&j| u[j] <= 1e-6 || u[j] >= 1.0 - 1e-6).collect();
    Identifiability {
        singular_values,
        directions: vectors,
        sigma_u,
        correlation,
        loose,
        column_norms,
        no_effect,
        at_bound,
    }
}

#[cfg(test)]
mod tests {
    /// Two columns equal (the parameters enter as a sum) and a zero column: one loose
    /// direction over the pair, the third flagged as without effect.
    #[test]
    fn a_pair_and_a_dead_parameter_are_named() {
        let jac = [1.0, 1.0, 0.0, 2.0, 2.0, 0.0, 0.5, 0.5, 0.0];
        let id = super::identifiability(&jac, 3, 3, &[0.5, 0.5, 0.5]);
        assert_eq!(id.no_effect, vec![2]);
        assert_eq!(id.loose.len(), 2);
        assert!(id.loose.iter().any(|l| l.parameters == vec![0, 1]), "{:?}", id.loose);
        assert!(id.sigma_u.iter().all(|s| s.is_none()));
    }
}
