//! The report of a calibration in its folder: `calibration.json` (the fitted values with σ,
//! each observation's target, start and fitted value and residual, the sensitivity matrix,
//! singular values and the directions they leave free), `calibration.md` (the same as tables),
//! `calibrated.toml` (the base model with the fitted values, every other line and comment kept)
//! and the plots (residuals before and after, the sensitivity heat map).

use std::path::PathBuf;

use anyhow::Result;
use serde_json::{json, Value};

use super::{Calibrated, Calibration};
use crate::number::significant;

/// A number or null (never NaN).
fn num(v: Option<f64>) -> Value {
    v.filter(|x| x.is_finite()).map_or(Value::Null, |x| json!(x))
}

/// calibration.json's document.
pub fn calibration_json(cal: &Calibration, r: &Calibrated) -> Value {
    let s = &cal.spec;
    let (m, n) = (s.observations.len(), s.parameters.len());
    let o = &r.outcome;
    let id = &r.identifiability;
    let params: Vec<Value> = s
        .parameters
        .iter()
        .enumerate()
        .map(|(j, p)| {
            let slope = p.slope(o.u[j]);
            json!({
                "name": p.name, "keys": p.keys, "unit": p.unit, "scale": format!("{:?}", p.scale).to_lowercase(),
                "start": p.start, "lower": p.lower, "upper": p.upper,
                "fitted": p.value(o.u[j]),
                "sigma": num(id.sigma_u[j].map(|su| su * slope.abs())),
                "fitted_normalised": o.u[j], "sigma_normalised": num(id.sigma_u[j]),
                "at_bound": id.at_bound.contains(&j), "no_effect": id.no_effect.contains(&j),
                "column_norm": num(Some(id.column_norms[j])),
            })
        })
        .collect();
    let obs: Vec<Value> = s
        .observations
        .iter()
        .enumerate()
        .map(|(i, ob)| {
            let d = |v: Option<f64>| num(v.map(|v| ob.display(v)));
            json!({
                "name": ob.name, "kind": ob.kind.key(), "unit": ob.unit,
                "target": ob.display(ob.target), "tolerance": ob.display(ob.tolerance),
                "start": d(r.start_values[i]), "fitted": d(r.fitted_values[i]),
                "start_residual": num(o.start_residuals.get(i).copied()), "residual": num(o.residuals.get(i).copied()),
            })
        })
        .collect();
    let sens: Vec<Vec<Value>> = (0..m).map(|i| (0..n).map(|j| num(Some(o.jacobian[i * n + j]))).collect()).collect();
    let elastic: Vec<Vec<Value>> = (0..m)
        .map(|i| {
            (0..n)
                .map(|j| {
                    let p = &s.parameters[j];
                    let (v, slope) = (p.value(o.u[j]), p.slope(o.u[j]));
                    let sim = r.fitted_values[i];
                    num(sim
                        .filter(|x| *x != 0.0)
                        .map(|sim| o.jacobian[i * n + j] * s.observations[i].tolerance * v / (slope * sim)))
                })
                .collect()
        })
        .collect();
    let loose: Vec<Value> = id
        .loose
        .iter()
        .map(|l| {
            json!({
                "singular_value": l.singular_value,
                "parameters": l.parameters.iter().map(|&j| s.parameters[j].name.clone()).collect::<Vec<_>>(),
                "direction": l.direction,
            })
        })
        .collect();
    json!({
        "name": s.name, "fingerprint": cal.fingerprint, "method": format!("{:?}", s.fit.method),
        "stop": o.stop, "evaluations": o.evaluations, "simulated": r.simulated, "reused": r.reused,
        "cost_start": 0.5 * o.start_residuals.iter().map(|x| x * x).sum::<f64>(),
        "cost": 0.5 * o.residuals.iter().map(|x| x * x).sum::<f64>(),
        "parameters": params, "observations": obs,
        "sensitivity": { "normalised": sens, "elasticity": elastic,
            "note": "normalised: change of the observation in tolerances per unit of the parameter's bounded range (log for a log scale); elasticity: d ln(observation) / d ln(parameter)" },
        "singular_values": id.singular_values,
        "loose_directions": loose,
        "correlation": id.correlation.iter().map(|c| num(*c)).collect::<Vec<_>>(),
        "iterations": o.iterations.iter().map(|it| json!({"evaluations": it.evaluations, "cost": it.cost, "lambda": it.lambda})).collect::<Vec<_>>(),
        "warnings": o.warnings,
    })
}

/// The sentence naming what the observations do not fix (empty when they fix everything).
pub fn identifiability_text(cal: &Calibration, r: &Calibrated) -> Vec<String> {
    let s = &cal.spec;
    let id = &r.identifiability;
    let mut out = Vec::new();
    for l in &id.loose {
        let names: Vec<String> =
            l.parameters.iter().map(|&j| format!("{} ({:+.2})", s.parameters[j].name, l.direction[j])).collect();
        out.push(format!(
            "these parameters are not fixed by the observations: {} (singular value {}: moving this combination over its whole range changes the observations by less than {} tolerance)",
            names.join(", "),
            significant(l.singular_value, 2),
            bbsim_core::calibrate::LOOSE
        ));
    }
    for &j in &id.no_effect {
        out.push(format!("{}: no observation depends on it (its column is about 0)", s.parameters[j].name));
    }
    for &j in &id.at_bound {
        out.push(format!(
            "{}: at a bound of its range (widen it, or the observations push it out)",
            s.parameters[j].name
        ));
    }
    out
}

/// " unit", or nothing for a bare number.
fn spaced(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

fn markdown(cal: &Calibration, r: &Calibrated, doc: &Value) -> String {
    let s = &cal.spec;
    let o = &r.outcome;
    let n = s.parameters.len();
    let mut md = format!("# Calibration: {}\n\n", s.name);
    md += &format!(
        "Base model `{}`, {} parameters, {} observations; {:?}: {} evaluations ({} simulated here, {} from the journal), stopped: {}. Cost ½‖r‖² {} → {}.\n\n",
        s.base_label, n, s.observations.len(), s.fit.method, o.evaluations, r.simulated, r.reused, o.stop,
        significant(doc["cost_start"].as_f64().unwrap_or(0.0), 4), significant(doc["cost"].as_f64().unwrap_or(0.0), 4)
    );
    md += "## Parameters\n\nσ from (JᵀJ)⁻¹ of the normalised Jacobian at the fit, the tolerances taken as the observations' one σ.\n\n| parameter | keys | start | fitted | σ | bounds | flags |\n| --- | --- | --- | --- | --- | --- | --- |\n";
    for (j, p) in doc["parameters"].as_array().into_iter().flatten().enumerate() {
        let f = |k: &str| p[k].as_f64().map_or("—".to_string(), |v| significant(v, 5));
        let mut flags = Vec::new();
        if p["at_bound"] == true {
            flags.push("at a bound");
        }
        if p["no_effect"] == true {
            flags.push("no effect");
        }
        if r.identifiability.sigma_u[j].is_none() {
            flags.push("not identifiable");
        }
        let u = spaced(&s.parameters[j].unit);
        md += &format!(
            "| {} | `{}` | {}{u} | {}{u} | {} | [{}, {}]{u} | {} |\n",
            s.parameters[j].name,
            s.parameters[j].keys.join("`, `"),
            f("start"),
            f("fitted"),
            f("sigma"),
            f("lower"),
            f("upper"),
            flags.join(", ")
        );
    }
    md += "\n## Observations\n\nResiduals in tolerances: (simulated − target)/tolerance.\n\n| observation | kind | target | tolerance | start | fitted | residual before | residual after |\n| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for ob in doc["observations"].as_array().into_iter().flatten() {
        let f = |k: &str, d: usize| ob[k].as_f64().map_or("—".to_string(), |v| significant(v, d));
        let u = spaced(ob["unit"].as_str().unwrap_or_default());
        md += &format!(
            "| {} | {} | {}{u} | {} | {} | {} | {} | {} |\n",
            ob["name"].as_str().unwrap_or_default(),
            ob["kind"].as_str().unwrap_or_default(),
            f("target", 5),
            f("tolerance", 3),
            f("start", 5),
            f("fitted", 5),
            f("start_residual", 3),
            f("residual", 3)
        );
    }
    md += "\n## Sensitivity\n\nChange of each observation in tolerances per unit of each parameter's bounded range (log for a log scale), at the fit; in brackets the elasticity d ln(obs)/d ln(param).\n\n| observation |";
    for p in &s.parameters {
        md += &format!(" {} |", p.name);
    }
    md += "\n| --- |";
    md += &" --- |".repeat(n);
    md += "\n";
    for (i, ob) in s.observations.iter().enumerate() {
        md += &format!("| {} |", ob.name);
        for j in 0..n {
            let e = doc["sensitivity"]["elasticity"][i][j].as_f64().map_or("—".to_string(), |v| significant(v, 2));
            md += &format!(" {} ({e}) |", significant(o.jacobian[i * n + j], 3));
        }
        md += "\n";
    }
    md += "\n## Identifiability\n\nSingular values of the normalised Jacobian: ";
    md += &r.identifiability.singular_values.iter().map(|v| significant(*v, 3)).collect::<Vec<_>>().join(", ");
    md += ".\n\n";
    let text = identifiability_text(cal, r);
    if text.is_empty() {
        md += "The observations fix every parameter.\n";
    }
    for t in text {
        md += &format!("- {t}\n");
    }
    if !o.warnings.is_empty() {
        md += "\n## Warnings\n\n";
        for w in &o.warnings {
            md += &format!("- {w}\n");
        }
    }
    md += "\n![residuals](residuals.png)\n\n![sensitivity](sensitivity.png)\n";
    md
}

/// Writes the report files; a plot that cannot be drawn does not fail the report (its error
/// is returned beside the files).
pub fn write(cal: &Calibration, r: &Calibrated) -> Result<(Vec<PathBuf>, Option<anyhow::Error>)> {
    let doc = calibration_json(cal, r);
    let mut files = Vec::new();
    let p = cal.out.join("calibration.json");
    crate::files::write(&p, serde_json::to_string_pretty(&doc)? + "\n")?;
    files.push(p);
    let p = cal.out.join("calibration.md");
    crate::files::write(&p, markdown(cal, r, &doc))?;
    files.push(p);
    let values = cal.values(&r.outcome.u);
    let text = cal.spec.model_text(&values).map_err(|e| anyhow::anyhow!("calibrated.toml: {e}"))?;
    let header = format!(
        "# Calibrated by `bbsim calibrate {}` ({}): {}\n",
        cal.file.display(),
        cal.spec.name,
        cal.spec
            .parameters
            .iter()
            .zip(&values)
            .map(|(p, v)| format!("{} = {} {}", p.name, significant(*v, 6), p.unit))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let p = cal.out.join("calibrated.toml");
    crate::files::write(&p, header + &text)?;
    files.push(p);
    let plot_error = match super::plots::write(cal, r) {
        Ok(f) => {
            files.extend(f);
            None
        }
        Err(e) => Some(e),
    };
    Ok((files, plot_error))
}
