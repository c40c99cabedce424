//! The backup-bearing contact law in vector form (thesis 3.1–3.15; docs/physics.md#contact and
//! docs/physics.md#friction).
//!
//! One call evaluates one bearing at one instant: normal force, Coulomb friction with a
//! regularised sign, and the force and torques on rotor and race. No allocation, no state.
//!
//! Frame: `e` is the rotor centre at the BB node relative to the BB (housing) centre, already
//! minus the housing displacement and the centre offset; s = |e|, n = e/s (outward normal,
//! rotor towards race), t = z × n = (−n_y, n_x) (positive counter-clockwise), δ = s − c.
//! The slip velocity of the rotor surface over the race surface at the contact point is
//!
//! ```text
//! v_s = ė·t + Ω·R_rotor − ω_race·R_race
//! ```
//!
//! (the thesis, 3.14, has only the two surface speeds; the whirl term ė·t is on by default and
//! [`ContactParams::whirl_slip`] drops it). Friction on the rotor is F_t·t with
//! F_t = −μ·Fn·S(v_s/v_reg) at the contact point: a force F_t·t on the centre plus the torque
//! F_t·R_rotor on the spin; the race gets −F_t·R_race. The x/y cross-coupling of (3.13) is the
//! x and y components of this vector force; it is not coded separately. The housing (or ground,
//! for a rigid housing) receives −[`ContactForces::force_on_rotor`].
//!
//! Regularisation ([`smooth_sign`]): S(x) = x·(15 − 10x² + 3x⁴)/8 for |x| < 1, sgn(x) beyond.
//! It is odd, monotone and twice continuously differentiable, so zero slip does not chatter.
//! For |v_s| ≥ v_reg the friction is exactly Coulomb, |F_t| = μ·Fn; for |v_s| < v_reg it is
//! below μ·Fn and passes through zero with slope dF_t/dv_s = −(15/8)·μ·Fn/v_reg (a viscous
//! sticking law). An integrator sees a sticking time constant of about
//! m_eq·v_reg/(1.875·μ·Fn), with m_eq the effective mass of the slip coordinate
//! (1/m_eq = R_rotor²/J_rotor + R_race²/J_race): a smaller v_reg is closer to Coulomb and stiffer.

use crate::plausible::{Issue, Plausible};

/// Normal-force law while the surfaces overlap (δ > 0).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum NormalLaw {
    /// Linear spring–dashpot (Kelvin–Voigt), Fn = K·δ + C·δ̇ (3.1); K in N/m, C in N·s/m.
    #[default]
    Linear,
    /// Hertzian spring with Hunt–Crossley damping, Fn = K·δⁿ + λ·δⁿ·δ̇ = δⁿ·(K + λ·δ̇).
    /// K is then in N/mⁿ and C is not used. Point contact of a ball: n = 1.5; the
    /// load–deflection of a whole ball bearing: n ≈ 10/9. λ from a restitution coefficient:
    /// [`hunt_crossley_lambda`].
    HuntCrossley {
        /// Exponent n (> 0), dimensionless.
        exponent: f64,
        /// Damping factor λ, N·s/m^(n+1) (units of K per m/s).
        lambda: f64,
    },
}

/// Hunt–Crossley damping factor λ = 3·K·(1 − e)/(2·v₀) for a restitution coefficient e at the
/// impact speed v₀ (m/s) (Hunt & Crossley 1975; accurate for e close to 1).
pub fn hunt_crossley_lambda(stiffness: f64, restitution: f64, impact_speed: f64) -> f64 {
    1.5 * stiffness * (1.0 - restitution) / impact_speed
}

/// When a contact ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Separation {
    /// The physical law: a contact pushes, it never pulls. Fn = max(0, law) while δ > 0, so the
    /// surfaces separate when the force reaches zero (docs/physics.md#contact). The default.
    #[default]
    ForceZero,
    /// The law is applied unclamped while δ > 0, so the force may pull until δ returns to zero
    /// (the half cycle of a linear oscillator). For verification against closed forms only.
    Penetration,
}

/// Parameters of the contact law of one backup bearing (normally from
/// [`BackupBearing::contact_params`](crate::model::backup_bearing::BackupBearing::contact_params)).
/// Defaults are those of the thesis rig's BB1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Radial clearance c, m. Default 290 µm (thesis §4.2, BB1). Range [`Self::CLEARANCE`],
    /// and below the journal radius.
    pub clearance: f64,
    /// Contact stiffness K of bearing and mount at the contact, N/m (N/mⁿ for Hunt–Crossley)
    /// (3.1). Default 1e8 N/m \[assumed: the thesis never states it, §6.2; not fixed by any
    /// chapter-4 observation (docs/validation.md#calibration-against-chapter-4); typical of a
    /// rolling bearing in its housing, the rig file's value]. Range [`Self::STIFFNESS`].
    pub stiffness: f64,
    /// Contact damping C, N·s/m (linear law only) (3.1). Default 2e3 N·s/m \[assumed, as the
    /// rig file]: ζ ≈ 0.05 for the 3.5 kg share of the 7 kg rotor on 1e8 N/m (restitution
    /// about 0.85). Not negative (a negative one feeds energy into
    /// every contact); range [`Self::DAMPING`].
    pub damping: f64,
    /// Normal-force law. Default [`NormalLaw::Linear`], Fn = K·δ + C·δ̇ (3.1).
    pub normal_law: NormalLaw,
    /// Separation criterion. Default [`Separation::ForceZero`] (never tensile).
    pub separation: Separation,
    /// Coulomb friction coefficient μ between rotor and inner race, dimensionless.
    /// Default 0.204 (thesis §4.3). From 0 to 2.
    pub friction: f64,
    /// Slip regularisation speed v_reg, m/s: the friction is exactly μ·Fn for |v_s| ≥ v_reg
    /// (see [`smooth_sign`]); 0 gives the bare sign function. Default 1e-2 m/s: on the thesis
    /// rig the summary figures differ by < 0.1 % from 1e-3 m/s at 6.5× fewer steps
    /// (BENCHMARKS.md), since the sticking phase of the regularised friction is stiff.
    pub slip_regularisation: f64,
    /// Include the whirl term ė·t in the slip velocity (docs/physics.md#friction). Default
    /// true; false reproduces (3.14).
    pub whirl_slip: bool,
    /// Rotor journal radius R_rotor at the bearing, m. Default 12.21 mm \[assumed: 25 mm bore
    /// minus the clearance, as in examples/thesis_rig.toml]. Range [`Self::RADIUS`].
    pub journal_radius: f64,
    /// Race contact (bore) radius R_race, m. Default 12.5 mm \[assumed: 25 mm bore]. Above the
    /// journal radius; range [`Self::RADIUS`].
    pub race_radius: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            clearance: 290e-6,
            stiffness: 1e8,
            damping: 2e3,
            normal_law: NormalLaw::Linear,
            separation: Separation::ForceZero,
            friction: 0.204,
            slip_regularisation: 1e-2,
            whirl_slip: true,
            journal_radius: 12.21e-3,
            race_radius: 12.5e-3,
        }
    }
}

impl ContactParams {
    /// Radial clearance: 0.1 µm … 0.1 m; typically 10 µm … 2 mm (half the AMB air gap of
    /// machines from 10 mm to 1 m journals; the rig's 290 µm).
    pub const CLEARANCE: Plausible =
        Plausible { what: "a radial clearance", unit: ("mm", 1e-3), min: 1e-7, max: 0.1, typical: (1e-5, 2e-3) };
    /// Contact stiffness: 1e3 … 1e12 N/m; typically 1e5 (a polymer bush, ROSS's rub at
    /// 1.1e6) … 5e10 (a large rolling bearing's Hertz stiffness). Below, the rotor's weight
    /// alone pushes it through any clearance; above, steel itself is softer.
    pub const STIFFNESS: Plausible =
        Plausible { what: "a contact stiffness", unit: ("N/m", 1.0), min: 1e3, max: 1e12, typical: (1e5, 5e10) };
    /// Contact damping: 0 … 1e9 N·s/m; typically up to 1e6 N·s/m.
    pub const DAMPING: Plausible =
        Plausible { what: "a contact damping", unit: ("N*s/m", 1.0), min: 0.0, max: 1e9, typical: (0.0, 1e6) };
    /// A Hertzian contact's stiffness, K in N/mⁿ, checked as its tangent stiffness n·K·δⁿ⁻¹ at
    /// δ = [`HERTZ_PENETRATION`](Self::HERTZ_PENETRATION) against the linear law's range (a
    /// steel ball's K ≈ 1e10 N/m^1.5 gives 5e7 N/m).
    pub const HERTZ_STIFFNESS: Plausible =
        Plausible { what: "a Hertzian contact's tangent stiffness n·K·δⁿ⁻¹ at δ = 10 µm", ..Self::STIFFNESS };
    /// The penetration at which a Hertzian stiffness is checked, m.
    pub const HERTZ_PENETRATION: f64 = 1e-5;
    /// Hunt–Crossley damping over the stiffness, λ/K = 3(1 − e)/(2·v) (Hunt & Crossley; e the
    /// restitution at impact speed v): 0 … 1e4 s/m (e = 0 at 0.15 mm/s); typically up to
    /// 100 s/m (e = 0.3 at 1 cm/s). Checked as the ratio, so that it holds for any exponent.
    pub const HUNT_CROSSLEY: Plausible = Plausible {
        what: "a Hunt–Crossley damping over the stiffness, λ/K,",
        unit: ("s/m", 1.0),
        min: 0.0,
        max: 1e4,
        typical: (0.0, 100.0),
    };
    /// Journal and race radii: 0.1 mm … 5 m; typically 2 mm … 1 m.
    pub const RADIUS: Plausible =
        Plausible { what: "a radius", unit: ("mm", 1e-3), min: 1e-4, max: 5.0, typical: (2e-3, 1.0) };

    /// What is impossible or unusual in these parameters, per key (as in the model file). The
    /// geometry: the clearance is a gap between journal and race, so it is smaller than the
    /// journal radius, and the journal sits inside the race (R_journal < R_race, the rolling
    /// ratio of the race speed); the damping dissipates; μ lies in [0, 2].
    pub fn validate(&self) -> Vec<Issue> {
        // a Hertzian K is in N/mⁿ: its range is the linear one's for its tangent stiffness
        // n·K·δⁿ⁻¹ at a typical penetration of 10 µm
        let stiffness = match self.normal_law {
            NormalLaw::Linear => Self::STIFFNESS.check("stiffness", self.stiffness),
            NormalLaw::HuntCrossley { exponent: n, .. } => {
                Self::HERTZ_STIFFNESS.check("stiffness", n * self.stiffness * Self::HERTZ_PENETRATION.powf(n - 1.0))
            }
        };
        let mut issues: Vec<Issue> = [
            Self::CLEARANCE.check("clearance", self.clearance),
            stiffness,
            Self::RADIUS.check("journal_radius", self.journal_radius),
            Self::RADIUS.check("race_radius", self.race_radius),
        ]
        .into_iter()
        .flatten()
        .collect();
        let m = |v: f64| format!("{} mm", crate::units::short(v * 1e3));
        let bad = |issues: &[Issue], key: &str| issues.iter().any(|i| i.key == key && !i.warning);
        if !bad(&issues, "clearance")
            && self.clearance.partial_cmp(&self.journal_radius) != Some(std::cmp::Ordering::Less)
        {
            issues.push(Issue::error(
                "clearance",
                format!(
                    "a radial clearance smaller than the journal radius ({}): the gap between journal and race",
                    m(self.journal_radius)
                ),
            ));
        }
        if !bad(&issues, "journal_radius")
            && !bad(&issues, "race_radius")
            && self.journal_radius.partial_cmp(&self.race_radius) != Some(std::cmp::Ordering::Less)
        {
            issues.push(Issue::error(
                "journal_radius",
                format!(
                    "a journal radius smaller than the race radius ({}): the journal runs inside the race",
                    m(self.race_radius)
                ),
            ));
        }
        if self.damping.is_nan() || self.damping < 0.0 {
            issues.push(Issue::error(
                "damping",
                "a contact damping that is not negative (a negative one feeds energy into every contact)",
            ));
        } else {
            issues.extend(Self::DAMPING.check("damping", self.damping));
        }
        if let NormalLaw::HuntCrossley { lambda, .. } = self.normal_law {
            issues.extend(Self::HUNT_CROSSLEY.check("hunt_crossley", lambda / self.stiffness));
        }
        if !(0.0..=2.0).contains(&self.friction) {
            issues.push(Issue::error("friction", "expected a friction coefficient from 0 to 2"));
        }
        if !(self.slip_regularisation >= 0.0 && self.slip_regularisation <= 10.0) {
            issues.push(Issue::error("slip_regularisation", "expected a slip speed from 0 to 10 m/s"));
        }
        issues
    }
}

/// What the contact law returns for one bearing at one instant (SI units, frame of the module
/// docs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactForces {
    /// Penetration δ = s − c (+ run-out), m; δ ≤ 0 means no contact.
    pub penetration: f64,
    /// Penetration rate δ̇ = ė·n (+ run-out rate), m/s.
    pub penetration_rate: f64,
    /// Unit normal n = e/s (zero vector when s = 0).
    pub normal: [f64; 2],
    /// Normal force Fn, N: ≥ 0 (tensile only with [`Separation::Penetration`]); 0 out of contact.
    pub normal_force: f64,
    /// Slip velocity v_s of the rotor surface relative to the race at the contact point, m/s.
    pub slip_velocity: f64,
    /// Friction force on the rotor along t, N: F_t = −μ·Fn·S(v_s/v_reg).
    pub friction_force: f64,
    /// Total force on the rotor centre, −Fn·n + F_t·t, N (x, y).
    pub force_on_rotor: [f64; 2],
    /// Friction torque on the rotor spin about +z, F_t·R_rotor, N·m (3.12, 3.17).
    pub torque_on_rotor: f64,
    /// Friction torque on the race about +z, −F_t·R_race, N·m (3.16).
    pub torque_on_race: f64,
    /// Whether the surfaces overlap (δ > 0). With the default law the force may still be zero
    /// when the surfaces separate faster than the spring recovers.
    pub in_contact: bool,
}

/// The heat a backup bearing's contact and race produce, W, each ≥ 0: what the bearing's stage
/// offers to later ones (a thermal network) through `Stage::offered`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct BearingHeat {
    /// Friction at the contact, −F_t·v_s.
    pub friction: f64,
    /// The race drag, −τ_d·ω.
    pub race_drag: f64,
    /// The contact's damping loss, (Fn − F_elastic)·δ̇: C·δ̇² for the linear law, λ·δⁿ·δ̇² for
    /// Hunt–Crossley, and the spring's power K·δ·|δ̇| when the surfaces part faster than it
    /// recovers (Fn = 0).
    pub damping: f64,
}

impl BearingHeat {
    /// The heat of contact `c` under law `p`, with the race drag torque `drag` (N·m, on the race)
    /// at race speed `race_speed` (rad/s).
    #[inline]
    pub fn of(p: &ContactParams, c: &ContactForces, drag: f64, race_speed: f64) -> Self {
        let damping = if c.in_contact {
            (c.normal_force - p.elastic_force(c.penetration)) * c.penetration_rate
        } else {
            0.0
        };
        BearingHeat { friction: -c.friction_force * c.slip_velocity, race_drag: -drag * race_speed, damping }
    }

    /// Their sum, W.
    #[inline]
    pub fn total(&self) -> f64 {
        self.friction + self.race_drag + self.damping
    }
}

/// Regularised sign S(v/v_reg): x·(15 − 10x² + 3x⁴)/8 with x = v/v_reg clamped to [−1, 1].
///
/// Odd, monotone, C², S(0) = 0, S'(0) = 15/(8·v_reg), and exactly ±1 for |v| ≥ v_reg.
/// v_reg ≤ 0 gives sgn(v) with sgn(0) = 0. NaN propagates.
#[inline]
pub fn smooth_sign(v: f64, v_reg: f64) -> f64 {
    let x = (v / v_reg.max(f64::MIN_POSITIVE)).clamp(-1.0, 1.0);
    let x2 = x * x;
    x * (1.875 + x2 * (-1.25 + 0.375 * x2))
}

/// The contact law (3.1, 3.11–3.17 in vector form) for rotor centre `e` (m) and velocity
/// `e_dot` (m/s) relative to the bearing centre, rotor spin `spin` Ω and race speed
/// `race_speed` ω_race (rad/s, signed, positive counter-clockwise about +z).
#[inline]
pub fn contact_forces(p: &ContactParams, e: [f64; 2], e_dot: [f64; 2], spin: f64, race_speed: f64) -> ContactForces {
    contact_forces_with_runout(p, e, e_dot, spin, race_speed, 0.0, 0.0)
}

/// [`contact_forces`] with a run-out (non-circularity, §4.7) `runout` r (m) added to the
/// penetration, δ = s − c + r, and its rate `runout_rate` ṙ (m/s) added to δ̇.
#[inline]
pub fn contact_forces_with_runout(
    p: &ContactParams,
    e: [f64; 2],
    e_dot: [f64; 2],
    spin: f64,
    race_speed: f64,
    runout: f64,
    runout_rate: f64,
) -> ContactForces {
    let s = (e[0] * e[0] + e[1] * e[1]).sqrt();
    // s = 0 (rotor exactly centred): no direction; n = t = 0 keeps every output finite.
    let inv = if s > 0.0 { 1.0 / s } else { 0.0 };
    let n = [e[0] * inv, e[1] * inv];
    let t = [-n[1], n[0]];
    let delta = s - p.clearance + runout;
    let delta_dot = e_dot[0] * n[0] + e_dot[1] * n[1] + runout_rate;

    let law = match p.normal_law {
        NormalLaw::Linear => p.stiffness * delta + p.damping * delta_dot,
        NormalLaw::HuntCrossley { exponent, lambda } => {
            delta.max(0.0).powf(exponent) * (p.stiffness + lambda * delta_dot)
        }
    };
    let law = match p.separation {
        Separation::ForceZero => law.max(0.0),
        Separation::Penetration => law,
    };
    let in_contact = delta > 0.0;
    let fn_ = if in_contact { law } else { 0.0 };

    let whirl = if p.whirl_slip { e_dot[0] * t[0] + e_dot[1] * t[1] } else { 0.0 };
    let v_s = whirl + spin * p.journal_radius - race_speed * p.race_radius;
    let ft = -p.friction * fn_ * smooth_sign(v_s, p.slip_regularisation);

    ContactForces {
        penetration: delta,
        penetration_rate: delta_dot,
        normal: n,
        normal_force: fn_,
        slip_velocity: v_s,
        friction_force: ft,
        force_on_rotor: [-fn_ * n[0] + ft * t[0], -fn_ * n[1] + ft * t[1]],
        torque_on_rotor: ft * p.journal_radius,
        torque_on_race: -ft * p.race_radius,
        in_contact,
    }
}

/// Derivatives of [`contact_forces`] with respect to its inputs x = (e_x, e_y, ė_x, ė_y, Ω,
/// ω_race), in that column order (SI units per unit input).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactJacobian {
    /// ∂(force on rotor)/∂x: rows x and y.
    pub force: [[f64; 6]; 2],
    /// ∂(torque on rotor)/∂x.
    pub torque_on_rotor: [f64; 6],
    /// ∂(torque on race)/∂x (friction only).
    pub torque_on_race: [f64; 6],
    /// ∂Fn/∂x.
    pub normal_force: [f64; 6],
}

/// Derivative of [`smooth_sign`] with respect to v: 15·(1 − x²)²/(8·v_reg) inside |x| < 1,
/// 0 outside (and for v_reg ≤ 0).
#[inline]
pub fn smooth_sign_slope(v: f64, v_reg: f64) -> f64 {
    if v_reg <= 0.0 {
        return 0.0;
    }
    let x = v / v_reg;
    if x.abs() >= 1.0 {
        return 0.0;
    }
    let a = 1.0 - x * x;
    1.875 * a * a / v_reg
}

/// [`contact_forces`] and its exact derivatives ([`ContactJacobian`]), for the implicit
/// integrator. With s = |e|, n = e/s, t = (−n_y, n_x): ∂n/∂e = t·tᵀ/s, ∂t/∂e = −n·tᵀ/s,
/// ∂δ/∂e = nᵀ, ∂δ̇/∂e = (ė·t)·tᵀ/s, ∂δ̇/∂ė = nᵀ, ∂v_s/∂e = −(ė·n)·tᵀ/s (whirl term),
/// ∂v_s/∂ė = tᵀ, ∂v_s/∂Ω = R_rotor, ∂v_s/∂ω = −R_race; F_t = −μ·Fn·S(v_s/v_reg).
pub fn contact_jacobian(
    p: &ContactParams,
    e: [f64; 2],
    e_dot: [f64; 2],
    spin: f64,
    race_speed: f64,
) -> (ContactForces, ContactJacobian) {
    contact_jacobian_with_runout(p, e, e_dot, spin, race_speed, 0.0, 0.0)
}

/// [`contact_jacobian`] at a penetration shifted by a run-out r and its rate ṙ
/// ([`contact_forces_with_runout`]), which are held fixed: the run-out's own slopes (through
/// the contact direction and the rotor angle, of order r/s relative) are left out.
pub fn contact_jacobian_with_runout(
    p: &ContactParams,
    e: [f64; 2],
    e_dot: [f64; 2],
    spin: f64,
    race_speed: f64,
    runout: f64,
    runout_rate: f64,
) -> (ContactForces, ContactJacobian) {
    let cf = contact_forces_with_runout(p, e, e_dot, spin, race_speed, runout, runout_rate);
    let mut j = ContactJacobian::default();
    let s = (e[0] * e[0] + e[1] * e[1]).sqrt();
    if !cf.in_contact || s == 0.0 {
        return (cf, j);
    }
    let n = cf.normal;
    let t = [-n[1], n[0]];
    let (delta, delta_dot) = (cf.penetration, cf.penetration_rate);
    let et = e_dot[0] * t[0] + e_dot[1] * t[1];
    let en = e_dot[0] * n[0] + e_dot[1] * n[1];
    // derivatives of δ, δ̇ and v_s: columns (e_x, e_y, ė_x, ė_y, Ω, ω)
    let d_delta = [n[0], n[1], 0.0, 0.0, 0.0, 0.0];
    let d_delta_dot = [et * t[0] / s, et * t[1] / s, n[0], n[1], 0.0, 0.0];
    let w = if p.whirl_slip { 1.0 } else { 0.0 };
    let d_vs = [-w * en * t[0] / s, -w * en * t[1] / s, w * t[0], w * t[1], p.journal_radius, -p.race_radius];
    // normal force: zero slope where the law is clamped at zero
    let law = match p.normal_law {
        NormalLaw::Linear => p.stiffness * delta + p.damping * delta_dot,
        NormalLaw::HuntCrossley { exponent, lambda } => delta.powf(exponent) * (p.stiffness + lambda * delta_dot),
    };
    let clamped = p.separation == Separation::ForceZero && law < 0.0;
    let (k_delta, k_rate) = if clamped {
        (0.0, 0.0)
    } else {
        match p.normal_law {
            NormalLaw::Linear => (p.stiffness, p.damping),
            NormalLaw::HuntCrossley { exponent, lambda } => (
                exponent * delta.powf(exponent - 1.0) * (p.stiffness + lambda * delta_dot),
                lambda * delta.powf(exponent),
            ),
        }
    };
    let fn_ = cf.normal_force;
    let sg = smooth_sign(cf.slip_velocity, p.slip_regularisation);
    let slope = smooth_sign_slope(cf.slip_velocity, p.slip_regularisation);
    let ft = cf.friction_force;
    for c in 0..6 {
        let dfn = k_delta * d_delta[c] + k_rate * d_delta_dot[c];
        let dft = -p.friction * (sg * dfn + fn_ * slope * d_vs[c]);
        // ∂n and ∂t only through e (columns 0, 1)
        let (dn, dt) = if c < 2 {
            let tc = t[c] / s;
            ([t[0] * tc, t[1] * tc], [-n[0] * tc, -n[1] * tc])
        } else {
            ([0.0; 2], [0.0; 2])
        };
        for a in 0..2 {
            j.force[a][c] = -dfn * n[a] - fn_ * dn[a] + dft * t[a] + ft * dt[a];
        }
        j.normal_force[c] = dfn;
        j.torque_on_rotor[c] = dft * p.journal_radius;
        j.torque_on_race[c] = -dft * p.race_radius;
    }
    (cf, j)
}

impl ContactParams {
    /// The spring part of the normal law at penetration δ > 0, N: K·δ, or K·δⁿ (Hunt–Crossley).
    #[inline]
    pub fn elastic_force(&self, delta: f64) -> f64 {
        match self.normal_law {
            NormalLaw::Linear => self.stiffness * delta,
            NormalLaw::HuntCrossley { exponent, .. } => self.stiffness * delta.max(0.0).powf(exponent),
        }
    }

    /// [`contact_forces`] with these parameters.
    #[inline]
    pub fn evaluate(&self, e: [f64; 2], e_dot: [f64; 2], spin: f64, race_speed: f64) -> ContactForces {
        contact_forces(self, e, e_dot, spin, race_speed)
    }
}
