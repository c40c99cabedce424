//! `export-ross`: a bbsim rotor written as a ROSS rotor file imports back with the same
//! modes, and what has no faithful ROSS counterpart is refused by name.

use bbsim_core::analysis::{ModalAnalysis, ModalSettings, Reduction};
use bbsim_core::io::parse_model;
use bbsim_core::io::ross::import_ross;
use bbsim_core::io::ross_export::export_ross;
use bbsim_core::model::rotor::{RotorKind, RotorMatrices, ShaftDamping};
use bbsim_core::model::Model;

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn imported(fixture: &str) -> Model {
    let r = import_ross(&read(&format!("tests/fixtures/ross/{fixture}")), fixture).unwrap();
    parse_model(&r.model_toml, fixture).unwrap()
}

/// import(export(model)) has the same lateral modes as the model, 1e-10 relative on ωn and
/// ωd and 1e-10 absolute on the log decrement, at 0, 300 and 1000 rad/s: every number is
/// written in its shortest round-trip form, so the matrices are the same to the last bit
/// except where the two files order a sum differently.
fn round_trip(name: &str, model: &Model) {
    let text = export_ross(&model.rotor, name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let back = import_ross(&text, name).unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
    assert!(back.not_converted.is_empty(), "{name}: {:?}", back.not_converted);
    let again = parse_model(&back.model_toml, name).unwrap();
    assert_eq!(again.rotor.elements.len(), model.rotor.elements.len(), "{name}");
    assert_eq!(again.rotor.layers.len(), model.rotor.layers.len(), "{name}");
    assert_eq!(again.rotor.couplings, model.rotor.couplings, "{name}");
    let settings = ModalSettings { num_modes: 12, reduction: Reduction::Full, ..ModalSettings::default() };
    let a = ModalAnalysis::new(&RotorMatrices::assemble(&model.rotor).unwrap(), settings.clone()).unwrap();
    let b = ModalAnalysis::new(&RotorMatrices::assemble(&again.rotor).unwrap(), settings).unwrap();
    for speed in [0.0, 300.0, 1000.0] {
        let (ma, mb) = (a.at_speed(speed).unwrap().modes, b.at_speed(speed).unwrap().modes);
        assert_eq!(ma.len(), mb.len(), "{name} @ {speed}");
        for (i, (x, y)) in ma.iter().zip(&mb).enumerate() {
            let rel = |p: f64, q: f64| (p - q).abs() / q.abs().max(1e-300);
            if x.rigid_body {
                continue;
            }
            assert!(
                rel(x.natural_frequency, y.natural_frequency) < 1e-10,
                "{name} @ {speed}, mode {i}: {} vs {}",
                x.natural_frequency,
                y.natural_frequency
            );
            assert!(
                rel(x.damped_frequency, y.damped_frequency) < 1e-10 || x.damped_frequency.abs() < 1e-9,
                "{name} @ {speed}, mode {i}"
            );
            if let (Some(p), Some(q)) = (x.log_dec, y.log_dec) {
                assert!((p - q).abs() < 1e-10, "{name} @ {speed}, mode {i}: log dec {p} vs {q}");
            }
        }
    }
}

#[test]
fn exported_rotors_import_back_with_the_same_modes() {
    // shaft with element damping, disks, anisotropic damped bearings
    round_trip("rubbing", &parse_model(&read("../../examples/ross/rubbing.toml"), "rubbing").unwrap());
    // the thesis rig's flexible rotor (free-free: its rigid-body modes are skipped), without its
    // modal damping (refused below)
    let mut rig = parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
    rig.rotor.damping = ShaftDamping::None;
    round_trip("thesis rig", &rig);
    // bearings and a seal tabulated against speed (PCHIP and linear, ROSS's extrapolation)
    round_trip("speed_dependent", &imported("speed_dependent.toml"));
    // layered shaft and sleeve, seals with tables: ROSS's compressor_example
    round_trip("compressor", &imported("examples/compressor_example.toml"));
    // element flags and the Hutchinson variant
    round_trip("flags", &imported("flags.toml"));
    // seals on speed × frequency grids, bearing added mass (constant and tabulated), shaft
    // elements under axial force and torque
    round_trip("grid_tables", &imported("grid_tables.toml"));
    round_trip("added_mass", &imported("added_mass.toml"));
    round_trip("axial_torque", &imported("axial_torque.toml"));
    // a flexible coupling between two shafts (its dampers included)
    round_trip("coupling", &imported("coupling.toml"));
}

#[test]
fn what_ross_cannot_hold_is_refused_by_name() {
    let linked = imported("linked_support.toml");
    let e = export_ross(&linked.rotor, "linked").unwrap_err();
    assert!(e.part.starts_with("pedestals[0]"), "{e}");
    let mut rigid = parse_model(bbsim_core::THESIS_RIG_TOML, "rig").unwrap();
    assert_eq!(export_ross(&rigid.rotor, "rig").unwrap_err().part, "shaft_damping", "modal damping");
    rigid.rotor.kind = RotorKind::Rigid;
    assert_eq!(export_ross(&rigid.rotor, "rig").unwrap_err().part, "rotor.kind");
    let mut hold = imported("speed_dependent.toml");
    let s = hold.rotor.supports.iter_mut().find(|s| s.speeds.len() > 1).unwrap();
    s.extrapolation = bbsim_core::model::rotor::Extrapolation::Hold;
    let e = export_ross(&hold.rotor, "hold").unwrap_err();
    assert!(e.part.starts_with("supports[") && e.message.contains("hold"), "{e}");
}
