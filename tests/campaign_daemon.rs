//! `adcs-hil campaign` with `loop = "daemon_fsw"`: each run is the product's closed loop (the
//! daemon in lockstep as a child process, the reference flight software over UDP). Three
//! dispersed runs from near β Pictoris (slow, the star in view), 300 s each: every run
//! acquires, converges and points; its summary's pointing rms is the one recomputed here from
//! the run's own `truth.csv` (boresight against the star's apparent direction, from the
//! convergence the flight software logged, tracker valid) and meets the 30″ requirement; the
//! summaries do not depend on the thread count; the report aggregates the pointing error.

mod common;

use adcs_hil::config;
use adcs_hil::env::aberration;
use common::campaign::{summaries, tmp, write, PICSAT};
use common::check::rel_close;
use common::exe::{run, stderr, stdout};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;

fn dispersions() -> String {
    "seed = 11\nloop = \"daemon_fsw\"\nduration_s = 300.0\ndetumble_rate_degps = 0.5\n\
     [requirements]\npointing_rms_max_arcsec = 30.0\n\
     [[disperse]]\nkey = \"devices.gyro1.initial_bias_radps\"\napply = \"offset\"\n\
     dist = \"uniform\"\nmin = -2e-4\nmax = 2e-4\nper_axis = true\n"
        .to_string()
}

fn campaign(cfg: &Path, disp: &Path, out: &Path, jobs: usize) -> std::process::Output {
    run(&[
        "campaign",
        cfg.to_str().unwrap(),
        "--dispersions",
        disp.to_str().unwrap(),
        "--runs",
        "3",
        "--out",
        out.to_str().unwrap(),
        "--jobs",
        &jobs.to_string(),
    ])
}

/// The pointing rms of a recorded daemon run, from its truth alone: rows from `from_s` on
/// where the star tracker's latest devices row was valid.
fn rms_from_records(dir: &Path, from_s: f64) -> (f64, usize) {
    let c = config::load(Path::new(PICSAT)).unwrap().config;
    let epoch0 = c.scenario.epoch().unwrap();
    let star = c.payload.target();
    let truth = common::csv::Table::read_path_unchecked(&dir.join("truth.csv"));
    let devices = common::csv::Table::read_path_unchecked(&dir.join("devices.csv"));
    let (dt, valid) = (devices.column("t_s"), devices.column("st_valid"));
    let col = |k: &str| truth.column(k);
    let t = col("t_s");
    let (mut sum2, mut n, mut k) = (0.0, 0usize, 0usize);
    for (i, &ti) in t.iter().enumerate() {
        while k < dt.len() && dt[k] <= ti + 1e-9 {
            k += 1;
        }
        if ti < from_s || k == 0 || valid[k - 1] < 0.5 {
            continue;
        }
        let epoch = epoch0 + hifitime::Duration::from_seconds(ti);
        let r = Vector3::new(col("x_m")[i], col("y_m")[i], col("z_m")[i]);
        let v = Vector3::new(col("vx_mps")[i], col("vy_mps")[i], col("vz_mps")[i]);
        let dir_i = aberration::apparent_star_gcrf(&star, epoch, r, v);
        let q_s_i = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(
            col("qs0")[i],
            col("qs1")[i],
            col("qs2")[i],
            col("qs3")[i],
        ));
        // the boresight in GCRF from the structural attitude (not the recorded bore_* column)
        let b_i = q_s_i.inverse() * c.payload.boresight_s();
        let e = b_i.angle(&dir_i) / ARCSEC;
        sum2 += e * e;
        n += 1;
    }
    ((sum2 / n as f64).sqrt(), n)
}

#[test]
fn daemon_fsw_runs_point_within_the_requirement_and_repeat_across_thread_counts() {
    let d = tmp("daemon-fsw");
    let cfg = write(
        &d,
        "near.toml",
        &format!("base = \"{PICSAT}\"\n{}", common::fsw::near_beta_pic()),
    );
    let disp = write(&d, "d.toml", &dispersions());
    let (a, b) = (d.join("a"), d.join("b"));
    let o = campaign(&cfg, &disp, &a, 2);
    assert!(o.status.success(), "{}{}", stdout(&o), stderr(&o));
    let sa = summaries(&a, 3);
    for (i, s) in sa.iter().enumerate() {
        let v: serde_json::Value = serde_json::from_str(s).unwrap();
        assert_eq!(v["status"], "ok", "run {i}: {s}");
        assert_eq!(v["loop"], "daemon_fsw");
        let conv = v["pointing_converged_s"]
            .as_f64()
            .unwrap_or_else(|| panic!("run {i} did not converge: {s}"));
        let rms = v["pointing_rms_arcsec"].as_f64().unwrap();
        let max = v["pointing_max_arcsec"].as_f64().unwrap();
        assert!(v["acquisition_time_s"].as_f64().unwrap() < conv, "{s}");
        assert!(rms > 1.0 && rms < 30.0 && max >= rms, "run {i}: {s}");
        assert_eq!(v["pass"], true, "run {i}: {s}");
        // The summary's rms is the truth's, recomputed here.
        let (want, n) = rms_from_records(&a.join(format!("runs/{i:04}/daemon")), conv);
        assert!(n > 50, "run {i}: {n} rows");
        // (1e-6: the quaternion and the boresight column are each rounded to their CSV digits)
        assert!(rel_close(rms, want, 1e-6, 0.0), "run {i}: {rms} vs {want}");
        println!("run {i}: converged at {conv} s, pointing {rms:.2}″ rms, {max:.2}″ max");
    }
    assert_ne!(sa[0], sa[1], "different draws, different runs");
    // One thread: the same bytes (lockstep: the link's timing does not enter the physics).
    let o = campaign(&cfg, &disp, &b, 1);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(summaries(&b, 3), sa);
    // The report aggregates the pointing error.
    let o = run(&["campaign", "report", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("report/report.json")).unwrap())
            .unwrap();
    let text = report.to_string();
    assert!(text.contains("pointing_rms_arcsec"), "{text}");
    assert!(a.join("report/pointing_rms_hist.png").is_file());
}
