//! `bbsim._bbsim`: the native half of the Python package `bbsim`. Conversion only: Python
//! objects in, bbsim-core and bbsim-output called, Python objects (or JSON text and raw
//! float64 bytes that `bbsim/__init__.py` turns into dicts, DataFrames and arrays) out.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use bbsim_core::error::ModelErrors;
use bbsim_core::simulation::{RunSummary, SimError, Simulation};
use bbsim_core::units::{parse_quantity, Dim};
use bbsim_output::model_input::{LoadError, ModelSource};
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyBytes, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

pyo3::create_exception!(
    bbsim,
    ModelError,
    PyValueError,
    "A model (or an argument) that bbsim refuses. `.key` is the key path (`backup_bearings[0].friction`, \"\" for the whole file), `.value` the value as written (or None), `.message` what was expected; `.errors` lists every problem found as dicts with these keys and `line`."
);
pyo3::create_exception!(
    bbsim,
    SimulationError,
    PyRuntimeError,
    "A drop that could not be completed: the message says when and where (the state and its owner)."
);

/// A ModelError for one problem that has no place in a file (an argument).
fn arg_error(key: &str, value: Option<String>, message: String) -> PyErr {
    let full = match &value {
        Some(v) => format!("{key} = {v}: {message}"),
        None if key.is_empty() => message.clone(),
        None => format!("{key}: {message}"),
    };
    model_error(full, vec![(key.to_string(), value, message, None)])
}

/// A ModelError with its attributes: `errors` as (key, value, message, line).
fn model_error(text: String, errors: Vec<(String, Option<String>, String, Option<(usize, usize)>)>) -> PyErr {
    Python::with_gil(|py| {
        let err = ModelError::new_err(text.trim_end().to_string());
        let value = err.value(py);
        let list = PyList::empty(py);
        for (k, v, m, line) in &errors {
            let d = PyDict::new(py);
            let _ = d.set_item("key", k);
            let _ = d.set_item("value", v);
            let _ = d.set_item("message", m);
            let _ = d.set_item("line", line.map(|(l, _)| l));
            let _ = list.append(d);
        }
        let first = errors.first();
        let _ = value.setattr("key", first.map(|e| e.0.clone()).unwrap_or_default());
        let _ = value.setattr("value", first.and_then(|e| e.1.clone()));
        let _ = value.setattr("message", first.map(|e| e.2.clone()).unwrap_or_else(|| text.clone()));
        let _ = value.setattr("errors", list);
        err
    })
}

fn model_errors(e: &ModelErrors) -> PyErr {
    model_error(
        e.to_string(),
        e.errors.iter().map(|x| (x.path.clone(), x.value.clone(), x.expected.clone(), x.line)).collect(),
    )
}

fn load_error(e: LoadError) -> PyErr {
    match &e {
        LoadError::Model(m) => model_errors(m),
        LoadError::Override { key, message, .. } => {
            model_error(e.to_string(), vec![(key.clone(), None, message.clone(), None)])
        }
        LoadError::Read(_) => pyo3::exceptions::PyOSError::new_err(e.to_string()),
    }
}

/// A bbsim-output error (anyhow) as a Python exception: a refused model as ModelError.
fn output_error(e: anyhow::Error) -> PyErr {
    if let Some(m) = e.downcast_ref::<ModelErrors>() {
        return model_errors(m);
    }
    PyRuntimeError::new_err(format!("{e:#}"))
}

/// A quantity: a string with units, or a number in SI units (`unit` names them in messages).
fn quantity(key: &str, v: &Bound<'_, PyAny>, dim: Dim, unit: &str) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(arg_error(key, Some(format!("{v}")), format!("expected a quantity such as \"1 {unit}\"")));
    }
    if let Ok(s) = v.downcast::<PyString>() {
        let s = s.to_str()?;
        return parse_quantity(s, dim).map_err(|e| arg_error(key, Some(format!("{s:?}")), e.to_string()));
    }
    if v.is_instance_of::<PyFloat>() || v.is_instance_of::<PyInt>() {
        let x: f64 = v.extract()?;
        if !x.is_finite() {
            return Err(arg_error(key, Some(format!("{x}")), "expected a finite number".into()));
        }
        return Ok(x);
    }
    Err(arg_error(
        key,
        Some(v.repr().map(|r| r.to_string()).unwrap_or_default()),
        format!("expected a string with units or a number in {unit}"),
    ))
}

/// A quantity as the text bbsim-output's arguments take: strings as written, numbers with
/// their SI unit (Rust's shortest round-trip form: the same number back).
fn quantity_text(key: &str, v: &Bound<'_, PyAny>, dim: Dim, unit: &str) -> PyResult<String> {
    let x = quantity(key, v, dim, unit)?;
    if let Ok(s) = v.downcast::<PyString>() {
        return Ok(s.to_str()?.to_string());
    }
    Ok(format!("{x} {unit}"))
}

/// A Python value as the VALUE of `--set KEY=VALUE`: a string as written there (read as TOML,
/// else as a string), numbers, booleans and lists as TOML.
fn toml_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.downcast::<PyString>() {
        return Ok(s.to_str()?.to_string());
    }
    if let Ok(b) = v.downcast::<PyBool>() {
        return Ok(if b.is_true() { "true" } else { "false" }.into());
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(v.extract::<i64>()?.to_string());
    }
    if v.is_instance_of::<PyFloat>() {
        let x: f64 = v.extract()?;
        if !x.is_finite() {
            return Err(arg_error(key, Some(format!("{x}")), "expected a finite number".into()));
        }
        // `{:?}` keeps the decimal point (1.0, not 1): a TOML float
        return Ok(format!("{x:?}"));
    }
    if let Ok(l) = v.downcast::<PyList>() {
        let items: Vec<String> = l.iter().map(|i| toml_item(key, &i)).collect::<PyResult<_>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    if let Ok(t) = v.downcast::<PyTuple>() {
        let items: Vec<String> = t.iter().map(|i| toml_item(key, &i)).collect::<PyResult<_>>()?;
        return Ok(format!("[{}]", items.join(", ")));
    }
    Err(arg_error(
        key,
        Some(v.repr().map(|r| r.to_string()).unwrap_or_default()),
        "expected a string, a number, a bool or a list".into(),
    ))
}

/// An element of a list: strings quoted (TOML basic strings).
fn toml_item(key: &str, v: &Bound<'_, PyAny>) -> PyResult<String> {
    if let Ok(s) = v.downcast::<PyString>() {
        return Ok(serde_json::to_string(s.to_str()?).unwrap_or_default());
    }
    toml_value(key, v)
}

/// A bbsim model: validated, with the text it came from and the overrides applied to it.
#[pyclass(module = "bbsim._bbsim", frozen)]
struct Model {
    source: Arc<ModelSource>,
    sets: Vec<String>,
    model: bbsim_core::Model,
}

#[pymethods]
impl Model {
    /// Loads a model file (TOML, docs/model-file.md); `set`: overrides as for `with_set`.
    #[staticmethod]
    #[pyo3(signature = (path, set = None))]
    fn load(path: PathBuf, set: Option<&Bound<'_, PyDict>>) -> PyResult<Model> {
        let source = ModelSource::file(&path).map_err(load_error)?;
        Model::new(Arc::new(source), sets_of(set)?)
    }

    /// The built-in thesis rig (examples/thesis_rig.toml).
    #[staticmethod]
    fn thesis_rig() -> PyResult<Model> {
        Model::new(Arc::new(ModelSource::thesis_rig()), Vec::new())
    }

    /// A model from TOML text; `name` is its name when the text does not give one, `dir` the
    /// folder the file names in it are relative to.
    #[staticmethod]
    #[pyo3(signature = (text, name = "model", dir = None))]
    fn from_toml(text: String, name: &str, dir: Option<PathBuf>) -> PyResult<Model> {
        let source = ModelSource { text, name: name.to_string(), label: name.to_string(), dir };
        Model::new(Arc::new(source), Vec::new())
    }

    /// A copy with more overrides, `{key path: value}` as `bbsim run --set KEY=VALUE` takes
    /// them (`{"event.drop_speed": "5547 rpm", "backup_bearings[0].friction": 0.3}`): a string
    /// is the VALUE as written after `=`, numbers, booleans and lists are TOML values. The
    /// overrides are applied to the model text, so they get the file's checks and messages.
    fn with_set(&self, sets: &Bound<'_, PyDict>) -> PyResult<Model> {
        let mut all = self.sets.clone();
        all.extend(sets_of(Some(sets))?);
        Model::new(self.source.clone(), all)
    }

    /// The `bbsim check` summary, as text. Raises ModelError if a drop of it would be refused
    /// (`allow_large` accepts one past the 2 GB / 600 s limits and the setup's 60 s / 2 GB). Warnings (race drag) follow the
    /// summary, each on a line of its own.
    #[pyo3(signature = (allow_large = false))]
    fn check(&self, allow_large: bool) -> PyResult<String> {
        let c =
            bbsim_output::check::check(&self.model, &self.label(), allow_large, &mut |_| {}).map_err(output_error)?;
        let mut text = c.text;
        for w in c.warnings {
            text += &w;
            text.push('\n');
        }
        Ok(text)
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }

    /// The overrides applied, `KEY=VALUE`, in order.
    #[getter]
    fn sets(&self) -> Vec<String> {
        self.sets.clone()
    }

    /// The model text with the overrides applied (what was validated).
    #[getter]
    fn toml(&self) -> PyResult<String> {
        self.source.text_with(&self.sets).map_err(load_error)
    }

    /// Where the model came from (a path, or the built-in rig).
    #[getter]
    fn source(&self) -> String {
        self.source.label.clone()
    }

    /// Simulated time of a drop (`event.end_time`), s.
    #[getter]
    fn end_time_s(&self) -> f64 {
        self.model.event.end_time
    }

    fn __repr__(&self) -> String {
        format!(
            "<bbsim.Model {:?} from {}{}>",
            self.model.name,
            self.source.label,
            if self.sets.is_empty() { String::new() } else { format!(" with {} overrides", self.sets.len()) }
        )
    }
}

impl Model {
    fn new(source: Arc<ModelSource>, sets: Vec<String>) -> PyResult<Model> {
        let model = source.parse(&sets).map_err(load_error)?;
        Ok(Model { source, sets, model })
    }

    /// The label of errors: the source, and the overrides.
    fn label(&self) -> String {
        if self.sets.is_empty() {
            self.source.label.clone()
        } else {
            format!("{} (with --set)", self.source.label)
        }
    }
}

fn sets_of(d: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<String>> {
    let Some(d) = d else { return Ok(Vec::new()) };
    let mut out = Vec::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| PyTypeError::new_err("with_set: the keys are key paths (strings)"))?;
        out.push(format!("{k}={}", toml_value(&k, &v)?));
    }
    Ok(out)
}

/// A drop that ran, its samples in memory (row by row, as the simulation gave them).
#[pyclass(module = "bbsim._bbsim", frozen)]
struct RunResult {
    model: bbsim_core::Model,
    summary: RunSummary,
    /// Why the drop was cut short, if it was.
    error: Option<SimError>,
    wall_s: f64,
    channels: Vec<String>,
    samples: Vec<f64>,
    doc: String,
}

#[pymethods]
impl RunResult {
    /// summary.json's text.
    fn summary_json(&self) -> String {
        self.doc.clone()
    }

    /// Every figure of the run by name (`bb1_vval`, `final_speed_rpm`), as a sweep's columns
    /// name them, with its unit and meaning: a JSON list of `{name, value, unit, label}`.
    fn figures_json(&self) -> String {
        let list: Vec<serde_json::Value> = self
            .summary
            .figures()
            .iter()
            .map(|e| {
                serde_json::json!({
                    "name": e.name(),
                    "value": bbsim_output::figures::value_json(&e.value),
                    "unit": e.figure.unit,
                    "label": e.figure.label,
                })
            })
            .collect();
        serde_json::Value::Array(list).to_string()
    }

    #[getter]
    fn channels(&self) -> Vec<String> {
        self.channels.clone()
    }

    #[getter]
    fn rows(&self) -> usize {
        self.samples.len() / self.channels.len().max(1)
    }

    #[getter]
    fn wall_s(&self) -> f64 {
        self.wall_s
    }

    /// Why the drop was cut short (summary.json's `error`), or None for a drop that ran to its end.
    #[getter]
    fn error(&self) -> Option<String> {
        self.error.as_ref().map(|e| e.to_string())
    }

    /// The samples column by column, little-endian float64 (channels × rows).
    fn columns_bytes<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let (nc, nr) = (self.channels.len(), self.rows());
        PyBytes::new_with(py, nc * nr * 8, |buf| {
            for c in 0..nc {
                for r in 0..nr {
                    let at = (c * nr + r) * 8;
                    buf[at..at + 8].copy_from_slice(&self.samples[r * nc + c].to_le_bytes());
                }
            }
            Ok(())
        })
        .expect("filling a bytes object cannot fail")
    }

    /// The files of `bbsim run --out`: the samples replayed through the same writers.
    fn write(&self, py: Python<'_>, out: PathBuf, csv: bool, plots: bool) -> PyResult<()> {
        py.allow_threads(|| -> anyhow::Result<()> {
            // the simulation's setup (bearings, channels, RDQ masses) again: deterministic, and
            // far cheaper than the drop
            let sim = Simulation::new(&self.model).map_err(|e| anyhow::anyhow!("{e}"))?;
            let mut sink = bbsim_output::drop::DropSink::create(&out, &self.model, &self.channels, csv)?;
            for row in self.samples.chunks(self.channels.len().max(1)) {
                sink.push(row);
            }
            let kept = sink.finish()?;
            // a drop cut short: the same files as `bbsim run` writes for it, summary.json with its
            // error, without raising it again
            bbsim_output::drop::finish_drop(
                &self.model,
                &sim,
                &self.summary,
                self.error.as_ref(),
                self.wall_s,
                kept,
                &out,
                plots,
            )?;
            Ok(())
        })
        .map_err(output_error)
    }
}

/// How often a run on the main thread looks for a Ctrl-C (Python's signal handlers), and a
/// local sweep's waiting thread for a Ctrl-C or a finished run.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Whether this is the interpreter's main thread, the one Python's signal handlers run on (on
/// any other, `check_signals` does nothing and is not worth the GIL).
fn on_main_thread(py: Python<'_>) -> PyResult<bool> {
    let threading = py.import("threading")?;
    Ok(threading.call_method0("main_thread")?.is(&threading.call_method0("current_thread")?))
}

/// Runs the drop of `model` with the GIL released; `progress(t_s, rpm)` (with the GIL) now and
/// then. On the main thread, a Ctrl-C (a KeyboardInterrupt from Python's handler) stops the drop
/// within about `SIGNAL_POLL` and is raised; so is an exception of `progress`. A drop cut short
/// by an error raises SimulationError with the partial result in `.result`.
#[pyfunction]
#[pyo3(signature = (model, progress = None, allow_large = false))]
fn run(py: Python<'_>, model: &Model, progress: Option<PyObject>, allow_large: bool) -> PyResult<RunResult> {
    let m = model.model.clone();
    let label = model.label();
    let watch_signals = on_main_thread(py)?;
    // the first exception of the progress callback or of the signal handlers: it stops the run
    let raised: Mutex<Option<PyErr>> = Mutex::new(None);
    let keep = |e: PyErr| {
        raised.lock().unwrap_or_else(|p| p.into_inner()).get_or_insert(e);
    };
    let stopped = || raised.lock().unwrap_or_else(|p| p.into_inner()).is_some();
    type Ran = (Simulation, Vec<String>, Vec<f64>, f64, RunSummary, Option<SimError>);
    let result = py.allow_threads(|| -> anyhow::Result<Ran> {
        bbsim_output::drop::check_setup(&m, allow_large).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        let mut sim = Simulation::new(&m).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        let channels = sim.channels();
        bbsim_output::drop::check_size(&m, channels.len(), allow_large).map_err(|e| anyhow::anyhow!("{label}: {e}"))?;
        // the whole record at once when it can be had (past the limits, with allow_large, it
        // may not: it then grows as the drop runs)
        let mut samples = Vec::new();
        let _ = samples.try_reserve_exact(
            (bbsim_output::drop::record_size(&m, channels.len()).0 as usize).saturating_mul(channels.len()),
        );
        let t0 = Instant::now();
        let mut last_poll = Instant::now();
        let (summary, error) = sim.run_interruptible(
            |s| samples.extend_from_slice(s),
            |t, rpm| {
                if let Some(cb) = &progress {
                    Python::with_gil(|py| {
                        if let Err(e) = cb.call1(py, (t, rpm)) {
                            keep(e);
                        }
                    })
                }
            },
            || {
                if watch_signals && last_poll.elapsed() >= SIGNAL_POLL {
                    last_poll = Instant::now();
                    if let Err(e) = Python::with_gil(|py| py.check_signals()) {
                        keep(e);
                    }
                }
                stopped()
            },
        );
        let wall = t0.elapsed().as_secs_f64();
        Ok((sim, channels, samples, wall, summary, error))
    });
    if let Some(e) = raised.into_inner().unwrap_or_else(|p| p.into_inner()) {
        return Err(e);
    }
    let (sim, channels, samples, wall, summary, error) =
        result.map_err(|e| SimulationError::new_err(format!("{e:#}")))?;
    let doc = bbsim_output::drop::summary_document(&m, &sim, &summary, error.as_ref(), wall);
    let doc = serde_json::to_string_pretty(&doc).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let message = error.as_ref().map(|e| format!("{label}: {e}"));
    let result = RunResult { model: m, summary, error, wall_s: wall, channels, samples, doc };
    match message {
        None => Ok(result),
        Some(message) => {
            let err = SimulationError::new_err(message);
            err.value(py).setattr("result", Py::new(py, result)?)?;
            Err(err)
        }
    }
}

/// `bbsim modes --json` at `speeds` (strings with units or floats in rad/s).
#[pyfunction]
fn modes_json(
    py: Python<'_>,
    model: &Model,
    speeds: Vec<Bound<'_, PyAny>>,
    num_modes: usize,
    full: bool,
) -> PyResult<String> {
    let speeds: Vec<f64> = speeds
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let w = quantity(&format!("speeds[{i}]"), s, Dim::ANGULAR_SPEED, "rad/s")?;
            if w < 0.0 {
                return Err(arg_error(
                    &format!("speeds[{i}]"),
                    Some(format!("{w}")),
                    "expected a speed that is not negative".into(),
                ));
            }
            Ok(w)
        })
        .collect::<PyResult<_>>()?;
    let m = model.model.clone();
    py.allow_threads(|| -> anyhow::Result<String> {
        let r = bbsim_output::modes::modes(&m, &speeds, num_modes, false, full)?;
        Ok(serde_json::to_string(&bbsim_output::modes::modes_json(&m, &r))?)
    })
    .map_err(output_error)
}

fn floats(key: &str, b: Option<&[u8]>) -> PyResult<Option<Vec<f64>>> {
    let Some(b) = b else { return Ok(None) };
    if b.len() % 8 != 0 {
        return Err(PyValueError::new_err(format!("{key}: not float64 data")));
    }
    Ok(Some(b.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8]))).collect()))
}

/// The full spectrum of an orbit (`bbsim_core::metrics::FullSpectrum`, the one `bbsim run`
/// draws): the columns as little-endian float64; returns (times, frequencies, amplitude as
/// little-endian float64 bytes, row-major segments × bins, the settings as JSON).
#[pyfunction]
#[pyo3(signature = (t, x, y, spin_sign))]
fn full_spectrum<'py>(
    py: Python<'py>,
    t: &[u8],
    x: &[u8],
    y: &[u8],
    spin_sign: f64,
) -> PyResult<(Vec<f64>, Vec<f64>, Bound<'py, PyBytes>, String)> {
    use bbsim_core::metrics::{FullSpectrum, SpectrumSettings};
    let (t, x, y) = (
        floats("t", Some(t))?.unwrap_or_default(),
        floats("x", Some(x))?.unwrap_or_default(),
        floats("y", Some(y))?.unwrap_or_default(),
    );
    let s = FullSpectrum::of(&t, &x, &y, spin_sign, &SpectrumSettings::default())
        .map_err(|e| PyValueError::new_err(format!("full spectrum: {e}")))?;
    let bytes: Vec<u8> = s.amplitude.iter().flatten().flat_map(|v| v.to_le_bytes()).collect();
    let settings = serde_json::json!({
        "window": "Hann", "segment": s.segment, "overlap": s.overlap,
        "resolution_hz": s.resolution, "sample_rate_hz": s.sample_rate, "spin_sign": s.spin_sign,
    });
    Ok((s.times, s.frequencies, PyBytes::new(py, &bytes), settings.to_string()))
}

/// One record's figures, `bbsim analyze --json`'s keys; the columns as little-endian float64.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
#[pyo3(signature = (x, y, clearance, fs, t, spin, speed, speed_array, force, rdq, rdq_scale, vertical, window, window_a, touch_fraction, whirl_contact_share, start))]
fn analyze_json(
    py: Python<'_>,
    x: &[u8],
    y: &[u8],
    clearance: &Bound<'_, PyAny>,
    fs: Option<&Bound<'_, PyAny>>,
    t: Option<&[u8]>,
    spin: &str,
    speed: Option<&Bound<'_, PyAny>>,
    speed_array: Option<&[u8]>,
    force: Option<&[u8]>,
    rdq: &Bound<'_, PyDict>,
    rdq_scale: Option<f64>,
    vertical: bool,
    window: usize,
    window_a: usize,
    touch_fraction: f64,
    whirl_contact_share: f64,
    start: Option<&Bound<'_, PyAny>>,
) -> PyResult<String> {
    use bbsim_output::analyze::{AnalyzeArgs, Samples, Spin};
    let spin = match spin {
        "cw" => Spin::Cw,
        "ccw" => Spin::Ccw,
        other => return Err(arg_error("spin", Some(format!("{other:?}")), "expected \"cw\" or \"ccw\"".into())),
    };
    let opt_q = |key: &str, dim: Dim, unit: &str| -> PyResult<Option<String>> {
        match rdq.get_item(key)? {
            Some(v) if !v.is_none() => Ok(Some(quantity_text(key, &v, dim, unit)?)),
            _ => Ok(None),
        }
    };
    let fs = match fs {
        Some(v) if !v.is_none() => Some(quantity("fs", v, Dim::FREQUENCY, "Hz")?),
        _ => None,
    };
    let args = AnalyzeArgs {
        files: Vec::new(),
        plots: None,
        clearance: quantity_text("clearance", clearance, Dim::LENGTH, "m")?,
        fs,
        t: None,
        x: None,
        y: None,
        bearing: None,
        spin,
        length_unit: None,
        speed: match speed {
            Some(v) if !v.is_none() => Some(quantity_text("speed", v, Dim::ANGULAR_SPEED, "rad/s")?),
            _ => None,
        },
        speed_col: None,
        force_col: None,
        stiffness: opt_q("stiffness", Dim::STIFFNESS, "N/m")?,
        damping: opt_q("damping", Dim::DAMPING, "N*s/m")?,
        max_force: opt_q("max_force", Dim::FORCE, "N")?,
        rated_speed: opt_q("rated_speed", Dim::ANGULAR_SPEED, "rad/s")?,
        rdq_scale,
        touch_fraction,
        whirl_contact_share,
        mass: opt_q("mass", Dim::MASS, "kg")?,
        vertical,
        window,
        window_a,
        from: match start {
            Some(v) if !v.is_none() => Some(quantity_text("start", v, Dim::TIME, "s")?),
            _ => None,
        },
    };
    let samples = Samples::from_arrays(
        floats("x", Some(x))?.unwrap_or_default(),
        floats("y", Some(y))?.unwrap_or_default(),
        floats("t", t)?,
        floats("speed", speed_array)?,
        floats("force", force)?,
        fs,
    )
    .map_err(|e| PyValueError::new_err(format!("{e:#}")))?;
    py.allow_threads(|| -> anyhow::Result<String> {
        let clearance = bbsim_output::analyze::clearance(&args)?;
        let r = bbsim_output::analyze::analyze_samples(&args, clearance, &samples)?;
        let mut doc = bbsim_output::analyze::record_json(&r, clearance);
        doc["path"] = serde_json::Value::Null;
        Ok(serde_json::to_string(&doc)?)
    })
    .map_err(|e| PyValueError::new_err(format!("{e:#}")))
}

/// A sweep opened in its folder (bbsim_output::sweep::open).
#[pyclass(module = "bbsim._bbsim", frozen)]
struct Sweep {
    sweep: bbsim_output::sweep::Sweep,
    journal: bbsim_output::sweep::Journal,
}

#[pymethods]
impl Sweep {
    /// Opens the sweep of `file` in `out` (`resume`: continue the journal there; `shard`: (i, n)).
    #[staticmethod]
    #[pyo3(signature = (file, out, resume = false, shard = None))]
    fn open(file: PathBuf, out: PathBuf, resume: bool, shard: Option<(usize, usize)>) -> PyResult<Sweep> {
        if let Some((i, n)) = shard {
            bbsim_output::sweep::parse_shard(&format!("{i}/{n}"))
                .map_err(|e| arg_error("shard", Some(format!("({i}, {n})")), e))?;
        }
        let sweep = bbsim_output::sweep::open(&file, &out, resume, shard).map_err(output_error)?;
        let journal = sweep.journal().map_err(output_error)?;
        Ok(Sweep { sweep, journal })
    }

    /// The sweep's name.
    #[getter]
    fn name(&self) -> String {
        self.sweep.spec.name.clone()
    }

    /// The identity of the sweep file and its base model (sweep.json's fingerprint).
    #[getter]
    fn fingerprint(&self) -> String {
        self.sweep.fingerprint().to_string()
    }

    /// The runs still to run, each a task (JSON text) for `run_task`, in run order.
    fn pending_tasks(&self) -> PyResult<Vec<String>> {
        self.sweep
            .pending()
            .iter()
            .map(|r| serde_json::to_string(&self.sweep.task(r)).map_err(|e| PyRuntimeError::new_err(e.to_string())))
            .collect()
    }

    /// Runs the pending runs here on `jobs` threads (default all cores), the GIL released;
    /// `tick()` after each (on this thread). A Ctrl-C on the main thread (or an exception of
    /// `tick`) stops the runs in progress within about `SIGNAL_POLL`, journals none of them and
    /// is raised: the journal holds the runs that finished, for `resume`.
    #[pyo3(signature = (jobs = None, tick = None))]
    fn run_local(&self, py: Python<'_>, jobs: Option<usize>, tick: Option<PyObject>) -> PyResult<()> {
        let watch_signals = on_main_thread(py)?;
        let stop = AtomicBool::new(false);
        let mut raised: Option<PyErr> = None;
        let r = py.allow_threads(|| {
            let pending = self.sweep.pending();
            let (done_tx, done_rx) = std::sync::mpsc::channel::<()>();
            std::thread::scope(|scope| {
                let (pending, stop) = (&pending, &stop);
                let runner = scope.spawn(move || {
                    self.sweep.run_local_until(
                        pending,
                        jobs,
                        |_| {
                            let _ = done_tx.send(());
                        },
                        stop,
                    )
                });
                // this thread waits: a finished run is a tick, and every `SIGNAL_POLL` it looks
                // for a Ctrl-C; the runner's end closes the channel
                let mut last_poll = Instant::now();
                loop {
                    let event = done_rx.recv_timeout(SIGNAL_POLL);
                    if event == Err(std::sync::mpsc::RecvTimeoutError::Disconnected) {
                        break;
                    }
                    let call_tick = event.is_ok() && raised.is_none();
                    let poll = watch_signals && last_poll.elapsed() >= SIGNAL_POLL;
                    if !(poll || call_tick && tick.is_some()) {
                        continue;
                    }
                    if poll {
                        last_poll = Instant::now();
                    }
                    let failed = Python::with_gil(|py| -> PyResult<()> {
                        if let (true, Some(cb)) = (call_tick, &tick) {
                            cb.call0(py)?;
                        }
                        if poll {
                            py.check_signals()?;
                        }
                        Ok(())
                    });
                    if let Err(e) = failed {
                        raised.get_or_insert(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
                runner.join().unwrap_or_else(|_| Err(anyhow::anyhow!("a sweep run panicked")))
            })
        });
        if let Some(e) = raised {
            return Err(e);
        }
        r.map_err(output_error)
    }

    /// Appends a run's journal line (from `run_task`), synced to disk.
    fn append(&self, py: Python<'_>, line: &str) -> PyResult<()> {
        let v: serde_json::Value =
            serde_json::from_str(line).map_err(|e| PyValueError::new_err(format!("a journal line: {e}")))?;
        py.allow_threads(|| self.journal.append(&v)).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
    }

    /// results.csv, results.parquet and the plots; (rows, failed, plot files or the reason for none).
    fn finish(&self, py: Python<'_>) -> PyResult<(usize, usize, PyObject)> {
        let f = py.allow_threads(|| self.sweep.finish()).map_err(output_error)?;
        let plots = match f.plots {
            Ok(files) => {
                files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().into_pyobject(py)?.into_any().unbind()
            }
            Err(e) => format!("{e:#}").into_pyobject(py)?.into_any().unbind(),
        };
        Ok((f.rows, f.failed, plots))
    }
}

/// Runs one task of a sweep (from `Sweep.pending_tasks`) with the GIL released: its journal
/// line. Never raises for a run that fails: the line's status says why.
#[pyfunction]
fn run_task(py: Python<'_>, task: &str) -> PyResult<String> {
    let task: bbsim_output::sweep::Task =
        serde_json::from_str(task).map_err(|e| PyValueError::new_err(format!("a sweep task: {e}")))?;
    let line = py.allow_threads(|| bbsim_output::sweep::run_task(&task));
    Ok(line.to_string())
}

#[pymodule]
fn _bbsim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add_class::<Model>()?;
    m.add_class::<RunResult>()?;
    m.add_class::<Sweep>()?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(modes_json, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_json, m)?)?;
    m.add_function(wrap_pyfunction!(full_spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(run_task, m)?)?;
    Ok(())
}
