//! The AMB failure modes of Table 8 (issue 6): each mode's first effect, one AMB failing while
//! the other works, and mode 13 as the existing all-off drop.

use bbsim_core::io::overrides::apply_overrides;
use bbsim_core::io::parse_model;
use bbsim_core::model::amb::{derivatives, AmbParams, AmbState, FailureMode, SensorSignal};
use bbsim_core::simulation::Simulation;

/// The derivatives of a levitated AMB (bias currents, zero error) with the rotor 50 µm off
/// centre in x and −30 µm in y, in mode `m`.
fn first_effect(m: u8) -> (AmbState, AmbState, AmbParams) {
    let p = AmbParams::thesis_rig();
    let s = AmbState::levitated(&p);
    let mut d = AmbState::default();
    let (x, y) = (50e-6, -30e-6);
    derivatives(&p, &s, FailureMode::new(m).unwrap().switches(), [x, y], [0.0; 2], [x, y], &mut d);
    let mut normal = AmbState::default();
    derivatives(&p, &s, FailureMode::new(13).unwrap().switches(), [x, y], [0.0; 2], [x, y], &mut normal);
    (d, normal, p)
}

#[test]
fn sensor_modes_read_full_scale_or_zero() {
    use SensorSignal::{FullScale, Normal, Zero};
    let expect = [
        (1, [Normal, FullScale]),
        (2, [FullScale, Normal]),
        (3, [FullScale, FullScale]),
        (4, [Normal, Zero]),
        (5, [Zero, Normal]),
        (6, [Zero, Zero]),
    ];
    for (m, sensors) in expect {
        let sw = FailureMode::new(m).unwrap().switches();
        assert_eq!(sw.sensors, sensors, "mode {m}");
        assert!(sw.controller_on && sw.bias_on && !sw.all_off(), "mode {m}: the controller keeps acting");
        // the controller integrates what it sees: e = −reading
        let (d, _, p) = first_effect(m);
        let seen = |s: SensorSignal, truth: f64| match s {
            Normal => truth,
            FullScale => p.sensor_range,
            Zero => 0.0,
        };
        assert_eq!(d.x.integral, -seen(sensors[0], 50e-6), "mode {m}, x");
        assert_eq!(d.y.integral, -seen(sensors[1], -30e-6), "mode {m}, y");
    }
}

/// Amplifier modes: a disabled coil's current only decays through L/R; the others follow
/// their references.
#[test]
fn amplifier_modes_switch_off_their_coils() {
    // (mode, which of [x upper, x lower, y upper, y lower] are off)
    let expect = [
        (7, [false, true, false, false]),
        (8, [true, true, false, false]),
        (9, [false, false, true, false]),
        (10, [false, false, true, true]),
        (13, [true, true, true, true]),
    ];
    for (m, off) in expect {
        let (d, _, p) = first_effect(m);
        let s = AmbState::levitated(&p);
        let decay = p.coil_resistance / p.coil_inductance;
        let rates = [d.x.i_upper, d.x.i_lower, d.y.i_upper, d.y.i_lower];
        let currents = [s.x.i_upper, s.x.i_lower, s.y.i_upper, s.y.i_lower];
        for k in 0..4 {
            if off[k] {
                assert!((rates[k] + decay * currents[k]).abs() < 1e-12, "mode {m}, coil {k}: decays");
            } else {
                assert!((rates[k] + decay * currents[k]).abs() > 1.0, "mode {m}, coil {k}: driven, not decaying");
            }
        }
    }
}

/// Mode 11 (no bias) and 12 (no control current, bias on).
#[test]
fn bias_and_control_modes() {
    let p = AmbParams::thesis_rig();
    let wa = 2.0 * std::f64::consts::PI * p.amplifier_bandwidth;
    let s = AmbState::levitated(&p);
    // mode 12: both coils of both axes held at the bias, whatever the error
    let (d, _, _) = first_effect(12);
    for (rate, i) in [(d.x.i_upper, s.x.i_upper), (d.x.i_lower, s.x.i_lower), (d.y.i_upper, s.y.i_upper)] {
        assert!((rate - wa * (p.bias_current - i)).abs() < 1e-9, "mode 12: reference is the bias");
    }
    assert_eq!((d.x.integral, d.x.filter), (0.0, 0.0), "mode 12: the controller is held");
    // mode 11: the references lose the bias: the coil on the side the control current
    // does not ask for is driven to zero
    let (d, _, _) = first_effect(11);
    let lowest = [d.x.i_upper + wa * s.x.i_upper, d.x.i_lower + wa * s.x.i_lower];
    assert!(lowest.iter().any(|r| r.abs() < 1e-9), "mode 11: one x coil is driven to zero: {lowest:?}");
}

/// One AMB failing (mode 13 on amb1 only): its coils empty while amb2 keeps its bias and
/// keeps levitating its end; and mode 13 on all AMBs is the default drop, bit for bit.
#[test]
fn one_amb_fails_the_other_keeps_working() {
    let run = |extra: &[&str]| {
        let mut set: Vec<String> =
            vec!["rotor.kind=\"rigid\"".into(), "event.failure_time=0.03".into(), "event.end_time=0.06".into()];
        set.extend(extra.iter().map(|s| s.to_string()));
        let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &set).unwrap();
        let model = parse_model(&text, "rig").unwrap();
        let mut sim = Simulation::new(&model).unwrap();
        let ch = sim.channels();
        let mut last = vec![];
        let s = sim.run(|v| last = v.to_vec(), |_, _| {}).unwrap();
        (s, ch, last)
    };
    let (s1, ch, last) = run(&["event.failure_ambs=[\"amb1\"]"]);
    let col = |n: &str| last[ch.iter().position(|c| c == n).unwrap()];
    for c in ["i_x_upper_a", "i_x_lower_a", "i_y_upper_a", "i_y_lower_a"] {
        assert!(col(&format!("amb1_{c}")).abs() < 1e-3, "amb1 {c} decayed: {}", col(&format!("amb1_{c}")));
    }
    let amb2_total: f64 = ["i_y_upper_a", "i_y_lower_a"].iter().map(|c| col(&format!("amb2_{c}"))).sum();
    assert!(amb2_total > 2.0, "amb2 still carries its bias currents: {amb2_total} A");
    // the rotor end at amb2 stays levitated: bb2 is not touched, bb1 is
    assert!(s1.bearings[0].first_contact_s.is_some() && s1.bearings[1].first_contact_s.is_none());
    let (all_default, _, _) = run(&[]);
    let (all_13, _, _) = run(&["event.failure_mode=13"]);
    assert_eq!(all_default, all_13, "mode 13 is the default drop");
}

#[test]
fn bad_failure_modes_are_model_errors() {
    for (set, expected) in [("event.failure_mode=14", "1 to 13"), ("event.failure_ambs=[\"amb9\"]", "unknown AMB")] {
        let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &[set.into()]).unwrap();
        let e = parse_model(&text, "rig").unwrap_err().to_string();
        assert!(e.contains(expected), "{set}: {e}");
    }
}

/// Sudden unbalance (blade loss) at 50 ms on a levitated rotor: the record is the same, bit for
/// bit, as with a massless "blade" up to 50 ms, and differs after (the orbit grows).
#[test]
fn blade_loss_changes_the_force_at_its_time_and_not_before() {
    let run = |magnitude: &str| {
        let text = apply_overrides(
            bbsim_core::THESIS_RIG_TOML,
            &["rotor.kind=\"rigid\"".into(), "event.end_time=0.1".into(), "event.failure_time=0.099".into()],
        )
        .unwrap()
            + &format!("\n[[unbalance]]\nstation = \"amb1\"\nmagnitude = \"{magnitude}\"\nphase = \"90 deg\"\nstart_time = \"50 ms\"\n");
        let model = parse_model(&text, "rig").unwrap();
        let mut sim = Simulation::new(&model).unwrap();
        let ch = sim.channels();
        let (t, x) = (ch.iter().position(|c| c == "t_s").unwrap(), ch.iter().position(|c| c == "bb1_x_m").unwrap());
        let mut rec = Vec::new();
        sim.run(|v| rec.push((v[t], v[x])), |_, _| {}).unwrap();
        rec
    };
    let (none, lost) = (run("0 g*mm"), run("2000 g*mm"));
    assert_eq!(none.len(), lost.len());
    for (a, b) in none.iter().zip(&lost) {
        if a.0 <= 0.05 {
            assert_eq!(a, b, "before the blade loss at t = {}", a.0);
        }
    }
    let after = |r: &[(f64, f64)]| r.iter().filter(|p| p.0 > 0.08).map(|p| p.1.abs()).fold(0.0, f64::max);
    assert!(after(&lost) > 2.0 * after(&none), "the orbit grows after the loss: {} vs {}", after(&lost), after(&none));
}

/// Load sharing (section 8.2.1): a static load beyond what AMB1 can carry, with the AMBs on
/// and the rotor at rest. AMB1 saturates (its upper coil at the current limit) and the rotor
/// settles on BB1, which carries exactly the excess: at the steady state the AMB and bearing
/// forces of both stations balance the load and the weight (to 1e-3 of the load).
#[test]
fn load_sharing_the_bearing_carries_the_excess() {
    let text = apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &[
            "rotor.kind=\"rigid\"".into(),
            "event.drop_speed=0".into(),
            "event.end_time=1.0".into(),
            "event.failure_time=0.999".into(),
        ],
    )
    .unwrap()
    .replace("failure_time = 0.999", "never_fail = true")
        + "\n[[loads]]\nstation = \"amb1\"\nforce = [0, \"-2000 N\"]\n";
    let model = parse_model(&text, "rig").unwrap();
    let weight = model.rotor.total_mass() * 9.81;
    let limit = match &model.ambs[0].model {
        bbsim_core::model::amb::AmbModel::Controller(p) => p.current_limit,
        _ => unreachable!(),
    };
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let iu = ch.iter().position(|c| c == "amb1_i_y_upper_a").unwrap();
    let mut last = vec![];
    let s = sim.run(|v| last = v.to_vec(), |_, _| {}).unwrap();
    assert!((last[iu] - limit).abs() < 1e-6 * limit, "AMB1 saturated: {} A of {limit}", last[iu]);
    let (b1, b2) = (s.bearings[0].load_sharing.as_ref().unwrap(), s.bearings[1].load_sharing.as_ref().unwrap());
    assert_eq!((b1.amb.as_str(), b2.amb.as_str()), ("amb1", "amb2"));
    assert!(b1.bb_final_n[1] > 100.0, "BB1 carries load: {:?}", b1.bb_final_n);
    let total_y = b1.amb_final_n[1] + b1.bb_final_n[1] + b2.amb_final_n[1] + b2.bb_final_n[1] - 2000.0 - weight;
    assert!(total_y.abs() < 1e-3 * 2000.0, "unbalanced by {total_y} N: {b1:?} {b2:?}");
    // and the saturated AMB1 gives less than the load: the bearing takes the rest
    assert!(b1.amb_final_n[1] < 2000.0 && b1.amb_peak_n >= b1.amb_final_n[1].abs());
}
