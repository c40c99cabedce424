//! Sweeps (`bbsim sweep`, Python's `bbsim.sweep`): the runs of a sweep file, each recorded the
//! moment it finishes (one JSON line in `runs.jsonl`, flushed and synced), so a sweep killed at
//! any moment and restarted with `resume` recomputes nothing that finished and duplicates
//! nothing; a shard `I/N` runs every N-th run (a Slurm array task each); [`merge`] joins shards.
//! `results.csv` is written from the journal at the end, one row per run in run order.
//!
//! [`open`] checks the file and the folder and reads the journal; the runs go on all cores
//! ([`Sweep::run_local`]) or wherever the caller sends them ([`Sweep::run`] on any machine,
//! [`Journal::append`] where the journal is); [`Sweep::finish`] writes the tables and plots.

use std::collections::{BTreeMap, BTreeSet};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use bbsim_core::io::overrides::apply_overrides;
use bbsim_core::io::parse_model_in;
use bbsim_core::simulation::{RunSummary, SimError, Simulation};
use bbsim_core::sweep::{expand, Run, SweepSpec};
use rayon::prelude::*;
use serde_json::{json, Map, Value};

use crate::results_table::Table;
use crate::timeseries::TimeSeriesWriter;

/// The unit of an axis' numbers: as written in its range or values, "× base" for factors.
fn axis_unit(ax: &bbsim_core::sweep::Axis) -> String {
    use bbsim_core::sweep::AxisValues;
    match &ax.values {
        AxisValues::Range { unit, .. } => unit.clone(),
        AxisValues::Factors { .. } => "× base".into(),
        AxisValues::List(l) => l
            .first()
            .and_then(|v| bbsim_core::sweep::number_unit(v.trim_matches('"')))
            .map(|(_, u)| u)
            .unwrap_or_default(),
    }
}

/// Parses `I/N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let (i, n) = s.split_once('/').ok_or_else(|| format!("`{s}`: expected I/N, e.g. 2/8"))?;
    let (i, n): (usize, usize) = (
        i.trim().parse().map_err(|_| format!("`{s}`: I is not a number"))?,
        n.trim().parse().map_err(|_| format!("`{s}`: N is not a number"))?,
    );
    if n == 0 || i == 0 || i > n {
        return Err(format!("`{s}`: expected 1 ≤ I ≤ N"));
    }
    Ok((i, n))
}

/// FNV-1a 64 of the texts: the identity of a sweep or a calibration (the same file and base
/// model).
pub(crate) fn fingerprint(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain([0xff]) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// A study file's `base`: the built-in rig (`"thesis_rig"`) or a model file relative to the
/// study's folder `dir`, as (text, name, the model's folder).
pub(crate) fn resolve_base(dir: &Path, b: &str) -> Result<(String, String, Option<PathBuf>), String> {
    if b == "thesis_rig" || b == "builtin:thesis_rig" {
        return Ok((bbsim_core::THESIS_RIG_TOML.to_string(), "thesis_rig".to_string(), None));
    }
    let p = dir.join(b);
    let t = std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?;
    let stem = p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    Ok((t, stem, p.parent().map(Path::to_path_buf)))
}

/// Reads and checks a sweep file (every parameter error before any run).
pub fn load_spec(file: &Path) -> Result<(SweepSpec, String)> {
    let text = std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let resolve = |b: &str| resolve_base(&dir, b);
    let spec = SweepSpec::parse(&text, resolve).map_err(|errs| {
        let lines: Vec<String> = errs.iter().map(|e| format!("  {e}")).collect();
        anyhow::anyhow!("{}: {} problem(s):\n{}", file.display(), errs.len(), lines.join("\n"))
    })?;
    // the base model's run-out tables may come from files: their contents belong to the identity
    let runout = parse_model_in(&spec.base_text, &spec.base_label, spec.base_dir.as_deref())
        .map(|m| if m.runout.is_empty() { String::new() } else { format!("{:?}", m.runout) })
        .unwrap_or_default();
    let fp = if runout.is_empty() {
        fingerprint(&[&text, &spec.base_text])
    } else {
        fingerprint(&[&text, &spec.base_text, &runout])
    };
    Ok((spec, fp))
}

/// The figures of one run, flat by name ([`RunSummary::figures`]): numbers and class names.
fn figures(s: &RunSummary) -> Map<String, Value> {
    crate::figures::flat(&s.figures())
}

/// One run of a sweep as a task for any machine: all [`run_task`] needs (the base model's text
/// and where its file names point, the run's overrides and axis values), and where to write its
/// time series, if anywhere. It travels as JSON.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Task {
    pub id: usize,
    pub base_text: String,
    pub base_label: String,
    pub base_dir: Option<PathBuf>,
    pub axes: Vec<String>,
    pub sets: Vec<String>,
    /// The value of each axis; `None` for a word (its label is written instead).
    pub params: Vec<Option<f64>>,
    pub labels: Vec<String>,
    pub timeseries_dir: Option<PathBuf>,
}

/// The task of `run` of `spec`, its time series (if any) into `ts_dir`.
pub fn task(spec: &SweepSpec, run: &Run, ts_dir: Option<&Path>) -> Task {
    Task {
        id: run.id,
        base_text: spec.base_text.clone(),
        base_label: spec.base_label.clone(),
        base_dir: spec.base_dir.clone(),
        axes: spec.axes.iter().map(|a| a.name.clone()).collect(),
        sets: run.sets.clone(),
        params: run.params.iter().map(|v| v.is_finite().then_some(*v)).collect(),
        labels: run.labels.clone(),
        timeseries_dir: ts_dir.map(Path::to_path_buf),
    }
}

/// Runs one simulation of the sweep: its journal line. Never panics, never fails: an error
/// becomes the status.
pub fn run_one(spec: &SweepSpec, run: &Run, ts_dir: Option<&Path>) -> Value {
    run_task(&task(spec, run, ts_dir))
}

/// Runs one task: its journal line (run, status, params, sets, figures, wall_s).
pub fn run_task(task: &Task) -> Value {
    match run_task_until(task, &AtomicBool::new(false)) {
        Some(line) => line,
        // never: nothing sets the flag
        None => {
            json!({ "run": task.id, "status": "error: interrupted", "params": task_params(task), "sets": task.sets, "figures": {}, "wall_s": 0.0 })
        }
    }
}

/// Sets up the drop (or the campaign) of `task` as its run does, without running it: the
/// model, its size against `run`'s limits, the system.
fn set_up(task: &Task) -> Result<()> {
    let text = apply_overrides(&task.base_text, &task.sets).map_err(|e| anyhow::anyhow!("{e}"))?;
    let model = parse_model_in(&text, &task.base_label, task.base_dir.as_deref()).map_err(|e| anyhow::anyhow!("{e}"))?;
    if let Some(params) = model.campaign.clone() {
        bbsim_core::campaign::Campaign::new(&model, params).map_err(anyhow::Error::msg)?;
        return Ok(());
    }
    crate::drop::check_setup(&model, false)?;
    let sim = Simulation::new(&model).map_err(|e| anyhow::anyhow!("{e}"))?;
    crate::drop::check_size(&model, sim.channels().len(), false)
}

/// [`run_task`] that stops when `stop` is set (checked after every step of the drop): `None`
/// then, nothing to journal, the run still to do (a sweep stopped by Ctrl-C resumes with it).
pub fn run_task_until(task: &Task, stop: &AtomicBool) -> Option<Value> {
    let (spec, run, ts_dir) = (task, task, task.timeseries_dir.as_deref());
    let t0 = Instant::now();
    let interrupt = || stop.load(Ordering::Relaxed);
    let result = (|| -> Result<Option<Map<String, Value>>> {
        let text = apply_overrides(&spec.base_text, &run.sets).map_err(|e| anyhow::anyhow!("{e}"))?;
        let model =
            parse_model_in(&text, &spec.base_label, spec.base_dir.as_deref()).map_err(|e| anyhow::anyhow!("{e}"))?;
        // a model with a [campaign] is a campaign: the run's figures are its last drop's and
        // its own (bbsim_core::campaign::Campaign::figures); no time series
        if let Some(params) = model.campaign.clone() {
            let c = bbsim_core::campaign::Campaign::new(&model, params).map_err(anyhow::Error::msg)?;
            let mut drops = Vec::new();
            let mut interrupted = false;
            c.run((0, c.initial_state()), |_, _, _| {}, &interrupt, |d| {
                interrupted |= matches!(d.error, Some(SimError::Interrupted { .. }));
                drops.push(d);
                true
            })
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            if interrupted {
                return Ok(None);
            }
            return Ok(Some(crate::figures::flat(&c.figures(&drops))));
        }
        // a run of a sweep is bounded like `bbsim run` (the limits of `--allow-large`)
        crate::drop::check_setup(&model, false)?;
        let mut sim = Simulation::new(&model).map_err(|e| anyhow::anyhow!("{e}"))?;
        crate::drop::check_size(&model, sim.channels().len(), false)?;
        let (summary, error) = match ts_dir {
            Some(dir) => {
                crate::files::create_dir_all(dir)?;
                let mut w = TimeSeriesWriter::create(dir, &sim.channels(), false)?;
                let mut werr = None;
                let s = sim.run_interruptible(
                    |v| {
                        if werr.is_none() {
                            werr = w.push(v).err();
                        }
                    },
                    |_, _| {},
                    interrupt,
                );
                w.finish()?;
                if let Some(e) = werr {
                    return Err(e);
                }
                s
            }
            None => sim.run_interruptible(|_| {}, |_, _| {}, interrupt),
        };
        match error {
            None => Ok(Some(figures(&summary))),
            Some(SimError::Interrupted { .. }) => Ok(None),
            Some(e) => Err(anyhow::anyhow!("{e}")),
        }
    })();
    let params = task_params(task);
    let (status, figs) = match result {
        Ok(Some(f)) => ("ok".to_string(), f),
        Ok(None) => return None,
        Err(e) => (format!("error: {e:#}"), Map::new()),
    };
    Some(json!({
        "run": run.id,
        "status": status,
        "params": params,
        "sets": run.sets,
        "figures": figs,
        "wall_s": t0.elapsed().as_secs_f64(),
    }))
}

/// A sweep's journal read back: the records that passed their check, by run id, and what was
/// rejected (line number and why), to be rerun and reported.
pub type JournalRead = crate::journal_lines::Kept<usize>;

/// The journal's finished runs by id, read by [`crate::journal_lines::keep`]: a record that
/// fails `check` (its run id, or why it cannot be trusted) or repeats a run is rejected, and
/// its run is done again.
fn read_journal(path: &Path, check: impl Fn(&Value) -> Result<usize, String>) -> Result<JournalRead> {
    crate::journal_lines::keep(path, check, "the run is done again", |id| format!("run {id}"))
}

/// The parameters of a task as its journal line records them: numbers in the axis' unit, a
/// word as written.
fn task_params(task: &Task) -> Map<String, Value> {
    task.axes
        .iter()
        .zip(task.params.iter().zip(&task.labels))
        .map(|(a, (v, l))| (a.clone(), v.map_or_else(|| json!(l), |v| json!(v))))
        .collect()
}

/// [`task_params`] of `run` of `spec`.
fn params_json(spec: &SweepSpec, run: &Run) -> Map<String, Value> {
    task_params(&task(spec, run, None))
}

/// The keys of a journal record ([`run_task_until`]), its checksum aside.
const RECORD_KEYS: [&str; 6] = ["run", "status", "params", "sets", "figures", "wall_s"];

/// Whether journal line `v` is a record of a run of this design and shard: its id in range
/// and in the shard, its params and sets those of that run.
fn check_record(v: &Value, spec: &SweepSpec, all: &[Run], shard: (usize, usize)) -> Result<usize, String> {
    crate::journal_lines::only_keys(v, &RECORD_KEYS)?;
    let id = v["run"].as_u64().ok_or("no run id")? as usize;
    let run = all.get(id).ok_or_else(|| format!("run {id} is out of range (the sweep has {} runs)", all.len()))?;
    if id % shard.1 != shard.0 - 1 {
        return Err(format!("run {id} is not in shard {}/{}", shard.0, shard.1));
    }
    if v["params"] != Value::Object(params_json(spec, run)) {
        return Err(format!(
            "run {id}'s params {} are not the design's {}",
            v["params"],
            json!(params_json(spec, run))
        ));
    }
    if v["sets"] != json!(run.sets) {
        return Err(format!("run {id}'s sets {} are not the design's {}", v["sets"], json!(run.sets)));
    }
    if !v["status"].is_string() || !v["figures"].is_object() {
        return Err(format!("run {id}'s record has no status or figures"));
    }
    Ok(id)
}

/// A sweep opened in its folder: the file checked, sweep.json written, the journal read.
pub struct Sweep {
    pub spec: SweepSpec,
    /// Every run of the sweep file.
    pub all: Vec<Run>,
    /// (I, N): the I-th (1-based) of N shards.
    pub shard: (usize, usize),
    pub out: PathBuf,
    meta: Value,
    /// Run ids recorded in the journal when the sweep was opened.
    done_before: BTreeSet<usize>,
    /// Journal lines that could not be trusted when the sweep was opened (line and why):
    /// dropped from the journal, their runs pending again.
    pub journal_rejected: Vec<String>,
}

/// Opens the sweep of `file` in `out`: checks the file (every parameter error before any run)
/// and the folder (a journal there is continued only with `resume`, and only if it is of the
/// same sweep and shard), writes sweep.json and reads the journal.
pub fn open(file: &Path, out: &Path, resume: bool, shard: Option<(usize, usize)>) -> Result<Sweep> {
    let (spec, fp) = load_spec(file)?;
    let all = expand(&spec);
    // what makes every run fail at its setup (a `set` beyond `run`'s limits, a model that
    // parses but cannot be set up) is refused before any run: the first and the last run of
    // the design are set up, and when both fail the sweep is not started
    if let (Some(first), Some(last)) = (all.first(), all.last()) {
        let (a, b) = (set_up(&task(&spec, first, None)), set_up(&task(&spec, last, None)));
        if let (Err(a), Err(_)) = (a, b) {
            bail!(
                "{}: its runs cannot be set up (the first and the last of the {} were tried; no run started): run {}: {a:#}",
                file.display(),
                all.len(),
                first.id + 1
            );
        }
    }
    let (shard_i, shard_n) = shard.unwrap_or((1, 1));
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let meta_path = out.join("sweep.json");
    let journal = out.join("runs.jsonl");
    let meta = json!({
        "name": spec.name,
        "sweep_file": file.display().to_string(),
        "fingerprint": fp,
        "total_runs": all.len(),
        "shard": [shard_i, shard_n],
        "axes": spec.axes.iter().map(|ax| json!({"name": ax.name, "keys": ax.keys, "unit": axis_unit(ax)})).collect::<Vec<_>>(),
        "bbsim_version": env!("CARGO_PKG_VERSION"),
    });
    // an empty journal (the sweep was killed before its first run finished) holds nothing to
    // continue or to protect
    let has_records = std::fs::metadata(&journal).map(|m| m.len() > 0).unwrap_or(false);
    if has_records {
        if !resume {
            bail!(
                "{} already holds a sweep's results: --resume to continue it, or choose another --out",
                out.display()
            );
        }
        let old: Value =
            serde_json::from_str(&std::fs::read_to_string(&meta_path).unwrap_or_default()).unwrap_or(Value::Null);
        if old["fingerprint"] != meta["fingerprint"] || old["shard"] != meta["shard"] {
            bail!(
                "{}: the results there are of another sweep or shard (the sweep file or its base model changed): choose another --out",
                out.display()
            );
        }
    }
    crate::files::write(&meta_path, serde_json::to_string_pretty(&meta)?)?;
    let read = read_journal(&journal, |v| check_record(v, &spec, &all, (shard_i, shard_n)))?;
    let done_before = read.records.into_keys().collect();
    Ok(Sweep {
        spec,
        all,
        shard: (shard_i, shard_n),
        out: out.to_path_buf(),
        meta,
        done_before,
        journal_rejected: read.rejected,
    })
}

/// The journal `runs.jsonl`, open for appending.
pub struct Journal(Mutex<File>);

impl Journal {
    /// Appends one run's line, flushed and synced to disk before it returns.
    pub fn append(&self, line: &Value) -> std::io::Result<()> {
        let mut f = self.0.lock().unwrap_or_else(|p| p.into_inner());
        crate::journal_lines::append_sealed(&mut f, line)
    }
}

/// What [`Sweep::finish`] wrote.
pub struct Finished {
    /// Runs in the tables (this shard's runs in the journal).
    pub rows: usize,
    /// Of them, the runs whose status is not "ok".
    pub failed: usize,
    /// The plot files, or why there are none (a plot that cannot be made does not fail the sweep).
    pub plots: Result<Vec<PathBuf>>,
}

impl Sweep {
    /// This shard's runs.
    pub fn mine(&self) -> Vec<&Run> {
        let (shard_i, shard_n) = self.shard;
        self.all.iter().filter(|r| r.id % shard_n == shard_i - 1).collect()
    }

    /// This shard's runs not in the journal when the sweep was opened, in run order.
    pub fn pending(&self) -> Vec<&Run> {
        self.mine().into_iter().filter(|r| !self.done_before.contains(&r.id)).collect()
    }

    /// The folder of a run's time series, when the sweep file asks for them.
    pub fn timeseries_dir(&self, run: &Run) -> Option<PathBuf> {
        self.spec.timeseries.then(|| self.out.join("runs").join(format!("run_{:05}", run.id)))
    }

    /// Runs one run of the sweep here: its journal line (see [`run_one`]).
    pub fn run(&self, run: &Run) -> Value {
        run_one(&self.spec, run, self.timeseries_dir(run).as_deref())
    }

    /// The task of a run, for another machine ([`run_task`]).
    pub fn task(&self, run: &Run) -> Task {
        task(&self.spec, run, self.timeseries_dir(run).as_deref())
    }

    /// The identity of the sweep file and its base model (sweep.json's `fingerprint`).
    pub fn fingerprint(&self) -> &str {
        self.meta["fingerprint"].as_str().unwrap_or_default()
    }

    /// The journal, open for appending.
    pub fn journal(&self) -> Result<Journal> {
        let path = self.out.join("runs.jsonl");
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(&path)
            .with_context(|| format!("opening {}", path.display()))?;
        Ok(Journal(Mutex::new(file)))
    }

    /// Runs `runs` on `jobs` threads (default: all cores), each line journalled as its run
    /// finishes; `on_done(line)` after each.
    pub fn run_local(&self, runs: &[&Run], jobs: Option<usize>, on_done: impl Fn(&Value) + Sync) -> Result<()> {
        self.run_local_until(runs, jobs, on_done, &AtomicBool::new(false))
    }

    /// [`Sweep::run_local`] that stops when `stop` is set: the runs in progress stop at their
    /// next step and are not journalled, none starts after it; the journal holds the runs that
    /// finished, so `resume` continues with the others, losing and repeating nothing.
    pub fn run_local_until(
        &self,
        runs: &[&Run],
        jobs: Option<usize>,
        on_done: impl Fn(&Value) + Sync,
        stop: &AtomicBool,
    ) -> Result<()> {
        let journal = self.journal()?;
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.unwrap_or(0)).build()?;
        let write_errors: Mutex<Option<anyhow::Error>> = Mutex::new(None);
        pool.install(|| {
            runs.par_iter().for_each(|run| {
                if stop.load(Ordering::Relaxed) {
                    return;
                }
                let Some(line) = run_task_until(&self.task(run), stop) else { return };
                if let Err(e) = journal.append(&line) {
                    *write_errors.lock().unwrap_or_else(|p| p.into_inner()) = Some(e.into());
                }
                on_done(&line);
            })
        });
        if let Some(e) = write_errors.into_inner().unwrap_or(None) {
            return Err(e).context("writing runs.jsonl");
        }
        Ok(())
    }

    /// The journal read back and checked against this sweep's design, as [`open`] reads it
    /// (the file rewritten without the lines it rejects).
    pub fn read_journal(&self) -> Result<JournalRead> {
        let (spec, all, shard) = (&self.spec, &self.all, self.shard);
        read_journal(&self.out.join("runs.jsonl"), |v| check_record(v, spec, all, shard))
    }

    /// results.csv and results.parquet from the journal, then the plots.
    pub fn finish(&self) -> Result<Finished> {
        let done = self.read_journal()?.records;
        let rows: Vec<&Value> = self.mine().iter().filter_map(|r| done.get(&r.id)).collect();
        // never replace tables with fewer rows than they hold: a journal that lost records
        // (whatever the way) must not take the results with it
        let had = results_rows(&self.out.join("results.csv"));
        if had > rows.len() {
            bail!(
                "{}: results.csv holds {had} runs but the journal only {}: not overwriting it (see the journal \
                 warnings above; move results.csv away to write the tables of the journal as it is)",
                self.out.display(),
                rows.len()
            );
        }
        write_results(&self.out, &spec_axis_names(&self.meta), &rows)?;
        let failed = rows.iter().filter(|r| r["status"] != "ok").count();
        let plots = crate::sweep_plot::plot_sweep(&self.out, &[]);
        Ok(Finished { rows: rows.len(), failed, plots })
    }
}

/// The data rows of an existing results.csv (0 when there is none or it cannot be read as CSV).
fn results_rows(path: &Path) -> usize {
    csv::Reader::from_path(path).map(|mut r| r.records().filter(|x| x.is_ok()).count()).unwrap_or(0)
}

fn spec_axis_names(meta: &Value) -> Vec<String> {
    meta["axes"]
        .as_array()
        .map(|a| a.iter().filter_map(|x| x["name"].as_str().map(String::from)).collect())
        .unwrap_or_default()
}

/// `results.csv` and `results.parquet`: run, status, the axes, every figure (the union over the
/// runs, sorted), wall_s; one row per run in run order.
fn write_results(out: &Path, axes: &[String], rows: &[&Value]) -> Result<()> {
    let mut fig_names: BTreeSet<String> = BTreeSet::new();
    for r in rows {
        if let Some(f) = r["figures"].as_object() {
            fig_names.extend(f.keys().cloned());
        }
    }
    let names: Vec<String> = ["run".to_string(), "status".to_string()]
        .into_iter()
        .chain(axes.iter().cloned())
        .chain(fig_names.iter().cloned())
        .chain(["wall_s".to_string()])
        .collect();
    let n_axes = axes.len();
    let table = Table::from_rows(names.clone(), rows.len(), |r, name| {
        let row = rows[r];
        match name {
            "run" | "status" | "wall_s" => row[name].clone(),
            _ if names[2..2 + n_axes].iter().any(|a| a == name) => row["params"][name].clone(),
            _ => row["figures"][name].clone(),
        }
    });
    table.write_csv(&out.join("results.csv"))?;
    table.write_parquet(&out.join("results.parquet"))
}

/// What [`merge`] found.
pub struct Merged {
    /// Runs merged.
    pub runs: usize,
    /// Runs of the sweep.
    pub total: usize,
    /// Run ids present in more than one folder (the first kept).
    pub duplicates: Vec<usize>,
    /// Run ids in no folder.
    pub missing: Vec<usize>,
    /// Journal lines that could not be trusted (folder, line and why), left out.
    pub rejected: Vec<String>,
}

/// `bbsim sweep merge DIR... --out DIR`: joins shard folders; finds runs that are missing or
/// present twice.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Merged> {
    if dirs.is_empty() {
        bail!("bbsim sweep merge DIR... : give the shard folders");
    }
    let mut meta0: Option<Value> = None;
    let mut all: BTreeMap<usize, Value> = BTreeMap::new();
    let mut duplicates = Vec::new();
    let mut rejected = Vec::new();
    for d in dirs {
        let m: Value = serde_json::from_str(
            &std::fs::read_to_string(d.join("sweep.json"))
                .with_context(|| format!("{}: no sweep.json (not a sweep folder)", d.display()))?,
        )?;
        if let Some(m0) = &meta0 {
            if m0["fingerprint"] != m["fingerprint"] {
                bail!("{}: a different sweep from {} (fingerprints differ)", d.display(), dirs[0].display());
            }
        } else {
            meta0 = Some(m.clone());
        }
        let total = m["total_runs"].as_u64().unwrap_or(0) as usize;
        let read = read_journal(&d.join("runs.jsonl"), |v| match v["run"].as_u64() {
            Some(id) if (id as usize) < total => Ok(id as usize),
            Some(id) => Err(format!("run {id} is out of range (the sweep has {total} runs)")),
            None => Err("no run id".into()),
        })?;
        rejected.extend(read.rejected);
        for (id, v) in read.records {
            match all.entry(id) {
                std::collections::btree_map::Entry::Occupied(_) => duplicates.push(id),
                std::collections::btree_map::Entry::Vacant(e) => {
                    e.insert(v);
                }
            }
        }
    }
    let meta = meta0.unwrap_or(Value::Null);
    let total = meta["total_runs"].as_u64().unwrap_or(0) as usize;
    let missing: Vec<usize> = (0..total).filter(|i| !all.contains_key(i)).collect();
    crate::files::create_dir_all(out)?;
    let mut merged = meta.clone();
    merged["shard"] = json!([1, 1]);
    crate::files::write(&out.join("sweep.json"), serde_json::to_string_pretty(&merged)?)?;
    let mut f = crate::files::create(&out.join("runs.jsonl"))?;
    for v in all.values() {
        writeln!(f, "{}", crate::journal_lines::seal(v))?;
    }
    let rows: Vec<&Value> = all.values().collect();
    write_results(out, &spec_axis_names(&meta), &rows)?;
    Ok(Merged { runs: all.len(), total, duplicates, missing, rejected })
}
