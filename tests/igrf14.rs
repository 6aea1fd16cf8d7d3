//! IGRF-14 synthesis against the 200 reference points of pyIGRF14 1.0.4 (a port of the official
//! IAGA Fortran) and ppigrf 2.1.0: `tests/data/igrf/igrf14_points.csv` (origin in
//! `tests/data/README.md`).

mod common;

use adcs_hil::env::magnetic::{decimal_year, ned_from_itrf, Ellipsoid, Igrf, IgrfError};
use common::check::{amax, Worst};
use common::csv::{Row, Table};
use hifitime::Epoch;
use nalgebra::{Rotation3, Vector3};

const CSV: &str = include_str!("data/igrf/igrf14_points.csv");

/// The 200 reference points.
fn load() -> Table {
    Table::parse("igrf/igrf14_points.csv", CSV, 200)
}

/// "2016-01-13T07:55:12Z" → UTC epoch.
fn parse_utc(s: &str) -> Epoch {
    let s = s.trim_end_matches('Z');
    let (date, time) = s.split_once('T').expect("ISO date");
    let d: Vec<i32> = date.split('-').map(|x| x.parse().unwrap()).collect();
    let t: Vec<u8> = time.split(':').map(|x| x.parse().unwrap()).collect();
    Epoch::from_gregorian_utc_hms(d[0], d[1] as u8, d[2] as u8, t[0], t[1], t[2])
}

fn max_abs_diff(rows: &Table, prefix: &str, f: impl Fn(&Row) -> Vector3<f64>) -> [f64; 3] {
    let mut m = ["N", "E", "D"].map(|c| Worst::new(format!("{prefix}_{c} |dB| (nT)")));
    for row in rows.rows() {
        let b_nt = f(&row) * 1e9;
        for (i, c) in ["N", "E", "D"].iter().enumerate() {
            let reference = row.get(&format!("{prefix}_{c}_nT"));
            m[i].push((b_nt[i] - reference).abs());
        }
    }
    m.map(|w| w.finite_max())
}

#[test]
fn decimal_year_matches_the_official_convention_on_all_points() {
    let rows = load();
    let mut worst = Worst::new("|decimal year - reference| (yr)");
    for row in rows.rows() {
        let dy = decimal_year(parse_utc(row.s("utc")));
        worst.push((dy - row.get("decimal_year")).abs());
    }
    let worst = worst.finite_max();
    println!("max |decimal year - reference| = {worst:.3e} yr");
    // 1e-10 yr = 3 ms: the UTC strings are whole seconds, so any convention slip is ≥ 1 day.
    assert!(worst < 1e-10, "decimal year differs by {worst} yr");
}

#[test]
fn decimal_year_examples() {
    // Leap year: July 1, 12:00 is day 182.5 of 366.
    let e = Epoch::from_gregorian_utc_hms(2024, 7, 1, 12, 0, 0);
    assert!((decimal_year(e) - (2024.0 + 182.5 / 366.0)).abs() < 1e-12);
    let e = Epoch::from_gregorian_utc_hms(2023, 3, 1, 0, 0, 0);
    assert!((decimal_year(e) - (2023.0 + 59.0 / 365.0)).abs() < 1e-12);
    assert_eq!(
        decimal_year(Epoch::from_gregorian_utc_at_midnight(2025, 1, 1)),
        2025.0
    );
}

#[test]
fn geodetic_ned_matches_pyigrf14_with_fortran_constants() {
    let rows = load();
    let igrf = Igrf::igrf14();
    let m = max_abs_diff(&rows, "pyigrf14_gd", |row| {
        let dy = decimal_year(parse_utc(row.s("utc")));
        igrf.b_ned_geodetic_t(
            dy,
            row.get("lat_gd_deg").to_radians(),
            row.get("lon_deg").to_radians(),
            row.get("h_km") * 1e3,
            &Ellipsoid::IGRF_FORTRAN,
        )
    });
    println!(
        "geodetic NED vs pyIGRF14 (Fortran a², b²): max |dB| N {:.3e} E {:.3e} D {:.3e} nT",
        m[0], m[1], m[2]
    );
    for v in m {
        assert!(v <= 0.01, "max |dB| = {v} nT > 0.01 nT");
    }
}

#[test]
fn geocentric_ned_matches_pyigrf14() {
    let rows = load();
    let igrf = Igrf::igrf14();
    let m = max_abs_diff(&rows, "pyigrf14_gc", |row| {
        let dy = decimal_year(parse_utc(row.s("utc")));
        igrf.b_ned_geocentric_t(
            dy,
            row.get("lat_gc_deg").to_radians(),
            row.get("lon_deg").to_radians(),
            row.get("r_km") * 1e3,
        )
    });
    println!(
        "geocentric NED vs pyIGRF14: max |dB| N {:.3e} E {:.3e} D {:.3e} nT",
        m[0], m[1], m[2]
    );
    for v in m {
        assert!(v <= 0.01, "max |dB| = {v} nT > 0.01 nT");
    }
}

#[test]
fn exact_wgs84_geodetic_matches_ppigrf_at_its_equivalent_time() {
    // ppigrf interpolates linearly in elapsed time and uses the exact WGS84 b; evaluated at the
    // decimal year where both time conventions agree, our exact-WGS84 path must reproduce it.
    // E agrees to ~1e-11 nT; N and D to ~4e-4 nT, because ppigrf rotates NED by an angle ψ
    // computed as sin ψ and used as ψ (an O(ψ³) slip, ψ ≈ 0.19°).
    let rows = load();
    let igrf = Igrf::igrf14();
    let m = max_abs_diff(&rows, "ppigrf_gd", |row| {
        igrf.b_ned_geodetic_t(
            row.get("time_equiv_decimal_year"),
            row.get("lat_gd_deg").to_radians(),
            row.get("lon_deg").to_radians(),
            row.get("h_km") * 1e3,
            &Ellipsoid::WGS84,
        )
    });
    println!(
        "geodetic NED (exact WGS84) vs ppigrf at t_equiv: max |dB| N {:.3e} E {:.3e} D {:.3e} nT",
        m[0], m[1], m[2]
    );
    for v in m {
        assert!(v <= 1e-3, "max |dB| = {v} nT");
    }
}

#[test]
fn exact_wgs84_against_pyigrf14_is_within_the_b2_rounding() {
    // With the exact WGS84 b instead of the Fortran's rounded b², the oracle README predicts up
    // to about 0.01 nT; a larger value would mean a geodetic-conversion error.
    let rows = load();
    let igrf = Igrf::igrf14();
    let m = max_abs_diff(&rows, "pyigrf14_gd", |row| {
        let dy = decimal_year(parse_utc(row.s("utc")));
        igrf.b_ned_geodetic_t(
            dy,
            row.get("lat_gd_deg").to_radians(),
            row.get("lon_deg").to_radians(),
            row.get("h_km") * 1e3,
            &Ellipsoid::WGS84,
        )
    });
    println!(
        "geodetic NED (exact WGS84) vs pyIGRF14: max |dB| N {:.3e} E {:.3e} D {:.3e} nT",
        m[0], m[1], m[2]
    );
    for v in m {
        assert!(v <= 0.015, "max |dB| = {v} nT");
    }
}

/// WGS84 geodetic → ITRF (Vallado 4th ed. eq. 3-7), for the consistency checks.
fn itrf_from_geodetic(lat: f64, lon: f64, h: f64) -> Vector3<f64> {
    let a = 6_378_137.0;
    let f = 1.0 / 298.257_223_563;
    let e2 = f * (2.0 - f);
    let n = a / (1.0 - e2 * lat.sin().powi(2)).sqrt();
    Vector3::new(
        (n + h) * lat.cos() * lon.cos(),
        (n + h) * lat.cos() * lon.sin(),
        (n * (1.0 - e2) + h) * lat.sin(),
    )
}

#[test]
fn itrf_and_gcrf_outputs_agree_with_ned() {
    let rows = load();
    let igrf = Igrf::igrf14();
    let rot = Rotation3::from_euler_angles(0.3, -1.1, 2.7);
    let mut worst_ned = Worst::new("ITRF->NED vs NED (nT)");
    let mut worst_gcrf = Worst::new("GCRF round trip (nT)");
    for row in rows.rows() {
        let dy = row.get("decimal_year");
        let (lat, lon, h) = (
            row.get("lat_gd_deg").to_radians(),
            row.get("lon_deg").to_radians(),
            row.get("h_km") * 1e3,
        );
        let r_itrf = itrf_from_geodetic(lat, lon, h);
        let b_itrf = igrf.b_itrf_t(dy, &r_itrf);
        let b_ned = igrf.b_ned_geodetic_t(dy, lat, lon, h, &Ellipsoid::WGS84);
        worst_ned.push(amax("dB NED", &((ned_from_itrf(lat, lon) * b_itrf) - b_ned)) * 1e9);
        // r_itrf_gcrf maps GCRF → ITRF; the GCRF position is its inverse image.
        let r_gcrf = rot.inverse_transform_vector(&r_itrf);
        let b_gcrf = igrf.b_gcrf_t(dy, &r_gcrf, &rot);
        worst_gcrf.push(amax("dB ITRF", &(rot * b_gcrf - b_itrf)) * 1e9);
    }
    let (worst_ned, worst_gcrf) = (worst_ned.finite_max(), worst_gcrf.finite_max());
    println!("ITRF→NED vs NED: {worst_ned:.3e} nT; GCRF round trip: {worst_gcrf:.3e} nT");
    assert!(worst_ned < 1e-6, "{worst_ned}");
    assert!(worst_gcrf < 1e-6, "{worst_gcrf}");
}

#[test]
fn field_is_continuous_through_the_geographic_poles() {
    let igrf = Igrf::igrf14();
    for z in [7.0e6, -7.0e6] {
        let at_pole = igrf.b_itrf_t(2020.0, &Vector3::new(0.0, 0.0, z));
        assert!(at_pole.iter().all(|v| v.is_finite()));
        for lon in [0.0f64, 1.0, 2.5, -2.0] {
            let eps = 1e-7 * z.abs(); // 1e-7 rad off the pole
            let near = igrf.b_itrf_t(2020.0, &Vector3::new(eps * lon.cos(), eps * lon.sin(), z));
            let d = amax("dB near the pole", &(near - at_pole)) * 1e9;
            assert!(
                d < 0.05,
                "discontinuity {d} nT at the pole (z = {z}, lon = {lon})"
            );
        }
    }
}

#[test]
fn degree_truncation() {
    let full = Igrf::igrf14();
    let d10 = Igrf::igrf14().with_degree(10).expect("degree 10");
    assert_eq!(d10.degree(), 10);
    let r = Vector3::new(4.1e6, -3.3e6, 4.2e6);
    // Before 2000 IGRF has no terms above degree 10: truncation changes nothing.
    let diff_1990 = amax(
        "dB 1990",
        &(full.b_itrf_t(1990.5, &r) - d10.b_itrf_t(1990.5, &r)),
    ) * 1e9;
    assert!(diff_1990 < 1e-9, "{diff_1990}");
    // In 2020 degrees 11-13 matter at the nT level on the ground.
    let r_ground = Vector3::new(3.2e6, 2.1e6, 5.0e6).normalize() * 6.3712e6;
    let diff_2020 = amax(
        "dB 2020",
        &(full.b_itrf_t(2020.0, &r_ground) - d10.b_itrf_t(2020.0, &r_ground)),
    ) * 1e9;
    assert!(diff_2020 > 0.1, "{diff_2020}");
    assert!(matches!(
        Igrf::igrf14().with_degree(0),
        Err(IgrfError::DegreeNotAvailable {
            requested: 0,
            available: 13
        })
    ));
    assert!(matches!(
        Igrf::igrf14().with_degree(14),
        Err(IgrfError::DegreeNotAvailable { requested: 14, .. })
    ));
}

#[test]
fn behaviour_outside_1900_2030() {
    let igrf = Igrf::igrf14();
    assert_eq!(igrf.epoch_range(), (1900.0, 2030.0));
    assert!(!igrf.is_within_epoch_range(2031.0));
    let r = Vector3::new(-1.2e6, 6.8e6, 0.5e6);
    // Before 1900: 1900 held constant.
    assert_eq!(igrf.b_itrf_t(1850.0, &r), igrf.b_itrf_t(1900.0, &r));
    // Non-finite: same clamp, never NaN.
    assert_eq!(igrf.b_itrf_t(f64::NAN, &r), igrf.b_itrf_t(1900.0, &r));
    assert_eq!(igrf.b_itrf_t(f64::INFINITY, &r), igrf.b_itrf_t(1900.0, &r));
    // After 2025 the field is linear in time (g(2025) + (t − 2025)·SV), continued past 2030.
    let b25 = igrf.b_itrf_t(2025.0, &r);
    let b30 = igrf.b_itrf_t(2030.0, &r);
    let b32 = igrf.b_itrf_t(2032.0, &r);
    let predicted = b25 + (b30 - b25) * (7.0 / 5.0);
    assert!(amax("dB 2032", &(b32 - predicted)) * 1e9 < 1e-8);
    // Inside the table the interpolation is continuous at an epoch.
    let below = igrf.b_itrf_t(2020.0 - 1e-9, &r);
    let above = igrf.b_itrf_t(2020.0 + 1e-9, &r);
    assert!(amax("dB at 2020", &(below - above)) * 1e9 < 1e-3);
    // At the centre of the Earth: documented zero, not NaN.
    assert_eq!(igrf.b_itrf_t(2020.0, &Vector3::zeros()), Vector3::zeros());
}
