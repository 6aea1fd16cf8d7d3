//! A reader for the captures [`super::PcapngWriter`] writes: little-endian sections, one
//! Interface Description Block per link (its `if_name`), Enhanced Packet Blocks with the
//! direction in `epb_flags` and the simulation time in the comment (`sim_ns=…`). Blocks of
//! other types are skipped. A torn last block (a `kill -9` inside a write) ends the capture.

use super::{Direction, BLOCK_EPB, BLOCK_IDB, BLOCK_SHB, OPT_COMMENT, OPT_EPB_FLAGS, OPT_IF_NAME};

/// Why a capture could not be read.
#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum ReadError {
    #[error("not a pcapng file (no section header block at byte 0)")]
    NotPcapng,
    #[error("byte {at}: {what}")]
    Bad { at: usize, what: String },
}

/// One captured frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Packet<'a> {
    /// Interface id (its index in [`Capture::interfaces`]).
    pub iface: u32,
    /// Wall time, ns since the Unix epoch.
    pub wall_ns: u64,
    /// Simulation time from the comment, ns (`None` when the comment is absent).
    pub sim_ns: Option<i64>,
    pub dir: Option<Direction>,
    pub data: &'a [u8],
}

/// A capture's interfaces (names, in id order) and packets.
#[derive(Debug, Clone, Default)]
pub struct Capture<'a> {
    pub interfaces: Vec<String>,
    pub packets: Vec<Packet<'a>>,
    /// Bytes at the end that do not form a whole block (a torn write), 0 for a closed file.
    pub torn_bytes: usize,
}

fn u16_at(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn u32_at(b: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]])
}

/// The options of a block body from `at`: `(code, value)` until `opt_endofopt`.
fn options(body: &[u8], mut at: usize, base: usize) -> Result<Vec<(u16, &[u8])>, ReadError> {
    let mut out = Vec::new();
    while at + 4 <= body.len() {
        let (code, len) = (u16_at(body, at), u16_at(body, at + 2) as usize);
        if code == 0 {
            break;
        }
        let end = at + 4 + len;
        if end > body.len() {
            return Err(ReadError::Bad {
                at: base + at,
                what: format!("option {code} of {len} bytes overruns its block"),
            });
        }
        out.push((code, &body[at + 4..end]));
        at = end + (4 - len % 4) % 4;
    }
    Ok(out)
}

/// Reads a whole capture.
pub fn read(file: &[u8]) -> Result<Capture<'_>, ReadError> {
    if file.len() < 12 || u32_at(file, 0) != BLOCK_SHB {
        return Err(ReadError::NotPcapng);
    }
    let mut cap = Capture::default();
    let mut at = 0;
    while at < file.len() {
        if file.len() - at < 12 {
            cap.torn_bytes = file.len() - at;
            break;
        }
        let (kind, len) = (u32_at(file, at), u32_at(file, at + 4) as usize);
        if len < 12 || len % 4 != 0 {
            return Err(ReadError::Bad {
                at,
                what: format!("block length {len}"),
            });
        }
        if at + len > file.len() {
            cap.torn_bytes = file.len() - at;
            break;
        }
        if u32_at(file, at + len - 4) as usize != len {
            return Err(ReadError::Bad {
                at,
                what: "trailing block length differs from the leading one".into(),
            });
        }
        let body = &file[at + 8..at + len - 4];
        let bad = |what: &str| ReadError::Bad {
            at,
            what: what.to_string(),
        };
        match kind {
            BLOCK_SHB if body.len() < 16 || u32_at(body, 0) != super::BYTE_ORDER_MAGIC => {
                return Err(bad("section header block: not little-endian"));
            }
            BLOCK_IDB => {
                if body.len() < 8 {
                    return Err(bad("interface description block too short"));
                }
                let name = options(body, 8, at + 8)?
                    .into_iter()
                    .find(|(c, _)| *c == OPT_IF_NAME)
                    .map_or_else(
                        || format!("if{}", cap.interfaces.len()),
                        |(_, v)| String::from_utf8_lossy(v).into_owned(),
                    );
                cap.interfaces.push(name);
            }
            BLOCK_EPB => {
                if body.len() < 20 {
                    return Err(bad("enhanced packet block too short"));
                }
                let iface = u32_at(body, 0);
                if iface as usize >= cap.interfaces.len() {
                    return Err(bad(&format!("packet on undescribed interface {iface}")));
                }
                let wall_ns = (u64::from(u32_at(body, 4)) << 32) | u64::from(u32_at(body, 8));
                let caplen = u32_at(body, 12) as usize;
                let data_end = 20 + caplen;
                if data_end > body.len() {
                    return Err(bad("captured length overruns the block"));
                }
                let mut p = Packet {
                    iface,
                    wall_ns,
                    sim_ns: None,
                    dir: None,
                    data: &body[20..data_end],
                };
                let opts = options(body, data_end + (4 - caplen % 4) % 4, at + 8)?;
                for (code, v) in opts {
                    match code {
                        OPT_EPB_FLAGS if v.len() == 4 => {
                            p.dir = match u32_at(v, 0) & 0b11 {
                                0b01 => Some(Direction::In),
                                0b10 => Some(Direction::Out),
                                _ => None,
                            }
                        }
                        OPT_COMMENT => {
                            p.sim_ns = std::str::from_utf8(v)
                                .ok()
                                .and_then(|s| s.strip_prefix("sim_ns="))
                                .and_then(|s| s.parse().ok());
                        }
                        _ => {}
                    }
                }
                cap.packets.push(p);
            }
            _ => {}
        }
        at += len;
    }
    Ok(cap)
}

#[cfg(test)]
mod tests {
    use super::super::{PcapngWriter, LINKTYPE_IPV4, LINKTYPE_USER0};
    use super::*;

    #[test]
    fn reads_back_what_the_writer_wrote_and_stops_at_a_torn_block() {
        let mut w = PcapngWriter::new(Vec::new(), "test").unwrap();
        w.interface(LINKTYPE_IPV4, "unit-udp").unwrap();
        w.interface(LINKTYPE_USER0, "serial").unwrap();
        w.packet(1, 77, 100_000_000, Direction::In, &[1, 2, 3])
            .unwrap();
        w.packet(0, 78, -5, Direction::Out, &[9; 8]).unwrap();
        let mut file = w.into_inner();
        let c = read(&file).unwrap();
        assert_eq!(c.interfaces, ["unit-udp", "serial"]);
        assert_eq!(c.packets.len(), 2);
        assert_eq!(
            c.packets[0],
            Packet {
                iface: 1,
                wall_ns: 77,
                sim_ns: Some(100_000_000),
                dir: Some(Direction::In),
                data: &[1, 2, 3]
            }
        );
        assert_eq!(c.packets[1].sim_ns, Some(-5));
        assert_eq!(c.packets[1].dir, Some(Direction::Out));
        assert_eq!(c.torn_bytes, 0);
        let whole = file.len();
        file.truncate(whole - 7);
        let c = read(&file).unwrap();
        assert_eq!(c.packets.len(), 1);
        assert!(c.torn_bytes > 0);
        assert_eq!(
            read(b"not a capture at all").err(),
            Some(ReadError::NotPcapng)
        );
    }
}
