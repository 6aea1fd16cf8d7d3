//! Fault injection: the fault kinds, each device's active-fault state, the schedule from the
//! configuration (inject at `at_s`, clear after `duration_s`) and the wire bit flipper.
//!
//! The same [`FaultKind`] values arrive from two places: the scenario's `[[devices.faults]]`
//! schedule (applied by [`super::Devices::apply_schedule`]) and the live simulator-control
//! channel ([`crate::link::control::FaultControl`] maps its wire faults onto
//! [`super::Devices::inject`] / [`super::Devices::clear`]). A clear removes
//! the fault kind whatever injected it. Every active fault sets a bit of [`FaultFlags`], and every
//! device output carries the flags of the faults active when it was produced, so recorded
//! telemetry shows them.
//!
//! Bit flips are not applied by the devices (they produce SI values, not bytes): a device output
//! carries the active bit error rate, and the link layer flips bits of the frame it encodes with
//! a [`BitFlipper`] (through the link's [`crate::link::BitErrors`] trait): the UART link in [`crate::link::serial::SerialLink::send_with_bit_errors`]
//! (tested over a pty in `tests/serial_pty.rs`); the daemon's UDP and CAN links are to do the
//! same.

use iadcs_protocol::sim::FaultKind as WireKind;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::rng::{DeviceRng, Stream};
use super::{DeviceId, SimTime};
use crate::time::ns_from_s;

/// A fault to inject, with its parameters (SI units, named in each key). In TOML an inline
/// table `{ kind = "<snake_case name>", <parameters> }`; a parameter that the kind does not
/// take is an error.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", try_from = "FaultKindRepr")]
pub enum FaultKind {
    /// Sensor values freeze at the last output; frames keep coming with new timestamps.
    Stuck,
    /// Sensor values stuck at a given value (frames keep coming, flagged valid): rad/s (gyro,
    /// sensor axes), T (magnetometer, sensor axes), or the vector part of the ECI → ST
    /// quaternion (star tracker; scalar part `+√(1 − |v|²)`, so |v| ≤ 1).
    StuckAt { value_si: [f64; 3] },
    /// The whole last frame (values, measurement time, sequence number) is re-sent.
    Frozen,
    /// A constant added to the output: rad/s (gyro, sensor axes), T (magnetometer, sensor
    /// axes), rad (rotation vector of the star-tracker error, ST axes).
    BiasStep { bias_si: [f64; 3] },
    /// Every white-noise standard deviation of the device multiplied by `factor`.
    NoiseScale { factor: f64 },
    /// No frames at all.
    Dropout,
    /// Each frame dropped independently with probability `drop_probability`.
    IntermittentDropout { drop_probability: f64 },
    /// The link layer flips each bit of the device's wire frames with this probability.
    BitFlips { bit_error_rate: f64 },
    /// Frames become available this much later than the configured latency.
    ExtraLatency { latency_s: f64 },
    /// Gyro: every axis reads the range limit (railed output), with the sign of the rate.
    GyroSaturation,
    /// Gyro: the measurement range shrinks to ±`range_radps` (each axis clipped there).
    GyroRangeLimit { range_radps: f64 },
    /// Wheel: the bearing seizes; the rotor stops relative to the body within one step
    /// (mechanical torque, not limited by the motor) and stays locked.
    WheelStuck,
    /// Wheel: the drive holds the rotor at its current speed whatever the command (a stuck
    /// speed loop): no net torque on the rotor, commands accepted but without effect.
    WheelHeld,
    /// Wheel: the motor delivers only `remaining_fraction` (0…1) of its torque.
    TorqueLoss { remaining_fraction: f64 },
    /// Wheel: viscous and Coulomb friction multiplied by `factor`.
    FrictionScale { factor: f64 },
    /// Wheel: the drive electronics reset: motor off and controller cleared while active; after
    /// the clear the wheel stays idle until it is commanded again.
    WheelReset,
    /// Magnetorquer: the driver is stuck on at `level` (−1…1) times the maximum dipole.
    MtqStuckOn { level: f64 },
    /// Magnetorquer: open coil; no current, only the core's residual dipole remains.
    MtqOpen,
    /// Star tracker: lost-in-space acquisition never succeeds (PicSat's failure).
    StNeverAcquires,
    /// Star tracker: tracking is lost; invalid output while active, and after the clear a new
    /// lost-in-space acquisition that takes `reacquire_s` (absent: the configured
    /// `acquisition_time_s`).
    StLosesTrack {
        #[serde(default, skip_serializing_if = "Option::is_none")]
        reacquire_s: Option<f64>,
    },
    /// Star tracker: a valid-flagged but wrong solution, rotated by this rotation vector (rad,
    /// ST axes) from the truth.
    StWrongSolution { rotation_rad: [f64; 3] },
    /// The device is powered off while active and boots (re-initialises) when cleared.
    PowerCycle,
}

/// The flat form a fault is read from: the tag plus every possible parameter; the conversion
/// requires exactly the parameters of the kind (serde's internally tagged enums would let
/// unknown keys through on parameterless kinds).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FaultKindRepr {
    kind: FaultTag,
    value_si: Option<[f64; 3]>,
    range_radps: Option<f64>,
    reacquire_s: Option<f64>,
    bias_si: Option<[f64; 3]>,
    factor: Option<f64>,
    drop_probability: Option<f64>,
    bit_error_rate: Option<f64>,
    latency_s: Option<f64>,
    remaining_fraction: Option<f64>,
    level: Option<f64>,
    rotation_rad: Option<[f64; 3]>,
}

impl TryFrom<FaultKindRepr> for FaultKind {
    type Error = String;

    fn try_from(r: FaultKindRepr) -> Result<Self, String> {
        let present: [(&str, bool); 11] = [
            ("value_si", r.value_si.is_some()),
            ("range_radps", r.range_radps.is_some()),
            ("reacquire_s", r.reacquire_s.is_some()),
            ("bias_si", r.bias_si.is_some()),
            ("factor", r.factor.is_some()),
            ("drop_probability", r.drop_probability.is_some()),
            ("bit_error_rate", r.bit_error_rate.is_some()),
            ("latency_s", r.latency_s.is_some()),
            ("remaining_fraction", r.remaining_fraction.is_some()),
            ("level", r.level.is_some()),
            ("rotation_rad", r.rotation_rad.is_some()),
        ];
        let info = r.kind.info();
        let needs = || format!("fault {} needs `{}`", info.name, info.param.unwrap_or(""));
        let need = |v: Option<f64>| v.ok_or_else(needs);
        let need3 = |v: Option<[f64; 3]>| v.ok_or_else(needs);
        let kind = match r.kind {
            FaultTag::Stuck => FaultKind::Stuck,
            FaultTag::StuckAt => FaultKind::StuckAt {
                value_si: need3(r.value_si)?,
            },
            FaultTag::Frozen => FaultKind::Frozen,
            FaultTag::BiasStep => FaultKind::BiasStep {
                bias_si: need3(r.bias_si)?,
            },
            FaultTag::NoiseScale => FaultKind::NoiseScale {
                factor: need(r.factor)?,
            },
            FaultTag::Dropout => FaultKind::Dropout,
            FaultTag::IntermittentDropout => FaultKind::IntermittentDropout {
                drop_probability: need(r.drop_probability)?,
            },
            FaultTag::BitFlips => FaultKind::BitFlips {
                bit_error_rate: need(r.bit_error_rate)?,
            },
            FaultTag::ExtraLatency => FaultKind::ExtraLatency {
                latency_s: need(r.latency_s)?,
            },
            FaultTag::GyroSaturation => FaultKind::GyroSaturation,
            FaultTag::GyroRangeLimit => FaultKind::GyroRangeLimit {
                range_radps: need(r.range_radps)?,
            },
            FaultTag::WheelHeld => FaultKind::WheelHeld,
            FaultTag::WheelStuck => FaultKind::WheelStuck,
            FaultTag::TorqueLoss => FaultKind::TorqueLoss {
                remaining_fraction: need(r.remaining_fraction)?,
            },
            FaultTag::FrictionScale => FaultKind::FrictionScale {
                factor: need(r.factor)?,
            },
            FaultTag::WheelReset => FaultKind::WheelReset,
            FaultTag::MtqStuckOn => FaultKind::MtqStuckOn {
                level: need(r.level)?,
            },
            FaultTag::MtqOpen => FaultKind::MtqOpen,
            FaultTag::StNeverAcquires => FaultKind::StNeverAcquires,
            FaultTag::StLosesTrack => FaultKind::StLosesTrack {
                reacquire_s: r.reacquire_s,
            },
            FaultTag::StWrongSolution => FaultKind::StWrongSolution {
                rotation_rad: need3(r.rotation_rad)?,
            },
            FaultTag::PowerCycle => FaultKind::PowerCycle,
        };
        for (key, is) in present {
            if is && Some(key) != info.param {
                return Err(format!("fault {} takes no `{key}`", r.kind.name()));
            }
        }
        Ok(kind)
    }
}

/// A fault kind without its parameters (what [`super::Devices::clear`] takes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FaultTag {
    Stuck = 0,
    Frozen = 1,
    BiasStep = 2,
    NoiseScale = 3,
    Dropout = 4,
    IntermittentDropout = 5,
    BitFlips = 6,
    ExtraLatency = 7,
    GyroSaturation = 8,
    WheelStuck = 9,
    TorqueLoss = 10,
    FrictionScale = 11,
    WheelReset = 12,
    MtqStuckOn = 13,
    MtqOpen = 14,
    StNeverAcquires = 15,
    StLosesTrack = 16,
    StWrongSolution = 17,
    PowerCycle = 18,
    StuckAt = 19,
    GyroRangeLimit = 20,
    WheelHeld = 21,
}

impl FaultTag {
    /// Every tag, in discriminant order (the order of [`FAULT_KINDS`]).
    pub const ALL: [FaultTag; 22] = {
        let mut all = [FaultTag::Stuck; 22];
        let mut i = 0;
        while i < FAULT_KINDS.len() {
            all[i] = FAULT_KINDS[i].tag;
            i += 1;
        }
        all
    };

    /// This kind's row of [`FAULT_KINDS`].
    pub const fn info(self) -> &'static FaultKindInfo {
        &FAULT_KINDS[self as usize]
    }

    /// The bit of this fault in [`FaultFlags`].
    pub const fn bit(self) -> u32 {
        1 << (self as u32)
    }

    /// The snake_case name used in the configuration and in telemetry.
    pub const fn name(self) -> &'static str {
        self.info().name
    }
}

/// One fault kind as the three places that name it see it: the model's [`FaultTag`], its
/// configuration name (`kind = "…"` in `[[devices.faults]]`, also written in telemetry) with
/// the one parameter key it takes there, and the simulator-control wire kinds that inject it
/// (protocol SPEC §7; the control channel's typed decode is `link::control::WireFault`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FaultKindInfo {
    pub tag: FaultTag,
    pub name: &'static str,
    /// The configuration key of its parameter (`None`: it takes none).
    pub param: Option<&'static str>,
    /// The wire kinds that decode to it.
    pub wire: &'static [WireKind],
}

const fn row(
    tag: FaultTag,
    name: &'static str,
    param: Option<&'static str>,
    wire: &'static [WireKind],
) -> FaultKindInfo {
    FaultKindInfo {
        tag,
        name,
        param,
        wire,
    }
}

/// The fault-kind table, indexed by the [`FaultTag`] discriminant: the single mapping between
/// wire kind, configuration name and model kind, read by the configuration parser (names,
/// parameter keys) and by the control channel (which model kinds a wire kind may become).
pub const FAULT_KINDS: [FaultKindInfo; 22] = {
    use FaultTag as T;
    use WireKind as W;
    [
        row(T::Stuck, "stuck", None, &[W::StuckOutput]),
        row(T::Frozen, "frozen", None, &[W::FrozenFrame]),
        row(T::BiasStep, "bias_step", Some("bias_si"), &[W::BiasStep]),
        row(
            T::NoiseScale,
            "noise_scale",
            Some("factor"),
            &[W::NoiseScale],
        ),
        row(T::Dropout, "dropout", None, &[W::Dropout]),
        row(
            T::IntermittentDropout,
            "intermittent_dropout",
            Some("drop_probability"),
            &[W::IntermittentDropout],
        ),
        row(
            T::BitFlips,
            "bit_flips",
            Some("bit_error_rate"),
            &[W::BitFlips],
        ),
        row(
            T::ExtraLatency,
            "extra_latency",
            Some("latency_s"),
            &[W::ExtraLatency],
        ),
        row(
            T::GyroSaturation,
            "gyro_saturation",
            None,
            &[W::GyroSaturation],
        ),
        row(T::WheelStuck, "wheel_stuck", None, &[W::WheelStuck]),
        row(
            T::TorqueLoss,
            "torque_loss",
            Some("remaining_fraction"),
            &[W::WheelTorqueLoss],
        ),
        row(
            T::FrictionScale,
            "friction_scale",
            Some("factor"),
            &[W::WheelFrictionScale],
        ),
        row(
            T::WheelReset,
            "wheel_reset",
            None,
            &[W::WheelReset, W::UnitReset],
        ),
        row(
            T::MtqStuckOn,
            "mtq_stuck_on",
            Some("level"),
            &[W::MtqStuckOn],
        ),
        row(T::MtqOpen, "mtq_open", None, &[W::MtqOpen]),
        row(
            T::StNeverAcquires,
            "st_never_acquires",
            None,
            &[W::StNeverAcquires],
        ),
        row(
            T::StLosesTrack,
            "st_loses_track",
            Some("reacquire_s"),
            &[W::StLosesTrack],
        ),
        row(
            T::StWrongSolution,
            "st_wrong_solution",
            Some("rotation_rad"),
            &[W::StWrongSolution],
        ),
        row(T::PowerCycle, "power_cycle", None, &[W::UnitPowerCycle]),
        row(T::StuckAt, "stuck_at", Some("value_si"), &[W::StuckOutput]),
        row(
            T::GyroRangeLimit,
            "gyro_range_limit",
            Some("range_radps"),
            &[W::GyroSaturation],
        ),
        row(T::WheelHeld, "wheel_held", None, &[W::WheelStuck]),
    ]
};

impl FaultKind {
    pub const fn tag(&self) -> FaultTag {
        match self {
            FaultKind::Stuck => FaultTag::Stuck,
            FaultKind::StuckAt { .. } => FaultTag::StuckAt,
            FaultKind::GyroRangeLimit { .. } => FaultTag::GyroRangeLimit,
            FaultKind::WheelHeld => FaultTag::WheelHeld,
            FaultKind::Frozen => FaultTag::Frozen,
            FaultKind::BiasStep { .. } => FaultTag::BiasStep,
            FaultKind::NoiseScale { .. } => FaultTag::NoiseScale,
            FaultKind::Dropout => FaultTag::Dropout,
            FaultKind::IntermittentDropout { .. } => FaultTag::IntermittentDropout,
            FaultKind::BitFlips { .. } => FaultTag::BitFlips,
            FaultKind::ExtraLatency { .. } => FaultTag::ExtraLatency,
            FaultKind::GyroSaturation => FaultTag::GyroSaturation,
            FaultKind::WheelStuck => FaultTag::WheelStuck,
            FaultKind::TorqueLoss { .. } => FaultTag::TorqueLoss,
            FaultKind::FrictionScale { .. } => FaultTag::FrictionScale,
            FaultKind::WheelReset => FaultTag::WheelReset,
            FaultKind::MtqStuckOn { .. } => FaultTag::MtqStuckOn,
            FaultKind::MtqOpen => FaultTag::MtqOpen,
            FaultKind::StNeverAcquires => FaultTag::StNeverAcquires,
            FaultKind::StLosesTrack { .. } => FaultTag::StLosesTrack,
            FaultKind::StWrongSolution { .. } => FaultTag::StWrongSolution,
            FaultKind::PowerCycle => FaultTag::PowerCycle,
        }
    }

    /// Checks the parameters: (key, message) for the first bad one.
    pub fn check(&self, max_extra_latency_s: f64) -> Result<(), (&'static str, String)> {
        let finite3 = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
        match *self {
            FaultKind::BiasStep { bias_si } if !finite3(&bias_si) => {
                Err(("bias_si", "must be finite".into()))
            }
            FaultKind::NoiseScale { factor } if !(factor.is_finite() && factor >= 0.0) => {
                Err(("factor", format!("must be finite and >= 0, got {factor}")))
            }
            FaultKind::IntermittentDropout { drop_probability }
                if !(0.0..=1.0).contains(&drop_probability) =>
            {
                Err((
                    "drop_probability",
                    format!("must be in [0, 1], got {drop_probability}"),
                ))
            }
            FaultKind::BitFlips { bit_error_rate } if !(0.0..=1.0).contains(&bit_error_rate) => {
                Err((
                    "bit_error_rate",
                    format!("must be in [0, 1], got {bit_error_rate}"),
                ))
            }
            FaultKind::ExtraLatency { latency_s }
                if !(latency_s.is_finite() && (0.0..=max_extra_latency_s).contains(&latency_s)) =>
            {
                Err((
                    "latency_s",
                    format!(
                        "must be in [0, devices.max_extra_latency_s = {max_extra_latency_s}], got {latency_s}"
                    ),
                ))
            }
            FaultKind::TorqueLoss { remaining_fraction }
                if !(0.0..=1.0).contains(&remaining_fraction) =>
            {
                Err((
                    "remaining_fraction",
                    format!("must be in [0, 1], got {remaining_fraction}"),
                ))
            }
            FaultKind::FrictionScale { factor } if !(factor.is_finite() && factor >= 0.0) => {
                Err(("factor", format!("must be finite and >= 0, got {factor}")))
            }
            FaultKind::MtqStuckOn { level } if !(-1.0..=1.0).contains(&level) => {
                Err(("level", format!("must be in [-1, 1], got {level}")))
            }
            FaultKind::StWrongSolution { rotation_rad } if !finite3(&rotation_rad) => {
                Err(("rotation_rad", "must be finite".into()))
            }
            FaultKind::StuckAt { value_si } if !finite3(&value_si) => {
                Err(("value_si", "must be finite".into()))
            }
            FaultKind::GyroRangeLimit { range_radps }
                if !(range_radps.is_finite() && range_radps > 0.0) =>
            {
                Err((
                    "range_radps",
                    format!("must be finite and > 0, got {range_radps}"),
                ))
            }
            FaultKind::StLosesTrack {
                reacquire_s: Some(r),
            } if !(r.is_finite() && r >= 0.0) => Err((
                "reacquire_s",
                format!("must be finite and >= 0, got {r}"),
            )),
            _ => Ok(()),
        }
    }
}

/// The set of active faults of a device, one bit per [`FaultTag`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct FaultFlags(pub u32);

impl FaultFlags {
    pub const NONE: FaultFlags = FaultFlags(0);

    pub const fn of(tags: &[FaultTag]) -> FaultFlags {
        let mut bits = 0;
        let mut i = 0;
        while i < tags.len() {
            bits |= tags[i].bit();
            i += 1;
        }
        FaultFlags(bits)
    }
    pub const fn contains(self, tag: FaultTag) -> bool {
        self.0 & tag.bit() != 0
    }
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    pub fn insert(&mut self, tag: FaultTag) {
        self.0 |= tag.bit();
    }
    pub fn remove(&mut self, tag: FaultTag) {
        self.0 &= !tag.bit();
    }
    /// The active tags, in [`FaultTag::ALL`] order.
    pub fn tags(self) -> impl Iterator<Item = FaultTag> {
        FaultTag::ALL.into_iter().filter(move |t| self.contains(*t))
    }
}

/// Faults every sensor (gyro, magnetometer, star tracker) accepts.
pub const SENSOR_FAULTS: FaultFlags = FaultFlags::of(&[
    FaultTag::Stuck,
    FaultTag::StuckAt,
    FaultTag::Frozen,
    FaultTag::BiasStep,
    FaultTag::NoiseScale,
    FaultTag::Dropout,
    FaultTag::IntermittentDropout,
    FaultTag::BitFlips,
    FaultTag::ExtraLatency,
    FaultTag::PowerCycle,
]);

/// Errors of live fault injection.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FaultError {
    #[error("device {device} does not support fault {fault}")]
    NotSupported {
        device: &'static str,
        fault: &'static str,
    },
    #[error("fault {fault} on {device}: {key} {message}")]
    InvalidParameter {
        device: &'static str,
        fault: &'static str,
        key: &'static str,
        message: String,
    },
}

/// A device's active faults and their parameters. Allocation-free; devices own one each.
#[derive(Debug, Clone)]
pub struct FaultState {
    supported: FaultFlags,
    flags: FaultFlags,
    /// Constant added to the output (bias step), device units.
    pub bias_step: Vector3<f64>,
    /// Multiplier of every white-noise σ (1 when no noise fault).
    pub noise_factor: f64,
    pub drop_probability: f64,
    pub bit_error_rate: f64,
    pub extra_latency_ns: i64,
    pub torque_fraction: f64,
    pub friction_factor: f64,
    pub mtq_level: f64,
    pub st_rotation_rad: Vector3<f64>,
    /// Stuck-at value (device units, see [`FaultKind::StuckAt`]).
    pub stuck_value: Vector3<f64>,
    /// Reduced gyro range, rad/s (`f64::INFINITY` when no range fault).
    pub gyro_range_radps: f64,
    /// Re-acquisition time after a loss of track, ns (`None`: as configured).
    pub st_reacquire_ns: Option<i64>,
}

impl FaultState {
    pub fn new(supported: FaultFlags) -> Self {
        Self {
            supported,
            flags: FaultFlags::NONE,
            bias_step: Vector3::zeros(),
            noise_factor: 1.0,
            drop_probability: 0.0,
            bit_error_rate: 0.0,
            extra_latency_ns: 0,
            torque_fraction: 1.0,
            friction_factor: 1.0,
            mtq_level: 0.0,
            st_rotation_rad: Vector3::zeros(),
            stuck_value: Vector3::zeros(),
            gyro_range_radps: f64::INFINITY,
            st_reacquire_ns: None,
        }
    }

    pub fn flags(&self) -> FaultFlags {
        self.flags
    }
    pub fn supported(&self) -> FaultFlags {
        self.supported
    }
    pub fn active(&self, tag: FaultTag) -> bool {
        self.flags.contains(tag)
    }

    /// Activates `kind` (re-injecting an active kind replaces its parameters). Returns whether
    /// it was inactive before (a rising edge).
    pub fn inject(
        &mut self,
        device: DeviceId,
        kind: FaultKind,
        max_extra_latency_s: f64,
    ) -> Result<bool, FaultError> {
        let tag = kind.tag();
        if !self.supported.contains(tag) {
            return Err(FaultError::NotSupported {
                device: device.name(),
                fault: tag.name(),
            });
        }
        kind.check(max_extra_latency_s)
            .map_err(|(key, message)| FaultError::InvalidParameter {
                device: device.name(),
                fault: tag.name(),
                key,
                message,
            })?;
        match kind {
            FaultKind::BiasStep { bias_si } => self.bias_step = Vector3::from(bias_si),
            FaultKind::NoiseScale { factor } => self.noise_factor = factor,
            FaultKind::IntermittentDropout { drop_probability } => {
                self.drop_probability = drop_probability
            }
            FaultKind::BitFlips { bit_error_rate } => self.bit_error_rate = bit_error_rate,
            FaultKind::ExtraLatency { latency_s } => self.extra_latency_ns = ns_from_s(latency_s),
            FaultKind::TorqueLoss { remaining_fraction } => {
                self.torque_fraction = remaining_fraction
            }
            FaultKind::FrictionScale { factor } => self.friction_factor = factor,
            FaultKind::MtqStuckOn { level } => self.mtq_level = level,
            FaultKind::StWrongSolution { rotation_rad } => {
                self.st_rotation_rad = Vector3::from(rotation_rad)
            }
            FaultKind::StuckAt { value_si } => self.stuck_value = Vector3::from(value_si),
            FaultKind::GyroRangeLimit { range_radps } => self.gyro_range_radps = range_radps,
            FaultKind::StLosesTrack { reacquire_s } => {
                self.st_reacquire_ns = reacquire_s.map(ns_from_s)
            }
            _ => {}
        }
        let rising = !self.flags.contains(tag);
        self.flags.insert(tag);
        Ok(rising)
    }

    /// Deactivates `tag` and resets its parameter. Returns whether it was active (a falling
    /// edge). Clearing an unsupported or inactive fault is not an error.
    pub fn clear(&mut self, tag: FaultTag) -> bool {
        let was = self.flags.contains(tag);
        self.flags.remove(tag);
        match tag {
            FaultTag::BiasStep => self.bias_step = Vector3::zeros(),
            FaultTag::NoiseScale => self.noise_factor = 1.0,
            FaultTag::IntermittentDropout => self.drop_probability = 0.0,
            FaultTag::BitFlips => self.bit_error_rate = 0.0,
            FaultTag::ExtraLatency => self.extra_latency_ns = 0,
            FaultTag::TorqueLoss => self.torque_fraction = 1.0,
            FaultTag::FrictionScale => self.friction_factor = 1.0,
            FaultTag::MtqStuckOn => self.mtq_level = 0.0,
            FaultTag::StWrongSolution => self.st_rotation_rad = Vector3::zeros(),
            FaultTag::StuckAt => self.stuck_value = Vector3::zeros(),
            FaultTag::GyroRangeLimit => self.gyro_range_radps = f64::INFINITY,
            // `st_reacquire_ns` outlives the clear: the star tracker reads it when the
            // re-acquisition starts (StarTracker::clear takes it).
            _ => {}
        }
        was
    }
}

/// One entry of the configured fault schedule (`[[devices.faults]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduledFault {
    /// Device name: gyro1, gyro2, magnetometer, star_tracker, mtq_x/y/z, rw_x/y/z, or unit
    /// (every device of the iADCS-100 at once).
    pub device: DeviceId,
    /// Injection time, s since the scenario epoch.
    pub at_s: f64,
    /// How long the fault stays active, s; absent = until the end of the run.
    #[serde(default)]
    pub duration_s: Option<f64>,
    /// The fault and its parameters, e.g. `{ kind = "bias_step", bias_si = [1e-3, 0, 0] }`.
    pub fault: FaultKind,
}

/// What the schedule asks for at a given time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ScheduleAction {
    Inject(DeviceId, FaultKind),
    Clear(DeviceId, FaultTag),
}

/// The configured schedule as a time-ordered list of actions (built once; stepping through it
/// does not allocate). At equal times clears come before injections.
#[derive(Debug, Clone, Default)]
pub struct FaultSchedule {
    events: Vec<(i64, ScheduleAction)>,
    next: usize,
}

impl FaultSchedule {
    pub fn new(entries: &[ScheduledFault]) -> Self {
        let mut keyed: Vec<(i64, u8, usize, ScheduleAction)> = Vec::new();
        for (i, e) in entries.iter().enumerate() {
            let t0 = ns_from_s(e.at_s);
            keyed.push((t0, 1, i, ScheduleAction::Inject(e.device, e.fault)));
            if let Some(d) = e.duration_s {
                keyed.push((
                    t0.saturating_add(ns_from_s(d)),
                    0,
                    i,
                    ScheduleAction::Clear(e.device, e.fault.tag()),
                ));
            }
        }
        keyed.sort_by_key(|k| (k.0, k.1, k.2));
        Self {
            events: keyed.into_iter().map(|k| (k.0, k.3)).collect(),
            next: 0,
        }
    }

    /// The next action due at or before `t`, if any (call until `None`).
    pub fn pop_due(&mut self, t: SimTime) -> Option<ScheduleAction> {
        let (te, action) = *self.events.get(self.next)?;
        if te <= t.as_ns() {
            self.next += 1;
            Some(action)
        } else {
            None
        }
    }

    /// Number of actions not yet applied.
    pub fn remaining(&self) -> usize {
        self.events.len() - self.next
    }
}

/// Flips bits of encoded frames with a given bit error rate, from its own seeded stream.
#[derive(Debug, Clone)]
pub struct BitFlipper {
    rng: DeviceRng,
}

impl BitFlipper {
    /// The wire-bit-flip stream of `device` in the scenario seeded `scenario_seed`.
    pub fn new(scenario_seed: u64, device: DeviceId) -> Self {
        Self {
            rng: DeviceRng::for_device(scenario_seed, device.name(), Stream::Wire),
        }
    }

    /// Flips each bit of `buf` independently with probability `bit_error_rate`; returns the
    /// number of bits flipped. Gaps between flips are drawn from the geometric distribution, so
    /// the cost is proportional to the number of flips, not of bits.
    pub fn apply(&mut self, buf: &mut [u8], bit_error_rate: f64) -> u32 {
        let nbits = buf.len() as u64 * 8;
        if bit_error_rate.is_nan() || bit_error_rate <= 0.0 || nbits == 0 {
            return 0;
        }
        if bit_error_rate >= 1.0 {
            for b in buf.iter_mut() {
                *b = !*b;
            }
            return nbits as u32;
        }
        let log_q = (-bit_error_rate).ln_1p();
        let mut pos: u64 = 0;
        let mut flips = 0u32;
        loop {
            // Number of unflipped bits before the next flip: floor(ln U / ln(1 - p)).
            let gap = (self.rng.uniform_open().ln() / log_q).floor();
            if gap >= (nbits - pos) as f64 {
                break;
            }
            pos += gap as u64;
            buf[(pos / 8) as usize] ^= 1 << (pos % 8);
            flips += 1;
            pos += 1;
            if pos >= nbits {
                break;
            }
        }
        flips
    }
}

impl crate::link::BitErrors for BitFlipper {
    fn flip_bits(&mut self, buf: &mut [u8], bit_error_rate: f64) -> u32 {
        self.apply(buf, bit_error_rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fault_table_is_indexed_by_tag_and_names_match_serde() {
        #[derive(Deserialize)]
        struct T {
            kind: FaultTag,
        }
        for (i, info) in FAULT_KINDS.iter().enumerate() {
            assert_eq!(info.tag as usize, i, "{}", info.name);
            assert_eq!(FaultTag::ALL[i], info.tag);
            let t: T = toml::from_str(&format!("kind = \"{}\"", info.name))
                .unwrap_or_else(|e| panic!("{}: {e}", info.name));
            assert_eq!(t.kind, info.tag);
            assert!(!info.wire.is_empty(), "{} has no wire kind", info.name);
        }
    }

    #[test]
    fn tags_have_distinct_bits_and_names() {
        let mut all = 0u32;
        for t in FaultTag::ALL {
            assert_eq!(all & t.bit(), 0);
            all |= t.bit();
        }
        let names: std::collections::HashSet<_> = FaultTag::ALL.iter().map(|t| t.name()).collect();
        assert_eq!(names.len(), FaultTag::ALL.len());
    }

    #[test]
    fn schedule_orders_clear_before_inject() {
        let e = |at: f64, d: Option<f64>, f: FaultKind| ScheduledFault {
            device: DeviceId::Gyro1,
            at_s: at,
            duration_s: d,
            fault: f,
        };
        let mut s = FaultSchedule::new(&[
            e(2.0, None, FaultKind::NoiseScale { factor: 3.0 }),
            e(1.0, Some(1.0), FaultKind::NoiseScale { factor: 2.0 }),
        ]);
        assert_eq!(s.pop_due(SimTime::from_ns(500_000_000)), None);
        assert!(matches!(
            s.pop_due(SimTime::from_ns(1_000_000_000)),
            Some(ScheduleAction::Inject(
                _,
                FaultKind::NoiseScale { factor: 2.0 }
            ))
        ));
        assert_eq!(s.pop_due(SimTime::from_ns(1_999_999_999)), None);
        assert!(matches!(
            s.pop_due(SimTime::from_ns(2_000_000_000)),
            Some(ScheduleAction::Clear(_, FaultTag::NoiseScale))
        ));
        assert!(matches!(
            s.pop_due(SimTime::from_ns(2_000_000_000)),
            Some(ScheduleAction::Inject(
                _,
                FaultKind::NoiseScale { factor: 3.0 }
            ))
        ));
        assert_eq!(s.remaining(), 0);
    }

    #[test]
    fn bit_flipper_rate_matches() {
        let mut f = BitFlipper::new(3, DeviceId::StarTracker);
        let mut buf = [0u8; 1000];
        let mut flips = 0u64;
        for _ in 0..100 {
            flips += u64::from(f.apply(&mut buf, 1e-3));
        }
        // 800 000 bits at p = 1e-3: mean 800, sd 28.
        assert!((flips as f64 - 800.0).abs() < 150.0, "flips {flips}");
        let ones: u32 = buf.iter().map(|b| b.count_ones()).sum();
        assert!(ones > 0 && ones as u64 <= flips);
        let mut b2 = [0u8; 4];
        assert_eq!(f.apply(&mut b2, 0.0), 0);
        assert_eq!(b2, [0; 4]);
        assert_eq!(f.apply(&mut b2, 1.0), 32);
        assert_eq!(b2, [0xff; 4]);
    }
}
