//! `protocol/examples/python/can_client.py` (python-can + can-isotp, written from SPEC.md) run
//! by the VM's interpreter (`$VCAN_PYTHON`) against the daemon in lockstep on `vcan0` (classic)
//! and `vcanfd0` (FD), stepping it over the control port with `udp_client.py` (standard
//! library): every cycle's dipoles read back as set, the simulation advanced between cycles
//! (the sensor telemetry changes), and the last SensorTm the client decoded (a 74-byte ISO-TP
//! reply) equals, byte for byte, the one the UDP link serves at the same lockstep time. The run
//! folder goes to `$VCAN_ARTIFACTS/example-python-can-*`: the host test `host_wireshark_can`
//! decodes its `wire.pcapng` with the Wireshark dissector and finds the client's dipoles.
//!
//! The test reads no repository file at run time: both scripts are embedded.

use adcs_hil_vcan_tests::daemon::{env_path, hex, keep_run, scratch, udp_call, Daemon};
use adcs_hil_vcan_tests::{artifacts_dir, can_if, canfd_if};
use iadcs_protocol::unit::{Command as C, Message, Response as R};
use serde_json::Value;
use std::process::Command;

const CAN_CLIENT: &str = include_str!("../../protocol/examples/python/can_client.py");
const UDP_CLIENT: &str = include_str!("../../protocol/examples/python/udp_client.py");
const CYCLES: usize = 4;

fn run(name: &str, iface: &str, fd: bool) {
    let (dir, cfg) = scratch(&format!("example-python-can-{name}"), "");
    std::fs::write(dir.join("can_client.py"), CAN_CLIENT).unwrap();
    std::fs::write(dir.join("udp_client.py"), UDP_CLIENT).unwrap();
    let can = format!("{iface}@500000{}", if fd { ",fd" } else { "" });
    let d = Daemon::start(
        &cfg,
        &dir.join("run"),
        &["--clock", "lockstep", "--can", &can],
    );
    let mut cmd = Command::new(env_path("VCAN_PYTHON", "python3"));
    cmd.arg(dir.join("can_client.py"))
        .args(["--iface", iface, "--control", &d.control.to_string()])
        .args(["--cycles", &CYCLES.to_string(), "--steps", "10"]);
    if fd {
        cmd.arg("--fd");
    }
    let o = cmd.output().expect("run the python client");
    let stdout = String::from_utf8_lossy(&o.stdout).to_string();
    let stderr = String::from_utf8_lossy(&o.stderr);
    std::fs::write(
        artifacts_dir()
            .unwrap()
            .join(format!("example-python-can-{name}.jsonl")),
        &stdout,
    )
    .unwrap();
    assert!(o.status.success(), "client: {stderr}\n{stdout}");
    let lines: Vec<Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{e}: {l}")))
        .collect();
    assert_eq!(lines.len(), CYCLES, "{stdout}");
    for l in &lines {
        assert_eq!(l["dipole_set_ma_m2"], l["dipole_read_ma_m2"], "{l}");
    }
    // 10 steps between cycles: the gyro readings (noisy, tumbling) change every cycle.
    for w in lines.windows(2) {
        assert_ne!(w[0]["sensor"]["gyro1_mdps"], w[1]["sensor"]["gyro1_mdps"]);
    }
    let R::GetSensorTm(s) = udp_call(d.unit, C::GetSensorTm) else {
        panic!("not a SensorTm")
    };
    let mut p = [0u8; iadcs_protocol::MAX_PAYLOAD];
    let n = Message::Response(R::GetSensorTm(s))
        .encode_payload(&mut p)
        .unwrap();
    assert_eq!(
        lines[CYCLES - 1]["sensor"]["hex"].as_str().unwrap(),
        hex(&p[..n]),
        "SensorTm over CAN (python) and over UDP differ"
    );
    let out = d.out.clone();
    eprintln!("{}", d.stop());
    let kept = keep_run(&out, &format!("example-python-can-{name}"));
    assert!(kept.join("wire.pcapng").metadata().unwrap().len() > 0);
}

#[test]
fn the_python_can_isotp_client_polls_and_commands_the_unit_on_vcan0() {
    run("classic", &can_if(), false);
}

#[test]
fn the_python_can_isotp_client_polls_and_commands_the_unit_on_vcanfd0() {
    run("fd", &canfd_if(), true);
}
