//! The run loop and the sub-model contract: what a state is called in an error, why a run
//! stopped, the record across the failure instant, the solver's step bounds.

use bbsim_core::io::{overrides::apply_overrides, parse_model};
use bbsim_core::simulation::{SimError, Simulation};

mod common;
use common::{column, point_rotor};

fn rig(sets: &[&str]) -> bbsim_core::model::Model {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets).unwrap();
    parse_model(&text, "rig").unwrap()
}

/// Every state of the thesis rig belongs to one sub-model, named as an error names it, and
/// the sub-models' states tile the state vector after the rotor's q and q̇ without a gap.
#[test]
fn every_state_has_an_owner() {
    let sim = Simulation::new(&rig(&[])).unwrap();
    let sys = &sim.system;
    let n = sys.rotor.n;
    assert_eq!(sys.state_owner(0), "the rotor");
    assert_eq!(sys.state_owner(2 * n - 1), "the rotor");
    assert_eq!(sys.state_owner(2 * n), "the rotor speed");
    let bb = &sys.bearings[1];
    assert_eq!(sys.state_owner(bb.states.race), "backup bearing bb2 (race)");
    assert_eq!(sys.state_owner(bb.states.housing_velocity[1]), "backup bearing bb2 (housing)");
    assert_eq!(sys.state_owner(sys.ambs[0].states.start), "AMB amb1");
    let mut next = 2 * n;
    for m in sys.submodels() {
        let r = m.states();
        if !r.is_empty() {
            assert_eq!(r.start, next, "{} starts at {}, expected {next}", m.label(), r.start);
            next = r.end;
        }
    }
    assert_eq!(next, sys.dim_states());
    // the channels are named and filled by the same calls: one name per value
    let mut row = Vec::new();
    let mut sim = Simulation::new(&rig(&["event.end_time=\"1 ms\"", "event.failure_time=\"0.5 ms\""])).unwrap();
    let names = sim.channels();
    sim.run(|r| row = r.to_vec(), |_, _| {}).unwrap();
    assert_eq!(names.len(), row.len());
    assert_eq!(names[..2], ["t_s", "rotor_speed_rpm"]);
}

/// A delevitation-angle failure: the samples after the located instant come from the
/// failed equations (the motor lets go: the speed falls at once), none from the levitated
/// step that straddled it.
#[test]
fn the_record_after_an_angle_failure_is_the_failed_trajectory() {
    let text = apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &[
            "event.failure_angle=\"120 deg\"".into(),
            "event.failure_bearing=\"bb1\"".into(),
            "event.failure_not_before=\"0.5 s\"".into(),
            "event.end_time=\"0.52 s\"".into(),
        ],
    )
    .unwrap()
    .replace("failure_time = \"1 s\"\n", "");
    let model = parse_model(&text, "angle").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let mut rows = Vec::new();
    let s = sim.run(|r| rows.push(r.to_vec()), |_, _| {}).unwrap();
    let tf = s.failure_s.expect("the AMBs fail at the angle");
    assert!(tf > 0.5 && tf < 0.52, "failure at {tf} s");
    let (t, speed) = (column(&ch, "t_s"), column(&ch, "rotor_speed_rpm"));
    // held to rounding (1e-9 rpm) before; after, the friction and drag take ~1e-3 rpm within
    // the first 0.1 ms sample (10 kHz) and more later (the old loop recorded levitated samples
    // at the rig's exact 4119 rpm up to the end of the straddling step)
    let drop_speed = 4119.0;
    for r in &rows {
        if r[t] <= tf {
            assert!((r[speed] - drop_speed).abs() < 1e-9, "held by the motor: {} rpm at t = {}", r[speed], r[t]);
        } else {
            assert!(r[speed] < drop_speed - 1e-4, "coasting from the failure on: {} rpm at t = {}", r[speed], r[t]);
        }
    }
}

/// The integrator stuck with a finite state is reported as stuck (with the time and the
/// step), not as a divergence in the rotor. A smallest step just under the largest leaves the
/// controller no room: the levitated AMBs' first steps are already shorter.
#[test]
fn a_stuck_integrator_is_reported_as_stuck() {
    let model = rig(&[
        "solver.method=\"dopri5\"",
        "solver.max_step=\"0.2 ms\"",
        "solver.min_step=\"0.15 ms\"",
        "solver.initial_step=\"0.2 ms\"",
        "event.end_time=\"0.1 s\"",
        "event.failure_time=\"0.05 s\"",
    ]);
    assert_eq!((model.solver.min_step, model.solver.initial_step), (1.5e-4, 2e-4));
    let mut sim = Simulation::new(&model).unwrap();
    match sim.run(|_| {}, |_, _| {}) {
        Err(e @ SimError::StepTooSmall { t, h }) => {
            assert!((0.0..0.1).contains(&t) && h < 1.5e-4, "stuck at {t} s with h = {h} s");
            assert!(e.to_string().contains("stuck"), "{e}");
        }
        other => panic!("expected StepTooSmall, got {other:?}"),
    }
}

/// A model without backup bearings is refused by name, and a contact far too soft for the
/// loads stops the run with the bearing, the time and the depth: when the rotor has gone
/// deeper than its journal radius (it has passed through the bearing), not at the clearance.
#[test]
fn setup_and_penetration_errors_say_what_and_where() {
    let text = point_rotor("[event]\ndrop_speed = 0\nend_time = \"10 ms\"\n");
    let model = parse_model(&text, "none").unwrap();
    assert!(matches!(Simulation::new(&model), Err(SimError::NoBackupBearings)));
    // the softest plausible contact, 1e3 N/m, under a 5.55 kg rotor: its static depth Mg/K is
    // 54 mm, beyond the 12.21 mm journal radius
    let text = point_rotor(
        "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"100 um\"\nstiffness = \"1e3 N/m\"\ndamping = 0\n\
         [event]\ndrop_speed = 0\nend_time = \"500 ms\"\n",
    );
    let model = parse_model(&text, "soft").unwrap();
    let mass = model.rotor.total_mass();
    let mut sim = Simulation::new(&model).unwrap();
    match sim.run(|_| {}, |_, _| {}) {
        Err(SimError::Penetration { t, bearing, depth_m, journal_radius_m }) => {
            // free fall through the clearance c, then x(τ) = (g/ω²)(1 − cos ωτ) + (v₁/ω) sin ωτ
            // on the contact spring (ω² = K/M, v₁ = √(2gc)) until x reaches the journal radius
            let (g, c, r): (f64, f64, f64) = (9.81, 100e-6, 12.21e-3);
            let (w, v1) = ((1e3 / mass).sqrt(), (2.0 * g * c).sqrt());
            let x = |tau: f64| g / (w * w) * (1.0 - (w * tau).cos()) + v1 / w * (w * tau).sin();
            let (mut lo, mut hi) = (0.0, std::f64::consts::PI / w);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if x(mid) < r {
                    lo = mid
                } else {
                    hi = mid
                }
            }
            let expected = (2.0 * c / g).sqrt() + lo;
            assert!(bearing == "bb1" && (journal_radius_m - r).abs() < 1e-15, "{bearing}, {journal_radius_m} m");
            // the check runs at step ends: within one step (≤ 1 ms here) after the crossing
            assert!(
                depth_m > r && t >= expected - 1e-6 && t < expected + 1e-3,
                "{t} s (expected {expected} s), {depth_m} m"
            );
        }
        other => panic!("expected Penetration, got {other:?}"),
    }
}

/// A deep but bounded penetration is not an error: a rotor dropped onto a soft contact, to
/// rest 3.4 mm deep in a 100 µm clearance (1.6e4 N/m under 5.55 kg), runs to its end, and the
/// summary warns of the depth at the key to change.
#[test]
fn a_deep_bounded_penetration_is_a_warning_not_an_error() {
    let text = point_rotor(
        "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"100 um\"\nstiffness = \"1.6e4 N/m\"\ndamping = 200\n\
         [event]\ndrop_speed = 0\nend_time = \"300 ms\"\n",
    );
    let model = parse_model(&text, "soft").unwrap();
    let depth = model.rotor.total_mass() * 9.81 / 1.6e4;
    let s = Simulation::new(&model).unwrap().run(|_| {}, |_, _| {}).unwrap();
    assert!((s.simulated_s - 0.3).abs() < 1e-12);
    // the first bounce overshoots the static depth (damping ratio 0.34): between 1× and 2×
    let d = s.part_value("bb1", &bbsim_core::simulation::MAX_PENETRATION).unwrap();
    assert!(d > depth && d < 2.0 * depth, "{d} m against {depth} m static");
    let w: Vec<_> = s.warnings.iter().filter(|w| w.code == "deep-penetration").collect();
    assert_eq!(w.len(), 1, "{:?}", s.warnings);
    assert_eq!(w[0].key.as_deref(), Some("backup_bearings[0].stiffness"));
}

/// What holds at t = 0 holds before the first step: a failure at 0 is at 0 (the first sample
/// already has the motor released), and a rotor starting in contact has its first contact
/// at 0 (no onset root would ever find it).
#[test]
fn a_failure_and_a_contact_at_t_zero_are_at_t_zero() {
    let mut sim = Simulation::new(&rig(&["event.failure_time=0", "event.end_time=\"5 ms\""])).unwrap();
    let s = sim.run(|_| {}, |_, _| {}).unwrap();
    assert_eq!(s.failure_s, Some(0.0));
    // a rotor resting 1 µm deep in its bearing at the start, no AMBs
    let text = point_rotor(
        "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"100 um\"\nstiffness = \"1e8 N/m\"\ndamping = 2000\n\
         [event]\ndrop_speed = 0\nend_time = \"5 ms\"\ninitial_position = [0, \"-101 um\"]\n",
    );
    let mut sim = Simulation::new(&parse_model(&text, "resting").unwrap()).unwrap();
    let s = sim.run(|_| {}, |_, _| {}).unwrap();
    assert_eq!(s.bearings[0].first_contact_s, Some(0.0), "{:?}", s.bearings[0]);
}

/// A run told to stop ends there like a run cut short, typed as interrupted (not a fault of the
/// model), with the `cut-short` warning; its samples are the start of the uninterrupted run's,
/// bit for bit, and a run never told to stop is that run.
#[test]
fn an_interrupted_run_stops_cleanly_where_it_was_told() {
    let model = rig(&["event.end_time=\"1.05 s\""]);
    let mut full = Vec::new();
    let whole = Simulation::new(&model).unwrap().run(|r| full.push(r.to_vec()), |_, _| {}).unwrap();
    let mut never = Vec::new();
    let (same, none) =
        Simulation::new(&model).unwrap().run_interruptible(|r| never.push(r.to_vec()), |_, _| {}, || false);
    assert!(none.is_none() && never == full && same.stats.accepted == whole.stats.accepted);
    let (mut part, mut steps) = (Vec::new(), 0);
    let (summary, error) = Simulation::new(&model).unwrap().run_interruptible(
        |r| part.push(r.to_vec()),
        |_, _| {},
        || {
            steps += 1;
            steps == 500
        },
    );
    match error {
        Some(e @ SimError::Interrupted { t }) => {
            assert!(t > 0.0 && t < 1.05 && (t - summary.simulated_s).abs() < 1e-12, "{t} s, {summary:?}");
            assert!(e.to_string().contains("interrupted"), "{e}");
        }
        other => panic!("expected Interrupted, got {other:?}"),
    }
    assert_eq!(summary.stats.accepted, 500);
    assert!(summary.warnings.iter().any(|w| w.code == "cut-short"));
    assert!(!part.is_empty() && part.len() < full.len() && part[..] == full[..part.len()]);
}

/// The setup reports its progress as a fraction that only rises, from the start to 1, and
/// reporting it changes nothing: the system is the one `Simulation::new` sets up, bit for bit.
/// A rig cut finer (the modal damping's eigenproblem and sum, then the reduction's) reports
/// from each step; the estimate it splits the work by grows as about DOF³.
#[test]
fn the_setup_reports_a_rising_fraction_and_its_cost_estimate_grows_as_dof_cubed() {
    use bbsim_core::model::rotor::SetupCost;
    use bbsim_core::progress::Progress;
    let model = rig(&["shaft[0].elements=40"]);
    let mut seen = Vec::new();
    let mut record = |f: f64| seen.push(f);
    let sim = Simulation::new_with_progress(&model, &mut Progress::new(&mut record)).unwrap();
    assert!(seen.len() > 10, "{seen:?}");
    assert!(seen.windows(2).all(|w| w[0] <= w[1]), "{seen:?}");
    assert!(seen[0] == 0.0 && *seen.last().unwrap() == 1.0, "{seen:?}");
    let plain = Simulation::new(&model).unwrap();
    assert_eq!(sim.y0, plain.y0);
    assert_eq!(sim.system.rotor.frequencies, plain.system.rotor.frequencies);
    assert_eq!(sim.system.rotor.probe_forces, plain.system.rotor.probe_forces);
    // the estimate: 4 DOF per node, time ∝ about n³, memory ∝ n², modal damping its own part
    let cost = |sets: &[&str]| SetupCost::of(&rig(sets).rotor);
    let (a, b) = (cost(&["shaft[0].elements=40"]), cost(&["shaft[0].elements=240"]));
    assert_eq!((a.dof, b.dof), (4 * (model.rotor.n_nodes()), 4 * (model.rotor.n_nodes() + 200)));
    let ratio = (b.dof as f64 / a.dof as f64).ln();
    assert!(((b.seconds() / a.seconds()).ln() / ratio - 3.3).abs() < 0.1, "{a:?} {b:?}");
    let base = bbsim_core::model::rotor::setup_cost::BASE_BYTES;
    assert!((((b.bytes - base) / (a.bytes - base)).ln() / ratio - 2.0).abs() < 1e-9, "{a:?} {b:?}");
    let mut rotor = rig(&["shaft[0].elements=240"]).rotor;
    rotor.damping = bbsim_core::model::rotor::ShaftDamping::None;
    let undamped = SetupCost::of(&rotor);
    assert!(undamped.damping_eigen_s == 0.0 && undamped.seconds() < 0.5 * b.seconds(), "{undamped:?}");
}
