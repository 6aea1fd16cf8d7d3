//! The unit's Target pointing mode driven over UDP in lockstep by a test OBC that sends only
//! `ModeTargetPointing` (and polls `GetTargetPointingStatus`), as an OBC flies a real
//! iADCS-100 (paper §3, §6):
//! - after the star tracker's acquisition the unit holds the payload boresight on β Pictoris
//!   within 30″ rms over one orbit, measured on the truth (`truth.csv`: the attitude in S and
//!   the boresight in GCRF) against the star's *apparent* direction (proper motion, the Sun's
//!   light deflection, aberration by the Earth's barycentric and the spacecraft's orbital
//!   velocity: `adcs_hil::env::aberration`, checked against astropy);
//! - with the star tracker's lost-in-space fault (PicSat's in-flight failure, paper §3.4)
//!   target pointing never engages: the status register's bit 13, the control error register
//!   and `GetTargetPointingStatus.state` say why, and the wheels stay still.
//!
//! The OBC commands the geocentric apparent direction (annual aberration, which it can compute
//! from the date alone); the orbital aberration it leaves out (≤ 5.2″ here) is part of the
//! error measured.

mod common;

use adcs_hil::config;
use adcs_hil::env::aberration;
use common::daemon::{config as write_config, scratch, Daemon, Obc};
use iadcs_protocol::unit::{Command as C, Response as R, *};
use nalgebra::{UnitQuaternion, Vector3};

/// After detumbling (paper §6): a slow residual rate, so that the tracker can acquire.
const AFTER_DETUMBLE: &str = "
[attitude]
tipoff_rate_degps = 0.05
[output]
truth_step_s = 1.0
devices_step_s = 10.0
";

fn target_status(obc: &mut Obc) -> TargetPointingStatus {
    match obc.unit(C::GetTargetPointingStatus) {
        R::GetTargetPointingStatus(s) => s,
        r => panic!("{r:?}"),
    }
}

fn standard(obc: &mut Obc) -> StandardTm {
    match obc.unit(C::GetStandardTm) {
        R::GetStandardTm(s) => s,
        r => panic!("{r:?}"),
    }
}

fn wire(q: &UnitQuaternion<f64>) -> [f32; 4] {
    [q.w as f32, q.i as f32, q.j as f32, q.k as f32]
}

/// The target attitude: the boresight (S) on the star's geocentric apparent direction.
fn target_q(c: &config::Config, t_s: f64) -> UnitQuaternion<f64> {
    let epoch = c.scenario.epoch().unwrap() + hifitime::Duration::from_seconds(t_s);
    let d = aberration::apparent_star_gcrf(
        &c.payload.target(),
        epoch,
        Vector3::zeros(),
        Vector3::zeros(),
    );
    UnitQuaternion::rotation_between(&d, &c.payload.boresight_s()).unwrap()
}

fn pointing(q: &UnitQuaternion<f64>) -> C {
    C::ModeTargetPointing(TargetPointing {
        start: StartStop::Start,
        start_ms: 0,
        stop_ms: 0,
        q_start_i: wire(q),
        q_stop_i: wire(q),
    })
}

const ORBIT_S: f64 = 5683.0;

#[test]
fn target_pointing_holds_beta_pictoris_within_30_arcsec_rms_over_an_orbit() {
    let dir = scratch("target");
    let cfg = write_config(
        &dir,
        &format!("{AFTER_DETUMBLE}\n[scenario]\nduration_s = 14000.0\n"),
    );
    let c = config::load(&cfg).unwrap().config;
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(1);
    let q = target_q(&c, 0.0);
    assert_eq!(obc.unit(pointing(&q)), R::Ack(Op::ModeTargetPointing.id()));
    // Until the unit holds the target (the tracker's acquisition, the estimator's
    // convergence, the slew), polled every 10 s; at most 40 min.
    let mut t_hold = None;
    for _ in 0..240 {
        let t_ns = obc.step(100);
        let s = target_status(&mut obc);
        if s.state == PointingState::Holding {
            t_hold = Some(t_ns as f64 * 1e-9);
            break;
        }
    }
    let t_hold = t_hold.expect("the unit never held the target in 40 min");
    // Then one orbit, the target re-commanded every 10 min (the annual aberration's drift).
    let mut worst_est = 0.0f64;
    let n = (ORBIT_S / 600.0).ceil() as u32;
    for _ in 0..n {
        let t_ns = obc.step(6000);
        obc.unit(pointing(&target_q(&c, t_ns as f64 * 1e-9)));
        let s = target_status(&mut obc);
        assert_eq!(s.state, PointingState::Holding);
        let e = f64::from(s.error_rad);
        assert!(e.is_finite());
        if e > worst_est {
            worst_est = e;
        }
    }
    let st = standard(&mut obc);
    assert_ne!(st.control_status & control_status::POINTING, 0);
    assert_eq!(st.status & status::WAITING_FOR_ST, 0);
    obc.stop();
    assert!(d.wait().1.success());

    // The truth: boresight (GCRF) against the apparent direction seen from the spacecraft.
    let rows = common::csv::Table::read_path_unchecked(&dir.join("run/truth.csv"));
    let t = rows.column("t_s");
    let col = |k: &str| rows.column(k);
    let (x, y, z) = (col("x_m"), col("y_m"), col("z_m"));
    let (vx, vy, vz) = (col("vx_mps"), col("vy_mps"), col("vz_mps"));
    let (bx, by, bz) = (col("bore_x"), col("bore_y"), col("bore_z"));
    let epoch0 = c.scenario.epoch().unwrap();
    let star = c.payload.target();
    let (mut sum2, mut n_rows, mut worst) = (0.0, 0usize, 0.0f64);
    for i in 0..t.len() {
        if t[i] < t_hold || t[i] > t_hold + ORBIT_S {
            continue;
        }
        let epoch = epoch0 + hifitime::Duration::from_seconds(t[i]);
        let dir = aberration::apparent_star_gcrf(
            &star,
            epoch,
            Vector3::new(x[i], y[i], z[i]),
            Vector3::new(vx[i], vy[i], vz[i]),
        );
        let bore = Vector3::new(bx[i], by[i], bz[i]);
        let e = bore.angle(&dir).to_degrees() * 3600.0;
        assert!(e.is_finite(), "row {i}: error {e}");
        sum2 += e * e;
        n_rows += 1;
        if e > worst {
            worst = e;
        }
    }
    assert!(
        n_rows as f64 >= ORBIT_S - 2.0,
        "{n_rows} truth rows in the orbit"
    );
    let rms = (sum2 / n_rows as f64).sqrt();
    println!(
        "target pointing: held from t = {t_hold:.0} s; over the next orbit ({n_rows} rows): \
         rms {rms:.1}\", max {worst:.1}\" (the unit's own estimate peaked at {:.1}\")",
        worst_est.to_degrees() * 3600.0
    );
    assert!(rms < 30.0, "rms {rms}\"");
}

#[test]
fn with_the_lost_in_space_fault_target_pointing_never_engages_and_says_why() {
    let dir = scratch("lis");
    let cfg = write_config(
        &dir,
        &format!(
            "{AFTER_DETUMBLE}
[scenario]
duration_s = 1000.0
[[devices.faults]]
device = \"star_tracker\"
at_s = 0.0
fault = {{ kind = \"st_never_acquires\" }}
"
        ),
    );
    let c = config::load(&cfg).unwrap().config;
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(1);
    let q = target_q(&c, 0.0);
    assert_eq!(obc.unit(pointing(&q)), R::Ack(Op::ModeTargetPointing.id()));
    // Ten minutes: far beyond the tracker's 10 s acquisition.
    for _ in 0..60 {
        obc.step(100);
        let s = target_status(&mut obc);
        assert_eq!(s.state, PointingState::WaitingForStarTracker);
        assert_eq!(s.error_rad, 0.0);
        let st = standard(&mut obc);
        assert_eq!(
            st.status & status::MODE_MASK,
            OperationMode::TargetPointing as u32
        );
        assert_ne!(st.status & status::WAITING_FOR_ST, 0, "status bit 13");
        assert_eq!(st.status & status::ST_VALID, 0);
        assert_ne!(st.control_error & control_error::NO_ST_SOLUTION, 0);
        assert_eq!(st.control_status & control_status::POINTING, 0);
    }
    // The wheels were never driven.
    let R::GetSpeedAllRws(w) = obc.unit(C::GetSpeedAllRws) else {
        panic!()
    };
    assert_eq!(w.rpm, [0; 3]);
    obc.stop();
    assert!(d.wait().1.success());
}
