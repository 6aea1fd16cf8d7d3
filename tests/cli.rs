//! The command line: `propagate` (good runs and bad arguments), `check-config`, `simulate`.

mod common;
use adcs_hil::dynamics::kepler::propagate_two_body;
use common::check::{zip_exact, Worst};
use common::csv::Table;
use common::exe::{run, stderr};
use common::orekit::*;
use nalgebra::Vector3;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

const R0: &str = "-1195244.1966818217,6778566.6826451905,0.0";
const V0: &str = "971.7092081185328,171.3385507941543,7545.603390701487";

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn propagate_two_body_state_vector_writes_gcrf_csv() {
    let out = tmp("tb").join("eph.csv");
    let o = run(&[
        "propagate",
        "--epoch",
        "2018-01-22T00:00:00Z",
        "--r-gcrf",
        R0,
        "--v-gcrf",
        V0,
        "--duration",
        "3600",
        "--output-step",
        "45",
        "--forces",
        "two-body",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps"));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 81); // 0, 45, …, 3600 (45 s is not a multiple of the 10 s step: interpolated)
    for r in &rows {
        let (rk, vk) = propagate_two_body(&orekit_r0(), &orekit_v0(), r[0], MU);
        assert!(
            (Vector3::new(r[1], r[2], r[3]) - rk).norm() < 1e-3,
            "t = {}",
            r[0]
        );
        assert!(
            (Vector3::new(r[4], r[5], r[6]) - vk).norm() < 1e-6,
            "t = {}",
            r[0]
        );
    }
}

#[test]
fn propagate_from_config_to_stdout() {
    let o = run(&[
        "propagate",
        "--config",
        PICSAT,
        "--duration",
        "120",
        "--output-step",
        "60",
        "--forces",
        "grav:8x8,sun,moon",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 4);
    assert!(rows[1].starts_with("0,-1195244.1966818"), "{}", rows[1]);
}

#[test]
fn propagate_with_cannonball_drag_and_srp_reproduces_orekit_d() {
    // Orekit run (d) with the command-line flags (oracle README §4): one day, every 60 s.
    let out = tmp("drag").join("eph.csv");
    let o = run(&[
        "propagate",
        "--epoch",
        "2018-01-22T00:00:00Z",
        "--r-gcrf",
        R0,
        "--v-gcrf",
        V0,
        "--forces",
        "grav:70x70,sun,moon,drag,srp",
        "--mass",
        "3.5",
        "--area",
        "0.03",
        "--cd",
        "2.2",
        "--cr",
        "1.5",
        "--f107",
        "70",
        "--f107a",
        "70",
        "--ap",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let d = read_orekit("orekit/orekit_d_egm2008_70_sun_moon_drag_srp.csv");
    let c = read_orekit("orekit/orekit_c_egm2008_70_sun_moon.csv");
    let out = Table::read_path(&out, d.len());
    let ours: Vec<_> = out.rows().collect();
    let [it, ix, iy, iz] = ["t_s", "x_m", "y_m", "z_m"].map(|n| out.col(n));
    let mut max_d = Worst::new("propagate vs Orekit (d) |dr| (m)");
    let mut end_c = 0.0;
    assert_eq!(c.len(), d.len(), "Orekit (c) and (d) rows");
    for ((o, rd), rc) in zip_exact("propagate rows vs Orekit (d)", &ours, &d).zip(&c) {
        assert_eq!(o.f(it), rd.t_s);
        let r = Vector3::new(o.f(ix), o.f(iy), o.f(iz));
        max_d.push((r - rd.r_gcrf_m).norm());
        end_c = (r - rc.r_gcrf_m).norm();
    }
    let max_d = max_d.finite_max();
    println!("propagate drag+srp vs Orekit (d): max {max_d:.2e} m over 1 day; vs (c, no drag/SRP) {end_c:.1} m at the end");
    assert!(max_d < 0.05, "{max_d} m");
    assert!(
        end_c > 100.0,
        "drag/SRP not applied? {end_c} m from the no-drag reference"
    );
}

fn bad(args: &[&str], expect: &str) {
    let o = run(args);
    assert!(!o.status.success(), "{args:?} succeeded");
    let e = stderr(&o);
    assert!(e.contains(expect), "{args:?}: expected `{expect}` in:\n{e}");
}

#[test]
fn propagate_rejects_bad_arguments() {
    let sv = [
        "propagate",
        "--epoch",
        "2018-01-22T00:00:00Z",
        "--r-gcrf",
        R0,
        "--v-gcrf",
        V0,
    ];
    let with = |extra: &[&'static str]| -> Vec<&str> {
        sv.iter().copied().chain(extra.iter().copied()).collect()
    };
    bad(
        &with(&["--forces", "grav:8x8,drag", "--f107", "-70"]),
        "--f107",
    );
    bad(
        &with(&["--forces", "grav:8x8,drag", "--ap", "900"]),
        "atmosphere.space_weather.ap_daily",
    );
    bad(
        &with(&["--forces", "grav:8x8,drag", "--area", "0"]),
        "--area",
    );
    bad(
        &with(&["--forces", "grav:70x70,jupiter"]),
        "unknown force `jupiter`",
    );
    bad(&with(&["--forces", "grav:71x71"]), "only goes to degree 70");
    bad(&with(&["--forces", "grav:10x12"]), "order ≤ degree");
    bad(&with(&["--forces", "two-body,sun"]), "cannot be combined");
    bad(&with(&["--forces", "sun,moon"]), "no Earth gravity");
    bad(&with(&["--duration", "-5"]), "--duration");
    bad(&with(&["--output-step", "0"]), "--output-step");
    bad(&with(&["--mass", "-1"]), "--mass");
    bad(&with(&["--mass", "abc"]), "invalid value 'abc'");
    bad(
        &["propagate", "--r-gcrf", R0, "--v-gcrf", V0],
        "need --epoch",
    );
    bad(
        &[
            "propagate",
            "--epoch",
            "2018-02-30T00:00:00Z",
            "--r-gcrf",
            R0,
            "--v-gcrf",
            V0,
        ],
        "epoch",
    );
    bad(
        &[
            "propagate",
            "--epoch",
            "2018-01-22T00:00:00Z",
            "--r-gcrf",
            "1,2",
            "--v-gcrf",
            V0,
        ],
        "three comma-separated numbers",
    );
    bad(
        &[
            "propagate",
            "--epoch",
            "2018-01-22T00:00:00Z",
            "--r-gcrf",
            "1,x,3",
            "--v-gcrf",
            V0,
        ],
        "`x` is not a number",
    );
    bad(
        &[
            "propagate",
            "--epoch",
            "2018-01-22T00:00:00Z",
            "--r-gcrf",
            R0,
        ],
        "--v-gcrf",
    );
    bad(&["propagate", "--duration", "60"], "required");
    bad(
        &[
            "propagate",
            "--config",
            PICSAT,
            "--r-gcrf",
            R0,
            "--v-gcrf",
            V0,
        ],
        "cannot be used with",
    );
    bad(
        &["propagate", "--config", "/nonexistent.toml"],
        "/nonexistent.toml",
    );
}

const TLE1: &str = "1 43132U 18004X   18084.90518637  .00001736  00000-0  78164-4 0  9993";
const TLE2: &str = "2 43132 097.5436 147.3314 0010912 038.1742 322.0265 15.22402283011045";

#[test]
fn propagate_from_a_tle_starts_at_the_sgp4_state() {
    let o = run(&[
        "propagate",
        "--tle1",
        TLE1,
        "--tle2",
        TLE2,
        "--duration",
        "60",
        "--output-step",
        "60",
        "--forces",
        "grav:8x8",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).unwrap();
    let row0: Vec<f64> = text
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    // python-sgp4 + astropy TEME→GCRS at the TLE epoch (tests/data/sgp4/sgp4_picsat_43132.csv)
    let want = Vector3::new(-5771.320377689225, 3733.951932142421, 10.197196014719843) * 1e3;
    let d = (Vector3::new(row0[1], row0[2], row0[3]) - want).norm();
    assert!(d < 1.0, "{d} m");
    // a bad checksum names line and column
    let mut bad1 = TLE1.to_string();
    bad1.replace_range(68..69, "4");
    bad(
        &[
            "propagate",
            "--tle1",
            &bad1,
            "--tle2",
            TLE2,
            "--forces",
            "two-body",
        ],
        "line 1, column 69",
    );
    bad(&["propagate", "--tle1", TLE1], "--tle2");
}

#[test]
fn check_config_reports_file_line_key() {
    let o = run(&["check-config", PICSAT]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("ok"));
    let dir = tmp("cc");
    let bad_file = dir.join("bad.toml");
    std::fs::write(&bad_file, "[spacecraft]\nmass = 3.5\n").unwrap();
    let o = run(&["check-config", bad_file.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("bad.toml:2:1") && e.contains("spacecraft.mass") && e.contains("mass_kg"),
        "{e}"
    );
}

/// A daemon config on `base = "picsat.toml"` checks like picsat.toml itself: ok, its base
/// named, no section left to the defaults.
#[test]
fn check_config_follows_a_base() {
    let oils = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/oils-udp.toml");
    let o = run(&["check-config", oils]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.starts_with(&format!("{oils}: ok\n")), "{out}");
    assert!(out.contains(&format!("  base         {PICSAT}\n")), "{out}");
    assert!(out.contains("attitude 0.01 s"), "{out}");
    assert!(!out.contains("note"), "{out}");
    // an error in the base names the base (through the daughter)
    let dir = tmp("cc-base");
    std::fs::write(dir.join("base.toml"), "[spacecraft]\n\nmass = 3.5\n").unwrap();
    std::fs::write(dir.join("d.toml"), "base = \"base.toml\"\n").unwrap();
    let o = run(&["check-config", dir.join("d.toml").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("base.toml:3:1") && e.contains("`mass_kg`"),
        "{e}"
    );
}

#[test]
fn simulate_writes_truth_and_summary() {
    let dir = tmp("sim");
    let o = run(&[
        "simulate",
        PICSAT,
        "--out",
        dir.to_str().unwrap(),
        "--duration",
        "30",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("momentum, energy")
            && summary.contains("truth")
            && summary.contains("devices.csv")
            && summary.contains("fault_events.csv")
            && summary.contains("none (actuators idle)"),
        "{summary}"
    );
    let text = std::fs::read_to_string(dir.join("truth.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q0,q1,q2,q3,wx_radps,wy_radps,wz_radps,h1_nms,h2_nms,h3_nms,qs0,qs1,qs2,qs3,bore_x,bore_y,bore_z")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 31);
    // tip-off 1.78 deg/s and unit quaternions
    let w0 = Vector3::new(rows[0][11], rows[0][12], rows[0][13])
        .norm()
        .to_degrees();
    assert!((w0 - 1.78).abs() < 1e-12, "{w0}");
    for r in &rows {
        let qn = (r[7] * r[7] + r[8] * r[8] + r[9] * r[9] + r[10] * r[10]).sqrt();
        assert!((qn - 1.0).abs() < 1e-12);
    }
}

/// `run --can`: the CAN link is served (in the VM: tests-vcan/tests/daemon_can.rs); here, with
/// no SocketCAN in the kernel, opening it fails with the interface named, before the ready line,
/// and a bad `--can` argument is refused.
#[test]
fn run_can_opens_the_interface_or_says_why_not() {
    let out = tmp("run-can");
    let o = run(&[
        "run",
        PICSAT,
        "--clock",
        "lockstep",
        "--unit-udp",
        "127.0.0.1:0",
        "--control-udp",
        "127.0.0.1:0",
        "--out",
        out.join("run").to_str().unwrap(),
        "--can",
        "nosuchcan0@500000,fd",
    ]);
    assert!(!o.status.success());
    assert!(
        !String::from_utf8_lossy(&o.stdout).contains("ready"),
        "ready without a CAN link"
    );
    let e = stderr(&o);
    assert!(e.contains("CAN link nosuchcan0"), "{e}");
    assert!(!e.contains("not available"), "{e}");
    bad(
        &["run", PICSAT, "--clock", "lockstep", "--can", "vcan0@fast"],
        "is not a bit rate",
    );
}

/// The subcommands `adcs-hil --help` lists.
fn subcommands() -> Vec<String> {
    let o = run(&["--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let list = text
        .split("Commands:")
        .nth(1)
        .expect("a Commands: section")
        .split("\n\n")
        .next()
        .unwrap()
        .to_string();
    list.lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_string))
        .filter(|c| c != "help")
        .collect()
}

#[test]
fn every_subcommand_has_help_with_an_example_and_its_examples_name_real_subcommands() {
    let subs = subcommands();
    assert!(subs.len() >= 7, "{subs:?}");
    for sub in &subs {
        let o = run(&[sub, "--help"]);
        assert!(o.status.success(), "{sub} --help: {}", stderr(&o));
        let help = String::from_utf8_lossy(&o.stdout).to_string();
        assert!(
            help.contains("Example"),
            "`adcs-hil {sub} --help` has no example:\n{help}"
        );
        // Every example line starts with the binary and names this subcommand.
        let examples: Vec<&str> = help
            .lines()
            .map(str::trim)
            .filter(|l| l.starts_with("adcs-hil "))
            .collect();
        assert!(
            examples
                .iter()
                .any(|e| e.split_whitespace().nth(1) == Some(sub.as_str())),
            "{sub}: no `adcs-hil {sub} …` example line"
        );
        for e in examples {
            let named = e.split_whitespace().nth(1).unwrap_or("");
            assert!(
                subs.iter().any(|s| s == named),
                "{sub}: example `{e}` names no subcommand"
            );
        }
    }
}

#[test]
fn the_help_examples_of_check_config_and_simulate_run() {
    // The examples that need no daemon and take a second: each must exit 0.
    let dir = tmp("examples");
    let o = run(&["check-config", "builtin:oils-udp"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "simulate",
        "builtin:picsat",
        "--controller",
        "bdot",
        "--duration",
        "5",
        "--out",
        dir.join("detumble").to_str().unwrap(),
        "--force",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&["simulate", PICSAT, "--torque-budget", "--duration", "20"]);
    assert!(o.status.success(), "{}", stderr(&o));
}
