#![allow(dead_code)]
// Index loops over several arrays at once (the users that include only `gyro` lint it too).
#[allow(clippy::needless_range_loop)]
pub mod allan;
pub mod gyro;
