//! `adcs-hil ctl`: the simulator-control client (protocol SPEC §7) of a running daemon, over
//! its control UDP port. Readable output, or one JSON object per command with `--json`.
//!
//! ```text
//! adcs-hil ctl --control 127.0.0.1:47001 status
//! adcs-hil ctl step 100            # lockstep: returns when the 100 steps are done
//! adcs-hil ctl fault inject gyro 0 BiasStep --p 0.001,0,0 --for 60
//! adcs-hil ctl fault clear all
//! ```

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use adcs_hil::devices::faults::FaultFlags;
use adcs_hil::devices::DeviceId;
use adcs_hil::rt::clock::ClockMode;
use anyhow::{anyhow, bail, Context, Result};
use iadcs_protocol::sim::{self, Command as C, Message, Response as R};
use iadcs_protocol::udp;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  adcs-hil ctl status\n  adcs-hil ctl --control 127.0.0.1:47001 --json status\n  adcs-hil ctl step 10\n  adcs-hil ctl run-until 600\n  adcs-hil ctl clock scaled:10\n  adcs-hil ctl fault inject star-tracker 0 StLosesTrack --for 30\n  adcs-hil ctl fault clear all\n  adcs-hil ctl stop"
)]
pub struct Args {
    /// The daemon's control port.
    #[arg(long, default_value = "127.0.0.1:47001", value_name = "ADDR:PORT")]
    pub control: SocketAddr,
    /// One JSON object on stdout instead of text.
    #[arg(long)]
    pub json: bool,
    /// Seconds to wait for a reply (a `step`/`run-until` waits for its steps: give it time).
    #[arg(long, default_value_t = 10.0)]
    pub timeout: f64,
    #[command(subcommand)]
    pub what: What,
}

#[derive(Debug, clap::Subcommand)]
pub enum What {
    /// Sim time, wall time, real-time factor, the unit's mode, |ω| and pointing error,
    /// lateness, link counters, active faults.
    Status,
    /// Pause a paced run.
    Pause,
    /// Resume a paused run.
    Resume,
    /// Take N steps (then pause); returns when they are done.
    Step { n: u32 },
    /// Run until simulation time T seconds (then pause); returns when it is reached.
    RunUntil { t_s: f64 },
    /// Speed factor K (0 = fast, 1 = realtime, else scaled).
    Speed { k: f32 },
    /// Clock mode: realtime, scaled:K, fast, lockstep.
    Clock { mode: ClockMode },
    /// Inject or clear a fault.
    #[command(subcommand)]
    Fault(FaultCmd),
    /// Stop the run (the daemon flushes and exits).
    Stop,
}

#[derive(Debug, clap::Subcommand)]
pub enum FaultCmd {
    /// Inject a fault: DEVICE (gyro, magnetometer, star-tracker, wheel, magnetorquer, unit),
    /// INDEX within the class, KIND (SPEC §6.2 FaultKind, e.g. BiasStep, Dropout).
    Inject {
        device: String,
        index: u8,
        kind: String,
        /// Start, simulation seconds (default now).
        #[arg(long, default_value_t = 0.0)]
        start: f64,
        /// Duration, s (default until cleared).
        #[arg(long = "for", default_value_t = 0.0)]
        duration: f64,
        /// Parameters p0[,p1[,p2[,p3]]] (SPEC §7 table).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        p: Vec<f32>,
    },
    /// Clear a fault by its handle, or `all`.
    Clear { handle: String },
}

fn key(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect::<String>()
        .to_ascii_lowercase()
}

pub(super) fn device_kind(s: &str) -> Result<sim::DeviceKind> {
    let k = key(s);
    sim::DeviceKind::VALUES
        .iter()
        .find(|(_, n)| key(n) == k)
        .and_then(|(v, _)| sim::DeviceKind::from_u8(*v))
        .ok_or_else(|| {
            let names: Vec<_> = sim::DeviceKind::VALUES.iter().map(|(_, n)| *n).collect();
            anyhow!("unknown device `{s}` (one of {})", names.join(", "))
        })
}

pub(super) fn fault_kind(s: &str) -> Result<sim::FaultKind> {
    let k = key(s);
    sim::FaultKind::VALUES
        .iter()
        .find(|(_, n)| key(n) == k)
        .and_then(|(v, _)| sim::FaultKind::from_u8(*v))
        .ok_or_else(|| {
            let names: Vec<_> = sim::FaultKind::VALUES.iter().map(|(_, n)| *n).collect();
            anyhow!("unknown fault kind `{s}` (one of {})", names.join(", "))
        })
}

fn ns(s: f64, what: &str) -> Result<u64> {
    if !(s.is_finite() && (0.0..9.2e9).contains(&s)) {
        bail!("{what} must be a time ≥ 0 s, got {s}");
    }
    Ok((s * 1e9).round() as u64)
}

/// The daemon answered a request with an Error reply (it is there: `top` shows it and goes
/// on).
#[derive(Debug)]
pub(super) struct Refused {
    op: &'static str,
    reply: iadcs_protocol::ErrorReply,
}

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the daemon refused {}: {:?} (detail {})",
            self.op, self.reply.code, self.reply.detail
        )
    }
}

impl std::error::Error for Refused {}

/// A control-port client (also `adcs-hil top`'s).
pub(super) struct Client {
    sock: UdpSocket,
    to: SocketAddr,
    seq: u16,
    timeout: Duration,
}

impl Client {
    /// The reply timeout.
    pub(super) fn timeout(&self) -> Duration {
        self.timeout
    }

    pub(super) fn new(to: SocketAddr, timeout_s: f64) -> Result<Self> {
        let local: SocketAddr = if to.is_ipv4() {
            "0.0.0.0:0".parse()?
        } else {
            "[::]:0".parse()?
        };
        let sock = UdpSocket::bind(local).context("bind a local UDP port")?;
        if !(timeout_s.is_finite() && timeout_s > 0.0) {
            bail!("--timeout must be > 0 s");
        }
        Ok(Client {
            sock,
            to,
            seq: 0,
            timeout: Duration::from_secs_f64(timeout_s),
        })
    }

    /// Sends `cmd`, returns the reply and the simulation time in its header.
    pub(super) fn call(&mut self, cmd: C) -> Result<(R, u64)> {
        self.call_within(cmd, self.timeout)
    }

    /// As [`Client::call`], waiting up to `timeout` for the reply.
    pub(super) fn call_within(&mut self, cmd: C, timeout: Duration) -> Result<(R, u64)> {
        self.seq = self.seq.wrapping_add(1);
        let mut buf = [0u8; udp::MAX_FRAME];
        let n = udp::encode(&Message::Request(cmd), self.seq, 0, &mut buf)?;
        self.sock
            .send_to(&buf[..n], self.to)
            .with_context(|| format!("send to {}", self.to))?;
        let deadline = Instant::now() + timeout;
        let mut rx = [0u8; 2048];
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            if left.is_zero() {
                bail!(
                    "no reply from {} within {:?} (is `adcs-hil run` serving its control port there?)",
                    self.to,
                    timeout
                );
            }
            self.sock.set_read_timeout(Some(left))?;
            let (m, from) = match self.sock.recv_from(&mut rx) {
                Ok(r) => r,
                Err(e)
                    if matches!(
                        e.kind(),
                        std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                    ) =>
                {
                    continue
                }
                Err(e) => return Err(e).with_context(|| format!("receive from {}", self.to)),
            };
            if from != self.to {
                continue;
            }
            let Ok((repr, msg)) = udp::decode::<Message>(&rx[..m]) else {
                continue;
            };
            if repr.seq != self.seq {
                continue;
            }
            return match msg {
                Message::Response(r) => Ok((r, repr.sim_time_ns)),
                Message::Error(id, e) => Err(Refused {
                    op: sim::Op::from_id(id).map_or("the request", |o| o.name()),
                    reply: e,
                }
                .into()),
                other => Err(anyhow!("unexpected reply {other:?}")),
            };
        }
    }
}

/// Fault names of one device's flags.
fn fault_names(bits: u32) -> Vec<&'static str> {
    FaultFlags(bits).tags().map(|t| t.name()).collect()
}

fn json_str(s: &str) -> String {
    format!("{s:?}")
}

pub fn run(a: Args) -> Result<()> {
    let mut c = Client::new(a.control, a.timeout)?;
    let done = |what: &str, t_ns: u64, json: bool| {
        if json {
            println!(
                "{{\"ok\":true,\"command\":{},\"sim_time_s\":{}}}",
                json_str(what),
                t_ns as f64 * 1e-9
            );
        } else {
            println!("{what}: ok (sim time {} s)", t_ns as f64 * 1e-9);
        }
    };
    match a.what {
        What::Status => status(&mut c, a.json)?,
        What::Pause => done("pause", c.call(C::Pause)?.1, a.json),
        What::Resume => done("resume", c.call(C::Resume)?.1, a.json),
        What::Step { n } => done(
            "step",
            c.call(C::Step(sim::StepCount { steps: n }))?.1,
            a.json,
        ),
        What::RunUntil { t_s } => {
            let t_ns = ns(t_s, "run-until")?;
            done(
                "run-until",
                c.call(C::RunUntil(sim::SimTime { t_ns }))?.1,
                a.json,
            )
        }
        What::Speed { k } => done(
            "speed",
            c.call(C::SetSpeed(sim::SpeedFactor { factor: k }))?.1,
            a.json,
        ),
        What::Clock { mode } => {
            let setting = match mode {
                ClockMode::Realtime => sim::ClockSetting::REALTIME,
                ClockMode::Lockstep => sim::ClockSetting::LOCKSTEP,
                ClockMode::Fast => sim::ClockSetting::FAST,
                ClockMode::Scaled(k) => sim::ClockSetting::scaled(k as f32),
            };
            done("clock", c.call(C::SetClockMode(setting))?.1, a.json)
        }
        What::Stop => done("stop", c.call(C::Stop)?.1, a.json),
        What::Fault(FaultCmd::Inject {
            device,
            index,
            kind,
            start,
            duration,
            p,
        }) => {
            let mut params = [0f32; 4];
            params[..p.len()].copy_from_slice(&p);
            let spec = sim::FaultSpec {
                device: device_kind(&device)?,
                index,
                kind: fault_kind(&kind)?,
                start_ns: ns(start, "--start")?,
                duration_ns: ns(duration, "--for")?,
                params,
            };
            let (r, t) = c.call(C::InjectFault(spec))?;
            let R::InjectFault(h) = r else {
                bail!("unexpected reply {r:?}");
            };
            if a.json {
                println!(
                    "{{\"ok\":true,\"command\":\"fault inject\",\"handle\":{},\"sim_time_s\":{}}}",
                    h.id,
                    t as f64 * 1e-9
                );
            } else {
                println!(
                    "fault injected: handle {} (sim time {} s)",
                    h.id,
                    t as f64 * 1e-9
                );
            }
        }
        What::Fault(FaultCmd::Clear { handle }) => {
            let id = if handle == "all" {
                sim::ALL_FAULTS
            } else {
                handle
                    .parse()
                    .map_err(|_| anyhow!("`{handle}` is not a fault handle (a number, or `all`)"))?
            };
            done(
                "fault clear",
                c.call(C::ClearFault(sim::FaultHandle { id }))?.1,
                a.json,
            )
        }
    }
    Ok(())
}

/// Everything `status` and `top` show, read in one round of requests.
pub(super) struct Snapshot {
    pub st: sim::SimStatus,
    pub tm: sim::Timing,
    /// The links the daemon serves.
    pub links: Vec<sim::LinkCounters>,
    pub faults: sim::ActiveFaults,
    pub adcs: sim::AdcsSummary,
}

/// Link names by `LinkCounters::link`.
pub(super) const LINK_NAMES: [&str; 4] = ["unit-udp", "control-udp", "serial", "can"];

impl Snapshot {
    pub(super) fn read(c: &mut Client) -> Result<Self> {
        let (R::GetStatus(st), _) = c.call(C::GetStatus)? else {
            bail!("unexpected reply to GetStatus");
        };
        let (R::GetTiming(tm), _) = c.call(C::GetTiming)? else {
            bail!("unexpected reply to GetTiming");
        };
        let mut links = Vec::new();
        for i in 0..4u8 {
            if let (R::GetLinkCounters(l), _) =
                c.call(C::GetLinkCounters(sim::LinkSelect { link: i }))?
            {
                if l.present == 1 {
                    links.push(l);
                }
            }
        }
        let (R::GetActiveFaults(faults), _) = c.call(C::GetActiveFaults)? else {
            bail!("unexpected reply to GetActiveFaults");
        };
        let (R::GetAdcs(adcs), _) = c.call(C::GetAdcs)? else {
            bail!("unexpected reply to GetAdcs");
        };
        Ok(Snapshot {
            st,
            tm,
            links,
            faults,
            adcs,
        })
    }

    pub(super) fn sim_s(&self) -> f64 {
        self.st.t_ns as f64 * 1e-9
    }

    pub(super) fn wall_s(&self) -> f64 {
        self.tm.wall_ns as f64 * 1e-9
    }

    /// Simulated seconds per wall second since the run started (0 before it has).
    pub(super) fn real_time_factor(&self) -> f64 {
        let w = self.wall_s();
        if w > 0.0 {
            self.sim_s() / w
        } else {
            0.0
        }
    }

    /// Every device holding a fault, with the fault names.
    pub(super) fn fault_list(&self) -> Vec<(DeviceId, Vec<&'static str>)> {
        DeviceId::DEVICES
            .iter()
            .zip(self.faults.flags)
            .filter(|(_, b)| *b != 0)
            .map(|(d, b)| (*d, fault_names(b)))
            .collect()
    }

    /// The unit's mode by name (its wire value when the unit set has no such mode).
    pub(super) fn mode_name(&self) -> String {
        match iadcs_protocol::unit::OperationMode::from_u8(self.adcs.mode) {
            Some(m) => format!("{m:?}"),
            None => format!("0x{:02X}", self.adcs.mode),
        }
    }
}

fn status(c: &mut Client, json: bool) -> Result<()> {
    let snap = Snapshot::read(c)?;
    let (st, tm, links, f, a) = (&snap.st, &snap.tm, &snap.links, &snap.faults, &snap.adcs);
    let (sim_s, wall_s, rtf) = (snap.sim_s(), snap.wall_s(), snap.real_time_factor());
    let names = LINK_NAMES;
    let faults = snap.fault_list();
    let mode = snap.mode_name();
    if json {
        let mut s = format!(
            "{{\"state\":{},\"clock\":{},\"speed\":{},\"sim_time_s\":{sim_s},\"wall_time_s\":{wall_s},\"real_time_factor\":{rtf},\"steps\":{},\"overruns\":{},\"resyncs\":{},\"lateness_ns\":{{\"samples\":{},\"p50\":{},\"p99\":{},\"p999\":{},\"max\":{}}},\"links\":{{",
            json_str(&format!("{:?}", st.state)),
            json_str(&format!("{:?}", st.clock)),
            st.speed,
            st.steps,
            st.overruns,
            tm.resyncs,
            tm.samples,
            tm.p50_ns,
            tm.p99_ns,
            tm.p999_ns,
            tm.max_ns
        );
        let ls: Vec<String> = links
            .iter()
            .map(|l| {
                format!(
                    "{}:{{\"frames_in\":{},\"bytes_in\":{},\"frames_out\":{},\"bytes_out\":{},\"crc_errors\":{},\"unknown_ids\":{},\"malformed\":{},\"bad_payload\":{},\"wrong_kind\":{},\"wrong_set\":{},\"queue_drops\":{},\"send_errors\":{},\"isotp_timeouts\":{},\"peers_seen\":{},\"link_down\":{},\"capture_drops\":{}}}",
                    json_str(names[usize::from(l.link)]), l.frames_in, l.bytes_in, l.frames_out, l.bytes_out,
                    l.crc_errors, l.unknown_ids, l.malformed, l.bad_payload, l.wrong_kind, l.wrong_set,
                    l.queue_drops, l.send_errors, l.isotp_timeouts, l.peers_seen, l.link_down, l.capture_drops
                )
            })
            .collect();
        s.push_str(&ls.join(","));
        s.push_str("},\"active_faults\":{");
        let fs: Vec<String> = faults
            .iter()
            .map(|(d, n)| {
                let list: Vec<String> = n.iter().map(|x| json_str(x)).collect();
                format!("{}:[{}]", json_str(d.name()), list.join(","))
            })
            .collect();
        s.push_str(&fs.join(","));
        s.push_str(&format!(
            "}},\"live_faults\":{},\"adcs\":{{\"mode\":{},\"omega_radps\":{},\"pointing_error_rad\":{}}}}}",
            f.live,
            json_str(&mode),
            a.omega_radps,
            a.pointing_error_rad
        ));
        println!("{s}");
        return Ok(());
    }
    println!(
        "state            {:?}, clock {:?} (speed {})",
        st.state, st.clock, st.speed
    );
    println!("sim time         {sim_s:.3} s after {} steps", st.steps);
    println!("wall time        {wall_s:.3} s, real-time factor {rtf:.3}");
    println!(
        "adcs             mode {mode}, |ω| {:.3e} rad/s, pointing error {:.3}°",
        a.omega_radps,
        f64::from(a.pointing_error_rad).to_degrees()
    );
    let us = |n: u64| n as f64 * 1e-3;
    println!(
        "lateness         p50 {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs, max {:.1} µs ({} paced steps); overruns {}, resyncs {}",
        us(tm.p50_ns), us(tm.p99_ns), us(tm.p999_ns), us(tm.max_ns), tm.samples, st.overruns, tm.resyncs
    );
    for l in links {
        println!(
            "link {:<11} in {} frames / {} B, out {} frames / {} B; crc {}, unknown id {}, malformed {}, bad payload {}, wrong kind {}, wrong set {}, queue drops {}, send errors {}, ISO-TP timeouts {}, peers {}, down {}",
            names[usize::from(l.link)], l.frames_in, l.bytes_in, l.frames_out, l.bytes_out, l.crc_errors,
            l.unknown_ids, l.malformed, l.bad_payload, l.wrong_kind, l.wrong_set, l.queue_drops,
            l.send_errors, l.isotp_timeouts, l.peers_seen, l.link_down
        );
    }
    if faults.is_empty() {
        println!("active faults    none");
    } else {
        for (d, n) in &faults {
            println!("active faults    {}: {}", d.name(), n.join(", "));
        }
    }
    println!("live injected    {}", f.live);
    Ok(())
}
