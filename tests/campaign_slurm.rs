//! `adcs-hil campaign --backend slurm` on the single-node Slurm cluster of
//! `scripts/slurm-local` (slurmctld + slurmd on localhost; `scripts/test` starts it before the
//! host tests): a 20-run PicSat detumble campaign submitted as a job array (two tasks at once,
//! chunks of three runs), waited for, and its per-run summaries and report compared with the
//! local backend's of the same campaign: the same seeds give the same bytes.

mod common;

use common::campaign::{summaries, tmp, write, PICSAT, SHORT};
use common::exe::{stderr, stdout, EXE};
use std::path::Path;
use std::process::Command;

const SLURM_CONF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/target/slurm/slurm.conf");

fn adcs(args: &[&str]) -> std::process::Output {
    Command::new(EXE)
        .args(args)
        .env("RUST_LOG", "warn")
        .env("SLURM_CONF", SLURM_CONF)
        .output()
        .expect("run adcs-hil")
}

/// The cluster must be up: this test never skips.
fn cluster_up() {
    let o = Command::new("sinfo")
        .args(["-h", "-N", "-o", "%t"])
        .env("SLURM_CONF", SLURM_CONF)
        .output();
    let state = match &o {
        Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).trim().to_string(),
        Ok(o) => String::from_utf8_lossy(&o.stderr).trim().to_string(),
        Err(e) => e.to_string(),
    };
    assert!(
        Path::new(SLURM_CONF).exists() && ["idle", "mix", "alloc"].contains(&state.as_str()),
        "the local Slurm cluster is not up (sinfo: {state:?}); start it with `scripts/slurm-local start` (scripts/test does)"
    );
}

#[test]
fn slurm_job_array_gives_the_local_backends_summaries_and_report() {
    cluster_up();
    let d = tmp("slurm");
    let disp = write(&d, "short.toml", SHORT);
    let (s, l) = (d.join("slurm"), d.join("local"));
    let campaign = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "campaign",
            PICSAT,
            "--dispersions",
            disp.to_str().unwrap(),
            "--runs",
            "20",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        adcs(&args)
    };

    // The script first (--dry-run): the array, the limit, the resources.
    let o = campaign(
        &s,
        &[
            "--backend",
            "slurm",
            "--dry-run",
            "--chunk",
            "3",
            "--max-running",
            "2",
            "--time",
            "00:10:00",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let script = stdout(&o);
    assert!(script.contains("#SBATCH --array=0-6%2\n"), "{script}");
    assert!(script.contains("#SBATCH --time=00:10:00\n"), "{script}");
    assert!(!s.join("slurm").join("jobs.txt").exists());

    let o = campaign(
        &s,
        &[
            "--backend",
            "slurm",
            "--wait",
            "--chunk",
            "3",
            "--max-running",
            "2",
            "--time",
            "00:10:00",
        ],
    );
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(
        stdout(&o).contains("7 array tasks (20 runs)"),
        "{}",
        stdout(&o)
    );
    let st = adcs(&["campaign", "status", s.to_str().unwrap()]);
    assert!(
        stdout(&st).contains("20 runs: 20 done, 0 failed, 0 missing"),
        "{}",
        stdout(&st)
    );
    assert!(stdout(&st).contains("slurm jobs: "), "{}", stdout(&st));

    // Re-submitted: nothing missing, nothing submitted.
    let o = campaign(&s, &["--backend", "slurm", "--wait"]);
    assert!(stdout(&o).contains("0 to fly"), "{}", stdout(&o));

    let o = campaign(&l, &["--jobs", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (ss, ls) = (summaries(&s, 20), summaries(&l, 20));
    for (i, (a, b)) in ss.iter().zip(&ls).enumerate() {
        assert_eq!(a, b, "run {i}: slurm and local summaries differ");
        assert!(a.contains("\"status\": \"ok\""), "run {i}: {a}");
    }
    for dir in [&s, &l] {
        let o = adcs(&["campaign", "report", dir.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    for f in ["report.json", "report.md"] {
        let a = std::fs::read_to_string(s.join("report").join(f)).unwrap();
        let b = std::fs::read_to_string(l.join("report").join(f)).unwrap();
        assert_eq!(a, b, "{f} differs between the backends");
    }

    // A lost run is re-submitted alone.
    std::fs::remove_file(s.join("runs/0011/summary.json")).unwrap();
    let o = campaign(&s, &["--backend", "slurm", "--wait"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("1 array tasks (1 runs)"),
        "{}",
        stdout(&o)
    );
    assert_eq!(summaries(&s, 20), ls);
    let _ = std::fs::remove_dir_all(&d);
}
