//! The daemon's step thread — the step loop over the daemon's own stepper (`DaemonStepper`:
//! the PicSat simulation, the unit's command handler, the live fault table, the recorder
//! queue, subscriptions) — does not allocate over 10 000 lockstep steps with traffic on every
//! link's queue: before each `Step(1)`, a request from a UDP peer, the serial line and a CAN
//! node (cycling through every command of the unit's set, valid samples of each), a fault
//! injected or cleared through the control path every 50 steps, subscriptions from each link
//! pushing telemetry. The links' own threads (sockets, framing) are I/O side and allowed to
//! allocate; the counting allocator counts only the step thread.

mod common;

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Duration;

use adcs_hil::daemon::messages::{Body, Output, RecordMsg, Request};
use adcs_hil::daemon::stepper::DaemonStepper;
use adcs_hil::daemon::Shared;
use adcs_hil::link::Peer;
use adcs_hil::rt::clock::{ClockMode, MonotonicClock, Pacer};
use adcs_hil::rt::step_loop::{Control, Event, StepLoop, StopReason, Wake};
use common::alloc::allocations;
use iadcs_protocol::{sim, unit, Kind};

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

#[test]
fn the_daemon_step_thread_does_not_allocate_with_traffic_on_every_link() {
    const STEPS: u32 = 10_000;
    let loaded = adcs_hil::config::load(Path::new(PICSAT)).unwrap();
    let (sim, unit) = adcs_hil::daemon::build_unit(&loaded, 1100.0).unwrap();
    let (rec_tx, mut rec_rx) = rtrb::RingBuffer::<RecordMsg>::new(4096);
    let shared = Arc::new(Shared::default());
    let stepper = DaemonStepper::new(sim, unit, &loaded.config.output, rec_tx, shared);
    let (mut udp_tx, udp_rx) = rtrb::RingBuffer::new(64);
    let (mut ser_tx, ser_rx) = rtrb::RingBuffer::new(64);
    let (mut can_tx, can_rx) = rtrb::RingBuffer::new(64);
    let (mut ctl_tx, ctl_rx) = rtrb::RingBuffer::new(64);
    let (out_tx, mut out_rx) = rtrb::RingBuffer::<Output>::new(1024);
    let (ev_tx, mut ev_rx) = rtrb::RingBuffer::new(64);
    let pacer = Pacer::new(MonotonicClock, ClockMode::Lockstep, 0, 1_000_000_000);
    let mut lp = StepLoop::new(
        stepper,
        pacer,
        vec![udp_rx, ser_rx, can_rx],
        ctl_rx,
        out_tx,
        ev_tx,
        Arc::new(AtomicBool::new(false)),
        None,
    );
    let wake = Wake::current();

    // Every request of the unit's set, a valid sample of each (the I/O side builds them).
    let requests: Vec<unit::Command> = unit::Op::ALL
        .iter()
        .filter_map(
            |op| match unit::Message::sample(Kind::Request, op.id(), 7) {
                Ok(unit::Message::Request(c)) => Some(c),
                _ => None,
            },
        )
        .collect();
    assert!(requests.len() > 80, "{} requests", requests.len());
    let udp_peer = Peer::Udp("127.0.0.1:40000".parse().unwrap());
    let subscribe = |telemetry| {
        unit::Command::Subscribe(unit::Subscription {
            telemetry,
            interval_ms: 200,
        })
    };

    let io = std::thread::spawn(move || {
        let (mut replies, mut pushed, mut rows) = (0u64, 0u64, 0u64);
        let mut drain = |out_rx: &mut rtrb::Consumer<Output>,
                         rec_rx: &mut rtrb::Consumer<RecordMsg>| {
            while let Ok(o) = out_rx.pop() {
                match o {
                    Output::Unit {
                        msg: unit::Message::Telemetry(_),
                        ..
                    } => pushed += 1,
                    _ => replies += 1,
                }
            }
            while rec_rx.pop().is_ok() {
                rows += 1;
            }
        };
        for k in 0..STEPS {
            let i = k as usize;
            let req = |peer, cmd| Request {
                peer,
                seq: k as u16,
                body: Body::Unit(cmd),
            };
            // Subscriptions now and then (the sample of Subscribe is not a readable ID).
            let (a, b, c) = if k % 500 == 0 {
                (
                    subscribe(unit::Op::GetSensorTm.id()),
                    subscribe(unit::Op::GetActuatorTm.id()),
                    subscribe(unit::Op::GetStandardTm.id()),
                )
            } else {
                (
                    requests[i % requests.len()],
                    requests[(i + 31) % requests.len()],
                    requests[(i + 67) % requests.len()],
                )
            };
            udp_tx.push(req(udp_peer, a)).unwrap();
            ser_tx.push(req(Peer::Serial, b)).unwrap();
            can_tx.push(req(Peer::Can(0xF1), c)).unwrap();
            if k % 50 == 25 {
                let body = if k % 100 == 25 {
                    Body::Sim(sim::Command::InjectFault(sim::FaultSpec {
                        device: sim::DeviceKind::Gyro,
                        index: (k / 100 % 2) as u8,
                        kind: sim::FaultKind::BiasStep,
                        start_ns: 0,
                        duration_ns: 2_000_000_000,
                        params: [1e-4, 0.0, 0.0, 0.0],
                    }))
                } else {
                    Body::Sim(sim::Command::ClearFault(sim::FaultHandle {
                        id: sim::ALL_FAULTS,
                    }))
                };
                udp_tx
                    .push(Request {
                        peer: udp_peer,
                        seq: 0,
                        body,
                    })
                    .unwrap();
            }
            ctl_tx
                .push(Control::Step {
                    n: 1,
                    token: u64::from(k),
                })
                .unwrap();
            wake.wake();
            let e = loop {
                drain(&mut out_rx, &mut rec_rx);
                if let Ok(e) = ev_rx.pop() {
                    break e;
                }
                std::thread::sleep(Duration::from_micros(20));
            };
            assert!(
                matches!(e, Event::StepsDone { token, .. } if token == u64::from(k)),
                "{e:?}"
            );
        }
        drain(&mut out_rx, &mut rec_rx);
        ctl_tx.push(Control::Stop).unwrap();
        wake.wake();
        (replies, pushed, rows)
    });

    let mut reason = None;
    let n = allocations(|| reason = Some(lp.run()));
    let (replies, pushed, rows) = io.join().expect("I/O thread");
    println!("{replies} replies, {pushed} pushed telemetry, {rows} recorder rows");
    assert_eq!(reason, Some(StopReason::Requested));
    assert_eq!(lp.status().steps, u64::from(STEPS));
    // One reply per request: 3 per step and a fault command every 50 steps.
    assert_eq!(replies, 3 * u64::from(STEPS) + u64::from(STEPS) / 50);
    // (The cycled requests include UnsubscribeAll, InterfaceReset and SoftwareReset, which end
    // the subscriptions until the next Subscribe.)
    assert!(pushed > 100, "{pushed} pushes");
    assert!(rows > 1000, "{rows} rows");
    assert_eq!(lp.status().dropped_outputs, 0);
    assert_eq!(
        n, 0,
        "the step thread allocated {n} times over {STEPS} steps"
    );
}
