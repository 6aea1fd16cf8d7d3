//! Spacecraft mass properties and wheel geometry from the config: inertia in S, the
//! principal-axis frame A (paper eq. A5 via `frames::principal_axes`), and the wheel spin axes
//! in S and A. The rigid body comes from `[spacecraft]`; the wheel axes from the wheel device
//! sections (`[devices.rw_x/y/z].axis_s`, which own the actuator geometry).

use super::attitude::{RigidBody, RigidBodyError, MAX_WHEELS};
use crate::config::SpacecraftConfig;
use crate::devices::DevicesConfig;
use crate::frames::{principal_axes, FrameError};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Errors building a spacecraft (the config validator catches these first, with file/line/key).
#[derive(Debug, thiserror::Error)]
pub enum SpacecraftError {
    #[error("spacecraft.inertia_s_kgm2: {0}")]
    Inertia(#[from] FrameError),
    #[error("spacecraft: {0}")]
    Body(#[from] RigidBodyError),
    #[error("{0} wheels, at most {MAX_WHEELS}")]
    TooManyWheels(usize),
}

/// Mass properties and actuator axes.
#[derive(Debug, Clone)]
pub struct Spacecraft {
    pub mass_kg: f64,
    /// Inertia about the CoM in S.
    pub inertia_s_kgm2: Matrix3<f64>,
    /// Principal moments (ascending: X smallest, Z largest).
    pub inertia_a_kgm2: Vector3<f64>,
    /// S → A (`v_a = q_a_s * v_s`).
    pub q_a_s: UnitQuaternion<f64>,
    /// CoM w.r.t. the geometric centre, in S.
    pub com_s_m: Vector3<f64>,
    /// Wheel spin axes (unit vectors), in the plant's wheel order (RW X, Y, Z).
    pub wheel_axes_s: Vec<Vector3<f64>>,
    pub wheel_axes_a: Vec<Vector3<f64>>,
}

impl Spacecraft {
    /// The rigid body of `c` with the wheels of `devices`.
    pub fn from_config(
        c: &SpacecraftConfig,
        devices: &DevicesConfig,
    ) -> Result<Self, SpacecraftError> {
        let wheels = devices.wheels();
        if wheels.len() > MAX_WHEELS {
            return Err(SpacecraftError::TooManyWheels(wheels.len()));
        }
        let inertia_s = c.inertia_s();
        let pa = principal_axes(&inertia_s)?;
        let wheel_axes_s: Vec<Vector3<f64>> = wheels
            .iter()
            .map(|(_, w)| Vector3::from(w.axis_s).normalize())
            .collect();
        let wheel_axes_a = wheel_axes_s.iter().map(|a| pa.q_a_s * a).collect();
        Ok(Self {
            mass_kg: c.mass_kg,
            inertia_s_kgm2: inertia_s,
            inertia_a_kgm2: pa.i_a_kgm2,
            q_a_s: pa.q_a_s,
            com_s_m: Vector3::from(c.com_s_m),
            wheel_axes_s,
            wheel_axes_a,
        })
    }

    /// The rigid body for the attitude integrator (diagonal inertia in A, wheel axes in A).
    pub fn rigid_body(&self) -> Result<RigidBody, RigidBodyError> {
        RigidBody::new(
            Matrix3::from_diagonal(&self.inertia_a_kgm2),
            &self.wheel_axes_a,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picsat_principal_axes() {
        let sc = Spacecraft::from_config(&SpacecraftConfig::default(), &DevicesConfig::default())
            .unwrap();
        // A diagonalises I (eq. A5) and X_A is the long axis (≈ Z_S) for a 3U.
        let r = sc.q_a_s.to_rotation_matrix();
        let i_a = r.matrix() * sc.inertia_s_kgm2 * r.matrix().transpose();
        assert!(
            (i_a - Matrix3::from_diagonal(&sc.inertia_a_kgm2))
                .abs()
                .max()
                < 1e-12
        );
        assert!((sc.q_a_s * Vector3::z()).x.abs() > 0.99);
        assert!(
            sc.inertia_a_kgm2.x < sc.inertia_a_kgm2.y && sc.inertia_a_kgm2.y < sc.inertia_a_kgm2.z
        );
        assert_eq!(sc.wheel_axes_a.len(), 3);
        sc.rigid_body().unwrap();
    }
}
