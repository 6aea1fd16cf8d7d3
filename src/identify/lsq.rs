//! Nonlinear least squares over block-structured models (the paper's "nonlinear least squares
//! approach", §5.1.1): Levenberg-Marquardt (Moré 1978, MINPACK; the `levenberg-marquardt`
//! crate) on parameters shared by every block (inertia, biases, m_mag, K_dst, k_det) and
//! parameters of one block each (each subset's initial rate).
//!
//! The Jacobian is by forward differences block by block: a block's residuals depend on the
//! shared parameters and its own, so a Jacobian costs (shared + own + 1) integrations of each
//! block, not (all parameters + 1) of all. Standard errors come from the Jacobian J at the
//! optimum (Seber & Wild 1989, *Nonlinear Regression*, §2.1): Cov = s² (JᵀJ)⁻¹, s² = ‖r‖²/(m − n).

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{storage::Owned, DMatrix, DVector, Dyn};

/// A model whose residuals come in independent blocks.
pub trait BlockModel: Sync {
    /// Shared parameters.
    fn n_global(&self) -> usize;
    /// Parameters of each block.
    fn n_local(&self) -> usize;
    fn n_blocks(&self) -> usize;
    /// Residuals of block `j`.
    fn block_len(&self, j: usize) -> usize;
    /// Block `j`'s (weighted) residuals for shared `g` and own `l`, into `out`.
    fn residuals(&self, j: usize, g: &[f64], l: &[f64], out: &mut [f64]);
    /// Typical magnitude of each shared parameter, then of each own one (finite-difference steps).
    fn scales(&self) -> (Vec<f64>, Vec<f64>);
}

/// The result of a fit.
#[derive(Debug, Clone)]
pub struct Fit {
    /// Shared parameters, then each block's own.
    pub x: Vec<f64>,
    /// Covariance of `x` (s² (JᵀJ)⁻¹); `None` if JᵀJ is singular.
    pub cov: Option<DMatrix<f64>>,
    /// Residual variance s².
    pub s2: f64,
    /// ‖r‖² at the optimum.
    pub sum_sq: f64,
    pub residuals: usize,
    pub evaluations: usize,
    /// Why the minimiser stopped.
    pub termination: String,
}

impl Fit {
    /// Standard error of parameter `i` (NaN without a covariance).
    pub fn se(&self, i: usize) -> f64 {
        self.cov.as_ref().map_or(f64::NAN, |c| c[(i, i)].sqrt())
    }

    /// The correlation matrix of the first `n` parameters.
    pub fn correlation(&self, n: usize) -> Option<DMatrix<f64>> {
        let c = self.cov.as_ref()?;
        Some(DMatrix::from_fn(n, n, |i, j| {
            c[(i, j)] / (c[(i, i)] * c[(j, j)]).sqrt()
        }))
    }
}

struct Problem<'a, M: BlockModel> {
    model: &'a M,
    x: DVector<f64>,
    offsets: Vec<usize>,
    m: usize,
    h_g: Vec<f64>,
    h_l: Vec<f64>,
}

impl<M: BlockModel> Problem<'_, M> {
    fn split(&self, x: &[f64], j: usize) -> (Vec<f64>, Vec<f64>) {
        let ng = self.model.n_global();
        let nl = self.model.n_local();
        (x[..ng].to_vec(), x[ng + j * nl..ng + (j + 1) * nl].to_vec())
    }

    fn all_residuals(&self, x: &[f64]) -> DVector<f64> {
        let mut r = DVector::zeros(self.m);
        let chunks = self.block_chunks(r.as_mut_slice());
        std::thread::scope(|s| {
            let per = chunks.len().div_ceil(workers());
            let mut rest = chunks;
            while !rest.is_empty() {
                let take = per.min(rest.len());
                let batch: Vec<_> = rest.drain(..take).collect();
                s.spawn(move || {
                    for (j, out) in batch {
                        let (g, l) = self.split(x, j);
                        self.model.residuals(j, &g, &l, out);
                    }
                });
            }
        });
        r
    }

    fn block_chunks<'b>(&self, r: &'b mut [f64]) -> Vec<(usize, &'b mut [f64])> {
        let mut out = Vec::with_capacity(self.model.n_blocks());
        let mut rest = r;
        for j in 0..self.model.n_blocks() {
            let (a, b) = rest.split_at_mut(self.model.block_len(j));
            out.push((j, a));
            rest = b;
        }
        out
    }

    fn jacobian_at(&self, x: &[f64]) -> DMatrix<f64> {
        let ng = self.model.n_global();
        let nl = self.model.n_local();
        let n = x.len();
        let nb = self.model.n_blocks();
        // Each block's columns: its rows × (shared + own), computed in parallel.
        let mut blocks: Vec<DMatrix<f64>> = vec![DMatrix::zeros(0, 0); nb];
        std::thread::scope(|s| {
            let per = nb.div_ceil(workers());
            for (w, chunk) in blocks.chunks_mut(per.max(1)).enumerate() {
                s.spawn(move || {
                    for (k, out) in chunk.iter_mut().enumerate() {
                        let j = w * per + k;
                        let len = self.model.block_len(j);
                        let (g, l) = self.split(x, j);
                        let mut r0 = vec![0.0; len];
                        self.model.residuals(j, &g, &l, &mut r0);
                        let mut jb = DMatrix::zeros(len, ng + nl);
                        let mut r1 = vec![0.0; len];
                        for i in 0..ng + nl {
                            let (mut g2, mut l2) = (g.clone(), l.clone());
                            let h = if i < ng {
                                let h = self.h_g[i] * g[i].abs().max(1.0);
                                g2[i] += h;
                                h
                            } else {
                                let h = self.h_l[i - ng] * l[i - ng].abs().max(1.0);
                                l2[i - ng] += h;
                                h
                            };
                            self.model.residuals(j, &g2, &l2, &mut r1);
                            for row in 0..len {
                                jb[(row, i)] = (r1[row] - r0[row]) / h;
                            }
                        }
                        *out = jb;
                    }
                });
            }
        });
        let mut jac = DMatrix::zeros(self.m, n);
        for (j, jb) in blocks.iter().enumerate() {
            let r0 = self.offsets[j];
            let len = jb.nrows();
            jac.view_mut((r0, 0), (len, ng))
                .copy_from(&jb.columns(0, ng));
            jac.view_mut((r0, ng + j * nl), (len, nl))
                .copy_from(&jb.columns(ng, nl));
        }
        jac
    }
}

/// Worker threads for the block loops (the machine's parallelism, at most 4).
fn workers() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
        .clamp(1, 4)
}

impl<M: BlockModel> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, M> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, x: &DVector<f64>) {
        self.x.copy_from(x);
    }

    fn params(&self) -> DVector<f64> {
        self.x.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.all_residuals(self.x.as_slice());
        r.iter().all(|v| v.is_finite()).then_some(r)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let j = self.jacobian_at(self.x.as_slice());
        j.iter().all(|v| v.is_finite()).then_some(j)
    }
}

/// Minimises the model's residuals from `x0` (shared, then each block's own).
pub fn fit<M: BlockModel>(model: &M, x0: &[f64]) -> Fit {
    let mut offsets = Vec::with_capacity(model.n_blocks());
    let mut m = 0;
    for j in 0..model.n_blocks() {
        offsets.push(m);
        m += model.block_len(j);
    }
    let (sg, sl) = model.scales();
    // Forward-difference step: √ε of the parameter's typical magnitude (relative to max(|x|, 1)).
    let rel = f64::EPSILON.sqrt();
    let h_g = sg.iter().map(|s| rel * s).collect();
    let h_l = sl.iter().map(|s| rel * s).collect();
    let p = Problem {
        model,
        x: DVector::from_column_slice(x0),
        offsets,
        m,
        h_g,
        h_l,
    };
    let (p, report) = LevenbergMarquardt::new()
        .with_patience(50)
        .with_ftol(1e-12)
        .with_xtol(1e-12)
        .minimize(p);
    let x = p.x.as_slice().to_vec();
    let r = p.all_residuals(&x);
    let sum_sq = r.norm_squared();
    let n = x.len();
    let s2 = if m > n {
        sum_sq / (m - n) as f64
    } else {
        f64::NAN
    };
    let j = p.jacobian_at(&x);
    let jtj = j.transpose() * &j;
    let cov = jtj.try_inverse().map(|c| c * s2);
    Fit {
        x,
        cov,
        s2,
        sum_sq,
        residuals: m,
        evaluations: report.number_of_evaluations,
        termination: format!("{:?}", report.termination),
    }
}
