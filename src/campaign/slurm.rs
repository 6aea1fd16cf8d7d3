//! The Slurm backend: a job-array script (`sbatch`), one array task per chunk of runs, each
//! run by `adcs-hil campaign run-one DIR --index i` (the library's run, as the local backend);
//! and the parsing of `squeue` for `campaign status`.
//!
//! A submission runs the runs of an index list (`DIR/slurm/indexes-N.txt`: the missing or
//! failed runs when it was made), task t the lines t·chunk+1 … (t+1)·chunk; `--array=0-(T−1)`
//! with `%C` the most tasks running at once (sbatch(1), "--array").

use std::fmt::Write as _;
use std::path::Path;

/// Resources and limits of the job array (from the command line).
#[derive(Debug, Clone, PartialEq)]
pub struct SlurmOptions {
    pub job_name: String,
    /// Runs per array task.
    pub chunk: usize,
    /// The `%` limit: at most this many tasks at once.
    pub concurrency: Option<usize>,
    pub partition: Option<String>,
    /// `--time` (e.g. `00:30:00`).
    pub time: Option<String>,
    /// `--mem` (e.g. `1G`).
    pub mem: Option<String>,
    pub cpus_per_task: usize,
}

/// A single-quoted shell word.
pub fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The number of array tasks for `n` runs in chunks of `chunk`.
pub fn n_tasks(n: usize, chunk: usize) -> usize {
    n.div_ceil(chunk.max(1))
}

/// The sbatch script that runs the runs listed in `list` (one index a line).
pub fn script(exe: &Path, dir: &Path, list: &Path, n_runs: usize, o: &SlurmOptions) -> String {
    let tasks = n_tasks(n_runs, o.chunk);
    let mut s = String::new();
    let _ = writeln!(s, "#!/bin/bash");
    let _ = writeln!(
        s,
        "# Written by `adcs-hil campaign --backend slurm`: {n_runs} runs of {} in {tasks} array tasks of up to {} runs.",
        dir.display(),
        o.chunk
    );
    let _ = writeln!(s, "#SBATCH --job-name={}", o.job_name);
    let limit = o.concurrency.map_or(String::new(), |c| format!("%{c}"));
    let _ = writeln!(s, "#SBATCH --array=0-{}{limit}", tasks.saturating_sub(1));
    let _ = writeln!(s, "#SBATCH --output={}/slurm/task-%A_%a.out", dir.display());
    let _ = writeln!(s, "#SBATCH --ntasks=1");
    let _ = writeln!(s, "#SBATCH --cpus-per-task={}", o.cpus_per_task);
    if let Some(t) = &o.time {
        let _ = writeln!(s, "#SBATCH --time={t}");
    }
    if let Some(m) = &o.mem {
        let _ = writeln!(s, "#SBATCH --mem={m}");
    }
    if let Some(p) = &o.partition {
        let _ = writeln!(s, "#SBATCH --partition={p}");
    }
    let _ = writeln!(s, "set -u");
    let _ = writeln!(s, "list={}", quote(&list.to_string_lossy()));
    let _ = writeln!(s, "chunk={}", o.chunk);
    let _ = writeln!(s, "first=$(( SLURM_ARRAY_TASK_ID * chunk + 1 ))");
    let _ = writeln!(s, "rc=0");
    let _ = writeln!(
        s,
        "for i in $(sed -n \"${{first}},$(( first + chunk - 1 ))p\" \"$list\"); do"
    );
    let _ = writeln!(
        s,
        "  {} campaign run-one {} --index \"$i\" || rc=1",
        quote(&exe.to_string_lossy()),
        quote(&dir.to_string_lossy())
    );
    let _ = writeln!(s, "done");
    let _ = writeln!(s, "exit $rc");
    s
}

/// One line of `squeue -h -o '%i|%T'`: a task or a pending range of an array job.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QueueLine {
    pub job_id: String,
    pub state: String,
    /// Array tasks the line stands for (a pending range `12_[3-5%2]` is three).
    pub tasks: usize,
}

/// Parses `squeue -h -o '%i|%T'` output.
pub fn parse_squeue(out: &str) -> Vec<QueueLine> {
    out.lines()
        .filter_map(|l| {
            let (id, state) = l.trim().split_once('|')?;
            let tasks = match id.split_once("_[") {
                Some((_, range)) => {
                    let range = range.trim_end_matches(']');
                    let range = range.split('%').next().unwrap_or("");
                    range
                        .split(',')
                        .map(|r| match r.split_once('-') {
                            Some((a, b)) => match (a.parse::<usize>(), b.parse::<usize>()) {
                                (Ok(a), Ok(b)) if b >= a => b - a + 1,
                                _ => 1,
                            },
                            None => 1,
                        })
                        .sum()
                }
                None => 1,
            };
            Some(QueueLine {
                job_id: id.to_string(),
                state: state.to_string(),
                tasks,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squeue_ranges_count_their_tasks() {
        let q = parse_squeue("12_[3-5,9%2]|PENDING\n12_1|RUNNING\n12_2|RUNNING\n");
        assert_eq!(q.len(), 3);
        assert_eq!(q[0].tasks, 4);
        assert_eq!(q[1].state, "RUNNING");
    }

    #[test]
    fn script_chunks_and_limits() {
        let o = SlurmOptions {
            job_name: "c".into(),
            chunk: 3,
            concurrency: Some(2),
            partition: None,
            time: Some("00:10:00".into()),
            mem: None,
            cpus_per_task: 1,
        };
        let s = script(
            Path::new("/b/adcs-hil"),
            Path::new("/c d"),
            Path::new("/c d/l"),
            7,
            &o,
        );
        assert!(s.contains("#SBATCH --array=0-2%2\n"), "{s}");
        assert!(s.contains("'/b/adcs-hil' campaign run-one '/c d' --index \"$i\""));
        assert!(s.contains("#SBATCH --time=00:10:00\n"));
    }
}
