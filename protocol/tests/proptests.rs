//! Property tests: every message round-trips through every framing; corruption is detected
//! and never panics; the UART receiver resynchronises; ISO-TP reassembles any length with any
//! flow-control parameters.
mod common;

use iadcs_protocol::can::{self, Endpoint, Role};
use iadcs_protocol::isotp::{self, FlowStatus, Receiver, RxEvent, Sender};
use iadcs_protocol::layout::{for_each_leaf, Shape, Ty};
use iadcs_protocol::{sim, uart, udp, unit, ErrorReply, Kind};
use proptest::prelude::*;

/// Random bytes made valid for `ty`: enum bytes mapped onto defined values, non-finite floats
/// made finite. Covers the whole valid domain of every field.
fn fixup(ty: &Ty, bytes: &mut [u8]) {
    for_each_leaf(ty, &mut |l| {
        if let Some(values) = l.values {
            bytes[l.offset] = values[bytes[l.offset] as usize % values.len()].0;
        } else if l.prim == iadcs_protocol::layout::Prim::F32
            && bytes[l.offset] & 0x7F == 0x7F
            && bytes[l.offset + 1] & 0x80 != 0
        {
            bytes[l.offset] &= 0xBF; // clear the exponent's top bit: finite
        }
    });
}

fn arb_payload(ty: Ty) -> impl Strategy<Value = Vec<u8>> {
    proptest::collection::vec(any::<u8>(), ty.size()).prop_map(move |mut b| {
        if !matches!(ty.shape, Shape::Prim(_)) || ty.count > 0 {
            fixup(&ty, &mut b);
        }
        b
    })
}

fn ty_of(op: unit::Op, kind: Kind) -> Ty {
    match kind {
        Kind::Request => op.request(),
        Kind::Error => <ErrorReply as iadcs_protocol::layout::Wire>::TY,
        Kind::Response | Kind::Telemetry => op.response(),
    }
}

fn arb_unit_message() -> impl Strategy<Value = unit::Message> {
    let pairs: Vec<(unit::Op, Kind)> = unit::Op::ALL
        .iter()
        .flat_map(|&op| {
            Kind::ALL
                .into_iter()
                .filter(move |&k| op.payload_size(k).is_some())
                .map(move |k| (op, k))
        })
        .collect();
    proptest::sample::select(pairs).prop_flat_map(|(op, kind)| {
        arb_payload(ty_of(op, kind))
            .prop_map(move |p| unit::Message::decode(kind, op.id(), &p).expect("valid payload"))
    })
}

fn arb_sim_message() -> impl Strategy<Value = sim::Message> {
    let pairs: Vec<(sim::Op, Kind)> = sim::Op::ALL
        .iter()
        .flat_map(|&op| [Kind::Request, Kind::Response, Kind::Error].map(move |k| (op, k)))
        .collect();
    proptest::sample::select(pairs).prop_flat_map(|(op, kind)| {
        let ty = match kind {
            Kind::Request => op.request(),
            Kind::Error => <ErrorReply as iadcs_protocol::layout::Wire>::TY,
            _ => op.response(),
        };
        arb_payload(ty)
            .prop_map(move |p| sim::Message::decode(kind, op.id(), &p).expect("valid payload"))
    })
}

fn uart_encode(m: &unit::Message) -> Vec<u8> {
    let mut b = [0u8; uart::MAX_WIRE];
    let n = uart::encode(m, &mut b).unwrap();
    b[..n].to_vec()
}

fn uart_decode_all(bytes: &[u8]) -> (Vec<unit::Message>, usize) {
    let mut d: uart::Deframer = uart::Deframer::new();
    let (mut ok, mut bad) = (Vec::new(), 0);
    for &b in bytes {
        match d.push(b).map(|r| r.and_then(|f| f.message())) {
            Some(Ok(m)) => ok.push(m),
            Some(Err(_)) => bad += 1,
            None => {}
        }
    }
    (ok, bad)
}

/// Send `m` from `from` to `to` over a lossless bus; returns what `to` received and how many
/// frames `from` put on the bus.
fn can_transfer(
    from: &mut Endpoint,
    to: &mut Endpoint,
    m: &unit::Message,
) -> (Option<unit::Message>, usize) {
    from.send(m, 0).unwrap();
    let mut got = None;
    let mut frames = 0;
    let mut t = 0u64;
    for _ in 0..10_000 {
        let mut moved = false;
        while let Some(f) = from.poll(t).unwrap() {
            moved = true;
            frames += 1;
            if let Some(x) = to.receive(&f, t).unwrap() {
                got = Some(x);
            }
        }
        while let Some(f) = to.poll(t).unwrap() {
            moved = true;
            assert_eq!(from.receive(&f, t).unwrap(), None);
        }
        if got.is_some() && !from.is_sending() {
            break;
        }
        t += if moved { 0 } else { 100 };
    }
    (got, frames)
}

/// Every (command, kind) of the unit's set through both endpoints, classic CAN and CAN FD:
/// the property test below only samples these pairs, so some would never cross the bus.
/// Messages longer than one frame must really go as several (ISO-TP).
#[test]
fn every_unit_message_crosses_can_classic_and_fd() {
    for (fd, cfg, single_max) in [
        (false, can::Config::CLASSIC, 8),
        (true, can::Config::FD, 64),
    ] {
        let (mut pairs, mut multi) = (0, 0);
        for (i, &op) in unit::Op::ALL.iter().enumerate() {
            for kind in Kind::ALL {
                let Some(size) = op.payload_size(kind) else {
                    continue;
                };
                let m = unit::Message::sample(kind, op.id(), i as u32).unwrap();
                let mut obc = Endpoint::new(Role::Obc, cfg);
                let mut unit = Endpoint::new(Role::Unit, cfg);
                let (got, frames) = if kind == Kind::Request {
                    can_transfer(&mut obc, &mut unit, &m)
                } else {
                    can_transfer(&mut unit, &mut obc, &m)
                };
                let what = format!("{kind:?} {} (fd {fd})", op.name());
                assert_eq!(got, Some(m), "{what}");
                if size > single_max {
                    assert!(frames > 1, "{what}: {size} bytes in {frames} frame(s)");
                    multi += 1;
                } else {
                    assert_eq!(frames, 1, "{what}: {size} bytes");
                }
                pairs += 1;
            }
        }
        assert!(
            pairs > 200 && multi > 0,
            "fd {fd}: {pairs} pairs, {multi} multi-frame"
        );
        assert_eq!(
            pairs - multi,
            can::single_frame_messages(fd).count(),
            "fd {fd}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn unit_messages_round_trip_every_framing(m in arb_unit_message(), seq: u16, t: u64) {
        let mut b = [0u8; 300];
        let n = m.encode_unit(&mut b).unwrap();
        prop_assert_eq!(unit::Message::decode_unit(&b[..n]).unwrap(), m);

        let mut d = [0u8; udp::MAX_FRAME];
        let n = udp::encode(&m, seq, t, &mut d).unwrap();
        let (repr, back) = udp::decode::<unit::Message>(&d[..n]).unwrap();
        prop_assert_eq!(back, m);
        prop_assert_eq!((repr.seq, repr.sim_time_ns, repr.kind), (seq, t, m.kind()));

        let (ok, bad) = uart_decode_all(&uart_encode(&m));
        prop_assert_eq!(ok, vec![m]);
        prop_assert_eq!(bad, 0);

        for cfg in [can::Config::CLASSIC, can::Config::FD] {
            let mut obc = Endpoint::new(Role::Obc, cfg);
            let mut unit = Endpoint::new(Role::Unit, cfg);
            let (got, _) = if m.kind() == Kind::Request {
                can_transfer(&mut obc, &mut unit, &m)
            } else {
                can_transfer(&mut unit, &mut obc, &m)
            };
            prop_assert_eq!(got, Some(m));
        }
    }

    #[test]
    fn sim_messages_round_trip_udp(m in arb_sim_message(), seq: u16, t: u64) {
        let mut d = [0u8; udp::MAX_FRAME];
        let n = udp::encode(&m, seq, t, &mut d).unwrap();
        prop_assert_eq!(udp::decode::<sim::Message>(&d[..n]).unwrap().1, m);
        let mut b = [0u8; 300];
        let n = m.encode_unit(&mut b).unwrap();
        prop_assert_eq!(sim::Message::decode_unit(&b[..n]).unwrap(), m);
    }

    #[test]
    fn udp_corruption_is_detected(m in arb_unit_message(), bit in any::<usize>(), extra in proptest::collection::vec((any::<usize>(), 1u8..), 0..4)) {
        let mut d = [0u8; udp::MAX_FRAME];
        let n = udp::encode(&m, 1, 2, &mut d).unwrap();
        let original = d[..n].to_vec();
        let f = &mut d[..n];
        let i = bit % (n * 8);
        f[i / 8] ^= 1 << (i % 8);
        for (pos, x) in extra {
            f[pos % n] ^= x;
        }
        // the extra changes may cancel the flipped bit: only a changed frame must be rejected
        prop_assume!(f[..] != original[..]);
        prop_assert!(udp::decode::<unit::Message>(f).is_err());
    }

    #[test]
    fn uart_resynchronises_after_damage(
        ms in proptest::collection::vec(arb_unit_message(), 2..6),
        which in any::<usize>(),
        how in 0u8..4,
        pos in any::<usize>(),
        garbage in proptest::collection::vec(any::<u8>(), 1..40),
    ) {
        let frames: Vec<Vec<u8>> = ms.iter().map(uart_encode).collect();
        let j = which % frames.len();
        let mut stream = Vec::new();
        for (i, f) in frames.iter().enumerate() {
            let mut f = f.clone();
            if i == j {
                let p = pos % f.len();
                match how {
                    0 => f[p] ^= 1 << (pos % 8),          // one flipped bit
                    1 => f.truncate(p),                     // truncated frame
                    2 => { stream.extend(&garbage); }       // garbage before the frame
                    _ => { f.splice(p..p, garbage.iter().copied()); } // garbage inside
                }
            }
            stream.extend(f);
        }
        let (ok, _bad) = uart_decode_all(&stream);
        let mut expect: Vec<unit::Message> = ms.clone();
        if how != 2 {
            // the damaged frame may be lost (it must not be mis-decoded); all others arrive
            if ok.len() == ms.len() - 1 {
                expect.remove(j);
            }
        }
        prop_assert_eq!(ok, expect);
    }

    #[test]
    fn candump_parser_never_panics(line in ".{0,80}", id in any::<u32>(), data in proptest::collection::vec(any::<u8>(), 0..=8)) {
        let _ = can::CanFrame::from_candump(&line);
        if let Ok(f) = can::CanFrame::new(id & can::EFF_MASK, true, &data) {
            let text = f.candump("vcan0", u64::from(id)).to_string();
            prop_assert_eq!(can::CanFrame::from_candump(&text).unwrap(), f);
        }
    }

    #[test]
    fn small_receivers_never_panic(frames in proptest::collection::vec(proptest::collection::vec(any::<u8>(), 0..=64), 0..20)) {
        let mut rx: Receiver<16> = Receiver::new(isotp::Config::FD);
        for (i, f) in frames.iter().enumerate() {
            if let Ok(RxEvent::Complete(n)) = rx.on_frame(f, i as u64) {
                prop_assert!(n <= 16);
            }
            let _ = rx.poll(i as u64);
        }
    }

    #[test]
    fn garbage_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = udp::decode::<unit::Message>(&bytes);
        let _ = udp::decode::<sim::Message>(&bytes);
        let _ = unit::Message::decode_unit(&bytes);
        let _ = sim::Message::decode_unit(&bytes);
        let _ = uart_decode_all(&bytes);
        let _ = uart::parse_raw(&bytes);
        let _ = isotp::parse(&bytes);
        let mut rx: Receiver<300> = Receiver::new(isotp::Config::CLASSIC);
        let mut ep = Endpoint::new(Role::Unit, can::Config::CLASSIC);
        for (i, chunk) in bytes.chunks(8).enumerate() {
            let _ = rx.on_frame(chunk, i as u64);
            let _ = rx.poll(i as u64 * 100_000);
            let id = can::isotp_id(0x30, 0xF1);
            if let Ok(f) = can::CanFrame::new(id, true, chunk) {
                let _ = ep.receive(&f, i as u64);
                let _ = can::decode_single(&f);
            }
        }
    }

    #[test]
    fn isotp_reassembles_any_length(
        msg in proptest::collection::vec(any::<u8>(), 1..=300),
        fd in any::<bool>(),
        pad in any::<bool>(),
        bs in 0u8..5,
        st in prop_oneof![Just(0u8), Just(1), Just(0xF1), Just(0xF5)],
        waits in 0u8..3,
    ) {
        let mut cfg = if fd { isotp::Config::FD } else { isotp::Config::CLASSIC };
        cfg.padding = if pad { Some(0xCC) } else { None };
        cfg.block_size = bs;
        cfg.st_min = st;
        let mut tx: Sender<300> = Sender::new(cfg);
        let mut rx: Receiver<300> = Receiver::new(cfg);
        tx.start(&msg, 0).unwrap();
        let mut t = 0u64;
        let mut sns = Vec::new();
        let mut done = None;
        let mut waited = 0;
        for _ in 0..100_000 {
            if let Some(f) = tx.poll(t).unwrap() {
                let d = f.data();
                let len_ok = if fd { isotp::is_fd_len(d.len()) } else { d.len() <= 8 };
                prop_assert!(len_ok);
                if d[0] >> 4 == 2 { sns.push(d[0] & 0x0F); }
                if let RxEvent::Complete(n) = rx.on_frame(d, t).unwrap() {
                    done = Some(rx.message(n).to_vec());
                }
            }
            if let Some(fc) = rx.poll(t).unwrap() {
                if waited < waits {
                    waited += 1;
                    tx.on_flow_control(FlowStatus::Wait, 0, 0, t).unwrap();
                }
                let isotp::Pci::FlowControl { status, block_size, st_min } = isotp::parse(fc.data()).unwrap() else { panic!() };
                prop_assert_eq!((status, block_size, st_min), (FlowStatus::ClearToSend, bs, st));
                tx.on_flow_control(status, block_size, st_min, t).unwrap();
            }
            if done.is_some() && !tx.is_busy() { break; }
            t += 50;
        }
        prop_assert_eq!(done, Some(msg.clone()));
        // sequence numbers 1, 2, … 15, 0, 1, …
        for (i, sn) in sns.iter().enumerate() {
            prop_assert_eq!(*sn as usize, (i + 1) % 16);
        }
    }
}
