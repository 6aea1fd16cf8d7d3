//! The unit's Target pointing mode driven over UDP in lockstep by a test OBC that sends only
//! `ModeTargetPointing` (and polls `GetTargetPointingStatus`), as an OBC flies a real
//! iADCS-100 (paper §3, §6):
//! - after the star tracker's acquisition the unit holds the payload boresight on β Pictoris
//!   within 30″ rms whenever it reports `Holding`, over one orbit, measured on the truth
//!   (`truth.csv`: the attitude in S and the boresight in GCRF) against the star's *apparent*
//!   direction (proper motion, the Sun's light deflection, aberration by the Earth's
//!   barycentric and the spacecraft's orbital velocity: `adcs_hil::env::aberration`, checked
//!   against astropy). From PicSat's 505 km SSO the Earth hides β Pictoris (76° from the orbit
//!   normal) from the tracker, which looks along the payload, for ~43 % of every orbit: there
//!   the unit propagates on the gyro alone, and the gyro's bias instability lets the attitude
//!   drift by degrees before the tracker sees the sky again (the payload cannot see the star
//!   then either). The test prints the whole-orbit figure beside the held one;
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
use common::check::Worst;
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
    // convergence, the slew; the Earth hides the star for part of each orbit), polled every
    // 10 s; at most 100 min.
    let mut t_hold = None;
    for _ in 0..600 {
        let t_ns = obc.step(100);
        let s = target_status(&mut obc);
        if s.state == PointingState::Holding {
            t_hold = Some(t_ns as f64 * 1e-9);
            break;
        }
    }
    let t_hold = t_hold.expect("the unit never held the target in 100 min");
    // The control port's `GetAdcs` says the same as the unit's own telemetry (same step).
    let (r, _) = obc.control(iadcs_protocol::sim::Command::GetAdcs);
    let iadcs_protocol::sim::Response::GetAdcs(a) = r else {
        panic!("GetAdcs: {r:?}");
    };
    let s = target_status(&mut obc);
    assert_eq!(a.mode, OperationMode::TargetPointing as u8);
    assert_eq!(a.pointing_error_rad, s.error_rad);
    assert!(a.pointing_error_rad > 0.0, "{a:?}");
    // Then one orbit, polled every 10 s, the target re-commanded every 10 min (the annual
    // aberration's drift). An interval counts as held when the unit reported Holding at both
    // of its ends.
    let mut worst_est = Worst::new("the unit's error estimate while Holding, rad");
    let mut held: Vec<(f64, f64)> = Vec::new();
    let (mut prev_t, mut prev_hold) = (t_hold, true);
    let n = (ORBIT_S / 10.0).ceil() as u32;
    for k in 1..=n {
        let t_ns = obc.step(100);
        let t_s = t_ns as f64 * 1e-9;
        if k % 60 == 0 {
            obc.unit(pointing(&target_q(&c, t_s)));
        }
        let s = target_status(&mut obc);
        let hold = s.state == PointingState::Holding;
        if hold {
            worst_est.push(f64::from(s.error_rad));
            if prev_hold {
                held.push((prev_t, t_s));
            }
        }
        (prev_t, prev_hold) = (t_s, hold);
    }
    let held_s: f64 = held.iter().map(|(a, b)| b - a).sum();
    let st = standard(&mut obc);
    assert_eq!(
        st.status & status::MODE_MASK,
        OperationMode::TargetPointing as u32
    );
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
    let (mut sum2, mut worst) = (0.0, Worst::new("held boresight error, arcsec"));
    let (mut sum2_all, mut n_all) = (0.0, 0usize);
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
        sum2_all += e * e;
        n_all += 1;
        if !held.iter().any(|(a, b)| *a <= t[i] && t[i] <= *b) {
            continue;
        }
        sum2 += e * e;
        worst.push(e);
    }
    let (n_rows, worst) = (worst.count(), worst.finite_max());
    assert!(
        n_all as f64 >= ORBIT_S - 2.0,
        "{n_all} truth rows in the orbit"
    );
    let rms = (sum2 / n_rows as f64).sqrt();
    let rms_all = (sum2_all / n_all as f64).sqrt();
    println!(
        "target pointing: held from t = {t_hold:.0} s; over the next orbit the unit held for \
         {held_s:.0} s ({n_rows} rows): rms {rms:.1}\", max {worst:.1}\" (its own estimate \
         peaked at {:.1}\"); the whole orbit, Earth occultation included: rms {rms_all:.0}\"",
        worst_est.finite_max().to_degrees() * 3600.0
    );
    // The tracker sees β Pic for ~57 % of the orbit; the unit holds for most of it.
    assert!(held_s > 0.4 * ORBIT_S, "held for {held_s} s only");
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
