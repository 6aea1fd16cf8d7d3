//! The daemon (`adcs-hil run`): the emulated iADCS-100 served over UDP, UART and CAN, paced by
//! the step thread.
//!
//! ```text
//!  udp-io thread ─┐ requests (rtrb, one per link)        ┌─► dispatcher thread ─► sockets,
//!  serial bridge ─┼──────────────► step thread ──────────┤    outputs + events      serial, CAN
//!  (CAN bridge) ──┘ control (rtrb)  (Simulation,         └─► recorder thread ─► CSV, pcapng
//!                                    UnitHandler, faults)     record rows (rtrb)
//! ```
//! - the **step thread** ([`crate::rt::step_loop`] over [`stepper::DaemonStepper`]) owns the
//!   plant; it never allocates, blocks or does I/O after start-up;
//! - the **udp-io** thread ([`crate::link::udp`]) receives both UDP ports; the **serial
//!   bridge** ([`links::SerialBridge`]) the UART; each has its own request queue;
//! - the **dispatcher** ([`dispatch`]) frames and sends what the step thread produced;
//! - the **recorder** ([`recorder`]) writes the run folder, flushed every 0.5 s.
//!
//! [`start`] builds everything and returns once every link is open (the caller prints the
//! `ready` line); [`Daemon::wait`] returns the run's [`Summary`] when it ends (duration,
//! `Stop`, or [`Daemon::stop_flag`] set by a signal).

use std::net::SocketAddr;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicI64, AtomicU32, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Instant;

use crate::config::LoadedConfig;
use crate::link::serial::SerialConfig;
use crate::rt::clock::{ClockMode, MonotonicClock, Pacer};
use crate::rt::lateness::LatenessHistogram;
use crate::rt::sched::{self, RtRequest};
use crate::rt::step_loop::{LoopGauges, LoopStatus, StepLoop, StopReason, Wake};
use crate::simulation::Simulation;
use crate::unit::handler::UnitHandler;
use crate::unit::ControllerMode;

pub mod counters;
pub mod dispatch;
pub mod links;
pub mod messages;
pub mod recorder;
pub mod replay;
pub mod stepper;

use counters::{LinkCounters, LinkStats};
use recorder::RecorderReport;

/// The run's metadata file (what `replay` needs to rebuild the plant).
pub const RUN_TOML: &str = "run.toml";

/// State the step thread publishes for the I/O side (relaxed atomics).
#[derive(Debug, Default)]
pub struct Shared {
    sim_ns: AtomicI64,
    /// Fault kinds active over all devices.
    pub active_faults: AtomicU32,
    /// Per device (in `DeviceId::DEVICES` order, the unit excluded) its fault bits.
    pub fault_flags: [AtomicU32; 10],
    /// Live injected faults.
    pub live_faults: AtomicU32,
    /// Counters per link, in [`links::LINK_NAMES`] order.
    pub links: [LinkCounters; 4],
    /// Which links the daemon serves.
    pub present: [AtomicBool; 4],
    /// The step loop's live figures (lateness p99).
    pub gauges: Arc<LoopGauges>,
    /// The unit's operation mode (its wire value), after the last step.
    adcs_mode: AtomicU32,
    /// |ω| (true, rad/s) and the unit's pointing error (rad) after the last step, as f32 bits.
    omega_radps_bits: AtomicU32,
    pointing_error_rad_bits: AtomicU32,
}

impl Shared {
    /// `GetLinkCounters` of link `i` (`None` above 3).
    pub fn link_counters(&self, i: u8) -> Option<iadcs_protocol::sim::LinkCounters> {
        let c = self.links.get(usize::from(i))?.snapshot();
        let present = self.present[usize::from(i)].load(Ordering::Relaxed);
        Some(iadcs_protocol::sim::LinkCounters {
            link: i,
            present: u8::from(present),
            frames_in: c.frames_in,
            bytes_in: c.bytes_in,
            frames_out: c.frames_out,
            bytes_out: c.bytes_out,
            crc_errors: c.crc_errors,
            unknown_ids: c.unknown_ids,
            malformed: c.malformed,
            bad_payload: c.bad_payload,
            wrong_kind: c.wrong_kind,
            wrong_set: c.wrong_set,
            queue_drops: c.queue_drops,
            send_errors: c.send_errors,
            isotp_timeouts: c.isotp_timeouts,
            peers_seen: c.peers_seen,
            link_down: c.link_down,
            capture_drops: c.capture_drops,
        })
    }

    /// `GetActiveFaults`.
    pub fn active_faults_tm(&self) -> iadcs_protocol::sim::ActiveFaults {
        iadcs_protocol::sim::ActiveFaults {
            flags: std::array::from_fn(|i| self.fault_flags[i].load(Ordering::Relaxed)),
            live: self.live_faults.load(Ordering::Relaxed),
        }
    }

    /// Publishes the attitude at a glance (the step thread, once a step: three stores).
    pub fn set_adcs(&self, mode: u8, omega_radps: f64, pointing_error_rad: f64) {
        self.adcs_mode.store(u32::from(mode), Ordering::Relaxed);
        let bits = |x: f64| (x as f32).to_bits();
        self.omega_radps_bits
            .store(bits(omega_radps), Ordering::Relaxed);
        self.pointing_error_rad_bits
            .store(bits(pointing_error_rad), Ordering::Relaxed);
    }

    /// `GetAdcs`.
    pub fn adcs_tm(&self) -> iadcs_protocol::sim::AdcsSummary {
        let f = |a: &AtomicU32| f32::from_bits(a.load(Ordering::Relaxed));
        iadcs_protocol::sim::AdcsSummary {
            mode: self.adcs_mode.load(Ordering::Relaxed) as u8,
            omega_radps: f(&self.omega_radps_bits),
            pointing_error_rad: f(&self.pointing_error_rad_bits),
        }
    }

    pub fn sim_ns(&self) -> i64 {
        self.sim_ns.load(Ordering::Relaxed)
    }

    pub fn set_sim_ns(&self, t: i64) {
        self.sim_ns.store(t, Ordering::Relaxed);
    }
}

/// How to run (the config's `[rt]` and `[links]` with the command line's overrides applied).
#[derive(Debug, Clone)]
pub struct Options {
    pub clock: ClockMode,
    /// Simulated seconds to run; `None`: until stopped.
    pub duration_s: Option<f64>,
    pub out: PathBuf,
    pub force: bool,
    /// The unit's UDP port (`None`: no unit UDP link).
    pub unit_udp: Option<SocketAddr>,
    pub control_udp: SocketAddr,
    /// Serial device and baud.
    pub serial: Option<(String, u32)>,
    /// SocketCAN interface, bitrates and FD.
    pub can: Option<CanOptions>,
    pub rt: RtRequest,
    pub request_queue: usize,
    pub output_queue: usize,
    /// Lockstep: the idle step thread's spin before it sleeps.
    pub lockstep_spin: std::time::Duration,
    /// Hold `/dev/cpu_dma_latency` at 0 µs while running.
    pub cpu_dma_latency_zero: bool,
}

/// The CAN link's settings (`[links.can]`, `--can`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CanOptions {
    pub iface: String,
    pub bitrate: u32,
    pub fd: bool,
    pub data_bitrate: u32,
}

impl std::fmt::Display for CanOptions {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}@{}", self.iface, self.bitrate)?;
        if self.fd {
            write!(f, ",fd")?;
        }
        Ok(())
    }
}

/// Why the daemon could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    #[error(transparent)]
    Scenario(#[from] crate::scenario::ScenarioError),
    #[error(transparent)]
    Simulation(#[from] crate::simulation::SimulationError),
    #[error(transparent)]
    Folder(#[from] crate::record::FolderError),
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    #[error("serial link {path}: {source}")]
    Serial {
        path: String,
        #[source]
        source: crate::link::serial::SerialError,
    },
    #[error("CAN link {iface}: {source}")]
    Can {
        iface: String,
        #[source]
        source: crate::link::can::CanError,
    },
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Other(String),
}

/// The open links, for the `ready` line.
#[derive(Debug, Clone)]
pub struct Ready {
    pub unit_udp: Option<SocketAddr>,
    pub control_udp: SocketAddr,
    pub serial: Option<String>,
    pub can: Option<String>,
}

impl std::fmt::Display for Ready {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ready")?;
        if let Some(u) = self.unit_udp {
            write!(f, " unit-udp={u}")?;
        }
        write!(f, " control-udp={}", self.control_udp)?;
        if let Some(s) = &self.serial {
            write!(f, " serial={s}")?;
        }
        if let Some(c) = &self.can {
            write!(f, " can={c}")?;
        }
        Ok(())
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct Summary {
    pub reason: StopReason,
    pub status: LoopStatus,
    pub wall_s: f64,
    pub lateness: LatenessHistogram,
    pub links: Vec<(&'static str, LinkStats)>,
    pub recorder: RecorderReport,
    pub record_drops: u64,
    pub failure: Option<String>,
    pub rt_warnings: Vec<String>,
    /// Step thread → send call returned, for replies and for pushed (subscribed) telemetry.
    pub to_wire: LatenessHistogram,
    pub to_wire_pushed: LatenessHistogram,
}

/// What a running daemon shows on its live status line: read from the atomics the step
/// thread and the links publish, never from the step thread itself.
#[derive(Debug, Clone)]
pub struct Live {
    pub sim_ns: i64,
    /// Wall time since the run started.
    pub wall_s: f64,
    pub adcs: iadcs_protocol::sim::AdcsSummary,
    /// Lateness p99 of the paced steps so far, ns (`None` before the first).
    pub lateness_p99_ns: Option<u64>,
    /// Every served link's counters.
    pub links: Vec<(&'static str, LinkStats)>,
    /// Live injected faults.
    pub live_faults: u32,
}

/// A running daemon.
pub struct Daemon {
    pub ready: Ready,
    stop: Arc<AtomicBool>,
    io_stop: Arc<AtomicBool>,
    rec_done: Arc<AtomicBool>,
    started: Instant,
    step: JoinHandle<StepResult>,
    dispatcher: JoinHandle<DispatchResult>,
    io: Vec<JoinHandle<()>>,
    recorder: JoinHandle<RecorderReport>,
    shared: Arc<Shared>,
    out: PathBuf,
    serial_present: bool,
    can_present: bool,
    /// The PM QoS request, held until the run ends.
    dma_latency: Option<sched::DmaLatency>,
    rt_warnings_main: Vec<String>,
}

/// What the dispatcher thread returns.
struct DispatchResult {
    reason: StopReason,
    status: LoopStatus,
    to_wire: LatenessHistogram,
    to_wire_pushed: LatenessHistogram,
}

struct StepResult {
    lateness: LatenessHistogram,
    record_drops: u64,
    failure: Option<String>,
    rt_warnings: Vec<String>,
}

/// Bounded queue sizes of the I/O side.
const CONTROL_QUEUE: usize = 256;
const EVENT_QUEUE: usize = 256;
const RECORD_QUEUE: usize = 1024;
const CAPTURE_QUEUE: usize = 8192;
/// Thread stacks (with `mlockall` every byte of them is resident): the step thread runs the
/// simulation, the I/O threads only frame bytes.
pub const STEP_STACK: usize = 1 << 20;
pub const IO_STACK: usize = 256 << 10;

/// Builds the plant, opens the run folder and every link, starts the threads. Returns once
/// every link is open.
pub fn start(loaded: &LoadedConfig, opts: Options) -> Result<Daemon, StartError> {
    let c = &loaded.config;
    let build_s = opts.duration_s.unwrap_or(c.scenario.duration_s);
    if opts.duration_s.is_none() {
        tracing::info!(
            "running until stopped; the models' data were checked over scenario.duration_s = {} s",
            c.scenario.duration_s
        );
    }
    let (sim, unit) = build_unit(loaded, build_s)?;
    let dt_ns = sim.plant().attitude_step_ns();

    crate::record::run_folder::prepare(&opts.out, recorder::FILES, opts.force)?;
    let dir = opts.out.clone();
    write_run_toml(&dir, loaded, &opts, dt_ns, build_s)?;
    let run_rec = recorder::RunRecorder::create(&dir, truth_geometry(c)?)?;

    let mut rt_warnings_main = Vec::new();
    let dma_latency = if opts.cpu_dma_latency_zero {
        match sched::hold_zero_dma_latency() {
            Ok(h) => Some(h),
            Err(w) => {
                tracing::warn!("{w}");
                rt_warnings_main.push(w.to_string());
                None
            }
        }
    } else {
        None
    };
    let shared = Arc::new(Shared::default());
    // The live figures hold the initial state from the start (not zeros until the first step).
    shared.set_sim_ns(sim.time().as_ns());
    stepper::publish_adcs(&shared, &sim);
    shared.present[links::UNIT_UDP].store(opts.unit_udp.is_some(), Ordering::Relaxed);
    shared.present[links::CONTROL_UDP].store(true, Ordering::Relaxed);
    shared.present[links::SERIAL].store(opts.serial.is_some(), Ordering::Relaxed);
    shared.present[links::CAN].store(opts.can.is_some(), Ordering::Relaxed);
    let stop = Arc::new(AtomicBool::new(false));
    let io_stop = Arc::new(AtomicBool::new(false));
    let rec_done = Arc::new(AtomicBool::new(false));

    let (rec_tx, rec_rx) = rtrb::RingBuffer::new(RECORD_QUEUE);
    let (cap_tx, cap_rx) = std::sync::mpsc::sync_channel(CAPTURE_QUEUE);
    let (udp_req_tx, udp_req_rx) = rtrb::RingBuffer::new(opts.request_queue);
    let (ser_req_tx, ser_req_rx) = rtrb::RingBuffer::new(opts.request_queue);
    let (can_req_tx, can_req_rx) = rtrb::RingBuffer::new(opts.request_queue);
    let (ctl_tx, ctl_rx) = rtrb::RingBuffer::new(CONTROL_QUEUE);
    let (out_tx, out_rx) = rtrb::RingBuffer::new(opts.output_queue);
    let (ev_tx, ev_rx) = rtrb::RingBuffer::new(EVENT_QUEUE);

    let recorder = {
        let done = rec_done.clone();
        std::thread::Builder::new()
            .name("recorder".into())
            .stack_size(2 * IO_STACK)
            .spawn(move || recorder::run(run_rec, rec_rx, cap_rx, done))?
    };

    // The serial link opens before anything runs: a missing device is a start-up error.
    let serial_slot = match &opts.serial {
        Some((path, baud)) => {
            let cfg = SerialConfig {
                baud: *baud,
                ..SerialConfig::default()
            };
            Some(
                links::open_serial(path, cfg).map_err(|source| StartError::Serial {
                    path: path.clone(),
                    source,
                })?,
            )
        }
        None => None,
    };

    let can_link = match &opts.can {
        Some(o) => {
            let tap_tx = cap_tx.clone();
            let tap_shared = shared.clone();
            let tap = crate::link::can::FrameTap(Arc::new(
                move |incoming: bool, id: u32, fd: bool, data: &[u8]| {
                    let r = recorder::WireRecord::Can {
                        dir: if incoming {
                            crate::pcapng::Direction::In
                        } else {
                            crate::pcapng::Direction::Out
                        },
                        id,
                        fd,
                        wall_ns: recorder::wall_ns(),
                        sim_ns: tap_shared.sim_ns(),
                        data: data.to_vec(),
                    };
                    if tap_tx.try_send(r).is_err() {
                        LinkCounters::inc(&tap_shared.links[links::CAN].capture_drops);
                    }
                },
            ));
            let cfg = crate::link::can::CanConfig {
                iface: o.iface.clone(),
                bitrate: o.bitrate,
                fd: o.fd,
                data_bitrate: o.data_bitrate,
                tap: Some(tap),
                ..Default::default()
            };
            let link = crate::link::can::CanLink::open(cfg).map_err(|source| StartError::Can {
                iface: o.iface.clone(),
                source,
            })?;
            Some(Arc::new(link))
        }
        None => None,
    };

    // The step thread waits for `go` (every link open) before its first step.
    let (wake_tx, wake_rx) = std::sync::mpsc::channel();
    let (go_tx, go_rx) = std::sync::mpsc::channel::<Option<Wake>>();
    let step = {
        let stop = stop.clone();
        let shared = shared.clone();
        let output = c.output.clone();
        let clock = opts.clock;
        let rt = opts.rt;
        let spin = opts.lockstep_spin;
        let gauges = shared.gauges.clone();
        let end_ns = opts.duration_s.map(crate::time::ns_from_s);
        std::thread::Builder::new()
            .name("step".into())
            .stack_size(STEP_STACK)
            .spawn(move || -> StepResult {
                let rt_warnings: Vec<String> = sched::apply(&rt)
                    .into_iter()
                    .map(|w| w.to_string())
                    .collect();
                for w in &rt_warnings {
                    tracing::warn!("step thread: {w}");
                }
                let _ = wake_tx.send(Wake::current());
                let notify = match go_rx.recv() {
                    Ok(Some(w)) => w,
                    _ => {
                        return StepResult {
                            lateness: LatenessHistogram::new(),
                            record_drops: 0,
                            failure: Some("start-up abandoned".into()),
                            rt_warnings,
                        }
                    }
                };
                let stepper = stepper::DaemonStepper::new(sim, unit, &output, rec_tx, shared);
                let pacer = Pacer::new(
                    MonotonicClock,
                    clock,
                    stepper_sim_ns(&stepper),
                    1_000_000_000,
                );
                let mut lp = StepLoop::new(
                    stepper,
                    pacer,
                    vec![udp_req_rx, ser_req_rx, can_req_rx],
                    ctl_rx,
                    out_tx,
                    ev_tx,
                    stop,
                    end_ns,
                )
                .notify(notify)
                .spin(spin)
                .gauges(gauges);
                lp.run();
                let lateness = lp.lateness().clone();
                lp.stepper.finish();
                StepResult {
                    lateness,
                    record_drops: lp.stepper.record_drops(),
                    failure: lp.stepper.failure.take(),
                    rt_warnings,
                }
            })?
    };
    let step_wake: Wake = wake_rx
        .recv()
        .map_err(|_| StartError::Other("the step thread did not start".into()))?;

    let pending = Arc::new(crate::link::udp::Pending::default());
    let udp = crate::link::udp::start(
        opts.unit_udp,
        opts.control_udp,
        crate::link::udp::UdpContext {
            requests: udp_req_tx,
            control: ctl_tx,
            step_wake: step_wake.clone(),
            pending: pending.clone(),
            shared: shared.clone(),
            capture: cap_tx.clone(),
            stop: io_stop.clone(),
        },
    );
    let udp = match udp {
        Ok(u) => u,
        Err(e) => {
            let _ = go_tx.send(None);
            return Err(e.into());
        }
    };
    let mut io = vec![udp.thread];
    if let (Some(slot), Some((path, baud))) = (&serial_slot, &opts.serial) {
        let bridge = links::SerialBridge {
            path: path.clone(),
            cfg: SerialConfig {
                baud: *baud,
                ..SerialConfig::default()
            },
            slot: slot.clone(),
            requests: ser_req_tx,
            step_wake: step_wake.clone(),
            shared: shared.clone(),
            capture: cap_tx.clone(),
            stop: io_stop.clone(),
        };
        io.push(bridge.spawn()?);
    }
    if let Some(link) = &can_link {
        let bridge = links::CanBridge {
            link: link.clone(),
            requests: can_req_tx,
            step_wake: step_wake.clone(),
            shared: shared.clone(),
            stop: io_stop.clone(),
        };
        io.push(bridge.spawn()?);
    }
    let link_set = links::LinkSet {
        unit_udp: udp.unit,
        unit_addr: udp.unit_addr,
        control_udp: udp.control,
        control_addr: Some(udp.control_addr),
        serial: serial_slot.clone(),
        can: can_link.clone(),
    };
    let dispatcher = {
        let shared = shared.clone();
        let seed = c.scenario.seed;
        let mut d =
            dispatch::Dispatcher::new(out_rx, ev_rx, link_set, pending, shared, cap_tx, seed);
        std::thread::Builder::new()
            .name("dispatch".into())
            .stack_size(IO_STACK)
            .spawn(move || {
                let (reason, status) = d.run();
                DispatchResult {
                    reason,
                    status,
                    to_wire: d.to_wire.clone(),
                    to_wire_pushed: d.to_wire_pushed.clone(),
                }
            })?
    };
    let ready = Ready {
        unit_udp: udp.unit_addr,
        control_udp: udp.control_addr,
        serial: opts.serial.as_ref().map(|(p, b)| format!("{p}@{b}")),
        can: opts.can.as_ref().map(|c| c.to_string()),
    };
    let started = Instant::now();
    go_tx
        .send(Some(Wake::of(dispatcher.thread().clone())))
        .map_err(|_| StartError::Other("the step thread ended at start-up".into()))?;
    Ok(Daemon {
        ready,
        stop,
        io_stop,
        rec_done,
        started,
        step,
        dispatcher,
        io,
        recorder,
        shared,
        out: dir,
        serial_present: serial_slot.is_some(),
        can_present: can_link.is_some(),
        dma_latency,
        rt_warnings_main,
    })
}

/// The plant, devices and unit of a run, as `run` and `replay` build them: the same build
/// as `simulate` (domains checked over `build_s`), without an in-process controller (the
/// unit's modes and the OBC own the actuators).
pub fn build_unit(
    loaded: &LoadedConfig,
    build_s: f64,
) -> Result<(Simulation, UnitHandler), StartError> {
    let c = &loaded.config;
    let built = crate::scenario::build_for_run(loaded, build_s)?;
    for w in &built.warnings {
        tracing::warn!("{w}");
    }
    let sim = Simulation::from_parts(c, built.spacecraft, built.plant, Some(ControllerMode::None))?;
    let unit = UnitHandler::new(c, &sim);
    Ok((sim, unit))
}

/// The S frame and payload boresight of `truth.csv`'s rows.
pub(crate) fn truth_geometry(
    c: &crate::config::Config,
) -> Result<crate::record::TruthGeometry, StartError> {
    crate::record::TruthGeometry::from_config(c).map_err(|e| StartError::Other(e.to_string()))
}

fn stepper_sim_ns(s: &stepper::DaemonStepper) -> i64 {
    s.sim.time().as_ns()
}

/// `run.toml`: what `replay` rebuilds the plant from.
fn write_run_toml(
    dir: &Path,
    loaded: &LoadedConfig,
    opts: &Options,
    dt_ns: i64,
    build_s: f64,
) -> Result<(), StartError> {
    let config =
        std::fs::canonicalize(&loaded.file).unwrap_or_else(|_| PathBuf::from(&loaded.file));
    let text = format!(
        "# adcs-hil run: what `adcs-hil replay` rebuilds the plant from\nconfig = {:?}\nseed = {}\nattitude_step_ns = {dt_ns}\nbuild_duration_s = {build_s:?}\nclock = \"{}\"\n",
        config.display().to_string(),
        loaded.config.scenario.seed,
        opts.clock
    );
    let path = dir.join(RUN_TOML);
    std::fs::write(&path, text).map_err(|e| crate::record::RecordError::new(&path, e))?;
    Ok(())
}

impl Daemon {
    /// Set it (e.g. from a signal) to end the run at the next step boundary.
    pub fn stop_flag(&self) -> Arc<AtomicBool> {
        self.stop.clone()
    }

    /// The run folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    /// Simulation time the step thread reached, ns.
    pub fn sim_ns(&self) -> i64 {
        self.shared.sim_ns()
    }

    /// The live figures (relaxed loads, and a list of the served links).
    pub fn live(&self) -> Live {
        let sh = &self.shared;
        let samples = sh.gauges.samples.load(Ordering::Relaxed);
        Live {
            sim_ns: sh.sim_ns(),
            wall_s: self.started.elapsed().as_secs_f64(),
            adcs: sh.adcs_tm(),
            lateness_p99_ns: (samples > 0).then(|| sh.gauges.p99_ns.load(Ordering::Relaxed)),
            links: served_links(sh, self.serial_present, self.can_present),
            live_faults: sh.live_faults.load(Ordering::Relaxed),
        }
    }

    /// Whether the dispatcher has seen the run end.
    pub fn finished(&self) -> bool {
        self.dispatcher.is_finished()
    }

    /// Waits for the run to end, stops the links, flushes the recorder and writes
    /// `lateness.csv`.
    pub fn wait(self) -> Result<Summary, StartError> {
        let DispatchResult {
            reason,
            status,
            to_wire,
            to_wire_pushed,
        } = self
            .dispatcher
            .join()
            .map_err(|_| StartError::Other("the dispatcher thread panicked".into()))?;
        let wall_s = self.started.elapsed().as_secs_f64();
        let step = self
            .step
            .join()
            .map_err(|_| StartError::Other("the step thread panicked".into()))?;
        drop(self.dma_latency);
        self.io_stop.store(true, Ordering::Relaxed);
        for t in self.io {
            let _ = t.join();
        }
        self.rec_done.store(true, Ordering::Release);
        let recorder = self
            .recorder
            .join()
            .map_err(|_| StartError::Other("the recorder thread panicked".into()))?;
        write_lateness(&self.out, &step.lateness)?;
        let links = served_links(&self.shared, self.serial_present, self.can_present);
        Ok(Summary {
            reason,
            status,
            wall_s,
            lateness: step.lateness,
            links,
            recorder,
            record_drops: step.record_drops,
            failure: step.failure,
            rt_warnings: self
                .rt_warnings_main
                .into_iter()
                .chain(step.rt_warnings)
                .collect(),
            to_wire,
            to_wire_pushed,
        })
    }
}

/// The counters of the links a run serves, by name.
fn served_links(shared: &Shared, serial: bool, can: bool) -> Vec<(&'static str, LinkStats)> {
    let mut links = Vec::new();
    for (i, name) in links::LINK_NAMES.iter().enumerate() {
        if (i == links::SERIAL && !serial) || (i == links::CAN && !can) {
            continue;
        }
        links.push((*name, shared.links[i].snapshot()));
    }
    links
}

/// `lateness.csv`: the histogram's non-empty buckets.
fn write_lateness(dir: &Path, h: &LatenessHistogram) -> Result<(), StartError> {
    let mut s = String::from("lower_ns,upper_ns,count\n");
    for (lo, hi, n) in h.buckets() {
        s.push_str(&format!("{lo},{hi},{n}\n"));
    }
    let path = dir.join(recorder::LATENESS_CSV);
    std::fs::write(&path, s).map_err(|e| crate::record::RecordError::new(&path, e))?;
    Ok(())
}
