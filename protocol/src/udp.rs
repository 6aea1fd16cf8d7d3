//! UDP framing: one frame per datagram.
//!
//! ```text
//! offset size field
//!  0     1    version (= 1)
//!  1     1    flags: bits 0-1 kind (0 request, 1 response, 2 error, 3 telemetry),
//!                    bit 2 SIM (simulator-control set), bits 3-7 zero
//!  2     2    sequence number (u16, wraps; the sender's counter, echoed in responses)
//!  4     8    simulation time, ns since the scenario epoch (u64)
//! 12     1    command group
//! 13     1    command
//! 14     2    payload length n (u16, ≤ 256)
//! 16     n    payload
//! 16+n   4    CRC-32C of bytes 0 .. 16+n
//! ```
//! All fields big-endian. [`Packet`] is a zero-copy view, [`Repr`] its parsed header.

use crate::crc::crc32c;
use crate::error::{Error, Result};
use crate::id::{CommandId, Kind};
use crate::{MessageSet, MAX_PAYLOAD};

/// Frame format version.
pub const VERSION: u8 = 1;
/// Header length.
pub const HEADER_LEN: usize = 16;
/// CRC trailer length.
pub const CRC_LEN: usize = 4;
/// Largest frame.
pub const MAX_FRAME: usize = HEADER_LEN + MAX_PAYLOAD + CRC_LEN;
/// Flag: simulator-control message set.
pub const FLAG_SIM: u8 = 1 << 2;
const FLAGS_RESERVED: u8 = !0x07;

/// Byte ranges of the header fields.
pub mod field {
    use core::ops::Range;
    /// Version.
    pub const VERSION: usize = 0;
    /// Flags.
    pub const FLAGS: usize = 1;
    /// Sequence number.
    pub const SEQ: Range<usize> = 2..4;
    /// Simulation time.
    pub const TIME: Range<usize> = 4..12;
    /// Command group.
    pub const GROUP: usize = 12;
    /// Command.
    pub const CMD: usize = 13;
    /// Payload length.
    pub const LEN: Range<usize> = 14..16;
    /// Payload start.
    pub const PAYLOAD: usize = 16;
}

/// A zero-copy view of a UDP frame.
#[derive(Debug, Clone)]
pub struct Packet<T: AsRef<[u8]>> {
    buffer: T,
}

impl<T: AsRef<[u8]>> Packet<T> {
    /// Wrap a buffer without checks.
    pub const fn new_unchecked(buffer: T) -> Packet<T> {
        Packet { buffer }
    }

    /// Wrap a buffer, checking version, flags, length and CRC.
    pub fn new_checked(buffer: T) -> Result<Packet<T>> {
        let p = Packet::new_unchecked(buffer);
        p.check()?;
        Ok(p)
    }

    /// Check the frame: length, version, reserved flags, declared payload length, CRC.
    pub fn check(&self) -> Result<()> {
        let b = self.buffer.as_ref();
        if b.len() > MAX_FRAME {
            return Err(Error::Oversize {
                len: b.len(),
                max: MAX_FRAME,
            });
        }
        if b.len() < HEADER_LEN + CRC_LEN {
            return Err(Error::Truncated {
                needed: HEADER_LEN + CRC_LEN,
                got: b.len(),
            });
        }
        let n = self.payload_len();
        if n > MAX_PAYLOAD {
            return Err(Error::Oversize {
                len: n,
                max: MAX_PAYLOAD,
            });
        }
        let total = HEADER_LEN + n + CRC_LEN;
        if b.len() < total {
            return Err(Error::Truncated {
                needed: total,
                got: b.len(),
            });
        }
        if b.len() > total {
            return Err(Error::BadLength {
                id: self.command_id(),
                expected: total,
                got: b.len(),
            });
        }
        let received = u32::from_be_bytes([b[total - 4], b[total - 3], b[total - 2], b[total - 1]]);
        let computed = crc32c(&b[..total - CRC_LEN]);
        if received != computed {
            return Err(Error::BadCrc { computed, received });
        }
        if self.version() != VERSION {
            return Err(Error::BadVersion(self.version()));
        }
        if self.flags() & FLAGS_RESERVED != 0 {
            return Err(Error::BadFlags(self.flags()));
        }
        Ok(())
    }

    fn be16(&self, r: core::ops::Range<usize>) -> u16 {
        let b = self.buffer.as_ref();
        u16::from_be_bytes([b[r.start], b[r.start + 1]])
    }

    /// Version byte.
    pub fn version(&self) -> u8 {
        self.buffer.as_ref()[field::VERSION]
    }
    /// Flags byte.
    pub fn flags(&self) -> u8 {
        self.buffer.as_ref()[field::FLAGS]
    }
    /// Message kind (flags bits 0-1).
    pub fn kind(&self) -> Kind {
        Kind::from_bits(self.flags())
    }
    /// Whether the SIM flag is set.
    pub fn is_sim(&self) -> bool {
        self.flags() & FLAG_SIM != 0
    }
    /// Sequence number.
    pub fn seq(&self) -> u16 {
        self.be16(field::SEQ)
    }
    /// Simulation time, ns.
    pub fn sim_time_ns(&self) -> u64 {
        let b = &self.buffer.as_ref()[field::TIME];
        u64::from_be_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]])
    }
    /// Command ID.
    pub fn command_id(&self) -> CommandId {
        let b = self.buffer.as_ref();
        CommandId::new(b[field::GROUP], b[field::CMD])
    }
    /// Declared payload length.
    pub fn payload_len(&self) -> usize {
        self.be16(field::LEN) as usize
    }
    /// The payload (only valid after [`Packet::check`]).
    pub fn payload(&self) -> &[u8] {
        &self.buffer.as_ref()[field::PAYLOAD..field::PAYLOAD + self.payload_len()]
    }
}

/// The parsed header of a UDP frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Repr {
    /// Message kind.
    pub kind: Kind,
    /// Simulator-control set.
    pub sim: bool,
    /// Sequence number.
    pub seq: u16,
    /// Simulation time, ns.
    pub sim_time_ns: u64,
    /// Command ID.
    pub id: CommandId,
}

impl Repr {
    /// Parse a checked packet's header.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Result<Repr> {
        p.check()?;
        Ok(Repr {
            kind: p.kind(),
            sim: p.is_sim(),
            seq: p.seq(),
            sim_time_ns: p.sim_time_ns(),
            id: p.command_id(),
        })
    }

    /// Emit a frame with this header around `payload` into `out`; returns the frame length.
    pub fn emit(&self, payload: &[u8], out: &mut [u8]) -> Result<usize> {
        if payload.len() > MAX_PAYLOAD {
            return Err(Error::Oversize {
                len: payload.len(),
                max: MAX_PAYLOAD,
            });
        }
        let total = HEADER_LEN + payload.len() + CRC_LEN;
        let out = out
            .get_mut(..total)
            .ok_or(Error::BufferTooSmall { needed: total })?;
        self.emit_header(payload.len(), out);
        out[field::PAYLOAD..field::PAYLOAD + payload.len()].copy_from_slice(payload);
        finish(out);
        Ok(total)
    }

    fn emit_header(&self, n: usize, out: &mut [u8]) {
        out[field::VERSION] = VERSION;
        out[field::FLAGS] = self.kind as u8 | if self.sim { FLAG_SIM } else { 0 };
        out[field::SEQ].copy_from_slice(&self.seq.to_be_bytes());
        out[field::TIME].copy_from_slice(&self.sim_time_ns.to_be_bytes());
        out[field::GROUP] = self.id.group;
        out[field::CMD] = self.id.cmd;
        out[field::LEN].copy_from_slice(&(n as u16).to_be_bytes());
    }
}

/// Write the CRC over `frame[..len-4]` into its last four bytes.
fn finish(frame: &mut [u8]) {
    let n = frame.len() - CRC_LEN;
    let crc = crc32c(&frame[..n]);
    frame[n..].copy_from_slice(&crc.to_be_bytes());
}

/// Encode a message of set `M` as one UDP frame; returns the frame length.
/// [`Error::BufferTooSmall`] carries the length of the whole frame.
pub fn encode<M: MessageSet>(msg: &M, seq: u16, sim_time_ns: u64, out: &mut [u8]) -> Result<usize> {
    // The payload goes between the header and the CRC; with no room for both, it is encoded
    // into an empty slice just to learn its size (or its own error).
    let start = out.len().min(HEADER_LEN);
    let end = out
        .len()
        .saturating_sub(CRC_LEN)
        .clamp(start, HEADER_LEN + MAX_PAYLOAD);
    let n = msg
        .encode_payload(&mut out[start..end])
        .map_err(|e| match e {
            Error::BufferTooSmall { needed } => Error::BufferTooSmall {
                needed: HEADER_LEN + needed + CRC_LEN,
            },
            e => e,
        })?;
    let total = HEADER_LEN + n + CRC_LEN;
    let out = out
        .get_mut(..total)
        .ok_or(Error::BufferTooSmall { needed: total })?;
    let repr = Repr {
        kind: msg.kind(),
        sim: M::SIM,
        seq,
        sim_time_ns,
        id: msg.id(),
    };
    repr.emit_header(n, out);
    finish(out);
    Ok(total)
}

/// Decode one datagram as a message of set `M`. A frame of the other set (SIM flag
/// mismatch) is rejected with [`Error::BadFlags`]: the unit's port never accepts
/// simulator-control messages and vice versa.
pub fn decode<M: MessageSet>(datagram: &[u8]) -> Result<(Repr, M)> {
    let p = Packet::new_checked(datagram)?;
    let repr = Repr::parse(&p)?;
    if repr.sim != M::SIM {
        return Err(Error::BadFlags(p.flags()));
    }
    let msg = M::decode(repr.kind, repr.id, p.payload())?;
    Ok((repr, msg))
}
