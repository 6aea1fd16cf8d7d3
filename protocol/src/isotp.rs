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
//! escape. The receiver accepts padded and unpadded frames alike.

use crate::error::{Error, Result};

/// Default padding byte (Linux `CAN_ISOTP_DEFAULT_PAD_CONTENT`).
pub const PAD: u8 = 0xCC;
/// Largest link-layer payload (CAN FD).
pub const MAX_DL: usize = 64;

const PCI_SF: u8 = 0x00;
const PCI_FF: u8 = 0x10;
const PCI_CF: u8 = 0x20;
const PCI_FC: u8 = 0x30;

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
            len = if content <= 8 {
                8.max(content)
            } else {
                fd_padlen(content)
            };
            len = len.min(slot.max(8));
            f.data[content..len].fill(p);
        } else if content > 8 {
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
    let first = *data.first().ok_or(Error::Truncated { needed: 1, got: 0 })?;
    match first & 0xF0 {
        PCI_SF => {
            let nibble = (first & 0x0F) as usize;
            if data.len() <= 8 {
                if nibble == 0 || nibble > data.len() - 1 {
                    return Err(Error::BadPci(first));
                }
                Ok(Pci::Single(&data[1..1 + nibble]))
            } else {
                // CAN FD: only the escape form `00 len` is valid for frames longer than 8.
                let len = *data.get(1).ok_or(Error::Truncated {
                    needed: 2,
                    got: data.len(),
                })? as usize;
                if nibble != 0 || len == 0 || len > data.len() - 2 {
                    return Err(Error::BadPci(first));
                }
                Ok(Pci::Single(&data[2..2 + len]))
            }
        }
        PCI_FF => {
            if data.len() < 8 || !is_fd_len(data.len()) {
                return Err(Error::Truncated {
                    needed: 8,
                    got: data.len(),
                });
            }
            let short = (((first & 0x0F) as u32) << 8) | data[1] as u32;
            let (total, start) = if short != 0 {
                (short, 2)
            } else {
                (u32::from_be_bytes([data[2], data[3], data[4], data[5]]), 6)
            };
            // The FF must carry less than the whole message (else it should have been an SF;
            // ISO 15765-2: FF_DL > the largest SF). Linux checks a weaker bound; it never
            // sends such an FF.
            if (total as usize) <= data.len() - start {
                return Err(Error::BadPci(first));
            }
            Ok(Pci::First {
                total,
                data: &data[start..],
            })
        }
        PCI_CF => Ok(Pci::Consecutive {
            sn: first & 0x0F,
            data: &data[1..],
        }),
        PCI_FC => {
            if data.len() < 3 {
                return Err(Error::Truncated {
                    needed: 3,
                    got: data.len(),
                });
            }
            let status = match first & 0x0F {
                0 => FlowStatus::ClearToSend,
                1 => FlowStatus::Wait,
                2 => FlowStatus::Overflow,
                _ => return Err(Error::BadPci(first)),
            };
            Ok(Pci::FlowControl {
                status,
                block_size: data[1],
                st_min: data[2],
            })
        }
        _ => Err(Error::BadPci(first)),
    }
}

/// Build a flow-control frame.
pub fn flow_control(status: FlowStatus, block_size: u8, st_min: u8, cfg: &Config) -> Frame {
    let mut f = Frame::new();
    f.data[0] = PCI_FC | status as u8;
    f.data[1] = block_size;
    f.data[2] = st_min;
    finish_frame(&mut f, 3, 8, cfg);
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
        cfg.tx_dl = if cfg.tx_dl <= 8 {
            8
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
        if self.cfg.tx_dl as usize > 8 {
            self.cfg.tx_dl as usize - 2
        } else {
            7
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
        let dl = (self.cfg.tx_dl as usize).clamp(8, MAX_DL);
        let mut f = Frame::new();
        if msg.len() <= self.sf_max() {
            let content = if msg.len() <= 7 {
                f.data[0] = PCI_SF | msg.len() as u8;
                f.data[1..1 + msg.len()].copy_from_slice(msg);
                1 + msg.len()
            } else {
                f.data[0] = PCI_SF;
                f.data[1] = msg.len() as u8;
                f.data[2..2 + msg.len()].copy_from_slice(msg);
                2 + msg.len()
            };
            finish_frame(&mut f, content, dl, &self.cfg);
            self.first = Some(f);
            return Ok(());
        }
        self.buf[..msg.len()].copy_from_slice(msg);
        self.len = msg.len();
        let start = if msg.len() > 4095 {
            f.data[0] = PCI_FF;
            f.data[1] = 0;
            f.data[2..6].copy_from_slice(&(msg.len() as u32).to_be_bytes());
            6
        } else {
            f.data[0] = PCI_FF | (msg.len() >> 8) as u8;
            f.data[1] = msg.len() as u8;
            2
        };
        let n = dl - start;
        f.data[start..dl].copy_from_slice(&msg[..n]);
        f.len = dl as u8;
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
            return Err(Error::UnexpectedFrame(PCI_FC | status as u8));
        };
        if self.first.is_some() {
            // FC before our FF went out: not possible on a real bus.
            return Err(Error::UnexpectedFrame(PCI_FC | status as u8));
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
                let dl = (self.cfg.tx_dl as usize).clamp(8, MAX_DL);
                let mut f = Frame::new();
                f.data[0] = PCI_CF | self.sn;
                let n = (self.len - self.idx).min(dl - 1);
                f.data[1..1 + n].copy_from_slice(&self.buf[self.idx..self.idx + n]);
                finish_frame(&mut f, 1 + n, dl, &self.cfg);
                self.idx += n;
                self.sn = (self.sn + 1) & 0x0F;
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
                    return Err(Error::UnexpectedFrame(data[0]));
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
                    next_sn: (next_sn + 1) & 0x0F,
                    block_count,
                    deadline: now_us.saturating_add(self.cfg.n_cr_us),
                    ll_dl,
                };
                Ok(RxEvent::InProgress)
            }
            Pci::FlowControl { .. } => Err(Error::UnexpectedFrame(data[0])),
        }
    }
}
