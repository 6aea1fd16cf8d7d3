//! Reader for the `.shc` spherical-harmonic coefficient format in which IAGA distributes IGRF
//! (the format of `IGRF14.shc`, doi 10.5281/zenodo.14012302).
//!
//! Layout: `#` comment lines; a header `N_min N_max N_times spline_order N_step [t_start t_end]`;
//! one line of `N_times` epochs (decimal years); then one line per coefficient
//! `n m c(t_1) … c(t_N)` in nT, where `m ≥ 0` is a `g_n^m` and `m < 0` is `h_n^|m|`.
//! Every coefficient of degrees `N_min..=N_max` must be present exactly once.
//!
//! Every defect of the text is a typed [`IgrfError`]; nothing here panics on bad input.

use thiserror::Error;

/// Highest degree the fixed-size synthesis arrays hold (IGRF is degree 13).
pub const MAX_DEGREE: usize = 13;
/// Number of (n, m) pairs with 0 ≤ m ≤ n ≤ [`MAX_DEGREE`] (triangular storage).
pub const N_TRI: usize = (MAX_DEGREE + 1) * (MAX_DEGREE + 2) / 2;

/// Index of (n, m) in the triangular coefficient arrays.
#[inline]
pub const fn tri(n: usize, m: usize) -> usize {
    n * (n + 1) / 2 + m
}

/// Why a coefficient file (or a requested truncation degree) was refused. Line numbers are 1-based.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum IgrfError {
    #[error("coefficient file has no header line (`N_min N_max N_times spline_order N_step`)")]
    MissingHeader,
    #[error("line {line}: bad header: {message}")]
    BadHeader { line: usize, message: String },
    #[error("header degree N_max = {n_max} is not supported (1..={MAX_DEGREE})")]
    UnsupportedDegree { n_max: i64 },
    #[error("header N_min = {n_min} is not supported (must be 1)")]
    UnsupportedMinDegree { n_min: i64 },
    #[error("spline order {order} is not supported (IGRF uses 2: piecewise linear)")]
    UnsupportedSplineOrder { order: i64 },
    #[error("line {line}: expected the line of {expected} epochs, found {found} values")]
    BadEpochLine {
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("line {line}: epochs must be finite and strictly increasing")]
    EpochsNotIncreasing { line: usize },
    #[error("line {line}, field {field}: `{text}` is not a number")]
    BadNumber {
        line: usize,
        field: usize,
        text: String,
    },
    #[error("line {line}, field {field}: coefficient {value} nT is implausible (|g|, |h| ≤ {max} nT; the largest geomagnetic coefficient, g_1^0, is about 31 500 nT)", max = MAX_COEFFICIENT_NT)]
    Implausible {
        line: usize,
        field: usize,
        value: f64,
    },
    #[error("line {line}: coefficient n = {n}, m = {m} is outside degree {n_min}..={n_max} declared in the header")]
    DegreeMismatch {
        line: usize,
        n: i64,
        m: i64,
        n_min: usize,
        n_max: usize,
    },
    #[error("line {line}: expected {expected} values after `n m`, found {found}")]
    WrongValueCount {
        line: usize,
        expected: usize,
        found: usize,
    },
    #[error("line {line}: coefficient n = {n}, m = {m} appears twice")]
    Duplicate { line: usize, n: usize, m: i64 },
    #[error("file is truncated: {found} of {expected} coefficient lines present (first missing: n = {first_missing_n}, m = {first_missing_m})")]
    Truncated {
        expected: usize,
        found: usize,
        first_missing_n: usize,
        first_missing_m: i64,
    },
    #[error("cannot read coefficient file {path}: {message}")]
    Io { path: String, message: String },
    #[error("degree {requested} requested, the coefficient file provides 1..={available}")]
    DegreeNotAvailable { requested: usize, available: usize },
}

/// The coefficient table of a `.shc` file, degree ≤ [`MAX_DEGREE`], in nT.
#[derive(Debug, Clone, PartialEq)]
pub struct ShcTable {
    /// Highest degree in the file.
    pub n_max: usize,
    /// Epochs (decimal years), strictly increasing.
    pub epochs: Vec<f64>,
    /// `g[i][tri(n, m)]` at `epochs[i]` (nT); entries above `n_max` and `g_0^0` are zero.
    pub g: Vec<[f64; N_TRI]>,
    /// `h[i][tri(n, m)]` at `epochs[i]` (nT); `h_n^0` is zero.
    pub h: Vec<[f64; N_TRI]>,
}

/// Largest Gauss coefficient a `.shc` file may hold, nT (a corrupted exponent would otherwise
/// pass as a finite number and make every field value infinite).
pub const MAX_COEFFICIENT_NT: f64 = 1e5;

fn parse_f64(text: &str, line: usize, field: usize) -> Result<f64, IgrfError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(IgrfError::BadNumber {
            line,
            field,
            text: text.to_string(),
        }),
    }
}

fn parse_i64(text: &str, line: usize, field: usize) -> Result<i64, IgrfError> {
    text.parse::<i64>().map_err(|_| IgrfError::BadNumber {
        line,
        field,
        text: text.to_string(),
    })
}

/// Parse the text of a `.shc` file.
pub fn parse_shc(text: &str) -> Result<ShcTable, IgrfError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));

    // Header.
    let (hline, header) = lines.next().ok_or(IgrfError::MissingHeader)?;
    let hf: Vec<&str> = header.split_whitespace().collect();
    if hf.len() < 5 {
        return Err(IgrfError::BadHeader {
            line: hline,
            message: format!(
                "expected at least 5 fields (N_min N_max N_times spline_order N_step), found {}",
                hf.len()
            ),
        });
    }
    let n_min = parse_i64(hf[0], hline, 1)?;
    let n_max = parse_i64(hf[1], hline, 2)?;
    let n_times = parse_i64(hf[2], hline, 3)?;
    let order = parse_i64(hf[3], hline, 4)?;
    let _n_step = parse_i64(hf[4], hline, 5)?;
    if n_min != 1 {
        return Err(IgrfError::UnsupportedMinDegree { n_min });
    }
    if n_max < 1 || n_max > MAX_DEGREE as i64 {
        return Err(IgrfError::UnsupportedDegree { n_max });
    }
    if !(1..=1000).contains(&n_times) {
        return Err(IgrfError::BadHeader {
            line: hline,
            message: format!("N_times = {n_times} is not in 1..=1000"),
        });
    }
    if n_times > 1 && order != 2 {
        return Err(IgrfError::UnsupportedSplineOrder { order });
    }
    let n_min = n_min as usize;
    let n_max = n_max as usize;
    let n_times = n_times as usize;

    // Epoch line.
    let (eline, epoch_text) = lines.next().ok_or(IgrfError::Truncated {
        expected: n_max * (n_max + 2),
        found: 0,
        first_missing_n: 1,
        first_missing_m: 0,
    })?;
    let ef: Vec<&str> = epoch_text.split_whitespace().collect();
    if ef.len() != n_times {
        return Err(IgrfError::BadEpochLine {
            line: eline,
            expected: n_times,
            found: ef.len(),
        });
    }
    let mut epochs = Vec::with_capacity(n_times);
    for (i, t) in ef.iter().enumerate() {
        epochs.push(parse_f64(t, eline, i + 1)?);
    }
    if epochs.windows(2).any(|w| w[1] <= w[0]) {
        return Err(IgrfError::EpochsNotIncreasing { line: eline });
    }

    // Coefficient lines.
    let mut g = vec![[0.0; N_TRI]; n_times];
    let mut h = vec![[0.0; N_TRI]; n_times];
    let mut seen_g = [false; N_TRI];
    let mut seen_h = [false; N_TRI];
    let mut found = 0usize;
    for (line, text) in lines {
        let f: Vec<&str> = text.split_whitespace().collect();
        if f.len() < 2 {
            return Err(IgrfError::WrongValueCount {
                line,
                expected: n_times,
                found: 0,
            });
        }
        let n = parse_i64(f[0], line, 1)?;
        let m = parse_i64(f[1], line, 2)?;
        if n < n_min as i64 || n > n_max as i64 || m.unsigned_abs() > n.unsigned_abs() {
            return Err(IgrfError::DegreeMismatch {
                line,
                n,
                m,
                n_min,
                n_max,
            });
        }
        if f.len() - 2 != n_times {
            return Err(IgrfError::WrongValueCount {
                line,
                expected: n_times,
                found: f.len() - 2,
            });
        }
        let nu = n as usize;
        let k = tri(nu, m.unsigned_abs() as usize);
        let (seen, dst) = if m >= 0 {
            (&mut seen_g, &mut g)
        } else {
            (&mut seen_h, &mut h)
        };
        if seen[k] {
            return Err(IgrfError::Duplicate { line, n: nu, m });
        }
        seen[k] = true;
        for (i, v) in f[2..].iter().enumerate() {
            let value = parse_f64(v, line, i + 3)?;
            if value.abs() > MAX_COEFFICIENT_NT {
                return Err(IgrfError::Implausible {
                    line,
                    field: i + 3,
                    value,
                });
            }
            dst[i][k] = value;
        }
        found += 1;
    }

    let expected = (n_min..=n_max).map(|n| 2 * n + 1).sum::<usize>();
    if found != expected {
        // Name the first missing coefficient, in file order (n ascending; g_n^0, g_n^1, h_n^1, …).
        let mut first = (n_max, 0i64);
        'outer: for n in n_min..=n_max {
            for m in 0..=n {
                if !seen_g[tri(n, m)] {
                    first = (n, m as i64);
                    break 'outer;
                }
                if m > 0 && !seen_h[tri(n, m)] {
                    first = (n, -(m as i64));
                    break 'outer;
                }
            }
        }
        return Err(IgrfError::Truncated {
            expected,
            found,
            first_missing_n: first.0,
            first_missing_m: first.1,
        });
    }

    Ok(ShcTable {
        n_max,
        epochs,
        g,
        h,
    })
}
