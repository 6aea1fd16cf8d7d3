//! Bad input over UDP and a kill -9, against the daemon in real time (`hil-config/oils-udp.toml`:
//! 10 ms steps).
//!
//! - Every kind of bad datagram (truncated, bad CRC, garbage, unknown command, wrong payload
//!   length, the control set on the unit port), at 10× the nominal request rate (the OBC polling
//!   every 10 ms step: 100/s; junk: 1000/s) for 10 s: every valid request is answered, each kind
//!   is counted exactly, the step rate holds, nothing panics, and every frame is in the capture.
//! - `kill -9` during a recorded real-time run: every output file parses (whole CSV rows,
//!   pcapng read by tshark), and at most the last second is missing.

mod common;

use std::time::{Duration, Instant};

use common::daemon::{scratch, Client, Daemon, Obc};
use iadcs_protocol::unit::{Command as C, Message, Response as R};
use iadcs_protocol::{sim, udp, MessageSet};

const OILS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/oils-udp.toml");

/// xorshift64*, for reproducible garbage.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

fn frame<M: MessageSet>(m: &M, seq: u16) -> Vec<u8> {
    let mut b = [0u8; udp::MAX_FRAME];
    let n = udp::encode(m, seq, 0, &mut b).unwrap();
    b[..n].to_vec()
}

/// A well-framed request with any ID and payload (the CRC made right).
fn raw_request(group: u8, cmd: u8, payload: &[u8], seq: u16) -> Vec<u8> {
    let mut b = vec![0u8; 20 + payload.len()];
    let r = udp::Repr {
        kind: iadcs_protocol::Kind::Request,
        sim: false,
        seq,
        sim_time_ns: 0,
        id: iadcs_protocol::CommandId::new(group, cmd),
    };
    let n = r.emit(payload, &mut b).unwrap();
    b.truncate(n);
    b
}

fn counters(obc: &mut Obc, link: u8) -> sim::LinkCounters {
    match obc
        .control(sim::Command::GetLinkCounters(sim::LinkSelect { link }))
        .0
    {
        sim::Response::GetLinkCounters(c) => c,
        r => panic!("{r:?}"),
    }
}

#[test]
fn junk_at_ten_times_the_request_rate_is_counted_and_valid_requests_are_answered() {
    let dir = scratch("hostile");
    let d = Daemon::start(std::path::Path::new(OILS), &dir.join("run"), &[]);
    let mut obc = Obc::new(&d);
    obc.wait_first_step();
    let unit = d.unit.unwrap();
    let (sim::Response::GetStatus(s0), _) = obc.control(sim::Command::GetStatus) else {
        panic!()
    };
    let t_start = Instant::now();

    // The OBC: GetSensorTm every 10 ms, on its own socket; answers counted.
    let poller = std::thread::spawn(move || {
        let mut c = Client::new(unit);
        c.sock
            .set_read_timeout(Some(Duration::from_secs(2)))
            .unwrap();
        let (mut sent, mut answered) = (0u64, 0u64);
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(10) {
            sent += 1;
            let r = c.call(&Message::Request(C::GetSensorTm));
            if matches!(r.msg, Message::Response(R::GetSensorTm(_))) {
                answered += 1;
            }
            let due = t0 + Duration::from_millis(10 * sent);
            if let Some(w) = due.checked_duration_since(Instant::now()) {
                std::thread::sleep(w);
            }
        }
        (sent, answered)
    });

    // The flood: 1000 junk datagrams a second, six kinds in turn.
    let junk = Client::new(unit);
    junk.sock.set_nonblocking(true).unwrap();
    let good = frame(&Message::Request(C::GetSpeedAllRws), 1);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut sent = [0u64; 6];
    let t0 = Instant::now();
    let mut k = 0u64;
    while t0.elapsed() < Duration::from_secs(10) {
        let kind = (k % 6) as usize;
        let bytes = match kind {
            // Truncated: a frame cut short.
            0 => good[..(rng.next() % (good.len() as u64 - 1)) as usize].to_vec(),
            // A bad CRC: one payload-free frame with a header bit flipped.
            1 => {
                let mut b = good.clone();
                b[2] ^= 1 << (rng.next() % 8);
                b
            }
            // Garbage of 20-300 bytes (a CRC that matches by chance: 2^-32).
            2 => (0..20 + rng.next() % 280)
                .map(|_| rng.next() as u8)
                .collect(),
            // An unknown command (answered UnknownCommand).
            3 => raw_request(0xAA, 0xFE, &[], 7),
            // SetSpeedAllRws with 4 bytes (answered BadLength).
            4 => raw_request(0xAA, 0x89, &[0, 1, 0, 2], 8),
            // The control set on the unit port.
            _ => frame(&sim::Message::Request(sim::Command::Pause), 9),
        };
        junk.raw(&bytes);
        sent[kind] += 1;
        k += 1;
        // Drain the error replies so the socket buffer never fills.
        let mut b = [0u8; 512];
        while junk.sock.recv_from(&mut b).is_ok() {}
        let due = t0 + Duration::from_micros(1000 * k);
        if let Some(w) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(w);
        }
    }
    let (polled, answered) = poller.join().unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let wall = t_start.elapsed().as_secs_f64();
    let c = counters(&mut obc, 0);
    let (sim::Response::GetStatus(s1), _) = obc.control(sim::Command::GetStatus) else {
        panic!()
    };
    let (sim::Response::GetTiming(tm), _) = obc.control(sim::Command::GetTiming) else {
        panic!()
    };
    println!(
        "flood: {k} junk in {:.1} s, {polled} polls ({answered} answered); counters {c:?}; {} steps in {wall:.2} s, overruns {}, lateness p99 {} µs max {} µs",
        t0.elapsed().as_secs_f64(),
        s1.steps - s0.steps,
        s1.overruns,
        tm.p99_ns / 1000,
        tm.max_ns / 1000
    );
    assert_eq!(answered, polled, "valid requests unanswered");
    assert_eq!(c.wrong_set, sent[5]);
    assert_eq!(c.unknown_ids, sent[3]);
    assert_eq!(c.bad_payload, sent[4]);
    // Truncated frames are malformed; a flipped header bit breaks the CRC; garbage is one or
    // the other (by its length field).
    assert_eq!(
        c.malformed + c.crc_errors,
        sent[0] + sent[1] + sent[2],
        "{c:?}"
    );
    assert!(c.crc_errors >= sent[1] && c.malformed >= sent[0], "{c:?}");
    assert_eq!(c.queue_drops, 0);
    // The step rate held: 100 steps a second of wall time (±3 %: the window's ends are read
    // over the control port).
    let rate = (s1.steps - s0.steps) as f64 / wall;
    assert!((rate - 100.0).abs() < 3.0, "step rate {rate}/s");
    obc.stop();
    let (summary, st) = d.wait();
    assert!(st.success(), "{summary}");
    // Every frame in or out of both ports is in the capture.
    let c = common::daemon::tshark_count(&dir.join("run/wire.pcapng"), "udp");
    let frames: u64 = summary
        .lines()
        .find(|l| l.contains("recorded"))
        .and_then(|l| l.split(" frames in ").next())
        .and_then(|l| l.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .expect("recorded frames in the summary");
    assert_eq!(c, frames, "{summary}");
    assert!(!summary.contains("capture"), "{summary}");
}

#[test]
fn after_kill_9_every_file_parses_and_at_most_the_last_second_is_missing() {
    let dir = scratch("kill9");
    let cfg = common::daemon::config(&dir, "[output]\ntruth_step_s = 0.1\ndevices_step_s = 0.1\n");
    let out = dir.join("run");
    let mut d = Daemon::start(&cfg, &out, &["--clock", "realtime"]);
    let mut obc = Obc::new(&d);
    obc.wait_first_step();
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_secs(3) {
        obc.unit(C::GetSensorTm);
        std::thread::sleep(Duration::from_millis(50));
    }
    let (sim::Response::GetStatus(st), _) = obc.control(sim::Command::GetStatus) else {
        panic!()
    };
    // SIGKILL: no flush, no summary.
    d.child.kill().unwrap();
    d.child.wait().unwrap();
    let t_kill = st.t_ns as f64 * 1e-9;
    for f in [
        "truth.csv",
        "devices.csv",
        "commands.csv",
        "fault_events.csv",
    ] {
        let text = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(text.ends_with('\n'), "{f} ends mid-row");
        let t = common::csv::Table::parse_unchecked(f, &text);
        if f != "fault_events.csv" {
            assert!(!t.is_empty(), "{f} is empty");
        }
    }
    let truth = common::csv::Table::read_path_unchecked(&out.join("truth.csv"));
    let last = truth.column("t_s").last().copied().unwrap();
    println!("kill -9 at sim time {t_kill:.2} s: last truth row {last:.2} s");
    assert!(last >= t_kill - 1.0, "lost {:.2} s", t_kill - last);
    // Every recorded row is consecutive (nothing lost in the middle).
    let ts = truth.column("t_s");
    for w in ts.windows(2) {
        assert!((w[1] - w[0] - 0.1).abs() < 1e-9, "gap {w:?}");
    }
    let n = common::daemon::tshark_count(&out.join("wire.pcapng"), "udp");
    assert!(n >= 20, "only {n} frames captured");
}
