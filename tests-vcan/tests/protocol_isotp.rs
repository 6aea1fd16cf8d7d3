//! Our ISO-TP (`iadcs_protocol::can::Endpoint`, and the bare `isotp::Sender`/`Receiver` for
//! lengths beyond the message set) against the kernel's `can-isotp`, in both directions, on
//! classic CAN (`vcan0`) and CAN FD (`vcanfd0`, mtu 72, tx_dl 64, BRS).
//!
//! The kernel sockets are opened as `protocol/SPEC.md` §5.2 tells a Linux peer to (TX padding
//! 0xCC) and additionally *check* received padding (length and content), so a frame of ours
//! that is not padded exactly as the kernel would pad it is refused. The receiving side of
//! each batch chooses a flow-control plan (block size, STmin) that the sender must honour.
//!
//! A monitor socket records the wire. For every transfer the test checks, with its own PCI
//! parser: the wire reassembles to the payload; the data frames are byte for byte the frames
//! the crate's `Sender` produces for that payload (so when the kernel sends, two independent
//! implementations agree on every byte); the flow-control frames are byte for byte the crate's
//! (so when the kernel receives, its FC equals ours); an FC follows the FF and every block of
//! BS consecutive frames; and the median gap between consecutive frames of a block is at
//! least STmin (a one-sided bound: a loaded machine only makes gaps longer).
//!
//! Each test runs with one CPU online ([`OneCpu`]): the kernel's ISO-TP sender drops a flow
//! control that overtakes the echo of its own consecutive frame, which only a second CPU
//! makes possible on vcan (see `adcs_hil_vcan_tests::cpus`).

use adcs_hil_vcan_tests::bus::{Driver, Monitor, RawChannel, Seen};
use adcs_hil_vcan_tests::cpus::OneCpu;
use adcs_hil_vcan_tests::isotp::{KernelIsoTp, KernelIsoTpOpts};
use adcs_hil_vcan_tests::{can_if, canfd_if, pattern};
use iadcs_protocol::can::{Config, Endpoint, Role};
use iadcs_protocol::isotp::{self, FlowStatus, Sender};
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::Kind;
use socketcan::ExtendedId;
use std::time::Duration;

/// ISO-TP ids (SPEC §5.2, default addresses).
const TO_UNIT: u32 = 0x18DA_30F1;
const TO_OBC: u32 = 0x18DA_F130;
const T: Duration = Duration::from_secs(10);
/// Flow-control plans (block size, raw STmin) the receiving side chooses, one per batch:
/// no FC after the first, one FC per CF, 1 ms, 500 µs (0xF5), 2 ms, 100 µs (0xF1).
const PLANS: [(u8, u8); 6] = [(0, 0), (1, 0), (2, 0x01), (4, 0xF5), (0, 0x02), (3, 0xF1)];

#[derive(Clone, Copy, Debug)]
struct Mode {
    fd: bool,
}

impl Mode {
    fn iface(self) -> String {
        if self.fd {
            canfd_if()
        } else {
            can_if()
        }
    }
    fn endpoint_cfg(self, bs: u8, st: u8) -> Config {
        let mut c = if self.fd { Config::FD } else { Config::CLASSIC };
        c.isotp.block_size = bs;
        c.isotp.st_min = st;
        c
    }
    fn isotp_cfg(self, bs: u8, st: u8) -> isotp::Config {
        let mut c = if self.fd {
            isotp::Config::FD
        } else {
            isotp::Config::CLASSIC
        };
        c.block_size = bs;
        c.st_min = st;
        c
    }
    fn kernel(self, bs: u8, st: u8) -> KernelIsoTpOpts {
        KernelIsoTpOpts::SPEC.with_fc(bs, st).with_fd(self.fd)
    }
    /// Largest payload our endpoint sends as a plain single frame.
    fn single_max(self) -> usize {
        if self.fd {
            64
        } else {
            8
        }
    }
}

const MODES: [Mode; 2] = [Mode { fd: false }, Mode { fd: true }];

fn eid(id: u32) -> ExtendedId {
    ExtendedId::new(id).expect("29-bit id")
}

fn unit_bytes(m: &Message) -> Vec<u8> {
    let mut b = [0u8; iadcs_protocol::MAX_MESSAGE];
    let n = m.encode_unit(&mut b).expect("encode");
    b[..n].to_vec()
}

/// Every message of `kinds`, one sample each (seed varies with the index), whose payload is
/// longer than `longer_than` bytes (all of them for `None`).
fn messages(kinds: &[Kind], longer_than: Option<usize>) -> Vec<Message> {
    let mut v = Vec::new();
    for (i, op) in Op::ALL.iter().enumerate() {
        for &k in kinds {
            if op
                .payload_size(k)
                .is_some_and(|n| longer_than.is_none_or(|min| n > min))
            {
                v.push(Message::sample(k, op.id(), 17 + i as u32).expect("sample"));
            }
        }
    }
    v
}

// ------------------------------------------------------------------ the test's own PCI view

/// What the test's own parser makes of a data frame's first bytes.
enum Pci {
    Single(Vec<u8>),
    First(usize, Vec<u8>),
    Consecutive(u8, Vec<u8>),
    Flow(u8, u8, u8),
}

fn pci(d: &[u8]) -> Pci {
    assert!(!d.is_empty(), "empty ISO-TP frame");
    match d[0] >> 4 {
        0 if d[0] & 0x0F != 0 => Pci::Single(d[1..1 + usize::from(d[0] & 0x0F)].to_vec()),
        0 => Pci::Single(d[2..2 + usize::from(d[1])].to_vec()), // CAN FD escape: 00 LL
        1 => {
            let short = (usize::from(d[0] & 0x0F) << 8) | usize::from(d[1]);
            if short != 0 {
                Pci::First(short, d[2..].to_vec())
            } else {
                let long = u32::from_be_bytes([d[2], d[3], d[4], d[5]]);
                Pci::First(long as usize, d[6..].to_vec())
            }
        }
        2 => Pci::Consecutive(d[0] & 0x0F, d[1..].to_vec()),
        3 => Pci::Flow(d[0] & 0x0F, d[1], d[2]),
        n => panic!("PCI type {n} in {d:02X?}"),
    }
}

/// The wire frames of one batch split into transfers: a new one starts at each SF or FF on
/// `data_id`; FCs on `fc_id` belong to the transfer in progress.
fn split(seen: &[Seen], data_id: u32, fc_id: u32) -> Vec<Vec<Seen>> {
    let mut out: Vec<Vec<Seen>> = Vec::new();
    for s in seen {
        let f = &s.frame;
        assert!(f.is_extended(), "11-bit frame on the wire: {f:?}");
        if f.id() == data_id && matches!(pci(f.data()), Pci::Single(_) | Pci::First(..)) {
            out.push(Vec::new());
        }
        assert!(
            f.id() == data_id || f.id() == fc_id,
            "unexpected id {:08X}",
            f.id()
        );
        out.last_mut()
            .unwrap_or_else(|| panic!("frame before any SF/FF: {f:?}"))
            .push(s.clone());
    }
    out
}

/// The frames the crate's Sender produces for `sdu` with a receiver asking (bs, st).
fn crate_frames(mode: Mode, sdu: &[u8], bs: u8, st: u8) -> Vec<Vec<u8>> {
    let mut tx: Sender<8300> = Sender::new(mode.isotp_cfg(0, 0));
    tx.start(sdu, 0).expect("start");
    let mut t = 0u64;
    let mut v = Vec::new();
    let mut in_block = 0usize;
    let mut first = true;
    loop {
        t += 200_000; // past any STmin (127 ms at most), within N_Bs (1 s) of the last FC
        match tx.poll(t).expect("poll") {
            Some(f) => {
                v.push(f.data().to_vec());
                if !first {
                    in_block += 1;
                }
                first = false;
            }
            None => {
                if !tx.is_busy() {
                    return v;
                }
                if v.len() == 1 || (bs != 0 && in_block == usize::from(bs)) {
                    in_block = 0;
                    tx.on_flow_control(FlowStatus::ClearToSend, bs, st, t)
                        .expect("fc");
                } else {
                    panic!("crate sender stalled after {} frames", v.len());
                }
            }
        }
    }
}

fn median(mut v: Vec<u64>) -> Option<u64> {
    v.sort_unstable();
    v.get(v.len() / 2).copied()
}

/// What the checks of one batch saw.
#[derive(Debug, Default)]
struct Tally {
    transfers: usize,
    data_frames: usize,
    fcs: usize,
    gaps_us: Vec<u64>,
}

impl Tally {
    fn report(&self, what: &str, (bs, st): (u8, u8)) {
        eprintln!(
            "{what} bs {bs} STmin {st:#04X}: {} transfers, {} data frames, {} FCs, median CF gap {:?} µs",
            self.transfers,
            self.data_frames,
            self.fcs,
            median(self.gaps_us.clone())
        );
    }
}

/// Checks one transfer on the wire (see the module docs).
fn check_transfer(
    mode: Mode,
    frames: &[Seen],
    data_id: u32,
    sdu: &[u8],
    (bs, st): (u8, u8),
    what: &str,
    tally: &mut Tally,
) {
    for s in frames {
        assert_eq!(s.frame.is_fd(), mode.fd, "{what}: frame type {:?}", s.frame);
    }
    let data: Vec<&Seen> = frames.iter().filter(|s| s.frame.id() == data_id).collect();
    let fcs: Vec<&Seen> = frames.iter().filter(|s| s.frame.id() != data_id).collect();
    // 1. The wire reassembles to the payload (the test's own parser).
    let mut got = Vec::new();
    let mut total = 0;
    for (k, s) in data.iter().enumerate() {
        match pci(s.frame.data()) {
            Pci::Single(d) => {
                assert_eq!(k, 0, "{what}: SF inside a transfer");
                total = d.len();
                got = d;
            }
            Pci::First(n, d) => {
                assert_eq!(k, 0, "{what}: FF inside a transfer");
                total = n;
                got = d;
            }
            Pci::Consecutive(sn, d) => {
                assert_eq!(
                    usize::from(sn),
                    k & 0x0F,
                    "{what}: sequence number of CF {k}"
                );
                got.extend_from_slice(&d);
            }
            Pci::Flow(..) => panic!("{what}: FC on the data id"),
        }
    }
    assert!(got.len() >= total, "{what}: short by {}", total - got.len());
    got.truncate(total);
    assert_eq!(got, sdu, "{what}: wire reassembly");
    // 2. Data frames, byte for byte, as the crate's sender makes them.
    let want = crate_frames(mode, sdu, bs, st);
    let wire: Vec<Vec<u8>> = data.iter().map(|s| s.frame.data().to_vec()).collect();
    assert_eq!(wire, want, "{what}: data frames differ from the crate's");
    // 3. Flow control: the crate's FC bytes, after the FF and after every block of BS CFs.
    let n_cf = data.len() - 1;
    let want_fcs = if data.len() == 1 {
        0
    } else if bs == 0 {
        1
    } else {
        1 + (n_cf - 1) / usize::from(bs)
    };
    assert_eq!(
        fcs.len(),
        want_fcs,
        "{what}: FC count (bs {bs}, {n_cf} CFs)"
    );
    let want_fc = isotp::flow_control(FlowStatus::ClearToSend, bs, st, &mode.isotp_cfg(bs, st));
    for fc in &fcs {
        assert!(
            matches!(pci(fc.frame.data()), Pci::Flow(0, b, s) if b == bs && s == st),
            "{what}: FC {:02X?} is not clear-to-send with bs {bs}, STmin {st:#04X}",
            fc.frame.data()
        );
        assert_eq!(fc.frame.data(), want_fc.data(), "{what}: FC bytes");
    }
    let mut cfs_since_fc = 0usize;
    let mut saw_fc = false;
    let mut gaps = Vec::new();
    let mut prev_cf: Option<&Seen> = None;
    for s in frames {
        if s.frame.id() != data_id {
            assert!(
                (cfs_since_fc == 0 && !saw_fc) || (bs != 0 && cfs_since_fc == usize::from(bs)),
                "{what}: FC after {cfs_since_fc} CFs (bs {bs})"
            );
            saw_fc = true;
            cfs_since_fc = 0;
            prev_cf = None;
        } else if let Pci::Consecutive(..) = pci(s.frame.data()) {
            assert!(saw_fc, "{what}: CF before the first FC");
            assert!(
                bs == 0 || cfs_since_fc < usize::from(bs),
                "{what}: more than BS {bs} CFs without FC"
            );
            if let Some(p) = prev_cf {
                let gap = s.t.duration_since(p.t).unwrap_or_default();
                gaps.push(u64::try_from(gap.as_micros()).unwrap_or(u64::MAX));
            }
            prev_cf = Some(s);
            cfs_since_fc += 1;
        }
    }
    // 4. STmin, as a one-sided bound on the median gap inside blocks (100 µs for the kernel's
    //    and our clock reads around the timestamp).
    tally.transfers += 1;
    tally.data_frames += data.len();
    tally.fcs += fcs.len();
    tally.gaps_us.extend(&gaps);
    let st_us = isotp::st_min_us(st);
    if st_us > 0 && gaps.len() >= 3 {
        let m = median(gaps.clone()).unwrap_or(0);
        assert!(
            m + 100 >= st_us,
            "{what}: median CF gap {m} µs < STmin {st_us} µs: {gaps:?}"
        );
    }
}

/// Panics with `what` and the last frames on the wire (for a transfer that did not finish).
fn fail_with_wire(mon: &Monitor, what: String) -> ! {
    let seen = mon.drain().unwrap_or_default();
    let t0 = seen.first().map(|s| s.t);
    let tail: Vec<String> = seen
        .iter()
        .rev()
        .take(40)
        .rev()
        .map(|s| {
            let dt = t0
                .and_then(|t0| s.t.duration_since(t0).ok())
                .unwrap_or_default();
            format!(
                "{:>10.6} {:08X} {:02X?}",
                dt.as_secs_f64(),
                s.frame.id(),
                s.frame.data()
            )
        })
        .collect();
    panic!("{what}\nlast frames on the wire:\n{}", tail.join("\n"));
}

fn kernel_socket(mode: Mode, kernel_is_unit: bool, bs: u8, st: u8) -> KernelIsoTp {
    let (rx, tx) = if kernel_is_unit {
        (TO_UNIT, TO_OBC)
    } else {
        (TO_OBC, TO_UNIT)
    };
    KernelIsoTp::open_with(&mode.iface(), eid(rx), eid(tx), &mode.kernel(bs, st))
        .expect("kernel ISO-TP socket")
}

/// Our endpoint (`role`) sends `msgs` to a kernel socket that asks for (bs, st).
fn ours_to_kernel(mode: Mode, role: Role, msgs: &[Message], plan: (u8, u8)) -> usize {
    let iface = mode.iface();
    let kernel = kernel_socket(mode, role == Role::Obc, plan.0, plan.1);
    let mon = Monitor::open(&iface).expect("monitor");
    let mut drv = Driver::open(&iface, Endpoint::new(role, mode.endpoint_cfg(0, 0))).expect("ep");
    let (data_id, fc_id) = drv.engine.isotp_ids();
    for m in msgs {
        let now = drv.now_us();
        drv.engine.send(m, now).expect("send");
        drv.pump(false, T)
            .unwrap_or_else(|e| fail_with_wire(&mon, format!("{m:?}: {e}")));
        let got = kernel
            .recv(T)
            .unwrap_or_else(|e| panic!("kernel recv {m:?}: {e}"));
        assert_eq!(got, unit_bytes(m), "kernel received {m:?}");
        assert_eq!(Message::decode_unit(&got).expect("decode"), *m);
    }
    let transfers = split(&mon.drain().expect("drain"), data_id, fc_id);
    assert_eq!(transfers.len(), msgs.len(), "transfers on the wire");
    let mut tally = Tally::default();
    for (t, m) in transfers.iter().zip(msgs) {
        let what = format!("{m:?}");
        check_transfer(mode, t, data_id, &unit_bytes(m), plan, &what, &mut tally);
    }
    tally.report(&format!("{mode:?} {role:?} -> kernel"), plan);
    assert_eq!(drv.engine.stats().bad, 0);
    msgs.len()
}

/// A kernel socket sends `msgs` to our endpoint (`role`), which asks for (bs, st).
fn kernel_to_ours(mode: Mode, role: Role, msgs: &[Message], plan: (u8, u8)) -> usize {
    let iface = mode.iface();
    let kernel = kernel_socket(mode, role == Role::Obc, 0, 0);
    let mon = Monitor::open(&iface).expect("monitor");
    let mut drv = Driver::open(
        &iface,
        Endpoint::new(role, mode.endpoint_cfg(plan.0, plan.1)),
    )
    .expect("ep");
    let (fc_id, data_id) = drv.engine.isotp_ids();
    for m in msgs {
        kernel.send(&unit_bytes(m)).expect("kernel send");
        let got = drv
            .pump(true, T)
            .unwrap_or_else(|e| fail_with_wire(&mon, format!("{m:?}: {e}")))
            .expect("a message");
        assert_eq!(got, *m);
    }
    let transfers = split(&mon.drain().expect("drain"), data_id, fc_id);
    assert_eq!(transfers.len(), msgs.len(), "transfers on the wire");
    let mut tally = Tally::default();
    for (t, m) in transfers.iter().zip(msgs) {
        let what = format!("{m:?}");
        check_transfer(mode, t, data_id, &unit_bytes(m), plan, &what, &mut tally);
    }
    tally.report(&format!("{mode:?} kernel -> {role:?}"), plan);
    let st = drv.engine.stats();
    assert_eq!((st.messages, st.bad), (msgs.len() as u64, 0), "{st:?}");
    msgs.len()
}

fn batches(msgs: &[Message]) -> Vec<((u8, u8), Vec<Message>)> {
    PLANS
        .iter()
        .enumerate()
        .map(|(p, &plan)| {
            let part: Vec<Message> = msgs
                .iter()
                .enumerate()
                .filter(|(i, _)| i % PLANS.len() == p)
                .map(|(_, m)| *m)
                .collect();
            (plan, part)
        })
        .filter(|(_, v)| !v.is_empty())
        .collect()
}

const TO_OBC_KINDS: [Kind; 3] = [Kind::Response, Kind::Telemetry, Kind::Error];

#[test]
fn our_unit_sends_every_long_message_to_a_kernel_obc() {
    let _cpu = OneCpu::take().expect("one CPU");
    for mode in MODES {
        let msgs = messages(&TO_OBC_KINDS, Some(mode.single_max()));
        assert!(msgs.iter().any(|m| unit_bytes(m).len() == 77), "sensor TM");
        let mut n = 0;
        for (plan, part) in batches(&msgs) {
            n += ours_to_kernel(mode, Role::Unit, &part, plan);
        }
        eprintln!("{mode:?}: {n} messages unit -> kernel OBC");
        assert_eq!(n, msgs.len());
    }
}

#[test]
fn a_kernel_unit_sends_every_message_to_our_obc() {
    let _cpu = OneCpu::take().expect("one CPU");
    for mode in MODES {
        let msgs = messages(&TO_OBC_KINDS, None);
        let mut n = 0;
        for (plan, part) in batches(&msgs) {
            n += kernel_to_ours(mode, Role::Obc, &part, plan);
        }
        eprintln!("{mode:?}: {n} messages kernel unit -> OBC");
        assert_eq!(n, msgs.len());
    }
}

#[test]
fn our_obc_sends_every_long_request_to_a_kernel_unit() {
    let _cpu = OneCpu::take().expect("one CPU");
    for mode in MODES {
        let msgs = messages(&[Kind::Request], Some(mode.single_max()));
        let mut n = 0;
        for (plan, part) in batches(&msgs) {
            n += ours_to_kernel(mode, Role::Obc, &part, plan);
        }
        eprintln!("{mode:?}: {n} requests OBC -> kernel unit");
        if !mode.fd {
            assert!(n >= 10, "{n} long requests");
        }
        assert_eq!(n, msgs.len());
    }
}

#[test]
fn a_kernel_obc_sends_every_request_to_our_unit() {
    let _cpu = OneCpu::take().expect("one CPU");
    for mode in MODES {
        let msgs = messages(&[Kind::Request], None);
        let mut n = 0;
        for (plan, part) in batches(&msgs) {
            n += kernel_to_ours(mode, Role::Unit, &part, plan);
        }
        eprintln!("{mode:?}: {n} requests kernel OBC -> unit");
        assert_eq!(n, msgs.len());
    }
}

/// Payload lengths for the bare ISO-TP channel: every length up to 70 (SF, SF escape on FD,
/// the SF/FF boundaries 7/8 and 62/63), then a spread up to the 12-bit FF limit and beyond
/// it (4096+: the 32-bit FF length escape).
fn lengths() -> Vec<usize> {
    let mut v: Vec<usize> = (1..=70).collect();
    v.extend((71..=300).step_by(13));
    v.extend([511, 512, 1000, 4094, 4095, 4096, 5000, 8000]);
    v
}

#[test]
fn bare_isotp_of_every_length_both_ways() {
    let _cpu = OneCpu::take().expect("one CPU");
    for mode in MODES {
        let iface = mode.iface();
        let mut n = 0;
        for (p, &plan) in PLANS.iter().enumerate() {
            // Long transfers with STmin would take seconds in the VM: plans with STmin get
            // the short lengths only.
            let lens: Vec<usize> = lengths()
                .into_iter()
                .enumerate()
                .filter(|(i, l)| i % PLANS.len() == p || (plan.1 == 0 && *l > 300))
                .map(|(_, l)| l)
                .collect();
            // crate -> kernel (kernel receives, asks for `plan`)
            {
                let kernel = kernel_socket(mode, true, plan.0, plan.1);
                let mon = Monitor::open(&iface).expect("monitor");
                let ch: RawChannel<8300> =
                    RawChannel::new(mode.isotp_cfg(0, 0), TO_UNIT, TO_OBC, mode.fd);
                let mut drv = Driver::open(&iface, ch).expect("driver");
                for &len in &lens {
                    let sdu = pattern(len, len as u8);
                    let now = drv.now_us();
                    drv.engine.tx.start(&sdu, now).expect("start");
                    drv.pump(false, T)
                        .unwrap_or_else(|e| fail_with_wire(&mon, format!("len {len}: {e}")));
                    assert_eq!(kernel.recv(T).expect("kernel recv"), sdu, "len {len}");
                }
                let transfers = split(&mon.drain().expect("drain"), TO_UNIT, TO_OBC);
                assert_eq!(transfers.len(), lens.len());
                let mut tally = Tally::default();
                for (t, &len) in transfers.iter().zip(&lens) {
                    let sdu = pattern(len, len as u8);
                    let what = format!("crate len {len}");
                    check_transfer(mode, t, TO_UNIT, &sdu, plan, &what, &mut tally);
                }
                tally.report(&format!("{mode:?} bare crate -> kernel"), plan);
            }
            // kernel -> crate (we receive, ask for `plan`)
            {
                let kernel = kernel_socket(mode, false, 0, 0);
                let mon = Monitor::open(&iface).expect("monitor");
                let ch: RawChannel<8300> =
                    RawChannel::new(mode.isotp_cfg(plan.0, plan.1), TO_OBC, TO_UNIT, mode.fd);
                let mut drv = Driver::open(&iface, ch).expect("driver");
                for &len in &lens {
                    let sdu = pattern(len, !(len as u8));
                    kernel.send(&sdu).expect("kernel send");
                    let got = drv
                        .pump(true, T)
                        .unwrap_or_else(|e| fail_with_wire(&mon, format!("len {len}: {e}")))
                        .expect("payload");
                    assert_eq!(got, sdu, "len {len}");
                }
                let transfers = split(&mon.drain().expect("drain"), TO_UNIT, TO_OBC);
                assert_eq!(transfers.len(), lens.len());
                let mut tally = Tally::default();
                for (t, &len) in transfers.iter().zip(&lens) {
                    let sdu = pattern(len, !(len as u8));
                    let what = format!("kernel len {len}");
                    check_transfer(mode, t, TO_UNIT, &sdu, plan, &what, &mut tally);
                }
                tally.report(&format!("{mode:?} bare kernel -> crate"), plan);
            }
            n += 2 * lens.len();
        }
        eprintln!("{mode:?}: {n} bare ISO-TP transfers");
    }
}

/// The can-utils command lines of SPEC §5.2, verbatim, against our endpoints: `isotprecv`
/// as the OBC receives the unit's sensor telemetry (77-byte SDU), `isotpsend` as the OBC sends
/// a multi-frame request; classic, and FD with `-L 72:64:1`.
#[test]
fn the_spec_can_utils_command_lines_talk_to_our_endpoints() {
    let _cpu = OneCpu::take().expect("one CPU");
    use adcs_hil_vcan_tests::proc::{receivers_on, wait_for_receivers, Tool};
    use adcs_hil_vcan_tests::{hex_spaced, parse_hex_spaced};
    use std::io::Write as _;
    use std::process::{Command, Stdio};
    let sensor = messages(&[Kind::Response], Some(64))
        .into_iter()
        .find(|m| unit_bytes(m).len() == 77)
        .expect("sensor TM response");
    let request = messages(&[Kind::Request], Some(64))
        .into_iter()
        .next()
        .expect("a long request");
    for mode in MODES {
        let iface = mode.iface();
        let ll: &[&str] = if mode.fd { &["-L", "72:64:1"] } else { &[] };
        // isotprecv -s 18DA30F1 -d 18DAF130 -p CC <if>: the unit's message.
        let before = receivers_on(&iface).expect("rcvlist");
        let rx = Tool::spawn(
            "isotprecv",
            Command::new("isotprecv")
                .args(["-s", "18DA30F1", "-d", "18DAF130", "-p", "CC"])
                .args(ll)
                .arg(&iface)
                .stdout(Stdio::piped()),
        )
        .expect("isotprecv");
        wait_for_receivers(&iface, before, T).expect("isotprecv listening");
        let mut unit =
            Driver::open(&iface, Endpoint::new(Role::Unit, mode.endpoint_cfg(0, 0))).expect("ep");
        let now = unit.now_us();
        unit.engine.send(&sensor, now).expect("send");
        unit.pump(false, T).expect("unit sends");
        let out = rx.wait_output(T).expect("isotprecv exit");
        assert!(out.status.success(), "isotprecv: {out:?}");
        let got = parse_hex_spaced(&String::from_utf8_lossy(&out.stdout)).expect("hex");
        assert_eq!(got, unit_bytes(&sensor), "{mode:?}: isotprecv");
        // isotpsend -s 18DA30F1 -d 18DAF130 -p CC <if>: a request to the unit.
        let mut tx = Tool::spawn(
            "isotpsend",
            Command::new("isotpsend")
                .args(["-s", "18DA30F1", "-d", "18DAF130", "-p", "CC", "-b"])
                .args(ll)
                .arg(&iface)
                .stdin(Stdio::piped()),
        )
        .expect("isotpsend");
        {
            let mut stdin = tx.stdin().expect("stdin");
            writeln!(stdin, "{}", hex_spaced(&unit_bytes(&request))).expect("feed isotpsend");
        }
        let got = unit.pump(true, T).expect("unit receives").expect("message");
        assert_eq!(got, request, "{mode:?}: isotpsend");
        let out = tx.wait_output(T).expect("isotpsend exit");
        assert!(out.status.success(), "isotpsend: {out:?}");
        eprintln!(
            "{mode:?}: isotprecv got {} bytes, isotpsend sent {} bytes",
            unit_bytes(&sensor).len(),
            unit_bytes(&request).len()
        );
    }
}
