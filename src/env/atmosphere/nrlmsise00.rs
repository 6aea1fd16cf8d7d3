//! NRLMSISE-00 (Picone, Hedin, Drob & Aikin 2002, JGR 107(A12) 1468), ported in double
//! precision from NRL's public-domain Fortran (`msise00_sub.f`) and Brodowski's C release
//! (20151122), the model's reference implementations.
//!
//! The port follows the C release statement for statement: its outputs agree with the C code to
//! about 1e-12 relative (`tests/atmosphere_msis.rs`). The model's internal units are kept (km,
//! degrees, hours, cgs); [`MsisOutput`] converts to SI at the end.
//!
//! Differences from the C code, all outside its normal operation:
//! - No hidden global state: what the C keeps in file-static variables between its subroutines
//!   (Legendre polynomials, 3-h ap functions, the mesosphere temperature nodes…) lives in a
//!   per-call scratch value on the stack, updated in the same order. Every call is independent,
//!   deterministic, allocation-free and thread-safe.
//! - The C/Fortran clamp `p[24] >= 1e-4` in the storm-time ap function writes into the
//!   coefficient table; here the clamp is applied to a local copy (same result).
//! - With switch 15 off below 72.5 km the C divides by a stale or zero N2 mixed density (NaN);
//!   here the mixed density at 72.5 km is always computed, so the output stays finite.
//! - At exactly 32.5 km the C leaves the troposphere temperature nodes unset (it computes them
//!   for `alt < 32.5` but uses them for `alt <= 32.5`), so its result there depends on the
//!   previous call; here they are computed for `alt <= 32.5`, as NRL's corrected Fortran does.
//! - The C accepts a longitude ≤ −1000 as "no longitude effects"; here inputs are validated
//!   (see [`MsisInput::validate`]) and bad ones are an [`MsisError`], never a NaN or a panic.

use super::coefficients::{PAVGM, PD, PDL, PDM, PMA, PS, PT, PTL, PTM};
use super::MsisError;

/// Lowest altitude of the model's domain, km.
pub const MSIS_MIN_ALT_KM: f64 = 0.0;
/// Highest altitude accepted, km (the model is documented "from the surface to the lower
/// exosphere"; above 1000 km its fit data run out).
pub const MSIS_MAX_ALT_KM: f64 = 1000.0;

/// Atomic mass unit as the model writes it, g (gtd7: `1.66E-24`).
const AMU_G: f64 = 1.66e-24;
/// Gas constant in the model's units (`RGAS = 831.4`).
const RGAS: f64 = 831.4;
/// Degrees to radians, rounded as in the model (`DGTR = 1.74533E-2`).
const DGTR: f64 = 1.74533e-2;
/// Day-of-year to radians, rounded as in the model (`DR = 1.72142E-2`).
const DR: f64 = 1.72142e-2;
/// Hours of local time to radians (`HR = 0.2618`).
const HR: f64 = 0.2618;
/// UT seconds to radians (`SR = 7.2722E-5`).
const SR: f64 = 7.2722e-5;

/// The 23 model switches (NRLMSISE-00 `TSELEC`), numbered 1..=23 as in the model's
/// documentation: 1 F10.7 effect on mean, 2 time independent, 3 symmetrical annual,
/// 4 symmetrical semiannual, 5 asymmetrical annual, 6 asymmetrical semiannual, 7 diurnal,
/// 8 semidiurnal, 9 daily Ap, 10 all UT/longitude effects, 11 longitudinal, 12 UT and mixed
/// UT/longitude, 13 mixed Ap/UT/longitude, 14 terdiurnal, 15 departures from diffusive
/// equilibrium, 16 all TINF var, 17 all TLB var, 18 all TN1 var, 19 all S var, 20 all TN2 var,
/// 21 all NLB var, 22 all TN3 var, 23 turbo scale height var.
///
/// Values: 0 off, 1 on, 2 main effect off but cross terms on. Switch 9 may also be −1: use the
/// 7-element ap history ([`MsisInput::ap`]) instead of the daily Ap (storm-time model).
/// (The C release's `switches[0]`, its output-unit flag, is not a switch here: outputs are SI.)
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Switches {
    /// Index 0 unused, 1..=23 the switches.
    values: [i8; 24],
}

impl Default for Switches {
    fn default() -> Self {
        Self::all_on()
    }
}

impl Switches {
    /// Every switch 1 (the standard model with daily Ap).
    pub const fn all_on() -> Self {
        let mut values = [1_i8; 24];
        values[0] = 0;
        Self { values }
    }

    /// Every switch 1 except switch 9 = −1: the storm-time model using the 7-element ap array.
    pub const fn storm() -> Self {
        let mut s = Self::all_on();
        s.values[9] = -1;
        s
    }

    /// Switches from their 23 values (switch 1 first).
    pub fn new(values: [i8; 23]) -> Result<Self, MsisError> {
        let mut s = Self::all_on();
        for (i, v) in values.into_iter().enumerate() {
            s = s.with(i + 1, v)?;
        }
        Ok(s)
    }

    /// This set with switch `index` (1..=23) set to `value`.
    pub fn with(mut self, index: usize, value: i8) -> Result<Self, MsisError> {
        let ok_value = if index == 9 {
            (-1..=1).contains(&value)
        } else {
            (0..=2).contains(&value)
        };
        if !(1..=23).contains(&index) || !ok_value {
            return Err(MsisError::InvalidSwitch { index, value });
        }
        self.values[index] = value;
        Ok(self)
    }

    /// Value of switch `index` (1..=23); 0 for any other index.
    pub fn get(&self, index: usize) -> i8 {
        if (1..=23).contains(&index) {
            self.values[index]
        } else {
            0
        }
    }

    /// True when switch 9 selects the 7-element ap array.
    pub fn uses_ap_array(&self) -> bool {
        self.values[9] == -1
    }

    /// Main-term (`sw`) and cross-term (`swc`) factors (C release `tselec`).
    fn factors(&self) -> ([f64; 24], [f64; 24]) {
        let mut sw = [0.0; 24];
        let mut swc = [0.0; 24];
        for i in 1..24 {
            let v = self.values[i];
            if i == 9 {
                sw[i] = f64::from(v);
                swc[i] = f64::from(v);
            } else {
                sw[i] = if v == 1 { 1.0 } else { 0.0 };
                swc[i] = if v > 0 { 1.0 } else { 0.0 };
            }
        }
        (sw, swc)
    }
}

/// The model's inputs, in its own units. Every input is explicit; in particular the local solar
/// time is independent of `ut_s` and `lon_deg` (the classic test cases need that). Callers
/// decide it: the mean local time [`super::mean_local_solar_time_h`] (the model documentation's
/// `STL = SEC/3600 + GLONG/15`), or the apparent one from the Sun position
/// ([`super::apparent_local_solar_time_h`], Orekit's default).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MsisInput {
    /// Day of year, 1..=366 (the model ignores the year).
    pub doy: u16,
    /// Universal time, seconds of the day, 0 ≤ ut_s < 86401.
    pub ut_s: f64,
    /// Geodetic altitude, km, 0..=1000.
    pub alt_km: f64,
    /// Geodetic latitude, degrees, −90..=90.
    pub lat_deg: f64,
    /// Geodetic longitude, degrees east, −360..=360.
    pub lon_deg: f64,
    /// Local solar time, hours (|lst_h| ≤ 48). Not wrapped by the model, which is 24-h periodic
    /// only up to its rounded constant `HR = 0.2618` (a 1.5e-5 rad phase per 24 h): adding 24 h
    /// changes the density by up to a few 1e-6 relative.
    pub lst_h: f64,
    /// 81-day average of the observed F10.7 flux, centred on the day, sfu (10⁻²² W m⁻² Hz⁻¹).
    pub f107a_sfu: f64,
    /// Observed daily F10.7 flux of the previous day, sfu.
    pub f107_sfu: f64,
    /// Magnetic activity: `ap[0]` is the daily Ap (the only value used unless switch 9 = −1);
    /// with switch 9 = −1 the whole array: 3-h ap now, −3 h, −6 h, −9 h, the mean of the eight
    /// 3-h values from −12 to −33 h and the mean of those from −36 to −57 h.
    pub ap: [f64; 7],
}

impl MsisInput {
    /// Check every input against the model's domain. Bad input is an error, never a NaN.
    pub fn validate(&self) -> Result<(), MsisError> {
        fn check(name: &'static str, v: f64, lo: f64, hi: f64) -> Result<(), MsisError> {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(MsisError::InputOutOfRange {
                    name,
                    value: v,
                    min: lo,
                    max: hi,
                })
            }
        }
        if !(1..=366).contains(&self.doy) {
            return Err(MsisError::InputOutOfRange {
                name: "doy",
                value: f64::from(self.doy),
                min: 1.0,
                max: 366.0,
            });
        }
        if !(self.alt_km.is_finite()
            && self.alt_km >= MSIS_MIN_ALT_KM
            && self.alt_km <= MSIS_MAX_ALT_KM)
        {
            return Err(MsisError::AltitudeOutOfRange {
                alt_km: self.alt_km,
            });
        }
        if !(self.ut_s.is_finite() && self.ut_s >= 0.0 && self.ut_s < 86_401.0) {
            return Err(MsisError::InputOutOfRange {
                name: "ut_s",
                value: self.ut_s,
                min: 0.0,
                max: 86_401.0,
            });
        }
        // the geodetic rule every model shares (env::domain)
        let (la, lo) = (
            crate::env::domain::LAT_RANGE_DEG,
            crate::env::domain::LON_RANGE_DEG,
        );
        check("lat_deg", self.lat_deg, la.0, la.1)?;
        check("lon_deg", self.lon_deg, lo.0, lo.1)?;
        check("lst_h", self.lst_h, -48.0, 48.0)?;
        // Solar flux: physical values are ~60-400 sfu; the fit's terms stay finite well beyond.
        check("f107a_sfu", self.f107a_sfu, 0.0, 1000.0)?;
        check("f107_sfu", self.f107_sfu, 0.0, 1000.0)?;
        // ap is defined on 0..=400.
        for a in self.ap {
            check("ap", a, 0.0, 400.0)?;
        }
        Ok(())
    }
}

/// NRLMSISE-00 output, SI.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MsisOutput {
    /// He number density, m⁻³.
    pub n_he_m3: f64,
    /// O number density, m⁻³ (zero below 72.5 km).
    pub n_o_m3: f64,
    /// N2 number density, m⁻³.
    pub n_n2_m3: f64,
    /// O2 number density, m⁻³.
    pub n_o2_m3: f64,
    /// Ar number density, m⁻³.
    pub n_ar_m3: f64,
    /// H number density, m⁻³ (zero below 72.5 km).
    pub n_h_m3: f64,
    /// N number density, m⁻³ (zero below 72.5 km).
    pub n_n_m3: f64,
    /// "Anomalous oxygen" (hot O, O⁺) number density, m⁻³.
    pub n_anom_o_m3: f64,
    /// Total mass density, kg m⁻³: from [`gtd7`] the sum over He, O, N2, O2, Ar, H, N; from
    /// [`gtd7d`] the effective total for drag, which adds anomalous oxygen.
    pub rho_kgm3: f64,
    /// Exospheric temperature, K.
    pub t_exo_k: f64,
    /// Temperature at altitude, K.
    pub t_alt_k: f64,
}

impl MsisOutput {
    /// Number densities in the model's output order D(1..9) (He, O, N2, O2, Ar, mass density,
    /// H, N, anomalous O) — index 5 is `rho_kgm3`.
    pub fn d_si(&self) -> [f64; 9] {
        [
            self.n_he_m3,
            self.n_o_m3,
            self.n_n2_m3,
            self.n_o2_m3,
            self.n_ar_m3,
            self.rho_kgm3,
            self.n_h_m3,
            self.n_n_m3,
            self.n_anom_o_m3,
        ]
    }

    fn from_cgs(d: &[f64; 9], t: &[f64; 2], rho_gcm3: f64) -> Self {
        const CM3_TO_M3: f64 = 1.0e6; // n [m⁻³] = 1e6 n [cm⁻³]
        Self {
            n_he_m3: d[0] * CM3_TO_M3,
            n_o_m3: d[1] * CM3_TO_M3,
            n_n2_m3: d[2] * CM3_TO_M3,
            n_o2_m3: d[3] * CM3_TO_M3,
            n_ar_m3: d[4] * CM3_TO_M3,
            n_h_m3: d[6] * CM3_TO_M3,
            n_n_m3: d[7] * CM3_TO_M3,
            n_anom_o_m3: d[8] * CM3_TO_M3,
            rho_kgm3: rho_gcm3 * 1.0e3, // ρ [kg m⁻³] = 1e3 ρ [g cm⁻³]
            t_exo_k: t[0],
            t_alt_k: t[1],
        }
    }

    fn is_finite(&self) -> bool {
        self.d_si().iter().all(|v| v.is_finite())
            && self.t_exo_k.is_finite()
            && self.t_alt_k.is_finite()
    }
}

/// NRLMSISE-00 `GTD7`: neutral densities and temperatures; `rho_kgm3` excludes anomalous
/// oxygen (the classic total; the 17 documented test cases use it).
pub fn gtd7(input: &MsisInput, switches: &Switches) -> Result<MsisOutput, MsisError> {
    let (d, t) = run(input, switches)?;
    finish(&d, &t, mass_density_gcm3(&d, false))
}

/// NRLMSISE-00 `GTD7D`: as [`gtd7`], but `rho_kgm3` is the "effective total mass density for
/// drag", including anomalous oxygen (significant above ~500 km). Use this one for drag.
pub fn gtd7d(input: &MsisInput, switches: &Switches) -> Result<MsisOutput, MsisError> {
    let (d, t) = run(input, switches)?;
    finish(&d, &t, mass_density_gcm3(&d, true))
}

fn finish(d: &[f64; 9], t: &[f64; 2], rho_gcm3: f64) -> Result<MsisOutput, MsisError> {
    let out = MsisOutput::from_cgs(d, t, rho_gcm3);
    if out.is_finite() {
        Ok(out)
    } else {
        Err(MsisError::NonFiniteOutput)
    }
}

/// Total mass density, g cm⁻³ (GTD7 / GTD7D `D(6)`).
fn mass_density_gcm3(d: &[f64; 9], with_anomalous_o: bool) -> f64 {
    let mut sum =
        4.0 * d[0] + 16.0 * d[1] + 28.0 * d[2] + 32.0 * d[3] + 40.0 * d[4] + d[6] + 14.0 * d[7];
    if with_anomalous_o {
        sum += 16.0 * d[8];
    }
    AMU_G * sum
}

fn run(input: &MsisInput, switches: &Switches) -> Result<([f64; 9], [f64; 2]), MsisError> {
    input.validate()?;
    let mut m = Model::new(input, switches);
    Ok(m.gtd7())
}

/// Per-call state: what the reference codes keep in COMMON blocks / file statics.
struct Model {
    // inputs (model units)
    doy: f64,
    sec: f64,
    alt: f64,
    g_lat: f64,
    g_long: f64,
    lst: f64,
    f107a: f64,
    f107: f64,
    ap_daily: f64,
    ap_a: [f64; 7],
    // switches (TSELEC)
    sw: [f64; 24],
    swc: [f64; 24],
    // PARMB
    gsurf: f64,
    re: f64,
    // DMIX (only dm28 is read back)
    dm28: f64,
    // MESO7
    tn1: [f64; 5],
    tn2: [f64; 4],
    tn3: [f64; 5],
    tgn1: [f64; 2],
    tgn2: [f64; 2],
    tgn3: [f64; 2],
    // LPOLY
    dfa: f64,
    plg: [[f64; 9]; 4],
    ctloc: f64,
    stloc: f64,
    c2tloc: f64,
    s2tloc: f64,
    s3tloc: f64,
    c3tloc: f64,
    apdf: f64,
    apt0: f64,
}

/// Geopotential height difference (the model's statement function ZETA).
#[inline]
fn zeta(re: f64, zz: f64, zl: f64) -> f64 {
    (zz - zl) * (re + zl) / (re + zz)
}

/// Cubic-spline second derivatives (Numerical Recipes `spline`, as in the model). Fixed-size,
/// allocation-free: `n ≤ 5`.
fn spline(x: &[f64], y: &[f64], yp1: f64, ypn: f64, y2: &mut [f64]) {
    let n = x.len();
    let mut u = [0.0_f64; 5];
    if yp1 > 0.99e30 {
        y2[0] = 0.0;
        u[0] = 0.0;
    } else {
        y2[0] = -0.5;
        u[0] = (3.0 / (x[1] - x[0])) * ((y[1] - y[0]) / (x[1] - x[0]) - yp1);
    }
    for i in 1..n - 1 {
        let sig = (x[i] - x[i - 1]) / (x[i + 1] - x[i - 1]);
        let p = sig * y2[i - 1] + 2.0;
        y2[i] = (sig - 1.0) / p;
        u[i] = (6.0
            * ((y[i + 1] - y[i]) / (x[i + 1] - x[i]) - (y[i] - y[i - 1]) / (x[i] - x[i - 1]))
            / (x[i + 1] - x[i - 1])
            - sig * u[i - 1])
            / p;
    }
    let (qn, un) = if ypn > 0.99e30 {
        (0.0, 0.0)
    } else {
        (
            0.5,
            (3.0 / (x[n - 1] - x[n - 2])) * (ypn - (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2])),
        )
    };
    y2[n - 1] = (un - qn * u[n - 2]) / (qn * y2[n - 2] + 1.0);
    for k in (0..n - 1).rev() {
        y2[k] = y2[k] * y2[k + 1] + u[k];
    }
}

/// Cubic-spline interpolation (the model's `splint`).
fn splint(xa: &[f64], ya: &[f64], y2a: &[f64], x: f64) -> f64 {
    let n = xa.len();
    let mut klo = 0;
    let mut khi = n - 1;
    while khi - klo > 1 {
        let k = (khi + klo) / 2;
        if xa[k] > x {
            khi = k;
        } else {
            klo = k;
        }
    }
    let h = xa[khi] - xa[klo];
    let a = (xa[khi] - x) / h;
    let b = (x - xa[klo]) / h;
    a * ya[klo]
        + b * ya[khi]
        + ((a * a * a - a) * y2a[klo] + (b * b * b - b) * y2a[khi]) * h * h / 6.0
}

/// Integral of the cubic spline from `xa[0]` to `x` (the model's `splini`).
fn splini(xa: &[f64], ya: &[f64], y2a: &[f64], x: f64) -> f64 {
    let n = xa.len();
    let mut yi = 0.0;
    let mut klo = 0;
    let mut khi = 1;
    while x > xa[klo] && khi < n {
        let mut xx = x;
        if khi < n - 1 {
            xx = if x < xa[khi] { x } else { xa[khi] };
        }
        let h = xa[khi] - xa[klo];
        let a = (xa[khi] - xx) / h;
        let b = (xx - xa[klo]) / h;
        let a2 = a * a;
        let b2 = b * b;
        yi += ((1.0 - a2) * ya[klo] / 2.0
            + b2 * ya[khi] / 2.0
            + ((-(1.0 + a2 * a2) / 4.0 + a2 / 2.0) * y2a[klo]
                + (b2 * b2 / 4.0 - b2 / 2.0) * y2a[khi])
                * h
                * h
                / 6.0)
            * h;
        klo += 1;
        khi += 1;
    }
    yi
}

/// Turbopause correction (the model's `dnet`): combine diffusive `dd` and mixed `dm` densities.
fn dnet(mut dd: f64, dm: f64, zhm: f64, xmm: f64, xm: f64) -> f64 {
    let a = zhm / (xmm - xm);
    if !(dm > 0.0 && dd > 0.0) {
        // The reference prints "dnet log error" and falls back as below.
        if dd == 0.0 && dm == 0.0 {
            dd = 1.0;
        }
        if dm == 0.0 {
            return dd;
        }
        if dd == 0.0 {
            return dm;
        }
    }
    let ylog = a * (dm / dd).ln();
    if ylog < -10.0 {
        return dd;
    }
    if ylog > 10.0 {
        return dm;
    }
    dd * (1.0 + ylog.exp()).powf(1.0 / a)
}

/// Chemistry/dissociation correction (the model's `ccor`).
fn ccor(alt: f64, r: f64, h1: f64, zh: f64) -> f64 {
    let e = (alt - zh) / h1;
    if e > 70.0 {
        return 1.0; // exp(0)
    }
    if e < -70.0 {
        return r.exp();
    }
    (r / (1.0 + e.exp())).exp()
}

/// O and O2 chemistry/dissociation correction (the model's `ccor2`).
fn ccor2(alt: f64, r: f64, h1: f64, zh: f64, h2: f64) -> f64 {
    let e1 = (alt - zh) / h1;
    let e2 = (alt - zh) / h2;
    if e1 > 70.0 || e2 > 70.0 {
        return 1.0;
    }
    if e1 < -70.0 && e2 < -70.0 {
        return r.exp();
    }
    (r / (1.0 + 0.5 * (e1.exp() + e2.exp()))).exp()
}

/// 3-h magnetic activity function (NRLMSISE-00 eq. A24d): `p24` is `p[24]` after the clamp.
#[inline]
fn g0(a: f64, p24: f64, p25: f64) -> f64 {
    let k = (p24 * p24).sqrt();
    a - 4.0 + (p25 - 1.0) * (a - 4.0 + ((-k * (a - 4.0)).exp() - 1.0) / k)
}

/// Eq. A24c.
#[inline]
fn sumex(ex: f64) -> f64 {
    1.0 + (1.0 - ex.powf(19.0)) / (1.0 - ex) * ex.powf(0.5)
}

/// Eq. A24a: weighted 3-h ap history.
fn sg0(ex: f64, p24: f64, p25: f64, ap: &[f64; 7]) -> f64 {
    (g0(ap[1], p24, p25)
        + (g0(ap[2], p24, p25) * ex
            + g0(ap[3], p24, p25) * ex * ex
            + g0(ap[4], p24, p25) * ex.powf(3.0)
            + (g0(ap[5], p24, p25) * ex.powf(4.0) + g0(ap[6], p24, p25) * ex.powf(12.0))
                * (1.0 - ex.powf(8.0))
                / (1.0 - ex)))
        / sumex(ex)
}

impl Model {
    fn new(input: &MsisInput, switches: &Switches) -> Self {
        let (sw, swc) = switches.factors();
        Self {
            doy: f64::from(input.doy),
            sec: input.ut_s,
            alt: input.alt_km,
            g_lat: input.lat_deg,
            g_long: input.lon_deg,
            lst: input.lst_h,
            f107a: input.f107a_sfu,
            f107: input.f107_sfu,
            ap_daily: input.ap[0],
            ap_a: input.ap,
            sw,
            swc,
            gsurf: 0.0,
            re: 0.0,
            dm28: 0.0,
            tn1: [0.0; 5],
            tn2: [0.0; 4],
            tn3: [0.0; 5],
            tgn1: [0.0; 2],
            tgn2: [0.0; 2],
            tgn3: [0.0; 2],
            dfa: 0.0,
            plg: [[0.0; 9]; 4],
            ctloc: 0.0,
            stloc: 0.0,
            c2tloc: 0.0,
            s2tloc: 0.0,
            s3tloc: 0.0,
            c3tloc: 0.0,
            apdf: 0.0,
            apt0: 0.0,
        }
    }

    /// Latitude variation of gravity and effective Earth radius (the model's `glatf`).
    fn glatf(&mut self, lat: f64) {
        let c2 = (2.0 * DGTR * lat).cos();
        self.gsurf = 980.616 * (1.0 - 0.0026373 * c2);
        self.re = 2.0 * self.gsurf / (3.085462e-6 + 2.27e-9 * c2) * 1.0e-5;
    }

    /// Scale height, km (the model's `scalh`).
    fn scalh(&self, alt: f64, xm: f64, temp: f64) -> f64 {
        let g = self.gsurf / (1.0 + alt / self.re).powf(2.0);
        RGAS * temp / (g * xm)
    }

    /// Temperature and density profiles of the thermosphere (the model's `densu`); returns
    /// (density, or temperature when `xm == 0`; temperature at `alt`). Like the reference, it
    /// writes the Bates temperature and gradient at ZA into `tn1[0]` / `tgn1[0]` below ZA.
    #[allow(clippy::too_many_arguments)]
    fn densu(
        &mut self,
        alt: f64,
        dlb: f64,
        tinf: f64,
        tlb: f64,
        xm: f64,
        alpha: f64,
        zlb: f64,
        s2: f64,
        zn1: &[f64; 5],
    ) -> (f64, f64) {
        let re = self.re;
        let mut xs = [0.0; 5];
        let mut ys = [0.0; 5];
        let mut y2out = [0.0; 5];
        let (mut x, mut z1, mut zgdif) = (0.0, 0.0, 0.0);
        let mut t1 = 0.0;
        // joining altitude of Bates and spline
        let za = zn1[0];
        let z = if alt > za { alt } else { za };
        // geopotential altitude difference from ZLB
        let zg2 = zeta(re, z, zlb);
        // Bates temperature
        let tt = tinf - (tinf - tlb) * (-s2 * zg2).exp();
        let ta = tt;
        let mut tz = tt;
        let mut densu_temp = tz;

        if alt < za {
            // temperature gradient at ZA from the Bates profile
            let dta = (tinf - ta) * s2 * ((re + zlb) / (re + za)).powf(2.0);
            self.tgn1[0] = dta;
            self.tn1[0] = ta;
            let z = if alt > zn1[4] { alt } else { zn1[4] };
            z1 = zn1[0];
            let z2 = zn1[4];
            t1 = self.tn1[0];
            let t2 = self.tn1[4];
            // geopotential difference from z1
            let zg = zeta(re, z, z1);
            zgdif = zeta(re, z2, z1);
            // spline nodes
            for k in 0..5 {
                xs[k] = zeta(re, zn1[k], z1) / zgdif;
                ys[k] = 1.0 / self.tn1[k];
            }
            // end-node derivatives
            let yd1 = -self.tgn1[0] / (t1 * t1) * zgdif;
            let yd2 = -self.tgn1[1] / (t2 * t2) * zgdif * ((re + z2) / (re + z1)).powf(2.0);
            spline(&xs, &ys, yd1, yd2, &mut y2out);
            x = zg / zgdif;
            let y = splint(&xs, &ys, &y2out, x);
            // temperature at altitude
            tz = 1.0 / y;
            densu_temp = tz;
        }
        if xm == 0.0 {
            return (densu_temp, tz);
        }

        // density above ZA
        let glb = self.gsurf / (1.0 + zlb / re).powf(2.0);
        let gamma = xm * glb / (s2 * RGAS * tinf);
        let mut expl = (-s2 * gamma * zg2).exp();
        if expl > 50.0 || tt <= 0.0 {
            expl = 50.0;
        }
        let densa = dlb * (tlb / tt).powf(1.0 + alpha + gamma) * expl;
        densu_temp = densa;
        if alt >= za {
            return (densu_temp, tz);
        }

        // density below ZA
        let glb = self.gsurf / (1.0 + z1 / re).powf(2.0);
        let gamm = xm * glb * zgdif / RGAS;
        // integrate the spline temperatures
        let yi = splini(&xs, &ys, &y2out, x);
        let mut expl = gamm * yi;
        if expl > 50.0 || tz <= 0.0 {
            expl = 50.0;
        }
        densu_temp = densu_temp * (t1 / tz).powf(1.0 + alpha) * (-expl).exp();
        (densu_temp, tz)
    }

    /// Temperature and density profiles of the lower atmosphere (the model's `densm`); returns
    /// (density, or temperature when `xm == 0`; temperature at `alt`).
    fn densm(&self, alt: f64, d0: f64, xm: f64, tz_in: f64) -> (f64, f64) {
        const ZN3: [f64; 5] = [32.5, 20.0, 15.0, 10.0, 0.0];
        const ZN2: [f64; 4] = [72.5, 55.0, 45.0, 32.5];
        let re = self.re;
        let mut tz = tz_in;
        let mut densm_tmp = d0;
        if alt > ZN2[0] {
            return if xm == 0.0 { (tz, tz) } else { (d0, tz) };
        }

        // stratosphere/mesosphere temperature
        {
            let mut xs = [0.0; 4];
            let mut ys = [0.0; 4];
            let mut y2out = [0.0; 4];
            let z = if alt > ZN2[3] { alt } else { ZN2[3] };
            let z1 = ZN2[0];
            let z2 = ZN2[3];
            let t1 = self.tn2[0];
            let t2 = self.tn2[3];
            let zg = zeta(re, z, z1);
            let zgdif = zeta(re, z2, z1);
            for k in 0..4 {
                xs[k] = zeta(re, ZN2[k], z1) / zgdif;
                ys[k] = 1.0 / self.tn2[k];
            }
            let yd1 = -self.tgn2[0] / (t1 * t1) * zgdif;
            let yd2 = -self.tgn2[1] / (t2 * t2) * zgdif * ((re + z2) / (re + z1)).powf(2.0);
            spline(&xs, &ys, yd1, yd2, &mut y2out);
            let x = zg / zgdif;
            let y = splint(&xs, &ys, &y2out, x);
            tz = 1.0 / y;
            if xm != 0.0 {
                let glb = self.gsurf / (1.0 + z1 / re).powf(2.0);
                let gamm = xm * glb * zgdif / RGAS;
                let yi = splini(&xs, &ys, &y2out, x);
                let expl = (gamm * yi).min(50.0);
                densm_tmp = densm_tmp * (t1 / tz) * (-expl).exp();
            }
        }
        if alt > ZN3[0] {
            return if xm == 0.0 { (tz, tz) } else { (densm_tmp, tz) };
        }

        // troposphere/stratosphere temperature
        {
            let mut xs = [0.0; 5];
            let mut ys = [0.0; 5];
            let mut y2out = [0.0; 5];
            let z = alt;
            let z1 = ZN3[0];
            let z2 = ZN3[4];
            let t1 = self.tn3[0];
            let t2 = self.tn3[4];
            let zg = zeta(re, z, z1);
            let zgdif = zeta(re, z2, z1);
            for k in 0..5 {
                xs[k] = zeta(re, ZN3[k], z1) / zgdif;
                ys[k] = 1.0 / self.tn3[k];
            }
            let yd1 = -self.tgn3[0] / (t1 * t1) * zgdif;
            let yd2 = -self.tgn3[1] / (t2 * t2) * zgdif * ((re + z2) / (re + z1)).powf(2.0);
            spline(&xs, &ys, yd1, yd2, &mut y2out);
            let x = zg / zgdif;
            let y = splint(&xs, &ys, &y2out, x);
            tz = 1.0 / y;
            if xm != 0.0 {
                let glb = self.gsurf / (1.0 + z1 / re).powf(2.0);
                let gamm = xm * glb * zgdif / RGAS;
                let yi = splini(&xs, &ys, &y2out, x);
                let expl = (gamm * yi).min(50.0);
                densm_tmp = densm_tmp * (t1 / tz) * (-expl).exp();
            }
        }
        if xm == 0.0 {
            (tz, tz)
        } else {
            (densm_tmp, tz)
        }
    }

    /// Legendre polynomials of the latitude and harmonics of the local time. The reference codes
    /// recompute them in every globe7 call from the same inputs; once per model call gives the
    /// same numbers.
    fn setup_harmonics(&mut self) {
        // Legendre polynomials
        let c = (self.g_lat * DGTR).sin();
        let s = (self.g_lat * DGTR).cos();
        let c2 = c * c;
        let c4 = c2 * c2;
        let s2 = s * s;
        let plg = &mut self.plg;
        plg[0][1] = c;
        plg[0][2] = 0.5 * (3.0 * c2 - 1.0);
        plg[0][3] = 0.5 * (5.0 * c * c2 - 3.0 * c);
        plg[0][4] = (35.0 * c4 - 30.0 * c2 + 3.0) / 8.0;
        plg[0][5] = (63.0 * c2 * c2 * c - 70.0 * c2 * c + 15.0 * c) / 8.0;
        plg[0][6] = (11.0 * c * plg[0][5] - 5.0 * plg[0][4]) / 6.0;
        plg[1][1] = s;
        plg[1][2] = 3.0 * c * s;
        plg[1][3] = 1.5 * (5.0 * c2 - 1.0) * s;
        plg[1][4] = 2.5 * (7.0 * c2 * c - 3.0 * c) * s;
        plg[1][5] = 1.875 * (21.0 * c4 - 14.0 * c2 + 1.0) * s;
        plg[1][6] = (11.0 * c * plg[1][5] - 6.0 * plg[1][4]) / 5.0;
        plg[2][2] = 3.0 * s2;
        plg[2][3] = 15.0 * s2 * c;
        plg[2][4] = 7.5 * (7.0 * c2 - 1.0) * s2;
        plg[2][5] = 3.0 * c * plg[2][4] - 2.0 * plg[2][3];
        plg[2][6] = (11.0 * c * plg[2][5] - 7.0 * plg[2][4]) / 4.0;
        plg[2][7] = (13.0 * c * plg[2][6] - 8.0 * plg[2][5]) / 5.0;
        plg[3][3] = 15.0 * s2 * s;
        plg[3][4] = 105.0 * s2 * s * c;
        plg[3][5] = (9.0 * c * plg[3][4] - 7.0 * plg[3][3]) / 2.0;
        plg[3][6] = (11.0 * c * plg[3][5] - 8.0 * plg[3][4]) / 3.0;

        if !(self.sw[7] == 0.0 && self.sw[8] == 0.0 && self.sw[14] == 0.0) {
            self.stloc = (HR * self.lst).sin();
            self.ctloc = (HR * self.lst).cos();
            self.s2tloc = (2.0 * HR * self.lst).sin();
            self.c2tloc = (2.0 * HR * self.lst).cos();
            self.s3tloc = (3.0 * HR * self.lst).sin();
            self.c3tloc = (3.0 * HR * self.lst).cos();
        }
    }

    /// G(L) function of the upper thermosphere (the model's `globe7`). Also sets `dfa`, `apdf`
    /// and `apt0` used later by `glob7s`.
    fn globe7(&mut self, p: &[f64; 150]) -> f64 {
        let mut t = [0.0_f64; 15];
        let tloc = self.lst;
        let sw = self.sw;
        let swc = self.swc;
        let plg = self.plg;
        let doy = self.doy;
        let cd32 = (DR * (doy - p[31])).cos();
        let cd18 = (2.0 * DR * (doy - p[17])).cos();
        let cd14 = (DR * (doy - p[13])).cos();
        let cd39 = (2.0 * DR * (doy - p[38])).cos();

        // F10.7 effect
        let df = self.f107 - self.f107a;
        self.dfa = self.f107a - 150.0;
        let dfa = self.dfa;
        t[0] = p[19] * df * (1.0 + p[59] * dfa)
            + p[20] * df * df
            + p[21] * dfa
            + p[29] * dfa.powf(2.0);
        let f1 = 1.0 + (p[47] * dfa + p[19] * df + p[20] * df * df) * swc[1];
        let f2 = 1.0 + (p[49] * dfa + p[19] * df + p[20] * df * df) * swc[1];

        // time independent
        t[1] = (p[1] * plg[0][2] + p[2] * plg[0][4] + p[22] * plg[0][6])
            + (p[14] * plg[0][2]) * dfa * swc[1]
            + p[26] * plg[0][1];
        // symmetrical annual
        t[2] = p[18] * cd32;
        // symmetrical semiannual
        t[3] = (p[15] + p[16] * plg[0][2]) * cd18;
        // asymmetrical annual
        t[4] = f1 * (p[9] * plg[0][1] + p[10] * plg[0][3]) * cd14;
        // asymmetrical semiannual
        t[5] = p[37] * plg[0][1] * cd39;

        // diurnal
        if sw[7] != 0.0 {
            let t71 = (p[11] * plg[1][2]) * cd14 * swc[5];
            let t72 = (p[12] * plg[1][2]) * cd14 * swc[5];
            t[6] = f2
                * ((p[3] * plg[1][1] + p[4] * plg[1][3] + p[27] * plg[1][5] + t71) * self.ctloc
                    + (p[6] * plg[1][1] + p[7] * plg[1][3] + p[28] * plg[1][5] + t72) * self.stloc);
        }
        // semidiurnal
        if sw[8] != 0.0 {
            let t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
            let t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
            t[7] = f2
                * ((p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * self.c2tloc
                    + (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * self.s2tloc);
        }
        // terdiurnal
        if sw[14] != 0.0 {
            t[13] = f2
                * ((p[39] * plg[3][3] + (p[93] * plg[3][4] + p[46] * plg[3][6]) * cd14 * swc[5])
                    * self.s3tloc
                    + (p[40] * plg[3][3]
                        + (p[94] * plg[3][4] + p[48] * plg[3][6]) * cd14 * swc[5])
                        * self.c3tloc);
        }

        // magnetic activity
        if sw[9] == -1.0 {
            if p[51] != 0.0 {
                let mut exp1 = (-10800.0 * (p[51] * p[51]).sqrt()
                    / (1.0 + p[138] * (45.0 - (self.g_lat * self.g_lat).sqrt())))
                .exp();
                if exp1 > 0.99999 {
                    exp1 = 0.99999;
                }
                let p24 = if p[24] < 1.0e-4 { 1.0e-4 } else { p[24] };
                self.apt0 = sg0(exp1, p24, p[25], &self.ap_a);
                if sw[9] != 0.0 {
                    t[8] = self.apt0
                        * (p[50]
                            + p[96] * plg[0][2]
                            + p[54] * plg[0][4]
                            + (p[125] * plg[0][1] + p[126] * plg[0][3] + p[127] * plg[0][5])
                                * cd14
                                * swc[5]
                            + (p[128] * plg[1][1] + p[129] * plg[1][3] + p[130] * plg[1][5])
                                * swc[7]
                                * (HR * (tloc - p[131])).cos());
                }
            }
        } else {
            let apd = self.ap_daily - 4.0;
            let mut p44 = p[43];
            let p45 = p[44];
            if p44 < 0.0 {
                p44 = 1.0e-5;
            }
            self.apdf = apd + (p45 - 1.0) * (apd + ((-p44 * apd).exp() - 1.0) / p44);
            if sw[9] != 0.0 {
                t[8] = self.apdf
                    * (p[32]
                        + p[45] * plg[0][2]
                        + p[34] * plg[0][4]
                        + (p[100] * plg[0][1] + p[101] * plg[0][3] + p[102] * plg[0][5])
                            * cd14
                            * swc[5]
                        + (p[121] * plg[1][1] + p[122] * plg[1][3] + p[123] * plg[1][5])
                            * swc[7]
                            * (HR * (tloc - p[124])).cos());
            }
        }

        // (C: `&& g_long > -1000`; inputs are validated to |lon| <= 360)
        if sw[10] != 0.0 {
            let g_long = self.g_long;
            let sec = self.sec;
            // longitudinal
            if sw[11] != 0.0 {
                t[10] = (1.0 + p[80] * dfa * swc[1])
                    * ((p[64] * plg[1][2]
                        + p[65] * plg[1][4]
                        + p[66] * plg[1][6]
                        + p[103] * plg[1][1]
                        + p[104] * plg[1][3]
                        + p[105] * plg[1][5]
                        + swc[5]
                            * (p[109] * plg[1][1] + p[110] * plg[1][3] + p[111] * plg[1][5])
                            * cd14)
                        * (DGTR * g_long).cos()
                        + (p[90] * plg[1][2]
                            + p[91] * plg[1][4]
                            + p[92] * plg[1][6]
                            + p[106] * plg[1][1]
                            + p[107] * plg[1][3]
                            + p[108] * plg[1][5]
                            + swc[5]
                                * (p[112] * plg[1][1] + p[113] * plg[1][3] + p[114] * plg[1][5])
                                * cd14)
                            * (DGTR * g_long).sin());
            }
            // UT and mixed UT/longitude
            if sw[12] != 0.0 {
                t[11] = (1.0 + p[95] * plg[0][1])
                    * (1.0 + p[81] * dfa * swc[1])
                    * (1.0 + p[119] * plg[0][1] * swc[5] * cd14)
                    * ((p[68] * plg[0][1] + p[69] * plg[0][3] + p[70] * plg[0][5])
                        * (SR * (sec - p[71])).cos());
                t[11] += swc[11]
                    * (p[76] * plg[2][3] + p[77] * plg[2][5] + p[78] * plg[2][7])
                    * (SR * (sec - p[79]) + 2.0 * DGTR * g_long).cos()
                    * (1.0 + p[137] * dfa * swc[1]);
            }
            // UT/longitude magnetic activity
            if sw[13] != 0.0 {
                if sw[9] == -1.0 {
                    if p[51] != 0.0 {
                        let apt0 = self.apt0;
                        t[12] = apt0
                            * swc[11]
                            * (1.0 + p[132] * plg[0][1])
                            * ((p[52] * plg[1][2] + p[98] * plg[1][4] + p[67] * plg[1][6])
                                * (DGTR * (g_long - p[97])).cos())
                            + apt0
                                * swc[11]
                                * swc[5]
                                * (p[133] * plg[1][1] + p[134] * plg[1][3] + p[135] * plg[1][5])
                                * cd14
                                * (DGTR * (g_long - p[136])).cos()
                            + apt0
                                * swc[12]
                                * (p[55] * plg[0][1] + p[56] * plg[0][3] + p[57] * plg[0][5])
                                * (SR * (sec - p[58])).cos();
                    }
                } else {
                    let apdf = self.apdf;
                    t[12] = apdf
                        * swc[11]
                        * (1.0 + p[120] * plg[0][1])
                        * ((p[60] * plg[1][2] + p[61] * plg[1][4] + p[62] * plg[1][6])
                            * (DGTR * (g_long - p[63])).cos())
                        + apdf
                            * swc[11]
                            * swc[5]
                            * (p[115] * plg[1][1] + p[116] * plg[1][3] + p[117] * plg[1][5])
                            * cd14
                            * (DGTR * (g_long - p[118])).cos()
                        + apdf
                            * swc[12]
                            * (p[83] * plg[0][1] + p[84] * plg[0][3] + p[85] * plg[0][5])
                            * (SR * (sec - p[75])).cos();
                }
            }
        }

        // parameters not used: 82, 89, 99, 139-149
        let mut tinf = p[30];
        for i in 0..14 {
            tinf += sw[i + 1].abs() * t[i];
        }
        tinf
    }

    /// Version of globe7 for the lower atmosphere (the model's `glob7s`, 10/26/99). Uses the
    /// `dfa`, `apdf` and `apt0` of the last globe7.
    fn glob7s(&self, p: &[f64; 100]) -> f64 {
        // p[99] is the parameter-set marker 2 (checked by the coefficient generator).
        let mut t = [0.0_f64; 14];
        let sw = &self.sw;
        let swc = &self.swc;
        let plg = &self.plg;
        let doy = self.doy;
        let cd32 = (DR * (doy - p[31])).cos();
        let cd18 = (2.0 * DR * (doy - p[17])).cos();
        let cd14 = (DR * (doy - p[13])).cos();
        let cd39 = (2.0 * DR * (doy - p[38])).cos();

        // F10.7
        t[0] = p[21] * self.dfa;
        // time independent
        t[1] = p[1] * plg[0][2]
            + p[2] * plg[0][4]
            + p[22] * plg[0][6]
            + p[26] * plg[0][1]
            + p[14] * plg[0][3]
            + p[59] * plg[0][5];
        // symmetrical annual
        t[2] = (p[18] + p[47] * plg[0][2] + p[29] * plg[0][4]) * cd32;
        // symmetrical semiannual
        t[3] = (p[15] + p[16] * plg[0][2] + p[30] * plg[0][4]) * cd18;
        // asymmetrical annual
        t[4] = (p[9] * plg[0][1] + p[10] * plg[0][3] + p[20] * plg[0][5]) * cd14;
        // asymmetrical semiannual
        t[5] = (p[37] * plg[0][1]) * cd39;

        // diurnal
        if sw[7] != 0.0 {
            let t71 = p[11] * plg[1][2] * cd14 * swc[5];
            let t72 = p[12] * plg[1][2] * cd14 * swc[5];
            t[6] = (p[3] * plg[1][1] + p[4] * plg[1][3] + t71) * self.ctloc
                + (p[6] * plg[1][1] + p[7] * plg[1][3] + t72) * self.stloc;
        }
        // semidiurnal
        if sw[8] != 0.0 {
            let t81 = (p[23] * plg[2][3] + p[35] * plg[2][5]) * cd14 * swc[5];
            let t82 = (p[33] * plg[2][3] + p[36] * plg[2][5]) * cd14 * swc[5];
            t[7] = (p[5] * plg[2][2] + p[41] * plg[2][4] + t81) * self.c2tloc
                + (p[8] * plg[2][2] + p[42] * plg[2][4] + t82) * self.s2tloc;
        }
        // terdiurnal
        if sw[14] != 0.0 {
            t[13] = p[39] * plg[3][3] * self.s3tloc + p[40] * plg[3][3] * self.c3tloc;
        }
        // magnetic activity
        if sw[9] != 0.0 {
            if sw[9] == 1.0 {
                t[8] = self.apdf * (p[32] + p[45] * plg[0][2] * swc[2]);
            }
            if sw[9] == -1.0 {
                t[8] = p[50] * self.apt0 + p[96] * plg[0][2] * self.apt0 * swc[2];
            }
        }
        // longitudinal
        if !(sw[10] == 0.0 || sw[11] == 0.0) {
            t[10] = (1.0
                + plg[0][1]
                    * (p[80] * swc[5] * (DR * (doy - p[81])).cos()
                        + p[85] * swc[6] * (2.0 * DR * (doy - p[86])).cos())
                + p[83] * swc[3] * (DR * (doy - p[84])).cos()
                + p[87] * swc[4] * (2.0 * DR * (doy - p[88])).cos())
                * ((p[64] * plg[1][2]
                    + p[65] * plg[1][4]
                    + p[66] * plg[1][6]
                    + p[74] * plg[1][1]
                    + p[75] * plg[1][3]
                    + p[76] * plg[1][5])
                    * (DGTR * self.g_long).cos()
                    + (p[90] * plg[1][2]
                        + p[91] * plg[1][4]
                        + p[92] * plg[1][6]
                        + p[77] * plg[1][1]
                        + p[78] * plg[1][3]
                        + p[79] * plg[1][5])
                        * (DGTR * self.g_long).sin());
        }
        let mut tt = 0.0;
        for i in 0..14 {
            tt += sw[i + 1].abs() * t[i];
        }
        tt
    }

    /// Thermospheric part (the model's `gts7`, alt > 72.5 km). Returns D(1..9) in cm⁻³ (D(6)
    /// left 0: the caller sums the mass density) and T (exospheric, at altitude).
    fn gts7(&mut self, alt: f64) -> ([f64; 9], [f64; 2]) {
        const ALPHA: [f64; 9] = [-0.38, 0.0, 0.0, 0.0, 0.17, 0.0, -0.38, 0.0, 0.0];
        const ALTL: [f64; 8] = [200.0, 300.0, 160.0, 250.0, 240.0, 450.0, 320.0, 450.0];
        let sw = self.sw;
        let mut d = [0.0_f64; 9];
        let mut t = [0.0_f64; 2];
        let za = PDL[1][15];
        let zn1: [f64; 5] = [za, 110.0, 100.0, 90.0, 72.5];

        // TINF variations not important below ZA or ZN1(1)
        let tinf = if alt > zn1[0] {
            PTM[0] * PT[0] * (1.0 + sw[16] * self.globe7(&PT))
        } else {
            PTM[0] * PT[0]
        };
        t[0] = tinf;
        // gradient variations not important below ZN1(5)
        let g0v = if alt > zn1[4] {
            PTM[3] * PS[0] * (1.0 + sw[19] * self.globe7(&PS))
        } else {
            PTM[3] * PS[0]
        };
        let tlb = PTM[1] * (1.0 + sw[17] * self.globe7(&PD[3])) * PD[3][0];
        let s = g0v / (tinf - tlb);

        // lower thermosphere temperature variations not significant for density above 300 km
        if alt < 300.0 {
            self.tn1[1] = PTM[6] * PTL[0][0] / (1.0 - sw[18] * self.glob7s(&PTL[0]));
            self.tn1[2] = PTM[2] * PTL[1][0] / (1.0 - sw[18] * self.glob7s(&PTL[1]));
            self.tn1[3] = PTM[7] * PTL[2][0] / (1.0 - sw[18] * self.glob7s(&PTL[2]));
            self.tn1[4] = PTM[4] * PTL[3][0] / (1.0 - sw[18] * sw[20] * self.glob7s(&PTL[3]));
            self.tgn1[1] = PTM[8]
                * PMA[8][0]
                * (1.0 + sw[18] * sw[20] * self.glob7s(&PMA[8]))
                * self.tn1[4]
                * self.tn1[4]
                / (PTM[4] * PTL[3][0]).powf(2.0);
        } else {
            self.tn1[1] = PTM[6] * PTL[0][0];
            self.tn1[2] = PTM[2] * PTL[1][0];
            self.tn1[3] = PTM[7] * PTL[2][0];
            self.tn1[4] = PTM[4] * PTL[3][0];
            self.tgn1[1] =
                PTM[8] * PMA[8][0] * self.tn1[4] * self.tn1[4] / (PTM[4] * PTL[3][0]).powf(2.0);
        }

        // N2 variation factor at Zlb
        let g28 = sw[21] * self.globe7(&PD[2]);
        // variation of turbopause height
        let zhf = PDL[1][24]
            * (1.0
                + sw[5]
                    * PDL[0][24]
                    * (DGTR * self.g_lat).sin()
                    * (DR * (self.doy - PT[13])).cos());
        let xmm = PDM[2][4];
        let z = alt;
        let zlb = PTM[5];

        // ---- N2 density ----
        // diffusive density at Zlb
        let db28 = PDM[2][0] * g28.exp() * PD[2][0];
        // diffusive density at alt
        d[2] = self
            .densu(z, db28, tinf, tlb, 28.0, ALPHA[2], zlb, s, &zn1)
            .0;
        // turbopause
        let zh28 = PDM[2][2] * zhf;
        let zhm28 = PDM[2][3] * PDL[1][5];
        let xmd = 28.0 - xmm;
        // mixed density at Zlb
        let b28 = self
            .densu(zh28, db28, tinf, tlb, xmd, ALPHA[2] - 1.0, zlb, s, &zn1)
            .0;
        if z <= ALTL[2] {
            // mixed density at alt (also needed by gtd7 below 72.5 km, see the module docs)
            self.dm28 = self.densu(z, b28, tinf, tlb, xmm, ALPHA[2], zlb, s, &zn1).0;
            if sw[15] != 0.0 {
                // net density at alt
                d[2] = dnet(d[2], self.dm28, zhm28, xmm, 28.0);
            }
        }

        // ---- He density ----
        let g4 = sw[21] * self.globe7(&PD[0]);
        let db04 = PDM[0][0] * g4.exp() * PD[0][0];
        d[0] = self
            .densu(z, db04, tinf, tlb, 4.0, ALPHA[0], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 && z < ALTL[0] {
            let zh04 = PDM[0][2];
            let b04 = self
                .densu(
                    zh04,
                    db04,
                    tinf,
                    tlb,
                    4.0 - xmm,
                    ALPHA[0] - 1.0,
                    zlb,
                    s,
                    &zn1,
                )
                .0;
            let dm04 = self.densu(z, b04, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
            let zhm04 = zhm28;
            d[0] = dnet(d[0], dm04, zhm04, xmm, 4.0);
            // correction to specified mixing ratio at ground
            let rl = (b28 * PDM[0][1] / b04).ln();
            let zc04 = PDM[0][4] * PDL[1][0];
            let hc04 = PDM[0][5] * PDL[1][1];
            d[0] *= ccor(z, rl, hc04, zc04);
        }

        // ---- O density ----
        let g16 = sw[21] * self.globe7(&PD[1]);
        let db16 = PDM[1][0] * g16.exp() * PD[1][0];
        d[1] = self
            .densu(z, db16, tinf, tlb, 16.0, ALPHA[1], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 && z <= ALTL[1] {
            let zh16 = PDM[1][2];
            let b16 = self
                .densu(
                    zh16,
                    db16,
                    tinf,
                    tlb,
                    16.0 - xmm,
                    ALPHA[1] - 1.0,
                    zlb,
                    s,
                    &zn1,
                )
                .0;
            let dm16 = self.densu(z, b16, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
            let zhm16 = zhm28;
            d[1] = dnet(d[1], dm16, zhm16, xmm, 16.0);
            let rl = PDM[1][1] * PDL[1][16] * (1.0 + sw[1] * PDL[0][23] * (self.f107a - 150.0));
            let hc16 = PDM[1][5] * PDL[1][3];
            let zc16 = PDM[1][4] * PDL[1][2];
            let hc216 = PDM[1][5] * PDL[1][4];
            d[1] *= ccor2(z, rl, hc16, zc16, hc216);
            // chemistry correction
            let hcc16 = PDM[1][7] * PDL[1][13];
            let zcc16 = PDM[1][6] * PDL[1][12];
            let rc16 = PDM[1][3] * PDL[1][14];
            d[1] *= ccor(z, rc16, hcc16, zcc16);
        }

        // ---- O2 density ----
        let g32 = sw[21] * self.globe7(&PD[4]);
        let db32 = PDM[3][0] * g32.exp() * PD[4][0];
        d[3] = self
            .densu(z, db32, tinf, tlb, 32.0, ALPHA[3], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 {
            if z <= ALTL[3] {
                let zh32 = PDM[3][2];
                let b32 = self
                    .densu(
                        zh32,
                        db32,
                        tinf,
                        tlb,
                        32.0 - xmm,
                        ALPHA[3] - 1.0,
                        zlb,
                        s,
                        &zn1,
                    )
                    .0;
                let dm32 = self.densu(z, b32, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
                let zhm32 = zhm28;
                d[3] = dnet(d[3], dm32, zhm32, xmm, 32.0);
                // correction to specified mixing ratio at ground
                let rl = (b28 * PDM[3][1] / b32).ln();
                let hc32 = PDM[3][5] * PDL[1][7];
                let zc32 = PDM[3][4] * PDL[1][6];
                d[3] *= ccor(z, rl, hc32, zc32);
            }
            // correction for general departure from diffusive equilibrium above Zlb
            let hcc32 = PDM[3][7] * PDL[1][22];
            let hcc232 = PDM[3][7] * PDL[0][22];
            let zcc32 = PDM[3][6] * PDL[1][21];
            let rc32 = PDM[3][3] * PDL[1][23] * (1.0 + sw[1] * PDL[0][23] * (self.f107a - 150.0));
            d[3] *= ccor2(z, rc32, hcc32, zcc32, hcc232);
        }

        // ---- Ar density ----
        let g40 = sw[21] * self.globe7(&PD[5]);
        let db40 = PDM[4][0] * g40.exp() * PD[5][0];
        d[4] = self
            .densu(z, db40, tinf, tlb, 40.0, ALPHA[4], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 && z <= ALTL[4] {
            let zh40 = PDM[4][2];
            let b40 = self
                .densu(
                    zh40,
                    db40,
                    tinf,
                    tlb,
                    40.0 - xmm,
                    ALPHA[4] - 1.0,
                    zlb,
                    s,
                    &zn1,
                )
                .0;
            let dm40 = self.densu(z, b40, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
            let zhm40 = zhm28;
            d[4] = dnet(d[4], dm40, zhm40, xmm, 40.0);
            let rl = (b28 * PDM[4][1] / b40).ln();
            let hc40 = PDM[4][5] * PDL[1][9];
            let zc40 = PDM[4][4] * PDL[1][8];
            d[4] *= ccor(z, rl, hc40, zc40);
        }

        // ---- H density ----
        let g1 = sw[21] * self.globe7(&PD[6]);
        let db01 = PDM[5][0] * g1.exp() * PD[6][0];
        d[6] = self
            .densu(z, db01, tinf, tlb, 1.0, ALPHA[6], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 && z <= ALTL[6] {
            let zh01 = PDM[5][2];
            let b01 = self
                .densu(
                    zh01,
                    db01,
                    tinf,
                    tlb,
                    1.0 - xmm,
                    ALPHA[6] - 1.0,
                    zlb,
                    s,
                    &zn1,
                )
                .0;
            let dm01 = self.densu(z, b01, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
            let zhm01 = zhm28;
            d[6] = dnet(d[6], dm01, zhm01, xmm, 1.0);
            let rl = (b28 * PDM[5][1] * (PDL[1][17] * PDL[1][17]).sqrt() / b01).ln();
            let hc01 = PDM[5][5] * PDL[1][11];
            let zc01 = PDM[5][4] * PDL[1][10];
            d[6] *= ccor(z, rl, hc01, zc01);
            // chemistry correction
            let hcc01 = PDM[5][7] * PDL[1][19];
            let zcc01 = PDM[5][6] * PDL[1][18];
            let rc01 = PDM[5][3] * PDL[1][20];
            d[6] *= ccor(z, rc01, hcc01, zcc01);
        }

        // ---- N density ----
        let g14 = sw[21] * self.globe7(&PD[7]);
        let db14 = PDM[6][0] * g14.exp() * PD[7][0];
        d[7] = self
            .densu(z, db14, tinf, tlb, 14.0, ALPHA[7], zlb, s, &zn1)
            .0;
        if sw[15] != 0.0 && z <= ALTL[7] {
            let zh14 = PDM[6][2];
            let b14 = self
                .densu(
                    zh14,
                    db14,
                    tinf,
                    tlb,
                    14.0 - xmm,
                    ALPHA[7] - 1.0,
                    zlb,
                    s,
                    &zn1,
                )
                .0;
            let dm14 = self.densu(z, b14, tinf, tlb, xmm, 0.0, zlb, s, &zn1).0;
            let zhm14 = zhm28;
            d[7] = dnet(d[7], dm14, zhm14, xmm, 14.0);
            let rl = (b28 * PDM[6][1] * (PDL[0][2] * PDL[0][2]).sqrt() / b14).ln();
            let hc14 = PDM[6][5] * PDL[0][1];
            let zc14 = PDM[6][4] * PDL[0][0];
            d[7] *= ccor(z, rl, hc14, zc14);
            // chemistry correction
            let hcc14 = PDM[6][7] * PDL[0][4];
            let zcc14 = PDM[6][6] * PDL[0][3];
            let rc14 = PDM[6][3] * PDL[0][5];
            d[7] *= ccor(z, rc14, hcc14, zcc14);
        }

        // ---- anomalous oxygen density ----
        let g16h = sw[21] * self.globe7(&PD[8]);
        let db16h = PDM[7][0] * g16h.exp() * PD[8][0];
        let tho = PDM[7][9] * PDL[0][6];
        let dd = self
            .densu(z, db16h, tho, tho, 16.0, ALPHA[8], zlb, s, &zn1)
            .0;
        let zsht = PDM[7][5];
        let zmho = PDM[7][4];
        let zsho = self.scalh(zmho, 16.0, tho);
        d[8] = dd * (-zsht / zsho * ((-(z - zmho) / zsht).exp() - 1.0)).exp();

        // temperature at altitude
        let z = (alt * alt).sqrt();
        t[1] = self.densu(z, 1.0, tinf, tlb, 0.0, 0.0, zlb, s, &zn1).1;
        (d, t)
    }

    /// The model's `gtd7`: D(1..9) in cm⁻³ (D(6) unset) and T.
    fn gtd7(&mut self) -> ([f64; 9], [f64; 2]) {
        const ZN2_TOP: f64 = 72.5; // ZN2(1)
        const ZN3_TOP: f64 = 32.5; // ZN3(1)
        const ZMIX: f64 = 62.5;

        // latitude variation of gravity (none for sw[2] = 0)
        let xlat = if self.sw[2] == 0.0 { 45.0 } else { self.g_lat };
        self.glatf(xlat);
        self.setup_harmonics();
        let xmm = PDM[2][4];

        // thermosphere/mesosphere (above ZN2(1))
        let altt = if self.alt > ZN2_TOP {
            self.alt
        } else {
            ZN2_TOP
        };
        let (ds, ts) = self.gts7(altt);
        let dm28m = self.dm28;
        let mut d = [0.0_f64; 9];
        let mut t = ts;
        if self.alt >= ZN2_TOP {
            d = ds;
            return (d, t);
        }

        let sw = self.sw;
        // lower mesosphere/upper stratosphere (between ZN3(1) and ZN2(1)): temperature at the
        // nodes and gradients at the end nodes; inverse temperature linear in harmonics
        self.tgn2[0] = self.tgn1[1];
        self.tn2[0] = self.tn1[4];
        self.tn2[1] = PMA[0][0] * PAVGM[0] / (1.0 - sw[20] * self.glob7s(&PMA[0]));
        self.tn2[2] = PMA[1][0] * PAVGM[1] / (1.0 - sw[20] * self.glob7s(&PMA[1]));
        self.tn2[3] = PMA[2][0] * PAVGM[2] / (1.0 - sw[20] * sw[22] * self.glob7s(&PMA[2]));
        self.tgn2[1] = PAVGM[8]
            * PMA[9][0]
            * (1.0 + sw[20] * sw[22] * self.glob7s(&PMA[9]))
            * self.tn2[3]
            * self.tn2[3]
            / (PMA[2][0] * PAVGM[2]).powf(2.0);
        self.tn3[0] = self.tn2[3];

        // (C release: `alt < zn3[0]`, which leaves the nodes unset at exactly 32.5 km where
        // densm still uses them; NRL's later Fortran fixes it the same way: `<=`.)
        if self.alt <= ZN3_TOP {
            // lower stratosphere and troposphere (at or below ZN3(1))
            self.tgn3[0] = self.tgn2[1];
            self.tn3[1] = PMA[3][0] * PAVGM[3] / (1.0 - sw[22] * self.glob7s(&PMA[3]));
            self.tn3[2] = PMA[4][0] * PAVGM[4] / (1.0 - sw[22] * self.glob7s(&PMA[4]));
            self.tn3[3] = PMA[5][0] * PAVGM[5] / (1.0 - sw[22] * self.glob7s(&PMA[5]));
            self.tn3[4] = PMA[6][0] * PAVGM[6] / (1.0 - sw[22] * self.glob7s(&PMA[6]));
            self.tgn3[1] = PMA[7][0]
                * PAVGM[7]
                * (1.0 + sw[22] * self.glob7s(&PMA[7]))
                * self.tn3[4]
                * self.tn3[4]
                / (PMA[6][0] * PAVGM[6]).powf(2.0);
        }

        // linear transition to full mixing below ZN2(1)
        let alt = self.alt;
        let mut dmc = 0.0;
        if alt > ZMIX {
            dmc = 1.0 - (ZN2_TOP - alt) / (ZN2_TOP - ZMIX);
        }
        let dz28 = ds[2];

        // N2 density
        let dmr = ds[2] / dm28m - 1.0;
        let (n2, _) = self.densm(alt, dm28m, xmm, 0.0);
        d[2] = n2 * (1.0 + dmr * dmc);
        // He density
        let dmr = ds[0] / (dz28 * PDM[0][1]) - 1.0;
        d[0] = d[2] * PDM[0][1] * (1.0 + dmr * dmc);
        // O and anomalous O
        d[1] = 0.0;
        d[8] = 0.0;
        // O2 density
        let dmr = ds[3] / (dz28 * PDM[3][1]) - 1.0;
        d[3] = d[2] * PDM[3][1] * (1.0 + dmr * dmc);
        // Ar density
        let dmr = ds[4] / (dz28 * PDM[4][1]) - 1.0;
        d[4] = d[2] * PDM[4][1] * (1.0 + dmr * dmc);
        // H and N
        d[6] = 0.0;
        d[7] = 0.0;

        // temperature at altitude
        let (_, tz) = self.densm(alt, 1.0, 0.0, 0.0);
        t[1] = tz;
        (d, t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case1() -> MsisInput {
        MsisInput {
            doy: 172,
            ut_s: 29000.0,
            alt_km: 400.0,
            lat_deg: 60.0,
            lon_deg: -70.0,
            lst_h: 16.0,
            f107a_sfu: 150.0,
            f107_sfu: 150.0,
            ap: [4.0; 7],
        }
    }

    #[test]
    fn switches_reject_bad_values() {
        assert!(Switches::all_on().with(9, -1).is_ok());
        assert!(Switches::all_on().with(8, -1).is_err());
        assert!(Switches::all_on().with(0, 1).is_err());
        assert!(Switches::all_on().with(24, 1).is_err());
        assert!(Switches::all_on().with(3, 3).is_err());
        assert_eq!(Switches::storm().get(9), -1);
        assert!(Switches::storm().uses_ap_array());
    }

    #[test]
    fn gtd7d_adds_anomalous_oxygen_mass() {
        let inp = MsisInput {
            alt_km: 800.0,
            ..case1()
        };
        let a = gtd7(&inp, &Switches::all_on()).unwrap();
        let b = gtd7d(&inp, &Switches::all_on()).unwrap();
        let extra = 16.0 * AMU_G * 1e-3 * a.n_anom_o_m3; // kg: 1.66e-24 g → 1.66e-27 kg
        assert!(((b.rho_kgm3 - a.rho_kgm3) - extra).abs() <= 1e-12 * b.rho_kgm3);
        assert!(b.rho_kgm3 > a.rho_kgm3);
    }

    #[test]
    fn out_of_range_inputs_are_errors() {
        for alt in [-0.001, 1000.001, f64::NAN, f64::INFINITY] {
            let inp = MsisInput {
                alt_km: alt,
                ..case1()
            };
            assert!(matches!(
                gtd7d(&inp, &Switches::all_on()),
                Err(MsisError::AltitudeOutOfRange { .. })
            ));
        }
        let inp = MsisInput { doy: 0, ..case1() };
        assert!(gtd7d(&inp, &Switches::all_on()).is_err());
        let inp = MsisInput {
            lat_deg: 91.0,
            ..case1()
        };
        assert!(gtd7d(&inp, &Switches::all_on()).is_err());
        let inp = MsisInput {
            ap: [4.0, 4.0, f64::NAN, 4.0, 4.0, 4.0, 4.0],
            ..case1()
        };
        assert!(gtd7d(&inp, &Switches::storm()).is_err());
    }

    #[test]
    fn domain_edges_are_finite() {
        for alt in [0.0, 32.5, 62.5, 72.5, 123.435, 1000.0] {
            let inp = MsisInput {
                alt_km: alt,
                ..case1()
            };
            let o = gtd7d(&inp, &Switches::all_on()).unwrap();
            assert!(o.rho_kgm3 > 0.0 && o.t_alt_k > 0.0, "alt {alt}: {o:?}");
        }
    }

    #[test]
    fn switch_15_off_stays_finite_below_72_km() {
        let sw = Switches::all_on().with(15, 0).unwrap();
        let inp = MsisInput {
            alt_km: 50.0,
            ..case1()
        };
        let o = gtd7d(&inp, &sw).unwrap();
        assert!(o.rho_kgm3.is_finite() && o.rho_kgm3 > 0.0);
    }
}
