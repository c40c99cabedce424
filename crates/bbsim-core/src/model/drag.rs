//! Drag torques on the rotor (braking 3.19, windage 4.5–4.6) and on a backup-bearing race
//! (Palmgren 3.18; a fitted polynomial such as the rig's 4.8; constant plus viscous).
//!
//! Every drag opposes rotation and is zero at standstill: the torque is −D(|ω|)·S(ω/ω_reg) with
//! D ≥ 0 a magnitude and S the regularised sign of [`smooth_sign`] (exact sign for
//! |ω| ≥ ω_reg, smooth through zero below, so a constant (breakaway) torque does not chatter).
//! A fitted polynomial whose magnitude turns negative (it would accelerate) is clamped to zero
//! and the result says so ([`DragTorque::clamped`]) so that the caller can warn once.
//!
//! Windage fix (docs/physics.md#rotor-speed): (4.6) printed with rounded coefficients follows
//! the thesis curve to a few hundred rad/s, then bends over and turns accelerating above
//! 550 rad/s (+20 rad/s² at 700 rad/s); the rounding of p1…p9 alone allows errors of
//! 0.35 rad/s² at 200 rad/s and 2.3 rad/s² at 300 rad/s. The Figure 21 data are not in the
//! text, so the default [`Windage::thesis_fit`] is a refit of the printed polynomial over
//! 0–350 rad/s (where it is still monotone) by α = (a + b·|ω| + c·ω²)·S(ω/ω_t), least squares
//! on 700 equally spaced speeds, with ω_t = 50 rad/s chosen for the low-speed rise (the printed
//! curve reaches 1.8 rad/s² by 60 rad/s; its slope at zero, 0.0616 s⁻¹, against 0.0506 s⁻¹ for
//! the fit). Result a = 1.351 rad/s², b = 5.949e-3 s⁻¹, c = 1.031e-6 rad⁻¹, all ≥ 0, so the fit
//! is monotone and decelerating at every speed; largest deviation from the printed curve
//! 0.11 rad/s² (rms 0.044) over 0–350 rad/s; 6.27 rad/s² at 733 rad/s (7 000 r/min) by
//! extrapolation. The thesis curve is the sum of aerodynamic and AMB eddy-current losses
//! measured levitated (§4.5); it is applied as measured.

use crate::contact::smooth_sign;

/// A drag torque and whether a fitted model had to be clamped to keep it from accelerating.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DragTorque {
    /// Torque about +z, N·m: opposes the speed (torque·ω ≤ 0), zero at standstill.
    pub torque: f64,
    /// The fitted polynomial gave an accelerating value at this speed and was clamped to zero.
    pub clamped: bool,
}

/// Windage polynomial (4.6) as printed in the thesis, p1…p9: the levitated deceleration
/// p1·ω⁹ + … + p9·ω in rad/s² for ω in rad/s (negative = braking); τ = Ip·(…).
pub const THESIS_WINDAGE_P: [f64; 9] =
    [-2.7e-23, 9.8e-20, -1.54e-16, 1.38e-13, -7.7e-11, 2.76e-8, -6.24e-6, 8.27e-4, -6.16e-2];

/// Bearing drag polynomial (4.8) as printed in the thesis, p1…p10: the torque
/// p1·ω⁹ + … + p9·ω + p10 in N·m for the race speed ω in rad/s (negative = braking; p10 is the
/// breakaway torque). Measured on the rig with the rotor sleeved into both BB pairs (§4.6).
pub const THESIS_RACE_DRAG_P: [f64; 10] =
    [1.05e-25, -3.82e-22, 6.02e-19, -5.38e-16, 3.01e-13, -1.07e-10, 2.18e-8, -3.68e-6, 1.3e-4, -6.62e-3];

/// Horner evaluation of p[0]·x^(N−1) + … + p[N−1].
#[inline]
fn horner<const N: usize>(p: &[f64; N], x: f64) -> f64 {
    p.iter().fold(0.0, |acc, &c| acc * x + c)
}

/// x^(1/3), as `f64::cbrt` to within 1 ulp but about twice as fast (the Palmgren drag takes one
/// per bearing and right-hand side; 13–17 ns against glibc's 25–32 ns per call on the 2-core
/// machine): FreeBSD's `s_cbrt.c` (Bruce Evans) — a first guess from the exponent bits (error
/// < 1/32), a polynomial to 23 bits, one Newton step to 53 bits (error < 0.667 ulp). Zero,
/// subnormal, infinite and NaN arguments go to `f64::cbrt`.
#[inline]
fn cbrt(x: f64) -> f64 {
    const B1: u64 = 715_094_163; // (1023 − 1023/3 − 0.03306235651)·2²⁰
    const P: [f64; 5] = [
        1.875_951_824_271_770_1,
        -1.884_979_795_433_771_7,
        1.621_429_720_105_354_5,
        -0.758_397_934_778_766,
        0.145_996_192_886_612_45,
    ];
    let a = x.abs();
    if !(a >= f64::MIN_POSITIVE && a.is_finite()) {
        return x.cbrt();
    }
    let hx = a.to_bits() >> 32;
    let mut t = f64::from_bits((hx / 3 + B1) << 32);
    let r = (t * t) * (t / a);
    t *= (P[0] + r * (P[1] + r * P[2])) + ((r * r) * r) * (P[3] + r * P[4]);
    t = f64::from_bits((t.to_bits() + 0x8000_0000) & 0xffff_ffff_c000_0000);
    let s = t * t;
    let (r, w) = (a / s, t + t);
    t += t * ((r - t) / (w + r));
    t.copysign(x)
}

/// Clamp a drag magnitude at zero: (D ≥ 0, clamped?). NaN is passed through.
#[inline]
fn clamp_magnitude(d: f64) -> (f64, bool) {
    if d < 0.0 {
        (0.0, true)
    } else {
        (d, false)
    }
}

/// Windage (aerodynamic and eddy-current) deceleration of the rotor per unit polar inertia,
/// τ = −Ip·α(|Ω|)·sgn(Ω) (4.5, 4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Windage {
    /// No windage.
    None,
    /// α = (a + b·|ω| + c·ω²)·S(ω/ω_t), never accelerating when a, b, c ≥ 0 (negative values
    /// are clamped and flagged like a polynomial).
    Quadratic {
        /// a, rad/s².
        a: f64,
        /// b, 1/s (rad/s² per rad/s).
        b: f64,
        /// c, 1/rad (rad/s² per (rad/s)²).
        c: f64,
        /// Transition speed ω_t of the regularised sign, rad/s: full value for |ω| ≥ ω_t.
        transition_speed: f64,
    },
    /// The thesis polynomial (4.6) with coefficients p1…p9 (see [`THESIS_WINDAGE_P`]), guarded:
    /// where it would accelerate the rotor (above about 550 rad/s as printed) the windage is
    /// zero and [`DragTorque::clamped`] is set. Uses the [`RotorDrag::speed_regularisation`].
    Polynomial {
        /// p1…p9 (p1 multiplies ω⁹), rad/s² at ω in rad/s.
        p: [f64; 9],
    },
}

impl Windage {
    /// The default: refit of the thesis curve (4.6), valid at all speeds (module docs).
    pub fn thesis_fit() -> Self {
        Windage::Quadratic { a: 1.351, b: 5.949e-3, c: 1.031e-6, transition_speed: 50.0 }
    }

    /// The thesis polynomial (4.6) as printed, guarded.
    pub fn thesis_printed() -> Self {
        Windage::Polynomial { p: THESIS_WINDAGE_P }
    }

    /// Deceleration α at speed `omega` (rad/s), signed like a torque: α·ω ≤ 0. `speed_reg` is
    /// the regularisation speed used by the polynomial form.
    #[inline]
    pub fn deceleration(&self, omega: f64, speed_reg: f64) -> (f64, bool) {
        let w = omega.abs();
        match *self {
            Windage::None => (0.0, false),
            Windage::Quadratic { a, b, c, transition_speed } => {
                let (d, clamped) = clamp_magnitude(a + w * (b + c * w));
                (-d * smooth_sign(omega, transition_speed), clamped)
            }
            Windage::Polynomial { p } => {
                // (4.6) without the constant term: x·(p1 x⁸ + … + p9)
                let (d, clamped) = clamp_magnitude(-w * horner(&p, w));
                (-d * smooth_sign(omega, speed_reg), clamped)
            }
        }
    }
}

impl Default for Windage {
    fn default() -> Self {
        Windage::thesis_fit()
    }
}

/// Drag on the rotor spin: constant braking torque (3.19) plus windage (4.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotorDrag {
    /// Constant braking torque τ_brake (3.19), N·m, ≥ 0 (e.g. a resistor bank). Default 0.
    pub braking_torque: f64,
    /// Windage model. Default [`Windage::thesis_fit`].
    pub windage: Windage,
    /// Regularisation speed ω_reg of the braking torque and the polynomial windage, rad/s.
    /// Default 0.1 rad/s.
    pub speed_regularisation: f64,
}

impl Default for RotorDrag {
    fn default() -> Self {
        RotorDrag { braking_torque: 0.0, windage: Windage::default(), speed_regularisation: 0.1 }
    }
}

impl RotorDrag {
    /// Drag torque on a rotor of polar inertia `polar_inertia` Ip (kg·m²) spinning at `spin`
    /// Ω (rad/s): −τ_brake·S(Ω/ω_reg) + Ip·α_windage(Ω) (3.19, 4.6).
    #[inline]
    pub fn torque(&self, polar_inertia: f64, spin: f64) -> DragTorque {
        let (alpha, clamped) = self.windage.deceleration(spin, self.speed_regularisation);
        let brake = self.braking_torque * smooth_sign(spin, self.speed_regularisation);
        DragTorque { torque: polar_inertia * alpha - brake, clamped }
    }
}

/// Drag on a backup-bearing race (inner race and balls).
///
/// The race model of BBSim is the load-dependent Palmgren law (3.18) ([`RaceDrag::thesis_rig`]).
/// The rig polynomial (4.8) is not a per-race law: it is the deceleration torque of the rotor
/// sleeved into *both* bearing pairs, minus windage (§4.6), so the races turned with the rotor
/// under the sleeve's load. Its honest use is a rotor-level check of a sleeved coast-down; as a
/// race drag it needs its share ([`RaceDrag::Polynomial::share`]), and even half of it (0.15 N·m
/// at 431 rad/s) exceeds the μ·F·R ≈ 0.086 N·m that gravity lets the contact transmit to a race
/// of the rig (docs/physics.md#race), so the race never catches the rotor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RaceDrag {
    /// No drag: a free race.
    None,
    /// Palmgren load-dependent friction of an angular-contact bearing (3.18):
    /// τ = Z·((Fn + F_preload)/C_static)^(1/3)·(Fn + F_preload)·D_mean.
    Palmgren {
        /// Bearing constant Z, dimensionless (thesis, after its ref. 71: 0.001).
        z: f64,
        /// Axial preload F_preload, N.
        preload: f64,
        /// Static load rating C_static, N (> 0).
        static_load_rating: f64,
        /// Mean bearing diameter D_mean, m.
        mean_diameter: f64,
    },
    /// A fitted polynomial such as (4.8): τ = share·(p1·ω⁹ + … + p9·ω + p10) in N·m (negative =
    /// braking) at the race speed |ω| in rad/s, guarded like the windage polynomial. Fewer
    /// coefficients are leading zeros.
    Polynomial {
        /// p1…p10 (p1 multiplies ω⁹), N·m at ω in rad/s.
        p: [f64; 10],
        /// Fraction of the polynomial's torque this race carries: 1 for a curve measured on
        /// this bearing alone; a rotor-level measurement such as (4.8) (both pairs together)
        /// is shared between the bearings.
        share: f64,
    },
    /// Constant plus viscous drag: magnitude a + b·|ω|.
    Linear {
        /// a, N·m: breakaway (Coulomb) torque.
        a: f64,
        /// b, N·m·s/rad: viscous coefficient.
        b: f64,
    },
    /// Plain (bush) bearing: the race is held at zero speed (thesis Table 7: "setting the
    /// inner-race speed to zero"). The integrator keeps ω_race = 0 and calls the contact law
    /// with it; this model gives no torque.
    Locked,
}

impl RaceDrag {
    /// The race drag of the thesis rig: Palmgren (3.18) with Z = 0.001 (thesis §3.4.2, ref. 71)
    /// and \[assumed\] data of a 7205-size angular-contact pair (the thesis names no type):
    /// preload 100 N, C_static 10.2 kN, D_mean 38.5 mm ((25 + 52)/2 mm). Sanity: under the
    /// rig's static load of 34.7 N per bearing τ = 1.2e-3 N·m, 70× below the 0.086 N·m the
    /// contact can transmit (μ·F·R = 0.204·34.7 N·12.2 mm), so the race can catch the rotor;
    /// at rest (preload only) 8.2e-4 N·m spins a 1.7e-5 kg·m² race down from 431 rad/s in about
    /// 9 s, the order of a free ball bearing's run-down.
    pub fn thesis_rig() -> Self {
        RaceDrag::Palmgren { z: 0.001, preload: 100.0, static_load_rating: 10.2e3, mean_diameter: 38.5e-3 }
    }

    /// The rig polynomial (4.8) in full on one race, as printed (a rotor-level measurement: see
    /// the type's docs; kept for comparisons and the rotor-level coast-down check).
    pub fn thesis_polynomial() -> Self {
        RaceDrag::Polynomial { p: THESIS_RACE_DRAG_P, share: 1.0 }
    }

    /// Whether the race is locked (plain bearing).
    #[inline]
    pub fn is_locked(&self) -> bool {
        matches!(self, RaceDrag::Locked)
    }

    /// Drag torque on the race (about +z) at race speed `race_speed` (rad/s) under normal force
    /// `normal_force` Fn (N, negative values count as 0), regularised with `speed_reg` (rad/s).
    #[inline]
    pub fn torque(&self, race_speed: f64, normal_force: f64, speed_reg: f64) -> DragTorque {
        let (d, clamped) = match *self {
            RaceDrag::None | RaceDrag::Locked => (0.0, false),
            RaceDrag::Palmgren { z, preload, static_load_rating, mean_diameter } => {
                let f = normal_force.max(0.0) + preload;
                clamp_magnitude(z * cbrt(f / static_load_rating) * f * mean_diameter)
            }
            RaceDrag::Polynomial { p, share } => clamp_magnitude(-share * horner(&p, race_speed.abs())),
            RaceDrag::Linear { a, b } => clamp_magnitude(a + b * race_speed.abs()),
        };
        DragTorque { torque: -d * smooth_sign(race_speed, speed_reg), clamped }
    }
}

impl Default for RaceDrag {
    fn default() -> Self {
        RaceDrag::thesis_rig()
    }
}

#[cfg(test)]
mod tests {
    use super::cbrt;

    /// Within 1 ulp of the correctly rounded `f64::cbrt` over 600 decades and across the
    /// exponent's residues mod 3 (where the first guess changes), exact on cubes, and the edge
    /// values passed through.
    #[test]
    fn fast_cbrt_is_within_one_ulp() {
        let mut worst = 0.0f64;
        let mut x = 1e-300;
        while x < 1e300 {
            for k in 0..7 {
                let v = x * (1.0 + k as f64 / 7.0);
                let (a, b) = (cbrt(v), v.cbrt());
                let ulp = f64::from_bits(b.to_bits() + 1) - b;
                worst = worst.max((a - b).abs() / ulp);
                assert_eq!(cbrt(-v), -a);
            }
            x *= 1.37;
        }
        assert!(worst <= 1.0, "{worst} ulp");
        for c in [1.0f64, 8.0, 27.0, 1e-9, 64e12] {
            assert_eq!(cbrt(c), c.cbrt(), "{c}");
        }
        assert_eq!(cbrt(0.0), 0.0);
        assert!(cbrt(f64::NAN).is_nan());
        assert_eq!(cbrt(f64::INFINITY), f64::INFINITY);
        assert_eq!(cbrt(5e-320), 5e-320f64.cbrt());
    }
}
