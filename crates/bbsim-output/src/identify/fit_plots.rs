//! The fit plot and the residual plot of a fitted curve y(x): the data as markers, the fit as a
//! line.

use crate::plot::{LinePlot, PlotColor, Series};

/// The fit plot (`STEM_fit`) and the residual plot (`STEM_residuals`) of y(x).
pub fn fit_plots(
    stem: &str,
    title: &str,
    x_label: &str,
    y_label: &str,
    points: &[(f64, f64)],
    fit: &[(f64, f64)],
) -> Vec<(String, LinePlot)> {
    let mut p = LinePlot::new(title, x_label, y_label);
    p.series.push(Series::new("data", points.to_vec(), PlotColor::Palette(0)).markers_only());
    p.series.push(Series::new("fit", fit.to_vec(), PlotColor::Palette(1)));
    let mut r = LinePlot::new(format!("{title}: residuals"), x_label, y_label);
    let resid: Vec<(f64, f64)> = points
        .iter()
        .map(|&(x, y)| {
            // the fit line's value at x by linear interpolation (the fit is sampled densely)
            let f = interpolate(fit, x);
            (x, y - f)
        })
        .collect();
    r.series.push(Series::new("data − fit", resid, PlotColor::Palette(0)).markers_only());
    r.series.push(Series::new("0", vec![(first_x(points), 0.0), (last_x(points), 0.0)], PlotColor::Gray).dashed());
    vec![(format!("{stem}_fit"), p), (format!("{stem}_residuals"), r)]
}

fn first_x(p: &[(f64, f64)]) -> f64 {
    p.iter().map(|q| q.0).fold(f64::INFINITY, f64::min)
}

fn last_x(p: &[(f64, f64)]) -> f64 {
    p.iter().map(|q| q.0).fold(f64::NEG_INFINITY, f64::max)
}

/// Linear interpolation in a curve sorted by x (clamped at its ends).
fn interpolate(curve: &[(f64, f64)], x: f64) -> f64 {
    match curve.iter().position(|p| p.0 >= x) {
        None => curve.last().map_or(0.0, |p| p.1),
        Some(0) => curve[0].1,
        Some(i) => {
            let ((x0, y0), (x1, y1)) = (curve[i - 1], curve[i]);
            if x1 == x0 {
                y1
            } else {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            }
        }
    }
}
