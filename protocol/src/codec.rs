//! Payload encoding: bincode 2.0.1, fixed-int, **big-endian**, length-limited.
//!
//! Big-endian is the byte order in which ESA's `HelperIADCS100` reads the unit's frames; it
//! is chosen here, in [`CONFIG`], and nowhere else for payloads (frame headers are written
//! big-endian by hand, network order).

use bincode::config::{BigEndian, Configuration, Fixint, Limit};
use bincode::error::{DecodeError, EncodeError};

use crate::error::{Error, Result};
use crate::id::CommandId;
use crate::layout::{Prim, Shape, Ty, Wire};
use crate::MAX_PAYLOAD;

/// The bincode configuration of every payload: fixed-width integers, big-endian, and at most
/// [`MAX_PAYLOAD`] bytes read from untrusted input.
pub const CONFIG: Configuration<BigEndian, Fixint, Limit<MAX_PAYLOAD>> =
    bincode::config::standard()
        .with_big_endian()
        .with_fixed_int_encoding()
        .with_limit::<MAX_PAYLOAD>();

/// Encode `value` into `out`, returning the bytes written.
pub fn encode<T: Wire>(value: &T, out: &mut [u8]) -> Result<usize> {
    if out.len() < T::SIZE {
        return Err(Error::BufferTooSmall { needed: T::SIZE });
    }
    bincode::encode_into_slice(value, out, CONFIG).map_err(|e| match e {
        EncodeError::UnexpectedEnd => Error::BufferTooSmall { needed: T::SIZE },
        _ => Error::Oversize {
            len: T::SIZE,
            max: MAX_PAYLOAD,
        },
    })
}

/// Decode the payload of message `id`: its length must be exactly `T::SIZE`, every enum field
/// must hold a defined value and every float must be finite.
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
    check_floats(&T::TY, payload)?;
    let (value, used) =
        bincode::decode_from_slice::<T, _>(payload, CONFIG).map_err(map_decode_error)?;
    if used != payload.len() {
        return Err(Error::BadLength {
            id,
            expected: used,
            got: payload.len(),
        });
    }
    Ok(value)
}

fn map_decode_error(e: DecodeError) -> Error {
    match e {
        DecodeError::UnexpectedEnd { additional } => Error::Truncated {
            needed: additional,
            got: 0,
        },
        DecodeError::LimitExceeded => Error::Oversize {
            len: MAX_PAYLOAD + 1,
            max: MAX_PAYLOAD,
        },
        _ => Error::OutOfRange,
    }
}

/// Reject NaN and infinities anywhere in a payload (walks the layout; `bytes.len() == ty.size()`).
fn check_floats(ty: &Ty, bytes: &[u8]) -> Result<()> {
    let elem = ty.elem_size();
    let mut i = 0;
    while i < ty.count {
        let chunk = bytes
            .get(i * elem..(i + 1) * elem)
            .ok_or(Error::OutOfRange)?;
        match ty.shape {
            Shape::Prim(Prim::F32) => {
                let raw = u32::from_be_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
                if raw & 0x7F80_0000 == 0x7F80_0000 {
                    return Err(Error::OutOfRange);
                }
            }
            Shape::Struct(fields) => {
                let mut off = 0;
                for f in fields {
                    let n = f.ty.size();
                    check_floats(&f.ty, chunk.get(off..off + n).ok_or(Error::OutOfRange)?)?;
                    off += n;
                }
            }
            _ => {}
        }
        i += 1;
    }
    Ok(())
}
