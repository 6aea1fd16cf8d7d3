//! The unit's telemetry payloads from one step's [`DeviceSample`]: SI values in the sensor
//! frames converted to the iADCS-100's wire units (ESA `IFineADCS.java`: gyro mdeg/s in the
//! sensor telemetry and rad/s in the gyro reads, field µT / T, wheel speed rpm, dipole
//! mA·m²) and time stamps on the unit clock.
//!
//! Every time stamp is the **sample instant** of the value (the device's `t_meas`), never the
//! send instant: a value updated every 500 ms carries the time it was measured. The unit clock
//! is [`UnitClock`]: ms since 1970-01-01 UTC, set by `SetDateTime`, advancing with sim time.
//!
//! Frames: each sensor reports in its own frame (as `devices.csv`); the attitude telemetry
//! (`AttitudeTm`) is the unit's body frame S (the structural frame the devices are mounted in):
//! the star tracker's solution taken back through its mounting, and gyro 1's rate rotated
//! into S. Not modelled, reported as documented constants: the accelerometer (zeros), the sun
//! sensors (PicSat has none), temperatures and power rails.

use iadcs_protocol::unit::{
    ActuatorTm, AttitudeTm, ExtActuatorTm, ExtAttitudeTm, ExtSensorTm, GyroRateTm, MagneticTm,
    PowerRail, PowerStatus, RwTargetMode, SensorTm, WheelTm,
};
use nalgebra::{UnitQuaternion, Vector3};

use crate::devices::reaction_wheel::WheelCommand;
use crate::devices::SimTime;
use crate::simulation::DeviceSample;

/// rad/s → rpm.
pub const RPM_PER_RADPS: f64 = 60.0 / std::f64::consts::TAU;

/// The unit clock: ms since 1970-01-01 UTC = `offset_ms` + simulation ms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitClock {
    /// Unit ms at simulation time 0.
    offset_ms: i64,
    /// `SetDateTime` was received since power-up (status bit 9).
    pub set: bool,
}

impl UnitClock {
    /// A clock reading the scenario's UTC epoch at simulation time 0 (`epoch_unix_ms`).
    pub fn at_epoch(epoch_unix_ms: i64) -> Self {
        Self {
            offset_ms: epoch_unix_ms,
            set: false,
        }
    }

    /// Unit ms at simulation time `t` (floor to the ms; never negative).
    pub fn ms(&self, t: SimTime) -> u64 {
        let ms = self.offset_ms + t.as_ns().div_euclid(1_000_000);
        ms.max(0) as u64
    }

    /// The simulation time (ns) at which the clock reads `unit_ms`.
    pub fn sim_ns_at(&self, unit_ms: u64) -> i64 {
        (i64::try_from(unit_ms).unwrap_or(i64::MAX) - self.offset_ms).saturating_mul(1_000_000)
    }

    /// `SetDateTime(seconds, millis)` received at simulation time `now`.
    pub fn set_to(&mut self, unit_ms: u64, now: SimTime) {
        self.offset_ms = unit_ms as i64 - now.as_ns().div_euclid(1_000_000);
        self.set = true;
    }
}

/// Rotations the attitude telemetry needs, fixed at start-up.
#[derive(Debug, Clone, Copy)]
pub struct Mounting {
    /// Star tracker: A → ST.
    pub q_st_a: UnitQuaternion<f64>,
    /// S → A.
    pub q_a_s: UnitQuaternion<f64>,
    /// Gyro 1: S → G (`v_g = q_g_s v_s`).
    pub q_g1_s: UnitQuaternion<f64>,
}

fn f32x3(v: &Vector3<f64>, k: f64) -> [f32; 3] {
    [(v.x * k) as f32, (v.y * k) as f32, (v.z * k) as f32]
}

pub fn wire_q(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.w as f32, q.i as f32, q.j as f32, q.k as f32]
}

/// Saturating f64 → i16 for the wire's integer fields.
pub fn sat_i16(x: f64) -> i16 {
    if x.is_nan() {
        0
    } else {
        x.round().clamp(i16::MIN as f64, i16::MAX as f64) as i16
    }
}

/// `SensorTm` (`AA 35`): the latest reading of every sensor, in its own frame.
pub fn sensor_tm(s: &DeviceSample, clock: &UnitClock, accel_mps2: [f32; 3]) -> SensorTm {
    let st_ms = clock.ms(s.star_tracker.t_meas);
    SensorTm {
        mag_ut: f32x3(&s.magnetometer.value.b_m_t, 1e6),
        accel_mps2,
        gyro1_mdps: f32x3(&s.gyro1.value.omega_g_radps, 1e3_f64.to_degrees()),
        gyro2_mdps: f32x3(&s.gyro2.value.omega_g_radps, 1e3_f64.to_degrees()),
        st_time_s: st_ms / 1000,
        st_time_ms: (st_ms % 1000) as u16,
        st_q: wire_q(&s.star_tracker.value.q_st_i),
    }
}

/// `ExtSensorTm` (`AA 38`): the sensor telemetry and each sensor's own sample time.
pub fn ext_sensor_tm(
    s: &DeviceSample,
    clock: &UnitClock,
    accel_mps2: [f32; 3],
    accel_t: SimTime,
) -> ExtSensorTm {
    ExtSensorTm {
        sensor: sensor_tm(s, clock, accel_mps2),
        mag_ms: clock.ms(s.magnetometer.t_meas),
        accel_ms: clock.ms(accel_t),
        gyro1_ms: clock.ms(s.gyro1.t_meas),
        gyro2_ms: clock.ms(s.gyro2.t_meas),
        sun_ms: [0; 6],
    }
}

/// A gyro read (`C0 02` / `C1 02`): rad/s in the gyro frame and its sample time.
pub fn gyro_tm(g: &crate::devices::gyro::GyroOutput, clock: &UnitClock) -> GyroRateTm {
    GyroRateTm {
        radps: f32x3(&g.value.omega_g_radps, 1.0),
        time_ms: clock.ms(g.t_meas),
    }
}

/// The last target each wheel was given on the wire, as `WheelTm` reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelTarget {
    pub mode: RwTargetMode,
    /// rpm (speed mode) or rpm/s (acceleration mode); 0 asleep.
    pub value: i16,
}

impl WheelTarget {
    pub const SLEEP: WheelTarget = WheelTarget {
        mode: RwTargetMode::Sleep,
        value: 0,
    };

    /// The wire target of a command in effect.
    pub fn of(cmd: WheelCommand) -> Self {
        match cmd {
            WheelCommand::Speed { radps } => WheelTarget {
                mode: RwTargetMode::Speed,
                value: sat_i16(radps * RPM_PER_RADPS),
            },
            WheelCommand::Acceleration { radps2 } => WheelTarget {
                mode: RwTargetMode::Acceleration,
                value: sat_i16(radps2 * RPM_PER_RADPS),
            },
            WheelCommand::Idle | WheelCommand::Brake | WheelCommand::Torque { .. } => {
                WheelTarget::SLEEP
            }
        }
    }
}

/// Wheel speeds as measured (telemetry), rpm.
pub fn wheel_rpm(s: &DeviceSample) -> [i16; 3] {
    [0, 1, 2].map(|i| sat_i16(s.wheels[i].speed_meas_radps * RPM_PER_RADPS))
}

/// `ActuatorTm` (`AA 36`): wheel speeds and targets, magnetorquer targets (mA·m²).
pub fn actuator_tm(s: &DeviceSample, mtq_target_ma_m2: [i16; 3]) -> ActuatorTm {
    let rpm = wheel_rpm(s);
    let wheels = [0, 1, 2].map(|i| {
        let t = WheelTarget::of(s.wheel_cmd[i]);
        WheelTm {
            speed_rpm: rpm[i],
            target: t.value,
            mode: t.mode,
        }
    });
    ActuatorTm {
        wheels,
        mtq_target_ma_m2,
    }
}

/// `ExtActuatorTm` (`AA 39`): with the wheel sample time and each rod's target time.
pub fn ext_actuator_tm(
    s: &DeviceSample,
    mtq_target_ma_m2: [i16; 3],
    mtq_target_t: [SimTime; 3],
    clock: &UnitClock,
) -> ExtActuatorTm {
    ExtActuatorTm {
        actuator: actuator_tm(s, mtq_target_ma_m2),
        rw_ms: clock.ms(s.t),
        mtq_ms: mtq_target_t.map(|t| clock.ms(t)),
    }
}

/// The unit's attitude estimate without a pointing mode running: the star tracker's last
/// solution in S (`q_s_i = q_a_s⁻¹ · q_st_a⁻¹ · q_st_i`) and gyro 1's rate in S.
pub fn attitude_tm(s: &DeviceSample, m: &Mounting) -> AttitudeTm {
    let q_a_i = m.q_st_a.inverse() * s.star_tracker.value.q_st_i;
    let q_s_i = m.q_a_s.inverse() * q_a_i;
    let omega_s = m.q_g1_s.inverse() * s.gyro1.value.omega_g_radps;
    AttitudeTm {
        q: wire_q(&q_s_i),
        omega_radps: f32x3(&omega_s, 1.0),
    }
}

/// `ExtAttitudeTm` (`AA 3A`): with the star tracker solution's time.
pub fn ext_attitude_tm(s: &DeviceSample, m: &Mounting, clock: &UnitClock) -> ExtAttitudeTm {
    ExtAttitudeTm {
        attitude: attitude_tm(s, m),
        st_ms: clock.ms(s.star_tracker.t_meas),
    }
}

/// `MagneticTm` (`AA 3B`): measured field (magnetometer frame) and the field the controllers
/// use (the same: no field emulation runs without a pointing mode).
pub fn magnetic_tm(s: &DeviceSample, clock: &UnitClock) -> MagneticTm {
    let b = f32x3(&s.magnetometer.value.b_m_t, 1e6);
    MagneticTm {
        measured_ut: b,
        final_ut: b,
        time_ms: clock.ms(s.magnetometer.t_meas),
    }
}

/// The four rails (`PowerStatus`): voltage as configured, power from what is on — the logic
/// always, the star tracker while switched on, each rod in proportion to its commanded |dipole|,
/// each wheel drive while on plus its mechanical power |τ_motor·ω| over its efficiency — and
/// current = power / voltage. Estimates (`[unit.power]`), not a circuit model.
pub fn power_status(
    p: &super::config::PowerConfig,
    on: [bool; 4],
    s: &DeviceSample,
    mtq_max_am2: &[f64; 3],
) -> PowerStatus {
    let mtq_w: f64 = (0..3)
        .map(|i| {
            p.mtq_power_at_max_w * (s.mtq_cmd_am2[i].abs() / mtq_max_am2[i].max(1e-12)).min(1.0)
        })
        .sum();
    let rw_w: f64 = if on[0] {
        s.wheels
            .iter()
            .map(|w| {
                p.wheel_idle_power_w
                    + (w.tau_motor_nm * w.speed_true_radps).abs() / p.wheel_efficiency
            })
            .sum()
    } else {
        0.0
    };
    let st_w = if on[1] { p.st_power_w } else { 0.0 };
    let rail = |w: f64, v: f64| {
        let w = if w.is_finite() { w.max(0.0) } else { 0.0 };
        PowerRail {
            current_ma: (w / v.max(1e-3) * 1e3).round().min(f64::from(u16::MAX)) as u16,
            power_mw: (w * 1e3).round().min(f64::from(u16::MAX)) as u16,
            voltage_mv: (v * 1e3).round().min(f64::from(u16::MAX)) as u16,
        }
    };
    let v = p.rail_voltage_v;
    PowerStatus {
        mtq: rail(mtq_w, v[0]),
        st200: rail(st_w, v[1]),
        adcs_3v3: rail(p.logic_power_w, v[2]),
        rw: rail(rw_w, v[3]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unit_clock_reads_the_epoch_and_follows_set_date_time() {
        let mut c = UnitClock::at_epoch(1_700_000_000_000);
        assert_eq!(c.ms(SimTime::from_ns(0)), 1_700_000_000_000);
        assert_eq!(c.ms(SimTime::from_ns(1_999_999)), 1_700_000_000_001);
        c.set_to(5_000, SimTime::from_ns(2_000_000_000));
        assert!(c.set);
        assert_eq!(c.ms(SimTime::from_ns(2_000_000_000)), 5_000);
        assert_eq!(c.ms(SimTime::from_ns(2_500_000_000)), 5_500);
        // Before the set time on a clock set near 0: never negative.
        c.set_to(0, SimTime::from_ns(10_000_000_000));
        assert_eq!(c.ms(SimTime::from_ns(0)), 0);
    }

    #[test]
    fn saturating_conversions() {
        assert_eq!(sat_i16(1e9), i16::MAX);
        assert_eq!(sat_i16(-1e9), i16::MIN);
        assert_eq!(sat_i16(f64::NAN), 0);
        assert_eq!(sat_i16(-2.5), -3);
    }
}
