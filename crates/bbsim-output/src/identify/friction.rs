//! The friction factor μ from a slow drop into locked races (thesis §4.3, 4.1–4.2;
//! `bbsim identify friction`, docs/identify/coast.md).

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use bbsim_core::identify::{friction_factor, steady_deceleration};
use bbsim_core::units::Dim;
use serde_json::json;

use super::fit_plots::fit_plots;
use super::speed_record::{read_speed, window, SpeedInput};
use super::windage_source::windage_arg;
use super::{model_text, positive, Identified, ModelKey, Row};

/// What `bbsim identify friction` is given.
#[derive(Debug, Clone, Default)]
pub struct FrictionInput {
    pub speed: SpeedInput,
    /// Polar inertia of the rotor, e.g. "5.74e-3 kg*m^2".
    pub inertia: String,
    /// Mass of the rotor (all of it, when it rests in several bearings), e.g. "7.08 kg".
    pub mass: Option<String>,
    /// Radius of the journal at the bearings, e.g. "12.22 mm".
    pub journal_radius: String,
    /// The weight the bearings carry instead of mass·g (a machine that is not horizontal).
    pub normal_force: Option<String>,
    /// Gravity for mass·g, e.g. "9.81 m/s^2".
    pub gravity: String,
    /// Windage to remove (see [`windage_arg`]).
    pub windage: Option<String>,
    /// The bearing(s) whose friction is set; default all of the `apply` model's, or 0 and 1.
    pub bearing_index: Vec<usize>,
    /// The model the keys are for (`--apply MODEL`).
    pub apply: Option<PathBuf>,
}

/// The bearings a key goes to: the given indices, or all of --apply MODEL's, or `default`.
pub fn bearings(given: &[usize], apply: Option<&Path>, default: usize) -> Result<Vec<usize>> {
    if !given.is_empty() {
        return Ok(given.to_vec());
    }
    if let Some(m) = apply {
        let text = model_text(m)?;
        let model = bbsim_core::io::parse_model(&text, &m.display().to_string())
            .map_err(|e| anyhow::anyhow!("{}: {e}", m.display()))?;
        return Ok((0..model.backup_bearings.len()).collect());
    }
    Ok((0..default).collect())
}

/// Reads the record and finds μ (`bbsim identify friction`).
pub fn identify_friction(a: &FrictionInput) -> Result<Identified> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let r = positive("--journal-radius", &a.journal_radius, Dim::LENGTH)?;
    let weight = match (&a.normal_force, &a.mass) {
        (Some(f), _) => positive("--normal-force", f, Dim::FORCE)?,
        (None, Some(m)) => positive("--mass", m, Dim::MASS)? * positive("--gravity", &a.gravity, Dim::ACCELERATION)?,
        (None, None) => bail!("give --mass (the rotor's, all of it) or --normal-force"),
    };
    let drag = a.windage.as_deref().map(windage_arg).transpose()?;
    let wind = drag.as_ref().map(|(d, _)| move |w: f64| d.torque(ip, w).torque / ip);
    let wref: Option<&dyn Fn(f64) -> f64> = wind.as_ref().map(|f| f as &dyn Fn(f64) -> f64);
    let s = steady_deceleration(&rec, window(&a.speed, &rec)?, wref).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let f = friction_factor(s.deceleration, s.std, ip, r, weight).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(s.warnings.iter().cloned());
    if drag.is_none() {
        warnings
            .push("no --windage: the whole deceleration is taken as friction (the thesis' assumption, §4.3)".into());
    }
    let idx = bearings(&a.bearing_index, a.apply.as_deref(), 2)?;
    let comment = format!(
        "identify friction: steady deceleration {:.4} ± {:.4} rad/s² in {:.3}–{:.3} s of {source}{}; \
         mu = {:.4} ± {:.4} (1σ statistical; ± {:.4} method, ± {:.4} total), the same at every bearing \
         (weight {weight:.2} N shared)",
        s.deceleration,
        s.std,
        s.window.0,
        s.window.1,
        drag.as_ref().map_or(String::new(), |d| format!(", {} removed", d.1)),
        f.mu,
        f.mu_std,
        f.mu_method_std,
        f.mu_total_std
    );
    let keys = idx
        .iter()
        .map(|i| ModelKey {
            key: format!("backup_bearings[{i}].friction"),
            value: format!("{:.4}", f.mu),
            comment: comment.clone(),
        })
        .collect();
    let (t0, t1) = s.window;
    let line = vec![(t0, s.intercept - s.deceleration * t0), (t1, s.intercept - s.deceleration * t1)];
    let id = Identified {
        what: "friction",
        rows: vec![
            Row::new("friction factor μ", format!("{:.4}", f.mu), format!("{:.4}", f.mu_std)),
            Row::new("μ method uncertainty (rocking, 0.75·μ³)", "", format!("{:.4}", f.mu_method_std)),
            Row::new("μ total uncertainty", "", format!("{:.4}", f.mu_total_std)),
            Row::new("deceleration", format!("{:.4} rad/s²", s.deceleration), format!("{:.4} rad/s²", s.std)),
            Row::new("window", format!("{t0:.3}–{t1:.3} s ({} readings)", s.points.len()), ""),
            Row::new("friction torque", format!("{:.4e} N·m", f.torque), ""),
        ],
        json: json!({
            "mu": f.mu, "mu_std": f.mu_std, "mu_method_std": f.mu_method_std,
            "mu_total_std": f.mu_total_std, "window_s": [t0, t1], "deceleration_rad_s2": s.deceleration,
            "deceleration_std_rad_s2": s.std, "readings": s.points.len(), "friction_torque_n_m": f.torque,
            "weight_n": weight, "rms_residual_rad_s": s.rms, "noise_rad_s": s.noise, "residual_check": super::residual_check_json(&s.check),
        }),
        keys,
        plots: fit_plots("friction", "Steady deceleration (4.1)", "t (s)", "speed (rad/s)", &s.points, &line),
        warnings,
    };
    Ok(id)
}
