//! The apparent direction of β Pictoris against astropy 8.0.3 (`tests/data/aberration_beta_pic.csv`,
//! made by `scripts/gen_aberration_beta_pic.py`; its origin in `tests/data/README.md`): 12 epochs
//! of 2026-2027, each seen from a made-up spacecraft state on a 505 km sun-synchronous orbit.
//!
//! Step by step (each against astropy/erfa given the same inputs where it can be isolated):
//! the proper motion, the Earth's barycentric velocity (both from SOFA `epv00`), the aberration
//! formula alone (erfa `ab`), then the whole chain against astropy's ICRS → GCRS with the
//! spacecraft as `obsgeoloc`/`obsgeovel` (light deflection by the Sun and aberration). The
//! aberration itself is 15-30″ here (not negligible), the orbital part up to ~5″, and leaving
//! the deflection out costs what it should (2GM☉/(c²r) cot(θ/2), ~4-6 mas for β Pictoris).

mod common;
use adcs_hil::constants::{ARCSEC_TO_RAD, GM_SUN_M3S2, SPEED_OF_LIGHT_MPS};
use adcs_hil::env::aberration::{
    apparent_direction, apparent_star_gcrf, earth_barycentric_velocity_mps, star_unit_vector, Star,
};
use adcs_hil::env::ephemeris::sun_gcrf_m;
use adcs_hil::payload::{boresight_error_rad, PayloadConfig};
use common::check::Worst;
use common::csv::Table;
use hifitime::Epoch;
use nalgebra::{UnitQuaternion, Vector3};
use std::str::FromStr;

const ROWS: usize = 12;
const MAS: f64 = ARCSEC_TO_RAD * 1e-3;

/// Angle between two directions (atan2: accurate at µas).
fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

fn v3(r: &common::csv::Row, p: &str, suffix: &str) -> Vector3<f64> {
    Vector3::new(
        r.get(&format!("{p}x{suffix}")),
        r.get(&format!("{p}y{suffix}")),
        r.get(&format!("{p}z{suffix}")),
    )
}

#[test]
fn beta_pic_apparent_direction_matches_astropy() {
    let t = Table::read("aberration_beta_pic.csv", ROWS);
    let target = PayloadConfig::default().target();
    let mut w = [
        "proper motion vs astropy apply_space_motion, mas",
        "Earth barycentric velocity vs astropy (epv00), mm/s",
        "aberration formula vs erfa ab, µas",
        "apparent (deflection + aberration) vs astropy GCRS, spacecraft, µas",
        "apparent vs astropy GCRS, geocentric, µas",
        "no deflection: |error / expected deflection - 1|",
    ]
    .map(Worst::new);
    let (mut ab_min, mut ab_max, mut orbital) = (
        Worst::new("-aberration, arcsec"),
        Worst::new("aberration, arcsec"),
        Worst::new("orbital aberration, arcsec"),
    );
    for r in t.rows() {
        let utc = r.s("utc");
        let epoch = Epoch::from_str(utc).unwrap();
        let deg = |k: &str| r.get(k).to_radians();
        let star = Star {
            ra_rad: deg("ra_deg"),
            dec_rad: deg("dec_deg"),
            pm_ra_cosdec_radpyr: r.get("pm_ra_cosdec_masyr") * MAS,
            pm_dec_radpyr: r.get("pm_dec_masyr") * MAS,
        };
        // the [payload] defaults are the star of the reference
        assert_eq!(star, target, "{utc}");
        let (r_sc, v_sc) = (v3(&r, "", "_m"), v3(&r, "v", "_mps"));
        let u_ref = v3(&r, "u_", "");

        let u = star.unit_vector_icrs(epoch);
        w[0].push_labelled(angle(&u, &u_ref) / MAS, || utc);
        let vb = earth_barycentric_velocity_mps(epoch);
        w[1].push_labelled((vb - v3(&r, "vb_", "_mps")).norm() * 1e3, || utc);
        // the formula alone, on astropy's inputs
        let ab = apparent_direction(u_ref, v3(&r, "vb_", "_mps") + v_sc);
        w[2].push_labelled(angle(&ab, &v3(&r, "ab_", "")) / MAS * 1e3, || utc);
        // the whole chain, on our own inputs
        let app_ref = v3(&r, "app_", "");
        let app = apparent_star_gcrf(&star, epoch, r_sc, v_sc);
        w[3].push_labelled(angle(&app, &app_ref) / MAS * 1e3, || utc);
        let geo_ref = v3(&r, "geo_", "");
        let geo = apparent_star_gcrf(&star, epoch, Vector3::zeros(), Vector3::zeros());
        w[4].push_labelled(angle(&geo, &geo_ref) / MAS * 1e3, || utc);
        // without the Sun's deflection: off by it, 2GM/(c² r) cot(θ/2), θ the Sun-star angle
        let no_defl = apparent_direction(u, vb + v_sc);
        let sun_to_obs = r_sc - sun_gcrf_m(epoch);
        let theta = angle(&-sun_to_obs, &u);
        let defl = 2.0 * GM_SUN_M3S2
            / (SPEED_OF_LIGHT_MPS * SPEED_OF_LIGHT_MPS)
            / sun_to_obs.norm()
            / (theta / 2.0).tan();
        let miss = angle(&no_defl, &app_ref);
        println!(
            "{utc}: Sun-star {:.1}°, deflection {:.2} mas, aberration {:.3}″ (orbital {:.3}″)",
            theta.to_degrees(),
            defl / MAS,
            angle(&u, &app) / ARCSEC_TO_RAD,
            angle(&geo, &app) / ARCSEC_TO_RAD
        );
        w[5].push_labelled((miss / defl - 1.0).abs(), || utc);
        // the aberration is not negligible: 15-30″ (annual ~20″ + orbital ≤ 5.2″)
        let a = angle(&u_ref, &app_ref) / ARCSEC_TO_RAD;
        ab_max.push(a);
        ab_min.push(-a);
        orbital.push(angle(&geo_ref, &app_ref) / ARCSEC_TO_RAD);
        // the pointing error of a boresight on the catalogue place is the aberration
        let q_i_s = UnitQuaternion::rotation_between(&Vector3::z(), &u).unwrap();
        let e = boresight_error_rad(&q_i_s.inverse(), &Vector3::z(), &app);
        assert!((e - angle(&u, &app)).abs() < 1e-12, "{utc}: {e}");
    }
    for x in &w {
        println!("{x:?}");
    }
    println!(
        "aberration {:.3} … {:.3}″, orbital part up to {:.3}″",
        -ab_min.finite_max(),
        ab_max.finite_max(),
        orbital.finite_max()
    );
    // Tolerances, from what limits each (measured: src/env/aberration.rs module docs).
    // Linear proper motion vs erfa pmsafe (rv = 0): second order, (μ t)² ~ 1e-10 rad.
    assert!(w[0].finite_max() < 1e-4, "{:?}", w[0]);
    // The same series (epv00) both sides, in TDB; ours takes TDB − TT's leading term only.
    assert!(w[1].finite_max() < 0.01, "{:?}", w[1]);
    // The one difference of the formulas: SOFA ab's Sun-potential term (Klioner 2003 eq. 7),
    // (2GM☉/c²r)·|v⊥|/c ≤ 0.49 µas for the ≤ 38 km/s here. 1 µas = 5e-12 rad.
    assert!(w[2].finite_max() < 1.0, "{:?}", w[2]);
    // The chain: that term again (the deflection is SOFA's ld, the motion and ephemeris agree
    // to 1e-4 µas above). Astropy's model itself is good to epv00's 3.4 µas against DE405;
    // both leave out β Pic's 51 mas parallax and the Earth's deflection (≤ 0.4 mas above the
    // limb from 505 km): 1e-10 rad of model agreement, 2e-7 rad of physics left out.
    assert!(w[3].finite_max() < 1.0, "{:?}", w[3]);
    assert!(w[4].finite_max() < 1.0, "{:?}", w[4]);
    // Leaving the deflection out costs 2GM☉/(c²r) cot(θ/2) (3-6 mas here), to 1e-3 of itself.
    assert!(w[5].finite_max() < 1e-3, "{:?}", w[5]);
    assert!(
        -ab_min.finite_max() > 15.0 && ab_max.finite_max() < 30.0,
        "{ab_min:?} {ab_max:?}"
    );
    assert!(
        orbital.finite_max() > 2.0 && orbital.finite_max() < 5.3,
        "{orbital:?}"
    );
}

#[test]
fn star_unit_vector_is_the_catalogue_place() {
    let t = Table::read("aberration_beta_pic.csv", ROWS);
    let r = t.row(0);
    let u = star_unit_vector(r.get("ra_deg").to_radians(), r.get("dec_deg").to_radians());
    // β Pic: RA 86.8° (x small, y > 0), Dec −51.1°
    assert!(
        (u.z - (-51.0665_f64).to_radians().sin()).abs() < 1e-15,
        "{u}"
    );
    assert!(u.x > 0.0 && u.x < 0.04 && u.y > 0.62, "{u}");
    assert!((u.norm() - 1.0).abs() < 1e-15);
    // 26 years of proper motion (83 mas/yr in Dec) move it by ~2.2″, north
    let moved = Vector3::new(r.get("u_x"), r.get("u_y"), r.get("u_z"));
    let d = angle(&u, &moved) / ARCSEC_TO_RAD;
    assert!((2.0..2.4).contains(&d) && moved.z > u.z, "{d}");
}
