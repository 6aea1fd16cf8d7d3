//! The device models do not allocate after construction (step-thread rule, DESIGN.md): a
//! counting global allocator sees no allocation on this thread while every device samples,
//! steps, takes faults and the schedule runs.

use adcs_hil::time::SimTime;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use adcs_hil::devices::config::DevicesConfig;
use adcs_hil::devices::faults::{BitFlipper, FaultKind, FaultTag, ScheduledFault};
use adcs_hil::devices::gyro::GyroTruth;
use adcs_hil::devices::magnetometer::MagTruth;
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::devices::star_tracker::StTruth;
use adcs_hil::devices::{DeviceId, Devices};
use nalgebra::{UnitQuaternion, Vector3};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static WATCH: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCH.with(|w| w.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if WATCH.with(|w| w.get()) {
            ALLOCS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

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

    WATCH.with(|w| w.set(true));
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
    WATCH.with(|w| w.set(false));
    assert_eq!(
        ALLOCS.load(Ordering::Relaxed),
        0,
        "allocations in the step loop"
    );
}
