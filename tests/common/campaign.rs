//! Campaign fixtures: a short PicSat detumble dispersions file and the folders' reports.

use std::path::{Path, PathBuf};

pub const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

/// A fresh, empty folder under the system temp dir for this test process.
pub fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("adcs-hil-campaign-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Short PicSat detumble runs (120 s each): tip-off, inertia, misalignment, gyro bias
/// dispersed, one star-tracker fault in three runs; detumbled below 1 deg/s (some runs reach
/// it in 120 s), a requirement on the final rate.
pub const SHORT: &str = r#"
seed = 77
loop = "unit_detumble"
duration_s = 120.0
detumble_rate_degps = 1.0

[requirements]
final_rate_max_degps = 1.5

[[disperse]]
key = "spacecraft.inertia_s_kgm2"
apply = "scale"
dist = "uniform"
min = 0.9
max = 1.1

[[disperse]]
key = "attitude.tipoff_omega_a_degps"
dist = "uniform"
min = -1.78
max = 1.78
per_axis = true

[[disperse]]
key = "devices.gyro1.initial_bias_radps"
dist = "uniform"
min = -1.0e-3
max = 1.0e-3
per_axis = true

[[disperse]]
key = "devices.mtq_x.axis_s"
apply = "rotate"
dist = "normal"
mean = 0.0
sigma = 0.0175
truncate = [-0.0525, 0.0525]
per_axis = true

[[fault]]
probability = 0.33
device = "star_tracker"
at_s = 0.0
duration_s = 60.0
fault = { kind = "st_never_acquires" }
"#;

/// Writes `text` as `name` in `dir`.
pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The summary.json bytes of every run, by index (panics on a missing one).
pub fn summaries(dir: &Path, runs: usize) -> Vec<String> {
    (0..runs)
        .map(|i| {
            let p = dir
                .join("runs")
                .join(format!("{i:04}"))
                .join("summary.json");
            std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
        })
        .collect()
}
