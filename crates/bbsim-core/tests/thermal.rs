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
    point_rotor(&format!(
        r#"[[backup_bearings]]
name = "bb1"
clearance = "100 um"
stiffness = "1e8 N/m"
damping = 0
friction = 0.2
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

/// The network is a one-way pass: the drop with it is the drop without it, bit for bit, in every
/// channel they share and in every figure but the thermal ones.
#[test]
fn the_drop_is_unchanged_by_the_network() {
    let base =
        bbsim_core::io::overrides::apply_overrides(bbsim_core::THESIS_RIG_TOML, &["event.end_time=\"1.3 s\"".into()])
            .unwrap();
    let with =
        bbsim_core::io::overrides::apply_overrides(&base, &["backup_bearings[0].thermal=\"thesis\"".into()]).unwrap();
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
    let thermal = ["heat_j", "heat_lost_j", "max_journal_temp_c", "max_race_temp_c"];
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
    assert!((p.ambient - 313.15).abs() < 1e-9 && (p.initial - 313.15).abs() < 1e-9, "{}", p.ambient);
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
