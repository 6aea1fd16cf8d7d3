//! A recorded run folder as the figures read it: whichever of the recorder's files are there
//! (`simulate` writes truth, devices and fault events; a daemon run adds commands, the wire
//! capture, the lateness histogram and `run.toml`), the flight software's `modes.csv` when it
//! wrote one (`adcs-fsw --modes`), and the scenario the run flew (from `run.toml`, or given).

use std::path::{Path, PathBuf};

use super::{Mark, PlotError};
use crate::config::LoadedConfig;
use crate::record::shown;
use crate::record::table::Table;

/// The flight software's mode log (`adcs-fsw --modes`): `t_s,event,mode,why`, one row per mode
/// change and one at convergence, at the simulation time of the cycle.
pub use crate::daemon::recorder::MODES_CSV;

/// What a run folder holds.
pub struct RunFolder {
    pub dir: PathBuf,
    pub truth: Option<Table>,
    pub devices: Option<Table>,
    pub modes: Option<Table>,
    pub lateness: Option<Table>,
    /// `wire.pcapng`, its bytes.
    pub capture: Option<Vec<u8>>,
    /// The scenario: `--config`, else `run.toml`'s `config` (a daemon run), else none.
    pub config: Option<LoadedConfig>,
}

impl RunFolder {
    /// Reads every file `dir` has (a missing file is `None`; a malformed one is an error
    /// naming it and the row). `config` overrides `run.toml`'s.
    pub fn read(dir: &Path, config: Option<&Path>) -> Result<RunFolder, PlotError> {
        if !dir.is_dir() {
            return Err(PlotError::Input(format!(
                "{}: not a directory (give a run folder: `adcs-hil simulate` or `adcs-hil run --out`)",
                shown(dir)
            )));
        }
        let table = |name: &str| Table::read_if_present(&dir.join(name));
        let capture = match std::fs::read(dir.join(crate::daemon::recorder::WIRE_PCAPNG)) {
            Ok(b) => Some(b),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
            Err(error) => {
                return Err(PlotError::Io {
                    path: shown(&dir.join(crate::daemon::recorder::WIRE_PCAPNG)),
                    error,
                })
            }
        };
        let config_path = match config {
            Some(p) => Some(p.to_path_buf()),
            None => run_toml_config(dir)?,
        };
        let config = match config_path {
            Some(p) => Some(
                crate::config::load(&p)
                    .map_err(|e| PlotError::Input(format!("the run's scenario: {e}")))?,
            ),
            None => None,
        };
        Ok(RunFolder {
            dir: dir.to_path_buf(),
            truth: table(crate::record::TRUTH_CSV)?,
            devices: table(crate::record::DEVICES_CSV)?,
            modes: table(MODES_CSV)?,
            lateness: table(crate::daemon::recorder::LATENESS_CSV)?,
            capture,
            config,
        })
    }

    /// The events of `modes.csv` (empty without one): each mode entered, and `converged`.
    pub fn marks(&self) -> Result<Vec<Mark>, PlotError> {
        let Some(m) = &self.modes else {
            return Ok(Vec::new());
        };
        let t = m.numbers("t_s")?;
        let event = m.text("event")?;
        let mode = m.text("mode")?;
        Ok((0..t.len())
            .map(|i| Mark {
                t_s: t[i],
                label: match event[i] {
                    "mode" => mode[i].to_string(),
                    e => e.to_string(),
                },
            })
            .collect())
    }

    /// Where the pointing error's rms starts: the flight software's `converged` event if it
    /// came after its last entry into pointing, else that entry (`None` without `modes.csv`,
    /// or when the flight ended in another mode).
    pub fn pointing_from(&self) -> Result<Option<(f64, &'static str)>, PlotError> {
        let marks = self.marks()?;
        let last_mode = marks.iter().rposition(|m| m.label != "converged");
        let Some(k) = last_mode.filter(|k| marks[*k].label == "pointing") else {
            return Ok(None);
        };
        Ok(Some(
            match marks[k..].iter().find(|m| m.label == "converged") {
                Some(c) => (c.t_s, "pointing converged"),
                None => (marks[k].t_s, "last entry into pointing"),
            },
        ))
    }
}

/// `run.toml`'s `config` (a daemon run's scenario file), if the folder has a `run.toml`.
fn run_toml_config(dir: &Path) -> Result<Option<PathBuf>, PlotError> {
    let path = dir.join(crate::daemon::RUN_TOML);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(error) => {
            return Err(PlotError::Io {
                path: shown(&path),
                error,
            })
        }
    };
    let v: toml::Table = text
        .parse()
        .map_err(|e| PlotError::Input(format!("{}: {e}", shown(&path))))?;
    match v.get("config").and_then(|c| c.as_str()) {
        Some(c) => Ok(Some(PathBuf::from(c))),
        None => Err(PlotError::Input(format!(
            "{}: no `config` key (the scenario file)",
            shown(&path)
        ))),
    }
}
