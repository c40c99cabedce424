//! The thermal network of the backup bearings (issue 24) in whole runs: its heat against the
//! closed form of a race spun up by a journal at constant speed, the drop unchanged by it, and
//! its model-file keys.

use bbsim_core::io::parse_model;
use bbsim_core::simulation::Simulation;
use bbsim_core::units::RPM;

mod common;
use common::point_rotor;

/// A point rotor held at `rpm` by the drive, dropped from the centre into `bb1` (no AMBs), its
/// race free of drag, the contact undamped and without whirl slip: all the heat is friction.
fn spin_up(rpm: f64, end: f64) -> String {
    spin_up_with(rpm, end, 0.2)
}

/// [`spin_up`] with the friction coefficient `mu`.
fn spin_up_with(rpm: f64, end: f64, mu: f64) -> String {
    point_rotor(&format!(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "100 um"
stiffness = "1e8 N/m"
damping = 0
friction = {mu}
whirl_slip = false
race_drag = "none"
thermal = "thesis"
[drive]
speed = "{rpm} rpm"
[event]
end_time = "{end} s"
"#
    ))
}

/// Heat of a race spun up by friction from a journal at constant Ω, with no drag and no
/// damping: J·ω̇ = F·R_r, so ∫F dt = J·ω/R_r and the slip heat ∫F·(Ω·R_j − ω·R_r) dt is
/// Ω·(R_j/R_r)·J·ω − ½·J·ω² for the race speed ω reached (½·J·ω_lock² once the race rolls).
/// The heat is integrated by the drop's own stages, as ω is: 2e-5, a few times the relative
/// tolerance 5e-6 the race speed is held to (measured 2e-6; the trapezoidal rule on the steps'
/// end points missed by 2e-3).
#[test]
fn spin_up_heat_is_the_closed_form() {
    let model = parse_model(&spin_up(3000.0, 0.6), "spin-up").unwrap();
    let bb = &model.backup_bearings[0].1;
    let (j, rj, rr) = (bb.race_inertia, bb.contact.journal_radius, bb.contact.race_radius);
    let mut sim = Simulation::new(&model).unwrap();
    let s = sim.run(|_| {}, |_, _| {}).unwrap();
    let f = s.figures();
    let omega = f.value("bb1_final_race_speed_rpm").unwrap() * RPM;
    let spin = 3000.0 * RPM;
    let want = spin * rj / rr * j * omega - 0.5 * j * omega * omega;
    let heat = f.value("bb1_heat_j").unwrap();
    assert!(omega > 0.5 * spin * rj / rr, "the race spun up: {} rpm", omega / RPM);
    assert!((heat - want).abs() < 2e-5 * want, "heat {heat} J against the closed form {want} J");
    // what the network did not lose it stores: the loss is small and not negative
    let lost = f.value("bb1_heat_lost_j").unwrap();
    assert!(lost >= 0.0 && lost < 0.01 * heat, "lost {lost} J of {heat} J");
}

/// Once the race rolls with the journal, ω = Ω·R_j/R_r, the slip heat is the kinetic energy
/// it gained, ½·J·ω², whatever μ is (μ sets only how fast it gets there: 77 ms at μ = 0.1, 19
/// ms at 0.4). Measured at 0.6 s: the race rolls to 6e-16, the heat is ½·J·ω² to 1.7e-5 (μ 0.1)
/// and 1.0e-5 (μ 0.4), the integrator's tolerance on the heat; held to 1e-4.
#[test]
fn a_race_spun_up_to_rolling_takes_its_kinetic_energy_as_heat_whatever_mu() {
    for mu in [0.1, 0.4] {
        let model = parse_model(&spin_up_with(3000.0, 0.6, mu), "spin-up").unwrap();
        let bb = &model.backup_bearings[0].1;
        let lock = 3000.0 * RPM * bb.contact.journal_radius / bb.contact.race_radius;
        let mut sim = Simulation::new(&model).unwrap();
        let f = sim.run(|_| {}, |_, _| {}).unwrap().figures();
        let omega = f.value("bb1_final_race_speed_rpm").unwrap() * RPM;
        assert!((omega / lock - 1.0).abs() < 1e-4, "μ {mu}: the race at {omega} rad/s, rolling at {lock}");
        let want = 0.5 * bb.race_inertia * lock * lock;
        let heat = f.value("bb1_heat_j").unwrap();
        assert!((heat / want - 1.0).abs() < 1e-4, "μ {mu}: heat {heat} J against ½·J·ω² = {want} J");
    }
}

/// Without its growth the network is a one-way pass: the drop with it is the drop without it,
/// bit for bit, in every channel they share and in every figure but the thermal ones.
#[test]
fn the_drop_is_unchanged_by_the_network() {
    let base =
        bbsim_core::io::overrides::apply_overrides(bbsim_core::THESIS_RIG_TOML, &["event.end_time=\"1.3 s\"".into()])
            .unwrap();
    let with =
        bbsim_core::io::overrides::apply_overrides(&base, &["backup_bearings[0].thermal={ growth = false }".into()])
            .unwrap();
    assert_ne!(base, with);
    let run = |text: &str| {
        let mut sim = Simulation::new(&parse_model(text, "rig").unwrap()).unwrap();
        let mut rows = Vec::new();
        let s = sim.run(|r| rows.push(r.to_vec()), |_, _| {}).unwrap();
        (sim.channels(), rows, s)
    };
    let (c0, r0, s0) = run(&base);
    let (c1, r1, s1) = run(&with);
    assert_eq!(s0.stats, s1.stats);
    assert_eq!(r0.len(), r1.len());
    for (k, name) in c0.iter().enumerate() {
        let k1 = c1.iter().position(|c| c == name).unwrap();
        assert!(r0.iter().zip(&r1).all(|(a, b)| a[k].to_bits() == b[k1].to_bits()), "{name} differs");
    }
    let thermal =
        ["heat_j", "heat_lost_j", "max_journal_temp_c", "max_race_temp_c", "min_clearance_m", "max_preload_n"];
    let (f0, f1) = (s0.figures(), s1.figures());
    for e in f1.iter() {
        let name = e.name();
        match f0.get(&name) {
            Some(e0) => assert_eq!(format!("{:?}", e0.value), format!("{:?}", e.value), "{name}"),
            None => assert!(thermal.iter().any(|t| name == format!("bb1_{t}")), "{name} is new"),
        }
    }
    // and the rig warms: a little, in the bouncing of the first 0.3 s
    let heat = f1.value("bb1_heat_j").unwrap();
    assert!(heat > 0.0 && f1.value("bb1_max_race_temp_c").unwrap() > 20.0, "{heat} J");
}

/// The `thermal` key: a word or a table of overrides, each problem at its key path.
#[test]
fn thermal_keys_are_read_and_checked() {
    let rig = |thermal: &str| {
        bbsim_core::io::overrides::apply_overrides(
            bbsim_core::THESIS_RIG_TOML,
            &[format!("backup_bearings[0].thermal={thermal}")],
        )
        .unwrap()
    };
    let m = parse_model(&rig("\"none\""), "rig").unwrap();
    assert!(m.backup_bearings[0].1.thermal.is_none());
    let m = parse_model(&rig("{ ambient = \"40 °C\", capacity = { housing = \"900 J/K\" } }"), "rig").unwrap();
    let p = m.backup_bearings[0].1.thermal.clone().unwrap();
    assert!((p.ambient - 313.15).abs() < 1e-9 && p.initial.iter().all(|t| (t - 313.15).abs() < 1e-9), "{}", p.ambient);
    assert_eq!(p.capacity[bbsim_core::thermal::Node::Housing as usize], 900.0);
    for (bad, path, says) in [
        ("\"hot\"", "backup_bearings[0].thermal", "thesis"),
        ("{ capacity = { housing = \"900 W\" } }", "backup_bearings[0].thermal.capacity.housing", "heat capacity"),
        ("{ capacity = { housing = -1 } }", "backup_bearings[0].thermal.capacity.housing", "heat capacity"),
        ("{ journal_share = 1.5 }", "backup_bearings[0].thermal.journal_share", "fraction"),
        (
            "{ conductance = { journal_rotr = 1 } }",
            "backup_bearings[0].thermal.conductance.journal_rotr",
            "journal_rotor",
        ),
        ("{ ambient = \"-300 °C\" }", "backup_bearings[0].thermal.ambient", "temperature"),
    ] {
        let errors = parse_model(&rig(bad), "rig").expect_err(bad);
        let text = errors.to_string();
        assert!(text.contains(path) && text.contains(says), "{bad}: {text}");
    }
}

/// A point rotor at rest dropped into `bb1` (no AMBs, no spin), its network `thermal`.
fn resting(thermal: &str) -> String {
    point_rotor(&format!(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "100 um"
stiffness = "1e8 N/m"
damping = "2000 N*s/m"
friction = 0.2
race_drag = "none"
thermal = {thermal}
[event]
drop_speed = "0 rpm"
end_time = "0.3 s"
"#
    ))
}

/// Uniform heating scales every length by 1 + α·ΔT, so the clearance grows by α·ΔT·c and the pair's radial interference, α·ΔT·(r_i + D_w − r_o), is nil (r_o − r_i = D_w): the
/// rig's network started 50 K above its ambient gives that clearance at t = 0 and its preload
/// unchanged, to rounding (1e-12 relative). And the contact law sees the grown clearance: a rotor
/// at rest sits lower by it, to 1 % of Δc (its penetration m·g/K is the same in both; the
/// clearance moves by a few nm as the network cools unevenly, and the rotor follows it).
#[test]
fn uniform_heating_grows_the_clearance_by_alpha_dt() {
    let text = bbsim_core::io::overrides::apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &[
            "event.end_time=\"0.01 s\"".into(),
            "event.failure_time=\"0.005 s\"".into(),
            "backup_bearings[0].thermal={ initial = \"70 °C\" }".into(),
        ],
    )
    .unwrap();
    let model = parse_model(&text, "rig").unwrap();
    let bb = &model.backup_bearings[0].1;
    let p = bb.thermal.clone().unwrap();
    let want = p.growth.expansion * 50.0 * bb.contact.clearance;
    let mut sim = Simulation::new(&model).unwrap();
    // the contact sees the warm clearance from the start, before any step
    let seen = sim.system.bearings[0].contact.clearance;
    assert!((seen - bb.contact.clearance - want).abs() < 1e-12 * bb.contact.clearance, "at t = 0: {seen}");
    let ch = sim.channels();
    let mut rows = Vec::new();
    let s = sim.run(|r| rows.push(r.to_vec()), |_, _| {}).unwrap();
    let c = rows[0][common::column(&ch, "bb1_clearance_m")];
    assert!(
        (c - bb.contact.clearance - want).abs() < 1e-12 * bb.contact.clearance,
        "Δc {} against {want}",
        c - bb.contact.clearance
    );
    let preload = rows[0][common::column(&ch, "bb1_preload_n")];
    assert!((preload - 100.0).abs() < 1e-9, "preload {preload} N");
    let max_preload = s.figures().value("bb1_max_preload_n").unwrap();
    assert!(max_preload >= preload && max_preload < 100.01, "max preload {max_preload} N"); // the network cools unevenly

    // the contact sees it
    let rest = |thermal: &str| {
        let mut sim = Simulation::new(&parse_model(&resting(thermal), "rest").unwrap()).unwrap();
        let ch = sim.channels();
        let mut last = Vec::new();
        sim.run(|r| last = r.to_vec(), |_, _| {}).unwrap();
        let (x, y) = (last[common::column(&ch, "bb1_x_m")], last[common::column(&ch, "bb1_y_m")]);
        ((x * x + y * y).sqrt(), last[common::column(&ch, "bb1_clearance_m")])
    };
    let (cold, c_cold) = rest("\"thesis\"");
    let (hot, c_hot) = rest("{ initial = \"70 °C\" }");
    // the impacts' damping heat grows both a little (6.5 pm), the 50 K by 57.5 nm
    let dc = c_hot - c_cold;
    assert!(dc > 0.99 * 50.0 * 11.5e-6 * 100e-6 && c_cold > 100e-6, "Δc {dc}, {c_cold}");
    assert!((hot - cold - dc).abs() < 0.01 * dc, "the rotor sits {} m lower, Δc {dc} m", hot - cold);
}

/// A drop that starts with a warm rotor (a campaign's, after the spin-up) sees a smaller
/// clearance, and its severity figures read the rotor's position against that clearance, not
/// the cold one: the rig's BB1 with its journal layer and rotor section 120 K above the races
/// (Δc = −α·R_j·120 K, −16.8 µm of 290 µm, more than the contact's 10 µm penetration) keeps an RDQ of
/// the cold drop's order, where against the cold clearance RDQ's force (5.5) would be nil
/// (measured on the compressor's campaign: RDQ 0 instead of 8 000 before the fix).
#[test]
fn the_figures_read_the_position_against_the_grown_clearance() {
    let text = bbsim_core::io::overrides::apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &["event.end_time=\"1.4 s\"".into(), "backup_bearings[0].thermal=\"thesis\"".into()],
    )
    .unwrap();
    let cold = parse_model(&text, "rig").unwrap();
    let mut warm = cold.clone();
    let p = warm.backup_bearings[0].1.thermal.as_mut().unwrap();
    for n in [bbsim_core::thermal::Node::Journal, bbsim_core::thermal::Node::Rotor] {
        p.initial[n as usize] += 120.0;
    }
    let (c0, r) = (cold.backup_bearings[0].1.contact.clearance, cold.backup_bearings[0].1.contact.journal_radius);
    let dc = Simulation::new(&warm).unwrap().system.bearings[0].contact.clearance - c0;
    assert!((dc + 11.5e-6 * r * 120.0).abs() < 1e-3 * dc.abs(), "Δc {dc} m");
    let rdq = |m: &bbsim_core::Model| {
        let s = Simulation::new(m).unwrap().run(|_| {}, |_, _| {}).unwrap();
        (s.figures().value("bb1_rdq").unwrap(), s.figures().value("bb1_max_penetration_m").unwrap())
    };
    let ((rdq_cold, _), (rdq_warm, pen)) = (rdq(&cold), rdq(&warm));
    assert!(pen < -dc, "the penetration {pen} m stays inside the clearance's change {dc} m");
    assert!(rdq_cold > 1.0 && rdq_warm > 0.3 * rdq_cold && rdq_warm < 3.0 * rdq_cold, "RDQ {rdq_warm} warm, {rdq_cold} cold");
}

/// A clearance the growth closes is a seizure: the run stops with it, at its time and bearing,
/// as [`SimError::Stopped`], not as a divergence. A journal layer of 10 mJ/K that takes all the
/// friction heat, cut from the rotor, with α = 1e-4 1/K over the whole section: 8 K close the
/// 10 µm.
#[test]
fn a_closed_clearance_is_a_seizure() {
    let text = spin_up(3000.0, 0.6).replace("clearance = \"100 um\"", "clearance = \"10 um\"").replace(
        "thermal = \"thesis\"",
        "thermal = { journal_share = 1, capacity = { journal = \"0.01 J/K\" }, conductance = { journal_rotor = 0 }, \
             growth = { expansion = \"1e-4 1/K\", layer_share = 1 } }",
    );
    let mut sim = Simulation::new(&parse_model(&text, "seizing").unwrap()).unwrap();
    let ch = sim.channels();
    let mut rows = Vec::new();
    let (summary, error) = sim.run_partial(|r| rows.push(r.to_vec()), |_, _| {});
    match error {
        Some(bbsim_core::simulation::SimError::Stopped { t, owner, reason }) => {
            assert!(t > 0.0 && t < 0.6, "at {t} s");
            assert!(owner.contains("bb1") && reason.contains("bb1 seized"), "{owner}: {reason}");
            let text = bbsim_core::simulation::SimError::Stopped { t, owner, reason }.to_string();
            assert!(text.contains("stopped the run at t ="), "{text}");
        }
        other => panic!("expected a seizure, got {other:?}"),
    }
    // the output up to it is kept, the clearance closing to it
    let c = common::column(&ch, "bb1_clearance_m");
    let closing: Vec<f64> = rows.iter().map(|r| r[c]).collect();
    assert!(
        rows.len() > 10 && (closing[0] - 10e-6).abs() < 1e-18 && closing.windows(2).all(|w| w[1] <= w[0]),
        "{closing:?}"
    );
    assert!(*closing.last().unwrap() < 0.8 * 10e-6, "{closing:?}");
    assert!(summary.figures().value("bb1_min_clearance_m").unwrap() <= 0.0);
}

/// The energy of a whole drop: a rigid rotor spinning at 1 000 r/min dropped from the centre
/// through 1 mm into `bb1` (at its centre of mass: no tilt), with windage, friction, contact
/// damping, the Palmgren race drag and whirl slip. The spin and gravity energy it loses is
/// the windage's work, the heat the network takes (friction, damping, race drag), the race's
/// kinetic energy, and what the rotor keeps (its lateral kinetic energy, the contact's
/// spring energy) at the end. Of the 2.44 J lost (2.39 J of spin, 0.054 J of height): windage
/// 2.06 J, heat 0.29 J, race 0.076 J, lateral 0.012 J, spring 3e-5 J. Measured residual
/// 4.4e-5 J (2e-5 of the loss: the lateral speed differenced over the last sample interval, the
/// integrator's rtol 5e-6); held to 2e-4 J, so that leaving out any term but the spring's fails.
#[test]
fn the_energy_of_a_drop_balances() {
    let text = point_rotor(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "1 mm"
stiffness = "1e8 N/m"
damping = "2000 N*s/m"
friction = 0.2
thermal = { growth = false }
[event]
drop_speed = "1000 rpm"
end_time = "1 s"
"#,
    );
    let model = parse_model(&text, "energy").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let mut rows = Vec::new();
    let s = sim.run(|r| rows.push(r.to_vec()), |_, _| {}).unwrap();
    let f = s.figures();
    let col = |n: &str| common::column(&ch, n);
    let (ip, m) = (model.rotor.polar_inertia(), model.rotor.total_mass());
    let g = -model.gravity[1];
    let bb = &model.backup_bearings[0].1;
    let (w0, w1) = (1000.0 * RPM, rows.last().unwrap()[col("rotor_speed_rpm")] * RPM);
    let spin = 0.5 * ip * (w0 * w0 - w1 * w1);
    // the windage's work, −∫τ·Ω dt, by the trapezoidal rule on the 10 kHz samples (τ smooth in
    // Ω, Ω smooth between impacts: 1e-7 of it)
    let power = |r: &Vec<f64>| {
        let w = r[col("rotor_speed_rpm")] * RPM;
        -model.rotor_drag.torque(ip, w).torque * w
    };
    let windage: f64 = rows.windows(2).map(|p| 0.5 * (power(&p[0]) + power(&p[1])) * (p[1][0] - p[0][0])).sum();
    let last = rows.last().unwrap();
    let before = &rows[rows.len() - 2];
    let gravity = -m * g * last[col("bb1_y_m")];
    let dt = last[0] - before[0];
    let (vx, vy) = ((last[col("bb1_x_m")] - before[col("bb1_x_m")]) / dt, (last[col("bb1_y_m")] - before[col("bb1_y_m")]) / dt);
    let lateral = 0.5 * m * (vx * vx + vy * vy);
    let spring = 0.5 * bb.contact.stiffness * last[col("bb1_penetration_m")].max(0.0).powi(2);
    let race = 0.5 * bb.race_inertia * (f.value("bb1_final_race_speed_rpm").unwrap() * RPM).powi(2);
    let heat = f.value("bb1_heat_j").unwrap();
    let lost = spin + gravity;
    let accounted = windage + heat + race + lateral + spring;
    let terms = [("windage", windage), ("heat", heat), ("race", race), ("lateral", lateral), ("gravity", gravity)];
    assert!(
        (lost - accounted).abs() < 2e-4,
        "lost {lost} J, accounted {accounted} J: {terms:?}, spin {spin}, spring {spring}"
    );
    for (name, t) in terms {
        assert!(t > 1e-3, "{name} {t} J: each term is above the tolerance");
    }
}
