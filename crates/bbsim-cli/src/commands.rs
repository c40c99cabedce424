//! The subcommands: load inputs, call the core library and bbsim-output, print the results.

use std::io::{IsTerminal, Write};
use std::path::Path;

use anyhow::Result;
use bbsim_core::analysis::Whirl;
use bbsim_core::units::RPM;

use bbsim_output::campbell::{CampbellDiagram, CampbellRequest};
use bbsim_output::model_input::{load, load_with, model_label};
use bbsim_output::speed_arg::parse_speed_arg;

fn whirl_str(w: Whirl) -> &'static str {
    w.as_str()
}

pub fn check(model_path: Option<&Path>, set: &[String], allow_large: bool) -> Result<()> {
    let model = load_with(model_path, set)?;
    let setup = setup_bar(&model);
    let c = bbsim_output::check::check(&model, &model_label(model_path), allow_large, &mut |f| setup.set(f));
    setup.finish();
    let c = c?;
    out!("{}", c.text);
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
        return print_out(&(serde_json::to_string_pretty(&bbsim_output::modes::modes_json(&model, &modes))? + "\n"));
    }
    use std::fmt::Write as _;
    let mut out = String::new();
    let sign = model.spin_direction.sign();
    let z = model.rotor.node_positions();
    let results = &modes.results;
    let _ = writeln!(
        out,
        "Modes of {} ({} coordinates{})",
        model.name,
        modes.coordinates,
        if modes.coordinates < modes.dof { ", modal reduction" } else { "" }
    );
    for (s, r) in results {
        let _ = writeln!(
            out,
            "\nspeed {:.1} rpm ({:.2} rad/s, {})",
            s / RPM,
            s,
            if sign > 0.0 { "counter-clockwise" } else { "clockwise" }
        );
        let _ = writeln!(
            out,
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
            let _ = writeln!(
                out,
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
                let _ = writeln!(
                    out,
                    "       {:>4} {:>9} {:>8} {:>8} {:>8} {:>8}",
                    "node", "z [mm]", "|x|", "∠x [°]", "|y|", "∠y [°]"
                );
                for (j, zj) in z.iter().enumerate() {
                    let (x, y) = (sh.x[j], sh.y[j]);
                    let _ = writeln!(
                        out,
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
    print_out(&out)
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
    let bar = progress_bar(steps as u64, "speeds");
    let request = CampbellRequest { from, to, steps, num_modes, order };
    let diagram = CampbellDiagram::compute(&model, &request, || bar.inc(1));
    bar.finish_and_clear();
    let diagram = diagram?;
    let files = diagram.write(out)?;
    let two_pi = 2.0 * std::f64::consts::PI;
    let critical = &diagram.critical;
    outln!(
        "Campbell diagram of {}: {} speeds from {:.0} to {:.0} rpm in {:.2} s",
        model.name,
        steps,
        diagram.from / RPM,
        diagram.to / RPM,
        diagram.compute_s
    );
    if critical.is_empty() {
        outln!("no critical speeds ({order}× line) in the range");
    } else {
        outln!("critical speeds ({order}× running speed):");
        for c in critical {
            outln!(
                "  {:>9.1} rpm  {:>8.2} Hz  {:<8} whirl  branch {}  ζ {:.4}",
                c.speed / RPM,
                order * c.speed / two_pi,
                whirl_str(c.whirl),
                c.branch + 1,
                c.damping_ratio
            );
        }
    }
    for f in files {
        outln!("wrote {}", f.display());
    }
    Ok(())
}

pub fn import_ross(ross: &Path, output: &Path, force: bool) -> Result<()> {
    let (imported, model) = bbsim_output::ross_import::import_ross_file(ross, output, force)?;
    outln!(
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
        outln!("note: {n}");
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

/// Writes `text` to standard output and flushes it. A write error (a full disk) is an error
/// naming standard output, not a panic as in `print!`; a reader that stopped reading (`| head`,
/// a closed pipe) ends the output quietly.
pub fn print_out(text: &str) -> Result<()> {
    use anyhow::Context as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => r.context("writing to standard output"),
    }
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

/// The progress bar of a drop's setup (the rotor's assembly and modal reduction, which takes
/// seconds for a rotor of hundreds of elements): the fraction the core reports, in thousandths.
pub struct SetupBar(indicatif::ProgressBar);

impl SetupBar {
    /// A fraction 0 … 1 of the setup done.
    pub fn set(&self, fraction: f64) {
        self.0.set_position((fraction * 1000.0).round() as u64);
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// The bar of `model`'s setup, shown when stderr is a terminal and the setup is estimated to
/// take more than a second ([`bbsim_core::model::rotor::SetupCost`]); ticking on its own, so
/// that its elapsed time moves while a long step of the reduction runs.
pub fn setup_bar(model: &bbsim_core::Model) -> SetupBar {
    let cost = bbsim_core::model::rotor::SetupCost::of(&model.rotor);
    if !std::io::stderr().is_terminal() || cost.seconds() < 1.0 {
        return SetupBar(indicatif::ProgressBar::hidden());
    }
    let bar = indicatif::ProgressBar::new(1000);
    bar.set_style(
        indicatif::ProgressStyle::with_template(&format!(
            "{{bar:40}} {{percent:>3}} % setting up the drop ({} DOF: assembly, modal reduction) \
             [{{elapsed_precise}} < {{eta_precise}}]",
            cost.dof
        ))
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    SetupBar(bar)
}

/// `bbsim bench --drops`: whole thesis-rig drops (1 s levitated, 6 s of drop) at the chapter 6
/// speeds and the default 4 119 rpm, on one core, the samples discarded: the median wall time of
/// `repeat` runs, the speed against real time, and where the steps went.
pub fn bench_drops(repeat: usize, sets: &[String]) -> Result<()> {
    let timings = bbsim_output::bench::bench_drops(repeat, sets)?;
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "bbsim {} bench --drops: thesis rig{}, 7 s simulated (6 s of drop), one core, median of {repeat}",
        env!("CARGO_PKG_VERSION"),
        if sets.is_empty() { String::new() } else { format!(" with --set {}", sets.join(" --set ")) }
    )?;
    writeln!(
        out,
        "  {:>9}  {:>8}  {:>10}  {:>8}  {:>8}  {:>7}  {:<}",
        "rpm", "wall s", "× real", "steps", "rejected", "events", "regime at bb1"
    )?;
    for timing in timings {
        let timing = timing?;
        let (rpm, wall, s) = (timing.rpm, timing.wall_s, &timing.summary);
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
    let t = bbsim_output::bench::bench_modal(elements, n_speeds, repeat)?;
    let (ndof, n_coord) = (t.dof, t.coordinates);
    let mut out = std::io::stdout().lock();
    writeln!(
        out,
        "bbsim {} bench: {elements}-element rotor ({ndof} DOF), median of {repeat}",
        env!("CARGO_PKG_VERSION")
    )?;
    writeln!(out, "  assembly (M, K, G)                         {:>9.3} ms", t.assembly_s * 1e3)?;
    writeln!(out, "  modal reduction basis ({n_coord} modes)            {:>9.3} ms", t.reduction_s * 1e3)?;
    writeln!(out, "  modes at one speed (reduced)               {:>9.3} ms", t.one_speed_s * 1e3)?;
    writeln!(out, "  modes at one speed (full, {} states)      {:>9.3} ms", 2 * ndof, t.one_speed_full_s * 1e3)?;
    writeln!(out, "  Campbell diagram, {n_speeds} speeds (incl. basis)     {:>9.3} ms", t.campbell_s * 1e3)?;
    Ok(())
}
