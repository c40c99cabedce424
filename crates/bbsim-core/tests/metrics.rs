//! The severity figures of thesis chapter 5 (docs/severity.md) on synthetic records with known
//! answers.

use bbsim_core::metrics::{
    bouncing_weight, sector_angle, vval, BearingSeverity, Impulse, Rdq, RdqClass, RdqParams, Regime, SeverityParams,
    Vval, VvalClass, Whirl, WhirlParams,
};
use std::f64::consts::{PI, TAU};

const FS: f64 = 10_000.0;
const C: f64 = 290e-6;

/// A circular orbit of radius r at f Hz (positive: counter-clockwise), `n` samples at 10 kHz,
/// starting at angle `phase`.
fn circle(r: f64, f: f64, n: usize, phase: f64) -> (Vec<f64>, Vec<f64>) {
    (0..n)
        .map(|i| {
            let a = phase + TAU * f * i as f64 / FS;
            (r * a.cos(), r * a.sin())
        })
        .unzip()
}

/// Vval of a circle is 2π·f·r/c; the polygon of the samples is shorter than the arc by
/// (Δθ)²/24 = 4e-5 at 50 Hz, hence the tolerance 1e-4.
#[test]
fn circular_orbit_gives_the_closed_form_vval() {
    for (r, f) in [(C, 50.0), (0.5 * C, 20.0), (C, -73.0)] {
        let (x, y) = circle(r, f, 20_000, 0.3);
        let v = vval(&x, &y, C, FS, 1000);
        let exact = TAU * f.abs() * r / C;
        assert!(!v.short_record && v.windows == 19, "{v:?}");
        assert!((v.vval - exact).abs() < 1e-4 * exact, "f = {f}: Vval {} vs {exact}", v.vval);
        // Dval is the path of one window over c: Vval·n/fs
        assert!((v.dval - exact * 1000.0 / FS).abs() < 1e-4 * exact);
    }
}

/// Shorter than the window: the whole record is the window, and the result says so.
#[test]
fn record_shorter_than_the_window() {
    let (x, y) = circle(C, 50.0, 500, 0.0);
    let v = vval(&x, &y, C, FS, 60_000);
    assert!(v.short_record && v.windows == 0);
    let exact = TAU * 50.0;
    assert!((v.vval - exact).abs() < 1e-4 * exact, "{}", v.vval);
    // empty and single-sample records are zero, not NaN
    assert_eq!(vval(&[], &[], C, FS, 1000).vval, 0.0);
    assert_eq!(vval(&[1e-4], &[0.0], C, FS, 1000).vval, 0.0);
}

/// The live calculator: after every sample its value equals the batch value of the record so
/// far.
#[test]
fn incremental_vval_equals_the_batch_vval() {
    // a wandering orbit with bounces: a deterministic pseudo-random walk
    let mut seed = 7u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let (mut x, mut y) = (vec![0.0], vec![-C]);
    for _ in 0..7_000 {
        let (a, b) = (x[x.len() - 1] + 2e-6 * rnd(), y[y.len() - 1] + 2e-6 * rnd());
        x.push(a);
        y.push(b);
    }
    let mut live = Vval::new(C, FS, 1000);
    for i in 0..x.len() {
        live.push(x[i], y[i]);
        if i % 997 == 0 || i == x.len() - 1 {
            assert_eq!(live.result(), vval(&x[..=i], &y[..=i], C, FS, 1000), "after sample {i}");
        }
    }
    assert_eq!(live.result().windows, 7);
}

/// The sector frame of docs/severity.md#sector-angle: bottom weight 0, top 1 000, and each sector
/// its weight of (5.5), for both spin directions (the 500 and 50 sectors on the side backward whirl
/// climbs: for clockwise spin the right, +x, as section 5.2.1.3 says; mirrored for
/// counter-clockwise).
#[test]
fn bouncing_factor_sectors() {
    let bf_at = |x: f64, y: f64, spin: f64| bouncing_weight(sector_angle(x, y, spin));
    for spin in [-1.0, 1.0] {
        assert_eq!(bf_at(0.0, -C, spin), 0.0, "bottom");
        assert_eq!(bf_at(0.0, C, spin), 1000.0, "top");
    }
    // sector centres: φ → weight; a point at φ is (x, y) = (∓cos φ, −sin φ)·c
    let table = [(0.125, 30.0), (0.5, 0.0), (0.875, 50.0), (1.125, 500.0), (1.5, 1000.0), (1.875, 300.0)];
    for (frac, weight) in table {
        let phi = frac * PI;
        for spin in [-1.0f64, 1.0] {
            let sx = if spin < 0.0 { -1.0 } else { 1.0 };
            let (x, y) = (sx * phi.cos() * C, -phi.sin() * C);
            assert!((sector_angle(x, y, spin) - phi).abs() < 1e-12);
            assert_eq!(bf_at(x, y, spin), weight, "φ = {frac}π, spin {spin}");
        }
    }
    // clockwise: the upper 500 and lower 50 sectors on the right, 300 and 30 on the left
    assert_eq!(bf_at(C * 0.9, C * 0.3, -1.0), 500.0);
    assert_eq!(bf_at(C * 0.9, -C * 0.3, -1.0), 50.0);
    assert_eq!(bf_at(-C * 0.9, C * 0.3, -1.0), 300.0);
    assert_eq!(bf_at(-C * 0.9, -C * 0.3, -1.0), 30.0);
    // counter-clockwise: mirrored
    assert_eq!(bf_at(-C * 0.9, C * 0.3, 1.0), 500.0);
    assert_eq!(bf_at(C * 0.9, C * 0.3, 1.0), 300.0);
    // resting at the bottom: BF = 0 and RDQ = 0 whatever the force
    let mut r = Rdq::new(params(false));
    for _ in 0..100 {
        r.push(0.0, -(C + 1e-5), 400.0);
    }
    assert_eq!(r.result().bouncing_factor, 0.0);
    assert_eq!(r.result().rdq, 0.0);
}

fn params(vertical: bool) -> RdqParams {
    RdqParams {
        clearance: C,
        stiffness: 1e8,
        damping: 2000.0,
        rotor_mass: 4.0,
        rated_speed: 800.0,
        max_force: 1e4,
        spin_sign: -1.0,
        vertical,
        fs: FS,
        scale: 1.0,
        centripetal_in_contact_only: false,
    }
}

/// RDQ by hand. (1) Pressed 10 µm into the top of the clearance at half the rated speed: BF =
/// 1000, Fn = K·δ = 1 000 N, no orbit, g = 0.5·1000/1e4 = 0.05 at every sample, so
/// RDQ = 1000·(0.05 + 0.05) = 100 exactly. (2) Rolling round the whole clearance at radius
/// c + δ and orbit speed ω: the sector weights average to (1000·½π + (500+300+50+30)·¼π)/2π =
/// 360 (no sample on a sector edge), g = (Ω/Ω_r)·(K·δ + m·s·ω²)/F_max at every sample.
#[test]
fn rdq_by_hand() {
    let p = params(false);
    let mut r = Rdq::new(p);
    for _ in 0..50 {
        r.push(0.0, C + 1e-5, -400.0);
    }
    let res = r.result();
    assert_eq!(res.bouncing_factor, 1000.0);
    assert!((res.rdq - 100.0).abs() < 1e-9, "{res:?}");
    assert_eq!(res.class(), RdqClass::LowSpeedForwardWhirl);

    let (s, f) = (C + 1e-5, 50.0);
    let w = TAU * f;
    // 200 samples a revolution, offset half a sample from the sector edges (multiples of 45°)
    let (x, y) = circle(s, -f, 20_000, PI / 200.0);
    let mut r = Rdq::new(p);
    for i in 0..x.len() {
        r.push(x[i], y[i], -400.0);
    }
    let res = r.result();
    assert!((res.bouncing_factor - 360.0).abs() < 1e-9, "BF {}", res.bouncing_factor);
    let g = 0.5 * (1e8 * 1e-5 + 4.0 * s * w * w) / 1e4;
    // the orbit speed from central differences of the samples: sin(Δθ)/Δθ, 1.6e-4 at 50 Hz
    assert!((res.rdq - 360.0 * 2.0 * g).abs() < 1e-3 * res.rdq, "RDQ {} vs {}", res.rdq, 720.0 * g);
    // vertical machine: BF = 1
    let mut r = Rdq::new(params(true));
    for i in 0..x.len() {
        r.push(x[i], y[i], -400.0);
    }
    assert_eq!(r.result().bouncing_factor, 1.0);
}

#[test]
fn classes_of_tables_5_and_6() {
    assert_eq!(RdqClass::of(0.5), RdqClass::IdealRocking);
    assert_eq!(RdqClass::of(1.0), RdqClass::RockingMinorBouncing);
    assert_eq!(RdqClass::of(4999.0), RdqClass::HighSpeedForwardOrLowSpeedBackwardWhirl);
    assert_eq!(RdqClass::of(5000.0), RdqClass::HighSpeedBackwardWhirl);
    assert_eq!(VvalClass::of(89.9), VvalClass::IdealRocking);
    assert_eq!(VvalClass::of(90.0), VvalClass::RockingMinorBouncing);
    assert_eq!(VvalClass::of(249.0), VvalClass::LowSpeedForwardWhirl);
    assert_eq!(VvalClass::of(250.0), VvalClass::HighSpeedForwardOrLowSpeedBackwardWhirl);
    assert_eq!(VvalClass::of(501.0), VvalClass::HighSpeedBackwardWhirl);
}

/// A circle in the clearance is whirl, forward when it turns with the spin and backward
/// against it, for both spin directions, at its own frequency (5 revolutions per 0.1 s window).
#[test]
fn whirl_direction_and_frequency_for_both_spins() {
    for spin in [-1.0, 1.0] {
        for orbit in [-1.0, 1.0] {
            let (x, y) = circle(C, orbit * 50.0, 10_000, 0.1);
            let mut w = Whirl::new(WhirlParams::new(C, FS, spin));
            for i in 0..x.len() {
                w.push(x[i], y[i]);
            }
            let s = w.summary();
            let expected = if spin * orbit > 0.0 { Regime::ForwardWhirl } else { Regime::BackwardWhirl };
            assert_eq!(s.dominant, expected, "spin {spin}, orbit {orbit}");
            assert_eq!(s.fraction(expected), 1.0);
            assert!((s.max_whirl_frequency_hz - 50.0).abs() < 1e-9, "{}", s.max_whirl_frequency_hz);
        }
    }
}

/// The whirl figures of 1 s of the orbit `f(t)` at FS, clockwise spin.
fn classify(f: &dyn Fn(f64) -> (f64, f64)) -> bbsim_core::metrics::WhirlSummary {
    let mut w = Whirl::new(WhirlParams::new(C, FS, -1.0));
    for i in 0..10_000 {
        let (x, y) = f(i as f64 / FS);
        w.push(x, y);
    }
    w.summary()
}

/// Rocking (swinging ±17° in the bottom of the clearance), bouncing (radial bounces, an impact
/// every 20 ms) and free (a levitated orbit well inside the clearance).
#[test]
fn rocking_bouncing_and_free_regimes() {
    let rocking = classify(&|t| {
        let a = -PI / 2.0 + 0.3 * (TAU * 2.0 * t).sin();
        (C * a.cos(), C * a.sin())
    });
    assert_eq!(rocking.dominant, Regime::Rocking);
    let bouncing = classify(&|t| {
        let phase = (t * 50.0).fract(); // 0 → 1 every 20 ms: at the clearance for the first tenth
        let r = if phase < 0.1 { C } else { C * (1.0 - 0.5 * (PI * (phase - 0.1) / 0.9).sin()) };
        (0.0, -r)
    });
    assert_eq!(bouncing.dominant, Regime::Bouncing);
    assert_eq!(bouncing.max_whirl_frequency_hz, 0.0);
    let free = classify(&|t| (0.1 * C * (TAU * 68.0 * t).cos(), 0.1 * C * (TAU * 68.0 * t).sin()));
    assert_eq!(free.dominant, Regime::Free);
}

/// Bounces are not whirl: a bounce across the centre (the orbit angle jumps by ±π near it) and
/// hops along the clearance (1.5 revolutions per window, touching a third of the time) are
/// bouncing, leaning in their direction; the same turn in contact is whirl.
#[test]
fn bounces_across_the_centre_and_hops_along_the_clearance_are_not_whirl() {
    // straight bounces through (almost) the centre, 1 µm to the side, every 10 ms: without the
    // centre guard each crossing adds ±π
    let across = classify(&|t| {
        let s = (TAU * 50.0 * t).sin();
        (1e-6 * (TAU * 25.0 * t).cos(), C * s.signum() * s.abs().sqrt())
    });
    assert_eq!(across.dominant, Regime::Bouncing, "{across:?}");
    assert_eq!(across.fraction(Regime::ForwardWhirl) + across.fraction(Regime::BackwardWhirl), 0.0);
    // hops: the angle advances 1.5 revolutions per 0.1 s against the spin, the radius dips to
    // 0.7 c between impacts, at the clearance for about a third of each hop
    let hop = |t: f64| {
        let a = TAU * 15.0 * t;
        let ph = (t * 200.0).fract();
        let r = if ph < 0.33 { C } else { C * (1.0 - 0.3 * (PI * (ph - 0.33) / 0.67).sin()) };
        (r * a.cos(), r * a.sin())
    };
    let hops = classify(&hop);
    assert_eq!(hops.dominant, Regime::Bouncing, "{hops:?}");
    assert_eq!(hops.timeline.len(), 1);
    let lean = hops.timeline[0].net_revolutions;
    assert!((lean + 15.0).abs() < 0.05, "clockwise spin, counter-clockwise hops: {lean} revolutions backward");
    // the same turn in contact is whirl
    let rolling = classify(&|t| {
        let a = TAU * 15.0 * t;
        (C * a.cos(), C * a.sin())
    });
    assert_eq!(rolling.dominant, Regime::BackwardWhirl);
    assert!((rolling.max_whirl_frequency_hz - 15.0).abs() < 1e-6);
}

/// 1 s of a rub orbit at FS under a clockwise spin of 50 Hz: the orbit goes round at
/// `ratio(t)` of the spin (> 0 with it), its radius swelling from 0.58·c to the clearance once
/// per orbit period, at the same place (at the clearance for a fifth of it). The rotor speed is
/// pushed when `with_speed`.
fn rub(ratio: &dyn Fn(f64) -> f64, with_speed: bool) -> bbsim_core::metrics::WhirlSummary {
    let (spin, f_spin) = (-1.0, 50.0);
    let mut w = Whirl::new(WhirlParams::new(C, FS, spin));
    let mut phase: f64 = 0.0;
    for i in 0..10_000 {
        let t = i as f64 / FS;
        let r = C * (0.8 + 0.22 * phase.cos()).min(1.0);
        let a = spin * phase;
        w.push_sample(t, r * a.cos(), r * a.sin(), spin * TAU * f_spin * if with_speed { 1.0 } else { 0.0 }, None);
        phase += TAU * ratio(t) * f_spin / FS;
    }
    w.summary()
}

/// Issue 26, part 3: an orbit that touches once per period and goes round locked to 1×, ½× or
/// ⅓× of the spin, forward or backward, is a partial rub named with its locking ratio, from
/// its second window on (the first has no window before it to confirm the lock); its touches
/// per spin revolution are the ratio. Locked to nothing (0.7×) it stays bouncing, and so does
/// a locked orbit when the rotor speed is not known.
#[test]
fn partial_rub_is_named_with_its_locking_ratio() {
    for (ratio, label) in [
        (1.0, "partial rub, forward, 1×"),
        (0.5, "partial rub, forward, ½×"),
        (1.0 / 3.0, "partial rub, forward, ⅓×"),
        (-0.5, "partial rub, backward, ½×"),
        (-1.0, "partial rub, backward, 1×"),
    ] {
        let s = rub(&|_| ratio, true);
        let what = format!("{label}: {:?}", s.timeline);
        assert_eq!(s.dominant, Regime::PartialRub, "{what}");
        assert!((s.fraction(Regime::PartialRub) - 0.9).abs() < 1e-12, "{what}");
        let last = s.timeline.last().unwrap();
        assert_eq!(last.label(), label, "{what}");
        assert_eq!(s.timeline.len(), 2, "{what}");
        assert!((last.start_s - 0.1).abs() < 1e-9 && (last.end_s - 1.0).abs() < 1e-9, "{what}");
        let lock = last.lock.unwrap();
        assert!((lock.ratio() - ratio.abs()).abs() < 1e-12, "{what}");
        // one touch per orbit period: 45 spin revolutions hold 45·|ratio| touches, ± one
        let tpr = last.touches_per_revolution().unwrap();
        assert!((tpr - ratio.abs()).abs() <= 1.0 / 45.0 + 1e-9, "{tpr}: {what}");
        assert!((last.spin_revolutions - 45.0).abs() < 1e-6, "{what}");
    }
    let unlocked = rub(&|_| 0.7, true);
    assert_eq!(unlocked.dominant, Regime::Bouncing, "{unlocked:?}");
    assert_eq!(unlocked.fraction(Regime::PartialRub), 0.0);
    let tpr = unlocked.timeline[0].touches_per_revolution().unwrap();
    assert!((tpr - 0.7).abs() < 0.03, "{tpr}");
    let blind = rub(&|_| 0.5, false);
    assert_eq!(blind.fraction(Regime::PartialRub), 0.0, "{blind:?}");
    assert_eq!(blind.timeline[0].touches_per_revolution(), None);
}

/// One window alone locked (a ratio passing ½× for 0.1 s between windows at 0.7×) is not a
/// partial rub; two in a row are, and a change of the ratio (½× to ⅓×) starts a new span.
#[test]
fn partial_rub_needs_two_windows_locked_alike() {
    let once = rub(&|t| if (0.4..0.5).contains(&t) { 0.5 } else { 0.7 }, true);
    assert_eq!(once.fraction(Regime::PartialRub), 0.0, "{:?}", once.timeline);
    let twice = rub(&|t| if (0.4..0.6).contains(&t) { 0.5 } else { 0.7 }, true);
    assert!((twice.fraction(Regime::PartialRub) - 0.1).abs() < 1e-12, "{:?}", twice.timeline);
    let change = rub(&|t| if t < 0.5 { 0.5 } else { 1.0 / 3.0 }, true);
    let labels: Vec<String> = change.timeline.iter().map(|s| s.label()).collect();
    assert_eq!(
        labels,
        ["bouncing", "partial rub, forward, ½×", "bouncing", "partial rub, forward, ⅓×"],
        "{:?}",
        change.timeline
    );
}

/// The timeline merges windows of one regime and keeps their times: 0.3 s rocking, 0.2 s
/// forward whirl, 0.5 s rocking, sampled from t = 2 s (the orbit is continuous at the joins).
#[test]
fn regime_timeline_merges_windows() {
    let mut w = Whirl::new(WhirlParams::new(C, FS, 1.0));
    for i in 0..10_000 {
        let t = 2.0 + i as f64 / FS;
        let (x, y) = if (3000..5000).contains(&i) {
            let a = -PI / 2.0 + TAU * 40.0 * (t - 2.3);
            (C * a.cos(), C * a.sin())
        } else {
            let a = -PI / 2.0 + 0.3 * (TAU * 5.0 * (t - 2.0)).sin();
            (C * a.cos(), C * a.sin())
        };
        w.push_at(t, x, y);
    }
    let s = w.summary();
    let got: Vec<(Regime, f64, f64)> = s.timeline.iter().map(|r| (r.regime, r.start_s, r.end_s)).collect();
    let want = [(Regime::Rocking, 2.0, 2.3), (Regime::ForwardWhirl, 2.3, 2.5), (Regime::Rocking, 2.5, 3.0)];
    assert_eq!(got.len(), 3, "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert_eq!(g.0, w.0);
        assert!((g.1 - w.1).abs() < 1e-9 && (g.2 - w.2).abs() < 1e-9, "{got:?}");
    }
    assert!((s.timeline[1].max_whirl_frequency_hz - 40.0).abs() < 1e-6);
    // 8 revolutions less the one sample step (1/250 rev) that falls in the next window
    assert!((s.timeline[1].net_revolutions - 8.0).abs() < 0.005, "{:?}", s.timeline[1]);
}

/// Impulse of a constant force F over T: F·T, and F per second.
#[test]
fn impulse_of_a_constant_force() {
    let mut i = Impulse::new();
    for k in 0..=1000 {
        i.push(k as f64 / FS, 250.0);
    }
    assert!((i.impulse() - 25.0).abs() < 1e-9);
    assert!((i.per_second() - 250.0).abs() < 1e-9);
    assert_eq!(Impulse::new().per_second(), 0.0);
}

/// The combined accumulator gives what its parts give.
#[test]
fn bearing_severity_combines_its_parts() {
    let mut p = SeverityParams::new(C, -1.0);
    p.rdq = Some(params(false));
    let mut all = BearingSeverity::new(&p);
    let (x, y) = circle(C + 1e-5, -40.0, 12_000, 0.05);
    for i in 0..x.len() {
        all.push(i as f64 / FS, x[i], y[i], -400.0, Some(1000.0));
    }
    let s = all.result();
    assert_eq!(s.samples, 12_000);
    assert_eq!(s.vval, vval(&x, &y, C, FS, 1000));
    assert!(s.vvala.short_record);
    assert!((s.impulse_per_second_n.unwrap() - 1000.0).abs() < 1e-9);
    assert_eq!(s.whirl.dominant, Regime::ForwardWhirl);
    assert!(s.rdq.unwrap().rdq > 0.0);
    // no force, no RDQ parameters: those figures are absent, the rest is there
    let mut bare = BearingSeverity::new(&SeverityParams::new(C, -1.0));
    for i in 0..x.len() {
        bare.push(i as f64 / FS, x[i], y[i], -400.0, None);
    }
    let b = bare.result();
    assert!(b.impulse_n_s.is_none() && b.rdq.is_none());
    assert_eq!(b.vval, s.vval);
}

/// Whip: a backward whirl at 0.6·f_c or more of the bearing's contact frequency; below, or
/// forward, or without a contact frequency, it stays backward (forward) whirl. The peak normal
/// force of each revolution, growing as e^{λt}, gives the window's growth rate λ and the
/// diagnosis of a growing backward whirl (frequency over the last revolutions, λ, peak).
#[test]
fn whip_is_a_fast_backward_whirl_and_its_force_growth_is_fitted() {
    let fc = 500.0;
    for (f, spin, with_fc, expected) in [
        (310.0, -1.0, true, Regime::Whip),
        (290.0, -1.0, true, Regime::BackwardWhirl),
        (310.0, 1.0, true, Regime::ForwardWhirl),
        (310.0, -1.0, false, Regime::BackwardWhirl),
    ] {
        let mut p = WhirlParams::new(C, FS, spin);
        p.contact_frequency_hz = with_fc.then_some(fc);
        let mut w = Whirl::new(p);
        let (x, y) = circle(C, f, 3000, 0.0);
        let lambda = 4.0;
        for i in 0..x.len() {
            let t = i as f64 / FS;
            // one force pulse per revolution, peaking at 1 kN·e^{λt}
            let pulse = (0.5 + 0.5 * (TAU * f * t).cos()).powi(8);
            w.push_sample(t, x[i], y[i], 0.0, Some(1e3 * (lambda * t).exp() * pulse));
        }
        let s = w.summary();
        assert_eq!(s.dominant, expected, "{f} Hz, spin {spin}, f_c {with_fc}");
        assert_eq!(s.fraction(expected), 1.0);
        let g = s.timeline[0].max_growth_rate_per_s.expect("a growth rate");
        // peaks are read at 10 kHz samples of a 310 Hz pulse: their times are off by up to
        // half a sample (5e-5 s), their heights by the pulse's curvature (< 2 %); λ to 2 %
        assert!((g - lambda).abs() < 0.02 * lambda, "growth {g} /s");
        let d = w.growing_backward_whirl();
        if expected == Regime::ForwardWhirl {
            assert!(d.is_none());
        } else {
            let d = d.expect("a diagnosis");
            assert_eq!(d.regime, expected);
            assert!((d.frequency_hz - f).abs() < 0.01 * f, "{}", d.frequency_hz);
            assert!((d.growth_rate_per_s - lambda).abs() < 0.02 * lambda, "{}", d.growth_rate_per_s);
            // the largest peak is that of the last complete revolution (of two before the end)
            let (lo, hi) = (1e3 * (lambda * (0.3 - 2.0 / f)).exp(), 1e3 * (lambda * 0.3f64).exp());
            assert!(
                d.peak_force_n > 0.95 * lo && d.peak_force_n <= hi,
                "peak {} N, not in [{lo}, {hi}]",
                d.peak_force_n
            );
        }
    }
    // a decaying force is no diagnosis
    let mut w = Whirl::new(WhirlParams { contact_frequency_hz: Some(fc), ..WhirlParams::new(C, FS, -1.0) });
    let (x, y) = circle(C, 310.0, 2000, 0.0);
    for i in 0..x.len() {
        let t = i as f64 / FS;
        w.push_sample(t, x[i], y[i], 0.0, Some(1e3 * (-3.0 * t).exp() * (1.0 + (TAU * 310.0 * t).cos())));
    }
    assert!(w.growing_backward_whirl().is_none());
}
