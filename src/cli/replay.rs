//! `adcs-hil replay RUN_DIR [--out DIR]`: re-runs the commands a daemon run recorded against a
//! fresh plant (`adcs_hil::daemon::replay`) and prints `identical` when its `truth.csv` is
//! reproduced bit for bit, or the first row that differs (exit status 1).

use adcs_hil::daemon::replay::{replay, Verdict};
use anyhow::{bail, Result};
use std::path::PathBuf;

#[derive(Debug, clap::Args)]
#[command(
    after_help = "Example:\n  adcs-hil run hil-config/picsat.toml --clock lockstep --out out/run1   # … then\n  adcs-hil replay out/run1     # prints: identical (N truth rows)"
)]
pub struct Args {
    /// A run folder written by `adcs-hil run`.
    pub dir: PathBuf,
    /// Where the replay records (default: RUN_DIR/replay).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

pub fn run(a: Args) -> Result<()> {
    let scratch = a.out.clone().unwrap_or_else(|| a.dir.join("replay"));
    match replay(&a.dir, &scratch)? {
        Verdict::Identical { rows } => {
            println!("identical ({rows} truth rows)");
            Ok(())
        }
        Verdict::Differs {
            row,
            recorded,
            replayed,
        } => {
            println!("differs at truth row {row}:\n  recorded {recorded}\n  replayed {replayed}");
            bail!("the replay does not reproduce {}", a.dir.display())
        }
    }
}
