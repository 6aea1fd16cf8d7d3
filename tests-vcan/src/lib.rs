//! Helpers for the tests that need a real SocketCAN interface.
//!
//! These tests run inside the VM that `scripts/vcan-vm` boots (its `/init` creates `vcan0`, a
//! classic interface, and `vcanfd0`, an FD one with mtu 72). The host kernel has no SocketCAN, so
//! the host `cargo test` excludes this crate; a missing interface is a failure here, never a skip.
//!
//! Environment the VM (or, for host-side checks, the runner) provides:
//! - `VCAN_IF`, `VCANFD_IF`: interface names (default `vcan0`, `vcanfd0`);
//! - `VCAN_ARTIFACTS`: a directory whose contents the runner brings back to the host.

pub mod bus;
pub mod cpus;
pub mod daemon;
pub mod isotp;
pub mod known;
pub mod proc;
pub mod rxq;
pub mod signals;

use std::path::PathBuf;
use std::time::{Duration, Instant};

/// What can go wrong in these helpers (the tests turn it into a failure with context).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("environment variable {0} is not set (these tests run under scripts/vcan-vm)")]
    MissingEnv(&'static str),
    #[error("{what}: {source}")]
    Io {
        what: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{0}")]
    Protocol(String),
    #[error("timed out after {0:?} waiting for {1}")]
    Timeout(Duration, String),
}

pub type Result<T> = std::result::Result<T, Error>;

/// Attaches a description to an I/O error.
pub fn io_ctx<T>(what: impl Into<String>, r: std::io::Result<T>) -> Result<T> {
    r.map_err(|source| Error::Io {
        what: what.into(),
        source,
    })
}

/// The classic CAN interface (mtu 16).
pub fn can_if() -> String {
    std::env::var("VCAN_IF").unwrap_or_else(|_| "vcan0".to_owned())
}

/// The CAN FD interface (mtu 72).
pub fn canfd_if() -> String {
    std::env::var("VCANFD_IF").unwrap_or_else(|_| "vcanfd0".to_owned())
}

/// The directory brought back to the host after the VM run (created if needed).
pub fn artifacts_dir() -> Result<PathBuf> {
    let dir = PathBuf::from(
        std::env::var_os("VCAN_ARTIFACTS").ok_or(Error::MissingEnv("VCAN_ARTIFACTS"))?,
    );
    io_ctx(
        format!("create {}", dir.display()),
        std::fs::create_dir_all(&dir),
    )?;
    Ok(dir)
}

/// Reads a counter of `/sys/class/net/<iface>/statistics/<name>` (e.g. `tx_packets`).
pub fn if_stat(iface: &str, name: &str) -> Result<u64> {
    let path = format!("/sys/class/net/{iface}/statistics/{name}");
    let text = io_ctx(format!("read {path}"), std::fs::read_to_string(&path))?;
    text.trim()
        .parse()
        .map_err(|e| Error::Protocol(format!("{path}: {e}")))
}

/// Reads `/sys/class/net/<iface>/mtu`.
pub fn if_mtu(iface: &str) -> Result<u32> {
    let path = format!("/sys/class/net/{iface}/mtu");
    let text = io_ctx(format!("read {path}"), std::fs::read_to_string(&path))?;
    text.trim()
        .parse()
        .map_err(|e| Error::Protocol(format!("{path}: {e}")))
}

/// Polls `cond` every 10 ms until it returns true or `timeout` passes.
pub fn wait_until(
    timeout: Duration,
    what: &str,
    mut cond: impl FnMut() -> Result<bool>,
) -> Result<()> {
    let start = Instant::now();
    loop {
        if cond()? {
            return Ok(());
        }
        if start.elapsed() > timeout {
            return Err(Error::Timeout(timeout, what.to_owned()));
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Upper-case hex, bytes separated by single spaces, as can-utils' ISO-TP tools read and write.
pub fn hex_spaced(bytes: &[u8]) -> String {
    bytes
        .iter()
        .map(|b| format!("{b:02X}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Parses whitespace-separated hex bytes (`isotprecv` output).
pub fn parse_hex_spaced(text: &str) -> Result<Vec<u8>> {
    text.split_whitespace()
        .map(|t| u8::from_str_radix(t, 16).map_err(|e| Error::Protocol(format!("hex {t:?}: {e}"))))
        .collect()
}

/// A deterministic test payload of `len` bytes (not all-equal, so a shifted or reordered
/// segment shows up).
pub fn pattern(len: usize, seed: u8) -> Vec<u8> {
    (0..len)
        .map(|i| (i as u8).wrapping_mul(37).wrapping_add(seed) ^ 0x5A)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trip() {
        let data = pattern(74, 3);
        assert_eq!(parse_hex_spaced(&hex_spaced(&data)).unwrap(), data);
        assert!(parse_hex_spaced("0G").is_err());
    }
}
