//! The whole simulation step (`Simulation::step`): the full-model plant step (orbit share
//! amortised) plus every device sampling and stepping and the in-process B-dot, at the PicSat
//! defaults. Compare with `plant`'s "full-model plant step" for the devices' share.

use adcs_hil::config::Config;
use adcs_hil::simulation::Simulation;
use adcs_hil::unit::ControllerMode;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn simulation_step(c: &mut Criterion) {
    let cfg = Config::default();
    let mut sim = Simulation::new(&cfg, Path::new("."), 86_400.0, Some(ControllerMode::Bdot))
        .expect("PicSat defaults");
    c.bench_function("simulation step (plant + devices + B-dot, 0.1 s)", |b| {
        b.iter(|| sim.step().map(|s| s.mtq.torque_a_nm.x).unwrap_or(f64::NAN))
    });
}

criterion_group!(benches, simulation_step);
criterion_main!(benches);
