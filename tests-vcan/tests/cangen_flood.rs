//! `cangen` floods the bus at full rate (no gap) for a few seconds while a receiver counts every
//! frame by kind. Nothing may panic, every frame must be well formed, and the books must
//! balance exactly: frames received + frames the kernel dropped on the receiver's full queue
//! (SO_RXQ_OVFL) = frames the interface carried (its `tx_packets` counter).
//!
//! `VCAN_FLOOD_SECS` sets the duration (default 3 s).

use adcs_hil_vcan_tests::proc::Tool;
use adcs_hil_vcan_tests::rxq::{CountingReceiver, RawFrame, FD_BRS, FD_ESI};
use adcs_hil_vcan_tests::{can_if, canfd_if, if_stat};
use socketcan::{CanDataFrame, CanSocket, EmbeddedFrame, ExtendedId, Id, Socket};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// The last frame of every flood: once it is read, everything before it has been accounted for.
const SENTINEL_ID: u32 = 0x1FFF_FFF0;

fn flood_secs() -> u64 {
    std::env::var("VCAN_FLOOD_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3)
}

#[derive(Debug, Default)]
struct Tally {
    total: u64,
    standard: u64,
    extended: u64,
    remote: u64,
    fd: u64,
    brs: u64,
    esi: u64,
    error: u64,
    sentinel: bool,
    dropped: u32,
}

impl Tally {
    fn add(&mut self, f: &RawFrame) {
        self.total += 1;
        if f.is_error() {
            self.error += 1;
            return;
        }
        if f.is_extended() {
            self.extended += 1;
        } else {
            self.standard += 1;
        }
        if f.is_remote() {
            self.remote += 1;
            assert!(!f.fd, "FD frames have no remote form: {f:?}");
        }
        if f.fd {
            self.fd += 1;
            self.brs += u64::from(f.flags & FD_BRS != 0);
            self.esi += u64::from(f.flags & FD_ESI != 0);
        } else {
            assert!(f.len <= 8, "classic frame longer than 8: {f:?}");
        }
        if f.is_extended() && f.raw_id() == SENTINEL_ID {
            self.sentinel = true;
        }
    }
}

/// Runs the cangen processes given by `gens` on `iface` for the flood duration, receiving on a
/// second thread; then sends sentinels until the receiver has one, and returns the tally and the
/// number of frames the interface carried meanwhile.
fn flood(iface: &str, gens: &[&[&str]]) -> (Tally, u64) {
    let rx_ready = AtomicBool::new(false);
    let rx_done = AtomicBool::new(false);
    let tx_before = if_stat(iface, "tx_packets").expect("tx_packets");
    let tally = std::thread::scope(|s| {
        let rx = s.spawn(|| {
            let mut r =
                CountingReceiver::open(iface, 64 << 20, Duration::from_secs(5)).expect("receiver");
            rx_ready.store(true, Ordering::SeqCst);
            let mut t = Tally::default();
            while !t.sentinel {
                match r.recv().expect("recv") {
                    Some(f) => t.add(&f),
                    None => panic!("no frame for 5 s (sentinel lost?); tally so far {t:?}"),
                }
            }
            rx_done.store(true, Ordering::SeqCst);
            // Only sentinels can follow: the queue had drained up to the first one.
            r.set_timeout(Duration::from_millis(500)).expect("timeout");
            while let Some(f) = r.recv().expect("recv") {
                t.add(&f);
            }
            t.dropped = r.dropped();
            t
        });
        while !rx_ready.load(Ordering::SeqCst) {
            std::thread::sleep(Duration::from_millis(5));
        }
        let tools: Vec<Tool> = gens
            .iter()
            .map(|args| {
                Tool::spawn(
                    "cangen",
                    Command::new("cangen")
                        .arg(iface)
                        .args(*args)
                        .stdout(Stdio::null()),
                )
                .expect("spawn cangen")
            })
            .collect();
        std::thread::sleep(Duration::from_secs(flood_secs()));
        for t in tools {
            let status = t.interrupt(Duration::from_secs(5)).expect("stop cangen");
            // cangen ends on SIGINT with status 0: anything else is an error it reported
            // (e.g. a frame the interface refused).
            assert!(status.success(), "cangen failed: {status:?}");
        }
        // A sentinel could be dropped if the receiver's queue is still full: repeat it.
        let tx = CanSocket::open(iface).expect("sentinel socket");
        let id = Id::Extended(ExtendedId::new(SENTINEL_ID).expect("id"));
        let sentinel = CanDataFrame::new(id, &[0xEE]).expect("frame");
        while !rx_done.load(Ordering::SeqCst) && !rx.is_finished() {
            tx.write_frame_insist(&sentinel).expect("sentinel");
            std::thread::sleep(Duration::from_millis(200));
        }
        rx.join().expect("the receiver panicked")
    });
    let carried = if_stat(iface, "tx_packets").expect("tx_packets") - tx_before;
    eprintln!("{iface}: carried {carried}, {tally:?}");
    (tally, carried)
}

#[test]
fn classic_flood_is_fully_accounted_for() {
    // Random 11-bit frames and, in parallel, random 29-bit frames mixed with remote frames.
    let gen_std: &[&str] = &["-g", "0", "-p", "10"];
    let gen_ext: &[&str] = &["-g", "0", "-p", "10", "-e", "-R"];
    let gen_any: &[&str] = &["-g", "0", "-p", "10", "-e"];
    let (t, carried) = flood(&can_if(), &[gen_std, gen_ext, gen_any]);
    assert!(t.sentinel);
    assert_eq!(
        t.total + u64::from(t.dropped),
        carried,
        "received + dropped != carried: {t:?}"
    );
    assert!(t.standard > 0 && t.extended > 0 && t.remote > 0, "{t:?}");
    assert_eq!(t.fd, 0, "FD frame on the classic interface: {t:?}");
    assert_eq!(t.error, 0, "{t:?}");
}

#[test]
fn mixed_fd_flood_is_fully_accounted_for() {
    // -m mixes 11/29-bit, classic/FD, BRS/ESI and remote frames.
    let gen_mix: &[&str] = &["-g", "0", "-p", "10", "-m"];
    let (t, carried) = flood(&canfd_if(), &[gen_mix]);
    assert!(t.sentinel);
    assert_eq!(
        t.total + u64::from(t.dropped),
        carried,
        "received + dropped != carried: {t:?}"
    );
    assert!(t.fd > 0 && t.brs > 0 && t.esi > 0, "{t:?}");
    assert!(t.fd < t.total, "no classic frames in the mix: {t:?}");
    assert!(t.standard > 0 && t.extended > 0, "{t:?}");
    assert_eq!(t.error, 0, "{t:?}");
}

#[test]
fn drops_on_a_full_receive_queue_are_counted() {
    // The accounting above is only as good as the drop counter: overflow a tiny queue on
    // purpose and check that every frame is either received or counted as dropped.
    let iface = can_if();
    let mut r = CountingReceiver::open(&iface, 1, Duration::from_millis(300)).expect("receiver");
    let tx = CanSocket::open(&iface).expect("sender");
    const N: u32 = 2000;
    for i in 0..N {
        let id = Id::Extended(ExtendedId::new(0x0100_0000 + i).expect("id"));
        tx.write_frame_insist(&CanDataFrame::new(id, &i.to_be_bytes()).expect("frame"))
            .expect("write");
    }
    let mut got = Vec::new();
    while let Some(f) = r.recv().expect("recv") {
        got.push(f);
    }
    // The frames queued before the overflow carry the old count; a frame queued after it
    // carries the new one.
    let id = Id::Extended(ExtendedId::new(SENTINEL_ID).expect("id"));
    tx.write_frame_insist(&CanDataFrame::new(id, &[0xEE]).expect("frame"))
        .expect("sentinel");
    let last = r
        .recv()
        .expect("recv")
        .expect("sentinel after the overflow");
    assert_eq!(last.raw_id(), SENTINEL_ID);
    let dropped = r.dropped();
    eprintln!("queued {} of {N}, dropped {dropped}", got.len());
    assert!(dropped > 0, "a tiny queue took all {N} frames?");
    assert_eq!(got.len() as u64 + u64::from(dropped), u64::from(N));
    // What was kept is the head of the stream, in order.
    for (k, f) in got.iter().enumerate() {
        assert_eq!(f.raw_id(), 0x0100_0000 + k as u32);
    }
}
