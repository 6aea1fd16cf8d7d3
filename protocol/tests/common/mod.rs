//! Shared test support: hand-written golden payloads (from SPEC.md) and helpers.
#![allow(dead_code)]

pub mod gen;
pub mod golden;
pub mod ids;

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

/// What the generated-file checks do with the committed file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Compare only (the default).
    Check,
    /// Rewrite the committed file, then re-read and compare it like [`Mode::Check`].
    Bless,
}

impl Mode {
    /// The mode the environment asks for: `IADCS_BLESS` set = [`Mode::Bless`], refused (panics)
    /// when `CI` is set too.
    pub fn from_env() -> Mode {
        Mode::new(
            std::env::var_os("IADCS_BLESS").is_some(),
            std::env::var_os("CI").is_some(),
        )
    }

    /// `bless`: blessing was asked for; `ci`: running under CI. Blessing under CI panics: a
    /// CI run must compare against the committed files, never regenerate them (that would make
    /// every generated-file check pass whatever the crate emits).
    pub fn new(bless: bool, ci: bool) -> Mode {
        if !bless {
            return Mode::Check;
        }
        assert!(
            !ci,
            "IADCS_BLESS is set while CI is set: refusing to regenerate committed files in CI \
             (the generated-file checks would then pass whatever the crate emits); \
             bless locally and commit the result"
        );
        Mode::Bless
    }
}

fn manifest_path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Compare a generated file with the committed one; with `IADCS_BLESS=1` write it first.
pub fn check_generated(rel: &str, content: &str) {
    check_generated_at(&manifest_path(rel), rel, content, Mode::from_env());
}

/// [`check_generated`] on an explicit path and mode. After blessing the file is read back
/// and compared, so a bless that did not leave `content` on disk still fails.
pub fn check_generated_at(path: &std::path::Path, rel: &str, content: &str, mode: Mode) {
    if mode == Mode::Bless {
        std::fs::write(path, content).unwrap_or_else(|e| panic!("{rel}: cannot write: {e}"));
    }
    let have = std::fs::read_to_string(path).unwrap_or_default();
    match mode {
        Mode::Check => assert!(
            have == content,
            "{rel} is out of date with the crate's layouts; regenerate with `IADCS_BLESS=1 cargo test -p iadcs-protocol`"
        ),
        Mode::Bless => assert!(
            have == content,
            "{rel}: blessed, but the file read back differs from what was written"
        ),
    }
}

/// The byte range of the region between `<!-- BEGIN name -->\n` and `<!-- END name -->`.
fn region(text: &str, rel: &str, name: &str) -> std::ops::Range<usize> {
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
    a..b
}

/// Compare the region between `<!-- BEGIN name -->` and `<!-- END name -->` of a committed
/// file with `content`; with `IADCS_BLESS=1` rewrite that region first.
pub fn check_region(rel: &str, name: &str, content: &str) {
    check_region_at(&manifest_path(rel), rel, name, content, Mode::from_env());
}

/// [`check_region`] on an explicit path and mode. After blessing the file is read back and
/// its region compared, so a bless that did not leave `content` there (e.g. content holding
/// the region's own END marker) still fails.
pub fn check_region_at(path: &std::path::Path, rel: &str, name: &str, content: &str, mode: Mode) {
    let mut text = std::fs::read_to_string(path).unwrap();
    if mode == Mode::Bless {
        let r = region(&text, rel, name);
        let new = format!("{}{}{}", &text[..r.start], content, &text[r.end..]);
        std::fs::write(path, new).unwrap_or_else(|e| panic!("{rel}: cannot write: {e}"));
        text = std::fs::read_to_string(path).unwrap();
    }
    let r = region(&text, rel, name);
    match mode {
        Mode::Check => assert!(
            text[r] == *content,
            "{rel}: region `{name}` is out of date; regenerate with `IADCS_BLESS=1 cargo test -p iadcs-protocol`"
        ),
        Mode::Bless => assert!(
            text[r] == *content,
            "{rel}: region `{name}` blessed, but the file read back holds something else there"
        ),
    }
}

/// Defined values of an enum leaf.
pub type EnumValues = Option<&'static [(u8, &'static str)]>;

/// Call `f(path, offset, prim, enum values, unit)` for every leaf of `ty`.
pub fn leaves_full(ty: &Ty, f: &mut dyn FnMut(&str, usize, Prim, EnumValues, &'static str)) {
    for_each_leaf(ty, &mut |l| {
        f(&leaf_path(l), l.offset, l.prim, l.values, l.field.unit)
    });
}
