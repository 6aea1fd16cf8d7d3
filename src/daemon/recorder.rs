//! The recorder thread: everything a daemon run leaves in its `--out` folder.
//!
//! - `truth.csv`, `devices.csv`, `fault_events.csv`: as `simulate` writes them
//!   ([`crate::record::Recorder`]), from the step thread's record queue;
//! - `commands.csv`: every command the unit (or the fault table) accepted, with the step count
//!   at which it was handled and its payload as sent — what `adcs-hil replay` re-runs;
//! - `wire.pcapng`: every frame in and out on every link, wall-clock time stamps, the
//!   simulation time in each packet's comment ([`crate::pcapng`]), fed by the I/O threads;
//! - `lateness.csv` (at the end): the step-lateness histogram.
//!
//! Flushed at least once a second, whole rows and whole pcapng blocks only, so after a
//! `kill -9` every file parses and at most the last second is missing.

use std::fs::File;
use std::io::Write;
use std::net::{SocketAddr, SocketAddrV4};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Receiver;
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::messages::{CommandRecord, RecordMsg};
use crate::pcapng::{self, Direction, PcapngWriter};
use crate::record::row_file::RowFile;
use crate::record::{RecordError, Recorder, TruthGeometry};

pub const COMMANDS_CSV: &str = "commands.csv";
pub const WIRE_PCAPNG: &str = "wire.pcapng";
pub const LATENESS_CSV: &str = "lateness.csv";
pub const COMMANDS_HEADER: &str = "step,t_s,set,peer,id,payload_hex";
/// The flight software's mode changes (`adcs-fsw --modes`: `t_s,event,mode,why`), written into
/// the run folder by the flight software, not the daemon; a run folder's file all the same
/// (`--force` replaces it, `adcs-hil plot` marks its changes).
pub const MODES_CSV: &str = "modes.csv";
/// Every file a daemon run writes (the run folder's own files, for `--force`).
pub const FILES: &[&str] = &[
    crate::record::TRUTH_CSV,
    crate::record::DEVICES_CSV,
    crate::record::FAULT_EVENTS_CSV,
    COMMANDS_CSV,
    WIRE_PCAPNG,
    LATENESS_CSV,
    super::RUN_TOML,
    MODES_CSV,
];

/// pcapng interfaces, in the order they are described.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaptureIface {
    UnitUdp = 0,
    ControlUdp = 1,
    Serial = 2,
    Can = 3,
}

/// One frame on a link, for the capture.
#[derive(Debug)]
pub enum WireRecord {
    Udp {
        iface: CaptureIface,
        dir: Direction,
        src: SocketAddr,
        dst: SocketAddr,
        wall_ns: u64,
        sim_ns: i64,
        data: Vec<u8>,
    },
    /// A UART frame as deframed (or as sent, before stuffing).
    Serial {
        dir: Direction,
        wall_ns: u64,
        sim_ns: i64,
        data: Vec<u8>,
    },
    Can {
        dir: Direction,
        id: u32,
        fd: bool,
        wall_ns: u64,
        sim_ns: i64,
        data: Vec<u8>,
    },
}

/// Wall time now, ns since the Unix epoch.
pub fn wall_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

fn v4(a: SocketAddr) -> Option<SocketAddrV4> {
    match a {
        SocketAddr::V4(a) => Some(a),
        SocketAddr::V6(a) => a
            .ip()
            .to_ipv4_mapped()
            .map(|ip| SocketAddrV4::new(ip, a.port())),
    }
}

/// The pcapng capture: blocks are built in memory and written to the file whole.
struct Capture {
    w: PcapngWriter<Vec<u8>>,
    file: File,
    path: PathBuf,
    scratch: Vec<u8>,
    /// Frames that could not be represented (an IPv6 peer).
    skipped: u64,
}

impl Capture {
    fn create(dir: &Path) -> Result<Self, RecordError> {
        let path = dir.join(WIRE_PCAPNG);
        let file = File::create(&path).map_err(|e| RecordError::new(&path, e))?;
        let e = |err| RecordError::new(&path, err);
        let mut w = PcapngWriter::new(Vec::new(), "adcs-hil run").map_err(e)?;
        w.interface(pcapng::LINKTYPE_IPV4, "unit-udp").map_err(e)?;
        w.interface(pcapng::LINKTYPE_IPV4, "control-udp")
            .map_err(e)?;
        w.interface(pcapng::LINKTYPE_USER0, "serial").map_err(e)?;
        w.interface(pcapng::LINKTYPE_CAN_SOCKETCAN, "can")
            .map_err(e)?;
        let mut c = Capture {
            w,
            file,
            path,
            scratch: Vec::with_capacity(512),
            skipped: 0,
        };
        c.flush()?;
        Ok(c)
    }

    fn frame(&mut self, r: WireRecord) -> Result<(), RecordError> {
        self.scratch.clear();
        let (iface, dir, wall, sim) = match r {
            WireRecord::Udp {
                iface,
                dir,
                src,
                dst,
                wall_ns,
                sim_ns,
                data,
            } => {
                let (Some(s), Some(d)) = (v4(src), v4(dst)) else {
                    self.skipped += 1;
                    return Ok(());
                };
                pcapng::ipv4_udp(s, d, &data, &mut self.scratch);
                (iface, dir, wall_ns, sim_ns)
            }
            WireRecord::Serial {
                dir,
                wall_ns,
                sim_ns,
                data,
            } => {
                self.scratch.extend_from_slice(&data);
                (CaptureIface::Serial, dir, wall_ns, sim_ns)
            }
            WireRecord::Can {
                dir,
                id,
                fd,
                wall_ns,
                sim_ns,
                data,
            } => {
                pcapng::socketcan(id, true, fd, &data, &mut self.scratch);
                (CaptureIface::Can, dir, wall_ns, sim_ns)
            }
        };
        let path = &self.path;
        self.w
            .packet(iface as u32, wall, sim, dir, &self.scratch)
            .map_err(|e| RecordError::new(path, e))
    }

    /// Writes the whole blocks built so far.
    fn flush(&mut self) -> Result<(), RecordError> {
        let buf = self.w.get_mut();
        if !buf.is_empty() {
            self.file
                .write_all(buf)
                .map_err(|e| RecordError::new(&self.path, e))?;
            buf.clear();
        }
        Ok(())
    }
}

/// What the recorder wrote, for the run summary.
#[derive(Debug, Default, Clone)]
pub struct RecorderReport {
    pub truth_rows: u64,
    pub devices_rows: u64,
    pub fault_edges: u64,
    pub commands: u64,
    pub frames: u64,
    pub frames_skipped: u64,
    /// The first write error, if any (the recorder stops writing that run's files then).
    pub error: Option<String>,
}

/// The files of one run, written by the recorder thread.
pub struct RunRecorder {
    rec: Recorder,
    commands: RowFile,
    capture: Capture,
    report: RecorderReport,
}

/// Hex of `bytes` (lower case, no separators).
pub fn hex(bytes: &[u8]) -> String {
    let mut s = String::with_capacity(2 * bytes.len());
    for b in bytes {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

impl RunRecorder {
    /// Creates the files in `dir` (an empty or prepared run folder); `geometry` gives the
    /// truth rows' S-frame columns.
    pub fn create(dir: &Path, geometry: TruthGeometry) -> Result<Self, RecordError> {
        Ok(RunRecorder {
            rec: Recorder::create(dir, geometry)?,
            commands: RowFile::create(dir.join(COMMANDS_CSV), COMMANDS_HEADER)?,
            capture: Capture::create(dir)?,
            report: RecorderReport::default(),
        })
    }

    pub fn record(&mut self, m: RecordMsg) -> Result<(), RecordError> {
        match m {
            RecordMsg::Truth(t) => {
                self.report.truth_rows += 1;
                self.rec.truth(&t)
            }
            RecordMsg::Devices(s) => {
                self.report.devices_rows += 1;
                self.rec.devices(&s)
            }
            RecordMsg::FaultEdges(s) => {
                self.report.fault_edges += self.rec.fault_edges(&s)? as u64;
                Ok(())
            }
            RecordMsg::Command(c) => {
                self.report.commands += 1;
                self.command(&c)
            }
        }
    }

    fn command(&mut self, c: &CommandRecord) -> Result<(), RecordError> {
        let hex = hex(c.payload());
        self.commands.row(|w| {
            write!(
                w,
                "{},{},{},{},{:02x}{:02x},{hex}",
                c.step,
                c.sim_ns as f64 / 1e9,
                c.set.name(),
                c.peer,
                c.id.group,
                c.id.cmd
            )
        })
    }

    pub fn frame(&mut self, r: WireRecord) -> Result<(), RecordError> {
        self.report.frames += 1;
        self.capture.frame(r)
    }

    pub fn flush(&mut self) -> Result<(), RecordError> {
        self.rec.flush()?;
        self.commands.flush()?;
        self.capture.flush()
    }

    pub fn finish(mut self) -> Result<RecorderReport, RecordError> {
        self.capture.flush()?;
        self.capture
            .file
            .sync_all()
            .map_err(|e| RecordError::new(&self.capture.path, e))?;
        self.commands.finish()?;
        self.rec.finish()?;
        self.report.frames_skipped = self.capture.skipped;
        Ok(self.report)
    }
}

/// Runs the recorder until `done` is set and both queues are empty; flushes every second.
pub fn run(
    mut rec: RunRecorder,
    mut rows: rtrb::Consumer<RecordMsg>,
    frames: Receiver<WireRecord>,
    done: Arc<AtomicBool>,
) -> RecorderReport {
    let mut flushed = Instant::now();
    let mut error: Option<String> = None;
    loop {
        let mut busy = false;
        while let Ok(m) = rows.pop() {
            busy = true;
            if error.is_none() {
                if let Err(e) = rec.record(m) {
                    error = Some(e.to_string());
                }
            }
        }
        while let Ok(f) = frames.try_recv() {
            busy = true;
            if error.is_none() {
                if let Err(e) = rec.frame(f) {
                    error = Some(e.to_string());
                }
            }
        }
        if flushed.elapsed() >= Duration::from_millis(500) {
            if error.is_none() {
                if let Err(e) = rec.flush() {
                    error = Some(e.to_string());
                }
            }
            flushed = Instant::now();
        }
        if !busy {
            if done.load(Ordering::Acquire) && rows.is_empty() {
                // The I/O threads have stopped: whatever frames are left are already queued.
                while let Ok(f) = frames.try_recv() {
                    if error.is_none() {
                        if let Err(e) = rec.frame(f) {
                            error = Some(e.to_string());
                        }
                    }
                }
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }
    match rec.finish() {
        Ok(mut r) => {
            r.error = error;
            r
        }
        Err(e) => RecorderReport {
            error: Some(error.unwrap_or_else(|| e.to_string())),
            ..Default::default()
        },
    }
}
