//! Plant benchmarks: one attitude step, one orbit step with EGM2008 70×70, and one full orbit
//! of 70×70 + Sun/Moon at 10 s with the attitude at 0.1 s (target < 0.3 s on the 2-core box).

use adcs_hil::config::{Config, ForcesConfig};
use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::scenario;
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use std::hint::black_box;
use std::path::Path;

fn attitude_step(c: &mut Criterion) {
    let cfg = Config::default();
    let (_, plant) = scenario::build_plant(&cfg, Path::new(".")).unwrap();
    let body = plant.body().clone();
    let mut s = *plant.attitude();
    let inputs = AttitudeInputs::default();
    c.bench_function("attitude RK4 step (3 wheels)", |b| {
        b.iter(|| {
            body.step(&mut s, black_box(&inputs), 0.1);
            black_box(&s);
        })
    });
}

fn orbit_step(c: &mut Criterion) {
    let cfg = Config::default();
    let epoch = cfg.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let state = scenario::initial_orbit(&cfg, epoch, &earth).unwrap();
    let forces = ForcesConfig {
        sun: false,
        moon: false,
        ..ForcesConfig::default()
    };
    let accels = scenario::accelerations(&forces, Path::new(".")).unwrap();
    let mut p = scenario::propagator(epoch, state, 10.0, accels, earth, 3.5).unwrap();
    c.bench_function("orbit DOP853 step, EGM2008 70x70 (12 evaluations)", |b| {
        b.iter(|| black_box(p.step()))
    });
    let g = scenario::gravity_field(&ForcesConfig::default(), Path::new(".")).unwrap();
    let r = nalgebra::Vector3::new(4797140.643, 845865.326, 4840901.799);
    c.bench_function("EGM2008 70x70 acceleration (one evaluation)", |b| {
        b.iter(|| black_box(g.accel_itrf_mps2(black_box(&r))))
    });
}

fn full_orbit(c: &mut Criterion) {
    let cfg = Config::default(); // 70x70 + Sun + Moon, orbit 10 s, attitude 0.1 s, one orbit
    let n = (cfg.scenario.duration_s / cfg.integration.attitude_step_s).round() as usize;
    let inputs = AttitudeInputs::default();
    let mut g = c.benchmark_group("full orbit");
    g.sample_size(10);
    g.bench_function(
        "one orbit: 70x70 + Sun/Moon at 10 s, attitude at 0.1 s",
        |b| {
            b.iter_batched(
                || scenario::build_plant(&cfg, Path::new(".")).unwrap().1,
                |mut plant| {
                    for _ in 0..n {
                        plant.step(&inputs);
                    }
                    black_box(plant.truth())
                },
                BatchSize::PerIteration,
            )
        },
    );
    g.finish();
}

criterion_group!(benches, attitude_step, orbit_step, full_orbit);
criterion_main!(benches);
