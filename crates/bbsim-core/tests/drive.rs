//! The drive (issue 13, part 2) and the span of the severity figures (part 3): a prescribed
//! speed is followed exactly whatever the contacts and the AMBs do, a free rotor decelerates
//! by its drag alone, the AMB failure releases the speed only for the default drive; a run
//! without failure reports its figures over the whole record (or from `[metrics] from`).

use bbsim_core::io::parse_model;
use bbsim_core::model::{Drive, SpeedProfile};
use bbsim_core::simulation::{MetricsBasis, RunSummary, Simulation};
use bbsim_core::units::RPM;

mod common;
use common::{column, linear_amb_pair, point_rotor};

fn record(text: &str) -> (Vec<String>, Vec<Vec<f64>>, RunSummary) {
    let model = parse_model(text, "drive").unwrap_or_else(|e| panic!("{e}\n{text}"));
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let mut rows = Vec::new();
    let s = sim.run(|v| rows.push(v.to_vec()), |_, _| {}).unwrap();
    (ch, rows, s)
}

/// The point rotor resting in a 100 µm bearing without AMBs (it falls at once and rubs),
/// with `drive` and `event` text.
fn rubbing_point_rotor(drive: &str, event: &str) -> String {
    point_rotor(&format!(
        "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"100 um\"\nstiffness = \"1e7 N/m\"\nfriction = 0.3\nrace_drag = \"locked\"\njournal_radius = \"15 mm\"\nrace_radius = \"15.1 mm\"\n{drive}\n[event]\ndrop_speed = \"3000 rpm\"\n{event}"
    ))
}

/// A held speed stays exactly at its value while the rotor rubs in a locked race (a friction
/// torque of μ·m·g·R ≈ 0.26 N·m that would stop a free rotor of Ip 0.01 kg·m² from 3000 rpm
/// in about 12 s): the samples equal 3000 rpm to rounding (1e-12 relative). Without the drive
/// (the default: no AMBs, so free from t = 0) the same rub slows the rotor by more than 1 rpm
/// in 0.2 s.
#[test]
fn a_held_speed_is_held_in_a_rub() {
    let end = "end_time = \"0.2 s\"\n";
    let (ch, rows, s) = record(&point_rotor(&format!(
        "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"100 um\"\nstiffness = \"1e7 N/m\"\nfriction = 0.3\nrace_drag = \"locked\"\njournal_radius = \"15 mm\"\nrace_radius = \"15.1 mm\"\n[drive]\nspeed = \"3000 rpm\"\n[event]\n{end}"
    )));
    let w = column(&ch, "rotor_speed_rpm");
    assert!(rows.iter().all(|r| (r[w] - 3000.0).abs() < 3000.0 * 1e-12), "held speed moved");
    assert!(
        s.bearings[0].contact_fraction > 0.5,
        "the rotor falls onto the bearing: {}",
        s.bearings[0].contact_fraction
    );
    let (_, _, free) = record(&rubbing_point_rotor("", end));
    assert!(free.final_speed_rpm() < 3000.0 - 1.0, "free rotor kept {} rpm", free.final_speed_rpm());
}

/// A ramp and a table are followed to their closed form (piecewise linear in t) at every
/// sample, 1e-9 of the speed: the integrator ends its steps at the kinks, and Ω̇ is constant
/// between them, which every Runge–Kutta method integrates exactly.
#[test]
fn ramps_and_tables_are_followed() {
    let end = "end_time = \"0.3 s\"\n";
    for (drive, profile) in [
        (
            "[drive]\nramp = { from = \"1000 rpm\", to = \"2000 rpm\", start = \"0.05 s\", end = \"0.15 s\" }",
            SpeedProfile { times: vec![0.05, 0.15], speeds: vec![1000.0 * RPM, 2000.0 * RPM] },
        ),
        (
            "[drive]\ntable = { time = [\"0 s\", \"0.1 s\", \"0.2 s\"], speed = [\"500 rpm\", \"1500 rpm\", \"1200 rpm\"] }",
            SpeedProfile { times: vec![0.0, 0.1, 0.2], speeds: vec![500.0 * RPM, 1500.0 * RPM, 1200.0 * RPM] },
        ),
    ] {
        let text = rubbing_point_rotor(drive, end).replace("drop_speed = \"3000 rpm\"\n", "");
        let model = parse_model(&text, "drive").unwrap();
        assert_eq!(model.drive, Drive::Profile(profile.clone()));
        let (ch, rows, _) = record(&text);
        let w = column(&ch, "rotor_speed_rpm");
        for r in &rows {
            let want = profile.speed(r[0]) / RPM;
            assert!((r[w] - want).abs() < 1e-9 * want, "{drive}: t = {} s: {} rpm, expected {want}", r[0], r[w]);
        }
    }
}

/// A free drive on a levitated rotor (linear AMBs that never fail, no contact) with a constant
/// windage deceleration a: Ω(t) = Ω0 − a·t (1e-9 rad/s: the law is exact away from zero speed,
/// its smoothing S(ω/ω_t) is 1 to rounding at 314 rad/s with ω_t 0.1 rad/s). With the default
/// drive the same levitated rotor keeps its speed (the motor holds it until a failure).
#[test]
fn a_free_rotor_decelerates_by_its_drag() {
    let amb = linear_amb_pair(1e6, 500.0);
    let drag = "[drag]\nwindage = { quadratic = { a = 10 } }\n";
    let event = "[event]\ndrop_speed = \"3000 rpm\"\nnever_fail = true\nend_time = \"0.2 s\"\n";
    let (ch, rows, _) = record(&point_rotor(&format!("{amb}{drag}[drive]\nfree = true\n{event}")));
    let w = column(&ch, "rotor_speed_rpm");
    let w0 = 3000.0 * RPM;
    for r in &rows {
        assert!((r[w] * RPM - (w0 - 10.0 * r[0])).abs() < 1e-9, "t = {}: {} rad/s", r[0], r[w] * RPM);
    }
    let (_, _, held) = record(&point_rotor(&format!("{amb}{drag}{event}")));
    assert!((held.final_speed_rpm() - 3000.0).abs() < 3000.0 * 1e-12, "held: {}", held.final_speed_rpm());
}

/// The failure turns the AMBs off and leaves a prescribed speed alone: the point rotor on
/// linear AMBs drops into its bearing at 0.05 s and rubs; with `[drive] speed` it keeps
/// 3000 rpm to rounding, with the default drive it slows once released.
#[test]
fn the_failure_only_turns_the_ambs_off() {
    let amb = linear_amb_pair(1e6, 500.0).replace("clearance = \"10 mm\"", "clearance = \"100 um\"");
    let bb = "stiffness = \"1e7 N/m\"\nfriction = 0.3\nrace_drag = \"locked\"\njournal_radius = \"15 mm\"\nrace_radius = \"15.1 mm\"\n";
    let event = "[event]\nfailure_time = \"0.05 s\"\nend_time = \"0.2 s\"\n";
    let held = record(&point_rotor(&format!("{amb}{bb}[drive]\nspeed = \"3000 rpm\"\n{event}"))).2;
    let free = record(&point_rotor(&format!("{amb}{bb}{event}drop_speed = \"3000 rpm\"\n"))).2;
    for s in [&held, &free] {
        assert_eq!(s.failure_s, Some(0.05));
        assert!(s.bearings[0].first_contact_s.is_some_and(|t| t > 0.05), "no drop: {:?}", s.bearings[0]);
    }
    assert!((held.final_speed_rpm() - 3000.0).abs() < 3000.0 * 1e-12, "held: {}", held.final_speed_rpm());
    assert!(free.final_speed_rpm() < 3000.0 - 0.1, "released: {}", free.final_speed_rpm());
}

/// Without a failure the figures cover the whole record; `[metrics] from` moves their start;
/// a drop's start at the failure. The rotor without AMBs falls onto its bearing and bounces
/// before it settles, so its contact fraction from 0.1 s is larger than over the whole record,
/// and the span's sample count is that of the record from its start (10 kHz).
#[test]
fn the_metrics_span_is_reported() {
    let amb = linear_amb_pair(1e6, 500.0).replace("clearance = \"10 mm\"", "clearance = \"100 um\"");
    let bb = "stiffness = \"1e7 N/m\"\nfriction = 0.3\nrace_drag = \"locked\"\njournal_radius = \"15 mm\"\nrace_radius = \"15.1 mm\"\n";
    // levitated 2 µm off centre by gravity, never touching: whole record, no contact
    let lev = record(&point_rotor(&format!("{amb}{bb}[event]\nnever_fail = true\nend_time = \"0.1 s\"\n"))).2;
    assert_eq!(lev.metrics_span.basis, MetricsBasis::WholeRecord);
    assert_eq!((lev.metrics_span.from_s, lev.metrics_span.to_s), (Some(0.0), Some(0.1)));
    assert_eq!(lev.bearings[0].severity.as_ref().map(|s| s.samples), Some(1001));
    // the rub without AMBs, held at speed: whole record, then from 0.1 s
    let rub = record(
        &rubbing_point_rotor("[drive]\nspeed = \"3000 rpm\"", "end_time = \"0.2 s\"\n")
            .replace("drop_speed = \"3000 rpm\"\n", ""),
    )
    .2;
    assert_eq!(rub.metrics_span.basis, MetricsBasis::WholeRecord, "no AMBs: nothing fails");
    assert_eq!(rub.metrics_span.from_s, Some(0.0));
    assert!(rub.bearings[0].contact_fraction > 0.5);
    let from = record(
        &rubbing_point_rotor("[drive]\nspeed = \"3000 rpm\"\n[metrics]\nfrom = \"0.1 s\"", "end_time = \"0.2 s\"\n")
            .replace("drop_speed = \"3000 rpm\"\n", ""),
    )
    .2;
    assert_eq!(from.metrics_span.basis, MetricsBasis::From);
    assert_eq!((from.metrics_span.from_s, from.metrics_span.to_s), (Some(0.1), Some(0.2)));
    assert_eq!(from.bearings[0].severity.as_ref().map(|s| s.samples), Some(1001));
    assert!(from.bearings[0].contact_fraction > rub.bearings[0].contact_fraction, "settled part only");
    // a drop: from the failure
    let drop = record(&point_rotor(&format!("{amb}{bb}[event]\nfailure_time = \"0.05 s\"\nend_time = \"0.1 s\"\n"))).2;
    assert_eq!(drop.metrics_span.basis, MetricsBasis::Failure);
    assert_eq!(drop.metrics_span.from_s, Some(0.05));
}

/// Mistakes in `[drive]` and `[metrics]` are errors at their key, naming what was expected.
#[test]
fn drive_mistakes_are_model_errors() {
    let cases = [
        ("[drive]\nspeed = \"1 rpm\"\nfree = true\n", "drive.free", "give one of"),
        ("[drive]\nfree = false\n", "drive.free", "expected `true`"),
        ("[drive]\nspeed = \"-5 rpm\"\n", "drive.speed", ""),
        ("[drive]\nspeed = \"5 m\"\n", "drive.speed", "angular speed"),
        ("[drive]\nramp = { from = 0, to = 100, start = \"2 s\", end = \"1 s\" }\n", "drive.ramp.end", "after `start`"),
        ("[drive]\nramp = { from = 0, end = \"1 s\" }\n", "drive.ramp.to", "missing"),
        ("[drive]\ntable = { time = [0, 1], speed = [1] }\n", "drive.table.speed", "one speed per time"),
        ("[drive]\ntable = { time = [1, 0], speed = [1, 2] }\n", "drive.table.time", "strictly increasing"),
        ("[drive]\nsped = \"1 rpm\"\n", "drive.sped", "speed"),
        (
            "[drive]\nspeed = \"100 rpm\"\n[event]\ndrop_speed = \"100 rpm\"\n",
            "event.drop_speed",
            "the drive sets the speed",
        ),
        ("[metrics]\nfrom = \"-1 s\"\n", "metrics.from", ""),
    ];
    let bb = "[[backup_bearings]]\nname = \"bb1\"\nclearance = \"290 um\"\n";
    for (text, path, expected) in cases {
        let e = parse_model(&point_rotor(&format!("{bb}{text}")), "bad").unwrap_err();
        assert!(
            e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected)),
            "{text}\nexpected an error at `{path}` containing `{expected}`; got:\n{e}"
        );
    }
}
