//! Steps 3-4 of §5.1: with the inertia and the biases of steps 1-2 fixed, the residual dipole
//! m_mag and the disturbance gain K_dst of eq. 13,
//! `T_dst = K_dst ⊙ (T_d + T_srp + T_gg + m_mag × B)` (in S),
//! fitted over whole open-loop stretches (each with its own initial rate) and validated on the
//! others.
//!
//! The torque's inputs at each sample: the field in S from the magnetometer where it is
//! valid (else the IGRF of the rebuilt environment rotated by the attitude); the attitude from
//! the star tracker (slerped between valid samples up to [`MAX_ATTITUDE_GAP_S`] apart), which
//! the drag, SRP and gravity-gradient terms need (`dynamics::disturbances`, with the
//! identified inertia's principal axes). Without an attitude at a sample those three terms are
//! zero there (counted in [`Basis::no_attitude`]). Between samples the torque is interpolated
//! linearly.

use super::environment::EnvTable;
use super::model::{self, Drive, Sampling};
use super::stretches::Span;
use super::telemetry::Telemetry;
use super::torque_free::SubsetData;
use crate::dynamics::attitude::AttitudeState;
use crate::dynamics::disturbances::{DisturbanceModel, DisturbancesConfig};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Star-tracker samples farther apart than this are not interpolated, s.
pub const MAX_ATTITUDE_GAP_S: f64 = 30.0;

/// The attitude at every telemetry sample (GCRF → S), from the star tracker.
pub fn attitudes(tm: &Telemetry) -> Vec<Option<UnitQuaternion<f64>>> {
    let Some(q) = &tm.q_s_i else {
        return vec![None; tm.len()];
    };
    let mut out = q.clone();
    let valid: Vec<usize> = (0..tm.len()).filter(|&k| q[k].is_some()).collect();
    for w in valid.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (ta, tb) = (tm.t_s[a], tm.t_s[b]);
        if b - a < 2 || tb - ta > MAX_ATTITUDE_GAP_S {
            continue;
        }
        let (qa, qb) = (q[a].expect("valid"), q[b].expect("valid"));
        for (k, o) in out.iter_mut().enumerate().take(b).skip(a + 1) {
            let f = (tm.t_s[k] - ta) / (tb - ta);
            *o = qa.try_slerp(&qb, f, 1e-9).or(Some(qa));
        }
    }
    out
}

/// The torque's inputs along one stretch: per sample, the gain-free sum of drag, SRP and
/// gravity gradient, and the field, in S.
#[derive(Debug, Clone)]
pub struct Basis {
    pub t_s: Vec<f64>,
    pub t_other_s_nm: Vec<Vector3<f64>>,
    pub b_s_t: Vec<Vector3<f64>>,
    /// Samples without an attitude (drag, SRP, gravity gradient zero there).
    pub no_attitude: usize,
    /// Samples without a field (no magnetometer and no attitude): the stretch is unusable.
    pub no_field: usize,
}

/// The disturbance model of `cfg` without the residual dipole and with unit gain, for the
/// inertia `i_s` (its principal axes for the gravity gradient).
pub fn other_terms_model(
    cfg: &DisturbancesConfig,
    c: &crate::config::Config,
    i_s: &Matrix3<f64>,
) -> Result<DisturbanceModel, String> {
    let pa = crate::frames::principal_axes(i_s).map_err(|e| e.to_string())?;
    let mut d = cfg.clone();
    d.residual_dipole = false;
    d.k_dst = [1.0; 3];
    let surfaces = crate::scenario::surface_model(c).map_err(|e| e.to_string())?;
    DisturbanceModel::new(&d, surfaces, c.environment.solar_pressure, pa.i_a_kgm2, pa.q_a_s)
        .map_err(|e| format!("{e:?}"))
}

impl Basis {
    pub fn new(
        tm: &Telemetry,
        span: &Span,
        q_s_i: &[Option<UnitQuaternion<f64>>],
        env: &EnvTable,
        other: &DisturbanceModel,
    ) -> Self {
        let mut b = Basis {
            t_s: Vec::with_capacity(span.len()),
            t_other_s_nm: Vec::with_capacity(span.len()),
            b_s_t: Vec::with_capacity(span.len()),
            no_attitude: 0,
            no_field: 0,
        };
        for k in span.start..span.end {
            let t = tm.t_s[k];
            let e = env.at(t);
            let mag = tm.b_s_t.as_ref().and_then(|m| m[k]);
            let (t_other, field) = match q_s_i[k] {
                Some(q) => {
                    let inp = e.torque_inputs(&q, &other.q_a_s(), mag);
                    (other.torques(&inp).total_s_nm, Some(inp.b_s_t))
                }
                None => {
                    b.no_attitude += 1;
                    (Vector3::zeros(), mag)
                }
            };
            if field.is_none() {
                b.no_field += 1;
            }
            b.t_s.push(t);
            b.t_other_s_nm.push(t_other);
            b.b_s_t.push(field.unwrap_or_else(Vector3::zeros));
        }
        b
    }

    /// Linear interpolation of (T_other, B) at `t` (clamped to the stretch).
    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>) {
        let n = self.t_s.len();
        if n == 1 || t <= self.t_s[0] {
            return (self.t_other_s_nm[0], self.b_s_t[0]);
        }
        if t >= self.t_s[n - 1] {
            return (self.t_other_s_nm[n - 1], self.b_s_t[n - 1]);
        }
        let i = self.t_s.partition_point(|&x| x <= t) - 1;
        let f = (t - self.t_s[i]) / (self.t_s[i + 1] - self.t_s[i]);
        (
            self.t_other_s_nm[i] + (self.t_other_s_nm[i + 1] - self.t_other_s_nm[i]) * f,
            self.b_s_t[i] + (self.b_s_t[i + 1] - self.b_s_t[i]) * f,
        )
    }
}

/// Eq. 13's torque along a stretch for m_mag and K_dst.
pub struct Eq13<'a> {
    pub basis: &'a Basis,
    pub m_mag_s_am2: Vector3<f64>,
    pub k_dst: Vector3<f64>,
}

impl Drive for Eq13<'_> {
    fn torque_s(&self, t_s: f64, _s: &AttitudeState) -> Vector3<f64> {
        let (t_other, b) = self.basis.at(t_s);
        // eq. 13: K_dst ⊙ (T_d + T_srp + T_gg + m_mag × B)
        self.k_dst
            .component_mul(&(t_other + self.m_mag_s_am2.cross(&b)))
    }
}

/// Steps 3-4: shared (m_mag, K_dst), own ω0; inertia and bias fixed.
pub struct DisturbanceModelFit<'a> {
    pub i_s_kgm2: Matrix3<f64>,
    pub bias_s: Vector3<f64>,
    pub data: &'a SubsetData,
    pub bases: &'a [Basis],
    pub sampling: Sampling,
    pub weights: Vector3<f64>,
    pub fixed: Option<Vec<f64>>,
}

impl super::lsq::BlockModel for DisturbanceModelFit<'_> {
    fn n_global(&self) -> usize {
        if self.fixed.is_some() {
            0
        } else {
            6
        }
    }

    fn n_local(&self) -> usize {
        3
    }

    fn n_blocks(&self) -> usize {
        self.data.times.len()
    }

    fn block_len(&self, j: usize) -> usize {
        3 * self.data.times[j].len()
    }

    fn residuals(&self, j: usize, g: &[f64], l: &[f64], out: &mut [f64]) {
        let g = self.fixed.as_deref().unwrap_or(g);
        let mut drive = Eq13 {
            basis: &self.bases[j],
            m_mag_s_am2: Vector3::new(g[0], g[1], g[2]),
            k_dst: Vector3::new(g[3], g[4], g[5]),
        };
        model::rate_residuals(
            model::body_s(&self.i_s_kgm2),
            UnitQuaternion::identity(),
            Vector3::new(l[0], l[1], l[2]),
            &self.data.times[j],
            &self.data.meas[j],
            &self.bias_s,
            &self.weights,
            &self.sampling,
            &mut drive,
            out,
        );
    }

    fn scales(&self) -> (Vec<f64>, Vec<f64>) {
        let g = if self.fixed.is_some() {
            vec![]
        } else {
            vec![1e-2, 1e-2, 1e-2, 1.0, 1.0, 1.0]
        };
        (g, vec![1e-2; 3])
    }
}
