//! (to be written: see the issue that owns `src/env/ephemeris.rs`)
