//! `adcs-hil simulate FILE [--out DIR]`: batch simulation of a scenario (orbit + attitude with
//! the configured tip-off, wheels and torquers idle), writing `DIR/truth.csv` and a summary.

use adcs_hil::dynamics::attitude::AttitudeInputs;
use adcs_hil::frames::quat_to_wire;
use adcs_hil::scenario;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Scenario TOML file.
    pub file: PathBuf,
    /// Output directory (created if needed).
    #[arg(long, default_value = "out")]
    pub out: PathBuf,
    /// Override the scenario duration, s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Print the disturbance-torque budget (RMS and max of each term, worst ‖I⁻¹T_dst‖) over
    /// the run instead of writing the truth CSV.
    #[arg(long)]
    pub torque_budget: bool,
}

pub fn run(a: Args) -> Result<()> {
    let loaded = adcs_hil::config::load(&a.file)?;
    let c = &loaded.config;
    let duration_s = a.duration.unwrap_or(c.scenario.duration_s);
    if !(duration_s.is_finite() && duration_s > 0.0) {
        anyhow::bail!("--duration must be > 0 s, got {duration_s}");
    }
    if a.torque_budget {
        return super::torque_budget::run(&loaded, duration_s);
    }
    let (sc, mut plant) = scenario::build_loaded(&loaded, duration_s)?;
    let n_wheels = sc.wheel_axes_a.len();
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let path = a.out.join("truth.csv");
    let file = std::fs::File::create(&path)
        .with_context(|| format!("cannot create {}", path.display()))?;
    let mut w = std::io::BufWriter::new(file);
    write!(
        w,
        "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,q0,q1,q2,q3,wx_radps,wy_radps,wz_radps"
    )?;
    for i in 0..n_wheels {
        write!(w, ",h{}_nms", i + 1)?;
    }
    writeln!(w)?;

    let dt_ns = plant.attitude_step_ns();
    let out_every = ((c.output.truth_step_s * 1e9).round() as i64 / dt_ns).max(1);
    let n_steps = ((duration_s * 1e9).round() as i64 + dt_ns - 1) / dt_ns;
    let body = plant.body().clone();
    let s0 = *plant.attitude();
    let (h0, e0) = (body.angular_momentum_i_nms(&s0), body.kinetic_energy_j(&s0));
    let (mut alt_min, mut alt_max) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut rows = 0u64;
    let inputs = AttitudeInputs::default(); // wheels and torquers idle
    let started = Instant::now();
    for k in 0..=n_steps {
        if k % out_every == 0 || k == n_steps {
            let t = plant.truth();
            let q = quat_to_wire(&t.q_a_i);
            write!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                t.t_ns as f64 * 1e-9,
                t.r_gcrf_m.x,
                t.r_gcrf_m.y,
                t.r_gcrf_m.z,
                t.v_gcrf_mps.x,
                t.v_gcrf_mps.y,
                t.v_gcrf_mps.z,
                q[0],
                q[1],
                q[2],
                q[3],
                t.omega_a_radps.x,
                t.omega_a_radps.y,
                t.omega_a_radps.z
            )?;
            for h in &t.h_wheels_nms[..n_wheels] {
                write!(w, ",{h}")?;
            }
            writeln!(w)?;
            rows += 1;
            let alt = t.r_gcrf_m.norm() - adcs_hil::config::WGS84_A_M;
            alt_min = alt_min.min(alt);
            alt_max = alt_max.max(alt);
        }
        if k < n_steps {
            plant.step(&inputs);
            if let Some(f) = plant.fault() {
                w.flush()?;
                anyhow::bail!("the plant stopped: {f}");
            }
        }
    }
    w.flush()?;
    let wall = started.elapsed().as_secs_f64();
    let s1 = *plant.attitude();
    let t = plant.truth();
    let sim_s = t.t_ns as f64 * 1e-9;
    println!("adcs-hil simulate: {} ({})", c.scenario.name, loaded.file);
    println!(
        "  epoch            {} UTC, simulated {sim_s} s",
        c.scenario.epoch_utc
    );
    println!(
        "  steps            {} attitude (RK4, {} s), {} orbit (DOP853, {} s)",
        n_steps,
        c.integration.attitude_step_s,
        plant.orbit().time_ns() / plant.orbit().step_ns(),
        c.integration.orbit_step_s
    );
    println!(
        "  wall time        {wall:.3} s ({:.0}× real time)",
        sim_s / wall.max(1e-9)
    );
    println!(
        "  altitude         {:.1} … {:.1} km (above the WGS84 equatorial radius)",
        alt_min / 1e3,
        alt_max / 1e3
    );
    println!(
        "  body rate        |ω| {:.4} → {:.4} deg/s",
        s0.omega_a_radps.norm().to_degrees(),
        s1.omega_a_radps.norm().to_degrees()
    );
    println!(
        "  conservation     |ΔH_eci|/|H| {:.2e}, ΔE/E {:.2e} (changed by the disturbance torques)",
        (body.angular_momentum_i_nms(&s1) - h0).norm() / h0.norm().max(f64::MIN_POSITIVE),
        (body.kinetic_energy_j(&s1) - e0).abs() / e0.max(f64::MIN_POSITIVE)
    );
    println!("  truth            {} ({rows} rows)", path.display());
    Ok(())
}
