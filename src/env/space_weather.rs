//! Space weather for NRLMSISE-00: solar flux F10.7 and geomagnetic ap, either constant (from the
//! configuration) or read from a CelesTrak `SW-All.csv` file (format:
//! <https://celestrak.org/SpaceData/>, one row per UTC day).
//!
//! At an epoch the model needs ([`SpaceWeatherIndices`]):
//! - **F10.7 of the previous day**: column `F10.7_OBS` of the UTC day before the epoch's day.
//!   The *observed* flux (at the Earth's actual distance), not `F10.7_ADJ` (scaled to 1 AU):
//!   NRLMSISE-00 was fitted to observed values (NRL's GTD7 notes: "F107 and F107A values used to
//!   generate the model correspond to the 10.7 cm radio flux at the actual distance of the Earth
//!   from the Sun rather than the radio flux at 1 AU").
//! - **81-day mean**: column `F10.7_OBS_CENTER81` of the epoch's day, the mean of the observed flux
//!   over the 81 days centred on it (the model wants it "centered on day DDD").
//! - **ap array**: `[0]` the daily Ap (`AP_AVG` of the epoch's day); `[1..=4]` the 3-h ap
//!   (`AP1`..`AP8`) of the interval containing the epoch and of the three before it; `[5]` the mean
//!   of the eight 3-h values 12 to 33 h before, `[6]` the mean of the eight 36 to 57 h before.
//!   Building it needs the epoch's day and the three days before.
//!
//! A file row whose eight ap fields are all empty is a monthly prediction (`PRM`) and is skipped;
//! daily predictions (`PRD`) are used as given. An epoch whose needed days are missing (before
//! the file, after its last daily row, or in a gap of missing dates) is a
//! [`SpaceWeatherError`], never a NaN or a silent fallback. Queries are allocation-free (they run
//! at the orbit rate in the step thread); reading the file is not.

use std::path::{Path, PathBuf};

use hifitime::Epoch;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The space-weather inputs of NRLMSISE-00 at one epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceWeatherIndices {
    /// Observed F10.7 of the previous day, sfu (10⁻²² W m⁻² Hz⁻¹).
    pub f107_sfu: f64,
    /// 81-day centred mean of the observed F10.7, sfu.
    pub f107a_sfu: f64,
    /// NRLMSISE-00 ap array: daily Ap, 3-h ap now, −3 h, −6 h, −9 h, mean of −12…−33 h, mean of
    /// −36…−57 h.
    pub ap: [f64; 7],
}

/// Space-weather errors: reading a file (with its line and column) or a query the file cannot
/// answer.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SpaceWeatherError {
    /// I/O error reading the file.
    #[error("cannot read space-weather file {path}: {message}")]
    Io {
        /// the file
        path: PathBuf,
        /// the OS error
        message: String,
    },
    /// The file has no header line or no daily rows.
    #[error("space-weather file has no {0}")]
    Empty(&'static str),
    /// A required column is missing from the header.
    #[error("space-weather file header lacks column {0}")]
    MissingColumn(&'static str),
    /// A field could not be read.
    #[error("space-weather file line {line}, column {column}: {message}")]
    Parse {
        /// 1-based line number
        line: usize,
        /// column name
        column: &'static str,
        /// what is wrong
        message: String,
    },
    /// Dates must increase strictly.
    #[error("space-weather file line {line}: date {date} is not after the previous row's date")]
    NotIncreasing {
        /// 1-based line number
        line: usize,
        /// the date as written
        date: String,
    },
    /// The epoch needs a day before the file's first daily row.
    #[error("space weather needed for {needed} but the file starts on {first}")]
    BeforeFile {
        /// the first day needed (ISO date)
        needed: String,
        /// first daily row of the file
        first: String,
    },
    /// The epoch needs a day after the file's last daily row.
    #[error("space weather needed for {needed} but the file's daily rows end on {last}")]
    AfterFile {
        /// the day needed (ISO date)
        needed: String,
        /// last daily row of the file
        last: String,
    },
    /// The epoch needs a day that is missing inside the file (a gap).
    #[error("space weather needed for {needed}, a day missing from the file (gap)")]
    MissingDay {
        /// the missing day (ISO date)
        needed: String,
    },
    /// Configuration with no usable source (e.g. `source = "celestrak_csv"` without `file`).
    #[error("space-weather configuration: {0}")]
    Config(String),
}

/// One daily row of the file.
#[derive(Debug, Clone, Copy, PartialEq)]
struct DayRecord {
    ap_3h: [f64; 8],
    ap_daily: f64,
    f107_obs_sfu: f64,
    f107_obs_center81_sfu: f64,
}

/// Days from 1970-01-01 of a proleptic-Gregorian civil date (Hinnant's `days_from_civil`).
fn days_from_civil(y: i64, m: u32, d: u32) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = if y >= 0 { y } else { y - 399 } / 400;
    let yoe = y - era * 400;
    let m = i64::from(m);
    let mp = (m + 9) % 12; // March = 0
    let doy = (153 * mp + 2) / 5 + i64::from(d) - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

/// Civil date of a day count from 1970-01-01 (inverse of [`days_from_civil`]).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = if z >= 0 { z } else { z - 146_096 } / 146_097;
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (if m <= 2 { y + 1 } else { y }, m, d)
}

fn iso_date(day: i64) -> String {
    let (y, m, d) = civil_from_days(day);
    format!("{y:04}-{m:02}-{d:02}")
}

/// UTC calendar day (days from 1970-01-01), day of year and seconds of the day of an epoch.
/// A leap second (23:59:60) counts as second 86400 of its day.
pub fn utc_day_doy_seconds(epoch: Epoch) -> (i64, u16, f64) {
    let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian_utc();
    let day = days_from_civil(i64::from(y), u32::from(mo), u32::from(d));
    let doy = (day - days_from_civil(i64::from(y), 1, 1) + 1) as u16;
    let sec = f64::from(h) * 3600.0 + f64::from(mi) * 60.0 + f64::from(s) + f64::from(ns) * 1e-9;
    (day, doy, sec)
}

/// A CelesTrak `SW-All.csv` table of daily space weather.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceWeatherTable {
    /// Day number (from 1970-01-01) of `days[0]`.
    first_day: i64,
    /// One entry per calendar day from `first_day`; `None` where the file has a gap.
    days: Vec<Option<DayRecord>>,
}

/// Column positions found in the header.
struct Columns {
    date: usize,
    ap: [usize; 8],
    ap_avg: usize,
    f107_obs: usize,
    f107_c81: usize,
    width: usize,
}

const AP_NAMES: [&str; 8] = ["AP1", "AP2", "AP3", "AP4", "AP5", "AP6", "AP7", "AP8"];

impl Columns {
    fn from_header(header: &str) -> Result<Self, SpaceWeatherError> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let find = |name: &'static str| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or(SpaceWeatherError::MissingColumn(name))
        };
        let mut ap = [0; 8];
        for (slot, name) in ap.iter_mut().zip(AP_NAMES) {
            *slot = find(name)?;
        }
        Ok(Self {
            date: find("DATE")?,
            ap,
            ap_avg: find("AP_AVG")?,
            f107_obs: find("F10.7_OBS")?,
            f107_c81: find("F10.7_OBS_CENTER81")?,
            width: names.len(),
        })
    }
}

/// Years a space-weather file may date (CelesTrak's file starts in 1957).
const YEARS: std::ops::RangeInclusive<i64> = 1900..=2200;
/// Largest run of missing dates a file may have (more is a typo, not a gap: refused).
const MAX_GAP_DAYS: i64 = 366;
/// Plausible ranges of the file's values, as for the constant configuration.
const F107_RANGE_SFU: (f64, f64) = (0.0, 1000.0);
const AP_RANGE: (f64, f64) = (0.0, 400.0);

fn parse_date(s: &str) -> Option<i64> {
    let mut it = s.trim().splitn(3, '-');
    let y: i64 = it.next()?.parse().ok()?;
    if !YEARS.contains(&y) {
        return None;
    }
    let m: u32 = it.next()?.parse().ok()?;
    let d: u32 = it.next()?.parse().ok()?;
    let dim = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        2 => 28,
        _ => return None,
    };
    if d == 0 || d > dim {
        return None;
    }
    Some(days_from_civil(y, m, d))
}

impl SpaceWeatherTable {
    /// Read a CelesTrak `SW-All.csv` file.
    pub fn from_file(path: &Path) -> Result<Self, SpaceWeatherError> {
        let text = std::fs::read_to_string(path).map_err(|e| SpaceWeatherError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        Self::from_celestrak_csv(&text)
    }

    /// Parse the text of a CelesTrak `SW-All.csv` file. Columns are found by header name.
    pub fn from_celestrak_csv(text: &str) -> Result<Self, SpaceWeatherError> {
        let mut lines = text.lines().enumerate();
        let cols = loop {
            match lines.next() {
                None => return Err(SpaceWeatherError::Empty("header line")),
                Some((_, l)) if l.trim().is_empty() => continue,
                Some((_, l)) => break Columns::from_header(l)?,
            }
        };
        let mut first_day: Option<i64> = None;
        let mut days: Vec<Option<DayRecord>> = Vec::new();
        let mut last_row_day: Option<i64> = None;
        for (i, line) in lines {
            let line_no = i + 1;
            if line.trim().is_empty() {
                continue;
            }
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() < cols.width {
                return Err(SpaceWeatherError::Parse {
                    line: line_no,
                    column: "(row)",
                    message: format!("{} fields, header has {}", fields.len(), cols.width),
                });
            }
            let date_str = fields[cols.date];
            let day = parse_date(date_str).ok_or_else(|| SpaceWeatherError::Parse {
                line: line_no,
                column: "DATE",
                message: format!(
                    "{date_str:?} is not a YYYY-MM-DD date in {}..={}",
                    YEARS.start(),
                    YEARS.end()
                ),
            })?;
            if last_row_day.is_some_and(|prev| day <= prev) {
                return Err(SpaceWeatherError::NotIncreasing {
                    line: line_no,
                    date: date_str.to_string(),
                });
            }
            last_row_day = Some(day);
            // monthly predictions carry no ap: skip them
            if cols.ap.iter().all(|&c| fields[c].is_empty()) {
                continue;
            }
            let num = |c: usize,
                       name: &'static str,
                       (lo, hi): (f64, f64)|
             -> Result<f64, SpaceWeatherError> {
                let f = fields[c];
                match f.parse::<f64>() {
                    Ok(v) if v.is_finite() && (lo..=hi).contains(&v) => Ok(v),
                    _ => Err(SpaceWeatherError::Parse {
                        line: line_no,
                        column: name,
                        message: format!("{f:?} is not a number in [{lo}, {hi}]"),
                    }),
                }
            };
            let mut ap_3h = [0.0; 8];
            for (k, slot) in ap_3h.iter_mut().enumerate() {
                *slot = num(cols.ap[k], AP_NAMES[k], AP_RANGE)?;
            }
            let rec = DayRecord {
                ap_3h,
                ap_daily: num(cols.ap_avg, "AP_AVG", AP_RANGE)?,
                f107_obs_sfu: num(cols.f107_obs, "F10.7_OBS", F107_RANGE_SFU)?,
                f107_obs_center81_sfu: num(cols.f107_c81, "F10.7_OBS_CENTER81", F107_RANGE_SFU)?,
            };
            let first = *first_day.get_or_insert(day);
            if let Some(prev) = first.checked_add(days.len() as i64) {
                if day - prev > MAX_GAP_DAYS {
                    return Err(SpaceWeatherError::Parse {
                        line: line_no,
                        column: "DATE",
                        message: format!(
                            "{date_str} comes after {} missing days (at most {MAX_GAP_DAYS})",
                            day - prev
                        ),
                    });
                }
            }
            let idx = (day - first) as usize;
            if idx > days.len() {
                days.resize(idx, None); // a gap of missing dates
            }
            days.push(Some(rec));
        }
        match first_day {
            None => Err(SpaceWeatherError::Empty("daily rows")),
            Some(first_day) => Ok(Self { first_day, days }),
        }
    }

    /// First daily row, ISO date.
    pub fn first_date(&self) -> String {
        iso_date(self.first_day)
    }

    /// Last daily row, ISO date.
    pub fn last_date(&self) -> String {
        iso_date(self.first_day + self.days.len() as i64 - 1)
    }

    fn day(&self, day: i64) -> Result<&DayRecord, SpaceWeatherError> {
        if day < self.first_day {
            return Err(SpaceWeatherError::BeforeFile {
                needed: iso_date(day),
                first: self.first_date(),
            });
        }
        match self.days.get((day - self.first_day) as usize) {
            None => Err(SpaceWeatherError::AfterFile {
                needed: iso_date(day),
                last: self.last_date(),
            }),
            Some(None) => Err(SpaceWeatherError::MissingDay {
                needed: iso_date(day),
            }),
            Some(Some(r)) => Ok(r),
        }
    }

    /// 3-h ap of global slot `g` (= day × 8 + interval).
    fn ap_slot(&self, g: i64) -> Result<f64, SpaceWeatherError> {
        let day = g.div_euclid(8);
        Ok(self.day(day)?.ap_3h[g.rem_euclid(8) as usize])
    }

    /// NRLMSISE-00 inputs at a UTC epoch (see the module docs). Allocation-free on success.
    pub fn indices_at(&self, epoch: Epoch) -> Result<SpaceWeatherIndices, SpaceWeatherError> {
        let (day, _, sec) = utc_day_doy_seconds(epoch);
        self.indices_at_day(day, sec)
    }

    fn indices_at_day(&self, day: i64, sec: f64) -> Result<SpaceWeatherIndices, SpaceWeatherError> {
        // Check the earliest day needed first so the error names the real boundary.
        let slot = ((sec / 10_800.0).floor() as i64).clamp(0, 7); // 23:59:60 stays in slot 7
        let g = day * 8 + slot;
        self.day((g - 19).div_euclid(8))?;
        let today = self.day(day)?;
        let yesterday = self.day(day - 1)?;
        let mut ap = [0.0; 7];
        ap[0] = today.ap_daily;
        for (k, a) in ap[1..5].iter_mut().enumerate() {
            *a = self.ap_slot(g - k as i64)?;
        }
        let mut sum_12_33 = 0.0;
        let mut sum_36_57 = 0.0;
        for k in 0..8 {
            sum_12_33 += self.ap_slot(g - 4 - k)?;
            sum_36_57 += self.ap_slot(g - 12 - k)?;
        }
        ap[5] = sum_12_33 / 8.0;
        ap[6] = sum_36_57 / 8.0;
        Ok(SpaceWeatherIndices {
            f107_sfu: yesterday.f107_obs_sfu,
            f107a_sfu: today.f107_obs_center81_sfu,
            ap,
        })
    }
}

/// Where space weather comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum SpaceWeatherSource {
    /// Constant values from this section.
    #[default]
    Constant,
    /// A CelesTrak `SW-All.csv` file (`file`).
    CelestrakCsv,
}

/// `[atmosphere.space_weather]` configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpaceWeatherConfig {
    /// `"constant"` or `"celestrak_csv"`.
    pub source: SpaceWeatherSource,
    /// Constant observed F10.7 of the previous day, sfu.
    pub f107_sfu: f64,
    /// Constant 81-day centred mean of F10.7, sfu.
    pub f107a_sfu: f64,
    /// Constant daily Ap (index, in units of 2 nT).
    pub ap_daily: f64,
    /// Optional constant 3-h ap history completing the 7-value NRLMSISE-00 ap array
    /// `[ap_daily, ap_history...]`: 3-h ap now, −3 h, −6 h, −9 h, mean of −12…−33 h, mean of
    /// −36…−57 h. When absent, every element is `ap_daily`.
    pub ap_history: Option<[f64; 6]>,
    /// CelesTrak `SW-All.csv` path (relative paths are resolved against the config file's
    /// directory by the loader) for `source = "celestrak_csv"`.
    pub file: Option<PathBuf>,
}

impl Default for SpaceWeatherConfig {
    /// PicSat era: PicSat flew from 2018-01-12 to 2018-03-20 (end of mission), near solar
    /// minimum. Means over those 68 days of CelesTrak SW-All.csv (observed values): F10.7_OBS
    /// 70.5 sfu, F10.7_OBS_CENTER81 70.5 sfu, AP_AVG 6.8 (median 6) → 70.5, 70.5, 7.
    fn default() -> Self {
        Self {
            source: SpaceWeatherSource::Constant,
            f107_sfu: 70.5,
            f107a_sfu: 70.5,
            ap_daily: 7.0,
            ap_history: None,
            file: None,
        }
    }
}

impl SpaceWeatherConfig {
    /// Check the values; errors are (dotted key path, message) with the section mounted at
    /// `atmosphere.space_weather`.
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        self.validate_at("atmosphere.space_weather", &mut errs);
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }

    /// As [`Self::validate`], with the section at `prefix`, appending to `errs`.
    pub fn validate_at(&self, prefix: &str, errs: &mut Vec<(String, String)>) {
        let mut check = |key: &str, v: f64, lo: f64, hi: f64, what: &str| {
            if !(v.is_finite() && v >= lo && v <= hi) {
                errs.push((
                    format!("{prefix}.{key}"),
                    format!("{v} is outside {lo}..={hi} ({what})"),
                ));
            }
        };
        check("f107_sfu", self.f107_sfu, 0.0, 1000.0, "solar flux, sfu");
        check("f107a_sfu", self.f107a_sfu, 0.0, 1000.0, "solar flux, sfu");
        check("ap_daily", self.ap_daily, 0.0, 400.0, "ap index");
        if let Some(h) = self.ap_history {
            for (i, v) in h.iter().enumerate() {
                check(&format!("ap_history[{i}]"), *v, 0.0, 400.0, "ap index");
            }
        }
        if self.source == SpaceWeatherSource::CelestrakCsv && self.file.is_none() {
            errs.push((
                format!("{prefix}.file"),
                "source = \"celestrak_csv\" needs a file (a CelesTrak SW-All.csv)".to_string(),
            ));
        }
    }

    /// The constant indices of this section (whatever `source` says).
    pub fn constant_indices(&self) -> SpaceWeatherIndices {
        let mut ap = [self.ap_daily; 7];
        if let Some(h) = self.ap_history {
            ap[1..].copy_from_slice(&h);
        }
        SpaceWeatherIndices {
            f107_sfu: self.f107_sfu,
            f107a_sfu: self.f107a_sfu,
            ap,
        }
    }
}

/// Space weather as the plant uses it.
#[derive(Debug, Clone, PartialEq)]
pub enum SpaceWeather {
    /// The same indices at every epoch.
    Constant(SpaceWeatherIndices),
    /// Looked up in a CelesTrak table.
    Table(SpaceWeatherTable),
}

impl SpaceWeather {
    /// Build from the configuration, reading the file if one is configured (relative paths
    /// against `base_dir`). Not for the step thread: it may read a file.
    pub fn from_config(
        cfg: &SpaceWeatherConfig,
        base_dir: &Path,
    ) -> Result<Self, SpaceWeatherError> {
        if let Err(errs) = cfg.validate() {
            let msg = errs
                .iter()
                .map(|(k, m)| format!("{k}: {m}"))
                .collect::<Vec<_>>()
                .join("; ");
            return Err(SpaceWeatherError::Config(msg));
        }
        match cfg.source {
            SpaceWeatherSource::Constant => Ok(Self::Constant(cfg.constant_indices())),
            SpaceWeatherSource::CelestrakCsv => {
                let file = cfg.file.as_ref().ok_or_else(|| {
                    SpaceWeatherError::Config("celestrak_csv source without a file".into())
                })?;
                let path = if file.is_absolute() {
                    file.clone()
                } else {
                    base_dir.join(file)
                };
                Ok(Self::Table(SpaceWeatherTable::from_file(&path)?))
            }
        }
    }

    /// Indices at a UTC epoch. Allocation-free on success.
    pub fn indices_at(&self, epoch: Epoch) -> Result<SpaceWeatherIndices, SpaceWeatherError> {
        match self {
            Self::Constant(i) => Ok(*i),
            Self::Table(t) => t.indices_at(epoch),
        }
    }

    /// Checks that every epoch of `[start, end]` can be answered (no gap, no day outside the
    /// file), so that a scenario is refused when it is built rather than failing mid-run. The
    /// first missing day is the error. Queries every UTC day of the span (each query needs its
    /// day and the three before), so it costs one lookup per day.
    pub fn check_span(&self, start: Epoch, end: Epoch) -> Result<(), SpaceWeatherError> {
        if let Self::Table(t) = self {
            let day = hifitime::Duration::from_days(1.0);
            let mut e = start;
            loop {
                t.indices_at(e)?;
                if e >= end {
                    break;
                }
                e = if e + day < end { e + day } else { end };
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn civil_day_roundtrip() {
        for day in [-800_000_i64, -1, 0, 1, 17_532, 20_000, 2_000_000] {
            let (y, m, d) = civil_from_days(day);
            assert_eq!(days_from_civil(y, m, d), day);
        }
        assert_eq!(days_from_civil(1970, 1, 1), 0);
        assert_eq!(days_from_civil(2018, 1, 22), 17_553);
        assert_eq!(parse_date("2016-02-29"), Some(days_from_civil(2016, 2, 29)));
        assert_eq!(parse_date("2017-02-29"), None);
        assert_eq!(parse_date("2017-13-01"), None);
    }

    #[test]
    fn doy_and_seconds_from_epoch() {
        let e = Epoch::from_gregorian_utc(2016, 12, 31, 23, 30, 15, 500_000_000);
        let (_, doy, sec) = utc_day_doy_seconds(e);
        assert_eq!(doy, 366);
        assert!((sec - (23.0 * 3600.0 + 30.0 * 60.0 + 15.5)).abs() < 1e-9);
    }
}
