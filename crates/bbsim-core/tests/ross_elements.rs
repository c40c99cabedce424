//! Shaft-element matrices against ROSS 3.1.0 (`tests/fixtures/ross/element_matrices.json`,
//! made by `tools/ross/make_fixtures.py`): cylindrical, conical hollow, no shear, no rotary
//! inertia, Hutchinson shear coefficient. Same DOF order (x, y, θx, θy per node).

use bbsim_core::model::rotor::{Material, ShaftElement, ShearCoefficient};
use serde_json::Value;

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
}

#[test]
fn element_matrices_match_ross() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/ross/element_matrices.json"))
            .unwrap();
    let doc: Value = serde_json::from_str(&text).unwrap();
    let elements = doc["elements"].as_object().unwrap();
    assert_eq!(elements.len(), 5);
    for (name, e) in elements {
        let p = &e["properties"];
        let f = |k: &str| p[k].as_f64().unwrap();
        let mat = &p["material"];
        let el = ShaftElement {
            length: f("L"),
            outer_diameter_left: f("odl"),
            outer_diameter_right: f("odr"),
            inner_diameter_left: f("idl"),
            inner_diameter_right: f("idr"),
            material: Material {
                name: "steel".into(),
                youngs_modulus: mat["E"].as_f64().unwrap(),
                shear_modulus: mat["G_s"].as_f64().unwrap(),
                density: mat["rho"].as_f64().unwrap(),
            },
            shear: p["shear_effects"].as_bool().unwrap(),
            rotary_inertia: p["rotary_inertia"].as_bool().unwrap(),
            gyroscopic: p["gyroscopic"].as_bool().unwrap(),
            shear_coefficient: match p["shear_method_calc"].as_str().unwrap() {
                "hutchinson" => ShearCoefficient::HutchinsonRoss,
                _ => ShearCoefficient::Cowper,
            },
            damping_alpha: 0.0,
            damping_beta: 0.0,
            axial_force: 0.0,
            torque: 0.0,
        };
        assert!((el.shear_parameter() - f("phi")).abs() <= 1e-13 * f("phi").max(1e-300), "{name}: phi");
        assert!((el.mass() - f("m")).abs() <= 1e-13 * f("m"), "{name}: mass");
        let mine = el.matrices();
        for (label, ours, theirs) in [
            ("M", mine.mass, matrix(&e["M"])),
            ("K", mine.stiffness, matrix(&e["K"])),
            ("G", mine.gyroscopic, matrix(&e["G"])),
        ] {
            let scale = theirs.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            for r in 0..8 {
                for c in 0..8 {
                    // both are exact integrals of the same polynomials: round-off only
                    assert!(
                        (ours[r][c] - theirs[r][c]).abs() <= 1e-12 * scale,
                        "{name}: {label}[{r}][{c}] = {} vs ROSS {}",
                        ours[r][c],
                        theirs[r][c]
                    );
                }
            }
        }
    }
}
