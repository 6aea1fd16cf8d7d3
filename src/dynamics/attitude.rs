//! (to be written: see the issue that owns `src/dynamics/attitude.rs`)
