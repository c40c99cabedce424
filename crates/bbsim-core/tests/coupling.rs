//! Couplings (`[[shaft]] type = "coupling"`, ROSS's CouplingElement): the element against
//! closed forms, its place in the chain, and the model file.

use bbsim_core::analysis::{ModalAnalysis, ModalSettings, Reduction};
use bbsim_core::io::parse_model;
use bbsim_core::model::rotor::{Coupling, Material, Rotor, RotorMatrices, ShaftElement};

fn coupling(ml: f64, mr: f64, ipl: f64, ipr: f64, idl: f64, idr: f64) -> Coupling {
    Coupling {
        name: None,
        node: 0,
        length: 0.1,
        mass_left: ml,
        mass_right: mr,
        polar_inertia_left: ipl,
        polar_inertia_right: ipr,
        diametral_inertia_left: idl,
        diametral_inertia_right: idr,
        stiffness: [4e7, 2.5e7],
        rotational_stiffness: [3e4, 1.2e4],
        damping: [0.0; 2],
        rotational_damping: [0.0; 2],
    }
}

/// The non-rigid natural frequencies at `speed`, sorted.
fn frequencies(rotor: &Rotor, speed: f64) -> Vec<f64> {
    let mats = RotorMatrices::assemble(rotor).unwrap();
    let settings = ModalSettings { num_modes: 8, reduction: Reduction::Full, ..ModalSettings::default() };
    let res = ModalAnalysis::new(&mats, settings).unwrap().at_speed(speed).unwrap();
    let mut w: Vec<f64> = res.modes.iter().filter(|m| !m.rigid_body).map(|m| m.natural_frequency).collect();
    w.sort_by(f64::total_cmp);
    w
}

fn assert_found(w: &[f64], expected: f64, what: &str) {
    let best = w.iter().map(|v| (v - expected).abs() / expected).fold(f64::INFINITY, f64::min);
    assert!(best < 1e-10, "{what}: {expected} rad/s not among {w:?} (closest rel {best:.1e})");
}

/// Two rigid hubs joined by the coupling's springs, free–free, nothing else: at rest the four
/// planes decouple into two-mass oscillators, ω² = k (m₁ + m₂)/(m₁ m₂) in x and y with the
/// translational stiffnesses and ω² = k_r (Id₁ + Id₂)/(Id₁ Id₂) about x and y with the
/// rotational ones (1e-10), and the four rigid-body modes.
#[test]
fn two_hubs_on_a_coupling_spring_are_two_mass_oscillators() {
    let c = coupling(3.0, 2.0, 0.012, 0.006, 0.008, 0.0035);
    let rotor = Rotor { couplings: vec![c.clone()], ..Rotor::default() };
    assert_eq!(rotor.n_nodes(), 2);
    let w = frequencies(&rotor, 0.0);
    assert_eq!(w.len(), 4, "{w:?}");
    let two_mass = |k: f64, a: f64, b: f64| (k * (a + b) / (a * b)).sqrt();
    for (what, k, a, b) in [
        ("x", c.stiffness[0], c.mass_left, c.mass_right),
        ("y", c.stiffness[1], c.mass_left, c.mass_right),
        ("θx", c.rotational_stiffness[0], c.diametral_inertia_left, c.diametral_inertia_right),
        ("θy", c.rotational_stiffness[1], c.diametral_inertia_left, c.diametral_inertia_right),
    ] {
        assert_found(&w, two_mass(k, a, b), what);
    }
}

/// Spinning, equal hubs and equal rotational springs: the antisymmetric tilt splits into
/// forward and backward whirl, Id ω² ∓ Ip Ω ω − 2 k_r = 0, so
/// ω = (±Ip Ω + √(Ip² Ω² + 8 Id k_r)) / (2 Id); the symmetric tilt is the nutation of a free
/// body, ω = Ip Ω / Id; the translations are untouched, ω² = 2 k / m (1e-10). This fixes the
/// sign of the hubs' gyroscopic terms: forward whirl stiffens.
#[test]
fn spinning_hubs_whirl_as_the_closed_form() {
    let (m, ip, id, kr) = (2.5, 0.02, 0.012, 2e4);
    let mut c = coupling(m, m, ip, ip, id, id);
    c.rotational_stiffness = [kr, kr];
    let rotor = Rotor { couplings: vec![c.clone()], ..Rotor::default() };
    let speed = 800.0;
    let w = frequencies(&rotor, speed);
    let root = (ip * ip * speed * speed + 8.0 * id * kr).sqrt();
    assert_found(&w, (ip * speed + root) / (2.0 * id), "forward tilt");
    assert_found(&w, (-ip * speed + root) / (2.0 * id), "backward tilt");
    assert_found(&w, ip * speed / id, "nutation");
    assert_found(&w, (2.0 * c.stiffness[0] / m).sqrt(), "x");
    assert_found(&w, (2.0 * c.stiffness[1] / m).sqrt(), "y");
}

const STEEL: &str = "version = 1\n[[materials]]\nname = \"steel\"\nyoungs_modulus = \"211 GPa\"\nshear_modulus = \"81.2 GPa\"\ndensity = \"7810 kg/m^3\"\n";

/// In the model file a coupling is a `[[shaft]]` entry: it takes one place in the chain (its
/// two nodes), so the nodes after it shift by one; its hubs count in the mass, the polar
/// inertia and the centre of mass; Id defaults to Ip/2 and `stiffness` gives x and y.
#[test]
fn a_coupling_in_the_model_file_is_a_chain_entry() {
    let text = format!(
        "{STEEL}[[shaft]]\nlength = \"200 mm\"\nouter_diameter = \"50 mm\"\nelements = 2\n\
         [[shaft]]\ntype = \"coupling\"\nname = \"flex\"\nlength = \"80 mm\"\nmass_left = \"3 kg\"\nmass_right = \"2 kg\"\n\
         polar_inertia_left = \"0.012 kg*m^2\"\npolar_inertia_right = \"0.006 kg*m^2\"\ndiametral_inertia_left = \"0.008 kg*m^2\"\n\
         stiffness = \"3e7 N/m\"\nrotational_stiffness_x = \"4e4 N*m/rad\"\nrotational_stiffness_y = \"2 kN*m/rad\"\n\
         damping_x = \"200 N*s/m\"\ndamping_y = \"100 N*s/m\"\nrotational_damping = \"5 N*m*s/rad\"\n\
         [[shaft]]\nlength = \"100 mm\"\nouter_diameter = \"40 mm\"\n\
         [[disks]]\nz = \"380 mm\"\nmass = 5\npolar_inertia = 0.02\ndiametral_inertia = 0.012\n"
    );
    let m = parse_model(&text, "c").unwrap_or_else(|e| panic!("{e}"));
    let r = &m.rotor;
    assert_eq!((r.elements.len(), r.couplings.len(), r.n_nodes()), (3, 1, 5));
    assert_eq!(r.element_nodes(), vec![0, 1, 3]);
    assert_eq!(r.disks[0].node, 4);
    let c = &r.couplings[0];
    assert_eq!(c.name.as_deref(), Some("flex"));
    assert_eq!((c.node, c.diametral_inertia_left, c.diametral_inertia_right), (2, 0.008, 0.003));
    assert_eq!(
        (c.stiffness, c.rotational_stiffness, c.damping, c.rotational_damping),
        ([3e7; 2], [4e4, 2e3], [200.0, 100.0], [5.0; 2])
    );
    let z = r.node_positions();
    let expected = [0.0, 0.1, 0.2, 0.28, 0.38];
    assert!(z.iter().zip(expected).all(|(a, b)| (a - b).abs() < 1e-15), "{z:?}");
    assert!((r.length() - 0.38).abs() < 1e-15);
    let shaft: f64 = r.elements.iter().map(ShaftElement::mass).sum();
    assert!((r.total_mass() - (shaft + 5.0 + 5.0)).abs() < 1e-12);
    let ip: f64 = r.elements.iter().map(ShaftElement::polar_inertia).sum::<f64>() + 0.018 + 0.02;
    assert!((r.polar_inertia() - ip).abs() < 1e-15);
    let shaft_mz: f64 =
        r.element_nodes().iter().zip(&r.elements).map(|(n, e)| e.mass() * (z[*n] + e.centre_of_mass())).sum();
    let cm = (shaft_mz + 3.0 * 0.2 + 2.0 * 0.28 + 5.0 * 0.38) / r.total_mass();
    assert!((r.centre_of_mass() - cm).abs() < 1e-15, "{} vs {cm}", r.centre_of_mass());
    // the assembled matrices: the coupling's springs and hubs on nodes 2 and 3
    let mats = RotorMatrices::assemble(r).unwrap();
    let (k, mm, cc) = (&mats.stiffness, &mats.mass, &mats.damping);
    assert_eq!(k[(8, 12)], -3e7);
    assert_eq!(k[(10, 14)], -4e4);
    assert_eq!(k[(11, 15)], -2e3);
    assert_eq!(cc[(9, 13)], -100.0);
    assert_eq!(cc[(11, 15)], -5.0);
    assert!(
        mm[(12, 16)] != 0.0 && mm[(8, 12)] == 0.0,
        "node 3 is joined to node 4 by the shaft, to node 2 by the coupling only"
    );
    assert!((mats.gyroscopic[(10, 11)] - 0.012 - r.elements[1].matrices().gyroscopic[6][7]).abs() < 1e-15);
}

/// A coupling's errors are at its key path; a coupling is not a layer, nor is a layer after
/// a coupling; a coupling whose hubs are the only mass of a node leaves it massless, which
/// the analysis reports (no panic, no NaN).
#[test]
fn coupling_errors_name_their_keys() {
    let entry = "[[shaft]]\nlength = 0.1\nouter_diameter = 0.05\n[[shaft]]\ntype = \"coupling\"\nlength = 0.05\nmass_left = 1\nmass_right = 1\npolar_inertia_left = 0.004\npolar_inertia_right = 0.004\n";
    for (extra, path, expected) in [
        ("stiffness_x = \"-1 N/m\"\nstiffness_y = 0\n", "shaft[1].stiffness_x", "not negative"),
        ("stiffness_x = 1e7\n", "shaft[1].stiffness_y", "together with `stiffness_x`"),
        ("stiffness = 1e7\nstiffness_x = 1e7\n", "shaft[1].stiffness", "not both forms"),
        ("rotational_stiffness = \"1e5 N/m\"\n", "shaft[1].rotational_stiffness", "N*m/rad"),
        ("rotational_stiffness = \"1e15 N*m/rad\"\n", "shaft[1].rotational_stiffness", "outside what any machine has"),
        ("diametral_inertia_left = 0.001\n", "shaft[1].polar_inertia_left", "at most twice"),
        ("layer = true\n", "shaft[1].layer", "not a layer"),
        ("outer_diameter = 0.05\n", "shaft[1].outer_diameter", "unknown key"),
        ("[[shaft]]\nlayer = true\nlength = 0.05\nouter_diameter = 0.05\n", "shaft[2].layer", "is a coupling"),
    ] {
        let text = format!("{STEEL}{entry}{extra}");
        let e = parse_model(&text, "bad").unwrap_err();
        assert!(e.errors.iter().any(|x| x.path == path && x.to_string().contains(expected)), "{path}: {e}");
    }
    let e = parse_model(&format!("{STEEL}{entry}type = \"gear\"\n").replacen("type = \"coupling\"\n", "", 1), "t")
        .unwrap_err();
    assert!(e.errors.iter().any(|x| x.path == "shaft[1].type" && x.to_string().contains("coupling")), "{e}");
    // a coupling at the end whose right hub has no mass: node 2 is massless
    let end = entry
        .replace("mass_right = 1\n", "mass_right = 0\n")
        .replace("polar_inertia_right = 0.004", "polar_inertia_right = 0");
    let m = parse_model(&format!("{STEEL}{end}"), "m").unwrap_or_else(|e| panic!("{e}"));
    let mats = RotorMatrices::assemble(&m.rotor).unwrap();
    let settings = ModalSettings { num_modes: 4, reduction: Reduction::Full, ..ModalSettings::default() };
    let failed = match ModalAnalysis::new(&mats, settings) {
        Ok(a) => a.at_speed(0.0).is_err(),
        Err(_) => true,
    };
    assert!(failed, "a massless node must be an error");
    // couplings placed by hand at one node, or past the chain, are refused by the assembly
    let el = ShaftElement::cylinder(
        0.1,
        0.05,
        0.0,
        Material { name: "s".into(), youngs_modulus: 2e11, shear_modulus: 8e10, density: 7800.0 },
    );
    let c = coupling(1.0, 1.0, 0.004, 0.004, 0.002, 0.002);
    for nodes in [vec![1, 1], vec![0, 5]] {
        let couplings = nodes.iter().map(|&node| Coupling { node, ..c.clone() }).collect();
        let rotor = Rotor { elements: vec![el.clone(); 2], couplings, ..Rotor::default() };
        assert!(RotorMatrices::assemble(&rotor).is_err(), "{nodes:?}");
        assert_eq!(rotor.node_positions().len(), 5);
        assert!(rotor.centre_of_mass().is_finite());
    }
}
