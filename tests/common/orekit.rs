//! The Orekit reference ephemerides (`tests/data/orekit/`, oracle README §4): their GCRF state
//! and the epoch, initial state and μ they were generated with.

use nalgebra::Vector3;

use super::csv::Table;

/// Rows of each Orekit ephemeris: one day every 60 s, both ends included.
pub const OREKIT_ROWS: usize = 1441;

/// One row of an Orekit reference ephemeris: t and the GCRF state.
#[derive(Debug, Clone, Copy)]
pub struct EphRow {
    pub t_s: f64,
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
}

/// Reads the GCRF columns of an Orekit reference CSV (`tests/data/orekit/…`); panics unless it
/// has its [`OREKIT_ROWS`] rows of finite numbers.
pub fn read_orekit(rel: &str) -> Vec<EphRow> {
    let t = Table::read(rel, OREKIT_ROWS);
    let idx = [
        "t_s",
        "x_gcrf_m",
        "y_gcrf_m",
        "z_gcrf_m",
        "vx_gcrf_mps",
        "vy_gcrf_mps",
        "vz_gcrf_mps",
    ]
    .map(|c| t.col(c));
    t.rows()
        .map(|r| {
            let g = |k: usize| r.f(idx[k]);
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
