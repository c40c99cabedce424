//! The backup-bearing clearance from the rotor pushed round it while delevitated (thesis §4.2,
//! Figure 19: "circles are fitted on the captured data and the respective radii determined").
//!
//! The probes' (x, y) samples lie on a circle of radius c (the radial clearance, plus the
//! contact deflection F/K of the push) about the bearing centre (the model's `offset`). The fit:
//!
//! 1. algebraic (Kåsa): x² + y² = 2a·x + 2b·y + k, linear in (a, b, k), R² = k + a² + b²;
//! 2. geometric: min Σ wᵢ·(‖pᵢ − (a, b)‖ − R)² by Gauss–Newton from the algebraic fit (the
//!    algebraic fit is biased towards small radii on a short arc; the geometric one is the
//!    maximum-likelihood estimate for isotropic probe noise);
//! 3. optionally robust: from the least-median-of-squares circle (of 400 circles through
//!    triples of points, the one with the least median distance: one glitch, or up to half the
//!    points, cannot capture it), iteratively reweighted, Huber weights (k = 1.345 s) to
//!    convergence and then Tukey's biweight (c = 4.685 s), s = 1.4826·MAD of the residuals, so
//!    that points far from the circle (a probe glitch, a bounce off the wall) get weight 0.
//!
//! The uncertainty is the geometric fit's covariance σ²·(JᵀWJ)⁻¹ at the solution, σ² = Σwr²/(m − 3)
//! (m: the points with a weight). The residuals are checked in record order
//! ([`super::ResidualCheck`]): outliers are warned (try the robust fit), and residuals
//! correlated from sample to sample (a drift, the surface's run-out of a slowly pushed rotor)
//! widen the covariance to the AR(1) sandwich, with a warning.

use std::f64::consts::TAU;

use super::{linear_least_squares, IdentifyError};

/// Fewest points the fit takes (three determine a circle; two more give a residual).
pub const MIN_POINTS: usize = 5;

/// Below this arc (degrees) the radius and the centre trade off against each other: warned.
pub const SHORT_ARC_DEG: f64 = 90.0;

/// The circle fitted to the points.
#[derive(Debug, Clone, PartialEq)]
pub struct CircleFit {
    /// Radius R, m.
    pub radius: f64,
    /// One σ of R, m.
    pub radius_std: f64,
    /// Centre (a, b), m.
    pub centre: [f64; 2],
    /// One σ of a and b, m.
    pub centre_std: [f64; 2],
    /// Covariance of (a, b, R), row-major 3×3, m².
    pub covariance: [f64; 9],
    /// RMS of the residuals ‖pᵢ − centre‖ − R over the points with a weight, m.
    pub rms_residual: f64,
    /// The residual of every point, m.
    pub residuals: Vec<f64>,
    /// The weight of every point (1 without `robust`; 0 for a rejected point).
    pub weights: Vec<f64>,
    /// Points given.
    pub points: usize,
    /// Points with weight 0 (robust fit only).
    pub rejected: usize,
    /// The arc the points cover, seen from the centre, degrees (360 less the largest gap).
    pub arc_deg: f64,
    /// The algebraic (Kåsa) circle the geometric fit started from: (a, b, R), m.
    pub algebraic: [f64; 3],
    /// What the residuals say about the fit (their scale in the fit's normalised units).
    pub check: super::ResidualCheck,
    pub warnings: Vec<String>,
}

/// Fits a circle to the points (`x`, `y`) (m); `robust` downweights outliers (module docs).
///
/// Errors: unequal lengths or a non-finite sample (`Invalid`), fewer than `MIN_POINTS` (5)
/// (`TooFewPoints`), collinear or coincident points (`Degenerate`).
pub fn fit_circle(x: &[f64], y: &[f64], robust: bool) -> Result<CircleFit, IdentifyError> {
    const WHAT: &str = "clearance circle fit";
    if x.len() != y.len() {
        return Err(IdentifyError::Invalid {
            what: format!("{WHAT}: the points"),
            value: format!("{} x and {} y samples", x.len(), y.len()),
            expected: "as many x as y samples".into(),
        });
    }
    if let Some(i) = x.iter().zip(y).position(|(a, b)| !a.is_finite() || !b.is_finite()) {
        return Err(IdentifyError::Invalid {
            what: format!("{WHAT}: point {i}"),
            value: format!("({}, {})", x[i], y[i]),
            expected: "finite coordinates".into(),
        });
    }
    let n = x.len();
    if n < MIN_POINTS {
        return Err(IdentifyError::TooFewPoints { what: WHAT.into(), needed: MIN_POINTS, got: n });
    }
    // centred and scaled coordinates: the fit's conditioning does not depend on where the
    // points are or their unit
    let (mx, my) = (x.iter().sum::<f64>() / n as f64, y.iter().sum::<f64>() / n as f64);
    let (sxx, syy, sxy) = x.iter().zip(y).fold((0.0, 0.0, 0.0), |(a, b, c), (&u, &v)| {
        let (du, dv) = (u - mx, v - my);
        (a + du * du, b + dv * dv, c + du * dv)
    });
    let spread = ((sxx + syy) / n as f64).sqrt();
    if spread.is_nan() || spread <= 0.0 {
        return Err(IdentifyError::Degenerate { what: WHAT.into(), why: "all points coincide".into() });
    }
    // the scatter's smaller principal variance against the larger: 0 for collinear points
    let (tr, det) = (sxx + syy, sxx * syy - sxy * sxy);
    let lmin = 0.5 * (tr - (tr * tr - 4.0 * det).max(0.0).sqrt());
    let lmax = tr - lmin;
    if lmin <= 1e-10 * lmax {
        return Err(IdentifyError::Degenerate { what: WHAT.into(), why: "the points are collinear".into() });
    }
    let u: Vec<f64> = x.iter().map(|v| (v - mx) / spread).collect();
    let v: Vec<f64> = y.iter().map(|w| (w - my) / spread).collect();

    // 1. algebraic fit
    let a: Vec<f64> = u.iter().zip(&v).flat_map(|(&p, &q)| [2.0 * p, 2.0 * q, 1.0]).collect();
    let b: Vec<f64> = u.iter().zip(&v).map(|(p, q)| p * p + q * q).collect();
    let k = linear_least_squares(WHAT, &a, 3, &b)?;
    let (ca, cb) = (k.coefficients[0], k.coefficients[1]);
    let r2 = k.coefficients[2] + ca * ca + cb * cb;
    if r2.is_nan() || r2 <= 0.0 || r2.sqrt() > 1e6 {
        return Err(IdentifyError::Degenerate {
            what: WHAT.into(),
            why: "the points are (nearly) collinear: no finite circle through them".into(),
        });
    }
    let algebraic = [ca, cb, r2.sqrt()];

    // 2. geometric fit, 3. reweighting (from a start no outlier can capture)
    let mut p = algebraic;
    let mut w = vec![1.0; n];
    let mut fit = None;
    if robust {
        p = least_median_start(&u, &v)
            .filter(|s| median_abs(&distances(&u, &v, s)) < median_abs(&distances(&u, &v, &p)))
            .unwrap_or(p);
        for stage in [Weight::Huber, Weight::Tukey] {
            for _ in 0..50 {
                let res = distances(&u, &v, &p);
                let s = 1.4826 * median_abs(&res);
                if s.is_nan() || s <= 0.0 {
                    break;
                }
                let nw: Vec<f64> = res.iter().map(|r| stage.weight(r / s)).collect();
                if nw.iter().filter(|&&q| q > 0.0).count() < MIN_POINTS {
                    break;
                }
                let before = p;
                fit = Some(gauss_newton(&u, &v, &nw, &mut p)?);
                let moved = (0..3).map(|i| (p[i] - before[i]).abs()).fold(0.0, f64::max);
                w = nw;
                if moved < 1e-10 * p[2] {
                    break;
                }
            }
        }
    }
    let (mut fit, rows) = match fit {
        Some(f) => f,
        None => gauss_newton(&u, &v, &w, &mut p)?,
    };
    // the residuals in record order: outliers, correlation, and σ widened for it
    let check = fit.check_residuals(&rows);
    let res = distances(&u, &v, &p);
    let used = w.iter().filter(|&&q| q > 0.0).count();
    let ss: f64 = res.iter().zip(&w).map(|(r, q)| q * r * r).sum();
    let wsum: f64 = w.iter().sum();
    let rms = (ss / wsum).sqrt() * spread;

    let unscale = |c: &[f64; 3]| [mx + c[0] * spread, my + c[1] * spread, c[2] * spread];
    let [a0, b0, radius] = unscale(&p);
    let covariance: [f64; 9] = std::array::from_fn(|i| fit.covariance[i] * spread * spread);
    let arc_deg = arc_covered(&u, &v, &w, &p);
    let mut warnings = Vec::new();
    if arc_deg < SHORT_ARC_DEG {
        warnings.push(format!(
            "the points cover only {arc_deg:.0}° of the circle: the radius is poorly determined (±{:.1} µm), push the rotor round more of the clearance",
            covariance[8].sqrt() * 1e6
        ));
    }
    let rejected = n - used;
    if robust && rejected > 0 {
        warnings
            .push(format!("the robust fit gave weight 0 to {rejected} of {n} points (beyond 4.685 σ of the circle)"));
    }
    warnings.extend(check.warnings(
        WHAT,
        if robust { "" } else { "; try --robust, which gives the far points weight 0" },
        "; a slow drift of the probes, or the bearing's own out-of-roundness, correlates the residuals",
    ));
    let std = |i: usize| covariance[i * 4].max(0.0).sqrt();
    Ok(CircleFit {
        radius,
        radius_std: std(2),
        centre: [a0, b0],
        centre_std: [std(0), std(1)],
        covariance,
        rms_residual: rms,
        residuals: res.iter().map(|r| r * spread).collect(),
        weights: w,
        points: n,
        rejected,
        arc_deg,
        algebraic: unscale(&algebraic),
        check,
        warnings,
    })
}

#[derive(Clone, Copy)]
enum Weight {
    Huber,
    Tukey,
}

impl Weight {
    /// The IRLS weight of a residual `z` in units of the robust scale.
    fn weight(self, z: f64) -> f64 {
        match self {
            Weight::Huber => {
                const K: f64 = 1.345;
                if z.abs() <= K {
                    1.0
                } else {
                    K / z.abs()
                }
            }
            Weight::Tukey => {
                const C: f64 = 4.685;
                let t = z / C;
                if t.abs() < 1.0 {
                    (1.0 - t * t).powi(2)
                } else {
                    0.0
                }
            }
        }
    }
}

/// ‖pᵢ − (a, b)‖ − R for each point.
fn distances(u: &[f64], v: &[f64], p: &[f64; 3]) -> Vec<f64> {
    u.iter().zip(v).map(|(x, y)| (x - p[0]).hypot(y - p[1]) - p[2]).collect()
}

fn median_abs(r: &[f64]) -> f64 {
    let mut a: Vec<f64> = r.iter().map(|x| x.abs()).collect();
    a.sort_by(f64::total_cmp);
    let n = a.len();
    if n == 0 {
        0.0
    } else if n % 2 == 1 {
        a[n / 2]
    } else {
        0.5 * (a[n / 2 - 1] + a[n / 2])
    }
}

/// Gauss–Newton on the weighted distances from `p` (a, b, R); returns the last linearised
/// fit (its covariance is the estimate's).
fn gauss_newton(
    u: &[f64],
    v: &[f64],
    w: &[f64],
    p: &mut [f64; 3],
) -> Result<(super::LeastSquares, Vec<f64>), IdentifyError> {
    const WHAT: &str = "clearance circle fit (geometric)";
    let mut last = None;
    for _ in 0..100 {
        let mut a = Vec::with_capacity(3 * u.len());
        let mut b = Vec::with_capacity(u.len());
        for ((x, y), &wi) in u.iter().zip(v).zip(w) {
            if wi <= 0.0 {
                continue;
            }
            let (dx, dy) = (x - p[0], y - p[1]);
            let d = dx.hypot(dy);
            if d.is_nan() || d <= 0.0 {
                continue; // a point at the centre has no direction; it carries no information here
            }
            let s = wi.sqrt();
            a.extend([-s * dx / d, -s * dy / d, -s]);
            b.push(-s * (d - p[2]));
        }
        let step = linear_least_squares(WHAT, &a, 3, &b)?;
        for (pi, di) in p.iter_mut().zip(&step.coefficients) {
            *pi += di;
        }
        let size = step.coefficients.iter().fold(0.0f64, |m, d| m.max(d.abs()));
        last = Some((step, a));
        if !p.iter().all(|q| q.is_finite()) || p[2] > 1e6 {
            return Err(IdentifyError::Degenerate { what: WHAT.into(), why: "the iteration diverged".into() });
        }
        if size <= 1e-12 * p[2].abs().max(1e-12) {
            break;
        }
    }
    // the covariance at the solution (one more linearisation, zero step)
    let (mut fit, mut rows) = last.expect("at least one iteration");
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for ((x, y), &wi) in u.iter().zip(v).zip(w) {
        let (dx, dy) = (x - p[0], y - p[1]);
        let d = dx.hypot(dy);
        if wi > 0.0 && d > 0.0 {
            let s = wi.sqrt();
            a.extend([-s * dx / d, -s * dy / d, -s]);
            b.push(-s * (d - p[2]));
        }
    }
    if let Ok(f) = linear_least_squares(WHAT, &a, 3, &b) {
        (fit, rows) = (f, a);
    }
    p[2] = p[2].abs();
    Ok((fit, rows))
}

/// The least-median-of-squares circle (Rousseeuw): of the circles through 400 triples of
/// points (drawn by a fixed-seed generator: deterministic), the one whose median |distance| to
/// all the points is least. Up to half the points can be anywhere without capturing it: the
/// start of the robust fit. `None` when every triple is (nearly) collinear.
fn least_median_start(u: &[f64], v: &[f64]) -> Option<[f64; 3]> {
    let n = u.len();
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut pick = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 33) as usize) % n
    };
    let mut best: Option<(f64, [f64; 3])> = None;
    for _ in 0..400 {
        let (i, j, k) = (pick(), pick(), pick());
        let Some(c) = circumcircle([u[i], v[i]], [u[j], v[j]], [u[k], v[k]]) else { continue };
        let score = median_abs(&distances(u, v, &c));
        if best.is_none_or(|(b, _)| score < b) {
            best = Some((score, c));
        }
    }
    best.map(|(_, c)| c)
}

/// The circle (a, b, R) through three points, `None` when they are (nearly) collinear or the
/// circle is far larger than the points' normalised spread.
fn circumcircle(p: [f64; 2], q: [f64; 2], r: [f64; 2]) -> Option<[f64; 3]> {
    let d = 2.0 * (p[0] * (q[1] - r[1]) + q[0] * (r[1] - p[1]) + r[0] * (p[1] - q[1]));
    if d.abs() < 1e-9 {
        return None;
    }
    let (pp, qq, rr) = (p[0] * p[0] + p[1] * p[1], q[0] * q[0] + q[1] * q[1], r[0] * r[0] + r[1] * r[1]);
    let a = (pp * (q[1] - r[1]) + qq * (r[1] - p[1]) + rr * (p[1] - q[1])) / d;
    let b = (pp * (r[0] - q[0]) + qq * (p[0] - r[0]) + rr * (q[0] - p[0])) / d;
    let radius = (p[0] - a).hypot(p[1] - b);
    (radius.is_finite() && radius < 1e3).then_some([a, b, radius])
}

/// 360° less the largest angular gap between the weighted points seen from the centre.
fn arc_covered(u: &[f64], v: &[f64], w: &[f64], p: &[f64; 3]) -> f64 {
    let mut ang: Vec<f64> = u
        .iter()
        .zip(v)
        .zip(w)
        .filter(|(_, &wi)| wi > 0.0)
        .map(|((x, y), _)| (y - p[1]).atan2(x - p[0]).rem_euclid(TAU))
        .collect();
    if ang.len() < 2 {
        return 0.0;
    }
    ang.sort_by(f64::total_cmp);
    let mut gap = ang[0] + TAU - ang[ang.len() - 1];
    for pair in ang.windows(2) {
        gap = gap.max(pair[1] - pair[0]);
    }
    (TAU - gap).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points exactly on a circle: the fit returns it to rounding, with zero residual.
    #[test]
    fn exact_circle() {
        let (a, b, r) = (20e-6, -15e-6, 290e-6);
        let (x, y): (Vec<f64>, Vec<f64>) =
            (0..40).map(|i| (0.3 + i as f64 * 0.15_f64).sin_cos()).map(|(s, c)| (a + r * c, b + r * s)).unzip();
        let f = fit_circle(&x, &y, false).unwrap();
        assert!((f.radius - r).abs() < 1e-15, "{f:?}");
        assert!((f.centre[0] - a).abs() < 1e-15 && (f.centre[1] - b).abs() < 1e-15, "{f:?}");
        assert!(f.rms_residual < 1e-15);
        assert!((f.arc_deg - 39.0 * 0.15f64.to_degrees()).abs() < 1e-9, "{}", f.arc_deg);
    }
}
