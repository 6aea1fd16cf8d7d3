//! The device models do not allocate after construction (the step-thread rule): a
//! counting global allocator sees no allocation on this thread while every device samples,
//! steps, takes faults and the schedule runs.

mod common;

use adcs_hil::time::SimTime;
use common::alloc::allocations;

use adcs_hil::devices::config::DevicesConfig;
use adcs_hil::devices::faults::{BitFlipper, FaultKind, FaultTag, ScheduledFault};
use adcs_hil::devices::gyro::GyroTruth;
use adcs_hil::devices::magnetometer::MagTruth;
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::devices::star_tracker::StTruth;
use adcs_hil::devices::{DeviceId, Devices};
use nalgebra::{UnitQuaternion, Vector3};

// Per thread: the tests of this file run in parallel, each counts its own allocations.
#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

#[test]
fn sampling_stepping_and_faults_do_not_allocate() {
    let cfg = DevicesConfig {
        faults: vec![
            ScheduledFault {
                device: DeviceId::Gyro1,
                at_s: 5.0,
                duration_s: Some(5.0),
                fault: FaultKind::NoiseScale { factor: 3.0 },
            },
            ScheduledFault {
                device: DeviceId::Unit,
                at_s: 20.0,
                duration_s: Some(2.0),
                fault: FaultKind::PowerCycle,
            },
        ],
        ..DevicesConfig::default()
    };
    let mut d = Devices::new(&cfg, &UnitQuaternion::identity(), 1).unwrap();
    let mut flipper = BitFlipper::new(1, DeviceId::Magnetometer);
    let mut wire = [0u8; 74];
    let mut h = [0.0f64; 3];
    let dt = 10_000_000i64;

    let n = allocations(|| {
        for (i, w) in d.wheels.iter_mut().enumerate() {
            w.command(WheelCommand::Speed {
                radps: 50.0 * (i as f64 + 1.0),
            });
        }
        for k in 0..4000i64 {
            let t = k * dt;
            d.apply_schedule(SimTime::from_ns(t));
            if k == 100 {
                d.inject(
                    DeviceId::StarTracker,
                    FaultKind::ExtraLatency { latency_s: 1.0 },
                )
                .unwrap();
                d.inject(
                    DeviceId::Magnetometer,
                    FaultKind::BitFlips {
                        bit_error_rate: 1e-3,
                    },
                )
                .unwrap();
                d.inject(DeviceId::Gyro2, FaultKind::Stuck).unwrap();
            }
            if k == 1500 {
                d.clear_all(DeviceId::Unit);
                d.clear(DeviceId::Gyro1, FaultTag::Frozen);
            }
            let omega = Vector3::new(0.001, 0.002, -0.001);
            let g = GyroTruth {
                omega_a_radps: omega,
            };
            d.gyro1.sample(&g, SimTime::from_ns(t));
            d.gyro2.sample(&g, SimTime::from_ns(t));
            let b = Vector3::new(2e-5, 1e-5, -3e-5);
            let m = d.magnetometer.sample(
                &MagTruth {
                    b_a_t: b,
                    m_mtq_s_am2: d.mtq.dipole_s_am2(),
                },
                SimTime::from_ns(t),
            );
            flipper.apply(&mut wire, m.bit_error_rate);
            d.star_tracker.sample(
                &StTruth {
                    q_a_i: UnitQuaternion::identity(),
                    omega_a_radps: omega,
                    r_sc_gcrf_m: Vector3::new(6_878_000.0, 0.0, 0.0),
                    sun_gcrf_m: Vector3::new(0.0, 1.496e11, 0.0),
                    moon_gcrf_m: Vector3::new(0.0, -3.844e8, 0.0),
                },
                SimTime::from_ns(t),
            );
            d.mtq.step(&[0.1, -0.05, 0.02], &b, dt);
            for (i, w) in d.wheels.iter_mut().enumerate() {
                let o = w.step(h[i], dt);
                h[i] += o.tau_nm * 0.01;
            }
        }
    });
    assert_eq!(n, 0, "allocations in the step loop");
}

/// The whole simulation step (plant with its environment and disturbances, every device, the
/// scheduled and live faults, the in-process B-dot) allocates nothing, and neither does the
/// control channel's fault handling.
#[test]
fn simulation_step_and_fault_control_do_not_allocate() {
    use adcs_hil::simulation::Simulation;
    use adcs_hil::unit::ControllerMode;
    use iadcs_protocol::sim::{
        self, Command, DeviceKind, FaultHandle, FaultKind as Wire, FaultSpec,
    };

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/hil-config/picsat.toml");
    let mut c = adcs_hil::config::load(std::path::Path::new(path))
        .unwrap()
        .config;
    c.devices.faults = vec![
        ScheduledFault {
            device: DeviceId::Gyro2,
            at_s: 3.0,
            duration_s: Some(4.0),
            fault: FaultKind::BiasStep {
                bias_si: [1e-3, 0.0, 0.0],
            },
        },
        ScheduledFault {
            device: DeviceId::Unit,
            at_s: 20.0,
            duration_s: Some(1.5),
            fault: FaultKind::PowerCycle,
        },
    ];
    let dir = std::path::Path::new(path).parent().unwrap();
    let mut s = Simulation::new(&c, dir, 60.0, Some(ControllerMode::Bdot)).unwrap();
    s.set_wheel_command(1, WheelCommand::Speed { radps: 30.0 });
    let inject = sim::Message::Request(Command::InjectFault(FaultSpec {
        device: DeviceKind::Magnetometer,
        index: 0,
        kind: Wire::IntermittentDropout,
        start_ns: 12_000_000_000,
        duration_ns: 5_000_000_000,
        params: [0.3, 0.0, 0.0, 0.0],
    }));
    let clear = sim::Message::Request(Command::ClearFault(FaultHandle { id: 1 }));
    s.step().unwrap(); // first-step lazy initialisation outside the count
    let mut sink = 0.0;
    let n = allocations(|| {
        for k in 0..400 {
            if k == 10 || k == 300 {
                let now = s.time();
                let (ctl, dev) = s.fault_control();
                let msg = if k == 10 { &inject } else { &clear };
                sink += ctl.handle(msg, dev, now).is_some() as u8 as f64;
            }
            let d = s.step().unwrap();
            sink += d.mtq.torque_a_nm.norm() + d.wheels[1].tau_nm;
        }
    });
    assert!(sink.is_finite());
    // the counter counts (so the zero below means something)
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![0u8; 32]))), 1);
    assert_eq!(n, 0, "allocations in the simulation step");
}
