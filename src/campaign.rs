//! Monte Carlo campaigns: one scenario flown N times with dispersed values, each run in its own
//! folder, then aggregated.
//!
//! ```text
//! DIR/campaign.json           the manifest: config, dispersions, runs, seed, loop (re-running
//!                             the campaign into DIR must name the same ones)
//! DIR/runs/0007/config.toml   run 7's config, fully resolved (no `base`, absolute file paths,
//!                             the dispersed values written in): `adcs-hil simulate` replays it
//! DIR/runs/0007/dispersed.json   the draws of run 7 (every dispersed value, the faults drawn)
//! DIR/runs/0007/summary.json  the run's metrics and requirement verdicts, or its error
//! DIR/report/                 `campaign report`: report.md, report.json, the plots
//! DIR/slurm/                  the Slurm backend's job script, job ids and task logs
//! ```
//!
//! * [`dispersions`]: the dispersions file (keys resolved against the config schema, every
//!   distribution's whole support checked before any run starts) and the per-run draws.
//! * [`fly`]: one run (the library's [`crate::simulation::Simulation`], as `simulate`, or the
//!   daemon with the flight software: [`fly_daemon`]) and its [`fly::Summary`].
//! * [`report`]: percentiles, confidence intervals, the Wilson pass-rate interval, worst runs,
//!   the most influential dispersed parameter.
//! * [`plots`]: the report's histograms, CDFs and scatter (PNG).
//! * [`slurm`]: the job-array script and the `squeue`/`scontrol` status parsers.
//!
//! Determinism: run i's draws come from streams seeded by (campaign seed, i, key) with the
//! devices' generator ([`crate::devices::rng::DeviceRng`]), and the run itself is the seeded
//! simulation: run i is the same run on any machine and under either backend; `summary.json`
//! holds no wall-clock figure, so it is byte-identical between them.

pub mod dispersions;
pub mod fly;
pub mod fly_daemon;
pub mod plots;
pub mod report;
pub mod slurm;

use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Errors of a campaign (the dispersions file's own are [`crate::config::ConfigError`]s
/// naming its file, line and key).
#[derive(Debug, thiserror::Error)]
pub enum CampaignError {
    #[error(transparent)]
    Config(#[from] crate::config::ConfigError),
    #[error("{path}: {message}")]
    Io { path: String, message: String },
    #[error("{0}")]
    Invalid(String),
}

impl CampaignError {
    pub fn io(path: &Path, e: impl std::fmt::Display) -> Self {
        CampaignError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        }
    }
}

/// The closed loop a campaign flies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LoopKind {
    /// The unit's own Detumbling mode (B-dot, paper eq. 14) in-process from t = 0: what
    /// `adcs-hil simulate --controller bdot` flies.
    UnitDetumble,
    /// The product's closed loop: the daemon (`adcs-hil run`, lockstep, a child process)
    /// served over UDP to the reference flight software (`adcs_fsw`, in this process, with its
    /// PicSat defaults: the flight software does not know the dispersed truth). Detumble, rate
    /// damping, acquisition and pointing; what `scripts/run` flies.
    DaemonFsw,
}

impl LoopKind {
    pub const NAMES: &'static [&'static str] = &["unit_detumble", "daemon_fsw"];

    /// The name the dispersions file gives it.
    pub fn name(self) -> &'static str {
        match self {
            LoopKind::UnitDetumble => "unit_detumble",
            LoopKind::DaemonFsw => "daemon_fsw",
        }
    }

    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "unit_detumble" => Ok(LoopKind::UnitDetumble),
            "daemon_fsw" => Ok(LoopKind::DaemonFsw),
            _ => Err(format!(
                "`{s}` is not a loop; known: {}",
                Self::NAMES.join(", ")
            )),
        }
    }
}

/// Requirements each run is judged against (absent: not judged).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Requirements {
    /// Detumbled (|ω| below the campaign's detumble rate to the end) within this time, s.
    pub detumble_time_max_s: Option<f64>,
    /// The first valid star-tracker frame within this time, s.
    pub acquisition_time_max_s: Option<f64>,
    /// The largest wheel momentum of the run at most this, N·m·s.
    pub peak_wheel_momentum_max_nms: Option<f64>,
    /// |ω| at the end of the run at most this, deg/s.
    pub final_rate_max_degps: Option<f64>,
    /// Pointing error rms after convergence (tracker valid) at most this, arcsec
    /// (`daemon_fsw` only: the unit's B-dot does not point).
    pub pointing_rms_max_arcsec: Option<f64>,
}

/// `DIR/campaign.json`: what the campaign is. A second `campaign` into the same folder must
/// describe the same campaign (it then runs only the missing or failed runs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// The config file, absolute.
    pub config: PathBuf,
    /// The dispersions file, absolute.
    pub dispersions: PathBuf,
    /// The dispersions file's text when the campaign was made (a changed file is refused).
    pub dispersions_text: String,
    pub runs: usize,
    pub seed: u64,
    #[serde(rename = "loop")]
    pub loop_kind: LoopKind,
    pub duration_s: f64,
    /// Detumbled: |ω| below this to the end of the run, rad/s.
    pub detumble_rate_radps: f64,
    pub requirements: Requirements,
}

pub const MANIFEST: &str = "campaign.json";
pub const SUMMARY: &str = "summary.json";
pub const DISPERSED: &str = "dispersed.json";
pub const RUN_CONFIG: &str = "config.toml";

/// The folder of run `i`.
pub fn run_dir(dir: &Path, i: usize) -> PathBuf {
    dir.join("runs").join(format!("{i:04}"))
}

impl Manifest {
    pub fn read(dir: &Path) -> Result<Manifest, CampaignError> {
        let p = dir.join(MANIFEST);
        let text = std::fs::read_to_string(&p).map_err(|e| CampaignError::io(&p, e))?;
        serde_json::from_str(&text).map_err(|e| CampaignError::io(&p, e))
    }

    pub fn write(&self, dir: &Path) -> Result<(), CampaignError> {
        let text = serde_json::to_string_pretty(self).expect("a manifest serialises");
        write_atomic(&dir.join(MANIFEST), text.as_bytes())
    }
}

/// Writes `path` through a temporary file beside it and a rename: a reader (the report, a
/// status query, a re-submission) never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), CampaignError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes).map_err(|e| CampaignError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| CampaignError::io(path, e))
}

/// What a run's folder says about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RunState {
    /// No summary yet.
    Missing,
    Ok,
    Failed,
}

/// The state of run `i` (a summary that does not parse counts as missing: it is re-run).
pub fn run_state(dir: &Path, i: usize) -> RunState {
    let p = run_dir(dir, i).join(SUMMARY);
    match std::fs::read_to_string(&p)
        .ok()
        .and_then(|t| serde_json::from_str::<fly::Summary>(&t).ok())
    {
        None => RunState::Missing,
        Some(s) if s.status == fly::Status::Ok => RunState::Ok,
        Some(_) => RunState::Failed,
    }
}
