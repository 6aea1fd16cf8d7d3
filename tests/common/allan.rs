//! Overlapping Allan variance (IEEE Std 952-1997 Annex C, eq. C.9 in angle form) and a
//! weighted least-squares fit of the noise-term amplitudes.

/// Overlapping Allan variance of a rate record `y` (one sample per `dt_s`) at cluster sizes
/// `ms`: AVAR(τ = m·dt) = Σ (θ_{k+2m} − 2θ_{k+m} + θ_k)² / (2 τ² (N − 2m)), θ the integrated
/// angle.
pub fn overlapping_avar(y: &[f64], dt_s: f64, ms: &[usize]) -> Vec<(f64, f64)> {
    let mut theta = Vec::with_capacity(y.len() + 1);
    theta.push(0.0);
    let mut acc = 0.0;
    for v in y {
        acc += v * dt_s;
        theta.push(acc);
    }
    let n = theta.len();
    ms.iter()
        .filter(|&&m| 2 * m < n)
        .map(|&m| {
            let tau = m as f64 * dt_s;
            let count = n - 2 * m;
            let mut s = 0.0;
            for k in 0..count {
                let d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
                s += d * d;
            }
            (tau, s / (2.0 * tau * tau * count as f64))
        })
        .collect()
}

/// Log-spaced cluster sizes from 1 to `max_m` (about `per_decade` per decade, distinct).
pub fn log_cluster_sizes(max_m: usize, per_decade: usize) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    let mut k = 0.0f64;
    loop {
        let m = 10f64.powf(k / per_decade as f64).round() as usize;
        if m > max_m {
            break;
        }
        if out.last() != Some(&m) {
            out.push(m);
        }
        k += 1.0;
    }
    out
}

/// Weighted linear least squares of AVAR(τ) = Σ c_j f_j(τ): each point is weighted by its
/// expected relative variance, ∝ τ / (AVAR² · L). Returns the coefficients c_j.
pub fn fit_avar(points: &[(f64, f64)], basis: &[&dyn Fn(f64) -> f64]) -> Vec<f64> {
    let p = basis.len();
    let mut ata = vec![vec![0.0; p]; p];
    let mut atb = vec![0.0; p];
    for &(tau, avar) in points {
        let w = 1.0 / (avar * avar * tau);
        let f: Vec<f64> = basis.iter().map(|b| b(tau)).collect();
        for i in 0..p {
            atb[i] += w * f[i] * avar;
            for j in 0..p {
                ata[i][j] += w * f[i] * f[j];
            }
        }
    }
    // Gaussian elimination with partial pivoting (p ≤ 4).
    let mut a = ata;
    let mut b = atb;
    for col in 0..p {
        let piv = (col..p)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..p {
            let f = a[row][col] / a[col][col];
            for k in col..p {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; p];
    for i in (0..p).rev() {
        let s: f64 = (i + 1..p).map(|k| a[i][k] * x[k]).sum();
        x[i] = (b[i] - s) / a[i][i];
    }
    x
}
