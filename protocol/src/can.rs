//! CAN mapping: classic CAN 2.0B with 29-bit identifiers, optional CAN FD.
//!
//! ```text
//! 29-bit id:  28..26 priority | 25..24 kind | 23..16 group | 15..8 cmd | 7..0 node address
//! ```
//! A message whose payload fits one frame (≤ 8 bytes classic, ≤ 64 FD) travels as a single
//! frame under that id, payload bytes = the frame's data (FD frames padded with 0xCC to a
//! valid length). Longer messages travel over ISO-TP ([`crate::isotp`]) on a pair of ids in
//! ISO 15765-2 *normal fixed addressing* form: `0x18DA_TTSS` (priority 6, PF 0xDA, target
//! TT, source SS). With the default addresses (unit 0x30, on-board computer 0xF1):
//! OBC → unit `0x18DA30F1`, unit → OBC `0x18DAF130`. The ISO-TP payload is the message as
//! `[kind][group][cmd][payload…]`. Group 0xDA/0xDB is never a command group, so the two id
//! spaces cannot collide. Simulator control never travels on CAN.

use core::fmt;

use crate::error::{Error, Result};
use crate::id::{CommandId, Kind};
use crate::isotp::{self, Config as IsoTpConfig, RxEvent};
use crate::unit::Message;
use crate::{MessageSet, MAX_MESSAGE};

/// Default node address of the unit.
pub const UNIT_ADDRESS: u8 = 0x30;
/// Default node address of the on-board computer (the ISO 15765-4 tester address).
pub const OBC_ADDRESS: u8 = 0xF1;
/// Largest 29-bit identifier.
pub const EFF_MASK: u32 = 0x1FFF_FFFF;
/// Largest 11-bit identifier.
pub const SFF_MASK: u32 = 0x7FF;
/// Pad byte of CAN FD single frames.
pub const PAD: u8 = isotp::PAD;

/// Bit fields of the 29-bit identifier (bit 0 = least significant), with the accessors that
/// read and write them: no shifts or masks outside this module.
///
/// Both id forms share one layout, the SAE J1939 one that ISO 15765-2 normal fixed addressing
/// also uses: priority, two page bits, PF, PS, SA. A single-frame id puts the message kind in
/// the page bits, the command group in PF, the command in PS and the unit's node address in
/// SA; an ISO-TP id has priority 6, page bits 0, PF `0xDA` (physical addressing), the
/// target address in PS and the source address in SA.
pub mod field {
    use core::ops::Range;

    /// Priority (0 wins arbitration).
    pub const PRIORITY: Range<u32> = 26..29;
    /// Message kind (single frames; the J1939 EDP and DP bits, 0 in ISO-TP ids).
    pub const KIND: Range<u32> = 24..26;
    /// Command group (single frames) or PDU format (ISO-TP: [`PF_PHYSICAL`]).
    pub const GROUP: Range<u32> = 16..24;
    /// Command (single frames) or the target address (ISO-TP).
    pub const CMD: Range<u32> = 8..16;
    /// The unit's node address (single frames) or the source address (ISO-TP).
    pub const NODE: Range<u32> = 0..8;
    /// ISO-TP: the target address.
    pub const TARGET: Range<u32> = CMD;
    /// ISO-TP: the source address.
    pub const SOURCE: Range<u32> = NODE;

    /// Priority of ISO-TP ids (ISO 15765-2 normal fixed addressing).
    pub const ISOTP_PRIORITY: u32 = 6;
    /// PDU format of physically addressed ISO-TP frames.
    pub const PF_PHYSICAL: u8 = 0xDA;
    /// PDU format of functionally addressed ISO-TP frames.
    pub const PF_FUNCTIONAL: u8 = 0xDB;

    pub use crate::bits::{get, put};
}

/// Priority of each kind on the bus (lower = wins arbitration). Receivers ignore it.
pub const fn default_priority(kind: Kind) -> u8 {
    match kind {
        Kind::Error => 2,
        Kind::Request | Kind::Response => 3,
        Kind::Telemetry => 5,
    }
}

/// The ISO-TP id for a frame from `source` to `target` (normal fixed addressing, physical).
pub const fn isotp_id(target: u8, source: u8) -> u32 {
    field::put(field::PRIORITY, field::ISOTP_PRIORITY)
        | field::put(field::GROUP, field::PF_PHYSICAL as u32)
        | field::put(field::TARGET, target as u32)
        | field::put(field::SOURCE, source as u32)
}

/// The fields of a single-frame message's 29-bit id.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CanId {
    /// Priority 0–7.
    pub priority: u8,
    /// Message kind.
    pub kind: Kind,
    /// Command ID.
    pub id: CommandId,
    /// The unit's node address (in both directions).
    pub node: u8,
}

impl CanId {
    /// The id of `kind`/`id` for the unit at `node`, with the kind's default priority.
    pub const fn new(kind: Kind, id: CommandId, node: u8) -> CanId {
        CanId {
            priority: default_priority(kind),
            kind,
            id,
            node,
        }
    }
    /// The fields of a raw 29-bit identifier (`None` above 29 bits, and for the ISO-TP
    /// groups [`field::PF_PHYSICAL`]/[`field::PF_FUNCTIONAL`]).
    pub const fn from_raw(raw: u32) -> Option<CanId> {
        if raw > EFF_MASK {
            return None;
        }
        let group = field::get(raw, field::GROUP) as u8;
        if group == field::PF_PHYSICAL || group == field::PF_FUNCTIONAL {
            return None;
        }
        Some(CanId {
            priority: field::get(raw, field::PRIORITY) as u8,
            kind: Kind::from_bits(field::get(raw, field::KIND) as u8),
            id: CommandId::new(group, field::get(raw, field::CMD) as u8),
            node: field::get(raw, field::NODE) as u8,
        })
    }
    /// The raw 29-bit identifier (the mirror of [`CanId::from_raw`]; a priority above 7 is
    /// cut to its three bits).
    pub const fn to_raw(self) -> u32 {
        field::put(field::PRIORITY, self.priority as u32)
            | field::put(field::KIND, self.kind as u32)
            | field::put(field::GROUP, self.id.group as u32)
            | field::put(field::CMD, self.id.cmd as u32)
            | field::put(field::NODE, self.node as u32)
    }
}

/// A CAN or CAN FD frame (this crate's own type; convert to your driver's frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CanFrame {
    id: u32,
    extended: bool,
    fd: bool,
    brs: bool,
    len: u8,
    data: [u8; 64],
}

impl CanFrame {
    /// A classic frame (≤ 8 data bytes).
    pub fn new(id: u32, extended: bool, data: &[u8]) -> Result<CanFrame> {
        if data.len() > 8 {
            return Err(Error::BadCanFrame("classic CAN frame longer than 8 bytes"));
        }
        Self::build(id, extended, false, false, data)
    }

    /// A CAN FD frame; `data.len()` must be a valid FD length (0–8, 12, 16, 20, 24, 32, 48, 64).
    pub fn new_fd(id: u32, extended: bool, brs: bool, data: &[u8]) -> Result<CanFrame> {
        if !isotp::is_fd_len(data.len()) {
            return Err(Error::BadCanFrame("invalid CAN FD data length"));
        }
        Self::build(id, extended, true, brs, data)
    }

    fn build(id: u32, extended: bool, fd: bool, brs: bool, data: &[u8]) -> Result<CanFrame> {
        if (extended && id > EFF_MASK) || (!extended && id > SFF_MASK) {
            return Err(Error::BadCanFrame("identifier out of range"));
        }
        let mut d = [0u8; 64];
        d[..data.len()].copy_from_slice(data);
        Ok(CanFrame {
            id,
            extended,
            fd,
            brs,
            len: data.len() as u8,
            data: d,
        })
    }

    /// Identifier (11 or 29 bits).
    pub fn id(&self) -> u32 {
        self.id
    }
    /// Whether the id is 29-bit.
    pub fn is_extended(&self) -> bool {
        self.extended
    }
    /// Whether this is a CAN FD frame.
    pub fn is_fd(&self) -> bool {
        self.fd
    }
    /// Whether the FD bit-rate switch is set.
    pub fn is_brs(&self) -> bool {
        self.brs
    }
    /// Data bytes.
    pub fn data(&self) -> &[u8] {
        &self.data[..self.len as usize]
    }

    /// A `candump -L` line for this frame: `(seconds.micros) iface ID#DATA`
    /// (`ID##F DATA` for FD, F = flags hex digit: 1 = BRS). Usable with `cantools decode`
    /// and `canplayer`.
    pub fn candump<'a>(&'a self, iface: &'a str, time_us: u64) -> Candump<'a> {
        Candump {
            frame: self,
            iface,
            time_us,
        }
    }

    /// Parse the frame part of a `candump -L` line (`(t) iface ID#DATA`, or just `ID#DATA`).
    pub fn from_candump(line: &str) -> Result<CanFrame> {
        let bad = Error::BadCanFrame("not a candump -L frame");
        let frame = line.split_whitespace().last().ok_or(bad)?;
        let (id_s, rest) = frame.split_once('#').ok_or(bad)?;
        let id = u32::from_str_radix(id_s, 16).map_err(|_| bad)?;
        let extended = id_s.len() > 3;
        let (fd, brs, hex) = match rest.strip_prefix('#') {
            Some(r) => {
                let flags = r
                    .get(..1)
                    .and_then(|f| u8::from_str_radix(f, 16).ok())
                    .ok_or(bad)?;
                (true, flags & 1 != 0, &r[1..])
            }
            None => (false, false, rest),
        };
        if !hex.is_ascii() || hex.len() % 2 != 0 || hex.len() > 128 {
            return Err(bad);
        }
        let mut d = [0u8; 64];
        for (i, slot) in d.iter_mut().take(hex.len() / 2).enumerate() {
            *slot = u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).map_err(|_| bad)?;
        }
        let data = &d[..hex.len() / 2];
        if fd {
            CanFrame::new_fd(id, extended, brs, data)
        } else {
            CanFrame::new(id, extended, data)
        }
    }
}

/// [`CanFrame::candump`]'s `Display`.
pub struct Candump<'a> {
    frame: &'a CanFrame,
    iface: &'a str,
    time_us: u64,
}

impl fmt::Display for Candump<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "({}.{:06}) {} ",
            self.time_us / 1_000_000,
            self.time_us % 1_000_000,
            self.iface
        )?;
        if self.frame.extended {
            write!(f, "{:08X}", self.frame.id)?;
        } else {
            write!(f, "{:03X}", self.frame.id)?;
        }
        if self.frame.fd {
            write!(f, "##{:X}", u8::from(self.frame.brs))?;
        } else {
            write!(f, "#")?;
        }
        for b in self.frame.data() {
            write!(f, "{b:02X}")?;
        }
        Ok(())
    }
}

/// Data length of a single frame carrying an `n`-byte payload: `n` on classic CAN (≤ 8),
/// the smallest valid FD length ≥ `n` on CAN FD (≤ 64); `None` if it does not fit one frame.
pub const fn single_data_len(n: usize, fd: bool) -> Option<usize> {
    match (fd, n) {
        (false, 0..=8) => Some(n),
        (true, 0..=64) => Some(isotp::fd_padlen(n)),
        _ => None,
    }
}

/// Largest payload of a single frame.
const fn single_max(fd: bool) -> usize {
    if fd {
        64
    } else {
        8
    }
}

/// Decode a single-frame message (any node). Classic frames must have exactly the message's
/// length; FD frames the smallest valid FD length that holds it.
pub fn decode_single(frame: &CanFrame) -> Result<(CanId, Message)> {
    let bad_id = Error::BadCanFrame("not a single-frame message id");
    if !frame.extended {
        return Err(bad_id);
    }
    let cid = CanId::from_raw(frame.id).ok_or(bad_id)?;
    let size = Message::payload_size(cid.kind, cid.id)?;
    let d = frame.data();
    if single_data_len(size, frame.fd) != Some(d.len()) {
        return Err(Error::BadLength {
            id: cid.id,
            expected: size,
            got: d.len(),
        });
    }
    Ok((cid, Message::decode(cid.kind, cid.id, &d[..size])?))
}

/// Encode a message as one single frame for the unit at `node` (the mirror of
/// [`decode_single`]); [`Error::Oversize`] if its payload does not fit (use ISO-TP, e.g.
/// through [`Endpoint`]).
pub fn encode_single(msg: &Message, node: u8, fd: bool, brs: bool) -> Result<CanFrame> {
    let cid = CanId::new(msg.kind(), msg.id(), node);
    let mut payload = [0u8; crate::MAX_PAYLOAD];
    let n = msg.encode_payload(&mut payload)?;
    let len = single_data_len(n, fd).ok_or(Error::Oversize {
        len: n,
        max: single_max(fd),
    })?;
    let mut data = [PAD; 64];
    data[..n].copy_from_slice(&payload[..n]);
    if fd {
        CanFrame::new_fd(cid.to_raw(), true, brs, &data[..len])
    } else {
        CanFrame::new(cid.to_raw(), true, &data[..len])
    }
}

/// Every (kind, command) of the unit's set that travels as one frame: payload ≤ 8 bytes
/// (classic) or ≤ 64 (FD). These are the messages of `iadcs.dbc` (classic).
pub fn single_frame_messages(fd: bool) -> impl Iterator<Item = (Kind, CommandId)> {
    crate::unit::Op::ALL.iter().flat_map(move |op| {
        Kind::ALL
            .into_iter()
            .filter(move |&k| {
                op.payload_size(k)
                    .is_some_and(|n| single_data_len(n, fd).is_some())
            })
            .map(move |k| (k, op.id()))
    })
}

/// Which end of the link an [`Endpoint`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The iADCS unit (the simulator): accepts requests, sends responses and telemetry.
    Unit,
    /// The on-board computer (flight software): sends requests, accepts the rest.
    Obc,
}

/// Addresses and link options of an [`Endpoint`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Config {
    /// The unit's node address.
    pub unit: u8,
    /// The on-board computer's node address.
    pub obc: u8,
    /// CAN FD: single frames up to 64 bytes, ISO-TP over FD frames.
    pub fd: bool,
    /// Set the FD bit-rate switch on frames we send.
    pub brs: bool,
    /// ISO-TP parameters (its `tx_dl` is set from `fd`).
    pub isotp: IsoTpConfig,
}

impl Config {
    /// Classic CAN with the default addresses.
    pub const CLASSIC: Config = Config {
        unit: UNIT_ADDRESS,
        obc: OBC_ADDRESS,
        fd: false,
        brs: false,
        isotp: IsoTpConfig::CLASSIC,
    };
    /// CAN FD (64-byte frames, BRS) with the default addresses.
    pub const FD: Config = Config {
        fd: true,
        brs: true,
        isotp: IsoTpConfig::FD,
        ..Config::CLASSIC
    };
}

impl Default for Config {
    fn default() -> Self {
        Config::CLASSIC
    }
}

/// Frame counters of an [`Endpoint`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Frames not addressed to this endpoint (other ids, other nodes, wrong direction).
    pub ignored: u64,
    /// Frames addressed to this endpoint that were malformed (each returned an error).
    pub bad: u64,
    /// Messages received.
    pub messages: u64,
    /// ISO-TP receptions dropped because the peer's next consecutive frame did not come
    /// within N_Cr (e.g. a peer that sent a first frame and vanished). Each made
    /// [`Endpoint::poll`] return [`Error::Timeout`].
    pub rx_timeouts: u64,
    /// ISO-TP transmissions dropped because the peer's flow control did not come within
    /// N_Bs. Each made [`Endpoint::poll`] return [`Error::Timeout`].
    pub tx_timeouts: u64,
}

/// One end of the unit's CAN link: single frames plus one ISO-TP channel each way.
/// All frames to send come out of [`Endpoint::poll`]; received frames go into
/// [`Endpoint::receive`]. Time is the caller's (µs, monotonic).
#[derive(Debug, Clone)]
pub struct Endpoint {
    role: Role,
    cfg: Config,
    tx: isotp::Sender<MAX_MESSAGE>,
    rx: isotp::Receiver<MAX_MESSAGE>,
    single: Option<CanFrame>,
    stats: Stats,
}

impl Endpoint {
    /// An endpoint of `role`.
    pub fn new(role: Role, mut cfg: Config) -> Endpoint {
        cfg.isotp.tx_dl = if cfg.fd { cfg.isotp.tx_dl.max(12) } else { 8 };
        Endpoint {
            role,
            cfg,
            tx: isotp::Sender::new(cfg.isotp),
            rx: isotp::Receiver::new(cfg.isotp),
            single: None,
            stats: Stats::default(),
        }
    }

    /// `(tx_id, rx_id)` of this endpoint's ISO-TP channel (29-bit). A Linux peer binds its
    /// ISO-TP socket with these swapped.
    pub fn isotp_ids(&self) -> (u32, u32) {
        let to_unit = isotp_id(self.cfg.unit, self.cfg.obc);
        let to_obc = isotp_id(self.cfg.obc, self.cfg.unit);
        match self.role {
            Role::Unit => (to_obc, to_unit),
            Role::Obc => (to_unit, to_obc),
        }
    }

    /// Counters.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Whether a message is still being sent.
    pub fn is_sending(&self) -> bool {
        self.single.is_some() || self.tx.is_busy()
    }

    /// The earliest time at which [`Endpoint::poll`] has something to do.
    pub fn next_deadline(&self) -> Option<u64> {
        match (self.tx.next_deadline(), self.rx.next_deadline()) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    fn accepts(&self, kind: Kind) -> bool {
        match self.role {
            Role::Unit => kind == Kind::Request,
            Role::Obc => kind != Kind::Request,
        }
    }

    /// Queue `msg`: as a single frame if it fits, else over ISO-TP. [`Error::Busy`] while
    /// the previous message is still going out.
    pub fn send(&mut self, msg: &Message, now_us: u64) -> Result<()> {
        if self.is_sending() {
            return Err(Error::Busy);
        }
        if !self.accepts_send(msg.kind()) {
            return Err(Error::BadKind(msg.kind() as u8));
        }
        let size = Message::payload_size(msg.kind(), msg.id())?;
        if single_data_len(size, self.cfg.fd).is_some() {
            self.single = Some(encode_single(
                msg,
                self.cfg.unit,
                self.cfg.fd,
                self.cfg.brs,
            )?);
            return Ok(());
        }
        let mut unit = [0u8; MAX_MESSAGE];
        let n = msg.encode_unit(&mut unit)?;
        self.tx.start(&unit[..n], now_us)
    }

    fn accepts_send(&self, kind: Kind) -> bool {
        match self.role {
            Role::Unit => kind != Kind::Request,
            Role::Obc => kind == Kind::Request,
        }
    }

    fn wrap(&self, f: &isotp::Frame) -> Result<CanFrame> {
        let (tx_id, _) = self.isotp_ids();
        if self.cfg.fd {
            CanFrame::new_fd(tx_id, true, self.cfg.brs, f.data())
        } else {
            CanFrame::new(tx_id, true, f.data())
        }
    }

    /// The next frame to send now, if any: a flow control we owe the peer, our single frame,
    /// or our next ISO-TP frame. [`Error::Timeout`] when an ISO-TP timer expired (that
    /// transfer is dropped and counted in [`Stats::rx_timeouts`] or [`Stats::tx_timeouts`]).
    pub fn poll(&mut self, now_us: u64) -> Result<Option<CanFrame>> {
        let rx = self.rx.poll(now_us);
        if rx == Err(Error::Timeout) {
            self.stats.rx_timeouts += 1;
        }
        if let Some(f) = rx? {
            return self.wrap(&f).map(Some);
        }
        if let Some(f) = self.single.take() {
            return Ok(Some(f));
        }
        let tx = self.tx.poll(now_us);
        if tx == Err(Error::Timeout) {
            self.stats.tx_timeouts += 1;
        }
        match tx? {
            Some(f) => self.wrap(&f).map(Some),
            None => Ok(None),
        }
    }

    /// A frame from the bus. `Ok(Some(msg))` for a complete message addressed to this end,
    /// `Ok(None)` for a frame that is not for us (counted as ignored) or one step of an ISO-TP
    /// transfer, `Err` for a malformed frame addressed to us (counted as bad).
    pub fn receive(&mut self, frame: &CanFrame, now_us: u64) -> Result<Option<Message>> {
        let r = self.receive_inner(frame, now_us);
        match &r {
            Ok(Some(_)) => self.stats.messages += 1,
            Ok(None) => {}
            Err(_) => self.stats.bad += 1,
        }
        r
    }

    fn receive_inner(&mut self, frame: &CanFrame, now_us: u64) -> Result<Option<Message>> {
        let (_, rx_id) = self.isotp_ids();
        if frame.extended && frame.id == rx_id {
            if frame.fd != self.cfg.fd {
                // Linux can-isotp keeps classic and FD channels apart the same way.
                self.stats.ignored += 1;
                return Ok(None);
            }
            let data = frame.data();
            if let Ok(isotp::Pci::FlowControl {
                status,
                block_size,
                st_min,
            }) = isotp::parse(data)
            {
                self.tx
                    .on_flow_control(status, block_size, st_min, now_us)?;
                return Ok(None);
            }
            return match self.rx.on_frame(data, now_us)? {
                RxEvent::InProgress => Ok(None),
                RxEvent::Complete(n) => {
                    let msg = Message::decode_unit(self.rx.message(n))?;
                    if !self.accepts(MessageSet::kind(&msg)) {
                        return Err(Error::BadKind(msg.kind() as u8));
                    }
                    Ok(Some(msg))
                }
            };
        }
        let Some(cid) =
            CanId::from_raw(frame.id).filter(|c| frame.extended && c.node == self.cfg.unit)
        else {
            self.stats.ignored += 1;
            return Ok(None);
        };
        if !self.accepts(cid.kind) {
            self.stats.ignored += 1;
            return Ok(None);
        }
        decode_single(frame).map(|(_, m)| Some(m))
    }
}
