//! CAN FD frames (up to 64 bytes, BRS/ESI flags) on the FD-enabled interface (`vcanfd0`, mtu 72).

use adcs_hil_vcan_tests::{canfd_if, if_mtu, pattern};
use socketcan::id::FdFlags;
use socketcan::{
    CanAnyFrame, CanDataFrame, CanFdFrame, CanFdSocket, CanSocket, EmbeddedFrame, ExtendedId,
    Frame, Id, Socket, StandardId,
};
use std::time::Duration;

const T: Duration = Duration::from_secs(5);
/// Every length a CAN FD frame can carry (DLC 0..15).
const FD_LENGTHS: [usize; 16] = [0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64];

fn open() -> CanFdSocket {
    let iface = canfd_if();
    CanFdSocket::open(&iface).unwrap_or_else(|e| panic!("open {iface}: {e}"))
}

fn eid(id: u32) -> Id {
    Id::Extended(ExtendedId::new(id).expect("29-bit id"))
}

#[test]
fn interface_is_fd_capable() {
    assert_eq!(if_mtu(&canfd_if()).unwrap(), 72, "CANFD_MTU");
}

#[test]
fn fd_frames_of_every_length_and_flag_arrive_intact() {
    let tx = open();
    let rx = open();
    let flag_sets = [
        FdFlags::empty(),
        FdFlags::BRS,
        FdFlags::ESI,
        FdFlags::BRS | FdFlags::ESI,
    ];
    for (i, &len) in FD_LENGTHS.iter().enumerate() {
        for (j, &flags) in flag_sets.iter().enumerate() {
            let id = 0x1000_0000 | ((i as u32) << 8) | j as u32;
            let data = pattern(len, (i * 4 + j) as u8);
            let sent = CanFdFrame::with_flags(eid(id), &data, flags).expect("valid fd frame");
            tx.write_frame(&sent).expect("write");
            let got = rx.read_frame_timeout(T).expect("read");
            let CanAnyFrame::Fd(got) = got else {
                panic!("expected an FD frame for len {len}, got {got:?}");
            };
            assert!(got.is_extended());
            assert_eq!(got.raw_id(), id);
            assert_eq!(got.data(), &data[..], "len {len}");
            assert_eq!(got.is_brs(), flags.contains(FdFlags::BRS), "BRS, len {len}");
            assert_eq!(got.is_esi(), flags.contains(FdFlags::ESI), "ESI, len {len}");
        }
    }
}

#[test]
fn standard_id_fd_frame_arrives() {
    let tx = open();
    let rx = open();
    let sid = Id::Standard(StandardId::new(0x7FF).expect("11-bit"));
    let data = pattern(64, 7);
    tx.write_frame(&CanFdFrame::with_flags(sid, &data, FdFlags::BRS).expect("frame"))
        .expect("write");
    match rx.read_frame_timeout(T).expect("read") {
        CanAnyFrame::Fd(f) => {
            assert!(!f.is_extended());
            assert_eq!(f.raw_id(), 0x7FF);
            assert_eq!(f.data(), &data[..]);
        }
        other => panic!("expected FD, got {other:?}"),
    }
}

#[test]
fn classic_and_fd_frames_share_the_fd_interface() {
    let tx = open();
    let rx = open();
    // A classic-only socket on the same interface sees the classic frames and not the FD ones.
    let classic_rx = CanSocket::open(&canfd_if()).expect("classic socket");
    let classic = CanDataFrame::new(eid(0x0CAB_0001), &[1, 2, 3, 4, 5, 6, 7, 8]).expect("frame");
    let fd = CanFdFrame::with_flags(eid(0x0CAB_0002), &pattern(32, 1), FdFlags::BRS).expect("fd");
    tx.write_frame(&fd).expect("write fd");
    tx.write_frame(&classic).expect("write classic");
    match rx.read_frame_timeout(T).expect("read") {
        CanAnyFrame::Fd(f) => assert_eq!(f.raw_id(), 0x0CAB_0002),
        other => panic!("expected FD first, got {other:?}"),
    }
    match rx.read_frame_timeout(T).expect("read") {
        CanAnyFrame::Normal(f) => {
            assert_eq!(f.raw_id(), 0x0CAB_0001);
            assert_eq!(f.data(), classic.data());
        }
        other => panic!("expected a classic data frame, got {other:?}"),
    }
    let only = classic_rx
        .read_frame_timeout(T)
        .expect("classic socket read");
    assert_eq!(
        only.raw_id(),
        0x0CAB_0001,
        "a classic socket must not see FD frames"
    );
    let none = classic_rx.read_frame_timeout(Duration::from_millis(300));
    assert!(none.is_err(), "classic socket got a second frame: {none:?}");
}

#[test]
fn an_fd_payload_length_between_valid_sizes_is_padded_up() {
    // 9..=11 bytes are not an FD length; the frame is built with the next valid one (12).
    let f = CanFdFrame::new(eid(0x100), &[0xAA; 10]).expect("fd frame");
    assert_eq!(f.data().len(), 12);
    assert_eq!(f.dlc(), 9, "DLC code of a 12-byte FD frame");
    let tx = open();
    let rx = open();
    tx.write_frame(&f).expect("write");
    let got = rx.read_frame_timeout(T).expect("read");
    assert_eq!(got.data().len(), 12);
    assert_eq!(&got.data()[..10], &[0xAA; 10]);
}
