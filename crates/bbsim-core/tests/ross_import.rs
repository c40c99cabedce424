//! ROSS import: the lateral natural frequencies of each imported fixture rotor agree with ROSS's
//! own `run_modal` (fixtures made by `tools/ross/make_fixtures.py` with ROSS 3.1.0).

use bbsim_core::analysis::{ModalAnalysis, ModalSettings, Reduction, Whirl};
use bbsim_core::io::parse_model;
use bbsim_core::io::ross::import_ross;
use bbsim_core::model::rotor::RotorMatrices;
use serde_json::Value;

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!("{}/tests/fixtures/ross/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

/// Imports `name`.toml and compares with `name`.modes.json. ROSS and bbsim build the same
/// matrices (checked to 1e-12 in ross_elements.rs) and both balance the state matrix before
/// the eigen-solve, so the results agree to round-off: 1e-8 relative on wn and wd, 1e-8
/// absolute on the log decrement. (For free_free at 1500 rad/s both agree with a 40-digit
/// mpmath solution of the lateral model to 1e-12; an unbalanced solve was off by 1.3e-8.)
fn check(name: &str) {
    check_with(name, 1e-8, f64::INFINITY);
}

/// [`check`] with the relative tolerance `tol` on wn and wd (absolute on the log decrement),
/// on the modes of both lists with a damping ratio below `max_zeta`.
fn check_with(name: &str, tol: f64, max_zeta: f64) {
    check_text(name, &fixture(&format!("{name}.toml")), tol, max_zeta);
}

/// [`check_with`] on the ROSS file `text` (a variant of `name`.toml with the same modes).
fn check_text(name: &str, text: &str, tol: f64, max_zeta: f64) {
    let imported = import_ross(text, &format!("{name}.toml")).unwrap();
    assert!(imported.not_converted.is_empty(), "{name}: {:?}", imported.not_converted);
    let model =
        parse_model(&imported.model_toml, name).unwrap_or_else(|e| panic!("{name}: {e}\n{}", imported.model_toml));
    let mats = RotorMatrices::assemble(&model.rotor).unwrap();
    let settings = ModalSettings { num_modes: 40, reduction: Reduction::Full, ..ModalSettings::default() };
    let analysis = ModalAnalysis::new(&mats, settings).unwrap();
    let reference: Value = serde_json::from_str(&fixture(&format!("{name}.modes.json"))).unwrap();
    let (mut worst, mut worst_ld) = (0.0f64, 0.0f64);
    for sp in reference["speeds"].as_array().unwrap() {
        let speed = sp["speed_rad_s"].as_f64().unwrap();
        let res = analysis.at_speed(speed).unwrap();
        let ours: Vec<_> = res
            .modes
            .iter()
            .filter(|m| !m.rigid_body && !m.overdamped && m.damping_ratio.is_some_and(|z| z.abs() < max_zeta))
            .collect();
        let theirs: Vec<&Value> = sp["modes"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|m| m["damping_ratio"].as_f64().is_some_and(|z| z.abs() < max_zeta))
            .collect();
        assert!(ours.len() >= theirs.len(), "{name} @ {speed}: {} modes, ROSS {}", ours.len(), theirs.len());
        for (i, (a, b)) in ours.iter().zip(&theirs).enumerate() {
            let wn = b["wn_rad_s"].as_f64().unwrap();
            let wd = b["wd_rad_s"].as_f64().unwrap();
            let ld = b["log_dec"].as_f64().unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
            worst = worst.max(rel(a.natural_frequency, wn)).max(rel(a.damped_frequency, wd));
            worst_ld = worst_ld.max((a.log_dec.unwrap_or(f64::NAN) - ld).abs());
            assert!(
                rel(a.natural_frequency, wn) < tol,
                "{name} @ {speed} rad/s, mode {i}: wn {} vs ROSS {wn}",
                a.natural_frequency
            );
            assert!(
                rel(a.damped_frequency, wd) < tol,
                "{name} @ {speed} rad/s, mode {i}: wd {} vs ROSS {wd}",
                a.damped_frequency
            );
            assert!(
                (a.log_dec.unwrap() - ld).abs() < tol,
                "{name} @ {speed} rad/s, mode {i}: log dec {:?} vs ROSS {ld}",
                a.log_dec
            );
            // whirl is defined only at speed and for modes not degenerate with a neighbour
            let isolated =
                theirs.iter().enumerate().all(|(j, o)| j == i || rel(o["wn_rad_s"].as_f64().unwrap(), wn) > 1e-6);
            let ross_whirl = b["whirl"].as_str().unwrap_or("");
            if speed != 0.0 && isolated && (ross_whirl == "Forward" || ross_whirl == "Backward") {
                let expected = if ross_whirl == "Forward" { Whirl::Forward } else { Whirl::Backward };
                assert_eq!(a.whirl, expected, "{name} @ {speed} rad/s, mode {i} ({wn} rad/s)");
            }
        }
    }
    eprintln!("{name}: ROSS agreement wn/wd {worst:.1e} relative, log dec {worst_ld:.1e} absolute");
}

#[test]
fn cylindrical_rotor_matches_ross() {
    check("cylindrical");
}

#[test]
fn conical_hollow_rotor_matches_ross() {
    check("conical");
}

#[test]
fn speed_dependent_bearings_and_seal_match_ross() {
    check("speed_dependent");
}

#[test]
fn element_flags_match_ross() {
    check("flags");
}

#[test]
fn free_free_rotor_matches_ross() {
    check("free_free");
}

#[test]
fn element_damping_matches_ross() {
    check("shaft_damping");
}

#[test]
fn linked_supports_and_off_shaft_masses_match_ross() {
    // bearings linking the shaft to off-shaft point masses, which sit on supports to ground
    check("linked_support");
    let r = import_ross(&fixture("linked_support.toml"), "linked_support.toml").unwrap();
    let m = parse_model(&r.model_toml, "l").unwrap();
    assert_eq!(m.rotor.pedestals.len(), 2);
    assert_eq!(m.rotor.supports.len(), 4);
}

/// A flexible coupling between two shafts (ROSS's CouplingElement: hub masses and inertias,
/// unequal x/y translational and rotational springs and dampers) matches ROSS's lateral modes
/// to 1e-8, also when the file leaves a diametral inertia at 0 (ROSS then takes Ip/2, as the
/// fixture's Id_r = 0.0045 = Ip_r/2 was made). Its axial and torsional terms are named in the
/// notes; the coupling adds one node, so the second shaft's elements start at node 4.
#[test]
fn couplings_match_ross() {
    check("coupling");
    let text = fixture("coupling.toml");
    let r = import_ross(&text, "coupling.toml").unwrap();
    for key in ["kt_z", "kr_z", "ct_z", "cr_z"] {
        assert!(r.notes.iter().any(|n| n.contains("Coupling 3") && n.contains(key)), "{key}: {:?}", r.notes);
    }
    let m = parse_model(&r.model_toml, "coupling").unwrap();
    assert_eq!((m.rotor.elements.len(), m.rotor.couplings.len(), m.rotor.n_nodes()), (6, 1, 8));
    assert_eq!(m.rotor.element_nodes(), vec![0, 1, 2, 4, 5, 6]);
    let c = &m.rotor.couplings[0];
    assert_eq!((c.node, c.diametral_inertia_left, c.diametral_inertia_right), (3, 0.008, 0.0045));
    let z = m.rotor.node_positions();
    assert!((z[4] - z[3] - 0.08).abs() < 1e-15 && (z[7] - 1.28).abs() < 1e-12, "{z:?}");
    let defaulted = text.replace("Id_r = 0.0045", "Id_r = 0.0");
    assert_ne!(defaulted, text);
    check_text("coupling", &defaulted, 1e-8, f64::INFINITY);
}

/// ROSS's choice of C0: rotor-level alpha/beta given with element damping (a shaft element's
/// alpha/beta, the coupling's dampers) make ROSS warn and use C0 = alpha M0 + beta K0 alone,
/// with M0, K0 of the shaft, couplings and disks; the import does the same (1e-8).
#[test]
fn rotor_damping_replaces_element_and_coupling_damping_as_in_ross() {
    check("coupling_rotor_damping");
    let r = import_ross(&fixture("coupling_rotor_damping.toml"), "c.toml").unwrap();
    assert!(r.notes.iter().any(|n| n.contains("alpha/beta alone")), "{:?}", r.notes);
    let m = parse_model(&r.model_toml, "c").unwrap();
    let c = &m.rotor.couplings[0];
    assert_eq!((c.damping, c.rotational_damping), ([0.0; 2], [0.0; 2]));
    assert_eq!((m.rotor.elements[0].damping_alpha, m.rotor.elements[0].damping_beta), (0.0, 0.0));
    assert_eq!(m.rotor.damping, bbsim_core::model::rotor::ShaftDamping::Rayleigh { alpha: 0.5, beta: 2e-5 });
}

/// ROSS's modal_damping_ratio: ratios by place in its combined list of lateral, axial and
/// torsional modes at speed 0 (here the axial mode on the bearing's kzz and the first
/// torsional mode fall between lateral ones, the torsional rigid-body mode is below 1 rpm),
/// converted to `type = "modal-supported"` with the lateral modes' ratios: ROSS's modes to 1e-8,
/// with bearing added mass too.
#[test]
fn modal_damping_ratio_matches_ross() {
    check("modal_damping");
    let r = import_ross(&fixture("modal_damping.toml"), "m.toml").unwrap();
    let m = parse_model(&r.model_toml, "m").unwrap();
    // lateral modes 0, 1 are ROSS's 0, 1; the axial mode is ROSS's 2; lateral 2.. are 3..;
    // the torsional mode at 650 rad/s shifts the lateral ones above it by one more
    let bbsim_core::model::rotor::ShaftDamping::Supported { zeta, default } = &m.rotor.damping else {
        panic!("{:?}\n{}", m.rotor.damping, r.model_toml)
    };
    assert_eq!(&zeta[..4], &[0.01, 0.02, 0.04, 0.05], "{}", r.model_toml);
    assert_eq!(*default, 0.005);
    // with bearing added mass (constant, tabulated against speed, and axial): ROSS's modes and
    // modal damping are those on M(0), added mass included
    check("modal_damping_added_mass");
    let r = import_ross(&fixture("modal_damping_added_mass.toml"), "m.toml").unwrap();
    assert!(r.not_converted.is_empty(), "{:?}", r.not_converted);
    // without the axial stiffness the axial mode is rigid (not counted): the list shifts
    let text = fixture("modal_damping.toml").replacen("kzz = [ 1000000.0,]", "kzz = [ 0.0,]", 1);
    let r = import_ross(&text, "m.toml").unwrap();
    let m = parse_model(&r.model_toml, "m").unwrap();
    let bbsim_core::model::rotor::ShaftDamping::Supported { zeta, .. } = &m.rotor.damping else { panic!() };
    assert_eq!(&zeta[..4], &[0.01, 0.02, 0.03, 0.04], "{}", r.model_toml);
    // repeated frequencies with different ratios (an isotropic rotor) are not converted
    let iso = fixture("modal_damping.toml")
        .replace("kyy = [ 800000.0,]", "kyy = [ 1000000.0,]")
        .replace("kyy = [ 700000.0,]", "kyy = [ 1100000.0,]");
    let r = import_ross(&iso, "iso.toml").unwrap();
    assert!(r.not_converted.iter().any(|n| n.contains("repeated frequency")), "{:?}", r.not_converted);
    assert!(parse_model(&r.model_toml, "iso").is_ok());
}

/// `type = "modal-supported"`: at speed 0 (no gyroscopic coupling) C is diagonal in the
/// undamped modes on the supports, so each mode's damping ratio is its ζ, the listed ones in
/// order and `default_zeta` past the list (1e-10). Its keys are checked; a cross-coupled
/// support stiffness is refused by the assembly.
#[test]
fn modal_supported_damping_gives_each_mode_its_ratio() {
    let text = |damping: &str, kxy: &str| {
        format!(
            "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\nshear_modulus = \"81 GPa\"\ndensity = \"7810 kg/m^3\"\n[[shaft]]\nlength = 1.2\nouter_diameter = 0.05\nelements = 8\n[[supports]]\nname = \"a\"\nnode = 0\nkxx = 1e6\nkyy = 2e6\n{kxy}[[supports]]\nname = \"b\"\nnode = 8\nkxx = 1.5e6\nkyy = 0.5e6\n[shaft_damping]\n{damping}\n"
        )
    };
    // the modes are those on the supports with their added mass (the second support's, here)
    for added_mass in ["", "mxx = 4\nmyy = 6\n"] {
        let damping = "type = \"modal-supported\"\nzeta = [0.01, 0.02, \"3 %\"]\ndefault_zeta = 0.005";
        let text = text(damping, "").replace("kyy = 0.5e6\n", &format!("kyy = 0.5e6\n{added_mass}"));
        let m = parse_model(&text, "m").unwrap();
        assert_eq!(m.rotor.supports[1].has_added_mass(), !added_mass.is_empty());
        let mats = RotorMatrices::assemble(&m.rotor).unwrap();
        let settings = ModalSettings { num_modes: 8, reduction: Reduction::Full, ..ModalSettings::default() };
        let modes = ModalAnalysis::new(&mats, settings).unwrap().at_speed(0.0).unwrap().modes;
        let zeta: Vec<f64> = modes.iter().map(|m| m.damping_ratio.unwrap()).collect();
        for (i, (z, want)) in zeta.iter().zip([0.01, 0.02, 0.03, 0.005, 0.005, 0.005, 0.005, 0.005]).enumerate() {
            assert!((z - want).abs() < 1e-10, "{added_mass:?} mode {i}: ζ {z} vs {want} ({zeta:?})");
        }
    }
    for (damping, path, expected) in [
        (
            "type = \"modal-supported\"\nzeta = 0.01\ndefault_zeta = [0.1, 0.2]",
            "shaft_damping.default_zeta",
            "one damping ratio",
        ),
        ("type = \"modal-supported\"\nzeta = 0.01\nalpha = 1", "shaft_damping.alpha", "not used"),
        ("type = \"modal\"\nzeta = 0.01\ndefault_zeta = 0.1", "shaft_damping.default_zeta", "not used"),
        ("type = \"modal-supported\"\nzeta = [1.5]", "shaft_damping.zeta", "below 1"),
    ] {
        let e = parse_model(&text(damping, ""), "bad").unwrap_err();
        assert!(e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected)), "{path}: {e}");
    }
    let m = parse_model(&text("type = \"modal-supported\"\nzeta = 0.01", "kxy = 1e5\n"), "m").unwrap();
    let e = RotorMatrices::assemble(&m.rotor).unwrap_err();
    assert!(e.to_string().contains("symmetric"), "{e}");
}

#[test]
fn unconvertible_element_classes_are_reported_by_name() {
    // an element class bbsim does not know in the shaft line (ROSS 1.x's ShaftTaperedElement,
    // which ROSS 3.1 cannot load either): its matrices are unknown, the rotor is refused
    let coupling = fixture("coupling.toml");
    let tapered = coupling.replace("CouplingElement_Coupling 3", "ShaftTaperedElement_Coupling 3");
    let e = import_ross(&tapered, "tapered.toml").unwrap_err();
    assert!(e.to_string().contains("ShaftTaperedElement_Coupling 3") && e.to_string().contains("shaft line"), "{e}");
    // a coupling on the nodes of a shaft element (sharing its n) is not a chain entry
    let layered = coupling.replace("n = 3\ntag = \"Coupling 3\"", "n = 2\ntag = \"Coupling 3\"");
    assert_ne!(layered, coupling);
    let e = import_ross(&layered, "layered.toml").unwrap_err();
    assert!(e.to_string().contains("Coupling 3") && e.to_string().contains("shares node n = 2"), "{e}");
    // an unknown element class beside the shaft is listed and the rest converted
    let mut text = fixture("cylindrical.toml");
    text.push_str("\n[\"GearElement_Gear 0\"]\nn = 2\nm = 5.0\n");
    let r = import_ross(&text, "with_gear.toml").unwrap();
    assert_eq!(r.not_converted.len(), 1, "{:?}", r.not_converted);
    assert!(r.not_converted[0].contains("GearElement_Gear 0"), "{:?}", r.not_converted);
    assert!(parse_model(&r.model_toml, "g").is_ok());
}

#[test]
fn ball_and_magnetic_bearings_import_as_their_coefficients() {
    for f in ["unsupported.toml", "magnetic_as_bearing.toml"] {
        let r = import_ross(&fixture(f), f).unwrap();
        assert!(r.not_converted.is_empty(), "{f}: {:?}", r.not_converted);
        let m = parse_model(&r.model_toml, f).unwrap();
        assert!(!m.rotor.supports.is_empty());
    }
    let r = import_ross(&fixture("magnetic_as_bearing.toml"), "m.toml").unwrap();
    assert!(r.notes.iter().any(|n| n.contains("kp_pid")), "{:?}", r.notes);
}

#[test]
fn garbage_is_an_error_not_a_panic() {
    for text in ["", "x = 1", "[[a]]\nb = 2", "[\"ShaftElement_0\"]\nL = \"long\"", "not toml ["] {
        assert!(import_ross(text, "bad.toml").is_err(), "{text:?}");
    }
}

/// Every example rotor ROSS 3.1 ships (tools/ross/make_examples.py) imports with nothing left
/// unconverted, and its lateral modes (the first 8 at 0, 100, 500, 1000 rad/s) agree with
/// ROSS's run_modal to 1e-8 as above; ROSS's axial and torsional modes are not modelled and
/// the fixtures leave them out (counted there). `compressor_example` has 91 elements on 55
/// node pairs: a shaft and a sleeve of another material share each pair, their matrices add.
/// The AMB examples' magnetic bearings are their coefficient tables against frequency, which
/// ROSS's run_modal evaluates at the speed. The two with controller tables have a negative
/// stiffness and damping there (the bias), so some of their eigenvalues are nearly real, and
/// whether such a pair counts as overdamped (bbsim) or as a mode with a log decrement of ±10⁴
/// (ROSS) is a matter of rounding: they are compared on their modes with ζ < 0.5, to about the
/// agreement ROSS itself has between its full and its lateral-only model there (make_examples.py
/// prints it per speed): amb_complex 1e-6 (ROSS 3.4e-8), amb_general 1e-5 (ROSS 4.6e-6 at
/// 100 rad/s, 5.4e-7 at 500).
#[test]
fn every_ross_example_rotor_matches_ross() {
    for (name, tol, max_zeta) in [
        ("rotor_example", 1e-8, f64::INFINITY),
        ("compressor_example", 1e-8, f64::INFINITY),
        ("rotor_example_6dof", 1e-8, f64::INFINITY),
        ("rotor_example_with_damping", 1e-8, f64::INFINITY),
        ("rotor_example_amb_simple", 1e-8, f64::INFINITY),
        ("rotor_example_amb_complex_controllers", 1e-6, 0.5),
        ("rotor_example_amb_general_controllers", 1e-5, 0.5),
    ] {
        check_with(&format!("examples/{name}"), tol, max_zeta);
    }
    let r = import_ross(&fixture("examples/compressor_example.toml"), "compressor_example.toml").unwrap();
    let m = parse_model(&r.model_toml, "compressor").unwrap();
    assert_eq!((m.rotor.elements.len(), m.rotor.layers.len()), (55, 36));
}

/// A layer (`layer = true`) adds its matrices to the chain element before it: a Ø50 mm steel
/// element with a Ø50/Ø70 mm sleeve layered on it has the mass of the two, and the modes of
/// the same rotor built as one Ø70 mm element when the sleeve is the same steel (1e-12).
/// Misplaced layers are errors at their key.
#[test]
fn layers_add_their_matrices() {
    let rotor = |shaft: &str| {
        format!(
            "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\nshear_modulus = \"81 GPa\"\ndensity = \"7810 kg/m^3\"\n{shaft}\n[[supports]]\nname = \"a\"\nnode = 0\nkxx = 1e7\n[[supports]]\nname = \"b\"\nnode = 3\nkxx = 1e7\n"
        )
    };
    let solid =
        (0..3).map(|_| "[[shaft]]\nlength = 0.1\nouter_diameter = 0.07\nmaterial = \"steel\"\n").collect::<String>();
    let layered = (0..3)
        .map(|_| "[[shaft]]\nlength = 0.1\nouter_diameter = 0.05\nmaterial = \"steel\"\n[[shaft]]\nlayer = true\nlength = 0.1\nouter_diameter = 0.07\ninner_diameter = 0.05\nmaterial = \"steel\"\n")
        .collect::<String>();
    let (a, b) = (parse_model(&rotor(&solid), "a").unwrap(), parse_model(&rotor(&layered), "b").unwrap());
    assert_eq!((b.rotor.elements.len(), b.rotor.layers.len()), (3, 3));
    assert!((a.rotor.total_mass() - b.rotor.total_mass()).abs() < 1e-12 * a.rotor.total_mass());
    let settings = ModalSettings { num_modes: 6, reduction: Reduction::Full, ..ModalSettings::default() };
    let modes = |m: &bbsim_core::Model| {
        let mats = RotorMatrices::assemble(&m.rotor).unwrap();
        ModalAnalysis::new(&mats, settings.clone()).unwrap().at_speed(300.0).unwrap().modes
    };
    // the shear coefficient of a solid section differs from that of a core plus a tube, so
    // the two agree only without shear
    let (ma, mb) = (modes(&a), modes(&b));
    let rel =
        ma.iter().zip(&mb).map(|(x, y)| (x.natural_frequency / y.natural_frequency - 1.0).abs()).fold(0.0, f64::max);
    assert!(rel < 2e-2, "layered and solid differ by {rel}");
    let noshear = |t: &str| t.replace("material = \"steel\"\n", "material = \"steel\"\nshear = false\n");
    let (a, b) =
        (parse_model(&rotor(&noshear(&solid)), "a").unwrap(), parse_model(&rotor(&noshear(&layered)), "b").unwrap());
    let (ma, mb) = (modes(&a), modes(&b));
    for (x, y) in ma.iter().zip(&mb) {
        assert!((x.natural_frequency - y.natural_frequency).abs() < 1e-12 * y.natural_frequency);
    }
    for (shaft, path, expected) in [
        ("[[shaft]]\nlayer = true\nlength = 0.1\nouter_diameter = 0.05\nmaterial = \"steel\"\n", "shaft[0].layer", "before it"),
        (
            "[[shaft]]\nlength = 0.1\nouter_diameter = 0.05\nmaterial = \"steel\"\n[[shaft]]\nlayer = true\nlength = 0.2\nouter_diameter = 0.05\nmaterial = \"steel\"\n",
            "shaft[1].length",
            "length of the element",
        ),
        (
            "[[shaft]]\nlength = 0.1\nouter_diameter = 0.05\nmaterial = \"steel\"\n[[shaft]]\nlayer = true\nelements = 2\nlength = 0.1\nouter_diameter = 0.05\nmaterial = \"steel\"\n",
            "shaft[1].elements",
            "one element",
        ),
    ] {
        let e = parse_model(&rotor(shaft).replace("node = 3", "node = 1"), "bad").unwrap_err();
        assert!(e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected)), "{path}: {e}");
    }
}

/// ROSS's speed × frequency tables (two seals, 5 × 4 PCHIP with values that are not monotone,
/// and 3 × 2 linear), evaluated at frequency = speed as ROSS's run_modal does, inside and
/// beyond the grid (2600 rad/s extrapolates on both axes): the modes agree to 1e-8 like the
/// other fixtures.
#[test]
fn speed_by_frequency_tables_match_ross() {
    check("grid_tables");
    let r = import_ross(&fixture("grid_tables.toml"), "grid_tables.toml").unwrap();
    let m = parse_model(&r.model_toml, "grid").unwrap();
    assert_eq!(m.rotor.supports.iter().filter(|s| s.frequencies.len() == 4 && s.speeds.len() == 5).count(), 1);
}

/// Bearing added mass (ROSS mxx, mxy, myx, myy), constant and tabulated against speed, joins
/// the mass matrix at each speed: modes to 1e-8. A non-symmetric added mass is listed as not
/// converted, by name.
#[test]
fn bearing_added_mass_matches_ross() {
    check("added_mass");
    let text = fixture("added_mass.toml").replacen("myx = [ 0.5,]", "myx = [ 0.25,]", 1);
    assert!(text.contains("myx = [ 0.25,]"), "the fixture's myx line moved");
    let r = import_ross(&text, "asymmetric.toml").unwrap();
    assert!(r.not_converted.iter().any(|n| n.contains("Bearing 0") && n.contains("mxy")), "{:?}", r.not_converted);
}

/// Shaft elements under axial force (tension and compression) and torque: ROSS's geometric
/// stiffness `Kaf` and torque stiffness `Ktq` in the lateral DOF, modes to 1e-8.
#[test]
fn axial_force_and_torque_match_ross() {
    check("axial_torque");
}

/// Issue 25, part 4: bad ROSS values are named by their ROSS element and key, not reported as
/// a converted model that does not load; a flag that is not a boolean is refused, not read as
/// its default; a BearingElement without `kxx` is refused, not imported as 0.
#[test]
fn bad_ross_values_are_named_by_their_element_and_key() {
    let base = fixture("conical.toml");
    let cases: [(&str, &str, &str); 9] = [
        ("L = 0.2", "L = -0.2", "`L` = -0.2: expected a positive length"),
        ("odl = 0.06", "odl = 0.0", "`odl` = 0: expected a positive diameter"),
        ("idl = 0.0", "idl = 0.07", "`idl` = 0.07 is not below `odl`"),
        ("E = ", "E = -1.0 #", "`E` = -1: expected a positive Young's modulus"),
        ("rho = ", "rho = 0.0 #", "`rho` = 0: expected a positive density"),
        ("shear_effects = true", "shear_effects = \"yes\"", "`shear_effects` = \"yes\": expected true or false"),
        ("Ip = ", "Ip = 1e6 #", "is more than twice `Id`"),
        ("m = ", "m = -1.0 #", "`m` = -1: expected a mass"),
        ("kxx = ", "kxx_gone = ", "missing `kxx`"),
    ];
    for (from, to, says) in cases {
        assert!(base.contains(from), "{from} not in the fixture");
        let text = base.replacen(from, to, 1);
        let e = bbsim_core::io::ross::import_ross(&text, "bad.toml").expect_err(to).to_string();
        assert!(e.contains(says) && e.contains('_'), "{to}: {e}");
    }
}
