//! The bearings' drag torque from a sleeved coast-down (thesis §4.6, 4.7–4.8;
//! `bbsim identify bearing-friction`, docs/identify/coast.md).

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use bbsim_core::identify::{fit_coast_down, CoastTerms};
use bbsim_core::units::Dim;
use serde_json::json;

use super::fit_plots::fit_plots;
use super::friction::bearings;
use super::speed_record::{read_speed, window, SpeedInput};
use super::windage::{torque_curve, torque_points};
use super::windage_source::windage_arg;
use super::{positive, Identified, ModelKey, Row};

/// What `bbsim identify bearing-friction` is given.
#[derive(Debug, Clone, Default)]
pub struct BearingFrictionInput {
    pub speed: SpeedInput,
    /// Polar inertia of what spins: the rotor plus its races' inertia seen at the rotor.
    pub inertia: String,
    /// The windage, as for [`FrictionInput::windage`](super::FrictionInput) (`none` to skip).
    pub windage: String,
    /// Polar inertia of the rotor alone, which the windage law acts on; default `inertia`.
    pub rotor_inertia: Option<String>,
    /// Degree of the bearings' torque in ω: 1 (breakaway + viscous) or 2.
    pub degree: usize,
    /// Convert to a per-race law for N races sharing the torque (needs `load`).
    pub per_race: Option<usize>,
    /// The load (per race) the coast-down was measured at.
    pub load: Option<String>,
    /// Journal and race radii for the race speed (ω_race = Ω·R_journal/R_race); default equal.
    pub journal_radius: Option<String>,
    pub race_radius: Option<String>,
    /// The bearings whose race_drag is set; default 0 … N−1 (or all of the `apply` model's).
    pub bearing_index: Vec<usize>,
    /// The model the keys are for (`--apply MODEL`).
    pub apply: Option<PathBuf>,
}

/// Reads the record and fits the bearings' drag torque (`bbsim identify bearing-friction`).
pub fn identify_bearing_friction(a: &BearingFrictionInput) -> Result<Identified> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let (drag, wdesc) = windage_arg(&a.windage)?;
    let fit = match a.degree {
        1 => [true, true, false],
        2 => [true, true, true],
        d => bail!("--degree {d}: expected 1 (a + b·ω) or 2 (a + b·ω + c·ω²)"),
    };
    let ip_rotor = a.rotor_inertia.as_deref().map(|s| positive("--rotor-inertia", s, Dim::INERTIA)).transpose()?;
    let ip_rotor = ip_rotor.unwrap_or(ip);
    let known = move |w: f64| drag.torque(ip_rotor, w).torque / ip;
    let terms = CoastTerms { fit, transition_speed: 0.1 };
    let f = fit_coast_down(&rec, terms, Some(&known), window(&a.speed, &rec)?)
        .map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(f.warnings.iter().cloned());
    let (lo, hi) = f.range;
    let [ta, tb, tc] = f.coefficients.map(|c| c * ip);
    let [sa, sb, sc] = f.std.map(|c| c * ip);
    let (points, rms) = torque_points(&f, ip, &known);
    let what_it_is = "the torque on the rotor from all bearings together at the load of the coast-down (a rotor-level \
                      measurement, like the thesis' 4.8), braking magnitude τ = a + b·ω + c·ω² at the rotor speed";
    let mut keys = Vec::new();
    let mut rows = vec![
        Row::new("breakaway torque a", format!("{ta:.4e} N·m"), format!("{sa:.1e} N·m")),
        Row::new("viscous b", format!("{tb:.4e} N·m·s/rad"), format!("{sb:.1e} N·m·s/rad")),
    ];
    if fit[2] {
        rows.push(Row::new("quadratic c", format!("{tc:.4e} N·m·s²/rad²"), format!("{sc:.1e} N·m·s²/rad²")));
    }
    rows.push(Row::new("measured range", format!("{lo:.1}–{hi:.1} rad/s"), ""));
    rows.push(Row::new("rms residual", format!("{rms:.3e} N·m"), ""));
    let mut per_race_json = serde_json::Value::Null;
    if let Some(n) = a.per_race {
        if n == 0 {
            bail!("--per-race 0: expected the number of races sharing the torque, at least 1");
        }
        let load = a.load.as_deref().map(|s| positive("--load", s, Dim::FORCE)).transpose()?.context(
            "--per-race needs --load F: the load each race carried in the coast-down (the law holds at that load)",
        )?;
        let q = match (&a.journal_radius, &a.race_radius) {
            (Some(j), Some(r)) => {
                positive("--race-radius", r, Dim::LENGTH)? / positive("--journal-radius", j, Dim::LENGTH)?
            }
            (None, None) => {
                warnings.push("no --journal-radius/--race-radius: the race is taken to turn at the rotor speed".into());
                1.0
            }
            _ => bail!("give both --journal-radius and --race-radius, or neither"),
        };
        // race speed ω_r = Ω/q, race torque = q·(rotor torque)/N: τ_r = (q/N)·(a + b·q·ω_r + c·q²·ω_r²)
        let (ra, rb, rc) = (ta * q / n as f64, tb * q * q / n as f64, tc * q * q * q / n as f64);
        let value = if fit[2] {
            format!(
                "{{ polynomial = {{ coefficients = [{:.6e}, {:.6e}, {:.6e}], speed_unit = \"rad/s\", share = {:.6} }} }}",
                -tc * q * q * q,
                -tb * q * q,
                -ta * q,
                1.0 / n as f64
            )
        } else {
            format!("{{ linear = {{ a = \"{ra:.6e} N*m\", b = \"{rb:.6e} N*m*s/rad\" }} }}")
        };
        let comment = format!(
            "identify bearing-friction: {source} minus {wdesc}; {what_it_is}: a = {ta:.4e} ± {sa:.1e} N·m, \
             b = {tb:.4e} ± {sb:.1e} N·m·s/rad over {lo:.1}–{hi:.1} rad/s, shared by {n} races, measured at \
             {load:.1} N per race: the law holds at that load only"
        );
        for i in bearings(&a.bearing_index, a.apply.as_deref(), n)? {
            keys.push(ModelKey {
                key: format!("backup_bearings[{i}].race_drag"),
                value: value.clone(),
                comment: comment.clone(),
            });
        }
        per_race_json = json!({ "races": n, "load_n": load, "radius_ratio_race_to_journal": q,
            "a_n_m": ra, "b_n_m_s_rad": rb, "c_n_m_s2_rad2": rc, "race_drag": value });
        rows.push(Row::new(format!("per race (1/{n}, at {load:.1} N)"), format!("{ra:.4e} + {rb:.4e}·ω N·m"), ""));
    }
    rows.insert(
        0,
        Row::new("what it is", "torque on the rotor from all bearings together, at the coast-down's load", ""),
    );
    let id = Identified {
        what: "bearing-friction",
        rows,
        json: json!({
            "measures": what_it_is,
            "coefficients": { "a_n_m": ta, "b_n_m_s_rad": tb, "c_n_m_s2_rad2": tc },
            "coefficients_std": { "a_n_m": sa, "b_n_m_s_rad": sb, "c_n_m_s2_rad2": sc },
            "breakaway_n_m": ta, "range_rad_s": [lo, hi], "window_s": [f.window.0, f.window.1],
            "rms_residual_n_m": rms, "rms_residual_rad_s": f.rms_speed, "windage": wdesc, "inertia_kg_m2": ip,
            "rotor_inertia_kg_m2": ip_rotor, "residual_check": super::residual_check_json(&f.check),
            "per_race": per_race_json,
        }),
        keys,
        plots: fit_plots(
            "bearing_friction",
            "Bearing deceleration torque (4.7)",
            "speed (rad/s)",
            "braking torque (N·m)",
            &points,
            &torque_curve(&f, ip, lo, hi),
        ),
        warnings,
    };
    Ok(id)
}
