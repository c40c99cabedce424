//! The subcommands: load inputs, call the core library, print and write results.

use crate::number::fixed;
use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use bbsim_core::analysis::{Campbell, ModalAnalysis, ModalResult, ModalSettings, Reduction, Whirl};
use bbsim_core::io::parse_model;
use bbsim_core::model::rotor::{
    Attachment, Disk, LinearSupport, Material, Rotor, RotorKind, RotorMatrices, ShaftElement,
};
use bbsim_core::model::SpinDirection;
use bbsim_core::units::{parse_quantity, Dim, RPM};
use bbsim_output::model_input::{load, load_with, model_label};
use serde_json::json;

use bbsim_output::plot;

/// A speed argument: a quantity with units, or a bare number in rpm. Returns rad/s (≥ 0).
pub fn parse_speed_arg(text: &str) -> Result<f64> {
    let t = text.trim();
    let v = match t.parse::<f64>() {
        Ok(rpm) => rpm * RPM,
        Err(_) => parse_quantity(t, Dim::ANGULAR_SPEED).map_err(|e| {
            anyhow::anyhow!("speed \"{text}\": {e}; write e.g. \"4775 rpm\", \"500 rad/s\" or a bare number in rpm")
        })?,
    };
    if !v.is_finite() || v < 0.0 {
        bail!("speed \"{text}\": expected a speed that is not negative");
    }
    Ok(v)
}

fn whirl_str(w: Whirl) -> &'static str {
    w.as_str()
}

pub fn check(model_path: Option<&Path>, set: &[String], allow_large: bool) -> Result<()> {
    let model = load_with(model_path, set)?;
    // what `run` would refuse, refused here first: the drop's setup and its size
    let record = if model.backup_bearings.is_empty() {
        None
    } else {
        let sim = bbsim_core::simulation::Simulation::new(&model)
            .map_err(|e| anyhow::anyhow!("{}: {e}", model_label(model_path)))?;
        let channels = sim.channels().len();
        bbsim_output::drop::check_size(&model, channels, allow_large)
            .map_err(|e| anyhow::anyhow!("{}: {e}", model_label(model_path)))?;
        Some((bbsim_output::drop::record_size(&model, channels), channels))
    };
    let r = &model.rotor;
    let z = r.node_positions();
    println!("{}: valid", model_label(model_path));
    println!("  name         {}", model.name);
    if !model.description.is_empty() {
        println!("  description  {}", model.description);
    }
    let kind = match r.kind {
        RotorKind::Flexible => "flexible (Timoshenko finite elements)",
        RotorKind::Rigid => "rigid",
    };
    println!(
        "  rotor        {kind}, spin {}",
        if model.spin_direction == SpinDirection::Cw { "clockwise" } else { "counter-clockwise" }
    );
    println!(
        "  shaft        {} elements, {} nodes, length {} mm (z = {} … {} mm)",
        r.elements.len(),
        r.n_nodes(),
        fixed(r.length() * 1e3, 1),
        fixed(z[0] * 1e3, 1),
        fixed(z[z.len() - 1] * 1e3, 1)
    );
    println!(
        "  mass         {:.4} kg (shaft {:.4} kg), centre of mass at z = {:.1} mm",
        r.total_mass(),
        r.elements.iter().map(|e| e.mass()).sum::<f64>(),
        r.centre_of_mass() * 1e3
    );
    println!("  Ip           {:.6e} kg·m²", r.polar_inertia());
    println!("  disks        {}", r.disks.len());
    for d in &r.disks {
        println!(
            "    {:<12} node {:>3} (z {:>7.1} mm)  m {:.4} kg  Ip {:.4e}  Id {:.4e} kg·m²",
            d.name.as_deref().unwrap_or("-"),
            d.node,
            z[d.node] * 1e3,
            d.mass,
            d.polar_inertia,
            d.diametral_inertia
        );
    }
    if !r.point_masses.is_empty() {
        println!("  point masses {}", r.point_masses.len());
    }
    println!("  supports     {}", r.supports.len());
    for s in &r.supports {
        let k = s.stiffness(0.0);
        let c = s.damping(0.0);
        let table =
            if s.is_speed_dependent() { format!(", table of {} speeds", s.speeds.len()) } else { String::new() };
        let at = match s.at {
            Attachment::Node(n) => format!("node {n:>3} (z {:>7.1} mm)", z[n] * 1e3),
            Attachment::Pedestal(p) => format!("pedestal {}", r.pedestals[p].name),
        };
        let to = s.to.map(|p| format!(" → pedestal {}", r.pedestals[p].name)).unwrap_or_default();
        println!(
            "    {:<12} {at}{to}  kxx {:.3e} kyy {:.3e} N/m  cxx {:.3e} cyy {:.3e} N·s/m{table}",
            s.name, k[0][0], k[1][1], c[0][0], c[1][1]
        );
    }
    if !r.pedestals.is_empty() {
        println!("  pedestals    {}", r.pedestals.len());
        for p in &r.pedestals {
            println!("    {:<12} mass x {:.4} kg, y {:.4} kg", p.name, p.mass_x, p.mass_y);
        }
    }
    println!("  AMBs         {}", model.ambs.len());
    for a in &model.ambs {
        let kind = match &a.model {
            bbsim_core::model::amb::AmbModel::Linear { stiffness, damping } => {
                format!("linear, k {stiffness:.3e} N/m, c {damping:.3e} N·s/m")
            }
            bbsim_core::model::amb::AmbModel::Controller(p) => format!(
                "controller, k_eff {:.3e} N/m, c {:.3e} N·s/m, max force {:.0} N",
                p.effective_stiffness(),
                p.effective_damping(),
                p.max_force()
            ),
        };
        println!("    {:<12} actuator node {:>3}, sensor node {:>3}  {kind}", a.name, a.actuator, a.sensor);
    }
    println!("  backup bearings {}", model.backup_bearings.len());
    let checks = model.race_drag_checks();
    for (i, (node, b)) in model.backup_bearings.iter().enumerate() {
        println!(
            "    {:<12} node {:>3} (z {:>7.1} mm)  clearance {:.1} µm  K {:.3e} N/m  C {:.3e} N·s/m  μ {}",
            b.name,
            node,
            z[*node] * 1e3,
            b.contact.clearance * 1e6,
            b.contact.stiffness,
            b.contact.damping,
            b.contact.friction
        );
        println!("      race drag  {}", bbsim_output::describe::race_drag(&b.race_drag));
        let Some(c) = checks.iter().find(|c| c.bearing == i) else { continue };
        let verdict = if c.static_load_n == 0.0 {
            "no radial gravity: only the whirl loads the contact".to_string()
        } else if c.drag_exceeds_friction() {
            "drag larger: the race cannot catch the rotor".to_string()
        } else if c.drag_torque_n_m > 0.0 {
            format!("friction {:.0}× the drag", c.friction_torque_n_m / c.drag_torque_n_m)
        } else {
            "no drag".to_string()
        };
        println!(
            "      at the drop speed (race rolling at {:.0} rpm, static load {:.1} N): drag {:.3e} N·m, μ·F·R {:.3e} N·m ({verdict})",
            c.race_speed_rad_s / bbsim_core::units::RPM,
            c.static_load_n,
            c.drag_torque_n_m,
            c.friction_torque_n_m,
        );
    }
    let at = |node: usize| bbsim_output::describe::place(&model, node);
    if !model.unbalance.is_empty() {
        println!("  unbalance    {}", model.unbalance.len());
        for u in &model.unbalance {
            let from = u.start_time.map_or(String::new(), |t| format!(", from t = {t} s (sudden)"));
            println!("    {:<24} {:.1} g·mm at {:.2}°{from}", at(u.node), u.magnitude * 1e6, u.phase.to_degrees());
        }
    }
    if !model.loads.is_empty() {
        println!("  loads        {}", model.loads.len());
        for l in &model.loads {
            println!("    {:<24} {}", at(l.node), bbsim_output::describe::load(l));
        }
    }
    if !model.runout.is_empty() {
        println!("  run-out      {}", model.runout.len());
        for r in &model.runout {
            println!("    {}", bbsim_output::describe::runout(&model, r));
        }
    }
    println!("  stations     {}", model.stations.len());
    for s in &model.stations {
        println!("    {:<12} node {:>3} (z {:>7.1} mm)  {}", s.name, s.node, s.z * 1e3, s.kind);
    }
    println!("  gravity      ({}, {}, {}) m/s²", model.gravity[0], model.gravity[1], model.gravity[2]);
    if let Some(((samples, bytes), channels)) = record {
        println!(
            "  drop record  {samples:.0} samples × {channels} channels ({:.1} MB of time series), {} s simulated",
            bytes / 1e6,
            model.event.end_time
        );
    }
    for w in &model.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

fn settings(num_modes: usize, shapes: bool, full: bool) -> ModalSettings {
    ModalSettings {
        num_modes,
        shapes,
        reduction: if full { Reduction::Full } else { Reduction::Auto },
        ..ModalSettings::default()
    }
}

fn mode_json(m: &bbsim_core::analysis::Mode, z: &[f64]) -> serde_json::Value {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut v = json!({
        "natural_frequency_rad_s": m.natural_frequency,
        "damped_frequency_rad_s": m.damped_frequency,
        "natural_frequency_hz": m.natural_frequency / two_pi,
        "damped_frequency_hz": m.damped_frequency / two_pi,
        "damping_ratio": m.damping_ratio,
        "log_dec": m.log_dec,
        "whirl": whirl_str(m.whirl),
        "rigid_body": m.rigid_body,
        "overdamped": m.overdamped,
    });
    if let Some(s) = &m.shape {
        v["shape"] = json!({
            "z_m": z,
            "x_abs": s.x.iter().map(|c| c.norm()).collect::<Vec<_>>(),
            "x_phase_deg": s.x.iter().map(|c| c.im.atan2(c.re).to_degrees()).collect::<Vec<_>>(),
            "y_abs": s.y.iter().map(|c| c.norm()).collect::<Vec<_>>(),
            "y_phase_deg": s.y.iter().map(|c| c.im.atan2(c.re).to_degrees()).collect::<Vec<_>>(),
        });
    }
    v
}

pub fn modes(
    model_path: Option<&Path>,
    speeds: &[String],
    num_modes: usize,
    shapes: bool,
    full: bool,
    json_out: bool,
) -> Result<()> {
    let model = load(model_path)?;
    let speeds: Vec<f64> = speeds.iter().map(|s| parse_speed_arg(s)).collect::<Result<_>>()?;
    let mats = RotorMatrices::assemble(&model.levitated_rotor()).context("assembling the rotor")?;
    let analysis = ModalAnalysis::new(&mats, settings(num_modes, shapes, full)).context("modal analysis")?;
    let sign = model.spin_direction.sign();
    let z = model.rotor.node_positions();
    let mut results: Vec<(f64, ModalResult)> = Vec::new();
    for &s in &speeds {
        results
            .push((s, analysis.at_speed(sign * s).with_context(|| format!("modal analysis at {:.1} rpm", s / RPM))?));
    }
    if json_out {
        let doc = json!({
            "bbsim_version": env!("CARGO_PKG_VERSION"),
            "model": model.name,
            "spin_direction": if sign > 0.0 { "ccw" } else { "cw" },
            "speeds": results.iter().map(|(s, r)| json!({
                "speed_rad_s": s,
                "speed_rpm": s / RPM,
                "modes": r.modes.iter().map(|m| mode_json(m, &z)).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
        return Ok(());
    }
    println!(
        "Modes of {} ({} coordinates{})",
        model.name,
        analysis.n_coordinates(),
        if analysis.n_coordinates() < mats.n_dof() { ", modal reduction" } else { "" }
    );
    for (s, r) in &results {
        println!(
            "\nspeed {:.1} rpm ({:.2} rad/s, {})",
            s / RPM,
            s,
            if sign > 0.0 { "counter-clockwise" } else { "clockwise" }
        );
        println!(
            "  {:>3}  {:>11}  {:>11}  {:>12}  {:>10}  {:>10}  whirl",
            "#", "f_n [Hz]", "f_d [Hz]", "ω_n [rad/s]", "ζ [-]", "log dec"
        );
        for (i, m) in r.modes.iter().enumerate() {
            let two_pi = 2.0 * std::f64::consts::PI;
            let opt = |v: Option<f64>| v.map(|x| format!("{x:>10.5}")).unwrap_or_else(|| format!("{:>10}", "-"));
            let note = if m.rigid_body {
                "  (rigid-body mode)"
            } else if m.overdamped {
                "  (overdamped)"
            } else {
                ""
            };
            println!(
                "  {:>3}  {:>11.4}  {:>11.4}  {:>12.3}  {}  {}  {}{note}",
                i + 1,
                m.natural_frequency / two_pi,
                m.damped_frequency / two_pi,
                m.natural_frequency,
                opt(m.damping_ratio),
                opt(m.log_dec),
                whirl_str(m.whirl)
            );
            if let Some(sh) = &m.shape {
                println!(
                    "       {:>4} {:>9} {:>8} {:>8} {:>8} {:>8}",
                    "node", "z [mm]", "|x|", "∠x [°]", "|y|", "∠y [°]"
                );
                for (j, zj) in z.iter().enumerate() {
                    let (x, y) = (sh.x[j], sh.y[j]);
                    println!(
                        "       {:>4} {:>9.1} {:>8.4} {:>8.1} {:>8.4} {:>8.1}",
                        j,
                        zj * 1e3,
                        x.norm(),
                        x.im.atan2(x.re).to_degrees(),
                        y.norm(),
                        y.im.atan2(y.re).to_degrees()
                    );
                }
            }
        }
    }
    Ok(())
}

pub fn campbell(
    model_path: Option<&Path>,
    from: &str,
    to: &str,
    steps: usize,
    num_modes: usize,
    order: f64,
    out: &Path,
) -> Result<()> {
    let model = load(model_path)?;
    let (lo, hi) = (parse_speed_arg(from)?, parse_speed_arg(to)?);
    if steps < 2 {
        bail!("--steps {steps}: expected at least 2 speeds");
    }
    if hi <= lo {
        bail!("--to ({to}) must be above --from ({from})");
    }
    if !(order.is_finite() && order > 0.0) {
        bail!("--order {order}: expected a positive number");
    }
    let sign = model.spin_direction.sign();
    let speeds: Vec<f64> = (0..steps).map(|i| sign * (lo + (hi - lo) * i as f64 / (steps - 1) as f64)).collect();
    let mats = RotorMatrices::assemble(&model.levitated_rotor()).context("assembling the rotor")?;
    let analysis = ModalAnalysis::new(&mats, settings(num_modes, false, false)).context("modal analysis")?;
    let bar = progress_bar(steps as u64, "speeds");
    let t0 = Instant::now();
    let campbell = Campbell::compute_with_progress(&analysis, &speeds, |_| bar.inc(1)).context("Campbell diagram")?;
    bar.finish_and_clear();
    let critical = campbell.critical_speeds(order);
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;

    // tidy CSV: one row per (speed, mode)
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut csv = String::from("speed_rpm,speed_rad_s,mode,whirl,natural_frequency_hz,damped_frequency_hz,natural_frequency_rad_s,damped_frequency_rad_s,damping_ratio,log_dec,rigid_body\n");
    for r in &campbell.results {
        for (i, m) in r.modes.iter().enumerate() {
            let opt = |v: Option<f64>| v.map(|x| format!("{x:e}")).unwrap_or_default();
            let _ = writeln!(
                csv,
                "{},{},{},{},{:e},{:e},{:e},{:e},{},{},{}",
                r.speed.abs() / RPM,
                r.speed.abs(),
                i + 1,
                whirl_str(m.whirl),
                m.natural_frequency / two_pi,
                m.damped_frequency / two_pi,
                m.natural_frequency,
                m.damped_frequency,
                opt(m.damping_ratio),
                opt(m.log_dec),
                m.rigid_body
            );
        }
    }
    std::fs::write(out.join("campbell.csv"), csv)?;
    let mut ccsv = String::from("speed_rpm,speed_rad_s,frequency_hz,whirl,branch,damping_ratio\n");
    for c in &critical {
        let _ = writeln!(
            ccsv,
            "{},{},{},{},{},{}",
            c.speed / RPM,
            c.speed,
            order * c.speed / two_pi,
            whirl_str(c.whirl),
            c.branch + 1,
            c.damping_ratio
        );
    }
    std::fs::write(out.join("critical_speeds.csv"), ccsv)?;
    plot::campbell::write_campbell(&campbell, &critical, order, &out.join("campbell.png"), &out.join("campbell.svg"))?;

    println!(
        "Campbell diagram of {}: {} speeds from {:.0} to {:.0} rpm in {:.2} s",
        model.name,
        steps,
        lo / RPM,
        hi / RPM,
        t0.elapsed().as_secs_f64()
    );
    if critical.is_empty() {
        println!("no critical speeds ({order}× line) in the range");
    } else {
        println!("critical speeds ({order}× running speed):");
        for c in &critical {
            println!(
                "  {:>9.1} rpm  {:>8.2} Hz  {:<8} whirl  branch {}  ζ {:.4}",
                c.speed / RPM,
                order * c.speed / two_pi,
                whirl_str(c.whirl),
                c.branch + 1,
                c.damping_ratio
            );
        }
    }
    for f in ["campbell.csv", "critical_speeds.csv", "campbell.png", "campbell.svg"] {
        println!("wrote {}", out.join(f).display());
    }
    Ok(())
}

pub fn import_ross(ross: &Path, output: &Path, force: bool) -> Result<()> {
    let text = std::fs::read_to_string(ross).with_context(|| format!("reading {}", ross.display()))?;
    let name = ross.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let imported =
        bbsim_core::io::ross::import_ross(&text, &name).map_err(|e| anyhow::anyhow!("{}: {e}", ross.display()))?;
    let stem = output.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let model = parse_model(&imported.model_toml, &stem)
        .map_err(|e| anyhow::anyhow!("the converted model does not load (a bbsim bug, please report): {e}"))?;
    if output.exists() && !force {
        bail!("{} exists; pass --force to overwrite it", output.display());
    }
    std::fs::write(output, &imported.model_toml).with_context(|| format!("writing {}", output.display()))?;
    println!(
        "converted {} (ROSS {}) → {}: {} shaft elements, {} disks, {} point masses, {} pedestals, {} supports, {:.3} kg",
        ross.display(),
        imported.ross_version.as_deref().unwrap_or("?"),
        output.display(),
        model.rotor.elements.len(),
        model.rotor.disks.len(),
        model.rotor.point_masses.len(),
        model.rotor.pedestals.len(),
        model.rotor.supports.len(),
        model.rotor.total_mass()
    );
    for n in &imported.notes {
        println!("note: {n}");
    }
    if !imported.not_converted.is_empty() {
        eprintln!(
            "warning: {} item(s) NOT converted (also listed at the top of {}):",
            imported.not_converted.len(),
            output.display()
        );
        for n in &imported.not_converted {
            eprintln!("  - {n}");
        }
    }
    Ok(())
}

/// A progress bar on a terminal, hidden otherwise.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{pos}}/{{len}} {what} [{{elapsed_precise}} < {{eta_precise}}]"
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar
}

/// The benchmark rotor: steel shaft 1.2 m, Ø50 mm in `n` elements, two disks, two bearings.
fn bench_rotor(n: usize) -> Rotor {
    let el = ShaftElement::cylinder(1.2 / n as f64, 0.05, 0.0, Material::steel());
    let node = |f: f64| ((n as f64) * f).round() as usize;
    Rotor {
        elements: vec![el; n],
        disks: vec![
            Disk::from_geometry(node(0.35), 7810.0, 0.3, 0.05, 0.06),
            Disk::from_geometry(node(0.7), 7810.0, 0.25, 0.05, 0.05),
        ],
        supports: vec![
            LinearSupport::constant("left", node(0.05), [2e7, 0.0, 0.0, 1.5e7], [2e3, 0.0, 0.0, 2e3]),
            LinearSupport::constant("right", node(0.95), [2e7, 0.0, 0.0, 1.5e7], [2e3, 0.0, 0.0, 2e3]),
        ],
        ..Rotor::default()
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// `bbsim bench --drops`: whole thesis-rig drops (1 s levitated, 6 s of drop) at the chapter 6
/// speeds and the default 4 119 rpm, on one core, the samples discarded: the median wall time of
/// `repeat` runs, the speed against real time, and where the steps went.
pub fn bench_drops(repeat: usize) -> Result<()> {
    if repeat == 0 {
        bail!("expected --repeat ≥ 1");
    }
    let base =
        bbsim_core::io::parse_model(bbsim_core::THESIS_RIG_TOML, "thesis_rig").map_err(|e| anyhow::anyhow!("{e}"))?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "bbsim {} bench --drops: thesis rig, 7 s simulated (6 s of drop), one core, median of {repeat}",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(
        out,
        "  {:>9}  {:>8}  {:>10}  {:>8}  {:>8}  {:>7}  {:<}",
        "rpm", "wall s", "× real", "steps", "rejected", "events", "regime at bb1"
    )?;
    for rpm in [1173.0, 2201.0, 4119.0, 4589.0, 5097.0, 5547.0, 5883.0] {
        let mut model = base.clone();
        model.event.drop_speed = rpm * RPM;
        let mut walls = Vec::new();
        let mut last = None;
        for _ in 0..repeat {
            let mut sim = bbsim_core::simulation::Simulation::new(&model).map_err(|e| anyhow::anyhow!("{e}"))?;
            let t = Instant::now();
            let s = sim.run(|_| {}, |_, _| {}).map_err(|e| anyhow::anyhow!("{rpm} rpm: {e}"))?;
            walls.push(t.elapsed().as_secs_f64());
            last = Some(s);
        }
        let Some(s) = last else { continue };
        let wall = median(walls);
        let regime = s.bearings[0].severity.as_ref().map_or("—", |v| v.whirl.dominant.key());
        writeln!(
            out,
            "  {rpm:>9.0}  {wall:>8.3}  {:>9.1}×  {:>8}  {:>8}  {:>7}  {regime}",
            s.simulated_s / wall,
            s.stats.accepted,
            s.stats.rejected,
            s.stats.events
        )?;
    }
    Ok(())
}

pub fn bench(elements: usize, n_speeds: usize, repeat: usize) -> Result<()> {
    if elements == 0 || n_speeds < 2 || repeat == 0 {
        bail!("expected --elements ≥ 1, --speeds ≥ 2, --repeat ≥ 1");
    }
    let rotor = bench_rotor(elements);
    let speeds: Vec<f64> = (0..n_speeds).map(|i| 10000.0 * RPM * i as f64 / (n_speeds - 1) as f64).collect();
    let (mut t_asm, mut t_prep, mut t_one, mut t_camp, mut t_full) = (vec![], vec![], vec![], vec![], vec![]);
    let mut n_coord = 0;
    for _ in 0..repeat {
        let t = Instant::now();
        let mats = RotorMatrices::assemble(&rotor)?;
        t_asm.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let analysis = ModalAnalysis::new(&mats, ModalSettings::default())?;
        t_prep.push(t.elapsed().as_secs_f64());
        n_coord = analysis.n_coordinates();
        let t = Instant::now();
        analysis.at_speed(5000.0 * RPM)?;
        t_one.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let a2 = ModalAnalysis::new(&mats, ModalSettings::default())?;
        Campbell::compute(&a2, &speeds)?;
        t_camp.push(t.elapsed().as_secs_f64());
        let t = Instant::now();
        let full = ModalAnalysis::new(&mats, ModalSettings { reduction: Reduction::Full, ..ModalSettings::default() })?;
        full.at_speed(5000.0 * RPM)?;
        t_full.push(t.elapsed().as_secs_f64());
    }
    let ndof = 4 * (elements + 1);
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "bbsim {} bench: {elements}-element rotor ({ndof} DOF), median of {repeat}",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(out, "  assembly (M, K, G)                         {:>9.3} ms", median(t_asm) * 1e3)?;
    writeln!(out, "  modal reduction basis ({n_coord} modes)            {:>9.3} ms", median(t_prep) * 1e3)?;
    writeln!(out, "  modes at one speed (reduced)               {:>9.3} ms", median(t_one) * 1e3)?;
    writeln!(out, "  modes at one speed (full, {} states)      {:>9.3} ms", 2 * ndof, median(t_full) * 1e3)?;
    writeln!(out, "  Campbell diagram, {n_speeds} speeds (incl. basis)     {:>9.3} ms", median(t_camp) * 1e3)?;
    Ok(())
}
