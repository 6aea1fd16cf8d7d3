//! Range checks of request parameters that need no knowledge of the spacecraft (SPEC §6.4,
//! "Checked ranges"). Decoding already rejects undefined enum values and non-finite floats;
//! these are the value ranges on top. Limits of the configured devices (wheel speed and
//! acceleration, magnetorquer dipole, which devices are fitted) are the unit handler's.
//!
//! Each `check` returns the [`FieldError`] of the first value out of range, by its byte offset
//! in the payload; [`Command::check`] dispatches on the command.

use super::{
    hil, Command, DateTime, HilStatus, Interval32, Interval64, MemberInterval, ModeWindow, Op,
    PowerCycle, Quaternion, RelaxTime, Subscription, SunPointing, SunSensors, TargetPointing,
};
use crate::types::FieldError;

/// Largest update interval or push period, ms (one hour).
pub const MAX_INTERVAL_MS: u64 = 3_600_000;

/// Tolerance of a unit vector or quaternion: `|x·x − 1| ≤ NORM_TOLERANCE` (the norm within
/// about 0.1 %).
pub const NORM_TOLERANCE: f32 = 0.002;

/// Devices bits of [`PowerCycle::devices`] (bits 0–3).
pub const POWER_DEVICES: u8 = 0x0F;

type Check = Result<(), FieldError>;

fn ensure(ok: bool, offset: u16) -> Check {
    if ok {
        Ok(())
    } else {
        Err(FieldError::at(offset))
    }
}

fn unit_norm(v: &[f32]) -> bool {
    let n2: f32 = v.iter().map(|x| x * x).sum();
    (n2 - 1.0).abs() <= NORM_TOLERANCE
}

fn interval(ms: u64, offset: u16) -> Check {
    ensure((1..=MAX_INTERVAL_MS).contains(&ms), offset)
}

/// A start/stop window (`start_ms` at 1, `stop_ms` at 9): stop 0 (never) or after the start.
fn window(start_ms: u64, stop_ms: u64) -> Check {
    ensure(stop_ms == 0 || stop_ms > start_ms, 9)
}

impl DateTime {
    /// `millis` < 1000 (offset 4).
    pub fn check(&self) -> Check {
        ensure(self.millis < 1000, 4)
    }
}

impl PowerCycle {
    /// `devices` has only bits 0–3 (offset 1).
    pub fn check(&self) -> Check {
        ensure(self.devices & !POWER_DEVICES == 0, 1)
    }
}

impl MemberInterval {
    /// `interval_ms` 1–[`MAX_INTERVAL_MS`] (offset 1).
    pub fn check(&self) -> Check {
        interval(self.interval_ms, 1)
    }
}

impl Interval64 {
    /// `interval_ms` 1–[`MAX_INTERVAL_MS`] (offset 0).
    pub fn check(&self) -> Check {
        interval(self.interval_ms, 0)
    }
}

impl Interval32 {
    /// `interval_ms` 1–[`MAX_INTERVAL_MS`] (offset 0).
    pub fn check(&self) -> Check {
        interval(u64::from(self.interval_ms), 0)
    }
}

impl HilStatus {
    /// `mask` has only the device bits of [`hil::ALL`] (offset 0).
    pub fn check(&self) -> Check {
        ensure(self.mask & !hil::ALL == 0, 0)
    }
}

impl Subscription {
    /// `telemetry` names a command of the unit's set with return data and no request
    /// parameters (offset 0); `interval_ms` is 0 (cancel) or 1–[`MAX_INTERVAL_MS`] (offset 2).
    pub fn check(&self) -> Check {
        ensure(Op::from_id(self.telemetry).is_some_and(subscribable), 0)?;
        ensure(
            self.interval_ms == 0 || u64::from(self.interval_ms) <= MAX_INTERVAL_MS,
            2,
        )
    }
}

/// Whether a command can be subscribed to: it returns data and takes no parameters.
pub const fn subscribable(op: Op) -> bool {
    op.has_response_data() && op.request().size() == 0
}

impl SunSensors {
    /// Each sensor `i`: `intensity` 0–1 (offset 16 i + 12) and, when it is above 0, `vector`
    /// a unit vector (offset 16 i).
    pub fn check(&self) -> Check {
        for (i, s) in (0u16..).zip(self.sensors.iter()) {
            ensure((0.0..=1.0).contains(&s.intensity), 16 * i + 12)?;
            ensure(s.intensity == 0.0 || unit_norm(&s.vector), 16 * i)?;
        }
        Ok(())
    }
}

impl Quaternion {
    /// `q` a unit quaternion (offset 0).
    pub fn check(&self) -> Check {
        ensure(unit_norm(&self.q), 0)
    }
}

impl RelaxTime {
    /// `ms` ≥ 0 (offset 0).
    pub fn check(&self) -> Check {
        ensure(self.ms >= 0, 0)
    }
}

impl ModeWindow {
    /// `stop_ms` 0 or after `start_ms` (offset 9).
    pub fn check(&self) -> Check {
        window(self.start_ms, self.stop_ms)
    }
}

impl SunPointing {
    /// The window (offset 9) and `target_sun_b` a unit vector (offset 18).
    pub fn check(&self) -> Check {
        window(self.start_ms, self.stop_ms)?;
        ensure(unit_norm(&self.target_sun_b), 18)
    }
}

impl TargetPointing {
    /// The window (offset 9), `q_start_i` (offset 17) and `q_stop_i` (offset 33) unit
    /// quaternions.
    pub fn check(&self) -> Check {
        window(self.start_ms, self.stop_ms)?;
        ensure(unit_norm(&self.q_start_i), 17)?;
        ensure(unit_norm(&self.q_stop_i), 33)
    }
}

impl super::BdotGain {
    /// `gain` ≥ 0 (offset 0).
    pub fn check(&self) -> Check {
        ensure(self.gain >= 0.0, 0)
    }
}

impl Command {
    /// The crate-checkable ranges of this request's parameters (SPEC §6.4): `Ok` for
    /// commands without any. The unit handler calls it after decoding, then applies the
    /// limits of its configured devices.
    pub fn check(&self) -> Check {
        match self {
            Command::SetDateTime(p) => p.check(),
            Command::PowerCycle(p) => p.check(),
            Command::SetMemberUpdateInterval(p) => p.check(),
            Command::SetHilStatus(p) => p.check(),
            Command::Subscribe(p) => p.check(),
            Command::HilSetSunSensors(p) => p.check(),
            Command::SetMtqRelaxTime(p) => p.check(),
            Command::HilSetStQuaternion(p) => p.check(),
            Command::SetStUpdateInterval(p) => p.check(),
            Command::SetGyro1UpdateInterval(p)
            | Command::SetGyro2UpdateInterval(p)
            | Command::SetMagUpdateInterval(p) => p.check(),
            Command::SetBdotGain(p) => p.check(),
            Command::ModeDetumbling(p) | Command::ModeNadirPointing(p) => p.check(),
            Command::ModeSunPointing(p) => p.check(),
            Command::ModeTargetPointing(p) => p.check(),
            _ => Ok(()),
        }
    }
}
