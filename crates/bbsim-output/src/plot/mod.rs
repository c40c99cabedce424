//! Plots written as PNG and SVG files: a small line-plot API ([`LinePlot`], for time series,
//! orbits, speed curves …) and the Campbell diagram ([`campbell`]).
//!
//! Plotters serves as rasteriser and SVG writer only; the layout is done here so that it
//! stays under control: tick labels are measured before the axes are placed, the legend
//! goes into a corner of the axes that no data passes through (else outside, to the right),
//! and annotations are placed where they overlap neither each other nor the legend. Text is
//! drawn with DejaVu Sans embedded in the binary, so a plot renders the same on any machine,
//! fonts installed or not. Both files are drawn at twice their nominal size: the PNG is then
//! averaged down (which anti-aliases plotters' lines) and the SVG is given its nominal size
//! with a viewBox (half-pixel precision).

pub mod campbell;
pub mod full_spectrum;
pub mod heatmap;

use std::path::Path;
use std::sync::OnceLock;

use ab_glyph::{Font, FontRef, PxScale, ScaleFont};
use anyhow::{anyhow, Context};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{FontFamily, FontStyle, FontTransform, RGBAColor};

/// Size of the PNG in pixels (and the nominal size of the SVG).
pub const WIDTH: u32 = 1200;
/// See [`WIDTH`].
pub const HEIGHT: u32 = 800;

/// Supersampling: everything is drawn at this multiple of the nominal size.
const SS: u32 = 2;

/// Font family name under which the embedded font is registered; in the SVG it is the CSS
/// font list, so viewers use DejaVu Sans when they have it and their sans-serif otherwise.
const FAMILY: &str = "DejaVu Sans, sans-serif";

/// DejaVu Sans 2.37 (Bitstream Vera license, see assets/DejaVuSans-LICENSE.txt).
static FONT_TTF: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The embedded font for ab_glyph.
fn glyph_font() -> &'static FontRef<'static> {
    static FONT: OnceLock<FontRef<'static>> = OnceLock::new();
    FONT.get_or_init(|| FontRef::try_from_slice(FONT_TTF).expect("the embedded font is checked by register_fonts"))
}

/// The ab_glyph scale of `em` pixels per em.
fn px_scale(font: &FontRef, em: f64) -> PxScale {
    let upem = font.units_per_em().unwrap_or(2048.0);
    PxScale::from((em as f32) * font.height_unscaled() / upem)
}

/// Registers the embedded font with plotters (once per process).
fn register_fonts() -> anyhow::Result<()> {
    static OK: OnceLock<bool> = OnceLock::new();
    let ok = *OK.get_or_init(|| {
        let a = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT_TTF).is_ok();
        // plotters' own default family, for any text drawn without an explicit family
        let b = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT_TTF).is_ok();
        a && b && FontRef::try_from_slice(FONT_TTF).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(anyhow!("the embedded font could not be loaded"))
    }
}

/// Colour of a series.
///
/// `Palette(i)` is the i-th colour (modulo 7) of the Okabe–Ito palette, which stays
/// distinguishable with the common colour-vision deficiencies: 0 blue, 1 vermillion,
/// 2 bluish green, 3 reddish purple, 4 sky blue, 5 orange, 6 yellow.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotColor {
    Palette(usize),
    Black,
    Gray,
    /// Any colour (a colour map's, e.g. [`heatmap::viridis`] for time).
    Rgb(u8, u8, u8),
}

const PALETTE: [(u8, u8, u8); 7] =
    [(0, 114, 178), (213, 94, 0), (0, 158, 115), (204, 121, 167), (86, 180, 233), (230, 159, 0), (240, 228, 66)];

impl PlotColor {
    /// Number of distinct palette colours.
    pub const PALETTE_LEN: usize = PALETTE.len();

    /// The colour as 8-bit RGB.
    pub fn rgb(self) -> (u8, u8, u8) {
        match self {
            PlotColor::Palette(i) => PALETTE[i % PALETTE.len()],
            PlotColor::Black => (0, 0, 0),
            PlotColor::Gray => (120, 120, 120),
            PlotColor::Rgb(r, g, b) => (r, g, b),
        }
    }

    fn rgba(self, alpha: f64) -> RGBAColor {
        let (r, g, b) = self.rgb();
        RGBColor(r, g, b).mix(alpha)
    }
}

/// How a series' points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineStyle {
    Solid,
    Dashed,
    Dotted,
    /// Not joined (markers only, if `markers` is set).
    None,
}

/// One data series.
///
/// Points that are NaN or infinite are skipped and break the line. A series with an empty
/// `label` has no legend entry; a series with a label and no points is a legend entry only
/// (a key such as "dashed = backward whirl").
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: PlotColor,
    pub line: LineStyle,
    /// Draw a marker at each point.
    pub markers: bool,
}

impl Series {
    /// A solid line without markers.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>, color: PlotColor) -> Series {
        Series { label: label.into(), points, color, line: LineStyle::Solid, markers: false }
    }
    /// A legend entry without data.
    pub fn key(label: impl Into<String>, color: PlotColor) -> Series {
        Series::new(label, Vec::new(), color)
    }
    pub fn dashed(mut self) -> Series {
        self.line = LineStyle::Dashed;
        self
    }
    pub fn dotted(mut self) -> Series {
        self.line = LineStyle::Dotted;
        self
    }
    #[allow(dead_code)] // for the coming time-series plots
    pub fn with_markers(mut self) -> Series {
        self.markers = true;
        self
    }
    /// Markers, no line.
    pub fn markers_only(mut self) -> Series {
        self.line = LineStyle::None;
        self.markers = true;
        self
    }
}

/// A text label attached to a data point (e.g. the speed of a critical speed marker). It is
/// placed next to the point where it overlaps no other label, the legend nor (if possible)
/// any line; one that cannot be placed without overlapping another label is left out.
#[derive(Debug, Clone, PartialEq)]
pub struct Annotation {
    pub at: (f64, f64),
    pub text: String,
}

/// A 2-D line plot. Units belong in the axis labels, e.g. "Time (s)".
#[derive(Debug, Clone, PartialEq)]
pub struct LinePlot {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    /// Drawn in order (later on top); markers are drawn above all lines.
    pub series: Vec<Series>,
    /// Axis ranges; `None`: the data (with circles and annotations) plus a 5 % margin.
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// Same length for one unit on both axes (orbits: a circle looks round). The given or
    /// automatic ranges are widened about their centres as needed.
    pub equal_axes: bool,
    /// Circles (centre, radius) in data units, drawn in grey: e.g. a clearance circle.
    pub circles: Vec<((f64, f64), f64)>,
    pub annotations: Vec<Annotation>,
    /// Draw a legend of the labelled series.
    pub legend: bool,
}

impl LinePlot {
    /// An empty plot with a legend and automatic ranges.
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> LinePlot {
        LinePlot {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            x_range: None,
            y_range: None,
            equal_axes: false,
            circles: Vec::new(),
            annotations: Vec::new(),
            legend: true,
        }
    }
}

/// A time series (x increasing over [x0, x1]) reduced, as it streams in, to what `columns`
/// pixel columns can show: per column the first, lowest, highest and last point, in their
/// order. The line drawn through them covers the same pixels as the full series (every
/// column's extremes are kept, and consecutive columns are joined by their last and first
/// points), with at most 4 points per column however long the record: a 1-sample force peak
/// between two plotted samples is not lost.
#[derive(Debug, Clone)]
pub struct PixelDecimator {
    x0: f64,
    x1: f64,
    columns: usize,
    col: Option<usize>,
    // (order, point) of the column in progress: first, lowest, highest, last
    cur: [(usize, (f64, f64)); 4],
    n: usize,
    out: Vec<(f64, f64)>,
}

impl PixelDecimator {
    pub fn new(x0: f64, x1: f64, columns: usize) -> Self {
        PixelDecimator { x0, x1, columns: columns.max(1), col: None, cur: [(0, (0.0, 0.0)); 4], n: 0, out: Vec::new() }
    }

    fn column(&self, x: f64) -> usize {
        let f = if self.x1 > self.x0 { (x - self.x0) / (self.x1 - self.x0) } else { 0.0 };
        ((f * self.columns as f64).floor().max(0.0) as usize).min(self.columns - 1)
    }

    fn flush(&mut self) {
        if self.col.is_none() {
            return;
        }
        let mut keep = self.cur;
        keep.sort_by_key(|k| k.0);
        let mut prev = usize::MAX;
        for (i, p) in keep {
            if i != prev {
                self.out.push(p);
                prev = i;
            }
        }
    }

    /// Adds a point; a non-finite one is kept as is (it breaks the line).
    pub fn push(&mut self, p: (f64, f64)) {
        self.n += 1;
        if !(p.0.is_finite() && p.1.is_finite()) {
            self.flush();
            self.col = None;
            self.out.push(p);
            return;
        }
        let c = self.column(p.0);
        let e = (self.n, p);
        if self.col != Some(c) {
            self.flush();
            self.col = Some(c);
            self.cur = [e; 4];
            return;
        }
        if p.1 < self.cur[1].1 .1 {
            self.cur[1] = e;
        }
        if p.1 > self.cur[2].1 .1 {
            self.cur[2] = e;
        }
        self.cur[3] = e;
    }

    /// The points to draw.
    pub fn finish(mut self) -> Vec<(f64, f64)> {
        self.flush();
        self.out
    }
}

/// Writes the plot as a [`WIDTH`]×[`HEIGHT`] PNG and as an SVG (text as `<text>` elements in
/// DejaVu Sans / sans-serif). Never panics on odd data: empty series, single points,
/// constant values, NaN and infinities all give a valid plot.
pub fn write_line_plot(plot: &LinePlot, png_path: &Path, svg_path: &Path) -> anyhow::Result<()> {
    write_png_plot(plot, png_path)?;
    write_svg_plot(plot, svg_path)
}

/// The PNG half of [`write_line_plot`].
pub fn write_png_plot(plot: &LinePlot, png_path: &Path) -> anyhow::Result<()> {
    let png = render_png(plot)?;
    image::save_buffer_with_format(png_path, &png, WIDTH, HEIGHT, image::ColorType::Rgb8, image::ImageFormat::Png)
        .with_context(|| format!("cannot write {}", png_path.display()))
}

/// The SVG half of [`write_line_plot`].
pub fn write_svg_plot(plot: &LinePlot, svg_path: &Path) -> anyhow::Result<()> {
    let svg = render_svg(plot)?;
    std::fs::write(svg_path, svg).with_context(|| format!("cannot write {}", svg_path.display()))
}

/// The plot as RGB8 pixels, [`WIDTH`]×[`HEIGHT`], row-major.
pub fn render_png(plot: &LinePlot) -> anyhow::Result<Vec<u8>> {
    render_png_with(|area, s| render(plot, area, s, false))
}

/// Pixels of what `draw(area, scale)` draws at [`SS`]× on a [`WIDTH`]×[`HEIGHT`] canvas,
/// box-filtered down.
fn render_png_with(
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>, f64) -> anyhow::Result<()>,
) -> anyhow::Result<Vec<u8>> {
    register_fonts()?;
    let (w, h) = (WIDTH * SS, HEIGHT * SS);
    let mut big = vec![255u8; (w * h * 3) as usize];
    {
        let area = BitMapBackend::with_buffer(&mut big, (w, h)).into_drawing_area();
        draw(&area, SS as f64)?;
        area.present().map_err(draw_err)?;
    }
    // box filter SS×SS → 1 pixel
    let (w, n) = (w as usize, SS as usize);
    let mut out = vec![0u8; (WIDTH * HEIGHT * 3) as usize];
    for y in 0..HEIGHT as usize {
        for x in 0..WIDTH as usize {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..n {
                    for dx in 0..n {
                        sum += big[((y * n + dy) * w + x * n + dx) * 3 + c] as u32;
                    }
                }
                out[(y * WIDTH as usize + x) * 3 + c] = ((sum + (n * n / 2) as u32) / (n * n) as u32) as u8;
            }
        }
    }
    Ok(out)
}

/// The plot as an SVG document.
pub fn render_svg(plot: &LinePlot) -> anyhow::Result<String> {
    render_svg_with(|area, s| render(plot, area, s, true))
}

/// The SVG document of what `draw(area, scale)` draws at [`SS`]×, shown at the nominal size.
fn render_svg_with(
    draw: impl FnOnce(&DrawingArea<SVGBackend<'_>, Shift>, f64) -> anyhow::Result<()>,
) -> anyhow::Result<String> {
    register_fonts()?;
    let (w, h) = (WIDTH * SS, HEIGHT * SS);
    let mut buf = String::new();
    {
        let area = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
        draw(&area, SS as f64)?;
        area.present().map_err(draw_err)?;
    }
    // drawn at SS× for sub-pixel coordinates; shown at the nominal size through the viewBox
    Ok(buf.replacen(&format!("width=\"{w}\" height=\"{h}\""), &format!("width=\"{WIDTH}\" height=\"{HEIGHT}\""), 1))
}

/// Text and line sizes of a small multiple's panel against a full plot's.
pub const PANEL_SCALE: f64 = 0.6;

/// Small multiples: `plots` in a grid `columns` across, each panel at [`PANEL_SCALE`] of a full
/// plot's text and line sizes, as PNG.
pub fn write_grid_png(plots: &[LinePlot], columns: usize, png_path: &Path) -> anyhow::Result<()> {
    let px = render_png_with(|area, s| render_grid(plots, columns, area, s, false))?;
    image::save_buffer_with_format(png_path, &px, WIDTH, HEIGHT, image::ColorType::Rgb8, image::ImageFormat::Png)
        .with_context(|| format!("cannot write {}", png_path.display()))
}

/// The SVG of [`write_grid_png`].
pub fn write_grid_svg(plots: &[LinePlot], columns: usize, svg_path: &Path) -> anyhow::Result<()> {
    let svg = render_svg_with(|area, s| render_grid(plots, columns, area, s, true))?;
    std::fs::write(svg_path, svg).with_context(|| format!("cannot write {}", svg_path.display()))
}

fn render_grid<DB: DrawingBackend>(
    plots: &[LinePlot],
    columns: usize,
    area: &DrawingArea<DB, Shift>,
    s: f64,
    svg: bool,
) -> anyhow::Result<()> {
    let columns = columns.max(1);
    let rows = plots.len().div_ceil(columns).max(1);
    area.fill(&WHITE).map_err(draw_err)?;
    for (panel, plot) in area.split_evenly((rows, columns)).iter().zip(plots) {
        render(plot, panel, s * PANEL_SCALE, svg)?;
    }
    Ok(())
}

fn draw_err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("drawing the plot failed: {e}")
}

// ---------------------------------------------------------------------------------------
// Sizes at the nominal scale, in pixels.

const MARGIN: f64 = 18.0;
const TITLE_SIZE: f64 = 33.0;
const LABEL_SIZE: f64 = 26.0;
const TICK_SIZE: f64 = 22.0;
const LEGEND_SIZE: f64 = 22.0;
const ANNOT_SIZE: f64 = 20.0;
const TICK_LEN: f64 = 6.0;
const GAP: f64 = 8.0;
const LINE_W: f64 = 2.0;
const MARKER_R: f64 = 4.5;
const LEGEND_SAMPLE: f64 = 44.0;

type P = (f64, f64);

/// A pixel rectangle, x0 < x1, y0 < y1.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}

impl Rect {
    fn grow(self, d: f64) -> Rect {
        Rect { x0: self.x0 - d, y0: self.y0 - d, x1: self.x1 + d, y1: self.y1 + d }
    }
    fn overlaps(&self, o: &Rect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    fn contains(&self, p: P) -> bool {
        p.0 >= self.x0 && p.0 <= self.x1 && p.1 >= self.y0 && p.1 <= self.y1
    }
    fn inside(&self, o: &Rect) -> bool {
        self.x0 >= o.x0 && self.x1 <= o.x1 && self.y0 >= o.y0 && self.y1 <= o.y1
    }
}

/// Liang–Barsky: the part of segment a–b inside r, with flags (start clipped, end clipped).
/// A clipped end is computed on its edge from the nearer end of the segment, which keeps it
/// accurate when the other end is very far away.
fn clip(a: P, b: P, r: &Rect) -> Option<(P, P, bool, bool)> {
    // with both ends this far (pixels) the segment's position near the plot is lost in rounding
    const FAR: f64 = 1e15;
    if a.0.abs().max(a.1.abs()) > FAR && b.0.abs().max(b.1.abs()) > FAR {
        return None;
    }
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    let (mut e0, mut e1) = (None, None);
    for (i, (p, q)) in
        [(-dx, a.0 - r.x0), (dx, r.x1 - a.0), (-dy, a.1 - r.y0), (dy, r.y1 - a.1)].into_iter().enumerate()
    {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                if t > t1 {
                    return None;
                }
                if t > t0 {
                    (t0, e0) = (t, Some(i));
                }
            } else {
                if t < t0 {
                    return None;
                }
                if t < t1 {
                    (t1, e1) = (t, Some(i));
                }
            }
        }
    }
    if t0.is_nan() || t1.is_nan() || t0 > t1 {
        return None;
    }
    let on_edge = |e: Option<usize>, t: f64, end: P| -> P {
        let Some(i) = e else { return end };
        let base = if t < 0.5 { a } else { b };
        let p = match i {
            0 | 1 => {
                let c = if i == 0 { r.x0 } else { r.x1 };
                (c, base.1 + (c - base.0) * (dy / dx))
            }
            _ => {
                let c = if i == 2 { r.y0 } else { r.y1 };
                (base.0 + (c - base.1) * (dx / dy), c)
            }
        };
        (p.0.clamp(r.x0, r.x1), p.1.clamp(r.y0, r.y1))
    };
    Some((on_edge(e0, t0, a), on_edge(e1, t1, b), e0.is_some(), e1.is_some()))
}

/// A run of pixel points that a line would not show (a single point, or all within a pixel):
/// it gets a marker instead.
fn collapsed(px: &[P]) -> bool {
    px.iter().all(|p| (p.0 - px[0].0).abs() < 1.0 && (p.1 - px[0].1).abs() < 1.0)
}

/// Maximal runs of consecutive finite points.
fn finite_runs(points: &[P]) -> Vec<Vec<P>> {
    let mut out = Vec::new();
    let mut cur = Vec::new();
    for &p in points {
        if p.0.is_finite() && p.1.is_finite() {
            cur.push(p);
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Pixel polylines of a run of pixel points, clipped to r. Non-finite pixels break the line.
fn clip_polyline(points: &[P], r: &Rect) -> Vec<Vec<P>> {
    let mut out = Vec::new();
    let mut cur: Vec<P> = Vec::new();
    for w in points.windows(2) {
        let ok = w[0].0.is_finite() && w[0].1.is_finite() && w[1].0.is_finite() && w[1].1.is_finite();
        match if ok { clip(w[0], w[1], r) } else { None } {
            None => {
                if cur.len() > 1 {
                    out.push(std::mem::take(&mut cur));
                }
                cur.clear();
            }
            Some((a, b, start_clipped, end_clipped)) => {
                if cur.is_empty() || start_clipped {
                    if cur.len() > 1 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    cur.push(a);
                }
                cur.push(b);
                if end_clipped {
                    out.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if cur.len() > 1 {
        out.push(cur);
    }
    out
}

/// A valid, non-empty range.
fn sanitize(r: (f64, f64)) -> (f64, f64) {
    let (mut lo, mut hi) = r;
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    if hi < lo {
        std::mem::swap(&mut lo, &mut hi);
    }
    let (lo, hi) = (lo.clamp(-1e300, 1e300), hi.clamp(-1e300, 1e300));
    let mag = lo.abs().max(hi.abs());
    if hi - lo <= mag * 1e-9 || hi - lo < 1e-300 {
        let mid = 0.5 * (lo + hi);
        let d = if mid.abs() < 1e-300 { 1.0 } else { mid.abs() * 0.1 };
        return (mid - d, mid + d);
    }
    (lo, hi)
}

/// Range of the finite values with a 5 % margin each side; `None` without any.
fn auto_range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    let (lo, hi) = sanitize((lo, hi));
    let m = 0.05 * (hi - lo);
    if (lo - m).is_finite() && (hi + m).is_finite() {
        Some((lo - m, hi + m))
    } else {
        Some((lo, hi))
    }
}

/// "Nice" ticks (1, 2, 5 × 10ⁿ) in [lo, hi], about `target` of them; and the step.
fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let raw = (hi - lo) / target.max(1) as f64;
    if raw.is_nan() || raw <= 0.0 || !raw.is_finite() {
        return (vec![], 1.0);
    }
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].iter().map(|m| m * mag).find(|s| *s >= raw * (1.0 - 1e-9)).unwrap_or(10.0 * mag);
    let (k0, k1) = ((lo / step - 1e-9).ceil(), (hi / step + 1e-9).floor());
    if !k0.is_finite() || !k1.is_finite() || k1 - k0 >= 1000.0 {
        return (vec![], step);
    }
    let ticks = (0..=(k1 - k0).max(-1.0) as i64)
        .map(|i| (k0 + i as f64) * step)
        .map(|v| if v.abs() < step * 1e-9 { 0.0 } else { v })
        .collect();
    (ticks, step)
}

fn superscript(n: i32) -> String {
    const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(SUP[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// Labels of ticks with the given step: as many decimals as the step needs, and
/// a×10ⁿ for very large or very small values. Negative numbers get a proper minus sign.
fn tick_labels(ticks: &[f64], step: f64) -> Vec<String> {
    let amax = ticks.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let e_step = step.log10().floor() as i32;
    let sci = amax >= 1e6 || (amax > 0.0 && amax < 1e-3);
    ticks
        .iter()
        .map(|&v| {
            let s = if v == 0.0 && sci {
                "0".to_string()
            } else if sci {
                let e = amax.log10().floor() as i32;
                let d = (e - e_step).clamp(0, 8) as usize;
                format!("{:.*}×10{}", d, v / 10f64.powi(e), superscript(e))
            } else {
                format!("{:.*}", (-e_step).clamp(0, 12) as usize, v)
            };
            s.replace('-', "−")
        })
        .collect()
}

/// Where the axes are and what they show, in pixels of the drawing.
struct Frame {
    r: Rect,
    xr: (f64, f64),
    yr: (f64, f64),
    xticks: Vec<f64>,
    xlabels: Vec<String>,
    yticks: Vec<f64>,
    ylabels: Vec<String>,
}

impl Frame {
    fn map(&self, p: P) -> P {
        (
            self.r.x0 + (p.0 - self.xr.0) / (self.xr.1 - self.xr.0) * (self.r.x1 - self.r.x0),
            self.r.y1 - (p.1 - self.yr.0) / (self.yr.1 - self.yr.0) * (self.r.y1 - self.r.y0),
        )
    }
}

/// Drawing primitives at scale `s` on a plotters drawing area.
struct Canvas<'a, DB: DrawingBackend> {
    area: &'a DrawingArea<DB, Shift>,
    s: f64,
    svg: bool,
    w: f64,
    h: f64,
}

impl<DB: DrawingBackend> Canvas<'_, DB> {
    fn font(&self, size: f64) -> FontDesc<'static> {
        FontDesc::new(FontFamily::Name(FAMILY), size * self.s, FontStyle::Normal)
    }

    /// Pixels per em at a plotters font size (as the SVG backend writes it: size / 1.24).
    fn em(&self, size: f64) -> f64 {
        size * self.s / 1.24
    }

    /// Width of a text in pixels of the drawing (advances and kerning of the embedded font,
    /// which is also what an SVG viewer with DejaVu Sans lays out).
    fn text_w(&self, text: &str, size: f64) -> f64 {
        let font = glyph_font();
        let sf = font.as_scaled(px_scale(font, self.em(size)));
        let mut w = 0.0f32;
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                w += sf.kern(p, id);
            }
            w += sf.h_advance(id);
            prev = Some(id);
        }
        w as f64
    }

    /// Height of the box a line of text occupies (ascenders to descenders).
    fn text_h(&self, size: f64) -> f64 {
        1.16 * self.em(size)
    }

    /// Text whose capital letters are centred on `at` vertically (or, rotated to read
    /// upwards, horizontally), anchored left/centre/right by `h`.
    ///
    /// The SVG gets a `<text>` element; in the bitmap the glyphs are rasterised here with
    /// ab_glyph at sub-pixel positions (plotters' own bitmap text drops the side bearings,
    /// which makes letter spacing uneven).
    fn text(&self, text: &str, size: f64, at: P, h: HPos, rotated: bool, color: RGBAColor) -> anyhow::Result<()> {
        if text.is_empty() {
            return Ok(());
        }
        let em = self.em(size);
        if self.svg {
            // the SVG backend puts the baseline 0.76 em below a top anchor; capitals are 0.729 em
            let cap_mid = (0.76 - 0.3645) * em;
            let mut font = self.font(size);
            let pos = if rotated {
                font = font.transform(FontTransform::Rotate270);
                (at.0 - cap_mid, at.1)
            } else {
                (at.0, at.1 - cap_mid)
            };
            let style = font.color(&color).pos(Pos::new(h, VPos::Top));
            return self.area.draw_text(text, &style, (pos.0.round() as i32, pos.1.round() as i32)).map_err(draw_err);
        }
        let font = glyph_font();
        let scale = px_scale(font, em);
        let sf = font.as_scaled(scale);
        let w = self.text_w(text, size);
        // text frame: u along the baseline from the anchor, v downwards, baseline at v = 0
        let mut pen = match h {
            HPos::Left => 0.0,
            HPos::Center => -0.5 * w,
            HPos::Right => -w,
        } as f32;
        let base = 0.3645 * em; // baseline below the middle of the capitals
        let to_canvas =
            |u: f64, v: f64| if rotated { (at.0 + base + v, at.1 - u) } else { (at.0 + u, at.1 + base + v) };
        let mut pixels: Vec<((i32, i32), f32)> = Vec::new();
        let mut prev = None;
        for c in text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += sf.kern(p, id);
            }
            prev = Some(id);
            if let Some(og) = font.outline_glyph(id.with_scale_and_position(scale, ab_glyph::point(pen, 0.0))) {
                let bb = og.px_bounds();
                og.draw(|x, y, cov| {
                    if cov > 0.0 {
                        let (cx, cy) = to_canvas((bb.min.x + x as f32) as f64, (bb.min.y + y as f32) as f64);
                        pixels.push(((cx.round() as i32, cy.round() as i32), cov.min(1.0)));
                    }
                });
            }
            pen += sf.h_advance(id);
        }
        for (p, cov) in pixels {
            let c = RGBAColor(color.0, color.1, color.2, color.3 * cov as f64);
            self.area.draw_pixel(p, &c).map_err(draw_err)?;
        }
        Ok(())
    }

    fn line(&self, pts: &[P], color: RGBAColor, width: f64, style: LineStyle) -> anyhow::Result<()> {
        let mut ip: Vec<(i32, i32)> = Vec::with_capacity(pts.len());
        for p in pts {
            let q = (p.0.round() as i32, p.1.round() as i32);
            if ip.last() != Some(&q) {
                ip.push(q);
            }
        }
        if ip.len() < 2 {
            return Ok(());
        }
        let st = ShapeStyle { color, filled: false, stroke_width: (width * self.s).round().max(1.0) as u32 };
        let s = self.s;
        let r = match style {
            LineStyle::None => Ok(()),
            LineStyle::Solid if !self.svg && st.stroke_width > 1 && color.3 >= 1.0 => {
                self.thick_line(&ip, color, st.stroke_width)
            }
            LineStyle::Solid => {
                // a thick path is filled as one polygon with mitred joins, whose spikes at sharp
                // reversals (a noisy force record) reach far outside the frame: break the path
                // at every turn sharper than 120°
                let mut start = 0;
                for i in 1..ip.len() - 1 {
                    let (a, b) = (
                        (ip[i].0 - ip[i - 1].0, ip[i].1 - ip[i - 1].1),
                        (ip[i + 1].0 - ip[i].0, ip[i + 1].1 - ip[i].1),
                    );
                    let dot = (a.0 * b.0 + a.1 * b.1) as f64;
                    let norms = (((a.0 * a.0 + a.1 * a.1) as f64) * ((b.0 * b.0 + b.1 * b.1) as f64)).sqrt();
                    if dot < -0.5 * norms {
                        self.area.draw(&PathElement::new(ip[start..=i].to_vec(), st)).map_err(draw_err)?;
                        start = i;
                    }
                }
                self.area.draw(&PathElement::new(ip[start..].to_vec(), st))
            }
            LineStyle::Dashed => self.area.draw(&DashedPathElement::new(ip, (9.0 * s) as i32, (6.0 * s) as i32, st)),
            LineStyle::Dotted => self.area.draw(&DashedPathElement::new(ip, (2.0 * s) as i32, (4.0 * s) as i32, st)),
        };
        r.map_err(draw_err)
    }

    /// An opaque polyline `w` pixels wide on a bitmap: each segment filled as its rectangle
    /// (the segment widened by w/2 on each side), row by row as horizontal spans, and a w×w
    /// square at each vertex for the joins. plotters fills a thick path as one polygon, pixel
    /// by pixel: 4.4 of the 16.1 G instructions of the default `bbsim run` (callgrind), most of
    /// its plots' cost (issue 23). The pixels differ from the polygon's only at the joins
    /// (square, not mitred), which the box filter of [`SS`]× smooths.
    fn thick_line(
        &self,
        ip: &[(i32, i32)],
        color: RGBAColor,
        w: u32,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        let fill = ShapeStyle { color, filled: true, stroke_width: 1 };
        let half = 0.5 * w as f64;
        // `ip` has no two equal points in a row: every segment has a length
        for seg in ip.windows(2) {
            let (a, b) = ((seg[0].0 as f64, seg[0].1 as f64), (seg[1].0 as f64, seg[1].1 as f64));
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dy);
            let (nx, ny) = (-dy / len * half, dx / len * half);
            let quad = [(a.0 + nx, a.1 + ny), (b.0 + nx, b.1 + ny), (b.0 - nx, b.1 - ny), (a.0 - nx, a.1 - ny)];
            let (y0, y1) =
                quad.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
            for y in y0.round() as i32..y1.round() as i32 {
                // the span of the row's centre line inside the (convex) quad
                let yc = y as f64 + 0.5;
                let (mut xl, mut xr) = (f64::INFINITY, f64::NEG_INFINITY);
                for k in 0..4 {
                    let (p, q) = (quad[k], quad[(k + 1) % 4]);
                    if (p.1 <= yc) != (q.1 <= yc) {
                        let x = p.0 + (yc - p.1) / (q.1 - p.1) * (q.0 - p.0);
                        (xl, xr) = (xl.min(x), xr.max(x));
                    }
                }
                // the pixels whose centres are inside: [l, r) (a filled rectangle's far corner is
                // exclusive)
                let (l, r) = (xl.round() as i32, xr.round() as i32);
                if r > l {
                    self.area.draw(&Rectangle::new([(l, y), (r, y + 1)], fill))?;
                }
            }
        }
        let (lo, hi) = (-((w as i32 - 1) / 2), w as i32 / 2);
        for &(x, y) in ip {
            self.area.draw(&Rectangle::new([(x + lo, y + lo), (x + hi + 1, y + hi + 1)], fill))?;
        }
        Ok(())
    }

    fn rect(&self, r: Rect, color: RGBAColor, filled: bool, width: f64) -> anyhow::Result<()> {
        let st = ShapeStyle { color, filled, stroke_width: (width * self.s).round().max(1.0) as u32 };
        let (a, b) = ((r.x0.round() as i32, r.y0.round() as i32), (r.x1.round() as i32, r.y1.round() as i32));
        self.area.draw(&Rectangle::new([a, b], st)).map_err(draw_err)
    }

    fn marker(&self, at: P, color: RGBAColor) -> anyhow::Result<()> {
        let c = (at.0.round() as i32, at.1.round() as i32);
        let white = ShapeStyle { color: WHITE.to_rgba(), filled: true, stroke_width: 1 };
        let fill = ShapeStyle { color, filled: true, stroke_width: 1 };
        self.area.draw(&Circle::new(c, ((MARKER_R + 1.5) * self.s).round() as i32, white)).map_err(draw_err)?;
        self.area.draw(&Circle::new(c, (MARKER_R * self.s).round() as i32, fill)).map_err(draw_err)
    }
}

/// Polyline of a circle in data units.
fn circle_points(c: P, r: f64) -> Vec<P> {
    (0..=180).map(|i| i as f64 * std::f64::consts::PI / 90.0).map(|t| (c.0 + r * t.cos(), c.1 + r * t.sin())).collect()
}

fn valid_circles(plot: &LinePlot) -> impl Iterator<Item = (P, f64)> + '_ {
    plot.circles.iter().copied().filter(|(c, r)| c.0.is_finite() && c.1.is_finite() && r.is_finite() && *r > 0.0)
}

/// Ranges before any equal-axes widening.
fn base_ranges(plot: &LinePlot) -> ((f64, f64), (f64, f64)) {
    let pts = || {
        plot.series
            .iter()
            .flat_map(|s| s.points.iter().copied())
            .chain(plot.annotations.iter().map(|a| a.at))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
    };
    let circ_x = || valid_circles(plot).flat_map(|(c, r)| [c.0 - r, c.0 + r]);
    let circ_y = || valid_circles(plot).flat_map(|(c, r)| [c.1 - r, c.1 + r]);
    let xr = match plot.x_range {
        Some(r) => sanitize(r),
        None => auto_range(pts().map(|p| p.0).chain(circ_x())).unwrap_or((0.0, 1.0)),
    };
    let yr = match plot.y_range {
        Some(r) => sanitize(r),
        None => auto_range(pts().map(|p| p.1).chain(circ_y())).unwrap_or((0.0, 1.0)),
    };
    (xr, yr)
}

/// Widens one of the ranges so that a unit has the same length in x and y on a pw×ph area.
fn equalize(xr: (f64, f64), yr: (f64, f64), pw: f64, ph: f64) -> ((f64, f64), (f64, f64)) {
    let (ux, uy) = ((xr.1 - xr.0) / pw, (yr.1 - yr.0) / ph);
    let u = ux.max(uy);
    let widen = |r: (f64, f64), len: f64| {
        let (m, h) = (0.5 * (r.0 + r.1), 0.5 * u * len);
        sanitize((m - h, m + h))
    };
    (widen(xr, pw), widen(yr, ph))
}

/// Places the axes: room for the title, the measured tick labels, the axis labels and a
/// legend of width `legend_w` on the right (0: none).
fn layout<DB: DrawingBackend>(cv: &Canvas<DB>, plot: &LinePlot, legend_w: f64) -> Frame {
    let s = cv.s;
    let (bx, by) = base_ranges(plot);
    let top = MARGIN * s
        + if plot.title.is_empty() { 0.5 * cv.text_h(TICK_SIZE) } else { cv.text_h(TITLE_SIZE) + 1.5 * GAP * s };
    let xlab_h = if plot.x_label.is_empty() { 0.0 } else { cv.text_h(LABEL_SIZE) + GAP * s };
    let bottom = cv.h - MARGIN * s - xlab_h - cv.text_h(TICK_SIZE) - (TICK_LEN + 4.0) * s;
    let ylab_w = if plot.y_label.is_empty() { 0.0 } else { cv.text_h(LABEL_SIZE) + GAP * s };
    let (mut ytick_w, mut first_half, mut last_half) = (0.0f64, 0.0f64, 0.0f64);
    let mut frame = None;
    for _ in 0..4 {
        let left = (MARGIN * s + ylab_w + ytick_w + (TICK_LEN + 5.0) * s).max(MARGIN * s + first_half);
        let legend_room = if legend_w > 0.0 { legend_w + 1.5 * GAP * s } else { 0.0 };
        let right = cv.w - MARGIN * s - legend_room.max(last_half);
        let r = Rect { x0: left, y0: top, x1: right.max(left + 50.0 * s), y1: bottom.max(top + 50.0 * s) };
        let (pw, ph) = (r.x1 - r.x0, r.y1 - r.y0);
        let (xr, yr) = if plot.equal_axes { equalize(bx, by, pw, ph) } else { (bx, by) };
        let (yticks, ystep) = nice_ticks(yr.0, yr.1, ((ph / (TICK_SIZE * s * 3.4)) as usize).max(2));
        let ylabels = tick_labels(&yticks, ystep);
        let mut n = ((pw / (TICK_SIZE * s * 5.0)) as usize).max(2);
        let (xticks, xlabels) = loop {
            let (t, step) = nice_ticks(xr.0, xr.1, n);
            let l = tick_labels(&t, step);
            let wmax = l.iter().map(|l| cv.text_w(l, TICK_SIZE)).fold(0.0, f64::max);
            if n <= 2 || wmax + 1.5 * TICK_SIZE * s <= step / (xr.1 - xr.0) * pw {
                break (t, l);
            }
            n -= 1;
        };
        let yw = ylabels.iter().map(|l| cv.text_w(l, TICK_SIZE)).fold(0.0, f64::max);
        let f = Frame { r, xr, yr, xticks, xlabels, yticks, ylabels };
        let half = |i: Option<usize>| {
            i.map(|i| {
                0.5 * cv.text_w(&f.xlabels[i], TICK_SIZE)
                    - (f.map((f.xticks[i], 0.0)).0 - r.x0).min(r.x1 - f.map((f.xticks[i], 0.0)).0)
            })
            .unwrap_or(0.0)
        };
        let (fh, lh) = (half((!f.xticks.is_empty()).then_some(0)), half(f.xticks.len().checked_sub(1)));
        let stable = yw <= ytick_w + 0.5 && fh <= first_half + 0.5 && lh <= last_half + 0.5;
        frame = Some(f);
        if stable {
            break;
        }
        ytick_w = ytick_w.max(yw);
        first_half = first_half.max(fh);
        last_half = last_half.max(lh);
    }
    frame.expect("the layout loop runs at least once")
}

/// What is drawn inside the axes, in pixels: line segments and points with a radius.
struct Obstacles {
    segs: Vec<(P, P)>,
    points: Vec<(P, f64)>,
}

impl Obstacles {
    fn of(plot: &LinePlot, f: &Frame, s: f64) -> Obstacles {
        let (mut segs, mut points) = (Vec::new(), Vec::new());
        let mut add_line = |px: &[P]| {
            for pl in clip_polyline(px, &f.r) {
                segs.extend(pl.windows(2).map(|w| (w[0], w[1])));
            }
        };
        for se in &plot.series {
            for run in finite_runs(&se.points) {
                let px: Vec<P> = run.iter().map(|&p| f.map(p)).collect();
                if se.line != LineStyle::None {
                    add_line(&px);
                }
                if se.markers || (se.line != LineStyle::None && collapsed(&px)) {
                    points.extend(px.iter().filter(|p| f.r.contains(**p)).map(|&p| (p, (MARKER_R + 1.5) * s)));
                }
            }
        }
        for (c, r) in valid_circles(plot) {
            let px: Vec<P> = circle_points(c, r).into_iter().map(|p| f.map(p)).collect();
            add_line(&px);
        }
        Obstacles { segs, points }
    }

    /// How much of the data a rectangle (grown by `pad`) would cover: 1 per line segment,
    /// 40 per marker.
    fn cost(&self, r: &Rect, pad: f64) -> f64 {
        let g = r.grow(pad);
        let segs = self.segs.iter().filter(|(a, b)| clip(*a, *b, &g).is_some()).count();
        let points = self.points.iter().filter(|(p, rad)| g.grow(*rad).contains(*p)).count();
        segs as f64 + 40.0 * points as f64
    }
}

fn render<DB: DrawingBackend>(plot: &LinePlot, area: &DrawingArea<DB, Shift>, s: f64, svg: bool) -> anyhow::Result<()> {
    let (w, h) = area.dim_in_pixel();
    let cv = Canvas { area, s, svg, w: w as f64, h: h as f64 };
    area.fill(&WHITE).map_err(draw_err)?;

    // legend size
    let entries: Vec<&Series> =
        if plot.legend { plot.series.iter().filter(|se| !se.label.trim().is_empty()).collect() } else { vec![] };
    let pad = 10.0 * s;
    let row_h = LEGEND_SIZE * s * 1.55;
    let text_w = entries.iter().map(|e| cv.text_w(&e.label, LEGEND_SIZE)).fold(0.0, f64::max);
    let (lw, lh) =
        (2.0 * pad + LEGEND_SAMPLE * s + GAP * s + text_w, 2.0 * pad + entries.len() as f64 * row_h - 0.3 * row_h);

    // axes, and the legend in a free corner or else outside
    let mut f = layout(&cv, plot, 0.0);
    let mut legend_rect = None;
    if !entries.is_empty() {
        let obst = Obstacles::of(plot, &f, s);
        let inset = 10.0 * s;
        let r = f.r;
        let corners = [
            Rect { x0: r.x1 - inset - lw, y0: r.y0 + inset, x1: r.x1 - inset, y1: r.y0 + inset + lh },
            Rect { x0: r.x0 + inset, y0: r.y0 + inset, x1: r.x0 + inset + lw, y1: r.y0 + inset + lh },
            Rect { x0: r.x1 - inset - lw, y0: r.y1 - inset - lh, x1: r.x1 - inset, y1: r.y1 - inset },
            Rect { x0: r.x0 + inset, y0: r.y1 - inset - lh, x1: r.x0 + inset + lw, y1: r.y1 - inset },
        ];
        legend_rect = corners.into_iter().find(|c| c.inside(&r) && obst.cost(c, 4.0 * s) == 0.0);
        if legend_rect.is_none() {
            f = layout(&cv, plot, lw);
            let x0 = f.r.x1 + 1.5 * GAP * s;
            legend_rect = Some(Rect { x0, y0: f.r.y0, x1: x0 + lw, y1: f.r.y0 + lh });
        }
    }
    let r = f.r;
    let obst = Obstacles::of(plot, &f, s);

    // grid and frame
    let grid = RGBColor(228, 228, 228).to_rgba();
    let ink = RGBColor(40, 40, 40).to_rgba();
    for &t in &f.xticks {
        let x = f.map((t, f.yr.0)).0;
        cv.line(&[(x, r.y0), (x, r.y1)], grid, 1.0, LineStyle::Solid)?;
    }
    for &t in &f.yticks {
        let y = f.map((f.xr.0, t)).1;
        cv.line(&[(r.x0, y), (r.x1, y)], grid, 1.0, LineStyle::Solid)?;
    }

    // data
    for (c, rad) in valid_circles(plot) {
        let px: Vec<P> = circle_points(c, rad).into_iter().map(|p| f.map(p)).collect();
        for pl in clip_polyline(&px, &r) {
            cv.line(&pl, PlotColor::Gray.rgba(1.0), 1.5, LineStyle::Solid)?;
        }
    }
    for se in &plot.series {
        for run in finite_runs(&se.points) {
            let px: Vec<P> = run.iter().map(|&p| f.map(p)).collect();
            for pl in clip_polyline(&px, &r) {
                cv.line(&pl, se.color.rgba(1.0), LINE_W, se.line)?;
            }
        }
    }
    for se in &plot.series {
        for run in finite_runs(&se.points) {
            // an isolated point of a line would not show: mark it
            let px: Vec<P> = run.iter().map(|&p| f.map(p)).collect();
            if se.markers || (se.line != LineStyle::None && collapsed(&px)) {
                for &p in px.iter().filter(|p| r.contains(**p)) {
                    cv.marker(p, se.color.rgba(1.0))?;
                }
            }
        }
    }
    cv.rect(r, ink, false, 1.5)?;

    // ticks and labels
    let tick_y = r.y1 + (TICK_LEN + 4.0) * s + 0.5 * cv.text_h(TICK_SIZE) - 0.1 * TICK_SIZE * s;
    for (t, l) in f.xticks.iter().zip(&f.xlabels) {
        let x = f.map((*t, f.yr.0)).0;
        cv.line(&[(x, r.y1), (x, r.y1 + TICK_LEN * s)], ink, 1.2, LineStyle::Solid)?;
        cv.text(l, TICK_SIZE, (x, tick_y), HPos::Center, false, ink)?;
    }
    for (t, l) in f.yticks.iter().zip(&f.ylabels) {
        let y = f.map((f.xr.0, *t)).1;
        cv.line(&[(r.x0 - TICK_LEN * s, y), (r.x0, y)], ink, 1.2, LineStyle::Solid)?;
        cv.text(l, TICK_SIZE, (r.x0 - (TICK_LEN + 5.0) * s, y), HPos::Right, false, ink)?;
    }
    let black = BLACK.to_rgba();
    let xmid = 0.5 * (r.x0 + r.x1);
    cv.text(
        &plot.x_label,
        LABEL_SIZE,
        (xmid, cv.h - MARGIN * s - 0.6 * cv.text_h(LABEL_SIZE)),
        HPos::Center,
        false,
        black,
    )?;
    cv.text(
        &plot.y_label,
        LABEL_SIZE,
        (MARGIN * s + 0.4 * cv.text_h(LABEL_SIZE), 0.5 * (r.y0 + r.y1)),
        HPos::Center,
        true,
        black,
    )?;
    cv.text(&plot.title, TITLE_SIZE, (xmid, MARGIN * s + 0.4 * cv.text_h(TITLE_SIZE)), HPos::Center, false, black)?;

    // legend
    if let Some(lr) = legend_rect {
        cv.rect(lr, WHITE.mix(0.85), true, 1.0)?;
        cv.rect(lr, RGBColor(190, 190, 190).to_rgba(), false, 1.0)?;
        for (i, e) in entries.iter().enumerate() {
            let y = lr.y0 + pad + (i as f64 + 0.35) * row_h;
            let (sx0, sx1) = (lr.x0 + pad, lr.x0 + pad + LEGEND_SAMPLE * s);
            cv.line(&[(sx0, y), (sx1, y)], e.color.rgba(1.0), LINE_W, e.line)?;
            if e.markers {
                cv.marker((0.5 * (sx0 + sx1), y), e.color.rgba(1.0))?;
            }
            // an entry with neither line nor marker is a note: its text starts at the samples
            let tx = if e.line == LineStyle::None && !e.markers { sx0 } else { sx1 + GAP * s };
            cv.text(&e.label, LEGEND_SIZE, (tx, y), HPos::Left, false, black)?;
        }
    }

    // annotations, placed around their points
    let mut placed: Vec<Rect> = legend_rect.into_iter().collect();
    let th = cv.text_h(ANNOT_SIZE);
    let anchors: Vec<P> = plot.annotations.iter().map(|a| f.map(a.at)).filter(|p| r.contains(*p)).collect();
    let dist_to = |q: P, b: &Rect| (q.0 - q.0.clamp(b.x0, b.x1)).hypot(q.1 - q.1.clamp(b.y0, b.y1));
    for a in &plot.annotations {
        let p = f.map(a.at);
        if a.text.is_empty() || !r.contains(p) {
            continue;
        }
        let tw = cv.text_w(&a.text, ANNOT_SIZE) + 6.0 * s;
        let bh = th + 2.0 * s;
        let mut best: Option<(f64, Rect, bool)> = None;
        // next to the point first, then further away with a leader line
        for (k, dist) in [1.0, 2.5, 4.5, 7.0].into_iter().enumerate() {
            let g = (MARKER_R + 4.0) * s * dist;
            let cands = [
                (p.0 + g, p.1 + g * 0.5),
                (p.0 - g - tw, p.1 - g * 0.5 - bh),
                (p.0 + g, p.1 - g * 0.5 - bh),
                (p.0 - g - tw, p.1 + g * 0.5),
                (p.0 + g, p.1 - 0.5 * bh),
                (p.0 - g - tw, p.1 - 0.5 * bh),
                (p.0 - 0.5 * tw, p.1 - g - bh),
                (p.0 - 0.5 * tw, p.1 + g),
            ];
            for (j, (x0, y0)) in cands.into_iter().enumerate() {
                let b = Rect { x0, y0, x1: x0 + tw, y1: y0 + bh };
                let mut score = k as f64 * 1.5 + j as f64 * 0.01 + obst.cost(&b, 1.0 * s);
                if !b.inside(&r) {
                    score += 1000.0;
                }
                score += 500.0 * placed.iter().filter(|o| o.overlaps(&b.grow(2.0 * s))).count() as f64;
                // a label nearer to another labelled point than to its own reads wrongly
                let own = dist_to(p, &b);
                score += 3.0
                    * anchors.iter().filter(|q| (q.0 - p.0).hypot(q.1 - p.1) > 0.5 && dist_to(**q, &b) < own).count()
                        as f64;
                if best.is_none_or(|(bs, _, _)| score < bs) {
                    best = Some((score, b, k > 0));
                }
            }
        }
        let Some((score, b, leader)) = best else { continue };
        if score >= 500.0 {
            continue; // nowhere to put it without covering another label
        }
        if leader {
            let q = (p.0.clamp(b.x0, b.x1), p.1.clamp(b.y0, b.y1));
            let d = ((q.0 - p.0).hypot(q.1 - p.1)).max(1e-9);
            let from = (p.0 + (q.0 - p.0) / d * (MARKER_R + 2.5) * s, p.1 + (q.1 - p.1) / d * (MARKER_R + 2.5) * s);
            cv.line(&[from, q], PlotColor::Gray.rgba(1.0), 1.0, LineStyle::Solid)?;
        }
        cv.rect(b, WHITE.mix(0.8), true, 1.0)?;
        cv.text(&a.text, ANNOT_SIZE, (b.x0 + 3.0 * s, 0.5 * (b.y0 + b.y1)), HPos::Left, false, black)?;
        placed.push(b);
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The decimated series keeps every column's extremes (a one-sample spike survives), at most
    /// 4 points per column, in time order, and passes non-finite points through.
    #[test]
    fn pixel_decimator_keeps_the_extremes() {
        let n = 70_001;
        let mut d = PixelDecimator::new(0.0, 7.0, 2400);
        let mut all = Vec::new();
        for i in 0..n {
            let t = i as f64 * 1e-4;
            let y = if i == 33_333 {
                1000.0
            } else if i == 44_444 {
                -50.0
            } else {
                (t * 300.0).sin()
            };
            all.push((t, y));
            d.push((t, y));
        }
        let out = d.finish();
        assert!(out.len() <= 4 * 2400 && out.len() > 2400, "{}", out.len());
        assert!(out.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(out.contains(&all[33_333]) && out.contains(&all[44_444]));
        assert_eq!(out.first(), all.first());
        assert_eq!(out.last(), all.last());
        let mut short = PixelDecimator::new(0.0, 1.0, 100);
        for p in [(0.0, 1.0), (0.5, f64::NAN), (1.0, 2.0)] {
            short.push(p);
        }
        let s = short.finish();
        assert_eq!(s.len(), 3);
        assert!(s[1].1.is_nan());
    }

    /// A fresh, empty directory for one test.
    pub(crate) fn test_dir(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("bbsim-plot-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Removes a test's directory, unless BBSIM_KEEP_TEST_PLOTS is set (to look at them).
    pub(crate) fn cleanup(d: &Path) {
        if std::env::var_os("BBSIM_KEEP_TEST_PLOTS").is_none() {
            let _ = std::fs::remove_dir_all(d);
        }
    }

    /// Checks that the PNG is a real, non-blank WIDTH×HEIGHT image and that the SVG holds
    /// the given texts.
    pub(crate) fn check_files(png: &Path, svg: &Path, texts: &[&str]) {
        let bytes = std::fs::read(png).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert!(bytes.len() > 10_000, "PNG of {} bytes", bytes.len());
        let img = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (WIDTH, HEIGHT));
        let first = *img.get_pixel(0, 0);
        let others = img.pixels().filter(|p| **p != first).count();
        assert!(others > 5_000, "only {others} pixels differ from the background");
        let dark = img.pixels().filter(|p| p.0.iter().all(|&c| c < 100)).count();
        assert!(dark > 1_000, "only {dark} dark pixels: no text?");
        let text = std::fs::read_to_string(svg).unwrap();
        assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(100)]);
        assert!(text.contains(&format!("width=\"{WIDTH}\" height=\"{HEIGHT}\"")));
        assert!(text.contains("font-family=\"DejaVu Sans, sans-serif\""));
        for t in texts {
            assert!(text.contains(t), "SVG lacks {t:?}");
        }
        assert!(text.trim_end().ends_with("</svg>"));
    }

    fn sample_plot() -> LinePlot {
        let mut p = LinePlot::new("Response at node 3", "Time (s)", "Displacement (µm)");
        let t: Vec<f64> = (0..400).map(|i| i as f64 * 0.001).collect();
        p.series.push(Series::new(
            "x",
            t.iter().map(|&t| (t, 30.0 * (80.0 * t).sin())).collect(),
            PlotColor::Palette(0),
        ));
        p.series.push(
            Series::new("y", t.iter().map(|&t| (t, 25.0 * (80.0 * t).cos())).collect(), PlotColor::Palette(1)).dashed(),
        );
        p.series.push(
            Series::new(
                "samples",
                t.iter().step_by(40).map(|&t| (t, -10.0 + 200.0 * t)).collect(),
                PlotColor::Palette(2),
            )
            .with_markers(),
        );
        p
    }

    #[test]
    fn line_plot_writes_png_and_svg() {
        let d = test_dir("line");
        let (png, svg) = (d.join("line.png"), d.join("line.svg"));
        write_line_plot(&sample_plot(), &png, &svg).unwrap();
        check_files(&png, &svg, &["Time (s)", "Displacement (µm)", "Response at node 3", ">\nsamples\n<"]);
        cleanup(&d);
    }

    #[test]
    fn orbit_with_equal_axes_is_round() {
        let mut p = LinePlot::new("Orbit at the disc", "x (mm)", "y (mm)");
        p.equal_axes = true;
        p.circles.push(((0.0, 0.0), 1.0));
        p.series.push(Series::new("orbit", circle_points((0.1, 0.05), 0.6), PlotColor::Palette(0)));
        p.series.push(Series::key("clearance", PlotColor::Gray));
        let d = test_dir("orbit");
        write_line_plot(&p, &d.join("orbit.png"), &d.join("orbit.svg")).unwrap();
        check_files(&d.join("orbit.png"), &d.join("orbit.svg"), &["x (mm)", "y (mm)", "clearance"]);
        cleanup(&d);
        // one unit has the same length in pixels on both axes
        let cv_check = |svg: bool| {
            let mut buf = String::new();
            let area = SVGBackend::with_string(&mut buf, (WIDTH * SS, HEIGHT * SS)).into_drawing_area();
            let cv = Canvas { area: &area, s: SS as f64, svg, w: (WIDTH * SS) as f64, h: (HEIGHT * SS) as f64 };
            let f = layout(&cv, &p, 0.0);
            let ux = (f.xr.1 - f.xr.0) / (f.r.x1 - f.r.x0);
            let uy = (f.yr.1 - f.yr.0) / (f.r.y1 - f.r.y0);
            assert!((ux / uy - 1.0).abs() < 1e-9, "{ux} {uy}");
            assert!(f.xr.0 <= -1.0 && f.xr.1 >= 1.0 && f.yr.0 <= -1.0 && f.yr.1 >= 1.0);
        };
        register_fonts().unwrap();
        cv_check(false);
    }

    #[test]
    fn degenerate_data_does_not_panic() {
        let d = test_dir("degenerate");
        let cases: Vec<(&str, LinePlot)> = vec![
            ("nothing", LinePlot::new("", "", "")),
            ("empty", {
                let mut p = LinePlot::new("Empty", "x (m)", "y (m)");
                p.series.push(Series::new("none", vec![], PlotColor::Palette(0)));
                p
            }),
            ("one", {
                let mut p = LinePlot::new("One point", "x (m)", "y (m)");
                p.series.push(Series::new("one", vec![(1.0, 2.0)], PlotColor::Palette(1)));
                p
            }),
            ("constant", {
                let mut p = LinePlot::new("Constant", "x (m)", "y (m)");
                p.series
                    .push(Series::new("c", vec![(0.0, 0.0), (0.0, 0.0), (0.0, 0.0)], PlotColor::Palette(1)).dashed());
                p.series.push(Series::new("d", vec![(5.0, 1e9), (5.0, 1e9)], PlotColor::Palette(2)).dotted());
                p.equal_axes = true;
                p
            }),
            ("nan", {
                let mut p = LinePlot::new("NaN", "x (m)", "y (m)");
                let pts = vec![
                    (0.0, 1.0),
                    (f64::NAN, 2.0),
                    (2.0, f64::INFINITY),
                    (3.0, 4.0),
                    (4.0, f64::NEG_INFINITY),
                    (5.0, 1.0),
                    (6.0, 2.0),
                ];
                p.series.push(Series::new("nan", pts, PlotColor::Palette(3)).with_markers());
                p.series.push(Series::new("all nan", vec![(f64::NAN, f64::NAN)], PlotColor::Palette(4)));
                p.circles.push(((f64::NAN, 0.0), 1.0));
                p.circles.push(((0.0, 0.0), -1.0));
                p.annotations.push(Annotation { at: (f64::NAN, 1.0), text: "nowhere".into() });
                p
            }),
            ("ranges", {
                let mut p = LinePlot::new("Odd ranges", "x (m)", "y (m)");
                p.x_range = Some((3.0, 3.0));
                p.y_range = Some((f64::NAN, 1.0));
                p.series.push(Series::new(
                    "far",
                    vec![(-1e300, 1e300), (1e300, -1e300), (3.0, 0.5)],
                    PlotColor::Palette(0),
                ));
                p
            }),
            ("tiny and huge", {
                let mut p = LinePlot::new("Scales", "x (m)", "y (m)");
                p.series.push(Series::new("tiny", vec![(1e-9, 1e7), (2e-9, -3e7), (3e-9, 2e7)], PlotColor::Palette(5)));
                p
            }),
            ("offset", {
                let mut p = LinePlot::new("Offset", "x (m)", "y (m)");
                p.series.push(Series::new("o", vec![(1e10, 1.0), (1e10 + 1e-3, 1.0 + 1e-12)], PlotColor::Palette(6)));
                p
            }),
        ];
        for (name, p) in cases {
            let (png, svg) = (d.join(format!("{name}.png")), d.join(format!("{name}.svg")));
            write_line_plot(&p, &png, &svg).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"), "{name}");
        }
        cleanup(&d);
    }

    #[test]
    fn ticks_are_nice_and_well_formatted() {
        let (t, step) = nice_ticks(0.0, 10.0, 5);
        assert_eq!(step, 2.0);
        assert_eq!(t, vec![0.0, 2.0, 4.0, 6.0, 8.0, 10.0]);
        assert_eq!(tick_labels(&t, step), ["0", "2", "4", "6", "8", "10"]);
        let (t, step) = nice_ticks(-0.013, 0.021, 8);
        assert_eq!(tick_labels(&t, step), ["−0.010", "−0.005", "0.000", "0.005", "0.010", "0.015", "0.020"]);
        let (t, step) = nice_ticks(0.0, 3.0e7, 3);
        assert_eq!(tick_labels(&t, step), ["0", "1×10⁷", "2×10⁷", "3×10⁷"]);
        let (t, step) = nice_ticks(0.0, 2.0e-4, 4);
        assert_eq!(tick_labels(&t, step), ["0", "0.5×10⁻⁴", "1.0×10⁻⁴", "1.5×10⁻⁴", "2.0×10⁻⁴"]);
        let (lo, hi) = sanitize((2.0, 2.0));
        assert!((lo - 1.8).abs() < 1e-12 && (hi - 2.2).abs() < 1e-12);
        assert_eq!(sanitize((0.0, 0.0)), (-1.0, 1.0));
        assert_eq!(sanitize((1.0, -1.0)), (-1.0, 1.0));
    }

    #[test]
    fn clipping_keeps_the_inside() {
        let r = Rect { x0: 0.0, y0: 0.0, x1: 10.0, y1: 10.0 };
        let pl = clip_polyline(&[(-5.0, 5.0), (5.0, 5.0), (5.0, 15.0), (8.0, 15.0), (8.0, 5.0)], &r);
        assert_eq!(pl, vec![vec![(0.0, 5.0), (5.0, 5.0), (5.0, 10.0)], vec![(8.0, 10.0), (8.0, 5.0)]]);
        assert!(clip((20.0, 0.0), (30.0, 5.0), &r).is_none());
        // far-away ends do not spoil the visible part
        let (a, b, sa, sb) = clip((5.0, 5.0), (1e300, -1e300), &r).unwrap();
        assert_eq!((a, sa, sb), ((5.0, 5.0), false, true));
        assert!((b.0 - 10.0).abs() < 1e-9 && (b.1 - 0.0).abs() < 1e-9, "{b:?}");
    }
}
