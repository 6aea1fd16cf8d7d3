//! One campaign run: its resolved config loaded as `simulate` loads a file, the same build
//! ([`scenario::build_for_run`], [`Simulation::from_parts`]) and step loop, no CSV written;
//! the run's metrics and requirement verdicts as a [`Summary`] (`summary.json`).

use super::{LoopKind, Requirements};
use crate::config::LoadedConfig;
use crate::devices::DeviceId;
use crate::scenario;
use crate::simulation::{RateSettle, Simulation};
use crate::time::ns_from_s;
use crate::unit::ControllerMode;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Ok,
    Failed,
}

/// One requirement's verdict.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    pub name: String,
    pub limit: f64,
    /// The run's value (`None`: never reached, e.g. never detumbled: a fail).
    pub value: Option<f64>,
    pub pass: bool,
}

/// A run's `summary.json`. No wall-clock figure: the same run gives the same bytes anywhere.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub index: usize,
    pub status: Status,
    /// Why the run failed (its error, or the panic message).
    pub error: Option<String>,
    #[serde(rename = "loop")]
    pub loop_kind: LoopKind,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// The detumble threshold (the campaign's `detumble_rate_degps`, by default the star
    /// tracker's rate limit), deg/s.
    pub detumble_rate_degps: f64,
    /// |ω| below the detumble threshold from this time to the end of the run, s.
    pub detumble_time_s: Option<f64>,
    /// |ω| below the star tracker's rate limit (`devices.star_tracker.max_rate_radps`, paper
    /// §6: 0.2 deg/s) for the first time, s.
    pub first_below_st_limit_s: Option<f64>,
    /// The first valid star-tracker frame (lost-in-space solved), s.
    pub acquisition_time_s: Option<f64>,
    /// Largest |h| of any wheel over the run, N·m·s.
    pub peak_wheel_momentum_nms: f64,
    /// The flight software's pointing converged (its own error below its hold threshold),
    /// s (`daemon_fsw`; `None` otherwise or never).
    pub pointing_converged_s: Option<f64>,
    /// Pointing error of the payload boresight to the target's apparent direction (truth),
    /// rms and max from convergence while the star tracker is valid, arcsec (`daemon_fsw`).
    pub pointing_rms_arcsec: Option<f64>,
    pub pointing_max_arcsec: Option<f64>,
    pub initial_rate_degps: f64,
    pub final_rate_degps: f64,
    /// Devices with a fault active at some step, in `DeviceId::DEVICES` order.
    pub faults_seen: Vec<String>,
    /// Fault injections and clears seen.
    pub fault_edges: u64,
    pub requirements: Vec<Verdict>,
    /// Every requirement passed (false for a failed run).
    pub pass: bool,
}

impl Summary {
    /// The summary of a run that did not complete.
    pub fn failed(index: usize, loop_kind: LoopKind, error: String) -> Summary {
        Summary {
            index,
            status: Status::Failed,
            error: Some(error),
            loop_kind,
            simulated_s: 0.0,
            detumble_rate_degps: 0.0,
            detumble_time_s: None,
            first_below_st_limit_s: None,
            acquisition_time_s: None,
            peak_wheel_momentum_nms: 0.0,
            pointing_converged_s: None,
            pointing_rms_arcsec: None,
            pointing_max_arcsec: None,
            initial_rate_degps: 0.0,
            final_rate_degps: 0.0,
            faults_seen: Vec::new(),
            fault_edges: 0,
            requirements: Vec::new(),
            pass: false,
        }
    }

    pub fn to_json(&self) -> String {
        let mut s = serde_json::to_string_pretty(self).expect("a summary serialises");
        s.push('\n');
        s
    }
}

fn judge(r: &Requirements, s: &Summary) -> Vec<Verdict> {
    let mut v = Vec::new();
    let mut add = |name: &str, limit: Option<f64>, value: Option<f64>| {
        if let Some(limit) = limit {
            v.push(Verdict {
                name: name.to_string(),
                limit,
                value,
                pass: value.is_some_and(|x| x <= limit),
            });
        }
    };
    add(
        "detumble_time_max_s",
        r.detumble_time_max_s,
        s.detumble_time_s,
    );
    add(
        "acquisition_time_max_s",
        r.acquisition_time_max_s,
        s.acquisition_time_s,
    );
    add(
        "peak_wheel_momentum_max_nms",
        r.peak_wheel_momentum_max_nms,
        Some(s.peak_wheel_momentum_nms),
    );
    add(
        "final_rate_max_degps",
        r.final_rate_max_degps,
        Some(s.final_rate_degps),
    );
    add(
        "pointing_rms_max_arcsec",
        r.pointing_rms_max_arcsec,
        s.pointing_rms_arcsec,
    );
    v
}

/// Judges `s` against `r` and sets its verdicts and `pass`.
pub fn finish(mut s: Summary, r: &Requirements) -> Summary {
    s.requirements = judge(r, &s);
    s.pass = s.requirements.iter().all(|v| v.pass);
    s
}

/// Flies run `index` (its config loaded from `run_dir/config.toml`) for `duration_s`; an
/// error ends it as a failed run. `daemon_fsw` records the daemon's run in `run_dir/daemon/`.
pub fn fly(
    loaded: &LoadedConfig,
    run_dir: &std::path::Path,
    index: usize,
    loop_kind: LoopKind,
    duration_s: f64,
    detumble_rate_radps: f64,
    req: &Requirements,
) -> Summary {
    let result = match loop_kind {
        LoopKind::UnitDetumble => fly_inner(
            loaded,
            index,
            loop_kind,
            duration_s,
            detumble_rate_radps,
            req,
        ),
        LoopKind::DaemonFsw => {
            super::fly_daemon::fly(loaded, run_dir, index, duration_s, detumble_rate_radps, req)
        }
    };
    match result {
        Ok(s) => s,
        Err(e) => Summary::failed(index, loop_kind, e),
    }
}

fn fly_inner(
    loaded: &LoadedConfig,
    index: usize,
    loop_kind: LoopKind,
    duration_s: f64,
    detumble_rate_radps: f64,
    req: &Requirements,
) -> Result<Summary, String> {
    let c = &loaded.config;
    let built = scenario::build_for_run(loaded, duration_s).map_err(|e| e.to_string())?;
    let mode = match loop_kind {
        LoopKind::UnitDetumble => ControllerMode::Bdot,
        LoopKind::DaemonFsw => return Err("the daemon loop is flown by fly_daemon".into()),
    };
    let mut sim = Simulation::from_parts(c, built.spacecraft, built.plant, Some(mode))
        .map_err(|e| e.to_string())?;
    let dt_ns = sim.plant().attitude_step_ns();
    let n_steps = (ns_from_s(duration_s) + dt_ns - 1) / dt_ns;
    let mut settle = RateSettle::new(detumble_rate_radps);
    let mut st_limit = RateSettle::new(c.devices.star_tracker.max_rate_radps);
    let w0 = sim.rate_radps();
    settle.rate(0.0, w0);
    st_limit.rate(0.0, w0);
    let mut acquisition_s = None;
    let mut peak_h = 0.0_f64;
    let mut seen = [false; 10];
    let mut prev = [0u32; 10];
    let mut edges = 0u64;
    for _ in 0..n_steps {
        let t_s = sim.time().as_seconds();
        let s = *sim
            .step()
            .map_err(|e| format!("in the step from t = {t_s} s: {e}"))?;
        if acquisition_s.is_none() && s.star_tracker.valid {
            acquisition_s = Some(s.t.as_seconds());
        }
        for (k, f) in s.faults.iter().enumerate() {
            if f.0 != 0 {
                seen[k] = true;
            }
            edges += u64::from((f.0 ^ prev[k]).count_ones());
            prev[k] = f.0;
        }
        for h in &sim.plant().attitude().h_wheels_nms {
            // (not `max`: a NaN momentum must not vanish; the plant never holds one)
            if h.abs() > peak_h || h.is_nan() {
                peak_h = h.abs();
            }
        }
        let (t, w) = (sim.time().as_seconds(), sim.rate_radps());
        settle.rate(t, w);
        st_limit.rate(t, w);
    }
    let end_s = sim.time().as_seconds();
    let summary = Summary {
        index,
        status: Status::Ok,
        error: None,
        loop_kind,
        simulated_s: end_s,
        detumble_rate_degps: detumble_rate_radps.to_degrees(),
        detumble_time_s: settle.settled_s(end_s),
        first_below_st_limit_s: st_limit.first_below_s,
        acquisition_time_s: acquisition_s,
        peak_wheel_momentum_nms: peak_h,
        pointing_converged_s: None,
        pointing_rms_arcsec: None,
        pointing_max_arcsec: None,
        initial_rate_degps: w0.to_degrees(),
        final_rate_degps: sim.rate_radps().to_degrees(),
        faults_seen: DeviceId::DEVICES
            .iter()
            .zip(seen)
            .filter(|(_, s)| *s)
            .map(|(d, _)| d.name().to_string())
            .collect(),
        fault_edges: edges,
        requirements: Vec::new(),
        pass: false,
    };
    Ok(finish(summary, req))
}
