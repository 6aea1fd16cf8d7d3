//! Devices: gyro, magnetometer, star tracker, magnetorquers, reaction wheels, faults.
//! Truth in, what the hardware would report out (and commands in, what actuators would do out).
//!
//! # Conventions
//! - Time: instants are the project's [`SimTime`] (integer nanoseconds since the scenario
//!   epoch): `sample(&truth, t)`, [`Devices::apply_schedule`], [`sampling::SensorOutput::t_meas`].
//!   Durations (steps, periods, latencies) are plain `i64` nanoseconds (`dt_ns`, `period_ns`);
//!   internally the models do their integer arithmetic on `SimTime::as_ns()`.
//! - Frames: truth comes in A (principal axes: `omega_a_radps`, `b_a_t`, `q_a_i`), device
//!   mountings are given in S (`mount_q_sensor_s`, `axis_s`), and each device is built with the
//!   constant `q_a_s` (`v_a = q_a_s * v_s`, paper eq. A5, from `frames::principal_axes`).
//!   Sensors report in their own sensor frame, as the hardware does.
//! - Sensors: `sample(&truth, t)` is called every simulation step; the device samples on its own
//!   clock and returns a [`sampling::SensorOutput`] with a timestamp (`t_meas`), a validity
//!   flag, a freshness flag and the active faults. Actuators take SI commands and `step(dt)`
//!   returns what they physically do over the next step.
//! - Every random draw comes from a per-device [`rng::DeviceRng`] derived from the scenario seed
//!   and the device name: same seed ⇒ bit-identical outputs.
//! - Real time: nothing here allocates, locks or does I/O after construction.
//! - The whole step (plant truth → sensors → controller → actuators → plant) is wired in
//!   [`crate::simulation::Simulation::step`].
//!
//! # API at a glance
//! - [`Devices::new`]`(&cfg, &q_a_s, seed)` builds the whole unit; per step:
//!   [`Devices::apply_schedule`]`(t)`, then `gyro1/gyro2.sample(&GyroTruth, t)`,
//!   `magnetometer.sample(&MagTruth { b_a_t, m_mtq_s_am2: mtq.dipole_s_am2() }, t)`,
//!   `star_tracker.sample(&StTruth, t)`; then `mtq.step(&cmd_am2, &b_a_t, dt)` (torque in A,
//!   eq. A13) and `wheels[i].command(..)` / `wheels[i].step(h_i, dt)`.
//! - Wheel torque for the plant: [`reaction_wheel::WheelOutput::tau_nm`] is the *net* torque on
//!   the rotor (motor + friction, both internal to the spacecraft), which is what
//!   `dh_i/dt = tau_i` of the plant contract needs; the motor part alone is `tau_motor_nm`.
//! - Faults: [`Devices::inject`]`(device, FaultKind)`, [`Devices::clear`]`(device, FaultTag)`,
//!   [`Devices::clear_all`], [`Devices::active_faults`]; the simulator-control channel's
//!   `InjectFault`/`ClearFault` messages reach them through
//!   [`crate::link::control::FaultControl`]; bit flips on the wire: [`faults::BitFlipper`]
//!   (a [`crate::link::BitErrors`]) with the output's `bit_error_rate`.

pub mod config;
pub mod faults;
pub mod gyro;
pub mod magnetometer;
pub mod magnetorquer;
pub mod reaction_wheel;
pub mod rng;
pub mod sampling;
pub mod star_tracker;

use nalgebra::{Matrix3, Quaternion, UnitQuaternion};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use config::DevicesConfig;
pub use faults::{FaultError, FaultFlags, FaultKind, FaultSchedule, FaultTag, ScheduleAction};
use gyro::Gyro;
use magnetometer::Magnetometer;
use magnetorquer::MagnetorquerSet;
use reaction_wheel::ReactionWheel;
use star_tracker::StarTracker;

pub use crate::time::SimTime;

/// The devices of the iADCS-100 (paper Tables 1-2), by their configuration/telemetry names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DeviceId {
    Gyro1,
    Gyro2,
    Magnetometer,
    StarTracker,
    MtqX,
    MtqY,
    MtqZ,
    RwX,
    RwY,
    RwZ,
    /// The whole unit: a fault on it goes to every device (e.g. a power cycle).
    Unit,
}

impl DeviceId {
    /// Every single device (not `Unit`).
    pub const DEVICES: [DeviceId; 10] = [
        DeviceId::Gyro1,
        DeviceId::Gyro2,
        DeviceId::Magnetometer,
        DeviceId::StarTracker,
        DeviceId::MtqX,
        DeviceId::MtqY,
        DeviceId::MtqZ,
        DeviceId::RwX,
        DeviceId::RwY,
        DeviceId::RwZ,
    ];

    /// Stable name (configuration key, telemetry column, RNG derivation).
    pub const fn name(self) -> &'static str {
        match self {
            DeviceId::Gyro1 => "gyro1",
            DeviceId::Gyro2 => "gyro2",
            DeviceId::Magnetometer => "magnetometer",
            DeviceId::StarTracker => "star_tracker",
            DeviceId::MtqX => "mtq_x",
            DeviceId::MtqY => "mtq_y",
            DeviceId::MtqZ => "mtq_z",
            DeviceId::RwX => "rw_x",
            DeviceId::RwY => "rw_y",
            DeviceId::RwZ => "rw_z",
            DeviceId::Unit => "unit",
        }
    }

    /// The faults this device accepts (`None` for `Unit`, which forwards to every device
    /// that supports the fault).
    pub fn supported_faults(self) -> Option<FaultFlags> {
        Some(match self {
            DeviceId::Gyro1 | DeviceId::Gyro2 => gyro::SUPPORTED_FAULTS,
            DeviceId::Magnetometer => magnetometer::SUPPORTED_FAULTS,
            DeviceId::StarTracker => star_tracker::SUPPORTED_FAULTS,
            DeviceId::MtqX | DeviceId::MtqY | DeviceId::MtqZ => magnetorquer::SUPPORTED_FAULTS,
            DeviceId::RwX | DeviceId::RwY | DeviceId::RwZ => reaction_wheel::SUPPORTED_FAULTS,
            DeviceId::Unit => return None,
        })
    }
}

/// A configured scalar-first quaternion `[w, x, y, z]` as a unit quaternion (normalised; the
/// configuration validator has checked its norm).
pub fn unit_quaternion_wxyz(q: &[f64; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]))
}

/// Rotation matrix taking A coordinates into a sensor frame mounted at `q_sensor_s`:
/// `v_sensor = R * v_a` with `R = R(q_sensor_s) · R(q_a_s)ᵀ`.
pub fn r_sensor_a(q_sensor_s: &[f64; 4], q_a_s: &UnitQuaternion<f64>) -> Matrix3<f64> {
    (unit_quaternion_wxyz(q_sensor_s) * q_a_s.inverse())
        .to_rotation_matrix()
        .into_inner()
}

/// The error matrix `I + diag(scale factor) + misalignment` of a three-axis sensor.
pub fn error_matrix(
    scale_factor_error_ppm: &[f64; 3],
    misalignment_rad: &[[f64; 3]; 3],
) -> Matrix3<f64> {
    let mut m = Matrix3::identity();
    for i in 0..3 {
        m[(i, i)] += scale_factor_error_ppm[i] * 1e-6;
        for j in 0..3 {
            if i != j {
                m[(i, j)] += misalignment_rad[i][j];
            }
        }
    }
    m
}

/// Building the device set failed.
#[derive(Debug, Error)]
pub enum DeviceError {
    #[error("invalid device configuration: {}", .0.iter().map(|(k, m)| format!("devices.{k}: {m}")).collect::<Vec<_>>().join("; "))]
    Config(Vec<config::ConfigIssue>),
}

/// Every device of the emulated iADCS-100, their fault schedule and live fault routing.
#[derive(Debug, Clone)]
pub struct Devices {
    pub gyro1: Gyro,
    pub gyro2: Gyro,
    pub magnetometer: Magnetometer,
    pub star_tracker: StarTracker,
    pub mtq: MagnetorquerSet,
    /// RW X, Y, Z (index 0, 1, 2).
    pub wheels: [ReactionWheel; 3],
    schedule: FaultSchedule,
    max_extra_latency_s: f64,
}

impl Devices {
    /// Builds every device from a validated configuration, the constant S → A rotation and the
    /// scenario seed.
    pub fn new(
        cfg: &DevicesConfig,
        q_a_s: &UnitQuaternion<f64>,
        scenario_seed: u64,
    ) -> Result<Self, DeviceError> {
        cfg.validate().map_err(DeviceError::Config)?;
        let xl = cfg.max_extra_latency_s;
        Ok(Self {
            gyro1: Gyro::new(DeviceId::Gyro1, &cfg.gyro1, q_a_s, scenario_seed, xl),
            gyro2: Gyro::new(DeviceId::Gyro2, &cfg.gyro2, q_a_s, scenario_seed, xl),
            magnetometer: Magnetometer::new(&cfg.magnetometer, q_a_s, scenario_seed, xl),
            star_tracker: StarTracker::new(&cfg.star_tracker, q_a_s, scenario_seed, xl),
            mtq: MagnetorquerSet::new([&cfg.mtq_x, &cfg.mtq_y, &cfg.mtq_z], q_a_s),
            wheels: [
                ReactionWheel::new(DeviceId::RwX, &cfg.rw_x),
                ReactionWheel::new(DeviceId::RwY, &cfg.rw_y),
                ReactionWheel::new(DeviceId::RwZ, &cfg.rw_z),
            ],
            schedule: FaultSchedule::new(&cfg.faults),
            max_extra_latency_s: xl,
        })
    }

    /// The largest extra latency a fault may add (`devices.max_extra_latency_s`), s.
    pub fn max_extra_latency_s(&self) -> f64 {
        self.max_extra_latency_s
    }

    /// Injects a fault now (live control channel). On `Unit` the fault goes to every device
    /// that supports it (an error only if none does).
    pub fn inject(&mut self, device: DeviceId, kind: FaultKind) -> Result<(), FaultError> {
        if device == DeviceId::Unit {
            let mut any = false;
            for d in DeviceId::DEVICES {
                if d.supported_faults().is_some_and(|f| f.contains(kind.tag())) {
                    self.inject_one(d, kind)?;
                    any = true;
                }
            }
            return if any {
                Ok(())
            } else {
                Err(FaultError::NotSupported {
                    device: device.name(),
                    fault: kind.tag().name(),
                })
            };
        }
        self.inject_one(device, kind)
    }

    fn inject_one(&mut self, device: DeviceId, kind: FaultKind) -> Result<(), FaultError> {
        match device {
            DeviceId::Gyro1 => self.gyro1.inject(kind),
            DeviceId::Gyro2 => self.gyro2.inject(kind),
            DeviceId::Magnetometer => self.magnetometer.inject(kind),
            DeviceId::StarTracker => self.star_tracker.inject(kind),
            DeviceId::MtqX => self.mtq.inject(0, kind),
            DeviceId::MtqY => self.mtq.inject(1, kind),
            DeviceId::MtqZ => self.mtq.inject(2, kind),
            DeviceId::RwX => self.wheels[0].inject(kind),
            DeviceId::RwY => self.wheels[1].inject(kind),
            DeviceId::RwZ => self.wheels[2].inject(kind),
            // `inject` expands Unit into the single devices before calling this.
            DeviceId::Unit => Err(FaultError::NotSupported {
                device: device.name(),
                fault: kind.tag().name(),
            }),
        }
    }

    /// Clears a fault now (live control channel); on `Unit`, on every device.
    pub fn clear(&mut self, device: DeviceId, tag: FaultTag) {
        if device == DeviceId::Unit {
            for d in DeviceId::DEVICES {
                self.clear(d, tag);
            }
            return;
        }
        match device {
            DeviceId::Gyro1 => self.gyro1.clear(tag),
            DeviceId::Gyro2 => self.gyro2.clear(tag),
            DeviceId::Magnetometer => self.magnetometer.clear(tag),
            DeviceId::StarTracker => self.star_tracker.clear(tag),
            DeviceId::MtqX => self.mtq.clear(0, tag),
            DeviceId::MtqY => self.mtq.clear(1, tag),
            DeviceId::MtqZ => self.mtq.clear(2, tag),
            DeviceId::RwX => self.wheels[0].clear(tag),
            DeviceId::RwY => self.wheels[1].clear(tag),
            DeviceId::RwZ => self.wheels[2].clear(tag),
            DeviceId::Unit => {}
        }
    }

    /// Clears every fault of a device (`Unit`: of all devices).
    pub fn clear_all(&mut self, device: DeviceId) {
        for tag in FaultTag::ALL {
            self.clear(device, tag);
        }
    }

    /// The active faults of a device (`Unit`: the union over all devices).
    pub fn active_faults(&self, device: DeviceId) -> FaultFlags {
        match device {
            DeviceId::Gyro1 => self.gyro1.faults(),
            DeviceId::Gyro2 => self.gyro2.faults(),
            DeviceId::Magnetometer => self.magnetometer.faults(),
            DeviceId::StarTracker => self.star_tracker.faults(),
            DeviceId::MtqX => self.mtq.faults(0),
            DeviceId::MtqY => self.mtq.faults(1),
            DeviceId::MtqZ => self.mtq.faults(2),
            DeviceId::RwX => self.wheels[0].faults(),
            DeviceId::RwY => self.wheels[1].faults(),
            DeviceId::RwZ => self.wheels[2].faults(),
            DeviceId::Unit => FaultFlags(
                DeviceId::DEVICES
                    .iter()
                    .fold(0, |acc, d| acc | self.active_faults(*d).0),
            ),
        }
    }

    /// Applies every scheduled injection/clear due at or before `t` (call once per step,
    /// before sampling). Returns how many actions were applied and the first error (a
    /// validated configuration produces none). Allocation-free.
    pub fn apply_schedule(&mut self, t: SimTime) -> (usize, Option<FaultError>) {
        let mut n = 0;
        let mut first_err = None;
        while let Some(action) = self.schedule.pop_due(t) {
            n += 1;
            match action {
                ScheduleAction::Inject(d, k) => {
                    if let Err(e) = self.inject(d, k) {
                        first_err.get_or_insert(e);
                    }
                }
                ScheduleAction::Clear(d, tag) => self.clear(d, tag),
            }
        }
        (n, first_err)
    }
}
