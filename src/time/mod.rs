//! Time: absolute epochs (hifitime), simulation time, Earth rotation angle and sidereal time;
//! UT1 from Earth-orientation parameters ([`Eop`], `eop.rs`), knot grids ([`KnotGrid`],
//! `interpolation.rs`).
//!
//! # Scales
//! Absolute instants are hifitime [`Epoch`]s (any scale; hifitime knows TAI, UTC with its
//! built-in leap-second table, TT, TDB). hifitime has **no UT1** (its `ut1` feature would
//! download), so UT1 comes from our own [`Eop`]: either a constant UT1−UTC or the IERS
//! `finals2000A` table (the vendored trimmed copy, or a user file).
//!
//! Simulation time is [`SimTime`], an integer count of nanoseconds since the scenario epoch:
//! no floating-point accumulation, ±292 years of range.
//!
//! Seconds ↔ nanoseconds: [`ns_from_s`] (rounded) and [`s_from_ns`] (one product
//! `ns × 1e-9`, the arithmetic of the plant's and the devices' step times);
//! [`SimTime::as_seconds`] splits whole seconds from the fraction instead (full nanosecond
//! resolution for long runs, used for the recorded times). The two may differ in the last bit,
//! so each caller keeps the one it has always used.

mod eop;
mod interpolation;

pub use eop::{Eop, EopError, EopValues};
pub(crate) use interpolation::uniform_cubic_weights;
pub use interpolation::{KnotCache, KnotGrid};

pub use hifitime::{Duration, Epoch, TimeScale};

use crate::constants::OMEGA_EARTH_NOMINAL_RADPS;

/// Seconds in a day.
pub const SECONDS_PER_DAY: f64 = 86_400.0;
/// Nanoseconds in a day.
const NS_PER_DAY: i128 = 86_400_000_000_000;
/// Julian date of J2000.0 (2000-01-01T12:00:00 in the scale at hand).
pub const JD_J2000: f64 = 2_451_545.0;
/// Days from hifitime's reference (1900-01-01T00:00:00) to J2000.0 (2000-01-01T12:00:00).
const J1900_TO_J2000_DAYS: i128 = 36_524; // plus half a day, handled in `days_since_j2000`

/// Seconds → nanoseconds, rounded to the nearest ns (saturating).
pub fn ns_from_s(s: f64) -> i64 {
    (s * 1e9).round() as i64
}

/// Nanoseconds → seconds, as the one product `ns × 1e-9` (see the module docs).
pub fn s_from_ns(ns: i64) -> f64 {
    ns as f64 * 1e-9
}

// ------------------------------------------------------------------------------------------
// Simulation time
// ------------------------------------------------------------------------------------------

/// Simulation time: integer nanoseconds since the scenario epoch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SimTime {
    ns: i64,
}

impl SimTime {
    /// The scenario epoch itself.
    pub const ZERO: SimTime = SimTime { ns: 0 };

    /// From integer nanoseconds since the scenario epoch.
    pub const fn from_ns(ns: i64) -> Self {
        SimTime { ns }
    }

    /// Nanoseconds since the scenario epoch.
    pub const fn as_ns(self) -> i64 {
        self.ns
    }

    /// From seconds (rounded to the nearest nanosecond); `None` if not finite or out of range.
    pub fn from_seconds(seconds: f64) -> Option<Self> {
        let ns = (seconds * 1e9).round();
        if ns.is_finite() && ns.abs() < 9.2e18 {
            Some(SimTime { ns: ns as i64 })
        } else {
            None
        }
    }

    /// Seconds since the scenario epoch (for physics; never accumulate it back).
    pub fn as_seconds(self) -> f64 {
        // Split so that long runs keep full nanosecond resolution in the fraction.
        let whole = self.ns.div_euclid(1_000_000_000);
        let frac = self.ns.rem_euclid(1_000_000_000);
        whole as f64 + frac as f64 * 1e-9
    }

    /// `self + dt_ns`, or `None` on overflow.
    pub const fn checked_add_ns(self, dt_ns: i64) -> Option<Self> {
        match self.ns.checked_add(dt_ns) {
            Some(ns) => Some(SimTime { ns }),
            None => None,
        }
    }

    /// The absolute epoch of this simulation time, given the scenario epoch.
    pub fn to_epoch(self, scenario_epoch: Epoch) -> Epoch {
        scenario_epoch + Duration::from_total_nanoseconds(i128::from(self.ns))
    }

    /// The simulation time of `epoch` relative to `scenario_epoch` (saturating at ±292 years).
    pub fn between(scenario_epoch: Epoch, epoch: Epoch) -> Self {
        let ns = (epoch - scenario_epoch).total_nanoseconds();
        SimTime {
            ns: ns.clamp(i128::from(i64::MIN), i128::from(i64::MAX)) as i64,
        }
    }
}

// ------------------------------------------------------------------------------------------
// Two-part Julian dates
// ------------------------------------------------------------------------------------------

/// Euclidean division of a nanosecond count by a positive divisor, with an i64 fast path
/// (i128 division is several times slower and this sits on every hot call; ±292 years
/// around J2000 fit in i64).
#[inline]
pub(crate) fn div_rem_ns(ns: i128, d: i64) -> (i128, i64) {
    match i64::try_from(ns) {
        Ok(n) => (i128::from(n.div_euclid(d)), n.rem_euclid(d)),
        Err(_) => {
            let d128 = i128::from(d);
            // The remainder is < d, so it fits in i64.
            (ns.div_euclid(d128), ns.rem_euclid(d128) as i64)
        }
    }
}

/// Split a duration since hifitime's 1900-01-01T00:00 reference into a two-part Julian date
/// `(JD_J2000 + whole days, fraction of day)` measured from J2000.0 of the same scale.
/// The split keeps nanosecond resolution in the second part (SOFA's "J2000 method").
fn two_part_jd_from_j1900(d: Duration) -> (f64, f64) {
    // Shift the origin to J2000.0 = J1900 + 36524.5 days, in integer nanoseconds.
    let ns = d.total_nanoseconds() - J1900_TO_J2000_DAYS * NS_PER_DAY - NS_PER_DAY / 2;
    two_part_jd_from_j2000_ns(ns)
}

fn two_part_jd_from_j2000_ns(ns: i128) -> (f64, f64) {
    let (days, rem) = div_rem_ns(ns, NS_PER_DAY as i64);
    (JD_J2000 + days as f64, rem as f64 / NS_PER_DAY as f64)
}

/// Two-part Julian date in TT (for SOFA precession-nutation series).
pub fn jd_tt(epoch: Epoch) -> (f64, f64) {
    two_part_jd_from_j2000_ns(epoch.to_tt_since_j2k().total_nanoseconds())
}

/// Two-part Julian date in TDB (hifitime's TDB; for the ephemerides).
pub fn jd_tdb(epoch: Epoch) -> (f64, f64) {
    two_part_jd_from_j2000_ns(epoch.to_tdb_duration().total_nanoseconds())
}

/// TAI − UTC at `epoch` (s), from hifitime's leap-second table (0 before 1972).
pub fn tai_minus_utc_s(epoch: Epoch) -> f64 {
    (epoch.to_tai_duration() - epoch.to_utc_duration()).to_seconds()
}

/// Two-part Julian date in UT1 for a given UT1 − TAI (s).
fn jd_ut1_from_tai(epoch: Epoch, ut1_minus_tai_s: f64) -> (f64, f64) {
    // UT1 "calendar" count since 1900-01-01T00:00 = TAI count + (UT1 − TAI).
    let (a, b) = two_part_jd_from_j1900(epoch.to_tai_duration());
    renormalise(a, b + ut1_minus_tai_s / SECONDS_PER_DAY)
}

fn renormalise(a: f64, b: f64) -> (f64, f64) {
    let shift = b.floor();
    (a + shift, b - shift)
}

/// Two-part Julian date in UT1 (UT1 = UTC + `eop.dut1_s`).
pub fn jd_ut1(epoch: Epoch, eop: &EopValues) -> (f64, f64) {
    jd_ut1_from_tai(epoch, eop.dut1_s - tai_minus_utc_s(epoch))
}

// ------------------------------------------------------------------------------------------
// Earth rotation angle and sidereal time
// ------------------------------------------------------------------------------------------

/// Earth rotation angle from a two-part UT1 Julian date (IERS TN36 eq. 5.15), in [0, 2π).
pub fn era_from_jd_ut1(jd1: f64, jd2: f64) -> f64 {
    // Du = JD_UT1 − 2451545.0; the fractional day is taken from the part holding it.
    let (d1, d2) = if jd1 < jd2 { (jd1, jd2) } else { (jd2, jd1) };
    let t = d1 + (d2 - JD_J2000);
    let f = d1.rem_euclid(1.0) + d2.rem_euclid(1.0);
    let turns = f + 0.779_057_273_264_0 + 0.002_737_811_911_354_48 * t;
    std::f64::consts::TAU * turns.rem_euclid(1.0)
}

/// Earth rotation angle θ(UT1) at `epoch` (IERS TN36 eq. 5.15), rad in [0, 2π).
pub fn era_rad(epoch: Epoch, eop: &EopValues) -> f64 {
    let (a, b) = jd_ut1(epoch, eop);
    era_from_jd_ut1(a, b)
}

/// Rate of the Earth rotation angle (rad per SI second) for a length-of-day excess `lod_s`
/// (IERS TN36 §5.4.4: ω = 7.292115146706979e-5 (1 − LOD/86400)).
pub fn era_rate_radps(lod_s: f64) -> f64 {
    OMEGA_EARTH_NOMINAL_RADPS * (1.0 - lod_s / SECONDS_PER_DAY)
}

/// Greenwich mean sidereal time by the paper's simple option, eq. A3–A4 (Vallado 2013;
/// Seidelmann 2006), rad in [0, 2π): θG = θG0 + 360.98564724° · tU/24 with
/// θG0 = 100.4606184° + 36000.77004° T0 + 0.000387933° T0² − 2.583e-8° T0³,
/// T0 = dU/36525 and dU the UT1 days from J2000.0 to the preceding 0h UT1.
pub fn gmst_a3a4_rad(epoch: Epoch, eop: &EopValues) -> f64 {
    let (a, b) = jd_ut1(epoch, eop);
    gmst_a3a4_from_jd_ut1(a, b)
}

/// eq. A3–A4 from a two-part UT1 Julian date.
pub fn gmst_a3a4_from_jd_ut1(jd1: f64, jd2: f64) -> f64 {
    // JD of the preceding 0h UT1 (JD fractions are .5 at 0h) and hours since then.
    let jd = jd1 + jd2;
    let jd0 = (jd - 0.5).floor() + 0.5;
    let t_u_hours = ((jd1 - jd0) + jd2) * 24.0;
    let t0 = (jd0 - JD_J2000) / 36_525.0;
    let theta_g0 =
        100.460_618_4 + 36_000.770_04 * t0 + 0.000_387_933 * t0 * t0 - 2.583e-8 * t0 * t0 * t0; // eq. A4
    let theta_g = theta_g0 + 360.985_647_24 * t_u_hours / 24.0; // eq. A3
    theta_g.rem_euclid(360.0).to_radians()
}

/// Rate of eq. A3 (rad/s of UT1): 360.98564724° per UT1 day.
pub fn gmst_a3a4_rate_radps(lod_s: f64) -> f64 {
    360.985_647_24_f64.to_radians() / SECONDS_PER_DAY * (1.0 - lod_s / SECONDS_PER_DAY)
}

/// TAI nanoseconds since J2000.0 of the TAI count (2000-01-01T12:00:00 TAI): the one
/// hifitime conversion per call on the hot paths; TT and UT1 follow from it exactly.
pub(crate) fn tai_ns_since_j2000(epoch: Epoch) -> i128 {
    epoch.to_tai_duration().total_nanoseconds() - J1900_TO_J2000_DAYS * NS_PER_DAY - NS_PER_DAY / 2
}

/// TT nanoseconds since J2000.0 TT from TAI nanoseconds since J2000.0 TAI
/// (TT − TAI = 32.184 s, IERS Conventions 2010, TN36 §10.1).
pub(crate) const fn tt_ns_from_tai_ns(tai_ns: i128) -> i128 {
    tai_ns + 32_184_000_000
}

/// The epoch of TAI `tai_ns` since J2000.0 (TAI count).
pub(crate) fn epoch_from_tai_ns(tai_ns: i128) -> Epoch {
    Epoch::from_tai_duration(Duration::from_total_nanoseconds(
        tai_ns + J1900_TO_J2000_DAYS * NS_PER_DAY + NS_PER_DAY / 2,
    ))
}

/// Two-part UT1 Julian date from TAI ns since J2000.0 and UT1 − TAI (s).
pub(crate) fn jd_ut1_from_tai_ns(tai_ns: i128, ut1_minus_tai_s: f64) -> (f64, f64) {
    let (a, b) = two_part_jd_from_j2000_ns(tai_ns);
    renormalise(a, b + ut1_minus_tai_s / SECONDS_PER_DAY)
}

pub(super) fn ns_to_seconds(ns: i128) -> f64 {
    let (s, frac) = div_rem_ns(ns, 1_000_000_000);
    s as f64 + frac as f64 * 1e-9
}

/// TAI seconds since J2000.0 of the TAI count.
pub(super) fn tai_seconds_since_j2000(tai_since_j1900: Duration) -> f64 {
    let ns =
        tai_since_j1900.total_nanoseconds() - J1900_TO_J2000_DAYS * NS_PER_DAY - NS_PER_DAY / 2;
    let s = ns.div_euclid(1_000_000_000);
    let frac = ns.rem_euclid(1_000_000_000);
    s as f64 + frac as f64 * 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn utc(y: i32, mo: u8, d: u8, h: u8, mi: u8, s: u8) -> Epoch {
        Epoch::from_gregorian_utc(y, mo, d, h, mi, s, 0)
    }

    #[test]
    fn era_matches_sofa_known_value() {
        // ERA at JD_UT1 2460828.0 = 1.2199762232 rad (IERS TN36 eq. 5.15; SOFA era00 agrees).
        let era = era_from_jd_ut1(2_460_828.0, 0.0);
        assert!((era - 1.219_976_223_2).abs() < 1e-10, "{era}");
        let sofa = sofars::erst::era00(2_460_828.0, 0.0);
        assert!((era - sofa).abs() < 1e-12);
        // Either part order, and split differently.
        let era2 = era_from_jd_ut1(2_451_545.0, 9_283.0);
        assert!((era2 - sofa).abs() < 1e-11);
    }

    #[test]
    fn jd_parts_of_epochs() {
        let e = utc(2018, 1, 22, 0, 0, 0);
        // TT = UTC + 37 s + 32.184 s.
        let (a, b) = jd_tt(e);
        let days_since_j2000 = 6_595.5 + (37.0 + 32.184) / 86_400.0;
        assert!(((a - JD_J2000) + b - days_since_j2000).abs() < 1e-12);
        let v = EopValues {
            dut1_s: 0.2,
            ..Default::default()
        };
        let (a, b) = jd_ut1(e, &v);
        assert!(((a - JD_J2000) + b - (6_595.5 + 0.2 / 86_400.0)).abs() < 1e-12);
        assert!((0.0..1.0).contains(&b));
        assert_eq!(tai_minus_utc_s(e), 37.0);
    }

    #[test]
    fn gmst_a3a4_close_to_gmst82() {
        // eq. A3-A4 is the IAU-1982 GMST truncated: within a few mas of SOFA gmst82.
        for (a, b) in [
            (2_458_140.5, 0.0),
            (2_458_140.5, 0.37),
            (2_460_828.0, 0.123),
        ] {
            let ours = gmst_a3a4_from_jd_ut1(a, b);
            let sofa = sofars::erst::gmst82(a, b);
            let d = (ours - sofa + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            assert!(d.abs() < 1e-6, "{d}");
        }
    }

    #[test]
    fn simtime_roundtrip() {
        let e0 = utc(2018, 1, 22, 0, 0, 0);
        let t = SimTime::from_seconds(86_400.5).unwrap_or_default();
        assert_eq!(t.as_ns(), 86_400_500_000_000);
        assert_eq!(SimTime::between(e0, t.to_epoch(e0)), t);
        assert!((t.as_seconds() - 86_400.5).abs() < 1e-12);
        assert!(SimTime::from_seconds(f64::NAN).is_none());
        assert!(SimTime::from_ns(i64::MAX).checked_add_ns(1).is_none());
    }
}
