//! The kernel's ISO-TP (`can-isotp`) in the VM, against can-utils' `isotpsend`/`isotprecv`, in
//! both directions, with single-frame and multi-frame payloads (74 bytes: the sensor telemetry
//! frame). A raw socket watches the wire and reassembles the segments independently, so the
//! test also shows the payload really went as first frame + consecutive frames + flow control.

use adcs_hil_vcan_tests::isotp::KernelIsoTp;
use adcs_hil_vcan_tests::proc::{receivers_on, wait_for_receivers, Tool};
use adcs_hil_vcan_tests::{can_if, hex_spaced, parse_hex_spaced, pattern};
use socketcan::{CanFrame, CanSocket, EmbeddedFrame, ExtendedId, Frame, Socket};
use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Duration;

/// The emulated unit (node 0x42) receives on `UNIT_RX` and answers on `UNIT_TX`
/// (29-bit, UDS-style normal fixed addressing 0x18DA<target><source>).
const UNIT_RX: u32 = 0x18DA_42F1;
const UNIT_TX: u32 = 0x18DA_F142;
const T: Duration = Duration::from_secs(10);
const LENGTHS: [usize; 5] = [1, 7, 8, 74, 1000];

fn eid(id: u32) -> ExtendedId {
    ExtendedId::new(id).expect("29-bit id")
}

/// Everything seen on the wire until it goes quiet.
fn drain(mon: &CanSocket) -> Vec<CanFrame> {
    let mut v = Vec::new();
    while let Ok(f) = mon.read_frame_timeout(Duration::from_millis(300)) {
        v.push(f);
    }
    v
}

/// Reassembles an ISO 15765-2 transfer from the raw frames on `data_id` (normal addressing),
/// checking the PCI of every frame; returns the payload and the number of flow-control frames
/// seen on `fc_id`.
fn reassemble(frames: &[CanFrame], data_id: u32, fc_id: u32) -> (Vec<u8>, usize, usize) {
    let data: Vec<&CanFrame> = frames
        .iter()
        .filter(|f| f.is_extended() && f.raw_id() == data_id)
        .collect();
    let fcs = frames
        .iter()
        .filter(|f| f.is_extended() && f.raw_id() == fc_id)
        .inspect(|f| assert_eq!(f.data()[0] & 0xF0, 0x30, "flow control PCI: {f:?}"))
        .count();
    let first = data.first().expect("no ISO-TP frame on the wire");
    let d = first.data();
    match d[0] >> 4 {
        0 => {
            let len = usize::from(d[0] & 0x0F);
            assert_eq!(data.len(), 1, "single frame followed by more frames");
            (d[1..1 + len].to_vec(), fcs, 1)
        }
        1 => {
            let len = (usize::from(d[0] & 0x0F) << 8) | usize::from(d[1]);
            let mut out = d[2..].to_vec();
            for (k, cf) in data[1..].iter().enumerate() {
                let c = cf.data();
                let sn = ((k + 1) & 0x0F) as u8;
                assert_eq!(c[0], 0x20 | sn, "consecutive frame {k}: PCI");
                out.extend_from_slice(&c[1..]);
            }
            assert!(out.len() >= len, "transfer short: {} < {len}", out.len());
            out.truncate(len);
            (out, fcs, data.len())
        }
        n => panic!("unexpected PCI type {n} in {first:?}"),
    }
}

fn expected_frames(len: usize) -> usize {
    if len <= 7 {
        1
    } else {
        1 + (len - 6).div_ceil(7)
    }
}

#[test]
fn isotpsend_to_a_kernel_isotp_socket() {
    let iface = can_if();
    for len in LENGTHS {
        let payload = pattern(len, len as u8);
        let unit = KernelIsoTp::open(&iface, eid(UNIT_RX), eid(UNIT_TX)).expect("isotp socket");
        let mon = CanSocket::open(&iface).expect("monitor");
        let mut tool = Tool::spawn(
            "isotpsend",
            Command::new("isotpsend")
                .args([
                    "-b",
                    "-s",
                    &format!("{UNIT_RX:08X}"),
                    "-d",
                    &format!("{UNIT_TX:08X}"),
                ])
                .arg(&iface)
                .stdin(Stdio::piped()),
        )
        .expect("spawn isotpsend");
        {
            let mut stdin = tool.stdin().expect("stdin");
            writeln!(stdin, "{}", hex_spaced(&payload)).expect("feed isotpsend");
        }
        let got = unit.recv(T).expect("receive");
        assert_eq!(got, payload, "len {len}");
        let out = tool.wait_output(T).expect("isotpsend exit");
        assert!(out.status.success(), "isotpsend: {out:?}");
        let (wire, fcs, n) = reassemble(&drain(&mon), UNIT_RX, UNIT_TX);
        assert_eq!(wire, payload, "wire reassembly, len {len}");
        assert_eq!(n, expected_frames(len), "frames for len {len}");
        assert_eq!(
            fcs,
            usize::from(len > 7),
            "flow control frames for len {len}"
        );
    }
}

#[test]
fn kernel_isotp_socket_to_isotprecv() {
    let iface = can_if();
    for len in LENGTHS {
        let payload = pattern(len, 0x40 ^ len as u8);
        let unit = KernelIsoTp::open(&iface, eid(UNIT_RX), eid(UNIT_TX)).expect("isotp socket");
        let mon = CanSocket::open(&iface).expect("monitor");
        let before = receivers_on(&iface).expect("rcvlist");
        let tool = Tool::spawn(
            "isotprecv",
            Command::new("isotprecv")
                .args([
                    "-s",
                    &format!("{UNIT_RX:08X}"),
                    "-d",
                    &format!("{UNIT_TX:08X}"),
                ])
                .arg(&iface)
                .stdout(Stdio::piped()),
        )
        .expect("spawn isotprecv");
        wait_for_receivers(&iface, before, T).expect("isotprecv listening");
        unit.send(&payload).expect("send");
        let out = tool.wait_output(T).expect("isotprecv exit");
        assert!(out.status.success(), "isotprecv: {out:?}");
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(
            parse_hex_spaced(&text).expect("isotprecv output"),
            payload,
            "len {len}"
        );
        let (wire, fcs, n) = reassemble(&drain(&mon), UNIT_TX, UNIT_RX);
        assert_eq!(wire, payload, "wire reassembly, len {len}");
        assert_eq!(n, expected_frames(len), "frames for len {len}");
        assert_eq!(
            fcs,
            usize::from(len > 7),
            "flow control frames for len {len}"
        );
    }
}

#[test]
fn two_kernel_isotp_sockets_talk_both_ways() {
    let iface = can_if();
    let unit = KernelIsoTp::open(&iface, eid(UNIT_RX), eid(UNIT_TX)).expect("unit");
    let obc = KernelIsoTp::open(&iface, eid(UNIT_TX), eid(UNIT_RX)).expect("obc");
    let request = pattern(2, 0xA1);
    let sensor_frame = pattern(74, 0x5E);
    obc.send(&request).expect("request");
    assert_eq!(unit.recv(T).expect("unit recv"), request);
    // The send blocks in a thread until the peer's flow control lets it finish.
    std::thread::scope(|s| {
        let h = s.spawn(|| unit.send(&sensor_frame));
        assert_eq!(obc.recv(T).expect("obc recv"), sensor_frame);
        h.join().expect("sender thread").expect("send");
    });
}
