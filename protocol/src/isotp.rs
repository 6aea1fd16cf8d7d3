//! ISO-TP (ISO 15765-2:2016) segmentation for messages longer than one CAN frame: single
//! frame (SF), first frame (FF), consecutive frames (CF, sequence number 1, 2, … 15, 0, 1 …)
//! and flow control (FC: continue-to-send, wait, overflow; block size, STmin).
//!
//! No allocation, no clock: the caller passes the time (`now_us`, any monotonic µs count) to
//! every call and polls [`Sender::poll`] / [`Receiver::poll`] for due frames and expired
//! timers (N_Bs: sender waiting for FC; N_Cr: receiver waiting for a CF). Frame layouts and
//! padding follow what Linux's `can-isotp` sends with `CAN_ISOTP_TX_PADDING` (pad byte 0xCC):
//! classic frames are padded to 8 bytes, CAN FD frames to the next valid FD length, the FF
//! fills the whole link-layer frame, and an FD SF longer than 7 bytes uses the `00 len`
//! escape. The receiver accepts padded and unpadded frames alike; a flow-control frame of any
//! length ≥ 3 with any padding content (Linux pads FC frames to 8 bytes, python `can-isotp`
//! without `tx_padding` sends 3). Ours are 8 bytes padded with [`PAD`] ([`flow_control`]),
//! on classic CAN and FD alike.

use crate::error::{Error, Result};

/// Default padding byte (Linux `CAN_ISOTP_DEFAULT_PAD_CONTENT`).
pub const PAD: u8 = 0xCC;
/// Largest link-layer payload (CAN FD).
pub const MAX_DL: usize = 64;

/// Link-layer payload of a classic CAN frame.
pub const CLASSIC_DL: usize = 8;

/// Byte offsets and bit fields of the protocol control information (normal addressing: the
/// PCI starts at byte 0), with the accessors that read and write the PCI byte.
///
/// ```text
/// SF   [TYPE_SF | SF_DL] data…                    (SF_DL 1–7)
/// SF   [TYPE_SF | 0] [SF_DL] data…                (CAN FD escape, frame > 8 bytes)
/// FF   [TYPE_FF | FF_DL 11..8] [FF_DL 7..0] data… (FF_DL 8–4095)
/// FF   [TYPE_FF | 0] [0] [FF_DL, u32 BE] data…    (escape, FF_DL > 4095)
/// CF   [TYPE_CF | SN] data…
/// FC   [TYPE_FC | FS] [BS] [STmin]
/// ```
pub mod field {
    use core::ops::Range;

    use crate::bits;

    /// The PCI byte.
    pub const PCI: usize = 0;
    /// Bits of the PCI byte: the frame type ([`TYPE_SF`], [`TYPE_FF`], [`TYPE_CF`],
    /// [`TYPE_FC`]).
    pub const PCI_TYPE: Range<u32> = 4..8;
    /// Bits of the PCI byte: SF_DL (classic SF), FF_DL bits 11–8 (FF), SN (CF), FS (FC).
    pub const PCI_LOW: Range<u32> = 0..4;

    /// Frame type: single frame.
    pub const TYPE_SF: u8 = 0;
    /// Frame type: first frame.
    pub const TYPE_FF: u8 = 1;
    /// Frame type: consecutive frame.
    pub const TYPE_CF: u8 = 2;
    /// Frame type: flow control.
    pub const TYPE_FC: u8 = 3;

    /// SF: start of the data (SF_DL in the PCI byte).
    pub const SF_DATA: usize = 1;
    /// Largest SF_DL the PCI byte holds (larger SFs use the escape form).
    pub const SF_DL_MAX: usize = 7;
    /// SF escape form: the SF_DL byte.
    pub const SF_ESC_DL: usize = 1;
    /// SF escape form: start of the data.
    pub const SF_ESC_DATA: usize = 2;
    /// Largest SF_DL of the escape form (one byte).
    pub const SF_ESC_DL_MAX: usize = u8::MAX as usize;

    /// FF: the byte holding FF_DL bits 7–0.
    pub const FF_DL: usize = 1;
    /// Bits of FF_DL that the PCI byte's low nibble holds.
    pub const FF_DL_IN_PCI: Range<u32> = 8..12;
    /// Bits of FF_DL that byte [`FF_DL`] holds.
    pub const FF_DL_IN_BYTE: Range<u32> = 0..8;
    /// Largest FF_DL of the 12-bit form (larger ones use the escape form).
    pub const FF_DL_MAX: u32 = 4095;
    /// FF: start of the data (12-bit FF_DL).
    pub const FF_DATA: usize = 2;
    /// FF escape form: the 32-bit FF_DL (after a zero 12-bit FF_DL).
    pub const FF_ESC_DL: Range<usize> = 2..6;
    /// FF escape form: start of the data.
    pub const FF_ESC_DATA: usize = 6;

    /// CF: start of the data.
    pub const CF_DATA: usize = 1;

    /// FC: block size.
    pub const FC_BS: usize = 1;
    /// FC: STmin (raw).
    pub const FC_ST_MIN: usize = 2;
    /// FC: length.
    pub const FC_LEN: usize = 3;

    /// The frame type of a PCI byte.
    pub const fn pci_type(pci: u8) -> u8 {
        bits::get(pci as u32, PCI_TYPE) as u8
    }
    /// The low nibble of a PCI byte.
    pub const fn pci_low(pci: u8) -> u8 {
        bits::get(pci as u32, PCI_LOW) as u8
    }
    /// A PCI byte from its frame type and low nibble (excess bits dropped).
    pub const fn pci(frame_type: u8, low: u8) -> u8 {
        (bits::put(PCI_TYPE, frame_type as u32) | bits::put(PCI_LOW, low as u32)) as u8
    }
    /// A 12-bit FF_DL from the PCI byte's low nibble and byte [`FF_DL`].
    pub const fn ff_dl(low: u8, byte: u8) -> u32 {
        bits::put(FF_DL_IN_PCI, bits::get(low as u32, PCI_LOW))
            | bits::put(FF_DL_IN_BYTE, byte as u32)
    }
    /// The PCI low nibble and byte [`FF_DL`] of a 12-bit FF_DL.
    pub const fn split_ff_dl(total: u32) -> (u8, u8) {
        (
            bits::get(total, FF_DL_IN_PCI) as u8,
            bits::get(total, FF_DL_IN_BYTE) as u8,
        )
    }
    /// The sequence number after `sn` (they count 1, 2, … 15, 0, 1 …).
    pub const fn next_sn(sn: u8) -> u8 {
        bits::get(sn as u32 + 1, PCI_LOW) as u8
    }
}

/// Flow status of a flow-control frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum FlowStatus {
    /// Continue to send.
    ClearToSend = 0,
    /// Wait for another FC.
    Wait = 1,
    /// Receiver buffer overflow: abort.
    Overflow = 2,
}

/// Link-layer and timing parameters of one ISO-TP channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Config {
    /// Link-layer data length of the frames we send: 8 (classic CAN) or an FD length 12..64.
    pub tx_dl: u8,
    /// Pad byte for frames shorter than their slot (None: send frames at their content
    /// length, FD frames still padded to a valid length with [`PAD`]).
    pub padding: Option<u8>,
    /// Block size we ask of a peer sending to us (0 = no further FC).
    pub block_size: u8,
    /// STmin we ask of a peer (raw: 0x00–0x7F ms, 0xF1–0xF9 100–900 µs).
    pub st_min: u8,
    /// N_Bs: how long the sender waits for an FC, µs.
    pub n_bs_us: u64,
    /// N_Cr: how long the receiver waits for the next CF, µs.
    pub n_cr_us: u64,
    /// WFTmax: largest number of consecutive WAIT frames the sender accepts (0 = none).
    pub wft_max: u8,
}

impl Config {
    /// Classic CAN: 8-byte frames padded with 0xCC, BS 0, STmin 0, 1 s timeouts (Linux's
    /// `ISOTP_FC_TIMEOUT`), up to 8 WAIT frames.
    pub const CLASSIC: Config = Config {
        tx_dl: 8,
        padding: Some(PAD),
        block_size: 0,
        st_min: 0,
        n_bs_us: 1_000_000,
        n_cr_us: 1_000_000,
        wft_max: 8,
    };
    /// CAN FD with 64-byte frames, otherwise as [`Config::CLASSIC`].
    pub const FD: Config = Config {
        tx_dl: 64,
        ..Config::CLASSIC
    };
}

impl Default for Config {
    fn default() -> Self {
        Config::CLASSIC
    }
}

/// The smallest valid CAN (FD) frame length that holds `n` bytes (as Linux's `padlen`).
pub const fn fd_padlen(n: usize) -> usize {
    match n {
        0..=8 => n,
        9..=12 => 12,
        13..=16 => 16,
        17..=20 => 20,
        21..=24 => 24,
        25..=32 => 32,
        33..=48 => 48,
        _ => 64,
    }
}

/// Whether `n` is a valid CAN FD data length.
pub const fn is_fd_len(n: usize) -> bool {
    n <= 64 && fd_padlen(n) == n
}

/// STmin (raw FC byte) in µs; reserved values count as 127 ms (ISO 15765-2 §9.6.5.4).
pub const fn st_min_us(raw: u8) -> u64 {
    match raw {
        0x00..=0x7F => raw as u64 * 1000,
        0xF1..=0xF9 => (raw - 0xF0) as u64 * 100,
        _ => 127_000,
    }
}

/// One link-layer frame's data bytes (the CAN id is the caller's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame {
    data: [u8; MAX_DL],
    len: u8,
}

impl Frame {
    fn new() -> Frame {
        Frame {
            data: [0; MAX_DL],
            len: 0,
        }
    }
    /// The data bytes.
    pub fn data(&self) -> &[u8] {
        &self.data[..self.len as usize]
    }
}

/// Fill `f` to `len` (content) then pad per config: `slot` is the frame's link-layer size.
fn finish_frame(f: &mut Frame, content: usize, slot: usize, cfg: &Config) {
    let mut len = content;
    if content < slot {
        if let Some(p) = cfg.padding {
            len = if content <= CLASSIC_DL {
                CLASSIC_DL
            } else {
                fd_padlen(content)
            };
            len = len.min(slot.max(CLASSIC_DL));
            f.data[content..len].fill(p);
        } else if content > CLASSIC_DL {
            len = fd_padlen(content);
            f.data[content..len].fill(PAD);
        }
    }
    f.len = len as u8;
}

/// A parsed protocol control information of a received frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pci<'a> {
    /// Single frame: the whole message.
    Single(&'a [u8]),
    /// First frame: total length and the first bytes.
    First {
        /// Message length.
        total: u32,
        /// Bytes in this frame.
        data: &'a [u8],
    },
    /// Consecutive frame.
    Consecutive {
        /// Sequence number (0–15).
        sn: u8,
        /// Bytes in this frame (may include padding on the last CF).
        data: &'a [u8],
    },
    /// Flow control.
    FlowControl {
        /// Flow status.
        status: FlowStatus,
        /// Block size.
        block_size: u8,
        /// STmin (raw).
        st_min: u8,
    },
}

/// Parse a frame's PCI (normal addressing: PCI in byte 0).
pub fn parse(data: &[u8]) -> Result<Pci<'_>> {
    use field::*;
    let pci = *data
        .get(PCI)
        .ok_or(Error::Truncated { needed: 1, got: 0 })?;
    let low = pci_low(pci);
    match pci_type(pci) {
        TYPE_SF => {
            let (n, start) = if data.len() <= CLASSIC_DL {
                (low as usize, SF_DATA)
            } else {
                // CAN FD: only the escape form is valid for frames longer than 8.
                if low != 0 {
                    return Err(Error::BadPci(pci));
                }
                (data[SF_ESC_DL] as usize, SF_ESC_DATA)
            };
            if n == 0 || n > data.len() - start {
                return Err(Error::BadPci(pci));
            }
            Ok(Pci::Single(&data[start..start + n]))
        }
        TYPE_FF => {
            if data.len() < CLASSIC_DL || !is_fd_len(data.len()) {
                return Err(Error::Truncated {
                    needed: CLASSIC_DL,
                    got: data.len(),
                });
            }
            let (total, start) = match ff_dl(low, data[FF_DL]) {
                0 => (
                    u32::from_be_bytes(crate::bits::array(&data[FF_ESC_DL])),
                    FF_ESC_DATA,
                ),
                short => (short, FF_DATA),
            };
            // The FF must carry less than the whole message (else it should have been an SF;
            // ISO 15765-2: FF_DL > the largest SF). Linux checks a weaker bound; it never
            // sends such an FF.
            if (total as usize) <= data.len() - start {
                return Err(Error::BadPci(pci));
            }
            Ok(Pci::First {
                total,
                data: &data[start..],
            })
        }
        TYPE_CF => Ok(Pci::Consecutive {
            sn: low,
            data: &data[CF_DATA..],
        }),
        TYPE_FC => {
            if data.len() < FC_LEN {
                return Err(Error::Truncated {
                    needed: FC_LEN,
                    got: data.len(),
                });
            }
            let status = match low {
                0 => FlowStatus::ClearToSend,
                1 => FlowStatus::Wait,
                2 => FlowStatus::Overflow,
                _ => return Err(Error::BadPci(pci)),
            };
            Ok(Pci::FlowControl {
                status,
                block_size: data[FC_BS],
                st_min: data[FC_ST_MIN],
            })
        }
        _ => Err(Error::BadPci(pci)),
    }
}

impl Pci<'_> {
    /// Write this PCI and its data into `out` (the mirror of [`parse`]: an SF of up to 7
    /// bytes in the classic form, a longer one in the escape form; an FF_DL above 4095 in
    /// the escape form); returns the bytes written, before any padding.
    /// [`Error::BufferTooSmall`] if `out` is shorter, [`Error::Truncated`] for an empty SF,
    /// [`Error::Oversize`] for an SF longer than the escape form holds.
    pub fn emit(&self, out: &mut [u8]) -> Result<usize> {
        use field::*;
        // the bytes before the data, at their frame offsets (at most the FF escape's six)
        let mut head = [0u8; FF_ESC_DATA];
        let (start, data): (usize, &[u8]) = match *self {
            Pci::Single([]) => {
                return Err(Error::Truncated { needed: 1, got: 0 });
            }
            Pci::Single(d) if d.len() <= SF_DL_MAX => {
                head[PCI] = pci(TYPE_SF, d.len() as u8);
                (SF_DATA, d)
            }
            Pci::Single(d) => {
                head[PCI] = pci(TYPE_SF, 0);
                head[SF_ESC_DL] = u8::try_from(d.len()).map_err(|_| Error::Oversize {
                    len: d.len(),
                    max: SF_ESC_DL_MAX,
                })?;
                (SF_ESC_DATA, d)
            }
            Pci::First { total, data } if total > FF_DL_MAX => {
                // a zero 12-bit FF_DL, then the 32-bit one
                head[PCI] = pci(TYPE_FF, 0);
                head[FF_DL] = 0;
                head[FF_ESC_DL].copy_from_slice(&total.to_be_bytes());
                (FF_ESC_DATA, data)
            }
            Pci::First { total, data } => {
                let (low, byte) = split_ff_dl(total);
                head[PCI] = pci(TYPE_FF, low);
                head[FF_DL] = byte;
                (FF_DATA, data)
            }
            Pci::Consecutive { sn, data } => {
                head[PCI] = pci(TYPE_CF, sn);
                (CF_DATA, data)
            }
            Pci::FlowControl {
                status,
                block_size,
                st_min,
            } => {
                head[PCI] = pci(TYPE_FC, status as u8);
                head[FC_BS] = block_size;
                head[FC_ST_MIN] = st_min;
                (FC_LEN, &[])
            }
        };
        let end = start + data.len();
        let out = out
            .get_mut(..end)
            .ok_or(Error::BufferTooSmall { needed: end })?;
        out[..start].copy_from_slice(&head[..start]);
        out[start..end].copy_from_slice(data);
        Ok(end)
    }
}

/// The PCI byte of a flow-control frame with `status`.
const fn fc_pci(status: FlowStatus) -> u8 {
    field::pci(field::TYPE_FC, status as u8)
}

/// Build a flow-control frame.
pub fn flow_control(status: FlowStatus, block_size: u8, st_min: u8, cfg: &Config) -> Frame {
    let mut f = Frame::new();
    let fc = Pci::FlowControl {
        status,
        block_size,
        st_min,
    };
    // (an FC is three bytes: it always fits a frame)
    let n = fc.emit(&mut f.data).unwrap_or(0);
    finish_frame(&mut f, n, CLASSIC_DL, cfg);
    f
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TxState {
    Idle,
    /// FF (or a full block) sent; waiting for an FC until `deadline`.
    WaitFc {
        deadline: u64,
        first: bool,
    },
    /// Sending CFs; the next one is due at `next_at`.
    Sending {
        next_at: u64,
    },
}

/// The sending half of an ISO-TP channel, with an `N`-byte message buffer.
#[derive(Debug, Clone)]
pub struct Sender<const N: usize> {
    cfg: Config,
    buf: [u8; N],
    len: usize,
    idx: usize,
    sn: u8,
    peer_bs: u8,
    block_count: u8,
    gap_us: u64,
    waits: u8,
    state: TxState,
    first: Option<Frame>,
}

impl<const N: usize> Sender<N> {
    /// An idle sender. A `tx_dl` that is not a CAN FD length is rounded up to one.
    pub fn new(mut cfg: Config) -> Self {
        cfg.tx_dl = if cfg.tx_dl as usize <= CLASSIC_DL {
            CLASSIC_DL as u8
        } else {
            fd_padlen(cfg.tx_dl as usize) as u8
        };
        Sender {
            cfg,
            buf: [0; N],
            len: 0,
            idx: 0,
            sn: 0,
            peer_bs: 0,
            block_count: 0,
            gap_us: 0,
            waits: 0,
            state: TxState::Idle,
            first: None,
        }
    }

    /// Whether a message is still being sent.
    pub fn is_busy(&self) -> bool {
        self.state != TxState::Idle || self.first.is_some()
    }

    /// Abort the transfer in progress.
    pub fn abort(&mut self) {
        self.state = TxState::Idle;
        self.first = None;
    }

    /// The time of the next due frame or timer, if any.
    pub fn next_deadline(&self) -> Option<u64> {
        match self.state {
            TxState::Idle => None,
            TxState::WaitFc { deadline, .. } => Some(deadline),
            TxState::Sending { next_at } => Some(next_at),
        }
    }

    fn sf_max(&self) -> usize {
        if self.cfg.tx_dl as usize > CLASSIC_DL {
            self.cfg.tx_dl as usize - field::SF_ESC_DATA
        } else {
            field::SF_DL_MAX
        }
    }

    /// Start sending `msg`. The first frame (SF or FF) is returned by the next [`Sender::poll`].
    pub fn start(&mut self, msg: &[u8], now_us: u64) -> Result<()> {
        if self.is_busy() {
            return Err(Error::Busy);
        }
        if msg.is_empty() {
            return Err(Error::Truncated { needed: 1, got: 0 });
        }
        if msg.len() > N {
            return Err(Error::Oversize {
                len: msg.len(),
                max: N,
            });
        }
        let dl = (self.cfg.tx_dl as usize).clamp(CLASSIC_DL, MAX_DL);
        let mut f = Frame::new();
        if msg.len() <= self.sf_max() {
            let content = Pci::Single(msg).emit(&mut f.data)?;
            finish_frame(&mut f, content, dl, &self.cfg);
            self.first = Some(f);
            return Ok(());
        }
        let total = u32::try_from(msg.len()).map_err(|_| Error::Oversize {
            len: msg.len(),
            max: u32::MAX as usize,
        })?;
        // the FF fills the whole frame: as many bytes as its header leaves room for
        let header = if total > field::FF_DL_MAX {
            field::FF_ESC_DATA
        } else {
            field::FF_DATA
        };
        let n = dl - header;
        let first = Pci::First {
            total,
            data: &msg[..n],
        };
        f.len = first.emit(&mut f.data)? as u8;
        self.buf[..msg.len()].copy_from_slice(msg);
        self.len = msg.len();
        self.idx = n;
        self.sn = 1;
        self.waits = 0;
        self.first = Some(f);
        self.state = TxState::WaitFc {
            deadline: now_us.saturating_add(self.cfg.n_bs_us),
            first: true,
        };
        Ok(())
    }

    /// A flow-control frame from the peer.
    pub fn on_flow_control(
        &mut self,
        status: FlowStatus,
        block_size: u8,
        st_min: u8,
        now_us: u64,
    ) -> Result<()> {
        let TxState::WaitFc { first, .. } = self.state else {
            return Err(Error::UnexpectedFrame(fc_pci(status)));
        };
        if self.first.is_some() {
            // FC before our FF went out: not possible on a real bus.
            return Err(Error::UnexpectedFrame(fc_pci(status)));
        }
        match status {
            FlowStatus::ClearToSend => {
                if first {
                    self.peer_bs = block_size;
                    self.gap_us = st_min_us(st_min);
                }
                self.waits = 0;
                self.block_count = 0;
                self.state = TxState::Sending { next_at: now_us };
                Ok(())
            }
            FlowStatus::Wait => {
                self.waits = self.waits.saturating_add(1);
                if self.waits > self.cfg.wft_max {
                    self.abort();
                    return Err(Error::WaitLimit);
                }
                self.state = TxState::WaitFc {
                    deadline: now_us.saturating_add(self.cfg.n_bs_us),
                    first,
                };
                Ok(())
            }
            FlowStatus::Overflow => {
                self.abort();
                Err(Error::PeerOverflow)
            }
        }
    }

    /// The next frame to put on the bus now, if one is due; [`Error::Timeout`] if the peer's
    /// FC did not come within N_Bs (the transfer is then aborted).
    pub fn poll(&mut self, now_us: u64) -> Result<Option<Frame>> {
        if let Some(f) = self.first.take() {
            return Ok(Some(f));
        }
        match self.state {
            TxState::Idle => Ok(None),
            TxState::WaitFc { deadline, .. } => {
                if now_us >= deadline {
                    self.abort();
                    Err(Error::Timeout)
                } else {
                    Ok(None)
                }
            }
            TxState::Sending { next_at } => {
                if now_us < next_at {
                    return Ok(None);
                }
                let dl = (self.cfg.tx_dl as usize).clamp(CLASSIC_DL, MAX_DL);
                let mut f = Frame::new();
                let n = (self.len - self.idx).min(dl - field::CF_DATA);
                let cf = Pci::Consecutive {
                    sn: self.sn,
                    data: &self.buf[self.idx..self.idx + n],
                };
                let content = cf.emit(&mut f.data)?;
                finish_frame(&mut f, content, dl, &self.cfg);
                self.idx += n;
                self.sn = field::next_sn(self.sn);
                self.block_count = self.block_count.wrapping_add(1);
                self.state = if self.idx >= self.len {
                    TxState::Idle
                } else if self.peer_bs != 0 && self.block_count >= self.peer_bs {
                    TxState::WaitFc {
                        deadline: now_us.saturating_add(self.cfg.n_bs_us),
                        first: false,
                    }
                } else {
                    TxState::Sending {
                        next_at: now_us.saturating_add(self.gap_us),
                    }
                };
                Ok(Some(f))
            }
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum RxState {
    Idle,
    Receiving {
        total: usize,
        next_sn: u8,
        block_count: u8,
        deadline: u64,
        ll_dl: usize,
    },
}

/// What a received frame did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RxEvent {
    /// A multi-frame message is in progress (an FC may be waiting in [`Receiver::poll`]).
    InProgress,
    /// A message is complete: [`Receiver::message`] holds its `usize` bytes.
    Complete(usize),
}

/// The receiving half of an ISO-TP channel, with an `N`-byte reassembly buffer.
#[derive(Debug, Clone)]
pub struct Receiver<const N: usize> {
    cfg: Config,
    buf: [u8; N],
    idx: usize,
    state: RxState,
    reply: Option<Frame>,
}

impl<const N: usize> Receiver<N> {
    /// An idle receiver.
    pub fn new(cfg: Config) -> Self {
        Receiver {
            cfg,
            buf: [0; N],
            idx: 0,
            state: RxState::Idle,
            reply: None,
        }
    }

    /// Whether a multi-frame message is being received.
    pub fn is_busy(&self) -> bool {
        self.state != RxState::Idle
    }

    /// The last complete message (valid after [`RxEvent::Complete`] until the next frame).
    pub fn message(&self, len: usize) -> &[u8] {
        &self.buf[..len.min(N)]
    }

    /// The time of the N_Cr deadline, if receiving.
    pub fn next_deadline(&self) -> Option<u64> {
        match self.state {
            RxState::Idle => None,
            RxState::Receiving { deadline, .. } => Some(deadline),
        }
    }

    /// Take the flow-control frame to send, if any; [`Error::Timeout`] if the next CF did not
    /// come within N_Cr (the message is then dropped).
    pub fn poll(&mut self, now_us: u64) -> Result<Option<Frame>> {
        if let Some(f) = self.reply.take() {
            return Ok(Some(f));
        }
        if let RxState::Receiving { deadline, .. } = self.state {
            if now_us >= deadline {
                self.state = RxState::Idle;
                return Err(Error::Timeout);
            }
        }
        Ok(None)
    }

    /// A data frame (SF, FF or CF) from the peer. Flow-control frames belong to the
    /// [`Sender`]: they are rejected here with [`Error::UnexpectedFrame`].
    pub fn on_frame(&mut self, data: &[u8], now_us: u64) -> Result<RxEvent> {
        match parse(data)? {
            Pci::Single(msg) => {
                // A new SF or FF aborts a reception in progress (ISO 15765-2 §9.8.3).
                self.state = RxState::Idle;
                if msg.len() > N {
                    return Err(Error::Oversize {
                        len: msg.len(),
                        max: N,
                    });
                }
                self.buf[..msg.len()].copy_from_slice(msg);
                Ok(RxEvent::Complete(msg.len()))
            }
            Pci::First { total, data: first } => {
                self.state = RxState::Idle;
                let total = total as usize;
                if total > N {
                    self.reply = Some(flow_control(FlowStatus::Overflow, 0, 0, &self.cfg));
                    return Err(Error::Oversize { len: total, max: N });
                }
                // (an FF may announce less than it carries: the excess is padding)
                let n = first.len().min(total);
                self.buf[..n].copy_from_slice(&first[..n]);
                self.idx = n;
                self.state = RxState::Receiving {
                    total,
                    next_sn: 1,
                    block_count: 0,
                    deadline: now_us.saturating_add(self.cfg.n_cr_us),
                    ll_dl: data.len(),
                };
                self.reply = Some(flow_control(
                    FlowStatus::ClearToSend,
                    self.cfg.block_size,
                    self.cfg.st_min,
                    &self.cfg,
                ));
                Ok(RxEvent::InProgress)
            }
            Pci::Consecutive { sn, data: chunk } => {
                let RxState::Receiving {
                    total,
                    next_sn,
                    block_count,
                    ll_dl,
                    ..
                } = self.state
                else {
                    return Err(Error::UnexpectedFrame(data[field::PCI]));
                };
                if data.len() > ll_dl {
                    self.state = RxState::Idle;
                    return Err(Error::BadCanFrame(
                        "consecutive frame longer than the first frame",
                    ));
                }
                let remaining = total - self.idx;
                if data.len() < ll_dl && remaining > ll_dl - 1 {
                    self.state = RxState::Idle;
                    return Err(Error::Truncated {
                        needed: ll_dl,
                        got: data.len(),
                    });
                }
                if sn != next_sn {
                    self.state = RxState::Idle;
                    return Err(Error::OutOfOrder {
                        expected: next_sn,
                        got: sn,
                    });
                }
                let n = chunk.len().min(remaining);
                self.buf[self.idx..self.idx + n].copy_from_slice(&chunk[..n]);
                self.idx += n;
                if self.idx >= total {
                    self.state = RxState::Idle;
                    return Ok(RxEvent::Complete(total));
                }
                let mut block_count = block_count.wrapping_add(1);
                if self.cfg.block_size != 0 && block_count >= self.cfg.block_size {
                    block_count = 0;
                    self.reply = Some(flow_control(
                        FlowStatus::ClearToSend,
                        self.cfg.block_size,
                        self.cfg.st_min,
                        &self.cfg,
                    ));
                }
                self.state = RxState::Receiving {
                    total,
                    next_sn: field::next_sn(next_sn),
                    block_count,
                    deadline: now_us.saturating_add(self.cfg.n_cr_us),
                    ll_dl,
                };
                Ok(RxEvent::InProgress)
            }
            Pci::FlowControl { .. } => Err(Error::UnexpectedFrame(data[field::PCI])),
        }
    }
}
