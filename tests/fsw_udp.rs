//! The reference flight software (`adcs-fsw`, its library in this process: the code of the
//! binary) flies the daemon over UDP in lockstep, the unit in Measurement mode, from PicSat's
//! 1.78 deg/s tip-off (paper §6): B-dot detumble then rate damping on the wheels, the star
//! tracker's acquisition, target pointing at β Pictoris, a 60 s star-tracker dropout, three
//! orbits of pointing with momentum dumping. Everything is measured on the truth
//! (`truth.csv`, `devices.csv`), the pointing error against the star's apparent direction
//! (`adcs_hil::env::aberration`, checked against astropy). The test prints every figure.
//!
//! The tracker looks along the payload (+Z_S, ESTIMATE): from the 505 km SSO the Earth hides
//! β Pictoris from both for ~43 % of each orbit, where the flight software propagates on the
//! gyro alone and the attitude drifts by degrees (the gyro's 10 deg/h bias instability) until
//! the tracker sees the sky again. The 30″ requirement is checked while the tracker tracks;
//! the whole-orbit figure is printed beside it.

mod common;

use std::time::Duration;

use adcs_fsw::config::FswConfig;
use adcs_fsw::flight::{Flight, Mode};
use adcs_fsw::link::{Control, UdpLink};
use adcs_fsw::run::{RunOptions, Session};
use adcs_hil::config;
use adcs_hil::env::aberration;
use adcs_hil::record::whole_rows;
use common::check::Worst;
use common::daemon::{config as write_config, scratch, Daemon, Obc};
use iadcs_protocol::sim::{self, DeviceKind, FaultKind, FaultSpec};
use iadcs_protocol::unit::{status, Command as C, Response as R};
use nalgebra::Vector3;

const ORBIT_S: f64 = 5683.0;
/// The tracked stretches count from this long after each re-acquisition: the tracker's
/// return after an occultation finds the attitude degrees off, and the slew back (at the
/// 0.1 deg/s slew limit) and the filter's re-convergence take ~150 s.
const SETTLE_S: f64 = 300.0;
const DEG: f64 = std::f64::consts::PI / 180.0;
const ARCSEC: f64 = DEG / 3600.0;

fn st_valid(obc: &mut Obc) -> bool {
    match obc.unit(C::GetStandardTm) {
        R::GetStandardTm(s) => s.status & status::ST_VALID != 0,
        r => panic!("{r:?}"),
    }
}

#[test]
fn fsw_detumbles_acquires_points_rides_a_dropout_and_dumps_momentum_over_udp() {
    let (d, mut obc, mut link, mut control, mut flight) = lockstep(
        "fsw-udp",
        "[scenario]\nduration_s = 40000.0\n[output]\ntruth_step_s = 1.0\ndevices_step_s = 1.0\n",
        FswConfig::default(),
    );
    let c = config::load(std::path::Path::new(common::daemon::PICSAT))
        .unwrap()
        .config;
    let run = d.out.clone();
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut s = Session::start(&mut link, Some(&mut control)).unwrap();
    let mut fly = |s: &mut Session, f: &mut Flight, until: f64| {
        s.fly(f, &mut link, Some(&mut control), Some(until), &opts)
            .unwrap()
    };

    // Until pointing has converged (at most 4 h), in 10 min chunks.
    while flight.summary.converged_ms.is_none() {
        assert!(s.elapsed_s() < 14_400.0, "not converged in 4 h");
        let next = s.elapsed_s() + 600.0;
        fly(&mut s, &mut flight, next);
    }
    let sum = flight.summary.clone();
    let rel = |t: i64| (t - sum.start_ms) as f64 * 1e-3;
    let t_conv = rel(sum.converged_ms.unwrap());
    let t_acq = rel(sum.acquired_ms.expect("acquired before converging"));
    // One orbit of pointing.
    fly(&mut s, &mut flight, t_conv + ORBIT_S);
    assert_eq!(flight.mode(), Mode::Pointing);
    // A 60 s tracker dropout in the second orbit, 10 min into a stretch the tracker tracks.
    let mut tracked_since = None;
    let t_drop = loop {
        let t = s.elapsed_s();
        assert!(
            t < t_conv + 2.0 * ORBIT_S,
            "no 10 min of tracking in the second orbit"
        );
        if st_valid(&mut obc) {
            let since = *tracked_since.get_or_insert(t);
            if t - since >= 600.0 {
                break t;
            }
        } else {
            tracked_since = None;
        }
        fly(&mut s, &mut flight, t + 10.0);
    };
    inject(&mut obc, DeviceKind::StarTracker, FaultKind::Dropout, 60.0);
    fly(&mut s, &mut flight, t_conv + 3.0 * ORBIT_S);
    // Pointing all along: through each occultation and the dropout, on the gyro.
    assert_eq!(flight.mode(), Mode::Pointing);
    let late: Vec<_> = flight
        .summary
        .transitions
        .iter()
        .filter(|(t, ..)| rel(*t) > t_conv)
        .collect();
    assert!(late.is_empty(), "mode changes after convergence: {late:?}");
    let summary = adcs_fsw::run::summary_text(&flight);
    obc.stop();
    assert!(d.wait().1.success());

    // --- the truth
    let truth = common::csv::Table::read_path_unchecked(&run.join("truth.csv"));
    let dev = common::csv::Table::read_path_unchecked(&run.join("devices.csv"));
    let t = truth.column("t_s");
    let col = |k: &str| truth.column(k);
    let (wx, wy, wz) = (col("wx_radps"), col("wy_radps"), col("wz_radps"));
    let (x, y, z) = (col("x_m"), col("y_m"), col("z_m"));
    let (vx, vy, vz) = (col("vx_mps"), col("vy_mps"), col("vz_mps"));
    let (bx, by, bz) = (col("bore_x"), col("bore_y"), col("bore_z"));
    let h = [col("h1_nms"), col("h2_nms"), col("h3_nms")];
    let dt = dev.column("t_s");
    let dst = dev.column("st_valid");
    let dfresh = dev.column("st_fresh");
    assert!(
        t.len() as f64 >= t_conv + 3.0 * ORBIT_S - 2.0,
        "{} truth rows",
        t.len()
    );
    // The flight software's clock starts at the daemon's first step (t = 0.1 s).
    let t_sim = |t_fsw: f64| t_fsw + 0.1;

    // Detumble: the first time |ω| < 0.2 deg/s.
    let t_detumbled = (0..t.len())
        .find(|&i| Vector3::new(wx[i], wy[i], wz[i]).norm() < 0.2 * DEG)
        .map(|i| t[i])
        .expect("never below 0.2 deg/s");

    let epoch0 = c.scenario.epoch().unwrap();
    let star = c.payload.target();
    let err_at = |i: usize| {
        let epoch = epoch0 + hifitime::Duration::from_seconds(t[i]);
        let dir = aberration::apparent_star_gcrf(
            &star,
            epoch,
            Vector3::new(x[i], y[i], z[i]),
            Vector3::new(vx[i], vy[i], vz[i]),
        );
        Vector3::new(bx[i], by[i], bz[i]).angle(&dir) / ARCSEC
    };
    let tracking = |tt: f64| {
        // devices.csv rows are 1 s apart, from 0.
        let k = tt.round() as usize;
        k < dt.len() && dst[k] > 0.5
    };
    // One orbit after convergence.
    let (t1, t2) = (t_sim(t_conv), t_sim(t_conv + ORBIT_S));
    let (mut all2, mut n_all, mut trk2) = (0.0, 0usize, 0.0);
    let mut worst_trk = Worst::new("boresight error while tracking, arcsec");
    let mut worst_all = Worst::new("boresight error over the orbit, arcsec");
    for (i, &ti) in t.iter().enumerate() {
        if ti < t1 || ti > t2 {
            continue;
        }
        let e = err_at(i);
        all2 += e * e;
        n_all += 1;
        worst_all.push(e);
        if (0..=SETTLE_S as usize).all(|k| tracking(ti - k as f64)) {
            trk2 += e * e;
            worst_trk.push(e);
        }
    }
    let n_trk = worst_trk.count();
    let (rms_all, rms_trk) = ((all2 / n_all as f64).sqrt(), (trk2 / n_trk as f64).sqrt());
    // The dropout: the peak error in it and the minute after, then the error 5-10 min later.
    let td = t_sim(t_drop);
    let mut worst_drop = Worst::new("boresight error in the dropout, arcsec");
    let mut worst_after = Worst::new("boresight error 5-10 min after the dropout, arcsec");
    for (i, &ti) in t.iter().enumerate() {
        if ti >= td && ti <= td + 120.0 {
            worst_drop.push(err_at(i));
        }
        if ti >= td + 300.0 && ti <= td + 600.0 && tracking(ti) {
            worst_after.push(err_at(i));
        }
    }
    // The fault did cut the tracker's frames for the minute (devices.csv rows are 1 s apart).
    let fresh_in_dropout = (1..59)
        .filter(|k| {
            let i = (td + *k as f64).round() as usize;
            i < dfresh.len() && dfresh[i] > 0.5
        })
        .count();
    assert_eq!(fresh_in_dropout, 0, "tracker frames during the dropout");
    assert!(
        tracking(td - 1.0),
        "the tracker tracked just before the dropout"
    );
    // Momentum over the three orbits of pointing.
    let mut worst_h = Worst::new("wheel momentum over three orbits, fraction of 6 mN m s");
    for i in 0..t.len() {
        if t[i] >= t1 && t[i] <= t_sim(t_conv + 3.0 * ORBIT_S) {
            for hw in &h {
                worst_h.push(hw[i].abs() / 6.0e-3);
            }
        }
    }
    let (drop_peak, after, h_peak) = (
        worst_drop.finite_max(),
        worst_after.finite_max(),
        worst_h.finite_max(),
    );
    let (trk_max, all_max) = (worst_trk.finite_max(), worst_all.finite_max());
    println!(
        "adcs-fsw over UDP (lockstep), PicSat from 1.78 deg/s:\n\
         - |ω| first below 0.2 deg/s at {t_detumbled:.0} s (B-dot, then rate damping on the wheels)\n\
         - star tracker acquired at {t_acq:.0} s, pointing converged at {t_conv:.0} s\n\
         - the orbit after convergence: {rms_trk:.1}\" rms, {trk_max:.1}\" max while the tracker \
         tracks (from {SETTLE_S:.0} s after each acquisition: {n_trk} s); the whole orbit, Earth occultation included: {rms_all:.0}\" rms, \
         {all_max:.0}\" max\n\
         - 60 s tracker dropout at {t_drop:.0} s: peak {drop_peak:.1}\" in it and the minute \
         after, ≤ {after:.1}\" 5-10 min later\n\
         - wheel momentum ≤ {:.1} % of capacity over three orbits\n\
         flight software's own summary:\n{summary}",
        h_peak * 100.0
    );
    assert!(
        t_detumbled < t_acq,
        "detumbled at {t_detumbled}, acquired at {t_acq}"
    );
    assert!(n_trk as f64 > 0.3 * ORBIT_S, "tracked for {n_trk} s only");
    assert!(rms_trk < 30.0, "rms while tracking {rms_trk}\"");
    // Gyro alone for 60 s: the bias' Gauss-Markov wander (10 deg/h bias instability, σ_b ≈
    // 7.9e-5 rad/s) moves the attitude by a few 100″; the target is not lost.
    assert!(drop_peak < 3600.0, "dropout peak {drop_peak}\"");
    assert!(after < 60.0, "not reconverged after the dropout: {after}\"");
    assert!(h_peak < 0.5, "wheel momentum {h_peak}");
}

#[test]
fn fsw_goes_safe_on_a_dead_gyro_and_switches_the_actuators_off() {
    let (d, mut obc, mut link, mut control, mut flight) = lockstep(
        "fsw-safe",
        "[scenario]\nduration_s = 200.0\n",
        FswConfig::default(),
    );
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut s = Session::start(&mut link, Some(&mut control)).unwrap();
    s.fly(
        &mut flight,
        &mut link,
        Some(&mut control),
        Some(30.0),
        &opts,
    )
    .unwrap();
    assert_eq!(flight.mode(), Mode::Detumble);
    let dipoles = |obc: &mut Obc| match obc.unit(C::GetDipoleAllMtqs) {
        R::GetDipoleAllMtqs(d) => d.ma_m2,
        r => panic!("{r:?}"),
    };
    assert_ne!(
        dipoles(&mut obc),
        [0; 3],
        "B-dot commands dipoles at 1.78 deg/s"
    );
    // Gyro 1 stops answering for good.
    inject(&mut obc, DeviceKind::Gyro, FaultKind::Dropout, 0.0);
    s.fly(
        &mut flight,
        &mut link,
        Some(&mut control),
        Some(60.0),
        &opts,
    )
    .unwrap();
    assert_eq!(flight.mode(), Mode::Safe);
    let (t, from, _, why) = flight.summary.transitions.last().unwrap().clone();
    let t_safe = (t - flight.summary.start_ms) as f64 * 1e-3;
    println!("safe at {t_safe:.1} s (from {from:?}: {why})");
    // 5 s of faulty cycles after the gyro's frames go stale (0.8 s), within a B-dot cycle.
    assert!((35.0..38.0).contains(&t_safe), "safe at {t_safe} s");
    assert_eq!(dipoles(&mut obc), [0; 3], "torquers off in Safe");
    obc.stop();
    assert!(d.wait().1.success());
}

/// Without `--control` the flight software follows the unit clock of the telemetry: against
/// a daemon paced at 20× real time it flies its B-dot cycles (the rods commanded, the body
/// slowed), and when the daemon vanishes it gives up with a clear error instead of hanging.
#[test]
fn fsw_follows_a_paced_daemon_and_gives_up_when_it_vanishes() {
    let dir = scratch("fsw-paced");
    let cfg = write_config(
        &dir,
        "[scenario]\nduration_s = 1000.0\n[output]\ntruth_step_s = 1.0\n",
    );
    let mut d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "scaled:20"]);
    let mut link = UdpLink::connect(d.unit.unwrap(), Duration::from_millis(300), 1).unwrap();
    let mut flight = Flight::new(FswConfig::default()).unwrap();
    let opts = RunOptions {
        status: false,
        max_link_failures: 5,
        ..RunOptions::default()
    };
    // The daemon's first step comes with its clock; telemetry before it answers Busy.
    let t0 = std::time::Instant::now();
    let mut s = loop {
        match Session::start(&mut link, None) {
            Ok(s) => break s,
            Err(e) => {
                assert!(t0.elapsed() < Duration::from_secs(10), "{e}");
                std::thread::sleep(Duration::from_millis(50));
            }
        }
    };
    let wall = std::time::Instant::now();
    s.fly(&mut flight, &mut link, None, Some(100.0), &opts)
        .unwrap();
    let wall_s = wall.elapsed().as_secs_f64();
    assert_eq!(flight.mode(), Mode::Detumble);
    // 100 s at 20×: 5 s of wall time (the flight software waits for the unit clock).
    assert!(
        (4.0..8.0).contains(&wall_s),
        "100 simulated s took {wall_s} s"
    );
    // The daemon vanishes (killed): the loop ends with an error within a few timeouts.
    let _ = d.child.kill();
    let _ = d.child.wait();
    let gone = std::time::Instant::now();
    let e = s
        .fly(&mut flight, &mut link, None, Some(200.0), &opts)
        .unwrap_err();
    println!(
        "paced: 100 s in {wall_s:.1} s of wall time; the daemon killed: {e:?} after {:.1} s",
        gone.elapsed().as_secs_f64()
    );
    assert!(e.contains("without the unit"), "{e}");
    assert!(gone.elapsed() < Duration::from_secs(30));
    // SIGKILL: the rows of the last unflushed half second are gone, and the last row may be
    // torn (`adcs_hil::record::whole_rows`).
    let path = dir.join("run/truth.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let truth =
        common::csv::Table::parse_unchecked(&path.display().to_string(), whole_rows(&text).0);
    let w = |i: usize| {
        Vector3::new(
            truth.column("wx_radps")[i],
            truth.column("wy_radps")[i],
            truth.column("wz_radps")[i],
        )
        .norm()
    };
    let n = truth.len();
    // 100 s flown, less what the recorder had not flushed: it flushes twice a second of wall
    // time, 10 s of simulation at 20×, and one more row may be cut.
    assert!(n >= 100 - 10 - 1, "{n} truth rows");
    assert!(
        w(n - 1) < w(0) - 0.01 * DEG,
        "B-dot did not slow the body: {} → {}",
        w(0),
        w(n - 1)
    );
    let cmds = std::fs::read_to_string(dir.join("run/commands.csv")).unwrap();
    // SetDipoleAllMtqs is AA 90 (the `id` column): one relax (zero) and one law command per
    // 1 s cycle, 200 in 100 s. Less: the rows of the last unflushed half second of wall time
    // (10 s, 20 commands at 20×: the daemon was killed), and on the wall clock a cycle whose
    // telemetry comes late is skipped (measured 149-165 on a loaded 2-core machine).
    let dipoles = cmds.lines().filter(|l| l.contains(",aa90,")).count();
    println!("paced: {dipoles} dipole commands in 100 s");
    assert!(dipoles >= 130, "{dipoles} dipole commands in 100 s");
}

/// The flight software with `cfg` on a lockstep daemon of `extra`: the session's parts.
fn lockstep(name: &str, extra: &str, cfg: FswConfig) -> (Daemon, Obc, UdpLink, Control, Flight) {
    let dir = scratch(name);
    let path = write_config(&dir, extra);
    let d = Daemon::start(&path, &dir.join("run"), &["--clock", "lockstep"]);
    let obc = Obc::new(&d);
    let link = UdpLink::connect(d.unit.unwrap(), Duration::from_secs(5), 2).unwrap();
    let control = Control::connect(d.control, Duration::from_secs(60)).unwrap();
    (d, obc, link, control, Flight::new(cfg).unwrap())
}

/// Injects `kind` on the first device of `device` now, for `duration_s` (0: until cleared).
fn inject(obc: &mut Obc, device: DeviceKind, kind: FaultKind, duration_s: f64) {
    let spec = FaultSpec {
        device,
        index: 0,
        kind,
        start_ns: 0,
        duration_ns: (duration_s * 1e9) as u64,
        params: [0.0; 4],
    };
    match obc.control(sim::Command::InjectFault(spec)).0 {
        sim::Response::InjectFault(_) => {}
        r => panic!("{r:?}"),
    }
}

fn reasons(f: &Flight, after_s: f64) -> Vec<(f64, Mode, Mode, String)> {
    let s = &f.summary;
    s.transitions
        .iter()
        .map(|(t, a, b, w)| ((t - s.start_ms) as f64 * 1e-3, *a, *b, w.clone()))
        .filter(|(t, ..)| *t > after_s)
        .collect()
}

/// A tracker outage longer than `modes.st_loss_s` (60 s here) in pointing drops to rate
/// damping (the rods' dumping dipole switched off first, the wheels holding the rate), and
/// the tracker's return brings pointing back.
#[test]
fn a_long_tracker_loss_drops_to_rate_damping_and_pointing_comes_back() {
    let mut cfg = FswConfig::default();
    cfg.modes.st_loss_s = 60.0;
    let (d, mut obc, mut link, mut control, mut f) =
        lockstep("fsw-st-loss", &common::fsw::near_beta_pic(), cfg);
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut s = Session::start(&mut link, Some(&mut control)).unwrap();
    while f.summary.converged_ms.is_none() {
        assert!(s.elapsed_s() < 900.0, "not converged");
        let next = s.elapsed_s() + 30.0;
        s.fly(&mut f, &mut link, Some(&mut control), Some(next), &opts)
            .unwrap();
    }
    let t_drop = s.elapsed_s();
    inject(&mut obc, DeviceKind::StarTracker, FaultKind::Dropout, 150.0);
    s.fly(
        &mut f,
        &mut link,
        Some(&mut control),
        Some(t_drop + 400.0),
        &opts,
    )
    .unwrap();
    let after = reasons(&f, t_drop);
    println!("after the 150 s outage at {t_drop:.0} s: {after:?}");
    assert!(
        after.iter().any(|(_, a, b, w)| *a == Mode::Pointing
            && *b == Mode::RateDamping
            && w.contains("no star tracker")),
        "{after:?}"
    );
    assert!(
        after
            .iter()
            .any(|(t, _, b, _)| *b == Mode::Pointing && *t > t_drop + 150.0),
        "{after:?}"
    );
    assert_eq!(f.mode(), Mode::Pointing);
    obc.stop();
    assert!(d.wait().1.success());
}

/// Rate damping whose wheels reach `rate_damping_max_wheel_fraction` (3 % here) hands back
/// to B-dot with the wheels spun down to rest, their momentum back in the body; B-dot then
/// hands over to the wheels again.
#[test]
fn full_wheels_hand_back_to_bdot_with_the_wheels_spun_down() {
    let mut cfg = FswConfig::default();
    cfg.modes.rate_damping_max_wheel_fraction = 0.03;
    let (d, mut obc, mut link, mut control, mut f) =
        lockstep("fsw-wheels-full", "[output]\ntruth_step_s = 1.0\n", cfg);
    let opts = RunOptions {
        status: false,
        ..RunOptions::default()
    };
    let mut s = Session::start(&mut link, Some(&mut control)).unwrap();
    s.fly(&mut f, &mut link, Some(&mut control), Some(2400.0), &opts)
        .unwrap();
    obc.stop();
    let out = d.out.clone();
    assert!(d.wait().1.success());
    let all = reasons(&f, 0.0);
    println!("{all:?}");
    let full = all
        .iter()
        .find(|(_, a, b, w)| {
            matches!(a, Mode::RateDamping | Mode::AwaitStarTracker)
                && *b == Mode::Detumble
                && w.contains("wheel momentum")
        })
        .unwrap_or_else(|| panic!("never full: {all:?}"))
        .0;
    assert!(
        all.iter()
            .any(|(t, a, b, _)| *t > full && *a == Mode::Detumble && *b == Mode::RateDamping),
        "{all:?}"
    );
    // 60 s after the hand-back the wheels are at rest (truth momenta).
    let truth = common::csv::Table::read_path_unchecked(&out.join("truth.csv"));
    let i = (full + 60.0).round() as usize;
    assert!(i < truth.len(), "{} rows", truth.len());
    for k in ["h1_nms", "h2_nms", "h3_nms"] {
        let h = truth.column(k)[i];
        assert!(
            h.abs() < 1e-5,
            "{k} = {h} N m s 60 s after the wheels were spun down"
        );
    }
}
