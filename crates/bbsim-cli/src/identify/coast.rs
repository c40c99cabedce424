//! `bbsim identify friction | windage | bearing-friction`: the spin-down identifications of
//! thesis §4.3, §4.5 and §4.6 from a speed record (docs/identify/coast.md).

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use bbsim_core::identify::coast::{speed_from_keyphasor, speed_from_samples};
use bbsim_core::identify::{fit_coast_down, friction_factor, steady_deceleration, CoastFit, CoastTerms, SpeedRecord};
use bbsim_core::model::drag::RotorDrag;
use bbsim_core::units::{Dim, RPM};
use serde_json::json;

use super::{column_si, finish, fit_plots, quantity_arg, Common, Identified, ModelKey, Row};
use bbsim_output::record::Record;

/// The speed record: which columns, and the window.
#[derive(clap::Args, Debug, Clone)]
pub struct SpeedArgs {
    /// The record (CSV or Parquet, units in the column names).
    pub record: PathBuf,
    /// The time column (default `t_s`, or `t` with any time unit).
    #[arg(long)]
    pub time_col: Option<String>,
    /// The speed column (default `rotor_speed_rpm`, or `rotor_speed` with any speed unit); a
    /// signal held between pickup pulses is reduced to one reading per pulse.
    #[arg(long)]
    pub speed_col: Option<String>,
    /// Read the speed from this once-per-revolution pulse column instead (2π/period).
    #[arg(long, value_name = "COL")]
    pub keyphasor: Option<String>,
    /// Marks per revolution of the pickup (keyphasor or held speed signal).
    #[arg(long, default_value_t = 1)]
    pub pulses_per_rev: usize,
    /// Start of the fitting window (e.g. "0.2 s"); default automatic.
    #[arg(long)]
    pub from: Option<String>,
    /// End of the fitting window; default automatic.
    #[arg(long)]
    pub to: Option<String>,
}

/// `bbsim identify friction`: μ from a slow drop into locked races (§4.3, 4.1–4.2).
#[derive(clap::Args, Debug, Clone)]
pub struct FrictionArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia of the rotor, e.g. "5.74e-3 kg*m^2".
    #[arg(long)]
    pub inertia: String,
    /// Mass of the rotor (all of it, when it rests in several bearings), e.g. "7.08 kg".
    #[arg(long)]
    pub mass: Option<String>,
    /// Radius of the journal at the bearings, e.g. "12.22 mm".
    #[arg(long)]
    pub journal_radius: String,
    /// The weight the bearings carry instead of mass·g (a machine that is not horizontal).
    #[arg(long)]
    pub normal_force: Option<String>,
    /// Gravity for mass·g.
    #[arg(long, default_value = "9.81 m/s^2")]
    pub gravity: String,
    /// Windage to remove: `none`, `thesis`, `thesis-printed`, a `{ quadratic = … }` table, or
    /// the output of `identify windage` (its JSON, or identified.toml), or a model file.
    #[arg(long)]
    pub windage: Option<String>,
    /// The bearing(s) whose friction is set (repeat); default all of --apply MODEL's, or 0 and 1.
    #[arg(long = "bearing-index")]
    pub bearing_index: Vec<usize>,
    #[command(flatten)]
    pub common: Common,
}

/// `bbsim identify windage`: the levitated coast-down (§4.5, 4.5–4.6).
#[derive(clap::Args, Debug, Clone)]
pub struct WindageArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia Ip of the rotor.
    #[arg(long)]
    pub inertia: String,
    /// The law: `linear-quadratic` α = −(b·ω + c·ω²), or `quadratic` with a constant term
    /// α = −(a + b·ω + c·ω²)·S(ω/ω_t) (the thesis refit's form).
    #[arg(long, default_value = "linear-quadratic")]
    pub form: String,
    /// ω_t of the constant term's regularised sign.
    #[arg(long)]
    pub transition_speed: Option<String>,
    /// Draw the fit up to this speed (a warning: beyond the measured range).
    #[arg(long)]
    pub extrapolate_to: Option<String>,
    #[command(flatten)]
    pub common: Common,
}

/// `bbsim identify bearing-friction`: the sleeved coast-down (§4.6, 4.7–4.8).
#[derive(clap::Args, Debug, Clone)]
pub struct BearingArgs {
    #[command(flatten)]
    pub speed: SpeedArgs,
    /// Polar inertia of what spins: the rotor plus its races' inertia seen at the rotor
    /// (N·J·(R_journal/R_race)²).
    #[arg(long)]
    pub inertia: String,
    /// The windage, as for `identify friction --windage` (required: `none` to skip).
    #[arg(long)]
    pub windage: String,
    /// Polar inertia of the rotor alone, which the windage law (a deceleration, measured
    /// levitated) acts on: its torque is rotor inertia·α_w; default --inertia.
    #[arg(long)]
    pub rotor_inertia: Option<String>,
    /// Degree of the bearings' torque in ω: 1 (breakaway + viscous) or 2.
    #[arg(long, default_value_t = 1)]
    pub degree: usize,
    /// Convert to a per-race law for N races sharing the torque (needs --load).
    #[arg(long, value_name = "N")]
    pub per_race: Option<usize>,
    /// The load (per race) the coast-down was measured at, stated with the law.
    #[arg(long)]
    pub load: Option<String>,
    /// Journal and race radii for the race speed (ω_race = Ω·R_journal/R_race); default equal.
    #[arg(long)]
    pub journal_radius: Option<String>,
    #[arg(long)]
    pub race_radius: Option<String>,
    /// The bearings whose race_drag is set (repeat); default 0 … N−1.
    #[arg(long = "bearing-index")]
    pub bearing_index: Vec<usize>,
    #[command(flatten)]
    pub common: Common,
}

/// The speed readings of the record and a description for the comments.
fn read_speed(a: &SpeedArgs) -> Result<(SpeedRecord, String)> {
    let rec = Record::read(&a.record)?;
    let tcol = a.time_col.clone().unwrap_or_else(|| rec.resolve("t_s", "t", Dim::TIME));
    let t = column_si(&rec, &tcol, Dim::TIME)?;
    let file = a.record.display().to_string();
    let (sr, what) = match &a.keyphasor {
        Some(k) => {
            let p = rec.finite_column(k, 1.0)?;
            let s =
                speed_from_keyphasor(&t, &p, a.pulses_per_rev).map_err(|e| anyhow::anyhow!("{file}: `{k}`: {e}"))?;
            (s, format!("{file} (keyphasor `{k}`, {} per rev)", a.pulses_per_rev))
        }
        None => {
            let c = a
                .speed_col
                .clone()
                .unwrap_or_else(|| rec.resolve("rotor_speed_rpm", "rotor_speed", Dim::ANGULAR_SPEED));
            let w = column_si(&rec, &c, Dim::ANGULAR_SPEED)?;
            let s = speed_from_samples(&t, &w, a.pulses_per_rev).map_err(|e| anyhow::anyhow!("{file}: `{c}`: {e}"))?;
            (s, format!("{file} (`{c}`)"))
        }
    };
    Ok((sr, what))
}

fn window(a: &SpeedArgs) -> Result<Option<(f64, f64)>> {
    let from = a.from.as_deref().map(|s| quantity_arg("--from", s, Dim::TIME)).transpose()?;
    let to = a.to.as_deref().map(|s| quantity_arg("--to", s, Dim::TIME)).transpose()?;
    Ok(match (from, to) {
        (None, None) => None,
        (f, t) => Some((f.unwrap_or(f64::NEG_INFINITY), t.unwrap_or(f64::INFINITY))),
    })
}

fn positive(what: &str, s: &str, dim: Dim) -> Result<f64> {
    let v = quantity_arg(what, s, dim)?;
    if v <= 0.0 {
        bail!("{what} = {s:?}: expected a positive value");
    }
    Ok(v)
}

/// The rotor drag a `--windage` value names (see [`FrictionArgs::windage`]), as TOML text of
/// `drag.windage` (and `drag.braking_torque`) read through the model-file reader.
pub fn windage_arg(s: &str) -> Result<(RotorDrag, String)> {
    let path = Path::new(s);
    let (windage, brake): (String, Option<String>) = if path.is_file() {
        let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read", path.display()))?;
        if path.extension().is_some_and(|e| e == "json") {
            let doc: serde_json::Value =
                serde_json::from_str(&text).with_context(|| format!("{}: not JSON", path.display()))?;
            let w = doc["keys"]["drag.windage"].as_str().with_context(|| {
                format!("{}: no keys.\"drag.windage\" (the output of identify windage --json)", path.display())
            })?;
            (w.to_string(), None)
        } else if let Ok(m) = bbsim_core::io::parse_model(&text, s) {
            return Ok((m.rotor_drag, format!("the [drag] of {s}")));
        } else {
            // identified.toml: the `drag.windage = …` line
            let line = |key: &str| {
                text.lines()
                    .map(str::trim)
                    .find(|l| l.starts_with(key) && l[key.len()..].trim_start().starts_with('='))
                    .map(|l| l[key.len()..].trim_start()[1..].trim().to_string())
            };
            let w = line("drag.windage").with_context(|| {
                format!("{}: neither a model file nor a fragment with `drag.windage = …`", path.display())
            })?;
            (w, line("drag.braking_torque"))
        }
    } else if ["none", "thesis", "thesis-printed"].contains(&s) {
        (format!("\"{s}\""), None)
    } else {
        (s.to_string(), None)
    };
    let mut sets = vec![format!("drag.windage={windage}")];
    sets.extend(brake.iter().map(|b| format!("drag.braking_torque={b}")));
    let text = bbsim_core::io::overrides::apply_overrides(bbsim_core::THESIS_RIG_TOML, &sets)
        .map_err(|e| anyhow::anyhow!("--windage {s:?}: {e}"))?;
    let m = bbsim_core::io::parse_model(&text, "--windage")
        .map_err(|e| anyhow::anyhow!("--windage {s:?}: not a windage of the model file:\n{e}"))?;
    Ok((m.rotor_drag, format!("windage {windage}")))
}

/// The bearings a key goes to: the given indices, or all of --apply MODEL's, or `default`.
fn bearings(given: &[usize], common: &Common, default: usize) -> Result<Vec<usize>> {
    if !given.is_empty() {
        return Ok(given.to_vec());
    }
    if let Some(m) = &common.apply {
        let text = std::fs::read_to_string(m).with_context(|| format!("{}: cannot read", m.display()))?;
        let model = bbsim_core::io::parse_model(&text, &m.display().to_string())
            .map_err(|e| anyhow::anyhow!("{}: {e}", m.display()))?;
        return Ok((0..model.backup_bearings.len()).collect());
    }
    Ok((0..default).collect())
}

pub fn friction(a: FrictionArgs) -> Result<()> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let r = positive("--journal-radius", &a.journal_radius, Dim::LENGTH)?;
    let weight = match (&a.normal_force, &a.mass) {
        (Some(f), _) => positive("--normal-force", f, Dim::FORCE)?,
        (None, Some(m)) => positive("--mass", m, Dim::MASS)? * positive("--gravity", &a.gravity, Dim::ACCELERATION)?,
        (None, None) => bail!("give --mass (the rotor's, all of it) or --normal-force"),
    };
    let drag = a.windage.as_deref().map(windage_arg).transpose()?;
    let wind = drag.as_ref().map(|(d, _)| move |w: f64| d.torque(ip, w).torque / ip);
    let wref: Option<&dyn Fn(f64) -> f64> = wind.as_ref().map(|f| f as &dyn Fn(f64) -> f64);
    let s = steady_deceleration(&rec, window(&a.speed)?, wref).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let f = friction_factor(s.deceleration, s.std, ip, r, weight).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(s.warnings.iter().cloned());
    if drag.is_none() {
        warnings
            .push("no --windage: the whole deceleration is taken as friction (the thesis' assumption, §4.3)".into());
    }
    let idx = bearings(&a.bearing_index, &a.common, 2)?;
    let comment = format!(
        "identify friction: steady deceleration {:.4} ± {:.4} rad/s² in {:.3}–{:.3} s of {source}{}; \
         mu = {:.4} ± {:.4} (1σ statistical; ± {:.4} method, ± {:.4} total), the same at every bearing \
         (weight {weight:.2} N shared)",
        s.deceleration,
        s.std,
        s.window.0,
        s.window.1,
        drag.as_ref().map_or(String::new(), |d| format!(", {} removed", d.1)),
        f.mu,
        f.mu_std,
        f.mu_method_std,
        f.mu_total_std
    );
    let keys = idx
        .iter()
        .map(|i| ModelKey {
            key: format!("backup_bearings[{i}].friction"),
            value: format!("{:.4}", f.mu),
            comment: comment.clone(),
        })
        .collect();
    let (t0, t1) = s.window;
    let line = vec![(t0, s.intercept - s.deceleration * t0), (t1, s.intercept - s.deceleration * t1)];
    let id = Identified {
        what: "friction",
        rows: vec![
            Row::new("friction factor μ", format!("{:.4}", f.mu), format!("{:.4}", f.mu_std)),
            Row::new("μ method uncertainty (rocking, 0.75·μ³)", "", format!("{:.4}", f.mu_method_std)),
            Row::new("μ total uncertainty", "", format!("{:.4}", f.mu_total_std)),
            Row::new("deceleration", format!("{:.4} rad/s²", s.deceleration), format!("{:.4} rad/s²", s.std)),
            Row::new("window", format!("{t0:.3}–{t1:.3} s ({} readings)", s.points.len()), ""),
            Row::new("friction torque", format!("{:.4e} N·m", f.torque), ""),
        ],
        json: json!({
            "mu": f.mu, "mu_std": f.mu_std, "mu_method_std": f.mu_method_std,
            "mu_total_std": f.mu_total_std, "window_s": [t0, t1], "deceleration_rad_s2": s.deceleration,
            "deceleration_std_rad_s2": s.std, "readings": s.points.len(), "friction_torque_n_m": f.torque,
            "weight_n": weight, "rms_residual_rad_s": s.rms, "noise_rad_s": s.noise,
        }),
        keys,
        plots: fit_plots("friction", "Steady deceleration (4.1)", "t (s)", "speed (rad/s)", &s.points, &line),
        warnings,
    };
    finish(&id, &a.common)
}

/// The fitted curve's torque magnitude on a grid over [lo, hi], N·m.
fn torque_curve(f: &CoastFit, ip: f64, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..=100).map(|k| lo + (hi - lo) * k as f64 / 100.0).map(|w| (w, ip * f.magnitude(w))).collect()
}

/// The torque magnitudes from the block derivative (minus the known part) and their RMS
/// residual against the fit, N·m.
fn torque_points(f: &CoastFit, ip: f64, known: &dyn Fn(f64) -> f64) -> (Vec<(f64, f64)>, f64) {
    let pts: Vec<(f64, f64)> = f.derivative.iter().map(|&(w, al)| (w, ip * (known(w) - al))).collect();
    let n = pts.len().max(1) as f64;
    let rms = (pts.iter().map(|&(w, tq)| (tq - ip * f.magnitude(w)).powi(2)).sum::<f64>() / n).sqrt();
    (pts, rms)
}

pub fn windage(a: WindageArgs) -> Result<()> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let (fit, default_ts) = match a.form.as_str() {
        "linear-quadratic" => ([false, true, true], 0.1),
        "quadratic" => ([true, true, true], 50.0),
        other => bail!("--form {other:?}: expected `linear-quadratic` or `quadratic`"),
    };
    let ts =
        a.transition_speed.as_deref().map(|s| positive("--transition-speed", s, Dim::ANGULAR_SPEED)).transpose()?;
    let terms = CoastTerms { fit, transition_speed: ts.unwrap_or(default_ts) };
    let f = fit_coast_down(&rec, terms, None, window(&a.speed)?).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(f.warnings.iter().cloned());
    let (lo, hi) = f.range;
    let beyond = |w: f64, why: &str| {
        format!(
            "{why} {:.0} rad/s ({:.0} r/min) is beyond the measured range {lo:.0}–{hi:.0} rad/s: the fitted law is an \
             extrapolation there (the pitfall of the thesis' polynomial 4.6, docs/conventions.md#thesis-corrections)",
            w,
            w / RPM
        )
    };
    let top = match &a.extrapolate_to {
        Some(s) => {
            let w = positive("--extrapolate-to", s, Dim::ANGULAR_SPEED)?;
            if w > hi {
                warnings.push(beyond(w, "--extrapolate-to"));
            }
            w.max(hi)
        }
        None => hi,
    };
    if let Some(m) = &a.common.apply {
        let text = std::fs::read_to_string(m).with_context(|| format!("{}: cannot read", m.display()))?;
        if let Ok(model) = bbsim_core::io::parse_model(&text, &m.display().to_string()) {
            if model.event.drop_speed > hi {
                warnings.push(beyond(model.event.drop_speed, &format!("the drop speed of {}", m.display())));
            }
        }
    }
    let [ca, cb, cc] = f.coefficients;
    let value = format!(
        "{{ quadratic = {{ a = {ca:.6e}, b = {cb:.6e}, c = {cc:.6e}, transition_speed = \"{} rad/s\" }} }}",
        terms.transition_speed
    );
    let comment = format!(
        "identify windage: coast-down {source}, {:.3}–{:.3} s, {lo:.1}–{hi:.1} rad/s (valid there only); \
         α = −(a + b·ω + c·ω²)·S(ω/ω_t), a = {ca:.4e} ± {:.1e} rad/s², b = {cb:.4e} ± {:.1e} 1/s, c = {cc:.4e} ± {:.1e} 1/rad (1σ)",
        f.window.0, f.window.1, f.std[0], f.std[1], f.std[2]
    );
    let (points, rms) = torque_points(&f, ip, &|_| 0.0);
    let id = Identified {
        what: "windage",
        rows: vec![
            Row::new("a (constant)", format!("{ca:.4e} rad/s²"), format!("{:.1e} rad/s²", f.std[0])),
            Row::new("b (·ω)", format!("{cb:.4e} 1/s"), format!("{:.1e} 1/s", f.std[1])),
            Row::new("c (·ω²)", format!("{cc:.4e} 1/rad"), format!("{:.1e} 1/rad", f.std[2])),
            Row::new("torque at the top speed", format!("{:.4e} N·m at {hi:.1} rad/s", ip * f.magnitude(hi)), ""),
            Row::new("measured range", format!("{lo:.1}–{hi:.1} rad/s"), ""),
            Row::new("rms residual", format!("{:.3e} rad/s, {rms:.3e} N·m", f.rms_speed), ""),
        ],
        json: json!({
            "form": format!("alpha = -(a + b*w + c*w^2)*S(w/{} rad/s), tau = Ip*alpha", terms.transition_speed),
            "coefficients": { "a_rad_s2": ca, "b_per_s": cb, "c_per_rad": cc },
            "coefficients_std": { "a_rad_s2": f.std[0], "b_per_s": f.std[1], "c_per_rad": f.std[2] },
            "coefficients_covariance": f.covariance,
            "torque_coefficients_n_m": { "a": ip * ca, "b": ip * cb, "c": ip * cc },
            "transition_speed_rad_s": terms.transition_speed,
            "range_rad_s": [lo, hi], "window_s": [f.window.0, f.window.1],
            "rms_residual_n_m": rms, "rms_residual_rad_s": f.rms_speed, "inertia_kg_m2": ip,
        }),
        keys: vec![ModelKey { key: "drag.windage".into(), value, comment }],
        plots: fit_plots(
            "windage",
            "Windage and eddy-current torque (4.5)",
            "speed (rad/s)",
            "braking torque (N·m)",
            &points,
            &torque_curve(&f, ip, 0.0, top),
        ),
        warnings,
    };
    finish(&id, &a.common)
}

pub fn bearing_friction(a: BearingArgs) -> Result<()> {
    let (rec, source) = read_speed(&a.speed)?;
    let ip = positive("--inertia", &a.inertia, Dim::INERTIA)?;
    let (drag, wdesc) = windage_arg(&a.windage)?;
    let fit = match a.degree {
        1 => [true, true, false],
        2 => [true, true, true],
        d => bail!("--degree {d}: expected 1 (a + b·ω) or 2 (a + b·ω + c·ω²)"),
    };
    let ip_rotor = a.rotor_inertia.as_deref().map(|s| positive("--rotor-inertia", s, Dim::INERTIA)).transpose()?;
    let ip_rotor = ip_rotor.unwrap_or(ip);
    let known = move |w: f64| drag.torque(ip_rotor, w).torque / ip;
    let terms = CoastTerms { fit, transition_speed: 0.1 };
    let f =
        fit_coast_down(&rec, terms, Some(&known), window(&a.speed)?).map_err(|e| anyhow::anyhow!("{source}: {e}"))?;
    let mut warnings = rec.warnings.clone();
    warnings.extend(f.warnings.iter().cloned());
    let (lo, hi) = f.range;
    let [ta, tb, tc] = f.coefficients.map(|c| c * ip);
    let [sa, sb, sc] = f.std.map(|c| c * ip);
    let (points, rms) = torque_points(&f, ip, &known);
    let what_it_is = "the torque on the rotor from all bearings together at the load of the coast-down (a rotor-level \
                      measurement, like the thesis' 4.8), braking magnitude τ = a + b·ω + c·ω² at the rotor speed";
    let mut keys = Vec::new();
    let mut rows = vec![
        Row::new("breakaway torque a", format!("{ta:.4e} N·m"), format!("{sa:.1e} N·m")),
        Row::new("viscous b", format!("{tb:.4e} N·m·s/rad"), format!("{sb:.1e} N·m·s/rad")),
    ];
    if fit[2] {
        rows.push(Row::new("quadratic c", format!("{tc:.4e} N·m·s²/rad²"), format!("{sc:.1e} N·m·s²/rad²")));
    }
    rows.push(Row::new("measured range", format!("{lo:.1}–{hi:.1} rad/s"), ""));
    rows.push(Row::new("rms residual", format!("{rms:.3e} N·m"), ""));
    let mut per_race_json = serde_json::Value::Null;
    if let Some(n) = a.per_race {
        if n == 0 {
            bail!("--per-race 0: expected the number of races sharing the torque, at least 1");
        }
        let load = a.load.as_deref().map(|s| positive("--load", s, Dim::FORCE)).transpose()?.context(
            "--per-race needs --load F: the load each race carried in the coast-down (the law holds at that load)",
        )?;
        let q = match (&a.journal_radius, &a.race_radius) {
            (Some(j), Some(r)) => {
                positive("--race-radius", r, Dim::LENGTH)? / positive("--journal-radius", j, Dim::LENGTH)?
            }
            (None, None) => {
                warnings.push("no --journal-radius/--race-radius: the race is taken to turn at the rotor speed".into());
                1.0
            }
            _ => bail!("give both --journal-radius and --race-radius, or neither"),
        };
        // race speed ω_r = Ω/q, race torque = q·(rotor torque)/N: τ_r = (q/N)·(a + b·q·ω_r + c·q²·ω_r²)
        let (ra, rb, rc) = (ta * q / n as f64, tb * q * q / n as f64, tc * q * q * q / n as f64);
        let value = if fit[2] {
            format!(
                "{{ polynomial = {{ coefficients = [{:.6e}, {:.6e}, {:.6e}], speed_unit = \"rad/s\", share = {:.6} }} }}",
                -tc * q * q * q,
                -tb * q * q,
                -ta * q,
                1.0 / n as f64
            )
        } else {
            format!("{{ linear = {{ a = \"{ra:.6e} N*m\", b = \"{rb:.6e} N*m*s/rad\" }} }}")
        };
        let comment = format!(
            "identify bearing-friction: {source} minus {wdesc}; {what_it_is}: a = {ta:.4e} ± {sa:.1e} N·m, \
             b = {tb:.4e} ± {sb:.1e} N·m·s/rad over {lo:.1}–{hi:.1} rad/s, shared by {n} races, measured at \
             {load:.1} N per race: the law holds at that load only"
        );
        for i in bearings(&a.bearing_index, &a.common, n)? {
            keys.push(ModelKey {
                key: format!("backup_bearings[{i}].race_drag"),
                value: value.clone(),
                comment: comment.clone(),
            });
        }
        per_race_json = json!({ "races": n, "load_n": load, "radius_ratio_race_to_journal": q,
            "a_n_m": ra, "b_n_m_s_rad": rb, "c_n_m_s2_rad2": rc, "race_drag": value });
        rows.push(Row::new(format!("per race (1/{n}, at {load:.1} N)"), format!("{ra:.4e} + {rb:.4e}·ω N·m"), ""));
    }
    rows.insert(
        0,
        Row::new("what it is", "torque on the rotor from all bearings together, at the coast-down's load", ""),
    );
    let id = Identified {
        what: "bearing-friction",
        rows,
        json: json!({
            "measures": what_it_is,
            "coefficients": { "a_n_m": ta, "b_n_m_s_rad": tb, "c_n_m_s2_rad2": tc },
            "coefficients_std": { "a_n_m": sa, "b_n_m_s_rad": sb, "c_n_m_s2_rad2": sc },
            "breakaway_n_m": ta, "range_rad_s": [lo, hi], "window_s": [f.window.0, f.window.1],
            "rms_residual_n_m": rms, "rms_residual_rad_s": f.rms_speed, "windage": wdesc, "inertia_kg_m2": ip,
            "rotor_inertia_kg_m2": ip_rotor,
            "per_race": per_race_json,
        }),
        keys,
        plots: fit_plots(
            "bearing_friction",
            "Bearing deceleration torque (4.7)",
            "speed (rad/s)",
            "braking torque (N·m)",
            &points,
            &torque_curve(&f, ip, lo, hi),
        ),
        warnings,
    };
    finish(&id, &a.common)
}
