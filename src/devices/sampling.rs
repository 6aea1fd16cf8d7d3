//! What every sensor shares: its sample clock, its output latency line, and the generic sensor
//! faults that act on frames (stuck, frozen, dropout, intermittent dropout, extra latency).
//!
//! A sensor is called every simulation step with the truth at that step's time. When its
//! [`SampleClock`] is due it takes a measurement (timestamped with that step's time) and hands
//! it to its [`SensorFrontEnd`], which delays it by the configured latency (plus any extra-latency
//! fault) and returns, at each call, the newest frame available by then. Allocation-free after
//! construction.

use super::faults::{FaultState, FaultTag};
use super::rng::DeviceRng;
use super::{FaultFlags, SimTime};

/// A periodic sample clock on the integer-nanosecond simulation time line.
#[derive(Debug, Clone)]
pub struct SampleClock {
    period_ns: i64,
    next_ns: i64,
}

impl SampleClock {
    /// First sample at `first_ns`, then every `period_ns` (> 0).
    pub fn new(period_ns: i64, first_ns: i64) -> Self {
        Self {
            period_ns: period_ns.max(1),
            next_ns: first_ns,
        }
    }

    /// Whether a sample falls due at a step at time `t`; the sample is then taken at `t` (the
    /// first step at or after the nominal sample time). Missed nominal times are skipped.
    pub fn due(&mut self, t: i64) -> bool {
        if t < self.next_ns {
            return false;
        }
        let periods = (t - self.next_ns) / self.period_ns + 1;
        self.next_ns += periods * self.period_ns;
        true
    }

    pub fn period_ns(&self) -> i64 {
        self.period_ns
    }

    /// Restart the clock: next sample one period after `t`.
    pub fn restart(&mut self, t: i64) {
        self.next_ns = t + self.period_ns;
    }
}

/// The output of a sensor, as returned at every call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorOutput<T> {
    /// When the measurement was taken (the output timestamp).
    pub t_meas: SimTime,
    /// Frame sequence number: +1 per produced frame, repeated under a `frozen` fault. 0 before
    /// the first frame.
    pub seq: u32,
    /// The device flags the measurement as valid.
    pub valid: bool,
    /// A new frame became available at this call (false while no frame arrives: between
    /// samples, during latency, dropouts, power-off).
    pub fresh: bool,
    /// The faults active at this call (recorded with the telemetry; not part of the wire frame).
    pub faults: FaultFlags,
    /// Bit error rate the link layer must apply to this device's wire frames (0 = none).
    pub bit_error_rate: f64,
    /// The measured values.
    pub value: T,
}

#[derive(Debug, Clone, Copy)]
struct Frame<T> {
    t_meas_ns: i64,
    seq: u32,
    valid: bool,
    value: T,
}

/// Frames in flight between measurement and availability: a fixed-capacity FIFO.
#[derive(Debug, Clone)]
struct DelayLine<T: Copy> {
    slots: Vec<Option<(i64, Frame<T>)>>,
    head: usize,
    len: usize,
}

impl<T: Copy> DelayLine<T> {
    fn new(capacity: usize) -> Self {
        Self {
            slots: vec![None; capacity.max(1)],
            head: 0,
            len: 0,
        }
    }

    /// Queues a frame; if full, the oldest frame is discarded (returns true then).
    fn push(&mut self, avail_ns: i64, frame: Frame<T>) -> bool {
        let cap = self.slots.len();
        let mut overflow = false;
        if self.len == cap {
            self.head = (self.head + 1) % cap;
            self.len -= 1;
            overflow = true;
        }
        let idx = (self.head + self.len) % cap;
        self.slots[idx] = Some((avail_ns, frame));
        self.len += 1;
        overflow
    }

    /// Removes every frame available at `t` (in FIFO order) and returns the newest of them.
    fn pop_ready(&mut self, t: i64) -> Option<Frame<T>> {
        let cap = self.slots.len();
        let mut out = None;
        while self.len > 0 {
            match self.slots[self.head] {
                Some((avail, frame)) if avail <= t => {
                    out = Some(frame);
                    self.slots[self.head] = None;
                    self.head = (self.head + 1) % cap;
                    self.len -= 1;
                }
                _ => break,
            }
        }
        out
    }

    fn clear(&mut self) {
        for s in self.slots.iter_mut() {
            *s = None;
        }
        self.head = 0;
        self.len = 0;
    }
}

/// Where a sensor's power is at one sample call ([`SensorFrontEnd::power_step`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PowerStep {
    /// Powered off (a `power_cycle` fault is active): no measurement.
    Off,
    /// First call after power-on: the sample clock restarted here; the sensor re-initialises.
    Booted,
    /// Running.
    On,
}

/// Frame handling and power state common to all sensors.
#[derive(Debug, Clone)]
pub struct SensorFrontEnd<T: Copy> {
    pub clock: SampleClock,
    powered: bool,
    booting: bool,
    latency_ns: i64,
    line: DelayLine<T>,
    last_pushed: Option<Frame<T>>,
    stuck: Option<(T, bool)>,
    current: SensorOutput<T>,
    seq: u32,
    fault_rng: DeviceRng,
    /// Frames lost because the latency line was full (should stay 0; counted, not logged,
    /// because this runs in the step thread).
    pub overflowed_frames: u64,
}

impl<T: Copy> SensorFrontEnd<T> {
    /// `max_extra_latency_ns` sizes the latency line so that an extra-latency fault up to that
    /// value loses no frame.
    pub fn new(
        clock: SampleClock,
        latency_ns: i64,
        max_extra_latency_ns: i64,
        initial_value: T,
        fault_rng: DeviceRng,
    ) -> Self {
        // The configuration bounds both spans (`config::MAX_FRAMES_IN_FLIGHT` periods each);
        // saturate anyway so that no input can overflow here.
        let span = latency_ns
            .max(0)
            .saturating_add(max_extra_latency_ns.max(0));
        let capacity = (span / clock.period_ns().max(1)).saturating_add(3) as usize;
        Self {
            clock,
            powered: true,
            booting: false,
            latency_ns: latency_ns.max(0),
            line: DelayLine::new(capacity),
            last_pushed: None,
            stuck: None,
            current: SensorOutput {
                t_meas: SimTime::ZERO,
                seq: 0,
                valid: false,
                fresh: false,
                faults: FaultFlags::NONE,
                bit_error_rate: 0.0,
                value: initial_value,
            },
            seq: 0,
            fault_rng,
            overflowed_frames: 0,
        }
    }

    /// Hands over a measurement taken at `t`, applying the frame faults of `faults`.
    pub fn emit(&mut self, t: i64, valid: bool, value: T, faults: &FaultState) {
        let frame = match self.last_pushed {
            Some(last) if faults.active(FaultTag::Frozen) => last,
            _ => {
                self.seq = self.seq.wrapping_add(1);
                let (value, valid) = if faults.active(FaultTag::Stuck) {
                    *self.stuck.get_or_insert(match self.last_pushed {
                        Some(last) => (last.value, last.valid),
                        None => (value, valid),
                    })
                } else {
                    self.stuck = None;
                    (value, valid)
                };
                Frame {
                    t_meas_ns: t,
                    seq: self.seq,
                    valid,
                    value,
                }
            }
        };
        if !faults.active(FaultTag::Stuck) {
            self.stuck = None;
        }
        if faults.active(FaultTag::Dropout) {
            return;
        }
        if faults.active(FaultTag::IntermittentDropout)
            && self.fault_rng.chance(faults.drop_probability)
        {
            return;
        }
        let avail = t
            .saturating_add(self.latency_ns)
            .saturating_add(faults.extra_latency_ns);
        if self.line.push(avail, frame) {
            self.overflowed_frames += 1;
        }
        self.last_pushed = Some(frame);
    }

    /// The output at `t`: the newest frame available by then (`fresh` if it arrived now).
    pub fn output(&mut self, t: i64, faults: &FaultState) -> SensorOutput<T> {
        if let Some(f) = self.line.pop_ready(t) {
            self.current.t_meas = SimTime::from_ns(f.t_meas_ns);
            self.current.seq = f.seq;
            self.current.valid = f.valid;
            self.current.value = f.value;
            self.current.fresh = true;
        } else {
            self.current.fresh = false;
        }
        self.current.faults = faults.flags();
        self.current.bit_error_rate = faults.bit_error_rate;
        self.current
    }

    /// The device boots at its first sample call (its clock restarts there), as after a
    /// power cycle.
    pub fn boot_at_first_sample(mut self) -> Self {
        self.booting = true;
        self
    }

    /// The power part of every sample call at `t`: off, just booted (the clock restarts at
    /// `t`), or on.
    pub fn power_step(&mut self, t: i64) -> PowerStep {
        if !self.powered {
            return PowerStep::Off;
        }
        if self.booting {
            self.booting = false;
            self.power_on(t);
            return PowerStep::Booted;
        }
        PowerStep::On
    }

    /// The power part of a sensor's `inject`: the rising edge of a `power_cycle` fault switches
    /// the sensor off. True if it did.
    pub fn on_injected(&mut self, rising: bool, tag: FaultTag) -> bool {
        if rising && tag == FaultTag::PowerCycle {
            self.powered = false;
            self.power_off();
            return true;
        }
        false
    }

    /// The power part of a sensor's `clear`: clearing an active `power_cycle` powers the
    /// sensor on, to boot at its next sample call. True if it did.
    pub fn on_cleared(&mut self, cleared: bool, tag: FaultTag) -> bool {
        if cleared && tag == FaultTag::PowerCycle {
            self.powered = true;
            self.booting = true;
            return true;
        }
        false
    }

    /// Power off: frames in flight are lost and the held output becomes invalid.
    pub fn power_off(&mut self) {
        self.line.clear();
        self.last_pushed = None;
        self.stuck = None;
        self.current.valid = false;
    }

    /// Power on at `t`: the first frame comes one sample period later.
    pub fn power_on(&mut self, t: i64) {
        self.clock.restart(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::devices::faults::SENSOR_FAULTS;
    use crate::devices::rng::Stream;

    #[test]
    fn clock_fires_on_or_after_nominal_times() {
        let mut c = SampleClock::new(100, 0);
        let fired: Vec<i64> = (0..1000).step_by(30).filter(|&t| c.due(t)).collect();
        assert_eq!(fired, vec![0, 120, 210, 300, 420, 510, 600, 720, 810, 900]);
    }

    #[test]
    fn latency_delays_frames() {
        let rng = DeviceRng::for_device(0, "x", Stream::Fault);
        let mut fe = SensorFrontEnd::new(SampleClock::new(10, 0), 25, 0, 0.0f64, rng);
        let faults = FaultState::new(SENSOR_FAULTS);
        let mut seen = Vec::new();
        for t in 0..100 {
            if fe.clock.due(t) {
                fe.emit(t, true, t as f64, &faults);
            }
            let o = fe.output(t, &faults);
            if o.fresh {
                seen.push((t, o.t_meas.as_ns()));
            }
        }
        assert_eq!(seen[0], (25, 0));
        assert_eq!(seen[1], (35, 10));
        assert!(seen.iter().all(|&(t, m)| t - m == 25));
        assert_eq!(fe.overflowed_frames, 0);
    }
}
