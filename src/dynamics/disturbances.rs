//! External disturbance torques (paper eq. 2 and 13, A16–A23):
//!
//! `ˢT_dst = ˢK_dst ⊙ (ˢT_d + ˢT_srp + ˢT_gg + ˢm_mag × ˢB)`   (eq. 13, per-axis gain in S)
//!
//! * aerodynamic drag on the panels (A16–A17, via [`SurfaceModel::drag`]);
//! * solar radiation pressure, absorbed + specular + diffuse, scaled by the Sun distance and the
//!   visible fraction of the solar disk (A18–A21, via [`SurfaceModel::srp`]);
//! * gravity gradient `3μ/r³ r̂ × (I r̂)` in the principal axes A (A22);
//! * residual magnetic dipole `m_mag × B` (A23).
//!
//! Each term can be switched off; each is returned separately (for the torque budget) together
//! with the gained sum in S and in A. All inputs are explicit (no hidden state) and the
//! evaluation allocates nothing, so the plant calls it from the step thread.
//!
//! Frames: S is the spacecraft frame at the geometric centre (A.1.3), A the principal axes at
//! the centre of mass (A.1.4), `v_a = q_a_s * v_s`. Torques are about the centre of mass.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::constants::GM_EARTH_EGM2008_M3S2;
use crate::dynamics::surfaces::{SolarPressure, SurfaceModel};

/// `[disturbances]`: switches and the identified PicSat parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisturbancesConfig {
    /// Aerodynamic drag torque (A16–A17).
    pub drag: bool,
    /// Solar-radiation-pressure torque (A18–A21).
    pub srp: bool,
    /// Gravity-gradient torque (A22).
    pub gravity_gradient: bool,
    /// Residual-dipole torque (A23).
    pub residual_dipole: bool,
    /// Residual magnetic dipole in S (A m²).
    pub m_mag_s_am2: [f64; 3],
    /// Per-axis disturbance gain in S (eq. 13), dimensionless.
    pub k_dst: [f64; 3],
}

impl Default for DisturbancesConfig {
    fn default() -> Self {
        DisturbancesConfig {
            drag: true,
            srp: true,
            gravity_gradient: true,
            residual_dipole: true,
            // PicSat, identified in orbit: paper §5.1.3, m_mag = [1.86, 8.47, 33.02] mA m² in S.
            m_mag_s_am2: [1.86e-3, 8.47e-3, 33.02e-3],
            // PicSat, identified in orbit: paper §5.1.3, K_dst = [1.08, 0.95, 1.06] in S.
            k_dst: [1.08, 0.95, 1.06],
        }
    }
}

impl DisturbancesConfig {
    /// Errors as (key relative to this section, message).
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        if !self.m_mag_s_am2.iter().all(|v| v.is_finite()) {
            errs.push(("m_mag_s_am2".into(), "must be finite".into()));
        }
        for (i, k) in self.k_dst.iter().enumerate() {
            if !(k.is_finite() && *k >= 0.0) {
                errs.push((format!("k_dst[{i}]"), format!("must be ≥ 0, got {k}")));
            }
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}

/// Instantaneous inputs of the torque model (all explicit, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueInputs {
    /// Total mass density of the atmosphere (kg m⁻³).
    pub rho_kgm3: f64,
    /// Velocity of the spacecraft relative to the (co-rotating) atmosphere, in S (m s⁻¹).
    pub v_rel_s_mps: Vector3<f64>,
    /// Position of the Sun relative to the spacecraft, in S (m).
    pub sun_s_m: Vector3<f64>,
    /// Visible fraction of the solar disk, 0…1 (`env::eclipse::sunlit_fraction`).
    pub sunlit_fraction: f64,
    /// Geomagnetic field in S (T).
    pub b_s_t: Vector3<f64>,
    /// Geocentric position of the spacecraft, in A (m).
    pub r_a_m: Vector3<f64>,
}

/// Every term (in S, N·m, without the gain) and the gained sum (eq. 13) in S and in A.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DisturbanceTorques {
    pub drag_s_nm: Vector3<f64>,
    pub srp_s_nm: Vector3<f64>,
    pub gravity_gradient_s_nm: Vector3<f64>,
    pub residual_dipole_s_nm: Vector3<f64>,
    /// `K_dst ⊙ (sum of the enabled terms)`, in S.
    pub total_s_nm: Vector3<f64>,
    /// The same in A (what the attitude equation eq. 1 / A15 takes).
    pub total_a_nm: Vector3<f64>,
}

/// Gravity-gradient torque in A (paper A22): `3μ/r³ r̂ × (I r̂)`, with `i_a_kgm2` the principal
/// moments and `r_a_m` the geocentric position in A. Zero at r = 0.
pub fn gravity_gradient_torque_a(
    mu_m3s2: f64,
    r_a_m: &Vector3<f64>,
    i_a_kgm2: &Vector3<f64>,
) -> Vector3<f64> {
    gravity_gradient_torque(mu_m3s2, r_a_m, &nalgebra::Matrix3::from_diagonal(i_a_kgm2))
}

/// Gravity-gradient torque (paper A22) for a full inertia matrix: `3μ/r³ r̂ × (I r̂)`, with
/// `i_kgm2` and `r_m` in the same body frame. Zero at r = 0.
pub fn gravity_gradient_torque(
    mu_m3s2: f64,
    r_m: &Vector3<f64>,
    i_kgm2: &nalgebra::Matrix3<f64>,
) -> Vector3<f64> {
    let r = r_m.norm();
    if !(r.is_finite() && r > 0.0) {
        return Vector3::zeros();
    }
    let u = r_m / r;
    u.cross(&(i_kgm2 * u)) * (3.0 * mu_m3s2 / (r * r * r))
}

/// Residual-dipole torque (paper A23): `m × B` (any frame, both in the same one).
pub fn residual_dipole_torque(m_am2: &Vector3<f64>, b_t: &Vector3<f64>) -> Vector3<f64> {
    m_am2.cross(b_t)
}

/// The disturbance-torque model of one spacecraft.
#[derive(Debug, Clone, PartialEq)]
pub struct DisturbanceModel {
    surfaces: SurfaceModel,
    solar: SolarPressure,
    drag: bool,
    srp: bool,
    gravity_gradient: bool,
    residual_dipole: bool,
    m_mag_s_am2: Vector3<f64>,
    k_dst: Vector3<f64>,
    i_a_kgm2: Vector3<f64>,
    q_a_s: UnitQuaternion<f64>,
    mu_m3s2: f64,
}

impl DisturbanceModel {
    /// Build from the configuration, the panel model, the SRP scaling, the principal moments
    /// `i_a_kgm2` and the orientation `q_a_s` of A in S (`frames::principal_axes`, eq. A5).
    pub fn new(
        cfg: &DisturbancesConfig,
        surfaces: SurfaceModel,
        solar: SolarPressure,
        i_a_kgm2: Vector3<f64>,
        q_a_s: UnitQuaternion<f64>,
    ) -> Result<Self, Vec<(String, String)>> {
        cfg.validate()?;
        solar.validate()?;
        Ok(DisturbanceModel {
            surfaces,
            solar,
            drag: cfg.drag,
            srp: cfg.srp,
            gravity_gradient: cfg.gravity_gradient,
            residual_dipole: cfg.residual_dipole,
            m_mag_s_am2: Vector3::from(cfg.m_mag_s_am2),
            k_dst: Vector3::from(cfg.k_dst),
            i_a_kgm2,
            q_a_s,
            mu_m3s2: GM_EARTH_EGM2008_M3S2,
        })
    }

    pub fn surfaces(&self) -> &SurfaceModel {
        &self.surfaces
    }

    pub fn k_dst(&self) -> Vector3<f64> {
        self.k_dst
    }

    /// Whether any of the four terms is switched on.
    pub fn any_term(&self) -> bool {
        self.drag || self.srp || self.gravity_gradient || self.residual_dipole
    }

    /// S → A (eq. A5).
    pub fn q_a_s(&self) -> UnitQuaternion<f64> {
        self.q_a_s
    }

    /// Principal moments (kg m²).
    pub fn i_a_kgm2(&self) -> Vector3<f64> {
        self.i_a_kgm2
    }

    /// All torques at one instant (eq. 2 and 13).
    pub fn torques(&self, inp: &TorqueInputs) -> DisturbanceTorques {
        let mut out = DisturbanceTorques::default();
        if self.drag {
            out.drag_s_nm = self
                .surfaces
                .drag(inp.rho_kgm3, &inp.v_rel_s_mps)
                .torque_s_nm;
        }
        if self.srp {
            let d = inp.sun_s_m.norm();
            let p = self.solar.at(d, inp.sunlit_fraction);
            if p > 0.0 {
                out.srp_s_nm = self.surfaces.srp(p, &(inp.sun_s_m / d)).torque_s_nm;
            }
        }
        if self.gravity_gradient {
            let t_a = gravity_gradient_torque_a(self.mu_m3s2, &inp.r_a_m, &self.i_a_kgm2);
            out.gravity_gradient_s_nm = self.q_a_s.inverse_transform_vector(&t_a);
        }
        if self.residual_dipole {
            out.residual_dipole_s_nm = residual_dipole_torque(&self.m_mag_s_am2, &inp.b_s_t);
        }
        let sum =
            out.drag_s_nm + out.srp_s_nm + out.gravity_gradient_s_nm + out.residual_dipole_s_nm;
        out.total_s_nm = self.k_dst.component_mul(&sum);
        out.total_a_nm = self.q_a_s * out.total_s_nm;
        out
    }
}
