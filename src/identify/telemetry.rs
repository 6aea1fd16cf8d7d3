//! Telemetry input of `adcs-hil identify`: a CSV of gyro time series with, where present, the
//! magnetometer, the star tracker, the magnetorquer dipoles and the wheel speeds, and an optional
//! mode column. The recorder's `devices.csv` (`crate::record`) is read with the default column
//! names; other formats name their columns ([`Columns`]). Every sensor value is rotated into
//! the spacecraft frame S with the sensor's `mount_q_sensor_s` (`v_s = q_sensor_s⁻¹ v_sensor`).
//!
//! Rows whose gyro sample is not fresh (the row repeats the previous sample) are dropped; rows
//! whose gyro sample is invalid are kept as breaks (no stretch crosses them). A cell that does
//! not parse, a missing cell, a non-finite gyro value or a time that does not increase is an
//! error naming the file, the line and the column.

use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

/// Column names. `None` for an optional group: not read. The defaults are `devices.csv`'s.
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// Measurement time, s since the scenario epoch.
    pub time: String,
    pub gyro: [String; 3],
    /// 1/0 validity of the gyro sample (optional).
    pub gyro_valid: Option<String>,
    /// 1/0 freshness (a new sample in this row; optional).
    pub gyro_fresh: Option<String>,
    pub mag: Option<[String; 3]>,
    pub mag_valid: Option<String>,
    /// The magnetometer reading's own measurement time, s (optional: without it, the row's).
    pub mag_time: Option<String>,
    /// Scalar-first quaternion GCRF → star-tracker frame.
    pub st_q: Option<[String; 4]>,
    pub st_valid: Option<String>,
    /// The star-tracker solution's own (exposure) time, s (optional: without it, the row's).
    pub st_time: Option<String>,
    /// Magnetorquer commands (or actual dipoles), A·m², per rod. The default is the
    /// commands: an undriven rod's remanence keeps its actual dipole off zero.
    pub mtq: Option<[String; 3]>,
    /// Wheel speeds, rad/s.
    pub wheels: Option<[String; 3]>,
    /// A mode flag column (any text); with it, [`Telemetry::mode`] holds each row's value.
    pub mode: Option<String>,
}

fn s3(p: &str, names: [&str; 3]) -> [String; 3] {
    names.map(|n| format!("{p}{n}"))
}

impl Default for Columns {
    fn default() -> Self {
        Columns {
            time: "g1_t_meas_s".into(),
            gyro: s3("g1_", ["wx_radps", "wy_radps", "wz_radps"]),
            gyro_valid: Some("g1_valid".into()),
            gyro_fresh: Some("g1_fresh".into()),
            mag: Some(s3("mag_", ["bx_t", "by_t", "bz_t"])),
            mag_valid: Some("mag_valid".into()),
            mag_time: Some("mag_t_meas_s".into()),
            st_q: Some(["st_q0", "st_q1", "st_q2", "st_q3"].map(String::from)),
            st_valid: Some("st_valid".into()),
            st_time: Some("st_t_meas_s".into()),
            mtq: Some(s3("mtq_", ["x_cmd_am2", "y_cmd_am2", "z_cmd_am2"])),
            wheels: Some(s3(
                "rw_",
                [
                    "x_speed_meas_radps",
                    "y_speed_meas_radps",
                    "z_speed_meas_radps",
                ],
            )),
            mode: None,
        }
    }
}

impl Columns {
    /// Sets one column from `KEY=NAME` (keys: time, gyro_x/y/z, gyro_valid, gyro_fresh,
    /// mag_x/y/z, mag_valid, mag_time, st_q0..3, st_valid, st_time, mtq_x/y/z, rw_x/y/z, mode).
    /// An empty NAME drops an optional column (and its group).
    pub fn set(&mut self, spec: &str) -> Result<(), String> {
        let (k, v) = spec
            .split_once('=')
            .ok_or_else(|| format!("column `{spec}`: expected KEY=NAME"))?;
        let v = v.trim().to_string();
        let opt = |v: &String| (!v.is_empty()).then(|| v.clone());
        let axis = |k: &str, p: &str| -> Option<usize> {
            let s = k.strip_prefix(p)?;
            ["x", "y", "z"].iter().position(|a| *a == s)
        };
        let group = |g: &mut Option<[String; 3]>, i: usize, v: &String| {
            if v.is_empty() {
                *g = None;
            } else {
                g.get_or_insert_with(|| [String::new(), String::new(), String::new()])[i] =
                    v.clone();
            }
        };
        match k.trim() {
            "time" => self.time = v,
            "gyro_valid" => self.gyro_valid = opt(&v),
            "gyro_fresh" => self.gyro_fresh = opt(&v),
            "mag_valid" => self.mag_valid = opt(&v),
            "st_valid" => self.st_valid = opt(&v),
            "mag_time" => self.mag_time = opt(&v),
            "st_time" => self.st_time = opt(&v),
            "mode" => self.mode = opt(&v),
            k => {
                if let Some(i) = axis(k, "gyro_") {
                    self.gyro[i] = v;
                } else if let Some(i) = axis(k, "mag_") {
                    group(&mut self.mag, i, &v);
                } else if let Some(i) = axis(k, "mtq_") {
                    group(&mut self.mtq, i, &v);
                } else if let Some(i) = axis(k, "rw_") {
                    group(&mut self.wheels, i, &v);
                } else if let Some(i) = k
                    .strip_prefix("st_q")
                    .and_then(|s| s.parse::<usize>().ok())
                    .filter(|i| *i < 4)
                {
                    if v.is_empty() {
                        self.st_q = None;
                    } else {
                        self.st_q.get_or_insert_with(Default::default)[i] = v;
                    }
                } else {
                    return Err(format!(
                        "column key `{k}`: expected time, gyro_x/y/z, gyro_valid, gyro_fresh, \
                         mag_x/y/z, mag_valid, mag_time, st_q0..3, st_valid, st_time, \
                         mtq_x/y/z, rw_x/y/z or mode"
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Sensor mounts: `q_sensor_s` of each sensor (scalar first), from the scenario config.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mounts {
    pub gyro: UnitQuaternion<f64>,
    pub mag: UnitQuaternion<f64>,
    pub st: UnitQuaternion<f64>,
}

impl Mounts {
    pub fn from_config(c: &crate::config::Config) -> Self {
        let q = crate::devices::unit_quaternion_wxyz;
        Mounts {
            gyro: q(&c.devices.gyro1.mount_q_sensor_s),
            mag: q(&c.devices.magnetometer.mount_q_sensor_s),
            st: q(&c.devices.star_tracker.mount_q_sensor_s),
        }
    }
}

/// The telemetry, one entry per fresh gyro sample, in S.
#[derive(Debug, Clone, Default)]
pub struct Telemetry {
    /// Measurement times, s since the scenario epoch (strictly increasing).
    pub t_s: Vec<f64>,
    /// Gyro rate in S, rad/s.
    pub omega_s_radps: Vec<Vector3<f64>>,
    pub gyro_valid: Vec<bool>,
    /// Magnetometer field in S, T (`None` where absent or invalid).
    pub b_s_t: Option<Vec<Option<Vector3<f64>>>>,
    /// Attitude GCRF → S from the star tracker (`None` where absent or invalid), at its own
    /// time [`Telemetry::st_t_s`].
    pub q_s_i: Option<Vec<Option<UnitQuaternion<f64>>>>,
    /// The star-tracker solution's time, s (with a time column; else the row's time).
    pub st_t_s: Option<Vec<f64>>,
    /// Magnetorquer dipoles, A·m².
    pub mtq_am2: Option<Vec<[f64; 3]>>,
    /// Wheel speeds, rad/s.
    pub wheel_radps: Option<Vec<[f64; 3]>>,
    pub mode: Option<Vec<String>>,
    /// The CSV line of each entry (1 = the header).
    pub line: Vec<usize>,
}

/// A bad input file: the message names the file, the line and the column.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum TelemetryError {
    #[error("{file}: {message}")]
    File { file: String, message: String },
    #[error("{file}:{line}: column `{column}`: {message}")]
    Cell {
        file: String,
        line: usize,
        column: String,
        message: String,
    },
    #[error("{file}:{line}: {message}")]
    Row {
        file: String,
        line: usize,
        message: String,
    },
}

struct Reader<'a> {
    file: &'a str,
    header: Vec<&'a str>,
}

impl<'a> Reader<'a> {
    fn index(&self, name: &str) -> Result<usize, TelemetryError> {
        self.header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| TelemetryError::File {
                file: self.file.into(),
                message: format!(
                    "no column `{name}` in the header (set it with --column KEY=NAME; the \
                     header has {} columns, starting `{}`)",
                    self.header.len(),
                    self.header
                        .iter()
                        .take(4)
                        .copied()
                        .collect::<Vec<_>>()
                        .join(",")
                ),
            })
    }

    fn opt_index(&self, name: &Option<String>) -> Result<Option<usize>, TelemetryError> {
        name.as_deref().map(|n| self.index(n)).transpose()
    }

    /// An optional group: read if every column exists; absent if none does; an error if only
    /// some do, or if the names were set explicitly (`explicit`) and one is missing.
    fn group<const N: usize>(
        &self,
        names: &Option<[String; N]>,
        explicit: bool,
    ) -> Result<Option<[usize; N]>, TelemetryError> {
        let Some(names) = names else { return Ok(None) };
        let found: Vec<Option<usize>> = names
            .iter()
            .map(|n| self.header.iter().position(|h| h.trim() == n))
            .collect();
        if found.iter().all(Option::is_none) && !explicit {
            return Ok(None);
        }
        let mut out = [0; N];
        for (o, (f, n)) in out.iter_mut().zip(found.iter().zip(names)) {
            *o = match f {
                Some(i) => *i,
                None => return Err(self.index(n).unwrap_err()),
            };
        }
        Ok(Some(out))
    }
}

fn cell_f64(
    file: &str,
    line: usize,
    column: &str,
    cells: &[&str],
    i: usize,
) -> Result<f64, TelemetryError> {
    let err = |message: String| TelemetryError::Cell {
        file: file.into(),
        line,
        column: column.into(),
        message,
    };
    let c = cells
        .get(i)
        .ok_or_else(|| err(format!("missing cell (the row has {} cells)", cells.len())))?
        .trim();
    if c.is_empty() {
        return Err(err("empty cell".into()));
    }
    c.parse::<f64>()
        .map_err(|_| err(format!("`{}` is not a number", crate::record::escaped(c))))
}

fn flag(
    file: &str,
    line: usize,
    column: &str,
    cells: &[&str],
    i: usize,
) -> Result<bool, TelemetryError> {
    let v = cell_f64(file, line, column, cells, i)?;
    if v == 0.0 || v == 1.0 {
        Ok(v == 1.0)
    } else {
        Err(TelemetryError::Cell {
            file: file.into(),
            line,
            column: column.into(),
            message: format!("a flag must be 0 or 1, got {v}"),
        })
    }
}

impl Telemetry {
    /// Reads `path` with `cols` (explicit: the names were given by the user, so a missing
    /// optional column is an error rather than "absent").
    pub fn read(
        path: &Path,
        cols: &Columns,
        explicit: bool,
        mounts: &Mounts,
    ) -> Result<Self, TelemetryError> {
        let file = crate::record::shown(path);
        let text = std::fs::read_to_string(path).map_err(|e| TelemetryError::File {
            file: file.clone(),
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(
            without_torn_row(&text, &file),
            &file,
            cols,
            explicit,
            mounts,
        )
    }

    /// As [`Telemetry::read`] from the text of a file named `file` (taken as it is).
    pub fn parse(
        text: &str,
        file: &str,
        cols: &Columns,
        explicit: bool,
        mounts: &Mounts,
    ) -> Result<Self, TelemetryError> {
        let mut lines = text.lines().enumerate();
        let (_, header) = lines.next().ok_or_else(|| TelemetryError::File {
            file: file.into(),
            message: "empty file (no header)".into(),
        })?;
        let r = Reader {
            file,
            header: header.split(',').collect(),
        };
        let i_t = r.index(&cols.time)?;
        let i_g = [
            r.index(&cols.gyro[0])?,
            r.index(&cols.gyro[1])?,
            r.index(&cols.gyro[2])?,
        ];
        let i_gv =
            r.opt_index(&cols.gyro_valid)
                .or_else(|e| if explicit { Err(e) } else { Ok(None) })?;
        let i_gf =
            r.opt_index(&cols.gyro_fresh)
                .or_else(|e| if explicit { Err(e) } else { Ok(None) })?;
        let i_mag = r.group(&cols.mag, explicit)?;
        let i_mv = if i_mag.is_some() {
            r.opt_index(&cols.mag_valid).ok().flatten()
        } else {
            None
        };
        let i_st = r.group(&cols.st_q, explicit)?;
        let i_sv = if i_st.is_some() {
            r.opt_index(&cols.st_valid).ok().flatten()
        } else {
            None
        };
        // The sensors' own times: optional unless named explicitly with their group.
        let own_time = |group: bool, name: &Option<String>| {
            if group {
                r.opt_index(name)
                    .or_else(|e| if explicit { Err(e) } else { Ok(None) })
            } else {
                Ok(None)
            }
        };
        let i_mt = own_time(i_mag.is_some(), &cols.mag_time)?;
        let i_stt = own_time(i_st.is_some(), &cols.st_time)?;
        let i_mtq = r.group(&cols.mtq, explicit)?;
        let i_rw = r.group(&cols.wheels, explicit)?;
        let i_mode = r.opt_index(&cols.mode)?;

        let mut tm = Telemetry {
            b_s_t: i_mag.map(|_| Vec::new()),
            q_s_i: i_st.map(|_| Vec::new()),
            st_t_s: i_stt.map(|_| Vec::new()),
            mtq_am2: i_mtq.map(|_| Vec::new()),
            wheel_radps: i_rw.map(|_| Vec::new()),
            mode: i_mode.map(|_| Vec::new()),
            ..Default::default()
        };
        let (q_g, q_m, q_st) = (mounts.gyro.inverse(), mounts.mag.inverse(), mounts.st);
        for (k, row) in lines {
            let line = k + 1;
            if row.trim().is_empty() {
                continue;
            }
            let cells: Vec<&str> = row.split(',').collect();
            if cells.len() != r.header.len() {
                return Err(TelemetryError::Row {
                    file: file.into(),
                    line,
                    message: format!(
                        "{} cells, the header has {} (a truncated or malformed row)",
                        cells.len(),
                        r.header.len()
                    ),
                });
            }
            let f = |name: &str, i: usize| cell_f64(file, line, name, &cells, i);
            if let Some(i) = i_gf {
                if !flag(
                    file,
                    line,
                    cols.gyro_fresh.as_deref().unwrap_or(""),
                    &cells,
                    i,
                )? {
                    continue;
                }
            }
            let t = f(&cols.time, i_t)?;
            if !t.is_finite() {
                return Err(TelemetryError::Cell {
                    file: file.into(),
                    line,
                    column: cols.time.clone(),
                    message: format!("time must be finite, got {t}"),
                });
            }
            if let Some(&prev) = tm.t_s.last() {
                if t <= prev {
                    return Err(TelemetryError::Cell {
                        file: file.into(),
                        line,
                        column: cols.time.clone(),
                        message: format!(
                            "time {t} s does not increase (previous sample at {prev} s, line {})",
                            tm.line.last().copied().unwrap_or(0)
                        ),
                    });
                }
            }
            let valid = match i_gv {
                Some(i) => flag(
                    file,
                    line,
                    cols.gyro_valid.as_deref().unwrap_or(""),
                    &cells,
                    i,
                )?,
                None => true,
            };
            let mut w = [0.0; 3];
            for a in 0..3 {
                w[a] = f(&cols.gyro[a], i_g[a])?;
                if valid && !w[a].is_finite() {
                    return Err(TelemetryError::Cell {
                        file: file.into(),
                        line,
                        column: cols.gyro[a].clone(),
                        message: format!("a valid gyro sample must be finite, got {}", w[a]),
                    });
                }
            }
            tm.t_s.push(t);
            tm.omega_s_radps.push(q_g * Vector3::from(w));
            tm.gyro_valid.push(valid);
            tm.line.push(line);
            if let (Some(ix), Some(v)) = (i_mag, tm.b_s_t.as_mut()) {
                let names = cols.mag.as_ref().expect("group read");
                let ok = match i_mv {
                    Some(i) => flag(
                        file,
                        line,
                        cols.mag_valid.as_deref().unwrap_or(""),
                        &cells,
                        i,
                    )?,
                    None => true,
                };
                let b = Vector3::new(
                    f(&names[0], ix[0])?,
                    f(&names[1], ix[1])?,
                    f(&names[2], ix[2])?,
                );
                let mut b_s = q_m * b;
                let mut fresh = true;
                if let Some(i) = i_mt {
                    // The field a reading of age dt (≤ 1 s) ago, turned to the row's time on
                    // the row's (raw) gyro rate: B_S(t) = exp(−ω dt) B_S(t − dt) (eq. A9 with
                    // B fixed in GCRF over dt; the bias, ~1e-3 rad/s, errs by ~1e-4 rad). An
                    // older reading counts as absent (the environment's IGRF stands in).
                    let t_m = f(cols.mag_time.as_deref().unwrap_or(""), i)?;
                    let dt = t - t_m;
                    let w = tm
                        .omega_s_radps
                        .last()
                        .copied()
                        .unwrap_or_else(Vector3::zeros);
                    fresh = dt.is_finite() && dt.abs() <= 1.0 && w.iter().all(|x| x.is_finite());
                    if ok && fresh {
                        b_s = UnitQuaternion::from_scaled_axis(-w * dt) * b_s;
                    }
                }
                v.push((ok && fresh && b.iter().all(|x| x.is_finite())).then_some(b_s));
            }
            if let (Some(ix), Some(v)) = (i_st, tm.q_s_i.as_mut()) {
                let names = cols.st_q.as_ref().expect("group read");
                let ok = match i_sv {
                    Some(i) => flag(
                        file,
                        line,
                        cols.st_valid.as_deref().unwrap_or(""),
                        &cells,
                        i,
                    )?,
                    None => true,
                };
                let mut q = [0.0; 4];
                for j in 0..4 {
                    q[j] = f(&names[j], ix[j])?;
                }
                // q_s_i = q_st_s⁻¹ ⊗ q_st_i.
                v.push(
                    ok.then(|| crate::frames::quat_from_wire(q))
                        .flatten()
                        .map(|q_st_i| q_st.inverse() * q_st_i),
                );
                if let (Some(i), Some(ts)) = (i_stt, tm.st_t_s.as_mut()) {
                    let t_st = f(cols.st_time.as_deref().unwrap_or(""), i)?;
                    ts.push(t_st);
                }
            }
            if let (Some(ix), Some(v)) = (i_mtq, tm.mtq_am2.as_mut()) {
                let names = cols.mtq.as_ref().expect("group read");
                v.push([
                    f(&names[0], ix[0])?,
                    f(&names[1], ix[1])?,
                    f(&names[2], ix[2])?,
                ]);
            }
            if let (Some(ix), Some(v)) = (i_rw, tm.wheel_radps.as_mut()) {
                let names = cols.wheels.as_ref().expect("group read");
                v.push([
                    f(&names[0], ix[0])?,
                    f(&names[1], ix[1])?,
                    f(&names[2], ix[2])?,
                ]);
            }
            if let (Some(i), Some(v)) = (i_mode, tm.mode.as_mut()) {
                v.push(cells[i].trim().to_string());
            }
        }
        if tm.t_s.is_empty() {
            return Err(TelemetryError::File {
                file: file.into(),
                message: "no data rows".into(),
            });
        }
        Ok(tm)
    }

    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// `text` without a last line the recorder's `kill -9` tore (`crate::record::whole_rows`): one
/// with no newline and fewer fields than the header, dropped with a warning. A last line that
/// is only missing its newline (another tool's file) is kept.
fn without_torn_row<'a>(text: &'a str, file: &str) -> &'a str {
    let (whole, torn) = crate::record::whole_rows(text);
    let fields = |l: &str| l.split(',').count();
    let header = whole.lines().next().map_or(0, fields);
    if torn.is_empty() || whole.is_empty() || fields(torn) >= header {
        return text;
    }
    tracing::warn!(
        "{file}:{}: the last row is cut (the recorder was killed while writing it); dropped",
        whole.lines().count() + 1
    );
    whole
}

#[cfg(test)]
mod tests {
    use super::without_torn_row;

    #[test]
    fn a_torn_last_row_is_dropped_and_a_whole_one_without_newline_kept() {
        assert_eq!(without_torn_row("t,a,b\n1,2,3\n4,5", "f"), "t,a,b\n1,2,3\n");
        assert_eq!(
            without_torn_row("t,a,b\n1,2,3\n4,5,6", "f"),
            "t,a,b\n1,2,3\n4,5,6"
        );
        assert_eq!(without_torn_row("t,a,b\n1,2,3\n", "f"), "t,a,b\n1,2,3\n");
    }
}
