//! CAN mapping and ISO-TP frame layouts as Linux `can-isotp` sends and expects them
//! (hand-written from SPEC.md §CAN).
mod common;

use common::golden::{sensor_tm, SENSORTM};
use common::hex;
use iadcs_protocol::can::{self, CanFrame, CanId, Endpoint, Role};
use iadcs_protocol::unit::{Command, DateTime, Message, Op, Response};
use iadcs_protocol::{Error, Kind};

fn drain(ep: &mut Endpoint, t: u64) -> Vec<CanFrame> {
    let mut v = Vec::new();
    while let Some(f) = ep.poll(t).unwrap() {
        v.push(f);
    }
    v
}

#[test]
fn ids() {
    let id = CanId::new(Kind::Request, Op::GetSensorTm.id(), 0x30);
    assert_eq!(id.to_raw(), 0x0CAA_3530);
    assert_eq!(CanId::from_raw(0x0CAA_3530), Some(id));
    assert_eq!(
        CanId::new(Kind::Error, Op::SetDateTime.id(), 0x30).to_raw(),
        0x0AAA_0530
    );
    assert_eq!(
        CanId::new(Kind::Telemetry, Op::GetSpeedAllRws.id(), 0x30).to_raw(),
        0x17AA_8A30
    );
    assert_eq!(
        CanId::new(Kind::Response, Op::GetSpeedAllRws.id(), 0x30).to_raw(),
        0x0DAA_8A30
    );
    let unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    assert_eq!(unit.isotp_ids(), (0x18DA_F130, 0x18DA_30F1));
    let obc = Endpoint::new(Role::Obc, can::Config::CLASSIC);
    assert_eq!(obc.isotp_ids(), (0x18DA_30F1, 0x18DA_F130));
}

#[test]
fn single_frames() {
    let m = Message::Request(Command::SetDateTime(DateTime {
        seconds: 1_700_000_000,
        millis: 500,
    }));
    let f = can::encode_single(&m, 0x30, false, false).unwrap();
    assert_eq!(
        (f.id(), f.is_extended(), f.data()),
        (0x0CAA_0530, true, &hex("6553F100 01F4")[..])
    );
    assert_eq!(can::decode_single(&f).unwrap().1, m);
    // CAN FD: the 28-byte attitude telemetry is one 32-byte frame, padded with 0xCC
    let a = Message::Response(Response::GetAttitudeTm(common::golden::attitude_tm()));
    let f = can::encode_single(&a, 0x30, true, true).unwrap();
    let mut want = hex(common::golden::ATTITUDETM);
    want.extend([0xCC; 4]);
    assert_eq!(
        (f.id(), f.is_fd(), f.is_brs(), f.data()),
        (0x0DAA_3730, true, true, &want[..])
    );
    assert_eq!(can::decode_single(&f).unwrap().1, a);
}

#[test]
fn sensor_telemetry_over_classic_isotp_matches_linux_layout() {
    let mut unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    let mut obc = Endpoint::new(Role::Obc, can::Config::CLASSIC);
    let m = Message::Response(Response::GetSensorTm(sensor_tm()));
    unit.send(&m, 0).unwrap();
    let ff = drain(&mut unit, 0);
    assert_eq!(ff.len(), 1, "only the FF before the FC");
    assert_eq!(ff[0].id(), 0x18DA_F130);
    // FF_DL = 3 + 74 = 77 = 0x4D; then kind 01, ID AA 35, first 3 payload bytes
    assert_eq!(ff[0].data(), &hex("10 4D 01 AA 35 41 A0 00")[..]);
    assert_eq!(obc.receive(&ff[0], 0), Ok(None));
    let fc = drain(&mut obc, 0);
    assert_eq!(
        (fc[0].id(), fc[0].data()),
        (0x18DA_30F1, &hex("30 00 00 CC CC CC CC CC")[..])
    );
    unit.receive(&fc[0], 0).unwrap();
    let cfs = drain(&mut unit, 0);
    assert_eq!(cfs.len(), 11);
    let payload = hex(SENSORTM);
    assert_eq!(cfs[0].data()[0], 0x21);
    assert_eq!(&cfs[0].data()[1..], &payload[3..10]);
    assert_eq!(cfs[10].data(), &hex("2B 00 CC CC CC CC CC CC")[..]);
    let mut got = None;
    for f in &cfs {
        if let Some(x) = obc.receive(f, 0).unwrap() {
            got = Some(x);
        }
    }
    assert_eq!(got, Some(m));
}

#[test]
fn sensor_telemetry_over_fd_isotp() {
    let mut unit = Endpoint::new(Role::Unit, can::Config::FD);
    let mut obc = Endpoint::new(Role::Obc, can::Config::FD);
    let m = Message::Response(Response::GetSensorTm(sensor_tm()));
    unit.send(&m, 0).unwrap();
    let ff = drain(&mut unit, 0);
    let payload = hex(SENSORTM);
    assert_eq!((ff[0].is_fd(), ff[0].data().len()), (true, 64));
    assert_eq!(&ff[0].data()[..5], &hex("10 4D 01 AA 35")[..]);
    assert_eq!(&ff[0].data()[5..], &payload[..59]);
    obc.receive(&ff[0], 0).unwrap();
    let fc = drain(&mut obc, 0);
    unit.receive(&fc[0], 0).unwrap();
    let cf = drain(&mut unit, 0);
    // 77 - 62 = 15 bytes left: one CF of exactly 16 bytes, no padding
    assert_eq!(cf.len(), 1);
    assert_eq!(cf[0].data()[0], 0x21);
    assert_eq!(&cf[0].data()[1..], &payload[59..]);
    assert_eq!(obc.receive(&cf[0], 0).unwrap(), Some(m));
}

#[test]
fn accepts_unpadded_linux_frames() {
    // isotpsend without -p: SF of the Identify request (00 AA 01) at its content length
    let mut unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    let f = CanFrame::new(0x18DA_30F1, true, &hex("03 00 AA 01")).unwrap();
    assert_eq!(
        unit.receive(&f, 0),
        Ok(Some(Message::Request(Command::Identify)))
    );
    // a 3-byte FC (the kernel's FC without tx padding) releases our CFs
    let m = Message::Response(Response::GetSensorTm(sensor_tm()));
    unit.send(&m, 0).unwrap();
    drain(&mut unit, 0);
    unit.receive(&CanFrame::new(0x18DA_30F1, true, &[0x30, 0, 0]).unwrap(), 1)
        .unwrap();
    assert_eq!(drain(&mut unit, 1).len(), 11);
    // CAN FD: an escape SF (00 len) of 9 bytes in a 12-byte frame
    let mut unit = Endpoint::new(Role::Unit, can::Config::FD);
    let mut d = hex("00 09 00 AA 05 6553F100 01F4");
    d.push(0xCC);
    let f = CanFrame::new_fd(0x18DA_30F1, true, false, &d).unwrap();
    let want = Message::Request(Command::SetDateTime(DateTime {
        seconds: 1_700_000_000,
        millis: 500,
    }));
    assert_eq!(unit.receive(&f, 0), Ok(Some(want)));
    // a classic frame on an FD channel is not for it (Linux keeps the MTUs apart)
    let f = CanFrame::new(0x18DA_30F1, true, &hex("03 00 AA 01")).unwrap();
    assert_eq!(unit.receive(&f, 0), Ok(None));
}

#[test]
fn candump_lines() {
    let f = CanFrame::new(0x0CAA_0530, true, &hex("6553F100 01F4")).unwrap();
    let line = f.candump("vcan0", 1_700_000_000_000_500).to_string();
    assert_eq!(line, "(1700000000.000500) vcan0 0CAA0530#6553F10001F4");
    assert_eq!(CanFrame::from_candump(&line).unwrap(), f);
    let fd = CanFrame::new_fd(0x0DAA_3730, true, true, &[0xAB; 12]).unwrap();
    let line = fd.candump("vcan0", 5).to_string();
    assert_eq!(line, "(0.000005) vcan0 0DAA3730##1ABABABABABABABABABABABAB");
    assert_eq!(CanFrame::from_candump(&line).unwrap(), fd);
    let std = CanFrame::new(0x123, false, &[1, 2]).unwrap();
    assert_eq!(
        std.candump("can0", 0).to_string(),
        "(0.000000) can0 123#0102"
    );
}

#[test]
fn flood_of_foreign_frames_is_counted_and_valid_frames_still_decode() {
    // what `cangen` does on the VM's vcan0: random ids, lengths and data
    let mut unit = Endpoint::new(Role::Unit, can::Config::CLASSIC);
    let mut x = 0x1234_5678u32;
    let mut rnd = move || {
        x ^= x << 13;
        x ^= x >> 17;
        x ^= x << 5;
        x
    };
    let good =
        can::encode_single(&Message::Request(Command::GetSensorTm), 0x30, false, false).unwrap();
    let mut decoded = 0;
    for i in 0..20_000u64 {
        let ext = rnd() & 1 == 0;
        let id = if ext {
            rnd() & can::EFF_MASK
        } else {
            rnd() & can::SFF_MASK
        };
        let len = (rnd() % 9) as usize;
        let data: Vec<u8> = (0..len).map(|_| rnd() as u8).collect();
        let _ = unit.receive(&CanFrame::new(id, ext, &data).unwrap(), i);
        if i % 100 == 0
            && unit.receive(&good, i) == Ok(Some(Message::Request(Command::GetSensorTm)))
        {
            decoded += 1;
        }
    }
    assert_eq!(decoded, 200);
    let s = unit.stats();
    assert_eq!(s.ignored + s.bad + s.messages, 20_200);
    assert_eq!(s.messages, 200);
}

#[test]
fn every_single_frame_message_goes_through_the_endpoints() {
    for fd in [false, true] {
        let cfg = if fd {
            can::Config::FD
        } else {
            can::Config::CLASSIC
        };
        let mut n = 0;
        for (i, (kind, id)) in can::single_frame_messages(fd).enumerate() {
            let m = Message::sample(kind, id, i as u32).unwrap();
            let (mut from, mut to) = (
                Endpoint::new(Role::Obc, cfg),
                Endpoint::new(Role::Unit, cfg),
            );
            if kind != Kind::Request {
                std::mem::swap(&mut from, &mut to);
            }
            from.send(&m, 0).unwrap();
            let f = from.poll(0).unwrap().unwrap();
            assert!(from.poll(0).unwrap().is_none(), "one frame");
            assert_ne!(f.id() >> 16 & 0xFF, 0xDA, "not ISO-TP");
            assert_eq!(to.receive(&f, 0), Ok(Some(m)));
            n += 1;
        }
        if !fd {
            assert_eq!(n, common::gen::dbc_messages().len(), "the DBC's messages");
        }
    }
}

#[test]
fn isotp_timeouts_are_counted() {
    let cfg = can::Config::CLASSIC;
    let (n_cr, n_bs) = (cfg.isotp.n_cr_us, cfg.isotp.n_bs_us);
    // The OBC sends the first frame of a 20-byte request, then vanishes: the unit's
    // reassembly times out N_Cr after the FF, once.
    let mut unit = Endpoint::new(Role::Unit, cfg);
    let ff = CanFrame::new(0x18DA_30F1, true, &hex("10 14 00 AA 81 01 02 03")).unwrap();
    assert_eq!(unit.receive(&ff, 1_000), Ok(None));
    assert_eq!(drain(&mut unit, 1_000).len(), 1, "the FC");
    assert_eq!(unit.next_deadline(), Some(1_000 + n_cr));
    assert_eq!(unit.poll(1_000 + n_cr - 1), Ok(None));
    assert_eq!(unit.stats().rx_timeouts, 0);
    assert_eq!(unit.poll(1_000 + n_cr), Err(Error::Timeout));
    assert_eq!(
        unit.stats(),
        can::Stats {
            rx_timeouts: 1,
            ..Default::default()
        }
    );
    assert_eq!(unit.poll(1_000 + n_cr + 1), Ok(None));
    assert_eq!(unit.next_deadline(), None);
    assert_eq!(unit.stats().rx_timeouts, 1, "counted once");

    // The unit sends a multi-frame response and no flow control comes: the transmission
    // times out N_Bs after the FF went out, once, and the endpoint can send again.
    let m = Message::Response(Response::GetSensorTm(sensor_tm()));
    unit.send(&m, 5_000).unwrap();
    assert_eq!(drain(&mut unit, 5_000).len(), 1, "the FF");
    assert_eq!(unit.poll(5_000 + n_bs - 1), Ok(None));
    assert_eq!(unit.poll(5_000 + n_bs), Err(Error::Timeout));
    assert_eq!(
        unit.stats(),
        can::Stats {
            rx_timeouts: 1,
            tx_timeouts: 1,
            ..Default::default()
        }
    );
    assert!(!unit.is_sending());
    assert_eq!(unit.poll(5_000 + n_bs + 1), Ok(None));
    unit.send(&m, 6_000_000).unwrap();
    assert_eq!(drain(&mut unit, 6_000_000).len(), 1, "a new FF");
    assert_eq!(unit.stats().tx_timeouts, 1, "counted once");
}

/// SPEC §5.2: a flow-control frame is accepted at any length ≥ 3 with any padding (Linux
/// pads FC frames to 8 bytes with `CAN_ISOTP_TX_PADDING`; python `can-isotp` without
/// `tx_padding` sends 3), on classic CAN and FD; ours is 8 bytes padded with 0xCC.
#[test]
fn flow_control_of_any_length_from_three_is_accepted() {
    let m = Message::Response(Response::GetSensorTm(sensor_tm()));
    let fcs: [&[u8]; 6] = [
        &[0x30, 0, 0],
        &[0x30, 0, 0, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC],
        &[0x30, 0, 0, 0x00, 0x00, 0x00, 0x00, 0x00],
        &[0x30, 0, 0, 0xAA, 0x55],
        &[0x30, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
        &[
            0x30, 0, 0, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC,
            0xCC,
        ],
    ];
    for (cfg, fd) in [(can::Config::CLASSIC, false), (can::Config::FD, true)] {
        for fc in fcs {
            if !fd && fc.len() > 8 {
                continue;
            }
            let mut unit = Endpoint::new(Role::Unit, cfg);
            unit.send(&m, 0).unwrap();
            let ff = drain(&mut unit, 0);
            assert_eq!(ff.len(), 1, "only the FF before the FC");
            let (_, rx) = unit.isotp_ids();
            let frame = if fd {
                CanFrame::new_fd(rx, true, true, fc).unwrap()
            } else {
                CanFrame::new(rx, true, fc).unwrap()
            };
            assert_eq!(unit.receive(&frame, 1), Ok(None), "FC {fc:02X?} (fd {fd})");
            let cfs = drain(&mut unit, 1);
            assert!(!cfs.is_empty(), "CFs after FC {fc:02X?} (fd {fd})");
            assert!(!unit.is_sending());
            assert_eq!(unit.stats().bad, 0);
        }
        // shorter than 3 bytes: not a flow control
        let mut unit = Endpoint::new(Role::Unit, cfg);
        unit.send(&m, 0).unwrap();
        drain(&mut unit, 0);
        let (_, rx) = unit.isotp_ids();
        let short = if fd {
            CanFrame::new_fd(rx, true, true, &[0x30, 0]).unwrap()
        } else {
            CanFrame::new(rx, true, &[0x30, 0]).unwrap()
        };
        assert!(unit.receive(&short, 1).is_err());
        assert!(drain(&mut unit, 1).is_empty(), "no CF without a valid FC");
    }
    // ours: 8 bytes padded with 0xCC, classic and FD alike (as the kernel's)
    for cfg in [can::Config::CLASSIC, can::Config::FD] {
        let mut unit = Endpoint::new(Role::Unit, cfg);
        let mut obc = Endpoint::new(Role::Obc, cfg);
        unit.send(&m, 0).unwrap();
        for f in drain(&mut unit, 0) {
            obc.receive(&f, 0).unwrap();
        }
        let fc = drain(&mut obc, 0);
        assert_eq!(fc.len(), 1);
        assert_eq!(fc[0].data(), &[0x30, 0, 0, 0xCC, 0xCC, 0xCC, 0xCC, 0xCC]);
    }
}
