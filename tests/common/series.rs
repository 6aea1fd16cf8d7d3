//! Time series of the orbit tests: an angle sampled in [0, 2π) made continuous, and the
//! least-squares slope of a series.

use super::check::zip_exact;

/// Unwraps an angle sampled often enough that consecutive samples differ by less than 3 rad:
/// a larger jump is a wrap through 0/2π and is taken back by ∓2π.
#[derive(Debug, Default, Clone)]
pub struct AngleUnwrap {
    offset_rad: f64,
    last_rad: Option<f64>,
}

impl AngleUnwrap {
    /// The continuous angle for the next sample `a_rad`.
    pub fn next(&mut self, a_rad: f64) -> f64 {
        if let Some(l) = self.last_rad {
            if a_rad - l > 3.0 {
                self.offset_rad -= std::f64::consts::TAU;
            } else if a_rad - l < -3.0 {
                self.offset_rad += std::f64::consts::TAU;
            }
        }
        self.last_rad = Some(a_rad);
        a_rad + self.offset_rad
    }
}

/// Least-squares slope of y(t); panics if the series differ in length or have fewer than two
/// points (a NaN sample makes the slope NaN, which fails any tolerance).
pub fn slope(t: &[f64], y: &[f64]) -> f64 {
    assert!(t.len() >= 2, "a slope needs two points, got {}", t.len());
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let num: f64 = zip_exact("slope samples", t, y)
        .map(|(a, b)| (a - mt) * (b - my))
        .sum();
    let den: f64 = t.iter().map(|a| (a - mt) * (a - mt)).sum();
    num / den
}
