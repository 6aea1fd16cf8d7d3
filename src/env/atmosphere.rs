//! Neutral atmosphere: NRLMSISE-00 (the default, [`nrlmsise00`]) or the piecewise exponential
//! model of Vallado Table 8-4 (the cheap option, [`exponential`]), plus the log-linear
//! [`DensityCache`] the attitude step uses between orbit-rate evaluations.
//!
//! Everything here is a pure function of explicit inputs, allocation-free per call, so the plant
//! can call it from the step thread (at the orbit rate).
//!
//! **Domain.** Both models accept geodetic altitudes 0 ≤ h ≤ 1000 km. Outside it (and for any
//! non-finite or out-of-range input) the result is an [`MsisError`], never a clamp, a panic or a
//! NaN. Above 1000 km the caller decides (drag is then negligible for a CubeSat: ρ < 3e-15
//! kg m⁻³).
//!
//! **Local solar time** is an explicit model input (NRLMSISE-00 uses UT, longitude and local time
//! independently). [`mean_local_solar_time_h`] is the model documentation's
//! `STL = SEC/3600 + GLONG/15`; [`apparent_local_solar_time_h`] is the apparent solar time from the
//! Sun's longitude, Orekit's default. [`Atmosphere::density_kgm3`] uses the one the configuration
//! names.

use std::path::Path;

use hifitime::Epoch;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::space_weather::{
    utc_day_doy_seconds, SpaceWeather, SpaceWeatherConfig, SpaceWeatherError, SpaceWeatherIndices,
};

mod cache;
mod coefficients;
pub mod exponential;
pub mod nrlmsise00;

pub use cache::{DensityCache, DensityCacheError};
pub use exponential::exponential_density_kgm3;
pub use nrlmsise00::{
    gtd7, gtd7d, MsisInput, MsisOutput, Switches, MSIS_MAX_ALT_KM, MSIS_MIN_ALT_KM,
};

/// Errors of the atmosphere models.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum MsisError {
    /// Altitude outside 0..=1000 km (or not finite).
    #[error("altitude {alt_km} km is outside the atmosphere model's domain 0..=1000 km")]
    AltitudeOutOfRange {
        /// the rejected altitude, km
        alt_km: f64,
    },
    /// Another input outside its domain (or not finite).
    #[error("NRLMSISE-00 input {name} = {value} is outside {min}..={max}")]
    InputOutOfRange {
        /// input name (field of [`MsisInput`])
        name: &'static str,
        /// rejected value
        value: f64,
        /// lowest accepted
        min: f64,
        /// highest accepted
        max: f64,
    },
    /// A switch index outside 1..=23, or a value other than 0/1/2 (switch 9 also −1).
    #[error(
        "NRLMSISE-00 switch {index} = {value} is invalid (1..=23; 0, 1 or 2; switch 9 also -1)"
    )]
    InvalidSwitch {
        /// switch number
        index: usize,
        /// rejected value
        value: i8,
    },
    /// The model produced a non-finite number: the inputs are valid individually but outside
    /// the range the model was fitted to, where its temperature profile degenerates (e.g. an
    /// F10.7 hundreds of sfu away from its 81-day mean makes TINF fall below the lower-boundary
    /// temperature; a daily Ap above ~300 at polar latitudes near 115 km). Never seen for
    /// F10.7A ≤ 300, F10.7 ≤ 400 and ap ≤ 300 (tests/atmosphere_msis.rs sweeps that domain).
    #[error(
        "NRLMSISE-00 produced a non-finite output: inputs outside the model's fitted range \
         (F10.7 far from F10.7A, or extreme ap)"
    )]
    NonFiniteOutput,
}

/// Errors of [`Atmosphere`].
#[derive(Debug, Clone, PartialEq, Error)]
pub enum AtmosphereError {
    /// The model rejected its input.
    #[error(transparent)]
    Model(#[from] MsisError),
    /// Space weather unavailable at the epoch (or unreadable).
    #[error(transparent)]
    SpaceWeather(#[from] SpaceWeatherError),
}

/// Mean local solar time, hours: `UT/3600 + lon/15` (NRLMSISE-00 GTD7 notes). Not wrapped, like
/// the model's own formula and the reference points in tests/data (range −12…36 h for
/// |lon| ≤ 180°). The model is 24-h periodic only up to its rounded constant `HR = 0.2618`
/// (π/12 + 6.1e-7): wrapping into [0, 24) h, as Orekit's MEAN mode does, moves the density by up
/// to a few 1e-6 relative.
pub fn mean_local_solar_time_h(ut_s: f64, lon_deg: f64) -> f64 {
    ut_s / 3600.0 + lon_deg / 15.0
}

/// Apparent local solar time, hours in [0, 24): `12 h + (λ_sat − λ_sun)/15°`, with both
/// longitudes (rad) in the same Earth-fixed frame (ITRF): the hour angle of the true Sun, as
/// Orekit's NRLMSISE-00 APPARENT mode computes it.
pub fn apparent_local_solar_time_h(lon_sat_rad: f64, lon_sun_rad: f64) -> f64 {
    let h = 12.0 + (lon_sat_rad - lon_sun_rad).to_degrees() / 15.0;
    let w = h.rem_euclid(24.0);
    if w >= 24.0 {
        0.0
    } else {
        w
    }
}

/// Which density model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum AtmosphereModelKind {
    /// NRLMSISE-00, total mass density including anomalous oxygen (GTD7D).
    #[default]
    Nrlmsise00,
    /// Vallado Table 8-4 exponential model (no space-weather dependence).
    Exponential,
}

/// How the local solar time fed to NRLMSISE-00 is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum LocalSolarTimeMode {
    /// `UT/3600 + lon/15` (the model documentation's formula).
    Mean,
    /// From the Sun's Earth-fixed longitude (Orekit's default; needs the Sun position).
    #[default]
    Apparent,
}

/// How NRLMSISE-00 uses geomagnetic activity (switch 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum ApMode {
    /// Daily Ap only (switch 9 = 1), the standard mode.
    #[default]
    Daily,
    /// The 7-element 3-h ap history (switch 9 = −1), the storm-time mode.
    Storm,
}

/// Time scale of the model's day of year and seconds of day.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum MsisTimeScale {
    /// UT1 (UTC + UT1−UTC from the EOP), as Orekit's NRLMSISE-00 does.
    #[default]
    Ut1,
    /// UTC, the model documentation's "UT".
    Utc,
}

/// `[atmosphere]` configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AtmosphereConfig {
    /// `"nrlmsise00"` or `"exponential"`.
    pub model: AtmosphereModelKind,
    /// `"apparent"` or `"mean"` local solar time for NRLMSISE-00.
    pub local_solar_time: LocalSolarTimeMode,
    /// `"ut1"` or `"utc"`: the time scale of the day of year and seconds of day fed to
    /// NRLMSISE-00 (space weather is always looked up by UTC day).
    pub time_scale: MsisTimeScale,
    /// `"daily"` (switch 9 = 1) or `"storm"` (switch 9 = −1, 7-element ap array).
    pub ap_mode: ApMode,
    /// Space weather for NRLMSISE-00.
    pub space_weather: SpaceWeatherConfig,
}

impl Default for AtmosphereConfig {
    /// NRLMSISE-00 with daily Ap, the apparent local time and UT1 day/seconds (as Orekit, our
    /// reference propagator), PicSat-era space weather (see [`SpaceWeatherConfig::default`]).
    fn default() -> Self {
        Self {
            model: AtmosphereModelKind::Nrlmsise00,
            local_solar_time: LocalSolarTimeMode::Apparent,
            time_scale: MsisTimeScale::Ut1,
            ap_mode: ApMode::Daily,
            space_weather: SpaceWeatherConfig::default(),
        }
    }
}

impl AtmosphereConfig {
    /// Check the values; errors are (dotted key path relative to this section, message), e.g.
    /// `space_weather.ap_daily` (the config loader prefixes `atmosphere.`).
    pub fn validate(&self) -> Result<(), Vec<(String, String)>> {
        let mut errs = Vec::new();
        self.space_weather.validate_at("space_weather", &mut errs);
        if errs.is_empty() {
            Ok(())
        } else {
            Err(errs)
        }
    }
}

/// Where and when to evaluate the atmosphere (SI; geodetic on WGS84).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtmospherePoint {
    /// Epoch (UTC day, day of year and UT seconds for the model and space weather).
    pub epoch: Epoch,
    /// Geodetic latitude, rad.
    pub lat_rad: f64,
    /// Geodetic longitude, rad.
    pub lon_rad: f64,
    /// Height above the ellipsoid, m.
    pub h_m: f64,
    /// Sun's Earth-fixed longitude, rad (used only with the apparent local solar time).
    pub lon_sun_rad: f64,
    /// UT1 − UTC, s (used only with the UT1 time scale; `Eop::at(epoch).dut1_s`).
    pub ut1_minus_utc_s: f64,
}

/// The configured atmosphere: model, switches and space weather.
#[derive(Debug, Clone, PartialEq)]
pub struct Atmosphere {
    model: AtmosphereModelKind,
    lst_mode: LocalSolarTimeMode,
    time_scale: MsisTimeScale,
    switches: Switches,
    space_weather: SpaceWeather,
}

impl Atmosphere {
    /// From its parts (day of year and seconds of day in UTC; see [`Atmosphere::with_time_scale`]).
    pub fn new(
        model: AtmosphereModelKind,
        lst_mode: LocalSolarTimeMode,
        switches: Switches,
        space_weather: SpaceWeather,
    ) -> Self {
        Self {
            model,
            lst_mode,
            time_scale: MsisTimeScale::Utc,
            switches,
            space_weather,
        }
    }

    /// The same atmosphere with the day of year and seconds of day taken in `scale`.
    pub fn with_time_scale(mut self, scale: MsisTimeScale) -> Self {
        self.time_scale = scale;
        self
    }

    /// The space weather in use.
    pub fn space_weather(&self) -> &SpaceWeather {
        &self.space_weather
    }

    /// The density model in use.
    pub fn model(&self) -> AtmosphereModelKind {
        self.model
    }

    /// From the configuration (reads the space-weather file if one is configured, relative to
    /// `base_dir`). Not for the step thread.
    pub fn from_config(cfg: &AtmosphereConfig, base_dir: &Path) -> Result<Self, AtmosphereError> {
        let switches = match cfg.ap_mode {
            ApMode::Daily => Switches::all_on(),
            ApMode::Storm => Switches::storm(),
        };
        let sw = SpaceWeather::from_config(&cfg.space_weather, base_dir)?;
        Ok(
            Self::new(cfg.model, cfg.local_solar_time, switches, sw)
                .with_time_scale(cfg.time_scale),
        )
    }

    /// The model's inputs at a point (space weather looked up at its UTC epoch). Day of year and
    /// seconds of day are taken in the configured time scale: UT1 (`p.ut1_minus_utc_s` added,
    /// as Orekit does; the default) or UTC (|UT1 − UTC| < 0.9 s, a small density change).
    pub fn msis_input(&self, p: &AtmospherePoint) -> Result<MsisInput, AtmosphereError> {
        let (_, doy, ut_s) = match self.time_scale {
            MsisTimeScale::Utc => utc_day_doy_seconds(p.epoch),
            MsisTimeScale::Ut1 => {
                utc_day_doy_seconds(p.epoch + hifitime::Duration::from_seconds(p.ut1_minus_utc_s))
            }
        };
        let SpaceWeatherIndices {
            f107_sfu,
            f107a_sfu,
            ap,
        } = self.space_weather.indices_at(p.epoch)?;
        let lon_deg = p.lon_rad.to_degrees();
        let lst_h = match self.lst_mode {
            LocalSolarTimeMode::Mean => mean_local_solar_time_h(ut_s, lon_deg),
            LocalSolarTimeMode::Apparent => apparent_local_solar_time_h(p.lon_rad, p.lon_sun_rad),
        };
        Ok(MsisInput {
            doy,
            ut_s,
            alt_km: p.h_m / 1000.0,
            lat_deg: p.lat_rad.to_degrees(),
            lon_deg,
            lst_h,
            f107a_sfu,
            f107_sfu,
            ap,
        })
    }

    /// Total mass density for drag at a point, kg m⁻³ (NRLMSISE-00 GTD7D, or the exponential
    /// model). Allocation-free; at the orbit rate, with [`DensityCache`] in between.
    pub fn density_kgm3(&self, p: &AtmospherePoint) -> Result<f64, AtmosphereError> {
        match self.model {
            AtmosphereModelKind::Exponential => Ok(exponential_density_kgm3(p.h_m / 1000.0)?),
            AtmosphereModelKind::Nrlmsise00 => {
                let input = self.msis_input(p)?;
                Ok(gtd7d(&input, &self.switches)?.rho_kgm3)
            }
        }
    }
}

/// Scale height above 1000 km for [`Atmosphere::density_extended_kgm3`]: the last band of
/// Vallado 4th ed. Table 8-4 (h ≥ 1000 km), km.
pub const SCALE_HEIGHT_ABOVE_1000_KM: f64 = 268.0;

impl Atmosphere {
    /// Density for the plant at any altitude, with **documented clamps** outside the models'
    /// 0..=1000 km domain (the library calls [`Atmosphere::density_kgm3`] refuse it):
    /// * above 1000 km: the density at 1000 km (same place and time) continued exponentially
    ///   with the 268 km scale height of Vallado Table 8-4's last band (ρ < 3e-15 kg m⁻³ there:
    ///   drag on a CubeSat is then < 1e-10 m s⁻²);
    /// * below 0 km: the density at 0 km (the spacecraft has re-entered; the plant stops on its
    ///   altitude check, this only keeps the integrator stage finite).
    ///
    /// Errors other than the altitude (space weather unavailable, a model input out of range)
    /// are returned.
    pub fn density_extended_kgm3(&self, p: &AtmospherePoint) -> Result<f64, AtmosphereError> {
        let h_km = p.h_m / 1000.0;
        if !h_km.is_finite() {
            return Err(MsisError::AltitudeOutOfRange { alt_km: h_km }.into());
        }
        if h_km > MSIS_MAX_ALT_KM {
            let top = AtmospherePoint {
                h_m: MSIS_MAX_ALT_KM * 1000.0,
                ..*p
            };
            let rho = self.density_kgm3(&top)?;
            return Ok(rho * (-(h_km - MSIS_MAX_ALT_KM) / SCALE_HEIGHT_ABOVE_1000_KM).exp());
        }
        if h_km < MSIS_MIN_ALT_KM {
            let ground = AtmospherePoint {
                h_m: MSIS_MIN_ALT_KM * 1000.0,
                ..*p
            };
            return self.density_kgm3(&ground);
        }
        self.density_kgm3(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn local_solar_time_helpers() {
        assert!(
            (mean_local_solar_time_h(29000.0, -70.0) - (29000.0 / 3600.0 - 70.0 / 15.0)).abs()
                < 1e-15
        );
        // satellite 90° east of the Sun: 18 h
        let lst = apparent_local_solar_time_h(100f64.to_radians(), 10f64.to_radians());
        assert!((lst - 18.0).abs() < 1e-12);
        // wraps into [0, 24)
        let lst = apparent_local_solar_time_h(-170f64.to_radians(), 170f64.to_radians());
        assert!((lst - (12.0 + 20.0 / 15.0)).abs() < 1e-12, "{lst}"); // −340° ≡ +20°
        assert!((0.0..24.0).contains(&apparent_local_solar_time_h(3.0, -3.0)));
    }
}
