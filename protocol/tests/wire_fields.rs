//! The `field` modules and `parse`/`emit` pairs of the framings: each field reads what
//! SPEC.md puts at its bytes (the expected bytes are written out here, from SPEC.md's
//! examples), emit writes exactly what parse reads, and a frame's CRC is checked by
//! `Repr::parse`, not by the length-only `new_checked`.
mod common;

use common::hex;
use iadcs_protocol::can::{self, CanId};
use iadcs_protocol::isotp::{self, field as pci, FlowStatus, Pci};
use iadcs_protocol::{uart, udp, CommandId, Error, Kind};

/// SPEC.md `udp-1`: Request `SetDateTime(1700000000 s, 500 ms)`, sequence 0x0102, time 1 s.
const UDP_1: &str = "01 00 01 02 00 00 00 00 3B 9A CA 00 AA 05 00 06 65 53 F1 00 01 F4 C2 04 DE 51";
/// SPEC.md `uart-1` before stuffing (flags, group, cmd, payload, CRC `E4EA`).
const UART_1_RAW: &str = "00 AA 05 65 53 F1 00 01 F4 E4 EA";

fn set_date_id() -> CommandId {
    CommandId::new(0xAA, 0x05)
}

#[test]
fn udp_fields_read_the_spec_example() {
    let f = hex(UDP_1);
    let p = udp::Packet::new_checked(&f[..]).unwrap();
    assert_eq!(p.version(), 1);
    assert_eq!(p.kind(), Kind::Request);
    assert!(!p.is_sim());
    assert_eq!(p.seq(), 0x0102);
    assert_eq!(p.sim_time_ns(), 1_000_000_000);
    assert_eq!(p.command_id(), set_date_id());
    assert_eq!(p.payload_len(), 6);
    assert_eq!(p.payload(), &hex("65 53 F1 00 01 F4")[..]);
    assert_eq!(p.crc(), 0xC204_DE51);
    assert_eq!(p.computed_crc(), 0xC204_DE51);
    assert_eq!(udp::field::payload(6), 16..22);
    assert_eq!(udp::field::crc(6), 22..26);
    assert_eq!(udp::Repr::frame_len(6), f.len());
}

#[test]
fn udp_emit_mirrors_parse() {
    let f = hex(UDP_1);
    let repr = udp::Repr::parse(&udp::Packet::new_unchecked(&f[..])).unwrap();
    assert_eq!(
        repr,
        udp::Repr {
            kind: Kind::Request,
            sim: false,
            seq: 0x0102,
            sim_time_ns: 1_000_000_000,
            id: set_date_id(),
        }
    );
    let mut out = [0u8; udp::MAX_FRAME];
    let n = repr.emit(&f[16..22], &mut out).unwrap();
    assert_eq!(&out[..n], &f[..]);
    // every kind and the SIM flag survive emit → parse
    for kind in Kind::ALL {
        for sim in [false, true] {
            let r = udp::Repr { kind, sim, ..repr };
            let n = r.emit(&[7; 3], &mut out).unwrap();
            let back = udp::Repr::parse(&udp::Packet::new_unchecked(&out[..n])).unwrap();
            assert_eq!(back, r);
        }
    }
}

#[test]
fn udp_setters_write_the_fields_the_getters_read() {
    let mut b = [0u8; 20 + 2];
    let mut p = udp::Packet::new_unchecked(&mut b[..]);
    p.set_version(1);
    p.set_flags(0x07);
    p.set_seq(0xBEEF);
    p.set_sim_time_ns(0x0102_0304_0506_0708);
    p.set_command_id(CommandId::new(0xE0, 0x04));
    p.set_payload_len(2);
    p.payload_mut().copy_from_slice(&[0xAB, 0xCD]);
    p.fill_crc();
    assert_eq!(p.check_len(), Ok(()));
    assert!(p.is_sim());
    assert_eq!(p.kind(), Kind::Telemetry);
    assert_eq!(p.crc(), p.computed_crc());
    let b = p.into_inner();
    assert_eq!(
        &b[..18],
        &hex("01 07 BE EF 01 02 03 04 05 06 07 08 E0 04 00 02 AB CD")[..]
    );
}

#[test]
fn udp_crc_is_checked_by_parse_not_by_the_length_check() {
    let mut f = hex(UDP_1);
    f[17] ^= 0x01; // a payload bit
                   // the view only checks lengths: its accessors are in bounds, the contents unverified
    let p = udp::Packet::new_checked(&f[..]).unwrap();
    assert_ne!(p.crc(), p.computed_crc());
    assert_eq!(
        udp::Repr::parse(&p),
        Err(Error::BadCrc {
            computed: p.computed_crc(),
            received: 0xC204_DE51
        })
    );
    // parse checks the lengths itself, so an unchecked view of a short buffer is an error
    assert_eq!(
        udp::Repr::parse(&udp::Packet::new_unchecked(&f[..10])),
        Err(Error::Truncated {
            needed: 20,
            got: 10
        })
    );
}

#[test]
fn uart_fields_read_the_spec_example() {
    let raw = hex(UART_1_RAW);
    let f = uart::Frame::new_checked(&raw[..]).unwrap();
    assert_eq!(f.flags(), 0);
    assert_eq!(f.kind(), Kind::Request);
    assert_eq!(f.command_id(), set_date_id());
    assert_eq!(f.payload_len(), 6);
    assert_eq!(f.payload(), &hex("65 53 F1 00 01 F4")[..]);
    assert_eq!(f.crc(), 0xE4EA);
    assert_eq!(f.computed_crc(), 0xE4EA);
    assert_eq!(uart::field::payload(6), 3..9);
    assert_eq!(uart::field::crc(6), 9..11);
    let rf = uart::parse_raw(&raw).unwrap();
    assert_eq!(rf.payload, f.payload());
}

#[test]
fn uart_emit_mirrors_parse() {
    let raw = hex(UART_1_RAW);
    let repr = uart::Repr::parse(&uart::Frame::new_unchecked(&raw[..])).unwrap();
    assert_eq!(
        repr,
        uart::Repr {
            kind: Kind::Request,
            id: set_date_id()
        }
    );
    let mut b = vec![0xEE; raw.len()];
    let mut f = uart::Frame::new_unchecked(&mut b[..]);
    repr.emit(&mut f);
    f.payload_mut().copy_from_slice(&raw[3..9]);
    f.fill_crc();
    assert_eq!(b, raw);
    for kind in Kind::ALL {
        let r = uart::Repr { kind, ..repr };
        let mut b = [0u8; uart::OVERHEAD];
        let mut f = uart::Frame::new_unchecked(&mut b[..]);
        r.emit(&mut f);
        f.fill_crc();
        assert_eq!(uart::Repr::parse(&f), Ok(r));
    }
}

#[test]
fn uart_frame_checks() {
    assert_eq!(
        uart::Frame::new_checked(&[0u8; 4][..]).map(|_| ()),
        Err(Error::Truncated { needed: 5, got: 4 })
    );
    assert_eq!(
        uart::Frame::new_checked(&[0u8; uart::MAX_RAW + 1][..]).map(|_| ()),
        Err(Error::Oversize {
            len: uart::MAX_RAW + 1,
            max: uart::MAX_RAW
        })
    );
    // a bad CRC passes the length check and fails parse; reserved flags fail after the CRC
    let mut raw = hex(UART_1_RAW);
    raw[10] ^= 1;
    let f = uart::Frame::new_checked(&raw[..]).unwrap();
    assert_eq!(
        uart::Repr::parse(&f),
        Err(Error::BadCrc {
            computed: 0xE4EA,
            received: 0xE4EB
        })
    );
    let mut b = hex(UART_1_RAW);
    let mut f = uart::Frame::new_unchecked(&mut b[..]);
    f.set_flags(0x04);
    f.fill_crc();
    assert_eq!(uart::Repr::parse(&f), Err(Error::BadFlags(0x04)));
}

#[test]
fn can_id_fields_are_the_spec_bits() {
    use can::field;
    // SPEC.md can-1: Request SetDateTime, unit 0x30; can-4: its BadLength Error
    let cid = CanId::from_raw(0x0CAA_0530).unwrap();
    assert_eq!(
        cid,
        CanId {
            priority: 3,
            kind: Kind::Request,
            id: set_date_id(),
            node: 0x30
        }
    );
    assert_eq!(cid.to_raw(), 0x0CAA_0530);
    assert_eq!(
        CanId::new(Kind::Error, set_date_id(), 0x30).to_raw(),
        0x0AAA_0530
    );
    assert_eq!(field::get(0x0DAA_3730, field::PRIORITY), 3);
    assert_eq!(field::get(0x0DAA_3730, field::KIND), Kind::Response as u32);
    assert_eq!(field::get(0x0DAA_3730, field::GROUP), 0xAA);
    assert_eq!(field::get(0x0DAA_3730, field::CMD), 0x37);
    assert_eq!(field::get(0x0DAA_3730, field::NODE), 0x30);
    // the fields tile bits 0..29 with no gap or overlap
    let all = [
        field::PRIORITY,
        field::KIND,
        field::GROUP,
        field::CMD,
        field::NODE,
    ];
    let mut covered = 0u32;
    for r in all {
        let bits = field::put(r, u32::MAX);
        assert_eq!(covered & bits, 0, "overlap");
        covered |= bits;
    }
    assert_eq!(covered, can::EFF_MASK);
    // every field value survives to_raw → from_raw; a priority above 7 is cut to 3 bits
    for priority in 0..8 {
        for kind in Kind::ALL {
            let c = CanId {
                priority,
                kind,
                id: CommandId::new(0x36, 0xFE),
                node: 0xA5,
            };
            assert_eq!(CanId::from_raw(c.to_raw()), Some(c));
        }
    }
    let hi = CanId { priority: 9, ..cid };
    assert_eq!(CanId::from_raw(hi.to_raw()).unwrap().priority, 1);
}

#[test]
fn isotp_ids_use_the_same_fields() {
    use can::field;
    let id = can::isotp_id(0x30, 0xF1);
    assert_eq!(id, 0x18DA_30F1);
    assert_eq!(field::get(id, field::PRIORITY), field::ISOTP_PRIORITY);
    assert_eq!(field::get(id, field::GROUP), u32::from(field::PF_PHYSICAL));
    assert_eq!(field::get(id, field::TARGET), 0x30);
    assert_eq!(field::get(id, field::SOURCE), 0xF1);
    assert_eq!(can::isotp_id(0xF1, 0x30), 0x18DA_F130);
    assert_eq!(CanId::from_raw(id), None);
    assert_eq!(CanId::from_raw(id | 0x0001_0000), None, "PF 0xDB");
}

#[test]
fn single_frame_data_lengths() {
    assert_eq!(can::single_data_len(0, false), Some(0));
    assert_eq!(can::single_data_len(8, false), Some(8));
    assert_eq!(can::single_data_len(9, false), None);
    assert_eq!(can::single_data_len(9, true), Some(12));
    assert_eq!(can::single_data_len(28, true), Some(32));
    assert_eq!(can::single_data_len(64, true), Some(64));
    assert_eq!(can::single_data_len(65, true), None);
}

#[test]
fn pci_byte_fields() {
    assert_eq!(pci::pci(pci::TYPE_FF, 0x0D), 0x1D);
    assert_eq!(pci::pci_type(0x2A), pci::TYPE_CF);
    assert_eq!(pci::pci_low(0x2A), 0x0A);
    assert_eq!(pci::ff_dl(0x01, 0x04), 0x104);
    assert_eq!(pci::split_ff_dl(0x104), (0x01, 0x04));
    assert_eq!(pci::next_sn(1), 2);
    assert_eq!(pci::next_sn(15), 0);
}

/// Each PCI form: the bytes SPEC.md gives (or ISO 15765-2's layout), parsed and emitted.
#[test]
fn pci_emit_mirrors_parse() {
    let big: Vec<u8> = (0..62u8).collect();
    let cf1 = hex("00 C1 20 00 00 41 F0");
    let cases: Vec<(Pci<'_>, Vec<u8>)> = vec![
        // SPEC.md isotp-1, frame 1: FF of 0x4D bytes
        (
            Pci::First {
                total: 0x4D,
                data: &[0x01, 0xAA, 0x35, 0x41, 0xA0, 0x00],
            },
            hex("10 4D 01 AA 35 41 A0 00"),
        ),
        // SPEC.md isotp-1, frame 2 (before padding): FC continue, BS 0, STmin 0
        (
            Pci::FlowControl {
                status: FlowStatus::ClearToSend,
                block_size: 0,
                st_min: 0,
            },
            hex("30 00 00"),
        ),
        (
            Pci::FlowControl {
                status: FlowStatus::Overflow,
                block_size: 8,
                st_min: 0xF3,
            },
            hex("32 08 F3"),
        ),
        // SPEC.md isotp-1, frame 3: CF 1
        (
            Pci::Consecutive { sn: 1, data: &cf1 },
            hex("21 00 C1 20 00 00 41 F0"),
        ),
        (Pci::Single(&[0xAA, 0x01, 0x02]), hex("03 AA 01 02")),
        (Pci::Single(&big[..7]), hex("07 00 01 02 03 04 05 06")),
        // FD escape: 00 LL
        (Pci::Single(&big[..8]), hex("00 08 00 01 02 03 04 05 06 07")),
        (Pci::Single(&big), [&[0x00, 62][..], &big].concat()),
        // FF_DL above 4095: 10 00 then 32 bits
        (
            Pci::First {
                total: 5000,
                data: &[9, 8],
            },
            hex("10 00 00 00 13 88 09 08"),
        ),
    ];
    for (p, bytes) in &cases {
        let mut out = [0u8; isotp::MAX_DL];
        let n = p.emit(&mut out).unwrap();
        assert_eq!(&out[..n], &bytes[..], "emit {p:?}");
        // (each FF here is a whole classic frame, the only length an FF may have)
        assert_eq!(isotp::parse(bytes), Ok(*p), "parse {bytes:02X?}");
    }
}

#[test]
fn pci_emit_errors() {
    let mut out = [0u8; isotp::MAX_DL];
    assert_eq!(
        Pci::Single(&[]).emit(&mut out),
        Err(Error::Truncated { needed: 1, got: 0 })
    );
    assert_eq!(
        Pci::Single(&[0; 256]).emit(&mut [0u8; 300]),
        Err(Error::Oversize { len: 256, max: 255 })
    );
    assert_eq!(
        Pci::Single(&[1, 2, 3]).emit(&mut out[..3]),
        Err(Error::BufferTooSmall { needed: 4 })
    );
    assert_eq!(
        Pci::Consecutive {
            sn: 3,
            data: &[0; 64]
        }
        .emit(&mut out),
        Err(Error::BufferTooSmall { needed: 65 })
    );
}
