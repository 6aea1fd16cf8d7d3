//! The model the least squares integrates: the plant's rigid body (`dynamics::attitude`,
//! eq. 1 / A15 with RK4, and the quaternion kinematics eq. A9) with trial parameters, in the
//! spacecraft frame S (a full inertia matrix, no wheels: eq. 8, wheels stopped), driven by a
//! torque, and sampled as the gyro samples.
//!
//! The gyro (`devices::gyro`) reports the **mean** rate over its output interval `T_g` (an
//! integrating gyro: Δθ / T_g), so the model's reading k is (Θ(t_k) − Θ(t_k − T_g)) / T_g with
//! Θ the integral of the model rate (trapezoid over the integration sub-steps); with `T_g = 0`
//! it is the rate at t_k. The model starts at `t_0 − T_g`, the start of the first reading's
//! interval, where each subset's initial-rate parameter applies.

use crate::dynamics::attitude::{AttitudeState, RigidBody, MAX_WHEELS};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// How the model is sampled and integrated, and the gyro's noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// The gyro's averaging interval `T_g`, s (its output period; 0: instantaneous).
    pub gyro_interval_s: f64,
    /// Largest integration sub-step, s (the grid is the multiples of it, plus the sample times).
    pub max_step_s: f64,
    /// The gyro's correlated noise, whitened out of the residuals; `None`: residuals taken as
    /// white (the paper's plain least squares).
    pub noise: Option<GyroNoise>,
}

/// The gyro's reading noise per axis (sensor = S axes): white noise plus a first-order
/// Gauss-Markov bias (`devices::gyro`: angle random walk over the averaging interval, bias
/// instability). Least squares on residuals with a correlated part gives standard errors that
/// are too small (the Gauss-Markov bias at 100 s correlation made 3σ cover 16 of 36 values);
/// whitening them — dividing each residual's innovation by its standard deviation, a scalar
/// Kalman filter over the subset (Maybeck 1979 §4.9 for the process, the innovations form of
/// generalised least squares: Seber & Wild 1989 §2.1.4) — makes the cost the
/// Gaussian likelihood and s²(JᵀJ)⁻¹ its covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GyroNoise {
    /// σ of one reading's white noise, rad/s.
    pub white_radps: Vector3<f64>,
    /// Stationary σ of the Gauss-Markov bias, rad/s.
    pub gm_sigma_radps: Vector3<f64>,
    /// Its correlation time, s.
    pub gm_tau_s: f64,
}

impl GyroNoise {
    /// Whitens one subset's residuals `r` (three per sample, axis-interleaved) at `times` in
    /// place, per axis, then scales axis a by `weights[a]`.
    pub fn whiten(&self, times: &[f64], weights: &Vector3<f64>, r: &mut [f64]) {
        for a in 0..3 {
            let (q_w, s_b) = (self.white_radps[a].powi(2), self.gm_sigma_radps[a]);
            let (mut x, mut p) = (0.0, s_b * s_b);
            for k in 0..times.len() {
                if k > 0 {
                    let phi = (-(times[k] - times[k - 1]) / self.gm_tau_s).exp();
                    x *= phi;
                    p = phi * phi * p + s_b * s_b * (1.0 - phi * phi);
                }
                let v = r[3 * k + a];
                let s = p + q_w;
                let nu = v - x;
                let gain = p / s;
                x += gain * nu;
                p *= 1.0 - gain;
                r[3 * k + a] = weights[a] * nu / s.sqrt();
            }
        }
    }
}

/// What drives the body: the external torque in S at a stage, and a hook at every grid node
/// (discrete controllers update there).
pub trait Drive {
    fn torque_s(&self, t_s: f64, s: &AttitudeState) -> Vector3<f64>;
    fn at_node(&mut self, _t_s: f64, _s: &AttitudeState) {}
}

/// No torque (eq. 10).
pub struct TorqueFree;

impl Drive for TorqueFree {
    fn torque_s(&self, _t: f64, _s: &AttitudeState) -> Vector3<f64> {
        Vector3::zeros()
    }
}

/// The rigid body in S for an inertia in S; `None` if singular or not finite.
pub fn body_s(i_s_kgm2: &Matrix3<f64>) -> Option<RigidBody> {
    if !i_s_kgm2.iter().all(|v| v.is_finite()) {
        return None;
    }
    RigidBody::new(*i_s_kgm2, &[]).ok()
}

/// The model's gyro readings at `times` (strictly increasing), from rate `omega0_s` and
/// attitude `q0_s_i` at `times[0] − T_g`; `None` if the integration blew up.
pub fn readings<D: Drive>(
    body: &RigidBody,
    q0_s_i: UnitQuaternion<f64>,
    omega0_s: Vector3<f64>,
    times: &[f64],
    sampling: &Sampling,
    drive: &mut D,
    mut out: impl FnMut(usize, &Vector3<f64>, &AttitudeState),
) -> Option<()> {
    let tg = sampling.gyro_interval_s;
    let h = sampling.max_step_s;
    let mut s = AttitudeState {
        q_a_i: q0_s_i,
        omega_a_radps: omega0_s,
        h_wheels_nms: [0.0; MAX_WHEELS],
    };
    let mut t = times[0] - tg;
    // Θ, the running integral of ω since the start, at the window start of the next readings.
    let mut theta = Vector3::zeros();
    // Window starts pending: (sample index, Θ at its start).
    let mut starts: std::collections::VecDeque<(usize, Vector3<f64>)> = Default::default();
    let mut next_start = 0usize; // next sample whose window start is still ahead
    let mut next_end = 0usize;
    let tau = [0.0; MAX_WHEELS];
    while next_end < times.len() {
        // Window starts at t.
        while next_start < times.len() && times[next_start] - tg <= t {
            starts.push_back((next_start, theta));
            next_start += 1;
        }
        // Readings due at t.
        while next_end < times.len() && times[next_end] <= t {
            let reading = if tg > 0.0 {
                let (k, th0) = starts.pop_front()?;
                debug_assert_eq!(k, next_end);
                (theta - th0) / tg
            } else {
                s.omega_a_radps
            };
            out(next_end, &reading, &s);
            next_end += 1;
        }
        if next_end >= times.len() {
            break;
        }
        // Next node: the next multiple of h, a window start or a reading time.
        // (k·h can round to t itself: step k until it is ahead.)
        let mut k = (t / h).floor() + 1.0;
        while k * h <= t + 1e-12 {
            k += 1.0;
        }
        let mut t_next = k * h;
        if next_start < times.len() {
            t_next = t_next.min(times[next_start] - tg);
        }
        t_next = t_next.min(times[next_end]);
        let dt = t_next - t;
        if dt <= 1e-12 {
            // A sample time within rounding of t: reached.
            t = t_next;
            continue;
        }
        drive.at_node(t, &s);
        let w0 = s.omega_a_radps;
        let t0 = t;
        let d = &*drive;
        body.step_with(&mut s, dt, |off, st| d.torque_s(t0 + off, st), &tau);
        if !s.omega_a_radps.iter().all(|v| v.is_finite()) || s.omega_a_radps.norm() > 1e3 {
            return None;
        }
        theta += (w0 + s.omega_a_radps) * (0.5 * dt);
        t = t_next;
    }
    Some(())
}

/// Weighted residuals `w_a (ω_meas,a(k) − b_a − ω_model,a(k))` of one subset, three per
/// sample, into `out`, whitened with the sampling's gyro noise if it has one; a blown-up integration fills it with a large value (the minimiser
/// backs off).
#[allow(clippy::too_many_arguments)]
pub fn rate_residuals<D: Drive>(
    body: Option<RigidBody>,
    q0_s_i: UnitQuaternion<f64>,
    omega0_s: Vector3<f64>,
    times: &[f64],
    meas_s: &[Vector3<f64>],
    bias_s: &Vector3<f64>,
    weights: &Vector3<f64>,
    sampling: &Sampling,
    drive: &mut D,
    out: &mut [f64],
) {
    let ok = body.is_some_and(|b| {
        readings(&b, q0_s_i, omega0_s, times, sampling, drive, |k, w, _| {
            let r = meas_s[k] - bias_s - w;
            out[3 * k..3 * k + 3].copy_from_slice(r.as_slice());
        })
        .is_some()
    });
    if !ok {
        out.fill(1e6);
        return;
    }
    match &sampling.noise {
        Some(n) => n.whiten(times, weights, out),
        None => {
            for c in out.chunks_mut(3) {
                for (v, w) in c.iter_mut().zip(weights.iter()) {
                    *v *= w;
                }
            }
        }
    }
}

/// The model's (bias-free) readings of one subset.
pub fn model_rates<D: Drive>(
    body: &RigidBody,
    q0_s_i: UnitQuaternion<f64>,
    omega0_s: Vector3<f64>,
    times: &[f64],
    sampling: &Sampling,
    drive: &mut D,
) -> Vec<Vector3<f64>> {
    let mut v = vec![Vector3::repeat(f64::NAN); times.len()];
    let _ = readings(body, q0_s_i, omega0_s, times, sampling, drive, |k, w, _| {
        v[k] = *w
    });
    v
}

#[cfg(test)]
mod tests {
    use super::GyroNoise;
    use crate::devices::rng::{DeviceRng, Stream};
    use nalgebra::Vector3;

    /// A white-plus-Gauss-Markov series whitens to unit variance without correlation, and the
    /// whitening divides the likelihood's own way: a pure white series (σ_b → 0) comes out as
    /// itself over σ_w.
    #[test]
    fn whitening_a_gauss_markov_plus_white_series_leaves_unit_white_noise() {
        let n = GyroNoise {
            white_radps: Vector3::new(8.7e-5, 8.7e-5, 2.6e-4),
            gm_sigma_radps: Vector3::new(7.8e-5, 7.8e-5, 7.8e-5),
            gm_tau_s: 100.0,
        };
        let mut rng = DeviceRng::for_device(3, "whiten-test", Stream::Noise);
        let len = 20_000;
        let times: Vec<f64> = (0..len).map(|k| k as f64).collect();
        let phi = (-1.0f64 / n.gm_tau_s).exp();
        let mut r = vec![0.0; 3 * len];
        let mut b: [f64; 3] = std::array::from_fn(|a| n.gm_sigma_radps[a] * rng.normal());
        for k in 0..len {
            for a in 0..3 {
                b[a] = phi * b[a] + n.gm_sigma_radps[a] * (1.0 - phi * phi).sqrt() * rng.normal();
                r[3 * k + a] = b[a] + n.white_radps[a] * rng.normal();
            }
        }
        let raw_lag1: f64 = (1..len).map(|k| r[3 * k] * r[3 * k - 3]).sum::<f64>()
            / (0..len).map(|k| r[3 * k] * r[3 * k]).sum::<f64>();
        n.whiten(&times, &Vector3::repeat(1.0), &mut r);
        for a in 0..3 {
            let x: Vec<f64> = (0..len).map(|k| r[3 * k + a]).collect();
            let var = x.iter().map(|v| v * v).sum::<f64>() / len as f64;
            let lag1 = x.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (len as f64 * var);
            assert!((var - 1.0).abs() < 0.03, "axis {a}: variance {var}");
            // 4σ of a white series' lag-1 correlation is 4/√n = 0.028.
            assert!(lag1.abs() < 0.03, "axis {a}: lag-1 correlation {lag1}");
        }
        assert!(raw_lag1 > 0.3, "the raw series is correlated: {raw_lag1}");

        let white = GyroNoise {
            gm_sigma_radps: Vector3::repeat(1e-30),
            ..n
        };
        let mut w = vec![2.0 * 8.7e-5, 0.0, 0.0, -8.7e-5, 0.0, 0.0];
        white.whiten(&[0.0, 1.0], &Vector3::repeat(1.0), &mut w);
        assert!(
            (w[0] - 2.0).abs() < 1e-9 && (w[3] + 1.0).abs() < 1e-9,
            "{w:?}"
        );
    }
}
