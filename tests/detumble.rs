//! The in-process closed loop on PicSat (paper §6): B-dot (eq. 14) on the magnetometer output,
//! commanding the magnetorquers with the MTQ relax-time duty cycle, detumbles the spacecraft
//! from the 1.78 deg/s tip-off towards the star tracker's 0.2 deg/s limit, with the full
//! environment and disturbances (IGRF, PicSat's identified residual dipole, gravity gradient,
//! drag, SRP) and the devices' noise, lag, remanence and MTQ → magnetometer interference.

mod common;

use adcs_hil::config::{self, Config};
use adcs_hil::simulation::Simulation;
use adcs_hil::unit::{ControllerMode, DetumblePhase};
use common::check::Worst;
use std::path::Path;

const PICSAT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");

fn picsat() -> Config {
    config::load(Path::new(PICSAT)).unwrap().config
}

fn sim(c: &Config, mode: ControllerMode, duration_s: f64) -> Simulation {
    Simulation::new(
        c,
        Path::new(PICSAT).parent().unwrap(),
        duration_s,
        Some(mode),
    )
    .unwrap()
}

/// Kinetic energy of the body, J.
fn energy(s: &Simulation) -> f64 {
    s.plant().body().kinetic_energy_j(s.plant().attitude())
}

#[test]
fn bdot_detumbles_picsat_from_the_tipoff() {
    let c = picsat();
    let secs = 3600.0;
    let mut on = sim(&c, ControllerMode::Bdot, secs);
    let mut off = sim(&c, ControllerMode::None, secs);
    let (e0, w0) = (energy(&on), on.rate_radps().to_degrees());
    assert!((w0 - 1.78).abs() < 1e-9);
    let steps = (secs / c.integration.attitude_step_s).round() as usize;
    let mut first_below = [None::<f64>; 3];
    let limits = [1.0, 0.5, 0.2];
    let (mut tail_on, mut tail_off, mut n_tail) = (0.0, 0.0, 0);
    println!("   t [s]   |ω| B-dot   |ω| idle   [deg/s]");
    for k in 0..steps {
        on.step().unwrap();
        off.step().unwrap();
        let (t, w_on, w_off) = (
            on.time().as_seconds(),
            on.rate_radps().to_degrees(),
            off.rate_radps().to_degrees(),
        );
        for (f, l) in first_below.iter_mut().zip(limits) {
            if f.is_none() && w_on < l {
                *f = Some(t);
            }
        }
        if k >= steps - 3000 {
            tail_on += w_on;
            tail_off += w_off;
            n_tail += 1;
        }
        if (k + 1) % 3000 == 0 {
            println!("{t:8.0} {w_on:11.3} {w_off:10.3}");
        }
    }
    let (tail_on, tail_off) = (tail_on / n_tail as f64, tail_off / n_tail as f64);
    for (l, f) in limits.iter().zip(first_below) {
        println!("first below {l} deg/s: {f:?} s");
    }
    println!(
        "mean |ω| over the last 300 s: B-dot {tail_on:.3}, idle {tail_off:.3} deg/s; \
         energy {:.1} % of the tip-off's",
        100.0 * energy(&on) / e0
    );
    // The rate falls by more than a factor 3.5 within the hour; idle, the disturbances alone
    // barely change it.
    assert!(tail_on < 0.5, "B-dot: {tail_on} deg/s");
    assert!(tail_off > 1.5, "idle: {tail_off} deg/s");
    assert!(
        first_below[1].is_some_and(|t| t < 2400.0),
        "{first_below:?}"
    );
    assert!(energy(&on) < 0.1 * e0);
    // The controller commanded the torquers and never missed a magnetometer frame.
    assert_eq!(on.detumble().unwrap().missed_samples, 0);
    assert!(on.plant().rejected_steps() == 0 && off.plant().rejected_steps() == 0);
}

#[test]
fn torquers_are_off_when_the_magnetometer_is_read() {
    let c = picsat();
    let mut s = sim(&c, ControllerMode::Bdot, 60.0);
    let relax_ns = (c.unit.detumble.mtq_relax_time_s * 1e9).round() as i64;
    let period_ns = (c.unit.detumble.control_period_s * 1e9).round() as i64;
    let r_m_a = *s.devices().magnetometer.r_m_a();
    let mut read_err = Worst::new("magnetometer error in the read frames (T)");
    let mut on_err = Worst::new("magnetometer error while actuating (T)");
    let (mut actuated, mut relaxing, mut read) = (0, 0, 0);
    for _ in 0..600 {
        let b_true_m = r_m_a * s.plant().ambient().unwrap().b_a_t;
        let d = *s.step().unwrap();
        let in_cycle = d.t.as_ns() % period_ns;
        let err = (d.magnetometer.value.b_m_t - b_true_m).norm();
        if in_cycle < relax_ns {
            relaxing += 1;
            assert_eq!(
                d.mtq_cmd_am2, [0.0; 3],
                "torquers commanded off while relaxing"
            );
        }
        if in_cycle == relax_ns && d.magnetometer.fresh {
            // the frame B-dot reads: coils decayed for the relax time
            read += 1;
            read_err.push(err);
            assert_eq!(s.detumble().unwrap().phase(), DetumblePhase::Actuate);
        } else if d.magnetometer.fresh && in_cycle > relax_ns + 100_000_000 {
            on_err.push(err);
            actuated += usize::from(d.mtq_cmd_am2.iter().any(|m| m.abs() > 0.05));
        }
    }
    let (read_err, on_err) = (read_err.finite_max(), on_err.finite_max());
    println!(
        "magnetometer error: {read} read frames {read_err:.2e} T, while actuating {on_err:.2e} T"
    );
    assert!(actuated > 100);
    // One control cycle per second over 60 s: the read frame (fresh at exactly the end of
    // the relax time) and the relaxing steps are seen in (nearly) every cycle, so the checks
    // on them did not pass vacuously.
    let cycles = 600.0 * c.integration.attitude_step_s / c.unit.detumble.control_period_s;
    assert!(
        read as f64 >= cycles - 1.0,
        "{read} read frames in {cycles} cycles"
    );
    assert!(
        relaxing as f64 >= cycles - 1.0,
        "{relaxing} relaxing steps in {cycles} cycles"
    );
    // left: core remanence (1 mA·m²) and e^-5 of the coil field, times the 2e-4 T/(A·m²) coupling
    assert!(
        read_err < 1.5e-6,
        "the relax time keeps the read frames clean: {read_err}"
    );
    assert!(
        on_err > 5e-6,
        "the torquers corrupt the magnetometer while on: {on_err}"
    );
}
