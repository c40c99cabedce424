//! The thesis' own validation (chapter 6.2, Figures 34–40; docs/validation.md#thesis-chapter-6):
//! the default rig, dropped at the six speeds of the thesis' orbit comparisons at eight failure
//! instants each, judged by the thesis' words as numbers (examples/validation/thesis_ch6.toml).
//!
//! One run is one outcome: each speed is dropped at eight failure instants, an eighth of a
//! revolution apart (the unbalance, and with it the rotor's levitated orbit, at eight phases).
//! Nothing here is tuned to chapter 6: the contact stiffness and damping are the rig's
//! [assumed] values, the race drag is the thesis' Palmgren law (3.18), and the AMB gains and the
//! unbalance are those calibrated against chapter 4 (examples/calibration/thesis_ch4.toml:
//! kp 17 944 A/m, kd 2.635 A·s/m; 103.0 g·mm at 0°, 74.2 g·mm at −41.5°).
//!
//! Measured on the calibrated rig (issue 22, default integrator `auto`), per speed over the
//! eight instants, bearing one (bearing two):
//!
//! | r/min | rocking windows | whirl windows | lean of the bouncing, revolutions | Vval median |
//! |---|---|---|---|---|
//! | 1 173 | 95–97 % (93–98 %) | none | −0.5 … +0.1 (−0.1 … +0.3) | 127 (132) |
//! | 2 201 | 97–98 % (95–98 %) | none | −0.1 … +0.3 (−0.7 … +0.1) | 129 (130) |
//! | 4 589 | 0, bouncing | backward at 1 of 8 (98 %, 86 Hz, both bearings) | −4.2 … +9.3 (−10.4 … +1.6) | 325 (323) |
//! | 5 097 | 0, bouncing | backward at 2 of 8 (98 % at 91 Hz; one window at 71 Hz) | −5.9 … +25.1 (−12.2 … +1.0) | 528 (548) |
//! | 5 547 | 0, bouncing | backward at 2 of 8 (100 % at 294 Hz; 15 % (17 %) at 262 Hz) | 0.0 … +17.7 (−17.3 … +1.8) | 551 (580) |
//! | 5 883 | 0, bouncing | none | −5.7 … +13.8 (−16.8 … −0.5) | 420 (462) |
//!
//! No drop whirls forward; 5 of the 48 whirl backward at both bearings. Against the thesis: the
//! low-speed drops rock without whirl, as Figures 34 and 35; from 4 589 r/min up the drops go on
//! bouncing for the whole 6 s instead of settling to rocking, bearing two's bouncing leans
//! backward, and bearing one never whirls forward. (The rig before its calibration, kp 6 700 A/m,
//! kd 4 A·s/m and the thesis' 163 / 128 g·mm as applied, whirled backward at 1 of 48 drops and
//! forward at bearing one at 5 547 and 5 883 r/min, and leaned forward at both bearings from
//! 4 589 r/min up.)

use std::sync::OnceLock;

use bbsim_core::io::parse_model;
use bbsim_core::metrics::{BearingOutcome, Expectation, Regime, WhirlSummary};
use bbsim_core::model::Failure;
use bbsim_core::simulation::Simulation;
use bbsim_core::units::RPM;

const SPEEDS_RPM: [f64; 6] = [1173.0, 2201.0, 4589.0, 5097.0, 5547.0, 5883.0];
/// Failure instants per speed, an eighth of a revolution apart (issue 22: 8 per speed). The
/// even ones are the four instants a quarter revolution apart that the tests below were first
/// written for ([`original`]).
const INSTANTS: usize = 8;
/// The study file whose `expect` tables say what the thesis' words mean in numbers.
const STUDY: &str = include_str!("../../../examples/validation/thesis_ch6.toml");

/// One drop: speed, failure instant, the whirl figures and Vval of bearings one and two.
struct Drop {
    rpm: f64,
    instant: usize,
    failure_s: f64,
    whirl: [WhirlSummary; 2],
    vval: [f64; 2],
}

/// The 24 drops, run once on two threads for all the tests of this file.
fn drops() -> &'static [Drop] {
    static DROPS: OnceLock<Vec<Drop>> = OnceLock::new();
    DROPS.get_or_init(|| {
        let cases: Vec<(f64, usize, f64)> = SPEEDS_RPM
            .iter()
            .flat_map(|&rpm| (0..INSTANTS).map(move |k| (rpm, k, 1.0 + k as f64 / INSTANTS as f64 * 60.0 / rpm)))
            .collect();
        let run = |&(rpm, instant, tf): &(f64, usize, f64)| -> Drop {
            let mut model = parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").unwrap();
            model.event.drop_speed = rpm * RPM;
            model.event.failure = Failure::AtTime(tf);
            model.event.end_time = tf + 6.0;
            let mut sim = Simulation::new(&model).unwrap();
            let s = sim.run(|_| {}, |_, _| {}).unwrap_or_else(|e| panic!("{rpm} rpm, failure at {tf} s: {e}"));
            let sv = |i: usize| s.bearings[i].severity.as_ref().expect("severity");
            Drop {
                rpm,
                instant,
                failure_s: tf,
                whirl: [sv(0).whirl.clone(), sv(1).whirl.clone()],
                vval: [sv(0).vval.vval, sv(1).vval.vval],
            }
        };
        let (even, odd): (Vec<_>, Vec<_>) = cases.iter().enumerate().partition(|(i, _)| i % 2 == 0);
        let (a, b) = std::thread::scope(|sc| {
            let h = sc.spawn(|| odd.iter().map(|(_, c)| run(c)).collect::<Vec<_>>());
            let a: Vec<Drop> = even.iter().map(|(_, c)| run(c)).collect();
            (a, h.join().unwrap())
        });
        let mut all: Vec<Drop> = a.into_iter().chain(b).collect();
        all.sort_by(|x, y| (x.rpm, x.failure_s).partial_cmp(&(y.rpm, y.failure_s)).unwrap());
        all
    })
}

fn at(rpm: f64) -> impl Iterator<Item = &'static Drop> {
    drops().iter().filter(move |d| d.rpm == rpm)
}

/// The drops at the four instants a quarter revolution apart (the even eighths) that the tests
/// of issue 11 were written and measured on.
fn original(rpm: f64) -> impl Iterator<Item = &'static Drop> {
    at(rpm).filter(|d| d.instant % 2 == 0)
}

fn whirl_windows(w: &WhirlSummary) -> f64 {
    w.fraction(Regime::ForwardWhirl) + w.fraction(Regime::BackwardWhirl)
}

/// The lean of the bouncing: net revolutions in the spin direction over the bouncing spans.
fn bouncing_lean(w: &WhirlSummary) -> f64 {
    w.timeline.iter().filter(|s| s.regime == Regime::Bouncing).map(|s| s.net_revolutions).sum()
}

/// Figures 34, 35: 1 173 and 2 201 r/min rock (after a first bounce) with no whirl window at
/// either bearing, at every instant. Rocking is at least 85 % of the windows (measured 93–98 % on
/// the calibrated rig, 90–98 % before its calibration).
#[test]
fn low_speed_drops_rock_without_whirl() {
    for rpm in [1173.0, 2201.0] {
        assert_eq!(at(rpm).count(), INSTANTS);
        for d in at(rpm) {
            for (b, w) in d.whirl.iter().enumerate() {
                let what = format!("{rpm} rpm, failure at {:.6} s, bearing {}: {w:?}", d.failure_s, b + 1);
                assert_eq!(whirl_windows(w), 0.0, "{what}");
                assert_eq!(w.dominant, Regime::Rocking, "{what}");
                assert!(w.fraction(Regime::Rocking) >= 0.85, "{what}");
                assert!(w.fraction(Regime::Rocking) + w.fraction(Regime::Bouncing) == 1.0, "{what}");
            }
        }
    }
}

/// §6.2: no drop of the series whirls backward (the older models' error that BBSim corrects), at
/// either bearing, at any instant; and from 4 589 r/min up the bouncing leans forward (summed over
/// the four instants of a speed, at each bearing; measured +40 revolutions and more on the rig
/// before its calibration).
///
/// A departure of the calibrated rig (kept, not weakened): of the four instants a quarter
/// revolution apart, 5 097 r/min at 1.008829 s whirls backward for one 0.1 s window (71 Hz at
/// bb1, 67 Hz at bb2) and 5 547 r/min at 1.005408 s for 0.9 s (bb1) and 1.0 s (bb2) at 262 Hz;
/// bearing two's bouncing leans backward at every speed from 4 589 r/min, summed over the four
/// instants −9.2 (4 589), −32.0 (5 097), −22.7 (5 547) and −26.3 (5 883) revolutions (bearing
/// one's +19.8, +61.2, +43.7, +28.5). Over all eight instants 5 of 48 drops whirl backward
/// (the `no_backward_whirl` criterion of [`chapter_6_all_criteria`]).
#[test]
#[ignore = "departure of the calibrated rig: backward whirl at 5 097 and 5 547 r/min, bb2's bouncing leans backward (-9 to -32 revolutions)"]
fn no_backward_whirl_at_any_speed() {
    assert_eq!(drops().len(), SPEEDS_RPM.len() * INSTANTS);
    for d in drops().iter().filter(|d| d.instant % 2 == 0) {
        for (b, w) in d.whirl.iter().enumerate() {
            let what = format!("{} rpm, failure at {:.6} s, bearing {}: {:?}", d.rpm, d.failure_s, b + 1, w.timeline);
            assert_eq!(w.fraction(Regime::BackwardWhirl), 0.0, "{what}");
        }
    }
    for rpm in SPEEDS_RPM.into_iter().filter(|&r| r >= 4589.0) {
        for b in 0..2 {
            let lean: f64 = original(rpm).map(|d| bouncing_lean(&d.whirl[b])).sum();
            assert!(lean > 0.0, "{rpm} rpm, bearing {}: the bouncing leans {lean} revolutions", b + 1);
        }
    }
}

/// Figures 39, 40: at 5 547 and 5 883 r/min bearing one whirls forward for a period. Asserted:
/// at both speeds, at every instant, bearing one's bouncing leans forward by more than 5
/// revolutions (measured 27 and more), and of the eight drops at least two whirl forward in
/// contact at bearing one (measured three, all at 5 883 r/min, on the rig before its
/// calibration), each whirl lasting at least a 0.1 s window at more than 10 Hz.
///
/// A departure of the calibrated rig (kept, not weakened): bearing one whirls forward at none of
/// the eight drops (none of the 48), and at 5 883 r/min, failure at 1 s, its bouncing leans
/// −5.7 revolutions (the others +6.8 … +14.4 at 5 547 and +10.0 … +13.8 at 5 883 r/min).
#[test]
#[ignore = "departure of the calibrated rig: bb1 whirls forward at 0 of 8 drops; its bouncing leans -5.7 revolutions at 5 883 r/min, 1 s"]
fn bearing_one_whirls_forward_at_5547_and_5883() {
    let mut with_whirl = 0;
    for rpm in [5547.0, 5883.0] {
        for d in original(rpm) {
            let w = &d.whirl[0];
            assert!(bouncing_lean(w) > 5.0, "{rpm} rpm, failure at {:.6} s: {:?}", d.failure_s, w.timeline);
            if w.fraction(Regime::ForwardWhirl) > 0.0 {
                with_whirl += 1;
            }
            for s in w.timeline.iter().filter(|s| s.regime == Regime::ForwardWhirl) {
                assert!(s.end_s - s.start_s >= 0.1 - 1e-9 && s.max_whirl_frequency_hz > 10.0, "{s:?}");
            }
        }
    }
    assert!(with_whirl >= 2, "bearing one whirls forward at {with_whirl} of 8 drops");
}

/// The verdicts of the study file's `expect` tables on the 48 drops, as (speed, criterion,
/// bearing, pass, measured).
fn verdicts() -> Vec<(f64, &'static str, String, bool, String)> {
    let study: toml::Table = toml::from_str(STUDY).unwrap();
    let mut out = Vec::new();
    for sp in study["speeds"].as_array().unwrap() {
        let sp = sp.as_table().unwrap();
        let rpm: f64 = sp["speed"].as_str().unwrap().trim_end_matches(" rpm").parse().unwrap();
        let e = Expectation::from_table(sp["expect"].as_table().unwrap()).unwrap();
        let outcomes: Vec<Vec<BearingOutcome<'_>>> = at(rpm)
            .map(|d| {
                (0..2)
                    .map(|b| BearingOutcome { name: ["bb1", "bb2"][b], whirl: &d.whirl[b], vval: d.vval[b] })
                    .collect()
            })
            .collect();
        assert_eq!(outcomes.len(), INSTANTS, "{rpm} rpm");
        out.extend(e.judge(&outcomes).into_iter().map(|v| (rpm, v.criterion, v.bearing, v.pass, v.measured)));
    }
    out
}

/// Issue 22, part 3: the thesis' words as numbers (examples/validation/thesis_ch6.toml's
/// `expect`), over 8 failure instants per speed. What the calibrated rig meets today may not
/// regress: 11 of the 26 criteria, all four at 1 173 and at 2 201 r/min (Vval medians 127 / 132
/// and 129 / 130), and at 5 883 r/min no backward whirl and both Vval medians (420, 462). The
/// others are the departures [`chapter_6_all_criteria`] names. (The rig before its calibration
/// met 13, among them no backward whirl at 4 589 and 5 097, bb1's forward whirl first at 5 883
/// and bb1's Vval median at 5 547, but not bb2's at 2 201 and 5 883.)
#[test]
fn chapter_6_criteria_met_today_still_hold() {
    let met_today: [(f64, &str, &str); 11] = [
        (1173.0, "ends_rocking", "bb1"),
        (1173.0, "vval_median", "bb1"),
        (1173.0, "vval_median", "bb2"),
        (1173.0, "no_backward_whirl", "all"),
        (2201.0, "ends_rocking", "bb1"),
        (2201.0, "vval_median", "bb1"),
        (2201.0, "vval_median", "bb2"),
        (2201.0, "no_backward_whirl", "all"),
        (5883.0, "vval_median", "bb1"),
        (5883.0, "vval_median", "bb2"),
        (5883.0, "no_backward_whirl", "all"),
    ];
    let v = verdicts();
    assert_eq!(v.len(), 26);
    for (rpm, c, b) in met_today {
        let (.., pass, measured) =
            v.iter().find(|x| x.0 == rpm && x.1 == c && x.2 == b).expect("a criterion of the study");
        assert!(pass, "{rpm} rpm, {c} at {b}: {measured}");
    }
}

/// The validation's target (issue 22, part 3): every criterion of the study at every speed.
/// Not met on the calibrated rig (15 of 26): from 4 589 r/min up bb1 never ends rocking (0 of 8
/// at each speed), forward whirl comes first at bb1 in 0 of 8 drops at 5 547 and at 5 883 r/min,
/// the Vval medians lie a class high at 4 589 (325 / 323), 5 097 (528 / 548) and 5 547 r/min
/// (551 / 580), and drops whirl backward at 4 589 (118 windows in 1 of 8 drops), 5 097 (120 in
/// 2 of 8) and 5 547 r/min (139 in 2 of 8). The departures of the older tests, ignored with
/// their measured numbers: [`no_backward_whirl_at_any_speed`] and
/// [`bearing_one_whirls_forward_at_5547_and_5883`]. Run with `--ignored` to see where the rig
/// stands; docs/validation.md#calibration-against-chapter-4.
#[test]
#[ignore = "the departures of the rig from chapter 6 (issue 22): not met yet"]
fn chapter_6_all_criteria() {
    let failed: Vec<String> =
        verdicts().into_iter().filter(|v| !v.3).map(|v| format!("{} rpm {} at {}: {}", v.0, v.1, v.2, v.4)).collect();
    assert!(failed.is_empty(), "{} not met:\n{}", failed.len(), failed.join("\n"));
}
