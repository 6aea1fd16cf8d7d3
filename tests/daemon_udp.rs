//! The daemon over UDP in lockstep, driven by a client built on `iadcs-protocol` only: it polls
//! sensor telemetry, commands the wheels and the magnetorquers, and sees the plant respond as
//! physics predicts; telemetry carries the device sample times; the same script twice gives
//! the same recording, and `adcs-hil replay` reproduces it bit for bit.
//!
//! Predictions use the config's mounting (gyro, magnetometer, rod and wheel axes, principal
//! frame) read through the library; the physics checked is the daemon's plant:
//! - a wheel acceleration from rest with no tip-off: the total angular momentum stays zero, so
//!   the body turns the other way, Δω_a = −I_a⁻¹ Σ J_i Δω_wheel,i a_i (Euler with wheel momentum,
//!   paper eq. 1 / A15), within 1 %;
//! - a dipole with the disturbances off: ω̇_a = I_a⁻¹ (m_a × B_a) (eq. A13), over 10 s, within 5 %.

mod common;

use common::daemon::{config, scratch, sha256, Daemon, Obc};
use common::exe::{run, stdout};
use iadcs_protocol::unit::{Command as C, Message, Response as R, *};
use iadcs_protocol::{sim, ErrorCode};
use nalgebra::{Matrix3, Vector3};

use adcs_hil::devices::r_sensor_a;
use adcs_hil::dynamics::spacecraft::Spacecraft;

/// Still at the start (no tip-off), every step recorded.
const STILL: &str = "
[attitude]
tipoff_rate_degps = 0.0
[output]
truth_step_s = 0.1
devices_step_s = 0.1
";

const NO_DISTURBANCES: &str = "
[disturbances]
drag = false
srp = false
gravity_gradient = false
residual_dipole = false
";

const RPM: f64 = std::f64::consts::TAU / 60.0;

fn gyro1(obc: &mut Obc) -> GyroRateTm {
    match obc.unit(C::GetGyro1Rate) {
        R::GetGyro1Rate(g) => g,
        r => panic!("{r:?}"),
    }
}

/// Samples averaged on each side of a manoeuvre (the rate is constant there): the gyro's
/// angle random walk (σ ≈ 8e-4 rad/s per 0.1 s sample on Z) averages down to ≈ 1.5e-4 rad/s.
const N_AVG: usize = 30;

/// Steps one at a time, `n` times, averaging gyro 1 and the magnetometer (rad/s, T, gyro and
/// magnetometer frames).
fn mean_rates(obc: &mut Obc, n: usize) -> (Vector3<f64>, Vector3<f64>) {
    let (mut w, mut b) = (Vector3::zeros(), Vector3::zeros());
    for _ in 0..n {
        obc.step(1);
        w += v3(gyro1(obc).radps);
        b += match obc.unit(C::GetMagField) {
            R::GetMagField(m) => v3(m.tesla),
            r => panic!("{r:?}"),
        };
    }
    (w / n as f64, b / n as f64)
}

fn v3(a: [f32; 3]) -> Vector3<f64> {
    Vector3::new(a[0].into(), a[1].into(), a[2].into())
}

fn rel_err(got: &Vector3<f64>, want: &Vector3<f64>) -> f64 {
    let e = (got - want).norm() / want.norm();
    assert!(e.is_finite(), "non-finite error: got {got}, want {want}");
    e
}

struct Geometry {
    sc: Spacecraft,
    r_g_a: Matrix3<f64>,
    r_m_a: Matrix3<f64>,
    c: adcs_hil::config::Config,
}

fn geometry(cfg: &std::path::Path) -> Geometry {
    let c = adcs_hil::config::load(cfg).unwrap().config;
    let sc = Spacecraft::from_config(&c.spacecraft, &c.devices).unwrap();
    let r_g_a = r_sensor_a(&c.devices.gyro1.mount_q_sensor_s, &sc.q_a_s);
    let r_m_a = r_sensor_a(&c.devices.magnetometer.mount_q_sensor_s, &sc.q_a_s);
    Geometry {
        sc,
        r_g_a,
        r_m_a,
        c,
    }
}

#[test]
fn a_wheel_acceleration_turns_the_body_by_momentum_conservation() {
    let dir = scratch("wheel");
    // Torque-free, so that the total angular momentum (zero at rest) is conserved.
    let cfg = config(&dir, &format!("{STILL}{NO_DISTURBANCES}"));
    let g = geometry(&cfg);
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    // The unit clock at t = 0 (the scenario epoch).
    let R::GetDateTime(t0) = obc.unit(C::GetDateTime) else {
        panic!()
    };
    let epoch_ms = u64::from(t0.seconds) * 1000 + u64::from(t0.millis);
    assert_eq!(obc.step(1), 100_000_000);
    let om0 = gyro1(&mut obc);
    let (w_rest, _) = mean_rates(&mut obc, N_AVG);
    let w0 = match obc.unit(C::GetSpeedAllRws) {
        R::GetSpeedAllRws(s) => s.rpm,
        r => panic!("{r:?}"),
    };
    // 130 rpm/s on X and −100 rpm/s on Z (under the wheels' 166.7 rpm/s torque limit) for
    // 10 s, then held.
    assert_eq!(
        obc.unit(C::SetRwXAccel(RwAccel { rpmps: 130 })),
        R::Ack(Op::SetRwXAccel.id())
    );
    assert_eq!(
        obc.unit(C::SetRwZAccel(RwAccel { rpmps: -100 })),
        R::Ack(Op::SetRwZAccel.id())
    );
    assert_eq!(obc.step(100), (1 + N_AVG as u64 + 100) * 100_000_000);
    obc.unit(C::SetAccAllRws(RwAccels { rpmps: [0; 3] }));
    obc.step(5); // the motors' 50 ms lag settles
    let (w_moving, _) = mean_rates(&mut obc, N_AVG);
    let om1 = gyro1(&mut obc);
    let w1 = match obc.unit(C::GetSpeedAllRws) {
        R::GetSpeedAllRws(s) => s.rpm,
        r => panic!("{r:?}"),
    };
    // Out of range and unknown are typed errors.
    let (_, e) = obc.unit_err(C::SetRwXAccel(RwAccel { rpmps: 200 }));
    assert_eq!((e.code, e.detail), (ErrorCode::OutOfRange, 0));
    let (_, e) = obc.unit_err(C::SetSpeedAllRws(RwSpeeds {
        rpm: [0, 0, 12_000],
    }));
    assert_eq!((e.code, e.detail), (ErrorCode::OutOfRange, 4));

    let mut dh_a = Vector3::zeros();
    let wheels = [&g.c.devices.rw_x, &g.c.devices.rw_y, &g.c.devices.rw_z];
    for i in 0..3 {
        let dw = f64::from(w1[i] - w0[i]) * RPM;
        dh_a += wheels[i].rotor_inertia_kgm2 * dw * g.sc.wheel_axes_a[i];
    }
    let i_a = g.sc.inertia_a_kgm2;
    let domega_a = -Vector3::new(dh_a.x / i_a.x, dh_a.y / i_a.y, dh_a.z / i_a.z);
    let want_g = g.r_g_a * domega_a;
    let got_g = w_moving - w_rest;
    let e = rel_err(&got_g, &want_g);
    println!(
        "wheel: Δω gyro {got_g:?} rad/s, predicted {want_g:?} (|Δh| {:.3e} N m s): {:.3} %",
        dh_a.norm(),
        e * 100.0
    );
    assert!(
        dh_a.norm() > 5e-4,
        "the wheels hardly moved: {w0:?} → {w1:?}"
    );
    assert!(e < 0.01, "relative error {e}");

    // Telemetry time stamps are the device sample times (devices.csv, every step).
    obc.stop();
    let (_, st) = d.wait();
    assert!(st.success());
    // Every step recorded.
    let rows = common::csv::Table::read_path(&dir.join("run/devices.csv"), 2 * N_AVG + 106);
    let t_col = rows.column("g1_t_meas_s");
    let wx = rows.column("g1_wx_radps");
    for (tm, omega) in [(om0, &v3(om0.radps)), (om1, &v3(om1.radps))] {
        let t_ms = tm.time_ms - epoch_ms;
        let k = t_col
            .iter()
            .position(|t| (t * 1e3 - t_ms as f64).abs() < 1e-6)
            .unwrap_or_else(|| panic!("no device sample at {t_ms} ms"));
        assert_eq!(wx[k] as f32, omega.x as f32, "the sample at {t_ms} ms");
    }
}

#[test]
fn a_dipole_turns_the_body_as_eulers_equation_says() {
    let dir = scratch("dipole");
    let cfg = config(&dir, &format!("{STILL}{NO_DISTURBANCES}"));
    let g = geometry(&cfg);
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(1);
    let (w_before, b0) = mean_rates(&mut obc, N_AVG);
    let m_ma = [190i16, -190, 95];
    assert_eq!(
        obc.unit(C::SetDipoleAllMtqs(Dipoles { ma_m2: m_ma })),
        R::Ack(Op::SetDipoleAllMtqs.id())
    );
    obc.step(100); // 10 s on
    obc.unit(C::StopAllMtqs);
    obc.step(2); // 0.2 s = 10 coil time constants: the rods are off
    let (w_after, b1) = mean_rates(&mut obc, N_AVG);
    // Beyond the rod's 0.1 A m² is out of range (offset of Z: 4).
    let (_, e) = obc.unit_err(C::SetDipoleAllMtqs(Dipoles { ma_m2: [0, 0, 150] }));
    assert_eq!((e.code, e.detail), (ErrorCode::OutOfRange, 4));
    obc.stop();

    let rods = [&g.c.devices.mtq_x, &g.c.devices.mtq_y, &g.c.devices.mtq_z];
    let mut m_s = Vector3::zeros();
    for i in 0..3 {
        m_s += f64::from(m_ma[i]) * 1e-3 * Vector3::from(rods[i].axis_s).normalize();
    }
    let m_a = g.sc.q_a_s * m_s;
    let b_a = g.r_m_a.transpose() * (b0 + b1) / 2.0;
    let tau_a = m_a.cross(&b_a);
    let i_a = g.sc.inertia_a_kgm2;
    let domega_a = Vector3::new(tau_a.x / i_a.x, tau_a.y / i_a.y, tau_a.z / i_a.z) * 10.0;
    let want_g = g.r_g_a * domega_a;
    let got_g = w_after - w_before;
    let e = rel_err(&got_g, &want_g);
    println!(
        "dipole: Δω gyro {got_g:?} rad/s, predicted {want_g:?} (|B| {:.2} µT): {:.3} %",
        b_a.norm() * 1e6,
        e * 100.0
    );
    assert!(e < 0.05, "relative error {e}");
}

/// One lockstep session: wheels, torquers, a fault, subscriptions; stops at 12 s.
fn session(dir: &std::path::Path, cfg: &std::path::Path) {
    let d = Daemon::start(cfg, dir, &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    obc.step(3);
    obc.unit(C::SetSpeedAllRws(RwSpeeds {
        rpm: [1000, -500, 200],
    }));
    obc.unit(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 500,
    }));
    obc.step(20);
    obc.unit(C::SetDipoleAllMtqs(Dipoles {
        ma_m2: [100, 50, -60],
    }));
    let (r, _) = obc.control(sim::Command::InjectFault(sim::FaultSpec {
        device: sim::DeviceKind::Gyro,
        index: 0,
        kind: sim::FaultKind::BiasStep,
        start_ns: 0,
        duration_ns: 3_000_000_000,
        params: [1e-3, 0.0, -1e-3, 0.0],
    }));
    assert!(matches!(r, sim::Response::InjectFault(_)), "{r:?}");
    obc.step(50);
    obc.unit(C::SuspendMtqY);
    obc.unit(C::SetRwYAccel(RwAccel { rpmps: 50 }));
    obc.control(sim::Command::Snapshot(sim::SnapshotRequest { tag: 7 }));
    obc.step(47);
    obc.stop();
    let (_, st) = d.wait();
    assert!(st.success());
}

#[test]
fn the_same_script_twice_records_the_same_run_and_replay_reproduces_it() {
    let dir = scratch("determinism");
    let cfg = config(&dir, "");
    let (a, b) = (dir.join("a"), dir.join("b"));
    session(&a, &cfg);
    session(&b, &cfg);
    for f in ["truth.csv", "devices.csv", "fault_events.csv"] {
        assert_eq!(sha256(&a.join(f)), sha256(&b.join(f)), "{f} differs");
    }
    // The same commands at the same steps (the client's UDP ports differ: column 4).
    let cmds = |d: &std::path::Path| -> Vec<String> {
        let t = std::fs::read_to_string(d.join("commands.csv")).unwrap();
        t.lines()
            .map(|l| {
                let mut f: Vec<&str> = l.split(',').collect();
                f.remove(3);
                f.join(",")
            })
            .collect()
    };
    let (ca, cb) = (cmds(&a), cmds(&b));
    assert_eq!(ca.len(), 1 + 7, "{ca:?}");
    assert_eq!(ca, cb);
    // 120 steps: a row every 1 s (0 … 11 s), the snapshot's at 7.3 s, the last at 12 s.
    let rows = common::csv::Table::read_path(&a.join("truth.csv"), 14);
    assert_eq!(rows.column("t_s").last().copied(), Some(12.0));
    let o = run(&["replay", a.to_str().unwrap()]);
    assert!(o.status.success(), "{}", common::exe::stderr(&o));
    assert!(stdout(&o).starts_with("identical"), "{}", stdout(&o));
    // A replay of a tampered recording names the row.
    let truth = std::fs::read_to_string(a.join("truth.csv")).unwrap();
    let mut lines: Vec<String> = truth.lines().map(str::to_string).collect();
    lines[5] = lines[5].replacen(",", ",1", 2);
    std::fs::write(a.join("truth.csv"), lines.join("\n") + "\n").unwrap();
    let o = run(&["replay", a.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        stdout(&o).contains("differs at truth row"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn subscribed_telemetry_arrives_at_its_interval_with_sample_time_stamps_and_follows_the_peer() {
    let dir = scratch("subscribe");
    let cfg = config(&dir, "");
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let mut obc = Obc::new(&d);
    let R::GetDateTime(t0) = obc.unit(C::GetDateTime) else {
        panic!()
    };
    let epoch_ms = u64::from(t0.seconds) * 1000 + u64::from(t0.millis);
    obc.unit(C::Subscribe(Subscription {
        telemetry: Op::GetGyro1Rate.id(),
        interval_ms: 500,
    }));
    // 2 s: pushes at 0.5, 1.0, 1.5 and 2.0 s (the first step at or after t₀ + k · 500 ms).
    obc.step(20);
    let mut pushes = Vec::new();
    obc.unit
        .sock
        .set_read_timeout(Some(std::time::Duration::from_millis(300)))
        .unwrap();
    let mut b = [0u8; 512];
    while let Ok((n, _)) = obc.unit.sock.recv_from(&mut b) {
        let (repr, m) = iadcs_protocol::udp::decode::<Message>(&b[..n]).unwrap();
        match m {
            Message::Telemetry(R::GetGyro1Rate(g)) => pushes.push((repr.sim_time_ns, repr.seq, g)),
            m => panic!("{m:?}"),
        }
    }
    let times: Vec<u64> = pushes.iter().map(|p| p.0).collect();
    assert_eq!(
        times,
        [500_000_000, 1_000_000_000, 1_500_000_000, 2_000_000_000],
        "push times"
    );
    for (t_ns, _, g) in &pushes {
        // The sample is the step's (its start, one 100 ms step before the push), never newer.
        let sample_ns = (g.time_ms - epoch_ms) * 1_000_000;
        assert!(
            sample_ns <= *t_ns && sample_ns + 100_000_000 >= *t_ns,
            "{sample_ns} vs {t_ns}"
        );
    }
    assert!(
        pushes.windows(2).all(|w| w[1].1 == w[0].1.wrapping_add(1)),
        "push sequence"
    );
    // A Subscribe from another address moves the pushes there.
    let mut other = common::daemon::Client::new(d.unit.unwrap());
    other.call(&Message::Request(C::Subscribe(Subscription {
        telemetry: Op::GetMagField.id(),
        interval_ms: 1000,
    })));
    obc.step(10);
    other
        .sock
        .set_read_timeout(Some(std::time::Duration::from_millis(300)))
        .unwrap();
    let mut ids = Vec::new();
    while let Ok((n, _)) = other.sock.recv_from(&mut b) {
        let (_, m) = iadcs_protocol::udp::decode::<Message>(&b[..n]).unwrap();
        ids.push(m.id());
    }
    assert!(
        ids.contains(&Op::GetGyro1Rate.id()) && ids.contains(&Op::GetMagField.id()),
        "{ids:?}"
    );
    assert!(
        obc.unit.sock.recv_from(&mut b).is_err(),
        "pushes still go to the first peer"
    );
    obc.stop();
}

/// `adcs-hil ctl` against a running daemon: step, status as text and as JSON (sim time, link
/// counters, active faults), fault inject and clear, stop.
#[test]
fn ctl_drives_a_running_daemon_with_text_and_json_output() {
    let dir = scratch("ctl");
    let cfg = config(&dir, "");
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let c = d.control.to_string();
    let ctl = |args: &[&str]| {
        let mut a = vec!["ctl", "--control", c.as_str()];
        a.extend_from_slice(args);
        let o = run(&a);
        assert!(
            o.status.success(),
            "ctl {args:?}: {}",
            common::exe::stderr(&o)
        );
        stdout(&o)
    };
    assert!(ctl(&["step", "25"]).contains("sim time 2.5 s"));
    let inj = ctl(&[
        "fault",
        "inject",
        "gyro",
        "1",
        "BiasStep",
        "--p",
        "0.001,0,-0.001",
    ]);
    assert!(inj.starts_with("fault injected: handle "), "{inj}");
    ctl(&["step", "1"]);
    let text = ctl(&["status"]);
    for want in [
        "sim time         2.600 s after 26 steps",
        "link unit-udp",
        "link control-udp",
        "active faults    gyro2: bias_step",
    ] {
        assert!(text.contains(want), "no `{want}` in:\n{text}");
    }
    let j: serde_json::Value = serde_json::from_str(ctl(&["--json", "status"]).trim()).unwrap();
    assert_eq!(j["steps"], 26);
    assert_eq!(j["clock"], "Lockstep");
    assert!((j["sim_time_s"].as_f64().unwrap() - 2.6).abs() < 1e-12);
    assert!(j["links"]["control-udp"]["frames_in"].as_u64().unwrap() >= 4);
    assert_eq!(j["active_faults"]["gyro2"][0], "bias_step");
    assert!(ctl(&["fault", "clear", "all"]).starts_with("fault clear: ok"));
    ctl(&["step", "1"]);
    let j: serde_json::Value = serde_json::from_str(ctl(&["--json", "status"]).trim()).unwrap();
    assert_eq!(j["active_faults"], serde_json::json!({}));
    // A refusal is a clear error, not a hang.
    let o = run(&["ctl", "--control", &c, "speed", "5000"]);
    assert!(!o.status.success());
    assert!(
        common::exe::stderr(&o).contains("OutOfRange"),
        "{}",
        common::exe::stderr(&o)
    );
    ctl(&["stop"]);
    let (summary, st) = d.wait();
    assert!(st.success());
    assert!(summary.contains("stopped by a Stop command"), "{summary}");
}

/// `GetAdcs` (through `ctl --json status`): the unit's mode and the true |ω| the recording
/// holds for the same step (f32 on the wire: within 1e-6 relative), no pointing error while
/// no pointing mode runs.
#[test]
fn ctl_status_reports_the_mode_and_the_recorded_body_rate() {
    let dir = scratch("ctl-adcs");
    let cfg = config(&dir, "[output]\ntruth_step_s = 0.1\n");
    let d = Daemon::start(&cfg, &dir.join("run"), &["--clock", "lockstep"]);
    let c = d.control.to_string();
    let o = run(&["ctl", "--control", &c, "step", "30"]);
    assert!(o.status.success(), "{}", common::exe::stderr(&o));
    let o = run(&["ctl", "--control", &c, "--json", "status"]);
    let j: serde_json::Value = serde_json::from_str(stdout(&o).trim()).unwrap();
    let text = stdout(&run(&["ctl", "--control", &c, "status"]));
    assert!(text.contains("adcs             mode Idle, |ω| "), "{text}");
    assert!(run(&["ctl", "--control", &c, "stop"]).status.success());
    let (_, st) = d.wait();
    assert!(st.success());
    assert_eq!(j["sim_time_s"], 3.0, "{j}");
    assert_eq!(j["adcs"]["mode"], "Idle", "{j}");
    assert_eq!(j["adcs"]["pointing_error_rad"], 0.0, "{j}");
    let truth = common::csv::Table::read_path_unchecked(&dir.join("run").join("truth.csv"));
    let last = truth.row(truth.len() - 1);
    assert_eq!(last.f(truth.col("t_s")), 3.0);
    let w: f64 = ["wx_radps", "wy_radps", "wz_radps"]
        .iter()
        .map(|k| last.f(truth.col(k)).powi(2))
        .sum::<f64>()
        .sqrt();
    let got = j["adcs"]["omega_radps"].as_f64().unwrap_or(f64::NAN);
    println!("|ω| {got} rad/s on the wire, {w} rad/s recorded");
    assert!(w > 1e-3, "a tumbling start: |ω| {w}");
    assert!(common::check::rel_close(got, w, 1e-6, 0.0), "{got} vs {w}");
}
