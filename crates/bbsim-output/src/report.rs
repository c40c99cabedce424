//! `report.html` beside a run's outputs: one self-contained page (no network, opens from disk)
//! with the model and event, the figures of each bearing with their classes, the interactive
//! orbit, speed and force plots ([`crate::interactive`]: uPlot and the data embedded) and the
//! static plots (embedded as PNG data; they print and need no script).
//!
//! A small inline script checks the page as it loads and marks the result on `<html>`:
//! `data-report-check="ok images=N/N"` when every plot decoded, `data-report-error` on a script
//! error or a `console.error`, and the interactive plots `data-report-interactive`, so a
//! headless browser can verify it (the CLI tests do, with Debian's chromium).

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use base64::Engine as _;
use bbsim_core::figures::{Figures, Owner, Value as FigureValue};
use bbsim_core::metrics::{Regime, REGIME_FRACTIONS};
use serde_json::Value;

/// HTML-escapes text.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn num(v: &Value, digits: usize) -> String {
    match v.as_f64() {
        Some(x) if x.abs() >= 1e5 || (x != 0.0 && x.abs() < 10f64.powi(-(digits as i32))) => format!("{x:.3e}"),
        Some(x) => format!("{x:.digits$}"),
        None => "—".to_string(),
    }
}

/// Whether a class name has a badge (the RDQ and Vval classes of Tables 5 and 6).
fn is_badge(key: &str) -> bool {
    badge(&Value::from(key)) != badge(&Value::Null)
}

/// Colour of a class badge by its degradation level.
fn badge(class: &Value) -> String {
    let key = class.as_str().unwrap_or("");
    let (colour, text) = match key {
        "ideal_rocking" => ("#2e7d32", "ideal rocking · minimal"),
        "rocking_minor_bouncing" => ("#558b2f", "rocking, minor bouncing · very low"),
        "low_speed_forward_whirl" => ("#f9a825", "low-speed forward whirl · low"),
        "high_speed_forward_or_low_speed_backward_whirl" => {
            ("#ef6c00", "high-speed forward / low-speed backward whirl · high")
        }
        "high_speed_backward_whirl" => ("#c62828", "high-speed backward whirl · destructive"),
        _ => ("#757575", "—"),
    };
    format!("<span class=\"badge\" style=\"background:{colour}\">{}</span>", esc(text))
}

/// Colour of a regime in the timeline band.
fn regime_colour(key: &str) -> &'static str {
    match key {
        "free" => "#bdbdbd",
        "rocking" => "#43a047",
        "bouncing" => "#fdd835",
        "partial_rub" => "#00897b",
        "forward_whirl" => "#fb8c00",
        "backward_whirl" => "#c62828",
        "whip" => "#6a1b9a",
        _ => "#757575",
    }
}

/// The regime timeline of a bearing (`whirl.timeline` of summary.json) as a coloured band, one
/// segment per span, with its times and a legend.
pub(crate) fn regime_band(b: &Value) -> String {
    let empty = vec![];
    let spans = b["whirl"]["timeline"].as_array().unwrap_or(&empty);
    let (Some(t0), Some(t1)) =
        (spans.first().and_then(|s| s["start_s"].as_f64()), spans.last().and_then(|s| s["end_s"].as_f64()))
    else {
        return String::new();
    };
    let total = (t1 - t0).max(1e-12);
    let mut h = String::from("<div class=\"band\">");
    let mut seen: Vec<&str> = Vec::new();
    for s in spans {
        let key = s["regime"].as_str().unwrap_or("");
        let (a, e) = (s["start_s"].as_f64().unwrap_or(t0), s["end_s"].as_f64().unwrap_or(t0));
        let title = format!(
            "{} {:.2}–{:.2} s, {:+.1} revolutions{}{}",
            s["label"].as_str().map_or_else(|| key.replace('_', " "), str::to_string),
            a,
            e,
            s["net_revolutions"].as_f64().unwrap_or(0.0),
            match s["max_whirl_frequency_hz"].as_f64() {
                Some(f) if f > 0.0 => format!(", up to {f:.0} Hz"),
                _ => String::new(),
            },
            match s["touches_per_revolution"].as_f64() {
                Some(r) => format!(", {r:.2} touches a revolution"),
                None => String::new(),
            }
        );
        let _ = write!(
            h,
            "<span style=\"width:{:.4}%;background:{}\" title=\"{}\"></span>",
            100.0 * (e - a) / total,
            regime_colour(key),
            esc(&title)
        );
        if !seen.contains(&key) {
            seen.push(key);
        }
    }
    let _ = write!(
        h,
        "</div><div class=\"bandaxis\"><span>{t0:.2} s</span><span>{t1:.2} s</span></div><div class=\"legend\">"
    );
    for key in seen {
        let _ = write!(
            h,
            "<span><i style=\"background:{}\"></i>{}</span>",
            regime_colour(key),
            esc(&key.replace('_', " "))
        );
    }
    h + "</div>"
}

fn image(out: &Path, file: &str, alt: &str) -> Result<String> {
    let bytes = std::fs::read(out.join(file)).with_context(|| format!("reading {file} for the report"))?;
    let b64 = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!(
        "<figure><img alt=\"{}\" src=\"data:image/png;base64,{b64}\"><figcaption>{}</figcaption></figure>",
        esc(alt),
        esc(alt)
    ))
}

/// Writes `report.html` in `out` from the run's summary document and its PNG plots.
pub fn write_report(
    out: &Path,
    summary: &Value,
    figures: &Figures,
    model: &bbsim_core::Model,
    orbit_files: &[(String, String)],
    interactive: &Value,
) -> Result<()> {
    let mut h = String::new();
    let name = summary["model"].as_str().unwrap_or("model");
    let _ = write!(
        h,
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>bbsim drop report: {title}</title>
<style>
body {{ font-family: "DejaVu Sans", Arial, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }}
h1 {{ font-size: 1.6em; }} h2 {{ font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: .2em; }}
table {{ border-collapse: collapse; margin: .5em 0 1em; }}
td, th {{ border: 1px solid #ddd; padding: .3em .7em; text-align: left; }}
th {{ background: #f3f3f3; }} td.n {{ text-align: right; font-variant-numeric: tabular-nums; }}
.badge {{ color: #fff; border-radius: .3em; padding: .1em .5em; font-size: .9em; }}
figure {{ display: inline-block; margin: .5em; }} img {{ max-width: 520px; border: 1px solid #eee; }}
figcaption {{ font-size: .85em; color: #555; }} .note {{ color: #555; font-size: .9em; }}
.orbit {{ display: inline-block; vertical-align: top; width: 530px; margin: .5em; }} .orbit figure {{ margin: 0; }}
.band {{ display: flex; height: 14px; border: 1px solid #999; }} .band span {{ display: block; height: 100%; }}
.bandaxis {{ display: flex; justify-content: space-between; font-size: .8em; color: #555; }}
.legend span {{ font-size: .8em; margin-right: .8em; }} .legend i {{ display: inline-block; width: .8em; height: .8em; margin-right: .3em; vertical-align: middle; }}
.warn {{ color: #8a4b00; font-size: .9em; }}
</style>
{interactive_style}<script>
window.addEventListener('error', function (e) {{ document.documentElement.setAttribute('data-report-error', String(e.message)); }});
(function () {{
  var error = console.error;
  console.error = function () {{
    document.documentElement.setAttribute('data-report-error', 'console.error: ' + Array.prototype.join.call(arguments, ' '));
    return error.apply(console, arguments);
  }};
}})();
window.addEventListener('load', function () {{
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; i++) {{ if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++; }}
  document.documentElement.setAttribute('data-report-check', (ok === imgs.length ? 'ok' : 'broken') + ' images=' + ok + '/' + imgs.length);
}});
</script>
</head>
<body>
<h1>Drop report: {title}</h1>
<p class="note">bbsim {version} · {simulated} s simulated in {wall} s</p>
"#,
        title = esc(name),
        version = esc(summary["bbsim_version"].as_str().unwrap_or("")),
        simulated = num(&summary["simulated_s"], 3),
        wall = num(&summary["wall_s"], 2),
        interactive_style = if interactive.is_null() { String::new() } else { crate::interactive::style() },
    );

    // the warnings of the model and of the run, first: they qualify every figure below
    if let Some(ws) = summary["warnings"].as_array().filter(|w| !w.is_empty()) {
        h += "<h2>Warnings</h2>\n<ul class=\"warnings\">\n";
        for w in ws {
            let key = w["key"].as_str().map(|k| format!("<code>{}</code>: ", esc(k))).unwrap_or_default();
            let _ = writeln!(
                h,
                "<li class=\"warn\">{key}{} <span class=\"note\">[{}]</span></li>",
                esc(w["message"].as_str().unwrap_or("")),
                esc(w["code"].as_str().unwrap_or(""))
            );
        }
        h += "</ul>\n";
    }
    if let Some(e) = summary["error"].as_str() {
        let _ = writeln!(h, "<p class=\"warn\"><b>The run stopped early:</b> {}</p>", esc(e));
    }

    // model and event
    let e = &model.event;
    let failure = match &e.failure {
        bbsim_core::model::Failure::AtTime(t) => format!("at {t} s"),
        bbsim_core::model::Failure::AtAngle { angle, not_before, .. } => {
            format!("when the rotor passes {:.1}° (not before {not_before} s)", angle.to_degrees())
        }
        bbsim_core::model::Failure::Never => "never (levitated throughout)".to_string(),
    };
    let failure = format!(
        "{failure}: Table 8 mode {} ({}), {}",
        summary["failure_mode"],
        summary["failure_mode_description"].as_str().unwrap_or(""),
        summary["failing_ambs"]
            .as_array()
            .map(|a| a.iter().filter_map(|v| v.as_str()).collect::<Vec<_>>().join(", "))
            .unwrap_or_default()
    );
    let solver = &summary["solver"];
    let rows = [
        (
            "rotor",
            format!(
                "{}, {:.2} kg",
                if model.rotor.kind == bbsim_core::model::rotor::RotorKind::Rigid {
                    "rigid"
                } else {
                    "flexible (modal)"
                },
                model.rotor.total_mass()
            ),
        ),
        (
            "spin",
            format!(
                "{} rpm, {}",
                num(&summary["initial_speed_rpm"], 0),
                summary["spin_direction"].as_str().unwrap_or("")
            ),
        ),
        ("failure", failure),
        ("end of the run", format!("{} s", e.end_time)),
        ("final rotor speed", format!("{} rpm", num(&summary["final_speed_rpm"], 0))),
        (
            "solver",
            format!(
                "{} rtol {:e}, {} steps, {} contact events, {} samples at {} Hz",
                solver["method"].as_str().unwrap_or(""),
                solver["rtol"].as_f64().unwrap_or(f64::NAN),
                // a count, written as a number figure (109462.0)
                summary["steps"].as_f64().map_or_else(|| "—".into(), |n| format!("{n:.0}")),
                solver["contact_events"],
                solver["samples"],
                num(&solver["sample_rate_hz"], 0)
            ),
        ),
    ];
    let mut rows = rows.to_vec();
    for l in &model.loads {
        rows.push((
            "external load",
            format!("{}: {}", crate::describe::place(model, l.node), crate::describe::load(l)),
        ));
    }
    for r in &model.runout {
        rows.push(("run-out", crate::describe::runout(model, r)));
    }
    h += "<h2>Model and event</h2>\n<table>\n";
    for (k, v) in rows {
        let _ = writeln!(h, "<tr><th>{}</th><td>{}</td></tr>", esc(k), esc(&v));
    }
    h += "</table>\n";

    // figures per bearing
    let empty = vec![];
    let bearings = summary["bearings"].as_array().unwrap_or(&empty);
    h += "<h2>Severity (thesis chapter 5)</h2>\n<table>\n<tr><th>figure</th>";
    for b in bearings {
        let _ = write!(h, "<th>{}</th>", esc(b["name"].as_str().unwrap_or("")));
    }
    h += "</tr>\n";
    let row = |h: &mut String, label: &str, f: &dyn Fn(&Value) -> String| {
        let _ = write!(h, "<tr><th>{}</th>", esc(label));
        for b in bearings {
            let _ = write!(h, "<td class=\"n\">{}</td>", f(b));
        }
        h.push_str("</tr>\n");
    };
    // every figure of the bearings, in the order the run writes them (a row none has is left
    // out); the regime shares in one row
    let owners = crate::figures::parts(figures, "bearings");
    let cell = |o: &Owner, key: &str| -> String {
        match figures.of(o).find(|e| e.figure.key == key) {
            Some(e) if e.figure.is_class() => match &e.value {
                FigureValue::Class(c) if is_badge(c) => badge(&Value::from(c.as_str())),
                _ => esc(&crate::figures::shown(e)),
            },
            Some(e) => crate::figures::shown(e),
            None => "—".into(),
        }
    };
    if let Some(first) = owners.first() {
        for e in figures.of(first) {
            let key = e.figure.key;
            if REGIME_FRACTIONS.iter().any(|f| f.key == key) {
                if key == REGIME_FRACTIONS[0].key {
                    row(&mut h, "whirl windows by regime (%)", &|b| {
                        let o = Owner::bearing(b["name"].as_str().unwrap_or(""));
                        let shares: Vec<String> = REGIME_FRACTIONS
                            .iter()
                            .zip(Regime::ALL)
                            .filter_map(|(f, r)| {
                                let v = figures.part_value(o.name()?, f.key)?;
                                (v > 0.0).then(|| format!("{} {:.0}", r.key().replace('_', " "), 100.0 * v))
                            })
                            .collect();
                        if shares.is_empty() {
                            "—".into()
                        } else {
                            esc(&shares.join(" · "))
                        }
                    });
                }
                continue;
            }
            if owners.iter().all(|o| figures.of(o).any(|x| x.figure.key == key && x.value == FigureValue::None)) {
                continue;
            }
            row(&mut h, &crate::figures::shown_label(e), &|b| {
                cell(&Owner::bearing(b["name"].as_str().unwrap_or("")), key)
            });
        }
    }
    row(&mut h, "classes agree with the motion", &|b| {
        let c = &b["class_check"];
        let yes = |v: &Value| match v.as_bool() {
            Some(true) => "yes",
            Some(false) => "no",
            None => "—",
        };
        format!(
            "{}: RDQ {}, Vval {}",
            esc(&c["regime"].as_str().unwrap_or("—").replace('_', " ")),
            yes(&c["rdq_class_agrees"]),
            yes(&c["vval_class_agrees"])
        )
    });
    h += "</table>\n";
    for b in bearings {
        for n in b["class_check"]["notes"].as_array().unwrap_or(&empty) {
            let _ = writeln!(
                h,
                "<p class=\"warn\">{}: {}</p>",
                esc(b["name"].as_str().unwrap_or("")),
                esc(n.as_str().unwrap_or(""))
            );
        }
    }
    let mut notes = Vec::new();
    if let Some(b) = bearings.first() {
        if let Some(m) = b["rdq_details"]["rotor_mass"].as_str() {
            notes.push(format!("RDQ's centripetal force (5.4) uses the {m}."));
        }
        if b["vval_details"]["vvala_short_record"] == Value::Bool(true) {
            notes.push("The drop is shorter than the Vvala window: Vvala is over the whole drop.".into());
        }
        if b["vval_details"]["vval_short_record"] == Value::Bool(true) {
            notes.push("The drop is shorter than the Vval window: Vval is over the whole drop.".into());
        }
    }
    notes.push(
        "The figures are over the record from the failure on. The classes of Tables 5 and 6 are the thesis' guide values (Table 6 for n = 1 000 at 10 kHz)."
            .into(),
    );
    for n in notes {
        let _ = writeln!(h, "<p class=\"note\">{}</p>", esc(&n));
    }

    // the AMBs' figures
    let ambs = crate::figures::parts(figures, "ambs");
    if let Some(first) = ambs.first() {
        h += "<h2>AMBs</h2>\n<table>\n<tr><th>figure</th>";
        for o in &ambs {
            let _ = write!(h, "<th>{}</th>", esc(o.name().unwrap_or("")));
        }
        h += "</tr>\n";
        for e in figures.of(first) {
            let _ = write!(h, "<tr><th>{}</th>", esc(&crate::figures::shown_label(e)));
            for o in &ambs {
                let v = figures.of(o).find(|x| x.figure.key == e.figure.key).map_or("—".into(), crate::figures::shown);
                let _ = write!(h, "<td class=\"n\">{}</td>", esc(&v));
            }
            h += "</tr>\n";
        }
        h += "</table>\n";
    }

    // the interactive plots, then the static ones
    if !interactive.is_null() {
        let bands: Vec<String> = bearings.iter().map(regime_band).collect();
        h += &crate::interactive::section(interactive, &bands);
    }
    h += "<h2>Orbits</h2>\n<p class=\"note\">Each orbit is coloured by time (grey: levitated; dark to light: the drop in six spans, named in its legend) and drawn again as six small multiples, one per span with its regime. Under each orbit, the regime timeline from the failure on (windows of 0.1 s; hover a segment for its times, its net revolutions in the spin direction and its whirl frequency).</p>\n";
    for (i, (file, label)) in orbit_files.iter().enumerate() {
        let band = bearings.get(i).map(regime_band).unwrap_or_default();
        h += &format!("<div class=\"orbit\">{}{band}</div>", image(out, file, label)?);
        // the same orbit as small multiples, one panel per sixth of the drop
        let spans = file.replacen("orbit_", "orbit_spans_", 1);
        if out.join(&spans).exists() {
            h += &image(out, &spans, &format!("{label}, in six spans of time (colour: time, as above)"))?;
        }
    }
    // the full-spectrum cascades, when the run drew them
    let cascades: Vec<String> = orbit_files
        .iter()
        .map(|(file, _)| file.replacen("orbit_", "full_spectrum_", 1))
        .filter(|f| out.join(f).exists())
        .collect();
    if !cascades.is_empty() {
        h += "\n<h2>Full spectrum</h2>\n<p class=\"note\">The short-time spectrum of the orbit x + i·y against time: forward whirl (with the spin) at positive frequencies, backward at negative ones; dashed: the running speed's 1×, ½× and −1×. A subsynchronous line near ½× is bouncing or a rub locked to half the speed.</p>\n";
        for f in &cascades {
            let name = f.trim_start_matches("full_spectrum_").trim_end_matches(".png");
            h += &image(out, f, &format!("full spectrum at {name} (dB re 1 µm)"))?;
        }
    }
    h += "\n<h2>Speeds and contact forces</h2>\n";
    h += &image(out, "speeds.png", "rotor and inner-race speeds")?;
    h += &image(out, "contact_forces.png", "backup-bearing contact forces")?;
    let temperatures = format!("{}.png", crate::drop::TEMPERATURE_PLOT);
    if out.join(&temperatures).exists() {
        h += "\n<h2>Temperatures</h2>\n";
        h += &image(out, &temperatures, "journal (solid) and inner-race (dashed) temperatures of the backup bearings")?;
    }
    h += "\n<p class=\"note\">Data: summary.json, timeseries.parquet (pandas: <code>pd.read_parquet</code>; MATLAB: <code>parquetread</code>).</p>\n";
    if !interactive.is_null() {
        h += &crate::interactive::scripts(interactive);
    }
    h += "</body>\n</html>\n";
    std::fs::write(out.join("report.html"), h).context("writing report.html")?;
    Ok(())
}
