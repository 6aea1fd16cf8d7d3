//! Request handling end to end: bytes → UDP datagrams (unit and control ports) → the daemon's
//! receive-path parse → `DaemonStepper::handle` / `step`. Never panics; every request gets
//! exactly one reply that encodes; the plant stays finite. Input format and state:
//! `fuzz/harness.rs`.
#![no_main]
use std::sync::Mutex;

use libfuzzer_sys::fuzz_target;

#[path = "../harness.rs"]
mod harness;

static HARNESS: Mutex<Option<harness::Harness>> = Mutex::new(None);

fuzz_target!(|data: &[u8]| {
    let mut h = HARNESS.lock().unwrap_or_else(|e| e.into_inner());
    h.get_or_insert_with(|| harness::Harness::new(&harness::config_path()))
        .run(data);
});
