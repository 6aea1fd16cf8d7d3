//! Every scenario file shipped in `hil-config/` loads and builds what `simulate` and the daemon
//! build (a new file is covered by being there), and the daemon's configs take the PicSat
//! spacecraft from `picsat.toml` (`base`), so PicSat's values have one source. The campaign
//! dispersions files (`*-dispersions.toml`) check out against `picsat.toml` and draw runs
//! whose configs build.

use adcs_hil::config::{self, LoadedConfig};
use adcs_hil::rt::clock::ClockMode;
use std::path::{Path, PathBuf};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config");

fn is_dispersions(p: &Path) -> bool {
    p.to_string_lossy().ends_with("-dispersions.toml")
}

fn all_toml_files() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(DIR)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    v
}

/// The scenario files (not the campaigns' dispersions files).
fn toml_files() -> Vec<PathBuf> {
    all_toml_files()
        .into_iter()
        .filter(|p| !is_dispersions(p))
        .collect()
}

#[test]
fn every_dispersions_file_checks_out_and_draws_runs_that_build() {
    let picsat = load("picsat.toml");
    let files: Vec<PathBuf> = all_toml_files()
        .into_iter()
        .filter(|p| is_dispersions(p))
        .collect();
    assert!(!files.is_empty(), "no *-dispersions.toml in hil-config/");
    for f in &files {
        let d = adcs_hil::campaign::dispersions::Dispersions::load(f, &picsat)
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        for i in [0, 1] {
            let (draws, table) = d.draw(i).unwrap();
            assert!(!draws.values.is_empty(), "{}", f.display());
            let c = config::from_table(&table, "run").unwrap();
            adcs_hil::scenario::build_plant_for(&c, Path::new(DIR), 10.0)
                .unwrap_or_else(|e| panic!("{} run {i}: {e}", f.display()));
        }
    }
}

fn load(name: &str) -> LoadedConfig {
    let p = Path::new(DIR).join(name);
    config::load(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn every_file_in_hil_config_loads_and_builds() {
    let files = toml_files();
    assert!(
        files.len() >= 5,
        "hil-config/ holds {} files: {files:?}",
        files.len()
    );
    for f in &files {
        let l = config::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        l.config.rt.clock_mode().unwrap();
        adcs_hil::scenario::build_for_run(&l, 10.0)
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        // picsat.toml writes every simulation section, so a file on it leaves none to the
        // built-in defaults (and the daemon-only [links]/[rt] never earn a note)
        if l.file.ends_with("picsat.toml") || !l.bases().is_empty() {
            assert_eq!(l.defaults_note(), None, "{}", f.display());
        }
    }
}

#[test]
fn daemon_configs_take_picsat_from_picsat_toml() {
    let picsat = load("picsat.toml");
    let p = &picsat.config;
    let mut daughters = 0;
    for f in toml_files() {
        let l = config::load(&f).unwrap();
        if l.bases().is_empty() {
            continue;
        }
        daughters += 1;
        let name = f.display();
        assert_eq!(l.bases(), [format!("{DIR}/picsat.toml")], "{name}");
        let c = &l.config;
        assert_eq!(c.spacecraft, p.spacecraft, "{name}");
        assert_eq!(c.devices, p.devices, "{name}");
        assert_eq!(c.attitude, p.attitude, "{name}");
        assert_eq!(c.orbit, p.orbit, "{name}");
        assert_eq!(c.surfaces, p.surfaces, "{name}");
        assert_eq!(c.disturbances, p.disturbances, "{name}");
        assert_eq!(c.scenario, p.scenario, "{name}");
        assert_eq!(c.integration.orbit_step_s, p.integration.orbit_step_s);
    }
    assert!(daughters >= 4, "{daughters} files take picsat.toml as base");

    let oils = load("oils-udp.toml").config;
    assert_eq!(oils.integration.attitude_step_s, 0.01);
    assert_eq!(oils.rt.clock_mode().unwrap(), ClockMode::Realtime);
    assert!(oils.links.udp.enabled && oils.links.serial.is_none() && oils.links.can.is_none());
    assert_eq!(
        (
            oils.links.udp.unit.as_str(),
            oils.links.udp.control.as_str()
        ),
        ("127.0.0.1:47000", "127.0.0.1:47001")
    );

    let uart = load("bench-uart.toml").config;
    let s = uart.links.serial.as_ref().unwrap();
    assert_eq!((s.path.as_str(), s.baud), ("/dev/ttyUSB0", 115200));
    assert!(!uart.links.udp.enabled && uart.links.can.is_none());

    let can = load("bench-can.toml").config;
    let k = can.links.can.as_ref().unwrap();
    assert_eq!(
        (k.iface.as_str(), k.bitrate, k.fd),
        ("can0", 500_000, false)
    );
    assert!(!can.links.udp.enabled && can.links.serial.is_none());

    let ci = load("ci-vcan.toml").config;
    assert_eq!(ci.links.can.as_ref().unwrap().iface, "vcan0");
    assert_eq!(ci.rt.clock_mode().unwrap(), ClockMode::Lockstep);
}
