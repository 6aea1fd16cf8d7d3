//! Every figure of a run folder, in order: each made from what the folder holds, or skipped
//! with the reason when its inputs are missing.

use std::path::{Path, PathBuf};

use super::budget::Budget;
use super::lateness::Lateness;
use super::links::Links;
use super::pointing::PointingError;
use super::rates::{RateAxes, RateNorm, Rates};
use super::run::RunFolder;
use super::torquers::Torquers;
use super::wheels::Wheels;
use super::{save, PlotError};

/// Every figure kind, by file stem.
pub const KINDS: [&str; 8] = [
    "rate_norm",
    "rates_axes",
    "pointing_error",
    "wheels",
    "torquers",
    "torque_budget",
    "lateness",
    "links",
];

/// What became of one figure kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Written (PNG, SVG), with a summary line of its figures (may be empty).
    Made {
        name: &'static str,
        files: [PathBuf; 2],
        summary: String,
    },
    Skipped {
        name: &'static str,
        why: String,
    },
}

/// Makes every figure of `run` in `out` (created if needed).
pub fn plot_all(run: &RunFolder, out: &Path) -> Result<Vec<Outcome>, PlotError> {
    std::fs::create_dir_all(out).map_err(|error| PlotError::Io {
        path: crate::record::shown(out),
        error,
    })?;
    let mut done = Vec::new();
    let skip = |name: &'static str, why: &str| Outcome::Skipped {
        name,
        why: why.to_string(),
    };
    let made = |name, files, summary: String| Outcome::Made {
        name,
        files,
        summary,
    };
    let marks = run.marks()?;
    let mark_note = if run.modes.is_some() {
        format!("{} flight-software events marked (modes.csv)", marks.len())
    } else {
        "no modes.csv: no mode changes to mark".to_string()
    };
    let config = run.config.as_ref().map(|l| &l.config);
    let no_config = "no scenario (no run.toml; give --config)";

    match &run.truth {
        Some(truth) => {
            let r = Rates::from_truth(truth, marks.clone())?;
            done.push(made(
                "rate_norm",
                save(out, &RateNorm(&r))?,
                mark_note.clone(),
            ));
            done.push(made("rates_axes", save(out, &RateAxes(&r))?, String::new()));
            match PointingError::from_run(run, truth)? {
                Some(p) => done.push(made("pointing_error", save(out, &p)?, p.summary())),
                None => done.push(skip("pointing_error", no_config)),
            }
        }
        None => {
            for k in ["rate_norm", "rates_axes", "pointing_error"] {
                done.push(skip(k, "no truth.csv"));
            }
        }
    }
    match Wheels::from_run(
        run.truth.as_ref(),
        run.devices.as_ref(),
        config,
        marks.clone(),
    )? {
        Some(w) => done.push(made("wheels", save(out, &w)?, String::new())),
        None => done.push(skip("wheels", "no truth.csv nor devices.csv")),
    }
    match &run.devices {
        Some(d) => {
            let t = Torquers::from_devices(d, config, marks.clone())?;
            done.push(made("torquers", save(out, &t)?, String::new()));
        }
        None => done.push(skip("torquers", "no devices.csv")),
    }
    match (&run.config, &run.truth) {
        (Some(l), Some(truth)) => {
            let t = truth.numbers("t_s")?;
            let duration_s = t.last().copied().unwrap_or(0.0);
            if duration_s > 0.0 {
                let b = Budget::compute(l, duration_s)?;
                done.push(made("torque_budget", save(out, &b)?, b.summary()));
            } else {
                done.push(skip("torque_budget", "truth.csv has no duration"));
            }
        }
        (None, _) => done.push(skip("torque_budget", no_config)),
        (_, None) => done.push(skip("torque_budget", "no truth.csv (the run's duration)")),
    }
    match &run.lateness {
        Some(t) => match Lateness::from_table(t)? {
            Some(l) => {
                let q = l.quantiles_us;
                let s = format!(
                    "lateness p50 {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs ({} steps)",
                    q[0], q[1], q[2], l.count
                );
                done.push(made("lateness", save(out, &l)?, s));
            }
            None => done.push(skip("lateness", "lateness.csv holds no step")),
        },
        None => done.push(skip("lateness", "no lateness.csv (not a daemon run)")),
    }
    match &run.capture {
        Some(bytes) => {
            let path = crate::record::shown(&run.dir.join(crate::daemon::recorder::WIRE_PCAPNG));
            match Links::from_capture(&path, bytes)? {
                Some(l) if !l.links.is_empty() => {
                    done.push(made("links", save(out, &l)?, l.summary()))
                }
                _ => done.push(skip("links", "wire.pcapng holds no frame")),
            }
        }
        None => done.push(skip("links", "no wire.pcapng (not a daemon run)")),
    }
    Ok(done)
}
