//! `adcs-hil campaign` on the local backend: dispersed PicSat detumble runs (120 s each), each
//! folder's config replayable with `simulate`, the summaries independent of the thread count,
//! a resumed campaign running only what is missing, the report's figures recomputed from the
//! summaries, and bad dispersions refused before any run, naming file, line and key.

mod common;

use common::campaign::{summaries, tmp, write, PICSAT, SHORT};
use common::exe::{run, stderr, stdout};
use std::path::Path;

fn campaign(disp: &Path, runs: usize, out: &Path, jobs: usize) -> std::process::Output {
    run(&[
        "campaign",
        PICSAT,
        "--dispersions",
        disp.to_str().unwrap(),
        "--runs",
        &runs.to_string(),
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        &jobs.to_string(),
    ])
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

#[test]
fn local_runs_replay_alone_repeat_across_thread_counts_and_resume() {
    let d = tmp("local");
    let disp = write(&d, "short.toml", SHORT);
    let (a, b) = (d.join("a"), d.join("b"));
    let o = campaign(&disp, 6, &a, 2);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    assert!(stdout(&o).contains("6 to fly"), "{}", stdout(&o));
    let sa = summaries(&a, 6);
    for (i, s) in sa.iter().enumerate() {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        assert_eq!(v["index"], i);
        assert_eq!(v["status"], "ok", "run {i}: {s}");
        assert_eq!(v["simulated_s"], 120.0);
        // The dispersed tip-off is the run's initial rate.
        let w = &json(&a.join(format!("runs/{i:04}/dispersed.json")))["values"];
        let w0: f64 = (0..3)
            .map(|k| {
                w[format!("attitude.tipoff_omega_a_degps[{k}]")]
                    .as_f64()
                    .unwrap()
                    .powi(2)
            })
            .sum::<f64>()
            .sqrt();
        let got = v["initial_rate_degps"].as_f64().unwrap();
        assert!(
            common::check::rel_close(got, w0, 1e-9, 0.0),
            "run {i}: {got} vs {w0}"
        );
    }
    // Different runs, different draws and results.
    assert_ne!(sa[0], sa[1]);

    // One thread: the same bytes.
    let o = campaign(&disp, 6, &b, 1);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summaries(&b, 6), sa);

    // A run's config alone through `simulate`: the same final rate as its summary.
    let v: serde_json::Value = serde_json::from_str(&sa[3]).unwrap();
    let o = run(&[
        "simulate",
        a.join("runs/0003/config.toml").to_str().unwrap(),
        "--out",
        d.join("replay").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let line = text
        .lines()
        .find(|l| l.contains("body rate"))
        .unwrap_or_else(|| panic!("no body rate line: {text}"));
    let end: f64 = line
        .split('→')
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    let want = v["final_rate_degps"].as_f64().unwrap();
    assert!(
        (end - want).abs() <= 5e-5,
        "simulate {end} deg/s, summary {want}"
    );
    assert!(text.contains("Detumbling mode"), "{text}");

    // Resumed: nothing to do; a lost summary is flown again, to the same bytes.
    let o = campaign(&disp, 6, &a, 2);
    assert!(stdout(&o).contains("0 to fly"), "{}", stdout(&o));
    std::fs::remove_file(a.join("runs/0004/summary.json")).unwrap();
    let o = campaign(&disp, 6, &a, 2);
    assert!(stdout(&o).contains("1 to fly"), "{}", stdout(&o));
    assert_eq!(summaries(&a, 6), sa);

    // Another campaign into the same folder is refused.
    let other = write(&d, "other.toml", &SHORT.replace("seed = 77", "seed = 78"));
    let o = campaign(&other, 6, &a, 2);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("holds another campaign"),
        "{}",
        stderr(&o)
    );

    // The report: counts, a percentile recomputed from the summaries, the Wilson interval.
    let o = run(&["campaign", "report", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = json(&a.join("report/report.json"));
    assert_eq!(r["runs"], 6);
    assert_eq!(r["completed"], 6);
    let mut fin: Vec<f64> = sa
        .iter()
        .map(|s| {
            serde_json::from_str::<serde_json::Value>(s).unwrap()["final_rate_degps"]
                .as_f64()
                .unwrap()
        })
        .collect();
    fin.sort_by(f64::total_cmp);
    let m = r["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "final_rate_degps")
        .expect("final_rate_degps in the report");
    let p50 = m["percentiles"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["q"] == 0.5)
        .unwrap()["value"]
        .as_f64()
        .unwrap();
    assert!(
        common::check::rel_close(p50, (fin[2] + fin[3]) / 2.0, 1e-12, 0.0),
        "{p50} vs {fin:?}"
    );
    let passed = fin.iter().filter(|w| **w <= 1.5).count();
    let all = r["pass_rates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "all")
        .unwrap();
    assert_eq!(all["passed"], passed);
    let (lo, hi) = (
        all["wilson95"][0].as_f64().unwrap(),
        all["wilson95"][1].as_f64().unwrap(),
    );
    let rate = passed as f64 / 6.0;
    assert!(
        lo <= rate && rate <= hi && lo >= 0.0 && hi <= 1.0,
        "{lo} {rate} {hi}"
    );
    for png in ["detumble_time_hist.png", "detumble_time_cdf.png"] {
        let p = a.join("report").join(png);
        if fin.iter().any(|w| *w < 0.2) {
            let bytes = std::fs::read(&p).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", p.display());
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

/// A run that fails is recorded with its error; the others are not held up; the campaign run
/// again flies only the failed one. (The runs are flown one by one with `run-one`, what a Slurm
/// array task calls, after a `--dry-run` made their folders; run 1's config is then broken.)
#[test]
fn a_failed_run_is_recorded_reported_and_flown_again() {
    let d = tmp("failed");
    let disp = write(&d, "short.toml", SHORT);
    let a = d.join("a");
    let o = run(&[
        "campaign",
        PICSAT,
        "--dispersions",
        disp.to_str().unwrap(),
        "--runs",
        "3",
        "--out",
        a.to_str().unwrap(),
        "--backend",
        "slurm",
        "--dry-run",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("#SBATCH --array=0-2\n"),
        "{}",
        stdout(&o)
    );
    let cfg = a.join("runs/0001/config.toml");
    let text = std::fs::read_to_string(&cfg).unwrap();
    std::fs::write(
        &cfg,
        text.replace("[spacecraft]", "[spacecraft]\nmass = 3.5"),
    )
    .unwrap();
    for i in 0..3 {
        let o = run(&[
            "campaign",
            "run-one",
            a.to_str().unwrap(),
            "--index",
            &i.to_string(),
        ]);
        assert_eq!(o.status.success(), i != 1, "run {i}: {}", stderr(&o));
    }
    let s = json(&a.join("runs/0001/summary.json"));
    assert_eq!(s["status"], "failed");
    let e = s["error"].as_str().unwrap();
    assert!(e.contains("config.toml") && e.contains("mass_kg"), "{e}");
    let o = run(&["campaign", "status", a.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("3 runs: 2 done, 1 failed, 0 missing"),
        "{}",
        stdout(&o)
    );
    let o = run(&["campaign", "report", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = json(&a.join("report/report.json"));
    assert_eq!(
        (r["completed"].as_u64(), r["failed"].as_u64()),
        (Some(2), Some(1))
    );
    assert_eq!(r["worst"][0]["index"], 1);
    let all = r["pass_rates"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "all")
        .unwrap();
    assert_eq!(all["judged"], 3);
    // Again, locally: only run 1 (its config drawn again) flies, and it now passes.
    let o = campaign(&disp, 3, &a, 2);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("1 to fly"), "{}", stdout(&o));
    assert_eq!(json(&a.join("runs/0001/summary.json"))["status"], "ok");
    let _ = std::fs::remove_dir_all(&d);
}

/// Refused before any run: the error names the dispersions file, the line and the key.
#[test]
fn bad_dispersions_are_refused_before_any_run() {
    let d = tmp("bad");
    let head = "seed = 1\nloop = \"unit_detumble\"\nduration_s = 60.0\n";
    let cases: [(&str, String, usize, &[&str]); 5] = [
        (
            "unknown key",
            format!("{head}[[disperse]]\nkey = \"spacecraft.mass\"\ndist = \"uniform\"\nmin = 3.0\nmax = 4.0\n"),
            5,
            &["`spacecraft.mass`", "did you mean `mass_kg`"],
        ),
        (
            "negative mass",
            format!("{head}\n[[disperse]]\nkey = \"spacecraft.mass_kg\"\ndist = \"normal\"\nmean = 3.5\nsigma = 0.5\n"),
            6,
            &["`spacecraft.mass_kg`", "non-physical", "truncate it"],
        ),
        (
            "inertia past the triangle inequality",
            format!("{head}[[disperse]]\nkey = \"spacecraft.inertia_s_kgm2\"\napply = \"scale\"\ndist = \"uniform\"\nmin = 0.9\nmax = 1.1\nper_axis = true\n"),
            5,
            &["`spacecraft.inertia_s_kgm2`", "non-physical", "triangle"],
        ),
        (
            "inertia scaled through zero",
            format!("{head}[[disperse]]\nkey = \"spacecraft.inertia_s_kgm2\"\napply = \"scale\"\ndist = \"normal\"\nmean = 1.0\nsigma = 0.2\n"),
            5,
            &["`spacecraft.inertia_s_kgm2`", "must stay > 0"],
        ),
        (
            "unknown loop",
            "seed = 1\nloop = \"hardware\"\n".to_string(),
            2,
            &["`loop`", "not a loop", "daemon_fsw"],
        ),
    ];
    for (what, text, line, needles) in cases {
        let f = write(&d, "d.toml", &text);
        let out = d.join("out");
        let o = campaign(&f, 4, &out, 1);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{what}: {e}");
        let at = format!("{}:{line}:", f.display());
        assert!(e.contains(&at), "{what}: wants {at} in: {e}");
        for n in needles {
            assert!(e.contains(n), "{what}: wants {n} in: {e}");
        }
        assert!(!out.exists(), "{what}: the campaign folder was made");
    }
    let _ = std::fs::remove_dir_all(&d);
}
