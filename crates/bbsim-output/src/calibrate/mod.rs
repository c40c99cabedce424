//! Calibrations (`bbsim calibrate`): [`open`] checks the file (every parameter range and
//! observation against the base model, before any run) and the folder, and reads the journal;
//! [`Calibration::run`] fits, each evaluation (one parameter vector, all observations) journalled
//! the moment it finishes in `evaluations.jsonl` (flushed and synced; a line cut short by a
//! kill is dropped), the columns of a Jacobian on all cores; `resume` reuses every journalled
//! evaluation (keyed by the exact overrides of its parameter vector), so a killed calibration
//! repeats nothing. [`report`] writes calibration.json/.md, calibrated.toml and the plots.

mod journal;
mod plots;
pub mod report;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use bbsim_core::calibrate::{
    evaluate, fit, identifiability, CalibrationSpec, FitOutcome, Identifiability, ObservationKind,
};
use bbsim_core::units::{column_unit_factor, Dim};
use rayon::prelude::*;
use serde_json::{json, Value};

pub use journal::Journal;

/// Reads and checks a calibration file: the spec (records loaded) and its fingerprint.
pub fn load_spec(file: &Path) -> Result<(CalibrationSpec, String)> {
    let text = std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
    let resolve = |b: &str| crate::sweep::resolve_base(&dir, b);
    let mut spec = CalibrationSpec::parse(&text, resolve).map_err(|errs| {
        let lines: Vec<String> = errs.iter().map(|e| format!("  {e}")).collect();
        anyhow::anyhow!("{}: {} problem(s):\n{}", file.display(), errs.len(), lines.join("\n"))
    })?;
    let mut parts = vec![text.clone(), spec.base_text.clone()];
    for (i, o) in spec.observations.iter_mut().enumerate() {
        if let ObservationKind::Record(r) = &mut o.kind {
            let at = format!("{}: observations[{i}] ({})", file.display(), o.name);
            let path = dir.join(&r.file);
            let rec = crate::record::Record::read(&path).with_context(|| format!("{at}.file"))?;
            let tname = rec.resolve("t_s", "t", Dim::TIME);
            let t = rec
                .finite_column(&tname, column_unit_factor(&tname, Dim::TIME).unwrap_or(1.0))
                .with_context(|| at.clone())?;
            // the column in the channel's own unit
            let dim = [Dim::LENGTH, Dim::FORCE, Dim::ANGULAR_SPEED, Dim::CURRENT, Dim::TIME]
                .into_iter()
                .find(|d| column_unit_factor(&r.channel, *d).is_some());
            let factor = match dim {
                Some(d) => {
                    column_unit_factor(&r.column, d).unwrap_or(1.0) / column_unit_factor(&r.channel, d).unwrap_or(1.0)
                }
                None => 1.0,
            };
            let y = rec.finite_column(&r.column, factor).with_context(|| format!("{at}.column"))?;
            if t.windows(2).any(|w| w[1] <= w[0]) {
                bail!("{at}: {}: the time column `{tname}` does not increase", path.display());
            }
            parts.push(format!("{t:?}{y:?}"));
            r.samples = Some((t, y));
        }
    }
    let refs: Vec<&str> = parts.iter().map(String::as_str).collect();
    Ok((spec, crate::sweep::fingerprint(&refs)))
}

/// A calibration opened in its folder.
pub struct Calibration {
    pub spec: CalibrationSpec,
    pub file: PathBuf,
    pub out: PathBuf,
    pub fingerprint: String,
    journal: Journal,
    /// Journal lines that could not be trusted when opened (dropped; their evaluations run again).
    pub journal_rejected: Vec<String>,
    /// Evaluations in the journal when opened.
    pub journalled: usize,
}

/// The meta file of a calibration folder.
const META: &str = "calibrate.json";

/// Opens the calibration of `file` in `out`: checks the file, and the folder (a journal there is
/// continued only with `resume`, and only of the same file and base model).
pub fn open(file: &Path, out: &Path, resume: bool) -> Result<Calibration> {
    let (spec, fp) = load_spec(file)?;
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let path = out.join("evaluations.jsonl");
    let has = std::fs::metadata(&path).map(|m| m.len() > 0).unwrap_or(false);
    if has {
        if !resume {
            bail!(
                "{} already holds a calibration's evaluations: --resume to continue it, or choose another --out",
                out.display()
            );
        }
        let old: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(META)).unwrap_or_default()).unwrap_or(Value::Null);
        if old["fingerprint"] != json!(fp) {
            bail!("{}: the evaluations there are of another calibration (the file or its base model changed): choose another --out", out.display());
        }
    }
    let meta = json!({ "name": spec.name, "calibration_file": file.display().to_string(), "fingerprint": fp, "bbsim_version": env!("CARGO_PKG_VERSION") });
    crate::files::write(&out.join(META), serde_json::to_string_pretty(&meta)?)?;
    let names: Vec<String> = spec.observations.iter().map(|o| o.name.clone()).collect();
    let (journal, rejected) = Journal::open(&path, &names)?;
    let journalled = journal.len();
    Ok(Calibration {
        spec,
        file: file.to_path_buf(),
        out: out.to_path_buf(),
        fingerprint: fp,
        journal,
        journal_rejected: rejected,
        journalled,
    })
}

/// The result of a calibration run.
pub struct Calibrated {
    pub outcome: FitOutcome,
    pub identifiability: Identifiability,
    /// Each observation's value (SI) at the start and at the fit.
    pub start_values: Vec<Option<f64>>,
    pub fitted_values: Vec<Option<f64>>,
    /// Evaluations simulated in this run, and taken from the journal.
    pub simulated: usize,
    pub reused: usize,
}

impl Calibration {
    /// The plan, as `--check` prints it.
    pub fn plan(&self) -> String {
        Self::plan_of(&self.spec)
    }

    /// The plan of a checked file.
    pub fn plan_of(s: &CalibrationSpec) -> String {
        let mut out = format!(
            "{}: base {}, {} parameters, {} observations, {:?} (at most {} evaluations, step {})\n",
            s.name,
            s.base_label,
            s.parameters.len(),
            s.observations.len(),
            s.fit.method,
            s.fit.max_evaluations,
            s.fit.step
        );
        for p in &s.parameters {
            out += &format!(
                "  parameter {}: {} = {} in [{}, {}]{} ({:?})\n",
                p.name,
                p.keys.join(", "),
                p.start,
                p.lower,
                p.upper,
                if p.unit.is_empty() { String::new() } else { format!(" {}", p.unit) },
                p.scale
            );
        }
        let mut levitated: Vec<[u64; 3]> = Vec::new();
        let mut runs = 0;
        for o in &s.observations {
            let asked = match &o.kind {
                ObservationKind::Unbalance { runs, .. } => runs.clone(),
                ObservationKind::LevitatedOrbit { run, .. } => vec![*run],
                _ => {
                    runs += 1;
                    vec![]
                }
            };
            let n = asked.len().max(1);
            for r in asked {
                if !levitated.contains(&r.key()) {
                    levitated.push(r.key());
                    runs += 1;
                }
            }
            out += &format!(
                "  observation {} ({}): target {} ± {} {} ({} simulation(s))\n",
                o.name,
                o.kind.key(),
                crate::number::significant(o.display(o.target), 4),
                crate::number::significant(o.display(o.tolerance), 4),
                o.unit,
                n
            );
        }
        out += &format!("  {runs} simulations per evaluation (levitated runs shared between observations)\n");
        out
    }

    /// The parameter values (each in its unit) at normalised `u`.
    pub fn values(&self, u: &[f64]) -> Vec<f64> {
        self.spec.parameters.iter().zip(u).map(|(p, u)| p.value(*u)).collect()
    }

    /// Fits on `jobs` threads (default all cores); `on_eval(line)` after each evaluation run.
    pub fn run(&self, jobs: Option<usize>, on_eval: impl Fn(&Value) + Sync) -> Result<Calibrated> {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.unwrap_or(0)).build()?;
        let spec = &self.spec;
        let write_error: Mutex<Option<anyhow::Error>> = Mutex::new(None);
        let (simulated, reused) = (Mutex::new(0usize), Mutex::new(0usize));
        let mut batch = |us: &[Vec<f64>]| -> Vec<Option<Vec<f64>>> {
            let vals: Vec<Vec<f64>> = us.iter().map(|u| self.values(u)).collect();
            let todo: Vec<usize> = {
                let mut seen: Vec<Vec<String>> = Vec::new();
                (0..us.len())
                    .filter(|&k| {
                        let sets = spec.sets(&vals[k]);
                        let new = !self.journal.contains(&sets) && !seen.contains(&sets);
                        seen.push(sets);
                        new
                    })
                    .collect()
            };
            *reused.lock().unwrap_or_else(|p| p.into_inner()) += us.len() - todo.len();
            *simulated.lock().unwrap_or_else(|p| p.into_inner()) += todo.len();
            pool.install(|| {
                todo.par_iter().for_each(|&k| {
                    let t0 = Instant::now();
                    let figures = evaluate(spec, &vals[k]);
                    let line = journal::line(spec, &vals[k], &figures, t0.elapsed().as_secs_f64());
                    if let Err(e) = self.journal.append(spec.sets(&vals[k]), &line) {
                        *write_error.lock().unwrap_or_else(|p| p.into_inner()) = Some(e);
                    }
                    on_eval(&line);
                })
            });
            vals.iter().map(|v| self.journal.residuals(spec, &spec.sets(v))).collect()
        };
        let u0: Vec<f64> = spec.parameters.iter().map(|p| p.unit_of(p.start)).collect();
        let outcome = fit(&u0, &spec.fit, &mut batch)
            .map_err(|e| anyhow::anyhow!("{e}: {}", self.journal.errors_of(&spec.sets(&self.values(&u0)))))?;
        if let Some(e) = write_error.into_inner().unwrap_or(None) {
            return Err(e).context("writing evaluations.jsonl");
        }
        let (m, n) = (spec.observations.len(), spec.parameters.len());
        let id = identifiability(&outcome.jacobian, m, n, &outcome.u);
        let start_values = self.journal.values(&spec.sets(&self.values(&outcome.start_u)), m);
        let fitted_values = self.journal.values(&spec.sets(&self.values(&outcome.u)), m);
        Ok(Calibrated {
            outcome,
            identifiability: id,
            start_values,
            fitted_values,
            simulated: simulated.into_inner().unwrap_or(0),
            reused: reused.into_inner().unwrap_or(0),
        })
    }
}

/// The journal's records by their overrides (for tests and tools).
pub fn read_journal(out: &Path, spec: &CalibrationSpec) -> Result<BTreeMap<Vec<String>, Value>> {
    let names: Vec<String> = spec.observations.iter().map(|o| o.name.clone()).collect();
    Ok(Journal::open(&out.join("evaluations.jsonl"), &names)?.0.records())
}
