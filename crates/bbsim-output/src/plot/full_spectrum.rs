//! The full-spectrum cascade of an orbit (`full_spectrum_<bearing>.png/.svg`): signed frequency
//! across (forward, with the spin, to the right), time up, the amplitude in dB re 1 µm on the
//! viridis scale (perceptually uniform) over the 60 dB below the peak, with the running
//! speed's 1×, ½× and backward −1× lines over it and the window, overlap and resolution in the
//! subtitle.

use std::path::Path;

use anyhow::Context;
use bbsim_core::metrics::FullSpectrum;
use plotters::prelude::*;

use super::heatmap::viridis;
use super::{draw_err, register_fonts, FAMILY, HEIGHT, WIDTH};

/// The dynamic range shown, dB below the peak.
pub const RANGE_DB: f64 = 60.0;
/// Most frequency columns drawn (neighbouring bins are merged by their largest amplitude).
const MAX_COLUMNS: usize = 400;

/// A cascade to draw.
pub struct Cascade<'a> {
    pub title: String,
    pub spectrum: &'a FullSpectrum,
    /// The running speed at each segment's time, Hz (≥ 0), for the 1×, ½× and −1× lines.
    pub running_hz: Option<Vec<f64>>,
    /// The frequency range shown, ±Hz.
    pub f_max: f64,
}

impl Cascade<'_> {
    /// ±2.5× the fastest running speed (at least 20 Hz), within the Nyquist frequency; the whole
    /// band without a running speed.
    pub fn default_range(spectrum: &FullSpectrum, running_hz: Option<&[f64]>) -> f64 {
        let nyquist = 0.5 * spectrum.sample_rate;
        match running_hz.and_then(|r| r.iter().copied().filter(|v| v.is_finite()).reduce(f64::max)) {
            Some(top) if top > 0.0 => (2.5 * top).max(20.0).min(nyquist),
            _ => nyquist,
        }
    }
}

fn draw<DB: DrawingBackend>(c: &Cascade<'_>, root: DrawingArea<DB, plotters::coord::Shift>) -> anyhow::Result<()>
where
    DB::ErrorType: 'static,
{
    let s = c.spectrum;
    root.fill(&WHITE).map_err(draw_err)?;
    let font = |px: f64| (FAMILY, px).into_font();
    let (t0, t1) = match (s.times.first(), s.times.last()) {
        (Some(&a), Some(&b)) if b > a => (a, b),
        (Some(&a), _) => (a - 0.5, a + 0.5),
        _ => (0.0, 1.0),
    };
    let half_slice = if s.times.len() > 1 { 0.5 * (t1 - t0) / (s.times.len() - 1) as f64 } else { 0.5 };
    // the bins shown, merged into at most MAX_COLUMNS columns
    let shown: Vec<usize> = (0..s.frequencies.len()).filter(|&j| s.frequencies[j].abs() <= c.f_max).collect();
    let per = shown.len().div_ceil(MAX_COLUMNS).max(1);
    let columns: Vec<&[usize]> = shown.chunks(per).collect();
    let db = |a: f64| 20.0 * (a / 1e-6).max(1e-30).log10();
    let top = s.amplitude.iter().flat_map(|row| shown.iter().map(move |&j| row[j])).fold(0.0f64, f64::max);
    let (hi, lo) = (db(top).ceil(), db(top).ceil() - RANGE_DB);
    let (main, bar) = root.split_horizontally((root.dim_in_pixel().0 as f64 * 0.87) as u32);
    let (caption, body) = main.split_vertically(70);
    caption.draw(&Text::new(c.title.clone(), (20, 8), font(24.0))).map_err(draw_err)?;
    let sub = format!(
        "Hann window of {} samples ({:.3} s), {:.0} % overlap, resolution {:.2} Hz, fs {:.0} Hz; forward (with the spin) > 0",
        s.segment,
        s.segment as f64 / s.sample_rate,
        100.0 * s.overlap,
        s.resolution,
        s.sample_rate
    );
    caption.draw(&Text::new(sub, (20, 40), font(15.0))).map_err(draw_err)?;
    let fw = s.resolution * per as f64;
    let mut chart = ChartBuilder::on(&body)
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(-c.f_max..c.f_max, (t0 - half_slice)..(t1 + half_slice))
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("frequency (Hz): backward < 0 < forward")
        .y_desc("time (s)")
        .label_style(font(15.0))
        .axis_desc_style(font(18.0))
        .draw()
        .map_err(draw_err)?;
    let cells = s.times.iter().zip(&s.amplitude).flat_map(|(&t, row)| {
        columns.iter().map(move |col| {
            let a = col.iter().map(|&j| row[j]).fold(0.0f64, f64::max);
            let f = s.frequencies[col[0]];
            let colour = viridis((db(a) - lo) / (hi - lo));
            Rectangle::new(
                [(f - 0.5 * s.resolution, t - half_slice), (f - 0.5 * s.resolution + fw, t + half_slice)],
                colour.filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(draw_err)?;
    if let Some(r) = &c.running_hz {
        for (k, label, style) in [
            (1.0, "1×", ShapeStyle::from(&WHITE).stroke_width(2)),
            (0.5, "½×", ShapeStyle::from(&RGBColor(255, 170, 170)).stroke_width(2)),
            (-1.0, "−1× (backward)", ShapeStyle::from(&RGBColor(170, 200, 255)).stroke_width(2)),
        ] {
            let line: Vec<(f64, f64)> =
                s.times.iter().zip(r).filter(|(_, f)| f.is_finite()).map(|(&t, &f)| (k * f, t)).collect();
            chart
                .draw_series(DashedLineSeries::new(line, 8, 5, style))
                .map_err(draw_err)?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(font(15.0))
            .position(SeriesLabelPosition::UpperLeft)
            .draw()
            .map_err(draw_err)?;
    }
    super::heatmap::colour_bar(&bar, lo, hi, "amplitude (dB re 1 µm)", 90.0, 1.0)?;
    root.present().map_err(draw_err)?;
    Ok(())
}

/// Writes the cascade as PNG and SVG.
pub fn write_cascade(c: &Cascade<'_>, png: &Path, svg: &Path) -> anyhow::Result<()> {
    register_fonts()?;
    {
        let root = BitMapBackend::new(png, (WIDTH, HEIGHT)).into_drawing_area();
        draw(c, root).with_context(|| format!("drawing {}", png.display()))?;
    }
    {
        let root = SVGBackend::new(svg, (WIDTH, HEIGHT)).into_drawing_area();
        draw(c, root).with_context(|| format!("drawing {}", svg.display()))?;
    }
    Ok(())
}
