//! Scenario configuration: the TOML schema, its defaults (= the PicSat scenario of
//! `hil-config/picsat.toml`), and validation whose every error names the **file, line and key**.
//!
//! Units: every dimensional value carries its unit in its key (`mass_kg`, `inertia_s_kgm2`,
//! `altitude_m`, `tipoff_rate_degps` …). A key without its unit is simply an unknown key; the error
//! then names the unit-suffixed key that was meant.
//!
//! Growth: the top-level [`Config`] is declared by the `sections!` macro, one line per section.
//! A section type needs `Deserialize + Default` (PicSat values), `#[serde(deny_unknown_fields)]`,
//! and a method `validate(&self) -> Result<(), Vec<(String, String)>>` returning *dotted key paths
//! relative to the section* (`"wheels[1].axis_s"`) with messages. The loader prefixes the section
//! name and maps every path to its line through the TOML spans ([`locate`]), so a section written
//! in another module gets file/line/key errors without further code.

use crate::constants::WGS84_A_M;
use crate::devices::DevicesConfig;
use crate::dynamics::disturbances::DisturbancesConfig;
use crate::dynamics::forces::{SurfaceForceGeometry, SurfaceForcesConfig};
use crate::dynamics::surfaces::{SolarPressure, SurfacesConfig, PICSAT_COM_S_M};
use crate::env::atmosphere::AtmosphereConfig;
use crate::env::eclipse::EclipseConfig;
use crate::env::magnetic::MagneticFieldConfig;
use crate::payload::PayloadConfig;
use crate::unit::config::UnitConfig;
use crate::unit::ControllerConfig;
use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;
use std::fmt;
use std::ops::Range;
use std::path::Path;

pub mod builtin;
pub mod include;
pub mod links;
pub mod plausible;
pub mod reference;
pub use links::{LinksConfig, RtConfig};
pub use plausible::fmt_num;

/// One problem found in a configuration file.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigIssue {
    pub file: String,
    /// 1-based line and column of the key (or of the closest enclosing table if the key is absent).
    pub line: usize,
    pub column: usize,
    /// Dotted key path, e.g. `spacecraft.inertia_s_kgm2` or `devices.faults[0].at_s`.
    pub key: String,
    pub message: String,
}

impl fmt::Display for ConfigIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: key `{}`: {}",
            self.file, self.line, self.column, self.key, self.message
        )
    }
}

/// Errors loading a configuration.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    #[error("cannot read config file {file}: {message}")]
    Io { file: String, message: String },
    #[error("{}", issues.iter().map(|i| i.to_string()).collect::<Vec<_>>().join("\n"))]
    Invalid { issues: Vec<ConfigIssue> },
}

impl ConfigError {
    /// The individual issues (empty for I/O errors).
    pub fn issues(&self) -> &[ConfigIssue] {
        match self {
            ConfigError::Invalid { issues } => issues,
            ConfigError::Io { .. } => &[],
        }
    }
}

/// Validation result of a section: dotted key paths (relative to the section) and messages.
pub type Issues = Vec<(String, String)>;

fn check(issues: &mut Issues, ok: bool, key: &str, msg: impl FnOnce() -> String) {
    if !ok {
        issues.push((key.to_string(), msg()));
    }
}

fn done(issues: Issues) -> Result<(), Issues> {
    if issues.is_empty() {
        Ok(())
    } else {
        Err(issues)
    }
}

macro_rules! sections {
    ($( $(#[$doc:meta])* $name:ident : $ty:ty ),* $(,)?) => {
        /// The whole scenario. Every section defaults to PicSat values.
        #[derive(Debug, Clone, Default, PartialEq, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Config {
            $( $(#[$doc])* #[serde(default)] pub $name: $ty, )*
        }

        impl Config {
            /// The top-level sections (table names) of the schema.
            pub const SECTIONS: &'static [&'static str] = &[$(stringify!($name)),*];

            /// Validates every section; key paths are prefixed with the section name. Then the
            /// cross-section checks, then the plausible ranges ([`plausible`]) of every key that
            /// has no other issue.
            pub fn validate(&self) -> Result<(), Issues> {
                let mut all = Issues::new();
                $(
                    if let Err(v) = self.$name.validate() {
                        all.extend(v.into_iter().map(|(k, m)| (join_key(stringify!($name), &k), m)));
                    }
                )*
                all.extend(self.cross_checks());
                let extra: Issues = plausible::issues(self)
                    .into_iter()
                    .filter(|(k, _)| !all.iter().any(|(a, _)| a == k))
                    .collect();
                all.extend(extra);
                done(all)
            }
        }
    };
}

fn join_key(section: &str, key: &str) -> String {
    if key.is_empty() {
        section.to_string()
    } else if key.starts_with('[') {
        format!("{section}{key}")
    } else {
        format!("{section}.{key}")
    }
}

sections! {
    /// Epoch and duration.
    scenario: ScenarioConfig,
    /// Initial orbit.
    orbit: OrbitConfig,
    /// Orbit force model (eq. 3-4).
    forces: ForcesConfig,
    /// Earth orientation (GCRF↔ITRF) options.
    frames: FramesConfig,
    /// Integrator steps.
    integration: IntegrationConfig,
    /// Rigid body: mass, inertia, centre of mass.
    spacecraft: SpacecraftConfig,
    /// Initial attitude state.
    attitude: AttitudeConfig,
    /// Recorder options.
    output: OutputConfig,
    /// Neutral atmosphere (NRLMSISE-00) and space weather: drag density.
    atmosphere: AtmosphereConfig,
    /// Geomagnetic field, eclipse and solar pressure.
    environment: EnvironmentConfig,
    /// The outer surface as flat panels (drag and SRP torques and forces).
    surfaces: SurfacesConfig,
    /// Geometry of the orbital drag/SRP accelerations (panels or cannonball).
    surface_forces: SurfaceForcesConfig,
    /// Disturbance torques of eq. 2 / 13 (switches, residual dipole, K_dst).
    disturbances: DisturbancesConfig,
    /// The iADCS-100's devices (gyros, magnetometer, star tracker, magnetorquers, wheels):
    /// mounting, performance and the fault schedule. Owns the actuator geometry and limits.
    devices: DevicesConfig,
    /// The mode an in-process run starts the unit in (none, or the detumble of paper §6).
    controller: ControllerConfig,
    /// The emulated unit: its internal controllers, power switching, mode guidance.
    unit: UnitConfig,
    /// The payload telescope: its line of sight in S and its science target (ICRS).
    payload: PayloadConfig,
    /// The daemon's links (UDP, UART, CAN) to the flight software.
    links: LinksConfig,
    /// The daemon's step thread: clock mode and real-time scheduling.
    rt: RtConfig,
}

/// `[environment]`: `[environment.magnetic]`, `[environment.eclipse]`,
/// `[environment.solar_pressure]`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EnvironmentConfig {
    /// IGRF degree and coefficient file.
    pub magnetic: MagneticFieldConfig,
    /// Occulting Earth shape.
    pub eclipse: EclipseConfig,
    /// Solar radiation pressure at the reference distance.
    pub solar_pressure: SolarPressure,
}

impl EnvironmentConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        let sub = |v: &mut Issues, name: &str, r: Result<(), Issues>| {
            if let Err(e) = r {
                v.extend(e.into_iter().map(|(k, m)| (join_key(name, &k), m)));
            }
        };
        sub(&mut v, "magnetic", self.magnetic.validate());
        sub(&mut v, "eclipse", self.eclipse.validate());
        sub(&mut v, "solar_pressure", self.solar_pressure.validate());
        done(v)
    }
}

impl Config {
    /// Checks that span sections.
    fn cross_checks(&self) -> Issues {
        let mut v = Issues::new();
        let wheels = self.devices.wheels();
        if self.attitude.wheel_momentum_nms.len() != wheels.len() {
            v.push((
                "attitude.wheel_momentum_nms".into(),
                format!(
                    "has {} entries but the unit has {} wheels (devices.rw_x, rw_y, rw_z)",
                    self.attitude.wheel_momentum_nms.len(),
                    wheels.len()
                ),
            ));
        }
        for (i, (h, (name, w))) in self
            .attitude
            .wheel_momentum_nms
            .iter()
            .zip(wheels.iter())
            .enumerate()
        {
            if h.abs() > w.max_momentum_nms {
                v.push((
                    format!("attitude.wheel_momentum_nms[{i}]"),
                    format!(
                        "{h} N·m·s exceeds devices.{name}.max_momentum_nms {}",
                        w.max_momentum_nms
                    ),
                ));
            }
        }
        // Output intervals and the duration in whole attitude steps (what the run does; a
        // value between steps would silently be rounded to one).
        let (_, att_ns) = self.integration.steps_ns();
        if att_ns > 0 && self.integration.validate().is_ok() {
            let att_s = self.integration.attitude_step_s;
            for (key, x) in [
                ("output.truth_step_s", self.output.truth_step_s),
                ("output.devices_step_s", self.output.devices_step_s),
            ] {
                if let Some(m) = not_whole_steps(x, att_ns) {
                    v.push((
                        key.into(),
                        format!(
                            "{} s is not a whole multiple of integration.attitude_step_s = {} s ({m}): rows are written at attitude steps",
                            fmt_num(x),
                            fmt_num(att_s)
                        ),
                    ));
                }
            }
            if let Some(m) = not_whole_steps(self.scenario.duration_s, att_ns) {
                v.push((
                    "scenario.duration_s".into(),
                    format!(
                        "{} s is not a whole number of attitude steps of {} s ({m}); give a multiple",
                        fmt_num(self.scenario.duration_s),
                        fmt_num(att_s)
                    ),
                ));
            }
        }
        if self.forces.drag
            && self.surface_forces.geometry == SurfaceForceGeometry::Cannonball
            && self.surface_forces.cannonball_drag_area_m2 <= 0.0
        {
            v.push((
                "surface_forces.cannonball_drag_area_m2".into(),
                "must be > 0 when forces.drag is on with the cannonball geometry".into(),
            ));
        }
        v
    }
}

/// `None` if `x_s` (finite, > 0) is a whole number of steps of `step_ns`, else a description
/// of the nearest whole numbers (NaN and non-positive values are other checks' business).
pub fn not_whole_steps(x_s: f64, step_ns: i64) -> Option<String> {
    if !(x_s.is_finite() && x_s > 0.0 && x_s <= MAX_DURATION_S) || step_ns <= 0 {
        return None;
    }
    let x_ns = (x_s * 1e9).round() as i64;
    if x_ns % step_ns == 0 {
        return None;
    }
    let lo = x_ns / step_ns * step_ns;
    Some(format!(
        "nearest: {} s or {} s",
        fmt_num(lo as f64 * 1e-9),
        fmt_num((lo + step_ns) as f64 * 1e-9)
    ))
}

/// `[scenario]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioConfig {
    /// Free text.
    pub name: String,
    /// Scenario epoch, UTC, ISO 8601 (`2018-01-22T00:00:00Z`).
    pub epoch_utc: String,
    /// Length of a batch simulation, s.
    pub duration_s: f64,
    /// Seed of every device's random streams (same seed ⇒ bit-identical run).
    pub seed: u64,
}

impl Default for ScenarioConfig {
    fn default() -> Self {
        Self {
            name: "picsat".into(),
            epoch_utc: "2018-01-22T00:00:00Z".into(),
            duration_s: 5683.0,
            seed: 1,
        }
    }
}

/// The epochs the simulator accepts, UTC (years): the models' common ground. IGRF-14 starts
/// in 1900 (and is narrower at the end: see `env::domain`); the Sun/Moon series and the
/// leap-second table are 20th/21st-century ones. Outside it an epoch is refused.
pub const EPOCH_RANGE_UTC: (i32, i32) = (1900, 2100);

/// Parses an ISO 8601 epoch that must be UTC (`Z`, ` UTC` or no suffix): an epoch written in
/// another scale (` TT`, ` TAI`, ` GPST` …) is refused rather than silently converted, and the
/// year must be in [`EPOCH_RANGE_UTC`] (1900-01-01 to 2100-01-01).
pub fn parse_utc_epoch(s: &str) -> Result<hifitime::Epoch, String> {
    use std::str::FromStr;
    let e = hifitime::Epoch::from_str(s.trim())
        .map_err(|e| format!("`{s}` is not an ISO 8601 UTC epoch: {e}"))?;
    if e.time_scale != hifitime::TimeScale::UTC {
        return Err(format!(
            "`{s}` is in {:?}, not UTC: write the epoch in UTC (ending `Z`), the scale this key takes",
            e.time_scale
        ));
    }
    let (y0, y1) = EPOCH_RANGE_UTC;
    let lo = hifitime::Epoch::from_gregorian_utc_at_midnight(y0, 1, 1);
    let hi = hifitime::Epoch::from_gregorian_utc_at_midnight(y1, 1, 1);
    if !(e >= lo && e <= hi) {
        return Err(format!(
            "`{s}` is outside the simulator's epochs {y0}-01-01 … {y1}-01-01 UTC (the span of its models)"
        ));
    }
    Ok(e)
}

/// Longest batch run, s (10 years: well inside the ±292 years of i64 nanoseconds that
/// [`crate::time::SimTime`] counts).
pub const MAX_DURATION_S: f64 = 10.0 * 365.25 * 86_400.0;

impl ScenarioConfig {
    /// The parsed epoch (UTC, within [`EPOCH_RANGE_UTC`]: see [`parse_utc_epoch`]).
    pub fn epoch(&self) -> Result<hifitime::Epoch, String> {
        parse_utc_epoch(&self.epoch_utc)
    }

    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        if let Err(e) = self.epoch() {
            v.push(("epoch_utc".into(), e));
        }
        check(
            &mut v,
            self.duration_s.is_finite()
                && self.duration_s > 0.0
                && self.duration_s <= MAX_DURATION_S,
            "duration_s",
            || {
                format!(
                    "must be in (0, {}] s (10 years), got {}",
                    fmt_num(MAX_DURATION_S),
                    fmt_num(self.duration_s)
                )
            },
        );
        done(v)
    }
}

/// `[orbit]`: exactly one of `[orbit.keplerian]`, `[orbit.state]`, `[orbit.tle]`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitConfig {
    /// The initial orbit as osculating Keplerian elements (one of `keplerian`, `state`, `tle`).
    #[serde(default)]
    pub keplerian: Option<KeplerianConfig>,
    /// The initial orbit as a GCRF state vector (one of `keplerian`, `state`, `tle`).
    #[serde(default)]
    pub state: Option<StateVectorConfig>,
    /// The initial orbit from a TLE through SGP4 (one of `keplerian`, `state`, `tle`).
    #[serde(default)]
    pub tle: Option<TleConfig>,
    /// Run a start whose osculating perigee is below [`MIN_PERIGEE_ALT_M`] (sub-orbital: it
    /// re-enters) or that is not bound (e ≥ 1: it escapes). Off by default: such a state is
    /// refused before the run. A start below the ground is refused whatever this says.
    #[serde(default)]
    pub allow_reentry_or_escape: bool,
}

impl Default for OrbitConfig {
    fn default() -> Self {
        Self {
            keplerian: Some(KeplerianConfig::default()),
            state: None,
            tle: None,
            allow_reentry_or_escape: false,
        }
    }
}

/// Lowest osculating perigee altitude (above the WGS84 equatorial radius) of a start: below
/// ~100 km (the Kármán line) drag brings a small satellite down within hours to one orbit.
pub const MIN_PERIGEE_ALT_M: f64 = 100e3;
/// Highest altitude of a start and apogee of its orbit (100 000 km, ~16 Earth radii): beyond,
/// the Earth-centred models (IGRF main field, gravity field, the eclipse by the Earth) stop
/// describing the environment (the Moon's pull rivals the Earth's at ~260 000 km).
pub const MAX_APOGEE_ALT_M: f64 = 1e8;

/// Checks an initial GCRF state against the orbit domain: finite; above the ground (geodetic
/// altitude > 0, the GCRF z taken as ITRF's: the pole offset moves it by metres); at and below
/// [`MAX_APOGEE_ALT_M`]; and, unless `allow_reentry_or_escape`, bound (specific energy < 0)
/// with its osculating perigee (a(1 − e), Vallado 4th ed. eq. 2-82) above [`MIN_PERIGEE_ALT_M`].
/// `mu_m3s2` is the Earth's GM. The message says what is wrong, with the numbers.
pub fn check_orbit_state(
    r_gcrf_m: &Vector3<f64>,
    v_gcrf_mps: &Vector3<f64>,
    mu_m3s2: f64,
    allow_reentry_or_escape: bool,
) -> Result<(), String> {
    if !(r_gcrf_m.iter().all(|x| x.is_finite()) && v_gcrf_mps.iter().all(|x| x.is_finite())) {
        return Err(format!(
            "the state is not finite (r = {} m, v = {} m/s)",
            plausible::fmt_nums(r_gcrf_m.as_slice()),
            plausible::fmt_nums(v_gcrf_mps.as_slice())
        ));
    }
    let r = r_gcrf_m.norm();
    let h_m = crate::frames::geodetic_from_itrf(*r_gcrf_m).h_m;
    if h_m.is_nan() || h_m <= 0.0 || r < 1.0 {
        return Err(format!(
            "starts inside the Earth: {} km below the ground ({} km from the Earth's centre)",
            fmt_num(((-h_m) / 1e3).round()),
            fmt_num((r / 1e3).round())
        ));
    }
    if h_m > MAX_APOGEE_ALT_M {
        return Err(format!(
            "starts at {} km altitude, beyond the models' {} km (Earth-centred environment)",
            fmt_num((h_m / 1e3).round()),
            fmt_num(MAX_APOGEE_ALT_M / 1e3)
        ));
    }
    let v2 = v_gcrf_mps.norm_squared();
    let energy = 0.5 * v2 - mu_m3s2 / r;
    // eccentricity vector (Vallado 4th ed. eq. 2-78)
    let e_vec = ((v2 - mu_m3s2 / r) * r_gcrf_m - r_gcrf_m.dot(v_gcrf_mps) * v_gcrf_mps) / mu_m3s2;
    let e = e_vec.norm();
    let allow = allow_reentry_or_escape;
    if energy >= 0.0 {
        if allow {
            return Ok(());
        }
        return Err(format!(
            "is not a bound orbit: |v| = {} m/s is at or above the escape speed {} m/s here (e = {e:.4}); set orbit.allow_reentry_or_escape = true (propagate: --allow-reentry-or-escape) to run it",
            fmt_num(v2.sqrt().round()),
            fmt_num((2.0 * mu_m3s2 / r).sqrt().round()),
        ));
    }
    let a = -mu_m3s2 / (2.0 * energy);
    let perigee_alt = a * (1.0 - e) - WGS84_A_M;
    let apogee_alt = a * (1.0 + e) - WGS84_A_M;
    if !allow && perigee_alt < MIN_PERIGEE_ALT_M {
        return Err(format!(
            "is sub-orbital: its perigee is at {} km altitude (a = {} km, e = {e:.4}), below the {} km minimum, so it re-enters; set orbit.allow_reentry_or_escape = true (propagate: --allow-reentry-or-escape) to run it",
            fmt_num((perigee_alt / 1e3).round()),
            fmt_num((a / 1e3).round()),
            fmt_num(MIN_PERIGEE_ALT_M / 1e3)
        ));
    }
    if apogee_alt > MAX_APOGEE_ALT_M && !allow {
        return Err(format!(
            "its apogee is at {} km altitude, beyond the models' {} km (Earth-centred environment)",
            fmt_num((apogee_alt / 1e3).round()),
            fmt_num(MAX_APOGEE_ALT_M / 1e3)
        ));
    }
    Ok(())
}

/// Osculating Keplerian elements in GCRF at the scenario epoch.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KeplerianConfig {
    /// Semi-major axis minus the WGS84 equatorial radius 6378137 m (altitude of a circular orbit), m.
    pub altitude_m: f64,
    /// Eccentricity, 0 ≤ e < 1.
    pub eccentricity: f64,
    /// Inclination to the GCRF equator, deg.
    pub inclination_deg: f64,
    /// Right ascension of the ascending node, deg.
    pub raan_deg: f64,
    /// Argument of perigee, deg (undefined for e = 0: any value).
    pub arg_perigee_deg: f64,
    /// True anomaly at the epoch, deg.
    pub true_anomaly_deg: f64,
}

impl Default for KeplerianConfig {
    fn default() -> Self {
        Self {
            altitude_m: 505000.0,
            eccentricity: 0.0,
            inclination_deg: 97.45,
            raan_deg: 100.0,
            arg_perigee_deg: 0.0,
            true_anomaly_deg: 0.0,
        }
    }
}

/// Cartesian state in GCRF.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StateVectorConfig {
    /// Position in GCRF at the epoch, m.
    pub r_gcrf_m: [f64; 3],
    /// Velocity in GCRF at the epoch, m/s.
    pub v_gcrf_mps: [f64; 3],
}

/// A two-line element set (SGP4 → TEME → GCRF at the scenario epoch).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TleConfig {
    /// The TLE's first line (69 characters, with its checksum).
    pub line1: String,
    /// The TLE's second line.
    pub line2: String,
}

impl OrbitConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        let n =
            self.keplerian.is_some() as u8 + self.state.is_some() as u8 + self.tle.is_some() as u8;
        if n != 1 {
            v.push((
                String::new(),
                format!(
                    "give exactly one of [orbit.keplerian], [orbit.state], [orbit.tle] ({n} given)"
                ),
            ));
        }
        if let Some(k) = &self.keplerian {
            let a = WGS84_A_M + k.altitude_m;
            check(
                &mut v,
                k.eccentricity.is_finite() && (0.0..1.0).contains(&k.eccentricity),
                "keplerian.eccentricity",
                || format!("must be in [0, 1), got {}", k.eccentricity),
            );
            check(
                &mut v,
                k.altitude_m.is_finite()
                    && (self.allow_reentry_or_escape
                        || a * (1.0 - k.eccentricity) - WGS84_A_M > MIN_PERIGEE_ALT_M)
                    && a * (1.0 - k.eccentricity) > WGS84_A_M,
                "keplerian.altitude_m",
                || {
                    format!(
                        "perigee must be above 100 km, got altitude_m = {} with e = {}",
                        fmt_num(k.altitude_m),
                        fmt_num(k.eccentricity)
                    )
                },
            );
            check(
                &mut v,
                {
                    let apogee = a * (1.0 + k.eccentricity) - WGS84_A_M;
                    apogee.is_nan() || apogee <= MAX_APOGEE_ALT_M
                },
                "keplerian.altitude_m",
                || {
                    format!(
                        "apogee at {} km altitude (altitude_m = {}, e = {}) is beyond the models' {} km (Earth-centred environment)",
                        fmt_num(((a * (1.0 + k.eccentricity) - WGS84_A_M) / 1e3).round()),
                        fmt_num(k.altitude_m),
                        fmt_num(k.eccentricity),
                        fmt_num(MAX_APOGEE_ALT_M / 1e3)
                    )
                },
            );
            check(
                &mut v,
                (0.0..=180.0).contains(&k.inclination_deg),
                "keplerian.inclination_deg",
                || format!("must be in [0, 180], got {}", k.inclination_deg),
            );
            for (key, x) in [
                ("keplerian.raan_deg", k.raan_deg),
                ("keplerian.arg_perigee_deg", k.arg_perigee_deg),
                ("keplerian.true_anomaly_deg", k.true_anomaly_deg),
            ] {
                check(&mut v, x.is_finite(), key, || "must be finite".into());
            }
        }
        if let Some(s) = &self.state {
            let r = Vector3::from(s.r_gcrf_m);
            check(
                &mut v,
                r.iter().all(|x| x.is_finite()) && r.norm() > WGS84_A_M,
                "state.r_gcrf_m",
                || {
                    if r.iter().all(|x| x.is_finite()) {
                        format!(
                            "is inside the Earth: |r| = {} km from the Earth's centre, within the WGS84 equatorial radius 6378.137 km",
                            fmt_num(r.norm() / 1e3)
                        )
                    } else {
                        format!("must be finite, got {}", plausible::fmt_nums(&s.r_gcrf_m))
                    }
                },
            );
            check(
                &mut v,
                s.v_gcrf_mps.iter().all(|x| x.is_finite()),
                "state.v_gcrf_mps",
                || "must be finite".into(),
            );
            if v.is_empty() {
                if let Err(m) = check_orbit_state(
                    &r,
                    &Vector3::from(s.v_gcrf_mps),
                    crate::constants::GM_EARTH_EGM2008_M3S2,
                    self.allow_reentry_or_escape,
                ) {
                    v.push(("state.r_gcrf_m".into(), format!("the state {m}")));
                }
            }
        }
        if let Some(t) = &self.tle {
            // The whole element set, as SGP4 will read it (columns, checksums, ranges).
            if let Err(e) = crate::tle::Tle::parse(&t.line1, &t.line2) {
                let key = match &e {
                    crate::tle::TleError::Length { line: 2, .. }
                    | crate::tle::TleError::Checksum { line: 2, .. }
                    | crate::tle::TleError::Field { line: 2, .. } => "tle.line2",
                    _ => "tle.line1",
                };
                v.push((key.into(), e.to_string()));
            }
        }
        done(v)
    }
}

/// Earth gravity model choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GravityModelConfig {
    PointMass,
    J2,
    Harmonics,
}

/// `[forces]`: the orbit force model of eq. 3-4.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ForcesConfig {
    /// `point-mass`, `j2` or `harmonics` (EGM2008 to `gravity_degree` × `gravity_order`).
    pub gravity: GravityModelConfig,
    /// Highest degree n of the harmonics (≤ the file's; paper A.7.2: 70).
    pub gravity_degree: usize,
    /// Highest order m of the harmonics (≤ `gravity_degree`).
    pub gravity_order: usize,
    /// ICGEM `.gfc`/`.gfc.gz` relative to the config file; empty = the embedded EGM2008 70×70.
    pub gravity_file: String,
    /// The Sun as a third body (eq. A26).
    pub sun: bool,
    /// The Moon as a third body (eq. A26).
    pub moon: bool,
    /// Atmospheric drag (eq. A24): `[atmosphere]` density on the `[surface_forces]` geometry.
    pub drag: bool,
    /// Solar radiation pressure with eclipse (eq. A25), same geometry.
    pub srp: bool,
}

impl Default for ForcesConfig {
    fn default() -> Self {
        Self {
            gravity: GravityModelConfig::Harmonics,
            gravity_degree: 70,
            gravity_order: 70,
            gravity_file: String::new(),
            sun: true,
            moon: true,
            drag: true,
            srp: true,
        }
    }
}

impl ForcesConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        if self.gravity == GravityModelConfig::Harmonics {
            check(&mut v, self.gravity_degree >= 2, "gravity_degree", || {
                format!("must be ≥ 2, got {}", self.gravity_degree)
            });
            check(
                &mut v,
                self.gravity_order <= self.gravity_degree,
                "gravity_order",
                || {
                    format!(
                        "{} exceeds gravity_degree {}",
                        self.gravity_order, self.gravity_degree
                    )
                },
            );
            if self.gravity_file.is_empty() {
                check(&mut v, self.gravity_degree <= 70, "gravity_degree", || {
                    format!(
                        "the embedded EGM2008 file only goes to degree 70, got {}",
                        self.gravity_degree
                    )
                });
            }
        }
        done(v)
    }
}

/// `[frames]`: GCRF↔ITRF options.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FramesConfig {
    /// `iau2006-cio` (full IAU 2006/2000A + EOP), `era-only` or `gmst-a3a4` (paper eq. A3-A4).
    pub earth_rotation: String,
    /// `vendored` (embedded IERS finals2000A 2015-2030) or `zero`.
    pub eop: String,
}

impl Default for FramesConfig {
    fn default() -> Self {
        Self {
            earth_rotation: "iau2006-cio".into(),
            eop: "vendored".into(),
        }
    }
}

impl FramesConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        check(
            &mut v,
            ["iau2006-cio", "era-only", "gmst-a3a4"].contains(&self.earth_rotation.as_str()),
            "earth_rotation",
            || {
                format!(
                    "`{}` is not one of iau2006-cio, era-only, gmst-a3a4",
                    self.earth_rotation
                )
            },
        );
        check(
            &mut v,
            ["vendored", "zero"].contains(&self.eop.as_str()),
            "eop",
            || format!("`{}` is not one of vendored, zero", self.eop),
        );
        done(v)
    }
}

/// `[integration]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IntegrationConfig {
    /// DOP853 orbit step, s (1-60).
    pub orbit_step_s: f64,
    /// RK4 attitude step, s (0.001-1); the orbit step must be a whole multiple of it.
    pub attitude_step_s: f64,
}

impl Default for IntegrationConfig {
    fn default() -> Self {
        Self {
            orbit_step_s: 10.0,
            attitude_step_s: 0.1,
        }
    }
}

impl IntegrationConfig {
    /// Steps in integer nanoseconds.
    pub fn steps_ns(&self) -> (i64, i64) {
        (
            (self.orbit_step_s * 1e9).round() as i64,
            (self.attitude_step_s * 1e9).round() as i64,
        )
    }

    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        check(
            &mut v,
            self.orbit_step_s.is_finite() && (0.001..=60.0).contains(&self.orbit_step_s),
            "orbit_step_s",
            || {
                format!(
                    "must be in [0.001, 60] s, got {}",
                    fmt_num(self.orbit_step_s)
                )
            },
        );
        check(
            &mut v,
            self.attitude_step_s.is_finite() && (1e-4..=1.0).contains(&self.attitude_step_s),
            "attitude_step_s",
            || {
                format!(
                    "must be in [1e-4, 1] s, got {}",
                    fmt_num(self.attitude_step_s)
                )
            },
        );
        if v.is_empty() {
            let (o, a) = self.steps_ns();
            check(&mut v, o % a == 0, "orbit_step_s", || {
                format!(
                    "{} s is not a whole multiple of attitude_step_s = {} s",
                    self.orbit_step_s, self.attitude_step_s
                )
            });
        }
        done(v)
    }
}

/// `[spacecraft]`: the rigid body (paper §5). The actuators' geometry and limits are in the
/// device sections (`[devices.rw_*]`, `[devices.mtq_*]`), which own them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpacecraftConfig {
    /// Total mass, kg (drag and SRP accelerations).
    pub mass_kg: f64,
    /// Inertia about the CoM, in S (symmetric, positive definite), kg·m².
    pub inertia_s_kgm2: [[f64; 3]; 3],
    /// Centre of mass w.r.t. the geometric centre, in S, m (the lever arms of the panel
    /// torques are taken about it).
    pub com_s_m: [f64; 3],
}

impl Default for SpacecraftConfig {
    fn default() -> Self {
        Self {
            mass_kg: 3.5,
            inertia_s_kgm2: [
                [0.03610, -0.00002, 0.00004],
                [-0.00002, 0.03715, -0.00008],
                [0.00004, -0.00008, 0.00610],
            ],
            com_s_m: PICSAT_COM_S_M,
        }
    }
}

impl SpacecraftConfig {
    /// Inertia in S as a matrix.
    pub fn inertia_s(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.inertia_s_kgm2[i][j])
    }

    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        check(
            &mut v,
            self.mass_kg.is_finite() && self.mass_kg > 0.0,
            "mass_kg",
            || format!("mass must be positive, got {} kg", fmt_num(self.mass_kg)),
        );
        if let Err(m) = check_inertia(&self.inertia_s()) {
            v.push(("inertia_s_kgm2".into(), m));
        }
        check(
            &mut v,
            self.com_s_m.iter().all(|x| x.is_finite() && x.abs() < 1.0),
            "com_s_m",
            || {
                format!(
                    "must be finite and within 1 m of the geometric centre, got {:?}",
                    self.com_s_m
                )
            },
        );
        done(v)
    }
}

/// Symmetric, positive definite, and principal moments obeying the triangle inequality (a
/// physical rigid body): the checks of `frames::principal_axes` (eq. A5). Returns the message.
pub fn check_inertia(i: &Matrix3<f64>) -> Result<(), String> {
    // Magnitudes first: an element of 1e308 overflows the eigen-solve into NaN moments.
    let max = plausible::MAX_INERTIA_KGM2;
    if let Some(x) = i.iter().find(|x| x.is_nan() || x.abs() > max) {
        return Err(format!(
            "element {} kg·m² is outside the plausible range |I_ij| ≤ {} kg·m² (a CubeSat-to-small-satellite simulator)",
            fmt_num(*x),
            fmt_num(max)
        ));
    }
    crate::frames::principal_axes(i)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// `[attitude]`: initial attitude state.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AttitudeConfig {
    /// ECI→A quaternion, scalar first `[q0, q1, q2, q3]` (paper eq. A6); normalised on use.
    pub q_a_i: [f64; 4],
    /// Tip-off rate magnitude (paper §6: 1.78 deg/s after QuadPack deployment), deg/s.
    pub tipoff_rate_degps: f64,
    /// Direction of the tip-off rate in A (normalised on use).
    pub tipoff_axis_a: [f64; 3],
    /// The initial body rate per A axis, deg/s: when set it replaces `tipoff_rate_degps` ×
    /// `tipoff_axis_a` (both then ignored). A campaign disperses the tip-off per axis with it.
    pub tipoff_omega_a_degps: Option<[f64; 3]>,
    /// Initial wheel momenta of the RW X, Y, Z (`[devices.rw_*]`), N·m·s.
    pub wheel_momentum_nms: Vec<f64>,
}

impl Default for AttitudeConfig {
    fn default() -> Self {
        Self {
            q_a_i: [1.0, 0.0, 0.0, 0.0],
            tipoff_rate_degps: 1.78,
            tipoff_axis_a: [0.6, -0.48, 0.64],
            tipoff_omega_a_degps: None,
            wheel_momentum_nms: vec![0.0, 0.0, 0.0],
        }
    }
}

impl AttitudeConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        let qn = self.q_a_i.iter().map(|x| x * x).sum::<f64>().sqrt();
        check(&mut v, qn.is_finite() && qn > 1e-6, "q_a_i", || {
            "quaternion must be non-zero and finite".into()
        });
        check(
            &mut v,
            self.tipoff_rate_degps.is_finite()
                && self.tipoff_rate_degps >= 0.0
                && self.tipoff_rate_degps < 3600.0,
            "tipoff_rate_degps",
            || format!("must be in [0, 3600) deg/s, got {}", self.tipoff_rate_degps),
        );
        let an = Vector3::from(self.tipoff_axis_a).norm();
        check(
            &mut v,
            an.is_finite() && (an > 1e-9 || self.tipoff_rate_degps == 0.0),
            "tipoff_axis_a",
            || "must be a non-zero vector".into(),
        );
        for (i, w) in self.tipoff_omega_a_degps.iter().flatten().enumerate() {
            check(
                &mut v,
                w.is_finite() && w.abs() < 3600.0,
                &format!("tipoff_omega_a_degps[{i}]"),
                || format!("must be in (-3600, 3600) deg/s, got {w}"),
            );
        }
        for (i, h) in self.wheel_momentum_nms.iter().enumerate() {
            check(
                &mut v,
                h.is_finite(),
                &format!("wheel_momentum_nms[{i}]"),
                || "must be finite".into(),
            );
        }
        done(v)
    }
}

/// `[output]`
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OutputConfig {
    /// Truth CSV row interval, s (a multiple of the attitude step).
    pub truth_step_s: f64,
    /// Device telemetry CSV row interval, s (a multiple of the attitude step). Fault
    /// injections and clears are logged at the step they happen whatever this is.
    pub devices_step_s: f64,
}

impl Default for OutputConfig {
    fn default() -> Self {
        Self {
            truth_step_s: 1.0,
            devices_step_s: 1.0,
        }
    }
}

impl OutputConfig {
    pub fn validate(&self) -> Result<(), Issues> {
        let mut v = Issues::new();
        check(
            &mut v,
            self.truth_step_s.is_finite() && self.truth_step_s > 0.0,
            "truth_step_s",
            || "must be > 0".into(),
        );
        check(
            &mut v,
            self.devices_step_s.is_finite() && self.devices_step_s > 0.0,
            "devices_step_s",
            || "must be > 0".into(),
        );
        done(v)
    }
}

// ---------------------------------------------------------------------------------------------
// Loading: TOML → Config, with every error mapped to file, line and key.

/// A loaded configuration with the file it came from.
#[derive(Debug, Clone)]
pub struct LoadedConfig {
    pub config: Config,
    /// Directory of the file (relative paths in the config are relative to it; those a base
    /// file names are rewritten to be, see [`include`]).
    pub base_dir: std::path::PathBuf,
    pub file: String,
    /// The file and its bases, their texts: where each key was set.
    sources: include::Sources,
}

/// Sections only the daemon (`adcs-hil run`) reads: their defaults are not worth a note from
/// `simulate` or `check-config`.
pub const DAEMON_SECTIONS: &[&str] = &["links", "rt"];

impl LoadedConfig {
    /// An issue about `key` found after loading (e.g. while building the scenario from the
    /// files it names), located in the file that set the key (or the closest enclosing one).
    pub fn issue(&self, key: &str, message: &str) -> ConfigIssue {
        let at = self
            .sources
            .merged()
            .ok()
            .and_then(|d| locate_in(d.get_ref(), key))
            .map_or(0, |s| s.start);
        self.sources.issue(at, key.to_string(), message.to_string())
    }

    /// The base files this one stands on (`base = …`), nearest first; empty without a base.
    pub fn bases(&self) -> Vec<&str> {
        self.sources.files().skip(1).collect()
    }

    /// The simulation sections (not [`DAEMON_SECTIONS`]) that neither the file nor its bases
    /// write (taken from the built-in PicSat defaults), in schema order.
    pub fn defaulted_sections(&self) -> Vec<&'static str> {
        match self.sources.merged() {
            Ok(d) => absent_sections(d.get_ref()),
            Err(_) => absent_sections(&Default::default()),
        }
    }

    /// A note naming what the file leaves to the defaults (`None` if it writes every section).
    pub fn defaults_note(&self) -> Option<String> {
        let d = self.defaulted_sections();
        let empty = self.sources.merged().is_ok_and(|d| d.get_ref().is_empty());
        if d.is_empty() {
            None
        } else if empty {
            Some(format!(
                "{} sets nothing: every section is the built-in default (the PicSat scenario of hil-config/picsat.toml)",
                self.file
            ))
        } else {
            Some(format!(
                "{} leaves these sections to the built-in (PicSat) defaults: {}",
                self.file,
                d.join(", ")
            ))
        }
    }
}

impl LoadedConfig {
    /// The merged document (the file over its bases, `base` dropped) as a TOML table, every
    /// [`include::FILE_KEYS`] path made absolute: written out, it loads alone, from any
    /// directory, to the same config (a campaign's per-run `config.toml`).
    pub fn resolved_table(&self) -> Result<toml::Table, ConfigError> {
        let merged = self.sources.merged()?;
        let mut t =
            toml::Table::deserialize(toml::de::Deserializer::from(merged)).map_err(|e| {
                let (at, key, message) = deser_issue(None, &e);
                ConfigError::Invalid {
                    issues: vec![self.sources.issue(at, key, message)],
                }
            })?;
        for key in include::FILE_KEYS {
            let mut segs = key.split('.').peekable();
            let mut table = &mut t;
            while let Some(seg) = segs.next() {
                if segs.peek().is_none() {
                    if let Some(toml::Value::String(p)) = table.get_mut(seg) {
                        if !p.is_empty() && Path::new(p.as_str()).is_relative() {
                            let abs = self.base_dir.join(p.as_str());
                            *p = std::fs::canonicalize(&abs)
                                .unwrap_or(abs)
                                .to_string_lossy()
                                .into_owned();
                        }
                    }
                } else {
                    match table.get_mut(seg) {
                        Some(toml::Value::Table(sub)) => table = sub,
                        _ => break,
                    }
                }
            }
        }
        Ok(t)
    }
}

/// Deserialises and validates a config held as a TOML table (e.g. a resolved config with a
/// campaign's dispersed values in it): the issues carry their dotted keys and `file`, but no
/// line (the table has no text); the caller locates them in its own file.
pub fn from_table(t: &toml::Table, file: &str) -> Result<Config, ConfigError> {
    let issue = |key: String, message: String| ConfigIssue {
        file: file.to_string(),
        line: 0,
        column: 0,
        key,
        message,
    };
    let c = Config::deserialize(toml::Value::Table(t.clone())).map_err(|e| {
        let raw = e.message().trim().to_string();
        ConfigError::Invalid {
            issues: vec![issue("(document)".into(), raw)],
        }
    })?;
    c.validate().map_err(|v| ConfigError::Invalid {
        issues: v.into_iter().map(|(k, m)| issue(k, m)).collect(),
    })?;
    Ok(c)
}

/// The simulation sections of [`Config::SECTIONS`] (not [`DAEMON_SECTIONS`]) that `text` does
/// not write (a base it names is not read: see [`LoadedConfig::defaulted_sections`]).
pub fn defaulted_sections(text: &str) -> Vec<&'static str> {
    match toml::de::DeTable::parse(text) {
        Ok(d) => absent_sections(d.get_ref()),
        Err(_) => absent_sections(&Default::default()),
    }
}

fn absent_sections(doc: &toml::de::DeTable) -> Vec<&'static str> {
    Config::SECTIONS
        .iter()
        .copied()
        .filter(|s| !DAEMON_SECTIONS.contains(s) && !doc.contains_key(*s))
        .collect()
}

/// Reads, parses and validates a config file (and the bases it names: [`include`]).
pub fn load(path: &Path) -> Result<LoadedConfig, ConfigError> {
    let file = path.display().to_string();
    let text = builtin::read(path).map_err(|message| ConfigError::Io {
        file: file.clone(),
        message,
    })?;
    let (config, sources) = parse(path, text)?;
    Ok(LoadedConfig {
        config,
        base_dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
        file,
        sources,
    })
}

/// Parses and validates config text; `file` is used in messages (and a `base` it names is
/// read relative to `file`'s directory).
pub fn from_str(text: &str, file: &str) -> Result<Config, ConfigError> {
    parse(Path::new(file), text.to_string()).map(|(c, _)| c)
}

/// The text of the file at `path`, with its bases, merged, deserialised and validated.
fn parse(path: &Path, text: String) -> Result<(Config, include::Sources), ConfigError> {
    let sources = include::Sources::read(path, text)?;
    let config = match Config::deserialize(toml::de::Deserializer::from(sources.merged()?)) {
        Ok(c) => c,
        Err(e) => {
            let doc = sources.merged()?;
            let (at, key, message) = deser_issue(Some(doc.get_ref()), &e);
            return Err(ConfigError::Invalid {
                issues: vec![sources.issue(at, key, message)],
            });
        }
    };
    if let Err(issues) = config.validate() {
        let doc = sources.merged()?;
        let issues = issues
            .into_iter()
            .map(|(key, message)| {
                let at = locate_in(doc.get_ref(), &key).map_or(0, |s| s.start);
                sources.issue(at, key, message)
            })
            .collect();
        return Err(ConfigError::Invalid { issues });
    }
    Ok((config, sources))
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |p| offset - p - 1) + 1;
    (line, col)
}

/// Splits `a.b[2].c` into segments `a`, `b`, `[2]`, `c`.
fn key_segments(key: &str) -> Vec<Result<&str, usize>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        let (name, mut rest) = match part.find('[') {
            Some(p) => (&part[..p], &part[p..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            out.push(Ok(name));
        }
        while let Some(end) = rest.find(']') {
            if let Ok(i) = rest[1..end].parse::<usize>() {
                out.push(Err(i));
            }
            rest = &rest[end + 1..];
        }
    }
    out
}

/// The span of the key at a dotted path (`spacecraft.wheels[1].axis_s`) in the TOML text: the
/// key itself if present, else the closest enclosing key or table. `None` if the text does not
/// parse or nothing of the path is present.
pub fn locate(text: &str, key: &str) -> Option<Range<usize>> {
    locate_in(toml::de::DeTable::parse(text).ok()?.get_ref(), key)
}

/// [`locate`] in a parsed (or merged) document.
fn locate_in(doc: &toml::de::DeTable, key: &str) -> Option<Range<usize>> {
    use toml::de::{DeTable, DeValue};
    let mut table: &DeTable = doc;
    let mut value: Option<&DeValue> = None;
    let mut best: Option<Range<usize>> = None;
    for seg in key_segments(key) {
        match seg {
            Ok(name) => {
                let t = match value {
                    None => table,
                    Some(DeValue::Table(t)) => t,
                    _ => return best,
                };
                let Some((k, v)) = t.iter().find(|(k, _)| k.get_ref().as_ref() == name) else {
                    return best;
                };
                best = Some(k.span());
                table = t;
                value = Some(v.get_ref());
            }
            Err(i) => match value {
                Some(DeValue::Array(a)) => {
                    let Some(el) = a.get(i) else { return best };
                    // for an array of tables the element span is its header/body
                    best = Some(el.span());
                    value = Some(el.get_ref());
                }
                _ => return best,
            },
        }
    }
    best
}

/// The dotted path of the innermost key whose span contains `offset` (for serde errors, which
/// carry only a span).
fn path_at(doc: &toml::de::DeTable, span: &Range<usize>) -> Option<String> {
    use toml::de::{DeTable, DeValue};
    fn walk(t: &DeTable, prefix: &str, span: &Range<usize>, best: &mut Option<String>) {
        for (k, v) in t.iter() {
            let path = if prefix.is_empty() {
                k.get_ref().to_string()
            } else {
                format!("{prefix}.{}", k.get_ref())
            };
            let ks = k.span();
            let vs = v.span();
            if (ks.start <= span.start && span.start < ks.end.max(ks.start + 1))
                || (vs.start <= span.start && span.end <= vs.end)
            {
                *best = Some(path.clone());
            }
            match v.get_ref() {
                DeValue::Table(sub) => walk(sub, &path, span, best),
                DeValue::Array(a) => {
                    for (i, el) in a.iter().enumerate() {
                        let p = format!("{path}[{i}]");
                        let es = el.span();
                        if es.start <= span.start && span.end <= es.end {
                            *best = Some(p.clone());
                        }
                        if let DeValue::Table(sub) = el.get_ref() {
                            walk(sub, &p, span, best);
                        }
                    }
                }
                _ => {}
            }
        }
    }
    let mut best = None;
    walk(doc, "", span, &mut best);
    best
}

/// Levenshtein distance (small strings only).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            cur.push(
                (prev[j] + usize::from(ca != *cb))
                    .min(prev[j + 1] + 1)
                    .min(cur[j] + 1),
            );
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The known key meant by an unknown one: first a key that is the unknown one plus a unit
/// suffix (`mass` → `mass_kg`), else the nearest by edit distance (≤ 3).
pub fn suggest<'a>(unknown: &str, expected: &[&'a str]) -> Option<&'a str> {
    if let Some(k) = expected
        .iter()
        .find(|k| k.starts_with(unknown) && k[unknown.len()..].starts_with('_'))
    {
        return Some(k);
    }
    expected
        .iter()
        .map(|k| (edit_distance(unknown, k), *k))
        .filter(|(d, _)| *d <= 3)
        .min()
        .map(|(_, k)| k)
}

/// A TOML parse/deserialise error as the offset, key and message of an issue (`doc`: the
/// document that was deserialised, to name the key at the error's span; `None` for a parse
/// error).
fn deser_issue(doc: Option<&toml::de::DeTable>, e: &toml::de::Error) -> (usize, String, String) {
    let span = e.span().unwrap_or(0..0);
    let raw = e.message().trim().to_string();
    let mut key = doc.and_then(|d| path_at(d, &span)).unwrap_or_default();
    let mut message = raw.clone();
    if let Some(rest) = raw.strip_prefix("unknown field `") {
        // serde: "unknown field `x`, expected one of `a`, `b`" (or "expected `a`", "there are no fields")
        let ticks: Vec<&str> = raw.split('`').skip(1).step_by(2).collect();
        let unknown = rest.split('`').next().unwrap_or("");
        let expected: Vec<&str> = ticks.iter().skip(1).copied().collect();
        // key: the parent path plus the unknown name (path_at finds the unknown key itself)
        if !key.ends_with(unknown) {
            key = if key.is_empty() {
                unknown.to_string()
            } else {
                format!("{key}.{unknown}")
            };
        }
        message = match suggest(unknown, &expected) {
            Some(s) if s.starts_with(unknown) => format!(
                "unknown key `{unknown}`: every value carries its unit in its key; did you mean `{s}`?"
            ),
            Some(s) => format!("unknown key `{unknown}`; did you mean `{s}`?"),
            None if expected.is_empty() => format!("unknown key `{unknown}`: this table takes no keys"),
            None => format!("unknown key `{unknown}`; known keys here: {}", expected.join(", ")),
        };
    } else if key.is_empty() {
        key = "(document)".into();
    }
    (span.start, key, message)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate() {
        Config::default().validate().unwrap();
    }

    #[test]
    fn epoch_is_utc() {
        assert_eq!(
            ScenarioConfig::default().epoch().unwrap(),
            hifitime::Epoch::from_gregorian_utc_hms(2018, 1, 22, 0, 0, 0)
        );
    }

    #[test]
    fn suggestions() {
        assert_eq!(
            suggest("mass", &["inertia_s_kgm2", "mass_kg"]),
            Some("mass_kg")
        );
        assert_eq!(
            suggest("mas_kg", &["inertia_s_kgm2", "mass_kg"]),
            Some("mass_kg")
        );
        assert_eq!(suggest("colour", &["inertia_s_kgm2", "mass_kg"]), None);
    }

    #[test]
    fn locate_finds_nested_keys() {
        let t = "[spacecraft]\nmass_kg = 1\n\n[[spacecraft.wheels]]\naxis_s = [1,0,0]\n[[spacecraft.wheels]]\naxis_s = [0,1,0]\n";
        let s = locate(t, "spacecraft.wheels[1].axis_s").unwrap();
        assert_eq!(line_col(t, s.start).0, 7);
        let s = locate(t, "spacecraft.mass_kg").unwrap();
        assert_eq!(line_col(t, s.start), (2, 1));
        // absent key: the closest enclosing one
        let s = locate(t, "spacecraft.com_s_m").unwrap_or(0..0);
        assert_eq!(line_col(t, s.start).0, 1);
    }
}
