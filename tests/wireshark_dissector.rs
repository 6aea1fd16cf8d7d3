//! The Lua dissector (`protocol/wireshark/iadcs.lua`) run by Debian's `tshark`:
//!
//! - on a capture written by the daemon's own pcapng writer (`adcs_hil::pcapng`, the link
//!   types the recorder uses) holding every message of both sets over UDP, every unit message
//!   over the UART (the recorder's deframed form) and over CAN (classic and FD, single frames
//!   and ISO-TP transfers made by the protocol crate's endpoints, flow control included):
//!   every payload field must decode to the value the crate encoded; a frame damaged after its
//!   CRC was computed, an unknown command, a wrong payload length, a NaN and an ISO-TP sequence
//!   gap must each be flagged (expert info) on exactly that frame;
//! - on the `wire.pcapng` the daemon recorded while a client set the torquer dipoles, read
//!   them back and polled sensor telemetry over UDP and over a UART (a socat pty pair), and
//!   sent one damaged datagram: the decoded fields must be the values sent and received.
//!
//! The daemon's CAN link needs SocketCAN (only in the VM of `tests-vcan/`); its frames reach
//! the capture through the same `socketcan()` record used here.

mod common;

use std::collections::BTreeSet;
use std::io::{Read, Write};
use std::net::SocketAddrV4;
use std::time::{Duration, Instant};

use adcs_hil::daemon::links::uart_raw;
use adcs_hil::pcapng::{
    ipv4_udp, socketcan, Direction, PcapngWriter, LINKTYPE_CAN_SOCKETCAN, LINKTYPE_IPV4,
    LINKTYPE_USER0,
};
use common::daemon::{config, scratch, Daemon, Obc};
use common::wireshark::{abbrs, expected, fields, Value};
use iadcs_protocol::can::{self, Endpoint, Role};
use iadcs_protocol::layout::{Ty, Wire};
use iadcs_protocol::unit::{Command as C, Dipoles, Op, Response as R};
use iadcs_protocol::{sim, uart, udp, unit, ErrorReply, Kind};

/// What one frame of the capture must decode to.
struct Expect {
    frame: usize,
    what: String,
    set: &'static str,
    command: String,
    kind: Kind,
    /// CRC status the dissector must report (`None`: the framing has none, CAN).
    crc: Option<&'static str>,
    values: std::collections::BTreeMap<String, Vec<Value>>,
}

fn payload_ty(kind: Kind, req: Ty, resp: Ty) -> Ty {
    match kind {
        Kind::Request => req,
        Kind::Error => ErrorReply::TY,
        _ => resp,
    }
}

/// Writes packets and counts frames (tshark numbers them from 1).
struct Capture {
    w: PcapngWriter<std::io::BufWriter<std::fs::File>>,
    frames: usize,
    buf: Vec<u8>,
}

impl Capture {
    fn packet(&mut self, iface: u32, dir: Direction, data: &[u8]) -> usize {
        self.frames += 1;
        let wall = 1_700_000_000_000_000_000 + self.frames as u64 * 1_000_000;
        self.w
            .packet(iface, wall, self.frames as i64, dir, data)
            .unwrap();
        self.frames
    }
    fn udp(&mut self, iface: u32, from: SocketAddrV4, to: SocketAddrV4, dgram: &[u8]) -> usize {
        let mut b = std::mem::take(&mut self.buf);
        ipv4_udp(from, to, dgram, &mut b);
        let n = self.packet(iface, Direction::In, &b);
        self.buf = b;
        n
    }
    fn can(&mut self, iface: u32, f: &can::CanFrame) -> usize {
        let mut b = std::mem::take(&mut self.buf);
        socketcan(f.id(), f.is_extended(), f.is_fd(), f.data(), &mut b);
        let n = self.packet(iface, Direction::In, &b);
        self.buf = b;
        n
    }
}

/// Sends `m` from the end that sends its kind to the other, both protocol-crate endpoints;
/// every frame either sends goes into the capture. Returns the frame that completed it.
fn can_transfer(cap: &mut Capture, iface: u32, m: &unit::Message, cfg: can::Config) -> usize {
    let (mut tx, mut rx) = if m.kind() == Kind::Request {
        (
            Endpoint::new(Role::Obc, cfg),
            Endpoint::new(Role::Unit, cfg),
        )
    } else {
        (
            Endpoint::new(Role::Unit, cfg),
            Endpoint::new(Role::Obc, cfg),
        )
    };
    tx.send(m, 0).unwrap();
    let mut done = None;
    for _ in 0..1000 {
        let mut moved = false;
        while let Some(f) = tx.poll(0).unwrap() {
            moved = true;
            let n = cap.can(iface, &f);
            if let Some(got) = rx.receive(&f, 0).unwrap() {
                assert_eq!(&got, m, "the receiving endpoint's message");
                done = Some(n);
            }
        }
        while let Some(f) = rx.poll(0).unwrap() {
            moved = true;
            cap.can(iface, &f);
            assert_eq!(tx.receive(&f, 0).unwrap(), None);
        }
        if !moved {
            break;
        }
    }
    done.expect("the transfer completed")
}

#[test]
fn every_message_of_both_sets_decodes_field_by_field_on_udp_uart_and_can() {
    let dir = scratch("wireshark-all");
    let path = dir.join("all.pcapng");
    let file = std::fs::File::create(&path).unwrap();
    let mut w = PcapngWriter::new(std::io::BufWriter::new(file), "adcs-hil test").unwrap();
    let ifs = [
        w.interface(LINKTYPE_IPV4, "unit-udp").unwrap(),
        w.interface(LINKTYPE_IPV4, "control-udp").unwrap(),
        w.interface(LINKTYPE_USER0, "serial").unwrap(),
        w.interface(LINKTYPE_CAN_SOCKETCAN, "can").unwrap(),
    ];
    let mut cap = Capture {
        w,
        frames: 0,
        buf: Vec::new(),
    };
    let obc: SocketAddrV4 = "127.0.0.1:40123".parse().unwrap();
    let unit_port: SocketAddrV4 = "127.0.0.1:47000".parse().unwrap();
    let control_port: SocketAddrV4 = "127.0.0.1:47001".parse().unwrap();
    let mut exp = Vec::new();
    let mut roots = vec![ErrorReply::TY];
    let mut seed = 1u32;
    let mut dgram = [0u8; udp::MAX_FRAME];
    let mut payload = [0u8; iadcs_protocol::MAX_PAYLOAD];
    let mut isotp_transfers = 0;

    for op in unit::Op::ALL {
        roots.extend([op.request(), op.response()]);
        for kind in Kind::ALL {
            if op.payload_size(kind).is_none() {
                continue;
            }
            seed += 1;
            let m = unit::Message::sample(kind, op.id(), seed)
                .unwrap_or_else(|e| panic!("{} {kind:?}: {e:?}", op.name()));
            let n = m.encode_payload(&mut payload).unwrap();
            let values = expected(
                &payload_ty(kind, op.request(), op.response()),
                &payload[..n],
            );
            let e = |frame, what: &str, crc| Expect {
                frame,
                what: format!("{what} {kind:?} {}", op.name()),
                set: "unit",
                command: op.name().to_string(),
                kind,
                crc,
                values: values.clone(),
            };
            let len = udp::encode(&m, seed as u16, 1_000 * u64::from(seed), &mut dgram).unwrap();
            let f = cap.udp(ifs[0], obc, unit_port, &dgram[..len]);
            exp.push(e(f, "UDP", Some("1")));
            let f = cap.packet(
                ifs[2],
                Direction::In,
                &uart_raw(kind, op.id(), &payload[..n]),
            );
            exp.push(e(f, "UART", Some("1")));
            for (cfg, what) in [(can::Config::CLASSIC, "CAN"), (can::Config::FD, "CAN FD")] {
                let before = cap.frames;
                let f = can_transfer(&mut cap, ifs[3], &m, cfg);
                isotp_transfers += usize::from(f > before + 1);
                exp.push(e(f, what, None));
            }
        }
    }
    for op in sim::Op::ALL {
        roots.extend([op.request(), op.response()]);
        for kind in Kind::ALL {
            if op.payload_size(kind).is_none() {
                continue;
            }
            seed += 1;
            let m = sim::Message::sample(kind, op.id(), seed)
                .unwrap_or_else(|e| panic!("{} {kind:?}: {e:?}", op.name()));
            let n = m.encode_payload(&mut payload).unwrap();
            let len = udp::encode(&m, seed as u16, 0, &mut dgram).unwrap();
            let f = cap.udp(ifs[1], obc, control_port, &dgram[..len]);
            exp.push(Expect {
                frame: f,
                what: format!("UDP {kind:?} {}", op.name()),
                set: "sim",
                command: op.name().to_string(),
                kind,
                crc: Some("1"),
                values: expected(
                    &payload_ty(kind, op.request(), op.response()),
                    &payload[..n],
                ),
            });
        }
    }
    // Damaged after the CRC was computed: a datagram's payload byte, a UART frame's CRC.
    let m = unit::Message::Request(C::SetDipoleAllMtqs(Dipoles {
        ma_m2: [100, -200, 300],
    }));
    let len = udp::encode(&m, 7, 0, &mut dgram).unwrap();
    dgram[17] ^= 0x10;
    let bad_udp = cap.udp(ifs[0], obc, unit_port, &dgram[..len]);
    let n = m.encode_payload(&mut payload).unwrap();
    let mut raw = uart_raw(Kind::Request, m.id(), &payload[..n]);
    *raw.last_mut().unwrap() ^= 0x01;
    let bad_uart = cap.packet(ifs[2], Direction::In, &raw);
    // Well-framed message errors (good CRCs): an unknown command (AA FE), a SetDateTime of 5
    // bytes instead of 6, a NaN in SetBdotGain; and an ISO-TP transfer whose second CF skips a
    // sequence number.
    let with_crc = |head: &[u8], payload: &[u8]| {
        let mut d = head.to_vec();
        d.extend_from_slice(&(payload.len() as u16).to_be_bytes());
        d.extend_from_slice(payload);
        let crc = iadcs_protocol::crc::crc32c(&d);
        d.extend_from_slice(&crc.to_be_bytes());
        d
    };
    let hdr = |g: u8, c: u8| [1u8, 0, 0, 9, 0, 0, 0, 0, 0, 0, 0, 0, g, c];
    let unknown = cap.udp(ifs[0], obc, unit_port, &with_crc(&hdr(0xAA, 0xFE), &[]));
    let short = cap.udp(
        ifs[0],
        obc,
        unit_port,
        &with_crc(&hdr(0xAA, 0x05), &[1, 2, 3, 4, 5]),
    );
    let nan = cap.udp(
        ifs[0],
        obc,
        unit_port,
        &with_crc(&hdr(0x31, 0x82), &f32::NAN.to_be_bytes()),
    );
    let isotp = |d: &[u8]| can::CanFrame::new(0x18DA_F130, true, d).unwrap();
    cap.can(ifs[3], &isotp(&[0x10, 0x4D, 0x01, 0xAA, 0x35, 0, 0, 0]));
    cap.can(ifs[3], &isotp(&[0x21, 0, 0, 0, 0, 0, 0, 0]));
    let skipped = cap.can(ifs[3], &isotp(&[0x23, 0, 0, 0, 0, 0, 0, 0]));
    cap.w.flush().unwrap();
    drop(cap);

    let mut names = BTreeSet::new();
    abbrs(&roots, &mut names);
    let mut cols: Vec<String> = [
        "frame.number",
        "iadcs.set",
        "iadcs.command",
        "iadcs.kind",
        "iadcs.crc.status",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let payload_cols: Vec<String> = names.into_iter().collect();
    cols.extend(payload_cols.iter().cloned());
    let rows = fields(&path, &[], None, &cols);
    let one = |r: &Vec<Vec<String>>, c: usize| r[c].join(";");
    let mut checked = 0usize;
    for e in &exp {
        let r = &rows[e.frame - 1];
        assert_eq!(one(r, 0), e.frame.to_string());
        assert_eq!(one(r, 1), e.set, "{}", e.what);
        assert_eq!(one(r, 2), e.command, "{}", e.what);
        assert_eq!(one(r, 3), (e.kind as u8).to_string(), "{}", e.what);
        assert_eq!(one(r, 4), e.crc.unwrap_or(""), "{}: CRC status", e.what);
        for (i, abbr) in payload_cols.iter().enumerate() {
            let got = &r[5 + i];
            let want = e.values.get(abbr).map(Vec::as_slice).unwrap_or(&[]);
            assert_eq!(
                got.len(),
                want.len(),
                "{}: {abbr} occurrences {got:?} vs {want:?}",
                e.what
            );
            for (g, w) in got.iter().zip(want) {
                assert!(w.matches(g), "{}: {abbr} = {g}, sent {w:?}", e.what);
                checked += 1;
            }
        }
    }
    assert!(
        isotp_transfers >= 20,
        "only {isotp_transfers} ISO-TP transfers"
    );
    assert!(checked > 3000, "only {checked} values compared");
    // Every payload field of both sets was shown by at least one frame.
    for (i, abbr) in payload_cols.iter().enumerate() {
        assert!(
            exp.iter().any(|e| !rows[e.frame - 1][5 + i].is_empty()),
            "{abbr} never decoded"
        );
    }
    for f in [bad_udp, bad_uart] {
        assert_eq!(one(&rows[f - 1], 4), "0", "frame {f}: CRC status");
        assert_eq!(one(&rows[f - 1], 2), "SetDipoleAllMtqs");
    }
    let flagged = fields(&path, &[], Some("iadcs.bad_crc"), &["frame.number".into()]);
    let flagged: Vec<String> = flagged.iter().map(|r| r[0].join("")).collect();
    assert_eq!(flagged, [bad_udp.to_string(), bad_uart.to_string()]);
    for (expert, frame) in [
        ("iadcs.unknown_command", unknown),
        ("iadcs.bad_length", short),
        ("iadcs.out_of_range", nan),
        ("iadcs.isotp.out_of_order", skipped),
    ] {
        let f = fields(&path, &[], Some(expert), &["frame.number".into()]);
        let f: Vec<String> = f.iter().map(|r| r[0].join("")).collect();
        assert_eq!(f, [frame.to_string()], "frames flagged {expert}");
    }
    eprintln!(
        "{} frames, {} messages, {isotp_transfers} ISO-TP transfers, {checked} field values compared",
        rows.len(),
        exp.len()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The OBC's end of the UART (raw bytes; frames by the protocol crate).
struct Uart {
    port: serialport::TTYPort,
    de: uart::Deframer,
}

impl Uart {
    fn call(&mut self, c: C) -> unit::Message {
        let mut b = [0u8; uart::MAX_WIRE];
        let n = uart::encode(&unit::Message::Request(c), &mut b).unwrap();
        self.port.write_all(&b[..n]).unwrap();
        let t0 = Instant::now();
        let mut rb = [0u8; 64];
        loop {
            assert!(t0.elapsed() < Duration::from_secs(10), "no UART reply");
            let n = match self.port.read(&mut rb) {
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::TimedOut => continue,
                Err(e) => panic!("read: {e}"),
            };
            for &x in &rb[..n] {
                if let Some(Ok(f)) = self.de.push(x) {
                    return f.message().expect("a reply of the unit's set");
                }
            }
        }
    }
}

fn f32s(v: &[f32]) -> Vec<Value> {
    v.iter().map(|x| Value::Float(*x)).collect()
}

fn ints<T: ToString>(v: &[T]) -> Vec<Value> {
    v.iter().map(|x| Value::Int(x.to_string())).collect()
}

/// socat, stopped when the test ends (also when it fails).
struct KillOnDrop(std::process::Child);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

#[test]
fn the_daemons_capture_decodes_to_the_values_sent() {
    let dir = scratch("wireshark-daemon");
    let (pa, pb) = (dir.join("unit-tty"), dir.join("obc-tty"));
    let _socat = KillOnDrop(common::pty::socat(&pa, &pb));
    let cfg = config(&dir, "");
    let dev = format!("{}@115200", pa.display());
    let d = Daemon::start(
        &cfg,
        &dir.join("run"),
        &["--clock", "lockstep", "--serial", &dev],
    );
    let (unit_port, control_port) = (d.unit.unwrap().port(), d.control.port());
    let mut obc = Obc::new(&d);
    obc.step(5);

    // UDP: torquers set and read back, sensor telemetry polled.
    let udp_set = Dipoles {
        ma_m2: [60, -45, 30],
    };
    assert_eq!(
        obc.unit(C::SetDipoleAllMtqs(udp_set)),
        R::Ack(Op::SetDipoleAllMtqs.id())
    );
    obc.step(1);
    assert_eq!(obc.unit(C::GetDipoleAllMtqs), R::GetDipoleAllMtqs(udp_set));
    let R::GetSensorTm(tm) = obc.unit(C::GetSensorTm) else {
        panic!("no sensor telemetry")
    };
    // One damaged datagram: a SetDipoleAllMtqs with a payload byte flipped after its CRC.
    let mut b = [0u8; udp::MAX_FRAME];
    let bad_set = Dipoles { ma_m2: [1, 2, 3] };
    let n = udp::encode(
        &unit::Message::Request(C::SetDipoleAllMtqs(bad_set)),
        999,
        0,
        &mut b,
    )
    .unwrap();
    b[17] ^= 0x40;
    obc.unit.raw(&b[..n]);

    // UART: torquers set and read back, attitude telemetry polled.
    let port = serialport::new(pb.to_string_lossy(), 115_200)
        .timeout(Duration::from_millis(50))
        .open_native()
        .expect("open the pty");
    let mut u = Uart {
        port,
        de: uart::Deframer::new(),
    };
    let uart_set = Dipoles {
        ma_m2: [-31, 32, -33],
    };
    assert_eq!(
        u.call(C::SetDipoleAllMtqs(uart_set)),
        unit::Message::Response(R::Ack(Op::SetDipoleAllMtqs.id()))
    );
    let unit::Message::Response(R::GetAttitudeTm(att)) = u.call(C::GetAttitudeTm) else {
        panic!("no attitude telemetry")
    };
    obc.stop();
    assert!(d.wait().1.success());

    let pcap = dir.join("run/wire.pcapng");
    let prefs = vec![
        format!("iadcs.unit_port:{unit_port}"),
        format!("iadcs.control_port:{control_port}"),
    ];
    let cols: Vec<String> = [
        "frame.interface_name",
        "iadcs.command",
        "iadcs.kind",
        "iadcs.crc.status",
        "iadcs.udp.seq",
        "iadcs.dipoles.ma_m2",
        "iadcs.sensor_tm.gyro1_mdps",
        "iadcs.sensor_tm.mag_ut",
        "iadcs.sensor_tm.st_q",
        "iadcs.sensor_tm.st_time_s",
        "iadcs.attitude_tm.q",
        "iadcs.attitude_tm.omega_radps",
        "iadcs.set",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows = fields(&pcap, &prefs, Some("iadcs"), &cols);
    let get = |r: &Vec<Vec<String>>, c: usize| r[c].join(";");
    let find = |iface: &str, cmd: &str, kind: u8, crc: &str| -> Vec<&Vec<Vec<String>>> {
        rows.iter()
            .filter(|r| {
                get(r, 0) == iface
                    && get(r, 1) == cmd
                    && get(r, 2) == kind.to_string()
                    && get(r, 3) == crc
            })
            .collect()
    };
    let matches = |got: &[String], want: &[Value]| {
        got.len() == want.len() && got.iter().zip(want).all(|(g, w)| w.matches(g))
    };
    // The requests' dipoles as sent, and the read-back's as answered.
    for (iface, set) in [("unit-udp", udp_set), ("serial", uart_set)] {
        let reqs = find(iface, "SetDipoleAllMtqs", 0, "1");
        assert_eq!(reqs.len(), 1, "{iface}: {rows:?}");
        assert!(
            matches(&reqs[0][5], &ints(&set.ma_m2)),
            "{iface}: {:?}",
            reqs[0][5]
        );
    }
    let read = find("unit-udp", "GetDipoleAllMtqs", 1, "1");
    assert_eq!(read.len(), 1);
    assert!(
        matches(&read[0][5], &ints(&udp_set.ma_m2)),
        "{:?}",
        read[0][5]
    );
    // The sensor telemetry as the client decoded it.
    let s = find("unit-udp", "GetSensorTm", 1, "1");
    assert_eq!(s.len(), 1);
    assert!(
        matches(&s[0][6], &f32s(&tm.gyro1_mdps)),
        "gyro {:?} vs {:?}",
        s[0][6],
        tm.gyro1_mdps
    );
    assert!(matches(&s[0][7], &f32s(&tm.mag_ut)), "mag {:?}", s[0][7]);
    assert!(matches(&s[0][8], &f32s(&tm.st_q)), "st_q {:?}", s[0][8]);
    assert!(
        matches(&s[0][9], &ints(&[tm.st_time_s])),
        "st_time {:?}",
        s[0][9]
    );
    let a = find("serial", "GetAttitudeTm", 1, "1");
    assert_eq!(a.len(), 1);
    assert!(matches(&a[0][10], &f32s(&att.q)), "q {:?}", a[0][10]);
    assert!(
        matches(&a[0][11], &f32s(&att.omega_radps)),
        "omega {:?}",
        a[0][11]
    );
    // Control requests on the control port are the simulator-control set.
    let steps: Vec<_> = rows
        .iter()
        .filter(|r| get(r, 0) == "control-udp" && get(r, 1) == "Step")
        .collect();
    assert!(
        steps.len() >= 4,
        "Step requests and replies: {}",
        steps.len()
    );
    assert!(steps.iter().all(|r| get(r, 12) == "sim"));
    // The damaged datagram: recorded as received, flagged, its sequence number intact.
    let bad = find("unit-udp", "SetDipoleAllMtqs", 0, "0");
    assert_eq!(bad.len(), 1, "{rows:?}");
    assert_eq!(get(bad[0], 4), "999");
    let flagged = fields(
        &pcap,
        &prefs,
        Some("iadcs.bad_crc"),
        &["iadcs.udp.seq".into()],
    );
    assert_eq!(flagged.len(), 1);
    assert_eq!(flagged[0][0], ["999"]);
    // Every recorded frame is one of ours.
    let all = fields(&pcap, &prefs, None, &["frame.number".into()]);
    assert_eq!(all.len(), rows.len(), "frames the dissector did not claim");
    std::fs::remove_dir_all(&dir).ok();
}
