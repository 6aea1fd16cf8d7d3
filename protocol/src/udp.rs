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
//!
//! A receiver checks, in this order, and stops at the first failure (SPEC §3):
//!
//! | Step | Check | Error |
//! |---|---|---|
//! | 1 | datagram ≤ [`MAX_FRAME`] (276) bytes | [`Error::Oversize`] |
//! | 2 | datagram ≥ 20 bytes | [`Error::Truncated`] |
//! | 3 | declared length n ≤ 256 | [`Error::Oversize`] |
//! | 4 | datagram ≥ 20 + n | [`Error::Truncated`] |
//! | 5 | datagram ≤ 20 + n | [`Error::LengthMismatch`] |
//! | 6 | CRC | [`Error::BadCrc`] |
//! | 7 | version = 1 | [`Error::BadVersion`] |
//! | 8 | flag bits 3–7 zero | [`Error::BadFlags`] |
//! | 9 | `SIM` flag = the port's set ([`decode`]) | [`Error::WrongSet`] |
//!
//! Steps 1–5 are [`Packet::check_len`], 1–8 [`Repr::parse`]. Each is a framing error:
//! counted and dropped, never answered. Only the message checks after them (unknown command,
//! payload length, out-of-range value) are answered with an Error reply.

use crate::bits::array;
use crate::crc::crc32c;
use crate::error::{Error, Result};
use crate::id::{CommandId, Kind};
use crate::{MessageSet, MAX_PAYLOAD};

/// Frame format version.
pub const VERSION: u8 = 1;
/// Default UDP port of the unit's set (the emulated iADCS-100), bound to 127.0.0.1 unless
/// configured otherwise.
pub const DEFAULT_UNIT_PORT: u16 = 47000;
/// Default UDP port of the simulator-control set (§7, `SIM` flag), bound to 127.0.0.1 unless
/// configured otherwise.
pub const DEFAULT_CONTROL_PORT: u16 = 47001;
/// Header length.
pub const HEADER_LEN: usize = field::PAYLOAD;
/// CRC trailer length.
pub const CRC_LEN: usize = 4;
/// Largest frame.
pub const MAX_FRAME: usize = HEADER_LEN + MAX_PAYLOAD + CRC_LEN;
/// Flag: simulator-control message set.
pub const FLAG_SIM: u8 = 1 << 2;
const FLAGS_RESERVED: u8 = !0x07;

/// Byte ranges of the frame's fields.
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

    /// The payload of a frame with an `n`-byte payload.
    pub const fn payload(n: usize) -> Range<usize> {
        PAYLOAD..PAYLOAD + n
    }
    /// The CRC-32C of a frame with an `n`-byte payload (it covers `0..crc(n).start`).
    pub const fn crc(n: usize) -> Range<usize> {
        PAYLOAD + n..PAYLOAD + n + super::CRC_LEN
    }
}

/// A zero-copy view of a UDP frame.
///
/// [`Packet::new_checked`] checks only what the accessors need to stay in bounds (the
/// lengths); the contents (CRC, version, flags) are checked once, by [`Repr::parse`].
#[derive(Debug, Clone)]
pub struct Packet<T: AsRef<[u8]>> {
    buffer: T,
}

impl<T: AsRef<[u8]>> Packet<T> {
    /// Wrap a buffer without checks.
    pub const fn new_unchecked(buffer: T) -> Packet<T> {
        Packet { buffer }
    }

    /// Wrap a buffer, checking its length against the declared payload length
    /// ([`Packet::check_len`]).
    pub fn new_checked(buffer: T) -> Result<Packet<T>> {
        let p = Packet::new_unchecked(buffer);
        p.check_len()?;
        Ok(p)
    }

    /// Check that the buffer is exactly one frame (steps 1–5 of the module's table): at most
    /// [`MAX_FRAME`] bytes, at least a header and CRC, a declared payload length ≤
    /// [`MAX_PAYLOAD`], and as long as that length says. After this every accessor is in
    /// bounds. Cheap (no CRC).
    pub fn check_len(&self) -> Result<()> {
        let len = self.buffer.as_ref().len();
        if len > MAX_FRAME {
            return Err(Error::Oversize {
                len,
                max: MAX_FRAME,
            });
        }
        if len < field::crc(0).end {
            return Err(Error::Truncated {
                needed: field::crc(0).end,
                got: len,
            });
        }
        let n = self.payload_len();
        if n > MAX_PAYLOAD {
            return Err(Error::Oversize {
                len: n,
                max: MAX_PAYLOAD,
            });
        }
        let total = field::crc(n).end;
        if len < total {
            return Err(Error::Truncated {
                needed: total,
                got: len,
            });
        }
        if len > total {
            return Err(Error::LengthMismatch {
                expected: total,
                got: len,
            });
        }
        Ok(())
    }

    /// Consume the view, returning the buffer.
    pub fn into_inner(self) -> T {
        self.buffer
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
        u16::from_be_bytes(array(&self.buffer.as_ref()[field::SEQ]))
    }
    /// Simulation time, ns.
    pub fn sim_time_ns(&self) -> u64 {
        u64::from_be_bytes(array(&self.buffer.as_ref()[field::TIME]))
    }
    /// Command ID.
    pub fn command_id(&self) -> CommandId {
        let b = self.buffer.as_ref();
        CommandId::new(b[field::GROUP], b[field::CMD])
    }
    /// Declared payload length.
    pub fn payload_len(&self) -> usize {
        u16::from_be_bytes(array(&self.buffer.as_ref()[field::LEN])) as usize
    }
    /// The payload (in bounds after [`Packet::check_len`]).
    pub fn payload(&self) -> &[u8] {
        &self.buffer.as_ref()[field::payload(self.payload_len())]
    }
    /// The CRC the frame carries (in bounds after [`Packet::check_len`]).
    pub fn crc(&self) -> u32 {
        u32::from_be_bytes(array(&self.buffer.as_ref()[field::crc(self.payload_len())]))
    }
    /// The CRC-32C of the bytes the CRC covers (in bounds after [`Packet::check_len`]).
    pub fn computed_crc(&self) -> u32 {
        crc32c(&self.buffer.as_ref()[..field::crc(self.payload_len()).start])
    }
}

impl<T: AsRef<[u8]> + AsMut<[u8]>> Packet<T> {
    /// Set the version byte.
    pub fn set_version(&mut self, v: u8) {
        self.buffer.as_mut()[field::VERSION] = v;
    }
    /// Set the flags byte.
    pub fn set_flags(&mut self, v: u8) {
        self.buffer.as_mut()[field::FLAGS] = v;
    }
    /// Set the sequence number.
    pub fn set_seq(&mut self, v: u16) {
        self.buffer.as_mut()[field::SEQ].copy_from_slice(&v.to_be_bytes());
    }
    /// Set the simulation time, ns.
    pub fn set_sim_time_ns(&mut self, v: u64) {
        self.buffer.as_mut()[field::TIME].copy_from_slice(&v.to_be_bytes());
    }
    /// Set the command ID.
    pub fn set_command_id(&mut self, id: CommandId) {
        let b = self.buffer.as_mut();
        b[field::GROUP] = id.group;
        b[field::CMD] = id.cmd;
    }
    /// Set the declared payload length.
    pub fn set_payload_len(&mut self, n: u16) {
        self.buffer.as_mut()[field::LEN].copy_from_slice(&n.to_be_bytes());
    }
    /// The payload, to write (its length is the declared one).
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
    /// Parse a frame's header, checking its contents: lengths ([`Packet::check_len`], so an
    /// unchecked view is safe too), then CRC, version and reserved flags (steps 1–8 of the
    /// module's table, in that order). This is the one place a received frame's CRC is
    /// computed.
    pub fn parse<T: AsRef<[u8]>>(p: &Packet<T>) -> Result<Repr> {
        p.check_len()?;
        let (computed, received) = (p.computed_crc(), p.crc());
        if received != computed {
            return Err(Error::BadCrc { computed, received });
        }
        if p.version() != VERSION {
            return Err(Error::BadVersion(p.version()));
        }
        if p.flags() & FLAGS_RESERVED != 0 {
            return Err(Error::BadFlags(p.flags()));
        }
        Ok(Repr {
            kind: p.kind(),
            sim: p.is_sim(),
            seq: p.seq(),
            sim_time_ns: p.sim_time_ns(),
            id: p.command_id(),
        })
    }

    /// The frame length of this header around an `n`-byte payload.
    pub const fn frame_len(n: usize) -> usize {
        field::crc(n).end
    }

    /// Write this header into `p` for a payload of `n ≤ MAX_PAYLOAD` bytes: the mirror of
    /// [`Repr::parse`], the same fields in the same order. `p` holds the whole frame; the
    /// caller writes the payload, then [`Packet::fill_crc`].
    fn emit_header<T: AsRef<[u8]> + AsMut<[u8]>>(&self, p: &mut Packet<T>, n: usize) {
        debug_assert!(n <= MAX_PAYLOAD);
        p.set_version(VERSION);
        p.set_flags(self.kind as u8 | if self.sim { FLAG_SIM } else { 0 });
        p.set_seq(self.seq);
        p.set_sim_time_ns(self.sim_time_ns);
        p.set_command_id(self.id);
        p.set_payload_len(n as u16);
    }

    /// Emit a frame with this header around `payload` into `out`; returns the frame length.
    pub fn emit(&self, payload: &[u8], out: &mut [u8]) -> Result<usize> {
        if payload.len() > MAX_PAYLOAD {
            return Err(Error::Oversize {
                len: payload.len(),
                max: MAX_PAYLOAD,
            });
        }
        let total = Repr::frame_len(payload.len());
        let out = out
            .get_mut(..total)
            .ok_or(Error::BufferTooSmall { needed: total })?;
        let mut p = Packet::new_unchecked(out);
        self.emit_header(&mut p, payload.len());
        p.payload_mut().copy_from_slice(payload);
        p.fill_crc();
        Ok(total)
    }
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
                needed: Repr::frame_len(needed),
            },
            e => e,
        })?;
    let total = Repr::frame_len(n);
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
    let mut p = Packet::new_unchecked(out);
    repr.emit_header(&mut p, n);
    p.fill_crc();
    Ok(total)
}

/// Decode one datagram as a message of set `M`: the framing checks of [`Repr::parse`] (steps
/// 1–8 of SPEC §3), then the set (step 9: a frame of the other set, SIM flag mismatch, is
/// [`Error::WrongSet`]: the unit's port never accepts simulator-control messages and vice
/// versa), then the message ([`MessageSet::decode`]: `UnknownId`, `BadLength`, `OutOfRange`,
/// the only errors a receiver answers).
pub fn decode<M: MessageSet>(datagram: &[u8]) -> Result<(Repr, M)> {
    // (`Repr::parse` checks the lengths before it reads anything, then the CRC, once)
    let p = Packet::new_unchecked(datagram);
    let repr = Repr::parse(&p)?;
    if repr.sim != M::SIM {
        return Err(Error::WrongSet { sim: repr.sim });
    }
    let msg = M::decode(repr.kind, repr.id, p.payload())?;
    Ok((repr, msg))
}
