//! What the unit reports of its sensors, and what its internal controllers use: the devices'
//! outputs read at each member's update interval (`SetMemberUpdateInterval`, SPEC §2 "push
//! period and sample period are separate"), with the HIL set values (SPEC §2.1, `HilSet…`) in
//! place of a device's reading while its HIL bit is set.
//!
//! - A member whose update interval is no longer than its device's sample period passes the
//!   device's frames through (each with its own time stamp). A longer interval latches the
//!   device's newest frame at `t₀ + k·interval`: in between the unit reports that frame, up to
//!   one interval old, with its own measurement time.
//! - A device in HIL reports the injected value (converted from the body frame S to the
//!   sensor's frame), flagged valid, as a fresh frame at each of its member's updates, time
//!   stamped at that update. Before the first injection it reports no valid frame.
//!
//! Allocation-free; runs in the step.

use nalgebra::{UnitQuaternion, Vector3};

use crate::devices::gyro::GyroOutput;
use crate::devices::magnetometer::MagOutput;
use crate::devices::sampling::SensorOutput;
use crate::devices::star_tracker::StOutput;
use crate::devices::SimTime;
use iadcs_protocol::unit::hil;

/// One member's update clock.
#[derive(Debug, Clone, Copy)]
pub struct MemberClock {
    pub interval_ns: i64,
    /// The device's own sample period (pass-through at or below it).
    pub device_period_ns: i64,
    next_ns: i64,
    last_seq: u32,
}

impl MemberClock {
    pub fn new(interval_ns: i64, device_period_ns: i64) -> Self {
        Self {
            interval_ns: interval_ns.max(1),
            device_period_ns: device_period_ns.max(1),
            next_ns: 0,
            last_seq: 0,
        }
    }

    /// A new interval from `now` on: the next update at `now`.
    pub fn set_interval(&mut self, interval_ns: i64, now: SimTime) {
        self.interval_ns = interval_ns.max(1);
        self.next_ns = now.as_ns();
    }

    /// Whether an update is due at `t` (and schedules the next one).
    fn due(&mut self, t: i64) -> bool {
        if t < self.next_ns {
            return false;
        }
        let k = (t - self.next_ns) / self.interval_ns + 1;
        self.next_ns += k * self.interval_ns;
        true
    }

    /// The reported frame after the device produced `dev` at `t`.
    fn report<T: Copy>(&mut self, held: &mut SensorOutput<T>, dev: &SensorOutput<T>, t: i64) {
        let due = self.due(t);
        if self.interval_ns <= self.device_period_ns {
            *held = *dev;
            self.last_seq = dev.seq;
            return;
        }
        if due {
            let fresh = dev.seq != self.last_seq;
            *held = *dev;
            held.fresh = fresh;
            self.last_seq = dev.seq;
        } else {
            held.fresh = false;
            held.faults = dev.faults;
        }
    }

    /// A HIL frame: `value` fresh at each update, time stamped then.
    fn hil<T: Copy>(&mut self, held: &mut SensorOutput<T>, value: Option<T>, t: i64) {
        let period = self.interval_ns.max(self.device_period_ns);
        let due = if t >= self.next_ns {
            let k = (t - self.next_ns) / period + 1;
            self.next_ns += k * period;
            true
        } else {
            false
        };
        match value {
            Some(v) if due => {
                held.value = v;
                held.valid = true;
                held.fresh = true;
                held.t_meas = SimTime::from_ns(t);
                held.seq = held.seq.wrapping_add(1);
                held.bit_error_rate = 0.0;
            }
            Some(_) => held.fresh = false,
            None => {
                held.valid = false;
                held.fresh = false;
            }
        }
    }
}

/// Values injected by the `HilSet…` commands, in S (the wire's "body frame").
#[derive(Debug, Clone, Copy, Default)]
pub struct HilValues {
    pub gyro1_s_radps: Option<Vector3<f64>>,
    pub gyro2_s_radps: Option<Vector3<f64>>,
    pub mag_s_t: Option<Vector3<f64>>,
    pub accel_s_mps2: Option<[f32; 3]>,
    pub q_s_i: Option<UnitQuaternion<f64>>,
    pub sun: Option<iadcs_protocol::unit::SunSensors>,
}

/// Sensor mountings the HIL conversion needs.
#[derive(Debug, Clone, Copy)]
pub struct SensorMounts {
    /// S → gyro 1, gyro 2, magnetometer frames.
    pub q_g1_s: UnitQuaternion<f64>,
    pub q_g2_s: UnitQuaternion<f64>,
    pub q_m_s: UnitQuaternion<f64>,
    /// S → star tracker (`q_st_a · q_a_s`).
    pub q_st_s: UnitQuaternion<f64>,
}

/// The reported sensors.
#[derive(Debug, Clone, Copy)]
pub struct SensorView {
    pub gyro1: GyroOutput,
    pub gyro2: GyroOutput,
    pub magnetometer: MagOutput,
    pub star_tracker: StOutput,
    /// Accelerometer (not modelled: zeros unless injected), m/s², S, and its time.
    pub accel_s_mps2: [f32; 3],
    pub accel_t: SimTime,
}

/// The member clocks of the four sensors with frames.
#[derive(Debug, Clone, Copy)]
pub struct SensorClocks {
    pub gyro1: MemberClock,
    pub gyro2: MemberClock,
    pub magnetometer: MemberClock,
    pub star_tracker: MemberClock,
    pub accel: MemberClock,
}

impl SensorView {
    /// The first view: copies of the devices' power-up outputs.
    pub fn new(g1: GyroOutput, g2: GyroOutput, m: MagOutput, st: StOutput) -> Self {
        Self {
            gyro1: g1,
            gyro2: g2,
            magnetometer: m,
            star_tracker: st,
            accel_s_mps2: [0.0; 3],
            accel_t: SimTime::ZERO,
        }
    }

    /// The view at `t` after the devices produced these outputs.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        t: SimTime,
        dev: (&GyroOutput, &GyroOutput, &MagOutput, &StOutput),
        clocks: &mut SensorClocks,
        hil_mask: u32,
        v: &HilValues,
        mounts: &SensorMounts,
    ) {
        let t = t.as_ns();
        let (g1, g2, m, st) = dev;
        if hil_mask & hil::GYRO1 != 0 {
            let val = v.gyro1_s_radps.map(|w| crate::devices::gyro::GyroReading {
                omega_g_radps: mounts.q_g1_s * w,
            });
            clocks.gyro1.hil(&mut self.gyro1, val, t);
        } else {
            clocks.gyro1.report(&mut self.gyro1, g1, t);
        }
        if hil_mask & hil::GYRO2 != 0 {
            let val = v.gyro2_s_radps.map(|w| crate::devices::gyro::GyroReading {
                omega_g_radps: mounts.q_g2_s * w,
            });
            clocks.gyro2.hil(&mut self.gyro2, val, t);
        } else {
            clocks.gyro2.report(&mut self.gyro2, g2, t);
        }
        if hil_mask & hil::MAG != 0 {
            let val = v.mag_s_t.map(|b| crate::devices::magnetometer::MagReading {
                b_m_t: mounts.q_m_s * b,
            });
            clocks.magnetometer.hil(&mut self.magnetometer, val, t);
        } else {
            clocks.magnetometer.report(&mut self.magnetometer, m, t);
        }
        if hil_mask & hil::ST != 0 {
            let val = v.q_s_i.map(|q| crate::devices::star_tracker::StReading {
                q_st_i: mounts.q_st_s * q,
                blocked: 0,
                ..st.value
            });
            clocks.star_tracker.hil(&mut self.star_tracker, val, t);
        } else {
            clocks.star_tracker.report(&mut self.star_tracker, st, t);
        }
        if clocks.accel.due(t) {
            self.accel_t = SimTime::from_ns(t);
            self.accel_s_mps2 = match (hil_mask & hil::ACCEL != 0, v.accel_s_mps2) {
                (true, Some(a)) => a,
                _ => [0.0; 3],
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::devices::faults::FaultFlags;

    fn out(seq: u32, t_ns: i64, x: f64) -> MagOutput {
        SensorOutput {
            t_meas: SimTime::from_ns(t_ns),
            seq,
            valid: true,
            fresh: true,
            faults: FaultFlags::NONE,
            bit_error_rate: 0.0,
            value: crate::devices::magnetometer::MagReading {
                b_m_t: Vector3::new(x, 0.0, 0.0),
            },
        }
    }

    #[test]
    fn a_longer_interval_latches_the_newest_frame_with_its_own_time() {
        // Device at 100 ms, member at 500 ms: frames 0..10 at 0, 100, … ms.
        let mut c = MemberClock::new(500_000_000, 100_000_000);
        let mut held = out(0, 0, 0.0);
        let mut seen = Vec::new();
        for k in 0..11 {
            let t = k * 100_000_000;
            c.report(&mut held, &out(k as u32 + 1, t, k as f64), t);
            seen.push((held.value.b_m_t.x, held.t_meas.as_ns(), held.fresh));
        }
        // Updates at 0 and 500 ms and 1 s; values between are up to 400 ms old.
        assert_eq!(seen[0], (0.0, 0, true));
        assert_eq!(seen[4], (0.0, 0, false));
        assert_eq!(seen[5], (5.0, 500_000_000, true));
        assert_eq!(seen[9], (5.0, 500_000_000, false));
        assert_eq!(seen[10], (10.0, 1_000_000_000, true));
    }

    #[test]
    fn an_interval_at_the_device_period_passes_frames_through() {
        let mut c = MemberClock::new(100_000_000, 100_000_000);
        let mut held = out(0, 0, 0.0);
        for k in 0..5 {
            let t = k * 100_000_000;
            let d = out(k as u32 + 1, t, k as f64);
            c.report(&mut held, &d, t);
            assert_eq!(held, d);
        }
    }

    #[test]
    fn hil_reports_the_injected_value_fresh_at_each_update() {
        let mut c = MemberClock::new(100_000_000, 100_000_000);
        let mut held = out(3, 0, 7.0);
        c.hil(&mut held, None, 0);
        assert!(!held.valid, "no value injected yet: no valid frame");
        let v = crate::devices::magnetometer::MagReading {
            b_m_t: Vector3::new(1e-5, 2e-5, 3e-5),
        };
        c.hil(&mut held, Some(v), 100_000_000);
        assert!(held.valid && held.fresh);
        assert_eq!(held.value, v);
        assert_eq!(held.t_meas.as_ns(), 100_000_000);
        c.hil(&mut held, Some(v), 150_000_000);
        assert!(!held.fresh);
    }
}
