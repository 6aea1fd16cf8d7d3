//! The daemon's CAN link (`adcs_hil::link::can::CanLink`) on real SocketCAN, classic on
//! `vcan0` and FD on `vcanfd0`, against peers that are not the link's own code:
//!
//! - single-frame requests from an OBC `can::Endpoint` on a raw socket, answered by the link
//!   with a canned single-frame Response that the peer decodes;
//! - ISO-TP requests from a kernel `can-isotp` socket (SPEC §5.2 options; FF + CF classic, an
//!   escaped SF and a long FF + CFs on FD), and a multi-frame Response the kernel reassembles;
//!   its consecutive frames come no earlier than their time on the wire at 500 kbit/s;
//! - junk in between, written by the test (each kind once) and by `cangen -g 0 -I r -L r`,
//!   counted by kind, after which valid requests are still served;
//! - `ip link set vcan0 down` / `up`: counted, and served again without a new link.

use adcs_hil::link::can::wire::{frame_bits, Pacer};
use adcs_hil::link::can::{CanConfig, CanLink, CanStats, RxMessage};
use adcs_hil_vcan_tests::bus::{from_proto, write_any, Driver, Monitor};
use adcs_hil_vcan_tests::isotp::{KernelIsoTp, KernelIsoTpOpts};
use adcs_hil_vcan_tests::{can_if, canfd_if, wait_until};
use iadcs_protocol::can::{self, CanFrame, Endpoint, Role};
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::{Error, Kind};
use socketcan::{CanAnyFrame, CanFdSocket, CanRemoteFrame, EmbeddedFrame, ExtendedId, Socket};
use std::process::Command;
use std::time::{Duration, Instant};

const TO_UNIT: u32 = 0x18DA_30F1;
const TO_OBC: u32 = 0x18DA_F130;
const WAIT: Duration = Duration::from_secs(5);

fn link(iface: &str, fd: bool) -> CanLink {
    CanLink::open(CanConfig {
        iface: iface.to_owned(),
        fd,
        ..CanConfig::default()
    })
    .expect("open the CAN link")
}

fn obc_endpoint(fd: bool) -> Endpoint {
    Endpoint::new(
        Role::Obc,
        if fd {
            can::Config::FD
        } else {
            can::Config::CLASSIC
        },
    )
}

fn sample(kind: Kind, op: Op, seed: u32) -> Message {
    Message::sample(kind, op.id(), seed).expect("sample")
}

fn unit_bytes(m: &Message) -> Vec<u8> {
    let mut b = [0u8; iadcs_protocol::MAX_MESSAGE];
    let n = m.encode_unit(&mut b).expect("encode");
    b[..n].to_vec()
}

fn recv(link: &CanLink) -> RxMessage {
    link.recv_timeout(WAIT).expect("a request within 5 s")
}

/// Waits until the link's counters satisfy `cond`.
fn wait_stats(link: &CanLink, what: &str, cond: impl Fn(&CanStats) -> bool) {
    wait_until(WAIT, what, || Ok(cond(&link.stats())))
        .unwrap_or_else(|e| panic!("{e}: {:#?}", link.stats()));
}

/// One request and its answer through an OBC endpoint on a raw socket, all single frames.
fn single_frame_round_trip(iface: &str, fd: bool, link: &CanLink) {
    let mut obc = Driver::open(iface, obc_endpoint(fd)).expect("peer socket");
    let req = sample(Kind::Request, Op::SetDateTime, 5);
    let now = obc.now_us();
    obc.engine.send(&req, now).expect("queue request");
    obc.pump(false, WAIT).expect("send request");
    let got = recv(link);
    assert_eq!(
        (got.kind, got.source, got.isotp),
        (Kind::Request, 0xF1, false)
    );
    assert_eq!(got.message().expect("decodes"), req);
    let canned = sample(Kind::Response, Op::SetDateTime, 0);
    link.send(&canned).expect("send response");
    let answer = obc.pump(true, WAIT).expect("receive response");
    assert_eq!(answer, Some(canned));
}

fn kernel_obc(iface: &str, fd: bool) -> KernelIsoTp {
    KernelIsoTp::open_with(
        iface,
        ExtendedId::new(TO_OBC).expect("id"),
        ExtendedId::new(TO_UNIT).expect("id"),
        &KernelIsoTpOpts::SPEC.with_fd(fd),
    )
    .expect("kernel ISO-TP socket")
}

/// ISO-TP both ways with the kernel's implementation; the response's CFs paced.
fn isotp_round_trip(iface: &str, fd: bool, link: &CanLink) {
    let k = kernel_obc(iface, fd);
    // SetDateTime's 9-byte SDU: FF + CF on classic, an escaped SF (00 09 …) on FD.
    let req = sample(Kind::Request, Op::SetDateTime, 9);
    k.send(&unit_bytes(&req)).expect("kernel send");
    let got = recv(link);
    assert!(got.isotp, "{got:?}");
    assert_eq!(got.message().expect("decodes"), req);
    // Longer than one FD frame: FF + CFs on both; a bad length the link still delivers.
    let mut long = unit_bytes(&req);
    long.resize(100, 0xA5);
    k.send(&long).expect("kernel send long");
    let got = recv(link);
    assert!(matches!(
        got.message(),
        Err(Error::BadLength {
            expected: 6,
            got: 97,
            ..
        })
    ));
    // The 74-byte sensor response: FF + 11 CFs classic, FF + 1 CF FD.
    let monitor = Monitor::open(iface).expect("monitor");
    let resp = sample(Kind::Response, Op::GetSensorTm, 3);
    link.send(&resp).expect("send sensor response");
    let sdu = k.recv(WAIT).expect("kernel receives the response");
    assert_eq!(Message::decode_unit(&sdu).expect("decodes"), resp);
    let seen = monitor.drain().expect("monitor");
    let fc = seen
        .iter()
        .position(|s| s.frame.id() == TO_UNIT)
        .expect("the kernel's FC");
    let cfs: Vec<_> = seen[fc + 1..]
        .iter()
        .filter(|s| s.frame.id() == TO_OBC)
        .collect();
    assert_eq!(cfs.len(), if fd { 1 } else { 11 }, "{seen:#?}");
    // Each CF is released when complete on the wire, the first one frame time after the FC
    // reached the link: the last comes no earlier than all their wire times after the FC.
    let pacer = Pacer::new(500_000, 2_000_000);
    let wire: Duration = cfs
        .iter()
        .map(|s| pacer.wire_time(frame_bits(&s.frame)))
        .sum();
    let last = cfs.last().expect("a CF").t;
    let took = last
        .duration_since(seen[fc].t)
        .expect("ordered time stamps");
    println!(
        "{iface}: {} CFs in {took:?} after the FC (wire time {wire:?})",
        cfs.len()
    );
    assert!(took >= wire, "{took:?} < {wire:?}");
}

/// Writes `f` (a classic, FD or remote frame) from a raw socket.
fn write(sock: &CanFdSocket, f: CanAnyFrame) {
    write_any(sock, &f).expect("write junk");
}

fn frame(line: &str) -> CanAnyFrame {
    from_proto(&CanFrame::from_candump(line).expect("candump line")).expect("frame")
}

/// One junk frame of each kind; the link counts each where it belongs.
fn junk_by_kind(iface: &str, fd: bool, link: &CanLink) {
    let sock = CanFdSocket::open(iface).expect("junk socket");
    let before = link.stats();
    write(&sock, frame("123#00")); // 11-bit
    write(&sock, frame("0CAA0531#6553F10001F4")); // another node
    write(&sock, frame("0DAA0530#00")); // a Response under the unit's node
    write(&sock, frame("18DA31F1#0100")); // ISO-TP to another node
    let remote = CanRemoteFrame::new_remote(ExtendedId::new(0x0CAA_3530).expect("id"), 0);
    write(&sock, CanAnyFrame::Remote(remote.expect("remote frame")));
    write(&sock, frame("18DA3022#0100")); // ISO-TP to the unit from another node
                                          // A CF while idle (an FD frame on the FD link's channel).
    write(
        &sock,
        frame(if fd {
            "18DA30F1##12100000000000000"
        } else {
            "18DA30F1#2100000000000000"
        }),
    );
    write(&sock, frame("0CAA0530#6553F10001")); // SetDateTime, 5 bytes: delivered, BadLength
    write(&sock, frame("0C770130#0102")); // an unknown command: delivered, UnknownId
    let mut n = 9;
    if fd {
        write(&sock, frame("18DA30F1#0100")); // classic on the FD channel
        n += 1;
    }
    wait_stats(link, "the junk counted", |s| {
        s.rx_frames >= before.rx_frames + n
    });
    let bad_length = recv(link);
    assert!(matches!(bad_length.message(), Err(Error::BadLength { .. })));
    let unknown = recv(link);
    assert!(matches!(unknown.message(), Err(Error::UnknownId(_))));
    let s = link.stats();
    let d = |f: fn(&CanStats) -> u64| f(&s) - f(&before);
    assert_eq!(d(|s| s.rx_frames), n);
    assert_eq!(d(|s| s.rx_not_for_unit), 4);
    assert_eq!(d(|s| s.rx_remote), 1);
    assert_eq!(d(|s| s.rx_other_peer), 1);
    assert_eq!(d(|s| s.rx_isotp_malformed), 1);
    assert_eq!(d(|s| s.rx_bad_length), 1);
    assert_eq!(d(|s| s.rx_unknown_command), 1);
    assert_eq!(d(|s| s.rx_requests), 2);
    assert_eq!(d(|s| s.rx_wrong_format), u64::from(fd));
    assert_eq!(s.peers_seen, 2, "the OBC and 0x22");
}

/// `cangen -g 0 -I r -L r`: random 11-bit frames as fast as it can, all counted as not for
/// the unit; a valid request afterwards is still answered.
fn cangen_burst(iface: &str, fd: bool, link: &CanLink) {
    let before = link.stats();
    let out = Command::new("cangen")
        .args([iface, "-g", "0", "-I", "r", "-L", "r", "-n", "2000"])
        .output()
        .expect("run cangen");
    assert!(out.status.success(), "cangen: {out:?}");
    std::thread::sleep(Duration::from_millis(200));
    let s = link.stats();
    let frames = s.rx_frames - before.rx_frames;
    println!("{iface}: cangen burst: {frames} of 2000 frames read");
    assert!(frames > 0);
    assert_eq!(s.rx_not_for_unit - before.rx_not_for_unit, frames);
    assert_eq!(s.rx_requests, before.rx_requests);
    single_frame_round_trip(iface, fd, link);
}

fn serve(iface: &str, fd: bool) {
    let link = link(iface, fd);
    single_frame_round_trip(iface, fd, &link);
    isotp_round_trip(iface, fd, &link);
    junk_by_kind(iface, fd, &link);
    cangen_burst(iface, fd, &link);
    isotp_round_trip(iface, fd, &link);
    let s = link.stats();
    println!("{iface}: {s:#?}");
    assert_eq!(s.rx_queue_full + s.tx_queue_full + s.tx_dropped_busy, 0);
    assert_eq!(
        s.rx_isotp_timeouts + s.tx_isotp_timeouts + s.tx_isotp_aborted,
        0
    );
    assert_eq!((s.link_down, s.link_up), (0, 0));
    assert_eq!(link.closed(), None);
}

#[test]
fn classic_link_on_vcan0_serves_single_frames_iso_tp_and_counts_junk() {
    serve(&can_if(), false);
}

#[test]
fn fd_link_on_vcanfd0_serves_single_frames_iso_tp_and_counts_junk() {
    serve(&canfd_if(), true);
}

fn ip_link(iface: &str, state: &str) {
    let st = Command::new("/usr/sbin/ip")
        .args(["link", "set", iface, state])
        .status()
        .expect("run ip");
    assert!(st.success(), "ip link set {iface} {state}");
}

/// Brings the interface back up even if the test fails half-way.
struct UpAgain(String);

impl Drop for UpAgain {
    fn drop(&mut self) {
        let _ = Command::new("/usr/sbin/ip")
            .args(["link", "set", &self.0, "up"])
            .status();
    }
}

#[test]
fn an_interface_that_goes_down_and_up_is_served_again() {
    let iface = can_if();
    let link = link(&iface, false);
    single_frame_round_trip(&iface, false, &link);
    let _guard = UpAgain(iface.clone());
    let t0 = Instant::now();
    ip_link(&iface, "down");
    wait_stats(&link, "the link to notice the interface down", |s| {
        s.link_down == 1
    });
    println!("down noticed after {:?}: {:?}", t0.elapsed(), link.down());
    assert!(link.down().is_some());
    assert_eq!(link.closed(), None);
    // A message sent while down is dropped and counted, not sent later.
    link.send(&sample(Kind::Response, Op::SetDateTime, 0))
        .expect("queue while down");
    wait_stats(&link, "the dropped message counted", |s| {
        s.tx_dropped_down == 1
    });
    std::thread::sleep(Duration::from_millis(300));
    let t1 = Instant::now();
    ip_link(&iface, "up");
    wait_stats(&link, "the link to come back", |s| s.link_up == 1);
    println!("up again after {:?}", t1.elapsed());
    assert_eq!(link.down(), None);
    single_frame_round_trip(&iface, false, &link);
    isotp_round_trip(&iface, false, &link);
    // Twice more, quickly.
    for k in 2..=3 {
        ip_link(&iface, "down");
        wait_stats(&link, "down again", |s| s.link_down == k);
        ip_link(&iface, "up");
        wait_stats(&link, "up again", |s| s.link_up == k);
        single_frame_round_trip(&iface, false, &link);
    }
    // Four single-frame answers, two FCs and the 12-frame response; the dropped one never.
    // The link counts a frame after write(2) returns, which can be after the peer read it.
    wait_stats(&link, "every written frame counted", |s| {
        s.tx_frames >= 4 + 2 + 12
    });
    let s = link.stats();
    println!("{s:#?}");
    assert_eq!(s.tx_frames, 4 + 2 + 12);
}
