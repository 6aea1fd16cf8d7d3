//! From a validated [`Config`] to running models: the Earth orientation, the initial orbit, the
//! list of accelerations (gravity, third bodies, drag and SRP), the environment models
//! (atmosphere with space weather, IGRF, eclipse, disturbance torques), the orbit propagator and
//! the multi-rate [`Plant`]. Shared by the `propagate` and `simulate` commands (and, later, the
//! daemon).
//!
//! Files named by the config (space weather, IGRF coefficients, gravity field) are read and
//! checked here, at build time: a space-weather file that does not cover the scenario span, a
//! truncated coefficient file or a degree the file does not provide is a [`ScenarioError`]
//! naming the config key (with file and line through [`build_loaded`]).

use crate::config::{
    Config, ConfigIssue, ForcesConfig, FramesConfig, GravityModelConfig, LoadedConfig,
};
use crate::constants::{GM_EARTH_EGM2008_M3S2, GM_MOON_M3S2, GM_SUN_M3S2, WGS84_A_M};
use crate::dynamics::ambient::AmbientModel;
use crate::dynamics::attitude::{AttitudeState, MAX_WHEELS};
use crate::dynamics::disturbances::DisturbanceModel;
use crate::dynamics::forces::{
    Body, EarthGravity, SurfaceForceAcceleration, SurfaceForces, ThirdBody,
};
use crate::dynamics::kepler::{state_from_elements, KeplerElements};
use crate::dynamics::orbit::{Acceleration, EarthContext, OrbitError, OrbitPropagator, OrbitState};
use crate::dynamics::plant::{Plant, PlantError};
use crate::dynamics::spacecraft::{Spacecraft, SpacecraftError};
use crate::dynamics::surfaces::SurfaceModel;
use crate::env::atmosphere::{Atmosphere, AtmosphereConfig, AtmosphereError};
use crate::env::gravity::{GravityCoefficients, GravityError, GravityField, GravityKind};
use crate::env::magnetic::{Igrf, MagneticFieldConfig};
use crate::frames::{EarthOrientation, EarthRotationModel};
use crate::time::Eop;
use crate::tle::Tle;
use hifitime::Epoch;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::path::Path;

/// Errors building a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("epoch `{0}`: {1}")]
    Epoch(String, String),
    #[error(transparent)]
    Gravity(#[from] GravityError),
    #[error(transparent)]
    Orbit(#[from] OrbitError),
    #[error(transparent)]
    Plant(#[from] PlantError),
    #[error(transparent)]
    Spacecraft(#[from] SpacecraftError),
    #[error("TLE: {0}")]
    Tle(String),
    #[error("{0}")]
    Invalid(String),
    /// A problem with the value of a config key found while building (a file it names, or a
    /// value that only the file can refute).
    #[error("{key}: {message}")]
    Key { key: String, message: String },
    /// The same, located in the config file.
    #[error("{0}")]
    Located(ConfigIssue),
}

impl ScenarioError {
    fn key(key: impl Into<String>, message: impl std::fmt::Display) -> Self {
        ScenarioError::Key {
            key: key.into(),
            message: message.to_string(),
        }
    }

    fn keys(prefix: &str, issues: Vec<(String, String)>) -> Self {
        let (k, m) = issues
            .into_iter()
            .next()
            .unwrap_or_else(|| (String::new(), "invalid".into()));
        let key = if k.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{k}")
        };
        ScenarioError::Key { key, message: m }
    }
}

/// ISO 8601 UTC epoch (another time scale, or a year outside the simulator's span, is refused:
/// [`crate::config::parse_utc_epoch`]).
pub fn parse_epoch(s: &str) -> Result<Epoch, ScenarioError> {
    crate::config::parse_utc_epoch(s).map_err(|e| ScenarioError::Epoch(s.to_string(), e))
}

/// The Earth orientation of a `[frames]` section (the default when `None`).
pub fn earth_orientation(frames: Option<&FramesConfig>) -> Result<EarthOrientation, ScenarioError> {
    let d = FramesConfig::default();
    let f = frames.unwrap_or(&d);
    let model = match f.earth_rotation.as_str() {
        "iau2006-cio" => EarthRotationModel::Iau2006Cio,
        "era-only" => EarthRotationModel::EraOnly,
        "gmst-a3a4" => EarthRotationModel::GmstA3A4,
        other => {
            return Err(ScenarioError::Invalid(format!(
                "frames.earth_rotation `{other}`"
            )))
        }
    };
    let eop = match f.eop.as_str() {
        "vendored" => Eop::vendored(),
        "zero" => Eop::zero(),
        other => return Err(ScenarioError::Invalid(format!("frames.eop `{other}`"))),
    };
    Ok(EarthOrientation::new(eop, model))
}

/// A GCRF state from arrays.
pub fn state_from_vectors(r_gcrf_m: [f64; 3], v_gcrf_mps: [f64; 3]) -> OrbitState {
    OrbitState {
        r_gcrf_m: Vector3::from(r_gcrf_m),
        v_gcrf_mps: Vector3::from(v_gcrf_mps),
    }
}

/// SGP4 state of a TLE at `epoch` (default: the TLE epoch), in GCRF.
pub fn state_from_tle(
    line1: &str,
    line2: &str,
    epoch: Option<&str>,
    earth: &EarthOrientation,
) -> Result<(Epoch, OrbitState), ScenarioError> {
    let tle = Tle::parse(line1, line2).map_err(|e| ScenarioError::Tle(e.to_string()))?;
    let epoch = match epoch {
        Some(e) => parse_epoch(e)?,
        None => tle.epoch(),
    };
    let (r, v) = tle
        .state_gcrf(epoch, earth)
        .map_err(|e| ScenarioError::Tle(e.to_string()))?;
    Ok((
        epoch,
        OrbitState {
            r_gcrf_m: r,
            v_gcrf_mps: v,
        },
    ))
}

/// The initial orbit of a config at its epoch.
pub fn initial_orbit(
    c: &Config,
    epoch: Epoch,
    earth: &EarthOrientation,
) -> Result<OrbitState, ScenarioError> {
    if let Some(k) = &c.orbit.keplerian {
        let el = KeplerElements {
            a_m: WGS84_A_M + k.altitude_m,
            e: k.eccentricity,
            i_rad: k.inclination_deg.to_radians(),
            raan_rad: k.raan_deg.to_radians(),
            argp_rad: k.arg_perigee_deg.to_radians(),
            nu_rad: k.true_anomaly_deg.to_radians(),
        };
        let (r, v) = state_from_elements(&el, GM_EARTH_EGM2008_M3S2);
        return Ok(OrbitState {
            r_gcrf_m: r,
            v_gcrf_mps: v,
        });
    }
    if let Some(s) = &c.orbit.state {
        return Ok(state_from_vectors(s.r_gcrf_m, s.v_gcrf_mps));
    }
    if let Some(t) = &c.orbit.tle {
        let tle = Tle::parse(&t.line1, &t.line2).map_err(|e| ScenarioError::Tle(e.to_string()))?;
        let (r, v) = tle
            .state_gcrf(epoch, earth)
            .map_err(|e| ScenarioError::Tle(e.to_string()))?;
        return Ok(OrbitState {
            r_gcrf_m: r,
            v_gcrf_mps: v,
        });
    }
    Err(ScenarioError::Invalid("orbit: no initial orbit".into()))
}

/// The Earth gravity field of a `[forces]` section (`base_dir` resolves `gravity_file`).
pub fn gravity_field(f: &ForcesConfig, base_dir: &Path) -> Result<GravityField, ScenarioError> {
    let coeffs = if f.gravity_file.is_empty() {
        GravityCoefficients::egm2008_70()?
    } else {
        GravityCoefficients::from_path(&base_dir.join(&f.gravity_file))
            .map_err(|e| ScenarioError::key("forces.gravity_file", e))?
    };
    let kind = match f.gravity {
        GravityModelConfig::PointMass => GravityKind::PointMass,
        GravityModelConfig::J2 => GravityKind::J2,
        GravityModelConfig::Harmonics => GravityKind::Harmonics {
            degree: f.gravity_degree,
            order: f.gravity_order,
        },
    };
    Ok(GravityField::from_coefficients(&coeffs, kind)?)
}

/// The gravitational accelerations of a `[forces]` section (eq. 3-4): Earth gravity, then Sun
/// and Moon (eq. A26). `drag` and `srp` are not read here: they need the spacecraft and the
/// atmosphere ([`surface_acceleration`], [`orbit_model`]).
pub fn accelerations(
    f: &ForcesConfig,
    base_dir: &Path,
) -> Result<Vec<Box<dyn Acceleration>>, ScenarioError> {
    let mut v: Vec<Box<dyn Acceleration>> =
        vec![Box::new(EarthGravity::new(gravity_field(f, base_dir)?))];
    if f.sun {
        v.push(Box::new(ThirdBody {
            body: Body::Sun,
            gm_m3s2: GM_SUN_M3S2,
        }));
    }
    if f.moon {
        v.push(Box::new(ThirdBody {
            body: Body::Moon,
            gm_m3s2: GM_MOON_M3S2,
        }));
    }
    Ok(v)
}

/// An orbit propagator with the standard environment.
pub fn propagator(
    epoch: Epoch,
    state: OrbitState,
    step_s: f64,
    accels: Vec<Box<dyn Acceleration>>,
    earth: EarthOrientation,
    mass_kg: f64,
) -> Result<OrbitPropagator<EarthContext>, ScenarioError> {
    Ok(OrbitPropagator::new(
        epoch,
        state,
        step_s,
        accels,
        EarthContext::new(earth),
        mass_kg,
    )?)
}

/// The initial attitude of a config: `q_a_i`, tip-off rate along its axis (or per axis:
/// `tipoff_omega_a_degps`), wheel momenta.
pub fn initial_attitude(c: &Config) -> AttitudeState {
    let a = &c.attitude;
    let q = UnitQuaternion::new_normalize(Quaternion::new(
        a.q_a_i[0], a.q_a_i[1], a.q_a_i[2], a.q_a_i[3],
    ));
    let axis = Vector3::from(a.tipoff_axis_a);
    let omega = if let Some(w) = a.tipoff_omega_a_degps {
        Vector3::from(w).map(f64::to_radians)
    } else if a.tipoff_rate_degps == 0.0 {
        Vector3::zeros()
    } else {
        axis.normalize() * a.tipoff_rate_degps.to_radians()
    };
    let mut h = [0.0; MAX_WHEELS];
    for (hi, x) in h.iter_mut().zip(a.wheel_momentum_nms.iter()) {
        *hi = *x;
    }
    AttitudeState {
        q_a_i: q,
        omega_a_radps: omega,
        h_wheels_nms: h,
    }
}

/// The atmosphere of an `[atmosphere]` section (reads a space-weather file relative to
/// `base_dir`).
pub fn atmosphere(a: &AtmosphereConfig, base_dir: &Path) -> Result<Atmosphere, ScenarioError> {
    Atmosphere::from_config(a, base_dir).map_err(|e| match e {
        AtmosphereError::SpaceWeather(e) => {
            let key = if a.space_weather.file.is_some() {
                "atmosphere.space_weather.file"
            } else {
                "atmosphere.space_weather"
            };
            ScenarioError::key(key, e)
        }
        e => ScenarioError::key("atmosphere", e),
    })
}

/// Refuses a space-weather file that does not cover `[epoch, epoch + duration_s]` (a gap, or
/// days before or after the file), naming the first missing day.
pub fn check_space_weather(
    atm: &Atmosphere,
    epoch: Epoch,
    duration_s: f64,
) -> Result<(), ScenarioError> {
    let end = epoch + hifitime::Duration::from_seconds(duration_s.max(0.0));
    atm.space_weather().check_span(epoch, end).map_err(|e| {
        ScenarioError::key(
            "atmosphere.space_weather.file",
            format!("does not cover the scenario ({epoch} + {duration_s} s): {e}"),
        )
    })
}

/// The IGRF model of an `[environment.magnetic]` section (a coefficient file relative to
/// `base_dir`; a truncated file, or a degree the file does not provide, is an error naming the
/// key).
pub fn magnetic_field(m: &MagneticFieldConfig, base_dir: &Path) -> Result<Igrf, ScenarioError> {
    let model = match &m.coefficients_file {
        Some(p) => Igrf::from_shc_file(&base_dir.join(p))
            .map_err(|e| ScenarioError::key("environment.magnetic.coefficients_file", e))?,
        None => Igrf::igrf14(),
    };
    model
        .with_degree(m.degree)
        .map_err(|e| ScenarioError::key("environment.magnetic.degree", e))
}

/// The panel model of a config: `[surfaces]` about `spacecraft.com_s_m`.
pub fn surface_model(c: &Config) -> Result<SurfaceModel, ScenarioError> {
    SurfaceModel::from_config(&c.surfaces, Vector3::from(c.spacecraft.com_s_m))
        .map_err(|e| ScenarioError::keys("surfaces", e))
}

/// The drag/SRP acceleration of a config (`forces.drag`, `forces.srp` on the `[surface_forces]`
/// geometry), or `None` if both are off.
pub fn surface_acceleration(
    c: &Config,
    sc: &Spacecraft,
) -> Result<Option<SurfaceForceAcceleration>, ScenarioError> {
    if !(c.forces.drag || c.forces.srp) {
        return Ok(None);
    }
    let forces = SurfaceForces::new(
        &c.surface_forces,
        surface_model(c)?,
        c.environment.solar_pressure,
    )
    .map_err(|e| ScenarioError::keys("surface_forces", e))?
    .with_terms(c.forces.drag, c.forces.srp);
    Ok(Some(SurfaceForceAcceleration::new(forces, sc.q_a_s)))
}

/// The orbit's accelerations (eq. 4: gravity, third bodies, drag, SRP) and the environment
/// that feeds them (with the atmosphere when drag is on, the configured eclipse shape).
pub fn orbit_model(
    c: &Config,
    base_dir: &Path,
    sc: &Spacecraft,
    earth: crate::frames::EarthOrientation,
    atm: &Atmosphere,
) -> Result<(Vec<Box<dyn Acceleration>>, EarthContext), ScenarioError> {
    let mut accels = accelerations(&c.forces, base_dir)?;
    let mut env = EarthContext::new(earth).with_earth_shape(c.environment.eclipse.earth_shape);
    if let Some(a) = surface_acceleration(c, sc)? {
        accels.push(Box::new(a));
    }
    if c.forces.drag {
        env = env.with_atmosphere(atm.clone());
    }
    Ok((accels, env))
}

/// The environment and disturbance models of the attitude step.
pub fn ambient_model(
    c: &Config,
    base_dir: &Path,
    sc: &Spacecraft,
    earth: crate::frames::EarthOrientation,
    atm: Atmosphere,
) -> Result<AmbientModel, ScenarioError> {
    let igrf = magnetic_field(&c.environment.magnetic, base_dir)?;
    let dist = DisturbanceModel::new(
        &c.disturbances,
        surface_model(c)?,
        c.environment.solar_pressure,
        sc.inertia_a_kgm2,
        sc.q_a_s,
    )
    .map_err(|e| ScenarioError::keys("disturbances", e))?;
    Ok(AmbientModel::new(
        earth,
        igrf,
        c.environment.eclipse.clone(),
        atm,
        dist,
        sc.q_a_s,
    ))
}

/// [`build_plant_for`] over the config's own `scenario.duration_s`.
pub fn build_plant(
    c: &Config,
    base_dir: &Path,
) -> Result<(Spacecraft, Plant<EarthContext>), ScenarioError> {
    build_plant_for(c, base_dir, c.scenario.duration_s)
}

/// [`build_plant_for`] for a loaded file, with errors about a key located in it
/// ([`ScenarioError::Located`]: file, line and key).
pub fn build_loaded(
    l: &LoadedConfig,
    duration_s: f64,
) -> Result<(Spacecraft, Plant<EarthContext>), ScenarioError> {
    build_plant_for(&l.config, &l.base_dir, duration_s).map_err(|e| l.locate_error(e))
}

impl LoadedConfig {
    /// A [`ScenarioError::Key`] turned into [`ScenarioError::Located`] (the key's line in the
    /// file, or the base, that set it); other errors unchanged.
    pub fn locate_error(&self, e: ScenarioError) -> ScenarioError {
        match e {
            ScenarioError::Key { key, message } => {
                ScenarioError::Located(self.issue(&key, &message))
            }
            e => e,
        }
    }
}

/// Where a config starts: its epoch, the Earth orientation of its `[frames]` and the initial
/// orbit state at the epoch.
fn start(
    c: &Config,
) -> Result<(Epoch, crate::frames::EarthOrientation, OrbitState), ScenarioError> {
    let epoch = c
        .scenario
        .epoch()
        .map_err(|m| ScenarioError::Epoch(c.scenario.epoch_utc.clone(), m))?;
    let earth = earth_orientation(Some(&c.frames))?;
    let state = initial_orbit(c, epoch, &earth)?;
    Ok((epoch, earth, state))
}

/// The orbit propagator of a config from its initial state: the forces of [`orbit_model`] at
/// the config's orbit step (the one build `simulate`'s plant and `propagate` share).
fn orbit_propagator(
    c: &Config,
    base_dir: &Path,
    sc: &Spacecraft,
    epoch: Epoch,
    state: OrbitState,
    earth: crate::frames::EarthOrientation,
    atm: &Atmosphere,
) -> Result<OrbitPropagator<EarthContext>, ScenarioError> {
    let (accels, env) = orbit_model(c, base_dir, sc, earth, atm)?;
    Ok(OrbitPropagator::new(
        epoch,
        state,
        c.integration.orbit_step_s,
        accels,
        env,
        sc.mass_kg,
    )?)
}

/// The spacecraft and the plant of a validated config, with the full environment: the orbit
/// with drag/SRP as configured, and the attitude with the environment sample and the
/// disturbance torques (eq. 13). Files are read and the space weather is checked to cover
/// `duration_s` from the epoch.
pub fn build_plant_for(
    c: &Config,
    base_dir: &Path,
    duration_s: f64,
) -> Result<(Spacecraft, Plant<EarthContext>), ScenarioError> {
    let (epoch, earth, state) = start(c)?;
    let sc = Spacecraft::from_config(&c.spacecraft, &c.devices)?;
    let atm = atmosphere(&c.atmosphere, base_dir)?;
    check_space_weather(&atm, epoch, duration_s)?;
    let orbit = orbit_propagator(c, base_dir, &sc, epoch, state, earth.clone(), &atm)?;
    let body = sc.rigid_body().map_err(SpacecraftError::from)?;
    let ambient = ambient_model(c, base_dir, &sc, earth, atm)?;
    let plant = Plant::new(
        orbit,
        body,
        initial_attitude(c),
        c.integration.attitude_step_s,
        sc.mass_kg,
    )?
    .with_ambient(ambient)?;
    Ok((sc, plant))
}

// ---------------------------------------------------------------------------------------------
// Domains and the one build of `check-config`, `simulate` and `propagate`.

/// The key naming the initial orbit of a config (where a problem with the start is reported).
fn orbit_key(c: &Config) -> &'static str {
    if c.orbit.state.is_some() {
        "orbit.state.r_gcrf_m"
    } else if c.orbit.tle.is_some() {
        "orbit.tle.line2"
    } else {
        "orbit.keplerian.altitude_m"
    }
}

/// Checks the start and the span `[epoch, epoch + duration_s]` against the models' domains
/// (`env::domain`): the initial state (inside the Earth, sub-orbital, escaping, beyond the
/// Earth-centred models: [`crate::config::check_orbit_state`]), SGP4 from the TLE epoch, IGRF's
/// epochs (when `magnetic`), the EOP table. Errors name the key; the warnings (legitimate
/// extrapolations) are returned for the run summary.
pub fn check_domains(
    c: &Config,
    base_dir: &Path,
    duration_s: f64,
    state: &OrbitState,
    earth: &EarthOrientation,
    magnetic: bool,
) -> Result<Vec<String>, ScenarioError> {
    use crate::env::domain;
    let mut warnings = Vec::new();
    let epoch = c
        .scenario
        .epoch()
        .map_err(|m| ScenarioError::key("scenario.epoch_utc", m))?;
    crate::config::check_orbit_state(
        &state.r_gcrf_m,
        &state.v_gcrf_mps,
        GM_EARTH_EGM2008_M3S2,
        c.orbit.allow_reentry_or_escape,
    )
    .map_err(|m| ScenarioError::key(orbit_key(c), format!("the initial state {m}")))?;
    if let Some(t) = &c.orbit.tle {
        let tle = Tle::parse(&t.line1, &t.line2).map_err(|e| ScenarioError::Tle(e.to_string()))?;
        if let Some(w) = domain::check_sgp4_span(tle.epoch(), epoch)
            .map_err(|e| ScenarioError::key("orbit.tle.line1", e))?
        {
            warnings.push(w);
        }
    }
    let end = epoch + hifitime::Duration::from_seconds(duration_s.max(0.0));
    if magnetic {
        let igrf = magnetic_field(&c.environment.magnetic, base_dir)?;
        for (key, e) in [("scenario.epoch_utc", epoch), ("scenario.duration_s", end)] {
            let dy = crate::env::magnetic::decimal_year(e);
            match domain::check_igrf_year(dy, igrf.epoch_range()) {
                Ok(Some(w)) => {
                    if !warnings.contains(&w) && !warnings.iter().any(|x| x.starts_with("IGRF")) {
                        warnings.push(w);
                    }
                }
                Ok(None) => {}
                Err(m) => {
                    let at = if key == "scenario.epoch_utc" {
                        format!("the start {epoch}")
                    } else {
                        format!("the end of the run {end}")
                    };
                    return Err(ScenarioError::key(key, format!("{at}: {m}")));
                }
            }
        }
    }
    if let Some(w) = domain::eop_warning(earth.eop(), epoch, end) {
        warnings.push(w);
    }
    Ok(warnings)
}

/// A plant built for a run, with the warnings of its build (models extrapolated).
pub struct BuiltPlant {
    pub spacecraft: Spacecraft,
    pub plant: Plant<EarthContext>,
    /// One line per model used outside its core domain (see `env::domain`).
    pub warnings: Vec<String>,
}

/// Everything `simulate` builds before its first step, for a loaded file: the domain checks
/// ([`check_domains`]), the plant with its environment ([`build_plant_for`]; files read, the
/// space weather checked) — errors about a key located in the file. `check-config` calls the
/// same function (and the devices after it: `Simulation::from_parts`), so "ok" means the run
/// starts.
pub fn build_for_run(l: &LoadedConfig, duration_s: f64) -> Result<BuiltPlant, ScenarioError> {
    let c = &l.config;
    let run = || -> Result<BuiltPlant, ScenarioError> {
        let epoch = c
            .scenario
            .epoch()
            .map_err(|m| ScenarioError::key("scenario.epoch_utc", m))?;
        let earth = earth_orientation(Some(&c.frames))?;
        let state = initial_orbit(c, epoch, &earth).map_err(|e| match e {
            ScenarioError::Tle(m) => ScenarioError::key(orbit_key(c), m),
            e => e,
        })?;
        let warnings = check_domains(c, &l.base_dir, duration_s, &state, &earth, true)?;
        let (spacecraft, plant) = build_plant_for(c, &l.base_dir, duration_s)?;
        Ok(BuiltPlant {
            spacecraft,
            plant,
            warnings,
        })
    };
    run().map_err(|e| l.locate_error(e))
}

/// The orbit propagator of a config, as `propagate` runs it: the config's epoch, initial orbit,
/// forces (drag/SRP on its `[surface_forces]` geometry and `[atmosphere]`) and orbit step, the
/// start and span checked against the domains (IGRF is not used: not checked). Returns the
/// propagator and the warnings.
pub fn build_orbit(
    c: &Config,
    base_dir: &Path,
    duration_s: f64,
) -> Result<(OrbitPropagator<EarthContext>, Vec<String>), ScenarioError> {
    let (epoch, earth, state) = start(c)?;
    let warnings = check_domains(c, base_dir, duration_s, &state, &earth, false)?;
    let sc = Spacecraft::from_config(&c.spacecraft, &c.devices)?;
    let atm = atmosphere(&c.atmosphere, base_dir)?;
    if c.forces.drag {
        check_space_weather(&atm, epoch, duration_s)?;
    }
    let orbit = orbit_propagator(c, base_dir, &sc, epoch, state, earth, &atm)?;
    Ok((orbit, warnings))
}
