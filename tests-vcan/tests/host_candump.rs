//! On the host, after the VM run: the `candump -L` logs that `candump_capture` recorded in the
//! VM are parsed with socketcan's candump reader and must hold exactly the known frames, in
//! sending order, on the right interface, with non-decreasing timestamps.

use adcs_hil_vcan_tests::known::{known_frames, Bus, CANDUMP_LOG_CLASSIC, CANDUMP_LOG_FD};
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if};
use socketcan::dump::Reader;
use socketcan::{CanAnyFrame, EmbeddedFrame, Frame};

type Key = (u32, bool, bool, bool, bool, bool, usize, Vec<u8>);

/// The fields that define a frame on the wire (the kernel may add the FDF flag on the way).
fn key(f: &CanAnyFrame) -> Key {
    let (fd, brs, esi) = match f {
        CanAnyFrame::Fd(fd) => (true, fd.is_brs(), fd.is_esi()),
        _ => (false, false, false),
    };
    let len = if f.is_remote_frame() {
        f.dlc()
    } else {
        f.data().len()
    };
    (
        f.raw_id(),
        f.is_extended(),
        f.is_remote_frame(),
        fd,
        brs,
        esi,
        len,
        f.data().to_vec(),
    )
}

fn read_log(name: &str, iface: &str) -> Vec<Key> {
    let path = artifacts_dir().expect("artefacts dir").join(name);
    let mut reader = Reader::from_file(&path).unwrap_or_else(|e| {
        panic!(
            "{}: {e} (did the VM test candump_capture run?)",
            path.display()
        )
    });
    let mut keys = Vec::new();
    let mut last_t = 0u64;
    while let Some(rec) = reader
        .next_record()
        .unwrap_or_else(|e| panic!("{}: parse error: {e}", path.display()))
    {
        assert!(rec.t_us >= last_t, "timestamps go backwards at {rec}");
        assert_eq!(rec.device, iface, "{rec}");
        last_t = rec.t_us;
        keys.push(key(&rec.frame));
    }
    keys
}

#[test]
fn the_vm_candump_logs_hold_the_known_frames() {
    let known = known_frames();
    for (bus, name, iface) in [
        (Bus::Classic, CANDUMP_LOG_CLASSIC, can_if()),
        (Bus::Fd, CANDUMP_LOG_FD, canfd_if()),
    ] {
        let want: Vec<Key> = known
            .iter()
            .filter(|(b, _)| *b == bus)
            .map(|(_, f)| key(f))
            .collect();
        assert!(!want.is_empty());
        assert_eq!(read_log(name, &iface), want, "frames in {name}");
    }
}
