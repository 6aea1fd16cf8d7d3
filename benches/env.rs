//! Cost of one call of each environment / disturbance model (issue 3 "Benchmarks").

use std::hint::black_box;

use adcs_hil::dynamics::disturbances::{DisturbanceModel, DisturbancesConfig, TorqueInputs};
use adcs_hil::dynamics::surfaces::{SolarPressure, SurfaceModel};
use adcs_hil::env::eclipse::{sunlit_fraction, Occulter};
use adcs_hil::env::magnetic::{Ellipsoid, Igrf};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

fn igrf(c: &mut Criterion) {
    let m13 = Igrf::igrf14();
    let m10 = Igrf::igrf14().with_degree(10).expect("degree 10");
    let r = Vector3::new(-1_195_244.2, 6_778_566.7, 1000.0);
    let rot = Rotation3::from_euler_angles(0.1, 0.2, 0.3);
    c.bench_function("igrf14 degree 13, ITRF", |b| {
        b.iter(|| m13.b_itrf_t(black_box(2018.06), black_box(&r)))
    });
    c.bench_function("igrf14 degree 13, GCRF", |b| {
        b.iter(|| m13.b_gcrf_t(black_box(2018.06), black_box(&r), black_box(&rot)))
    });
    c.bench_function("igrf14 degree 13, geodetic NED", |b| {
        b.iter(|| {
            m13.b_ned_geodetic_t(
                black_box(2018.06),
                black_box(0.7),
                black_box(1.9),
                black_box(505e3),
                &Ellipsoid::WGS84,
            )
        })
    });
    c.bench_function("igrf14 degree 10, ITRF", |b| {
        b.iter(|| m10.b_itrf_t(black_box(2018.06), black_box(&r)))
    });
}

fn eclipse(c: &mut Criterion) {
    let sun = Vector3::new(1.47e11, 0.0, 0.0);
    // A penumbra point of a 505 km orbit (the most expensive branch).
    let b = (6_378_137.0f64 / 6_883_137.0).asin();
    let u = std::f64::consts::PI - b;
    let r_pen = Vector3::new(u.cos(), u.sin(), 0.0) * 6_883_137.0;
    let ell = Occulter::wgs84_ellipsoid(Vector3::z());
    c.bench_function("eclipse sphere, penumbra", |bch| {
        bch.iter(|| sunlit_fraction(black_box(&r_pen), black_box(&sun), &Occulter::WGS84_SPHERE))
    });
    c.bench_function("eclipse WGS84 ellipsoid, penumbra", |bch| {
        bch.iter(|| sunlit_fraction(black_box(&r_pen), black_box(&sun), &ell))
    });
}

fn torques(c: &mut Criterion) {
    let model = DisturbanceModel::new(
        &DisturbancesConfig::default(),
        SurfaceModel::picsat(),
        SolarPressure::default(),
        Vector3::new(0.011, 0.043, 0.047),
        UnitQuaternion::from_euler_angles(0.1, 0.0, 0.3),
    )
    .expect("valid");
    let inp = TorqueInputs {
        rho_kgm3: 3e-13,
        v_rel_s_mps: Vector3::new(5200.0, -4100.0, 3300.0),
        sun_s_m: Vector3::new(0.7, 0.2, -0.5).normalize() * 1.47e11,
        sunlit_fraction: 1.0,
        b_s_t: Vector3::new(1.7e-5, -2.2e-5, 3.1e-5),
        r_a_m: Vector3::new(2.0e6, -5.1e6, 4.0e6),
    };
    c.bench_function("disturbance torque sum (4 terms, 6 panels)", |b| {
        b.iter(|| model.torques(black_box(&inp)))
    });
}

criterion_group!(benches, igrf, eclipse, torques);
criterion_main!(benches);
