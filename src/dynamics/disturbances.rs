//! (to be written: see the issue that owns `src/dynamics/disturbances.rs`)
