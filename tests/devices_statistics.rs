//! Statistical tests of the sensor noise models (issue 5 "must show"): the Allan deviation of a
//! long static gyro record recovers the configured ARW and bias instability within 10 %, and
//! the star-tracker and magnetometer error standard deviations are within 5 % of the
//! configuration. Fixed seeds; tolerances are several times the expected sampling spread,
//! stated at each test.
// Axis loops index several per-axis arrays at once.
#![allow(clippy::needless_range_loop)]

mod common;

use adcs_hil::devices::config::{GyroConfig, MagnetometerConfig, StarTrackerConfig};
use adcs_hil::devices::gyro::{gm_allan_variance_shape, Gyro, GyroTruth, GM_ADEV_PEAK_FACTOR};
use adcs_hil::devices::magnetometer::{MagTruth, Magnetometer};
use adcs_hil::devices::star_tracker::{StTruth, StarTracker};
use adcs_hil::devices::DeviceId;
use adcs_hil::time::ns_from_s;
use adcs_hil::time::SimTime;
use common::allan::{fit_avar, log_cluster_sizes, overlapping_avar};
use common::check::{finite, max_of, Worst};
use nalgebra::{UnitQuaternion, Vector3};

const SEED: u64 = 20180112; // PicSat launch date

/// A static record of `n` gyro outputs (one per sample period) from the default PicSat gyro.
fn static_gyro_record(cfg: &GyroConfig, n: usize, seed: u64) -> [Vec<f64>; 3] {
    let mut g = Gyro::new(DeviceId::Gyro1, cfg, &UnitQuaternion::identity(), seed, 0.0);
    let truth = GyroTruth {
        omega_a_radps: Vector3::zeros(),
    };
    let period = ns_from_s(cfg.sample_period_s);
    let mut out = [
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    ];
    g.sample(&truth, SimTime::from_ns(0));
    let mut k: i64 = 1;
    while out[0].len() < n {
        let o = g.sample(&truth, SimTime::from_ns(k * period));
        assert!(o.fresh && o.valid);
        for i in 0..3 {
            out[i].push(o.value.omega_g_radps[i]);
        }
        k += 1;
    }
    out
}

/// Allan variance of a first-order Gauss-Markov process of stationary variance 1 and
/// correlation time T at τ = x T, written here from the literature rather than taken from the
/// crate (the Markov / correlated-noise term of IEEE Std 952-1997 Annex C, also in El-Sheimy,
/// Hou & Niu, "Analysis and modeling of inertial sensors using Allan variance", IEEE Trans.
/// Instrum. Meas. 57, 2008): AVAR = (q_c T)²/τ · [1 − T/(2τ) (3 − 4e^{−τ/T} + e^{−2τ/T})],
/// with q_c² = 2σ²/T for the stationary variance σ² (the gyro's bias model, gyro.rs header).
fn gauss_markov_avar(x: f64) -> f64 {
    (2.0 / x) * (1.0 - (3.0 - 4.0 * (-x).exp() + (-2.0 * x).exp()) / (2.0 * x))
}

/// Maximum of √[`gauss_markov_avar`] (golden-section search): the peak Allan deviation of a
/// unit-variance Gauss-Markov process, and where it lies (x = τ/T).
fn gauss_markov_adev_peak() -> (f64, f64) {
    let f = |x: f64| gauss_markov_avar(x).sqrt();
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (0.5, 5.0);
    while b - a > 1e-9 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    (f(x), x)
}

#[test]
fn gauss_markov_peak_factor_matches_the_literature_and_the_crate() {
    let (peak, x) = gauss_markov_adev_peak();
    println!("Gauss-Markov ADEV peak {peak:.7} σ at τ = {x:.4} T");
    // The literature's 0.437 q_c √T at τ ≈ 1.89 T (q_c √T = √2 σ), to its 3 digits.
    assert!(
        (peak / (0.437 * 2f64.sqrt()) - 1.0).abs() < 1.5e-3,
        "{peak}"
    );
    assert!((x - 1.89).abs() < 0.01, "{x}");
    // What the gyro uses to set σ_b from the configured bias instability.
    assert!(
        (GM_ADEV_PEAK_FACTOR - peak).abs() < 1e-6,
        "{GM_ADEV_PEAK_FACTOR}"
    );
    for x in [0.05, 0.5, 1.0, 1.9, 5.0, 50.0] {
        let (ours, crate_) = (gauss_markov_avar(x), gm_allan_variance_shape(x));
        assert!(
            (crate_ / ours - 1.0).abs() < 1e-9,
            "x = {x}: {crate_} vs {ours}"
        );
    }
}

/// Allan-deviation recovery of ARW (N) and bias instability (B) for the default gyro
/// (ARW 0.3 deg/√h on X/Y, 0.9 on Z; B = 10 deg/h with T = 100 s; 16-bit quantization).
///
/// Record: 2e6 samples at 10 Hz (2e5 s ≈ 2.3 days, 2000 correlation times). Expected spread
/// (1σ): ADEV at τ = 1 s from ≈ 2e5 independent clusters, < 0.3 %; the Gauss-Markov
/// amplitude, set by ≈ 2000 correlation times, ≈ 1.6 % on σ_b (2 % for the peak read off the
/// curve); so 10 % is ≥ 5σ. Measured over 10 seeds: see the report of the devices branch.
///
/// The bias-instability checks do not use the crate's Gauss-Markov constants (with which the
/// gyro sets σ_b, so an error in them would cancel): the fit uses [`gauss_markov_avar`] and
/// [`gauss_markov_adev_peak`], and on every axis, Z included, the configured ARW (N²/τ) and
/// quantization (3 (q²/12) / τ², IEEE 952 Annex C) contributions are subtracted from the
/// measured curve and its remaining peak is compared with B: for a first-order Gauss-Markov
/// bias the Allan-deviation peak *is* the bias instability, whatever constant links it to σ_b.
/// Over seeds 1…10 that remaining peak came within −5.6 … +3.2 % of B (Z: −5.6 … +1.8 %), at
/// τ = 158 or 200 s.
#[test]
fn gyro_allan_deviation_recovers_arw_and_bias_instability() {
    let cfg = GyroConfig::default();
    let dt = cfg.sample_period_s;
    let n = 2_000_000;
    let rec = static_gyro_record(&cfg, n, SEED);
    let ms = log_cluster_sizes(n / 20, 10);
    let t_c = cfg.bias_correlation_time_s;
    let (gm_peak, _) = gauss_markov_adev_peak();
    for axis in 0..3 {
        let avar = overlapping_avar(&rec[axis], dt, &ms);
        let n_cfg = cfg.arw_rad_per_sqrt_s[axis];
        let b_cfg = cfg.bias_instability_radps[axis];

        // IEEE 952 Annex C: weighted least squares of the term amplitudes (quantization,
        // angle random walk, Gauss-Markov bias with its configured correlation time).
        let q_term = |tau: f64| 1.0 / (tau * tau);
        let arw_term = |tau: f64| 1.0 / tau;
        let gm_term = |tau: f64| gauss_markov_avar(tau / t_c);
        let c = fit_avar(&avar, &[&q_term, &arw_term, &gm_term]);
        let n_fit = c[1].sqrt();
        let b_fit = c[2].sqrt() * gm_peak;

        // Model-free reading of the same curve: ADEV at τ = 1 s (the ARW line, N = σ(1 s)·√1 s)
        // and the highest ADEV on the bias-instability plateau.
        let adev_1s = avar
            .iter()
            .find(|(tau, _)| (tau - 1.0).abs() < 1e-9)
            .map(|(_, v)| v.sqrt())
            .expect("tau = 1 s in the grid");
        let b_peak = max_of(
            "ADEV on the plateau",
            avar.iter()
                .filter(|(tau, _)| (10.0..=3000.0).contains(tau))
                .map(|(_, v)| v.sqrt()),
        );
        // The same with the configured white-noise terms taken out.
        let q2 = cfg.angle_quantization_rad.powi(2) / 12.0;
        let plateau: Vec<(f64, f64)> = avar
            .iter()
            .filter(|(tau, _)| (10.0..=3000.0).contains(tau))
            .map(|(tau, v)| {
                let rest = v - n_cfg * n_cfg / tau - 3.0 * q2 / (tau * tau);
                (finite("AVAR less N²/τ and Q", rest).max(0.0).sqrt(), *tau)
            })
            .collect();
        let mut rest = Worst::new("ADEV less N²/τ and Q on the plateau");
        plateau.iter().for_each(|p| rest.push(p.0));
        let (b_rest, tau_rest) = plateau[rest.at()];

        println!(
            "axis {axis}: N cfg {n_cfg:.4e} fit {n_fit:.4e} ({:+.2} %) adev(1 s) {adev_1s:.4e} ({:+.2} %); \
             B cfg {b_cfg:.4e} fit {b_fit:.4e} ({:+.2} %) peak {b_peak:.4e} ({:+.2} %) \
             peak less N²/τ {b_rest:.4e} ({:+.2} %) at {tau_rest:.0} s; Q fit {:.3e} (LSB²/4 = {:.3e})",
            100.0 * (n_fit / n_cfg - 1.0),
            100.0 * (adev_1s / n_cfg - 1.0),
            100.0 * (b_fit / b_cfg - 1.0),
            100.0 * (b_peak / b_cfg - 1.0),
            100.0 * (b_rest / b_cfg - 1.0),
            c[0],
            cfg.angle_quantization_rad.powi(2) / 4.0,
        );
        assert!(
            (n_fit / n_cfg - 1.0).abs() < 0.10,
            "axis {axis}: ARW fit {n_fit} vs {n_cfg}"
        );
        assert!(
            (adev_1s / n_cfg - 1.0).abs() < 0.10,
            "axis {axis}: ADEV(1 s) {adev_1s} vs {n_cfg}"
        );
        assert!(
            (b_fit / b_cfg - 1.0).abs() < 0.10,
            "axis {axis}: BI fit {b_fit} vs {b_cfg}"
        );
        // The plateau is only exposed where white noise is small there (X, Y: N²/τ is 2 % of
        // B² at τ = 1.89 T; on the noisy Z axis it is 15 %, and the curve has no plateau).
        if n_cfg * n_cfg / (1.89 * t_c) < 0.05 * b_cfg * b_cfg {
            assert!(
                (b_peak / b_cfg - 1.0).abs() < 0.10,
                "axis {axis}: BI peak {b_peak} vs {b_cfg}"
            );
        }
        // Every axis: the peak of what remains once the configured white noise is taken out,
        // near τ = 1.89 T.
        assert!(
            (b_rest / b_cfg - 1.0).abs() < 0.10,
            "axis {axis}: BI peak less N²/τ {b_rest} vs {b_cfg}"
        );
        assert!(
            (tau_rest / (1.89 * t_c)).ln().abs() < 2f64.ln(),
            "axis {axis}: peak at {tau_rest} s"
        );
    }
}

/// Sample standard deviation.
fn std_dev(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// Star-tracker errors: 20 000 valid frames at 5 Hz, attitude slowly rotating at 0.05 deg/s.
/// The error rotation vector δ = log(q_meas ⊗ q_true⁻¹) in ST axes has σ_x = σ_y = 30″ and
/// σ_z = 200″ by configuration. Expected spread of a σ estimate from n = 20 000 normal samples:
/// 1/√(2n) = 0.5 %; 5 % is 10σ.
#[test]
fn star_tracker_error_sigmas_match_configuration() {
    let cfg = StarTrackerConfig {
        mean_star_count: 40.0,
        ..StarTrackerConfig::default()
    };
    let mut st = StarTracker::new(&cfg, &UnitQuaternion::identity(), SEED, 0.0);
    let period = ns_from_s(cfg.sample_period_s);
    let rate = 0.05f64.to_radians();
    // Geometry that never blinds: boresight (A +Z) swings in the ECI x-y... keep it pointing
    // at ECI +Z while rolling about it; Sun and Moon along ECI +X/+Y far away, nadir −X.
    let truth_at = |t: f64| StTruth {
        q_a_i: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), rate * t).inverse(),
        omega_a_radps: Vector3::new(0.0, 0.0, rate),
        r_sc_gcrf_m: Vector3::new(6_878_000.0, 0.0, 0.0),
        sun_gcrf_m: Vector3::new(0.0, 1.496e11, 0.0),
        moon_gcrf_m: Vector3::new(0.0, -3.84e8, 0.0),
    };
    let mut errs = [Vec::new(), Vec::new(), Vec::new()];
    let mut k: i64 = 0;
    let latency = ns_from_s(cfg.latency_s);
    while errs[0].len() < 20_000 {
        let t = k * period;
        let truth = truth_at(t as f64 * 1e-9);
        let o = st.sample(&truth, SimTime::from_ns(t));
        if o.fresh && o.valid {
            assert_eq!(o.t_meas.as_ns(), t - latency);
            let q_true = st.true_q_st_i(&truth_at(o.t_meas.as_ns() as f64 * 1e-9).q_a_i);
            let d = (o.value.q_st_i * q_true.inverse()).scaled_axis();
            for i in 0..3 {
                errs[i].push(d[i]);
            }
        }
        k += 1;
        assert!(k < 200_000, "too few valid frames");
    }
    let want = [
        cfg.cross_boresight_sigma_rad,
        cfg.cross_boresight_sigma_rad,
        cfg.about_boresight_sigma_rad,
    ];
    for i in 0..3 {
        let s = std_dev(&errs[i]);
        println!(
            "ST axis {i}: sigma {:.3}\" vs {:.3}\" ({:+.2} %)",
            s / adcs_hil::devices::config::ARCSEC_RAD,
            want[i] / adcs_hil::devices::config::ARCSEC_RAD,
            100.0 * (s / want[i] - 1.0)
        );
        assert!(
            (s / want[i] - 1.0).abs() < 0.05,
            "axis {i}: {s} vs {}",
            want[i]
        );
    }
}

/// Magnetometer noise: 20 000 samples of a static 30 µT field (MTQs off). σ = 100 nT by
/// configuration; the 24.4 nT quantum adds q²/12 in variance (+0.3 % in σ). Expected spread
/// 0.5 % (as above); 5 % is 10σ.
#[test]
fn magnetometer_noise_sigma_matches_configuration() {
    let cfg = MagnetometerConfig::default();
    let mut mag = Magnetometer::new(&cfg, &UnitQuaternion::identity(), SEED, 0.0);
    let truth = MagTruth {
        b_a_t: Vector3::new(21.0e-6, -12.3e-6, 17.7e-6),
        m_mtq_s_am2: Vector3::zeros(),
    };
    let period = ns_from_s(cfg.sample_period_s);
    let mut errs = [Vec::new(), Vec::new(), Vec::new()];
    let mut k: i64 = 0;
    while errs[0].len() < 20_000 {
        let o = mag.sample(&truth, SimTime::from_ns(k * period));
        assert!(o.fresh && o.valid);
        for i in 0..3 {
            errs[i].push(o.value.b_m_t[i] - truth.b_a_t[i]);
        }
        k += 1;
    }
    for i in 0..3 {
        let s = std_dev(&errs[i]);
        let want = cfg.noise_sigma_t[i];
        println!(
            "mag axis {i}: sigma {s:.4e} T vs {want:.4e} T ({:+.2} %)",
            100.0 * (s / want - 1.0)
        );
        assert!((s / want - 1.0).abs() < 0.05, "axis {i}: {s} vs {want}");
        let mean = errs[i].iter().sum::<f64>() / errs[i].len() as f64;
        // No bias by default: |mean| < 5 σ/√n.
        assert!(
            mean.abs() < 5.0 * want / (errs[i].len() as f64).sqrt(),
            "bias {mean}"
        );
    }
}
