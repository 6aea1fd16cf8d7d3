//! Geometry tests (issue 5 "must show"): the star tracker is invalid inside each exclusion
//! cone and above the rate limit and valid outside; the magnetorquer torque is m × B exactly
//! (eq. A13); a wheel never exceeds its torque or momentum limit in a saturating manoeuvre.

mod common;

use adcs_hil::constants::{MOON_RADIUS_M, WGS84_A_M as EARTH_RADIUS_M};
use adcs_hil::devices::config::{
    MagnetorquerConfig, ReactionWheelConfig, StarTrackerConfig, DEG_RAD,
};
use adcs_hil::devices::magnetorquer::MagnetorquerSet;
use adcs_hil::devices::reaction_wheel::{ReactionWheel, WheelCommand};
use adcs_hil::devices::star_tracker::{blocked, StTruth, StarTracker};
use adcs_hil::devices::DeviceId;
use adcs_hil::time::ns_from_s;
use adcs_hil::time::SimTime;
use common::check::Worst;
use nalgebra::{Unit, UnitQuaternion, Vector3};

const R_SC: f64 = 6_878_000.0; // 500 km altitude
const SUN_DIST: f64 = 1.496e11;
const MOON_DIST: f64 = 3.844e8;

/// An ECI direction at angle `angle` from `from` (unit), rotated about `about` (⊥ `from`).
fn tilt(from: &Vector3<f64>, about: &Vector3<f64>, angle: f64) -> Vector3<f64> {
    UnitQuaternion::from_axis_angle(&Unit::new_normalize(*about), angle) * from
}

/// Attitude q_a_i that points A +Z (= the boresight with the default mounting) at `dir_i`.
fn point_boresight(dir_i: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::z(), dir_i)
        .expect("not antiparallel")
        .inverse()
}

/// Base scene: spacecraft on +X, boresight towards ECI +Z (90° from nadir), Sun along +Y,
/// Moon along −Y: nothing blinds.
fn scene() -> StTruth {
    StTruth {
        q_a_i: point_boresight(&Vector3::z()),
        omega_a_radps: Vector3::zeros(),
        r_sc_gcrf_m: Vector3::new(R_SC, 0.0, 0.0),
        sun_gcrf_m: Vector3::new(0.0, SUN_DIST, 0.0),
        moon_gcrf_m: Vector3::new(0.0, -MOON_DIST, 0.0),
    }
}

fn tracker() -> (StarTracker, StarTrackerConfig) {
    // Plenty of stars (Poisson mean 60): the star count never limits validity here.
    let cfg = StarTrackerConfig {
        mean_star_count: 60.0,
        ..StarTrackerConfig::default()
    };
    (
        StarTracker::new(&cfg, &UnitQuaternion::identity(), 1, 0.0),
        cfg,
    )
}

/// Runs the tracker on `truth` from `t0` for `secs`, returning the (valid, invalid) counts of
/// the frames measured in that window (frames still in the latency line from before are not
/// counted) and the end time.
fn run(st: &mut StarTracker, truth: &StTruth, t0: i64, secs: f64) -> (usize, usize, i64) {
    let step = ns_from_s(0.05);
    let mut t = t0;
    let (mut v, mut inv) = (0, 0);
    while t < t0 + ns_from_s(secs) {
        let o = st.sample(truth, SimTime::from_ns(t));
        if o.fresh && o.t_meas.as_ns() >= t0 {
            if o.valid {
                v += 1;
            } else {
                inv += 1;
            }
        }
        t += step;
    }
    (v, inv, t)
}

#[test]
fn star_tracker_exclusion_cones_and_rate_limit() {
    let (mut st, cfg) = tracker();
    let base = scene();
    assert_eq!(st.blocking(&base), 0);
    // Acquire (10 s lost-in-space), then all frames valid.
    let (_, _, t) = run(&mut st, &base, 0, cfg.acquisition_time_s + 1.0);
    let (v, inv, mut t) = run(&mut st, &base, t, 5.0);
    assert!(v >= 24 && inv == 0, "valid {v} invalid {inv}");

    let z = Vector3::z();
    let margin = 0.5 * DEG_RAD;
    // Each case: (scene inside the cone, scene just outside, bit).
    let mut cases: Vec<(StTruth, StTruth, u8, &str)> = Vec::new();

    // Sun: move the Sun to within/just outside the 30° cone around the boresight.
    for (ang, inside) in [
        (cfg.sun_exclusion_rad - margin, true),
        (cfg.sun_exclusion_rad + margin, false),
    ] {
        let mut s = base;
        s.sun_gcrf_m = base.r_sc_gcrf_m + SUN_DIST * tilt(&z, &Vector3::y(), ang);
        if inside {
            cases.push((s, base, blocked::SUN, "sun"));
        } else {
            cases.last_mut().unwrap().1 = s;
        }
    }
    // Earth: tilt the boresight towards nadir (−X) until it is within limb + 10°.
    let limb = (EARTH_RADIUS_M / R_SC).asin();
    let nadir = -Vector3::x();
    for (ang, inside) in [
        (limb + cfg.earth_limb_exclusion_rad - margin, true),
        (limb + cfg.earth_limb_exclusion_rad + margin, false),
    ] {
        let mut s = base;
        s.q_a_i = point_boresight(&tilt(&nadir, &Vector3::y(), ang));
        if inside {
            cases.push((s, base, blocked::EARTH, "earth"));
        } else {
            cases.last_mut().unwrap().1 = s;
        }
    }
    // Moon: place the Moon near the boresight (limb radius + 10°).
    let m_limb = (MOON_RADIUS_M / MOON_DIST).asin();
    for (ang, inside) in [
        (m_limb + cfg.moon_exclusion_rad - margin, true),
        (m_limb + cfg.moon_exclusion_rad + margin, false),
    ] {
        let mut s = base;
        s.moon_gcrf_m = base.r_sc_gcrf_m + MOON_DIST * tilt(&z, &Vector3::x(), ang);
        if inside {
            cases.push((s, base, blocked::MOON, "moon"));
        } else {
            cases.last_mut().unwrap().1 = s;
        }
    }
    // Rate: 0.21 deg/s vs 0.19 deg/s (limit 0.2 deg/s, paper §6).
    {
        let mut fast = base;
        fast.omega_a_radps = Vector3::new(0.0, 0.21 * DEG_RAD, 0.0);
        let mut slow = base;
        slow.omega_a_radps = Vector3::new(0.19 * DEG_RAD, 0.0, 0.0);
        cases.push((fast, slow, blocked::RATE, "rate"));
    }

    for (inside, outside, bit, name) in cases {
        assert_eq!(st.blocking(&inside), bit, "{name}: inside the cone");
        assert_eq!(st.blocking(&outside), 0, "{name}: just outside the cone");
        // Outside the cone the tracker keeps tracking: every frame valid.
        let (v, inv, t1) = run(&mut st, &outside, t, 3.0);
        assert!(
            v >= 14 && inv == 0,
            "{name} outside: valid {v} invalid {inv}"
        );
        // Inside: every frame invalid, with the reason in the frame.
        let (v, inv, t2) = run(&mut st, &inside, t1, 3.0);
        assert!(
            v == 0 && inv >= 14,
            "{name} inside: valid {v} invalid {inv}"
        );
        let o = st.sample(&inside, SimTime::from_ns(t2));
        assert!(
            !o.valid && o.value.blocked & bit != 0 && o.value.star_count == 0,
            "{name}"
        );
        // Back outside: lost in space again; the first valid frame comes one acquisition time
        // (within a frame period) after the first good frame.
        let step = ns_from_s(0.05);
        let period = ns_from_s(cfg.sample_period_s);
        let mut t3 = t2 + step;
        let first_valid = loop {
            let o = st.sample(&outside, SimTime::from_ns(t3));
            if o.fresh && o.valid {
                break o.t_meas.as_ns();
            }
            t3 += step;
            assert!(t3 < t2 + ns_from_s(60.0), "{name}: never re-acquired");
        };
        let acq = first_valid - t2;
        let acq_ns = ns_from_s(cfg.acquisition_time_s);
        assert!(
            acq >= acq_ns && acq <= acq_ns + 2 * period,
            "{name}: re-acquired after {acq} ns"
        );
        t = t3 + step;
    }
}

#[test]
fn mtq_torque_is_m_cross_b_exactly() {
    // A non-trivial S → A rotation so that the frame change is exercised.
    let q_a_s = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.1);
    let cfgs = [
        MagnetorquerConfig::mtq200_20([1.0, 0.0, 0.0]),
        MagnetorquerConfig::mtq200_20([0.0, 1.0, 0.0]),
        MagnetorquerConfig::mtq200_10s([0.0, 0.0, 1.0]),
    ];
    let mut set = MagnetorquerSet::new([&cfgs[0], &cfgs[1], &cfgs[2]], &q_a_s);
    let dt = ns_from_s(0.01);
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    for _ in 0..10_000 {
        let cmd = [0.25 * next(), 0.25 * next(), 0.12 * next()];
        let b = Vector3::new(next(), next(), next()) * 50e-6;
        let o = set.step(&cmd, &b, dt);
        // Eq. A13 on the returned dipole, bit for bit.
        let t = o.m_a_am2.cross(&b);
        for i in 0..3 {
            assert_eq!(o.torque_a_nm[i].to_bits(), t[i].to_bits());
        }
        assert!((o.m_a_am2 - q_a_s * o.m_s_am2).norm() < 1e-15);
        for (r, rod) in o.rods.iter().zip(set.rods()) {
            assert!(r.mean_am2.abs() <= rod.max_dipole_am2());
            assert!(r.target_am2.abs() <= rod.max_dipole_am2());
        }
    }
    // Steady state with an identity mounting: m = (0.2, 0, 0) A·m², B = (0, 30, 0) µT ⇒
    // T = (0, 0, 6e-6) N·m.
    let mut set = MagnetorquerSet::new([&cfgs[0], &cfgs[1], &cfgs[2]], &UnitQuaternion::identity());
    let b = Vector3::new(0.0, 30e-6, 0.0);
    let mut o = set.step(&[0.2, 0.0, 0.0], &b, dt);
    for _ in 0..1000 {
        o = set.step(&[0.2, 0.0, 0.0], &b, dt);
    }
    assert!((o.m_s_am2 - Vector3::new(0.2, 0.0, 0.0)).norm() < 1e-16);
    assert!((o.torque_a_nm - Vector3::new(0.0, 0.0, 6e-6)).norm() < 1e-20);
    // Saturation and 1 mA·m² quantization of the command.
    let o = set.step(&[0.5, -0.0304, 0.10049], &b, dt);
    assert_eq!(o.rods[0].target_am2, 0.2);
    assert!((o.rods[1].target_am2 + 0.030).abs() < 1e-15);
    assert_eq!(o.rods[2].target_am2, 0.1);
}

#[test]
fn mtq_rl_rise_decay_and_residual() {
    let cfg = MagnetorquerConfig::mtq200_20([1.0, 0.0, 0.0]);
    let tau = cfg.time_constant_s;
    let mut set = MagnetorquerSet::new([&cfg, &cfg, &cfg], &UnitQuaternion::identity());
    let b = Vector3::zeros();
    let dt = ns_from_s(tau / 100.0);
    // After one time constant: 1 − e⁻¹ of the command.
    let mut o = set.step(&[0.2, 0.0, 0.0], &b, dt);
    for _ in 1..100 {
        o = set.step(&[0.2, 0.0, 0.0], &b, dt);
    }
    let want = 0.2 * (1.0 - (-1.0f64).exp());
    assert!(
        (o.rods[0].end_am2 - want).abs() < 1e-12,
        "{} vs {want}",
        o.rods[0].end_am2
    );
    for _ in 0..5000 {
        set.step(&[0.2, 0.0, 0.0], &b, dt);
    }
    // Switched off: decays to the positive residual with the same time constant.
    for _ in 0..100 {
        o = set.step(&[0.0, 0.0, 0.0], &b, dt);
    }
    let r = cfg.residual_dipole_am2;
    let want = r + (0.2 - r) * (-1.0f64).exp();
    assert!(
        (o.rods[0].end_am2 - want).abs() < 1e-12,
        "{} vs {want}",
        o.rods[0].end_am2
    );
    for _ in 0..6000 {
        o = set.step(&[0.0, 0.0, 0.0], &b, dt);
    }
    assert!((o.rods[0].end_am2 - r).abs() < 1e-15);
    assert!((set.dipole_s_am2()[0] - r).abs() < 1e-15);
}

/// Saturating manoeuvres of the plant-integrated wheel momentum (h += τ Δ, as the plant does
/// for a torque held over a step): torque mode far beyond the limit, then a speed set-point
/// beyond the top speed, both directions, for every step |τ_motor| ≤ τ_max and |h| ≤ h_max.
#[test]
fn wheel_never_exceeds_torque_or_momentum_limit() {
    let cfg = ReactionWheelConfig::default();
    let mut w = ReactionWheel::new(DeviceId::RwX, &cfg);
    let dt_s = 0.01;
    let dt = ns_from_s(dt_s);
    let mut h = 0.0f64;
    let mut reached = Worst::new("|h| (N m s)");
    let phases = [
        (WheelCommand::Torque { nm: 1.0 }, 90.0),
        (WheelCommand::Torque { nm: -1.0 }, 150.0),
        (WheelCommand::Speed { radps: 3000.0 }, 150.0),
        (WheelCommand::Speed { radps: -3000.0 }, 150.0),
        (WheelCommand::Acceleration { radps2: 100.0 }, 150.0),
    ];
    for (cmd, secs) in phases {
        assert!(w.command(cmd));
        for _ in 0..(secs / dt_s) as usize {
            let o = w.step(h, dt);
            assert!(
                o.tau_motor_nm.abs() <= cfg.max_torque_nm,
                "{cmd:?}: motor {}",
                o.tau_motor_nm
            );
            h += o.tau_nm * dt_s;
            assert!(
                h.abs() <= cfg.max_momentum_nms * (1.0 + 1e-12),
                "{cmd:?}: h {h}"
            );
            reached.push(h.abs());
        }
    }
    // The manoeuvre really saturated (reached the momentum limit).
    let reached = reached.finite_max();
    assert!(reached > 0.999 * cfg.max_momentum_nms, "reached {reached}");
}

#[test]
fn wheel_speed_loop_tracks_and_friction_spins_down() {
    let cfg = ReactionWheelConfig::default();
    let j = cfg.rotor_inertia_kgm2;
    let mut w = ReactionWheel::new(DeviceId::RwY, &cfg);
    let dt_s = 0.01;
    let dt = ns_from_s(dt_s);
    let mut h = 0.0;
    let target = 3000.0 * std::f64::consts::PI / 30.0; // 3000 rpm
    w.command(WheelCommand::Speed { radps: target });
    // Torque-limited ramp: 0.1 mN·m / J = 17.5 rad/s² → 314 rad/s in ~18 s.
    let mut o = w.step(h, dt);
    for _ in 0..3000 {
        o = w.step(h, dt);
        h += o.tau_nm * dt_s;
    }
    assert!((h / j - target).abs() < 0.05, "speed {} vs {target}", h / j);
    // Telemetry quantized to 1 rpm.
    let q = cfg.speed_quantization_radps;
    assert!((o.speed_meas_radps / q - (o.speed_meas_radps / q).round()).abs() < 1e-9);
    // Idle: friction alone decelerates, never reversing.
    w.command(WheelCommand::Idle);
    let h0 = h;
    for _ in 0..100_000 {
        let o = w.step(h, dt);
        assert_eq!(o.tau_motor_nm, 0.0);
        assert!(o.tau_friction_nm <= 0.0);
        h += o.tau_nm * dt_s;
        assert!(h >= 0.0);
    }
    assert!(h < 0.9 * h0, "friction spin-down: {h} of {h0}");
}

/// MTQ → magnetometer interference: with the coils on, the reading carries the coupling
/// matrix times the dipole; switched off, the error decays with the coil time constant, so a
/// sample taken before the iADCS "MTQ relax time" is corrupted and one after it is not.
#[test]
fn mtq_interference_makes_the_relax_time_matter() {
    use adcs_hil::devices::config::MagnetometerConfig;
    use adcs_hil::devices::magnetometer::{MagTruth, Magnetometer};
    let mcfg = MagnetometerConfig {
        sample_period_s: 0.001,
        ..MagnetometerConfig::default()
    };
    let mut mag = Magnetometer::new(&mcfg, &UnitQuaternion::identity(), 5, 0.0);
    let cfgs = [
        MagnetorquerConfig::mtq200_20([1.0, 0.0, 0.0]),
        MagnetorquerConfig::mtq200_20([0.0, 1.0, 0.0]),
        MagnetorquerConfig::mtq200_10s([0.0, 0.0, 1.0]),
    ];
    let mut set = MagnetorquerSet::new([&cfgs[0], &cfgs[1], &cfgs[2]], &UnitQuaternion::identity());
    let b = Vector3::new(20e-6, -10e-6, 30e-6);
    let dt = ns_from_s(0.001);
    let mut t = 0;
    let mut read = |set: &mut MagnetorquerSet, cmd: [f64; 3], t: &mut i64| {
        let o = mag.sample(
            &MagTruth {
                b_a_t: b,
                m_mtq_s_am2: set.dipole_s_am2(),
            },
            SimTime::from_ns(*t),
        );
        set.step(&cmd, &b, dt);
        *t += dt;
        o.value.b_m_t
    };
    let on = [0.2, -0.2, 0.1];
    let mut r = Vector3::zeros();
    for _ in 0..500 {
        r = read(&mut set, on, &mut t);
    }
    // Coils on: reading = B + C m (2e-4 T per A·m² on the diagonal) within noise.
    let c = mcfg.mtq_coupling_t_per_am2[0][0];
    let expect_on = b + Vector3::new(0.2, -0.2, 0.1) * c;
    assert!((r - expect_on).norm() < 1e-6, "{r:?} vs {expect_on:?}");
    // Switch off and sample 1 ms later: still tens of µT off.
    let early = read(&mut set, [0.0; 3], &mut t);
    assert!(
        (early - b).norm() > 20e-6,
        "early error {:e}",
        (early - b).norm()
    );
    // After 5 time constants (100 ms) only the core remanence (≈ 0.2 µT) and noise remain.
    for _ in 0..100 {
        read(&mut set, [0.0; 3], &mut t);
    }
    let late = read(&mut set, [0.0; 3], &mut t);
    let residual = Vector3::new(1e-3, -1e-3, 0.5e-3) * c;
    assert!(
        (late - b - residual).norm() < 1e-6,
        "late error {:e}",
        (late - b).norm()
    );
}

/// Noise-free gyro: mounting, scale factor, misalignment, saturation and the integrating
/// output (mean rate over each interval, quantization residue carried, not lost).
#[test]
fn gyro_mounting_scale_misalignment_range_and_integration() {
    use adcs_hil::devices::config::GyroConfig;
    use adcs_hil::devices::gyro::{Gyro, GyroTruth};
    let half = std::f64::consts::FRAC_1_SQRT_2;
    let cfg = GyroConfig {
        // q_sensor_s = +90° about z: a rate about S +x reads on sensor +y.
        mount_q_sensor_s: [half, 0.0, 0.0, half],
        initial_bias_radps: [0.0; 3],
        bias_instability_radps: [0.0; 3],
        arw_rad_per_sqrt_s: [0.0; 3],
        scale_factor_error_ppm: [0.0, 2000.0, 0.0],
        misalignment_rad: [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.01, 0.0]],
        ..GyroConfig::default()
    };
    let q_sensor_s = adcs_hil::devices::unit_quaternion_wxyz(&cfg.mount_q_sensor_s);
    assert!((q_sensor_s * Vector3::x() - Vector3::y()).norm() < 1e-15);
    let mut g = Gyro::new(DeviceId::Gyro1, &cfg, &UnitQuaternion::identity(), 0, 0.0);
    let dt = ns_from_s(0.01);
    let w = 0.05;
    let truth = GyroTruth {
        omega_a_radps: Vector3::new(w, 0.0, 0.0),
    };
    let (mut sum, mut n) = (Vector3::zeros(), 0.0);
    for k in 0..10_000 {
        let o = g.sample(&truth, SimTime::from_ns(k * dt));
        if o.fresh {
            sum += o.value.omega_g_radps;
            n += 1.0;
        }
    }
    let mean = sum / n;
    // Sensor y = (1 + 2000 ppm) w; sensor z picks up 0.01 of sensor y.
    assert!((mean[1] - w * 1.002).abs() < 2e-6, "{mean:?}");
    assert!((mean[2] - 0.01 * w).abs() < 2e-6, "{mean:?}");
    assert!(mean[0].abs() < 2e-6);
    // Saturation at the range.
    let fast = GyroTruth {
        omega_a_radps: Vector3::new(10.0, 0.0, 0.0),
    };
    let mut last = None;
    for k in 10_000..10_200 {
        let o = g.sample(&fast, SimTime::from_ns(k * dt));
        if o.fresh {
            last = Some(o);
        }
    }
    let o = last.unwrap();
    assert!(
        (o.value.omega_g_radps[1] - cfg.range_radps).abs() < 2e-3,
        "{:?}",
        o.value
    );
}

#[test]
fn magnetometer_saturates_and_quantizes() {
    use adcs_hil::devices::config::MagnetometerConfig;
    use adcs_hil::devices::magnetometer::{MagTruth, Magnetometer};
    let cfg = MagnetometerConfig {
        noise_sigma_t: [0.0; 3],
        ..MagnetometerConfig::default()
    };
    let mut m = Magnetometer::new(&cfg, &UnitQuaternion::identity(), 0, 0.0);
    let o = m.sample(
        &MagTruth {
            b_a_t: Vector3::new(1e-3, -2e-3, 12.345_678e-6),
            m_mtq_s_am2: Vector3::zeros(),
        },
        SimTime::ZERO,
    );
    assert_eq!(o.value.b_m_t[0], cfg.range_t);
    assert_eq!(o.value.b_m_t[1], -cfg.range_t);
    let q = cfg.quantization_t;
    assert_eq!(o.value.b_m_t[2], (12.345_678e-6 / q).round() * q);
}
