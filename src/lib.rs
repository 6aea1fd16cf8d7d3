//! `adcs-hil`: a real-time Hardware-in-the-Loop / Onboard-In-the-Loop simulator for CubeSat
//! attitude control, emulating a Hyperion iADCS-100 over UART, CAN or UDP.
//!
//! The plant is pure, deterministic physics (SI units, frames named in identifiers); devices
//! turn truth into what hardware reports; the unit is the iADCS-100 as the flight software sees
//! it; links only move bytes. `README.md` maps the tree.
//!
//! # Vocabulary
//! One word for one thing:
//! * **environment** — the geophysical models, functions of position and time only: gravity
//!   field, geomagnetic field, atmosphere, ephemerides, eclipse, space weather ([`mod@env`]; their
//!   `[environment]` / `[atmosphere]` configuration, [`config::EnvironmentConfig`]).
//! * **force context** — what the orbit's accelerations read in one integrator stage
//!   ([`dynamics::orbit::ForceContext`]: Earth orientation, Sun, Moon, density, sunlit fraction),
//!   filled from the environment by a [`dynamics::orbit::ForceContextSource`]
//!   ([`dynamics::orbit::EarthContext`], or [`dynamics::orbit::InertialContext`] for
//!   point-mass runs).
//! * **force** — one term of the orbit's eq. 3, an [`dynamics::orbit::Acceleration`]
//!   ([`dynamics::forces`]: Earth gravity, third bodies, drag, SRP).
//! * **ambient** — what the spacecraft sees at one attitude step (field in A, Sun, Moon, density,
//!   relative velocity, sunlit fraction, disturbance torques): an
//!   [`dynamics::ambient::AmbientSample`], produced by the [`dynamics::ambient::AmbientModel`];
//!   the devices read their truth from it.
//! * **truth** — the plant's state ([`dynamics::plant::Truth`]); **reading** / **output** — what
//!   a device reports of it.

pub mod campaign;
pub mod config;
pub mod constants;
pub mod daemon;
pub mod devices;
pub mod dynamics;
pub mod env;
pub mod frames;
pub mod identify;
pub mod link;
pub mod payload;
pub mod pcapng;
pub mod plot;
pub mod record;
pub mod rt;
pub mod scenario;
pub mod simulation;
pub mod time;
pub mod tle;
pub mod unit;
