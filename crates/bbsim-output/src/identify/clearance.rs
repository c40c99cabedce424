//! The backup-bearing clearance and centre from the rotor pushed round it while delevitated
//! (thesis §4.2, `bbsim identify clearance`), by `bbsim_core::identify::fit_circle`.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use bbsim_core::identify::fit_circle;
use bbsim_core::units::Dim;
use serde_json::json;

use super::{quantity_arg, Identified, ModelKey, Row};
use crate::plot::{LinePlot, PlotColor, Series};
use crate::record::Record;

/// What `bbsim identify clearance` is given.
#[derive(Debug, Clone, Default)]
pub struct ClearanceInput {
    /// Records (CSV with a header line, or Parquet) of the rotor pushed round the clearance;
    /// the points of several are fitted together.
    pub records: Vec<PathBuf>,
    /// Column of the probe's x, in the machine frame [default: x_m (or x with any length
    /// unit), or NAME_x_m with `bearing`].
    pub x: Option<String>,
    /// Column of y [default: y_m, or NAME_y_m with `bearing`].
    pub y: Option<String>,
    /// The columns NAME_x_m, NAME_y_m.
    pub bearing: Option<String>,
    /// Unit of the x and y columns when their names do not say it, e.g. "um" (default m).
    pub length_unit: Option<String>,
    /// The bearing whose keys identified.toml sets: backup_bearings[INDEX].clearance, .offset.
    pub bearing_index: usize,
    /// Downweight outliers (Huber then Tukey IRLS on the distances).
    pub robust: bool,
    /// The contact's deflection while pushed, F/K (e.g. "0.5 um"), subtracted from the fitted
    /// radius to give the clearance [default 0].
    pub deflection: Option<String>,
}

/// The SI factor of a length column: `--length-unit` if given, else the unit its name states
/// (`x_um`), else 1 (m).
pub fn length_factor(name: &str, length_unit: Option<&str>) -> Result<f64> {
    crate::record::column_factor(name, Dim::LENGTH, length_unit.map(|u| ("--length-unit", u)))
}

/// Reads the records and fits the circle (`bbsim identify clearance`).
pub fn identify_clearance(a: &ClearanceInput) -> Result<Identified> {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for path in &a.records {
        let rec = Record::read(path)?;
        let (xn, yn) = match (&a.x, &a.y, &a.bearing) {
            (Some(x), Some(y), _) => (x.clone(), y.clone()),
            (xo, yo, Some(b)) => {
                (xo.clone().unwrap_or_else(|| format!("{b}_x_m")), yo.clone().unwrap_or_else(|| format!("{b}_y_m")))
            }
            (xo, yo, None) => (
                xo.clone().unwrap_or_else(|| rec.resolve("x_m", "x", Dim::LENGTH)),
                yo.clone().unwrap_or_else(|| rec.resolve("y_m", "y", Dim::LENGTH)),
            ),
        };
        let unit = a.length_unit.as_deref();
        x.extend(rec.finite_column(&xn, length_factor(&xn, unit)?)?);
        y.extend(rec.finite_column(&yn, length_factor(&yn, unit)?)?);
    }
    let deflection = match &a.deflection {
        Some(d) => quantity_arg("--deflection", d, Dim::LENGTH)?,
        None => 0.0,
    };
    let names: Vec<String> = a.records.iter().map(|p| p.display().to_string()).collect();
    let source = names.join(", ");
    let f = fit_circle(&x, &y, a.robust).with_context(|| format!("identify clearance: {source}"))?;
    let clearance = f.radius - deflection;
    if clearance.is_nan() || clearance <= 0.0 {
        bail!(
            "identify clearance: the fitted radius {:.2} µm less --deflection {:.2} µm is not a clearance",
            f.radius * 1e6,
            deflection * 1e6
        );
    }
    // no bearing has such a clearance: a record in µm read as metres, most likely
    let range = bbsim_core::contact::ContactParams::CLEARANCE;
    if clearance > range.max || clearance < range.min {
        bail!(
            "identify clearance: a clearance of {} m fitted to {source}, where a backup bearing's lies between {} and \
             {} m: are the columns in another unit than their names say? Name them with it (x_um, `x [mm]`) or give \
             --length-unit um",
            bbsim_core::units::short(clearance),
            bbsim_core::units::short(range.min),
            bbsim_core::units::short(range.max)
        );
    }
    let um = |v: f64| format!("{:.2} µm", v * 1e6);
    let mut rows = vec![
        Row::new("fitted radius", um(f.radius), um(f.radius_std)),
        Row::new("radial clearance", um(clearance), um(f.radius_std)),
        Row::new("centre x (offset)", um(f.centre[0]), um(f.centre_std[0])),
        Row::new("centre y (offset)", um(f.centre[1]), um(f.centre_std[1])),
        Row::new("RMS residual", um(f.rms_residual), ""),
        Row::new("points", f.points.to_string(), ""),
        Row::new("arc covered", format!("{:.0}°", f.arc_deg), ""),
    ];
    if a.robust {
        rows.push(Row::new("points rejected", f.rejected.to_string(), ""));
    }
    let json = json!({
        "radius_m": f.radius,
        "radius_std_m": f.radius_std,
        "clearance_m": clearance,
        "deflection_m": deflection,
        "centre_m": f.centre,
        "centre_std_m": f.centre_std,
        "covariance_m2": f.covariance,
        "rms_residual_m": f.rms_residual,
        "points": f.points,
        "rejected": f.rejected,
        "arc_deg": f.arc_deg,
        "robust": a.robust, "residual_check": super::residual_check_json(&f.check),
        "algebraic": { "centre_m": [f.algebraic[0], f.algebraic[1]], "radius_m": f.algebraic[2] },
    });
    let i = a.bearing_index;
    let how = format!(
        "circle fit (algebraic, then geometric{}) of {source}: {} points over {:.0}°, RMS residual {:.2} µm",
        if a.robust { ", robust" } else { "" },
        f.points,
        f.arc_deg,
        f.rms_residual * 1e6
    );
    let keys = vec![
        ModelKey {
            key: format!("backup_bearings[{i}].clearance"),
            value: format!("\"{:.2} um\"", clearance * 1e6),
            comment: format!(
                "{how}\nradius {:.2} ± {:.2} µm (1σ){}",
                f.radius * 1e6,
                f.radius_std * 1e6,
                if deflection != 0.0 {
                    format!(" less the deflection {:.2} µm", deflection * 1e6)
                } else {
                    String::new()
                }
            ),
        },
        ModelKey {
            key: format!("backup_bearings[{i}].offset"),
            value: format!("[\"{:.2} um\", \"{:.2} um\"]", f.centre[0] * 1e6, f.centre[1] * 1e6),
            comment: format!(
                "the circle's centre in the probes' frame: ({:.2} ± {:.2}, {:.2} ± {:.2}) µm (1σ)",
                f.centre[0] * 1e6,
                f.centre_std[0] * 1e6,
                f.centre[1] * 1e6,
                f.centre_std[1] * 1e6
            ),
        },
    ];
    Ok(Identified { what: "clearance", rows, json, keys, plots: plots(&x, &y, &f), warnings: f.warnings.clone() })
}

/// The orbit with the fitted circle, and the residuals against the angle about the centre.
fn plots(x: &[f64], y: &[f64], f: &bbsim_core::identify::CircleFit) -> Vec<(String, LinePlot)> {
    let mut orbit = LinePlot::new("clearance: probe points and the fitted circle", "x (µm)", "y (µm)");
    orbit.equal_axes = true;
    let pts: Vec<(f64, f64)> = x.iter().zip(y).map(|(a, b)| (a * 1e6, b * 1e6)).collect();
    orbit.series.push(Series::new("points", pts, PlotColor::Palette(0)).markers_only());
    let circle: Vec<(f64, f64)> = (0..=360)
        .map(|k| f64::from(k).to_radians())
        .map(|t| ((f.centre[0] + f.radius * t.cos()) * 1e6, (f.centre[1] + f.radius * t.sin()) * 1e6))
        .collect();
    orbit.series.push(Series::new("fit", circle, PlotColor::Palette(1)));
    orbit.series.push(
        Series::new("centre", vec![(f.centre[0] * 1e6, f.centre[1] * 1e6)], PlotColor::Palette(1)).markers_only(),
    );
    let mut res =
        LinePlot::new("clearance: residuals (distance − radius)", "angle about the centre (°)", "residual (µm)");
    let r: Vec<(f64, f64)> = x
        .iter()
        .zip(y)
        .zip(&f.residuals)
        .map(|((a, b), r)| ((b - f.centre[1]).atan2(a - f.centre[0]).to_degrees().rem_euclid(360.0), r * 1e6))
        .collect();
    res.series.push(Series::new("data − fit", r, PlotColor::Palette(0)).markers_only());
    res.series.push(Series::new("0", vec![(0.0, 0.0), (360.0, 0.0)], PlotColor::Gray).dashed());
    vec![("clearance_fit".into(), orbit), ("clearance_residuals".into(), res)]
}
