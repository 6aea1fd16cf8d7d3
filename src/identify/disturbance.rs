//! Steps 3-4 of §5.1: with the inertia and the biases of steps 1-2 fixed, the residual dipole
//! m_mag and the disturbance gain K_dst of eq. 13,
//! `T_dst = K_dst ⊙ (T_d + T_srp + T_gg + m_mag × B)` (in S),
//! fitted over whole open-loop stretches (each with its own initial rate) and validated on the
//! others.
//!
//! The torque's inputs at each sample: the field in S from the magnetometer where it is
//! valid (else the IGRF of the rebuilt environment rotated by the attitude); the attitude from
//! the star tracker, carried on the gyro between fixes ([`attitudes`]), which
//! the drag, SRP and gravity-gradient terms need (`dynamics::disturbances`, with the
//! identified inertia's principal axes). Samples without an attitude are left out of the fits
//! (`identify::attitude_spans`): those three terms are unknown there, and taking them as zero
//! biased K_dst (-66 % on a synthetic record whose tracker needed 13 s to its first fix). Between
//! samples the torque is interpolated linearly.

use super::environment::{EnvSample, EnvTable};
use super::model::{self, Drive, Sampling};
use super::stretches::Span;
use super::telemetry::Telemetry;
use super::torque_free::SubsetData;
use crate::constants::GM_EARTH_EGM2008_M3S2;
use crate::dynamics::attitude::AttitudeState;
use crate::dynamics::disturbances::{
    gravity_gradient_torque, DisturbanceModel, DisturbancesConfig,
};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// Longest time an attitude is carried on the gyro from the last star-tracker fix, s.
pub const MAX_GYRO_PROPAGATION_S: f64 = 1800.0;

/// Longest gap between samples the carried attitude crosses (with the reading after it as the
/// gap's mean rate), s.
pub const MAX_CARRY_GAP_S: f64 = 10.0;

/// The attitude at every telemetry sample (GCRF → S): the star tracker's where it is valid,
/// turned from the solution's own time to the sample's on the bias-corrected gyro (the
/// tracker's latency: its 0.2-0.4 s at ~0.03 rad/s was a 9e-3 rad error); else the last one
/// carried forward on the gyro (eq. A9 over each sample interval with the reading, the
/// interval's mean rate: q_k = exp(−ω Δt) ⊗ q_{k−1}) for up to [`MAX_GYRO_PROPAGATION_S`]
/// and across gaps of at most [`MAX_CARRY_GAP_S`]; `None` beyond.
pub fn attitudes(tm: &Telemetry, bias_s: &Vector3<f64>) -> Vec<Option<UnitQuaternion<f64>>> {
    let Some(st) = &tm.q_s_i else {
        return vec![None; tm.len()];
    };
    let mut out = Vec::with_capacity(tm.len());
    let mut carried: Option<(UnitQuaternion<f64>, f64)> = None; // (q, time of the last fix)
    for (k, st_k) in st.iter().enumerate() {
        let age = tm.st_t_s.as_ref().map_or(0.0, |ts| tm.t_s[k] - ts[k]);
        if let Some(q) = st_k.filter(|_| age.is_finite() && age.abs() <= MAX_CARRY_GAP_S) {
            let w = tm.omega_s_radps[k] - bias_s;
            let q = UnitQuaternion::from_scaled_axis(-w * age) * q;
            carried = Some((q, tm.t_s[k]));
            out.push(Some(q));
            continue;
        }
        let dt = if k > 0 {
            tm.t_s[k] - tm.t_s[k - 1]
        } else {
            f64::INFINITY
        };
        carried = carried.filter(|(_, t_fix)| {
            dt <= MAX_CARRY_GAP_S && tm.gyro_valid[k] && tm.t_s[k] - t_fix <= MAX_GYRO_PROPAGATION_S
        });
        carried = carried.map(|(q, t_fix)| {
            let w = tm.omega_s_radps[k] - bias_s;
            (UnitQuaternion::from_scaled_axis(-w * dt) * q, t_fix)
        });
        out.push(carried.map(|(q, _)| q));
    }
    out
}

/// The torque's inputs along one stretch: per sample, the gain-free sum of drag and SRP, the
/// gravity gradient's geometry, and the field, in S. The gravity gradient is kept as geometry
/// because it depends on the inertia being fitted (a basis built with steps 1-2's inertia made
/// it 13 % wrong once the joint fit moved the inertia, and K_dst 22 % wrong with it).
#[derive(Debug, Clone)]
pub struct Basis {
    pub t_s: Vec<f64>,
    /// Drag + SRP, N·m.
    pub t_other_s_nm: Vec<Vector3<f64>>,
    /// The geocentric position in S for the gravity gradient, m (zero without an attitude or
    /// with the term off).
    pub r_s_m: Vec<Vector3<f64>>,
    pub b_s_t: Vec<Vector3<f64>>,
    /// Samples without a field (no magnetometer and no attitude): the stretch is unusable.
    pub no_field: usize,
}

/// The disturbance terms of eq. 13 other than the residual dipole, with unit gain.
pub struct OtherTerms {
    /// Drag and SRP (`dynamics::disturbances`; its gravity gradient and dipole off).
    pub model: DisturbanceModel,
    pub gravity_gradient: bool,
}

impl OtherTerms {
    /// Whether any term needs the attitude (drag, SRP, gravity gradient).
    pub fn needs_attitude(&self) -> bool {
        self.gravity_gradient || self.model.any_term()
    }

    /// Drag + SRP, the geocentric position (zero with the gravity gradient off) and the field,
    /// in S, at one sample with attitude `q_s_i` and (optionally) a magnetometer reading.
    fn inputs(
        &self,
        e: &EnvSample,
        q_s_i: &UnitQuaternion<f64>,
        mag: Option<Vector3<f64>>,
    ) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let inp = e.torque_inputs(q_s_i, &UnitQuaternion::identity(), mag);
        let r_s = if self.gravity_gradient {
            inp.r_a_m
        } else {
            Vector3::zeros()
        };
        (self.model.torques(&inp).total_s_nm, r_s, inp.b_s_t)
    }

    /// Drag + SRP + gravity gradient for inertia `i_s_kgm2` (S, N·m), and the field in S.
    pub fn torque_s(
        &self,
        e: &EnvSample,
        q_s_i: &UnitQuaternion<f64>,
        mag: Option<Vector3<f64>>,
        i_s_kgm2: &Matrix3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let (t, r_s, b) = self.inputs(e, q_s_i, mag);
        (t + gravity_gradient_s(&r_s, i_s_kgm2), b)
    }
}

/// The gravity gradient (A22) in S for the position `r_s_m` in S (zero at r = 0).
fn gravity_gradient_s(r_s_m: &Vector3<f64>, i_s_kgm2: &Matrix3<f64>) -> Vector3<f64> {
    gravity_gradient_torque(GM_EARTH_EGM2008_M3S2, r_s_m, i_s_kgm2)
}

/// The terms of `cfg` other than the residual dipole, with unit gain.
pub fn other_terms_model(
    cfg: &DisturbancesConfig,
    c: &crate::config::Config,
) -> Result<OtherTerms, String> {
    let mut d = cfg.clone();
    d.residual_dipole = false;
    d.gravity_gradient = false;
    d.k_dst = [1.0; 3];
    let surfaces = crate::scenario::surface_model(c).map_err(|e| e.to_string())?;
    let model = DisturbanceModel::new(
        &d,
        surfaces,
        c.environment.solar_pressure,
        Vector3::repeat(1.0),
        UnitQuaternion::identity(),
    )
    .map_err(|e| format!("{e:?}"))?;
    Ok(OtherTerms {
        model,
        gravity_gradient: cfg.gravity_gradient,
    })
}

impl Basis {
    /// One basis per span of `spans` (see [`Basis::new`]).
    pub fn along<'s>(
        tm: &Telemetry,
        spans: impl IntoIterator<Item = &'s Span>,
        q_s_i: &[Option<UnitQuaternion<f64>>],
        env: &EnvTable,
        other: &OtherTerms,
    ) -> Vec<Self> {
        spans
            .into_iter()
            .map(|s| Basis::new(tm, s, q_s_i, env, other))
            .collect()
    }

    /// The inputs along `span`. Where a sample has no attitude, drag, SRP and the gravity
    /// gradient are zero (the eq. 13 fits cut such samples out first,
    /// `identify::attitude_spans`; the 100 s subsets of steps 1-2 keep them).
    pub fn new(
        tm: &Telemetry,
        span: &Span,
        q_s_i: &[Option<UnitQuaternion<f64>>],
        env: &EnvTable,
        other: &OtherTerms,
    ) -> Self {
        let mut b = Basis {
            t_s: Vec::with_capacity(span.len()),
            t_other_s_nm: Vec::with_capacity(span.len()),
            r_s_m: Vec::with_capacity(span.len()),
            b_s_t: Vec::with_capacity(span.len()),
            no_field: 0,
        };
        for k in span.start..span.end {
            let t = tm.t_s[k];
            let e = env.at(t);
            let mag = tm.b_s_t.as_ref().and_then(|m| m[k]);
            let (t_other, r_s, field) = match q_s_i[k] {
                Some(q) => {
                    let (t, r_s, b) = other.inputs(&e, &q, mag);
                    (t, r_s, Some(b))
                }
                None => (Vector3::zeros(), Vector3::zeros(), mag),
            };
            if field.is_none() {
                b.no_field += 1;
            }
            b.t_s.push(t);
            b.t_other_s_nm.push(t_other);
            b.r_s_m.push(r_s);
            b.b_s_t.push(field.unwrap_or_else(Vector3::zeros));
        }
        b
    }

    /// Linear interpolation of (drag + SRP, position, B) at `t` (clamped to the stretch).
    fn at(&self, t: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let n = self.t_s.len();
        let pick = |i: usize| (self.t_other_s_nm[i], self.r_s_m[i], self.b_s_t[i]);
        if n == 1 || t <= self.t_s[0] {
            return pick(0);
        }
        if t >= self.t_s[n - 1] {
            return pick(n - 1);
        }
        let i = self.t_s.partition_point(|&x| x <= t) - 1;
        let f = (t - self.t_s[i]) / (self.t_s[i + 1] - self.t_s[i]);
        let l = |a: &[Vector3<f64>]| a[i] + (a[i + 1] - a[i]) * f;
        (l(&self.t_other_s_nm), l(&self.r_s_m), l(&self.b_s_t))
    }
}

/// Eq. 13's torque along a stretch for m_mag and K_dst, with the gravity gradient of the
/// inertia `i_s_kgm2`.
pub struct Eq13<'a> {
    pub basis: &'a Basis,
    pub m_mag_s_am2: Vector3<f64>,
    pub k_dst: Vector3<f64>,
    pub i_s_kgm2: Matrix3<f64>,
}

impl Drive for Eq13<'_> {
    fn torque_s(&self, t_s: f64, _s: &AttitudeState) -> Vector3<f64> {
        let (t_ds, r_s, b) = self.basis.at(t_s);
        let t_gg = gravity_gradient_s(&r_s, &self.i_s_kgm2);
        // eq. 13: K_dst ⊙ (T_d + T_srp + T_gg + m_mag × B)
        self.k_dst
            .component_mul(&(t_ds + t_gg + self.m_mag_s_am2.cross(&b)))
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
    /// Stage A of the fit: K_dst held at 1 (only m_mag shared-free; see `identify::steps_3_4`).
    pub unit_gain: bool,
}

impl DisturbanceModelFit<'_> {
    /// The six shared values (m_mag, K_dst) of parameters `g`.
    fn shared(&self, g: &[f64]) -> [f64; 6] {
        let g = self.fixed.as_deref().unwrap_or(g);
        if self.unit_gain {
            [g[0], g[1], g[2], 1.0, 1.0, 1.0]
        } else {
            [g[0], g[1], g[2], g[3], g[4], g[5]]
        }
    }

    /// The model's (bias-free) rates of stretch `j`.
    pub fn rates(&self, j: usize, g: &[f64], l: &[f64]) -> Vec<Vector3<f64>> {
        let g = self.shared(g);
        let mut drive = Eq13 {
            basis: &self.bases[j],
            m_mag_s_am2: Vector3::new(g[0], g[1], g[2]),
            k_dst: Vector3::new(g[3], g[4], g[5]),
            i_s_kgm2: self.i_s_kgm2,
        };
        match model::body_s(&self.i_s_kgm2) {
            Some(b) => model::model_rates(
                &b,
                UnitQuaternion::identity(),
                Vector3::new(l[0], l[1], l[2]),
                &self.data.times[j],
                &self.sampling,
                &mut drive,
            ),
            None => vec![Vector3::repeat(f64::NAN); self.data.times[j].len()],
        }
    }
}

impl super::lsq::BlockModel for DisturbanceModelFit<'_> {
    fn n_global(&self) -> usize {
        match (&self.fixed, self.unit_gain) {
            (Some(_), _) => 0,
            (None, true) => 3,
            (None, false) => 6,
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
        let g = self.shared(g);
        let mut drive = Eq13 {
            basis: &self.bases[j],
            m_mag_s_am2: Vector3::new(g[0], g[1], g[2]),
            k_dst: Vector3::new(g[3], g[4], g[5]),
            i_s_kgm2: self.i_s_kgm2,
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
        let mut g = vec![1e-2, 1e-2, 1e-2, 1.0, 1.0, 1.0];
        g.truncate(self.n_global());
        (g, vec![1e-2; 3])
    }
}

/// Eq. 13's m_mag and K_dst in coordinates where the fit's valley is straight:
/// `g = (K_x K_y K_z)^⅓`, `a = ln(K_x/g)`, `b = ln(K_y/g)` (so `K_z/g = e^{−a−b}`) and
/// `m' = g m_mag`. Then `K ⊙ (T_o + m × B) = k̂ ⊙ (g T_o + m' × B)` with `k̂ = K/g`: the
/// dominant `m × B` term fixes `m'`, `a` and `b`, and `g` enters only through the small drag,
/// SRP and gravity-gradient terms, linearly. In (m_mag, K_dst) the same valley is the curved
/// `K m = const`, which a Levenberg-Marquardt step (a straight line) can only follow in short
/// steps.
pub mod gains {
    use nalgebra::{DMatrix, Vector3};

    /// `[m'_x, m'_y, m'_z, a, b, g]` of `m_mag`, `k_dst` (all K_dst > 0).
    pub fn to_fit(m: &Vector3<f64>, k: &Vector3<f64>) -> [f64; 6] {
        let g = (k.x * k.y * k.z).cbrt();
        [m.x * g, m.y * g, m.z * g, (k.x / g).ln(), (k.y / g).ln(), g]
    }

    /// `(m_mag, K_dst)` of the fit coordinates `p` (see [`to_fit`]).
    pub fn from_fit(p: &[f64]) -> (Vector3<f64>, Vector3<f64>) {
        let g = p[5];
        let k = Vector3::new(p[3].exp(), p[4].exp(), (-p[3] - p[4]).exp()) * g;
        (Vector3::new(p[0], p[1], p[2]) / g, k)
    }

    /// ∂(m_mag, K_dst)/∂p at `p`: 6×6, for the covariance by the delta method.
    pub fn jacobian(p: &[f64]) -> DMatrix<f64> {
        let g = p[5];
        let e = [p[3].exp(), p[4].exp(), (-p[3] - p[4]).exp()];
        let mut j = DMatrix::zeros(6, 6);
        for i in 0..3 {
            j[(i, i)] = 1.0 / g;
            j[(i, 5)] = -p[i] / (g * g);
            j[(3 + i, 5)] = e[i];
        }
        j[(3, 3)] = g * e[0];
        j[(4, 4)] = g * e[1];
        j[(5, 3)] = -g * e[2];
        j[(5, 4)] = -g * e[2];
        j
    }
}

/// The joint refinement: everything of steps 1-4 at once on the step-3 stretches — the
/// inertia shape, the biases, m_mag and K_dst shared (in [`gains`] coordinates), each
/// stretch's ω0 its own — so that no torque the model neglects biases the others (steps 1-2
/// neglect eq. 13 over subsets longer than the eq. 11 window). Starts from the alternation's
/// values.
pub struct JointFit<'a> {
    pub shape: super::torque_free::InertiaShape,
    pub data: &'a SubsetData,
    pub bases: &'a [Basis],
    pub sampling: Sampling,
    pub weights: Vector3<f64>,
}

impl super::lsq::BlockModel for JointFit<'_> {
    fn n_global(&self) -> usize {
        self.shape.n() + 9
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
        let n = self.shape.n();
        let bias = Vector3::new(g[n], g[n + 1], g[n + 2]);
        let (m_mag_s_am2, k_dst) = gains::from_fit(&g[n + 3..n + 9]);
        let i_s_kgm2 = self.shape.matrix(&g[..n]);
        let mut drive = Eq13 {
            basis: &self.bases[j],
            m_mag_s_am2,
            k_dst,
            i_s_kgm2,
        };
        model::rate_residuals(
            model::body_s(&i_s_kgm2),
            UnitQuaternion::identity(),
            Vector3::new(l[0], l[1], l[2]),
            &self.data.times[j],
            &self.data.meas[j],
            &bias,
            &self.weights,
            &self.sampling,
            &mut drive,
            out,
        );
    }

    fn scales(&self) -> (Vec<f64>, Vec<f64>) {
        let mut g = vec![1.0; self.shape.n()];
        if self.shape.products {
            g[2..].fill(1e-2);
        }
        g.extend([1e-3; 3]);
        g.extend([1e-2, 1e-2, 1e-2, 0.1, 0.1, 1.0]);
        (g, vec![1e-2; 3])
    }
}

impl JointFit<'_> {
    /// The fit's parameters and covariance with [`gains`] coordinates mapped back to
    /// `[shape, bias, m_mag, K_dst, ω0…]` (covariance by the delta method).
    pub fn to_mk(&self, f: &super::lsq::Fit) -> super::lsq::Fit {
        let o = self.shape.n() + 3;
        let p = &f.x[o..o + 6];
        let (m, k) = gains::from_fit(p);
        let mut out = f.clone();
        out.x[o..o + 3].copy_from_slice(m.as_slice());
        out.x[o + 3..o + 6].copy_from_slice(k.as_slice());
        if let Some(c) = &f.cov {
            let mut g = nalgebra::DMatrix::identity(c.nrows(), c.ncols());
            g.view_mut((o, o), (6, 6)).copy_from(&gains::jacobian(p));
            out.cov = Some(&g * c * g.transpose());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::attitudes;
    use crate::identify::telemetry::Telemetry;
    use nalgebra::{UnitQuaternion, Vector3};

    /// A tracker solution 0.3 s older than its row is turned to the row's time on the gyro
    /// (constant rate: exact), and without the solution times the row's time is assumed.
    #[test]
    fn a_tracker_solution_is_turned_from_its_own_time_to_the_rows() {
        let w = Vector3::new(0.01, -0.02, 0.03);
        let bias = Vector3::new(1e-3, 0.0, -1e-3);
        // q_s_i(t) = exp(−ω t) ⊗ q0 for a constant body rate ω (the module's convention).
        let q0 = UnitQuaternion::from_euler_angles(0.3, -0.2, 1.0);
        let q_at = |t: f64| UnitQuaternion::from_scaled_axis(-w * t) * q0;
        let t_s: Vec<f64> = (0..5).map(|k| 10.0 + k as f64).collect();
        let st_t: Vec<f64> = t_s.iter().map(|t| t - 0.3).collect();
        let tm = Telemetry {
            t_s: t_s.clone(),
            omega_s_radps: vec![w + bias; 5],
            gyro_valid: vec![true; 5],
            q_s_i: Some(st_t.iter().map(|t| Some(q_at(*t))).collect()),
            st_t_s: Some(st_t),
            line: (2..7).collect(),
            ..Default::default()
        };
        let q = attitudes(&tm, &bias);
        for (k, t) in t_s.iter().enumerate() {
            let err = q[k].expect("a fix").angle_to(&q_at(*t));
            assert!(err < 1e-12, "row {k}: {err} rad");
        }
        let untimed = Telemetry {
            st_t_s: None,
            ..tm.clone()
        };
        let q = attitudes(&untimed, &bias);
        let err = q[0].expect("a fix").angle_to(&q_at(t_s[0]));
        assert!((err - 0.3 * w.norm()).abs() < 1e-9, "{err}");
    }
}
