//! The PicSat 505 km SSO of `hil-config/picsat.toml` stays sun-synchronous under the full
//! default force model (EGM2008 70×70 + Sun + Moon, full frames): fitted RAAN rate within 2 % of
//! the Sun's mean motion 0.9856 deg/day (360° per tropical year).

use adcs_hil::config;
use adcs_hil::dynamics::kepler::elements_from_state;
use adcs_hil::scenario::{self, MU_EARTH_M3S2};
use std::path::Path;

#[test]
fn picsat_orbit_is_sun_synchronous() {
    let file = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/hil-config/picsat.toml"
    ));
    let c = config::load(file).unwrap().config;
    let epoch = c.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(Some(&c.frames)).unwrap();
    let state = scenario::initial_orbit(&c, epoch, &earth).unwrap();
    let accels = scenario::accelerations(&c.forces, Path::new(".")).unwrap();
    // 30 s steps: 3 days of the full model stay cheap (70×70 at 30 s is within mm of 10 s).
    let mut p =
        scenario::propagator(epoch, state, 30.0, accels, earth, c.spacecraft.mass_kg).unwrap();
    let (mut t, mut raan) = (Vec::new(), Vec::new());
    let days = 3.0;
    while p.time_ns() as f64 <= days * 86400e9 {
        let s = p.state();
        // GCRF node (the J2000 equinox frame, ≈ the "inertial" node of the SSO condition).
        let k = elements_from_state(&s.r_gcrf_m, &s.v_gcrf_mps, MU_EARTH_M3S2);
        t.push(p.time_ns() as f64 * 1e-9);
        raan.push(k.raan_rad);
        p.step();
    }
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, raan.iter().sum::<f64>() / n);
    let slope = t
        .iter()
        .zip(&raan)
        .map(|(a, b)| (a - mt) * (b - my))
        .sum::<f64>()
        / t.iter().map(|a| (a - mt).powi(2)).sum::<f64>();
    let rate_deg_day = slope.to_degrees() * 86400.0;
    let sun_rate = 360.0 / 365.242_19;
    let rel = (rate_deg_day - sun_rate) / sun_rate;
    println!("PicSat SSO, 70x70 + Sun + Moon, 3 days: RAAN rate {rate_deg_day:.5} deg/day vs {sun_rate:.5} deg/day ({:+.2} %)", rel * 100.0);
    assert!(rel.abs() < 0.02);
}
