//! `adcs-hil`: a real-time Hardware-in-the-Loop / Onboard-In-the-Loop simulator for CubeSat
//! attitude control, emulating a Hyperion iADCS-100 over UART, CAN or UDP.
//!
//! Architecture: the team's design document, summarised in `README.md`. The plant is pure,
//! deterministic physics (SI units, frames named in identifiers); devices turn truth into what
//! hardware reports; links only move bytes.

pub mod config;
pub mod controller;
pub mod devices;
pub mod dynamics;
pub mod env;
pub mod frames;
pub mod link;
pub mod pcapng;
pub mod record;
pub mod rt;
pub mod scenario;
pub mod simulation;
pub mod time;
pub mod tle;
