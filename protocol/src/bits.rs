//! Bit fields of an integer given as bit ranges (bit 0 = least significant): the one place
//! the framings' `field` modules turn a named range into shifts and masks. Also the bytes of
//! a multi-byte field as an array, for `uN::from_be_bytes`.

use core::ops::Range;

const fn mask(bits: &Range<u32>) -> u32 {
    if bits.end - bits.start >= u32::BITS {
        u32::MAX
    } else {
        (1 << (bits.end - bits.start)) - 1
    }
}

/// The value of the field `bits` of `raw`.
pub const fn get(raw: u32, bits: Range<u32>) -> u32 {
    (raw >> bits.start) & mask(&bits)
}

/// `value` placed in the field `bits`, to be or-ed with the other fields (bits of `value`
/// beyond the field's width are dropped).
pub const fn put(bits: Range<u32>, value: u32) -> u32 {
    (value & mask(&bits)) << bits.start
}

/// The bytes of a field as an array; `b` is the field's range of a checked frame, exactly `N`
/// bytes long (its fixed width; anything else is a wrong range in a `field` module).
pub(crate) fn array<const N: usize>(b: &[u8]) -> [u8; N] {
    let mut a = [0u8; N];
    a.copy_from_slice(b);
    a
}

#[cfg(test)]
mod tests {
    use super::{get, put};

    #[test]
    fn fields_round_trip_and_truncate() {
        assert_eq!(get(0x1CAA_0530, 26..29), 7);
        assert_eq!(get(0x1CAA_0530, 16..24), 0xAA);
        assert_eq!(put(26..29, 6) | put(16..24, 0xDA), 0x18DA_0000);
        assert_eq!(put(0..4, 0x1F), 0x0F);
        assert_eq!(get(u32::MAX, 0..32), u32::MAX);
        assert_eq!(put(0..32, 0x1234_5678), 0x1234_5678);
    }
}
