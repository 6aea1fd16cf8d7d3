//! The step-thread calls of the environment and disturbance models allocate nothing
//! (the step-thread rule: no allocation after start-up, measured).

mod common;

use adcs_hil::dynamics::disturbances::{DisturbanceModel, DisturbancesConfig, TorqueInputs};
use adcs_hil::dynamics::forces::{
    SurfaceForceGeometry, SurfaceForceInputs, SurfaceForces, SurfaceForcesConfig,
};
use adcs_hil::dynamics::surfaces::{SolarPressure, SurfaceModel};
use adcs_hil::env::eclipse::{sunlit_fraction, Occulter};
use adcs_hil::env::magnetic::{decimal_year, Ellipsoid, Igrf};
use common::alloc::allocations;
use hifitime::Epoch;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

#[test]
fn step_thread_calls_do_not_allocate() {
    // Construction may allocate.
    let igrf = Igrf::igrf14();
    let rot = Rotation3::from_euler_angles(0.1, 0.2, 0.3);
    let epoch = Epoch::from_gregorian_utc_hms(2018, 1, 22, 0, 0, 0);
    let dist = DisturbanceModel::new(
        &DisturbancesConfig::default(),
        SurfaceModel::picsat(),
        SolarPressure::default(),
        Vector3::new(0.011, 0.043, 0.047),
        UnitQuaternion::from_euler_angles(0.1, 0.0, 0.3),
    )
    .expect("valid");
    let forces_p = SurfaceForces::new(
        &SurfaceForcesConfig::default(),
        SurfaceModel::picsat(),
        SolarPressure::default(),
    )
    .expect("valid");
    let forces_c = SurfaceForces::new(
        &SurfaceForcesConfig {
            geometry: SurfaceForceGeometry::Cannonball,
            ..SurfaceForcesConfig::default()
        },
        SurfaceModel::picsat(),
        SolarPressure::default(),
    )
    .expect("valid");
    let r = Vector3::new(-1_195_244.2, 6_778_566.7, 1000.0);
    let sun = Vector3::new(1.2e11, -0.8e11, -0.3e11);
    let ell = Occulter::wgs84_ellipsoid(Vector3::z());

    let mut sink = 0.0;
    let n = allocations(|| {
        for k in 0..100 {
            let dy = decimal_year(epoch) + k as f64 * 0.01;
            sink += igrf.b_itrf_t(dy, &r).norm();
            sink += igrf.b_gcrf_t(dy, &r, &rot).norm();
            sink += igrf
                .b_ned_geodetic_t(dy, 0.5, 1.0, 5e5, &Ellipsoid::WGS84)
                .norm();
            sink += igrf.b_gcrf_at(epoch, &r, &rot).norm();
            sink += sunlit_fraction(&r, &sun, &Occulter::WGS84_SPHERE);
            sink += sunlit_fraction(&-r, &sun, &ell);
            let t = dist.torques(&TorqueInputs {
                rho_kgm3: 3e-13,
                v_rel_s_mps: Vector3::new(5200.0, -4100.0, 3300.0),
                sun_s_m: sun - r,
                sunlit_fraction: 1.0,
                b_s_t: Vector3::new(1.7e-5, -2.2e-5, 3.1e-5),
                r_a_m: r,
            });
            sink += t.total_a_nm.norm();
            for f in [&forces_p, &forces_c] {
                let a = f.accelerations(&SurfaceForceInputs {
                    rho_kgm3: 3e-13,
                    v_rel_gcrf_mps: Vector3::new(971.7, 171.3, 7545.6),
                    r_sat_gcrf_m: r,
                    r_sun_gcrf_m: sun,
                    sunlit_fraction: 0.5,
                    q_s_i: UnitQuaternion::identity(),
                    mass_kg: 3.5,
                });
                sink += a.drag_gcrf_mps2.norm() + a.srp_gcrf_mps2.norm();
            }
        }
    });
    assert!(sink.is_finite());
    // The counter itself works (so a zero above is meaningful).
    assert!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))) >= 1);
    assert_eq!(n, 0, "{n} allocations in the step-thread calls");
}
