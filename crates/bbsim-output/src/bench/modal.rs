//! `bbsim bench`: the core computations on a benchmark rotor (a steel shaft 1.2 m, Ø50 mm in
//! `elements` elements, two disks, two bearings): assembly, the modal reduction basis, modes at
//! one speed (reduced and full), a Campbell diagram.

use std::time::Instant;

use anyhow::{bail, Result};
use bbsim_core::analysis::{Campbell, ModalAnalysis, ModalSettings, Reduction};
use bbsim_core::model::rotor::{Disk, LinearSupport, Material, Rotor, RotorMatrices, ShaftElement};
use bbsim_core::units::RPM;

/// The median wall times of the computations, s, and the size of the problem.
pub struct ModalTiming {
    pub elements: usize,
    pub dof: usize,
    /// Modes kept by the reduction.
    pub coordinates: usize,
    pub assembly_s: f64,
    pub reduction_s: f64,
    pub one_speed_s: f64,
    pub one_speed_full_s: f64,
    pub campbell_s: f64,
}

/// The benchmark rotor: steel shaft 1.2 m, Ø50 mm in `n` elements, two disks, two bearings.
fn bench_rotor(n: usize) -> Rotor {
    let el = ShaftElement::cylinder(1.2 / n as f64, 0.05, 0.0, Material::steel());
    let node = |f: f64| ((n as f64) * f).round() as usize;
    Rotor {
        elements: vec![el; n],
        disks: vec![
            Disk::from_geometry(node(0.35), 7810.0, 0.3, 0.05, 0.06),
            Disk::from_geometry(node(0.7), 7810.0, 0.25, 0.05, 0.05),
        ],
        supports: vec![
            LinearSupport::constant("left", node(0.05), [2e7, 0.0, 0.0, 1.5e7], [2e3, 0.0, 0.0, 2e3]),
            LinearSupport::constant("right", node(0.95), [2e7, 0.0, 0.0, 1.5e7], [2e3, 0.0, 0.0, 2e3]),
        ],
        ..Rotor::default()
    }
}

/// Times each computation `repeat` times on the `elements`-element rotor, the Campbell diagram
/// over `n_speeds` speeds from 0 to 10 000 rpm.
pub fn bench_modal(elements: usize, n_speeds: usize, repeat: usize) -> Result<ModalTiming> {
    if elements == 0 || n_speeds < 2 || repeat == 0 {
        bail!("expected --elements ≥ 1, --speeds ≥ 2, --repeat ≥ 1");
    }
    let rotor = bench_rotor(elements);
    let speeds: Vec<f64> = (0..n_speeds).map(|i| 10000.0 * RPM * i as f64 / (n_speeds - 1) as f64).collect();
    let (mut t_asm, mut t_prep, mut t_one, mut t_camp, mut t_full) = (vec![], vec![], vec![], vec![], vec![]);
    let mut n_coord = 0;
    for _ in 0..repeat {
        let t = Instant::now();
        let mats = RotorMatrices::assemble(&rotor)?;
        t_asm.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let analysis = ModalAnalysis::new(&mats, ModalSettings::default())?;
        t_prep.push(t.elapsed().as_secs_f64());
        n_coord = analysis.n_coordinates();
        let t = Instant::now();
        analysis.at_speed(5000.0 * RPM)?;
        t_one.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let a2 = ModalAnalysis::new(&mats, ModalSettings::default())?;
        Campbell::compute(&a2, &speeds)?;
        t_camp.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let full = ModalAnalysis::new(&mats, ModalSettings { reduction: Reduction::Full, ..ModalSettings::default() })?;
        full.at_speed(5000.0 * RPM)?;
        t_full.push(t.elapsed().as_secs_f64());
    }
    let median = super::median;
    Ok(ModalTiming {
        elements,
        dof: 4 * (elements + 1),
        coordinates: n_coord,
        assembly_s: median(t_asm),
        reduction_s: median(t_prep),
        one_speed_s: median(t_one),
        one_speed_full_s: median(t_full),
        campbell_s: median(t_camp),
    })
}
