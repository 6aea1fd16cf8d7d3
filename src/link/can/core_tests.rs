//! Host tests of the CAN link's frame handling (no socket).

use super::*;
use iadcs_protocol::can::{encode_single, Endpoint, Role, OBC_ADDRESS, UNIT_ADDRESS};
use iadcs_protocol::unit::Op;

const N_CR: u64 = 1_000_000;

fn cfg(fd: bool) -> CoreConfig {
    CoreConfig {
        unit: UNIT_ADDRESS,
        obc: OBC_ADDRESS,
        fd,
        isotp: if fd {
            isotp::Config::FD
        } else {
            isotp::Config::CLASSIC
        },
    }
}

fn core(fd: bool) -> CanCore {
    CanCore::new(cfg(fd), Arc::new(Counters::default()))
}

/// The OBC's end, as the flight software would run it.
fn obc(fd: bool) -> Endpoint {
    Endpoint::new(
        Role::Obc,
        if fd {
            can::Config::FD
        } else {
            can::Config::CLASSIC
        },
    )
}

fn frame(line: &str) -> CanFrame {
    CanFrame::from_candump(line).unwrap()
}

/// Every frame the core sends reaches the OBC and every frame the OBC sends reaches the core,
/// until neither has anything to say; returns what the OBC decoded.
fn exchange(core: &mut CanCore, obc: &mut Endpoint, now: u64) -> Vec<Message> {
    let mut got = Vec::new();
    for _ in 0..1000 {
        let mut quiet = true;
        while let Some(f) = core.poll(now) {
            quiet = false;
            if let Some(m) = obc.receive(&f, now).unwrap() {
                got.push(m);
            }
        }
        while let Some(f) = obc.poll(now).unwrap() {
            quiet = false;
            assert_eq!(core.on_frame(&f, now), None);
        }
        if quiet {
            break;
        }
    }
    got
}

#[test]
fn single_frame_requests_of_every_command_are_delivered_classic_and_fd() {
    for fd in [false, true] {
        let mut c = core(fd);
        let mut n = 0;
        for op in Op::ALL {
            let Some(size) = op.payload_size(Kind::Request) else {
                continue;
            };
            if can::single_data_len(size, fd).is_none() {
                continue;
            }
            let msg = Message::sample(Kind::Request, op.id(), 7).unwrap();
            let f = encode_single(&msg, UNIT_ADDRESS, fd, fd).unwrap();
            let m = c.on_frame(&f, 0).expect("delivered");
            assert_eq!(
                (m.kind, m.id, m.source, m.isotp),
                (Kind::Request, op.id(), OBC_ADDRESS, false)
            );
            assert_eq!(m.payload().len(), size, "FD padding removed");
            assert_eq!(m.message().unwrap(), msg);
            n += 1;
        }
        let s = c.stats();
        assert!(n > 10);
        assert_eq!((s.rx_frames, s.rx_requests, s.peers_seen), (n, n, 1));
        assert_eq!(s.rx_malformed() + s.rx_unknown_ids(), 0);
    }
}

#[test]
fn the_spec_single_frame_example_is_a_set_date_time_request() {
    let mut c = core(false);
    let m = c.on_frame(&frame("0CAA0530#6553F10001F4"), 0).unwrap();
    assert_eq!(m.id, Op::SetDateTime.id());
    assert!(matches!(m.message(), Ok(Message::Request(_))));
    assert_eq!(c.stats().rx_bytes, 6);
}

/// Sends `sdu` to the core over ISO-TP as an OBC would (SF, or FF + the core's FC + CFs);
/// returns what the core delivered and whether it answered an FC.
fn send_isotp(c: &mut CanCore, fd: bool, sdu: &[u8], t: u64) -> (Option<RxMessage>, bool) {
    let mut tx = isotp::Sender::<MAX_MESSAGE>::new(cfg(fd).isotp());
    tx.start(sdu, t).unwrap();
    let (_, to_unit) = c.isotp_ids();
    let wrap = |d: &[u8]| {
        if fd {
            CanFrame::new_fd(to_unit, true, true, d).unwrap()
        } else {
            CanFrame::new(to_unit, true, d).unwrap()
        }
    };
    let (mut got, mut fc_seen) = (None, false);
    for _ in 0..100 {
        match tx.poll(t).unwrap() {
            Some(f) => got = c.on_frame(&wrap(f.data()), t).or(got),
            None if !tx.is_busy() => break,
            None => {}
        }
        if let Some(fc) = c.poll(t) {
            assert_eq!(fc.id(), isotp_id(OBC_ADDRESS, UNIT_ADDRESS));
            assert_eq!(fc.is_fd(), fd);
            let Ok(Pci::FlowControl {
                status,
                block_size,
                st_min,
            }) = isotp::parse(fc.data())
            else {
                panic!("not an FC: {fc:?}");
            };
            tx.on_flow_control(status, block_size, st_min, t).unwrap();
            fc_seen = true;
        }
    }
    (got, fc_seen)
}

#[test]
fn an_iso_tp_request_is_reassembled_and_answered_with_flow_control() {
    for fd in [false, true] {
        let mut c = core(fd);
        let msg = Message::sample(Kind::Request, Op::SetDateTime.id(), 3).unwrap();
        let mut unit = [0u8; MAX_MESSAGE];
        let n = msg.encode_unit(&mut unit).unwrap();
        // At its own length: FF + CF on classic (9 bytes), one SF on FD.
        let (m, fc) = send_isotp(&mut c, fd, &unit[..n], 0);
        let m = m.expect("reassembled");
        assert_eq!(fc, !fd);
        assert!(m.isotp);
        assert_eq!((m.source, m.id), (OBC_ADDRESS, Op::SetDateTime.id()));
        assert_eq!(m.message().unwrap(), msg);
        // Padded past one FD frame: a bad length, delivered and counted.
        let (m, fc) = send_isotp(&mut c, fd, &unit[..100], 10);
        assert!(fc);
        assert!(matches!(
            m.unwrap().message(),
            Err(Error::BadLength {
                expected: 6,
                got: 97,
                ..
            })
        ));
        let s = c.stats();
        assert_eq!((s.rx_requests, s.rx_bad_length, s.peers_seen), (2, 1, 1));
    }
}

#[test]
fn responses_go_out_single_or_iso_tp_and_the_obc_decodes_them() {
    for fd in [false, true] {
        let mut c = core(fd);
        let mut o = obc(fd);
        let mut count = 0;
        for op in Op::ALL {
            for kind in [Kind::Response, Kind::Telemetry, Kind::Error] {
                let Ok(msg) = Message::sample(kind, op.id(), 11) else {
                    continue;
                };
                c.start(&msg, None, 0).unwrap();
                assert_eq!(exchange(&mut c, &mut o, 0), vec![msg]);
                assert!(!c.is_sending());
                count += 1;
            }
        }
        let s = c.stats();
        assert_eq!(s.tx_messages, count);
        assert_eq!(s.tx_isotp_timeouts + s.tx_isotp_aborted, 0);
    }
}

#[test]
fn the_spec_iso_tp_example_goes_out_frame_for_frame() {
    // SPEC §5.2 isotp-1: Response GetSensorTm on classic CAN: FF, the OBC's FC, 11 CFs.
    let spec = include_str!("../../../protocol/SPEC.md");
    let wire: Vec<CanFrame> = spec
        .lines()
        .filter_map(|l| l.strip_prefix("isotp-1 "))
        .map(frame)
        .filter(|f| f.id() == 0x18DA_F130)
        .collect();
    assert_eq!(wire.len(), 12);
    // The message, decoded from the example's own frames by the OBC's endpoint.
    let mut o = obc(false);
    let msg = wire
        .iter()
        .fold(None, |got, f| o.receive(f, 0).unwrap().or(got));
    let mut c = core(false);
    c.start(&msg.expect("the example decodes"), None, 0)
        .unwrap();
    assert_eq!(c.poll(0).as_ref(), Some(&wire[0]));
    assert_eq!(c.poll(0), None, "waits for the FC");
    c.on_frame(&frame("18DA30F1#300000CCCCCCCCCC"), 5);
    let cfs: Vec<CanFrame> = std::iter::from_fn(|| c.poll(5)).collect();
    assert_eq!(cfs, wire[1..]);
}

#[test]
fn the_peers_flow_control_is_honoured_block_size_st_min_and_n_bs() {
    let mut c = core(false);
    let msg = Message::sample(Kind::Response, Op::GetSensorTm.id(), 1).unwrap();
    c.start(&msg, None, 0).unwrap();
    assert_eq!(c.poll(0).unwrap().data()[0] >> 4, 1, "FF");
    // BS 2, STmin 5 ms.
    c.on_frame(&frame("18DA30F1#300205CCCCCCCCCC"), 100);
    assert!(c.poll(100).is_some());
    assert_eq!(c.poll(100), None, "STmin");
    assert_eq!(c.next_deadline(), Some(5_100));
    assert!(c.poll(5_100).is_some());
    assert_eq!(c.poll(1_000_000), None, "block done: waits for the next FC");
    // No FC within N_Bs (1 s after the block): dropped and counted.
    assert_eq!(c.poll(5_100 + 1_000_000), None);
    assert_eq!(c.stats().tx_isotp_timeouts, 1);
    assert!(!c.is_sending());
    // A peer overflow ends a transfer.
    c.start(&msg, None, 0).unwrap();
    c.poll(0);
    c.on_frame(&frame("18DA30F1#320000CCCCCCCCCC"), 1);
    assert!(!c.is_sending());
    assert_eq!(c.stats().tx_isotp_aborted, 1);
}

#[test]
fn iso_tp_sequence_errors_and_timeouts_are_counted() {
    let mut c = core(false);
    // FF of 20 bytes, then a CF with SN 2 instead of 1.
    c.on_frame(&frame("18DA30F1#1014000000000000"), 0);
    assert!(c.poll(0).is_some(), "FC");
    assert_eq!(c.on_frame(&frame("18DA30F1#2200000000000000"), 1), None);
    assert_eq!(c.stats().rx_isotp_sequence, 1);
    // A new FF and silence: N_Cr expires.
    c.on_frame(&frame("18DA30F1#1014000000000000"), 10);
    assert!(c.poll(10).is_some());
    assert_eq!(c.next_deadline(), Some(10 + N_CR));
    assert_eq!(c.poll(10 + N_CR), None);
    assert_eq!(c.stats().rx_isotp_timeouts, 1);
    // A CF while idle, a bad PCI, an FF announcing more than a message (FC overflow).
    c.on_frame(&frame("18DA30F1#2100000000000000"), 20);
    c.on_frame(&frame("18DA30F1#F000000000000000"), 20);
    c.on_frame(&frame("18DA30F1#1FFF000000000000"), 20);
    assert_eq!(c.poll(20).map(|f| f.data()[0]), Some(0x32));
    assert_eq!(c.stats().rx_isotp_malformed, 3);
    // A reassembled SDU that is not a request: a Response, kind bits > 3, too short.
    for sdu in ["18DA30F1#0301AA05", "18DA30F1#0307AA05", "18DA30F1#0100"] {
        assert_eq!(c.on_frame(&frame(sdu), 30), None);
    }
    assert_eq!(c.stats().rx_bad_unit, 3);
    assert_eq!(c.stats().rx_requests, 0);
}

#[test]
fn frames_not_for_the_unit_and_bad_requests_are_counted_by_kind() {
    let mut c = core(false);
    let unknown = CanId::new(Kind::Request, CommandId::new(0x77, 0x01), UNIT_ADDRESS).to_raw();
    let m = c
        .on_frame(&CanFrame::new(unknown, true, &[1, 2]).unwrap(), 0)
        .unwrap();
    assert!(matches!(m.message(), Err(Error::UnknownId(_))));
    // SetDateTime with 5 bytes instead of 6 (SPEC can-4 answers it with BadLength).
    let m = c.on_frame(&frame("0CAA0530#6553F10001"), 0).unwrap();
    assert!(matches!(
        m.message(),
        Err(Error::BadLength {
            expected: 6,
            got: 5,
            ..
        })
    ));
    let not_for_unit = [
        "123#00",                // 11-bit
        "0CAA0531#6553F10001F4", // another node
        "0DAA0530#00",           // a Response under the unit's node (our own direction)
        "18DB30F1#0100",         // functional addressing
        "18DAF130#0100",         // ISO-TP to the OBC
        "18DA31F1#0100",         // ISO-TP to another node
        "1CDA30F1#0100",         // the unit's channel at another priority
    ];
    for l in not_for_unit {
        assert_eq!(c.on_frame(&frame(l), 0), None, "{l}");
    }
    assert_eq!(c.on_frame(&frame("18DA3022#0100"), 0), None);
    let fd_frame = CanFrame::new_fd(0x0CAA_3530, true, true, &[]).unwrap();
    assert_eq!(c.on_frame(&fd_frame, 0), None);
    let s = c.stats();
    assert_eq!(s.rx_requests, 2);
    assert_eq!((s.rx_unknown_command, s.rx_bad_length), (1, 1));
    assert_eq!(s.rx_not_for_unit, not_for_unit.len() as u64);
    assert_eq!(s.rx_other_peer, 1);
    assert_eq!(s.rx_wrong_format, 1);
    assert_eq!(s.peers_seen, 2, "the OBC and 0x22");
    assert_eq!(s.rx_unknown_ids(), not_for_unit.len() as u64 + 2);
    assert_eq!(s.rx_frames, not_for_unit.len() as u64 + 4);
}

#[test]
fn junk_never_panics_and_a_valid_request_still_gets_through() {
    // Random ids (biased towards the unit's), lengths, data, formats: a deterministic LCG.
    let mut x: u64 = 0x2545_F491_4F6C_DD1D;
    let mut next = || {
        x = x
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (x >> 33) as u32
    };
    for fd in [false, true] {
        let mut c = core(fd);
        let mut frames = 0;
        for i in 0..200_000u64 {
            let r = next();
            let id = match r % 4 {
                0 => 0x18DA_30F1,
                1 => (next() & 0x1FFF_FF00) | 0x30,
                _ => next() & 0x1FFF_FFFF,
            };
            let mut data = [0u8; 64];
            for b in data.iter_mut() {
                *b = next() as u8;
            }
            let f = if fd && r & 0x10 != 0 {
                let n = isotp::fd_padlen((next() % 65) as usize);
                CanFrame::new_fd(id, true, r & 0x20 != 0, &data[..n])
            } else {
                CanFrame::new(
                    id & if r & 0x40 != 0 { 0x7FF } else { 0x1FFF_FFFF },
                    r & 0x40 == 0,
                    &data[..(next() % 9) as usize],
                )
            }
            .unwrap();
            c.on_frame(&f, i);
            frames += 1;
            while c.poll(i).is_some() {}
        }
        let s = c.stats();
        assert_eq!(s.rx_frames, frames);
        assert!(s.rx_not_for_unit > 0 && s.rx_isotp_malformed > 0 && s.rx_requests > 0);
        // After all that, a valid request is delivered.
        let msg = Message::sample(Kind::Request, Op::GetSensorTm.id(), 0).unwrap();
        let m = c.on_frame(
            &encode_single(&msg, UNIT_ADDRESS, fd, fd).unwrap(),
            300_000_000,
        );
        assert_eq!(m.unwrap().message().unwrap(), msg);
    }
}

#[test]
fn wire_length_and_the_bit_error_mask_cover_every_data_byte() {
    let sensor = Message::sample(Kind::Response, Op::GetSensorTm.id(), 1).unwrap();
    // SPEC §5.2: FF + 11 CFs of 8 bytes classic; a 64-byte FF and one 16-byte CF on FD.
    assert_eq!(wire_data_len(&sensor, &cfg(false)), Ok(96));
    assert_eq!(wire_data_len(&sensor, &cfg(true)), Ok(80));
    for fd in [false, true] {
        for op in Op::ALL {
            for kind in [Kind::Response, Kind::Telemetry, Kind::Error] {
                if let Ok(m) = Message::sample(kind, op.id(), 0) {
                    let n = wire_data_len(&m, &cfg(fd)).unwrap();
                    assert!(n <= MAX_WIRE_DATA, "{m:?}: {n}");
                }
            }
        }
    }
    // A mask with the first and the last bit set flips exactly those on the wire.
    let mut c = core(false);
    let mut mask = Mask::zero(96);
    mask.bytes_mut()[0] = 0x80;
    mask.bytes_mut()[95] = 0x01;
    c.start(&sensor, Some(mask), 0).unwrap();
    let mut clean = core(false);
    clean.start(&sensor, None, 0).unwrap();
    let mut frames = Vec::new();
    for core in [&mut c, &mut clean] {
        let mut v = vec![core.poll(0).unwrap()];
        core.on_frame(&frame("18DA30F1#300000CCCCCCCCCC"), 0);
        while let Some(f) = core.poll(0) {
            v.push(f);
        }
        frames.push(v);
    }
    let bytes = |v: &Vec<CanFrame>| v.iter().flat_map(|f| f.data().to_vec()).collect::<Vec<_>>();
    let (a, b) = (bytes(&frames[0]), bytes(&frames[1]));
    assert_eq!(a.len(), 96);
    let diff: Vec<_> = a
        .iter()
        .zip(&b)
        .enumerate()
        .filter(|(_, (x, y))| x != y)
        .map(|(i, (x, y))| (i, x ^ y))
        .collect();
    assert_eq!(diff, vec![(0, 0x80), (95, 0x01)]);
    // A single frame too.
    let ack = Message::sample(Kind::Error, Op::SetDateTime.id(), 0).unwrap();
    let mut m = Mask::zero(wire_data_len(&ack, &cfg(false)).unwrap());
    m.bytes_mut()[0] = 0xFF;
    let mut c = core(false);
    c.start(&ack, Some(m), 0).unwrap();
    let f = c.poll(0).unwrap();
    let clean = encode_single(&ack, UNIT_ADDRESS, false, false).unwrap();
    assert_eq!(f.id(), clean.id());
    assert_eq!(f.data()[0], clean.data()[0] ^ 0xFF);
    assert_eq!(f.data()[1..], clean.data()[1..]);
}

#[test]
fn reset_drops_transfers_and_requests_are_never_sent() {
    let mut c = core(false);
    let req = Message::sample(Kind::Request, Op::GetSensorTm.id(), 0).unwrap();
    assert_eq!(c.start(&req, None, 0), Err(Error::BadFlags(0)));
    let msg = Message::sample(Kind::Response, Op::GetSensorTm.id(), 1).unwrap();
    c.start(&msg, None, 0).unwrap();
    assert_eq!(c.start(&msg, None, 0), Err(Error::Busy));
    c.poll(0);
    c.reset();
    assert!(!c.is_sending());
    assert_eq!(c.stats().tx_dropped_down, 1);
    c.start(&msg, None, 0).unwrap();
}
