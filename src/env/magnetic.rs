//! Geomagnetic main field: IGRF-14 (paper A.7.1, "Model of the Earth's Magnetic Field"; used by
//! eq. A13 and A23), our own synthesis.
//!
//! # Model
//! Scalar potential with Schmidt semi-normalised associated Legendre functions `P_n^m` (no
//! Condon–Shortley phase), reference radius a = 6371.2 km (IGRF-14 release,
//! doi 10.5281/zenodo.14012302; model form as in Alken et al. 2021, *IGRF-13*, Earth Planets
//! Space 73:49, eq. 1):
//!
//! `V(r,θ,φ,t) = a Σ_{n=1}^{N} (a/r)^{n+1} Σ_{m=0}^{n} [g_n^m(t) cos mφ + h_n^m(t) sin mφ] P_n^m(cos θ)`,
//! `B = −∇V`, with θ the geocentric colatitude and φ the longitude (ITRF). Synthesised to degree
//! `N` ≤ 13; the degree is configurable (42 stops at 10).
//!
//! # Time
//! The official IGRF convention (the IAGA Fortran `igrf14syn` and its ports): the decimal year is
//! `year + (t − Jan 1 00:00 UTC of that year) / (length of that year)`, 365 or 366 days, leap
//! seconds ignored ([`decimal_year`]). Coefficients are linear in decimal year between the 5-year
//! epochs; after the last definitive epoch (2025.0 for IGRF-14) they are
//! `g(2025) + (t − 2025)·SV`, where the file's last column (2030.0) is `g(2025) + 5·SV`, so
//! `SV = (g(2030) − g(2025)) / 5`.
//!
//! Outside the model's span 1900.0–2030.0 (see [`Igrf::epoch_range`]): before 1900 the 1900
//! coefficients are held constant; after 2030 the secular variation keeps being extrapolated
//! linearly (as the Fortran does up to 2035, with a warning). Both are documented clamps, not
//! errors: the step thread never fails here. Callers that want to warn can test
//! [`Igrf::is_within_epoch_range`]. A non-finite decimal year is treated like one before 1900.
//!
//! # Frames and outputs (all in tesla)
//! * geocentric NED on the sphere of radius r: N = −B_θ, E = B_φ, D = −B_r;
//! * geodetic NED on an [`Ellipsoid`] (N, E tangent to it, D along its normal), with the
//!   geodetic→geocentric conversion of the Fortran (exact for the given a², b²);
//! * ITRF (ECEF) Cartesian, evaluated without any trigonometric call and singularity-free at the
//!   poles;
//! * GCRF (ECI) from the ITRF→GCRF orientation supplied by the caller (`frames.rs`).
//!
//! # Real time
//! All evaluation methods take `&self`, allocate nothing and use fixed-size stack arrays; the
//! Schmidt recursion factors are precomputed at construction. Allocation happens only while
//! loading a coefficient file.

pub mod shc;

use std::path::Path;

use hifitime::Epoch;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::constants::{WGS84_A_M, WGS84_B_M};

pub use shc::{parse_shc, tri, IgrfError, ShcTable, MAX_DEGREE, N_TRI};

/// IGRF reference radius (m), IGRF-14 release notes.
pub const IGRF_REFERENCE_RADIUS_M: f64 = 6_371_200.0;

/// The official IGRF-14 coefficients (IAGA, doi 10.5281/zenodo.14012302), as shipped in
/// ppigrf 2.1.0; origin, licence and checksum in `data/README.md`.
pub const IGRF14_SHC: &str = include_str!("../../data/igrf/IGRF14.shc");

const NT_TO_T: f64 = 1e-9;
/// Below this sin θ the colatitude is nudged off the pole (field change ≲ 1e-8 nT).
const MIN_SIN_THETA: f64 = 1e-12;

/// An ellipsoid of revolution given by its squared semi-axes (m²), for geodetic coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Equatorial semi-axis squared (m²).
    pub a2_m2: f64,
    /// Polar semi-axis squared (m²).
    pub b2_m2: f64,
}

impl Ellipsoid {
    /// WGS84 ([`WGS84_A_M`], [`WGS84_B_M`]).
    pub const WGS84: Ellipsoid = {
        let a = WGS84_A_M;
        let b = WGS84_B_M;
        Ellipsoid {
            a2_m2: a * a,
            b2_m2: b * b,
        }
    };
    /// The rounded WGS84 constants of the official IGRF Fortran program (and of pyIGRF14):
    /// a² = 40680631.6 km², b² = 40408296.0 km². Use it to reproduce the official program's
    /// geodetic output bit for bit; its b differs from WGS84's by about 0.3 m, which moves the
    /// field by up to 0.01 nT.
    pub const IGRF_FORTRAN: Ellipsoid = Ellipsoid {
        a2_m2: 40_680_631.6e6,
        b2_m2: 40_408_296.0e6,
    };
}

/// Decimal year of an epoch in the official IGRF convention:
/// `year + (t − Jan 1 00:00 UTC) / (365 or 366 days)`, leap seconds ignored (the UTC calendar
/// fields are used as if every day had 86400 s).
pub fn decimal_year(epoch: Epoch) -> f64 {
    let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian_utc();
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    const CUM: [u32; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];
    let mo_idx = (mo.clamp(1, 12) - 1) as usize;
    let mut doy0 = CUM[mo_idx] + u32::from(d.max(1)) - 1;
    if leap && mo > 2 {
        doy0 += 1;
    }
    let days_in_year = if leap { 366.0 } else { 365.0 };
    let sec = f64::from(doy0) * 86_400.0
        + f64::from(h) * 3600.0
        + f64::from(mi) * 60.0
        + f64::from(s)
        + f64::from(ns) * 1e-9;
    f64::from(y) + sec / (days_in_year * 86_400.0)
}

/// Rotation from ITRF to the local geodetic (or, with the geocentric latitude, geocentric) NED
/// frame at latitude `lat_rad`, longitude `lon_rad`: `v_ned = R * v_itrf`.
pub fn ned_from_itrf(lat_rad: f64, lon_rad: f64) -> Rotation3<f64> {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    // Rows: north, east, down unit vectors in ITRF (Vallado 4th ed. §3.4, SEZ/NED).
    Rotation3::from_matrix_unchecked(Matrix3::new(
        -sp * cl,
        -sp * sl,
        cp,
        -sl,
        cl,
        0.0,
        -cp * cl,
        -cp * sl,
        -sp,
    ))
}

/// Field in geocentric spherical components (nT): (B_r, B_θ, B_φ).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spherical {
    b_r: f64,
    b_theta: f64,
    b_phi: f64,
}

/// The IGRF model: coefficient table, truncation degree and precomputed recursion factors.
#[derive(Debug, Clone)]
pub struct Igrf {
    epochs: Vec<f64>,
    g: Vec<[f64; N_TRI]>,
    h: Vec<[f64; N_TRI]>,
    /// Secular variation of the last segment (nT/yr): (c_last − c_prev)/(t_last − t_prev).
    sv_g: [f64; N_TRI],
    sv_h: [f64; N_TRI],
    file_degree: usize,
    degree: usize,
    /// Schmidt recursion: P_n^m = a_nm cosθ P_{n−1}^m − b_nm P_{n−2}^m (n > m).
    rec_a: [f64; N_TRI],
    rec_b: [f64; N_TRI],
    /// Schmidt diagonal: P_n^n = diag[n] sinθ P_{n−1}^{n−1}.
    rec_diag: [f64; MAX_DEGREE + 1],
}

impl Igrf {
    /// IGRF-14 from the embedded official coefficient file, full degree 13.
    pub fn igrf14() -> Igrf {
        // The embedded file is part of the binary and is checked by the tests.
        match Igrf::from_shc_str(IGRF14_SHC) {
            Ok(m) => m,
            Err(e) => unreachable!("embedded IGRF14.shc is invalid: {e}"),
        }
    }

    /// A model from the text of a `.shc` file (see [`shc`]); degree = the file's degree.
    pub fn from_shc_str(text: &str) -> Result<Igrf, IgrfError> {
        Ok(Igrf::from_table(parse_shc(text)?))
    }

    /// A model from a user `.shc` file.
    pub fn from_shc_file(path: &Path) -> Result<Igrf, IgrfError> {
        let text = std::fs::read_to_string(path).map_err(|e| IgrfError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Igrf::from_shc_str(&text)
    }

    /// A model from a parsed table; degree = the table's degree.
    pub fn from_table(table: ShcTable) -> Igrf {
        let k = table.epochs.len();
        let mut sv_g = [0.0; N_TRI];
        let mut sv_h = [0.0; N_TRI];
        if k >= 2 {
            let dt = table.epochs[k - 1] - table.epochs[k - 2];
            for i in 0..N_TRI {
                sv_g[i] = (table.g[k - 1][i] - table.g[k - 2][i]) / dt;
                sv_h[i] = (table.h[k - 1][i] - table.h[k - 2][i]) / dt;
            }
        }
        let mut rec_a = [0.0; N_TRI];
        let mut rec_b = [0.0; N_TRI];
        let mut rec_diag = [0.0; MAX_DEGREE + 1];
        for n in 1..=MAX_DEGREE {
            let nf = n as f64;
            rec_diag[n] = if n == 1 {
                1.0
            } else {
                ((2.0 * nf - 1.0) / (2.0 * nf)).sqrt()
            };
            for m in 0..n {
                let mf = m as f64;
                let den = (nf * nf - mf * mf).sqrt();
                rec_a[tri(n, m)] = (2.0 * nf - 1.0) / den;
                let b2 = (nf - 1.0) * (nf - 1.0) - mf * mf;
                rec_b[tri(n, m)] = if b2 > 0.0 { b2.sqrt() / den } else { 0.0 };
            }
        }
        Igrf {
            epochs: table.epochs,
            g: table.g,
            h: table.h,
            sv_g,
            sv_h,
            file_degree: table.n_max,
            degree: table.n_max,
            rec_a,
            rec_b,
            rec_diag,
        }
    }

    /// The same model truncated at `degree` (1..=the file's degree).
    pub fn with_degree(mut self, degree: usize) -> Result<Igrf, IgrfError> {
        if degree < 1 || degree > self.file_degree {
            return Err(IgrfError::DegreeNotAvailable {
                requested: degree,
                available: self.file_degree,
            });
        }
        self.degree = degree;
        Ok(self)
    }

    /// Truncation degree used by the synthesis.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Highest degree in the coefficient file.
    pub fn file_degree(&self) -> usize {
        self.file_degree
    }

    /// First and last epoch of the table (decimal years): 1900.0 and 2030.0 for IGRF-14.
    pub fn epoch_range(&self) -> (f64, f64) {
        let first = self.epochs.first().copied().unwrap_or(0.0);
        let last = self.epochs.last().copied().unwrap_or(0.0);
        (first, last)
    }

    /// Whether `decimal_year` lies in [`Igrf::epoch_range`] (outside it the documented clamp /
    /// extrapolation applies).
    pub fn is_within_epoch_range(&self, decimal_year: f64) -> bool {
        let (a, b) = self.epoch_range();
        decimal_year >= a && decimal_year <= b
    }

    /// Gauss coefficients at `decimal_year` (nT), into caller-provided arrays.
    pub fn coefficients_at(
        &self,
        decimal_year: f64,
        g_out: &mut [f64; N_TRI],
        h_out: &mut [f64; N_TRI],
    ) {
        let k = self.epochs.len();
        if k == 1 || !decimal_year.is_finite() || decimal_year < self.epochs[0] {
            // Single epoch, before the first epoch, or non-finite: first epoch held constant.
            *g_out = self.g[0];
            *h_out = self.h[0];
            return;
        }
        if decimal_year >= self.epochs[k - 2] {
            // Last segment: main field of the last definitive epoch plus secular variation.
            let dt = decimal_year - self.epochs[k - 2];
            let (g0, h0) = (&self.g[k - 2], &self.h[k - 2]);
            for i in 0..N_TRI {
                g_out[i] = g0[i] + dt * self.sv_g[i];
                h_out[i] = h0[i] + dt * self.sv_h[i];
            }
            return;
        }
        // Interior: linear in decimal year between epochs[i] and epochs[i+1].
        let mut i = 0;
        while decimal_year >= self.epochs[i + 1] {
            i += 1;
        }
        let w = (decimal_year - self.epochs[i]) / (self.epochs[i + 1] - self.epochs[i]);
        let (ga, gb, ha, hb) = (&self.g[i], &self.g[i + 1], &self.h[i], &self.h[i + 1]);
        for j in 0..N_TRI {
            g_out[j] = (1.0 - w) * ga[j] + w * gb[j];
            h_out[j] = (1.0 - w) * ha[j] + w * hb[j];
        }
    }

    /// Core synthesis: geocentric radius `r_m`, colatitude as (cos θ, sin θ ≥ 0), longitude as
    /// (cos φ, sin φ). Returns nT.
    fn synthesise(
        &self,
        decimal_year: f64,
        r_m: f64,
        cos_theta: f64,
        sin_theta: f64,
        cos_phi: f64,
        sin_phi: f64,
    ) -> Spherical {
        let mut g = [0.0; N_TRI];
        let mut h = [0.0; N_TRI];
        self.coefficients_at(decimal_year, &mut g, &mut h);

        let nmax = self.degree;
        let ct = cos_theta;
        let st = sin_theta.max(MIN_SIN_THETA);

        // (a/r)^(n+2), n = 0..=nmax.
        let ar = IGRF_REFERENCE_RADIUS_M / r_m;
        let mut arn = [0.0; MAX_DEGREE + 1];
        let mut p = ar * ar;
        for v in arn.iter_mut().take(nmax + 1) {
            *v = p;
            p *= ar;
        }

        let (mut b_r, mut b_t, mut b_p) = (0.0, 0.0, 0.0);
        // Diagonal P_m^m, dP_m^m/dθ.
        let (mut pmm, mut dpmm) = (1.0, 0.0);
        // cos mφ, sin mφ by rotation.
        let (mut cm, mut sm) = (1.0, 0.0);
        for m in 0..=nmax {
            if m >= 1 {
                let d = self.rec_diag[m];
                let (pn, dpn) = (d * st * pmm, d * (ct * pmm + st * dpmm));
                pmm = pn;
                dpmm = dpn;
                let c2 = cm * cos_phi - sm * sin_phi;
                sm = sm * cos_phi + cm * sin_phi;
                cm = c2;
            }
            // Walk n = m..=nmax along this order.
            let (mut p1, mut dp1) = (pmm, dpmm); // P_n^m at current n
            let (mut p2, mut dp2) = (0.0, 0.0); // P_{n-1}^m
            let (mut sr_c, mut sr_s, mut st_c, mut st_s, mut sp_c, mut sp_s) =
                (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
            for (n, &w) in arn.iter().enumerate().take(nmax + 1).skip(m) {
                if n > m {
                    let k = tri(n, m);
                    let (a, b) = (self.rec_a[k], self.rec_b[k]);
                    let pn = a * ct * p1 - b * p2;
                    let dpn = a * (ct * dp1 - st * p1) - b * dp2;
                    p2 = p1;
                    dp2 = dp1;
                    p1 = pn;
                    dp1 = dpn;
                }
                if n == 0 {
                    continue;
                }
                let k = tri(n, m);
                let (gk, hk) = (g[k], h[k]);
                let (wp, wdp) = (w * p1, w * dp1);
                let np1 = (n + 1) as f64;
                sr_c += np1 * gk * wp;
                sr_s += np1 * hk * wp;
                st_c += gk * wdp;
                st_s += hk * wdp;
                sp_c += gk * wp;
                sp_s += hk * wp;
            }
            b_r += cm * sr_c + sm * sr_s;
            b_t -= cm * st_c + sm * st_s;
            b_p += (m as f64) * (sm * sp_c - cm * sp_s);
        }
        Spherical {
            b_r,
            b_theta: b_t,
            b_phi: b_p / st,
        }
    }

    /// Geocentric NED (T) at geocentric latitude `lat_gc_rad`, longitude `lon_rad` (ITRF) and
    /// geocentric radius `r_m`: N = −B_θ, E = B_φ, D = −B_r.
    pub fn b_ned_geocentric_t(
        &self,
        decimal_year: f64,
        lat_gc_rad: f64,
        lon_rad: f64,
        r_m: f64,
    ) -> Vector3<f64> {
        let (sl, cl) = lat_gc_rad.sin_cos();
        let (sp, cp) = lon_rad.sin_cos();
        // colatitude: cos θ = sin(lat), sin θ = cos(lat).
        let s = self.synthesise(decimal_year, r_m, sl, cl.abs(), cp, sp);
        Vector3::new(-s.b_theta, s.b_phi, -s.b_r) * NT_TO_T
    }

    /// Geodetic NED (T) at geodetic latitude `lat_rad`, longitude `lon_rad` and height `h_m`
    /// above `ellipsoid` (N and E tangent to the ellipsoid, D along its inward normal).
    pub fn b_ned_geodetic_t(
        &self,
        decimal_year: f64,
        lat_rad: f64,
        lon_rad: f64,
        h_m: f64,
        ellipsoid: &Ellipsoid,
    ) -> Vector3<f64> {
        // Geodetic → geocentric, IGRF Fortran `igrf14syn` (exact for the ellipsoid a², b²).
        let (a2, b2) = (ellipsoid.a2_m2, ellipsoid.b2_m2);
        let (ct, st) = lat_rad.sin_cos(); // cos/sin of the geodetic colatitude
        let st = st.abs();
        let one = a2 * st * st;
        let two = b2 * ct * ct;
        let three = one + two;
        let rho = three.sqrt();
        let r = (h_m * (h_m + 2.0 * rho) + (a2 * one + b2 * two) / three).sqrt();
        let cd = (h_m + rho) / r;
        let sd = (a2 - b2) / rho * ct * st / r;
        let ct_gc = ct * cd - st * sd;
        let st_gc = st * cd + ct * sd;
        let (sp, cp) = lon_rad.sin_cos();
        let s = self.synthesise(decimal_year, r, ct_gc, st_gc, cp, sp);
        let (x, y, z) = (-s.b_theta, s.b_phi, -s.b_r);
        // Rotate N, D from the geocentric to the geodetic vertical.
        Vector3::new(x * cd + z * sd, y, z * cd - x * sd) * NT_TO_T
    }

    /// Field in ITRF (ECEF) Cartesian components (T) at `r_itrf_m`. Returns zero for a position
    /// closer than 1 m to the geocentre (documented clamp; the model is singular there).
    pub fn b_itrf_t(&self, decimal_year: f64, r_itrf_m: &Vector3<f64>) -> Vector3<f64> {
        let r = r_itrf_m.norm();
        if r.is_nan() || r < 1.0 {
            return Vector3::zeros();
        }
        let rho = r_itrf_m.x.hypot(r_itrf_m.y);
        let (cl, sl) = if rho > 0.0 {
            (r_itrf_m.x / rho, r_itrf_m.y / rho)
        } else {
            (1.0, 0.0)
        };
        let ct = r_itrf_m.z / r;
        let st = rho / r;
        let s = self.synthesise(decimal_year, r, ct, st, cl, sl);
        // Spherical unit vectors (r̂, θ̂, φ̂) in ITRF.
        let st = st.max(MIN_SIN_THETA);
        let e_r = Vector3::new(st * cl, st * sl, ct);
        let e_t = Vector3::new(ct * cl, ct * sl, -st);
        let e_p = Vector3::new(-sl, cl, 0.0);
        (e_r * s.b_r + e_t * s.b_theta + e_p * s.b_phi) * NT_TO_T
    }

    /// Field in GCRF (ECI) components (T) at `r_gcrf_m`, given the Earth orientation
    /// `r_itrf_gcrf` (`v_itrf = r_itrf_gcrf * v_gcrf`, as `frames::EarthOrientation::r_itrf_gcrf`
    /// returns it).
    pub fn b_gcrf_t(
        &self,
        decimal_year: f64,
        r_gcrf_m: &Vector3<f64>,
        r_itrf_gcrf: &Rotation3<f64>,
    ) -> Vector3<f64> {
        let r_itrf = r_itrf_gcrf * r_gcrf_m;
        r_itrf_gcrf.inverse_transform_vector(&self.b_itrf_t(decimal_year, &r_itrf))
    }

    /// [`Igrf::b_itrf_t`] at an absolute epoch (decimal year by [`decimal_year`]).
    pub fn b_itrf_at(&self, epoch: Epoch, r_itrf_m: &Vector3<f64>) -> Vector3<f64> {
        self.b_itrf_t(decimal_year(epoch), r_itrf_m)
    }

    /// [`Igrf::b_gcrf_t`] at an absolute epoch.
    pub fn b_gcrf_at(
        &self,
        epoch: Epoch,
        r_gcrf_m: &Vector3<f64>,
        r_itrf_gcrf: &Rotation3<f64>,
    ) -> Vector3<f64> {
        self.b_gcrf_t(decimal_year(epoch), r_gcrf_m, r_itrf_gcrf)
    }
}

/// `[environment.magnetic]` configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MagneticFieldConfig {
    /// Synthesis truncation degree, 1..=13 (13: full IGRF-14; NASA 42 allows at most 10).
    pub degree: usize,
    /// A user `.shc` coefficient file replacing the embedded IGRF-14, relative to the config
    /// file's directory (`scenario::magnetic_field`); `None` = embedded IGRF-14.
    pub coefficients_file: Option<String>,
}

impl Default for MagneticFieldConfig {
    fn default() -> Self {
        MagneticFieldConfig {
            // IGRF-14 is published to degree 13 (Alken et al. 2021; IGRF-14 release notes).
            degree: 13,
            coefficients_file: None,
        }
    }
}

impl MagneticFieldConfig {
    /// Check the values that can be checked without reading files; errors are
    /// (key path relative to this section, message).
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        if !(1..=MAX_DEGREE).contains(&self.degree) {
            errs.push((
                "degree".to_string(),
                format!("must be in 1..={MAX_DEGREE}, got {}", self.degree),
            ));
        }
        if matches!(&self.coefficients_file, Some(p) if p.trim().is_empty()) {
            errs.push((
                "coefficients_file".to_string(),
                "must not be empty (omit the key to use the embedded IGRF-14)".to_string(),
            ));
        }
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }

    /// Build the model (reads the user file if one is configured).
    pub fn build(&self) -> Result<Igrf, IgrfError> {
        let model = match &self.coefficients_file {
            Some(p) => Igrf::from_shc_file(Path::new(p))?,
            None => Igrf::igrf14(),
        };
        model.with_degree(self.degree)
    }
}
