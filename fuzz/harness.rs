//! The `unit_requests` harness: bytes → UDP datagrams → the daemon's receive-path parse
//! ([`adcs_hil::link::udp::parse_datagram`]) → the step thread's [`DaemonStepper`] (`handle`
//! and `step`), checking what the daemon must guarantee whatever a client sends.
//!
//! Shared (`#[path]`) by the fuzz target (`fuzz/fuzz_targets/unit_requests.rs`, nightly) and
//! the stable test that replays the committed corpus and the regressions
//! (`tests/fuzz_unit_requests.rs`), so a crash found by the fuzzer replays on stable through the
//! same code.
//!
//! # Input format
//! A sequence of records `[ctl][len][datagram: len bytes]` (a short last record takes what is
//! left; trailing single byte ignored):
//! - `ctl` bit 0: the port (0 = the unit port, 1 = the control port);
//! - bit 1: the source address (two UDP peers, so subscriptions and replies have owners);
//! - bits 2–4: attitude steps to take after the datagram (0–7; at most [`MAX_STEPS`] per input);
//! - bits 5–6: unused;
//! - bit 7: 256 added to `len` (datagrams up to 511 bytes, past the largest frame).
//!
//! # State
//! Building the plant takes about a second, and `Simulation` is not `Clone`: one
//! [`DaemonStepper`] lives across inputs (the plant moves on), rebuilt before its simulation
//! time would leave the span the models were checked over. Each input starts from a fresh
//! unit (its firmware and handler: registers, subscriptions, mode, HIL, power at power-up) with every live fault cleared, so a
//! crashing input mostly reproduces on its own (the plant's attitude and time still carry over).

#![allow(dead_code)]

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use adcs_hil::config::LoadedConfig;
use adcs_hil::daemon::messages::{Body, Output, RecordMsg, Request};
use adcs_hil::daemon::stepper::DaemonStepper;
use adcs_hil::daemon::{build_unit, Shared};
use adcs_hil::link::udp::{self as link, Datagram, Port};
use adcs_hil::link::Peer;
use adcs_hil::rt::step_loop::{Outbox, Stepper};
use adcs_hil::unit::handler::UnitHandler;
use iadcs_protocol::{sim, udp, unit, CommandId, Kind, MessageSet};

/// Attitude steps one input may take.
pub const MAX_STEPS: u32 = 20;
/// The two UDP peers (`ctl` bit 1).
pub const PEERS: [&str; 2] = ["127.0.0.1:40000", "127.0.0.1:40001"];
const QUEUE: usize = 4096;

/// The scenario the daemon serves by default (from the main crate or from `fuzz/`).
pub fn config_path() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    let p = here.join("hil-config/picsat.toml");
    if p.exists() {
        p
    } else {
        here.join("../hil-config/picsat.toml")
    }
}

/// One daemon step thread, without its loop and links.
pub struct Harness {
    loaded: LoadedConfig,
    build_s: f64,
    st: DaemonStepper,
    out: Outbox<Output>,
    out_rx: rtrb::Consumer<Output>,
    rec_rx: rtrb::Consumer<RecordMsg>,
    peers: [SocketAddr; 2],
    /// Stepper builds so far (1 after `new`).
    pub builds: u64,
}

fn stepper(loaded: &LoadedConfig, build_s: f64) -> (DaemonStepper, rtrb::Consumer<RecordMsg>) {
    let (sim, unit) = build_unit(loaded, build_s).expect("the scenario builds");
    let (rec_tx, rec_rx) = rtrb::RingBuffer::new(QUEUE);
    let output = loaded.config.output.clone();
    let st = DaemonStepper::new(sim, unit, &output, rec_tx, Arc::new(Shared::default()));
    (st, rec_rx)
}

impl Harness {
    /// `config` (e.g. [`config_path`]), the plant built over its `scenario.duration_s`.
    pub fn new(config: &Path) -> Self {
        let loaded = adcs_hil::config::load(config).expect("the config loads");
        let build_s = loaded.config.scenario.duration_s;
        let (st, rec_rx) = stepper(&loaded, build_s);
        let (out_tx, out_rx) = rtrb::RingBuffer::new(QUEUE);
        Harness {
            loaded,
            build_s,
            st,
            out: Outbox::new(out_tx),
            out_rx,
            rec_rx,
            peers: PEERS.map(|p| p.parse().expect("an address")),
            builds: 1,
        }
    }

    /// Runs one fuzz input (module docs: the format). Panics on a broken invariant.
    pub fn run(&mut self, data: &[u8]) {
        let dt_ns = self.st.step_ns();
        let end_ns = adcs_hil::time::ns_from_s(self.build_s);
        if self.st.sim_ns() + i64::from(MAX_STEPS + 1) * dt_ns > end_ns {
            let (st, rec_rx) = stepper(&self.loaded, self.build_s);
            self.st = st;
            self.rec_rx = rec_rx;
            self.builds += 1;
        }
        self.reset();
        let mut steps_left = MAX_STEPS;
        let mut rest = data;
        while let [ctl, len, tail @ ..] = rest {
            let n = (usize::from(*len) + if ctl & 0x80 != 0 { 256 } else { 0 }).min(tail.len());
            let (datagram, next) = tail.split_at(n);
            rest = next;
            let port = if ctl & 1 == 0 {
                Port::Unit
            } else {
                Port::Control
            };
            let peer = self.peers[usize::from((ctl >> 1) & 1)];
            self.datagram(port, peer, datagram);
            let k = u32::from((ctl >> 2) & 7).min(steps_left);
            steps_left -= k;
            for _ in 0..k {
                self.step();
            }
        }
        self.drain_records();
    }

    /// A fresh unit (power-up registers, no subscriptions) and no live faults.
    fn reset(&mut self) {
        self.st
            .sim
            .power_up_unit(&self.loaded.config)
            .expect("the config built the unit once");
        self.st.unit = UnitHandler::new(&self.loaded.config, &self.st.sim);
        let clear = sim::Command::ClearFault(sim::FaultHandle {
            id: sim::ALL_FAULTS,
        });
        self.st.handle(
            Request {
                peer: Peer::Serial,
                seq: 0,
                body: Body::Sim(clear),
            },
            &mut self.out,
        );
        assert!(
            self.out_rx.pop().is_err(),
            "a Serial sim request is not answered"
        );
        self.drain_records();
    }

    /// One datagram from `peer` on `port`, as the UDP receive thread handles it.
    fn datagram(&mut self, port: Port, peer: SocketAddr, data: &[u8]) {
        match link::parse_datagram(port, data) {
            // Dropped and counted, never answered.
            Datagram::Framing(_) | Datagram::WrongSet | Datagram::WrongKind => {}
            // Answered at once by the receive thread: the refusal must encode.
            Datagram::Undecodable { repr, error } => {
                let e = link::refusal(&error);
                match port {
                    Port::Unit => encodes(&unit::Message::Error(repr.id, e), repr.seq, 0),
                    Port::Control => encodes(&sim::Message::Error(repr.id, e), repr.seq, 0),
                }
            }
            Datagram::Unit { seq, cmd } => self.request(Peer::Udp(peer), seq, Body::Unit(cmd)),
            Datagram::Control { seq, cmd } if link::for_step_thread(&cmd) => {
                self.request(Peer::Udp(peer), seq, Body::Sim(cmd))
            }
            // Loop-level control (pause, step, clock, status…): not the step thread's handler.
            Datagram::Control { .. } => {}
        }
    }

    /// One request through `DaemonStepper::handle`: exactly one reply, to the sender, with its
    /// sequence number and command ID, a response or an error, that encodes.
    fn request(&mut self, peer: Peer, seq: u16, body: Body) {
        let id: CommandId = match body {
            Body::Unit(c) => c.id(),
            Body::Sim(c) => c.id(),
        };
        self.st.handle(Request { peer, seq, body }, &mut self.out);
        let mut replies = 0;
        while let Ok(o) = self.out_rx.pop() {
            replies += 1;
            match (o, body) {
                (
                    Output::Unit {
                        peer: p,
                        seq: s,
                        sim_ns,
                        msg,
                        ..
                    },
                    Body::Unit(_),
                ) => {
                    assert_eq!(p, peer, "reply to the sender");
                    check_reply(&msg, id, seq, s, sim_ns);
                }
                (
                    Output::Sim {
                        peer: p,
                        seq: s,
                        sim_ns,
                        msg,
                    },
                    Body::Sim(_),
                ) => {
                    assert_eq!(Peer::Udp(p), peer, "reply to the sender");
                    check_reply(&msg, id, seq, s, sim_ns);
                }
                (o, b) => panic!("{o:?} in reply to {b:?}"),
            }
        }
        assert_eq!(replies, 1, "one reply to {body:?}");
        assert_eq!(self.out.dropped(), 0);
        self.drain_records();
    }

    /// One attitude step: the plant stays up and finite; pushed telemetry is telemetry, to a
    /// peer that exists, and encodes.
    fn step(&mut self) {
        if self.st.step(&mut self.out).is_err() {
            panic!(
                "the plant stopped at {} ns: {:?}",
                self.st.sim_ns(),
                self.st.failure
            );
        }
        let t = self.st.sim.truth();
        let finite = t.r_gcrf_m.iter().all(|x| x.is_finite())
            && t.v_gcrf_mps.iter().all(|x| x.is_finite())
            && t.q_a_i.coords.iter().all(|x| x.is_finite())
            && t.omega_a_radps.iter().all(|x| x.is_finite())
            && t.h_wheels_nms.iter().all(|x| x.is_finite());
        assert!(finite, "non-finite truth {t:?}");
        while let Ok(o) = self.out_rx.pop() {
            match o {
                Output::Unit {
                    peer,
                    seq,
                    sim_ns,
                    msg,
                    ..
                } => {
                    assert!(
                        self.peers.iter().any(|p| Peer::Udp(*p) == peer),
                        "telemetry to {peer:?}"
                    );
                    assert_eq!(msg.kind(), Kind::Telemetry, "{msg:?} pushed");
                    encodes(&msg, seq, sim_ns);
                }
                o => panic!("{o:?} out of a step"),
            }
        }
        assert_eq!(self.out.dropped(), 0);
        self.drain_records();
    }

    fn drain_records(&mut self) {
        while self.rec_rx.pop().is_ok() {}
        assert_eq!(self.st.record_drops(), 0);
    }
}

fn check_reply<M: MessageSet + std::fmt::Debug>(
    msg: &M,
    id: CommandId,
    seq: u16,
    got_seq: u16,
    sim_ns: i64,
) {
    assert_eq!(got_seq, seq, "the request's sequence number echoed");
    assert!(
        matches!(msg.kind(), Kind::Response | Kind::Error),
        "{msg:?} is not a reply"
    );
    assert_eq!(msg.id(), id, "{msg:?} answers another command");
    encodes(msg, seq, sim_ns);
}

/// What the dispatcher does with an output: `udp::encode` (the header time clamped at 0).
fn encodes<M: MessageSet + std::fmt::Debug>(msg: &M, seq: u16, sim_ns: i64) {
    let mut buf = [0u8; udp::MAX_FRAME];
    if let Err(e) = udp::encode(msg, seq, sim_ns.max(0) as u64, &mut buf) {
        panic!("{msg:?} does not encode: {e}");
    }
}

// --- seeds

/// One record (module docs) carrying `datagram`, with `steps` steps after it.
pub fn record(port: Port, peer: u8, steps: u8, datagram: &[u8]) -> Vec<u8> {
    assert!(steps < 8 && peer < 2 && datagram.len() < 512);
    let ctl =
        (port as u8) | (peer << 1) | (steps << 2) | if datagram.len() >= 256 { 0x80 } else { 0 };
    let mut v = vec![ctl, (datagram.len() % 256) as u8];
    v.extend_from_slice(datagram);
    v
}

/// A record that only steps (its empty datagram is a framing error, dropped).
pub fn steps(n: u8) -> Vec<u8> {
    record(Port::Unit, 0, n, &[])
}

fn frame<M: MessageSet>(msg: &M, seq: u16) -> Vec<u8> {
    let mut buf = [0u8; udp::MAX_FRAME];
    let n = udp::encode(msg, seq, 0, &mut buf).expect("a seed encodes");
    buf[..n].to_vec()
}

fn unit_req(cmd: unit::Command, seq: u16) -> Vec<u8> {
    record(Port::Unit, 0, 0, &frame(&unit::Message::Request(cmd), seq))
}

fn sim_req(cmd: sim::Command, seq: u16) -> Vec<u8> {
    record(
        Port::Control,
        0,
        0,
        &frame(&sim::Message::Request(cmd), seq),
    )
}

fn fault(
    device: sim::DeviceKind,
    index: u8,
    kind: sim::FaultKind,
    params: [f32; 4],
) -> sim::Command {
    sim::Command::InjectFault(sim::FaultSpec {
        device,
        index,
        kind,
        start_ns: 0,
        duration_ns: 0,
        params,
    })
}

/// The seed corpus (`fuzz/corpus/unit_requests/`, written by `tests/fuzz_unit_requests.rs`):
/// every unit request's sample after one step; the step-thread control requests; faults
/// of each kind followed by telemetry reads; subscriptions pushing over steps.
pub fn seeds() -> Vec<(String, Vec<u8>)> {
    use sim::{DeviceKind as D, FaultKind as F};
    let mut v = Vec::new();
    for op in unit::Op::ALL {
        let m = unit::Message::sample(Kind::Request, op.id(), 1).expect("a sample request");
        let mut s = steps(1);
        s.extend(record(Port::Unit, 0, 1, &frame(&m, 7)));
        v.push((format!("unit-{}", op.name()), s));
    }
    for op in sim::Op::ALL {
        let m = sim::Message::sample(Kind::Request, op.id(), 1).expect("a sample request");
        let mut s = steps(1);
        s.extend(record(Port::Control, 1, 1, &frame(&m, 9)));
        v.push((format!("sim-{}", op.name()), s));
    }
    let faults = [
        fault(D::Gyro, 0, F::StuckOutput, [0.1, 0.2, 0.3, 0.0]),
        fault(D::Gyro, 1, F::FrozenFrame, [0.0; 4]),
        fault(D::Magnetometer, 0, F::BiasStep, [1e-6, 0.0, -1e-6, 0.0]),
        fault(D::Gyro, 0, F::NoiseScale, [10.0, 0.0, 0.0, 0.0]),
        fault(D::StarTracker, 0, F::Dropout, [0.0; 4]),
        fault(
            D::Magnetometer,
            0,
            F::IntermittentDropout,
            [0.5, 0.0, 0.0, 0.0],
        ),
        fault(D::Unit, 0, F::BitFlips, [0.01, 0.0, 0.0, 0.0]),
        fault(D::Gyro, 1, F::ExtraLatency, [0.2, 0.0, 0.0, 0.0]),
        fault(D::Gyro, 0, F::GyroSaturation, [0.01, 0.0, 0.0, 0.0]),
        fault(D::ReactionWheel, 0, F::WheelStuck, [0.0; 4]),
        fault(
            D::ReactionWheel,
            1,
            F::WheelTorqueLoss,
            [0.5, 0.0, 0.0, 0.0],
        ),
        fault(
            D::ReactionWheel,
            2,
            F::WheelFrictionScale,
            [3.0, 0.0, 0.0, 0.0],
        ),
        fault(D::ReactionWheel, 0, F::WheelReset, [0.0; 4]),
        fault(D::Magnetorquer, 0, F::MtqStuckOn, [0.1, 0.0, 0.0, 0.0]),
        fault(D::Magnetorquer, 2, F::MtqOpen, [0.0; 4]),
        fault(D::StarTracker, 0, F::StNeverAcquires, [0.0; 4]),
        fault(D::StarTracker, 0, F::StLosesTrack, [1.0, 0.0, 0.0, 0.0]),
        fault(D::StarTracker, 0, F::StWrongSolution, [0.1, 0.0, 0.0, 1.0]),
        fault(D::Unit, 0, F::UnitReset, [0.0; 4]),
        fault(D::Unit, 0, F::UnitPowerCycle, [0.5, 0.0, 0.0, 0.0]),
    ];
    let speed = unit::Command::SetSpeedAllRws(unit::RwSpeeds {
        rpm: [1000, -500, 200],
    });
    let dipole = unit::Command::SetDipoleAllMtqs(unit::Dipoles {
        ma_m2: [50, -50, 20],
    });
    for (i, f) in faults.into_iter().enumerate() {
        let mut s = steps(1);
        s.extend(unit_req(speed, 1));
        s.extend(unit_req(dipole, 2));
        s.extend(sim_req(f, 3));
        s.extend(steps(5));
        s.extend(unit_req(unit::Command::GetExtendedTm, 4));
        s.extend(unit_req(unit::Command::GetSpeedAllRws, 5));
        s.extend(sim_req(
            sim::Command::ClearFault(sim::FaultHandle { id: 0 }),
            6,
        ));
        s.extend(steps(1));
        s.extend(unit_req(unit::Command::GetStandardTm, 7));
        let name = match f {
            sim::Command::InjectFault(f) => format!("fault-{i:02}-{:?}", f.kind),
            _ => unreachable!(),
        };
        v.push((name, s));
    }
    // Subscriptions: two peers, pushes over steps, then reset and mode changes.
    let sub = |op: unit::Op, ms: u32| {
        unit::Command::Subscribe(unit::Subscription {
            telemetry: op.id(),
            interval_ms: ms,
        })
    };
    let mut s = steps(1);
    s.extend(unit_req(sub(unit::Op::GetStandardTm, 100), 1));
    s.extend(record(
        Port::Unit,
        1,
        0,
        &frame(
            &unit::Message::Request(sub(unit::Op::GetExtendedTm, 200)),
            2,
        ),
    ));
    s.extend(steps(7));
    s.extend(unit_req(unit::Command::ModeSafe, 3));
    s.extend(steps(3));
    s.extend(unit_req(unit::Command::SoftwareReset, 4));
    s.extend(steps(2));
    v.push(("subscriptions".into(), s));
    let mut s = steps(2);
    s.extend(unit_req(
        unit::Command::SetDateTime(unit::DateTime {
            seconds: u32::MAX,
            millis: 999,
        }),
        1,
    ));
    s.extend(unit_req(sub(unit::Op::GetDateTime, 1), 2));
    s.extend(steps(4));
    s.extend(sim_req(
        sim::Command::Snapshot(sim::SnapshotRequest { tag: 42 }),
        3,
    ));
    v.push(("datetime-snapshot".into(), s));
    v
}
