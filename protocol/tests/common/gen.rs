//! Generators of the documents that must follow the crate's layouts: SPEC.md's tables and
//! examples, `iadcs.dbc`, and the C message code. The committed files are compared with
//! these outputs by the tests (`IADCS_BLESS=1` rewrites them).

use std::collections::BTreeSet;
use std::fmt::Write;

use iadcs_protocol::can::{CanId, UNIT_ADDRESS};
use iadcs_protocol::layout::{Field, Prim, Shape, Ty, Wire};
use iadcs_protocol::{sim, unit, ErrorReply, Kind};

use super::{leaf_path, to_hex};

/// Every named type reachable from both message sets, in order of first appearance.
pub fn all_types() -> Vec<Ty> {
    let mut roots = Vec::new();
    for op in unit::Op::ALL {
        roots.push(op.request());
        roots.push(op.response());
    }
    for op in sim::Op::ALL {
        roots.push(op.request());
        roots.push(op.response());
    }
    roots.push(ErrorReply::TY);
    roots.push(unit::OperationMode::TY);
    let mut seen = BTreeSet::new();
    let mut out = Vec::new();
    fn visit(t: &Ty, seen: &mut BTreeSet<&'static str>, out: &mut Vec<Ty>) {
        if t.count == 0 || matches!(t.shape, Shape::Prim(_)) {
            return;
        }
        if !seen.insert(t.name) {
            return;
        }
        let one = Ty { count: 1, ..*t };
        out.push(one);
        if let Shape::Struct(fields) = t.shape {
            for f in fields {
                visit(&f.ty, seen, out);
            }
        }
    }
    for r in &roots {
        visit(r, &mut seen, &mut out);
    }
    out
}

fn anchor(name: &str) -> String {
    name.to_lowercase()
}

fn type_cell(t: &Ty) -> String {
    let base = match t.shape {
        Shape::Prim(p) => p.name().to_string(),
        Shape::Enum(_) | Shape::Struct(_) => format!("[{}](#{})", t.name, anchor(t.name)),
    };
    if t.count > 1 {
        format!("{base}[{}]", t.count)
    } else {
        base
    }
}

fn payload_cell(t: &Ty) -> String {
    if t.size() == 0 {
        "—".into()
    } else {
        format!("{} ({} B)", type_cell(t), t.size())
    }
}

fn doc(s: &str) -> String {
    s.trim().replace('|', "\\|")
}

/// SPEC.md region `commands:unit` / `commands:sim`.
pub fn commands_md(sim_set: bool) -> String {
    let mut s = String::from("| ID | Command | Request payload | Response payload | Description |\n|---|---|---|---|---|\n");
    let rows: Vec<(String, &str, Ty, Ty, &str)> = if sim_set {
        sim::Op::ALL
            .iter()
            .map(|o| {
                (
                    o.id().to_string(),
                    o.name(),
                    o.request(),
                    o.response(),
                    o.doc(),
                )
            })
            .collect()
    } else {
        unit::Op::ALL
            .iter()
            .map(|o| {
                (
                    o.id().to_string(),
                    o.name(),
                    o.request(),
                    o.response(),
                    o.doc(),
                )
            })
            .collect()
    };
    for (id, name, req, resp, d) in rows {
        writeln!(
            s,
            "| `{id}` | `{name}` | {} | {} | {} |",
            payload_cell(&req),
            payload_cell(&resp),
            doc(d)
        )
        .unwrap();
    }
    s
}

/// SPEC.md region `layouts`: one table per payload type.
pub fn layouts_md() -> String {
    let mut s = String::new();
    for t in all_types() {
        writeln!(s, "<a id=\"{}\"></a>", anchor(t.name)).unwrap();
        match t.shape {
            Shape::Struct(fields) => {
                writeln!(
                    s,
                    "#### `{}` — {} bytes\n\n{}\n",
                    t.name,
                    t.size(),
                    doc(t.doc)
                )
                .unwrap();
                s.push_str(
                    "| Bytes | Type | Field | Unit | Description |\n|---|---|---|---|---|\n",
                );
                let mut off = 0;
                for f in fields {
                    let n = f.ty.size();
                    let unit = if f.unit.is_empty() { "" } else { f.unit };
                    writeln!(
                        s,
                        "| {}–{} | {} | `{}` | {} | {} |",
                        off,
                        off + n - 1,
                        type_cell(&f.ty),
                        f.name,
                        unit,
                        doc(f.doc)
                    )
                    .unwrap();
                    off += n;
                }
            }
            Shape::Enum(values) => {
                writeln!(s, "#### `{}` — u8\n\n{}\n", t.name, doc(t.doc)).unwrap();
                s.push_str("| Value | Name |\n|---|---|\n");
                for (v, n) in values {
                    writeln!(s, "| `{v:02X}` | `{n}` |").unwrap();
                }
                s.push_str("\nAny other value: `OutOfRange`.\n");
            }
            Shape::Prim(_) => unreachable!(),
        }
        s.push('\n');
    }
    s
}

/// SPEC.md region `examples`: one line per golden message: `set KIND GG CC Name  bytes…`.
pub fn examples_md() -> String {
    let mut s = String::from("```text\n");
    let mut out = [0u8; 300];
    for (m, _) in super::golden::unit_cases() {
        let n = m.encode_unit(&mut out).unwrap();
        let op = unit::Op::from_id(m.id()).unwrap();
        writeln!(
            s,
            "unit {} {} {:<24} {}",
            m.kind().tag(),
            m.id(),
            op.name(),
            to_hex(&out[..n])
        )
        .unwrap();
    }
    for (m, _) in super::golden::sim_cases() {
        let n = m.encode_unit(&mut out).unwrap();
        let op = sim::Op::from_id(m.id()).unwrap();
        writeln!(
            s,
            "sim  {} {} {:<24} {}",
            m.kind().tag(),
            m.id(),
            op.name(),
            to_hex(&out[..n])
        )
        .unwrap();
    }
    s.push_str("```\n");
    s
}

// ----------------------------------------------------------------------------------- DBC

/// (factor, unit) of a DBC signal for a field unit: the unit's milli-units become SI.
pub fn dbc_scale(unit: &str) -> (f64, &str) {
    match unit {
        "mA.m2" => (0.001, "A.m2"),
        "mA" => (0.001, "A"),
        "mW" => (0.001, "W"),
        "mV" => (0.001, "V"),
        u => (1.0, u),
    }
}

/// Signal name of a leaf path: `wheels[1].speed_rpm` → `wheels_1_speed_rpm`.
pub fn signal_name(path: &str) -> String {
    path.replace("].", "_")
        .replace(['[', '.'], "_")
        .replace(']', "")
}

/// The single-frame messages in the DBC: (kind, op, frame id, payload type).
pub fn dbc_messages() -> Vec<(Kind, unit::Op, u32, Ty)> {
    let mut v = Vec::new();
    for &op in unit::Op::ALL {
        for kind in Kind::ALL {
            let Some(size) = op.payload_size(kind) else {
                continue;
            };
            if size > 8 {
                continue;
            }
            let ty = match kind {
                Kind::Request => op.request(),
                Kind::Error => ErrorReply::TY,
                _ => op.response(),
            };
            v.push((
                kind,
                op,
                CanId::new(kind, op.id(), UNIT_ADDRESS).to_raw(),
                ty,
            ));
        }
    }
    v
}

/// `protocol/iadcs.dbc`.
pub fn dbc() -> String {
    let mut s = String::from(
        "VERSION \"iadcs-protocol 1\"\n\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tVAL_\n\tSIG_VALTYPE_\n\nBS_:\n\nBU_: OBC IADCS\n\n",
    );
    let mut vals = String::new();
    let mut floats = String::new();
    let mut comments = String::new();
    for (kind, op, id, ty) in dbc_messages() {
        let dbc_id = id | 0x8000_0000;
        let sender = if kind == Kind::Request {
            "OBC"
        } else {
            "IADCS"
        };
        let receiver = if kind == Kind::Request {
            "IADCS"
        } else {
            "OBC"
        };
        writeln!(
            s,
            "BO_ {dbc_id} {}_{}: {} {sender}",
            kind.tag(),
            op.name(),
            ty.size()
        )
        .unwrap();
        writeln!(
            comments,
            "CM_ BO_ {dbc_id} \"{} {} ({}): {}\";",
            kind.tag(),
            op.name(),
            op.id(),
            op.doc().trim()
        )
        .unwrap();
        super::leaves_full(&ty, &mut |path, off, prim, values, unit| {
            let name = signal_name(path);
            let bits = prim.size() * 8;
            let start = off * 8 + 7;
            let sign = if prim.signed() { '-' } else { '+' };
            let (factor, u) = dbc_scale(unit);
            let (lo, hi) = match prim {
                Prim::F32 => (-3.4e38, 3.4e38),
                Prim::U64 => (0.0, 18446744073709551615.0),
                _ if prim.signed() => (
                    -(2f64.powi(bits as i32 - 1)) * factor,
                    (2f64.powi(bits as i32 - 1) - 1.0) * factor,
                ),
                _ => (0.0, (2f64.powi(bits as i32) - 1.0) * factor),
            };
            writeln!(
                s,
                " SG_ {name} : {start}|{bits}@0{sign} ({factor},0) [{lo}|{hi}] \"{u}\" {receiver}"
            )
            .unwrap();
            if prim == Prim::F32 {
                writeln!(floats, "SIG_VALTYPE_ {dbc_id} {name} : 1;").unwrap();
            }
            if let Some(values) = values {
                write!(vals, "VAL_ {dbc_id} {name}").unwrap();
                for (v, n) in values {
                    write!(vals, " {v} \"{n}\"").unwrap();
                }
                vals.push_str(" ;\n");
            }
        });
        s.push('\n');
    }
    s.push('\n');
    s.push_str(&comments);
    s.push_str(&floats);
    s.push_str(&vals);
    s
}

/// Every leaf of `ty` with its path, offset, type, enum values and unit.
pub fn field_unit(f: &Field) -> &'static str {
    f.unit
}

// Re-exported for the C generator.
pub fn leaf_list(
    ty: &Ty,
) -> Vec<(
    String,
    usize,
    Prim,
    Option<&'static [(u8, &'static str)]>,
    &'static str,
)> {
    let mut v = Vec::new();
    iadcs_protocol::layout::for_each_leaf(ty, &mut |l| {
        v.push((leaf_path(l), l.offset, l.prim, l.values, l.field.unit))
    });
    v
}
