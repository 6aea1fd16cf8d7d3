//! Two-line element sets: parsing with line/column errors, SGP4 (the `sgp4` crate, Vallado's
//! model) to TEME, and TEME → GCRF.
//!
//! # Validation
//! Each line must be 69 ASCII characters (trailing blanks and CR are ignored), start with its
//! line number, carry a valid modulo-10 checksum in column 69 (digits count their value, `-`
//! counts 1), have blanks in the separator columns and well-formed fixed-column fields in
//! range. Every error names the line and the column(s).
//!
//! # SGP4 settings
//! WGS-72 constants and the "improved" operation mode (`opsmode 'i'`), i.e. the defaults of
//! python-sgp4 and of Orekit's `TLEPropagator`. Time since epoch is counted in UTC
//! (no leap seconds), as Vallado's code does.
//!
//! # TEME → GCRF chain
//! TEME is SGP4's true equator, mean equinox of date. Following Vallado et al. (2006, AIAA
//! 2006-6753 §"TEME"), as astropy does:
//! 1. TEME → PEF: `r_pef = R3(GMST82(UT1)) r_teme` (IAU-1982 GMST, **no** equation of the
//!    equinoxes: TEME's x axis is the mean equinox);
//!    `v_pef = R3(GMST82) v_teme − ω_GMST ẑ × r_pef`;
//! 2. PEF → ITRF: polar motion `Wᵀ = R1(−y_p) R2(−x_p)` with s′ = 0 (Vallado 2006);
//! 3. ITRF → GCRF: [`EarthOrientation::frame_direct`] (for the default model the full IAU
//!    2006/2000A chain with dX, dY, ERA, s′; the provider's EOP give UT1, x_p, y_p).
//!
//! This reproduces astropy's TEME → GCRS to millimetres (astropy drops dX, dY and
//! interpolates the EOP linearly); Orekit's TEME (IAU-76/FK5 + IAU-1980 nutation with the
//! equation of the equinoxes) differs from both by up to ~1 m.

use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, Vector3};
use thiserror::Error;

use crate::frames::EarthOrientation;
use crate::time;

/// Errors from TLE parsing and propagation. Lines are 1 or 2; columns are 1-based inclusive.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TleError {
    #[error("TLE line {line}: length {length}, expected 69 characters (column {column})")]
    Length {
        line: u8,
        length: usize,
        column: usize,
    },
    #[error("TLE line {line}, column 69: checksum is {found:?}, expected {expected}")]
    Checksum { line: u8, expected: u8, found: char },
    #[error("TLE line {line}, columns {first_col}-{last_col} ({field}): {message}: {text:?}")]
    Field {
        line: u8,
        first_col: usize,
        last_col: usize,
        field: &'static str,
        message: &'static str,
        text: String,
    },
    #[error("TLE rejected by the SGP4 model: {0}")]
    Model(String),
    #[error("SGP4 propagation failed {minutes} min from the TLE epoch: {message}")]
    Propagation { minutes: f64, message: String },
}

/// Parsed mean elements (TLE units converted to SI / radians where noted).
#[derive(Clone, Debug, PartialEq)]
pub struct TleElements {
    pub norad_id: String,
    pub classification: char,
    pub international_designator: String,
    /// Epoch (UTC).
    pub epoch: Epoch,
    /// First derivative of mean motion / 2 (rev/day²), as printed.
    pub mean_motion_dot: f64,
    /// Second derivative of mean motion / 6 (rev/day³), as printed.
    pub mean_motion_ddot: f64,
    /// B* drag term (1/earth radii).
    pub bstar: f64,
    pub element_set_number: u32,
    pub inclination_rad: f64,
    pub raan_rad: f64,
    pub eccentricity: f64,
    pub arg_perigee_rad: f64,
    pub mean_anomaly_rad: f64,
    /// Kozai mean motion (rev/day).
    pub mean_motion_rev_per_day: f64,
    pub revolution_number: u32,
}

/// A validated TLE with its initialised SGP4 propagator.
#[derive(Clone, Debug)]
pub struct Tle {
    elements: TleElements,
    constants: sgp4::Constants,
}

struct Field {
    first: usize,
    last: usize,
    name: &'static str,
}

const fn f(first: usize, last: usize, name: &'static str) -> Field {
    Field { first, last, name }
}

struct Line<'a> {
    text: &'a str,
    n: u8,
}

impl Line<'_> {
    fn raw(&self, c: &Field) -> &str {
        self.text.get(c.first - 1..c.last).unwrap_or("")
    }

    fn err(&self, c: &Field, message: &'static str) -> TleError {
        TleError::Field {
            line: self.n,
            first_col: c.first,
            last_col: c.last,
            field: c.name,
            message,
            text: self.raw(c).to_string(),
        }
    }

    fn blank(&self, col: usize) -> Result<(), TleError> {
        let c = Field {
            first: col,
            last: col,
            name: "separator",
        };
        if self.raw(&c) == " " {
            Ok(())
        } else {
            Err(self.err(&c, "expected a blank"))
        }
    }

    fn float(&self, c: &Field) -> Result<f64, TleError> {
        let s = self.raw(c).trim();
        if s.is_empty() {
            return Err(self.err(c, "missing value"));
        }
        let ok_chars = s
            .chars()
            .all(|ch| ch.is_ascii_digit() || matches!(ch, '.' | '-' | '+'));
        match s.parse::<f64>() {
            Ok(v) if ok_chars && v.is_finite() => Ok(v),
            _ => Err(self.err(c, "not a decimal number")),
        }
    }

    fn in_range(&self, c: &Field, lo: f64, hi: f64, hi_inclusive: bool) -> Result<f64, TleError> {
        let v = self.float(c)?;
        let ok = v >= lo && if hi_inclusive { v <= hi } else { v < hi };
        if ok {
            Ok(v)
        } else {
            Err(self.err(c, "value out of range"))
        }
    }

    fn uint(&self, c: &Field) -> Result<u32, TleError> {
        let s = self.raw(c).trim();
        if s.is_empty() {
            return Ok(0);
        }
        if !s.chars().all(|ch| ch.is_ascii_digit()) {
            return Err(self.err(c, "not an unsigned integer"));
        }
        s.parse::<u32>()
            .map_err(|_| self.err(c, "not an unsigned integer"))
    }

    /// "Assumed decimal point" exponent field, e.g. ` 78164-4` = 0.78164e-4, `-11606-4`.
    fn assumed_decimal_exp(&self, c: &Field) -> Result<f64, TleError> {
        let s = self.raw(c);
        let b = s.as_bytes();
        if b.len() != 8 {
            return Err(self.err(c, "field too short"));
        }
        let sign = match b[0] {
            b' ' | b'+' => 1.0,
            b'-' => -1.0,
            _ => return Err(self.err(c, "expected a sign or blank in the first column")),
        };
        let mantissa = &s[1..6];
        let exp_sign = match b[6] {
            b'-' => -1,
            b'+' | b' ' | b'0' => 1,
            _ => return Err(self.err(c, "expected an exponent sign in the seventh column")),
        };
        let mantissa_ok = mantissa.trim_start().chars().all(|ch| ch.is_ascii_digit())
            && !mantissa.trim().is_empty();
        if !mantissa_ok || !b[7].is_ascii_digit() {
            return Err(self.err(c, "expected digits: [sign]ddddd[sign]d"));
        }
        let m: f64 = mantissa
            .trim()
            .parse::<u32>()
            .map_err(|_| self.err(c, "expected digits"))? as f64
            * 1e-5;
        let e = i32::from(b[7] - b'0') * exp_sign;
        Ok(sign * m * 10f64.powi(e))
    }
}

/// Line 1 fields (columns from the CelesTrak/NORAD format description).
const L1_LINE_NO: Field = f(1, 1, "line number");
const L1_SATNUM: Field = f(3, 7, "satellite number");
const L1_CLASS: Field = f(8, 8, "classification");
const L1_INTL: Field = f(10, 17, "international designator");
const L1_EPOCH_YEAR: Field = f(19, 20, "epoch year");
const L1_EPOCH_DAY: Field = f(21, 32, "epoch day of year");
const L1_NDOT: Field = f(34, 43, "first derivative of mean motion");
const L1_NDDOT: Field = f(45, 52, "second derivative of mean motion");
const L1_BSTAR: Field = f(54, 61, "B* drag term");
const L1_EPHTYPE: Field = f(63, 63, "ephemeris type");
const L1_ELSET: Field = f(65, 68, "element set number");
/// Line 2 fields.
const L2_LINE_NO: Field = f(1, 1, "line number");
const L2_SATNUM: Field = f(3, 7, "satellite number");
const L2_INCL: Field = f(9, 16, "inclination");
const L2_RAAN: Field = f(18, 25, "right ascension of the ascending node");
const L2_ECC: Field = f(27, 33, "eccentricity");
const L2_ARGP: Field = f(35, 42, "argument of perigee");
const L2_MA: Field = f(44, 51, "mean anomaly");
const L2_N: Field = f(53, 63, "mean motion");
const L2_REV: Field = f(64, 68, "revolution number");

fn prepare(text: &str, n: u8) -> Result<Line<'_>, TleError> {
    let t = text.trim_end_matches(['\r', '\n', ' ', '\t']);
    if let Some(pos) = t.find(|c: char| !c.is_ascii() || c.is_ascii_control()) {
        return Err(TleError::Field {
            line: n,
            first_col: pos + 1,
            last_col: pos + 1,
            field: "character",
            message: "non-ASCII or control character",
            text: t.chars().skip(pos).take(1).collect(),
        });
    }
    if t.len() != 69 {
        return Err(TleError::Length {
            line: n,
            length: t.len(),
            column: t.len().min(69) + usize::from(t.len() < 69),
        });
    }
    let line = Line { text: t, n };
    // Checksum (column 69) over columns 1-68.
    let sum: u32 = t.as_bytes()[..68]
        .iter()
        .map(|&c| match c {
            b'0'..=b'9' => u32::from(c - b'0'),
            b'-' => 1,
            _ => 0,
        })
        .sum();
    let expected = (sum % 10) as u8;
    let found = t.as_bytes()[68];
    if found != b'0' + expected {
        return Err(TleError::Checksum {
            line: n,
            expected,
            found: found as char,
        });
    }
    Ok(line)
}

/// Month and day from a day of year.
fn month_day(year: i32, doy: u32) -> Option<(u8, u8)> {
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let lengths = [
        31,
        if leap { 29 } else { 28 },
        31,
        30,
        31,
        30,
        31,
        31,
        30,
        31,
        30,
        31,
    ];
    let mut d = doy;
    for (m, len) in lengths.iter().enumerate() {
        if d >= 1 && d <= *len {
            return Some((m as u8 + 1, d as u8));
        }
        d = d.checked_sub(*len)?;
    }
    None
}

impl Tle {
    /// Parse and validate a TLE and initialise SGP4 (WGS-72, improved mode).
    pub fn parse(line1: &str, line2: &str) -> Result<Tle, TleError> {
        let l1 = prepare(line1, 1)?;
        let l2 = prepare(line2, 2)?;
        if l1.raw(&L1_LINE_NO) != "1" {
            return Err(l1.err(&L1_LINE_NO, "expected '1'"));
        }
        if l2.raw(&L2_LINE_NO) != "2" {
            return Err(l2.err(&L2_LINE_NO, "expected '2'"));
        }
        for col in [2, 9, 18, 33, 44, 53, 62, 64] {
            l1.blank(col)?;
        }
        for col in [2, 8, 17, 26, 34, 43, 52] {
            l2.blank(col)?;
        }
        let sat1 = l1.raw(&L1_SATNUM).trim();
        let sat_ok = |s: &str| {
            !s.is_empty()
                && s.chars()
                    .enumerate()
                    .all(|(i, c)| c.is_ascii_digit() || (i == 0 && c.is_ascii_uppercase()))
        };
        if !sat_ok(sat1) {
            return Err(l1.err(&L1_SATNUM, "expected digits (or Alpha-5)"));
        }
        if l2.raw(&L2_SATNUM).trim() != sat1 {
            return Err(l2.err(&L2_SATNUM, "satellite number differs from line 1"));
        }
        let class = l1.raw(&L1_CLASS).chars().next().unwrap_or(' ');
        if !matches!(class, 'U' | 'C' | 'S') {
            return Err(l1.err(&L1_CLASS, "expected U, C or S"));
        }
        // Epoch: two-digit year (57-99 → 19yy, 00-56 → 20yy) and day of year with fraction.
        let yy = l1.uint(&L1_EPOCH_YEAR)?;
        if l1.raw(&L1_EPOCH_YEAR).trim().len() != 2 {
            return Err(l1.err(&L1_EPOCH_YEAR, "expected two digits"));
        }
        let year = if yy < 57 {
            2000 + yy as i32
        } else {
            1900 + yy as i32
        };
        let epoch = parse_epoch(&l1, year)?;
        let ndot = l1.float(&L1_NDOT)?;
        let nddot = l1.assumed_decimal_exp(&L1_NDDOT)?;
        let bstar = l1.assumed_decimal_exp(&L1_BSTAR)?;
        let eph = l1.raw(&L1_EPHTYPE);
        if !(eph == "0" || eph == " ") {
            return Err(l1.err(&L1_EPHTYPE, "expected 0 (SGP4)"));
        }
        let elset = l1.uint(&L1_ELSET)?;

        let incl = l2.in_range(&L2_INCL, 0.0, 180.0, true)?;
        let raan = l2.in_range(&L2_RAAN, 0.0, 360.0, true)?;
        let ecc_txt = l2.raw(&L2_ECC);
        if !ecc_txt.chars().all(|c| c.is_ascii_digit()) {
            return Err(l2.err(&L2_ECC, "expected 7 digits (assumed leading decimal point)"));
        }
        let ecc = ecc_txt
            .parse::<u32>()
            .map_err(|_| l2.err(&L2_ECC, "expected digits"))? as f64
            * 1e-7;
        let argp = l2.in_range(&L2_ARGP, 0.0, 360.0, true)?;
        let ma = l2.in_range(&L2_MA, 0.0, 360.0, true)?;
        let n = l2.float(&L2_N)?;
        if !(n > 0.0 && n < 20.0) {
            return Err(l2.err(&L2_N, "mean motion must be in (0, 20) rev/day"));
        }
        let rev = l2.uint(&L2_REV)?;

        let elements = TleElements {
            norad_id: sat1.to_string(),
            classification: class,
            international_designator: l1.raw(&L1_INTL).trim().to_string(),
            epoch,
            mean_motion_dot: ndot,
            mean_motion_ddot: nddot,
            bstar,
            element_set_number: elset,
            inclination_rad: incl.to_radians(),
            raan_rad: raan.to_radians(),
            eccentricity: ecc,
            arg_perigee_rad: argp.to_radians(),
            mean_anomaly_rad: ma.to_radians(),
            mean_motion_rev_per_day: n,
            revolution_number: rev,
        };
        let constants = sgp4_constants(&elements)?;
        Ok(Tle {
            elements,
            constants,
        })
    }

    /// The parsed elements.
    pub fn elements(&self) -> &TleElements {
        &self.elements
    }

    /// The TLE epoch (UTC).
    pub fn epoch(&self) -> Epoch {
        self.elements.epoch
    }

    /// Minutes from the TLE epoch to `epoch`, counted in UTC (no leap seconds; Vallado).
    pub fn minutes_since_epoch(&self, epoch: Epoch) -> f64 {
        let d = epoch.to_utc_duration() - self.elements.epoch.to_utc_duration();
        d.to_seconds() / 60.0
    }

    /// SGP4 state in TEME: position (m) and velocity (m/s).
    pub fn state_teme(&self, epoch: Epoch) -> Result<(Vector3<f64>, Vector3<f64>), TleError> {
        let minutes = self.minutes_since_epoch(epoch);
        let p = self
            .constants
            .propagate(sgp4::MinutesSinceEpoch(minutes))
            .map_err(|e| TleError::Propagation {
                minutes,
                message: e.to_string(),
            })?;
        Ok((
            Vector3::from(p.position) * 1e3,
            Vector3::from(p.velocity) * 1e3,
        ))
    }

    /// SGP4 state in GCRF (m, m/s) through the chain in the module docs.
    pub fn state_gcrf(
        &self,
        epoch: Epoch,
        earth: &EarthOrientation,
    ) -> Result<(Vector3<f64>, Vector3<f64>), TleError> {
        let (r_teme, v_teme) = self.state_teme(epoch)?;
        Ok(teme_to_gcrf(epoch, earth, &r_teme, &v_teme))
    }
}

fn parse_epoch(l1: &Line<'_>, year: i32) -> Result<Epoch, TleError> {
    let s = l1.raw(&L1_EPOCH_DAY);
    let bad = || l1.err(&L1_EPOCH_DAY, "expected DDD.DDDDDDDD");
    let (day_txt, frac_txt) = s.split_once('.').ok_or_else(bad)?;
    let day_txt = day_txt.trim_start();
    if day_txt.is_empty()
        || !day_txt.chars().all(|c| c.is_ascii_digit())
        || frac_txt.is_empty()
        || !frac_txt.chars().all(|c| c.is_ascii_digit())
    {
        return Err(bad());
    }
    let doy: u32 = day_txt.parse().map_err(|_| bad())?;
    let (month, day) =
        month_day(year, doy).ok_or_else(|| l1.err(&L1_EPOCH_DAY, "day of year out of range"))?;
    // Exact fraction of day in nanoseconds: digits · 86400e9 / 10^len (rounded).
    let digits: i128 = frac_txt.parse().map_err(|_| bad())?;
    let scale = 10i128.pow(frac_txt.len() as u32);
    let frac_ns = (digits * 86_400_000_000_000 + scale / 2) / scale;
    Ok(Epoch::from_gregorian_utc_at_midnight(year, month, day)
        + Duration::from_total_nanoseconds(frac_ns))
}

fn sgp4_constants(e: &TleElements) -> Result<sgp4::Constants, TleError> {
    // Julian years since J2000 (UTC), as sgp4's `Elements::epoch` computes it.
    let years = (e.epoch.to_utc_duration().to_seconds() / 86_400.0 - 36_524.5) / 365.25;
    let orbit = sgp4::Orbit::from_kozai_elements(
        &sgp4::WGS72,
        e.inclination_rad,
        e.raan_rad,
        e.eccentricity,
        e.arg_perigee_rad,
        e.mean_anomaly_rad,
        e.mean_motion_rev_per_day * (std::f64::consts::PI / 720.0), // rev/day → rad/min
    )
    .map_err(|err| TleError::Model(err.to_string()))?;
    sgp4::Constants::new(
        sgp4::WGS72,
        sgp4::iau_epoch_to_sidereal_time,
        years,
        e.bstar,
        orbit,
    )
    .map_err(|err| TleError::Model(err.to_string()))
}

/// IAU-1982 GMST (SOFA `gmst82`) and its rate (rad per SI second) for UT1.
fn gmst82_and_rate(jd_ut1: (f64, f64), lod_s: f64) -> (f64, f64) {
    let g = sofars::erst::gmst82(jd_ut1.0, jd_ut1.1);
    let t = ((jd_ut1.0 - time::JD_J2000) + jd_ut1.1) / 36_525.0;
    // d(GMST)/d(UT1) = 1 + (8640184.812866 + 2·0.093104 T − 3·6.2e-6 T²) / (36525·86400).
    let ratio = 1.0 + (8_640_184.812_866 + 0.186_208 * t - 1.86e-5 * t * t) / 3_155_760_000.0;
    let rate = std::f64::consts::TAU / time::SECONDS_PER_DAY
        * ratio
        * (1.0 - lod_s / time::SECONDS_PER_DAY);
    (g, rate)
}

/// TEME → GCRF for a position (m) and velocity (m/s); see the module docs.
pub fn teme_to_gcrf(
    epoch: Epoch,
    earth: &EarthOrientation,
    r_teme: &Vector3<f64>,
    v_teme: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    let eop = earth.eop().at(epoch);
    let (gmst, gmst_rate) = gmst82_and_rate(time::jd_ut1(epoch, &eop), eop.lod_s);
    let (s, c) = gmst.sin_cos();
    let r3 = Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
    let r_pef = r3 * r_teme;
    let v_pef = r3 * v_teme - Vector3::new(0.0, 0.0, gmst_rate).cross(&r_pef);
    // PEF → ITRF: Wᵀ = R1(−y_p) R2(−x_p) (s′ = 0, Vallado 2006); SOFA pom00(xp, yp, 0).
    let w_t = Matrix3::from_fn(|i, j| sofars::pnp::pom00(eop.xp_rad, eop.yp_rad, 0.0)[i][j]);
    let r_itrf = w_t * r_pef;
    let v_itrf = w_t * v_pef;
    earth
        .frame_direct(epoch)
        .pv_gcrf_from_itrf(&r_itrf, &v_itrf)
}

#[cfg(test)]
mod tests {
    use super::*;

    const L1: &str = "1 43132U 18004X   18084.90518637  .00001736  00000-0  78164-4 0  9993";
    const L2: &str = "2 43132 097.5436 147.3314 0010912 038.1742 322.0265 15.22402283011045";

    #[test]
    fn parses_picsat() {
        let t = Tle::parse(L1, L2).expect("valid TLE");
        let e = t.elements();
        assert_eq!(e.norad_id, "43132");
        assert!((e.bstar - 7.8164e-5).abs() < 1e-15);
        assert!((e.eccentricity - 0.0010912).abs() < 1e-15);
        assert!((e.mean_motion_rev_per_day - 15.22402283).abs() < 1e-12);
        // 2018-03-25T21:43:28.102368 UTC (day 84.90518637).
        let expect = Epoch::from_gregorian_utc(2018, 3, 25, 21, 43, 28, 102_368_000);
        assert!((t.epoch() - expect).abs() < Duration::from_microseconds(1.0));
    }

    fn with_char(s: &str, col: usize, c: char) -> String {
        let mut b: Vec<char> = s.chars().collect();
        b[col - 1] = c;
        b.into_iter().collect()
    }

    /// Recompute the checksum so that a field error (not the checksum) is reported.
    fn fix_checksum(s: &str) -> String {
        let sum: u32 = s.as_bytes()[..68]
            .iter()
            .map(|&c| match c {
                b'0'..=b'9' => u32::from(c - b'0'),
                b'-' => 1,
                _ => 0,
            })
            .sum();
        with_char(s, 69, char::from(b'0' + (sum % 10) as u8))
    }

    #[test]
    fn malformed_tles_name_line_and_column() {
        // Checksum.
        let bad = with_char(L2, 69, '4');
        let err = Tle::parse(L1, &bad).expect_err("checksum");
        assert_eq!(
            err,
            TleError::Checksum {
                line: 2,
                expected: 5,
                found: '4'
            }
        );
        assert!(err.to_string().contains("line 2, column 69"));
        // Length.
        let err = Tle::parse(&L1[..60], L2).expect_err("short");
        assert!(matches!(
            err,
            TleError::Length {
                line: 1,
                length: 60,
                column: 61
            }
        ));
        // Field format: a letter in the inclination (line 2, columns 9-16).
        let bad = fix_checksum(&with_char(L2, 12, 'x'));
        let err = Tle::parse(L1, &bad).expect_err("field");
        match &err {
            TleError::Field {
                line,
                first_col,
                last_col,
                ..
            } => assert_eq!((*line, *first_col, *last_col), (2, 9, 16)),
            e => panic!("{e:?}"),
        }
        assert!(
            err.to_string()
                .contains("line 2, columns 9-16 (inclination)"),
            "{err}"
        );
        // B* exponent garbled (line 1, columns 54-61).
        let bad = fix_checksum(&with_char(L1, 60, 'x'));
        let err = Tle::parse(&bad, L2).expect_err("bstar");
        assert!(err.to_string().contains("line 1, columns 54-61"), "{err}");
        // Separator column.
        let bad = fix_checksum(&with_char(L1, 33, '7'));
        let err = Tle::parse(&bad, L2).expect_err("separator");
        assert!(err.to_string().contains("line 1, columns 33-33"), "{err}");
        // Satellite numbers differ.
        let bad = fix_checksum(&with_char(L2, 7, '3'));
        let err = Tle::parse(L1, &bad).expect_err("satnum");
        assert!(err.to_string().contains("line 2, columns 3-7"), "{err}");
        // Swapped lines.
        let err = Tle::parse(L2, L1).expect_err("order");
        assert!(err.to_string().contains("line 1, columns 1-1"), "{err}");
        // Inclination out of range.
        let bad = fix_checksum(&L2.replace("097.5436", "197.5436"));
        let err = Tle::parse(L1, &bad).expect_err("range");
        assert!(err.to_string().contains("out of range"), "{err}");
        // Day of year 367.
        let bad = fix_checksum(&L1.replace("18084.9", "18367.9"));
        let err = Tle::parse(&bad, L2).expect_err("doy");
        assert!(err.to_string().contains("line 1, columns 21-32"), "{err}");
        // Non-ASCII.
        let bad = L1.replacen('U', "Ü", 1);
        let err = Tle::parse(&bad, L2).expect_err("utf8");
        assert!(err.to_string().contains("line 1, columns 8-8"), "{err}");
    }

    #[test]
    fn explicit_plus_signs_accepted() {
        // The TLE as published had '+' signs (they count 0 in the checksum, like blanks).
        let l1 = "1 43132U 18004X   18084.90518637 +.00001736 +00000-0 +78164-4 0  9993";
        let a = Tle::parse(l1, L2).expect("valid TLE");
        let b = Tle::parse(L1, L2).expect("valid TLE");
        assert_eq!(a.elements(), b.elements());
    }

    #[test]
    fn trailing_whitespace_and_crlf_accepted() {
        let l1 = format!("{L1}  \r\n");
        assert!(Tle::parse(&l1, L2).is_ok());
    }
}
