//! §6.1: the detumbling gain k_det of the B-dot law (eq. 14, m = −k_det Ḃ) and the initial
//! rate, fitted on one detumbling stretch and validated on the others (the paper: stretch 2
//! identifies, 1 and 3 validate; here the first stretch that starts on a star-tracker fix
//! identifies, `identify::detumble_fit`).
//!
//! The model integrates the attitude too (the field in S is the rebuilt environment's IGRF
//! rotated by the model's own attitude, eq. A23), starting from the star tracker's attitude at
//! the stretch's start, and flies the unit's discrete law (`unit::detumble`): every control
//! period the torquers are off for the relax time, then the field is sampled and
//! m = −k_det (B_k − B_{k−1}) / Δt (eq. 14 with a first difference), clamped per rod, is held
//! to the end of the period. The disturbances of eq. 13 with the identified m_mag and K_dst act
//! throughout. Control cycles start at multiples of the period from `phase_s`.

use super::environment::EnvTable;
use super::lsq::BlockModel;
use super::model::{self, Drive, Sampling};
use super::torque_free::SubsetData;
use crate::dynamics::attitude::AttitudeState;
use crate::dynamics::disturbances::DisturbanceModel;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The unit's B-dot timing and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BdotTiming {
    pub period_s: f64,
    pub relax_s: f64,
    /// Time of a cycle start, s since the epoch.
    pub phase_s: f64,
    /// Largest dipole of each rod (along S X, Y, Z), A·m².
    pub m_max_am2: [f64; 3],
}

/// The B-dot law and the disturbances along the model's attitude.
pub struct BdotDrive<'a> {
    pub env: &'a EnvTable,
    pub disturbances: &'a DisturbanceModel,
    pub k_det: f64,
    pub timing: BdotTiming,
    cycle: i64,
    sampled: bool,
    prev: Option<(f64, Vector3<f64>)>,
    m_s_am2: Vector3<f64>,
}

impl<'a> BdotDrive<'a> {
    pub fn new(
        env: &'a EnvTable,
        disturbances: &'a DisturbanceModel,
        k_det: f64,
        timing: BdotTiming,
    ) -> Self {
        BdotDrive {
            env,
            disturbances,
            k_det,
            timing,
            cycle: i64::MIN,
            sampled: false,
            prev: None,
            m_s_am2: Vector3::zeros(),
        }
    }
}

impl Drive for BdotDrive<'_> {
    fn at_node(&mut self, t: f64, s: &AttitudeState) {
        let p = &self.timing;
        let k = ((t - p.phase_s) / p.period_s + 1e-9).floor() as i64;
        if k != self.cycle {
            // A new cycle: the torquers off for the relax time.
            self.cycle = k;
            self.sampled = false;
            self.m_s_am2 = Vector3::zeros();
        }
        let t_sample = p.phase_s + k as f64 * p.period_s + p.relax_s;
        if !self.sampled && t >= t_sample - 1e-9 {
            let b = s.q_a_i * self.env.at(t).b_gcrf_t;
            if let Some((tp, bp)) = self.prev {
                // eq. 14 with a first difference, clamped per rod.
                let m = -(b - bp) * (self.k_det / (t - tp));
                for a in 0..3 {
                    self.m_s_am2[a] = m[a].clamp(-p.m_max_am2[a], p.m_max_am2[a]);
                }
            }
            self.prev = Some((t, b));
            self.sampled = true;
        }
    }

    fn torque_s(&self, t: f64, s: &AttitudeState) -> Vector3<f64> {
        let e = self.env.at(t);
        let b = s.q_a_i * e.b_gcrf_t;
        let inp = e.torque_inputs(&s.q_a_i, &self.disturbances.q_a_s(), Some(b));
        // eq. A13 (m × B) plus eq. 13.
        self.m_s_am2.cross(&b) + self.disturbances.torques(&inp).total_s_nm
    }
}

/// The detumble fit: shared k_det, own ω0 and initial-attitude correction; inertia, bias and
/// disturbances fixed.
pub struct DetumbleFit<'a> {
    pub i_s_kgm2: Matrix3<f64>,
    pub bias_s: Vector3<f64>,
    pub data: &'a SubsetData,
    /// Each stretch's attitude at its model start.
    pub q0_s_i: Vec<UnitQuaternion<f64>>,
    pub env: &'a EnvTable,
    pub disturbances: &'a DisturbanceModel,
    pub timing: BdotTiming,
    pub sampling: Sampling,
    pub weights: Vector3<f64>,
    pub fixed: Option<Vec<f64>>,
}

impl DetumbleFit<'_> {
    /// Stretch `j`'s initial attitude turned by the rotation vector `dtheta` (its own
    /// parameters 4-6: the attitude at the start is carried on the gyro from the last
    /// star-tracker fix, the unit leaving the tracker unused while detumbling, so it is fitted
    /// with the initial rate: q0 = exp(δθ) ⊗ q0,carried).
    fn q0(&self, j: usize, dtheta: &[f64]) -> UnitQuaternion<f64> {
        UnitQuaternion::from_scaled_axis(Vector3::new(dtheta[0], dtheta[1], dtheta[2]))
            * self.q0_s_i[j]
    }

    /// The model's rates of stretch `j` for k_det and its own parameters (ω0, δθ0).
    pub fn rates(&self, j: usize, k_det: f64, l: &[f64]) -> Vec<Vector3<f64>> {
        let mut drive = BdotDrive::new(self.env, self.disturbances, k_det, self.timing);
        let omega0 = Vector3::new(l[0], l[1], l[2]);
        match model::body_s(&self.i_s_kgm2) {
            Some(b) => model::model_rates(
                &b,
                self.q0(j, &l[3..6]),
                omega0,
                &self.data.times[j],
                &self.sampling,
                &mut drive,
            ),
            None => vec![Vector3::repeat(f64::NAN); self.data.times[j].len()],
        }
    }
}

impl BlockModel for DetumbleFit<'_> {
    fn n_global(&self) -> usize {
        if self.fixed.is_some() {
            0
        } else {
            1
        }
    }

    fn n_local(&self) -> usize {
        6
    }

    fn n_blocks(&self) -> usize {
        self.data.times.len()
    }

    fn block_len(&self, j: usize) -> usize {
        3 * self.data.times[j].len()
    }

    fn residuals(&self, j: usize, g: &[f64], l: &[f64], out: &mut [f64]) {
        let g = self.fixed.as_deref().unwrap_or(g);
        let mut drive = BdotDrive::new(self.env, self.disturbances, g[0], self.timing);
        model::rate_residuals(
            model::body_s(&self.i_s_kgm2),
            self.q0(j, &l[3..6]),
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
            vec![1.0]
        };
        (g, vec![1e-2, 1e-2, 1e-2, 1e-2, 1e-2, 1e-2])
    }
}
