//! The device configuration: the `[devices]` sections of `hil-config/picsat.toml` are exactly
//! the PicSat defaults and complete, unknown keys are rejected, partial sections default per
//! device, and `validate()` names the bad key.

use adcs_hil::devices::config::DevicesConfig;
use serde::{Deserialize, Serialize};

const FILE: &str = include_str!("../hil-config/picsat.toml");

/// The `[devices]` table of picsat.toml, alone.
fn devices_table() -> toml::Value {
    let all: toml::Value = toml::from_str(FILE).expect("picsat.toml parses");
    let mut t = toml::Table::new();
    t.insert("devices".into(), all["devices"].clone());
    toml::Value::Table(t)
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Wrapper {
    devices: DevicesConfig,
}

/// Every dotted key path of a TOML table.
fn key_paths(v: &toml::Value, prefix: &str, out: &mut Vec<String>) {
    if let toml::Value::Table(t) = v {
        for (k, v) in t {
            let p = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            key_paths(v, &p, out);
            out.push(p);
        }
    }
}

#[test]
fn shipped_file_equals_the_defaults_and_is_complete() {
    let w: Wrapper = devices_table()
        .try_into()
        .expect("[devices] of picsat.toml");
    assert_eq!(
        w.devices,
        DevicesConfig::default(),
        "file and Default differ"
    );
    w.devices.validate().expect("defaults validate");
    // Completeness: every key of the serialised defaults is written in the file (a missing key
    // would silently take its default and lose its source comment).
    let defaults = toml::Value::try_from(Wrapper {
        devices: DevicesConfig::default(),
    })
    .unwrap();
    let file = devices_table();
    let (mut want, mut have) = (Vec::new(), Vec::new());
    key_paths(&defaults, "", &mut want);
    key_paths(&file, "", &mut have);
    for k in &want {
        assert!(have.contains(k), "key {k} missing from picsat.toml");
    }
}

#[test]
fn unknown_keys_are_rejected() {
    for bad in [
        "[devices.gyro1]\nsample_rate_hz = 10.0\n",
        "[devices.bogus]\nx = 1\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro1\"\nat_s = 1.0\nfault = { kind = \"bias_step\", bias = [0.0, 0.0, 0.0] }\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro3\"\nat_s = 1.0\nfault = { kind = \"stuck\" }\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro1\"\nat_s = 1.0\nwhen = 2\nfault = { kind = \"stuck\" }\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro1\"\nat_s = 1.0\nfault = { kind = \"stuck\", factor = 2.0 }\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro1\"\nat_s = 1.0\nfault = { kind = \"bias_step\", bias_si = [0.0, 0.0, 0.0], extra = 1 }\n",
        "[devices]\n[[devices.faults]]\ndevice = \"gyro1\"\nat_s = 1.0\nfault = { kind = \"noise_scale\" }\n",
    ] {
        let r: Result<Wrapper, _> = toml::from_str(bad);
        assert!(r.is_err(), "accepted: {bad}");
    }
    // Partial sections take the defaults for the rest.
    let w: Wrapper = toml::from_str("[devices.star_tracker]\nacquisition_time_s = 30.0\n").unwrap();
    assert_eq!(w.devices.star_tracker.acquisition_time_s, 30.0);
    assert_eq!(w.devices.gyro1, DevicesConfig::default().gyro1);
    // Rod and wheel sections default per slot: the Z rod is the MTQ200.10S on Z, the Y wheel
    // spins about Y.
    let w: Wrapper = toml::from_str(
        "[devices.mtq_z]\ntime_constant_s = 0.05\n[devices.rw_y]\nmax_torque_nm = 5e-5\n",
    )
    .unwrap();
    let d = DevicesConfig::default();
    assert_eq!(w.devices.mtq_z.axis_s, [0.0, 0.0, 1.0]);
    assert_eq!(w.devices.mtq_z.max_dipole_am2, 0.1);
    assert_eq!(
        w.devices.mtq_z.residual_dipole_am2,
        d.mtq_z.residual_dipole_am2
    );
    assert_eq!(w.devices.mtq_z.time_constant_s, 0.05);
    assert_eq!(w.devices.rw_y.axis_s, [0.0, 1.0, 0.0]);
    assert_eq!(w.devices.rw_y.max_torque_nm, 5e-5);
    assert_eq!(w.devices.rw_y.max_momentum_nms, d.rw_y.max_momentum_nms);
    assert_eq!(w.devices.mtq_x, d.mtq_x);
    // and an unknown key in a patched section is still refused
    let r: Result<Wrapper, _> = toml::from_str("[devices.rw_z]\nmax_torque = 1e-4\n");
    assert!(r.is_err());
}

#[test]
fn validate_names_every_bad_key() {
    let text = r#"
        [devices.gyro1]
        sample_period_s = -0.1
        misalignment_rad = [[0.01, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        [devices.star_tracker]
        mount_q_sensor_s = [1.0, 1.0, 0.0, 0.0]
        [devices.mtq_z]
        axis_s = [0.0, 0.0, 2.0]
        [devices.rw_y]
        coulomb_friction_nm = 1.0
        [[devices.faults]]
        device = "gyro1"
        at_s = 5.0
        fault = { kind = "wheel_stuck" }
        [[devices.faults]]
        device = "magnetometer"
        at_s = -1.0
        fault = { kind = "intermittent_dropout", drop_probability = 2.0 }
    "#;
    let w: Wrapper = toml::from_str(text).expect("well-formed");
    let issues = w.devices.validate().expect_err("invalid values");
    let keys: Vec<&str> = issues.iter().map(|(k, _)| k.as_str()).collect();
    for want in [
        "gyro1.sample_period_s",
        "gyro1.misalignment_rad[0][0]",
        "star_tracker.mount_q_sensor_s",
        "mtq_z.axis_s",
        "rw_y.coulomb_friction_nm",
        "faults[0].fault.kind",
        "faults[1].at_s",
        "faults[1].fault.drop_probability",
    ] {
        assert!(keys.contains(&want), "{want} not reported; got {keys:?}");
    }
    assert_eq!(keys.len(), 8, "{issues:?}");
    // And building the devices from it fails with the same list.
    let e = adcs_hil::devices::Devices::new(&w.devices, &nalgebra::UnitQuaternion::identity(), 0)
        .expect_err("invalid");
    assert!(e.to_string().contains("rw_y.coulomb_friction_nm"));
}

#[test]
fn every_fault_kind_round_trips_through_toml() {
    use adcs_hil::devices::faults::{FaultKind, FaultTag};
    let kinds = [
        FaultKind::Stuck,
        FaultKind::Frozen,
        FaultKind::BiasStep {
            bias_si: [1e-3, 0.0, -2e-3],
        },
        FaultKind::NoiseScale { factor: 3.0 },
        FaultKind::Dropout,
        FaultKind::IntermittentDropout {
            drop_probability: 0.25,
        },
        FaultKind::BitFlips {
            bit_error_rate: 1e-4,
        },
        FaultKind::ExtraLatency { latency_s: 0.4 },
        FaultKind::GyroSaturation,
        FaultKind::WheelStuck,
        FaultKind::TorqueLoss {
            remaining_fraction: 0.5,
        },
        FaultKind::FrictionScale { factor: 4.0 },
        FaultKind::WheelReset,
        FaultKind::MtqStuckOn { level: -1.0 },
        FaultKind::MtqOpen,
        FaultKind::StNeverAcquires,
        FaultKind::StLosesTrack { reacquire_s: None },
        FaultKind::StWrongSolution {
            rotation_rad: [0.0, 0.0, 2.5],
        },
        FaultKind::PowerCycle,
        FaultKind::StuckAt {
            value_si: [1e-3, -2e-3, 0.5],
        },
        FaultKind::GyroRangeLimit { range_radps: 0.05 },
        FaultKind::WheelHeld,
        FaultKind::StLosesTrack {
            reacquire_s: Some(3.0),
        },
    ];
    // every tag, plus the optional-parameter form of st_loses_track
    assert_eq!(kinds.len(), FaultTag::ALL.len() + 1);
    #[derive(Serialize, Deserialize)]
    struct W {
        f: FaultKind,
    }
    for k in kinds {
        let text = toml::to_string(&W { f: k }).unwrap();
        assert!(text.contains(k.tag().name()), "{text}");
        let back: W = toml::from_str(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        assert_eq!(back.f, k);
    }
}

/// A sensor latency line is allocated when the devices are built, so latencies are bounded in
/// seconds and in sample periods: a huge `latency_s` (a typo, or 1e10) is a named error, not an
/// allocation of gigabytes or an overflow; in-range values still build.
#[test]
fn latencies_are_bounded_before_anything_is_allocated() {
    use adcs_hil::devices::config::{MAX_FRAMES_IN_FLIGHT, MAX_LATENCY_S};
    use adcs_hil::devices::Devices;
    use nalgebra::UnitQuaternion;
    let keys = |c: &DevicesConfig| -> Vec<String> {
        c.validate()
            .expect_err("must be refused")
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    };
    let mut c = DevicesConfig::default();
    c.gyro1.latency_s = 1e10;
    c.star_tracker.latency_s = f64::INFINITY;
    c.magnetometer.latency_s = -1.0;
    let k = keys(&c);
    for want in [
        "gyro1.latency_s",
        "star_tracker.latency_s",
        "magnetometer.latency_s",
    ] {
        assert!(k.iter().any(|x| x == want), "{want} not in {k:?}");
    }
    assert!(
        Devices::new(&c, &UnitQuaternion::identity(), 1).is_err(),
        "building refuses it too"
    );
    // In seconds it is fine, but too many sample periods in flight.
    let mut c = DevicesConfig::default();
    c.gyro2.sample_period_s = 1e-6;
    c.gyro2.latency_s = 1.0;
    c.max_extra_latency_s = 0.0;
    assert_eq!(keys(&c), ["gyro2.latency_s"]);
    let mut c = DevicesConfig::default();
    c.magnetometer.sample_period_s = 1e-6;
    c.max_extra_latency_s = 1.0;
    assert_eq!(keys(&c), ["max_extra_latency_s"]);
    // At the bounds it builds.
    let mut c = DevicesConfig::default();
    c.gyro1.latency_s = MAX_LATENCY_S;
    c.max_extra_latency_s = MAX_LATENCY_S;
    assert!(MAX_LATENCY_S / c.gyro1.sample_period_s <= MAX_FRAMES_IN_FLIGHT as f64);
    c.validate().expect("at the bounds");
    Devices::new(&c, &UnitQuaternion::identity(), 1).expect("builds");
}
