//! One reader for the CSV tables of the tests (the references in `tests/data/` and the files the
//! binary writes): one header row, comma-separated cells, no quoting. The row count is checked
//! against the count the test expects, so a truncated reference (or output) fails instead of
//! comparing fewer rows; a short or long row and a cell that is not a number are errors naming
//! the file, the line and the column.

use super::data;

/// A parsed table: the header and the rows as text cells.
#[derive(Debug, Clone)]
pub struct Table {
    name: String,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    lines: Vec<usize>,
}

impl Table {
    /// Reads `tests/data/<rel>`; panics unless it has exactly `expected_rows` data rows.
    pub fn read(rel: &str, expected_rows: usize) -> Table {
        Table::parse(rel, &data::read(rel), expected_rows)
    }

    /// Reads a file anywhere (an output of the binary); the same checks as [`Table::read`].
    pub fn read_path(path: &std::path::Path, expected_rows: usize) -> Table {
        let t = Table::read_path_unchecked(path);
        t.assert_rows(expected_rows);
        t
    }

    /// As [`Table::read_path`] without the row-count check (see [`Table::parse_unchecked`]).
    pub fn read_path_unchecked(path: &std::path::Path) -> Table {
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        Table::parse_unchecked(&path.display().to_string(), &text)
    }

    /// Parses `text` (named `name` in the messages); panics unless it has exactly
    /// `expected_rows` data rows, each with as many cells as the header. Blank lines are skipped.
    pub fn parse(name: &str, text: &str, expected_rows: usize) -> Table {
        let t = Table::parse_unchecked(name, text);
        t.assert_rows(expected_rows);
        t
    }

    /// Panics unless the table has exactly `expected_rows` data rows.
    pub fn assert_rows(&self, expected_rows: usize) {
        assert_eq!(
            self.rows.len(),
            expected_rows,
            "{}: {} data rows, expected {expected_rows}",
            self.name,
            self.rows.len()
        );
    }

    /// As [`Table::parse`] without the row-count check, for a table whose count the test
    /// derives from its content; check [`Table::len`] then.
    pub fn parse_unchecked(name: &str, text: &str) -> Table {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let header: Vec<String> = lines
            .next()
            .unwrap_or_else(|| panic!("{name}: no header line"))
            .1
            .split(',')
            .map(|c| c.trim().to_string())
            .collect();
        let (mut rows, mut numbers) = (Vec::new(), Vec::new());
        for (i, l) in lines {
            let cells: Vec<String> = l.split(',').map(|c| c.trim().to_string()).collect();
            assert_eq!(
                cells.len(),
                header.len(),
                "{name}:{}: {} cells, the header has {}",
                i + 1,
                cells.len(),
                header.len()
            );
            rows.push(cells);
            numbers.push(i + 1);
        }
        Table {
            name: name.to_string(),
            header,
            rows,
            lines: numbers,
        }
    }

    /// Index of the column `name`; panics naming the table if there is none.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("{}: no column {name}", self.name))
    }

    /// The header cells.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// Data row `i` (0-based).
    pub fn row(&self, i: usize) -> Row<'_> {
        assert!(i < self.rows.len(), "{}: no data row {i}", self.name);
        Row { table: self, i }
    }

    /// The data rows in file order.
    pub fn rows(&self) -> impl ExactSizeIterator<Item = Row<'_>> + '_ {
        (0..self.rows.len()).map(move |i| Row { table: self, i })
    }

    /// The column `name` as numbers (each cell checked as by [`Row::f`]).
    pub fn column(&self, name: &str) -> Vec<f64> {
        let c = self.col(name);
        self.rows().map(|r| r.f(c)).collect()
    }
}

/// One data row of a [`Table`].
#[derive(Debug, Clone, Copy)]
pub struct Row<'a> {
    table: &'a Table,
    i: usize,
}

impl<'a> Row<'a> {
    /// 0-based index among the data rows.
    pub fn index(&self) -> usize {
        self.i
    }

    /// Line number in the file (1-based, the header is line 1).
    pub fn line(&self) -> usize {
        self.table.lines[self.i]
    }

    /// The text of column index `c`.
    pub fn cell(&self, c: usize) -> &'a str {
        &self.table.rows[self.i][c]
    }

    /// The text of the column `name`.
    pub fn s(&self, name: &str) -> &'a str {
        self.cell(self.table.col(name))
    }

    /// Column index `c` as a finite number; panics naming the table, line and column if the
    /// cell is not one (an empty or `nan` cell would otherwise reach a check as NaN).
    pub fn f(&self, c: usize) -> f64 {
        let text = self.cell(c);
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => x,
            _ => panic!(
                "{}:{}: column {} is {text:?}, not a finite number",
                self.table.name,
                self.line(),
                self.table.header[c]
            ),
        }
    }

    /// The column `name` as a finite number (see [`Row::f`]).
    pub fn get(&self, name: &str) -> f64 {
        self.f(self.table.col(name))
    }
}
