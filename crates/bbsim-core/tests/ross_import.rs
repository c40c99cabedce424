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
    let imported = import_ross(&fixture(&format!("{name}.toml")), &format!("{name}.toml")).unwrap();
    assert!(imported.not_converted.is_empty(), "{name}: {:?}", imported.not_converted);
    let model =
        parse_model(&imported.model_toml, name).unwrap_or_else(|e| panic!("{name}: {e}\n{}", imported.model_toml));
    let mats = RotorMatrices::assemble(&model.rotor).unwrap();
    let settings = ModalSettings { num_modes: 40, reduction: Reduction::Full, ..ModalSettings::default() };
    let analysis = ModalAnalysis::new(&mats, settings).unwrap();
    let reference: Value = serde_json::from_str(&fixture(&format!("{name}.modes.json"))).unwrap();
    for sp in reference["speeds"].as_array().unwrap() {
        let speed = sp["speed_rad_s"].as_f64().unwrap();
        let res = analysis.at_speed(speed).unwrap();
        let ours: Vec<_> = res.modes.iter().filter(|m| !m.rigid_body && !m.overdamped).collect();
        let theirs = sp["modes"].as_array().unwrap();
        assert!(ours.len() >= theirs.len(), "{name} @ {speed}: {} modes, ROSS {}", ours.len(), theirs.len());
        for (i, (a, b)) in ours.iter().zip(theirs).enumerate() {
            let wn = b["wn_rad_s"].as_f64().unwrap();
            let wd = b["wd_rad_s"].as_f64().unwrap();
            let ld = b["log_dec"].as_f64().unwrap();
            let rel = |x: f64, y: f64| (x - y).abs() / y.abs();
            assert!(
                rel(a.natural_frequency, wn) < 1e-8,
                "{name} @ {speed} rad/s, mode {i}: wn {} vs ROSS {wn}",
                a.natural_frequency
            );
            assert!(
                rel(a.damped_frequency, wd) < 1e-8,
                "{name} @ {speed} rad/s, mode {i}: wd {} vs ROSS {wd}",
                a.damped_frequency
            );
            assert!(
                (a.log_dec.unwrap() - ld).abs() < 1e-8,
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

#[test]
fn unsupported_element_class_is_reported_by_name() {
    // a coupling in the shaft line: the rotor cannot be converted, and the error names it
    let e = import_ross(&fixture("unsupported_coupling.toml"), "unsupported_coupling.toml").unwrap_err();
    assert!(e.to_string().contains("CouplingElement_Coupling 3"), "{e}");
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
