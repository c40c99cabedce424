//! `evaluations.jsonl`: one JSON line per evaluation (the overrides of its parameter vector,
//! the parameter values, each observation's value or error), appended, flushed and synced the
//! moment it finishes; read back keyed by the overrides, a line cut short by a kill dropped.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

use anyhow::{Context, Result};
use bbsim_core::calibrate::CalibrationSpec;
use serde_json::{json, Map, Value};

/// The journal: the file open for appending and the records by their overrides.
pub struct Journal {
    file: Mutex<File>,
    records: Mutex<BTreeMap<Vec<String>, Value>>,
}

/// The journal line of an evaluation at `values` with `figures` (SI, in observation order).
pub fn line(spec: &CalibrationSpec, values: &[f64], figures: &[Result<f64, String>], wall_s: f64) -> Value {
    let params: Map<String, Value> =
        spec.parameters.iter().zip(values).map(|(p, v)| (p.name.clone(), json!(v))).collect();
    let mut obs = Map::new();
    let mut errors = Map::new();
    let mut exact = Vec::new();
    for (o, f) in spec.observations.iter().zip(figures) {
        match f {
            Ok(v) => {
                obs.insert(o.name.clone(), json!(v));
                exact.push(json!(format!("{v:?}")));
            }
            Err(e) => {
                obs.insert(o.name.clone(), Value::Null);
                errors.insert(o.name.clone(), json!(e));
                exact.push(Value::Null);
            }
        }
    }
    let status = match errors.iter().next() {
        None => "ok".to_string(),
        Some((k, e)) => format!("error: {k}: {}", e.as_str().unwrap_or_default()),
    };
    json!({ "sets": spec.sets(values), "params": params, "observations": obs, "exact": exact, "errors": errors, "status": status, "wall_s": wall_s })
}

/// The keys of an evaluation's record ([`line`]), its checksum aside.
const RECORD_KEYS: [&str; 7] = ["sets", "params", "observations", "exact", "errors", "status", "wall_s"];

fn sets_of(v: &Value) -> Option<Vec<String>> {
    v["sets"].as_array()?.iter().map(|s| s.as_str().map(String::from)).collect()
}

impl Journal {
    /// Opens (creates) the journal at `path` for observations `names`: the records that pass
    /// their check; rejected lines (line and why) are dropped from the file and reported.
    pub fn open(path: &Path, names: &[String]) -> Result<(Journal, Vec<String>)> {
        let check = |v: &Value| -> Result<Vec<String>, String> {
            crate::journal_lines::only_keys(v, &RECORD_KEYS)?;
            let sets = sets_of(v).ok_or("no sets")?;
            let exact = v["exact"].as_array().ok_or("no exact values")?;
            let same = v["observations"]
                .as_object()
                .is_some_and(|o| o.len() == names.len() && names.iter().all(|n| o.contains_key(n)));
            if !same || exact.len() != names.len() {
                return Err("its observations are not this file's".to_string());
            }
            Ok(sets)
        };
        let kept =
            crate::journal_lines::keep(path, check, "the evaluation is done again", |_| "the same parameters".into())?;
        let (records, rejected) = (kept.records, kept.rejected);
        let file = OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .with_context(|| format!("opening {}", path.display()))?;
        Ok((Journal { file: Mutex::new(file), records: Mutex::new(records) }, rejected))
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, BTreeMap<Vec<String>, Value>> {
        self.records.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn len(&self) -> usize {
        self.lock().len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn contains(&self, sets: &[String]) -> bool {
        self.lock().contains_key(sets)
    }

    /// Appends a line, flushed and synced before it returns, and keeps it.
    pub fn append(&self, sets: Vec<String>, line: &Value) -> Result<()> {
        {
            let mut f = self.file.lock().unwrap_or_else(|p| p.into_inner());
            writeln!(f, "{}", crate::journal_lines::seal(line)).and_then(|_| f.flush()).and_then(|_| f.sync_data())?;
        }
        self.lock().insert(sets, line.clone());
        Ok(())
    }

    /// Each observation's value (SI, exact) of the evaluation with these overrides.
    pub fn values(&self, sets: &[String], m: usize) -> Vec<Option<f64>> {
        let r = self.lock();
        let Some(v) = r.get(sets) else { return vec![None; m] };
        (0..m).map(|i| v["exact"][i].as_str().and_then(|s| s.parse::<f64>().ok()).filter(|x| x.is_finite())).collect()
    }

    /// The normalised residuals of the evaluation with these overrides (`None`: an observation
    /// failed, or no such evaluation).
    pub fn residuals(&self, spec: &CalibrationSpec, sets: &[String]) -> Option<Vec<f64>> {
        let vals = self.values(sets, spec.observations.len());
        spec.observations.iter().zip(vals).map(|(o, v)| v.map(|v| o.residual(v))).collect()
    }

    /// The errors of an evaluation, for a message.
    pub fn errors_of(&self, sets: &[String]) -> String {
        self.lock().get(sets).map(|v| v["status"].as_str().unwrap_or_default().to_string()).unwrap_or_default()
    }

    /// All records by their overrides.
    pub fn records(&self) -> BTreeMap<Vec<String>, Value> {
        self.lock().clone()
    }
}
