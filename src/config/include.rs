//! `base = "FILE"`: a config file that starts from another one and writes only what differs.
//!
//! ```toml
//! base = "picsat.toml"          # relative to this file's directory
//! [integration]
//! attitude_step_s = 0.01        # overrides one key; the rest of [integration] is picsat's
//! ```
//!
//! * The base is read first (it may have a base itself, up to [`MAX_BASE_DEPTH`] deep; a cycle is
//!   an error naming the files), then the including file is merged over it key by key: tables
//!   merge recursively, everything else (scalars, arrays, arrays of tables) replaces. A key can
//!   be overridden but not removed (e.g. a base's `[orbit.keplerian]` stays; a daughter that
//!   adds `[orbit.state]` has two orbits, which validation refuses).
//! * Only the merged document is deserialised and validated, so `deny_unknown_fields` and every
//!   check apply to it as to a single file.
//! * Every file gets its own range of byte offsets (its spans are shifted by the length of the
//!   files before it), so a span of the merged document names the file that set that key: an
//!   error is reported at that file's line and column.
//! * Files named inside a base ([`FILE_KEYS`]) are relative to the base's directory; they are
//!   rewritten relative to the including file's directory (the `base_dir` the scenario build
//!   resolves against), so a base in another directory keeps working.

use super::{deser_issue, line_col, ConfigError, ConfigIssue};
use std::borrow::Cow;
use std::ops::Range;
use std::path::{Path, PathBuf};
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// The most bases one file may stack (a → b → … → the 8th base).
pub const MAX_BASE_DEPTH: usize = 8;

/// The keys whose value names a file relative to the config's directory (a new such key must be
/// added here, or a base in another directory would resolve it against the wrong directory).
pub const FILE_KEYS: &[&str] = &[
    "forces.gravity_file",
    "atmosphere.space_weather.file",
    "environment.magnetic.coefficients_file",
];

/// One file of the chain.
#[derive(Clone)]
struct Source {
    /// As shown in messages (the path it was read from).
    file: String,
    text: String,
    /// Start of this file's offsets in the merged document.
    offset: usize,
    /// Its directory relative to the root file's directory.
    rel_dir: PathBuf,
}

/// A config file and the bases it stands on, the file itself first.
#[derive(Clone)]
pub struct Sources(Vec<Source>);

impl std::fmt::Debug for Sources {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list()
            .entries(self.0.iter().map(|s| &s.file))
            .finish()
    }
}

/// The `base` key of a parsed file: its key span and value (`Err` if not a string).
fn base_key<'a>(doc: &'a DeTable<'_>) -> Option<(Range<usize>, Result<&'a str, ()>)> {
    let (k, v) = doc.get_key_value("base")?;
    Some((k.span(), v.get_ref().as_str().ok_or(())))
}

impl Sources {
    /// Reads the chain of bases under the file at `path` (whose text is `text`).
    pub fn read(path: &Path, text: String) -> Result<Sources, ConfigError> {
        let canonical = |p: &Path| std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf());
        let mut chain = vec![canonical(path)];
        let mut sources = vec![Source {
            file: path.display().to_string(),
            text,
            offset: 0,
            rel_dir: PathBuf::new(),
        }];
        let mut path = path.to_path_buf();
        loop {
            let src = sources.last().expect("the root is pushed first");
            let doc = DeTable::parse(&src.text).map_err(|e| {
                let (at, key, message) = deser_issue(None, &e);
                invalid(src, at, key, message)
            })?;
            let Some((span, value)) = base_key(doc.get_ref()) else {
                break;
            };
            let fail = |m: String| invalid(src, span.start, "base".into(), m);
            let written = value.map_err(|()| {
                fail("must be a string: the path of the base file, relative to this file".into())
            })?;
            let next = super::builtin::base_of(&path, written);
            let names = |extra: &Path| {
                sources
                    .iter()
                    .map(|s| s.file.clone())
                    .chain([extra.display().to_string()])
                    .collect::<Vec<_>>()
                    .join(" → ")
            };
            if chain.contains(&canonical(&next)) {
                return Err(fail(format!("bases form a cycle: {}", names(&next))));
            }
            if sources.len() > MAX_BASE_DEPTH {
                return Err(fail(format!(
                    "bases nest deeper than {MAX_BASE_DEPTH}: {}",
                    names(&next)
                )));
            }
            let text = super::builtin::read(&next)
                .map_err(|e| fail(format!("cannot read {}: {e}", next.display())))?;
            let rel_dir = src
                .rel_dir
                .join(Path::new(written).parent().unwrap_or(Path::new("")));
            let offset = src.offset + src.text.len() + 1;
            chain.push(canonical(&next));
            sources.push(Source {
                file: next.display().to_string(),
                text,
                offset,
                rel_dir,
            });
            path = next;
        }
        Ok(Sources(sources))
    }

    /// The merged document: the deepest base first, each file over it; spans are offsets into
    /// the files' ranges ([`Sources::issue`] turns one into a file, line and column).
    pub fn merged(&self) -> Result<Spanned<DeTable<'_>>, ConfigError> {
        let mut doc = DeTable::new();
        for src in self.0.iter().rev() {
            let parsed = DeTable::parse(&src.text).map_err(|e| {
                let (at, key, message) = deser_issue(None, &e);
                invalid(src, at, key, message)
            })?;
            let mut table = shift_table(parsed.into_inner(), src.offset);
            table.remove("base");
            if !src.rel_dir.as_os_str().is_empty() {
                for key in FILE_KEYS {
                    rebase_path(&mut table, key, &src.rel_dir);
                }
            }
            merge(&mut doc, table);
        }
        let end = self.0.last().map_or(0, |s| s.offset + s.text.len());
        Ok(Spanned::new(0..end, doc))
    }

    /// An issue at offset `at` of the merged document (in the file whose range holds it).
    pub fn issue(&self, at: usize, key: String, message: String) -> ConfigIssue {
        let src = self
            .0
            .iter()
            .rev()
            .find(|s| s.offset <= at)
            .unwrap_or(&self.0[0]);
        invalid_issue(src, at, key, message)
    }

    /// The files, the including one first.
    pub fn files(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|s| s.file.as_str())
    }
}

fn invalid_issue(src: &Source, at: usize, key: String, message: String) -> ConfigIssue {
    let (line, column) = line_col(&src.text, at.saturating_sub(src.offset));
    ConfigIssue {
        file: src.file.clone(),
        line,
        column,
        key,
        message,
    }
}

fn invalid(src: &Source, at: usize, key: String, message: String) -> ConfigError {
    ConfigError::Invalid {
        issues: vec![invalid_issue(src, at, key, message)],
    }
}

fn shift(r: Range<usize>, by: usize) -> Range<usize> {
    r.start + by..r.end + by
}

fn shift_value(v: Spanned<DeValue<'_>>, by: usize) -> Spanned<DeValue<'_>> {
    let span = shift(v.span(), by);
    let value = match v.into_inner() {
        DeValue::Table(t) => DeValue::Table(shift_table(t, by)),
        DeValue::Array(mut a) => {
            for el in a.iter_mut() {
                let old = std::mem::replace(el, Spanned::new(0..0, DeValue::Boolean(false)));
                *el = shift_value(old, by);
            }
            DeValue::Array(a)
        }
        other => other,
    };
    Spanned::new(span, value)
}

fn shift_table(t: DeTable<'_>, by: usize) -> DeTable<'_> {
    let mut out = DeTable::new();
    for (k, v) in t {
        out.insert(
            Spanned::new(shift(k.span(), by), k.into_inner()),
            shift_value(v, by),
        );
    }
    out
}

/// `over` into `base`: tables merge, anything else replaces. A key keeps the span of the file
/// that wrote it last (for a table: the including file's header).
fn merge<'a>(base: &mut DeTable<'a>, over: DeTable<'a>) {
    for (k, v) in over {
        let name: &str = k.get_ref();
        let old = base.remove(name).map(Spanned::into_inner);
        let v = match (old, v.span(), v.into_inner()) {
            (Some(DeValue::Table(mut b)), span, DeValue::Table(o)) => {
                merge(&mut b, o);
                Spanned::new(span, DeValue::Table(b))
            }
            (_, span, other) => Spanned::new(span, other),
        };
        base.insert(k, v);
    }
}

/// Rewrites the relative path at dotted `key` (if a non-empty string) to be under `dir`.
fn rebase_path(table: &mut DeTable<'_>, key: &str, dir: &Path) {
    let mut t = table;
    let mut parts = key.split('.').peekable();
    while let Some(name) = parts.next() {
        let Some(v) = t.get_mut(name) else { return };
        if parts.peek().is_none() {
            if let DeValue::String(s) = v.get_mut() {
                if !s.is_empty() && Path::new(s.as_ref()).is_relative() {
                    *s = Cow::Owned(dir.join(s.as_ref()).to_string_lossy().into_owned());
                }
            }
            return;
        }
        let DeValue::Table(sub) = v.get_mut() else {
            return;
        };
        t = sub;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every [`FILE_KEYS`] entry is a key of the schema (a renamed key would stop being
    /// rebased silently).
    #[test]
    fn file_keys_are_schema_keys() {
        for key in FILE_KEYS {
            let (table, leaf) = key.rsplit_once('.').unwrap();
            let text = format!("[{table}]\n{leaf} = \"x\"\n");
            let r: Result<super::super::Config, _> = toml::from_str(&text);
            if let Err(e) = r {
                assert!(!e.message().contains("unknown field"), "{key}: {e}");
            }
        }
    }

    #[test]
    fn merge_overrides_keys_and_keeps_the_rest() {
        let a = DeTable::parse("x = 1\n[t]\na = 1\nb = [1, 2]\n[t.u]\nc = 1\n").unwrap();
        let b = DeTable::parse("[t]\nb = [3]\n[t.u]\nd = 2\n").unwrap();
        let mut doc = a.into_inner();
        merge(&mut doc, b.into_inner());
        let t = doc.get("t").unwrap().get_ref().as_table().unwrap();
        assert!(doc.contains_key("x"));
        assert_eq!(
            t.get("a").unwrap().get_ref().as_integer().unwrap().as_str(),
            "1"
        );
        assert_eq!(t.get("b").unwrap().get_ref().as_array().unwrap().len(), 1);
        let u = t.get("u").unwrap().get_ref().as_table().unwrap();
        assert!(u.contains_key("c") && u.contains_key("d"));
    }

    #[test]
    fn file_keys_move_under_the_base_directory() {
        let p = DeTable::parse("[environment.magnetic]\ncoefficients_file = \"m.shc\"\n").unwrap();
        let mut t = p.into_inner();
        rebase_path(
            &mut t,
            "environment.magnetic.coefficients_file",
            Path::new("sub"),
        );
        let m = t.get("environment").unwrap().get_ref().as_table().unwrap();
        let m = m.get("magnetic").unwrap().get_ref().as_table().unwrap();
        assert_eq!(
            m.get("coefficients_file").unwrap().get_ref().as_str(),
            Some(Path::new("sub").join("m.shc").to_str().unwrap())
        );
    }
}
