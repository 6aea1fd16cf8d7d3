//! On the host, after the VM run: the `candump -L` logs of `protocol_frames` decoded with
//! `iadcs-protocol` give back, line for line, the signals the VM says it sent — on both buses,
//! including the CAN FD messages of 9–64 bytes that the classic DBC does not describe.

use adcs_hil_vcan_tests::signals::{expected_line, EXPECTED, LOG_CLASSIC, LOG_FD};
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if};
use iadcs_protocol::can::{decode_single, CanFrame, UNIT_ADDRESS};

fn read(name: &str) -> String {
    let path = artifacts_dir().expect("artefacts").join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (did the VM test protocol_frames run?)",
            path.display()
        )
    })
}

#[test]
fn the_vm_logs_decode_to_the_signals_sent() {
    let expected = read(EXPECTED);
    let mut total = 0;
    for (bus, log, iface, fd) in [
        ("classic", LOG_CLASSIC, can_if(), false),
        ("fd", LOG_FD, canfd_if(), true),
    ] {
        let want: Vec<&str> = expected
            .lines()
            .filter(|l| l.split(' ').next() == Some(bus))
            .collect();
        let text = read(log);
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), want.len(), "{log}: frames");
        assert!(want.len() > 750, "{bus}: {} frames", want.len());
        let mut last_t = 0.0f64;
        for (line, want) in lines.iter().zip(&want) {
            let mut parts = line.split_whitespace();
            let t: f64 = parts
                .next()
                .and_then(|t| t.trim_matches(['(', ')']).parse().ok())
                .unwrap_or_else(|| panic!("no time stamp: {line}"));
            assert!(t >= last_t, "time goes backwards at {line}");
            last_t = t;
            assert_eq!(parts.next(), Some(iface.as_str()), "{line}");
            let f = CanFrame::from_candump(line).unwrap_or_else(|e| panic!("{line}: {e}"));
            assert_eq!(f.is_fd(), fd, "{line}");
            let (cid, msg) = decode_single(&f).unwrap_or_else(|e| panic!("{line}: {e}"));
            assert_eq!(cid.node, UNIT_ADDRESS, "{line}");
            let got = expected_line(bus, f.id(), &msg).expect("line");
            assert_eq!(&got, want, "{line}");
            total += 1;
        }
    }
    eprintln!("{total} frames decoded, every signal as sent");
}
