//! Earth gravity: point mass, J2-only, and spherical harmonics (EGM2008 to degree/order 70).
//!
//! Everything here works in the Earth-fixed frame (ITRF): the caller rotates the position in and
//! the acceleration out (`dynamics::orbit` does this in every integrator stage).
//!
//! The harmonic synthesis is Cunningham's recursion of the solid harmonics V_nm, W_nm in Cartesian
//! coordinates (Cunningham 1970; Montenbruck & Gill, *Satellite Orbits*, 2000, §3.2.4 eq. 3.29-3.31
//! for V/W and §3.2.5 eq. 3.33 for the acceleration), written for fully normalised quantities
//! V̄_nm = N_nm V_nm with N_nm = sqrt((2-δ_m0)(2n+1)(n-m)!/(n+m)!). The normalised recursion has the
//! coefficients of the standard normalised Legendre recursion (no factorials, no overflow; stable
//! far beyond degree 70), and being Cartesian it has no singularity at the poles. The coefficient
//! file is an ICGEM `.gfc` (fully normalised, 4π geodetic, no Condon-Shortley phase).
//!
//! [`GravityField`] evaluation is allocation-free and takes `&self`: the recursion factors and
//! the weights are tabulated once at construction, and the harmonics are consumed as they are
//! generated (nothing is stored per call).

use nalgebra::Vector3;
use std::io::Read;
use std::path::Path;

/// The vendored EGM2008 file, truncated to degree/order 70 (see `data/README.md`).
const EGM2008_70_GFC_GZ: &[u8] = include_bytes!("../../data/gravity/EGM2008_70x70.gfc.gz");

/// Errors from reading a coefficient file or building a field.
#[derive(Debug, thiserror::Error)]
pub enum GravityError {
    #[error("gravity file {source_name}: {message}")]
    Read {
        source_name: String,
        message: String,
    },
    #[error("gravity file {source_name}, line {line}: {message}")]
    Parse {
        source_name: String,
        line: usize,
        message: String,
    },
    #[error(
        "gravity file {source_name}: coefficient ({n},{m}) is missing although the file has degree {max_degree}: the file is truncated or incomplete"
    )]
    Missing {
        source_name: String,
        n: usize,
        m: usize,
        max_degree: usize,
    },
    #[error(
        "gravity field degree {degree} order {order} requested but the coefficient file {source_name} only goes to degree {file_degree}"
    )]
    BeyondFile {
        source_name: String,
        degree: usize,
        order: usize,
        file_degree: usize,
    },
    #[error("gravity field: order {order} exceeds degree {degree}")]
    OrderAboveDegree { degree: usize, order: usize },
}

/// Fully normalised Stokes coefficients C̄_nm, S̄_nm from an ICGEM `.gfc` file.
#[derive(Debug, Clone)]
pub struct GravityCoefficients {
    /// GM of the model (file header `earth_gravity_constant`), m³/s².
    pub gm_m3s2: f64,
    /// Reference radius (file header `radius`), m.
    pub radius_m: f64,
    /// Highest degree present in the data rows (not the header's `max_degree`, which may describe
    /// the untruncated model).
    pub max_degree: usize,
    /// Where the coefficients came from (file name), for error messages.
    pub source_name: String,
    c: Vec<f64>,
    s: Vec<f64>,
}

#[inline]
fn tri(n: usize, m: usize) -> usize {
    n * (n + 1) / 2 + m
}

impl GravityCoefficients {
    /// The vendored EGM2008 coefficients (degree/order 70, tide-free, from satkit 0.24.2).
    pub fn egm2008_70() -> Result<Self, GravityError> {
        Self::from_gfc_gz_bytes(
            EGM2008_70_GFC_GZ,
            "data/gravity/EGM2008_70x70.gfc.gz (embedded)",
        )
    }

    /// Reads a `.gfc` or `.gfc.gz` file (decided by the `.gz` extension).
    pub fn from_path(path: &Path) -> Result<Self, GravityError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| GravityError::Read {
            source_name: name.clone(),
            message: e.to_string(),
        })?;
        if path.extension().is_some_and(|e| e == "gz") {
            Self::from_gfc_gz_bytes(&bytes, &name)
        } else {
            let text = String::from_utf8(bytes).map_err(|e| GravityError::Read {
                source_name: name.clone(),
                message: format!("not UTF-8 text: {e}"),
            })?;
            Self::from_gfc_str(&text, &name)
        }
    }

    /// Inflates a gzip'd `.gfc` and parses it. A truncated gzip stream is an error.
    pub fn from_gfc_gz_bytes(bytes: &[u8], source_name: &str) -> Result<Self, GravityError> {
        let mut text = String::new();
        flate2::read::GzDecoder::new(bytes)
            .read_to_string(&mut text)
            .map_err(|e| GravityError::Read {
                source_name: source_name.to_string(),
                message: format!("cannot inflate gzip data (truncated or corrupt file?): {e}"),
            })?;
        Self::from_gfc_str(&text, source_name)
    }

    /// Parses ICGEM `.gfc` text: header keys `earth_gravity_constant`, `radius`, `norm`, then
    /// `end_of_head`, then `gfc n m C S [sigmaC sigmaS]` rows (Fortran `d` exponents accepted).
    /// Every (n, m) with 2 ≤ n ≤ max degree present must be there, else the file is reported as
    /// truncated.
    pub fn from_gfc_str(text: &str, source_name: &str) -> Result<Self, GravityError> {
        let perr = |line: usize, message: String| GravityError::Parse {
            source_name: source_name.to_string(),
            line,
            message,
        };
        let mut gm = None;
        let mut radius = None;
        let mut in_header = true;
        let mut rows: Vec<(usize, usize, f64, f64, usize)> = Vec::new();
        // Every row must have the field count of the first one (with or without sigmas): a row
        // cut short by a truncated file otherwise parses with a truncated number.
        let mut row_fields: Option<usize> = None;
        let num = |tok: &str, line: usize, what: &str| -> Result<f64, GravityError> {
            tok.replace(['d', 'D'], "e")
                .parse::<f64>()
                .map_err(|_| perr(line, format!("{what} `{tok}` is not a number")))
        };
        for (i, raw) in text.lines().enumerate() {
            let line_no = i + 1;
            let mut tok = raw.split_whitespace();
            let Some(key) = tok.next() else { continue };
            if in_header {
                match key {
                    "earth_gravity_constant" => {
                        let v = tok.next().ok_or_else(|| perr(line_no, "no value".into()))?;
                        gm = Some(num(v, line_no, "earth_gravity_constant")?);
                    }
                    "radius" => {
                        let v = tok.next().ok_or_else(|| perr(line_no, "no value".into()))?;
                        radius = Some(num(v, line_no, "radius")?);
                    }
                    "norm" => {
                        let v = tok.next().unwrap_or("");
                        if v != "fully_normalized" {
                            return Err(perr(
                                line_no,
                                format!("norm `{v}` not supported (need fully_normalized)"),
                            ));
                        }
                    }
                    "end_of_head" => in_header = false,
                    _ => {}
                }
                continue;
            }
            match key {
                "gfc" => {
                    let f: Vec<&str> = tok.collect();
                    let want = *row_fields.get_or_insert(f.len());
                    if f.len() != want {
                        return Err(perr(
                            line_no,
                            format!(
                                "gfc row has {} fields where the rows before it have {want} (truncated line?)",
                                f.len()
                            ),
                        ));
                    }
                    if f.len() < 4 {
                        return Err(perr(
                            line_no,
                            format!(
                                "a gfc row needs n m C S, found {} fields (truncated line?)",
                                f.len()
                            ),
                        ));
                    }
                    let n: usize = f[0].parse().map_err(|_| {
                        perr(line_no, format!("degree `{}` is not an integer", f[0]))
                    })?;
                    let m: usize = f[1].parse().map_err(|_| {
                        perr(line_no, format!("order `{}` is not an integer", f[1]))
                    })?;
                    if m > n {
                        return Err(perr(line_no, format!("order {m} > degree {n}")));
                    }
                    if n > 5000 {
                        return Err(perr(line_no, format!("degree {n} implausibly large")));
                    }
                    let c = num(f[2], line_no, "C")?;
                    let s = num(f[3], line_no, "S")?;
                    if !c.is_finite() || !s.is_finite() {
                        return Err(perr(line_no, "non-finite coefficient".into()));
                    }
                    // Fully normalised coefficients are bounded by C00 = 1 (the rest are
                    // ≲ 1e-3): a larger one is a corrupted row.
                    if c.abs() > 1.0 || s.abs() > 1.0 {
                        return Err(perr(
                            line_no,
                            format!("coefficient of degree {n} order {m} exceeds 1 in magnitude (C {c}, S {s})"),
                        ));
                    }
                    rows.push((n, m, c, s, line_no));
                }
                "gfct" | "trnd" | "asin" | "acos" => {
                    return Err(perr(
                        line_no,
                        format!("time-variable `{key}` rows are not supported"),
                    ));
                }
                _ => return Err(perr(line_no, format!("unknown row key `{key}`"))),
            }
        }
        if in_header {
            return Err(GravityError::Read {
                source_name: source_name.to_string(),
                message: "no `end_of_head` line (truncated or not an ICGEM file)".into(),
            });
        }
        let gm_m3s2 = gm.ok_or_else(|| GravityError::Read {
            source_name: source_name.to_string(),
            message: "header has no earth_gravity_constant".into(),
        })?;
        let radius_m = radius.ok_or_else(|| GravityError::Read {
            source_name: source_name.to_string(),
            message: "header has no radius".into(),
        })?;
        for (key, v) in [("earth_gravity_constant", gm_m3s2), ("radius", radius_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(GravityError::Read {
                    source_name: source_name.to_string(),
                    message: format!("header {key} must be finite and > 0, got {v}"),
                });
            }
        }
        let max_degree = rows.iter().map(|r| r.0).max().unwrap_or(0);
        let size = tri(max_degree, max_degree) + 1;
        let mut c = vec![0.0; size];
        let mut s = vec![0.0; size];
        let mut seen = vec![0usize; size]; // line of the row, 0 = not seen
        for &(n, m, cv, sv, line) in &rows {
            let k = tri(n, m);
            if seen[k] != 0 {
                return Err(perr(
                    line,
                    format!(
                        "a second gfc row for degree {n} order {m} (the first is at line {})",
                        seen[k]
                    ),
                ));
            }
            c[k] = cv;
            s[k] = sv;
            seen[k] = line;
        }
        for n in 2..=max_degree {
            for m in 0..=n {
                if seen[tri(n, m)] == 0 {
                    return Err(GravityError::Missing {
                        source_name: source_name.to_string(),
                        n,
                        m,
                        max_degree,
                    });
                }
            }
        }
        Ok(Self {
            gm_m3s2,
            radius_m,
            max_degree,
            source_name: source_name.to_string(),
            c,
            s,
        })
    }

    /// C̄_nm (0 outside the file).
    pub fn c(&self, n: usize, m: usize) -> f64 {
        if n > self.max_degree || m > n {
            0.0
        } else {
            self.c[tri(n, m)]
        }
    }

    /// S̄_nm (0 outside the file).
    pub fn s(&self, n: usize, m: usize) -> f64 {
        if n > self.max_degree || m > n {
            0.0
        } else {
            self.s[tri(n, m)]
        }
    }

    /// J2 = −√5 C̄20 (unnormalised zonal coefficient).
    pub fn j2(&self) -> f64 {
        -5f64.sqrt() * self.c(2, 0)
    }
}

/// Which gravity model a [`GravityField`] evaluates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GravityKind {
    /// −μ r / r³ only.
    PointMass,
    /// Point mass plus the J2 zonal term (Vallado 4th ed. eq. 8-30 / Montenbruck & Gill eq. 3.33 n=2,m=0).
    J2,
    /// Point mass plus harmonics 2 ≤ n ≤ degree, m ≤ min(n, order).
    Harmonics { degree: usize, order: usize },
}

/// An evaluable Earth gravity field (ITRF in, ITRF out), allocation-free after construction.
#[derive(Debug, Clone)]
pub struct GravityField {
    kind: GravityKind,
    gm: f64,
    radius: f64,
    j2: f64,
    degree: usize,
    /// Column offsets (columns k = 0..=order+1, rows N = k..=degree+1) into the tables below.
    col_off: Vec<usize>,
    /// Recursion factors per (N, k): a_Nk, b_Nk (N ≥ k+2), sectoral factor at (k, k).
    rec: Vec<[f64; 2]>,
    /// Per solid harmonic V̄_Nk, W̄_Nk: the constant weights with which it enters (ẍ, ÿ, z̈) of
    /// M&G eq. 3.33, gathered over the (n, m) = (N−1, k∓1), (N−1, k) terms that use it:
    /// `[x·V̄, x·W̄, y·V̄, y·W̄, z·V̄, z·W̄]` (zero for N < 3).
    weights: Vec<[f64; 6]>,
}

impl GravityField {
    /// Point-mass field.
    pub fn point_mass(gm_m3s2: f64) -> Self {
        Self::bare(GravityKind::PointMass, gm_m3s2, 1.0, 0.0)
    }

    /// Point mass + J2 with the given GM, reference radius and (unnormalised) J2.
    pub fn j2(gm_m3s2: f64, radius_m: f64, j2: f64) -> Self {
        Self::bare(GravityKind::J2, gm_m3s2, radius_m, j2)
    }

    fn bare(kind: GravityKind, gm: f64, radius: f64, j2: f64) -> Self {
        Self {
            kind,
            gm,
            radius,
            j2,
            degree: 0,
            col_off: Vec::new(),
            rec: Vec::new(),
            weights: Vec::new(),
        }
    }

    /// Builds the field of `kind` from a coefficient set (GM and radius taken from the file).
    pub fn from_coefficients(
        coeffs: &GravityCoefficients,
        kind: GravityKind,
    ) -> Result<Self, GravityError> {
        match kind {
            GravityKind::PointMass => Ok(Self::point_mass(coeffs.gm_m3s2)),
            GravityKind::J2 => {
                if coeffs.max_degree < 2 {
                    return Err(GravityError::BeyondFile {
                        source_name: coeffs.source_name.clone(),
                        degree: 2,
                        order: 0,
                        file_degree: coeffs.max_degree,
                    });
                }
                Ok(Self::j2(coeffs.gm_m3s2, coeffs.radius_m, coeffs.j2()))
            }
            GravityKind::Harmonics { degree, order } => Self::harmonics(coeffs, degree, order),
        }
    }

    fn harmonics(
        coeffs: &GravityCoefficients,
        degree: usize,
        order: usize,
    ) -> Result<Self, GravityError> {
        if order > degree {
            return Err(GravityError::OrderAboveDegree { degree, order });
        }
        if degree > coeffs.max_degree {
            return Err(GravityError::BeyondFile {
                source_name: coeffs.source_name.clone(),
                degree,
                order,
                file_degree: coeffs.max_degree,
            });
        }
        let nmax = degree + 1; // V/W needed to degree+1
        let mmax = (order + 1).min(nmax);
        let mut col_off = Vec::with_capacity(mmax + 2);
        let mut off = 0;
        for k in 0..=mmax {
            col_off.push(off);
            off += nmax + 1 - k;
        }
        col_off.push(off);
        let size = off;
        let mut rec = vec![[0.0; 2]; size];
        for (k, &col) in col_off.iter().enumerate().take(mmax + 1) {
            for n in k..=nmax {
                let i = col + (n - k);
                let (nf, mf) = (n as f64, k as f64);
                if n == k {
                    // sectoral factor (2m−1)·N_mm/N_{m−1,m−1}
                    rec[i][0] = match k {
                        0 => 1.0,
                        1 => 3f64.sqrt(),
                        _ => ((2.0 * mf + 1.0) / (2.0 * mf)).sqrt(),
                    };
                } else {
                    rec[i][0] =
                        ((2.0 * nf - 1.0) * (2.0 * nf + 1.0) / ((nf - mf) * (nf + mf))).sqrt();
                    if n >= k + 2 {
                        rec[i][1] = ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0)
                            / ((2.0 * nf - 3.0) * (nf + mf) * (nf - mf)))
                            .sqrt();
                    }
                }
            }
        }
        // Gather the weights of M&G eq. 3.33 (normalised) onto the harmonics they multiply.
        let mut weights = vec![[0.0; 6]; size];
        let at = |big_n: usize, k: usize| col_off[k] + (big_n - k);
        for n in 2..=degree {
            for m in 0..=n.min(order) {
                let (nf, mf) = (n as f64, m as f64);
                let (c, sn) = (coeffs.c(n, m), coeffs.s(n, m));
                let q = (2.0 * nf + 1.0) / (2.0 * nf + 3.0);
                if m == 0 {
                    // ẍ = −C_n0 V_{n+1,1}, ÿ = −C_n0 W_{n+1,1}: factor N_n0/N_{n+1,1}
                    let fa = ((2.0 * nf + 1.0) * (nf + 1.0) * (nf + 2.0)
                        / (2.0 * (2.0 * nf + 3.0)))
                        .sqrt();
                    let w = &mut weights[at(n + 1, 1)];
                    w[0] -= fa * c;
                    w[3] -= fa * c;
                } else {
                    let k2 = if m == 1 { 2.0 } else { 1.0 };
                    let fa = 0.5 * (q * (nf + mf + 1.0) * (nf + mf + 2.0)).sqrt();
                    let fb = 0.5 * (k2 * q * (nf - mf + 1.0) * (nf - mf + 2.0)).sqrt();
                    // ½[−(C V + S W) + …] on V̄_{n+1,m+1}; ½[−(C W − S V) + …] for ÿ
                    let w = &mut weights[at(n + 1, m + 1)];
                    w[0] -= fa * c;
                    w[1] -= fa * sn;
                    w[2] += fa * sn;
                    w[3] -= fa * c;
                    // ½ (n−m+2)!/(n−m)! (C V + S W) on V̄_{n+1,m−1}; ½(…)(−C W + S V) for ÿ
                    let w = &mut weights[at(n + 1, m - 1)];
                    w[0] += fb * c;
                    w[1] += fb * sn;
                    w[2] += fb * sn;
                    w[3] -= fb * c;
                }
                // z̈ = (n−m+1)(−C V_{n+1,m} − S W_{n+1,m})
                let fz = (q * (nf + mf + 1.0) * (nf - mf + 1.0)).sqrt();
                let w = &mut weights[at(n + 1, m)];
                w[4] -= fz * c;
                w[5] -= fz * sn;
            }
        }
        Ok(Self {
            kind: GravityKind::Harmonics { degree, order },
            gm: coeffs.gm_m3s2,
            radius: coeffs.radius_m,
            j2: coeffs.j2(),
            degree,
            col_off,
            rec,
            weights,
        })
    }

    /// The model this field evaluates.
    pub fn kind(&self) -> GravityKind {
        self.kind
    }

    /// GM used by this field, m³/s².
    pub fn gm_m3s2(&self) -> f64 {
        self.gm
    }

    /// Reference radius, m.
    pub fn radius_m(&self) -> f64 {
        self.radius
    }

    /// Gravitational acceleration (central term included) at `r_itrf_m`, in ITRF, m/s².
    pub fn accel_itrf_mps2(&self, r_itrf_m: &Vector3<f64>) -> Vector3<f64> {
        let r2 = r_itrf_m.norm_squared();
        let r = r2.sqrt();
        // Central term (eq. 3 of the paper; M&G eq. 3.33 with n = m = 0), added separately so the
        // small harmonic sum is not rounded against it.
        let central = -self.gm / (r2 * r) * r_itrf_m;
        match self.kind {
            GravityKind::PointMass => central,
            GravityKind::J2 => central + self.j2_term(r_itrf_m, r2),
            GravityKind::Harmonics { .. } => central + self.harmonic_sum(r_itrf_m, r2),
        }
    }

    /// J2 perturbing acceleration (Vallado 4th ed. eq. 8-30 in Cartesian form).
    fn j2_term(&self, p: &Vector3<f64>, r2: f64) -> Vector3<f64> {
        let r = r2.sqrt();
        let zr2 = p.z * p.z / r2;
        let k = -1.5 * self.j2 * self.gm * self.radius * self.radius / (r2 * r2 * r);
        Vector3::new(
            k * p.x * (1.0 - 5.0 * zr2),
            k * p.y * (1.0 - 5.0 * zr2),
            k * p.z * (3.0 - 5.0 * zr2),
        )
    }

    /// Σ_{n≥2} of M&G eq. 3.33 in normalised form, in one pass: each column k of the
    /// Cunningham recursion (eq. 3.29-3.31) is generated down in degree and every harmonic is
    /// multiplied by its gathered weights as soon as it exists (nothing is stored).
    fn harmonic_sum(&self, p: &Vector3<f64>, r2: f64) -> Vector3<f64> {
        let rr = self.radius;
        let rho = rr / r2;
        let (x0, y0, z0) = (p.x * rho, p.y * rho, p.z * rho);
        let rho2 = rr * rho; // R²/r²
        let nmax = self.degree + 1;
        let mmax = self.col_off.len() - 2;
        // V̄00 = R/r, W̄00 = 0
        let mut vmm = rr / r2.sqrt();
        let mut wmm = 0.0;
        let (mut ax, mut ay, mut az) = (0.0, 0.0, 0.0);
        for (k, &off) in self.col_off.iter().enumerate().take(mmax + 1) {
            let len = nmax + 1 - k;
            let rec = &self.rec[off..off + len];
            let wt = &self.weights[off..off + len];
            if k > 0 {
                let s = rec[0][0];
                let (vp, wp) = (vmm, wmm);
                vmm = s * (x0 * vp - y0 * wp);
                wmm = s * (x0 * wp + y0 * vp);
            }
            // Rows N = k, k+1, …; V̄ and W̄ share the recursion, so they are carried as lanes
            // [V̄, W̄] (row N−1 in `p1`, N−2 in `p2`) with lane-wise sums, which the compiler
            // can pack into SIMD registers.
            let mut sx = [0.0f64; 2];
            let mut sy = [0.0f64; 2];
            let mut sz = [0.0f64; 2];
            let mut p2 = [0.0f64; 2];
            let mut p1 = [vmm, wmm];
            let t = &wt[0];
            for l in 0..2 {
                sx[l] += t[l] * p1[l];
                sy[l] += t[2 + l] * p1[l];
                sz[l] += t[4 + l] * p1[l];
            }
            for (r, t) in rec[1..].iter().zip(&wt[1..]) {
                let (az, brho) = (r[0] * z0, r[1] * rho2);
                let mut p = [0.0f64; 2];
                for l in 0..2 {
                    p[l] = az * p1[l] - brho * p2[l];
                    sx[l] += t[l] * p[l];
                    sy[l] += t[2 + l] * p[l];
                    sz[l] += t[4 + l] * p[l];
                }
                p2 = p1;
                p1 = p;
            }
            ax += sx[0] + sx[1];
            ay += sy[0] + sy[1];
            az += sz[0] + sz[1];
        }
        let k = self.gm / (rr * rr);
        Vector3::new(k * ax, k * ay, k * az)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_file_parses_to_degree_70() {
        let c = GravityCoefficients::egm2008_70().unwrap();
        assert_eq!(c.max_degree, 70);
        assert_eq!(c.gm_m3s2, 3.986004415e14);
        assert_eq!(c.radius_m, 6378136.3);
        assert_eq!(c.c(2, 0), -0.484165143790815e-03);
        assert_eq!(c.s(70, 70), -0.140484139457899e-09);
    }

    #[test]
    fn degree_2_order_0_equals_j2() {
        let c = GravityCoefficients::egm2008_70().unwrap();
        let sh = GravityField::from_coefficients(
            &c,
            GravityKind::Harmonics {
                degree: 2,
                order: 0,
            },
        )
        .unwrap();
        let j2 = GravityField::from_coefficients(&c, GravityKind::J2).unwrap();
        for r in [
            Vector3::new(6.9e6, 1.0e5, -2.0e5),
            Vector3::new(1.0e6, -3.0e6, 6.0e6),
            Vector3::new(0.0, 0.0, 7.0e6),
        ] {
            let d = sh.accel_itrf_mps2(&r) - j2.accel_itrf_mps2(&r);
            assert!(d.norm() < 1e-14, "{d:?}");
        }
    }
}
