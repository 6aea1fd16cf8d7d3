//! Every single-frame message of `iadcs-protocol`, three samples each, sent by one endpoint and
//! received by the other on a real interface: classic CAN on `vcan0` (payload ≤ 8 bytes, the
//! messages of `protocol/iadcs.dbc`) and CAN FD on `vcanfd0` (payload ≤ 64, BRS). Requests go
//! OBC → unit, everything else unit → OBC, each through `can::Endpoint`.
//!
//! `candump -L` logs each bus into the artefacts, and the test writes what it sent, signal by
//! signal, from the typed messages (`protocol-frames.expected`, see
//! `adcs_hil_vcan_tests::signals`). On the host, `host/check_dbc_signals.py` decodes the
//! logs with cantools and the DBC and `tests/host_protocol_frames.rs` with the crate.

use adcs_hil_vcan_tests::bus::Driver;
use adcs_hil_vcan_tests::proc::{receivers_on, wait_for_receivers, Tool};
use adcs_hil_vcan_tests::signals::{expected_line, EXPECTED, LOG_CLASSIC, LOG_FD};
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if};
use iadcs_protocol::can::{self, encode_single, Config, Endpoint, Role, UNIT_ADDRESS};
use iadcs_protocol::unit::Message;
use iadcs_protocol::Kind;
use std::fs::File;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

const T: Duration = Duration::from_secs(10);
const SEEDS: u32 = 3;

fn candump(iface: &str, count: usize, log: &Path) -> Tool {
    let before = receivers_on(iface).expect("rcvlist");
    let out = File::create(log).expect("create log");
    let tool = Tool::spawn(
        "candump",
        Command::new("candump")
            .args(["-L", "-n", &count.to_string(), "-r", "8000000", iface])
            .stdout(out),
    )
    .expect("spawn candump");
    wait_for_receivers(iface, before, T).expect("candump listening");
    tool
}

/// Sends every single-frame message on `iface`; returns the expected-signal lines.
fn run(fd: bool, iface: &str, log: &str, bus: &str) -> Vec<String> {
    let cfg = if fd { Config::FD } else { Config::CLASSIC };
    let mut msgs = Vec::new();
    for (i, (kind, id)) in can::single_frame_messages(fd).enumerate() {
        for seed in 0..SEEDS {
            msgs.push(Message::sample(kind, id, seed * 1000 + i as u32).expect("sample"));
        }
    }
    let n_classic = can::single_frame_messages(false).count();
    let n_fd = can::single_frame_messages(true).count();
    assert!(n_classic > 250 && n_fd > n_classic, "{n_classic} / {n_fd}");
    let dir = artifacts_dir().expect("artefacts");
    let dump = candump(iface, msgs.len(), &dir.join(log));
    let mut obc = Driver::open(iface, Endpoint::new(Role::Obc, cfg)).expect("obc");
    let mut unit = Driver::open(iface, Endpoint::new(Role::Unit, cfg)).expect("unit");
    let mut lines = Vec::new();
    for m in &msgs {
        let (from, to) = if m.kind() == Kind::Request {
            (&mut obc, &mut unit)
        } else {
            (&mut unit, &mut obc)
        };
        let now = from.now_us();
        from.engine.send(m, now).expect("send");
        let sent = from.sent;
        from.flush().expect("flush");
        assert_eq!(from.sent, sent + 1, "{m:?}: not one frame");
        let got = to
            .pump(true, T)
            .unwrap_or_else(|e| panic!("{m:?}: {e}"))
            .expect("message");
        assert_eq!(got, *m, "received");
        let frame = encode_single(m, UNIT_ADDRESS, fd, fd).expect("single frame");
        lines.push(expected_line(bus, frame.id(), m).expect("expected line"));
    }
    let out = dump.wait_output(T).expect("candump exit");
    assert!(out.status.success(), "candump: {out:?}");
    let text = std::fs::read_to_string(dir.join(log)).expect("log");
    assert_eq!(text.lines().count(), msgs.len(), "{log}");
    for (i, line) in text.lines().enumerate() {
        let f = can::CanFrame::from_candump(line).expect("candump line");
        assert_eq!(f.is_fd(), fd, "{line}");
        let want = encode_single(&msgs[i], UNIT_ADDRESS, fd, fd).expect("frame");
        assert_eq!(f, want, "line {i}: {line}");
    }
    let (u, o) = (unit.engine.stats(), obc.engine.stats());
    let requests = msgs.iter().filter(|m| m.kind() == Kind::Request).count() as u64;
    assert_eq!(
        (u.messages, u.bad, u.ignored),
        (requests, 0, 0),
        "unit {u:?}"
    );
    assert_eq!(
        (o.messages, o.bad, o.ignored),
        (msgs.len() as u64 - requests, 0, 0),
        "obc {o:?}"
    );
    eprintln!(
        "{iface}: {} messages ({} kinds x ids, {SEEDS} seeds), {requests} requests, logged {}",
        msgs.len(),
        msgs.len() / SEEDS as usize,
        text.lines().count()
    );
    lines
}

#[test]
fn every_single_frame_message_on_classic_and_fd() {
    let mut lines = run(false, &can_if(), LOG_CLASSIC, "classic");
    lines.extend(run(true, &canfd_if(), LOG_FD, "fd"));
    let dir = artifacts_dir().expect("artefacts");
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(dir.join(EXPECTED), text).expect("write expected");
}
