//! The PicSat 505 km SSO of `hil-config/picsat.toml` stays sun-synchronous under the full
//! default force model (EGM2008 70×70 + Sun + Moon, full frames): fitted RAAN rate within 2 % of
//! the Sun's mean motion 0.9856 deg/day (360° per tropical year).

mod common;
use adcs_hil::config;
use adcs_hil::constants::GM_EARTH_EGM2008_M3S2 as MU_EARTH_M3S2;
use adcs_hil::dynamics::kepler::elements_from_state;
use adcs_hil::scenario;
use common::data::repo_path;
use common::series::{slope, AngleUnwrap};
use std::path::Path;

/// Fitted GCRF RAAN rate (deg/day) of the PicSat orbit over 3 days, with the initial RAAN
/// replaced by `raan_deg` if given.
fn fitted_raan_rate_deg_day(raan_deg: Option<f64>) -> f64 {
    let mut c = config::load(&repo_path("hil-config/picsat.toml"))
        .unwrap()
        .config;
    if let Some(r) = raan_deg {
        c.orbit
            .keplerian
            .as_mut()
            .expect("keplerian elements")
            .raan_deg = r;
    }
    let epoch = c.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(Some(&c.frames)).unwrap();
    let state = scenario::initial_orbit(&c, epoch, &earth).unwrap();
    let accels = scenario::accelerations(&c.forces, Path::new(".")).unwrap();
    // 30 s steps: 3 days of the full model stay cheap (70×70 at 30 s is within mm of 10 s).
    let mut p =
        scenario::propagator(epoch, state, 30.0, accels, earth, c.spacecraft.mass_kg).unwrap();
    let (mut t, mut raan) = (Vec::new(), Vec::new());
    // RAAN comes in [0, 2π): unwrap (as tests/orbit_raan.rs does) so that the fit holds for a
    // node near 0/360° too, not only for this scenario's 100°.
    let mut node = AngleUnwrap::default();
    let days = 3.0;
    while p.time_ns() as f64 <= days * 86400e9 {
        let s = p.state();
        // GCRF node (the J2000 equinox frame, ≈ the "inertial" node of the SSO condition).
        let k = elements_from_state(&s.r_gcrf_m, &s.v_gcrf_mps, MU_EARTH_M3S2);
        t.push(p.time_ns() as f64 * 1e-9);
        raan.push(node.next(k.raan_rad));
        p.step();
    }
    slope(&t, &raan).to_degrees() * 86400.0
}

const SUN_RATE_DEG_DAY: f64 = 360.0 / 365.242_19;

#[test]
fn picsat_orbit_is_sun_synchronous() {
    let rate_deg_day = fitted_raan_rate_deg_day(None);
    let sun_rate = SUN_RATE_DEG_DAY;
    let rel = (rate_deg_day - sun_rate) / sun_rate;
    println!("PicSat SSO, 70x70 + Sun + Moon, 3 days: RAAN rate {rate_deg_day:.5} deg/day vs {sun_rate:.5} deg/day ({:+.2} %)", rel * 100.0);
    assert!(rel.abs() < 0.02);
}

/// The same orbit with its node 1.5° short of 360°: the RAAN wraps to 0 after ≈ 1.5 days, and
/// the unwrapped fit still gives the sun-synchronous rate (without the unwrap the slope would
/// be ≈ −180 deg/day).
#[test]
fn sun_synchronous_rate_is_fitted_across_the_raan_wrap() {
    let rate_deg_day = fitted_raan_rate_deg_day(Some(358.5));
    let rel = (rate_deg_day - SUN_RATE_DEG_DAY) / SUN_RATE_DEG_DAY;
    println!(
        "RAAN 358.5°: RAAN rate {rate_deg_day:.5} deg/day ({:+.2} %)",
        rel * 100.0
    );
    assert!(rel.abs() < 0.02);
}
