//! The calibration's plots: each observation's residual (in tolerances) at the start and at
//! the fit, and the sensitivity heat map (tolerances per unit of each parameter's range).

use std::path::PathBuf;

use anyhow::Result;

use super::{Calibrated, Calibration};
use crate::plot::heatmap::{write_heatmap, HeatMap};
use crate::plot::{write_line_plot, LinePlot, PlotColor, Series};

pub fn write(cal: &Calibration, r: &Calibrated) -> Result<Vec<PathBuf>> {
    let s = &cal.spec;
    let o = &r.outcome;
    let (m, n) = (s.observations.len(), s.parameters.len());
    let mut plot = LinePlot::new(
        format!(
            "{}: residuals (1 … {m}: {})",
            s.name,
            s.observations.iter().map(|o| o.name.as_str()).collect::<Vec<_>>().join(", ")
        ),
        "Observation",
        "Residual (tolerances)",
    );
    let pts = |r: &[f64]| -> Vec<(f64, f64)> { r.iter().enumerate().map(|(i, v)| ((i + 1) as f64, *v)).collect() };
    let band = |y: f64| Series::new("", vec![(0.5, y), (m as f64 + 0.5, y)], PlotColor::Gray).dotted();
    plot.series.push(band(1.0));
    plot.series.push(band(-1.0));
    plot.series.push(Series::new("", vec![(0.5, 0.0), (m as f64 + 0.5, 0.0)], PlotColor::Gray));
    plot.series.push(Series::new("start", pts(&o.start_residuals), PlotColor::Palette(1)).markers_only());
    plot.series.push(Series::new("fitted", pts(&o.residuals), PlotColor::Palette(0)).markers_only());
    plot.x_range = Some((0.5, m as f64 + 0.5));
    let (png, svg) = (cal.out.join("residuals.png"), cal.out.join("residuals.svg"));
    write_line_plot(&plot, &png, &svg)?;
    let h = HeatMap {
        title: format!("{}: sensitivity (tolerances per unit range)", s.name),
        x_label: "Parameter".into(),
        y_label: "Observation".into(),
        value_label: "∂r/∂u".into(),
        x_values: s.parameters.iter().map(|p| p.name.clone()).collect(),
        y_values: s.observations.iter().map(|o| o.name.clone()).collect(),
        z: (0..m).map(|i| (0..n).map(|j| Some(o.jacobian[i * n + j]).filter(|v| v.is_finite())).collect()).collect(),
    };
    let (hpng, hsvg) = (cal.out.join("sensitivity.png"), cal.out.join("sensitivity.svg"));
    write_heatmap(&h, &hpng, &hsvg)?;
    Ok(vec![png, svg, hpng, hsvg])
}
