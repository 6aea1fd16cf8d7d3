//! `adcs-hil` command-line interface (see `adcs-hil --help`).

mod cli;

fn main() -> std::process::ExitCode {
    cli::run()
}
