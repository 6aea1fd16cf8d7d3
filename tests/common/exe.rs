//! Running the `adcs-hil` binary from a test.

use std::process::{Command, Output};

/// The binary Cargo built for these tests.
pub const EXE: &str = env!("CARGO_BIN_EXE_adcs-hil");

/// Runs `adcs-hil ARGS` with warnings only on stderr.
pub fn run(args: &[&str]) -> Output {
    Command::new(EXE)
        .args(args)
        .env("RUST_LOG", "warn")
        .output()
        .expect("run adcs-hil")
}

/// The run's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The run's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}
