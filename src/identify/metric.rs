//! The paper's eq. 12: Σ_k |ω_in-orbit(k) − ω_model(k)| over a subset, per axis (the ℓ² norm
//! of a scalar difference is its absolute value), with the identified gyro bias subtracted from
//! the data (§5.1.1, "their respective values were subtracted from each axis").

use nalgebra::Vector3;

/// Eq. 12 of one subset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SubsetMetric {
    /// The subset's index among all subsets (or stretches) of its kind, from 0.
    pub index: usize,
    pub t0_s: f64,
    pub duration_s: f64,
    pub samples: usize,
    /// Σ_k |Δω_a(k)| per axis, rad/s.
    pub sum_abs_radps: [f64; 3],
}

/// Eq. 12 for measured rates `meas`, bias `bias` and model rates `model` (NaN where the
/// model failed, which makes the sum NaN: never dropped).
pub fn eq12(
    index: usize,
    times: &[f64],
    meas: &[Vector3<f64>],
    bias: &Vector3<f64>,
    model: &[Vector3<f64>],
) -> SubsetMetric {
    let mut s = [0.0; 3];
    for (m, w) in meas.iter().zip(model) {
        let d = m - bias - w;
        for (s_a, d_a) in s.iter_mut().zip(d.iter()) {
            *s_a += d_a.abs();
        }
    }
    SubsetMetric {
        index,
        t0_s: times[0],
        duration_s: times[times.len() - 1] - times[0],
        samples: times.len(),
        sum_abs_radps: s,
    }
}

/// Per-axis mean of the subsets' eq. 12 sums.
pub fn mean(ms: &[SubsetMetric]) -> [f64; 3] {
    let mut s = [0.0; 3];
    for m in ms {
        for (s_a, v) in s.iter_mut().zip(m.sum_abs_radps) {
            *s_a += v;
        }
    }
    s.map(|v| v / ms.len().max(1) as f64)
}
