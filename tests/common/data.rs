//! The reference files in `tests/data/` (their origin: `tests/data/README.md`).

use std::path::PathBuf;

/// Path of a file under `tests/data/`.
pub fn data_path(rel: &str) -> PathBuf {
    repo_path("tests/data").join(rel)
}

/// Path of a file of the repository (`hil-config/picsat.toml`, `data/eop/…`).
pub fn repo_path(rel: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Text of `tests/data/<rel>`; panics naming the path if it cannot be read.
pub fn read(rel: &str) -> String {
    let p = data_path(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// `tests/data/<rel>` parsed as JSON.
pub fn json(rel: &str) -> serde_json::Value {
    serde_json::from_str(&read(rel)).unwrap_or_else(|e| panic!("{rel}: invalid JSON: {e}"))
}
