//! Fixed-step integrators and the orbit interpolant.
//!
//! * [`rk4_step`]: the classical 4th-order Runge-Kutta step (Butcher 2016, *Numerical Methods for
//!   ODEs*, §23) for the real-time attitude step (the caller renormalises the quaternion).
//! * [`dop853_step`]: the 12-stage 8th-order Dormand-Prince method DOP853 (Hairer, Nørsett & Wanner,
//!   *Solving ODEs I*, 2nd ed. 1993, §II.5 and §II.10; the same Butcher table as Hipparchus'
//!   `DormandPrince853Integrator` that produced the Orekit references) used at a **fixed** step for
//!   the orbit. Why this one: the orbit ODE has velocity-dependent forces (drag), which rules out
//!   RKN methods; a multistep Gauss-Jackson needs a start-up and restarts at every discontinuity
//!   (eclipse, manoeuvre, HIL reset); among one-step methods DOP853 has among the smallest error
//!   constants per evaluation, and its last stage f(t+h, y_{n+1}) is the next step's first (FSAL),
//!   so a step costs 12 force evaluations. All forces are evaluated inside every stage.
//! * [`HermiteSegment`]: quintic Hermite interpolation of r (and v = dr/dt) from r, v, a at the
//!   two step ends (a is the FSAL stage, so it is free), for the attitude sub-steps.
//!
//! None of these allocate: stage storage lives on the stack.

use nalgebra::{Vector3, Vector6};

/// A state that can be advanced by `self + a·x` (rates have the same shape as the state).
pub trait Axpy: Copy {
    /// `self + a * x`.
    fn axpy(&self, a: f64, x: &Self) -> Self;
}

impl Axpy for Vector6<f64> {
    #[inline]
    fn axpy(&self, a: f64, x: &Self) -> Self {
        self + x * a
    }
}

/// One classical RK4 step of `y' = f(t, y)` from `(t, y)` over `h`.
#[inline]
pub fn rk4_step<S: Axpy, F: FnMut(f64, &S) -> S>(t: f64, y: &S, h: f64, mut f: F) -> S {
    let k1 = f(t, y);
    let k2 = f(t + 0.5 * h, &y.axpy(0.5 * h, &k1));
    let k3 = f(t + 0.5 * h, &y.axpy(0.5 * h, &k2));
    let k4 = f(t + h, &y.axpy(h, &k3));
    y.axpy(h / 6.0, &k1)
        .axpy(h / 3.0, &k2)
        .axpy(h / 3.0, &k3)
        .axpy(h / 6.0, &k4)
}

const SQRT6: f64 = 2.449_489_742_783_178;

/// DOP853 nodes c_2 … c_12 (c_1 = 0); HNW I §II.5, dop853.f.
const C: [f64; 12] = [
    0.0,
    (12.0 - 2.0 * SQRT6) / 135.0,
    (6.0 - SQRT6) / 45.0,
    (6.0 - SQRT6) / 30.0,
    (6.0 + SQRT6) / 30.0,
    1.0 / 3.0,
    1.0 / 4.0,
    4.0 / 13.0,
    127.0 / 195.0,
    3.0 / 5.0,
    6.0 / 7.0,
    1.0,
];

/// DOP853 coupling coefficients a_ij (row i = stage 2 … 12, zero-padded).
const A: [[f64; 11]; 12] = [
    [0.0; 11],
    [
        (12.0 - 2.0 * SQRT6) / 135.0,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        (6.0 - SQRT6) / 180.0,
        (6.0 - SQRT6) / 60.0,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        (6.0 - SQRT6) / 120.0,
        0.0,
        (6.0 - SQRT6) / 40.0,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        (462.0 + 107.0 * SQRT6) / 3000.0,
        0.0,
        (-402.0 - 197.0 * SQRT6) / 1000.0,
        (168.0 + 73.0 * SQRT6) / 375.0,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        1.0 / 27.0,
        0.0,
        0.0,
        (16.0 + SQRT6) / 108.0,
        (16.0 - SQRT6) / 108.0,
        0.,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        19.0 / 512.0,
        0.0,
        0.0,
        (118.0 + 23.0 * SQRT6) / 1024.0,
        (118.0 - 23.0 * SQRT6) / 1024.0,
        -9.0 / 512.0,
        0.,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        13772.0 / 371293.0,
        0.0,
        0.0,
        (51544.0 + 4784.0 * SQRT6) / 371293.0,
        (51544.0 - 4784.0 * SQRT6) / 371293.0,
        -5688.0 / 371293.0,
        3072.0 / 371293.0,
        0.,
        0.,
        0.,
        0.,
    ],
    [
        58656157643.0 / 93983540625.0,
        0.0,
        0.0,
        (-1324889724104.0 - 318801444819.0 * SQRT6) / 626556937500.0,
        (-1324889724104.0 + 318801444819.0 * SQRT6) / 626556937500.0,
        96044563816.0 / 3480871875.0,
        5682451879168.0 / 281950621875.0,
        -165125654.0 / 3796875.0,
        0.,
        0.,
        0.,
    ],
    [
        8909899.0 / 18653125.0,
        0.0,
        0.0,
        (-4521408.0 - 1137963.0 * SQRT6) / 2937500.0,
        (-4521408.0 + 1137963.0 * SQRT6) / 2937500.0,
        96663078.0 / 4553125.0,
        2107245056.0 / 137915625.0,
        -4913652016.0 / 147609375.0,
        -78894270.0 / 3880452869.0,
        0.,
        0.,
    ],
    [
        -20401265806.0 / 21769653311.0,
        0.0,
        0.0,
        (354216.0 + 94326.0 * SQRT6) / 112847.0,
        (354216.0 - 94326.0 * SQRT6) / 112847.0,
        -43306765128.0 / 5313852383.0,
        -20866708358144.0 / 1126708119789.0,
        14886003438020.0 / 654632330667.0,
        35290686222309375.0 / 14152473387134411.0,
        -1477884375.0 / 485066827.0,
        0.,
    ],
    [
        39815761.0 / 17514443.0,
        0.0,
        0.0,
        (-3457480.0 - 960905.0 * SQRT6) / 551636.0,
        (-3457480.0 + 960905.0 * SQRT6) / 551636.0,
        -844554132.0 / 47026969.0,
        8444996352.0 / 302158619.0,
        -2509602342.0 / 877790785.0,
        -28388795297996250.0 / 3199510091356783.0,
        226716250.0 / 18341897.0,
        1371316744.0 / 2131383595.0,
    ],
];

/// DOP853 8th-order weights b_1 … b_12 (b_2 … b_5 = 0).
const B: [f64; 12] = [
    104257.0 / 1920240.0,
    0.0,
    0.0,
    0.0,
    0.0,
    3399327.0 / 763840.0,
    66578432.0 / 35198415.0,
    -1674902723.0 / 288716400.0,
    54980371265625.0 / 176692375811392.0,
    -734375.0 / 4826304.0,
    171414593.0 / 851261400.0,
    137909.0 / 3084480.0,
];

/// Butcher table of DOP853 as `(c, a, b)`, for tests of the order conditions.
pub fn dop853_tableau() -> (
    &'static [f64; 12],
    &'static [[f64; 11]; 12],
    &'static [f64; 12],
) {
    (&C, &A, &B)
}

/// One fixed DOP853 step of `y' = f(t, y)`.
///
/// `k1` must be `f(t, y)` (the previous step's returned end rate, or one evaluation at start).
/// Returns `(y(t+h), f(t+h, y(t+h)))`; the second value is the next step's `k1`. 12 evaluations.
#[inline]
pub fn dop853_step<F: FnMut(f64, &Vector6<f64>) -> Vector6<f64>>(
    t: f64,
    y: &Vector6<f64>,
    k1: &Vector6<f64>,
    h: f64,
    mut f: F,
) -> (Vector6<f64>, Vector6<f64>) {
    let mut k = [Vector6::<f64>::zeros(); 12];
    k[0] = *k1;
    for i in 1..12 {
        let mut yi = *y;
        for (j, kj) in k.iter().enumerate().take(i) {
            let a = A[i][j];
            if a != 0.0 {
                yi += kj * (h * a);
            }
        }
        k[i] = f(t + C[i] * h, &yi);
    }
    let mut y1 = *y;
    for (kj, &b) in k.iter().zip(B.iter()) {
        if b != 0.0 {
            y1 += kj * (h * b);
        }
    }
    let k_end = f(t + h, &y1);
    (y1, k_end)
}

/// Quintic Hermite interpolant of a trajectory over one step `[t0, t0 + h]` from position,
/// velocity and acceleration at both ends (Hermite interpolation, e.g. Burden & Faires §3.4;
/// error O(h⁶) in position, O(h⁵) in velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HermiteSegment {
    pub t0_s: f64,
    pub h_s: f64,
    pub r0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub a0: Vector3<f64>,
    pub r1: Vector3<f64>,
    pub v1: Vector3<f64>,
    pub a1: Vector3<f64>,
}

impl HermiteSegment {
    /// Position and velocity at time `t_s` (extrapolates outside the segment; callers stay inside).
    #[inline]
    pub fn sample(&self, t_s: f64) -> (Vector3<f64>, Vector3<f64>) {
        let h = self.h_s;
        let s = (t_s - self.t0_s) / h;
        let s2 = s * s;
        let s3 = s2 * s;
        let s4 = s3 * s;
        let s5 = s4 * s;
        // Quintic Hermite basis on [0,1] for (p0, m0, c0, p1, m1, c1) with m = h·v, c = h²·a.
        let h00 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
        let h10 = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
        let h20 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5;
        let h01 = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
        let h11 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
        let h21 = 0.5 * s3 - s4 + 0.5 * s5;
        // Derivatives w.r.t. s.
        let d00 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
        let d10 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
        let d20 = s - 4.5 * s2 + 6.0 * s3 - 2.5 * s4;
        let d01 = -d00;
        let d11 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
        let d21 = 1.5 * s2 - 4.0 * s3 + 2.5 * s4;
        let hh = h * h;
        let r = self.r0 * h00
            + self.v0 * (h * h10)
            + self.a0 * (hh * h20)
            + self.r1 * h01
            + self.v1 * (h * h11)
            + self.a1 * (hh * h21);
        let v = (self.r0 * d00 + self.r1 * d01) / h
            + self.v0 * d10
            + self.v1 * d11
            + self.a0 * (h * d20)
            + self.a1 * (h * d21);
        (r, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dop853_satisfies_quadrature_and_row_sum_conditions() {
        let (c, a, b) = dop853_tableau();
        for i in 0..12 {
            let row: f64 = a[i].iter().sum();
            assert!((row - c[i]).abs() < 1e-13, "row {i}: {row} vs {}", c[i]);
        }
        // Σ b_i c_i^k = 1/(k+1), k = 0..7 (the bushy-tree conditions up to order 8).
        for k in 0..8 {
            let s: f64 = (0..12).map(|i| b[i] * c[i].powi(k)).sum();
            assert!((s - 1.0 / (k as f64 + 1.0)).abs() < 1e-13, "k={k}: {s}");
        }
    }

    #[test]
    fn hermite_reproduces_a_quintic_exactly() {
        let p = |t: f64| Vector3::new(t.powi(5) - 2.0 * t, 3.0 * t.powi(4), 1.0 + t * t);
        let dp = |t: f64| Vector3::new(5.0 * t.powi(4) - 2.0, 12.0 * t.powi(3), 2.0 * t);
        let ddp = |t: f64| Vector3::new(20.0 * t.powi(3), 36.0 * t * t, 2.0);
        let (t0, h) = (1.5, 2.0);
        let seg = HermiteSegment {
            t0_s: t0,
            h_s: h,
            r0: p(t0),
            v0: dp(t0),
            a0: ddp(t0),
            r1: p(t0 + h),
            v1: dp(t0 + h),
            a1: ddp(t0 + h),
        };
        for k in 0..=10 {
            let t = t0 + h * k as f64 / 10.0;
            let (r, v) = seg.sample(t);
            assert!((r - p(t)).norm() < 1e-10, "r at {t}");
            assert!((v - dp(t)).norm() < 1e-10, "v at {t}");
        }
    }
}
