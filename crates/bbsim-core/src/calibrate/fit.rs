//! The fit in the normalised parameters u ∈ [0, 1]ⁿ (each parameter's bounded range, log for a
//! log scale) of the normalised residuals r_i = (sim_i − target_i)/tol_i, minimising ½‖r‖².
//!
//! - Levenberg–Marquardt (the default; a short hand-written one, no crate): forward
//!   finite-difference Jacobians of step `h` (backward at the upper bound), the damped normal
//!   equations (JᵀJ + λ·diag(JᵀJ))·δ = −Jᵀr solved on the free parameters (a parameter at a
//!   bound whose gradient pushes it out is held there), the step shortened to at most
//!   [`MAX_STEP`] of any range and clamped into the box; λ ÷ 10 on a decrease, × 10 otherwise.
//! - Nelder–Mead: the standard simplex (reflection 1, expansion 2, contraction ½, shrink ½)
//!   clamped into the box, for observations too rough for derivatives.
//!
//! Evaluations are asked for in batches (a Jacobian's columns at once) from the caller, who
//! runs them in parallel and keeps the journal; the results come back in batch order, so the
//! fit is the same bit for bit however the batch is run.

use super::spec::{FitSettings, Method};

/// Residual vectors of a batch of u vectors (`None`: the evaluation failed).
pub type Batch<'a> = dyn FnMut(&[Vec<f64>]) -> Vec<Option<Vec<f64>>> + 'a;

/// One iteration of the fit, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    pub evaluations: usize,
    /// ½‖r‖² at the accepted point.
    pub cost: f64,
    pub lambda: f64,
}

/// The fit's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOutcome {
    pub start_u: Vec<f64>,
    pub start_residuals: Vec<f64>,
    pub u: Vec<f64>,
    pub residuals: Vec<f64>,
    /// The normalised Jacobian ∂r_i/∂u_j at `u`, row-major (observations × parameters).
    pub jacobian: Vec<f64>,
    pub evaluations: usize,
    pub iterations: Vec<Iteration>,
    /// Why the fit stopped.
    pub stop: String,
    /// Finite-difference columns that could not be evaluated (set to 0).
    pub warnings: Vec<String>,
}

/// The largest change of a normalised parameter in one Levenberg–Marquardt step.
pub const MAX_STEP: f64 = 0.2;

fn cost(r: &[f64]) -> f64 {
    0.5 * r.iter().map(|x| x * x).sum::<f64>()
}

struct Counter<'a, 'b> {
    eval: &'a mut Batch<'b>,
    count: usize,
}

impl Counter<'_, '_> {
    fn run(&mut self, us: &[Vec<f64>]) -> Vec<Option<Vec<f64>>> {
        self.count += us.len();
        (self.eval)(us)
    }
}

/// The Jacobian at `u` (residuals `r`), row-major m × n.
fn jacobian(c: &mut Counter, u: &[f64], r: &[f64], h: f64, warnings: &mut Vec<String>) -> Vec<f64> {
    let (n, m) = (u.len(), r.len());
    let steps: Vec<f64> = u.iter().map(|&x| if x + h <= 1.0 { h } else { -h }).collect();
    let pts: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let mut p = u.to_vec();
            p[j] = (p[j] + steps[j]).clamp(0.0, 1.0);
            p
        })
        .collect();
    let res = c.run(&pts);
    let mut jac = vec![0.0; m * n];
    for (j, rj) in res.into_iter().enumerate() {
        let dj = pts[j][j] - u[j];
        match rj {
            Some(rj) if rj.len() == m && dj != 0.0 => {
                for i in 0..m {
                    jac[i * n + j] = (rj[i] - r[i]) / dj;
                }
            }
            _ => warnings
                .push(format!("parameter {}: its finite difference could not be evaluated (column set to 0)", j + 1)),
        }
    }
    jac
}

/// Solves the symmetric positive (semi)definite system a·x = b (n × n) by Gaussian elimination
/// with partial pivoting; `None` when singular.
fn solve(mut a: Vec<f64>, mut b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i * n + k].abs().total_cmp(&a[j * n + k].abs()))?;
        if a[p * n + k].abs() < 1e-300 {
            return None;
        }
        if p != k {
            for j in 0..n {
                a.swap(k * n + j, p * n + j);
            }
            b.swap(k, p);
        }
        for i in k + 1..n {
            let f = a[i * n + k] / a[k * n + k];
            for j in k..n {
                a[i * n + j] -= f * a[k * n + j];
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k * n + j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k * n + k];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Fits from `u0` with `settings`; `eval` gives the residuals of a batch. Errors when the start
/// cannot be evaluated.
pub fn fit(u0: &[f64], settings: &FitSettings, eval: &mut Batch<'_>) -> Result<FitOutcome, String> {
    let mut c = Counter { eval, count: 0 };
    let u0: Vec<f64> = u0.iter().map(|x| x.clamp(0.0, 1.0)).collect();
    let r0 = c.run(std::slice::from_ref(&u0)).pop().flatten().ok_or("the start values cannot be evaluated")?;
    let mut warnings = Vec::new();
    let (u, r, jac, iterations, stop) = match settings.method {
        Method::LevenbergMarquardt => levenberg_marquardt(&mut c, &u0, &r0, settings, &mut warnings),
        Method::NelderMead => nelder_mead(&mut c, &u0, &r0, settings, &mut warnings),
    };
    Ok(FitOutcome {
        start_u: u0,
        start_residuals: r0,
        u,
        residuals: r,
        jacobian: jac,
        evaluations: c.count,
        iterations,
        stop,
        warnings,
    })
}

type Found = (Vec<f64>, Vec<f64>, Vec<f64>, Vec<Iteration>, String);

fn levenberg_marquardt(c: &mut Counter, u0: &[f64], r0: &[f64], s: &FitSettings, warnings: &mut Vec<String>) -> Found {
    let n = u0.len();
    let m = r0.len();
    let (mut u, mut r) = (u0.to_vec(), r0.to_vec());
    let mut f = cost(&r);
    let mut lambda = 1e-3;
    let mut iterations = vec![Iteration { evaluations: c.count, cost: f, lambda }];
    let mut jac = jacobian(c, &u, &r, s.step, warnings);
    let stop = 'outer: loop {
        if f < 1e-24 {
            break "the residuals are zero".to_string();
        }
        // normal equations
        let mut a = vec![0.0; n * n];
        let mut g = vec![0.0; n];
        for i in 0..m {
            for j in 0..n {
                g[j] += jac[i * n + j] * r[i];
                for k in 0..n {
                    a[j * n + k] += jac[i * n + j] * jac[i * n + k];
                }
            }
        }
        let free: Vec<usize> =
            (0..n).filter(|&j| !((u[j] <= 0.0 && g[j] > 0.0) || (u[j] >= 1.0 && g[j] < 0.0))).collect();
        if free.is_empty() || free.iter().all(|&j| g[j].abs() < 1e-12) {
            break "the gradient is zero (or points out of the bounds)".to_string();
        }
        loop {
            if c.count >= s.max_evaluations {
                break 'outer format!("max_evaluations ({}) reached", s.max_evaluations);
            }
            let nf = free.len();
            let diag_max = free.iter().map(|&j| a[j * n + j]).fold(0.0, f64::max).max(1e-300);
            let mut af = vec![0.0; nf * nf];
            for (p, &j) in free.iter().enumerate() {
                for (q, &k) in free.iter().enumerate() {
                    af[p * nf + q] = a[j * n + k];
                }
                af[p * nf + p] += lambda * (a[j * n + j] + 1e-9 * diag_max);
            }
            let bf: Vec<f64> = free.iter().map(|&j| -g[j]).collect();
            let Some(d) = solve(af, bf, nf) else {
                lambda *= 10.0;
                if lambda > 1e12 {
                    break 'outer "the normal equations are singular".to_string();
                }
                continue;
            };
            // a step of at most MAX_STEP of any range: far from the start the model may be
            // another machine (contact while levitated, slow runs), and the linearisation with it
            let big = d.iter().map(|x| x.abs()).fold(0.0, f64::max);
            let shrink = if big > MAX_STEP { MAX_STEP / big } else { 1.0 };
            let mut un = u.clone();
            for (p, &j) in free.iter().enumerate() {
                un[j] = (u[j] + shrink * d[p]).clamp(0.0, 1.0);
            }
            let moved = un.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            if moved < 1e-9 {
                break 'outer "the step is below 1e-9 of the ranges".to_string();
            }
            let rn = c.run(std::slice::from_ref(&un)).pop().flatten();
            match rn {
                Some(rn) if rn.len() == m && cost(&rn) < f => {
                    let fnew = cost(&rn);
                    let rel = (f - fnew) / f.max(1e-300);
                    u = un;
                    r = rn;
                    f = fnew;
                    lambda = (lambda / 10.0).max(1e-12);
                    iterations.push(Iteration { evaluations: c.count, cost: f, lambda });
                    jac = jacobian(c, &u, &r, s.step, warnings);
                    if rel < 1e-9 {
                        break 'outer "the cost decreases by less than 1e-9 (relative)".to_string();
                    }
                    break;
                }
                _ => {
                    lambda *= 10.0;
                    if lambda > 1e12 {
                        break 'outer "no step decreases the cost (λ > 1e12)".to_string();
                    }
                }
            }
        }
    };
    (u, r, jac, iterations, stop)
}

fn nelder_mead(c: &mut Counter, u0: &[f64], r0: &[f64], s: &FitSettings, warnings: &mut Vec<String>) -> Found {
    let n = u0.len();
    let value = |r: &Option<Vec<f64>>| r.as_ref().map_or(f64::INFINITY, |r| cost(r));
    let mut simplex: Vec<(Vec<f64>, Option<Vec<f64>>)> = vec![(u0.to_vec(), Some(r0.to_vec()))];
    let verts: Vec<Vec<f64>> = (0..n)
        .map(|j| {
            let mut p = u0.to_vec();
            p[j] = if p[j] + 0.1 <= 1.0 { p[j] + 0.1 } else { p[j] - 0.1 };
            p
        })
        .collect();
    simplex.extend(verts.iter().cloned().zip(c.run(&verts)));
    let mut iterations = Vec::new();
    let stop = loop {
        simplex.sort_by(|a, b| value(&a.1).total_cmp(&value(&b.1)));
        let (best, worst) = (value(&simplex[0].1), value(&simplex[n].1));
        iterations.push(Iteration { evaluations: c.count, cost: best, lambda: 0.0 });
        if (worst - best).abs() <= 1e-10 * (1.0 + best.abs()) {
            break "the simplex' costs agree to 1e-10".to_string();
        }
        let size = simplex
            .iter()
            .map(|(p, _)| p.iter().zip(&simplex[0].0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        if size < 1e-7 {
            break "the simplex is below 1e-7 of the ranges".to_string();
        }
        if c.count >= s.max_evaluations {
            break format!("max_evaluations ({}) reached", s.max_evaluations);
        }
        let centroid: Vec<f64> =
            (0..n).map(|j| simplex[..n].iter().map(|(p, _)| p[j]).sum::<f64>() / n as f64).collect();
        let along = |t: f64| -> Vec<f64> {
            (0..n).map(|j| (centroid[j] + t * (simplex[n].0[j] - centroid[j])).clamp(0.0, 1.0)).collect()
        };
        let xr = along(-1.0);
        let rr = c.run(std::slice::from_ref(&xr)).pop().flatten();
        let fr = value(&rr);
        if fr < best {
            let xe = along(-2.0);
            let re = c.run(std::slice::from_ref(&xe)).pop().flatten();
            simplex[n] = if value(&re) < fr { (xe, re) } else { (xr, rr) };
        } else if fr < value(&simplex[n - 1].1) {
            simplex[n] = (xr, rr);
        } else {
            let xc = if fr < worst { along(-0.5) } else { along(0.5) };
            let rc = c.run(std::slice::from_ref(&xc)).pop().flatten();
            if value(&rc) < fr.min(worst) {
                simplex[n] = (xc, rc);
            } else {
                let b = simplex[0].0.clone();
                let pts: Vec<Vec<f64>> = simplex[1..]
                    .iter()
                    .map(|(p, _)| p.iter().zip(&b).map(|(x, y)| y + 0.5 * (x - y)).collect())
                    .collect();
                let res = c.run(&pts);
                for (k, (p, r)) in pts.into_iter().zip(res).enumerate() {
                    simplex[k + 1] = (p, r);
                }
            }
        }
    };
    let (u, r) = (simplex[0].0.clone(), simplex[0].1.clone().unwrap_or_else(|| r0.to_vec()));
    let jac = jacobian(c, &u, &r, s.step, warnings);
    (u, r, jac, iterations, stop)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// r = (u0 − 0.3, 2(u1 − 0.7), u0·u1 − 0.21): both methods reach (0.3, 0.7).
    #[test]
    fn both_methods_find_a_known_minimum() {
        for method in [Method::LevenbergMarquardt, Method::NelderMead] {
            let s = FitSettings { method, max_evaluations: 2000, step: 1e-6 };
            let mut eval = |us: &[Vec<f64>]| -> Vec<Option<Vec<f64>>> {
                us.iter().map(|u| Some(vec![u[0] - 0.3, 2.0 * (u[1] - 0.7), u[0] * u[1] - 0.21])).collect()
            };
            let f = fit(&[0.9, 0.1], &s, &mut eval).unwrap();
            assert!((f.u[0] - 0.3).abs() < 1e-4 && (f.u[1] - 0.7).abs() < 1e-4, "{method:?}: {:?} ({})", f.u, f.stop);
        }
    }

    /// A minimum outside the box: the parameter ends at its bound.
    #[test]
    fn a_bound_holds() {
        let s = FitSettings { method: Method::LevenbergMarquardt, max_evaluations: 200, step: 1e-6 };
        let mut eval = |us: &[Vec<f64>]| -> Vec<Option<Vec<f64>>> {
            us.iter().map(|u| Some(vec![u[0] - 1.5, u[1] - 0.5])).collect()
        };
        let f = fit(&[0.2, 0.2], &s, &mut eval).unwrap();
        assert_eq!(f.u[0], 1.0);
        assert!((f.u[1] - 0.5).abs() < 1e-6, "{:?}", f.u);
    }
}
