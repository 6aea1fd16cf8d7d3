//! Recovery checks for the default gyro after a fault is cleared: against the truth (a noise
//! bound computed from the configuration) and against a same-seed twin that never had the
//! fault.

use adcs_hil::devices::config::GyroConfig;
use adcs_hil::devices::gyro::GyroOutput;
use nalgebra::Vector3;

use super::check::amax;

/// Peak Allan deviation of a unit-variance first-order Gauss-Markov process (literature value
/// 0.437 q_c √T with σ² = q_c² T / 2); the configured bias instability is that peak, so
/// σ_b = B / 0.6174.
pub const GM_ADEV_PEAK: f64 = 0.6174;

/// Asserts that a frame of a healthy default gyro (identity mount) tracks `truth_a`, the true
/// rate at the frame's measurement time: the error minus the configured turn-on bias stays
/// within 5 σ of the angle random walk over one period and of the Gauss-Markov bias, plus one
/// angle quantum per period and the change of the truth within the period (the tests' truths
/// change by < 1.4e-3 rad/s² × 0.1 s). Tolerance 4.8e-3 rad/s on Z, 2.0e-3 on X and Y: a gyro
/// reading 0 for the tests' ω_z = −0.015 rad/s fails.
pub fn assert_gyro_tracks_truth(o: &GyroOutput, truth_a: &Vector3<f64>) {
    let cfg = GyroConfig::default();
    assert_eq!(cfg.initial_bias_sigma_radps, [0.0; 3], "fixed turn-on bias");
    assert_eq!(cfg.mount_q_sensor_s, [1.0, 0.0, 0.0, 0.0], "identity mount");
    let dt = cfg.sample_period_s;
    for i in 0..3 {
        let sigma_arw = cfg.arw_rad_per_sqrt_s[i] / dt.sqrt();
        let sigma_gm = cfg.bias_instability_radps[i] / GM_ADEV_PEAK;
        let tol = 5.0 * (sigma_arw + sigma_gm) + cfg.angle_quantization_rad / dt + 1.4e-4;
        let err = o.value.omega_g_radps[i] - truth_a[i] - cfg.initial_bias_radps[i];
        assert!(
            err.abs() < tol,
            "axis {i}: error {err} (tolerance {tol}) at {} ns: {:?}",
            o.t_meas.as_ns(),
            o.value
        );
    }
}

/// One angle quantum per output period of the default gyro, rad/s: what a different residue in
/// the angle register (after clipped or railed intervals) can change in one frame.
pub fn one_count_radps() -> f64 {
    let cfg = GyroConfig::default();
    cfg.angle_quantization_rad / cfg.sample_period_s
}

/// Asserts that two lists of fresh gyro frames (faulted device after the clear, fault-free
/// twin) are the same frames (sequence numbers, times), the values within `tol` rad/s per axis
/// (0: identical).
pub fn assert_gyro_matches_twin(got: &[GyroOutput], twin: &[GyroOutput], tol: f64) {
    assert_eq!(got.len(), twin.len(), "as many frames as the twin");
    for (o, w) in got.iter().zip(twin) {
        assert_eq!((o.seq, o.t_meas), (w.seq, w.t_meas));
        let d = amax(
            "gyro vs twin (rad/s)",
            &(o.value.omega_g_radps - w.value.omega_g_radps),
        );
        assert!(
            d <= tol,
            "{:?} vs twin {:?} (diff {d}, tolerance {tol})",
            o.value,
            w.value
        );
    }
}
