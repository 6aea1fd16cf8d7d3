//! Plant benchmarks: one attitude step, one orbit step with EGM2008 70×70, one full orbit of
//! 70×70 + Sun/Moon at 10 s with the attitude at 0.1 s and no environment (target < 0.3 s on
//! the 2-core box), and the same orbit with the full PicSat model: panel drag (NRLMSISE-00 in
//! every orbit stage) and SRP with eclipse in the orbit, and per attitude step the environment
//! sample (IGRF-13, eclipse, density cache, Sun/Moon) and the four disturbance torques in every
//! RK4 stage.

use adcs_hil::config::{Config, ForcesConfig};
use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::dynamics::plant::Plant;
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
        drag: false,
        srp: false,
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

/// The plant of the config with gravity and third bodies only and no environment attached:
/// orbit + attitude integration alone.
fn bare_plant(cfg: &Config) -> Plant<adcs_hil::dynamics::orbit::EarthContext> {
    let epoch = cfg.scenario.epoch().unwrap();
    let earth = scenario::earth_orientation(None).unwrap();
    let state = scenario::initial_orbit(cfg, epoch, &earth).unwrap();
    let accels = scenario::accelerations(&cfg.forces, Path::new(".")).unwrap();
    let orbit = scenario::propagator(epoch, state, 10.0, accels, earth, 3.5).unwrap();
    let sc = adcs_hil::dynamics::spacecraft::Spacecraft::from_config(&cfg.spacecraft, &cfg.devices)
        .unwrap();
    Plant::new(
        orbit,
        sc.rigid_body().unwrap(),
        scenario::initial_attitude(cfg),
        cfg.integration.attitude_step_s,
        sc.mass_kg,
    )
    .unwrap()
}

fn full_orbit(c: &mut Criterion) {
    let cfg = Config::default(); // orbit 10 s, attitude 0.1 s, one orbit
    let n = (cfg.scenario.duration_s / cfg.integration.attitude_step_s).round() as usize;
    let inputs = AttitudeInputs::default();
    let mut g = c.benchmark_group("full orbit");
    g.sample_size(10);
    g.bench_function(
        "one orbit: 70x70 + Sun/Moon at 10 s, attitude at 0.1 s",
        |b| {
            b.iter_batched(
                || bare_plant(&cfg),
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
    g.bench_function(
        "one orbit: full model (+ panel drag/SRP, env sample, 4 torques per RK4 stage)",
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

fn env_step(c: &mut Criterion) {
    // One attitude step of the full model (its share of the orbit step included on average).
    let cfg = Config::default();
    let (_, mut plant) = scenario::build_plant(&cfg, Path::new(".")).unwrap();
    let inputs = AttitudeInputs::default();
    c.bench_function("full-model plant step (0.1 s, amortised orbit)", |b| {
        b.iter(|| {
            plant.step(black_box(&inputs));
        })
    });
}

criterion_group!(benches, attitude_step, orbit_step, full_orbit, env_step);
criterion_main!(benches);
