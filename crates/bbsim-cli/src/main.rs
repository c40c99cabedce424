//! `bbsim`: the command-line program.

mod commands;
mod plot;
mod run;
mod timeseries;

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
    },
    /// Validate a model file and print a one-screen summary.
    Check {
        /// Model file (TOML); the built-in thesis rig if omitted.
        model: Option<PathBuf>,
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
        /// Number of speeds (≥ 2).
        #[arg(long, default_value_t = 51)]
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
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Check { model } => commands::check(model.as_deref()),
        Command::Run { model, set, out, csv } => run::run(model.as_deref(), &set, &out, csv),
        Command::Modes { model, speeds, num_modes, shapes, full, json } => {
            commands::modes(model.as_deref(), &speeds, num_modes, shapes, full, json)
        }
        Command::Campbell { model, from, to, steps, num_modes, order, out } => {
            commands::campbell(model.as_deref(), &from, &to, steps, num_modes, order, &out)
        }
        Command::ImportRoss { ross, output, force } => commands::import_ross(&ross, &output, force),
        Command::Bench { elements, speeds, repeat } => commands::bench(elements, speeds, repeat),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
