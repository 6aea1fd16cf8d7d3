//! Declaration macros: each payload struct, enum and message set is written once and yields
//! both the Rust type and its [`crate::layout`] description.

/// A fixed-layout payload struct: fields in wire order, each with its unit.
macro_rules! wire_struct {
    (
        $(#[doc = $doc:literal])*
        pub struct $name:ident {
            $( $(#[doc = $fdoc:literal])* $field:ident : $ty:ty = $unit:literal ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Default, bincode::Encode, bincode::Decode)]
        pub struct $name {
            $( $(#[doc = $fdoc])* pub $field: $ty, )*
        }
        impl $name {
            /// Layout of this payload, in wire order.
            pub const FIELDS: &'static [$crate::layout::Field] = &[
                $( $crate::layout::Field::new(
                    stringify!($field),
                    <$ty as $crate::layout::Wire>::TY,
                    $unit,
                    concat!($($fdoc),*),
                ), )*
            ];
        }
        impl $crate::layout::Wire for $name {
            const TY: $crate::layout::Ty =
                $crate::layout::Ty::structure(stringify!($name), concat!($($doc),*), $name::FIELDS);
        }
    };
}

/// A one-byte enumeration with its defined values; any other byte decodes to
/// [`crate::Error::OutOfRange`].
macro_rules! wire_enum {
    (
        $(#[doc = $doc:literal])*
        pub enum $name:ident {
            $( $(#[doc = $vdoc:literal])* $var:ident = $val:literal ),+ $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u8)]
        pub enum $name {
            $( $(#[doc = $vdoc])* $var = $val, )+
        }
        impl $name {
            /// Every defined value.
            pub const ALL: &'static [$name] = &[$($name::$var),+];
            /// `(value, name)` of every defined value.
            pub const VALUES: &'static [(u8, &'static str)] = &[$(($val, stringify!($var))),+];
            /// The value for a wire byte, if defined.
            pub const fn from_u8(v: u8) -> Option<Self> {
                match v {
                    $( $val => Some($name::$var), )+
                    _ => None,
                }
            }
        }
        impl Default for $name {
            fn default() -> Self {
                let all = [$($name::$var),+];
                all[0]
            }
        }
        impl bincode::Encode for $name {
            fn encode<E: bincode::enc::Encoder>(
                &self,
                encoder: &mut E,
            ) -> core::result::Result<(), bincode::error::EncodeError> {
                bincode::Encode::encode(&(*self as u8), encoder)
            }
        }
        impl<Ctx> bincode::Decode<Ctx> for $name {
            fn decode<D: bincode::de::Decoder<Context = Ctx>>(
                decoder: &mut D,
            ) -> core::result::Result<Self, bincode::error::DecodeError> {
                let v: u8 = bincode::Decode::decode(decoder)?;
                $name::from_u8(v).ok_or(bincode::error::DecodeError::Other(concat!(
                    "undefined value of ",
                    stringify!($name)
                )))
            }
        }
        bincode::impl_borrow_decode!($name);
        impl $crate::layout::Wire for $name {
            const TY: $crate::layout::Ty = $crate::layout::Ty {
                shape: $crate::layout::Shape::Enum($name::VALUES),
                count: 1,
                name: stringify!($name),
                doc: concat!($($doc),*),
            };
        }
    };
}

// Helpers of `message_set!` (macros cannot expand to match arms, so the optional payload type
// is handled piecewise; the binding identifier is passed in for hygiene).
macro_rules! __ms_pat {
    ($enum:ident, $name:ident, $b:ident) => {
        $enum::$name
    };
    ($enum:ident, $name:ident, $b:ident, $t:ty) => {
        $enum::$name($b)
    };
}
macro_rules! __ms_enc {
    ($b:ident, $out:ident) => {
        Ok(0)
    };
    ($b:ident, $out:ident, $t:ty) => {
        $crate::codec::encode::<$t>($b, $out)
    };
}
macro_rules! __ms_dec {
    ($enum:ident, $name:ident, $id:ident, $p:ident) => {{
        $crate::codec::decode::<()>($id, $p)?;
        $enum::$name
    }};
    ($enum:ident, $name:ident, $id:ident, $p:ident, $t:ty) => {
        $enum::$name($crate::codec::decode::<$t>($id, $p)?)
    };
}
macro_rules! __ms_rdec {
    ($name:ident, $id:ident, $p:ident) => {{
        $crate::codec::decode::<()>($id, $p)?;
        Response::Ack($id)
    }};
    ($name:ident, $id:ident, $p:ident, $t:ty) => {
        Response::$name($crate::codec::decode::<$t>($id, $p)?)
    };
}
macro_rules! __ms_ty {
    () => {
        <() as $crate::layout::Wire>::TY
    };
    ($t:ty) => {
        <$t as $crate::layout::Wire>::TY
    };
}
macro_rules! __ms_doc_ty {
    () => {
        "none"
    };
    ($t:ty) => {
        concat!("[`", stringify!($t), "`]")
    };
}
macro_rules! __ms_first {
    ($e:expr, $t:ty) => {
        $e
    };
}

/// A message set: one line `(group, cmd) Name (RequestPayload)? (-> ResponsePayload)?;` per
/// command, each after its `///` doc comment (payload types are paths of [`layout::Wire`]
/// types). Used once per set: [`crate::unit`] and [`crate::sim`].
///
/// It expands, in the invoking module, to four public enums and their impls:
///
/// | Item | Variants | Methods and constants |
/// |---|---|---|
/// | `Op`, the command table | `Name` per command | `ALL`, `id`, `from_id`, `name`, `doc`, `request`, `response` (payload layouts), `has_response_data`, `payload_size` |
/// | `Command`, a request | `Name(RequestPayload)` or `Name` per command | `op`, `id`, `encode_payload`, `decode` |
/// | `Response`, a success | `Name(ResponsePayload)` per command with return data; `Ack(CommandId)` | `id`, `encode_payload`, `decode` |
/// | `Message`, any message | `Request(Command)`, `Response(Response)`, `Error(CommandId, ErrorReply)`, `Telemetry(Response)` | `kind`, `id`, `encode_payload`, `decode`, `payload_size`, `sample`, `encode_unit`, `decode_unit` |
///
/// plus private imports of `Error`, `Result`, `CommandId`, `Kind`, `Ty` and `ErrorReply` (the
/// invoking module must not define those names). Every generated item and variant carries a
/// doc comment (a command's own, with its ID and payload types appended), so `cargo doc` shows
/// the generated API under `unit::Op`, `unit::Command`, … like hand-written code. The
/// [`crate::MessageSet`] impl that the framings use is `impl_message_set!` in `lib.rs`.
///
/// [`layout::Wire`]: crate::layout::Wire
macro_rules! message_set {
    (
        $(
            $(#[doc = $doc:literal])*
            ($group:literal, $cmd:literal) $name:ident $(($req:ty))? $(-> $resp:ty)? ;
        )*
    ) => {
        use $crate::error::{Error, Result};
        use $crate::id::{CommandId, Kind};
        use $crate::layout::Ty;
        use $crate::types::ErrorReply;

        /// The command table: one entry per command of this set, with its ID and layouts
        /// (generated by `message_set!`).
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Op {
            $(
                $(#[doc = $doc])*
                #[doc = ""]
                #[doc = concat!(
                    "ID `(", stringify!($group), ", ", stringify!($cmd), ")`; request ",
                    __ms_doc_ty!($($req)?), "; response ", __ms_doc_ty!($($resp)?), "."
                )]
                $name,
            )*
        }

        impl Op {
            /// Every command of the set, in table order.
            pub const ALL: &'static [Op] = &[$(Op::$name),*];

            /// The command's two-byte ID.
            pub const fn id(self) -> CommandId {
                match self { $( Op::$name => CommandId::new($group, $cmd), )* }
            }

            /// The command for an ID, if it is part of this set.
            #[deny(unreachable_patterns)]
            pub const fn from_id(id: CommandId) -> Option<Op> {
                match (id.group, id.cmd) {
                    $( ($group, $cmd) => Some(Op::$name), )*
                    _ => None,
                }
            }

            /// The command's name (as the `Command` variant).
            pub const fn name(self) -> &'static str {
                match self { $( Op::$name => stringify!($name), )* }
            }

            /// One-line description.
            pub const fn doc(self) -> &'static str {
                match self { $( Op::$name => concat!($($doc),*), )* }
            }

            /// Layout of the request payload (count 0 = no payload).
            pub const fn request(self) -> Ty {
                match self { $( Op::$name => __ms_ty!($($req)?), )* }
            }

            /// Layout of the response payload (count 0 = a plain acknowledgement).
            pub const fn response(self) -> Ty {
                match self { $( Op::$name => __ms_ty!($($resp)?), )* }
            }

            /// Whether the command returns data (and so can be subscribed to as telemetry).
            pub const fn has_response_data(self) -> bool {
                self.response().size() > 0
            }

            /// Fixed payload size of a message of `kind` with this command's ID, or `None` if
            /// that kind does not exist for it (telemetry of a command without data).
            pub const fn payload_size(self, kind: Kind) -> Option<usize> {
                match kind {
                    Kind::Request => Some(self.request().size()),
                    Kind::Response => Some(self.response().size()),
                    Kind::Error => Some(<ErrorReply as $crate::layout::Wire>::SIZE),
                    Kind::Telemetry => {
                        if self.has_response_data() { Some(self.response().size()) } else { None }
                    }
                }
            }
        }

        /// A command (request) with its parameters (generated by `message_set!`).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Command {
            $(
                $(#[doc = $doc])*
                #[doc = ""]
                #[doc = concat!("Table entry [`Op::", stringify!($name), "`].")]
                $name $(($req))?,
            )*
        }

        impl Command {
            /// The command's table entry.
            pub const fn op(&self) -> Op {
                match self { $( __ms_pat!(Command, $name, _p $(, $req)?) => Op::$name, )* }
            }
            /// The command's ID.
            pub const fn id(&self) -> CommandId {
                self.op().id()
            }
            /// Encode the parameters into `out`; returns the payload length.
            pub fn encode_payload(&self, out: &mut [u8]) -> Result<usize> {
                match self { $( __ms_pat!(Command, $name, p $(, $req)?) => __ms_enc!(p, out $(, $req)?), )* }
            }
            /// Decode the parameters of command `id`.
            pub fn decode(id: CommandId, payload: &[u8]) -> Result<Command> {
                let op = Op::from_id(id).ok_or(Error::UnknownId(id))?;
                Ok(match op { $( Op::$name => __ms_dec!(Command, $name, id, payload $(, $req)?), )* })
            }
        }

        /// A successful response: the command's return data, or a plain acknowledgement
        /// (generated by `message_set!`).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Response {
            $( $(
                #[doc = concat!(
                    "Return data of [`Command::", stringify!($name), "`]: [`",
                    stringify!($resp), "`]."
                )]
                $name($resp),
            )? )*
            /// Acknowledgement of a command that returns no data (carries that command's ID).
            Ack(CommandId),
        }

        impl Response {
            /// The ID of the command this answers.
            pub const fn id(&self) -> CommandId {
                match self {
                    $( $( Response::$name(_) => __ms_first!(Op::$name.id(), $resp), )? )*
                    Response::Ack(id) => *id,
                }
            }
            /// Encode the return data into `out`; returns the payload length.
            pub fn encode_payload(&self, out: &mut [u8]) -> Result<usize> {
                match self {
                    $( $( Response::$name(p) => __ms_enc!(p, out, $resp), )? )*
                    Response::Ack(id) => match Op::from_id(*id) {
                        Some(op) if !op.has_response_data() => Ok(0),
                        Some(op) => Err(Error::BadLength { id: *id, expected: op.response().size(), got: 0 }),
                        None => Err(Error::UnknownId(*id)),
                    },
                }
            }
            /// Decode the return data of command `id`.
            pub fn decode(id: CommandId, payload: &[u8]) -> Result<Response> {
                let op = Op::from_id(id).ok_or(Error::UnknownId(id))?;
                Ok(match op {
                    $( Op::$name => __ms_rdec!($name, id, payload $(, $resp)?), )*
                })
            }
        }

        /// Any message of this set, with its kind (generated by `message_set!`).
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum Message {
            /// A command.
            Request(Command),
            /// A successful response.
            Response(Response),
            /// A failed command: its ID and why.
            Error(CommandId, ErrorReply),
            /// A subscribed (pushed) telemetry frame; never an `Ack`.
            Telemetry(Response),
        }

        impl Message {
            /// The message's kind.
            pub const fn kind(&self) -> Kind {
                match self {
                    Message::Request(_) => Kind::Request,
                    Message::Response(_) => Kind::Response,
                    Message::Error(..) => Kind::Error,
                    Message::Telemetry(_) => Kind::Telemetry,
                }
            }
            /// The command ID the message carries.
            pub const fn id(&self) -> CommandId {
                match self {
                    Message::Request(c) => c.id(),
                    Message::Response(r) | Message::Telemetry(r) => r.id(),
                    Message::Error(id, _) => *id,
                }
            }
            /// Encode the payload into `out`; returns its length.
            pub fn encode_payload(&self, out: &mut [u8]) -> Result<usize> {
                match self {
                    Message::Request(c) => c.encode_payload(out),
                    Message::Response(r) => r.encode_payload(out),
                    Message::Telemetry(Response::Ack(id)) => Err(Error::UnknownId(*id)),
                    Message::Telemetry(r) => r.encode_payload(out),
                    Message::Error(_, e) => $crate::codec::encode(e, out),
                }
            }
            /// Decode a message from its kind, ID and payload. Errors may carry any ID (the
            /// unit answers an unknown command with `UnknownCommand` under that command's ID).
            pub fn decode(kind: Kind, id: CommandId, payload: &[u8]) -> Result<Message> {
                if kind == Kind::Error {
                    return Ok(Message::Error(id, $crate::codec::decode(id, payload)?));
                }
                let op = Op::from_id(id).ok_or(Error::UnknownId(id))?;
                Ok(match kind {
                    Kind::Request => Message::Request(Command::decode(id, payload)?),
                    Kind::Response => Message::Response(Response::decode(id, payload)?),
                    Kind::Error => Message::Error(id, $crate::codec::decode(id, payload)?),
                    Kind::Telemetry => {
                        if !op.has_response_data() {
                            return Err(Error::UnknownId(id));
                        }
                        Message::Telemetry(Response::decode(id, payload)?)
                    }
                })
            }
            /// Fixed payload size of a message of `kind` and `id` in this set (an Error's is
            /// that of [`ErrorReply`] whatever its ID).
            pub fn payload_size(kind: Kind, id: CommandId) -> Result<usize> {
                if kind == Kind::Error {
                    return Ok(<ErrorReply as $crate::layout::Wire>::SIZE);
                }
                Op::from_id(id)
                    .and_then(|op| op.payload_size(kind))
                    .ok_or(Error::UnknownId(id))
            }
            /// A valid example message of `kind` and `id` whose field values come from `seed`
            /// ([`crate::layout::sample`]): for tests, fuzz seeds and bus checks.
            pub fn sample(kind: Kind, id: CommandId, seed: u32) -> Result<Message> {
                let size = Message::payload_size(kind, id)?;
                let ty = match (kind, Op::from_id(id)) {
                    (Kind::Error, _) => <ErrorReply as $crate::layout::Wire>::TY,
                    (Kind::Request, Some(op)) => op.request(),
                    (_, Some(op)) => op.response(),
                    (_, None) => return Err(Error::UnknownId(id)),
                };
                let mut buf = [0u8; $crate::MAX_PAYLOAD];
                let n = $crate::layout::sample(&ty, seed, &mut buf);
                Message::decode(kind, id, &buf[..n.min(size)])
            }
            /// Encode as a transport-independent unit `[kind][group][cmd][payload…]` (the
            /// ISO-TP SDU); returns its length.
            /// [`Error::BufferTooSmall`] carries the length of the whole unit.
            pub fn encode_unit(&self, out: &mut [u8]) -> Result<usize> {
                const H: usize = $crate::MESSAGE_HEADER;
                let (head, body) = out.split_at_mut(out.len().min(H));
                // (with a short head the body is empty: the payload reports its size)
                let n = self.encode_payload(body).map_err(|e| match e {
                    Error::BufferTooSmall { needed } => Error::BufferTooSmall { needed: H + needed },
                    e => e,
                })?;
                if head.len() < H {
                    return Err(Error::BufferTooSmall { needed: H + n });
                }
                let id = self.id();
                head[0] = self.kind() as u8;
                head[1] = id.group;
                head[2] = id.cmd;
                Ok(H + n)
            }
            /// Decode a transport-independent unit `[kind][group][cmd][payload…]`.
            pub fn decode_unit(unit: &[u8]) -> Result<Message> {
                match unit {
                    [k, g, c, payload @ ..] => {
                        if *k > 3 {
                            return Err(Error::BadKind(*k));
                        }
                        Message::decode(Kind::from_bits(*k), CommandId::new(*g, *c), payload)
                    }
                    _ => Err(Error::Truncated { needed: $crate::MESSAGE_HEADER, got: unit.len() }),
                }
            }
        }
    };
}
