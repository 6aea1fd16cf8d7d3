//! In the VM: `candump -L` logs a known set of frames on both interfaces into the artefacts
//! directory, which the runner brings back to the host. The host-side checks
//! (`tests/host_candump.rs`, `host/check_candump.py`) parse those logs and compare them with
//! [`known_frames`].

use adcs_hil_vcan_tests::known::{
    expected_line, known_frames, Bus, CANDUMP_LOG_CLASSIC, CANDUMP_LOG_FD, EXPECTED_TXT,
};
use adcs_hil_vcan_tests::proc::{receivers_on, wait_for_receivers, Tool};
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if};
use socketcan::{CanAnyFrame, CanFdSocket, CanSocket, Socket};
use std::fs::File;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

const T: Duration = Duration::from_secs(10);

/// Starts `candump -L -n <count> <iface>` writing to `log`, and waits until it listens.
/// With -n, candump exits by itself after that many frames, so the log is complete and flushed.
fn candump(iface: &str, count: usize, log: &Path) -> Tool {
    let before = receivers_on(iface).expect("rcvlist");
    let out = File::create(log).expect("create log");
    let tool = Tool::spawn(
        "candump",
        Command::new("candump")
            .args(["-L", "-n", &count.to_string(), iface])
            .stdout(out),
    )
    .expect("spawn candump");
    wait_for_receivers(iface, before, T).expect("candump listening");
    tool
}

#[test]
fn candump_logs_the_known_frames() {
    let dir = artifacts_dir().expect("artefacts dir");
    let (classic, fd) = (can_if(), canfd_if());
    let frames = known_frames();
    let n_classic = frames.iter().filter(|(b, _)| *b == Bus::Classic).count();
    let n_fd = frames.len() - n_classic;
    let dump_classic = candump(&classic, n_classic, &dir.join(CANDUMP_LOG_CLASSIC));
    let dump_fd = candump(&fd, n_fd, &dir.join(CANDUMP_LOG_FD));

    let tx = CanSocket::open(&classic).expect("classic socket");
    let txfd = CanFdSocket::open(&fd).expect("fd socket");
    for (bus, f) in &frames {
        match (bus, f) {
            (Bus::Classic, CanAnyFrame::Normal(d)) => tx.write_frame(d),
            (Bus::Classic, CanAnyFrame::Remote(r)) => tx.write_frame(r),
            (Bus::Fd, any) => txfd.write_frame(any),
            (Bus::Classic, other) => panic!("not a classic frame: {other:?}"),
        }
        .expect("write");
    }
    for (tool, name, n) in [
        (dump_classic, CANDUMP_LOG_CLASSIC, n_classic),
        (dump_fd, CANDUMP_LOG_FD, n_fd),
    ] {
        let out = tool.wait_output(T).expect("candump exit");
        assert!(out.status.success(), "candump: {out:?}");
        let text = std::fs::read_to_string(dir.join(name)).expect("read log");
        assert_eq!(text.lines().count(), n, "{name}:\n{text}");
    }
    let expected: String = frames
        .iter()
        .map(|(bus, f)| expected_line(*bus, f) + "\n")
        .collect();
    std::fs::write(dir.join(EXPECTED_TXT), expected).expect("write expected list");
}
