//! From a validated [`Config`] to running models: the Earth orientation, the initial orbit, the
//! list of accelerations, the orbit propagator and the multi-rate [`Plant`]. Shared by the
//! `propagate` and `simulate` commands (and, later, the daemon).

use crate::config::{Config, ForcesConfig, FramesConfig, GravityModelConfig, WGS84_A_M};
use crate::dynamics::attitude::{AttitudeState, MAX_WHEELS};
use crate::dynamics::kepler::{state_from_elements, KeplerElements};
use crate::dynamics::orbit::{
    Acceleration, Body, EarthEnvironment, EarthGravity, OrbitError, OrbitPropagator, OrbitState,
    ThirdBody,
};
use crate::dynamics::plant::{Plant, PlantError};
use crate::dynamics::spacecraft::{Spacecraft, SpacecraftError};
use crate::env::ephemeris::{GM_MOON_M3S2, GM_SUN_M3S2};
use crate::env::gravity::{GravityCoefficients, GravityError, GravityField, GravityKind};
use crate::frames::{EarthOrientation, EarthRotationModel};
use crate::time::Eop;
use crate::tle::Tle;
use hifitime::Epoch;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::path::Path;

/// μ used for Keplerian elements ↔ state (the EGM2008 / Orekit-reference value), m³/s².
pub const MU_EARTH_M3S2: f64 = 3.986004415e14;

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
    #[error("{0} is not available yet: {1}")]
    NotAvailable(&'static str, &'static str),
    #[error("TLE: {0}")]
    Tle(String),
    #[error("{0}")]
    Invalid(String),
}

/// ISO 8601 UTC epoch.
pub fn parse_epoch(s: &str) -> Result<Epoch, ScenarioError> {
    use std::str::FromStr;
    Epoch::from_str(s.trim()).map_err(|e| ScenarioError::Epoch(s.to_string(), e.to_string()))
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
        let (r, v) = state_from_elements(&el, MU_EARTH_M3S2);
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
        GravityCoefficients::from_path(&base_dir.join(&f.gravity_file))?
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

/// The accelerations of a `[forces]` section (eq. 3-4): Earth gravity, then Sun and Moon
/// (eq. A26). Drag and SRP are refused until their models exist.
pub fn accelerations(
    f: &ForcesConfig,
    base_dir: &Path,
) -> Result<Vec<Box<dyn Acceleration>>, ScenarioError> {
    if f.drag {
        return Err(ScenarioError::NotAvailable(
            "atmospheric drag",
            "it needs the NRLMSISE-00 atmosphere model of a later issue",
        ));
    }
    if f.srp {
        return Err(ScenarioError::NotAvailable(
            "solar radiation pressure",
            "it needs the SRP/eclipse model of a later issue",
        ));
    }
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
) -> Result<OrbitPropagator<EarthEnvironment>, ScenarioError> {
    Ok(OrbitPropagator::new(
        epoch,
        state,
        step_s,
        accels,
        EarthEnvironment::new(earth),
        mass_kg,
    )?)
}

/// The initial attitude of a config: `q_a_i`, tip-off rate along its axis, wheel momenta.
pub fn initial_attitude(c: &Config) -> AttitudeState {
    let a = &c.attitude;
    let q = UnitQuaternion::new_normalize(Quaternion::new(
        a.q_a_i[0], a.q_a_i[1], a.q_a_i[2], a.q_a_i[3],
    ));
    let axis = Vector3::from(a.tipoff_axis_a);
    let omega = if a.tipoff_rate_degps == 0.0 {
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

/// The spacecraft and the plant of a validated config.
pub fn build_plant(
    c: &Config,
    base_dir: &Path,
) -> Result<(Spacecraft, Plant<EarthEnvironment>), ScenarioError> {
    let epoch = c
        .scenario
        .epoch()
        .map_err(|m| ScenarioError::Epoch(c.scenario.epoch_utc.clone(), m))?;
    let earth = earth_orientation(Some(&c.frames))?;
    let state = initial_orbit(c, epoch, &earth)?;
    let sc = Spacecraft::from_config(&c.spacecraft)?;
    let accels = accelerations(&c.forces, base_dir)?;
    let orbit = propagator(
        epoch,
        state,
        c.integration.orbit_step_s,
        accels,
        earth,
        sc.mass_kg,
    )?;
    let body = sc.rigid_body().map_err(SpacecraftError::from)?;
    let plant = Plant::new(
        orbit,
        body,
        initial_attitude(c),
        c.integration.attitude_step_s,
        sc.mass_kg,
    )?;
    Ok((sc, plant))
}
