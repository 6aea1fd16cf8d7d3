//! A CSV file that holds only whole rows, whatever happens to the process or the disk.
//!
//! Rows are formatted into one buffer and reach the file only as whole rows: the buffer is
//! written with a single `write_all` when it passes [`FLUSH_AT`] bytes or on
//! [`RowFile::flush`], so a process killed between writes leaves whole rows. The header is
//! written when the file is created, so the file always has it. When a write fails (a full
//! disk writes part of the buffer, then fails) the file is truncated back to the rows written
//! before, and every later write returns the same error without touching the file.
//!
//! One case no writer can close: Linux's write(2) to a regular file copies page by page and
//! returns early when a fatal signal is pending (`generic_perform_write`), so a `kill -9`
//! that lands inside a write leaves a prefix of the buffer, and the file may then end in a
//! fragment of a row without its newline. A row is therefore whole exactly when its newline
//! is in the file: [`whole_rows`] splits a file's text into its whole rows and such a torn
//! tail, and every reader of recorded CSV goes through it.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::RecordError;

/// The buffer is written to the file once it holds this many bytes.
pub const FLUSH_AT: usize = 64 * 1024;

/// Whole CSV rows formatted in memory, waiting for one `write_all` (shared by [`RowFile`] and
/// the command-line outputs).
pub struct RowBuffer {
    buf: Vec<u8>,
    /// Data rows accepted (buffered or written).
    rows: u64,
}

impl RowBuffer {
    /// A buffer holding `header` and its newline.
    pub fn with_header(header: &str) -> Self {
        let mut buf = Vec::with_capacity(FLUSH_AT + 4096);
        buf.extend_from_slice(header.as_bytes());
        buf.push(b'\n');
        Self { buf, rows: 0 }
    }

    /// Appends one row: `fields` writes the fields (no newline), the newline is added here; a
    /// formatting error drops the partial row. `Ok(true)`: the buffer holds [`FLUSH_AT`] bytes
    /// or more and should be written out.
    pub fn push(
        &mut self,
        fields: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
    ) -> std::io::Result<bool> {
        let start = self.buf.len();
        if let Err(e) = fields(&mut self.buf) {
            self.buf.truncate(start);
            return Err(e);
        }
        self.buf.push(b'\n');
        self.rows += 1;
        Ok(self.buf.len() >= FLUSH_AT)
    }

    /// The buffered bytes (whole rows only).
    pub fn bytes(&self) -> &[u8] {
        &self.buf
    }

    /// Forgets the buffered bytes (written, or cut off); the row count stays.
    pub fn clear(&mut self) {
        self.buf.clear();
    }

    /// Data rows accepted so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }
}

/// One CSV file of whole rows (see the module docs).
pub struct RowFile {
    path: PathBuf,
    file: File,
    buf: RowBuffer,
    /// Bytes of whole rows (and the header) in the file.
    on_disk: u64,
    /// The error that closed the file to writes (kind and OS code, to repeat it).
    failed: Option<(std::io::ErrorKind, Option<i32>)>,
}

impl RowFile {
    /// Creates (or truncates) `path` and writes `header` and its newline to it at once.
    pub fn create(path: PathBuf, header: &str) -> Result<Self, RecordError> {
        let file = File::create(&path).map_err(|e| RecordError::new(&path, e))?;
        let mut f = Self {
            path,
            file,
            buf: RowBuffer::with_header(header),
            on_disk: 0,
            failed: None,
        };
        f.flush()?;
        Ok(f)
    }

    /// Appends one row: `fields` writes the fields (no newline) into the buffer; the newline
    /// is added here. A formatting error drops the partial row.
    pub fn row(
        &mut self,
        fields: impl FnOnce(&mut Vec<u8>) -> std::io::Result<()>,
    ) -> Result<(), RecordError> {
        self.check()?;
        let full = self
            .buf
            .push(fields)
            .map_err(|e| RecordError::new(&self.path, e))?;
        if full {
            self.flush()?;
        }
        Ok(())
    }

    /// Writes the buffered rows to the file; on failure truncates the file to the rows
    /// written before and closes it to writes.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.check()?;
        if self.buf.bytes().is_empty() {
            return Ok(());
        }
        match self.file.write_all(self.buf.bytes()) {
            Ok(()) => {
                self.on_disk += self.buf.bytes().len() as u64;
                self.buf.clear();
                Ok(())
            }
            Err(e) => {
                // A partial write leaves part of a row: cut it off. (Fails harmlessly on a
                // device such as /dev/full, which keeps nothing.)
                let _ = self.file.set_len(self.on_disk);
                self.buf.clear();
                self.failed = Some((e.kind(), e.raw_os_error()));
                Err(RecordError::new(&self.path, e))
            }
        }
    }

    /// Flushes and syncs the file; returns its path and data-row count.
    pub fn finish(mut self) -> Result<(PathBuf, u64), RecordError> {
        self.flush()?;
        if self.file.metadata().is_ok_and(|m| m.is_file()) {
            self.file
                .sync_all()
                .map_err(|e| RecordError::new(&self.path, e))?;
        }
        Ok((self.path, self.buf.rows()))
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Data rows accepted so far.
    pub fn rows(&self) -> u64 {
        self.buf.rows()
    }

    fn check(&self) -> Result<(), RecordError> {
        match self.failed {
            None => Ok(()),
            Some((kind, code)) => {
                let e = match code {
                    Some(c) => std::io::Error::from_raw_os_error(c),
                    None => std::io::Error::from(kind),
                };
                Err(RecordError::new(&self.path, e))
            }
        }
    }
}

/// Splits the text of a recorded CSV into its whole rows (every line that ends in `\n`,
/// header included) and a torn tail: the fragment of the row a `kill -9` cut (see the module
/// docs), empty for a file its writer closed.
pub fn whole_rows(text: &str) -> (&str, &str) {
    let end = text.rfind('\n').map_or(0, |i| i + 1);
    text.split_at(end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_tail_is_split_off_and_whole_rows_are_kept() {
        assert_eq!(whole_rows("a,b\n1,2\n3,"), ("a,b\n1,2\n", "3,"));
        assert_eq!(whole_rows("a,b\n1,2\n"), ("a,b\n1,2\n", ""));
        assert_eq!(whole_rows("a,"), ("", "a,"));
        assert_eq!(whole_rows(""), ("", ""));
    }

    #[test]
    fn a_full_device_is_an_error_naming_the_file_and_the_cause_once() {
        let e = RowFile::create(PathBuf::from("/dev/full"), "a,b")
            .err()
            .expect("the header cannot be written to /dev/full");
        assert_eq!(e.error.raw_os_error(), Some(28));
        let msg = e.to_string();
        assert!(msg.starts_with("writing /dev/full: "), "{msg}");
        assert_eq!(msg.matches("No space left on device").count(), 1, "{msg}");
        assert!(
            std::error::Error::source(&e).is_none(),
            "the cause is in the message only"
        );
    }

    #[test]
    fn rows_are_whole_and_counted() {
        let p = std::env::temp_dir().join(format!("row-file-{}.csv", std::process::id()));
        let mut f = RowFile::create(p.clone(), "a,b").unwrap();
        for i in 0..20_000 {
            f.row(|w| write!(w, "{i},{}", i * 2)).unwrap();
        }
        let (_, rows) = f.finish().unwrap();
        assert_eq!(rows, 20_000);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.ends_with('\n'));
        assert_eq!(text.lines().count(), 20_001);
        assert!(text.lines().all(|l| l.split(',').count() == 2));
        let _ = std::fs::remove_file(p);
    }
}
