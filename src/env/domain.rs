//! The models' domains, stated once: where each model is valid, where it may legitimately be
//! extrapolated (with a warning the run records), and where its input is refused. The README's
//! "Model domains" section is the user-facing copy of this table.
//!
//! | model | domain | outside |
//! |---|---|---|
//! | geodetic input (IGRF, NRLMSISE-00) | latitude −90…90°, longitude −360…360°, finite | refused |
//! | IGRF-14 altitude | −20 km (below the deepest ocean floor) … 100 000 km | refused |
//! | IGRF-14 epoch | 1900.0 … 2030.0 (the coefficient table's span) | to +5 years (2035.0): the secular variation extrapolated, with a warning (as the official Fortran); beyond, and before 1900, refused |
//! | NRLMSISE-00 | 0 … 1000 km (`env::atmosphere`) | refused in `env msis`; in the run the density is held/continued (see `atmosphere.rs`) |
//! | EOP (IERS finals2000A) | the file's rows (vendored: 2015-01-01 … 2027-12-03) | held at the first/last row, with a warning |
//! | SGP4 | within 30 days of the TLE epoch | to 365 days with a warning (errors grow by km per day); beyond, refused |
//! | scenario epochs | 1900-01-01 … 2100-01-01 UTC (`config::EPOCH_RANGE_UTC`) | refused |
//!
//! Warnings are plain strings (one per model), returned by the checks here and collected by
//! `scenario` into the run's warning list, which `check-config` and `simulate` print.

use crate::time::Eop;
use hifitime::Epoch;

/// Geodetic coordinates every model takes (IGRF, NRLMSISE-00): one rule, one message.
pub const LAT_RANGE_DEG: (f64, f64) = (-90.0, 90.0);
/// Longitude, degrees east: one turn either way (NRLMSISE-00's documented input range).
pub const LON_RANGE_DEG: (f64, f64) = (-360.0, 360.0);
/// IGRF altitude domain, km above the ellipsoid.
pub const IGRF_ALT_RANGE_KM: (f64, f64) = (-20.0, 100_000.0);
/// How far past the last coefficient epoch IGRF's secular variation may be extrapolated,
/// years (the official `igrf14syn` allows 5, with a warning).
pub const IGRF_EXTRAPOLATION_YEARS: f64 = 5.0;
/// SGP4 from its TLE epoch: inside this many days without a word, days.
pub const SGP4_WARN_DAYS: f64 = 30.0;
/// SGP4 from its TLE epoch: refused beyond this many days.
pub const SGP4_MAX_DAYS: f64 = 365.0;
/// Mean Earth radius used to say how far from the centre a point is (m).
const EARTH_MEAN_RADIUS_M: f64 = 6_371_000.0;

/// An input outside a model's domain.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct DomainError(pub String);

fn num(x: f64) -> String {
    crate::config::fmt_num(x)
}

/// The geodetic latitude and longitude rule shared by every model: finite, |lat| ≤ 90°,
/// |lon| ≤ 360°.
pub fn check_lat_lon_deg(lat_deg: f64, lon_deg: f64) -> Result<(), DomainError> {
    let (la0, la1) = LAT_RANGE_DEG;
    let (lo0, lo1) = LON_RANGE_DEG;
    if !(lat_deg >= la0 && lat_deg <= la1) {
        return Err(DomainError(format!(
            "lat_deg {} is outside {la0}…{la1}",
            num(lat_deg)
        )));
    }
    if !(lon_deg >= lo0 && lon_deg <= lo1) {
        return Err(DomainError(format!(
            "lon_deg {} is outside {lo0}…{lo1} (one turn either way)",
            num(lon_deg)
        )));
    }
    Ok(())
}

/// IGRF's altitude domain, km above the (WGS84) ellipsoid at geodetic latitude `lat_deg`; the
/// message says where the point is (how far from the Earth's centre).
pub fn check_igrf_alt_km(lat_deg: f64, alt_km: f64) -> Result<(), DomainError> {
    let (lo, hi) = IGRF_ALT_RANGE_KM;
    if alt_km >= lo && alt_km <= hi {
        return Ok(());
    }
    let where_ = if alt_km.is_finite() && alt_km < lo {
        let lat = if lat_deg.is_finite() { lat_deg } else { 0.0 };
        let g = crate::frames::Geodetic {
            lat_rad: lat.to_radians(),
            lon_rad: 0.0,
            h_m: alt_km * 1e3,
        };
        let from_centre_km = crate::frames::itrf_from_geodetic(&g).norm() / 1e3;
        if alt_km * 1e3 > -EARTH_MEAN_RADIUS_M {
            format!(
                ", about {} km from the Earth's centre, inside the Earth",
                num(from_centre_km.round())
            )
        } else {
            ", at or past the Earth's centre".to_string()
        }
    } else {
        String::new()
    };
    Err(DomainError(format!(
        "alt_km {}{where_} is outside the IGRF domain {} … {} km above the ellipsoid (a main-field model of the Earth's surface and above)",
        num(alt_km),
        num(lo),
        num(hi)
    )))
}

/// IGRF's epoch domain for a table spanning `range` (decimal years, e.g. 1900.0 … 2030.0):
/// `Ok(None)` inside; `Ok(Some(warning))` in the extrapolation allowance past its end;
/// an error before its start or beyond the allowance (or not finite).
pub fn check_igrf_year(
    decimal_year: f64,
    range: (f64, f64),
) -> Result<Option<String>, DomainError> {
    let (first, last) = range;
    let limit = last + IGRF_EXTRAPOLATION_YEARS;
    if decimal_year >= first && decimal_year <= last {
        return Ok(None);
    }
    if decimal_year > last && decimal_year <= limit {
        return Ok(Some(format!(
            "IGRF: {decimal_year:.2} is past the model's last epoch {last:.1}: its secular variation is extrapolated (valid {first:.0}–{last:.0}; allowed to {limit:.0})"
        )));
    }
    Err(DomainError(format!(
        "epoch (decimal year {}) is outside the IGRF domain {first:.1} … {last:.1} (extrapolated to {limit:.1} at most)",
        num(decimal_year)
    )))
}

/// EOP coverage of `[start, end]`: `None` if the table covers it (or the EOP are constant),
/// else a warning that the values are held beyond the table.
pub fn eop_warning(eop: &Eop, start: Epoch, end: Epoch) -> Option<String> {
    let (first, last) = eop.span()?;
    if start >= first && end <= last {
        return None;
    }
    Some(format!(
        "EOP: the run ({start} … {end}) leaves the Earth-orientation table ({first} … {last}): UT1−UTC, polar motion and dX/dY are held at the table's edge (UT1 drifts by ~0.1–0.3 s per year)"
    ))
}

/// SGP4's domain: `Ok(None)` within [`SGP4_WARN_DAYS`] of the TLE epoch, a warning up to
/// [`SGP4_MAX_DAYS`], an error beyond.
pub fn check_sgp4_span(tle_epoch: Epoch, epoch: Epoch) -> Result<Option<String>, DomainError> {
    let days = (epoch - tle_epoch).to_seconds() / 86_400.0;
    if days.abs() <= SGP4_WARN_DAYS {
        return Ok(None);
    }
    if days.abs() <= SGP4_MAX_DAYS {
        return Ok(Some(format!(
            "SGP4: the start is {days:.1} days from the TLE epoch {tle_epoch}: the TLE state is degraded (errors grow by ~1-3 km per day; use a TLE within {SGP4_WARN_DAYS:.0} days)"
        )));
    }
    Err(DomainError(format!(
        "the start is {} days from the TLE epoch {tle_epoch}: beyond SGP4's {SGP4_MAX_DAYS:.0}-day domain (use a TLE within {SGP4_WARN_DAYS:.0} days of the scenario epoch)",
        num(days.round())
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn igrf_years() {
        let r = (1900.0, 2030.0);
        assert_eq!(check_igrf_year(2018.0, r), Ok(None));
        assert!(check_igrf_year(2032.0, r).unwrap().is_some());
        assert!(check_igrf_year(1800.0, r).is_err());
        assert!(check_igrf_year(2036.0, r).is_err());
        assert!(check_igrf_year(f64::NAN, r).is_err());
    }

    #[test]
    fn lat_lon_and_alt() {
        assert!(check_lat_lon_deg(10.0, 720.0).is_err());
        assert!(check_lat_lon_deg(10.0, 1e300).is_err());
        assert!(check_lat_lon_deg(91.0, 0.0).is_err());
        assert!(check_lat_lon_deg(-90.0, -360.0).is_ok());
        let e = check_igrf_alt_km(0.0, -6000.0).unwrap_err().to_string();
        assert!(e.contains("378 km from the Earth's centre"), "{e}");
        assert!(check_igrf_alt_km(45.0, -5999.0).is_err());
        assert!(check_igrf_alt_km(45.0, 500.0).is_ok());
    }
}
