//! The dispatcher thread: takes the step thread's outputs (replies, pushed telemetry, control
//! replies) and events (steps done, status, stopped), frames them and sends them on their
//! links. The step thread wakes it after every step and drain, so a sample's telemetry leaves
//! within microseconds of the step that produced it.

use std::net::SocketAddr;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use iadcs_protocol::sim::{self, RunState, SimStatus};
use iadcs_protocol::{udp, unit, MessageSet};

use super::counters::LinkCounters;
use super::links::LinkSet;
use super::messages::Output;
use super::recorder::{wall_ns, CaptureIface, WireRecord};
use super::Shared;
use crate::devices::faults::BitFlipper;
use crate::devices::DeviceId;
use crate::link::udp::Pending;
use crate::link::Peer;
use crate::pcapng::Direction;
use crate::rt::clock::{ClockMode, MonotonicClock, TimeSource};
use crate::rt::lateness::LatenessHistogram;
use crate::rt::step_loop::{Event, LoopStatus, StopReason};

/// The dispatcher's view of the links and the step thread's queues.
pub struct Dispatcher {
    pub outputs: rtrb::Consumer<Output>,
    pub events: rtrb::Consumer<Event>,
    pub links: LinkSet,
    pub pending: Arc<Pending>,
    pub shared: Arc<Shared>,
    pub capture: std::sync::mpsc::SyncSender<WireRecord>,
    buf: [u8; udp::MAX_FRAME],
    started: std::time::Instant,
    /// Time from the step thread producing a unit message to its send call returning, ns:
    /// replies and pushed telemetry (the sample-to-wire latency of subscribed telemetry).
    pub to_wire: LatenessHistogram,
    pub to_wire_pushed: LatenessHistogram,
    /// The unit link's wire bit-flip stream (seeded from the scenario: reproducible).
    flipper: BitFlipper,
}

/// Wire value of a clock mode.
pub fn wire_clock(m: ClockMode) -> (sim::ClockMode, f32) {
    match m {
        ClockMode::Realtime => (sim::ClockMode::Realtime, 1.0),
        ClockMode::Scaled(k) => (sim::ClockMode::Scaled, k as f32),
        ClockMode::Fast => (sim::ClockMode::Fast, 0.0),
        ClockMode::Lockstep => (sim::ClockMode::Lockstep, 0.0),
    }
}

impl Dispatcher {
    pub fn new(
        outputs: rtrb::Consumer<Output>,
        events: rtrb::Consumer<Event>,
        links: LinkSet,
        pending: Arc<Pending>,
        shared: Arc<Shared>,
        capture: std::sync::mpsc::SyncSender<WireRecord>,
        seed: u64,
    ) -> Self {
        Dispatcher {
            outputs,
            events,
            links,
            pending,
            shared,
            capture,
            buf: [0; udp::MAX_FRAME],
            started: std::time::Instant::now(),
            to_wire: LatenessHistogram::new(),
            to_wire_pushed: LatenessHistogram::new(),
            flipper: BitFlipper::new(seed, DeviceId::Unit),
        }
    }

    /// Runs until the loop's `Stopped` event; returns it (reason and final status).
    pub fn run(&mut self) -> (StopReason, LoopStatus) {
        loop {
            let mut busy = false;
            while let Ok(o) = self.outputs.pop() {
                busy = true;
                self.output(o);
            }
            while let Ok(e) = self.events.pop() {
                busy = true;
                if let Some(stopped) = self.event(e) {
                    // Everything the step thread produced before it stopped goes out too.
                    while let Ok(o) = self.outputs.pop() {
                        self.output(o);
                    }
                    return stopped;
                }
            }
            if !busy {
                std::thread::park_timeout(Duration::from_millis(5));
            }
        }
    }

    fn capture_udp(
        &self,
        iface: CaptureIface,
        local: Option<SocketAddr>,
        to: SocketAddr,
        n: usize,
    ) {
        let Some(local) = local else { return };
        let r = WireRecord::Udp {
            iface,
            dir: Direction::Out,
            src: local,
            dst: to,
            wall_ns: wall_ns(),
            sim_ns: self.shared.sim_ns(),
            data: self.buf[..n].to_vec(),
        };
        if self.capture.try_send(r).is_err() {
            LinkCounters::inc(&self.shared.links[iface as usize].capture_drops);
        }
    }

    fn send_udp<M: MessageSet>(
        &mut self,
        control: bool,
        to: SocketAddr,
        seq: u16,
        sim_ns: i64,
        msg: &M,
    ) {
        let (idx, iface) = if control {
            (1, CaptureIface::ControlUdp)
        } else {
            (0, CaptureIface::UnitUdp)
        };
        let c = &self.shared.links[idx];
        let n = match udp::encode(msg, seq, sim_ns.max(0) as u64, &mut self.buf) {
            Ok(n) => n,
            Err(_) => {
                LinkCounters::inc(&c.send_errors);
                return;
            }
        };
        let (sock, local) = if control {
            (Some(&self.links.control_udp), self.links.control_addr)
        } else {
            (self.links.unit_udp.as_ref(), self.links.unit_addr)
        };
        let Some(sock) = sock else {
            LinkCounters::inc(&c.send_errors);
            return;
        };
        match sock.send_to(&self.buf[..n], to) {
            Ok(_) => {
                LinkCounters::inc(&c.frames_out);
                LinkCounters::add(&c.bytes_out, n as u64);
                self.capture_udp(iface, local, to, n);
            }
            Err(_) => LinkCounters::inc(&c.send_errors),
        }
    }

    fn output(&mut self, o: Output) {
        match o {
            Output::Unit {
                peer,
                seq,
                sim_ns,
                msg,
                made_ns,
                ber,
            } => {
                let ber = f64::from(ber);
                match peer {
                    Peer::Udp(to) => self.send_udp(false, to, seq, sim_ns, &msg),
                    Peer::Serial => self.links.send_serial(
                        &msg,
                        ber,
                        &mut self.flipper,
                        &self.shared,
                        &self.capture,
                    ),
                    Peer::Can(addr) => {
                        self.links
                            .send_can(addr, &msg, ber, &mut self.flipper, &self.shared)
                    }
                }
                let dt = MonotonicClock.now_ns().saturating_sub(made_ns);
                if matches!(msg, unit::Message::Telemetry(_)) {
                    self.to_wire_pushed.record(dt);
                } else {
                    self.to_wire.record(dt);
                }
            }
            Output::Sim {
                peer,
                seq,
                sim_ns,
                msg,
            } => self.send_udp(true, peer, seq, sim_ns, &msg),
        }
    }

    /// Answers a loop event; `Some` on `Stopped`.
    fn event(&mut self, e: Event) -> Option<(StopReason, LoopStatus)> {
        match e {
            Event::StepsDone { token, sim_ns } => {
                if let Some(p) = self.pending.take(token) {
                    let ack = sim::Message::Response(sim::Response::Ack(p.id));
                    self.send_udp(true, p.peer, p.seq, sim_ns, &ack);
                }
                None
            }
            Event::Refused { token } => {
                if let Some(p) = self.pending.take(token) {
                    let busy = sim::Message::Error(
                        p.id,
                        iadcs_protocol::ErrorReply::new(iadcs_protocol::ErrorCode::Busy, 0),
                    );
                    self.send_udp(true, p.peer, p.seq, self.shared.sim_ns(), &busy);
                }
                None
            }
            Event::Status { token, status } => {
                if let Some(p) = self.pending.take(token) {
                    let msg = if p.id == sim::Op::GetTiming.id() {
                        sim::Message::Response(sim::Response::GetTiming(self.timing(&status)))
                    } else {
                        let st = self.sim_status(&status, false);
                        sim::Message::Response(sim::Response::GetStatus(st))
                    };
                    self.send_udp(true, p.peer, p.seq, status.sim_ns, &msg);
                }
                None
            }
            Event::Stopped { reason, status } => Some((reason, status)),
        }
    }

    /// `GetTiming` of a loop snapshot.
    pub fn timing(&self, s: &LoopStatus) -> sim::Timing {
        let l = s.lateness;
        sim::Timing {
            wall_ns: self.started.elapsed().as_nanos() as u64,
            samples: l.map_or(0, |l| l.count),
            p50_ns: l.map_or(0, |l| l.p50_ns),
            p99_ns: l.map_or(0, |l| l.p99_ns),
            p999_ns: l.map_or(0, |l| l.p999_ns),
            max_ns: l.map_or(0, |l| l.max_ns),
            resyncs: u32::try_from(s.resyncs).unwrap_or(u32::MAX),
            dropped: u32::try_from(s.dropped_outputs + s.dropped_events).unwrap_or(u32::MAX),
        }
    }

    /// The wire status of a loop snapshot.
    pub fn sim_status(&self, s: &LoopStatus, stopped: bool) -> SimStatus {
        let (clock, speed) = wire_clock(s.mode);
        let state = if stopped {
            RunState::Stopped
        } else if s.paused {
            RunState::Paused
        } else if s.mode == ClockMode::Lockstep {
            RunState::Stepping
        } else {
            RunState::Running
        };
        let link_errors: u64 = self
            .shared
            .links
            .iter()
            .map(|c| c.snapshot().errors())
            .sum();
        SimStatus {
            state,
            clock,
            t_ns: s.sim_ns.max(0) as u64,
            steps: s.steps,
            speed,
            overruns: u32::try_from(s.overruns).unwrap_or(u32::MAX),
            active_faults: self.shared.active_faults.load(Ordering::Relaxed) as u16,
            link_errors: u32::try_from(link_errors).unwrap_or(u32::MAX),
        }
    }
}

/// Sends a unit message on a link that frames it itself (serial, CAN): see [`LinkSet`].
pub fn unit_bytes(msg: &unit::Message) -> Option<Vec<u8>> {
    let mut b = [0u8; iadcs_protocol::uart::MAX_WIRE];
    iadcs_protocol::uart::encode(msg, &mut b)
        .ok()
        .map(|n| b[..n].to_vec())
}
