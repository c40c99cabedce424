//! Model files: the good and bad fixtures of `tests/fixtures/models`, the thesis-rig example, and
//! robustness of the loader against garbage.
//!
//! Bad fixtures carry their expected errors as comments: `# ERROR: <text>` beside the line the
//! error must point at, or `# ERROR (no line): <text>` for an error about the file as a whole.
//! The load must fail with exactly these errors (no more), each one on its line and with `<text>`
//! in its Display (`line L, column C: path = value: expected`).

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use bbsim_core::analysis::{ModalAnalysis, ModalSettings};
use bbsim_core::io::{load_model, parse_model};
use bbsim_core::model::rotor::{
    Extrapolation, Interpolation, RotorKind, RotorMatrices, ShaftDamping, ShearCoefficient,
};
use bbsim_core::model::{Model, SpinDirection};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/models")
}

fn thesis_rig_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/thesis_rig.toml")
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

fn good(name: &str) -> Model {
    let path = fixtures().join("good").join(name);
    load_model(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn assert_close(what: &str, got: f64, expected: f64, rel: f64) {
    assert!((got - expected).abs() <= rel * expected.abs().max(1e-300), "{what}: got {got}, expected {expected}");
}

/// Volume of a hollow conical frustum: outer diameters d1 → d2, inner e1 → e2, length l.
fn frustum_volume(l: f64, d1: f64, d2: f64, e1: f64, e2: f64) -> f64 {
    PI * l / 12.0 * ((d1 * d1 + d1 * d2 + d2 * d2) - (e1 * e1 + e1 * e2 + e2 * e2))
}

// ---------------------------------------------------------------------------------------------
// good fixtures

#[test]
fn every_good_fixture_loads() {
    let files = toml_files(&fixtures().join("good"));
    assert!(files.len() >= 5, "expected the good fixtures, found {files:?}");
    for f in files {
        if let Err(e) = load_model(&f) {
            panic!("good fixture failed to load:\n{e}");
        }
    }
}

#[test]
fn cylinder_basic() {
    let m = good("cylinder_basic.toml");
    assert_eq!(m.name, "cylinder_basic", "the file stem names an unnamed model");
    assert_eq!(m.description, "");
    assert_eq!(m.rotor.kind, RotorKind::Flexible);
    assert_eq!(m.spin_direction, SpinDirection::Ccw);
    assert_eq!(m.gravity, [0.0, -9.81, 0.0]);
    assert_eq!(m.rotor.damping, ShaftDamping::None);
    assert_eq!(m.rotor.n_nodes(), 6);
    let z = m.rotor.node_positions();
    for (i, zi) in z.iter().enumerate() {
        assert_close("node z", *zi + 1.0, 1.0 + 0.1 * i as f64, 1e-12);
    }
    // mass by hand: 7810 · π/4 · 0.05² · 0.5
    assert_close("total mass", m.rotor.total_mass(), 7810.0 * PI / 4.0 * 0.05 * 0.05 * 0.5, 1e-12);
    let el = &m.rotor.elements[0];
    assert_eq!((el.material.youngs_modulus, el.material.shear_modulus, el.material.density), (211e9, 81.2e9, 7810.0));
    assert_eq!(el.shear_coefficient, ShearCoefficient::Cowper);
    assert!(el.shear && el.rotary_inertia && el.gyroscopic);

    let [left, right] = &m.rotor.supports[..] else { panic!("two supports") };
    assert_eq!((left.name.as_str(), left.node()), ("left", Some(0)));
    assert_eq!((right.name.as_str(), right.node()), ("support@5", Some(5)));
    assert_eq!(left.stiffness(0.0), [[1e6, 0.0], [0.0, 8e5]]);
    assert_eq!(right.stiffness(1234.0), [[1e6, 0.0], [0.0, 1e6]], "kyy defaults to kxx");
    assert_eq!(right.damping(0.0), [[0.0; 2]; 2]);
    assert!(!right.is_speed_dependent());

    let s = m.station("middle").unwrap();
    assert_eq!((s.node, s.kind.as_str()), (3, "sensor"));
    assert_close("station z", s.z, 0.3, 1e-12);
    assert_eq!(m.station("left_end").unwrap().kind, "");
}

#[test]
fn conical_hollow() {
    let m = good("conical_hollow.toml");
    assert_eq!(m.name, "conical and hollow");
    assert!(m.description.starts_with("a cone"));
    let r = &m.rotor;
    assert_eq!(r.elements.len(), 4 + 2 + 1);
    assert_close("z0", r.z0, -0.1, 1e-12);
    let z = r.node_positions();
    let expected_z = [-0.1, -0.05, 0.0, 0.05, 0.1, 0.15, 0.2, 0.25];
    for (a, b) in z.iter().zip(expected_z) {
        assert!((a - b).abs() < 1e-12, "node positions {z:?}");
    }
    // the cone is cut into four frustums tapering linearly
    let e1 = &r.elements[1];
    assert_close("cone element 1 left", e1.outer_diameter_left, 0.055, 1e-12);
    assert_close("cone element 1 right", e1.outer_diameter_right, 0.050, 1e-12);
    assert_close("cone bore", e1.inner_diameter_left, 0.020, 1e-12);
    let e5 = &r.elements[5];
    assert_close("conical bore", e5.inner_diameter_left, 0.015, 1e-12);
    assert_close("conical bore", e5.inner_diameter_right, 0.010, 1e-12);
    assert!(r.elements[..6].iter().all(|e| e.shear_coefficient == ShearCoefficient::Hutchinson));
    // materials by name; G from ν
    assert_close("steel G", r.elements[0].material.shear_modulus, 210e9 / 2.6, 1e-12);
    assert_eq!(r.elements[4].material.name, "aluminium");
    assert_close("aluminium density", r.elements[4].material.density, 2700.0, 1e-12);
    // flags and element damping
    let last = &r.elements[6];
    assert!(!last.shear && !last.rotary_inertia && !last.gyroscopic);
    assert_close("rayleigh_alpha", last.damping_alpha, 0.5, 1e-12);
    assert_close("rayleigh_beta", last.damping_beta, 20e-6, 1e-12);
    assert!(r.elements[0].shear && r.elements[0].damping_alpha == 0.0);
    assert_eq!(r.damping, ShaftDamping::Rayleigh { alpha: 1.0, beta: 1e-5 });
    // mass by hand
    let mass = 7850.0 * frustum_volume(0.2, 0.06, 0.04, 0.02, 0.02)
        + 2700.0 * frustum_volume(0.1, 0.04, 0.04, 0.02, 0.01)
        + 7850.0 * frustum_volume(0.05, 0.03, 0.03, 0.0, 0.0);
    assert_close("total mass", r.total_mass(), mass, 1e-12);
    // supports and stations by z
    assert_eq!(r.supports.iter().map(|s| s.node()).collect::<Vec<_>>(), vec![Some(0), Some(6)]);
    assert_eq!(r.supports[1].damping(0.0), [[200.0, 0.0], [0.0, 200.0]]);
    assert_eq!(m.station("cone_tip").unwrap().node, 4);
    assert_eq!(m.station("cone_tip").unwrap().kind, "backup_bearing");
    assert_eq!(m.station("free_end").unwrap().node, 7);
}

#[test]
fn disks_masses_units() {
    let m = good("disks_masses_units.toml");
    assert_close("gravity", m.gravity[1], -9.80665, 1e-12);
    assert_eq!((m.gravity[0], m.gravity[2]), (0.0, 0.0));
    let r = &m.rotor;
    let steel = &r.elements[0].material;
    assert_close("E in N/mm^2", steel.youngs_modulus, 210e9, 1e-12);
    assert_close("nu in %", steel.poisson_ratio(), 0.3, 1e-12);
    assert_close("density in g/cm3", steel.density, 7850.0, 1e-12);
    assert_eq!(r.n_nodes(), 7);
    assert_close("1 ft / 4", r.elements[0].length, 0.3048 / 4.0, 1e-12);
    assert_close("1 in", r.elements[0].outer_diameter_left, 0.0254, 1e-12);
    assert_close("25.4mm", r.elements[5].outer_diameter_left, 0.0254, 1e-12);

    let [imp, geo] = &r.disks[..] else { panic!("two disks") };
    assert_eq!((imp.name.as_deref(), imp.node), (Some("impeller"), 2));
    assert_close("1500 g", imp.mass, 1.5, 1e-12);
    assert_close("100 kg*cm^2", imp.polar_inertia, 0.01, 1e-12);
    assert_close("5e3 kg·mm²", imp.diametral_inertia, 0.005, 1e-12);
    assert_eq!((geo.name.as_deref(), geo.node), (None, 4));
    let (ro, ri, w) = (0.05, 0.0127, 0.02);
    let md = 7850.0 * PI * (ro * ro - ri * ri) * w;
    assert_close("disk mass from geometry", geo.mass, md, 1e-12);
    assert_close("disk Ip", geo.polar_inertia, md * (ro * ro + ri * ri) / 2.0, 1e-12);
    assert_close("disk Id", geo.diametral_inertia, md * (3.0 * (ro * ro + ri * ri) + w * w) / 12.0, 1e-12);

    let [p0, p6] = &r.point_masses[..] else { panic!("two point masses") };
    assert_eq!((p0.node, p0.mass_x, p0.mass_y), (0, 0.5, 0.5));
    assert_eq!(p6.node, 6);
    assert_close("2 lb", p6.mass_y, 2.0 * 0.45359237, 1e-12);

    let shaft = 7850.0 * PI / 4.0 * 0.0254 * 0.0254 * (0.3048 + 0.25);
    let total = shaft + 1.5 + md + 0.5 + 0.5 * (1.0 + 2.0 * 0.45359237);
    assert_close("total mass", r.total_mass(), total, 1e-12);

    let a = &r.supports[0];
    let rpm = PI / 30.0;
    let speeds = [0.0, 1000.0 * rpm, 100.0 * PI, 6000.0 * rpm, 1000.0];
    for (s, e) in a.speeds.iter().zip(speeds) {
        assert_close("table speed", *s + 1.0, e + 1.0, 1e-12);
    }
    assert_eq!((a.interpolation, a.extrapolation), (Interpolation::Pchip, Extrapolation::Linear));
    assert_close("kxx at a knot", a.stiffness(1000.0 * rpm)[0][0], 1.2e6, 1e-12);
    assert_close("1500 N/mm", a.stiffness(100.0 * PI)[0][0], 1.5e6, 1e-12);
    assert_close("kyy = kxx", a.stiffness(100.0 * PI)[1][1], 1.5e6, 1e-12);
    assert_eq!(a.stiffness(777.0)[0][1], 1e4, "one kxy value for every speed");
    assert_eq!(a.stiffness(777.0)[1][0], 0.0);
    let mid = a.stiffness(0.5 * (6000.0 * rpm + 1000.0))[0][0];
    assert!(mid > 2e6 && mid < 2.5e6, "PCHIP stays between the knots: {mid}");
    assert!(a.stiffness(2000.0)[0][0] > 2.5e6, "linear extrapolation continues the slope");
    assert_close("cxx", a.damping(6000.0 * rpm)[0][0], 130.0, 1e-12);
    assert_close("cyy", a.damping(6000.0 * rpm)[1][1], 50.0, 1e-12);
    let b = &r.supports[1];
    assert_eq!((b.interpolation, b.extrapolation), (Interpolation::Linear, Extrapolation::Hold));
    assert_close("linear midpoint", b.stiffness(1500.0 * rpm)[0][0], 2e6, 1e-12);
    assert_eq!(b.stiffness(1e5)[0][0], 3e6, "held beyond the table");
    assert_eq!(r.damping, ShaftDamping::Modal { zeta: vec![0.01, 0.02] });

    assert_eq!(m.station("drive").unwrap().node, 2);
    assert_eq!(m.station("bb").unwrap().node, 6);
}

#[test]
fn rigid_disks_only() {
    let m = good("rigid_disks_only.toml");
    assert_eq!(m.rotor.kind, RotorKind::Rigid);
    assert_eq!(m.spin_direction, SpinDirection::Cw);
    assert_eq!(m.spin_direction.sign(), -1.0);
    assert_eq!(m.gravity, [0.0, 0.0, -9.81]);
    assert!(m.rotor.elements.is_empty());
    assert_eq!(m.rotor.n_nodes(), 1);
    assert_eq!(m.rotor.total_mass(), 12.0);
    assert_eq!(m.rotor.polar_inertia(), 0.06);
    assert_eq!(m.rotor.supports[0].stiffness(0.0), [[5e5, 0.0], [0.0, 6e5]]);
    assert_eq!(m.rotor.supports[0].damping(0.0), [[300.0, 0.0], [0.0, 300.0]]);
    assert_eq!(m.rotor.damping, ShaftDamping::None);
    assert_eq!(m.station("centre").unwrap().kind, "amb");
}

#[test]
fn inline_tables() {
    let m = good("inline_tables.toml");
    assert_eq!(m.spin_direction, SpinDirection::Cw);
    let r = &m.rotor;
    assert_eq!(r.elements.len(), 3);
    assert_eq!(r.elements[0].shear_coefficient, ShearCoefficient::Fixed(0.9));
    assert_eq!(r.elements[2].shear_coefficient, ShearCoefficient::Cowper, "per-element value wins");
    assert_eq!((r.point_masses[0].node, r.point_masses[0].mass_x), (3, 0.1));
    assert_eq!(m.station("b").unwrap().node, 2);
    assert_eq!(r.damping, ShaftDamping::Modal { zeta: vec![0.02] });
    assert_close("total mass", r.total_mass(), 7810.0 * PI / 4.0 * 0.02 * 0.02 * 0.08 + 0.1, 1e-12);
}

/// Node i is the left end of element i after subdivision; the last node is the right end.
#[test]
fn node_numbering_follows_subdivision() {
    let m = good("conical_hollow.toml");
    let z = m.rotor.node_positions();
    let mut acc = m.rotor.z0;
    for (i, e) in m.rotor.elements.iter().enumerate() {
        assert!((z[i] - acc).abs() < 1e-15);
        acc += e.length;
    }
    assert!((z[m.rotor.elements.len()] - acc).abs() < 1e-15);
}

// ---------------------------------------------------------------------------------------------
// bad fixtures

/// Expected errors of a bad fixture: (line or None, text).
fn expectations(text: &str) -> Vec<(Option<usize>, String)> {
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if let Some(p) = line.find("# ERROR (no line): ") {
            out.push((None, line[p + "# ERROR (no line): ".len()..].trim().to_string()));
        } else if let Some(p) = line.find("# ERROR: ") {
            out.push((Some(i + 1), line[p + "# ERROR: ".len()..].trim().to_string()));
        }
    }
    out
}

#[test]
fn every_bad_fixture_fails_with_its_errors() {
    let files = toml_files(&fixtures().join("bad"));
    assert!(files.len() >= 15, "expected at least 15 bad fixtures, found {}", files.len());
    let mut failures = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let expected = expectations(&text);
        assert!(!expected.is_empty(), "{}: no `# ERROR:` comment", f.display());
        let errs = match load_model(f) {
            Ok(_) => {
                failures.push(format!("{}: loaded without error", f.display()));
                continue;
            }
            Err(e) => e,
        };
        assert_eq!(errs.file.as_deref(), Some(f.display().to_string().as_str()));
        for (line, want) in &expected {
            let found =
                errs.errors.iter().any(|e| e.line.map(|l| l.0) == *line && e.to_string().contains(want.as_str()));
            if !found {
                failures.push(format!(
                    "{}: no error {} containing `{want}`; got:\n{errs}",
                    f.display(),
                    match line {
                        Some(l) => format!("on line {l}"),
                        None => "without a line".to_string(),
                    }
                ));
            }
        }
        if errs.errors.len() != expected.len() {
            failures.push(format!(
                "{}: expected {} error(s), got {}:\n{errs}",
                f.display(),
                expected.len(),
                errs.errors.len()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn errors_name_the_key_path_and_the_value_as_written() {
    let text = r#"version = 1
[[materials]]
name = "steel"
youngs_modulus = "211 GPa"
density = "7810 kg/m^3"
poisson_ratio = 0.3

[[shaft]]
length = "100 mm"
outer_diameter = "30 mm"

[[shaft]]
length = "100 mm"
outer_diameter =   "-30 mm"
"#;
    let errs = parse_model(text, "t").unwrap_err();
    assert_eq!(errs.errors.len(), 1, "{errs}");
    let e = &errs.errors[0];
    assert_eq!(e.path, "shaft[1].outer_diameter");
    assert_eq!(e.value.as_deref(), Some("\"-30 mm\""));
    assert_eq!(e.line, Some((14, 20)));
    assert!(e.expected.contains("positive length"), "{}", e.expected);
    assert_eq!(e.to_string(), "line 14, column 20: shaft[1].outer_diameter = \"-30 mm\": expected a positive length");

    // from a file, the messages carry file:line:column
    let path = fixtures().join("bad/negative_diameter.toml");
    let errs = load_model(&path).unwrap_err();
    let shown = errs.to_string();
    assert!(shown.starts_with(&format!("{}: 1 error in the model", path.display())), "{shown}");
    assert!(
        shown.contains(&format!("{}:", path.display())) && shown.contains("shaft[1].outer_diameter = \"-30 mm\""),
        "{shown}"
    );

    // a wrong unit shows the value and what was expected
    let errs = parse_model(&text.replace("\"-30 mm\"", "\"30 kg\""), "t").unwrap_err();
    assert_eq!(
        errs.errors[0].body(),
        "shaft[1].outer_diameter = \"30 kg\": expected a length such as \"30 mm\" (a number in m or a string with units); its unit measures a mass"
    );

    // a file that cannot be read
    let errs = load_model(Path::new("/nonexistent/model.toml")).unwrap_err();
    assert!(errs.to_string().contains("cannot read the file"), "{errs}");
}

#[test]
fn a_file_with_several_mistakes_reports_all_of_them() {
    let path = fixtures().join("bad/several_mistakes.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let expected = expectations(&text);
    assert!(expected.len() >= 6);
    let errs = load_model(&path).unwrap_err();
    assert_eq!(errs.errors.len(), expected.len(), "{errs}");
    let mut lines: Vec<usize> = errs.errors.iter().filter_map(|e| e.line.map(|l| l.0)).collect();
    lines.sort();
    lines.dedup();
    assert_eq!(lines.len(), expected.len(), "one error per bad line: {errs}");
}

// ---------------------------------------------------------------------------------------------
// no input panics

fn must_not_panic(text: &str) {
    let t = text.to_string();
    let r = std::panic::catch_unwind(move || {
        let _ = parse_model(&t, "x");
    });
    assert!(r.is_ok(), "the loader panicked on:\n{text}");
}

#[test]
fn no_input_panics() {
    let garbage = [
        "",
        " ",
        "\n\n\n",
        "\u{0}",
        "version",
        "version =",
        "version = -1",
        "version = 1e400",
        "version = 99999999999999999999",
        "version = \"1\"",
        "version = [1]",
        "version = { v = 1 }",
        "[version]",
        "[[version]]",
        "version = 1\n[rotor",
        "version = 1\nrotor = 1",
        "version = 1\nrotor = []",
        "version = 1\nshaft = 1",
        "version = 1\nshaft = [1, 2]",
        "version = 1\nshaft = [{}]",
        "version = 1\n[[shaft]]",
        "version = 1\n[[shaft]]\nlength = 1\nouter_diameter = 1",
        "version = 1\n[[shaft]]\nlength = 1\nouter_diameter = 1\nmaterial = 1",
        "version = 1\n[[shaft]]\nlength = \"1 m^127 m^127\"\nouter_diameter = \"1 W^100\"",
        "version = 1\n[[shaft]]\nlength = \"1 m^-128\"\nouter_diameter = \"1 m^999\"",
        "version = 1\n[[shaft]]\nlength = \"1e308 km\"\nouter_diameter = \"1e-320 m\"",
        "version = 1\n[[shaft]]\nlength = \"µµµ\"\nouter_diameter = \"1 µ\"",
        "version = 1\n[[shaft]]\nlength = \"1 /\"\nouter_diameter = \"1 **\"",
        "version = 1\n[[shaft]]\nlength = \"1 ^\"\nouter_diameter = \"1 m^\"",
        "version = 1\n[[shaft]]\nlength = \"- m\"\nouter_diameter = \"1e m\"",
        "version = 1\n[[shaft]]\nlength = \"+.e5\"\nouter_diameter = \"._ m\"",
        "version = 1\n[[stations]]\nname = \"a\"\nnode = 18446744073709551615",
        "version = 1\n[[stations]]\nname = \"a\"\nz = \"nan m\"",
        "version = 1\n[[stations]]\nname = \"a\"\nz = nan",
        "version = 1\n[[stations]]\nname = \"a\"\nz = inf",
        "version = 1\n[[supports]]\nnode = 0\nspeeds = []",
        "version = 1\n[[supports]]\nnode = 0\nspeeds = [1, 1]",
        "version = 1\n[[supports]]\nnode = 0\nspeeds = [[1]]\nkxx = [[1]]",
        "version = 1\n[[supports]]\nnode = 0\nspeeds = [0, 1, 2]\nkxx = []\ninterpolation = \"pchip\"",
        "version = 1\n[shaft_damping]\ntype = \"modal\"\nzeta = []",
        "version = 1\n[environment]\ngravity = []",
        "version = 1\n[environment]\ngravity = \"down\"",
        "version = 1\n[[disks]]\nnode = 0\nouter_diameter = 1\nwidth = 1",
        "version = 1\n[[disks]]\nnode = 0\nmass = 1\npolar_inertia = 1\ndiametral_inertia = 1",
        "version = 1\n[rotor]\nkind = \"rigid\"\n[[disks]]\nnode = 0\nmass = 1\npolar_inertia = 1\ndiametral_inertia = 1",
        "version = 1\n\u{feff}é = \"ü\"\n[ä]\n\"ö\" = 'ß'",
        "version = 1\nname = \"\u{1F600}\"\n[[shaft]]\nlength = \"1 \u{1F600}\"",
        "version = 1 # é\n[[shaft]] # 日本\nlength = 1 # 語",
        "\u{1F600}",
        "\"\"\"",
        "'''\n",
        "a = [",
        "a = {",
        "[[a]]\n[a]",
        "a = 1\na = 2",
    ];
    for g in garbage {
        must_not_panic(g);
    }
    // every good file, the thesis rig and the bad files cut at every character, and with each
    // line dropped or each value replaced by something odd
    let mut files = toml_files(&fixtures().join("good"));
    files.extend(toml_files(&fixtures().join("bad")));
    files.push(thesis_rig_path());
    let odd = [
        "-1",
        "0",
        "1e300",
        "\"\"",
        "\"x\"",
        "[]",
        "{}",
        "true",
        "\"-0 mm\"",
        "\"1 m/s^2\"",
        "[1, \"2 m\", [3]]",
        "nan",
    ];
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let step = if text.len() > 4000 { 13 } else { 1 };
        for (i, _) in text.char_indices().step_by(step) {
            must_not_panic(&text[..i]);
        }
        let lines: Vec<&str> = text.lines().collect();
        for i in 0..lines.len() {
            let mut l = lines.clone();
            l.remove(i);
            must_not_panic(&l.join("\n"));
            if let Some((key, _)) = lines[i].split_once(" = ") {
                for v in odd {
                    let mut l = lines.clone();
                    let replaced = format!("{key} = {v}");
                    l[i] = &replaced;
                    must_not_panic(&l.join("\n"));
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------
// the thesis rig

#[test]
fn thesis_rig() {
    let m = load_model(&thesis_rig_path()).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.name, "thesis_rig");
    assert_eq!(m.spin_direction, SpinDirection::Cw, "thesis section 5.2.1.3");
    assert_eq!(m.rotor.kind, RotorKind::Flexible);
    // the built-in copy is the same file
    let builtin = parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(builtin, m);

    // about 7 kg (thesis section 8.4.2)
    let mass = m.rotor.total_mass();
    assert!((mass - 7.0).abs() <= 0.7, "rotor mass {mass} kg, the thesis says about 7 kg");

    let st = |name: &str, kind: &str| {
        let s = m.station(name).unwrap_or_else(|| panic!("station {name} missing"));
        assert_eq!(s.kind, kind, "kind of {name}");
        s.z
    };
    let (amb1, amb2) = (st("amb1", "amb"), st("amb2", "amb"));
    let (bb1, bb2) = (st("bb1", "backup_bearing"), st("bb2", "backup_bearing"));
    let (s1, s2) = (st("sensor1", "sensor"), st("sensor2", "sensor"));
    let z = m.rotor.node_positions();
    let (z_min, z_max) = (z[0], *z.last().unwrap());
    // the BBs beside the AMBs, outboard, on the rotor; sensors beside the AMBs, not collocated
    assert!(z_min <= bb1 && bb1 < s1 && s1 < amb1 && amb1 < amb2 && amb2 < s2 && s2 < bb2 && bb2 <= z_max);
    assert!(amb1 - bb1 < 0.15 && bb2 - amb2 < 0.15, "each BB sits close to its AMB");
    assert!(s1 != amb1 && s2 != amb2);
    // the AMBs act at the AMB stations and read the sensor stations
    let amb_nodes: Vec<(usize, usize)> = m.ambs.iter().map(|a| (a.actuator, a.sensor)).collect();
    let node = |n: &str| m.station(n).unwrap().node;
    assert_eq!(amb_nodes, vec![(node("amb1"), node("sensor1")), (node("amb2"), node("sensor2"))]);
    assert!(m.rotor.supports.is_empty(), "no linear supports: the AMBs hold the rotor");
    let levitated = m.levitated_rotor();

    // modes: with the calibrated AMB gains (kp 19 498 A/m, kd 2.552 A·s/m, k_eff 2.30e6 N/m,
    // c 379 N·s/m) the rigid-body modes on the AMBs are at 124.1 Hz (translation) and 163.7 Hz
    // (conical) standing, the pairs split by the gyroscopic effect at 7000 r/min (116.7 Hz) to
    // 124.1/124.1 and 161.0/166.4 Hz, above the top speed (with the [assumed] gains before
    // them, k_eff 4e5 N/m, 53/68 Hz, below it); the first bending mode, 399 Hz, well above it
    let mats = RotorMatrices::assemble(&levitated).unwrap();
    let analysis = ModalAnalysis::new(&mats, ModalSettings::default()).unwrap();
    let top = m.spin_direction.sign() * 7000.0 * PI / 30.0;
    let hz = |w: f64| w / (2.0 * PI);
    for speed in [0.0, top] {
        let res = analysis.at_speed(speed).unwrap();
        let f: Vec<f64> = res.modes.iter().map(|md| hz(md.natural_frequency)).collect();
        println!(
            "thesis rig at {:.0} r/min: {}",
            speed * 30.0 / PI,
            res.modes
                .iter()
                .take(8)
                .map(|md| format!(
                    "{:.1} Hz {} (zeta {:.3})",
                    hz(md.natural_frequency),
                    md.whirl.as_str(),
                    md.damping_ratio.unwrap_or(0.0)
                ))
                .collect::<Vec<_>>()
                .join(", ")
        );
        assert!(res.modes.iter().all(|md| !md.rigid_body), "the AMB supports hold every rigid-body mode");
        assert!(f[..2].iter().all(|v| (123.5..124.7).contains(v)), "translational modes {:?}", &f[..2]);
        assert!(f[2..4].iter().all(|v| (160.5..167.0).contains(v)), "conical modes {:?}", &f[2..4]);
        assert!(f[4] > 2.0 * 116.7, "first bending mode {} Hz", f[4]);
    }
}

// ---------------------------------------------------------------------------------------------
// docs/model-file.md

fn docs() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/model-file.md")).unwrap()
}

/// Fenced code blocks of a Markdown text: (info string, content).
fn code_blocks(md: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut cur: Option<(String, String)> = None;
    for line in md.lines() {
        if let Some(info) = line.strip_prefix("```") {
            match cur.take() {
                Some(b) => out.push(b),
                None => cur = Some((info.trim().to_string(), String::new())),
            }
        } else if let Some((_, body)) = cur.as_mut() {
            body.push_str(line);
            body.push('\n');
        }
    }
    out
}

/// The complete examples of the reference load; the error example gives the errors shown.
#[test]
fn docs_examples_are_right() {
    let md = docs();
    let blocks: Vec<(String, String)> =
        code_blocks(&md).into_iter().filter(|(_, b)| b.starts_with("version = 1")).collect();
    let good: Vec<&String> = blocks.iter().filter(|(i, _)| i == "toml").map(|(_, b)| b).collect();
    let bad: Vec<&String> = blocks.iter().filter(|(i, _)| i.is_empty()).map(|(_, b)| b).collect();
    assert!(!good.is_empty() && bad.len() == 1);
    for b in good {
        let m = parse_model(b, "doc").unwrap_or_else(|e| panic!("docs example does not load:\n{e}\n{b}"));
        assert!(m.rotor.total_mass() > 0.0);
    }
    let errs = parse_model(bad[0], "bad").unwrap_err();
    for e in &errs.errors {
        let (l, c) = e.line.unwrap();
        let shown = format!("bad.toml:{l}:{c}: {}", e.body());
        assert!(md.contains(&shown), "the docs do not show `{shown}`");
    }
    assert!(md.contains(&format!("bad.toml: {} errors in the model", errs.errors.len())));
}

/// The unit examples of the quantities table parse as that quantity.
#[test]
fn docs_unit_examples_parse() {
    use bbsim_core::units::{parse_quantity, Dim};
    let md = docs();
    let rows = [
        ("length", Dim::LENGTH),
        ("mass", Dim::MASS),
        ("moment of inertia", Dim::INERTIA),
        ("modulus", Dim::PRESSURE),
        ("density", Dim::DENSITY),
        ("acceleration", Dim::ACCELERATION),
        ("angular speed", Dim::ANGULAR_SPEED),
        ("stiffness", Dim::STIFFNESS),
        ("rotational stiffness", Dim::ROTARY_STIFFNESS),
        ("rotational damping", Dim::ROTARY_DAMPING),
        ("damping coefficient", Dim::DAMPING),
        ("frequency (1/s)", Dim::FREQUENCY),
        ("time", Dim::TIME),
        ("plain number", Dim::NONE),
    ];
    let mut checked = 0;
    for (name, dim) in rows {
        let row = md.lines().find(|l| l.starts_with(&format!("| {name} |"))).unwrap_or_else(|| panic!("no row {name}"));
        let examples = row.rsplit('|').nth(1).unwrap();
        for ex in examples.split(", ") {
            let ex = ex.trim().trim_matches('`');
            let text = ex.trim_matches('"');
            parse_quantity(text, dim).unwrap_or_else(|e| panic!("{name}: {ex}: {e}"));
            checked += 1;
        }
    }
    assert!(checked > 30);
}

/// Pedestals and supports between a node, a pedestal and the ground.
#[test]
fn pedestals_and_linked_supports() {
    use bbsim_core::model::rotor::Attachment;
    let m = good("pedestals.toml");
    let r = &m.rotor;
    assert_eq!(r.pedestals.len(), 2);
    assert_eq!((r.pedestals[1].mass_x, r.pedestals[1].mass_y), (4.0, 5.0));
    let ends: Vec<(Attachment, Option<usize>)> = r.supports.iter().map(|s| (s.at, s.to)).collect();
    assert_eq!(
        ends,
        vec![
            (Attachment::Node(0), Some(0)),
            (Attachment::Pedestal(0), None),
            (Attachment::Node(4), Some(1)),
            (Attachment::Pedestal(1), None)
        ]
    );
    // pedestal masses are not rotor mass
    let shaft = 7810.0 * std::f64::consts::PI * 0.02f64.powi(2) * 0.4;
    assert!((r.total_mass() - shaft).abs() < 1e-9 * shaft);
    let bad = "version = 1\n[[materials]]\nname = \"s\"\nyoungs_modulus = 2e11\npoisson_ratio = 0.3\ndensity = 7800\n[[shaft]]\nlength = 1\nouter_diameter = 0.05\n[[supports]]\nnode = 0\nto = \"nowhere\"\nkxx = 1e6\n";
    let e = parse_model(bad, "bad").unwrap_err().to_string();
    assert!(e.contains("supports[0].to = \"nowhere\": no [[pedestals]] are defined"), "{e}");
}

/// Every form of `race_drag` reaches its law: Palmgren (3.18), a polynomial in rpm converted to
/// rad/s with its share, a + b·ω, none, locked.
#[test]
fn race_drag_forms() {
    use bbsim_core::model::drag::RaceDrag;
    let m = good("race_drag_forms.toml");
    let d: Vec<RaceDrag> = m.backup_bearings.iter().map(|(_, b)| b.race_drag).collect();
    assert_eq!(
        d[0],
        RaceDrag::Palmgren { z: 0.0012, preload: 150.0, static_load_rating: 10.2e3, mean_diameter: 38.5e-3 }
    );
    // τ = 0.5·(−2e-8·n − 1e-3) with n in rpm: at ω = 100 rad/s, n = 954.93 rpm
    let RaceDrag::Polynomial { share, .. } = d[1] else { panic!("{:?}", d[1]) };
    assert_eq!(share, 0.5);
    let n = 100.0 * 30.0 / PI;
    let want = -0.5 * (2e-8 * n + 1e-3);
    assert_close("polynomial in rpm", d[1].torque(100.0, 0.0, 0.1).torque, want, 1e-12);
    assert_eq!(d[2], RaceDrag::Linear { a: 2e-3, b: 1e-6 });
    assert_eq!(d[3], RaceDrag::None);
    assert_eq!(d[4], RaceDrag::Locked);
    for (word, law) in [("thesis", RaceDrag::thesis_rig()), ("thesis-4.8", RaceDrag::thesis_polynomial())] {
        let text = std::fs::read_to_string(fixtures().join("good/race_drag_forms.toml"))
            .unwrap()
            .replace("race_drag = \"none\"", &format!("race_drag = \"{word}\""));
        let m = parse_model(&text, "t").unwrap();
        assert_eq!(m.backup_bearings[3].1.race_drag, law, "{word}");
    }
}

// ---------------------------------------------------------------------------------------------
// examples/compressor_drop.toml (issue 23, part 4)

/// ROSS's `compressor_example` on two AMBs: the rotor is the import of ROSS's saved file with
/// its two tilting-pad bearings left out (91 shaft elements as 55 + 36 layers, 7 disks, the 12
/// seals), and the setup is what the file's comments say: 246.87 kg, AMBs of 1.5e7 N/m whose
/// PD sag stays inside the backup bearings' clearance, every levitated mode damped at rest and
/// at the 11 000 r/min drop speed with the first pair near 70 Hz, and the modes the drop keeps
/// for each cutoff of the benchmark (BENCHMARKS.md). Setup only: no drop is run here.
#[test]
fn compressor_drop() {
    use bbsim_core::io::ross::import_ross;
    use bbsim_core::model::amb::AmbModel;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let m = load_model(&root.join("../../examples/compressor_drop.toml")).unwrap_or_else(|e| panic!("{e}"));

    // the rotor is the import, less ROSS's two bearings
    let ross = std::fs::read_to_string(root.join("tests/fixtures/ross/examples/compressor_example.toml")).unwrap();
    let imported = import_ross(&ross, "compressor_example.toml").unwrap();
    let mut want = parse_model(&imported.model_toml, "compressor_example").unwrap().rotor;
    let bearings: Vec<String> =
        want.supports.iter().filter(|s| s.name.starts_with("Bearing")).map(|s| s.name.clone()).collect();
    assert_eq!(bearings, ["Bearing 0", "Bearing 13"]);
    want.supports.retain(|s| !s.name.starts_with("Bearing"));
    assert_eq!(m.rotor, want, "the example's rotor is the import of ROSS's file without its bearings");
    assert_eq!(
        (m.rotor.elements.len() + m.rotor.layers.len(), m.rotor.disks.len(), m.rotor.supports.len()),
        (91, 7, 12)
    );
    let mass = m.rotor.total_mass();
    assert_close("rotor mass", mass, 246.87, 1e-4);
    // the only warnings are ROSS's token modulus of the sleeves (mass only)
    assert!(
        m.warnings.iter().all(|w| w.key.as_deref().is_some_and(|k| k.starts_with("materials[2]"))),
        "{:?}",
        m.warnings
    );

    // AMBs where ROSS's bearings were, backup bearings 50.5 mm outboard, k = ki*kp - ks
    let node = |n: &str| m.station(n).unwrap_or_else(|| panic!("station {n}")).node;
    assert_eq!((node("bb1"), node("amb1"), node("amb2"), node("bb2")), (5, 7, 48, 49));
    let g = 9.81;
    for a in &m.ambs {
        let AmbModel::Controller(p) = &a.model else { panic!("{}: a controller AMB", a.name) };
        assert_close(&format!("{} k_eff", a.name), p.effective_stiffness(), 1.5e7, 2e-3);
        assert_close(&format!("{} c", a.name), p.effective_damping(), 1.40e4, 2e-3);
        // the magnets hold the static load with margin
        assert!(p.saturation_force() > 3.5 * mass * g / 2.0, "{}: {} N", a.name, p.saturation_force());
    }
    let AmbModel::Controller(p) = &m.ambs[0].model else { unreachable!() };
    let sag = mass * g / (2.0 * p.effective_stiffness());
    for (_, b) in &m.backup_bearings {
        assert_close("clearance", b.contact.clearance, 250e-6, 1e-12);
        assert!(sag < 0.5 * b.contact.clearance, "PD sag {sag} m against the clearance {}", b.contact.clearance);
    }
    assert_close("drop speed", m.event.drop_speed, 11000.0 * PI / 30.0, 1e-12);

    // levitated modes (the AMBs' PD equivalent, the seals at each speed)
    let mats = RotorMatrices::assemble(&m.levitated_rotor()).unwrap();
    let analysis = ModalAnalysis::new(&mats, ModalSettings::default()).unwrap();
    for rpm in [0.0, 11000.0] {
        let res = analysis.at_speed(rpm * PI / 30.0).unwrap();
        let f: Vec<f64> = res.modes.iter().map(|md| md.natural_frequency / (2.0 * PI)).collect();
        let zeta: Vec<f64> = res.modes.iter().map(|md| md.damping_ratio.unwrap_or(0.0)).collect();
        println!("compressor at {rpm} r/min: {:?} Hz, zeta {:?}", &f[..8], &zeta[..8]);
        assert!(res.modes.iter().all(|md| !md.rigid_body), "the AMBs hold every rigid-body mode");
        assert!(zeta.iter().all(|z| *z > 0.0), "every levitated mode is damped at {rpm} r/min: {zeta:?}");
        assert!(f[..2].iter().all(|v| (69.0..77.0).contains(v)), "first pair {:?}", &f[..2]);
        assert!(zeta[..4].iter().all(|z| *z > 0.1), "the rigid-body pairs are well damped: {:?}", &zeta[..4]);
    }

    // the modes the drop keeps for each cutoff of the benchmark (BENCHMARKS.md), and the
    // thesis rig's beside them
    let modes_kept = |model: &Model| -> Vec<usize> {
        [1000.0, 3000.0, 10000.0, 30000.0]
            .iter()
            .map(|&hz| {
                let mut mm = model.clone();
                mm.solver.max_mode_frequency = hz;
                bbsim_core::simulation::Simulation::new(&mm).unwrap().system.rotor.n
            })
            .collect()
    };
    let kept = modes_kept(&m);
    println!("compressor: modes kept at 1, 3, 10, 30 kHz: {kept:?} of {} DOF", mats.n_dof());
    assert_eq!(kept, [10, 20, 58, 128], "of {} DOF", mats.n_dof());
    let rig = load_model(&thesis_rig_path()).unwrap();
    let rig_kept = modes_kept(&rig);
    println!("thesis rig: modes kept at 1, 3, 10, 30 kHz: {rig_kept:?} of {} DOF", 4 * rig.rotor.n_nodes());
    assert_eq!(rig_kept, [8, 12, 20, 36]);
}

/// Issue 25, part 4: values that made the drop diverge at t = 0 "in the rotor", with no key,
/// are refused by their plausibility range at their key (each 1e300 the issue listed, and a
/// drive's speed checked like the drop speed).
#[test]
fn values_no_machine_has_are_refused_at_their_key() {
    use bbsim_core::io::overrides::apply_overrides;
    let cases: [(&[&str], &str, &str); 6] = [
        (&["unbalance[0].magnitude=\"1e300 g*mm\""], "unbalance[0].magnitude", "expected an unbalance"),
        (&["ambs[0].coil_resistance=\"1e300 V/A\""], "ambs[0].coil_resistance", "10 kohm"),
        (&["environment.gravity=[0, \"-1e300 m/s^2\", 0]"], "environment.gravity", "gravity component"),
        (&["event.drop_speed=\"1e300 rpm\""], "event.drop_speed", "rotor speed"),
        (
            &["backup_bearings[0].exponent=1.5", "backup_bearings[0].stiffness=\"1e10 N/m^1.5\"", "backup_bearings[0].hunt_crossley=1e300"],
            "backup_bearings[0].hunt_crossley",
            "Hunt–Crossley",
        ),
        (&["drive={ ramp = { from = \"0 rpm\", to = \"1e300 rpm\", end = \"1 s\" } }"], "drive.ramp", "rotor speed"),
    ];
    for (sets, path, says) in cases {
        let mut all: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        if path.starts_with("drive") {
            all.push("event.drop_speed=\"0 rpm\"".into());
        }
        let text = apply_overrides(bbsim_core::THESIS_RIG_TOML, &all).unwrap();
        let text = if path.starts_with("drive") { text.replace("drop_speed = \"0 rpm\"", "") } else { text };
        // the Hertzian law takes no `damping` (the rig's bb1 has one)
        let text = if path.contains("hunt_crossley") { text.replacen("damping = \"2000 N*s/m\"", "", 1) } else { text };
        let e = parse_model(&text, "rig").expect_err(path).to_string();
        assert!(e.contains(path) && e.contains(says), "{sets:?}: {e}");
    }
}
