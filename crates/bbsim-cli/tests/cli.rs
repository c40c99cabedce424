//! End-to-end tests of the `bbsim` binary.

use std::path::PathBuf;
use std::process::{Command, Output};

fn bbsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_bbsim")).args(args).output().expect("run bbsim")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("bbsim-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn fixture(rel: &str) -> String {
    format!("{}/../bbsim-core/tests/fixtures/{rel}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn check_builtin_thesis_rig() {
    let o = bbsim(&["check"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("valid") && s.contains("stations") && s.contains("bb1"), "{s}");
}

/// `check` lists external loads and run-out profiles, and a run's time series has what each
/// AMB controller reads.
#[test]
fn check_and_run_show_loads_and_runout() {
    let d = tmp("runout");
    let rig =
        std::fs::read_to_string(format!("{}/../../examples/thesis_rig.toml", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let model = d.join("rig.toml");
    std::fs::write(
        &model,
        rig + "\n[[runout]]\nstations = [\"sensor1\", \"bb1\"]\nfile = \"profile.csv\"\n\n[[loads]]\nstation = \"amb2\"\nforce = [0, \"-20 N\"]\nfrequency = \"30 Hz\"\n",
    )
    .unwrap();
    std::fs::write(d.join("profile.csv"), "angle_deg,offset_um\n0,4\n120,-2\n240,-2\n").unwrap();
    let o = bbsim(&["check", model.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(
        s.contains("run-out      1")
            && s.contains("sensor1 (node 3), bb1 (node 1) on the sensors and contacts: spline through 3 points"),
        "{s}"
    );
    assert!(s.contains("loads        1") && s.contains("harmonic 30.000 Hz"), "{s}");
    let out = d.join("out");
    let o = bbsim(&[
        "run",
        model.to_str().unwrap(),
        "--set",
        "rotor.kind=\"rigid\"",
        "--set",
        "event.end_time=0.05",
        "--set",
        "event.failure_time=0.04",
        "--csv",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let ts = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header = ts.lines().next().unwrap();
    assert!(header.contains("amb1_sensor_x_m") && header.contains("amb2_sensor_y_m"), "{header}");
    let report = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(report.contains("<th>run-out</th>") && report.contains("<th>external load</th>"));
    // a sweep over that model, run from elsewhere: the table is found beside the model
    let sub = d.join("studies");
    std::fs::create_dir_all(&sub).unwrap();
    std::fs::write(
        sub.join("s.toml"),
        "version = 1\nbase = \"../rig.toml\"\nset = [\"rotor.kind=\\\"rigid\\\"\", \"event.end_time=0.03\", \"event.failure_time=0.02\"]\n[[axes]]\nkey = \"runout[0].acts_on\"\nvalues = [\"sensor\", \"contact\"]\n",
    )
    .unwrap();
    let o = bbsim(&["sweep", sub.join("s.toml").to_str().unwrap(), "--out", d.join("sweep").to_str().unwrap()]);
    assert!(o.status.success() && stdout(&o).contains("0 failed"), "{}{}", stdout(&o), stderr(&o));
    // the table's contents are part of the sweep's identity: resuming after editing it is refused
    std::fs::write(d.join("profile.csv"), "angle_deg,offset_um\n0,9\n120,-2\n240,-2\n").unwrap();
    let o =
        bbsim(&["sweep", sub.join("s.toml").to_str().unwrap(), "--out", d.join("sweep").to_str().unwrap(), "--resume"]);
    assert!(!o.status.success() && stderr(&o).contains("of another sweep"), "{}{}", stdout(&o), stderr(&o));
}

#[test]
fn modes_json_follows_the_documented_schema() {
    let o = bbsim(&["modes", "--speed", "0", "--speed", "4119", "--speed", "500 rad/s", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let speeds = doc["speeds"].as_array().unwrap();
    assert_eq!(speeds.len(), 3);
    assert!((speeds[1]["speed_rad_s"].as_f64().unwrap() - 4119.0 * std::f64::consts::PI / 30.0).abs() < 1e-9);
    assert_eq!(speeds[2]["speed_rad_s"].as_f64().unwrap(), 500.0);
    for sp in speeds {
        let modes = sp["modes"].as_array().unwrap();
        assert!(!modes.is_empty());
        let mut prev = 0.0;
        for m in modes {
            for key in [
                "natural_frequency_rad_s",
                "damped_frequency_rad_s",
                "natural_frequency_hz",
                "damping_ratio",
                "log_dec",
                "whirl",
            ] {
                assert!(m.get(key).is_some(), "missing {key}");
            }
            let wn = m["natural_frequency_rad_s"].as_f64().unwrap();
            assert!(wn >= prev, "sorted by natural frequency");
            prev = wn;
            assert!(
                (m["natural_frequency_hz"].as_f64().unwrap() * 2.0 * std::f64::consts::PI - wn).abs()
                    < 1e-9 * wn.max(1.0)
            );
            let w = m["whirl"].as_str().unwrap();
            assert!(["forward", "backward", "none"].contains(&w));
            if sp["speed_rad_s"].as_f64().unwrap() == 0.0 {
                assert_eq!(w, "none", "no whirl direction at rest");
            }
        }
    }
}

#[test]
fn free_free_rotor_lists_marked_rigid_body_modes() {
    let d = tmp("freefree");
    let model = d.join("ff.toml");
    std::fs::write(
        &model,
        "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\npoisson_ratio = 0.3\ndensity = \"7810 kg/m^3\"\n[[shaft]]\nlength = \"1 m\"\nouter_diameter = \"40 mm\"\nelements = 20\n",
    )
    .unwrap();
    let o = bbsim(&["modes", model.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let modes = doc["speeds"][0]["modes"].as_array().unwrap();
    let rigid: Vec<_> = modes.iter().filter(|m| m["rigid_body"].as_bool().unwrap()).collect();
    assert_eq!(rigid.len(), 4);
    for m in rigid {
        assert_eq!(m["natural_frequency_rad_s"].as_f64().unwrap(), 0.0);
        assert!(m["damping_ratio"].is_null() && m["log_dec"].is_null());
    }
    assert!(!stdout(&o).contains("NaN"));
}

#[test]
fn campbell_writes_csv_png_svg_and_lists_critical_speeds() {
    let d = tmp("campbell");
    let o = bbsim(&["campbell", "--from", "0", "--to", "10000 rpm", "--steps", "11", "--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["campbell.csv", "critical_speeds.csv", "campbell.png", "campbell.svg"] {
        let p = d.join(f);
        assert!(p.exists() && std::fs::metadata(&p).unwrap().len() > 100, "{f}");
    }
    let csv = std::fs::read_to_string(d.join("campbell.csv")).unwrap();
    assert!(csv.starts_with("speed_rpm,speed_rad_s,mode,whirl,"));
    assert_eq!(csv.lines().filter(|l| l.starts_with("0,")).count(), 12, "12 modes at speed 0");
    let png = std::fs::read(d.join("campbell.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(stdout(&o).contains("critical speeds") || stdout(&o).contains("no critical speeds"));
}

#[test]
fn import_ross_then_modes_reproduces_ross() {
    let d = tmp("ross");
    let out = d.join("cyl.toml");
    let o = bbsim(&["import-ross", &fixture("ross/cylindrical.toml"), "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    // refuses to overwrite without --force
    let again = bbsim(&["import-ross", &fixture("ross/cylindrical.toml"), "-o", out.to_str().unwrap()]);
    assert!(!again.status.success() && stderr(&again).contains("--force"));
    let o = bbsim(&["modes", out.to_str().unwrap(), "--speed", "0", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let wn = doc["speeds"][0]["modes"][0]["natural_frequency_rad_s"].as_f64().unwrap();
    // ROSS 3.1.0 run_modal(0): first lateral mode 82.65303733567342 rad/s
    assert!((wn - 82.65303733567342).abs() < 1e-6, "{wn}");
}

#[test]
fn import_ross_reports_what_it_could_not_convert() {
    let d = tmp("ross-gear");
    let src = d.join("with_gear.toml");
    let mut text = std::fs::read_to_string(fixture("ross/cylindrical.toml")).unwrap();
    text.push_str("\n[\"GearElement_Gear 0\"]\nn = 2\nm = 5.0\n");
    std::fs::write(&src, text).unwrap();
    let out = d.join("g.toml");
    let o = bbsim(&["import-ross", src.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("NOT converted") && stderr(&o).contains("GearElement_Gear 0"), "{}", stderr(&o));
    assert!(std::fs::read_to_string(&out).unwrap().contains("# NOT CONVERTED: GearElement_Gear 0"));
}

/// Issue 25, part 4: a ROSS value that passes the import but that bbsim's model refuses (a
/// 1e12 kg disk) is named with its ROSS element and the key, and no file is written; not "a
/// bbsim bug" pointing at a line of a file that was never written.
#[test]
fn import_ross_names_the_element_of_a_value_bbsim_refuses() {
    let d = tmp("ross-bad");
    let src = d.join("heavy_disk.toml");
    let text = std::fs::read_to_string(fixture("ross/conical.toml")).unwrap().replacen("m = 25.0", "m = 1e12", 1);
    std::fs::write(&src, text).unwrap();
    let out = d.join("h.toml");
    let o = bbsim(&["import-ross", src.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let err = stderr(&o);
    assert!(!o.status.success() && err.contains("a ROSS value that bbsim refuses (in Disk 0): disks[0].mass"), "{err}");
    assert!(!err.contains("bbsim bug") && !out.exists(), "{err}");
}

#[test]
fn bad_model_file_fails_with_path_value_and_line() {
    let d = tmp("bad");
    let model = d.join("bad.toml");
    std::fs::write(&model, "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\npoisson_ratio = 0.3\ndensity = \"7810 kg/m^3\"\n[[shaft]]\nlength = \"1 m\"\nouter_diameter = \"-50 mm\"\n").unwrap();
    let o = bbsim(&["check", model.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:9:18")
            && e.contains("shaft[0].outer_diameter = \"-50 mm\"")
            && e.contains("positive length"),
        "{e}"
    );
}

#[test]
fn bad_speed_argument_is_explained() {
    let o = bbsim(&["modes", "--speed", "fast"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("speed \"fast\""), "{}", stderr(&o));
    let o = bbsim(&["campbell", "--to", "5 kg", "--out", tmp("badspeed").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("5 kg"), "{}", stderr(&o));
}

#[test]
fn run_writes_summary_timeseries_and_plots() {
    let d = tmp("run");
    let o = bbsim(&[
        "run",
        "--set",
        "event.end_time=0.06",
        "--set",
        "event.failure_time=0.03",
        "--set",
        "rotor.kind=\"rigid\"",
        "--csv",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    for k in ["bbsim_version", "model", "simulated_s", "wall_s", "final_speed_rpm", "bearings", "ambs"] {
        assert!(doc.get(k).is_some(), "summary.json lacks {k}");
    }
    assert!((doc["simulated_s"].as_f64().unwrap() - 0.06).abs() < 1e-12);
    assert!((doc["initial_speed_rpm"].as_f64().unwrap() - 4119.0).abs() < 1e-9);
    let bearings = doc["bearings"].as_array().unwrap();
    assert_eq!(bearings.len(), 2);
    for b in bearings {
        for k in [
            "name",
            "first_contact_s",
            "max_penetration_m",
            "peak_contact_force_n",
            "contact_fraction",
            "final_race_speed_rpm",
            // severity (issue 4)
            "impulse_n_s",
            "impulse_per_second_n",
            "rdq",
            "rdq_class",
            "vval",
            "vvala",
            "vval_class",
        ] {
            assert!(b.get(k).is_some(), "bearing lacks {k}");
        }
        for k in ["dominant_regime", "forward_whirl_fraction", "backward_whirl_fraction", "max_whirl_frequency_hz"] {
            assert!(b.get(k).is_some(), "bearing lacks {k}");
        }
        assert!(b["whirl"]["timeline"].is_array());
        assert!(b["rdq"].as_f64().unwrap().is_finite() && b["vval"].as_f64().unwrap() >= 0.0);
        assert!(b["rdq_details"]["rotor_mass"].as_str().unwrap().contains("lever rule"));
        // 30 ms of drop: shorter than both windows, and the summary says so
        assert_eq!(b["vval_details"]["vval_short_record"], true);
    }
    let csv = std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t_s,rotor_speed_rpm,bb1_x_m,bb1_y_m,bb1_penetration_m,bb1_normal_force_n"), "{header}");
    assert_eq!(csv.lines().count(), 1 + 601, "10 kHz over 60 ms");
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    let pq = std::fs::read(d.join("timeseries.parquet")).unwrap();
    assert!(pq.len() > 1000 && &pq[..4] == b"PAR1" && &pq[pq.len() - 4..] == b"PAR1", "a Parquet file");
    for f in [
        "orbit_bb1.png",
        "orbit_bb2.svg",
        "full_spectrum_bb1.png",
        "full_spectrum_bb2.svg",
        "orbit_spans_bb1.png",
        "orbit_spans_bb2.svg",
        "speeds.png",
        "contact_forces.svg",
    ] {
        assert!(d.join(f).exists(), "{f}");
    }
    assert!(std::fs::read_to_string(d.join("report.html")).unwrap().contains("<h2>Full spectrum</h2>"));
    // a bad override names the key
    let o = bbsim(&["run", "--set", "backup_bearings[0].stiffness=\"-5 N/m\"", "--out", d.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("backup_bearings[0].stiffness"), "{}", stderr(&o));
}

#[test]
fn run_is_deterministic() {
    let (a, b) = (tmp("det-a"), tmp("det-b"));
    for d in [&a, &b] {
        let o = bbsim(&[
            "run",
            "--set",
            "event.end_time=0.05",
            "--set",
            "event.failure_time=0.02",
            "--out",
            d.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read(a.join("timeseries.parquet")).unwrap(),
        std::fs::read(b.join("timeseries.parquet")).unwrap()
    );
    let strip = |p: &std::path::Path| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(p.join("summary.json")).unwrap()).unwrap();
        v.as_object_mut().unwrap().remove("wall_s");
        v
    };
    assert_eq!(strip(&a), strip(&b));
}

/// A circular orbit of radius `r_um` µm at `f` Hz (positive: counter-clockwise) as a measured
/// CSV record with units in the header, 10 kHz.
fn circle_csv(path: &std::path::Path, r_um: f64, f: f64, seconds: f64) {
    let mut s = String::from("t_s,x_um,y_um\n");
    let n = (seconds * 10_000.0) as usize;
    for i in 0..n {
        let t = i as f64 / 10_000.0;
        let a = std::f64::consts::TAU * f * t;
        s += &format!("{t:.6},{:.9},{:.9}\n", r_um * a.cos(), r_um * a.sin());
    }
    std::fs::write(path, s).unwrap();
}

/// `bbsim analyze` on a measured-style CSV: Vval = 2π·f·r/c (1e-4, the polygon of the samples),
/// whirl forward or backward by the stated spin, at the orbit's frequency.
#[test]
fn analyze_a_circular_orbit() {
    let d = tmp("analyze-circle");
    let f = d.join("circle.csv");
    circle_csv(&f, 290.0, 50.0, 2.0);
    for (spin, regime) in [("ccw", "forward_whirl"), ("cw", "backward_whirl")] {
        let o = bbsim(&["analyze", f.to_str().unwrap(), "--clearance", "290 um", "--spin", spin, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        let r = &doc["files"][0];
        let vval = r["vval"].as_f64().unwrap();
        let exact = std::f64::consts::TAU * 50.0;
        assert!((vval - exact).abs() < 1e-4 * exact, "Vval {vval} vs {exact}");
        assert!((r["fs_hz"].as_f64().unwrap() - 10_000.0).abs() < 1e-6);
        assert_eq!(r["dominant_regime"], regime);
        assert!((r["max_whirl_frequency_hz"].as_f64().unwrap() - 50.0).abs() < 1e-6);
        assert_eq!(r["vvala_details"], serde_json::Value::Null);
        assert_eq!(r["vval_details"]["vvala_short_record"], true, "2 s is shorter than the 60 000-sample window");
        assert!(r["rdq"].is_null() && r["rdq_missing"].as_array().unwrap().len() == 6);
    }
    // the table names the class and says why there is no RDQ
    let o = bbsim(&["analyze", f.to_str().unwrap(), "--clearance", "290 um"]);
    let out = stdout(&o);
    assert!(out.contains("Vval class") && out.contains("no RDQ: it needs --stiffness"), "{out}");
}

/// A measured record's thermocouples: temperature columns in °F and K (affine units, the
/// parser converts them with their zero) give the same peak figures as a simulated drop's
/// network, in °C: a race at 212 °F is 100 °C, a journal at 350 K is 76.85 °C; `--from` cuts
/// the rows before it; a temperature column that states no unit is refused by name.
#[test]
fn analyze_reads_temperature_columns_in_any_unit() {
    let d = tmp("analyze-temperatures");
    let f = d.join("thermo.csv");
    let mut s = String::from("t_s,x_um,y_um,race_temp [degF],journal_temp_k\n");
    for i in 0..20_000 {
        let t = i as f64 / 10_000.0;
        let a = std::f64::consts::TAU * 50.0 * t;
        // the race peaks at 212 °F at the end; the journal's 400 K lies before --from
        let journal = if i == 10 { 400.0 } else { 300.0 + 50.0 * t / 2.0 };
        s += &format!(
            "{t:.6},{:.6},{:.6},{:.6},{journal:.6}\n",
            290.0 * a.cos(),
            290.0 * a.sin(),
            68.0 + 144.0 * t / 1.9999
        );
    }
    std::fs::write(&f, s).unwrap();
    let o = bbsim(&["analyze", f.to_str().unwrap(), "--clearance", "290 um", "--from", "0.5 s", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let r = &doc["files"][0];
    let race = r["max_race_temp_c"].as_f64().unwrap();
    let journal = r["max_journal_temp_c"].as_f64().unwrap();
    assert!((race - 100.0).abs() < 1e-4, "race {race} °C");
    assert!((journal - (349.9975 - 273.15)).abs() < 1e-4, "journal {journal} °C");
    let o = bbsim(&["analyze", f.to_str().unwrap(), "--clearance", "290 um"]);
    assert!(stdout(&o).contains("max race temperature 100.00 °C"), "{}", stdout(&o));
    // no unit: refused, the column named
    let g = d.join("bare.csv");
    std::fs::write(&g, "t_s,x_um,y_um,race_temp\n0,1,0,20\n0.0001,0,1,21\n").unwrap();
    let o = bbsim(&["analyze", g.to_str().unwrap(), "--clearance", "290 um"]);
    assert!(!o.status.success() && stderr(&o).contains("`race_temp` states no temperature unit"), "{}", stderr(&o));
}

/// The run's own time series, analysed from the failure on, gives the run's figures exactly.
#[test]
fn analyze_reads_bbsims_own_time_series() {
    let d = tmp("analyze-own");
    let o = bbsim(&[
        "run",
        "--set",
        "event.end_time=0.06",
        "--set",
        "event.failure_time=0.03",
        "--set",
        "rotor.kind=\"rigid\"",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("summary.json")).unwrap()).unwrap();
    let b = &summary["bearings"][0];
    let mass = format!("{} kg", b["rdq_details"]["rotor_mass_kg"].as_f64().unwrap());
    let pq = d.join("timeseries.parquet");
    let o = bbsim(&[
        "analyze",
        pq.to_str().unwrap(),
        "--clearance",
        "290 um",
        "--bearing",
        "bb1",
        "--spin",
        "cw",
        "--from",
        "0.03 s",
        "--stiffness",
        "1e8 N/m",
        "--damping",
        "2000 N*s/m",
        "--max-force",
        "10 kN",
        "--rated-speed",
        "14000 rpm",
        "--mass",
        &mass,
        "--json",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let r = &doc["files"][0];
    for k in ["vval", "vvala", "impulse_n_s", "impulse_per_second_n", "dominant_regime", "forward_whirl_fraction"] {
        assert_eq!(r[k], b[k], "{k}: analyze {} vs run {}", r[k], b[k]);
    }
    // RDQ's speed factor reads the speed column, stored in rpm: rad/s → rpm → rad/s may round
    // by an ulp or two
    let (ra, rb) = (r["rdq"].as_f64().unwrap(), b["rdq"].as_f64().unwrap());
    assert!((ra - rb).abs() <= 1e-12 * rb.abs(), "rdq: analyze {ra} vs run {rb}");
    assert_eq!(r["whirl"], b["whirl"]);
}

/// `analyze` names a partial rub as `run` does: ROSS's rubbing case, run and then analysed
/// from its own time series (the speed from its rotor_speed_rpm column), reads "partial rub,
/// forward, 1×" in the printed regimes and in the JSON timeline; with its speed column hidden
/// (no rotor speed) the same orbit is bouncing, since the locking ratio needs the spin.
#[test]
fn analyze_names_rosss_rub_a_partial_rub_locked_to_1x() {
    let d = tmp("analyze-rub");
    let model = format!("{}/../../examples/ross/rubbing.toml", env!("CARGO_MANIFEST_DIR"));
    let o = bbsim(&["run", &model, "--no-plots", "--csv", "--out", d.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("partial rub, forward, 1× 0.10–0.50 s"), "{}", stdout(&o));
    let pq = d.join("timeseries.parquet");
    let args = ["analyze", pq.to_str().unwrap(), "--bearing", "rub", "--clearance", "79.5 um"];
    let o = bbsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("regimes bouncing 0.00–0.10 s (+2 rev), partial rub, forward, 1× 0.10–0.50 s"), "{}", stdout(&o));
    let o = bbsim(&[&args[..], &["--json"]].concat());
    let doc: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let span = &doc["files"][0]["whirl"]["timeline"][1];
    assert_eq!(span["label"], "partial rub, forward, 1×", "{span}");
    assert_eq!(span["locked_to"], 1.0);
    assert_eq!(span["direction"], "forward");
    // the CSV without its speed column: no spin, no lock
    let csv = std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap().replace("rotor_speed_rpm", "unused");
    let blind = d.join("no_speed.csv");
    std::fs::write(&blind, format!("{header}\n{}", csv.split_once('\n').unwrap().1)).unwrap();
    let o = bbsim(&["analyze", blind.to_str().unwrap(), "--bearing", "rub", "--clearance", "79.5 um"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("regimes bouncing 0.00–0.50 s"), "{}", stdout(&o));
}

/// Several records: a table, and an upward trend flagged when the figures rise.
#[test]
fn analyze_several_records_flags_an_upward_trend() {
    let d = tmp("analyze-trend");
    let files: Vec<String> = [20.0, 30.0, 45.0]
        .iter()
        .enumerate()
        .map(|(i, f)| {
            let p = d.join(format!("drop{i}.csv"));
            circle_csv(&p, 290.0, *f, 0.5);
            p.to_str().unwrap().to_string()
        })
        .collect();
    let mut args = vec!["analyze"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--clearance", "290 um"]);
    let o = bbsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("drop0.csv") && out.contains("drop2.csv"), "{out}");
    assert!(out.contains("upward trend in Vval across the 3 records"), "{out}");
    // falling figures: no trend
    let mut args = vec!["analyze"];
    args.extend(files.iter().rev().map(String::as_str));
    args.extend(["--clearance", "290 um"]);
    let out = stdout(&bbsim(&args));
    assert!(out.contains("no upward trend"), "{out}");
}

/// Bad records: each a clear error naming the file, the column and the row.
#[test]
fn analyze_bad_records_name_file_column_and_row() {
    let d = tmp("analyze-bad");
    let write = |name: &str, text: &str| {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let cases = [
        (write("missing.csv", "t_s,x_m,z_m\n0,0,0\n0.0001,0,0\n"), vec!["missing.csv", "no column `y_m`", "`z_m`"]),
        (
            write("backwards.csv", "t_s,x_m,y_m\n0,0,0\n0.0002,0,0\n0.0001,0,0\n"),
            vec!["backwards.csv", "column `t_s`", "row 3 (line 4)", "not after"],
        ),
        (
            write("nan.csv", "t_s,x_m,y_m\n0,0,0\n0.0001,NaN,0\n"),
            vec!["nan.csv", "column `x_m`", "row 2 (line 3)", "not a finite"],
        ),
        (
            write("word.csv", "t_s,x_m,y_m\n0,0,0\n0.0001,abc,0\n"),
            vec!["word.csv", "column `x_m`", "row 2", "`abc` is not a number"],
        ),
        (write("empty.csv", ""), vec!["empty.csv", "empty file"]),
        (write("header_only.csv", "t_s,x_m,y_m\n"), vec!["header_only.csv", "no data rows"]),
    ];
    for (file, expected) in cases {
        let o = bbsim(&["analyze", &file, "--clearance", "290 um"]);
        assert!(!o.status.success(), "{file} should fail");
        let err = stderr(&o);
        for e in expected {
            assert!(err.contains(e), "{file}: `{e}` not in: {err}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
    // a bad flag value names the flag
    let good = write("good.csv", "t_s,x_m,y_m\n0,0,0\n0.0001,0,0\n");
    let o = bbsim(&["analyze", &good, "--clearance", "290 furlongs"]);
    assert!(!o.status.success() && stderr(&o).contains("--clearance"), "{}", stderr(&o));
}

/// A headless browser on PATH (Debian's chromium), if any.
fn browser() -> Option<String> {
    ["chromium", "chromium-browser", "google-chrome"].iter().find_map(|b| {
        Command::new(b).arg("--version").output().ok().filter(|o| o.status.success()).map(|_| b.to_string())
    })
}

/// The browser, or None after saying that `what` is skipped; with BBSIM_REQUIRE_BROWSER set
/// (CI), no browser is a failure.
fn browser_or_skip(what: &str) -> Option<String> {
    let b = browser();
    if b.is_none() {
        assert!(
            std::env::var_os("BBSIM_REQUIRE_BROWSER").is_none(),
            "BBSIM_REQUIRE_BROWSER is set but no chromium is installed"
        );
        eprintln!("SKIPPED: {what} (no chromium on PATH; apt install chromium)");
    }
    b
}

/// `bbsim run` of a short rigid drop (30 ms levitated, 30 ms dropped) into a new folder `name`,
/// with `extra` arguments.
fn short_rigid_drop(name: &str, extra: &[&str]) -> PathBuf {
    let d = tmp(name);
    let mut args = vec!["run", "--set", "event.end_time=0.06", "--set", "event.failure_time=0.03"];
    args.extend(["--set", "rotor.kind=\"rigid\"", "--out", d.to_str().unwrap()]);
    args.extend(extra);
    let o = bbsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    d
}

/// The page `url` as a headless chromium sees it once its scripts have run (`--dump-dom`), in
/// a fresh profile, with nothing of the browser's own that would go to the network.
fn browser_dom(browser: &str, url: &str) -> String {
    let profile = tmp(&format!("chromium-profile-{}", url.len()));
    let o = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            &format!("--user-data-dir={}", profile.display()),
            "--virtual-time-budget=10000",
            "--dump-dom",
            url,
        ])
        .output()
        .expect("run the browser");
    let _ = std::fs::remove_dir_all(&profile);
    stdout(&o)
}

/// The value of attribute `name` on the first element that has it in `dom`, if any.
fn attribute<'a>(dom: &'a str, element_id: Option<&str>, name: &str) -> Option<&'a str> {
    let from = match element_id {
        Some(id) => dom.find(&format!("id=\"{id}\""))?,
        None => 0,
    };
    let tag = &dom[from..from + dom[from..].find('>')?];
    let at = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    tag[at..].find('"').map(|e| &tag[at..at + e])
}

/// The start of a page, for assertion messages.
fn head_of(dom: &str) -> &str {
    &dom[..dom.char_indices().nth(600).map_or(dom.len(), |(i, _)| i)]
}

/// `report.html` is self-contained (no network, plots embedded, the plotting library inline) and
/// renders in a real headless browser with every image decoded, the interactive plots up and no
/// script error or `console.error`. CI installs chromium and sets BBSIM_REQUIRE_BROWSER=1, so
/// there the browser check cannot be skipped; elsewhere it is skipped, loudly, when no browser is
/// installed.
#[test]
fn run_writes_a_self_contained_report_that_renders() {
    let d = short_rigid_drop("report", &[]);
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    // no address of any kind: the embedded uPlot's banner URL is replaced when it is embedded
    assert!(!html.contains("http://") && !html.contains("https://"), "no network references");
    assert_eq!(
        html.matches("src=\"data:image/png;base64,").count(),
        8,
        "two orbits, their small multiples, two full spectra, speeds, forces"
    );
    for s in ["bb1", "bb2", "RDQ (5.9)", "Vval class (Table 6)", "Table 8 mode 13", "lever rule"] {
        assert!(html.contains(s), "report lacks {s}");
    }
    for s in [
        "var uPlot=",
        "id=\"bbsim-data\"",
        "id=\"orbit-0\"",
        "id=\"orbit-1\"",
        "id=\"plot-speeds\"",
        "id=\"plot-contact_forces\"",
    ] {
        assert!(html.contains(s), "the interactive part lacks {s}");
    }
    let Some(b) = browser_or_skip("the browser check of report.html") else { return };
    let url = format!("file://{}", d.join("report.html").display());
    let dom = browser_dom(&b, &url);
    assert!(dom.contains("data-report-check=\"ok images=8/8\""), "the browser saw: {}", head_of(&dom));
    assert!(dom.contains("data-report-interactive=\"ok orbits=2 plots=2\""), "the browser saw: {}", head_of(&dom));
    assert!(!dom.contains("data-report-error=\""), "script error: {}", head_of(&dom));
    // a broken image is caught: corrupt one and look again
    let broken = html.replacen("src=\"data:image/png;base64,", "src=\"data:image/png;base64,AAAA", 1);
    std::fs::write(d.join("broken.html"), broken).unwrap();
    let dom = browser_dom(&b, &format!("file://{}", d.join("broken.html").display()));
    assert!(dom.contains("data-report-check=\"broken images=7/8\""), "{}", head_of(&dom));
    // and so are a script error and a console.error
    for (file, script, expected) in [
        ("failing.html", "undefined_function();", "data-report-error=\""),
        ("console.html", "console.error('the plots failed');", "data-report-error=\"console.error: the plots failed\""),
    ] {
        let page = html.replacen("<body>", &format!("<body><script>{script}</script>"), 1);
        std::fs::write(d.join(file), page).unwrap();
        let dom = browser_dom(&b, &format!("file://{}", d.join(file).display()));
        assert!(dom.contains(expected), "{file}: {}", head_of(&dom));
    }
}

/// The time-range control of report.html redraws the orbits for the range picked: with
/// `#range=t0,t1` in the address (applied as a drag on a time plot is) and with a drag across
/// the force plot, every orbit draws exactly the samples it keeps in that range (the test counts
/// them in timeseries.csv), fewer than the whole record's, and the range is said in words.
#[test]
fn report_time_range_redraws_the_orbits() {
    let d = short_rigid_drop("report-range", &["--csv"]);
    let html = std::fs::read_to_string(d.join("report.html")).unwrap();
    // the orbits keep every stride-th sample (the page's data say which); a sample on the
    // range's edge is in it (the page's times are rounded to 1 µs, the file's are not)
    let stride: usize = {
        let at = html.find("\"stride\":").expect("the orbit data's stride") + 9;
        html[at..].split(|c: char| !c.is_ascii_digit()).next().unwrap().parse().unwrap()
    };
    let csv = std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let times: Vec<f64> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    let kept_in = |t0: f64, t1: f64| {
        times
            .iter()
            .enumerate()
            .filter(|(k, &t)| k % stride == 0 && t >= t0 - 1e-9 && t <= t1 + 1e-9)
            .count()
            .to_string()
    };
    let whole = times.len().div_ceil(stride).to_string();
    let Some(b) = browser_or_skip("the browser check of report.html's time range") else { return };
    let url = format!("file://{}", d.join("report.html").display());
    // on load: the whole record
    let dom = browser_dom(&b, &url);
    assert!(!dom.contains("data-report-error=\""), "script error: {}", head_of(&dom));
    for orbit in ["orbit-0", "orbit-1"] {
        assert_eq!(attribute(&dom, Some(orbit), "data-points"), Some(whole.as_str()), "{}", head_of(&dom));
    }
    assert!(dom.contains("orbit of the whole record, from 0.0000 s to 0.0600 s"), "{}", head_of(&dom));
    // a range in the address: between samples, so that the count cannot hinge on rounding
    let (t0, t1) = (0.04003, 0.05003);
    let dom = browser_dom(&b, &format!("{url}#range={t0},{t1}"));
    assert!(!dom.contains("data-report-error=\""), "script error: {}", head_of(&dom));
    let expected = kept_in(t0, t1);
    let n: usize = expected.parse().unwrap();
    assert!(n > 0 && n < whole.parse().unwrap(), "{n} samples of {whole}");
    for orbit in ["orbit-0", "orbit-1"] {
        assert_eq!(attribute(&dom, Some(orbit), "data-points"), Some(expected.as_str()), "{orbit}");
        assert_eq!(attribute(&dom, Some(orbit), "data-range"), Some("0.04003,0.05003"), "{orbit}");
    }
    assert!(dom.contains(&format!("orbit from 0.0400 s to 0.0500 s ({n} samples per bearing)")), "{}", head_of(&dom));
    // a range outside the record, or not numbers, leaves the whole record
    for bad in ["#range=5,9", "#range=abc,0.01"] {
        let dom = browser_dom(&b, &format!("{url}{bad}"));
        assert!(!dom.contains("data-report-error=\""), "{bad}: {}", head_of(&dom));
        assert_eq!(attribute(&dom, Some("orbit-0"), "data-points"), Some(whole.as_str()), "{bad}");
    }
    // a drag across the force plot, from a quarter to a half of its width, as the mouse does it
    let drag = r#"<script>
window.addEventListener('load', function () {
  var over = document.querySelector('#plot-contact_forces .u-over'), r = over.getBoundingClientRect(), y = r.top + r.height / 2;
  function ev(type, f, target) {
    (target || over).dispatchEvent(new MouseEvent(type, { bubbles: true, cancelable: true, view: window, button: 0,
      buttons: 1, movementX: 5, movementY: 1, clientX: r.left + f * r.width, clientY: y }));
  }
  ev('mouseenter', 0.25); ev('mousemove', 0.25); ev('mousedown', 0.25); ev('mousemove', 0.4); ev('mousemove', 0.5);
  ev('mouseup', 0.5, document);
});
</script>
</body>"#;
    std::fs::write(d.join("drag.html"), html.replacen("</body>", drag, 1)).unwrap();
    let dom = browser_dom(&b, &format!("file://{}", d.join("drag.html").display()));
    assert!(!dom.contains("data-report-error=\""), "script error: {}", head_of(&dom));
    let range = attribute(&dom, Some("orbit-0"), "data-range").expect("the orbit's range");
    let (a, e) = range.split_once(',').unwrap();
    let (a, e): (f64, f64) = (a.parse().unwrap(), e.parse().unwrap());
    assert!((a - 0.015).abs() < 0.002 && (e - 0.03).abs() < 0.002, "dragged over {range}, not about 0.015–0.030 s");
    assert_eq!(attribute(&dom, Some("orbit-1"), "data-points"), Some(kept_in(a, e).as_str()), "{range}");
    assert!(dom.contains("orbit from 0.01"), "{}", head_of(&dom));
}

/// A small sweep over the thesis rig: rigid rotor, 30 ms levitated and 30 ms of drop per run.
fn small_sweep(dir: &std::path::Path, stiffness_steps: usize) -> PathBuf {
    let p = dir.join("sweep.toml");
    std::fs::write(
        &p,
        format!(
            r#"version = 1
name = "small"
base = "thesis_rig"
[[axes]]
keys = ["backup_bearings[0].stiffness", "backup_bearings[1].stiffness"]
name = "stiffness"
from = "5e7 N/m"
to = "2e8 N/m"
steps = {stiffness_steps}
scale = "log"
[[axes]]
key = "backup_bearings[0].friction"
factors = [0.5, 1]
[[axes]]
key = "rotor.kind"
values = ["rigid"]
[[axes]]
key = "event.failure_time"
values = ["0.03 s"]
[[axes]]
key = "event.end_time"
values = ["0.06 s"]
"#
        ),
    )
    .unwrap();
    p
}

/// results.csv without its wall_s column (the one figure that differs between runs).
fn table_without_wall(p: &std::path::Path) -> Vec<String> {
    let text = std::fs::read_to_string(p).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let w = header.iter().position(|h| *h == "wall_s").unwrap();
    std::iter::once(header.iter().enumerate().filter(|(i, _)| *i != w).map(|(_, h)| *h).collect::<Vec<_>>().join(","))
        .chain(
            lines.map(|l| {
                l.split(',').enumerate().filter(|(i, _)| *i != w).map(|(_, c)| c).collect::<Vec<_>>().join(",")
            }),
        )
        .collect()
}

/// A sweep's rows equal single `bbsim run`s of the same parameters, bit for bit.
#[test]
fn sweep_rows_match_single_runs() {
    let d = tmp("sweep-match");
    let f = small_sweep(&d, 2);
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let journal = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let runs: Vec<serde_json::Value> = journal.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(runs.len(), 4);
    let run3 = runs.iter().find(|r| r["run"] == 3).unwrap();
    assert_eq!(run3["status"], "ok");
    let mut args = vec!["run".to_string(), "--out".to_string(), d.join("single").to_str().unwrap().to_string()];
    for s in run3["sets"].as_array().unwrap() {
        args.push("--set".into());
        args.push(s.as_str().unwrap().to_string());
    }
    let o = bbsim(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", stderr(&o));
    let single: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("single/summary.json")).unwrap()).unwrap();
    let fig = &run3["figures"];
    // one name per figure: each of the sweep's figures is summary.json's, the run's at the top,
    // a part's under its key in the part's object
    let parts: Vec<&serde_json::Value> =
        single["bearings"].as_array().unwrap().iter().chain(single["ambs"].as_array().unwrap()).collect();
    assert!(fig.as_object().unwrap().len() > 40);
    for (name, v) in fig.as_object().unwrap() {
        let at = parts
            .iter()
            .find_map(|p| name.strip_prefix(&format!("{}_", p["name"].as_str().unwrap())).map(|k| &p[k]))
            .unwrap_or(&single[name]);
        assert_eq!(v, at, "{name}");
    }
    for k in ["final_speed_rpm", "bb1_vval", "bb2_forward_whirl_fraction", "amb1_peak_force_n"] {
        assert!(fig[k].is_number(), "{k}: {}", fig[k]);
    }
    // the CSV holds the same numbers
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(4).unwrap().split(',').collect();
    let col = |n: &str| row[header.iter().position(|h| *h == n).unwrap()].parse::<f64>().unwrap();
    assert_eq!(col("bb1_peak_contact_force_n"), single["bearings"][0]["peak_contact_force_n"].as_f64().unwrap());
    assert_eq!(col("stiffness"), 2e8);
}

/// Parameter errors stop a sweep before any run starts, naming the axis and the problem.
#[test]
fn sweep_parameter_errors_before_any_run() {
    let d = tmp("sweep-errors");
    let f = d.join("bad.toml");
    std::fs::write(
        &f,
        "version = 1\nbase = \"thesis_rig\"\n[[axes]]\nkey = \"backup_bearings[0].stifness\"\nvalues = [\"1e8 N/m\"]\n[[axes]]\nkey = \"event.drop_speed\"\nvalues = []\n",
    )
    .unwrap();
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("stifness") && e.contains("axes[1].values") && e.contains("empty axis"), "{e}");
    assert!(!out.join("runs.jsonl").exists(), "nothing ran");
}

/// Killed mid-way (SIGKILL while it runs) and resumed: the same table as an uninterrupted
/// sweep, the finished runs not recomputed, none duplicated.
#[test]
fn sweep_killed_and_resumed_equals_uninterrupted() {
    let d = tmp("sweep-resume");
    let f = small_sweep(&d, 4); // 8 runs
    let full = d.join("full");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", full.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let part = d.join("part");
    let mut child = Command::new(env!("CARGO_BIN_EXE_bbsim"))
        .args(["sweep", f.to_str().unwrap(), "--out", part.to_str().unwrap(), "--jobs", "1"])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let journal = part.join("runs.jsonl");
    // the complete records, as the journal reader counts them: a line that parses and has its
    // newline (the kill can cut a line after a nested `}`, or before its newline)
    let complete = |l: &&str| l.ends_with('\n') && serde_json::from_str::<serde_json::Value>(l.trim_end()).is_ok();
    let t0 = std::time::Instant::now();
    while std::fs::read_to_string(&journal).map(|s| s.split_inclusive('\n').filter(complete).count()).unwrap_or(0) < 2 {
        assert!(t0.elapsed().as_secs() < 120, "the sweep did not start");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let before = std::fs::read_to_string(&journal).unwrap();
    let n_before = before.split_inclusive('\n').filter(complete).count();
    assert!((2..8).contains(&n_before), "killed after {n_before} of 8 runs");
    // a kill while a line was being written: simulate the worst case as well
    std::fs::write(&journal, format!("{before}{{\"run\": 7, \"status\": \"o")).unwrap();
    // without --resume it refuses to mix results
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", part.to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("--resume"));
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", part.to_str().unwrap(), "--resume"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains(&format!("{n_before} done before, {} to run", 8 - n_before)), "{}", stdout(&o));
    // the runs finished before the kill are kept as they were (their wall times too)
    let after = std::fs::read_to_string(&journal).unwrap();
    for l in before.split_inclusive('\n').filter(complete) {
        assert!(after.contains(l), "a finished run was recomputed or lost");
    }
    assert_eq!(after.lines().count(), 8, "no duplicated row");
    assert_eq!(table_without_wall(&part.join("results.csv")), table_without_wall(&full.join("results.csv")));
}

/// Shards 1/3, 2/3 and 3/3 merged equal the unsharded sweep; merge reports what is missing.
#[test]
fn sweep_shards_merge_to_the_whole() {
    let d = tmp("sweep-shards");
    let f = small_sweep(&d, 4); // 8 runs
    let full = d.join("full");
    assert!(bbsim(&["sweep", f.to_str().unwrap(), "--out", full.to_str().unwrap()]).status.success());
    let mut dirs = Vec::new();
    for i in 1..=3 {
        let s = d.join(format!("shard{i}"));
        let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", s.to_str().unwrap(), "--shard", &format!("{i}/3")]);
        assert!(o.status.success(), "{}", stderr(&o));
        dirs.push(s.to_str().unwrap().to_string());
    }
    let merged = d.join("merged");
    let mut args = vec!["sweep", "merge"];
    args.extend(dirs.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    let o = bbsim(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("complete: no run missing or duplicated"), "{}", stdout(&o));
    assert_eq!(table_without_wall(&merged.join("results.csv")), table_without_wall(&full.join("results.csv")));
    // two shards only: the third's runs are reported missing; a shard twice: duplicates
    let o = bbsim(&["sweep", "merge", &dirs[0], &dirs[1], &dirs[1], "--out", d.join("m2").to_str().unwrap()]);
    let out = stdout(&o);
    assert!(
        out.contains("missing runs (2): 2, 5") && out.contains("duplicated runs (3, the first kept): 1, 4, 7"),
        "{out}"
    );
}

/// A run that fails is recorded with its error and the sweep goes on (1e3 N/m, the softest
/// plausible contact, lets the rotor creep through its bearing, past the journal radius, in
/// about 0.7 s against the 2000 N·s/m damping); results.parquet holds
/// the same table (pandas-readable: OPTIONAL DOUBLE and UTF8 columns).
#[test]
fn sweep_records_a_failed_run_and_goes_on() {
    let d = tmp("sweep-fail");
    let f = d.join("fail.toml");
    std::fs::write(
        &f,
        r#"version = 1
base = "thesis_rig"
[[axes]]
keys = ["backup_bearings[0].stiffness", "backup_bearings[1].stiffness"]
name = "stiffness"
values = ["1e3 N/m", "1e8 N/m"]
[[axes]]
key = "rotor.kind"
values = ["rigid"]
[[axes]]
key = "event.failure_time"
values = ["0.03 s"]
[[axes]]
key = "event.end_time"
values = ["1 s"]
"#,
    )
    .unwrap();
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("1 failed"), "{}", stdout(&o));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert!(rows[1].starts_with("0,\"error: ") || rows[1].starts_with("0,error: "), "{}", rows[1]);
    assert!(rows[1].contains("too soft"), "{}", rows[1]);
    assert!(rows[2].starts_with("1,ok,"), "{}", rows[2]);
    let pq = std::fs::read(out.join("results.parquet")).unwrap();
    assert!(&pq[..4] == b"PAR1" && &pq[pq.len() - 4..] == b"PAR1");
}

/// `[outputs] timeseries = true` writes each run's time series; `unset`/`set` shape the base
/// (here: an angle failure instead of one at a time).
#[test]
fn sweep_writes_per_run_time_series_and_shapes_the_base() {
    let d = tmp("sweep-ts");
    let f = d.join("ts.toml");
    std::fs::write(
        &f,
        r#"version = 1
base = "thesis_rig"
unset = ["event.failure_time"]
set = ['rotor.kind="rigid"', 'event.end_time="0.62 s"', 'event.failure_not_before="0.5 s"']
[outputs]
timeseries = true
[[axes]]
key = "event.failure_angle"
values = ["0 deg", "180 deg"]
"#,
    )
    .unwrap();
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    for r in ["run_00000", "run_00001"] {
        let p = out.join("runs").join(r).join("timeseries.parquet");
        assert!(std::fs::metadata(&p).map(|m| m.len() > 1000).unwrap_or(false), "{}", p.display());
    }
    let journal = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    for l in journal.lines() {
        let v: serde_json::Value = serde_json::from_str(l).unwrap();
        let tf = v["figures"]["failure_s"].as_f64().unwrap();
        assert!((0.5..0.62).contains(&tf), "failed at the angle after 0.5 s: {tf}");
    }
}

/// The end of a sweep writes its plots (heat maps over the two varying axes, the correlations
/// with the K_q fit); `bbsim plot` remakes them, or another figure's.
#[test]
fn sweep_plots_heat_maps_and_correlations() {
    let d = tmp("sweep-plot");
    let f = small_sweep(&d, 2);
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success() && stdout(&o).contains("plot files"), "{}", stdout(&o));
    for p in ["heatmap_bb1_rdq.png", "heatmap_bb1_vval.svg", "correlation_rdq.png", "correlation_vval2.png"] {
        let path = out.join("plots").join(p);
        assert!(path.exists(), "{p}");
        if p.ends_with(".png") {
            let img = image::open(&path).unwrap();
            assert_eq!((img.width(), img.height()), (1200, 800));
        }
    }
    let o = bbsim(&["plot", out.to_str().unwrap(), "--figure", "bb2_max_penetration_m"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("plots/heatmap_bb2_max_penetration_m.png").exists());
    let o = bbsim(&["plot", out.to_str().unwrap(), "--figure", "bb9_rdq"]);
    assert!(!o.status.success() && stderr(&o).contains("no figure `bb9_rdq`"));
}

/// An axis of words (`rotor.kind`): the results keep the words, and the heat maps take the
/// axis as categories (here rigid/flexible × two stiffnesses).
#[test]
fn sweep_word_axis_is_kept_and_plotted_as_categories() {
    let d = tmp("sweep-words");
    let f = small_sweep(&d, 2);
    let text = std::fs::read_to_string(&f).unwrap().replace(
        "key = \"rotor.kind\"\nvalues = [\"rigid\"]",
        "key = \"rotor.kind\"\nvalues = [\"rigid\", \"flexible\"]",
    );
    let text = text.replace("factors = [0.5, 1]", "factors = [1]");
    std::fs::write(&f, text).unwrap();
    let out = d.join("out");
    let o = bbsim(&["sweep", f.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == "rotor.kind").unwrap();
    let kinds: Vec<&str> = csv.lines().skip(1).map(|l| l.split(',').nth(k).unwrap()).collect();
    assert_eq!(kinds, ["rigid", "flexible", "rigid", "flexible"], "{csv}");
    let journal = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    assert!(journal.contains("\"rotor.kind\":\"flexible\""), "{journal}");
    let heat = out.join("plots/heatmap_bb1_vval.png");
    assert!(heat.exists(), "a heat map over kind × stiffness");
    assert!(!out.join("plots/line_bb1_vval.png").exists(), "no line mixing the two kinds");
}

/// `run --no-plots` writes the summary and the time series only.
#[test]
fn run_without_plots() {
    let d = tmp("noplots");
    let out = d.join("out");
    let o = bbsim(&[
        "run",
        "--set",
        "rotor.kind=\"rigid\"",
        "--set",
        "event.end_time=0.05",
        "--set",
        "event.failure_time=0.02",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut files: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    files.sort();
    assert_eq!(files, ["summary.json", "timeseries.parquet"]);
    assert!(stdout(&o).contains("wrote summary.json, timeseries.parquet in"), "{}", stdout(&o));
}

/// `bbsim validate` on a small study (two speeds, two instants, 0.15 s drops): the page with the
/// orbit grid and a timeline per run and bearing, the CSV with one row per run and bearing,
/// and an error naming the bad key of a bad study.
#[test]
fn validate_writes_the_page_and_tables() {
    let d = tmp("validate");
    let study = d.join("study.toml");
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(
        &study,
        r#"version = 1
name = "small"
instants = 2
first_failure = "0.05 s"
drop = "0.15 s"
[[speeds]]
speed = "1173 rpm"
figure = "Figure 34"
thesis = "minimal rocking"
expect = { ends_rocking = 1, vval_median = [0, 1e6], no_backward_whirl = true }
[[speeds]]
speed = "5547 rpm"
thesis = "forward whirl"
"#,
    )
    .unwrap();
    let out = d.join("out");
    let o = bbsim(&["validate", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("validation.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 2 * 2, "{csv}");
    let html = std::fs::read_to_string(out.join("validation.html")).unwrap();
    assert_eq!(html.matches("src=\"data:image/png;base64,").count(), 1);
    assert_eq!(html.matches("class=\"band\"").count(), 8, "a timeline per run and bearing");
    for s in ["minimal rocking", "Figure 34", "1173 rpm", "5547 rpm", "Vvala"] {
        assert!(html.contains(s), "validation.html lacks {s}");
    }
    assert!(out.join("orbit_grid.png").exists() && out.join("validation.json").exists());
    // the expectations: judged, printed, in checks.csv and on the page (ends_rocking, two
    // bearings' Vval medians, no backward whirl)
    assert!(stdout(&o).contains("criteria met"), "{}", stdout(&o));
    let checks = std::fs::read_to_string(out.join("checks.csv")).unwrap();
    assert_eq!(checks.lines().count(), 1 + 4, "{checks}");
    assert!(checks.lines().nth(1).unwrap().starts_with("1173,ends_rocking,bb1,"), "{checks}");
    assert!(checks.contains("vval_median,bb2") && checks.contains("no_backward_whirl,all"), "{checks}");
    assert!(html.contains("The thesis' words as numbers"), "validation.html lacks the verdicts");
    // a bad expectation names its key
    let text = std::fs::read_to_string(&study).unwrap().replace("ends_rocking = 1", "rocking = 1");
    std::fs::write(&study, text).unwrap();
    let o = bbsim(&["validate", study.to_str().unwrap(), "--out", d.join("out2").to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("speeds[0].expect.rocking"), "{}", stderr(&o));
    // a bad study names what is wrong
    std::fs::write(&study, "version = 1\nname = \"x\"\ninstants = 2\nspeedz = []\n").unwrap();
    let o = bbsim(&["validate", study.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("speedz"), "{}", stderr(&o));
}

/// `bbsim check` prints each race's drag against μ·F·R at the drop speed, and warns when a
/// curve measured on the whole rotor is put on a race in full (docs/physics.md#race).
#[test]
fn check_compares_race_drag_with_the_friction_torque() {
    let o = bbsim(&["check"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("Palmgren (3.18)") && out.contains("μ·F·R") && out.contains("72× the drag"), "{out}");
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    let o = bbsim(&["check", "--set", "backup_bearings[1].race_drag=\"thesis-4.8\""]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("warning: backup_bearings[1].race_drag: the race drag of bb2")
            && err.contains("cannot reach the rotor's speed")
            && err.contains("[race-drag-exceeds-friction]"),
        "{err}"
    );
    assert!(!err.contains("backup_bearings[0]"), "{err}");
}

/// `analyze --plots DIR` draws each record's full-spectrum cascade (issue 26, part 2): a
/// measured forward orbit gets `full_spectrum_<record>.png/.svg`.
#[test]
fn analyze_draws_the_full_spectrum_of_a_record() {
    let d = tmp("analyze-spectrum");
    let mut even = String::from("t_s,x_m,y_m,rotor_speed_rpm\n");
    for k in 0..4000 {
        let t = k as f64 / 2000.0;
        let a = std::f64::consts::TAU * 25.0 * t;
        even += &format!("{t},{},{},1500\n", 100e-6 * a.cos(), 100e-6 * a.sin());
    }
    let e = d.join("forward.csv");
    std::fs::write(&e, even).unwrap();
    let plots = d.join("plots");
    let o = bbsim(&["analyze", e.to_str().unwrap(), "--clearance", "250 um", "--plots", plots.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let png = std::fs::read(plots.join("full_spectrum_forward.png")).unwrap();
    assert!(png.len() > 10_000 && png.starts_with(b"\x89PNG"));
    assert!(plots.join("full_spectrum_forward.svg").exists());
    assert!(plots.join("orbit_forward.png").exists() && plots.join("orbit_forward.svg").exists());
}
