//! The configs of `hil-config/`, compiled into the binary: `builtin:picsat` (or
//! `builtin:picsat.toml`) names one wherever the binary runs, so an installed `adcs-hil` needs
//! no file from the repository. A `base` inside a builtin names another builtin.

use std::path::{Path, PathBuf};

/// The prefix of a config path that names a builtin.
pub const PREFIX: &str = "builtin:";

/// Every file of `hil-config/`, by file name.
pub const BUILTINS: &[(&str, &str)] = &[
    ("picsat.toml", include_str!("../../hil-config/picsat.toml")),
    (
        "oils-udp.toml",
        include_str!("../../hil-config/oils-udp.toml"),
    ),
    (
        "bench-uart.toml",
        include_str!("../../hil-config/bench-uart.toml"),
    ),
    (
        "bench-can.toml",
        include_str!("../../hil-config/bench-can.toml"),
    ),
    (
        "ci-vcan.toml",
        include_str!("../../hil-config/ci-vcan.toml"),
    ),
];

/// The builtin name of `path` (`builtin:picsat` → `picsat.toml`), if it is one.
pub fn name(path: &Path) -> Option<String> {
    let rest = path.to_str()?.strip_prefix(PREFIX)?;
    Some(if rest.ends_with(".toml") {
        rest.to_string()
    } else {
        format!("{rest}.toml")
    })
}

/// The text of the config at `path`: a builtin's, or the file's.
pub fn read(path: &Path) -> Result<String, String> {
    let Some(name) = name(path) else {
        return std::fs::read_to_string(path).map_err(|e| e.to_string());
    };
    BUILTINS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| text.to_string())
        .ok_or_else(|| {
            let known: Vec<String> = BUILTINS
                .iter()
                .map(|(n, _)| format!("{PREFIX}{}", n.trim_end_matches(".toml")))
                .collect();
            format!("no builtin config `{name}`; there are {}", known.join(", "))
        })
}

/// The path of the base `written` in the file at `path`: next to it, or for a builtin, the
/// builtin of that name.
pub fn base_of(path: &Path, written: &str) -> PathBuf {
    if name(path).is_some() {
        PathBuf::from(format!("{PREFIX}{written}"))
    } else {
        path.parent().unwrap_or(Path::new("")).join(written)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_file_of_hil_config_is_a_builtin_with_the_same_text() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("hil-config");
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            // scenario configs only: a campaign's dispersions file is not one
            .filter(|n| n.ends_with(".toml") && !n.ends_with("-dispersions.toml"))
            .collect();
        files.sort();
        let mut names: Vec<String> = BUILTINS.iter().map(|(n, _)| n.to_string()).collect();
        names.sort();
        assert_eq!(files, names, "add the new hil-config file to BUILTINS");
        for (n, text) in BUILTINS {
            assert_eq!(std::fs::read_to_string(dir.join(n)).unwrap(), *text, "{n}");
        }
    }

    #[test]
    fn names_with_and_without_the_extension_and_unknown_ones() {
        assert_eq!(
            name(Path::new("builtin:picsat")).as_deref(),
            Some("picsat.toml")
        );
        assert_eq!(
            name(Path::new("builtin:picsat.toml")).as_deref(),
            Some("picsat.toml")
        );
        assert_eq!(name(Path::new("hil-config/picsat.toml")), None);
        let e = read(Path::new("builtin:nope")).unwrap_err();
        assert!(
            e.contains("no builtin config `nope.toml`") && e.contains("builtin:picsat"),
            "{e}"
        );
        assert_eq!(
            base_of(Path::new("builtin:oils-udp"), "picsat.toml"),
            PathBuf::from("builtin:picsat.toml")
        );
    }
}
