//! `iadcs.dbc` is generated from the crate's layouts (and checked to be current), and
//! cantools, an independent implementation, decodes frames this crate encodes into exactly
//! the values of every signal.
mod common;

use std::fmt::Write;
use std::process::Command;

use common::gen::{dbc, dbc_messages, dbc_scale, signal_name};
use common::{check_generated, leaves_full, read_leaf, require_tool};
use iadcs_protocol::can;
use iadcs_protocol::layout::{sample, Prim};
use iadcs_protocol::unit::Message;

#[test]
fn dbc_is_current() {
    check_generated("iadcs.dbc", &dbc());
}

#[test]
fn cantools_decodes_every_signal_of_every_single_frame_message() {
    require_tool(
        "python3",
        &["-c", "import cantools"],
        "PyPI package cantools",
    );
    let mut lines = String::new();
    let mut expected_signals = 0;
    let msgs = dbc_messages();
    assert!(msgs.len() > 150, "{} single-frame messages", msgs.len());
    for (i, (kind, op, id, ty)) in msgs.iter().enumerate() {
        for seed in 0..3u32 {
            let mut p = [0u8; 8];
            let n = sample(ty, seed * 1000 + i as u32, &mut p);
            let m = Message::decode(*kind, op.id(), &p[..n]).unwrap();
            let f = can::encode_single(&m, can::UNIT_ADDRESS, false, false).unwrap();
            assert_eq!(f.id(), *id);
            let data = f.data();
            let hexdata: String = data.iter().map(|b| format!("{b:02X}")).collect();
            write!(
                lines,
                "{:08X} {}",
                f.id(),
                if data.is_empty() { "-" } else { &hexdata }
            )
            .unwrap();
            leaves_full(ty, &mut |path, off, prim, _values, unit| {
                let (factor, _) = dbc_scale(unit);
                let raw = &data[off..off + prim.size()];
                let v = match prim {
                    Prim::U64 => u64::from_be_bytes(raw.try_into().unwrap()).to_string(),
                    Prim::F32 => format!("{:e}", read_leaf(prim, raw) * factor),
                    _ if factor == 1.0 => (read_leaf(prim, raw) as i64).to_string(),
                    _ => format!("{:e}", read_leaf(prim, raw) * factor),
                };
                write!(lines, " {}={v}", signal_name(path)).unwrap();
                expected_signals += 1;
            });
            lines.push('\n');
        }
    }
    let dir = std::env::temp_dir().join(format!("iadcs-dbc-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let frames = dir.join("frames.txt");
    std::fs::write(&frames, &lines).unwrap();
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Command::new("python3")
        .arg(format!("{root}/tests/cantools_check.py"))
        .arg(format!("{root}/iadcs.dbc"))
        .arg(&frames)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "cantools disagrees:\n{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(
        stdout.trim(),
        format!("cantools-ok {} {expected_signals}", msgs.len() * 3)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
