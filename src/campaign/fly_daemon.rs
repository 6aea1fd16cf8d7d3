//! The `daemon_fsw` loop of a campaign run: the product's own closed loop, as `scripts/run`
//! flies it. The daemon (`adcs-hil run CONFIG --clock lockstep`, this binary as a child
//! process) records into `RUN/daemon/`; the reference flight software (`adcs_fsw`, in this
//! process, PicSat defaults: it does not know the dispersed truth) attaches over UDP and is
//! the clock (`RunUntil` per cycle), so the run is deterministic. The summary is read back
//! from the records: the rates, wheel momenta and tracker validity from `truth.csv` and
//! `devices.csv`, the fault edges from `fault_events.csv`, the mode changes from the flight
//! software's `modes.csv`, and the pointing error from the truth against the target's apparent
//! direction ([`crate::plot::pointing::PointingError`], as `adcs-hil plot` computes it).

use super::fly::{finish, Status, Summary};
use super::{LoopKind, Requirements};
use crate::config::LoadedConfig;
use crate::devices::DeviceId;
use crate::plot::pointing::PointingError;
use crate::plot::run::RunFolder;
use crate::record::table::Table;
use crate::simulation::RateSettle;
use adcs_fsw::config::FswConfig;
use adcs_fsw::flight::Flight;
use adcs_fsw::link::{Control, UdpLink};
use adcs_fsw::run::{modes_csv, RunOptions, Session};
use std::io::{BufRead, BufReader};
use std::net::SocketAddr;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The daemon's run folder inside the campaign run's folder.
pub const DAEMON_DIR: &str = "daemon";
/// The daemon's log (its stderr) in the campaign run's folder.
pub const DAEMON_LOG: &str = "daemon.log";

/// The daemon and its stdout (read to the end, so its summary never meets a closed pipe);
/// killed if the run ends before it exited (an error midway).
struct Reaped(Child, Option<BufReader<std::process::ChildStdout>>);

impl Drop for Reaped {
    fn drop(&mut self) {
        if matches!(self.0.try_wait(), Ok(None)) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
}

/// The daemon's stderr so far, for an error message.
fn log_tail(run_dir: &Path) -> String {
    let text = std::fs::read_to_string(run_dir.join(DAEMON_LOG)).unwrap_or_default();
    let lines: Vec<&str> = text.lines().rev().take(5).collect();
    lines.into_iter().rev().collect::<Vec<_>>().join(" | ")
}

/// Starts the daemon on `config` into `out`; returns it and its unit and control ports.
fn start_daemon(
    config: &Path,
    out: &Path,
    run_dir: &Path,
    duration_s: f64,
) -> Result<(Reaped, SocketAddr, SocketAddr), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find adcs-hil itself: {e}"))?;
    let log = std::fs::File::create(run_dir.join(DAEMON_LOG))
        .map_err(|e| format!("{}: {e}", run_dir.join(DAEMON_LOG).display()))?;
    let mut child = Command::new(exe)
        .arg("run")
        .arg(config)
        .args(["--clock", "lockstep", "--force", "--out"])
        .arg(out)
        // it runs until the flight software stops it; the margin is never reached
        .args(["--duration", &format!("{}", duration_s + 60.0)])
        .args(["--unit-udp", "127.0.0.1:0", "--control-udp", "127.0.0.1:0"])
        .env("RUST_LOG", "warn")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::from(log))
        .spawn()
        .map_err(|e| format!("cannot start the daemon: {e}"))?;
    let mut stdout = BufReader::new(child.stdout.take().expect("stdout is piped"));
    let mut line = String::new();
    stdout
        .read_line(&mut line)
        .map_err(|e| format!("the daemon's ready line: {e}"))?;
    let daemon = Reaped(child, Some(stdout));
    let field = |k: &str| -> Result<SocketAddr, String> {
        line.split_whitespace()
            .find_map(|w| w.strip_prefix(k))
            .ok_or_else(|| {
                format!(
                    "the daemon did not start (ready line {:?}; its log: {})",
                    line.trim(),
                    log_tail(run_dir)
                )
            })?
            .parse()
            .map_err(|e| format!("the daemon's {k}: {e}"))
    };
    Ok((daemon, field("unit-udp=")?, field("control-udp=")?))
}

/// Flies `duration_s` of the closed loop; writes `modes.csv` into `out`.
fn fly_fsw(
    unit: SocketAddr,
    control: SocketAddr,
    out: &Path,
    duration_s: f64,
) -> Result<(), String> {
    fn e(w: &'static str) -> impl Fn(adcs_fsw::link::LinkError) -> String {
        move |x| format!("{w}: {x}")
    }
    let mut link = UdpLink::connect(unit, Duration::from_secs(5), 2).map_err(e("the unit"))?;
    let mut control =
        Control::connect(control, Duration::from_secs(60)).map_err(e("the control port"))?;
    let mut flight = Flight::new(FswConfig::default())?;
    flight.verbose = false;
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut session = Session::start(&mut link, Some(&mut control))?;
    let flown = session.fly(
        &mut flight,
        &mut link,
        Some(&mut control),
        Some(duration_s),
        &opts,
    );
    if let Some(offset_ms) = session.sim_offset_ms() {
        let p = out.join(crate::daemon::recorder::MODES_CSV);
        std::fs::write(&p, modes_csv(&flight, offset_ms))
            .map_err(|x| format!("{}: {x}", p.display()))?;
    }
    let stopped = control.stop().map_err(e("stopping the daemon"));
    flown.map_err(|x| format!("the flight software: {x}"))?;
    stopped
}

/// Waits up to a minute for the daemon to exit after its stop; its status must be success.
fn wait_daemon(mut d: Reaped, run_dir: &Path) -> Result<(), String> {
    // its summary, to the end (the pipe closes when it exits)
    if let Some(mut out) = d.1.take() {
        let mut rest = String::new();
        let _ = std::io::Read::read_to_string(&mut out, &mut rest);
    }
    let t0 = Instant::now();
    loop {
        match d.0.try_wait() {
            Ok(Some(st)) if st.success() => return Ok(()),
            Ok(Some(st)) => {
                return Err(format!(
                    "the daemon ended with {st} (its log: {})",
                    log_tail(run_dir)
                ))
            }
            Ok(None) if t0.elapsed() < Duration::from_secs(60) => {
                std::thread::sleep(Duration::from_millis(20))
            }
            Ok(None) => return Err("the daemon did not exit within 60 s of its stop".into()),
            Err(e) => return Err(format!("waiting for the daemon: {e}")),
        }
    }
}

fn numbers(t: &Table, c: &str) -> Result<Vec<f64>, String> {
    t.numbers(c).map_err(|e| e.to_string())
}

/// Flies run `index` through the daemon and the flight software; the summary from the records.
pub fn fly(
    loaded: &LoadedConfig,
    run_dir: &Path,
    index: usize,
    duration_s: f64,
    detumble_rate_radps: f64,
    req: &Requirements,
) -> Result<Summary, String> {
    let config = Path::new(&loaded.file);
    let out = run_dir.join(DAEMON_DIR);
    let (daemon, unit, control) = start_daemon(config, &out, run_dir, duration_s)?;
    fly_fsw(unit, control, &out, duration_s)?;
    wait_daemon(daemon, run_dir)?;

    let run = RunFolder::read(&out, Some(config)).map_err(|e| e.to_string())?;
    let (Some(truth), Some(devices)) = (&run.truth, &run.devices) else {
        return Err(format!("{}: no truth.csv or devices.csv", out.display()));
    };
    let t = numbers(truth, "t_s")?;
    let w = [
        numbers(truth, "wx_radps")?,
        numbers(truth, "wy_radps")?,
        numbers(truth, "wz_radps")?,
    ];
    let h = [
        numbers(truth, "h1_nms")?,
        numbers(truth, "h2_nms")?,
        numbers(truth, "h3_nms")?,
    ];
    if t.is_empty() {
        return Err(format!("{}: truth.csv has no row", out.display()));
    }
    let rate = |i: usize| (w[0][i] * w[0][i] + w[1][i] * w[1][i] + w[2][i] * w[2][i]).sqrt();
    let mut settle = RateSettle::new(detumble_rate_radps);
    let mut st_limit = RateSettle::new(loaded.config.devices.star_tracker.max_rate_radps);
    let mut peak_h = 0.0_f64;
    for i in 0..t.len() {
        settle.rate(t[i], rate(i));
        st_limit.rate(t[i], rate(i));
        for hk in &h {
            // (not `max`: a NaN momentum must not vanish)
            if hk[i].abs() > peak_h || hk[i].is_nan() {
                peak_h = hk[i].abs();
            }
        }
    }
    let end_s = t[t.len() - 1];
    let dt = numbers(devices, "t_s")?;
    let st_valid = numbers(devices, "st_valid")?;
    let acquisition_s = dt
        .iter()
        .zip(&st_valid)
        .find(|(_, v)| **v > 0.5)
        .map(|(t, _)| *t);
    let mut faults_seen = Vec::new();
    for d in DeviceId::DEVICES {
        let col = format!("{}_faults", crate::record::prefix(d));
        let cells = devices.text(&col).map_err(|e| e.to_string())?;
        if cells.iter().any(|c| !c.is_empty()) {
            faults_seen.push(d.name().to_string());
        }
    }
    let events = Table::read_if_present(&out.join(crate::record::FAULT_EVENTS_CSV))
        .map_err(|e| e.to_string())?;
    let converged = run
        .marks()
        .map_err(|e| e.to_string())?
        .iter()
        .find(|m| m.label == "converged")
        .map(|m| m.t_s);
    let pointing = PointingError::from_run(&run, truth)
        .map_err(|e| e.to_string())?
        .filter(|p| p.rms_rows > 0 && converged.is_some());
    let summary = Summary {
        index,
        status: Status::Ok,
        error: None,
        loop_kind: LoopKind::DaemonFsw,
        simulated_s: end_s,
        detumble_rate_degps: detumble_rate_radps.to_degrees(),
        detumble_time_s: settle.settled_s(end_s),
        first_below_st_limit_s: st_limit.first_below_s,
        acquisition_time_s: acquisition_s,
        peak_wheel_momentum_nms: peak_h,
        pointing_converged_s: converged,
        pointing_rms_arcsec: pointing.as_ref().map(|p| p.rms_arcsec),
        pointing_max_arcsec: pointing.as_ref().map(|p| p.max_arcsec),
        initial_rate_degps: rate(0).to_degrees(),
        final_rate_degps: rate(t.len() - 1).to_degrees(),
        faults_seen,
        fault_edges: events.map_or(0, |e| e.len() as u64),
        requirements: Vec::new(),
        pass: false,
    };
    Ok(finish(summary, req))
}
