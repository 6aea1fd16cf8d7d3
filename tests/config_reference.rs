//! `docs/config.md`, the configuration reference, is generated here and must match.
//!
//! Every key comes from the schema itself (`adcs_hil::config::reference::schema`, which asks the
//! deserialiser); its description from the doc comment of the struct field that holds it (the
//! sources under `src/` and `fsw/src/`); its PicSat default from `hil-config/picsat.toml` (the
//! built-in defaults; keys that file leaves out, from `Config::default()`); the source of that
//! value from the file's comments; the unit from the key's suffix. The test fails when a key
//! has no description, or when `docs/config.md` differs from what this writes.
//! `ADCS_HIL_BLESS=1 cargo test --test config_reference` rewrites it.

use adcs_hil::config::reference::{documented, schema, Kind, SchemaKey};
use adcs_hil::config::Config;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// Field doc comments of one struct or enum body: field name → text.
type Body = BTreeMap<String, String>;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Every `struct`/`enum` body (and the `sections!` list) of the crates' sources, with the doc
/// comment of each field (`/// …` lines above `name: Type`).
fn bodies() -> Vec<Body> {
    let mut files = Vec::new();
    rust_files(&Path::new(ROOT).join("src"), &mut files);
    rust_files(&Path::new(ROOT).join("fsw/src"), &mut files);
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let mut body: Option<(Body, usize)> = None;
        let mut doc: Vec<String> = Vec::new();
        let mut variant_doc = String::new();
        for line in text.lines() {
            let t = line.trim();
            let opens = (t.contains("struct ") || t.contains("enum ") || t == "sections! {")
                && t.ends_with('{')
                && !t.starts_with("//");
            if body.is_none() {
                if opens {
                    body = Some((Body::new(), 1));
                }
                doc.clear();
                continue;
            }
            let (b, depth) = body.as_mut().unwrap();
            if let Some(d) = t.strip_prefix("///") {
                doc.push(d.trim().to_string());
                continue;
            }
            if t.starts_with("#[") || t.starts_with("//") {
                continue;
            }
            let field = t.strip_prefix("pub ").unwrap_or(t);
            // An enum variant with its fields on the line, `Name { a: T, b: U },`: the
            // variant's doc describes them.
            if let Some((variant, inner)) = field.split_once(" { ") {
                if variant.chars().all(|c| c.is_ascii_alphanumeric()) && !doc.is_empty() {
                    for f in inner.trim_end_matches(',').trim_end_matches('}').split(',') {
                        if let Some((name, _)) = f.split_once(':') {
                            b.entry(name.trim().to_string()).or_insert(doc.join(" "));
                        }
                    }
                    doc.clear();
                    continue;
                }
            }
            // A variant whose fields follow on their own lines: its doc describes them.
            if field.ends_with(" {") && field.split_whitespace().count() == 2 && !doc.is_empty() {
                variant_doc = doc.join(" ");
            }
            if doc.is_empty() && !variant_doc.is_empty() && *depth > 1 {
                doc.push(variant_doc.clone());
            }
            if let Some((name, _)) = field.split_once(':') {
                let name = name.trim();
                if !doc.is_empty()
                    && !name.is_empty()
                    && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                {
                    b.entry(name.to_string()).or_insert(doc.join(" "));
                }
            }
            doc.clear();
            *depth += t.matches('{').count();
            *depth -= t.matches('}').count().min(*depth);
            if *depth <= 1 {
                variant_doc.clear();
            }
            if *depth == 0 {
                out.push(body.take().unwrap().0);
            }
        }
    }
    out
}

/// The leaves of `Config::default()`'s pretty Debug text: path → value (`None` → "unset").
fn debug_defaults() -> BTreeMap<String, String> {
    let text = format!("{:#?}", Config::default());
    let mut out = BTreeMap::new();
    let mut path: Vec<String> = Vec::new();
    // (path length when an array opened, its items so far)
    let mut array: Option<(usize, Vec<String>, usize)> = None;
    for line in text.lines().skip(1) {
        let t = line.trim().trim_end_matches(',');
        if let Some((len, items, depth)) = array.as_mut() {
            if t == "]" && *depth == 0 {
                out.insert(path[..*len].join("."), format!("[{}]", items.join(", ")));
                path.truncate(*len - 1);
                array = None;
            } else if t.ends_with('[') {
                *depth += 1;
                items.push("[".into());
            } else if t == "]" {
                *depth -= 1;
                items.push("]".into());
            } else {
                items.push(t.to_string());
            }
            continue;
        }
        if t == "}" || t == ")" || t == "}," {
            if !t.starts_with(')') {
                path.pop();
            }
            continue;
        }
        let Some((name, value)) = t.split_once(": ") else {
            continue;
        };
        path.push(name.to_string());
        let value = value.trim_start_matches("Some(").trim();
        if value.ends_with('{') {
            continue; // a struct: its fields follow, `}` pops it
        }
        if value == "[" {
            array = Some((path.len(), Vec::new(), 0));
            continue;
        }
        let v = if value == "None" {
            "unset".to_string()
        } else {
            value.trim_end_matches(')').to_string()
        };
        out.insert(path.join("."), v);
        if !t.ends_with('(') {
            path.pop();
        }
    }
    // `[ [a], [b] ]` written by the array loop as `[[, a, ], …]`: tidy it.
    out.into_iter()
        .map(|(k, v)| (k, v.replace("[, ", "[").replace(", ]", "]")))
        .collect()
}

/// The unit a key's suffix names (every value carries its unit in its key); vectors ending in
/// `_s`/`_a`/`_i` name a frame, not seconds.
fn unit_of(key: &SchemaKey) -> &'static str {
    let name = key.path.rsplit('.').next().unwrap();
    const UNITS: &[(&str, &str)] = &[
        ("_am2s_per_t", "A·m²·s/T"),
        ("_t_per_am2", "T/(A·m²)"),
        ("_nm_per_radps", "N·m/(rad/s)"),
        ("_nms_per_rad", "N·m·s/rad"),
        ("_nm_per_rad_s", "N·m/(rad·s)"),
        ("_nm_per_rad", "N·m/rad"),
        ("_radps_per_sqrt_s", "rad/s/√s"),
        ("_rad_per_sqrt_s", "rad/√s"),
        ("_per_s2", "1/s²"),
        ("_per_s", "1/s"),
        ("_masyr", "mas/yr"),
        ("_kgm2", "kg·m²"),
        ("_npm2", "N/m²"),
        ("_radps", "rad/s"),
        ("_degps", "deg/s"),
        ("_mps", "m/s"),
        ("_am2", "A·m²"),
        ("_nms", "N·m·s"),
        ("_nm", "N·m"),
        ("_m2", "m²"),
        ("_sfu", "sfu"),
        ("_ppm", "ppm"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_kg", "kg"),
        ("_us", "µs"),
        ("_si", "SI (the device's)"),
        ("_m", "m"),
        ("_t", "T"),
        ("_v", "V"),
        ("_w", "W"),
        ("_s", "s"),
    ];
    let find = |n: &str, bare_s: bool| {
        UNITS
            .iter()
            .filter(|(s, _)| bare_s || *s != "_s")
            .find(|(s, _)| n.ends_with(s))
            .map(|(_, u)| *u)
    };
    let vector = matches!(&key.kind, Kind::Value(t) if t.contains("array"));
    if let Some(u) = find(name, !vector) {
        return u;
    }
    // A vector named for its frame (`axis_s`, `tipoff_axis_a`): the unit precedes the frame.
    let stripped = ["_s", "_a", "_i", "_gcrf"]
        .iter()
        .find_map(|f| name.strip_suffix(f))
        .unwrap_or(name);
    find(stripped, false).unwrap_or("—")
}

fn type_of(key: &SchemaKey) -> String {
    match &key.kind {
        Kind::Table => "table".into(),
        Kind::TableArray => "array of tables".into(),
        Kind::Choice(c) => format!(
            "one of {}",
            c.iter()
                .map(|v| format!("`\"{v}\"`"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        Kind::Value(t) => t
            .trim_start_matches("a ")
            .trim_start_matches("an ")
            .to_string(),
    }
}

/// The description of `key`: the doc comment of the field that holds it, found in the body
/// whose documented fields include all of the key's siblings.
fn describe(key: &SchemaKey, siblings: &[&str], bodies: &[Body]) -> Option<String> {
    let name = key.path.rsplit('.').next().unwrap().trim_end_matches("[]");
    // The body that documents this name and most of its siblings (ties: the smallest).
    bodies
        .iter()
        .filter(|b| b.contains_key(name))
        .map(|b| (siblings.iter().filter(|s| b.contains_key(**s)).count(), b))
        .max_by_key(|(shared, b)| (*shared, usize::MAX - b.len()))
        // a body that shares only this one name with a table of several is another struct's
        .filter(|(shared, _)| *shared >= 2 || siblings.len() <= 2)
        .and_then(|(_, b)| b.get(name).cloned())
        .or_else(|| {
            // an internally tagged enum's tag: the body holding the variants' fields
            (name == "kind").then(|| {
                "The fault's kind (the serde tag); its parameters are the other keys of this table, \
                 each kind taking exactly its own (docs/faults.md)."
                    .into()
            })
        })
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn generate() -> (String, Vec<String>) {
    let keys = schema();
    let bodies = bodies();
    let picsat = documented(include_str!("../hil-config/picsat.toml"));
    let defaults = debug_defaults();
    let mut missing = Vec::new();
    let parent = |p: &str| {
        p.rsplit_once('.')
            .map_or(String::new(), |(a, _)| a.to_string())
    };
    let mut out = String::from(
        "# Configuration reference\n\n\
         Generated by `tests/config_reference.rs` from the schema (every key the config \
         structs accept, asked of the deserialiser), the fields' doc comments, and \
         `hil-config/picsat.toml` (the built-in defaults, and the source of each PicSat value in \
         its comments). Do not edit: `ADCS_HIL_BLESS=1 cargo test --test config_reference` \
         rewrites it, and the test fails when it is stale.\n\n\
         A config file may start from another with `base = \"FILE\"` and set only what differs \
         (`hil-config/oils-udp.toml`); the configs of `hil-config/` are also compiled in as \
         `builtin:NAME` (e.g. `adcs-hil simulate builtin:picsat`). Units are in the key names; a \
         path `a.b[]` is an array of tables (`[[a.b]]`). \"unset\": optional, off unless given.\n",
    );
    // Each table's own keys first, then its sub-tables (the schema lists them as declared).
    let is_table = |k: &SchemaKey| matches!(k.kind, Kind::Table | Kind::TableArray);
    fn order<'a>(t: &str, keys: &'a [SchemaKey], out: &mut Vec<&'a SchemaKey>) {
        let parent = |p: &str| {
            p.rsplit_once('.')
                .map_or(String::new(), |(a, _)| a.to_string())
        };
        let children: Vec<&SchemaKey> = keys.iter().filter(|k| parent(&k.path) == t).collect();
        for k in children
            .iter()
            .filter(|k| !matches!(k.kind, Kind::Table | Kind::TableArray))
        {
            out.push(k);
        }
        for k in children
            .iter()
            .filter(|k| matches!(k.kind, Kind::Table | Kind::TableArray))
        {
            out.push(k);
            order(&k.path, keys, out);
        }
    }
    let mut ordered = Vec::new();
    order("", &keys, &mut ordered);
    assert_eq!(ordered.len(), keys.len(), "every key placed once");
    for key in ordered {
        let siblings: Vec<&str> = keys
            .iter()
            .filter(|k| parent(&k.path) == parent(&key.path))
            .map(|k| k.path.rsplit('.').next().unwrap().trim_end_matches("[]"))
            .collect();
        let desc = describe(key, &siblings, &bodies);
        let doc = picsat.get(&key.path);
        let source = doc.map(|d| d.text.clone()).unwrap_or_default();
        match key.kind {
            Kind::Table | Kind::TableArray => {
                let depth = key.path.matches('.').count();
                let hashes = "#".repeat((depth + 2).min(4));
                out.push_str(&format!("\n{hashes} `[{}]`\n\n", key.path));
                if let Some(d) = &desc {
                    out.push_str(&format!("{d}\n\n"));
                }
                if !source.is_empty() && Some(&source) != desc.as_ref() {
                    out.push_str(&format!("PicSat: {source}\n\n"));
                }
                if keys
                    .iter()
                    .any(|k| parent(&k.path) == key.path && !is_table(k))
                {
                    out.push_str("| key | type | unit | default (PicSat) | description; source of the PicSat value |\n| --- | --- | --- | --- | --- |\n");
                }
            }
            _ => {
                let Some(d) = desc else {
                    missing.push(key.path.clone());
                    continue;
                };
                let plain = key.path.replace("[]", "");
                let default = doc
                    .and_then(|d| d.value.clone())
                    .or_else(|| defaults.get(&plain).cloned())
                    .unwrap_or_else(|| {
                        if key.path.contains("[]") {
                            "—".into()
                        } else {
                            "unset".into()
                        }
                    });
                let mut text = d;
                if !source.is_empty() {
                    text.push_str(&format!(" *PicSat:* {source}"));
                }
                out.push_str(&format!(
                    "| `{}` | {} | {} | `{}` | {} |\n",
                    key.path.rsplit('.').next().unwrap(),
                    cell(&type_of(key)),
                    unit_of(key),
                    cell(&default),
                    cell(&text)
                ));
            }
        }
    }
    (out, missing)
}

#[test]
fn docs_config_md_lists_every_key_of_the_schema_and_is_up_to_date() {
    let (text, missing) = generate();
    assert!(
        missing.is_empty(),
        "keys with no doc comment on their field (document them in the struct): {missing:#?}"
    );
    let path = Path::new(ROOT).join("docs/config.md");
    if std::env::var_os("ADCS_HIL_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &text).unwrap();
    }
    let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        on_disk == text,
        "docs/config.md is stale: ADCS_HIL_BLESS=1 cargo test --test config_reference"
    );
    // Every key of the schema is in it, by its path's last name in its section's table.
    for k in schema() {
        let name = k.path.rsplit('.').next().unwrap();
        let needle = match k.kind {
            Kind::Table | Kind::TableArray => format!("`[{}]`", k.path),
            _ => format!("| `{name}` |"),
        };
        assert!(
            on_disk.contains(&needle),
            "{} is not in docs/config.md",
            k.path
        );
    }
}

#[test]
fn the_schema_walk_finds_nested_tables_arrays_of_tables_and_choices() {
    let keys = schema();
    let get = |p: &str| keys.iter().find(|k| k.path == p).map(|k| k.kind.clone());
    assert_eq!(get("orbit.keplerian"), Some(Kind::Table));
    assert_eq!(get("surfaces.panels[]"), Some(Kind::TableArray));
    assert_eq!(get("scenario.duration_s"), Some(Kind::Value("f64".into())));
    assert!(
        matches!(get("forces.gravity"), Some(Kind::Choice(c)) if c.contains(&"harmonics".to_string()))
    );
    assert!(matches!(get("devices.faults[].fault.kind"), Some(Kind::Choice(c)) if c.len() > 10));
    assert!(keys.len() > 300, "{} keys", keys.len());
    let units: Vec<&str> = [
        "spacecraft.inertia_s_kgm2",
        "payload.boresight_s",
        "scenario.duration_s",
    ]
    .iter()
    .map(|p| unit_of(keys.iter().find(|k| k.path == *p).unwrap()))
    .collect();
    assert_eq!(units, ["kg·m²", "—", "s"]);
    let unit = |p: &str| unit_of(keys.iter().find(|k| k.path == p).unwrap());
    assert_eq!(unit("unit.pointing.ki_nm_per_rad_s"), "N·m/(rad·s)");
    assert_eq!(
        unit("unit.pointing.estimator.gyro_arw_rad_per_sqrt_s"),
        "rad/√s"
    );
    assert_eq!(unit("devices.rw_x.axis_s"), "—");
    assert_eq!(unit("unit.power.rail_voltage_v"), "V");
}

#[test]
fn docs_faults_md_covers_every_config_fault_kind_and_every_wire_fault_kind() {
    let faults = std::fs::read_to_string(Path::new(ROOT).join("docs/faults.md")).unwrap();
    let keys = schema();
    let Some(Kind::Choice(kinds)) = keys
        .iter()
        .find(|k| k.path == "devices.faults[].fault.kind")
        .map(|k| k.kind.clone())
    else {
        panic!("no fault kind in the schema")
    };
    for k in &kinds {
        assert!(
            faults.contains(&format!("| `{k}` |")),
            "docs/faults.md lacks `{k}`"
        );
    }
    // The wire's kinds: SPEC.md's FaultKind table (`| `0x01` | 1 | `StuckOutput` |`).
    let spec = std::fs::read_to_string(Path::new(ROOT).join("protocol/SPEC.md")).unwrap();
    let table = spec
        .split("#### `FaultKind`")
        .nth(1)
        .expect("SPEC.md has the FaultKind table")
        .split("\n#")
        .next()
        .unwrap();
    let wire: Vec<&str> = table
        .lines()
        .filter(|l| l.starts_with("| `0x"))
        .filter_map(|l| l.split('`').nth(3))
        .collect();
    assert!(wire.len() >= 20, "{wire:?}");
    for w in wire {
        assert!(
            faults.contains(&format!("`{w}` (0x")),
            "docs/faults.md lacks wire kind {w}"
        );
    }
}
