//! The daemon (`adcs-hil run`, the real binary the VM carries at `$ADCS_HIL_BIN`) on real
//! SocketCAN:
//!
//! - in lockstep on `vcan0` (classic) and on `vcanfd0` (FD), answering an on-board computer
//!   written in Python from SPEC.md alone (python-can + can-isotp, `tests-vcan/py/obc_client.py`,
//!   run by the VM's interpreter `$VCAN_PYTHON`): it polls sensor telemetry (74 bytes, so
//!   ISO-TP), commands the wheels (speed over ISO-TP, acceleration in a single frame) and steps
//!   the simulation over the control port; the speeds reach the set points; message errors are
//!   answered; the last SensorTm equals the one the UDP link serves at the same step, byte for
//!   byte. The run folders (wire.pcapng, commands.csv) go to `$VCAN_ARTIFACTS/daemon-can-*`.
//! - in realtime on `vcan0` while `cangen vcan0 -g 0 -I r -L r` floods the bus for
//!   `VCAN_DAEMON_FLOOD_SECS` (30 s): an OBC endpoint of `iadcs-protocol` polls GetSpeedAllRws
//!   and GetSensorTm at up to 10 Hz (at least 5); every request is answered, the step rate holds (steps = sim time
//!   / dt, sim time within a few % of wall time, no overruns to speak of) and the junk is
//!   counted (`links.can.unknown_ids` + `malformed` ≈ the frames cangen sent).
//!
//! The test reads no repository file at run time: the configs and the client are embedded.

use adcs_hil_vcan_tests::bus::Driver;
use adcs_hil_vcan_tests::daemon::{env_path, hex, keep_run, scratch, udp_call, Daemon};
use adcs_hil_vcan_tests::proc::Tool;
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if, if_stat};
use iadcs_protocol::can::{self, Endpoint, Role};
use iadcs_protocol::unit::{Command as C, Message, Response as R};
use serde_json::Value;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CLIENT: &str = include_str!("../py/obc_client.py");

/// Runs the python client against a lockstep daemon on `iface`.
fn python_client(name: &str, iface: &str, fd: bool) {
    let (dir, cfg) = scratch(&format!("can-{name}"), "");
    let script = dir.join("obc_client.py");
    std::fs::write(&script, CLIENT).unwrap();
    let can = format!("{iface}@500000{}", if fd { ",fd" } else { "" });
    let d = Daemon::start(
        &cfg,
        &dir.join("run"),
        &["--clock", "lockstep", "--can", &can],
    );
    assert!(d.ready.ends_with(&format!(" can={can}")), "{}", d.ready);
    eprintln!("{}", d.ready);

    let t0 = Instant::now();
    let python = env_path("VCAN_PYTHON", "python3");
    let mut cmd = Command::new(&python);
    cmd.arg(&script)
        .args(["--iface", iface, "--ctl"])
        .arg(serde_json::to_string(&d.ctl()).unwrap());
    if fd {
        cmd.arg("--fd");
    }
    let o = cmd.output().expect("run the python client");
    eprintln!("python client: {:.1} s wall", t0.elapsed().as_secs_f64());
    let stderr = String::from_utf8_lossy(&o.stderr);
    let stdout = String::from_utf8_lossy(&o.stdout);
    eprintln!("client stderr: {stderr}");
    std::fs::write(
        artifacts_dir().unwrap().join(format!("{name}-client.json")),
        stdout.as_bytes(),
    )
    .unwrap();
    let r: Value = serde_json::from_str(stdout.trim())
        .unwrap_or_else(|e| panic!("client output is not JSON ({e}): {stdout} / {stderr}"));
    let brief = |k: &str| r[k].to_string();
    eprintln!(
        "client: identity {}, requests {}, answered {} (ISO-TP requests {}, ISO-TP replies {}); wheels {} -> {} (target {}); RW X +50 rpm/s for 2 s: {} rpm; checks {}",
        brief("identity"),
        brief("requests"),
        brief("answered"),
        brief("isotp_requests"),
        brief("isotp_replies"),
        brief("wheel_speeds_start"),
        brief("wheel_speeds_final"),
        brief("wheel_target"),
        brief("rw_x_accel_delta_rpm"),
        brief("checks")
    );
    eprintln!("wheel trace [t, x, y, z]: {}", brief("wheel_trace"));
    assert!(
        r["exception"].is_null(),
        "client failed: {}",
        r["exception"]
    );
    for (k, v) in r["checks"].as_object().unwrap() {
        assert_eq!(v, &Value::Bool(true), "client check {k} failed: {stdout}");
    }
    assert!(o.status.success(), "client exit {}", o.status);
    let (req, ans) = (
        r["requests"].as_u64().unwrap(),
        r["answered"].as_u64().unwrap(),
    );
    assert!(req >= 25 && ans == req, "{ans} of {req} requests answered");
    assert!(r["isotp_requests"].as_u64().unwrap() >= 2);
    assert!(r["isotp_replies"].as_u64().unwrap() >= 3);
    assert_eq!(r["identity"], "iADCS100");

    // The same unit, at the same lockstep time, over UDP: the same SensorTm bytes.
    let R::GetSensorTm(s) = udp_call(d.unit, C::GetSensorTm) else {
        panic!("not a SensorTm")
    };
    let mut p = [0u8; iadcs_protocol::MAX_PAYLOAD];
    let n = Message::Response(R::GetSensorTm(s))
        .encode_payload(&mut p)
        .unwrap();
    assert_eq!(
        r["sensor_tm_last_hex"].as_str().unwrap(),
        hex(&p[..n]),
        "SensorTm over CAN (python) and over UDP differ"
    );

    let st = d.ctl_json(&["status"]);
    let c = &st["links"]["can"];
    eprintln!("links.can: {c}");
    assert!(c["frames_in"].as_u64().unwrap() >= req, "{c}");
    // The client's one unknown command and one wrong-length request (counted as malformed and
    // as a bad payload; the out-of-range one decodes and the unit refuses it); nothing else.
    for (k, want) in [
        ("unknown_ids", 1),
        ("malformed", 1),
        ("bad_payload", 1),
        ("isotp_timeouts", 0),
        ("queue_drops", 0),
        ("send_errors", 0),
    ] {
        assert_eq!(c[k].as_u64(), Some(want), "links.can.{k}: {c}");
    }
    let out = d.out.clone();
    let summary = d.stop();
    eprintln!("{summary}");
    let kept = keep_run(&out, &format!("daemon-can-{name}"));
    for f in ["wire.pcapng", "commands.csv"] {
        assert!(kept.join(f).metadata().unwrap().len() > 0, "{f} empty");
    }
    // Commands the unit accepted: SetSpeedAllRws and SetRwXAccel at least.
    let cmds = std::fs::read_to_string(kept.join("commands.csv")).unwrap();
    assert!(cmds.lines().count() >= 3, "commands.csv: {cmds}");
}

#[test]
fn a_python_can_isotp_obc_is_served_on_vcan0_classic() {
    python_client("classic", &can_if(), false);
}

#[test]
fn a_python_can_isotp_obc_is_served_on_vcanfd0_fd() {
    python_client("fd", &canfd_if(), true);
}

fn flood_secs() -> u64 {
    std::env::var("VCAN_DAEMON_FLOOD_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30)
}

fn num(v: &Value, k: &str) -> f64 {
    v[k].as_f64().unwrap_or_else(|| panic!("{k} in {v}"))
}

#[test]
fn cangen_flood_while_realtime_keeps_the_step_rate_answers_every_request_counts_junk() {
    let iface = can_if();
    let (dir, cfg) = scratch("can-flood", "");
    let d = Daemon::start(
        &cfg,
        &dir.join("run"),
        &["--clock", "realtime", "--can", &format!("{iface}@500000")],
    );
    eprintln!("{}", d.ready);
    let mut obc =
        Driver::open(&iface, Endpoint::new(Role::Obc, can::Config::CLASSIC)).expect("OBC socket");
    obc.only_node(0x30).expect("filter");
    let st0 = d.ctl_json(&["status"]);
    let tx0 = if_stat(&iface, "tx_packets").unwrap();

    let cangen = Tool::spawn(
        "cangen",
        Command::new("cangen")
            .args([&iface, "-g", "0", "-I", "r", "-L", "r"])
            .stdout(Stdio::null())
            .stderr(Stdio::null()),
    )
    .expect("cangen");
    // At the lowest priority, as protocol_flood does (the daemon and the OBC get the CPU when
    // they have work): cangen still writes as fast as it can.
    let st = Command::new("renice")
        .args(["19", "-p", &cangen.id().to_string()])
        .stdout(Stdio::null())
        .status()
        .expect("renice");
    assert!(st.success(), "renice: {st:?}");
    let secs = flood_secs();
    let t0 = Instant::now();
    let (mut sent, mut answered, mut sensor, mut speed) = (0u64, 0u64, 0u64, 0u64);
    let mut worst = Duration::ZERO;
    let mut next = t0;
    while t0.elapsed() < Duration::from_secs(secs) {
        // Both requests at once: the daemon handles requests between steps, so each waits for
        // the next step boundary (≤ 0.1 s) and both are answered there.
        let ts = Instant::now();
        let cmds = [C::GetSpeedAllRws, C::GetSensorTm];
        for cmd in cmds {
            let now = obc.now_us();
            obc.engine
                .send(&Message::Request(cmd), now)
                .expect("queue request");
            obc.flush().expect("send request");
            sent += 1;
        }
        for cmd in cmds {
            let reply = obc.pump(true, Duration::from_secs(5)).unwrap_or_else(|e| {
                panic!(
                    "a request of pair {} ({cmd:?}) unanswered after {:.1} s of flood: {e}; status {}",
                    sent / 2,
                    t0.elapsed().as_secs_f64(),
                    d.ctl_json(&["status"])["links"]["can"]
                )
            });
            // The slowest reply (a Duration: an integer count, no NaN to drop).
            let waited = ts.elapsed();
            if waited > worst {
                worst = waited;
            }
            match reply {
                Some(Message::Response(R::GetSpeedAllRws(_))) => speed += 1,
                Some(Message::Response(R::GetSensorTm(s))) => {
                    let q = s.st_q.iter().map(|x| f64::from(*x).powi(2)).sum::<f64>();
                    assert!((q.sqrt() - 1.0).abs() < 1e-5, "{s:?}");
                    sensor += 1
                }
                m => panic!("{cmd:?}: {m:?}"),
            }
            answered += 1;
        }
        next += Duration::from_millis(100); // 10 Hz
        if let Some(w) = next.checked_duration_since(Instant::now()) {
            std::thread::sleep(w);
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let st1 = d.ctl_json(&["status"]);
    // let cangen go and the daemon's reader drain the queue before the final count
    cangen
        .interrupt(Duration::from_secs(5))
        .expect("stop cangen");
    std::thread::sleep(Duration::from_millis(500));
    let bus_frames = if_stat(&iface, "tx_packets").unwrap() - tx0;
    let st2 = d.ctl_json(&["status"]);
    let (c0, c2) = (&st0["links"]["can"], &st2["links"]["can"]);
    let delta = |k: &str| num(c2, k) - num(c0, k);
    let junk = delta("unknown_ids") + delta("malformed");
    let ours = (obc.sent + obc.read) as f64; // our requests, FCs and the replies we read
    let cangen_frames = bus_frames as f64 - ours;
    let steps = num(&st1, "steps") - num(&st0, "steps");
    let sim = num(&st1, "sim_time_s") - num(&st0, "sim_time_s");
    let wall_d = num(&st1, "wall_time_s") - num(&st0, "wall_time_s");
    let overruns = num(&st1, "overruns") - num(&st0, "overruns");
    eprintln!(
        "flood {secs} s: {sent} requests ({speed} GetSpeedAllRws, {sensor} GetSensorTm), {answered} answered, slowest {:.1} ms; \
         bus {bus_frames} frames ({cangen_frames} cangen's, {:.0}/s); daemon counted junk {junk} ({:.1} % of cangen's: unknown ids {}, malformed {}), frames_in {}, queue drops {}; \
         steps {steps} in sim {sim:.3} s / wall {wall_d:.3} s (rate {:.3} steps/s, sim/wall {:.4}), overruns {overruns}, lateness {}",
        worst.as_secs_f64() * 1e3,
        cangen_frames / wall,
        100.0 * junk / cangen_frames,
        delta("unknown_ids"),
        delta("malformed"),
        delta("frames_in"),
        delta("queue_drops"),
        steps / wall_d,
        sim / wall_d,
        st1["lateness_ns"]
    );
    std::fs::write(
        artifacts_dir().unwrap().join("daemon-can-flood.json"),
        format!("{{\"before\":{st0},\"during\":{st1},\"after\":{st2}}}"),
    )
    .unwrap();

    assert_eq!(answered, sent);
    // Polled at up to 10 Hz, each pair answered at a step boundary (0.1 s apart); a request
    // also waits behind the junk the daemon's reader has queued (measured in the VM on this
    // 2-core machine: 6.7-8.6 pairs/s, slowest reply 0.3-1.3 s), so at least 5 Hz.
    assert!(
        sent as f64 >= 2.0 * 5.0 * secs as f64 * 0.8,
        "{sent} requests in {secs} s"
    );
    assert!(worst < Duration::from_secs(3), "slowest reply {worst:?}");
    // the step rate: 0.1 s steps, sim time keeps up with wall time
    assert!((steps * 0.1 - sim).abs() < 1e-6, "steps {steps}, sim {sim}");
    assert!(
        (sim / wall_d - 1.0).abs() < 0.03,
        "sim {sim} s vs wall {wall_d} s"
    );
    assert!(
        overruns <= 0.01 * steps,
        "{overruns} overruns in {steps} steps"
    );
    // the junk: most of cangen's frames were read and counted (the daemon's socket may lose
    // some on a full queue under a TCG flood; the kernel counts those, not the daemon)
    assert!(cangen_frames > 10_000.0, "cangen sent only {cangen_frames}");
    assert!(
        junk <= cangen_frames,
        "junk {junk} > cangen's {cangen_frames}"
    );
    assert!(
        junk >= 0.5 * cangen_frames,
        "junk {junk} of cangen's {cangen_frames}"
    );
    assert_eq!(delta("isotp_timeouts"), 0.0, "{c2}");
    let summary = d.stop();
    eprintln!("{summary}");
    // (not the flood's wire.pcapng: every cangen frame is in it)
    let kept = keep_run(&dir.join("run"), "daemon-can-flood");
    let _ = std::fs::remove_file(kept.join("wire.pcapng"));
}
