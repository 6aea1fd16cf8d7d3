//! `protocol/c/` against the crate: the generated C message code is current, it compiles
//! warning-free with gcc (C99), and frames round-trip between C and Rust in both directions
//! with every field value checked.
mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use common::gen::{c_harness_gen, c_msgs_c, c_msgs_h};
use common::{check_generated, leaf_text, leaves_full, require_tool, to_hex};
use iadcs_protocol::can::CanId;
use iadcs_protocol::layout::{sample, Ty};
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::{uart, udp, ErrorReply, Kind};

fn ty_of(op: Op, kind: Kind) -> Ty {
    match kind {
        Kind::Request => op.request(),
        Kind::Error => <ErrorReply as iadcs_protocol::layout::Wire>::TY,
        _ => op.response(),
    }
}

fn values(ty: &Ty, payload: &[u8]) -> String {
    let mut s = String::new();
    leaves_full(ty, &mut |_, off, prim, _, _| {
        s.push(' ');
        s.push_str(&leaf_text(prim, &payload[off..off + prim.size()]));
    });
    s
}

fn unhex(s: &str) -> Vec<u8> {
    common::hex(s)
}

fn deframe(bytes: &[u8]) -> Message {
    let mut d: uart::Deframer = uart::Deframer::new();
    let mut got = None;
    for &b in bytes {
        if let Some(r) = d.push(b) {
            got = Some(
                r.expect("C frame is valid for Rust")
                    .message()
                    .expect("C payload decodes in Rust"),
            );
        }
    }
    got.expect("a frame")
}

fn raw_uart(body: &[u8]) -> Vec<u8> {
    let mut raw = body.to_vec();
    raw.extend(iadcs_protocol::crc::crc16(body).to_be_bytes());
    let mut out = vec![0u8; raw.len() + 8];
    let n = cobs::encode(&raw, &mut out[1..]);
    out.truncate(n + 2);
    out[0] = 0;
    out[n + 1] = 0;
    out
}

fn build_harness() -> std::path::PathBuf {
    require_tool("gcc", &["--version"], "Debian package gcc");
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = std::env::temp_dir().join(format!("iadcs-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let exe = dir.join("harness");
    let out = Command::new("gcc")
        .args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-Werror",
            "-pedantic",
            "-O1",
            "-o",
        ])
        .arg(&exe)
        .args([
            "c/iadcs.c",
            "c/iadcs_msgs.c",
            "c/test/harness.c",
            "c/test/harness_gen.c",
        ])
        .current_dir(root)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "gcc failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    exe
}

fn run(exe: &std::path::Path, input: &str) -> Vec<String> {
    let mut child = Command::new(exe)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect()
}

#[test]
fn generated_c_is_current() {
    check_generated("c/iadcs_msgs.h", &c_msgs_h());
    check_generated("c/iadcs_msgs.c", &c_msgs_c());
    check_generated("c/test/harness_gen.c", &c_harness_gen());
}

#[test]
fn frames_round_trip_between_c_and_rust_both_ways() {
    let exe = build_harness();
    // (what we sent, what we expect back)
    enum Expect {
        Same(Message, String),
        Sample(Message, String),
        Exact(String),
        Err(i32),
    }
    let mut input = String::new();
    let mut expect = Vec::new();
    let mut n = 0u32;
    for &op in Op::ALL {
        for kind in Kind::ALL {
            let Some(size) = op.payload_size(kind) else {
                continue;
            };
            let ty = ty_of(op, kind);
            for _ in 0..2 {
                n += 1;
                let mut p = [0u8; 256];
                sample(&ty, n, &mut p);
                let m = Message::decode(kind, op.id(), &p[..size]).unwrap();
                let vals = if size == 0 {
                    String::new()
                } else {
                    values(&ty, &p[..size])
                };
                // Rust -> C -> Rust over UART
                let mut b = [0u8; uart::MAX_WIRE];
                let k = uart::encode(&m, &mut b).unwrap();
                input += &format!("R {}\n", to_hex(&b[..k]));
                expect.push(Expect::Same(m, vals.clone()));
                // Rust -> C -> Rust over UDP (the datagram comes back byte for byte)
                let mut d = [0u8; udp::MAX_FRAME];
                let k = udp::encode(&m, n as u16, u64::from(n) * 1_000_003, &mut d).unwrap();
                input += &format!("U {}\n", to_hex(&d[..k]));
                expect.push(Expect::Exact(format!(
                    "OK {} |{vals}",
                    to_hex(&d[..k]).replace(' ', "")
                )));
                // C -> Rust: C fills its struct from the same sample hash
                input += &format!("S {} {:04X} {n}\n", kind as u8, op.id().to_u16());
                expect.push(Expect::Sample(m, vals));
            }
            input += &format!("I {} {:04X} 30\n", kind as u8, op.id().to_u16());
            expect.push(Expect::Exact(format!(
                "OK {:08X}",
                CanId::new(kind, op.id(), 0x30).to_raw()
            )));
        }
    }
    // damaged and invalid frames get the C error codes
    let mut b = [0u8; uart::MAX_WIRE];
    let k = uart::encode(
        &Message::Request(iadcs_protocol::unit::Command::GetSensorTm),
        &mut b,
    )
    .unwrap();
    let mut bad = b[..k].to_vec();
    bad[4] ^= 0x01; // a data byte (bad[2] is a COBS code byte)
    input += &format!("R {}\n", to_hex(&bad));
    expect.push(Expect::Err(-2));
    input += &format!("R {}\n", to_hex(&raw_uart(&[0, 0xAA, 0xFE])));
    expect.push(Expect::Err(-3));
    input += &format!("R {}\n", to_hex(&raw_uart(&[0, 0xAA, 0x05, 1, 2, 3])));
    expect.push(Expect::Err(-4));
    input += &format!(
        "R {}\n",
        to_hex(&raw_uart(&[
            0, 0xC0, 0x01, 0x7F, 0xC0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0
        ]))
    );
    expect.push(Expect::Err(-5));
    input += &format!(
        "R {}\n",
        to_hex(&raw_uart(&[
            0, 0x36, 0x04, 7, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0
        ]))
    );
    expect.push(Expect::Err(-5));
    input += "R 00 09 01 02 00\n";
    expect.push(Expect::Err(-9));
    let mut d = [0u8; udp::MAX_FRAME];
    let k = udp::encode(
        &Message::Request(iadcs_protocol::unit::Command::ModeIdle),
        1,
        2,
        &mut d,
    )
    .unwrap();
    d[5] ^= 0x80;
    input += &format!("U {}\n", to_hex(&d[..k]));
    expect.push(Expect::Err(-2));

    let lines = run(&exe, &input);
    assert_eq!(lines.len(), expect.len());
    let mut checked = 0;
    for (line, e) in lines.iter().zip(&expect) {
        match e {
            Expect::Same(m, vals) | Expect::Sample(m, vals) => {
                let rest = line
                    .strip_prefix("OK ")
                    .unwrap_or_else(|| panic!("C said {line} for {m:?}"));
                let (frame, got_vals) = rest.split_once(" |").unwrap();
                assert_eq!(&deframe(&unhex(frame)), m, "C frame {frame}");
                assert_eq!(
                    got_vals,
                    vals.as_str(),
                    "field values of {m:?} as C sees them"
                );
            }
            Expect::Exact(s) => assert_eq!(line, s),
            Expect::Err(code) => assert_eq!(line, &format!("ERR {code}")),
        }
        checked += 1;
    }
    assert!(checked > 900, "{checked} exchanges");
    let _ = std::fs::remove_dir_all(exe.parent().unwrap());
}
