//! `adcs-hil replay RUN_DIR`: re-runs a recorded daemon run's accepted commands against a
//! fresh plant and checks that `truth.csv` comes out bit for bit the same.
//!
//! The run folder's `run.toml` names the config (and the build span); `commands.csv` holds
//! every accepted command with the number of steps completed when it was handled. The replay
//! builds the same plant and unit ([`super::build_unit`]), steps the same
//! [`DaemonStepper`](super::stepper::DaemonStepper) without links, applies each command before
//! the step it preceded in the run, and records into a scratch folder with the same recorder.
//! Then the two `truth.csv` files are compared row by row over the recorded rows: the result is
//! [`Verdict::Identical`] or the first row that differs. A recording cut short (a `kill -9`)
//! replays up to its last truth row.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use iadcs_protocol::{sim, unit, CommandId};

use super::messages::{Body, CommandSet, Output, Request};
use super::recorder::{RunRecorder, COMMANDS_CSV};
use super::stepper::DaemonStepper;
use super::{Shared, StartError, RUN_TOML};
use crate::link::Peer;
use crate::rt::step_loop::{Outbox, Stepper};

/// One recorded command.
#[derive(Debug, Clone, PartialEq)]
pub struct Recorded {
    pub step: u64,
    pub set: CommandSet,
    pub id: CommandId,
    pub payload: Vec<u8>,
}

/// What `run.toml` says.
#[derive(Debug, Clone, PartialEq)]
pub struct RunMeta {
    pub config: PathBuf,
    pub attitude_step_ns: i64,
    pub build_duration_s: f64,
}

/// The outcome of a replay.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    Identical {
        rows: usize,
    },
    /// The first row (1-based, header excluded) that differs, with both lines.
    Differs {
        row: usize,
        recorded: String,
        replayed: String,
    },
}

fn bad(path: &Path, line: usize, m: impl std::fmt::Display) -> StartError {
    StartError::Other(format!("{}:{line}: {m}", path.display()))
}

/// Reads `run.toml`.
pub fn read_meta(dir: &Path) -> Result<RunMeta, StartError> {
    let path = dir.join(RUN_TOML);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        bad(
            &path,
            0,
            format!("cannot read ({e}); is this a daemon run folder?"),
        )
    })?;
    let t: toml::Table = text.parse().map_err(|e| bad(&path, 0, e))?;
    let config = t
        .get("config")
        .and_then(|v| v.as_str())
        .ok_or_else(|| bad(&path, 0, "no `config`"))?;
    let dt = t
        .get("attitude_step_ns")
        .and_then(|v| v.as_integer())
        .ok_or_else(|| bad(&path, 0, "no `attitude_step_ns`"))?;
    let build = t
        .get("build_duration_s")
        .and_then(|v| v.as_float())
        .ok_or_else(|| bad(&path, 0, "no `build_duration_s`"))?;
    Ok(RunMeta {
        config: PathBuf::from(config),
        attitude_step_ns: dt,
        build_duration_s: build,
    })
}

fn unhex(s: &str) -> Option<Vec<u8>> {
    if !s.len().is_multiple_of(2) {
        return None;
    }
    (0..s.len())
        .step_by(2)
        .map(|i| u8::from_str_radix(s.get(i..i + 2)?, 16).ok())
        .collect()
}

/// Reads `commands.csv` (every row checked; a malformed row is an error naming it).
pub fn read_commands(dir: &Path) -> Result<Vec<Recorded>, StartError> {
    let path = dir.join(COMMANDS_CSV);
    let text = read_whole_rows(&path)?;
    let mut v = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 6 {
            return Err(bad(
                &path,
                i + 1,
                format!("expected 6 fields, got {}", f.len()),
            ));
        }
        let step: u64 = f[0]
            .parse()
            .map_err(|_| bad(&path, i + 1, format!("step `{}` is not a count", f[0])))?;
        let set = match f[2] {
            "unit" => CommandSet::Unit,
            "sim" => CommandSet::Sim,
            s => return Err(bad(&path, i + 1, format!("unknown set `{s}`"))),
        };
        let id = unhex(f[4])
            .filter(|b| b.len() == 2)
            .map(|b| CommandId::new(b[0], b[1]))
            .ok_or_else(|| bad(&path, i + 1, format!("id `{}` is not 4 hex digits", f[4])))?;
        let payload = unhex(f[5])
            .ok_or_else(|| bad(&path, i + 1, format!("payload `{}` is not hex", f[5])))?;
        if v.last().is_some_and(|p: &Recorded| p.step > step) {
            return Err(bad(&path, i + 1, "steps go backwards"));
        }
        v.push(Recorded {
            step,
            set,
            id,
            payload,
        });
    }
    Ok(v)
}

/// The truth rows of a `truth.csv` (header dropped).
fn truth_rows(path: &Path) -> Result<Vec<String>, StartError> {
    let text = read_whole_rows(path)?;
    Ok(text.lines().skip(1).map(str::to_string).collect())
}

/// A recorded CSV's whole rows; a row torn by a `kill -9` (no newline) is dropped and logged.
fn read_whole_rows(path: &Path) -> Result<String, StartError> {
    let mut text = std::fs::read_to_string(path).map_err(|e| bad(path, 0, e))?;
    let (whole, torn) = crate::record::whole_rows(&text);
    if !torn.is_empty() {
        let line = whole.lines().count() + 1;
        tracing::warn!(
            "{}:{line}: the last row has no newline (the recorder was killed while writing \
             it); dropped {} bytes",
            path.display(),
            torn.len()
        );
        text.truncate(whole.len());
    }
    Ok(text)
}

/// Replays `dir` into `scratch` (created; a previous replay there is replaced) and compares.
pub fn replay(dir: &Path, scratch: &Path) -> Result<Verdict, StartError> {
    let meta = read_meta(dir)?;
    let commands = read_commands(dir)?;
    let recorded = truth_rows(&dir.join(crate::record::TRUTH_CSV))?;
    let last_t_s: f64 = recorded
        .last()
        .and_then(|l| l.split(',').next())
        .and_then(|t| t.parse().ok())
        .ok_or_else(|| {
            bad(
                &dir.join(crate::record::TRUTH_CSV),
                0,
                "no truth rows to replay",
            )
        })?;
    let loaded = crate::config::load(&meta.config)
        .map_err(|e| StartError::Other(format!("the run's config: {e}")))?;
    let (sim, unit) = super::build_unit(&loaded, meta.build_duration_s)?;
    if sim.plant().attitude_step_ns() != meta.attitude_step_ns {
        return Err(StartError::Other(format!(
            "{} now has an attitude step of {} ns, the run had {} ns: the config changed",
            meta.config.display(),
            sim.plant().attitude_step_ns(),
            meta.attitude_step_ns
        )));
    }
    let n_steps = (crate::time::ns_from_s(last_t_s) / meta.attitude_step_ns).max(0) as u64;

    crate::record::run_folder::prepare(scratch, super::recorder::FILES, true)?;
    let mut rec = RunRecorder::create(scratch, super::truth_geometry(&loaded.config)?)?;
    let (rec_tx, mut rec_rx) = rtrb::RingBuffer::new(4096);
    let (out_tx, mut out_rx) = rtrb::RingBuffer::<Output>::new(4096);
    let mut out = Outbox::new(out_tx);
    let output = loaded.config.output.clone();
    let mut st = DaemonStepper::new(sim, unit, &output, rec_tx, Arc::new(Shared::default()));
    let mut next = commands.iter().peekable();
    let drain = |rec: &mut RunRecorder,
                 rx: &mut rtrb::Consumer<super::messages::RecordMsg>|
     -> Result<(), StartError> {
        while let Ok(m) = rx.pop() {
            rec.record(m)?;
        }
        Ok(())
    };
    for k in 0..=n_steps {
        while let Some(c) = next.next_if(|c| c.step == k) {
            let body = match c.set {
                CommandSet::Unit => unit::Command::decode(c.id, &c.payload).map(Body::Unit),
                CommandSet::Sim => sim::Command::decode(c.id, &c.payload).map(Body::Sim),
            }
            .map_err(|e| {
                StartError::Other(format!("recorded command {} at step {k}: {e}", c.id))
            })?;
            st.handle(
                Request {
                    peer: Peer::Serial,
                    seq: 0,
                    body,
                },
                &mut out,
            );
        }
        if k < n_steps {
            st.step(&mut out).map_err(|_| {
                StartError::Other(format!(
                    "the replayed plant stopped at step {k}: {}",
                    st.failure.clone().unwrap_or_default()
                ))
            })?;
        }
        while out_rx.pop().is_ok() {}
        drain(&mut rec, &mut rec_rx)?;
    }
    st.finish();
    drain(&mut rec, &mut rec_rx)?;
    rec.finish()?;
    let replayed = truth_rows(&scratch.join(crate::record::TRUTH_CSV))?;
    for (i, r) in recorded.iter().enumerate() {
        match replayed.get(i) {
            Some(p) if p == r => {}
            other => {
                return Ok(Verdict::Differs {
                    row: i + 1,
                    recorded: r.clone(),
                    replayed: other.cloned().unwrap_or_else(|| "(no row)".into()),
                })
            }
        }
    }
    Ok(Verdict::Identical {
        rows: recorded.len(),
    })
}
