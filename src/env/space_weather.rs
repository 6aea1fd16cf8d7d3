//! (to be written: see the issue that owns `src/env/space_weather.rs`)
