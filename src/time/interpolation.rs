//! Interpolation helpers: cubic Lagrange weights (EOP table, frames) and a uniform knot grid
//! with a small deterministic cache (frames and ephemerides).

/// Cubic Lagrange weights and their time derivatives for nodes at −1, 0, 1, 2 steps of `h`,
/// evaluated at `u` steps past node 0.
pub(crate) fn uniform_cubic_weights(u: f64, h: f64) -> ([f64; 4], [f64; 4]) {
    let w = [
        -u * (u - 1.0) * (u - 2.0) / 6.0,
        (u + 1.0) * (u - 1.0) * (u - 2.0) / 2.0,
        -(u + 1.0) * u * (u - 2.0) / 2.0,
        (u + 1.0) * u * (u - 1.0) / 6.0,
    ];
    let inv_h = 1.0 / h;
    let dw = [
        -(3.0 * u * u - 6.0 * u + 2.0) / 6.0 * inv_h,
        (3.0 * u * u - 4.0 * u - 1.0) / 2.0 * inv_h,
        -(3.0 * u * u - 2.0 * u - 2.0) / 2.0 * inv_h,
        (3.0 * u * u - 1.0) / 6.0 * inv_h,
    ];
    (w, dw)
}

/// Weights of the cubic Lagrange polynomial through abscissae `x` evaluated at `t`.
pub(super) fn lagrange4_weights(x: [f64; 4], t: f64) -> [f64; 4] {
    let mut w = [1.0; 4];
    for (j, wj) in w.iter_mut().enumerate() {
        for (m, xm) in x.iter().enumerate() {
            if m != j {
                *wj *= (t - xm) / (x[j] - xm);
            }
        }
    }
    w
}

/// Derivatives d/dt of the cubic Lagrange weights through abscissae `x` at `t`.
pub(super) fn lagrange4_derivative_weights(x: [f64; 4], t: f64) -> [f64; 4] {
    let mut dw = [0.0; 4];
    for (j, dwj) in dw.iter_mut().enumerate() {
        for m in 0..4 {
            if m == j {
                continue;
            }
            let mut term = 1.0 / (x[j] - x[m]);
            for l in 0..4 {
                if l != j && l != m {
                    term *= (t - x[l]) / (x[j] - x[l]);
                }
            }
            *dwj += term;
        }
    }
    dw
}
/// A uniform time grid anchored at J2000.0 of some scale: knot `k` sits at `k · step`.
/// Because knots depend only on their index, any cache built on the grid returns the same
/// numbers whatever order it is queried in (determinism).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct KnotGrid {
    step_ns: i64,
}

impl KnotGrid {
    /// A grid of `step_s` seconds (rounded to whole milliseconds, at least 1 s).
    pub fn new(step_s: f64) -> Option<KnotGrid> {
        if !(step_s.is_finite() && (1.0..=86_400.0 * 30.0).contains(&step_s)) {
            return None;
        }
        Some(KnotGrid {
            step_ns: ((step_s * 1e3).round() as i64) * 1_000_000,
        })
    }

    /// A grid of a whole number of seconds (at least 1 s).
    pub const fn from_secs(step_s: u32) -> KnotGrid {
        let s = if step_s == 0 { 1 } else { step_s };
        KnotGrid {
            step_ns: s as i64 * 1_000_000_000,
        }
    }

    /// Grid step (s).
    pub fn step_s(&self) -> f64 {
        self.step_ns as f64 * 1e-9
    }

    /// Grid step (ns).
    pub fn step_ns(&self) -> i64 {
        self.step_ns
    }

    /// Index of the knot at or before `t_ns` and the fraction of the step past it, in [0, 1).
    pub fn locate(&self, t_ns: i128) -> (i64, f64) {
        let step = i128::from(self.step_ns);
        let k = t_ns.div_euclid(step);
        let rem = t_ns.rem_euclid(step);
        (
            k.clamp(i128::from(i64::MIN), i128::from(i64::MAX)) as i64,
            rem as f64 / step as f64,
        )
    }

    /// Time (ns since the grid's J2000.0) of knot `k`.
    pub fn knot_ns(&self, k: i64) -> i128 {
        i128::from(k) * i128::from(self.step_ns)
    }
}

/// A fixed-size cache of grid knots (no allocation, FIFO replacement).
#[derive(Clone, Debug)]
pub struct KnotCache<K: Copy, const N: usize> {
    index: [i64; N],
    value: [Option<K>; N],
    next: usize,
}

impl<K: Copy, const N: usize> Default for KnotCache<K, N> {
    fn default() -> Self {
        KnotCache {
            index: [i64::MIN; N],
            value: [None; N],
            next: 0,
        }
    }
}

impl<K: Copy, const N: usize> KnotCache<K, N> {
    /// Knot `k`, computed by `f` (a pure function of `k`) if it is not cached.
    pub fn get(&mut self, k: i64, f: impl FnOnce(i64) -> K) -> K {
        for (idx, val) in self.index.iter().zip(self.value.iter()) {
            if *idx == k {
                if let Some(v) = val {
                    return *v;
                }
            }
        }
        let v = f(k);
        let slot = self.next;
        self.index[slot] = k;
        self.value[slot] = Some(v);
        self.next = (slot + 1) % N;
        v
    }

    /// Forget every knot.
    pub fn clear(&mut self) {
        *self = Self::default();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn knot_grid_locates() {
        let g = KnotGrid::new(3600.0).unwrap_or(KnotGrid { step_ns: 1 });
        assert_eq!(g.locate(-1), (-1, (3600e9 - 1.0) / 3600e9));
        assert_eq!(g.locate(7_200_000_000_000), (2, 0.0));
        assert!(KnotGrid::new(0.0).is_none());
        let mut c: KnotCache<f64, 3> = KnotCache::default();
        let mut calls = 0;
        for k in [1, 2, 1, 3, 4, 1, 4] {
            c.get(k, |k| {
                calls += 1;
                k as f64
            });
        }
        assert_eq!(calls, 5);
    }
}
