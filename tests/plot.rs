//! `adcs-hil plot` on real runs: the steps of `scripts/docs-img` (which makes the README's
//! figures) in a scratch folder. A 4500 s closed loop in lockstep (the daemon and the
//! reference flight software, its library in this process, over UDP: detumble, rate damping,
//! acquisition, pointing) and a 10 s closed loop on the wall clock (the step lateness only a
//! paced run has). Every figure kind is checked to be a PNG of the figure size (and an SVG),
//! and its figures against the records: the pointing rms against one recomputed here from
//! `truth.csv`, `devices.csv` and `modes.csv`, the link frame counts and the lateness sample
//! count against the daemon's own summary. A malformed CSV is an error naming file and line;
//! a torn last row is dropped; a folder without inputs for a figure skips it.

mod common;

use std::path::{Path, PathBuf};
use std::time::Duration;

use adcs_fsw::config::FswConfig;
use adcs_fsw::flight::Flight;
use adcs_fsw::link::{Control, UdpLink};
use adcs_fsw::run::{modes_csv, RunOptions, Session};
use adcs_hil::env::aberration;
use common::check::rel_close;
use common::daemon::{scratch, Daemon, PICSAT};
use nalgebra::Vector3;

const KINDS: [&str; 8] = [
    "rate_norm",
    "rates_axes",
    "pointing_error",
    "wheels",
    "torquers",
    "torque_budget",
    "lateness",
    "links",
];
const ARCSEC: f64 = std::f64::consts::PI / 648_000.0;
const OILS_UDP: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/oils-udp.toml");

/// The flight software flies `config` for `duration_s` (lockstep when `lockstep`, else on the
/// unit clock); returns the run folder and the daemon's summary.
fn closed_loop(dir: &Path, config: &str, lockstep: bool, duration_s: f64) -> (PathBuf, String) {
    let run = dir.join("run");
    let d = if lockstep {
        Daemon::start(Path::new(config), &run, &["--clock", "lockstep"])
    } else {
        let dur = format!("{}", duration_s + 2.0);
        Daemon::start(
            Path::new(config),
            &run,
            &["--clock", "realtime", "--duration", &dur],
        )
    };
    let mut link = UdpLink::connect(d.unit.unwrap(), Duration::from_secs(5), 2).unwrap();
    let mut control =
        lockstep.then(|| Control::connect(d.control, Duration::from_secs(60)).unwrap());
    let mut flight = Flight::new(FswConfig::default()).unwrap();
    flight.verbose = false;
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut s = Session::start(&mut link, control.as_mut()).unwrap();
    s.fly(
        &mut flight,
        &mut link,
        control.as_mut(),
        Some(duration_s),
        &opts,
    )
    .unwrap();
    if let Some(c) = control.as_mut() {
        let off = s.sim_offset_ms().unwrap();
        std::fs::write(run.join("modes.csv"), modes_csv(&flight, off)).unwrap();
        c.stop().unwrap();
    }
    let (summary, status) = d.wait();
    assert!(status.success(), "{summary}");
    (run, summary)
}

fn plot(args: &[&str]) -> (String, String, bool) {
    let o = common::exe::run(&[&["plot"], args].concat());
    (
        common::exe::stdout(&o),
        common::exe::stderr(&o),
        o.status.success(),
    )
}

/// The PNG's width and height from its IHDR (after checking the signature).
fn png_size(p: &Path) -> (u32, u32) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert_eq!(&b[..8], b"\x89PNG\r\n\x1a\n", "{}: not a PNG", p.display());
    assert_eq!(&b[12..16], b"IHDR", "{}", p.display());
    let be = |i: usize| u32::from_be_bytes(b[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

/// The number after `key` in `text` (up to the next space or comma).
fn number_after(text: &str, key: &str) -> f64 {
    let at = text
        .find(key)
        .unwrap_or_else(|| panic!("no {key:?} in:\n{text}"));
    let rest = &text[at + key.len()..];
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("{key:?} followed by {rest:?}"))
}

/// The `name:` line of the plot output.
fn line<'a>(out: &'a str, name: &str) -> &'a str {
    out.lines()
        .find(|l| l.starts_with(&format!("{name}:")))
        .unwrap_or_else(|| panic!("no {name} line in:\n{out}"))
}

fn check_figure(dir: &Path, name: &str) {
    assert_eq!(
        png_size(&dir.join(format!("{name}.png"))),
        (1000, 600),
        "{name}"
    );
    let svg = std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap();
    assert!(
        svg.starts_with("<svg"),
        "{name}.svg: {}",
        &svg[..svg.len().min(80)]
    );
}

#[test]
fn every_figure_of_a_closed_loop_run_and_their_figures() {
    let dir = scratch("plot-lockstep");
    let (run, summary) = closed_loop(&dir, PICSAT, true, 4500.0);
    let out_dir = dir.join("img");
    let (out, err, ok) = plot(&[run.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    println!("{out}");
    assert!(ok, "{err}");
    for k in KINDS {
        if k == "lateness" {
            assert!(line(&out, k).contains("skipped"), "{out}");
            continue;
        }
        assert!(!line(&out, k).contains("skipped"), "{out}");
        check_figure(&out_dir, k);
    }

    // The pointing rms, recomputed from the records: the truth rows from the flight
    // software's convergence on, where the latest devices row at or before says the tracker
    // is valid.
    let p = line(&out, "pointing_error");
    let rms_plot = number_after(p, "rms ");
    let rows_plot = number_after(p, "over ") as usize;
    let modes = common::csv::Table::read_path_unchecked(&run.join("modes.csv"));
    let conv = modes
        .rows()
        .find(|r| r.s("event") == "converged")
        .map(|r| r.get("t_s"))
        .expect("pointing converged in 4500 s");
    assert!(
        rel_close(number_after(p, "from t = "), conv, 1e-3, 1.0),
        "{p}"
    );
    let truth = common::csv::Table::read_path_unchecked(&run.join("truth.csv"));
    let dev = common::csv::Table::read_path_unchecked(&run.join("devices.csv"));
    let (dt, dvalid) = (dev.column("t_s"), dev.column("st_valid"));
    let c = adcs_hil::config::load(Path::new(PICSAT)).unwrap().config;
    let (epoch0, star) = (c.scenario.epoch().unwrap(), c.payload.target());
    let (mut sum2, mut n) = (0.0, 0usize);
    for r in truth.rows() {
        let t = r.get("t_s");
        let k = dt.iter().take_while(|d| **d <= t + 1e-9).count();
        if t < conv || k == 0 || dvalid[k - 1] < 0.5 {
            continue;
        }
        let v = |a: &str, b: &str, c: &str| Vector3::new(r.get(a), r.get(b), r.get(c));
        let dir = aberration::apparent_star_gcrf(
            &star,
            epoch0 + hifitime::Duration::from_seconds(t),
            v("x_m", "y_m", "z_m"),
            v("vx_mps", "vy_mps", "vz_mps"),
        );
        let e = v("bore_x", "bore_y", "bore_z").angle(&dir) / ARCSEC;
        sum2 += e * e;
        n += 1;
    }
    let rms = (sum2 / n as f64).sqrt();
    println!("pointing rms recomputed: {rms:.3} arcsec over {n} rows (plot: {rms_plot} over {rows_plot})");
    assert_eq!(rows_plot, n);
    assert!(rel_close(rms_plot, rms, 1e-3, 1e-3), "{rms_plot} vs {rms}");
    assert!(
        rms < 30.0,
        "converged pointing rms {rms} arcsec above the 30\" requirement"
    );

    // The link frame counts against the daemon's summary (`link unit-udp    in N frames / …,
    // out M frames`).
    let l = line(&out, "links");
    for link in ["unit-udp", "control-udp"] {
        let s = summary
            .lines()
            .find(|x| x.trim_start().starts_with(&format!("link {link}")))
            .unwrap_or_else(|| panic!("no {link} in the daemon summary:\n{summary}"));
        let (fin, fout) = (number_after(s, " in "), number_after(s, ", out "));
        assert_eq!(number_after(l, &format!("{link} ")), fin, "{l} / {s}");
        assert_eq!(
            number_after(l, &format!("{link} {fin} in / ")),
            fout,
            "{l} / {s}"
        );
        assert!(fin > 0.0);
    }
    assert!(l.contains("0 bad frames in, 0 error replies out"), "{l}");

    // The torque budget's ranking, as the paper's Figure 13: residual dipole largest, SRP
    // smallest.
    let b = line(&out, "torque_budget");
    let rms = [
        "residual dipole (A23) rms ",
        "gravity gradient (A22) rms ",
        "aerodynamic drag (A16-A17) rms ",
        "solar radiation pressure (A18-A21) rms ",
    ]
    .map(|k| number_after(b, k));
    println!("torque budget rms {rms:?} N·m");
    assert!(
        rms[1..].iter().all(|r| *r < rms[0]) && rms[..3].iter().all(|r| *r > rms[3]),
        "{b}"
    );
}

#[test]
fn the_lateness_figure_of_a_paced_closed_loop_run() {
    let dir = scratch("plot-realtime");
    let (run, summary) = closed_loop(&dir, OILS_UDP, false, 8.0);
    let out_dir = dir.join("img");
    let (out, err, ok) = plot(&[run.to_str().unwrap(), "--out", out_dir.to_str().unwrap()]);
    println!("{out}");
    assert!(ok, "{err}");
    check_figure(&out_dir, "lateness");
    check_figure(&out_dir, "links");
    let l = line(&out, "lateness");
    // the daemon's `lateness  p50 X µs, … (N samples)`
    let s = summary
        .lines()
        .find(|x| x.trim_start().starts_with("lateness"))
        .unwrap_or_else(|| panic!("no lateness in:\n{summary}"));
    assert_eq!(
        number_after(l, "µs ("),
        number_after(s, "µs ("),
        "{l} / {s}"
    );
    assert_eq!(
        number_after(l, "p50 "),
        number_after(s, "p50 "),
        "{l} / {s}"
    );
    assert!(line(&out, "pointing_error").contains("whole run"), "{out}");
    // 8 s: the tracker never acquires, so the rms window is empty (said, not NaN)
    assert!(
        line(&out, "pointing_error").contains("no truth row in the rms window"),
        "{out}"
    );
}

#[test]
fn a_malformed_csv_names_file_and_line_a_torn_row_is_dropped_and_missing_inputs_skip() {
    let dir = scratch("plot-bad");
    let run = dir.join("sim");
    let o = common::exe::run(&[
        "simulate",
        PICSAT,
        "--duration",
        "20",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", common::exe::stderr(&o));
    // a torn last row (a kill -9 inside a write) is dropped
    let truth = run.join("truth.csv");
    let text = std::fs::read_to_string(&truth).unwrap();
    std::fs::write(&truth, format!("{text}21.0,1.5,")).unwrap();
    let img = dir.join("img");
    let (out, err, ok) = plot(&[run.to_str().unwrap(), "--out", img.to_str().unwrap()]);
    assert!(ok, "{err}");
    println!("{out}");
    for k in ["rate_norm", "rates_axes", "wheels", "torquers"] {
        check_figure(&img, k);
    }
    assert!(
        line(&out, "pointing_error").contains("skipped (no scenario"),
        "{out}"
    );
    assert!(
        line(&out, "lateness").contains("skipped (no lateness.csv"),
        "{out}"
    );
    assert!(
        line(&out, "links").contains("skipped (no wire.pcapng"),
        "{out}"
    );
    // without --out the figures go beside the run folder, which holds only the run's files
    let (_, err, ok) = plot(&[run.to_str().unwrap()]);
    assert!(ok, "{err}");
    check_figure(&dir.join("sim-plots"), "rate_norm");
    assert!(!run.join("plots").exists() && !run.join("rate_norm.png").exists());
    // with the scenario given, the pointing error and the budget are drawn
    let (out, err, ok) = plot(&[
        run.to_str().unwrap(),
        "--out",
        img.to_str().unwrap(),
        "--config",
        PICSAT,
    ]);
    assert!(ok, "{err}");
    check_figure(&img, "pointing_error");
    check_figure(&img, "torque_budget");
    assert!(!line(&out, "torque_budget").contains("skipped"), "{out}");

    // a cell that is not a number, on line 5
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut cells: Vec<&str> = lines[4].split(',').collect();
    cells[11] = "fast";
    lines[4] = cells.join(",");
    std::fs::write(&truth, lines.join("\n") + "\n").unwrap();
    let (_, err, ok) = plot(&[run.to_str().unwrap(), "--out", img.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("truth.csv:5: column wx_radps: \"fast\" is not a number"),
        "{err}"
    );
    // a short row, on line 3
    lines[4] = text.lines().nth(4).unwrap().to_string();
    lines[2] = "1.0,2.0".into();
    std::fs::write(&truth, lines.join("\n") + "\n").unwrap();
    let (_, err, ok) = plot(&[run.to_str().unwrap(), "--out", img.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        err.contains("truth.csv:3: 2 fields, the header has 24"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}
