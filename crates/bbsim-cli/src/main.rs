//! `bbsim`: the command-line program.

/// `println!` that does not panic when standard output cannot be written (`> /dev/full`): the
/// first error is kept ([`stdout::failed`]) and `main` exits 1 with it; a closed pipe ends
/// the process quietly (SIGPIPE, as for any Unix tool).
macro_rules! outln {
    () => {
        $crate::stdout::write(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::stdout::write(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` that does not panic ([`outln!`]).
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::stdout::write(format_args!($($arg)*))
    };
}

mod stdout {
    use std::io::Write;
    use std::sync::Mutex;

    static FAILED: Mutex<Option<String>> = Mutex::new(None);

    /// Writes to standard output; the first error is kept for [`failed`].
    pub fn write(args: std::fmt::Arguments<'_>) {
        if let Err(e) = std::io::stdout().lock().write_fmt(args) {
            keep(e);
        }
    }

    /// The first error writing standard output, after flushing it.
    pub fn failed() -> Option<String> {
        if let Err(e) = std::io::stdout().lock().flush() {
            keep(e);
        }
        FAILED.lock().unwrap_or_else(|p| p.into_inner()).clone()
    }

    /// Keeps `e` unless an earlier error is kept.
    fn keep(e: std::io::Error) {
        let mut f = FAILED.lock().unwrap_or_else(|p| p.into_inner());
        f.get_or_insert_with(|| e.to_string());
    }
}

mod analyze;
mod calibrate;
mod campaign;
mod commands;
mod export_ross;
mod identify;
mod run;
mod sweep;
mod validate;
mod value_parsers;

use bbsim_output::drop::RunOutputs;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// bbsim: rotor-drop (delevitation) simulation of AMB-supported rotors and rotordynamics.
#[derive(Parser)]
#[command(name = "bbsim", version, about, long_about = None, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The thesis' validation study (chapter 6.2): drops at the speeds of Figures 34–40, several
    /// failure instants each; orbit grid, regime timelines beside the thesis' words, Vval/Vvala.
    Validate {
        /// Study file (TOML); the built-in examples/validation/thesis_ch6.toml if omitted.
        file: Option<PathBuf>,
        /// Output folder: validation.html, orbit_grid.png, validation.csv, validation.json.
        #[arg(long, short, default_value = "bbsim-out/validation")]
        out: PathBuf,
        /// Parallel runs (default: all cores).
        #[arg(long, short)]
        jobs: Option<usize>,
    },
    /// Simulate a drop (levitated settle, AMB failure, drop into the backup bearings).
    Run {
        /// Model file (TOML); the built-in thesis rig if omitted.
        model: Option<PathBuf>,
        /// Override a model key by its path, e.g. --set event.drop_speed="5543 rpm"
        /// --set backup_bearings[0].stiffness="5e7 N/m". Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output folder.
        #[arg(long, short = 'o', default_value = "bbsim-out/run")]
        out: PathBuf,
        /// Also write the time series as CSV (timeseries.csv; timeseries.parquet is always written).
        #[arg(long)]
        csv: bool,
        /// Skip the plots and report.html (summary.json and the time series only; about half
        /// the wall time of a drop).
        #[arg(long)]
        no_plots: bool,
        /// Run even when the time series would exceed 2 GB or the simulated time 600 s.
        #[arg(long)]
        allow_large: bool,
    },
    /// A campaign of repeated drops: the model's drop `drops` times, `interval` apart, the
    /// backup bearings' heat carried from one to the next (the model's [campaign] table,
    /// docs/campaigns.md). Resumable after a kill.
    Campaign {
        /// Model file (TOML) with a `thermal` network on a backup bearing; the built-in thesis
        /// rig (with the rig's networks on both bearings) if omitted.
        model: Option<PathBuf>,
        /// Override a model key by its path, as for `run`, e.g. --set campaign.drops=20. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output folder: campaign.csv, campaign.parquet, campaign.json, the plots, drops.jsonl.
        #[arg(long, short = 'o', default_value = "bbsim-out/campaign")]
        out: PathBuf,
        /// Continue the campaign in --out from its last journalled drop (also after raising
        /// campaign.drops).
        #[arg(long)]
        resume: bool,
    },
    /// Validate a model file and print a one-screen summary.
    Check {
        /// Model file (TOML); the built-in thesis rig if omitted.
        model: Option<PathBuf>,
        /// Override a model key by its path, as for `run`. Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Accept a run whose time series would exceed 2 GB or whose simulated time 600 s.
        #[arg(long)]
        allow_large: bool,
    },
    /// Complex modes (natural and damped frequencies, damping, whirl) at one or more speeds.
    Modes {
        /// Model file (TOML); the built-in thesis rig if omitted.
        model: Option<PathBuf>,
        /// Spin speed, e.g. "4775 rpm", "500 rad/s", "80 Hz" (a bare number is rpm). Repeatable.
        #[arg(long = "speed", short = 's', default_values_t = vec!["0".to_string()])]
        speeds: Vec<String>,
        /// Number of modes per speed (lowest natural frequencies, rigid-body modes included).
        #[arg(long, short = 'n', default_value_t = 12)]
        num_modes: usize,
        /// Print mode shapes (complex x and y amplitude at every node).
        #[arg(long)]
        shapes: bool,
        /// Solve the full eigenproblem even for large rotors (no modal reduction).
        #[arg(long)]
        full: bool,
        /// Print one JSON document instead of tables.
        #[arg(long)]
        json: bool,
    },
    /// Campbell diagram and critical speeds: CSV, PNG and SVG.
    Campbell {
        /// Model file (TOML); the built-in thesis rig if omitted.
        model: Option<PathBuf>,
        /// Lowest speed (a bare number is rpm).
        #[arg(long, default_value = "0")]
        from: String,
        /// Highest speed (a bare number is rpm).
        #[arg(long, default_value = "10000 rpm")]
        to: String,
        /// Number of speeds (2 to 10 000).
        #[arg(long, default_value_t = 51, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=10_000))]
        steps: usize,
        /// Number of modes to follow.
        #[arg(long, short = 'n', default_value_t = 12)]
        num_modes: usize,
        /// Excitation order of the critical-speed line ω = order·Ω (1 = unbalance).
        #[arg(long, default_value_t = 1.0)]
        order: f64,
        /// Output folder.
        #[arg(long, short = 'o', default_value = "bbsim-out/campbell")]
        out: PathBuf,
    },
    /// Convert a ROSS rotor file (`Rotor.save("rotor.toml")`) into a bbsim model file.
    ImportRoss {
        /// The ROSS TOML file.
        ross: PathBuf,
        /// The bbsim model file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
        /// Overwrite the output file if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Write a model's rotor (shaft, disks, point masses, linear bearings) as a ROSS rotor file
    /// for `ross.Rotor.load` (ROSS 3.1).
    ExportRoss {
        /// The model file (default: the built-in thesis rig).
        model: Option<PathBuf>,
        /// The ROSS TOML file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
        /// Overwrite the output file if it exists.
        #[arg(long)]
        force: bool,
    },
    /// Severity figures of measured (or simulated) drop records: Vval, Vvala, Dval, whirl, and
    /// RDQ when the bearing's data are given (thesis chapter 5).
    Analyze(Box<AnalyzeCmd>),
    /// The machine's own parameters from its own measurements (thesis chapter 4): clearance,
    /// friction, unbalance, windage, bearing friction, run-out; a table, fit plots and
    /// identified.toml (model-file keys), or a copy of a model with them set (--apply).
    #[command(subcommand)]
    Identify(identify::IdentifyCommand),
    /// Run a parametric study (a sweep file) on all cores: resumable, shardable; `merge` joins
    /// shard results.
    Sweep(SweepCmd),
    /// Fit model parameters to measurements (a calibration file): simulated chapter-4
    /// procedures against their targets, bounded least squares, resumable; the fitted values
    /// with σ, the sensitivities and what the observations do not fix, calibrated.toml.
    Calibrate {
        /// The calibration file (TOML).
        file: PathBuf,
        /// Output folder: evaluations.jsonl, calibration.json/.md, calibrated.toml, plots.
        #[arg(long, short = 'o', default_value = "bbsim-out/calibrate")]
        out: PathBuf,
        /// Parallel evaluations (default: all cores).
        #[arg(long, short = 'j')]
        jobs: Option<usize>,
        /// Continue in --out: evaluations already journalled are not run again.
        #[arg(long)]
        resume: bool,
        /// Only check the file against the base model and print the plan.
        #[arg(long)]
        check: bool,
    },
    /// Plot a sweep's results: heat maps over two axes, lines over one, and the correlations of
    /// impulse per second with RDQ and Vval² (with the fitted K_q).
    Plot {
        /// The sweep's output folder.
        dir: PathBuf,
        /// A figure column to plot (repeatable), e.g. bb2_rdq; default: the first bearing's
        /// impulse per second, RDQ, Vval and peak force.
        #[arg(long = "figure")]
        figures: Vec<String>,
    },
    /// Time the core computations (assembly, modal analysis, Campbell diagram).
    Bench {
        /// Number of shaft elements of the benchmark rotor.
        #[arg(long, default_value_t = 100)]
        elements: usize,
        /// Number of speeds of the Campbell diagram.
        #[arg(long, default_value_t = 50)]
        speeds: usize,
        /// Repetitions (the median is reported).
        #[arg(long, default_value_t = 5)]
        repeat: usize,
        /// Time whole drops of the thesis rig instead: the chapter 6 speeds and the default
        /// 4119 rpm, 1 s levitated + 6 s, one core, no output files.
        #[arg(long)]
        drops: bool,
        /// With --drops: override a key of the rig, as `run --set` does (e.g.
        /// --set 'backup_bearings[0].thermal="thesis"'). Repeatable.
        #[arg(long = "set", value_name = "KEY=VALUE", requires = "drops")]
        sets: Vec<String>,
    },
}

/// `bbsim sweep` arguments.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
struct SweepCmd {
    #[command(subcommand)]
    action: Option<SweepAction>,
    /// The sweep file (TOML).
    file: Option<PathBuf>,
    /// Output folder: runs.jsonl (one line per finished run), results.csv, sweep.json.
    #[arg(long, short = 'o', default_value = "bbsim-out/sweep")]
    out: PathBuf,
    /// Parallel runs (default: all cores).
    #[arg(long, short = 'j')]
    jobs: Option<usize>,
    /// Continue a sweep in --out: the runs already recorded are not run again.
    #[arg(long)]
    resume: bool,
    /// Run only the I-th of N disjoint parts (every N-th run), e.g. 3/8 for a Slurm array task.
    #[arg(long, value_parser = bbsim_output::sweep::parse_shard)]
    shard: Option<(usize, usize)>,
}

#[derive(Subcommand)]
enum SweepAction {
    /// Join the results of shard folders into one table; report missing or duplicated runs.
    Merge {
        /// The shard folders.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// The merged folder.
        #[arg(long, short = 'o', default_value = "bbsim-out/sweep-merged")]
        out: PathBuf,
    },
}

/// `bbsim analyze` arguments.
#[derive(clap::Args)]
struct AnalyzeCmd {
    /// Records: CSV with a header line, or Parquet (bbsim's timeseries.parquet). Several give a
    /// table and the trend across them.
    #[arg(required = true)]
    data: Vec<PathBuf>,
    /// Write each record's orbit coloured by time (orbit_<record>.png/.svg) and full-spectrum
    /// cascade (full_spectrum_<record>.png/.svg: forward and backward whirl against time, with
    /// the 1×, ½× and −1× lines when the record has a speed) into this folder.
    #[arg(long, value_name = "DIR")]
    plots: Option<PathBuf>,
    /// Radial clearance of the backup bearing, e.g. "290 um".
    #[arg(long, allow_hyphen_values = true)]
    clearance: String,
    /// Sampling rate, Hz (default: from the time column).
    #[arg(long, allow_negative_numbers = true)]
    fs: Option<f64>,
    /// Time column [default: t_s]; a unit in the name (`t_ms`, `t [ms]`) is honoured.
    #[arg(long)]
    t: Option<String>,
    /// Column of the rotor centre's x relative to the bearing centre [default: x_m, or
    /// NAME_x_m with --bearing].
    #[arg(long)]
    x: Option<String>,
    /// Column of y [default: y_m, or NAME_y_m with --bearing].
    #[arg(long)]
    y: Option<String>,
    /// A bbsim time series: the bearing whose columns (NAME_x_m, NAME_y_m, NAME_normal_force_n)
    /// to analyse.
    #[arg(long)]
    bearing: Option<String>,
    /// Spin direction, looking along −z with y up.
    #[arg(long, value_parser = value_parsers::spin(), default_value = "ccw")]
    spin: bbsim_output::analyze::Spin,
    /// Unit of the x and y columns when their names do not say it, e.g. "um" (default m).
    #[arg(long)]
    length_unit: Option<String>,
    /// Rotor speed for RDQ, e.g. "4119 rpm" (or --speed-col).
    #[arg(long, allow_hyphen_values = true)]
    speed: Option<String>,
    /// Column of the rotor speed [default: rotor_speed_rpm if there is one].
    #[arg(long)]
    speed_col: Option<String>,
    /// Column of the contact force (gives the impulse).
    #[arg(long)]
    force_col: Option<String>,
    /// RDQ: contact stiffness of the bearing, e.g. "1e8 N/m".
    #[arg(long, allow_hyphen_values = true)]
    stiffness: Option<String>,
    /// RDQ: contact damping, e.g. "2000 N*s/m".
    #[arg(long, allow_hyphen_values = true)]
    damping: Option<String>,
    /// RDQ: F_max of the bearing, e.g. "10 kN".
    #[arg(long, allow_hyphen_values = true)]
    max_force: Option<String>,
    /// RDQ: rated speed of the bearing, e.g. "14000 rpm".
    #[arg(long, allow_hyphen_values = true)]
    rated_speed: Option<String>,
    /// RDQ: rotor mass carried by the bearing, e.g. "3.5 kg".
    #[arg(long, allow_hyphen_values = true)]
    mass: Option<String>,
    /// RDQ: scale onto the thesis' Table 5 (default 20 [assumed], see docs; 1 is (5.9) in SI).
    #[arg(long, allow_negative_numbers = true)]
    rdq_scale: Option<f64>,
    /// Vertical machine (RDQ bouncing factor 1).
    #[arg(long)]
    vertical: bool,
    /// Window of Vval and of the whirl classes, samples.
    #[arg(long, default_value_t = 1000)]
    window: usize,
    /// Window of Vvala, samples.
    #[arg(long, default_value_t = 60_000)]
    window_a: usize,
    /// Whirl classes: a radius of at least this fraction of the clearance counts as touching
    /// (measured clearance circles are not exact).
    #[arg(long, default_value_t = 0.98)]
    touch_fraction: f64,
    /// Whirl classes: a whirl window is at the clearance for at least this share of its samples
    /// (a noisy measured record may need less).
    #[arg(long, default_value_t = 0.8)]
    whirl_contact_share: f64,
    /// Analyse only the samples from this time on, e.g. "1 s" (the failure of a bbsim run).
    #[arg(long, allow_hyphen_values = true)]
    from: Option<String>,
    /// Print one JSON document instead of the table.
    #[arg(long)]
    json: bool,
}

impl AnalyzeCmd {
    fn into_args(self) -> bbsim_output::analyze::AnalyzeArgs {
        bbsim_output::analyze::AnalyzeArgs {
            files: self.data,
            plots: self.plots,
            clearance: self.clearance,
            fs: self.fs,
            t: self.t,
            x: self.x,
            y: self.y,
            bearing: self.bearing,
            spin: self.spin,
            length_unit: self.length_unit,
            speed: self.speed,
            speed_col: self.speed_col,
            force_col: self.force_col,
            stiffness: self.stiffness,
            damping: self.damping,
            max_force: self.max_force,
            rated_speed: self.rated_speed,
            rdq_scale: self.rdq_scale,
            touch_fraction: self.touch_fraction,
            whirl_contact_share: self.whirl_contact_share,
            mass: self.mass,
            vertical: self.vertical,
            window: self.window,
            window_a: self.window_a,
            from: self.from,
        }
    }
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a closed pipe (`bbsim run | head -1`) would panic in
    // println!; the default action ends the process quietly, as for any Unix tool.
    #[cfg(unix)]
    // SAFETY: called first in main, before any other thread exists; SIG_DFL is a valid handler.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Campaign { model, set, out, resume } => campaign::campaign(model.as_deref(), &set, &out, resume),
        Command::Check { model, set, allow_large } => commands::check(model.as_deref(), &set, allow_large),
        Command::Validate { file, out, jobs } => validate::validate(file.as_deref(), &out, jobs),
        Command::Run { model, set, out, csv, no_plots, allow_large } => {
            run::run(model.as_deref(), &set, &out, RunOutputs { csv, plots: !no_plots, allow_large })
        }
        Command::Modes { model, speeds, num_modes, shapes, full, json } => {
            commands::modes(model.as_deref(), &speeds, num_modes, shapes, full, json)
        }
        Command::Campbell { model, from, to, steps, num_modes, order, out } => {
            commands::campbell(model.as_deref(), &from, &to, steps, num_modes, order, &out)
        }
        Command::ImportRoss { ross, output, force } => commands::import_ross(&ross, &output, force),
        Command::ExportRoss { model, output, force } => export_ross::run(model.as_deref(), &output, force),
        Command::Bench { drops: true, repeat, sets, .. } => commands::bench_drops(repeat, &sets),
        Command::Bench { elements, speeds, repeat, .. } => commands::bench(elements, speeds, repeat),
        Command::Analyze(c) => {
            let json = c.json;
            analyze::analyze(&c.into_args(), json)
        }
        Command::Identify(c) => identify::identify(c),
        Command::Plot { dir, figures } => bbsim_output::sweep_plot::plot_sweep(&dir, &figures).map(|files| {
            outln!("wrote {} plot files in {}", files.len(), dir.join("plots").display());
        }),
        Command::Calibrate { file, out, jobs, resume, check } => calibrate::calibrate(&file, &out, jobs, resume, check),
        Command::Sweep(c) => match c.action {
            Some(SweepAction::Merge { dirs, out }) => sweep::merge(&dirs, &out),
            None => match c.file {
                Some(file) => {
                    sweep::sweep(&sweep::SweepArgs { file, out: c.out, jobs: c.jobs, resume: c.resume, shard: c.shard })
                }
                None => Err(anyhow::anyhow!("bbsim sweep SWEEP.toml --out DIR (or bbsim sweep merge DIR...)")),
            },
        },
    };
    let result = result.and_then(|()| match stdout::failed() {
        Some(e) => Err(anyhow::anyhow!("writing to standard output: {e}")),
        None => Ok(()),
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
