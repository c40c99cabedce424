//! Sensor run-out and surface non-circularity (thesis sections 3.4.3, 4.7, 8.2.4; issue 6):
//! a once-per-revolution profile on the sensors gives the closed-form synchronous reading of a
//! rotor on linear AMBs; the controller model chases it; on the contact surface, a rotor
//! resting in its bearing rides on the profile; and the model-file forms and errors.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use bbsim_core::io::{load_model, parse_model};
use bbsim_core::simulation::Simulation;

mod common;
use common::{column as col, component, point_rotor};

/// `points` samples of a*cos(ψ − phase) over one revolution, as `angle`/`offset` arrays.
fn harmonic_table(a_um: f64, phase_deg: f64, points: usize) -> String {
    let angles: Vec<String> = (0..points).map(|i| format!("\"{} deg\"", 360.0 * i as f64 / points as f64)).collect();
    let offsets: Vec<String> = (0..points)
        .map(|i| format!("\"{:.17e} um\"", a_um * (TAU * i as f64 / points as f64 - phase_deg.to_radians()).cos()))
        .collect();
    format!("angle = [{}]\noffset = [{}]\n", angles.join(", "), offsets.join(", "))
}

/// Runs `model`, returning the channel names and every sample.
fn record(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let model = parse_model(text, "runout").unwrap();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let mut rows = Vec::new();
    sim.run(|v| rows.push(v.to_vec()), |_, _| {}).unwrap();
    (ch, rows)
}

/// Two linear AMBs (k, c each) at the rotor's ends, a once-per-rev profile a·cos ψ on both
/// sensors. The probes read r(−θ) = a·cos Ωt on x, so the translation obeys
/// M·ẍ = −2k(x + r) − 2c(ẋ + ṙ): the reading x + r is −MΩ²/(2k − MΩ² + 2icΩ)·a·e^{iΩt}, the
/// same on y a quarter period later. Tolerance 1e-4 of a: the spline's error on 72 points is
/// 8e-7·a, the integrator's (rtol 1e-9) far below, and the transient has decayed to e^−54.
#[test]
fn once_per_rev_runout_gives_the_closed_form_synchronous_reading() {
    let a = 10e-6;
    // the same profile as a 72-point table and as one exact harmonic
    for profile in [harmonic_table(a * 1e6, 0.0, 72), "harmonics = [{ order = 1, amplitude = \"10 um\" }]\n".into()] {
        closed_form_reading(&profile, a);
    }
}

fn closed_form_reading(profile: &str, a: f64) {
    let (k, c) = (4e5, 300.0);
    let text = point_rotor(&format!(
        r#"{symmetric}[[runout]]
stations = ["left", "right"]
acts_on = ["sensor"]
{profile}
[environment]
gravity = [0, 0, 0]
[event]
drop_speed = "3000 rpm"
never_fail = true
end_time = "1.2 s"
[solver]
rtol = 1e-9
"#,
        symmetric = common::linear_amb_pair(k, c),
    ));
    let model = parse_model(&text, "runout").unwrap();
    let m = model.rotor.total_mass();
    let w = 3000.0 * PI / 30.0;
    // expected reading (x): −MΩ²·a / (2k − MΩ² + 2icΩ)
    let (dr, di) = (2.0 * k - m * w * w, 2.0 * c * w);
    let den = dr * dr + di * di;
    let expect = (-m * w * w * a * dr / den, m * w * w * a * di / den);
    let (ch, rows) = record(&text);
    for amb in ["amb1", "amb2"] {
        let x = component(&rows, col(&ch, &format!("{amb}_sensor_x_m")), 1.0, w, 1.0);
        // y: r(π/2 − θ) = a·sin Ωt = Re(−i·a·e^{iΩt}): the x phasor times −i
        let y = component(&rows, col(&ch, &format!("{amb}_sensor_y_m")), 1.0, w, 1.0);
        let y_as_x = (-y.1, y.0);
        for (what, got) in [("x", x), ("y", y_as_x)] {
            let err = (got.0 - expect.0).hypot(got.1 - expect.1);
            assert!(
                err < 1e-4 * a,
                "{amb} {what}: {got:?}, expected {expect:?} (|R|/a = {})",
                expect.0.hypot(expect.1) / a
            );
        }
        // nothing at 2×: the profile is a pure first harmonic
        let x2 = component(&rows, col(&ch, &format!("{amb}_sensor_x_m")), 1.0, w, 2.0);
        assert!(x2.0.hypot(x2.1) < 1e-4 * a, "{amb}: 2× component {x2:?}");
    }
    // and the rotor itself moves: |X| = |R − a| (the bearing channel is the middle node)
    let xb = component(&rows, col(&ch, "bb1_x_m"), 1.0, w, 1.0);
    let x_expect = (expect.0 - a, expect.1);
    assert!((xb.0 - x_expect.0).hypot(xb.1 - x_expect.1) < 1e-4 * a, "rotor orbit {xb:?} vs {x_expect:?}");
}

/// The controller model acts on the reading with run-out: with two AMBs of the default
/// controller and a 20 µm once-per-rev profile, the reading minus the sensor node's position
/// is exactly r(−θ) (to the spline error), and the rotor, which without run-out (and
/// without unbalance) does not move at 1×, now whirls synchronously.
#[test]
fn the_controller_chases_the_runout_it_reads() {
    let a = 20e-6;
    let model = |runout: bool| {
        point_rotor(&format!(
            r#"[[ambs]]
name = "amb1"
station = "left"
[[ambs]]
name = "amb2"
station = "right"
[[backup_bearings]]
name = "bb1"
station = "left"
clearance = "5 mm"
[[backup_bearings]]
name = "bb2"
station = "right"
clearance = "5 mm"
{}
[event]
drop_speed = "6000 rpm"
never_fail = true
end_time = "0.6 s"
"#,
            if runout {
                format!("[[runout]]\nstations = [\"left\", \"right\"]\n{}", harmonic_table(a * 1e6, 30.0, 36))
            } else {
                String::new()
            }
        ))
    };
    let w = 6000.0 * PI / 30.0;
    let (ch, rows) = record(&model(true));
    let (s, b) = (col(&ch, "amb1_sensor_x_m"), col(&ch, "bb1_x_m"));
    let (sy, by) = (col(&ch, "amb1_sensor_y_m"), col(&ch, "bb1_y_m"));
    // reading − node = r(−θ) = a·cos(−Ωt − 30°) on x, r(π/2 − θ) on y (spline error 1.2e-5·a)
    for r in rows.iter().filter(|r| r[0] > 0.0) {
        let theta = w * r[0];
        let rx = a * (-theta - 30f64.to_radians()).cos();
        let ry = a * (FRAC_PI_2 - theta - 30f64.to_radians()).cos();
        assert!((r[s] - r[b] - rx).abs() < 2e-5 * a, "t = {}: x run-out {} vs {rx}", r[0], r[s] - r[b]);
        assert!((r[sy] - r[by] - ry).abs() < 2e-5 * a, "t = {}: y run-out {} vs {ry}", r[0], r[sy] - r[by]);
    }
    let orbit = |rows: &[Vec<f64>], ch: &[String]| {
        let x = component(rows, col(ch, "bb1_x_m"), 0.3, w, 1.0);
        x.0.hypot(x.1)
    };
    let (ch0, rows0) = record(&model(false));
    let (with, without) = (orbit(&rows, &ch), orbit(&rows0, &ch0));
    assert!(with > 0.05 * a, "the controller follows the run-out: 1× orbit {with} m");
    assert!(without < 1e-3 * with, "without run-out there is no 1× motion: {without} m");
}

/// A rotor resting in its bearing (no AMBs, no friction, no drag) turning slowly at 60 rpm
/// with a 20 µm once-per-rev profile on the contact surface: the contact point is at the
/// bottom, φ_n = −π/2, so the centre rides at y = −(c − r(−π/2 − θ) + Mg/K) and the penetration
/// stays Mg/K. The 1 Hz excitation is 200× below the contact's natural frequency, so the
/// quasi-static form holds to (1/200)² and the damping term C·ṙ adds 1e-3·a: tolerance 3e-3·a.
#[test]
fn a_resting_rotor_rides_on_the_contact_profile() {
    let (a, c, k) = (20e-6, 290e-6, 1e7);
    let text = point_rotor(&format!(
        r#"[[backup_bearings]]
name = "bb1"
station = "middle"
clearance = "{} um"
stiffness = {k}
damping = 500
friction = 0
race_drag = "none"
[[runout]]
station = "middle"
{}
[drag]
windage = "none"
[event]
drop_speed = "60 rpm"
initial_position = [0, "-290 um"]
end_time = "2 s"
[solver]
rtol = 1e-8
"#,
        c * 1e6,
        harmonic_table(a * 1e6, 0.0, 72)
    ));
    let model = parse_model(&text, "resting").unwrap();
    let static_delta = model.rotor.total_mass() * 9.81 / k;
    let w = TAU;
    let (ch, rows) = record(&text);
    let (y, pen) = (col(&ch, "bb1_y_m"), col(&ch, "bb1_penetration_m"));
    let mut checked = 0;
    for r in rows.iter().filter(|r| r[0] >= 0.5) {
        let ro = a * (-FRAC_PI_2 - w * r[0]).cos();
        let expect = -(c - ro + static_delta);
        assert!((r[y] - expect).abs() < 3e-3 * a, "t = {}: y = {} vs {expect}", r[0], r[y]);
        assert!((r[pen] - static_delta).abs() < 3e-3 * a, "t = {}: penetration {} vs {static_delta}", r[0], r[pen]);
        checked += 1;
    }
    assert!(checked > 10_000);
}

/// A run-out table from a CSV file (units in the header, relative to the model file, a
/// closing 360° row) gives the same model as the same table inline.
#[test]
fn csv_table_equals_the_inline_table() {
    let dir = std::env::temp_dir().join(format!("bbsim-runout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let rows = [(0.0, 5.0), (90.0, -2.0), (180.0, 1.0), (270.0, 3.0), (360.0, 5.0)];
    let csv: String = std::iter::once("# measured at low speed\nangle_deg, offset [um]\n".to_string())
        .chain(rows.iter().map(|(a, r)| format!("{a}, {r}\n")))
        .collect();
    std::fs::write(dir.join("profile.csv"), csv).unwrap();
    let common = r#"[[backup_bearings]]
name = "bb1"
station = "middle"
clearance = "290 um"
"#;
    std::fs::write(
        dir.join("model.toml"),
        point_rotor(&format!("{common}[[runout]]\nstation = \"middle\"\nfile = \"profile.csv\"\n")),
    )
    .unwrap();
    let from_file = load_model(&dir.join("model.toml")).unwrap();
    let inline = parse_model(
        &point_rotor(&format!(
            "{common}[[runout]]\nstation = \"middle\"\nangle = [\"0 deg\", \"90 deg\", \"180 deg\", \"270 deg\"]\noffset = [\"5 um\", \"-2 um\", \"1 um\", \"3 um\"]\n"
        )),
        "model",
    )
    .unwrap();
    assert_eq!(from_file.runout, inline.runout);
    assert_eq!(from_file.runout[0].profile.len(), 4, "the closing 360° row is dropped");
    let (r, _) = from_file.runout[0].profile.eval(FRAC_PI_2);
    assert!((r + 2e-6).abs() < 1e-18);

    // a header without units, and a row that is not a number
    for (csv, expected) in [
        ("angle,offset\n0,1\n", "names no unit for an angle"),
        ("angle_deg,offset_um\n0,1\n90,x\n", "line 3, column `offset_um`: `x` is not a finite number"),
        ("angle_deg,offset_um\n", "no rows"),
    ] {
        std::fs::write(dir.join("profile.csv"), csv).unwrap();
        let e = load_model(&dir.join("model.toml")).unwrap_err().to_string();
        assert!(e.contains("runout[0].file") && e.contains(expected), "{csv:?}: {e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Each mistake in a `[[runout]]` entry is reported at its key path.
#[test]
fn runout_mistakes_are_model_errors() {
    let bb = "[[backup_bearings]]\nname = \"bb1\"\nstation = \"middle\"\nclearance = \"290 um\"\n";
    let table = "angle = [\"0 deg\", \"120 deg\", \"240 deg\"]\noffset = [\"1 um\", \"0 um\", \"-1 um\"]\n";
    let cases = [
        (format!("[[runout]]\nstation = \"left\"\n{table}"), "runout[0].station", "holds neither an AMB sensor nor a backup bearing"),
        (format!("[[runout]]\nstation = \"middle\"\nacts_on = [\"sensor\"]\n{table}"), "runout[0].station", "no AMB sensor at these stations"),
        (format!("[[runout]]\nstation = \"nowhere\"\n{table}"), "runout[0].station", "unknown station"),
        (format!("[[runout]]\nstation = \"middle\"\nacts_on = [\"gap\"]\n{table}"), "runout[0].acts_on[0]", "\"sensor\", \"contact\""),
        (
            "[[runout]]\nstation = \"middle\"\nangle = [\"0 deg\", \"200 deg\", \"100 deg\"]\noffset = [0, 0, 0]\n".into(),
            "runout[0].angle",
            "angles must increase",
        ),
        ("[[runout]]\nstation = \"middle\"\nangle = [\"0 deg\"]\noffset = [0, 0]\n".into(), "runout[0].angle", "one offset per angle"),
        ("[[runout]]\nstation = \"middle\"\nangle = [0, 1, 2]\noffset = [\"1 N\", 0, 0]\n".into(), "runout[0].offset[0]", "length"),
        (format!("[[runout]]\nstation = \"middle\"\nfile = \"x.csv\"\n{table}"), "runout[0].file", "not several"),
        (
            "[[runout]]\nstation = \"middle\"\nharmonics = [{ order = 0, amplitude = \"1 um\" }]\n".into(),
            "runout[0].harmonics[0].order",
            "from 1 to 1000",
        ),
        (
            "[[runout]]\nstation = \"middle\"\nharmonics = [{ order = 2, amplitude = \"1 um\", phse = 0 }]\n".into(),
            "runout[0].harmonics[0].phse",
            "phase",
        ),
        (format!("[[runout]]\n{table}"), "runout[0].station", "missing"),
        (
            format!("[[runout]]\nstation = \"middle\"\n{table}[[runout]]\nstations = [\"middle\"]\n{table}"),
            "runout",
            "second run-out profile",
        ),
        ("[[runout]]\nstation = \"middle\"\nfile = \"does/not/exist.csv\"\n".into(), "runout[0].file", "cannot read"),
        (
            "[[runout]]\nstation = \"middle\"\nharmonics = [{ order = 1, amplitude = \"200 um\" }, { order = 2, amplitude = \"90 um\" }]\n".into(),
            "runout[0]",
            "reaches 290.0 µm, not less than the clearance of backup bearing bb1 (290.0 µm)",
        ),
    ];
    for (extra, path, expected) in cases {
        let text = point_rotor(&format!("{bb}{extra}"));
        let e = parse_model(&text, "bad").unwrap_err();
        let found = e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected));
        assert!(found, "{extra}\nexpected an error at `{path}` containing `{expected}`; got:\n{e}");
    }
}

/// The run-out rates the equations use (ṙ = r′·(φ̇_n − Ω) on the gap, −Ω·r′ on the readings)
/// are the time derivatives of the run-out along the motion: central differences of r over
/// q → q ± h·q̇, θ → θ ± h·Ω, at random states of an irregular 7-point profile (to 1e-6 of the
/// largest rate: the difference error is O(h²·r‴)).
#[test]
fn runout_rates_are_the_time_derivatives_along_the_motion() {
    let text = point_rotor(
        r#"[[ambs]]
name = "amb1"
station = "left"
[[ambs]]
name = "amb2"
station = "right"
model = "linear"
stiffness = 1e5
[[backup_bearings]]
name = "bb1"
station = "left"
clearance = "290 um"
[[runout]]
stations = ["left", "right"]
angle = ["0 deg", "40 deg", "95 deg", "180 deg", "200 deg", "300 deg", "333 deg"]
offset = ["3 um", "-5 um", "8 um", "1 um", "0 um", "-4 um", "2 um"]
"#,
    );
    rates_match_differences(&text);
    // measured traces on the controller's probes (rate +Ω·m′), the surface on the other AMB
    let traces = text.replacen("stations = [\"left\", \"right\"]", "stations = [\"right\"]", 1)
        + "[[runout]]\nstation = \"left\"\nprobe = \"x\"\nharmonics = [{ order = 3, amplitude = \"4 um\", phase = \"20 deg\" }]\n\
           [[runout]]\nstation = \"left\"\nprobe = \"y\"\nharmonics = [{ order = 2, amplitude = \"6 um\" }]\n";
    let sim = Simulation::new(&parse_model(&traces, "rates").unwrap()).unwrap();
    use bbsim_core::simulation::ProbeRunout::Trace;
    assert!(matches!(sim.system.amb_runout[0], [Some(Trace(_)), Some(Trace(_))]), "{:?}", sim.system.amb_runout);
    rates_match_differences(&traces);
}

fn rates_match_differences(text: &str) {
    let sim = Simulation::new(&parse_model(text, "rates").unwrap()).unwrap();
    let sys = &sim.system;
    let n = sys.rotor.n;
    let mut seed = 12345u64;
    let mut rnd = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let mut y0 = sim.y0.clone();
    for _ in 0..200 {
        for i in 0..n {
            y0[i] = 2e-4 * rnd();
            y0[n + i] = 0.05 * rnd();
        }
        y0[2 * n] = 600.0 * rnd();
        y0[2 * n + 1] = 10.0 * rnd();
        let moved = |h: f64| {
            let mut y = y0.clone();
            for i in 0..n {
                y[i] += h * y0[n + i];
            }
            y[2 * n + 1] += h * y0[2 * n];
            y
        };
        let h = 1e-7;
        let (yp, ym) = (moved(h), moved(-h));
        // the gap
        let gap = |y: &[f64]| {
            let (e, ev) = sys.bearing_kinematics(0, y);
            sys.contact_runout(0, e, ev, y)
        };
        let (_, rate) = gap(&y0);
        let fd = (gap(&yp).0 - gap(&ym).0) / (2.0 * h);
        assert!((rate - fd).abs() < 1e-6 * 600.0 * 8e-6 * 10.0, "gap rate {rate} vs {fd}");
        // the readings: the controller's sensor (input 0, 1) and the linear AMB's actuator (2, 3)
        for (a, at) in [(0, 0), (1, 2)] {
            let k = sys.amb_inputs(a, &y0);
            let (kp, km) = (sys.amb_inputs(a, &yp), sys.amb_inputs(a, &ym));
            for j in 0..2 {
                let fd = (kp[at][j] - km[at][j]) / (2.0 * h);
                assert!(
                    (k[at + 1][j] - fd).abs() < 1e-6 * 600.0 * 8e-6 * 10.0,
                    "amb {a} axis {j}: {} vs {fd}",
                    k[at + 1][j]
                );
            }
        }
    }
}

/// The `[[runout]]` example of docs/model-file.md loads on the thesis rig and runs a short
/// levitated spell, with both journals' sensors and bearings taking the profile.
#[test]
fn the_documented_example_runs_on_the_thesis_rig() {
    let md = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/model-file.md")).unwrap();
    let section = &md[md.find("### `[[runout]]`").expect("the docs have a [[runout]] section")..];
    let block = section.split("```toml\n").nth(1).and_then(|b| b.split("```").next()).unwrap();
    assert!(block.starts_with("[[runout]]"), "{block}");
    let text = bbsim_core::io::overrides::apply_overrides(
        bbsim_core::THESIS_RIG_TOML,
        &["rotor.kind=\"rigid\"".into(), "event.end_time=0.05".into(), "event.failure_time=0.049".into()],
    )
    .unwrap()
        + "\n"
        + block;
    let model = parse_model(&text, "rig").unwrap();
    let sim = Simulation::new(&model).unwrap();
    assert!(sim.system.amb_runout.iter().all(|p| p.iter().all(Option::is_some)), "{:?}", sim.system.amb_runout);
    assert!(sim.system.bearing_runout.iter().all(Option::is_some), "{:?}", sim.system.bearing_runout);
    let (ch, rows) = record(&text);
    let last = rows.last().unwrap();
    assert!(last[col(&ch, "amb1_sensor_x_m")].is_finite() && last[col(&ch, "bb1_x_m")].abs() < 290e-6);
}

/// The good fixture with run-out tables, harmonics and loads of both kinds runs a short drop
/// with every output finite.
#[test]
fn fixture_with_runout_and_loads_runs() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/models/good/runout_and_loads.toml");
    let text = std::fs::read_to_string(path).unwrap() + "\n[event]\nfailure_time = 0.03\nend_time = 0.08\n";
    let (ch, rows) = record(&text);
    assert!(rows.len() > 700);
    for r in &rows {
        for (c, v) in ch.iter().zip(r) {
            assert!(v.is_finite(), "{c} = {v} at t = {}", r[0]);
        }
    }
}

/// Measured probe traces (thesis Figure 24: one table per axis) against the surface profile:
/// the surface a·cos ψ is what an x trace m(θ) = a·cos θ and a y trace m(θ) = a·cos(θ − 90°)
/// give, so the two models have the same readings and orbits (to round-off); a trace on x only
/// leaves the y reading alone.
#[test]
fn probe_traces_equal_the_surface_they_come_from() {
    let base = r#"[[ambs]]
name = "amb1"
station = "left"
[[ambs]]
name = "amb2"
station = "right"
[[backup_bearings]]
name = "bb1"
station = "left"
clearance = "5 mm"
[event]
drop_speed = "6000 rpm"
never_fail = true
end_time = "0.2 s"
"#;
    let surface = point_rotor(&format!(
        "{base}[[runout]]\nstations = [\"left\"]\nacts_on = \"sensor\"\nharmonics = [{{ order = 1, amplitude = \"20 um\" }}]\n"
    ));
    let traces = point_rotor(&format!(
        "{base}[[runout]]\nstation = \"left\"\nprobe = \"x\"\nharmonics = [{{ order = 1, amplitude = \"20 um\" }}]\n\
         [[runout]]\nstation = \"left\"\nprobe = \"y\"\nharmonics = [{{ order = 1, amplitude = \"20 um\", phase = \"90 deg\" }}]\n"
    ));
    let (ch, a) = record(&surface);
    let (_, b) = record(&traces);
    assert_eq!(a.len(), b.len());
    let worst = a
        .iter()
        .zip(&b)
        .flat_map(|(p, q)| p.iter().zip(q).map(|(x, y)| (x - y).abs() / (x.abs() + 1e-6)))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "surface and traces differ by {worst}");
    // x trace only: the y reading is the node's
    let x_only = point_rotor(&format!(
        "{base}[[runout]]\nstation = \"left\"\nprobe = \"x\"\nharmonics = [{{ order = 1, amplitude = \"20 um\" }}]\n"
    ));
    let (_, c) = record(&x_only);
    let (sx, sy, bx, by) =
        (col(&ch, "amb1_sensor_x_m"), col(&ch, "amb1_sensor_y_m"), col(&ch, "bb1_x_m"), col(&ch, "bb1_y_m"));
    let w = 6000.0 * PI / 30.0;
    for r in c.iter().filter(|r| r[0] > 0.0) {
        assert!((r[sx] - r[bx] - 20e-6 * (w * r[0]).cos()).abs() < 1e-12, "x at {}", r[0]);
        assert!((r[sy] - r[by]).abs() < 1e-15, "y at {}", r[0]);
    }
    // mistakes: a trace on the contact, an unknown probe, two traces of one probe
    for (extra, path, expected) in [
        ("probe = \"x\"\nacts_on = \"both\"\n", "runout[0].acts_on", "probe's reading only"),
        ("probe = \"z\"\n", "runout[0].probe", "\"x\", \"y\""),
    ] {
        let text = point_rotor(&format!("{base}[[runout]]\nstation = \"left\"\n{extra}harmonics = []\n"));
        let e = parse_model(&text, "bad").unwrap_err();
        assert!(e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected)), "{extra}: {e}");
    }
    let twice = point_rotor(&format!(
        "{base}[[runout]]\nstation = \"left\"\nprobe = \"x\"\nharmonics = []\n[[runout]]\nstation = \"left\"\nprobe = \"x\"\nharmonics = []\n"
    ));
    assert!(parse_model(&twice, "bad").unwrap_err().to_string().contains("second run-out profile"));
}
