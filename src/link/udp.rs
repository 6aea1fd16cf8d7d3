//! The UDP links (protocol SPEC §3): the unit's port (the unit's message set) and the
//! simulator-control port (SPEC §7, the `SIM` flag), both received on one I/O thread running
//! a tokio current-thread runtime.
//!
//! Each datagram is parsed in two stages: the framing (lengths, CRC, version, flags: a frame
//! that fails is dropped and counted by kind, never answered: its sequence number cannot be
//! trusted), then the message (an unknown command ID, a payload of the wrong length or a value
//! out of range: answered at once with the typed error reply, counted). A well-formed unit
//! request goes to the step thread's request queue; a full queue is a counted drop answered
//! `Busy`. Replies to requests go to the datagram's source address; the dispatcher sends them
//! (and subscribed telemetry) through clones of these sockets.
//!
//! Control requests: `Pause`, `Resume`, `SetSpeed` and `SetClockMode` go on the loop's control
//! queue and are acknowledged at once; `Step`, `RunUntil` and `GetStatus` are answered by the
//! dispatcher when the step thread reports back (`Step`/`RunUntil` when their steps are done);
//! `InjectFault`, `ClearFault` and `Snapshot` go to the step thread like unit requests.
//!
//! Lockstep ordering across the two ports: before a control request that lets the plant move
//! (`Step`, `RunUntil`, `Resume`, a clock change) or touches it (faults), every datagram
//! already waiting on the unit port is read and queued first. Both ports are read by this one
//! thread, so a client that sends a command and then `Step(1)` always has the command handled
//! before that step.

use std::collections::{HashMap, HashSet};
use std::io;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use iadcs_protocol::udp::{self, Packet, Repr};
use iadcs_protocol::{sim, unit, CommandId, ErrorCode, ErrorReply, Kind, MessageSet};

use crate::daemon::counters::LinkCounters;
use crate::daemon::messages::{Body, Request};
use crate::daemon::recorder::{wall_ns, CaptureIface, WireRecord};
use crate::daemon::Shared;
use crate::link::Peer;
use crate::pcapng::Direction;
use crate::rt::clock::ClockMode;
use crate::rt::step_loop::{Control, Wake};

/// A control request waiting for the step thread's answer.
#[derive(Clone, Copy, Debug)]
pub struct PendingReply {
    pub peer: SocketAddr,
    pub seq: u16,
    pub id: CommandId,
}

/// Control requests answered later (`Step`, `RunUntil`, `GetStatus`), by token.
#[derive(Default)]
pub struct Pending {
    map: Mutex<HashMap<u64, PendingReply>>,
    next: AtomicU64,
}

impl Pending {
    pub fn insert(&self, r: PendingReply) -> u64 {
        let token = self.next.fetch_add(1, Ordering::Relaxed);
        self.map
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(token, r);
        token
    }

    pub fn take(&self, token: u64) -> Option<PendingReply> {
        self.map
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .remove(&token)
    }
}

/// Where the UDP thread puts what it receives.
pub struct UdpContext {
    pub requests: rtrb::Producer<Request>,
    pub control: rtrb::Producer<Control>,
    pub step_wake: Wake,
    pub pending: Arc<Pending>,
    pub shared: Arc<Shared>,
    pub capture: SyncSender<WireRecord>,
    pub stop: Arc<AtomicBool>,
}

/// The bound sockets (std clones for the dispatcher's sends) and the receive thread.
pub struct UdpLinks {
    pub unit: Option<std::net::UdpSocket>,
    pub control: std::net::UdpSocket,
    pub unit_addr: Option<SocketAddr>,
    pub control_addr: SocketAddr,
    pub thread: JoinHandle<()>,
}

/// Binds the ports (port 0: a free one) and starts the receive thread.
pub fn start(
    unit_addr: Option<SocketAddr>,
    control_addr: SocketAddr,
    ctx: UdpContext,
) -> io::Result<UdpLinks> {
    let bind = |a: SocketAddr| -> io::Result<(std::net::UdpSocket, std::net::UdpSocket)> {
        let s = std::net::UdpSocket::bind(a)
            .map_err(|e| io::Error::new(e.kind(), format!("bind UDP {a}: {e}")))?;
        let tx = s.try_clone()?;
        s.set_nonblocking(true)?;
        Ok((s, tx))
    };
    let unit = unit_addr.map(bind).transpose()?;
    let (control_rx, control_tx) = bind(control_addr)?;
    let unit_local = unit.as_ref().map(|(s, _)| s.local_addr()).transpose()?;
    let control_local = control_rx.local_addr()?;
    let (unit_rx, unit_tx) = match unit {
        Some((r, t)) => (Some(r), Some(t)),
        None => (None, None),
    };
    let thread = std::thread::Builder::new()
        .name("udp-io".into())
        .stack_size(2 * crate::daemon::IO_STACK)
        .spawn(move || {
            let rt = match tokio::runtime::Builder::new_current_thread()
                .enable_io()
                .enable_time()
                .build()
            {
                Ok(rt) => rt,
                Err(e) => {
                    tracing::error!("UDP links: cannot start the I/O runtime: {e}");
                    return;
                }
            };
            rt.block_on(async move {
                let conv = |s: std::net::UdpSocket| tokio::net::UdpSocket::from_std(s);
                let unit = match unit_rx.map(conv).transpose() {
                    Ok(u) => u,
                    Err(e) => return tracing::error!("UDP unit port: {e}"),
                };
                let control = match conv(control_rx) {
                    Ok(c) => c,
                    Err(e) => return tracing::error!("UDP control port: {e}"),
                };
                let unit_local = unit.as_ref().and_then(|u| u.local_addr().ok());
                let control_local = control.local_addr().ok();
                let mut io = UdpIo {
                    ctx,
                    unit,
                    control,
                    unit_local,
                    control_local,
                    unit_peers: HashSet::new(),
                    control_peers: HashSet::new(),
                    tx: [0; udp::MAX_FRAME],
                };
                io.run().await;
            });
        })?;
    Ok(UdpLinks {
        unit: unit_tx,
        control: control_tx,
        unit_addr: unit_local,
        control_addr: control_local,
        thread,
    })
}

struct UdpIo {
    ctx: UdpContext,
    unit: Option<tokio::net::UdpSocket>,
    control: tokio::net::UdpSocket,
    unit_local: Option<SocketAddr>,
    control_local: Option<SocketAddr>,
    unit_peers: HashSet<SocketAddr>,
    control_peers: HashSet<SocketAddr>,
    tx: [u8; udp::MAX_FRAME],
}

/// Which port a datagram came in on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Port {
    Unit = 0,
    Control = 1,
}

/// What one received datagram is, as the receive path sees it (before any counter, reply or
/// queue): [`parse_datagram`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Datagram {
    /// The framing failed (lengths, CRC, version, flags): dropped, counted by kind.
    Framing(iadcs_protocol::Error),
    /// The other message set on this port (SPEC §7): dropped, counted.
    WrongSet,
    /// Not a request: dropped, counted.
    WrongKind,
    /// Well framed, but the message did not decode: answered at once with [`refusal`].
    Undecodable {
        repr: Repr,
        error: iadcs_protocol::Error,
    },
    /// A unit request (the unit port).
    Unit { seq: u16, cmd: unit::Command },
    /// A simulator-control request (the control port).
    Control { seq: u16, cmd: sim::Command },
}

/// Parses a datagram received on `port`: the framing, then the message of that port's set.
/// Pure (no counters, no I/O): the receive thread acts on the result, and the `unit_requests`
/// fuzz target (`fuzz/`) feeds the step thread's handler through exactly this.
pub fn parse_datagram(port: Port, data: &[u8]) -> Datagram {
    let p = Packet::new_unchecked(data);
    let repr = match Repr::parse(&p) {
        Ok(r) => r,
        Err(e) => return Datagram::Framing(e),
    };
    if repr.sim != (port == Port::Control) {
        return Datagram::WrongSet;
    }
    if repr.kind != Kind::Request {
        return Datagram::WrongKind;
    }
    let seq = repr.seq;
    let undecodable = |error| Datagram::Undecodable { repr, error };
    match port {
        Port::Unit => match unit::Command::decode(repr.id, p.payload()) {
            Ok(cmd) => Datagram::Unit { seq, cmd },
            Err(e) => undecodable(e),
        },
        Port::Control => match sim::Command::decode(repr.id, p.payload()) {
            Ok(cmd) => Datagram::Control { seq, cmd },
            Err(e) => undecodable(e),
        },
    }
}

/// The error reply to a well-framed request whose message did not decode.
pub fn refusal(e: &iadcs_protocol::Error) -> ErrorReply {
    ErrorReply::for_decode_error(e).unwrap_or(ErrorReply::new(ErrorCode::BadLength, 0))
}

/// Whether a control request is handled by the step thread (it needs the plant: faults,
/// snapshots) rather than by the loop's control queue or the I/O thread.
pub fn for_step_thread(cmd: &sim::Command) -> bool {
    matches!(
        cmd,
        sim::Command::InjectFault(_) | sim::Command::ClearFault(_) | sim::Command::Snapshot(_)
    )
}

impl UdpIo {
    fn counters(&self, port: Port) -> &LinkCounters {
        match port {
            Port::Unit => &self.ctx.shared.links[0],
            Port::Control => &self.ctx.shared.links[1],
        }
    }

    async fn run(&mut self) {
        let mut unit_buf = vec![0u8; 65_536];
        let mut control_buf = vec![0u8; 65_536];
        let mut tick = tokio::time::interval(Duration::from_millis(20));
        loop {
            if self.ctx.stop.load(Ordering::Relaxed) {
                break;
            }
            let unit = self.unit.as_ref();
            tokio::select! {
                biased;
                r = async { unit.unwrap().recv_from(&mut unit_buf).await }, if unit.is_some() => {
                    match r {
                        Ok((n, from)) => self.on_datagram(Port::Unit, &unit_buf[..n], from),
                        Err(e) => self.recv_error(Port::Unit, e),
                    }
                }
                r = self.control.recv_from(&mut control_buf) => {
                    match r {
                        Ok((n, from)) => {
                            let d = control_buf[..n].to_vec();
                            self.on_datagram(Port::Control, &d, from);
                        }
                        Err(e) => self.recv_error(Port::Control, e),
                    }
                }
                _ = tick.tick() => {}
            }
        }
    }

    fn recv_error(&self, port: Port, e: io::Error) {
        // ICMP port unreachable from a vanished peer surfaces here (ECONNREFUSED): counted,
        // and the socket keeps serving everyone else.
        LinkCounters::inc(&self.counters(port).link_down);
        tracing::debug!("UDP receive: {e}");
    }

    /// Reads and handles every datagram already waiting on the unit port (lockstep order).
    fn drain_unit(&mut self) {
        let mut buf = [0u8; udp::MAX_FRAME + 64];
        loop {
            let r = match self.unit.as_ref() {
                Some(u) => u.try_recv_from(&mut buf),
                None => return,
            };
            match r {
                Ok((n, from)) => self.on_datagram(Port::Unit, &buf[..n], from),
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => return,
                Err(e) => {
                    self.recv_error(Port::Unit, e);
                    return;
                }
            }
        }
    }

    fn capture(&self, port: Port, dir: Direction, peer: SocketAddr, data: &[u8]) {
        let local = match port {
            Port::Unit => self.unit_local,
            Port::Control => self.control_local,
        };
        let Some(local) = local else { return };
        let (src, dst) = match dir {
            Direction::In => (peer, local),
            Direction::Out => (local, peer),
        };
        let iface = match port {
            Port::Unit => CaptureIface::UnitUdp,
            Port::Control => CaptureIface::ControlUdp,
        };
        let r = WireRecord::Udp {
            iface,
            dir,
            src,
            dst,
            wall_ns: wall_ns(),
            sim_ns: self.ctx.shared.sim_ns(),
            data: data.to_vec(),
        };
        if self.ctx.capture.try_send(r).is_err() {
            LinkCounters::inc(&self.counters(port).capture_drops);
        }
    }

    fn on_datagram(&mut self, port: Port, data: &[u8], from: SocketAddr) {
        let shared = self.ctx.shared.clone();
        let c = &shared.links[port as usize];
        LinkCounters::inc(&c.frames_in);
        LinkCounters::add(&c.bytes_in, data.len() as u64);
        let peers = match port {
            Port::Unit => &mut self.unit_peers,
            Port::Control => &mut self.control_peers,
        };
        if peers.len() < 4096 && peers.insert(from) {
            LinkCounters::inc(&c.peers_seen);
        }
        self.capture(port, Direction::In, from, data);
        match parse_datagram(port, data) {
            Datagram::Framing(e) => c.framing_error(&e),
            // The other set on this port (SPEC §7): dropped, counted.
            Datagram::WrongSet => LinkCounters::inc(&c.wrong_set),
            Datagram::WrongKind => LinkCounters::inc(&c.wrong_kind),
            Datagram::Undecodable { repr, error } => match port {
                Port::Unit => self.refuse::<unit::Message>(port, &error, repr, from),
                Port::Control => self.refuse::<sim::Message>(port, &error, repr, from),
            },
            Datagram::Unit { seq, cmd } => self.unit_request(cmd, from, seq),
            Datagram::Control { seq, cmd } => self.control_request(cmd, from, seq),
        }
    }

    /// Answers a well-framed request whose message did not decode.
    fn refuse<M: MessageSet + ErrorMessage>(
        &mut self,
        port: Port,
        e: &iadcs_protocol::Error,
        repr: Repr,
        from: SocketAddr,
    ) {
        let c = self.counters(port);
        if matches!(e, iadcs_protocol::Error::UnknownId(_)) {
            LinkCounters::inc(&c.unknown_ids);
        } else {
            LinkCounters::inc(&c.bad_payload);
        }
        self.send(port, &M::error(repr.id, refusal(e)), repr.seq, from);
    }

    /// Sends `msg` from `port` to `to` (an immediate reply from this thread).
    fn send<M: MessageSet>(&mut self, port: Port, msg: &M, seq: u16, to: SocketAddr) {
        let sim_ns = self.ctx.shared.sim_ns().max(0) as u64;
        let n = match udp::encode(msg, seq, sim_ns, &mut self.tx) {
            Ok(n) => n,
            Err(e) => {
                tracing::warn!("UDP: cannot encode a reply: {e}");
                return;
            }
        };
        let sock = match port {
            Port::Unit => self.unit.as_ref(),
            Port::Control => Some(&self.control),
        };
        let Some(sock) = sock else { return };
        let frame = self.tx[..n].to_vec();
        let c = self.counters(port);
        match sock.try_send_to(&frame, to) {
            Ok(_) => {
                LinkCounters::inc(&c.frames_out);
                LinkCounters::add(&c.bytes_out, n as u64);
                self.capture(port, Direction::Out, to, &frame);
            }
            Err(_) => LinkCounters::inc(&c.send_errors),
        }
    }

    fn push_request(&mut self, port: Port, req: Request) -> bool {
        if self.ctx.requests.push(req).is_err() {
            LinkCounters::inc(&self.counters(port).queue_drops);
            return false;
        }
        self.ctx.step_wake.wake();
        true
    }

    fn unit_request(&mut self, cmd: unit::Command, from: SocketAddr, seq: u16) {
        let req = Request {
            peer: Peer::Udp(from),
            seq,
            body: Body::Unit(cmd),
        };
        if !self.push_request(Port::Unit, req) {
            let busy = unit::Message::Error(cmd.id(), ErrorReply::new(ErrorCode::Busy, 0));
            self.send(Port::Unit, &busy, seq, from);
        }
    }

    fn push_control(&mut self, c: Control) -> bool {
        if self.ctx.control.push(c).is_err() {
            LinkCounters::inc(&self.counters(Port::Control).queue_drops);
            return false;
        }
        self.ctx.step_wake.wake();
        true
    }

    fn control_request(&mut self, cmd: sim::Command, from: SocketAddr, seq: u16) {
        use sim::Command as C;
        let id = cmd.id();
        let ack = sim::Message::Response(sim::Response::Ack(id));
        let busy = sim::Message::Error(id, ErrorReply::new(ErrorCode::Busy, 0));
        let later = |s: &Self| {
            s.ctx.pending.insert(PendingReply {
                peer: from,
                seq,
                id,
            })
        };
        match cmd {
            C::Pause => {
                let ok = self.push_control(Control::Pause);
                self.send(Port::Control, if ok { &ack } else { &busy }, seq, from);
            }
            C::Resume => {
                self.drain_unit();
                let ok = self.push_control(Control::Resume);
                self.send(Port::Control, if ok { &ack } else { &busy }, seq, from);
            }
            C::SetSpeed(_) | C::SetClockMode(_) => {
                let setting = match cmd {
                    C::SetSpeed(f) => f.clock_setting(),
                    C::SetClockMode(c) => c.check().map(|()| c),
                    _ => unreachable!(),
                };
                match setting {
                    Ok(cs) => {
                        self.drain_unit();
                        let ok = self.push_control(Control::SetClock(clock_mode(cs)));
                        self.send(Port::Control, if ok { &ack } else { &busy }, seq, from);
                    }
                    Err(e) => {
                        let e = sim::Message::Error(id, e.reply());
                        self.send(Port::Control, &e, seq, from);
                    }
                }
            }
            C::Step(n) => {
                self.drain_unit();
                let token = later(self);
                let ok = self.push_control(Control::Step { n: n.steps, token });
                if !ok {
                    self.ctx.pending.take(token);
                    self.send(Port::Control, &busy, seq, from);
                }
            }
            C::RunUntil(t) => {
                self.drain_unit();
                let token = later(self);
                let t_ns = i64::try_from(t.t_ns).unwrap_or(i64::MAX);
                if !self.push_control(Control::RunUntil { t_ns, token }) {
                    self.ctx.pending.take(token);
                    self.send(Port::Control, &busy, seq, from);
                }
            }
            C::GetStatus => {
                let token = later(self);
                if !self.push_control(Control::Status { token }) {
                    self.ctx.pending.take(token);
                    self.send(Port::Control, &busy, seq, from);
                }
            }
            C::Stop => {
                let ok = self.push_control(Control::Stop);
                self.send(Port::Control, if ok { &ack } else { &busy }, seq, from);
            }
            C::GetTiming => {
                let token = later(self);
                if !self.push_control(Control::Status { token }) {
                    self.ctx.pending.take(token);
                    self.send(Port::Control, &busy, seq, from);
                }
            }
            C::GetLinkCounters(sel) => {
                let msg = match self.ctx.shared.link_counters(sel.link) {
                    Some(c) => sim::Message::Response(sim::Response::GetLinkCounters(c)),
                    None => sim::Message::Error(id, ErrorReply::new(ErrorCode::OutOfRange, 0)),
                };
                self.send(Port::Control, &msg, seq, from);
            }
            C::GetActiveFaults => {
                let f = self.ctx.shared.active_faults_tm();
                let msg = sim::Message::Response(sim::Response::GetActiveFaults(f));
                self.send(Port::Control, &msg, seq, from);
            }
            C::GetAdcs => {
                let a = self.ctx.shared.adcs_tm();
                let msg = sim::Message::Response(sim::Response::GetAdcs(a));
                self.send(Port::Control, &msg, seq, from);
            }
            C::InjectFault(_) | C::ClearFault(_) | C::Snapshot(_) => {
                self.drain_unit();
                let req = Request {
                    peer: Peer::Udp(from),
                    seq,
                    body: Body::Sim(cmd),
                };
                if !self.push_request(Port::Control, req) {
                    self.send(Port::Control, &busy, seq, from);
                }
            }
        }
    }
}

/// The step thread's clock mode of a wire setting (checked).
pub fn clock_mode(c: sim::ClockSetting) -> ClockMode {
    match c.mode {
        sim::ClockMode::Realtime => ClockMode::Realtime,
        sim::ClockMode::Lockstep => ClockMode::Lockstep,
        sim::ClockMode::Fast => ClockMode::Fast,
        sim::ClockMode::Scaled => ClockMode::Scaled(f64::from(c.speed)),
    }
}

/// An error message of a set.
pub trait ErrorMessage {
    fn error(id: CommandId, e: ErrorReply) -> Self;
}

impl ErrorMessage for unit::Message {
    fn error(id: CommandId, e: ErrorReply) -> Self {
        unit::Message::Error(id, e)
    }
}

impl ErrorMessage for sim::Message {
    fn error(id: CommandId, e: ErrorReply) -> Self {
        sim::Message::Error(id, e)
    }
}
