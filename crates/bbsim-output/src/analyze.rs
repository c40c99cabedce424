//! `bbsim analyze`'s figures: the position-only severity figures (Vval, Vvala, Dval, whirl; RDQ
//! with the bearing's data) of measured drop records, or of bbsim's own time series; with several
//! records, the trend across them (thesis §5.2.3.1: bearings degrading over repeated drops show
//! as rising figures).

use std::path::{Path, PathBuf};

use anyhow::{bail, Result};
use bbsim_core::metrics::{BearingSeverity, RdqParams, Severity, SeverityParams};
use bbsim_core::units::{parse_quantity, Dim};
use serde_json::json;

use crate::drop::severity_fields;
use crate::record::{column_unit, unit_factor, Record};
use bbsim_core::figures::Figure;
use bbsim_core::thermal::bearing_thermal::{MAX_JOURNAL_TEMP, MAX_RACE_TEMP};
use bbsim_core::units::ZERO_CELSIUS;

/// Spin direction of the rotor in the record's frame (x right, y up, looking along −z).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spin {
    /// Clockwise (the thesis rig).
    Cw,
    /// Counter-clockwise (positive about +z).
    Ccw,
}

/// What `bbsim analyze` was asked.
#[derive(Debug, Clone)]
pub struct AnalyzeArgs {
    pub files: Vec<PathBuf>,
    pub clearance: String,
    pub fs: Option<f64>,
    pub t: Option<String>,
    pub x: Option<String>,
    pub y: Option<String>,
    pub bearing: Option<String>,
    pub spin: Spin,
    pub length_unit: Option<String>,
    pub speed: Option<String>,
    pub speed_col: Option<String>,
    pub force_col: Option<String>,
    pub stiffness: Option<String>,
    pub damping: Option<String>,
    pub max_force: Option<String>,
    pub rated_speed: Option<String>,
    pub rdq_scale: Option<f64>,
    pub touch_fraction: f64,
    pub whirl_contact_share: f64,
    pub mass: Option<String>,
    pub vertical: bool,
    pub window: usize,
    pub window_a: usize,
    pub from: Option<String>,
    /// Write each record's orbit coloured by time (`orbit_<record>.png/.svg`) and full-spectrum
    /// cascade (`full_spectrum_<record>.png/.svg`) into this folder.
    pub plots: Option<PathBuf>,
}

/// The figures of one record.
pub struct Analysis {
    pub path: PathBuf,
    pub rows: usize,
    pub fs: f64,
    pub duration: f64,
    pub severity: Severity,
    /// What RDQ lacked, if it was left out.
    pub rdq_missing: Vec<&'static str>,
    /// The highest journal and inner-race temperatures over the analysed rows, K, where the
    /// record has them ([`Samples::temperatures`]), under the figures a simulated drop's
    /// network writes ([`MAX_JOURNAL_TEMP`], [`MAX_RACE_TEMP`]).
    pub temperatures: Vec<(&'static Figure, f64)>,
    /// What looks wrong in the record (a sample far outside the clearance: a glitch or a unit
    /// slip).
    pub warnings: Vec<String>,
}

/// A sample this many clearances from the centre is no rotor's in its bearing.
pub const GLITCH_RADII: f64 = 10.0;

/// A quantity from the command line or a study file, with the flag or key it came from in the error.
pub fn quantity(text: &str, dim: Dim, what: &str) -> Result<f64> {
    parse_quantity(text, dim).map_err(|e| anyhow::anyhow!("{what}: `{text}`: {e}"))
}

/// The radial clearance `--clearance` gives, checked positive.
pub fn clearance(a: &AnalyzeArgs) -> Result<f64> {
    if a.clearance.trim().parse::<f64>().is_ok() {
        bail!(
            "--clearance {}: give its unit, e.g. --clearance \"{} um\" (a bare number would be metres)",
            a.clearance,
            a.clearance.trim()
        );
    }
    let clearance = quantity(&a.clearance, Dim::LENGTH, "--clearance")?;
    if clearance <= 0.0 {
        bail!("--clearance: expected a positive length, got `{}`", a.clearance);
    }
    Ok(clearance)
}

/// The figures of every record of `a`.
pub fn analyze(a: &AnalyzeArgs, clearance: f64) -> Result<Vec<Analysis>> {
    if a.files.is_empty() {
        bail!("no record given: bbsim analyze DATA.csv|DATA.parquet ... --clearance VALUE");
    }
    a.files.iter().map(|f| analyze_one(a, f, clearance)).collect()
}

/// One record of `bbsim analyze --json`.
pub fn record_json(r: &Analysis, clearance: f64) -> serde_json::Value {
    let mut o = json!({
        "path": r.path.display().to_string(),
        "rows": r.rows,
        "fs_hz": r.fs,
        "duration_s": r.duration,
        "clearance_m": clearance,
        "rdq_missing": r.rdq_missing,
        "warnings": r.warnings,
    });
    if let Some(m) = o.as_object_mut() {
        m.extend(severity_fields(&r.severity));
        for (f, t) in &r.temperatures {
            m.insert(f.key.into(), json!(t - ZERO_CELSIUS));
        }
    }
    o
}

/// `bbsim analyze --json`: the figures of each record, and their trend.
pub fn analysis_json(results: &[Analysis], clearance: f64) -> serde_json::Value {
    let files: Vec<serde_json::Value> = results.iter().map(|r| record_json(r, clearance)).collect();
    json!({ "files": files, "trend": trends_json(results) })
}

/// A record's columns in SI units: times, the rotor centre, and the rotor speed and contact
/// force when there are any; with the names messages give them.
pub struct Samples {
    pub t: Vec<f64>,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub speed: Option<Vec<f64>>,
    pub force: Option<Vec<f64>>,
    /// Temperature columns, K: the journal's and the inner race's, each under the figure of
    /// its peak, where the record has them (`bb1_journal_temp_c` with `--bearing bb1`, else
    /// `journal_temp` and `race_temp` in any temperature unit: `_c`, `_k`, `_f`, `[°C]`, …).
    pub temperatures: Vec<(&'static Figure, Vec<f64>)>,
    /// The record (a file, or "the arrays").
    pub source: String,
    /// The time column's name.
    pub t_name: String,
    /// Row labels: "row 3 (line 4)" of a CSV file, "row 3" of Parquet, "t[2]" of arrays.
    rows: Rows,
    /// The file, if the samples came from one.
    pub path: Option<PathBuf>,
}

enum Rows {
    /// Of a file: CSV (true) or Parquet.
    File {
        csv: bool,
    },
    Array,
}

impl Samples {
    /// Samples from arrays (Python's `bbsim.analyze`): `t`, or `fs` for evenly spaced rows; the
    /// lengths must agree and every value be finite.
    pub fn from_arrays(
        x: Vec<f64>,
        y: Vec<f64>,
        t: Option<Vec<f64>>,
        speed: Option<Vec<f64>>,
        force: Option<Vec<f64>>,
        fs: Option<f64>,
    ) -> Result<Samples> {
        let n = x.len();
        let t = match (t, fs) {
            (Some(t), _) => t,
            (None, Some(fs)) if fs > 0.0 && fs.is_finite() => (0..n).map(|i| i as f64 / fs).collect(),
            (None, Some(fs)) => bail!("fs = {fs}: expected a positive sampling rate"),
            (None, None) => bail!("t or fs: give the times of the samples, or their sampling rate"),
        };
        let columns =
            [("x", Some(&x)), ("y", Some(&y)), ("t", Some(&t)), ("speed", speed.as_ref()), ("force", force.as_ref())];
        for (name, c) in columns {
            let Some(c) = c else { continue };
            if c.len() != n {
                bail!("{name}: {} values, but x has {n}: the arrays must have one value per sample", c.len());
            }
            if let Some(i) = c.iter().position(|v| !v.is_finite()) {
                bail!("{name}[{i}] = {}: expected a finite number", c[i]);
            }
        }
        Ok(Samples {
            t,
            x,
            y,
            speed,
            force,
            temperatures: Vec::new(),
            source: "the arrays".into(),
            t_name: "t".into(),
            rows: Rows::Array,
            path: None,
        })
    }

    fn row_label(&self, r: usize) -> String {
        match self.rows {
            Rows::File { csv } => crate::record::row_label(csv, r),
            Rows::Array => format!("{}[{r}]", self.t_name),
        }
    }
}

/// The settings of `a` that no record can make sensible: a sampling rate that is not
/// positive, a window of fewer than two samples.
fn check_settings(a: &AnalyzeArgs) -> Result<()> {
    if let Some(fs) = a.fs {
        if !(fs > 0.0 && fs.is_finite()) {
            bail!("--fs {fs}: expected a positive sampling rate in Hz, e.g. --fs 10000");
        }
    }
    for (w, flag) in [(a.window, "--window"), (a.window_a, "--window-a")] {
        if w < 2 {
            bail!("{flag} {w}: expected a window of at least 2 samples");
        }
    }
    Ok(())
}

/// The columns of the record at `path` that `a` names (or the defaults).
fn read_samples(a: &AnalyzeArgs, path: &Path) -> Result<Samples> {
    check_settings(a)?;
    let rec = Record::read(path)?;
    let n = rec.rows();
    let (x_name, y_name) = match &a.bearing {
        Some(b) => (format!("{b}_x_m"), format!("{b}_y_m")),
        None => (rec.resolve("x_m", "x", Dim::LENGTH), rec.resolve("y_m", "y", Dim::LENGTH)),
    };
    let x_name = a.x.clone().unwrap_or(x_name);
    let y_name = a.y.clone().unwrap_or(y_name);
    let length_factor = |name: &str| -> Result<f64> {
        crate::record::column_factor(name, Dim::LENGTH, a.length_unit.as_deref().map(|u| ("--length-unit", u)))
    };
    let x = rec.finite_column(&x_name, length_factor(&x_name)?)?;
    let y = rec.finite_column(&y_name, length_factor(&y_name)?)?;
    if n == 0 {
        bail!("{}: no data rows", path.display());
    }
    // time: the column, checked increasing and evenly spaced; or --fs alone
    let t_name = a.t.clone().unwrap_or_else(|| rec.resolve("t_s", "t", Dim::TIME));
    let t: Vec<f64> = if a.t.is_some() || rec.names.contains(&t_name) || a.fs.is_none() {
        let f = unit_factor(&t_name, Dim::TIME).unwrap_or(1.0);
        rec.finite_column(&t_name, f)?
    } else {
        let fs = a.fs.unwrap_or(1.0);
        (0..n).map(|i| i as f64 / fs).collect()
    };
    // rotor speed for RDQ: a column (bbsim's own rotor_speed_rpm by default) unless a value is given
    let speed: Option<Vec<f64>> = match (&a.speed, &a.speed_col) {
        (Some(_), _) => None,
        (None, Some(c)) => Some(rec.finite_column(c, unit_factor(c, Dim::ANGULAR_SPEED).unwrap_or(1.0))?),
        (None, None) if rec.names.iter().any(|c| c == "rotor_speed_rpm") => {
            Some(rec.finite_column("rotor_speed_rpm", bbsim_core::units::RPM)?)
        }
        _ => None,
    };
    let force_name = a.force_col.clone().or_else(|| {
        let c = a.bearing.as_ref().map(|b| format!("{b}_normal_force_n"))?;
        rec.names.contains(&c).then_some(c)
    });
    let force = match &force_name {
        Some(c) => Some(rec.finite_column(c, 1.0)?),
        None => None,
    };
    // temperatures: bbsim's own names, or a stem with any temperature unit (affine: °C, °F)
    let mut temperatures = Vec::new();
    for (figure, stem) in [(&MAX_JOURNAL_TEMP, "journal_temp"), (&MAX_RACE_TEMP, "race_temp")] {
        let base = a.bearing.as_ref().map_or(stem.to_string(), |b| format!("{b}_{stem}"));
        let name = rec.resolve(&format!("{base}_c"), &base, Dim::TEMPERATURE);
        if !rec.names.contains(&name) {
            continue;
        }
        let Some(unit) = column_unit(&name, Dim::TEMPERATURE) else {
            bail!(
                "{}: column `{name}` states no temperature unit: name it `{base}_c`, `{base}_k` or `{base} [°F]`",
                path.display()
            );
        };
        let column = rec.finite_column(&name, 1.0)?;
        temperatures.push((figure, column.into_iter().map(|v| unit.si(v)).collect()));
    }
    Ok(Samples {
        t,
        x,
        y,
        speed,
        force,
        temperatures,
        source: path.display().to_string(),
        t_name,
        rows: Rows::File { csv: rec.csv },
        path: Some(path.to_path_buf()),
    })
}

fn analyze_one(a: &AnalyzeArgs, path: &Path, clearance: f64) -> Result<Analysis> {
    let s = read_samples(a, path)?;
    let mut r = analyze_samples(a, clearance, &s)?;
    if let Some(dir) = &a.plots {
        crate::files::create_dir_all(dir)?;
        let stem = path.file_stem().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| "record".into());
        let name = match &a.bearing {
            Some(b) => format!("{stem}_{b}"),
            None => stem,
        };
        let rpm: Option<Vec<f64>> = s.speed.as_ref().map(|w| w.iter().map(|v| v / bbsim_core::units::RPM).collect());
        let spin = if a.spin == Spin::Cw { -1.0 } else { 1.0 };
        let title = format!("Full spectrum of {}", path.file_name().map_or_else(|| name.clone(), |f| f.to_string_lossy().into_owned()));
        // a record that is not evenly sampled still gets its figures, with a note
        if let Err(e) = crate::drop::write_full_spectrum(&title, &s.t, &s.x, &s.y, rpm.as_deref(), spin, dir, &name) {
            r.warnings.push(format!("no full spectrum: {e:#}"));
        }
        // the orbit coloured by time, grey before --from (the figures' start), with the
        // clearance circle
        let file = path.file_name().map_or_else(|| name.clone(), |f| f.to_string_lossy().into_owned());
        let mut p = crate::plot::LinePlot::new(format!("Orbit of {file} (rotor centre, µm)"), "x (µm)", "y (µm)");
        let from = a.from.as_deref().map(|f| quantity(f, Dim::TIME, "--from")).transpose()?;
        p.series = crate::drop::orbit_in_time(&s.t, &s.x, &s.y, from);
        p.circles.push(((0.0, 0.0), clearance * 1e6));
        p.equal_axes = true;
        let reach = s.x.iter().zip(&s.y).map(|(a, b)| a.abs().max(b.abs())).fold(0.0f64, f64::max) * 1e6;
        let c = (clearance * 1e6 * 1.15).max(reach * 1.05).min(clearance * 1e6 * GLITCH_RADII);
        (p.x_range, p.y_range) = (Some((-c, c)), Some((-c, c)));
        crate::plot::write_line_plot(&p, &dir.join(format!("orbit_{name}.png")), &dir.join(format!("orbit_{name}.svg")))?;
    }
    Ok(r)
}

/// The figures of one record's samples, with the settings of `a` (its column names aside).
pub fn analyze_samples(a: &AnalyzeArgs, clearance: f64, s: &Samples) -> Result<Analysis> {
    let (t, x, y, t_name) = (&s.t, &s.x, &s.y, &s.t_name);
    let n = t.len();
    check_settings(a)?;
    if n == 0 {
        bail!("{}: no data rows", s.source);
    }
    if n < 2 {
        bail!("{}: {n} data row: the figures need at least two samples (a path, a speed)", s.source);
    }
    for i in 1..n {
        if t[i] <= t[i - 1] {
            bail!(
                "{}: column `{t_name}`, {}: time {} s is not after the previous {} s (time must increase)",
                s.source,
                s.row_label(i),
                t[i],
                t[i - 1]
            );
        }
    }
    let fs = match a.fs {
        Some(fs) if fs > 0.0 && fs.is_finite() => fs,
        Some(fs) => bail!("--fs: expected a positive sampling rate, got {fs}"),
        None if n >= 2 => {
            let mean_dt = (t[n - 1] - t[0]) / (n - 1) as f64;
            if let Some(i) = (1..n).find(|&i| ((t[i] - t[i - 1]) - mean_dt).abs() > 0.05 * mean_dt) {
                bail!(
                    "{}: column `{t_name}`, {}: step {:.3e} s against the mean {:.3e} s: the samples are not evenly spaced (resample, or give --fs to take the rows as evenly spaced)",
                    s.source,
                    s.row_label(i),
                    t[i] - t[i - 1],
                    mean_dt
                );
            }
            1.0 / mean_dt
        }
        None => 10_000.0,
    };
    // rotor speed for RDQ: a value or a column
    let speed: Option<Vec<f64>> = match &a.speed {
        Some(v) => Some(vec![quantity(v, Dim::ANGULAR_SPEED, "--speed")?; n]),
        None => s.speed.clone(),
    };
    let force = s.force.as_ref();
    let spin_sign = if a.spin == Spin::Cw { -1.0 } else { 1.0 };
    let mut p = SeverityParams::new(clearance, spin_sign);
    p.fs = fs;
    p.whirl.fs = fs;
    p.vval_window = a.window.max(1);
    p.vvala_window = a.window_a.max(1);
    p.whirl.window = a.window.max(1);
    for (v, flag) in [(a.touch_fraction, "--touch-fraction"), (a.whirl_contact_share, "--whirl-contact-share")] {
        if !(v > 0.0 && v <= 1.0) {
            bail!("{flag} {v}: expected a fraction, more than 0 and at most 1");
        }
    }
    p.whirl.contact_fraction = a.touch_fraction;
    p.whirl.whirl_contact_share = a.whirl_contact_share;
    let mut missing = Vec::new();
    let mut get = |v: &Option<String>, dim: Dim, flag: &'static str| -> Result<Option<f64>> {
        match v {
            Some(s) => Ok(Some(quantity(s, dim, flag)?)),
            None => {
                missing.push(flag);
                Ok(None)
            }
        }
    };
    let k = get(&a.stiffness, Dim::STIFFNESS, "--stiffness")?;
    let c = get(&a.damping, Dim::DAMPING, "--damping")?;
    let fmax = get(&a.max_force, Dim::FORCE, "--max-force")?;
    let rated = get(&a.rated_speed, Dim::ANGULAR_SPEED, "--rated-speed")?;
    let m = get(&a.mass, Dim::MASS, "--mass")?;
    // RDQ divides by F_max, Ω_rated and the mass, and a contact stiffness or damping below 0
    // is no bearing's: refuse rather than print a NaN or a confident number
    for (v, text, flag, zero_ok) in [
        (k, &a.stiffness, "--stiffness", false),
        (c, &a.damping, "--damping", true),
        (fmax, &a.max_force, "--max-force", false),
        (rated, &a.rated_speed, "--rated-speed", false),
        (m, &a.mass, "--mass", false),
    ] {
        if let (Some(v), Some(text)) = (v, text) {
            if !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0))) {
                bail!(
                    "{flag} {text}: expected a {} value",
                    if zero_ok { "finite, not negative," } else { "positive, finite" }
                );
            }
        }
    }
    if let Some(k) = a.rdq_scale {
        if !(k.is_finite() && k > 0.0) {
            bail!("--rdq-scale {k}: expected a positive number (1 is (5.9) in SI units)");
        }
    }
    if speed.is_none() {
        missing.push("--speed");
    }
    if let (Some(stiffness), Some(damping), Some(max_force), Some(rated_speed), Some(rotor_mass), true) =
        (k, c, fmax, rated, m, speed.is_some())
    {
        p.rdq = Some(RdqParams {
            clearance,
            stiffness,
            damping,
            rotor_mass,
            rated_speed,
            max_force,
            spin_sign,
            vertical: a.vertical,
            fs,
            scale: a.rdq_scale.unwrap_or(RdqParams::TABLE5_SCALE),
            centripetal_in_contact_only: true,
        });
    }
    let start = match &a.from {
        Some(v) => {
            let t0 = quantity(v, Dim::TIME, "--from")?;
            match t.iter().position(|&ti| ti >= t0 - 1e-12) {
                Some(i) => i,
                None => bail!("{}: --from {v}: the record ends at {} s", s.source, t[n - 1]),
            }
        }
        None => 0,
    };
    let mut warnings = Vec::new();
    let far = (start..n).map(|i| (i, x[i].hypot(y[i]))).max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((i, r)) = far.filter(|(_, r)| *r > GLITCH_RADII * clearance) {
        warnings.push(format!(
            "{}: the rotor centre is {} clearances out at {} ({} m): a glitch or a unit slip? The \
             figures take it as it is",
            s.source,
            bbsim_core::units::short(r / clearance),
            s.row_label(i),
            bbsim_core::units::short(r)
        ));
    }
    let mut acc = BearingSeverity::new(&p);
    for i in start..n {
        let w = speed.as_ref().map_or(0.0, |s| s[i]);
        acc.push(t[i], x[i], y[i], w, force.map(|f| f[i]));
    }
    Ok(Analysis {
        path: s.path.clone().unwrap_or_default(),
        rows: n - start,
        fs,
        duration: t[n - 1] - t[start],
        severity: acc.result(),
        rdq_missing: if p.rdq.is_some() { vec![] } else { missing },
        warnings,
        temperatures: s
            .temperatures
            .iter()
            .map(|(f, c)| (*f, c[start..].iter().copied().fold(f64::NEG_INFINITY, f64::max)))
            .collect(),
    })
}

pub use bbsim_core::metrics::trend;

fn trends_json(rs: &[Analysis]) -> serde_json::Value {
    let mut m = serde_json::Map::new();
    let vval: Vec<f64> = rs.iter().map(|r| r.severity.vval.vval).collect();
    if let Some((slope, rise, up)) = trend(&vval) {
        m.insert("vval".into(), json!({ "slope_per_record": slope, "rise_fraction": rise, "upward": up }));
    }
    let rdq: Option<Vec<f64>> = rs.iter().map(|r| r.severity.rdq.map(|q| q.rdq)).collect();
    if let Some((slope, rise, up)) = rdq.as_deref().and_then(trend) {
        m.insert("rdq".into(), json!({ "slope_per_record": slope, "rise_fraction": rise, "upward": up }));
    }
    serde_json::Value::Object(m)
}
