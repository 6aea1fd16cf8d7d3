//! Write one valid frame per message (and kind) of both sets into the fuzz corpus folders:
//! `cargo run -p iadcs-protocol --example fuzz_seeds -- protocol/fuzz/corpus`.
use std::{fs, path::PathBuf};

use iadcs_protocol::can::{self, Endpoint, Role};
use iadcs_protocol::layout::sample;
use iadcs_protocol::{sim, uart, udp, unit, Kind};

fn main() {
    let root = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "protocol/fuzz/corpus".into()),
    );
    for t in [
        "uart_deframer",
        "isotp_reassembler",
        "udp_decoder",
        "message_decoder",
    ] {
        fs::create_dir_all(root.join(t)).unwrap();
    }
    let mut n = 0;
    for op in unit::Op::ALL {
        for kind in Kind::ALL {
            let Some(size) = op.payload_size(kind) else {
                continue;
            };
            let mut p = [0u8; 256];
            let ty = match kind {
                Kind::Request => op.request(),
                Kind::Error => <iadcs_protocol::ErrorReply as iadcs_protocol::layout::Wire>::TY,
                _ => op.response(),
            };
            assert_eq!(sample(&ty, n, &mut p), size);
            let m = unit::Message::decode(kind, op.id(), &p[..size]).unwrap();
            let mut buf = [0u8; 300];
            let k = m.encode_unit(&mut buf).unwrap();
            fs::write(
                root.join("message_decoder").join(format!("u{n}")),
                &buf[..k],
            )
            .unwrap();
            let k = udp::encode(&m, n as u16, 1_000 * u64::from(n), &mut buf).unwrap();
            fs::write(root.join("udp_decoder").join(format!("u{n}")), &buf[..k]).unwrap();
            let k = uart::encode(&m, &mut buf).unwrap();
            fs::write(root.join("uart_deframer").join(format!("u{n}")), &buf[..k]).unwrap();
            // ISO-TP: the frames an OBC endpoint sends for a request, as fuzz records.
            if kind == Kind::Request {
                let mut ep = Endpoint::new(Role::Obc, can::Config::CLASSIC);
                let mut rec = Vec::new();
                ep.send(&m, 0).unwrap();
                let mut t = 0;
                while let Ok(Some(f)) = ep.poll(t) {
                    let on_isotp = f.id() == ep.isotp_ids().0;
                    rec.push(u8::from(on_isotp));
                    rec.push(f.data().len() as u8);
                    rec.extend_from_slice(f.data());
                    if f.data().first().is_some_and(|b| b & 0xF0 == 0x10) && on_isotp {
                        // pretend the unit answered CTS
                        let fc = can::CanFrame::new(ep.isotp_ids().1, true, &[0x30, 0, 0]).unwrap();
                        let _ = ep.receive(&fc, t);
                    }
                    t += 1;
                }
                fs::write(root.join("isotp_reassembler").join(format!("u{n}")), &rec).unwrap();
            }
            n += 1;
        }
    }
    for op in sim::Op::ALL {
        for kind in [Kind::Request, Kind::Response] {
            let size = op.payload_size(kind).unwrap();
            let mut p = [0u8; 256];
            let ty = if kind == Kind::Request {
                op.request()
            } else {
                op.response()
            };
            sample(&ty, n, &mut p);
            let m = sim::Message::decode(kind, op.id(), &p[..size]).unwrap();
            let mut buf = [0u8; 300];
            let k = udp::encode(&m, 7, 42, &mut buf).unwrap();
            fs::write(root.join("udp_decoder").join(format!("s{n}")), &buf[..k]).unwrap();
            let k = m.encode_unit(&mut buf).unwrap();
            fs::write(
                root.join("message_decoder").join(format!("s{n}")),
                &buf[..k],
            )
            .unwrap();
            n += 1;
        }
    }
    println!("{n} seeds");
}
