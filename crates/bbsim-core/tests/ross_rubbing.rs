//! ROSS's rubbing case (ross/tests/test_rubbing.py) in bbsim: `examples/ross/rubbing.toml`
//! against ROSS 3.1's full-model Newmark response (dt 1e-5), fixture
//! `tests/fixtures/ross/rubbing.json` made by `tools/ross/rubbing.py fixture`.
//! After the first contact the two contact laws differ (docs/ross-rubbing.md), so the
//! comparison stops there; what follows is checked by its physics (a forward 1× whirl).

use std::sync::OnceLock;

use bbsim_core::analysis::{ModalAnalysis, ModalSettings, Reduction};
use bbsim_core::io::parse_model;
use bbsim_core::io::ross::import_ross;
use bbsim_core::model::rotor::RotorMatrices;
use bbsim_core::model::Model;
use bbsim_core::simulation::{RunSummary, Simulation};
use serde_json::Value;

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn example() -> Model {
    parse_model(&read("../../examples/ross/rubbing.toml"), "rubbing").unwrap()
}

fn reference() -> Value {
    serde_json::from_str(&read("tests/fixtures/ross/rubbing.json")).unwrap()
}

/// The example's run, once for all tests: channels, samples, summary.
fn run() -> &'static (Vec<String>, Vec<Vec<f64>>, RunSummary) {
    static RUN: OnceLock<(Vec<String>, Vec<Vec<f64>>, RunSummary)> = OnceLock::new();
    RUN.get_or_init(|| {
        let mut sim = Simulation::new(&example()).unwrap();
        let ch = sim.channels();
        let mut rows = Vec::new();
        let s = sim.run(|v| rows.push(v.to_vec()), |_, _| {}).unwrap();
        (ch, rows, s)
    })
}

fn col(name: &str) -> usize {
    run().0.iter().position(|c| c == name).unwrap()
}

/// The example's rotor is the import of ROSS's saved file: the same lateral modes at the run's
/// speed (relative 1e-12: the same text, up to the example's own sections).
#[test]
fn the_example_rotor_is_the_imported_ross_rotor() {
    let imported = import_ross(&read("tests/fixtures/ross/rubbing_rotor.toml"), "rubbing_rotor.toml").unwrap();
    assert!(imported.not_converted.is_empty(), "{:?}", imported.not_converted);
    let a = parse_model(&imported.model_toml, "imported").unwrap();
    let b = example();
    let settings = ModalSettings { num_modes: 12, reduction: Reduction::Full, ..ModalSettings::default() };
    let speed = 1200.0 * bbsim_core::units::RPM;
    let modes = |m: &Model| {
        let mats = RotorMatrices::assemble(&m.rotor).unwrap();
        ModalAnalysis::new(&mats, settings.clone()).unwrap().at_speed(speed).unwrap().modes
    };
    let (ma, mb) = (modes(&a), modes(&b));
    assert_eq!(ma.len(), mb.len());
    for (x, y) in ma.iter().zip(&mb) {
        assert!((x.natural_frequency - y.natural_frequency).abs() <= 1e-12 * y.natural_frequency);
    }
}

/// First contact within 0.1 ms of ROSS's (23.2 ms): bbsim locates it as a root; ROSS's time is
/// interpolated between its 1e-5 s steps, and its Newmark start (zero initial acceleration
/// under the unbalance force) shifts its response by ~5e-4 of the peak, a time shift of well
/// under 0.1 ms on the 20 Hz orbit.
#[test]
fn first_contact_agrees_with_ross() {
    let ross = reference()["first_contact_s"].as_f64().unwrap();
    let ours = run().2.bearings[0].first_contact_s.unwrap();
    assert!((ours - ross).abs() < 1e-4, "bbsim {ours} s, ROSS {ross} s");
}

/// Before the first contact the response is linear, and bbsim's (modal reduction below
/// 3 kHz, rtol 5e-6) agrees with ROSS's full model at node 12 to 1e-3 of the peak radius, in
/// x and in y, at every 0.1 ms sample (the measurement: 6e-6 in x, 5e-4 in y, the y
/// part from ROSS's Newmark start).
#[test]
fn pre_contact_response_agrees_with_ross() {
    let r = reference();
    let (t, x, y) = (&r["t_s"], &r["x_m"], &r["y_m"]);
    let f = |v: &Value| v.as_array().unwrap().iter().map(|a| a.as_f64().unwrap()).collect::<Vec<f64>>();
    let (t, x, y) = (f(t), f(x), f(y));
    let peak = x.iter().zip(&y).map(|(a, b)| a.hypot(*b)).fold(0.0, f64::max);
    let (rows, cx, cy) = (&run().1, col("rub_x_m"), col("rub_y_m"));
    let (mut ex, mut ey) = (0.0f64, 0.0f64);
    for (k, &tk) in t.iter().enumerate() {
        let row = &rows[(tk * 1e4).round() as usize];
        assert!((row[0] - tk).abs() < 1e-9);
        ex = ex.max((row[cx] - x[k]).abs() / peak);
        ey = ey.max((row[cy] - y[k]).abs() / peak);
    }
    eprintln!("pre-contact: {} samples, peak {peak:e} m, max difference x {ex:.2e}, y {ey:.2e} of the peak", t.len());
    assert!(ex < 1e-3 && ey < 1e-3, "x {ex:e}, y {ey:e} of the peak");
    assert!(t.len() > 200 && peak > 7e-5, "the fixture covers the approach to the gap");
}

/// The rub whirls forward at the running speed: over the last 0.25 s the orbit angle at node 12
/// turns with the spin (counter-clockwise) 5 times, 1× of 20 Hz, to within half a revolution
/// (a backward whirl would turn negative, a 2× or ½× whirl 10 or 2.5 times). The contact
/// fraction over the whole record (no failure) is that of the samples in contact.
#[test]
fn rub_whirls_forward_at_running_speed() {
    let (rows, cx, cy) = (&run().1, col("rub_x_m"), col("rub_y_m"));
    let tail: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] >= 0.25 - 1e-9).collect();
    let mut turn = 0.0;
    for w in tail.windows(2) {
        let (a, b) = (w[0][cy].atan2(w[0][cx]), w[1][cy].atan2(w[1][cx]));
        let mut d = b - a;
        d -= std::f64::consts::TAU * (d / std::f64::consts::TAU).round();
        turn += d;
    }
    let revs = turn / std::f64::consts::TAU;
    let span = tail.last().unwrap()[0] - tail[0][0];
    assert!((revs - 20.0 * span).abs() < 0.5, "{revs} revolutions in {span} s, expected {}", 20.0 * span);
    let s = &run().2;
    let c = col("rub_contact");
    let in_contact = rows.iter().filter(|r| r[c] > 0.5).count() as f64 / rows.len() as f64;
    assert_eq!(s.metrics_span.basis, bbsim_core::simulation::MetricsBasis::WholeRecord);
    assert!((s.bearings[0].contact_fraction - in_contact).abs() < 1e-12 && in_contact > 0.1, "{in_contact}");
}

/// Issue 26, part 3: the whirl classifier names ROSS's case as the trade does, a partial rub
/// locked forward to 1×: from the second 0.1 s window on (the first has nothing before it to
/// confirm the lock) every window goes round at 1× ± 10 % of the spin while touching part of
/// the time (measured 0.94–1.02 of the spin, in contact 23–36 % of each window). It bounces
/// along the stator as it goes: 2.5 touches a revolution (measured 20 in 8 revolutions; one
/// touch more or fewer is ±0.125).
#[test]
fn rub_reads_partial_rub_forward_1x() {
    let w = &run().2.bearings[0].severity.as_ref().expect("severity").whirl;
    let labels: Vec<String> = w.timeline.iter().map(|s| s.label()).collect();
    assert_eq!(labels, ["bouncing", "partial rub, forward, 1×"], "{:?}", w.timeline);
    assert_eq!(w.dominant, bbsim_core::metrics::Regime::PartialRub);
    assert!((w.fraction(bbsim_core::metrics::Regime::PartialRub) - 0.8).abs() < 1e-12);
    let rub = &w.timeline[1];
    assert!((rub.start_s - 0.1).abs() < 1e-9 && (rub.end_s - 0.5).abs() < 1e-9, "{rub:?}");
    assert!((rub.spin_revolutions - 8.0).abs() < 1e-6, "{rub:?}");
    let tpr = rub.touches_per_revolution().unwrap();
    eprintln!("ROSS rubbing: {} touches in {} revolutions, {tpr:.3} a revolution", rub.touches, rub.spin_revolutions);
    assert!((tpr - 2.5).abs() <= 0.2, "{rub:?}");
}
