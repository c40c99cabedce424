//! Campaigns (`bbsim campaign`, docs/campaigns.md): the drops of a
//! [`bbsim_core::campaign::Campaign`] journalled one sealed line each (`drops.jsonl`, flushed and
//! synced), resumed after a kill from the last drop journalled, and their files:
//!
//! - `campaign.csv`, `campaign.parquet`: a row per drop (its number, from 1, its start on the
//!   campaign's clock, its status, then every figure of the drop under its sweep name: `bb1_rdq`,
//!   `bb1_heat_j`, `bb1_max_race_temp_c`, …);
//! - `campaign.json`: the settings, how the campaign ended, the first drop over the temperature
//!   limit, and the trend of RDQ and Vval over the drops (`bbsim analyze`'s rule, §5.2.3.1: a
//!   rising RDQ means the bearings degrade);
//! - `campaign_temperatures.png/svg` (the peak journal and race temperature of each drop, and
//!   the limit) and `campaign_rdq.png/svg` (each bearing's RDQ per drop).

use std::fs::OpenOptions;
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::campaign::{Campaign, CampaignDrop, CampaignParams, LimitPassed, ThermalState};
use bbsim_core::thermal::NODES;
use bbsim_core::simulation::{FINAL_SPEED, INITIAL_SPEED};
use bbsim_core::units::ZERO_CELSIUS;
use bbsim_core::Model;
use serde_json::{json, Map, Value};

use crate::journal_lines::{self, Line};
use crate::plot::{write_line_plot, LinePlot, PlotColor, Series};

/// The journal's file name.
pub const JOURNAL: &str = "drops.jsonl";
/// The settings and outcome file's name.
pub const SUMMARY: &str = "campaign.json";

/// A campaign opened on its folder: the drops journalled before, and what was dropped from the
/// journal (a damaged line and the drops after it, which are run again).
pub struct CampaignRun {
    pub campaign: Campaign,
    pub out: PathBuf,
    /// The drops journalled, in order from 0, each its journal line.
    pub done: Vec<Value>,
    /// Warnings about lines of the journal that were left out.
    pub rejected: Vec<String>,
    fingerprint: String,
}

/// What [`CampaignRun::finish`] found and wrote.
pub struct Finished {
    /// Drops in the table.
    pub drops: usize,
    /// The first drop over the temperature limit, if any.
    pub over_limit: Option<Value>,
    /// Why the campaign ended before its last drop (a seizure), if it did.
    pub ended_early: Option<String>,
    /// Whether RDQ rises over the drops (per bearing).
    pub rdq_rising: Vec<String>,
    /// The plot files, or why there are none.
    pub plots: Result<Vec<PathBuf>>,
}

/// The settings a journal belongs to: the model and the campaign, but the number of drops (a
/// campaign resumed with more drops goes on).
fn fingerprint(model: &Model, params: &CampaignParams) -> String {
    let mut m = model.clone();
    m.campaign = None;
    m.warnings.clear();
    let p = CampaignParams { drops: 0, ..params.clone() };
    crate::sweep::fingerprint(&[&format!("{m:?}"), &format!("{p:?}"), env!("CARGO_PKG_VERSION")])
}

/// Opens the campaign of `model` (its `[campaign]`, or the defaults) in folder `out`: refuses a
/// folder holding another campaign's drops, or this one's without `resume`.
pub fn open(model: &Model, out: &Path, resume: bool) -> Result<CampaignRun> {
    let params = model.campaign.clone().unwrap_or_default();
    let campaign = Campaign::new(model, params.clone()).map_err(anyhow::Error::msg)?;
    crate::files::create_dir_all(out)?;
    let fp = fingerprint(model, &params);
    let journal = out.join(JOURNAL);
    let has_records = std::fs::metadata(&journal).map(|m| m.len() > 0).unwrap_or(false);
    if has_records {
        if !resume {
            bail!("{} already holds a campaign's drops: --resume to continue it, or choose another --out", out.display());
        }
        let old: Value = serde_json::from_str(&std::fs::read_to_string(out.join(SUMMARY)).unwrap_or_default())
            .unwrap_or(Value::Null);
        if old["fingerprint"] != json!(fp) {
            bail!(
                "{}: the drops there are of another campaign (its model or its [campaign] changed; only `drops` may): \
                 choose another --out",
                out.display()
            );
        }
    }
    let read = journal_lines::read(&journal)?;
    let mut done = Vec::new();
    let mut rejected = Vec::new();
    let mut cut = read.dropped;
    for (n, line) in read.lines {
        match line {
            Line::Record { value, .. } if check_line(&value, done.len()).is_ok() => done.push(value),
            Line::Record { value, .. } => {
                let why = check_line(&value, done.len()).err().unwrap_or_default();
                rejected.push(format!("{}:{n}: {why}; it and the drops after it run again", journal.display()));
                cut = true;
                break;
            }
            Line::Bad(why) => {
                rejected.push(format!("{}:{n}: {why}; it and the drops after it run again", journal.display()));
                cut = true;
                break;
            }
        }
    }
    let run = CampaignRun { campaign, out: out.to_path_buf(), done, rejected, fingerprint: fp };
    if cut {
        // keep only the drops that carry on from each other
        let text: String = run.done.iter().map(|v| journal_lines::seal(v) + "\n").collect();
        crate::files::write(&journal, text)?;
    }
    run.write_summary(None)?;
    Ok(run)
}

/// Checks a journal line as that of the drop with index `index` (number `index + 1`): its
/// number and its end state.
fn check_line(v: &Value, index: usize) -> std::result::Result<(), String> {
    if v["drop"].as_u64() != Some(index as u64 + 1) {
        return Err(format!("expected drop {}, found {}", index + 1, v["drop"]));
    }
    state_of(&v["end_state"]).map(|_| ())
}

/// A thermal state from its JSON (per bearing 6 temperatures in K, or null).
fn state_of(v: &Value) -> std::result::Result<ThermalState, String> {
    let bearings = v.as_array().ok_or("no end_state")?;
    let bearings = bearings
        .iter()
        .map(|b| match b {
            Value::Null => Ok(None),
            Value::Array(t) if t.len() == NODES => {
                let mut out = [0.0; NODES];
                for (o, x) in out.iter_mut().zip(t) {
                    *o = x.as_f64().filter(|x| x.is_finite() && *x > 0.0).ok_or("a temperature that is not one")?;
                }
                Ok(Some(out))
            }
            _ => Err("an end_state that is not 6 temperatures per bearing"),
        })
        .collect::<std::result::Result<Vec<_>, _>>()?;
    Ok(ThermalState { bearings })
}

fn state_json(s: &ThermalState) -> Value {
    Value::Array(s.bearings.iter().map(|b| b.map_or(Value::Null, |t| json!(t))).collect())
}

fn limit_json(l: &LimitPassed) -> Value {
    json!({ "drop": l.drop + 1, "bearing": l.bearing, "part": l.part, "temperature_c": l.temperature - ZERO_CELSIUS })
}

/// A drop's journal line; drops are numbered from 1 in every file.
pub fn drop_line(c: &Campaign, d: &CampaignDrop) -> Value {
    json!({
        "drop": d.index + 1,
        "start_s": d.start_s,
        "status": d.error.as_ref().map_or("ok".to_string(), |e| e.to_string()),
        "figures": Value::Object(crate::figures::flat(&d.summary.figures())),
        "over_limit": c.limit_passed(d).as_ref().map(limit_json),
        "start_state": state_json(&d.start),
        "end_state": state_json(&d.end),
    })
}

impl CampaignRun {
    /// The drops still to run.
    pub fn pending(&self) -> usize {
        if self.ended_early().is_some() {
            return 0;
        }
        self.campaign.params.drops.saturating_sub(self.done.len())
    }

    /// Why the journalled drops end the campaign (the last one cut short), if they do.
    fn ended_early(&self) -> Option<String> {
        let last = self.done.last()?;
        (last["status"] != "ok").then(|| format!("drop {}: {}", last["drop"], last["status"].as_str().unwrap_or("")))
    }

    /// Runs the pending drops, each journalled as it ends; `progress(drop, t, rpm)` as a drop
    /// runs, `on_drop(line)` after each.
    pub fn run(&mut self, mut progress: impl FnMut(usize, f64, f64), mut on_drop: impl FnMut(&Value)) -> Result<()> {
        if self.pending() == 0 {
            return Ok(());
        }
        let from = match self.done.last() {
            None => (0, self.campaign.initial_state()),
            Some(v) => {
                let end = state_of(&v["end_state"]).map_err(anyhow::Error::msg)?;
                let rpm = |k: &str| v["figures"][k].as_f64().unwrap_or(0.0);
                let speeds = (rpm(FINAL_SPEED.key), rpm(INITIAL_SPEED.key));
                (self.done.len(), self.campaign.cool(&end, speeds))
            }
        };
        let path = self.out.join(JOURNAL);
        let mut file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?;
        let mut failed: Option<anyhow::Error> = None;
        let c = &self.campaign;
        let done = &mut self.done;
        c.run(
            from,
            &mut progress,
            || false,
            |d| {
                let line = drop_line(c, &d);
                let wrote = journal_lines::append_sealed(&mut file, &line);
                if let Err(e) = wrote {
                    failed = Some(anyhow::Error::new(e).context(format!("writing {}", path.display())));
                    return false;
                }
                on_drop(&line);
                done.push(line);
                true
            },
        )
        .map_err(|e| anyhow::anyhow!("drop {} could not be set up: {e}", done.len()))?;
        match failed {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// The settings and the outcome so far, as `campaign.json` holds them.
    fn write_summary(&self, outcome: Option<&Map<String, Value>>) -> Result<()> {
        let p = &self.campaign.params;
        let mut v = json!({
            "model": self.campaign.model().name,
            "fingerprint": self.fingerprint,
            "drops": p.drops,
            "interval_s": p.interval,
            "ambient_c": p.ambient.map(|a| a - ZERO_CELSIUS),
            "temperature_limit_c": p.temperature_limit - ZERO_CELSIUS,
            "spin_up": p.spin_up.as_ref().map(|s| json!({ "time_s": s.time, "rotor_loss_w": s.rotor_loss })),
            "drop_duration_s": self.campaign.model().event.end_time,
            "bbsim_version": env!("CARGO_PKG_VERSION"),
        });
        if let (Some(o), Value::Object(m)) = (outcome, &mut v) {
            m.extend(o.clone());
        }
        crate::files::write(&self.out.join(SUMMARY), serde_json::to_string_pretty(&v)?)
    }

    /// Writes the table, the summary and the plots of the drops journalled.
    pub fn finish(&self) -> Result<Finished> {
        let rows = &self.done;
        let mut names = vec!["drop".to_string(), "start_s".into(), "status".into()];
        for r in rows {
            if let Some(f) = r["figures"].as_object() {
                for k in f.keys() {
                    if !names.contains(k) {
                        names.push(k.clone());
                    }
                }
            }
        }
        let table = crate::results_table::Table::from_rows(names, rows.len(), |i, n| match n {
            "drop" | "start_s" | "status" => rows[i][n].clone(),
            _ => rows[i]["figures"][n].clone(),
        });
        table.write_csv(&self.out.join("campaign.csv"))?;
        table.write_parquet(&self.out.join("campaign.parquet"))?;

        let over_limit = rows.iter().find(|r| !r["over_limit"].is_null()).map(|r| r["over_limit"].clone());
        let bearings = self.thermal_bearings();
        let mut trend = Map::new();
        let mut rdq_rising = Vec::new();
        for figure in ["rdq", "vval"] {
            let mut per = Map::new();
            for b in self.campaign.model().backup_bearings.iter().map(|(_, b)| &b.name) {
                let v: Option<Vec<f64>> = rows.iter().map(|r| r["figures"][format!("{b}_{figure}")].as_f64()).collect();
                if let Some((slope, rise, up)) = v.as_deref().and_then(crate::analyze::trend) {
                    per.insert(b.clone(), json!({ "slope_per_drop": slope, "rise_fraction": rise, "upward": up }));
                    if up && figure == "rdq" {
                        rdq_rising.push(b.clone());
                    }
                }
            }
            trend.insert(figure.into(), Value::Object(per));
        }
        let ended_early = self.ended_early();
        let peak = |b: &str, f: &str| -> Option<f64> {
            rows.iter().filter_map(|r| r["figures"][format!("{b}_{f}")].as_f64()).reduce(f64::max)
        };
        let peaks: Map<String, Value> = bearings
            .iter()
            .map(|b| {
                (
                    b.clone(),
                    json!({ "max_journal_temp_c": peak(b, "max_journal_temp_c"), "max_race_temp_c": peak(b, "max_race_temp_c") }),
                )
            })
            .collect();
        let mut outcome = Map::new();
        outcome.insert("drops_run".into(), json!(rows.len()));
        outcome.insert(
            "ended".into(),
            json!(match &ended_early {
                Some(why) => format!("early, at {why}"),
                None if rows.len() >= self.campaign.params.drops => "after its last drop".to_string(),
                None => "not yet: --resume to go on".to_string(),
            }),
        );
        outcome.insert("first_over_limit".into(), over_limit.clone().unwrap_or(Value::Null));
        outcome.insert("peaks".into(), Value::Object(peaks));
        outcome.insert("trend".into(), Value::Object(trend));
        self.write_summary(Some(&outcome))?;
        let plots = self.plots(&bearings);
        Ok(Finished { drops: rows.len(), over_limit, ended_early, rdq_rising, plots })
    }

    /// The names of the bearings with a network.
    fn thermal_bearings(&self) -> Vec<String> {
        let m = self.campaign.model();
        m.backup_bearings.iter().filter(|(_, b)| b.thermal.is_some()).map(|(_, b)| b.name.clone()).collect()
    }

    fn plots(&self, bearings: &[String]) -> Result<Vec<PathBuf>> {
        let rows = &self.done;
        let series = |name: &str| -> Vec<(f64, f64)> {
            rows.iter()
                .filter_map(|r| Some((r["drop"].as_f64()?, r["figures"][name].as_f64()?)))
                .collect()
        };
        let mut t = LinePlot::new("Peak temperatures per drop", "drop", "temperature (°C)");
        for (i, b) in bearings.iter().enumerate() {
            let c = PlotColor::Palette(i);
            t.series.push(Series::new(format!("{b} journal"), series(&format!("{b}_max_journal_temp_c")), c).with_markers());
            t.series.push(Series::new(format!("{b} inner race"), series(&format!("{b}_max_race_temp_c")), c).dashed());
        }
        let limit = self.campaign.params.temperature_limit - ZERO_CELSIUS;
        let hottest = t.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)).fold(f64::NEG_INFINITY, f64::max);
        let x1 = rows.len().max(1) as f64;
        if hottest >= 0.5 * limit {
            t.series.push(Series::new(format!("limit {limit:.0} °C"), vec![(1.0, limit), (x1, limit)], PlotColor::Gray).dotted());
        } else {
            t.title = format!("Peak temperatures per drop (the limit, {limit:.0} °C, is far above)");
        }
        let mut q = LinePlot::new("RDQ per drop", "drop", "RDQ");
        for (i, (_, b)) in self.campaign.model().backup_bearings.iter().enumerate() {
            q.series.push(Series::new(b.name.clone(), series(&format!("{}_rdq", b.name)), PlotColor::Palette(i)).with_markers());
        }
        let mut files = Vec::new();
        for (p, name) in [(t, "campaign_temperatures"), (q, "campaign_rdq")] {
            let (png, svg) = (self.out.join(format!("{name}.png")), self.out.join(format!("{name}.svg")));
            write_line_plot(&p, &png, &svg)?;
            files.extend([png, svg]);
        }
        Ok(files)
    }
}
