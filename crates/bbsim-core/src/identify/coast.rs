//! Spin-down identifications from a speed record (thesis §4.3, §4.5, §4.6): the friction factor
//! from a slow drop into locked races (4.1–4.2), the windage of a levitated coast-down
//! (4.5–4.6), and the bearings' drag of a coast-down with the rotor sleeved into them
//! (4.7–4.8).
//!
//! The speed signal: a sampled speed ([`speed_from_samples`]; a signal held between the pulses
//! of an optical pickup is reduced to one reading per pulse) or the pickup's pulse train
//! ([`speed_from_keyphasor`]). The fits use the speed itself, never its naive derivative: a
//! straight line ω(t) for the friction, and the integrated equation of motion
//! ω(t) = ω₀ + ∫α(ω) dt for the coast-downs.

use crate::contact::smooth_sign;

use super::{linear_least_squares, IdentifyError, ResidualCheck};

/// Speed readings: times (s) and rotor speeds (rad/s, magnitude).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpeedRecord {
    pub t: Vec<f64>,
    pub omega: Vec<f64>,
    /// What the reduction of the signal noticed (a dropped pulse, a held signal).
    pub warnings: Vec<String>,
}

fn check_samples(what: &str, t: &[f64], v: &[f64]) -> Result<(), IdentifyError> {
    if t.len() != v.len() {
        return Err(IdentifyError::Invalid {
            what: what.into(),
            value: format!("{} times, {} values", t.len(), v.len()),
            expected: "one value per time".into(),
        });
    }
    // the samples are the record's data rows, numbered from 1 as a table's
    if let Some(i) = (0..t.len()).find(|&i| !(t[i].is_finite() && v[i].is_finite())) {
        return Err(IdentifyError::Degenerate {
            what: what.into(),
            why: format!("sample {} (data row {}) is not finite: t = {}, value {}", i + 1, i + 1, t[i], v[i]),
        });
    }
    if let Some(i) = (1..t.len()).find(|&i| t[i] <= t[i - 1]) {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: time of sample {} (data row {})", i + 1, i + 1),
            value: format!("{} s", t[i]),
            expected: format!("a time after the sample before's {} s (strictly increasing sample times)", t[i - 1]),
        });
    }
    Ok(())
}

/// A sampled speed signal (rad/s, its sign dropped). When the signal is held between pulses (an
/// optical pickup with `pulses_per_rev` marks: runs of equal values, three samples or more on
/// average), each run becomes one reading, 2π/(N·period), placed at the middle of the period
/// it measured: half a period before the run starts.
pub fn speed_from_samples(t: &[f64], omega: &[f64], pulses_per_rev: usize) -> Result<SpeedRecord, IdentifyError> {
    check_samples("speed signal", t, omega)?;
    if pulses_per_rev == 0 {
        return Err(IdentifyError::Invalid {
            what: "pulses per revolution".into(),
            value: "0".into(),
            expected: "at least 1".into(),
        });
    }
    let w: Vec<f64> = omega.iter().map(|v| v.abs()).collect();
    let runs: Vec<usize> = (0..w.len()).filter(|&i| i == 0 || w[i] != w[i - 1]).collect();
    if w.len() < 3 || runs.len() * 3 > w.len() {
        return Ok(SpeedRecord { t: t.to_vec(), omega: w, warnings: Vec::new() });
    }
    let mut rec = SpeedRecord::default();
    let mut out_of_order = 0;
    for &i in runs.iter().skip(1) {
        // the first run is the value before the first complete period: skipped
        let at = t[i] - std::f64::consts::PI / (pulses_per_rev as f64 * w[i]);
        if w[i] > 0.0 && rec.t.last().is_none_or(|&l| at > l) {
            rec.t.push(at);
            rec.omega.push(w[i]);
        } else if w[i] > 0.0 {
            out_of_order += 1;
        }
    }
    if out_of_order > 0 {
        rec.warnings.push(format!(
            "{out_of_order} reading(s) would fall before the previous one (their periods overlap): skipped; \
             is --pulses-per-rev {pulses_per_rev} right?"
        ));
    }
    rec.warnings.push(format!(
        "the speed signal is held between pulses ({} samples, {} readings): one reading per pulse, \
         at the middle of the period it measured ({pulses_per_rev} pulse(s) per revolution)",
        w.len(),
        rec.t.len()
    ));
    Ok(rec)
}

/// The speed from a pulse train (`signal` against `t`): the rising edges through the middle of
/// the signal's range, located by linear interpolation; each period between edges gives
/// 2π/(N·period) at its midpoint. A period about twice its neighbours' (a dropped pulse, ratio
/// > 1.6 to both) is skipped with a warning.
pub fn speed_from_keyphasor(t: &[f64], signal: &[f64], pulses_per_rev: usize) -> Result<SpeedRecord, IdentifyError> {
    check_samples("keyphasor", t, signal)?;
    if pulses_per_rev == 0 {
        return Err(IdentifyError::Invalid {
            what: "pulses per revolution".into(),
            value: "0".into(),
            expected: "at least 1".into(),
        });
    }
    let lo = signal.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = signal.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo {
        return Err(IdentifyError::Degenerate {
            what: "keyphasor".into(),
            why: "the signal is constant: no pulses".into(),
        });
    }
    let mid = 0.5 * (lo + hi);
    let edges: Vec<f64> = (1..t.len())
        .filter(|&i| signal[i - 1] < mid && signal[i] >= mid)
        .map(|i| t[i - 1] + (mid - signal[i - 1]) / (signal[i] - signal[i - 1]) * (t[i] - t[i - 1]))
        .collect();
    if edges.len() < 3 {
        return Err(IdentifyError::TooFewPoints { what: "keyphasor pulses".into(), needed: 3, got: edges.len() });
    }
    let periods: Vec<f64> = edges.windows(2).map(|w| w[1] - w[0]).collect();
    let mut rec = SpeedRecord::default();
    let mut dropped = Vec::new();
    for (k, &p) in periods.iter().enumerate() {
        let long_against = |j: Option<usize>| j.and_then(|j| periods.get(j)).is_none_or(|&q| p > 1.6 * q);
        let has_neighbour = k > 0 || k + 1 < periods.len();
        if has_neighbour && long_against(k.checked_sub(1)) && long_against(Some(k + 1)) {
            dropped.push(edges[k]);
            continue;
        }
        rec.t.push(0.5 * (edges[k] + edges[k + 1]));
        rec.omega.push(2.0 * std::f64::consts::PI / (pulses_per_rev as f64 * p));
    }
    if !dropped.is_empty() {
        rec.warnings.push(format!(
            "keyphasor: {} period(s) about twice their neighbours' (a dropped pulse) skipped, the first after t = {:.4} s",
            dropped.len(),
            dropped[0]
        ));
    }
    Ok(rec)
}

/// The running integral ∫ f(ω(s)) ds from the first sample, by the trapezoidal rule.
fn integral(t: &[f64], omega: &[f64], f: impl Fn(f64) -> f64) -> Vec<f64> {
    let mut out = Vec::with_capacity(t.len());
    let mut acc = 0.0;
    for i in 0..t.len() {
        if i > 0 {
            acc += 0.5 * (f(omega[i]) + f(omega[i - 1])) * (t[i] - t[i - 1]);
        }
        out.push(acc);
    }
    out
}

/// The noise of a smooth signal from its third differences: 1.4826·median|Δ³y|/√20 (white noise
/// of σ gives var Δ³ = 20σ²; a smooth curve's Δ³ is of order h³; the median ignores a transient).
fn noise_level(y: &[f64]) -> f64 {
    let mut d: Vec<f64> = y.windows(4).map(|w| (w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0]).abs()).collect();
    if d.is_empty() {
        return 0.0;
    }
    d.sort_by(f64::total_cmp);
    1.4826 * d[d.len() / 2] / 20f64.sqrt()
}

/// The indices of `t` within [from, to].
fn window_indices(t: &[f64], from: f64, to: f64) -> (usize, usize) {
    let i0 = t.partition_point(|&x| x < from);
    let i1 = t.partition_point(|&x| x <= to);
    (i0, i1.max(i0))
}

/// A steady deceleration: the straight line ω(t) = ω₀ − α·t in its window (4.1).
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyDeceleration {
    /// α, rad/s² (positive: slowing down), with the windage removed when it was given.
    pub deceleration: f64,
    /// One σ of α from the line's residuals.
    pub std: f64,
    /// The window [from, to], s.
    pub window: (f64, f64),
    /// The readings in the window: time, speed with the windage removed (rad/s).
    pub points: Vec<(f64, f64)>,
    /// ω₀ of the line at t = 0, rad/s.
    pub intercept: f64,
    /// RMS of the line's residuals, rad/s.
    pub rms: f64,
    /// The noise level the window was chosen against, rad/s.
    pub noise: f64,
    /// What the line's residuals say (σ is widened for their correlation).
    pub check: ResidualCheck,
    pub warnings: Vec<String>,
}

/// The readings a spin-down fit uses: above 5 % of the record's top speed (not the stopped
/// tail), from the first to the last such reading.
fn spinning(rec: &SpeedRecord) -> (usize, usize) {
    let top = rec.omega.iter().copied().fold(0.0, f64::max);
    let first = rec.omega.iter().position(|&w| w > 0.05 * top).unwrap_or(0);
    let last = rec.omega.iter().rposition(|&w| w > 0.05 * top).map_or(0, |i| i + 1);
    (first, last.max(first))
}

/// The steady deceleration of a slow drop into locked races (§4.3): the longest window where
/// the speed is a straight line within the noise, the windage `windage(ω)` (a deceleration,
/// rad/s², signed like α: ≤ 0) removed first: y = ω − ∫α_w dt. `window` forces [from, to].
///
/// The automatic window: over ~120 candidate bounds, the longest window (in time) of at least 8
/// readings and a third of the spinning record (above 5 % of the top speed) whose line residuals have an RMS within 1.5·σ and a largest one within 4.5·σ, σ the
/// noise of the speed (third differences; at least 10⁻⁶ of the top speed, the noise floor of
/// a clean record), whose deceleration is positive and at least 10σ_α, and steady: the lines
/// through its two halves agree in slope within 3σ or 2 %.
pub fn steady_deceleration(
    rec: &SpeedRecord,
    window: Option<(f64, f64)>,
    windage: Option<&dyn Fn(f64) -> f64>,
) -> Result<SteadyDeceleration, IdentifyError> {
    const WHAT: &str = "steady deceleration";
    check_samples(WHAT, &rec.t, &rec.omega)?;
    let (i0, i1) = match window {
        Some((a, b)) => {
            if b <= a || a.is_nan() || b.is_nan() {
                return Err(IdentifyError::Invalid {
                    what: "window".into(),
                    value: format!("[{a}, {b}] s"),
                    expected: "from < to".into(),
                });
            }
            window_indices(&rec.t, a, b)
        }
        None => spinning(rec),
    };
    let (t, w) = (&rec.t[i0..i1], &rec.omega[i0..i1]);
    if t.len() < 5 {
        return Err(IdentifyError::TooFewPoints { what: format!("{WHAT}: speed readings"), needed: 5, got: t.len() });
    }
    let wind = windage.map(|f| integral(t, w, f));
    let y: Vec<f64> = w.iter().enumerate().map(|(i, &v)| v - wind.as_ref().map_or(0.0, |c| c[i])).collect();
    let top = w.iter().copied().fold(0.0, f64::max);
    let noise = noise_level(&y).max(1e-6 * top);
    let line = |a: usize, b: usize| -> Result<(super::LeastSquares, f64), IdentifyError> {
        let tm = t[a];
        let rows: Vec<f64> = t[a..b].iter().flat_map(|&x| [1.0, x - tm]).collect();
        Ok((linear_least_squares(WHAT, &rows, 2, &y[a..b])?, tm))
    };
    let (a, b) = if window.is_some() {
        (0, t.len())
    } else {
        // candidate bounds, then the longest window that passes, longest first
        let n = t.len();
        let min_span = (t[n - 1] - t[0]) / 3.0;
        let k = n.min(120);
        let bounds: Vec<usize> = (0..=k).map(|j| j * n / k).collect();
        let mut cands: Vec<(usize, usize)> = Vec::new();
        for (ja, &a) in bounds.iter().enumerate() {
            for &b in &bounds[ja + 1..] {
                if b - a >= 8 && t[b - 1] - t[a] >= min_span {
                    cands.push((a, b));
                }
            }
        }
        cands.sort_by(|p, q| (t[q.1 - 1] - t[q.0]).total_cmp(&(t[p.1 - 1] - t[p.0])));
        let found = cands.into_iter().find(|&(a, b)| {
            let Ok((f, _)) = line(a, b) else { return false };
            let worst = f.residuals.iter().fold(0.0f64, |m, r| m.max(r.abs()));
            let slope = -f.coefficients[1];
            if !(f.rms <= 1.5 * noise && worst <= 4.5 * noise && slope > 0.0 && slope >= 10.0 * f.std[1]) {
                return false;
            }
            // steady: the two halves' decelerations agree (within 3σ or 2 %)
            let m = (a + b) / 2;
            match (line(a, m), line(m, b)) {
                (Ok((h1, _)), Ok((h2, _))) => {
                    let d = (h1.coefficients[1] - h2.coefficients[1]).abs();
                    d <= (3.0 * h1.std[1].hypot(h2.std[1])).max(0.02 * slope)
                }
                _ => false,
            }
        });
        match found {
            Some(ab) => ab,
            None => {
                return Err(IdentifyError::NoValidWindow {
                    what: WHAT.into(),
                    why: format!(
                        "no part of the record ({:.3}–{:.3} s, {} readings) is a steady deceleration: no window of \
                         8 readings or more and a third of the record is a falling straight line within the noise \
                         ({noise:.3e} rad/s) with a steady slope",
                        t[0],
                        t[n - 1],
                        n
                    ),
                })
            }
        }
    };
    let (mut f, tm) = line(a, b)?;
    let rows: Vec<f64> = t[a..b].iter().flat_map(|&x| [1.0, x - tm]).collect();
    let plain = f.std[1];
    let mut check = f.check_residuals(&rows);
    // the widening stated is the slope's (the intercept's is a nuisance)
    check.widening = if plain > 0.0 { f.std[1] / plain } else { 1.0 };
    let mut warnings = check.warnings(
        WHAT,
        "",
        "; a ripple of the speed pickup (once per revolution), or a window that is not one steady slide: \
         look at the fit plot, and give --from/--to",
    );
    let alpha = -f.coefficients[1];
    if alpha <= 0.0 || alpha.is_nan() {
        return Err(IdentifyError::NoValidWindow {
            what: WHAT.into(),
            why: format!("the speed does not fall in the window {:.3}–{:.3} s", t[a], t[b - 1]),
        });
    }
    if b - a < 10 {
        warnings.push(format!("only {} readings in the steady window: the uncertainty is rough", b - a));
    }
    Ok(SteadyDeceleration {
        deceleration: alpha,
        std: f.std[1],
        window: (t[a], t[b - 1]),
        points: (a..b).map(|i| (t[i], y[i])).collect(),
        intercept: f.coefficients[0] + alpha * tm,
        rms: f.rms,
        noise,
        check,
        warnings,
    })
}

/// The friction factor of a sliding journal (4.1–4.2) with its one σ.
#[derive(Debug, Clone, PartialEq)]
pub struct FrictionFactor {
    pub mu: f64,
    pub mu_std: f64,
    /// The friction torque I·α, N·m.
    pub torque: f64,
    /// The friction force at the journal I·α/R, N.
    pub force: f64,
    /// The method's uncertainty [`FRICTION_METHOD_KAPPA`]·μ³: a rotor that rocks in the bushes
    /// instead of sliding steadily at the friction angle decelerates faster (the estimate is
    /// high by about this much on the rig's simulated drops).
    pub mu_method_std: f64,
    /// √(σ² + σ_method²).
    pub mu_total_std: f64,
}

/// The method uncertainty of [`friction_factor`] as a fraction of μ³: σ_method = κ·μ³. Measured
/// on the rig's simulated locked drops (crates/bbsim-core/tests/identify_coast.rs
/// `friction_method_uncertainty`): μ̂ − μ = (0.65 … 0.71)·μ̂³ at μ = 0.15, 0.204 (400 r/min),
/// 0.25 and 0.3, always high: the rotor rocks in the bushes and its mean normal force exceeds
/// the steady slide's W/√(1+μ²). κ = 0.75 is the largest of those, rounded up; the 300 r/min
/// drop at μ = 0.204 that the round trip checks is not among them.
pub const FRICTION_METHOD_KAPPA: f64 = 0.75;

/// μ from the steady deceleration `alpha` ± `alpha_std` (rad/s²) of a rotor of polar inertia
/// `inertia` (kg·m²) sliding on locked races at the journal radius `radius` (m), its weight
/// `weight` (N: m·g, the whole rotor's when it rests in several bearings) carried by them.
///
/// (4.1) sets the friction force F = I·α/R equal to μ·m·g; but a journal sliding in a bush
/// climbs to the friction angle, where the contact force (normal and friction together)
/// carries the weight: N = W/√(1+μ²), F = μ·W/√(1+μ²). With k = F/W,
/// μ = k/√(1 − k²) (for μ = 0.204, 2 % above (4.2)'s k).
pub fn friction_factor(
    alpha: f64,
    alpha_std: f64,
    inertia: f64,
    radius: f64,
    weight: f64,
) -> Result<FrictionFactor, IdentifyError> {
    for (what, v) in [("inertia", inertia), ("journal radius", radius), ("weight", weight)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(IdentifyError::Invalid { what: what.into(), value: format!("{v}"), expected: "> 0".into() });
        }
    }
    let torque = inertia * alpha;
    let force = torque / radius;
    let k = force / weight;
    if !(k > 0.0 && k < 1.0) {
        return Err(IdentifyError::Invalid {
            what: "friction force / weight".into(),
            value: format!("{k:.4}"),
            expected: "between 0 and 1 (a friction force below the weight: check --inertia, --mass, the radius)".into(),
        });
    }
    let s = (1.0 - k * k).sqrt();
    let k_std = inertia * alpha_std / (radius * weight);
    let (mu, mu_std) = (k / s, k_std / (s * s * s));
    let mu_method_std = FRICTION_METHOD_KAPPA * mu.powi(3);
    Ok(FrictionFactor { mu, mu_std, torque, force, mu_method_std, mu_total_std: mu_std.hypot(mu_method_std) })
}

/// The terms of a coast-down law: the deceleration magnitude (a + b·ω + c·ω²)·S(ω/ω_t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoastTerms {
    /// Which of a, b, c are fitted (the others are 0).
    pub fit: [bool; 3],
    /// ω_t of the regularised sign S, rad/s.
    pub transition_speed: f64,
}

/// A coast-down fit: dω/dt = −(a + b·ω + c·ω²)·S(ω/ω_t) + α_known(ω), a, b, c ≥ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct CoastFit {
    /// a (rad/s²), b (1/s), c (1/rad): the deceleration's magnitude per unit inertia.
    pub coefficients: [f64; 3],
    /// One σ of each, from the unconstrained fit of the same terms (0 for a term not fitted).
    pub std: [f64; 3],
    /// Their covariance (a, b, c; rows and columns of a term not fitted are 0).
    pub covariance: [[f64; 3]; 3],
    /// The terms that are fitted and the sign's ω_t.
    pub terms: CoastTerms,
    /// The measured speed range [min, max], rad/s: the law holds there only.
    pub range: (f64, f64),
    /// The window [from, to], s.
    pub window: (f64, f64),
    /// ω₀ at the window's start, rad/s.
    pub omega0: f64,
    /// The readings (t, ω) in the window and the fitted curve's speed at each.
    pub points: Vec<(f64, f64)>,
    pub fitted: Vec<f64>,
    /// RMS of the speed residuals, rad/s.
    pub rms_speed: f64,
    /// The deceleration from block means of the speed (about 60 blocks): (ω, α) with α the
    /// whole measured deceleration (rad/s², negative), for the plot and the torque residuals.
    pub derivative: Vec<(f64, f64)>,
    /// What the speed residuals of the law kept say (σ is widened for their correlation).
    pub check: ResidualCheck,
    pub warnings: Vec<String>,
}

impl CoastFit {
    /// The fitted magnitude a + b·ω + c·ω² times S(ω/ω_t), rad/s² (≥ 0).
    pub fn magnitude(&self, omega: f64) -> f64 {
        let [a, b, c] = self.coefficients;
        let w = omega.abs();
        (a + w * (b + c * w)) * smooth_sign(w, self.terms.transition_speed)
    }

    /// One σ of [`CoastFit::magnitude`] at `omega` from the coefficients' covariance, rad/s².
    pub fn magnitude_std(&self, omega: f64) -> f64 {
        let w = omega.abs();
        let g = [1.0, w, w * w].map(|x| x * smooth_sign(w, self.terms.transition_speed));
        let mut v = 0.0;
        for i in 0..3 {
            for j in 0..3 {
                v += g[i] * self.covariance[i][j] * g[j];
            }
        }
        v.max(0.0).sqrt()
    }
}

/// Fits a coast-down (§4.5, §4.6) by its integrated equation of motion: with the speed's
/// running integrals Φ_k = ∫S(ω/ω_t)·ω^k dt and K = ∫α_known(ω) dt over the record,
/// ω − K = ω₀ − a·Φ₀ − b·Φ₁ − c·Φ₂, linear in (ω₀, a, b, c). Least squares with a, b, c ≥ 0 (a
/// drag never accelerates), exact for these few terms: every subset of the terms is fitted and
/// the best one with non-negative coefficients kept. `known(ω)` is a deceleration (rad/s²,
/// ≤ 0: the windage under the bearings' drag), `window` forces [from, to]; without it the fit
/// starts where the speed first falls below its top by 10σ (after a motor's hold) and ends at
/// 5 % of the top speed.
pub fn fit_coast_down(
    rec: &SpeedRecord,
    terms: CoastTerms,
    known: Option<&dyn Fn(f64) -> f64>,
    window: Option<(f64, f64)>,
) -> Result<CoastFit, IdentifyError> {
    const WHAT: &str = "coast-down";
    check_samples(WHAT, &rec.t, &rec.omega)?;
    let nterms = terms.fit.iter().filter(|&&f| f).count();
    if nterms == 0 {
        return Err(IdentifyError::Invalid {
            what: "coast-down terms".into(),
            value: "none".into(),
            expected: "at least one of a, b·ω, c·ω²".into(),
        });
    }
    if !(terms.transition_speed > 0.0 && terms.transition_speed.is_finite()) {
        return Err(IdentifyError::Invalid {
            what: "transition speed".into(),
            value: format!("{}", terms.transition_speed),
            expected: "> 0 rad/s".into(),
        });
    }
    let (i0, i1) = match window {
        Some((a, b)) => window_indices(&rec.t, a, b),
        None => {
            let (a, b) = spinning(rec);
            let top = rec.omega[a..b].iter().copied().fold(0.0, f64::max);
            let noise = noise_level(&rec.omega[a..b]).max(1e-6 * top);
            let start = (a..b).find(|&i| rec.omega[i] < top - 10.0 * noise).map_or(a, |i| i.saturating_sub(1).max(a));
            (start, b)
        }
    };
    let (t, w) = (&rec.t[i0..i1], &rec.omega[i0..i1]);
    let needed = nterms + 3;
    if t.len() < needed {
        return Err(IdentifyError::TooFewPoints { what: format!("{WHAT}: speed readings"), needed, got: t.len() });
    }
    let wt = terms.transition_speed;
    let phi: Vec<Vec<f64>> = (0..3).map(|k| integral(t, w, |x| smooth_sign(x.abs(), wt) * x.abs().powi(k))).collect();
    let kint = known.map(|f| integral(t, w, f));
    let y: Vec<f64> = (0..t.len()).map(|i| w[i] - kint.as_ref().map_or(0.0, |c| c[i])).collect();
    let phi = &phi;
    let design = |cols: &[usize]| -> Vec<f64> {
        (0..t.len()).flat_map(|i| std::iter::once(1.0).chain(cols.iter().map(move |&k| -phi[k][i]))).collect()
    };
    let fit_subset = |cols: &[usize]| linear_least_squares(WHAT, &design(cols), cols.len() + 1, &y);
    let active: Vec<usize> = (0..3).filter(|&k| terms.fit[k]).collect();
    let mut full = fit_subset(&active)?;
    // σ from the unconstrained fit, widened for what its residuals show; the widening stated
    // is the drag terms' (ω₀'s is a nuisance)
    let plain = full.std.clone();
    full.check_residuals(&design(&active));
    let widening = (1..plain.len()).filter(|&j| plain[j] > 0.0).map(|j| full.std[j] / plain[j]).fold(1.0, f64::max);
    // non-negative least squares by enumeration of the subsets of the active terms
    let mut best: Option<(f64, Vec<usize>, super::LeastSquares)> = None;
    for mask in 1u32..(1 << active.len()) {
        let cols: Vec<usize> = active.iter().enumerate().filter(|(j, _)| mask >> j & 1 == 1).map(|(_, &k)| k).collect();
        let Ok(f) = fit_subset(&cols) else { continue };
        if f.coefficients[1..].iter().any(|&c| c < 0.0) {
            continue;
        }
        let ss: f64 = f.residuals.iter().map(|r| r * r).sum();
        if best.as_ref().is_none_or(|b| ss < b.0) {
            best = Some((ss, cols, f));
        }
    }
    let Some((_, cols, f)) = best else {
        return Err(IdentifyError::Degenerate {
            what: WHAT.into(),
            why: "no drag law with non-negative terms fits: does the speed fall?".into(),
        });
    };
    let mut coefficients = [0.0; 3];
    for (j, &k) in cols.iter().enumerate() {
        coefficients[k] = f.coefficients[j + 1];
    }
    let mut std = [0.0; 3];
    let mut covariance = [[0.0; 3]; 3];
    let nf = active.len() + 1;
    for (j, &k) in active.iter().enumerate() {
        std[k] = full.std[j + 1];
        for (l, &m) in active.iter().enumerate() {
            covariance[k][m] = full.covariance[(j + 1) * nf + l + 1];
        }
    }
    let mut warnings = Vec::new();
    for (k, name) in ["a", "b·ω", "c·ω²"].iter().enumerate() {
        if terms.fit[k] && !cols.contains(&k) {
            warnings.push(format!("the term {name} would be negative (accelerating): held at 0"));
        }
    }
    // the law kept, judged by its own residuals
    let check = ResidualCheck { widening, ..ResidualCheck::of(&f.residuals) };
    let missing = if terms.fit.iter().all(|&f| f) {
        "; the law a + b·ω + c·ω² misses the record: look at the fit plot, narrow the window (--from/--to)"
    } else {
        "; a term the law leaves out may be there: try the form with all three terms (windage: --form quadratic; \
         bearing-friction: --degree 2), or narrow the window (--from/--to)"
    };
    warnings.extend(check.warnings(WHAT, "", missing));
    let fitted: Vec<f64> = (0..t.len()).map(|i| w[i] - f.residuals[i]).collect();
    let lo = w.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = w.iter().copied().fold(0.0, f64::max);
    if hi - lo < 0.1 * hi {
        warnings.push(format!(
            "the speed spans only {lo:.1}–{hi:.1} rad/s: the terms are poorly separated over so narrow a range"
        ));
    }
    // the measured deceleration from block means (diagnostic, not used by the fit)
    let nb = (t.len() / 4).clamp(2, 60);
    let mean = |s: &[f64], a: usize, b: usize| s[a..b].iter().sum::<f64>() / (b - a) as f64;
    let blocks: Vec<(f64, f64)> = (0..nb)
        .map(|j| (j * t.len() / nb, (j + 1) * t.len() / nb))
        .map(|(a, b)| (mean(t, a, b), mean(w, a, b)))
        .collect();
    let derivative =
        blocks.windows(2).map(|p| (0.5 * (p[0].1 + p[1].1), (p[1].1 - p[0].1) / (p[1].0 - p[0].0))).collect();
    Ok(CoastFit {
        coefficients,
        std,
        covariance,
        terms,
        range: (lo, hi),
        window: (t[0], t[t.len() - 1]),
        omega0: f.coefficients[0],
        points: t.iter().copied().zip(w.iter().copied()).collect(),
        fitted,
        rms_speed: f.rms,
        derivative,
        check,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant deceleration: the line's slope is exact, and μ inverts (4.1) with the friction
    /// angle: a rotor of 7 kg, I = 5.8e-3 kg·m², R = 12.2 mm, μ = 0.204 decelerates at
    /// α = μ·m·g·R/(I·√(1+μ²)).
    #[test]
    fn friction_factor_inverts_the_sliding_journal() {
        let (m, i, r, mu): (f64, f64, f64, f64) = (7.0, 5.8e-3, 12.2e-3, 0.204);
        let w = m * 9.81;
        let alpha = mu * w * r / (i * (1.0 + mu * mu).sqrt());
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.005).collect();
        // the drop: held at 31.4 rad/s until 0.2 s, then the steady slide
        let omega: Vec<f64> = t.iter().map(|&x| if x < 0.2 { 31.4 } else { 31.4 - alpha * (x - 0.2) }).collect();
        let rec = SpeedRecord { t, omega, warnings: Vec::new() };
        let s = steady_deceleration(&rec, None, None).unwrap();
        assert!((s.deceleration - alpha).abs() < 1e-9 * alpha, "{s:?}");
        assert!(s.window.0 >= 0.195 && s.window.0 <= 0.25, "{:?}", s.window);
        let f = friction_factor(s.deceleration, s.std, i, r, w).unwrap();
        assert!((f.mu - mu).abs() < 1e-9, "{f:?}");
        // a curved record is never a steady deceleration
        let t: Vec<f64> = (0..400).map(|k| k as f64 * 0.01).collect();
        let omega = t.iter().map(|&x| 300.0 * (-x).exp()).collect();
        let rec = SpeedRecord { t, omega, warnings: Vec::new() };
        let r = steady_deceleration(&rec, None, None);
        assert!(matches!(r, Err(IdentifyError::NoValidWindow { .. })), "{r:?}");
    }

    /// dω/dt = −(b·ω + c·ω²) has the closed form ω(t) = b·ω₀/((b + c·ω₀)·e^{bt} − c·ω₀); the
    /// integrated fit recovers b and c to the integration error of the trapezoidal rule.
    #[test]
    fn coast_down_recovers_a_closed_form() {
        let (b, c, w0) = (0.2, 2e-4, 500.0);
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * 0.0025).collect();
        let omega = t.iter().map(|&x| b * w0 / ((b + c * w0) * (b * x).exp() - c * w0)).collect();
        let rec = SpeedRecord { t, omega, warnings: Vec::new() };
        let terms = CoastTerms { fit: [false, true, true], transition_speed: 0.1 };
        let f = fit_coast_down(&rec, terms, None, None).unwrap();
        assert!((f.coefficients[1] - b).abs() < 1e-5 * b, "{f:?}");
        assert!((f.coefficients[2] - c).abs() < 1e-4 * c, "{:?}", f.coefficients);
        // a known part is removed first: the same record with b known leaves c
        let known = |w: f64| -b * w;
        let terms = CoastTerms { fit: [false, false, true], transition_speed: 0.1 };
        let g = fit_coast_down(&rec, terms, Some(&known), None).unwrap();
        assert!((g.coefficients[2] - c).abs() < 1e-4 * c, "{:?}", g.coefficients);
    }

    /// A speed held between once-per-revolution pulses becomes one reading per pulse, at the
    /// middle of the revolution it measured; a keyphasor gives the same, and a dropped pulse is
    /// skipped with a warning.
    #[test]
    fn pickup_signals() {
        let (w0, alpha, fs) = (100.0, 10.0, 10_000.0);
        let theta = |t: f64| w0 * t - 0.5 * alpha * t * t;
        let t: Vec<f64> = (0..20_000).map(|k| k as f64 / fs).collect();
        let pulse: Vec<f64> = t
            .iter()
            .map(|&x| if (theta(x) / (2.0 * std::f64::consts::PI)).fract() < 0.1 { 1.0 } else { 0.0 })
            .collect();
        let rec = speed_from_keyphasor(&t, &pulse, 1).unwrap();
        assert!(rec.warnings.is_empty());
        for (&x, &w) in rec.t.iter().zip(&rec.omega) {
            // edges interpolated on the 0.1 ms grid of a square pulse: ±0.05 ms each, ω·dt/T
            assert!((w - (w0 - alpha * x)).abs() < 0.2, "{x} {w}");
        }
        let n = rec.t.len();
        let mut dropped = pulse.clone();
        let k = t.iter().position(|&x| x > rec.t[n / 2]).unwrap();
        let mut j = k;
        while dropped[j] == 0.0 {
            j += 1;
        }
        while dropped[j] == 1.0 {
            dropped[j] = 0.0;
            j += 1;
        }
        let d = speed_from_keyphasor(&t, &dropped, 1).unwrap();
        assert_eq!(d.t.len(), n - 2, "{:?}", d.warnings);
        assert!(d.warnings[0].contains("dropped pulse"), "{:?}", d.warnings);
        // the held signal: each reading from the period that ended at the last pulse
        let mut held = vec![w0; t.len()];
        let edges: Vec<usize> = (1..t.len()).filter(|&i| pulse[i] > pulse[i - 1]).collect();
        for p in edges.windows(2) {
            let v = 2.0 * std::f64::consts::PI / (t[p[1]] - t[p[0]]);
            held[p[1]..].iter_mut().for_each(|h| *h = v);
        }
        let h = speed_from_samples(&t, &held, 1).unwrap();
        assert_eq!(h.t.len(), edges.len() - 1);
        for (&x, &w) in h.t.iter().zip(&h.omega) {
            // the pulses are seen on the 0.1 ms sample grid: 2π/T to ω·dt/T ≈ 0.16 rad/s
            assert!((w - (w0 - alpha * x)).abs() < 0.2, "{x} {w}");
        }
    }
}
