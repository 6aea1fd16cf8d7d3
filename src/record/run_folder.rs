//! The folder of one run: it holds that run's files and nothing else.
//!
//! A run writes [`MARKER`] (the list of its files) first, then its files. A folder may take a
//! run when it does not exist (it is created), is empty, or, with `force`, holds only a
//! previous run's files (the marker's list and the recorder's file names); the previous
//! run's files that the new run does not write are then removed, the others are rewritten. A
//! folder holding anything else is refused, `force` or not: nothing that is not ours is
//! overwritten or left beside the run's files.

use std::path::{Path, PathBuf};

/// The marker file of a run folder: a comment line, then one file name a line.
pub const MARKER: &str = ".adcs-hil-run";

/// Why a folder cannot take a run.
#[derive(Debug, thiserror::Error)]
pub enum FolderError {
    #[error("--out {path}: it is a file, not a folder")]
    NotAFolder { path: String },
    #[error("--out {path}: holds a previous run ({names}); pass --force to replace it, or choose another folder")]
    PreviousRun { path: String, names: String },
    #[error(
        "--out {path}: holds files that are not a run's ({names}); choose an empty or new folder"
    )]
    Foreign { path: String, names: String },
    #[error("preparing {path}: {error}")]
    Io { path: String, error: std::io::Error },
}

fn io(path: &Path, error: std::io::Error) -> FolderError {
    FolderError::Io {
        path: super::shown(path),
        error,
    }
}

/// Names listed by the marker in `dir` (empty when there is none).
fn listed(dir: &Path) -> Vec<String> {
    std::fs::read_to_string(dir.join(MARKER))
        .map(|t| {
            t.lines()
                .filter(|l| !l.starts_with('#') && !l.is_empty())
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}

fn joined(names: &[String]) -> String {
    let mut s: Vec<String> = names.iter().take(5).map(|n| super::escaped(n)).collect();
    if names.len() > 5 {
        s.push(format!("and {} more", names.len() - 5));
    }
    s.join(", ")
}

/// Makes `dir` ready for a run writing `files` (see the module docs) and writes its marker.
pub fn prepare(dir: &Path, files: &[&str], force: bool) -> Result<PathBuf, FolderError> {
    let shown = super::shown(dir);
    match std::fs::metadata(dir) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        }
        Err(e) => return Err(io(dir, e)),
        Ok(m) if !m.is_dir() => return Err(FolderError::NotAFolder { path: shown }),
        Ok(_) => {
            let listed = listed(dir);
            let ours = |name: &str| {
                name == MARKER || files.contains(&name) || listed.iter().any(|l| l == name)
            };
            let (mut previous, mut foreign) = (Vec::new(), Vec::new());
            for entry in std::fs::read_dir(dir).map_err(|e| io(dir, e))? {
                let entry = entry.map_err(|e| io(dir, e))?;
                let name = entry.file_name().to_string_lossy().into_owned();
                // A sub-folder is never ours; a symlink named as ours is (the run writes
                // through it, as it always did).
                let is_dir = entry.file_type().is_ok_and(|t| t.is_dir());
                if ours(&name) && !is_dir {
                    previous.push(name);
                } else {
                    foreign.push(name);
                }
            }
            previous.sort();
            foreign.sort();
            if !foreign.is_empty() {
                return Err(FolderError::Foreign {
                    path: shown,
                    names: joined(&foreign),
                });
            }
            if !previous.is_empty() && !force {
                return Err(FolderError::PreviousRun {
                    path: shown,
                    names: joined(&previous),
                });
            }
            for name in previous.iter().filter(|n| !files.contains(&n.as_str())) {
                let p = dir.join(name);
                std::fs::remove_file(&p).map_err(|e| io(&p, e))?;
            }
        }
    }
    let marker = dir.join(MARKER);
    let mut text =
        String::from("# adcs-hil run folder: this run's files (`--force` replaces them)\n");
    for f in files {
        text.push_str(f);
        text.push('\n');
    }
    std::fs::write(&marker, text).map_err(|e| io(&marker, e))?;
    Ok(marker)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("run-folder-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn rules() {
        let files = ["a.csv", "b.csv"];
        let d = tmp("rules");
        prepare(&d, &files, false).unwrap(); // created
        std::fs::write(d.join("a.csv"), "x").unwrap();
        let e = prepare(&d, &files, false).unwrap_err();
        assert!(matches!(e, FolderError::PreviousRun { .. }), "{e}");
        // a previous run listing a file this run does not write: removed with --force
        std::fs::write(d.join(MARKER), "# x\na.csv\nold.csv\n").unwrap();
        std::fs::write(d.join("old.csv"), "x").unwrap();
        prepare(&d, &files, true).unwrap();
        assert!(!d.join("old.csv").exists() && d.join("a.csv").exists());
        // something else: refused even with --force, and kept
        std::fs::write(d.join("notes.txt"), "mine").unwrap();
        for force in [false, true] {
            let e = prepare(&d, &files, force).unwrap_err();
            assert!(
                matches!(e, FolderError::Foreign { .. }) && e.to_string().contains("notes.txt"),
                "{e}"
            );
        }
        assert_eq!(
            std::fs::read_to_string(d.join("notes.txt")).unwrap(),
            "mine"
        );
        // a file is not a folder
        let f = d.join("notes.txt");
        let e = prepare(&f, &files, true).unwrap_err();
        assert!(matches!(e, FolderError::NotAFolder { .. }), "{e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
