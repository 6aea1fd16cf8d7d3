//! The recorder's pcapng as Wireshark reads it: a file written by `adcs_hil::pcapng` is opened by
//! Debian's `tshark` (installed by scripts/setup), an independent reader, and the fields it
//! decodes (addresses, ports, UDP checksum status, CAN identifier and flags, data, direction,
//! comment, time stamp) are compared with what was written.

use std::net::SocketAddrV4;
use std::process::Command;

use adcs_hil::pcapng::{
    ipv4_udp, socketcan, Direction, PcapngWriter, LINKTYPE_CAN_SOCKETCAN, LINKTYPE_IPV4,
    LINKTYPE_USER0,
};

fn tshark(file: &std::path::Path, fields: &[&str]) -> Vec<Vec<String>> {
    let mut cmd = Command::new("tshark");
    cmd.arg("-r").arg(file).args([
        "-o",
        "udp.check_checksum:TRUE",
        "-o",
        "ip.check_checksum:TRUE",
    ]);
    cmd.args(["-T", "fields", "-E", "separator=|", "-E", "occurrence=f"]);
    for f in fields {
        cmd.args(["-e", f]);
    }
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("tshark not runnable ({e}); run scripts/setup"));
    assert!(
        out.status.success(),
        "tshark failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| l.split('|').map(str::to_string).collect())
        .collect()
}

#[test]
fn tshark_decodes_udp_can_and_uart_frames_as_written() {
    let dir = std::env::temp_dir().join(format!("adcs-pcapng-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("wire.pcapng");

    let obc: SocketAddrV4 = "127.0.0.1:40123".parse().unwrap();
    let unit: SocketAddrV4 = "127.0.0.1:5001".parse().unwrap();
    let payload: Vec<u8> = (0u8..45).collect();
    let wall0 = 1_516_579_200_000_000_000u64; // 2018-01-22T00:00:00Z
    {
        let file = std::fs::File::create(&path).unwrap();
        let mut w = PcapngWriter::new(std::io::BufWriter::new(file), "adcs-hil test").unwrap();
        let udp = w.interface(LINKTYPE_IPV4, "unit-udp").unwrap();
        let can = w.interface(LINKTYPE_CAN_SOCKETCAN, "vcan0").unwrap();
        let uart = w.interface(LINKTYPE_USER0, "uart").unwrap();
        let mut buf = Vec::new();
        ipv4_udp(obc, unit, &payload, &mut buf);
        w.packet(udp, wall0, 1_000, Direction::In, &buf).unwrap();
        ipv4_udp(unit, obc, &payload[..7], &mut buf);
        w.packet(udp, wall0 + 250_000, 2_000, Direction::Out, &buf)
            .unwrap();
        socketcan(0x18DA_F130, true, false, &[0x10, 0x20, 0xAA], &mut buf);
        w.packet(can, wall0 + 500_000, 3_000, Direction::Out, &buf)
            .unwrap();
        socketcan(0x0CF0_0401, true, true, &[0x55; 20], &mut buf);
        w.packet(can, wall0 + 750_000, 4_000, Direction::In, &buf)
            .unwrap();
        w.packet(uart, wall0 + 1_000_000, 5_000, Direction::In, &[0xDE, 0xAD])
            .unwrap();
        // A datagram damaged after its checksum was computed: tshark must call it bad.
        ipv4_udp(obc, unit, &payload, &mut buf);
        buf[30] ^= 0x01;
        w.packet(udp, wall0 + 1_250_000, 6_000, Direction::In, &buf)
            .unwrap();
        w.flush().unwrap();
    }

    let rows = tshark(
        &path,
        &[
            "frame.interface_name",
            "frame.time_epoch",
            "frame.comment",
            "frame.packet_flags_direction",
            "ip.src",
            "udp.srcport",
            "udp.dstport",
            "udp.length",
            "udp.checksum.status",
            "ip.checksum.status",
            "can.id",
            "can.flags.xtd",
            "can.len",
            "frame.len",
        ],
    );
    assert_eq!(rows.len(), 6, "{rows:?}");
    let f = |r: usize, c: usize| rows[r].get(c).map(String::as_str).unwrap_or("");
    // Interfaces, time stamps (ns resolution) and the simulation-time comment.
    let names = ["unit-udp", "unit-udp", "vcan0", "vcan0", "uart", "unit-udp"];
    for (r, name) in names.iter().enumerate() {
        assert_eq!(f(r, 0), *name, "row {r}");
        let t: f64 = f(r, 1).parse().expect("epoch seconds");
        let want = (wall0 + r as u64 * 250_000) as f64 * 1e-9;
        assert!((t - want).abs() < 1e-6, "row {r}: time {t} vs {want}");
        assert_eq!(f(r, 2), format!("sim_ns={}", (r + 1) * 1000), "row {r}");
    }
    // Direction: 1 inbound, 2 outbound (pcapng epb_flags).
    let dirs = [
        "0x00000001",
        "0x00000002",
        "0x00000002",
        "0x00000001",
        "0x00000001",
        "0x00000001",
    ];
    for (r, d) in dirs.iter().enumerate() {
        assert_eq!(f(r, 3), *d, "direction of row {r}");
    }
    // UDP inside the synthetic IPv4 header: real ports, lengths, a good checksum (status 2).
    assert_eq!(
        (f(0, 4), f(0, 5), f(0, 6), f(0, 7)),
        ("127.0.0.1", "40123", "5001", "53")
    );
    assert_eq!((f(1, 5), f(1, 6), f(1, 7)), ("5001", "40123", "15"));
    // Wireshark's checksum status: 0 bad, 1 good, 2 unverified.
    for r in [0, 1] {
        assert_eq!(f(r, 8), "1", "UDP checksum status of row {r}");
        assert_eq!(f(r, 9), "1", "IPv4 header checksum status of row {r}");
    }
    assert_eq!(
        f(5, 8),
        "0",
        "the damaged datagram's checksum must be flagged bad"
    );
    // CAN: identifiers (tshark prints them in decimal), extended flag, length; classic 16
    // bytes, FD 72 bytes.
    assert_eq!(f(2, 10), 0x18DA_F130u32.to_string());
    assert_eq!((f(2, 11), f(2, 12), f(2, 13)), ("1", "3", "16"));
    assert_eq!(f(3, 10), 0x0CF0_0401u32.to_string());
    assert_eq!((f(3, 11), f(3, 12), f(3, 13)), ("1", "20", "72"));
    // UART: the bytes as written under the user link type.
    assert_eq!(f(4, 13), "2");
    let data = tshark(&path, &["frame.number", "data.data"]);
    assert_eq!(data[4].get(1).map(String::as_str), Some("dead"), "{data:?}");
    std::fs::remove_dir_all(&dir).ok();
}
