//! The recorder of a batch run: CSV files in one directory.
//!
//! - `truth.csv`: the plant truth, every `output.truth_step_s`: `t_s`, GCRF position and
//!   velocity (`x_m … vz_mps`), the attitude `q_a_i` scalar first (`q0…q3`: GCRF → A, the
//!   principal axes), `omega_a` (`wx_radps …`: rate of A in A), the wheel momenta (`h1_nms …`),
//!   then the body attitude in the structural frame `q_s_i = q_a_s⁻¹ ⊗ q_a_i` scalar first
//!   (`qs0…qs3`: GCRF → S, `v_s = q_s_i * v_i`; the sign of the product, not canonicalised) and
//!   the payload boresight in GCRF `q_s_i⁻¹ * boresight_s` (`bore_x,bore_y,bore_z`, a unit
//!   vector; `[payload] boresight_s`), so the pointing error follows from the truth alone
//!   ([`crate::payload::boresight_error_rad`]). [`TRUTH_HEADER`] is the header.
//! - `devices.csv`: what the devices reported and did, every `output.devices_step_s` (SI, each
//!   sensor in its own frame): per sensor its reading, measurement time (`*_t_meas_s`), frame
//!   sequence number, valid and fresh flags and its active faults; per magnetorquer rod the
//!   command, the accepted target and the actual dipole, with the torque m × B in A; per wheel
//!   the command, mode, measured and true speed, net/motor torque; every device's active
//!   faults (`*_faults`, names joined by `|`, empty when none).
//! - `fault_events.csv`: every fault edge, at the step it happened, whatever the row interval
//!   and whatever injected it (schedule, live control channel, a `unit` fault forwarded to each
//!   device): `t_s,device,fault,event` with event `injected` or `cleared`.
//!
//! Every file has its header and only whole rows ([`row_file`]), after an error or a signal;
//! after a `kill -9` inside a write the file may also end in a torn row without its newline,
//! which readers drop ([`row_file::whole_rows`]); a full disk costs at most the rows not yet flushed. The run folder holds only the
//! run's files ([`run_folder`]). Every write error is returned (with the file's path, once),
//! never dropped; [`Recorder::flush`] pushes buffered rows to the files (the caller flushes
//! before reporting an error that stops a run midway, so the rows up to it are kept, and at
//! least every second, so a kill costs at most that) and [`Recorder::finish`] flushes and
//! syncs. Writing happens outside the step (not real-time code).

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::devices::faults::FaultFlags;
use crate::devices::reaction_wheel::{WheelCommand, WheelMode};
use crate::devices::star_tracker::StMode;
use crate::devices::DeviceId;
use crate::dynamics::plant::Truth;
use crate::dynamics::spacecraft::{Spacecraft, SpacecraftError};
use crate::frames::quat_to_wire;
use crate::simulation::{DeviceSample, N_WHEELS};
use crate::time::s_from_ns;
use nalgebra::{UnitQuaternion, Vector3};

pub mod escape;
pub mod row_file;
pub mod run_folder;
pub mod table;

pub use escape::{escaped, shown, Escaped};
use row_file::RowFile;
pub use row_file::{whole_rows, RowBuffer};
pub use run_folder::FolderError;

/// A write to one of the recorder's files failed. The message names the file and the cause
/// once (`writing out/truth.csv: No space left on device (os error 28)`): the I/O error is
/// part of the message, not a separate source.
#[derive(Debug, thiserror::Error)]
#[error("writing {path}: {error}")]
pub struct RecordError {
    pub path: String,
    pub error: std::io::Error,
}

impl RecordError {
    pub fn new(path: &Path, error: std::io::Error) -> Self {
        Self {
            path: shown(path),
            error,
        }
    }
}

/// Why [`Recorder::open_run`] could not start a run.
#[derive(Debug, thiserror::Error)]
pub enum OpenError {
    #[error(transparent)]
    Folder(#[from] FolderError),
    #[error(transparent)]
    Write(#[from] RecordError),
}

/// What [`Recorder::finish`] wrote: (path, data rows) per file.
#[derive(Debug, Clone)]
pub struct RecordSummary {
    pub truth: (PathBuf, u64),
    pub devices: (PathBuf, u64),
    pub fault_events: (PathBuf, u64),
}

/// What a `truth.csv` row needs beside the plant's [`Truth`]: the structural frame and the
/// payload boresight in it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthGeometry {
    /// S → A (`v_a = q_a_s * v_s`, paper eq. A5).
    pub q_a_s: UnitQuaternion<f64>,
    /// The payload boresight in S (unit vector).
    pub boresight_s: Vector3<f64>,
}

impl TruthGeometry {
    /// The geometry of a scenario: `q_a_s` of its spacecraft (as the plant is built,
    /// [`Spacecraft::from_config`]) and its `[payload] boresight_s`, normalised.
    pub fn from_config(c: &crate::config::Config) -> Result<Self, SpacecraftError> {
        Ok(Self {
            q_a_s: Spacecraft::from_config(&c.spacecraft, &c.devices)?.q_a_s,
            boresight_s: c.payload.boresight_s(),
        })
    }
}

/// The `truth.csv` header (the module docs say what each column is).
pub const TRUTH_HEADER: &str = "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q0,q1,q2,q3,\
    wx_radps,wy_radps,wz_radps,h1_nms,h2_nms,h3_nms,qs0,qs1,qs2,qs3,bore_x,bore_y,bore_z";

/// The CSV recorder of one run.
pub struct Recorder {
    geometry: TruthGeometry,
    truth: RowFile,
    devices: RowFile,
    events: RowFile,
    prev_faults: [FaultFlags; 10],
}

/// File names in the output directory.
pub const TRUTH_CSV: &str = "truth.csv";
pub const DEVICES_CSV: &str = "devices.csv";
pub const FAULT_EVENTS_CSV: &str = "fault_events.csv";

/// Short column prefix of each device, in [`DeviceId::DEVICES`] order.
pub(crate) fn prefix(id: DeviceId) -> &'static str {
    match id {
        DeviceId::Gyro1 => "g1",
        DeviceId::Gyro2 => "g2",
        DeviceId::Magnetometer => "mag",
        DeviceId::StarTracker => "st",
        DeviceId::MtqX => "mtq_x",
        DeviceId::MtqY => "mtq_y",
        DeviceId::MtqZ => "mtq_z",
        DeviceId::RwX => "rw_x",
        DeviceId::RwY => "rw_y",
        DeviceId::RwZ => "rw_z",
        DeviceId::Unit => "unit",
    }
}

/// The `devices.csv` header.
pub fn devices_header() -> String {
    let mut h = vec!["t_s".to_string()];
    let sensor = |h: &mut Vec<String>, p: &str, values: &[&str]| {
        for c in ["t_meas_s", "seq", "valid", "fresh"] {
            h.push(format!("{p}_{c}"));
        }
        for v in values {
            h.push(format!("{p}_{v}"));
        }
        h.push(format!("{p}_faults"));
    };
    let w = ["wx_radps", "wy_radps", "wz_radps"];
    sensor(&mut h, prefix(DeviceId::Gyro1), &w);
    sensor(&mut h, prefix(DeviceId::Gyro2), &w);
    sensor(
        &mut h,
        prefix(DeviceId::Magnetometer),
        &["bx_t", "by_t", "bz_t"],
    );
    sensor(
        &mut h,
        prefix(DeviceId::StarTracker),
        &["q0", "q1", "q2", "q3", "mode", "stars", "blocked"],
    );
    for p in [DeviceId::MtqX, DeviceId::MtqY, DeviceId::MtqZ].map(prefix) {
        for c in ["cmd_am2", "target_am2", "dipole_am2", "faults"] {
            h.push(format!("{p}_{c}"));
        }
    }
    for c in ["mtq_tx_a_nm", "mtq_ty_a_nm", "mtq_tz_a_nm"] {
        h.push(c.to_string());
    }
    for p in [DeviceId::RwX, DeviceId::RwY, DeviceId::RwZ].map(prefix) {
        for c in [
            "cmd",
            "cmd_value",
            "mode",
            "speed_meas_radps",
            "speed_true_radps",
            "tau_nm",
            "tau_motor_nm",
            "faults",
        ] {
            h.push(format!("{p}_{c}"));
        }
    }
    h.join(",")
}

/// Fault names joined by `|` (empty when none).
struct Flags(FaultFlags);

impl std::fmt::Display for Flags {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, t) in self.0.tags().enumerate() {
            if i > 0 {
                f.write_str("|")?;
            }
            f.write_str(t.name())?;
        }
        Ok(())
    }
}

fn st_mode(m: StMode) -> &'static str {
    match m {
        StMode::Acquiring => "acquiring",
        StMode::Tracking => "tracking",
    }
}

fn wheel_mode(m: WheelMode) -> &'static str {
    match m {
        WheelMode::Idle => "idle",
        WheelMode::Speed => "speed",
        WheelMode::Acceleration => "acceleration",
        WheelMode::Torque => "torque",
        WheelMode::Off => "off",
        WheelMode::Stuck => "stuck",
        WheelMode::Held => "held",
    }
}

fn wheel_cmd(c: WheelCommand) -> (&'static str, f64) {
    match c {
        WheelCommand::Idle => ("idle", 0.0),
        WheelCommand::Brake => ("brake", 0.0),
        WheelCommand::Speed { radps } => ("speed", radps),
        WheelCommand::Acceleration { radps2 } => ("acceleration", radps2),
        WheelCommand::Torque { nm } => ("torque", nm),
    }
}

impl Recorder {
    /// Prepares the run folder `dir` ([`run_folder::prepare`]: created if needed, refused if
    /// it holds anything but a previous run, which `force` replaces) and creates the files.
    pub fn open_run(dir: &Path, force: bool, geometry: TruthGeometry) -> Result<Self, OpenError> {
        run_folder::prepare(dir, &[TRUTH_CSV, DEVICES_CSV, FAULT_EVENTS_CSV], force)?;
        Ok(Self::create(dir, geometry)?)
    }

    /// Creates `dir` (if needed) and the three files with their headers, overwriting them;
    /// `geometry` gives the truth rows' S-frame columns.
    pub fn create(dir: &Path, geometry: TruthGeometry) -> Result<Self, RecordError> {
        std::fs::create_dir_all(dir).map_err(|e| RecordError::new(dir, e))?;
        Ok(Self {
            geometry,
            truth: RowFile::create(dir.join(TRUTH_CSV), TRUTH_HEADER)?,
            devices: RowFile::create(dir.join(DEVICES_CSV), &devices_header())?,
            events: RowFile::create(dir.join(FAULT_EVENTS_CSV), "t_s,device,fault,event")?,
            prev_faults: [FaultFlags::NONE; 10],
        })
    }

    /// One `truth.csv` row.
    pub fn truth(&mut self, t: &Truth) -> Result<(), RecordError> {
        let q = quat_to_wire(&t.q_a_i);
        let q_s_i = crate::payload::q_s_i(&t.q_a_i, &self.geometry.q_a_s);
        let qs = quat_to_wire(&q_s_i);
        let bore = crate::payload::boresight_gcrf(&q_s_i, &self.geometry.boresight_s);
        self.truth.row(|w| {
            write!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s_from_ns(t.t_ns),
                t.r_gcrf_m.x,
                t.r_gcrf_m.y,
                t.r_gcrf_m.z,
                t.v_gcrf_mps.x,
                t.v_gcrf_mps.y,
                t.v_gcrf_mps.z,
                q[0],
                q[1],
                q[2],
                q[3],
                t.omega_a_radps.x,
                t.omega_a_radps.y,
                t.omega_a_radps.z
            )?;
            for h in &t.h_wheels_nms[..N_WHEELS] {
                write!(w, ",{h}")?;
            }
            write!(
                w,
                ",{},{},{},{},{},{},{}",
                qs[0], qs[1], qs[2], qs[3], bore.x, bore.y, bore.z
            )
        })
    }

    /// Logs the fault edges of a step (every step: cheap when nothing changed); returns how
    /// many edges were written.
    pub fn fault_edges(&mut self, s: &DeviceSample) -> Result<usize, RecordError> {
        let mut n = 0;
        for (k, id) in DeviceId::DEVICES.iter().enumerate() {
            let (old, new) = (self.prev_faults[k], s.faults[k]);
            if old == new {
                continue;
            }
            let t_s = s.t.as_seconds();
            for tag in FaultFlags(old.0 | new.0).tags() {
                let event = match (old.contains(tag), new.contains(tag)) {
                    (false, true) => "injected",
                    (true, false) => "cleared",
                    _ => continue,
                };
                self.events
                    .row(|w| write!(w, "{t_s},{},{},{event}", id.name(), tag.name()))?;
                n += 1;
            }
            self.prev_faults[k] = new;
        }
        Ok(n)
    }

    /// One `devices.csv` row.
    pub fn devices(&mut self, s: &DeviceSample) -> Result<(), RecordError> {
        let f = |id: DeviceId| {
            Flags(
                DeviceId::DEVICES
                    .iter()
                    .position(|d| *d == id)
                    .map_or(FaultFlags::NONE, |k| s.faults[k]),
            )
        };
        self.devices.row(|w| {
            write!(w, "{}", s.t.as_seconds())?;
            for (id, g) in [(DeviceId::Gyro1, &s.gyro1), (DeviceId::Gyro2, &s.gyro2)] {
                let v = g.value.omega_g_radps;
                write!(
                    w,
                    ",{},{},{},{},{},{},{},{}",
                    g.t_meas.as_seconds(),
                    g.seq,
                    u8::from(g.valid),
                    u8::from(g.fresh),
                    v.x,
                    v.y,
                    v.z,
                    f(id)
                )?;
            }
            let m = &s.magnetometer;
            let b = m.value.b_m_t;
            write!(
                w,
                ",{},{},{},{},{},{},{},{}",
                m.t_meas.as_seconds(),
                m.seq,
                u8::from(m.valid),
                u8::from(m.fresh),
                b.x,
                b.y,
                b.z,
                f(DeviceId::Magnetometer)
            )?;
            let st = &s.star_tracker;
            let q = quat_to_wire(&st.value.q_st_i);
            write!(
                w,
                ",{},{},{},{},{},{},{},{},{},{},{},{}",
                st.t_meas.as_seconds(),
                st.seq,
                u8::from(st.valid),
                u8::from(st.fresh),
                q[0],
                q[1],
                q[2],
                q[3],
                st_mode(st.value.mode),
                st.value.star_count,
                st.value.blocked,
                f(DeviceId::StarTracker)
            )?;
            for (i, id) in [DeviceId::MtqX, DeviceId::MtqY, DeviceId::MtqZ]
                .into_iter()
                .enumerate()
            {
                let r = &s.mtq.rods[i];
                write!(
                    w,
                    ",{},{},{},{}",
                    s.mtq_cmd_am2[i],
                    r.target_am2,
                    r.end_am2,
                    f(id)
                )?;
            }
            let tq = s.mtq.torque_a_nm;
            write!(w, ",{},{},{}", tq.x, tq.y, tq.z)?;
            for (i, id) in [DeviceId::RwX, DeviceId::RwY, DeviceId::RwZ]
                .into_iter()
                .enumerate()
            {
                let o = &s.wheels[i];
                let (c, cv) = wheel_cmd(s.wheel_cmd[i]);
                write!(
                    w,
                    ",{c},{cv},{},{},{},{},{},{}",
                    wheel_mode(o.mode),
                    o.speed_meas_radps,
                    o.speed_true_radps,
                    o.tau_nm,
                    o.tau_motor_nm,
                    f(id)
                )?;
            }
            Ok(())
        })
    }

    /// Pushes every buffered row to its file. Every file is flushed even when one fails (a
    /// full disk under `truth.csv` must not cost the rows of the others); the first error is
    /// returned.
    pub fn flush(&mut self) -> Result<(), RecordError> {
        let results = [
            self.truth.flush(),
            self.devices.flush(),
            self.events.flush(),
        ];
        results.into_iter().collect()
    }

    /// Flushes and syncs every file, each even when another fails; the first error is
    /// returned.
    pub fn finish(self) -> Result<RecordSummary, RecordError> {
        let truth = self.truth.finish();
        let devices = self.devices.finish();
        let fault_events = self.events.finish();
        Ok(RecordSummary {
            truth: truth?,
            devices: devices?,
            fault_events: fault_events?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_header_has_a_column_per_wheel() {
        let cols: Vec<&str> = TRUTH_HEADER.split(',').collect();
        assert_eq!(cols.len(), 24);
        for i in 1..=N_WHEELS {
            assert!(cols.contains(&format!("h{i}_nms").as_str()), "{i}");
        }
        assert!(!TRUTH_HEADER.contains(' '));
    }

    #[test]
    fn header_names_are_unique_and_prefixed() {
        let h = devices_header();
        let cols: Vec<&str> = h.split(',').collect();
        let set: std::collections::HashSet<_> = cols.iter().collect();
        assert_eq!(set.len(), cols.len());
        for id in DeviceId::DEVICES {
            let want = format!("{}_faults", prefix(id));
            assert!(cols.contains(&want.as_str()), "{want}");
        }
    }
}
