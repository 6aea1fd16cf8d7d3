//! Support shared by the integration tests (each test file is its own crate and includes this
//! module with `mod common;`): NaN-safe maxima (`check`), the CSV reader that checks row
//! counts (`csv`), the reference files (`data`, `orekit`, `frames`), the counting allocator
//! (`alloc`), the device-statistics helpers (`allan`, `gyro`), and the in-process unit fixture
//! (`unit`), tshark with the Lua dissector (`wireshark`).
#![allow(dead_code)]
pub mod alloc;
pub mod campaign;
// Index loops over several arrays at once (the users that include only `gyro` lint it too).
#[allow(clippy::needless_range_loop)]
pub mod allan;
pub mod check;
pub mod csv;
pub mod daemon;
pub mod data;
pub mod exe;
pub mod frames;
pub mod fsw;
pub mod gyro;
pub mod identify;
pub mod msis;
pub mod orekit;
pub mod pty;
pub mod series;
pub mod tmux;
pub mod unit;
pub mod wireshark;
