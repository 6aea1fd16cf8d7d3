//! `adcs-hil identify CSV --config FILE [--out DIR] [options]`: the paper's model
//! identification and validation (§5.1 steps 1-4, §6.1) from telemetry (`adcs_hil::identify`).
//! CSV is a `devices.csv` (or the run folder holding one) or any CSV named with `--column`.
//! Prints the identified values with standard errors and correlations, the eq. 11 window, the
//! eq. 12 sums of the identification and validation sets, and the TOML snippet for
//! `hil-config/`; with `--out`, also writes `report.txt`, `identified.toml` and the eq. 12
//! figures (PNG) there.

use adcs_hil::identify::{self, stretches::SplitRule, telemetry, Options};
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Examples:\n  adcs-hil simulate hil-config/picsat.toml --out run --controller none --duration 1200\n  adcs-hil identify run --config hil-config/picsat.toml --out id      # id/report.txt, identified.toml, eq12_*.png\n  adcs-hil identify flight.csv --config my-sat.toml --column time=utc_s --column gyro_x=wx"
)]
pub struct Args {
    /// Telemetry CSV (`devices.csv`, or a run folder holding one).
    pub csv: PathBuf,
    /// Scenario config: the orbit (TLE, state or elements) and epoch the environment is rebuilt
    /// along, the prior inertia, the sensor mounts, the unit's B-dot timing.
    #[arg(long)]
    pub config: PathBuf,
    /// Folder for report.txt, identified.toml and the PNG figures (created if needed).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A column name, KEY=NAME (time, gyro_x/y/z, gyro_valid, gyro_fresh, mag_x/y/z,
    /// mag_valid, mag_time, st_q0..3, st_valid, st_time, mtq_x/y/z, rw_x/y/z, mode);
    /// repeatable. Default: devices.csv's names.
    #[arg(long = "column")]
    pub columns: Vec<String>,
    /// Fewest consecutive samples in an open-loop stretch (the paper: 10).
    #[arg(long, default_value_t = 10)]
    pub min_samples: usize,
    /// Subset length of steps 1-2, s (the paper: 100).
    #[arg(long, default_value_t = 100.0)]
    pub subset_s: f64,
    /// Which subsets identify: odd (the paper's: 1st, 3rd, …) or even.
    #[arg(long, value_enum, default_value_t = SplitRule::Odd)]
    pub rule: SplitRule,
    /// Also identify the products of inertia.
    #[arg(long)]
    pub products: bool,
    /// The gyro's averaging interval, s (default: the config's gyro1 sample period).
    #[arg(long)]
    pub gyro_interval_s: Option<f64>,
    /// With a mode column: the values meaning open loop (comma separated).
    #[arg(long)]
    pub open_loop_modes: Option<String>,
    /// With a mode column: the values meaning detumbling (comma separated).
    #[arg(long)]
    pub detumble_modes: Option<String>,
    /// Skip steps 3-4 (m_mag, K_dst).
    #[arg(long)]
    pub no_disturbances: bool,
    /// Skip the detumble identification.
    #[arg(long)]
    pub no_detumble: bool,
    /// Take the gyro residuals as white (the paper's plain least squares) even when the config's
    /// gyro has a Gauss-Markov bias (bias instability), which is otherwise whitened out.
    #[arg(long)]
    pub white_noise: bool,
    /// Time of a B-dot control-cycle start, s since the epoch.
    #[arg(long, default_value_t = 0.0)]
    pub bdot_phase_s: f64,
}

pub fn run(a: Args) -> Result<()> {
    let loaded = adcs_hil::config::load(&a.config)?;
    let c = &loaded.config;
    let mut cols = telemetry::Columns::default();
    for spec in &a.columns {
        cols.set(spec).map_err(anyhow::Error::msg)?;
    }
    if let Some(m) = &a.mode_column_check() {
        anyhow::bail!("{m}");
    }
    let path = if a.csv.is_dir() {
        a.csv.join(adcs_hil::record::DEVICES_CSV)
    } else {
        a.csv.clone()
    };
    let tm = telemetry::Telemetry::read(
        &path,
        &cols,
        !a.columns.is_empty(),
        &telemetry::Mounts::from_config(c),
    )?;
    let mut o = Options::for_config(c);
    o.stretch.min_samples = a.min_samples.max(2);
    o.subset_s = a.subset_s;
    o.rule = a.rule;
    o.products = a.products;
    if let Some(g) = a.gyro_interval_s {
        anyhow::ensure!(
            g.is_finite() && g >= 0.0,
            "--gyro-interval-s must be ≥ 0, got {g}"
        );
        o.sampling.gyro_interval_s = g;
    }
    if let Some(m) = &a.open_loop_modes {
        o.stretch.open_loop_modes = m.split(',').map(|s| s.trim().to_string()).collect();
    }
    if let Some(m) = &a.detumble_modes {
        o.stretch.detumble_modes = m.split(',').map(|s| s.trim().to_string()).collect();
    }
    o.disturbances = !a.no_disturbances;
    o.detumble = !a.no_detumble;
    o.bdot_phase_s = a.bdot_phase_s;
    if a.white_noise {
        o.sampling.noise = None;
    }
    anyhow::ensure!(
        o.subset_s.is_finite() && o.subset_s > 0.0,
        "--subset-s must be > 0, got {}",
        o.subset_s
    );
    let file = adcs_hil::record::shown(&path);
    let r = identify::identify(&tm, &file, c, &loaded.base_dir, &o)?;
    let text = identify::report::text(&r);
    let toml = identify::report::toml_snippet(&r);
    print!("{text}");
    println!("\n# ---- paste into hil-config/ ----");
    print!("{toml}");
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        std::fs::write(dir.join("report.txt"), &text)
            .with_context(|| format!("writing {}", dir.join("report.txt").display()))?;
        std::fs::write(dir.join("identified.toml"), &toml)
            .with_context(|| format!("writing {}", dir.join("identified.toml").display()))?;
        for p in identify::plot::all(&r, dir)? {
            println!("# wrote {}", p.display());
        }
    }
    Ok(())
}

impl Args {
    /// A mode list without a mode column is a usage mistake worth naming.
    fn mode_column_check(&self) -> Option<String> {
        let has_mode = self
            .columns
            .iter()
            .any(|c| c.trim_start().starts_with("mode="));
        ((self.open_loop_modes.is_some() || self.detumble_modes.is_some()) && !has_mode).then(
            || {
                "--open-loop-modes / --detumble-modes need a mode column (--column mode=NAME)"
                    .into()
            },
        )
    }
}
