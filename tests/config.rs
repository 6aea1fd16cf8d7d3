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

/// `[payload]`: the boresight must be a finite, non-zero unit vector (to 1e-3, then normalised)
/// and the target a place on the sky, each error at its file, line and key.
#[test]
fn payload_boresight_and_target_are_located() {
    for (line, says) in [
        ("boresight_s = [0.0, 0.0, 2.0]", "norm is 2"),
        ("boresight_s = [0.0, 0.0, 0.0]", "non-zero"),
        ("boresight_s = [0.0, nan, 1.0]", "finite"),
        ("boresight_s = [0.0, 0.0, 0.99]", "unit vector"),
    ] {
        let text = edit("boresight_s", line);
        let e = reject(&text);
        let issue = &e.issues()[0];
        assert_eq!(issue.key, "payload.boresight_s", "{e}");
        assert_eq!(issue.line, line_of(&text, line), "{e}");
        assert!(issue.message.contains(says), "{line}: {e}");
        assert!(e.to_string().starts_with("picsat-edit.toml:"), "{e}");
    }
    for (prefix, line) in [
        ("target_dec_deg", "target_dec_deg = -91.0"),
        ("target_ra_deg", "target_ra_deg = 360.0"),
        ("target_pm_dec_masyr", "target_pm_dec_masyr = inf"),
    ] {
        let text = edit(prefix, line);
        let e = reject(&text);
        assert_eq!(e.issues()[0].key, format!("payload.{prefix}"), "{e}");
        assert_eq!(e.issues()[0].line, line_of(&text, line), "{e}");
    }
    // four decimals are a unit vector, normalised on use
    let text = edit("boresight_s", "boresight_s = [0.7071, 0.0, 0.7071]");
    let c = config::from_str(&text, "picsat-edit.toml").unwrap();
    let b = c.payload.boresight_s();
    assert!(
        (b.norm() - 1.0).abs() < 1e-15 && (b.x - b.z).abs() < 1e-15,
        "{b}"
    );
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

// ---------------------------------------------------------------------------------------------
// `base = "FILE"`: a file over another one (config/include.rs).

fn tmp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-config-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    if let Some(parent) = p.parent() {
        std::fs::create_dir_all(parent).unwrap();
    }
    std::fs::write(&p, text).unwrap();
    p
}

fn load_err(p: &Path) -> ConfigError {
    let e = config::load(p).unwrap_err();
    println!("{e}");
    e
}

#[test]
fn a_daughter_overrides_one_key_and_keeps_the_rest() {
    let d = tmp_dir("merge");
    write(
        &d,
        "base.toml",
        "[integration]\norbit_step_s = 5.0\nattitude_step_s = 0.1\n\
         [output]\ntruth_step_s = 2.0\n[attitude]\nq_a_i = [0.0, 1.0, 0.0, 0.0]\n",
    );
    let p = write(
        &d,
        "daughter.toml",
        "base = \"base.toml\"\n[integration]\nattitude_step_s = 0.05\n\
         [attitude]\nq_a_i = [0.0, 0.0, 1.0]\n",
    );
    // arrays replace (a 3-element quaternion is a type error, in the daughter)
    let e = load_err(&p);
    assert!(e.issues()[0].file.ends_with("daughter.toml"), "{e}");
    assert_eq!(e.issues()[0].line, 5, "{e}");
    let p = write(
        &d,
        "daughter.toml",
        "base = \"base.toml\"\n[integration]\nattitude_step_s = 0.05\n\
         [attitude]\nq_a_i = [0.0, 0.0, 1.0, 0.0]\n",
    );
    let l = config::load(&p).unwrap();
    let c = &l.config;
    assert_eq!(c.integration.attitude_step_s, 0.05);
    assert_eq!(c.integration.orbit_step_s, 5.0); // the base's, not the default 10 s
    assert_eq!(c.output.truth_step_s, 2.0);
    assert_eq!(c.attitude.q_a_i, [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(c.attitude.tipoff_rate_degps, 1.78); // written by neither: the default
    assert_eq!(l.bases(), [d.join("base.toml").display().to_string()]);
    assert_eq!(l.file, p.display().to_string());
    // a section the base writes is not "left to the defaults"
    let note = l.defaults_note().unwrap();
    assert!(
        note.contains("scenario") && !note.contains("integration"),
        "{note}"
    );
    assert!(
        !note.contains("output") && !note.contains("links"),
        "{note}"
    );
}

#[test]
fn an_unknown_key_in_the_base_is_reported_at_the_base_line() {
    let d = tmp_dir("unknown");
    let base = edit("tipoff_rate_degps", "tipof_rate_degps = 1.78");
    write(&d, "base.toml", &base);
    let p = write(
        &d,
        "daughter.toml",
        "# a daughter\nbase = \"base.toml\"\n\n[attitude]\ntipoff_axis_a = [1.0, 0.0, 0.0]\n",
    );
    let e = load_err(&p);
    let i = &e.issues()[0];
    assert_eq!(i.file, d.join("base.toml").display().to_string(), "{e}");
    assert_eq!(i.line, line_of(&base, "tipof_rate_degps"), "{e}");
    assert_eq!(i.column, 1, "{e}");
    assert_eq!(i.key, "attitude.tipof_rate_degps", "{e}");
    assert!(
        i.message.contains("did you mean `tipoff_rate_degps`"),
        "{e}"
    );
    // a bad value in the base (a validation issue) likewise
    write(&d, "base.toml", &edit("mass_kg", "mass_kg = -3.5"));
    let e = load_err(&p);
    assert!(e.issues()[0].file.ends_with("base.toml"), "{e}");
    assert_eq!(
        e.issues()[0].line,
        line_of(&picsat_text(), "mass_kg"),
        "{e}"
    );
}

#[test]
fn a_bad_value_in_the_daughter_is_reported_at_the_daughter_line() {
    let d = tmp_dir("daughter");
    let text = format!("base = {PICSAT:?}\n\n[spacecraft]\nmass_kg = -1.0\n");
    let p = write(&d, "daughter.toml", &text);
    let e = load_err(&p);
    let i = &e.issues()[0];
    assert_eq!(
        (i.file.as_str(), i.line, i.key.as_str()),
        (p.to_str().unwrap(), 4, "spacecraft.mass_kg"),
        "{e}"
    );
    // a wrong type and an unknown key, in a table the base writes too
    let p = write(
        &d,
        "daughter.toml",
        &format!("base = {PICSAT:?}\n[integration]\n\norbit_step_s = \"ten\"\n"),
    );
    let e = load_err(&p);
    assert_eq!(
        (e.issues()[0].file.as_str(), e.issues()[0].line),
        (p.to_str().unwrap(), 4)
    );
    let p = write(
        &d,
        "daughter.toml",
        &format!("base = {PICSAT:?}\n[links.udp]\nunit = \"127.0.0.1:1\"\nport = 3\n"),
    );
    let e = load_err(&p);
    let i = &e.issues()[0];
    assert_eq!((i.line, i.key.as_str()), (4, "links.udp.port"), "{e}");
    // a base that is not a string
    let p = write(&d, "daughter.toml", "\nbase = 3\n");
    let e = load_err(&p);
    assert_eq!(
        (e.issues()[0].line, e.issues()[0].key.as_str()),
        (2, "base")
    );
    // `base` only at the top
    let p = write(&d, "daughter.toml", "[scenario]\nbase = \"x.toml\"\n");
    assert!(load_err(&p).to_string().contains("scenario.base"));
}

#[test]
fn a_missing_base_names_the_base_key() {
    let d = tmp_dir("missing");
    let p = write(&d, "oils.toml", "base = \"nope.toml\"\n");
    let e = load_err(&p);
    let msg = e.to_string();
    let want = format!(
        "{}:1:1: key `base`: cannot read {}: ",
        p.display(),
        d.join("nope.toml").display()
    );
    assert!(msg.starts_with(&want), "{msg}");
    assert!(msg.contains("No such file"), "{msg}");
}

#[test]
fn a_cycle_of_bases_is_an_error_naming_the_files() {
    let d = tmp_dir("cycle");
    let a = write(&d, "a.toml", "base = \"b.toml\"\n");
    write(
        &d,
        "b.toml",
        "[scenario]\nname = \"b\"\nbase = \"a.toml\"\n",
    );
    // (`base` inside [scenario] is not a base: an unknown key)
    assert!(load_err(&a).to_string().contains("scenario.base"));
    write(
        &d,
        "b.toml",
        "base = \"a.toml\"\n[scenario]\nname = \"b\"\n",
    );
    let e = load_err(&a);
    let i = &e.issues()[0];
    assert!(i.file.ends_with("b.toml") && i.key == "base", "{e}");
    assert!(
        i.message.contains("cycle")
            && i.message.contains("a.toml → ")
            && i.message.contains("b.toml → "),
        "{e}"
    );
    // a file that is its own base
    let s = write(&d, "self.toml", "base = \"./self.toml\"\n");
    assert!(load_err(&s).to_string().contains("cycle"));
    // too deep: f0 → f1 → … → f9
    for k in 0..10 {
        write(
            &d,
            &format!("f{k}.toml"),
            &format!("base = \"f{}.toml\"\n", k + 1),
        );
    }
    write(&d, "f10.toml", "");
    let e = load_err(&d.join("f0.toml"));
    assert!(e.to_string().contains("deeper than 8"), "{e}");
    // 8 deep is fine
    let l = config::load(&d.join("f2.toml")).unwrap();
    assert_eq!(l.bases().len(), 8);
}

/// A file named inside a base stays relative to the base's directory.
#[test]
fn a_base_in_another_directory_keeps_its_file_paths() {
    let d = tmp_dir("subdir");
    write(&d, "common/m.shc", "# not read here\n");
    write(
        &d,
        "common/base.toml",
        "[environment.magnetic]\ndegree = 13\ncoefficients_file = \"m.shc\"\n",
    );
    let p = write(
        &d,
        "bench/daughter.toml",
        "base = \"../common/base.toml\"\n",
    );
    let l = config::load(&p).unwrap();
    let f = l
        .config
        .environment
        .magnetic
        .coefficients_file
        .clone()
        .unwrap();
    assert!(
        l.base_dir.join(&f).is_file(),
        "{f} from {}",
        l.base_dir.display()
    );
    // a file the daughter itself names is relative to the daughter
    let p = write(
        &d,
        "bench/daughter.toml",
        "base = \"../common/base.toml\"\n[environment.magnetic]\ncoefficients_file = \"mine.shc\"\n",
    );
    let l = config::load(&p).unwrap();
    assert_eq!(
        l.config.environment.magnetic.coefficients_file.as_deref(),
        Some("mine.shc")
    );
    // an error about the base's file (found while building: it is no SHC file) is located at
    // the base's line
    let p = write(
        &d,
        "bench/daughter.toml",
        "base = \"../common/base.toml\"\n",
    );
    let l = config::load(&p).unwrap();
    match adcs_hil::scenario::build_for_run(&l, 10.0) {
        Err(adcs_hil::scenario::ScenarioError::Located(i)) => {
            assert!(i.file.ends_with("base.toml"), "{i}");
            assert_eq!(
                (i.line, i.key.as_str()),
                (3, "environment.magnetic.coefficients_file")
            );
        }
        Err(e) => panic!("not located: {e}"),
        Ok(_) => panic!("built with a bad coefficient file"),
    }
}

#[test]
fn a_builtin_config_is_the_file_of_hil_config_with_its_bases_wherever_the_binary_runs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("hil-config");
    for name in ["picsat", "oils-udp"] {
        let from_file = config::load(&dir.join(format!("{name}.toml"))).unwrap();
        let builtin = config::load(Path::new(&format!("builtin:{name}"))).unwrap();
        assert_eq!(builtin.config, from_file.config, "{name}");
    }
    // oils-udp stands on picsat: the builtin chain names both.
    let b = config::load(Path::new("builtin:oils-udp.toml")).unwrap();
    assert_eq!(b.bases(), ["builtin:picsat.toml"]);
    let e = config::load(Path::new("builtin:nope"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("builtin:nope") && e.contains("there are builtin:picsat"),
        "{e}"
    );
}
