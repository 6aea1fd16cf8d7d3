//! A recorded CSV read back: its header and whole rows ([`super::whole_rows`]: a torn last row
//! is dropped), columns fetched by name. Every problem names the file and the line: a missing
//! column, a row with the wrong number of fields, a cell that is not a number.

use std::path::{Path, PathBuf};

use super::shown;

/// Why a recorded CSV could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("reading {path}: {error}")]
    Io { path: String, error: std::io::Error },
    #[error("{path}: empty (no header line)")]
    Empty { path: String },
    #[error("{path}: no column {column:?} (the header has {header})")]
    NoColumn {
        path: String,
        column: String,
        header: String,
    },
    #[error("{path}:{line}: {got} fields, the header has {want}")]
    Width {
        path: String,
        line: usize,
        got: usize,
        want: usize,
    },
    #[error("{path}:{line}: column {column}: {cell:?} is not a number")]
    NotNumber {
        path: String,
        line: usize,
        column: String,
        cell: String,
    },
}

/// One recorded CSV: a header and rows of cells (the recorder never quotes: a cell holds no
/// comma).
#[derive(Debug, Clone)]
pub struct Table {
    path: PathBuf,
    header: Vec<String>,
    /// Cells of each data row, with the row's 1-based line number in the file.
    rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    /// Reads `path`; `Ok(None)` when it does not exist.
    pub fn read_if_present(path: &Path) -> Result<Option<Table>, TableError> {
        match std::fs::read_to_string(path) {
            Ok(text) => Table::parse(path, &text).map(Some),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(error) => Err(TableError::Io {
                path: shown(path),
                error,
            }),
        }
    }

    /// Parses `text` (the content of `path`): whole rows only, each as wide as the header.
    pub fn parse(path: &Path, text: &str) -> Result<Table, TableError> {
        let (whole, _torn) = super::whole_rows(text);
        let mut lines = whole.lines();
        let header: Vec<String> = match lines.next() {
            Some(h) if !h.is_empty() => h.split(',').map(str::to_string).collect(),
            _ => return Err(TableError::Empty { path: shown(path) }),
        };
        let mut rows = Vec::new();
        for (i, line) in lines.enumerate() {
            let cells: Vec<String> = line.split(',').map(str::to_string).collect();
            if cells.len() != header.len() {
                return Err(TableError::Width {
                    path: shown(path),
                    line: i + 2,
                    got: cells.len(),
                    want: header.len(),
                });
            }
            rows.push((i + 2, cells));
        }
        Ok(Table {
            path: path.to_path_buf(),
            header,
            rows,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    pub fn has(&self, column: &str) -> bool {
        self.header.iter().any(|h| h == column)
    }

    fn index(&self, column: &str) -> Result<usize, TableError> {
        self.header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| TableError::NoColumn {
                path: shown(&self.path),
                column: column.to_string(),
                header: format!("{} columns", self.header.len()),
            })
    }

    /// The cells of `column`, as text.
    pub fn text(&self, column: &str) -> Result<Vec<&str>, TableError> {
        let k = self.index(column)?;
        Ok(self.rows.iter().map(|(_, c)| c[k].as_str()).collect())
    }

    /// The cells of `column` as numbers; a cell that does not parse (an empty one included)
    /// is an error naming its line. `NaN` and `inf` parse (a recorded diverged run is data).
    pub fn numbers(&self, column: &str) -> Result<Vec<f64>, TableError> {
        let k = self.index(column)?;
        self.rows
            .iter()
            .map(|(line, c)| {
                c[k].parse::<f64>().map_err(|_| TableError::NotNumber {
                    path: shown(&self.path),
                    line: *line,
                    column: column.to_string(),
                    cell: super::escaped(&c[k]),
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torn_row_is_dropped_and_bad_rows_name_their_line() {
        let p = Path::new("run/x.csv");
        let t = Table::parse(p, "t_s,a\n0,1\n1,2\n2,").unwrap();
        assert_eq!(t.numbers("a").unwrap(), [1.0, 2.0]);
        let e = Table::parse(p, "t_s,a\n0,1\n1\n").unwrap_err().to_string();
        assert_eq!(e, "run/x.csv:3: 1 fields, the header has 2");
        let t = Table::parse(p, "t_s,a\n0,1\n1,x\n").unwrap();
        let e = t.numbers("a").unwrap_err().to_string();
        assert_eq!(e, "run/x.csv:3: column a: \"x\" is not a number");
        let e = t.numbers("b").unwrap_err().to_string();
        assert!(e.starts_with("run/x.csv: no column \"b\""), "{e}");
        assert!(Table::parse(p, "").is_err());
    }
}
