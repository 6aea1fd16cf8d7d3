//! The flight loop: read the unit, run a cycle, wait for the next one. In lockstep
//! (`--control`) the flight software advances the simulation itself (`RunUntil` the next
//! cycle's time); otherwise it follows the unit clock of the telemetry, so it flies at any
//! simulation speed.

use std::io::IsTerminal;
use std::time::{Duration, Instant};

use iadcs_protocol::unit::{Command as C, Response as R};

use crate::flight::{Flight, Mode};
use crate::link::{Control, LinkError, UnitLink};
use crate::telemetry::Reader;

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const DEG: f64 = std::f64::consts::PI / 180.0;

/// How a run ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Simulated seconds to fly (from the first reading); `None`: until the link fails.
    pub duration_s: Option<f64>,
    /// Consecutive failed cycles (a reading, a command or the step without an answer) before
    /// giving up.
    pub max_link_failures: u32,
    /// Print the live status line on stderr (on a terminal: one line rewritten; otherwise a
    /// line per `status_every_s` of simulated time).
    pub status: bool,
    pub status_every_s: f64,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            duration_s: None,
            max_link_failures: 20,
            status: true,
            status_every_s: 600.0,
        }
    }
}

/// A flight in progress: what the loop keeps between calls of [`Session::fly`] (a test or a
/// tool may act on the simulation between them).
#[derive(Debug)]
pub struct Session {
    reader: Reader,
    /// Lockstep: the unit clock's offset from the simulation time, ms.
    offset_ms: Option<i64>,
    start_ms: Option<i64>,
    wake_ms: Option<i64>,
    wall0: Instant,
    tty: bool,
    next_status_ms: i64,
    rate: ClockRate,
    /// The unit time of the last reading, ms.
    pub now_ms: i64,
}

impl Session {
    /// Puts the unit in Measurement mode; in lockstep (`control`), takes the first step if
    /// none was taken and reads the unit clock's offset from the simulation time.
    pub fn start(link: &mut dyn UnitLink, control: Option<&mut Control>) -> Result<Self, String> {
        let reader = Reader::default();
        let offset_ms = match control {
            Some(c) => {
                // Before its first step the unit has no sample (telemetry answers Busy).
                if c.status().map_err(|e| format!("control: {e}"))?.steps == 0 {
                    c.step(1).map_err(|e| format!("control: Step: {e}"))?;
                }
                let t_ns = c.status().map_err(|e| format!("control: {e}"))?.t_ns;
                // The clock only: a sensor reading here would take its frames' freshness.
                let now_ms = match link.call(C::GetStandardTm) {
                    Ok(R::GetStandardTm(s)) => i64::from(s.epoch_s) * 1000 + i64::from(s.epoch_ms),
                    Ok(r) => return Err(format!("unit: unexpected {r:?}")),
                    Err(e) => return Err(format!("unit: {e}")),
                };
                Some(now_ms - (t_ns / 1_000_000) as i64)
            }
            None => None,
        };
        match link.call(C::ModeMeasurement) {
            Ok(_) => {}
            Err(e) => return Err(format!("ModeMeasurement: {e}")),
        }
        Ok(Self {
            reader,
            offset_ms,
            start_ms: None,
            wake_ms: None,
            wall0: Instant::now(),
            tty: std::io::stderr().is_terminal(),
            next_status_ms: 0,
            rate: ClockRate::new(),
            now_ms: 0,
        })
    }

    /// Lockstep: the unit clock's offset from the simulation time, ms (unit ms − sim ms).
    pub fn sim_offset_ms(&self) -> Option<i64> {
        self.offset_ms
    }

    /// Simulated seconds since the first reading.
    pub fn elapsed_s(&self) -> f64 {
        self.start_ms
            .map_or(0.0, |t0| (self.now_ms - t0) as f64 * 1e-3)
    }

    /// Flies until `until_s` simulated seconds after the first reading (`None`: until the link
    /// fails).
    pub fn fly(
        &mut self,
        flight: &mut Flight,
        link: &mut dyn UnitLink,
        mut control: Option<&mut Control>,
        until_s: Option<f64>,
        opts: &RunOptions,
    ) -> Result<(), String> {
        let mut failures = 0u32;
        loop {
            // The end comes before the next cycle's reading (a reading not flown would lose its
            // frames' freshness for the next call).
            if let (Some(w), Some(t0), Some(d)) = (self.wake_ms, self.start_ms, until_s) {
                if (w - t0) as f64 * 1e-3 >= d {
                    break;
                }
            }
            // Outside lockstep the unit clock runs on its own: wait for the next cycle's time
            // (reading only the clock, so that no sensor frame is read and dropped).
            if let (Some(w), None) = (self.wake_ms, self.offset_ms) {
                wait_for_clock(link, w, &mut self.rate);
            }
            // A cycle fails when its reading, one of its commands or the step after it does;
            // `max_link_failures` failed cycles in a row end the flight (the actuators are
            // then switched off, if the unit still answers).
            let give_up = |flight: &mut Flight, link: &mut dyn UnitLink, n: u32, e: &str| {
                flight.actuators_off(link);
                format!("{n} cycles without the unit: {e}")
            };
            let r = match self.reader.read(link) {
                Ok(r) => r,
                Err(e) => {
                    failures += 1;
                    if failures >= opts.max_link_failures {
                        return Err(give_up(flight, link, failures, &e.to_string()));
                    }
                    std::thread::sleep(Duration::from_millis(10));
                    continue;
                }
            };
            self.now_ms = r.now_ms;
            let t0 = *self.start_ms.get_or_insert(r.now_ms);
            let elapsed_s = (r.now_ms - t0) as f64 * 1e-3;
            if until_s.is_some_and(|d| elapsed_s >= d) {
                break;
            }
            let mut ok = true;
            let next = match flight.cycle(&r, link) {
                Ok(n) => n,
                Err(e @ LinkError::Refused { .. }) => {
                    // A refused command is the unit's answer, not a lost link: logged, flown on.
                    eprintln!("adcs-fsw: t={elapsed_s:.1} s: {e}");
                    r.now_ms + 100
                }
                Err(e) => {
                    eprintln!("adcs-fsw: t={elapsed_s:.1} s: {e}");
                    ok = false;
                    failures += 1;
                    if failures >= opts.max_link_failures {
                        return Err(give_up(flight, link, failures, &e.to_string()));
                    }
                    r.now_ms + 100
                }
            };
            self.wake_ms = Some(next);
            if opts.status && r.now_ms >= self.next_status_ms {
                self.status_line(flight, r.now_ms, elapsed_s, opts);
            }
            if let (Some(c), Some(off)) = (control.as_deref_mut(), self.offset_ms) {
                let t_ns = ((next - off).max(0) as u64) * 1_000_000;
                if let Err(e) = c.run_until(t_ns) {
                    eprintln!("adcs-fsw: t={elapsed_s:.1} s: control: {e}");
                    ok = false;
                    failures += 1;
                    if failures >= opts.max_link_failures {
                        return Err(give_up(flight, link, failures, &format!("control: {e}")));
                    }
                }
            }
            if ok {
                failures = 0;
            }
        }
        if opts.status && self.tty {
            eprintln!();
        }
        Ok(())
    }

    fn status_line(&mut self, flight: &Flight, now_ms: i64, elapsed_s: f64, opts: &RunOptions) {
        let wall = self.wall0.elapsed().as_secs_f64().max(1e-9);
        let err = flight
            .error_estimate_rad(now_ms)
            .filter(|_| flight.mode() == Mode::Pointing)
            .map_or("-".to_string(), |e| format!("{:.1}\"", e / ARCSEC));
        let line = format!(
            "t={:>8.1} s  mode={:<12} |w|={:.4} deg/s  err={:<10} x{:.0} real time",
            elapsed_s,
            flight.mode().name(),
            flight.rate_radps / DEG,
            err,
            elapsed_s / wall
        );
        if self.tty {
            eprint!("\r{line}   ");
            self.next_status_ms = now_ms + 1000;
        } else {
            eprintln!("{line}");
            self.next_status_ms = now_ms + (opts.status_every_s * 1e3) as i64;
        }
    }
}

/// Flies `flight` on `link` (and `control` in lockstep) for `opts.duration_s` or until the
/// link is lost.
pub fn fly(
    flight: &mut Flight,
    link: &mut dyn UnitLink,
    mut control: Option<&mut Control>,
    opts: &RunOptions,
) -> Result<(), String> {
    let mut s = Session::start(link, control.as_deref_mut())?;
    s.fly(flight, link, control, opts.duration_s, opts)
}

/// The mode changes of a flight as CSV (`adcs-fsw --modes`, read by `adcs-hil plot`):
/// `t_s,event,mode,why`, in time order, `t_s` the simulation time of the cycle (its unit time
/// less `offset_ms`, [`Session::sim_offset_ms`]). `event` is `mode` for a mode change (`mode`
/// the mode entered, `why` the reason, its commas replaced: the file is never quoted) or
/// `converged` when pointing first converged; the first row is the mode it started in
/// (`start`), ([`crate::flight::Summary::converged_ms`]).
pub fn modes_csv(flight: &Flight, offset_ms: i64) -> String {
    let sum = &flight.summary;
    let mut rows: Vec<(i64, &str, &str, String)> = sum
        .transitions
        .iter()
        .map(|(t, _, to, why)| (*t, "mode", to.name(), why.replace([',', '\n', '\r'], ";")))
        .collect();
    // the mode the flight started in, at its first cycle
    let first = sum.transitions.first().map_or(flight.mode(), |t| t.1);
    rows.push((sum.start_ms, "mode", first.name(), "start".to_string()));
    if let Some(t) = sum.converged_ms {
        let why = "own error estimate below the hold threshold".to_string();
        rows.push((t, "converged", Mode::Pointing.name(), why));
    }
    rows.sort_by_key(|r| r.0); // stable: the start stays ahead of a change in its cycle
    let mut s = String::from("t_s,event,mode,why\n");
    for (t_ms, event, mode, why) in rows {
        let t_s = (t_ms - offset_ms) as f64 * 1e-3;
        s.push_str(&format!("{t_s},{event},{mode},{why}\n"));
    }
    s
}

/// How fast the unit clock runs against the wall clock, learnt from its readings (the
/// simulation may be paced at any speed; the flight software is not told which).
#[derive(Debug, Clone, Copy)]
struct ClockRate {
    last: Option<(Instant, i64)>,
    /// Unit-clock ms per wall ms.
    speed: f64,
}

impl ClockRate {
    fn new() -> Self {
        Self {
            last: None,
            speed: 1.0,
        }
    }

    fn observe(&mut self, unit_ms: i64) {
        let now = Instant::now();
        if let Some((t, ms)) = self.last {
            let wall_ms = now.duration_since(t).as_secs_f64() * 1e3;
            if wall_ms > 5.0 && unit_ms > ms {
                let s = (unit_ms - ms) as f64 / wall_ms;
                self.speed = (0.5 * self.speed + 0.5 * s).clamp(1e-3, 1e4);
                self.last = Some((now, unit_ms));
            }
        } else {
            self.last = Some((now, unit_ms));
        }
    }

    /// The wall time for `unit_ms` of the unit clock, at most 20 ms (then look again).
    fn wall_for(&self, unit_ms: i64) -> Duration {
        Duration::from_secs_f64((unit_ms as f64 / self.speed * 1e-3).clamp(2e-4, 0.02))
    }
}

/// Polls the unit clock until it reads `wake_ms`, sleeping the wall time left at the clock's
/// learnt rate (at most 20 ms at a time). Gives up after 2 s without an answer (the main loop
/// then counts the failure).
fn wait_for_clock(link: &mut dyn UnitLink, wake_ms: i64, rate: &mut ClockRate) {
    let mut silent = Instant::now();
    loop {
        match link.call(C::GetStandardTm) {
            Ok(R::GetStandardTm(s)) => {
                silent = Instant::now();
                let now = i64::from(s.epoch_s) * 1000 + i64::from(s.epoch_ms);
                rate.observe(now);
                if now >= wake_ms {
                    return;
                }
                std::thread::sleep(rate.wall_for(wake_ms - now));
            }
            _ => {
                if silent.elapsed() > Duration::from_secs(2) {
                    return;
                }
                std::thread::sleep(Duration::from_millis(10));
            }
        }
    }
}

/// The summary of a flight, as printed at its end.
pub fn summary_text(flight: &Flight) -> String {
    let s = &flight.summary;
    let rel = |t: Option<i64>| {
        t.map_or("never".to_string(), |t| {
            format!("{:.1} s", (t - s.start_ms) as f64 * 1e-3)
        })
    };
    let mut out = String::new();
    out += &format!("detumbled (rate < limit)   {}\n", rel(s.detumbled_ms));
    out += &format!("star tracker acquired      {}\n", rel(s.acquired_ms));
    out += &format!("pointing converged         {}\n", rel(s.converged_ms));
    match s.err_rms_rad() {
        Some(rms) => {
            out += &format!(
                "own error estimate         {:.1}\" rms, {:.1}\" max after convergence ({} cycles with the estimate holding)\n",
                rms / ARCSEC,
                s.err_max_rad / ARCSEC,
                s.err_count
            )
        }
        None => out += "own error estimate         - (never holding)\n",
    }
    out += &format!(
        "peak wheel momentum        {:.1} % of capacity\n",
        s.peak_wheel_fraction * 100.0
    );
    out += &format!("mode changes               {}\n", s.transitions.len());
    out += &format!("error-register reports     {}\n", s.device_faults);
    out
}
