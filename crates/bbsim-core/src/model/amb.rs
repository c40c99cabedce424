//! Radial active magnetic bearing (AMB), thesis §3.5 and Figure 14.
//!
//! Two levels (Table 7, "Linear AMB model" and "Non-linear AMB model"):
//!
//! - [`AmbModel::Linear`]: a stiffness and a damper in parallel at the actuator node (eq. 4.3).
//! - [`AmbModel::Controller`]: per axis, the sensor reading at the *sensor* node (non-collocated,
//!   §3.6, Figure 16) goes into a PID controller with a filtered derivative; the control current
//!   is added to and subtracted from the bias current to give the references of the upper and
//!   lower power amplifiers (first-order current loops with a current limit); the coil currents
//!   give the force (3.22) with the real gaps at the *actuator* node.
//!
//! Everything here is a pure, allocation-free function of a small state ([`AmbState`], 8 numbers
//! per radial AMB) so that a time integrator can call [`derivatives`] at every right-hand-side
//! evaluation and keep the states in its flat state vector ([`AmbState::write_to`],
//! [`AmbState::read_from`]).
//!
//! Signs (frame of docs/conventions.md#axes): positive x is toward the "upper x" magnet, which
//! pulls toward +x; positive y is toward the "upper y" magnet, which pulls toward +y (up, against
//! gravity, in a horizontal machine). Actuator positions are measured from the AMB stator centre.
//!
//! Failures (Appendix B, Table 8) are driven by [`AmbSwitches`]: all on is levitation, all off is
//! mode 13 (every current decays through its coil, L/R, and the force follows the decaying
//! currents). The per-axis building blocks ([`axis_derivatives`] with [`AxisSwitches`] and an
//! explicit sensor reading) also express the other modes: a sensor signal to full scale or zero
//! (modes 1–6: pass that reading), single amplifiers off (7–10), bias off (11), control off with
//! bias on (12).

use crate::error::ModelError;

/// Permeability of vacuum, 4π·10⁻⁷ H/m (the classical value; CODATA 2018 differs by 5.5·10⁻¹⁰
/// relative).
pub const MU0: f64 = 4.0e-7 * std::f64::consts::PI;

/// The smallest magnetic gap used in the force law, as a fraction of the nominal gap g0.
///
/// Physically the gap never closes (the backup bearing stops the rotor first), but the force law
/// (3.22) must never divide by zero: a gap g0 ∓ x below `GAP_MIN_FRACTION·g0` is replaced by
/// `GAP_MIN_FRACTION·g0`, so the force stays finite (large) for x at or beyond the gap.
pub const GAP_MIN_FRACTION: f64 = 1e-3;

/// A switched-off coil whose current has decayed below this, A, is taken as empty: its
/// current stops changing and exerts no force. Without the floor the exponential decay reaches
/// subnormal numbers (below 1e-308) about 1.4 s after the failure at L/R = 2 ms, and every
/// operation on them is two orders of magnitude slower; 1e-100 A is physically nothing.
pub const CURRENT_FLOOR: f64 = 1e-100;

/// Number of states of one radial AMB with the controller model (two axes × [integral, filter,
/// upper current, lower current]).
pub const N_STATES: usize = 8;

/// Which AMB model a bearing uses (Table 7).
#[derive(Debug, Clone, PartialEq)]
pub enum AmbModel {
    /// Stiffness and damping in parallel (eq. 4.3, Table 2): F = −k·x − c·ẋ per axis at the
    /// actuator node. No states.
    Linear {
        /// Stiffness per axis, N/m.
        stiffness: f64,
        /// Damping per axis, N·s/m.
        damping: f64,
    },
    /// PID controller, amplifiers and electromagnets (§3.5, Figure 14, eq. 3.22). [`N_STATES`]
    /// states.
    Controller(AmbParams),
}

impl Default for AmbModel {
    /// The controller model with [`AmbParams::thesis_rig`].
    fn default() -> Self {
        AmbModel::Controller(AmbParams::default())
    }
}

impl AmbModel {
    /// Number of states: 0 for the linear model, [`N_STATES`] for the controller model.
    pub fn n_states(&self) -> usize {
        match self {
            AmbModel::Linear { .. } => 0,
            AmbModel::Controller(_) => N_STATES,
        }
    }

    /// Writes the levitated state ([`AmbState::levitated`]) into `out[..n_states()]`.
    pub fn write_levitated_state(&self, out: &mut [f64]) {
        if let AmbModel::Controller(p) = self {
            AmbState::levitated(p).write_to(out);
        }
    }

    /// The force on the rotor at the actuator (x, y), N, as [`derivatives`](Self::derivatives)
    /// returns it, without the state derivatives.
    pub fn force(
        &self,
        state: &[f64],
        switches: AmbSwitches,
        actuator: [f64; 2],
        actuator_velocity: [f64; 2],
    ) -> [f64; 2] {
        match self {
            AmbModel::Linear { stiffness, damping } => std::array::from_fn(|j| {
                let sw = switches.axis(j);
                if sw.controller_on && sw.upper_on && sw.lower_on {
                    -stiffness * actuator[j] - damping * actuator_velocity[j]
                } else {
                    0.0
                }
            }),
            AmbModel::Controller(p) => force(p, &AmbState::read_from(state), actuator),
        }
    }

    /// Whether the force depends on the actuator velocity (the linear model's damping).
    pub fn force_depends_on_velocity(&self) -> bool {
        matches!(self, AmbModel::Linear { .. })
    }

    /// Number of states of one axis: 0 for the linear model, [`N_STATES`]/2 for the controller.
    pub fn axis_states(&self) -> usize {
        self.n_states() / 2
    }

    /// One axis `j` (0 = x, 1 = y) of [`derivatives`](Self::derivatives): `state` and `d_state`
    /// are that axis' [`axis_states`](Self::axis_states) values (integral, filter, upper and
    /// lower current), the kinematic inputs are the axis' components; returns the axis force, N.
    #[allow(clippy::too_many_arguments)]
    pub fn axis_derivatives(
        &self,
        j: usize,
        state: &[f64],
        switches: AmbSwitches,
        sensor: f64,
        sensor_velocity: f64,
        actuator: f64,
        actuator_velocity: f64,
        d_state: &mut [f64],
    ) -> f64 {
        let sw = switches.axis(j);
        match self {
            AmbModel::Linear { stiffness, damping } => {
                if sw.controller_on && sw.upper_on && sw.lower_on {
                    -stiffness * actuator - damping * actuator_velocity
                } else {
                    0.0
                }
            }
            AmbModel::Controller(p) => {
                let st = AmbAxisState { integral: state[0], filter: state[1], i_upper: state[2], i_lower: state[3] };
                let (reading, rate) = faulty_reading(p, j, switches.sensors[j], sensor, sensor_velocity);
                let mut d = AmbAxisState::default();
                let f = axis_derivatives(p, &st, sw, reading, rate, actuator, &mut d);
                d_state[..4].copy_from_slice(&[d.integral, d.filter, d.i_upper, d.i_lower]);
                f
            }
        }
    }

    /// Force on the rotor at the actuator node (x, y), N, and the state derivatives written into
    /// `d_state[..n_states()]` (`state` likewise holds `n_states()` values).
    ///
    /// The linear model gives F = −k·x_actuator − c·ẋ_actuator on an axis whose controller and
    /// both amplifiers are on, and zero otherwise (the linear level has no coil dynamics: the
    /// force vanishes at once). The controller model is [`derivatives`]; it ignores
    /// `actuator_velocity`.
    #[allow(clippy::too_many_arguments)]
    pub fn derivatives(
        &self,
        state: &[f64],
        switches: AmbSwitches,
        sensor: [f64; 2],
        sensor_velocity: [f64; 2],
        actuator: [f64; 2],
        actuator_velocity: [f64; 2],
        d_state: &mut [f64],
    ) -> [f64; 2] {
        match self {
            AmbModel::Linear { stiffness, damping } => {
                let mut f = [0.0; 2];
                for (j, fj) in f.iter_mut().enumerate() {
                    let sw = switches.axis(j);
                    if sw.controller_on && sw.upper_on && sw.lower_on {
                        *fj = -stiffness * actuator[j] - damping * actuator_velocity[j];
                    }
                }
                f
            }
            AmbModel::Controller(p) => {
                let s = AmbState::read_from(state);
                let mut d = AmbState::default();
                let f = derivatives(p, &s, switches, sensor, sensor_velocity, actuator, &mut d);
                d.write_to(d_state);
                f
            }
        }
    }
}

/// Parameters of one radial AMB with its controller (two identical axes x and y, each with an
/// upper/lower electromagnet pair), thesis §3.5 and Figure 14.
///
/// The thesis gives no AMB numbers; [`AmbParams::thesis_rig`] documents where each default comes
/// from. `Default` is [`AmbParams::thesis_rig`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AmbParams {
    /// Nominal air gap g0 between rotor and each pole when centred, m. Default 0.5 mm.
    pub gap: f64,
    /// Turns N of the coil of one electromagnet (both poles of the magnet). Default 200.
    pub turns: f64,
    /// Area A of one pole face, m². Default 4·10⁻⁴ m² (10 mm × 40 mm).
    pub pole_area: f64,
    /// Half-angle α between the two poles of one magnet, rad (the pole force acts at α to the
    /// axis). Default π/8 (22.5°, 8-pole stator).
    pub pole_half_angle: f64,
    /// Bias current i0, A. Default 2 A.
    pub bias_current: f64,
    /// Proportional gain kp, A/m. Default 19 498 A/m \[calibrated: `examples/calibration/thesis_ch4.toml`, O1 §6.3 + O2 §4.4;
    /// docs/validation.md#calibration-against-chapter-4\].
    pub kp: f64,
    /// Integral gain ki, A/(m·s). Default 50 000 A/(m·s).
    pub ki: f64,
    /// Derivative gain kd, A·s/m. Default 2.552 A·s/m \[calibrated: `examples/calibration/thesis_ch4.toml`, O1 §6.3 + O2 §4.4;
    /// docs/validation.md#calibration-against-chapter-4\].
    pub kd: f64,
    /// Time constant tf of the first-order derivative filter, s (derivative kd·s/(tf·s + 1));
    /// 0 means an ideal derivative from the sensor velocity. Default 10⁻⁴ s.
    pub derivative_time_constant: f64,
    /// Bandwidth of the power amplifiers' first-order current loop, Hz. Default 2 000 Hz.
    pub amplifier_bandwidth: f64,
    /// Amplifier current limit, A: the currents are unipolar, 0 … limit. Default 4 A.
    pub current_limit: f64,
    /// Inductance L of one electromagnet coil, H (with R: the decay of a switched-off coil).
    /// Default 20 mH.
    pub coil_inductance: f64,
    /// Resistance R of one electromagnet coil, Ω. Default 1 Ω.
    pub coil_resistance: f64,
    /// Sensor range, m: the reading x_sensor − x_ref saturates at ±range. Default 0.5 mm.
    pub sensor_range: f64,
    /// Reference position x_ref of each axis (x, y), m. Default (0, 0).
    pub reference: [f64; 2],
    /// Saturation flux density of the magnet iron, T: the air-gap flux density
    /// B = μ0·N·i/(2g) of a magnet cannot exceed it, so its force is at most B_sat²·A·cos α/μ0.
    /// Without it (3.22) grows as 1/g² and a coil still carrying current pulls a rotor that
    /// tilts towards the poles with thousands of newtons. Default 1.6 T \[assumed: silicon
    /// steel]; infinity turns it off.
    pub saturation_flux_density: f64,
}

impl Default for AmbParams {
    fn default() -> Self {
        Self::thesis_rig()
    }
}

impl AmbParams {
    /// One AMB of the thesis test rig (§4.1: two radial AMBs, two eddy-current probes each, a
    /// 7.08 kg rotor with the AMBs 340 mm apart in `examples/thesis_rig.toml`).
    ///
    /// The thesis gives the structure (§3.5, Figure 14: PID, bias ± control current, two power
    /// amplifiers per axis, force law 3.22; Table 8: PWM amplifiers that can be disabled, a bias
    /// supply) but no numbers, so every value is chosen, the gains kp and kd by calibration
    /// against the thesis' chapter 4 and the rest by assumption. `examples/thesis_rig.toml` (the
    /// built-in rig) sets the same kp and kd: one rig, not two.
    ///
    /// - g0 = 0.5 mm \[assumed\]: BB clearances are usually half the AMB air gap (§2.2), which
    ///   with 290/268 µm (§4.2) gives 0.54–0.58 mm; total air gaps of such systems are
    ///   250–1 000 µm (§8.2.4); `examples/thesis_rig.toml` already assumes 0.5 mm.
    /// - N = 200, A = 4·10⁻⁴ m², α = 22.5° \[assumed\]: an 8-pole stator on the 70 mm × 40 mm
    ///   lamination stack of `examples/thesis_rig.toml`; i0 = 2 A \[assumed\] gives a bias flux
    ///   density μ0·N·i0/(2·g0) = 0.50 T; limit 4 A = 2·i0 \[assumed\] (1.0 T, below saturation;
    ///   297 N per axis, against 34.7 N of weight per AMB).
    /// - kp = 19 498 A/m, kd = 2.552 A·s/m \[calibrated: `examples/calibration/thesis_ch4.toml`,
    ///   O1 §6.3 + O2 §4.4; docs/validation.md#calibration-against-chapter-4\]: the thesis'
    ///   AMB-force unbalance method (4.3)/(4.4) on simulated levitated records at
    ///   1 000–5 000 r/min reads its 163 / 128 g·mm, 29.71° apart, and bearing one's levitated
    ///   orbit reaches its clearance from 6 000 r/min (the \[assumed\] gains before them were
    ///   6 700 A/m and 4 A·s/m, k_eff = 4.0·10⁵ N/m). ki = 50 000 A/(m·s), tf = 0.1 ms,
    ///   amplifier 2 kHz \[assumed\]. With ki_f = 148.6 N/A and ks = 5.94·10⁵ N/m they give
    ///   k_eff = 2.30·10⁶ N/m and ki_f·kd = 379 N·s/m (without the amplifier and filter lags);
    ///   on half the rotor (3.54 kg) the loop's dynamic stiffness equals m·ω² at 129.3 Hz, where
    ///   it acts as k = 2.33·10⁶ N/m, c = 132 N·s/m (damping ratio 0.023).
    /// - L = 20 mH = μ0·N²·A/(2·g0), R = 1 Ω \[assumed\]: coil decay time L/R = 20 ms.
    /// - sensor range ±0.5 mm \[assumed\]: covers the whole BB clearance.
    pub fn thesis_rig() -> Self {
        AmbParams {
            gap: 0.5e-3,
            turns: 200.0,
            pole_area: 4.0e-4,
            pole_half_angle: std::f64::consts::FRAC_PI_8,
            bias_current: 2.0,
            kp: 19498.0,
            ki: 50_000.0,
            kd: 2.552,
            derivative_time_constant: 1.0e-4,
            amplifier_bandwidth: 2000.0,
            current_limit: 4.0,
            coil_inductance: 20.0e-3,
            coil_resistance: 1.0,
            sensor_range: 0.5e-3,
            reference: [0.0, 0.0],
            saturation_flux_density: 1.6,
        }
    }

    /// The largest force of one magnet, B_sat²·A·cos α/μ0, N (infinite without saturation).
    pub fn saturation_force(&self) -> f64 {
        let b = self.saturation_flux_density;
        b * b * self.pole_area * self.pole_half_angle.cos() / MU0
    }

    /// Electromagnet constant Km = μ0·N²·A·cos(α)/4, N·m²/A² (eq. 3.22).
    pub fn electromagnet_constant(&self) -> f64 {
        MU0 * self.turns * self.turns * self.pole_area * self.pole_half_angle.cos() / 4.0
    }

    /// Force–current factor ("current stiffness") ki = 4·Km·i0/g0², N/A: linearised (3.22) is
    /// F = ki·i_c + ks·x (docs/physics.md#amb).
    pub fn current_stiffness(&self) -> f64 {
        4.0 * self.electromagnet_constant() * self.bias_current / (self.gap * self.gap)
    }

    /// Force–displacement factor ("negative position stiffness") ks = 4·Km·i0²/g0³, N/m.
    pub fn position_stiffness(&self) -> f64 {
        let g = self.gap;
        4.0 * self.electromagnet_constant() * self.bias_current * self.bias_current / (g * g * g)
    }

    /// Static stiffness of the loop with the proportional gain only, k_eff = ki·kp − ks, N/m
    /// (positive: the bearing centres the rotor).
    pub fn effective_stiffness(&self) -> f64 {
        self.current_stiffness() * self.kp - self.position_stiffness()
    }

    /// Ideal damping of the derivative gain, ki·kd, N·s/m (no filter or amplifier lag; see
    /// [`AmbParams::dynamic_stiffness`] for the real value at a frequency).
    pub fn effective_damping(&self) -> f64 {
        self.current_stiffness() * self.kd
    }

    /// Amplifier rate 2π·bandwidth, 1/s (inverse of the current-loop time constant).
    pub fn amplifier_rate(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.amplifier_bandwidth
    }

    /// Coil decay rate R/L, 1/s (a switched-off coil: di/dt = −(R/L)·i).
    pub fn decay_rate(&self) -> f64 {
        self.coil_resistance / self.coil_inductance
    }

    /// Largest force of one axis at the centre, Km·(limit/g0)², N (one magnet at the current
    /// limit, the other off).
    pub fn max_force(&self) -> f64 {
        let r = self.current_limit / self.gap;
        self.electromagnet_constant() * r * r
    }

    /// Equivalent stiffness (N/m) and damping (N·s/m) of the closed loop at the angular
    /// frequency `omega` (rad/s), linearised about the centre with collocated sensor:
    /// K(jω) = ki·C(jω)·G(jω) − ks with C = kp + ki/(jω) + kd·jω/(1 + jω·tf) and the amplifier
    /// G = 1/(1 + jω/(2π·bandwidth)); returns [Re K, Im K/ω]. For `omega` ≤ 0 it returns the
    /// lag-free values [k_eff, ki·kd].
    pub fn dynamic_stiffness(&self, omega: f64) -> [f64; 2] {
        if omega <= 0.0 || !omega.is_finite() {
            return [self.effective_stiffness(), self.effective_damping()];
        }
        // complex numbers as (re, im)
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let inv = |a: (f64, f64)| {
            let n = a.0 * a.0 + a.1 * a.1;
            (a.0 / n, -a.1 / n)
        };
        let tf = self.derivative_time_constant;
        let d = mul((0.0, self.kd * omega), inv((1.0, omega * tf)));
        let c = (self.kp + d.0, -self.ki / omega + d.1);
        let g = inv((1.0, omega / self.amplifier_rate()));
        let k = mul(c, g);
        let ki = self.current_stiffness();
        [ki * k.0 - self.position_stiffness(), ki * k.1 / omega]
    }

    /// The [`AmbModel::Linear`] with this bearing's [`AmbParams::dynamic_stiffness`] at `omega`.
    pub fn linear_equivalent(&self, omega: f64) -> AmbModel {
        let [stiffness, damping] = self.dynamic_stiffness(omega);
        AmbModel::Linear { stiffness, damping }
    }

    /// Checks the parameters; every problem is reported, with the field name as `path` (the
    /// model loader prefixes its own key path).
    pub fn validate(&self) -> Vec<ModelError> {
        let mut errors = Vec::new();
        let mut check = |path: &str, value: f64, ok: bool, expected: &str| {
            if !ok || value.is_nan() {
                errors.push(ModelError {
                    path: path.to_string(),
                    value: Some(format!("{value}")),
                    expected: expected.to_string(),
                    line: None,
                });
            }
        };
        let pos = |v: f64| v > 0.0 && v.is_finite();
        let nonneg = |v: f64| v >= 0.0 && v.is_finite();
        check("gap", self.gap, pos(self.gap), "a positive gap in m");
        check("turns", self.turns, pos(self.turns), "a positive number of turns");
        check("pole_area", self.pole_area, pos(self.pole_area), "a positive area in m^2");
        check(
            "pole_half_angle",
            self.pole_half_angle,
            nonneg(self.pole_half_angle) && self.pole_half_angle < std::f64::consts::FRAC_PI_2,
            "an angle in [0, pi/2) rad",
        );
        check("bias_current", self.bias_current, nonneg(self.bias_current), "a bias current >= 0 A");
        check("kp", self.kp, nonneg(self.kp), "a gain >= 0 A/m");
        check("ki", self.ki, nonneg(self.ki), "a gain >= 0 A/(m*s)");
        check("kd", self.kd, nonneg(self.kd), "a gain >= 0 A*s/m");
        check(
            "derivative_time_constant",
            self.derivative_time_constant,
            nonneg(self.derivative_time_constant),
            "a time constant >= 0 s",
        );
        check("amplifier_bandwidth", self.amplifier_bandwidth, pos(self.amplifier_bandwidth), "a bandwidth > 0 Hz");
        check("current_limit", self.current_limit, pos(self.current_limit), "a current limit > 0 A");
        check(
            "bias_current",
            self.bias_current,
            self.bias_current <= self.current_limit,
            "a bias current not above the current limit",
        );
        check("coil_inductance", self.coil_inductance, pos(self.coil_inductance), "an inductance > 0 H");
        // a bearing coil has 0.1-100 ohm; 10 kohm is a fine-wire coil's most, beyond it the coil's
        // L/R is a time scale no amplifier drives (and the integrator stalls on it at t = 0)
        check(
            "coil_resistance",
            self.coil_resistance,
            nonneg(self.coil_resistance) && self.coil_resistance <= 1e4,
            "a resistance from 0 to 10 kohm (a bearing coil has 0.1-100 ohm)",
        );
        check("sensor_range", self.sensor_range, pos(self.sensor_range), "a sensor range > 0 m");
        check("reference[0]", self.reference[0], self.reference[0].is_finite(), "a finite position in m");
        check("reference[1]", self.reference[1], self.reference[1].is_finite(), "a finite position in m");
        errors
    }
}

/// Controller and amplifier states of one axis.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AmbAxisState {
    /// Integral of the position error ∫e dt, m·s.
    pub integral: f64,
    /// Derivative-filter state w, m: ẇ = (e − w)/tf, filtered derivative (e − w)/tf.
    pub filter: f64,
    /// Current of the upper (positive-side) coil, A.
    pub i_upper: f64,
    /// Current of the lower (negative-side) coil, A.
    pub i_lower: f64,
}

/// States of one radial AMB (controller model). In a flat vector the order is
/// [x.integral, x.filter, x.i_upper, x.i_lower, y.integral, y.filter, y.i_upper, y.i_lower].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AmbState {
    /// The x axis.
    pub x: AmbAxisState,
    /// The y axis.
    pub y: AmbAxisState,
}

impl AmbState {
    /// Number of states, [`N_STATES`].
    pub const N_STATES: usize = N_STATES;

    /// Steady state at zero error with all amplifiers on: integral and filter zero, both
    /// currents of each axis at the bias current (clamped to the limit).
    pub fn levitated(params: &AmbParams) -> Self {
        let i = params.bias_current.min(params.current_limit).max(0.0);
        let a = AmbAxisState { integral: 0.0, filter: 0.0, i_upper: i, i_lower: i };
        AmbState { x: a, y: a }
    }

    /// Steady state at zero error that holds the static `force` (x, y), N, with the rotor at
    /// `actuator` (x, y), m: the control current i_c solves (3.22) for that force and the
    /// integral carries it (i_c = ki·∫e). `None` if a force cannot be held: it needs a current
    /// outside 0 … limit, or ki = 0 and the force is not the one at i_c = 0, or i0 = 0.
    pub fn holding(params: &AmbParams, force: [f64; 2], actuator: [f64; 2]) -> Option<Self> {
        let mut st = AmbState::default();
        for j in 0..2 {
            let p = params;
            let i0 = p.bias_current;
            let km = p.electromagnet_constant();
            let gmin = GAP_MIN_FRACTION * p.gap;
            let gu = (p.gap - actuator[j]).max(gmin);
            let gl = (p.gap + actuator[j]).max(gmin);
            let (a, b) = (1.0 / (gu * gu), 1.0 / (gl * gl));
            // (a − b)·ic² + 2·i0·(a + b)·ic + (a − b)·i0² − F/Km = 0
            let qa = a - b;
            let qb = 2.0 * i0 * (a + b);
            let qc = qa * i0 * i0 - force[j] / km;
            let disc = qb * qb - 4.0 * qa * qc;
            if disc.is_nan() || disc < 0.0 || qb <= 0.0 {
                return None;
            }
            let ic = -2.0 * qc / (qb + disc.sqrt());
            let (iu, il) = (i0 + ic, i0 - ic);
            if !(iu >= 0.0 && il >= 0.0 && iu <= p.current_limit && il <= p.current_limit) {
                return None;
            }
            let integral = if p.ki > 0.0 {
                ic / p.ki
            } else if ic.abs() <= 1e-12 * i0.max(1.0) {
                0.0
            } else {
                return None;
            };
            *st.axis_mut(j) = AmbAxisState { integral, filter: 0.0, i_upper: iu, i_lower: il };
        }
        Some(st)
    }

    /// Axis `j` (0 = x, 1 = y).
    pub fn axis(&self, j: usize) -> &AmbAxisState {
        if j == 0 {
            &self.x
        } else {
            &self.y
        }
    }

    /// Axis `j` (0 = x, 1 = y), mutable.
    pub fn axis_mut(&mut self, j: usize) -> &mut AmbAxisState {
        if j == 0 {
            &mut self.x
        } else {
            &mut self.y
        }
    }

    /// The states as a flat array (order in [`AmbState`]).
    pub fn to_array(&self) -> [f64; N_STATES] {
        let (x, y) = (&self.x, &self.y);
        [x.integral, x.filter, x.i_upper, x.i_lower, y.integral, y.filter, y.i_upper, y.i_lower]
    }

    /// From a flat array (order in [`AmbState`]).
    pub fn from_array(a: &[f64; N_STATES]) -> Self {
        AmbState {
            x: AmbAxisState { integral: a[0], filter: a[1], i_upper: a[2], i_lower: a[3] },
            y: AmbAxisState { integral: a[4], filter: a[5], i_upper: a[6], i_lower: a[7] },
        }
    }

    /// Writes the states into `out[..N_STATES]`. Panics if `out` is shorter.
    pub fn write_to(&self, out: &mut [f64]) {
        out[..N_STATES].copy_from_slice(&self.to_array());
    }

    /// Reads the states from `s[..N_STATES]`. Panics if `s` is shorter.
    pub fn read_from(s: &[f64]) -> Self {
        let mut a = [0.0; N_STATES];
        a.copy_from_slice(&s[..N_STATES]);
        Self::from_array(&a)
    }

    /// Coil currents [upper x, lower x, upper y, lower y], A.
    pub fn currents(&self) -> [f64; 4] {
        [self.x.i_upper, self.x.i_lower, self.y.i_upper, self.y.i_lower]
    }
}

/// What one position sensor's signal conditioner delivers (Table 8 modes 1–6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SensorSignal {
    /// The reading of the rotor position (saturated at ±range).
    #[default]
    Normal,
    /// Continuity lost: the conditioner's full-scale output, +range (modes 1–3).
    FullScale,
    /// The reading is zero whatever the rotor does (modes 4–6).
    Zero,
}

/// What is switched on in one AMB, and what its sensors deliver. All on is levitation
/// ([`AmbSwitches::ALL_ON`], the default); all off is Table 8 mode 13 ([`AmbSwitches::ALL_OFF`]);
/// [`FailureMode::switches`] gives the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AmbSwitches {
    /// Amplifier of the upper (+x) magnet of the x axis.
    pub upper_x_on: bool,
    /// Amplifier of the lower (−x) magnet of the x axis.
    pub lower_x_on: bool,
    /// Amplifier of the upper (+y) magnet of the y axis.
    pub upper_y_on: bool,
    /// Amplifier of the lower (−y) magnet of the y axis.
    pub lower_y_on: bool,
    /// Controller (PID). Off: the control current is zero (the amplifiers that are on carry the
    /// bias current only, mode 12) and the integral and filter states are held.
    pub controller_on: bool,
    /// Bias current in the references (mode 11 switches it off: each magnet then carries only
    /// the control current its side asks for).
    pub bias_on: bool,
    /// The signals of the x and y sensors.
    pub sensors: [SensorSignal; 2],
}

impl Default for AmbSwitches {
    fn default() -> Self {
        Self::ALL_ON
    }
}

impl AmbSwitches {
    /// Everything on: levitation.
    pub const ALL_ON: AmbSwitches = AmbSwitches {
        upper_x_on: true,
        lower_x_on: true,
        upper_y_on: true,
        lower_y_on: true,
        controller_on: true,
        bias_on: true,
        sensors: [SensorSignal::Normal; 2],
    };
    /// Everything off: Table 8 mode 13 (all PWM amplifiers and the bias disabled).
    pub const ALL_OFF: AmbSwitches = AmbSwitches {
        upper_x_on: false,
        lower_x_on: false,
        upper_y_on: false,
        lower_y_on: false,
        controller_on: false,
        bias_on: false,
        sensors: [SensorSignal::Normal; 2],
    };

    /// The switches of axis `j` (0 = x, 1 = y).
    pub fn axis(&self, j: usize) -> AxisSwitches {
        let (upper_on, lower_on) =
            if j == 0 { (self.upper_x_on, self.lower_x_on) } else { (self.upper_y_on, self.lower_y_on) };
        AxisSwitches { upper_on, lower_on, controller_on: self.controller_on, bias_on: self.bias_on }
    }

    /// Whether no coil can carry current and the controller acts on nothing (mode 13): the
    /// AMB's states then only decay.
    pub fn all_off(&self) -> bool {
        !(self.upper_x_on || self.lower_x_on || self.upper_y_on || self.lower_y_on)
    }
}

/// The AMB failure modes of Table 8 (thesis Appendix B, after \[77\]). The axes: x horizontal,
/// y vertical (docs/conventions.md#axes); "left" is the −x magnet, "top" the +y one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FailureMode(u8);

impl FailureMode {
    /// Mode 13, everything off: the thesis' drop.
    pub const ALL_OFF: FailureMode = FailureMode(13);

    /// Mode 0 (not in Table 8): nothing fails; the failure only releases the motor, so the
    /// rotor coasts down levitated (the windage measurement of §4.5).
    pub const MOTOR_ONLY: FailureMode = FailureMode(0);

    /// Mode `n` of Table 8, 1 … 13, or 0 ([`FailureMode::MOTOR_ONLY`]).
    pub fn new(n: u8) -> Option<FailureMode> {
        (0..=13).contains(&n).then_some(FailureMode(n))
    }

    pub fn number(self) -> u8 {
        self.0
    }

    /// Table 8's description, shortened.
    pub fn describe(self) -> &'static str {
        match self.0 {
            0 => "none: only the motor is released (a levitated coast-down)",
            1 => "vertical position signal to full scale",
            2 => "horizontal position signal to full scale",
            3 => "both position signals to full scale",
            4 => "vertical position signal to zero",
            5 => "horizontal position signal to zero",
            6 => "both position signals to zero",
            7 => "horizontal left amplifier disabled",
            8 => "both horizontal amplifiers disabled",
            9 => "vertical top amplifier disabled",
            10 => "both vertical amplifiers disabled",
            11 => "bias amplifier disabled",
            12 => "all control amplifiers disabled, bias on",
            _ => "all amplifiers and the bias disabled",
        }
    }

    /// What is on, and what the sensors read, in this mode.
    pub fn switches(self) -> AmbSwitches {
        use SensorSignal::{FullScale, Normal, Zero};
        let on = AmbSwitches::ALL_ON;
        match self.0 {
            0 => on,
            1 => AmbSwitches { sensors: [Normal, FullScale], ..on },
            2 => AmbSwitches { sensors: [FullScale, Normal], ..on },
            3 => AmbSwitches { sensors: [FullScale, FullScale], ..on },
            4 => AmbSwitches { sensors: [Normal, Zero], ..on },
            5 => AmbSwitches { sensors: [Zero, Normal], ..on },
            6 => AmbSwitches { sensors: [Zero, Zero], ..on },
            7 => AmbSwitches { lower_x_on: false, ..on },
            8 => AmbSwitches { upper_x_on: false, lower_x_on: false, ..on },
            9 => AmbSwitches { upper_y_on: false, ..on },
            10 => AmbSwitches { upper_y_on: false, lower_y_on: false, ..on },
            11 => AmbSwitches { bias_on: false, ..on },
            12 => AmbSwitches { controller_on: false, ..on },
            _ => AmbSwitches::ALL_OFF,
        }
    }
}

/// What is switched on in one axis ([`axis_derivatives`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AxisSwitches {
    /// Amplifier of the upper (positive-side) magnet.
    pub upper_on: bool,
    /// Amplifier of the lower (negative-side) magnet.
    pub lower_on: bool,
    /// Controller; off: control current zero, integral and filter held.
    pub controller_on: bool,
    /// Bias current in the references (Table 8 mode 11 switches it off).
    pub bias_on: bool,
}

impl AxisSwitches {
    /// Everything on.
    pub const ALL_ON: AxisSwitches =
        AxisSwitches { upper_on: true, lower_on: true, controller_on: true, bias_on: true };
    /// Everything off.
    pub const ALL_OFF: AxisSwitches =
        AxisSwitches { upper_on: false, lower_on: false, controller_on: false, bias_on: false };
}

/// Force of one axis (3.22) with the real gaps, N: F = Km·[(i_upper/(g0 − x))² −
/// (i_lower/(g0 + x))²], x the actuator position toward the upper magnet. Each gap is at least
/// [`GAP_MIN_FRACTION`]·g0, so the force is finite for any finite currents and any x.
pub fn axis_force(params: &AmbParams, i_upper: f64, i_lower: f64, x: f64) -> f64 {
    let gmin = GAP_MIN_FRACTION * params.gap;
    let gu = (params.gap - x).max(gmin);
    let gl = (params.gap + x).max(gmin);
    let ru = if i_upper.abs() < CURRENT_FLOOR { 0.0 } else { i_upper / gu };
    let rl = if i_lower.abs() < CURRENT_FLOOR { 0.0 } else { i_lower / gl };
    if ru == 0.0 && rl == 0.0 {
        return 0.0; // both coils empty (saves the constant's cosine on every call after a failure)
    }
    // each magnet's force Km·(i/g)², capped where the iron saturates
    // (one cosine: Km = μ0·N²·A·cos α/4 and F_sat = B_sat²·A·cos α/μ0 share it)
    let ac = params.pole_area * params.pole_half_angle.cos();
    let km = MU0 * params.turns * params.turns * ac / 4.0;
    let fsat = params.saturation_flux_density * params.saturation_flux_density * ac / MU0;
    (km * ru * ru).min(fsat) - (km * rl * rl).min(fsat)
}

/// The reading and its rate that the controller of axis `j` gets from a sensor delivering
/// `signal`: the true reading ([`sensor_reading`]), +range (full scale) or 0; a faulty signal
/// does not change.
pub fn faulty_reading(params: &AmbParams, j: usize, signal: SensorSignal, x_sensor: f64, v_sensor: f64) -> (f64, f64) {
    match signal {
        SensorSignal::Normal => {
            (sensor_reading(params, j, x_sensor), sensor_reading_rate(params, j, x_sensor, v_sensor))
        }
        SensorSignal::FullScale => (params.sensor_range, 0.0),
        SensorSignal::Zero => (0.0, 0.0),
    }
}

/// Sensor reading s = x_sensor − x_ref of axis `j` (0 = x, 1 = y), saturated at ±range, m.
pub fn sensor_reading(params: &AmbParams, j: usize, x_sensor: f64) -> f64 {
    let r = params.sensor_range;
    (x_sensor - params.reference[j]).min(r).max(-r)
}

/// Rate of the sensor reading of axis `j`: the sensor velocity inside the range, 0 where the
/// reading is saturated, m/s.
pub fn sensor_reading_rate(params: &AmbParams, j: usize, x_sensor: f64, v_sensor: f64) -> f64 {
    if (x_sensor - params.reference[j]).abs() < params.sensor_range {
        v_sensor
    } else {
        0.0
    }
}

/// Control current i_c = kp·e + ki·∫e + kd·ė_f of one axis, A, with e = −`reading` (reference
/// minus position) and ė_f the filtered derivative (e − w)/tf (for tf = 0: ė = −`reading_rate`).
/// Zero when the controller is off.
pub fn control_current(
    params: &AmbParams,
    st: &AmbAxisState,
    reading: f64,
    reading_rate: f64,
    controller_on: bool,
) -> f64 {
    if !controller_on {
        return 0.0;
    }
    let e = -reading;
    params.kp * e + params.ki * st.integral + params.kd * filtered_derivative(params, st, e, reading_rate)
}

fn filtered_derivative(params: &AmbParams, st: &AmbAxisState, e: f64, reading_rate: f64) -> f64 {
    let tf = params.derivative_time_constant;
    if tf > 0.0 {
        (e - st.filter) / tf
    } else {
        -reading_rate
    }
}

/// Reference currents [upper, lower] of one axis, A: i0 ± i_c, each clamped to 0 … limit (bias
/// zero when `bias_on` is false).
pub fn reference_currents(params: &AmbParams, i_c: f64, bias_on: bool) -> [f64; 2] {
    let i0 = if bias_on { params.bias_current } else { 0.0 };
    let lim = params.current_limit;
    [(i0 + i_c).min(lim).max(0.0), (i0 - i_c).min(lim).max(0.0)]
}

/// Derivatives of one axis (Figure 14) written into `d`, and the force (3.22) on the rotor at
/// the actuator, N.
///
/// - `reading`: sensor reading s (normally [`sensor_reading`]; a sensor fault passes its own
///   value, e.g. ±range for full scale), m; `reading_rate`: its rate, m/s (used only when
///   tf = 0).
/// - Controller on: ∫e grows at e = −s, except that it stops growing once |ki·∫e| reaches the
///   current limit (anti-windup: more integral cannot raise a saturated current; this only acts
///   when the AMB is overloaded, e.g. load sharing with a BB); ẇ = (e − w)/tf (held for tf = 0).
///   Controller off: both held.
/// - Amplifier on: di/dt = 2π·bandwidth·(i_ref − i). Off: the coil current decays through the
///   coil, di/dt = −(R/L)·i (it never changes sign).
/// - `x_actuator`: actuator position from the stator centre, m (the force uses the real gaps).
#[allow(clippy::too_many_arguments)]
pub fn axis_derivatives(
    params: &AmbParams,
    st: &AmbAxisState,
    sw: AxisSwitches,
    reading: f64,
    reading_rate: f64,
    x_actuator: f64,
    d: &mut AmbAxisState,
) -> f64 {
    let e = -reading;
    if sw.controller_on {
        let saturated = (params.ki * st.integral).abs() >= params.current_limit && st.integral * e > 0.0;
        d.integral = if params.ki > 0.0 && !saturated { e } else { 0.0 };
        d.filter =
            if params.derivative_time_constant > 0.0 { (e - st.filter) / params.derivative_time_constant } else { 0.0 };
    } else {
        d.integral = 0.0;
        d.filter = 0.0;
    }
    let ic = control_current(params, st, reading, reading_rate, sw.controller_on);
    let [ru, rl] = reference_currents(params, ic, sw.bias_on);
    let (wa, decay) = (params.amplifier_rate(), params.decay_rate());
    let off = |i: f64| if i.abs() < CURRENT_FLOOR { 0.0 } else { -decay * i };
    d.i_upper = if sw.upper_on { wa * (ru - st.i_upper) } else { off(st.i_upper) };
    d.i_lower = if sw.lower_on { wa * (rl - st.i_lower) } else { off(st.i_lower) };
    axis_force(params, st.i_upper, st.i_lower, x_actuator)
}

/// Derivatives of one radial AMB (controller model) written into `d_state`, and the force on the
/// rotor at the actuator node (x, y), N.
///
/// `sensor` and `sensor_velocity` are the rotor position and velocity (x, y) at the sensor node
/// (m, m/s), `actuator` the position at the actuator node (m); they differ for a flexible or
/// tilting rotor (non-collocation, §3.6). Per axis see [`axis_derivatives`].
pub fn derivatives(
    params: &AmbParams,
    state: &AmbState,
    switches: AmbSwitches,
    sensor: [f64; 2],
    sensor_velocity: [f64; 2],
    actuator: [f64; 2],
    d_state: &mut AmbState,
) -> [f64; 2] {
    let mut f = [0.0; 2];
    for (j, fj) in f.iter_mut().enumerate() {
        let (reading, rate) = faulty_reading(params, j, switches.sensors[j], sensor[j], sensor_velocity[j]);
        *fj =
            axis_derivatives(params, state.axis(j), switches.axis(j), reading, rate, actuator[j], d_state.axis_mut(j));
    }
    f
}

/// Force on the rotor at the actuator node (x, y) from the present coil currents, N (3.22),
/// each magnet's part capped at [`AmbParams::saturation_force`].
pub fn force(params: &AmbParams, state: &AmbState, actuator: [f64; 2]) -> [f64; 2] {
    [
        axis_force(params, state.x.i_upper, state.x.i_lower, actuator[0]),
        axis_force(params, state.y.i_upper, state.y.i_lower, actuator[1]),
    ]
}

/// Coil currents [upper x, lower x, upper y, lower y], A.
pub fn currents(state: &AmbState) -> [f64; 4] {
    state.currents()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn amb_flat_layout_round_trips() {
        let s = AmbState {
            x: AmbAxisState { integral: 1.0, filter: 2.0, i_upper: 3.0, i_lower: 4.0 },
            y: AmbAxisState { integral: 5.0, filter: 6.0, i_upper: 7.0, i_lower: 8.0 },
        };
        let mut v = [0.0; N_STATES + 2];
        s.write_to(&mut v[1..]);
        assert_eq!(&v[1..9], &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
        assert_eq!(AmbState::read_from(&v[1..]), s);
        assert_eq!(currents(&s), [3.0, 4.0, 7.0, 8.0]);
    }

    /// Saturation: a magnet's force follows (3.22) while the air-gap flux density
    /// B = μ0·N·i/(2g) is below B_sat, and is B_sat²·A·cos α/μ0 beyond.
    #[test]
    fn amb_force_saturates_with_the_iron() {
        let p = AmbParams::thesis_rig();
        let fsat = p.saturation_force();
        let (n, a) = (p.turns, p.pole_area);
        assert!((fsat - 1.6f64.powi(2) * a * p.pole_half_angle.cos() / MU0).abs() < 1e-9 * fsat);
        // the gap at which 4 A saturates: B = B_sat
        let g_sat = MU0 * n * 4.0 / (2.0 * 1.6);
        for g in [2.0 * g_sat, 1.01 * g_sat] {
            let f = axis_force(&p, 4.0, 0.0, p.gap - g);
            let exact = p.electromagnet_constant() * (4.0 / g).powi(2);
            assert!((f - exact).abs() < 1e-12 * exact, "below saturation at g = {g}");
        }
        for g in [0.99 * g_sat, 0.5 * g_sat, 1e-6] {
            assert!((axis_force(&p, 4.0, 0.0, p.gap - g) - fsat).abs() < 1e-9 * fsat, "saturated at g = {g}");
            assert!((axis_force(&p, 0.0, 4.0, -(p.gap - g)) + fsat).abs() < 1e-9 * fsat);
        }
        // at the bias and the centre the iron is far from saturation
        assert!(p.electromagnet_constant() * (p.bias_current / p.gap).powi(2) < 0.2 * fsat);
    }

    #[test]
    fn amb_gap_guard_is_continuous_and_finite() {
        // the guard itself, without the iron's saturation
        let p = AmbParams { saturation_flux_density: f64::INFINITY, ..AmbParams::thesis_rig() };
        let gmin = GAP_MIN_FRACTION * p.gap;
        // At the clamp the guarded and unguarded laws agree (continuity) ...
        let x = p.gap - gmin;
        let exact = p.electromagnet_constant() * (1.0 / gmin).powi(2);
        assert!((axis_force(&p, 1.0, 0.0, x) - exact).abs() <= 1e-12 * exact);
        // ... and beyond it the force is held there, finite.
        for x in [p.gap, 1.5 * p.gap, 1.0, f64::INFINITY] {
            let f = axis_force(&p, 1.0, 0.0, x);
            assert!(f.is_finite() && (f - exact).abs() <= 1e-12 * exact, "x = {x}: {f}");
            let f = axis_force(&p, 0.0, 1.0, -x);
            assert!(f.is_finite() && (f + exact).abs() <= 1e-12 * exact, "x = {x}: {f}");
        }
    }

    #[test]
    fn amb_thesis_rig_is_valid_and_bad_values_are_named() {
        assert!(AmbParams::thesis_rig().validate().is_empty());
        let p = AmbParams { gap: -1.0, coil_inductance: 0.0, bias_current: 5.0, ..AmbParams::thesis_rig() };
        let paths: Vec<_> = p.validate().into_iter().map(|e| e.path).collect();
        assert_eq!(paths, ["gap", "bias_current", "coil_inductance"]);
    }
}
