//! Hostile I/O around the binary: signals, full disks, outputs that are inputs, existing
//! outputs, closed pipes and odd CSV or user text. Each test runs the command of the issue's
//! reproducer and checks the exit status, the message (said once, naming the file and cause)
//! and the files: every CSV has its header and only whole rows (every line ends with `\n` and
//! has the header's field count; after SIGKILL the last may be a torn fragment of a row, which
//! readers drop), and an existing output survives a failed run.

mod common;

use common::exe::{run, stderr, EXE};
use std::io::Read;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Checks that `path` is a CSV of whole rows with `header` fields; returns its data rows.
fn whole_csv(path: &Path) -> Vec<Vec<String>> {
    whole_csv_torn(path, false)
}

/// As [`whole_csv`]; with `torn_ok` (after SIGKILL, which can stop write(2) between pages)
/// the file may end in a fragment of one row without its newline, which must be shorter than
/// a row and is not returned (readers drop it: `adcs_hil::record::whole_rows`).
fn whole_csv_torn(path: &Path, torn_ok: bool) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let (text, torn) = adcs_hil::record::whole_rows(&text);
    assert!(
        torn.is_empty() || torn_ok,
        "{}: the last line is cut: {torn:?}",
        path.display(),
    );
    let mut lines = text.lines();
    let header = lines
        .next()
        .unwrap_or_else(|| panic!("{}: no header", path.display()));
    assert!(
        header.starts_with("t_s,"),
        "{}: header {header}",
        path.display()
    );
    let n = header.split(',').count();
    assert!(
        torn.split(',').count() <= n,
        "{}: the torn tail has more fields than a row: {torn:?}",
        path.display()
    );
    lines
        .enumerate()
        .map(|(i, l)| {
            let f: Vec<String> = l.split(',').map(str::to_string).collect();
            assert_eq!(
                f.len(),
                n,
                "{}: row {} has {} of {n} fields",
                path.display(),
                i + 1,
                f.len()
            );
            f
        })
        .collect()
}

/// The three files of a run folder, each whole.
fn whole_run(dir: &Path) -> [Vec<Vec<String>>; 3] {
    whole_run_torn(dir, false)
}

/// As [`whole_run`], each file allowed a torn last row (see [`whole_csv_torn`]).
fn whole_run_torn(dir: &Path, torn_ok: bool) -> [Vec<Vec<String>>; 3] {
    ["truth.csv", "devices.csv", "fault_events.csv"].map(|f| whole_csv_torn(&dir.join(f), torn_ok))
}

/// picsat.toml with every row recorded (0.1 s) and a text replacement.
fn config(dir: &Path, from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(PICSAT)
        .unwrap()
        .replacen("truth_step_s = 1.0", "truth_step_s = 0.1", 1)
        .replacen("devices_step_s = 1.0", "devices_step_s = 0.1", 1)
        .replacen(from, to, 1);
    let p = dir.join("scenario.toml");
    std::fs::write(&p, text).unwrap();
    p
}

/// Starts a long simulate run into `out` and waits until rows reach truth.csv (flushed at
/// least every second).
fn long_run(out: &Path) -> std::process::Child {
    let mut child = Command::new(EXE)
        .args(["simulate", PICSAT, "--out", s(out), "--duration", "3000000"])
        .env("RUST_LOG", "warn")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        let len = std::fs::metadata(out.join("truth.csv")).map_or(0, |m| m.len());
        if len > 2000 {
            return child;
        }
        if started.elapsed() > Duration::from_secs(120) || child.try_wait().unwrap().is_some() {
            let _ = child.kill();
            panic!("no rows after {:?}", started.elapsed());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn stop_with(sig: i32, code: i32, name: &str) {
    let dir = tmp(name);
    let out = dir.join("out");
    let mut child = long_run(&out);
    // SAFETY: kill(2) on our own child.
    assert_eq!(unsafe { libc::kill(child.id() as i32, sig) }, 0);
    let started = Instant::now();
    let status = loop {
        if let Some(st) = child.try_wait().unwrap() {
            break st;
        }
        if started.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the run did not stop within 60 s of the signal");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let (mut so, mut se) = (String::new(), String::new());
    child
        .stdout
        .take()
        .unwrap()
        .read_to_string(&mut so)
        .unwrap();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut se)
        .unwrap();
    assert_eq!(status.code(), Some(code), "{status:?}\n{se}");
    assert!(
        so.contains("momentum, energy") && so.contains("truth.csv"),
        "summary:\n{so}"
    );
    let line = so
        .lines()
        .find(|l| l.contains(&format!("stopped          by {name}")))
        .unwrap_or_else(|| panic!("no stop line:\n{so}"));
    let t_stop: f64 = line
        .rsplit("t = ")
        .next()
        .unwrap()
        .trim_end_matches(" s")
        .parse()
        .unwrap();
    let [truth, devices, events] = whole_run(&out);
    assert!(
        truth.len() > 10 && !devices.is_empty(),
        "{} truth rows",
        truth.len()
    );
    let t_last: f64 = truth.last().unwrap()[0].parse().unwrap();
    // (the summary's time is SimTime::as_seconds, the row's t_ns × 1e-9: equal to rounding)
    assert!(
        (t_last - t_stop).abs() < 1e-6,
        "the last truth row ({t_last} s) is the state the run stopped at ({t_stop} s)"
    );
    // a step boundary (0.1 s steps)
    assert!(
        (t_last * 10.0 - (t_last * 10.0).round()).abs() < 1e-6,
        "{t_last}"
    );
    assert!(events.is_empty());
    let rows = |k: usize| so.contains(&format!("({k} rows)"));
    assert!(
        rows(truth.len()) && rows(devices.len()),
        "row counts in\n{so}"
    );
}

#[test]
fn sigint_stops_the_run_at_a_step_boundary_with_a_summary_and_whole_files() {
    stop_with(libc::SIGINT, 130, "SIGINT");
}

#[test]
fn sigterm_stops_the_run_likewise_with_status_143() {
    stop_with(libc::SIGTERM, 143, "SIGTERM");
}

#[test]
fn a_kill_leaves_every_file_whole_with_its_header() {
    let dir = tmp("kill");
    let out = dir.join("out");
    let mut child = long_run(&out);
    std::thread::sleep(Duration::from_millis(1500));
    child.kill().unwrap(); // SIGKILL: no handler runs
    let status = child.wait().unwrap();
    assert_eq!(status.signal(), Some(libc::SIGKILL));
    let [truth, devices, _] = whole_run_torn(&out, true);
    // the rows flushed every second are there
    assert!(
        truth.len() > 10 && !devices.is_empty(),
        "{} truth rows",
        truth.len()
    );
}

#[test]
fn a_full_disk_names_the_file_and_its_cause_once() {
    let dir = tmp("devfull");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("truth.csv")).unwrap();
    let o = run(&[
        "simulate",
        PICSAT,
        "--out",
        s(&out),
        "--duration",
        "5",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    let want = format!(
        "error: writing {}: No space left on device (os error 28)",
        out.join("truth.csv").display()
    );
    assert!(e.contains(&want), "{e}");
    assert_eq!(e.matches("No space left on device").count(), 1, "{e}");
}

/// Unmounts on drop, whatever the test did.
struct Mount(PathBuf);

impl Drop for Mount {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

#[test]
fn a_disk_that_fills_midway_leaves_whole_rows_in_every_file() {
    let dir = tmp("tmpfs");
    let mnt = dir.join("mnt");
    std::fs::create_dir_all(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=200k", "tmpfs", s(&mnt)])
        .stderr(Stdio::piped())
        .output();
    let ok = matches!(&mounted, Ok(o) if o.status.success());
    if !ok {
        eprintln!(
            "SKIPPED a_disk_that_fills_midway_leaves_whole_rows_in_every_file: cannot mount a 200 KB tmpfs here ({}); the full-disk message is still checked through /dev/full",
            match &mounted {
                Ok(o) => stderr(o),
                Err(e) => e.to_string(),
            }
            .trim()
        );
        return;
    }
    let _guard = Mount(mnt.clone());
    let cfg = config(&dir, "", "");
    let out = mnt.join("run");
    let o = run(&["simulate", s(&cfg), "--out", s(&out), "--duration", "3000"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert_eq!(e.matches("No space left on device").count(), 1, "{e}");
    assert!(
        e.starts_with("error: writing ") && e.contains(".csv: No space"),
        "{e}"
    );
    let [truth, devices, _events] = whole_run(&out);
    assert!(!truth.is_empty() && !devices.is_empty());
}

#[test]
fn env_refuses_to_write_over_its_input() {
    let dir = tmp("same");
    let input = dir.join("same.csv");
    let text = "utc,lat_deg,lon_deg,alt_km\n2018-01-22T00:00:00Z,10,20,505\n";
    std::fs::write(&input, text).unwrap();
    let link = dir.join("link.csv");
    std::os::unix::fs::symlink(&input, &link).unwrap();
    let other = dir.join(".").join("same.csv");
    for out in [&input, &link, &other] {
        let o = run(&["env", "igrf", "--csv", s(&input), "--out", s(out)]);
        assert_eq!(o.status.code(), Some(1), "--out {}", out.display());
        assert!(stderr(&o).contains("is the input"), "{}", stderr(&o));
        assert_eq!(std::fs::read_to_string(&input).unwrap(), text);
    }
}

/// The names in a folder (to see that no temporary file is left).
fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_bad_row_midway_leaves_an_existing_env_output_as_it_was() {
    let dir = tmp("badrow");
    let input = dir.join("in.csv");
    std::fs::write(
        &input,
        "utc,lat_deg,lon_deg,alt_km\n2018-01-22T00:00:00Z,10,20,505\n2018-01-22T00:00:00Z,95,20,505\n",
    )
    .unwrap();
    let out = dir.join("out.csv");
    std::fs::write(&out, "precious\n").unwrap();
    let o = run(&["env", "igrf", "--csv", s(&input), "--out", s(&out)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("in.csv:3: lat_deg 95"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
    assert_eq!(names(&dir), ["in.csv", "out.csv"]);
    // and a good run replaces it whole
    std::fs::write(
        &input,
        "utc,lat_deg,lon_deg,alt_km\n2018-01-22T00:00:00Z,10,20,505\n",
    )
    .unwrap();
    let o = run(&["env", "igrf", "--csv", s(&input), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("utc,lat_deg") && text.lines().count() == 2,
        "{text}"
    );
    assert_eq!(names(&dir), ["in.csv", "out.csv"]);
}

/// A two-body orbit from 100 km at a tenth of the circular speed: it falls within minutes.
fn propagate_falling(out: &Path, duration: &str) -> Output {
    run(&[
        "propagate",
        "--epoch",
        "2018-01-22T00:00:00Z",
        "--r-gcrf",
        "6478137,0,0",
        "--v-gcrf",
        "0,780,0",
        "--forces",
        "two-body",
        // sub-orbital on purpose: refused at validation without this
        "--allow-reentry-or-escape",
        "--duration",
        duration,
        "--output-step",
        "60",
        "--out",
        s(out),
    ])
}

#[test]
fn a_reentry_leaves_an_existing_propagate_output_as_it_was() {
    let dir = tmp("reentry");
    let out = dir.join("eph.csv");
    std::fs::write(&out, "precious\n").unwrap();
    let o = propagate_falling(&out, "3600");
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("re-entered") && e.contains("eph.csv is unchanged"),
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "precious\n");
    assert_eq!(names(&dir), ["eph.csv"]);
}

#[test]
fn propagate_always_writes_the_end_state() {
    let dir = tmp("end");
    let rows = |step: &str| {
        let out = dir.join(format!("eph-{step}.csv"));
        let o = run(&[
            "propagate",
            "--epoch",
            "2018-01-22T00:00:00Z",
            "--r-gcrf",
            "-1195244.19,6778566.68,0",
            "--v-gcrf",
            "971.709,171.339,7545.603",
            "--forces",
            "two-body",
            "--duration",
            "150",
            "--output-step",
            step,
            "--out",
            s(&out),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        whole_csv(&out)
    };
    let r60 = rows("60");
    let t: Vec<&str> = r60.iter().map(|r| r[0].as_str()).collect();
    assert_eq!(t, ["0", "60", "120", "150"]);
    let r30 = rows("30");
    assert_eq!(
        r60.last(),
        r30.last(),
        "the end state is the same whatever the output step"
    );
}

#[test]
fn a_run_folder_holds_only_that_runs_files() {
    let dir = tmp("folder");
    let out = dir.join("out");
    let sim = |force: bool| {
        let mut a = vec!["simulate", PICSAT, "--out", s(&out), "--duration", "2"];
        if force {
            a.push("--force");
        }
        run(&a)
    };
    // a new folder, then the same again: refused without --force, replaced with it
    assert!(sim(false).status.success());
    let o = sim(false);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("previous run") && stderr(&o).contains("--force"),
        "{}",
        stderr(&o)
    );
    let o = sim(true);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        names(&out),
        [
            ".adcs-hil-run",
            "devices.csv",
            "fault_events.csv",
            "truth.csv"
        ]
    );
    whole_run(&out);
    // a file that is not the run's: refused with or without --force, and kept
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let before = std::fs::read(out.join("truth.csv")).unwrap();
    for force in [false, true] {
        let o = sim(force);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("notes.txt"), "{}", stderr(&o));
    }
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    assert_eq!(std::fs::read(out.join("truth.csv")).unwrap(), before);
    // a regular file as --out: said once, naming the path and that it is a file
    let file = dir.join("plain");
    std::fs::write(&file, "x").unwrap();
    let o = run(&["simulate", PICSAT, "--out", s(&file), "--duration", "2"]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    let want = format!(
        "error: --out {}: it is a file, not a folder",
        file.display()
    );
    assert!(e.contains(&want) && !e.contains("File exists"), "{e}");
    assert_eq!(e.matches("not a folder").count(), 1, "{e}");
}

/// Runs with standard output on a pipe whose reader is already gone.
fn closed_pipe(args: &[&str]) -> Output {
    let mut fds = [0; 2];
    // SAFETY: pipe2 fills two descriptors we then own.
    assert_eq!(unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) }, 0);
    // SAFETY: the descriptors are ours and open; each is owned once.
    let (r, w) = unsafe {
        use std::os::fd::FromRawFd;
        (
            std::fs::File::from_raw_fd(fds[0]),
            std::fs::File::from_raw_fd(fds[1]),
        )
    };
    drop(r);
    Command::new(EXE)
        .args(args)
        .env("RUST_LOG", "warn")
        .stdout(Stdio::from(w))
        .output()
        .unwrap()
}

#[test]
fn a_closed_pipe_ends_the_process_quietly() {
    let dir = tmp("pipe");
    let out = dir.join("out");
    for args in [
        vec!["check-config", PICSAT],
        vec!["simulate", PICSAT, "--out", s(&out), "--duration", "2"],
        vec!["simulate", PICSAT, "--torque-budget", "--duration", "10"],
    ] {
        let o = closed_pipe(&args);
        let e = stderr(&o);
        assert!(
            !e.contains("panicked") && !e.contains("Broken pipe"),
            "{args:?}: {e}"
        );
        // killed by SIGPIPE, as `yes | :` is (a shell reports 141)
        assert_eq!(
            o.status.signal(),
            Some(libc::SIGPIPE),
            "{args:?}: {:?}",
            o.status
        );
    }
    // the run's files were complete before the summary was printed
    let [truth, _, _] = whole_run(&out);
    assert_eq!(truth.len(), 3);
}

#[test]
fn env_reads_a_byte_order_mark_and_refuses_a_column_named_twice() {
    let dir = tmp("bom");
    let input = dir.join("in.csv");
    let out = dir.join("out.csv");
    std::fs::write(&input, "\u{feff}utc\n2018-01-22T00:00:00Z\n").unwrap();
    let o = run(&["env", "sun", "--csv", s(&input), "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(&out).unwrap().lines().count(), 2);
    std::fs::write(
        &input,
        "utc,lat_deg,lon_deg,alt_km,lat_deg\n2018-01-22T00:00:00Z,10,20,505,11\n",
    )
    .unwrap();
    let o = run(&["env", "igrf", "--csv", s(&input)]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("column `lat_deg` is named twice"),
        "{}",
        stderr(&o)
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn user_text_in_messages_is_escaped() {
    let dir = tmp("escape");
    let cfg = config(
        &dir,
        "name = \"picsat\"",
        "name = \"x\\u001b[32m\\n/etc/fake.toml: ok\"",
    );
    let o = run(&["check-config", s(&cfg)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let so = String::from_utf8_lossy(&o.stdout);
    assert!(!so.contains('\u{1b}'), "{so}");
    assert_eq!(
        so.lines().filter(|l| l.ends_with(": ok")).count(),
        1,
        "{so}"
    );
    assert!(so.contains("x\\u{1b}[32m\\n/etc/fake.toml: ok"), "{so}");
    // a CSV cell in an error
    let input = dir.join("in.csv");
    std::fs::write(&input, "utc\n2018\u{1b}[31m\n").unwrap();
    let o = run(&["env", "sun", "--csv", s(&input)]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        !e.contains('\u{1b}') && e.contains("2018\\u{1b}[31m"),
        "{e}"
    );
}

#[test]
fn env_help_lists_the_columns_of_every_model() {
    let o = run(&["env", "--help"]);
    let h = String::from_utf8_lossy(&o.stdout);
    for c in [
        "lat_deg",
        "b_north_nt",
        "f107a",
        "ap_array",
        "rho_kgm3",
        "x_m",
    ] {
        assert!(h.contains(c), "env --help lacks {c}:\n{h}");
    }
    let o = run(&["env", "msis", "--help"]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("t_exo_k"));
}
