//! The step thread's loop: between steps it drains the control and request queues, then waits
//! for the step's deadline ([`Pacer`]), steps, and records its lateness.
//!
//! It talks to the I/O side only through bounded lock-free SPSC queues (`rtrb`): requests and
//! control messages in, outputs out. A full output queue is a counted drop, never a block. When
//! it has nothing to do (paused, or lockstep with no steps granted) it parks the thread; the
//! I/O side unparks it after pushing ([`Wake`]). After start-up nothing here allocates, locks a
//! mutex or does I/O (checked by `tests/rt_step_loop.rs` with a counting allocator).
//!
//! Ordering, for determinism: every request and control message that is in the queues when the
//! loop looks is handled before the next step, so in lockstep "command, then `Step(1)`" always
//! applies the command before that step. A `Step(n)` / `RunUntil(t)` is answered (an
//! [`Event::StepsDone`] event) when its steps are done, with the new simulation time.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::Thread;
use std::time::Duration;

use super::clock::{ClockMode, Pacer, TimeSource};
use super::lateness::{LatenessHistogram, LatenessSummary};

/// What the step thread steps: the simulation, or a test double.
pub trait Stepper {
    /// A request handled between steps (e.g. a decoded unit command with its reply address).
    type Request;
    /// What the stepper emits (responses, telemetry, recorder rows).
    type Output;
    /// Simulation time now, ns since the scenario epoch.
    fn sim_ns(&self) -> i64;
    /// The fixed step, ns.
    fn step_ns(&self) -> i64;
    /// Handles one request between steps.
    fn handle(&mut self, req: Self::Request, out: &mut Outbox<Self::Output>);
    /// Advances one step; an error ends the run (re-entry, a runaway, a non-finite state).
    fn step(&mut self, out: &mut Outbox<Self::Output>) -> Result<(), StepFailed>;
}

/// The run cannot go on; the message says why.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepFailed(pub &'static str);

/// A control message (from the simulator-control channel), with the caller's token for the
/// answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Control {
    Pause,
    Resume,
    /// Lockstep: grant `n` steps; answered with [`Event::StepsDone`] when they are done.
    Step {
        n: u32,
        token: u64,
    },
    /// Lockstep: run until simulation time `t_ns`; answered like `Step`.
    RunUntil {
        t_ns: i64,
        token: u64,
    },
    SetClock(ClockMode),
    /// A status snapshot, answered with [`Event::Status`].
    Status {
        token: u64,
    },
    Stop,
}

/// What the loop itself reports on the event queue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Event {
    StepsDone {
        token: u64,
        sim_ns: i64,
    },
    /// A `Step`/`RunUntil` refused because another is still running (answered `Busy`).
    Refused {
        token: u64,
    },
    Status {
        token: u64,
        status: LoopStatus,
    },
    /// The run ended; the last event the loop sends.
    Stopped {
        reason: StopReason,
        status: LoopStatus,
    },
}

/// Figures the loop publishes for a live display (`adcs-hil run`'s status line): relaxed
/// atomics, refreshed at most every [`GAUGE_PERIOD_NS`] of wall time, so that the quantile's
/// scan of the histogram stays off most steps.
#[derive(Debug, Default)]
pub struct LoopGauges {
    /// 99th-percentile lateness of the paced steps so far, ns (0 before the first).
    pub p99_ns: AtomicU64,
    /// Paced steps measured.
    pub samples: AtomicU64,
}

/// How often [`LoopGauges`] is refreshed, ns of wall time.
pub const GAUGE_PERIOD_NS: u64 = 200_000_000;

/// A snapshot of the loop's counters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopStatus {
    pub sim_ns: i64,
    pub steps: u64,
    pub mode: ClockMode,
    pub paused: bool,
    pub overruns: u64,
    pub resyncs: u64,
    pub lateness: Option<LatenessSummary>,
    /// Outputs and events dropped on a full queue.
    pub dropped_outputs: u64,
    pub dropped_events: u64,
}

/// Why the loop ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// A `Stop` control message.
    Requested,
    /// The stop flag (SIGINT/SIGTERM).
    Signal,
    /// The configured duration was reached.
    Duration,
    /// The stepper failed.
    Failed(StepFailed),
}

/// The producer side of an output queue: a push that finds it full is counted, not blocked.
pub struct Outbox<T> {
    tx: rtrb::Producer<T>,
    dropped: u64,
    /// Values queued so far (for waking the consumer only when there is something new).
    pushed: u64,
}

impl<T> Outbox<T> {
    pub fn new(tx: rtrb::Producer<T>) -> Self {
        Outbox {
            tx,
            dropped: 0,
            pushed: 0,
        }
    }

    /// Queues `v`; `false` (and one more drop counted) when the queue is full.
    pub fn push(&mut self, v: T) -> bool {
        match self.tx.push(v) {
            Ok(()) => {
                self.pushed += 1;
                true
            }
            Err(_) => {
                self.dropped += 1;
                false
            }
        }
    }

    pub fn dropped(&self) -> u64 {
        self.dropped
    }
}

/// How the I/O side wakes a parked step thread after pushing to its queues.
#[derive(Clone, Debug)]
pub struct Wake(Thread);

impl Wake {
    /// The calling thread's waker (call on the step thread before handing it out).
    pub fn current() -> Self {
        Wake(std::thread::current())
    }

    /// The waker of another thread (e.g. a consumer spawned before the loop).
    pub fn of(t: Thread) -> Self {
        Wake(t)
    }

    pub fn wake(&self) {
        self.0.unpark();
    }
}

/// The queues and limits a loop runs with.
pub struct StepLoop<S: Stepper, C: TimeSource> {
    pub stepper: S,
    pacer: Pacer<C>,
    /// One queue per producer (each link's receiver), drained in order.
    requests: Vec<rtrb::Consumer<S::Request>>,
    control: rtrb::Consumer<Control>,
    outputs: Outbox<S::Output>,
    /// The consumer of the outputs and events, woken when a step or drain queued something.
    notify: Option<Wake>,
    /// Outputs + events queued when the consumer was last woken.
    notified: u64,
    events: Outbox<Event>,
    stop_flag: Arc<AtomicBool>,
    /// End of the run (simulation time), if any.
    end_ns: Option<i64>,
    lateness: LatenessHistogram,
    steps: u64,
    paused: bool,
    /// Lockstep: steps granted and not yet run, and the token to answer when they are done.
    granted: u64,
    grant_token: Option<u64>,
    run_until_ns: Option<i64>,
    /// How long to park when idle before looking at the stop flag again.
    idle_park: Duration,
    /// Where to publish the live figures, and when they were last published (wall ns).
    gauges: Option<(Arc<LoopGauges>, u64)>,
    /// Lockstep: how long to spin on the queues before parking (a parked thread takes a
    /// futex wake-up, tens of µs, to see the next `Step`).
    spin: Duration,
}

impl<S: Stepper, C: TimeSource> StepLoop<S, C> {
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        stepper: S,
        pacer: Pacer<C>,
        requests: Vec<rtrb::Consumer<S::Request>>,
        control: rtrb::Consumer<Control>,
        outputs: rtrb::Producer<S::Output>,
        events: rtrb::Producer<Event>,
        stop_flag: Arc<AtomicBool>,
        end_ns: Option<i64>,
    ) -> Self {
        StepLoop {
            stepper,
            pacer,
            requests,
            control,
            outputs: Outbox::new(outputs),
            notify: None,
            notified: 0,
            events: Outbox::new(events),
            stop_flag,
            end_ns,
            lateness: LatenessHistogram::new(),
            steps: 0,
            paused: false,
            granted: 0,
            grant_token: None,
            run_until_ns: None,
            idle_park: Duration::from_millis(5),
            spin: Duration::ZERO,
            gauges: None,
        }
    }

    /// In lockstep, spin up to `d` on the queues before parking when idle (0: park at once).
    pub fn spin(mut self, d: Duration) -> Self {
        self.spin = d;
        self
    }

    /// Publish the live figures to `g` (lateness p99, at most every [`GAUGE_PERIOD_NS`]).
    pub fn gauges(mut self, g: Arc<LoopGauges>) -> Self {
        self.gauges = Some((g, 0));
        self
    }

    /// After a paced step: refreshes the gauges if their period has passed.
    fn publish_gauges(&mut self) {
        let Some((g, last)) = &mut self.gauges else {
            return;
        };
        let now = self.pacer.clock().now_ns();
        if now.saturating_sub(*last) < GAUGE_PERIOD_NS {
            return;
        }
        *last = now;
        let p99 = self.lateness.quantile_ns(0.99).unwrap_or(0);
        g.p99_ns.store(p99, Ordering::Relaxed);
        g.samples.store(self.lateness.count(), Ordering::Relaxed);
    }

    /// Whether a control message or a request is waiting.
    fn pending(&self) -> bool {
        !self.control.is_empty() || self.requests.iter().any(|q| !q.is_empty())
    }

    /// Wakes `w` (the thread that consumes outputs and events) when a step or a drain has
    /// queued something for it.
    pub fn notify(mut self, w: Wake) -> Self {
        self.notify = Some(w);
        self
    }

    /// Wakes the consumer if anything was queued since it was last woken (an unpark of a
    /// parked thread is a futex system call: not one per step when nothing is sent).
    fn wake_consumer(&mut self) {
        let n = self.outputs.pushed + self.events.pushed;
        if n != self.notified {
            self.notified = n;
            if let Some(w) = &self.notify {
                w.wake();
            }
        }
    }

    pub fn status(&self) -> LoopStatus {
        LoopStatus {
            sim_ns: self.stepper.sim_ns(),
            steps: self.steps,
            mode: self.pacer.mode(),
            paused: self.paused,
            overruns: self.pacer.overruns(),
            resyncs: self.pacer.resyncs(),
            lateness: self.lateness.summary(),
            dropped_outputs: self.outputs.dropped(),
            dropped_events: self.events.dropped(),
        }
    }

    /// The lateness of every paced step so far.
    pub fn lateness(&self) -> &LatenessHistogram {
        &self.lateness
    }

    /// Handles every queued control message and request; `Some` when the loop must stop.
    fn drain(&mut self) -> Option<StopReason> {
        let mut handled = false;
        while let Ok(c) = self.control.pop() {
            handled = true;
            match c {
                // Pause ends a running Step/RunUntil (answered); in lockstep it changes
                // nothing else (the plant only moves on grants anyway).
                Control::Pause => {
                    self.finish_grant();
                    if self.pacer.mode() != ClockMode::Lockstep {
                        self.paused = true;
                    }
                }
                Control::Resume => {
                    if self.paused {
                        self.paused = false;
                        self.pacer.anchor(self.stepper.sim_ns());
                    }
                }
                Control::Step { token, .. } | Control::RunUntil { token, .. }
                    if self.grant_token.is_some() =>
                {
                    self.events.push(Event::Refused { token });
                }
                Control::Step { n, token } => {
                    if self.paused {
                        self.pacer.anchor(self.stepper.sim_ns());
                    }
                    self.granted += u64::from(n);
                    self.grant_token = Some(token);
                    self.run_until_ns = None;
                    if n == 0 {
                        self.finish_grant();
                    }
                }
                Control::RunUntil { t_ns, token } => {
                    if self.paused {
                        self.pacer.anchor(self.stepper.sim_ns());
                    }
                    self.run_until_ns = Some(t_ns);
                    self.grant_token = Some(token);
                    self.granted = 0;
                    if self.stepper.sim_ns() >= t_ns {
                        self.finish_grant();
                    }
                }
                Control::SetClock(mode) => self.pacer.set_mode(mode, self.stepper.sim_ns()),
                Control::Status { token } => {
                    let status = self.status();
                    self.events.push(Event::Status { token, status });
                }
                Control::Stop => return Some(StopReason::Requested),
            }
        }
        for q in self.requests.iter_mut() {
            while let Ok(r) = q.pop() {
                handled = true;
                self.stepper.handle(r, &mut self.outputs);
            }
        }
        if handled {
            self.wake_consumer();
        }
        None
    }

    fn finish_grant(&mut self) {
        if let Some(token) = self.grant_token.take() {
            let sim_ns = self.stepper.sim_ns();
            self.events.push(Event::StepsDone { token, sim_ns });
        }
        self.granted = 0;
        self.run_until_ns = None;
    }

    /// May the next step run now (clock mode, pause, grants)? A `Step`/`RunUntil` grant runs
    /// in every mode, paused or not (paced as the clock mode says).
    fn may_step(&self) -> bool {
        if self.granted > 0 || self.run_until_ns.is_some() {
            return true;
        }
        if self.paused {
            return false;
        }
        self.pacer.mode() != ClockMode::Lockstep
    }

    /// After a step: counts down the grant; when it is done, answers it and (outside lockstep,
    /// where the plant would otherwise run on) pauses, as SPEC §7 says ("then pause").
    fn after_step(&mut self) {
        let done = if let Some(t) = self.run_until_ns {
            self.stepper.sim_ns() >= t
        } else if self.granted > 0 {
            self.granted -= 1;
            self.granted == 0
        } else {
            false
        };
        if done {
            self.finish_grant();
            if self.pacer.mode() != ClockMode::Lockstep {
                self.paused = true;
            }
        }
    }

    /// Runs until stopped; the last event on the queue is [`Event::Stopped`].
    pub fn run(&mut self) -> StopReason {
        let reason = loop {
            if self.stop_flag.load(Ordering::Relaxed) {
                break StopReason::Signal;
            }
            if let Some(r) = self.drain() {
                break r;
            }
            if let Some(end) = self.end_ns {
                if self.stepper.sim_ns() >= end {
                    break StopReason::Duration;
                }
            }
            if !self.may_step() {
                if self.pacer.mode() == ClockMode::Lockstep && !self.spin.is_zero() {
                    let t0 = std::time::Instant::now();
                    while !self.pending() && t0.elapsed() < self.spin {
                        std::hint::spin_loop();
                    }
                    if self.pending() {
                        continue;
                    }
                }
                std::thread::park_timeout(self.idle_park);
                continue;
            }
            let next_ns = self.stepper.sim_ns() + self.stepper.step_ns();
            let paced = self.pacer.mode().speed().is_some();
            // Pace to the end of the step: the plant must not run ahead of the wall clock.
            let tick = self.pacer.wait(next_ns);
            if paced {
                self.lateness.record(tick.lateness_ns);
                self.publish_gauges();
            }
            if let Err(e) = self.stepper.step(&mut self.outputs) {
                self.wake_consumer();
                break StopReason::Failed(e);
            }
            self.steps += 1;
            self.after_step();
            self.wake_consumer();
        };
        let status = self.status();
        // The last event must get through: the I/O side drains while the loop runs, so wait
        // (bounded) for room rather than drop it.
        let stopped = Event::Stopped { reason, status };
        for _ in 0..1000 {
            if self.events.push(stopped) {
                self.wake_consumer();
                return reason;
            }
            // (a failed push counted a drop: the last attempt's is the one that stands)
            self.events.dropped -= 1;
            std::thread::sleep(Duration::from_millis(1));
        }
        self.events.dropped += 1;
        reason
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rt::clock::MonotonicClock;

    /// What the test stepper emits: which request it handled, and at what time it stepped.
    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Out {
        Handled { req: u32, sim_ns: i64 },
        Stepped { sim_ns: i64 },
    }

    struct Counter {
        t_ns: i64,
        dt_ns: i64,
        fail_at_ns: Option<i64>,
        emit_steps: bool,
    }

    impl Stepper for Counter {
        type Request = u32;
        type Output = Out;
        fn sim_ns(&self) -> i64 {
            self.t_ns
        }
        fn step_ns(&self) -> i64 {
            self.dt_ns
        }
        fn handle(&mut self, req: u32, out: &mut Outbox<Out>) {
            out.push(Out::Handled {
                req,
                sim_ns: self.t_ns,
            });
        }
        fn step(&mut self, out: &mut Outbox<Out>) -> Result<(), StepFailed> {
            if Some(self.t_ns) == self.fail_at_ns {
                return Err(StepFailed("re-entry"));
            }
            self.t_ns += self.dt_ns;
            if self.emit_steps {
                out.push(Out::Stepped { sim_ns: self.t_ns });
            }
            Ok(())
        }
    }

    struct Harness {
        req_tx: rtrb::Producer<u32>,
        ctl_tx: rtrb::Producer<Control>,
        out_rx: rtrb::Consumer<Out>,
        ev_rx: rtrb::Consumer<Event>,
        stop: Arc<AtomicBool>,
        wake: Wake,
        handle: std::thread::JoinHandle<(StopReason, u64)>,
    }

    fn start(mode: ClockMode, end_ns: Option<i64>, fail_at_ns: Option<i64>, cap: usize) -> Harness {
        let (req_tx, req_rx) = rtrb::RingBuffer::new(64);
        let (ctl_tx, ctl_rx) = rtrb::RingBuffer::new(64);
        let (out_tx, out_rx) = rtrb::RingBuffer::new(cap);
        let (ev_tx, ev_rx) = rtrb::RingBuffer::new(64);
        let stop = Arc::new(AtomicBool::new(false));
        let stop2 = stop.clone();
        let (wake_tx, wake_rx) = std::sync::mpsc::channel();
        let handle = std::thread::spawn(move || {
            wake_tx.send(Wake::current()).unwrap();
            let stepper = Counter {
                t_ns: 0,
                dt_ns: 10_000_000,
                fail_at_ns,
                emit_steps: true,
            };
            let pacer = Pacer::new(MonotonicClock, mode, 0, 1_000_000_000);
            let mut l = StepLoop::new(
                stepper,
                pacer,
                vec![req_rx],
                ctl_rx,
                out_tx,
                ev_tx,
                stop2,
                end_ns,
            );
            let r = l.run();
            (r, l.outputs.dropped())
        });
        let wake = wake_rx.recv().unwrap();
        Harness {
            req_tx,
            ctl_tx,
            out_rx,
            ev_rx,
            stop,
            wake,
            handle,
        }
    }

    fn next_event(h: &mut Harness) -> Event {
        for _ in 0..10_000 {
            if let Ok(e) = h.ev_rx.pop() {
                return e;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        panic!("no event within 10 s");
    }

    fn drain(h: &mut Harness) -> Vec<Out> {
        let mut v = Vec::new();
        while let Ok(o) = h.out_rx.pop() {
            v.push(o);
        }
        v
    }

    /// A realtime run of 0.5 s publishes its lateness p99 (at its first paced step, then every
    /// 200 ms);
    /// a fast run, which measures no lateness, publishes nothing.
    #[test]
    fn paced_steps_publish_the_lateness_gauges() {
        for (mode, paced) in [(ClockMode::Realtime, true), (ClockMode::Fast, false)] {
            let (_req_tx, req_rx) = rtrb::RingBuffer::<u32>::new(4);
            let (_ctl_tx, ctl_rx) = rtrb::RingBuffer::new(4);
            let (out_tx, _out_rx) = rtrb::RingBuffer::new(4);
            let (ev_tx, _ev_rx) = rtrb::RingBuffer::new(4);
            let stepper = Counter {
                t_ns: 0,
                dt_ns: 10_000_000,
                fail_at_ns: None,
                emit_steps: false,
            };
            let pacer = Pacer::new(MonotonicClock, mode, 0, 1_000_000_000);
            let g = Arc::new(LoopGauges::default());
            let stop = Arc::new(AtomicBool::new(false));
            let mut l = StepLoop::new(
                stepper,
                pacer,
                vec![req_rx],
                ctl_rx,
                out_tx,
                ev_tx,
                stop,
                Some(500_000_000),
            )
            .gauges(g.clone());
            assert_eq!(l.run(), StopReason::Duration);
            let (n, p99) = (
                g.samples.load(Ordering::Relaxed),
                g.p99_ns.load(Ordering::Relaxed),
            );
            println!("{mode}: {n} samples published, p99 {p99} ns");
            if paced {
                assert!((1..=50).contains(&n), "{n}");
                assert!(p99 > 0 && p99 <= l.lateness().max_ns(), "{p99}");
            } else {
                assert_eq!((n, p99), (0, 0));
            }
        }
    }

    #[test]
    fn lockstep_handles_a_command_before_the_step_that_follows_it() {
        let mut h = start(ClockMode::Lockstep, None, None, 1024);
        for k in 0..50u32 {
            h.req_tx.push(k).unwrap();
            h.ctl_tx
                .push(Control::Step {
                    n: 1,
                    token: u64::from(k),
                })
                .unwrap();
            h.wake.wake();
            let e = next_event(&mut h);
            let t = i64::from(k + 1) * 10_000_000;
            assert_eq!(
                e,
                Event::StepsDone {
                    token: u64::from(k),
                    sim_ns: t
                }
            );
            assert_eq!(
                drain(&mut h),
                [
                    Out::Handled {
                        req: k,
                        sim_ns: t - 10_000_000
                    },
                    Out::Stepped { sim_ns: t }
                ],
                "round {k}"
            );
        }
        // Nothing runs without a grant.
        std::thread::sleep(Duration::from_millis(30));
        assert!(drain(&mut h).is_empty());
        h.ctl_tx.push(Control::Step { n: 7, token: 99 }).unwrap();
        h.wake.wake();
        assert_eq!(
            next_event(&mut h),
            Event::StepsDone {
                token: 99,
                sim_ns: 570_000_000
            }
        );
        h.ctl_tx
            .push(Control::RunUntil {
                t_ns: 1_000_000_000,
                token: 100,
            })
            .unwrap();
        h.wake.wake();
        assert_eq!(
            next_event(&mut h),
            Event::StepsDone {
                token: 100,
                sim_ns: 1_000_000_000
            }
        );
        assert_eq!(drain(&mut h).len(), 7 + 43);
        h.ctl_tx.push(Control::Status { token: 5 }).unwrap();
        h.wake.wake();
        match next_event(&mut h) {
            Event::Status { token: 5, status } => {
                assert_eq!(status.steps, 100);
                assert_eq!(status.sim_ns, 1_000_000_000);
                assert_eq!(status.mode, ClockMode::Lockstep);
            }
            e => panic!("{e:?}"),
        }
        h.ctl_tx.push(Control::Stop).unwrap();
        h.wake.wake();
        assert!(matches!(
            next_event(&mut h),
            Event::Stopped {
                reason: StopReason::Requested,
                ..
            }
        ));
        assert_eq!(h.handle.join().unwrap().0, StopReason::Requested);
    }

    #[test]
    fn fast_mode_runs_to_the_end_and_counts_drops_on_a_full_queue() {
        // 1000 steps into an output queue of 16 that nobody reads: 984 drops, no block.
        let h = start(ClockMode::Fast, Some(10_000_000_000), None, 16);
        let (reason, dropped) = h.handle.join().unwrap();
        assert_eq!(reason, StopReason::Duration);
        assert_eq!(dropped, 1000 - 16);
    }

    #[test]
    fn a_failed_step_and_the_stop_flag_end_the_run() {
        let h = start(ClockMode::Fast, None, Some(50_000_000), 1024);
        assert_eq!(
            h.handle.join().unwrap().0,
            StopReason::Failed(StepFailed("re-entry"))
        );
        let mut h = start(ClockMode::Lockstep, None, None, 1024);
        h.stop.store(true, Ordering::Relaxed);
        h.wake.wake();
        assert!(matches!(
            next_event(&mut h),
            Event::Stopped {
                reason: StopReason::Signal,
                ..
            }
        ));
        h.handle.join().unwrap();
    }

    #[test]
    fn pause_holds_and_resume_continues_a_paced_run() {
        let mut h = start(ClockMode::Scaled(1000.0), None, None, 1 << 16);
        // The Status answer proves the Pause before it was handled (one FIFO control queue).
        h.ctl_tx.push(Control::Pause).unwrap();
        h.ctl_tx.push(Control::Status { token: 0 }).unwrap();
        h.wake.wake();
        match next_event(&mut h) {
            Event::Status { status, .. } => assert!(status.paused),
            e => panic!("{e:?}"),
        }
        drain(&mut h);
        std::thread::sleep(Duration::from_millis(30));
        assert!(drain(&mut h).is_empty(), "stepped while paused");
        h.ctl_tx.push(Control::Resume).unwrap();
        h.wake.wake();
        let mut resumed = false;
        for _ in 0..10_000 {
            if !drain(&mut h).is_empty() {
                resumed = true;
                break;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        assert!(resumed, "no step within 10 s of resume");
        h.ctl_tx.push(Control::Status { token: 1 }).unwrap();
        match next_event(&mut h) {
            Event::Status { status, .. } => {
                assert!(status.lateness.is_some(), "paced steps record lateness");
                assert_eq!(status.mode, ClockMode::Scaled(1000.0));
            }
            e => panic!("{e:?}"),
        }
        h.ctl_tx.push(Control::Stop).unwrap();
        h.wake.wake();
        h.handle.join().unwrap();
    }
}
