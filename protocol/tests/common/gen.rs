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
                s.push_str("| Hex | Decimal | Name |\n|---|---|---|\n");
                for (v, n) in values {
                    writeln!(s, "| `0x{v:02X}` | {v} | `{n}` |").unwrap();
                }
                s.push_str("\nAny other value: `OutOfRange`, `detail` = the field's offset.\n");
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

/// (path, offset, type, enum values, unit) of a leaf.
pub type Leaf = (String, usize, Prim, super::EnumValues, &'static str);

/// Every leaf of `ty`, for the C generator.
pub fn leaf_list(ty: &Ty) -> Vec<Leaf> {
    let mut v = Vec::new();
    iadcs_protocol::layout::for_each_leaf(ty, &mut |l| {
        v.push((leaf_path(l), l.offset, l.prim, l.values, l.field.unit))
    });
    v
}

// ------------------------------------------------------------------------------------- C

/// `SensorTm` → `sensor_tm`, `ExtSensorTm` → `ext_sensor_tm`.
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

fn c_prim(p: Prim) -> &'static str {
    match p {
        Prim::U8 => "uint8_t",
        Prim::I8 => "int8_t",
        Prim::U16 => "uint16_t",
        Prim::I16 => "int16_t",
        Prim::U32 => "uint32_t",
        Prim::I32 => "int32_t",
        Prim::U64 => "uint64_t",
        Prim::F32 => "float",
    }
}

fn c_type(t: &Ty) -> String {
    match t.shape {
        Shape::Prim(p) => c_prim(p).into(),
        Shape::Enum(_) => "uint8_t".into(),
        Shape::Struct(_) => format!("iadcs_{}_t", snake(t.name)),
    }
}

fn c_comment(s: &str) -> String {
    s.trim().replace("*/", "* /")
}

const C_BANNER: &str = "/* GENERATED from the iadcs-protocol crate's layout tables by protocol/tests/common/gen.rs.\n * Do not edit: run `IADCS_BLESS=1 cargo test -p iadcs-protocol` to regenerate. Byte layouts:\n * protocol/SPEC.md. */\n";

/// Unit-set payload structs (the ones OBC firmware needs), in dependency order.
fn c_types() -> Vec<Ty> {
    let sim_only: BTreeSet<&str> = {
        let unit_names: BTreeSet<&str> = {
            let mut v = BTreeSet::new();
            for t in all_types_of(false) {
                v.insert(t.name);
            }
            v
        };
        all_types()
            .iter()
            .map(|t| t.name)
            .filter(|n| !unit_names.contains(n))
            .collect()
    };
    let mut v: Vec<Ty> = all_types()
        .into_iter()
        .filter(|t| !sim_only.contains(t.name))
        .collect();
    // nested types first: sort by depth (a type after everything it contains)
    fn depth(t: &Ty) -> usize {
        match t.shape {
            Shape::Struct(fields) => 1 + fields.iter().map(|f| depth(&f.ty)).max().unwrap_or(0),
            _ => 0,
        }
    }
    v.sort_by_key(depth);
    v
}

fn all_types_of(sim_set: bool) -> Vec<Ty> {
    let mut v = Vec::new();
    let mut add = |t: Ty| {
        fn visit(t: &Ty, out: &mut Vec<Ty>) {
            if t.count == 0 || matches!(t.shape, Shape::Prim(_)) {
                return;
            }
            out.push(Ty { count: 1, ..*t });
            if let Shape::Struct(fields) = t.shape {
                for f in fields {
                    visit(&f.ty, out);
                }
            }
        }
        visit(&t, &mut v);
    };
    if sim_set {
        for op in sim::Op::ALL {
            add(op.request());
            add(op.response());
        }
    } else {
        for op in unit::Op::ALL {
            add(op.request());
            add(op.response());
        }
        add(ErrorReply::TY);
        add(unit::OperationMode::TY);
    }
    v
}

/// `protocol/c/iadcs_msgs.h`.
pub fn c_msgs_h() -> String {
    let mut s = format!("{C_BANNER}#ifndef IADCS_MSGS_H\n#define IADCS_MSGS_H\n\n#include <stddef.h>\n#include <stdint.h>\n\n");
    s.push_str("/* ---- command IDs (group << 8 | cmd) ---- */\n");
    for op in unit::Op::ALL {
        writeln!(
            s,
            "#define IADCS_CMD_{} 0x{:04X}u /* {} */",
            snake(op.name()).to_uppercase(),
            op.id().to_u16(),
            c_comment(op.doc())
        )
        .unwrap();
    }
    s.push_str("\n/* ---- enumerations (one byte on the wire) ---- */\n");
    for t in c_types() {
        if let Shape::Enum(values) = t.shape {
            writeln!(s, "/* {}: {} */", t.name, c_comment(t.doc)).unwrap();
            for (v, n) in values {
                writeln!(
                    s,
                    "#define IADCS_{}_{} 0x{v:02X}u",
                    snake(t.name).to_uppercase(),
                    snake(n).to_uppercase()
                )
                .unwrap();
            }
            writeln!(s, "int iadcs_{}_valid(uint8_t v);\n", snake(t.name)).unwrap();
        }
    }
    s.push_str("/* ---- payload structs ---- */\n");
    for t in c_types() {
        let Shape::Struct(fields) = t.shape else {
            continue;
        };
        let n = snake(t.name);
        writeln!(
            s,
            "/* {} */\n#define IADCS_{}_SIZE {}u\ntypedef struct {{",
            c_comment(t.doc),
            n.to_uppercase(),
            t.size()
        )
        .unwrap();
        for f in fields {
            let arr = if f.ty.count > 1 {
                format!("[{}]", f.ty.count)
            } else {
                String::new()
            };
            let unit = if f.unit.is_empty() {
                String::new()
            } else {
                format!(" [{}]", f.unit)
            };
            writeln!(
                s,
                "    {} {}{arr}; /* {}{unit} */",
                c_type(&f.ty),
                f.name,
                c_comment(f.doc)
            )
            .unwrap();
        }
        writeln!(s, "}} iadcs_{n}_t;").unwrap();
        writeln!(
            s,
            "/* Writes IADCS_{}_SIZE bytes; returns that size. */",
            n.to_uppercase()
        )
        .unwrap();
        writeln!(
            s,
            "size_t iadcs_pack_{n}(const iadcs_{n}_t *v, uint8_t *out);"
        )
        .unwrap();
        writeln!(
            s,
            "/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */"
        )
        .unwrap();
        writeln!(
            s,
            "int iadcs_unpack_{n}(const uint8_t *in, size_t len, iadcs_{n}_t *v);\n"
        )
        .unwrap();
    }
    s.push_str(
        "/* ---- the command table ---- */\ntypedef struct {\n    uint16_t id;\n    const char *name;\n    uint16_t request_size;  /* payload of a Request */\n    uint16_t response_size; /* payload of a Response or Telemetry (0 = acknowledgement) */\n} iadcs_op_t;\n\nextern const iadcs_op_t iadcs_ops[];\nextern const size_t iadcs_ops_count;\n/* The entry of a command ID, or NULL. */\nconst iadcs_op_t *iadcs_find_op(uint16_t id);\n/* Fixed payload size of a message (kind, id): >= 0, or IADCS_E_UNKNOWN. Errors may carry any\n * ID; telemetry exists only for commands with return data. */\nint iadcs_payload_size(uint8_t kind, uint16_t id);\n\n#endif /* IADCS_MSGS_H */\n",
    );
    s
}

fn put_fn(p: Prim) -> &'static str {
    match p {
        Prim::U8 => "iadcs_put_u8",
        Prim::I8 => "iadcs_put_i8",
        Prim::U16 => "iadcs_put_u16",
        Prim::I16 => "iadcs_put_i16",
        Prim::U32 => "iadcs_put_u32",
        Prim::I32 => "iadcs_put_i32",
        Prim::U64 => "iadcs_put_u64",
        Prim::F32 => "iadcs_put_f32",
    }
}

/// `protocol/c/iadcs_msgs.c`.
pub fn c_msgs_c() -> String {
    let mut s = format!("{C_BANNER}#include \"iadcs.h\"\n\n");
    for t in c_types() {
        if let Shape::Enum(values) = t.shape {
            writeln!(
                s,
                "int iadcs_{}_valid(uint8_t v) {{\n    switch (v) {{",
                snake(t.name)
            )
            .unwrap();
            for (v, _) in values {
                writeln!(s, "    case 0x{v:02X}u:").unwrap();
            }
            s.push_str("        return 1;\n    default:\n        return 0;\n    }\n}\n\n");
        }
    }
    for t in c_types() {
        let Shape::Struct(_) = t.shape else { continue };
        let n = snake(t.name);
        writeln!(
            s,
            "size_t iadcs_pack_{n}(const iadcs_{n}_t *v, uint8_t *out) {{"
        )
        .unwrap();
        for (path, off, prim, _, _) in leaf_list(&t) {
            writeln!(s, "    {}(out + {off}, v->{path});", put_fn(prim)).unwrap();
        }
        writeln!(s, "    return IADCS_{}_SIZE;\n}}\n", n.to_uppercase()).unwrap();
        writeln!(
            s,
            "int iadcs_unpack_{n}(const uint8_t *in, size_t len, iadcs_{n}_t *v) {{"
        )
        .unwrap();
        writeln!(
            s,
            "    if (len != IADCS_{}_SIZE) return IADCS_E_LENGTH;",
            n.to_uppercase()
        )
        .unwrap();
        for (path, off, prim, values, _) in leaf_list(&t) {
            let get = put_fn(prim).replace("put", "get");
            writeln!(s, "    v->{path} = {get}(in + {off});").unwrap();
            if prim == Prim::F32 {
                writeln!(
                    s,
                    "    if (!iadcs_f32_finite(in + {off})) return IADCS_E_RANGE;"
                )
                .unwrap();
            }
            if values.is_some() {
                // find the enum type of this leaf by its value list
                let et = c_types()
                    .into_iter()
                    .find(|e| matches!(e.shape, Shape::Enum(v) if v == values.unwrap()))
                    .map(|e| snake(e.name))
                    .unwrap_or_else(|| panic!("enum type of {path}"));
                writeln!(
                    s,
                    "    if (!iadcs_{et}_valid(v->{path})) return IADCS_E_RANGE;"
                )
                .unwrap();
            }
        }
        s.push_str("    return IADCS_OK;\n}\n\n");
    }
    s.push_str("const iadcs_op_t iadcs_ops[] = {\n");
    for op in unit::Op::ALL {
        writeln!(
            s,
            "    {{0x{:04X}u, \"{}\", {}u, {}u}},",
            op.id().to_u16(),
            op.name(),
            op.request().size(),
            op.response().size()
        )
        .unwrap();
    }
    writeln!(
        s,
        "}};\nconst size_t iadcs_ops_count = {};\n",
        unit::Op::ALL.len()
    )
    .unwrap();
    s.push_str(
        "const iadcs_op_t *iadcs_find_op(uint16_t id) {\n    size_t i;\n    for (i = 0; i < iadcs_ops_count; i++) {\n        if (iadcs_ops[i].id == id) return &iadcs_ops[i];\n    }\n    return NULL;\n}\n\nint iadcs_payload_size(uint8_t kind, uint16_t id) {\n    const iadcs_op_t *op;\n    if (kind == IADCS_KIND_ERROR) return (int)IADCS_ERROR_REPLY_SIZE;\n    op = iadcs_find_op(id);\n    if (!op) return IADCS_E_UNKNOWN;\n    switch (kind) {\n    case IADCS_KIND_REQUEST:\n        return op->request_size;\n    case IADCS_KIND_RESPONSE:\n        return op->response_size;\n    default:\n        return op->response_size ? (int)op->response_size : IADCS_E_UNKNOWN;\n    }\n}\n",
    );
    s
}

/// `protocol/c/test/harness_gen.c`: per-type round trip, sample and print for the test harness.
pub fn c_harness_gen() -> String {
    let mut s = format!("{C_BANNER}#include <inttypes.h>\n#include <stdio.h>\n\n#include \"../iadcs.h\"\n#include \"harness.h\"\n\n");
    let types: Vec<Ty> = c_types()
        .into_iter()
        .filter(|t| matches!(t.shape, Shape::Struct(_)))
        .collect();
    // payload type of (kind, id): index into `types`, -1 = empty payload
    s.push_str("int payload_type(uint8_t kind, uint16_t id) {\n");
    s.push_str("    if (kind == IADCS_KIND_ERROR) return ");
    let idx = |name: &str| types.iter().position(|t| t.name == name).unwrap();
    writeln!(s, "{};", idx("ErrorReply")).unwrap();
    s.push_str("    switch (id) {\n");
    for op in unit::Op::ALL {
        let r = |t: Ty| {
            if t.size() == 0 {
                -1
            } else {
                idx(t.name) as i64
            }
        };
        writeln!(
            s,
            "    case 0x{:04X}u: return kind == IADCS_KIND_REQUEST ? {} : {};",
            op.id().to_u16(),
            r(op.request()),
            r(op.response())
        )
        .unwrap();
    }
    s.push_str("    default: return -2;\n    }\n}\n\n");
    for t in &types {
        let n = snake(t.name);
        writeln!(s, "static void print_{n}(const iadcs_{n}_t *v, FILE *o) {{").unwrap();
        for (path, _, prim, _, _) in leaf_list(t) {
            match prim {
                Prim::F32 => writeln!(s, "    {{ uint32_t u; memcpy(&u, &v->{path}, 4); fprintf(o, \" 0x%08\" PRIX32, u); }}").unwrap(),
                Prim::U64 => writeln!(s, "    fprintf(o, \" %\" PRIu64, v->{path});").unwrap(),
                p if p.signed() => writeln!(s, "    fprintf(o, \" %ld\", (long)v->{path});").unwrap(),
                _ => writeln!(s, "    fprintf(o, \" %lu\", (unsigned long)v->{path});").unwrap(),
            }
        }
        s.push_str("}\n\n");
        writeln!(s, "static void sample_{n}(iadcs_{n}_t *v, uint32_t seed, uint32_t *k) {{\n    uint32_t h;").unwrap();
        for (path, _, prim, values, _) in leaf_list(t) {
            s.push_str("    h = mix(seed, *k); (*k)++;\n");
            if let Some(values) = values {
                let list: Vec<String> = values.iter().map(|(v, _)| format!("0x{v:02X}u")).collect();
                writeln!(
                    s,
                    "    {{ static const uint8_t vals[] = {{{}}}; v->{path} = vals[h % {}u]; }}",
                    list.join(", "),
                    values.len()
                )
                .unwrap();
                continue;
            }
            match prim {
                Prim::F32 => writeln!(
                    s,
                    "    v->{path} = ((float)(h % 20001u) - 10000.0f) / 8.0f;"
                )
                .unwrap(),
                Prim::U64 => writeln!(
                    s,
                    "    v->{path} = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);"
                )
                .unwrap(),
                Prim::U8 | Prim::U16 | Prim::U32 => {
                    writeln!(s, "    v->{path} = ({})h;", c_prim(prim)).unwrap()
                }
                Prim::I8 => writeln!(s, "    v->{path} = (int8_t)(uint8_t)h;").unwrap(),
                Prim::I16 => writeln!(s, "    v->{path} = (int16_t)(uint16_t)h;").unwrap(),
                Prim::I32 => writeln!(s, "    v->{path} = (int32_t)h;").unwrap(),
            }
        }
        s.push_str("}\n\n");
    }
    s.push_str("int roundtrip(int type, const uint8_t *in, size_t len, uint8_t *out, FILE *o) {\n    int r;\n    switch (type) {\n");
    for (i, t) in types.iter().enumerate() {
        let n = snake(t.name);
        writeln!(s, "    case {i}: {{ iadcs_{n}_t v; r = iadcs_unpack_{n}(in, len, &v); if (r) return r; print_{n}(&v, o); return (int)iadcs_pack_{n}(&v, out); }}").unwrap();
    }
    s.push_str("    default: return IADCS_E_UNKNOWN;\n    }\n}\n\n");
    s.push_str("int sample(int type, uint32_t seed, uint8_t *out, FILE *o) {\n    uint32_t k = 0;\n    switch (type) {\n");
    for (i, t) in types.iter().enumerate() {
        let n = snake(t.name);
        writeln!(s, "    case {i}: {{ iadcs_{n}_t v; sample_{n}(&v, seed, &k); print_{n}(&v, o); return (int)iadcs_pack_{n}(&v, out); }}").unwrap();
    }
    s.push_str("    default: return IADCS_E_UNKNOWN;\n    }\n}\n");
    s
}

// ------------------------------------------------------------------------------ Wireshark

fn lua_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.trim().chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            '\n' => o.push_str("\\n"),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The Lua name of a field's element type: a primitive's (`u16`, `f32` …) or a named type's.
fn lua_ty(t: &Ty) -> &'static str {
    match t.shape {
        Shape::Prim(p) => p.name(),
        Shape::Enum(_) | Shape::Struct(_) => t.name,
    }
}

/// A payload as the Lua table names it: `nil` (none), or a type name (a top-level array or
/// primitive gets its element type and count).
fn lua_payload(t: &Ty) -> String {
    if t.size() == 0 {
        return "nil".into();
    }
    match (t.shape, t.count) {
        (Shape::Struct(_), 1) => lua_str(t.name),
        _ => format!("{{ ty = {}, count = {} }}", lua_str(lua_ty(t)), t.count),
    }
}

const LUA_BANNER: &str = "-- GENERATED from the iadcs-protocol crate's layout tables by protocol/tests/common/gen.rs.\n-- Do not edit: run `IADCS_BLESS=1 cargo test -p iadcs-protocol` to regenerate. Byte layouts:\n-- protocol/SPEC.md. Loaded by iadcs.lua (the dissector) from its own folder.\n";

/// `protocol/wireshark/iadcs_fields.lua`: every payload type (fields in wire order with type,
/// count, unit and description), every enumeration, and both command tables, for the
/// dissector `protocol/wireshark/iadcs.lua`.
pub fn wireshark_lua() -> String {
    let mut s = format!("{LUA_BANNER}\nlocal M = {{}}\n\n");
    s.push_str("-- Payload structs: fields in wire order (big-endian, no padding).\nM.types = {\n");
    for t in all_types() {
        let Shape::Struct(fields) = t.shape else {
            continue;
        };
        writeln!(
            s,
            "  [{}] = {{ size = {}, doc = {}, fields = {{",
            lua_str(t.name),
            t.size(),
            lua_str(t.doc)
        )
        .unwrap();
        for f in fields {
            writeln!(
                s,
                "    {{ name = {}, ty = {}, count = {}, unit = {}, doc = {} }},",
                lua_str(f.name),
                lua_str(lua_ty(&f.ty)),
                f.ty.count,
                lua_str(f.unit),
                lua_str(f.doc)
            )
            .unwrap();
        }
        s.push_str("  } },\n");
    }
    s.push_str("}\n\n-- Enumerations (one byte): value → name.\nM.enums = {\n");
    for t in all_types() {
        let Shape::Enum(values) = t.shape else {
            continue;
        };
        write!(s, "  [{}] = {{", lua_str(t.name)).unwrap();
        for (v, n) in values {
            write!(s, " [0x{v:02X}] = {},", lua_str(n)).unwrap();
        }
        s.push_str(" },\n");
    }
    s.push_str("}\n\n");
    let ops = |s: &mut String, name: &str, rows: Vec<(u16, &str, Ty, Ty, &str)>| {
        writeln!(
            s,
            "-- {name}: command ID (group << 8 | cmd) → name, request and response payloads.\nM.{name} = {{"
        )
        .unwrap();
        for (id, n, req, resp, d) in rows {
            writeln!(
                s,
                "  [0x{id:04X}] = {{ name = {}, request = {}, response = {}, doc = {} }},",
                lua_str(n),
                lua_payload(&req),
                lua_payload(&resp),
                lua_str(d)
            )
            .unwrap();
        }
        s.push_str("}\n\n");
    };
    ops(
        &mut s,
        "unit",
        unit::Op::ALL
            .iter()
            .map(|o| {
                (
                    o.id().to_u16(),
                    o.name(),
                    o.request(),
                    o.response(),
                    o.doc(),
                )
            })
            .collect(),
    );
    ops(
        &mut s,
        "sim",
        sim::Op::ALL
            .iter()
            .map(|o| {
                (
                    o.id().to_u16(),
                    o.name(),
                    o.request(),
                    o.response(),
                    o.doc(),
                )
            })
            .collect(),
    );
    writeln!(
        s,
        "-- The payload of every Error message.\nM.error_reply = {}\n\nreturn M",
        lua_payload(&ErrorReply::TY)
    )
    .unwrap();
    s
}
