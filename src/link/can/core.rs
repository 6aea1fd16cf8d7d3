//! The CAN link's frame handling without a socket: frames in, requests and frames out.
//!
//! [`CanCore`] plays the unit on the bus as SPEC §5 says: single frames under the unit's node
//! address (§5.1) and one ISO-TP channel each way with the on-board computer (ISO 15765-2
//! normal fixed addressing, §5.2), through the protocol crate's `isotp` sender and receiver.
//! Time is the caller's (µs, monotonic), as in the protocol crate, so every path here is
//! tested on the host; the socket side (`super::io`) only moves frames and keeps the clock.
//!
//! What is delivered: every request addressed to the unit that the transport carried intact
//! (a single frame under the unit's node with kind Request, or a completed ISO-TP reception
//! whose unit header says Request), as kind, command ID and payload bytes. A request whose
//! payload does not decode (unknown command, wrong length, a field out of range) is delivered
//! too, as the UART link delivers every frame with a good CRC: SPEC §5.1 has the unit answer
//! it with an Error frame, and [`RxMessage::message`] says which. Each outcome is counted.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use iadcs_protocol::can::{self, field, isotp_id, CanFrame, CanId, PAD};
use iadcs_protocol::isotp::{self, FlowStatus, Pci, RxEvent};
use iadcs_protocol::unit::Message;
use iadcs_protocol::{CommandId, Error, Kind, MAX_MESSAGE, MAX_PAYLOAD};

/// Most data bytes one message of the unit's set puts on the wire (all its frames): 259 bytes
/// over classic ISO-TP are an FF and 37 CFs of 8 bytes (304); FD needs less.
pub const MAX_WIRE_DATA: usize = 320;

/// A request that reached the unit, copied out of the frame or the ISO-TP buffer.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct RxMessage {
    /// Message kind (always [`Kind::Request`]: the unit accepts nothing else).
    pub kind: Kind,
    /// Command ID.
    pub id: CommandId,
    /// Node address of the sender: the ISO-TP source address, or for a single frame (whose id
    /// names only the unit, SPEC §5.1) the configured on-board computer.
    pub source: u8,
    /// Whether it came over ISO-TP (else as one single frame).
    pub isotp: bool,
    len: u16,
    payload: [u8; MAX_PAYLOAD],
}

impl RxMessage {
    fn new(kind: Kind, id: CommandId, source: u8, isotp: bool, payload: &[u8]) -> Self {
        let len = payload.len().min(MAX_PAYLOAD);
        let mut m = RxMessage {
            kind,
            id,
            source,
            isotp,
            len: len as u16,
            payload: [0; MAX_PAYLOAD],
        };
        m.payload[..len].copy_from_slice(&payload[..len]);
        m
    }

    /// The payload bytes (an FD single frame's padding removed when the length was right).
    pub fn payload(&self) -> &[u8] {
        &self.payload[..usize::from(self.len)]
    }

    /// Decodes the request ([`Error::UnknownId`], [`Error::BadLength`], … for one the unit
    /// must answer with an Error frame).
    pub fn message(&self) -> Result<Message, Error> {
        Message::decode(self.kind, self.id, self.payload())
    }
}

impl std::fmt::Debug for RxMessage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "RxMessage({:?} {} from {:02X}{} {:02X?})",
            self.kind,
            self.id,
            self.source,
            if self.isotp { " ISO-TP" } else { "" },
            self.payload()
        )
    }
}

macro_rules! counters {
    ($($(#[$doc:meta])* $name:ident,)*) => {
        /// Counters of a CAN link (cumulative).
        #[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
        pub struct CanStats {
            $($(#[$doc])* pub $name: u64,)*
            /// Distinct node addresses seen sending to the unit (ISO-TP source addresses; single
            /// frames count as the on-board computer's).
            pub peers_seen: u64,
        }

        /// The counters as the I/O thread bumps them and [`Counters::snapshot`] reads them.
        #[derive(Default)]
        pub(crate) struct Counters {
            $($name: AtomicU64,)*
            peers: [AtomicU64; 4],
        }

        impl Counters {
            pub(crate) fn snapshot(&self) -> CanStats {
                let g = |c: &AtomicU64| c.load(Ordering::Relaxed);
                CanStats {
                    $($name: g(&self.$name),)*
                    peers_seen: self.peers.iter().map(|p| u64::from(g(p).count_ones())).sum(),
                }
            }
        }
    };
}

counters! {
    /// Frames read from the bus (data, remote and error frames alike).
    rx_frames,
    /// Data bytes of the frames read.
    rx_bytes,
    /// Requests delivered (whether or not their payload decodes).
    rx_requests,
    /// Of those: unknown command IDs (`UnknownId`).
    rx_unknown_command,
    /// Of those: a payload length that is not the command's (`BadLength`).
    rx_bad_length,
    /// Of those: a payload that does not decode otherwise (a field out of range).
    rx_bad_payload,
    /// Frames not addressed to the unit: other nodes, other kinds, 11-bit ids, other ids.
    rx_not_for_unit,
    /// ISO-TP frames addressed to the unit from a node other than the on-board computer.
    rx_other_peer,
    /// FD frames on a classic link or classic frames on the FD link's ISO-TP channel.
    rx_wrong_format,
    /// Remote (RTR) frames (the protocol has none).
    rx_remote,
    /// ISO-TP receptions whose unit header was not a request (another kind, kind bits > 3,
    /// shorter than the header).
    rx_bad_unit,
    /// ISO-TP frames that broke the protocol: bad PCI, a CF while idle, a short CF, an FF
    /// announcing more than a message (answered with FC overflow).
    rx_isotp_malformed,
    /// ISO-TP consecutive frames with the wrong sequence number (the reception is dropped).
    rx_isotp_sequence,
    /// ISO-TP receptions dropped because the next CF did not come within N_Cr.
    rx_isotp_timeouts,
    /// Requests dropped because the receive queue was full.
    rx_queue_full,
    /// Reads of a frame the kernel handed over in a form this link cannot take.
    rx_unreadable,
    /// CAN error frames (bus errors reported by the controller).
    bus_errors,
    /// Messages accepted for sending, and the frames and data bytes written.
    tx_messages,
    tx_frames,
    tx_bytes,
    /// Sends refused because the transmit queue was full.
    tx_queue_full,
    /// ISO-TP transmissions dropped because the peer's FC did not come within N_Bs.
    tx_isotp_timeouts,
    /// ISO-TP transmissions the peer ended (FC overflow, too many FC waits) or that broke
    /// off (an unexpected FC).
    tx_isotp_aborted,
    /// Messages dropped because the link was down (taken from the queue while it was, or in
    /// flight when it went down).
    tx_dropped_down,
    /// Frames dropped after the interface refused them for too long (`ENOBUFS`).
    tx_dropped_busy,
    /// Bits flipped on purpose by `CanLink::send_with_bit_errors` (the wire bit-flip fault).
    tx_bits_flipped,
    /// The interface went down or the socket failed (each close), and came back (each reopen).
    link_down,
    link_up,
}

impl CanStats {
    /// Frames or requests the unit did not take as a valid request: the sum of every
    /// malformed kind.
    pub fn rx_malformed(&self) -> u64 {
        self.rx_bad_length
            + self.rx_bad_payload
            + self.rx_wrong_format
            + self.rx_remote
            + self.rx_bad_unit
            + self.rx_isotp_malformed
            + self.rx_isotp_sequence
            + self.rx_unreadable
    }

    /// Unknown IDs: frames not addressed to the unit (or from another peer) and unknown
    /// command IDs.
    pub fn rx_unknown_ids(&self) -> u64 {
        self.rx_not_for_unit + self.rx_other_peer + self.rx_unknown_command
    }
}

pub(crate) fn bump(c: &AtomicU64, n: u64) {
    c.fetch_add(n, Ordering::Relaxed);
}

impl Counters {
    fn peer(&self, addr: u8) {
        let (word, bit) = (usize::from(addr / 64), addr % 64);
        self.peers[word].fetch_or(1 << bit, Ordering::Relaxed);
    }
    pub(crate) fn rx_frames(&self, bytes: usize) {
        bump(&self.rx_frames, 1);
        bump(&self.rx_bytes, bytes as u64);
    }
    pub(crate) fn remote(&self) {
        bump(&self.rx_remote, 1);
    }
    pub(crate) fn bus_error(&self) {
        bump(&self.bus_errors, 1);
    }
    pub(crate) fn unreadable(&self) {
        bump(&self.rx_unreadable, 1);
    }
    pub(crate) fn queue_full(&self) {
        bump(&self.rx_queue_full, 1);
    }
    pub(crate) fn tx_queue_full(&self) {
        bump(&self.tx_queue_full, 1);
    }
    pub(crate) fn written(&self, bytes: usize) {
        bump(&self.tx_frames, 1);
        bump(&self.tx_bytes, bytes as u64);
    }
    pub(crate) fn flipped(&self, bits: u32) {
        bump(&self.tx_bits_flipped, u64::from(bits));
    }
    pub(crate) fn dropped_down(&self) {
        bump(&self.tx_dropped_down, 1);
    }
    pub(crate) fn dropped_busy(&self) {
        bump(&self.tx_dropped_busy, 1);
    }
    pub(crate) fn down(&self) {
        bump(&self.link_down, 1);
    }
    pub(crate) fn up(&self) {
        bump(&self.link_up, 1);
    }
}

/// The bit-error mask of one message: XORed onto its frames' data bytes in order.
#[derive(Clone, Copy)]
pub struct Mask {
    len: usize,
    bits: [u8; MAX_WIRE_DATA],
}

impl Mask {
    /// An all-zero mask for `len` data bytes (at most [`MAX_WIRE_DATA`]).
    pub fn zero(len: usize) -> Mask {
        Mask {
            len: len.min(MAX_WIRE_DATA),
            bits: [0; MAX_WIRE_DATA],
        }
    }
    /// The mask's bytes, to set bits in.
    pub fn bytes_mut(&mut self) -> &mut [u8] {
        &mut self.bits[..self.len]
    }
}

/// Addresses, frame format and ISO-TP parameters of a [`CanCore`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CoreConfig {
    /// The unit's node address.
    pub unit: u8,
    /// The on-board computer's node address.
    pub obc: u8,
    /// CAN FD (single frames up to 64 bytes, ISO-TP over 64-byte FD frames, BRS set).
    pub fd: bool,
    /// ISO-TP timers and the flow control we ask of the peer (`tx_dl` follows `fd`).
    pub isotp: isotp::Config,
}

impl CoreConfig {
    fn isotp(&self) -> isotp::Config {
        isotp::Config {
            tx_dl: if self.fd { 64 } else { 8 },
            padding: Some(PAD),
            ..self.isotp
        }
    }
}

/// Data bytes `msg` puts on the wire (all its frames, padding included): one single frame
/// when it fits, else its ISO-TP frames as the sender emits them.
pub fn wire_data_len(msg: &Message, cfg: &CoreConfig) -> Result<usize, Error> {
    let size = Message::payload_size(msg.kind(), msg.id())?;
    if let Some(n) = can::single_data_len(size, cfg.fd) {
        return Ok(n);
    }
    let mut unit = [0u8; MAX_MESSAGE];
    let n = msg.encode_unit(&mut unit)?;
    // The frames do not depend on the flow control (only their timing does): run a sender.
    let mut s = isotp::Sender::<MAX_MESSAGE>::new(cfg.isotp());
    s.start(&unit[..n], 0)?;
    let mut total = 0;
    let mut first = true;
    while let Some(f) = s.poll(0)? {
        total += f.data().len();
        if first {
            s.on_flow_control(FlowStatus::ClearToSend, 0, 0, 0)?;
            first = false;
        }
    }
    Ok(total)
}

/// The unit's end of the bus: single frames and one ISO-TP channel each way.
pub struct CanCore {
    cfg: CoreConfig,
    rx: isotp::Receiver<MAX_MESSAGE>,
    tx: isotp::Sender<MAX_MESSAGE>,
    single: Option<CanFrame>,
    mask: Option<Mask>,
    mask_at: usize,
    counters: Arc<Counters>,
}

impl CanCore {
    /// An idle core counting into `counters`.
    pub(crate) fn new(cfg: CoreConfig, counters: Arc<Counters>) -> CanCore {
        CanCore {
            cfg,
            rx: isotp::Receiver::new(cfg.isotp()),
            tx: isotp::Sender::new(cfg.isotp()),
            single: None,
            mask: None,
            mask_at: 0,
            counters,
        }
    }

    /// Counters so far.
    pub fn stats(&self) -> CanStats {
        self.counters.snapshot()
    }

    /// `(tx, rx)` ISO-TP ids: unit → OBC and OBC → unit (SPEC §5.2).
    pub fn isotp_ids(&self) -> (u32, u32) {
        (
            isotp_id(self.cfg.obc, self.cfg.unit),
            isotp_id(self.cfg.unit, self.cfg.obc),
        )
    }

    /// Whether a message is still going out.
    pub fn is_sending(&self) -> bool {
        self.single.is_some() || self.tx.is_busy()
    }

    /// The earliest time (µs) at which [`CanCore::poll`] has something to do: a CF due after
    /// STmin, or an ISO-TP timer.
    pub fn next_deadline(&self) -> Option<u64> {
        match (self.tx.next_deadline(), self.rx.next_deadline()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Drops every transfer in progress (the bus went down); a message being sent counts as
    /// dropped.
    pub fn reset(&mut self) {
        if self.is_sending() {
            self.counters.dropped_down();
        }
        self.single = None;
        self.tx.abort();
        self.rx = isotp::Receiver::new(self.cfg.isotp());
        self.mask = None;
    }

    /// Starts sending `msg` (a single frame if it fits, else ISO-TP), its frames' data bytes
    /// XORed with `mask` if given. [`Error::Busy`] while the previous message is going out;
    /// [`Error::BadFlags`] for a request (the unit sends none).
    pub fn start(&mut self, msg: &Message, mask: Option<Mask>, now_us: u64) -> Result<(), Error> {
        if self.is_sending() {
            return Err(Error::Busy);
        }
        if msg.kind() == Kind::Request {
            return Err(Error::BadFlags(Kind::Request as u8));
        }
        let size = Message::payload_size(msg.kind(), msg.id())?;
        if can::single_data_len(size, self.cfg.fd).is_some() {
            self.single = Some(can::encode_single(
                msg,
                self.cfg.unit,
                self.cfg.fd,
                self.cfg.fd,
            )?);
        } else {
            let mut unit = [0u8; MAX_MESSAGE];
            let n = msg.encode_unit(&mut unit)?;
            self.tx.start(&unit[..n], now_us)?;
        }
        self.mask = mask;
        self.mask_at = 0;
        bump(&self.counters.tx_messages, 1);
        Ok(())
    }

    /// The next frame to put on the bus now, if one is due: a flow control owed to the peer,
    /// the single frame, or the next ISO-TP frame. Expired ISO-TP timers are counted here.
    pub fn poll(&mut self, now_us: u64) -> Option<CanFrame> {
        match self.rx.poll(now_us) {
            Ok(Some(f)) => return self.wrap(f.data(), false),
            Ok(None) => {}
            Err(_) => bump(&self.counters.rx_isotp_timeouts, 1),
        }
        if let Some(f) = self.single.take() {
            return self.masked(f);
        }
        match self.tx.poll(now_us) {
            Ok(Some(f)) => self.wrap(f.data(), true),
            Ok(None) => None,
            Err(Error::Timeout) => {
                bump(&self.counters.tx_isotp_timeouts, 1);
                None
            }
            Err(_) => {
                bump(&self.counters.tx_isotp_aborted, 1);
                None
            }
        }
    }

    /// `data` as a frame on the unit → OBC ISO-TP id; the bit-error mask applied to message
    /// frames (not to flow control).
    fn wrap(&mut self, data: &[u8], message: bool) -> Option<CanFrame> {
        let (tx_id, _) = self.isotp_ids();
        let f = if self.cfg.fd {
            CanFrame::new_fd(tx_id, true, true, data)
        } else {
            CanFrame::new(tx_id, true, data)
        };
        match f {
            Ok(f) if message => self.masked(f),
            Ok(f) => Some(f),
            Err(_) => None,
        }
    }

    /// `f` with the next bytes of the bit-error mask XORed onto its data (same id and format).
    fn masked(&mut self, f: CanFrame) -> Option<CanFrame> {
        let Some(mask) = &self.mask else {
            return Some(f);
        };
        let mut buf = [0u8; 64];
        let d = f.data();
        buf[..d.len()].copy_from_slice(d);
        for b in buf[..d.len()].iter_mut() {
            if let Some(m) = mask.bits[..mask.len].get(self.mask_at) {
                *b ^= m;
            }
            self.mask_at += 1;
        }
        let data = &buf[..d.len()];
        if f.is_fd() {
            CanFrame::new_fd(f.id(), f.is_extended(), f.is_brs(), data).ok()
        } else {
            CanFrame::new(f.id(), f.is_extended(), data).ok()
        }
    }

    /// A data frame from the bus. Returns a request addressed to the unit, if this frame
    /// completed one; everything else is counted.
    pub fn on_frame(&mut self, f: &CanFrame, now_us: u64) -> Option<RxMessage> {
        self.counters.rx_frames(f.data().len());
        let c = &self.counters;
        if !f.is_extended() {
            bump(&c.rx_not_for_unit, 1);
            return None;
        }
        let id = f.id();
        let group = field::get(id, field::GROUP) as u8;
        if group == field::PF_PHYSICAL || group == field::PF_FUNCTIONAL {
            let target = field::get(id, field::TARGET) as u8;
            let source = field::get(id, field::SOURCE) as u8;
            if group != field::PF_PHYSICAL || target != self.cfg.unit {
                bump(&c.rx_not_for_unit, 1);
                return None;
            }
            c.peer(source);
            if id != self.isotp_ids().1 {
                // Another node (or priority) addressing the unit: one channel, with the OBC.
                bump(
                    if source == self.cfg.obc {
                        &c.rx_not_for_unit
                    } else {
                        &c.rx_other_peer
                    },
                    1,
                );
                return None;
            }
            if f.is_fd() != self.cfg.fd {
                // Linux can-isotp keeps classic and FD channels apart the same way.
                bump(&c.rx_wrong_format, 1);
                return None;
            }
            return self.on_isotp(f.data(), source, now_us);
        }
        let Some(cid) = CanId::from_raw(id) else {
            bump(&c.rx_not_for_unit, 1);
            return None;
        };
        if cid.node != self.cfg.unit || cid.kind != Kind::Request {
            bump(&c.rx_not_for_unit, 1);
            return None;
        }
        c.peer(self.cfg.obc);
        if f.is_fd() && !self.cfg.fd {
            bump(&c.rx_wrong_format, 1);
            return None;
        }
        let d = f.data();
        // The FD padding goes when the frame has the command's padded length (SPEC §5.1).
        let payload = match Message::payload_size(Kind::Request, cid.id) {
            Ok(size) if can::single_data_len(size, f.is_fd()) == Some(d.len()) => &d[..size],
            _ => d,
        };
        let m = RxMessage::new(Kind::Request, cid.id, self.cfg.obc, false, payload);
        self.delivered(&m);
        Some(m)
    }

    fn on_isotp(&mut self, data: &[u8], source: u8, now_us: u64) -> Option<RxMessage> {
        let c = Arc::clone(&self.counters);
        if let Ok(Pci::FlowControl {
            status,
            block_size,
            st_min,
        }) = isotp::parse(data)
        {
            if self
                .tx
                .on_flow_control(status, block_size, st_min, now_us)
                .is_err()
            {
                bump(&c.tx_isotp_aborted, 1);
            }
            return None;
        }
        let n = match self.rx.on_frame(data, now_us) {
            Ok(RxEvent::InProgress) => return None,
            Ok(RxEvent::Complete(n)) => n,
            Err(Error::OutOfOrder { .. }) => {
                bump(&c.rx_isotp_sequence, 1);
                return None;
            }
            Err(_) => {
                bump(&c.rx_isotp_malformed, 1);
                return None;
            }
        };
        let unit = self.rx.message(n);
        let m = match unit {
            [k, g, cmd, payload @ ..] if *k == Kind::Request as u8 => RxMessage::new(
                Kind::Request,
                CommandId::new(*g, *cmd),
                source,
                true,
                payload,
            ),
            _ => {
                bump(&c.rx_bad_unit, 1);
                return None;
            }
        };
        self.delivered(&m);
        Some(m)
    }

    fn delivered(&self, m: &RxMessage) {
        let c = &self.counters;
        bump(&c.rx_requests, 1);
        match m.message() {
            Ok(_) => {}
            Err(Error::UnknownId(_)) => bump(&c.rx_unknown_command, 1),
            Err(Error::BadLength { .. }) => bump(&c.rx_bad_length, 1),
            Err(_) => bump(&c.rx_bad_payload, 1),
        }
    }
}

#[cfg(test)]
#[path = "core_tests.rs"]
mod tests;
