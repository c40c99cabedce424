//! A probe's run-out trace m(θ) from a slow roll (thesis §4.7, Figure 24: "the position data of
//! the rotor, rotating at low speed while delevitated ... against the angular position").
//!
//! - The rotor angle comes from a keyphasor, one pulse per revolution: a pulse is a rising
//!   edge through half the signal's height (with a hysteresis of a tenth of it), its instant
//!   interpolated between samples. Between pulses the revolution count u(t) is a cubic Hermite
//!   through the pulses (slopes from the parabola through each pulse and its neighbours), so
//!   that a steady acceleration is followed exactly; θ = θ_kp + s·2π·u with s = +1 for a
//!   counter-clockwise spin and −1 for a clockwise one (the model's angle is counter-clockwise,
//!   docs/conventions.md), θ_kp the rotor angle at a pulse.
//! - A revolution twice (or n times) as long as its neighbours is a missed pulse: it is split
//!   evenly, with a warning.
//! - Each revolution is averaged in angle bins and taken about its own mean (a slow drift of
//!   the rotor's position is not the surface); the trace is the mean over the revolutions,
//!   its mean removed (a constant is the rotor's position, not run-out).
//! - The slow-roll condition: the probe reads the rotor's position plus m(θ), and at slow roll
//!   the rotor's own once-per-revolution motion (unbalance response) is negligible, so the
//!   trace's 1× is kept as run-out (an eccentric or bent target). When it is not (a bent rotor
//!   whose 1× is orbit, or a levitated slow roll), `remove_1x` subtracts the trace's mean 1×
//!   component; either way the 1× is reported.
//! - Repeatability: the RMS of each revolution's deviation from the mean trace; the
//!   uncertainty of the mean trace in a bin is the standard deviation of the revolutions' bin
//!   values over √(revolutions).

use std::f64::consts::TAU;

use super::IdentifyError;

/// Fewest whole revolutions the trace takes.
pub const MIN_REVOLUTIONS: usize = 3;

/// A faster "slow roll" than this (r/min) is warned: the rotor's own 1× may not be negligible.
pub const SLOW_ROLL_RPM: f64 = 600.0;

/// How the trace is made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowRollOptions {
    /// Angle bins per revolution.
    pub bins: usize,
    /// +1 for a counter-clockwise spin, −1 for a clockwise one.
    pub spin_sign: f64,
    /// The rotor angle θ at a keyphasor pulse, rad.
    pub keyphasor_angle: f64,
    /// Subtract the trace's 1× component (it is orbit, not run-out).
    pub remove_1x: bool,
}

impl Default for SlowRollOptions {
    fn default() -> Self {
        SlowRollOptions { bins: 72, spin_sign: 1.0, keyphasor_angle: 0.0, remove_1x: false }
    }
}

/// The keyphasor's pulses.
#[derive(Debug, Clone, PartialEq)]
pub struct Pulses {
    /// Pulse instants, s, increasing, missed pulses inserted.
    pub times: Vec<f64>,
    /// The pulses that were inserted (missed by the keyphasor), by their index in `times`.
    pub inserted: Vec<usize>,
    pub warnings: Vec<String>,
}

/// A 1× component A·cos(θ − φ).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic1 {
    /// Amplitude A, m.
    pub amplitude: f64,
    /// Phase φ, rad, in (−π, π]: the rotor angle of the crest.
    pub phase: f64,
}

/// The trace identified from a slow roll.
#[derive(Debug, Clone, PartialEq)]
pub struct SlowRoll {
    /// Bin centres, rad, increasing in [0, 2π).
    pub angles: Vec<f64>,
    /// The trace m(θ) at the bin centres, m (zero mean; 1× removed with `remove_1x`).
    pub offsets: Vec<f64>,
    /// One σ of each offset from that bin's revolutions alone (their spread / √revolutions), m:
    /// shows noise that depends on the angle, but is itself uncertain (revolutions − 1 degrees
    /// of freedom).
    pub offsets_std: Vec<f64>,
    /// One σ of an offset pooled over the bins, m: √(Σ deviations² / ((R − 1)·bins·R)), the
    /// two-way residual with (R − 1)(bins − 1) degrees of freedom (each revolution's mean and
    /// each bin's mean taken out). The uncertainty to quote for white probe noise.
    pub offset_std: f64,
    /// RMS of the revolutions' deviations from the mean trace, m.
    pub repeatability: f64,
    /// The same for each revolution, m.
    pub per_revolution: Vec<f64>,
    /// Each revolution's bin values about its own mean (1× removed with `remove_1x`), m,
    /// revolution-major: `revolution_offsets[r * bins + j]`.
    pub revolution_offsets: Vec<f64>,
    /// Whole revolutions used.
    pub revolutions: usize,
    /// The mean that was removed (the rotor's position), m.
    pub mean: f64,
    /// The trace's 1× component (before any removal).
    pub first_harmonic: Harmonic1,
    /// Whether that 1× was removed.
    pub removed_1x: bool,
    /// Speed of the slowest and the fastest revolution, rad/s.
    pub speed_range: [f64; 2],
    /// The keyphasor pulses used.
    pub pulses: Pulses,
    pub warnings: Vec<String>,
}

/// The rising edges of `signal` (samples at increasing times `t`, s) through half its height,
/// with missed pulses inserted (module docs).
pub fn keyphasor_pulses(t: &[f64], signal: &[f64]) -> Result<Pulses, IdentifyError> {
    const WHAT: &str = "keyphasor";
    check_samples(WHAT, t, signal)?;
    let (lo, hi) = signal.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &s| (a.min(s), b.max(s)));
    if hi <= lo {
        return Err(IdentifyError::Degenerate { what: WHAT.into(), why: format!("the signal is constant ({lo})") });
    }
    let thr = 0.5 * (lo + hi);
    let rearm = thr - 0.1 * (hi - lo);
    let mut armed = signal[0] < thr;
    let mut edges = Vec::new();
    for i in 1..signal.len() {
        if armed && signal[i] >= thr && signal[i - 1] < thr {
            let f = (thr - signal[i - 1]) / (signal[i] - signal[i - 1]);
            edges.push(t[i - 1] + f * (t[i] - t[i - 1]));
            armed = false;
        } else if signal[i] < rearm {
            armed = true;
        }
    }
    if edges.len() < 2 {
        return Err(IdentifyError::TooFewPoints {
            what: "keyphasor pulses (rising edges through half the height)".into(),
            needed: MIN_REVOLUTIONS + 1,
            got: edges.len(),
        });
    }
    let periods: Vec<f64> = edges.windows(2).map(|w| w[1] - w[0]).collect();
    let mut times = vec![edges[0]];
    let (mut inserted, mut warnings) = (Vec::new(), Vec::new());
    for (i, &p) in periods.iter().enumerate() {
        let mut near: Vec<f64> =
            (i.saturating_sub(2)..(i + 3).min(periods.len())).filter(|&j| j != i).map(|j| periods[j]).collect();
        near.sort_by(f64::total_cmp);
        // the (lower) median of up to four neighbours: one missed pulse among them does not move it
        let reference = if near.is_empty() { p } else { near[(near.len() - 1) / 2] };
        let ratio = p / reference;
        if ratio < 0.5 {
            return Err(IdentifyError::Degenerate {
                what: WHAT.into(),
                why: format!(
                    "the revolution starting at {:.4} s lasts {:.2} of its neighbours: a spurious pulse (check the signal's level and noise)",
                    edges[i], ratio
                ),
            });
        }
        let n = ratio.round();
        if n >= 2.0 {
            if (ratio - n).abs() > 0.25 {
                return Err(IdentifyError::Degenerate {
                    what: WHAT.into(),
                    why: format!(
                        "the revolution starting at {:.4} s lasts {ratio:.2}× its neighbours: not a whole number of revolutions",
                        edges[i]
                    ),
                });
            }
            let n = n as usize;
            for k in 1..n {
                inserted.push(times.len());
                times.push(edges[i] + p * k as f64 / n as f64);
            }
            warnings.push(format!(
                "keyphasor: the revolution starting at {:.4} s lasts {ratio:.2}× its neighbours: {} missed pulse(s), split evenly",
                edges[i],
                n - 1
            ));
        }
        times.push(edges[i + 1]);
    }
    Ok(Pulses { times, inserted, warnings })
}

/// The probe trace m(θ) from a slow roll: `t` (s), `trace` (the probe reading, m) and the
/// `keyphasor` signal, sampled together (module docs).
pub fn slow_roll_trace(
    t: &[f64],
    trace: &[f64],
    keyphasor: &[f64],
    options: &SlowRollOptions,
) -> Result<SlowRoll, IdentifyError> {
    const WHAT: &str = "slow-roll trace";
    check_samples(WHAT, t, trace)?;
    check_samples(WHAT, t, keyphasor)?;
    let nb = options.bins;
    if nb < 3 {
        return Err(IdentifyError::Invalid {
            what: "angle bins".into(),
            value: nb.to_string(),
            expected: "at least 3 (a periodic table needs 3 points)".into(),
        });
    }
    if options.spin_sign.abs() != 1.0 || !options.keyphasor_angle.is_finite() {
        return Err(IdentifyError::Invalid {
            what: "spin sign / keyphasor angle".into(),
            value: format!("{} / {}", options.spin_sign, options.keyphasor_angle),
            expected: "±1 and a finite angle".into(),
        });
    }
    let pulses = keyphasor_pulses(t, keyphasor)?;
    let tk = &pulses.times;
    let revolutions = tk.len() - 1;
    if revolutions < MIN_REVOLUTIONS {
        return Err(IdentifyError::TooFewPoints {
            what: "slow-roll revolutions (between keyphasor pulses)".into(),
            needed: MIN_REVOLUTIONS,
            got: revolutions,
        });
    }
    let slopes = pulse_slopes(tk);
    // bin sums per revolution
    let (mut sum, mut count) = (vec![0.0; revolutions * nb], vec![0usize; revolutions * nb]);
    let mut k = 0;
    for (&ti, &mi) in t.iter().zip(trace) {
        if ti < tk[0] || ti >= tk[revolutions] {
            continue;
        }
        while ti >= tk[k + 1] {
            k += 1;
        }
        let u = hermite(tk[k], tk[k + 1], slopes[k], slopes[k + 1], ti).clamp(0.0, 1.0);
        let theta = (options.keyphasor_angle + options.spin_sign * TAU * u).rem_euclid(TAU);
        let j = ((theta / TAU * nb as f64) as usize).min(nb - 1);
        sum[k * nb + j] += mi;
        count[k * nb + j] += 1;
    }
    if let Some(i) = count.iter().position(|&c| c == 0) {
        return Err(IdentifyError::Invalid {
            what: "angle bins".into(),
            value: nb.to_string(),
            expected: format!(
                "fewer bins: bin {} of revolution {} holds no sample (the slowest revolution has {} samples)",
                i % nb,
                i / nb + 1,
                (0..revolutions).map(|r| count[r * nb..(r + 1) * nb].iter().sum::<usize>()).min().unwrap_or(0)
            ),
        });
    }
    // each revolution's bin means about that revolution's own mean
    let mut rev: Vec<f64> = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
    for r in 0..revolutions {
        let row = &mut rev[r * nb..(r + 1) * nb];
        let m = row.iter().sum::<f64>() / nb as f64;
        row.iter_mut().for_each(|v| *v -= m);
    }
    let mean = sum.iter().sum::<f64>() / count.iter().sum::<usize>() as f64;
    let mut offsets: Vec<f64> =
        (0..nb).map(|j| (0..revolutions).map(|r| rev[r * nb + j]).sum::<f64>() / revolutions as f64).collect();
    let angles: Vec<f64> = (0..nb).map(|j| (j as f64 + 0.5) * TAU / nb as f64).collect();
    let dev = |r: usize, j: usize, off: &[f64]| rev[r * nb + j] - off[j];
    let per_revolution: Vec<f64> = (0..revolutions)
        .map(|r| ((0..nb).map(|j| dev(r, j, &offsets).powi(2)).sum::<f64>() / nb as f64).sqrt())
        .collect();
    let repeatability = (per_revolution.iter().map(|v| v * v).sum::<f64>() / revolutions as f64).sqrt();
    let rn = revolutions as f64;
    let offsets_std: Vec<f64> = (0..nb)
        .map(|j| ((0..revolutions).map(|r| dev(r, j, &offsets).powi(2)).sum::<f64>() / (rn - 1.0) / rn).sqrt())
        .collect();
    let ss: f64 =
        (0..revolutions).flat_map(|r| (0..nb).map(move |j| (r, j))).map(|(r, j)| dev(r, j, &offsets).powi(2)).sum();
    let offset_std = (ss / ((rn - 1.0) * nb as f64 * rn)).sqrt();
    let (c, s) = angles.iter().zip(&offsets).fold((0.0, 0.0), |(c, s), (a, m)| (c + m * a.cos(), s + m * a.sin()));
    let (c, s) = (2.0 * c / nb as f64, 2.0 * s / nb as f64);
    let first_harmonic = Harmonic1 { amplitude: c.hypot(s), phase: s.atan2(c) };
    if options.remove_1x {
        for (m, a) in offsets.iter_mut().zip(&angles) {
            *m -= c * a.cos() + s * a.sin();
        }
        for (i, m) in rev.iter_mut().enumerate() {
            let a = angles[i % nb];
            *m -= c * a.cos() + s * a.sin();
        }
    }
    let speeds: Vec<f64> = tk.windows(2).map(|w| TAU / (w[1] - w[0])).collect();
    let speed_range =
        [speeds.iter().copied().fold(f64::INFINITY, f64::min), speeds.iter().copied().fold(0.0, f64::max)];
    let mut warnings = pulses.warnings.clone();
    let rpm = speed_range[1] * 60.0 / TAU;
    if rpm > SLOW_ROLL_RPM {
        warnings.push(format!(
            "the fastest revolution is at {rpm:.0} r/min, above a slow roll ({SLOW_ROLL_RPM:.0} r/min): the rotor's own 1× motion may not be negligible (see --remove-1x)"
        ));
    }
    Ok(SlowRoll {
        angles,
        offsets,
        offsets_std,
        offset_std,
        repeatability,
        per_revolution,
        revolution_offsets: rev,
        revolutions,
        mean,
        first_harmonic,
        removed_1x: options.remove_1x,
        speed_range,
        pulses,
        warnings,
    })
}

fn check_samples(what: &str, t: &[f64], s: &[f64]) -> Result<(), IdentifyError> {
    if t.len() != s.len() {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: the samples"),
            value: format!("{} times and {} values", t.len(), s.len()),
            expected: "one value per time".into(),
        });
    }
    if t.len() < 2 {
        return Err(IdentifyError::TooFewPoints { what: what.into(), needed: 2, got: t.len() });
    }
    if let Some(i) = t.iter().zip(s).position(|(a, b)| !a.is_finite() || !b.is_finite()) {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: sample {i}"),
            value: format!("t = {}, value = {}", t[i], s[i]),
            expected: "finite numbers".into(),
        });
    }
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(IdentifyError::Invalid {
            what: format!("{what}: time at sample {}", i + 1),
            value: format!("{} after {}", t[i + 1], t[i]),
            expected: "increasing times".into(),
        });
    }
    Ok(())
}

/// du/dt at each pulse (u counts revolutions): the slope of the parabola through the pulse
/// and its two neighbours (one-sided at the ends), exact for a steady acceleration.
fn pulse_slopes(tk: &[f64]) -> Vec<f64> {
    let n = tk.len();
    let h: Vec<f64> = tk.windows(2).map(|w| w[1] - w[0]).collect();
    if n == 2 {
        return vec![1.0 / h[0]; 2];
    }
    let d: Vec<f64> = h.iter().map(|x| 1.0 / x).collect();
    let mut s = vec![0.0; n];
    for k in 1..n - 1 {
        s[k] = (h[k] * d[k - 1] + h[k - 1] * d[k]) / (h[k - 1] + h[k]);
    }
    s[0] = ((2.0 * h[0] + h[1]) * d[0] - h[0] * d[1]) / (h[0] + h[1]);
    let m = n - 2;
    s[n - 1] = ((2.0 * h[m] + h[m - 1]) * d[m] - h[m] * d[m - 1]) / (h[m] + h[m - 1]);
    s
}

/// The cubic Hermite u(t) on [t0, t1] from u = 0 to 1 with slopes s0, s1.
fn hermite(t0: f64, t1: f64, s0: f64, s1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    let x = (t - t0) / h;
    let (x2, x3) = (x * x, x * x * x);
    (3.0 * x2 - 2.0 * x3) + h * s0 * (x3 - 2.0 * x2 + x) + h * s1 * (x3 - x2)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Under a steady acceleration the Hermite revolution count is exact between pulses.
    #[test]
    fn angle_is_exact_at_steady_acceleration() {
        let (w0, a) = (10.0, -1.0); // rad/s, rad/s²: 5 revolutions before it stops at 8
        let theta = |t: f64| w0 * t + 0.5 * a * t * t;
        // pulses: θ(t) = 2πk
        let tk: Vec<f64> = (0..6).map(|k| (-w0 + (w0 * w0 + 2.0 * a * TAU * k as f64).sqrt()) / a).collect();
        let s = pulse_slopes(&tk);
        for k in 0..5 {
            let t = 0.3 * tk[k] + 0.7 * tk[k + 1];
            let u = k as f64 + hermite(tk[k], tk[k + 1], s[k], s[k + 1], t);
            assert!((TAU * u - theta(t)).abs() < 1e-9, "{k}: {} vs {}", TAU * u, theta(t));
        }
    }
}
