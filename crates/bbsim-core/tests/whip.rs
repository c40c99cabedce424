//! Dry-friction backward whirl and whip of a point rotor in a locked-race bearing (a bush),
//! against the closed forms of Black (1968) and Crandall (1990, "From whirl to whip in
//! rotordynamics").
//!
//! The model: point mass m (the rigid `point_rotor` with its bearing at the centre of mass),
//! no gravity, no shaft spring, a penalty contact N = K·δ + C·δ̇ at clearance c, Coulomb μ,
//! journal radius R, spin Ω held constant (polar inertia 50 kg·m², windage off), the race
//! locked so that the slip is v_s = r·ω + R·Ω. A steady circular orbit r·e^{iωt} in contact
//! needs no tangential force (C acts only along the normal and δ̇ = 0), so it is a rolling
//! orbit, v_s = 0: ω = −R·Ω/r (backward). With the radial balance m·r·ω² = K·(r − c):
//!
//!   Λ = R·Ω/(c·ω_n), ω_n = √(K/m),  ρ = r/c = (1 + √(1 + 4Λ²))/2,
//!   ω = −ω_n·Λ/ρ,  N = K·c·(ρ − 1) = m·R²·Ω²/r.
//!
//! - Whirl band, Λ ≪ 1: ω ≈ −(R/c)·Ω·(1 − Λ²), Black's whirl-speed ratio R/c.
//! - Whip band, Λ ≫ 1: |ω| = ω_n·√(1 − 1/ρ) → ω_n, the contact frequency √(K/m); at Λ = 1,
//!   ρ is the golden ratio and |ω| = 0.618·ω_n.
//!
//! The whirl starts from an initial offset into the contact: the release throws the rotor off
//! the wall with a friction kick against the spin, and in slip the backward whirl accelerates
//! (ω̇ ≈ −μ·ω²) until it rolls. In the deep whip band (Λ ≫ 1) the rolling orbit needs a
//! penetration ρ − 1 beyond the clearance (Λ > √2 gives ρ > 2): deep, but bounded and steady,
//! so bbsim runs it and warns of the depth (`deep-penetration`); the last test checks it
//! against the closed form.

use bbsim_core::io::parse_model;
use bbsim_core::simulation::Simulation;

mod common;
use common::{column, point_rotor};

const C: f64 = 1e-3; // clearance, m
const K: f64 = 1e7; // contact stiffness, N/m
const R: f64 = 10e-3; // journal radius, m
const MU: f64 = 0.2;

/// The rotor of the tests: `point_rotor` plus a massless flywheel at the bearing node, so that
/// the spin stays constant (the friction's angular impulse in the start-up slip is < 1 N·m·s,
/// i.e. ΔΩ < 0.02 rad/s).
fn model_text(spin: f64, damping: f64, end: f64, sample_rate: f64) -> String {
    model_text_mu(spin, damping, end, sample_rate, MU)
}

fn model_text_mu(spin: f64, damping: f64, end: f64, sample_rate: f64, mu: f64) -> String {
    point_rotor(&format!(
        r#"[[disks]]
node = 1
mass = "1 g"
polar_inertia = "50 kg*m^2"
diametral_inertia = "30 kg*m^2"
[environment]
gravity = [0, 0, 0]
[[backup_bearings]]
name = "bb1"
clearance = {C}
stiffness = {K}
damping = {damping}
friction = {mu}
journal_radius = {R}
race_drag = "locked"
[drag]
windage = "none"
[event]
drop_speed = {spin}
end_time = {end}
initial_position = [{x0}, 0]
[solver]
sample_rate = {sample_rate}
"#,
        x0 = 1.3 * C,
    ))
}

/// The steady rolling whirl of the closed form: (ω, r, N) for the rotor mass `m` and spin Ω.
fn closed_form(m: f64, spin: f64) -> (f64, f64, f64) {
    let wn = (K / m).sqrt();
    let lambda = R * spin / (C * wn);
    let rho = (1.0 + (1.0 + 4.0 * lambda * lambda).sqrt()) / 2.0;
    (-wn * lambda / rho, rho * C, K * C * (rho - 1.0))
}

/// Mean whirl speed (net orbit angle over time, rad/s, positive with the spin), radius and
/// normal force over the samples from `from` s on.
struct Orbit {
    mass: f64,
    whirl: f64,
    radius: f64,
    force: f64,
    spin_change: f64,
}

fn simulate(spin: f64, damping: f64, end: f64, from: f64) -> Orbit {
    let model = parse_model(&model_text(spin, damping, end, 10_000.0), "whip").unwrap();
    let mass = model.rotor.total_mass();
    let mut sim = Simulation::new(&model).unwrap();
    let ch = sim.channels();
    let (xc, yc, nc, wc) = (
        column(&ch, "bb1_x_m"),
        column(&ch, "bb1_y_m"),
        column(&ch, "bb1_normal_force_n"),
        column(&ch, "rotor_speed_rpm"),
    );
    let mut rows: Vec<[f64; 5]> = Vec::new();
    sim.run(|v| rows.push([v[0], v[xc], v[yc], v[nc], v[wc]]), |_, _| {}).unwrap();
    let sel: Vec<&[f64; 5]> = rows.iter().filter(|r| r[0] >= from).collect();
    let mut turned = 0.0;
    for w in sel.windows(2) {
        let d = w[1][2].atan2(w[1][1]) - w[0][2].atan2(w[0][1]);
        turned += d.sin().atan2(d.cos());
    }
    let n = sel.len() as f64;
    let duration = sel[sel.len() - 1][0] - sel[0][0];
    Orbit {
        mass,
        // counter-clockwise spin (the point rotor's default): positive angle = forward
        whirl: turned / duration,
        radius: sel.iter().map(|r| r[1].hypot(r[2])).sum::<f64>() / n,
        force: sel.iter().map(|r| r[3]).sum::<f64>() / n,
        spin_change: (rows[rows.len() - 1][4] - rows[0][4]).abs() / rows[0][4],
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn mass() -> f64 {
    parse_model(&model_text(0.0, 0.0, 1.0, 10_000.0), "whip").unwrap().rotor.total_mass()
}

/// The spin that gives the whirl number Λ.
fn spin_for(lambda: f64) -> f64 {
    lambda * C * (K / mass()).sqrt() / R
}

/// Whirl band (Λ = 0.1): the rotor rolls round the bush backward at ω = −R·Ω/r, Black's ratio
/// R/c to within the Λ² term. Expected −132.69 rad/s (R·Ω/c = 134.2), r = 1.00987·c,
/// N = 98.7 N. Tolerances: the steady orbit is an exact solution of bbsim's equations (rolling,
/// no tangential force, so neither the slip regularisation nor C enters); what is left is the
/// start-up transient, gone by 0.5 s (radial ζ = 0.013 and the slip phase), and the
/// integration error (rtol 5e-6). Measured agreement is 1e-5; 0.1 % is asserted.
#[test]
fn whirl_band_rolls_at_blacks_ratio() {
    let spin = spin_for(0.1);
    let o = simulate(spin, 200.0, 1.5, 0.7);
    let (w, r, n) = closed_form(o.mass, spin);
    println!(
        "whirl band: Ω {spin:.3} ω {:.4} (closed form {w:.4}) r/c {:.6} ({:.6}) N {:.3} ({n:.3}) ΔΩ/Ω {:.1e}",
        o.whirl,
        o.radius / C,
        r / C,
        o.force,
        o.spin_change
    );
    assert!(o.spin_change < 1e-4, "spin changed by {}", o.spin_change);
    assert!(rel(o.whirl, w) < 1e-3, "whirl {} rad/s, closed form {w}", o.whirl);
    assert!(rel(o.radius, r) < 1e-4, "radius {} m, closed form {r}", o.radius);
    assert!(rel(o.force, n) < 1e-3, "normal force {} N, closed form {n}", o.force);
    // rolling: the whirl speed is −R·Ω/r
    assert!(rel(o.whirl * o.radius, -R * spin) < 1e-3, "slip: r·ω = {}, −R·Ω = {}", o.whirl * o.radius, -R * spin);
    // Black's whirl ratio R/c, to within the Λ² = 1 % term
    let black = -R * spin / C;
    assert!(rel(o.whirl, black * (1.0 - 0.01)) < 1e-3, "whirl {} against Black's R/c·Ω·(1 − Λ²)", o.whirl);
}

/// Onset of the whip band (Λ = 1 and Λ = 1.3): the whirl frequency leaves Black's ratio and
/// tends to the contact frequency, |ω| = ω_n·Λ/ρ = 0.618·ω_n (golden ratio) and 0.687·ω_n,
/// while R·Ω/c is 1.62 and 1.89 times the whirl. The same exact steady solution as the whirl
/// band; the radial ringing of the start is damped with C = 2000 N·s/m (ζ = 0.13, radial
/// only, so the steady orbit is unchanged). Asserted to 0.1 %.
#[test]
fn whip_band_whirl_tends_to_the_contact_frequency() {
    let m = mass();
    let wn = (K / m).sqrt();
    for lambda in [1.0, 1.3] {
        let spin = spin_for(lambda);
        let o = simulate(spin, 2000.0, 0.3, 0.15);
        let (w, r, n) = closed_form(o.mass, spin);
        let rho = r / C;
        println!(
            "Λ {lambda}: ω {:.3} ({w:.3}) = {:.4}·ω_n, r/c {:.5} ({rho:.5}), N {:.1} ({n:.1}), ΔΩ/Ω {:.1e}",
            o.whirl,
            o.whirl.abs() / wn,
            o.radius / C,
            o.force,
            o.spin_change
        );
        assert!(o.spin_change < 1e-4, "spin changed by {}", o.spin_change);
        assert!(rel(o.whirl, w) < 1e-3, "Λ = {lambda}: whirl {} rad/s, closed form {w}", o.whirl);
        assert!(rel(o.radius, r) < 1e-3, "Λ = {lambda}: radius {} m, closed form {r}", o.radius);
        assert!(rel(o.force, n) < 2e-3, "Λ = {lambda}: normal force {} N, closed form {n}", o.force);
        // the whip identity: ω² = K·δ/(m·r), i.e. |ω|/ω_n = √(1 − 1/ρ) < 1
        assert!(rel(o.whirl.abs() / wn, (1.0 - C / o.radius).sqrt()) < 2e-3);
        assert!(o.whirl.abs() < wn && o.whirl.abs() > 0.6 * wn);
    }
}

/// Deep in the whip band (Λ = 3) the rolling orbit needs a penetration of ρ − 1 = 2.54·c
/// (ρ = 3.54): deep, but bounded and steady (the closed form), so the run goes to its end
/// and warns of the depth instead of stopping. It rolls at |ω| = ω_n·Λ/ρ = 0.847·ω_n and the
/// whip identity |ω|/ω_n = √(1 − 1/ρ) holds. The start (the release and the slip phase, with
/// ω̇ ≈ −μ·ω²) is over by 0.15 s with C = 2000 N·s/m; asserted to 0.2 %, as at Λ = 1.3.
#[test]
fn deep_whip_band_rolls_deep_and_steady_with_a_warning() {
    let m = mass();
    let wn = (K / m).sqrt();
    let spin = spin_for(3.0);
    let o = simulate(spin, 2000.0, 0.3, 0.15);
    let (w, r, n) = closed_form(o.mass, spin);
    println!(
        "Λ 3: ω {:.3} ({w:.3}) = {:.4}·ω_n, r/c {:.5} ({:.5}), N {:.1} ({n:.1})",
        o.whirl,
        o.whirl.abs() / wn,
        o.radius / C,
        r / C,
        o.force
    );
    assert!(r - C > C, "the closed form's penetration {} m is beyond the clearance", r - C);
    assert!(rel(o.whirl, w) < 2e-3, "whirl {} rad/s, closed form {w}", o.whirl);
    assert!(rel(o.radius, r) < 2e-3, "radius {} m, closed form {r}", o.radius);
    assert!(rel(o.force, n) < 2e-3, "normal force {} N, closed form {n}", o.force);
    assert!(rel(o.whirl.abs() / wn, (1.0 - C / o.radius).sqrt()) < 2e-3);
    // the run ends normally, with the depth as a warning at the key to change
    let model = parse_model(&model_text(spin, 2000.0, 0.05, 10_000.0), "whip").unwrap();
    let summary = Simulation::new(&model).unwrap().run(|_| {}, |_, _| {}).unwrap();
    let deep: Vec<_> = summary.warnings.iter().filter(|w| w.code == "deep-penetration").collect();
    assert_eq!(deep.len(), 1, "{:?}", summary.warnings);
    assert_eq!(deep[0].key.as_deref(), Some("backup_bearings[0].stiffness"));
}

/// Issue 25, part 5: a whip whose rolling orbit lies deeper than the journal radius (Λ = 15:
/// ρ − 1 = 14.5 clearances, 14.5 mm into a 10 mm journal) passes through the bearing while it
/// grows, and the run says so by the orbit's diagnosis, `SimError::Whirl` (a growing backward
/// whirl or whip at the contact frequency), not as a contact too soft for the loads.
#[test]
fn a_whip_deeper_than_the_journal_is_named_by_its_diagnosis() {
    let lambda = 15.0;
    let (_, r, _) = closed_form(mass(), spin_for(lambda));
    assert!(r - C > R, "the steady orbit's depth {} m lies beyond the journal radius", r - C);
    let model = parse_model(&model_text(spin_for(lambda), 0.0, 0.5, 10_000.0), "whip").unwrap();
    let err = Simulation::new(&model).unwrap().run(|_| {}, |_, _| {}).expect_err("the whip passes through");
    match &err {
        bbsim_core::simulation::SimError::Whirl { bearing, penetration_um, diagnosis, .. } => {
            assert_eq!(bearing, "bb1");
            assert!(*penetration_um > R * 1e6, "{penetration_um} µm");
            assert!(diagnosis.growth_rate_per_s > 0.0, "{diagnosis:?}");
        }
        other => panic!("expected the whirl's diagnosis, got: {other}"),
    }
    assert!(err.to_string().contains("more than the journal radius) by"), "{err}");
}
