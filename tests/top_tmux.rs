//! `adcs-hil top` in a real terminal: a detached `tmux` session (120 × 40) runs it against a
//! daemon in real time. Two screen captures a second apart show the simulation time
//! advancing; the keys `f` `1` inject the menu's first fault (gyro 1 bias step), which then
//! appears in top's fault list and in the daemon's own status (`ctl --json status`); `c`
//! clears it; `p` pauses (the time stands still), `s` takes one step, `p` resumes; `q` quits. A second top sees its daemon killed and says so on a restored screen.
//!
//! tmux comes from `scripts/setup`. Each test gets its own tmux server (`-L`), so nothing
//! touches a user's sessions; the server and the daemon are ended by drop guards.

mod common;

use std::time::{Duration, Instant};

use common::daemon::{config, scratch, Daemon};
use common::exe::{run, stdout, EXE};
use common::tmux::Tmux;

/// The `sim time X s` top shows.
fn sim_time(screen: &str) -> Option<f64> {
    let rest = screen.split("sim time ").nth(1)?;
    rest.split_whitespace().next()?.parse().ok()
}

fn top_cmd(d: &Daemon) -> String {
    format!("{EXE} top --control {}", d.control)
}

#[test]
fn top_shows_time_advancing_and_injects_a_fault_from_the_keyboard() {
    let dir = scratch("top");
    let cfg = config(&dir, "");
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "realtime"]);
    let tmux = Tmux::start("top", &top_cmd(&d));
    let t1 = tmux.wait_for("sim time", sim_time);
    std::thread::sleep(Duration::from_millis(1500));
    let t2 = tmux.wait_for("later sim time", |s| sim_time(s).filter(|t| *t > t1));
    println!("sim time {t1} s, then {t2} s");
    // Real time, 1.5 s apart (less a refresh period and a loaded machine's slack).
    assert!(t2 - t1 >= 0.5, "realtime: {t1} s then {t2} s, 1.5 s apart");
    let screen = tmux.capture();
    for want in [
        "real-time factor",
        "mode Idle",
        "|ω|",
        "pointing error",
        "lateness p50",
        "unit-udp",
        "control-udp",
        "active faults",
        "none",
    ] {
        assert!(screen.contains(want), "no `{want}` in:\n{screen}");
    }
    assert!(!screen.contains("gyro1: bias_step"), "{screen}");

    tmux.keys("f");
    tmux.wait_for("fault menu", |s| {
        s.contains("inject a fault ").then_some(())
    });
    tmux.keys("1");
    let screen = tmux.wait_for("the injected fault", |s| {
        (s.contains("gyro1: bias_step") && s.contains("live injected faults: 1"))
            .then(|| s.to_string())
    });
    assert!(screen.contains("inject gyro 1: bias step"), "{screen}");
    // The daemon holds it (not only the screen).
    let c = d.control.to_string();
    let o = run(&["ctl", "--control", &c, "--json", "status"]);
    let j: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    assert_eq!(j["active_faults"]["gyro1"][0], "bias_step", "{j}");

    tmux.keys("c");
    tmux.wait_for("the cleared fault list", |s| {
        (!s.contains("gyro1: bias_step") && s.contains("live injected faults: 0")).then_some(())
    });
    // p pauses: the time stands still; s takes one 0.1 s step; p resumes.
    tmux.keys("p");
    let t3 = tmux.wait_for("the paused state", |s| {
        s.contains("state Paused").then(|| sim_time(s)).flatten()
    });
    std::thread::sleep(Duration::from_millis(600));
    assert_eq!(
        sim_time(&tmux.capture()),
        Some(t3),
        "paused, yet the time moved"
    );
    tmux.keys("s");
    let t4 = tmux.wait_for("the step", |s| {
        s.contains("step 1: ok").then(|| sim_time(s)).flatten()
    });
    assert!(
        common::check::rel_close(t4 - t3, 0.1, 1e-6, 0.0),
        "one step from {t3} s gave {t4} s"
    );
    tmux.keys("p");
    tmux.wait_for("the resumed run", |s| {
        (s.contains("state Running") && sim_time(s).is_some_and(|t| t > t4)).then_some(())
    });
    tmux.keys("q");
    let t0 = Instant::now();
    while !tmux.dead() {
        assert!(
            t0.elapsed() < Duration::from_secs(10),
            "top did not quit on q"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn top_says_so_when_the_daemon_goes_away() {
    let dir = scratch("top-gone");
    let cfg = config(&dir, "");
    let mut d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "realtime"]);
    let tmux = Tmux::start("gone", &format!("{} --timeout 1", top_cmd(&d)));
    tmux.wait_for("sim time", sim_time);
    d.child.kill().unwrap();
    d.child.wait().unwrap();
    let t0 = Instant::now();
    let screen = loop {
        let s = tmux.capture_with_history();
        if s.contains("stopped answering") {
            break s;
        }
        assert!(t0.elapsed() < Duration::from_secs(20), "no message:\n{s}");
        std::thread::sleep(Duration::from_millis(100));
    };
    // The alternate screen is gone: top's view is no longer drawn.
    assert!(!screen.contains("real-time factor"), "{screen}");
    let t0 = Instant::now();
    while !tmux.dead() {
        assert!(t0.elapsed() < Duration::from_secs(10), "top did not exit");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Off a terminal top refuses at once, pointing at `ctl status`; on one, a port nobody serves
/// is a plain error before the screen changes.
#[test]
fn top_needs_a_terminal_and_a_daemon() {
    let o = run(&["top", "--control", "127.0.0.1:9"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stdout(&o).is_empty(), "{}", stdout(&o));
    let e = common::exe::stderr(&o);
    assert!(
        e.contains("needs a terminal") && e.contains("ctl --control"),
        "{e}"
    );

    let tmux = Tmux::start(
        "nobody",
        &format!("{EXE} top --control 127.0.0.1:9 --timeout 1"),
    );
    let t0 = Instant::now();
    while !tmux.dead() {
        assert!(t0.elapsed() < Duration::from_secs(10), "top did not exit");
        std::thread::sleep(Duration::from_millis(50));
    }
    let screen = tmux.capture_with_history();
    assert!(screen.contains("error: "), "{screen}");
    assert!(screen.contains("127.0.0.1:9"), "{screen}");
    assert!(!screen.contains("sim time"), "{screen}");
}
