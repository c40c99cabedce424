//! The backup-bearing contact law, friction regularisation and drag torques: property tests
//! and the closed forms of docs/validation.md#closed-form-checks that involve only these pieces
//! (small RK4 integrations).
//!
//! Every tolerance is stated with the reason for it next to the assertion.

use bbsim_core::contact::{
    contact_forces, contact_forces_with_runout, contact_jacobian, hunt_crossley_lambda, smooth_sign, smooth_sign_slope,
    ContactParams, NormalLaw, Separation,
};
use bbsim_core::model::amb::{AmbModel, AmbParams};
use bbsim_core::model::backup_bearing::BackupBearing;
use bbsim_core::model::drag::{RaceDrag, RotorDrag, Windage, THESIS_RACE_DRAG_P, THESIS_WINDAGE_P};
use std::f64::consts::PI;

/// Deterministic xorshift64* generator (no dependency): uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

fn dot(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

/// A random state: position anywhere up to 1.5 c from the centre (half the samples in
/// contact), velocity up to 2 m/s, spin and race speed up to ±1 000 rad/s.
fn random_state(r: &mut Rng, c: f64) -> ([f64; 2], [f64; 2], f64, f64) {
    let rad = 1.5 * c * r.next().sqrt();
    let th = r.range(0.0, 2.0 * PI);
    let e = [rad * th.cos(), rad * th.sin()];
    let v = [r.range(-2.0, 2.0), r.range(-2.0, 2.0)];
    (e, v, r.range(-1000.0, 1000.0), r.range(-1000.0, 1000.0))
}

// ---------------------------------------------------------------------------------------------
// Properties of the contact law
// ---------------------------------------------------------------------------------------------

/// The analytic derivatives used by the implicit integrator against central differences of
/// the law, in 4 000 random states (sliding and in the smooth zone of the friction, both laws,
/// with and without the whirl term), in contact and out. Tolerance: 1e-6 of the largest
/// entry of each output's row plus the differences' own truncation error, which is below that
/// except within one difference step of a kink (the start of contact, the edge of the smooth
/// zone, the clamp at zero force): such samples are skipped.
#[test]
#[allow(clippy::needless_range_loop)]
fn contact_jacobian_matches_central_differences() {
    let mut r = Rng(0x1234_5678_9abc_def1);
    let laws = [
        ContactParams { stiffness: 1e8, damping: 2000.0, slip_regularisation: 0.01, ..Default::default() },
        ContactParams { whirl_slip: false, slip_regularisation: 0.5, ..Default::default() },
        ContactParams {
            stiffness: 3e10,
            normal_law: NormalLaw::HuntCrossley { exponent: 1.5, lambda: hunt_crossley_lambda(3e10, 0.7, 0.5) },
            slip_regularisation: 0.05,
            ..Default::default()
        },
    ];
    let mut checked = 0;
    for p in &laws {
        for _ in 0..1000 {
            let (e, mut v, spin, mut race) = random_state(&mut r, p.clearance);
            v = [v[0] * 0.01, v[1] * 0.01];
            if r.next() < 0.5 {
                // near rolling: slip inside the smooth zone
                race = (spin * p.journal_radius + r.range(-0.8, 0.8) * p.slip_regularisation) / p.race_radius;
            }
            let x0 = [e[0], e[1], v[0], v[1], spin, race];
            let eval = |x: &[f64; 6]| {
                let c = contact_forces(p, [x[0], x[1]], [x[2], x[3]], x[4], x[5]);
                [c.force_on_rotor[0], c.force_on_rotor[1], c.torque_on_rotor, c.torque_on_race, c.normal_force]
            };
            let dx = [1e-9 * p.clearance, 1e-9 * p.clearance, 1e-7, 1e-7, 1e-5, 1e-5];
            // skip samples within a few steps of a kink
            let c0 = contact_forces(p, e, v, spin, race);
            let near_kink = (c0.penetration.abs() < 1e3 * dx[0])
                || ((c0.slip_velocity.abs() - p.slip_regularisation).abs() < 1e-4)
                || (c0.in_contact && c0.normal_force < 1e-3 * p.stiffness * p.clearance.powf(1.0));
            if near_kink {
                continue;
            }
            let (_, j) = contact_jacobian(p, e, v, spin, race);
            let analytic = [j.force[0], j.force[1], j.torque_on_rotor, j.torque_on_race, j.normal_force];
            for out in 0..5 {
                let mut fd = [0.0; 6];
                for c in 0..6 {
                    let (mut xp, mut xm) = (x0, x0);
                    xp[c] += dx[c];
                    xm[c] -= dx[c];
                    fd[c] = (eval(&xp)[out] - eval(&xm)[out]) / (2.0 * dx[c]);
                }
                // scale each column by its step so the entries are comparable
                let scale = (0..6).map(|c| (fd[c] * dx[c]).abs()).fold(0.0, f64::max);
                for c in 0..6 {
                    let err = ((analytic[out][c] - fd[c]) * dx[c]).abs();
                    assert!(
                        err <= 1e-6 * scale + 1e-18,
                        "output {out}, input {c}: analytic {:e}, differences {:e} at e = {e:?}, ė = {v:?}, Ω = {spin}, ω = {race}",
                        analytic[out][c],
                        fd[c]
                    );
                }
            }
            checked += 1;
        }
    }
    assert!(checked > 2000, "only {checked} samples away from kinks");
}

#[test]
fn smooth_sign_slope_is_the_derivative() {
    for &v in &[-0.02, -0.009, -0.003, 0.0, 0.002, 0.0099, 0.05] {
        let h = 1e-9;
        let fd = (smooth_sign(v + h, 0.01) - smooth_sign(v - h, 0.01)) / (2.0 * h);
        assert!((smooth_sign_slope(v, 0.01) - fd).abs() < 1e-5 * 187.5, "v = {v}");
    }
    assert_eq!(smooth_sign_slope(0.0, 0.01), 187.5); // 15/(8·v_reg)
    assert_eq!(smooth_sign_slope(0.3, 0.0), 0.0);
}

#[test]
fn never_tensile_and_zero_out_of_contact() {
    let p = ContactParams::default();
    let hc = ContactParams {
        normal_law: NormalLaw::HuntCrossley { exponent: 1.5, lambda: hunt_crossley_lambda(1e10, 0.7, 0.5) },
        stiffness: 1e10,
        ..p
    };
    let mut r = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut contacts, mut pulling_law) = (0, 0);
    for _ in 0..200_000 {
        let (e, v, w, wr) = random_state(&mut r, p.clearance);
        for q in [&p, &hc] {
            let f = contact_forces(q, e, v, w, wr);
            // exact: the clamp is max(0, ·) and out of contact the force is the literal 0.0
            assert!(f.normal_force >= 0.0, "tensile force {f:?}");
            assert!(f.force_on_rotor.iter().chain([f.torque_on_rotor, f.torque_on_race].iter()).all(|x| x.is_finite()));
            // the radial component of the force on the rotor never points outward (never pulls)
            assert!(dot(f.force_on_rotor, f.normal) <= 1e-12 * f.normal_force.max(1.0));
            if f.penetration <= 0.0 {
                assert!(!f.in_contact);
                assert_eq!(f.normal_force, 0.0);
                assert_eq!(f.force_on_rotor, [0.0, 0.0]);
                assert_eq!((f.torque_on_rotor, f.torque_on_race), (0.0, 0.0));
            } else {
                contacts += 1;
                if q.stiffness * f.penetration + q.damping * f.penetration_rate < 0.0
                    && q.normal_law == NormalLaw::Linear
                {
                    pulling_law += 1;
                    assert_eq!(f.normal_force, 0.0);
                }
            }
        }
    }
    // the sweep must actually have exercised contact and the clamp
    assert!(contacts > 100_000 && pulling_law > 1_000, "{contacts} {pulling_law}");
}

#[test]
fn linear_law_in_contact() {
    let p = ContactParams::default();
    let mut r = Rng(42);
    let mut n = 0;
    for _ in 0..100_000 {
        let (e, v, w, wr) = random_state(&mut r, p.clearance);
        let f = contact_forces(&p, e, v, w, wr);
        // independent reference: hypot for s, radial velocity (e·ė)/s
        let s = e[0].hypot(e[1]);
        let delta = s - p.clearance;
        let delta_dot = dot(e, v) / s;
        let law = p.stiffness * delta + p.damping * delta_dot;
        if delta > 0.0 && law > 0.0 {
            n += 1;
            // rounding only: δ = s − c loses digits when δ ≪ c (ulp(c) ≈ 5e-20 m), so allow
            // K·1e-18 m absolute plus 1e-12 relative
            let tol = 1e-12 * (p.stiffness * delta.abs() + p.damping * delta_dot.abs()) + p.stiffness * 1e-18;
            assert!((f.normal_force - law).abs() <= tol, "{} vs {law}", f.normal_force);
            assert!(f.in_contact);
        }
    }
    assert!(n > 10_000);
}

#[test]
fn hunt_crossley_law() {
    let (k, n_exp) = (5e9, 1.5);
    let lambda = hunt_crossley_lambda(k, 0.8, 1.0);
    assert!((lambda - 1.5 * k * 0.2).abs() < 1e-6 * lambda);
    let p = ContactParams {
        stiffness: k,
        normal_law: NormalLaw::HuntCrossley { exponent: n_exp, lambda },
        ..Default::default()
    };
    let delta = 20e-6;
    for vr in [-2.0, -0.5, 0.0, 0.3, 1.0] {
        let f = contact_forces(&p, [0.0, -(p.clearance + delta)], [0.0, -vr], 0.0, 0.0);
        let expect = (k * delta.powf(n_exp) + lambda * delta.powf(n_exp) * vr).max(0.0);
        // rounding of δ (ulp(c)/δ ≈ 3e-15) raised to 1.5: 1e-12 relative is ample
        assert!(
            (f.normal_force - expect).abs() <= 1e-12 * k * delta.powf(n_exp),
            "{vr}: {} vs {expect}",
            f.normal_force
        );
    }
}

#[test]
fn friction_opposes_slip_all_quadrants_and_spin_directions() {
    let mut r = Rng(7);
    let on = ContactParams::default();
    let off = ContactParams { whirl_slip: false, ..on };
    let mut sliding = 0;
    for _ in 0..100_000 {
        let (mut e, v, _, _) = random_state(&mut r, on.clearance);
        // every quadrant: force the position out to contact in a random direction
        let s = e[0].hypot(e[1]).max(1e-9);
        let depth = on.clearance + r.range(0.0, 30e-6);
        e = [e[0] / s * depth, e[1] / s * depth];
        for spin in [-800.0, -3.0, 0.0, 3.0, 800.0] {
            let race = r.range(-900.0, 900.0);
            for p in [&on, &off] {
                let f = contact_forces(p, e, v, spin, race);
                // friction power F_t·v_s ≤ 0: exact in sign (F_t = −μ Fn S(v_s), S odd, Fn ≥ 0)
                assert!(f.friction_force * f.slip_velocity <= 0.0);
                // power balance: rotor translation + rotor spin + race = F_t·v_s (with the whirl
                // term on, friction only dissipates); rounding 1e-12 of the largest term
                if p.whirl_slip {
                    let t = [-f.normal[1], f.normal[0]];
                    let p_fric = f.friction_force * dot(t, v) + f.torque_on_rotor * spin + f.torque_on_race * race;
                    let scale = f.friction_force.abs() * (v[0].abs() + v[1].abs() + 1000.0 * on.race_radius);
                    assert!((p_fric - f.friction_force * f.slip_velocity).abs() <= 1e-12 * scale + 1e-300);
                } else {
                    // without the whirl term the slip is the surface-speed difference (3.14),
                    // and the rotor torque opposes Ω·R − ω·R_race
                    let surf = spin * p.journal_radius - race * p.race_radius;
                    assert_eq!(f.slip_velocity, surf);
                    assert!(f.torque_on_rotor * surf <= 0.0);
                    assert!(f.torque_on_race * surf >= 0.0);
                }
                if f.slip_velocity.abs() >= p.slip_regularisation && f.normal_force > 0.0 {
                    sliding += 1;
                    // sliding: the torque on the race drives it towards the rotor surface speed
                    assert!(f.torque_on_race * f.slip_velocity > 0.0);
                    assert!(f.torque_on_rotor * f.slip_velocity < 0.0);
                }
            }
        }
    }
    assert!(sliding > 100_000);
}

#[test]
fn force_has_only_normal_and_tangential_parts() {
    let p = ContactParams::default();
    let mut r = Rng(99);
    for _ in 0..50_000 {
        let (e, v, w, wr) = random_state(&mut r, p.clearance);
        let f = contact_forces(&p, e, v, w, wr);
        if !f.in_contact {
            continue;
        }
        let n = f.normal;
        let t = [-n[1], n[0]];
        // orthonormal frame (rounding of e/s: 1e-15)
        assert!((dot(n, n) - 1.0).abs() < 1e-15 && dot(n, t).abs() < 1e-16);
        // the radial part is exactly −Fn, the tangential part exactly F_t, nothing else;
        // rounding 1e-12 of |F|
        let mag = f.normal_force + f.friction_force.abs();
        assert!((dot(f.force_on_rotor, n) + f.normal_force).abs() <= 1e-12 * mag);
        assert!((dot(f.force_on_rotor, t) - f.friction_force).abs() <= 1e-12 * mag);
        // |F_t| ≤ μ Fn always (regularised Coulomb)
        assert!(f.friction_force.abs() <= p.friction * f.normal_force * (1.0 + 1e-15));
        // the torques are the friction force times the radii (3.12, 3.16)
        assert_eq!(f.torque_on_rotor, f.friction_force * p.journal_radius);
        assert_eq!(f.torque_on_race, -f.friction_force * p.race_radius);
        // the whirl term: v_s = ė·t + ΩR − ωR_race
        let vs = dot(v, t) + w * p.journal_radius - wr * p.race_radius;
        assert!((f.slip_velocity - vs).abs() <= 1e-12 * (v[0].abs() + v[1].abs() + 25.0));
    }
}

#[test]
fn cross_coupling_follows_from_vector_form() {
    // rotor at the bottom, spinning counter-clockwise on a standing race: n = (0, −1),
    // t = (1, 0), v_s = ΩR > 0, so friction pushes the rotor to −x (it climbs the left wall)
    let p = ContactParams::default();
    let f = contact_forces(&p, [0.0, -(p.clearance + 10e-6)], [0.0, 0.0], 100.0, 0.0);
    let fnorm = p.stiffness * 10e-6;
    // rounding of δ = s − c (ulp(c)/δ ≈ 5e-15)
    assert!((f.normal_force - fnorm).abs() < 1e-9 * fnorm);
    assert!((f.force_on_rotor[1] - fnorm).abs() < 1e-9 * fnorm);
    assert!((f.force_on_rotor[0] + p.friction * fnorm).abs() < 1e-9 * fnorm);
    assert!(f.torque_on_rotor < 0.0 && f.torque_on_race > 0.0);
}

#[test]
fn regularisation_regimes() {
    let p = ContactParams::default();
    let v_reg = p.slip_regularisation;
    let e = [0.0, -(p.clearance + 5e-6)];
    let fnorm = contact_forces(&p, e, [0.0, 0.0], 0.0, 0.0).normal_force;
    let mu_fn = p.friction * fnorm;
    // slip set through the race speed: v_s = −ω_race·R_race (ė = 0, Ω = 0)
    let ft = |vs: f64| contact_forces(&p, e, [0.0, 0.0], 0.0, -vs / p.race_radius).friction_force;

    // sliding, |v_s| ≥ v_reg: exactly Coulomb. The brief asks 1e-6 for |v_s| ≫ v_reg; this
    // regularisation saturates exactly at v_reg, so 1e-12 (rounding of v_s/R·R) is asserted.
    for vs in [1.0 * v_reg, 1.0001 * v_reg, 3.0 * v_reg, 10.0 * v_reg, 1e3 * v_reg, 8.0] {
        for sgn in [1.0, -1.0] {
            let f = ft(sgn * vs);
            assert!((f.abs() - mu_fn).abs() <= 1e-12 * mu_fn, "{vs}: {f} vs {mu_fn}");
            assert!(f * sgn < 0.0);
        }
    }
    // near zero slip: below μFn, odd, passes through zero, slope −(15/8) μFn / v_reg
    assert_eq!(ft(0.0), 0.0);
    for vs in [0.01, 0.1, 0.5, 0.9, 0.999].map(|x| x * v_reg) {
        assert!(ft(vs).abs() < mu_fn);
        assert!((ft(vs) + ft(-vs)).abs() <= 1e-15 * mu_fn);
    }
    let h = 1e-6 * v_reg;
    let slope = (ft(h) - ft(-h)) / (2.0 * h);
    // central difference of a quintic: error (h/v_reg)² ≈ 1e-12 relative; 1e-6 covers rounding
    assert!((slope + 1.875 * mu_fn / v_reg).abs() < 1e-6 * 1.875 * mu_fn / v_reg, "{slope}");
    // smooth, no chatter: over ±2 v_reg, monotone and Lipschitz with the slope at zero
    let n = 10_001;
    let mut prev = ft(-2.0 * v_reg);
    for i in 1..n {
        let vs = -2.0 * v_reg + 4.0 * v_reg * i as f64 / (n - 1) as f64;
        let f = ft(vs);
        let dv = 4.0 * v_reg / (n - 1) as f64;
        assert!(f <= prev + 1e-15 * mu_fn, "not monotone at {vs}");
        assert!((f - prev).abs() <= 1.875 * mu_fn / v_reg * dv * (1.0 + 1e-6) + 1e-15 * mu_fn);
        prev = f;
    }
    // the bare function: odd, bounded, C¹ at the saturation point, v_reg = 0 is the sign
    assert_eq!(smooth_sign(0.3, 0.0), 1.0);
    assert_eq!(smooth_sign(-1e-200, 0.0), -1.0);
    assert_eq!(smooth_sign(0.0, 0.0), 0.0);
    assert_eq!(smooth_sign(1.0, 1.0), 1.0);
    let d = (smooth_sign(1.0, 1.0) - smooth_sign(1.0 - 1e-4, 1.0)) / 1e-4;
    assert!(d.abs() < 1e-6, "slope at saturation {d}"); // S'(1) = 0, S''(1) = 0: O(h²)
}

#[test]
fn rotation_invariance() {
    let p = ContactParams::default();
    let mut r = Rng(2024);
    let rot = |a: [f64; 2], th: f64| [a[0] * th.cos() - a[1] * th.sin(), a[0] * th.sin() + a[1] * th.cos()];
    for _ in 0..50_000 {
        let (e, v, w, wr) = random_state(&mut r, p.clearance);
        let th = r.range(-PI, PI);
        let f0 = contact_forces(&p, e, v, w, wr);
        let f1 = contact_forces(&p, rot(e, th), rot(v, th), w, wr);
        // rotating e changes s by rounding only (a few ulp(c) ≈ 2e-19 m): the penetration
        // differs by that much, the force by K·that; states that straddle δ = 0 are skipped
        if f0.penetration.abs() < 1e-17 || f1.penetration.abs() < 1e-17 {
            continue;
        }
        let scale = f0.normal_force + f0.friction_force.abs();
        let tol = 1e-9 * scale + p.stiffness * 1e-17 + 1e-12;
        let fr = rot(f0.force_on_rotor, th);
        assert!((fr[0] - f1.force_on_rotor[0]).abs() <= tol && (fr[1] - f1.force_on_rotor[1]).abs() <= tol);
        assert!((f0.normal_force - f1.normal_force).abs() <= tol);
        assert!((f0.friction_force - f1.friction_force).abs() <= tol);
        assert!((f0.slip_velocity - f1.slip_velocity).abs() <= 1e-12 * (2.0 + 1000.0 * p.race_radius));
        assert!((f0.torque_on_rotor - f1.torque_on_rotor).abs() <= tol * p.journal_radius);
        assert!((f0.torque_on_race - f1.torque_on_race).abs() <= tol * p.race_radius);
        assert_eq!(f0.in_contact, f1.in_contact);
    }
}

#[test]
fn centred_rotor_gives_no_nan() {
    for c in [290e-6, 0.0] {
        let p = ContactParams { clearance: c, ..Default::default() };
        for v in [[0.0, 0.0], [1.0, -2.0]] {
            let f = contact_forces(&p, [0.0, 0.0], v, 500.0, -20.0);
            assert!(!f.in_contact);
            assert_eq!(f.normal_force, 0.0);
            assert_eq!(f.force_on_rotor, [0.0, 0.0]);
            assert!(f.slip_velocity.is_finite() && f.penetration.is_finite() && f.penetration_rate.is_finite());
        }
        // run-out pushing a centred rotor into contact: still finite (no direction, no force)
        let f = contact_forces_with_runout(&p, [0.0, 0.0], [0.1, 0.0], 10.0, 0.0, c + 1e-6, 0.0);
        assert!(f.force_on_rotor.iter().all(|x| x.is_finite()) && f.torque_on_rotor.is_finite());
    }
}

#[test]
fn whirl_term_option_and_runout() {
    let p = ContactParams::default();
    let e = [p.clearance + 1e-6, 0.0]; // n = (1, 0), t = (0, 1)
    let v = [0.0, 0.37];
    let on = contact_forces(&p, e, v, 100.0, 50.0);
    let off = contact_forces(&ContactParams { whirl_slip: false, ..p }, e, v, 100.0, 50.0);
    let surf = 100.0 * p.journal_radius - 50.0 * p.race_radius;
    assert_eq!(off.slip_velocity, surf);
    assert!((on.slip_velocity - (0.37 + surf)).abs() < 1e-15);
    // run-out adds to the penetration and its rate
    let r = contact_forces_with_runout(&p, e, v, 100.0, 50.0, 2e-6, 0.01);
    assert!((r.penetration - (on.penetration + 2e-6)).abs() < 1e-18);
    assert!((r.penetration_rate - (on.penetration_rate + 0.01)).abs() < 1e-18);
}

// ---------------------------------------------------------------------------------------------
// Drag torques
// ---------------------------------------------------------------------------------------------

fn speeds() -> Vec<f64> {
    let mut w: Vec<f64> = (0..=4000).map(|i| i as f64 * 0.5).collect(); // 0 … 2 000 rad/s
    w.extend([1e-9, 1e-3, 0.05, 0.0999, 0.1, 0.1001, 3000.0, 1e4]);
    w.sort_by(f64::total_cmp);
    w
}

#[test]
fn rotor_drag_never_accelerates_and_is_zero_at_rest() {
    let models = [
        RotorDrag::default(),
        RotorDrag { braking_torque: 0.05, ..Default::default() },
        RotorDrag { windage: Windage::thesis_printed(), ..Default::default() },
        RotorDrag { windage: Windage::thesis_printed(), braking_torque: 0.02, speed_regularisation: 0.5 },
        RotorDrag { windage: Windage::None, braking_torque: 0.1, ..Default::default() },
    ];
    let ip = 0.012;
    for m in models {
        assert_eq!(m.torque(ip, 0.0).torque, 0.0);
        for w in speeds() {
            for s in [1.0, -1.0] {
                let t = m.torque(ip, s * w).torque;
                // exact in sign: the torque is −D·S(ω) with D ≥ 0
                assert!(t * s * w <= 0.0, "{m:?} accelerates at {}", s * w);
                assert!(t.is_finite());
                // odd in the speed
                assert_eq!(t, -m.torque(ip, -s * w).torque);
            }
        }
    }
}

#[test]
fn windage_guard() {
    let printed = RotorDrag { windage: Windage::thesis_printed(), ..Default::default() };
    let ip = 0.01;
    // below 500 rad/s the printed polynomial is used as is, not clamped
    for w in [10.0, 100.0, 300.0, 500.0] {
        let d = printed.torque(ip, w);
        let poly: f64 = THESIS_WINDAGE_P.iter().fold(0.0, |a, &c| a * w + c) * w;
        assert!(!d.clamped);
        assert!((d.torque - ip * poly).abs() <= 1e-12 * (ip * poly).abs(), "{w}");
    }
    // above ~550 rad/s it would accelerate (+20 rad/s² at 700 rad/s): clamped to zero, flagged
    for w in [600.0, 700.0, 733.0, 1000.0] {
        let poly: f64 = THESIS_WINDAGE_P.iter().fold(0.0, |a, &c| a * w + c) * w;
        assert!(poly > 0.0);
        let d = printed.torque(ip, w);
        assert!(d.clamped && d.torque == 0.0);
        assert!(printed.torque(ip, -w).clamped);
    }
    assert!((THESIS_WINDAGE_P.iter().fold(0.0, |a, &c| a * 700.0 + c) * 700.0 - 20.1).abs() < 0.1);
    // the default fit: never clamped, magnitude non-decreasing with speed at all speeds, and
    // within 0.11 rad/s² of the printed curve over 0–350 rad/s (its fit residual, module docs)
    let fit = RotorDrag::default();
    let mut prev = 0.0;
    for w in speeds().into_iter().filter(|w| *w <= 2000.0) {
        let d = fit.torque(1.0, w);
        assert!(!d.clamped);
        assert!(-d.torque >= prev - 1e-15, "fit not monotone at {w}");
        prev = -d.torque;
        if w <= 350.0 {
            let poly: f64 = THESIS_WINDAGE_P.iter().fold(0.0, |a, &c| a * w + c) * w;
            assert!((d.torque - poly).abs() < 0.11, "{w}: fit {} printed {poly}", d.torque);
        }
    }
}

#[test]
fn race_drag_never_accelerates_and_is_zero_at_rest() {
    let models = [
        RaceDrag::None,
        RaceDrag::Locked,
        RaceDrag::thesis_polynomial(),
        RaceDrag::Polynomial { p: THESIS_RACE_DRAG_P, share: 0.5 },
        RaceDrag::Palmgren { z: 0.001, preload: 100.0, static_load_rating: 10.2e3, mean_diameter: 38.5e-3 },
        RaceDrag::Linear { a: 1e-3, b: 2e-6 },
    ];
    for m in models {
        for fnorm in [0.0, 35.0, 2000.0, -5.0] {
            assert_eq!(m.torque(0.0, fnorm, 0.1).torque, 0.0);
            for w in speeds() {
                for s in [1.0, -1.0] {
                    let d = m.torque(s * w, fnorm, 0.1);
                    assert!(d.torque * s * w <= 0.0 && d.torque.is_finite(), "{m:?} at {}", s * w);
                    assert_eq!(d.torque, -m.torque(-s * w, fnorm, 0.1).torque);
                }
            }
        }
    }
    // (4.8) as printed: breakaway 6.62e-3 N·m at standstill (reached at ω_reg), −0.0168 N·m at
    // 100 rad/s; rounding of the evaluation only (1e-12)
    let poly = RaceDrag::thesis_polynomial();
    assert!(
        (poly.torque(0.1, 0.0, 0.1).torque + THESIS_RACE_DRAG_P.iter().fold(0.0, |a, &c| a * 0.1 + c).abs()).abs()
            < 1e-12
    );
    let p100: f64 = THESIS_RACE_DRAG_P.iter().fold(0.0, |a, &c| a * 100.0 + c);
    assert!((poly.torque(100.0, 0.0, 0.1).torque - p100).abs() < 1e-12 && (p100 + 0.016792).abs() < 1e-6);
    assert!((poly.torque(-100.0, 0.0, 0.1).torque + p100).abs() < 1e-12);
    // Palmgren (3.18) by hand: F = 35 + 100 N
    let palm = RaceDrag::Palmgren { z: 0.001, preload: 100.0, static_load_rating: 10.2e3, mean_diameter: 38.5e-3 };
    let expect = 0.001 * (135.0f64 / 10.2e3).cbrt() * 135.0 * 38.5e-3;
    assert!((palm.torque(50.0, 35.0, 0.1).torque + expect).abs() < 1e-15);
    // below ω_reg the breakaway torque fades smoothly to zero
    let small = poly.torque(0.05, 0.0, 0.1).torque;
    assert!(small < 0.0 && small.abs() < 6.62e-3);
    // a share scales the curve; a + b·|ω| by hand
    let half = RaceDrag::Polynomial { p: THESIS_RACE_DRAG_P, share: 0.5 };
    assert!((half.torque(100.0, 0.0, 0.1).torque - 0.5 * p100).abs() < 1e-15);
    let lin = RaceDrag::Linear { a: 1e-3, b: 2e-6 };
    assert!((lin.torque(-300.0, 0.0, 0.1).torque - (1e-3 + 2e-6 * 300.0)).abs() < 1e-15);
}

/// The rig's race drag (docs/physics.md#race): the thesis' Palmgren law (3.18) with the [assumed]
/// 7205 pair is far below the friction torque μ·F·R that the static load lets the contact give the
/// race, so the race can catch the rotor; the rotor-level (4.8), in full on a race, is larger.
#[test]
fn rig_race_drag_against_the_friction_torque_of_the_static_load() {
    let model = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").unwrap();
    assert_eq!(model.backup_bearings[0].1.race_drag, RaceDrag::thesis_rig());
    assert_eq!(BackupBearing::default().race_drag, RaceDrag::thesis_rig());
    let checks = model.race_drag_checks();
    assert_eq!(checks.len(), 2);
    for c in &checks {
        // static share of 7.08 kg under 9.81 m/s²: 34.7 N (lever rule, ±0.1 N)
        assert!((c.static_load_n - 34.7).abs() < 0.1, "{c:?}");
        // μ·F·R = 0.204 × 34.7 N × 12.5 mm = 0.0885 N·m
        assert!((c.friction_torque_n_m - 0.204 * c.static_load_n * 12.5e-3).abs() < 1e-12);
        // (3.18) by hand at F + preload
        let f = c.static_load_n + 100.0;
        let palm = 0.001 * (f / 10.2e3).cbrt() * f * 38.5e-3;
        assert!((c.drag_torque_n_m - palm).abs() < 1e-12 && (palm - 1.226e-3).abs() < 1e-6, "{c:?}");
        assert!(!c.drag_exceeds_friction() && c.friction_torque_n_m / c.drag_torque_n_m > 70.0);
    }
    // (4.8) in full: 0.276–0.277 N·m at the rolling race speeds of 4 119 r/min, larger: flagged
    let mut wrong = model.clone();
    for (_, b) in &mut wrong.backup_bearings {
        b.race_drag = RaceDrag::thesis_polynomial();
    }
    for c in wrong.race_drag_checks() {
        assert!(c.drag_exceeds_friction() && (c.drag_torque_n_m - 0.277).abs() < 0.002, "{c:?}");
    }
    // a vertical machine has no static load: nothing to compare, no warning
    let mut vertical = model.clone();
    vertical.gravity = [0.0, 0.0, -9.81];
    assert!(vertical.race_drag_checks().iter().all(|c| c.static_load_n == 0.0 && !c.drag_exceeds_friction()));
    // a locked race has no drag to check
    let mut bush = model;
    bush.backup_bearings[1].1.race_drag = RaceDrag::Locked;
    assert_eq!(bush.race_drag_checks().len(), 1);
}

#[test]
fn thesis_presets() {
    let b1 = BackupBearing::thesis_rig_bb1();
    let b2 = BackupBearing::thesis_rig_bb2();
    assert_eq!((b1.contact.clearance, b2.contact.clearance), (290e-6, 268e-6)); // §4.2
    assert_eq!((b1.contact.friction, b2.contact.friction), (0.204, 0.204)); // §4.3
    assert_eq!(b1, BackupBearing::default());
    // one rig, not two: the presets a model file falls back to are the rig file's bearings
    let rig = bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").unwrap();
    assert_eq!(rig.backup_bearings[0].1, b1, "examples/thesis_rig.toml bb1 against BackupBearing::thesis_rig_bb1()");
    assert_eq!(rig.backup_bearings[1].1, b2, "examples/thesis_rig.toml bb2 against BackupBearing::thesis_rig_bb2()");
    // and its AMBs are AmbParams::thesis_rig(), the preset an [[ambs]] without gains falls back
    // to, but for the coil resistance the file sets (L/R = 2 ms)
    let amb = AmbParams::thesis_rig();
    assert_eq!((amb.kp, amb.kd), (19498.0, 2.552), "the calibrated gains (examples/calibration/thesis_ch4.toml)");
    assert_eq!(rig.ambs.len(), 2);
    for a in &rig.ambs {
        let AmbModel::Controller(p) = a.model else { panic!("{}: not the controller model", a.name) };
        assert_eq!(p.kp, amb.kp, "{}: kp", a.name);
        assert_eq!(p.kd, amb.kd, "{}: kd", a.name);
        assert_eq!(p.coil_resistance, 10.0, "{}: the file's coil resistance", a.name);
        let as_preset = AmbParams { coil_resistance: amb.coil_resistance, ..p };
        assert_eq!(as_preset, amb, "examples/thesis_rig.toml {} against AmbParams::thesis_rig()", a.name);
    }
    assert_eq!((b1.contact.stiffness, b1.contact.damping), (1e8, 2e3));
    assert!(!b1.race_locked() && b1.housing.rigid && b1.contact.whirl_slip);
    // journal + clearance = the 25 mm bore [assumed]
    assert!((b1.contact.journal_radius + b1.contact.clearance - b1.contact.race_radius).abs() < 1e-15);
    assert!((b2.contact.journal_radius + b2.contact.clearance - b2.contact.race_radius).abs() < 1e-15);
    let cp = b2.contact_params();
    assert_eq!((cp.clearance, cp.separation), (268e-6, Separation::ForceZero));
    assert_eq!(b1.relative_position([1e-4, 2e-4], [1e-5, -1e-5]), [9e-5, 2.1e-4]);
    let mut h = b1.housing;
    assert_eq!(h.mount_force([1e-6, 0.0], [0.0, 1.0]), [0.0, 0.0]);
    h.rigid = false;
    assert_eq!(h.mount_force([1e-6, 0.0], [0.0, 1.0]), [-h.stiffness[0] * 1e-6, -h.damping[1]]);
}

// ---------------------------------------------------------------------------------------------
// Closed forms (docs/validation.md#closed-form-checks)
// ---------------------------------------------------------------------------------------------

/// One classical RK4 step of ẏ = f(y) for a fixed-size state.
fn rk4<const N: usize>(y: &[f64; N], h: f64, f: &impl Fn(&[f64; N]) -> [f64; N]) -> [f64; N] {
    let add = |a: &[f64; N], b: &[f64; N], s: f64| -> [f64; N] { std::array::from_fn(|i| a[i] + s * b[i]) };
    let k1 = f(y);
    let k2 = f(&add(y, &k1, h / 2.0));
    let k3 = f(&add(y, &k2, h / 2.0));
    let k4 = f(&add(y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Integrate ẏ = f(y) from y0 with RK4 steps of h until the indicator g(y) first becomes ≤ 0
/// (g(y0) > 0). The step that crosses is redone with steps ten times smaller, down to h·1e-4,
/// so that no kept step straddles the switch of the right-hand side (a force that jumps or
/// kinks there); the last one is interpolated linearly. Returns (time, state) at the crossing.
fn integrate_to_event<const N: usize>(
    y0: [f64; N],
    h: f64,
    f: &impl Fn(&[f64; N]) -> [f64; N],
    g: &impl Fn(&[f64; N]) -> f64,
    t_max: f64,
) -> (f64, [f64; N]) {
    let (mut y, mut t, mut gy, mut step) = (y0, 0.0, g(&y0), h);
    assert!(gy > 0.0);
    loop {
        let yn = rk4(&y, step, f);
        let gn = g(&yn);
        if gn <= 0.0 {
            if step > h * 1e-4 {
                step /= 10.0;
                continue;
            }
            let s = gy / (gy - gn);
            return (t + s * step, std::array::from_fn(|i| y[i] + s * (yn[i] - y[i])));
        }
        (y, t, gy) = (yn, t + step, gn);
        assert!(t < t_max, "no event before {t_max}");
    }
}

/// A mass m falls at v0 onto the bottom of the clearance (vertical only, no gravity, no
/// friction): returns (ω_n·t_c, restitution). Contact ends when the force reaches zero
/// ([`Separation::ForceZero`]) or when δ returns to 0 ([`Separation::Penetration`]).
fn impact(zeta: f64, separation: Separation) -> (f64, f64) {
    let (m, k, v0): (f64, f64, f64) = (3.5, 1e7, 0.1);
    let wn = (k / m).sqrt();
    let p = ContactParams {
        stiffness: k,
        damping: 2.0 * zeta * (k * m).sqrt(),
        separation,
        friction: 0.0,
        ..Default::default()
    };
    // state [y, ẏ]; start 1e-15 m inside (1e-14 s after first touch: negligible against
    // t_c ≈ 1.7 ms) so that every RK4 stage of the first step sees the contact
    let y0 = -(p.clearance + 1e-15);
    let rhs = |y: &[f64; 2]| {
        let f = contact_forces(&p, [0.0, y[0]], [0.0, y[1]], 0.0, 0.0);
        [y[1], f.force_on_rotor[1] / m]
    };
    // the end-of-contact indicator: the unclamped law (ForceZero) or δ (Penetration)
    let ind = |y: &[f64; 2]| {
        let f = contact_forces(&p, [0.0, y[0]], [0.0, y[1]], 0.0, 0.0);
        match separation {
            Separation::ForceZero => p.stiffness * f.penetration + p.damping * f.penetration_rate,
            Separation::Penetration => f.penetration,
        }
    };
    let (t, y) = integrate_to_event([y0, -v0], 1e-4 / wn, &rhs, &ind, 1.0);
    (wn * t, y[1] / v0)
}

#[test]
fn impact_separation_at_zero_force() {
    // docs/validation.md#closed-form-checks: ζ = 0.1 gives e = 0.744079, ω_n·t_c = 2.956075
    // (printed to 6 decimals; RK4 with ω_n·h = 1e-4 and the refined, interpolated event agree
    // with the closed form to ~1e-10; the tolerance is the printed precision).
    let (wt, e) = impact(0.1, Separation::ForceZero);
    assert!((e - 0.744079).abs() < 1e-6, "e = {e}");
    assert!((wt - 2.956075).abs() < 1e-6, "ωn tc = {wt}");
    // and the closed form for other ζ: t_c = (π − atan2(2ζ√(1−ζ²), 1−2ζ²))/ω_d, e = −ẋ(t_c)/v0
    for zeta in [0.02f64, 0.3, 0.6] {
        let wd = (1.0 - zeta * zeta).sqrt();
        let tc = (PI - (2.0 * zeta * wd).atan2(1.0 - 2.0 * zeta * zeta)) / wd;
        let e_exact = (-zeta * tc).exp() * ((wd * tc).cos() - zeta / wd * (wd * tc).sin()).abs();
        let (wt, e) = impact(zeta, Separation::ForceZero);
        assert!((wt - tc).abs() < 1e-6 * tc && (e - e_exact).abs() < 1e-6, "ζ {zeta}: {wt} {e}");
    }
}

#[test]
fn impact_separation_at_zero_penetration() {
    // linear oscillator half cycle: e = exp(−ζπ/√(1−ζ²)), t_c = π/ω_d (same 1e-6 as above)
    for zeta in [0.02f64, 0.1, 0.3, 0.6] {
        let wd = (1.0 - zeta * zeta).sqrt();
        let (wt, e) = impact(zeta, Separation::Penetration);
        assert!((e - (-zeta * PI / wd).exp()).abs() < 1e-6, "ζ {zeta}: e = {e}");
        assert!((wt - PI / wd).abs() < 1e-6 * PI, "ζ {zeta}: ωn tc = {wt}");
    }
}

/// Rotor (J_r, journal R_j) pressed with a constant normal force onto a free race (J_i, R_i),
/// no drag. Returns (Ω_final, ω_final, energy lost, friction work dissipated).
fn spin_up(mu: f64, jr: f64, ji: f64, omega0: f64) -> (f64, f64, f64, f64) {
    let p = ContactParams { friction: mu, race_radius: 12.5e-3, journal_radius: 12.21e-3, ..Default::default() };
    let fn_target = 35.0;
    let e = [0.0, -(p.clearance + fn_target / p.stiffness)];
    let fnorm = contact_forces(&p, e, [0.0, 0.0], 0.0, 0.0).normal_force;
    // state [Ω, ω, W] with W = ∫ −F_t·v_s dt ≥ 0 the work dissipated by friction
    let rhs = |y: &[f64; 3]| {
        let f = contact_forces(&p, e, [0.0, 0.0], y[0], y[1]);
        [f.torque_on_rotor / jr, f.torque_on_race / ji, -f.friction_force * f.slip_velocity]
    };
    // sliding time v_s0/(μFn/m_eq) and the sticking time constant m_eq·v_reg/(1.875 μ Fn)
    let inv_meq = p.journal_radius.powi(2) / jr + p.race_radius.powi(2) / ji;
    let t_slide = omega0 * p.journal_radius / (mu * fnorm * inv_meq);
    let tau = p.slip_regularisation / (1.875 * mu * fnorm * inv_meq);
    let h = tau / 4.0; // RK4 stable and accurate on the sticking decay (|h/τ| = 0.25)
    let steps = ((1.2 * t_slide + 200.0 * tau) / h).ceil() as usize;
    let mut y = [omega0, 0.0, 0.0];
    for _ in 0..steps {
        y = rk4(&y, h, &rhs);
    }
    let lost = 0.5 * jr * omega0 * omega0 - 0.5 * (jr * y[0] * y[0] + ji * y[1] * y[1]);
    (y[0], y[1], lost, y[2])
}

#[test]
fn race_spin_up_final_speed_independent_of_mu() {
    let (jr, ji, omega0) = (0.012, 2e-5, 500.0);
    let (rj, ri): (f64, f64) = (12.21e-3, 12.5e-3);
    let expect = omega0 * jr / (jr + ji * (rj / ri).powi(2));
    for mu in [0.204, 0.1] {
        let (w_r, w_i, lost, work) = spin_up(mu, jr, ji, omega0);
        // J_r Ω/R_j + J_i ω/R_i is a linear invariant that RK4 keeps to rounding, and the slip
        // has decayed by e^-200 after 200 sticking time constants: 1e-9 relative
        assert!((w_r - expect).abs() < 1e-9 * expect, "μ {mu}: Ω_f {w_r} vs {expect}");
        assert!((w_i * ri - w_r * rj).abs() < 1e-9 * expect * rj, "common surface speed");
        // energy lost = friction work: the energy identity holds along the exact flow; RK4
        // with h = τ/4 on the decay, exact on the constant-friction slide: 1e-8 relative
        assert!(lost > 0.0 && (lost - work).abs() < 1e-8 * lost, "μ {mu}: lost {lost} work {work}");
        let lost_exact = 0.5 * jr * omega0 * omega0 - 0.5 * (jr * expect * expect + ji * (expect * rj / ri).powi(2));
        assert!((lost - lost_exact).abs() < 1e-8 * lost_exact);
    }
}

#[test]
fn coast_down_constant_plus_viscous() {
    // torque a + bΩ: t_stop = (J/b)·ln(1 + bΩ0/a). As RotorDrag: braking torque a, windage
    // α = (b/J)·Ω. Both are exact for Ω ≥ ω_reg, so the crossing of ω_reg is exact:
    // t(ω_reg) = t_stop − (J/b)·ln(1 + b·ω_reg/a).
    let (j, a, b, omega0, w_reg) = (0.012, 0.02, 2e-4, 700.0, 1e-3);
    let drag = RotorDrag {
        braking_torque: a,
        windage: Windage::Quadratic { a: 0.0, b: b / j, c: 0.0, transition_speed: w_reg },
        speed_regularisation: w_reg,
    };
    let t_stop = j / b * (1.0 + b * omega0 / a).ln();
    let t_expect = t_stop - j / b * (1.0 + b * w_reg / a).ln();
    let rhs = |y: &[f64; 1]| [drag.torque(j, y[0]).torque / j];
    let (t, _) = integrate_to_event([omega0], 1e-3, &rhs, &|y: &[f64; 1]| y[0] - w_reg, 1e3);
    // RK4 on a smooth linear ODE (error ~ (h·b/J)^4) and linear interpolation over one step of
    // a curve with Ω̈/Ω̇ = −b/J (error h²·b/J ≈ 2e-8 s): 1e-6 s on t_stop ≈ 125 s
    assert!((t - t_expect).abs() < 1e-6, "t {t} vs {t_expect} (t_stop {t_stop})");
    // the regularised tail below ω_reg is J·ω_reg/a = 0.6 ms of the 125 s
    assert!((t_stop - t_expect - j * w_reg / a).abs() < 1e-8); // next term (J/b)(bω_reg/a)²/2 = 3e-9 s
}

#[test]
fn friction_test_of_section_4_3() {
    // (d) the rotor on a locked race (plain bearing), gravity normal force m·g: the deceleration
    // gives μ back through (4.2), μ = I·α/(R·m·g).
    let (m, g, ip, mu) = (7.08, 9.81, 0.012, 0.204);
    let p = ContactParams { friction: mu, ..Default::default() };
    let omega0 = 60.0; // "slow speed"; v_s = ΩR ≈ 0.7 m/s ≫ v_reg throughout

    // (d1) the normal force held at m·g: the rotor centre at the bottom, static sag m·g/K
    let e = [0.0, -(p.clearance + m * g / p.stiffness)];
    let f0 = contact_forces(&p, e, [0.0, 0.0], omega0, 0.0);
    // rounding of δ = s − c: ulp(c)/δ ≈ 1e-14
    assert!((f0.normal_force - m * g).abs() < 1e-9 * m * g);
    let rhs = |y: &[f64; 1]| [contact_forces(&p, e, [0.0, 0.0], y[0], 0.0).torque_on_rotor / ip];
    let (h, steps) = (1e-4, 500);
    let mut y = [omega0];
    for _ in 0..steps {
        y = rk4(&y, h, &rhs);
    }
    let alpha = (omega0 - y[0]) / (h * steps as f64);
    let mu_42 = ip * alpha / (p.journal_radius * m * g);
    // constant deceleration: RK4 exact up to rounding
    assert!((mu_42 - mu).abs() < 1e-9, "μ from (4.2): {mu_42}");

    // (d2) the free rotor (x, y with gravity) on the locked race: friction drags it up the wall
    // (to −x for Ω > 0) until the contact force balances the weight: angle atan μ from the
    // bottom, Fn = m·g/√(1+μ²). (4.2), which assumes Fn = m·g, then reads μ/√(1+μ²) (−2 %
    // for 0.204); μ' /√(1 − μ'²) recovers μ.
    let phi = mu.atan();
    let fn_eq = m * g / (1.0 + mu * mu).sqrt();
    let r_eq = p.clearance + fn_eq / p.stiffness;
    let pos = [-r_eq * phi.sin(), -r_eq * phi.cos()];
    let f_eq = contact_forces(&p, pos, [0.0, 0.0], omega0, 0.0);
    // the vector law's total contact force at that point is exactly the weight (rounding 1e-9)
    assert!(f_eq.force_on_rotor[0].abs() < 1e-9 * m * g && (f_eq.force_on_rotor[1] - m * g).abs() < 1e-9 * m * g);
    // state [x, y, ẋ, ẏ, Ω]
    let rhs = |s: &[f64; 5]| {
        let f = contact_forces(&p, [s[0], s[1]], [s[2], s[3]], s[4], 0.0);
        [s[2], s[3], f.force_on_rotor[0] / m, f.force_on_rotor[1] / m - g, f.torque_on_rotor / ip]
    };
    let (h, steps) = (1e-5, 5000); // ω_n h = 0.012 on the contact spring
    let mut s = [pos[0], pos[1], 0.0, 0.0, omega0];
    for _ in 0..steps {
        s = rk4(&s, h, &rhs);
    }
    // it stays in equilibrium (drift from rounding only, far below 1 nm)
    assert!((s[0] - pos[0]).abs() < 1e-9 && (s[1] - pos[1]).abs() < 1e-9, "drift {:?}", s);
    let alpha = (omega0 - s[4]) / (h * steps as f64);
    let mu_42 = ip * alpha / (p.journal_radius * m * g);
    assert!((mu_42 - mu / (1.0 + mu * mu).sqrt()).abs() < 1e-7, "(4.2) reads {mu_42}");
    assert!((mu_42 / (1.0 - mu_42 * mu_42).sqrt() - mu).abs() < 1e-7);
}
