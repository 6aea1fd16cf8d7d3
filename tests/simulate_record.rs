//! `adcs-hil simulate` records the devices: faults scheduled in a config appear in
//! `devices.csv` (each device's `*_faults` column and the values it reports) exactly while they
//! are active, every injection and clear is in `fault_events.csv` at its time, and the devices
//! recover after the clear. A write error is an error (not a silent drop), and a run that stops
//! midway keeps the rows written so far.

mod common;

use common::check::zip_exact;
use common::csv::{Row, Table};
use common::exe::run;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-rec-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The time column of a recorded row.
fn t_s(r: &Row) -> f64 {
    r.get("t_s")
}

/// picsat.toml with `faults = []` replaced and every telemetry row recorded (0.1 s).
fn config_with(dir: &Path, faults: &str) -> PathBuf {
    let text = std::fs::read_to_string(PICSAT)
        .unwrap()
        .replacen("faults = []", &format!("faults = [\n{faults}\n]"), 1)
        .replacen("truth_step_s = 1.0", "truth_step_s = 0.1", 1)
        .replacen("devices_step_s = 1.0", "devices_step_s = 0.1", 1);
    let p = dir.join("faults.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn has(flags: &str, f: &str) -> bool {
    flags.split('|').any(|x| x == f)
}

/// Within half a step of [a, b).
fn within(t: f64, a: f64, b: f64) -> bool {
    t > a - 0.05 && t < b - 0.05
}

#[test]
fn every_scheduled_fault_is_in_the_recorded_telemetry_with_recovery() {
    let dir = tmp("sched");
    let faults = r#"
  { device = "magnetometer", at_s = 0.5, fault = { kind = "noise_scale", factor = 3.0 } },
  { device = "star_tracker", at_s = 1.0, duration_s = 0.5, fault = { kind = "dropout" } },
  { device = "rw_y", at_s = 1.5, duration_s = 1.0, fault = { kind = "wheel_held" } },
  { device = "gyro1", at_s = 2.0, duration_s = 1.5, fault = { kind = "bias_step", bias_si = [0.02, 0.0, 0.0] } },
  { device = "mtq_x", at_s = 2.5, duration_s = 1.0, fault = { kind = "mtq_stuck_on", level = 0.5 } },
  { device = "unit", at_s = 4.0, duration_s = 0.5, fault = { kind = "power_cycle" } },"#;
    let cfg = config_with(&dir, faults);
    let out = dir.join("out");
    let o = run(&[
        "simulate",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "6",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("6 scheduled, 29 edges logged"),
        "{summary}"
    );

    // fault_events.csv: every edge at its time
    let ev = Table::read_path_unchecked(&out.join("fault_events.csv"));
    let events: Vec<(f64, &str, &str, &str)> = ev
        .rows()
        .map(|r| (t_s(&r), r.cell(1), r.cell(2), r.cell(3)))
        .collect();
    let expect = |t: f64, d: &str, f: &str, e: &str| {
        assert!(
            events
                .iter()
                .any(|x| (x.0 - t).abs() < 1e-9 && x.1 == d && x.2 == f && x.3 == e),
            "missing {t} {d} {f} {e} in {events:?}"
        );
    };
    expect(0.5, "magnetometer", "noise_scale", "injected");
    expect(1.0, "star_tracker", "dropout", "injected");
    expect(1.5, "star_tracker", "dropout", "cleared");
    expect(1.5, "rw_y", "wheel_held", "injected");
    expect(2.5, "rw_y", "wheel_held", "cleared");
    expect(2.0, "gyro1", "bias_step", "injected");
    expect(3.5, "gyro1", "bias_step", "cleared");
    expect(2.5, "mtq_x", "mtq_stuck_on", "injected");
    expect(3.5, "mtq_x", "mtq_stuck_on", "cleared");
    for d in [
        "gyro1",
        "gyro2",
        "magnetometer",
        "star_tracker",
        "mtq_x",
        "mtq_y",
        "mtq_z",
        "rw_x",
        "rw_y",
        "rw_z",
    ] {
        expect(4.0, d, "power_cycle", "injected");
        expect(4.5, d, "power_cycle", "cleared");
    }
    assert_eq!(events.len(), 29); // 1 + 2 × 4 + 2 × 10 (the unit fault on every device)
    assert!(!events
        .iter()
        .any(|e| e.1 == "magnetometer" && e.2 == "noise_scale" && e.3 == "cleared"));

    // devices.csv: flags exactly while active, the values as the fault specifies, recovery
    let dv = Table::read_path(&out.join("devices.csv"), 60);
    let tr = Table::read_path_unchecked(&out.join("truth.csv"));
    let (dv, tr): (Vec<_>, Vec<_>) = (dv.rows().collect(), tr.rows().collect());
    // truth.csv ends with the final state (t = 6 s), which has no device sample: one row more
    let (tr, end) = tr.split_at(tr.len() - 1);
    assert!(
        (t_s(&end[0]) - 6.0).abs() < 1e-9,
        "truth.csv ends at the run's end"
    );
    let mut seen = HashMap::<&str, usize>::new();
    for (r, truth) in zip_exact("devices.csv rows vs truth.csv", &dv, tr) {
        let t = t_s(r);
        assert!((t - t_s(truth)).abs() < 1e-9);
        let powered_off = within(t, 4.0, 4.5);
        // gyro 1: a bias step of 0.02 rad/s on its X axis, seen against gyro 2 (same part, same
        // turn-on bias, sensor frame S; the truth columns are in A)
        let g1 = r.s("g1_faults");
        assert_eq!(has(g1, "bias_step"), within(t, 2.0, 3.5), "t = {t}: {g1}");
        if r.get("g1_fresh") == 1.0 && r.get("g1_t_meas_s") == t {
            let d = r.get("g1_wx_radps") - r.get("g2_wx_radps");
            let want = if within(t, 2.0, 3.5) { 0.02 } else { 0.0 };
            assert!((d - want).abs() < 2e-3, "t = {t}: gyro 1 − gyro 2 = {d}");
            let w1 = ["g1_wx_radps", "g1_wy_radps", "g1_wz_radps"]
                .iter()
                .map(|c| r.get(c).powi(2))
                .sum::<f64>()
                .sqrt();
            let w = ["wx_radps", "wy_radps", "wz_radps"]
                .iter()
                .map(|c| truth.get(c).powi(2))
                .sum::<f64>()
                .sqrt();
            if !within(t, 2.0, 3.5) {
                assert!((w1 - w).abs() < 3e-3, "t = {t}: |gyro 1| {w1} vs |ω| {w}");
            }
            *seen.entry("g1 frames").or_default() += 1;
        }
        // magnetometer: noise ×3 from 0.5 s to the end
        assert_eq!(has(r.s("mag_faults"), "noise_scale"), t > 0.45, "t = {t}");
        // star tracker: no frames during the dropout (after the 0.2 s latency line empties)
        let st = r.s("st_faults");
        assert_eq!(has(st, "dropout"), within(t, 1.0, 1.5), "t = {t}: {st}");
        if within(t, 1.25, 1.5) || within(t, 4.05, 4.5) {
            assert_eq!(r.get("st_fresh"), 0.0, "t = {t}");
        }
        // wheel Y held, the others idle (rows record the wheel mode)
        let mode = r.s("rw_y_mode");
        let want = if powered_off {
            "off"
        } else if within(t, 1.5, 2.5) {
            "held"
        } else {
            "idle"
        };
        assert_eq!(mode, want, "t = {t}");
        assert_eq!(has(r.s("rw_y_faults"), "wheel_held"), within(t, 1.5, 2.5));
        // MTQ X stuck on at half its 0.2 A·m² while commanded 0, then back to the remanence
        let m = r.get("mtq_x_dipole_am2");
        assert_eq!(r.get("mtq_x_cmd_am2"), 0.0);
        assert_eq!(
            has(r.s("mtq_x_faults"), "mtq_stuck_on"),
            within(t, 2.5, 3.5)
        );
        if within(t, 2.6, 3.5) {
            assert!((m - 0.1).abs() < 1e-3, "t = {t}: {m}");
        } else if t > 3.75 {
            assert!(
                m.abs() <= 1e-3 + 1e-6,
                "t = {t}: back to the remanence, {m}"
            );
        }
        // unit power cycle: every device flags it, no sensor frames, then they boot
        for p in [
            "g1", "g2", "mag", "st", "mtq_x", "mtq_y", "mtq_z", "rw_x", "rw_y", "rw_z",
        ] {
            assert_eq!(
                has(r.s(&format!("{p}_faults")), "power_cycle"),
                powered_off,
                "t = {t} {p}"
            );
        }
        if powered_off && t > 4.05 {
            for p in ["g1", "g2", "mag"] {
                assert_eq!(r.get(&format!("{p}_fresh")), 0.0, "t = {t} {p}");
            }
            *seen.entry("off rows").or_default() += 1;
        }
        if t > 4.75 {
            assert_eq!(r.get("g1_fresh"), 1.0, "t = {t}: gyro 1 booted");
            assert_eq!(r.get("mag_fresh"), 1.0, "t = {t}: magnetometer booted");
        }
    }
    assert!(seen["g1 frames"] > 50 && seen["off rows"] >= 4, "{seen:?}");
}

#[test]
fn a_failed_write_is_an_error() {
    let dir = tmp("full");
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("devices.csv")).unwrap();
    // (--force: the folder holds a file of a run, which the run writes through)
    let o = run(&[
        "simulate",
        PICSAT,
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "5",
        "--force",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("devices.csv") && e.to_lowercase().contains("no space"),
        "{e}"
    );
}

#[test]
fn a_run_that_stops_midway_keeps_its_rows() {
    // 60 km: drag brings the spacecraft down within minutes; the plant then stops.
    let dir = tmp("reentry");
    let r = 6_378_137.0 + 60e3;
    let v = (3.986004415e14f64 / r).sqrt();
    let text = std::fs::read_to_string(PICSAT).unwrap();
    let i = text.find("[orbit.keplerian]").unwrap();
    let j = text[i..].find("\n[").unwrap() + i + 1;
    let text = format!(
        "{}[orbit.state]\nr_gcrf_m = [{r}, 0.0, 0.0]\nv_gcrf_mps = [0.0, {}, {}]\n\n{}",
        &text[..i],
        v * 0.6,
        v * 0.8,
        &text[j..]
    );
    let cfg = dir.join("reentry.toml");
    std::fs::write(&cfg, text).unwrap();
    let out = dir.join("out");
    let o = run(&[
        "simulate",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "3600",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("plant stopped"), "{e}");
    let truth = Table::read_path_unchecked(&out.join("truth.csv"));
    let devices = Table::read_path_unchecked(&out.join("devices.csv"));
    let last = t_s(&truth.row(truth.len() - 1));
    println!("stopped after {last} s, {} truth rows", truth.len());
    assert!(truth.len() > 10 && last < 3600.0);
    // every row up to the stop is there: 1 s rows, and the truth the plant stopped at (a row
    // of its own unless the stop fell on a row time)
    let ts: Vec<f64> = truth.column("t_s");
    let stop = ts[ts.len() - 1];
    let whole = stop.floor() as usize + 1;
    assert!(
        ts.len() == whole || ts.len() == whole + 1,
        "{} rows to {stop} s",
        ts.len()
    );
    for (k, t) in ts[..whole].iter().enumerate() {
        assert!((t - k as f64).abs() < 1e-9, "row {k} at {t} s");
    }
    // and the device sample of the step that stopped it (0.1 s steps)
    let dev_last = t_s(&devices.row(devices.len() - 1));
    println!("last devices row at {dev_last} s");
    assert!(
        dev_last <= stop && stop - dev_last <= 0.1 + 1e-9,
        "{dev_last} vs {stop}"
    );
}
