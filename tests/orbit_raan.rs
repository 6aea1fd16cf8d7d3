//! J2-only nodal regression against the analytic secular rate (Vallado 4th ed. eq. 9-41):
//! Ω̇ = −3/2 n J2 (R/p)² cos i, within 1 %.

mod common;
use adcs_hil::dynamics::forces::EarthGravity;
use adcs_hil::dynamics::kepler::{elements_from_state, state_from_elements, KeplerElements};
use adcs_hil::dynamics::orbit::{InertialContext, OrbitPropagator, OrbitState};
use adcs_hil::env::gravity::{GravityCoefficients, GravityField, GravityKind};
use common::orekit::{orekit_epoch, MU};
use common::series::{slope, AngleUnwrap};

/// Propagates `days` with `field` and returns (fitted RAAN rate rad/s, mean a, mean e, mean i).
fn raan_rate(el: KeplerElements, days: f64) -> (f64, f64, f64, f64, GravityField) {
    let coeffs = GravityCoefficients::egm2008_70().unwrap();
    let field = GravityField::from_coefficients(&coeffs, GravityKind::J2).unwrap();
    let (r0, v0) = state_from_elements(&el, MU);
    // Zonal field: ITRF may be taken as GCRF (the pole's precession-nutation over days is ~0.1").
    let mut p = OrbitPropagator::new(
        orekit_epoch(),
        OrbitState {
            r_gcrf_m: r0,
            v_gcrf_mps: v0,
        },
        10.0,
        vec![Box::new(EarthGravity::new(field.clone()))],
        InertialContext {
            assume_itrf_is_gcrf: true,
        },
        3.5,
    )
    .unwrap();
    let (mut t, mut raan, mut a, mut e, mut i) = (vec![], vec![], 0.0, 0.0, 0.0);
    let mut node = AngleUnwrap::default();
    let end_ns = (days * 86400e9) as i64;
    while p.time_ns() <= end_ns {
        if p.time_ns() % 60_000_000_000 == 0 {
            let s = p.state();
            let k = elements_from_state(&s.r_gcrf_m, &s.v_gcrf_mps, MU);
            t.push(p.time_ns() as f64 * 1e-9);
            raan.push(node.next(k.raan_rad));
            a += k.a_m;
            e += k.e;
            i += k.i_rad;
        }
        p.step();
    }
    let n = t.len() as f64;
    (slope(&t, &raan), a / n, e / n, i / n, field)
}

#[test]
fn j2_raan_drift_matches_analytic_rate() {
    for (alt, inc) in [(505e3, 97.45), (800e3, 60.0), (400e3, 51.6)] {
        let el = KeplerElements {
            a_m: 6378137.0 + alt,
            e: 0.001,
            i_rad: f64::to_radians(inc),
            raan_rad: 100f64.to_radians(),
            argp_rad: 0.5,
            nu_rad: 0.0,
        };
        let (rate, a, e, i, field) = raan_rate(el, 3.0);
        let j2 = GravityCoefficients::egm2008_70().unwrap().j2();
        let nmean = (MU / a.powi(3)).sqrt();
        let p = a * (1.0 - e * e);
        let analytic = -1.5 * nmean * j2 * (field.radius_m() / p).powi(2) * i.cos();
        let rel = (rate - analytic) / analytic;
        let deg_day = |x: f64| x.to_degrees() * 86400.0;
        println!(
            "J2 RAAN rate, {:.0} km, i = {inc}°: integrated {:.6} deg/day, analytic {:.6} deg/day, rel. diff {:.3e}",
            alt / 1e3,
            deg_day(rate),
            deg_day(analytic),
            rel
        );
        assert!(rel.abs() < 0.01, "{rel}");
    }
}
