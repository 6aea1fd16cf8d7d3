//! The UART link (`adcs_hil::link::serial`) over real pseudo-terminal pairs
//! (`serialport::TTYPort::pair`: the slave end raw, 115200 baud, 8N1): every message of the
//! unit's set round-trips; garbage, bit flips, truncated and endless frames are rejected,
//! counted, and cost at most the damaged frame; the writer paces bytes as a 115200-baud UART
//! (the only timing assertion, see `throughput_is_the_baud_rate`); a vanished peer is a clear
//! error, never a panic.

use adcs_hil::link::serial::{SerialConfig, SerialError, SerialLink, BITS_PER_BYTE};
use iadcs_protocol::uart;
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::Kind;
use serialport::TTYPort;
use std::time::{Duration, Instant};

const T: Duration = Duration::from_secs(10);

fn pair() -> (SerialLink, SerialLink) {
    let (master, slave) = TTYPort::pair().expect("pty pair");
    let cfg = SerialConfig::default();
    (
        SerialLink::from_port(master, cfg).expect("master link"),
        SerialLink::from_port(slave, cfg).expect("slave link"),
    )
}

/// Every message of the unit's set: every command with each kind it has, one sample each.
fn every_message(seed: u32) -> Vec<Message> {
    let mut v = Vec::new();
    for (i, op) in Op::ALL.iter().enumerate() {
        for kind in Kind::ALL {
            if op.payload_size(kind).is_some() {
                v.push(Message::sample(kind, op.id(), seed + i as u32).expect("sample"));
            }
        }
    }
    v
}

/// Sends `msgs` through `tx`, retrying while its queue is full.
fn send_all(tx: &SerialLink, msgs: &[Message]) {
    for m in msgs {
        loop {
            match tx.send(m) {
                Ok(()) => break,
                Err(SerialError::QueueFull(_)) => std::thread::sleep(Duration::from_millis(2)),
                Err(e) => panic!("send {m:?}: {e}"),
            }
        }
    }
}

fn send_raw(tx: &SerialLink, bytes: &[u8]) {
    for chunk in bytes.chunks(uart::MAX_WIRE) {
        loop {
            match tx.send_raw(chunk) {
                Ok(()) => break,
                Err(SerialError::QueueFull(_)) => std::thread::sleep(Duration::from_millis(2)),
                Err(e) => panic!("send raw: {e}"),
            }
        }
    }
}

fn recv_n(rx: &SerialLink, n: usize) -> Vec<Message> {
    let mut got = Vec::new();
    let deadline = Instant::now() + T + Duration::from_secs(n as u64 / 50);
    while got.len() < n {
        let left = deadline.saturating_duration_since(Instant::now());
        let f = rx
            .recv_timeout(left)
            .unwrap_or_else(|| panic!("{} of {n} frames, then nothing", got.len()));
        got.push(f.message().unwrap_or_else(|e| panic!("{f:?}: {e}")));
    }
    got
}

fn wire(m: &Message) -> Vec<u8> {
    let mut b = [0u8; uart::MAX_WIRE];
    let n = uart::encode(m, &mut b).expect("encode");
    b[..n].to_vec()
}

#[test]
fn every_framed_message_round_trips_both_ways() {
    let (a, b) = pair();
    let msgs = every_message(5);
    assert!(msgs.len() >= 300, "{} messages", msgs.len());
    // Both directions at once.
    std::thread::scope(|s| {
        s.spawn(|| send_all(&a, &msgs));
        s.spawn(|| send_all(&b, &msgs));
        let got_a = s.spawn(|| recv_n(&a, msgs.len()));
        let got_b = recv_n(&b, msgs.len());
        let got_a = got_a.join().expect("receiver");
        assert_eq!(got_b, msgs, "master -> slave");
        assert_eq!(got_a, msgs, "slave -> master");
    });
    let bytes: u64 = msgs.iter().map(|m| wire(m).len() as u64).sum();
    for (name, l) in [("master", &a), ("slave", &b)] {
        let st = l.stats();
        assert_eq!(st.tx_frames, msgs.len() as u64, "{name} {st:?}");
        assert_eq!(st.rx_frames, msgs.len() as u64, "{name} {st:?}");
        assert_eq!((st.tx_bytes, st.rx_bytes), (bytes, bytes), "{name} {st:?}");
        assert_eq!(st.rx_damaged() + st.rx_queue_full, 0, "{name} {st:?}");
        assert!(l.closed().is_none());
    }
    eprintln!("{} messages, {bytes} bytes each way", msgs.len());
}

/// A small deterministic generator (xorshift) for the damage.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

#[test]
fn damage_is_rejected_counted_and_costs_at_most_the_damaged_frame() {
    let (a, b) = pair();
    let msgs = every_message(11);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut stream = Vec::new();
    let mut expected = Vec::new();
    let (mut flips, mut cuts, mut garbage, mut endless) = (0u64, 0u64, 0u64, 0u64);
    for (i, m) in msgs.iter().enumerate() {
        // Every intact frame must come through, whatever surrounds it.
        stream.extend(wire(m));
        expected.push(*m);
        let victim = wire(&msgs[(i * 7 + 3) % msgs.len()]);
        match i % 4 {
            0 => {
                // One flipped bit anywhere inside the frame (not in its delimiters).
                let mut f = victim.clone();
                let k = 1 + rng.below(f.len() - 2);
                f[k] ^= 1 << rng.below(8);
                stream.extend(f);
                flips += 1;
            }
            1 => {
                // A frame cut short: its end never comes (the next frame's 00 closes it).
                let k = 2 + rng.below(victim.len() - 3);
                stream.extend(&victim[..k]);
                cuts += 1;
            }
            2 => {
                // Line noise: 1..40 random bytes.
                for _ in 0..1 + rng.below(40) {
                    stream.push(rng.next() as u8);
                }
                garbage += 1;
            }
            _ => {
                if i % 40 == 3 {
                    // A run longer than any frame without a delimiter (a babbling line).
                    stream.push(0);
                    stream.extend((0..400).map(|_| 1 + rng.below(255) as u8));
                    endless += 1;
                }
            }
        }
    }
    stream.extend(wire(&msgs[0]));
    expected.push(msgs[0]);
    std::thread::scope(|s| {
        s.spawn(|| send_raw(&a, &stream));
        let got = recv_n(&b, expected.len());
        assert_eq!(got, expected, "the intact frames, all of them, in order");
    });
    // Nothing else came through: no damaged frame was accepted.
    std::thread::sleep(Duration::from_millis(200));
    assert!(b.try_recv().is_none(), "an extra frame");
    let st = b.stats();
    eprintln!(
        "{} intact frames with {flips} bit flips, {cuts} cut frames, {garbage} noise bursts, \
         {endless} endless runs in {} bytes: {st:?}",
        expected.len(),
        stream.len()
    );
    assert_eq!(st.rx_bytes, stream.len() as u64);
    assert_eq!(st.rx_frames, expected.len() as u64);
    // Each flip and cut damages exactly one frame or splits it (a flip to 00, noise holding
    // 00s); the receiver counts at least one drop for each, and endless runs as oversize.
    assert!(
        st.rx_damaged() >= flips + cuts,
        "{} damaged < {flips} flips + {cuts} cuts",
        st.rx_damaged()
    );
    assert!(
        st.rx_bad_crc > 0 && st.rx_framing + st.rx_truncated > 0,
        "{st:?}"
    );
    assert_eq!(st.rx_oversize, endless, "{st:?}");
    assert!(b.closed().is_none());
}

/// The writer paces bytes as a 115200-baud UART: 10 bit times per byte, 11 520 B/s. A pty
/// moves bytes far faster, so this fails without pacing (by orders of magnitude).
///
/// The band is [0.80, 1.001] × 11 520 B/s, measured over more than 3 s from handing the frames
/// to the link to the last byte arriving:
/// - upper, 1.001: by construction the pacer never lets byte k start before k byte times after
///   the first; so N bytes cannot arrive before (N − 16) byte times, which bounds the rate by
///   N / (N − 16) = 1.0004 of the wire rate, whatever the machine's load.
/// - lower, 0.80: a loaded 2-core CI machine delays threads; late wake-ups inside the transfer
///   are caught up (the schedule does not slip), so only the delay of the very last write and
///   read counts: 0.80 tolerates 0.8 s of that over 3 s, while a pacer one bit slow per byte
///   (11 bit times, 0.91) or slipping on each late wake-up would show.
#[test]
fn throughput_is_the_baud_rate() {
    let (a, b) = pair();
    // The largest frame of the set (extended telemetry, 191 bytes), enough of them for 3.2 s
    // of wire time.
    let big = every_message(3)
        .into_iter()
        .max_by_key(|m| wire(m).len())
        .expect("a message");
    let frame_len = wire(&big).len();
    let n = (3.2 * 11_520.0 / frame_len as f64).ceil() as usize;
    let total = (n * frame_len) as f64;
    let start = Instant::now();
    let got = std::thread::scope(|s| {
        s.spawn(|| send_all(&a, &vec![big; n]));
        recv_n(&b, n)
    });
    let elapsed = start.elapsed().as_secs_f64();
    assert!(got.iter().all(|m| *m == big));
    let wire_rate = 115_200.0 / BITS_PER_BYTE as f64;
    let rate = total / elapsed;
    eprintln!(
        "{n} frames of {frame_len} bytes = {total} bytes in {elapsed:.3} s: {rate:.0} B/s \
         ({:.4} of {wire_rate} B/s)",
        rate / wire_rate
    );
    assert!(elapsed > 3.0, "measured over {elapsed} s");
    assert!(
        rate <= 1.001 * wire_rate,
        "faster than the wire: {rate:.0} B/s"
    );
    assert!(
        rate >= 0.80 * wire_rate,
        "far slower than the wire: {rate:.0} B/s"
    );
}

#[test]
fn a_vanished_peer_is_a_clear_error() {
    // The slave end goes away: the master's link closes with a reason, sends are refused.
    let (a, b) = pair();
    send_all(&b, &every_message(1)[..3]);
    assert_eq!(recv_n(&a, 3).len(), 3);
    drop(b);
    let deadline = Instant::now() + T;
    while a.closed().is_none() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    let why = a.closed().expect("the master link noticed the hang-up");
    eprintln!("master after the slave closed: {why}");
    let m = every_message(2)[0];
    match a.send(&m) {
        Err(SerialError::Closed(_)) => {}
        other => panic!("send on a closed link: {other:?}"),
    }
    // The other way round: the master end goes away under a slave link.
    let (a, b) = pair();
    drop(a);
    let deadline = Instant::now() + T;
    while b.closed().is_none() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(10));
    }
    let why = b.closed().expect("the slave link noticed the hang-up");
    eprintln!("slave after the master closed: {why}");
    assert!(matches!(b.send(&m), Err(SerialError::Closed(_))));
}

#[test]
fn a_path_that_is_not_a_serial_port_is_a_clear_error() {
    let e = SerialLink::open("/nonexistent/tty", SerialConfig::default())
        .err()
        .expect("an error");
    assert!(e.to_string().contains("/nonexistent/tty"), "{e}");
    let (master, _slave) = TTYPort::pair().expect("pair");
    let bad = SerialConfig {
        baud: 0,
        ..SerialConfig::default()
    };
    assert!(matches!(
        SerialLink::from_port(master, bad),
        Err(SerialError::BadConfig(_))
    ));
}

/// `SerialLink::open` by path (raw mode, 8N1, 115200 set through termios) on a socat pty pair
/// (`scripts/setup` installs socat): messages both ways.
#[test]
fn open_by_path_over_a_socat_pty_pair() {
    let dir = std::env::temp_dir().join(format!("adcs-hil-socat-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let (pa, pb) = (dir.join("a"), dir.join("b"));
    let mut socat = std::process::Command::new("socat")
        .arg("-d")
        .arg(format!("pty,raw,echo=0,link={}", pa.display()))
        .arg(format!("pty,raw,echo=0,link={}", pb.display()))
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("socat (installed by scripts/setup)");
    let deadline = Instant::now() + T;
    while !(pa.exists() && pb.exists()) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(20));
    }
    let result = std::panic::catch_unwind(|| {
        let cfg = SerialConfig::default();
        let a = SerialLink::open(&pa.to_string_lossy(), cfg).expect("open a");
        let b = SerialLink::open(&pb.to_string_lossy(), cfg).expect("open b");
        let msgs = every_message(21);
        let msgs = &msgs[..40];
        std::thread::scope(|s| {
            s.spawn(|| send_all(&a, msgs));
            s.spawn(|| send_all(&b, msgs));
            let got_a = s.spawn(|| recv_n(&a, msgs.len()));
            assert_eq!(recv_n(&b, msgs.len()), msgs, "a -> b");
            assert_eq!(got_a.join().expect("receiver"), msgs, "b -> a");
        });
        assert_eq!(b.stats().rx_damaged(), 0);
    });
    let _ = socat.kill();
    let _ = socat.wait();
    let _ = std::fs::remove_dir_all(&dir);
    if let Err(p) = result {
        std::panic::resume_unwind(p);
    }
}

/// The wire bit-flip fault (issue 5) reaches the wire: a gyro with `BitFlips` injected marks
/// its frames with the bit error rate, the link flips bits of those frames' wire bytes
/// ([`SerialLink::send_with_bit_errors`]), and the receiver on the other tty drops and counts
/// the damaged ones while every frame it does deliver is one that was sent unflipped; after the
/// fault is cleared every frame arrives again and nothing more is damaged.
#[test]
fn the_bit_flip_fault_damages_frames_on_the_wire_until_cleared() {
    use adcs_hil::devices::config::DevicesConfig;
    use adcs_hil::devices::faults::{BitFlipper, FaultKind, FaultTag};
    use adcs_hil::devices::gyro::GyroTruth;
    use adcs_hil::devices::{DeviceId, Devices};
    use adcs_hil::time::ns_from_s;
    use adcs_hil::time::SimTime;
    use nalgebra::{UnitQuaternion, Vector3};

    const SEED: u64 = 7;
    const BER: f64 = 1.5e-3; // per bit: a ~85-byte wire frame is hit with probability ~0.64
    let mut d = Devices::new(&DevicesConfig::default(), &UnitQuaternion::identity(), SEED)
        .expect("default devices");
    d.inject(
        DeviceId::Gyro1,
        FaultKind::BitFlips {
            bit_error_rate: BER,
        },
    )
    .expect("inject");
    let truth = GyroTruth {
        omega_a_radps: Vector3::new(0.01, -0.02, 0.005),
    };
    let op = Op::ALL
        .iter()
        .copied()
        .find(|op| op.name() == "GetSensorTm")
        .expect("GetSensorTm");
    let mut flipper = BitFlipper::new(SEED, DeviceId::Gyro1);
    // Room for every frame in both queues: received frames wait until the sending is done, and
    // no send is refused and retried (a retry would draw new flips), so the run is repeatable.
    let (master, slave) = TTYPort::pair().expect("pty pair");
    let cfg = SerialConfig {
        rx_queue: 1024,
        tx_queue: 1024,
        ..SerialConfig::default()
    };
    let a = SerialLink::from_port(master, cfg).expect("master link");
    let b = SerialLink::from_port(slave, cfg).expect("slave link");
    // Sends one sensor-telemetry frame per fresh gyro frame over [t0, t0 + secs); returns the
    // messages sent unflipped, the number sent with flips and the bits flipped.
    let mut run = |d: &mut Devices, t0: i64, secs: f64, seed0: u32, faulty: bool| {
        let (mut clean, mut hit, mut bits) = (Vec::new(), 0u64, 0u64);
        let mut t = t0;
        let mut k = seed0;
        while t < t0 + ns_from_s(secs) {
            let o = d.gyro1.sample(&truth, SimTime::from_ns(t));
            t += 10_000_000;
            if !o.fresh {
                continue;
            }
            assert_eq!(o.faults.contains(FaultTag::BitFlips), faulty, "{o:?}");
            assert_eq!(o.bit_error_rate, if faulty { BER } else { 0.0 });
            let m = Message::sample(Kind::Telemetry, op.id(), k).expect("sample");
            k += 1;
            let n = loop {
                match a.send_with_bit_errors(&m, &mut flipper, o.bit_error_rate) {
                    Ok(n) => break n,
                    Err(SerialError::QueueFull(_)) => std::thread::sleep(Duration::from_millis(2)),
                    Err(e) => panic!("send: {e}"),
                }
            };
            if n == 0 {
                clean.push(m);
            } else {
                hit += 1;
                bits += u64::from(n);
            }
        }
        (clean, hit, bits, t)
    };
    // Drains what arrives until the line has been quiet for 300 ms.
    let drain = |rx: &SerialLink| {
        let mut got = Vec::new();
        while let Some(f) = rx.recv_timeout(Duration::from_millis(300)) {
            got.push(f.message().expect("an intact frame decodes"));
        }
        got
    };

    let (clean, hit, bits, t) = run(&mut d, 0, 30.0, 0, true);
    let got = drain(&b);
    let st = b.stats();
    eprintln!(
        "faulty: {} clean + {hit} flipped frames ({bits} bits); delivered {}; {st:?}",
        clean.len(),
        got.len()
    );
    assert!(
        clean.len() + hit as usize >= 290,
        "a frame every 0.1 s for 30 s"
    );
    assert!(
        hit >= 100 && clean.len() >= 50,
        "{hit} hit, {} clean",
        clean.len()
    );
    assert_eq!(a.stats().tx_bits_flipped, bits);
    assert_eq!(a.stats().tx_queue_full, 0);
    // No damaged frame is accepted: what arrives is, in order, a subsequence of the frames
    // sent unflipped (a flip in a delimiter may also take its unflipped neighbour with it).
    let mut it = clean.iter();
    for m in &got {
        assert!(
            it.any(|c| c == m),
            "a delivered frame that was not sent clean: {m:?}"
        );
    }
    assert!(
        got.len() * 10 >= clean.len() * 9,
        "{} of {} clean frames",
        got.len(),
        clean.len()
    );
    assert!(
        st.rx_damaged() >= hit / 2,
        "{} damaged for {hit} hit frames",
        st.rx_damaged()
    );
    assert_eq!(st.rx_queue_full, 0, "{st:?}");

    d.clear(DeviceId::Gyro1, FaultTag::BitFlips);
    let (clean2, hit2, _, _) = run(&mut d, t, 10.0, 1000, false);
    let got2 = drain(&b);
    assert_eq!(hit2, 0);
    assert!(clean2.len() >= 95, "{}", clean2.len());
    assert_eq!(got2, clean2, "after the clear every frame arrives");
    assert_eq!(
        b.stats().rx_damaged(),
        st.rx_damaged(),
        "no damage after the clear"
    );
}
