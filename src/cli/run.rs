//! `adcs-hil run CONFIG`: the daemon. It serves the emulated iADCS-100 on the configured links
//! (`[links]`, overridden by `--unit-udp`, `--control-udp`, `--serial`, `--can`), paces the
//! plant by the clock mode (`[rt].clock`, `--clock`), records the run in `--out`, and when every
//! link is open prints exactly one line on stdout:
//!
//! ```text
//! ready unit-udp=127.0.0.1:47000 control-udp=127.0.0.1:47001 [serial=/dev/ttyUSB0@115200] [can=vcan0@500000,fd]
//! ```
//! Logs go to stderr (`RUST_LOG`). The run ends at `--duration` (simulated seconds), on a
//! `Stop` from the control port (`adcs-hil ctl stop`), or on SIGINT / SIGTERM (exit status 130
//! / 143); then everything is flushed and a summary printed.
//!
//! Example: `adcs-hil run hil-config/picsat.toml --clock lockstep --unit-udp 127.0.0.1:0
//! --control-udp 127.0.0.1:0 --out out/oils`, then `adcs-hil ctl --control … status`.

use super::signal;
use adcs_hil::config::links::parse_socket_addr;
use adcs_hil::daemon::{self, CanOptions, Options, Summary};
use adcs_hil::record::Escaped;
use adcs_hil::rt::clock::ClockMode;
use adcs_hil::rt::sched::RtRequest;
use adcs_hil::rt::step_loop::StopReason;
use anyhow::{bail, Context, Result};
use std::io::Write;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  adcs-hil run hil-config/picsat.toml --clock lockstep \\\n      --unit-udp 127.0.0.1:0 --control-udp 127.0.0.1:0 --out out/oils\n  # prints: ready unit-udp=127.0.0.1:PORT control-udp=127.0.0.1:PORT\n  adcs-hil ctl --control 127.0.0.1:PORT step 100"
)]
pub struct Args {
    /// Scenario TOML file (its `[links]` and `[rt]` sections configure the daemon).
    pub file: PathBuf,
    /// Clock mode: realtime, scaled:K (0.01 ≤ K ≤ 1000), fast or lockstep. Default: `[rt].clock`.
    #[arg(long)]
    pub clock: Option<ClockMode>,
    /// Simulated seconds to run (whole attitude steps). Default: until stopped.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output folder for the recording (new, empty, or a previous run with `--force`).
    #[arg(long, default_value = "out/run")]
    pub out: PathBuf,
    /// Replace the previous run in the output folder (never other files).
    #[arg(long)]
    pub force: bool,
    /// The unit's UDP port, ADDR:PORT (port 0 picks a free one); `off` serves no unit UDP.
    #[arg(long, value_name = "ADDR:PORT")]
    pub unit_udp: Option<String>,
    /// The simulator-control UDP port, ADDR:PORT (port 0 picks a free one).
    #[arg(long, value_name = "ADDR:PORT")]
    pub control_udp: Option<SocketAddr>,
    /// Serve the unit on a serial device, PATH[@BAUD] (default baud 115200).
    #[arg(long, value_name = "PATH[@BAUD]")]
    pub serial: Option<String>,
    /// Serve the unit on a SocketCAN interface, IFACE[@BITRATE][,fd].
    #[arg(long, value_name = "IFACE[@BITRATE][,fd]")]
    pub can: Option<String>,
}

/// `PATH[@BAUD]`.
fn parse_serial(s: &str) -> Result<(String, u32)> {
    match s.rsplit_once('@') {
        Some((p, b)) => {
            let baud: u32 = b
                .parse()
                .with_context(|| format!("--serial {s}: `{b}` is not a baud rate"))?;
            Ok((p.to_string(), baud))
        }
        None => Ok((s.to_string(), adcs_hil::link::serial::DEFAULT_BAUD)),
    }
}

/// `IFACE[@BITRATE][,fd]`.
fn parse_can(s: &str) -> Result<CanOptions> {
    let (head, fd) = match s.strip_suffix(",fd") {
        Some(h) => (h, true),
        None => (s, false),
    };
    let (iface, bitrate) = match head.split_once('@') {
        Some((i, b)) => (
            i,
            b.parse()
                .with_context(|| format!("--can {s}: `{b}` is not a bit rate"))?,
        ),
        None => (head, adcs_hil::link::can::DEFAULT_BITRATE),
    };
    if iface.is_empty() {
        bail!("--can {s}: no interface name (e.g. --can vcan0@500000,fd)");
    }
    Ok(CanOptions {
        iface: iface.to_string(),
        bitrate,
        fd,
        data_bitrate: adcs_hil::link::can::DEFAULT_DATA_BITRATE,
    })
}

pub fn run(a: Args) -> Result<()> {
    let loaded = adcs_hil::config::load(&a.file)?;
    let c = &loaded.config;
    let clock = match a.clock {
        Some(m) => m,
        None => {
            c.rt.clock_mode()
                .map_err(|m| anyhow::anyhow!("{}: rt.clock: {m}", loaded.file))?
        }
    };
    if let Some(d) = a.duration {
        if !(d.is_finite() && d > 0.0 && d <= adcs_hil::config::MAX_DURATION_S) {
            bail!(
                "--duration must be in (0, {}] s, got {d}",
                adcs_hil::config::MAX_DURATION_S
            );
        }
        let (_, att_ns) = c.integration.steps_ns();
        if let Some(m) = adcs_hil::config::not_whole_steps(d, att_ns) {
            bail!(
                "--duration {d} s is not a whole number of attitude steps of {} s ({m})",
                c.integration.attitude_step_s
            );
        }
    }
    let unit_udp = match a.unit_udp.as_deref() {
        Some("off") => None,
        Some(s) => Some(parse_socket_addr(s).map_err(|m| anyhow::anyhow!("--unit-udp: {m}"))?),
        None if c.links.udp.enabled => Some(
            parse_socket_addr(&c.links.udp.unit)
                .map_err(|m| anyhow::anyhow!("links.udp.unit: {m}"))?,
        ),
        None => None,
    };
    let control_udp = match a.control_udp {
        Some(a) => a,
        None => parse_socket_addr(&c.links.udp.control)
            .map_err(|m| anyhow::anyhow!("links.udp.control: {m}"))?,
    };
    let serial = match &a.serial {
        Some(s) => Some(parse_serial(s)?),
        None => c.links.serial.as_ref().map(|s| (s.path.clone(), s.baud)),
    };
    let can = match &a.can {
        Some(s) => Some(parse_can(s)?),
        None => c.links.can.as_ref().map(|l| CanOptions {
            iface: l.iface.clone(),
            bitrate: l.bitrate,
            fd: l.fd,
            data_bitrate: l.data_bitrate,
        }),
    };
    let opts = Options {
        clock,
        duration_s: a.duration,
        out: a.out.clone(),
        force: a.force,
        unit_udp,
        control_udp,
        serial,
        can,
        rt: RtRequest {
            fifo_priority: c.rt.fifo_priority,
            mlockall: c.rt.mlockall,
            cpu: c.rt.cpu,
        },
        request_queue: c.rt.request_queue,
        output_queue: c.rt.output_queue,
        lockstep_spin: Duration::from_micros(u64::from(c.rt.lockstep_spin_us)),
        cpu_dma_latency_zero: c.rt.cpu_dma_latency_zero,
    };
    signal::install();
    let d = daemon::start(&loaded, opts)?;
    {
        let mut out = std::io::stdout().lock();
        writeln!(out, "{}", d.ready)?;
        out.flush()?;
    }
    tracing::info!(
        "serving {} ({}) in {clock} mode; recording in {}",
        Escaped(&c.scenario.name),
        Escaped(&loaded.file),
        d.out().display()
    );
    let stop = d.stop_flag();
    // On a terminal: a bar for a fixed-duration run that is not paced by the wall clock; a
    // live status line otherwise (both read atomics the step thread publishes).
    let mut bar = match a.duration {
        Some(t) if clock != ClockMode::Realtime => Some(super::progress::Progress::new("run", t)),
        _ => None,
    };
    let mut line = super::progress::StatusLine::new();
    while !d.finished() {
        if signal::pending().is_some() {
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        match &mut bar {
            Some(b) => b.set(d.sim_ns() as f64 * 1e-9),
            None if line.due() => line.show(status_line(&d.live(), clock)),
            None => {}
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    drop(bar);
    line.finish();
    let out = d.out().to_path_buf();
    let s = d.wait()?;
    print_summary(&s, &out);
    if let Some(e) = &s.recorder.error {
        bail!("the recording is incomplete: {e}");
    }
    if let StopReason::Failed(_) = s.reason {
        bail!(
            "the run ended at t = {} s: {} (the recording up to it is in {})",
            s.status.sim_ns as f64 * 1e-9,
            s.failure.as_deref().unwrap_or("the simulation stopped"),
            out.display()
        );
    }
    Ok(())
}

/// The live status line: mode, |ω|, pointing error, link counters, lateness p99.
fn status_line(l: &daemon::Live, clock: ClockMode) -> String {
    let sim_s = l.sim_ns as f64 * 1e-9;
    let rtf = if l.wall_s > 0.0 {
        sim_s / l.wall_s
    } else {
        0.0
    };
    let mode = iadcs_protocol::unit::OperationMode::from_u8(l.adcs.mode)
        .map_or_else(|| format!("0x{:02X}", l.adcs.mode), |m| format!("{m:?}"));
    let mut s = format!(
        "t {sim_s:.1} s x{rtf:.2} ({clock})  {mode}  |ω| {:.2e} rad/s  err {:.2}°",
        l.adcs.omega_radps,
        f64::from(l.adcs.pointing_error_rad).to_degrees()
    );
    for (name, c) in &l.links {
        s.push_str(&format!(
            "  {name} {}/{} err {} drop {}",
            c.frames_in,
            c.frames_out,
            c.errors(),
            c.queue_drops + c.send_errors
        ));
    }
    match l.lateness_p99_ns {
        Some(p) => s.push_str(&format!("  p99 {:.1} µs", p as f64 * 1e-3)),
        None => s.push_str("  p99 -"),
    }
    if l.live_faults > 0 {
        s.push_str(&format!("  faults {}", l.live_faults));
    }
    s
}

fn print_summary(s: &Summary, out: &std::path::Path) {
    let sim_s = s.status.sim_ns as f64 * 1e-9;
    let why = match s.reason {
        StopReason::Duration => "the duration was reached".to_string(),
        StopReason::Requested => "a Stop command".to_string(),
        StopReason::Signal => signal::pending()
            .map(signal::name)
            .unwrap_or_else(|| "a signal".into()),
        StopReason::Failed(_) => "the simulation stopped".to_string(),
    };
    println!("adcs-hil run: stopped by {why}");
    println!(
        "  sim time         {sim_s:.3} s, wall {:.3} s, real-time factor {:.3}",
        s.wall_s,
        sim_s / s.wall_s.max(1e-9)
    );
    println!(
        "  steps            {} (clock {}), overruns {}, resyncs {}",
        s.status.steps, s.status.mode, s.status.overruns, s.status.resyncs
    );
    match s.lateness.summary() {
        Some(l) => println!("  lateness         {l}"),
        None => println!("  lateness         no paced steps"),
    }
    for (what, h) in [("replies", &s.to_wire), ("pushed tm", &s.to_wire_pushed)] {
        if let Some(l) = h.summary() {
            println!("  to wire {what:<8} {l}");
        }
    }
    for (name, c) in &s.links {
        println!(
            "  link {name:<11} in {} frames / {} B, out {} frames / {} B; crc {}, unknown id {}, malformed {}, bad payload {}, wrong kind {}, wrong set {}, queue drops {}, send errors {}, peers {}, down {}",
            c.frames_in, c.bytes_in, c.frames_out, c.bytes_out, c.crc_errors, c.unknown_ids,
            c.malformed, c.bad_payload, c.wrong_kind, c.wrong_set, c.queue_drops, c.send_errors,
            c.peers_seen, c.link_down
        );
    }
    let r = &s.recorder;
    println!(
        "  recorded         {} truth rows, {} device rows, {} fault edges, {} commands, {} frames in {}",
        r.truth_rows,
        r.devices_rows,
        r.fault_edges,
        r.commands,
        r.frames,
        out.display()
    );
    let dropped = s.record_drops + s.status.dropped_outputs + s.status.dropped_events;
    if dropped > 0 {
        println!(
            "  queue drops      {} recorder rows, {} outputs, {} events",
            s.record_drops, s.status.dropped_outputs, s.status.dropped_events
        );
    }
    for w in &s.rt_warnings {
        println!("  rt               {w}");
    }
}
