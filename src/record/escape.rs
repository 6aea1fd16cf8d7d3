//! User strings (scenario names, paths, CSV cells) in messages, with their control characters
//! escaped: a name holding a newline or an ANSI escape must not print a fake line or recolour
//! the terminal.

use std::fmt;
use std::path::Path;

/// Displays a string with control and bidirectional-override characters escaped (`\n`, `\t`,
/// `\r`, others as `\u{…}`); everything else, non-ASCII text included, as is.
pub struct Escaped<'a>(pub &'a str);

/// Whether `c` must not reach a terminal raw: C0/C1 controls and the bidirectional
/// embedding, override and isolate characters (U+202A–U+202E, U+2066–U+2069).
fn hidden(c: char) -> bool {
    c.is_control()
        || ('\u{202a}'..='\u{202e}').contains(&c)
        || ('\u{2066}'..='\u{2069}').contains(&c)
}

impl fmt::Display for Escaped<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut rest = self.0;
        while let Some(i) = rest.find(hidden) {
            f.write_str(&rest[..i])?;
            let c = rest[i..].chars().next().unwrap_or_default();
            match c {
                '\n' => f.write_str("\\n")?,
                '\t' => f.write_str("\\t")?,
                '\r' => f.write_str("\\r")?,
                c => write!(f, "\\u{{{:x}}}", c as u32)?,
            }
            rest = &rest[i + c.len_utf8()..];
        }
        f.write_str(rest)
    }
}

/// `s` with its control characters escaped.
pub fn escaped(s: &str) -> String {
    Escaped(s).to_string()
}

/// A path for a message: lossy UTF-8, control characters escaped.
pub fn shown(p: &Path) -> String {
    escaped(&p.to_string_lossy())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controls_are_escaped_text_is_kept() {
        assert_eq!(escaped("PicSat 3U – é"), "PicSat 3U – é");
        assert_eq!(escaped("a\nok\x1b[32m\t\r"), "a\\nok\\u{1b}[32m\\t\\r");
        assert_eq!(escaped("x\u{202e}y\u{85}"), "x\\u{202e}y\\u{85}");
    }
}
