//! The subcommands: load inputs, call the core library, print and write results.

use std::fmt::Write as _;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::Instant;

use anyhow::{bail, Context, Result};
use bbsim_core::analysis::{Campbell, ModalAnalysis, ModalSettings, Reduction, Whirl};
use bbsim_core::io::parse_model;
use bbsim_core::model::rotor::{
    Disk, LinearSupport, Material, Rotor, RotorMatrices, ShaftElement,
};
use bbsim_core::units::{parse_quantity, Dim, RPM};

use bbsim_output::model_input::{load, load_with, model_label};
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
    let setup = phase_spinner("setting up the drop: assembly and modal reduction");
    let c = bbsim_output::check::check(&model, &model_label(model_path), allow_large);
    setup.finish_and_clear();
    let c = c?;
    print!("{}", c.text);
    for w in c.warnings {
        eprintln!("{w}");
    }
    Ok(())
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
    let modes = bbsim_output::modes::modes(&model, &speeds, num_modes, shapes, full)?;
    if json_out {
        println!("{}", serde_json::to_string_pretty(&bbsim_output::modes::modes_json(&model, &modes))?);
        return Ok(());
    }
    let sign = model.spin_direction.sign();
    let z = model.rotor.node_positions();
    let results = &modes.results;
    println!(
        "Modes of {} ({} coordinates{})",
        model.name,
        modes.coordinates,
        if modes.coordinates < modes.dof { ", modal reduction" } else { "" }
    );
    for (s, r) in results {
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
    let analysis = ModalAnalysis::new(&mats, bbsim_output::modes::settings(num_modes, false, false))
        .context("modal analysis")?;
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
        "converted {} (ROSS {}) → {}: {} shaft elements, {} couplings, {} disks, {} point masses, {} pedestals, {} supports, {:.3} kg",
        ross.display(),
        imported.ross_version.as_deref().unwrap_or("?"),
        output.display(),
        model.rotor.elements.len(),
        model.rotor.couplings.len(),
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

/// A spinner for a phase without a measure of its progress (the drop's setup: assembly and
/// modal reduction, which takes seconds for a rotor of hundreds of elements), ticking on its
/// own; hidden when stderr is not a terminal.
pub fn phase_spinner(what: &str) -> indicatif::ProgressBar {
    if !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let s = indicatif::ProgressBar::new_spinner();
    s.set_message(what.to_string());
    s.enable_steady_tick(std::time::Duration::from_millis(120));
    s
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
