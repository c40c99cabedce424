//! A drop and its files (`bbsim run`, Python's `bbsim.run` and `Result.write`): summary.json
//! (with the severity figures), the time series, the orbit/speed/force plots and report.html.
//!
//! The samples go through a [`DropSink`] while the drop runs (or afterwards, replayed from
//! memory), and [`finish_drop`] writes what is left once it has ended: the same files either way.

use std::path::Path;
use std::time::Instant;

use anyhow::{Context, Result};
use bbsim_core::figures::{Figures, Owner};
use bbsim_core::metrics::{severity_figures, Severity};
use bbsim_core::model::rotor::SetupCost;
use bbsim_core::model::Model;
use bbsim_core::progress::Progress;
use bbsim_core::simulation::{RunSummary, SimError, Simulation};
use bbsim_core::warning::{codes, Warning};
use serde_json::json;

use crate::plot::{write_png_plot, write_svg_plot, LinePlot, LineStyle, PixelDecimator, PlotColor, Series, WIDTH};
use crate::timeseries::TimeSeriesWriter;

/// At most this many points per plotted series (the time series on disk is complete).
const PLOT_POINTS: usize = 20_000;

/// What `bbsim run` writes besides summary.json and timeseries.parquet.
#[derive(Debug, Clone, Copy)]
pub struct RunOutputs {
    /// Also timeseries.csv.
    pub csv: bool,
    /// The plots and report.html (`--no-plots` turns them off).
    pub plots: bool,
    /// Run past the size and time limits ([`check_size`]).
    pub allow_large: bool,
}

/// Largest time series a run writes without `--allow-large`, bytes (8 per value).
pub const MAX_RECORD_BYTES: f64 = 2e9;
/// Longest simulated time without `--allow-large`, s: at the rig's ~10× real time, about a
/// minute of wall time.
pub const MAX_SIMULATED_S: f64 = 600.0;

/// Longest estimated setup of a drop (the rotor's dense assembly and modal reduction,
/// [`SetupCost`]) without `--allow-large`, s: a minute, as [`MAX_SIMULATED_S`]'s drop.
pub const MAX_SETUP_S: f64 = 60.0;
/// A setup estimated to take longer than this is warned of (`slow-setup`), s.
pub const WARN_SETUP_S: f64 = 10.0;
/// Largest estimated peak memory of a drop's setup without `--allow-large`, bytes.
pub const MAX_SETUP_BYTES: f64 = 2e9;

/// The cost of setting `model`'s drop up (before anything is allocated), refused over
/// [`MAX_SETUP_S`] or [`MAX_SETUP_BYTES`] unless `allow_large`, naming the shaft's elements,
/// the degrees of freedom and the estimate; over [`WARN_SETUP_S`], with a `slow-setup` warning.
pub fn check_setup(model: &Model, allow_large: bool) -> Result<(SetupCost, Option<Warning>)> {
    let cost = SetupCost::of(&model.rotor);
    let (t, gb) = (cost.seconds(), cost.bytes / 1e9);
    let what = format!(
        "{} elements in all ({} degrees of freedom): setting the drop up (the dense assembly and modal reduction, \
         time ∝ DOF³, memory ∝ DOF²) would take {} and {gb:.2} GB",
        cost.elements,
        cost.dof,
        duration(t)
    );
    if !allow_large && (t > MAX_SETUP_S || cost.bytes > MAX_SETUP_BYTES) {
        anyhow::bail!(
            "[[shaft]] elements: {what}, more than the {MAX_SETUP_S} s and {:.0} GB allowed; use fewer `elements` in \
             the [[shaft]] entries, or pass --allow-large",
            MAX_SETUP_BYTES / 1e9
        );
    }
    let warning = (t > WARN_SETUP_S).then(|| {
        Warning::at(
            codes::SLOW_SETUP,
            "shaft",
            format!("{what} (fewer `elements` make it quicker)").replace(" would take", " takes"),
        )
    });
    Ok((cost, warning))
}

/// `under 1 ms`, `about 4 ms`, `about 45.0 s`, `about 3.2 min`, `about 33 h`, `about 1.2e5 h`:
/// an estimated duration in the unit that reads best.
pub fn duration(s: f64) -> String {
    if s < 1e-3 {
        "under 1 ms".into()
    } else if s < 0.1 {
        format!("about {:.0} ms", s * 1e3)
    } else if s < 100.0 {
        format!("about {s:.1} s")
    } else if s < 6000.0 {
        format!("about {:.1} min", s / 60.0)
    } else if s < 3.6e7 {
        format!("about {:.0} h", s / 3600.0)
    } else {
        format!("about {:.1e} h", s / 3600.0)
    }
}

/// The size of a run's record, from the keys that set it: (samples, bytes), the time series
/// of `channels` columns at `solver.sample_rate` over `event.end_time`.
pub fn record_size(model: &Model, channels: usize) -> (f64, f64) {
    let samples = (model.event.end_time * model.solver.sample_rate).floor() + 1.0;
    (samples, samples * channels as f64 * 8.0)
}

/// Refuses a run that would write more than [`MAX_RECORD_BYTES`] or simulate more than
/// [`MAX_SIMULATED_S`] (`--allow-large` lifts both), naming the keys and the estimate.
pub fn check_size(model: &Model, channels: usize, allow_large: bool) -> Result<()> {
    let (samples, bytes) = record_size(model, channels);
    let (t, fs) = (model.event.end_time, model.solver.sample_rate);
    if !allow_large && (bytes.is_nan() || bytes > MAX_RECORD_BYTES) {
        anyhow::bail!(
            "event.end_time = {t:e} s at solver.sample_rate = {fs:e} Hz: the time series would hold {samples:.3e} \
             samples × {channels} channels ({:.3e} bytes), more than the {:.0e} bytes allowed; lower them, or \
             pass --allow-large",
            bytes,
            MAX_RECORD_BYTES
        );
    }
    if !allow_large && (t.is_nan() || t > MAX_SIMULATED_S) {
        anyhow::bail!(
            "event.end_time = {t:e} s: more than {MAX_SIMULATED_S} s simulated (a drop runs at about 10× real \
             time: ~{:.1e} s of wall time); lower it, or pass --allow-large",
            t / 10.0
        );
    }
    Ok(())
}

/// The samples a drop's plots keep: every `stride`-th sample of every channel (the orbits),
/// and every sample of the time-plotted channels reduced to what the pixel columns show.
pub struct PlotSamples {
    stride: usize,
    count: usize,
    kept: Vec<Vec<f64>>,
    timed_channels: Vec<usize>,
    timed: Vec<PixelDecimator>,
}

impl PlotSamples {
    /// For a drop of `model` recording `channels`.
    pub fn new(model: &Model, channels: &[String]) -> PlotSamples {
        let n_samples = (model.event.end_time * model.solver.sample_rate).ceil() as usize + 1;
        let stride = n_samples.div_ceil(PLOT_POINTS).max(1);
        // the time plots: every sample, reduced to what the pixel columns show (drawn at 2×)
        let timed_channels: Vec<usize> = channels
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                c.as_str() == "rotor_speed_rpm"
                    || c.ends_with("_race_speed_rpm")
                    || c.ends_with("_normal_force_n")
                    || c.ends_with("_journal_temp_c")
                    || c.ends_with("_race_temp_c")
            })
            .map(|(i, _)| i)
            .collect();
        let timed =
            timed_channels.iter().map(|_| PixelDecimator::new(0.0, model.event.end_time, 2 * WIDTH as usize)).collect();
        PlotSamples {
            stride,
            count: 0,
            kept: vec![Vec::with_capacity(n_samples / stride + 2); channels.len()],
            timed_channels,
            timed,
        }
    }

    /// One sample (all channels, in the order of `Simulation::channels`).
    pub fn push(&mut self, s: &[f64]) {
        for (d, &c) in self.timed.iter_mut().zip(&self.timed_channels) {
            d.push((s[0], s[c]));
        }
        if self.count.is_multiple_of(self.stride) {
            for (k, v) in self.kept.iter_mut().zip(s) {
                k.push(*v);
            }
        }
        self.count += 1;
    }
}

/// Where a drop's samples go while it runs: the time series files and the plots' samples.
pub struct DropSink {
    writer: TimeSeriesWriter,
    write_error: Option<anyhow::Error>,
    plots: PlotSamples,
}

impl DropSink {
    /// Creates `out` and the time series files in it (timeseries.parquet; timeseries.csv with `csv`).
    pub fn create(out: &Path, model: &Model, channels: &[String], csv: bool) -> Result<DropSink> {
        crate::files::create_dir_all(out)?;
        Ok(DropSink {
            writer: TimeSeriesWriter::create(out, channels, csv)?,
            write_error: None,
            plots: PlotSamples::new(model, channels),
        })
    }

    /// One sample; the first write error is kept for [`DropSink::finish`].
    pub fn push(&mut self, s: &[f64]) {
        if self.write_error.is_none() {
            if let Err(e) = self.writer.push(s) {
                self.write_error = Some(e);
            }
        }
        self.plots.push(s);
    }

    /// Closes the time series files; the plots' samples.
    pub fn finish(self) -> Result<PlotSamples> {
        let finished = self.writer.finish();
        if let Some(e) = self.write_error {
            return Err(e).context("writing the time series");
        }
        finished.context("writing the time series")?;
        Ok(self.plots)
    }
}

/// A drop that ended: its summary, its wall time and summary.json's document.
pub struct DropOutcome {
    pub summary: RunSummary,
    pub wall_s: f64,
    pub doc: serde_json::Value,
}

/// Runs the drop of `model` and writes its files in `out` (`bbsim run`); `label` names the
/// model in errors; `setup(fraction)` is called as the setup (assembly, modal reduction)
/// advances ([`check_setup`] refuses one too large first), `progress(t, rpm)` as the simulated
/// time does. A drop cut short writes its files and is then an error naming the folder.
pub fn run_drop(
    model: &Model,
    label: &str,
    out: &Path,
    outputs: RunOutputs,
    (setup, progress): (&mut dyn FnMut(f64), impl FnMut(f64, f64)),
) -> Result<DropOutcome> {
    check_setup(model, outputs.allow_large).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    let mut sim =
        Simulation::new_with_progress(model, &mut Progress::new(setup)).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    let channels = sim.channels();
    check_size(model, channels.len(), outputs.allow_large).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
    let mut sink = DropSink::create(out, model, &channels, outputs.csv)?;
    let t0 = Instant::now();
    let (summary, error) = sim.run_partial(|s| sink.push(s), progress);
    let wall = t0.elapsed().as_secs_f64();
    let plots = sink.finish()?;
    let outcome = finish_drop(model, &sim, &summary, error.as_ref(), wall, plots, out, outputs.plots)?;
    if let Some(e) = error {
        anyhow::bail!("{e} (the output up to that time, summary.json included, is in {})", out.display());
    }
    Ok(outcome)
}

/// summary.json's document of a drop, with its `error` when it was cut short by one.
pub fn summary_document(
    model: &Model,
    sim: &Simulation,
    summary: &RunSummary,
    error: Option<&SimError>,
    wall: f64,
) -> serde_json::Value {
    let mut doc = summary_json(&model.name, summary, wall, model, sim);
    if let (Some(e), Some(map)) = (error, doc.as_object_mut()) {
        map.insert("error".into(), json!(e.to_string()));
    }
    doc
}

/// The files of a drop that has ended, after its time series: the plots (of what was computed,
/// also after a divergence), then summary.json and report.html (`plots` turns the plots and
/// the report on). A drop cut short by `error` gets the same files, its summary with the
/// `cut-short` warning and the error ([`run_drop`] is then an error naming the folder;
/// Python's `Result.write` of the partial result a `SimulationError` carries is not).
#[allow(clippy::too_many_arguments)]
pub fn finish_drop(
    model: &Model,
    sim: &Simulation,
    summary: &RunSummary,
    error: Option<&SimError>,
    wall: f64,
    samples: PlotSamples,
    out: &Path,
    plots: bool,
) -> Result<DropOutcome> {
    let channels = sim.channels();
    let mut interactive = serde_json::Value::Null;
    if plots {
        let timed: Vec<(String, Vec<(f64, f64)>)> =
            samples.timed_channels.iter().zip(samples.timed).map(|(&c, d)| (channels[c].clone(), d.finish())).collect();
        write_plots(sim, &channels, &samples.kept, &timed, model.spin_direction.sign(), summary, out)?;
        interactive = interactive_data(sim, &channels, &samples.kept, samples.stride, &timed, model, summary);
    }
    let doc = summary_document(model, sim, summary, error, wall);
    crate::files::write(&out.join("summary.json"), serde_json::to_string_pretty(&doc)?)?;
    let orbits: Vec<(String, String)> = sim
        .system
        .bearings
        .iter()
        .map(|b| (format!("orbit_{}.png", b.name), format!("orbit at {} (µm, clearance circle)", b.name)))
        .collect();
    if plots {
        crate::report::write_report(out, &doc, &summary.figures(), model, &orbits, &interactive)?;
    }
    Ok(DropOutcome { summary: summary.clone(), wall_s: wall, doc })
}

/// report.html's interactive plots' data ([`crate::interactive`]): the orbits from the plots'
/// kept samples, the speeds and contact forces from their pixel-column envelopes.
fn interactive_data(
    sim: &Simulation,
    channels: &[String],
    kept: &[Vec<f64>],
    stride: usize,
    timed: &[(String, Vec<(f64, f64)>)],
    model: &Model,
    summary: &RunSummary,
) -> serde_json::Value {
    use crate::interactive::{Curve, OrbitData, TimePlot};
    let col = |name: &str| channels.iter().position(|c| c == name).map(|i| kept[i].as_slice());
    let timed = |name: &str| timed.iter().find(|(c, _)| c == name).map(|(_, p)| p.as_slice());
    let bearings = &sim.system.bearings;
    let orbits: Vec<OrbitData<'_>> = bearings
        .iter()
        .enumerate()
        .filter_map(|(i, b)| {
            let timeline = summary.bearings.get(i).and_then(|s| s.severity.as_ref()).map(|s| &s.whirl.timeline);
            Some(OrbitData {
                name: &b.name,
                clearance: b.params.contact.clearance,
                x: col(&format!("{}_x_m", b.name))?,
                y: col(&format!("{}_y_m", b.name))?,
                timeline: timeline.map(|t| t.iter().map(|s| (s.start_s, s.end_s)).collect()).unwrap_or_default(),
            })
        })
        .collect();
    let plots: Vec<TimePlot<'_>> = time_plots(sim)
        .into_iter()
        .map(|spec| TimePlot {
            id: spec.file,
            title: spec.title,
            unit: spec.unit,
            series: spec
                .curves
                .into_iter()
                .filter_map(|c| {
                    let points = timed(&c.channel)?;
                    Some(Curve { label: c.label, colour: c.colour, dashed: c.line == LineStyle::Dashed, points })
                })
                .collect(),
        })
        .filter(|p| !p.series.is_empty())
        .collect();
    crate::interactive::data(
        col("t_s").unwrap_or(&[]),
        stride,
        model.solver.sample_rate,
        summary.failure_s,
        &orbits,
        &plots,
    )
}

pub fn opt(v: Option<f64>) -> serde_json::Value {
    v.map(|x| json!(x)).unwrap_or(serde_json::Value::Null)
}

/// The details of the severity figures (thesis chapter 5) beside the figures themselves
/// ([`severity_figures`]): RDQ's parts, Vval's windows, the classes against the motion, the
/// whirl windows and regime timeline. Shared by `bbsim run` (per bearing) and `bbsim analyze`
/// (per record).
pub fn severity_details(sv: &Severity) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    if let Some(r) = &sv.rdq {
        m.insert(
            "rdq_details".into(),
            json!({ "bouncing_factor": r.bouncing_factor, "mean": r.mean, "max": r.max, "rdq_si": r.rdq_si, "scale": r.scale }),
        );
    }
    m.insert(
        "vval_details".into(),
        json!({
            "dval": sv.vval.dval,
            "windows": sv.vval.windows,
            "vval_short_record": sv.vval.short_record,
            "vvala_windows": sv.vvala.windows,
            "vvala_short_record": sv.vvala.short_record,
        }),
    );
    let check = bbsim_core::metrics::ClassCheck::of(sv);
    m.insert(
        "class_check".into(),
        json!({
            "regime": check.regime.key(),
            "rdq_class_agrees": check.rdq_agrees,
            "vval_class_agrees": check.vval_agrees,
            "notes": check.notes,
        }),
    );
    let w = &sv.whirl;
    m.insert(
        "whirl".into(),
        json!({
            "windows": w.windows,
            "timeline": w.timeline.iter().map(span_json).collect::<Vec<_>>(),
        }),
    );
    m
}

/// One span of a regime timeline in summary.json (`whirl.timeline`): its regime, its name as
/// the trade says it (`partial rub, forward, 1×`), times, whirl figures and locking ratio.
pub(crate) fn span_json(s: &bbsim_core::metrics::RegimeSpan) -> serde_json::Value {
    json!({
        "regime": s.regime.key(),
        "label": s.label(),
        "start_s": s.start_s,
        "end_s": s.end_s,
        "max_whirl_frequency_hz": s.max_whirl_frequency_hz,
        "net_revolutions": s.net_revolutions,
        "max_growth_rate_per_s": s.max_growth_rate_per_s,
        "locked_to": s.lock.map(|l| l.ratio()),
        "direction": s.lock.map(|l| if l.forward { "forward" } else { "backward" }),
        "touches": s.touches,
        "touches_per_revolution": s.touches_per_revolution(),
    })
}

/// A record's severity figures by key and their details: `bbsim analyze`'s per record, named
/// as a drop's bearing names them.
pub fn severity_fields(sv: &Severity) -> serde_json::Map<String, serde_json::Value> {
    let mut f = Figures::new();
    severity_figures(Some(sv), &mut f);
    let mut m = crate::figures::of_owner(&f, &Owner::Run);
    m.extend(severity_details(sv));
    m
}

/// The severity keys of one bearing of a run, with the RDQ inputs the run chose.
fn severity_json(
    b: &bbsim_core::simulation::BearingSummary,
    sim: &Simulation,
) -> serde_json::Map<String, serde_json::Value> {
    let Some(sv) = &b.severity else { return serde_json::Map::new() };
    let mut m = severity_details(sv);
    let bearing = sim.system.bearings.iter().find(|p| p.name == b.name);
    if let Some(serde_json::Value::Object(d)) = m.get_mut("rdq_details") {
        d.insert("rotor_mass_kg".into(), json!(b.rdq_mass_kg));
        d.insert("rotor_mass".into(), json!(sim.mass_share.describe()));
        d.insert("rated_speed_rpm".into(), opt(bearing.map(|p| p.params.rated_speed / bbsim_core::units::RPM)));
        d.insert("max_force_n".into(), opt(bearing.map(|p| p.params.max_force)));
    }
    m
}

/// The warnings as summary.json lists them: `{code, message, key}`, `key` null for the run as
/// a whole (docs/warnings.md).
pub fn warnings_json<'a>(warnings: impl IntoIterator<Item = &'a Warning>) -> serde_json::Value {
    warnings.into_iter().map(|w| json!({ "code": w.code, "message": w.message, "key": w.key })).collect()
}

/// summary.json: the run, its bearings (with the severity figures), its AMBs, the solver's
/// statistics, and the warnings of the model and of the run. Every figure of
/// [`RunSummary::figures`] is there under its key: the run's at the top, a part's in its object.
pub fn summary_json(
    name: &str,
    s: &RunSummary,
    wall: f64,
    model: &bbsim_core::Model,
    sim: &Simulation,
) -> serde_json::Value {
    let figures = s.figures();
    let mut doc = json!({
        "bbsim_version": env!("CARGO_PKG_VERSION"),
        "model": name,
        "wall_s": wall,
        "metrics_span": { "basis": s.metrics_span.basis.name(), "from_s": opt(s.metrics_span.from_s), "to_s": opt(s.metrics_span.to_s) },
        "failure_mode": model.event.failure_mode.number(),
        "failure_mode_description": model.event.failure_mode.describe(),
        "failing_ambs": if model.event.failing_ambs.is_empty() {
            model.ambs.iter().map(|a| a.name.clone()).collect::<Vec<_>>()
        } else {
            model.event.failing_ambs.iter().map(|&i| model.ambs[i].name.clone()).collect()
        },
        "spin_direction": if model.spin_direction.sign() > 0.0 { "ccw" } else { "cw" },
        "warnings": warnings_json(model.warnings.iter().chain(&s.warnings)),
        "bearings": s.bearings.iter().map(|b| {
            let mut o = serde_json::Map::new();
            o.insert("name".into(), json!(b.name));
            // the clearance circle of the orbit plot
            if let Some(c) = sim.system.bearings.iter().find(|x| x.name == b.name).map(|x| x.params.contact.clearance) {
                o.insert("clearance_m".into(), json!(c));
            }
            o.extend(crate::figures::of_owner(&figures, &Owner::bearing(&b.name)));
            o.extend(severity_json(b, sim));
            if let Some(l) = &b.load_sharing {
                o.insert(
                    "load_sharing".into(),
                    json!({
                        "amb": l.amb,
                        "amb_force_mean_n": l.amb_mean_n,
                        "amb_force_peak_n": l.amb_peak_n,
                        "bb_force_mean_n": l.bb_mean_n,
                        "bb_force_peak_n": l.bb_peak_n,
                        "bb_share_of_mean": if l.amb_mean_n + l.bb_mean_n > 0.0 { l.bb_mean_n / (l.amb_mean_n + l.bb_mean_n) } else { 0.0 },
                        "amb_force_final_n": l.amb_final_n,
                        "bb_force_final_n": l.bb_final_n,
                    }),
                );
            }
            serde_json::Value::Object(o)
        }).collect::<Vec<_>>(),
        "ambs": crate::figures::parts(&figures, "ambs").into_iter().map(|o| {
            let mut m = serde_json::Map::new();
            m.insert("name".into(), json!(o.name()));
            m.extend(crate::figures::of_owner(&figures, o));
            serde_json::Value::Object(m)
        }).collect::<Vec<_>>(),
        "solver": {
            "method": match model.solver.method {
                bbsim_core::model::Method::RosW => "rosw",
                bbsim_core::model::Method::Dopri5 => "dopri5",
                bbsim_core::model::Method::Auto => "auto",
            },
            "rtol": model.solver.rtol,
            "max_step_s": model.solver.max_step,
            "sample_rate_hz": model.solver.sample_rate,
            "rejected_steps": s.stats.rejected,
            "rhs_evaluations": s.stats.rhs_evaluations,
            "jacobians": s.stats.jacobians,
            "contact_events": s.stats.events,
            "samples": s.samples,
        },
    });
    // the run's own figures at the top (simulated_s, failure_s, steps, the rotor speeds)
    if let Some(m) = doc.as_object_mut() {
        m.extend(crate::figures::of_owner(&figures, &Owner::Run));
    }
    doc
}

/// A curve of a time plot: the channel, its label, colour and line.
struct TimeCurve {
    channel: String,
    label: String,
    colour: PlotColor,
    line: LineStyle,
}

/// A time plot of a drop (the PNG/SVG plot and report.html's interactive one): its file name
/// (without extension), title, y-axis label and curves; drawn even without a curve if `always`.
struct TimePlotSpec {
    file: &'static str,
    title: &'static str,
    unit: &'static str,
    curves: Vec<TimeCurve>,
    always: bool,
}

/// The time plots of a drop of `sim`: the rotor and inner-race speeds, the contact forces, and
/// the thermal networks' journal (solid) and inner-race (dashed) temperatures (drawn when a
/// bearing has a network).
fn time_plots(sim: &Simulation) -> [TimePlotSpec; 3] {
    let curve = |channel: String, label: String, colour, line| TimeCurve { channel, label, colour, line };
    let bearings = || sim.system.bearings.iter().enumerate();
    let mut speeds = vec![curve("rotor_speed_rpm".into(), "rotor".into(), PlotColor::Black, LineStyle::Solid)];
    speeds.extend(bearings().map(|(i, b)| {
        curve(
            format!("{}_race_speed_rpm", b.name),
            format!("{} inner race", b.name),
            PlotColor::Palette(i),
            LineStyle::Solid,
        )
    }));
    let forces = bearings()
        .map(|(i, b)| {
            curve(format!("{}_normal_force_n", b.name), b.name.clone(), PlotColor::Palette(i), LineStyle::Solid)
        })
        .collect();
    let temperatures = bearings()
        .flat_map(|(i, b)| {
            [("journal_temp_c", "journal", LineStyle::Solid), ("race_temp_c", "inner race", LineStyle::Dashed)].map(
                |(node, what, line)| {
                    curve(format!("{}_{node}", b.name), format!("{} {what}", b.name), PlotColor::Palette(i), line)
                },
            )
        })
        .collect();
    [
        TimePlotSpec {
            file: "speeds",
            title: "Rotor and inner-race speeds",
            unit: "speed (rpm)",
            curves: speeds,
            always: true,
        },
        TimePlotSpec {
            file: "contact_forces",
            title: "Backup-bearing contact forces",
            unit: "normal force (N)",
            curves: forces,
            always: true,
        },
        TimePlotSpec {
            file: TEMPERATURE_PLOT,
            title: "Backup-bearing temperatures",
            unit: "temperature (°C)",
            curves: temperatures,
            always: false,
        },
    ]
}

/// The temperature plot's file name (without extension), drawn when a bearing has a thermal
/// network.
pub const TEMPERATURE_PLOT: &str = "temperatures";

fn write_plots(
    sim: &Simulation,
    channels: &[String],
    kept: &[Vec<f64>],
    timed: &[(String, Vec<(f64, f64)>)],
    spin_sign: f64,
    summary: &RunSummary,
    out: &Path,
) -> Result<()> {
    let failure_s = summary.failure_s;
    let timed = |name: &str| timed.iter().find(|(c, _)| c == name).map(|(_, p)| p.clone());
    let col = |name: &str| channels.iter().position(|c| c == name).map(|i| &kept[i]);
    if col("t_s").is_none() {
        return Ok(());
    }
    let mut jobs: Vec<(LinePlot, String)> = Vec::new();
    let mut grids: Vec<(Vec<LinePlot>, String)> = Vec::new();
    let series = |x: &[f64], y: &[f64], sx: f64, sy: f64| -> Vec<(f64, f64)> {
        x.iter().zip(y).map(|(a, b)| (a * sx, b * sy)).collect()
    };
    for (i, b) in sim.system.bearings.iter().enumerate() {
        let (Some(x), Some(y)) = (col(&format!("{}_x_m", b.name)), col(&format!("{}_y_m", b.name))) else { continue };
        let mut p = LinePlot::new(
            format!("Orbit at {} (rotor centre relative to the bearing centre)", b.name),
            "x (µm)",
            "y (µm)",
        );
        // coloured by time: the levitated part grey, the drop in ORBIT_SPANS spans of equal
        // time on the viridis scale (dark first, yellow last), each span named in the legend
        match col("t_s") {
            Some(t) if t.len() > 1 => p.series.extend(orbit_in_time(t, x, y, failure_s)),
            _ => p.series.push(Series::new("rotor centre", series(x, y, 1e6, 1e6), PlotColor::Palette(i))),
        }
        p.circles.push(((0.0, 0.0), b.params.contact.clearance * 1e6));
        p.equal_axes = true;
        let reach = x.iter().zip(y).map(|(a, b)| a.abs().max(b.abs())).fold(0.0f64, f64::max) * 1e6;
        let c = (b.params.contact.clearance * 1e6 * 1.15).max(reach * 1.05);
        p.x_range = Some((-c, c));
        p.y_range = Some((-c, c));
        // small multiples: one panel per span of time, the whole orbit faint behind it (every
        // fourth sample: it is only the background)
        if let Some(t) = col("t_s") {
            let timeline = summary
                .bearings
                .get(i)
                .and_then(|s| s.severity.as_ref())
                .map(|s| s.whirl.timeline.clone())
                .unwrap_or_default();
            let faint: Vec<(f64, f64)> = x.iter().zip(y).step_by(4).map(|(a, b)| (a * 1e6, b * 1e6)).collect();
            let pt = |i: usize| (x[i] * 1e6, y[i] * 1e6);
            let panels: Vec<LinePlot> = orbit_spans(&t[..t.len().min(x.len()).min(y.len())], failure_s)
                .1
                .into_iter()
                .enumerate()
                .map(|(k, (i0, i1))| {
                    let (t0, t1) = (t[i0], t[i1]);
                    let title = format!("{} {t0:.2}–{t1:.2} s: {}", b.name, regimes_in(&timeline, t0, t1));
                    let mut q = LinePlot { title, legend: false, ..p.clone() };
                    q.series = vec![
                        Series::new("", faint.clone(), PlotColor::Rgb(225, 225, 225)),
                        Series::new("", (i0..=i1).map(pt).collect(), span_colour(k)),
                    ];
                    q
                })
                .collect();
            if !panels.is_empty() {
                grids.push((panels, format!("orbit_spans_{}", b.name)));
            }
        }
        jobs.push((p, format!("orbit_{}", b.name)));
    }
    // the speeds, the contact forces and (when a bearing has a thermal network) the temperatures
    for spec in time_plots(sim) {
        let mut p = LinePlot::new(spec.title, "time (s)", spec.unit);
        for c in &spec.curves {
            if let Some(w) = timed(&c.channel) {
                p.series.push(Series { line: c.line, ..Series::new(c.label.clone(), w, c.colour) });
            }
        }
        if spec.always || !p.series.is_empty() {
            jobs.push((p, spec.file.into()));
        }
    }
    // the full-spectrum cascade of each bearing's orbit, with the running speed's lines
    let cascades: Vec<(&str, &[f64], &[f64])> = sim
        .system
        .bearings
        .iter()
        .filter_map(|b| {
            Some((
                b.name.as_str(),
                col(&format!("{}_x_m", b.name))?.as_slice(),
                col(&format!("{}_y_m", b.name))?.as_slice(),
            ))
        })
        .collect();
    let (t, rpm) = (col("t_s"), col("rotor_speed_rpm"));
    // the plots are independent: drawn on all cores, each PNG and each SVG a job of its own
    // where it can be, so that two cores share the similar jobs
    enum Job<'a> {
        Line(&'a LinePlot, &'a str, bool),
        Grid(&'a [LinePlot], &'a str, bool),
        Cascade(&'a str, &'a [f64], &'a [f64]),
    }
    let mut all: Vec<Job<'_>> = Vec::new();
    for (q, name) in &grids {
        all.extend([Job::Grid(q, name, false), Job::Grid(q, name, true)]);
    }
    all.extend(cascades.iter().map(|&(n, x, y)| Job::Cascade(n, x, y)));
    for (q, name) in &jobs {
        all.extend([Job::Line(q, name, false), Job::Line(q, name, true)]);
    }
    use rayon::prelude::*;
    all.par_iter()
        .map(|job| match *job {
            Job::Line(q, name, true) => write_svg_plot(q, &out.join(format!("{name}.svg"))),
            Job::Line(q, name, false) => write_png_plot(q, &out.join(format!("{name}.png"))),
            Job::Grid(q, name, true) => crate::plot::write_grid_svg(q, 3, &out.join(format!("{name}.svg"))),
            Job::Grid(q, name, false) => crate::plot::write_grid_png(q, 3, &out.join(format!("{name}.png"))),
            Job::Cascade(name, x, y) => match (t, rpm) {
                (Some(t), Some(rpm)) => {
                    write_full_spectrum(&format!("Full spectrum at {name}"), t, x, y, Some(rpm), spin_sign, out, name)
                }
                _ => Ok(()),
            },
        })
        .collect::<Result<Vec<()>>>()?;
    Ok(())
}

/// Spans of time an orbit is coloured in (the drop's, after the levitated part).
pub const ORBIT_SPANS: usize = 6;

/// The orbit (`x`, `y` in m, at times `t`) as series coloured by time, µm: before `failure_s`
/// one grey series ("levitated"), after it [`ORBIT_SPANS`] spans of equal time on the viridis
/// scale, each labelled with its times; consecutive spans share their joining point.
pub fn orbit_in_time(t: &[f64], x: &[f64], y: &[f64], failure_s: Option<f64>) -> Vec<Series> {
    let n = t.len().min(x.len()).min(y.len());
    let pt = |i: usize| (x[i] * 1e6, y[i] * 1e6);
    let (start, spans) = orbit_spans(&t[..n], failure_s);
    let mut out = Vec::new();
    if start > 0 {
        out.push(Series::new("levitated", (0..=start).map(pt).collect(), PlotColor::Gray));
    }
    for (k, &(i, j)) in spans.iter().enumerate() {
        out.push(Series::new(format!("{:.2}–{:.2} s", t[i], t[j]), (i..=j).map(pt).collect(), span_colour(k)));
    }
    out
}

/// The samples of [`orbit_in_time`]'s spans: the index of the failure (0 without one) and, from
/// it, up to [`ORBIT_SPANS`] index ranges [i, j] of equal time, each starting where the one
/// before ends.
pub fn orbit_spans(t: &[f64], failure_s: Option<f64>) -> (usize, Vec<(usize, usize)>) {
    let n = t.len();
    if n == 0 {
        return (0, Vec::new());
    }
    let start = failure_s.map_or(0, |f| t.partition_point(|&v| v < f)).min(n - 1);
    let (t0, t1) = (t[start], t[n - 1]);
    let mut spans = Vec::new();
    if t1 <= t0 {
        return (start, spans);
    }
    let mut i = start;
    for k in 0..ORBIT_SPANS {
        let end_t = t0 + (t1 - t0) * (k + 1) as f64 / ORBIT_SPANS as f64;
        let j = if k + 1 == ORBIT_SPANS { n - 1 } else { t.partition_point(|&v| v < end_t).max(i + 1).min(n - 1) };
        spans.push((i, j));
        if j >= n - 1 {
            break;
        }
        i = j;
    }
    (start, spans)
}

/// The colour of span `k` of [`ORBIT_SPANS`]: viridis from dark to 0.85 (its last yellow reads
/// poorly on white).
pub fn span_colour(k: usize) -> PlotColor {
    let c = crate::plot::heatmap::viridis(0.85 * k as f64 / (ORBIT_SPANS - 1) as f64);
    PlotColor::Rgb(c.0, c.1, c.2)
}

/// The regimes of `timeline` over [t0, t1], longest overlap first ("bouncing, rocking"); the
/// second only when both fit [`REGIMES_IN_TITLE`].
fn regimes_in(timeline: &[bbsim_core::metrics::RegimeSpan], t0: f64, t1: f64) -> String {
    let mut overlap: Vec<(String, f64)> = Vec::new();
    for s in timeline {
        let o = s.end_s.min(t1) - s.start_s.max(t0);
        if o > 0.0 {
            let key = s.label();
            match overlap.iter_mut().find(|(k, _)| *k == key) {
                Some(e) => e.1 += o,
                None => overlap.push((key, o)),
            }
        }
    }
    overlap.sort_by(|a, b| b.1.total_cmp(&a.1));
    // the second regime only where both fit a panel's title ("partial rub, forward, 1×" is long)
    match overlap.as_slice() {
        [] => String::new(),
        [(a, _), (b, _), ..] if a.chars().count() + b.chars().count() <= REGIMES_IN_TITLE => format!("{a}, {b}"),
        [(a, _), ..] => a.clone(),
    }
}

/// Characters of regime names a small multiple's title holds beside its name and times.
const REGIMES_IN_TITLE: usize = 28;

/// Writes `full_spectrum_<name>.png/.svg` of the orbit (`t`, `x`, `y`), with the 1×, ½× and
/// −1× lines of the rotor speed `rpm` when given; a record too short for a spectrum writes
/// nothing. Shared by `bbsim run` and `bbsim analyze`.
#[allow(clippy::too_many_arguments)]
pub fn write_full_spectrum(
    title: &str,
    t: &[f64],
    x: &[f64],
    y: &[f64],
    rpm: Option<&[f64]>,
    spin_sign: f64,
    out: &Path,
    name: &str,
) -> Result<()> {
    use bbsim_core::metrics::{FullSpectrum, SpectrumError, SpectrumSettings};
    let s = match FullSpectrum::of(t, x, y, spin_sign, &SpectrumSettings::default()) {
        Ok(s) => s,
        Err(SpectrumError::TooShort { .. }) => return Ok(()),
        Err(e) => return Err(anyhow::anyhow!("the full spectrum at {name}: {e}")),
    };
    // the running speed at each segment's centre (the samples are uniform: the nearest one)
    let running_hz = rpm.map(|w| {
        let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        s.times
            .iter()
            .map(|&tc| w[(((tc - t[0]) / dt).round() as usize).min(w.len() - 1)].abs() / 60.0)
            .collect::<Vec<f64>>()
    });
    let f_max = crate::plot::full_spectrum::Cascade::default_range(&s, running_hz.as_deref());
    let c = crate::plot::full_spectrum::Cascade { title: title.to_string(), spectrum: &s, running_hz, f_max };
    crate::plot::full_spectrum::write_cascade(
        &c,
        &out.join(format!("full_spectrum_{name}.png")),
        &out.join(format!("full_spectrum_{name}.svg")),
    )
}

#[cfg(test)]
mod orbit_tests {
    use super::*;

    /// The orbit in time: grey before the failure, then six spans of equal time that join
    /// end to end, dark to light, named by their times; every sample is drawn.
    #[test]
    fn orbit_in_time_covers_the_record_in_six_joined_spans() {
        let t: Vec<f64> = (0..=700).map(|k| k as f64 * 0.01).collect();
        let x: Vec<f64> = t.iter().map(|v| 1e-4 * v.cos()).collect();
        let y: Vec<f64> = t.iter().map(|v| 1e-4 * v.sin()).collect();
        let s = orbit_in_time(&t, &x, &y, Some(1.0));
        assert_eq!(s.len(), 1 + ORBIT_SPANS);
        assert_eq!((s[0].label.as_str(), s[0].color), ("levitated", PlotColor::Gray));
        assert_eq!(s[1].label, "1.00–2.00 s");
        assert_eq!(s[ORBIT_SPANS].label, "6.00–7.00 s");
        for w in s.windows(2) {
            assert_eq!(w[0].points.last(), w[1].points.first(), "joined");
        }
        let drawn: usize = s.iter().map(|p| p.points.len()).sum::<usize>() - ORBIT_SPANS;
        assert_eq!(drawn, t.len());
        let (_, spans) = orbit_spans(&t, Some(1.0));
        assert_eq!((t[spans[1].0], t[spans[1].1]), (2.0, 3.0));
        // no failure: the whole record in spans
        assert_eq!(orbit_in_time(&t, &x, &y, None).len(), ORBIT_SPANS);
    }
}
