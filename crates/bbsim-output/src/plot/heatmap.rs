//! A heat map of a figure over two sweep axes (thesis Figures 41–57): one cell per grid
//! point, coloured on the viridis scale (perceptually uniform, readable in grey and with the
//! common colour-vision deficiencies), the value written in each cell when there is room, a
//! colour bar, and the axes as the swept values.

use std::path::Path;

use anyhow::Context;
use plotters::prelude::*;

use super::{draw_err, register_fonts, FAMILY, HEIGHT, WIDTH};

/// A heat map: `z[iy][ix]` over `x_values` × `y_values` (None: no value, e.g. a failed run).
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub value_label: String,
    pub x_values: Vec<String>,
    pub y_values: Vec<String>,
    pub z: Vec<Vec<Option<f64>>>,
}

/// Viridis at t ∈ [0, 1] (9 stops of matplotlib's table, linearly interpolated).
pub fn viridis(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.0 };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Three significant digits.
fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let d = (2 - a.log10().floor() as i32).clamp(0, 6) as usize;
    format!("{v:.d$}")
}

fn draw<DB: DrawingBackend>(
    h: &HeatMap,
    root: DrawingArea<DB, plotters::coord::Shift>,
    scale: f64,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(draw_err)?;
    let (nx, ny) = (h.x_values.len().max(1), h.y_values.len().max(1));
    let mut vals: Vec<f64> = h.z.iter().flatten().flatten().copied().filter(|v| v.is_finite()).collect();
    vals.sort_by(f64::total_cmp);
    let (lo, hi) = match (vals.first(), vals.last()) {
        (Some(a), Some(b)) => (*a, *b),
        _ => (0.0, 1.0),
    };
    // a few outliers would squash every other cell into one colour: with many cells the scale
    // stops at Tukey's far fences (quartiles ∓ 3 × the interquartile range) when they cut the
    // range by a third or more (the colour bar's label says so; the cells keep their values)
    let mut clipped = false;
    let (lo, hi) = if vals.len() >= 20 {
        let (q1, q3) = (vals[vals.len() / 4], vals[vals.len() * 3 / 4]);
        let (flo, fhi) = ((q1 - 3.0 * (q3 - q1)).max(lo), (q3 + 3.0 * (q3 - q1)).min(hi));
        if fhi > flo && (fhi - flo) < (hi - lo) * 2.0 / 3.0 {
            clipped = true;
            (flo, fhi)
        } else {
            (lo, hi)
        }
    } else {
        (lo, hi)
    };
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo - 0.5, lo + 0.5) };
    let value_label = if clipped {
        format!("{} (scale clipped at the outlier fences)", h.value_label)
    } else {
        h.value_label.clone()
    };
    let font = |s: f64| (FAMILY, s * scale).into_font();
    let (main, bar) = root.split_horizontally((root.dim_in_pixel().0 as f64 * 0.86) as u32);
    let mut chart = ChartBuilder::on(&main)
        .caption(&h.title, font(26.0))
        .margin((14.0 * scale) as i32)
        .x_label_area_size((60.0 * scale) as i32)
        .y_label_area_size((110.0 * scale) as i32)
        .build_cartesian_2d(-0.5f64..nx as f64 - 0.5, -0.5f64..ny as f64 - 0.5)
        .map_err(draw_err)?;
    // at most ~14 labels across and ~24 up: every k-th value
    let (kx, ky) = (nx.div_ceil(14).max(1), ny.div_ceil(24).max(1));
    let xv: Vec<String> =
        h.x_values.iter().enumerate().map(|(i, v)| if i % kx == 0 { v.clone() } else { String::new() }).collect();
    let yv: Vec<String> =
        h.y_values.iter().enumerate().map(|(i, v)| if i % ky == 0 { v.clone() } else { String::new() }).collect();
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(nx)
        .y_labels(ny)
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                xv.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| {
            let i = y.round();
            if (y - i).abs() < 1e-6 && i >= 0.0 {
                yv.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .x_desc(&h.x_label)
        .y_desc(&h.y_label)
        .label_style(font(16.0))
        .axis_desc_style(font(19.0))
        .draw()
        .map_err(draw_err)?;
    let (pw, ph) = chart.plotting_area().dim_in_pixel();
    let room = (pw as f64 / nx as f64) > 70.0 * scale && (ph as f64 / ny as f64) > 30.0 * scale;
    for (iy, row) in h.z.iter().enumerate() {
        for (ix, v) in row.iter().enumerate() {
            let (x0, y0, x1, y1) = (ix as f64 - 0.5, iy as f64 - 0.5, ix as f64 + 0.5, iy as f64 + 0.5);
            match v {
                Some(v) if v.is_finite() => {
                    let t = (v - lo) / (hi - lo);
                    let c = viridis(t);
                    chart
                        .draw_series(std::iter::once(Rectangle::new([(x0, y0), (x1, y1)], c.filled())))
                        .map_err(draw_err)?;
                    if room {
                        let text_colour = if t > 0.6 { BLACK } else { WHITE };
                        let style = font(17.0).color(&text_colour).pos(plotters::style::text_anchor::Pos::new(
                            plotters::style::text_anchor::HPos::Center,
                            plotters::style::text_anchor::VPos::Center,
                        ));
                        chart
                            .draw_series(std::iter::once(Text::new(short(*v), (ix as f64, iy as f64), style)))
                            .map_err(draw_err)?;
                    }
                }
                _ => {
                    // no value (a failed run): hatched grey
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            RGBColor(220, 220, 220).filled(),
                        )))
                        .map_err(draw_err)?;
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(x0, y0), (x1, y1)],
                            RGBColor(150, 150, 150),
                        )))
                        .map_err(draw_err)?;
                }
            }
        }
    }
    colour_bar(&bar, lo, hi, &value_label, 50.0 * scale, scale)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// A vertical viridis colour bar over [lo, hi] in `bar`, labelled `label` on its right; its top
/// `top` pixels below the area's. Shared by the heat maps and the full-spectrum cascade.
pub(super) fn colour_bar<DB: DrawingBackend>(
    bar: &DrawingArea<DB, plotters::coord::Shift>,
    lo: f64,
    hi: f64,
    label: &str,
    top: f64,
    scale: f64,
) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let font = |s: f64| (FAMILY, s * scale).into_font();
    let mut cb = ChartBuilder::on(bar)
        .margin_top(top as i32)
        .margin_bottom((74.0 * scale) as i32)
        .margin_right((10.0 * scale) as i32)
        .y_label_area_size(0)
        .right_y_label_area_size((80.0 * scale) as i32)
        .build_cartesian_2d(0.0f64..1.0, lo..hi)
        .map_err(draw_err)?
        .set_secondary_coord(0.0f64..1.0, lo..hi);
    cb.configure_mesh().disable_mesh().disable_x_axis().disable_y_axis().draw().map_err(draw_err)?;
    cb.configure_secondary_axes()
        .y_desc(label)
        .label_style(font(15.0))
        .axis_desc_style(font(17.0))
        .draw()
        .map_err(draw_err)?;
    let n = 100;
    cb.draw_series((0..n).map(|k| {
        let (a, b) = (lo + (hi - lo) * k as f64 / n as f64, lo + (hi - lo) * (k + 1) as f64 / n as f64);
        Rectangle::new([(0.0, a), (1.0, b)], viridis((k as f64 + 0.5) / n as f64).filled())
    }))
    .map_err(draw_err)?;
    Ok(())
}

/// Writes the heat map as PNG and SVG.
pub fn write_heatmap(h: &HeatMap, png: &Path, svg: &Path) -> anyhow::Result<()> {
    register_fonts()?;
    {
        let root = BitMapBackend::new(png, (WIDTH, HEIGHT)).into_drawing_area();
        draw(h, root, 1.0).with_context(|| format!("drawing {}", png.display()))?;
    }
    {
        let root = SVGBackend::new(svg, (WIDTH, HEIGHT)).into_drawing_area();
        draw(h, root, 1.0).with_context(|| format!("drawing {}", svg.display()))?;
    }
    Ok(())
}
