//! `adcs-hil` command-line interface (see `adcs-hil --help`).

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::signal::default_sigpipe();
    let code = cli::run();
    // A run stopped by SIGINT/SIGTERM (it flushed and reported what it had) exits as a shell
    // reports a killed child: 128 + the signal number.
    match cli::signal::pending() {
        Some(sig) => ExitCode::from(cli::signal::exit_status(sig)),
        None => code,
    }
}
