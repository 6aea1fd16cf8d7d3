//! `adcs-hil plot RUN_DIR [--out DIR] [--config FILE]`: the figures of a recorded run
//! (`adcs_hil::plot`), PNG and SVG, one line per figure: written, or skipped and why.

use adcs_hil::plot::kinds::{plot_all, Outcome};
use adcs_hil::plot::run::RunFolder;
use adcs_hil::record::shown;
use anyhow::Result;
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(
    long_about = "Draw the figures of a recorded run (an `adcs-hil simulate` output folder or an \
`adcs-hil run --out` folder), each as PNG and SVG:\n\
  rate_norm       |ω| over time, log axis, mode changes marked (from modes.csv)\n\
  rates_axes      ω per principal axis\n\
  pointing_error  boresight to target (arcsec), the 30\" requirement, the rms of the last\n\
                  pointing stretch while the star tracker is valid (needs the scenario)\n\
  wheels          wheel speeds and momenta against their limits\n\
  torquers        magnetorquer dipoles against their limit\n\
  torque_budget   the disturbance terms of eq. 13 over the run's duration, open loop\n\
                  (as `simulate --torque-budget`; needs the scenario)\n\
  lateness        the step-lateness histogram (lateness.csv, daemon runs)\n\
  links           frames per simulated second and errors per link (wire.pcapng)\n\
A figure whose inputs the folder lacks is skipped with a note; a malformed file is an error \
naming it and the row. The scenario comes from run.toml (daemon runs) or --config.",
    after_help = "Example:\n  scripts/run --out out/closed-loop --duration 4000\n  adcs-hil plot out/closed-loop            # figures in out/closed-loop-plots/"
)]
pub struct Args {
    /// The run folder.
    pub dir: PathBuf,
    /// Where the figures go (default: RUN_DIR-plots beside the run folder, which holds only
    /// the run's files; created if needed).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The scenario the run flew (default: run.toml's `config`; `simulate` folders need it
    /// for the pointing error and the torque budget).
    #[arg(long)]
    pub config: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let out = a.out.clone().unwrap_or_else(|| {
        let mut name = a.dir.file_name().unwrap_or_default().to_os_string();
        name.push("-plots");
        a.dir.with_file_name(name)
    });
    let folder = RunFolder::read(&a.dir, a.config.as_deref())?;
    for o in plot_all(&folder, &out)? {
        match o {
            Outcome::Made {
                name,
                files,
                summary,
            } => {
                let sep = if summary.is_empty() { "" } else { ": " };
                println!("{name}: {} (+ .svg){sep}{summary}", shown(&files[0]));
            }
            Outcome::Skipped { name, why } => println!("{name}: skipped ({why})"),
        }
    }
    Ok(())
}
