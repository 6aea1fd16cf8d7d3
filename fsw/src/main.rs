//! `adcs-fsw`: the reference flight software, flying the unit over the wire.
//!
//! ```text
//! adcs-fsw --link udp://127.0.0.1:47000 --control udp://127.0.0.1:47001 --duration 20000
//! ```

use std::net::SocketAddr;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use adcs_fsw::config::FswConfig;
use adcs_fsw::flight::Flight;
use adcs_fsw::link::{parse_serial, parse_udp, Control, SerialLink, UdpLink, UnitLink};
use adcs_fsw::run::{modes_csv, summary_text, RunOptions, Session};
use clap::Parser;

/// Reference ADCS flight software for the iADCS-100: B-dot detumble, MEKF, target pointing
/// at β Pictoris, with the unit in Measurement mode.
///
/// Example (OILS in lockstep against `adcs-hil run hil-config/picsat.toml --clock lockstep`):
///   adcs-fsw --link udp://127.0.0.1:47000 --control udp://127.0.0.1:47001 --duration 20000 --stop
#[derive(Parser, Debug)]
#[command(name = "adcs-fsw", version)]
struct Args {
    /// The unit: udp://HOST:PORT (the daemon's unit port), serial:PATH[@BAUD] (a UART, default
    /// 115200 baud) or can:IFACE[@BITRATE][,fd] (SocketCAN, classic or FD; the interface set
    /// up outside).
    #[arg(long)]
    link: String,
    /// Lockstep: the simulator's control port, udp://HOST:PORT. The flight software advances
    /// the simulation to each of its cycles (`RunUntil`).
    #[arg(long)]
    control: Option<String>,
    /// Configuration TOML (every key optional; defaults: PicSat).
    #[arg(long)]
    config: Option<PathBuf>,
    /// Simulated seconds to fly (default: until the link fails).
    #[arg(long)]
    duration: Option<f64>,
    /// With --control: stop the simulation at the end (the daemon flushes and exits).
    #[arg(long)]
    stop: bool,
    /// No live status line.
    #[arg(long)]
    quiet: bool,
    /// With --control: write the mode changes to this CSV at the end (`t_s,event,mode,why`, at
    /// simulation time; `adcs-hil plot` marks them), e.g. the run folder's modes.csv.
    #[arg(long)]
    modes: Option<PathBuf>,
    /// Reply timeout, s.
    #[arg(long, default_value_t = 2.0)]
    timeout: f64,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("adcs-fsw: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let cfg = match &args.config {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            FswConfig::from_toml(&text, &p.display().to_string())?
        }
        None => FswConfig::default(),
    };
    if !(args.timeout.is_finite() && args.timeout > 0.0) {
        return Err(format!("--timeout {}: must be > 0", args.timeout));
    }
    let timeout = Duration::from_secs_f64(args.timeout);
    let mut link: Box<dyn UnitLink> = if args.link.starts_with("can:") {
        let (iface, fd) = adcs_fsw::link_can::parse_can(&args.link)?;
        Box::new(
            adcs_fsw::link_can::CanLink::open(&iface, fd, timeout, 2).map_err(|e| e.to_string())?,
        )
    } else if args.link.starts_with("serial:") {
        let (path, baud) = parse_serial(&args.link)?;
        Box::new(SerialLink::open(&path, baud, timeout, 2).map_err(|e| e.to_string())?)
    } else {
        let unit: SocketAddr = parse_udp(&args.link)?;
        Box::new(UdpLink::connect(unit, timeout, 2).map_err(|e| e.to_string())?)
    };
    let mut control = match &args.control {
        Some(c) => Some(
            // A RunUntil of a slow simulation may take long: a generous timeout.
            Control::connect(parse_udp(c)?, timeout.max(Duration::from_secs(60)))
                .map_err(|e| e.to_string())?,
        ),
        None => None,
    };
    let mut flight = Flight::new(cfg)?;
    let opts = RunOptions {
        duration_s: args.duration,
        status: !args.quiet,
        ..RunOptions::default()
    };
    if args.modes.is_some() && control.is_none() {
        return Err("--modes needs --control (the simulation time comes from lockstep)".into());
    }
    let result = Session::start(link.as_mut(), control.as_mut()).and_then(|mut s| {
        let r = s.fly(
            &mut flight,
            link.as_mut(),
            control.as_mut(),
            opts.duration_s,
            &opts,
        );
        if let (Some(path), Some(off)) = (&args.modes, s.sim_offset_ms()) {
            std::fs::write(path, modes_csv(&flight, off))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
        r
    });
    print!("{}", summary_text(&flight));
    if args.stop {
        if let Some(c) = control.as_mut() {
            c.stop().map_err(|e| format!("control: Stop: {e}"))?;
        }
    }
    result
}
