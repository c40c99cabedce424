//! AMB model (thesis §3.5, Figure 14, eq. 3.22): linearisation check of
//! docs/validation.md#closed-form-checks, force law, controller and amplifier dynamics, failures,
//! and a closed-loop levitation of the thesis-rig preset.

use bbsim_core::model::amb::{
    axis_derivatives, axis_force, control_current, currents, derivatives, force, reference_currents, AmbAxisState,
    AmbModel, AmbParams, AmbState, AmbSwitches, AxisSwitches, GAP_MIN_FRACTION, N_STATES,
};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The parameters of the AMB linearisation check of docs/validation.md#closed-form-checks.
fn design_check_params() -> AmbParams {
    AmbParams {
        gap: 1e-3,
        bias_current: 1.0,
        pole_area: 1e-4,
        turns: 200.0,
        pole_half_angle: 0.392,
        kp: 1.0,
        kd: 1.0,
        saturation_flux_density: f64::INFINITY,
        ..AmbParams::thesis_rig()
    }
}

/// One classical RK4 step of the AMB states with fixed inputs.
fn rk4_amb(
    p: &AmbParams,
    s: &AmbState,
    sw: AmbSwitches,
    sensor: [f64; 2],
    sensor_v: [f64; 2],
    act: [f64; 2],
    dt: f64,
) -> AmbState {
    let f = |y: &[f64; N_STATES]| {
        let mut d = AmbState::default();
        derivatives(p, &AmbState::from_array(y), sw, sensor, sensor_v, act, &mut d);
        d.to_array()
    };
    let y0 = s.to_array();
    let add = |y: &[f64; N_STATES], k: &[f64; N_STATES], h: f64| {
        let mut r = *y;
        for i in 0..N_STATES {
            r[i] += h * k[i];
        }
        r
    };
    let k1 = f(&y0);
    let k2 = f(&add(&y0, &k1, dt / 2.0));
    let k3 = f(&add(&y0, &k2, dt / 2.0));
    let k4 = f(&add(&y0, &k3, dt));
    let mut y = y0;
    for i in 0..N_STATES {
        y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    AmbState::from_array(&y)
}

// ---------------------------------------------------------------------------------------------
// Linearisation and force law

/// docs/validation.md#closed-form-checks: ki = 4.645269 N/A, ks = 4645.2686 N/m,
/// k_eff = −4640.6234 N/m. Tolerance 1e-6 relative as asked; the printed values are rounded to
/// 7–8 digits (≤ 1.1e-7 relative) and μ0 = 4π·1e-7 differs from CODATA by 5.5e-10.
#[test]
fn linearisation_matches_design_check() {
    let p = design_check_params();
    assert!(rel(p.current_stiffness(), 4.645269) < 1e-6, "ki = {}", p.current_stiffness());
    assert!(rel(p.position_stiffness(), 4645.2686) < 1e-6, "ks = {}", p.position_stiffness());
    assert!(rel(p.effective_stiffness(), -4640.6234) < 1e-6, "k_eff = {}", p.effective_stiffness());
    // Km·(i0/g0)² is the force of one magnet at the centre: ki = 4·F0/i0, ks = 4·F0/g0.
    let f0 = axis_force(&p, 1.0, 0.0, 0.0);
    assert!(rel(p.current_stiffness(), 4.0 * f0 / 1.0) < 1e-14);
    assert!(rel(p.position_stiffness(), 4.0 * f0 / 1e-3) < 1e-14);
}

/// (3.22) against its linearisation F ≈ ki·i_c + ks·x. The law is odd in (x, i_c), so the
/// second-order terms cancel and the residual is third order: with u = x/g0, v = i_c/i0,
/// F = F0·[4u + 4v + 8u³ + 12u²v + 4uv² + O(ε⁵)]. The residual must match the cubic term to
/// relative O(ε²) (bound 10·ε², the quintic coefficients are below 10), and halving ε must
/// divide it by 8 (± 1 %).
#[test]
fn force_law_linearisation_error_is_third_order() {
    let p = AmbParams::thesis_rig();
    let (g0, i0) = (p.gap, p.bias_current);
    let f0 = p.electromagnet_constant() * (i0 / g0).powi(2);
    let (ki, ks) = (p.current_stiffness(), p.position_stiffness());
    let mut last = None;
    for eps in [2e-2, 1e-2, 5e-3, 2.5e-3] {
        let (u, v) = (0.7 * eps, -0.4 * eps);
        let (x, ic) = (u * g0, v * i0);
        let f = axis_force(&p, i0 + ic, i0 - ic, x);
        let lin = ki * ic + ks * x;
        let resid = f - lin;
        let cubic = f0 * (8.0 * u.powi(3) + 12.0 * u * u * v + 4.0 * u * v * v);
        assert!((resid - cubic).abs() <= 10.0 * eps * eps * cubic.abs(), "eps {eps}: {resid} vs {cubic}");
        // the linear part itself is right to second order
        assert!((f - lin).abs() <= 10.0 * eps * eps * lin.abs());
        if let Some(prev) = last {
            let ratio: f64 = prev / resid;
            assert!((ratio - 8.0).abs() < 0.08, "eps {eps}: ratio {ratio}");
        }
        last = Some(resid);
    }
}

/// x → −x with the magnets swapped negates the force; mirroring the whole axis (sensor, state,
/// currents) mirrors the derivatives and negates the force. Exact: IEEE negation and
/// round-to-nearest are symmetric in sign, and the reference is zero.
#[test]
fn mirror_symmetry() {
    let p = AmbParams::thesis_rig();
    for &(iu, il, x) in &[(2.3, 1.1, 1.3e-4), (0.0, 3.9, -2.2e-4), (1.0, 1.0, 4.99e-4), (4.0, 0.5, 0.7e-3)] {
        assert_eq!(axis_force(&p, iu, il, x), -axis_force(&p, il, iu, -x));
    }
    let st = AmbAxisState { integral: 3.1e-6, filter: -2.0e-6, i_upper: 2.4, i_lower: 1.7 };
    let mirrored =
        AmbAxisState { integral: -st.integral, filter: -st.filter, i_upper: st.i_lower, i_lower: st.i_upper };
    for sw in [AxisSwitches::ALL_ON, AxisSwitches::ALL_OFF] {
        let (mut d, mut dm) = (AmbAxisState::default(), AmbAxisState::default());
        let f = axis_derivatives(&p, &st, sw, 4.0e-5, 0.0, 3.0e-5, &mut d);
        let fm = axis_derivatives(&p, &mirrored, sw, -4.0e-5, 0.0, -3.0e-5, &mut dm);
        assert_eq!(f, -fm);
        assert_eq!((d.integral, d.filter, d.i_upper, d.i_lower), (-dm.integral, -dm.filter, dm.i_lower, dm.i_upper));
    }
}

/// Zero error, all on: the levitated state is stationary and the force is zero, exactly (every
/// term is an exact zero). A held static force (gravity on half the thesis rotor) is stationary
/// too, to rounding (1e-12 of the bias-current rates).
#[test]
fn zero_error_is_stationary() {
    let p = AmbParams::thesis_rig();
    let s = AmbState::levitated(&p);
    assert_eq!(s.currents(), [2.0; 4]);
    let mut d = AmbState { x: AmbAxisState { integral: 9.0, ..Default::default() }, y: Default::default() };
    let f = derivatives(&p, &s, AmbSwitches::ALL_ON, [0.0; 2], [0.0; 2], [0.0; 2], &mut d);
    assert_eq!(f, [0.0, 0.0]);
    assert_eq!(d.to_array(), [0.0; N_STATES]);

    let w = 3.54 * 9.81;
    for act in [[0.0, 0.0], [1e-5, -2e-5]] {
        let s = AmbState::holding(&p, [0.0, w], act).expect("holdable");
        let f = derivatives(&p, &s, AmbSwitches::ALL_ON, [0.0; 2], [0.0; 2], act, &mut d);
        assert!(f[0].abs() < 1e-12 * w && (f[1] - w).abs() < 1e-12 * w, "{f:?}");
        let scale = p.amplifier_rate() * p.bias_current;
        for v in d.to_array() {
            assert!(v.abs() < 1e-12 * scale, "{:?}", d);
        }
    }
    // beyond the load capacity there is no steady state
    assert!(AmbState::holding(&p, [0.0, 2.0 * p.max_force()], [0.0; 2]).is_none());
}

// ---------------------------------------------------------------------------------------------
// Controller and amplifier dynamics

/// A position step s0 at t = 0 from the levitated state, rotor held there. By hand, with
/// e = −s0, a = 2π·bandwidth, b = 1/tf: ∫e = e·t, w = e·(1 − e^{−bt}), derivative
/// (e − w)/tf = e·b·e^{−bt}, i_c = kp·e + ki·e·t + kd·e·b·e^{−bt}, and the first-order amplifier
/// gives i_upper − i0 = kp·e·(1 − e^{−at}) + ki·e·(t − (1 − e^{−at})/a) +
/// kd·e·b·a/(a − b)·(e^{−bt} − e^{−at}), i_lower − i0 the negative. The step is small enough
/// that nothing clamps. RK4 with dt = tf/500 (a·dt = 2.5e-3): errors ~(a·dt)⁴ ≈ 4e-11 of the
/// signal, tolerance 1e-8 of the largest control current.
#[test]
fn pid_filter_and_amplifier_step_response_by_hand() {
    let p = AmbParams::thesis_rig();
    let s0 = 2.0e-6;
    let e = -s0;
    let (a, b) = (p.amplifier_rate(), 1.0 / p.derivative_time_constant);
    let ic_max = (p.kp + p.kd * b).abs() * s0;
    assert!(p.bias_current + ic_max < p.current_limit && p.bias_current - ic_max > 0.0, "no clamping");

    // derivatives at t = 0 by hand
    let s = AmbState::levitated(&p);
    let mut d = AmbState::default();
    derivatives(&p, &s, AmbSwitches::ALL_ON, [0.0, s0], [0.0; 2], [0.0, s0], &mut d);
    let ic0 = p.kp * e + p.kd * e * b;
    assert!(rel(d.y.integral, e) < 1e-15);
    assert!(rel(d.y.filter, e * b) < 1e-15);
    assert!(rel(d.y.i_upper, a * ic0) < 1e-14);
    assert!(rel(d.y.i_lower, -a * ic0) < 1e-14);
    assert_eq!(d.x.to_array_helper(), [0.0; 4]);

    let dt = p.derivative_time_constant / 500.0;
    let mut st = s;
    let mut t = 0.0;
    for k in 1..=3000 {
        st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [0.0, s0], [0.0; 2], [0.0, s0], dt);
        t += dt;
        if k % 500 == 0 {
            let w = e * (1.0 - (-b * t).exp());
            let di = p.kp * e * (1.0 - (-a * t).exp())
                + p.ki * e * (t - (1.0 - (-a * t).exp()) / a)
                + p.kd * e * b * a / (a - b) * ((-b * t).exp() - (-a * t).exp());
            assert!((st.y.integral - e * t).abs() < 1e-12 * (e * t).abs(), "t {t}");
            assert!((st.y.filter - w).abs() < 1e-10 * w.abs(), "t {t}");
            assert!((st.y.i_upper - (p.bias_current + di)).abs() < 1e-8 * ic_max, "t {t}: {} vs {}", st.y.i_upper, di);
            assert!((st.y.i_lower - (p.bias_current - di)).abs() < 1e-8 * ic_max, "t {t}");
            // the reported control current is the hand formula
            let ic = control_current(&p, &st.y, s0, 0.0, true);
            let ic_hand = p.kp * e + p.ki * st.y.integral + p.kd * (e - st.y.filter) * b;
            assert!((ic - ic_hand).abs() < 1e-14 * ic_max);
        }
    }
}

trait ToArrayHelper {
    fn to_array_helper(&self) -> [f64; 4];
}
impl ToArrayHelper for AmbAxisState {
    fn to_array_helper(&self) -> [f64; 4] {
        [self.integral, self.filter, self.i_upper, self.i_lower]
    }
}

/// Static stiffness with ki = 0: integrate to steady state (50 filter and 60 amplifier time
/// constants) with the rotor held at x; the force must be −k_eff·x = −(ki·kp − ks)·x. Relative
/// tolerance: the cubic terms of (3.22) are ~12·ε² of the linear ones with ε = x/g0 = 2e-3 (and
/// k_eff is 2.5× smaller than ki·kp), so 5e-4; the transients left are e^{−50}.
#[test]
fn static_stiffness_is_k_eff() {
    let p = AmbParams { ki: 0.0, ..AmbParams::thesis_rig() };
    let k_eff = p.effective_stiffness();
    assert!(k_eff > 0.0);
    for x in [1e-6, -1e-6] {
        let mut st = AmbState::levitated(&p);
        let dt = 1e-6;
        for _ in 0..5000 {
            st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [x, 0.0], [0.0; 2], [x, 0.0], dt);
        }
        let mut d = AmbState::default();
        let f = derivatives(&p, &st, AmbSwitches::ALL_ON, [x, 0.0], [0.0; 2], [x, 0.0], &mut d);
        assert!(rel(f[0], -k_eff * x) < 5e-4, "x {x}: F {} vs {}", f[0], -k_eff * x);
        assert!(f[1].abs() < 1e-9, "the y axis is untouched: {}", f[1]);
        assert!(d.x.i_upper.abs() < 1e-9 && d.x.filter.abs() < 1e-9, "steady: {d:?}");
    }
}

/// Amplifier: from zero current, zero error, the current rises as i0·(1 − e^{−t/τ}) with
/// τ = 1/(2π·bandwidth). RK4 with dt = τ/1000: error ~1e-13, tolerance 1e-10 of i0.
#[test]
fn amplifier_is_first_order() {
    let p = AmbParams::thesis_rig();
    let tau = 1.0 / p.amplifier_rate();
    let mut st = AmbState::levitated(&p);
    for ax in [&mut st.x, &mut st.y] {
        ax.i_upper = 0.0;
        ax.i_lower = 0.0;
    }
    let dt = tau / 1000.0;
    for k in 1..=3000 {
        st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [0.0; 2], [0.0; 2], [0.0; 2], dt);
        if k % 1000 == 0 {
            let t = k as f64 * dt;
            let want = p.bias_current * (1.0 - (-t / tau).exp());
            for i in currents(&st) {
                assert!((i - want).abs() < 1e-10 * p.bias_current, "t/tau {}: {i} vs {want}", t / tau);
            }
        }
    }
    // at t = τ the current is 1 − 1/e of the step
    let mut st = AmbState::levitated(&p);
    st.y.i_upper = 0.0;
    let n = 1000;
    for _ in 0..n {
        st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [0.0; 2], [0.0; 2], [0.0; 2], tau / n as f64);
    }
    assert!((st.y.i_upper / p.bias_current - (1.0 - (-1.0f64).exp())).abs() < 1e-10);
}

/// References are clamped to 0 … limit; a large error drives one coil to the limit and the other
/// to zero, and the integrated currents never leave [0, limit] (the first-order loop cannot
/// overshoot a constant reference; RK4 with a·dt = 0.13 is monotone to 1e-12).
#[test]
fn currents_are_clamped() {
    let p = AmbParams::thesis_rig();
    let lim = p.current_limit;
    assert_eq!(reference_currents(&p, 100.0, true), [lim, 0.0]);
    assert_eq!(reference_currents(&p, -100.0, true), [0.0, lim]);
    assert_eq!(reference_currents(&p, 0.5, true), [2.5, 1.5]);
    assert_eq!(reference_currents(&p, 0.5, false), [0.5, 0.0]);
    assert_eq!(reference_currents(&p, f64::INFINITY, true), [lim, 0.0]);

    for sign in [1.0, -1.0] {
        // rotor far on the −sign side: the +sign magnet must pull as hard as it can
        let x = -sign * 2.5e-4;
        let mut st = AmbState::levitated(&p);
        let mut d = AmbState::default();
        derivatives(&p, &st, AmbSwitches::ALL_ON, [x, x], [0.0; 2], [x, x], &mut d);
        let (up, lo) = if sign > 0.0 { (lim, 0.0) } else { (0.0, lim) };
        let a = p.amplifier_rate();
        assert!(rel(d.x.i_upper, a * (up - 2.0)) < 1e-14 && rel(d.x.i_lower, a * (lo - 2.0)) < 1e-14);
        for _ in 0..20_000 {
            st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [x, x], [0.0; 2], [x, x], 1e-5);
            for i in currents(&st) {
                assert!((-1e-12..=lim + 1e-12).contains(&i), "{i}");
            }
        }
        assert!((st.x.i_upper - up).abs() < 1e-9 && (st.x.i_lower - lo).abs() < 1e-9, "{st:?}");
    }
}

/// Anti-windup: a saturating error (rotor held off-centre, as in the BB) stops the integral at
/// |ki·∫e| = limit instead of letting it grow without bound; the opposite error integrates
/// again at once.
#[test]
fn integral_stops_at_the_current_limit() {
    let p = AmbParams::thesis_rig();
    let bound = p.current_limit / p.ki;
    let mut st = AmbState::levitated(&p);
    let x = -2.9e-4; // in the BB, below the centre
    for _ in 0..200_000 {
        st = rk4_amb(&p, &st, AmbSwitches::ALL_ON, [0.0, x], [0.0; 2], [0.0, x], 1e-5);
    }
    // one RK4 step may overshoot the bound by at most dt·|e|
    assert!(st.y.integral > 0.0 && st.y.integral <= bound + 1e-5 * x.abs() * 1.0001, "{}", st.y.integral);
    assert!(st.y.integral > bound * 0.999);
    let mut d = AmbState::default();
    derivatives(&p, &st, AmbSwitches::ALL_ON, [0.0, x], [0.0; 2], [0.0, x], &mut d);
    assert_eq!(d.y.integral, 0.0);
    derivatives(&p, &st, AmbSwitches::ALL_ON, [0.0, -x], [0.0; 2], [0.0, -x], &mut d);
    assert_eq!(d.y.integral, x);
}

/// Everything off (Table 8 mode 13): every current decays as i(0)·e^{−(R/L)·t}, the controller
/// states are held, and the force follows the decaying currents (∝ e^{−2(R/L)t} at a fixed
/// position). RK4 with dt = (L/R)/1000: error ~1e-14, tolerance 1e-10.
#[test]
fn everything_off_decays_through_the_coils() {
    let p = AmbParams::thesis_rig();
    let s0 = AmbState {
        x: AmbAxisState { integral: 1.0e-6, filter: 3.0e-7, i_upper: 2.5, i_lower: 1.5 },
        y: AmbAxisState { integral: -2.0e-6, filter: 0.0, i_upper: 3.1, i_lower: 0.9 },
    };
    let act = [1.0e-4, -2.0e-4];
    let f0 = force(&p, &s0, act);
    let tau = 1.0 / p.decay_rate();
    assert!(rel(tau, 0.02) < 1e-12, "L/R = 20 ms");
    let dt = tau / 1000.0;
    let mut st = s0;
    for k in 1..=3000 {
        st = rk4_amb(&p, &st, AmbSwitches::ALL_OFF, [1.0e-4, -2.0e-4], [0.0; 2], act, dt);
        if k % 250 == 0 {
            let t = k as f64 * dt;
            let g = (-t / tau).exp();
            for (i, i0) in currents(&st).into_iter().zip(currents(&s0)) {
                assert!((i - i0 * g).abs() < 1e-10 * i0, "t {t}: {i} vs {}", i0 * g);
                assert!(i >= 0.0);
            }
            assert_eq!((st.x.integral, st.x.filter, st.y.integral), (1.0e-6, 3.0e-7, -2.0e-6));
            let mut d = AmbState::default();
            let f = derivatives(&p, &st, AmbSwitches::ALL_OFF, [1.0e-4, -2.0e-4], [0.0; 2], act, &mut d);
            for j in 0..2 {
                assert!(rel(f[j], f0[j] * g * g) < 1e-9, "t {t}: {} vs {}", f[j], f0[j] * g * g);
            }
        }
    }
}

/// A single amplifier off (Table 8 modes 7/9): that coil decays, the other still follows its
/// reference, the controller keeps integrating.
#[test]
fn one_amplifier_off() {
    let p = AmbParams::thesis_rig();
    let st = AmbState::levitated(&p);
    let sw = AmbSwitches { upper_y_on: false, ..AmbSwitches::ALL_ON };
    let mut d = AmbState::default();
    derivatives(&p, &st, sw, [0.0, 1e-5], [0.0; 2], [0.0, 1e-5], &mut d);
    assert_eq!(d.y.i_upper, -p.decay_rate() * st.y.i_upper);
    assert!(d.y.i_lower > 0.0, "the lower magnet pulls the rotor down toward the centre");
    assert_eq!(d.y.integral, -1e-5);
    assert_eq!(d.x.to_array_helper(), [0.0; 4]);
    // controller off, amplifiers on: bias only (mode 12)
    let sw = AmbSwitches { controller_on: false, ..AmbSwitches::ALL_ON };
    derivatives(&p, &st, sw, [3e-5, 1e-5], [0.0; 2], [3e-5, 1e-5], &mut d);
    assert_eq!(d.to_array(), [0.0; N_STATES]);
}

/// No NaN or infinity for the rotor at, beyond or far past the gap, or a sensor beyond its
/// range, or infinite inputs: the gap is clamped at GAP_MIN_FRACTION·g0 and the reading at
/// ±range.
#[test]
fn finite_at_and_beyond_the_gap() {
    let p = AmbParams::thesis_rig();
    let g0 = p.gap;
    let xs = [0.0, 0.999 * g0, g0, -g0, 1.0001 * g0, 3.0 * g0, -10.0 * g0, 1.0, f64::INFINITY, f64::NEG_INFINITY];
    let states = [
        AmbState::levitated(&p),
        AmbState {
            x: AmbAxisState { integral: 1.0, filter: -1.0, i_upper: 4.0, i_lower: 0.0 },
            y: AmbAxisState { integral: -1.0, filter: 1.0, i_upper: 0.0, i_lower: 4.0 },
        },
    ];
    let fmax = p.electromagnet_constant() * (p.current_limit / (GAP_MIN_FRACTION * g0)).powi(2);
    for st in &states {
        for sw in [AmbSwitches::ALL_ON, AmbSwitches::ALL_OFF] {
            for &x in &xs {
                for &v in &[0.0, 1e3, f64::INFINITY] {
                    let mut d = AmbState::default();
                    let f = derivatives(&p, st, sw, [x, -x], [v, -v], [x, -x], &mut d);
                    assert!(f.iter().all(|f| f.is_finite() && f.abs() <= fmax * 1.000001), "x {x}: {f:?}");
                    assert!(d.to_array().iter().all(|v| v.is_finite()), "x {x}: {d:?}");
                }
            }
        }
    }
    // with an ideal derivative (tf = 0) an infinite sensor velocity outside the range is ignored
    let p0 = AmbParams { derivative_time_constant: 0.0, ..p };
    let mut d = AmbState::default();
    let f = derivatives(&p0, &states[0], AmbSwitches::ALL_ON, [2.0 * g0; 2], [f64::INFINITY; 2], [2.0 * g0; 2], &mut d);
    assert!(f.iter().chain(d.to_array().iter()).all(|v| v.is_finite()));
}

/// tf = 0: the derivative is −kd·(sensor velocity) exactly, and zero while the reading is
/// saturated; the filter state is held.
#[test]
fn ideal_derivative_uses_the_sensor_velocity() {
    let p = AmbParams { derivative_time_constant: 0.0, ..AmbParams::thesis_rig() };
    let st = AmbState::levitated(&p);
    let mut d = AmbState::default();
    let (x, v) = (1e-5, 2e-3);
    derivatives(&p, &st, AmbSwitches::ALL_ON, [x, 0.0], [v, 0.0], [x, 0.0], &mut d);
    let ic = -p.kp * x - p.kd * v;
    assert!(rel(d.x.i_upper, p.amplifier_rate() * ic) < 1e-14);
    assert_eq!(d.x.filter, 0.0);
    // a short-range sensor, read beyond its range: the reading is +range, its rate zero
    let p = AmbParams { sensor_range: 1e-5, ..p };
    derivatives(&p, &st, AmbSwitches::ALL_ON, [3e-5, 0.0], [v, 0.0], [3e-5, 0.0], &mut d);
    let ic = -p.kp * p.sensor_range;
    assert!(rel(d.x.i_upper, p.amplifier_rate() * ic) < 1e-14);
}

// ---------------------------------------------------------------------------------------------
// Linear model and the enum

/// Linear model: F = −k·x − c·ẋ at the actuator, no states; an axis with its controller or an
/// amplifier off gives no force.
#[test]
fn linear_model() {
    let m = AmbModel::Linear { stiffness: 4e5, damping: 300.0 };
    assert_eq!(m.n_states(), 0);
    let mut d: [f64; 0] = [];
    let f = m.derivatives(&[], AmbSwitches::ALL_ON, [9.0; 2], [9.0; 2], [1e-5, -2e-5], [1e-3, 2e-3], &mut d);
    assert_eq!(f, [-4e5 * 1e-5 - 300.0 * 1e-3, 4e5 * 2e-5 - 300.0 * 2e-3]);
    let f = m.derivatives(&[], AmbSwitches::ALL_OFF, [0.0; 2], [0.0; 2], [1e-5, -2e-5], [1e-3, 2e-3], &mut d);
    assert_eq!(f, [0.0, 0.0]);
    let sw = AmbSwitches { lower_x_on: false, ..AmbSwitches::ALL_ON };
    let f = m.derivatives(&[], sw, [0.0; 2], [0.0; 2], [1e-5, -2e-5], [1e-3, 2e-3], &mut d);
    assert_eq!(f[0], 0.0);
    assert!(f[1] != 0.0);
}

/// The enum's slice interface is the struct interface.
#[test]
fn controller_model_through_slices() {
    let p = AmbParams::thesis_rig();
    let m = AmbModel::Controller(p);
    assert_eq!(m.n_states(), N_STATES);
    assert_eq!(AmbModel::default(), m);
    let mut y = [0.0; 3 + N_STATES];
    m.write_levitated_state(&mut y[3..]);
    assert_eq!(AmbState::read_from(&y[3..]), AmbState::levitated(&p));
    y[3] = 1e-7;
    y[6] = 1.7;
    let mut dy = [0.0; N_STATES];
    let (sensor, sv, act) = ([1e-5, -3e-5], [1e-3, 0.0], [2e-5, -2e-5]);
    let f = m.derivatives(&y[3..], AmbSwitches::ALL_ON, sensor, sv, act, [0.0; 2], &mut dy);
    let mut d = AmbState::default();
    let f2 = derivatives(&p, &AmbState::read_from(&y[3..]), AmbSwitches::ALL_ON, sensor, sv, act, &mut d);
    assert_eq!(f, f2);
    assert_eq!(dy, d.to_array());
}

// ---------------------------------------------------------------------------------------------
// The thesis-rig preset

const HALF_ROTOR: f64 = 3.54; // kg, half of the 7.08 kg thesis-rig rotor
const G: f64 = 9.81;

/// Point mass on one AMB, collocated sensor; state [x, y, vx, vy, AMB states]; RK4 with dt.
/// Returns (final state, max |y|, max current, min current).
fn levitate(p: &AmbParams, x0: [f64; 2], t_end: f64, dt: f64) -> ([f64; 4 + N_STATES], f64, f64, f64) {
    let rhs = |y: &[f64; 4 + N_STATES]| {
        let mut dy = [0.0; 4 + N_STATES];
        let s = AmbState::read_from(&y[4..]);
        let mut d = AmbState::default();
        let f = derivatives(p, &s, AmbSwitches::ALL_ON, [y[0], y[1]], [y[2], y[3]], [y[0], y[1]], &mut d);
        dy[0] = y[2];
        dy[1] = y[3];
        dy[2] = f[0] / HALF_ROTOR;
        dy[3] = f[1] / HALF_ROTOR - G;
        d.write_to(&mut dy[4..]);
        dy
    };
    let mut y = [0.0; 4 + N_STATES];
    y[0] = x0[0];
    y[1] = x0[1];
    AmbState::levitated(p).write_to(&mut y[4..]);
    // the derivative filter has already seen the initial offset (no derivative kick)
    y[4 + 1] = -x0[0];
    y[4 + 4 + 1] = -x0[1];
    let n = (t_end / dt).round() as usize;
    let (mut ymax, mut imax, mut imin) = (0.0f64, 0.0f64, f64::INFINITY);
    for _ in 0..n {
        let k1 = rhs(&y);
        let mut t = y;
        for i in 0..y.len() {
            t[i] = y[i] + 0.5 * dt * k1[i];
        }
        let k2 = rhs(&t);
        for i in 0..y.len() {
            t[i] = y[i] + 0.5 * dt * k2[i];
        }
        let k3 = rhs(&t);
        for i in 0..y.len() {
            t[i] = y[i] + dt * k3[i];
        }
        let k4 = rhs(&t);
        for i in 0..y.len() {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        ymax = ymax.max(y[1].abs());
        for i in AmbState::read_from(&y[4..]).currents() {
            imax = imax.max(i);
            imin = imin.min(i);
        }
    }
    (y, ymax, imax, imin)
}

/// Half the thesis rotor (3.54 kg) on one AMB of the preset, gravity −9.81 m/s² along y, from
/// the centre with the AMB at bias (no integral yet): it sags (29 µm with the calibrated gains,
/// kp 19 498 A/m, kd 2.552 A·s/m; 50–200 µm with the \[assumed\] 6 700 A/m, 4 A·s/m before
/// them), the integral pulls it back, and after 2.5 s (8 integral time constants of 310 ms, the
/// real pole ≈ −ki_f·ki/k_eff = −3.23 s⁻¹; 0.5 s with the 53 ms of the gains before) it is
/// within 1 µm of the reference (it is at 0.005 µm), at rest, carrying its weight; it never comes near the 268 µm
/// BB clearance and the currents stay inside 0 … limit without saturating. The x axis starts
/// 50 µm off and returns. RK4 with dt = 10 µs (the fastest pole, −1.3e4 s⁻¹, gives
/// λ·dt = 0.13); halving dt changes the final position by less than 1e-3 µm.
#[test]
fn thesis_rig_preset_levitates_half_the_rotor() {
    let p = AmbParams::thesis_rig();
    let (y, ymax, imax, imin) = levitate(&p, [50e-6, 0.0], 2.5, 1e-5);
    assert!(y[0].abs() < 1e-6, "x settles: {} um", y[0] * 1e6);
    assert!(y[1].abs() < 1e-6, "y settles: {} um", y[1] * 1e6);
    assert!(y[2].abs() < 1e-4 && y[3].abs() < 1e-4, "at rest: {} {}", y[2], y[3]);
    assert!(ymax > 25e-6 && ymax < 40e-6, "sag {} um", ymax * 1e6);
    assert!(imin > 0.0 && imax < p.current_limit, "currents {imin} .. {imax}");
    let st = AmbState::read_from(&y[4..]);
    let f = force(&p, &st, [y[0], y[1]]);
    assert!(rel(f[1], HALF_ROTOR * G) < 1e-3, "carries the weight: {} N", f[1]);
    // the integral holds the weight: ki·kp·… = i_c = W/ki_f
    let ic = p.ki * st.y.integral;
    assert!(rel(ic, HALF_ROTOR * G / p.current_stiffness()) < 1e-2, "i_c {ic}");

    eprintln!(
        "levitation: max sag {:.1} um, after 2.5 s x = {:.2e} um, y = {:.2e} um, currents {imin:.3} .. {imax:.3} A",
        ymax * 1e6,
        y[0] * 1e6,
        y[1] * 1e6
    );
    let (y2, ..) = levitate(&p, [50e-6, 0.0], 2.5, 0.5e-5);
    assert!((y2[1] - y[1]).abs() < 1e-9 && (y2[0] - y[0]).abs() < 1e-9, "step convergence");
}

/// The preset's linearised dynamic stiffness at its rigid-body frequency on half the rotor is what
/// the calibrated gains (kp 19 498 A/m, kd 2.552 A·s/m: examples/calibration/thesis_ch4.toml)
/// give: k = 2.33e6 N/m at 129.3 Hz, damping ratio 0.023, k_eff = 2.30e6 N/m (the \[assumed\]
/// gains before them, 6 700 A/m and 4 A·s/m, gave 4.12e5 N/m at 54.4 Hz, ratio 0.19, k_eff
/// 4.0e5 N/m, in the brief's range 2e5–1e6 N/m, 0.1–0.3), and a free decay of the simulated
/// loop (x axis, 1 µm, nonlinearity ~1e-5) has the frequency and damping the linearisation
/// predicts: period within 1 %, decrement-damping within 10 % (the integral pole adds a slow
/// drift that the peak-to-peak decrement does not fully remove).
#[test]
fn thesis_rig_preset_stiffness_and_damping() {
    let p = AmbParams::thesis_rig();
    // fixed point ω = √(k(ω)/m)
    let mut w = (p.effective_stiffness() / HALF_ROTOR).sqrt();
    for _ in 0..50 {
        w = (p.dynamic_stiffness(w)[0] / HALF_ROTOR).sqrt();
    }
    let [k, c] = p.dynamic_stiffness(w);
    let zeta = c / (2.0 * (k * HALF_ROTOR).sqrt());
    assert!((2.28e6..2.39e6).contains(&k), "k = {k}");
    assert!((0.021..0.025).contains(&zeta), "zeta = {zeta}");
    assert!((2.28e6..2.33e6).contains(&p.effective_stiffness()), "k_eff = {}", p.effective_stiffness());

    // free decay: collect the x-peaks of a 1 µm release
    let dt = 1e-5;
    let rhs = |y: &[f64; 2 + N_STATES]| {
        let mut dy = [0.0; 2 + N_STATES];
        let s = AmbState::read_from(&y[2..]);
        let mut d = AmbState::default();
        let f = derivatives(&p, &s, AmbSwitches::ALL_ON, [y[0], 0.0], [y[1], 0.0], [y[0], 0.0], &mut d);
        dy[0] = y[1];
        dy[1] = f[0] / HALF_ROTOR;
        d.write_to(&mut dy[2..]);
        dy
    };
    let mut y = [0.0; 2 + N_STATES];
    y[0] = 1e-6;
    AmbState::levitated(&p).write_to(&mut y[2..]);
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let (mut prev_v, mut t) = (0.0f64, 0.0);
    for _ in 0..12_000 {
        let k1 = rhs(&y);
        let a: [f64; 2 + N_STATES] = std::array::from_fn(|i| y[i] + 0.5 * dt * k1[i]);
        let k2 = rhs(&a);
        let b: [f64; 2 + N_STATES] = std::array::from_fn(|i| y[i] + 0.5 * dt * k2[i]);
        let k3 = rhs(&b);
        let e: [f64; 2 + N_STATES] = std::array::from_fn(|i| y[i] + dt * k3[i]);
        let k4 = rhs(&e);
        for i in 0..y.len() {
            y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
        t += dt;
        if prev_v != 0.0 && prev_v.signum() != y[1].signum() {
            peaks.push((t, y[0]));
        }
        prev_v = y[1];
    }
    assert!(peaks.len() >= 6, "oscillates: {peaks:?}");
    // use peak-to-peak (max minus following min) amplitudes to cancel the slow integral drift
    let period = 2.0 * (peaks[5].0 - peaks[1].0) / 4.0;
    let w_sim = 2.0 * std::f64::consts::PI / period;
    let a1 = peaks[1].1 - peaks[2].1;
    let a3 = peaks[3].1 - peaks[4].1;
    let delta = (a1 / a3).abs().ln(); // per period
    let zeta_sim = delta / (4.0 * std::f64::consts::PI * std::f64::consts::PI + delta * delta).sqrt();
    let (sr, si) = closed_loop_pole(&p, HALF_ROTOR, -zeta * w, w);
    let (wd, zeta_pole) = (si, -sr / (sr * sr + si * si).sqrt());
    assert!(rel(w_sim, wd) < 2e-3, "w_sim {w_sim} vs {wd}");
    assert!(rel(zeta_sim, zeta_pole) < 0.05, "zeta_sim {zeta_sim} vs {zeta_pole}");
    // the real-frequency equivalent (k, c) is a fair estimate of the pole
    assert!(rel(zeta, zeta_pole) < 0.1 && rel(w * (1.0 - zeta * zeta).sqrt(), wd) < 0.02);
    eprintln!(
        "thesis rig AMB on 3.54 kg: k({:.2} Hz) = {k:.4e} N/m, c = {c:.1} N*s/m, zeta = {zeta:.3}; \
         pole {sr:.2} {si:+.2}j ({:.2} Hz damped, zeta {zeta_pole:.3}); simulated {:.2} Hz, zeta {zeta_sim:.3}",
        w / (2.0 * std::f64::consts::PI),
        wd / (2.0 * std::f64::consts::PI),
        w_sim / (2.0 * std::f64::consts::PI)
    );
}

/// The complex pole near (re0, im0) of m·s² + K(s) = 0, K(s) = ki·(kp + ki/s + kd·s/(tf·s + 1))
/// /(1 + s/a) − ks (collocated, linearised), by Newton's method with a numerical derivative.
fn closed_loop_pole(p: &AmbParams, m: f64, re0: f64, im0: f64) -> (f64, f64) {
    type C = (f64, f64);
    let mul = |a: C, b: C| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let div = |a: C, b: C| {
        let n = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / n, (a.1 * b.0 - a.0 * b.1) / n)
    };
    let f = |s: C| {
        let tf = p.derivative_time_constant;
        let d = div(mul((p.kd, 0.0), s), (1.0 + tf * s.0, tf * s.1));
        let i = div((p.ki, 0.0), s);
        let c = (p.kp + d.0 + i.0, d.1 + i.1);
        let g = div((1.0, 0.0), (1.0 + s.0 / p.amplifier_rate(), s.1 / p.amplifier_rate()));
        let k = mul(c, g);
        let ms2 = mul((m, 0.0), mul(s, s));
        (ms2.0 + p.current_stiffness() * k.0 - p.position_stiffness(), ms2.1 + p.current_stiffness() * k.1)
    };
    let mut s = (re0, im0);
    for _ in 0..50 {
        let h = 1e-6 * (s.0.abs() + s.1.abs());
        let fs = f(s);
        let fh = f((s.0 + h, s.1));
        let df = ((fh.0 - fs.0) / h, (fh.1 - fs.1) / h);
        let step = div(fs, df);
        s = (s.0 - step.0, s.1 - step.1);
    }
    s
}
