//! Density cache for the attitude step: NRLMSISE-00 costs microseconds, so the plant evaluates it
//! at the orbit rate (knots) and the attitude step interpolates in between.
//!
//! Along an orbit the density varies roughly exponentially with altitude, so the cache
//! interpolates **linearly in ln ρ** between the two latest knots (exact for a pure exponential
//! in time). Times are integer nanoseconds since the scenario epoch (`SimTime`), so nothing is
//! accumulated in floating point. Outside the knot interval the nearest knot's density is held
//! (no extrapolation): a query after the newest knot returns the newest density, one before the
//! older knot returns the older density. Fixed-size, allocation-free, `Copy`.

use thiserror::Error;

/// Cache errors. A rejected `push` leaves the cache unchanged.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum DensityCacheError {
    /// No density has been pushed yet.
    #[error("density cache is empty: push a density before querying it")]
    Empty,
    /// Density not finite or not positive.
    #[error("density {rho_kgm3} kg/m^3 rejected: must be finite and > 0")]
    BadDensity {
        /// the rejected value
        rho_kgm3: f64,
    },
    /// Knot time not after the newest knot.
    #[error("knot at t = {t_ns} ns rejected: not after the newest knot ({newest_ns} ns)")]
    NotIncreasing {
        /// the rejected time
        t_ns: i64,
        /// the newest knot's time
        newest_ns: i64,
    },
}

/// Two-knot, log-linear density interpolator.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DensityCache {
    /// (t_ns, ln ρ) of the older and the newer knot; `len` of them valid.
    knots: [(i64, f64); 2],
    len: u8,
}

impl DensityCache {
    /// An empty cache.
    pub const fn new() -> Self {
        Self {
            knots: [(0, 0.0); 2],
            len: 0,
        }
    }

    /// Forget every knot (e.g. after a state reset).
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// Number of knots held (0, 1 or 2).
    pub fn len(&self) -> usize {
        usize::from(self.len)
    }

    /// True when no density has been pushed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Time of the newest knot, ns.
    pub fn newest_ns(&self) -> Option<i64> {
        match self.len {
            0 => None,
            n => Some(self.knots[usize::from(n) - 1].0),
        }
    }

    /// Add a knot: the density `rho_kgm3` evaluated at `t_ns`. Times must increase strictly.
    pub fn push(&mut self, t_ns: i64, rho_kgm3: f64) -> Result<(), DensityCacheError> {
        if !(rho_kgm3.is_finite() && rho_kgm3 > 0.0) {
            return Err(DensityCacheError::BadDensity { rho_kgm3 });
        }
        if let Some(newest_ns) = self.newest_ns() {
            if t_ns <= newest_ns {
                return Err(DensityCacheError::NotIncreasing { t_ns, newest_ns });
            }
        }
        let knot = (t_ns, rho_kgm3.ln());
        match self.len {
            0 => {
                self.knots[0] = knot;
                self.len = 1;
            }
            1 => {
                self.knots[1] = knot;
                self.len = 2;
            }
            _ => {
                self.knots[0] = self.knots[1];
                self.knots[1] = knot;
            }
        }
        Ok(())
    }

    /// Density at `t_ns`, kg m⁻³: log-linear between the two knots, held outside them.
    pub fn density_at(&self, t_ns: i64) -> Result<f64, DensityCacheError> {
        match self.len {
            0 => Err(DensityCacheError::Empty),
            1 => Ok(self.knots[0].1.exp()),
            _ => {
                let (t0, l0) = self.knots[0];
                let (t1, l1) = self.knots[1];
                if t_ns <= t0 {
                    return Ok(l0.exp());
                }
                if t_ns >= t1 {
                    return Ok(l1.exp());
                }
                // integer differences are exact; t1 > t0 guaranteed by push
                let frac = (t_ns - t0) as f64 / (t1 - t0) as f64;
                Ok((l0 + frac * (l1 - l0)).exp())
            }
        }
    }
}
