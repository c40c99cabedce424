//! A probe's run-out trace against the rotor angle from a slow roll and a keyphasor (thesis
//! §4.7, Figure 24; `bbsim identify runout`), by `bbsim_core::identify::slow_roll_trace`, as a
//! `[[runout]]` table with `probe = "x"|"y"`.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use bbsim_core::identify::{slow_roll_trace, SlowRollOptions};
use bbsim_core::units::Dim;
use serde_json::json;

use super::{column_si, quantity_arg, Identified, ModelKey, Row};
use crate::analyze::Spin;
use crate::plot::{LinePlot, PlotColor, Series};
use crate::record::Record;

/// Which probe the trace is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Probe {
    X,
    Y,
}

/// What `bbsim identify runout` is given.
#[derive(Debug, Clone)]
pub struct RunoutInput {
    /// The slow-roll record (CSV with a header line, or Parquet): time, the probe's reading and
    /// the keyphasor, sampled together.
    pub record: PathBuf,
    /// The probe: the table's `probe = "x"|"y"` (the trace adds to that probe's reading only).
    pub probe: Probe,
    /// Column of the keyphasor (one pulse per revolution).
    pub keyphasor: String,
    /// Column of the probe's reading [default: x_m or y_m (any length unit), or
    /// AMB_sensor_x_m (or AMB_sensor_x with any length unit) with `amb`].
    pub column: Option<String>,
    /// The AMB whose sensor column (AMB_sensor_x_m, AMB_sensor_y_m) to read.
    pub amb: Option<String>,
    /// Time column [default: t_s]; a unit in the name (`t_ms`) is honoured.
    pub t: Option<String>,
    /// Unit of the probe column when its name does not say it, e.g. "um" (default m).
    pub length_unit: Option<String>,
    /// The station(s) the table is at (the sensor).
    pub station: Vec<String>,
    /// Spin direction, looking along −z with y up [default: the `apply` model's].
    pub spin: Option<Spin>,
    /// The rotor angle θ at a keyphasor pulse, e.g. "0 deg".
    pub keyphasor_angle: String,
    /// Angle bins per revolution (the table's points).
    pub bins: usize,
    /// Subtract the trace's mean 1× component.
    pub remove_1x: bool,
    /// The model the keys are for (`--apply MODEL`): its spin direction is the default.
    pub apply: Option<PathBuf>,
}

/// Reads the record and makes the trace (`bbsim identify runout`).
pub fn identify_runout(a: &RunoutInput) -> Result<Identified> {
    let spin_sign = match (a.spin, &a.apply) {
        (Some(Spin::Cw), _) => -1.0,
        (Some(Spin::Ccw), _) => 1.0,
        (None, Some(model)) => {
            let text = super::model_text(model)?;
            let m =
                bbsim_core::io::parse_model(&text, &model.display().to_string()).map_err(|e| anyhow::anyhow!("{e}"))?;
            m.spin_direction.sign()
        }
        (None, None) => bail!("identify runout: give --spin cw|ccw (or --apply MODEL, whose spin direction is used)"),
    };
    let rec = Record::read(&a.record)?;
    let axis = if a.probe == Probe::X { "x" } else { "y" };
    let col = match (&a.column, &a.amb) {
        (Some(c), _) => c.clone(),
        (None, Some(amb)) => {
            rec.resolve(&format!("{amb}_sensor_{axis}_m"), &format!("{amb}_sensor_{axis}"), Dim::LENGTH)
        }
        (None, None) => rec.resolve(&format!("{axis}_m"), axis, Dim::LENGTH),
    };
    let tcol = a.t.clone().unwrap_or_else(|| rec.resolve("t_s", "t", Dim::TIME));
    let t = column_si(&rec, &tcol, Dim::TIME)?;
    let trace = rec.finite_column(&col, super::clearance::length_factor(&col, a.length_unit.as_deref())?)?;
    let kp = rec.finite_column(&a.keyphasor, 1.0)?;
    let keyphasor_angle = quantity_arg("--keyphasor-angle", &a.keyphasor_angle, Dim::ANGLE)?;
    // an angle is a place on the rotor: beyond a turn either way it is a slip (and 1e300° has
    // no digits left for the bins)
    if keyphasor_angle.abs() > std::f64::consts::TAU {
        anyhow::bail!("--keyphasor-angle {}: expected an angle within ±360 deg", a.keyphasor_angle);
    }
    let options = SlowRollOptions {
        bins: a.bins,
        spin_sign,
        keyphasor_angle,
        remove_1x: a.remove_1x,
    };
    let src = a.record.display().to_string();
    let s =
        slow_roll_trace(&t, &trace, &kp, &options).with_context(|| format!("identify runout: {src}, column {col}"))?;
    let um = |v: f64| format!("{:.3} µm", v * 1e6);
    let rpm = |w: f64| w * 60.0 / std::f64::consts::TAU;
    let peak = s.offsets.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let std_rms = s.offset_std;
    let h = s.first_harmonic;
    let rows = vec![
        Row::new("revolutions", s.revolutions.to_string(), ""),
        Row::new("speed", format!("{:.1} – {:.1} r/min", rpm(s.speed_range[0]), rpm(s.speed_range[1])), ""),
        Row::new("peak |m(θ)|", um(peak), ""),
        Row::new("σ of each offset (pooled)", um(std_rms), ""),
        Row::new("1× component", format!("{} at {:.1}°", um(h.amplitude), h.phase.to_degrees()), ""),
        Row::new("1× removed", if s.removed_1x { "yes" } else { "no (slow roll: kept as run-out)" }, ""),
        Row::new("repeatability (RMS)", um(s.repeatability), ""),
        Row::new("mean removed", um(s.mean), ""),
        Row::new("missed pulses inserted", s.pulses.inserted.len().to_string(), ""),
    ];
    let deg: Vec<f64> = s.angles.iter().map(|v| v.to_degrees()).collect();
    let json = json!({
        "probe": axis,
        "column": col,
        "stations": a.station,
        "angles_deg": deg,
        "offsets_m": s.offsets,
        "offset_std_m": s.offset_std,
        "offsets_std_m": s.offsets_std,
        "repeatability_m": s.repeatability,
        "per_revolution_m": s.per_revolution,
        "revolutions": s.revolutions,
        "removed_1x": s.removed_1x,
        "first_harmonic": { "amplitude_m": h.amplitude, "phase_deg": h.phase.to_degrees() },
        "mean_removed_m": s.mean,
        "speed_rpm": [rpm(s.speed_range[0]), rpm(s.speed_range[1])],
        "spin_sign": spin_sign,
        "pulses_inserted": s.pulses.inserted.len(),
    });
    let list = |v: Vec<String>| v.join(", ");
    let stations = list(a.station.iter().map(|n| format!("\"{n}\"")).collect());
    let angles = list(deg.iter().map(|d| format!("\"{d:.2} deg\"")).collect());
    let offsets = list(s.offsets.iter().map(|m| format!("\"{:.4} um\"", m * 1e6)).collect());
    let value = format!(
        "[{{ stations = [{stations}], acts_on = \"sensor\", probe = \"{axis}\", angle = [{angles}], offset = [{offsets}] }}]"
    );
    let keys = vec![ModelKey {
        key: "runout".into(),
        value,
        comment: format!(
            "slow-roll trace of {src}, column {col}: {} revolutions in {} bins, repeatability {} RMS, ±{} (1σ) per bin; mean {}removed",
            s.revolutions,
            a.bins,
            um(s.repeatability),
            um(std_rms),
            if s.removed_1x { "and 1× " } else { "" }
        ),
    }];
    Ok(Identified { what: "runout", rows, json, keys, plots: plots(&s), warnings: s.warnings.clone() })
}

/// Each revolution's bin values and the mean trace; each revolution's deviation from it.
fn plots(s: &bbsim_core::identify::SlowRoll) -> Vec<(String, LinePlot)> {
    let nb = s.angles.len();
    let deg: Vec<f64> = s.angles.iter().map(|v| v.to_degrees()).collect();
    let mut p = LinePlot::new("run-out trace: revolutions and their mean", "rotor angle θ (°)", "offset (µm)");
    let revs: Vec<(f64, f64)> = s.revolution_offsets.iter().enumerate().map(|(i, m)| (deg[i % nb], m * 1e6)).collect();
    p.series.push(Series::new("revolutions", revs, PlotColor::Palette(0)).markers_only());
    p.series.push(Series::new(
        "trace",
        deg.iter().zip(&s.offsets).map(|(a, m)| (*a, m * 1e6)).collect(),
        PlotColor::Palette(1),
    ));
    let mut r = LinePlot::new("run-out trace: revolutions − mean", "rotor angle θ (°)", "deviation (µm)");
    let dev: Vec<(f64, f64)> =
        s.revolution_offsets.iter().enumerate().map(|(i, m)| (deg[i % nb], (m - s.offsets[i % nb]) * 1e6)).collect();
    r.series.push(Series::new("deviation", dev, PlotColor::Palette(0)).markers_only());
    r.series.push(Series::new("0", vec![(0.0, 0.0), (360.0, 0.0)], PlotColor::Gray).dashed());
    vec![("runout_fit".into(), p), ("runout_residuals".into(), r)]
}
