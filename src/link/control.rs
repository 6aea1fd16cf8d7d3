//! Live fault injection through the simulator-control channel: the `InjectFault` /
//! `ClearFault` messages of `iadcs_protocol::sim` (protocol SPEC §7) mapped onto
//! [`Devices::inject`] / [`Devices::clear`]. The daemon that owns the control UDP socket decodes
//! a datagram and calls [`FaultControl::handle`] from the step thread between steps; the reply
//! it returns (a handle, an acknowledgement or an error reply) goes back on the socket.
//!
//! # Mapping (SPEC §7 table → [`FaultKind`])
//! Devices: `Gyro` 0/1 → gyro1/gyro2, `Magnetometer` 0, `StarTracker` 0, `ReactionWheel`
//! 0/1/2 → rw_x/y/z, `Magnetorquer` 0/1/2 → mtq_x/y/z, `Unit` 0 → every device that supports
//! the fault. `Accelerometer` and `SunSensor` are not emulated: [`ControlError::UnknownDevice`].
//!
//! | Wire kind | Devices fault | Parameters (f32 on the wire) |
//! |---|---|---|
//! | `StuckOutput` | `stuck` (p3 = 1) or `stuck_at` (p3 = 0) | p0…p2 in wire units: gyro mdeg/s, magnetometer µT, star tracker the quaternion's vector part (q0 = +√(1−\|v\|²)) |
//! | `FrozenFrame` | `frozen` | — |
//! | `BiasStep` | `bias_step` | p0…p2 SI (rad/s, T, rad) |
//! | `NoiseScale` | `noise_scale` | p0 = k ≥ 0 |
//! | `Dropout` | `dropout` | — |
//! | `IntermittentDropout` | `intermittent_dropout` | p0 ∈ [0, 1] |
//! | `BitFlips` | `bit_flips` | p0 = probability per byte ∈ [0, 1], applied per bit as 1 − (1 − p0)^(1/8) |
//! | `ExtraLatency` | `extra_latency` | p0 ∈ [0, `devices.max_extra_latency_s`] s |
//! | `GyroSaturation` | `gyro_range_limit` (p0 > 0) or `gyro_saturation` (p0 = 0: railed at the configured range) | p0 = new limit, rad/s |
//! | `WheelStuck` | `wheel_held` (p0 = 0, SPEC's "speed held") or `wheel_stuck` (p0 = 1: seized bearing, an addition) | |
//! | `WheelTorqueLoss` | `torque_loss` with remaining fraction 1 − p0 | p0 = fraction lost ∈ [0, 1] |
//! | `WheelFrictionScale` | `friction_scale` | p0 = k ≥ 0 |
//! | `WheelReset` | `wheel_reset` | — |
//! | `MtqStuckOn` | `mtq_stuck_on` with level p0 / m_max | p0 = dipole, \|p0\| ≤ the rod's maximum, A·m² |
//! | `MtqOpen` | `mtq_open` | — |
//! | `StNeverAcquires` | `st_never_acquires` | — |
//! | `StLosesTrack` | `st_loses_track` (lost for the fault's duration, then a re-acquisition taking p0 s) | p0 ≥ 0 s, 0 = the configured acquisition time |
//! | `StWrongSolution` | `st_wrong_solution` with rotation vector p0 · (p1, p2, p3)/\|·\| | p0 = angle, rad; axis non-zero unless p0 = 0 |
//! | `UnitReset` | `wheel_reset` on every wheel (the devices' part of a software reset; the register defaults belong to the unit emulation) | — |
//! | `UnitPowerCycle` | `power_cycle` (on `Unit`, or on one device) | p0 = time off, s (0: the duration; both given must agree) |
//!
//! On `Unit` only the kinds that make sense for the whole unit are accepted: `Dropout`,
//! `IntermittentDropout`, `BitFlips`, `ExtraLatency`, `UnitReset`, `UnitPowerCycle`; a kind
//! the addressed device does not model (e.g. `Dropout` on a wheel) is
//! [`ControlError::NotApplicable`].
//!
//! # Timing and handles
//! A fault starts at `start_ns` (0 or a past time: now) and lasts `duration_ns` (0: until
//! cleared); [`FaultControl::tick`] (once per step, before the devices sample) starts pending
//! faults and ends expired ones; a fault is active for at least one step. Each accepted
//! `InjectFault` returns a handle (1…0xFFFE) for `ClearFault`; `ClearFault(0xFFFF)` clears every
//! fault of every device, whatever injected it (the configured schedule too). A clear removes
//! the fault *kind* from its device (the devices keep one slot per kind; re-injecting a kind
//! replaces its parameters).
//!
//! # Errors
//! Every refusal is a [`ControlError`], whose [`ControlError::reply`] is the channel's
//! [`ErrorReply`]: `OutOfRange` with the byte offset of the offending `FaultSpec` field
//! (device 0, index 1, kind 2, start 3, duration 11, p0…p3 at 19, 23, 27, 31) or of the handle
//! (0), `Busy` when the table of live faults is full. Nothing here allocates (the step thread
//! calls it).

use iadcs_protocol::sim::{
    self, Command, DeviceKind, FaultHandle, FaultKind as WireKind, FaultSpec, Op, Response,
    ALL_FAULTS,
};
use iadcs_protocol::{ErrorCode, ErrorReply};
use thiserror::Error;

use crate::devices::faults::FaultKind;
use crate::devices::{DeviceId, Devices, SimTime};
use crate::time::ns_from_s;

/// Live faults held at once (each `InjectFault` that has not ended holds one slot).
pub const MAX_LIVE_FAULTS: usize = 32;

/// Byte offsets of the [`FaultSpec`] fields (SPEC §6.2), the `detail` of an `OutOfRange` reply.
pub mod offset {
    pub const DEVICE: u16 = 0;
    pub const INDEX: u16 = 1;
    pub const KIND: u16 = 2;
    pub const START: u16 = 3;
    pub const DURATION: u16 = 11;
    /// `params[i]` is at `PARAMS + 4 i`.
    pub const PARAMS: u16 = 19;
    /// The handle of a `ClearFault`.
    pub const HANDLE: u16 = 0;
}

/// Why a fault message was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum ControlError {
    #[error("device class {0:?} is not emulated")]
    UnknownDevice(DeviceKind),
    #[error("{device:?} has no index {index}")]
    UnknownIndex { device: DeviceKind, index: u8 },
    #[error("fault {kind:?} does not apply to {device}")]
    NotApplicable {
        device: &'static str,
        kind: WireKind,
    },
    #[error("fault {kind:?}: parameter p{param} {reason}")]
    BadParameter {
        kind: WireKind,
        param: u8,
        reason: &'static str,
    },
    #[error("fault timing: {reason}")]
    BadTime { field: u16, reason: &'static str },
    #[error("no live fault with handle {0}")]
    UnknownHandle(u16),
    #[error("{MAX_LIVE_FAULTS} live faults already: clear one first")]
    TableFull,
}

impl ControlError {
    /// The error reply the control channel sends for this refusal.
    pub fn reply(&self) -> ErrorReply {
        let out = |d| ErrorReply::new(ErrorCode::OutOfRange, d);
        match *self {
            ControlError::UnknownDevice(_) => out(offset::DEVICE),
            ControlError::UnknownIndex { .. } => out(offset::INDEX),
            ControlError::NotApplicable { .. } => out(offset::KIND),
            ControlError::BadParameter { param, .. } => out(offset::PARAMS + 4 * u16::from(param)),
            ControlError::BadTime { field, .. } => out(field),
            ControlError::UnknownHandle(_) => out(offset::HANDLE),
            ControlError::TableFull => ErrorReply::new(ErrorCode::Busy, 0),
        }
    }
}

/// A wire fault translated for the devices: where, what, and (for a power cycle with its own
/// off time) how long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MappedFault {
    pub device: DeviceId,
    pub kind: FaultKind,
    /// A duration the fault itself carries (`UnitPowerCycle` p0), ns.
    pub own_duration_ns: Option<i64>,
}

/// The device a (class, index) names.
pub fn device_id(device: DeviceKind, index: u8) -> Result<DeviceId, ControlError> {
    let bad = Err(ControlError::UnknownIndex { device, index });
    Ok(match (device, index) {
        (DeviceKind::Gyro, 0) => DeviceId::Gyro1,
        (DeviceKind::Gyro, 1) => DeviceId::Gyro2,
        (DeviceKind::Magnetometer, 0) => DeviceId::Magnetometer,
        (DeviceKind::StarTracker, 0) => DeviceId::StarTracker,
        (DeviceKind::ReactionWheel, 0) => DeviceId::RwX,
        (DeviceKind::ReactionWheel, 1) => DeviceId::RwY,
        (DeviceKind::ReactionWheel, 2) => DeviceId::RwZ,
        (DeviceKind::Magnetorquer, 0) => DeviceId::MtqX,
        (DeviceKind::Magnetorquer, 1) => DeviceId::MtqY,
        (DeviceKind::Magnetorquer, 2) => DeviceId::MtqZ,
        (DeviceKind::Unit, 0) => DeviceId::Unit,
        (DeviceKind::Accelerometer | DeviceKind::SunSensor, _) => {
            return Err(ControlError::UnknownDevice(device))
        }
        _ => return bad,
    })
}

/// mdeg/s → rad/s.
const MDEGPS_RADPS: f64 = 1e-3 * std::f64::consts::PI / 180.0;
/// µT → T.
const UT_T: f64 = 1e-6;

/// A wire fault's kind with its parameters named (SPEC §7): the one place that reads
/// [`FaultSpec::params`] by position. Values are as sent (f32 widened to f64), not yet checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WireFault {
    /// p0…p2 the value in wire units; p3 = 1: stuck at the last output, 0: at the value.
    StuckOutput {
        value_wire: [f64; 3],
        at_last: f64,
    },
    FrozenFrame,
    /// p0…p2, SI.
    BiasStep {
        bias_si: [f64; 3],
    },
    NoiseScale {
        factor: f64,
    },
    Dropout,
    IntermittentDropout {
        drop_probability: f64,
    },
    /// p0 = probability per byte.
    BitFlips {
        byte_error_rate: f64,
    },
    ExtraLatency {
        latency_s: f64,
    },
    /// p0 = new limit (0: railed at the configured range).
    GyroSaturation {
        range_radps: f64,
    },
    /// p0 = 0: speed held, 1: seized bearing.
    WheelStuck {
        seized: f64,
    },
    WheelTorqueLoss {
        fraction_lost: f64,
    },
    WheelFrictionScale {
        factor: f64,
    },
    WheelReset,
    MtqStuckOn {
        dipole_am2: f64,
    },
    MtqOpen,
    StNeverAcquires,
    /// p0 = re-acquisition time (0: the configured one).
    StLosesTrack {
        reacquire_s: f64,
    },
    /// p0 = angle, p1…p3 = axis.
    StWrongSolution {
        angle_rad: f64,
        axis: [f64; 3],
    },
    UnitReset,
    /// p0 = time off (0: the fault's duration).
    UnitPowerCycle {
        off_s: f64,
    },
}

/// Which wire parameter a field was read from (its `OutOfRange` offset is `PARAMS + 4 p`).
mod param {
    pub const P0: u8 = 0;
    pub const P1: u8 = 1;
    pub const P3: u8 = 3;
}

impl WireFault {
    /// Names the parameters of `spec` by its kind.
    pub fn decode(spec: &FaultSpec) -> WireFault {
        let [p0, p1, p2, p3] = spec.params.map(f64::from);
        match spec.kind {
            WireKind::StuckOutput => WireFault::StuckOutput {
                value_wire: [p0, p1, p2],
                at_last: p3,
            },
            WireKind::FrozenFrame => WireFault::FrozenFrame,
            WireKind::BiasStep => WireFault::BiasStep {
                bias_si: [p0, p1, p2],
            },
            WireKind::NoiseScale => WireFault::NoiseScale { factor: p0 },
            WireKind::Dropout => WireFault::Dropout,
            WireKind::IntermittentDropout => WireFault::IntermittentDropout {
                drop_probability: p0,
            },
            WireKind::BitFlips => WireFault::BitFlips {
                byte_error_rate: p0,
            },
            WireKind::ExtraLatency => WireFault::ExtraLatency { latency_s: p0 },
            WireKind::GyroSaturation => WireFault::GyroSaturation { range_radps: p0 },
            WireKind::WheelStuck => WireFault::WheelStuck { seized: p0 },
            WireKind::WheelTorqueLoss => WireFault::WheelTorqueLoss { fraction_lost: p0 },
            WireKind::WheelFrictionScale => WireFault::WheelFrictionScale { factor: p0 },
            WireKind::WheelReset => WireFault::WheelReset,
            WireKind::MtqStuckOn => WireFault::MtqStuckOn { dipole_am2: p0 },
            WireKind::MtqOpen => WireFault::MtqOpen,
            WireKind::StNeverAcquires => WireFault::StNeverAcquires,
            WireKind::StLosesTrack => WireFault::StLosesTrack { reacquire_s: p0 },
            WireKind::StWrongSolution => WireFault::StWrongSolution {
                angle_rad: p0,
                axis: [p1, p2, p3],
            },
            WireKind::UnitReset => WireFault::UnitReset,
            WireKind::UnitPowerCycle => WireFault::UnitPowerCycle { off_s: p0 },
        }
    }

    /// Whether the kind makes sense for the whole unit (`Unit` 0).
    pub fn applies_to_unit(&self) -> bool {
        matches!(
            self,
            WireFault::Dropout
                | WireFault::IntermittentDropout { .. }
                | WireFault::BitFlips { .. }
                | WireFault::ExtraLatency { .. }
                | WireFault::UnitReset
                | WireFault::UnitPowerCycle { .. }
        )
    }
}

/// Translates a fault spec (without its timing) into a devices fault, checking every
/// parameter. `devices` supplies the limits the parameters are checked against (the rods'
/// maximum dipoles, `max_extra_latency_s`).
pub fn map_fault(spec: &FaultSpec, devices: &Devices) -> Result<MappedFault, ControlError> {
    use param::{P0, P1, P3};
    let device = device_id(spec.device, spec.index)?;
    let kind = spec.kind;
    let wire = WireFault::decode(spec);
    let bad = |param: u8, reason: &'static str| ControlError::BadParameter {
        kind,
        param,
        reason,
    };
    let not_applicable = ControlError::NotApplicable {
        device: device.name(),
        kind,
    };
    let unit = device == DeviceId::Unit;
    if unit && !wire.applies_to_unit() {
        return Err(not_applicable);
    }
    let unit_interval = |x: f64, i: u8| {
        if (0.0..=1.0).contains(&x) {
            Ok(x)
        } else {
            Err(bad(i, "must be in [0, 1]"))
        }
    };
    let non_negative = |x: f64, i: u8| {
        if x >= 0.0 {
            Ok(x)
        } else {
            Err(bad(i, "must be >= 0"))
        }
    };
    let mut own_duration_ns = None;
    let fk = match wire {
        WireFault::StuckOutput {
            value_wire,
            at_last,
        } => match at_last {
            1.0 => FaultKind::Stuck,
            0.0 => {
                let v = value_wire;
                let value_si = match device {
                    DeviceId::Gyro1 | DeviceId::Gyro2 => v.map(|x| x * MDEGPS_RADPS),
                    DeviceId::Magnetometer => v.map(|x| x * UT_T),
                    DeviceId::StarTracker => {
                        if v.iter().map(|x| x * x).sum::<f64>() > 1.0 + 1e-6 {
                            return Err(bad(P0, "quaternion vector part must have norm <= 1"));
                        }
                        v
                    }
                    _ => return Err(not_applicable),
                };
                FaultKind::StuckAt { value_si }
            }
            _ => {
                return Err(bad(
                    P3,
                    "must be 0 (stuck at p0..p2) or 1 (stuck at the last output)",
                ))
            }
        },
        WireFault::FrozenFrame => FaultKind::Frozen,
        WireFault::BiasStep { bias_si } => FaultKind::BiasStep { bias_si },
        WireFault::NoiseScale { factor } => FaultKind::NoiseScale {
            factor: non_negative(factor, P0)?,
        },
        WireFault::Dropout => FaultKind::Dropout,
        WireFault::IntermittentDropout { drop_probability } => FaultKind::IntermittentDropout {
            drop_probability: unit_interval(drop_probability, P0)?,
        },
        WireFault::BitFlips { byte_error_rate } => {
            let per_byte = unit_interval(byte_error_rate, P0)?;
            FaultKind::BitFlips {
                // P(byte hit) = 1 − (1 − p_bit)^8 for independent bit errors.
                bit_error_rate: 1.0 - (1.0 - per_byte).powf(0.125),
            }
        }
        WireFault::ExtraLatency { latency_s } => {
            let max = devices.max_extra_latency_s();
            if !(0.0..=max).contains(&latency_s) {
                return Err(bad(P0, "must be in [0, devices.max_extra_latency_s]"));
            }
            FaultKind::ExtraLatency { latency_s }
        }
        WireFault::GyroSaturation { range_radps } => {
            let range_radps = non_negative(range_radps, P0)?;
            if range_radps == 0.0 {
                FaultKind::GyroSaturation
            } else {
                FaultKind::GyroRangeLimit { range_radps }
            }
        }
        WireFault::WheelStuck { seized } => match seized {
            0.0 => FaultKind::WheelHeld,
            1.0 => FaultKind::WheelStuck,
            _ => return Err(bad(P0, "must be 0 (speed held) or 1 (seized bearing)")),
        },
        WireFault::WheelTorqueLoss { fraction_lost } => FaultKind::TorqueLoss {
            remaining_fraction: 1.0 - unit_interval(fraction_lost, P0)?,
        },
        WireFault::WheelFrictionScale { factor } => FaultKind::FrictionScale {
            factor: non_negative(factor, P0)?,
        },
        WireFault::WheelReset => FaultKind::WheelReset,
        WireFault::MtqStuckOn { dipole_am2 } => {
            let rod = match device {
                DeviceId::MtqX => 0,
                DeviceId::MtqY => 1,
                DeviceId::MtqZ => 2,
                _ => return Err(not_applicable),
            };
            let m_max = devices.mtq.rods()[rod].max_dipole_am2();
            // f32 on the wire: 0.2 arrives as 0.2000000030 (relative 1.5e-8).
            if dipole_am2.abs() > m_max * (1.0 + 1e-6) {
                return Err(bad(P0, "exceeds the rod's maximum dipole"));
            }
            FaultKind::MtqStuckOn {
                level: (dipole_am2 / m_max).clamp(-1.0, 1.0),
            }
        }
        WireFault::MtqOpen => FaultKind::MtqOpen,
        WireFault::StNeverAcquires => FaultKind::StNeverAcquires,
        WireFault::StLosesTrack { reacquire_s } => {
            let r = non_negative(reacquire_s, P0)?;
            FaultKind::StLosesTrack {
                reacquire_s: (r > 0.0).then_some(r),
            }
        }
        WireFault::StWrongSolution { angle_rad, axis } => {
            let n = axis.iter().map(|x| x * x).sum::<f64>().sqrt();
            let rotation_rad = if angle_rad == 0.0 {
                [0.0; 3]
            } else if n > 0.0 {
                axis.map(|x| angle_rad * x / n)
            } else {
                return Err(bad(P1, "the axis p1..p3 must be non-zero"));
            };
            FaultKind::StWrongSolution { rotation_rad }
        }
        WireFault::UnitReset => {
            if !unit {
                return Err(not_applicable);
            }
            FaultKind::WheelReset
        }
        WireFault::UnitPowerCycle { off_s } => {
            let off_s = non_negative(off_s, P0)?;
            if off_s > 0.0 {
                let off_ns = ns_from_s(off_s);
                if spec.duration_ns != 0 && i64::try_from(spec.duration_ns) != Ok(off_ns) {
                    return Err(bad(P0, "time off disagrees with duration_ns"));
                }
                own_duration_ns = Some(off_ns);
            }
            FaultKind::PowerCycle
        }
    };
    let tag = fk.tag();
    // The fault-kind table is the contract between the wire and the model kinds.
    if !tag.info().wire.contains(&kind) {
        return Err(not_applicable);
    }
    let supported = match device.supported_faults() {
        Some(f) => f.contains(tag),
        None => DeviceId::DEVICES
            .iter()
            .any(|d| d.supported_faults().is_some_and(|f| f.contains(tag))),
    };
    if !supported {
        return Err(not_applicable);
    }
    Ok(MappedFault {
        device,
        kind: fk,
        own_duration_ns,
    })
}

#[derive(Debug, Clone, Copy)]
struct LiveFault {
    handle: u16,
    fault: MappedFault,
    start_ns: i64,
    end_ns: Option<i64>,
    active: bool,
    /// Activated in the current tick (then it is not expired in the same tick).
    fresh: bool,
}

/// The live faults of the simulator-control channel: a fixed table (no allocation).
#[derive(Debug, Clone)]
pub struct FaultControl {
    slots: [Option<LiveFault>; MAX_LIVE_FAULTS],
    next_handle: u16,
}

impl Default for FaultControl {
    fn default() -> Self {
        Self::new()
    }
}

impl FaultControl {
    pub fn new() -> Self {
        Self {
            slots: [None; MAX_LIVE_FAULTS],
            next_handle: 1,
        }
    }

    /// Live faults (pending or active).
    pub fn len(&self) -> usize {
        self.slots.iter().flatten().count()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Answers a simulator-control request about faults (`InjectFault`, `ClearFault`) with its
    /// reply: `Response(InjectFault(handle))`, `Response(Ack)` or `Error(id, reply)`. Other
    /// messages are not this module's: `None`.
    pub fn handle(
        &mut self,
        msg: &sim::Message,
        devices: &mut Devices,
        now: SimTime,
    ) -> Option<sim::Message> {
        match msg {
            sim::Message::Request(Command::InjectFault(spec)) => {
                Some(match self.inject(spec, devices, now) {
                    Ok(h) => sim::Message::Response(Response::InjectFault(h)),
                    Err(e) => sim::Message::Error(Op::InjectFault.id(), e.reply()),
                })
            }
            sim::Message::Request(Command::ClearFault(h)) => Some(match self.clear(*h, devices) {
                Ok(()) => sim::Message::Response(Response::Ack(Op::ClearFault.id())),
                Err(e) => sim::Message::Error(Op::ClearFault.id(), e.reply()),
            }),
            _ => None,
        }
    }

    /// Accepts an `InjectFault`: maps and checks it, then injects it now (a start at or before
    /// `now`) or holds it for [`FaultControl::tick`].
    pub fn inject(
        &mut self,
        spec: &FaultSpec,
        devices: &mut Devices,
        now: SimTime,
    ) -> Result<FaultHandle, ControlError> {
        let fault = map_fault(spec, devices)?;
        let start_ns = i64::try_from(spec.start_ns).map_err(|_| ControlError::BadTime {
            field: offset::START,
            reason: "start beyond the simulation time range",
        })?;
        let start_ns = start_ns.max(now.as_ns());
        let duration_ns = match fault.own_duration_ns {
            Some(d) => Some(d),
            None if spec.duration_ns == 0 => None,
            None => Some(
                i64::try_from(spec.duration_ns).map_err(|_| ControlError::BadTime {
                    field: offset::DURATION,
                    reason: "duration beyond the simulation time range",
                })?,
            ),
        };
        let end_ns = match duration_ns {
            None => None,
            Some(d) => Some(start_ns.checked_add(d).ok_or(ControlError::BadTime {
                field: offset::DURATION,
                reason: "start + duration overflows the simulation time",
            })?),
        };
        let slot = self
            .slots
            .iter()
            .position(Option::is_none)
            .ok_or(ControlError::TableFull)?;
        let handle = self.new_handle();
        let mut live = LiveFault {
            handle,
            fault,
            start_ns,
            end_ns,
            active: false,
            fresh: false,
        };
        if start_ns <= now.as_ns() {
            // Checked by map_fault; a refusal here would be a mapping bug, reported as such.
            devices
                .inject(fault.device, fault.kind)
                .map_err(|_| ControlError::NotApplicable {
                    device: fault.device.name(),
                    kind: spec.kind,
                })?;
            live.active = true;
            live.fresh = true;
        }
        self.slots[slot] = Some(live);
        Ok(FaultHandle { id: handle })
    }

    fn new_handle(&mut self) -> u16 {
        loop {
            let h = self.next_handle;
            self.next_handle = match h.wrapping_add(1) {
                0 | ALL_FAULTS => 1,
                n => n,
            };
            if !self.slots.iter().flatten().any(|l| l.handle == h) {
                return h;
            }
        }
    }

    /// Accepts a `ClearFault`: ends the fault of `handle` (pending or active), or every fault of
    /// every device for [`ALL_FAULTS`].
    pub fn clear(
        &mut self,
        handle: FaultHandle,
        devices: &mut Devices,
    ) -> Result<(), ControlError> {
        if handle.id == ALL_FAULTS {
            self.slots = [None; MAX_LIVE_FAULTS];
            devices.clear_all(DeviceId::Unit);
            return Ok(());
        }
        let slot = self
            .slots
            .iter_mut()
            .find(|s| s.is_some_and(|l| l.handle == handle.id))
            .ok_or(ControlError::UnknownHandle(handle.id))?;
        if let Some(l) = slot.take() {
            if l.active {
                devices.clear(l.fault.device, l.fault.kind.tag());
            }
        }
        Ok(())
    }

    /// Starts the pending faults due at `now` and ends the expired ones (call once per step,
    /// before the devices sample). A fault started in this call is not ended in it. Returns how
    /// many faults started and ended.
    pub fn tick(&mut self, devices: &mut Devices, now: SimTime) -> (usize, usize) {
        let t = now.as_ns();
        let (mut started, mut ended) = (0, 0);
        for slot in self.slots.iter_mut() {
            let Some(l) = slot else { continue };
            let was_fresh = l.fresh;
            l.fresh = false;
            if !l.active && l.start_ns <= t {
                if devices.inject(l.fault.device, l.fault.kind).is_err() {
                    // Unreachable for a mapped fault; never leave a phantom entry.
                    *slot = None;
                    continue;
                }
                l.active = true;
                started += 1;
                continue;
            }
            if l.active && !was_fresh && l.end_ns.is_some_and(|e| e <= t) {
                devices.clear(l.fault.device, l.fault.kind.tag());
                *slot = None;
                ended += 1;
            }
        }
        (started, ended)
    }
}
