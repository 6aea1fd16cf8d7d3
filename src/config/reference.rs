//! The configuration reference (`docs/config.md`, written by `tests/config_reference.rs`),
//! generated from the schema itself.
//!
//! [`schema`] lists every key [`Config`] accepts by asking its deserialiser: a table that is
//! given an unknown key answers with the names it knows (serde's `deny_unknown_fields`
//! message), and a leaf that is given a table answers with the type it expects. So the list
//! cannot drift from the structs. [`documented`] reads what a config file's comments say of
//! each key (`hil-config/picsat.toml` gives the PicSat value's source).

use super::Config;

/// The name no schema uses, given to a table to make it list the names it knows.
const PROBE: &str = "zz_probe";

/// What one key of the schema holds.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// A table (`[a.b]`).
    Table,
    /// An array of tables (`[[a.b]]`).
    TableArray,
    /// One of a fixed set of strings.
    Choice(Vec<String>),
    /// A value of the type the deserialiser names (`f64`, `a sequence`, …).
    Value(String),
}

/// One key of the schema: its dotted path (`orbit.keplerian.altitude_m`; an array of tables
/// contributes `name[]`) and what it holds.
#[derive(Debug, Clone, PartialEq)]
pub struct SchemaKey {
    pub path: String,
    pub kind: Kind,
}

/// A TOML document that sets `path` (segments; `[]` after a name means "inside an array of
/// tables") to `value`, written inline.
fn document_setting(path: &[String], value: &str) -> String {
    let mut v = value.to_string();
    for seg in path.iter().rev() {
        v = match seg.strip_suffix("[]") {
            Some(name) => format!("{{ {name} = [{v}] }}"),
            None => format!("{{ {seg} = {v} }}"),
        };
    }
    // The outermost inline table becomes the document: strip its braces.
    v.trim_start_matches('{')
        .trim_end_matches('}')
        .trim()
        .to_string()
}

/// The deserialiser's message for `path` = `value` (None: accepted).
fn probe(path: &[String], value: &str) -> Option<String> {
    let text = document_setting(path, value);
    toml::from_str::<Config>(&text)
        .err()
        .map(|e| e.message().trim().to_string())
}

/// The names inside backticks of a serde message, after its first one.
fn expected_names(msg: &str) -> Vec<String> {
    msg.split('`')
        .skip(1)
        .step_by(2)
        .skip(1)
        .map(str::to_string)
        .collect()
}

/// The fields of the table at `path`, if it is one.
fn fields(path: &[String]) -> Option<Vec<String>> {
    let mut p = path.to_vec();
    p.push(PROBE.into());
    let msg = probe(&p, "1")?;
    msg.starts_with(&format!("unknown field `{PROBE}`"))
        .then(|| expected_names(&msg))
}

fn walk(path: &mut Vec<String>, out: &mut Vec<SchemaKey>) {
    let names = fields(path).unwrap_or_default();
    for name in names {
        path.push(name.clone());
        let joined = path.join(".");
        if fields(path).is_some() {
            out.push(SchemaKey {
                path: joined,
                kind: Kind::Table,
            });
            walk(path, out);
            path.pop();
            continue;
        }
        path.pop();
        path.push(format!("{name}[]"));
        if fields(path).is_some() {
            out.push(SchemaKey {
                path: path.join("."),
                kind: Kind::TableArray,
            });
            walk(path, out);
            path.pop();
            continue;
        }
        path.pop();
        path.push(name);
        let as_table = probe(path, &format!("{{ {PROBE} = 1 }}")).unwrap_or_default();
        let as_string = probe(path, &format!("\"{PROBE}\"")).unwrap_or_default();
        let kind = if as_string.starts_with(&format!("unknown variant `{PROBE}`")) {
            Kind::Choice(expected_names(&as_string))
        } else {
            Kind::Value(
                as_table
                    .split_once("expected ")
                    .map_or(as_table.clone(), |(_, e)| e.to_string()),
            )
        };
        out.push(SchemaKey { path: joined, kind });
        path.pop();
    }
}

/// Every key of the schema, in the structs' order, tables before their keys.
pub fn schema() -> Vec<SchemaKey> {
    let mut out = Vec::new();
    walk(&mut Vec::new(), &mut out);
    out
}

/// What a config file's text says of one key: its value as written (`None` for a key shown
/// only in a comment, `# key = value`: an optional key the file leaves unset) and the comments
/// around it (the block above it and the one after its value).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Documented {
    pub value: Option<String>,
    pub text: String,
}

/// The bracket depth a line of TOML changes by (outside strings and comments).
fn depth_change(line: &str) -> i32 {
    let (mut d, mut in_str) = (0, false);
    for c in line.chars() {
        match c {
            '"' => in_str = !in_str,
            '#' if !in_str => break,
            '[' | '{' if !in_str => d += 1,
            ']' | '}' if !in_str => d -= 1,
            _ => {}
        }
    }
    d
}

/// `value  # comment` split at the comment (outside strings).
fn split_comment(s: &str) -> (&str, &str) {
    let mut in_str = false;
    for (i, c) in s.char_indices() {
        match c {
            '"' => in_str = !in_str,
            '#' if !in_str => return (s[..i].trim(), s[i + 1..].trim()),
            _ => {}
        }
    }
    (s.trim(), "")
}

/// `key = rest` if `line` is one (a bare key: letters, digits, `_`).
fn key_line(line: &str) -> Option<(&str, &str)> {
    let (k, rest) = line.split_once('=')?;
    let k = k.trim();
    (!k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'))
        .then(|| (k, rest.trim()))
}

/// The keys and tables a config file documents, by schema path (see [`SchemaKey::path`]),
/// with their comments. Reads the text line by line: table headers, `key = value` (values may
/// span lines), `# key = value` for optional keys, and comment blocks.
pub fn documented(text: &str) -> std::collections::BTreeMap<String, Documented> {
    let mut out = std::collections::BTreeMap::<String, Documented>::new();
    let mut table = String::new();
    let mut block: Vec<String> = Vec::new();
    let mut lines = text.lines().peekable();
    let mut last_key: Option<String> = None;
    let add = |out: &mut std::collections::BTreeMap<String, Documented>,
               path: String,
               value: Option<String>,
               text: String| {
        let e = out.entry(path).or_default();
        if e.value.is_none() {
            e.value = value;
        }
        if e.text.is_empty() {
            e.text = text;
        }
    };
    while let Some(raw) = lines.next() {
        let line = raw.trim();
        if line.is_empty() {
            block.clear();
            continue;
        }
        let full = |k: &str| {
            if table.is_empty() {
                k.to_string()
            } else {
                format!("{table}.{k}")
            }
        };
        if let Some(h) = line.strip_prefix("[[") {
            let name = h.split("]]").next().unwrap_or("").trim();
            table = format!("{name}[]");
            add(&mut out, table.clone(), None, block.join(" "));
            block.clear();
        } else if let Some(h) = line.strip_prefix('[') {
            table = h.split(']').next().unwrap_or("").trim().to_string();
            add(&mut out, table.clone(), None, block.join(" "));
            block.clear();
        } else if let Some(c) = line.strip_prefix('#') {
            let c = c.trim();
            // `#     # more`: the note of the commented key above goes on.
            if let (Some(more), Some(last)) = (c.strip_prefix('#'), last_key.as_ref()) {
                if let Some(e) = out.get_mut(last) {
                    e.text = format!("{} {}", e.text, more.trim()).trim().to_string();
                }
                continue;
            }
            // `# key = value  # note`: an optional key shown, not set.
            if let Some((k, rest)) = key_line(c) {
                let (_, note) = split_comment(rest);
                let mut t = block.clone();
                t.push(note.to_string());
                add(&mut out, full(k), None, t.join(" ").trim().to_string());
                last_key = Some(full(k));
                block.clear();
            } else {
                block.push(c.to_string());
            }
        } else if let Some((k, rest)) = key_line(line) {
            let (mut value, note) = split_comment(rest);
            let mut notes = vec![note.to_string()];
            let mut joined = value.to_string();
            let mut d = depth_change(rest);
            while d > 0 {
                let Some(next) = lines.next() else { break };
                d += depth_change(next);
                let (v, n) = split_comment(next.trim());
                joined.push(' ');
                joined.push_str(v);
                notes.push(n.to_string());
            }
            value = &joined;
            let mut t = block.clone();
            t.extend(notes.into_iter().filter(|n| !n.is_empty()));
            add(
                &mut out,
                full(k),
                Some(value.replace("[ ", "[").replace(" ]", "]")),
                t.join(" ").trim().to_string(),
            );
            block.clear();
        }
    }
    out
}
