//! Earth orientation parameters: the IERS `finals2000A` reader and its interpolation.
//!
//! # Interpolation
//! Table rows are daily at 0h UTC. Values are interpolated with a 4-point (cubic) Lagrange
//! polynomial over the neighbouring rows (as Orekit does), in TAI. UT1−UTC jumps by 1 s at
//! leap seconds, so the table stores and interpolates UT1−TAI, and UT1−UTC is recovered with
//! the leap-second count at the requested instant. Polar motion, UT1 and dX/dY come from
//! IERS Bulletin B where the row has it, else from Bulletin A (Orekit's rule). A missing LOD
//! is derived from the UT1 series (LOD = −d(UT1−TAI)/dt · 1 day); missing dX/dY (the
//! nutation predictions end before the UT1 predictions) hold the last known value.
//! The IERS diurnal/sub-diurnal tidal and libration corrections (IERS TN36 §5.5.1, §5.5.3)
//! are **not** applied: they amount to ≲ 30 µs in UT1 and ≲ 0.5 mas in the pole
//! (a few 1e-9 rad of Earth orientation).
//!
//! # Beyond the table
//! Before the first row and after the last one, every value is **held** at that row's value
//! (no extrapolation). The vendored table runs from 2015-01-01 to 2027-12-03 (observed values
//! to 2026-11-26, predictions after that; nutation predictions end 2027-02-15).
//! Holding UT1−UTC makes UT1 drift from the truth by roughly the accumulated LOD
//! (≈ 0.1–0.3 s per year, i.e. up to ~2e-5 rad of Earth rotation after a year);
//! [`Eop::covers`] tells a caller whether an epoch is inside the table, so scenarios that run
//! beyond it can warn. hifitime's leap-second table only knows leap seconds announced before

use std::path::Path;
use std::sync::{Arc, OnceLock};

use hifitime::Epoch;
use thiserror::Error;

use super::interpolation::{
    lagrange4_derivative_weights, lagrange4_weights, uniform_cubic_weights,
};
use super::{
    epoch_from_tai_ns, era_from_jd_ut1, jd_ut1_from_tai_ns, ns_to_seconds, tai_minus_utc_s,
    tai_ns_since_j2000, tai_seconds_since_j2000, SECONDS_PER_DAY,
};
use crate::constants::ARCSEC_TO_RAD;

/// Earth orientation parameters at one instant (SI units).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EopValues {
    /// UT1 − UTC (s).
    pub dut1_s: f64,
    /// Excess length of day LOD (s).
    pub lod_s: f64,
    /// Pole coordinate x_p (rad).
    pub xp_rad: f64,
    /// Pole coordinate y_p (rad).
    pub yp_rad: f64,
    /// Celestial pole offset dX w.r.t. IAU 2006/2000A (rad).
    pub dx_rad: f64,
    /// Celestial pole offset dY w.r.t. IAU 2006/2000A (rad).
    pub dy_rad: f64,
}

/// Errors reading an EOP table. Line numbers are 1-based within the given text; columns are
/// 1-based and inclusive, as in the IERS format description.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EopError {
    #[error("EOP table has no data rows")]
    Empty,
    #[error("EOP line {line}, columns {first_col}-{last_col} ({field}): {message}: {text:?}")]
    Field {
        line: usize,
        first_col: usize,
        last_col: usize,
        field: &'static str,
        message: &'static str,
        text: String,
    },
    #[error(
        "EOP line {line}: MJD {mjd} follows MJD {previous_mjd}; rows must be consecutive days"
    )]
    NotConsecutive {
        line: usize,
        mjd: i64,
        previous_mjd: i64,
    },
    #[error(
        "EOP line {line}: data row after the end of the UT1 series (line {end_line} had none)"
    )]
    DataAfterEnd { line: usize, end_line: usize },
    #[error("cannot read EOP file {path}: {message}")]
    Io { path: String, message: String },
}

/// One parsed table row, interpolation-ready.
#[derive(Clone, Copy, Debug)]
struct EopRow {
    /// 0h UTC of the row, in TAI seconds since J2000.0 (TAI count).
    t_tai_s: f64,
    ut1_minus_tai_s: f64,
    lod_s: f64,
    xp_rad: f64,
    yp_rad: f64,
    dx_rad: f64,
    dy_rad: f64,
}

#[derive(Debug)]
struct EopTable {
    rows: Vec<EopRow>,
    first: Epoch,
    last: Epoch,
}

#[derive(Clone, Debug)]
enum EopSource {
    Constant(EopValues),
    Table(Arc<EopTable>),
}

/// Earth orientation parameters over time: constant values or an interpolated IERS table.
/// Cloning is cheap (the table is shared).
#[derive(Clone, Debug)]
pub struct Eop {
    source: EopSource,
}

/// The vendored trimmed IERS `finals2000A.all` (see `data/README.md`).
const VENDORED_FINALS2000A: &str = include_str!("../../data/eop/finals2000A_2015_2027.txt");

impl Eop {
    /// The embedded trimmed IERS finals2000A table, 2015-01-01 … 2027-12-03 (parsed once).
    pub fn vendored() -> Eop {
        static VENDORED: OnceLock<Eop> = OnceLock::new();
        VENDORED
            .get_or_init(|| {
                // The embedded text is part of this binary and is parsed by a unit test.
                Eop::from_finals2000a_str(VENDORED_FINALS2000A)
                    .expect("vendored finals2000A table parses (checked by tests)")
            })
            .clone()
    }

    /// All parameters zero (UT1 = UTC, no polar motion, no pole offsets).
    pub fn zero() -> Eop {
        Eop::constant(EopValues::default())
    }

    /// The same values at every instant (UT1 − UTC held constant, also across leap seconds).
    pub fn constant(values: EopValues) -> Eop {
        Eop {
            source: EopSource::Constant(values),
        }
    }

    /// Read an IERS `finals2000A` file (`.all`, `.data`, `.daily`) from disk.
    pub fn from_finals2000a_file(path: impl AsRef<Path>) -> Result<Eop, EopError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| EopError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Eop::from_finals2000a_str(&text)
    }

    /// Parse IERS `finals2000A` text (fixed columns, IERS `readme.finals2000A`).
    pub fn from_finals2000a_str(text: &str) -> Result<Eop, EopError> {
        let raw = parse_finals2000a(text)?;
        Ok(Eop {
            source: EopSource::Table(Arc::new(build_table(raw)?)),
        })
    }

    /// First and last tabulated instants (0h UTC of the first and last rows); `None` for
    /// constant parameters.
    pub fn span(&self) -> Option<(Epoch, Epoch)> {
        match &self.source {
            EopSource::Constant(_) => None,
            EopSource::Table(t) => Some((t.first, t.last)),
        }
    }

    /// Whether `epoch` lies inside the table (always true for constant parameters).
    pub fn covers(&self, epoch: Epoch) -> bool {
        match self.span() {
            None => true,
            Some((a, b)) => epoch >= a && epoch <= b,
        }
    }

    /// Parameters at `epoch` (interpolated; held at the end values outside the table).
    pub fn at(&self, epoch: Epoch) -> EopValues {
        if let EopSource::Constant(v) = &self.source {
            return *v;
        }
        let e = self.sample_tai(tai_ns_since_j2000(epoch));
        EopValues {
            dut1_s: e.ut1_minus_tai_s + tai_minus_utc_s(epoch),
            lod_s: e.lod_s,
            xp_rad: e.xp_rad,
            yp_rad: e.yp_rad,
            dx_rad: e.dx_rad,
            dy_rad: e.dy_rad,
        }
    }

    /// Parameters at TAI `tai_ns` (ns since J2000.0 of the TAI count), with UT1 − TAI and the
    /// rates the rotation code needs. No leap-second lookup for tables (the hot path).
    pub(crate) fn sample_tai(&self, tai_ns: i128) -> EopSample {
        match &self.source {
            EopSource::Constant(v) => EopSample {
                ut1_minus_tai_s: v.dut1_s - tai_minus_utc_s(epoch_from_tai_ns(tai_ns)),
                ut1_minus_tai_rate: -v.lod_s / SECONDS_PER_DAY,
                lod_s: v.lod_s,
                xp_rad: v.xp_rad,
                yp_rad: v.yp_rad,
                dx_rad: v.dx_rad,
                dy_rad: v.dy_rad,
                xp_rate: 0.0,
                yp_rate: 0.0,
            },
            EopSource::Table(t) => {
                let (r, (rate, xp_rate, yp_rate)) = t.interpolate(ns_to_seconds(tai_ns));
                EopSample {
                    ut1_minus_tai_s: r.ut1_minus_tai_s,
                    ut1_minus_tai_rate: rate,
                    lod_s: r.lod_s,
                    xp_rad: r.xp_rad,
                    yp_rad: r.yp_rad,
                    dx_rad: r.dx_rad,
                    dy_rad: r.dy_rad,
                    xp_rate,
                    yp_rate,
                }
            }
        }
    }

    /// Two-part UT1 Julian date at `epoch` from these parameters.
    pub fn jd_ut1(&self, epoch: Epoch) -> (f64, f64) {
        let tai_ns = tai_ns_since_j2000(epoch);
        jd_ut1_from_tai_ns(tai_ns, self.sample_tai(tai_ns).ut1_minus_tai_s)
    }

    /// Earth rotation angle at `epoch` (rad, [0, 2π)).
    pub fn era_rad(&self, epoch: Epoch) -> f64 {
        let (a, b) = self.jd_ut1(epoch);
        era_from_jd_ut1(a, b)
    }
}

/// EOP at one instant, with UT1 − TAI and the rates the rotation code needs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct EopSample {
    /// UT1 − TAI (s).
    pub ut1_minus_tai_s: f64,
    /// d(UT1 − TAI)/dt (s/s): −LOD/86400 for constant EOP, else the derivative of the
    /// interpolating polynomial (so that the Earth rotation rate is the derivative of the
    /// rotation angle actually used).
    pub ut1_minus_tai_rate: f64,
    pub lod_s: f64,
    pub xp_rad: f64,
    pub yp_rad: f64,
    pub dx_rad: f64,
    pub dy_rad: f64,
    /// d(x_p)/dt, d(y_p)/dt (rad/s), from the interpolating polynomial.
    pub xp_rate: f64,
    pub yp_rate: f64,
}

impl EopTable {
    /// Interpolated row and the rates of UT1 − TAI, x_p, y_p (zero where values are held).
    fn interpolate(&self, t_s: f64) -> (EopRow, (f64, f64, f64)) {
        let rows = &self.rows;
        let n = rows.len();
        if n == 1 || t_s <= rows[0].t_tai_s {
            return (rows[0], (0.0, 0.0, 0.0));
        }
        if t_s >= rows[n - 1].t_tai_s {
            return (rows[n - 1], (0.0, 0.0, 0.0));
        }
        // rows[i].t <= t < rows[i+1].t. Rows are daily (86400 s, 86401 s across a leap
        // second): guess the index from the day count, then step to the right one.
        let guess = ((t_s - rows[0].t_tai_s) / SECONDS_PER_DAY) as usize;
        let mut i = guess.min(n - 2);
        while i > 0 && rows[i].t_tai_s > t_s {
            i -= 1;
        }
        while i + 2 < n && rows[i + 1].t_tai_s <= t_s {
            i += 1;
        }
        if n < 4 {
            let (a, b) = (&rows[i], &rows[i + 1]);
            let dt = b.t_tai_s - a.t_tai_s;
            let w = (t_s - a.t_tai_s) / dt;
            let rate = (
                (b.ut1_minus_tai_s - a.ut1_minus_tai_s) / dt,
                (b.xp_rad - a.xp_rad) / dt,
                (b.yp_rad - a.yp_rad) / dt,
            );
            return (lerp_row(a, b, w), rate);
        }
        let k = i.saturating_sub(1).min(n - 4);
        let s = &rows[k..k + 4];
        let x = [s[0].t_tai_s, s[1].t_tai_s, s[2].t_tai_s, s[3].t_tai_s];
        let h = x[1] - x[0];
        let (w, dw) = if x[2] - x[1] == h && x[3] - x[2] == h {
            // Equally spaced rows (no leap second in the stencil): closed-form weights.
            uniform_cubic_weights((t_s - x[1]) / h, h)
        } else {
            (
                lagrange4_weights(x, t_s),
                lagrange4_derivative_weights(x, t_s),
            )
        };
        let f = |g: fn(&EopRow) -> f64| {
            w[0] * g(&s[0]) + w[1] * g(&s[1]) + w[2] * g(&s[2]) + w[3] * g(&s[3])
        };
        let d = |g: fn(&EopRow) -> f64| {
            dw[0] * g(&s[0]) + dw[1] * g(&s[1]) + dw[2] * g(&s[2]) + dw[3] * g(&s[3])
        };
        let rate = (d(|r| r.ut1_minus_tai_s), d(|r| r.xp_rad), d(|r| r.yp_rad));
        (
            EopRow {
                t_tai_s: t_s,
                ut1_minus_tai_s: f(|r| r.ut1_minus_tai_s),
                lod_s: f(|r| r.lod_s),
                xp_rad: f(|r| r.xp_rad),
                yp_rad: f(|r| r.yp_rad),
                dx_rad: f(|r| r.dx_rad),
                dy_rad: f(|r| r.dy_rad),
            },
            rate,
        )
    }
}

fn lerp_row(a: &EopRow, b: &EopRow, w: f64) -> EopRow {
    let l = |x: f64, y: f64| x + (y - x) * w;
    EopRow {
        t_tai_s: l(a.t_tai_s, b.t_tai_s),
        ut1_minus_tai_s: l(a.ut1_minus_tai_s, b.ut1_minus_tai_s),
        lod_s: l(a.lod_s, b.lod_s),
        xp_rad: l(a.xp_rad, b.xp_rad),
        yp_rad: l(a.yp_rad, b.yp_rad),
        dx_rad: l(a.dx_rad, b.dx_rad),
        dy_rad: l(a.dy_rad, b.dy_rad),
    }
}

/// A row as read from the file, before unit conversion and gap filling.
struct RawRow {
    line: usize,
    mjd: i64,
    xp_as: f64,
    yp_as: f64,
    ut1_utc_s: f64,
    lod_ms: Option<f64>,
    dx_mas: Option<f64>,
    dy_mas: Option<f64>,
}

/// A fixed-column field of the finals2000A format (1-based inclusive columns).
struct Col {
    first: usize,
    last: usize,
    name: &'static str,
}

const C_YEAR: Col = Col {
    first: 1,
    last: 2,
    name: "year",
};
const C_MONTH: Col = Col {
    first: 3,
    last: 4,
    name: "month",
};
const C_DAY: Col = Col {
    first: 5,
    last: 6,
    name: "day",
};
const C_MJD: Col = Col {
    first: 8,
    last: 15,
    name: "MJD",
};
const C_PM_FLAG: Col = Col {
    first: 17,
    last: 17,
    name: "polar motion flag",
};
const C_PMX_A: Col = Col {
    first: 19,
    last: 27,
    name: "PM-x (Bull. A)",
};
const C_PMY_A: Col = Col {
    first: 38,
    last: 46,
    name: "PM-y (Bull. A)",
};
const C_UT1_FLAG: Col = Col {
    first: 58,
    last: 58,
    name: "UT1-UTC flag",
};
const C_UT1_A: Col = Col {
    first: 59,
    last: 68,
    name: "UT1-UTC (Bull. A)",
};
const C_UT1_ERR_A: Col = Col {
    first: 69,
    last: 78,
    name: "UT1-UTC error (Bull. A)",
};
const C_LOD_A: Col = Col {
    first: 80,
    last: 86,
    name: "LOD (Bull. A)",
};
const C_DX_A: Col = Col {
    first: 98,
    last: 106,
    name: "dX (Bull. A)",
};
const C_DY_A: Col = Col {
    first: 117,
    last: 125,
    name: "dY (Bull. A)",
};
const C_PMX_B: Col = Col {
    first: 135,
    last: 144,
    name: "PM-x (Bull. B)",
};
const C_PMY_B: Col = Col {
    first: 145,
    last: 154,
    name: "PM-y (Bull. B)",
};
const C_UT1_B: Col = Col {
    first: 155,
    last: 165,
    name: "UT1-UTC (Bull. B)",
};
const C_DX_B: Col = Col {
    first: 166,
    last: 175,
    name: "dX (Bull. B)",
};
const C_DY_B: Col = Col {
    first: 176,
    last: 185,
    name: "dY (Bull. B)",
};

struct LineReader<'a> {
    text: &'a str,
    line: usize,
}

impl LineReader<'_> {
    fn err(&self, c: &Col, message: &'static str) -> EopError {
        EopError::Field {
            line: self.line,
            first_col: c.first,
            last_col: c.last,
            field: c.name,
            message,
            text: self.raw(c).to_string(),
        }
    }

    /// The field's text (possibly shorter than the field if the line is short).
    fn raw(&self, c: &Col) -> &str {
        let b = self.text.as_bytes();
        let start = (c.first - 1).min(b.len());
        let end = c.last.min(b.len());
        self.text.get(start..end).unwrap_or("")
    }

    /// `None` when blank; an error when the field is cut short by the end of the line or
    /// does not end in a digit (a truncated or shifted right-aligned number).
    fn number(&self, c: &Col) -> Result<Option<f64>, EopError> {
        let s = self.raw(c);
        if s.trim().is_empty() {
            return Ok(None);
        }
        if self.text.len() < c.last {
            return Err(self.err(c, "line ends inside the field (truncated)"));
        }
        if !s.ends_with(|ch: char| ch.is_ascii_digit()) {
            return Err(self.err(c, "number not right-aligned in its columns"));
        }
        match s.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(self.err(c, "not a number")),
        }
    }

    fn required(&self, c: &Col) -> Result<f64, EopError> {
        self.number(c)?.ok_or_else(|| self.err(c, "missing value"))
    }

    fn integer(&self, c: &Col) -> Result<i64, EopError> {
        let s = self.raw(c).trim();
        s.parse::<i64>().map_err(|_| self.err(c, "not an integer"))
    }
}

/// Parse the rows; `Ok` rows are consecutive days that all have UT1.
fn parse_finals2000a(text: &str) -> Result<Vec<RawRow>, EopError> {
    let mut rows: Vec<RawRow> = Vec::new();
    let mut end_line: Option<usize> = None;
    for (i, line) in text.lines().enumerate() {
        let line = line.trim_end_matches(['\r', ' ', '\t']);
        if line.is_empty() {
            continue;
        }
        let r = LineReader {
            text: line,
            line: i + 1,
        };
        if !line.is_ascii() {
            return Err(EopError::Field {
                line: i + 1,
                first_col: 1,
                last_col: line.len(),
                field: "line",
                message: "non-ASCII characters",
                text: line.chars().take(40).collect(),
            });
        }
        // Date part (always present).
        let yy = r.integer(&C_YEAR)?;
        let mm = r.integer(&C_MONTH)?;
        let dd = r.integer(&C_DAY)?;
        let mjd_f = r.required(&C_MJD)?;
        if mjd_f.fract() != 0.0 {
            return Err(r.err(&C_MJD, "MJD is not at 0h"));
        }
        let mjd = mjd_f as i64;
        match mjd_from_date(yy, mm, dd, mjd) {
            Some(m) if m == mjd => {}
            Some(_) => return Err(r.err(&C_MJD, "MJD does not match the year/month/day")),
            None => return Err(r.err(&C_MONTH, "invalid calendar date")),
        }
        // UT1 present? Rows at the end of the file carry only the date.
        let ut1_a = r.number(&C_UT1_A)?;
        let ut1_b = r.number(&C_UT1_B)?;
        let Some(ut1) = ut1_b.or(ut1_a) else {
            end_line.get_or_insert(i + 1);
            continue;
        };
        if let Some(end) = end_line {
            return Err(EopError::DataAfterEnd {
                line: i + 1,
                end_line: end,
            });
        }
        if ut1_a.is_some() {
            flag(&r, &C_UT1_FLAG)?;
            r.required(&C_UT1_ERR_A)?;
        }
        let (xp, yp) = match (r.number(&C_PMX_B)?, r.number(&C_PMY_B)?) {
            (Some(x), Some(y)) => (x, y),
            (None, None) => {
                flag(&r, &C_PM_FLAG)?;
                (r.required(&C_PMX_A)?, r.required(&C_PMY_A)?)
            }
            (Some(_), None) => return Err(r.err(&C_PMY_B, "missing value")),
            (None, Some(_)) => return Err(r.err(&C_PMX_B, "missing value")),
        };
        let (dx, dy) = match (r.number(&C_DX_B)?, r.number(&C_DY_B)?) {
            (Some(x), Some(y)) => (Some(x), Some(y)),
            _ => (r.number(&C_DX_A)?, r.number(&C_DY_A)?),
        };
        if let Some(prev) = rows.last() {
            if mjd != prev.mjd + 1 {
                return Err(EopError::NotConsecutive {
                    line: i + 1,
                    mjd,
                    previous_mjd: prev.mjd,
                });
            }
        }
        rows.push(RawRow {
            line: i + 1,
            mjd,
            xp_as: xp,
            yp_as: yp,
            ut1_utc_s: ut1,
            lod_ms: r.number(&C_LOD_A)?,
            dx_mas: dx,
            dy_mas: dy,
        });
    }
    if rows.is_empty() {
        return Err(EopError::Empty);
    }
    Ok(rows)
}

fn flag(r: &LineReader<'_>, c: &Col) -> Result<(), EopError> {
    match r.raw(c) {
        "I" | "P" => Ok(()),
        _ => Err(r.err(c, "expected I or P")),
    }
}

/// Check a finals2000A date against its MJD. The two-digit year is 19yy for MJD ≤ 51543 and
/// 20yy otherwise (IERS format note). Returns `None` for an invalid calendar date.
fn mjd_from_date(yy: i64, mm: i64, dd: i64, mjd_column: i64) -> Option<i64> {
    if !(0..=99).contains(&yy) || !(1..=12).contains(&mm) || !(1..=31).contains(&dd) {
        return None;
    }
    let year = if mjd_column <= 51_543 {
        1900 + yy
    } else {
        2000 + yy
    };
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let days_in_month = match mm {
        2 if leap => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    };
    if dd > days_in_month {
        return None;
    }
    // Julian day number of the civil date (Fliegel & Van Flandern 1968), then MJD at 0h.
    let a = (14 - mm) / 12;
    let y = year + 4800 - a;
    let m = mm + 12 * a - 3;
    let jdn = dd + (153 * m + 2) / 5 + 365 * y + y / 4 - y / 100 + y / 400 - 32_045;
    Some(jdn - 2_400_001)
}

fn build_table(raw: Vec<RawRow>) -> Result<EopTable, EopError> {
    let mas = ARCSEC_TO_RAD * 1e-3;
    let mut rows = Vec::with_capacity(raw.len());
    let mut last_dx = 0.0;
    let mut last_dy = 0.0;
    for r in &raw {
        let utc0 = Epoch::from_mjd_utc(r.mjd as f64);
        let tai_utc = tai_minus_utc_s(utc0);
        if let Some(dx) = r.dx_mas {
            last_dx = dx * mas;
        }
        if let Some(dy) = r.dy_mas {
            last_dy = dy * mas;
        }
        rows.push(EopRow {
            t_tai_s: tai_seconds_since_j2000(utc0.to_tai_duration()),
            ut1_minus_tai_s: r.ut1_utc_s - tai_utc,
            lod_s: r.lod_ms.map_or(f64::NAN, |l| l * 1e-3),
            xp_rad: r.xp_as * ARCSEC_TO_RAD,
            yp_rad: r.yp_as * ARCSEC_TO_RAD,
            dx_rad: last_dx,
            dy_rad: last_dy,
        });
    }
    // Fill a missing LOD from the UT1 series: LOD = −d(UT1−TAI)/dt · 86400 s.
    let n = rows.len();
    for i in 0..n {
        if rows[i].lod_s.is_nan() {
            let (a, b) = match (i.checked_sub(1), (i + 1 < n).then_some(i + 1)) {
                (Some(a), Some(b)) => (a, b),
                (None, Some(b)) => (i, b),
                (Some(a), None) => (a, i),
                (None, None) => (i, i),
            };
            rows[i].lod_s = if a == b {
                0.0
            } else {
                -(rows[b].ut1_minus_tai_s - rows[a].ut1_minus_tai_s)
                    / (rows[b].t_tai_s - rows[a].t_tai_s)
                    * SECONDS_PER_DAY
            };
        }
    }
    let (Some(first), Some(last)) = (raw.first(), raw.last()) else {
        return Err(EopError::Empty);
    };
    debug_assert!(first.line <= last.line);
    Ok(EopTable {
        rows,
        first: Epoch::from_mjd_utc(first.mjd as f64),
        last: Epoch::from_mjd_utc(last.mjd as f64),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::time::tests::utc;

    #[test]
    fn vendored_table_values() {
        let eop = Eop::vendored();
        let (first, last) = eop
            .span()
            .unwrap_or((Epoch::from_tai_seconds(0.0), Epoch::from_tai_seconds(0.0)));
        assert_eq!(first, utc(2015, 1, 1, 0, 0, 0));
        assert_eq!(last, utc(2027, 12, 3, 0, 0, 0));
        // Row 2018-01-22: Bull. B UT1-UTC 0.2061308 s, PM 0.028673", 0.272074", dX 0.215 mas.
        let v = eop.at(utc(2018, 1, 22, 0, 0, 0));
        assert!((v.dut1_s - 0.206_130_8).abs() < 1e-9);
        assert!((v.xp_rad - 0.028_673 * ARCSEC_TO_RAD).abs() < 1e-15);
        assert!((v.yp_rad - 0.272_074 * ARCSEC_TO_RAD).abs() < 1e-15);
        assert!((v.dx_rad - 0.215e-3 * ARCSEC_TO_RAD).abs() < 1e-15);
        assert!((v.lod_s - 0.7414e-3).abs() < 1e-12);
        // Leap second 2016-12-31/2017-01-01: UT1-UTC jumps by +1 s but UT1 is continuous.
        let before = eop.at(utc(2016, 12, 31, 23, 59, 59));
        let after = eop.at(utc(2017, 1, 1, 0, 0, 0));
        assert!(
            (after.dut1_s - before.dut1_s - 1.0).abs() < 1e-3,
            "{before:?} {after:?}"
        );
        // Held beyond the end.
        let end = eop.at(utc(2029, 6, 1, 0, 0, 0));
        let at_last = eop.at(last);
        assert_eq!(end.xp_rad, at_last.xp_rad);
        assert!(!eop.covers(utc(2029, 6, 1, 0, 0, 0)));
        assert!(eop.covers(utc(2020, 6, 1, 0, 0, 0)));
    }
}
