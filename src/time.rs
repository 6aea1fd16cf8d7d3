//! (to be written: see the issue that owns `src/time.rs`)
