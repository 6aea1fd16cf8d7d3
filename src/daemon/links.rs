//! The daemon's links other than the UDP receive thread: the sending side of every link (for
//! the dispatcher) and the serial link's bridge thread.
//!
//! The serial bridge reads intact frames from [`SerialLink`] (which paces, deframes and counts
//! damage), decodes the unit's requests and queues them for the step thread. A serial device
//! that vanishes (unplugged, the pty's other end closed) is counted as `link_down`; the bridge
//! reopens the path every 500 ms and serves it again when it is back, without a restart.

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::SyncSender;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use iadcs_protocol::uart::{Frame, Repr as UartRepr, HEADER_LEN, MAX_RAW};
use iadcs_protocol::{unit, CommandId, ErrorCode, ErrorReply, Kind};

use super::counters::LinkCounters;
use super::messages::{Body, Request};
use super::recorder::{wall_ns, WireRecord};
use super::Shared;
use crate::devices::faults::BitFlipper;
use crate::link::can::{CanLink, CanStats};
use crate::link::serial::{SerialConfig, SerialError, SerialLink};
use crate::link::Peer;
use crate::pcapng::Direction;
use crate::rt::step_loop::Wake;

/// Index of each link's counters in [`Shared::links`].
pub const UNIT_UDP: usize = 0;
pub const CONTROL_UDP: usize = 1;
pub const SERIAL: usize = 2;
pub const CAN: usize = 3;
/// Names of the counters' links, in [`Shared::links`] order.
pub const LINK_NAMES: [&str; 4] = ["unit-udp", "control-udp", "serial", "can"];

/// The CAN link (it reopens a vanished interface itself).
pub type CanSlot = Arc<CanLink>;

/// A serial link that may come and go.
pub type SerialSlot = Arc<Mutex<Option<Arc<SerialLink>>>>;

/// The sending side of every link.
pub struct LinkSet {
    pub unit_udp: Option<std::net::UdpSocket>,
    pub unit_addr: Option<SocketAddr>,
    pub control_udp: std::net::UdpSocket,
    pub control_addr: Option<SocketAddr>,
    pub serial: Option<SerialSlot>,
    pub can: Option<CanSlot>,
}

/// The deframed UART frame (flags, ID, payload, CRC: SPEC §4 before COBS) of a message, as
/// the capture records it.
pub fn uart_raw(kind: Kind, id: CommandId, payload: &[u8]) -> Vec<u8> {
    let mut raw = [0u8; MAX_RAW];
    let n = payload.len().min(MAX_RAW - HEADER_LEN - 2);
    let mut f = Frame::new_unchecked(&mut raw[..HEADER_LEN + n + 2]);
    UartRepr { kind, id }.emit(&mut f);
    f.payload_mut().copy_from_slice(&payload[..n]);
    f.fill_crc();
    f.into_inner().to_vec()
}

fn capture_serial(
    shared: &Shared,
    capture: &SyncSender<WireRecord>,
    dir: Direction,
    data: Vec<u8>,
) {
    let r = WireRecord::Serial {
        dir,
        wall_ns: wall_ns(),
        sim_ns: shared.sim_ns(),
        data,
    };
    if capture.try_send(r).is_err() {
        LinkCounters::inc(&shared.links[SERIAL].capture_drops);
    }
}

impl LinkSet {
    /// Sends on the serial link, flipping bits at `ber` (the wire bit-flip fault).
    pub fn send_serial(
        &self,
        msg: &unit::Message,
        ber: f64,
        flipper: &mut BitFlipper,
        shared: &Shared,
        capture: &SyncSender<WireRecord>,
    ) {
        let c = &shared.links[SERIAL];
        let link = self
            .serial
            .as_ref()
            .and_then(|s| s.lock().unwrap_or_else(|e| e.into_inner()).clone());
        let Some(link) = link else {
            LinkCounters::inc(&c.send_errors);
            return;
        };
        if ber > 0.0 {
            // The frame as sent (its CRC good) is what the capture keeps; the flips happen on
            // the wire, as the receiver's CRC errors show.
            match link.send_with_bit_errors(msg, flipper, ber) {
                Ok(_) => capture_serial(shared, capture, Direction::Out, raw_of(msg)),
                Err(_) => LinkCounters::inc(&c.send_errors),
            }
        } else {
            send_on_serial(&link, msg, shared, capture);
        }
    }

    /// Sends on the CAN link (to the configured OBC address: single frame or ISO-TP); the
    /// frames reach the capture through the link's tap.
    pub fn send_can(
        &self,
        _addr: u8,
        msg: &unit::Message,
        ber: f64,
        flipper: &mut BitFlipper,
        shared: &Shared,
    ) {
        match &self.can {
            Some(link) => {
                let r = if ber > 0.0 {
                    link.send_with_bit_errors(msg, flipper, ber).map(|_| ())
                } else {
                    link.send(msg)
                };
                if r.is_err() {
                    LinkCounters::inc(&shared.links[CAN].send_errors);
                }
            }
            None => LinkCounters::inc(&shared.links[CAN].send_errors),
        }
    }
}

fn send_on_serial(
    link: &SerialLink,
    msg: &unit::Message,
    shared: &Shared,
    capture: &SyncSender<WireRecord>,
) {
    let c = &shared.links[SERIAL];
    match link.send(msg) {
        Ok(()) => capture_serial(shared, capture, Direction::Out, raw_of(msg)),
        Err(_) => LinkCounters::inc(&c.send_errors),
    }
}

/// The deframed UART frame of `msg`.
fn raw_of(msg: &unit::Message) -> Vec<u8> {
    let mut p = [0u8; iadcs_protocol::MAX_PAYLOAD];
    let n = msg.encode_payload(&mut p).unwrap_or(0);
    uart_raw(msg.kind(), msg.id(), &p[..n])
}

/// What the serial bridge needs.
pub struct SerialBridge {
    pub path: String,
    pub cfg: SerialConfig,
    pub slot: SerialSlot,
    pub requests: rtrb::Producer<Request>,
    pub step_wake: Wake,
    pub shared: Arc<Shared>,
    pub capture: SyncSender<WireRecord>,
    pub stop: Arc<AtomicBool>,
}

/// Opens the serial link (the daemon's start-up: an error here stops it with a clear message).
pub fn open_serial(path: &str, cfg: SerialConfig) -> Result<SerialSlot, SerialError> {
    let link = SerialLink::open(path, cfg)?;
    Ok(Arc::new(Mutex::new(Some(Arc::new(link)))))
}

impl SerialBridge {
    pub fn spawn(self) -> std::io::Result<JoinHandle<()>> {
        std::thread::Builder::new()
            .name("serial-bridge".into())
            .stack_size(super::IO_STACK)
            .spawn(move || self.run())
    }

    fn current(&self) -> Option<Arc<SerialLink>> {
        self.slot.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    fn set(&self, l: Option<Arc<SerialLink>>) {
        *self.slot.lock().unwrap_or_else(|e| e.into_inner()) = l;
    }

    fn run(mut self) {
        let shared = self.shared.clone();
        let counters = &shared.links[SERIAL];
        let mut last_retry = Instant::now();
        // The serial link's own counters are cumulative per link: add the deltas.
        let mut seen = crate::link::serial::SerialStats::default();
        // The UART has one peer: counted once per connection, at its first intact frame.
        let mut peer_counted = false;
        while !self.stop.load(Ordering::Relaxed) {
            let Some(link) = self.current() else {
                if last_retry.elapsed() >= Duration::from_millis(500) {
                    last_retry = Instant::now();
                    if let Ok(l) = SerialLink::open(&self.path, self.cfg) {
                        tracing::info!("serial {}: back, serving again", self.path);
                        seen = Default::default();
                        peer_counted = false;
                        self.set(Some(Arc::new(l)));
                    }
                }
                std::thread::sleep(Duration::from_millis(20));
                continue;
            };
            if let Some(f) = link.recv_timeout(Duration::from_millis(20)) {
                if !peer_counted {
                    peer_counted = true;
                    LinkCounters::inc(&counters.peers_seen);
                }
                capture_serial(
                    &shared,
                    &self.capture,
                    Direction::In,
                    uart_raw(f.kind, f.id, f.payload()),
                );
                self.frame(&link, f.kind, f.id, f.payload(), counters);
            }
            let st = link.stats();
            LinkCounters::add(&counters.bytes_in, st.rx_bytes - seen.rx_bytes);
            LinkCounters::add(
                &counters.frames_in,
                (st.rx_frames + st.rx_damaged()) - (seen.rx_frames + seen.rx_damaged()),
            );
            LinkCounters::add(&counters.crc_errors, st.rx_bad_crc - seen.rx_bad_crc);
            LinkCounters::add(
                &counters.malformed,
                (st.rx_damaged() - st.rx_bad_crc) - (seen.rx_damaged() - seen.rx_bad_crc),
            );
            LinkCounters::add(&counters.queue_drops, st.rx_queue_full - seen.rx_queue_full);
            LinkCounters::add(&counters.bytes_out, st.tx_bytes - seen.tx_bytes);
            LinkCounters::add(&counters.frames_out, st.tx_frames - seen.tx_frames);
            LinkCounters::add(&counters.send_errors, st.tx_queue_full - seen.tx_queue_full);
            seen = st;
            if let Some(why) = link.closed() {
                tracing::warn!(
                    "serial {}: link down ({why}); retrying every 500 ms",
                    self.path
                );
                LinkCounters::inc(&counters.link_down);
                self.set(None);
                last_retry = Instant::now();
            }
        }
    }

    fn frame(
        &mut self,
        link: &SerialLink,
        kind: Kind,
        id: CommandId,
        payload: &[u8],
        counters: &LinkCounters,
    ) {
        if kind != Kind::Request {
            LinkCounters::inc(&counters.wrong_kind);
            return;
        }
        match unit::Command::decode(id, payload) {
            Ok(cmd) => {
                let req = Request {
                    peer: Peer::Serial,
                    seq: 0,
                    body: Body::Unit(cmd),
                };
                if self.requests.push(req).is_err() {
                    LinkCounters::inc(&counters.queue_drops);
                    let busy = unit::Message::Error(id, ErrorReply::new(ErrorCode::Busy, 0));
                    send_on_serial(link, &busy, &self.shared, &self.capture);
                } else {
                    self.step_wake.wake();
                }
            }
            Err(e) => {
                if matches!(e, iadcs_protocol::Error::UnknownId(_)) {
                    LinkCounters::inc(&counters.unknown_ids);
                } else {
                    LinkCounters::inc(&counters.bad_payload);
                }
                let reply = ErrorReply::for_decode_error(&e)
                    .unwrap_or(ErrorReply::new(ErrorCode::BadLength, 0));
                send_on_serial(
                    link,
                    &unit::Message::Error(id, reply),
                    &self.shared,
                    &self.capture,
                );
            }
        }
    }
}

/// The CAN link's bridge: requests to the step thread, decode errors answered, the link's own
/// counters folded into the daemon's.
pub struct CanBridge {
    pub link: CanSlot,
    pub requests: rtrb::Producer<Request>,
    pub step_wake: Wake,
    pub shared: Arc<Shared>,
    pub stop: Arc<AtomicBool>,
}

impl CanBridge {
    pub fn spawn(self) -> std::io::Result<JoinHandle<()>> {
        std::thread::Builder::new()
            .name("can-bridge".into())
            .stack_size(super::IO_STACK)
            .spawn(move || self.run())
    }

    fn run(mut self) {
        let shared = self.shared.clone();
        let c = &shared.links[CAN];
        let mut seen = CanStats::default();
        while !self.stop.load(Ordering::Relaxed) {
            if let Some(m) = self.link.recv_timeout(Duration::from_millis(20)) {
                match m.message() {
                    Ok(unit::Message::Request(cmd)) => {
                        let req = Request {
                            peer: Peer::Can(m.source),
                            seq: 0,
                            body: Body::Unit(cmd),
                        };
                        if self.requests.push(req).is_err() {
                            LinkCounters::inc(&c.queue_drops);
                            let busy =
                                unit::Message::Error(m.id, ErrorReply::new(ErrorCode::Busy, 0));
                            if self.link.send(&busy).is_err() {
                                LinkCounters::inc(&c.send_errors);
                            }
                        } else {
                            self.step_wake.wake();
                        }
                    }
                    Ok(_) => LinkCounters::inc(&c.wrong_kind),
                    Err(e) => {
                        let reply = ErrorReply::for_decode_error(&e)
                            .unwrap_or(ErrorReply::new(ErrorCode::BadLength, 0));
                        if self.link.send(&unit::Message::Error(m.id, reply)).is_err() {
                            LinkCounters::inc(&c.send_errors);
                        }
                    }
                }
            }
            let st = self.link.stats();
            let d = |a: u64, b: u64| a.saturating_sub(b);
            LinkCounters::add(&c.frames_in, d(st.rx_frames, seen.rx_frames));
            LinkCounters::add(&c.bytes_in, d(st.rx_bytes, seen.rx_bytes));
            LinkCounters::add(&c.frames_out, d(st.tx_frames, seen.tx_frames));
            LinkCounters::add(&c.bytes_out, d(st.tx_bytes, seen.tx_bytes));
            LinkCounters::add(
                &c.unknown_ids,
                d(st.rx_unknown_ids(), seen.rx_unknown_ids()),
            );
            LinkCounters::add(&c.malformed, d(st.rx_malformed(), seen.rx_malformed()));
            LinkCounters::add(
                &c.bad_payload,
                d(
                    st.rx_bad_length + st.rx_bad_payload,
                    seen.rx_bad_length + seen.rx_bad_payload,
                ),
            );
            LinkCounters::add(
                &c.isotp_timeouts,
                d(
                    st.rx_isotp_timeouts + st.tx_isotp_timeouts,
                    seen.rx_isotp_timeouts + seen.tx_isotp_timeouts,
                ),
            );
            LinkCounters::add(&c.queue_drops, d(st.rx_queue_full, seen.rx_queue_full));
            LinkCounters::add(
                &c.send_errors,
                d(
                    st.tx_queue_full + st.tx_dropped_down + st.tx_dropped_busy,
                    seen.tx_queue_full + seen.tx_dropped_down + seen.tx_dropped_busy,
                ),
            );
            LinkCounters::add(&c.peers_seen, d(st.peers_seen, seen.peers_seen));
            LinkCounters::add(&c.link_down, d(st.link_down, seen.link_down));
            seen = st;
        }
    }
}
