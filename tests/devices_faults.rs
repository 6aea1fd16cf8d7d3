//! One test per fault kind (issue 5 "must show"): inject through the same API the
//! simulator-control channel calls (`Devices::inject` / `Devices::clear`), check that the
//! output changes as specified and shows the fault, clear it, check recovery. Differential
//! checks use a twin device set with the same seed: the fault stream is separate from the noise
//! stream, so the twin sees exactly the same noise.

mod common;

use adcs_hil::devices::config::DevicesConfig;
use adcs_hil::devices::faults::{BitFlipper, FaultError, FaultKind, FaultTag};
use adcs_hil::devices::gyro::{GyroOutput, GyroTruth};
use adcs_hil::devices::magnetometer::{MagOutput, MagTruth};
use adcs_hil::devices::reaction_wheel::{WheelCommand, WheelMode};
use adcs_hil::devices::star_tracker::{StMode, StOutput, StTruth};
use adcs_hil::devices::{DeviceId, Devices};
use adcs_hil::time::ns_from_s;
use adcs_hil::time::SimTime;
use common::check::{max_of, zip_exact};
use common::gyro::{assert_gyro_matches_twin, one_count_radps};
use nalgebra::{UnitQuaternion, Vector3};

const SEED: u64 = 42;
const STEP: i64 = 10_000_000; // 10 ms simulation step

fn devices() -> Devices {
    Devices::new(&DevicesConfig::default(), &UnitQuaternion::identity(), SEED).expect("defaults")
}

fn gyro_truth(t: i64) -> GyroTruth {
    let s = t as f64 * 1e-9;
    GyroTruth {
        omega_a_radps: Vector3::new(0.01 * (0.1 * s).sin(), 0.02 * (0.07 * s).cos(), -0.015),
    }
}

fn mag_truth(t: i64) -> MagTruth {
    let s = t as f64 * 1e-9;
    MagTruth {
        b_a_t: Vector3::new(20e-6 * (0.01 * s).cos(), 15e-6 * (0.01 * s).sin(), -30e-6),
        m_mtq_s_am2: Vector3::zeros(),
    }
}

fn st_truth(_t: i64) -> StTruth {
    StTruth {
        q_a_i: UnitQuaternion::rotation_between(&Vector3::z(), &Vector3::new(0.0, 0.0, 1.0))
            .unwrap_or_else(UnitQuaternion::identity)
            .inverse(),
        omega_a_radps: Vector3::zeros(),
        r_sc_gcrf_m: Vector3::new(6_878_000.0, 0.0, 0.0),
        sun_gcrf_m: Vector3::new(0.0, 1.496e11, 0.0),
        moon_gcrf_m: Vector3::new(0.0, -3.844e8, 0.0),
    }
}

/// Fresh gyro-1 frames over [t0, t0 + secs), and the end time.
fn gyro_frames(d: &mut Devices, t0: i64, secs: f64) -> (Vec<GyroOutput>, i64) {
    let mut out = Vec::new();
    let mut t = t0;
    while t < t0 + ns_from_s(secs) {
        let o = d.gyro1.sample(&gyro_truth(t), SimTime::from_ns(t));
        if o.fresh {
            out.push(o);
        }
        t += STEP;
    }
    (out, t)
}

fn mag_frames(d: &mut Devices, t0: i64, secs: f64) -> (Vec<MagOutput>, i64) {
    let mut out = Vec::new();
    let mut t = t0;
    while t < t0 + ns_from_s(secs) {
        let o = d.magnetometer.sample(&mag_truth(t), SimTime::from_ns(t));
        if o.fresh {
            out.push(o);
        }
        t += STEP;
    }
    (out, t)
}

fn st_frames(d: &mut Devices, t0: i64, secs: f64) -> (Vec<StOutput>, i64) {
    let mut out = Vec::new();
    let mut t = t0;
    while t < t0 + ns_from_s(secs) {
        let o = d.star_tracker.sample(&st_truth(t), SimTime::from_ns(t));
        if o.fresh {
            out.push(o);
        }
        t += STEP;
    }
    (out, t)
}

/// ST error angle of a frame, rad.
fn st_error(d: &Devices, o: &StOutput) -> f64 {
    let q_true = d
        .star_tracker
        .true_q_st_i(&st_truth(o.t_meas.as_ns()).q_a_i);
    (o.value.q_st_i * q_true.inverse()).angle()
}

/// Recovery check of gyro 1 against the truth at the frame's measurement time.
fn assert_gyro_tracks_truth(o: &GyroOutput) {
    common::gyro::assert_gyro_tracks_truth(o, &gyro_truth(o.t_meas.as_ns()).omega_a_radps);
}

#[test]
fn stuck_output_freezes_values_but_frames_keep_coming() {
    let (mut d, mut twin) = (devices(), devices());
    let (before, t) = gyro_frames(&mut d, 0, 5.0);
    let _ = gyro_frames(&mut twin, 0, 5.0);
    let last = *before.last().unwrap();
    d.inject(DeviceId::Gyro1, FaultKind::Stuck).unwrap();
    let (during, t1) = gyro_frames(&mut d, t, 5.0);
    let _ = gyro_frames(&mut twin, t, 5.0);
    assert!(during.len() >= 49);
    for (i, o) in during.iter().enumerate() {
        assert_eq!(o.value, last.value, "stuck value");
        assert!(o.faults.contains(FaultTag::Stuck));
        assert_eq!(o.seq, last.seq + 1 + i as u32, "frames keep coming");
        assert!(o.t_meas.as_ns() > last.t_meas.as_ns());
    }
    d.clear(DeviceId::Gyro1, FaultTag::Stuck);
    let (after, _) = gyro_frames(&mut d, t1, 2.0);
    let (twin_after, _) = gyro_frames(&mut twin, t1, 2.0);
    // 2 s at 10 Hz.
    assert!(after.len() >= 19, "{} frames after the clear", after.len());
    assert!(after
        .iter()
        .all(|o| o.value != last.value && o.faults.is_empty()));
    // Recovered: the gyro kept measuring under the fault (same noise draws), so after the
    // clear it is bit-identical to the twin that never had it, and tracks the true rate.
    assert_gyro_matches_twin(&after, &twin_after, 0.0);
    after.iter().for_each(assert_gyro_tracks_truth);
}

#[test]
fn frozen_frame_repeats_whole_frame() {
    let mut d = devices();
    let (before, t) = mag_frames(&mut d, 0, 2.0);
    let last = *before.last().unwrap();
    d.inject(DeviceId::Magnetometer, FaultKind::Frozen).unwrap();
    let (during, t) = mag_frames(&mut d, t, 3.0);
    assert!(during.len() >= 29);
    for o in &during {
        assert_eq!(
            (o.value, o.seq, o.t_meas.as_ns()),
            (last.value, last.seq, last.t_meas.as_ns())
        );
        assert!(o.faults.contains(FaultTag::Frozen));
    }
    d.clear(DeviceId::Magnetometer, FaultTag::Frozen);
    let (after, _) = mag_frames(&mut d, t, 1.0);
    assert_eq!(after[0].seq, last.seq + 1);
    assert!(after[0].t_meas.as_ns() > last.t_meas.as_ns() && after[0].faults.is_empty());
}

#[test]
fn bias_step_shifts_output_by_exactly_the_step() {
    let (mut a, mut b) = (devices(), devices());
    let step = [2e-3, -1e-3, 0.5e-3];
    let (_, t) = gyro_frames(&mut a, 0, 2.0);
    let _ = gyro_frames(&mut b, 0, 2.0);
    b.inject(DeviceId::Gyro1, FaultKind::BiasStep { bias_si: step })
        .unwrap();
    let (fa, t1) = gyro_frames(&mut a, t, 10.0);
    let (fb, _) = gyro_frames(&mut b, t, 10.0);
    // 10 s at 10 Hz.
    assert!(
        fa.len() >= 99 && fb.len() == fa.len(),
        "{} / {}",
        fa.len(),
        fb.len()
    );
    // The integrating output carries the step exactly on average (quantization residues
    // stay in the angle register): mean difference over 100 frames within LSB/100.
    let n = fa.len() as f64;
    let mean_diff: Vector3<f64> =
        zip_exact("gyro frames", &fa, &fb).fold(Vector3::zeros(), |acc, (x, y)| {
            acc + (y.value.omega_g_radps - x.value.omega_g_radps)
        }) / n;
    assert!(
        (mean_diff - Vector3::from(step)).norm() < 2e-6,
        "{mean_diff:?}"
    );
    assert!(fb.iter().all(|o| o.faults.contains(FaultTag::BiasStep)));
    b.clear(DeviceId::Gyro1, FaultTag::BiasStep);
    let (ga, _) = gyro_frames(&mut a, t1, 5.0);
    let (gb, _) = gyro_frames(&mut b, t1, 5.0);
    assert!(
        ga.len() >= 49 && gb.len() == ga.len(),
        "{} / {}",
        ga.len(),
        gb.len()
    );
    let diff = max_of(
        "gyro |diff| after clear (rad/s)",
        zip_exact("gyro frames", &ga, &gb)
            .map(|(x, y)| (y.value.omega_g_radps - x.value.omega_g_radps).norm()),
    );
    // Back to the twin's output within one angle quantum per frame.
    assert!(diff <= 1.6e-4 * 1.01 + 1e-12, "max diff after clear {diff}");
    assert!(gb.iter().all(|o| o.faults.is_empty()));
}

#[test]
fn noise_scale_multiplies_the_noise() {
    let (mut a, mut b) = (devices(), devices());
    b.inject(
        DeviceId::Magnetometer,
        FaultKind::NoiseScale { factor: 5.0 },
    )
    .unwrap();
    let (fa, t) = mag_frames(&mut a, 0, 300.0);
    let (fb, _) = mag_frames(&mut b, 0, 300.0);
    // 300 s at 10 Hz.
    assert!(fa.len() >= 2999 && fb.len() == fa.len());
    let rms = |f: &[MagOutput]| {
        (f.iter()
            .map(|o| (o.value.b_m_t - mag_truth(o.t_meas.as_ns()).b_a_t).norm_squared())
            .sum::<f64>()
            / f.len() as f64)
            .sqrt()
    };
    let (ra, rb) = (rms(&fa), rms(&fb));
    assert!((rb / ra - 5.0).abs() < 0.05, "ratio {}", rb / ra);
    assert!(fb.iter().all(|o| o.faults.contains(FaultTag::NoiseScale)));
    b.clear(DeviceId::Magnetometer, FaultTag::NoiseScale);
    let (ga, _) = mag_frames(&mut a, t, 100.0);
    let (gb, _) = mag_frames(&mut b, t, 100.0);
    assert!(ga.len() >= 999 && gb.len() == ga.len());
    assert!(gb.iter().all(|o| o.faults.is_empty()));
    assert!((rms(&gb) / rms(&ga) - 1.0).abs() < 1e-9);
}

#[test]
fn dropout_stops_frames() {
    let mut d = devices();
    let (_, t) = gyro_frames(&mut d, 0, 1.0);
    d.inject(DeviceId::Gyro1, FaultKind::Dropout).unwrap();
    let mut t2 = t;
    while t2 < t + ns_from_s(3.0) {
        let o = d.gyro1.sample(&gyro_truth(t2), SimTime::from_ns(t2));
        assert!(!o.fresh && o.faults.contains(FaultTag::Dropout));
        t2 += STEP;
    }
    d.clear(DeviceId::Gyro1, FaultTag::Dropout);
    let (after, _) = gyro_frames(&mut d, t2, 1.0);
    assert!(after.len() >= 9 && after.iter().all(|o| o.faults.is_empty()));
}

#[test]
fn intermittent_dropout_drops_the_given_fraction() {
    let mut d = devices();
    d.inject(
        DeviceId::Gyro2,
        FaultKind::IntermittentDropout {
            drop_probability: 0.3,
        },
    )
    .unwrap();
    let mut fresh = 0;
    let mut t = 0;
    let n_periods = 5000;
    while t < n_periods * ns_from_s(0.1) {
        let o = d.gyro2.sample(&gyro_truth(t), SimTime::from_ns(t));
        if o.fresh {
            fresh += 1;
            assert!(o.faults.contains(FaultTag::IntermittentDropout));
        }
        t += STEP;
    }
    // 5000 frames, keep probability 0.7: sd = √(5000·0.21) ≈ 32 frames.
    assert!((fresh as f64 - 3500.0).abs() < 160.0, "kept {fresh}");
    d.clear(DeviceId::Gyro2, FaultTag::IntermittentDropout);
    let mut kept = 0;
    for _ in 0..1000 {
        if d.gyro2.sample(&gyro_truth(t), SimTime::from_ns(t)).fresh {
            kept += 1;
        }
        t += STEP;
    }
    assert_eq!(kept, 100);
}

#[test]
fn bit_flips_are_flagged_for_the_link_and_applied_to_bytes() {
    let mut d = devices();
    d.inject(
        DeviceId::StarTracker,
        FaultKind::BitFlips {
            bit_error_rate: 1e-2,
        },
    )
    .unwrap();
    let (frames, t) = st_frames(&mut d, 0, 2.0);
    // 5 Hz, 0.2 s latency: frames measured at 0, 0.2, …, 1.6 s arrive within the 2 s.
    assert!(frames.len() >= 9, "{} frames", frames.len());
    let mut flipper = BitFlipper::new(SEED, DeviceId::StarTracker);
    let mut total = 0;
    for o in &frames {
        assert_eq!(o.bit_error_rate, 1e-2);
        assert!(o.faults.contains(FaultTag::BitFlips));
        let clean = [0x5au8; 64];
        let mut wire = clean;
        let n = flipper.apply(&mut wire, o.bit_error_rate);
        let differing: u32 = clean
            .iter()
            .zip(&wire)
            .map(|(a, b)| (a ^ b).count_ones())
            .sum();
        assert_eq!(differing, n);
        total += n;
    }
    // 10 frames × 512 bits × 1e-2: mean 51.
    assert!(total > 20 && total < 90, "flips {total}");
    d.clear(DeviceId::StarTracker, FaultTag::BitFlips);
    let (after, _) = st_frames(&mut d, t, 1.0);
    assert!(after.len() >= 4, "{} frames after the clear", after.len());
    for o in &after {
        assert!(!o.faults.contains(FaultTag::BitFlips));
        assert_eq!(o.bit_error_rate, 0.0);
        let mut wire = [0x5au8; 64];
        assert_eq!(flipper.apply(&mut wire, o.bit_error_rate), 0);
    }
}

#[test]
fn extra_latency_delays_frames() {
    let mut d = devices();
    let latency = |o: &MagOutput, t: i64| t - o.t_meas.as_ns();
    let mut t = 0;
    let check = |d: &mut Devices, t: &mut i64, secs: f64, want: i64, flag: bool| {
        let mut n = 0;
        let end = *t + ns_from_s(secs);
        while *t < end {
            let o = d.magnetometer.sample(&mag_truth(*t), SimTime::from_ns(*t));
            if o.fresh && *t > ns_from_s(2.0) {
                n += 1;
                assert_eq!(latency(&o, *t), want);
                assert_eq!(o.faults.contains(FaultTag::ExtraLatency), flag);
            }
            *t += STEP;
        }
        n
    };
    assert!(check(&mut d, &mut t, 3.0, 0, false) > 0);
    d.inject(
        DeviceId::Magnetometer,
        FaultKind::ExtraLatency { latency_s: 0.5 },
    )
    .unwrap();
    // Skip the 0.5 s gap, then every frame arrives 0.5 s after its measurement.
    let mut skip = 0;
    while skip < 60 {
        d.magnetometer.sample(&mag_truth(t), SimTime::from_ns(t));
        t += STEP;
        skip += 1;
    }
    assert!(check(&mut d, &mut t, 3.0, ns_from_s(0.5), true) >= 29);
    d.clear(DeviceId::Magnetometer, FaultTag::ExtraLatency);
    // Frames already delayed drain first; then back to zero latency.
    for _ in 0..60 {
        d.magnetometer.sample(&mag_truth(t), SimTime::from_ns(t));
        t += STEP;
    }
    assert!(check(&mut d, &mut t, 2.0, 0, false) >= 19);
    // An extra latency beyond the configured maximum is refused, not truncated.
    assert!(matches!(
        d.inject(
            DeviceId::Magnetometer,
            FaultKind::ExtraLatency { latency_s: 10.0 }
        ),
        Err(FaultError::InvalidParameter { .. })
    ));
}

#[test]
fn gyro_saturation_rails_the_output() {
    let (mut d, mut twin) = (devices(), devices());
    let range = DevicesConfig::default().gyro1.range_radps;
    let (_, t) = gyro_frames(&mut d, 0, 1.0);
    let _ = gyro_frames(&mut twin, 0, 1.0);
    d.inject(DeviceId::Gyro1, FaultKind::GyroSaturation)
        .unwrap();
    let (during, t1) = gyro_frames(&mut d, t, 2.0);
    let _ = gyro_frames(&mut twin, t, 2.0);
    // 2 s at 10 Hz.
    assert!(during.len() >= 19, "{} frames", during.len());
    // Skip the first frame (its angle register straddles the injection).
    for o in &during[1..] {
        for i in 0..3 {
            assert!(
                (o.value.omega_g_radps[i].abs() - range).abs() < 1.6e-3,
                "{:?}",
                o.value
            );
        }
        assert!(o.faults.contains(FaultTag::GyroSaturation));
    }
    d.clear(DeviceId::Gyro1, FaultTag::GyroSaturation);
    let (after, _) = gyro_frames(&mut d, t1, 2.0);
    let (twin_after, _) = gyro_frames(&mut twin, t1, 2.0);
    assert!(after.len() >= 19, "{} frames after the clear", after.len());
    // The noise draws are the same as the twin's; only the angle register's residue (less
    // than one quantum) differs after the railed intervals, so from the first frame after the
    // clear the output is the twin's within one quantum per period, and tracks the truth.
    assert_gyro_matches_twin(&after, &twin_after, one_count_radps() * 1.01);
    after.iter().for_each(assert_gyro_tracks_truth);
}

/// Steps a wheel with the plant's momentum integration; returns the last output.
fn run_wheel(
    d: &mut Devices,
    i: usize,
    h: &mut f64,
    secs: f64,
) -> adcs_hil::devices::reaction_wheel::WheelOutput {
    let dt = 0.01;
    let mut o = d.wheels[i].step(*h, ns_from_s(dt));
    *h += o.tau_nm * dt;
    for _ in 1..(secs / dt) as usize {
        o = d.wheels[i].step(*h, ns_from_s(dt));
        *h += o.tau_nm * dt;
    }
    o
}

#[test]
fn wheel_stuck_seizes_the_rotor() {
    let mut d = devices();
    let mut h = 0.0;
    d.wheels[0].command(WheelCommand::Speed { radps: 200.0 });
    run_wheel(&mut d, 0, &mut h, 30.0);
    assert!(h > 1e-3);
    d.inject(DeviceId::RwX, FaultKind::WheelStuck).unwrap();
    let o = d.wheels[0].step(h, ns_from_s(0.01));
    assert_eq!(o.mode, WheelMode::Stuck);
    assert!(o.faults.contains(FaultTag::WheelStuck));
    h += o.tau_nm * 0.01;
    assert!(h.abs() < 1e-18, "rotor at rest in one step: {h}");
    let o = run_wheel(&mut d, 0, &mut h, 5.0);
    assert!(h.abs() < 1e-18 && o.speed_meas_radps == 0.0);
    d.clear(DeviceId::RwX, FaultTag::WheelStuck);
    run_wheel(&mut d, 0, &mut h, 10.0);
    assert!(
        h / d.wheels[0].rotor_inertia_kgm2() > 100.0,
        "spins up again"
    );
}

#[test]
fn torque_loss_reduces_motor_torque() {
    let mut d = devices();
    let mut h = 0.0;
    d.wheels[1].command(WheelCommand::Torque { nm: 5e-5 });
    let o = run_wheel(&mut d, 1, &mut h, 2.0);
    assert!((o.tau_motor_nm - 5e-5).abs() < 1e-12);
    d.inject(
        DeviceId::RwY,
        FaultKind::TorqueLoss {
            remaining_fraction: 0.4,
        },
    )
    .unwrap();
    let o = run_wheel(&mut d, 1, &mut h, 0.5);
    assert!((o.tau_motor_nm - 2e-5).abs() < 1e-12 && o.faults.contains(FaultTag::TorqueLoss));
    d.inject(
        DeviceId::RwY,
        FaultKind::TorqueLoss {
            remaining_fraction: 0.0,
        },
    )
    .unwrap();
    let o = run_wheel(&mut d, 1, &mut h, 0.5);
    assert_eq!(o.tau_motor_nm, 0.0);
    assert!(o.tau_nm < 0.0, "friction alone");
    d.clear(DeviceId::RwY, FaultTag::TorqueLoss);
    let o = run_wheel(&mut d, 1, &mut h, 0.5);
    assert!((o.tau_motor_nm - 5e-5).abs() < 1e-12 && o.faults.is_empty());
}

#[test]
fn friction_scale_multiplies_friction() {
    let mut d = devices();
    let j = d.wheels[2].rotor_inertia_kgm2();
    let h = 500.0 * j;
    let base = d.wheels[2].step(h, ns_from_s(0.01)).tau_friction_nm;
    assert!(base < 0.0);
    d.inject(DeviceId::RwZ, FaultKind::FrictionScale { factor: 3.0 })
        .unwrap();
    let o = d.wheels[2].step(h, ns_from_s(0.01));
    assert!(
        (o.tau_friction_nm / base - 3.0).abs() < 1e-12
            && o.faults.contains(FaultTag::FrictionScale)
    );
    d.clear(DeviceId::RwZ, FaultTag::FrictionScale);
    assert_eq!(d.wheels[2].step(h, ns_from_s(0.01)).tau_friction_nm, base);
}

#[test]
fn wheel_reset_stops_the_motor_until_recommanded() {
    let mut d = devices();
    let mut h = 0.0;
    d.wheels[0].command(WheelCommand::Torque { nm: 8e-5 });
    run_wheel(&mut d, 0, &mut h, 1.0);
    d.inject(DeviceId::RwX, FaultKind::WheelReset).unwrap();
    assert!(
        !d.wheels[0].command(WheelCommand::Torque { nm: 8e-5 }),
        "ignored in reset"
    );
    let o = run_wheel(&mut d, 0, &mut h, 1.0);
    assert_eq!((o.mode, o.tau_motor_nm), (WheelMode::Off, 0.0));
    assert!(o.faults.contains(FaultTag::WheelReset));
    d.clear(DeviceId::RwX, FaultTag::WheelReset);
    let o = run_wheel(&mut d, 0, &mut h, 1.0);
    assert_eq!((o.mode, o.tau_motor_nm), (WheelMode::Idle, 0.0));
    assert!(d.wheels[0].command(WheelCommand::Torque { nm: 8e-5 }));
    let o = run_wheel(&mut d, 0, &mut h, 1.0);
    assert_eq!(o.mode, WheelMode::Torque);
    assert!((o.tau_motor_nm - 8e-5).abs() < 1e-9);
}

#[test]
fn mtq_stuck_on_and_open() {
    let mut d = devices();
    let b = Vector3::new(0.0, 30e-6, 0.0);
    let dt = ns_from_s(0.01);
    let step_n = |d: &mut Devices, cmd: [f64; 3], n: usize| {
        let mut o = d.mtq.step(&cmd, &b, dt);
        for _ in 1..n {
            o = d.mtq.step(&cmd, &b, dt);
        }
        o
    };
    step_n(&mut d, [0.1, 0.0, 0.0], 100);
    // Stuck on at full positive dipole whatever the command.
    d.inject(DeviceId::MtqX, FaultKind::MtqStuckOn { level: 1.0 })
        .unwrap();
    let o = step_n(&mut d, [-0.1, 0.0, 0.0], 100);
    assert!((o.rods[0].end_am2 - 0.2).abs() < 1e-12);
    assert!(o.faults[0].contains(FaultTag::MtqStuckOn) && o.faults[1].is_empty());
    assert!((o.torque_a_nm - o.m_a_am2.cross(&b)).norm() == 0.0);
    d.clear(DeviceId::MtqX, FaultTag::MtqStuckOn);
    let o = step_n(&mut d, [-0.1, 0.0, 0.0], 100);
    assert!((o.rods[0].end_am2 + 0.1).abs() < 1e-12);
    // Open coil: only the (negative, last polarity) remanence, at once.
    d.inject(DeviceId::MtqX, FaultKind::MtqOpen).unwrap();
    let o = step_n(&mut d, [0.15, 0.0, 0.0], 1);
    let r = DevicesConfig::default().mtq_x.residual_dipole_am2;
    assert_eq!(o.rods[0].end_am2, -r);
    assert!(o.faults[0].contains(FaultTag::MtqOpen));
    d.clear(DeviceId::MtqX, FaultTag::MtqOpen);
    let o = step_n(&mut d, [0.15, 0.0, 0.0], 100);
    assert!((o.rods[0].end_am2 - 0.15).abs() < 1e-12 && o.faults[0].is_empty());
}

#[test]
fn st_never_acquires_until_cleared() {
    let mut d = devices();
    d.inject(DeviceId::StarTracker, FaultKind::StNeverAcquires)
        .unwrap();
    let (frames, t) = st_frames(&mut d, 0, 60.0);
    assert!(frames.len() > 290);
    assert!(frames.iter().all(|o| !o.valid
        && o.value.mode == StMode::Acquiring
        && o.faults.contains(FaultTag::StNeverAcquires)));
    d.clear(DeviceId::StarTracker, FaultTag::StNeverAcquires);
    let (frames, _) = st_frames(&mut d, t, 15.0);
    let first = frames
        .iter()
        .find(|o| o.valid)
        .expect("acquires after the clear");
    let acq = first.t_meas.as_ns() - t;
    assert!(
        acq >= ns_from_s(10.0) && acq <= ns_from_s(10.4),
        "acquired after {acq} ns"
    );
}

#[test]
fn st_loses_track_and_reacquires() {
    let mut d = devices();
    let (frames, t) = st_frames(&mut d, 0, 15.0);
    assert!(frames.last().unwrap().valid);
    d.inject(
        DeviceId::StarTracker,
        FaultKind::StLosesTrack { reacquire_s: None },
    )
    .unwrap();
    let (during, t) = st_frames(&mut d, t, 5.0);
    // 5 s at 5 Hz.
    assert!(during.len() >= 24, "{} frames", during.len());
    // The first frame may still be in the latency line from before the fault.
    assert!(during[1..]
        .iter()
        .all(|o| !o.valid && o.value.mode == StMode::Acquiring));
    assert!(during
        .iter()
        .all(|o| o.faults.contains(FaultTag::StLosesTrack)));
    d.clear(DeviceId::StarTracker, FaultTag::StLosesTrack);
    let (after, _) = st_frames(&mut d, t, 15.0);
    let first = after.iter().find(|o| o.valid).expect("re-acquires");
    assert!(
        first.t_meas.as_ns() - t >= ns_from_s(10.0),
        "must redo lost-in-space"
    );
}

#[test]
fn st_wrong_solution_is_valid_but_wrong() {
    let mut d = devices();
    let (_, t) = st_frames(&mut d, 0, 12.0);
    let rot = [0.0, 0.0, std::f64::consts::PI]; // 180° about the boresight: a mis-identification
    d.inject(
        DeviceId::StarTracker,
        FaultKind::StWrongSolution { rotation_rad: rot },
    )
    .unwrap();
    let (during, t) = st_frames(&mut d, t, 3.0);
    // 3 s at 5 Hz.
    assert!(during.len() >= 14, "{} frames", during.len());
    for o in &during[1..] {
        assert!(o.valid && o.faults.contains(FaultTag::StWrongSolution));
        assert!((st_error(&d, o) - std::f64::consts::PI).abs() < 0.01);
    }
    d.clear(DeviceId::StarTracker, FaultTag::StWrongSolution);
    let (after, _) = st_frames(&mut d, t, 3.0);
    assert!(after.len() >= 14, "{} frames after the clear", after.len());
    for o in &after[1..] {
        assert!(
            o.valid && st_error(&d, o) < 20.0 * 200.0 * adcs_hil::devices::config::ARCSEC_RAD / 5.0
        );
    }
}

#[test]
fn power_cycle_of_one_device_and_of_the_unit() {
    let mut d = devices();
    let (_, t) = st_frames(&mut d, 0, 12.0);
    d.inject(DeviceId::StarTracker, FaultKind::PowerCycle)
        .unwrap();
    let mut t2 = t;
    while t2 < t + ns_from_s(3.0) {
        let o = d.star_tracker.sample(&st_truth(t2), SimTime::from_ns(t2));
        assert!(!o.fresh && !o.valid && o.faults.contains(FaultTag::PowerCycle));
        t2 += STEP;
    }
    d.clear(DeviceId::StarTracker, FaultTag::PowerCycle);
    let (after, t3) = st_frames(&mut d, t2, 12.0);
    assert!(!after.is_empty());
    let first = after
        .iter()
        .find(|o| o.valid)
        .expect("valid after reboot + acquisition");
    assert!(first.t_meas.as_ns() - t2 >= ns_from_s(10.0));

    // The whole unit: every device off; wheels coast, MTQs decay; all flagged.
    let mut h = 0.0;
    d.wheels[1].command(WheelCommand::Torque { nm: 5e-5 });
    run_wheel(&mut d, 1, &mut h, 1.0);
    d.inject(DeviceId::Unit, FaultKind::PowerCycle).unwrap();
    for dev in DeviceId::DEVICES {
        assert!(
            d.active_faults(dev).contains(FaultTag::PowerCycle),
            "{dev:?}"
        );
    }
    let (g, t4) = gyro_frames(&mut d, t3, 1.0);
    assert!(g.is_empty());
    let (m, _) = mag_frames(&mut d, t3, 1.0);
    assert!(m.is_empty());
    let o = run_wheel(&mut d, 1, &mut h, 1.0);
    assert_eq!((o.mode, o.tau_motor_nm), (WheelMode::Off, 0.0));
    let mo = d
        .mtq
        .step(&[0.2, 0.2, 0.1], &Vector3::zeros(), ns_from_s(1.0));
    assert!(mo.rods.iter().all(|r| r.end_am2.abs() < 1e-3 + 1e-12));
    d.clear(DeviceId::Unit, FaultTag::PowerCycle);
    assert!(d.active_faults(DeviceId::Unit).is_empty());
    let (g, _) = gyro_frames(&mut d, t4, 1.0);
    assert!(g.len() >= 9 && g.iter().all(|o| o.valid));
    let o = run_wheel(&mut d, 1, &mut h, 0.1);
    assert_eq!(o.mode, WheelMode::Idle, "wheel waits for a new command");
}

#[test]
fn unsupported_and_invalid_faults_are_refused() {
    let mut d = devices();
    assert!(matches!(
        d.inject(DeviceId::Gyro1, FaultKind::WheelStuck),
        Err(FaultError::NotSupported {
            device: "gyro1",
            fault: "wheel_stuck"
        })
    ));
    assert!(matches!(
        d.inject(
            DeviceId::RwX,
            FaultKind::TorqueLoss {
                remaining_fraction: 1.5
            }
        ),
        Err(FaultError::InvalidParameter {
            key: "remaining_fraction",
            ..
        })
    ));
    assert!(matches!(
        d.inject(
            DeviceId::Magnetometer,
            FaultKind::NoiseScale { factor: f64::NAN }
        ),
        Err(FaultError::InvalidParameter { .. })
    ));
    assert!(d.active_faults(DeviceId::Unit).is_empty());
}

#[test]
fn scheduled_faults_inject_and_clear_on_time() {
    let text = r#"
        [[faults]]
        device = "gyro1"
        at_s = 2.0
        duration_s = 3.0
        fault = { kind = "bias_step", bias_si = [0.1, 0.0, 0.0] }

        [[faults]]
        device = "star_tracker"
        at_s = 0.0
        fault = { kind = "st_never_acquires" }
    "#;
    let cfg: DevicesConfig = toml::from_str(text).expect("schedule parses");
    cfg.validate().expect("valid");
    let mut d = Devices::new(&cfg, &UnitQuaternion::identity(), SEED).unwrap();
    let mut t = 0;
    let mut saw_bias = (i64::MAX, i64::MIN);
    while t < ns_from_s(8.0) {
        d.apply_schedule(SimTime::from_ns(t));
        let o = d.gyro1.sample(&gyro_truth(t), SimTime::from_ns(t));
        if o.fresh && o.faults.contains(FaultTag::BiasStep) {
            saw_bias = (
                saw_bias.0.min(o.t_meas.as_ns()),
                saw_bias.1.max(o.t_meas.as_ns()),
            );
            assert!(o.value.omega_g_radps[0] > 0.08);
        }
        let s = d.star_tracker.sample(&st_truth(t), SimTime::from_ns(t));
        assert!(!s.valid && s.faults.contains(FaultTag::StNeverAcquires));
        t += STEP;
    }
    assert_eq!(saw_bias.0, ns_from_s(2.0));
    assert!(saw_bias.1 < ns_from_s(5.0) && saw_bias.1 >= ns_from_s(4.9));
    assert!(!d
        .active_faults(DeviceId::Gyro1)
        .contains(FaultTag::BiasStep));
}

#[test]
fn stuck_at_holds_the_given_value_on_every_sensor() {
    // The twin gets the same calls without the faults; each sensor keeps measuring under a
    // stuck-at (same noise draws), so after the clear it is bit-identical to the twin.
    let (mut d, mut twin) = (devices(), devices());
    let (_, t) = gyro_frames(&mut d, 0, 1.0);
    let _ = gyro_frames(&mut twin, 0, 1.0);
    let w = [0.01, -0.02, 0.03];
    d.inject(DeviceId::Gyro1, FaultKind::StuckAt { value_si: w })
        .unwrap();
    let (during, t1) = gyro_frames(&mut d, t, 2.0);
    let _ = gyro_frames(&mut twin, t, 2.0);
    assert!(during.len() >= 19);
    for o in &during {
        assert_eq!(o.value.omega_g_radps, Vector3::from(w));
        assert!(o.valid && o.faults.contains(FaultTag::StuckAt));
    }
    d.clear(DeviceId::Gyro1, FaultTag::StuckAt);
    let (after, _) = gyro_frames(&mut d, t1, 2.0);
    let (twin_after, _) = gyro_frames(&mut twin, t1, 2.0);
    // 2 s at 10 Hz.
    assert!(after.len() >= 19, "{} frames after the clear", after.len());
    assert!(after.iter().all(|o| o.faults.is_empty()));
    assert_gyro_matches_twin(&after, &twin_after, 0.0);
    after.iter().for_each(assert_gyro_tracks_truth);

    let b = [1e-5, 2e-5, -3e-5];
    d.inject(DeviceId::Magnetometer, FaultKind::StuckAt { value_si: b })
        .unwrap();
    let (during, t) = mag_frames(&mut d, 0, 1.0);
    let _ = mag_frames(&mut twin, 0, 1.0);
    // 1 s at 10 Hz from t = 0: frames at 0, 0.1, …, 0.9 s.
    assert!(during.len() >= 10, "{} frames", during.len());
    assert!(during.iter().all(|o| o.value.b_m_t == Vector3::from(b)));
    d.clear(DeviceId::Magnetometer, FaultTag::StuckAt);
    let (after, _) = mag_frames(&mut d, t, 1.0);
    let (twin_after, _) = mag_frames(&mut twin, t, 1.0);
    assert!(after.len() >= 9, "{} frames after the clear", after.len());
    assert_eq!(after.len(), twin_after.len());
    for (o, w) in after.iter().zip(&twin_after) {
        assert_eq!((o.value, o.seq, o.t_meas), (w.value, w.seq, w.t_meas));
        assert!(o.faults.is_empty());
    }
    // 1e-6 T is 10 σ of the 100 nT noise.
    let o = after.last().unwrap();
    assert!((o.value.b_m_t - mag_truth(o.t_meas.as_ns()).b_a_t).norm() < 1e-6);

    // Star tracker: valid-flagged output at the given quaternion even before acquisition.
    let v = [0.6, 0.0, 0.0];
    d.inject(DeviceId::StarTracker, FaultKind::StuckAt { value_si: v })
        .unwrap();
    let (during, t) = st_frames(&mut d, 0, 2.0);
    let _ = st_frames(&mut twin, 0, 2.0);
    let want = adcs_hil::devices::star_tracker::stuck_quaternion(&Vector3::from(v));
    assert!((want.w - 0.8).abs() < 1e-12);
    // 5 Hz, 0.2 s latency: frames measured at 0, 0.2, …, 1.6 s arrive within the 2 s.
    assert!(during.len() >= 9, "{} frames", during.len());
    for o in &during[1..] {
        assert!(o.valid && (o.value.q_st_i.angle_to(&want)) < 1e-12);
    }
    d.clear(DeviceId::StarTracker, FaultTag::StuckAt);
    let (after, _) = st_frames(&mut d, t, 12.0);
    let (twin_after, _) = st_frames(&mut twin, t, 12.0);
    let o = after.iter().rev().find(|o| o.valid).expect("tracks");
    assert!(st_error(&d, o) < 1e-2);
    // The frames measured after the clear are the twin's.
    let t_clear = t;
    assert_eq!(after.len(), twin_after.len());
    let mut n = 0;
    for (o, w) in after.iter().zip(&twin_after) {
        if o.t_meas.as_ns() >= t_clear {
            assert_eq!(
                (o.value, o.valid, o.seq, o.t_meas),
                (w.value, w.valid, w.seq, w.t_meas)
            );
            n += 1;
        }
    }
    assert!(n >= 55, "{n} frames compared");
}

#[test]
fn gyro_range_limit_clips_at_the_new_range() {
    let (mut d, mut twin) = (devices(), devices());
    let (_, t) = gyro_frames(&mut d, 0, 1.0);
    let _ = gyro_frames(&mut twin, 0, 1.0);
    // The truth has |ω_z| = 0.015 rad/s and |ω_y| up to 0.02: a 5 mrad/s range clips both.
    d.inject(
        DeviceId::Gyro1,
        FaultKind::GyroRangeLimit { range_radps: 0.005 },
    )
    .unwrap();
    let (during, t1) = gyro_frames(&mut d, t, 3.0);
    let _ = gyro_frames(&mut twin, t, 3.0);
    // 3 s at 10 Hz.
    assert!(during.len() >= 29, "{} frames", during.len());
    for o in &during[1..] {
        // Angle-register quantisation adds at most one count per interval.
        assert!(
            o.value
                .omega_g_radps
                .iter()
                .all(|x| x.abs() <= 0.005 + 2e-4),
            "{:?}",
            o.value
        );
        assert!(o.faults.contains(FaultTag::GyroRangeLimit));
    }
    assert!(during[1..]
        .iter()
        .all(|o| (o.value.omega_g_radps.z + 0.005).abs() < 2e-4));
    d.clear(DeviceId::Gyro1, FaultTag::GyroRangeLimit);
    let (after, _) = gyro_frames(&mut d, t1, 2.0);
    let (twin_after, _) = gyro_frames(&mut twin, t1, 2.0);
    assert!(after.len() >= 19, "{} frames after the clear", after.len());
    assert!(after.iter().all(|o| o.faults.is_empty()));
    // Same noise draws as the twin; the clipped intervals leave only a different residue (less
    // than one quantum) in the angle register: within one quantum per period of the twin, and
    // tracking the truth (Z within 4.8e-3 of −0.015 + 1e-3 bias).
    assert_gyro_matches_twin(&after, &twin_after, one_count_radps() * 1.01);
    after.iter().for_each(assert_gyro_tracks_truth);
    let o = after.last().unwrap();
    assert!(
        (o.value.omega_g_radps.z + 0.015).abs() < 5e-3,
        "{:?}",
        o.value
    );
}

#[test]
fn wheel_held_keeps_the_speed_whatever_the_command() {
    let mut d = devices();
    let mut h = 0.0;
    d.wheels[2].command(WheelCommand::Speed { radps: 300.0 });
    run_wheel(&mut d, 2, &mut h, 30.0);
    let h0 = h;
    d.inject(DeviceId::RwZ, FaultKind::WheelHeld).unwrap();
    d.wheels[2].command(WheelCommand::Speed { radps: -300.0 });
    let o = run_wheel(&mut d, 2, &mut h, 10.0);
    assert_eq!(o.mode, WheelMode::Held);
    assert!(o.faults.contains(FaultTag::WheelHeld));
    assert_eq!(o.tau_nm, 0.0);
    assert!((h - h0).abs() < 1e-15, "speed held: {h} vs {h0}");
    d.clear(DeviceId::RwZ, FaultTag::WheelHeld);
    run_wheel(&mut d, 2, &mut h, 60.0);
    assert!(
        h / d.wheels[2].rotor_inertia_kgm2() < -250.0,
        "follows the command again"
    );
}

#[test]
fn st_loses_track_with_its_own_reacquisition_time() {
    let mut d = devices();
    let (_, t) = st_frames(&mut d, 0, 15.0);
    d.inject(
        DeviceId::StarTracker,
        FaultKind::StLosesTrack {
            reacquire_s: Some(2.0),
        },
    )
    .unwrap();
    let (during, t) = st_frames(&mut d, t, 3.0);
    assert!(during.len() >= 14, "{} frames", during.len());
    assert!(during[1..].iter().all(|o| !o.valid));
    d.clear(DeviceId::StarTracker, FaultTag::StLosesTrack);
    let (after, t_end) = st_frames(&mut d, t, 5.0);
    let first = after.iter().find(|o| o.valid).expect("re-acquires");
    let acq = first.t_meas.as_ns() - t;
    let t = t_end;
    assert!(
        acq >= ns_from_s(2.0) && acq <= ns_from_s(2.4),
        "re-acquired after {acq} ns"
    );
    // The override is one-shot: a later loss takes the configured 10 s again.
    d.inject(
        DeviceId::StarTracker,
        FaultKind::StLosesTrack { reacquire_s: None },
    )
    .unwrap();
    let (_, t) = st_frames(&mut d, t, 1.0);
    d.clear(DeviceId::StarTracker, FaultTag::StLosesTrack);
    let (after, _) = st_frames(&mut d, t, 12.0);
    let first = after.iter().find(|o| o.valid).expect("re-acquires");
    assert!(first.t_meas.as_ns() - t >= ns_from_s(10.0));
}
