//! Steps 1-2 of §5.1: the torque-free dynamics (eq. 8 with T_dst neglected, eq. 10), fitted
//! over the identification subsets for the inertia, the gyro biases (eq. 5) and each subset's
//! initial rate, then validated on the other subsets with the inertia and biases fixed (each
//! validation subset's initial rate still fitted).
//!
//! Eq. 8 without torque is homogeneous in the inertia (I → cI leaves ω̇ unchanged), so only its
//! shape is observable: the parameters are I_yy/I_xx, I_zz/I_xx (and, optionally, the products
//! over I_xx) with the trace held at the prior's (the config's `spacecraft.inertia_s_kgm2`).
//!
//! Weights: a first fit with unit weights gives each axis's residual RMS σ_a; the fit is then
//! repeated with weights 1/σ_a (the noisier Z gyro counts less), so s² ≈ 1 and the standard
//! errors of `lsq` hold per axis.

use super::disturbance::{Basis, Eq13};
use super::lsq::{self, BlockModel, Fit};
use super::model::{self, Sampling, TorqueFree};
use super::stretches::Span;
use super::telemetry::Telemetry;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};

/// The inertia parametrisation (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InertiaShape {
    /// The trace held fixed, kg·m².
    pub trace_kgm2: f64,
    /// Whether the products of inertia are free.
    pub products: bool,
}

impl InertiaShape {
    pub fn n(&self) -> usize {
        if self.products {
            5
        } else {
            2
        }
    }

    /// The inertia in S for parameters `p` (`n()` of them).
    pub fn matrix(&self, p: &[f64]) -> Matrix3<f64> {
        let (ry, rz) = (p[0], p[1]);
        let (pxy, pxz, pyz) = if self.products {
            (p[2], p[3], p[4])
        } else {
            (0.0, 0.0, 0.0)
        };
        let ixx = self.trace_kgm2 / (1.0 + ry + rz);
        Matrix3::new(1.0, pxy, pxz, pxy, ry, pyz, pxz, pyz, rz) * ixx
    }

    /// Parameters of a prior inertia in S (its products dropped unless free).
    pub fn params_of(&self, i: &Matrix3<f64>) -> Vec<f64> {
        let ixx = i[(0, 0)];
        let mut p = vec![i[(1, 1)] / ixx, i[(2, 2)] / ixx];
        if self.products {
            p.extend([i[(0, 1)] / ixx, i[(0, 2)] / ixx, i[(1, 2)] / ixx]);
        }
        p
    }

    /// [I_xx, I_yy, I_zz, I_xy, I_xz, I_yz] and their covariance from the parameters' `cov`.
    pub fn moments(&self, p: &[f64], cov: Option<&nalgebra::DMatrix<f64>>) -> ([f64; 6], [f64; 6]) {
        let f = |p: &[f64]| {
            let m = self.matrix(p);
            [
                m[(0, 0)],
                m[(1, 1)],
                m[(2, 2)],
                m[(0, 1)],
                m[(0, 2)],
                m[(1, 2)],
            ]
        };
        let v = f(p);
        let mut se = [f64::NAN; 6];
        if let Some(c) = cov {
            let n = self.n();
            // Delta method with a numerical gradient of the map.
            let mut g = nalgebra::DMatrix::zeros(6, n);
            for j in 0..n {
                let h = 1e-7 * p[j].abs().max(1e-3);
                let mut q = p.to_vec();
                q[j] += h;
                let v2 = f(&q);
                for i in 0..6 {
                    g[(i, j)] = (v2[i] - v[i]) / h;
                }
            }
            let c = c.view((0, 0), (n, n));
            let ci = &g * c * g.transpose();
            for (i, s) in se.iter_mut().enumerate() {
                *s = ci[(i, i)].sqrt();
            }
        }
        (v, se)
    }
}

/// The subsets' data, for one fit.
pub struct SubsetData {
    pub times: Vec<Vec<f64>>,
    pub meas: Vec<Vec<Vector3<f64>>>,
}

impl SubsetData {
    pub fn new(tm: &Telemetry, spans: &[Span]) -> Self {
        SubsetData {
            times: spans
                .iter()
                .map(|s| tm.t_s[s.start..s.end].to_vec())
                .collect(),
            meas: spans
                .iter()
                .map(|s| tm.omega_s_radps[s.start..s.end].to_vec())
                .collect(),
        }
    }

    /// Initial-rate guesses: each subset's first reading less `bias`.
    pub fn omega0_guess(&self, bias: &Vector3<f64>) -> Vec<f64> {
        self.meas
            .iter()
            .flat_map(|m| {
                let w = m[0] - bias;
                [w.x, w.y, w.z]
            })
            .collect()
    }
}

/// The torque-free model over some subsets: shared (inertia shape, bias), own ω0.
pub struct TorqueFreeModel<'a> {
    pub shape: InertiaShape,
    pub data: &'a SubsetData,
    pub sampling: Sampling,
    pub weights: Vector3<f64>,
    /// When set, the shared parameters are fixed at these (validation: only ω0 is fitted).
    pub fixed: Option<Vec<f64>>,
    /// The refinement's disturbance torque (eq. 13): each subset's inputs, m_mag, K_dst.
    pub disturbance: Option<(&'a [Basis], Vector3<f64>, Vector3<f64>)>,
}

impl TorqueFreeModel<'_> {
    fn n_shared(&self) -> usize {
        self.shape.n() + 3
    }

    fn shared<'b>(&'b self, g: &'b [f64]) -> &'b [f64] {
        self.fixed.as_deref().unwrap_or(g)
    }

    /// The inertia and bias of shared parameters `g`.
    fn unpack(&self, g: &[f64]) -> (Matrix3<f64>, Vector3<f64>) {
        let g = self.shared(g);
        let n = self.shape.n();
        (
            self.shape.matrix(&g[..n]),
            Vector3::new(g[n], g[n + 1], g[n + 2]),
        )
    }

    /// The model's (bias-free) rates of subset `j`.
    pub fn rates(&self, j: usize, g: &[f64], l: &[f64]) -> Vec<Vector3<f64>> {
        let (i_s, _) = self.unpack(g);
        let Some(body) = model::body_s(&i_s) else {
            return vec![Vector3::repeat(f64::NAN); self.data.times[j].len()];
        };
        let w0 = Vector3::new(l[0], l[1], l[2]);
        let (t, s) = (&self.data.times[j], &self.sampling);
        let q0 = UnitQuaternion::identity();
        match self.disturbance {
            Some((b, m, k)) => {
                let mut d = Eq13 {
                    basis: &b[j],
                    m_mag_s_am2: m,
                    k_dst: k,
                    i_s_kgm2: i_s,
                };
                model::model_rates(&body, q0, w0, t, s, &mut d)
            }
            None => model::model_rates(&body, q0, w0, t, s, &mut TorqueFree),
        }
    }
}

impl BlockModel for TorqueFreeModel<'_> {
    fn n_global(&self) -> usize {
        if self.fixed.is_some() {
            0
        } else {
            self.n_shared()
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
        let (i_s, bias) = self.unpack(g);
        let body = model::body_s(&i_s);
        let w0 = Vector3::new(l[0], l[1], l[2]);
        let (t, meas) = (&self.data.times[j], &self.data.meas[j]);
        let (w, s) = (&self.weights, &self.sampling);
        let q0 = UnitQuaternion::identity();
        match self.disturbance {
            Some((b, m, k)) => {
                let mut d = Eq13 {
                    basis: &b[j],
                    m_mag_s_am2: m,
                    k_dst: k,
                    i_s_kgm2: i_s,
                };
                model::rate_residuals(body, q0, w0, t, meas, &bias, w, s, &mut d, out)
            }
            None => model::rate_residuals(body, q0, w0, t, meas, &bias, w, s, &mut TorqueFree, out),
        }
    }

    fn scales(&self) -> (Vec<f64>, Vec<f64>) {
        let mut g = vec![1.0; self.shape.n()];
        if self.shape.products {
            g[2..].fill(1e-2);
        }
        g.extend([1e-3; 3]);
        if self.fixed.is_some() {
            g.clear();
        }
        (g, vec![1e-2; 3])
    }
}

/// Per-axis RMS of a fit's unweighted residuals (from the weighted ones and the weights).
pub fn axis_rms(model: &impl BlockModel, x: &[f64], weights: &Vector3<f64>) -> Vector3<f64> {
    let ng = model.n_global();
    let nl = model.n_local();
    let mut ss = Vector3::zeros();
    let mut n = 0usize;
    for j in 0..model.n_blocks() {
        let mut r = vec![0.0; model.block_len(j)];
        model.residuals(j, &x[..ng], &x[ng + j * nl..ng + (j + 1) * nl], &mut r);
        for c in r.chunks(3) {
            for a in 0..3 {
                ss[a] += (c[a] / weights[a]).powi(2);
            }
            n += 1;
        }
    }
    (ss / n.max(1) as f64).map(f64::sqrt)
}

/// Fits with unit weights, then again with 1/σ_a from the first fit's residuals; returns the
/// second fit and the weights.
pub fn fit_reweighted<M: BlockModel>(
    make: impl Fn(Vector3<f64>) -> M,
    x0: &[f64],
) -> (Fit, Vector3<f64>) {
    let w1 = Vector3::repeat(1.0);
    let m1 = make(w1);
    let f1 = lsq::fit(&m1, x0);
    let rms = axis_rms(&m1, &f1.x, &w1);
    let w2 = rms.map(|s| {
        if s > 0.0 && s.is_finite() {
            1.0 / s
        } else {
            1.0
        }
    });
    let m2 = make(w2);
    let f2 = lsq::fit(&m2, &f1.x);
    (f2, w2)
}
