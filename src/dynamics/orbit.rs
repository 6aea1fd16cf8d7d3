//! Orbit propagation by Cowell's formulation (paper eq. 3): `r̈ = Σ a_k(t, r, v, context)` in
//! GCRF, integrated by fixed-step DOP853 (`integrator.rs`) with every acceleration evaluated in
//! every stage.
//!
//! Accelerations are pluggable: anything implementing [`Acceleration`] (Earth gravity, third
//! bodies, drag and SRP are in `forces.rs`). Each says what it [`Needs`] from the
//! per-stage [`ForceContext`] (Earth orientation, Sun, Moon, density and co-rotating relative
//! velocity, visible solar fraction); a [`ForceContextSource`] fills those fields once per stage from
//! the stage state, so gravity, drag and SRP share one GCRF→ITRF rotation. The spacecraft
//! attitude and mass in the context are set by the caller before a step and held over it (the
//! orbit step is taken before the attitude sub-steps that use its interpolant).
//!
//! **Faults** ([`OrbitFault`]): a step whose result is not finite, that ends below the ground
//! (geodetic altitude < 0: re-entry), or during which the force-context source failed (e.g. space weather
//! missing for the epoch) is rejected: the state stays at the last good step, [`OrbitPropagator::
//! try_step`] returns the fault and every later call returns it again. Nothing non-finite ever
//! reaches the state.
//!
//! [`OrbitPropagator::step`] allocates nothing (accelerations and context source are built once).

use super::integrator::{dop853_step, HermiteSegment};
use crate::constants::OMEGA_EARTH_NOMINAL_RADPS;
use crate::env::atmosphere::{Atmosphere, AtmosphereError, AtmospherePoint};
use crate::env::eclipse::{sunlit_fraction, EarthShape, EclipseConfig};
use crate::env::ephemeris::Ephemeris;
use crate::frames::EarthOrientation;
use crate::time::{s_from_ns, SimTime};
use hifitime::{Duration, Epoch};
use nalgebra::{Rotation3, UnitQuaternion, Vector3, Vector6};

/// What an acceleration reads from the [`ForceContext`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Needs {
    /// `r_itrf_gcrf`, `omega_earth_itrf_radps`.
    pub earth_rotation: bool,
    /// `sun_gcrf_m`.
    pub sun: bool,
    /// `moon_gcrf_m`.
    pub moon: bool,
    /// `rho_kgm3` and `v_rel_gcrf_mps` at the stage position (implies the Earth rotation).
    pub atmosphere: bool,
    /// `sunlit_fraction` at the stage position (implies the Earth rotation and the Sun).
    pub eclipse: bool,
}

impl Needs {
    /// Union.
    pub fn or(self, o: Needs) -> Needs {
        Needs {
            earth_rotation: self.earth_rotation || o.earth_rotation,
            sun: self.sun || o.sun,
            moon: self.moon || o.moon,
            atmosphere: self.atmosphere || o.atmosphere,
            eclipse: self.eclipse || o.eclipse,
        }
    }

    /// True if every need of `o` is in `self`.
    pub fn covers(self, o: Needs) -> bool {
        (self.earth_rotation || !o.earth_rotation)
            && (self.sun || !o.sun)
            && (self.moon || !o.moon)
            && (self.atmosphere || !o.atmosphere)
            && (self.eclipse || !o.eclipse)
    }
}

/// Per-stage inputs of the accelerations. Fields an acceleration did not declare in [`Needs`]
/// may be stale.
#[derive(Debug, Clone, Copy)]
pub struct ForceContext {
    /// Absolute epoch of the stage.
    pub epoch: Epoch,
    /// Seconds since the scenario epoch.
    pub t_s: f64,
    /// GCRF → ITRF rotation (`v_itrf = R v_gcrf`).
    pub r_itrf_gcrf: Rotation3<f64>,
    /// Earth angular velocity in ITRF, rad/s.
    pub omega_earth_itrf_radps: Vector3<f64>,
    /// Geocentric Sun and Moon in GCRF, m.
    pub sun_gcrf_m: Vector3<f64>,
    pub moon_gcrf_m: Vector3<f64>,
    /// Spacecraft attitude (held over the orbit step) and mass.
    pub q_a_i: UnitQuaternion<f64>,
    pub mass_kg: f64,
    /// Atmospheric mass density at the stage position, kg m⁻³.
    pub rho_kgm3: f64,
    /// Stage velocity relative to the atmosphere co-rotating with ITRF, in GCRF, m/s.
    pub v_rel_gcrf_mps: Vector3<f64>,
    /// Visible fraction of the solar disk at the stage position, 0…1.
    pub sunlit_fraction: f64,
}

impl ForceContext {
    /// A context at `epoch` with identity rotation, no Sun/Moon, identity attitude.
    pub fn new(epoch: Epoch, mass_kg: f64) -> Self {
        Self {
            epoch,
            t_s: 0.0,
            r_itrf_gcrf: Rotation3::identity(),
            omega_earth_itrf_radps: Vector3::new(0.0, 0.0, OMEGA_EARTH_NOMINAL_RADPS),
            sun_gcrf_m: Vector3::zeros(),
            moon_gcrf_m: Vector3::zeros(),
            q_a_i: UnitQuaternion::identity(),
            mass_kg,
            rho_kgm3: 0.0,
            v_rel_gcrf_mps: Vector3::zeros(),
            sunlit_fraction: 1.0,
        }
    }
}

/// One term of eq. 3 (or eq. 4): an acceleration in GCRF.
pub trait Acceleration: Send {
    /// Short name for logs and errors.
    fn name(&self) -> &'static str;
    /// What it reads from the context.
    fn needs(&self) -> Needs;
    /// Acceleration at `(r, v)` (GCRF, m and m/s), m/s². Called in every integrator stage; must
    /// not allocate.
    fn accel_gcrf_mps2(
        &mut self,
        ctx: &ForceContext,
        r_gcrf_m: &Vector3<f64>,
        v_gcrf_mps: &Vector3<f64>,
    ) -> Vector3<f64>;
}

/// Fills the geophysical fields of a [`ForceContext`] at `ctx.epoch` for the stage state
/// `(r, v)` (Earth orientation, ephemerides, atmosphere, eclipse). Called once per integrator
/// stage; must not allocate.
pub trait ForceContextSource: Send {
    /// What this source can provide.
    fn provides(&self) -> Needs;
    /// Fill the fields in `needs`.
    fn fill(
        &mut self,
        needs: Needs,
        ctx: &mut ForceContext,
        r_gcrf_m: &Vector3<f64>,
        v_gcrf_mps: &Vector3<f64>,
    );
    /// A failure since the last call (e.g. the atmosphere could not be evaluated; the stage then
    /// used a held finite value), taken by the propagator after each step, which rejects the step.
    fn take_fault(&mut self) -> Option<OrbitFault> {
        None
    }
}

/// Why an orbit step was rejected (the state stays at the last good step).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OrbitFault {
    #[error("at t = {t_s} s the spacecraft is below the ground (geodetic altitude {alt_m:.0} m): it has re-entered")]
    Reentry { t_s: f64, alt_m: f64 },
    #[error("at t = {t_s} s the orbit integration produced a non-finite state (last good geodetic altitude {last_alt_m:.0} m; below ~100 km that is a re-entry into the dense atmosphere, which a fixed step cannot follow)")]
    NonFinite { t_s: f64, last_alt_m: f64 },
    #[error("at t = {t_s} s the atmosphere could not be evaluated: {error}")]
    Atmosphere { t_s: f64, error: AtmosphereError },
}

/// A force context with no Earth rotation and no ephemerides: enough for point-mass runs, and
/// for zonal-only fields when the pole's precession/nutation (arcseconds) may be neglected.
#[derive(Debug, Clone, Copy, Default)]
pub struct InertialContext {
    /// Pretend ITRF = GCRF (valid for zonal fields only).
    pub assume_itrf_is_gcrf: bool,
}

impl ForceContextSource for InertialContext {
    fn provides(&self) -> Needs {
        Needs {
            earth_rotation: self.assume_itrf_is_gcrf,
            ..Needs::default()
        }
    }
    fn fill(
        &mut self,
        _needs: Needs,
        ctx: &mut ForceContext,
        _r: &Vector3<f64>,
        _v: &Vector3<f64>,
    ) {
        ctx.r_itrf_gcrf = Rotation3::identity();
    }
}

/// The standard force context: Earth orientation (`frames::EarthOrientation`, interpolated
/// precession-nutation, exact ERA per stage), the interpolating Sun/Moon cache
/// (`env::ephemeris::Ephemeris`), the eclipse fraction (`env::eclipse`, conical, sphere or WGS84
/// ellipsoid attached to ITRF) and, when an [`Atmosphere`] is given, the density at the stage
/// position with the inputs of the Orekit reference run (d): geodetic WGS84 latitude, longitude
/// and height of the ITRF position, day of year and seconds of day in UT1 (or UTC, per the
/// atmosphere's configuration), apparent local solar time from the Sun's ITRF longitude (or the
/// mean one), and the velocity relative to an atmosphere co-rotating with ITRF
/// (`v − ω_E × r`, ω_E from the full Earth orientation, so including precession-nutation and
/// polar-motion rates). Allocation-free and deterministic.
///
/// Outside the atmosphere model's 0-1000 km the density follows
/// [`Atmosphere::density_extended_kgm3`] (documented clamps). Any other atmosphere failure
/// (space weather missing at the epoch) holds the last good density for the stage and is
/// reported once by [`ForceContextSource::take_fault`], which makes the propagator reject the step.
#[derive(Debug, Clone)]
pub struct EarthContext {
    pub earth: EarthOrientation,
    pub ephemeris: Ephemeris,
    /// Density model for drag; `None`: this source provides no atmosphere.
    pub atmosphere: Option<Atmosphere>,
    /// Occulting Earth for the eclipse fraction.
    pub eclipse: EclipseConfig,
    last_rho_kgm3: f64,
    fault: Option<OrbitFault>,
}

impl EarthContext {
    /// Earth orientation and ephemerides, WGS84-ellipsoid eclipse, no atmosphere.
    pub fn new(earth: EarthOrientation) -> Self {
        Self {
            earth,
            ephemeris: Ephemeris::new(),
            atmosphere: None,
            eclipse: EclipseConfig::default(),
            last_rho_kgm3: 0.0,
            fault: None,
        }
    }

    /// With a density model (for drag).
    pub fn with_atmosphere(mut self, atmosphere: Atmosphere) -> Self {
        self.atmosphere = Some(atmosphere);
        self
    }

    /// With the Earth shape of the eclipse.
    pub fn with_earth_shape(mut self, shape: EarthShape) -> Self {
        self.eclipse = EclipseConfig { earth_shape: shape };
        self
    }
}

impl ForceContextSource for EarthContext {
    fn provides(&self) -> Needs {
        Needs {
            earth_rotation: true,
            sun: true,
            moon: true,
            atmosphere: self.atmosphere.is_some(),
            eclipse: true,
        }
    }
    #[inline]
    fn fill(
        &mut self,
        needs: Needs,
        ctx: &mut ForceContext,
        r_gcrf_m: &Vector3<f64>,
        v_gcrf_mps: &Vector3<f64>,
    ) {
        if needs.earth_rotation || needs.atmosphere || needs.eclipse {
            let f = self.earth.frame(ctx.epoch);
            ctx.r_itrf_gcrf = f.r_itrf_gcrf;
            ctx.omega_earth_itrf_radps = f.omega_itrf_radps;
        }
        if needs.sun || needs.moon || needs.atmosphere || needs.eclipse {
            let (sun, moon) = self.ephemeris.sun_moon_gcrf_m(ctx.epoch);
            ctx.sun_gcrf_m = sun;
            ctx.moon_gcrf_m = moon;
        }
        if needs.eclipse {
            // The ellipsoid's symmetry axis is ITRF Z: in GCRF, the third row of r_itrf_gcrf.
            let pole = ctx.r_itrf_gcrf.matrix().row(2).transpose();
            ctx.sunlit_fraction =
                sunlit_fraction(r_gcrf_m, &ctx.sun_gcrf_m, &self.eclipse.occulter(pole));
        }
        if needs.atmosphere {
            let omega_gcrf = ctx
                .r_itrf_gcrf
                .inverse_transform_vector(&ctx.omega_earth_itrf_radps);
            ctx.v_rel_gcrf_mps = v_gcrf_mps - omega_gcrf.cross(r_gcrf_m);
            if let Some(atm) = &self.atmosphere {
                let g = crate::frames::geodetic_from_itrf(ctx.r_itrf_gcrf * r_gcrf_m);
                let sun_itrf = ctx.r_itrf_gcrf * ctx.sun_gcrf_m;
                let p = AtmospherePoint {
                    epoch: ctx.epoch,
                    lat_rad: g.lat_rad,
                    lon_rad: g.lon_rad,
                    h_m: g.h_m,
                    lon_sun_rad: sun_itrf.y.atan2(sun_itrf.x),
                    ut1_minus_utc_s: self.earth.eop().at(ctx.epoch).dut1_s,
                };
                match atm.density_extended_kgm3(&p) {
                    Ok(rho) => {
                        ctx.rho_kgm3 = rho;
                        self.last_rho_kgm3 = rho;
                    }
                    Err(error) => {
                        ctx.rho_kgm3 = self.last_rho_kgm3;
                        if self.fault.is_none() {
                            self.fault = Some(OrbitFault::Atmosphere {
                                t_s: ctx.t_s,
                                error,
                            });
                        }
                    }
                }
            }
        }
    }

    fn take_fault(&mut self) -> Option<OrbitFault> {
        self.fault.take()
    }
}

/// Errors building a propagator.
#[derive(Debug, thiserror::Error)]
pub enum OrbitError {
    #[error("orbit step must be positive and a whole number of nanoseconds, got {0} s")]
    BadStep(f64),
    #[error("acceleration `{0}` needs {1} which the environment does not provide")]
    MissingContext(&'static str, &'static str),
    #[error("initial state is not finite")]
    NonFinite,
    #[error("the forces cannot be evaluated at the initial state: {0}")]
    Initial(OrbitFault),
}

/// Orbit state in GCRF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitState {
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
}

/// Fixed-step Cowell propagator with a pluggable list of accelerations.
pub struct OrbitPropagator<E: ForceContextSource> {
    epoch0: Epoch,
    t: SimTime,
    step_ns: i64,
    y: Vector6<f64>,
    f: Vector6<f64>,
    accels: Vec<Box<dyn Acceleration>>,
    ctx_source: E,
    needs: Needs,
    ctx: ForceContext,
    fault: Option<OrbitFault>,
}

fn rhs<E: ForceContextSource>(
    accels: &mut [Box<dyn Acceleration>],
    ctx_source: &mut E,
    needs: Needs,
    ctx: &mut ForceContext,
    (epoch_base, t_base_s): (Epoch, f64),
    t_off_s: f64,
    y: &Vector6<f64>,
) -> Vector6<f64> {
    ctx.epoch = epoch_base + Duration::from_seconds(t_off_s);
    ctx.t_s = t_base_s + t_off_s;
    let r = y.fixed_rows::<3>(0).into_owned();
    let v = y.fixed_rows::<3>(3).into_owned();
    ctx_source.fill(needs, ctx, &r, &v);
    let mut a = Vector3::zeros();
    for acc in accels.iter_mut() {
        a += acc.accel_gcrf_mps2(ctx, &r, &v);
    }
    Vector6::new(v.x, v.y, v.z, a.x, a.y, a.z)
}

impl<E: ForceContextSource> OrbitPropagator<E> {
    /// A propagator from `(r, v)` at `epoch0` with a fixed step. Evaluates the forces once at t0.
    pub fn new(
        epoch0: Epoch,
        state: OrbitState,
        step_s: f64,
        accels: Vec<Box<dyn Acceleration>>,
        ctx_source: E,
        mass_kg: f64,
    ) -> Result<Self, OrbitError> {
        let step_ns = (step_s * 1e9).round();
        if step_s.is_nan()
            || step_s <= 0.0
            || !step_ns.is_finite()
            || (step_ns - step_s * 1e9).abs() > 1e-3
            || step_ns > 1e15
        {
            return Err(OrbitError::BadStep(step_s));
        }
        let mut needs = Needs::default();
        for a in &accels {
            let n = a.needs();
            if !ctx_source.provides().covers(n) {
                let p = ctx_source.provides();
                let what = if n.earth_rotation && !p.earth_rotation {
                    "Earth orientation"
                } else if n.sun && !p.sun {
                    "the Sun ephemeris"
                } else if n.moon && !p.moon {
                    "the Moon ephemeris"
                } else if n.atmosphere && !p.atmosphere {
                    "an atmosphere model"
                } else {
                    "the eclipse model"
                };
                return Err(OrbitError::MissingContext(a.name(), what));
            }
            needs = needs.or(n);
        }
        let y = Vector6::new(
            state.r_gcrf_m.x,
            state.r_gcrf_m.y,
            state.r_gcrf_m.z,
            state.v_gcrf_mps.x,
            state.v_gcrf_mps.y,
            state.v_gcrf_mps.z,
        );
        if !y.iter().all(|x| x.is_finite()) {
            return Err(OrbitError::NonFinite);
        }
        let mut p = Self {
            epoch0,
            t: SimTime::ZERO,
            step_ns: step_ns as i64,
            y,
            f: Vector6::zeros(),
            accels,
            ctx_source,
            needs,
            ctx: ForceContext::new(epoch0, mass_kg),
            fault: None,
        };
        p.f = rhs(
            &mut p.accels,
            &mut p.ctx_source,
            p.needs,
            &mut p.ctx,
            (epoch0, 0.0),
            0.0,
            &p.y,
        );
        if let Some(f) = p.ctx_source.take_fault() {
            return Err(OrbitError::Initial(f));
        }
        if !p.f.iter().all(|x| x.is_finite()) {
            return Err(OrbitError::NonFinite);
        }
        Ok(p)
    }

    /// Sets the attitude and mass that attitude-dependent accelerations see during the next
    /// step(s).
    pub fn set_attitude(&mut self, q_a_i: UnitQuaternion<f64>, mass_kg: f64) {
        self.ctx.q_a_i = q_a_i;
        self.ctx.mass_kg = mass_kg;
    }

    /// Nanoseconds since the scenario epoch.
    pub fn time_ns(&self) -> i64 {
        self.t.as_ns()
    }

    /// Step in nanoseconds.
    pub fn step_ns(&self) -> i64 {
        self.step_ns
    }

    /// Scenario epoch.
    pub fn epoch0(&self) -> Epoch {
        self.epoch0
    }

    /// Current state.
    pub fn state(&self) -> OrbitState {
        OrbitState {
            r_gcrf_m: self.y.fixed_rows::<3>(0).into_owned(),
            v_gcrf_mps: self.y.fixed_rows::<3>(3).into_owned(),
        }
    }

    /// Current total acceleration (GCRF), m/s².
    pub fn accel_gcrf_mps2(&self) -> Vector3<f64> {
        self.f.fixed_rows::<3>(3).into_owned()
    }

    /// The force-context source (e.g. to read its caches' statistics).
    pub fn context_source(&self) -> &E {
        &self.ctx_source
    }

    /// The force-context source, mutably (e.g. to change a model between runs).
    pub fn context_source_mut(&mut self) -> &mut E {
        &mut self.ctx_source
    }

    /// The fault that stopped the propagation, if any (see the module docs).
    pub fn fault(&self) -> Option<&OrbitFault> {
        self.fault.as_ref()
    }

    /// Advances one fixed step; returns the Hermite segment over the step just taken. After a
    /// fault (see [`OrbitPropagator::try_step`]) the state no longer moves and the segment
    /// returned holds the last good position at rest: check [`OrbitPropagator::fault`].
    pub fn step(&mut self) -> HermiteSegment {
        match self.try_step() {
            Ok(seg) => seg,
            Err(_) => {
                let t0_s = s_from_ns(self.t.as_ns());
                let r = self.y.fixed_rows::<3>(0).into_owned();
                HermiteSegment {
                    t0_s,
                    h_s: s_from_ns(self.step_ns),
                    r0: r,
                    v0: Vector3::zeros(),
                    a0: Vector3::zeros(),
                    r1: r,
                    v1: Vector3::zeros(),
                    a1: Vector3::zeros(),
                }
            }
        }
    }

    /// Advances one fixed step, or rejects it with the [`OrbitFault`] (non-finite result, below
    /// the ground at its end, context-source failure) and keeps the state; once faulted, every
    /// later call returns the same fault.
    pub fn try_step(&mut self) -> Result<HermiteSegment, OrbitFault> {
        if let Some(f) = &self.fault {
            return Err(f.clone());
        }
        let t0_s = s_from_ns(self.t.as_ns());
        let h = s_from_ns(self.step_ns);
        let epoch_base = self.t.to_epoch(self.epoch0);
        let (accels, ctx_source, ctx, needs) = (
            &mut self.accels,
            &mut self.ctx_source,
            &mut self.ctx,
            self.needs,
        );
        let (y1, f1) = dop853_step(0.0, &self.y, &self.f, h, |t, y| {
            rhs(accels, ctx_source, needs, ctx, (epoch_base, t0_s), t, y)
        });
        let t1_s = t0_s + h;
        let env_fault = self.ctx_source.take_fault();
        let fault = if !(y1.iter().all(|x| x.is_finite()) && f1.iter().all(|x| x.is_finite())) {
            // (a context-source fault then is a consequence: a non-finite stage position)
            let r0 = self.y.fixed_rows::<3>(0).into_owned();
            Some(OrbitFault::NonFinite {
                t_s: t1_s,
                last_alt_m: crate::frames::geodetic_from_itrf(self.ctx.r_itrf_gcrf * r0).h_m,
            })
        } else if let Some(f) = env_fault {
            Some(f)
        } else {
            // The last stage evaluated is f(t1, y1): its rotation is the end's.
            let r1 = y1.fixed_rows::<3>(0).into_owned();
            let r_itrf = if self.needs.earth_rotation {
                self.ctx.r_itrf_gcrf * r1
            } else {
                r1
            };
            let h_m = crate::frames::geodetic_from_itrf(r_itrf).h_m;
            if h_m < 0.0 || !h_m.is_finite() {
                Some(OrbitFault::Reentry {
                    t_s: t1_s,
                    alt_m: h_m,
                })
            } else {
                None
            }
        };
        if let Some(f) = fault {
            self.fault = Some(f.clone());
            return Err(f);
        }
        let seg = HermiteSegment {
            t0_s,
            h_s: h,
            r0: self.y.fixed_rows::<3>(0).into_owned(),
            v0: self.y.fixed_rows::<3>(3).into_owned(),
            a0: self.f.fixed_rows::<3>(3).into_owned(),
            r1: y1.fixed_rows::<3>(0).into_owned(),
            v1: y1.fixed_rows::<3>(3).into_owned(),
            a1: f1.fixed_rows::<3>(3).into_owned(),
        };
        self.y = y1;
        self.f = f1;
        self.t = SimTime::from_ns(self.t.as_ns() + self.step_ns);
        Ok(seg)
    }
}
