//! Whole-drop checks of the simulation against closed forms
//! (docs/validation.md#closed-form-checks).

use bbsim_core::contact::NormalLaw;
use bbsim_core::io::parse_model;
use bbsim_core::simulation::{Simulation, FINAL_RACE_SPEED, MAX_PENETRATION, PEAK_CONTACT_FORCE};
use bbsim_core::units::RPM;

mod common;
use common::{column, point_rotor};

/// Free fall across the clearance with no AMB force: t = √(2c/g) (290 µm: 7.689 ms).
#[test]
fn free_fall_across_the_clearance() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e7 N/m"
damping = 0
friction = 0
[event]
drop_speed = 0
end_time = "10 ms"
[solver]
rtol = 1e-9
"#,
    );
    let model = parse_model(&text, "free_fall").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let summary = sim.run(|_| {}, |_, _| {}).unwrap();
    let t = summary.bearings[0].first_contact_s.expect("contact");
    let expected = (2.0 * 290e-6 / 9.81f64).sqrt();
    // event located to 1e-12 s; the motion is a parabola, integrated to ~rtol
    assert!((t - expected).abs() < 1e-9, "first contact at {t} s, expected {expected} s");
    assert!((expected - 7.689e-3).abs() < 1e-6);
}

/// A rotor dropped while spinning comes to rest on the bearing: the contact law never pulls,
/// friction spins the race up toward the rotor surface speed and slows the rotor, and the run
/// reports the contact in its summary.
#[test]
fn spinning_drop_settles_on_the_bearing() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e7 N/m"
damping = 300
friction = 0.2
race_drag = "none"
[event]
drop_speed = "1000 rpm"
end_time = "100 ms"
"#,
    );
    let model = parse_model(&text, "drop").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let fn_col = ch.iter().position(|c| c == "bb1_normal_force_n").unwrap();
    let mut min_force = f64::INFINITY;
    let s = sim.run(|v| min_force = min_force.min(v[fn_col]), |_, _| {}).unwrap();
    assert!(min_force >= 0.0, "a contact never pulls");
    let b = &s.bearings[0];
    assert!(b.first_contact_s.is_some() && b.contact_fraction > 0.0);
    let part = |f| s.part_value(&b.name, f).unwrap();
    assert!(part(&PEAK_CONTACT_FORCE) > 5.0 * 9.81, "impacts exceed the weight");
    assert!(s.final_speed_rpm() < s.initial_speed_rpm(), "friction slows the rotor");
    // the race is driven by the contact point's surface speed, Ω·R_j plus the orbit's tangential
    // speed (whirl slip); the latter is at most the free-fall speed across the clearance,
    // √(2gc) = 75 mm/s, 6 % of Ω·R_j here (the light race, 1.7e-5 kg·m², ends 1 % above Ω·R_j/R_r)
    let surface = s.initial_speed_rpm() * RPM * 12.21e-3 + (2.0 * 9.81 * 290e-6f64).sqrt();
    let race = part(&FINAL_RACE_SPEED);
    assert!(
        race > 0.0 && race * RPM * 12.5e-3 < surface,
        "race {} rpm, rotor {} → {} rpm",
        race,
        s.initial_speed_rpm(),
        s.final_speed_rpm()
    );
    assert_eq!(s.samples, 1001);
}

/// No damping, no friction, no AMB: the bounces conserve energy, so every apex returns to the
/// starting height (the centre). Apexes are read from 10 kHz samples: error ≤ g·(Δt/2)²/2 =
/// 1.2e-8 m; the integration (rtol 1e-10) and the located contact events add far less.
#[test]
fn energy_is_conserved_without_damping_or_friction() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e7 N/m"
damping = 0
friction = 0
[drag]
windage = "none"
[event]
drop_speed = 0
end_time = "80 ms"
[solver]
rtol = 1e-10
"#,
    );
    let model = parse_model(&text, "energy").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let yc = column(&ch, "bb1_y_m");
    let mut ys: Vec<f64> = Vec::new();
    sim.run(|v| ys.push(v[yc]), |_, _| {}).unwrap();
    let apexes: Vec<f64> =
        (1..ys.len() - 1).filter(|&i| ys[i] >= ys[i - 1] && ys[i] > ys[i + 1] && i > 100).map(|i| ys[i]).collect();
    assert!(apexes.len() >= 4, "bounces: {}", apexes.len());
    for a in &apexes {
        assert!(a.abs() < 3e-8, "apex at {a} m instead of 0: energy not conserved");
    }
}

/// Friction only exchanges angular momentum between rotor and race: with no drag,
/// J_r·Ω/R_j + J_i·ω/R_i stays constant, and once the slip is gone the speeds are
/// Ω_f = Ω0·J_r/(J_r + J_i·(R_j/R_i)²) (docs/validation.md#closed-form-checks, independent of μ).
#[test]
fn race_spin_up_conserves_the_friction_invariant() {
    for mu in ["0.1", "0.3"] {
        let text = point_rotor(&format!(
            r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e7 N/m"
damping = 500
friction = {mu}
journal_radius = "12.21 mm"
race_radius = "12.5 mm"
race_inertia = "4e-4 kg*m^2"
race_drag = "none"
whirl_slip = false
[drag]
windage = "none"
[event]
drop_speed = "600 rpm"
end_time = "0.6 s"
"#
        ));
        let model = parse_model(&text, "spinup").unwrap();
        let jr = model.rotor.polar_inertia();
        let (ji, rj, ri) = (4e-4, 12.21e-3, 12.5e-3);
        let mut sim = Simulation::new(&model).unwrap();
        let ch = sim.channels();
        let (wc, rc) = (column(&ch, "rotor_speed_rpm"), column(&ch, "bb1_race_speed_rpm"));
        let mut first: Option<f64> = None;
        let mut worst: f64 = 0.0;
        let mut last = (0.0, 0.0);
        sim.run(
            |v| {
                let inv = jr * v[wc] / rj + ji * v[rc] / ri;
                let f = *first.get_or_insert(inv);
                worst = worst.max((inv - f).abs() / f.abs());
                last = (v[wc], v[rc]);
            },
            |_, _| {},
        )
        .unwrap();
        // integration error only (rtol 1e-6 on each speed)
        assert!(worst < 1e-5, "μ = {mu}: invariant drifts by {worst}");
        let expected = 600.0 * jr / (jr + ji * (rj / ri).powi(2));
        assert!((last.0 - expected).abs() < 1e-3 * expected, "μ = {mu}: rotor {} rpm, expected {expected}", last.0);
        assert!((last.1 * ri - last.0 * rj).abs() < 1e-3 * last.0 * rj, "μ = {mu}: no slip at the end");
    }
}

/// Coast-down under a constant braking torque τ (3.19): Ω(t) = Ω0 − τ·t/Ip.
#[test]
fn coast_down_with_a_braking_torque() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e7 N/m"
damping = 500
friction = 0
[drag]
windage = "none"
braking_torque = "0.05 N*m"
[event]
drop_speed = "3000 rpm"
end_time = "1 s"
"#,
    );
    let model = parse_model(&text, "coast").unwrap();
    let ip = model.rotor.polar_inertia();
    let mut sim = Simulation::new(&model).unwrap();
    let s = sim.run(|_| {}, |_, _| {}).unwrap();
    let w0 = 3000.0 * std::f64::consts::PI / 30.0;
    let expected = (w0 - 0.05 * 1.0 / ip) * 30.0 / std::f64::consts::PI;
    assert!((s.final_speed_rpm() - expected).abs() < 1e-6 * expected, "{} vs {expected} rpm", s.final_speed_rpm());
}

/// A levitated rotor on linear AMBs runs at constant speed with an unbalance: the orbit at
/// steady state equals the linear response X = (K − Ω²M + iΩ(C + ΩG))⁻¹F of the same rotor.
#[test]
fn levitated_unbalance_orbit_matches_the_linear_response() {
    use bbsim_core::model::rotor::RotorMatrices;
    use faer::Mat;
    let text = point_rotor(
        r#"[[stations]]
name = "amb_left"
node = 0
[[stations]]
name = "amb_right"
node = 2
[[ambs]]
name = "amb1"
station = "amb_left"
model = "linear"
stiffness = "4e5 N/m"
damping = "300 N*s/m"
[[ambs]]
name = "amb2"
station = "amb_right"
model = "linear"
stiffness = "3e5 N/m"
damping = "200 N*s/m"
[[backup_bearings]]
name = "bb_wide"
station = "amb_left"
clearance = "10 mm"
[[unbalance]]
station = "amb_left"
magnitude = "200 g*mm"
phase = "30 deg"
[environment]
gravity = [0, 0, 0]
[event]
drop_speed = "3000 rpm"
never_fail = true
end_time = "1.5 s"
[solver]
rtol = 1e-9
"#,
    );
    let model = parse_model(&text, "orbit").unwrap();
    let w = 3000.0 * std::f64::consts::PI / 30.0;
    // linear response at node 0 (rigid rotor, 4 coordinates)
    let m = RotorMatrices::assemble(&model.levitated_rotor()).unwrap();
    let n = m.n_dof();
    let (k, c) = (m.stiffness_at(w), m.damping_at(w));
    let a = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        let (bi, bj) = (i / n, j / n);
        let (ii, jj) = (i % n, j % n);
        let kd = k[(ii, jj)] - w * w * m.mass[(ii, jj)];
        let cd = w * (c[(ii, jj)] + w * m.gyroscopic[(ii, jj)]);
        match (bi, bj) {
            (0, 0) | (1, 1) => kd,
            (0, 1) => -cd,
            _ => cd,
        }
    });
    // unbalance force at node 0: me·Ω²·(cos(Ωt+φ), sin(Ωt+φ)) = Re(F e^{iΩt})
    let me = 200e-6 * w * w;
    let phi = 30f64.to_radians();
    let (fx, fy) = ((me * phi.cos(), me * phi.sin()), (me * phi.sin(), -me * phi.cos()));
    let rx = m.basis_row(0);
    let ry = m.basis_row(1);
    let mut rhs = Mat::<f64>::zeros(2 * n, 1);
    for i in 0..n {
        rhs[(i, 0)] = rx[i] * fx.0 + ry[i] * fy.0;
        rhs[(n + i, 0)] = rx[i] * fx.1 + ry[i] * fy.1;
    }
    {
        use faer::linalg::solvers::Solve;
        a.partial_piv_lu().solve_in_place(rhs.as_mut());
    }
    let dot = |r: &[f64], off: usize| (0..n).map(|i| r[i] * rhs[(off + i, 0)]).sum::<f64>();
    let (xr, xi, yr, yi) = (dot(&rx, 0), dot(&rx, n), dot(&ry, 0), dot(&ry, n));
    let predicted = (0..720)
        .map(|k| {
            let t = k as f64 * std::f64::consts::PI / 360.0;
            ((xr * t.cos() - xi * t.sin()).powi(2) + (yr * t.cos() - yi * t.sin()).powi(2)).sqrt()
        })
        .fold(0.0f64, f64::max);
    // simulated orbit radius at the same node (the bearing sits there) over the last 0.1 s
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let (xc, yc, tc) = (column(&ch, "bb_wide_x_m"), column(&ch, "bb_wide_y_m"), column(&ch, "t_s"));
    let mut r_max: f64 = 0.0;
    sim.run(
        |v| {
            if v[tc] > 1.4 {
                r_max = r_max.max((v[xc] * v[xc] + v[yc] * v[yc]).sqrt());
            }
        },
        |_, _| {},
    )
    .unwrap();
    // transients decay as exp(−ζωt) with ζω ≳ 20 1/s: gone after 1.4 s; the sampled maximum of
    // a 50 Hz orbit at 10 kHz is within 1 − cos(π·50/1e4) = 1.2e-4 of the true one
    assert!(predicted > 1e-6);
    assert!((r_max - predicted).abs() < 5e-4 * predicted, "orbit radius {r_max} m, linear response {predicted} m");
}

/// Convergence (docs/validation.md#quality-bar): the summary figures of a thesis-rig drop (1 s
/// levitated, 6 s of drop, flexible rotor) at the model-file default tolerance change by less than
/// 1 % when the tolerance is made ten times finer. The drop is the 1 173 r/min one of Figure 34
/// (rocking): a bouncing drop (4 119 r/min and up) is chaotic, and over 6 s its single-run peak
/// force and contact fraction move by 3–10 % with the tolerance, as they do with the failure
/// instant (tests/thesis_ch6.rs samples those instead). Measured at 5e-6 against 5e-7 with the
/// default integrator (`auto`, issue 11) on the rig before its calibration: first contact
/// 0.00 %, peak force 0.34 %, contact fraction 0.0 %, Vval 0.01 %, impulse 0.16 %, final race
/// speed 0.4 %, rotor speed 0.004 %. RDQ's maximum is not asserted (it moves 12 %). Three figures
/// are maxima or end values that pick one impact among many similar ones, and on the calibrated
/// rig they scatter without a trend, so they get the scatter of the finer tolerances as their
/// bound: bb2's peak force is 390.5, 382.4 and 387.8 N at 5e-6, 5e-7 and 5e-8 and its largest
/// penetration 3.58, 3.49 and 3.56 µm (3 %), bb1's final race speed 1 010, 999 and 1 018 r/min
/// (2 %).
///
/// The 6-s Vvala of rocking is asserted at all 8 failure instants of the validation study (an
/// eighth of a revolution apart), within 10 %: with the earlier largest step of 0.2 ms the
/// implicit method's error in rolling contact kept the lightly damped contact mode jittering and
/// put Vvala near 96 instead of 80 (+20 to +25 %) at 3 of the 8 instants on the built-in rig and
/// 5 of 8 on the chapter-4 calibrated one (issue 22; RosW alone converged from above, 94.8, 89.0,
/// 82.6, 80.1 at 5e-6 … 5e-8), an error one instant did not show. At 0.1 ms the 16 instants of
/// both rigs lie within 7.2 % of rtol/10, median 0.4 %.
#[test]
fn thesis_drop_figures_converge_with_the_tolerance() {
    use bbsim_core::io::overrides::apply_overrides;
    let rev = 60.0 / 1173.0;
    let run = |set: &[String], instant: usize| {
        let mut set = set.to_vec();
        set.push("event.drop_speed=\"1173 rpm\"".into());
        set.push(format!("event.failure_time=\"{} s\"", 1.0 + instant as f64 * rev / 8.0));
        let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &set).unwrap();
        let model = parse_model(&text, "thesis_rig").unwrap();
        Simulation::new(&model).unwrap().run(|_| {}, |_, _| {}).unwrap()
    };
    let default_rtol = bbsim_core::model::Solver::default().rtol;
    let finer = [format!("solver.rtol={}", default_rtol / 10.0)];
    let within =
        |x: f64, y: f64, tol: f64, what: &str| assert!((x - y).abs() <= tol * y.abs().max(1e-12), "{what}: {x} vs {y}");
    for instant in 0..8 {
        let (a, b) = (run(&[], instant), run(&finer, instant));
        for (p, q) in a.bearings.iter().zip(&b.bearings) {
            let (sp, sq) = (p.severity.as_ref().unwrap(), q.severity.as_ref().unwrap());
            within(sp.vvala.vval, sq.vvala.vval, 0.10, &format!("Vvala at instant {instant} of 8"));
        }
        if instant > 0 {
            continue;
        }
        let close = |x: f64, y: f64, what: &str| within(x, y, 0.01, what);
        assert_eq!(a.simulated_s, 7.0);
        close(a.final_speed_rpm(), b.final_speed_rpm(), "final rotor speed");
        for (p, q) in a.bearings.iter().zip(&b.bearings) {
            close(p.first_contact_s.unwrap(), q.first_contact_s.unwrap(), "first contact");
            let both = |f| (a.part_value(&p.name, f).unwrap(), b.part_value(&q.name, f).unwrap());
            let ((fa, fb), (da, db)) = (both(&PEAK_CONTACT_FORCE), both(&MAX_PENETRATION));
            within(fa, fb, 0.03, "peak force");
            within(da, db, 0.03, "max penetration");
            close(p.contact_fraction, q.contact_fraction, "contact fraction");
            let (ra, rb) = both(&FINAL_RACE_SPEED);
            within(ra, rb, 0.02, "race speed");
            let (sp, sq) = (p.severity.as_ref().unwrap(), q.severity.as_ref().unwrap());
            close(sp.vval.vval, sq.vval.vval, "Vval");
            close(sp.impulse_n_s.unwrap(), sq.impulse_n_s.unwrap(), "impulse");
            assert_eq!(sp.whirl.dominant, sq.whirl.dominant);
        }
    }
}

/// The two integrators, one implicit (the default) and one explicit, agree on the first 0.5 s
/// of the thesis drop at 1 173 r/min (Figure 34: a first bounce, then rocking): first contacts
/// to 10 µs, rotor and race speeds to 1 %. (DOPRI5 at rtol 1e-7; at 4 119 r/min the bouncing
/// is chaotic and the race speed at a given instant differs by 2 %.) Step counts are not compared: with the thesis' Palmgren race drag the races roll
/// with the rotor and the impacts set both integrators' steps (issue 11 measured 21 673 RosW
/// and 24 872 DOPRI5 steps here); the explicit one is only limited by stability where the
/// contact slips for long, as in a backward whirl.
#[test]
fn implicit_and_explicit_integrators_agree() {
    use bbsim_core::io::overrides::apply_overrides;
    let run = |extra: &[&str]| {
        let mut set: Vec<String> = vec!["event.end_time=1.5".into(), "event.drop_speed=\"1173 rpm\"".into()];
        set.extend(extra.iter().map(|s| s.to_string()));
        let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &set).unwrap();
        let model = parse_model(&text, "thesis_rig").unwrap();
        Simulation::new(&model).unwrap().run(|_| {}, |_, _| {}).unwrap()
    };
    let a = run(&["solver.method=\"rosw\""]);
    let b = run(&["solver.method=\"dopri5\"", "solver.rtol=1e-7"]);
    assert!(a.stats.jacobians > 0 && b.stats.jacobians == 0, "{:?} vs {:?}", a.stats, b.stats);
    let close = |x: f64, y: f64, what: &str| assert!((x - y).abs() <= 0.01 * y.abs(), "{what}: {x} vs {y}");
    close(a.final_speed_rpm(), b.final_speed_rpm(), "final rotor speed");
    for (p, q) in a.bearings.iter().zip(&b.bearings) {
        let (tp, tq) = (p.first_contact_s.unwrap(), q.first_contact_s.unwrap());
        assert!((tp - tq).abs() < 1e-5, "first contact {tp} vs {tq}");
        let race = |s: &bbsim_core::simulation::RunSummary| s.part_value(&p.name, &FINAL_RACE_SPEED).unwrap();
        close(race(&a), race(&b), "race speed");
    }
}

/// Failure at a delevitation angle (section 7.2): the AMBs switch off when the rotor centre at
/// the named bearing passes the angle, located as an event on the dense output.
#[test]
fn failure_at_a_delevitation_angle() {
    use bbsim_core::io::overrides::apply_overrides;
    let text = apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &[
            "event.end_time=0.6".into(),
            "event.failure_time=0.5".into(), // replaced below
        ],
    )
    .unwrap()
    .replace(
        "failure_time = 0.5",
        "failure_angle = \"45 deg\"\nfailure_bearing = \"bb2\"\nfailure_not_before = \"0.5 s\"",
    );
    let model = parse_model(&text, "angle").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let (tc, xc, yc) = (column(&ch, "t_s"), column(&ch, "bb2_x_m"), column(&ch, "bb2_y_m"));
    let mut samples: Vec<(f64, f64, f64)> = Vec::new();
    let s = sim.run(|v| samples.push((v[tc], v[xc], v[yc])), |_, _| {}).unwrap();
    let tf = s.failure_s.expect("the AMBs failed");
    // the levitated orbit (~68.6 Hz, the unbalance) passes 45° once per revolution
    assert!((0.5..0.5 + 1.0 / 60.0).contains(&tf), "failure at {tf} s");
    // the 10 kHz samples on either side of the failure bracket 45° (0.1° of slack for the
    // root's tolerance); the orbit turns ~2.5° between samples
    let after = samples.iter().position(|(t, _, _)| *t >= tf).unwrap();
    let angle = |i: usize| samples[i].2.atan2(samples[i].1).to_degrees();
    let (before, after) = (angle(after - 1), angle(after));
    assert!((before - after).abs() < 5.0, "samples {before}°, {after}° around the failure");
    assert!(
        before.min(after) - 0.1 <= 45.0 && 45.0 <= before.max(after) + 0.1,
        "45° not between the samples around the failure: {before}°, {after}°"
    );
}

/// The Hertzian (Hunt–Crossley) contact option: a rotor resting on the bearing settles at the
/// static penetration δ = (m·g/K)^(1/n).
#[test]
fn hertzian_contact_rests_at_the_static_penetration() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = 2e10
exponent = 1.5
hunt_crossley = 1e13
friction = 0
[event]
drop_speed = 0
end_time = "0.3 s"
"#,
    );
    let model = parse_model(&text, "hertz").unwrap();
    let m = model.rotor.total_mass();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let pc = column(&ch, "bb1_penetration_m");
    let mut last = 0.0;
    sim.run(|v| last = v[pc], |_, _| {}).unwrap();
    let expected = (m * 9.81 / 2e10f64).powf(1.0 / 1.5);
    assert!((last - expected).abs() < 1e-3 * expected, "penetration {last} m, expected {expected} m");
}

/// Issue 25, part 4: the Hertzian law's constants in their own units. K in N/m^1.5 and λ in
/// N·s/m^2.5 parse (also with prefixes: 1 N/mm^1.5 is 3.16e4 N/m^1.5), a K in N/m (the linear
/// law's unit) is refused for n = 1.5, a `damping` is refused (the law does not use it), and
/// K's range is the linear one's for its tangent stiffness at 10 µm.
#[test]
fn hertzian_constants_take_their_units() {
    let model = |lines: &str| {
        point_rotor(&format!(
            "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"290 um\"\nexponent = 1.5\n{lines}\n[event]\ndrop_speed = 0\nend_time = \"0.01 s\"\n"
        ))
    };
    let m = parse_model(&model("stiffness = \"2e10 N/m^1.5\"\nhunt_crossley = \"1e12 N*s/m^2.5\""), "h").unwrap();
    let c = &m.backup_bearings[0].1.contact;
    assert!((c.stiffness - 2e10).abs() < 1.0, "{}", c.stiffness);
    assert!(matches!(c.normal_law, NormalLaw::HuntCrossley { lambda, .. } if (lambda - 1e12).abs() < 1.0));
    let m = parse_model(&model("stiffness = \"632.45553 N/mm^1.5\""), "h").unwrap();
    assert!((m.backup_bearings[0].1.contact.stiffness / 2e7 - 1.0).abs() < 1e-6, "{}", m.backup_bearings[0].1.contact.stiffness);
    for (lines, path, says) in [
        ("stiffness = \"2e10 N/m\"", "backup_bearings[0].stiffness", "to the power 1, where the law's exponent asks for 1.5"),
        ("stiffness = 2e10\ndamping = \"100 N*s/m\"", "backup_bearings[0].damping", "not used by the Hertzian law"),
        ("stiffness = \"1e20 N/m^1.5\"", "backup_bearings[0].stiffness", "tangent stiffness"),
        ("stiffness = 2e10\nhunt_crossley = \"1e12 N*s/m^1.5\"", "backup_bearings[0].hunt_crossley", "asks for 2.5"),
    ] {
        let e = parse_model(&model(lines), "h").expect_err(lines).to_string();
        assert!(e.contains(path) && e.contains(says), "{lines}: {e}");
    }
}

/// A backup bearing in a flexible housing (Figure 8): the rotor resting in it settles with the
/// contact and the mount as springs in series, δ = m·g/K in the contact and h = −m·g/k_h for
/// the housing (displacement from its own static position; the housing's weight is carried by
/// its mount and does not enter). Both to 1e-3 (the residual of the damped settling after
/// 0.5 s is far smaller).
#[test]
fn flexible_housing_carries_the_rotor_in_series() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e8 N/m"
damping = "2000 N*s/m"
friction = 0
housing = { mass = "2 kg", stiffness = "2e6 N/m", damping = "400 N*s/m" }
[event]
drop_speed = 0
end_time = "0.5 s"
"#,
    );
    let model = parse_model(&text, "housing").unwrap();
    let m = model.rotor.total_mass();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let (pc, hy, ry) = (column(&ch, "bb1_penetration_m"), column(&ch, "bb1_housing_y_m"), column(&ch, "bb1_y_m"));
    let mut last = (0.0, 0.0, 0.0);
    sim.run(|v| last = (v[pc], v[hy], v[ry]), |_, _| {}).unwrap();
    let (delta, h, e_y) = last;
    let (delta_exp, h_exp) = (m * 9.81 / 1e8, -m * 9.81 / 2e6);
    assert!((delta - delta_exp).abs() < 1e-3 * delta_exp, "penetration {delta} m, expected {delta_exp} m");
    assert!((h - h_exp).abs() < 1e-3 * h_exp.abs(), "housing {h} m, expected {h_exp} m");
    // the rotor relative to the housing rests at the bottom of the clearance
    assert!((e_y + 290e-6 + delta_exp).abs() < 1e-3 * delta_exp.max(1e-9) + 1e-9, "relative y {e_y} m");
}

/// A flexible housing and a sliding, spinning drop: the equations stay finite and the housing
/// moves (its mount is stiff enough to keep the rotor in the clearance); both integrators agree on
/// the housing's largest excursion (37 µm) to 1e-3 over the first 0.1 s (measured: 6e-5).
#[test]
fn flexible_housing_in_a_spinning_drop() {
    let run = |method: &str| {
        let text = point_rotor(&format!(
            r#"[[backup_bearings]]
name = "bb1"
clearance = "290 um"
stiffness = "1e8 N/m"
damping = "2000 N*s/m"
housing = {{ mass = "2 kg", stiffness = "2e7 N/m", damping = "400 N*s/m" }}
[event]
drop_speed = "3000 rpm"
end_time = "0.1 s"
[solver]
method = "{method}"
rtol = 1e-7
"#
        ));
        let model = parse_model(&text, "housing").unwrap();
        let mut sim = Simulation::new(&model).unwrap();
        let ch = sim.channels();
        let (hx, hy) = (column(&ch, "bb1_housing_x_m"), column(&ch, "bb1_housing_y_m"));
        let mut peak: f64 = 0.0;
        sim.run(|v| peak = peak.max(v[hx].hypot(v[hy])), |_, _| {}).unwrap();
        peak
    };
    let (a, b) = (run("rosw"), run("dopri5"));
    assert!(a > 1e-6 && a.is_finite(), "housing excursion {a} m");
    assert!((a - b).abs() < 1e-3 * b, "rosw {a} m vs dopri5 {b} m");
}

/// The severity figures of a run are those of its own sampled record from the failure on:
/// the impulse is the trapezoidal integral of the sampled normal force, Vval that of the
/// sampled orbit (metrics::vval), and RDQ uses the lever-rule share of the rotor mass.
#[test]
fn run_severity_figures_are_those_of_the_sampled_record() {
    use bbsim_core::io::overrides::apply_overrides;
    use bbsim_core::metrics::vval;
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &["event.end_time=1.4".into()]).unwrap();
    let model = parse_model(&text, "thesis_rig").unwrap();
    let (masses, _) = model.bearing_mass_shares();
    assert!((masses.iter().sum::<f64>() - model.rotor.total_mass()).abs() < 1e-12);
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let (tc, fc, xc, yc) =
        (column(&ch, "t_s"), column(&ch, "bb1_normal_force_n"), column(&ch, "bb1_x_m"), column(&ch, "bb1_y_m"));
    let mut rec: Vec<[f64; 4]> = Vec::new();
    let s = sim.run(|v| rec.push([v[tc], v[fc], v[xc], v[yc]]), |_, _| {}).unwrap();
    let drop: Vec<[f64; 4]> = rec.into_iter().filter(|r| r[0] >= 1.0 - 1e-12).collect();
    assert_eq!(drop.len(), 4001, "samples from the failure at 1 s to 1.4 s");
    let impulse: f64 = drop.windows(2).map(|w| 0.5 * (w[0][1] + w[1][1]) * (w[1][0] - w[0][0])).sum();
    let sv = s.bearings[0].severity.as_ref().unwrap();
    assert!((sv.impulse_n_s.unwrap() - impulse).abs() <= 1e-9 * impulse, "{} vs {impulse}", sv.impulse_n_s.unwrap());
    assert!((sv.impulse_per_second_n.unwrap() - impulse / 0.4).abs() <= 1e-6 * impulse);
    let x: Vec<f64> = drop.iter().map(|r| r[2]).collect();
    let y: Vec<f64> = drop.iter().map(|r| r[3]).collect();
    assert_eq!(sv.vval, vval(&x, &y, 290e-6, 10_000.0, 1000));
    assert!(sv.vvala.short_record, "0.4 s is shorter than the 6 s Vvala window");
    let rdq = sv.rdq.unwrap();
    assert!(rdq.rdq.is_finite() && rdq.rdq > 0.0 && (0.0..=1000.0).contains(&rdq.bouncing_factor));
    assert_eq!(s.bearings[0].rdq_mass_kg, masses[0]);
}
