//! report.html's interactive plots: the drop's orbits, speeds and contact forces as JSON data in
//! the page, drawn by the vendored uPlot (`assets/uplot/`, embedded at build time) and the
//! page's own script (`assets/report.js`). The page stays self-contained: no network, opens
//! from disk.
//!
//! The data are the plots' own samples ([`crate::drop::PlotSamples`]), not the time series
//! read back: the orbits every `stride`-th sample (at most 20 001 per bearing, the
//! stride chosen for it), the time plots the pixel-column envelope of every sample (first, lowest, highest
//! and last sample of each of the 2 400 columns: impact peaks are kept). Values are rounded to
//! what a plot can show (times to a hundredth of the sample interval, µm to 0.01, a time plot's
//! values to four digits of their span, [`value_digits`]); a non-finite value is `null` (a gap).

use serde_json::{json, Value};

use crate::plot::PlotColor;

/// uPlot's minified IIFE build (npm `uplot`; its version in assets/uplot/README.md).
const UPLOT_JS: &str = include_str!("../assets/uplot/uPlot.iife.min.js");
/// uPlot's style sheet.
const UPLOT_CSS: &str = include_str!("../assets/uplot/uPlot.min.css");
/// The page's script: the plots, the time range, the test hook.
const REPORT_JS: &str = include_str!("../assets/report.js");

/// The colours of an orbit's time scale, dark to light (the PNG orbits' viridis to 0.85).
const TIME_COLOURS: usize = 32;

/// uPlot's script as the page embeds it: its banner comment (the project's URL and version)
/// replaced by one with the version and licence and no URL, so that the page names no network
/// address; the code is as published.
pub(crate) fn uplot_js() -> String {
    let (banner, code) = match UPLOT_JS.strip_prefix("/*!").and_then(|rest| rest.split_once("*/")) {
        Some((banner, code)) => (banner, code),
        None => ("", UPLOT_JS),
    };
    // the version as the vendored file's own banner gives it ("(v1.6.32)"), so that a refreshed
    // file cannot leave a stale one here
    let version = banner.split_once("(v").and_then(|(_, v)| v.split_once(')')).map_or("?", |(v, _)| v);
    format!("/*! uPlot v{version} (npm `uplot`), MIT licence, Copyright (c) 2022 Leon Sorokin */{code}")
}

/// The `<style>` of the interactive plots (uPlot's and the page's).
pub(crate) fn style() -> String {
    format!(
        "<style>\n{UPLOT_CSS}\n\
         .iorbit {{ display: inline-block; vertical-align: top; width: 520px; margin: .5em; }}\n\
         .iorbit h3, .iplot h3 {{ font-size: 1em; margin: .3em 0; }}\n\
         .readout {{ font-size: .8em; color: #555; min-height: 1.2em; font-variant-numeric: tabular-nums; }}\n\
         .iplot {{ margin: .5em; }} .rangebar {{ position: sticky; top: 0; background: #fff; z-index: 10; padding: .4em 0; border-bottom: 1px solid #eee; }}\n\
         #range-text {{ font-weight: bold; margin-right: 1em; }} .rangebar input {{ width: 6em; }}\n\
         </style>\n"
    )
}

/// A value rounded to `decimals`, `null` when it is not finite (serde_json would write `null`
/// too; said here so that no NaN can reach the page).
fn rounded(v: f64, decimals: i32) -> Value {
    if !v.is_finite() {
        return Value::Null;
    }
    let s = 10f64.powi(decimals);
    let r = (v * s).round() / s;
    // -0 as 0; a value too large to scale stays as it is
    json!(if r.is_finite() { r + 0.0 } else { v })
}

fn rounded_all(v: impl Iterator<Item = f64>, decimals: i32) -> Value {
    Value::Array(v.map(|x| rounded(x, decimals)).collect())
}

/// The decimals a curve's values are written with: four digits of its span of values (a force
/// of 0–900 N to 0.1 N, a temperature rising by 0.05 K to 1e-5 K), at least one.
fn value_digits(points: &[(f64, f64)]) -> i32 {
    let finite = points.iter().map(|q| q.1).filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let span = if hi > lo { hi - lo } else { hi.abs() };
    if span > 0.0 && span.is_finite() {
        (4 - span.log10().ceil() as i32).clamp(1, 9)
    } else {
        1
    }
}

fn hex((r, g, b): (u8, u8, u8)) -> String {
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// A bearing's orbit for the page.
pub struct OrbitData<'a> {
    pub name: &'a str,
    /// m
    pub clearance: f64,
    /// m, at the orbit's times
    pub x: &'a [f64],
    pub y: &'a [f64],
    /// The regime timeline's spans, s (one per segment of the regime band, in order).
    pub timeline: Vec<(f64, f64)>,
}

/// A curve of a time plot: its points are (t s, value).
pub struct Curve<'a> {
    pub label: String,
    pub colour: PlotColor,
    pub dashed: bool,
    pub points: &'a [(f64, f64)],
}

/// A time plot for the page.
pub struct TimePlot<'a> {
    pub id: &'a str,
    pub title: &'a str,
    pub unit: &'a str,
    pub series: Vec<Curve<'a>>,
}

/// The page's data: the orbits at times `t` (every `stride`-th sample at `sample_rate_hz`,
/// from `failure_s` on drawn in colour) and the time plots.
pub fn data(
    t: &[f64],
    stride: usize,
    sample_rate_hz: f64,
    failure_s: Option<f64>,
    orbits: &[OrbitData<'_>],
    plots: &[TimePlot<'_>],
) -> Value {
    // times to a hundredth of the sample interval (10 kHz: 1 µs)
    let t_digits = if sample_rate_hz.is_finite() && sample_rate_hz > 0.0 {
        (sample_rate_hz.log10().ceil() as i32 + 2).clamp(3, 12)
    } else {
        9
    };
    let finite = |v: &&f64| v.is_finite();
    let start = t.iter().find(finite).copied().unwrap_or(0.0);
    let end = t.iter().rev().find(finite).copied().unwrap_or(start);
    let end = plots
        .iter()
        .flat_map(|p| p.series.iter().filter_map(|s| s.points.iter().rev().map(|q| q.0).find(|v| v.is_finite())))
        .fold(end, f64::max);
    let bearings: Vec<Value> = orbits
        .iter()
        .map(|o| {
            let n = t.len().min(o.x.len()).min(o.y.len());
            let reach = o.x[..n].iter().zip(&o.y[..n]).map(|(a, b)| a.abs().max(b.abs())).filter(|v| v.is_finite());
            let reach = reach.fold(0.0f64, f64::max) * 1e6;
            let clearance = if o.clearance.is_finite() { o.clearance * 1e6 } else { 0.0 };
            // the view on load: as the PNG orbit's, the clearance circle and every sample
            let extent = (clearance * 1.15).max(reach * 1.05).max(1e-3);
            json!({
                "name": o.name,
                "clearance_um": rounded(clearance, 3),
                "extent_um": rounded(extent, 3),
                "x": rounded_all(o.x[..n].iter().map(|v| v * 1e6), 2),
                "y": rounded_all(o.y[..n].iter().map(|v| v * 1e6), 2),
                "timeline": o.timeline.iter().map(|&(a, b)| json!([rounded(a, t_digits), rounded(b, t_digits)])).collect::<Vec<_>>(),
            })
        })
        .collect();
    let n = orbits.iter().map(|o| o.x.len().min(o.y.len())).fold(t.len(), usize::min);
    let colours: Vec<String> = (0..TIME_COLOURS)
        .map(|k| {
            let c = crate::plot::heatmap::viridis(0.85 * k as f64 / (TIME_COLOURS - 1) as f64);
            hex((c.0, c.1, c.2))
        })
        .collect();
    json!({
        "record": { "start_s": rounded(start, t_digits), "end_s": rounded(end.max(start), t_digits) },
        "orbit": {
            "t": rounded_all(t[..n].iter().copied(), t_digits),
            "stride": stride,
            "sample_rate_hz": rounded(sample_rate_hz, 3),
            "failure_s": failure_s.map_or(Value::Null, |f| rounded(f, t_digits)),
            "colours": colours,
            "levitated_colour": hex(PlotColor::Gray.rgb()),
            "bearings": bearings,
        },
        "plots": plots.iter().map(|p| json!({
            "id": p.id,
            "title": p.title,
            "unit": p.unit,
            "series": p.series.iter().map(|c| json!({
                "label": c.label,
                "colour": hex(c.colour.rgb()),
                "dashed": c.dashed,
                "t": rounded_all(c.points.iter().map(|q| q.0), t_digits),
                "y": rounded_all(c.points.iter().map(|q| q.1), value_digits(c.points)),
                "digits": value_digits(c.points),
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// The interactive section of the page: the range control, an orbit per bearing (with its
/// regime band from `bands`), the time plots; the data and the scripts come last
/// ([`scripts`]).
pub(crate) fn section(data: &Value, bands: &[String]) -> String {
    let empty = vec![];
    let o = &data["orbit"];
    let mut h = String::from(
        "<h2>Interactive plots</h2>\n\
         <p class=\"note\">Drag across a time plot to pick a time range: the time plots zoom to it \
         and every orbit is drawn for that range only. Shift-drag pans the range; a double-click, or <i>whole \
         record</i>, brings back the whole drop; a segment of a regime band picks its times. On an orbit, drag a \
         box to zoom (the axes stay equal), shift-drag to pan, double-click for the clearance circle again. \
         The address <code>report.html#range=0.5,0.8</code> opens on that range.</p>\n\
         <noscript><p class=\"warn\">The interactive plots need JavaScript; the static plots below show the same \
         drop.</p></noscript>\n\
         <div class=\"rangebar\"><span id=\"range-text\"></span>\
         <form id=\"range-form\" style=\"display:inline\">from <input id=\"range-from\" type=\"number\" step=\"any\" \
         aria-label=\"range start (s)\"> to <input id=\"range-to\" type=\"number\" step=\"any\" \
         aria-label=\"range end (s)\"> s <button type=\"submit\">show</button></form> \
         <button id=\"range-reset\" type=\"button\">whole record</button></div>\n",
    );
    let stride = o["stride"].as_u64().unwrap_or(1);
    let _ = std::fmt::Write::write_fmt(
        &mut h,
        format_args!(
            "<p class=\"note\">The orbits: {} of the record's samples ({} per bearing), coloured by time over the \
             range, dark to light (grey: levitated); ○ the range's first sample, ● its last; dashed: the clearance \
             circle. The time plots: the lowest and highest value of every sample in each of 2 400 columns of the \
             record (impact peaks kept), with the first and last.</p>\n",
            if stride <= 1 { "every one".to_string() } else { format!("every {stride}th") },
            o["t"].as_array().map_or(0, |t| t.len())
        ),
    );
    for (i, b) in o["bearings"].as_array().unwrap_or(&empty).iter().enumerate() {
        let name = crate::report::esc(b["name"].as_str().unwrap_or(""));
        let band = bands.get(i).map(String::as_str).unwrap_or("");
        let _ = std::fmt::Write::write_fmt(
            &mut h,
            format_args!(
                "<div class=\"iorbit\" id=\"iorbit-{i}\"><h3>Orbit at {name} (rotor centre, µm)</h3>\
                 <div class=\"orbitplot\" id=\"orbit-{i}\" data-bearing=\"{name}\"></div>\
                 <div class=\"readout\">&nbsp;</div>{band}</div>\n"
            ),
        );
    }
    for p in data["plots"].as_array().unwrap_or(&empty) {
        let _ = std::fmt::Write::write_fmt(
            &mut h,
            format_args!(
                "<div class=\"iplot\"><h3>{}</h3><div id=\"plot-{}\"></div></div>\n",
                crate::report::esc(p["title"].as_str().unwrap_or("")),
                crate::report::esc(p["id"].as_str().unwrap_or(""))
            ),
        );
    }
    h
}

/// The data (JSON, `<` escaped so that no text in it can close the element) and the scripts.
pub(crate) fn scripts(data: &Value) -> String {
    let json = serde_json::to_string(data).unwrap_or_else(|_| "null".into()).replace('<', "\\u003c");
    format!(
        "<script type=\"application/json\" id=\"bbsim-data\">{json}</script>\n<script>\n{}\n</script>\n<script>\n{REPORT_JS}</script>\n",
        uplot_js()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The embedded uPlot names no network address, keeps its code and says its licence.
    #[test]
    fn the_embedded_uplot_has_no_url_and_its_licence() {
        let js = uplot_js();
        assert!(!js.contains("http://") && !js.contains("https://"));
        assert!(js.contains("MIT licence") && js.contains("v1.6.32"));
        assert!(js.ends_with(UPLOT_JS.split_once("*/").unwrap().1));
        assert!(js.contains("var uPlot="));
        assert!(!UPLOT_CSS.contains("http") && !REPORT_JS.contains("http"));
    }

    /// No NaN or infinity reaches the page: they are nulls; values are rounded; the record's
    /// end is the time plots' last time when it is later than the orbit's.
    #[test]
    fn data_rounds_and_writes_nulls_for_non_finite_values() {
        let t = [0.0, 1e-4, 2e-4, 3.0000000000000004e-4];
        let x = [1e-6, f64::NAN, 2.123456e-6, f64::INFINITY];
        let y = [0.0, 1e-6, -0.0, 1e-6];
        let force = [(0.0, 1.26), (4e-4, f64::NAN)];
        let d = data(
            &t,
            1,
            1e4,
            Some(1e-4),
            &[OrbitData { name: "bb<1>", clearance: 2.9e-4, x: &x, y: &y, timeline: vec![(1e-4, 4e-4)] }],
            &[TimePlot {
                id: "forces",
                title: "f",
                unit: "N",
                series: vec![Curve {
                    label: "bb1".into(),
                    colour: PlotColor::Palette(0),
                    dashed: false,
                    points: &force,
                }],
            }],
        );
        let s = serde_json::to_string(&d).unwrap();
        assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
        let b = &d["orbit"]["bearings"][0];
        assert_eq!(b["x"], json!([1.0, null, 2.12, null]));
        assert_eq!(b["y"][2], json!(0.0));
        assert_eq!(d["orbit"]["t"][3], json!(0.0003));
        assert_eq!(d["record"]["end_s"], json!(0.0004));
        assert_eq!(d["plots"][0]["series"][0]["y"], json!([1.26, null]));
        assert_eq!(value_digits(&[(0.0, 0.0), (1.0, 900.0)]), 1);
        assert_eq!(value_digits(&[(0.0, 20.0), (1.0, 20.05)]), 5);
        assert_eq!(value_digits(&[(0.0, f64::NAN)]), 1);
        assert_eq!(b["clearance_um"], json!(290.0));
        let page = scripts(&d);
        assert!(page.contains("bb\\u003c1>") && !page.contains("bb<1>"));
        // nothing at all: still data, no panic
        let d = data(&[], 1, f64::NAN, None, &[], &[]);
        assert_eq!(d["orbit"]["t"], json!([]));
    }
}
