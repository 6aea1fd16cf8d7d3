//! `adcs-hil simulate FILE --torque-budget`: the disturbance-torque budget of the scenario (the
//! paper's Figure 13 as a table, and the worst-case ‖I⁻¹ T_dst‖ of its section 5.1), over the
//! run duration (the PicSat scenario: one orbit) with the actuators idle.

use adcs_hil::config::LoadedConfig;
use adcs_hil::dynamics::torque_budget::{self, TERM_NAMES};
use adcs_hil::scenario;
use anyhow::{anyhow, Result};
use std::time::Instant;

/// Paper §5.1: ‖I⁻¹ T_dst,max‖ from datasheet values before identification.
const PAPER_WORST_ACCEL_RADPS2: f64 = 4.15e-5;

pub fn run(loaded: &LoadedConfig, duration_s: f64) -> Result<()> {
    let c = &loaded.config;
    let (_, mut plant) = scenario::build_loaded(loaded, duration_s)?;
    let started = Instant::now();
    let budget = torque_budget::run(&mut plant, duration_s)
        .ok_or_else(|| anyhow!("the plant has no environment model"))?
        .map_err(|f| anyhow!("the plant stopped: {f}"))?;
    let wall = started.elapsed().as_secs_f64();
    println!(
        "adcs-hil simulate --torque-budget: {} ({}), {:.1} s of wall time",
        c.scenario.name, loaded.file, wall
    );
    print!("{budget}");
    let (hi, lo) = budget.largest_and_smallest();
    println!(
        "  largest: {}; smallest: {} (paper Fig. 13: residual dipole largest, SRP smallest)",
        TERM_NAMES[hi], TERM_NAMES[lo]
    );
    println!(
        "  vs the paper's 4.15e-5 s⁻²: ×{:.2} (instantaneous), ×{:.2} (bound)",
        budget.total.max_accel_radps2 / PAPER_WORST_ACCEL_RADPS2,
        budget.bound_accel_radps2 / PAPER_WORST_ACCEL_RADPS2
    );
    Ok(())
}
