//! The payload: the telescope's line of sight in the structural frame S and its science target,
//! and the pointing error of a truth row.
//!
//! PicSat's payload is a two-mirror telescope feeding a single-mode fibre, to be pointed at
//! β Pictoris with ~1″ rms in the instrument boresight frame (paper §3.1), the ADCS bringing it
//! within 30″ (§3.2). `truth.csv` records the boresight in GCRF (`bore_x,bore_y,bore_z`) next
//! to the attitude in S (`qs0…qs3`), so the pointing error follows from the truth alone: the
//! angle between that boresight and the target's apparent direction
//! ([`crate::env::aberration`]), [`boresight_error_rad`].
//!
//! Frames: `q_s_i = q_a_s⁻¹ ⊗ q_a_i` maps GCRF coordinates into S (`v_s = q_s_i * v_i`,
//! [`crate::frames`] convention), so the boresight in GCRF is `q_s_i⁻¹ * boresight_s`.

use crate::config::Issues;
use nalgebra::{UnitQuaternion, Vector3};
use serde::Deserialize;

/// β Pictoris (HIP 27321), ICRS at epoch J2000.0 (SIMBAD): RA 05h47m17.09s, in degrees.
pub const BETA_PIC_RA_DEG: f64 = 86.82120833333333;
/// β Pictoris, ICRS at J2000.0 (SIMBAD): Dec −51°03′59.4″, in degrees.
pub const BETA_PIC_DEC_DEG: f64 = -51.0665;
/// β Pictoris' proper motion in RA (μα* = μα cos δ), Hipparcos new reduction (van Leeuwen
/// 2007, A&A 474, 653), mas/yr.
pub const BETA_PIC_PM_RA_COSDEC_MASYR: f64 = 4.65;
/// β Pictoris' proper motion in Dec, Hipparcos new reduction (van Leeuwen 2007), mas/yr.
pub const BETA_PIC_PM_DEC_MASYR: f64 = 83.10;

/// Largest proper motion accepted, mas/yr (Barnard's star, the largest known, has 10.4″/yr).
pub const MAX_PM_MASYR: f64 = 2e4;

/// Largest departure of `boresight_s` from unit norm accepted (it is normalised on use): a
/// vector written to four decimals (`[0.7071, 0.0, 0.7071]`) passes, a non-unit one does not.
pub const BORESIGHT_NORM_TOL: f64 = 1e-3;

/// `[payload]`: the telescope's line of sight and its science target.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PayloadConfig {
    /// Line of sight of the payload telescope, a unit vector in S (normalised on use; refused
    /// unless its norm is 1 ± [`BORESIGHT_NORM_TOL`]).
    pub boresight_s: [f64; 3],
    /// Right ascension of the science target, ICRS, epoch J2000.0, deg (0 … 360).
    pub target_ra_deg: f64,
    /// Declination of the science target, ICRS, epoch J2000.0, deg (−90 … 90).
    pub target_dec_deg: f64,
    /// Proper motion in right ascension, μα* = μα cos δ, mas/yr (linear from J2000.0).
    pub target_pm_ra_cosdec_masyr: f64,
    /// Proper motion in declination, mas/yr (linear from J2000.0).
    pub target_pm_dec_masyr: f64,
}

impl Default for PayloadConfig {
    fn default() -> Self {
        Self {
            // ESTIMATE: +Z_S (hil-config/picsat.toml says why).
            boresight_s: [0.0, 0.0, 1.0],
            target_ra_deg: BETA_PIC_RA_DEG,
            target_dec_deg: BETA_PIC_DEC_DEG,
            target_pm_ra_cosdec_masyr: BETA_PIC_PM_RA_COSDEC_MASYR,
            target_pm_dec_masyr: BETA_PIC_PM_DEC_MASYR,
        }
    }
}

impl PayloadConfig {
    /// The boresight in S, normalised.
    pub fn boresight_s(&self) -> Vector3<f64> {
        Vector3::from(self.boresight_s).normalize()
    }

    /// The target's catalogue entry (radians, rad per Julian year).
    pub fn target(&self) -> crate::env::aberration::Star {
        let mas = crate::constants::ARCSEC_TO_RAD * 1e-3;
        crate::env::aberration::Star {
            ra_rad: self.target_ra_deg.to_radians(),
            dec_rad: self.target_dec_deg.to_radians(),
            pm_ra_cosdec_radpyr: self.target_pm_ra_cosdec_masyr * mas,
            pm_dec_radpyr: self.target_pm_dec_masyr * mas,
        }
    }

    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        let b = self.boresight_s;
        let n = b.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !b.iter().all(|x| x.is_finite()) {
            v.push((
                "boresight_s".into(),
                format!(
                    "must be finite, got {}",
                    crate::config::plausible::fmt_nums(&b)
                ),
            ));
        } else if n == 0.0 {
            v.push((
                "boresight_s".into(),
                "must be a non-zero unit vector in S, got [0, 0, 0]".into(),
            ));
        } else if (n - 1.0).abs() > BORESIGHT_NORM_TOL {
            v.push((
                "boresight_s".into(),
                format!(
                    "must be a unit vector in S (norm 1 ± {BORESIGHT_NORM_TOL}; normalised on use), norm is {}",
                    crate::config::fmt_num(n)
                ),
            ));
        }
        if !(self.target_ra_deg >= 0.0 && self.target_ra_deg < 360.0) {
            v.push((
                "target_ra_deg".into(),
                format!(
                    "must be in [0, 360) deg, got {}",
                    crate::config::fmt_num(self.target_ra_deg)
                ),
            ));
        }
        if !(self.target_dec_deg >= -90.0 && self.target_dec_deg <= 90.0) {
            v.push((
                "target_dec_deg".into(),
                format!(
                    "must be in [-90, 90] deg, got {}",
                    crate::config::fmt_num(self.target_dec_deg)
                ),
            ));
        }
        for (key, x) in [
            ("target_pm_ra_cosdec_masyr", self.target_pm_ra_cosdec_masyr),
            ("target_pm_dec_masyr", self.target_pm_dec_masyr),
        ] {
            if !(x.is_finite() && x.abs() <= MAX_PM_MASYR) {
                v.push((
                    key.into(),
                    format!(
                        "must be finite and at most {} mas/yr in magnitude (Barnard's star: 10 400), got {}",
                        crate::config::fmt_num(MAX_PM_MASYR),
                        crate::config::fmt_num(x)
                    ),
                ));
            }
        }
        if v.is_empty() {
            Ok(())
        } else {
            Err(v)
        }
    }
}

/// GCRF → S: `q_s_i = q_a_s⁻¹ ⊗ q_a_i` (`v_s = q_s_i * v_i`).
pub fn q_s_i(q_a_i: &UnitQuaternion<f64>, q_a_s: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    q_a_s.inverse() * q_a_i
}

/// The boresight in GCRF, `q_s_i⁻¹ * boresight_s` (a unit vector if `boresight_s` is one).
pub fn boresight_gcrf(q_s_i: &UnitQuaternion<f64>, boresight_s: &Vector3<f64>) -> Vector3<f64> {
    q_s_i.inverse_transform_vector(boresight_s)
}

/// Angle (rad, 0 … π) between the boresight `boresight_s` (S) carried by the attitude `q_s_i`
/// (GCRF → S) and the target's apparent direction in GCRF (any non-zero length;
/// [`crate::env::aberration::apparent_star_gcrf`] for a star seen from the row's r and v): the
/// pointing error of a truth row, with `q_s_i` from its `qs0…qs3` (or [`q_s_i`] of its
/// `q_a_i`). By `atan2(|a × b|, a · b)`, accurate at small angles (acos loses half the digits
/// there).
pub fn boresight_error_rad(
    q_s_i: &UnitQuaternion<f64>,
    boresight_s: &Vector3<f64>,
    target_apparent_gcrf: &Vector3<f64>,
) -> f64 {
    let b = boresight_gcrf(q_s_i, boresight_s);
    let t = target_apparent_gcrf;
    b.cross(t).norm().atan2(b.dot(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constants::ARCSEC_TO_RAD;

    #[test]
    fn defaults_validate_and_point_along_z() {
        let p = PayloadConfig::default();
        p.validate().unwrap();
        assert_eq!(p.boresight_s(), Vector3::z());
        // 05h47m17.09s, −51°03′59.4″
        let ra_s = p.target_ra_deg / 15.0 * 3600.0;
        assert!(
            (ra_s - (5.0 * 3600.0 + 47.0 * 60.0 + 17.09)).abs() < 1e-9,
            "{ra_s}"
        );
        let dec_as = -p.target_dec_deg * 3600.0;
        assert!(
            (dec_as - (51.0 * 3600.0 + 3.0 * 60.0 + 59.4)).abs() < 1e-9,
            "{dec_as}"
        );
    }

    #[test]
    fn bad_boresights_are_refused() {
        for (b, what) in [
            ([0.0, 0.0, 0.0], "non-zero"),
            ([f64::NAN, 0.0, 1.0], "finite"),
            ([0.0, 0.0, 2.0], "norm is 2"),
        ] {
            let p = PayloadConfig {
                boresight_s: b,
                ..PayloadConfig::default()
            };
            let e = p.validate().unwrap_err();
            assert_eq!(e[0].0, "boresight_s");
            assert!(e[0].1.contains(what), "{b:?}: {}", e[0].1);
        }
        // within 1e-3 of unit norm passes (norm 1.00024), normalised
        let p = PayloadConfig {
            boresight_s: [0.6, 0.0, 0.8003],
            ..PayloadConfig::default()
        };
        p.validate().unwrap();
        assert!((p.boresight_s().norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn error_is_the_angle_to_the_target() {
        // S turned 0.3 rad about X from GCRF: the boresight is q_i_s * Z
        let q_i_s = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
        let q_s_i = q_i_s.inverse();
        let bore = boresight_gcrf(&q_s_i, &Vector3::z());
        assert!((bore - q_i_s * Vector3::z()).norm() < 1e-15);
        assert!(boresight_error_rad(&q_s_i, &Vector3::z(), &bore) < 1e-15);
        // a target 1″ off the boresight (turned about an axis ⟂ it), at any length
        let axis = nalgebra::Unit::new_normalize(bore.cross(&Vector3::y()));
        let off = UnitQuaternion::from_axis_angle(&axis, ARCSEC_TO_RAD) * bore * 7.0;
        let e = boresight_error_rad(&q_s_i, &Vector3::z(), &off);
        assert!((e / ARCSEC_TO_RAD - 1.0).abs() < 1e-9, "{e}");
        let e = boresight_error_rad(&q_s_i, &Vector3::z(), &-bore);
        assert!((e - std::f64::consts::PI).abs() < 1e-15, "{e}");
    }

    #[test]
    fn q_s_i_maps_gcrf_into_s() {
        let q_a_s = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let q_a_i = UnitQuaternion::from_euler_angles(-0.7, 0.4, 1.1);
        let v_i = Vector3::new(0.3, -0.5, 0.8);
        let v_s = q_s_i(&q_a_i, &q_a_s) * v_i;
        assert!((q_a_s * v_s - q_a_i * v_i).norm() < 1e-15);
    }
}
