//! Shared test support: hand-written golden payloads (from SPEC.md) and helpers.
#![allow(dead_code)]

pub mod gen;
pub mod golden;

use iadcs_protocol::layout::{for_each_leaf, Leaf, Prim, Ty};

/// Parse hex with any separators (spaces, `|`, newlines).
pub fn hex(s: &str) -> Vec<u8> {
    let digits: Vec<u8> = s.bytes().filter(u8::is_ascii_hexdigit).collect();
    assert!(digits.len() % 2 == 0, "odd number of hex digits in {s:?}");
    digits
        .chunks(2)
        .map(|c| u8::from_str_radix(std::str::from_utf8(c).unwrap(), 16).unwrap())
        .collect()
}

/// Upper-case hex with single spaces.
pub fn to_hex(b: &[u8]) -> String {
    b.iter()
        .map(|x| format!("{x:02X}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A leaf's dotted path: `wheels[1].speed_rpm`.
pub fn leaf_path(l: &Leaf<'_>) -> String {
    l.path
        .iter()
        .filter(|s| !s.name.is_empty())
        .map(|s| match s.index {
            Some(i) => format!("{}[{i}]", s.name),
            None => s.name.to_string(),
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// Every leaf of `ty`: (path, offset, prim, enum values?, unit).
pub fn leaves(ty: &Ty) -> Vec<(String, usize, Prim, bool, &'static str)> {
    let mut v = Vec::new();
    for_each_leaf(ty, &mut |l| {
        v.push((
            leaf_path(l),
            l.offset,
            l.prim,
            l.values.is_some(),
            l.field.unit,
        ))
    });
    v
}

/// The value of a leaf read from payload bytes, as f64 (exact for every type but u64/i64,
/// which the tests keep below 2^53 or compare as integers).
pub fn read_leaf(p: Prim, b: &[u8]) -> f64 {
    match p {
        Prim::U8 => f64::from(b[0]),
        Prim::I8 => f64::from(b[0] as i8),
        Prim::U16 => f64::from(u16::from_be_bytes([b[0], b[1]])),
        Prim::I16 => f64::from(i16::from_be_bytes([b[0], b[1]])),
        Prim::U32 => f64::from(u32::from_be_bytes(b[..4].try_into().unwrap())),
        Prim::I32 => f64::from(i32::from_be_bytes(b[..4].try_into().unwrap())),
        Prim::F32 => f64::from(f32::from_be_bytes(b[..4].try_into().unwrap())),
        Prim::U64 => u64::from_be_bytes(b[..8].try_into().unwrap()) as f64,
    }
}

/// The leaf as exact text (what the C harness prints): integers in decimal, floats as their bits.
pub fn leaf_text(p: Prim, b: &[u8]) -> String {
    match p {
        Prim::U64 => u64::from_be_bytes(b[..8].try_into().unwrap()).to_string(),
        Prim::F32 => format!("0x{:08X}", u32::from_be_bytes(b[..4].try_into().unwrap())),
        _ => format!("{}", read_leaf(p, b) as i64),
    }
}

/// Fail with a clear message when an external tool is missing (never skip silently).
pub fn require_tool(cmd: &str, args: &[&str], hint: &str) {
    let ok = std::process::Command::new(cmd)
        .args(args)
        .output()
        .map(|o| o.status.success())
        .unwrap_or(false);
    assert!(
        ok,
        "required tool `{cmd}` is not available ({hint}); run scripts/setup"
    );
}

/// Compare a generated file with the committed one; with `IADCS_BLESS=1` write it instead.
pub fn check_generated(rel: &str, content: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    if std::env::var_os("IADCS_BLESS").is_some() {
        std::fs::write(&path, content).unwrap();
        return;
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        have == content,
        "{rel} is out of date with the crate's layouts; regenerate with `IADCS_BLESS=1 cargo test -p iadcs-protocol`"
    );
}

/// Compare the region between `<!-- BEGIN name -->` and `<!-- END name -->` of a committed
/// file with `content`; with `IADCS_BLESS=1` rewrite that region.
pub fn check_region(rel: &str, name: &str, content: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    let text = std::fs::read_to_string(&path).unwrap();
    let begin = format!("<!-- BEGIN {name} -->\n");
    let end = format!("<!-- END {name} -->");
    let a = text
        .find(&begin)
        .unwrap_or_else(|| panic!("{rel}: no `{}` marker", begin.trim()))
        + begin.len();
    let b = text[a..]
        .find(&end)
        .unwrap_or_else(|| panic!("{rel}: no `{end}` marker"))
        + a;
    if std::env::var_os("IADCS_BLESS").is_some() {
        let new = format!("{}{}{}", &text[..a], content, &text[b..]);
        std::fs::write(&path, new).unwrap();
        return;
    }
    assert!(
        text[a..b] == *content,
        "{rel}: region `{name}` is out of date; regenerate with `IADCS_BLESS=1 cargo test -p iadcs-protocol`"
    );
}

/// Defined values of an enum leaf.
pub type EnumValues = Option<&'static [(u8, &'static str)]>;

/// Call `f(path, offset, prim, enum values, unit)` for every leaf of `ty`.
pub fn leaves_full(ty: &Ty, f: &mut dyn FnMut(&str, usize, Prim, EnumValues, &'static str)) {
    for_each_leaf(ty, &mut |l| {
        f(&leaf_path(l), l.offset, l.prim, l.values, l.field.unit)
    });
}
