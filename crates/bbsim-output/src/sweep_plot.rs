//! `bbsim plot DIR` (and the end of every sweep): the plots of a sweep's results.
//!
//! - a grid over two or more axes: a heat map of each figure over the last two varying axes
//!   (thesis Figures 41–57), one per combination of the others;
//! - one varying axis: the figure against it (Figures 58–60);
//! - an axis of words (`rotor.kind = "rigid"`, `"flexible"`) is a category axis of the heat
//!   maps, its values in the order they first appear;
//! - always, when the figures are there: impulse per second against RDQ and against Vval²
//!   with the fitted I_perSecond = K_q·Vval² (5.17) and its R² (Figures 27–28).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use serde_json::Value;

use crate::plot::heatmap::{write_heatmap, HeatMap};
use crate::plot::{write_line_plot, LinePlot, PlotColor, Series};

/// Label of a figure column with its unit: `bb1_peak_contact_force_n` → "bb1 peak contact force (N)".
fn figure_label(name: &str) -> String {
    for (suffix, label) in [("_rdq", "RDQ"), ("_vval", "Vval (1/s)"), ("_vvala", "Vvala (1/s)")] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return format!("{stem} {label}");
        }
    }
    let units = [
        ("_n_s", "N·s"),
        ("_per_second_n", "N"),
        ("_force_n", "N"),
        ("_m", "m"),
        ("_rpm", "rpm"),
        ("_hz", "Hz"),
        ("_s", "s"),
    ];
    for (suffix, unit) in units {
        if let Some(stem) = name.strip_suffix(suffix) {
            let stem = if suffix == "_per_second_n" { format!("{stem}_per_second") } else { stem.to_string() };
            let stem = if suffix == "_force_n" { format!("{stem}_force") } else { stem };
            return format!("{} ({unit})", stem.replace('_', " "));
        }
    }
    name.replace('_', " ")
}

/// Three significant digits: 564, 0.204, 1.31e8.
fn short(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:.2e}");
    }
    let d = (2 - a.log10().floor() as i32).clamp(0, 6) as usize;
    let s = format!("{v:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Least-squares K through the origin of y = K·x, and R² of the fit.
pub fn fit_through_origin(x: &[f64], y: &[f64]) -> Option<(f64, f64)> {
    let sxx: f64 = x.iter().map(|v| v * v).sum();
    if x.len() < 2 || sxx <= 0.0 {
        return None;
    }
    let k = x.iter().zip(y).map(|(a, b)| a * b).sum::<f64>() / sxx;
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = x.iter().zip(y).map(|(a, b)| (b - k * a).powi(2)).sum();
    let r2 = if ss_tot > 0.0 { 1.0 - ss_res / ss_tot } else { 1.0 };
    Some((k, r2))
}

/// Writes the plots of the sweep in `dir` into `dir/plots`; returns the files written.
pub fn plot_sweep(dir: &Path, figures: &[String]) -> Result<Vec<PathBuf>> {
    let meta: Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("sweep.json"))
            .with_context(|| format!("{}: no sweep.json (not a sweep folder)", dir.display()))?,
    )?;
    let axes: Vec<String> = meta["axes"]
        .as_array()
        .map(|a| a.iter().filter_map(|x| x["name"].as_str().map(String::from)).collect())
        .unwrap_or_default();
    // axis labels with their units
    let labels: Vec<String> = meta["axes"]
        .as_array()
        .map(|a| {
            a.iter()
                .map(|x| match x["unit"].as_str() {
                    Some(u) if !u.is_empty() => format!("{} ({u})", x["name"].as_str().unwrap_or("")),
                    _ => x["name"].as_str().unwrap_or("").to_string(),
                })
                .collect()
        })
        .unwrap_or_default();
    let text =
        std::fs::read_to_string(dir.join("runs.jsonl")).with_context(|| format!("{}: no runs.jsonl", dir.display()))?;
    let runs: Vec<Value> =
        text.lines().filter_map(|l| serde_json::from_str(l).ok()).filter(|r: &Value| r["status"] == "ok").collect();
    if runs.is_empty() {
        bail!("{}: no finished run to plot", dir.display());
    }
    let out = dir.join("plots");
    crate::files::create_dir_all(&out)?;
    let mut written = Vec::new();
    let num = |r: &Value, k: &str| r["figures"][k].as_f64();
    // the figures to plot
    let names: Vec<String> = runs[0]["figures"].as_object().map(|m| m.keys().cloned().collect()).unwrap_or_default();
    let bearing =
        names.iter().find_map(|n| n.strip_suffix("_impulse_per_second_n").map(String::from)).unwrap_or_default();
    let figures: Vec<String> = if figures.is_empty() {
        ["impulse_per_second_n", "rdq", "vval", "peak_contact_force_n"]
            .iter()
            .map(|f| format!("{bearing}_{f}"))
            .filter(|f| names.contains(f))
            .collect()
    } else {
        for f in figures {
            if !names.contains(f) {
                bail!("no figure `{f}` in the results; there are: {}", names.join(", "));
            }
        }
        figures.to_vec()
    };
    // the values of each axis: numbers, or words (an axis like `rotor.kind`), which are
    // plotted as categories in the order they first appear
    let words: Vec<Vec<String>> = axes
        .iter()
        .map(|a| {
            let mut w: Vec<String> = Vec::new();
            for r in &runs {
                if let Some(s) = r["params"][a].as_str() {
                    if !w.iter().any(|x| x == s) {
                        w.push(s.to_string());
                    }
                }
            }
            w
        })
        .collect();
    let axis_index: BTreeMap<&str, usize> = axes.iter().enumerate().map(|(i, a)| (a.as_str(), i)).collect();
    let param = |r: &Value, a: &str| match &r["params"][a] {
        Value::String(s) => words[axis_index[a]].iter().position(|w| w == s).map_or(f64::NAN, |i| i as f64),
        v => v.as_f64().unwrap_or(f64::NAN),
    };
    let tick = |a: usize, v: f64| if words[a].is_empty() { short(v) } else { words[a][v as usize].clone() };
    let mut values: Vec<Vec<f64>> = axes
        .iter()
        .map(|a| {
            let mut v: Vec<f64> = runs.iter().map(|r| param(r, a)).filter(|x| x.is_finite()).collect();
            v.sort_by(f64::total_cmp);
            v.dedup();
            v
        })
        .collect();
    let varying: Vec<usize> = (0..axes.len()).filter(|&i| values[i].len() > 1).collect();
    let product: usize = varying.iter().map(|&i| values[i].len()).product();
    let grid = product == runs.len();
    if grid && varying.len() >= 2 {
        let (ay, ax) = (varying[varying.len() - 2], varying[varying.len() - 1]);
        let facets: Vec<usize> = varying[..varying.len() - 2].to_vec();
        // one heat map per combination of the other varying axes
        let mut groups: BTreeMap<Vec<u64>, Vec<&Value>> = BTreeMap::new();
        for r in &runs {
            groups.entry(facets.iter().map(|&a| param(r, &axes[a]).to_bits()).collect()).or_default().push(r);
        }
        for (key, group) in &groups {
            let facet_text: Vec<String> = facets
                .iter()
                .zip(key)
                .map(|(&a, b)| format!("{} = {}", axes[a], tick(a, f64::from_bits(*b))))
                .collect();
            for f in &figures {
                let z: Vec<Vec<Option<f64>>> = values[ay]
                    .iter()
                    .map(|yv| {
                        values[ax]
                            .iter()
                            .map(|xv| {
                                group
                                    .iter()
                                    .find(|r| param(r, &axes[ax]) == *xv && param(r, &axes[ay]) == *yv)
                                    .and_then(|r| num(r, f))
                            })
                            .collect()
                    })
                    .collect();
                let suffix: String =
                    facet_text.iter().map(|t| format!("_{}", t.replace([' ', '=', '.', '[', ']', '/'], ""))).collect();
                let stem = format!("heatmap_{f}{suffix}");
                let h = HeatMap {
                    title: if facet_text.is_empty() {
                        figure_label(f)
                    } else {
                        format!("{} ({})", figure_label(f), facet_text.join(", "))
                    },
                    x_label: labels[ax].clone(),
                    y_label: labels[ay].clone(),
                    value_label: figure_label(f),
                    x_values: values[ax].iter().map(|v| tick(ax, *v)).collect(),
                    y_values: values[ay].iter().map(|v| tick(ay, *v)).collect(),
                    z,
                };
                let (png, svg) = (out.join(format!("{stem}.png")), out.join(format!("{stem}.svg")));
                write_heatmap(&h, &png, &svg)?;
                written.extend([png, svg]);
            }
        }
    } else if varying.len() == 1 && words[varying[0]].is_empty() {
        let a = varying[0];
        values[a].sort_by(f64::total_cmp);
        for f in &figures {
            let mut pts: Vec<(f64, f64)> =
                runs.iter().filter_map(|r| num(r, f).map(|v| (param(r, &axes[a]), v))).collect();
            pts.sort_by(|p, q| p.0.total_cmp(&q.0));
            let mut p =
                LinePlot::new(format!("{} against {}", figure_label(f), axes[a]), labels[a].clone(), figure_label(f));
            p.series.push(Series::new(figure_label(f), pts, PlotColor::Palette(0)).with_markers());
            p.legend = false;
            let stem = format!("line_{f}");
            let (png, svg) = (out.join(format!("{stem}.png")), out.join(format!("{stem}.svg")));
            write_line_plot(&p, &png, &svg)?;
            written.extend([png, svg]);
        }
    }
    // correlations of Figures 27–28
    let ips = format!("{bearing}_impulse_per_second_n");
    for (other, squared, stem) in
        [(format!("{bearing}_rdq"), false, "correlation_rdq"), (format!("{bearing}_vval"), true, "correlation_vval2")]
    {
        let pts: Vec<(f64, f64)> = runs
            .iter()
            .filter_map(|r| Some((num(r, &other)?, num(r, &ips)?)))
            .map(|(x, y)| (if squared { x * x } else { x }, y))
            .collect();
        if pts.len() < 2 {
            continue;
        }
        let xl = if squared { format!("{bearing} Vval² (1/s²)") } else { format!("{bearing} RDQ") };
        let mut p = LinePlot::new(
            format!("{bearing}: impulse per second against {}", if squared { "Vval²" } else { "RDQ" }),
            xl,
            format!("{bearing} impulse per second (N)"),
        );
        p.series.push(Series::new("runs", pts.clone(), PlotColor::Palette(0)).markers_only());
        if squared {
            let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().copied().unzip();
            if let Some((k, r2)) = fit_through_origin(&x, &y) {
                let xmax = x.iter().fold(0.0f64, |a, b| a.max(*b));
                p.series.push(Series::new(
                    format!("I = Kq·Vval², Kq = {} N·s², R² = {:.3}", short(k), r2),
                    vec![(0.0, 0.0), (xmax, k * xmax)],
                    PlotColor::Palette(1),
                ));
            }
        }
        let (png, svg) = (out.join(format!("{stem}.png")), out.join(format!("{stem}.svg")));
        write_line_plot(&p, &png, &svg)?;
        written.extend([png, svg]);
    }
    Ok(written)
}
