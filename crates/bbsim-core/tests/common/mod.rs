//! Shared by the integration tests: a small rigid rotor model.
#![allow(dead_code)] // each test file uses a part

/// A rigid point rotor: a 100 mm × Ø30 mm steel shaft (nodes 0, 1, 2) with a 5 kg disk at the
/// middle node, symmetric about it; stations `bb1` and `middle` at node 1, `left` at 0, `right`
/// at 2. `extra` adds the components and the event.
pub fn point_rotor(extra: &str) -> String {
    format!(
        r#"version = 1
[rotor]
kind = "rigid"
[[materials]]
name = "steel"
youngs_modulus = "211 GPa"
poisson_ratio = 0.3
density = "7810 kg/m^3"
[[shaft]]
length = "100 mm"
outer_diameter = "30 mm"
elements = 2
[[disks]]
node = 1
mass = "5 kg"
polar_inertia = "0.01 kg*m^2"
diametral_inertia = "0.006 kg*m^2"
[[stations]]
name = "bb1"
node = 1
[[stations]]
name = "left"
node = 0
[[stations]]
name = "middle"
node = 1
[[stations]]
name = "right"
node = 2
{extra}"#
    )
}

/// Index of channel `name`.
pub fn column(ch: &[String], name: &str) -> usize {
    ch.iter().position(|c| c == name).unwrap_or_else(|| panic!("no channel {name}; have {ch:?}"))
}

/// Complex amplitude of the component at `harmonic`·ω of channel `c` over the whole periods of
/// 2π/ω from t = `from` on (column 0 is the time): (2/N)·Σ v·e^{−i·k·ω·t}.
pub fn component(rows: &[Vec<f64>], c: usize, from: f64, omega: f64, harmonic: f64) -> (f64, f64) {
    let period = std::f64::consts::TAU / omega;
    let t_max = rows.last().map_or(0.0, |r| r[0]);
    let to = from + ((t_max - from) / period + 1e-9).floor() * period;
    let sel: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] >= from - 1e-9 && r[0] < to - 1e-9).collect();
    let n = sel.len() as f64;
    sel.iter().fold((0.0, 0.0), |(re, im), r| {
        let w = harmonic * omega * r[0];
        (re + 2.0 * r[c] * w.cos() / n, im - 2.0 * r[c] * w.sin() / n)
    })
}

/// Two linear AMBs (k N/m, c N·s/m per axis) at the ends (`left`, `right`) and a wide backup
/// bearing `bb1` (10 mm clearance, never touched) at the middle: the rotor's translation is
/// then M·ẍ = −2k·x − 2c·ẋ + forces at the middle.
pub fn linear_amb_pair(k: f64, c: f64) -> String {
    format!(
        r#"[[ambs]]
name = "amb1"
station = "left"
model = "linear"
stiffness = {k}
damping = {c}
[[ambs]]
name = "amb2"
station = "right"
model = "linear"
stiffness = {k}
damping = {c}
[[backup_bearings]]
name = "bb1"
station = "middle"
clearance = "10 mm"
"#
    )
}
pub mod levitated_rig;
pub mod noise;
