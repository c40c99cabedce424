//! Validation studies (`bbsim validate`): the thesis' own validation study (chapter 6.2) rerun on
//! a model: the drop speeds of Figures 34–40, each at several failure instants, with the orbit
//! grid (speed by bearing), every run's regime timeline beside the thesis' words, and Vval /
//! Vvala per speed. The study is a file (`examples/validation/thesis_ch6.toml`); the core does
//! the physics, this module runs, tabulates and draws.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use base64::Engine as _;
use bbsim_core::metrics::{BearingOutcome, Expectation, Regime, Severity, Verdict};
use bbsim_core::model::Failure;
use bbsim_core::simulation::Simulation;
use bbsim_core::units::{Dim, RPM};

use crate::analyze::quantity;
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::json;

use crate::plot::{render_png, LinePlot, Series, HEIGHT, WIDTH};
use crate::report::{esc, regime_band};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    version: u32,
    pub name: String,
    #[serde(default = "default_base")]
    base: String,
    #[serde(default = "default_instants")]
    instants: usize,
    #[serde(default = "default_first")]
    first_failure: String,
    #[serde(default = "default_drop")]
    drop: String,
    pub speeds: Vec<SpeedCase>,
    #[serde(default)]
    severity: SeverityWords,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedCase {
    pub speed: String,
    #[serde(default)]
    figure: String,
    #[serde(default)]
    thesis: String,
    /// What the drops at this speed must show ([`bbsim_core::metrics::Expectation`]).
    #[serde(default)]
    expect: toml::Table,
}

impl SpeedCase {
    /// The expectations of this speed (checked when the study is read).
    pub fn expectation(&self) -> Expectation {
        Expectation::from_table(&self.expect).unwrap_or_default()
    }
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct SeverityWords {
    #[serde(default)]
    vval: String,
    #[serde(default)]
    vvala: String,
}

fn default_base() -> String {
    "thesis_rig".into()
}
fn default_instants() -> usize {
    4
}
fn default_first() -> String {
    "1 s".into()
}
fn default_drop() -> String {
    "6 s".into()
}

/// One drop of the study and what is kept of it.
pub struct Drop {
    /// Index into the study's speeds.
    pub speed: usize,
    pub instant: usize,
    pub failure_s: f64,
    pub final_rpm: f64,
    pub wall_s: f64,
    /// (bearing, clearance, severity).
    pub bearings: Vec<(String, f64, Severity)>,
    /// Rotor centre at each bearing after the failure, µm, every second sample; kept for the
    /// first instant only (the grid draws it).
    orbits: Vec<Vec<(f64, f64)>>,
    pub error: Option<String>,
}

/// A study that ran: its file and its drops, by speed and instant.
pub struct Study {
    pub file: StudyFile,
    pub drops: Vec<Drop>,
}

impl Study {
    /// The verdicts of each speed's expectations, in the order of the file's speeds (speed index,
    /// verdict).
    pub fn verdicts(&self) -> Vec<(usize, Verdict)> {
        verdicts(&self.file, &self.drops)
    }
}

fn verdicts(study: &StudyFile, drops: &[Drop]) -> Vec<(usize, Verdict)> {
    let mut out = Vec::new();
    for (i, sp) in study.speeds.iter().enumerate() {
        let outcomes: Vec<Vec<BearingOutcome<'_>>> = drops
            .iter()
            .filter(|d| d.speed == i)
            .map(|d| {
                d.bearings
                    .iter()
                    .map(|(name, _, sv)| BearingOutcome { name, whirl: &sv.whirl, vval: sv.vval.vval })
                    .collect()
            })
            .collect();
        out.extend(sp.expectation().judge(&outcomes).into_iter().map(|v| (i, v)));
    }
    out
}

/// Runs the study in `file` (or the built-in chapter 6 study) on `jobs` threads (default: all
/// cores) and writes its page and tables; `on_drop(drops)` after each drop, with the number of drops
/// of the study.
pub fn validate(file: Option<&Path>, out: &Path, jobs: Option<usize>, on_drop: impl Fn(usize) + Sync) -> Result<Study> {
    let (text, dir) = match file {
        Some(p) => (std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?, p.parent()),
        None => (THESIS_CH6.to_string(), None),
    };
    let label = file.map_or("the built-in chapter 6 study".to_string(), |p| p.display().to_string());
    let study: StudyFile = toml::from_str(&text).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    if study.version != 1 {
        bail!("{label}: version = {}: expected 1", study.version);
    }
    for (i, sp) in study.speeds.iter().enumerate() {
        let e = Expectation::from_table(&sp.expect).map_err(|m| anyhow::anyhow!("{label}: speeds[{i}].{m}"))?;
        let n = study.instants;
        if e.ends_rocking.is_some_and(|k| k > n) || e.forward_whirl_first.is_some_and(|k| k > n) {
            bail!("{label}: speeds[{i}].expect: a count above the {n} failure instants per speed");
        }
    }
    if study.instants == 0 || study.instants > 64 {
        bail!("{label}: instants = {}: expected 1 to 64 failure instants per speed", study.instants);
    }
    if study.speeds.is_empty() {
        bail!("{label}: no [[speeds]]");
    }
    let first = quantity(&study.first_failure, Dim::TIME, "first_failure")?;
    let drop = quantity(&study.drop, Dim::TIME, "drop")?;
    if !(first >= 0.0 && drop > 0.0 && drop <= 60.0) {
        bail!("{label}: first_failure must not be negative and drop must be from 0 to 60 s");
    }
    // each drop simulates up to first_failure + one revolution + drop: bounded as `bbsim run` is
    let most = crate::drop::MAX_SIMULATED_S;
    if !(first + drop <= most) {
        bail!(
            "{label}: first_failure = {:?} with drop = {:?}: each drop would simulate {:.3e} s, more than the {most} s \
             that `bbsim run` allows (the AMBs settle in about 1 s: first_failure = \"1 s\")",
            study.first_failure,
            study.drop,
            first + drop
        );
    }
    let mut speeds = Vec::new();
    for (i, s) in study.speeds.iter().enumerate() {
        let w = quantity(&s.speed, Dim::ANGULAR_SPEED, &format!("speeds[{i}].speed"))?;
        if w.is_nan() || w <= 0.0 {
            bail!("{label}: speeds[{i}].speed = {:?}: expected a positive speed", s.speed);
        }
        speeds.push(w);
    }
    let base = if study.base == "thesis_rig" {
        bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").map_err(|e| anyhow::anyhow!("{e}"))?
    } else {
        let p: PathBuf = dir.map_or_else(|| PathBuf::from(&study.base), |d| d.join(&study.base));
        bbsim_core::io::load_model(&p).map_err(|e| anyhow::anyhow!("{e}"))?
    };
    let cases: Vec<(usize, usize, f64)> = speeds
        .iter()
        .enumerate()
        .flat_map(|(i, &w)| {
            let n = study.instants;
            (0..n).map(move |k| (i, k, first + k as f64 / n as f64 * std::f64::consts::TAU / w))
        })
        .collect();
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.unwrap_or(0)).build()?;
    let mut drops: Vec<Drop> = pool.install(|| {
        cases
            .par_iter()
            .map(|&(i, k, tf)| {
                let d = run_one(&base, i, k, speeds[i], tf, tf + drop);
                on_drop(cases.len());
                d
            })
            .collect()
    });
    drops.sort_by_key(|d| (d.speed, d.instant));
    write_outputs(&study, &speeds, &drops, out)?;
    Ok(Study { file: study, drops })
}

/// The table of the verdicts for validation.html (empty without expectations).
fn checks_html(study: &StudyFile, checks: &[(usize, Verdict)]) -> String {
    if checks.is_empty() {
        return String::new();
    }
    let met = checks.iter().filter(|(_, v)| v.pass).count();
    let mut h = format!(
        "<h2>The thesis' words as numbers: {met} of {} criteria met</h2>\n<table><tr><th>speed</th><th>criterion</th><th>bearing</th><th>expected</th><th>measured</th><th></th></tr>\n",
        checks.len()
    );
    for (i, v) in checks {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td class=\"n\">{}</td><td>{}</td></tr>",
            esc(&study.speeds[*i].speed),
            v.criterion,
            esc(&v.bearing),
            esc(&v.expected),
            esc(&v.measured),
            if v.pass { "met" } else { "<b>not met</b>" }
        );
    }
    h + "</table>\n"
}

/// The built-in study (examples/validation/thesis_ch6.toml).
const THESIS_CH6: &str = include_str!("../../../examples/validation/thesis_ch6.toml");

fn run_one(base: &bbsim_core::Model, speed: usize, instant: usize, w: f64, tf: f64, end: f64) -> Drop {
    let mut model = base.clone();
    model.event.drop_speed = w;
    model.event.failure = Failure::AtTime(tf);
    model.event.end_time = end;
    let mut d = Drop {
        speed,
        instant,
        failure_s: tf,
        final_rpm: f64::NAN,
        wall_s: 0.0,
        bearings: Vec::new(),
        orbits: Vec::new(),
        error: None,
    };
    let mut sim = match Simulation::new(&model) {
        Ok(s) => s,
        Err(e) => {
            d.error = Some(e.to_string());
            return d;
        }
    };
    let ch = sim.channels();
    let cols: Vec<(usize, usize)> = sim
        .system
        .bearings
        .iter()
        .filter_map(|b| {
            let x = ch.iter().position(|c| *c == format!("{}_x_m", b.name))?;
            let y = ch.iter().position(|c| *c == format!("{}_y_m", b.name))?;
            Some((x, y))
        })
        .collect();
    let keep_orbits = instant == 0;
    let mut orbits = vec![Vec::new(); cols.len()];
    let mut k = 0usize;
    let t0 = std::time::Instant::now();
    let r = sim.run(
        |s| {
            if keep_orbits && s[0] >= tf && k.is_multiple_of(2) {
                for (o, &(x, y)) in orbits.iter_mut().zip(&cols) {
                    o.push((s[x] * 1e6, s[y] * 1e6));
                }
            }
            k += 1;
        },
        |_, _| {},
    );
    d.wall_s = t0.elapsed().as_secs_f64();
    d.orbits = orbits;
    match r {
        Ok(s) => {
            d.final_rpm = s.final_speed_rpm();
            d.bearings = s
                .bearings
                .iter()
                .zip(&sim.system.bearings)
                .filter_map(|(b, p)| Some((b.name.clone(), p.params.contact.clearance, b.severity.clone()?)))
                .collect();
        }
        Err(e) => d.error = Some(e.to_string()),
    }
    d
}

fn timeline_json(sv: &Severity) -> serde_json::Value {
    json!({ "whirl": { "timeline": sv.whirl.timeline.iter().map(crate::drop::span_json).collect::<Vec<_>>() } })
}

/// The shares of the windows rocking, bouncing, in partial rub, in forward and in backward whirl.
pub fn regime_shares(sv: &Severity) -> [f64; 5] {
    [Regime::Rocking, Regime::Bouncing, Regime::PartialRub, Regime::ForwardWhirl, Regime::BackwardWhirl]
        .map(|r| sv.whirl.fraction(r))
}

/// Net revolutions of the bouncing spans, in the spin direction.
pub fn lean(sv: &Severity) -> f64 {
    sv.whirl.timeline.iter().filter(|s| s.regime == Regime::Bouncing).map(|s| s.net_revolutions).sum()
}

fn write_outputs(study: &StudyFile, speeds: &[f64], drops: &[Drop], out: &Path) -> Result<()> {
    // validation.csv and validation.json: one row per run and bearing
    let mut csv = String::from(
        "speed_rpm,failure_s,bearing,dominant,rocking,bouncing,partial_rub,forward_whirl,backward_whirl,bouncing_lean_rev,vval,vvala,rdq,final_speed_rpm,wall_s,error\n",
    );
    let mut rows = Vec::new();
    for d in drops {
        let rpm = speeds[d.speed] / RPM;
        if let Some(e) = &d.error {
            let _ = writeln!(csv, "{rpm},{},,,,,,,,,,,,,{},\"{}\"", d.failure_s, d.wall_s, e.replace('"', "'"));
            rows.push(json!({ "speed_rpm": rpm, "failure_s": d.failure_s, "error": e }));
            continue;
        }
        for (name, _, sv) in &d.bearings {
            let f = |r: Regime| sv.whirl.fraction(r);
            let rdq = sv.rdq.map_or(f64::NAN, |r| r.rdq);
            let [r, b, pr, fw, bw] = regime_shares(sv);
            let _ = writeln!(
                csv,
                "{rpm},{},{name},{},{r},{b},{pr},{fw},{bw},{},{},{},{},{},{},",
                d.failure_s,
                sv.whirl.dominant.key(),
                lean(sv),
                sv.vval.vval,
                sv.vvala.vval,
                if rdq.is_finite() { rdq.to_string() } else { String::new() },
                d.final_rpm,
                d.wall_s
            );
            let mut o = timeline_json(sv);
            if let Some(m) = o.as_object_mut() {
                m.insert("speed_rpm".into(), json!(rpm));
                m.insert("failure_s".into(), json!(d.failure_s));
                m.insert("bearing".into(), json!(name));
                m.insert("vval".into(), json!(sv.vval.vval));
                m.insert("vvala".into(), json!(sv.vvala.vval));
                m.insert("rdq".into(), json!(sv.rdq.map(|r| r.rdq)));
                m.insert(
                    "fractions".into(),
                    json!(Regime::ALL
                        .iter()
                        .map(|r| (r.key().to_string(), json!(f(*r))))
                        .collect::<serde_json::Map<_, _>>()),
                );
                m.insert("final_speed_rpm".into(), json!(d.final_rpm));
            }
            rows.push(o);
        }
    }
    crate::files::write(&out.join("validation.csv"), csv)?;
    let checks = verdicts(study, drops);
    let mut ccsv = String::from("speed_rpm,criterion,bearing,expected,measured,pass\n");
    for (i, v) in &checks {
        let _ = writeln!(
            ccsv,
            "{},{},{},{},{},{}",
            speeds[*i] / RPM,
            v.criterion,
            v.bearing,
            v.expected,
            v.measured,
            v.pass
        );
    }
    crate::files::write(&out.join("checks.csv"), ccsv)?;
    let doc = json!({
        "checks": checks.iter().map(|(i, v)| json!({
            "speed_rpm": speeds[*i] / RPM, "criterion": v.criterion, "bearing": v.bearing,
            "expected": v.expected, "measured": v.measured, "pass": v.pass,
        })).collect::<Vec<_>>(),
        "study": study.name,
        "bbsim_version": env!("CARGO_PKG_VERSION"),
        "speeds": study.speeds.iter().map(|s| json!({ "speed": s.speed, "figure": s.figure, "thesis": s.thesis })).collect::<Vec<_>>(),
        "runs": rows,
    });
    crate::files::write(&out.join("validation.json"), serde_json::to_string_pretty(&doc)?)?;

    // the orbit grid: one row per speed, one column per bearing, the first instant's orbit
    let nb = drops.iter().map(|d| d.orbits.len()).max().unwrap_or(0).max(1);
    let (cw, chh) = ((WIDTH / 2) as usize, (HEIGHT / 2) as usize);
    let mut grid = vec![255u8; cw * nb * chh * speeds.len() * 3];
    for (i, sp) in study.speeds.iter().enumerate() {
        let Some(d) = drops.iter().find(|d| d.speed == i && d.instant == 0) else { continue };
        for b in 0..nb {
            let (name, c) =
                d.bearings.get(b).map_or((format!("bearing {}", b + 1), f64::NAN), |(n, c, _)| (n.clone(), *c));
            let mut p = LinePlot::new(format!("{} · {} · {name}", sp.speed, sp.figure), "x (µm)", "y (µm)");
            p.legend = false;
            // coloured by time as `run`'s orbits: the drop's samples (uniform in time) in
            // ORBIT_SPANS spans, dark to light
            if let Some(o) = d.orbits.get(b) {
                let per = o.len().div_ceil(crate::drop::ORBIT_SPANS).max(1);
                for k in 0..crate::drop::ORBIT_SPANS {
                    let (i, j) = ((k * per).min(o.len()), ((k + 1) * per + 1).min(o.len()));
                    if j > i {
                        p.series.push(Series::new("", o[i..j].to_vec(), crate::drop::span_colour(k)));
                    }
                }
            }
            if c.is_finite() {
                p.circles.push(((0.0, 0.0), c * 1e6));
                let r = c * 1e6 * 1.15;
                p.x_range = Some((-r, r));
                p.y_range = Some((-r, r));
            }
            p.equal_axes = true;
            let px = render_png(&p)?;
            // 2×2 box filter into the cell
            for y in 0..chh {
                for x in 0..cw {
                    for ch in 0..3 {
                        let at = |yy: usize, xx: usize| px[(yy * WIDTH as usize + xx) * 3 + ch] as u32;
                        let v = (at(2 * y, 2 * x)
                            + at(2 * y + 1, 2 * x)
                            + at(2 * y, 2 * x + 1)
                            + at(2 * y + 1, 2 * x + 1)
                            + 2)
                            / 4;
                        grid[((i * chh + y) * cw * nb + b * cw + x) * 3 + ch] = v as u8;
                    }
                }
            }
        }
    }
    let (gw, gh) = ((cw * nb) as u32, (chh * speeds.len()) as u32);
    image::save_buffer_with_format(
        out.join("orbit_grid.png"),
        &grid,
        gw,
        gh,
        image::ColorType::Rgb8,
        image::ImageFormat::Png,
    )
    .context("writing orbit_grid.png")?;

    // validation.html
    let png = std::fs::read(out.join("orbit_grid.png"))?;
    let b64 = base64::engine::general_purpose::STANDARD.encode(png);
    let mut h = String::new();
    let _ = write!(
        h,
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>bbsim validation: {title}</title>
<style>
body {{ font-family: "DejaVu Sans", Arial, sans-serif; margin: 2em auto; max-width: 1250px; color: #222; }}
table {{ border-collapse: collapse; margin: .5em 0 1em; }} td, th {{ border: 1px solid #ddd; padding: .3em .6em; text-align: left; vertical-align: top; }}
th {{ background: #f3f3f3; }} td.n {{ text-align: right; font-variant-numeric: tabular-nums; }} .note {{ color: #555; font-size: .9em; }}
.band {{ display: flex; height: 12px; border: 1px solid #999; width: 260px; }} .band span {{ display: block; height: 100%; }}
.bandaxis {{ display: flex; justify-content: space-between; font-size: .75em; color: #555; width: 262px; }}
.legend span {{ font-size: .75em; margin-right: .6em; }} .legend i {{ display: inline-block; width: .7em; height: .7em; margin-right: .2em; }}
img {{ max-width: 100%; border: 1px solid #eee; }}
</style>
<script>window.addEventListener('load', function () {{ var i = document.images, ok = 0; for (var k = 0; k < i.length; k++) if (i[k].complete && i[k].naturalWidth > 0) ok++; document.documentElement.setAttribute('data-report-check', (ok === i.length ? 'ok' : 'broken') + ' images=' + ok + '/' + i.length); }});</script>
</head><body>
<h1>Validation: {title}</h1>
<p class="note">bbsim {version}. {n} drops: {ns} speeds × {ni} failure instants evenly spaced over one revolution (one run is one outcome). The thesis' words are for its simulation and experiment alike (§6.2). Regimes per 0.1 s window: whirl needs the rotor in contact while it goes round; bouncing that goes round is "bouncing" with its lean in revolutions (hover a band).</p>
{checks}<h2>Orbits, speed by bearing (first failure instant)</h2>
<p class="note">Each orbit from the failure on, coloured by time in six equal spans, dark to light (viridis), as `bbsim run`'s orbits.</p>
<img alt="orbit grid" src="data:image/png;base64,{b64}">
<h2>Regimes, run by run, beside the thesis</h2>
<table><tr><th>speed</th><th>thesis (§6.2)</th><th>failure (s)</th>"#,
        title = esc(&study.name),
        version = env!("CARGO_PKG_VERSION"),
        n = drops.len(),
        ns = speeds.len(),
        ni = study.instants,
        checks = checks_html(study, &checks),
    );
    for b in 0..nb {
        let name = drops.iter().find_map(|d| d.bearings.get(b).map(|x| x.0.clone())).unwrap_or_default();
        let _ = write!(h, "<th>{} timeline</th>", esc(&name));
    }
    h += "</tr>\n";
    for (i, sp) in study.speeds.iter().enumerate() {
        let runs: Vec<&Drop> = drops.iter().filter(|d| d.speed == i).collect();
        for (k, d) in runs.iter().enumerate() {
            h += "<tr>";
            if k == 0 {
                let _ = write!(
                    h,
                    "<td rowspan=\"{n}\">{}<br><span class=\"note\">{}</span></td><td rowspan=\"{n}\">{}</td>",
                    esc(&sp.speed),
                    esc(&sp.figure),
                    esc(&sp.thesis),
                    n = runs.len()
                );
            }
            let _ = write!(h, "<td class=\"n\">{:.6}</td>", d.failure_s);
            if let Some(e) = &d.error {
                let _ = write!(h, "<td colspan=\"{nb}\">failed: {}</td>", esc(e));
            } else {
                for (_, _, sv) in &d.bearings {
                    let _ = write!(
                        h,
                        "<td>{}<span class=\"note\">lean {:+.1} rev</span></td>",
                        regime_band(&timeline_json(sv)),
                        lean(sv)
                    );
                }
            }
            h += "</tr>\n";
        }
    }
    h += "</table>\n<h2>Vval and Vvala per speed (range over the failure instants)</h2>\n<table><tr><th>speed</th>";
    for b in 0..nb {
        let name = drops.iter().find_map(|d| d.bearings.get(b).map(|x| x.0.clone())).unwrap_or_default();
        let _ = write!(h, "<th>{0} Vval</th><th>{0} Vvala</th>", esc(&name));
    }
    h += "</tr>\n";
    for (i, sp) in study.speeds.iter().enumerate() {
        let _ = write!(h, "<tr><td>{}</td>", esc(&sp.speed));
        for b in 0..nb {
            let vals = |f: &dyn Fn(&Severity) -> f64| {
                let v: Vec<f64> =
                    drops.iter().filter(|d| d.speed == i).filter_map(|d| d.bearings.get(b)).map(|x| f(&x.2)).collect();
                let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, c), x| (a.min(*x), c.max(*x)));
                if v.is_empty() {
                    "—".to_string()
                } else {
                    format!("{lo:.0} – {hi:.0}")
                }
            };
            let _ = write!(
                h,
                "<td class=\"n\">{}</td><td class=\"n\">{}</td>",
                vals(&|s| s.vval.vval),
                vals(&|s| s.vvala.vval)
            );
        }
        h += "</tr>\n";
    }
    h += "</table>\n";
    for w in [&study.severity.vvala, &study.severity.vval] {
        if !w.is_empty() {
            let _ = writeln!(h, "<p class=\"note\">Thesis, {}</p>", esc(w));
        }
    }
    h += "<p class=\"note\">Data: validation.csv, validation.json (one row per run and bearing).</p>\n</body></html>\n";
    std::fs::write(out.join("validation.html"), h).context("writing validation.html")?;
    Ok(())
}
