//! The value of every signal of a message, taken from the typed Rust value (its `Debug` form)
//! rather than from the bytes the encoder produced, so that a decoder of the bytes on the bus
//! (cantools with `protocol/iadcs.dbc`, on the host) is compared with what was meant, not with
//! another reading of the same bytes.
//!
//! A payload struct prints as `Name { field: value, … }`; arrays as `[a, b, …]` (nested arrays
//! flatten to one index, as the layout's `count` does); enums as their variant name. The leaf
//! paths (`wheels[1].speed_rpm`) must come out exactly as [`iadcs_protocol::layout`] lists
//! them; [`expected_signals`] checks that and adds each leaf's unit from the layout.

use crate::{Error, Result};
use iadcs_protocol::layout::{for_each_leaf, Shape, Ty, Wire};
use iadcs_protocol::unit::{Message, Op};
use iadcs_protocol::{ErrorReply, Kind};

/// Artefacts of the VM test `protocol_frames`: the `candump -L` log of each bus, and one
/// line per frame sent ([`expected_line`]), classic frames first.
pub const LOG_CLASSIC: &str = "protocol-frames-classic.log";
pub const LOG_FD: &str = "protocol-frames-fd.log";
pub const EXPECTED: &str = "protocol-frames.expected";

/// A parsed `Debug` value.
#[derive(Debug, Clone, PartialEq)]
pub enum Node {
    /// A number, a unit enum variant or a unit struct (`12`, `-1.5e-7`, `Start`).
    Atom(String),
    /// `Name(a, b)`.
    Tuple(String, Vec<Node>),
    /// `Name { a: x, b: y }`.
    Struct(String, Vec<(String, Node)>),
    /// `[a, b]`.
    List(Vec<Node>),
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
}

impl Parser<'_> {
    fn err(&self, what: &str) -> Error {
        Error::Protocol(format!(
            "Debug text at {}: {what} in {:?}",
            self.i,
            String::from_utf8_lossy(self.s)
        ))
    }
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn eat(&mut self, c: u8) -> bool {
        self.ws();
        if self.s.get(self.i) == Some(&c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, c: u8) -> Result<()> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(self.err(&format!("expected '{}'", c as char)))
        }
    }
    fn token(&mut self) -> Result<String> {
        self.ws();
        let start = self.i;
        while self.i < self.s.len()
            && (self.s[self.i].is_ascii_alphanumeric() || b"_.-+".contains(&self.s[self.i]))
        {
            self.i += 1;
        }
        if start == self.i {
            return Err(self.err("expected a name or number"));
        }
        Ok(String::from_utf8_lossy(&self.s[start..self.i]).into_owned())
    }
    fn value(&mut self) -> Result<Node> {
        if self.eat(b'[') {
            let mut items = Vec::new();
            if !self.eat(b']') {
                loop {
                    items.push(self.value()?);
                    if self.eat(b']') {
                        break;
                    }
                    self.expect(b',')?;
                }
            }
            return Ok(Node::List(items));
        }
        let tok = self.token()?;
        if self.eat(b'(') {
            let mut items = Vec::new();
            loop {
                items.push(self.value()?);
                if self.eat(b')') {
                    break;
                }
                self.expect(b',')?;
            }
            return Ok(Node::Tuple(tok, items));
        }
        if self.eat(b'{') {
            let mut fields = Vec::new();
            if !self.eat(b'}') {
                loop {
                    let name = self.token()?;
                    self.expect(b':')?;
                    fields.push((name, self.value()?));
                    if self.eat(b'}') {
                        break;
                    }
                    self.expect(b',')?;
                }
            }
            return Ok(Node::Struct(tok, fields));
        }
        Ok(Node::Atom(tok))
    }
}

/// Parses a non-pretty `Debug` string (numbers, identifiers, tuples, structs, lists).
pub fn parse_debug(text: &str) -> Result<Node> {
    let mut p = Parser {
        s: text.as_bytes(),
        i: 0,
    };
    let v = p.value()?;
    p.ws();
    if p.i != p.s.len() {
        return Err(p.err("trailing text"));
    }
    Ok(v)
}

/// The first struct named `name` in `node`, depth first.
pub fn find_struct<'a>(node: &'a Node, name: &str) -> Option<&'a Node> {
    match node {
        Node::Struct(n, _) if n == name => Some(node),
        Node::Struct(_, fields) => fields.iter().find_map(|(_, v)| find_struct(v, name)),
        Node::Tuple(_, items) | Node::List(items) => {
            items.iter().find_map(|v| find_struct(v, name))
        }
        Node::Atom(_) => None,
    }
}

fn flatten_list<'a>(node: &'a Node, out: &mut Vec<&'a Node>) {
    match node {
        Node::List(items) => items.iter().for_each(|v| flatten_list(v, out)),
        other => out.push(other),
    }
}

fn leaves_into(prefix: &str, node: &Node, out: &mut Vec<(String, String)>) -> Result<()> {
    match node {
        Node::Atom(a) => out.push((prefix.to_owned(), a.clone())),
        Node::Struct(_, fields) => {
            for (name, v) in fields {
                let p = if prefix.is_empty() {
                    name.clone()
                } else {
                    format!("{prefix}.{name}")
                };
                leaves_into(&p, v, out)?;
            }
        }
        Node::List(_) => {
            let mut elems = Vec::new();
            flatten_list(node, &mut elems);
            for (i, e) in elems.into_iter().enumerate() {
                leaves_into(&format!("{prefix}[{i}]"), e, out)?;
            }
        }
        Node::Tuple(n, _) => {
            return Err(Error::Protocol(format!(
                "{prefix}: tuple {n}(…) inside a payload"
            )))
        }
    }
    Ok(())
}

/// `(path, value text)` of every leaf of a struct node, in field order.
pub fn struct_leaves(node: &Node) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    leaves_into("", node, &mut out)?;
    Ok(out)
}

/// The layout of the payload of a message of `kind` with command `op`.
pub fn payload_ty(kind: Kind, op: Op) -> Ty {
    match kind {
        Kind::Request => op.request(),
        Kind::Error => ErrorReply::TY,
        Kind::Response | Kind::Telemetry => op.response(),
    }
}

/// One signal: its leaf path, the value as the typed message holds it (in the unit's own
/// units, e.g. mA·m²), and the layout's unit of that field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Signal {
    pub path: String,
    pub value: String,
    pub unit: String,
}

/// Every signal of `msg`, from its `Debug` value, with the units of the layout. Fails if the
/// `Debug` leaves and the layout's leaves are not the same list of paths.
pub fn expected_signals(msg: &Message) -> Result<Vec<Signal>> {
    let op = Op::from_id(msg.id())
        .ok_or_else(|| Error::Protocol(format!("{:?}: not a command of the set", msg.id())))?;
    let ty = payload_ty(msg.kind(), op);
    let mut layout: Vec<(String, String)> = Vec::new();
    for_each_leaf(&ty, &mut |l| {
        let path = l
            .path
            .iter()
            .filter(|s| !s.name.is_empty())
            .map(|s| match s.index {
                Some(i) => format!("{}[{i}]", s.name),
                None => s.name.to_owned(),
            })
            .collect::<Vec<_>>()
            .join(".");
        layout.push((path, l.field.unit.to_owned()));
    });
    if ty.size() == 0 {
        return Ok(Vec::new());
    }
    if !matches!((ty.shape, ty.count), (Shape::Struct(_), 1)) {
        return Err(Error::Protocol(format!(
            "{}: payload {} is not a struct",
            op.name(),
            ty.name
        )));
    }
    let text = format!("{msg:?}");
    let tree = parse_debug(&text)?;
    let node = find_struct(&tree, ty.name)
        .ok_or_else(|| Error::Protocol(format!("no {} in {text}", ty.name)))?;
    let leaves = struct_leaves(node)?;
    let debug_paths: Vec<&str> = leaves.iter().map(|(p, _)| p.as_str()).collect();
    let layout_paths: Vec<&str> = layout.iter().map(|(p, _)| p.as_str()).collect();
    if debug_paths != layout_paths {
        return Err(Error::Protocol(format!(
            "{}: Debug leaves {debug_paths:?} != layout leaves {layout_paths:?}",
            op.name()
        )));
    }
    Ok(leaves
        .into_iter()
        .zip(layout)
        .map(|((path, value), (_, unit))| Signal { path, value, unit })
        .collect())
}

/// The tag of a kind in the artefact files (`REQ`, `RSP`, `ERR`, `TLM`, as in the DBC names).
pub fn kind_tag(kind: Kind) -> &'static str {
    kind.tag()
}

/// One artefact line: `<bus> <id hex> <kind tag> <command name> <path>=<value>|<unit> …`.
pub fn expected_line(bus: &str, id: u32, msg: &Message) -> Result<String> {
    let op = Op::from_id(msg.id())
        .ok_or_else(|| Error::Protocol(format!("{:?}: not a command of the set", msg.id())))?;
    let mut line = format!("{bus} {id:08X} {} {}", kind_tag(msg.kind()), op.name());
    for s in expected_signals(msg)? {
        if s.unit.contains([' ', '|']) || s.value.contains([' ', '|', '=']) {
            return Err(Error::Protocol(format!("unprintable signal {s:?}")));
        }
        line.push_str(&format!(" {}={}|{}", s.path, s.value, s.unit));
    }
    Ok(line)
}

#[cfg(test)]
mod tests {
    use super::*;
    use iadcs_protocol::can::single_frame_messages;

    #[test]
    fn parses_nested_debug() {
        let t =
            parse_debug("Telemetry(GetX(A { b: [1, -2], c: Start, d: C { e: 1.5e-7 } }))").unwrap();
        let s = find_struct(&t, "A").unwrap();
        assert_eq!(
            struct_leaves(s).unwrap(),
            [
                ("b[0]".into(), "1".into()),
                ("b[1]".into(), "-2".into()),
                ("c".into(), "Start".into()),
                ("d.e".into(), "1.5e-7".into()),
            ]
        );
        assert!(parse_debug("A { b: 1 ").is_err());
        assert!(parse_debug("A(1) x").is_err());
    }

    #[test]
    fn nested_arrays_flatten_to_one_index() {
        let t = parse_debug("M { m: [[1, 2], [3, 4]] }").unwrap();
        let paths: Vec<String> = struct_leaves(&t)
            .unwrap()
            .into_iter()
            .map(|l| l.0)
            .collect();
        assert_eq!(paths, ["m[0]", "m[1]", "m[2]", "m[3]"]);
    }

    /// Every message of the set (not only the single-frame ones): the Debug leaves are the
    /// layout's leaves, so the VM can describe any message it sends.
    #[test]
    fn debug_leaves_match_the_layout_for_every_message() {
        let mut n = 0;
        let mut signals = 0;
        for (kind, id) in single_frame_messages(true).chain(all_long_messages()) {
            for seed in 0..3 {
                let m = Message::sample(kind, id, seed).unwrap();
                let s = expected_signals(&m).unwrap();
                signals += s.len();
                n += 1;
                let line = expected_line("classic", 0, &m).unwrap();
                assert_eq!(line.split(' ').count(), 4 + s.len(), "{line}");
            }
        }
        assert!(
            n >= 900 && signals > 2500,
            "{n} messages, {signals} signals"
        );
    }

    fn all_long_messages() -> impl Iterator<Item = (Kind, iadcs_protocol::CommandId)> {
        Op::ALL.iter().flat_map(|op| {
            Kind::ALL
                .into_iter()
                .filter(move |&k| op.payload_size(k).is_some_and(|n| n > 64))
                .map(move |k| (k, op.id()))
        })
    }
}
