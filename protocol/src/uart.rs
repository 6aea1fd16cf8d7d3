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

use crate::bits::array;
use crate::crc::crc16;
use crate::error::{Error, Result};
use crate::id::{CommandId, Kind};
use crate::unit::Message;
use crate::MAX_PAYLOAD;

/// Byte ranges of the unstuffed frame's fields.
pub mod field {
    use core::ops::Range;
    /// Flags.
    pub const FLAGS: usize = 0;
    /// Command group.
    pub const GROUP: usize = 1;
    /// Command.
    pub const CMD: usize = 2;
    /// Payload start.
    pub const PAYLOAD: usize = 3;

    /// The payload of a frame with an `n`-byte payload.
    pub const fn payload(n: usize) -> Range<usize> {
        PAYLOAD..PAYLOAD + n
    }
    /// The CRC-16 of a frame with an `n`-byte payload (it covers `0..crc(n).start`).
    pub const fn crc(n: usize) -> Range<usize> {
        PAYLOAD + n..PAYLOAD + n + super::CRC_LEN
    }
}

/// Header length of the unstuffed frame: flags, group, cmd.
pub const HEADER_LEN: usize = field::PAYLOAD;
/// CRC trailer length.
pub const CRC_LEN: usize = 2;
/// Bytes of the unstuffed frame around the payload: flags, group, cmd, CRC.
pub const OVERHEAD: usize = HEADER_LEN + CRC_LEN;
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

/// A zero-copy view of one unstuffed frame `flags | group | cmd | payload | crc16`; the
/// payload is whatever lies between header and CRC.
///
/// [`Frame::new_checked`] checks only the length (what the accessors need to stay in
/// bounds); the contents (CRC, flags) are checked once, by [`Repr::parse`].
#[derive(Debug, Clone)]
pub struct Frame<T: AsRef<[u8]>> {
    buffer: T,
}

impl<T: AsRef<[u8]>> Frame<T> {
    /// Wrap a buffer without checks.
    pub const fn new_unchecked(buffer: T) -> Frame<T> {
        Frame { buffer }
    }

    /// Wrap a buffer, checking its length ([`Frame::check_len`]).
    pub fn new_checked(buffer: T) -> Result<Frame<T>> {
        let f = Frame::new_unchecked(buffer);
        f.check_len()?;
        Ok(f)
    }

    /// Check that the buffer holds header and CRC and at most [`MAX_PAYLOAD`] between them.
    pub fn check_len(&self) -> Result<()> {
        let len = self.buffer.as_ref().len();
        if len < OVERHEAD {
            return Err(Error::Truncated {
                needed: OVERHEAD,
                got: len,
            });
        }
        if len > MAX_RAW {
            return Err(Error::Oversize { len, max: MAX_RAW });
        }
        Ok(())
    }

    /// Consume the view, returning the buffer.
    pub fn into_inner(self) -> T {
        self.buffer
    }

    /// Payload length (the bytes between header and CRC).
    pub fn payload_len(&self) -> usize {
        self.buffer.as_ref().len().saturating_sub(OVERHEAD)
    }
    /// Flags byte.
    pub fn flags(&self) -> u8 {
        self.buffer.as_ref()[field::FLAGS]
    }
    /// Message kind (flags bits 0-1).
    pub fn kind(&self) -> Kind {
        Kind::from_bits(self.flags())
    }
    /// Command ID.
    pub fn command_id(&self) -> CommandId {
        let b = self.buffer.as_ref();
        CommandId::new(b[field::GROUP], b[field::CMD])
    }
    /// The payload.
    pub fn payload(&self) -> &[u8] {
        &self.buffer.as_ref()[field::payload(self.payload_len())]
    }
    /// The CRC the frame carries.
    pub fn crc(&self) -> u16 {
        u16::from_be_bytes(array(&self.buffer.as_ref()[field::crc(self.payload_len())]))
    }
    /// The CRC-16 of the bytes the CRC covers.
    pub fn computed_crc(&self) -> u16 {
        crc16(&self.buffer.as_ref()[..field::crc(self.payload_len()).start])
    }
}

impl<'a> Frame<&'a [u8]> {
    /// The payload, borrowed for as long as the buffer.
    pub fn payload_ref(&self) -> &'a [u8] {
        &self.buffer[field::payload(self.payload_len())]
    }
}

impl<T: AsRef<[u8]> + AsMut<[u8]>> Frame<T> {
    /// Set the flags byte.
    pub fn set_flags(&mut self, v: u8) {
        self.buffer.as_mut()[field::FLAGS] = v;
    }
    /// Set the command ID.
    pub fn set_command_id(&mut self, id: CommandId) {
        let b = self.buffer.as_mut();
        b[field::GROUP] = id.group;
        b[field::CMD] = id.cmd;
    }
    /// The payload, to write.
    pub fn payload_mut(&mut self) -> &mut [u8] {
        let r = field::payload(self.payload_len());
        &mut self.buffer.as_mut()[r]
    }
    /// Compute the CRC over header and payload and write it.
    pub fn fill_crc(&mut self) {
        let crc = self.computed_crc();
        let r = field::crc(self.payload_len());
        self.buffer.as_mut()[r].copy_from_slice(&crc.to_be_bytes());
    }
}

/// The parsed header of an unstuffed frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Repr {
    /// Message kind.
    pub kind: Kind,
    /// Command ID.
    pub id: CommandId,
}

impl Repr {
    /// Parse a frame's header, checking length ([`Frame::check_len`], so an unchecked view is
    /// safe too), CRC and reserved flags. This is the one place a received frame's CRC is
    /// computed.
    pub fn parse<T: AsRef<[u8]>>(f: &Frame<T>) -> Result<Repr> {
        f.check_len()?;
        let (computed, received) = (f.computed_crc(), f.crc());
        if received != computed {
            return Err(Error::BadCrc {
                computed: computed.into(),
                received: received.into(),
            });
        }
        if f.flags() & FLAGS_RESERVED != 0 {
            return Err(Error::BadFlags(f.flags()));
        }
        Ok(Repr {
            kind: f.kind(),
            id: f.command_id(),
        })
    }

    /// Write this header into `f` (the mirror of [`Repr::parse`]); the caller writes the
    /// payload, then [`Frame::fill_crc`]. `f` holds the whole frame.
    pub fn emit<T: AsRef<[u8]> + AsMut<[u8]>>(&self, f: &mut Frame<T>) {
        f.set_flags(self.kind as u8);
        f.set_command_id(self.id);
    }
}

/// Encode a message as a UART frame (both delimiters included); returns the bytes written.
/// Only the unit's set travels on the UART: simulator control is UDP-only.
/// [`Error::BufferTooSmall`] carries the exact length of the frame on the wire.
pub fn encode(msg: &Message, out: &mut [u8]) -> Result<usize> {
    let mut raw = [0u8; MAX_RAW];
    let n = msg.encode_payload(&mut raw[field::payload(MAX_PAYLOAD)])?;
    let mut frame = Frame::new_unchecked(&mut raw[..field::crc(n).end]);
    Repr {
        kind: msg.kind(),
        id: msg.id(),
    }
    .emit(&mut frame);
    frame.fill_crc();
    let raw = frame.into_inner();
    // Stuff into a buffer that always fits, then copy: cobs 0.5.1's
    // `try_encode_including_sentinels` panics (index out of bounds) when the destination is
    // exactly one byte short of the frame.
    let mut wire = [0u8; MAX_WIRE];
    let len = cobs::try_encode_including_sentinels(raw, &mut wire).map_err(|_| {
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
    let frame = Frame::new_unchecked(raw);
    let Repr { kind, id } = Repr::parse(&frame)?;
    Ok(RawFrame {
        kind,
        id,
        payload: frame.payload_ref(),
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
    /// closes, with the first of these that applies (SPEC §4; each a framing error, never
    /// answered):
    /// 1. [`Error::Oversize`]: more than `N` bytes before a delimiter (the rest up to the
    ///    next 0x00 is dropped, counted once);
    /// 2. [`Error::Framing`]: not valid COBS (a code byte points past the delimiter);
    /// 3. [`Error::Truncated`]: unstuffed to fewer than 5 bytes (flags, group, cmd, CRC), or
    ///    [`Error::Oversize`]: to more than [`MAX_RAW`];
    /// 4. [`Error::BadCrc`];
    /// 5. [`Error::BadFlags`]: flag bits 2–7 set.
    ///
    /// A longer frame cut short is `Framing` or `BadCrc`, not `Truncated`.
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
