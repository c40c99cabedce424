//! Windage from a levitated coast-down (thesis §4.5, 4.5–4.6; `bbsim identify windage`,
//! docs/identify/coast.md), and the torque curves the coast-down fits share.

use std::path::PathBuf;

use anyhow::{bail, Result};
use bbsim_core::identify::{fit_coast_down, CoastFit, CoastTerms};
use bbsim_core::units::{Dim, RPM};
use serde_json::json;

use super::fit_plots::fit_plots;
use super::speed_record::{read_speed, window, SpeedInput};
use super::{model_text, positive, Identified, ModelKey, Row};

/// What `bbsim identify windage` is given.
#[derive(Debug, Clone, Default)]
pub struct WindageInput {
    pub speed: SpeedInput,
    /// Polar inertia Ip of the rotor.
    pub inertia: String,
    /// The law: `linear-quadratic` α = −(b·ω + c·ω²), or `quadratic` with a constant term
    /// α = −(a + b·ω + c·ω²)·S(ω/ω_t).
    pub form: String,
    /// ω_t of the constant term's regularised sign.
    pub transition_speed: Option<String>,
    /// Draw the fit up to this speed (a warning: beyond the measured range).
    pub extrapolate_to: Option<String>,
    /// The model the keys are for (`--apply MODEL`): a drop speed beyond the measured range
    /// is a warning.
    pub apply: Option<PathBuf>,
}

/// The fitted curve's torque magnitude on a grid over [lo, hi], N·m.
pub(super) fn torque_curve(f: &CoastFit, ip: f64, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..=100).map(|k| lo + (hi - lo) * k as f64 / 100.0).map(|w| (w, ip * f.magnitude(w))).collect()
}

/// The torque magnitudes from the block derivative (minus the known part) and their RMS
/// residual against the fit, N·m.
pub(super) fn torque_points(f: &CoastFit, ip: f64, known: &dyn Fn(f64) -> f64) -> (Vec<(f64, f64)>, f64) {
    let pts: Vec<(f64, f64)> = f.derivative.iter().map(|&(w, al)| (w, ip * (known(w) - al))).collect();
    let n = pts.len().max(1) as f64;
    let rms = (pts.iter().map(|&(w, tq)| (tq - ip * f.magnitude(w)).powi(2)).sum::<f64>() / n).sqrt();
    (pts, rms)
}

/// Reads the record and fits the windage law (`bbsim identify windage`).
pub fn identify_windage(a: &WindageInput) -> Result<Identified> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let (fit, default_ts) = match a.form.as_str() {
        "linear-quadratic" => ([false, true, true], 0.1),
        "quadratic" => ([true, true, true], 50.0),
        other => bail!("--form {other:?}: expected `linear-quadratic` or `quadratic`"),
    };
    let ts =
        a.transition_speed.as_deref().map(|s| positive("--transition-speed", s, Dim::ANGULAR_SPEED)).transpose()?;
    let terms = CoastTerms { fit, transition_speed: ts.unwrap_or(default_ts) };
    let f = fit_coast_down(&rec, terms, None, window(&a.speed, &rec)?).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(f.warnings.iter().cloned());
    let (lo, hi) = f.range;
    let beyond = |w: f64, why: &str| {
        format!(
            "{why} {:.0} rad/s ({:.0} r/min) is beyond the measured range {lo:.0}–{hi:.0} rad/s: the fitted law is an \
             extrapolation there (the pitfall of the thesis' polynomial 4.6, docs/conventions.md#thesis-corrections)",
            w,
            w / RPM
        )
    };
    let top = match &a.extrapolate_to {
        Some(s) => {
            let w = positive("--extrapolate-to", s, Dim::ANGULAR_SPEED)?;
            if w > hi {
                warnings.push(beyond(w, "--extrapolate-to"));
            }
            w.max(hi)
        }
        None => hi,
    };
    if let Some(m) = &a.apply {
        let text = model_text(m)?;
        if let Ok(model) = bbsim_core::io::parse_model(&text, &m.display().to_string()) {
            if model.event.drop_speed > hi {
                warnings.push(beyond(model.event.drop_speed, &format!("the drop speed of {}", m.display())));
            }
        }
    }
    let [ca, cb, cc] = f.coefficients;
    let value = format!(
        "{{ quadratic = {{ a = {ca:.6e}, b = {cb:.6e}, c = {cc:.6e}, transition_speed = \"{} rad/s\" }} }}",
        terms.transition_speed
    );
    let comment = format!(
        "identify windage: coast-down {source}, {:.3}–{:.3} s, {lo:.1}–{hi:.1} rad/s (valid there only); \
         α = −(a + b·ω + c·ω²)·S(ω/ω_t), a = {ca:.4e} ± {:.1e} rad/s², b = {cb:.4e} ± {:.1e} 1/s, c = {cc:.4e} ± {:.1e} 1/rad (1σ)",
        f.window.0, f.window.1, f.std[0], f.std[1], f.std[2]
    );
    let (points, rms) = torque_points(&f, ip, &|_| 0.0);
    let id = Identified {
        what: "windage",
        rows: vec![
            Row::new("a (constant)", format!("{ca:.4e} rad/s²"), format!("{:.1e} rad/s²", f.std[0])),
            Row::new("b (·ω)", format!("{cb:.4e} 1/s"), format!("{:.1e} 1/s", f.std[1])),
            Row::new("c (·ω²)", format!("{cc:.4e} 1/rad"), format!("{:.1e} 1/rad", f.std[2])),
            Row::new("torque at the top speed", format!("{:.4e} N·m at {hi:.1} rad/s", ip * f.magnitude(hi)), ""),
            Row::new("measured range", format!("{lo:.1}–{hi:.1} rad/s"), ""),
            Row::new("rms residual", format!("{:.3e} rad/s, {rms:.3e} N·m", f.rms_speed), ""),
        ],
        json: json!({
            "form": format!("alpha = -(a + b*w + c*w^2)*S(w/{} rad/s), tau = Ip*alpha", terms.transition_speed),
            "coefficients": { "a_rad_s2": ca, "b_per_s": cb, "c_per_rad": cc },
            "coefficients_std": { "a_rad_s2": f.std[0], "b_per_s": f.std[1], "c_per_rad": f.std[2] },
            "coefficients_covariance": f.covariance,
            "torque_coefficients_n_m": { "a": ip * ca, "b": ip * cb, "c": ip * cc },
            "transition_speed_rad_s": terms.transition_speed,
            "range_rad_s": [lo, hi], "window_s": [f.window.0, f.window.1],
            "rms_residual_n_m": rms, "rms_residual_rad_s": f.rms_speed, "inertia_kg_m2": ip, "residual_check": super::residual_check_json(&f.check),
        }),
        keys: vec![ModelKey { key: "drag.windage".into(), value, comment }],
        plots: fit_plots(
            "windage",
            "Windage and eddy-current torque (4.5)",
            "speed (rad/s)",
            "braking torque (N·m)",
            &points,
            &torque_curve(&f, ip, 0.0, top),
        ),
        warnings,
    };
    Ok(id)
}
