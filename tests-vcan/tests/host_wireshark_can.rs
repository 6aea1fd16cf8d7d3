//! On the host, after the VM run: the `wire.pcapng` the daemon recorded on `vcan0` and
//! `vcanfd0` while `example_python_can` ran (`$VCAN_ARTIFACTS/example-python-can-*`) is decoded
//! by Debian's `tshark` with the project's Wireshark dissector (`protocol/wireshark/iadcs.lua`):
//! every SetDipoleAllMtqs request (a single frame) shows the dipoles the client printed, every
//! GetDipoleAllMtqs reply the ones it read back, and every GetSensorTm reply (ISO-TP, reassembled
//! by the dissector) the gyro rates the client decoded, cycle by cycle.

use adcs_hil_vcan_tests::artifacts_dir;
use serde_json::Value;
use std::process::Command;

const DISSECTOR: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../protocol/wireshark/iadcs.lua"
);

/// (command, kind, field occurrences) of every CAN frame the dissector decoded as a message.
fn decoded(pcap: &std::path::Path, field: &str) -> Vec<(String, String, Vec<String>)> {
    let o = Command::new("tshark")
        .arg("-r")
        .arg(pcap)
        .arg("-X")
        .arg(format!("lua_script:{DISSECTOR}"))
        // The CAN link's frames only (the test's own UDP poll is in the capture too).
        .args(["-Y", "iadcs.command && frame.interface_name == \"can\""])
        .args(["-T", "fields", "-E", "separator=|"])
        .args([
            "-E",
            "aggregator=;",
            "-e",
            "iadcs.command",
            "-e",
            "iadcs.kind",
            "-e",
            field,
        ])
        .env("HOME", std::env::temp_dir())
        .output()
        .expect("tshark (installed by scripts/setup)");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && !err.contains("Lua: Error"),
        "tshark: {err}"
    );
    String::from_utf8(o.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let c: Vec<&str> = l.split('|').collect();
            let v = c[2]
                .split(';')
                .filter(|s| !s.is_empty())
                .map(str::to_string);
            (c[0].to_string(), c[1].to_string(), v.collect())
        })
        .collect()
}

fn values(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn check(name: &str) {
    let dir = artifacts_dir().unwrap();
    let lines: Vec<Value> = std::fs::read_to_string(dir.join(format!("{name}.jsonl")))
        .unwrap_or_else(|e| panic!("{name}.jsonl: {e} (did example_python_can run in the VM?)"))
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert!(!lines.is_empty());
    let pcap = dir.join(name).join("wire.pcapng");
    let pick = |rows: Vec<(String, String, Vec<String>)>, cmd: &str, kind: &str| -> Vec<Vec<f64>> {
        rows.into_iter()
            .filter(|r| r.0 == cmd && r.1 == kind)
            .map(|r| r.2.iter().map(|s| s.parse::<f64>().unwrap()).collect())
            .collect()
    };
    let dipoles = decoded(&pcap, "iadcs.dipoles.ma_m2");
    let set = pick(dipoles.clone(), "SetDipoleAllMtqs", "0");
    let read = pick(dipoles, "GetDipoleAllMtqs", "1");
    let want: Vec<Vec<f64>> = lines
        .iter()
        .map(|l| values(&l["dipole_set_ma_m2"]))
        .collect();
    let want_read: Vec<Vec<f64>> = lines
        .iter()
        .map(|l| values(&l["dipole_read_ma_m2"]))
        .collect();
    assert_eq!(
        set, want,
        "{name}: SetDipoleAllMtqs requests in the capture"
    );
    assert_eq!(
        read, want_read,
        "{name}: GetDipoleAllMtqs replies in the capture"
    );
    let gyro = pick(
        decoded(&pcap, "iadcs.sensor_tm.gyro1_mdps"),
        "GetSensorTm",
        "1",
    );
    assert_eq!(
        gyro.len(),
        lines.len(),
        "{name}: GetSensorTm replies {gyro:?}"
    );
    for (g, l) in gyro.iter().zip(&lines) {
        // Both are the f32 of the wire: tshark and Python print it to round-trip.
        let w: Vec<f32> = values(&l["sensor"]["gyro1_mdps"])
            .iter()
            .map(|x| *x as f32)
            .collect();
        let g: Vec<f32> = g.iter().map(|x| *x as f32).collect();
        assert_eq!(g, w, "{name}: gyro 1 in the capture vs the client");
    }
    eprintln!(
        "{name}: {} cycles: dipoles and gyro rates in the capture as the client sent and read",
        lines.len()
    );
}

#[test]
fn the_dissector_decodes_the_python_can_clients_frames_in_the_daemons_capture() {
    check("example-python-can-classic");
    check("example-python-can-fd");
}
