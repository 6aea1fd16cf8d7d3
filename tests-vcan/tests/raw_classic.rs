//! Classic CAN 2.0B frames with 29-bit identifiers through raw sockets on a real `vcan0`.

use adcs_hil_vcan_tests::{can_if, if_mtu, pattern};
use socketcan::{
    CanDataFrame, CanFdFrame, CanFdSocket, CanFilter, CanFrame, CanRemoteFrame, CanSocket,
    EmbeddedFrame, ExtendedId, Frame, Id, ShouldRetry, Socket, SocketOptions, StandardId,
};
use std::time::Duration;

const T: Duration = Duration::from_secs(5);

fn open(iface: &str) -> CanSocket {
    CanSocket::open(iface).unwrap_or_else(|e| panic!("open {iface}: {e} (no vcan in this kernel?)"))
}

fn eid(id: u32) -> Id {
    Id::Extended(ExtendedId::new(id).expect("29-bit id"))
}

#[test]
fn interface_is_classic_can() {
    assert_eq!(if_mtu(&can_if()).unwrap(), 16, "CAN_MTU");
}

#[test]
fn extended_data_frames_of_every_length_arrive_intact() {
    let iface = can_if();
    let tx = open(&iface);
    let rx = open(&iface);
    let ids = [
        0x0,
        0x1,
        0x7FF,
        0x800,
        0x0123_4567,
        0x18DA_00F1,
        0x1FFF_FFFF,
    ];
    for (i, &id) in ids.iter().enumerate() {
        for len in 0..=8 {
            let data = pattern(len, i as u8);
            let sent = CanDataFrame::new(eid(id), &data).expect("valid frame");
            tx.write_frame(&sent).expect("write");
            let got = rx.read_frame_timeout(T).expect("read");
            let CanFrame::Data(got) = got else {
                panic!("expected a data frame, got {got:?}");
            };
            assert!(got.is_extended(), "id {id:#x} lost its EFF flag");
            assert_eq!(got.raw_id(), id);
            assert_eq!(got.data(), &data[..], "id {id:#x} len {len}");
        }
    }
}

#[test]
fn remote_frames_keep_their_dlc() {
    let iface = can_if();
    let tx = open(&iface);
    let rx = open(&iface);
    for dlc in [0usize, 1, 8] {
        let sent = CanRemoteFrame::new_remote(eid(0x1ABC_DE00), dlc).expect("rtr");
        tx.write_frame(&sent).expect("write");
        match rx.read_frame_timeout(T).expect("read") {
            CanFrame::Remote(r) => {
                assert_eq!(r.raw_id(), 0x1ABC_DE00);
                assert_eq!(r.dlc(), dlc);
            }
            other => panic!("expected a remote frame, got {other:?}"),
        }
    }
}

#[test]
fn standard_and_extended_ids_with_the_same_number_are_distinct() {
    let iface = can_if();
    let tx = open(&iface);
    let rx = open(&iface);
    let sid = Id::Standard(StandardId::new(0x123).expect("11-bit"));
    tx.write_frame(&CanDataFrame::new(sid, &[1]).expect("frame"))
        .expect("write");
    tx.write_frame(&CanDataFrame::new(eid(0x123), &[2]).expect("frame"))
        .expect("write");
    let a = rx.read_frame_timeout(T).expect("read");
    let b = rx.read_frame_timeout(T).expect("read");
    assert!(!a.is_extended() && a.raw_id() == 0x123 && a.data() == [1]);
    assert!(b.is_extended() && b.raw_id() == 0x123 && b.data() == [2]);
}

#[test]
fn kernel_filter_passes_only_the_matching_29_bit_ids() {
    let iface = can_if();
    let tx = open(&iface);
    let rx = open(&iface);
    // Accept node address 0x42 in the low byte of an extended id, any priority/message.
    let eff = 0x8000_0000u32;
    rx.set_filters(&[CanFilter::new(eff | 0x42, eff | 0xFF)])
        .expect("filter");
    for id in [
        0x0000_0042u32,
        0x0000_0043,
        0x1ABC_DE42,
        0x1ABC_DE41,
        0x0000_0142,
    ] {
        tx.write_frame(&CanDataFrame::new(eid(id), &id.to_be_bytes()).expect("frame"))
            .expect("write");
    }
    // A standard frame 0x042 must not pass an EFF filter.
    let sid = Id::Standard(StandardId::new(0x042).expect("11-bit"));
    tx.write_frame(&CanDataFrame::new(sid, &[0]).expect("frame"))
        .expect("write");
    let mut got = Vec::new();
    loop {
        match rx.read_frame_timeout(Duration::from_millis(300)) {
            Ok(f) => got.push(f.raw_id()),
            Err(e) if e.kind() == std::io::ErrorKind::TimedOut || e.should_retry() => break,
            Err(e) => panic!("read: {e}"),
        }
    }
    assert_eq!(got, vec![0x0000_0042, 0x1ABC_DE42, 0x0000_0142]);
}

#[test]
fn a_socket_does_not_receive_its_own_frames_unless_asked() {
    let iface = can_if();
    let s = open(&iface);
    s.write_frame(&CanDataFrame::new(eid(0x0BAD_0001), &[9]).expect("frame"))
        .expect("write");
    let e = s
        .read_frame_timeout(Duration::from_millis(300))
        .expect_err("own frame echoed without CAN_RAW_RECV_OWN_MSGS");
    assert_eq!(e.kind(), std::io::ErrorKind::TimedOut);
    s.set_recv_own_msgs(true).expect("recv own");
    s.write_frame(&CanDataFrame::new(eid(0x0BAD_0002), &[8]).expect("frame"))
        .expect("write");
    assert_eq!(
        s.read_frame_timeout(T).expect("own frame").raw_id(),
        0x0BAD_0002
    );
}

#[test]
fn the_classic_interface_refuses_fd_frames() {
    let s = CanFdSocket::open(&can_if()).expect("open fd socket on the classic interface");
    let fd = CanFdFrame::new(eid(0x100), &[0u8; 12]).expect("fd frame");
    let e = s
        .write_frame(&fd)
        .expect_err("an FD frame on an mtu-16 interface must fail");
    assert_eq!(e.raw_os_error(), Some(libc::EINVAL), "{e}");
}
