//! Subcommands, one file each. Errors are `anyhow` here only; the library uses `thiserror`.

mod campaign;
mod check_config;
mod ctl;
mod env;
mod identify;
mod output;
mod plot;
mod progress;
mod propagate;
mod replay;
mod run;
pub mod signal;
mod simulate;
mod top;
mod torque_budget;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Real-time HIL/OILS simulator for CubeSat ADCS (Hyperion iADCS-100 emulation).
#[derive(Debug, Parser)]
#[command(name = "adcs-hil", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Propagate an orbit (state vector, TLE or config) and write a GCRF ephemeris CSV.
    Propagate(Box<propagate::Args>),
    /// Load and validate a scenario file; print a summary or every problem with file:line:key.
    CheckConfig(check_config::Args),
    /// Batch-simulate a scenario (orbit + attitude, no hardware) and write a truth CSV.
    Simulate(simulate::Args),
    /// Evaluate an environment model (igrf, msis, sun, moon) on a CSV of inputs.
    Env(env::Args),
    /// The daemon: serve the emulated iADCS-100 over UDP / UART, paced by a clock mode, and
    /// record the run (truth, devices, commands, every wire frame as pcapng).
    Run(run::Args),
    /// Re-run a recorded daemon run's commands on a fresh plant; `identical` or the first
    /// truth row that differs.
    Replay(replay::Args),
    /// Control a running daemon over its control port (status, pause, step, faults, stop).
    Ctl(ctl::Args),
    /// Draw a recorded run's figures (rates, pointing error, wheels, torquers, torque budget,
    /// step lateness, link traffic) as PNG and SVG.
    Plot(plot::Args),
    /// A live view of a running daemon (sim time, rates, links, faults); keys pause, step and
    /// inject faults.
    Top(top::Args),
    /// Monte Carlo campaign: N dispersed runs on all local cores or as a Slurm job array;
    /// `campaign status DIR`, `campaign report DIR`.
    Campaign(campaign::Args),
    /// Identify the flight model from telemetry (paper §5-6): inertia, gyro biases, residual
    /// dipole, disturbance gains, detumble gain, validated with eq. 12.
    Identify(Box<identify::Args>),
}

fn init_tracing() {
    use tracing_subscriber::{fmt, EnvFilter};
    let filter = EnvFilter::try_from_default_env().unwrap_or_else(|_| EnvFilter::new("info"));
    // try_init: a second init (tests calling run twice) is not an error.
    let _ = fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .try_init();
}

/// Parses the command line and runs the subcommand; exit code 0 on success, 1 on a runtime
/// error, 2 on a usage error (clap's convention).
pub fn run() -> ExitCode {
    let cli = Cli::parse();
    init_tracing();
    let result = match cli.command {
        Command::Propagate(a) => propagate::run(*a),
        Command::CheckConfig(a) => check_config::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Env(a) => env::run(a),
        Command::Run(a) => run::run(a),
        Command::Ctl(a) => ctl::run(a),
        Command::Top(a) => top::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Campaign(a) => campaign::run(a),
        Command::Identify(a) => identify::run(*a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // Messages may quote user text (names, paths, cells): no raw control characters
            // reach the terminal; the message's own line breaks stay.
            let msg = format!("{e:#}");
            let lines: Vec<String> = msg.split('\n').map(adcs_hil::record::escaped).collect();
            eprintln!("error: {}", lines.join("\n"));
            ExitCode::from(1)
        }
    }
}
