//! `adcs-hil identify` from the command line: the recorder's `devices.csv` read directly (an
//! `adcs-hil simulate` run, open loop), the report, the TOML snippet and the PNG figures; bad
//! input named by file, line and column; no usable open-loop stretch said so, with no numbers.

mod common;

use common::exe::{run, stderr, stdout};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-identify-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn picsat() -> String {
    common::data::repo_path("hil-config/picsat.toml")
        .display()
        .to_string()
}

#[test]
fn a_simulate_run_folder_is_identified_with_report_snippet_and_figures() {
    let d = dir("sim");
    let run_dir = d.join("run");
    let o = run(&[
        "simulate",
        &picsat(),
        "--out",
        run_dir.to_str().unwrap(),
        "--duration",
        "400",
        "--controller",
        "none",
    ]);
    assert!(o.status.success(), "simulate: {}", stderr(&o));
    let out = d.join("id");
    let o = run(&[
        "identify",
        run_dir.to_str().unwrap(),
        "--config",
        &picsat(),
        "--out",
        out.to_str().unwrap(),
        "--no-disturbances",
    ]);
    let text = stdout(&o);
    assert!(o.status.success(), "identify: {}\n{text}", stderr(&o));
    for want in [
        "1 open-loop stretches",
        "4 subsets",
        "I_xx = ",
        "gyro bias z = ",
        "eq. 11:",
        "eq. 12 identification (2 subsets)",
        "eq. 12 validation (2 subsets)",
        "[spacecraft]",
        "inertia_s_kgm2 = [",
        "[devices.gyro1]",
        "initial_bias_radps = [",
        "detumble: no detumbling stretch",
    ] {
        assert!(text.contains(want), "missing `{want}` in:\n{text}");
    }
    // The snippet parses as TOML with the config's keys.
    let snippet = std::fs::read_to_string(out.join("identified.toml")).expect("identified.toml");
    let v: toml::Value = toml::from_str(&snippet).expect("the snippet is TOML");
    assert_eq!(
        v["spacecraft"]["inertia_s_kgm2"]
            .as_array()
            .map(|a| a.len()),
        Some(3)
    );
    for png in ["eq12_step1_identification.png", "eq12_step2_validation.png"] {
        let bytes = std::fs::read(out.join(png)).expect("figure written");
        assert!(bytes.starts_with(b"\x89PNG"), "{png} is a PNG");
    }
    let _ = std::fs::remove_dir_all(&d);
}

const HEADER: &str = "t,gx,gy,gz";

fn write_csv(d: &std::path::Path, rows: &[String]) -> String {
    let p = d.join("tm.csv");
    let mut s = String::from(HEADER);
    s.push('\n');
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    std::fs::write(&p, s).expect("write csv");
    p.display().to_string()
}

fn identify_csv(csv: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "identify",
        csv,
        "--config",
        &picsat_static(),
        "--column",
        "time=t",
        "--column",
        "gyro_x=gx",
        "--column",
        "gyro_y=gy",
        "--column",
        "gyro_z=gz",
        "--column",
        "gyro_valid=",
        "--column",
        "gyro_fresh=",
        "--column",
        "mag_x=",
        "--column",
        "st_q0=",
        "--column",
        "mtq_x=",
        "--column",
        "rw_x=",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

fn picsat_static() -> &'static str {
    Box::leak(picsat().into_boxed_str())
}

fn rows(n: usize) -> Vec<String> {
    (0..n)
        .map(|k| format!("{},0.03,-0.01,0.02", k as f64 + 1.0))
        .collect()
}

fn assert_refused(o: &std::process::Output, want: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "stderr: {err}");
    for w in want {
        assert!(err.contains(w), "missing `{w}` in: {err}");
    }
    assert!(
        !stdout(o).contains("I_xx"),
        "no numbers on a refused input: {}",
        stdout(o)
    );
}

#[test]
fn a_cell_that_is_not_a_number_is_named_by_line_and_column() {
    let d = dir("nan");
    let mut r = rows(50);
    r[20] = "21.0,0.03,abc,0.02".into();
    let csv = write_csv(&d, &r);
    assert_refused(
        &identify_csv(&csv, &[]),
        &["tm.csv:22", "column `gy`", "`abc` is not a number"],
    );
}

#[test]
fn a_truncated_row_and_a_time_going_back_are_named_by_line() {
    let d = dir("trunc");
    let mut r = rows(50);
    r[9] = "10.0,0.03".into();
    let csv = write_csv(&d, &r);
    assert_refused(
        &identify_csv(&csv, &[]),
        &["tm.csv:11", "2 cells, the header has 4"],
    );
    let mut r = rows(50);
    r[30] = "5.0,0.03,-0.01,0.02".into();
    let csv = write_csv(&d, &r);
    assert_refused(
        &identify_csv(&csv, &[]),
        &["tm.csv:32", "column `t`", "does not increase"],
    );
    let mut r = rows(50);
    r[12] = "13.0,0.03,,0.02".into();
    let csv = write_csv(&d, &r);
    assert_refused(
        &identify_csv(&csv, &[]),
        &["tm.csv:14", "column `gy`", "empty cell"],
    );
}

#[test]
fn a_record_without_a_usable_open_loop_stretch_says_so() {
    let d = dir("gappy");
    // Samples 1 s apart but a gap after every 5: no run of 10 without a gap.
    let r: Vec<String> = (0..60)
        .map(|k| format!("{},0.03,-0.01,0.02", (k / 5) as f64 * 20.0 + (k % 5) as f64))
        .collect();
    let csv = write_csv(&d, &r);
    assert_refused(
        &identify_csv(&csv, &[]),
        &["no usable open-loop stretch", "nothing identified"],
    );
    // Torquers on throughout (a mode column saying so).
    let p = d.join("modes.csv");
    let mut s = String::from("t,gx,gy,gz,mode\n");
    for k in 0..200 {
        s.push_str(&format!("{},0.03,-0.01,0.02,detumbling\n", k + 1));
    }
    std::fs::write(&p, s).unwrap();
    let o = identify_csv(p.to_str().unwrap(), &["--column", "mode=mode"]);
    assert_refused(&o, &["no usable open-loop stretch", "nothing identified"]);
}
