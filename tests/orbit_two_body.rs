//! Two-body Cowell propagation: ≤ 1 cm after one day against the exact Kepler solution and
//! against Orekit 13.1.9 (whose own error is ≤ 2.6 mm), plus the 8th-order convergence of DOP853.

mod common;
use adcs_hil::dynamics::forces::EarthGravity;
use adcs_hil::dynamics::kepler::propagate_two_body;
use adcs_hil::dynamics::orbit::{InertialContext, OrbitPropagator, OrbitState};
use adcs_hil::env::gravity::GravityField;
use common::check::Worst;
use common::orekit::*;

fn propagator(step_s: f64) -> OrbitPropagator<InertialContext> {
    OrbitPropagator::new(
        orekit_epoch(),
        OrbitState {
            r_gcrf_m: orekit_r0(),
            v_gcrf_mps: orekit_v0(),
        },
        step_s,
        vec![Box::new(EarthGravity::new(GravityField::point_mass(MU)))],
        InertialContext::default(),
        3.5,
    )
    .unwrap()
}

#[test]
fn two_body_one_day_within_1cm_of_kepler_and_orekit() {
    let reference = read_orekit("orekit/orekit_a_two_body.csv");
    let mut p = propagator(10.0);
    let mut max_kepler = Worst::new("|r - Kepler| (m)");
    let mut max_orekit = Worst::new("|r - Orekit| (m)");
    for row in reference.iter().skip(1) {
        while (p.time_ns() as f64) * 1e-9 < row.t_s - 1e-6 {
            p.step();
        }
        let s = p.state();
        let (rk, _) = propagate_two_body(&orekit_r0(), &orekit_v0(), row.t_s, MU);
        max_kepler.push((s.r_gcrf_m - rk).norm());
        max_orekit.push((s.r_gcrf_m - row.r_gcrf_m).norm());
    }
    let (max_kepler, max_orekit) = (max_kepler.finite_max(), max_orekit.finite_max());
    let s = p.state();
    let (rk, vk) = propagate_two_body(&orekit_r0(), &orekit_v0(), 86400.0, MU);
    let end_kepler = (s.r_gcrf_m - rk).norm();
    println!(
        "two-body, DOP853 h = 10 s, 1 day: vs exact Kepler {end_kepler:.3e} m at 1 day (max {max_kepler:.3e} m, |Δv| {:.3e} m/s); vs Orekit max {max_orekit:.3e} m",
        (s.v_gcrf_mps - vk).norm()
    );
    assert!(end_kepler < 0.01 && max_kepler < 0.01);
    assert!(max_orekit < 0.01);
}

#[test]
fn dop853_converges_at_eighth_order() {
    // Errors after 1 day at h = 240 s and 120 s: ratio ≈ 2^8 = 256 for an 8th-order method (the
    // next error term still adds at 240 s, so accept orders 7.5 … 9.5).
    let (rk, _) = propagate_two_body(&orekit_r0(), &orekit_v0(), 86400.0, MU);
    let err = |h: f64| {
        let mut p = propagator(h);
        while p.time_ns() < 86_400_000_000_000 {
            p.step();
        }
        (p.state().r_gcrf_m - rk).norm()
    };
    let (e1, e2) = (err(240.0), err(120.0));
    println!(
        "DOP853 two-body 1 day: h=240 s {e1:.3e} m, h=120 s {e2:.3e} m, ratio {:.1}",
        e1 / e2
    );
    assert!(
        e1 / e2 > 2f64.powf(7.5) && e1 / e2 < 2f64.powf(9.5),
        "ratio {}",
        e1 / e2
    );
}
