//! Complex modes at speeds (`bbsim modes`, Python's `bbsim.modes`) and their JSON document.

use anyhow::{Context, Result};
use bbsim_core::analysis::{ModalAnalysis, ModalResult, ModalSettings, Mode, Reduction};
use bbsim_core::model::rotor::RotorMatrices;
use bbsim_core::units::RPM;
use bbsim_core::Model;
use serde_json::json;

/// The modes of a model at its speeds.
pub struct Modes {
    /// Coordinates of the eigenproblem (fewer than the rotor's DOF under modal reduction).
    pub coordinates: usize,
    /// The rotor's degrees of freedom.
    pub dof: usize,
    /// (speed ≥ 0, rad/s; the modes at it, spinning in the model's direction).
    pub results: Vec<(f64, ModalResult)>,
}

/// The settings of `bbsim modes` (`full`: no modal reduction).
pub fn settings(num_modes: usize, shapes: bool, full: bool) -> ModalSettings {
    ModalSettings {
        num_modes,
        shapes,
        reduction: if full { Reduction::Full } else { Reduction::Auto },
        ..ModalSettings::default()
    }
}

/// The `num_modes` lowest modes of the levitated rotor at each of `speeds` (rad/s, ≥ 0).
pub fn modes(model: &Model, speeds: &[f64], num_modes: usize, shapes: bool, full: bool) -> Result<Modes> {
    let mats = RotorMatrices::assemble(&model.levitated_rotor()).context("assembling the rotor")?;
    let analysis = ModalAnalysis::new(&mats, settings(num_modes, shapes, full)).context("modal analysis")?;
    let sign = model.spin_direction.sign();
    let mut results: Vec<(f64, ModalResult)> = Vec::new();
    for &s in speeds {
        results
            .push((s, analysis.at_speed(sign * s).with_context(|| format!("modal analysis at {:.1} rpm", s / RPM))?));
    }
    Ok(Modes { coordinates: analysis.n_coordinates(), dof: mats.n_dof(), results })
}

fn mode_json(m: &Mode, z: &[f64]) -> serde_json::Value {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut v = json!({
        "natural_frequency_rad_s": m.natural_frequency,
        "damped_frequency_rad_s": m.damped_frequency,
        "natural_frequency_hz": m.natural_frequency / two_pi,
        "damped_frequency_hz": m.damped_frequency / two_pi,
        "damping_ratio": m.damping_ratio,
        "log_dec": m.log_dec,
        "whirl": m.whirl.as_str(),
        "rigid_body": m.rigid_body,
        "overdamped": m.overdamped,
    });
    if let Some(s) = &m.shape {
        v["shape"] = json!({
            "z_m": z,
            "x_abs": s.x.iter().map(|c| c.norm()).collect::<Vec<_>>(),
            "x_phase_deg": s.x.iter().map(|c| c.im.atan2(c.re).to_degrees()).collect::<Vec<_>>(),
            "y_abs": s.y.iter().map(|c| c.norm()).collect::<Vec<_>>(),
            "y_phase_deg": s.y.iter().map(|c| c.im.atan2(c.re).to_degrees()).collect::<Vec<_>>(),
        });
    }
    v
}

/// `bbsim modes --json`.
pub fn modes_json(model: &Model, modes: &Modes) -> serde_json::Value {
    let z = model.rotor.node_positions();
    json!({
        "bbsim_version": env!("CARGO_PKG_VERSION"),
        "model": model.name,
        "spin_direction": if model.spin_direction.sign() > 0.0 { "ccw" } else { "cw" },
        "speeds": modes.results.iter().map(|(s, r)| json!({
            "speed_rad_s": s,
            "speed_rpm": s / RPM,
            "modes": r.modes.iter().map(|m| mode_json(m, &z)).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}
