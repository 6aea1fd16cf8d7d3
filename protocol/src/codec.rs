//! Payload encoding: bincode 2.0.1, fixed-int, **big-endian**, length-limited.
//!
//! Big-endian is the byte order in which ESA's `HelperIADCS100` reads the unit's frames; it
//! is chosen here, in [`CONFIG`], and nowhere else for payloads (frame headers are written
//! big-endian by hand, network order).

use bincode::config::{BigEndian, Configuration, Fixint, Limit};
use bincode::error::{DecodeError, EncodeError};

use crate::error::{Error, Result};
use crate::id::CommandId;
use crate::layout::{for_each_leaf, Prim, Ty, Wire};
use crate::MAX_PAYLOAD;

/// The bincode configuration of every payload: fixed-width integers, big-endian, and at most
/// [`MAX_PAYLOAD`] bytes read from untrusted input.
pub const CONFIG: Configuration<BigEndian, Fixint, Limit<MAX_PAYLOAD>> =
    bincode::config::standard()
        .with_big_endian()
        .with_fixed_int_encoding()
        .with_limit::<MAX_PAYLOAD>();

/// Encode `value` into `out`, returning the bytes written (always `T::SIZE`).
///
/// Errors: [`Error::BufferTooSmall`] (with `T::SIZE`) when `out` is shorter;
/// [`Error::Encode`] with bincode's reason when the encoder fails, or when the encoding is not
/// exactly `T::SIZE` bytes (the type's layout and its `Encode` disagree).
pub fn encode<T: Wire>(value: &T, out: &mut [u8]) -> Result<usize> {
    let out = out
        .get_mut(..T::SIZE)
        .ok_or(Error::BufferTooSmall { needed: T::SIZE })?;
    // (the slice is exactly the layout's size, so running out of it is a layout mismatch)
    let written = bincode::encode_into_slice(value, out, CONFIG).map_err(map_encode_error)?;
    if written != T::SIZE {
        return Err(LAYOUT_MISMATCH);
    }
    Ok(written)
}

const LAYOUT_MISMATCH: Error = Error::Encode("encoded length differs from the payload layout");

fn map_encode_error(e: EncodeError) -> Error {
    match e {
        EncodeError::UnexpectedEnd => LAYOUT_MISMATCH,
        EncodeError::Other(why) => Error::Encode(why),
        EncodeError::RefCellAlreadyBorrowed { type_name, .. } => Error::Encode(type_name),
        // (variants of bincode's std/alloc/serde features; none is reachable from this
        // crate's types)
        _ => Error::Encode("bincode encode error"),
    }
}

/// Decode the payload of message `id`: its length must be exactly `T::SIZE`, every enum field
/// must hold a defined value and every float must be finite ([`Error::OutOfRange`] with the
/// byte offset of the first value that is not). Range checks beyond these are the payloads'
/// `check` methods (SPEC §6.4).
pub fn decode<T: Wire>(id: CommandId, payload: &[u8]) -> Result<T> {
    if payload.len() > MAX_PAYLOAD {
        return Err(Error::Oversize {
            len: payload.len(),
            max: MAX_PAYLOAD,
        });
    }
    if payload.len() != T::SIZE {
        return Err(Error::BadLength {
            id,
            expected: T::SIZE,
            got: payload.len(),
        });
    }
    if let Some(offset) = first_bad_value(&T::TY, payload) {
        return Err(out_of_range(offset));
    }
    let (value, used) = bincode::decode_from_slice::<T, _>(payload, CONFIG)
        .map_err(|e| map_decode_error(e, payload.len()))?;
    if used != payload.len() {
        return Err(Error::BadLength {
            id,
            expected: used,
            got: payload.len(),
        });
    }
    Ok(value)
}

/// (Only reached for what the length check before cannot see: the payload is exactly
/// `T::SIZE` bytes when bincode reads it.)
fn map_decode_error(e: DecodeError, got: usize) -> Error {
    match e {
        DecodeError::UnexpectedEnd { additional } => Error::Truncated {
            needed: got + additional,
            got,
        },
        DecodeError::LimitExceeded => Error::Oversize {
            len: MAX_PAYLOAD + 1,
            max: MAX_PAYLOAD,
        },
        _ => out_of_range(0),
    }
}

/// The byte offset of the first value of a payload outside its domain: a NaN or infinite
/// float, or an undefined enum value (walks the layout; `bytes.len() == ty.size()`).
fn first_bad_value(ty: &Ty, bytes: &[u8]) -> Option<usize> {
    let mut bad = None;
    for_each_leaf(ty, &mut |l| {
        if bad.is_some() {
            return;
        }
        let ok = match (l.prim, l.values) {
            (_, Some(values)) => bytes
                .get(l.offset)
                .is_some_and(|b| values.iter().any(|(v, _)| v == b)),
            (Prim::F32, None) => bytes.get(l.offset..l.offset + 4).is_some_and(|c| {
                u32::from_be_bytes([c[0], c[1], c[2], c[3]]) & 0x7F80_0000 != 0x7F80_0000
            }),
            _ => true,
        };
        if !ok {
            bad = Some(l.offset);
        }
    });
    bad
}

/// [`Error::OutOfRange`] at a payload offset.
pub(crate) fn out_of_range(offset: usize) -> Error {
    Error::OutOfRange {
        offset: u16::try_from(offset).unwrap_or(u16::MAX),
    }
}

#[cfg(test)]
mod tests {
    use bincode::de::Decoder;
    use bincode::enc::Encoder;
    use bincode::error::{DecodeError, EncodeError};

    use super::{decode, encode, LAYOUT_MISMATCH};
    use crate::layout::{Prim, Ty, Wire};
    use crate::{CommandId, Error, ErrorReply};

    /// A one-byte payload whose encoder misbehaves on request: 0 fails, 1 writes nothing,
    /// 2 writes two bytes; any other value is written as its byte.
    #[derive(Debug, PartialEq)]
    struct Faulty(u8);

    impl bincode::Encode for Faulty {
        fn encode<E: Encoder>(&self, e: &mut E) -> core::result::Result<(), EncodeError> {
            match self.0 {
                0 => Err(EncodeError::Other("refused by the test type")),
                1 => Ok(()),
                2 => bincode::Encode::encode(&0x1234u16, e),
                v => bincode::Encode::encode(&v, e),
            }
        }
    }
    impl<C> bincode::Decode<C> for Faulty {
        fn decode<D: Decoder<Context = C>>(d: &mut D) -> core::result::Result<Self, DecodeError> {
            Ok(Faulty(bincode::Decode::decode(d)?))
        }
    }
    impl Wire for Faulty {
        const TY: Ty = Ty::prim(Prim::U8);
    }

    #[test]
    fn each_encode_error_surfaces_as_itself() {
        let mut out = [0xEEu8; 4];
        assert_eq!(encode(&Faulty(9), &mut out), Ok(1));
        assert_eq!(
            out,
            [9, 0xEE, 0xEE, 0xEE],
            "writes exactly the layout's size"
        );
        assert_eq!(
            encode(&Faulty(9), &mut []),
            Err(Error::BufferTooSmall { needed: 1 })
        );
        assert_eq!(
            encode(&Faulty(0), &mut out),
            Err(Error::Encode("refused by the test type"))
        );
        // an encoding shorter or longer than the layout is the type's bug, not the buffer's
        assert_eq!(encode(&Faulty(1), &mut out), Err(LAYOUT_MISMATCH));
        assert_eq!(encode(&Faulty(2), &mut out), Err(LAYOUT_MISMATCH));
        assert!(matches!(LAYOUT_MISMATCH, Error::Encode(_)));
    }

    #[test]
    fn each_decode_error_surfaces_as_itself() {
        let id = CommandId::new(0xAA, 0x01);
        assert_eq!(decode::<Faulty>(id, &[5]), Ok(Faulty(5)));
        assert_eq!(
            decode::<Faulty>(id, &[5, 6]),
            Err(Error::BadLength {
                id,
                expected: 1,
                got: 2
            })
        );
        assert_eq!(
            decode::<Faulty>(id, &[0; 257]),
            Err(Error::Oversize { len: 257, max: 256 })
        );
        // ErrorReply: code (enum, 1..=6), detail u16
        assert_eq!(
            decode::<ErrorReply>(id, &[0, 0, 0]),
            Err(Error::OutOfRange { offset: 0 })
        );
        assert_eq!(
            decode::<f32>(id, &f32::NAN.to_be_bytes()),
            Err(Error::OutOfRange { offset: 0 })
        );
        assert_eq!(
            decode::<f32>(id, &f32::NEG_INFINITY.to_be_bytes()),
            Err(Error::OutOfRange { offset: 0 })
        );
    }
}
