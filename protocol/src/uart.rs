//! UART framing: COBS byte stuffing with 0x00 delimiters and a CRC-16/CCITT-FALSE.
//!
//! ```text
//! on the wire:   00 | COBS( flags | group | cmd | payload … | crc16_hi crc16_lo ) | 00
//! flags:         bits 0-1 kind, bits 2-7 zero
//! crc16:         CRC-16/CCITT-FALSE of flags … payload, big-endian
//! ```
//! Every frame starts *and* ends with 0x00, so garbage or a truncated frame before it is cut
//! off by its leading delimiter: the receiver loses at most the damaged frame and is in sync
//! again at the next one. Two delimiters in a row (an empty frame) are ignored.
//! At 115200 baud, 8N1 (10 bit times per byte), one byte takes 86.8 µs; a frame of payload n
//! takes `(n + 8 + floor((n + 5) / 254)) × 86.8 µs` at most, e.g. the 74-byte sensor telemetry
//! response 82 bytes = 7.12 ms.

use crate::crc::crc16;
use crate::error::{Error, Result};
use crate::id::{CommandId, Kind};
use crate::unit::Message;
use crate::MAX_PAYLOAD;

/// Bytes of the unstuffed frame around the payload: flags, group, cmd, CRC.
pub const OVERHEAD: usize = 5;
/// Largest unstuffed frame.
pub const MAX_RAW: usize = MAX_PAYLOAD + OVERHEAD;
/// Largest frame on the wire (COBS overhead and both delimiters included).
pub const MAX_WIRE: usize = wire_len(MAX_PAYLOAD);
/// Default receive buffer size of [`Deframer`].
pub const DEFAULT_BUF: usize = MAX_WIRE;

const FLAGS_RESERVED: u8 = !0x03;

/// Bytes on the wire of a frame with an `n`-byte payload, at most (COBS adds one code byte
/// per started 254-byte block; exact unless the frame has a zero byte right at a block end).
pub const fn wire_len(n: usize) -> usize {
    let raw = n + OVERHEAD;
    raw + raw / 254 + 1 + 2
}

/// Encode a message as a UART frame (both delimiters included); returns the bytes written.
/// Only the unit's set travels on the UART: simulator control is UDP-only.
/// [`Error::BufferTooSmall`] carries the exact length of the frame on the wire.
pub fn encode(msg: &Message, out: &mut [u8]) -> Result<usize> {
    let mut raw = [0u8; MAX_RAW];
    let id = msg.id();
    raw[0] = msg.kind() as u8;
    raw[1] = id.group;
    raw[2] = id.cmd;
    let n = msg.encode_payload(&mut raw[3..3 + MAX_PAYLOAD])?;
    let crc = crc16(&raw[..3 + n]);
    raw[3 + n..5 + n].copy_from_slice(&crc.to_be_bytes());
    // Stuff into a buffer that always fits, then copy: cobs 0.5.1's
    // `try_encode_including_sentinels` panics (index out of bounds) when the destination is
    // exactly one byte short of the frame.
    let mut wire = [0u8; MAX_WIRE];
    let len =
        cobs::try_encode_including_sentinels(&raw[..n + OVERHEAD], &mut wire).map_err(|_| {
            Error::BufferTooSmall {
                needed: wire_len(n),
            }
        })?;
    let out = out
        .get_mut(..len)
        .ok_or(Error::BufferTooSmall { needed: len })?;
    out.copy_from_slice(&wire[..len]);
    Ok(len)
}

/// A received, CRC-checked frame (borrowed from the [`Deframer`]'s buffer).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawFrame<'a> {
    /// Message kind.
    pub kind: Kind,
    /// Command ID.
    pub id: CommandId,
    /// Payload bytes.
    pub payload: &'a [u8],
}

impl RawFrame<'_> {
    /// Decode the payload as a message of the unit's set.
    pub fn message(&self) -> Result<Message> {
        Message::decode(self.kind, self.id, self.payload)
    }
}

/// Parse one unstuffed frame `flags | group | cmd | payload | crc16`.
pub fn parse_raw(raw: &[u8]) -> Result<RawFrame<'_>> {
    if raw.len() < OVERHEAD {
        return Err(Error::Truncated {
            needed: OVERHEAD,
            got: raw.len(),
        });
    }
    if raw.len() > MAX_RAW {
        return Err(Error::Oversize {
            len: raw.len(),
            max: MAX_RAW,
        });
    }
    let (body, crc) = raw.split_at(raw.len() - 2);
    let received = u16::from_be_bytes([crc[0], crc[1]]);
    let computed = crc16(body);
    if received != computed {
        return Err(Error::BadCrc {
            computed: computed.into(),
            received: received.into(),
        });
    }
    if body[0] & FLAGS_RESERVED != 0 {
        return Err(Error::BadFlags(body[0]));
    }
    Ok(RawFrame {
        kind: Kind::from_bits(body[0]),
        id: CommandId::new(body[1], body[2]),
        payload: &body[3..],
    })
}

/// Streaming receiver: feed bytes as they arrive; each 0x00 closes a frame.
#[derive(Debug, Clone)]
pub struct Deframer<const N: usize = DEFAULT_BUF> {
    buf: [u8; N],
    len: usize,
    overflow: bool,
}

impl<const N: usize> Default for Deframer<N> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize> Deframer<N> {
    /// An empty receiver.
    pub const fn new() -> Self {
        Self {
            buf: [0; N],
            len: 0,
            overflow: false,
        }
    }

    /// Drop any partial frame.
    pub fn reset(&mut self) {
        self.len = 0;
        self.overflow = false;
    }

    /// Bytes of the frame in progress.
    pub fn pending(&self) -> usize {
        self.len
    }

    /// Feed one byte. Returns `None` while a frame is in progress (or for an empty frame),
    /// `Some(Ok(frame))` when a valid frame closes, and `Some(Err(_))` when a damaged one
    /// closes: [`Error::Framing`] (bad stuffing), [`Error::Truncated`], [`Error::BadCrc`],
    /// [`Error::BadFlags`], or [`Error::Oversize`] (more than `N` bytes before a delimiter;
    /// the rest up to the next 0x00 is dropped).
    pub fn push(&mut self, byte: u8) -> Option<Result<RawFrame<'_>>> {
        if byte != 0 {
            if self.overflow {
                return None;
            }
            if self.len == N {
                self.overflow = true;
                return None;
            }
            self.buf[self.len] = byte;
            self.len += 1;
            return None;
        }
        let n = self.len;
        self.len = 0;
        if self.overflow {
            self.overflow = false;
            return Some(Err(Error::Oversize { len: N + 1, max: N }));
        }
        if n == 0 {
            return None;
        }
        let raw = &mut self.buf[..n];
        Some(match cobs::decode_in_place(raw) {
            Ok(m) => parse_raw(&raw[..m]),
            Err(_) => Err(Error::Framing),
        })
    }

    /// Feed bytes until a frame closes; returns the bytes consumed and the outcome, or
    /// `(data.len(), None)` if no frame closed.
    pub fn push_slice<'s>(&'s mut self, data: &[u8]) -> (usize, Option<Result<RawFrame<'s>>>) {
        let mut i = 0;
        while i < data.len() {
            let b = data[i];
            i += 1;
            if b == 0 {
                // Borrow dance: decide on a clone of the state, then return the borrow.
                let n = self.len;
                let overflow = self.overflow;
                if n == 0 && !overflow {
                    continue;
                }
                return (i, self.push(0));
            }
            let _ = self.push(b);
        }
        (i, None)
    }
}
