//! Sun and Moon ephemerides: geocentric, geometric (no light time, no aberration) positions
//! in GCRF, from analytic series evaluated in TDB.
//!
//! * **Sun**: SOFA `epv00` (sofars), a simplified VSOP2000 fitted to JPL DE405: Earth
//!   heliocentric position error 3.7 km RMS, 11 km max over 1900–2100 (SOFA notes). The Sun's
//!   geocentric vector is minus the Earth's heliocentric one; axes are BCRS = ICRS = GCRF.
//!   `epv00` refuses dates outside 1900–2100; there a low-precision series (Montenbruck &
//!   Gill 2000 §3.3.2, ~0.1 % in distance and a few arcminutes in direction, mean ecliptic of
//!   J2000 rotated to the equator) is used instead.
//! * **Moon**: SOFA `moon98` (sofars), the Meeus (1998) truncation of ELP-2000/82, rotated to
//!   GCRS by SOFA with the IAU 2006 Fukushima-Williams angles. SOFA documents it in TT; it is a
//!   dynamical-time theory and the ≤ 1.7 ms TT−TDB difference (≤ 2 m of lunar motion) is far
//!   below its error, so it is given TDB like the Sun.
//!
//! Measured against JPL DE-440 (the Orekit reference, test `tests/ephemeris_orekit.rs`) on
//! 2018-01-22/23: Sun 0.22–0.26 km (1.6e-9 rad), Moon 3.2–4.1 km (6.4–7.4e-6 rad, range
//! −2 to −3 km). For a 505 km orbit that is ≤ 1.9e-11 m/s² of third-body acceleration and
//! 2 mm of position after one day (two-body + Sun + Moon, integrated with both).
//!
//! [`Ephemeris`] is the interpolating cache for integrators: positions of both bodies at
//! knots of a uniform TDB grid (default every [`DEFAULT_EPHEMERIS_KNOT_STEP_S`] = 1 h) and a
//! cubic Lagrange interpolation through the four surrounding knots. (Hermite interpolation
//! with the series' own velocities is not used: `moon98`'s velocity differs from the
//! derivative of its position by ~3 mm/s, which would cost ~1 m.) The error bound is about
//! `(3/128) (ωΔ)⁴ r`: for the Moon (r = 3.8e8 m, ω = 2.7e-6 rad/s) ≈ 8 cm at 1 h, for the
//! Sun < 1 cm (measured in the unit test `cache_matches_direct`). Knots depend only on their index, so the
//! cache is deterministic whatever the query order; it is a fixed array (no allocation) and
//! works for runs of any length. The cached methods take `&mut self`.

use hifitime::Epoch;
use nalgebra::Vector3;
use thiserror::Error;

use crate::constants::AU_M;
use crate::time::{self, KnotCache, KnotGrid, JD_J2000, SECONDS_PER_DAY};

/// Default knot spacing of [`Ephemeris`] (s).
pub const DEFAULT_EPHEMERIS_KNOT_STEP_S: f64 = 3_600.0;

/// Errors of this module.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum EphemerisError {
    #[error("ephemeris knot step must be 1 s … 30 days, got {step_s} s")]
    BadKnotStep { step_s: f64 },
}

/// Two-part TDB Julian date from TDB nanoseconds since J2000.
fn jd_parts(t_tdb_ns: i128) -> (f64, f64) {
    const NS_PER_DAY: i128 = 86_400_000_000_000;
    let (days, rem) = time::div_rem_ns(t_tdb_ns, NS_PER_DAY as i64);
    let frac = rem as f64 / NS_PER_DAY as f64;
    (JD_J2000 + days as f64, frac)
}

/// TDB nanoseconds since J2000 TDB: TT + 1.658 ms·sin(g + 0.0167 sin g) (the leading
/// Fairhead–Bretagnon term, the same expression hifitime uses; ~30 µs, i.e. < 3 cm of lunar
/// motion), computed from one TAI conversion (cheaper than hifitime's TDB conversion).
fn tdb_ns(epoch: Epoch) -> i128 {
    let tt_ns = time::tt_ns_from_tai_ns(time::tai_ns_since_j2000(epoch));
    let t_s = tt_ns as f64 * 1e-9;
    let g = (357.528_f64).to_radians() + 1.990_910_018_065_731e-7 * t_s;
    let dt_s = 1.658e-3 * (g + 1.67e-2 * g.sin()).sin();
    tt_ns + (dt_s * 1e9).round() as i128
}

fn from_au(p: [f64; 3], sign: f64) -> Vector3<f64> {
    Vector3::new(p[0], p[1], p[2]) * (sign * AU_M)
}

/// Sun position (m) and velocity (m/s), geocentric GCRF, at TDB `t_ns` since J2000.
fn sun_pv_tdb(t_ns: i128) -> (Vector3<f64>, Vector3<f64>) {
    let (a, b) = jd_parts(t_ns);
    match sofars::eph::epv00(a, b) {
        Some((pvh, _pvb)) => (
            from_au(pvh[0], -1.0),
            from_au(pvh[1], -1.0 / SECONDS_PER_DAY),
        ),
        None => {
            // Outside 1900-2100: low-precision series, velocity by central difference.
            let h = 60.0;
            let t = t_ns as f64 * 1e-9;
            let p = sun_low_precision(t);
            let v = (sun_low_precision(t + h) - sun_low_precision(t - h)) / (2.0 * h);
            (p, v)
        }
    }
}

/// Montenbruck & Gill (2000) eq. 3.38–3.40: Sun, mean equator and equinox of J2000 (m).
fn sun_low_precision(t_tdb_s: f64) -> Vector3<f64> {
    let t = t_tdb_s / (36_525.0 * SECONDS_PER_DAY);
    let m = (357.525_6 + 35_999.049 * t).to_radians();
    let arcsec = (1.0_f64 / 3600.0).to_radians();
    let lambda = (282.940_0_f64).to_radians()
        + m
        + 6_892.0 * arcsec * m.sin()
        + 72.0 * arcsec * (2.0 * m).sin(); // eq. 3.38, mean equinox J2000 (no 1.3972° T term)
    let r = (149.619 - 2.499 * m.cos() - 0.021 * (2.0 * m).cos()) * 1e9;
    let eps = 23.439_291_11_f64.to_radians();
    let (sl, cl) = lambda.sin_cos();
    let (se, ce) = eps.sin_cos();
    // Ecliptic (r cos λ, r sin λ, 0) rotated by R1(−ε) to the equator.
    Vector3::new(r * cl, r * sl * ce, r * sl * se)
}

/// Moon position (m) and velocity (m/s), geocentric GCRF, at TDB `t_ns` since J2000.
fn moon_pv_tdb(t_ns: i128) -> (Vector3<f64>, Vector3<f64>) {
    let (a, b) = jd_parts(t_ns);
    let pv = sofars::eph::moon98(a, b);
    (from_au(pv[0], 1.0), from_au(pv[1], 1.0 / SECONDS_PER_DAY))
}

/// Sun geocentric GCRF position (m), direct evaluation of the series.
pub fn sun_gcrf_m(epoch: Epoch) -> Vector3<f64> {
    sun_pv_tdb(tdb_ns(epoch)).0
}

/// Moon geocentric GCRF position (m), direct evaluation of the series.
pub fn moon_gcrf_m(epoch: Epoch) -> Vector3<f64> {
    moon_pv_tdb(tdb_ns(epoch)).0
}

/// Sun geocentric GCRF position (m) and velocity (m/s), direct.
pub fn sun_pv_gcrf(epoch: Epoch) -> (Vector3<f64>, Vector3<f64>) {
    sun_pv_tdb(tdb_ns(epoch))
}

/// The Earth's barycentric position (m) and velocity (m/s), BCRS axes (= GCRF's), from the
/// same SOFA `epv00` evaluation as the Sun: its barycentric part, 4.6 km / 1.4 mm/s RMS and
/// 13.4 km / 4.9 mm/s at most against JPL DE405 over 1900–2100 (SOFA `epv00` note 4). `None`
/// outside 1900–2100, where `epv00` refuses the date.
pub fn earth_pv_bcrs(epoch: Epoch) -> Option<(Vector3<f64>, Vector3<f64>)> {
    let (a, b) = jd_parts(tdb_ns(epoch));
    sofars::eph::epv00(a, b)
        .map(|(_, pvb)| (from_au(pvb[0], 1.0), from_au(pvb[1], 1.0 / SECONDS_PER_DAY)))
}

/// Moon geocentric GCRF position (m) and velocity (m/s), direct.
pub fn moon_pv_gcrf(epoch: Epoch) -> (Vector3<f64>, Vector3<f64>) {
    moon_pv_tdb(tdb_ns(epoch))
}

/// Positions of both bodies at one knot.
#[derive(Clone, Copy, Debug, PartialEq)]
struct SunMoonKnot {
    sun: Vector3<f64>,
    moon: Vector3<f64>,
}

fn knot_at(t_ns: i128) -> SunMoonKnot {
    SunMoonKnot {
        sun: sun_pv_tdb(t_ns).0,
        moon: moon_pv_tdb(t_ns).0,
    }
}

/// Interpolating Sun/Moon cache for integrators (see the module docs). Cloning copies the
/// cache.
#[derive(Clone, Debug)]
pub struct Ephemeris {
    grid: KnotGrid,
    knots: KnotCache<SunMoonKnot, 6>,
}

impl Default for Ephemeris {
    fn default() -> Self {
        Ephemeris::new()
    }
}

impl Ephemeris {
    /// A cache with the default knot step.
    pub fn new() -> Ephemeris {
        Ephemeris {
            grid: KnotGrid::from_secs(DEFAULT_EPHEMERIS_KNOT_STEP_S as u32),
            knots: KnotCache::default(),
        }
    }

    /// A cache with a chosen knot step (1 s … 30 days).
    pub fn with_knot_step(step_s: f64) -> Result<Ephemeris, EphemerisError> {
        Ok(Ephemeris {
            grid: KnotGrid::new(step_s).ok_or(EphemerisError::BadKnotStep { step_s })?,
            knots: KnotCache::default(),
        })
    }

    /// Knot step (s).
    pub fn knot_step_s(&self) -> f64 {
        self.grid.step_s()
    }

    /// Sun and Moon geocentric GCRF positions (m), interpolated.
    pub fn sun_moon_gcrf_m(&mut self, epoch: Epoch) -> (Vector3<f64>, Vector3<f64>) {
        let (k, u) = self.grid.locate(tdb_ns(epoch));
        let step = i128::from(self.grid.step_ns());
        let mut knot = |i: i64| self.knots.get(i, |i| knot_at(i128::from(i) * step));
        let ks = [knot(k - 1), knot(k), knot(k + 1), knot(k + 2)];
        // Cubic Lagrange through nodes at −1, 0, 1, 2 steps, evaluated at u ∈ [0, 1).
        let (w, _) = time::uniform_cubic_weights(u, 1.0);
        let sun = ks[0].sun * w[0] + ks[1].sun * w[1] + ks[2].sun * w[2] + ks[3].sun * w[3];
        let moon = ks[0].moon * w[0] + ks[1].moon * w[1] + ks[2].moon * w[2] + ks[3].moon * w[3];
        (sun, moon)
    }

    /// Sun geocentric GCRF position (m), interpolated.
    pub fn sun_gcrf_m(&mut self, epoch: Epoch) -> Vector3<f64> {
        self.sun_moon_gcrf_m(epoch).0
    }

    /// Moon geocentric GCRF position (m), interpolated.
    pub fn moon_gcrf_m(&mut self, epoch: Epoch) -> Vector3<f64> {
        self.sun_moon_gcrf_m(epoch).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hifitime::Duration;

    #[test]
    fn cache_matches_direct() {
        let mut eph = Ephemeris::new();
        let e0 = Epoch::from_gregorian_utc_at_midnight(2018, 1, 22);
        let (mut ws, mut wm) = (0.0_f64, 0.0_f64);
        for i in 0..500 {
            let e = e0 + Duration::from_seconds(i as f64 * 173.3);
            let (s, m) = eph.sun_moon_gcrf_m(e);
            ws = ws.max((s - sun_gcrf_m(e)).norm());
            wm = wm.max((m - moon_gcrf_m(e)).norm());
        }
        println!("cache vs direct: sun {ws} m, moon {wm} m");
        assert!(ws < 0.02 && wm < 0.2, "sun {ws} m, moon {wm} m");
    }

    #[test]
    fn velocities_are_derivatives() {
        let e = Epoch::from_gregorian_utc_at_midnight(2018, 1, 22);
        let h = Duration::from_seconds(10.0);
        for f in [sun_pv_gcrf, moon_pv_gcrf] {
            let (_, v) = f(e);
            let v_fd = (f(e + h).0 - f(e - h).0) / 20.0;
            assert!((v - v_fd).norm() < 1e-4 * v.norm(), "{v} {v_fd}");
        }
    }

    #[test]
    fn low_precision_fallback_is_close_to_epv00() {
        let e = Epoch::from_gregorian_utc_at_midnight(2018, 1, 22);
        let t = e.to_tdb_duration().to_seconds();
        let lp = sun_low_precision(t);
        let hp = sun_gcrf_m(e);
        assert!((lp - hp).norm() / hp.norm() < 2e-3);
        // And outside 1900-2100 it is what is returned (finite, ~1 au).
        let far = Epoch::from_gregorian_utc_at_midnight(2150, 6, 1);
        let s = sun_gcrf_m(far);
        assert!((s.norm() / AU_M - 1.0).abs() < 0.02);
    }
}
