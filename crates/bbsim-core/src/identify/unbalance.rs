//! Unbalance from levitated runs at several speeds (thesis §4.4, eq. 4.3–4.4).
//!
//! Per record (one speed): the synchronous (1×) orbit of each plane, phase-locked to the rotor
//! angle θ (a keyphasor, or θ = ∫Ω dt), by least squares over whole revolutions
//! ([`synchronous_orbit`]): z = x + i·y = A·e^{iθ} + B·e^{−iθ} + D, A the forward orbit.
//!
//! Per speed Ω, the unbalance u_p = m·e·e^{iφ} of each plane p, in one of two force balances
//! ([`ForceBalance`]):
//! - [`ForceBalance::AmbForce`], the thesis' (4.3): the AMB force F = K·r + C·ṙ of the plane's
//!   orbit, Z(Ω)·A with Z = K + iΩC, is the unbalance force Ω²·u. The rotor's own inertia is
//!   neglected: valid well below the first rigid-body mode only.
//! - [`ForceBalance::Model`]: the model's rotor (mass, gyroscopics, shaft) and AMBs give the
//!   levitated receptance H(Ω) (forward orbit at each plane's sensor per unit unbalance at each
//!   plane); u = H⁻¹·A. Exact for a linear machine, at any speed.
//!
//! Then (4.4) per plane: |F_p| = m·e·Ω² fitted over the speeds by least squares (σ from the
//! residuals), and the phase φ_p = arg u_p at the lowest speed (the thesis takes the phase "at
//! low speed in order to minimise the effect that the phase shifts of the AMBs have").
//!
//! The shape (4.4) is tested against the orbits' noise: when the residuals are larger than the
//! noise explains (χ²/ν above its 0.1 % point), the per-speed estimates m̂ᵢ = |Fᵢ|/Ωᵢ² differ
//! systematically (for the AMB-force balance: the rotor's rigid-body modes in the speed range),
//! their deviations do not average out over the speeds, and σ(m·e) is their spread about the
//! fit with the fit's weights Ωᵢ⁴, √(Σ Ωᵢ⁴(m̂ᵢ − m·e)²/Σ Ωᵢ⁴) (= the least-squares σ times
//! √(n − 1)), with a warning.

use faer::{c64, Mat};

use super::{linear_least_squares, IdentifyError};
use crate::model::amb::AmbModel;
use crate::model::rotor::RotorMatrices;
use crate::model::Model;

/// The synchronous orbit of one plane in one record.
#[derive(Debug, Clone, PartialEq)]
pub struct SyncOrbit {
    /// Mean speed over the revolutions used, signed (negative for a clockwise rotor), rad/s.
    pub speed: f64,
    /// Forward 1× orbit A (z = A·e^{iθ}), complex, m.
    pub forward: c64,
    /// One σ of Re A and of Im A (from the residuals), m.
    pub forward_std: f64,
    /// Backward 1× orbit B (z = B·e^{−iθ}), m.
    pub backward: c64,
    /// Static offset D (x + i·y), m.
    pub offset: c64,
    /// Whole revolutions used.
    pub revolutions: usize,
    /// Samples used.
    pub samples: usize,
    /// RMS of the residual (noise and non-synchronous motion) of x and y, m.
    pub residual_rms: f64,
}

/// The 1× orbit of (x, y) locked to the angle `theta` (rad, signed: θ decreases for a
/// clockwise rotor), over the whole revolutions of the samples where `use_sample` is true:
/// least squares of x = a₀ + a₁cos θ + a₂sin θ, y = b₀ + b₁cos θ + b₂sin θ, so A = (P − iQ)/2,
/// B = (P + iQ)/2 with P = a₁ + i·b₁, Q = a₂ + i·b₂. Needs at least 3 whole revolutions.
pub fn synchronous_orbit(
    what: &str,
    t: &[f64],
    x: &[f64],
    y: &[f64],
    theta: &[f64],
    use_sample: &[bool],
) -> Result<SyncOrbit, IdentifyError> {
    let n = t.len();
    if x.len() != n || y.len() != n || theta.len() != n || use_sample.len() != n {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: column lengths"),
            value: format!("{n}, {}, {}, {}, {}", x.len(), y.len(), theta.len(), use_sample.len()),
            expected: "equal lengths".into(),
        });
    }
    let idx: Vec<usize> =
        (0..n).filter(|&i| use_sample[i] && [t[i], x[i], y[i], theta[i]].iter().all(|v| v.is_finite())).collect();
    let (Some(&first), Some(&last)) = (idx.first(), idx.last()) else {
        return Err(IdentifyError::TooFewPoints { what: what.into(), needed: 3, got: 0 });
    };
    let tau = std::f64::consts::TAU;
    let turns = ((theta[last] - theta[first]).abs() / tau + 1e-9).floor();
    if turns < 3.0 {
        return Err(IdentifyError::TooFewPoints {
            what: format!("{what}: whole revolutions"),
            needed: 3,
            got: turns as usize,
        });
    }
    let dir = (theta[last] - theta[first]).signum();
    let end = turns * tau;
    let used: Vec<usize> = idx.into_iter().filter(|&i| dir * (theta[i] - theta[first]) < end).collect();
    let mut a = Vec::with_capacity(3 * used.len());
    for &i in &used {
        let (s, c) = theta[i].sin_cos();
        a.extend_from_slice(&[1.0, c, s]);
    }
    let bx: Vec<f64> = used.iter().map(|&i| x[i]).collect();
    let by: Vec<f64> = used.iter().map(|&i| y[i]).collect();
    let mut fx = linear_least_squares(&format!("{what}: 1× fit of x"), &a, 3, &bx)?;
    let mut fy = linear_least_squares(&format!("{what}: 1× fit of y"), &a, 3, &by)?;
    // σ widened for residuals correlated in time (a slow drift averages out of the 1× terms,
    // a noise correlated over a revolution does not: the AR(1) sandwich keeps both apart)
    fx.check_residuals(&a);
    fy.check_residuals(&a);
    let p = c64::new(fx.coefficients[1], fy.coefficients[1]);
    let q = c64::new(fx.coefficients[2], fy.coefficients[2]);
    let i = c64::new(0.0, 1.0);
    // Re A = (a₁ + b₂)/2, Im A = (b₁ − a₂)/2: each has σ² = (σ²(a₁) + σ²(b₂))/4 (independent fits)
    let var = 0.25 * (fx.std[1].powi(2) + fy.std[2].powi(2)).max(fy.std[1].powi(2) + fx.std[2].powi(2));
    let (t0, t1) = (t[used[0]], t[*used.last().unwrap_or(&used[0])]);
    let (th0, th1) = (theta[used[0]], theta[*used.last().unwrap_or(&used[0])]);
    if t1 <= t0 {
        return Err(IdentifyError::Degenerate { what: what.into(), why: "the time does not increase".into() });
    }
    Ok(SyncOrbit {
        speed: (th1 - th0) / (t1 - t0),
        forward: (p - i * q) * 0.5,
        forward_std: var.sqrt(),
        backward: (p + i * q) * 0.5,
        offset: c64::new(fx.coefficients[0], fy.coefficients[0]),
        revolutions: turns as usize,
        samples: used.len(),
        residual_rms: ((fx.rms.powi(2) + fy.rms.powi(2)) / 2.0).sqrt(),
    })
}

/// The rotor angle from a once-per-revolution keyphasor.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyphasorAngle {
    /// θ at each sample, rad: θ = s·2π·(n_k + (t − t_k)/(t_{k+1} − t_k)) between pulses k and
    /// k + 1 (s = ±1 the spin sign, n_k the turns up to pulse k, dropped pulses counted), so
    /// θ ≡ 0 at each pulse.
    pub theta: Vec<f64>,
    /// Whether the sample lies between two good pulses (not before the first, after the last,
    /// or in a revolution with a dropped pulse).
    pub valid: Vec<bool>,
    /// Pulse times, s.
    pub pulses: Vec<f64>,
    /// Mean speed |Ω| from the good revolutions, rad/s.
    pub speed: f64,
    /// What was wrong with the pulse train (dropped or extra pulses), with times.
    pub warnings: Vec<String>,
}

/// The rotor angle from a keyphasor `signal` (one pulse per revolution): the rising edges
/// through the half height, each timed by linear interpolation between the two samples about
/// it (for a one-sample pulse, half a sample before it: the mean of a crossing uniformly
/// distributed over the sample interval). An interval longer than 1.5 median intervals is a
/// dropped pulse: its samples are left out (`valid` false) with a warning; a pulse less than
/// 0.5 median intervals after the previous one is an extra pulse, ignored with a warning.
pub fn keyphasor_angle(what: &str, t: &[f64], signal: &[f64], spin_sign: f64) -> Result<KeyphasorAngle, IdentifyError> {
    let n = t.len();
    if signal.len() != n {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: keyphasor length"),
            value: signal.len().to_string(),
            expected: format!("{n} samples, as the time"),
        });
    }
    let (lo, hi) = signal
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if hi <= lo {
        return Err(IdentifyError::Degenerate { what: what.into(), why: "the keyphasor signal is constant".into() });
    }
    let level = 0.5 * (lo + hi);
    let mut edges = Vec::new();
    for i in 1..n {
        let (a, b) = (signal[i - 1], signal[i]);
        if a < level && b >= level && t[i] > t[i - 1] {
            edges.push(t[i - 1] + (t[i] - t[i - 1]) * (level - a) / (b - a));
        }
    }
    if edges.len() < 4 {
        return Err(IdentifyError::TooFewPoints {
            what: format!("{what}: keyphasor pulses"),
            needed: 4,
            got: edges.len(),
        });
    }
    let median = {
        let mut d: Vec<f64> = edges.windows(2).map(|w| w[1] - w[0]).collect();
        d.sort_by(f64::total_cmp);
        d[d.len() / 2]
    };
    let mut warnings = Vec::new();
    let mut pulses = vec![edges[0]];
    for &e in &edges[1..] {
        let prev = *pulses.last().unwrap_or(&e);
        if e - prev < 0.5 * median {
            warnings.push(format!("{what}: an extra keyphasor pulse at t = {e:.6} s, ignored"));
        } else {
            pulses.push(e);
        }
    }
    // good intervals: about one median long
    let good: Vec<bool> = pulses.windows(2).map(|w| w[1] - w[0] <= 1.5 * median).collect();
    for (k, w) in pulses.windows(2).enumerate() {
        if !good[k] {
            let missing = ((w[1] - w[0]) / median).round() - 1.0;
            warnings.push(format!(
                "{what}: the keyphasor drops {} pulse(s) between t = {:.6} s and {:.6} s; that interval is left out",
                missing.max(1.0),
                w[0],
                w[1]
            ));
        }
    }
    let (mut turns, mut time) = (0.0, 0.0);
    for (k, w) in pulses.windows(2).enumerate() {
        if good[k] {
            turns += 1.0;
            time += w[1] - w[0];
        }
    }
    if turns < 3.0 {
        return Err(IdentifyError::TooFewPoints {
            what: format!("{what}: good keyphasor revolutions"),
            needed: 3,
            got: turns as usize,
        });
    }
    let tau = std::f64::consts::TAU;
    // the turn count at each pulse, the dropped ones counted (θ stays continuous across them)
    let mut turn_at = vec![0.0; pulses.len()];
    for k in 1..pulses.len() {
        turn_at[k] = turn_at[k - 1] + ((pulses[k] - pulses[k - 1]) / median).round().max(1.0);
    }
    let mut theta = vec![0.0; n];
    let mut valid = vec![false; n];
    let mut k = 0usize;
    for i in 0..n {
        while k + 1 < pulses.len() && t[i] >= pulses[k + 1] {
            k += 1;
        }
        if k + 1 < pulses.len() && t[i] >= pulses[k] {
            let frac = (t[i] - pulses[k]) / (pulses[k + 1] - pulses[k]);
            theta[i] = spin_sign * tau * (turn_at[k] + frac * (turn_at[k + 1] - turn_at[k]));
            valid[i] = good[k];
        }
    }
    Ok(KeyphasorAngle { theta, valid, pulses, speed: tau * turns / time, warnings })
}

/// θ = s·∫|Ω| dt (trapezoids) from a speed signal |Ω| (rad/s), with θ = s·|Ω(t₀)|·t₀ at the
/// first sample: the angle reference is θ = 0 at t = 0, as in a bbsim record.
pub fn angle_from_speed(t: &[f64], speed: &[f64], spin_sign: f64) -> Vec<f64> {
    let mut theta = Vec::with_capacity(t.len());
    let mut th = match (t.first(), speed.first()) {
        (Some(t0), Some(w0)) => w0.abs() * t0,
        _ => 0.0,
    };
    for i in 0..t.len().min(speed.len()) {
        if i > 0 {
            th += 0.5 * (speed[i].abs() + speed[i - 1].abs()) * (t[i] - t[i - 1]);
        }
        theta.push(spin_sign * th);
    }
    theta
}

/// The complex dynamic stiffness Z(Ω) = k + iΩ·c of an AMB for the synchronous whirl at the
/// signed speed Ω (the force on the rotor is −Z·A): the linear model's k, c, or the controller
/// model's [`AmbParams::dynamic_stiffness`](crate::model::amb::AmbParams::dynamic_stiffness)
/// at |Ω|.
pub fn amb_dynamic_stiffness(amb: &AmbModel, speed: f64) -> c64 {
    let [k, c] = match amb {
        AmbModel::Linear { stiffness, damping } => [*stiffness, *damping],
        AmbModel::Controller(p) => p.dynamic_stiffness(speed.abs()),
    };
    c64::new(k, speed * c)
}

/// One unbalance plane of the model balance: where the unbalance sits and where its orbit is
/// measured.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelPlane {
    /// Node of the unbalance plane.
    pub unbalance_node: usize,
    /// Node of the measurement (the plane's AMB sensor).
    pub sensor_node: usize,
}

/// How the unbalance force of each plane follows from the measured orbits.
#[derive(Debug, Clone)]
pub enum ForceBalance<'a> {
    /// The thesis (4.3): the AMB force Z_p(Ω)·A_p of each plane's orbit is its unbalance force;
    /// one AMB model per plane. The rotor's inertia is neglected.
    AmbForce(Vec<AmbModel>),
    /// The model's rotor and AMBs (each AMB's force from its sensor node, the controller's
    /// negative stiffness ks at its actuator, raised on each axis by the static load the
    /// magnets carry): u = H(Ω)⁻¹·A.
    Model { model: &'a Model, planes: Vec<ModelPlane> },
}

/// The forward orbits of all planes at one speed (one record).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPoint {
    /// The record, for messages.
    pub label: String,
    /// Signed speed, rad/s.
    pub speed: f64,
    /// Forward 1× orbit of each plane, m.
    pub orbits: Vec<c64>,
    /// One σ of the real and of the imaginary part of each orbit ([`SyncOrbit::forward_std`]),
    /// m: for the phase's uncertainty.
    pub orbit_std: Vec<f64>,
}

/// The fit of one plane.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneFit {
    /// m·e, kg·m.
    pub magnitude: f64,
    /// One σ of m·e, kg·m: [`PlaneFit::fit_std`] when the shape (4.4) holds, else the spread of
    /// the per-speed estimates about the fit (module docs).
    pub magnitude_std: f64,
    /// The least-squares σ of m·e from the residuals of (4.4), σ² = ‖r‖²/((n − 1)·Σ Ω⁴), kg·m:
    /// the noise's share, right when the residuals are independent.
    pub fit_std: f64,
    /// The per-speed estimates |F|/Ω² = |u|, kg·m.
    pub estimates: Vec<f64>,
    /// χ²/ν of the residuals against the noise of |F| (the orbits' σ through the balance),
    /// ν = n − 1.
    pub chi2_reduced: f64,
    /// Whether the residuals are within the noise (χ²/ν at most its 0.1 % point): (4.4) holds.
    pub shape_holds: bool,
    /// φ = arg u at the lowest speed, rad in (−π, π].
    pub phase: f64,
    /// One σ of φ from the orbits' σ at that speed (propagated through the balance), rad.
    pub phase_std: f64,
    /// Spread (RMS about the low-speed phase) of arg u over all speeds, rad: how much the
    /// balance's phase moves with speed (near 0 for an exact balance).
    pub phase_spread: f64,
    /// Coefficient of determination of |F| = m·e·Ω² (uncentred: 1 − ‖r‖²/‖|F|‖²).
    pub r2: f64,
    /// The unbalance force Ω²·u at each speed (complex), N.
    pub forces: Vec<c64>,
    /// Residuals |F| − m·e·Ω², N.
    pub residuals: Vec<f64>,
}

/// The unbalance of every plane.
#[derive(Debug, Clone, PartialEq)]
pub struct UnbalanceFit {
    pub planes: Vec<PlaneFit>,
    /// The speeds used, signed, rad/s.
    pub speeds: Vec<f64>,
    /// The speed the phases were taken at, rad/s.
    pub phase_speed: f64,
    pub warnings: Vec<String>,
}

/// Two records' speeds within this fraction of each other are one speed for the fit (1 %).
pub const DISTINCT_SPEED: f64 = 0.01;

/// The unbalance per plane from the orbits at several speeds (module docs). Needs at least 3
/// distinct speeds ([`DISTINCT_SPEED`]); every point must have one orbit per plane.
pub fn fit_unbalance(points: &[SpeedPoint], balance: &ForceBalance<'_>) -> Result<UnbalanceFit, IdentifyError> {
    let what = "unbalance";
    if points.len() < 3 {
        return Err(IdentifyError::TooFewPoints { what: format!("{what}: speeds"), needed: 3, got: points.len() });
    }
    // (4.4) is a curve in Ω: three records at one speed give it no shape, and a zero spread
    let mut distinct: Vec<f64> = points.iter().map(|p| p.speed.abs()).collect();
    distinct.sort_by(f64::total_cmp);
    distinct.dedup_by(|b, a| (*b - *a).abs() <= DISTINCT_SPEED * a.abs());
    if distinct.len() < 3 {
        return Err(IdentifyError::TooFewPoints {
            what: format!(
                "{what}: distinct speeds (records within {:.0} % of each other's speed count once; given: {})",
                DISTINCT_SPEED * 100.0,
                points.iter().map(|p| format!("{:.1} rad/s", p.speed.abs())).collect::<Vec<_>>().join(", ")
            ),
            needed: 3,
            got: distinct.len(),
        });
    }
    let np = match balance {
        ForceBalance::AmbForce(a) => a.len(),
        ForceBalance::Model { planes, .. } => planes.len(),
    };
    if np == 0 {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: planes"),
            value: "0".into(),
            expected: "at least one".into(),
        });
    }
    for p in points {
        if p.orbits.len() != np
            || p.orbit_std.len() != np
            || !(p.speed.is_finite() && p.speed != 0.0)
            || p.orbits.iter().any(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            return Err(IdentifyError::Invalid {
                what: format!("{what}: {}", p.label),
                value: format!("{} orbits at {} rad/s", p.orbits.len(), p.speed),
                expected: format!("{np} finite orbits at a non-zero speed"),
            });
        }
    }
    let mut warnings = Vec::new();
    // u = G·A per speed and plane, G the balance's matrix (planes × planes)
    let mut u: Vec<Vec<c64>> = Vec::with_capacity(points.len());
    let mut u_std: Vec<Vec<f64>> = Vec::with_capacity(points.len());
    for p in points {
        let w = p.speed;
        let g: Vec<c64> = match balance {
            ForceBalance::AmbForce(ambs) => (0..np * np)
                .map(|k| {
                    if k / np == k % np {
                        amb_dynamic_stiffness(&ambs[k / np], w) / (w * w)
                    } else {
                        c64::new(0.0, 0.0)
                    }
                })
                .collect(),
            ForceBalance::Model { model, planes } => {
                let h = levitated_receptance(model, planes, w)?;
                invert_complex(&h, np).ok_or_else(|| IdentifyError::Degenerate {
                    what: format!("{what}: {}", p.label),
                    why: format!("the receptance of the planes is singular at {w:.1} rad/s"),
                })?
            }
        };
        u.push((0..np).map(|r| (0..np).map(|s| g[r * np + s] * p.orbits[s]).sum()).collect());
        u_std.push(
            (0..np)
                .map(|r| (0..np).map(|s| (g[r * np + s].norm() * p.orbit_std[s]).powi(2)).sum::<f64>().sqrt())
                .collect(),
        );
    }
    let lowest =
        (0..points.len()).min_by(|&a, &b| points[a].speed.abs().total_cmp(&points[b].speed.abs())).unwrap_or(0);
    let speeds: Vec<f64> = points.iter().map(|p| p.speed).collect();
    let w2: Vec<f64> = speeds.iter().map(|w| w * w).collect();
    let mut planes = Vec::with_capacity(np);
    for j in 0..np {
        let forces: Vec<c64> = u.iter().zip(&w2).map(|(r, w2)| r[j] * *w2).collect();
        let mag: Vec<f64> = forces.iter().map(|f| f.norm()).collect();
        let ls = linear_least_squares(&format!("{what}: plane {}", j + 1), &w2, 1, &mag)?;
        let ss: f64 = ls.residuals.iter().map(|r| r * r).sum();
        let tot: f64 = mag.iter().map(|m| m * m).sum();
        let r2 = if tot > 0.0 { 1.0 - ss / tot } else { 0.0 };
        let estimates: Vec<f64> = u.iter().map(|r| r[j].norm()).collect();
        // the noise of |F| per speed: the orbits' σ through the balance, and a rounding floor
        let chi2: f64 = (0..points.len())
            .map(|i| {
                let s2 = (w2[i] * u_std[i][j]).powi(2) + (1e-9 * mag[i]).powi(2);
                let r2 = ls.residuals[i].powi(2);
                if r2 == 0.0 {
                    0.0
                } else if s2 > 0.0 {
                    r2 / s2
                } else {
                    f64::INFINITY
                }
            })
            .sum();
        let nu = (points.len() - 1) as f64;
        let chi2_reduced = chi2 / nu;
        let shape_holds = chi2_reduced <= chi2_upper_point(nu);
        let magnitude_std = if shape_holds { ls.std[0] } else { ls.std[0] * nu.sqrt() };
        if !shape_holds {
            let (lo, hi) = estimates.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
            warnings.push(format!(
                "{what}: plane {}: the shape |F| = m·e·Ω² (4.4) does not hold over these speeds: r² = {r2:.3}, the per-speed m·e = |F|/Ω² run from {:.1} to {:.1} g·mm, the residuals' χ²/ν against the orbits' noise is {:.3e}; σ(m·e) is their spread about the fit ({:.2} g·mm), not the fit's {:.2} g·mm",
                j + 1,
                lo * 1e6,
                hi * 1e6,
                chi2_reduced,
                magnitude_std * 1e6,
                ls.std[0] * 1e6
            ));
        }
        let phase = u[lowest][j].arg();
        let phase_std = u_std[lowest][j] / u[lowest][j].norm().max(f64::MIN_POSITIVE);
        let spread = (u.iter().map(|r| wrap(r[j].arg() - phase).powi(2)).sum::<f64>() / u.len() as f64).sqrt();
        if ls.coefficients[0] <= 0.0 {
            warnings.push(format!("{what}: plane {}: the fitted m·e is not positive", j + 1));
        }
        planes.push(PlaneFit {
            magnitude: ls.coefficients[0].max(0.0),
            magnitude_std,
            fit_std: ls.std[0],
            estimates,
            chi2_reduced,
            shape_holds,
            phase,
            phase_std: phase_std.min(std::f64::consts::PI),
            phase_spread: spread,
            r2,
            forces,
            residuals: ls.residuals,
        });
    }
    if let ForceBalance::AmbForce(_) = balance {
        warnings.push(
            "the AMB force balance (4.3) neglects the rotor's inertia: valid well below the first rigid-body mode (give the model for the exact balance)"
                .into(),
        );
    }
    Ok(UnbalanceFit { planes, speeds, phase_speed: points[lowest].speed, warnings })
}

/// The upper 0.1 % point of χ²/ν with ν degrees of freedom (Wilson–Hilferty: within 1 % of
/// the exact quantile: 2 % at ν = 2, 0.6 % at ν = 9).
fn chi2_upper_point(nu: f64) -> f64 {
    let a = 2.0 / (9.0 * nu);
    (1.0 - a + 3.090_232 * a.sqrt()).powi(3)
}

/// An angle wrapped into (−π, π].
fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    let r = a - tau * (a / tau).round();
    if r <= -std::f64::consts::PI {
        r + tau
    } else {
        r
    }
}

/// H(Ω), row-major planes × planes: `H[s][p]` is the forward orbit at plane s's sensor for a unit
/// unbalance (1 kg·m, phase 0) at plane p, from the model's levitated rotor at the signed speed
/// Ω: D(Ω)·Q = F with D = K − Ω²M + iΩ(C + ΩG) plus each AMB's Z at its nodes; a unit
/// unbalance is F̂ = Ω²·(1, −i) at (x, y) of its node, and the forward orbit (Q_x + i·Q_y)/2.
pub fn levitated_receptance(model: &Model, planes: &[ModelPlane], speed: f64) -> Result<Vec<c64>, IdentifyError> {
    let what = "unbalance: the model's receptance";
    let m = RotorMatrices::assemble(&model.rotor)
        .map_err(|e| IdentifyError::Degenerate { what: what.into(), why: e.to_string() })?;
    let n = m.n_dof();
    let nodes = m.node_z.len();
    if let Some(p) = planes.iter().find(|p| p.unbalance_node >= nodes || p.sensor_node >= nodes) {
        return Err(IdentifyError::Invalid {
            what: what.into(),
            value: format!("nodes {} and {}", p.unbalance_node, p.sensor_node),
            expected: format!("nodes below {nodes}"),
        });
    }
    let (k, c, mass) = (m.stiffness_at(speed.abs()), m.damping_at(speed.abs()), m.mass_at(speed.abs()));
    let w = speed;
    let mut d = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(k[(i, j)] - w * w * mass[(i, j)], w * (c[(i, j)] + w * m.gyroscopic[(i, j)]))
    });
    let rows = |node: usize| [m.basis_row(4 * node), m.basis_row(4 * node + 1)];
    // d += z · rᵀ(force dof) · r(displacement dof)
    let mut add = |fr: &[f64], xr: &[f64], z: c64| {
        for i in (0..n).filter(|&i| fr[i] != 0.0) {
            for j in (0..n).filter(|&j| xr[j] != 0.0) {
                d[(i, j)] += z * (fr[i] * xr[j]);
            }
        }
    };
    let loads = static_amb_loads(model);
    for (amb, load) in model.ambs.iter().zip(&loads) {
        let (act, sen) = (rows(amb.actuator), rows(amb.sensor));
        match &amb.model {
            AmbModel::Linear { .. } => {
                let z = amb_dynamic_stiffness(&amb.model, w);
                for a in 0..2 {
                    add(&act[a], &act[a], z);
                }
            }
            AmbModel::Controller(p) => {
                // K(jω) = ki·C·G − ks: the loop acts on the sensor reading, −ks on the gap at
                // the actuator
                let ks = p.position_stiffness();
                let z = amb_dynamic_stiffness(&amb.model, w) + ks;
                for a in 0..2 {
                    // about the levitated point the magnets carry the static load with
                    // i0 ± i_c, i_c = F/ki: ∂F/∂x = 4·Km·(i0² + i_c²)/g0³ = ks·(1 + (i_c/i0)²)
                    let ic = load[a] / p.current_stiffness();
                    let ks_axis = ks * (1.0 + (ic / p.bias_current).powi(2));
                    add(&act[a], &sen[a], z);
                    add(&act[a], &act[a], c64::new(-ks_axis, 0.0));
                }
            }
        }
    }
    let np = planes.len();
    let rhs = Mat::<c64>::from_fn(n, np, |i, p| {
        let [rx, ry] = rows(planes[p].unbalance_node);
        c64::new(rx[i] * w * w, -ry[i] * w * w)
    });
    use faer::linalg::solvers::Solve;
    let q = d.partial_piv_lu().solve(&rhs);
    let mut h = vec![c64::new(0.0, 0.0); np * np];
    for (s, plane) in planes.iter().enumerate() {
        let [rx, ry] = rows(plane.sensor_node);
        for p in 0..np {
            let qx: c64 = (0..n).map(|i| q[(i, p)] * rx[i]).sum();
            let qy: c64 = (0..n).map(|i| q[(i, p)] * ry[i]).sum();
            h[s * np + p] = (qx + c64::new(0.0, 1.0) * qy) * 0.5;
        }
    }
    if h.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return Err(IdentifyError::Degenerate {
            what: what.into(),
            why: format!("the levitated rotor has no steady orbit at {w:.1} rad/s"),
        });
    }
    Ok(h)
}

/// The static force (x, y) each AMB carries, N: the lever rule of the rotor's weight over two
/// AMBs (exact for two supports, statically determinate), the weight shared equally by more;
/// none without gravity.
fn static_amb_loads(model: &Model) -> Vec<[f64; 2]> {
    let n = model.ambs.len();
    let weight = [model.gravity[0] * model.rotor.total_mass(), model.gravity[1] * model.rotor.total_mass()];
    let z = model.rotor.node_positions();
    let share: Vec<f64> = match model.ambs.as_slice() {
        [a, b] => {
            let (za, zb, zc) = (z[a.actuator], z[b.actuator], model.rotor.centre_of_mass());
            if (zb - za).abs() > 0.0 {
                vec![(zb - zc) / (zb - za), (zc - za) / (zb - za)]
            } else {
                vec![0.5, 0.5]
            }
        }
        _ => vec![1.0 / n.max(1) as f64; n],
    };
    share.iter().map(|s| [-s * weight[0], -s * weight[1]]).collect()
}

/// The inverse of the small complex matrix `h` (row-major n×n) by Gauss–Jordan elimination
/// with partial pivoting; `None` when singular.
fn invert_complex(h: &[c64], n: usize) -> Option<Vec<c64>> {
    let zero = c64::new(0.0, 0.0);
    let mut m: Vec<c64> = h.to_vec();
    let mut inv: Vec<c64> = (0..n * n).map(|k| if k / n == k % n { c64::new(1.0, 0.0) } else { zero }).collect();
    let scale = h.iter().map(|z| z.norm()).fold(0.0, f64::max);
    for col in 0..n {
        let piv = (col..n).max_by(|&i, &j| m[i * n + col].norm().total_cmp(&m[j * n + col].norm()))?;
        let pivot = m[piv * n + col].norm();
        if pivot <= 1e-12 * scale || pivot.is_nan() {
            return None;
        }
        for k in 0..n {
            m.swap(col * n + k, piv * n + k);
            inv.swap(col * n + k, piv * n + k);
        }
        let d = m[col * n + col];
        for k in 0..n {
            m[col * n + k] /= d;
            inv[col * n + k] /= d;
        }
        for r in (0..n).filter(|&r| r != col) {
            let f = m[r * n + col];
            for k in 0..n {
                let (a, b) = (m[col * n + k], inv[col * n + k]);
                m[r * n + k] -= f * a;
                inv[r * n + k] -= f * b;
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }
    }

    /// A forward and a backward orbit and an offset, at a clockwise speed, are separated
    /// exactly (to rounding) over whole revolutions.
    #[test]
    fn synchronous_orbit_separates_forward_backward_and_offset() {
        let w = -300.0;
        let (a, b, d) = (c64::new(3e-6, -4e-6), c64::new(-1e-6, 0.5e-6), c64::new(20e-6, -80e-6));
        let t: Vec<f64> = (0..5000).map(|i| i as f64 * 1e-4).collect();
        let th: Vec<f64> = t.iter().map(|t| w * t + 0.3).collect();
        let z: Vec<c64> = th.iter().map(|&th| a * c64::cis(th) + b * c64::cis(-th) + d).collect();
        let x: Vec<f64> = z.iter().map(|z| z.re).collect();
        let y: Vec<f64> = z.iter().map(|z| z.im).collect();
        let o = synchronous_orbit("test", &t, &x, &y, &th, &vec![true; t.len()]).unwrap();
        assert!((o.forward - a).norm() < 1e-15, "{:?}", o.forward);
        assert!((o.backward - b).norm() < 1e-15);
        assert!((o.offset - d).norm() < 1e-15);
        assert!((o.speed - w).abs() < 1e-9);
        assert_eq!(o.revolutions, (300.0 * 0.4999 / std::f64::consts::TAU) as usize);
        let short = synchronous_orbit("test", &t[..500], &x[..500], &y[..500], &th[..500], &[true; 500]);
        assert!(matches!(short, Err(IdentifyError::TooFewPoints { .. })), "{short:?}");
    }

    /// Noise of σ per axis gives σ_A ≈ σ/√N per component (N samples), and the reported σ
    /// says so.
    #[test]
    fn synchronous_orbit_std_matches_the_noise() {
        let mut r = lcg(7);
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 1e-4).collect();
        let th: Vec<f64> = t.iter().map(|t| 400.0 * t).collect();
        let x: Vec<f64> = th.iter().map(|th| 1e-5 * th.cos() + 2e-6 * 3f64.sqrt() * 2.0 * r()).collect();
        let y: Vec<f64> = th.iter().map(|th| 1e-5 * th.sin() + 2e-6 * 3f64.sqrt() * 2.0 * r()).collect();
        let o = synchronous_orbit("test", &t, &x, &y, &th, &vec![true; t.len()]).unwrap();
        let expect = 2e-6 / (o.samples as f64).sqrt();
        assert!((o.forward_std / expect - 1.0).abs() < 0.1, "{} vs {expect}", o.forward_std);
        assert!((o.residual_rms / 2e-6 - 1.0).abs() < 0.05);
    }

    /// A one-sample pulse per revolution gives θ within half a sample of the truth; a dropped
    /// pulse leaves its interval out with a warning; an extra pulse is ignored.
    #[test]
    fn keyphasor_times_and_dropped_pulses() {
        let (dt, w) = (1e-4, 200.0);
        let t: Vec<f64> = (0..6000).map(|i| i as f64 * dt).collect();
        let turn = |t: f64| (w * t / std::f64::consts::TAU).floor();
        let mut sig: Vec<f64> =
            (0..t.len()).map(|i| if i > 0 && turn(t[i]) > turn(t[i - 1]) { 1.0 } else { 0.0 }).collect();
        let k = keyphasor_angle("kp", &t, &sig, -1.0).unwrap();
        assert!(k.warnings.is_empty(), "{:?}", k.warnings);
        assert!((k.speed / w - 1.0).abs() < 1e-3, "{}", k.speed);
        for i in (0..t.len()).filter(|&i| k.valid[i]) {
            let err = wrap(k.theta[i] + w * t[i]);
            assert!(err.abs() < w * dt, "{i}: {err}");
        }
        // drop the 5th pulse, add a spurious one
        let p: Vec<usize> = (0..t.len()).filter(|&i| sig[i] > 0.5).collect();
        sig[p[4]] = 0.0;
        sig[p[8] + 20] = 1.0;
        let k = keyphasor_angle("kp", &t, &sig, -1.0).unwrap();
        assert_eq!(k.warnings.len(), 2, "{:?}", k.warnings);
        assert!(k.warnings.iter().any(|w| w.contains("drops 1 pulse")), "{:?}", k.warnings);
        assert!(!k.valid[(p[3] + p[4]) / 2] && !k.valid[(p[4] + p[5]) / 2] && k.valid[(p[6] + p[7]) / 2]);
        // the turns after the gap are counted: θ still follows −Ω·t
        let (i0, i) = ((p[1] + p[2]) / 2, (p[10] + p[11]) / 2);
        let (d, expect) = (k.theta[i] - k.theta[i0], -w * (t[i] - t[i0]));
        assert!((d - expect).abs() < 2.0 * w * dt, "{d} vs {expect}");
        assert!(matches!(keyphasor_angle("kp", &t, &vec![1.0; t.len()], 1.0), Err(IdentifyError::Degenerate { .. })));
    }

    /// (4.3)–(4.4) with the orbit A = Ω²u/Z of a massless rotor: m·e and φ exactly, r² = 1.
    #[test]
    fn amb_force_balance_recovers_a_massless_rotor() {
        let amb = AmbModel::Linear { stiffness: 4e5, damping: 300.0 };
        let u = [c64::from_polar(163e-6, 0.4), c64::from_polar(128e-6, 0.4 + 0.52)];
        let points: Vec<SpeedPoint> = (1..=6)
            .map(|i| {
                let w = -100.0 * i as f64;
                let z = amb_dynamic_stiffness(&amb, w);
                SpeedPoint {
                    label: format!("r{i}"),
                    speed: w,
                    orbits: u.iter().map(|u| u * (w * w) / z).collect(),
                    orbit_std: vec![0.0; 2],
                }
            })
            .collect();
        let fit = fit_unbalance(&points, &ForceBalance::AmbForce(vec![amb.clone(), amb.clone()])).unwrap();
        for (p, u) in fit.planes.iter().zip(&u) {
            assert!((p.magnitude / u.norm() - 1.0).abs() < 1e-12, "{}", p.magnitude);
            assert!((p.phase - u.arg()).abs() < 1e-12 && p.phase_spread < 1e-12 && (p.r2 - 1.0).abs() < 1e-12);
        }
        assert_eq!(fit.phase_speed, -100.0);
        let few = fit_unbalance(&points[..2], &ForceBalance::AmbForce(vec![amb]));
        assert!(matches!(few, Err(IdentifyError::TooFewPoints { needed: 3, got: 2, .. })), "{few:?}");
    }

    /// (4.4) tested against the noise: orbits with their stated noise give χ²/ν ≈ 1, the shape
    /// holds and σ is the least-squares σ; a rotor with a resonance in the speed range (the
    /// per-speed m̂ = |F|/Ω² vary by 5×) fails the test, warns, and its σ is the fit-weighted
    /// spread of the m̂, which covers both the unweighted mean of the m̂ and the true m·e.
    #[test]
    fn amb_force_balance_sigma_covers_a_misfit_of_4_4() {
        let amb = AmbModel::Linear { stiffness: 4e5, damping: 300.0 };
        let u = c64::from_polar(163e-6, 0.4);
        let mut r = lcg(3);
        let speeds: Vec<f64> = (1..=10).map(|i| -60.0 * i as f64).collect();
        let points = |gain: &dyn Fn(f64) -> c64, noise: f64, r: &mut dyn FnMut() -> f64| -> Vec<SpeedPoint> {
            speeds
                .iter()
                .map(|&w| {
                    let a = u * (w * w) / amb_dynamic_stiffness(&amb, w) * gain(w);
                    SpeedPoint {
                        label: format!("{w}"),
                        speed: w,
                        orbits: vec![a + c64::new(noise * 2.0 * 3f64.sqrt() * r(), noise * 2.0 * 3f64.sqrt() * r())],
                        orbit_std: vec![noise],
                    }
                })
                .collect()
        };
        let balance = ForceBalance::AmbForce(vec![amb.clone()]);
        let fit = fit_unbalance(&points(&|_| c64::new(1.0, 0.0), 5e-8, &mut r), &balance).unwrap();
        let p = &fit.planes[0];
        assert!(p.shape_holds && p.chi2_reduced < 3.0, "{}", p.chi2_reduced);
        assert_eq!(p.magnitude_std, p.fit_std);
        assert!((p.magnitude - u.norm()).abs() < 3.0 * p.magnitude_std, "{} ± {}", p.magnitude, p.magnitude_std);
        assert!(!fit.warnings.iter().any(|w| w.contains("(4.4) does not hold")), "{:?}", fit.warnings);
        // a lightly damped mode at 300 rad/s between the AMB force and the unbalance force
        let mode = |w: f64| c64::new(1.0, 0.0) / c64::new(1.0 - (w / 300.0).powi(2), 0.4 * w / 300.0);
        let fit = fit_unbalance(&points(&mode, 5e-8, &mut r), &balance).unwrap();
        let p = &fit.planes[0];
        let mean = p.estimates.iter().sum::<f64>() / p.estimates.len() as f64;
        eprintln!("{} ± {} (fit {}), mean {mean}, r² {}", p.magnitude, p.magnitude_std, p.fit_std, p.r2);
        assert!(!p.shape_holds);
        assert!((p.magnitude_std / (p.fit_std * 3.0) - 1.0).abs() < 1e-12);
        assert!((p.magnitude - mean).abs() < 2.0 * p.magnitude_std);
        assert!((p.magnitude - u.norm()).abs() < 2.0 * p.magnitude_std);
        assert!(
            fit.warnings.iter().any(|w| w.contains("plane 1") && w.contains("(4.4) does not hold")),
            "{:?}",
            fit.warnings
        );
    }

    /// A rigid rotor with its centre of mass midway between two equal linear AMBs, unbalance at
    /// the centre: pure translation, A = Ω²u/(2k + 2iΩc − mΩ²) at every node.
    #[test]
    fn receptance_of_a_rigid_rotor_in_translation() {
        let text = r#"
version = 1
[rotor]
kind = "rigid"
[[materials]]
name = "steel"
youngs_modulus = "210 GPa"
density = "7850 kg/m^3"
poisson_ratio = 0.3
[[shaft]]
length = "400 mm"
outer_diameter = "40 mm"
material = "steel"
elements = 4
[[stations]]
name = "a"
z = "100 mm"
[[stations]]
name = "mid"
z = "200 mm"
[[stations]]
name = "b"
z = "300 mm"
[[ambs]]
name = "a"
model = "linear"
stiffness = "3e5 N/m"
damping = "200 N*s/m"
[[ambs]]
name = "b"
model = "linear"
stiffness = "3e5 N/m"
damping = "200 N*s/m"
"#;
        let model = crate::io::parse_model(text, "rigid").unwrap();
        let mass = model.rotor.total_mass();
        let node = |s: &str| model.station(s).unwrap().node;
        let planes = vec![ModelPlane { unbalance_node: node("mid"), sensor_node: node("a") }];
        for w in [-150.0, 200.0, 700.0] {
            let h = levitated_receptance(&model, &planes, w).unwrap();
            let expect = c64::new(w * w, 0.0) / c64::new(6e5 - mass * w * w, 400.0 * w);
            assert!((h[0] / expect - 1.0).norm() < 1e-9, "{w}: {:?} vs {expect:?}", h[0]);
        }
    }
}
