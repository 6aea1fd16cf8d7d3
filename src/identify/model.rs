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

/// How the model is sampled and integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// The gyro's averaging interval `T_g`, s (its output period; 0: instantaneous).
    pub gyro_interval_s: f64,
    /// Largest integration sub-step, s (the grid is the multiples of it, plus the sample times).
    pub max_step_s: f64,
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
/// sample, into `out`; a blown-up integration fills it with a large value (the minimiser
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
            let r = (meas_s[k] - bias_s - w).component_mul(weights);
            out[3 * k..3 * k + 3].copy_from_slice(r.as_slice());
        })
        .is_some()
    });
    if !ok {
        out.fill(1e6);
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
