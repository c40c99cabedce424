//! The unbalance of each plane from levitated runs at several speeds (thesis §4.4, eq. 4.3–4.4;
//! `bbsim identify unbalance`, docs/identify/unbalance.md).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::identify::unbalance::{
    angle_from_speed, fit_unbalance, keyphasor_angle, synchronous_orbit, ForceBalance, ModelPlane, SpeedPoint,
    SyncOrbit,
};
use bbsim_core::model::amb::AmbModel;
use bbsim_core::model::Model;
use bbsim_core::units::Dim;
use serde_json::json;

use super::fit_plots::fit_plots;
use super::{column_si, quantity_arg, Identified, ModelKey, Row};
use crate::record::Record;

const RPM: f64 = std::f64::consts::PI / 30.0;

/// What `bbsim identify unbalance` is given.
#[derive(Debug, Clone, Default)]
pub struct UnbalanceInput {
    /// Records (CSV or Parquet), one per speed, at least 3.
    pub records: Vec<PathBuf>,
    /// Equivalent AMB stiffness K of (4.3), e.g. "4e5 N/m" (with `model`: replaces the model's
    /// AMBs by this linear one).
    pub amb_stiffness: Option<String>,
    /// Equivalent AMB damping C of (4.3), e.g. "300 N*s/m".
    pub amb_damping: Option<String>,
    /// The machine's model: its rotor and AMBs give the exact force balance.
    pub model: Option<PathBuf>,
    /// Planes NAME:XCOL:YCOL[:SENSOR]; default the AMBs' `<amb>_sensor_x_m`, `<amb>_sensor_y_m`.
    pub planes: Vec<String>,
    /// Keyphasor column: one pulse per revolution, θ = 0 at each pulse.
    pub keyphasor: Option<String>,
    /// Speed column: θ = ∫Ω dt with θ = 0 at t = 0.
    pub speed_col: Option<String>,
    /// Rotor angle column.
    pub angle_col: Option<String>,
    /// Time column (`t_s`).
    pub time_col: String,
    /// Spin direction, `cw` or `ccw` (default: the model's, else the direction the 1× orbits
    /// whirl in, as an unbalance whirls forward).
    pub spin: Option<String>,
    /// Radial clearance: a record whose orbit reaches 95 % of it is left out.
    pub clearance: Option<String>,
}

struct Plane {
    name: String,
    x: String,
    y: String,
    sensor: Option<String>,
}

fn parse_plane(s: &str) -> Result<Plane> {
    let parts: Vec<&str> = s.split(':').collect();
    match parts.as_slice() {
        [n, x, y] | [n, x, y, _] if !n.is_empty() && !x.is_empty() && !y.is_empty() => Ok(Plane {
            name: n.to_string(),
            x: x.to_string(),
            y: y.to_string(),
            sensor: parts.get(3).map(|s| s.to_string()),
        }),
        _ => bail!("--plane {s:?}: expected NAME:XCOL:YCOL or NAME:XCOL:YCOL:SENSOR"),
    }
}

fn load_model(path: &Path) -> Result<Model> {
    let text = super::model_text(path)?;
    bbsim_core::io::parse_model(&text, &path.display().to_string()).map_err(|e| anyhow::anyhow!("{e}"))
}

/// Reads the records and fits the unbalance of each plane (`bbsim identify unbalance`).
pub fn identify_unbalance(args: &UnbalanceInput) -> Result<Identified> {
    let model = args.model.as_deref().map(load_model).transpose()?;
    // the spin direction: given, the model's, or (neither) taken from the orbits below
    let (spin_sign, spin_source) = match (args.spin.as_deref(), &model) {
        (Some("cw"), _) => (-1.0, "given"),
        (Some("ccw"), _) => (1.0, "given"),
        (Some(s), _) => bail!("--spin {s:?}: expected cw or ccw"),
        (None, Some(m)) => (m.spin_direction.sign(), "model"),
        (None, None) => (1.0, "orbits"),
    };
    let n_refs = [&args.keyphasor, &args.speed_col, &args.angle_col].iter().filter(|o| o.is_some()).count();
    if n_refs != 1 {
        bail!("give exactly one phase reference: --keyphasor COL, --speed-col COL or --angle-col COL");
    }
    let constant = match (&args.amb_stiffness, &args.amb_damping) {
        (Some(k), c) => {
            let k = quantity_arg("--amb-stiffness", k, Dim::STIFFNESS)?;
            let c = c.as_deref().map(|c| quantity_arg("--amb-damping", c, Dim::DAMPING)).transpose()?.unwrap_or(0.0);
            if k <= 0.0 || c < 0.0 {
                bail!("--amb-stiffness must be positive and --amb-damping not negative");
            }
            Some(AmbModel::Linear { stiffness: k, damping: c })
        }
        (None, Some(_)) => bail!("--amb-damping needs --amb-stiffness"),
        (None, None) => None,
    };
    if constant.is_none() && model.is_none() {
        bail!("give the AMB's equivalent --amb-stiffness K (and --amb-damping C), or --model MODEL");
    }
    let clearance = args.clearance.as_deref().map(|c| quantity_arg("--clearance", c, Dim::LENGTH)).transpose()?;
    let first = Record::read(&args.records[0])?;
    let planes: Vec<Plane> = if args.planes.is_empty() {
        let names: Vec<String> = match &model {
            Some(m) => m.ambs.iter().map(|a| a.name.clone()).collect(),
            None => {
                let mut v: Vec<String> =
                    first.names.iter().filter_map(|n| n.find("_sensor_x").map(|i| n[..i].to_string())).collect();
                v.dedup();
                v
            }
        };
        if names.is_empty() {
            bail!(
                "{}: no `<amb>_sensor_x_m` columns; name the planes with --plane NAME:XCOL:YCOL",
                args.records[0].display()
            );
        }
        names
            .into_iter()
            .map(|n| Plane {
                x: first.resolve(&format!("{n}_sensor_x_m"), &format!("{n}_sensor_x"), Dim::LENGTH),
                y: first.resolve(&format!("{n}_sensor_y_m"), &format!("{n}_sensor_y"), Dim::LENGTH),
                name: n,
                sensor: None,
            })
            .collect()
    } else {
        args.planes.iter().map(|p| parse_plane(p)).collect::<Result<_>>()?
    };
    // the model with the constant AMB in place of its own, when both are given
    let model = model.map(|mut m| {
        if let Some(c) = &constant {
            for a in &mut m.ambs {
                a.model = c.clone();
            }
        }
        m
    });
    let amb_model = match (&model, &constant) {
        (Some(m), None) if m.ambs.iter().any(|a| matches!(a.model, AmbModel::Controller(_))) => "controller",
        _ => "constant",
    };
    let balance = match &model {
        Some(m) => ForceBalance::Model { model: m, planes: model_planes(m, &planes)? },
        None => {
            ForceBalance::AmbForce(vec![
                constant.clone().unwrap_or(AmbModel::Linear { stiffness: 1.0, damping: 0.0 });
                planes.len()
            ])
        }
    };

    let mut warnings = Vec::new();
    let mut used = Vec::new();
    let mut records_json = Vec::new();
    for (k, path) in args.records.iter().enumerate() {
        let rec = if k == 0 { first.clone() } else { Record::read(path)? };
        let label = path.display().to_string();
        let (orbits, contact) = record_orbits(&rec, &label, args, &planes, spin_sign, clearance, &mut warnings)?;
        let speed = orbits.first().map_or(0.0, |o| o.speed.abs());
        match contact {
            Some(why) => {
                warnings.push(format!("{label}: {why}; left out of the fit"));
                records_json.push(json!({ "file": label, "speed_rad_s": speed, "used": false, "reason": why }));
            }
            None => {
                records_json.push(json!({ "file": label, "speed_rad_s": speed, "used": true }));
                used.push((label, orbits));
            }
        }
    }
    // An unbalance whirls forward: its 1× orbit turns with the rotor (exactly so on isotropic
    // bearings; anisotropy adds a smaller backward part). The orbits' power over all speeds
    // and planes in each direction:
    let power = |f: fn(&SyncOrbit) -> f64| -> f64 { used.iter().flat_map(|(_, o)| o).map(f).sum() };
    let (forward, backward) = (power(|o| o.forward.norm_sqr()), power(|o| o.backward.norm_sqr()));
    let dir = |s: f64| if s < 0.0 { "cw" } else { "ccw" };
    // the sign of θ as used: an angle column's own, else the spin's
    let mut theta_sign = match (&args.angle_col, used.first().and_then(|(_, o)| o.first())) {
        (Some(_), Some(o)) => o.speed.signum(),
        _ => spin_sign,
    };
    let (spin_source, what_sets_it) = match (args.angle_col.is_some(), spin_source) {
        (true, _) => ("angle column", "the angle column's sign"),
        (false, "given") => ("given", "--spin"),
        (false, "model") => ("model", "the model's spin_direction"),
        _ => ("orbits", ""),
    };
    let flip = backward > forward && spin_source == "orbits";
    if flip {
        // θ from an unsigned reference (keyphasor, speed) was taken ccw: θ → −θ swaps the
        // forward and backward parts exactly and turns the speed's sign
        for (_, orbits) in &mut used {
            for o in orbits {
                std::mem::swap(&mut o.forward, &mut o.backward);
                o.speed = -o.speed;
            }
        }
        theta_sign = -theta_sign;
    } else if backward > forward {
        warnings.push(format!(
            "the 1× orbits whirl mostly against the spin ({}) that {what_sets_it} gives: {:.0} % of their power turns {}; an unbalance whirls forward: check {what_sets_it}",
            dir(theta_sign),
            100.0 * backward / (forward + backward),
            dir(-theta_sign),
        ));
    }
    // the share of the 1× power that whirls with the spin as used
    let forward_share = (if flip { backward } else { forward }) / (forward + backward).max(f64::MIN_POSITIVE);
    let points: Vec<SpeedPoint> = used
        .iter()
        .map(|(label, orbits)| SpeedPoint {
            label: label.clone(),
            speed: orbits.last().map_or(0.0, |o| o.speed),
            orbits: orbits.iter().map(|o| o.forward).collect(),
            orbit_std: orbits.iter().map(|o| o.forward_std).collect(),
        })
        .collect();
    let fit = fit_unbalance(&points, &balance).map_err(|e| anyhow::anyhow!("{e}"))?;
    warnings.extend(fit.warnings.clone());

    let model_index = |i: usize, name: &str| -> usize {
        model
            .as_ref()
            .and_then(|m| {
                let node = m
                    .station(name)
                    .map(|s| s.node)
                    .or_else(|| m.ambs.iter().find(|a| a.name == name).map(|a| a.actuator))?;
                m.unbalance.iter().position(|u| u.node == node)
            })
            .unwrap_or(i)
    };
    let source = format!(
        "{} levitated records at {:.0}–{:.0} r/min, {} balance, AMB {amb_model}",
        points.len(),
        fit.speeds.iter().map(|w| w.abs()).fold(f64::INFINITY, f64::min) / RPM,
        fit.speeds.iter().map(|w| w.abs()).fold(0.0, f64::max) / RPM,
        if model.is_some() { "model" } else { "AMB-force (4.3)" }
    );
    let mut rows = Vec::new();
    let mut keys = Vec::new();
    let mut plots = Vec::new();
    let mut planes_json = Vec::new();
    for (j, (plane, p)) in planes.iter().zip(&fit.planes).enumerate() {
        rows.push(Row::new(
            format!("{} m·e", plane.name),
            format!("{:.2} g·mm", p.magnitude * 1e6),
            format!("{:.2} g·mm", p.magnitude_std * 1e6),
        ));
        rows.push(Row::new(
            format!("{} phase", plane.name),
            format!("{:.2}°", p.phase.to_degrees()),
            format!("{:.2}°", p.phase_std.to_degrees()),
        ));
        rows.push(Row::new(format!("{} r²", plane.name), format!("{:.5}", p.r2), ""));
        if !p.shape_holds {
            let (lo, hi) = p.estimates.iter().fold((f64::INFINITY, 0.0f64), |(a, b), &e| (a.min(e), b.max(e)));
            rows.push(Row::new(
                format!("{} |F|/Ω² per speed", plane.name),
                format!("{:.2}–{:.2} g·mm", lo * 1e6, hi * 1e6),
                "",
            ));
        }
        planes_json.push(json!({
            "station": plane.name,
            "magnitude_kg_m": p.magnitude,
            "magnitude_std_kg_m": p.magnitude_std,
            "fit_std_kg_m": p.fit_std,
            "per_speed_kg_m": p.estimates,
            "chi2_reduced": p.chi2_reduced,
            "shape_holds": p.shape_holds,
            "phase_rad": p.phase,
            "phase_std_rad": p.phase_std,
            "phase_spread_rad": p.phase_spread,
            "r2": p.r2,
            "force_n": p.forces.iter().map(|f| f.norm()).collect::<Vec<_>>(),
        }));
        let i = model_index(j, &plane.name);
        keys.push(ModelKey {
            key: format!("unbalance[{i}].magnitude"),
            value: format!("\"{:.2} g*mm\"", p.magnitude * 1e6),
            comment: format!(
                "{}: {source}; |F| = m·e·Ω² (4.4), ±{:.2} g·mm (1σ), r² = {:.5}",
                plane.name,
                p.magnitude_std * 1e6,
                p.r2
            ),
        });
        keys.push(ModelKey {
            key: format!("unbalance[{i}].phase"),
            value: format!("\"{:.2} deg\"", p.phase.to_degrees()),
            comment: format!(
                "{}: arg of the unbalance at the lowest speed, {:.0} r/min, relative to the phase reference (θ = 0), ±{:.2}° (1σ)",
                plane.name,
                fit.phase_speed.abs() / RPM,
                p.phase_std.to_degrees()
            ),
        });
        let pts: Vec<(f64, f64)> = fit.speeds.iter().zip(&p.forces).map(|(w, f)| (w.abs() / RPM, f.norm())).collect();
        let wmax = pts.iter().map(|p| p.0).fold(0.0, f64::max);
        let curve: Vec<(f64, f64)> = (0..=100)
            .map(|k| {
                let n = wmax * k as f64 / 100.0;
                (n, p.magnitude * (n * RPM).powi(2))
            })
            .collect();
        plots.extend(fit_plots(
            &format!("unbalance_{}", plane.name),
            &format!("unbalance force at {}: m·e = {:.1} g·mm", plane.name, p.magnitude * 1e6),
            "speed [r/min]",
            "unbalance force |F| [N]",
            &pts,
            &curve,
        ));
    }
    let phase_difference = match fit.planes.as_slice() {
        [a, b, ..] => Some(wrap(b.phase - a.phase)),
        _ => None,
    };
    if let Some(d) = phase_difference {
        rows.push(Row::new("phase between planes 1 and 2", format!("{:.2}°", d.to_degrees()), ""));
    }
    rows.push(Row::new("speeds used", format!("{} of {}", points.len(), args.records.len()), ""));
    rows.push(Row::new("spin", format!("{} ({})", dir(theta_sign), spin_source_text(spin_source, forward_share)), ""));
    let id = Identified {
        what: "unbalance",
        rows,
        json: json!({
            "planes": planes_json,
            "speeds_rad_s": fit.speeds.iter().map(|w| w.abs()).collect::<Vec<_>>(),
            "amb_model": amb_model,
            "balance": if model.is_some() { "model" } else { "amb_force" },
            "phase_speed_rad_s": fit.phase_speed.abs(),
            "spin": dir(theta_sign),
            "spin_source": spin_source,
            "forward_power_share": forward_share,
            "phase_difference_rad": phase_difference,
            "records": records_json,
        }),
        keys,
        plots,
        warnings,
    };
    Ok(id)
}

/// Where the spin direction came from, for the table.
fn spin_source_text(source: &str, share: f64) -> String {
    match source {
        "orbits" => format!("from the 1× orbits, {:.1} % forward", 100.0 * share),
        "given" => "--spin".into(),
        "model" => "the model's spin_direction".into(),
        _ => "the angle column's sign".into(),
    }
}

fn wrap(a: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * (a / tau).round()
}

/// Each plane's unbalance node (its station, or its AMB's actuator) and the node its columns
/// measure at: the 4th field of --plane, else the AMB's reading (the sensor node of a
/// controller AMB, the actuator of a linear one: what `<amb>_sensor_*` records), else the
/// plane's own node.
fn model_planes(m: &Model, planes: &[Plane]) -> Result<Vec<ModelPlane>> {
    let station = |name: &str| -> Result<usize> {
        m.station(name)
            .map(|s| s.node)
            .or_else(|| m.ambs.iter().find(|a| a.name == name).map(|a| a.actuator))
            .with_context(|| {
                format!(
                    "--plane {name}: no such station in the model; the stations are: {}",
                    m.stations.iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", ")
                )
            })
    };
    planes
        .iter()
        .map(|p| {
            let unbalance_node = station(&p.name)?;
            let sensor_node = match &p.sensor {
                Some(s) => station(s)?,
                None => match m.ambs.iter().find(|a| a.name == p.name) {
                    Some(a) if matches!(a.model, AmbModel::Linear { .. }) => a.actuator,
                    Some(a) => a.sensor,
                    None => unbalance_node,
                },
            };
            Ok(ModelPlane { unbalance_node, sensor_node })
        })
        .collect()
}

/// One record's 1× orbit per plane, and why it is to be left out (contact), if it is.
fn record_orbits(
    rec: &Record,
    label: &str,
    args: &UnbalanceInput,
    planes: &[Plane],
    spin_sign: f64,
    clearance: Option<f64>,
    warnings: &mut Vec<String>,
) -> Result<(Vec<SyncOrbit>, Option<String>)> {
    let t = column_si(rec, &args.time_col, Dim::TIME)?;
    let err = |e: bbsim_core::identify::IdentifyError| anyhow::anyhow!("{label}: {e}");
    let (theta, valid) = if let Some(kp) = &args.keyphasor {
        let sig = rec.finite_column(kp, 1.0)?;
        let k = keyphasor_angle(&format!("{label}: {kp}"), &t, &sig, spin_sign).map_err(err)?;
        warnings.extend(k.warnings);
        (k.theta, k.valid)
    } else if let Some(sc) = &args.speed_col {
        let w = column_si(rec, sc, Dim::ANGULAR_SPEED)?;
        let (lo, hi) = w.iter().fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v.abs()), b.max(v.abs())));
        if hi > 1.02 * lo {
            warnings.push(format!(
                "{label}: the speed in `{sc}` varies by {:.1} % in the record",
                100.0 * (hi - lo) / lo.max(1e-300)
            ));
        }
        (angle_from_speed(&t, &w, spin_sign), vec![true; t.len()])
    } else {
        let col = args.angle_col.as_deref().unwrap_or_default();
        (column_si(rec, col, Dim::ANGLE)?, vec![true; t.len()])
    };
    let mut orbits = Vec::new();
    let mut contact = None;
    for p in planes {
        let x = column_si(rec, &p.x, Dim::LENGTH)?;
        let y = column_si(rec, &p.y, Dim::LENGTH)?;
        let o = synchronous_orbit(&format!("{label}: plane {}", p.name), &t, &x, &y, &theta, &valid).map_err(err)?;
        if let Some(c) = clearance {
            let r = x.iter().zip(&y).map(|(x, y)| x.hypot(*y)).fold(0.0, f64::max);
            if r >= 0.95 * c && contact.is_none() {
                contact = Some(format!(
                    "the orbit of plane {} reaches {:.0} µm, ≥ 95 % of the clearance {:.0} µm",
                    p.name,
                    r * 1e6,
                    c * 1e6
                ));
            }
        }
        orbits.push(o);
    }
    for name in rec.names.iter().filter(|n| n.ends_with("_normal_force_n")) {
        let f = rec.finite_column(name, 1.0)?;
        if contact.is_none() && f.iter().any(|v| *v > 0.0) {
            contact = Some(format!("`{name}` shows contact with the backup bearing"));
        }
    }
    Ok((orbits, contact))
}
