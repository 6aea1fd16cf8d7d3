//! Types shared by both message sets: the error reply.

wire_enum! {
    /// Why a command failed (first byte of every error reply).
    pub enum ErrorCode {
        /// The command ID is not part of the set.
        UnknownCommand = 1,
        /// The payload length differs from the command's fixed length.
        BadLength = 2,
        /// A parameter is outside its allowed range (`detail`: byte offset of the field).
        OutOfRange = 3,
        /// The command is not allowed in the current operation mode (`detail`: that mode).
        NotAllowedInMode = 4,
        /// The unit cannot take the command now (e.g. a transfer or a reset in progress).
        Busy = 5,
        /// Internal failure of the addressed device (`detail`: device bit as in the HIL mask).
        DeviceFailure = 6,
    }
}

wire_struct! {
    /// Error reply: the payload of every `Error` message. Its command ID is that of the failed
    /// command (for `UnknownCommand`, the unknown ID as received).
    pub struct ErrorReply {
        /// Why the command failed.
        code: ErrorCode = "",
        /// Code-specific detail: expected length (BadLength), field byte offset (OutOfRange), current mode (NotAllowedInMode), else 0.
        detail: u16 = "",
    }
}

impl ErrorReply {
    /// An error reply.
    pub const fn new(code: ErrorCode, detail: u16) -> Self {
        Self { code, detail }
    }

    /// The reply a unit sends for a request it could not decode: `UnknownCommand` for
    /// [`crate::Error::UnknownId`], `BadLength` (detail = expected length) for
    /// [`crate::Error::BadLength`], `OutOfRange` (detail = byte offset) for undefined enum
    /// values and non-finite floats. Every other error is a framing error (length mismatch,
    /// CRC, COBS, flags, kind, wrong set, ISO-TP): no reply, the frame is counted and dropped
    /// (SPEC §2).
    pub fn for_decode_error(e: &crate::Error) -> Option<Self> {
        match e {
            crate::Error::UnknownId(_) => Some(Self::new(ErrorCode::UnknownCommand, 0)),
            crate::Error::BadLength { expected, .. } => Some(Self::new(
                ErrorCode::BadLength,
                u16::try_from(*expected).unwrap_or(u16::MAX),
            )),
            crate::Error::OutOfRange { offset } => Some(Self::new(ErrorCode::OutOfRange, *offset)),
            _ => None,
        }
    }
}

/// A request parameter outside its checked range (SPEC §6.4, "Checked ranges"): the byte
/// offset of the offending value in the payload (of the element, in an array). The unit
/// answers it with `OutOfRange`, `detail` = `offset` ([`FieldError::reply`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct FieldError {
    /// Byte offset of the value in the payload.
    pub offset: u16,
}

impl FieldError {
    /// The value at payload byte `offset` is out of range.
    pub const fn at(offset: u16) -> Self {
        Self { offset }
    }

    /// The error reply for it: `OutOfRange`, `detail` = the offset.
    pub const fn reply(self) -> ErrorReply {
        ErrorReply::new(ErrorCode::OutOfRange, self.offset)
    }
}

impl From<FieldError> for crate::Error {
    fn from(e: FieldError) -> Self {
        crate::Error::OutOfRange { offset: e.offset }
    }
}
