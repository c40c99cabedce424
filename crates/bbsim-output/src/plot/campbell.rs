//! The Campbell diagram: damped natural frequencies (Hz) against rotor speed (rpm), with the
//! excitation line ω = order·Ω and the critical speeds on it.

use std::f64::consts::PI;
use std::path::Path;

use bbsim_core::analysis::{Campbell, CriticalSpeed, Whirl};

use super::{write_line_plot, Annotation, LinePlot, PlotColor, Series};

/// rad/s → rpm.
fn rpm(rad_s: f64) -> f64 {
    rad_s * 60.0 / (2.0 * PI)
}

/// rad/s → Hz.
fn hz(rad_s: f64) -> f64 {
    rad_s / (2.0 * PI)
}

/// "1", "0.5", "2.25" (no trailing zeros).
fn format_order(order: f64) -> String {
    format!("{order}")
}

/// A speed in rpm for a label (without the unit): whole rpm, or three significant digits
/// below 100 rpm.
fn format_rpm(v: f64) -> String {
    if v.abs() >= 100.0 {
        format!("{v:.0}")
    } else {
        let d = (2 - v.abs().max(1e-300).log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.d$}")
    }
}

/// Short name of a branch: "1F", "2B", "3" (k-th of its whirl, from 1).
fn branch_name(whirl: Whirl, index: usize) -> String {
    match whirl {
        Whirl::Forward => format!("{}F", index + 1),
        Whirl::Backward => format!("{}B", index + 1),
        Whirl::None => format!("{}", index + 1),
    }
}

fn branch_color(whirl: Whirl, index: usize) -> PlotColor {
    match whirl {
        Whirl::None => PlotColor::Gray,
        _ => PlotColor::Palette(index),
    }
}

/// The Campbell diagram as a [`LinePlot`]: forward branches solid, backward dashed, the k-th
/// forward and backward branch in the same colour; the excitation line ω = order·Ω in black;
/// the critical speeds as markers on it, labelled with their speed (coinciding ones share a
/// label).
///
/// The frequency axis starts at 0 and ends a little above the modes that the excitation
/// line can reach: the line's top at the highest speed, extended to the top of every branch
/// that comes below 1.15 times that; but never above the highest branch. Modes left above
/// the axis are named in the legend. Set `y_range` on the result to show something else.
pub fn campbell_plot(campbell: &Campbell, critical: &[CriticalSpeed], order: f64) -> LinePlot {
    let mut plot = LinePlot::new("Campbell diagram", "Rotor speed (rpm)", "Damped natural frequency (Hz)");
    let branches = campbell.branches();

    let max_speed = campbell.results.iter().map(|r| r.speed.abs()).filter(|s| s.is_finite()).fold(0.0, f64::max);
    let min_speed =
        campbell.results.iter().map(|r| r.speed.abs()).filter(|s| s.is_finite()).fold(f64::INFINITY, f64::min);
    let x_end = if max_speed > 0.0 { rpm(max_speed) } else { 1.0 };
    // a sweep that starts above zero is shown from its first speed
    let x_start = if min_speed.is_finite() && rpm(min_speed) < x_end { rpm(min_speed) } else { 0.0 };
    let show_line = order.is_finite() && order > 0.0;
    let line_top = if show_line { order * x_end / 60.0 } else { 0.0 };

    // (whirl, index, points in rpm and Hz, lowest and highest frequency)
    let curves: Vec<_> = branches
        .iter()
        .map(|b| {
            let mut pts: Vec<(f64, f64)> =
                b.points.iter().map(|p| (rpm(p.0), hz(p.1))).filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            let lo = pts.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
            let hi = pts.iter().map(|p| p.1).fold(f64::NEG_INFINITY, f64::max);
            (b.whirl, b.index, pts, lo, hi)
        })
        .filter(|c| !c.2.is_empty())
        .collect();
    let all_top = curves.iter().map(|c| c.4).fold(0.0, f64::max);
    let top = if line_top > 0.0 {
        let reach = curves.iter().filter(|c| c.3 <= 1.15 * line_top).map(|c| c.4).fold(line_top, f64::max);
        if all_top > 0.0 {
            reach.min(all_top)
        } else {
            reach
        }
    } else {
        all_top
    };
    let y_top = if top > 0.0 { 1.08 * top } else { 1.0 };
    plot.x_range = Some((x_start, x_end));
    plot.y_range = Some((0.0, y_top));

    // branches
    let mut has = [false; 3];
    let mut pairs_shown = std::collections::BTreeSet::new();
    let mut pairs_above = std::collections::BTreeSet::new();
    for (whirl, index, pts, lo, _) in curves {
        if whirl != Whirl::None {
            if lo <= y_top {
                pairs_shown.insert(index);
            } else {
                pairs_above.insert(index);
            }
        }
        if lo > y_top {
            continue;
        }
        let s = Series::new("", pts, branch_color(whirl, index));
        plot.series.push(match whirl {
            Whirl::Forward => {
                has[0] = true;
                s
            }
            Whirl::Backward => {
                has[1] = true;
                s.dashed()
            }
            Whirl::None => {
                has[2] = true;
                s.dotted()
            }
        });
    }
    pairs_above.retain(|k| !pairs_shown.contains(k));

    // excitation line and critical speeds on it; critical speeds that coincide on the
    // drawing share one label
    let mut shown_critical = false;
    if show_line {
        plot.series.push(Series::new("", vec![(0.0, 0.0), (x_end, line_top)], PlotColor::Black));
        let mut crit: Vec<(f64, f64, &CriticalSpeed)> = critical
            .iter()
            .map(|c| (rpm(c.speed.abs()), hz(order * c.speed.abs()), c))
            .filter(|(x, y, _)| x.is_finite() && y.is_finite() && *x <= x_end * (1.0 + 1e-9) && *y <= y_top)
            .collect();
        crit.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut i = 0;
        while i < crit.len() {
            let mut j = i + 1;
            // within 2 % of the axes (about two marker widths)
            while j < crit.len() && ((crit[j].0 - crit[i].0) / x_end).hypot((crit[j].1 - crit[i].1) / y_top) < 0.02 {
                j += 1;
            }
            let group = &crit[i..j];
            let mut names: Vec<String> = Vec::new();
            let mut speeds: Vec<String> = Vec::new();
            for (x, y, c) in group {
                plot.series.push(Series::new("", vec![(*x, *y)], branch_color(c.whirl, c.branch)).markers_only());
                names.push(branch_name(c.whirl, c.branch));
                let v = format_rpm(*x);
                if !speeds.contains(&v) {
                    speeds.push(v);
                }
            }
            let at = (
                group.iter().map(|g| g.0).sum::<f64>() / group.len() as f64,
                group.iter().map(|g| g.1).sum::<f64>() / group.len() as f64,
            );
            plot.annotations.push(Annotation { at, text: format!("{}: {} rpm", names.join("/"), speeds.join("/")) });
            shown_critical = true;
            i = j;
        }
    }

    // legend: one colour per mode pair (while the colours are distinct), then the keys
    if pairs_shown.len() <= PlotColor::PALETTE_LEN && pairs_shown.iter().all(|&k| k < PlotColor::PALETTE_LEN) {
        for &k in &pairs_shown {
            plot.series.push(Series::key(format!("mode {}", k + 1), PlotColor::Palette(k)));
        }
    }
    if has[0] {
        plot.series.push(Series::key("forward whirl (F)", PlotColor::Gray));
    }
    if has[1] {
        plot.series.push(Series::key("backward whirl (B)", PlotColor::Gray).dashed());
    }
    if has[2] {
        plot.series.push(Series::key("unclassified whirl", PlotColor::Gray).dotted());
    }
    if show_line {
        plot.series.push(Series::key(format!("{}× running speed", format_order(order)), PlotColor::Black));
    }
    if shown_critical {
        plot.series.push(Series::key("critical speed", PlotColor::Black).markers_only());
    }
    if let (Some(first), Some(last)) = (pairs_above.first(), pairs_above.last()) {
        let which =
            if first == last { format!("mode {}", first + 1) } else { format!("modes {}–{}", first + 1, last + 1) };
        let mut note = Series::key(format!("{which} above {} Hz", format_rpm(y_top)), PlotColor::Gray);
        note.line = super::LineStyle::None;
        plot.series.push(note);
    }
    plot
}

/// Writes the Campbell diagram ([`campbell_plot`]) as PNG and SVG. `critical` are the
/// crossings with ω = order·Ω (e.g. `campbell.critical_speeds(order)`).
pub fn write_campbell(
    campbell: &Campbell,
    critical: &[CriticalSpeed],
    order: f64,
    png: &Path,
    svg: &Path,
) -> anyhow::Result<()> {
    write_line_plot(&campbell_plot(campbell, critical, order), png, svg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::tests::{check_files, cleanup, test_dir};
    use bbsim_core::analysis::{ModalResult, Mode};

    fn mode(w: f64, whirl: Whirl) -> Mode {
        Mode {
            eigenvalue: Default::default(),
            natural_frequency: w,
            damped_frequency: w,
            damping_ratio: Some(0.01),
            log_dec: None,
            whirl,
            rigid_body: false,
            overdamped: false,
            shape: None,
        }
    }

    /// Gyroscopic splitting of `pairs` mode pairs: ω = √(ω0² + (gΩ/2)²) ± gΩ/2.
    fn synthetic(pairs: usize, max_speed: f64) -> Campbell {
        let results = (0..=40)
            .map(|i| {
                let speed = max_speed * i as f64 / 40.0;
                let mut modes = Vec::new();
                for k in 0..pairs {
                    let (w0, g) = (2.0 * PI * 40.0 * (k + 1) as f64 * (k + 1) as f64, 0.15 * (k + 1) as f64);
                    let r = ((w0 * w0) + (0.5 * g * speed).powi(2)).sqrt();
                    let (f, b) = (r + 0.5 * g * speed, r - 0.5 * g * speed);
                    if speed == 0.0 {
                        modes.push(mode(b, Whirl::None));
                        modes.push(mode(f, Whirl::None));
                    } else {
                        modes.push(mode(b, Whirl::Backward));
                        modes.push(mode(f, Whirl::Forward));
                    }
                }
                modes.sort_by(|a, b| a.damped_frequency.total_cmp(&b.damped_frequency));
                ModalResult { speed, modes }
            })
            .collect();
        Campbell { results }
    }

    #[test]
    fn campbell_diagram_renders() {
        let c = synthetic(3, 2.0 * PI * 30_000.0 / 60.0);
        let crit = c.critical_speeds(1.0);
        assert!(crit.len() >= 4, "{crit:?}");
        let p = campbell_plot(&c, &crit, 1.0);
        // 1B and 1F are close together on the line: one label
        let labels: Vec<&str> = p.annotations.iter().map(|a| a.text.as_str()).collect();
        assert_eq!(labels.len(), crit.len() - 1, "{labels:?}");
        assert!(labels[0].starts_with("1B/1F: ") && labels[0].ends_with(" rpm"), "{labels:?}");
        let (ylo, yhi) = p.y_range.unwrap();
        assert_eq!(ylo, 0.0);
        let top = c.branches().iter().flat_map(|b| b.points.iter()).map(|p| hz(p.1)).fold(0.0, f64::max);
        assert!(yhi > top && yhi < 1.2 * top);
        let d = test_dir("campbell");
        let (png, svg) = (d.join("campbell.png"), d.join("campbell.svg"));
        write_campbell(&c, &crit, 1.0, &png, &svg).unwrap();
        check_files(
            &png,
            &svg,
            &[
                "Campbell diagram",
                "Rotor speed (rpm)",
                "Damped natural frequency (Hz)",
                "1× running speed",
                "forward whirl",
                "backward whirl",
                "mode 3",
            ],
        );
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains(" rpm\n"), "no critical speed label");
        assert!(text.matches("<polyline").count() > 100, "backward branches are not dashed");
        cleanup(&d);
    }

    #[test]
    fn campbell_degenerate_inputs() {
        let d = test_dir("campbell-degenerate");
        let cases = [
            ("empty", Campbell { results: vec![] }, 1.0),
            ("rest only", synthetic(2, 0.0), 1.0),
            ("no line", synthetic(2, 500.0), f64::NAN),
            ("many", synthetic(9, 3000.0), 2.0),
            ("half order", synthetic(1, 3000.0), 0.5),
        ];
        for (name, c, order) in cases {
            let crit = if order.is_finite() { c.critical_speeds(order) } else { vec![] };
            let (png, svg) = (d.join(format!("{name}.png")), d.join(format!("{name}.svg")));
            write_campbell(&c, &crit, order, &png, &svg).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
        }
        cleanup(&d);
        // more mode pairs than colours: no per-mode legend entries
        let p = campbell_plot(&synthetic(9, 3000.0), &[], f64::NAN);
        assert!(!p.series.iter().any(|s| s.label.starts_with("mode")));
        assert!(!p.series.iter().any(|s| s.label.contains("running speed")));
        // with the 1× line the frequency axis ends above the modes it reaches
        let p = campbell_plot(&synthetic(9, 3000.0), &[], 1.0);
        assert!(p.series.iter().any(|s| s.label == "1× running speed"));
        assert!(p.series.iter().any(|s| s.label == "mode 4"));
        assert!(
            p.series.iter().any(|s| s.label.starts_with("modes 5–9 above")),
            "{:?}",
            p.series.iter().map(|s| &s.label).collect::<Vec<_>>()
        );
        assert!(campbell_plot(&synthetic(1, 3000.0), &[], 0.5).series.iter().any(|s| s.label == "0.5× running speed"));
    }

    #[test]
    fn labels() {
        assert_eq!(format_rpm(3411.6), "3412");
        assert_eq!(format_rpm(12.345), "12.3");
        assert_eq!(branch_name(Whirl::Forward, 0), "1F");
        assert_eq!(branch_name(Whirl::Backward, 1), "2B");
    }
}
