//! Clock modes and the step pacer.
//!
//! `realtime` and `scaled:K` pace steps by **absolute** deadlines: step *n* is due at
//! `wall_0 + (t_n − t_0) / K`, computed from the anchor every time, and the thread sleeps with
//! `clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME)` (POSIX.1-2008). Oversleeping one step
//! therefore never shifts the next deadline, so error does not accumulate (a loop that sleeps
//! a fixed interval after each step drifts by the step's own run time every step). `fast`
//! never sleeps; `lockstep` never sleeps either: the step thread advances only when the control
//! channel grants steps, and that gate lives with the caller.
//!
//! The pacer is generic over a [`TimeSource`] so its deadline arithmetic is tested against a
//! fake clock, deterministically, without timing anything.

use std::fmt;
use std::str::FromStr;

/// Lowest and highest `scaled` factor (issue: 0.01 ≤ K ≤ 1000).
pub const SCALE_MIN: f64 = 0.01;
pub const SCALE_MAX: f64 = 1000.0;

/// How the step thread is paced.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ClockMode {
    /// One simulated second per wall second.
    Realtime,
    /// `K` simulated seconds per wall second.
    Scaled(f64),
    /// As fast as the step runs.
    Fast,
    /// Only when the control channel grants steps (`Step(n)`, `RunUntil`).
    Lockstep,
}

impl ClockMode {
    /// Simulated seconds per wall second, where the mode has one.
    pub fn speed(self) -> Option<f64> {
        match self {
            ClockMode::Realtime => Some(1.0),
            ClockMode::Scaled(k) => Some(k),
            ClockMode::Fast | ClockMode::Lockstep => None,
        }
    }
}

/// A clock mode string that is not one of `realtime`, `scaled:K`, `fast`, `lockstep`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ClockModeError {
    #[error("unknown clock mode `{0}`: expected realtime, scaled:K, fast or lockstep")]
    Unknown(String),
    #[error("scaled:K needs a number K, got `{0}`")]
    NotANumber(String),
    #[error("scale factor {0:e} outside {SCALE_MIN} ≤ K ≤ {SCALE_MAX}")]
    OutOfRange(f64),
}

/// Checks a scale factor (finite, within [`SCALE_MIN`, `SCALE_MAX`]).
pub fn check_scale(k: f64) -> Result<f64, ClockModeError> {
    if k.is_finite() && (SCALE_MIN..=SCALE_MAX).contains(&k) {
        Ok(k)
    } else {
        Err(ClockModeError::OutOfRange(k))
    }
}

impl FromStr for ClockMode {
    type Err = ClockModeError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "realtime" => Ok(ClockMode::Realtime),
            "fast" => Ok(ClockMode::Fast),
            "lockstep" => Ok(ClockMode::Lockstep),
            _ => match s.strip_prefix("scaled:") {
                Some(k) => {
                    let k: f64 = k
                        .trim()
                        .parse()
                        .map_err(|_| ClockModeError::NotANumber(k.to_string()))?;
                    check_scale(k).map(ClockMode::Scaled)
                }
                None => Err(ClockModeError::Unknown(s.to_string())),
            },
        }
    }
}

impl fmt::Display for ClockMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ClockMode::Realtime => f.write_str("realtime"),
            ClockMode::Scaled(k) => write!(f, "scaled:{k}"),
            ClockMode::Fast => f.write_str("fast"),
            ClockMode::Lockstep => f.write_str("lockstep"),
        }
    }
}

/// A monotonic wall clock the pacer reads and sleeps on.
pub trait TimeSource {
    /// Nanoseconds on a monotonic clock.
    fn now_ns(&self) -> u64;
    /// Sleeps until `now_ns() >= deadline_ns` (returns at once if already past).
    fn sleep_until_ns(&self, deadline_ns: u64);
}

/// `CLOCK_MONOTONIC`, with absolute-deadline sleeps.
#[derive(Clone, Copy, Debug, Default)]
pub struct MonotonicClock;

impl TimeSource for MonotonicClock {
    fn now_ns(&self) -> u64 {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid, writable timespec; CLOCK_MONOTONIC always exists on Linux.
        unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
        ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
    }

    fn sleep_until_ns(&self, deadline_ns: u64) {
        let ts = libc::timespec {
            tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t,
            tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long,
        };
        loop {
            // SAFETY: `ts` is a valid timespec; a null remainder is allowed with TIMER_ABSTIME.
            let rc = unsafe {
                libc::clock_nanosleep(
                    libc::CLOCK_MONOTONIC,
                    libc::TIMER_ABSTIME,
                    &ts,
                    std::ptr::null_mut(),
                )
            };
            // Absolute sleeps resume against the same deadline after a signal (EINTR).
            if rc != libc::EINTR {
                break;
            }
        }
    }
}

/// What one [`Pacer::wait`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tick {
    /// Wall time after the wait minus the step's deadline (0 in `fast`/`lockstep`).
    pub lateness_ns: u64,
    /// The deadline had already passed when the step asked to wait (the previous step ran
    /// past it).
    pub overrun: bool,
    /// The pacer was further behind than its bound and re-anchored (steps were not caught up).
    pub resynced: bool,
}

/// Paces steps of a simulation clock against a [`TimeSource`].
#[derive(Debug)]
pub struct Pacer<C: TimeSource> {
    clock: C,
    mode: ClockMode,
    /// Wall time of the anchor.
    wall_anchor_ns: u64,
    /// Simulation time of the anchor.
    sim_anchor_ns: i64,
    /// Behind by more than this and the pacer re-anchors instead of running steps back to back.
    max_behind_ns: u64,
    overruns: u64,
    resyncs: u64,
}

impl<C: TimeSource> Pacer<C> {
    /// A pacer anchored at the clock's now and simulation time `sim_ns`.
    pub fn new(clock: C, mode: ClockMode, sim_ns: i64, max_behind_ns: u64) -> Self {
        let wall_anchor_ns = clock.now_ns();
        Pacer {
            clock,
            mode,
            wall_anchor_ns,
            sim_anchor_ns: sim_ns,
            max_behind_ns,
            overruns: 0,
            resyncs: 0,
        }
    }

    pub fn mode(&self) -> ClockMode {
        self.mode
    }

    /// Switches mode (or speed) at simulation time `sim_ns`: the new pace starts from now.
    pub fn set_mode(&mut self, mode: ClockMode, sim_ns: i64) {
        self.mode = mode;
        self.anchor(sim_ns);
    }

    /// Re-anchors: `sim_ns` is due now (after a pause, or when resuming from lockstep).
    pub fn anchor(&mut self, sim_ns: i64) {
        self.wall_anchor_ns = self.clock.now_ns();
        self.sim_anchor_ns = sim_ns;
    }

    /// The wall deadline at which simulation time `sim_ns` is due, in paced modes.
    pub fn deadline_ns(&self, sim_ns: i64) -> Option<u64> {
        let k = self.mode.speed()?;
        let ahead = sim_ns.saturating_sub(self.sim_anchor_ns).max(0) as u64;
        let wall = if k == 1.0 {
            ahead
        } else {
            (ahead as f64 / k).round() as u64
        };
        Some(self.wall_anchor_ns.saturating_add(wall))
    }

    /// Waits until the step that starts at simulation time `sim_ns` is due, and says how late
    /// it was. Paced modes only sleep; `fast` and `lockstep` return at once.
    pub fn wait(&mut self, sim_ns: i64) -> Tick {
        let Some(deadline) = self.deadline_ns(sim_ns) else {
            return Tick {
                lateness_ns: 0,
                overrun: false,
                resynced: false,
            };
        };
        let now = self.clock.now_ns();
        let overrun = now > deadline;
        if overrun {
            self.overruns += 1;
            let behind = now - deadline;
            if behind > self.max_behind_ns {
                self.resyncs += 1;
                self.wall_anchor_ns = now;
                self.sim_anchor_ns = sim_ns;
                return Tick {
                    lateness_ns: behind,
                    overrun,
                    resynced: true,
                };
            }
        } else {
            self.clock.sleep_until_ns(deadline);
        }
        Tick {
            lateness_ns: self.clock.now_ns().saturating_sub(deadline),
            overrun,
            resynced: false,
        }
    }

    /// Steps that found their deadline already past.
    pub fn overruns(&self) -> u64 {
        self.overruns
    }

    /// Times the pacer fell further behind than its bound and re-anchored.
    pub fn resyncs(&self) -> u64 {
        self.resyncs
    }

    /// Simulation time minus scaled wall time since the anchor, ns (positive: ahead of the
    /// wall clock). `None` in unpaced modes.
    pub fn sim_minus_wall_ns(&self, sim_ns: i64) -> Option<i64> {
        let deadline = self.deadline_ns(sim_ns)? as i128;
        let now = self.clock.now_ns() as i128;
        let k = self.mode.speed()?;
        Some(((deadline - now) as f64 * k) as i64)
    }

    pub fn clock(&self) -> &C {
        &self.clock
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// A fake clock: `now` advances only by sleeps and by `work`, each by exact amounts.
    struct FakeClock {
        now: Cell<u64>,
        /// Oversleep added to every sleep (a scheduler that wakes late).
        oversleep: u64,
    }

    impl FakeClock {
        fn work(&self, ns: u64) {
            self.now.set(self.now.get() + ns);
        }
    }

    impl TimeSource for &FakeClock {
        fn now_ns(&self) -> u64 {
            self.now.get()
        }
        fn sleep_until_ns(&self, deadline_ns: u64) {
            if deadline_ns > self.now.get() {
                self.now.set(deadline_ns + self.oversleep);
            }
        }
    }

    #[test]
    fn parses_every_mode_and_refuses_the_rest() {
        assert_eq!("realtime".parse(), Ok(ClockMode::Realtime));
        assert_eq!("fast".parse(), Ok(ClockMode::Fast));
        assert_eq!("lockstep".parse(), Ok(ClockMode::Lockstep));
        assert_eq!("scaled:2.5".parse(), Ok(ClockMode::Scaled(2.5)));
        assert_eq!("scaled:0.01".parse(), Ok(ClockMode::Scaled(0.01)));
        assert_eq!("scaled:1000".parse(), Ok(ClockMode::Scaled(1000.0)));
        for bad in [
            "scaled:0.001",
            "scaled:1001",
            "scaled:nan",
            "scaled:inf",
            "scaled:-1",
        ] {
            assert!(
                matches!(bad.parse::<ClockMode>(), Err(ClockModeError::OutOfRange(_))),
                "{bad}"
            );
        }
        assert!(matches!(
            "scaled:x".parse::<ClockMode>(),
            Err(ClockModeError::NotANumber(_))
        ));
        assert!(matches!(
            "Realtime".parse::<ClockMode>(),
            Err(ClockModeError::Unknown(_))
        ));
        for m in [
            ClockMode::Realtime,
            ClockMode::Scaled(3.0),
            ClockMode::Fast,
            ClockMode::Lockstep,
        ] {
            assert_eq!(m.to_string().parse::<ClockMode>(), Ok(m));
        }
    }

    #[test]
    fn absolute_deadlines_do_not_accumulate_oversleep_or_work() {
        // Each step works 300 µs of a 1 ms period and every sleep wakes 50 µs late: a
        // relative sleep would drift 350 µs a step; absolute deadlines keep step n at n ms.
        let clock = FakeClock {
            now: Cell::new(1_000_000_000),
            oversleep: 50_000,
        };
        let dt = 1_000_000i64;
        let mut pacer = Pacer::new(&clock, ClockMode::Realtime, 0, 1_000_000_000);
        let t0 = clock.now.get();
        for n in 1..=10_000i64 {
            let tick = pacer.wait(n * dt);
            assert_eq!(tick.lateness_ns, 50_000, "step {n}");
            assert!(!tick.overrun);
            clock.work(300_000);
        }
        // After the last wait, wall = t0 + 10 s + 50 µs + 300 µs of the last step's work.
        assert_eq!(clock.now.get() - t0, 10_000 * 1_000_000 + 350_000);
        assert_eq!(pacer.overruns(), 0);
    }

    #[test]
    fn scaled_mode_runs_k_times_faster_and_switches_from_now() {
        let clock = FakeClock {
            now: Cell::new(0),
            oversleep: 0,
        };
        let mut pacer = Pacer::new(&clock, ClockMode::Scaled(4.0), 0, u64::MAX);
        pacer.wait(4_000_000_000); // 4 s of sim at K = 4: 1 s of wall
        assert_eq!(clock.now.get(), 1_000_000_000);
        pacer.set_mode(ClockMode::Scaled(0.5), 4_000_000_000);
        pacer.wait(5_000_000_000); // 1 s more at K = 0.5: 2 s of wall
        assert_eq!(clock.now.get(), 3_000_000_000);
        pacer.set_mode(ClockMode::Fast, 5_000_000_000);
        pacer.wait(1_000_000_000_000);
        assert_eq!(clock.now.get(), 3_000_000_000, "fast never sleeps");
    }

    #[test]
    fn overruns_are_counted_and_a_long_stall_resyncs() {
        let clock = FakeClock {
            now: Cell::new(0),
            oversleep: 0,
        };
        let dt = 10_000_000i64; // 10 ms
        let mut pacer = Pacer::new(&clock, ClockMode::Realtime, 0, 100_000_000);
        pacer.wait(dt);
        clock.work(15_000_000); // the step ran 15 ms: the next deadline (20 ms) is past
        let t = pacer.wait(2 * dt);
        assert!(t.overrun && !t.resynced);
        assert_eq!(t.lateness_ns, 5_000_000);
        clock.work(500_000_000); // a 0.5 s stall: beyond the 0.1 s bound
        let t = pacer.wait(3 * dt);
        assert!(t.overrun && t.resynced);
        assert_eq!(pacer.resyncs(), 1);
        // After the resync the next step is due one period after the stall ended.
        let before = clock.now.get();
        let t = pacer.wait(4 * dt);
        assert!(!t.overrun);
        assert_eq!(clock.now.get() - before, dt as u64);
        assert_eq!(pacer.overruns(), 2);
    }

    #[test]
    fn monotonic_clock_sleeps_to_an_absolute_deadline() {
        let c = MonotonicClock;
        let t0 = c.now_ns();
        c.sleep_until_ns(t0 + 2_000_000);
        assert!(c.now_ns() >= t0 + 2_000_000, "woke before the deadline");
        c.sleep_until_ns(t0); // past: returns at once
    }
}
