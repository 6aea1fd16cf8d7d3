//! Rigid-body attitude dynamics with reaction wheels (paper eq. 1 / A15) and quaternion
//! kinematics (eq. A9), integrated by a fixed-step RK4 with quaternion renormalisation.
//!
//! Convention (CONTRACTS.md, `frames.rs`): `q_a_i` maps ECI (GCRF) coordinates to A coordinates,
//! `v_a = q_a_i * v_i`; `omega_a` is the rate of A w.r.t. I expressed in A. Eq. A9 in this
//! convention: `d/dt q_a_i = −½ [0, ω_a] ⊗ q_a_i`.
//!
//! Wheels: `h_wheels_nms[i]` is wheel i's angular momentum relative to the body about its own spin
//! axis `axis_a[i]`; the body inertia `I_a` includes the wheels, so the total momentum is
//! `H_a = I_a ω_a + Σ h_i axis_i` exactly. Motor torque `τ_i` sets `dh_i/dt = τ_i`; the body feels
//! `−Σ τ_i axis_i` (the `−Ḣ_rw` of eq. 1) and the gyroscopic `−ω × Σ h_i axis_i`.
//! Unused wheel slots (beyond the spacecraft's wheel count) have a zero axis and stay at zero.
//! Approximation (as the paper's eq. A14-A15): the rotor's own axial equation is
//! `J_i (axis_i·ω̇ + Ω̇_i) = τ_i`, so strictly `dh_i/dt = τ_i − J_i axis_i·ω̇`; the term dropped is
//! ≲ 6e-9 N·m for the RW210 (J = 5.7e-6 kg·m², |ω̇| ≲ 1e-3 rad/s²), i.e. a wheel's *relative*
//! speed, not its inertial spin, is what an idle wheel keeps. Total momentum is conserved
//! exactly either way.

use super::integrator::{rk4_step, Axpy};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3, Vector4};

/// Wheel slots in the state (PicSat has 3; a pyramid has 4).
pub const MAX_WHEELS: usize = 4;

/// Attitude truth state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttitudeState {
    /// ECI (GCRF) → A.
    pub q_a_i: UnitQuaternion<f64>,
    /// Rate of A w.r.t. I, in A, rad/s.
    pub omega_a_radps: Vector3<f64>,
    /// Each wheel's momentum about its own spin axis (relative to the body), N·m·s.
    pub h_wheels_nms: [f64; MAX_WHEELS],
}

/// Body inputs held over one attitude step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AttitudeInputs {
    /// External torque in A (magnetorquers + disturbances), N·m.
    pub torque_ext_a_nm: Vector3<f64>,
    /// Wheel motor torques (dh_i/dt), N·m.
    pub tau_wheels_nm: [f64; MAX_WHEELS],
}

/// The rigid body: inertia in A (principal axes, so diagonal, but kept as a matrix), wheel axes in A.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    i_a_kgm2: Matrix3<f64>,
    i_a_inv: Matrix3<f64>,
    axes_a: [Vector3<f64>; MAX_WHEELS],
    /// 1 for a wheel that exists, 0 for an unused slot (whose momentum then never changes).
    used: [f64; MAX_WHEELS],
}

/// Internal integration vector: quaternion coordinates (nalgebra order i, j, k, w), ω, h.
#[derive(Debug, Clone, Copy)]
struct AttVec {
    q: Vector4<f64>,
    w: Vector3<f64>,
    h: [f64; MAX_WHEELS],
}

impl Axpy for AttVec {
    #[inline]
    fn axpy(&self, a: f64, x: &Self) -> Self {
        let mut h = self.h;
        for (hi, xi) in h.iter_mut().zip(x.h.iter()) {
            *hi += a * xi;
        }
        AttVec {
            q: self.q + x.q * a,
            w: self.w + x.w * a,
            h,
        }
    }
}

/// Errors building a [`RigidBody`].
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum RigidBodyError {
    #[error("inertia is not invertible")]
    SingularInertia,
    #[error("{0} wheels given, at most {MAX_WHEELS} supported")]
    TooManyWheels(usize),
    #[error("wheel {0} spin axis is not a unit vector")]
    BadAxis(usize),
}

impl RigidBody {
    /// `i_a_kgm2`: inertia in A (with the wheels); `wheel_axes_a`: unit spin axes in A.
    pub fn new(
        i_a_kgm2: Matrix3<f64>,
        wheel_axes_a: &[Vector3<f64>],
    ) -> Result<Self, RigidBodyError> {
        let i_a_inv = i_a_kgm2
            .try_inverse()
            .ok_or(RigidBodyError::SingularInertia)?;
        if wheel_axes_a.len() > MAX_WHEELS {
            return Err(RigidBodyError::TooManyWheels(wheel_axes_a.len()));
        }
        let mut axes_a = [Vector3::zeros(); MAX_WHEELS];
        let mut used = [0.0; MAX_WHEELS];
        for (i, a) in wheel_axes_a.iter().enumerate() {
            if (a.norm() - 1.0).abs() > 1e-9 {
                return Err(RigidBodyError::BadAxis(i));
            }
            axes_a[i] = *a;
            used[i] = 1.0;
        }
        Ok(Self {
            i_a_kgm2,
            i_a_inv,
            axes_a,
            used,
        })
    }

    /// Inertia in A, kg·m².
    pub fn inertia_a_kgm2(&self) -> &Matrix3<f64> {
        &self.i_a_kgm2
    }

    /// Spin axes in A (unused slots are zero).
    pub fn wheel_axes_a(&self) -> &[Vector3<f64>; MAX_WHEELS] {
        &self.axes_a
    }

    /// Σ h_i axis_i, in A.
    #[inline]
    pub fn wheel_momentum_a_nms(&self, h: &[f64; MAX_WHEELS]) -> Vector3<f64> {
        let mut s = Vector3::zeros();
        for (hi, ai) in h.iter().zip(self.axes_a.iter()) {
            s += ai * *hi;
        }
        s
    }

    /// Total angular momentum in A: I ω + Σ h_i axis_i.
    pub fn angular_momentum_a_nms(&self, s: &AttitudeState) -> Vector3<f64> {
        self.i_a_kgm2 * s.omega_a_radps + self.wheel_momentum_a_nms(&s.h_wheels_nms)
    }

    /// Total angular momentum in ECI (GCRF).
    pub fn angular_momentum_i_nms(&self, s: &AttitudeState) -> Vector3<f64> {
        s.q_a_i
            .inverse_transform_vector(&self.angular_momentum_a_nms(s))
    }

    /// Rotational kinetic energy of the body ½ ωᵀ I ω, J (constant for torque-free motion with
    /// constant wheel momenta).
    pub fn kinetic_energy_j(&self, s: &AttitudeState) -> f64 {
        0.5 * s.omega_a_radps.dot(&(self.i_a_kgm2 * s.omega_a_radps))
    }

    /// Time derivative of (q_a_i, ω_a, h) for a torque and wheel torques.
    #[inline]
    fn rates(&self, x: &AttVec, torque_a: &Vector3<f64>, tau: &[f64; MAX_WHEELS]) -> AttVec {
        let w = x.w;
        let h_rw = self.wheel_momentum_a_nms(&x.h);
        let h_dot_rw = self.wheel_momentum_a_nms(tau);
        // eq. 1 / A15: I ω̇ = T_ext − Ḣ_rw − ω × (I ω + H_rw)
        let w_dot = self.i_a_inv * (torque_a - h_dot_rw - w.cross(&(self.i_a_kgm2 * w + h_rw)));
        // eq. A9 in the CONTRACTS.md convention: q̇_a_i = −½ [0, ω_a] ⊗ q_a_i
        let q_dot = (Quaternion::from_imag(w) * Quaternion::from(x.q)) * -0.5;
        let mut h_dot = *tau;
        for (hd, u) in h_dot.iter_mut().zip(self.used.iter()) {
            *hd *= u;
        }
        AttVec {
            q: q_dot.coords,
            w: w_dot,
            h: h_dot,
        }
    }

    /// Derivative of ω_a for the given state and inputs (eq. 7), rad/s².
    pub fn omega_dot_a(&self, s: &AttitudeState, inputs: &AttitudeInputs) -> Vector3<f64> {
        let x = AttVec {
            q: s.q_a_i.into_inner().coords,
            w: s.omega_a_radps,
            h: s.h_wheels_nms,
        };
        self.rates(&x, &inputs.torque_ext_a_nm, &inputs.tau_wheels_nm)
            .w
    }

    /// One RK4 step of `dt_s` with inputs held constant, then quaternion renormalisation.
    pub fn step(&self, s: &mut AttitudeState, inputs: &AttitudeInputs, dt_s: f64) {
        self.step_with(
            s,
            dt_s,
            |_, _| inputs.torque_ext_a_nm,
            &inputs.tau_wheels_nm,
        );
    }

    /// One RK4 step where the external torque is re-evaluated in every stage by
    /// `torque(t_offset_s, &stage_state)` (for attitude-dependent torques such as gravity
    /// gradient); wheel torques are held.
    pub fn step_with<T: FnMut(f64, &AttitudeState) -> Vector3<f64>>(
        &self,
        s: &mut AttitudeState,
        dt_s: f64,
        mut torque: T,
        tau_wheels_nm: &[f64; MAX_WHEELS],
    ) {
        let x0 = AttVec {
            q: s.q_a_i.into_inner().coords,
            w: s.omega_a_radps,
            h: s.h_wheels_nms,
        };
        let x1 = rk4_step(0.0, &x0, dt_s, |t, x| {
            // The stage quaternion drifts off unit norm by O((h|ω|)²); torques rotate vectors
            // with it, so they get the normalised copy (the integrated state is left alone).
            let stage = AttitudeState {
                q_a_i: UnitQuaternion::new_normalize(Quaternion::from(x.q)),
                omega_a_radps: x.w,
                h_wheels_nms: x.h,
            };
            let tq = torque(t, &stage);
            self.rates(x, &tq, tau_wheels_nm)
        });
        s.q_a_i = UnitQuaternion::new_normalize(Quaternion::from(x1.q));
        s.omega_a_radps = x1.w;
        s.h_wheels_nms = x1.h;
    }
}
