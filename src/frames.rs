//! Reference frames and the one quaternion convention of the project.
//!
//! # Quaternion convention (the only one; every module follows it)
//! * nalgebra [`UnitQuaternion<f64>`], Hamilton product, stored `(i, j, k, w)` internally.
//! * `q_b_a` maps coordinates in frame `a` to coordinates in frame `b`: `v_b = q_b_a * v_a`
//!   (a passive, "frame" reading of the rotation). `q_a_b = q_b_a.inverse()`, and
//!   `q_c_a = q_c_b * q_b_a`.
//! * The attitude is `q_a_i`: GCRF (our ECI) → A (attitude-control, principal-axis frame):
//!   `v_a = q_a_i * v_i`.
//! * Kinematics (paper eq. A9 in this convention), with `omega_a` the rate of A w.r.t. I
//!   expressed in A: `d/dt q_a_i = −½ [0, omega_a] ⊗ q_a_i`, equivalently
//!   `d/dt q_i_a = ½ q_i_a ⊗ [0, omega_a]`.
//! * Rotation matrices follow the same naming: `r_itrf_gcrf` maps GCRF coordinates to ITRF
//!   (`v_itrf = r_itrf_gcrf * v_gcrf`).
//! * Wire quaternions (protocol, paper eq. A6) are scalar first `[q0, q1, q2, q3]`; convert
//!   with [`quat_to_wire`] / [`quat_from_wire`] and nowhere else.
//!
//! # Frame names used in identifiers
//! `gcrf`/`eci` (GCRF is our ECI), `itrf`/`ecef`, `s` (spacecraft frame SCRF at the
//! geometric centre, paper A.1.3), `a` (principal axes at the CoM, X smallest moment,
//! Z largest, paper A.1.4), `ned`, `teme` (SGP4 output only).
//!
//! # GCRF ↔ ITRF
//! [`EarthRotationModel::Iau2006Cio`] is the IERS 2010 CIO-based chain (IERS TN36 eq. 5.1):
//! `[GCRS] = Q(t) R(t) W(t) [ITRS]`, so `r_itrf_gcrf = Wᵀ · R3(θ) · Qᵀ` with
//! * `Q` from the CIP coordinates X, Y (IAU 2006/2000A series, sofars `xys06a`) plus the EOP
//!   offsets dX, dY, and the CIO locator s (TN36 eq. 5.10);
//! * θ the Earth rotation angle of UT1 (TN36 eq. 5.15), exact on every call;
//! * `W = R3(−s′) R2(x_p) R1(y_p)` with s′ = −47 µas·t (TN36 eq. 5.3, 5.13).
//!
//! The X, Y, s series cost tens of µs, so [`EarthOrientation`] evaluates them on a uniform
//! TT grid of knots (default every [`DEFAULT_CIP_KNOT_STEP_S`] = 1 h) and interpolates with a
//! cubic Lagrange polynomial through the four surrounding knots. The shortest-period nutation
//! terms that matter are 13.66 d (≈ 0.2″) and 9.1–5.6 d (≲ 0.03″); the cubic's error bound
//! `(3/128)(ωΔ)⁴·A` is ≈ 4e-12 rad at Δ = 6 h for the 13.66 d term. Measured maximum over 2018
//! (test `tests/frames_interpolation.rs`): 1.6e-12 rad at 1 h (limited by the day-to-day kinks
//! of the interpolated dX, dY), 1.8e-11 rad at 6 h, 1.0e-9 rad at 24 h. 1 h costs one knot
//! (~50 µs) per simulated hour and keeps the interpolation 2000× below the 3e-9 rad that
//! separates us from Orekit. ERA from UT1, polar motion and the EOP interpolation are
//! evaluated on every call.
//!
//! The cache makes the interpolating methods take `&mut self`. Knots sit at fixed grid
//! times and depend only on their index, so results are identical whatever the query order
//! (deterministic); the cache is a fixed array (no allocation after construction) and works
//! for runs of any length. The `_direct` methods (`&self`) evaluate the full series.
//!
//! Against Orekit 13.1.9 (IERS 2010 with the diurnal/sub-diurnal tidal and libration EOP
//! corrections, which we do not apply; test `tests/frames_orekit.rs`): 1.6–3.1e-9 rad at the
//! four check epochs of 2018-01-22/23 and ≤ 2.8e-9 rad (19 mm at 6900 km) over 1441 points of a
//! day. The remainder is those tidal terms: UT1 −25…+9 µs and x_p ±0.5 mas here.
//!
//! The simple options are [`EarthRotationModel::EraOnly`] (`R3(θ)`: ignores precession,
//! nutation and polar motion; ~0.25° off by 2018) and [`EarthRotationModel::GmstA3A4`]
//! (paper eq. A1 with θG from eq. A3–A4; the paper calls that matrix ᴵQ_E but, as written,
//! it maps ECI coordinates to ECEF).
//!
//! Earth angular velocity: `ω = θ̇ = 7.292115146706979e-5 (1 − LOD/86400)` rad/s about the
//! CIP (TN36 §5.4.4), where 1 − LOD/86400 is taken as d(UT1)/dt of the interpolated UT1 (so
//! that velocities are exactly the derivative of the position transform), plus the small precession-nutation rate of the CIRS (≈ (−Ẏ, Ẋ, 0),
//! ~1e-11 rad/s) taken from the interpolating polynomial, and the polar-motion rate (~1e-13
//! rad/s) from the EOP polynomial.
//!
//! # S → A
//! [`principal_axes`] diagonalises the inertia (paper eq. A5).

use std::f64::consts::PI;

use hifitime::Epoch;
use nalgebra::{Matrix3, Rotation3, SymmetricEigen, UnitQuaternion, Vector3};
use thiserror::Error;

use crate::constants::{ARCSEC_TO_RAD, WGS84_A_M, WGS84_F};
use crate::time::{self, Eop, KnotCache, KnotGrid};

/// Default spacing of the precession-nutation knots (s); see the module docs for the error.
pub const DEFAULT_CIP_KNOT_STEP_S: f64 = 3_600.0;

/// Errors of this module.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FrameError {
    #[error("inertia matrix has a non-finite element")]
    NonFinite,
    #[error("inertia matrix is not symmetric (max |I - Iᵀ| = {max_asymmetry_kgm2:e} kg m²)")]
    NotSymmetric { max_asymmetry_kgm2: f64 },
    #[error("inertia matrix is not positive definite (principal moments {moments_kgm2:?} kg m²)")]
    NotPositiveDefinite { moments_kgm2: [f64; 3] },
    #[error(
        "principal moments {moments_kgm2:?} kg m² violate the triangle inequality \
         (I1 + I2 >= I3): not a physical rigid body"
    )]
    TriangleInequality { moments_kgm2: [f64; 3] },
    #[error("precession-nutation knot step must be 1 s … 30 days, got {step_s} s")]
    BadKnotStep { step_s: f64 },
}

// ------------------------------------------------------------------------------------------
// Quaternion helpers (the one place where the wire order is converted)
// ------------------------------------------------------------------------------------------

/// Scalar-first wire order `[q0, q1, q2, q3]` (paper eq. A6) of a unit quaternion.
pub fn quat_to_wire(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// Unit quaternion from scalar-first wire order; `None` if not finite or too far from unit
/// norm (|‖q‖ − 1| > 1e-3), otherwise normalised.
pub fn quat_from_wire(q: [f64; 4]) -> Option<UnitQuaternion<f64>> {
    let quat = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
    let n = quat.norm();
    if !n.is_finite() || (n - 1.0).abs() > 1e-3 {
        return None;
    }
    Some(UnitQuaternion::from_quaternion(quat))
}

// ------------------------------------------------------------------------------------------
// Elementary frame rotations (IERS/SOFA sense: R3(a) rotates the *frame* by +a about z)
// ------------------------------------------------------------------------------------------

fn sin_cos_small(a: f64) -> (f64, f64) {
    // Exact in double precision for |a| < 1e-3 (next terms < 1e-18), which covers
    // polar motion (~1e-6 rad) and the CIO/TIO locators (~1e-8 rad).
    if a.abs() < 1e-3 {
        let a2 = a * a;
        (a * (1.0 - a2 / 6.0), 1.0 - a2 / 2.0 * (1.0 - a2 / 12.0))
    } else {
        a.sin_cos()
    }
}

fn r1(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_small(a);
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

fn r2(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_small(a);
    Matrix3::new(c, 0.0, -s, 0.0, 1.0, 0.0, s, 0.0, c)
}

fn r3_sc(s: f64, c: f64) -> Matrix3<f64> {
    Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0)
}

fn r3(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos_small(a);
    r3_sc(s, c)
}

/// GCRS → CIRS matrix `Qᵀ` from the CIP coordinates and the CIO locator (TN36 eq. 5.10).
fn c2i_from_xys(x: f64, y: f64, s: f64) -> Matrix3<f64> {
    let r2 = x * x + y * y;
    let a = 1.0 / (1.0 + (1.0 - r2).sqrt());
    // M = [[1 − aX², −aXY, X], [−aXY, 1 − aY², Y], [−X, −Y, 1 − a(X² + Y²)]]; Q = M·R3(s).
    let mt = Matrix3::new(
        1.0 - a * x * x,
        -a * x * y,
        -x,
        -a * x * y,
        1.0 - a * y * y,
        -y,
        x,
        y,
        1.0 - a * r2,
    );
    r3(-s) * mt
}

/// ITRS → TIRS transpose: `Wᵀ = R1(−y_p) R2(−x_p) R3(s′)` (TN36 eq. 5.3), i.e. TIRS → ITRS.
fn polar_motion_matrix(xp: f64, yp: f64, sp: f64) -> Matrix3<f64> {
    r1(-yp) * r2(-xp) * r3(sp)
}

/// TIO locator s′ (TN36 eq. 5.13), rad, from TT Julian centuries since J2000.
fn tio_locator(t_tt_centuries: f64) -> f64 {
    -47e-6 * ARCSEC_TO_RAD * t_tt_centuries
}

// ------------------------------------------------------------------------------------------
// Earth orientation
// ------------------------------------------------------------------------------------------

/// Which GCRF → ITRF model to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum EarthRotationModel {
    /// IAU 2006/2000A CIO-based precession-nutation + EOP dX, dY + ERA(UT1) + polar motion
    /// and s′ (IERS 2010). The default.
    #[default]
    Iau2006Cio,
    /// Rotation by the Earth rotation angle only: `R3(θ)`.
    EraOnly,
    /// Paper eq. A1 with the sidereal time of eq. A3–A4.
    GmstA3A4,
}

/// GCRF → ITRF rotation and the Earth's angular velocity at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarthFrame {
    /// `v_itrf = r_itrf_gcrf * v_gcrf`.
    pub r_itrf_gcrf: Rotation3<f64>,
    /// Angular velocity of ITRF w.r.t. GCRF, in ITRF coordinates (rad/s).
    pub omega_itrf_radps: Vector3<f64>,
}

impl EarthFrame {
    /// ITRF position from a GCRF position.
    pub fn itrf_from_gcrf(&self, r_gcrf: &Vector3<f64>) -> Vector3<f64> {
        self.r_itrf_gcrf * r_gcrf
    }

    /// GCRF position from an ITRF position.
    pub fn gcrf_from_itrf(&self, r_itrf: &Vector3<f64>) -> Vector3<f64> {
        self.r_itrf_gcrf.inverse_transform_vector(r_itrf)
    }

    /// ITRF position and velocity (velocity relative to the rotating Earth) from GCRF.
    pub fn pv_itrf_from_gcrf(
        &self,
        r_gcrf: &Vector3<f64>,
        v_gcrf: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let r_itrf = self.r_itrf_gcrf * r_gcrf;
        let v_itrf = self.r_itrf_gcrf * v_gcrf - self.omega_itrf_radps.cross(&r_itrf);
        (r_itrf, v_itrf)
    }

    /// GCRF position and velocity from ITRF position and Earth-relative velocity.
    pub fn pv_gcrf_from_itrf(
        &self,
        r_itrf: &Vector3<f64>,
        v_itrf: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        let r_gcrf = self.r_itrf_gcrf.inverse_transform_vector(r_itrf);
        let v_gcrf = self
            .r_itrf_gcrf
            .inverse_transform_vector(&(v_itrf + self.omega_itrf_radps.cross(r_itrf)));
        (r_gcrf, v_gcrf)
    }

    /// Earth angular velocity in GCRF coordinates (rad/s).
    pub fn omega_gcrf_radps(&self) -> Vector3<f64> {
        self.r_itrf_gcrf
            .inverse_transform_vector(&self.omega_itrf_radps)
    }
}

/// CIP X, Y (with dX, dY) and CIO locator s at one knot (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
struct CipKnot {
    x: f64,
    y: f64,
    s: f64,
}

/// CIP values and their time derivatives (rad, rad/s).
#[derive(Clone, Copy, Debug)]
struct Cip {
    x: f64,
    y: f64,
    s: f64,
    x_dot: f64,
    y_dot: f64,
}

/// GCRF ↔ ITRF transformation provider (see the module docs for the model and the cache).
///
/// Methods without suffix interpolate the precession-nutation between cached knots and take
/// `&mut self`; `_direct` methods evaluate the full series and take `&self`. Cloning is cheap
/// (the EOP table is shared).
#[derive(Clone, Debug)]
pub struct EarthOrientation {
    eop: Eop,
    model: EarthRotationModel,
    grid: KnotGrid,
    knots: KnotCache<CipKnot, 6>,
}

impl EarthOrientation {
    /// A provider with the default knot step.
    pub fn new(eop: Eop, model: EarthRotationModel) -> EarthOrientation {
        EarthOrientation {
            eop,
            model,
            grid: KnotGrid::from_secs(DEFAULT_CIP_KNOT_STEP_S as u32),
            knots: KnotCache::default(),
        }
    }

    /// A provider with a chosen knot step (1 s … 30 days).
    pub fn with_knot_step(
        eop: Eop,
        model: EarthRotationModel,
        step_s: f64,
    ) -> Result<EarthOrientation, FrameError> {
        let grid = KnotGrid::new(step_s).ok_or(FrameError::BadKnotStep { step_s })?;
        Ok(EarthOrientation {
            eop,
            model,
            grid,
            knots: KnotCache::default(),
        })
    }

    /// The model in use.
    pub fn model(&self) -> EarthRotationModel {
        self.model
    }

    /// The Earth orientation parameters in use.
    pub fn eop(&self) -> &Eop {
        &self.eop
    }

    /// Knot step of the precession-nutation interpolation (s).
    pub fn knot_step_s(&self) -> f64 {
        self.grid.step_s()
    }

    /// Rotation and angular velocity at `epoch` (interpolated precession-nutation).
    pub fn frame(&mut self, epoch: Epoch) -> EarthFrame {
        match self.model {
            EarthRotationModel::Iau2006Cio => {
                let tai_ns = time::tai_ns_since_j2000(epoch);
                let cip = self.cip_interpolated(time::tt_ns_from_tai_ns(tai_ns));
                self.assemble(tai_ns, cip)
            }
            _ => self.simple_frame(epoch),
        }
    }

    /// Rotation and angular velocity at `epoch` from the full series (no cache; the CIP rates
    /// come from a ±1 h central difference, so this costs three series evaluations).
    pub fn frame_direct(&self, epoch: Epoch) -> EarthFrame {
        match self.model {
            EarthRotationModel::Iau2006Cio => {
                let tai_ns = time::tai_ns_since_j2000(epoch);
                let cip = self.cip_direct_with_rate(time::tt_ns_from_tai_ns(tai_ns));
                self.assemble(tai_ns, cip)
            }
            _ => self.simple_frame(epoch),
        }
    }

    /// GCRF → ITRF rotation at `epoch` (`v_itrf = R * v_gcrf`), interpolated.
    pub fn r_itrf_gcrf(&mut self, epoch: Epoch) -> Rotation3<f64> {
        self.frame(epoch).r_itrf_gcrf
    }

    /// GCRF → ITRF rotation at `epoch` from the full series.
    pub fn r_itrf_gcrf_direct(&self, epoch: Epoch) -> Rotation3<f64> {
        match self.model {
            EarthRotationModel::Iau2006Cio => {
                let tai_ns = time::tai_ns_since_j2000(epoch);
                let k = self.cip_knot_direct(time::tt_ns_from_tai_ns(tai_ns));
                let cip = Cip {
                    x: k.x,
                    y: k.y,
                    s: k.s,
                    x_dot: 0.0,
                    y_dot: 0.0,
                };
                self.assemble(tai_ns, cip).r_itrf_gcrf
            }
            _ => self.simple_frame(epoch).r_itrf_gcrf,
        }
    }

    /// Angular velocity of ITRF w.r.t. GCRF in ITRF coordinates (rad/s), interpolated.
    pub fn omega_earth_itrf(&mut self, epoch: Epoch) -> Vector3<f64> {
        self.frame(epoch).omega_itrf_radps
    }

    /// ITRF position from a GCRF position.
    pub fn itrf_from_gcrf(&mut self, epoch: Epoch, r_gcrf: &Vector3<f64>) -> Vector3<f64> {
        self.frame(epoch).itrf_from_gcrf(r_gcrf)
    }

    /// GCRF position from an ITRF position.
    pub fn gcrf_from_itrf(&mut self, epoch: Epoch, r_itrf: &Vector3<f64>) -> Vector3<f64> {
        self.frame(epoch).gcrf_from_itrf(r_itrf)
    }

    /// ITRF position and Earth-relative velocity from a GCRF state.
    pub fn pv_itrf_from_gcrf(
        &mut self,
        epoch: Epoch,
        r_gcrf: &Vector3<f64>,
        v_gcrf: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        self.frame(epoch).pv_itrf_from_gcrf(r_gcrf, v_gcrf)
    }

    /// GCRF state from an ITRF position and Earth-relative velocity.
    pub fn pv_gcrf_from_itrf(
        &mut self,
        epoch: Epoch,
        r_itrf: &Vector3<f64>,
        v_itrf: &Vector3<f64>,
    ) -> (Vector3<f64>, Vector3<f64>) {
        self.frame(epoch).pv_gcrf_from_itrf(r_itrf, v_itrf)
    }

    fn simple_frame(&self, epoch: Epoch) -> EarthFrame {
        let tai_ns = time::tai_ns_since_j2000(epoch);
        let e = self.eop.sample_tai(tai_ns);
        let (a, b) = time::jd_ut1_from_tai_ns(tai_ns, e.ut1_minus_tai_s);
        // d(UT1)/dt = 1 + d(UT1 − TAI)/dt, i.e. 1 − LOD/86400.
        let lod_equiv_s = -e.ut1_minus_tai_rate * time::SECONDS_PER_DAY;
        let (theta, rate) = match self.model {
            EarthRotationModel::GmstA3A4 => (
                time::gmst_a3a4_from_jd_ut1(a, b),
                time::gmst_a3a4_rate_radps(lod_equiv_s),
            ),
            _ => (
                time::era_from_jd_ut1(a, b),
                time::era_rate_radps(lod_equiv_s),
            ),
        };
        let (s, c) = theta.sin_cos();
        EarthFrame {
            r_itrf_gcrf: Rotation3::from_matrix_unchecked(r3_sc(s, c)),
            omega_itrf_radps: Vector3::new(0.0, 0.0, rate),
        }
    }

    /// Full chain from CIP values, at TAI `tai_ns` (ns since J2000.0 of the TAI count).
    fn assemble(&self, tai_ns: i128, cip: Cip) -> EarthFrame {
        let e = self.eop.sample_tai(tai_ns);
        let t_ns = time::tt_ns_from_tai_ns(tai_ns);
        let (a, b) = time::jd_ut1_from_tai_ns(tai_ns, e.ut1_minus_tai_s);
        let theta = time::era_from_jd_ut1(a, b);
        let theta_dot = time::era_rate_radps(-e.ut1_minus_tai_rate * time::SECONDS_PER_DAY);
        let t_cent = t_ns as f64 * 1e-9 / (36_525.0 * time::SECONDS_PER_DAY);
        let sp = tio_locator(t_cent);
        let (st, ct) = theta.sin_cos();
        let r_era = r3_sc(st, ct);
        let w_t = polar_motion_matrix(e.xp_rad, e.yp_rad, sp);
        let m = w_t * r_era * c2i_from_xys(cip.x, cip.y, cip.s);
        // ω of TIRS w.r.t. GCRS in TIRS: R3(θ)·ω_CIRS + θ̇ ẑ, with ω_CIRS ≈ (−Ẏ, Ẋ, 0) (the
        // CIO is a non-rotating origin); then to ITRS with Wᵀ.
        let omega_cirs = Vector3::new(-cip.y_dot, cip.x_dot, 0.0);
        let omega_tirs = r_era * omega_cirs + Vector3::new(0.0, 0.0, theta_dot);
        // Polar-motion rate: Wᵀ ≈ I − [φ]× with φ = (−y_p, −x_p, s′), so ITRS turns w.r.t.
        // TIRS at φ̇ (s′ rate ~1e-21 rad/s neglected).
        let omega_pm = Vector3::new(-e.yp_rate, -e.xp_rate, 0.0);
        EarthFrame {
            r_itrf_gcrf: Rotation3::from_matrix_unchecked(m),
            omega_itrf_radps: w_t * omega_tirs + omega_pm,
        }
    }

    /// X, Y, s from the SOFA series at TT `t_ns`, with the EOP pole offsets added.
    fn cip_knot_direct(&self, t_ns: i128) -> CipKnot {
        cip_knot_at(&self.eop, t_ns)
    }

    fn cip_direct_with_rate(&self, t_ns: i128) -> Cip {
        // Rates by a central difference over ±1 h (relative error ~ (ωh)²/6 < 1e-4).
        const H_NS: i128 = 3_600_000_000_000;
        let k = self.cip_knot_direct(t_ns);
        let kp = self.cip_knot_direct(t_ns + H_NS);
        let km = self.cip_knot_direct(t_ns - H_NS);
        Cip {
            x: k.x,
            y: k.y,
            s: k.s,
            x_dot: (kp.x - km.x) / 7_200.0,
            y_dot: (kp.y - km.y) / 7_200.0,
        }
    }

    fn cip_interpolated(&mut self, t_ns: i128) -> Cip {
        let (k, u) = self.grid.locate(t_ns);
        let k0 = self.knot(k - 1);
        let k1 = self.knot(k);
        let k2 = self.knot(k + 1);
        let k3 = self.knot(k + 2);
        // Cubic Lagrange through nodes at −1, 0, 1, 2 (in steps), evaluated at u ∈ [0, 1),
        // and its time derivative.
        let (w, dw) = time::uniform_cubic_weights(u, self.grid.step_s());
        let ks = [k0, k1, k2, k3];
        let dot = |w: &[f64; 4], f: fn(&CipKnot) -> f64| {
            w[0] * f(&ks[0]) + w[1] * f(&ks[1]) + w[2] * f(&ks[2]) + w[3] * f(&ks[3])
        };
        Cip {
            x: dot(&w, |k| k.x),
            y: dot(&w, |k| k.y),
            s: dot(&w, |k| k.s),
            x_dot: dot(&dw, |k| k.x),
            y_dot: dot(&dw, |k| k.y),
        }
    }

    fn knot(&mut self, i: i64) -> CipKnot {
        let t = self.grid.knot_ns(i);
        let eop = &self.eop;
        self.knots.get(i, |_| cip_knot_at(eop, t))
    }
}

/// Free-standing knot evaluation (used by the cache without borrowing the provider).
fn cip_knot_at(eop: &Eop, t_ns: i128) -> CipKnot {
    let (days, rem) = time::div_rem_ns(t_ns, 86_400_000_000_000);
    let frac = rem as f64 / 86_400e9;
    let (x, y, s) = sofars::pnp::xys06a(time::JD_J2000 + days as f64, frac);
    // dX, dY from the EOP at the knot (TAI = TT − 32.184 s).
    let v = eop.sample_tai(t_ns - 32_184_000_000);
    CipKnot {
        x: x + v.dx_rad,
        y: y + v.dy_rad,
        s,
    }
}

// ------------------------------------------------------------------------------------------
// WGS84 geodetic coordinates
// ------------------------------------------------------------------------------------------

/// Geodetic coordinates on the WGS84 ellipsoid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude (rad, positive north).
    pub lat_rad: f64,
    /// Longitude (rad, positive east, (−π, π]).
    pub lon_rad: f64,
    /// Height above the ellipsoid (m).
    pub h_m: f64,
}

/// Geodetic coordinates of an ITRF position (Fukushima 2006 via SOFA `gc2gde`).
pub fn geodetic_from_itrf(r_itrf_m: Vector3<f64>) -> Geodetic {
    match sofars::coords::gc2gde(WGS84_A_M, WGS84_F, [r_itrf_m.x, r_itrf_m.y, r_itrf_m.z]) {
        Ok((lon, lat, h)) => Geodetic {
            lat_rad: lat,
            lon_rad: lon,
            h_m: h,
        },
        // Only for an invalid ellipsoid, which the constants above are not.
        Err(_) => Geodetic {
            lat_rad: f64::NAN,
            lon_rad: f64::NAN,
            h_m: f64::NAN,
        },
    }
}

/// ITRF position of geodetic coordinates (SOFA `gd2gce`; Montenbruck & Gill eq. 5.83).
pub fn itrf_from_geodetic(g: &Geodetic) -> Vector3<f64> {
    let e2 = WGS84_F * (2.0 - WGS84_F);
    let (sl, cl) = g.lat_rad.sin_cos();
    let (so, co) = g.lon_rad.sin_cos();
    let n = WGS84_A_M / (1.0 - e2 * sl * sl).sqrt();
    Vector3::new(
        (n + g.h_m) * cl * co,
        (n + g.h_m) * cl * so,
        (n * (1.0 - e2) + g.h_m) * sl,
    )
}

// ------------------------------------------------------------------------------------------
// Principal axes (S → A)
// ------------------------------------------------------------------------------------------

/// Principal moments and the S → A rotation (paper eq. A5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrincipalAxes {
    /// Principal moments, ascending: X smallest, Z largest (kg m²).
    pub i_a_kgm2: Vector3<f64>,
    /// `v_a = q_a_s * v_s`; ᴬI = ᴬQ_S ˢI ᴬQ_Sᵀ is diagonal (eq. A5).
    pub q_a_s: UnitQuaternion<f64>,
}

/// Relative tolerance for asymmetry of the inertia matrix (of its largest element).
const SYMMETRY_REL_TOL: f64 = 1e-9;
/// Relative gap (of the largest moment) below which two moments are treated as equal and
/// the axes in their plane are chosen deterministically (closest to the S axes).
const DEGENERATE_REL_TOL: f64 = 1e-9;

/// Principal axes of an inertia matrix given in S (paper eq. A5; Curtis 2014 §9.7).
///
/// The rows of ᴬQ_S are the eigenvectors of ˢI sorted by ascending eigenvalue, signed so that
/// each is closest to the S axis it is most aligned with, and the third is the cross product
/// of the first two (right-handed). When two moments coincide (relative gap < 1e-9, e.g. a
/// symmetric 3U), the axes in the degenerate plane are not defined by the inertia; the one
/// nearest an S axis is taken so that an already diagonal inertia gives A = S (up to
/// relabelling). A spherical inertia gives A = S.
///
/// Errors: non-finite elements, asymmetry above 1e-9 relative, a non-positive moment, or
/// moments violating the triangle inequality I1 + I2 ≥ I3 (beyond 1e-9 relative).
pub fn principal_axes(i_s_kgm2: &Matrix3<f64>) -> Result<PrincipalAxes, FrameError> {
    let i = i_s_kgm2;
    if i.iter().any(|v| !v.is_finite()) {
        return Err(FrameError::NonFinite);
    }
    let scale = i.amax();
    let asym = (i - i.transpose()).amax();
    if asym > SYMMETRY_REL_TOL * scale {
        return Err(FrameError::NotSymmetric {
            max_asymmetry_kgm2: asym,
        });
    }
    let sym = (i + i.transpose()) * 0.5;
    let eig = SymmetricEigen::new(sym);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let lam = [
        eig.eigenvalues[order[0]],
        eig.eigenvalues[order[1]],
        eig.eigenvalues[order[2]],
    ];
    if lam[0].is_nan() || lam[0] <= 0.0 {
        return Err(FrameError::NotPositiveDefinite { moments_kgm2: lam });
    }
    let tol = DEGENERATE_REL_TOL * lam[2];
    if lam[0] + lam[1] < lam[2] - tol {
        return Err(FrameError::TriangleInequality { moments_kgm2: lam });
    }
    let vec = |k: usize| -> Vector3<f64> { eig.eigenvectors.column(order[k]).into_owned() };
    let low_pair = lam[1] - lam[0] < tol;
    let high_pair = lam[2] - lam[1] < tol;
    let (x_a, z_a) = match (low_pair, high_pair) {
        (true, true) => (Vector3::x(), Vector3::z()),
        (false, true) => {
            // X is unique; Y (then Z) from the S axis nearest the plane ⟂ X.
            let x = align_sign(vec(0));
            let y = axis_in_plane(&x);
            (x, x.cross(&y))
        }
        (true, false) => {
            // Z is unique; X from the S axis nearest the plane ⟂ Z.
            let z = align_sign(vec(2));
            (axis_in_plane(&z), z)
        }
        (false, false) => (align_sign(vec(0)), align_sign(vec(2))),
    };
    // Orthonormal right-handed rows: Gram-Schmidt on X against Z, Y = Z × X.
    let z = z_a.normalize();
    let x = (x_a - z * z.dot(&x_a)).normalize();
    let y = z.cross(&x);
    let q_mat = Matrix3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]);
    let rot = Rotation3::from_matrix_unchecked(q_mat);
    // ᴬI = ᴬQ_S ˢI ᴬQ_Sᵀ (eq. A5) is diag(λ) to round-off (to the degenerate gap, < 1e-9
    // relative, when two moments coincide); the sorted eigenvalues are returned.
    Ok(PrincipalAxes {
        i_a_kgm2: Vector3::new(lam[0], lam[1], lam[2]),
        q_a_s: UnitQuaternion::from_rotation_matrix(&rot),
    })
}

/// Sign an eigenvector so that its largest-magnitude component is positive.
fn align_sign(v: Vector3<f64>) -> Vector3<f64> {
    let k = v.iamax();
    if v[k] < 0.0 {
        -v
    } else {
        v
    }
}

/// Unit vector ⟂ `n` closest to an S axis: the S axis least aligned with `n`, projected.
fn axis_in_plane(n: &Vector3<f64>) -> Vector3<f64> {
    let k = n.iamin();
    let e = Vector3::ith(k, 1.0);
    (e - n * n.dot(&e)).normalize()
}

/// Smallest signed difference of two angles (rad), in (−π, π].
pub fn angle_diff_rad(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(2.0 * PI);
    if d > PI {
        d - 2.0 * PI
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hifitime::Duration;

    fn utc(y: i32, mo: u8, d: u8, h: u8) -> Epoch {
        Epoch::from_gregorian_utc(y, mo, d, h, 0, 0, 0)
    }

    /// Angle between two rotations from the skew part (accurate near zero, unlike acos).
    fn angle_between(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
        let m = (a.inverse() * b).into_inner();
        let k = m - m.transpose();
        (Vector3::new(k[(2, 1)], k[(0, 2)], k[(1, 0)]).norm() / 2.0).asin()
    }

    fn to_m(a: [[f64; 3]; 3]) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| a[i][j])
    }

    #[test]
    fn default_knot_step_is_valid() {
        assert!(KnotGrid::new(DEFAULT_CIP_KNOT_STEP_S).is_some());
    }

    #[test]
    fn c2i_matches_sofa() {
        let (x, y, s) = sofars::pnp::xys06a(2_458_140.5, 0.3);
        let ours = c2i_from_xys(x, y, s);
        let sofa = to_m(sofars::pnp::c2ixys(x, y, s));
        assert!((ours - sofa).amax() < 1e-15, "{}", (ours - sofa).amax());
    }

    #[test]
    fn polar_motion_matches_sofa() {
        let ours = polar_motion_matrix(1.4e-7, 1.3e-6, -2e-11);
        let sofa = to_m(sofars::pnp::pom00(1.4e-7, 1.3e-6, -2e-11));
        assert!((ours - sofa).amax() < 1e-18);
    }

    #[test]
    fn full_chain_matches_sofa_c2t06a() {
        // Without dX, dY the chain is SOFA's c2t06a (IAU 2006/2000A, CIO based).
        let v = time::EopValues {
            dut1_s: 0.2,
            xp_rad: 1.4e-7,
            yp_rad: 1.3e-6,
            ..Default::default()
        };
        let eo = EarthOrientation::new(Eop::constant(v), EarthRotationModel::Iau2006Cio);
        let e = Epoch::from_gregorian_utc(2018, 1, 22, 7, 13, 5, 250_000_000);
        let (tt1, tt2) = time::jd_tt(e);
        let (u1, u2) = time::jd_ut1(e, &v);
        let sofa = to_m(sofars::pnp::c2t06a(tt1, tt2, u1, u2, v.xp_rad, v.yp_rad));
        let ours = *eo.r_itrf_gcrf_direct(e).matrix();
        assert!((ours - sofa).amax() < 2e-14, "{}", (ours - sofa).amax());
    }

    #[test]
    fn interpolated_matches_direct_and_is_deterministic() {
        let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
        let mut eo2 = eo.clone();
        let e0 = utc(2018, 1, 22, 0);
        let mut worst: f64 = 0.0;
        for i in 0..200 {
            let e = e0 + Duration::from_seconds(i as f64 * 997.3);
            let a = eo.r_itrf_gcrf(e);
            let d = eo.r_itrf_gcrf_direct(e);
            worst = worst.max(angle_between(&a, &d));
        }
        assert!(worst < 1e-11, "{worst}");
        // Queried in another order: bit-identical.
        for i in (0..200).rev() {
            let e = e0 + Duration::from_seconds(i as f64 * 997.3);
            let mut fresh = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
            assert_eq!(eo2.r_itrf_gcrf(e), fresh.r_itrf_gcrf(e));
        }
    }

    #[test]
    fn angular_velocity_matches_finite_difference() {
        let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
        let e = utc(2018, 1, 22, 5);
        let h = 0.5;
        let rp = *eo.r_itrf_gcrf(e + Duration::from_seconds(h)).matrix();
        let rm = *eo.r_itrf_gcrf(e - Duration::from_seconds(h)).matrix();
        let r = *eo.r_itrf_gcrf(e).matrix();
        let rdot = (rp - rm) / (2.0 * h);
        let wx = -rdot * r.transpose(); // [ω]×
        let w_fd = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
        let w = eo.omega_earth_itrf(e);
        assert!((w - w_fd).norm() < 2e-14, "{:e}", (w - w_fd).norm());
        // The precession-nutation part is included (it is ~1e-11 rad/s).
        let w_era_only = Vector3::new(0.0, 0.0, w.norm());
        assert!((w - w_era_only).norm() > 1e-13);
    }

    #[test]
    fn pv_round_trip() {
        let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
        let e = utc(2018, 1, 22, 3);
        let r = Vector3::new(-1_195_244.2, 6_778_566.7, 1.0);
        let v = Vector3::new(971.7, 171.3, 7545.6);
        let (ri, vi) = eo.pv_itrf_from_gcrf(e, &r, &v);
        let (rg, vg) = eo.pv_gcrf_from_itrf(e, &ri, &vi);
        assert!((rg - r).norm() < 1e-8 && (vg - v).norm() < 1e-11);
        assert!((eo.gcrf_from_itrf(e, &eo.clone().itrf_from_gcrf(e, &r)) - r).norm() < 1e-8);
        for model in [EarthRotationModel::EraOnly, EarthRotationModel::GmstA3A4] {
            let mut eo = EarthOrientation::new(Eop::vendored(), model);
            let (ri, vi) = eo.pv_itrf_from_gcrf(e, &r, &v);
            let (rg, vg) = eo.pv_gcrf_from_itrf(e, &ri, &vi);
            assert!((rg - r).norm() < 1e-8 && (vg - v).norm() < 1e-11);
        }
    }

    #[test]
    fn simple_models_are_close_to_full_about_z() {
        // ERA-only and eq. A1/A3-A4 differ from the full chain by precession-nutation
        // (~0.25 deg by 2018) and the equation of the origins.
        let e = utc(2018, 1, 22, 0);
        let full = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio)
            .r_itrf_gcrf_direct(e);
        for model in [EarthRotationModel::EraOnly, EarthRotationModel::GmstA3A4] {
            let simple = EarthOrientation::new(Eop::vendored(), model).r_itrf_gcrf_direct(e);
            let ang = (full.inverse() * simple).angle();
            assert!(
                ang < 0.5_f64.to_radians() && ang > 0.05_f64.to_radians(),
                "{model:?} {ang}"
            );
        }
    }

    #[test]
    fn geodetic_round_trip() {
        for &(lat, lon, h) in &[
            (0.0, 0.0, 0.0),
            (45.0, 10.0, 505e3),
            (-89.9, -170.0, 1e3),
            (89.99999, 3.0, -100.0),
            (-33.3, 179.9, 36_000e3),
        ] {
            let g = Geodetic {
                lat_rad: f64::to_radians(lat),
                lon_rad: f64::to_radians(lon),
                h_m: h,
            };
            let r = itrf_from_geodetic(&g);
            let g2 = geodetic_from_itrf(r);
            // Fukushima's method: ~1e-12 rad at LEO, 5e-12 rad (0.2 mm) at GEO height.
            assert!((g2.lat_rad - g.lat_rad).abs() < 1e-11, "{lat} {g2:?}");
            assert!(angle_diff_rad(g2.lon_rad, g.lon_rad).abs() < 1e-12);
            assert!(
                (g2.h_m - h).abs() < 1e-6 * (1.0 + h / 1e6),
                "{} vs {h}",
                g2.h_m
            );
            // 1 µm in LEO; Fukushima's single Halley step leaves ~0.2 mm at GEO height.
            let tol_m = if h < 2_000e3 { 1e-6 } else { 1e-3 };
            assert!((itrf_from_geodetic(&g2) - r).norm() < tol_m);
        }
        // Known point: equator, prime meridian, on the ellipsoid.
        let r = itrf_from_geodetic(&Geodetic {
            lat_rad: 0.0,
            lon_rad: 0.0,
            h_m: 0.0,
        });
        assert!((r - Vector3::new(WGS84_A_M, 0.0, 0.0)).norm() < 1e-9);
        // Pole and centre: finite.
        let g = geodetic_from_itrf(Vector3::zeros());
        assert!(g.lat_rad.is_finite() && g.h_m.is_finite());
        let g = geodetic_from_itrf(Vector3::new(0.0, 0.0, 6_356_752.314_245));
        assert!((g.lat_rad - PI / 2.0).abs() < 1e-12 && g.h_m.abs() < 1e-6);
    }

    fn check_axes(i_s: &Matrix3<f64>) -> PrincipalAxes {
        let p = principal_axes(i_s).expect("valid inertia");
        let q = p.q_a_s.to_rotation_matrix();
        let i_a = q.matrix() * i_s * q.matrix().transpose();
        let off = i_a - Matrix3::from_diagonal(&p.i_a_kgm2);
        assert!(off.amax() < 1e-12 * i_s.amax(), "{off}");
        assert!(p.i_a_kgm2.x <= p.i_a_kgm2.y && p.i_a_kgm2.y <= p.i_a_kgm2.z);
        assert!((q.matrix().determinant() - 1.0).abs() < 1e-12);
        p
    }

    #[test]
    fn principal_axes_of_diagonal_inertia() {
        let p = check_axes(&Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03)));
        assert!(p.q_a_s.angle() < 1e-15);
        // Reversed order: X_A = Z_S, Z_A = X_S, Y_A = −Y_S (right-handed).
        let p = check_axes(&Matrix3::from_diagonal(&Vector3::new(0.03, 0.02, 0.01)));
        assert!((p.q_a_s * Vector3::z() - Vector3::x()).norm() < 1e-15);
        assert!((p.q_a_s * Vector3::x() - Vector3::z()).norm() < 1e-15);
        assert!((p.q_a_s * Vector3::y() + Vector3::y()).norm() < 1e-15);
    }

    #[test]
    fn principal_axes_of_rotated_inertia() {
        let truth = UnitQuaternion::from_euler_angles(0.3, -0.7, 1.9);
        let d = Matrix3::from_diagonal(&Vector3::new(0.0301, 0.0305, 0.0061));
        let r = truth.to_rotation_matrix();
        // ˢI = Q_SA ᴬI Q_SAᵀ with Q_SA = truth.
        let i_s = r.matrix() * d * r.matrix().transpose();
        let p = check_axes(&i_s);
        assert!((p.i_a_kgm2 - Vector3::new(0.0061, 0.0301, 0.0305)).amax() < 1e-15);
        // Each A axis in S is ± the matching truth axis.
        let q_s_a = p.q_a_s.inverse();
        for (k, axis) in [(0usize, 2usize), (1, 0), (2, 1)] {
            let a_in_s = q_s_a * Vector3::ith(k, 1.0);
            let t_in_s = truth * Vector3::ith(axis, 1.0);
            assert!((a_in_s.dot(&t_in_s).abs() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn principal_axes_degenerate_cases() {
        // Symmetric 3U-like body about Z_S (two equal largest moments): X_A = Z_S.
        let p = check_axes(&Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.006)));
        assert!((p.q_a_s * Vector3::z() - Vector3::x()).norm() < 1e-12);
        // Nearly equal (1e-12 relative): same deterministic frame as exactly equal.
        let p2 = check_axes(&Matrix3::from_diagonal(&Vector3::new(
            0.03,
            0.03 * (1.0 + 1e-12),
            0.006,
        )));
        assert!(p.q_a_s.angle_to(&p2.q_a_s) < 1e-9);
        // Two equal smallest moments.
        let p = check_axes(&Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.01)));
        assert!((p.q_a_s * Vector3::y() - Vector3::z()).norm() < 1e-12);
        // Sphere: A = S.
        let p = check_axes(&(Matrix3::identity() * 0.02));
        assert!(p.q_a_s.angle() < 1e-15);
        // Flat plate: I3 = I1 + I2 exactly is allowed.
        check_axes(&Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.03)));
        // Rotated degenerate inertia still diagonalises.
        let r = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3).to_rotation_matrix();
        let i_s = r.matrix()
            * Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.006))
            * r.matrix().transpose();
        check_axes(&i_s);
    }

    #[test]
    fn principal_axes_rejects_bad_inertia() {
        let mut m = Matrix3::from_diagonal(&Vector3::new(0.01, 0.02, 0.025));
        m[(0, 1)] = 0.001;
        assert!(matches!(
            principal_axes(&m),
            Err(FrameError::NotSymmetric { .. })
        ));
        let m = Matrix3::from_diagonal(&Vector3::new(-0.01, 0.02, 0.025));
        assert!(matches!(
            principal_axes(&m),
            Err(FrameError::NotPositiveDefinite { .. })
        ));
        let m = Matrix3::from_diagonal(&Vector3::new(0.0, 0.02, 0.02));
        assert!(matches!(
            principal_axes(&m),
            Err(FrameError::NotPositiveDefinite { .. })
        ));
        let m = Matrix3::from_diagonal(&Vector3::new(0.01, 0.01, 0.05));
        assert!(matches!(
            principal_axes(&m),
            Err(FrameError::TriangleInequality { .. })
        ));
        let mut m = Matrix3::identity();
        m[(2, 2)] = f64::NAN;
        assert!(matches!(principal_axes(&m), Err(FrameError::NonFinite)));
    }

    #[test]
    fn wire_quaternion_round_trip() {
        let q = UnitQuaternion::from_euler_angles(0.1, -0.2, 0.3);
        let w = quat_to_wire(&q);
        assert_eq!(w[0], q.w);
        let q2 = quat_from_wire(w).expect("unit");
        assert!(q.angle_to(&q2) < 1e-15);
        assert!(quat_from_wire([2.0, 0.0, 0.0, 0.0]).is_none());
        assert!(quat_from_wire([f64::NAN, 0.0, 0.0, 0.0]).is_none());
    }

    #[test]
    fn convention_vector_rotation() {
        // q_a_i rotating the frame by +90° about z: the inertial x axis appears at −y in A.
        let q_i_a = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), PI / 2.0);
        let q_a_i = q_i_a.inverse();
        let v_a = q_a_i * Vector3::x();
        assert!((v_a - (-Vector3::y())).norm() < 1e-15);
    }
}
