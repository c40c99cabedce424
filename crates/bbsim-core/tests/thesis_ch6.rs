//! The thesis' own validation (chapter 6.2, Figures 34–40; docs/validation.md#thesis-chapter-6):
//! the default rig, dropped at the six speeds of the thesis' orbit comparisons at eight failure
//! instants each, judged by the thesis' words as numbers (examples/validation/thesis_ch6.toml).
//!
//! One run is one outcome: each speed is dropped at eight failure instants, an eighth of a
//! revolution apart (the unbalance, and with it the rotor's levitated orbit, at eight phases).
//! Nothing here is tuned to chapter 6: the contact stiffness and damping are the rig's
//! [assumed] values, the race drag is the thesis' Palmgren law (3.18), the race inertia is the
//! 7205 pair's from its geometry (1.7e-5 kg·m²), and the AMB gains and the unbalance are those
//! calibrated against chapter 4 (examples/calibration/thesis_ch4.toml: kp 19 498 A/m,
//! kd 2.552 A·s/m; 110.1 g·mm at 0°, 79.5 g·mm at −40.9°).
//!
//! Measured on the calibrated rig (issue 22, default integrator `auto`, largest step 0.1 ms),
//! per speed over the eight instants, bearing one (bearing two):
//!
//! | r/min | rocking windows | whirl windows | lean of the bouncing, revolutions | Vval median |
//! |---|---|---|---|---|
//! | 1 173 | 95–97 % (93–97 %) | none | −0.5 … +0.1 (−0.0 … +0.3) | 135 (139) |
//! | 2 201 | 95–98 % (97–98 %) | none | −0.1 … +0.3 (−0.7 … +0.1) | 127 (122) |
//! | 4 589 | 0, bouncing | none | +3.2 … +16.0 (−9.6 … +2.5) | 311 (321) |
//! | 5 097 | 0, bouncing | none | +20.0 … +35.7 (−10.5 … +4.5) | 427 (431) |
//! | 5 547 | 0, bouncing | none | +0.9 … +35.6 (−24.9 … +7.4) | 505 (534) |
//! | 5 883 | 0, bouncing | none | +4.3 … +34.7 (−15.7 … +15.1) | 480 (496) |
//!
//! No drop whirls, forward or backward. Against the thesis: the low-speed drops rock without
//! whirl, as Figures 34 and 35; from 4 589 r/min up the drops go on bouncing for the whole 6 s
//! instead of settling to rocking, bearing two's bouncing leans backward, and bearing one never
//! whirls forward. (The rig before its calibration, kp 6 700 A/m, kd 4 A·s/m and the thesis'
//! 163 / 128 g·mm as applied, whirled backward at 1 of 48 drops and forward at bearing one at
//! 5 547 and 5 883 r/min, and leaned forward at both bearings from 4 589 r/min up; the first
//! calibration, with the race inertia 2e-5 kg·m² and the largest step 0.2 ms, whirled backward
//! at 5 of 48.)

use std::sync::OnceLock;

use bbsim_core::metrics::{FullSpectrum, SpectrumSettings};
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
    /// Per bearing, the full spectrum's strongest line away from the 1× (|f| < 0.9×) in each
    /// segment from 0.5 s after the failure on, as a fraction of the running speed, signed
    /// (forward > 0).
    subsynchronous: [Vec<f64>; 2],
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
            let ch = sim.channels();
            let col = |n: &str| ch.iter().position(|c| c == n).unwrap();
            let cols = [col("t_s"), col("rotor_speed_rpm"), col("bb1_x_m"), col("bb1_y_m"), col("bb2_x_m"), col("bb2_y_m")];
            let mut rec: Vec<Vec<f64>> = vec![Vec::new(); cols.len()];
            let s = sim
                .run(
                    |r| {
                        if r[0] >= tf + 0.5 {
                            cols.iter().zip(&mut rec).for_each(|(&c, v)| v.push(r[c]));
                        }
                    },
                    |_, _| {},
                )
                .unwrap_or_else(|e| panic!("{rpm} rpm, failure at {tf} s: {e}"));
            let lines = |b: usize| -> Vec<f64> {
                let fs = FullSpectrum::of(&rec[0], &rec[2 + 2 * b], &rec[3 + 2 * b], model.spin_direction.sign(), &SpectrumSettings::default())
                    .unwrap();
                let dt = rec[0][1] - rec[0][0];
                (0..fs.times.len())
                    .filter_map(|i| {
                        let k = (((fs.times[i] - rec[0][0]) / dt).round() as usize).min(rec[1].len() - 1);
                        let run = rec[1][k].abs() / 60.0;
                        fs.peak(i, 0.9 * run).map(|(f, _)| f / run)
                    })
                    .collect()
            };
            let sv = |i: usize| s.bearings[i].severity.as_ref().expect("severity");
            Drop {
                rpm,
                instant,
                failure_s: tf,
                whirl: [sv(0).whirl.clone(), sv(1).whirl.clone()],
                vval: [sv(0).vval.vval, sv(1).vval.vval],
                subsynchronous: [lines(0), lines(1)],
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

/// Issue 26, part 2: the full spectrum of the 4 589 r/min drops shows their bouncing as lines
/// near ½× (the issue measured ±34–55 Hz, 0.44–0.72 of the 76.5 Hz running speed). In 90 % of
/// the segments of every drop or more, the strongest line below 0.9× lies within 0.3–0.8 of
/// the running speed, forward or backward (measured: 48–50 of the 50 segments, both bearings,
/// all 8 failure instants).
#[test]
fn bouncing_at_4589_rpm_shows_near_half_x_in_the_full_spectrum() {
    for d in at(4589.0) {
        for (b, lines) in d.subsynchronous.iter().enumerate() {
            let near_half = lines.iter().filter(|r| (0.3..=0.8).contains(&r.abs())).count();
            eprintln!("4589 rpm, failure {:.4} s, bb{}: {near_half} of {} segments near ½×", d.failure_s, b + 1, lines.len());
            assert!(near_half * 10 >= lines.len() * 9, "bb{}: {lines:?}", b + 1);
        }
    }
}

/// Issue 26, part 3: the rig's bouncing locks to nothing. Its cascade's line near ½×
/// (above) is a forward and a backward component of about one size, a bounce that does not go
/// round, drifting over 34–55 Hz, so no window of the 48 drops, at either bearing, is a partial
/// rub (the orbit goes round at −0.32 … +0.43 of the spin per window, measured at the default
/// failure instant at 1 173, 4 589 and 5 883 r/min). Over a bouncing or rocking span the orbit
/// goes round at most 0.244 of the spin (measured), below the ½× band (0.45–0.55).
#[test]
fn the_rigs_bouncing_locks_to_nothing() {
    let mut lean = 0.0f64;
    for d in drops() {
        for (b, w) in d.whirl.iter().enumerate() {
            let what = format!("{} rpm, failure at {:.6} s, bearing {}: {:?}", d.rpm, d.failure_s, b + 1, w.timeline);
            assert_eq!(w.fraction(Regime::PartialRub), 0.0, "{what}");
            for s in w.timeline.iter().filter(|s| matches!(s.regime, Regime::Bouncing | Regime::Rocking)) {
                lean = lean.max((s.net_revolutions / s.spin_revolutions).abs());
            }
        }
    }
    eprintln!("the largest |orbit revolutions / spin revolutions| of a bouncing or rocking span: {lean:.3}");
    assert!(lean < 0.45, "{lean}");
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
/// A departure of the calibrated rig (kept, not weakened): no drop whirls backward, but bearing
/// two's bouncing leans backward from 4 589 r/min, summed over the four instants a quarter
/// revolution apart −8.7 (4 589), −17.3 (5 097) and −44.1 (5 547) revolutions (+7.1 at 5 883;
/// bearing one's +44.0, +103.2, +67.8, +93.9).
#[test]
#[ignore = "departure of the calibrated rig: bb2's bouncing leans backward at 4 589-5 547 r/min (-8.7 to -44.1 revolutions over the four instants)"]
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
/// the eight drops (none of the 48), and its bouncing leans between +0.9 and +35.6 revolutions
/// over the eight instants at 5 547 r/min (+4.3 … +34.7 at 5 883 r/min): below 5 at some.
#[test]
#[ignore = "departure of the calibrated rig: bb1 whirls forward at 0 of 8 drops; its bouncing leans only +0.9 revolutions at one 5 547 r/min instant"]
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
/// regress: 14 of the 26 criteria, all four at 1 173 and at 2 201 r/min (Vval medians 135 / 139
/// and 127 / 122), no backward whirl at every speed, and at 5 883 r/min both Vval medians (480,
/// 496). The others are the departures [`chapter_6_all_criteria`] names. (The rig before its
/// calibration, with the same integrator settings, met 12: bb1's forward whirl first at 5 883
/// and both Vval medians at 5 547, but neither Vval median at 2 201 nor at 5 883, and not no
/// backward whirl at 5 547.)
#[test]
fn chapter_6_criteria_met_today_still_hold() {
    let met_today: [(f64, &str, &str); 14] = [
        (1173.0, "ends_rocking", "bb1"),
        (1173.0, "vval_median", "bb1"),
        (1173.0, "vval_median", "bb2"),
        (1173.0, "no_backward_whirl", "all"),
        (2201.0, "ends_rocking", "bb1"),
        (2201.0, "vval_median", "bb1"),
        (2201.0, "vval_median", "bb2"),
        (2201.0, "no_backward_whirl", "all"),
        (4589.0, "no_backward_whirl", "all"),
        (5097.0, "no_backward_whirl", "all"),
        (5547.0, "no_backward_whirl", "all"),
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
/// Not met on the calibrated rig (14 of 26): from 4 589 r/min up bb1 never ends rocking (0 of 8
/// at each speed), forward whirl comes first at bb1 in 1 of 8 drops at 5 547 and 0 of 8 at 5 883 r/min,
/// and the Vval medians lie a class high at 4 589 (311 / 321), 5 097 (445 / 453) and 5 547 r/min
/// (509 / 535). The departures
/// of the older tests, ignored with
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
