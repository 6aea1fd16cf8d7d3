//! `adcs-hil campaign CONFIG --dispersions FILE --runs N --out DIR [--backend local|slurm]`:
//! a Monte Carlo campaign (`adcs_hil::campaign`). Every run's config is drawn and validated
//! before the first run starts; then the local backend flies the runs on `--jobs` threads (a
//! run that fails or panics is recorded as failed and the campaign goes on), or the Slurm
//! backend writes a job-array script and submits it with `sbatch` (`--dry-run`: prints it).
//! Re-running the same campaign into the same DIR runs only the missing or failed runs.
//!
//! `campaign status DIR` (runs done, failed, missing; the Slurm jobs' tasks from `squeue`),
//! `campaign report DIR` (aggregates, writes DIR/report/), `campaign run-one DIR --index I`
//! (one run: what a Slurm array task calls).

use adcs_hil::campaign::dispersions::{config_text, Dispersions};
use adcs_hil::campaign::fly::{self, Status, Summary};
use adcs_hil::campaign::slurm::{self, SlurmOptions};
use adcs_hil::campaign::{
    plots, report, run_dir, run_state, write_atomic, Manifest, RunState, DISPERSED, MANIFEST,
    RUN_CONFIG, SUMMARY,
};
use adcs_hil::record::shown;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
#[command(
    after_help = "Examples:\n  adcs-hil campaign hil-config/picsat.toml --dispersions hil-config/picsat-dispersions.toml --runs 200 --out camp --jobs 2\n  adcs-hil campaign hil-config/picsat.toml --dispersions hil-config/picsat-dispersions.toml --runs 200 --out camp --backend slurm --chunk 5 --max-running 50 --dry-run\n  adcs-hil campaign status camp\n  adcs-hil campaign report camp"
)]
pub struct Args {
    #[command(subcommand)]
    sub: Option<Sub>,
    #[command(flatten)]
    new: NewArgs,
}

#[derive(Debug, clap::Args)]
pub struct NewArgs {
    /// Scenario TOML file (the nominal config).
    #[arg(required = true)]
    config: Option<PathBuf>,
    /// Dispersions TOML file: the keys dispersed, their distributions, the loop, the seed.
    #[arg(long, required = true)]
    dispersions: Option<PathBuf>,
    /// Number of runs.
    #[arg(long, required = true)]
    runs: Option<usize>,
    /// Campaign folder (made if needed; a folder of the same campaign is resumed).
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Where the runs fly.
    #[arg(long, value_enum, default_value = "local")]
    backend: Backend,
    /// Local backend: runs at once (default: every core).
    #[arg(long)]
    jobs: Option<usize>,
    /// Slurm: print the job script instead of submitting it (the runs' folders are made, as
    /// for a submission; nothing is submitted).
    #[arg(long)]
    dry_run: bool,
    /// Slurm: wait for the job array to end (`sbatch --wait`).
    #[arg(long)]
    wait: bool,
    /// Slurm: runs per array task.
    #[arg(long, default_value_t = 1)]
    chunk: usize,
    /// Slurm: the most array tasks running at once (the `%` limit).
    #[arg(long)]
    max_running: Option<usize>,
    /// Slurm: partition.
    #[arg(long)]
    partition: Option<String>,
    /// Slurm: time limit per task (`--time`, e.g. 00:30:00).
    #[arg(long)]
    time: Option<String>,
    /// Slurm: memory per task (`--mem`, e.g. 1G).
    #[arg(long)]
    mem: Option<String>,
    /// Slurm: CPUs per task.
    #[arg(long, default_value_t = 1)]
    cpus_per_task: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Backend {
    Local,
    Slurm,
}

#[derive(Debug, clap::Subcommand)]
enum Sub {
    /// Runs done, failed and missing; the Slurm job's tasks (squeue).
    Status { dir: PathBuf },
    /// Aggregate every summary.json into DIR/report/ (report.md, report.json, plots).
    Report { dir: PathBuf },
    /// Fly one run of the campaign (what a Slurm array task runs).
    RunOne {
        dir: PathBuf,
        #[arg(long)]
        index: usize,
    },
}

pub fn run(a: Args) -> Result<()> {
    match a.sub {
        Some(Sub::Status { dir }) => status(&dir),
        Some(Sub::Report { dir }) => report_cmd(&dir),
        Some(Sub::RunOne { dir, index }) => run_one(&dir, index),
        None => new_campaign(a.new),
    }
}

fn abs(p: &Path) -> Result<PathBuf> {
    std::fs::canonicalize(p).with_context(|| format!("cannot resolve {}", shown(p)))
}

/// Flies run `index` (its folder's config) and writes its summary; a panic is a failed run.
fn fly_one(dir: &Path, m: &Manifest, index: usize) -> Summary {
    let rdir = run_dir(dir, index);
    let cfg = rdir.join(RUN_CONFIG);
    let result =
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(
            || match adcs_hil::config::load(&cfg) {
                Ok(loaded) => fly::fly(
                    &loaded,
                    &rdir,
                    index,
                    m.loop_kind,
                    m.duration_s,
                    m.detumble_rate_radps,
                    &m.requirements,
                ),
                Err(e) => Summary::failed(index, m.loop_kind, e.to_string()),
            },
        ));
    result.unwrap_or_else(|p| {
        let msg = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".into());
        Summary::failed(index, m.loop_kind, format!("the run panicked: {msg}"))
    })
}

fn write_summary(dir: &Path, s: &Summary) -> Result<()> {
    let p = run_dir(dir, s.index).join(SUMMARY);
    write_atomic(&p, s.to_json().as_bytes())?;
    Ok(())
}

fn run_one(dir: &Path, index: usize) -> Result<()> {
    let m = Manifest::read(dir)?;
    if index >= m.runs {
        bail!("--index {index}: the campaign has runs 0 … {}", m.runs - 1);
    }
    let s = fly_one(dir, &m, index);
    write_summary(dir, &s)?;
    match s.status {
        Status::Ok => Ok(()),
        Status::Failed => bail!(
            "run {index} failed: {}",
            s.error.as_deref().unwrap_or("(no message)")
        ),
    }
}

fn new_campaign(a: NewArgs) -> Result<()> {
    let (Some(config), Some(disp_path), Some(runs), Some(out)) =
        (a.config, a.dispersions, a.runs, a.out)
    else {
        bail!("campaign needs CONFIG, --dispersions, --runs and --out");
    };
    if runs == 0 {
        bail!("--runs must be at least 1");
    }
    if a.chunk == 0 || a.cpus_per_task == 0 || a.max_running == Some(0) || a.jobs == Some(0) {
        bail!("--chunk, --cpus-per-task, --max-running and --jobs must be at least 1");
    }
    let loaded = adcs_hil::config::load(&config)?;
    let disp = Dispersions::load(&disp_path, &loaded)?;
    let duration_s = disp.duration_or(loaded.config.scenario.duration_s);
    let (_, att_ns) = loaded.config.integration.steps_ns();
    if let Some(m) = adcs_hil::config::not_whole_steps(duration_s, att_ns) {
        bail!(
            "{}: duration_s {duration_s} s is not a whole number of attitude steps ({m})",
            shown(&disp_path)
        );
    }
    let manifest = Manifest {
        config: abs(&config)?,
        dispersions: abs(&disp_path)?,
        dispersions_text: disp.text().to_string(),
        runs,
        seed: disp.seed,
        loop_kind: disp.loop_kind,
        duration_s,
        detumble_rate_radps: disp.detumble_rate_degps.map_or(
            loaded.config.devices.star_tracker.max_rate_radps,
            f64::to_radians,
        ),
        requirements: disp.requirements.clone(),
    };
    // The folder: new, empty, or this campaign's.
    if out.join(MANIFEST).exists() {
        let old = Manifest::read(&out)?;
        if old != manifest {
            bail!(
                "{} holds another campaign (its {MANIFEST} names a different config, dispersions file or text, run count, seed, loop, duration or requirements); choose another --out",
                shown(&out)
            );
        }
    } else if out.exists()
        && std::fs::read_dir(&out)
            .with_context(|| format!("cannot read {}", shown(&out)))?
            .next()
            .is_some()
    {
        bail!(
            "{} is not empty and holds no campaign: choose a new --out",
            shown(&out)
        );
    }
    std::fs::create_dir_all(out.join("runs"))
        .with_context(|| format!("cannot create {}", shown(&out)))?;
    let out = abs(&out)?;

    // Every run's config drawn and validated before any run starts.
    let todo: Vec<usize> = (0..runs)
        .filter(|&i| run_state(&out, i) != RunState::Ok)
        .collect();
    let mut drawn = Vec::with_capacity(todo.len());
    for &i in &todo {
        drawn.push((i, disp.draw(i)?));
    }
    manifest.write(&out)?;
    for (i, (draws, table)) in &drawn {
        let rd = run_dir(&out, *i);
        std::fs::create_dir_all(&rd).with_context(|| format!("cannot create {}", shown(&rd)))?;
        // A failed run's old summary goes: until it runs again, it is missing.
        let _ = std::fs::remove_file(rd.join(SUMMARY));
        write_atomic(
            &rd.join(RUN_CONFIG),
            config_text(table, draws, &out).as_bytes(),
        )?;
        let mut j = serde_json::to_string_pretty(draws).expect("draws serialise");
        j.push('\n');
        write_atomic(&rd.join(DISPERSED), j.as_bytes())?;
    }
    println!(
        "adcs-hil campaign: {} ({} runs, {} to fly, loop {}, {duration_s} s each)",
        shown(&out),
        runs,
        todo.len(),
        manifest.loop_kind.name()
    );
    if todo.is_empty() {
        println!(
            "  every run is done: `adcs-hil campaign report {}`",
            shown(&out)
        );
        return Ok(());
    }
    match a.backend {
        Backend::Local => local(&out, &manifest, &todo, a.jobs),
        Backend::Slurm => submit(
            &out,
            &todo,
            &SlurmOptions {
                job_name: format!(
                    "adcs-hil-{}",
                    out.file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_default()
                ),
                chunk: a.chunk,
                concurrency: a.max_running,
                partition: a.partition,
                time: a.time,
                mem: a.mem,
                cpus_per_task: a.cpus_per_task,
            },
            a.dry_run,
            a.wait,
        ),
    }
}

fn local(dir: &Path, m: &Manifest, todo: &[usize], jobs: Option<usize>) -> Result<()> {
    let jobs = jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .min(todo.len());
    let bar = indicatif::ProgressBar::with_draw_target(
        Some(todo.len() as u64),
        indicatif::ProgressDrawTarget::stderr(),
    );
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "{bar:40} {pos}/{len} runs, {msg}, {elapsed} elapsed, ETA {eta}",
        )
        .expect("a valid template"),
    );
    bar.set_message("0 failed");
    let started = Instant::now();
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(Summary, Result<()>)>();
    let mut failed = Vec::new();
    let mut write_errors = Vec::new();
    std::thread::scope(|s| {
        for _ in 0..jobs {
            let tx = tx.clone();
            let next = &next;
            s.spawn(move || loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&i) = todo.get(k) else { break };
                let summary = fly_one(dir, m, i);
                let w = write_summary(dir, &summary);
                if tx.send((summary, w)).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        for (summary, w) in rx {
            if summary.status == Status::Failed {
                failed.push(summary.clone());
            }
            if let Err(e) = w {
                write_errors.push(format!("run {}: {e:#}", summary.index));
            }
            bar.set_message(format!("{} failed", failed.len()));
            bar.inc(1);
        }
    });
    bar.finish_and_clear();
    let wall = started.elapsed().as_secs_f64();
    println!(
        "  local: {} runs on {jobs} thread(s) in {wall:.1} s ({:.2} runs/min), {} failed",
        todo.len(),
        todo.len() as f64 / wall * 60.0,
        failed.len()
    );
    failed.sort_by_key(|s| s.index);
    for s in &failed {
        println!(
            "  run {} failed: {}",
            s.index,
            s.error.as_deref().unwrap_or("(no message)")
        );
    }
    if !write_errors.is_empty() {
        bail!("summaries not written: {}", write_errors.join("; "));
    }
    println!("  report: adcs-hil campaign report {}", shown(dir));
    if !failed.is_empty() {
        bail!(
            "{} of {} runs failed (each recorded in its summary.json; the same command flies them again)",
            failed.len(),
            todo.len()
        );
    }
    Ok(())
}

fn submit(dir: &Path, todo: &[usize], o: &SlurmOptions, dry_run: bool, wait: bool) -> Result<()> {
    let sd = dir.join("slurm");
    std::fs::create_dir_all(&sd).with_context(|| format!("cannot create {}", shown(&sd)))?;
    // Submission number: one more than the index lists already there.
    let n = (0..)
        .find(|k| !sd.join(format!("indexes-{k}.txt")).exists())
        .expect("a free number");
    let list = sd.join(format!("indexes-{n}.txt"));
    let exe = std::env::current_exe().context("cannot find the adcs-hil executable")?;
    let script = slurm::script(&exe, dir, &list, todo.len(), o);
    if dry_run {
        print!("{script}");
        println!(
            "# (dry run: {} not written, nothing submitted; the list would hold runs {})",
            shown(&list),
            todo.iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(" ")
        );
        return Ok(());
    }
    let lines: String = todo.iter().map(|i| format!("{i}\n")).collect();
    write_atomic(&list, lines.as_bytes())?;
    let script_path = sd.join(format!("submit-{n}.sbatch"));
    write_atomic(&script_path, script.as_bytes())?;
    let mut cmd = std::process::Command::new("sbatch");
    cmd.arg("--parsable");
    if wait {
        cmd.arg("--wait");
    }
    cmd.arg(&script_path);
    let out = cmd.output().context(
        "cannot run sbatch (is Slurm installed and SLURM_CONF set? scripts/slurm-local start)",
    )?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    let job = stdout
        .lines()
        .next()
        .unwrap_or("")
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_string();
    if !job.is_empty() && job.chars().all(|c| c.is_ascii_digit()) {
        let jobs = sd.join("jobs.txt");
        let mut all = std::fs::read_to_string(&jobs).unwrap_or_default();
        all.push_str(&format!("{job}\n"));
        write_atomic(&jobs, all.as_bytes())?;
        println!(
            "  slurm: job {job}, {} array tasks ({} runs), script {}",
            slurm::n_tasks(todo.len(), o.chunk),
            todo.len(),
            shown(&script_path)
        );
    }
    if !out.status.success() {
        bail!(
            "sbatch {} failed ({}): {}",
            shown(&script_path),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        );
    }
    if job.is_empty() {
        bail!("sbatch printed no job id: {}", stdout.trim());
    }
    println!("  status: adcs-hil campaign status {}", shown(dir));
    Ok(())
}

fn status(dir: &Path) -> Result<()> {
    let m = Manifest::read(dir)?;
    let (mut ok, mut failed, mut missing) = (0, Vec::new(), Vec::new());
    for i in 0..m.runs {
        match run_state(dir, i) {
            RunState::Ok => ok += 1,
            RunState::Failed => failed.push(i),
            RunState::Missing => missing.push(i),
        }
    }
    let list = |v: &[usize]| {
        v.iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!(
        "{}: {} runs: {ok} done, {} failed, {} missing",
        shown(dir),
        m.runs,
        failed.len(),
        missing.len()
    );
    if !failed.is_empty() {
        println!("  failed: {}", list(&failed));
    }
    if !missing.is_empty() {
        println!("  missing: {}", list(&missing));
    }
    let jobs_file = dir.join("slurm").join("jobs.txt");
    let Ok(jobs) = std::fs::read_to_string(&jobs_file) else {
        return Ok(());
    };
    let ids: Vec<&str> = jobs.lines().filter(|l| !l.is_empty()).collect();
    println!("  slurm jobs: {}", ids.join(" "));
    match std::process::Command::new("squeue")
        .args(["-h", "-o", "%i|%T", "-j", &ids.join(",")])
        .output()
    {
        Ok(o) if o.status.success() => {
            let q = slurm::parse_squeue(&String::from_utf8_lossy(&o.stdout));
            let mut by_state = std::collections::BTreeMap::<String, usize>::new();
            for l in &q {
                *by_state.entry(l.state.clone()).or_default() += l.tasks;
            }
            if by_state.is_empty() {
                println!("  squeue: no task queued or running");
            } else {
                let s: Vec<String> = by_state.iter().map(|(k, v)| format!("{v} {k}")).collect();
                println!("  squeue: tasks {}", s.join(", "));
            }
        }
        Ok(o) => println!("  squeue: {}", String::from_utf8_lossy(&o.stderr).trim()),
        Err(e) => println!("  squeue: cannot run it: {e}"),
    }
    // Finished tasks: sacct when the cluster keeps accounting.
    match std::process::Command::new("sacct")
        .args([
            "-n",
            "-P",
            "-X",
            "-o",
            "JobID,State,ExitCode",
            "-j",
            &ids.join(","),
        ])
        .output()
    {
        Ok(o) if o.status.success() => {
            let mut by_state = std::collections::BTreeMap::<String, usize>::new();
            for l in String::from_utf8_lossy(&o.stdout).lines() {
                if let Some(state) = l.split('|').nth(1) {
                    *by_state.entry(state.to_string()).or_default() += 1;
                }
            }
            let s: Vec<String> = by_state.iter().map(|(k, v)| format!("{v} {k}")).collect();
            println!("  sacct: tasks {}", s.join(", "));
        }
        Ok(o) => println!(
            "  sacct: {} (finished tasks are known from the run folders only)",
            String::from_utf8_lossy(&o.stderr).trim()
        ),
        Err(e) => println!("  sacct: cannot run it: {e}"),
    }
    Ok(())
}

/// A summary's value of one plotted metric.
type Metric = fn(&Summary) -> Option<f64>;

fn report_cmd(dir: &Path) -> Result<()> {
    let r = report::build(dir)?;
    let rd = dir.join("report");
    std::fs::create_dir_all(&rd).with_context(|| format!("cannot create {}", shown(&rd)))?;
    let mut made = Vec::new();
    let ok: Vec<&Summary> = r
        .summaries
        .iter()
        .filter(|s| s.status == Status::Ok)
        .collect();
    // (file stem, axis label, the report's metric, the value)
    let metrics: [(&str, &str, &str, Metric); 3] = [
        (
            "detumble_time",
            "detumble time (s)",
            "detumble_time_s",
            |s| s.detumble_time_s,
        ),
        (
            "acquisition_time",
            "first star-tracker solution (s)",
            "acquisition_time_s",
            |s| s.acquisition_time_s,
        ),
        (
            "pointing_rms",
            "pointing error rms after convergence (arcsec)",
            "pointing_rms_arcsec",
            |s| s.pointing_rms_arcsec,
        ),
    ];
    for (name, label, metric, get) in metrics {
        let v: Vec<f64> = ok.iter().filter_map(|s| get(s)).collect();
        if v.is_empty() {
            continue;
        }
        let h = format!("{name}_hist.png");
        plots::histogram(&rd.join(&h), name, label, &v, ok.len() - v.len(), 20)?;
        let c = format!("{name}_cdf.png");
        plots::cdf(&rd.join(&c), name, label, &v, ok.len())?;
        made.push(h);
        made.push(c);
        if let Some(m) = r.metrics.iter().find(|m| m.name == metric) {
            if let Some((param, rho)) = &m.most_influential {
                let pts: Vec<(f64, f64)> = r
                    .summaries
                    .iter()
                    .zip(&r.draws)
                    .filter(|(s, _)| s.status == Status::Ok)
                    .filter_map(|(s, d)| Some((*d.as_ref()?.values.get(param)?, get(s)?)))
                    .collect();
                let file = format!(
                    "{name}_vs_{}.png",
                    param.replace(['.', '[', ']'], "_").trim_end_matches('_')
                );
                plots::scatter(
                    &rd.join(&file),
                    &format!("{name} against {param} (Spearman ρ = {rho:+.2})"),
                    param,
                    label,
                    &pts,
                )?;
                made.push(file);
            }
        }
    }
    let md = r.to_markdown(&made);
    write_atomic(&rd.join("report.md"), md.as_bytes())?;
    write_atomic(&rd.join("report.json"), r.to_json().as_bytes())?;
    print!("{md}");
    println!(
        "\n(written: {}/report.md, report.json and {} plots)",
        shown(&rd),
        made.len()
    );
    Ok(())
}
