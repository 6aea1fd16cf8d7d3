//! TLE → TEME (sgp4 crate) against python-sgp4 2.27 and Orekit's SGP4, and TEME → GCRF against
//! astropy 8.0.3 (GMST82 + polar motion, then IAU 2006/2000A) and Orekit (FK5/IAU-1980 TEME).
//! PicSat (NORAD 43132), 16 orbits every 60 s. Data: tests/data/sgp4/.

mod common;

use adcs_hil::frames::{EarthOrientation, EarthRotationModel};
use adcs_hil::time::{Duration, Eop};
use adcs_hil::tle::Tle;
use common::check::Worst;
use common::csv::Table;
use common::data::json;
use nalgebra::Vector3;

/// Rows of each SGP4 reference: 16 orbits every 60 s.
const SGP4_ROWS: usize = 1515;

fn picsat() -> Tle {
    let s = json("sgp4/sgp4_summary.json");
    Tle::parse(
        s["tle_line1_used"].as_str().expect("line 1"),
        s["tle_line2"].as_str().expect("line 2"),
    )
    .expect("valid TLE")
}

struct Stats {
    max_r: f64,
    max_v: f64,
}

fn compare(file: &str, frame: &str, use_gcrf: bool) -> Stats {
    let tle = picsat();
    let eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
    let rows = Table::read(file, SGP4_ROWS);
    let c = |n: &str| rows.col(&format!("{n}_{frame}_km"));
    let cv = |n: &str| rows.col(&format!("v{n}_{frame}_kms"));
    let (ix, iy, iz, jx, jy, jz) = (c("x"), c("y"), c("z"), cv("x"), cv("y"), cv("z"));
    let it = rows.col("t_since_epoch_s");
    let mut max_r = Worst::new(format!("{file} {frame} |dr| (m)"));
    let mut max_v = Worst::new(format!("{file} {frame} |dv| (m/s)"));
    for r in rows.rows() {
        let e = tle.epoch() + Duration::from_seconds(r.f(it));
        let (p, v) = if use_gcrf {
            tle.state_gcrf(e, &eo).expect("propagates")
        } else {
            tle.state_teme(e).expect("propagates")
        };
        let p_ref = Vector3::new(r.f(ix), r.f(iy), r.f(iz)) * 1e3;
        let v_ref = Vector3::new(r.f(jx), r.f(jy), r.f(jz)) * 1e3;
        max_r.push((p - p_ref).norm());
        max_v.push((v - v_ref).norm());
    }
    Stats {
        max_r: max_r.finite_max(),
        max_v: max_v.finite_max(),
    }
}

#[test]
fn teme_matches_python_sgp4_and_orekit() {
    let py = compare("sgp4/sgp4_picsat_43132.csv", "teme", false);
    let ok = compare("sgp4/sgp4_picsat_43132_orekit.csv", "teme", false);
    println!(
        "TEME vs python-sgp4: {:.2e} m, {:.2e} m/s; vs Orekit SGP4: {:.2e} m, {:.2e} m/s",
        py.max_r, py.max_v, ok.max_r, ok.max_v
    );
    assert!(py.max_r < 1e-3 && py.max_v < 1e-6);
    assert!(ok.max_r < 1e-3 && ok.max_v < 1e-6);
}

#[test]
fn gcrf_matches_astropy_chain_and_orekit() {
    let ap = compare("sgp4/sgp4_picsat_43132.csv", "gcrs", true);
    let ok = compare("sgp4/sgp4_picsat_43132_orekit.csv", "gcrf", true);
    println!(
        "GCRF vs astropy (same TEME chain): {:.3} m, {:.2e} m/s; \
         vs Orekit (FK5 TEME): {:.3} m, {:.2e} m/s",
        ap.max_r, ap.max_v, ok.max_r, ok.max_v
    );
    // We follow astropy's chain (plus dX, dY): centimetres.
    assert!(ap.max_r < 0.02 && ap.max_v < 2e-5);
    // Orekit realises TEME differently (~1 m spread, README of the oracle).
    assert!(ok.max_r < 1.5 && ok.max_v < 2e-3);
}
