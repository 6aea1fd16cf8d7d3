//! Eclipse: the fraction ν ∈ [0, 1] of the solar disk visible from the spacecraft (conical
//! umbra/penumbra model; Montenbruck & Gill, *Satellite Orbits* §3.4.2, eq. 3.85–3.87). ν scales
//! the solar radiation pressure (paper A18–A21, A25).
//!
//! The Sun and the Earth are seen from the spacecraft as disks of apparent radii
//! `a = asin(R_sun/|r_sun − r|)` and `b`, whose centres are `c` apart; ν = 1 − (overlap area)/(π a²).
//!
//! The Earth is either a sphere (`b = asin(R/|r|)`), or the WGS84 ellipsoid of revolution, for
//! which `b` is the angle, seen from the spacecraft, between the Earth's centre and the point of
//! the ellipsoid's limb lying in the plane (spacecraft, Earth centre, Sun) on the Sun's side —
//! the construction Orekit uses for an ellipsoidal occulting body (`OccultationEngine`,
//! `OneAxisEllipsoid.pointOnLimb`), so that our SRP shadow matches the Orekit reference.
//!
//! Pure functions of the GCRF positions (and, for the ellipsoid, of its symmetry axis in GCRF);
//! no allocation. Positions inside the occulting body give ν = 0 (documented clamp).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::constants::{SUN_RADIUS_M, WGS84_A_M, WGS84_B_M};

/// The occulting body (the Earth).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Occulter {
    /// A sphere of radius `radius_m` centred on the geocentre.
    Sphere { radius_m: f64 },
    /// An ellipsoid of revolution with semi-axes `equatorial_radius_m`, `polar_radius_m` and
    /// symmetry axis `pole_gcrf` (unit vector in GCRF: the ITRF Z axis, i.e. the third row of
    /// `r_itrf_gcrf`; GCRF Z is within 0.1° of it in this century).
    Spheroid {
        equatorial_radius_m: f64,
        polar_radius_m: f64,
        pole_gcrf: Vector3<f64>,
    },
}

impl Occulter {
    /// The Earth as a sphere of the WGS84 equatorial radius.
    pub const WGS84_SPHERE: Occulter = Occulter::Sphere {
        radius_m: WGS84_A_M,
    };

    /// The WGS84 ellipsoid with its symmetry axis along `pole_gcrf` (normalised here).
    pub fn wgs84_ellipsoid(pole_gcrf: Vector3<f64>) -> Occulter {
        let n = pole_gcrf.norm();
        let pole = if n > 0.0 && n.is_finite() {
            pole_gcrf / n
        } else {
            Vector3::z()
        };
        Occulter::Spheroid {
            equatorial_radius_m: WGS84_A_M,
            polar_radius_m: WGS84_B_M,
            pole_gcrf: pole,
        }
    }
}

/// Angle between two vectors, accurate at all angles.
#[inline]
fn angle(u: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    u.cross(v).norm().atan2(u.dot(v))
}

/// Visible fraction of a disk of angular radius `a` partly hidden by a disk of angular radius
/// `b` whose centre is at angular distance `c` (Montenbruck & Gill eq. 3.87, flat-disk geometry).
pub fn disk_visible_fraction(a: f64, b: f64, c: f64) -> f64 {
    if c >= a + b {
        return 1.0; // no overlap
    }
    if c <= b - a {
        return 0.0; // umbra: the Sun disk is entirely behind the occulter
    }
    if c <= a - b {
        return 1.0 - (b * b) / (a * a); // annular
    }
    let x = (c * c + a * a - b * b) / (2.0 * c);
    let y = (a * a - x * x).max(0.0).sqrt();
    let area = a * a * (x / a).clamp(-1.0, 1.0).acos()
        + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos()
        - c * y;
    (1.0 - area / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
}

/// Fraction ν of the solar disk visible from `r_sat_gcrf_m`, with the Sun at `r_sun_gcrf_m`
/// (both geocentric, GCRF, m): 1 in sunlight, 0 in umbra, in between in penumbra.
pub fn sunlit_fraction(
    r_sat_gcrf_m: &Vector3<f64>,
    r_sun_gcrf_m: &Vector3<f64>,
    occulter: &Occulter,
) -> f64 {
    let to_sun = r_sun_gcrf_m - r_sat_gcrf_m;
    let d_sun = to_sun.norm();
    let r = r_sat_gcrf_m.norm();
    if d_sun <= SUN_RADIUS_M || r == 0.0 {
        return if r == 0.0 { 0.0 } else { 1.0 };
    }
    let to_centre = -r_sat_gcrf_m;
    let a = (SUN_RADIUS_M / d_sun).asin();
    let c = angle(&to_sun, &to_centre);
    let b = match occulter {
        Occulter::Sphere { radius_m } => {
            if r <= *radius_m {
                return 0.0;
            }
            (radius_m / r).asin()
        }
        Occulter::Spheroid {
            equatorial_radius_m: ea,
            polar_radius_m: pb,
            pole_gcrf: p,
        } => match limb_angle_spheroid(r_sat_gcrf_m, r_sun_gcrf_m, *ea, *pb, p) {
            Some(b) => b,
            None => return 0.0,
        },
    };
    disk_visible_fraction(a, b, c)
}

/// Apparent radius of an ellipsoid of revolution in the plane (observer, centre, `toward`):
/// the angle between the centre and the limb point on the side of `toward`. `None` if the
/// observer is inside the ellipsoid.
fn limb_angle_spheroid(
    observer: &Vector3<f64>,
    toward: &Vector3<f64>,
    a: f64,
    b: f64,
    pole: &Vector3<f64>,
) -> Option<f64> {
    // Affine map to the unit sphere: x' = x_⊥/a + x_∥/b (tangency and planes through the
    // centre are preserved).
    let scale = |v: &Vector3<f64>| {
        let par = pole * v.dot(pole);
        (v - par) / a + par / b
    };
    let unscale = |v: &Vector3<f64>| {
        let par = pole * v.dot(pole);
        (v - par) * a + par * b
    };
    let ps = scale(observer);
    let ds = ps.norm();
    if ds <= 1.0 {
        return None;
    }
    let u = ps / ds;
    let qs = scale(toward);
    let mut w = qs - u * qs.dot(&u);
    let wn = w.norm();
    if wn > 1e-12 * qs.norm() {
        w /= wn;
    } else {
        // Sun on the observer's radial line: any direction in the normal plane will do.
        let t = if u.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        w = (t - u * t.dot(&u)).normalize();
    }
    let cos_t = 1.0 / ds;
    let sin_t = (1.0 - cos_t * cos_t).sqrt();
    let limb = unscale(&(u * cos_t + w * sin_t));
    Some(angle(&(limb - observer), &(-observer)))
}

/// Earth shape used for the shadow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EarthShape {
    /// Sphere of the WGS84 equatorial radius (M&G §3.4.2).
    Sphere,
    /// WGS84 ellipsoid (what the Orekit reference uses).
    Wgs84Ellipsoid,
}

/// `[environment.eclipse]` configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EclipseConfig {
    /// Occulting Earth shape: "sphere" or "wgs84_ellipsoid".
    pub earth_shape: EarthShape,
}

impl Default for EclipseConfig {
    fn default() -> Self {
        // The ellipsoid: the more faithful shape, and the Orekit reference's
        // (`tests/data/README.md`, Orekit case (d)).
        EclipseConfig {
            earth_shape: EarthShape::Wgs84Ellipsoid,
        }
    }
}

impl EclipseConfig {
    /// Nothing can be out of range here; kept for the uniform config interface.
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        Ok(())
    }

    /// The occulter for this configuration; `pole_gcrf` is the Earth's rotation axis in GCRF
    /// (ignored for the sphere).
    pub fn occulter(&self, pole_gcrf: Vector3<f64>) -> Occulter {
        match self.earth_shape {
            EarthShape::Sphere => Occulter::WGS84_SPHERE,
            EarthShape::Wgs84Ellipsoid => Occulter::wgs84_ellipsoid(pole_gcrf),
        }
    }
}
