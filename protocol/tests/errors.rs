//! Malformed input of every kind returns its typed error (the variant is asserted).
mod common;

use common::golden::UNKNOWN;
use common::hex;
use iadcs_protocol::can::{self, CanFrame, CanId, Endpoint, Role};
use iadcs_protocol::isotp::{self, FlowStatus, Receiver, RxEvent, Sender};
use iadcs_protocol::unit::{Command, DateTime, Message, Op, Response};
use iadcs_protocol::{sim, uart, udp, CommandId, Error, Kind};

fn set_date() -> Message {
    Message::Request(Command::SetDateTime(DateTime {
        seconds: 7,
        millis: 8,
    }))
}

fn udp_frame(m: &Message) -> Vec<u8> {
    let mut b = [0u8; udp::MAX_FRAME];
    let n = udp::encode(m, 1, 2, &mut b).unwrap();
    b[..n].to_vec()
}

fn recrc_udp(f: &mut [u8]) {
    let n = f.len() - 4;
    let c = iadcs_protocol::crc::crc32c(&f[..n]);
    f[n..].copy_from_slice(&c.to_be_bytes());
}

fn uart_frames(bytes: &[u8]) -> Vec<Result<Message, Error>> {
    let mut d: uart::Deframer = uart::Deframer::new();
    bytes
        .iter()
        .filter_map(|&b| d.push(b).map(|r| r.and_then(|f| f.message())))
        .collect()
}

fn uart_raw(raw_body: &[u8]) -> Vec<u8> {
    // flags|group|cmd|payload + CRC, stuffed
    let mut raw = raw_body.to_vec();
    raw.extend(iadcs_protocol::crc::crc16(raw_body).to_be_bytes());
    let mut out = vec![0u8; raw.len() + 8];
    let n = cobs_encode(&raw, &mut out);
    out.truncate(n);
    out
}

fn cobs_encode(src: &[u8], out: &mut [u8]) -> usize {
    // our own tiny COBS (test-only) so the test does not lean on the crate under test
    out[0] = 0;
    let mut code_at = 1;
    let mut o = 2;
    let mut code = 1u8;
    for &b in src {
        if b == 0 {
            out[code_at] = code;
            code_at = o;
            o += 1;
            code = 1;
        } else {
            out[o] = b;
            o += 1;
            code += 1;
            if code == 0xFF {
                out[code_at] = code;
                code_at = o;
                o += 1;
                code = 1;
            }
        }
    }
    out[code_at] = code;
    out[o] = 0;
    o + 1
}

#[test]
fn truncated() {
    let f = udp_frame(&set_date());
    assert!(matches!(
        udp::decode::<Message>(&f[..10]),
        Err(Error::Truncated {
            needed: 20,
            got: 10
        })
    ));
    assert!(matches!(
        udp::decode::<Message>(&f[..f.len() - 1]),
        Err(Error::Truncated { .. })
    ));
    // UART frame shorter than flags+id+CRC
    assert!(matches!(
        uart_frames(&[0, 3, 1, 2, 0])[..],
        [Err(Error::Truncated { needed: 5, got: 2 })]
    ));
    // unit too short; ISO-TP FC shorter than 3 bytes; FF shorter than a whole frame
    assert!(matches!(
        Message::decode_unit(&[0, 0xAA]),
        Err(Error::Truncated { .. })
    ));
    assert!(matches!(
        isotp::parse(&[0x30, 0]),
        Err(Error::Truncated { needed: 3, got: 2 })
    ));
    assert!(matches!(
        isotp::parse(&[0x10, 0x20, 1, 2]),
        Err(Error::Truncated { .. })
    ));
    // a middle CF shorter than the link-layer length
    let mut rx: Receiver<300> = Receiver::new(isotp::Config::CLASSIC);
    rx.on_frame(&[0x10, 20, 1, 2, 3, 4, 5, 6], 0).unwrap();
    assert!(matches!(
        rx.on_frame(&[0x21, 1, 2, 3], 0),
        Err(Error::Truncated { needed: 8, got: 4 })
    ));
}

#[test]
fn bad_crc() {
    let mut f = udp_frame(&set_date());
    f[17] ^= 0x01;
    assert!(matches!(
        udp::decode::<Message>(&f),
        Err(Error::BadCrc { .. })
    ));
    let mut b = [0u8; uart::MAX_WIRE];
    let n = uart::encode(&set_date(), &mut b).unwrap();
    b[4] ^= 0x10;
    assert!(matches!(
        uart_frames(&b[..n])[..],
        [Err(Error::BadCrc { .. })]
    ));
}

#[test]
fn unknown_id() {
    assert_eq!(
        Message::decode(Kind::Request, UNKNOWN, &[]),
        Err(Error::UnknownId(UNKNOWN))
    );
    // simulator control is not part of the unit's set, and vice versa
    let pause = sim::Op::Pause.id();
    assert_eq!(
        Message::decode(Kind::Request, pause, &[]),
        Err(Error::UnknownId(pause))
    );
    let ident = Op::Identify.id();
    assert_eq!(
        sim::Message::decode(Kind::Request, ident, &[]),
        Err(Error::UnknownId(ident))
    );
    // telemetry of a command without data does not exist
    let reset = Op::SoftwareReset.id();
    assert_eq!(
        Message::decode(Kind::Telemetry, reset, &[]),
        Err(Error::UnknownId(reset))
    );
    // via UDP with a valid CRC, via UART, and on CAN
    let mut f = udp_frame(&Message::Request(Command::Identify));
    f[12] = UNKNOWN.group;
    f[13] = UNKNOWN.cmd;
    recrc_udp(&mut f);
    assert_eq!(
        udp::decode::<Message>(&f).map(|x| x.1),
        Err(Error::UnknownId(UNKNOWN))
    );
    assert!(
        matches!(uart_frames(&uart_raw(&[0, 0xAA, 0xFE]))[..], [Err(Error::UnknownId(id))] if id == UNKNOWN)
    );
    let mut unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    let id = CanId::new(Kind::Request, UNKNOWN, can::UNIT_ADDRESS).to_raw();
    let frame = CanFrame::new(id, true, &[]).unwrap();
    assert_eq!(unit.receive(&frame, 0), Err(Error::UnknownId(UNKNOWN)));
    assert_eq!(unit.stats().bad, 1);
}

#[test]
fn bad_length() {
    let id = Op::SetDateTime.id();
    assert_eq!(
        Message::decode(Kind::Request, id, &[0; 5]),
        Err(Error::BadLength {
            id,
            expected: 6,
            got: 5
        })
    );
    assert_eq!(
        Message::decode(Kind::Request, Op::Identify.id(), &[0]),
        Err(Error::BadLength {
            id: Op::Identify.id(),
            expected: 0,
            got: 1
        })
    );
    // UDP datagram longer than its header says: a framing error (never answered), distinct
    // from the payload-length error `BadLength` (answered, ErrorCode::BadLength)
    let mut f = udp_frame(&set_date());
    f.push(0);
    assert_eq!(
        udp::decode::<Message>(&f).map(|x| x.1),
        Err(Error::LengthMismatch {
            expected: 26,
            got: 27
        })
    );
    assert_eq!(
        iadcs_protocol::ErrorReply::for_decode_error(&Error::LengthMismatch {
            expected: 26,
            got: 27
        }),
        None
    );
    // CAN single frame with the wrong DLC
    let cid = CanId::new(Kind::Request, id, can::UNIT_ADDRESS).to_raw();
    let frame = CanFrame::new(cid, true, &[0; 7]).unwrap();
    assert_eq!(
        can::decode_single(&frame).map(|x| x.1),
        Err(Error::BadLength {
            id,
            expected: 6,
            got: 7
        })
    );
    // the unit's error reply for it
    let e = Error::BadLength {
        id,
        expected: 6,
        got: 7,
    };
    let r = iadcs_protocol::ErrorReply::for_decode_error(&e).unwrap();
    assert_eq!(r.code, iadcs_protocol::ErrorCode::BadLength);
    assert_eq!(r.detail, 6);
}

#[test]
fn out_of_range() {
    // undefined enum value (operation-mode start flag 2), NaN and infinity
    let id = Op::ModeDetumbling.id();
    let mut p = hex("01 00000000000003E8 000000000000EE48");
    p[0] = 2;
    assert_eq!(
        Message::decode(Kind::Request, id, &p),
        Err(Error::OutOfRange { offset: 0 })
    );
    let g = Op::HilSetGyro1Rate.id();
    assert_eq!(
        Message::decode(Kind::Request, g, &hex("7FC00000 00000000 00000000")),
        Err(Error::OutOfRange { offset: 0 })
    );
    // the offset is that of the offending element
    assert_eq!(
        Message::decode(Kind::Request, g, &hex("00000000 FF800000 00000000")),
        Err(Error::OutOfRange { offset: 4 })
    );
    assert_eq!(
        Message::decode(Kind::Error, g, &hex("00 0000")),
        Err(Error::OutOfRange { offset: 0 })
    );
    // an enum inside a nested array: ActuatorTm.wheels[1].mode at 5 + 4 = 9
    let mut a = hex(common::golden::ACTUATORTM);
    a[9] = 7;
    assert_eq!(
        Message::decode(Kind::Response, Op::GetActuatorTm.id(), &a),
        Err(Error::OutOfRange { offset: 9 })
    );
    let r = iadcs_protocol::ErrorReply::for_decode_error(&Error::OutOfRange { offset: 9 });
    assert_eq!(
        r,
        Some(iadcs_protocol::ErrorReply::new(
            iadcs_protocol::ErrorCode::OutOfRange,
            9
        ))
    );
}

#[test]
fn bad_kind() {
    // a kind byte above 3 (only the transport-independent form, e.g. over ISO-TP, can carry
    // one: the framings' kind fields are two bits)
    assert_eq!(
        Message::decode_unit(&[4, 0xAA, 0x01]),
        Err(Error::BadKind(4)),
        "kind byte above 3"
    );
    assert_eq!(
        sim::Message::decode_unit(&[0xFF, 0xE0, 0x01]),
        Err(Error::BadKind(0xFF))
    );
    assert_eq!(
        iadcs_protocol::ErrorReply::for_decode_error(&Error::BadKind(4)),
        None
    );
}

#[test]
fn oversize() {
    let mut f = udp_frame(&set_date());
    f[14] = 0x01;
    f[15] = 0x01; // declared 257 bytes
    assert!(matches!(
        udp::decode::<Message>(&f),
        Err(Error::Oversize { len: 257, max: 256 })
    ));
    assert!(matches!(
        udp::decode::<Message>(&[0u8; 400]),
        Err(Error::Oversize { .. })
    ));
    // UART: more bytes than the receive buffer before a delimiter
    let mut d: uart::Deframer<64> = uart::Deframer::new();
    let mut out = Vec::new();
    for b in std::iter::repeat_n(0x11u8, 100).chain([0]) {
        if let Some(r) = d.push(b) {
            out.push(r.map(|_| ()));
        }
    }
    assert_eq!(out, vec![Err(Error::Oversize { len: 65, max: 64 })]);
    // ISO-TP: a first frame announcing more than the buffer answers FC overflow
    let mut rx: Receiver<64> = Receiver::new(isotp::Config::CLASSIC);
    assert_eq!(
        rx.on_frame(&[0x10, 0x80, 1, 2, 3, 4, 5, 6], 0),
        Err(Error::Oversize { len: 128, max: 64 })
    );
    let fc = rx.poll(0).unwrap().unwrap();
    assert_eq!(
        isotp::parse(fc.data()).unwrap(),
        isotp::Pci::FlowControl {
            status: FlowStatus::Overflow,
            block_size: 0,
            st_min: 0
        }
    );
    let mut tx: Sender<64> = Sender::new(isotp::Config::CLASSIC);
    assert_eq!(
        tx.start(&[0; 65], 0),
        Err(Error::Oversize { len: 65, max: 64 })
    );
    // a message that does not fit one frame cannot be sent as a single frame
    let big = Message::Response(Response::GetSensorTm(Default::default()));
    assert!(matches!(
        can::encode_single(&big, 0x30, false, false),
        Err(Error::Oversize { len: 74, max: 8 })
    ));
}

#[test]
fn out_of_order_isotp() {
    let mut rx: Receiver<300> = Receiver::new(isotp::Config::CLASSIC);
    assert_eq!(
        rx.on_frame(&[0x10, 20, 1, 2, 3, 4, 5, 6], 0),
        Ok(RxEvent::InProgress)
    );
    assert_eq!(
        rx.on_frame(&[0x21, 7, 8, 9, 10, 11, 12, 13], 1),
        Ok(RxEvent::InProgress)
    );
    assert_eq!(
        rx.on_frame(&[0x23, 14, 15, 16, 17, 18, 19, 20], 2),
        Err(Error::OutOfOrder {
            expected: 2,
            got: 3
        })
    );
    // the transfer is dropped: the next CF is unexpected
    assert_eq!(
        rx.on_frame(&[0x22, 14, 15, 16, 17, 18, 19, 20], 3),
        Err(Error::UnexpectedFrame(0x22))
    );
}

#[test]
fn isotp_protocol_errors() {
    let cfg = isotp::Config::CLASSIC;
    // CF while idle, FC given to the receiver, invalid PCI types and SF lengths
    let mut rx: Receiver<300> = Receiver::new(cfg);
    assert_eq!(
        rx.on_frame(&[0x21, 1, 2], 0),
        Err(Error::UnexpectedFrame(0x21))
    );
    assert_eq!(
        rx.on_frame(&[0x30, 0, 0], 0),
        Err(Error::UnexpectedFrame(0x30))
    );
    assert_eq!(isotp::parse(&[0x40, 0]), Err(Error::BadPci(0x40)));
    assert_eq!(isotp::parse(&[0x00, 1, 2]), Err(Error::BadPci(0x00)));
    assert_eq!(isotp::parse(&[0x05, 1, 2]), Err(Error::BadPci(0x05)));
    assert_eq!(isotp::parse(&[0x33, 0, 0]), Err(Error::BadPci(0x33)));
    // an FF that announces no more than it carries (6 bytes classic, 62 FD)
    assert_eq!(
        isotp::parse(&[0x10, 6, 1, 2, 3, 4, 5, 6]),
        Err(Error::BadPci(0x10))
    );
    let mut ff = [0u8; 64];
    ff[0] = 0x10;
    ff[1] = 62;
    assert_eq!(isotp::parse(&ff), Err(Error::BadPci(0x10)));
    ff[1] = 63;
    assert!(isotp::parse(&ff).is_ok());
    assert_eq!(
        isotp::parse(&[0x10, 6, 1, 2, 3, 4, 5, 6, 7]),
        Err(Error::Truncated { needed: 8, got: 9 })
    );
    // receiver N_Cr timeout
    rx.on_frame(&[0x10, 20, 1, 2, 3, 4, 5, 6], 0).unwrap();
    assert!(rx.poll(10).unwrap().is_some(), "FC owed");
    assert_eq!(rx.poll(cfg.n_cr_us), Err(Error::Timeout));
    // sender: N_Bs timeout, overflow, wait limit, busy
    let mut tx: Sender<300> = Sender::new(cfg);
    tx.start(&[7; 20], 0).unwrap();
    assert_eq!(tx.start(&[7; 20], 0), Err(Error::Busy));
    assert!(tx.poll(0).unwrap().is_some());
    assert_eq!(tx.poll(cfg.n_bs_us), Err(Error::Timeout));
    tx.start(&[7; 20], 0).unwrap();
    tx.poll(0).unwrap();
    assert_eq!(
        tx.on_flow_control(FlowStatus::Overflow, 0, 0, 1),
        Err(Error::PeerOverflow)
    );
    tx.start(&[7; 20], 0).unwrap();
    tx.poll(0).unwrap();
    for _ in 0..cfg.wft_max {
        tx.on_flow_control(FlowStatus::Wait, 0, 0, 1).unwrap();
    }
    assert_eq!(
        tx.on_flow_control(FlowStatus::Wait, 0, 0, 1),
        Err(Error::WaitLimit)
    );
    assert!(!tx.is_busy());
    // a FC nobody waits for
    assert!(matches!(
        tx.on_flow_control(FlowStatus::ClearToSend, 0, 0, 1),
        Err(Error::UnexpectedFrame(_))
    ));
}

#[test]
fn framing_version_flags() {
    // invalid COBS: a code byte pointing past the end of the frame
    assert!(matches!(
        uart_frames(&[0, 9, 1, 2, 0])[..],
        [Err(Error::Framing)]
    ));
    let mut f = udp_frame(&set_date());
    f[0] = 2;
    recrc_udp(&mut f);
    assert_eq!(
        udp::decode::<Message>(&f).map(|x| x.1),
        Err(Error::BadVersion(2))
    );
    let mut f = udp_frame(&set_date());
    f[1] |= 0x80;
    recrc_udp(&mut f);
    assert_eq!(
        udp::decode::<Message>(&f).map(|x| x.1),
        Err(Error::BadFlags(0x80))
    );
}

#[test]
fn wrong_set() {
    // the unit's port rejects simulator-control frames and vice versa: `WrongSet`, never
    // answered
    let f = udp_frame(&set_date());
    assert_eq!(
        udp::decode::<sim::Message>(&f).map(|x| x.1),
        Err(Error::WrongSet { sim: false })
    );
    let mut b = [0u8; 64];
    let n = udp::encode(&sim::Message::Request(sim::Command::Pause), 0, 0, &mut b).unwrap();
    assert_eq!(
        udp::decode::<Message>(&b[..n]).map(|x| x.1),
        Err(Error::WrongSet { sim: true })
    );
    assert_eq!(
        iadcs_protocol::ErrorReply::for_decode_error(&Error::WrongSet { sim: true }),
        None
    );
}

#[test]
fn uart_bad_flags() {
    assert!(matches!(
        uart_frames(&uart_raw(&[0x40, 0xAA, 0x01]))[..],
        [Err(Error::BadFlags(0x40))]
    ));
}

#[test]
fn can_frame_errors() {
    assert!(matches!(
        CanFrame::new(0x800, false, &[]),
        Err(Error::BadCanFrame(_))
    ));
    assert!(matches!(
        CanFrame::new(1, true, &[0; 9]),
        Err(Error::BadCanFrame(_))
    ));
    assert!(matches!(
        CanFrame::new_fd(1, true, false, &[0; 13]),
        Err(Error::BadCanFrame(_))
    ));
    assert!(matches!(
        CanFrame::from_candump("(1.0) vcan0 18DA30F1#123"),
        Err(Error::BadCanFrame(_))
    ));
    // a request sent to the OBC's endpoint is not for it: ignored, not an error
    let mut obc = Endpoint::new(Role::Obc, can::Config::CLASSIC);
    let f = can::encode_single(&set_date(), can::UNIT_ADDRESS, false, false).unwrap();
    assert_eq!(obc.receive(&f, 0), Ok(None));
    assert_eq!(obc.stats().ignored, 1);
    // the ISO-TP groups are not single-frame ids
    assert_eq!(CanId::from_raw(can::isotp_id(0x30, 0xF1)), None);
    let _ = CommandId::new(0, 0);
}

/// `Err(BufferTooSmall { needed })` for every output buffer shorter than `needed`, and
/// `Ok(needed)` for one of exactly `needed` bytes: `needed` is the least that works.
fn assert_needs(
    what: &str,
    needed: usize,
    mut encode: impl FnMut(&mut [u8]) -> Result<usize, Error>,
) {
    for len in 0..needed {
        let mut b = vec![0u8; len];
        assert_eq!(
            encode(&mut b),
            Err(Error::BufferTooSmall { needed }),
            "{what} into {len} bytes"
        );
    }
    let mut b = vec![0u8; needed];
    assert_eq!(encode(&mut b), Ok(needed), "{what} into {needed} bytes");
}

/// Every encoder that writes into a caller's buffer. CAN and ISO-TP have none: a CAN frame is
/// a value ([`CanFrame`]) and an ISO-TP [`Sender`] copies into its own buffer (too long a
/// message is `Oversize`, see [`oversize`]).
#[test]
fn buffer_too_small() {
    let sensor = Message::Response(Response::GetSensorTm(Default::default()));
    let pause = sim::Message::Request(sim::Command::Pause);
    let step = sim::Message::Request(sim::Command::Step(sim::StepCount { steps: 3 }));
    // payload codec: the payload alone (SetDateTime 6 bytes)
    let dt = DateTime {
        seconds: 7,
        millis: 8,
    };
    assert_needs("DateTime payload", 6, |b| {
        iadcs_protocol::codec::encode(&dt, b)
    });
    // transport-independent unit: kind + ID + payload
    assert_needs("unit SetDateTime", 3 + 6, |b| set_date().encode_unit(b));
    assert_needs("unit Identify", 3, |b| {
        Message::Request(Command::Identify).encode_unit(b)
    });
    assert_needs("unit SensorTm", 3 + 74, |b| sensor.encode_unit(b));
    assert_needs("sim unit Pause", 3, |b| pause.encode_unit(b));
    assert_needs("sim unit Step", 3 + 4, |b| step.encode_unit(b));
    // UDP: 16-byte header + payload + CRC-32C
    assert_needs("UDP SetDateTime", 16 + 6 + 4, |b| {
        udp::encode(&set_date(), 1, 2, b)
    });
    assert_needs("UDP Identify", 16 + 4, |b| {
        udp::encode(&Message::Request(Command::Identify), 1, 2, b)
    });
    assert_needs("UDP SensorTm", 16 + 74 + 4, |b| {
        udp::encode(&sensor, 1, 2, b)
    });
    assert_needs("UDP sim Step", 16 + 4 + 4, |b| udp::encode(&step, 1, 2, b));
    let repr = udp::Repr {
        kind: Kind::Request,
        sim: false,
        seq: 1,
        sim_time_ns: 2,
        id: Op::SetDateTime.id(),
    };
    assert_needs("UDP Repr::emit", 16 + 6 + 4, |b| repr.emit(&[1; 6], b));
    // UART: delimiter + COBS(flags, ID, payload, CRC-16) + delimiter; 11 raw bytes without
    // a zero take one code byte: 14 on the wire (also what wire_len says)
    assert_eq!(uart::wire_len(6), 14);
    assert_needs("UART SetDateTime", 14, |b| uart::encode(&set_date(), b));
    assert_needs("UART Identify", uart::wire_len(0), |b| {
        uart::encode(&Message::Request(Command::Identify), b)
    });
    // (below 254 raw bytes COBS adds exactly one code byte, whatever the zeros)
    assert_needs("UART SensorTm", 74 + 5 + 1 + 2, |b| {
        uart::encode(&sensor, b)
    });
}

/// A message that cannot be encoded fails with its own error in every framing (not
/// `Oversize`, not `BufferTooSmall`, whatever the output buffer): `Telemetry(Ack)` is
/// `UnknownId` (telemetry always carries data), an `Ack` of a command with return data is
/// `BadLength`, an `Ack` of an unknown command `UnknownId`.
#[test]
fn encode_errors_surface_through_every_framing() {
    let no_data = Op::SetDateTime.id();
    let sensor = Op::GetSensorTm.id();
    let unknown = CommandId::new(0xAA, 0xFE);
    let cases = [
        (
            Message::Telemetry(Response::Ack(no_data)),
            Error::UnknownId(no_data),
        ),
        (
            Message::Response(Response::Ack(sensor)),
            Error::BadLength {
                id: sensor,
                expected: 74,
                got: 0,
            },
        ),
        (
            Message::Response(Response::Ack(unknown)),
            Error::UnknownId(unknown),
        ),
    ];
    for (m, e) in cases {
        for len in [0, 2, 512] {
            let mut buf = vec![0u8; len];
            assert_eq!(m.encode_payload(&mut buf), Err(e), "payload of {m:?}");
            assert_eq!(m.encode_unit(&mut buf), Err(e), "unit of {m:?}");
            assert_eq!(udp::encode(&m, 1, 2, &mut buf), Err(e), "UDP {m:?}");
            assert_eq!(uart::encode(&m, &mut buf), Err(e), "UART {m:?}");
        }
        for fd in [false, true] {
            assert_eq!(can::encode_single(&m, 0x30, fd, false), Err(e), "CAN {m:?}");
            let cfg = if fd {
                can::Config::FD
            } else {
                can::Config::CLASSIC
            };
            let mut ep = Endpoint::new(Role::Unit, cfg);
            assert_eq!(ep.send(&m, 0), Err(e), "endpoint {m:?}");
            assert!(!ep.is_sending());
        }
    }
    let status = sim::Op::GetStatus.id();
    let m = sim::Message::Response(sim::Response::Ack(status));
    assert!(matches!(
        udp::encode(&m, 1, 2, &mut [0u8; 64]),
        Err(Error::BadLength { id, got: 0, .. }) if id == status
    ));
}

/// SPEC §3: the UDP checks run in a fixed order, the first failure wins. Each case breaks two
/// things; the earlier step is reported.
#[test]
fn udp_rejection_order() {
    let good = udp_frame(&set_date());
    let dec = |f: &[u8]| udp::decode::<Message>(f).map(|x| x.1);
    // 1 before everything: longer than any frame
    let mut f = good.clone();
    f.resize(300, 0);
    assert_eq!(dec(&f), Err(Error::Oversize { len: 300, max: 276 }));
    // 2: shorter than a header and CRC
    assert_eq!(
        dec(&good[..19]),
        Err(Error::Truncated {
            needed: 20,
            got: 19
        })
    );
    // 3 before 4: n = 257 declared in a 26-byte datagram
    let mut f = good.clone();
    f[14] = 0x01;
    f[15] = 0x01;
    assert_eq!(dec(&f), Err(Error::Oversize { len: 257, max: 256 }));
    // 4: shorter than 20 + n (and so its CRC is wrong too)
    let mut f = good.clone();
    f[15] = 7;
    assert_eq!(
        dec(&f),
        Err(Error::Truncated {
            needed: 27,
            got: 26
        })
    );
    // 5 before 6: longer than 20 + n with a bad CRC
    let mut f = good.clone();
    f.push(0);
    f[20] ^= 1;
    assert_eq!(
        dec(&f),
        Err(Error::LengthMismatch {
            expected: 26,
            got: 27
        })
    );
    // 6 before 7: bad CRC and bad version
    let mut f = good.clone();
    f[0] = 2;
    assert!(matches!(dec(&f), Err(Error::BadCrc { .. })));
    // 7 before 8: bad version and reserved flags, CRC good
    let mut f = good.clone();
    f[0] = 2;
    f[1] |= 0x80;
    recrc_udp(&mut f);
    assert_eq!(dec(&f), Err(Error::BadVersion(2)));
    // 8 before 9: reserved flags on a frame of the other set
    let mut f = good.clone();
    f[1] |= 0x80 | udp::FLAG_SIM;
    recrc_udp(&mut f);
    assert_eq!(dec(&f), Err(Error::BadFlags(0x84)));
    // 9 before the message: the other set, with a payload of the wrong length
    let mut f = good.clone();
    f[1] |= udp::FLAG_SIM;
    recrc_udp(&mut f);
    assert_eq!(dec(&f), Err(Error::WrongSet { sim: true }));
    // framing errors get no reply; message errors do
    for e in [
        Error::Oversize { len: 300, max: 276 },
        Error::Truncated {
            needed: 20,
            got: 19,
        },
        Error::LengthMismatch {
            expected: 26,
            got: 27,
        },
        Error::BadCrc {
            computed: 1,
            received: 2,
        },
        Error::BadVersion(2),
        Error::BadFlags(0x84),
        Error::WrongSet { sim: true },
    ] {
        assert_eq!(
            iadcs_protocol::ErrorReply::for_decode_error(&e),
            None,
            "{e:?}"
        );
    }
}

/// SPEC §4's examples of each UART reason, and §3's message-error example.
#[test]
fn spec_rejection_examples() {
    assert!(matches!(
        uart_frames(&[0, 0x09, 0x01, 0x02, 0])[..],
        [Err(Error::Framing)]
    ));
    assert!(matches!(
        uart_frames(&[0, 0x03, 0x01, 0xAA, 0])[..],
        [Err(Error::Truncated { needed: 5, got: 2 })]
    ));
    assert!(
        uart_frames(&[0, 0]).is_empty(),
        "an empty frame is not counted"
    );
    // udp-1 with n = 5 and one payload byte fewer: a message error, answered BadLength 6
    let mut f = udp_frame(&set_date());
    f.remove(21);
    f[15] = 5;
    recrc_udp(&mut f);
    let e = udp::decode::<Message>(&f).map(|x| x.1).unwrap_err();
    assert_eq!(
        iadcs_protocol::ErrorReply::for_decode_error(&e),
        Some(iadcs_protocol::ErrorReply::new(
            iadcs_protocol::ErrorCode::BadLength,
            6
        ))
    );
}
