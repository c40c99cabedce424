//! The rotor drop quality RDQ (5.3–5.9) from the position record alone.
//!
//! Per sample i: the bearing force by (5.3) from the radius s and its rate, the centripetal
//! force m·s·ω_COM² (5.4) with ω_COM the angular speed of the orbit (not the spin), the speed
//! factor Ω/Ω_rated (5.7); RDQ(i) = BF·ω_factor(i)·(F_normal(i) + F_centripetal(i))/F_max (5.8)
//! with BF the mean over the record of the sector weights (5.5, 5.6), and
//! RDQ = mean RDQ(i) + max RDQ(i) (5.9). Since BF is one number for the record, both terms
//! accumulate as one pass: RDQ = BF·(mean g + max g) with g(i) = ω_factor·(Fn + Fc)/F_max.
//!
//! Rates are central differences of the samples (one-sided at the ends), so the accumulator
//! holds back one sample.

use std::f64::consts::{FRAC_PI_4, PI, TAU};

/// What RDQ needs besides the record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RdqParams {
    /// Radial clearance c (R_airgap of 5.3), m.
    pub clearance: f64,
    /// Contact stiffness K_BB, N/m.
    pub stiffness: f64,
    /// Contact damping C_BB, N·s/m.
    pub damping: f64,
    /// Rotor mass m of (5.4), kg (the share carried by this bearing, or the total: say which).
    pub rotor_mass: f64,
    /// Rated speed of the bearing Ω_rated (5.7), rad/s.
    pub rated_speed: f64,
    /// F_max of the bearing (5.8), N.
    pub max_force: f64,
    /// +1 for counter-clockwise spin about +z, −1 for clockwise (docs/conventions.md#spin).
    pub spin_sign: f64,
    /// Vertical machine: BF = 1 (section 5.2.1.3).
    pub vertical: bool,
    /// Sampling rate, Hz.
    pub fs: f64,
    /// Scale k of RDQ onto Table 5: RDQ = k·(mean + max) (module docs). Default
    /// [`RdqParams::TABLE5_SCALE`]; 1 gives (5.9) literally, in SI units.
    pub scale: f64,
    /// Count the centripetal force (5.4) only while the rotor is at the clearance (in contact),
    /// where it loads the bearing. Default true; false is (5.8) literally, where a bounce through
    /// the centre gives m·v²/s of several kN with no contact.
    pub centripetal_in_contact_only: bool,
}

impl RdqParams {
    /// The scale of Table 5 \[assumed\], for F_max = C0 and Ω_rated = the bearing's reference
    /// speed (module docs): 20.
    pub const TABLE5_SCALE: f64 = 20.0;
}

/// Classes of Table 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RdqClass {
    /// 0–1: ideal rocking motion; minimal degradation.
    IdealRocking,
    /// 1–100: rocking motion with minor bouncing; very low.
    RockingMinorBouncing,
    /// 100–200: low-speed forward whirl; low.
    LowSpeedForwardWhirl,
    /// 200–5 000: high-speed forward whirl or low-speed backward whirl; high.
    HighSpeedForwardOrLowSpeedBackwardWhirl,
    /// Above 5 000: high-speed backward whirl; destructive.
    HighSpeedBackwardWhirl,
}

impl RdqClass {
    /// The class of an RDQ value (Table 5).
    pub fn of(rdq: f64) -> RdqClass {
        match rdq {
            v if v < 1.0 => RdqClass::IdealRocking,
            v if v < 100.0 => RdqClass::RockingMinorBouncing,
            v if v < 200.0 => RdqClass::LowSpeedForwardWhirl,
            v if v < 5000.0 => RdqClass::HighSpeedForwardOrLowSpeedBackwardWhirl,
            _ => RdqClass::HighSpeedBackwardWhirl,
        }
    }

    /// Rotor motion and bearing degradation as Table 5 words them.
    pub fn describe(self) -> (&'static str, &'static str) {
        match self {
            RdqClass::IdealRocking => ("ideal rocking motion", "minimal"),
            RdqClass::RockingMinorBouncing => ("rocking motion with minor bouncing", "very low"),
            RdqClass::LowSpeedForwardWhirl => ("low speed forward whirl", "low"),
            RdqClass::HighSpeedForwardOrLowSpeedBackwardWhirl => {
                ("high speed forward whirl or low speed backward whirl", "high")
            }
            RdqClass::HighSpeedBackwardWhirl => ("high speed backward whirl", "destructive"),
        }
    }

    /// A short machine-readable name.
    pub fn key(self) -> &'static str {
        match self {
            RdqClass::IdealRocking => "ideal_rocking",
            RdqClass::RockingMinorBouncing => "rocking_minor_bouncing",
            RdqClass::LowSpeedForwardWhirl => "low_speed_forward_whirl",
            RdqClass::HighSpeedForwardOrLowSpeedBackwardWhirl => "high_speed_forward_or_low_speed_backward_whirl",
            RdqClass::HighSpeedBackwardWhirl => "high_speed_backward_whirl",
        }
    }
}

/// The sector angle φ of (5.5) for the rotor centre (x, y) (docs/severity.md#sector-angle): the
/// bottom of the clearance is π/2, the top 3π/2, and the 500 and 50 sectors lie on the side that
/// backward whirl climbs: φ = atan2(−y, −x) for clockwise spin, atan2(−y, x) for counter-clockwise,
/// in [0, 2π).
pub fn sector_angle(x: f64, y: f64, spin_sign: f64) -> f64 {
    let phi = if spin_sign < 0.0 { (-y).atan2(-x) } else { (-y).atan2(x) };
    if phi < 0.0 {
        phi + TAU
    } else {
        phi
    }
}

/// The bouncing-factor weight of a sector angle φ in [0, 2π) (5.5).
pub fn bouncing_weight(phi: f64) -> f64 {
    if phi > 5.0 * FRAC_PI_4 && phi < 7.0 * FRAC_PI_4 {
        1000.0
    } else if (PI..=5.0 * FRAC_PI_4).contains(&phi) {
        500.0
    } else if phi >= 7.0 * FRAC_PI_4 {
        300.0
    } else if phi >= 3.0 * FRAC_PI_4 {
        50.0
    } else if phi <= FRAC_PI_4 {
        30.0
    } else {
        0.0
    }
}

/// The figures of (5.6) and (5.9).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RdqResult {
    /// RDQ on the scale of Table 5: k·(mean + max), the value that is classed.
    pub rdq: f64,
    /// (5.9) in SI units, unscaled: mean + max.
    pub rdq_si: f64,
    /// The scale k.
    pub scale: f64,
    /// Bouncing factor BF (5.6).
    pub bouncing_factor: f64,
    /// Mean of RDQ(i) (5.8).
    pub mean: f64,
    /// Largest RDQ(i).
    pub max: f64,
    /// Samples used.
    pub samples: u64,
}

impl RdqResult {
    pub fn class(&self) -> RdqClass {
        RdqClass::of(self.rdq)
    }
}

#[derive(Debug, Clone, Copy)]
struct Sample {
    x: f64,
    y: f64,
    s: f64,
    /// Unwrapped orbit angle, rad.
    angle: f64,
    speed: f64,
}

/// The RDQ accumulator: push samples at the rate `params.fs`, read [`Rdq::result`].
#[derive(Debug, Clone)]
pub struct Rdq {
    p: RdqParams,
    prev: Option<Sample>,
    cur: Option<Sample>,
    bf_sum: f64,
    g_sum: f64,
    g_max: f64,
    count: u64,
}

impl Rdq {
    pub fn new(params: RdqParams) -> Self {
        Rdq { p: params, prev: None, cur: None, bf_sum: 0.0, g_sum: 0.0, g_max: 0.0, count: 0 }
    }

    /// Adds the rotor centre (x, y), m, relative to the bearing centre, and the rotor speed,
    /// rad/s (either sign).
    pub fn push(&mut self, x: f64, y: f64, speed: f64) {
        let raw = y.atan2(x);
        let angle = match self.cur {
            Some(c) => c.angle + wrap(raw - c.angle),
            None => raw,
        };
        let next = Sample { x, y, s: x.hypot(y), angle, speed };
        if let Some(cur) = self.cur {
            // the held sample now has both neighbours (or only the next one, at the start)
            let (a, b, dt) = match self.prev {
                Some(prev) => (prev, next, 2.0 / self.p.fs),
                None => (cur, next, 1.0 / self.p.fs),
            };
            self.accumulate(&cur, (b.s - a.s) / dt, (b.angle - a.angle) / dt);
        }
        self.prev = self.cur;
        self.cur = Some(next);
    }

    fn accumulate(&mut self, c: &Sample, s_rate: f64, orbit_rate: f64) {
        let p = &self.p;
        let bf = if p.vertical { 1.0 } else { bouncing_weight(sector_angle(c.x, c.y, p.spin_sign)) };
        // (5.3), never tensile
        let f_normal =
            if c.s >= p.clearance { (p.stiffness * (c.s - p.clearance) + p.damping * s_rate).max(0.0) } else { 0.0 };
        let f_centripetal = if c.s >= p.clearance || !p.centripetal_in_contact_only {
            p.rotor_mass * c.s * orbit_rate * orbit_rate // (5.4)
        } else {
            0.0
        };
        let g = (c.speed.abs() / p.rated_speed) * (f_normal + f_centripetal) / p.max_force; // (5.7), (5.8)/BF
        self.bf_sum += bf;
        self.g_sum += g;
        self.g_max = self.g_max.max(g);
        self.count += 1;
    }

    /// The figures of the record so far (the held last sample counted with one-sided rates).
    pub fn result(&self) -> RdqResult {
        let mut r = self.clone();
        if let (Some(cur), Some(prev)) = (self.cur, self.prev) {
            let dt = 1.0 / self.p.fs;
            r.accumulate(&cur, (cur.s - prev.s) / dt, (cur.angle - prev.angle) / dt);
        } else if let Some(cur) = self.cur {
            r.accumulate(&cur, 0.0, 0.0);
        }
        if r.count == 0 {
            return RdqResult {
                rdq: 0.0,
                rdq_si: 0.0,
                scale: self.p.scale,
                bouncing_factor: 0.0,
                mean: 0.0,
                max: 0.0,
                samples: 0,
            };
        }
        let n = r.count as f64;
        let bf = r.bf_sum / n;
        let (mean, max) = (bf * r.g_sum / n, bf * r.g_max);
        RdqResult {
            rdq: self.p.scale * (mean + max),
            rdq_si: mean + max,
            scale: self.p.scale,
            bouncing_factor: bf,
            mean,
            max,
            samples: r.count,
        }
    }
}

/// An angle difference wrapped into (−π, π].
#[inline]
pub(super) fn wrap(d: f64) -> f64 {
    let mut d = d % TAU;
    if d > PI {
        d -= TAU;
    } else if d <= -PI {
        d += TAU;
    }
    d
}
