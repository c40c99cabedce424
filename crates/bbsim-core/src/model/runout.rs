//! Sensor run-out and non-circularity of the rotor surface (thesis sections 3.4.3, 4.7, 8.2.4).
//!
//! A surface profile r(ψ) is the excess of the rotor radius at body angle ψ over the nominal
//! radius, m. ψ is fixed to the rotor: measured from the rotor's zero mark (θ = 0 at t = 0),
//! counter-clockwise about +z. A point of the fixed frame at angle φ faces the body angle
//! ψ = φ − θ, so with the rotor at angle θ:
//!
//! - the x probe (on the +x side) reads x + r(−θ), the y probe (on +y) reads y + r(π/2 − θ),
//!   and their rates add −Ω·r′(ψ) (Figure 13: the profile superimposed on the position);
//! - a backup bearing's penetration in the contact direction φ_n is δ = s − c + r(φ_n − θ),
//!   with rate ṙ = r′(ψ)·(φ̇_n − Ω).
//!
//! A measured probe trace m(θ) (what one probe reads against the rotor angle, thesis Figure 24)
//! may be given instead, for one probe: it adds m(θ) to that probe's reading, rate Ω·m′(θ)
//! (for the x probe, m(θ) = r(−θ)). It also carries what the surface does not: the electrical
//! run-out of that probe's target.
//!
//! The table is interpolated by a periodic cubic spline (the thesis fits splines, section 4.7):
//! it passes through every point, is C² and periodic, and takes unevenly spaced angles. Like
//! every cubic spline it can overshoot a few unevenly spaced points; [`RunoutProfile::max_abs`]
//! gives the true peak.

use std::f64::consts::TAU;

/// A periodic radius-offset profile r(ψ): a periodic cubic spline through a table, or a sum of
/// harmonics.
#[derive(Debug, Clone, PartialEq)]
pub struct RunoutProfile {
    shape: Shape,
}

#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Spline {
        /// Knot angles, rad, increasing, in [ψ0, ψ0 + 2π).
        angles: Vec<f64>,
        /// Offsets at the knots, m.
        offsets: Vec<f64>,
        /// Second derivatives of the spline at the knots, m/rad².
        curvature: Vec<f64>,
    },
    /// r(ψ) = Σ A_k·cos(k·ψ − φ_k).
    Harmonics(Vec<Harmonic>),
}

/// One term A·cos(k·ψ − φ) of a run-out profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Order k (1: once per revolution).
    pub order: u32,
    /// Amplitude A, m.
    pub amplitude: f64,
    /// Phase φ, rad: the body angle of the crest of the first period.
    pub phase: f64,
}

/// Why a run-out table was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunoutError {
    #[error("the table has {angles} angles and {offsets} offsets; give one offset per angle")]
    LengthMismatch { angles: usize, offsets: usize },
    #[error("a periodic profile needs at least 3 distinct angles within one revolution, got {0}")]
    TooFewPoints(usize),
    #[error("entry {index} is not a finite number")]
    NotFinite { index: usize },
    #[error("angles must increase: entry {index} ({angle_deg}°) is not above the one before")]
    NotIncreasing { index: usize, angle_deg: f64 },
    #[error("the table spans more than one revolution: entry {index} ({angle_deg}°) is 360° or more past the first")]
    MoreThanOneRevolution { index: usize, angle_deg: f64 },
    #[error(
        "the last point closes the revolution (360° past the first) but its offset {last} m differs from the first, {first} m"
    )]
    NotPeriodic { first: f64, last: f64 },
}

impl RunoutProfile {
    /// The spline through (`angles` (rad), `offsets` (m)). Angles increase and span less than
    /// one revolution; a last point exactly 2π past the first (a closed measured trace) is
    /// accepted when its offset equals the first and is then dropped.
    pub fn new(angles: &[f64], offsets: &[f64]) -> Result<Self, RunoutError> {
        if angles.len() != offsets.len() {
            return Err(RunoutError::LengthMismatch { angles: angles.len(), offsets: offsets.len() });
        }
        for (i, v) in angles.iter().chain(offsets).enumerate() {
            if !v.is_finite() {
                return Err(RunoutError::NotFinite { index: i % angles.len().max(1) });
            }
        }
        let (mut a, mut r) = (angles.to_vec(), offsets.to_vec());
        for i in 1..a.len() {
            if a[i] <= a[i - 1] {
                return Err(RunoutError::NotIncreasing { index: i, angle_deg: a[i].to_degrees() });
            }
        }
        if let (Some(&first), Some(&last)) = (a.first(), a.last()) {
            let closes = (last - first - TAU).abs() <= 1e-9 * TAU;
            if closes {
                let (r0, rn) = (r[0], r[r.len() - 1]);
                if (rn - r0).abs() > 1e-9 * r0.abs().max(rn.abs()).max(1e-12) {
                    return Err(RunoutError::NotPeriodic { first: r0, last: rn });
                }
                a.pop();
                r.pop();
            } else if let Some(i) = a.iter().position(|&x| x - first >= TAU) {
                return Err(RunoutError::MoreThanOneRevolution { index: i, angle_deg: a[i].to_degrees() });
            }
        }
        if a.len() < 3 {
            return Err(RunoutError::TooFewPoints(a.len()));
        }
        let curvature = periodic_spline_curvature(&a, &r);
        Ok(RunoutProfile { shape: Shape::Spline { angles: a, offsets: r, curvature } })
    }

    /// The profile r(ψ) = Σ A_k·cos(k·ψ − φ_k), evaluated exactly.
    pub fn harmonics(terms: &[Harmonic]) -> Self {
        RunoutProfile { shape: Shape::Harmonics(terms.to_vec()) }
    }

    /// Number of table points (after dropping a closing duplicate), or of harmonics.
    pub fn len(&self) -> usize {
        match &self.shape {
            Shape::Spline { angles, .. } => angles.len(),
            Shape::Harmonics(h) => h.len(),
        }
    }

    /// Whether the profile has no table points or harmonics (r ≡ 0).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The largest |r(ψ)| over a revolution, m: Σ|A_k| for harmonics (reached when the crests
    /// align, an upper bound otherwise); for a spline the largest of the knots and of 64
    /// points inside every interval (the spline may overshoot its knots).
    pub fn max_abs(&self) -> f64 {
        match &self.shape {
            Shape::Spline { angles, offsets, .. } => {
                let n = angles.len();
                let mut m = offsets.iter().fold(0.0f64, |m, r| m.max(r.abs()));
                for i in 0..n {
                    let (a, b) = (angles[i], if i + 1 < n { angles[i + 1] } else { angles[0] + TAU });
                    for k in 1..64 {
                        m = m.max(self.eval(a + (b - a) * f64::from(k) / 64.0).0.abs());
                    }
                }
                m
            }
            Shape::Harmonics(h) => h.iter().map(|t| t.amplitude.abs()).sum(),
        }
    }

    /// One line for summaries: `spline through 36 points, |r| ≤ 10.0 µm` or
    /// `harmonics 1× 10.0 µm at 0°, 3× 3.0 µm at 40°`.
    pub fn describe(&self) -> String {
        match &self.shape {
            Shape::Spline { angles, offsets, .. } => {
                let knots = offsets.iter().fold(0.0f64, |m, r| m.max(r.abs()));
                let peak = self.max_abs();
                let over = if peak > 1.05 * knots { " (the spline overshoots the table)" } else { "" };
                format!(
                    "spline through {} points, |r| ≤ {:.1} µm at the points, {:.1} µm between{over}",
                    angles.len(),
                    knots * 1e6,
                    peak * 1e6
                )
            }
            Shape::Harmonics(h) if h.is_empty() => "none (no harmonics)".into(),
            Shape::Harmonics(h) => {
                let terms: Vec<String> = h
                    .iter()
                    .map(|t| format!("{}× {:.1} µm at {:.0}°", t.order, t.amplitude * 1e6, t.phase.to_degrees()))
                    .collect();
                format!("harmonics {}", terms.join(", "))
            }
        }
    }

    /// r(ψ), m, and r′(ψ) = dr/dψ, m/rad, at any body angle ψ (rad).
    #[inline]
    pub fn eval(&self, psi: f64) -> (f64, f64) {
        match &self.shape {
            Shape::Spline { angles, offsets, curvature } => spline_eval(angles, offsets, curvature, psi),
            Shape::Harmonics(terms) => terms.iter().fold((0.0, 0.0), |(r, dr), h| {
                let k = f64::from(h.order);
                let (s, c) = (k * psi - h.phase).sin_cos();
                (r + h.amplitude * c, dr - k * h.amplitude * s)
            }),
        }
    }
}

/// The periodic cubic spline through (`angles`, `offsets`) with knot second derivatives
/// `curvature`, and its slope, at ψ.
#[inline]
fn spline_eval(angles: &[f64], offsets: &[f64], curvature: &[f64], psi: f64) -> (f64, f64) {
    let a0 = angles[0];
    let n = angles.len();
    let x = a0 + (psi - a0).rem_euclid(TAU);
    // interval i: [angles[i], angles[i+1]] (the last wraps to angles[0] + 2π)
    let i = angles.partition_point(|&k| k <= x).saturating_sub(1);
    let j = (i + 1) % n;
    let xi = angles[i];
    let xj = if j == 0 { a0 + TAU } else { angles[j] };
    let h = xj - xi;
    let (mi, mj) = (curvature[i], curvature[j]);
    let (yi, yj) = (offsets[i], offsets[j]);
    let (u, w) = (xj - x, x - xi);
    let ci = yi / h - mi * h / 6.0;
    let cj = yj / h - mj * h / 6.0;
    let r = (mi * u * u * u + mj * w * w * w) / (6.0 * h) + ci * u + cj * w;
    let dr = (mj * w * w - mi * u * u) / (2.0 * h) - ci + cj;
    (r, dr)
}

/// Second derivatives M of the periodic cubic spline through (x, y), x increasing over less
/// than 2π: h_{i−1}·M_{i−1} + 2(h_{i−1} + h_i)·M_i + h_i·M_{i+1} = 6·(Δy_i/h_i − Δy_{i−1}/h_{i−1}),
/// indices cyclic. The matrix is strictly diagonally dominant (off-diagonals sum to half the
/// diagonal), so Gauss–Seidel converges at least by half per sweep; it stops at round-off.
fn periodic_spline_curvature(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let h: Vec<f64> = (0..n).map(|i| if i + 1 < n { x[i + 1] - x[i] } else { x[0] + TAU - x[n - 1] }).collect();
    let rhs: Vec<f64> = (0..n)
        .map(|i| {
            let p = (i + n - 1) % n;
            let q = (i + 1) % n;
            6.0 * ((y[q] - y[i]) / h[i] - (y[i] - y[p]) / h[p])
        })
        .collect();
    let scale = rhs.iter().fold(0.0, |m: f64, v| m.max(v.abs())) / h.iter().fold(f64::INFINITY, |m: f64, v| m.min(*v));
    let mut m = vec![0.0; n];
    for _ in 0..200 {
        let mut change: f64 = 0.0;
        for i in 0..n {
            let p = (i + n - 1) % n;
            let q = (i + 1) % n;
            let new = (rhs[i] - h[p] * m[p] - h[i] * m[q]) / (2.0 * (h[p] + h[i]));
            change = change.max((new - m[i]).abs());
            m[i] = new;
        }
        if change <= 1e-15 * scale {
            break;
        }
    }
    m
}

/// Where a run-out profile acts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RunoutTargets {
    /// On the readings of AMB position sensors at the profile's stations. Default true.
    pub sensor: bool,
    /// On the contact gap of backup bearings at the profile's stations. Default true.
    pub contact: bool,
}

impl Default for RunoutTargets {
    fn default() -> Self {
        RunoutTargets { sensor: true, contact: true }
    }
}

/// A run-out profile at some nodes (`[[runout]]` in the model file).
#[derive(Debug, Clone, PartialEq)]
pub struct Runout {
    /// Nodes whose surface has this profile (the thesis assumes the sensing and the contact
    /// surfaces alike, section 4.7).
    pub nodes: Vec<usize>,
    /// What it acts on.
    pub targets: RunoutTargets,
    /// `None`: `profile` is the surface r(ψ), seen by both probes and the contact. `Some(j)`:
    /// it is what probe j (0 = x, 1 = y) reads against the rotor angle θ, m(θ) (a measured
    /// trace, thesis Figure 24: one table per axis), on that probe only. Default `None`.
    pub probe: Option<usize>,
    /// The profile.
    pub profile: RunoutProfile,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_the_points_and_is_periodic_and_smooth() {
        let a: Vec<f64> = [0.0, 40.0, 95.0, 180.0, 200.0, 300.0].iter().map(|d: &f64| d.to_radians()).collect();
        let r = [1e-6, -3e-6, 2e-6, 5e-6, 0.0, -1e-6];
        let p = RunoutProfile::new(&a, &r).unwrap();
        // the peak: at least the largest knot (5 µm at 180°); this sparse, uneven table makes
        // the spline overshoot it (to 7.9 µm near 250°), which max_abs finds as dense sampling does
        let dense = (0..100_000).map(|k| p.eval(TAU * k as f64 / 1e5).0.abs()).fold(0.0, f64::max);
        assert!(dense > 7e-6 && (p.max_abs() - dense).abs() < 1e-3 * dense, "{} vs {dense}", p.max_abs());
        for (x, y) in a.iter().zip(&r) {
            assert!((p.eval(*x).0 - y).abs() < 1e-18, "{x}");
            assert!((p.eval(*x + TAU).0 - y).abs() < 1e-18);
            assert!((p.eval(*x - 3.0 * TAU).0 - y).abs() < 1e-18);
        }
        // r and r' continuous at every knot, including the wrap
        for x in a.iter().chain([&TAU]) {
            let (l, dl) = p.eval(x - 1e-9);
            let (u, du) = p.eval(x + 1e-9);
            assert!((l - u).abs() < 1e-13 && (dl - du).abs() < 1e-12, "at {x}: {l} {u} {dl} {du}");
        }
        // r' is the derivative of r
        for k in 0..50 {
            let x = 0.13 * k as f64;
            let d = (p.eval(x + 1e-6).0 - p.eval(x - 1e-6).0) / 2e-6;
            assert!((d - p.eval(x).1).abs() < 1e-12, "{x}");
        }
    }

    #[test]
    fn reproduces_a_harmonic_to_the_spline_error() {
        // cubic spline error ≤ 5/384·h⁴·max|f⁗| = 5/384·(2π/36)⁴·a ≈ 1.2e-5·a
        let a = 10e-6;
        let knots: Vec<f64> = (0..36).map(|i| TAU * i as f64 / 36.0).collect();
        let values: Vec<f64> = knots.iter().map(|x| a * (x - 0.3).cos()).collect();
        let p = RunoutProfile::new(&knots, &values).unwrap();
        for k in 0..1000 {
            let x = TAU * k as f64 / 1000.0;
            let (r, dr) = p.eval(x);
            assert!((r - a * (x - 0.3).cos()).abs() < 1.2e-5 * a, "{x}");
            assert!((dr + a * (x - 0.3).sin()).abs() < 1e-4 * a, "{x}");
        }
    }

    #[test]
    fn harmonics_are_exact() {
        let p = RunoutProfile::harmonics(&[
            Harmonic { order: 1, amplitude: 10e-6, phase: 0.5 },
            Harmonic { order: 3, amplitude: 2e-6, phase: -1.0 },
        ]);
        for k in 0..100 {
            let x = 0.37 * k as f64 - 5.0;
            let r = 10e-6 * (x - 0.5).cos() + 2e-6 * (3.0 * x + 1.0).cos();
            let dr = -10e-6 * (x - 0.5).sin() - 6e-6 * (3.0 * x + 1.0).sin();
            let (gr, gdr) = p.eval(x);
            assert!((gr - r).abs() < 1e-20 && (gdr - dr).abs() < 1e-19, "{x}");
        }
        assert_eq!(RunoutProfile::harmonics(&[]).eval(1.0), (0.0, 0.0));
    }

    #[test]
    fn closing_point_and_bad_tables() {
        let d = |v: &[f64]| v.iter().map(|x| x.to_radians()).collect::<Vec<_>>();
        let p = RunoutProfile::new(&d(&[0.0, 120.0, 240.0, 360.0]), &[1.0, 2.0, 3.0, 1.0]).unwrap();
        assert_eq!(p.len(), 3);
        assert!(matches!(
            RunoutProfile::new(&d(&[0.0, 120.0, 240.0, 360.0]), &[1.0, 2.0, 3.0, 4.0]),
            Err(RunoutError::NotPeriodic { .. })
        ));
        assert!(matches!(
            RunoutProfile::new(&d(&[0.0, 120.0, 370.0]), &[1.0, 2.0, 3.0]),
            Err(RunoutError::MoreThanOneRevolution { index: 2, .. })
        ));
        assert!(matches!(
            RunoutProfile::new(&d(&[0.0, 120.0, 120.0]), &[1.0, 2.0, 3.0]),
            Err(RunoutError::NotIncreasing { index: 2, .. })
        ));
        assert!(matches!(RunoutProfile::new(&d(&[0.0, 120.0]), &[1.0, 2.0]), Err(RunoutError::TooFewPoints(2))));
        assert!(matches!(
            RunoutProfile::new(&d(&[0.0, 120.0]), &[1.0]),
            Err(RunoutError::LengthMismatch { angles: 2, offsets: 1 })
        ));
        assert!(matches!(
            RunoutProfile::new(&d(&[0.0, 120.0, 240.0]), &[1.0, f64::NAN, 0.0]),
            Err(RunoutError::NotFinite { index: 1 })
        ));
        // negative starting angles are fine
        let p = RunoutProfile::new(&d(&[-90.0, 0.0, 90.0, 180.0]), &[0.0, 1.0, 0.0, -1.0]).unwrap();
        assert!((p.eval(0.0).0 - 1.0).abs() < 1e-15);
        assert!((p.eval(TAU).0 - 1.0).abs() < 1e-15);
    }
}
