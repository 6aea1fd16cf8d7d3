//! The multi-rate plant: the interpolated orbit seen by the attitude sub-steps matches a
//! propagation that stops there; steps that do not nest are refused; and stepping allocates
//! nothing after construction (counting global allocator).

mod common;

use adcs_hil::config::Config;
use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::dynamics::orbit::OrbitState;
use adcs_hil::dynamics::plant::{Plant, PlantError};
use adcs_hil::scenario;
use common::alloc::allocations;
use common::check::Worst;
use std::path::Path;

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

#[test]
fn plant_step_does_not_allocate() {
    // The full PicSat model: 70x70 + Sun/Moon + panel drag and SRP (NRLMSISE-00 per stage,
    // eclipse), the environment sample every attitude step (IGRF, eclipse, density cache) and
    // the four disturbance torques in every RK4 stage.
    let c = Config::default();
    assert!(c.forces.drag && c.forces.srp);
    let d = &c.disturbances;
    assert!(d.drag && d.srp && d.gravity_gradient && d.residual_dipole);
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    assert!(plant.ambient().is_some());
    let inputs = AttitudeInputs::default();
    // warm-up: the first steps fill the frames/ephemeris knot caches (fixed arrays)
    for _ in 0..10 {
        plant.step(&inputs);
    }
    let n = allocations(|| {
        for _ in 0..20_000 {
            // 2000 s: 200 orbit steps, crossing several ephemeris knots
            plant.step(&inputs);
        }
        let mut tau = [0.0; 4];
        tau[0] = 1e-5;
        for _ in 0..100 {
            plant.step_with_torque(&tau, |o, _s| o.r_gcrf_m.normalize() * 1e-9);
        }
    });
    assert_eq!(n, 0, "allocations in the step");
    assert!(plant.fault().is_none());
    let e = plant.ambient().unwrap();
    assert!(e.rho_kgm3 > 0.0 && e.b_a_t.norm() > 1e-5 && e.torques.total_a_nm.norm() > 0.0);
}

#[test]
fn interpolated_orbit_matches_a_direct_propagation() {
    // The full orbit model (70x70, Sun, Moon, drag, SRP) with the cannonball geometry, whose
    // forces do not depend on the attitude held over the orbit step.
    let mut c = Config::default();
    c.surface_forces.geometry = adcs_hil::dynamics::forces::SurfaceForceGeometry::Cannonball;
    let (sc, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let epoch = c.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let state = scenario::initial_orbit(&c, epoch, &earth).unwrap();
    // Reference: the same forces stepped at the attitude rate itself (0.1 s), so it stops at
    // every sub-step the plant interpolates.
    let atm = scenario::atmosphere(&c.atmosphere, Path::new(".")).unwrap();
    let (accels, env) = scenario::orbit_model(&c, Path::new("."), &sc, earth, &atm).unwrap();
    let mut fine =
        adcs_hil::dynamics::orbit::OrbitPropagator::new(epoch, state, 0.1, accels, env, 3.5)
            .unwrap();
    let inputs = AttitudeInputs::default();
    let mut max_r = Worst::new("Hermite vs direct |dr| (m)");
    let mut max_v = Worst::new("Hermite vs direct |dv| (m/s)");
    for _ in 0..3000 {
        plant.step(&inputs);
        fine.step();
        assert_eq!(plant.time_ns(), fine.time_ns());
        let t = plant.truth();
        let s: OrbitState = fine.state();
        max_r.push((t.r_gcrf_m - s.r_gcrf_m).norm());
        max_v.push((t.v_gcrf_mps - s.v_gcrf_mps).norm());
    }
    let (max_r, max_v) = (max_r.finite_max(), max_v.finite_max());
    println!("Hermite orbit at 0.1 s sub-steps of 10 s DOP853 vs 0.1 s DOP853: max |Δr| {max_r:.2e} m, |Δv| {max_v:.2e} m/s");
    assert!(max_r < 1e-3 && max_v < 1e-6);
}

#[test]
fn steps_must_nest() {
    let c = Config::default();
    let epoch = c.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let state = scenario::initial_orbit(&c, epoch, &earth).unwrap();
    let accels = scenario::accelerations(&c.forces, Path::new(".")).unwrap();
    let orbit = scenario::propagator(epoch, state, 10.0, accels, earth, 3.5).unwrap();
    let (sc, _) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let e = Plant::new(
        orbit,
        sc.rigid_body().unwrap(),
        scenario::initial_attitude(&c),
        0.3,
        3.5,
    )
    .err();
    assert!(
        matches!(e, Some(PlantError::StepsDoNotNest { .. })),
        "{e:?}"
    );
}

#[test]
fn non_finite_inputs_never_reach_the_state() {
    let c = Config::default();
    let (_, mut plant) = scenario::build_plant(&c, Path::new(".")).unwrap();
    let mut bad = AttitudeInputs::default();
    bad.torque_ext_a_nm.x = f64::NAN;
    plant.step(&bad);
    bad = AttitudeInputs::default();
    bad.tau_wheels_nm[1] = f64::INFINITY;
    plant.step(&bad);
    plant.step_with_torque(&[0.0; 4], |_, _| nalgebra::Vector3::new(f64::NAN, 0.0, 0.0));
    assert_eq!(plant.rejected_steps(), 3);
    let t = plant.truth();
    assert!(t
        .omega_a_radps
        .iter()
        .chain(t.q_a_i.coords.iter())
        .all(|x| x.is_finite()));
    assert!(t.h_wheels_nms.iter().all(|x| x.is_finite()));
    // and they were taken torque-free: |ω| still the 1.78 deg/s tip-off (to RK4 accuracy)
    assert!((t.omega_a_radps.norm().to_degrees() - 1.78).abs() < 0.01);
}
