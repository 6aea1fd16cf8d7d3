//! A synthetic flight record for `adcs_hil::identify`, made by the project's own simulator
//! (`Simulation`) with known truth: PicSat's identified m_mag and K_dst (paper §5.1.3), the
//! config's inertia, gyro biases of ~1e-3 rad/s, the noisier Z gyro (`hil-config/picsat.toml`),
//! 1 Hz gyro data (paper Fig. 6) in open-loop stretches separated by unrecorded gaps, then
//! detumbling stretches (the unit's B-dot, eq. 14). Also used by `benches/identify.rs`.
//!
//! Changes to the PicSat defaults, each for a reason:
//! - gyro 1 sampled at 1 s (the paper's data are ~1 Hz);
//! - the torquer rods' remanence off (it would add to m_mag outside the K_dst of eq. 13);
//! - the star tracker's rate limit raised to 0.5 rad/s, so that it tracks the tumble (the
//!   attitude feeds the drag, SRP and gravity-gradient terms) outside its exclusion zones;
//! - the gyro as the paper's eq. 5 models it, a constant bias plus white noise, unless
//!   `Layout::gauss_markov`: the config's bias instability (10 deg/h, an assumed MEMS figure) is
//!   off. The paper's eq. 12 sums (~7e-3 rad/s per 100 s on X/Y, §5.1.1) are what the config's
//!   angle random walk alone gives at 1 Hz (0.8 × 8.7e-5 rad/s × 100); the Gauss-Markov bias
//!   doubles them (1.3e-2 measured);
//! - `noise_factor` scales the gyro's angle random walk and the star tracker's noise.

use adcs_hil::config::Config;
use adcs_hil::frames::quat_to_wire;
use adcs_hil::identify::telemetry::{Columns, Mounts, Telemetry};
use adcs_hil::simulation::Simulation;
use adcs_hil::unit::firmware::Window;
use adcs_hil::unit::ControllerMode;
use nalgebra::{Matrix3, Vector3};
use std::fmt::Write;
use std::path::Path;

/// The record's layout.
#[derive(Debug, Clone)]
pub struct Layout {
    pub seed: u64,
    pub noise_factor: f64,
    /// Keep the config's Gauss-Markov gyro bias (bias instability); false: the paper's eq. 5
    /// gyro, a constant bias plus white noise (see [`config`]).
    pub gauss_markov: bool,
    /// Open-loop stretch lengths, s.
    pub open_s: Vec<f64>,
    /// Detumbling stretch lengths, s (detumbling starts after the open-loop stretches).
    pub detumble_s: Vec<f64>,
    /// Unrecorded time between stretches, s.
    pub gap_s: f64,
    /// The same between detumbling stretches, s: short, because the unit's Detumbling mode
    /// leaves the star tracker unused, so each stretch's initial attitude is the one carried on
    /// the gyro from the last fix (`identify::disturbance::attitudes`).
    pub detumble_gap_s: f64,
}

impl Layout {
    /// The paper's 10 open-loop stretches (§5.1) and three detumbling ones (§6.1).
    pub fn paper(seed: u64) -> Self {
        Layout {
            seed,
            noise_factor: 1.0,
            gauss_markov: false,
            open_s: vec![
                290.0, 680.0, 570.0, 300.0, 770.0, 600.0, 690.0, 750.0, 720.0, 620.0,
            ],
            detumble_s: vec![400.0, 500.0, 400.0],
            gap_s: 60.0,
            detumble_gap_s: 3.0,
        }
    }
}

/// The truth of the record.
#[derive(Debug, Clone)]
pub struct Truth {
    pub inertia_s_kgm2: Matrix3<f64>,
    pub bias_s_radps: Vector3<f64>,
    pub m_mag_s_am2: Vector3<f64>,
    pub k_dst: Vector3<f64>,
    pub k_det: f64,
}

/// Gyro biases of the record, rad/s (sensor = S): ~1e-3 (paper §5.1.1).
pub const BIAS_RADPS: [f64; 3] = [1.2e-3, -0.9e-3, 1.1e-3];

/// The scenario config of the record.
pub fn config(l: &Layout) -> Config {
    let mut c = Config::default();
    c.scenario.seed = l.seed;
    c.controller.mode = ControllerMode::None;
    let g = &mut c.devices.gyro1;
    g.sample_period_s = 1.0;
    g.initial_bias_radps = BIAS_RADPS;
    if !l.gauss_markov {
        g.bias_instability_radps = [0.0; 3];
    }
    for a in g.arw_rad_per_sqrt_s.iter_mut() {
        *a *= l.noise_factor;
    }
    let st = &mut c.devices.star_tracker;
    st.max_rate_radps = 0.5;
    st.cross_boresight_sigma_rad *= l.noise_factor;
    st.about_boresight_sigma_rad *= l.noise_factor;
    for r in [
        &mut c.devices.mtq_x,
        &mut c.devices.mtq_y,
        &mut c.devices.mtq_z,
    ] {
        r.residual_dipole_am2 = 0.0;
    }
    c
}

pub fn truth(c: &Config) -> Truth {
    Truth {
        inertia_s_kgm2: c.spacecraft.inertia_s(),
        bias_s_radps: Vector3::from(c.devices.gyro1.initial_bias_radps),
        m_mag_s_am2: Vector3::from(c.disturbances.m_mag_s_am2),
        k_dst: Vector3::from(c.disturbances.k_dst),
        k_det: c.unit.detumble.bdot_gain_am2s_per_t[0],
    }
}

/// The columns of [`record`]'s CSV.
pub fn columns() -> Columns {
    let mut c = Columns::default();
    for spec in [
        "time=t_s",
        "gyro_x=gx",
        "gyro_y=gy",
        "gyro_z=gz",
        "gyro_valid=g_valid",
        "gyro_fresh=",
        "mag_x=bx",
        "mag_y=by",
        "mag_z=bz",
        "mag_valid=b_valid",
        "mag_time=b_t",
        "st_q0=q0",
        "st_q1=q1",
        "st_q2=q2",
        "st_q3=q3",
        "st_valid=q_valid",
        "st_time=q_t",
        "mtq_x=mx",
        "mtq_y=my",
        "mtq_z=mz",
        "rw_x=wx",
        "rw_y=wy",
        "rw_z=wz",
        "mode=mode",
    ] {
        c.set(spec).expect("a column spec");
    }
    c
}

/// Flies the layout and returns the CSV (one row per fresh gyro sample inside a stretch).
pub fn record(l: &Layout, c: &Config) -> String {
    let mut windows = Vec::new();
    let mut t = 1.0;
    for d in &l.open_s {
        windows.push((t, t + d, false));
        t += d + l.gap_s;
    }
    let t_det = t;
    for d in &l.detumble_s {
        windows.push((t, t + d, true));
        t += d + l.detumble_gap_s;
    }
    let end = t + 2.0;
    let mut sim = Simulation::new(c, Path::new("."), end, Some(ControllerMode::None))
        .expect("the synthetic scenario builds");
    let mut out = String::from(
        "t_s,gx,gy,gz,g_valid,bx,by,bz,b_valid,b_t,q0,q1,q2,q3,q_valid,q_t,mx,my,mz,wx,wy,wz,mode\n",
    );
    let mut detumbling = false;
    while sim.time().as_seconds() < end - 1.0 {
        let now = sim.time().as_seconds();
        if !detumbling && now >= t_det - l.gap_s / 2.0 {
            sim.unit_mut()
                .start_detumbling(Window::NOW)
                .expect("Idle accepts Detumbling");
            detumbling = true;
        }
        let s = *sim.step().expect("the synthetic run steps");
        let tm = s.gyro1.t_meas.as_seconds();
        if !(s.gyro1.fresh && windows.iter().any(|(a, b, _)| tm >= *a && tm < *b)) {
            continue;
        }
        let g = s.gyro1.value.omega_g_radps;
        let b = s.magnetometer.value.b_m_t;
        let q = quat_to_wire(&s.star_tracker.value.q_st_i);
        let mode = format!("{:?}", sim.unit().mode()).to_lowercase();
        let _ = writeln!(
            out,
            "{tm},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{mode}",
            g.x,
            g.y,
            g.z,
            u8::from(s.gyro1.valid),
            b.x,
            b.y,
            b.z,
            u8::from(s.magnetometer.valid),
            s.magnetometer.t_meas.as_seconds(),
            q[0],
            q[1],
            q[2],
            q[3],
            u8::from(s.star_tracker.valid),
            s.star_tracker.t_meas.as_seconds(),
            s.mtq.rods[0].end_am2,
            s.mtq.rods[1].end_am2,
            s.mtq.rods[2].end_am2,
            s.wheels[0].speed_meas_radps,
            s.wheels[1].speed_meas_radps,
            s.wheels[2].speed_meas_radps,
        );
    }
    out
}

/// The synthetic record `csv` of config `c` read as `identify` reads a CSV (its columns, the
/// config's sensor mounts).
pub fn telemetry(csv: &str, c: &Config) -> Telemetry {
    Telemetry::parse(
        csv,
        "synthetic.csv",
        &columns(),
        true,
        &Mounts::from_config(c),
    )
    .expect("the synthetic CSV parses")
}
