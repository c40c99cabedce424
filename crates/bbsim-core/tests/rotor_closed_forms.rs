//! The rotor checks of docs/validation.md#closed-form-checks against closed forms.

use bbsim_core::analysis::{ModalAnalysis, ModalSettings, Reduction, Whirl};
use bbsim_core::linalg::symmetric_generalized_eigen;
use bbsim_core::model::rotor::{
    Disk, LinearSupport, Material, Rotor, RotorKind, RotorMatrices, ShaftElement, ShearCoefficient,
};
use faer::Mat;
use std::f64::consts::PI;

fn material(e: f64, nu: f64, rho: f64) -> Material {
    Material { name: "m".into(), youngs_modulus: e, shear_modulus: e / (2.0 * (1.0 + nu)), density: rho }
}

fn uniform_beam(n: usize, length: f64, d: f64, mat: Material, timoshenko: bool) -> Rotor {
    let el = ShaftElement {
        shear: timoshenko,
        rotary_inertia: timoshenko,
        shear_coefficient: ShearCoefficient::Cowper,
        ..ShaftElement::cylinder(length / n as f64, d, 0.0, mat)
    };
    Rotor { elements: vec![el; n], ..Rotor::default() }
}

/// Undamped frequencies (rad/s) with the listed DOF fixed, by the symmetric eigenproblem.
fn constrained_frequencies(m: &RotorMatrices, fixed: &[usize]) -> Vec<f64> {
    let free: Vec<usize> = (0..m.n_dof()).filter(|d| !fixed.contains(d)).collect();
    let k = m.stiffness_at(0.0);
    let ks = Mat::from_fn(free.len(), free.len(), |i, j| k[(free[i], free[j])]);
    let ms = Mat::from_fn(free.len(), free.len(), |i, j| m.mass[(free[i], free[j])]);
    let (w2, _) = symmetric_generalized_eigen(ks.as_ref(), ms.as_ref()).unwrap();
    w2.iter().map(|v| v.max(0.0).sqrt()).collect()
}

/// One value per x/y pair of a sorted list of frequencies (the two planes are identical, so
/// frequencies come in pairs); values below 1 rad/s count as rigid-body zeros, one per pair.
fn pairs(w: &[f64]) -> Vec<f64> {
    let zeros = w.iter().filter(|v| **v < 1.0).count();
    let mut out = vec![0.0; zeros / 2];
    let rest: Vec<f64> = w.iter().copied().filter(|v| *v >= 1.0).collect();
    for p in rest.chunks(2) {
        assert!(p.len() == 2 && (p[0] - p[1]).abs() <= 1e-7 * p[0], "x and y planes differ: {p:?}");
        out.push(p[0]);
    }
    out
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Euler–Bernoulli free–free beam: βL = 4.730041, 7.853205, 10.995608.
/// 80 cubic elements: the discretisation error ∝ (βh)⁴ of the third mode is 2.5e-7 (measured
/// 3.9e-6 with 40 elements), below the 1e-6 tolerance.
#[test]
fn euler_bernoulli_free_free_roots() {
    let (l, d, e, rho) = (1.0, 0.02, 200e9, 7800.0);
    let rotor = uniform_beam(80, l, d, material(e, 0.3, rho), false);
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let w = pairs(&constrained_frequencies(&m, &[]));
    // four rigid-body modes (x, y, θx, θy): two zero pairs
    assert!(w[0] == 0.0 && w[1] == 0.0, "rigid-body modes should be at zero: {:?}", &w[..2]);
    let a = PI * d * d / 4.0;
    let i = PI * d.powi(4) / 64.0;
    let c = (e * i / (rho * a * l.powi(4))).sqrt();
    for (k, bl) in [4.730041, 7.853205, 10.995608].iter().enumerate() {
        let expected = bl * bl * c;
        assert!(rel(w[k + 2], expected) < 1e-6, "mode {}: {} vs {}", k + 1, w[k + 2], expected);
    }
}

/// The same through the complex modal analysis: rigid-body modes are found and marked.
#[test]
fn free_free_rigid_body_modes_are_marked() {
    let rotor = uniform_beam(20, 1.0, 0.02, material(200e9, 0.3, 7800.0), true);
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let res = ModalAnalysis::new(&m, ModalSettings::default()).unwrap().at_speed(0.0).unwrap();
    let rigid = res.modes.iter().filter(|m| m.rigid_body).count();
    assert_eq!(rigid, 4, "free-free rotor has 4 rigid-body modes");
    assert!(res.modes[..4].iter().all(|m| m.rigid_body && m.natural_frequency == 0.0));
    assert!(res.modes[4].natural_frequency > 100.0);
}

/// Timoshenko pinned–pinned, steel Ø25 mm × 0.5 m (E 210 GPa, ρ 7850, ν 0.3, Cowper κ):
/// 202.499, 802.809, 1780.515 Hz. Pinned ends: x, y fixed at both end nodes, rotations free.
#[test]
fn timoshenko_pinned_pinned() {
    let rotor = uniform_beam(200, 0.5, 0.025, material(210e9, 0.3, 7850.0), true);
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let last = rotor.n_nodes() - 1;
    let fixed = [0, 1, 4 * last, 4 * last + 1];
    let f: Vec<f64> = pairs(&constrained_frequencies(&m, &fixed)).iter().map(|w| w / (2.0 * PI)).collect();
    println!("pinned-pinned: {:?}", &f[..3]);
    for (k, expected) in [202.499, 802.809, 1780.515].iter().enumerate() {
        // the expected values are given to 6 significant digits
        assert!(rel(f[k], *expected) < 5e-6, "mode {}: {} Hz vs {} Hz", k + 1, f[k], expected);
    }
}

/// FE frequencies converge with element count, from above (Rayleigh–Ritz), at the rate of the
/// element: h⁴ for Euler–Bernoulli cubic elements (error ratio 16 per doubling), h² for the
/// Timoshenko element, whose shape functions depend on Φ ∝ 1/h² and tend to linear
/// interpolation on fine meshes (ratio 4). Pinned–pinned Ø25 mm × 0.5 m shaft, first 3 modes.
#[test]
fn frequencies_converge_with_element_count() {
    let mat = material(210e9, 0.3, 7850.0);
    for (timoshenko, min_ratio) in [(false, 14.0), (true, 3.8)] {
        let freqs = |n: usize| {
            let rotor = uniform_beam(n, 0.5, 0.025, mat.clone(), timoshenko);
            let m = RotorMatrices::assemble(&rotor).unwrap();
            let last = rotor.n_nodes() - 1;
            pairs(&constrained_frequencies(&m, &[0, 1, 4 * last, 4 * last + 1]))
        };
        let reference = freqs(256);
        let errors: Vec<Vec<f64>> = [4, 8, 16, 32]
            .iter()
            .map(|&n| (0..3).map(|k| (freqs(n)[k] - reference[k]) / reference[k]).collect())
            .collect();
        for (i, e) in errors.iter().enumerate() {
            for k in 0..3 {
                assert!(
                    e[k] > 0.0,
                    "timoshenko={timoshenko}, step {i}, mode {k}: must converge from above, error {}",
                    e[k]
                );
                // ratios only where the error is well above the round-off floor (~5e-8)
                if i > 0 && e[k] > 1e-6 {
                    let ratio = errors[i - 1][k] / e[k];
                    assert!(
                        ratio > min_ratio,
                        "timoshenko={timoshenko}, mode {k}: error ratio {ratio} on doubling from {} elements",
                        4 << (i - 1)
                    );
                }
            }
        }
    }
}

/// Static sag of a simply supported shaft under its own weight:
/// δ = 5 q L⁴ / (384 E I) + q L² / (8 κ G A), q = ρ A g.
#[test]
fn static_sag_under_gravity() {
    let (l, d, e, nu, rho, g) = (0.8, 0.03, 211e9, 0.3, 7810.0, 9.81);
    let mat = material(e, nu, rho);
    let rotor = uniform_beam(16, l, d, mat.clone(), true);
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let last = rotor.n_nodes() - 1;
    let fixed = [0, 1, 4 * last, 4 * last + 1];
    let free: Vec<usize> = (0..m.n_dof()).filter(|d| !fixed.contains(d)).collect();
    let f = m.gravity_load([0.0, -g, 0.0]);
    let k = m.stiffness_at(0.0);
    let ks = Mat::from_fn(free.len(), free.len(), |i, j| k[(free[i], free[j])]);
    let mut rhs = Mat::from_fn(free.len(), 1, |i, _| f[free[i]]);
    {
        use faer::linalg::solvers::Solve;
        ks.partial_piv_lu().solve_in_place(rhs.as_mut());
    }
    let mid = free.iter().position(|&dof| dof == 4 * (rotor.n_nodes() / 2) + 1).unwrap();
    let a = PI * d * d / 4.0;
    let i = PI * d.powi(4) / 64.0;
    let q = rho * a * g;
    let kappa = ShearCoefficient::Cowper.value(nu, 0.0);
    let expected = 5.0 * q * l.powi(4) / (384.0 * e * i) + q * l * l / (8.0 * kappa * mat.shear_modulus * a);
    // Timoshenko elements with consistent loads are nodally exact for a uniform load
    assert!(rel(-rhs[(mid, 0)], expected) < 1e-9, "sag {} vs {}", -rhs[(mid, 0)], expected);
}

/// A rigid rotor (disk on a massless shaft) on two isotropic springs k at ±a:
/// translation ω = √(2k/m); conical Id ω² ∓ Ip Ω ω − 2 k a² = 0, forward (−) the higher.
fn rigid_rotor(kind: RotorKind) -> (Rotor, f64, f64, f64, f64, f64) {
    let (a, k) = (0.2, 2e6);
    let mat = Material { name: "light".into(), youngs_modulus: 1e15, shear_modulus: 4e14, density: 1e-6 };
    let el = ShaftElement::cylinder(a, 0.05, 0.0, mat);
    let disk = Disk { name: None, node: 1, mass: 10.0, polar_inertia: 0.2, diametral_inertia: 0.12 };
    let supports = vec![
        LinearSupport::constant("left", 0, [k, 0.0, 0.0, k], [0.0; 4]),
        LinearSupport::constant("right", 2, [k, 0.0, 0.0, k], [0.0; 4]),
    ];
    let rotor = Rotor { kind, elements: vec![el.clone(), el], disks: vec![disk], supports, ..Rotor::default() };
    (rotor, a, k, 10.0, 0.2, 0.12)
}

#[test]
fn rigid_rotor_gyroscopic_split() {
    let (rotor, a, k, m, ip, id) = rigid_rotor(RotorKind::Rigid);
    let mats = RotorMatrices::assemble(&rotor).unwrap();
    assert_eq!(mats.n_dof(), 4);
    let analysis = ModalAnalysis::new(&mats, ModalSettings::default()).unwrap();
    for speed in [0.0, 300.0, 1000.0, -700.0] {
        let res = analysis.at_speed(speed).unwrap();
        assert_eq!(res.modes.len(), 4);
        let trans = (2.0 * k / m).sqrt();
        let om = speed.abs();
        let disc = (ip * om).powi(2) + 8.0 * id * k * a * a;
        let fwd = (ip * om + disc.sqrt()) / (2.0 * id);
        let bwd = (-ip * om + disc.sqrt()) / (2.0 * id);
        let (mut n_fwd, mut n_bwd, mut n_trans) = (0, 0, 0);
        for mode in &res.modes {
            let w = mode.damped_frequency;
            if rel(w, trans) < 1e-8 {
                n_trans += 1;
            } else if speed == 0.0 && rel(w, fwd) < 1e-8 && mode.whirl == Whirl::None {
                // at rest both conical modes are at √(2ka²/Id)
                n_fwd += 1;
                n_bwd += 1;
            } else if rel(w, fwd) < 1e-8 && mode.whirl == Whirl::Forward {
                n_fwd += 2;
            } else if rel(w, bwd) < 1e-8 && mode.whirl == Whirl::Backward {
                n_bwd += 2;
            } else {
                panic!(
                    "speed {speed}: unexpected mode {w} ({:?}); expected {trans}, {fwd} (fw), {bwd} (bw)",
                    mode.whirl
                );
            }
        }
        assert_eq!(n_trans, 2, "speed {speed}: two translation modes");
        assert!(n_fwd == 2 && n_bwd == 2, "speed {speed}: conical forward {fwd} and backward {bwd}");
    }
}

/// A flexible model of a very stiff steel shaft (E ×5000) gives the frequencies of the rigid
/// model of the same rotor: the difference scales with k_support/k_shaft ≈ 1e-5.
#[test]
fn stiff_flexible_rotor_matches_rigid() {
    let build = |kind: RotorKind| {
        let mat = Material {
            name: "stiff".into(),
            youngs_modulus: 211e9 * 5000.0,
            shear_modulus: 81.2e9 * 5000.0,
            density: 7810.0,
        };
        let el = ShaftElement::cylinder(0.1, 0.05, 0.0, mat);
        let disk = Disk { name: None, node: 2, mass: 10.0, polar_inertia: 0.2, diametral_inertia: 0.12 };
        let k = 2e6;
        let supports = vec![
            LinearSupport::constant("left", 0, [k, 0.0, 0.0, k], [0.0; 4]),
            LinearSupport::constant("right", 4, [k, 0.0, 0.0, k], [0.0; 4]),
        ];
        Rotor { kind, elements: vec![el; 4], disks: vec![disk], supports, ..Rotor::default() }
    };
    let settings = ModalSettings { num_modes: 4, ..ModalSettings::default() };
    let f = ModalAnalysis::new(&RotorMatrices::assemble(&build(RotorKind::Flexible)).unwrap(), settings.clone())
        .unwrap()
        .at_speed(500.0)
        .unwrap();
    let r = ModalAnalysis::new(&RotorMatrices::assemble(&build(RotorKind::Rigid)).unwrap(), settings)
        .unwrap()
        .at_speed(500.0)
        .unwrap();
    assert_eq!(r.modes.len(), 4);
    for (i, (a, b)) in f.modes.iter().zip(&r.modes).enumerate() {
        assert!(
            rel(a.natural_frequency, b.natural_frequency) < 1e-4,
            "{} vs {}",
            a.natural_frequency,
            b.natural_frequency
        );
        // the translation pair is degenerate (any orbit shape); compare whirl of isolated modes
        let isolated =
            r.modes.iter().enumerate().all(|(j, o)| j == i || rel(o.natural_frequency, b.natural_frequency) > 1e-6);
        if isolated {
            assert_eq!(a.whirl, b.whirl, "mode {i}");
        }
    }
}

/// The Ritz reduction used for large rotors reproduces the full eigenproblem's low modes.
#[test]
fn modal_reduction_matches_full_problem() {
    let mat = Material::steel();
    let mut rotor = uniform_beam(60, 1.2, 0.05, mat.clone(), true);
    rotor.disks.push(Disk::from_geometry(20, 7810.0, 0.3, 0.05, 0.05));
    rotor.disks.push(Disk::from_geometry(45, 7810.0, 0.25, 0.05, 0.04));
    rotor.supports.push(LinearSupport::constant("a", 5, [1e7, 2e5, -2e5, 8e6], [500.0, 0.0, 0.0, 500.0]));
    rotor.supports.push(LinearSupport::constant("b", 55, [1e7, 0.0, 0.0, 1.2e7], [300.0, 0.0, 0.0, 300.0]));
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let full =
        ModalAnalysis::new(&m, ModalSettings { reduction: Reduction::Full, ..ModalSettings::default() }).unwrap();
    let red =
        ModalAnalysis::new(&m, ModalSettings { reduction: Reduction::Modal { modes: 60 }, ..ModalSettings::default() })
            .unwrap();
    assert_eq!(red.n_coordinates(), 60);
    for speed in [0.0, 800.0] {
        let a = full.at_speed(speed).unwrap();
        let b = red.at_speed(speed).unwrap();
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!(
                rel(y.natural_frequency, x.natural_frequency) < 1e-6,
                "speed {speed}: {} vs {}",
                y.natural_frequency,
                x.natural_frequency
            );
            let (zx, zy) = (x.damping_ratio.unwrap(), y.damping_ratio.unwrap());
            // damping ratios are reported to 1e-6 absolute
            assert!((zx - zy).abs() < 1e-6, "speed {speed}: ζ {zy} vs {zx}");
            assert_eq!(x.whirl, y.whirl);
        }
    }
}

/// Shaft damping at rest on a free–free shaft: modal ζ gives exactly ζ on every flexible mode;
/// Rayleigh C = αM + βK gives ζᵢ = α/(2ωᵢ) + βωᵢ/2 (C is diagonal in the undamped modes).
#[test]
fn shaft_damping_gives_the_closed_form_damping_ratios() {
    use bbsim_core::model::rotor::ShaftDamping;
    let base = uniform_beam(30, 1.0, 0.03, material(211e9, 0.3, 7810.0), true);
    let settings = ModalSettings { num_modes: 10, reduction: Reduction::Full, ..ModalSettings::default() };
    let modal = Rotor { damping: ShaftDamping::Modal { zeta: vec![0.02, 0.03] }, ..base.clone() };
    let res =
        ModalAnalysis::new(&RotorMatrices::assemble(&modal).unwrap(), settings.clone()).unwrap().at_speed(0.0).unwrap();
    let flex: Vec<_> = res.modes.iter().filter(|m| !m.rigid_body).collect();
    assert_eq!(flex.len(), 6);
    for (i, m) in flex.iter().enumerate() {
        let expected = if i < 2 { 0.02 } else { 0.03 }; // first pair 0.02, then the last value
        assert!((m.damping_ratio.unwrap() - expected).abs() < 1e-9, "mode {i}: ζ {:?}", m.damping_ratio);
    }
    let (alpha, beta) = (2.0, 2e-5);
    let rayleigh = Rotor { damping: ShaftDamping::Rayleigh { alpha, beta }, ..base };
    let res =
        ModalAnalysis::new(&RotorMatrices::assemble(&rayleigh).unwrap(), settings).unwrap().at_speed(0.0).unwrap();
    for m in res.modes.iter().filter(|m| !m.rigid_body && !m.overdamped) {
        let w = m.natural_frequency;
        let expected = alpha / (2.0 * w) + beta * w / 2.0;
        // ζ to 1e-8 absolute: round-off of Re λ in the eigen-solve (1.1e-11 seen at ζ ≈ 0.01)
        assert!((m.damping_ratio.unwrap() - expected).abs() < 1e-8, "ω {w}: ζ {:?} vs {expected}", m.damping_ratio);
    }
}

/// Pedestals: a rigid rotor (mass m, disk at mid-span) on two supports k₁ to pedestals of mass
/// m_p, each on k₂ to ground. The translation modes solve det(K − ω²M) = 0 with
/// M = diag(m, 2m_p), K = [[2k₁, −2k₁], [−2k₁, 2k₁ + 2k₂]].
#[test]
fn pedestal_translation_modes() {
    use bbsim_core::model::rotor::{Attachment, Pedestal};
    let (k1, k2, mp) = (3e6, 1e7, 4.0);
    let (mut rotor, ..) = rigid_rotor(RotorKind::Rigid);
    let m = rotor.total_mass();
    rotor.pedestals = vec![
        Pedestal { name: "left".into(), mass_x: mp, mass_y: mp },
        Pedestal { name: "right".into(), mass_x: mp, mass_y: mp },
    ];
    rotor.supports = vec![
        LinearSupport::constant("b1", 0, [k1, 0.0, 0.0, k1], [0.0; 4]).between(Attachment::Node(0), Some(0)),
        LinearSupport::constant("b2", 0, [k1, 0.0, 0.0, k1], [0.0; 4]).between(Attachment::Node(2), Some(1)),
        LinearSupport::constant("g1", 0, [k2, 0.0, 0.0, k2], [0.0; 4]).between(Attachment::Pedestal(0), None),
        LinearSupport::constant("g2", 0, [k2, 0.0, 0.0, k2], [0.0; 4]).between(Attachment::Pedestal(1), None),
    ];
    // det = (2k₁ − mω²)(2k₁ + 2k₂ − 2m_pω²) − 4k₁² = 0, a quadratic in ω²
    let (a, b, c) = (2.0 * m * mp, -(2.0 * k1 * 2.0 * mp + m * (2.0 * k1 + 2.0 * k2)), 4.0 * k1 * k2);
    let disc = (b * b - 4.0 * a * c).sqrt();
    let expected = [((-b - disc) / (2.0 * a)).sqrt(), ((-b + disc) / (2.0 * a)).sqrt()];
    // (the flexible pedestal path is checked against ROSS by the linked_support fixture)
    let mats = RotorMatrices::assemble(&rotor).unwrap();
    assert_eq!(mats.n_dof(), 4 + 2 * 2);
    let res = ModalAnalysis::new(&mats, ModalSettings::default()).unwrap().at_speed(0.0).unwrap();
    for w in expected {
        let n = res.modes.iter().filter(|md| rel(md.natural_frequency, w) < 1e-9).count();
        assert_eq!(
            n,
            2,
            "translation pair at {w} rad/s not found in {:?}",
            res.modes.iter().map(|m| m.natural_frequency).collect::<Vec<_>>()
        );
    }
}

/// A pinned–pinned Euler–Bernoulli beam under an axial force P (tension positive):
/// ω_n² = (nπ/L)⁴ EI/(ρA) + (nπ/L)² P/(ρA) (Timoshenko & Young, the string–beam), exact for the
/// sine modes. 40 elements with the consistent geometric stiffness: the discretisation error
/// of the third mode is below 1e-6 (as the unloaded beam's, euler_bernoulli_free_free_roots),
/// checked to 1e-5. At 3/4 of the buckling load π²EI/L² the first frequency halves.
#[test]
fn axial_force_string_beam() {
    let (l, d, e, rho, n) = (1.2, 0.03, 200e9, 7800.0, 40);
    let (a, i) = (PI * d * d / 4.0, PI * d.powi(4) / 64.0);
    let p_cr = PI * PI * e * i / (l * l);
    let freqs = |p: f64| {
        let mut rotor = uniform_beam(n, l, d, material(e, 0.3, rho), false);
        for el in &mut rotor.elements {
            el.axial_force = p;
        }
        let m = RotorMatrices::assemble(&rotor).unwrap();
        pairs(&constrained_frequencies(&m, &[0, 1, 4 * n, 4 * n + 1]))
    };
    for p in [0.0, 5e4, -0.5 * p_cr, -0.75 * p_cr] {
        let w = freqs(p);
        for (k, got) in w.iter().take(3).enumerate() {
            let b = (k + 1) as f64 * PI / l;
            let want = (b.powi(4) * e * i / (rho * a) + b * b * p / (rho * a)).sqrt();
            assert!(rel(*got, want) < 1e-5, "P = {p} N, mode {}: {got} vs {want}", k + 1);
        }
    }
    let (w0, w75) = (freqs(0.0)[0], freqs(-0.75 * p_cr)[0]);
    assert!(rel(w75, 0.5 * w0) < 1e-5, "{w75} vs {}", 0.5 * w0);
}

/// A support's added mass m_a adds to the mass it moves with: a rigid rotor of mass M on two
/// equal supports (k, m_a) at equal distances from its centre of mass bounces at
/// ω² = 2k / (M + 2 m_a), to round-off (1e-12).
#[test]
fn support_added_mass_bounce() {
    use bbsim_core::model::rotor::{Extrapolation, Interpolation, SupportTables};
    let el = ShaftElement::cylinder(0.4, 0.05, 0.0, material(200e9, 0.3, 7800.0));
    let (k, ma) = (2e6, 1.5);
    let support = |name: &str, node: usize| {
        let c = |v: f64| vec![vec![v]];
        let tables = SupportTables {
            k: [c(k), c(0.0), c(0.0), c(k)],
            c: [c(0.0), c(0.0), c(0.0), c(0.0)],
            m: [c(ma), c(0.0), c(0.0), c(ma)],
        };
        LinearSupport::grid(name, node, vec![0.0], Vec::new(), tables, Interpolation::Linear, Extrapolation::Hold)
    };
    let rotor = Rotor {
        kind: RotorKind::Rigid,
        elements: vec![el.clone()],
        supports: vec![support("a", 0), support("b", 1)],
        ..Rotor::default()
    };
    let m = RotorMatrices::assemble(&rotor).unwrap();
    let (w2, _) = symmetric_generalized_eigen(m.stiffness_at(0.0).as_ref(), m.mass_at(0.0).as_ref()).unwrap();
    let want = 2.0 * k / (el.mass() + 2.0 * ma);
    assert!(w2.iter().any(|w| rel(*w, want) < 1e-12), "{w2:?} vs {want}");
    // and the bare mass is unchanged
    assert!(rel(m.mass[(0, 0)], el.mass()) < 1e-12);
}
