//! Whole-drop checks of the simulation against closed forms (DESIGN.md §5).

use bbsim_core::io::parse_model;
use bbsim_core::simulation::Simulation;

/// A rigid 5 kg rotor with one backup bearing at its centre of mass (pure translation).
fn point_rotor(extra: &str) -> String {
    format!(
        r#"version = 1
[rotor]
kind = "rigid"
[[materials]]
name = "steel"
youngs_modulus = "211 GPa"
poisson_ratio = 0.3
density = "7810 kg/m^3"
[[shaft]]
length = "100 mm"
outer_diameter = "30 mm"
elements = 2
[[disks]]
node = 1
mass = "5 kg"
polar_inertia = "0.01 kg*m^2"
diametral_inertia = "0.006 kg*m^2"
[[stations]]
name = "bb1"
node = 1
{extra}"#
    )
}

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
    assert!(b.peak_contact_force_n > 5.0 * 9.81, "impacts exceed the weight");
    assert!(s.final_speed_rpm < s.initial_speed_rpm, "friction slows the rotor");
    assert!(b.final_race_speed_rpm > 0.0 && b.final_race_speed_rpm < s.initial_speed_rpm * 12.21 / 12.5 * 1.01);
    assert_eq!(s.samples, 1001);
}
