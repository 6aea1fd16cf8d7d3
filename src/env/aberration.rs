//! The apparent direction of a star for an observer in orbit: proper motion, gravitational
//! light deflection by the Sun, and stellar aberration (annual + orbital).
//!
//! A star tracker and a payload telescope see a star where its light comes from in their own
//! rest frame, not at its catalogue (ICRS) direction. The chain, as SOFA's `atciqz` and
//! astropy's ICRS → GCRS (Urban & Seidelmann 2013, *Explanatory Supplement*, 3rd ed., §7.2):
//!
//! 1. [`Star::unit_vector_icrs`]: the catalogue direction at J2000.0 moved by the proper
//!    motion, linearly in the tangent plane. No parallax and no radial velocity: for β
//!    Pictoris ϖ = 51.4 mas (Hipparcos) moves it by up to 0.05″ over the year, the largest
//!    term left out; the perspective acceleration of its +20 km/s is ~1e-4″ by 2030 and the
//!    second-order term of the linear motion ~1e-10 rad.
//! 2. [`sun_deflection`]: the Sun bends the light away from itself by
//!    `(2GM☉/c²r) cot(θ/2)`: 4.07 mas at θ = 90° from the Sun at 1 au, 1.75″ at the limb
//!    (Klioner 2003, AJ 125, 1580, eq. 70; Expl. Suppl. 3rd ed. eq. 7.63; SOFA
//!    `iauLd`/`iauLdsun`). The Earth's own deflection for an observer at 505 km
//!    (`(2GM⊕/c²d) cot(θ/2)`: ≤ 0.4 mas for a star above the limb, 0.27 mas at 90° from the
//!    nadir) and the planets' (µas away from their limbs) are left out, as by astropy's GCRS.
//! 3. [`apparent_direction`]: special-relativistic aberration by the observer's velocity with
//!    respect to the solar-system barycentre, the Earth's barycentric velocity
//!    ([`earth_barycentric_velocity_mps`], ~30 km/s: ≤ 20.6″) plus the spacecraft's GCRF
//!    velocity (~7.6 km/s at 505 km: ≤ 5.2″).
//!
//! [`apparent_star_gcrf`] runs the three. Measured against astropy 8.0.3 (ICRS → GCRS with the
//! spacecraft as `obsgeoloc`/`obsgeovel`, the 'builtin' = `epv00` ephemeris;
//! `tests/aberration.rs`, β Pictoris at 12 epochs of 2026-2027 from a 505 km SSO,
//! `tests/data/aberration_beta_pic.csv`): ≤ 0.47 µas (2.3e-12 rad) from the spacecraft, ≤ 0.42
//! µas geocentric — all of it SOFA `iauAb`'s Sun-potential term, which [`apparent_direction`]
//! leaves out; the proper motion agrees with erfa `pmsafe` to 1e-7 mas and the Earth's velocity
//! with astropy's to 2e-7 m/s. The aberration there is 15.6-23.6″ (orbital part 1.2-5.2″).
//! The model's own accuracy is that of the Earth's velocity (SOFA `epv00`, ≤ 4.9 mm/s against
//! DE405: ≤ 3.4 µas) and of what it leaves out (above: the parallax, ≤ 51 mas for β Pic, then
//! the Earth's deflection, ≤ 0.4 mas). Without step 2 ([`apparent_direction`] on the ICRS
//! direction) the result is off by the Sun's deflection: ≤ 4.1 mas for a star ≥ 90° from the
//! Sun, 9.8 mas at 45° (3.2-5.3 mas for β Pictoris, 74-106° from the Sun).
//!
//! Frames: ICRS, BCRS and GCRF share their axes (IAU 2000 Resolution B1.3; the GCRS is
//! kinematically non-rotating with respect to the BCRS), so a direction is the same vector in
//! all three and velocities add (the relativistic composition term, (v⊕·v_sc)/c² ~ 1e-8 of the
//! aberration, is ~1e-12 rad).

use hifitime::Epoch;
use nalgebra::Vector3;

use crate::constants::{AU_M, GM_SUN_M3S2, SPEED_OF_LIGHT_MPS};

/// A star of a catalogue: ICRS position at epoch J2000.0 and proper motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Star {
    /// Right ascension at J2000.0, rad.
    pub ra_rad: f64,
    /// Declination at J2000.0, rad.
    pub dec_rad: f64,
    /// Proper motion in right ascension, μα* = μα cos δ, rad per Julian year.
    pub pm_ra_cosdec_radpyr: f64,
    /// Proper motion in declination, rad per Julian year.
    pub pm_dec_radpyr: f64,
}

impl Star {
    /// The ICRS unit vector at `epoch`: the J2000.0 direction moved linearly in the tangent
    /// plane by the proper motion over the Julian years (TT) since J2000.0, then normalised
    /// (SOFA `iauStarpm` without parallax and radial velocity; Expl. Suppl. 3rd ed. §7.2.2).
    pub fn unit_vector_icrs(&self, epoch: Epoch) -> Vector3<f64> {
        let (a, b) = crate::time::jd_tt(epoch);
        let years = ((a - crate::time::JD_J2000) + b) / 365.25;
        let (sa, ca) = self.ra_rad.sin_cos();
        let (sd, cd) = self.dec_rad.sin_cos();
        let e_ra = Vector3::new(-sa, ca, 0.0);
        let e_dec = Vector3::new(-sd * ca, -sd * sa, cd);
        let u = star_unit_vector(self.ra_rad, self.dec_rad)
            + (e_ra * self.pm_ra_cosdec_radpyr + e_dec * self.pm_dec_radpyr) * years;
        u.normalize()
    }
}

/// ICRS unit vector of right ascension `ra_rad` and declination `dec_rad` (no proper motion:
/// [`Star::unit_vector_icrs`] adds it).
pub fn star_unit_vector(ra_rad: f64, dec_rad: f64) -> Vector3<f64> {
    let (sa, ca) = ra_rad.sin_cos();
    let (sd, cd) = dec_rad.sin_cos();
    Vector3::new(cd * ca, cd * sa, sd)
}

/// The Earth's velocity with respect to the solar-system barycentre, BCRS (= GCRF) axes, m/s.
///
/// SOFA `epv00` (a VSOP2000 simplification fitted to DE405): ≤ 4.9 mm/s (1.4 mm/s RMS) over
/// 1900–2100 (SOFA `epv00` note 4), i.e. ≤ 3.4 µas of aberration. Outside 1900–2100 (beyond the
/// scenario epochs) the heliocentric velocity of the low-precision Sun series is returned
/// (−v☉ of [`super::ephemeris::sun_pv_gcrf`]): it misses the Sun's ~12 m/s about the
/// barycentre (≤ 8 mas) and the series' own error.
pub fn earth_barycentric_velocity_mps(epoch: Epoch) -> Vector3<f64> {
    match super::ephemeris::earth_pv_bcrs(epoch) {
        Some((_, v)) => v,
        None => -super::ephemeris::sun_pv_gcrf(epoch).1,
    }
}

/// The apparent (proper) direction of a source of natural direction `u_icrs` (unit vector)
/// for an observer moving at `v_obs_bcrs_mps` with respect to the barycentre (m/s; BCRS axes).
///
/// Exact special-relativistic aberration (Lorentz transformation of the photon's direction):
/// `p′ = [p/γ + (1 + p·V/(1 + 1/γ)) V] / (1 + p·V)`, `V = v/c`, `1/γ = √(1 − V²)`
/// (Expl. Suppl. 3rd ed. eq. 7.40; Kaplan et al. 1989, AJ 97, 1197, eq. 15), normalised to
/// remove round-off. SOFA `iauAb` adds the Sun's potential term of Klioner (2003) eq. 7 (≤ 0.4
/// µas), left out here. The first-order `p + V` renormalised differs by ~V²/2 ≈ 1e-8 rad.
pub fn apparent_direction(u_icrs: Vector3<f64>, v_obs_bcrs_mps: Vector3<f64>) -> Vector3<f64> {
    let v = v_obs_bcrs_mps / SPEED_OF_LIGHT_MPS;
    let p = u_icrs.normalize();
    let bm1 = (1.0 - v.norm_squared()).sqrt();
    let pdv = p.dot(&v);
    let w1 = 1.0 + pdv / (1.0 + bm1);
    ((p * bm1 + v * w1) / (1.0 + pdv)).normalize()
}

/// Schwarzschild radius of the Sun in au, 2GM☉/(c² au) (SOFA `SRS` = 1.97412574336e-8).
fn sun_schwarzschild_au() -> f64 {
    2.0 * GM_SUN_M3S2 / (SPEED_OF_LIGHT_MPS * SPEED_OF_LIGHT_MPS) / AU_M
}

/// The direction `p` (unit vector, observer → a star at infinity) deflected by the Sun's
/// gravity for an observer at `r_sun_to_obs_m` from the Sun: `p + (2GM☉/(c² r))/(1 + p·e) ·
/// (e − (p·e) p)`, `e` the unit vector Sun → observer, `r` in au (Klioner 2003, AJ 125, 1580,
/// eq. 70; Expl. Suppl. 3rd ed. eq. 7.63; SOFA `iauLd` with q = p, `iauLdsun`, including
/// its limiter, which switches the deflection off within the solar disc).
pub fn sun_deflection(p: Vector3<f64>, r_sun_to_obs_m: Vector3<f64>) -> Vector3<f64> {
    let em = r_sun_to_obs_m.norm() / AU_M;
    let e = r_sun_to_obs_m.normalize();
    // SOFA iauLdsun: deflection limiter φ²/2 with φ ≈ 1.4e-3 rad (smaller for distant observers)
    let dlim = 1e-6 / (em * em).max(1.0);
    let w = sun_schwarzschild_au() / em / (1.0 + p.dot(&e)).max(dlim);
    (p + (e - p * p.dot(&e)) * w).normalize()
}

/// The apparent direction (GCRF unit vector) of `star` at `epoch` for an observer at
/// `r_obs_gcrf_m` moving at `v_obs_gcrf_mps` (the spacecraft's GCRF state): proper motion,
/// the Sun's light deflection, then aberration by the Earth's barycentric velocity plus the
/// spacecraft's (the module docs; the order of SOFA `iauAtciqz`).
pub fn apparent_star_gcrf(
    star: &Star,
    epoch: Epoch,
    r_obs_gcrf_m: Vector3<f64>,
    v_obs_gcrf_mps: Vector3<f64>,
) -> Vector3<f64> {
    let p = star.unit_vector_icrs(epoch);
    let r_sun = super::ephemeris::sun_gcrf_m(epoch);
    let natural = sun_deflection(p, r_obs_gcrf_m - r_sun);
    apparent_direction(
        natural,
        earth_barycentric_velocity_mps(epoch) + v_obs_gcrf_mps,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::ARCSEC_TO_RAD;

    fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
        a.cross(b).norm().atan2(a.dot(b))
    }

    #[test]
    #[allow(clippy::excessive_precision)] // SOFA's test vectors, verbatim
    fn matches_sofa_ab_and_ldsun() {
        // SOFA's own test vectors (t_sofa_c.c, t_ab and t_ldsun), through sofars
        let pnat = [
            -0.76321968546737951,
            -0.60869453983060384,
            -0.21676408580639883,
        ];
        let v = [
            2.1044018893653786e-5,
            -8.9108923304429319e-5,
            -3.8633714797716569e-5,
        ];
        let (s, bm1) = (0.99980921395708788, 0.99999999506209258);
        let want = sofars::astro::ab(&pnat, &v, s, bm1);
        let got = apparent_direction(Vector3::from(pnat), Vector3::from(v) * SPEED_OF_LIGHT_MPS);
        // the 1e-12 rad of SOFA's potential term (SRS/s · |v| ≈ 2e-12) is the difference
        let d = angle(&got, &Vector3::from(want));
        assert!(d < 3e-12, "{d}");
        // and the aberration itself is of order |v| (~20″)
        assert!(angle(&got, &Vector3::from(pnat)) > 15.0 * ARCSEC_TO_RAD);

        let p = [-0.763276255, -0.608633767, -0.216735543];
        let e = [-0.973644023, -0.20925523, -0.0907169552];
        let em = 0.999809214;
        let want = sofars::astro::ldsun(p, e, em);
        let got = sun_deflection(Vector3::from(p).normalize(), Vector3::from(e) * (em * AU_M));
        let d = angle(&got, &Vector3::from(want).normalize());
        assert!(d < 1e-15, "{d}");
    }

    #[test]
    fn deflection_at_90_degrees_is_4_mas() {
        let e = Vector3::x();
        let p = Vector3::y();
        let d = angle(&sun_deflection(p, e * AU_M), &p) / ARCSEC_TO_RAD;
        // 2GM/(c² au) · cot 45° = 4.07 mas
        assert!((d - 4.072e-3).abs() < 1e-5, "{d}");
    }

    #[test]
    fn aberration_is_v_over_c_sin_theta() {
        // 30 km/s at right angles: atan(V γ) ≈ 20.64″
        let p = Vector3::z();
        let v = Vector3::x() * 30e3;
        let a = apparent_direction(p, v);
        let vv = 30e3 / SPEED_OF_LIGHT_MPS;
        let want = (vv / (1.0 - vv * vv).sqrt()).atan();
        assert!((angle(&a, &p) - want).abs() < 1e-15, "{}", angle(&a, &p));
        assert!(a.x > 0.0, "towards the velocity");
        // none along the velocity
        assert!(angle(&apparent_direction(Vector3::x(), v), &Vector3::x()) < 1e-15);
        // unit length
        assert!((a.norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn earth_velocity_is_30_kms_and_heliocentric_within_15() {
        let e = Epoch::from_gregorian_utc_at_midnight(2026, 3, 1);
        let vb = earth_barycentric_velocity_mps(e);
        let vh = -super::super::ephemeris::sun_pv_gcrf(e).1;
        assert!((vb.norm() - 30e3).abs() < 1.5e3, "{}", vb.norm());
        let d = (vb - vh).norm();
        assert!(d > 1.0 && d < 15.0, "barycentric − heliocentric {d} m/s");
    }

    #[test]
    fn proper_motion_moves_along_its_axes() {
        let mas = ARCSEC_TO_RAD * 1e-3;
        let s = Star {
            ra_rad: 1.5,
            dec_rad: -0.9,
            pm_ra_cosdec_radpyr: 0.0,
            pm_dec_radpyr: 100.0 * mas,
        };
        // J2000.0 = 2000-01-01T12:00:00 TT = 11:58:55.816 UTC (TT − UTC = 32 s + 32.184 s)
        let j2000 = Epoch::from_gregorian_utc_hms(2000, 1, 1, 11, 58, 55)
            + hifitime::Duration::from_milliseconds(816.0);
        let u0 = s.unit_vector_icrs(j2000);
        assert!(angle(&u0, &star_unit_vector(1.5, -0.9)) < 1e-12);
        let u = s.unit_vector_icrs(j2000 + hifitime::Duration::from_days(36525.0 / 4.0));
        // 25 years at 100 mas/yr: 2.5″ north
        assert!((angle(&u, &u0) / ARCSEC_TO_RAD - 2.5).abs() < 1e-6);
        assert!(u.z > u0.z);
    }
}
