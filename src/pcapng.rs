//! A pcapng writer for the recorder's wire capture: every frame a link sends or receives, in a
//! file Wireshark and tshark open as it is.
//!
//! Format: IETF draft-ietf-opsawg-pcapng (Tuexen et al.), little-endian sections: one Section
//! Header Block, one Interface Description Block per link, one Enhanced Packet Block per frame.
//! Time stamps are nanoseconds (`if_tsresol` = 9) of the wall clock; the simulation time and
//! the link go in the packet's comment (`sim_ns=…`), the direction in `epb_flags`.
//!
//! Link types (tcpdump.org LINKTYPE registry):
//! - UDP datagrams: [`LINKTYPE_IPV4`], each inside a synthetic IPv4 + UDP header that carries
//!   the real addresses and ports ([`ipv4_udp`]), with valid checksums, so dissectors see UDP.
//! - CAN frames: [`LINKTYPE_CAN_SOCKETCAN`]: the 4-byte identifier *big-endian* with the EFF
//!   flag, length, FD flags, two reserved bytes, then the data ([`socketcan()`]).
//! - UART frames: [`LINKTYPE_USER0`], the deframed bytes as received (a Lua dissector can be
//!   attached with `DLT_USER` preferences).
//!
//! [`reader`] reads such a capture back (`adcs-hil plot`'s per-link frame rates).

use std::io::{self, Write};
use std::net::SocketAddrV4;

pub mod reader;

/// Raw IPv4 packets.
pub const LINKTYPE_IPV4: u16 = 228;
/// Linux SocketCAN `can_frame` / `canfd_frame` with the identifier in network byte order.
pub const LINKTYPE_CAN_SOCKETCAN: u16 = 227;
/// The first "user" link type, for the UART link's deframed messages.
pub const LINKTYPE_USER0: u16 = 147;

const BLOCK_SHB: u32 = 0x0A0D_0D0A;
const BLOCK_IDB: u32 = 0x0000_0001;
const BLOCK_EPB: u32 = 0x0000_0006;
const BYTE_ORDER_MAGIC: u32 = 0x1A2B_3C4D;
const OPT_END: u16 = 0;
const OPT_COMMENT: u16 = 1;
const OPT_SHB_USERAPPL: u16 = 4;
const OPT_IF_NAME: u16 = 2;
const OPT_IF_TSRESOL: u16 = 9;
const OPT_EPB_FLAGS: u16 = 2;
/// Largest frame kept whole (an ISO-TP message is at most 4095 bytes; UDP datagrams are
/// bounded by the protocol crate's maximum).
pub const SNAPLEN: u32 = 65_535;

/// Which way a frame crossed the link, as `epb_flags` bits 0-1 encode it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Received by the daemon.
    In,
    /// Sent by the daemon.
    Out,
}

impl Direction {
    fn epb_flags(self) -> u32 {
        match self {
            Direction::In => 0b01,
            Direction::Out => 0b10,
        }
    }
}

fn pad4(n: usize) -> usize {
    (4 - n % 4) % 4
}

/// Writes pcapng blocks to `W`, reusing one buffer for every block.
pub struct PcapngWriter<W: Write> {
    out: W,
    buf: Vec<u8>,
    interfaces: u32,
}

impl<W: Write> PcapngWriter<W> {
    /// Starts a section (writes the Section Header Block) naming the writing application.
    pub fn new(out: W, application: &str) -> io::Result<Self> {
        let mut w = PcapngWriter {
            out,
            buf: Vec::with_capacity(256),
            interfaces: 0,
        };
        w.begin(BLOCK_SHB);
        w.u32(BYTE_ORDER_MAGIC);
        w.u16(1); // major
        w.u16(0); // minor
        w.buf.extend_from_slice(&(-1i64).to_le_bytes()); // section length unknown
        w.option(OPT_SHB_USERAPPL, application.as_bytes());
        w.end_block()?;
        Ok(w)
    }

    /// Describes one interface (a link) and returns its id for [`PcapngWriter::packet`].
    pub fn interface(&mut self, linktype: u16, name: &str) -> io::Result<u32> {
        self.begin(BLOCK_IDB);
        self.u16(linktype);
        self.u16(0);
        self.u32(SNAPLEN);
        self.option(OPT_IF_NAME, name.as_bytes());
        self.option(OPT_IF_TSRESOL, &[9]); // 10^-9 s
        self.end_block()?;
        let id = self.interfaces;
        self.interfaces += 1;
        Ok(id)
    }

    /// One frame on interface `iface` at wall time `wall_ns` (ns since the Unix epoch), at
    /// simulation time `sim_ns`. Frames longer than [`SNAPLEN`] are cut to it (the original
    /// length is kept in the block).
    pub fn packet(
        &mut self,
        iface: u32,
        wall_ns: u64,
        sim_ns: i64,
        dir: Direction,
        data: &[u8],
    ) -> io::Result<()> {
        if iface >= self.interfaces {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("pcapng interface {iface} not described"),
            ));
        }
        let captured = &data[..data.len().min(SNAPLEN as usize)];
        self.begin(BLOCK_EPB);
        self.u32(iface);
        self.u32((wall_ns >> 32) as u32);
        self.u32(wall_ns as u32);
        self.u32(captured.len() as u32);
        self.u32(data.len() as u32);
        self.buf.extend_from_slice(captured);
        self.buf
            .extend(std::iter::repeat_n(0, pad4(captured.len())));
        self.option(OPT_EPB_FLAGS, &dir.epb_flags().to_le_bytes());
        let mut comment = [0u8; 32];
        let n = {
            let mut c = io::Cursor::new(&mut comment[..]);
            write!(c, "sim_ns={sim_ns}")?;
            c.position() as usize
        };
        self.option(OPT_COMMENT, &comment[..n]);
        self.end_block()
    }

    /// The underlying writer (e.g. to move the blocks built in a `Vec` to a file whole).
    pub fn get_mut(&mut self) -> &mut W {
        &mut self.out
    }

    /// Flushes the underlying writer.
    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    /// The underlying writer.
    pub fn into_inner(self) -> W {
        self.out
    }

    fn begin(&mut self, block_type: u32) {
        self.buf.clear();
        self.u32(block_type);
        self.u32(0); // total length, patched in end_block
    }

    fn option(&mut self, code: u16, value: &[u8]) {
        self.u16(code);
        self.u16(value.len() as u16);
        self.buf.extend_from_slice(value);
        self.buf.extend(std::iter::repeat_n(0, pad4(value.len())));
    }

    /// Ends the options, writes the trailing length and the whole block in one write.
    fn end_block(&mut self) -> io::Result<()> {
        self.u16(OPT_END);
        self.u16(0);
        let total = (self.buf.len() + 4) as u32;
        self.u32(total);
        self.buf[4..8].copy_from_slice(&total.to_le_bytes());
        self.out.write_all(&self.buf)
    }

    fn u16(&mut self, v: u16) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    fn u32(&mut self, v: u32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
}

/// RFC 1071 one's-complement sum over `data` (odd length padded with a zero byte), folded.
fn ones_complement_sum(mut acc: u32, data: &[u8]) -> u32 {
    let mut chunks = data.chunks_exact(2);
    for c in &mut chunks {
        acc += u32::from(u16::from_be_bytes([c[0], c[1]]));
    }
    if let [last] = chunks.remainder() {
        acc += u32::from(*last) << 8;
    }
    while acc > 0xFFFF {
        acc = (acc & 0xFFFF) + (acc >> 16);
    }
    acc
}

/// A UDP datagram from `src` to `dst` inside an IPv4 header (RFC 791, RFC 768), checksums
/// computed, appended to `out` (cleared first).
pub fn ipv4_udp(src: SocketAddrV4, dst: SocketAddrV4, payload: &[u8], out: &mut Vec<u8>) {
    out.clear();
    let udp_len = (8 + payload.len()).min(0xFFFF) as u16;
    let total = (20 + udp_len as usize).min(0xFFFF) as u16;
    out.extend_from_slice(&[0x45, 0]); // version 4, IHL 5; DSCP 0
    out.extend_from_slice(&total.to_be_bytes());
    out.extend_from_slice(&[0, 0, 0x40, 0]); // id 0, don't fragment
    out.extend_from_slice(&[64, 17, 0, 0]); // TTL 64, protocol UDP, checksum below
    out.extend_from_slice(&src.ip().octets());
    out.extend_from_slice(&dst.ip().octets());
    let ip_sum = !(ones_complement_sum(0, &out[..20]) as u16);
    out[10..12].copy_from_slice(&ip_sum.to_be_bytes());
    out.extend_from_slice(&src.port().to_be_bytes());
    out.extend_from_slice(&dst.port().to_be_bytes());
    out.extend_from_slice(&udp_len.to_be_bytes());
    out.extend_from_slice(&[0, 0]);
    out.extend_from_slice(payload);
    // Pseudo-header: source, destination, zero, protocol, UDP length.
    let mut pseudo = [0u8; 12];
    pseudo[..4].copy_from_slice(&src.ip().octets());
    pseudo[4..8].copy_from_slice(&dst.ip().octets());
    pseudo[9] = 17;
    pseudo[10..12].copy_from_slice(&udp_len.to_be_bytes());
    let sum = ones_complement_sum(ones_complement_sum(0, &pseudo), &out[20..]);
    let udp_sum = match !(sum as u16) {
        0 => 0xFFFF, // RFC 768: a computed zero is sent as all ones
        s => s,
    };
    out[26..28].copy_from_slice(&udp_sum.to_be_bytes());
}

/// `CAN_EFF_FLAG`: a 29-bit identifier.
pub const CAN_EFF_FLAG: u32 = 0x8000_0000;
/// `CANFD_FDF` in the FD flags byte: a CAN FD frame.
const CANFD_FDF: u8 = 0x04;

/// A CAN frame as LINKTYPE_CAN_SOCKETCAN: identifier (with [`CAN_EFF_FLAG`] for 29-bit ids)
/// big-endian, payload length, FD flags, two reserved bytes, data padded to 8 (classic) or 64
/// (FD) bytes. Appended to `out` (cleared first). `data` beyond 8/64 bytes is cut.
pub fn socketcan(id: u32, extended: bool, fd: bool, data: &[u8], out: &mut Vec<u8>) {
    out.clear();
    let cap = if fd { 64 } else { 8 };
    let data = &data[..data.len().min(cap)];
    let raw_id = if extended {
        (id & 0x1FFF_FFFF) | CAN_EFF_FLAG
    } else {
        id & 0x7FF
    };
    out.extend_from_slice(&raw_id.to_be_bytes());
    out.push(data.len() as u8);
    out.push(if fd { CANFD_FDF } else { 0 });
    out.extend_from_slice(&[0, 0]);
    out.extend_from_slice(data);
    out.resize(8 + cap, 0);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Walks the blocks of a little-endian pcapng file: (type, body) with every length checked.
    fn blocks(file: &[u8]) -> Vec<(u32, &[u8])> {
        let mut out = Vec::new();
        let mut at = 0;
        while at < file.len() {
            let t = u32::from_le_bytes(file[at..at + 4].try_into().unwrap());
            let len = u32::from_le_bytes(file[at + 4..at + 8].try_into().unwrap()) as usize;
            assert_eq!(len % 4, 0, "block at {at} not 32-bit aligned");
            let trail = u32::from_le_bytes(file[at + len - 4..at + len].try_into().unwrap());
            assert_eq!(trail as usize, len, "trailing length of block at {at}");
            out.push((t, &file[at + 8..at + len - 4]));
            at += len;
        }
        assert_eq!(at, file.len());
        out
    }

    #[test]
    fn blocks_are_framed_and_packets_carry_their_bytes() {
        let mut w = PcapngWriter::new(Vec::new(), "adcs-hil test").unwrap();
        let udp = w.interface(LINKTYPE_IPV4, "unit-udp").unwrap();
        let can = w.interface(LINKTYPE_CAN_SOCKETCAN, "can0").unwrap();
        assert!(
            w.packet(7, 0, 0, Direction::In, &[1]).is_err(),
            "unknown iface"
        );
        w.packet(
            udp,
            1_700_000_000_123_456_789,
            42,
            Direction::In,
            &[1, 2, 3],
        )
        .unwrap();
        w.packet(can, 5, -1, Direction::Out, &[9; 16]).unwrap();
        let file = w.into_inner();
        let b = blocks(&file);
        assert_eq!(
            b.iter().map(|(t, _)| *t).collect::<Vec<_>>(),
            [BLOCK_SHB, BLOCK_IDB, BLOCK_IDB, BLOCK_EPB, BLOCK_EPB]
        );
        let epb = b[3].1;
        assert_eq!(&epb[0..4], &0u32.to_le_bytes());
        let ts = (u64::from(u32::from_le_bytes(epb[4..8].try_into().unwrap())) << 32)
            | u64::from(u32::from_le_bytes(epb[8..12].try_into().unwrap()));
        assert_eq!(ts, 1_700_000_000_123_456_789);
        assert_eq!(&epb[12..20], &[3, 0, 0, 0, 3, 0, 0, 0]);
        assert_eq!(&epb[20..23], &[1, 2, 3]);
        let tail = String::from_utf8_lossy(epb);
        assert!(tail.contains("sim_ns=42"), "{tail:?}");
    }

    #[test]
    fn ipv4_and_udp_checksums_verify() {
        let mut buf = Vec::new();
        let src: SocketAddrV4 = "127.0.0.1:40000".parse().unwrap();
        let dst: SocketAddrV4 = "127.0.0.1:5001".parse().unwrap();
        for len in [0usize, 1, 2, 13, 300] {
            let payload: Vec<u8> = (0..len).map(|i| (i * 37 + 11) as u8).collect();
            ipv4_udp(src, dst, &payload, &mut buf);
            assert_eq!(buf.len(), 28 + len);
            // A correct header sums to 0xFFFF (RFC 1071).
            assert_eq!(ones_complement_sum(0, &buf[..20]), 0xFFFF);
            let mut pseudo = [0u8; 12];
            pseudo[..4].copy_from_slice(&[127, 0, 0, 1]);
            pseudo[4..8].copy_from_slice(&[127, 0, 0, 1]);
            pseudo[9] = 17;
            pseudo[10..12].copy_from_slice(&((8 + len) as u16).to_be_bytes());
            assert_eq!(
                ones_complement_sum(ones_complement_sum(0, &pseudo), &buf[20..]),
                0xFFFF,
                "UDP checksum, payload {len}"
            );
            assert_eq!(&buf[20..22], &40000u16.to_be_bytes());
            assert_eq!(&buf[22..24], &5001u16.to_be_bytes());
            assert_eq!(&buf[28..], &payload[..]);
        }
    }

    #[test]
    fn socketcan_layout() {
        let mut buf = Vec::new();
        socketcan(0x18DA_30F1, true, false, &[1, 2, 3], &mut buf);
        assert_eq!(
            buf,
            [0x98, 0xDA, 0x30, 0xF1, 3, 0, 0, 0, 1, 2, 3, 0, 0, 0, 0, 0]
        );
        socketcan(0x123, false, true, &[7; 12], &mut buf);
        assert_eq!(buf.len(), 72);
        assert_eq!(&buf[..8], &[0, 0, 0x01, 0x23, 12, CANFD_FDF, 0, 0]);
        assert_eq!(&buf[8..20], &[7; 12]);
    }
}
