//! A flight-software stand-in for `scripts/bench-rt`, on `iadcs-protocol` and `std` only.
//!
//! ```text
//! lockstep_peer step CONTROL UNIT N      # N × (Step(1) on the control port, then GetSensorTm
//!                                        #  on the unit port); prints steps_per_s
//! lockstep_peer ping CONTROL N           # N × GetActiveFaults (answered by the UDP thread
//!                                        #  itself); prints the round-trip time
//! lockstep_peer subscribe UNIT SECONDS   # Subscribe(GetSensorTm, 1 ms), count the pushes for
//!                                        #  SECONDS; prints pushes and pushes_per_s
//! ```

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use iadcs_protocol::{sim, udp, unit, MessageSet};

fn call<M: MessageSet>(s: &UdpSocket, to: SocketAddr, seq: u16, m: &M, buf: &mut [u8]) -> M {
    let mut tx = [0u8; udp::MAX_FRAME];
    let n = udp::encode(m, seq, 0, &mut tx).expect("encode");
    s.send_to(&tx[..n], to).expect("send");
    loop {
        let (n, _) = s.recv_from(buf).expect("a reply within 5 s");
        if let Ok((repr, msg)) = udp::decode::<M>(&buf[..n]) {
            if repr.seq == seq && msg.kind() != iadcs_protocol::Kind::Telemetry {
                return msg;
            }
        }
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let usage =
        "usage: lockstep_peer step CONTROL UNIT N | ping CONTROL N | subscribe UNIT SECONDS";
    let sock = UdpSocket::bind("127.0.0.1:0").expect("bind");
    sock.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let mut buf = [0u8; 2048];
    match a.get(1).map(String::as_str) {
        Some("step") if a.len() == 5 => {
            let control: SocketAddr = a[2].parse().expect(usage);
            let unit_addr: SocketAddr = a[3].parse().expect(usage);
            let n: u32 = a[4].parse().expect(usage);
            let step = sim::Message::Request(sim::Command::Step(sim::StepCount { steps: 1 }));
            let poll = unit::Message::Request(unit::Command::GetSensorTm);
            let t0 = Instant::now();
            for k in 0..n {
                let seq = k as u16;
                match call(&sock, control, seq, &step, &mut buf) {
                    sim::Message::Response(_) => {}
                    m => panic!("Step: {m:?}"),
                }
                match call(&sock, unit_addr, seq, &poll, &mut buf) {
                    unit::Message::Response(unit::Response::GetSensorTm(_)) => {}
                    m => panic!("GetSensorTm: {m:?}"),
                }
            }
            let dt = t0.elapsed().as_secs_f64();
            println!(
                "steps {n} wall_s {dt:.3} steps_per_s {:.0}",
                f64::from(n) / dt
            );
        }
        Some("ping") if a.len() == 4 => {
            // Round trips of a control request the UDP thread answers itself (no step
            // thread): the transport's share of a lockstep step.
            let control: SocketAddr = a[2].parse().expect(usage);
            let n: u32 = a[3].parse().expect(usage);
            let ping = sim::Message::Request(sim::Command::GetActiveFaults);
            let t0 = Instant::now();
            for k in 0..n {
                call(&sock, control, k as u16, &ping, &mut buf);
            }
            let dt = t0.elapsed().as_secs_f64();
            println!(
                "pings {n} wall_s {dt:.3} round_trip_us {:.1}",
                dt * 1e6 / f64::from(n)
            );
        }
        Some("subscribe") if a.len() == 4 => {
            let unit_addr: SocketAddr = a[2].parse().expect(usage);
            let secs: f64 = a[3].parse().expect(usage);
            let sub = unit::Message::Request(unit::Command::Subscribe(unit::Subscription {
                telemetry: unit::Op::GetSensorTm.id(),
                interval_ms: 1,
            }));
            match call(&sock, unit_addr, 1, &sub, &mut buf) {
                unit::Message::Response(_) => {}
                m => panic!("Subscribe: {m:?}"),
            }
            let t0 = Instant::now();
            let mut pushes = 0u64;
            sock.set_read_timeout(Some(Duration::from_millis(100)))
                .unwrap();
            while t0.elapsed().as_secs_f64() < secs {
                if let Ok((n, _)) = sock.recv_from(&mut buf) {
                    if let Ok((_, unit::Message::Telemetry(_))) =
                        udp::decode::<unit::Message>(&buf[..n])
                    {
                        pushes += 1;
                    }
                }
            }
            let dt = t0.elapsed().as_secs_f64();
            println!(
                "pushes {pushes} wall_s {dt:.3} pushes_per_s {:.0}",
                pushes as f64 / dt
            );
        }
        _ => {
            eprintln!("{usage}");
            std::process::exit(2);
        }
    }
}
