//! Hostile physics and validation (issue 11, items 1, 2, 3, 7, 8, 9): every reproducer of the
//! issue, run through the binary as a user would, asserting the exit code and the kind of error
//! (a message substring); plus the library's run-ending conditions (runaway, non-finite
//! readings) on configs that bypass validation.
//!
//! `S` is `hil-config/picsat.toml` with its `[orbit.keplerian]` replaced by an `[orbit.state]`.

mod common;

use adcs_hil::config::{self, Config};
use adcs_hil::simulation::{Simulation, SimulationError};
use common::exe::{run, stderr, stdout};
use std::path::{Path, PathBuf};
use std::process::Output;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

/// Runs and expects exit code 1 with `expect` in stderr; returns stderr.
fn fails(args: &[&str], expect: &str) -> String {
    let o = run(args);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: expected exit 1:\n{e}");
    assert!(e.contains(expect), "{args:?}: expected `{expect}` in:\n{e}");
    e
}

/// Runs and expects success; returns stdout.
fn succeeds(args: &[&str]) -> String {
    let o = run(args);
    assert!(o.status.success(), "{args:?}:\n{}", stderr(&o));
    stdout(&o)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-hostile-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn picsat_text() -> String {
    std::fs::read_to_string(PICSAT).unwrap()
}

/// picsat.toml with `[orbit.keplerian]` (up to the next blank line) replaced by `replacement`.
fn with_orbit(replacement: &str) -> String {
    let t = picsat_text();
    let start = t.find("[orbit.keplerian]").unwrap();
    let end = start + t[start..].find("\n\n").unwrap();
    format!("{}{}{}", &t[..start], replacement, &t[end..])
}

/// S with the given state.
fn s_state(r: &str, v: &str) -> String {
    with_orbit(&format!(
        "[orbit.state]\nr_gcrf_m = {r}\nv_gcrf_mps = {v}\n"
    ))
}

/// picsat.toml with `key = …` (the first line starting with it) replaced by `line`.
fn edit(text: &str, key: &str, line: &str) -> String {
    let mut done = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(&format!("{key} ")) {
                done = true;
                line.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(done, "no `{key}` in the text");
    out.join("\n") + "\n"
}

/// picsat.toml with its (multi-line) inertia matrix replaced by diag(d, d, d).
fn with_inertia(d: &str) -> String {
    let t = picsat_text();
    let start = t.find("inertia_s_kgm2 = [").unwrap();
    let end = start + t[start..].find("\n]\n").unwrap() + 3;
    format!(
        "{}inertia_s_kgm2 = [[{d}, 0.0, 0.0], [0.0, {d}, 0.0], [0.0, 0.0, {d}]]\n{}",
        &t[..start],
        &t[end..]
    )
}

/// Writes a config into its own directory (relative files resolve there) and returns its path.
fn write(name: &str, text: &str) -> String {
    let p = tmp(name).join("s.toml");
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

fn simulate(file: &str, extra: &[&str]) -> Output {
    let out = Path::new(file).parent().unwrap().join("out");
    let mut args = vec!["simulate", file, "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    run(&args)
}

/// A valid TLE checksum for the 68 first characters.
fn with_checksum(l: &str) -> String {
    let body = &l[..68];
    let sum: u32 = body
        .chars()
        .map(|c| match c {
            '0'..='9' => c.to_digit(10).unwrap(),
            '-' => 1,
            _ => 0,
        })
        .sum();
    format!("{body}{}", sum % 10)
}

const TLE1: &str = "1 43132U 18004X   18084.90518637  .00001736  00000-0  78164-4 0  9993";
const TLE2: &str = "2 43132 097.5436 147.3314 0010912 038.1742 322.0265 15.22402283011045";

const SV: [&str; 2] = ["--epoch", "2018-01-22T00:00:00Z"];
const R0: &str = "-1195244.1966818217,6778566.6826451905,0.0";
const V0: &str = "971.7092081185328,171.3385507941543,7545.603390701487";

fn propagate(extra: &[&str]) -> Vec<String> {
    let mut v: Vec<String> = vec!["propagate".into(), SV[0].into(), SV[1].into()];
    v.extend(extra.iter().map(|s| s.to_string()));
    v
}

fn refs(v: &[String]) -> Vec<&str> {
    v.iter().map(String::as_str).collect()
}

// ---------------------------------------------------------------------------------------------
// Item 1: impossible physics is an error; a run that went wrong exits non-zero.

#[test]
fn propagate_refuses_a_start_underground_with_or_without_drag() {
    for forces in ["grav:70x70,drag", "grav:70x70"] {
        let a = propagate(&[
            "--r-gcrf",
            "6000000,0,0",
            "--v-gcrf",
            "0,7000,0",
            "--forces",
            forces,
            "--duration",
            "60",
        ]);
        let e = fails(&refs(&a), "inside the Earth");
        assert!(e.contains("--r-gcrf"), "{e}");
    }
}

#[test]
fn a_plunging_state_is_refused_by_simulate_and_propagate() {
    let f = write(
        "plunge",
        &s_state("[6400000.0, 0.0, 0.0]", "[-8000.0, 0.0, 0.0]"),
    );
    fails(&["check-config", f.as_str()], "sub-orbital");
    let o = simulate(&f, &["--duration", "20"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("sub-orbital"), "{}", stderr(&o));
    let a = propagate(&[
        "--r-gcrf",
        "6400000,0,0",
        "--v-gcrf",
        "-8000,0,0",
        "--duration",
        "60",
    ]);
    let e = fails(&refs(&a), "sub-orbital");
    assert!(e.contains("perigee"), "{e}");
    // asked for, it runs (and then stops as a re-entry, exit 1, the rows so far written)
    let mut a = a.clone();
    a.push("--allow-reentry-or-escape".into());
    let o = run(&refs(&a));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("re-entered") || stderr(&o).contains("non-finite"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).starts_with("t_s,x_m"), "{}", stdout(&o));
    // an escaping state is refused too
    let a = propagate(&[
        "--r-gcrf",
        "7000000,0,0",
        "--v-gcrf",
        "0,12000,0",
        "--duration",
        "60",
    ]);
    fails(&refs(&a), "not a bound orbit");
}

#[test]
fn a_tle_that_starts_underground_is_refused() {
    // mean motion 19.9 rev/day, valid checksum: SGP4 puts it ~600 km below the ground
    let l2 = with_checksum(&TLE2.replace("15.22402283", "19.90000000"));
    let text = with_orbit(&format!(
        "[orbit.tle]\nline1 = \"{TLE1}\"\nline2 = \"{l2}\"\n"
    ));
    let text = edit(&text, "epoch_utc", "epoch_utc = \"2018-03-26T00:00:00Z\"");
    let f = write("tle199", &text);
    let e = fails(&["check-config", &f], "inside the Earth");
    assert!(e.contains("orbit.tle.line2"), "{e}");
    let o = simulate(&f, &["--duration", "10"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("inside the Earth"), "{}", stderr(&o));
}

#[test]
fn absurd_magnitudes_are_refused_with_their_range() {
    let t = picsat_text();
    for (name, text, expect) in [
        (
            "i1e-20",
            with_inertia("1e-20"),
            "below the plausible 1e-5 kg·m²",
        ),
        (
            "i1e200",
            with_inertia("1e200"),
            "plausible range |I_ij| ≤ 10000 kg·m²",
        ),
        (
            "noise",
            edit(
                &t,
                "angle_white_noise_rad",
                "angle_white_noise_rad = [1e308, 0.0, 0.0]",
            ),
            "devices.gyro1.angle_white_noise_rad[0]",
        ),
        (
            "mass",
            edit(&t, "mass_kg", "mass_kg = 1e-300"),
            "plausible range 0.05 … 1000 kg",
        ),
        (
            "p_ref",
            edit(&t, "p_ref_npm2", "p_ref_npm2 = 1e308"),
            "environment.solar_pressure.p_ref_npm2",
        ),
    ] {
        let f = write(&format!("absurd-{name}"), &text);
        let e = fails(&["check-config", &f], expect);
        assert!(e.contains("plausible"), "{e}");
        assert!(!e.contains("NaN"), "{e}");
        let o = simulate(&f, &["--duration", "10"]);
        assert_eq!(o.status.code(), Some(1), "{name}");
    }
}

/// A config that skipped validation: the library's run-ending conditions still hold.
fn sim_unvalidated(c: &Config) -> Simulation {
    Simulation::new(c, Path::new("."), 60.0, None).expect("builds")
}

#[test]
fn a_runaway_of_rejected_steps_ends_the_run() {
    let mut c = Config::default();
    c.spacecraft.inertia_s_kgm2 = [[1e200, 0.0, 0.0], [0.0, 1e200, 0.0], [0.0, 0.0, 1e200]];
    let mut sim = sim_unvalidated(&c);
    let mut err = None;
    for _ in 0..200 {
        if let Err(e) = sim.step() {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("the run must end");
    assert!(matches!(e, SimulationError::Runaway { .. }), "{e}");
    assert!(
        e.to_string()
            .contains("consecutive attitude steps rejected"),
        "{e}"
    );
    assert!(sim.steps() <= adcs_hil::simulation::MAX_CONSECUTIVE_REJECTED_STEPS);
}

#[test]
fn a_non_finite_reading_is_never_valid() {
    let mut c = Config::default();
    c.devices.gyro1.angle_white_noise_rad = [1e308, 0.0, 0.0];
    let mut sim = sim_unvalidated(&c);
    let mut seen_fresh = 0;
    for _ in 0..20 {
        let s = *sim.step().expect("steps");
        let g = s.gyro1;
        assert!(g.value.omega_g_radps.iter().all(|x| x.is_finite()), "{g:?}");
        if g.fresh {
            seen_fresh += 1;
        }
        assert!(!g.valid || g.value.omega_g_radps.iter().all(|x| x.is_finite()));
    }
    assert!(seen_fresh > 0);
    assert!(
        sim.non_finite_readings() > 0,
        "the non-finite readings are counted"
    );
}

// ---------------------------------------------------------------------------------------------
// Item 2: model domains.

fn env_igrf(name: &str, rows: &str) -> Output {
    let dir = tmp(name);
    let p = dir.join("in.csv");
    std::fs::write(&p, format!("utc,lat_deg,lon_deg,alt_km\n{rows}")).unwrap();
    run(&["env", "igrf", "--csv", p.to_str().unwrap()])
}

#[test]
fn igrf_outside_its_epochs_and_altitudes_is_refused_and_extrapolation_warns() {
    for (name, row, expect) in [
        (
            "1800",
            "1800-06-01T00:00:00Z,10,20,500",
            "outside the IGRF domain",
        ),
        (
            "1899",
            "1899-06-01T00:00:00Z,10,20,500",
            "outside the IGRF domain",
        ),
        (
            "9999",
            "9999-06-01T00:00:00Z,10,20,500",
            "outside the IGRF domain",
        ),
        (
            "2036",
            "2036-06-01T00:00:00Z,10,20,500",
            "outside the IGRF domain",
        ),
        (
            "alt",
            "2018-01-22T00:00:00Z,10,20,-5999",
            "km from the Earth's centre",
        ),
    ] {
        let o = env_igrf(name, &format!("{row}\n"));
        assert_eq!(o.status.code(), Some(1), "{row}: {}", stderr(&o));
        assert!(stderr(&o).contains(expect), "{row}: {}", stderr(&o));
    }
    let o = env_igrf(
        "2032",
        "2032-06-01T00:00:00Z,10,20,500\n2033-06-01T00:00:00Z,10,20,500\n",
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(e.contains("extrapolated"), "{e}");
    assert_eq!(e.matches("extrapolated").count(), 1, "warns once: {e}");
}

#[test]
fn simulate_refuses_epochs_outside_the_models_and_warns_on_extrapolation() {
    let t = picsat_text();
    let f = write(
        "y99999",
        &edit(&t, "epoch_utc", "epoch_utc = \"99999-01-01T00:00:00Z\""),
    );
    let o = simulate(&f, &["--duration", "10"]);
    assert_eq!(o.status.code(), Some(1));
    fails(&["check-config", &f], "scenario.epoch_utc");
    // IGRF past 2030 (extrapolated) and beyond the EOP table: runs, warns, records it
    let f = write(
        "y2031",
        &edit(&t, "epoch_utc", "epoch_utc = \"2031-06-01T00:00:00Z\""),
    );
    let out = succeeds(&["check-config", &f]);
    assert!(out.contains("warning") && out.contains("IGRF"), "{out}");
    let o = simulate(&f, &["--duration", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("warnings         2"), "{s}");
    assert!(s.contains("IGRF") && s.contains("EOP"), "{s}");
    // 2040: beyond IGRF's extrapolation allowance
    let f = write(
        "y2040",
        &edit(&t, "epoch_utc", "epoch_utc = \"2040-06-01T00:00:00Z\""),
    );
    fails(&["check-config", &f], "outside the IGRF domain");
    // 1850: before IGRF
    let f = write(
        "y1850",
        &edit(&t, "epoch_utc", "epoch_utc = \"1850-06-01T00:00:00Z\""),
    );
    fails(&["check-config", &f], "epoch_utc");
    // inside everything: no warning
    let out = succeeds(&["check-config", PICSAT]);
    assert!(!out.contains("warning"), "{out}");
}

#[test]
fn sgp4_far_from_its_tle_epoch_is_refused_or_warned() {
    let tle = with_orbit(&format!(
        "[orbit.tle]\nline1 = \"{TLE1}\"\nline2 = \"{TLE2}\"\n"
    ));
    // 7 years after the TLE epoch: refused
    let f = write(
        "sgp4far",
        &edit(&tle, "epoch_utc", "epoch_utc = \"2025-03-25T00:00:00Z\""),
    );
    let e = fails(&["check-config", &f], "SGP4");
    assert!(e.contains("orbit.tle.line1"), "{e}");
    // 62 days before it: warned
    let f = write("sgp4warn", &tle);
    let out = succeeds(&["check-config", &f]);
    assert!(out.contains("SGP4"), "{out}");
}

// ---------------------------------------------------------------------------------------------
// Item 3: check-config means simulate starts.

#[test]
fn check_config_builds_what_simulate_builds() {
    let t = picsat_text();
    let cases: Vec<(&str, String, &str)> = vec![
        (
            "alt1e308",
            edit(&t, "altitude_m", "altitude_m = 1e308"),
            "orbit.keplerian.altitude_m",
        ),
        (
            "inertia1e-300",
            with_inertia("1e-300"),
            "spacecraft.inertia_s_kgm2",
        ),
        (
            "tle-malformed",
            with_orbit("[orbit.tle]\nline1 = \"1 this is not a TLE\"\nline2 = \"2 nor is this\"\n"),
            "TLE line 1",
        ),
        (
            "gravity-file",
            edit(&t, "gravity_file", "gravity_file = \"missing.gfc\""),
            "forces.gravity_file",
        ),
        (
            "sw-file",
            edit(&t, "source", "source = \"celestrak_csv\"")
                .replace("# file = \"../data/SW-All.csv\"", "file = \"missing.csv\""),
            "atmosphere.space_weather.file",
        ),
        (
            "shc-file",
            t.replace(
                "# coefficients_file = \"my-model.shc\"",
                "coefficients_file = \"missing.shc\"",
            ),
            "environment.magnetic.coefficients_file",
        ),
        (
            "p_ref",
            edit(&t, "p_ref_npm2", "p_ref_npm2 = 1e308"),
            "p_ref_npm2",
        ),
    ];
    for (name, text, expect) in cases {
        let f = write(name, &text);
        let e = fails(&["check-config", &f], expect);
        assert!(e.contains("s.toml:"), "{name}: located in the file: {e}");
        let o = simulate(&f, &["--duration", "10"]);
        assert_eq!(o.status.code(), Some(1), "{name}");
    }
}

// ---------------------------------------------------------------------------------------------
// Item 7: propagate has simulate's bounds.

#[test]
fn propagate_bounds_duration_output_step_and_step() {
    for (extra, expect) in [
        (vec!["--duration", "1e308"], "--duration"),
        (vec!["--output-step", "1e-9"], "--output-step"),
        (vec!["--step", "1e-9"], "--step"),
        (vec!["--step", "1e9"], "--step"),
        (vec!["--duration", "3e8", "--output-step", "0.001"], "rows"),
    ] {
        let mut a = vec!["--r-gcrf", R0, "--v-gcrf", V0];
        a.extend(extra.iter());
        let e = fails(&refs(&propagate(&a)), expect);
        assert!(
            !e.contains("0000000000000000000000"),
            "compact numbers: {e}"
        );
    }
}

// ---------------------------------------------------------------------------------------------
// Item 8: messages that say what is wrong.

#[test]
fn messages_say_what_is_wrong() {
    let a = propagate(&["--r-gcrf", "0,0,0", "--v-gcrf", "0,7000,0"]);
    let e = fails(&refs(&a), "inside the Earth");
    assert!(!e.contains("not finite"), "{e}");
    let o = env_igrf("alt6000", "2018-01-22T00:00:00Z,10,20,-6000\n");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        e.contains("km from the Earth's centre") && !e.contains("at or below"),
        "{e}"
    );
    // inertia 1e308: the range, not NaN principal moments
    let f = write("inertia1e308", &with_inertia("1e308"));
    let e = fails(&["check-config", &f], "1e308");
    assert!(!e.contains("NaN"), "{e}");
    // --mass 1e-300: the mass, not a re-entry
    let a = propagate(&[
        "--r-gcrf",
        R0,
        "--v-gcrf",
        V0,
        "--forces",
        "grav:8x8,drag",
        "--mass",
        "1e-300",
    ]);
    let e = fails(&refs(&a), "--mass");
    assert!(e.contains("1e-300") && !e.contains("re-enter"), "{e}");
    // 1e308 echoed compactly
    let f = write(
        "dur1e308",
        &edit(&picsat_text(), "duration_s", "duration_s = 1e308"),
    );
    let e = fails(&["check-config", &f], "1e308");
    assert!(!e.contains("0000000000000000000000"), "{e}");
}

// ---------------------------------------------------------------------------------------------
// Item 9: validation.

#[test]
fn an_empty_file_says_the_defaults_are_used() {
    let f = write("empty", "");
    let out = succeeds(&["check-config", &f]);
    assert!(out.contains("sets nothing"), "{out}");
    let o = simulate(&f, &["--duration", "1"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("sets nothing"), "{}", stdout(&o));
    // a partial file names the defaulted sections
    let f = write("partial", "[scenario]\nname = \"x\"\n");
    let out = succeeds(&["check-config", &f]);
    assert!(
        out.contains("leaves these sections") && out.contains("orbit"),
        "{out}"
    );
    assert!(!out.contains(" scenario,"), "{out}");
    // a complete file: no note
    assert!(!succeeds(&["check-config", PICSAT]).contains("note"));
}

#[test]
fn durations_and_output_steps_are_whole_attitude_steps() {
    let e = fails(
        &[
            "simulate",
            PICSAT,
            "--duration",
            "0.05",
            "--out",
            tmp("d005").to_str().unwrap(),
        ],
        "whole number of attitude steps",
    );
    assert!(e.contains("0.1"), "{e}");
    let f = write(
        "truth015",
        &edit(&picsat_text(), "truth_step_s", "truth_step_s = 0.15"),
    );
    fails(&["check-config", &f], "output.truth_step_s");
    let f = write(
        "dur_steps",
        &edit(&picsat_text(), "duration_s", "duration_s = 10.05"),
    );
    fails(&["check-config", &f], "whole number of attitude steps");
}

#[test]
fn a_utc_key_refuses_other_time_scales() {
    for scale in ["TT", "TAI", "GPST"] {
        let f = write(
            &format!("scale{scale}"),
            &edit(
                &picsat_text(),
                "epoch_utc",
                &format!("epoch_utc = \"2018-01-22T00:00:00 {scale}\""),
            ),
        );
        fails(&["check-config", &f], "not UTC");
        let a = vec![
            "propagate".to_string(),
            "--epoch".into(),
            format!("2018-01-22T00:00:00 {scale}"),
            "--r-gcrf".into(),
            R0.into(),
            "--v-gcrf".into(),
            V0.into(),
        ];
        fails(&refs(&a), "not UTC");
    }
    // UTC spelled out is fine
    let f = write(
        "scaleUTC",
        &edit(
            &picsat_text(),
            "epoch_utc",
            "epoch_utc = \"2018-01-22T00:00:00 UTC\"",
        ),
    );
    succeeds(&["check-config", &f]);
}

#[test]
fn longitude_has_one_rule_for_igrf_and_msis() {
    for lon in ["720", "1e300", "-361"] {
        let o = env_igrf(
            &format!("lon{lon}"),
            &format!("2018-01-22T00:00:00Z,10,{lon},500\n"),
        );
        assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
        assert!(stderr(&o).contains("lon_deg") && stderr(&o).contains("-360…360"));
        let dir = tmp(&format!("msis{lon}"));
        let p = dir.join("in.csv");
        std::fs::write(
            &p,
            format!("utc,lat_deg,lon_deg,alt_km,f107,f107a,ap\n2018-01-22T00:00:00Z,10,{lon},400,70,70,4\n"),
        )
        .unwrap();
        let o = run(&["env", "msis", "--csv", p.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(1));
        assert!(stderr(&o).contains("lon_deg") && stderr(&o).contains("-360…360"));
    }
    // 359 is fine for both
    let o = env_igrf("lon359", "2018-01-22T00:00:00Z,10,359,500\n");
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_good_run_says_no_warning_and_exits_zero() {
    let o = simulate(&write("good", &picsat_text()), &["--duration", "5"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    assert!(s.contains("warnings         none"), "{s}");
    assert!(s.contains("non-finite       0"), "{s}");
    // the library view of the same file
    let l = config::load(Path::new(PICSAT)).unwrap();
    let b = adcs_hil::scenario::build_for_run(&l, 10.0).unwrap();
    assert!(b.warnings.is_empty());
}
