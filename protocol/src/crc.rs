//! The two CRCs of the framings, as `const` tables (building a table per call is slow).

use crc::{Crc, CRC_16_IBM_3740, CRC_32_ISCSI};

/// CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection, xorout 0) — the UART frame CRC.
/// `crc` calls it CRC-16/IBM-3740. Check value: `"123456789"` → 0x29B1.
pub const CRC16_CCITT_FALSE: Crc<u16> = Crc::<u16>::new(&CRC_16_IBM_3740);

/// CRC-32C (Castagnoli, poly 0x1EDC6F41 reflected, init/xorout 0xFFFFFFFF) — the UDP frame CRC.
/// `crc` calls it CRC-32/ISCSI. Check value: `"123456789"` → 0xE3069283.
pub const CRC32C: Crc<u32> = Crc::<u32>::new(&CRC_32_ISCSI);

/// CRC-16/CCITT-FALSE of `data`.
pub fn crc16(data: &[u8]) -> u16 {
    CRC16_CCITT_FALSE.checksum(data)
}

/// CRC-32C of `data`.
pub fn crc32c(data: &[u8]) -> u32 {
    CRC32C.checksum(data)
}

#[cfg(test)]
mod tests {
    #[test]
    fn check_values() {
        assert_eq!(super::crc16(b"123456789"), 0x29B1);
        assert_eq!(super::crc32c(b"123456789"), 0xE306_9283);
    }
}
