//! Config loading: the shipped PicSat file equals the built-in defaults, and bad input (unknown
//! key, missing unit, negative mass, non-positive-definite inertia …) is rejected with the file,
//! line and key named.

use adcs_hil::config::{self, Config, ConfigError};
use std::path::Path;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

fn picsat_text() -> String {
    std::fs::read_to_string(PICSAT).unwrap()
}

/// Replaces the first line that starts with `prefix` (after trimming) by `with`.
fn edit(prefix: &str, with: &str) -> String {
    let mut done = false;
    picsat_text()
        .lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(prefix) {
                done = true;
                with.to_string()
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn line_of(text: &str, prefix: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(prefix))
        .unwrap()
        + 1
}

fn reject(text: &str) -> ConfigError {
    let e = config::from_str(text, "picsat-edit.toml").unwrap_err();
    println!("{e}");
    e
}

#[test]
fn shipped_picsat_file_equals_defaults() {
    let loaded = config::load(Path::new(PICSAT)).unwrap();
    assert_eq!(loaded.config, Config::default());
    // an empty file is the PicSat scenario too
    assert_eq!(
        config::from_str("", "empty.toml").unwrap(),
        Config::default()
    );
}

#[test]
fn unknown_key_names_file_line_and_key() {
    let text = edit("tipoff_rate_degps", "tipof_rate_degps = 1.78");
    let e = reject(&text);
    let msg = e.to_string();
    let line = line_of(&text, "tipof_rate_degps");
    assert!(msg.contains("picsat-edit.toml"), "{msg}");
    assert!(msg.contains(&format!(":{line}:")), "{msg}");
    assert!(msg.contains("attitude.tipof_rate_degps"), "{msg}");
    assert!(msg.contains("did you mean `tipoff_rate_degps`"), "{msg}");
    assert_eq!(e.issues()[0].line, line);

    // unknown section
    let text = format!("{}\n[sensors]\ngyro = 1\n", picsat_text());
    let e = reject(&text);
    assert_eq!(e.issues()[0].line, line_of(&text, "[sensors]"));
    assert!(e.to_string().contains("sensors"), "{e}");
}

#[test]
fn missing_unit_names_the_unit_suffixed_key() {
    let text = edit("mass_kg", "mass = 3.5");
    let e = reject(&text);
    let issue = &e.issues()[0];
    assert_eq!(issue.line, line_of(&text, "mass = 3.5"));
    assert_eq!(issue.key, "spacecraft.mass");
    assert!(
        issue.message.contains("unit") && issue.message.contains("`mass_kg`"),
        "{e}"
    );
    assert!(e.to_string().starts_with("picsat-edit.toml:"), "{e}");

    // in a device section (read as a patch over that device's defaults)
    let text = edit("max_torque_nm", "max_torque = 1.0e-4");
    let e = reject(&text);
    assert_eq!(e.issues()[0].line, line_of(&text, "max_torque = "));
    assert_eq!(e.issues()[0].key, "devices.rw_x.max_torque", "{e}");
    assert!(e.to_string().contains("`max_torque_nm`"), "{e}");

    let text = edit("altitude_m", "altitude = 505000.0");
    let e = reject(&text);
    assert!(
        e.to_string().contains("orbit.keplerian.altitude")
            && e.to_string().contains("`altitude_m`"),
        "{e}"
    );
}

#[test]
fn negative_mass_names_file_line_and_key() {
    let text = edit("mass_kg", "mass_kg = -3.5");
    let e = reject(&text);
    let issue = &e.issues()[0];
    assert_eq!(issue.file, "picsat-edit.toml");
    assert_eq!(issue.line, line_of(&text, "mass_kg = -3.5"));
    assert_eq!(issue.key, "spacecraft.mass_kg");
    assert!(issue.message.contains("positive"), "{e}");
}

#[test]
fn non_positive_definite_inertia_names_file_line_and_key() {
    // symmetric but with a negative principal moment
    let text = edit(
        "[ 0.00004, -0.00008,  0.00610]",
        "  [ 0.00004, -0.00008, -0.00610],",
    );
    let e = reject(&text);
    let issue = &e.issues()[0];
    assert_eq!(issue.key, "spacecraft.inertia_s_kgm2");
    assert_eq!(issue.line, line_of(&text, "inertia_s_kgm2"));
    assert!(issue.message.contains("positive definite"), "{e}");
    // not symmetric
    let text = edit(
        "[-0.00002,  0.03715, -0.00008]",
        "  [-0.00009,  0.03715, -0.00008],",
    );
    assert!(reject(&text).to_string().contains("symmetric"));
    // positive definite but not a rigid body (triangle inequality)
    let text = edit(
        "[ 0.00004, -0.00008,  0.00610]",
        "  [ 0.00004, -0.00008,  0.09000],",
    );
    assert!(reject(&text).to_string().contains("triangle"));
}

#[test]
fn other_bad_values_are_located() {
    // a bad value in a device section: the Y wheel's spin axis (the plant's wheel axis)
    let i = picsat_text().find("[devices.rw_y]").unwrap();
    let mut text = picsat_text();
    text.replace_range(
        i..,
        &text[i..].replacen("axis_s = [0.0, 1.0, 0.0]", "axis_s = [0.0, 0.0, 0.0]", 1),
    );
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "devices.rw_y.axis_s");
    assert_eq!(
        e.issues()[0].line,
        line_of(&text, "axis_s = [0.0, 0.0, 0.0]")
    );
    // a bad value inside an array of tables: a scheduled fault
    let text = picsat_text().replacen(
        "faults = []",
        "faults = [{ device = \"gyro1\", at_s = -1.0, fault = { kind = \"stuck\" } }]",
        1,
    );
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "devices.faults[0].at_s");
    assert_eq!(e.issues()[0].line, line_of(&text, "faults = [{"));
    // a wheel momentum above the wheel's limit (a cross-section check)
    let text = edit(
        "wheel_momentum_nms",
        "wheel_momentum_nms = [0.0, 7e-3, 0.0]",
    );
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "attitude.wheel_momentum_nms[1]");
    assert!(
        e.to_string().contains("devices.rw_y.max_momentum_nms"),
        "{e}"
    );
    // a wrong type
    let text = edit("orbit_step_s", "orbit_step_s = \"ten\"");
    let e = reject(&text);
    assert_eq!(e.issues()[0].line, line_of(&text, "orbit_step_s"));
    assert!(e.issues()[0].key.contains("orbit_step_s"), "{e}");
    // steps that do not nest
    let text = edit("attitude_step_s", "attitude_step_s = 0.3");
    assert!(reject(&text)
        .to_string()
        .contains("integration.orbit_step_s"));
    // cannonball drag with no area
    let text = edit("geometry = \"panels\"", "geometry = \"cannonball\"").replacen(
        "cannonball_drag_area_m2 = 0.03",
        "cannonball_drag_area_m2 = 0.0",
        1,
    );
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "surface_forces.cannonball_drag_area_m2");
    assert_eq!(
        e.issues()[0].line,
        line_of(&text, "cannonball_drag_area_m2 = 0.0")
    );
    // two orbit definitions
    let text = format!(
        "{}\n[orbit.state]\nr_gcrf_m = [7e6, 0, 0]\nv_gcrf_mps = [0, 7.5e3, 0]\n",
        picsat_text()
    );
    assert!(reject(&text).to_string().contains("exactly one"));
    // a bad epoch
    let text = edit("epoch_utc", "epoch_utc = \"2018-13-22T00:00:00Z\"");
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "scenario.epoch_utc");
    assert_eq!(e.issues()[0].line, line_of(&text, "epoch_utc"));
    // TOML syntax error
    let e = reject("[spacecraft\nmass_kg = 1\n");
    assert_eq!(e.issues()[0].line, 1);
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = config::load(Path::new("/nonexistent/x.toml")).unwrap_err();
    assert!(matches!(e, ConfigError::Io { .. }) && e.to_string().contains("/nonexistent/x.toml"));
}

/// The environment and disturbance sections get file/line/key errors from the same mechanism.
#[test]
fn environment_sections_are_located() {
    // a negative gain
    let text = edit("k_dst", "k_dst = [1.08, -0.95, 1.06]");
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "disturbances.k_dst[1]");
    assert_eq!(e.issues()[0].line, line_of(&text, "k_dst = [1.08, -0.95"));
    // space weather out of range, in a nested table
    let text = edit("ap_daily", "ap_daily = 900.0");
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "atmosphere.space_weather.ap_daily");
    assert_eq!(e.issues()[0].line, line_of(&text, "ap_daily = 900.0"));
    // IGRF degree above 13
    let text = edit("degree = 13", "degree = 14");
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "environment.magnetic.degree");
    assert_eq!(e.issues()[0].line, line_of(&text, "degree = 14"));
    // a panel coefficient, in an array of tables
    let text = picsat_text().replacen("c_specular = 0.10", "c_specular = 1.10", 1);
    let e = reject(&text);
    assert_eq!(e.issues()[0].key, "surfaces.panels[4].c_specular");
    assert_eq!(e.issues()[0].line, line_of(&text, "c_specular = 1.10"));
    // an unknown key in a new section, with a suggestion
    let text = edit("earth_shape", "earth_shap = \"sphere\"");
    let e = reject(&text);
    assert_eq!(e.issues()[0].line, line_of(&text, "earth_shap ="));
    assert!(
        e.to_string().contains("environment.eclipse.earth_shap"),
        "{e}"
    );
    assert!(e.to_string().contains("`earth_shape`"), "{e}");
    // a bad enum value
    let text = edit("local_solar_time", "local_solar_time = \"sidereal\"");
    let e = reject(&text);
    assert_eq!(e.issues()[0].line, line_of(&text, "local_solar_time"));
}

/// A run length beyond ten years (or a typo like 1e10 s, which would overflow the nanosecond
/// step count) is refused naming the key; `simulate --duration` refuses it likewise.
#[test]
fn an_absurd_duration_is_refused() {
    let text = edit("duration_s", "duration_s = 1e10");
    let e = reject(&text);
    let issue = &e.issues()[0];
    assert_eq!(issue.key, "scenario.duration_s");
    assert_eq!(issue.line, line_of(&text, "duration_s = 1e10"));
    assert!(issue.message.contains("must be in"), "{e}");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_adcs-hil"))
        .args([
            "simulate",
            PICSAT,
            "--out",
            "/nonexistent",
            "--duration",
            "1e10",
        ])
        .output()
        .expect("run adcs-hil");
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--duration must be in"), "{err}");
}
