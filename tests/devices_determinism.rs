//! Determinism (issue 5 "must show"): the same scenario seed gives bit-identical outputs of
//! every device; a different seed gives different noise.

use adcs_hil::devices::config::DevicesConfig;
use adcs_hil::devices::faults::FaultKind;
use adcs_hil::devices::gyro::GyroTruth;
use adcs_hil::devices::magnetometer::MagTruth;
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::devices::star_tracker::StTruth;
use adcs_hil::devices::{DeviceId, Devices};
use adcs_hil::time::SimTime;
use nalgebra::{UnitQuaternion, Vector3};

/// Runs every device for 60 s of a slow tumble with intermittent-dropout and bit-flip faults
/// active, and returns every output number as raw bits.
fn trace(seed: u64) -> Vec<u64> {
    let q_a_s = UnitQuaternion::from_euler_angles(0.01, -0.02, 0.03);
    let mut d = Devices::new(&DevicesConfig::default(), &q_a_s, seed).unwrap();
    d.inject(
        DeviceId::Gyro2,
        FaultKind::IntermittentDropout {
            drop_probability: 0.2,
        },
    )
    .unwrap();
    d.inject(
        DeviceId::StarTracker,
        FaultKind::BitFlips {
            bit_error_rate: 1e-3,
        },
    )
    .unwrap();
    let mut flipper = adcs_hil::devices::faults::BitFlipper::new(seed, DeviceId::StarTracker);
    let mut h = [0.0f64; 3];
    for (i, w) in d.wheels.iter_mut().enumerate() {
        w.command(WheelCommand::Speed {
            radps: 100.0 * (i as f64 + 1.0),
        });
    }
    let mut bits = Vec::new();
    let dt = 10_000_000i64;
    let omega = Vector3::new(0.001, -0.0015, 0.0008);
    for k in 0..6000i64 {
        let t = k * dt;
        let s = t as f64 * 1e-9;
        let q_a_i = UnitQuaternion::from_scaled_axis(omega * s).inverse();
        let b_a = q_a_i * Vector3::new(2e-5, -1e-5, 3e-5);
        let g = GyroTruth {
            omega_a_radps: omega,
        };
        for o in [
            d.gyro1.sample(&g, SimTime::from_ns(t)),
            d.gyro2.sample(&g, SimTime::from_ns(t)),
        ] {
            bits.extend(o.value.omega_g_radps.iter().map(|x| x.to_bits()));
            bits.push(u64::from(o.fresh));
        }
        let m = d.magnetometer.sample(
            &MagTruth {
                b_a_t: b_a,
                m_mtq_s_am2: d.mtq.dipole_s_am2(),
            },
            SimTime::from_ns(t),
        );
        bits.extend(m.value.b_m_t.iter().map(|x| x.to_bits()));
        let st = d.star_tracker.sample(
            &StTruth {
                q_a_i,
                omega_a_radps: omega,
                r_sc_gcrf_m: Vector3::new(6_878_000.0, 0.0, 0.0),
                sun_gcrf_m: Vector3::new(0.0, 1.496e11, 0.0),
                moon_gcrf_m: Vector3::new(0.0, -3.844e8, 0.0),
            },
            SimTime::from_ns(t),
        );
        bits.extend(st.value.q_st_i.coords.iter().map(|x| x.to_bits()));
        bits.push(u64::from(st.value.star_count) | (u64::from(st.valid) << 32));
        if st.fresh {
            let mut wire = [0u8; 32];
            for (i, c) in st.value.q_st_i.coords.iter().enumerate() {
                wire[8 * i..8 * i + 8].copy_from_slice(&c.to_be_bytes());
            }
            flipper.apply(&mut wire, st.bit_error_rate);
            bits.extend(
                wire.chunks(8)
                    .map(|c| u64::from_be_bytes(c.try_into().unwrap())),
            );
        }
        let mo = d.mtq.step(&[0.05 * (s * 0.3).sin(), -0.1, 0.02], &b_a, dt);
        bits.extend(mo.torque_a_nm.iter().map(|x| x.to_bits()));
        for (i, w) in d.wheels.iter_mut().enumerate() {
            let o = w.step(h[i], dt);
            h[i] += o.tau_nm * 0.01;
            bits.push(o.tau_nm.to_bits());
        }
    }
    bits
}

#[test]
fn same_seed_is_bit_identical_and_different_seed_differs() {
    let a = trace(7);
    let b = trace(7);
    assert_eq!(a.len(), b.len());
    assert!(a == b, "same seed must give identical output");
    let c = trace(8);
    assert_eq!(a.len(), c.len());
    let differing = a.iter().zip(&c).filter(|(x, y)| x != y).count();
    // The noisy sensor outputs differ almost everywhere; the actuator torques (noise-free) do not.
    assert!(
        differing > a.len() / 4,
        "only {differing} of {} values differ",
        a.len()
    );
}

#[test]
fn devices_draw_from_independent_streams() {
    // Gyro 1's output does not depend on whether gyro 2 or the star tracker are sampled.
    let cfg = DevicesConfig::default();
    let q = UnitQuaternion::identity();
    let mut a = Devices::new(&cfg, &q, 3).unwrap();
    let mut b = Devices::new(&cfg, &q, 3).unwrap();
    let g = GyroTruth {
        omega_a_radps: Vector3::new(0.01, 0.0, 0.0),
    };
    for k in 0..2000i64 {
        let t = k * 10_000_000;
        let oa = a.gyro1.sample(&g, SimTime::from_ns(t));
        let ob = b.gyro1.sample(&g, SimTime::from_ns(t));
        b.gyro2.sample(&g, SimTime::from_ns(t));
        assert_eq!(oa, ob);
    }
    // And the two gyros of one unit have different noise.
    let mut c = Devices::new(&cfg, &q, 3).unwrap();
    let (mut same, mut n) = (0, 0);
    for k in 0..2000i64 {
        let t = k * 10_000_000;
        let o1 = c.gyro1.sample(&g, SimTime::from_ns(t));
        let o2 = c.gyro2.sample(&g, SimTime::from_ns(t));
        if o1.fresh {
            n += 1;
            if o1.value == o2.value {
                same += 1;
            }
        }
    }
    // (A whole 3-axis quantized frame coincides by chance with probability ≈ 1e-3.)
    assert!(n > 150 && same < n / 20, "n {n} same {same}");
}
