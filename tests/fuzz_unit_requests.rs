//! The `unit_requests` fuzz target's harness on stable (`fuzz/harness.rs`, the same file):
//! every committed seed and every regression input (`fuzz/regressions/unit_requests/`, inputs
//! the fuzzer once crashed on) replays through the daemon's receive path and step thread
//! without breaking an invariant.
//!
//! The seeds are generated here: `ADCS_HIL_WRITE_FUZZ_SEEDS=1 cargo test --test
//! fuzz_unit_requests` (re)writes `fuzz/corpus/unit_requests/seed-*`; otherwise the test
//! checks the committed files match.

#[path = "../fuzz/harness.rs"]
mod harness;

use std::path::{Path, PathBuf};

fn dir(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn files(d: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = match std::fs::read_dir(d) {
        Ok(r) => r.map(|e| e.expect("a directory entry").path()).collect(),
        Err(_) => Vec::new(),
    };
    v.sort();
    v
}

#[test]
fn seed_corpus_is_current() {
    let corpus = dir("fuzz/corpus/unit_requests");
    let write = std::env::var_os("ADCS_HIL_WRITE_FUZZ_SEEDS").is_some();
    let seeds = harness::seeds();
    assert!(seeds.len() < 200, "keep the committed corpus small");
    for (name, bytes) in &seeds {
        let p = corpus.join(format!("seed-{name}"));
        if write {
            std::fs::create_dir_all(&corpus).unwrap();
            std::fs::write(&p, bytes).unwrap();
        } else {
            let got = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            assert_eq!(&got, bytes, "{} is stale: regenerate it", p.display());
        }
    }
}

#[test]
fn corpus_and_regressions_replay() {
    let mut h = harness::Harness::new(&harness::config_path());
    let mut n = 0;
    for (_, bytes) in harness::seeds() {
        h.run(&bytes);
        n += 1;
    }
    for d in [
        "fuzz/corpus/unit_requests",
        "fuzz/regressions/unit_requests",
    ] {
        for p in files(&dir(d)) {
            let bytes = std::fs::read(&p).unwrap();
            // Each regression also on a fresh plant: how the fuzzer reproduces a crash file.
            if d.contains("regressions") {
                harness::Harness::new(&harness::config_path()).run(&bytes);
            }
            h.run(&bytes);
            n += 1;
        }
    }
    assert!(n > 0);
}
