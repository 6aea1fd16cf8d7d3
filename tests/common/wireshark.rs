//! Debian's `tshark` (installed by `scripts/setup`) with the project's Lua dissector
//! (`protocol/wireshark/iadcs.lua`), and the field values the dissector must show for a
//! payload, derived from the protocol crate's layout tables.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

use iadcs_protocol::layout::{Field, Prim, Shape, Ty};

pub const DISSECTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/protocol/wireshark/iadcs.lua");

/// tshark with the dissector on `file`, `-o` preferences `prefs`, display filter `filter`:
/// one row per frame kept, each field's occurrences in tree order (empty if absent). Fails if
/// tshark fails or reports a Lua error.
pub fn fields(
    file: &Path,
    prefs: &[String],
    filter: Option<&str>,
    fields: &[String],
) -> Vec<Vec<Vec<String>>> {
    let mut cmd = Command::new("tshark");
    cmd.arg("-r")
        .arg(file)
        .arg("-X")
        .arg(format!("lua_script:{DISSECTOR}"))
        .env("HOME", std::env::temp_dir());
    for p in prefs {
        cmd.args(["-o", p]);
    }
    if let Some(f) = filter {
        cmd.args(["-Y", f]);
    }
    cmd.args([
        "-T",
        "fields",
        "-E",
        "separator=|",
        "-E",
        "aggregator=;",
        "-E",
        "occurrence=a",
    ]);
    for f in fields {
        cmd.args(["-e", f]);
    }
    let out = cmd
        .output()
        .unwrap_or_else(|e| panic!("tshark not runnable ({e}); run scripts/setup"));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "tshark failed: {err}");
    assert!(
        !err.contains("Lua: Error") && !err.contains("lua_script"),
        "the dissector failed to load or run: {err}"
    );
    String::from_utf8(out.stdout)
        .expect("utf-8")
        .lines()
        .map(|l| {
            l.split('|')
                .map(|c| {
                    if c.is_empty() {
                        Vec::new()
                    } else {
                        c.split(';').map(str::to_string).collect()
                    }
                })
                .collect()
        })
        .collect()
}

/// `SensorTm` → `sensor_tm`, `RwXSpeed` → `rw_xspeed` (the dissector's field prefixes).
pub fn snake(name: &str) -> String {
    let mut s = String::new();
    let mut prev: Option<char> = None;
    for c in name.chars() {
        if c.is_ascii_uppercase() {
            if prev.is_some_and(|p| p.is_ascii_lowercase() || p.is_ascii_digit()) {
                s.push('_');
            }
            s.push(c.to_ascii_lowercase());
        } else {
            s.push(c);
        }
        prev = Some(c);
    }
    s
}

/// A leaf value as the dissector must show it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// An integer (decimal text, u64 included).
    Int(String),
    /// An enumeration byte.
    Enum(u8),
    /// An f32.
    Float(f32),
}

impl Value {
    /// Whether tshark's text `t` shows this value: integers exactly, enum bytes as `0xNN`,
    /// floats as the f32 they were (tshark prints them with enough digits to round-trip).
    pub fn matches(&self, t: &str) -> bool {
        match self {
            Value::Int(s) => t == s,
            Value::Enum(v) => t.eq_ignore_ascii_case(&format!("0x{v:02x}")),
            Value::Float(v) => t.parse::<f32>().is_ok_and(|x| x == *v),
        }
    }
}

/// Every payload field abbreviation (`iadcs.<type>.<field>`) of every named struct reachable
/// from `roots`, primitives and enumerations only (nested structs are subtrees).
pub fn abbrs(roots: &[Ty], out: &mut std::collections::BTreeSet<String>) {
    fn visit(t: &Ty, out: &mut std::collections::BTreeSet<String>) {
        if let Shape::Struct(fields) = t.shape {
            for f in fields {
                match f.ty.shape {
                    Shape::Struct(_) => visit(&f.ty, out),
                    _ => {
                        out.insert(format!("iadcs.{}.{}", snake(t.name), f.name));
                    }
                }
            }
        }
    }
    for r in roots {
        visit(r, out);
    }
}

/// The values the dissector must show for `payload` of type `ty`: abbreviation → occurrences
/// in wire order.
pub fn expected(ty: &Ty, payload: &[u8]) -> BTreeMap<String, Vec<Value>> {
    let mut out = BTreeMap::new();
    if let Shape::Struct(fields) = ty.shape {
        let mut off = 0;
        walk(ty.name, fields, payload, &mut off, &mut out);
        assert_eq!(off, payload.len(), "{}: payload length", ty.name);
    }
    out
}

fn walk(
    tname: &str,
    fields: &[Field],
    b: &[u8],
    off: &mut usize,
    out: &mut BTreeMap<String, Vec<Value>>,
) {
    for f in fields {
        let abbr = format!("iadcs.{}.{}", snake(tname), f.name);
        for _ in 0..f.ty.count {
            match f.ty.shape {
                Shape::Struct(sub) => walk(f.ty.name, sub, b, off, out),
                Shape::Enum(_) => {
                    out.entry(abbr.clone())
                        .or_default()
                        .push(Value::Enum(b[*off]));
                    *off += 1;
                }
                Shape::Prim(p) => {
                    let x = &b[*off..*off + p.size()];
                    let v = match p {
                        Prim::U8 => Value::Int(x[0].to_string()),
                        Prim::I8 => Value::Int((x[0] as i8).to_string()),
                        Prim::U16 => Value::Int(u16::from_be_bytes([x[0], x[1]]).to_string()),
                        Prim::I16 => Value::Int(i16::from_be_bytes([x[0], x[1]]).to_string()),
                        Prim::U32 => {
                            Value::Int(u32::from_be_bytes(x.try_into().unwrap()).to_string())
                        }
                        Prim::I32 => {
                            Value::Int(i32::from_be_bytes(x.try_into().unwrap()).to_string())
                        }
                        Prim::U64 => {
                            Value::Int(u64::from_be_bytes(x.try_into().unwrap()).to_string())
                        }
                        Prim::F32 => Value::Float(f32::from_be_bytes(x.try_into().unwrap())),
                    };
                    out.entry(abbr.clone()).or_default().push(v);
                    *off += p.size();
                }
            }
        }
    }
}
