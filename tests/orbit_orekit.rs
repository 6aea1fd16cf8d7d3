//! Cowell + DOP853 (h = 10 s) with EGM2008 70×70, and 70×70 + Sun/Moon, against Orekit 13.1.9
//! (oracle README §4: same epoch, initial GCRF state, μ, R, gravity file; DE-440 Sun/Moon; full
//! IERS 2010 frames with EOP). Target: ≤ 5 m after one day.

mod common;
use adcs_hil::config::ForcesConfig;
use adcs_hil::dynamics::orbit::OrbitState;
use adcs_hil::scenario;
use common::check::Worst;
use common::orekit::*;
use std::path::Path;

fn max_error(file: &str, sun_moon: bool, step_s: f64) -> (f64, f64, f64) {
    let reference = read_orekit(file);
    let forces = ForcesConfig {
        sun: sun_moon,
        moon: sun_moon,
        ..ForcesConfig::default()
    };
    let accels = scenario::accelerations(&forces, Path::new(".")).unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let mut p = scenario::propagator(
        orekit_epoch(),
        OrbitState {
            r_gcrf_m: orekit_r0(),
            v_gcrf_mps: orekit_v0(),
        },
        step_s,
        accels,
        earth,
        3.5,
    )
    .unwrap();
    let mut max_r = Worst::new(format!("{file} |dr| (m)"));
    let mut max_v = Worst::new(format!("{file} |dv| (m/s)"));
    for row in &reference {
        while (p.time_ns() as f64) * 1e-9 < row.t_s - 1e-6 {
            p.step();
        }
        let s = p.state();
        max_r.push((s.r_gcrf_m - row.r_gcrf_m).norm());
        max_v.push((s.v_gcrf_mps - row.v_gcrf_mps).norm());
    }
    let last = reference.last().unwrap();
    (
        (p.state().r_gcrf_m - last.r_gcrf_m).norm(),
        max_r.finite_max(),
        max_v.finite_max(),
    )
}

#[test]
fn egm2008_70x70_one_day_within_5m_of_orekit() {
    let (end, max_r, max_v) = max_error("orekit/orekit_b_egm2008_70.csv", false, 10.0);
    println!("EGM2008 70x70 vs Orekit (b), h = 10 s: {end:.3e} m after 1 day, max {max_r:.3e} m, max |Δv| {max_v:.2e} m/s");
    assert!(max_r < 5.0);
}

#[test]
fn egm2008_70x70_sun_moon_one_day_within_5m_of_orekit() {
    let (end, max_r, max_v) = max_error("orekit/orekit_c_egm2008_70_sun_moon.csv", true, 10.0);
    println!("EGM2008 70x70 + Sun + Moon vs Orekit (c), h = 10 s: {end:.3e} m after 1 day, max {max_r:.3e} m, max |Δv| {max_v:.2e} m/s");
    assert!(max_r < 5.0);
}
