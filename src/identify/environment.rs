//! The environment rebuilt along the orbit of the scenario config (its TLE, state or elements
//! at its epoch): the plant (`scenario::build_plant_for`) is stepped with no actuation over the
//! telemetry's span and its ambient sample (IGRF field, Sun, eclipse, density, velocity relative
//! to the atmosphere; `dynamics::ambient`) kept at every step, then interpolated linearly at any
//! time. With an attitude, [`EnvTable::torque_inputs`] gives the inputs of the disturbance model
//! (eq. 2 / 13, `dynamics::disturbances`).

use crate::config::Config;
use crate::dynamics::attitude::AttitudeInputs;
use crate::dynamics::disturbances::TorqueInputs;
use crate::scenario::{self, ScenarioError};
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

/// One row of the table (GCRF, SI).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Row {
    t_s: f64,
    r_gcrf_m: Vector3<f64>,
    b_gcrf_t: Vector3<f64>,
    sun_rel_gcrf_m: Vector3<f64>,
    sunlit: f64,
    rho_kgm3: f64,
    v_rel_gcrf_mps: Vector3<f64>,
}

/// The environment at the table's step over `[0, t_end]` s since the scenario epoch.
#[derive(Debug, Clone)]
pub struct EnvTable {
    rows: Vec<Row>,
    step_s: f64,
}

/// The environment at one instant (interpolated).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnvSample {
    pub r_gcrf_m: Vector3<f64>,
    pub b_gcrf_t: Vector3<f64>,
    pub sun_rel_gcrf_m: Vector3<f64>,
    pub sunlit: f64,
    pub rho_kgm3: f64,
    pub v_rel_gcrf_mps: Vector3<f64>,
}

impl EnvTable {
    /// Steps the config's plant (attitude step `step_s`, a divisor of the orbit step) to `t_end_s`.
    pub fn build(
        c: &Config,
        base_dir: &Path,
        t_end_s: f64,
        step_s: f64,
    ) -> Result<Self, ScenarioError> {
        let mut c = c.clone();
        c.integration.attitude_step_s = step_s;
        let duration = t_end_s + 2.0 * c.integration.orbit_step_s;
        let (_, mut plant) = scenario::build_plant_for(&c, base_dir, duration)?;
        let n = (t_end_s / step_s).ceil() as usize + 2;
        let mut rows = Vec::with_capacity(n);
        let none = AttitudeInputs::default();
        for _ in 0..n {
            let a = *plant
                .ambient()
                .ok_or_else(|| ScenarioError::Invalid("the plant has no environment".into()))?;
            let tr = plant.truth();
            rows.push(Row {
                t_s: crate::time::s_from_ns(tr.t_ns),
                r_gcrf_m: tr.r_gcrf_m,
                b_gcrf_t: a.b_gcrf_t,
                sun_rel_gcrf_m: a.sun_gcrf_m - tr.r_gcrf_m,
                sunlit: a.sunlit_fraction,
                rho_kgm3: a.rho_kgm3,
                v_rel_gcrf_mps: a.v_rel_gcrf_mps,
            });
            plant.step(&none);
            if let Some(f) = plant.fault() {
                return Err(ScenarioError::Invalid(format!("the orbit stopped: {f}")));
            }
        }
        Ok(EnvTable { rows, step_s })
    }

    /// The environment at `t_s` (clamped to the table).
    pub fn at(&self, t_s: f64) -> EnvSample {
        let x = (t_s / self.step_s).clamp(0.0, (self.rows.len() - 2) as f64);
        let i = x.floor() as usize;
        let f = x - i as f64;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let l = |u: &Vector3<f64>, v: &Vector3<f64>| u + (v - u) * f;
        EnvSample {
            r_gcrf_m: l(&a.r_gcrf_m, &b.r_gcrf_m),
            b_gcrf_t: l(&a.b_gcrf_t, &b.b_gcrf_t),
            sun_rel_gcrf_m: l(&a.sun_rel_gcrf_m, &b.sun_rel_gcrf_m),
            sunlit: a.sunlit + (b.sunlit - a.sunlit) * f,
            rho_kgm3: a.rho_kgm3 + (b.rho_kgm3 - a.rho_kgm3) * f,
            v_rel_gcrf_mps: l(&a.v_rel_gcrf_mps, &b.v_rel_gcrf_mps),
        }
    }

    /// The last time covered, s.
    pub fn t_end_s(&self) -> f64 {
        self.rows.last().map_or(0.0, |r| r.t_s)
    }
}

impl EnvSample {
    /// The disturbance model's inputs for the attitude `q_s_i` (GCRF → S) and the principal
    /// axes `q_a_s` (S → A, eq. A5); `b_s_t` overrides the field (a magnetometer reading).
    pub fn torque_inputs(
        &self,
        q_s_i: &UnitQuaternion<f64>,
        q_a_s: &UnitQuaternion<f64>,
        b_s_t: Option<Vector3<f64>>,
    ) -> TorqueInputs {
        TorqueInputs {
            rho_kgm3: self.rho_kgm3,
            v_rel_s_mps: q_s_i * self.v_rel_gcrf_mps,
            sun_s_m: q_s_i * self.sun_rel_gcrf_m,
            sunlit_fraction: self.sunlit,
            b_s_t: b_s_t.unwrap_or_else(|| q_s_i * self.b_gcrf_t),
            r_a_m: q_a_s * (q_s_i * self.r_gcrf_m),
        }
    }
}
