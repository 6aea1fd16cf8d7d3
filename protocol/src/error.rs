//! The one error type of the crate: every malformed input maps to a typed variant.

use crate::id::CommandId;

/// Result alias for this crate.
pub type Result<T> = core::result::Result<T, Error>;

/// Everything that can be wrong with bytes from the wire, or with a request to emit them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Fewer bytes than the frame header or the declared length needs.
    #[error("truncated: need {needed} bytes, have {got}")]
    Truncated {
        /// Bytes needed.
        needed: usize,
        /// Bytes present.
        got: usize,
    },
    /// The frame's CRC does not match its contents.
    #[error("bad CRC: computed {computed:#x}, received {received:#x}")]
    BadCrc {
        /// CRC computed over the received bytes.
        computed: u32,
        /// CRC carried in the frame.
        received: u32,
    },
    /// The command ID is not part of this message set (or not valid for this message kind).
    #[error("unknown command id {0}")]
    UnknownId(CommandId),
    /// The payload length differs from the fixed length of this message (a well-framed
    /// message; a unit answers such a request with `ErrorCode::BadLength`, SPEC §2).
    #[error("bad payload length for {id}: expected {expected}, got {got}")]
    BadLength {
        /// The message's command ID.
        id: CommandId,
        /// Its fixed payload length.
        expected: usize,
        /// The length received.
        got: usize,
    },
    /// A field holds a value outside its domain (undefined enum value, non-finite float);
    /// answered with `ErrorCode::OutOfRange`, `detail` = `offset`.
    #[error("field value out of range at payload byte {offset}")]
    OutOfRange {
        /// Byte offset in the payload of the offending value (the element, in an array).
        offset: u16,
    },
    /// A framing error: the frame's length disagrees with the length its header declares
    /// (a UDP datagram longer than `20 + n`). Dropped and counted, never answered (SPEC §3).
    #[error("frame length mismatch: header says {expected} bytes, frame has {got}")]
    LengthMismatch {
        /// Frame length the header declares.
        expected: usize,
        /// Frame length received.
        got: usize,
    },
    /// A message kind above 3 (the kind byte of a transport-independent message, SPEC §2), or
    /// a kind this end does not take (a unit takes only requests, an OBC no requests).
    /// Dropped and counted, never answered.
    #[error("bad message kind {0}")]
    BadKind(u8),
    /// A frame of the other message set: a unit message (no `SIM` flag) on the
    /// simulator-control port, or a simulator-control message on the unit's port. Dropped
    /// and counted, never answered (SPEC §3).
    #[error("message of the other set (SIM flag {sim})")]
    WrongSet {
        /// The frame's `SIM` flag.
        sim: bool,
    },
    /// A frame or message is longer than this implementation accepts.
    #[error("oversize: {len} bytes > {max}")]
    Oversize {
        /// Length seen or declared.
        len: usize,
        /// Largest accepted.
        max: usize,
    },
    /// Unsupported frame version.
    #[error("unsupported frame version {0}")]
    BadVersion(u8),
    /// Reserved flag bits set (UDP bits 3–7, UART bits 2–7).
    #[error("bad flags {0:#04x}")]
    BadFlags(u8),
    /// UART: the bytes between two delimiters are not valid COBS (a code byte announces more
    /// bytes than remain before the delimiter). A frame cut short usually ends up here or as
    /// [`Error::BadCrc`]; [`Error::Truncated`] is only a frame that unstuffs to fewer than 5
    /// bytes (SPEC §4).
    #[error("framing (COBS) error")]
    Framing,
    /// An ISO-TP consecutive frame arrived with the wrong sequence number.
    #[error("ISO-TP out of order: expected SN {expected}, got {got}")]
    OutOfOrder {
        /// Sequence number expected.
        expected: u8,
        /// Sequence number received.
        got: u8,
    },
    /// An ISO-TP frame that the current state does not expect (e.g. a CF while idle).
    #[error("unexpected ISO-TP frame (PCI {0:#04x})")]
    UnexpectedFrame(u8),
    /// An ISO-TP frame whose protocol control information is invalid.
    #[error("invalid ISO-TP PCI {0:#04x}")]
    BadPci(u8),
    /// An ISO-TP timer (N_Bs waiting for flow control, N_Cr waiting for a CF) expired.
    #[error("ISO-TP timeout")]
    Timeout,
    /// The ISO-TP peer answered with flow status OVERFLOW.
    #[error("ISO-TP peer reported overflow")]
    PeerOverflow,
    /// The ISO-TP peer sent more WAIT flow-control frames than allowed (WFTmax).
    #[error("ISO-TP wait-frame limit exceeded")]
    WaitLimit,
    /// An ISO-TP transmission is already in progress.
    #[error("ISO-TP sender busy")]
    Busy,
    /// The output buffer cannot hold the encoded frame.
    #[error("output buffer too small: need {needed}")]
    BufferTooSmall {
        /// Least length of the output buffer that works: the whole frame (UDP, UART) or unit
        /// (`encode_unit`), not just the part that did not fit.
        needed: usize,
    },
    /// A CAN frame that is not valid as such (length, id range, FD length code).
    #[error("invalid CAN frame: {0}")]
    BadCanFrame(&'static str),
    /// The payload encoder failed on a value: bincode's reason, or an encoding whose length
    /// differs from the payload's layout (a bug of the type's declaration, never of the
    /// caller's buffer, which is [`Error::BufferTooSmall`]).
    #[error("payload encoding failed: {0}")]
    Encode(&'static str),
}
