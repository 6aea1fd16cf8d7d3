//! `adcs-hil simulate FILE [--out DIR] [--duration S] [--controller none|bdot]`: batch
//! simulation of a scenario: plant, devices, the configured fault schedule and (optionally) the
//! in-process B-dot detumble, writing `DIR/truth.csv`, `DIR/devices.csv` and
//! `DIR/fault_events.csv` (see `adcs_hil::record`) and a summary. A write error, or the plant
//! stopping midway, ends the run with an error after the rows so far are flushed. SIGINT or
//! SIGTERM stops the run at the next step boundary: the rows so far are flushed, the summary
//! printed, and the exit status is 130 or 143 (see `signal`). `DIR` holds only the run's files:
//! a folder with a previous run is replaced only with `--force`, one with other files never
//! (`adcs_hil::record::run_folder`).

use super::signal;
use adcs_hil::record::{Escaped, RecordError, Recorder, TruthGeometry};
use adcs_hil::scenario;
use adcs_hil::simulation::{RateSettle, Simulation};
use adcs_hil::time::ns_from_s;
use adcs_hil::unit::ControllerMode;
use anyhow::Result;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  adcs-hil simulate hil-config/picsat.toml --out out/picsat          # one orbit, actuators idle\n  adcs-hil simulate builtin:picsat --controller bdot --duration 7200 --out out/detumble --force\n  adcs-hil simulate hil-config/picsat.toml --torque-budget           # the paper's Figure 13 as a table"
)]
pub struct Args {
    /// Scenario TOML file, or `builtin:NAME` (e.g. `builtin:picsat`).
    pub file: PathBuf,
    /// Output folder (created if needed). It must be new, empty, or hold a previous run,
    /// which only `--force` replaces; a folder with other files is refused.
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Replace the previous run in the output folder (never other files).
    #[arg(long, overrides_with = "force")]
    pub force: bool,
    /// Override the scenario duration, s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// In-process controller, overriding `[controller].mode`: `none` (actuators idle) or
    /// `bdot` (detumble, paper eq. 14).
    #[arg(long)]
    pub controller: Option<ControllerMode>,
    /// Print the disturbance-torque budget (RMS and max of each term, worst ‖I⁻¹T_dst‖) over
    /// the run instead of writing the truth CSV.
    #[arg(long)]
    pub torque_budget: bool,
}

pub fn run(a: Args) -> Result<()> {
    let loaded = adcs_hil::config::load(&a.file)?;
    let c = &loaded.config;
    let duration_s = a.duration.unwrap_or(c.scenario.duration_s);
    if !(duration_s.is_finite()
        && duration_s > 0.0
        && duration_s <= adcs_hil::config::MAX_DURATION_S)
    {
        anyhow::bail!(
            "--duration must be in (0, {}] s, got {duration_s}",
            adcs_hil::config::MAX_DURATION_S
        );
    }
    if a.duration.is_some() {
        // The run takes whole attitude steps: a duration between two is refused, not rounded.
        let (_, att_ns) = c.integration.steps_ns();
        if let Some(m) = adcs_hil::config::not_whole_steps(duration_s, att_ns) {
            anyhow::bail!(
                "--duration {} s is not a whole number of attitude steps of {} s (integration.attitude_step_s; {m})",
                adcs_hil::config::fmt_num(duration_s),
                c.integration.attitude_step_s
            );
        }
    }
    if a.torque_budget {
        return super::torque_budget::run(&loaded, duration_s);
    }
    let note = loaded.defaults_note();
    if let Some(n) = &note {
        tracing::warn!("{n}");
    }
    // The same build as check-config: domains, plant, environment, then the devices.
    let built = scenario::build_for_run(&loaded, duration_s)?;
    for w in &built.warnings {
        tracing::warn!("{w}");
    }
    let mut sim = Simulation::from_parts(c, built.spacecraft, built.plant, a.controller)?;
    let mut rec = Recorder::open_run(&a.out, a.force, TruthGeometry::from_config(c)?)?;
    signal::install();

    let dt_ns = sim.plant().attitude_step_ns();
    let every = |s: f64| (ns_from_s(s) / dt_ns).max(1);
    let (truth_every, dev_every) = (every(c.output.truth_step_s), every(c.output.devices_step_s));
    // (duration ≤ MAX_DURATION_S = 3.2e17 ns: no overflow)
    let n_steps = (ns_from_s(duration_s) + dt_ns - 1) / dt_ns;
    let body = sim.plant().body().clone();
    let s0 = *sim.plant().attitude();
    let (h0, e0) = (body.angular_momentum_i_nms(&s0), body.kinetic_energy_j(&s0));
    // The detumble target: the star tracker's rate limit (paper §6: 0.2 deg/s by default).
    let st_limit_degps = c.devices.star_tracker.max_rate_radps.to_degrees();
    let mut stats = RunStats::new(c.devices.star_tracker.max_rate_radps);
    stats.settle.rate(0.0, sim.rate_radps());
    let started = Instant::now();
    let mut bar = super::progress::Progress::new("simulate", duration_s);

    let mut last_truth_ns = None;
    // (signal, steps taken) when a stop signal ended the run early.
    let mut stopped: Option<(i32, i64)> = None;
    let mut flushed = Instant::now();
    let run = (|| -> Result<()> {
        for k in 0..=n_steps {
            // At most a second of rows is lost to a kill.
            if flushed.elapsed() >= Duration::from_secs(1) {
                rec.flush()?;
                flushed = Instant::now();
            }
            if let Some(sig) = signal::pending().filter(|_| k < n_steps) {
                // A step boundary: record the state reached, unless that row is written.
                let t = sim.truth();
                if last_truth_ns != Some(t.t_ns) {
                    rec.truth(&t)?;
                    stats.altitude(t.r_gcrf_m.norm() - adcs_hil::constants::WGS84_A_M);
                }
                stopped = Some((sig, k));
                break;
            }
            if k % truth_every == 0 || k == n_steps {
                let t = sim.truth();
                rec.truth(&t)?;
                last_truth_ns = Some(t.t_ns);
                stats.altitude(t.r_gcrf_m.norm() - adcs_hil::constants::WGS84_A_M);
            }
            if k < n_steps {
                let s = match sim.step() {
                    Ok(s) => *s,
                    Err(e) => {
                        // The plant stopped in this step: its device sample and the truth it
                        // stopped at are recorded before the error ends the run.
                        if let Some(s) = sim.last_sample() {
                            let s = *s;
                            stats.edges += rec.fault_edges(&s)?;
                            rec.devices(&s)?;
                        }
                        let t = sim.truth();
                        if last_truth_ns != Some(t.t_ns) {
                            rec.truth(&t)?;
                        }
                        return Err(anyhow::Error::new(e).context(format!(
                            "the run ended at t = {} s (rows up to it are in {})",
                            t.t_ns as f64 * 1e-9,
                            a.out.display()
                        )));
                    }
                };
                stats.edges += rec.fault_edges(&s)?;
                if k % dev_every == 0 {
                    rec.devices(&s)?;
                }
                stats.settle.rate(sim.time().as_seconds(), sim.rate_radps());
                bar.set(sim.time().as_seconds());
                if k >= n_steps - n_steps / 10 {
                    stats.tail_sum += sim.rate_radps();
                    stats.tail_n += 1;
                }
            }
        }
        Ok(())
    })();
    bar.finish();
    if let Err(e) = run {
        // Keep what was recorded up to the failure. A failing flush is reported too, unless
        // the failure was a write (the disk is full: its cause is said once, first).
        return Err(match rec.flush() {
            Ok(()) => e,
            Err(_) if e.downcast_ref::<RecordError>().is_some() => e,
            Err(f) => e.context(format!("and flushing the recorded rows failed: {f}")),
        });
    }
    let files = rec.finish()?;
    let wall = started.elapsed().as_secs_f64();
    let s1 = *sim.plant().attitude();
    let sim_s = sim.time().as_seconds();

    println!(
        "adcs-hil simulate: {} ({})",
        Escaped(&c.scenario.name),
        Escaped(&loaded.file)
    );
    println!(
        "  epoch            {} UTC, simulated {sim_s} s",
        c.scenario.epoch_utc
    );
    println!(
        "  steps            {} attitude (RK4, {} s), {} orbit (DOP853, {} s)",
        stopped.map_or(n_steps, |(_, k)| k),
        c.integration.attitude_step_s,
        sim.plant().orbit().time_ns() / sim.plant().orbit().step_ns(),
        c.integration.orbit_step_s
    );
    println!(
        "  wall time        {wall:.3} s ({:.0}× real time)",
        sim_s / wall.max(1e-9)
    );
    println!(
        "  altitude         {:.1} … {:.1} km (above the WGS84 equatorial radius)",
        stats.alt_min / 1e3,
        stats.alt_max / 1e3
    );
    if let Some((sig, k)) = stopped {
        println!(
            "  stopped          by {} after {k} of {n_steps} steps: the files hold the run to t = {sim_s} s",
            signal::name(sig)
        );
    }
    let controller = if sim.detumble().is_some() {
        "the unit's Detumbling mode (B-dot, in-process)"
    } else {
        "none (actuators idle)"
    };
    println!("  controller       {controller}");
    let tail = if stats.tail_n > 0 {
        format!(
            "mean over the last 10 % of the run {:.4}",
            (stats.tail_sum / stats.tail_n as f64).to_degrees()
        )
    } else if stopped.is_some() {
        "stopped before the last 10 % of the run".to_string()
    } else {
        "no step in the last 10 % of the run".to_string()
    };
    println!(
        "  body rate        |ω| {:.4} → {:.4} deg/s ({tail})",
        s0.omega_a_radps.norm().to_degrees(),
        s1.omega_a_radps.norm().to_degrees(),
    );
    match (stats.settle.first_below_s, stats.settle.settled_s(sim_s)) {
        (Some(first), Some(settled)) => println!(
            "  detumble         |ω| < {st_limit_degps:.3} deg/s (star-tracker limit) first at {first:.1} s, for good after {settled:.1} s"
        ),
        (Some(first), None) => println!(
            "  detumble         |ω| < {st_limit_degps:.3} deg/s first at {first:.1} s, above it again at the end"
        ),
        (None, _) => println!("  detumble         |ω| never below {st_limit_degps:.3} deg/s"),
    }
    println!(
        "  momentum, energy |ΔH_eci|/|H| {:.2e}, ΔE/E {:+.2e} (changed by the disturbance and control torques)",
        (body.angular_momentum_i_nms(&s1) - h0).norm() / h0.norm().max(f64::MIN_POSITIVE),
        (body.kinetic_energy_j(&s1) - e0) / e0.max(f64::MIN_POSITIVE)
    );
    println!(
        "  faults           {} scheduled, {} edges logged, {} schedule errors",
        c.devices.faults.len(),
        stats.edges,
        sim.schedule_errors()
    );
    println!(
        "  rejected steps   {} (non-finite torque or state: the step was taken torque-free)",
        sim.plant().rejected_steps()
    );
    if sim.plant().rejected_steps() > 0 || sim.schedule_errors() > 0 {
        // (tracing writes to stderr)
        tracing::warn!(
            rejected_steps = sim.plant().rejected_steps(),
            schedule_errors = sim.schedule_errors(),
            "the run had rejected steps or fault-schedule errors: check the inputs"
        );
    }
    println!(
        "  non-finite       {} sensor readings (flagged invalid, zeroed)",
        sim.non_finite_readings()
    );
    if let Some(n) = &note {
        println!("  defaults         {n}");
    }
    if built.warnings.is_empty() {
        println!("  warnings         none (every model inside its domain)");
    } else {
        println!("  warnings         {}", built.warnings.len());
        for w in &built.warnings {
            println!("    - {w}");
        }
    }
    for (name, (path, rows)) in [
        ("truth", &files.truth),
        ("devices", &files.devices),
        ("fault events", &files.fault_events),
    ] {
        println!(
            "  {name:<16} {} ({rows} rows)",
            Escaped(&path.to_string_lossy())
        );
    }
    Ok(())
}

struct RunStats {
    alt_min: f64,
    alt_max: f64,
    settle: RateSettle,
    edges: usize,
    tail_sum: f64,
    tail_n: u64,
}

impl RunStats {
    fn new(limit_radps: f64) -> Self {
        Self {
            alt_min: f64::INFINITY,
            alt_max: f64::NEG_INFINITY,
            settle: RateSettle::new(limit_radps),
            edges: 0,
            tail_sum: 0.0,
            tail_n: 0,
        }
    }

    fn altitude(&mut self, alt_m: f64) {
        self.alt_min = self.alt_min.min(alt_m);
        self.alt_max = self.alt_max.max(alt_m);
    }
}
