//! Single-file CSV outputs (`env --out`, `propagate --out`, or standard output).
//!
//! A file output is written to a temporary file beside it and renamed over it only when the
//! run succeeds ([`CsvOut::commit`]): a failed or interrupted run leaves an existing file as
//! it was (and no temporary behind). An output that is one of the run's inputs (the same
//! file, by device and inode, so also through a symlink or another path) is refused before
//! anything is written. Rows are formatted into one buffer and written whole.

use adcs_hil::record::{shown, RowBuffer};
use anyhow::{bail, Context, Result};
use std::fs::File;
use std::io::Write;
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

enum Dest {
    Stdout,
    File {
        file: File,
        tmp: PathBuf,
        path: PathBuf,
    },
}

/// A CSV output (see the module docs).
pub struct CsvOut {
    dest: Dest,
    buf: RowBuffer,
    committed: bool,
}

/// Refuses `out` when it is one of `inputs` (same device and inode) or a folder.
fn check_out(out: &Path, inputs: &[&Path]) -> Result<()> {
    let Ok(m) = std::fs::metadata(out) else {
        return Ok(()); // does not exist (yet): cannot be an input
    };
    if m.is_dir() {
        bail!("--out {}: it is a folder, not a file", shown(out));
    }
    for input in inputs {
        if let Ok(i) = std::fs::metadata(input) {
            if (i.dev(), i.ino()) == (m.dev(), m.ino()) {
                bail!(
                    "--out {} is the input {} (the same file): writing it would destroy the input; choose another --out",
                    shown(out),
                    shown(input)
                );
            }
        }
    }
    Ok(())
}

impl CsvOut {
    /// Opens the output (`None`: standard output) and buffers `header`.
    pub fn create(out: Option<&Path>, inputs: &[&Path], header: &str) -> Result<Self> {
        let dest = match out {
            None => Dest::Stdout,
            Some(out) => {
                check_out(out, inputs)?;
                // Through a symlink, replace the file it points to, not the link.
                let path = std::fs::canonicalize(out).unwrap_or_else(|_| out.to_path_buf());
                let dir = match path.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let name = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .open(&tmp)
                    .with_context(|| {
                        format!(
                            "cannot create {} (written as {})",
                            shown(&path),
                            shown(&tmp)
                        )
                    })?;
                Dest::File { file, tmp, path }
            }
        };
        Ok(Self {
            dest,
            buf: RowBuffer::with_header(header),
            committed: false,
        })
    }

    /// Appends one row: `fields` writes the fields (no newline).
    pub fn row(&mut self, fields: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>) -> Result<()> {
        if self.buf.push(fields)? {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<()> {
        let r = match &mut self.dest {
            Dest::Stdout => {
                let mut s = std::io::stdout().lock();
                s.write_all(self.buf.bytes()).and_then(|()| s.flush())
            }
            Dest::File { file, .. } => file.write_all(self.buf.bytes()),
        };
        self.buf.clear();
        r.with_context(|| format!("writing {}", self.shown()))
    }

    /// Where the rows go, for messages.
    pub fn shown(&self) -> String {
        match &self.dest {
            Dest::Stdout => "standard output".into(),
            Dest::File { path, .. } => shown(path),
        }
    }

    /// What a failed run leaves: for a file, that it is unchanged.
    pub fn left(&self) -> String {
        match &self.dest {
            Dest::Stdout => "the rows so far are on standard output".into(),
            Dest::File { path, .. } => format!("{} is unchanged", shown(path)),
        }
    }

    /// Writes the last rows and, for a file, syncs it and renames it into place; returns the
    /// number of data rows.
    pub fn commit(mut self) -> Result<u64> {
        self.flush()?;
        if let Dest::File { file, tmp, path } = &self.dest {
            file.sync_all()
                .with_context(|| format!("writing {}", shown(path)))?;
            std::fs::rename(tmp, path)
                .with_context(|| format!("cannot rename {} to {}", shown(tmp), shown(path)))?;
        }
        self.committed = true;
        Ok(self.buf.rows())
    }
}

impl Drop for CsvOut {
    /// A run that failed: a file output's temporary goes; standard output gets the rows so far
    /// (whole rows; an error writing them has nowhere to go but this).
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        match &self.dest {
            Dest::File { tmp, .. } => {
                let _ = std::fs::remove_file(tmp);
            }
            Dest::Stdout => {
                let _ = self.flush();
            }
        }
    }
}
