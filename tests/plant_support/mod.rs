//! Helpers shared by the plant integration tests (Orekit reference readers, the reference state).
#![allow(dead_code)]

use nalgebra::Vector3;

/// Path of a file under `tests/data/`.
pub fn data_path(rel: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(rel)
}

fn read(rel: &str) -> String {
    let p = data_path(rel);
    std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()))
}

/// One row of an Orekit reference ephemeris: t and the GCRF state.
#[derive(Debug, Clone, Copy)]
pub struct EphRow {
    pub t_s: f64,
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
}

/// Reads the GCRF columns of an Orekit reference CSV (`tests/data/orekit/…`).
pub fn read_orekit(rel: &str) -> Vec<EphRow> {
    let text = read(rel);
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    };
    let idx = [
        col("t_s"),
        col("x_gcrf_m"),
        col("y_gcrf_m"),
        col("z_gcrf_m"),
        col("vx_gcrf_mps"),
        col("vy_gcrf_mps"),
        col("vz_gcrf_mps"),
    ];
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            let g = |k: usize| f[idx[k]];
            EphRow {
                t_s: g(0),
                r_gcrf_m: Vector3::new(g(1), g(2), g(3)),
                v_gcrf_mps: Vector3::new(g(4), g(5), g(6)),
            }
        })
        .collect()
}

/// Orekit reference epoch and initial state (oracle README §4).
pub const MU: f64 = 3.986004415e14;
pub fn orekit_r0() -> Vector3<f64> {
    Vector3::new(-1195244.1966818217, 6778566.6826451905, 0.0)
}
pub fn orekit_v0() -> Vector3<f64> {
    Vector3::new(971.7092081185328, 171.3385507941543, 7545.603390701487)
}
pub fn orekit_epoch() -> hifitime::Epoch {
    hifitime::Epoch::from_gregorian_utc_hms(2018, 1, 22, 0, 0, 0)
}
