//! The progress bar and the live status line, on a terminal and off it:
//! - in a `tmux` pane, `simulate` and a scaled `run --duration` show a bar with the sim time,
//!   the real-time factor and the ETA, and a realtime `run` a status line (mode, |ω|, pointing
//!   error, link counters, lateness p99); each is erased before the summary;
//! - with stdout a pipe, `simulate` prints its summary and nothing of the bar.

mod common;

use std::time::{Duration, Instant};

use common::daemon::{config, scratch};
use common::exe::{run, stdout, EXE};
use common::tmux::{plain, Tmux};

/// Waits (≤ 60 s) for the pane's program to exit; the screen it left.
fn finished(t: &Tmux) -> String {
    let t0 = Instant::now();
    while !t.dead() {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "still running:\n{}",
            t.capture()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    t.capture_with_history()
}

/// The real-time factor `xK` a bar or status line shows (NaN when there is none).
fn factor(line: &str) -> f64 {
    line.split(" x")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

#[test]
fn simulate_shows_a_bar_on_a_terminal_and_erases_it() {
    let dir = scratch("progress-simulate");
    let cfg = config(&dir, "");
    let out = dir.join("sim");
    let cmd = format!(
        "{EXE} simulate {} --duration 600 --out {} --force",
        cfg.display(),
        out.display()
    );
    let t = Tmux::start_recorded("simulate", &cmd, 160, 20);
    let screen = finished(&t);
    assert!(screen.contains("adcs-hil simulate:"), "{screen}");
    assert!(!screen.contains("ETA"), "the bar was not erased:\n{screen}");
    // The bar was drawn (a fast run may draw it only once or twice).
    let written = t.written();
    let bar = plain(&written)
        .split(['\r', '\n'])
        .filter_map(|l| l.find("simulate [").map(|i| l[i..].to_string()))
        .rfind(|l| l.contains("ETA"))
        .unwrap_or_else(|| panic!("no bar in what simulate wrote:\n{written:?}"));
    println!("{bar}");
    for want in ["%", "/ 600.0 s", "real time"] {
        assert!(bar.contains(want), "no `{want}` in {bar:?}");
    }
}

#[test]
fn simulate_piped_prints_no_bar() {
    let dir = scratch("progress-piped");
    let cfg = config(&dir, "");
    let out = dir.join("sim");
    let o = run(&[
        "simulate",
        cfg.to_str().unwrap(),
        "--duration",
        "60",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::exe::stderr(&o));
    let text = stdout(&o);
    assert!(text.starts_with("adcs-hil simulate:"), "{text}");
    for not in ["ETA", "real time  ", "\r", "\x1b"] {
        assert!(!text.contains(not), "`{not:?}` on a piped stdout:\n{text}");
    }
}

#[test]
fn scaled_run_shows_a_bar_and_realtime_run_a_status_line() {
    let dir = scratch("progress-run");
    let cfg = config(&dir, "");
    let daemon = |clock: &str, duration: &str, out: &str| {
        format!(
            "{EXE} run {} --clock {clock} --duration {duration} --out {} --unit-udp 127.0.0.1:0 --control-udp 127.0.0.1:0",
            cfg.display(),
            dir.join(out).display()
        )
    };
    let t = Tmux::start_sized("run-bar", &daemon("scaled:20", "60", "scaled"), 200, 20);
    // A second in (the first frames hold the start-up).
    let bar = t.wait_for("the bar", |s| {
        s.lines()
            .find(|l| l.starts_with("run [") && l.contains("ETA") && !l.contains("sim 0."))
            .map(str::to_string)
    });
    println!("{bar}");
    assert!(bar.contains("/ 60.0 s"), "{bar}");
    assert!(
        common::check::rel_close(factor(&bar), 20.0, 0.2, 0.0),
        "scaled:20, yet {bar:?}"
    );
    let screen = finished(&t);
    assert!(
        screen.contains("adcs-hil run: stopped by the duration"),
        "{screen}"
    );
    assert!(!screen.contains("ETA"), "the bar was not erased:\n{screen}");

    let t = Tmux::start_sized("run-line", &daemon("realtime", "3", "realtime"), 200, 20);
    // Once the run is a second in: a p99 measured.
    let line = t.wait_for("the status line", |s| {
        s.lines()
            .find(|l| l.starts_with("t ") && !l.starts_with("t 0.") && !l.contains("p99 -"))
            .map(str::to_string)
    });
    println!("{line}");
    let want = [
        "(realtime)  Idle  |ω| ",
        " rad/s  err 0.00°",
        "unit-udp 0/0 err 0 drop 0",
        "control-udp 0/0 err 0 drop 0",
        " µs",
    ];
    for w in want {
        assert!(line.contains(w), "no `{w}` in {line:?}");
    }
    assert!(
        common::check::rel_close(factor(&line), 1.0, 0.2, 0.0),
        "realtime, yet {line:?}"
    );
    let screen = finished(&t);
    assert!(
        screen.contains("adcs-hil run: stopped by the duration"),
        "{screen}"
    );
    assert!(
        !screen.contains("(realtime)  Idle"),
        "the line was not erased:\n{screen}"
    );
}
