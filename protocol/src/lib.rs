//! `iadcs-protocol`: the Hyperion iADCS-100 command and telemetry set as the on-board computer
//! sees it, with its UART, CAN (ISO-TP) and UDP framings. `#![no_std]`, no allocator.
//!
//! The byte layout of every frame is documented in `protocol/SPEC.md`; a test checks that the
//! worked examples there are what this crate emits.
//!
//! Layers, bottom up (each usable on its own, smoltcp `wire` style):
//! - [`codec`]: bincode 2 configuration (fixed-int, **big-endian**, length-limited) and the
//!   exact-length payload decoder every message goes through.
//! - [`layout`]: a const description of every payload (field names, wire types, units) that
//!   SPEC.md, `iadcs.dbc` and `c/iadcs.h` are checked against.
//! - [`unit`](mod@unit): the iADCS-100 command/telemetry set ([`unit::Command`], [`unit::Response`],
//!   [`unit::Message`]); [`sim`]: the simulator-control set (UDP only, its own port).
//! - framings: [`udp`] (one frame per datagram, CRC-32C), [`uart`] (COBS, CRC-16/CCITT-FALSE),
//!   [`can`] (29-bit ids, single frames, CAN FD) and [`isotp`] (ISO 15765-2 segmentation).
//!   Each has a `field` module of byte ranges (bit ranges for the CAN id and the ISO-TP PCI)
//!   and a `parse`/`emit` pair that read and write the same fields in the same order;
//!   [`udp::Packet`] and [`uart::Frame`] are views checked for length, and their
//!   `Repr::parse` checks the contents, the CRC once.
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[macro_use]
mod macros;

mod bits;
pub mod can;
pub mod codec;
pub mod crc;
pub mod error;
pub mod id;
pub mod isotp;
pub mod layout;
pub mod sim;
pub mod types;
pub mod uart;
pub mod udp;
pub mod unit;

pub use error::{Error, Result};
pub use id::{CommandId, Kind};
pub use types::{ErrorCode, ErrorReply, FieldError};

/// Largest payload of any message (bytes); the bincode decoder's limit for untrusted input.
pub const MAX_PAYLOAD: usize = 256;

/// Bytes a message needs around its payload in a transport-independent unit:
/// kind/flags (1) + command ID (2). ISO-TP carries exactly this as its SDU.
pub const MESSAGE_HEADER: usize = 3;

/// Largest message (header + payload) any framing carries.
pub const MAX_MESSAGE: usize = MESSAGE_HEADER + MAX_PAYLOAD;

/// A message set whose messages the framings carry: [`unit::Message`] or [`sim::Message`].
pub trait MessageSet: Sized {
    /// Whether this is the simulator-control set (UDP `SIM` flag).
    const SIM: bool;
    /// The message's kind.
    fn kind(&self) -> Kind;
    /// The message's command ID.
    fn id(&self) -> CommandId;
    /// Encode the payload into `out`; returns its length.
    fn encode_payload(&self, out: &mut [u8]) -> Result<usize>;
    /// Decode a message from its kind, ID and payload.
    fn decode(kind: Kind, id: CommandId, payload: &[u8]) -> Result<Self>;
    /// Fixed payload size of messages of `kind` and `id`.
    fn payload_size(kind: Kind, id: CommandId) -> Result<usize>;
}

macro_rules! impl_message_set {
    ($m:ty, $sim:expr) => {
        impl MessageSet for $m {
            const SIM: bool = $sim;
            fn kind(&self) -> Kind {
                <$m>::kind(self)
            }
            fn id(&self) -> CommandId {
                <$m>::id(self)
            }
            fn encode_payload(&self, out: &mut [u8]) -> Result<usize> {
                <$m>::encode_payload(self, out)
            }
            fn decode(kind: Kind, id: CommandId, payload: &[u8]) -> Result<Self> {
                <$m>::decode(kind, id, payload)
            }
            fn payload_size(kind: Kind, id: CommandId) -> Result<usize> {
                <$m>::payload_size(kind, id)
            }
        }
    };
}
impl_message_set!(unit::Message, false);
impl_message_set!(sim::Message, true);
