//! Command IDs (two bytes: group, command — as ESA's iADCS-100 model) and message kinds.

use core::fmt;

/// A two-byte command ID: `group` (e.g. `0xAA` system/telemetry, `0x36` operation modes) and
/// `cmd` within the group. Telemetry, responses and errors carry the ID of the command they
/// answer. On the wire: `group` first.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    Default,
    bincode::Encode,
    bincode::Decode,
)]
pub struct CommandId {
    /// Command group.
    pub group: u8,
    /// Command within the group.
    pub cmd: u8,
}

impl CommandId {
    /// A command ID from its two bytes.
    pub const fn new(group: u8, cmd: u8) -> Self {
        Self { group, cmd }
    }
    /// The ID as one big-endian `u16` (`group << 8 | cmd`).
    pub const fn to_u16(self) -> u16 {
        ((self.group as u16) << 8) | self.cmd as u16
    }
    /// The ID from a `u16` (`group << 8 | cmd`).
    pub const fn from_u16(v: u16) -> Self {
        Self {
            group: (v >> 8) as u8,
            cmd: v as u8,
        }
    }
}

impl fmt::Display for CommandId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:02X} {:02X}", self.group, self.cmd)
    }
}

impl crate::layout::Wire for CommandId {
    const TY: crate::layout::Ty = crate::layout::Ty::structure(
        "CommandId",
        " A two-byte command ID (group, command).",
        CommandId::FIELDS,
    );
}

impl CommandId {
    /// Layout of the two bytes.
    pub const FIELDS: &'static [crate::layout::Field] = &[
        crate::layout::Field::new(
            "group",
            crate::layout::Ty::prim(crate::layout::Prim::U8),
            "",
            "command group",
        ),
        crate::layout::Field::new(
            "cmd",
            crate::layout::Ty::prim(crate::layout::Prim::U8),
            "",
            "command within the group",
        ),
    ];
}

/// What a message is: the two low bits of every framing's flags byte, and bits 25..24 of a
/// CAN identifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Kind {
    /// On-board computer → unit: a command with its parameters.
    Request = 0,
    /// Unit → on-board computer: success; the payload is the command's return data (empty =
    /// a plain acknowledgement).
    Response = 1,
    /// Unit → on-board computer: the command failed; the payload is an [`crate::ErrorReply`].
    Error = 2,
    /// Unit → on-board computer, unsolicited: a subscribed telemetry frame; the payload is
    /// the response payload of the (Get…) command whose ID it carries.
    Telemetry = 3,
}

impl Kind {
    /// All kinds, in wire order.
    pub const ALL: [Kind; 4] = [Kind::Request, Kind::Response, Kind::Error, Kind::Telemetry];
    /// Kind from its two-bit code.
    pub const fn from_bits(v: u8) -> Kind {
        match v & 3 {
            0 => Kind::Request,
            1 => Kind::Response,
            2 => Kind::Error,
            _ => Kind::Telemetry,
        }
    }
    /// Short upper-case tag used in CAN database names: `REQ`, `RSP`, `ERR`, `TLM`.
    pub const fn tag(self) -> &'static str {
        match self {
            Kind::Request => "REQ",
            Kind::Response => "RSP",
            Kind::Error => "ERR",
            Kind::Telemetry => "TLM",
        }
    }
}
