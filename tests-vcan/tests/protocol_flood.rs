//! `cangen` floods the bus at full rate (`-g 0`) into our receiver — an
//! `iadcs_protocol::can::Endpoint` playing the unit — while valid protocol traffic is
//! interleaved: single-frame requests from an OBC socket (about one per millisecond) and
//! multi-frame ISO-TP requests from a kernel `can-isotp` socket (one every 20 ms or so; our
//! endpoint answers with flow control). Nothing may panic, and every frame must be accounted for:
//!
//! - kernel: frames received + frames the kernel dropped on our full queue (`SO_RXQ_OVFL`)
//!   = frames the interface carried (`tx_packets`) − frames we sent ourselves (our FCs);
//! - endpoint: its counters (`messages`, `bad`, `ignored`) equal the test's tally of what each
//!   `receive` returned, and `ignored` equals the frames the test itself — by id arithmetic,
//!   not through the crate — finds not addressed to the unit;
//! - junk aimed at the unit (cangen with a fixed request id, random length and data): every
//!   frame whose length is not the command's is a `BadLength` for that id, exactly;
//! - every valid message sent is decoded, in order (unless the kernel dropped frames, which it
//!   reports; the test then requires at least sent − dropped). The single-frame sender is
//!   pinned to one CPU: vcan queues a frame on its writer's CPU, so a migrating writer could
//!   overtake itself, which no node on a real bus can.
//!
//! The cangen processes run at nice 19: each still writes as fast as it can (`-g 0`), but the
//! receiver and the valid senders get a CPU whenever they have work, as the daemon's CAN thread
//! would. Without that, two TCG vCPUs shared by five cangens let the kernel drop about 40 % of
//! the frames on our queue (counted exactly, but then most valid frames are among them).
//!
//! `VCAN_PROTO_FLOOD_SECS` (default 10) sets the classic flood, `VCAN_PROTO_FD_FLOOD_SECS`
//! (default 5) the CAN FD one.

use adcs_hil_vcan_tests::bus::{from_proto, write_any};
use adcs_hil_vcan_tests::cpus;
use adcs_hil_vcan_tests::isotp::{KernelIsoTp, KernelIsoTpOpts};
use adcs_hil_vcan_tests::proc::Tool;
use adcs_hil_vcan_tests::rxq::CountingReceiver;
use adcs_hil_vcan_tests::{can_if, canfd_if, if_stat};
use iadcs_protocol::can::{self, encode_single, CanFrame, Config, Endpoint, Role, UNIT_ADDRESS};
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::{CommandId, Error, Kind};
use socketcan::{CanFdSocket, ExtendedId, Socket};
use std::collections::BTreeMap;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

const TO_UNIT: u32 = 0x18DA_30F1;
const TO_OBC: u32 = 0x18DA_F130;
/// Ends the reading once the flood is over: 29-bit, not addressed to the unit, 8 fixed bytes.
const SENTINEL_ID: u32 = 0x1FFF_FFF0;
const SENTINEL: &[u8; 8] = b"SENTINEL";
/// Under the same id: the receiver has worked through everything queued before it.
const BARRIER: &[u8; 8] = b"BARRIER!";

/// A progress line straight to stderr (not captured by the test harness).
fn progress(what: &str) {
    use std::io::Write as _;
    let _ = writeln!(std::io::stderr(), "protocol_flood: {what}");
}

fn secs(var: &str, default: u64) -> u64 {
    std::env::var(var)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A request id of the unit (priority 3, kind Request, node 0x30) for `op`.
fn request_id(op: Op) -> u32 {
    can::CanId::new(Kind::Request, op.id(), UNIT_ADDRESS).to_raw()
}

/// The test's own view, by id arithmetic (SPEC §5): is this frame addressed to the unit?
fn addressed_to_unit(f: &CanFrame, fd_endpoint: bool) -> bool {
    if !f.is_extended() {
        return false;
    }
    let id = f.id();
    if id == TO_UNIT {
        return f.is_fd() == fd_endpoint; // the ISO-TP channel (classic and FD kept apart)
    }
    let group = (id >> 16) & 0xFF;
    let kind = (id >> 24) & 0x3;
    let node = id & 0xFF;
    group != 0xDA && group != 0xDB && kind == 0 && node == u32::from(UNIT_ADDRESS)
}

#[derive(Debug, Default)]
struct Tally {
    /// Frames read from the socket.
    total: u64,
    remote: u64,
    /// Data frames the crate's frame type cannot hold (e.g. an FD length that is not a DLC).
    unrepresentable: u64,
    /// Outcomes of `Endpoint::receive`.
    fed: u64,
    messages: u64,
    bad: u64,
    none: u64,
    /// Of the frames fed: the test's own classification.
    not_addressed: u64,
    /// `BadLength` errors per command id; frames of the junk ids by length.
    bad_length: BTreeMap<CommandId, u64>,
    junk_by_len: BTreeMap<(u32, usize), u64>,
    /// Errors by kind.
    errors: BTreeMap<&'static str, u64>,
    /// Frames on the ISO-TP id.
    isotp_frames: u64,
    /// Frames we sent (flow control) and ISO-TP timers that expired.
    own_sent: u64,
    timeouts: u64,
    dropped: u32,
    sentinels: u64,
    decoded: Vec<Message>,
}

/// The variant name of an error (no formatting on the receive path).
fn error_name(e: &Error) -> &'static str {
    match e {
        Error::Truncated { .. } => "Truncated",
        Error::BadCrc { .. } => "BadCrc",
        Error::UnknownId(_) => "UnknownId",
        Error::BadLength { .. } => "BadLength",
        Error::OutOfRange { .. } => "OutOfRange",
        Error::LengthMismatch { .. } => "LengthMismatch",
        Error::BadKind(_) => "BadKind",
        Error::WrongSet { .. } => "WrongSet",
        Error::Oversize { .. } => "Oversize",
        Error::BadFlags(_) => "BadFlags",
        Error::OutOfOrder { .. } => "OutOfOrder",
        Error::UnexpectedFrame(_) => "UnexpectedFrame",
        Error::BadPci(_) => "BadPci",
        Error::Timeout => "Timeout",
        Error::BadCanFrame(_) => "BadCanFrame",
        _ => "other",
    }
}

/// The last ISO-TP frames the receiver handled, for the report of an ISO-TP error.
#[derive(Default)]
struct Trail {
    ring: std::collections::VecDeque<String>,
    reports: Vec<String>,
}

impl Trail {
    fn push(&mut self, now: u64, what: &str, f: &CanFrame) {
        if self.ring.len() == 24 {
            self.ring.pop_front();
        }
        let d = f.data();
        self.ring.push_back(format!(
            "{:>10} {what} {:08X} {:02X?}",
            now,
            f.id(),
            &d[..d.len().min(8)]
        ));
    }
    fn report(&mut self, what: String) {
        if self.reports.len() < 3 {
            let trail: Vec<String> = self.ring.iter().cloned().collect();
            self.reports
                .push(format!("{what}\n  {}", trail.join("\n  ")));
        }
    }
}

/// What the flood sends and how.
struct Flood<'a> {
    iface: String,
    fd: bool,
    secs: u64,
    /// cangen argument lists (the interface is added).
    gens: Vec<Vec<String>>,
    /// Ids of the cangen junk aimed at the unit, with the command's payload size.
    junk: &'a [(u32, CommandId, usize)],
    /// Valid ISO-TP requests from a kernel socket during the flood.
    isotp: bool,
    /// A valid ISO-TP request sent once the flood has stopped (the endpoint recovered).
    after: Option<Message>,
}

struct Outcome {
    tally: Tally,
    carried: u64,
    sent_single: Vec<Message>,
    sent_isotp: Vec<Message>,
    isotp_send_errors: Vec<String>,
    isotp_frames_sent: u64,
    stats: can::Stats,
}

fn kernel_obc(iface: &str, fd: bool) -> KernelIsoTp {
    let opts = KernelIsoTpOpts::SPEC.with_fd(fd);
    KernelIsoTp::open_with(
        iface,
        ExtendedId::new(TO_OBC).expect("id"),
        ExtendedId::new(TO_UNIT).expect("id"),
        &opts,
    )
    .expect("kernel isotp")
}

fn unit_bytes(m: &Message) -> Vec<u8> {
    let mut b = [0u8; iadcs_protocol::MAX_MESSAGE];
    let n = m.encode_unit(&mut b).expect("encode");
    b[..n].to_vec()
}

/// ISO-TP frames a transfer of `n` bytes takes (FF + CFs, or one SF).
fn isotp_frames(n: usize, fd: bool) -> u64 {
    let (sf, ff, cf) = if fd { (62, 62, 63) } else { (7, 6, 7) };
    if n <= sf {
        1
    } else {
        1 + (n - ff).div_ceil(cf) as u64
    }
}

/// Sets the flags when dropped (also while unwinding).
struct StopOnDrop<'a>(&'a [&'a AtomicBool]);

impl Drop for StopOnDrop<'_> {
    fn drop(&mut self) {
        for f in self.0 {
            f.store(true, Ordering::SeqCst);
        }
    }
}

fn run(fl: &Flood) -> Outcome {
    let cfg = if fl.fd { Config::FD } else { Config::CLASSIC };
    let ready = AtomicBool::new(false);
    let over = AtomicBool::new(false);
    let done = AtomicBool::new(false);
    let barrier = AtomicBool::new(false);
    let stop_valid = AtomicBool::new(false);
    let sent_single = Mutex::new(Vec::new());
    let sent_isotp = Mutex::new(Vec::new());
    let isotp_errors = Mutex::new(Vec::new());
    let tx_before = if_stat(&fl.iface, "tx_packets").expect("tx_packets");
    let junk_ids: Vec<u32> = fl.junk.iter().map(|j| j.0).collect();
    let (tally, stats) = std::thread::scope(|s| {
        // ---- our receiver: the unit's endpoint, fed every frame
        let rx = s.spawn(|| {
            let mut r = CountingReceiver::open(&fl.iface, 64 << 20, Duration::from_secs(5))
                .expect("receiver");
            let mut ep = Endpoint::new(Role::Unit, cfg);
            let t0 = Instant::now();
            let mut t = Tally::default();
            let mut trail = Trail::default();
            ready.store(true, Ordering::SeqCst);
            let mut last = Instant::now();
            loop {
                // Work off the queue without waiting; when it is empty, look again 1 ms later
                // (as a polling I/O loop would): no wake-up per frame, frames come in batches.
                let Some(raw) = r.recv_nowait().expect("recv") else {
                    let idle = last.elapsed();
                    if done.load(Ordering::SeqCst) && idle > Duration::from_millis(500) {
                        break;
                    }
                    assert!(
                        idle < Duration::from_secs(5),
                        "no frame for 5 s; tally so far {t:?}"
                    );
                    let now = u64::try_from(t0.elapsed().as_micros()).unwrap_or(u64::MAX);
                    loop {
                        match ep.poll(now) {
                            Ok(Some(out)) => {
                                r.send(&from_proto(&out).expect("frame")).expect("send FC");
                                t.own_sent += 1;
                            }
                            Ok(None) => break,
                            Err(_) => t.timeouts += 1,
                        }
                    }
                    std::thread::sleep(Duration::from_millis(1));
                    continue;
                };
                last = Instant::now();
                t.total += 1;
                if raw.is_remote() {
                    t.remote += 1;
                    continue;
                }
                let Some(f) = raw.to_proto() else {
                    t.unrepresentable += 1;
                    continue;
                };
                if f.is_extended() && f.id() == SENTINEL_ID && f.data() == BARRIER {
                    barrier.store(true, Ordering::SeqCst);
                }
                if f.is_extended() && f.id() == SENTINEL_ID && f.data() == SENTINEL {
                    t.sentinels += 1;
                    if over.load(Ordering::SeqCst) {
                        done.store(true, Ordering::SeqCst);
                    }
                }
                if !addressed_to_unit(&f, fl.fd) {
                    t.not_addressed += 1;
                }
                let on_isotp = f.is_extended() && f.id() == TO_UNIT;
                if on_isotp {
                    t.isotp_frames += 1;
                }
                if f.is_extended() && junk_ids.contains(&f.id()) {
                    *t.junk_by_len.entry((f.id(), f.data().len())).or_default() += 1;
                }
                let now = u64::try_from(t0.elapsed().as_micros()).unwrap_or(u64::MAX);
                if on_isotp {
                    trail.push(now, "rx", &f);
                }
                t.fed += 1;
                match ep.receive(&f, now) {
                    Ok(Some(m)) => {
                        t.messages += 1;
                        t.decoded.push(m);
                    }
                    Ok(None) => t.none += 1,
                    Err(e) => {
                        t.bad += 1;
                        if on_isotp && fl.isotp {
                            trail.report(format!("{e:?}"));
                        }
                        if let Error::BadLength { id, .. } = e {
                            *t.bad_length.entry(id).or_default() += 1;
                        }
                        *t.errors.entry(error_name(&e)).or_default() += 1;
                    }
                }
                loop {
                    match ep.poll(now) {
                        Ok(Some(out)) => {
                            r.send(&from_proto(&out).expect("frame")).expect("send FC");
                            trail.push(now, "tx", &out);
                            t.own_sent += 1;
                        }
                        Ok(None) => break,
                        Err(e) => {
                            t.timeouts += 1;
                            if fl.isotp {
                                trail.report(format!("poll: {e:?}"));
                            }
                        }
                    }
                }
            }
            t.dropped = r.dropped();
            for rep in &trail.reports {
                eprintln!("ISO-TP error on {}: {rep}", fl.iface);
            }
            (t, ep.stats())
        });
        // Whatever happens below (a failed assertion too), the threads must end, or the scope
        // would wait for them forever.
        let _stop = StopOnDrop(&[&stop_valid, &over, &done]);
        while !ready.load(Ordering::SeqCst) && !rx.is_finished() {
            std::thread::sleep(Duration::from_millis(5));
        }
        // ---- valid single-frame requests, about one per millisecond
        let single = s.spawn(|| {
            // One CPU, as one node on a bus: vcan queues each frame on the writer's CPU, so a
            // migrating sender could be overtaken by itself (`cpus::pin_current_thread`).
            cpus::pin_current_thread(0).expect("pin the single-frame sender");
            let sock = CanFdSocket::open(&fl.iface).expect("obc socket");
            let reqs: Vec<(Kind, CommandId)> = can::single_frame_messages(fl.fd)
                .filter(|(k, _)| *k == Kind::Request)
                .collect();
            let mut k = 0u32;
            while !stop_valid.load(Ordering::SeqCst) {
                let (kind, id) = reqs[k as usize % reqs.len()];
                let m = Message::sample(kind, id, k).expect("sample");
                let f = encode_single(&m, UNIT_ADDRESS, fl.fd, fl.fd).expect("frame");
                write_any(&sock, &from_proto(&f).expect("frame")).expect("write");
                sent_single.lock().expect("lock").push(m);
                k += 1;
                std::thread::sleep(Duration::from_millis(1));
            }
        });
        // ---- valid multi-frame requests through a kernel ISO-TP socket (OBC side)
        let iso = s.spawn(|| {
            if !fl.isotp {
                return;
            }
            let k = kernel_obc(&fl.iface, fl.fd);
            let max = if fl.fd { 64 } else { 8 };
            let long: Vec<Op> = Op::ALL
                .iter()
                .copied()
                .filter(|op| op.payload_size(Kind::Request).is_some_and(|n| n > max))
                .collect();
            let mut i = 0u32;
            while !stop_valid.load(Ordering::SeqCst) {
                let op = long[i as usize % long.len()];
                let m = Message::sample(Kind::Request, op.id(), 7 + i).expect("sample");
                match k.send_within(&unit_bytes(&m), Duration::from_secs(5)) {
                    Ok(()) => sent_isotp.lock().expect("lock").push(m),
                    Err(e) => isotp_errors
                        .lock()
                        .expect("lock")
                        .push(format!("{m:?}: {e}")),
                }
                i += 1;
                std::thread::sleep(Duration::from_millis(20));
            }
        });
        // ---- the flood
        let tools: Vec<Tool> = fl
            .gens
            .iter()
            .map(|args| {
                let tool = Tool::spawn(
                    "cangen",
                    Command::new("cangen")
                        .arg(&fl.iface)
                        .args(args)
                        .stdout(Stdio::null()),
                )
                .expect("spawn cangen");
                // At the lowest priority, so the receiver (and the valid senders) get the CPU
                // when they have work: cangen still writes as fast as it can.
                let st = Command::new("renice")
                    .args(["19", "-p", &tool.id().to_string()])
                    .stdout(Stdio::null())
                    .status()
                    .expect("renice");
                assert!(st.success(), "renice: {st:?}");
                tool
            })
            .collect();
        progress(&format!("{}: flooding for {} s", fl.iface, fl.secs));
        std::thread::sleep(Duration::from_secs(fl.secs));
        progress("stopping cangen");
        for t in tools {
            let status = t.interrupt(Duration::from_secs(5)).expect("stop cangen");
            assert!(status.success(), "cangen failed: {status:?}");
        }
        stop_valid.store(true, Ordering::SeqCst);
        progress("stopping the valid senders");
        single.join().expect("single-frame sender");
        iso.join().expect("ISO-TP sender");
        progress("senders stopped");
        let sock = CanFdSocket::open(&fl.iface).expect("sentinel socket");
        if let Some(m) = &fl.after {
            // Let the receiver work off its queue first: an FF of ours behind queued junk
            // would meet the FC (overflow) our endpoint sends to a junk FF.
            let b = CanFrame::new(SENTINEL_ID, true, BARRIER).expect("barrier");
            while !barrier.load(Ordering::SeqCst) && !rx.is_finished() {
                write_any(&sock, &from_proto(&b).expect("frame")).expect("barrier");
                std::thread::sleep(Duration::from_millis(200));
            }
            let k = kernel_obc(&fl.iface, fl.fd);
            k.send_within(&unit_bytes(m), Duration::from_secs(5))
                .expect("the request after the flood");
            // (the receiver reads on until the bus has been quiet for 500 ms)
        }
        over.store(true, Ordering::SeqCst);
        progress("sending the sentinel");
        // The sentinel may be dropped while the queue is still full: repeat it.
        let f = CanFrame::new(SENTINEL_ID, true, SENTINEL).expect("sentinel");
        while !done.load(Ordering::SeqCst) && !rx.is_finished() {
            write_any(&sock, &from_proto(&f).expect("frame")).expect("sentinel");
            std::thread::sleep(Duration::from_millis(200));
        }
        progress("waiting for the receiver");
        rx.join().expect("the receiver panicked")
    });
    let carried = if_stat(&fl.iface, "tx_packets").expect("tx_packets") - tx_before;
    let sent_isotp = sent_isotp.into_inner().expect("lock");
    let isotp_frames_sent = sent_isotp
        .iter()
        .map(|m| isotp_frames(unit_bytes(m).len(), fl.fd))
        .sum();
    Outcome {
        tally,
        carried,
        sent_single: sent_single.into_inner().expect("lock"),
        sent_isotp,
        isotp_send_errors: isotp_errors.into_inner().expect("lock"),
        isotp_frames_sent,
        stats,
    }
}

/// How many of `want` appear in `got` in order (a greedy subsequence match).
fn in_order(want: &[Message], got: &[Message]) -> usize {
    let mut it = got.iter();
    want.iter()
        .take_while(|w| it.by_ref().any(|g| g == *w))
        .count()
}

fn check(fl: &Flood, r: &Outcome) {
    let t = &r.tally;
    eprintln!(
        "{}: {} s, carried {}, received {}, kernel-dropped {}, own FCs {}, remote {}, \
         unrepresentable {}; endpoint {:?}; errors {:?}; ISO-TP timeouts {}; junk by (id, len) {:?}; \
         valid single {} sent, ISO-TP {} sent (send errors {:?}), {} messages decoded",
        fl.iface,
        fl.secs,
        r.carried,
        t.total,
        t.dropped,
        t.own_sent,
        t.remote,
        t.unrepresentable,
        r.stats,
        t.errors,
        t.timeouts,
        t.junk_by_len,
        r.sent_single.len(),
        r.sent_isotp.len(),
        r.isotp_send_errors,
        t.decoded.len()
    );
    assert!(t.sentinels > 0);
    // The kernel's books.
    assert_eq!(
        t.total + u64::from(t.dropped),
        r.carried - t.own_sent,
        "received + dropped != carried - own"
    );
    // A flood: the junk outnumbers the valid traffic many times over (the rate itself depends
    // on the machine's load and is only reported).
    let valid = (r.sent_single.len() as u64) + r.isotp_frames_sent;
    assert!(
        t.total > 3 * valid,
        "a flood? {} frames, {valid} valid",
        t.total
    );
    // The endpoint's counters against the test's tally.
    assert_eq!(r.stats.messages, t.messages, "messages");
    assert_eq!(r.stats.bad, t.bad, "bad");
    assert_eq!(
        r.stats.messages + r.stats.bad + t.none,
        t.fed,
        "every frame fed has an outcome"
    );
    assert_eq!(
        r.stats.ignored, t.not_addressed,
        "ignored = not addressed (test's arithmetic)"
    );
    assert!(t.bad > 0, "the junk produced no bad frames");
    // Junk aimed at the unit: every wrong length is a BadLength of that command.
    for &(id, cmd, size) in fl.junk {
        let wrong: u64 = t
            .junk_by_len
            .iter()
            .filter(|((i, len), _)| *i == id && *len != size)
            .map(|(_, n)| n)
            .sum();
        assert!(wrong > 0, "{id:08X}: no junk of a wrong length");
        assert_eq!(
            t.bad_length.get(&cmd).copied().unwrap_or(0),
            wrong,
            "{id:08X}: BadLength count"
        );
    }
    // Valid traffic.
    let found = in_order(&r.sent_single, &t.decoded);
    let dropped = u64::from(t.dropped);
    assert!(!r.sent_single.is_empty());
    if dropped == 0 {
        assert_eq!(
            found,
            r.sent_single.len(),
            "single-frame requests decoded in order"
        );
    } else {
        assert!(
            found as u64 + dropped >= r.sent_single.len() as u64,
            "found {found}"
        );
    }
    if fl.isotp {
        assert!(!r.sent_isotp.is_empty(), "no ISO-TP request went out");
        let found = in_order(&r.sent_isotp, &t.decoded);
        // A random 29-bit cangen frame hits the ISO-TP id with probability 2^-29 per frame
        // and would break a transfer in progress: only then may one be lost.
        let junk_on_isotp = t.isotp_frames > r.isotp_frames_sent;
        if dropped == 0 && !junk_on_isotp {
            assert!(
                r.isotp_send_errors.is_empty(),
                "kernel send errors: {:?}",
                r.isotp_send_errors
            );
            assert_eq!(
                found,
                r.sent_isotp.len(),
                "ISO-TP requests decoded in order"
            );
            assert_eq!(t.isotp_frames, r.isotp_frames_sent, "ISO-TP frames");
        } else {
            eprintln!(
                "junk on the ISO-TP id or kernel drops: {found} of {} ISO-TP requests",
                r.sent_isotp.len()
            );
        }
    }
}

fn args(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

fn junk_targets() -> Vec<(u32, CommandId, usize)> {
    // SetDateTime (6 bytes) and Identify (no payload): random lengths 0..8 at their ids.
    [Op::SetDateTime, Op::Identify]
        .into_iter()
        .map(|op| {
            (
                request_id(op),
                op.id(),
                op.payload_size(Kind::Request).unwrap_or(0),
            )
        })
        .collect()
}

#[test]
fn classic_flood_with_valid_traffic_interleaved() {
    let junk = junk_targets();
    let mut gens = vec![
        args(&["-g", "0", "-p", "10"]),             // random 11-bit frames
        args(&["-g", "0", "-p", "10", "-e"]),       // random 29-bit frames
        args(&["-g", "0", "-p", "10", "-e", "-R"]), // 29-bit remote frames
    ];
    for (id, _, _) in &junk {
        gens.push(args(&[
            "-g",
            "0",
            "-p",
            "10",
            "-e",
            "-I",
            &format!("{id:08X}"),
        ]));
    }
    let fl = Flood {
        iface: can_if(),
        fd: false,
        secs: secs("VCAN_PROTO_FLOOD_SECS", 10),
        gens,
        junk: &junk,
        isotp: true,
        after: None,
    };
    let r = run(&fl);
    check(&fl, &r);
}

#[test]
fn fd_flood_with_valid_traffic_interleaved() {
    let junk = junk_targets();
    let mut gens = vec![
        args(&["-g", "0", "-p", "10", "-m"]), // mixed classic/FD, 11/29-bit, BRS/ESI, remote
    ];
    for (id, _, _) in &junk {
        gens.push(args(&[
            "-g",
            "0",
            "-p",
            "10",
            "-f",
            "-e",
            "-I",
            &format!("{id:08X}"),
        ]));
    }
    let fl = Flood {
        iface: canfd_if(),
        fd: true,
        secs: secs("VCAN_PROTO_FD_FLOOD_SECS", 5),
        gens,
        junk: &junk,
        isotp: true,
        after: None,
    };
    let r = run(&fl);
    check(&fl, &r);
}

/// Junk on the unit's ISO-TP channel itself (random PCIs: SFs, FFs — some announcing more
/// than 259 bytes, answered with FC overflow —, stray CFs and FCs): every frame has an
/// outcome, nothing panics, and afterwards a valid multi-frame request still gets through.
#[test]
fn junk_on_the_isotp_channel_then_a_valid_transfer() {
    let iface = can_if();
    let fl = Flood {
        iface: iface.clone(),
        fd: false,
        secs: secs("VCAN_PROTO_ISOTP_JUNK_SECS", 3),
        gens: vec![
            args(&[
                "-g",
                "0",
                "-p",
                "10",
                "-e",
                "-I",
                &format!("{TO_UNIT:08X}"),
                "-L",
                "8",
            ]),
            args(&["-g", "0", "-p", "10", "-e", "-I", &format!("{TO_UNIT:08X}")]),
        ],
        junk: &[],
        isotp: false,
        after: Some(Message::sample(Kind::Request, Op::HilSetSunSensors.id(), 3).expect("sample")),
    };
    let r = run(&fl);
    let t = &r.tally;
    eprintln!(
        "{iface} ISO-TP junk: received {}, dropped {}, own FCs {}, endpoint {:?}, errors {:?}, \
         timeouts {}, in progress/ignored {}",
        t.total, t.dropped, t.own_sent, r.stats, t.errors, t.timeouts, t.none
    );
    assert_eq!(t.total + u64::from(t.dropped), r.carried - t.own_sent);
    assert_eq!(r.stats.messages + r.stats.bad + t.none, t.fed);
    assert_eq!(r.stats.ignored, t.not_addressed);
    assert!(t.errors.contains_key("BadPci") || t.errors.contains_key("UnexpectedFrame"));
    assert!(t.own_sent > 0, "no FC answered a junk FF");
    // Recovery: the request sent after the junk stopped was decoded by the same endpoint.
    let after = fl.after.expect("after");
    assert_eq!(
        t.decoded.last(),
        Some(&after),
        "the endpoint did not recover"
    );
}
