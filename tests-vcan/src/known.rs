//! The fixed set of frames that `candump_capture` sends in the VM while `candump -L` logs them,
//! and that the host-side checks expect to find in that log. One definition, used on both sides.

use socketcan::id::FdFlags;
use socketcan::{
    CanAnyFrame, CanDataFrame, CanFdFrame, CanRemoteFrame, EmbeddedFrame, ExtendedId, Frame, Id,
    StandardId,
};

/// Names of the candump logs (one per interface: can-utils 2020.11 pads the interface name
/// when one candump logs several, which is not the `-L` format) in the artefacts directory.
pub const CANDUMP_LOG_CLASSIC: &str = "candump-known-classic.log";
pub const CANDUMP_LOG_FD: &str = "candump-known-fd.log";
/// Name of the plain-text list of the frames sent (for checkers in other languages).
pub const EXPECTED_TXT: &str = "candump-known.expected";

/// Which of the two VM interfaces a frame goes on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bus {
    Classic,
    Fd,
}

fn ext(id: u32) -> Id {
    ExtendedId::new(id)
        .map(Id::Extended)
        .unwrap_or(Id::Extended(ExtendedId::MAX))
}

fn std_id(id: u16) -> Id {
    StandardId::new(id)
        .map(Id::Standard)
        .unwrap_or(Id::Standard(StandardId::MAX))
}

/// The frames, in sending order: all the classic ones (on `vcan0`), then the FD-interface ones.
pub fn known_frames() -> Vec<(Bus, CanAnyFrame)> {
    let mut v: Vec<(Bus, CanAnyFrame)> = Vec::new();
    // 29-bit data frames of every classic length, ids spanning the range.
    let ids = [
        0x0000_0000,
        0x0000_0001,
        0x0000_07FF,
        0x0012_3456,
        0x18DA_00F1,
        0x1FFF_FFFF,
    ];
    for len in 0..=8usize {
        let id = ids[len % ids.len()];
        let data = crate::pattern(len, len as u8);
        if let Some(f) = CanDataFrame::new(ext(id), &data) {
            v.push((Bus::Classic, f.into()));
        }
    }
    // 29-bit remote frames, with and without a DLC.
    for (id, dlc) in [(0x0ABC_DEF0, 0usize), (0x1000_0001, 4)] {
        if let Some(f) = CanRemoteFrame::new_remote(ext(id), dlc) {
            v.push((Bus::Classic, f.into()));
        }
    }
    // An 11-bit frame, to show the two id widths stay distinct in the log.
    if let Some(f) = CanDataFrame::new(std_id(0x123), &[0xDE, 0xAD, 0xBE, 0xEF]) {
        v.push((Bus::Classic, f.into()));
    }
    // FD frames of several lengths, with the bit-rate-switch and error-state flags.
    for (i, (len, flags)) in [
        (0usize, FdFlags::empty()),
        (12, FdFlags::BRS),
        (20, FdFlags::empty()),
        (48, FdFlags::ESI),
        (64, FdFlags::BRS | FdFlags::ESI),
    ]
    .into_iter()
    .enumerate()
    {
        let data = crate::pattern(len, 0x80 + i as u8);
        if let Some(f) = CanFdFrame::with_flags(ext(0x18FF_0000 + i as u32), &data, flags) {
            v.push((Bus::Fd, f.into()));
        }
    }
    // A classic frame on the FD interface.
    if let Some(f) = CanDataFrame::new(ext(0x0000_0ABC), &[1, 2, 3]) {
        v.push((Bus::Fd, f.into()));
    }
    v
}

/// One line per frame: `<bus> <id hex> <ext 0|1> <rtr 0|1> <fd 0|1> <brs 0|1> <esi 0|1> <len>
/// <data hex or ->` (`len` is the DLC of a remote frame, else the payload length), for checkers
/// that do not link this crate.
pub fn expected_line(bus: Bus, f: &CanAnyFrame) -> String {
    let bus = match bus {
        Bus::Classic => "classic",
        Bus::Fd => "fd",
    };
    let (fd, brs, esi) = match f {
        CanAnyFrame::Fd(fd) => (1, u8::from(fd.is_brs()), u8::from(fd.is_esi())),
        _ => (0, 0, 0),
    };
    let data = if f.data().is_empty() {
        "-".to_owned()
    } else {
        f.data().iter().map(|b| format!("{b:02X}")).collect()
    };
    let len = if f.is_remote_frame() {
        f.dlc()
    } else {
        f.data().len()
    };
    format!(
        "{bus} {:X} {} {} {fd} {brs} {esi} {len} {data}",
        f.raw_id(),
        u8::from(f.is_extended()),
        u8::from(f.is_remote_frame()),
    )
}
