//! The daemon's [`Stepper`]: the simulation, the unit's command handler and the live fault
//! table, stepped by the step thread ([`crate::rt::step_loop`]).
//!
//! Between steps it answers requests ([`Request`]) in arrival order; each step it records the
//! truth and device rows at the configured intervals and the fault edges at the step they
//! happen (to the recorder's queue), and pushes the subscribed telemetry that is due. Every
//! accepted command is recorded with the step count at which it was handled, so that
//! `adcs-hil replay` applies it to a fresh plant at the same point ([`super::replay`]).
//! Nothing here allocates: the queues are preallocated ring buffers and the messages `Copy`.

use iadcs_protocol::sim::{self, SnapshotInfo};
use iadcs_protocol::unit;

use std::sync::atomic::Ordering;
use std::sync::Arc;

use super::messages::{Body, CommandRecord, Output, RecordMsg, Request};
use super::Shared;
use crate::devices::faults::FaultFlags;
use crate::link::Peer;
use crate::rt::clock::{MonotonicClock, TimeSource};
use crate::rt::step_loop::{Outbox, StepFailed, Stepper};
use crate::simulation::Simulation;
use crate::time::ns_from_s;
use crate::unit::handler::UnitHandler;

/// The simulation as the step thread runs it.
pub struct DaemonStepper {
    pub sim: Simulation,
    pub unit: UnitHandler,
    dt_ns: i64,
    truth_every: u64,
    devices_every: u64,
    rec: Outbox<RecordMsg>,
    prev_faults: [FaultFlags; 10],
    last_truth_ns: Option<i64>,
    /// Sequence numbers of pushed telemetry.
    push_seq: u16,
    /// Why the last step failed (the simulation's error), for the summary.
    pub failure: Option<String>,
    /// Simulation time and active faults published for the I/O side.
    shared: Arc<Shared>,
    /// The wire bit-flip rate of the last sample (the highest of any device's: a `BitFlips`
    /// fault on the unit sets every device's).
    link_ber: f32,
}

/// The unit's mode, |ω| and pointing error for `GetAdcs` and the live status line.
pub(crate) fn publish_adcs(shared: &Shared, sim: &Simulation) {
    let fw = sim.unit();
    shared.set_adcs(fw.mode() as u8, sim.rate_radps(), fw.pointing_error_rad());
}

/// The highest finite bit error rate of a sample's devices.
fn sample_ber(s: &crate::simulation::DeviceSample) -> f32 {
    let mut r = [
        s.gyro1.bit_error_rate,
        s.gyro2.bit_error_rate,
        s.magnetometer.bit_error_rate,
        s.star_tracker.bit_error_rate,
        s.mtq.bit_error_rate[0],
        s.mtq.bit_error_rate[1],
        s.mtq.bit_error_rate[2],
        s.wheels[0].bit_error_rate,
        s.wheels[1].bit_error_rate,
        s.wheels[2].bit_error_rate,
    ]
    .into_iter()
    .filter(|x| x.is_finite() && *x > 0.0)
    .fold(0.0, |a: f64, b| if b > a { b } else { a });
    if r > 1.0 {
        r = 1.0;
    }
    r as f32
}

impl DaemonStepper {
    /// `rec` receives the recorder's rows (a full queue is a counted drop).
    pub fn new(
        sim: Simulation,
        unit: UnitHandler,
        output: &crate::config::OutputConfig,
        rec: rtrb::Producer<RecordMsg>,
        shared: Arc<Shared>,
    ) -> Self {
        shared.set_sim_ns(sim.time().as_ns());
        publish_adcs(&shared, &sim);
        let dt_ns = sim.plant().attitude_step_ns();
        let every = |s: f64| (ns_from_s(s) / dt_ns).max(1) as u64;
        DaemonStepper {
            truth_every: every(output.truth_step_s),
            devices_every: every(output.devices_step_s),
            dt_ns,
            prev_faults: [FaultFlags::NONE; 10],
            last_truth_ns: None,
            push_seq: 0,
            failure: None,
            rec: Outbox::new(rec),
            shared,
            link_ber: 0.0,
            sim,
            unit,
        }
    }

    /// Rows the recorder queue refused (full).
    pub fn record_drops(&self) -> u64 {
        self.rec.dropped()
    }

    /// The last truth row (the state the run ended at), unless it is already recorded. Call
    /// once, after the loop.
    pub fn finish(&mut self) {
        let t = self.sim.truth();
        if self.last_truth_ns != Some(t.t_ns) {
            self.last_truth_ns = Some(t.t_ns);
            self.rec.push(RecordMsg::Truth(t));
        }
    }

    fn handle_sim(&mut self, cmd: sim::Command, peer: Peer) -> sim::Message {
        let now = self.sim.time();
        match cmd {
            sim::Command::Snapshot(r) => {
                let msg = sim::Message::Request(cmd);
                let rec = CommandRecord::new(self.sim.steps(), now.as_ns(), peer, &msg);
                self.rec.push(RecordMsg::Command(rec));
                self.rec.push(RecordMsg::Truth(self.sim.truth()));
                sim::Message::Response(sim::Response::Snapshot(SnapshotInfo {
                    tag: r.tag,
                    t_ns: now.as_ns().max(0) as u64,
                    steps: self.sim.steps(),
                }))
            }
            _ => {
                let msg = sim::Message::Request(cmd);
                let (ctl, dev) = self.sim.fault_control();
                let reply = ctl.handle(&msg, dev, now).unwrap_or(sim::Message::Error(
                    cmd.id(),
                    iadcs_protocol::ErrorReply::new(iadcs_protocol::ErrorCode::UnknownCommand, 0),
                ));
                if matches!(reply, sim::Message::Response(_)) {
                    let r = CommandRecord::new(self.sim.steps(), now.as_ns(), peer, &msg);
                    self.rec.push(RecordMsg::Command(r));
                }
                reply
            }
        }
    }
}

impl Stepper for DaemonStepper {
    type Request = Request;
    type Output = Output;

    fn sim_ns(&self) -> i64 {
        self.sim.time().as_ns()
    }

    fn step_ns(&self) -> i64 {
        self.dt_ns
    }

    fn handle(&mut self, req: Request, out: &mut Outbox<Output>) {
        let sim_ns = self.sim.time().as_ns();
        match req.body {
            Body::Unit(cmd) => {
                let reply = self.unit.handle(&cmd, req.peer, &mut self.sim);
                let msg = match reply {
                    Ok(r) => {
                        let m = unit::Message::Request(cmd);
                        let rec = CommandRecord::new(self.sim.steps(), sim_ns, req.peer, &m);
                        self.rec.push(RecordMsg::Command(rec));
                        unit::Message::Response(r)
                    }
                    Err(e) => unit::Message::Error(cmd.id(), e),
                };
                out.push(Output::Unit {
                    peer: req.peer,
                    seq: req.seq,
                    sim_ns,
                    msg,
                    made_ns: MonotonicClock.now_ns(),
                    ber: self.link_ber,
                });
            }
            Body::Sim(cmd) => {
                let msg = self.handle_sim(cmd, req.peer);
                if let Peer::Udp(peer) = req.peer {
                    out.push(Output::Sim {
                        peer,
                        seq: req.seq,
                        sim_ns,
                        msg,
                    });
                }
            }
        }
    }

    fn step(&mut self, out: &mut Outbox<Output>) -> Result<(), StepFailed> {
        let k = self.sim.steps();
        if k.is_multiple_of(self.truth_every) {
            let t = self.sim.truth();
            self.last_truth_ns = Some(t.t_ns);
            self.rec.push(RecordMsg::Truth(t));
        }
        let sample = match self.sim.step() {
            Ok(s) => *s,
            Err(e) => {
                // The plant stopped in this step: its sample and the truth it stopped at are
                // recorded before the run ends. (Formatting the error allocates; the run is over.)
                if let Some(s) = self.sim.last_sample() {
                    let s = *s;
                    self.rec.push(RecordMsg::FaultEdges(s));
                    self.rec.push(RecordMsg::Devices(s));
                }
                self.finish();
                self.failure = Some(e.to_string());
                return Err(StepFailed("the simulation stopped"));
            }
        };
        self.link_ber = sample_ber(&sample);
        self.unit.after_step(&self.sim);
        if sample.faults != self.prev_faults {
            self.prev_faults = sample.faults;
            let n: u32 = sample.faults.iter().map(|f| f.0.count_ones()).sum();
            self.shared.active_faults.store(n, Ordering::Relaxed);
            for (a, f) in self.shared.fault_flags.iter().zip(sample.faults) {
                a.store(f.0, Ordering::Relaxed);
            }
            self.rec.push(RecordMsg::FaultEdges(sample));
        }
        if k.is_multiple_of(self.devices_every) {
            self.rec.push(RecordMsg::Devices(sample));
        }
        let sim_ns = self.sim.time().as_ns();
        self.shared.set_sim_ns(sim_ns);
        publish_adcs(&self.shared, &self.sim);
        let live = self.sim.fault_control().0.len() as u32;
        self.shared.live_faults.store(live, Ordering::Relaxed);
        let seq = &mut self.push_seq;
        let made_ns = MonotonicClock.now_ns();
        let ber = self.link_ber;
        self.unit.due_telemetry(&self.sim, |peer, r| {
            *seq = seq.wrapping_add(1);
            out.push(Output::Unit {
                peer,
                seq: *seq,
                sim_ns,
                msg: unit::Message::Telemetry(r),
                made_ns,
                ber,
            });
        });
        Ok(())
    }
}
