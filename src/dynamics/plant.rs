//! The multi-rate plant: orbit (DOP853 at its own step, 1-10 s) and attitude (RK4 at 1-100 ms),
//! with the orbit state interpolated (quintic Hermite from r, v, a at the orbit step ends) at
//! every attitude sub-step and every RK4 stage.
//!
//! Ordering: the orbit segment `[t_n, t_n+1]` is computed first (with the attitude at `t_n` held
//! for attitude-dependent forces), then the attitude steps through it. The orbit step must be a
//! whole multiple of the attitude step. [`Plant::step`] allocates nothing.
//!
//! **Ambient and disturbances.** With an [`AmbientModel`]
//! ([`Plant::with_ambient`]) the plant evaluates what the spacecraft sees after
//! every attitude step (at the new time; [`Plant::ambient`] returns it as an [`AmbientSample`]), pushes
//! a density knot at every orbit-step end, and adds the disturbance torque of eq. 13 to the
//! external torque in every RK4 stage (attitude-dependent terms with the stage attitude,
//! ambient quantities held from the sample at the step start).
//!
//! **Faults.** If the orbit step is rejected ([`OrbitFault`]: re-entry, a non-finite result,
//! the atmosphere failing) the plant stops: [`Plant::fault`] says why, and `step` no longer
//! changes the state or the time. The state never holds a non-finite number.

use super::ambient::{AmbientModel, AmbientSample};
use super::attitude::{AttitudeInputs, AttitudeState, RigidBody, MAX_WHEELS};
use super::integrator::HermiteSegment;
use super::orbit::{ForceContextSource, OrbitFault, OrbitPropagator};
use crate::time::{ns_from_s, s_from_ns, SimTime};
use hifitime::Epoch;
use nalgebra::{UnitQuaternion, Vector3};

/// Errors building a plant.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum PlantError {
    #[error(
        "orbit step {orbit_ns} ns is not a whole multiple of the attitude step {attitude_ns} ns"
    )]
    StepsDoNotNest { orbit_ns: i64, attitude_ns: i64 },
    #[error("attitude step must be positive, got {0} s")]
    BadAttitudeStep(f64),
    #[error("the first orbit step failed: {0}")]
    FirstStep(OrbitFault),
    #[error("the environment cannot be evaluated at the start: {0}")]
    Ambient(OrbitFault),
}

/// Orbit state where the attitude is being integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitSample {
    /// Seconds since the scenario epoch.
    pub t_s: f64,
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
}

/// Everything the plant knows at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Truth {
    /// Nanoseconds since the scenario epoch.
    pub t_ns: i64,
    pub r_gcrf_m: Vector3<f64>,
    pub v_gcrf_mps: Vector3<f64>,
    pub q_a_i: UnitQuaternion<f64>,
    pub omega_a_radps: Vector3<f64>,
    pub h_wheels_nms: [f64; MAX_WHEELS],
}

/// Orbit + attitude, stepped at the attitude rate.
pub struct Plant<E: ForceContextSource> {
    orbit: OrbitPropagator<E>,
    seg: HermiteSegment,
    seg_end: SimTime,
    body: RigidBody,
    att: AttitudeState,
    t: SimTime,
    att_step_ns: i64,
    mass_kg: f64,
    rejected_steps: u64,
    ambient: Option<Box<AmbientModel>>,
    fault: Option<OrbitFault>,
}

/// Specific energy v²/2 − μ/r (point-mass μ of EGM2008), J/kg.
fn specific_energy(r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
    0.5 * v.norm_squared() - crate::constants::GM_EARTH_EGM2008_M3S2 / r.norm()
}

/// A run-ending orbit step the propagator's end-of-step check cannot see: the step dipped
/// below the ground between its ends (the Hermite interpolant at its quarter points, geocentric
/// radius below the WGS84 polar radius), or its specific energy jumped up by more than 1 % (at
/// least 1e5 J/kg) — the signature of stages evaluated inside the Earth, where the spherical
/// harmonics diverge (J2 moves the osculating energy by ~1e-5 per step; drag only lowers it).
/// Either is a re-entry that a fixed step cannot follow.
pub fn diverged(seg: &HermiteSegment) -> Option<OrbitFault> {
    use crate::constants::WGS84_B_M as POLAR_RADIUS_M;
    let t_end = seg.t0_s + seg.h_s;
    for k in 1..4 {
        let (r, _) = seg.sample(seg.t0_s + seg.h_s * f64::from(k) / 4.0);
        if r.norm() < POLAR_RADIUS_M {
            return Some(OrbitFault::Reentry {
                t_s: t_end,
                alt_m: crate::frames::geodetic_from_itrf(r).h_m,
            });
        }
    }
    let e0 = specific_energy(&seg.r0, &seg.v0);
    let e1 = specific_energy(&seg.r1, &seg.v1);
    if e1 - e0 > (0.01 * e0.abs()).max(1e5) {
        return Some(OrbitFault::NonFinite {
            t_s: t_end,
            last_alt_m: crate::frames::geodetic_from_itrf(seg.r0).h_m,
        });
    }
    None
}

fn finite(s: &AttitudeState) -> bool {
    s.q_a_i.coords.iter().all(|x| x.is_finite())
        && s.omega_a_radps.iter().all(|x| x.is_finite())
        && s.h_wheels_nms.iter().all(|x| x.is_finite())
}

impl<E: ForceContextSource> Plant<E> {
    /// Builds the plant at the propagator's current time (which must be 0) and takes the first
    /// orbit step.
    pub fn new(
        mut orbit: OrbitPropagator<E>,
        body: RigidBody,
        attitude: AttitudeState,
        attitude_step_s: f64,
        mass_kg: f64,
    ) -> Result<Self, PlantError> {
        let att_step_ns = ns_from_s(attitude_step_s);
        if attitude_step_s.is_nan() || attitude_step_s <= 0.0 || att_step_ns <= 0 {
            return Err(PlantError::BadAttitudeStep(attitude_step_s));
        }
        if orbit.step_ns() % att_step_ns != 0 {
            return Err(PlantError::StepsDoNotNest {
                orbit_ns: orbit.step_ns(),
                attitude_ns: att_step_ns,
            });
        }
        let t = SimTime::from_ns(orbit.time_ns());
        orbit.set_attitude(attitude.q_a_i, mass_kg);
        let seg = orbit.try_step().map_err(PlantError::FirstStep)?;
        let seg_end = SimTime::from_ns(orbit.time_ns());
        Ok(Self {
            orbit,
            seg,
            seg_end,
            body,
            att: attitude,
            t,
            att_step_ns,
            mass_kg,
            rejected_steps: 0,
            ambient: None,
            fault: None,
        })
    }

    /// Attaches the ambient and disturbance models (before the first step): density knots
    /// at the start and at the end of the first orbit step, and the first sample.
    pub fn with_ambient(mut self, env: AmbientModel) -> Result<Self, PlantError> {
        let mut env = Box::new(env);
        let e0 = self.epoch();
        env.push_density_knot(self.t.as_ns(), e0, &self.seg.r0);
        let e1 = self.seg_end.to_epoch(self.orbit.epoch0());
        env.push_density_knot(self.seg_end.as_ns(), e1, &self.seg.r1);
        let o = self.orbit_sample();
        env.sample(
            self.t.as_ns(),
            e0,
            &o.r_gcrf_m,
            &o.v_gcrf_mps,
            &self.att.q_a_i,
        );
        if let Some(f) = env.take_fault() {
            return Err(PlantError::Ambient(f));
        }
        self.ambient = Some(env);
        Ok(self)
    }

    /// Advances the orbit segment if the next attitude step leaves the current one; false if
    /// the plant is (or just became) faulted.
    #[inline]
    fn ensure_segment(&mut self) -> bool {
        if self.fault.is_some() {
            return false;
        }
        if self.t >= self.seg_end {
            self.orbit.set_attitude(self.att.q_a_i, self.mass_kg);
            // A step that dipped below the ground or blew up is a fault too (`diverged`).
            match self
                .orbit
                .try_step()
                .and_then(|seg| diverged(&seg).map_or(Ok(seg), Err))
            {
                Ok(seg) => {
                    self.seg = seg;
                    self.seg_end = SimTime::from_ns(self.orbit.time_ns());
                    if let Some(env) = &mut self.ambient {
                        let e = self.seg_end.to_epoch(self.orbit.epoch0());
                        env.push_density_knot(self.seg_end.as_ns(), e, &seg.r1);
                        if let Some(f) = env.take_fault() {
                            self.fault = Some(f);
                            return false;
                        }
                    }
                }
                Err(f) => {
                    self.fault = Some(f);
                    return false;
                }
            }
        }
        true
    }

    /// Re-evaluates the ambient sample at the current time and attitude.
    #[inline]
    fn update_ambient(&mut self) {
        if self.ambient.is_none() {
            return;
        }
        let o = self.orbit_sample();
        let epoch = self.epoch();
        if let Some(env) = &mut self.ambient {
            env.sample(
                self.t.as_ns(),
                epoch,
                &o.r_gcrf_m,
                &o.v_gcrf_mps,
                &self.att.q_a_i,
            );
        }
    }

    /// One attitude step with the inputs held over it, plus the disturbance torques (if an
    /// ambient model is attached). Non-finite inputs (or a non-finite result) never reach the
    /// state: the step is then taken with zero torques (or, if even that overflows, the state
    /// is held) and counted in [`Plant::rejected_steps`].
    /// A faulted plant does not move ([`Plant::fault`]).
    pub fn step(&mut self, inputs: &AttitudeInputs) {
        if !self.ensure_segment() {
            return;
        }
        let dt = s_from_ns(self.att_step_ns);
        let ok = inputs.torque_ext_a_nm.iter().all(|x| x.is_finite())
            && inputs.tau_wheels_nm.iter().all(|x| x.is_finite());
        let before = self.att;
        if ok {
            match self.ambient.as_deref() {
                Some(env) if env.has_torques() => {
                    let t_ext = inputs.torque_ext_a_nm;
                    self.body.step_with(
                        &mut self.att,
                        dt,
                        |_, s| t_ext + env.stage_torque_a(&s.q_a_i),
                        &inputs.tau_wheels_nm,
                    );
                }
                _ => self.body.step(&mut self.att, inputs, dt),
            }
        }
        self.finish_step(before, !ok, dt);
    }

    /// Ends an attitude step: a rejected step (bad inputs, or a non-finite result) is taken
    /// again from `before` with zero torques, or, if even that overflows (an absurd rate), the
    /// state is held; then the clock advances and the ambient is re-sampled.
    fn finish_step(&mut self, before: AttitudeState, inputs_rejected: bool, dt: f64) {
        if inputs_rejected || !finite(&self.att) {
            self.rejected_steps += 1;
            self.att = before;
            self.body
                .step(&mut self.att, &AttitudeInputs::default(), dt);
            if !finite(&self.att) {
                self.att = before;
            }
        }
        self.t = SimTime::from_ns(self.t.as_ns() + self.att_step_ns);
        self.update_ambient();
    }

    /// Why the plant stopped, if it did.
    pub fn fault(&self) -> Option<&OrbitFault> {
        self.fault.as_ref()
    }

    /// What the spacecraft sees now (after the last step), if an ambient model is
    /// attached ([`Plant::with_ambient`]; `scenario::build_plant` always attaches one).
    pub fn ambient(&self) -> Option<&AmbientSample> {
        self.ambient.as_deref().map(|e| e.latest())
    }

    /// The attached ambient model.
    pub fn ambient_model(&self) -> Option<&AmbientModel> {
        self.ambient.as_deref()
    }

    /// Attitude steps whose inputs (or result) were rejected as non-finite.
    pub fn rejected_steps(&self) -> u64 {
        self.rejected_steps
    }

    /// One attitude step where the external torque (in A) is evaluated in every RK4 stage from
    /// the interpolated orbit sample and the stage attitude; wheel torques are held. The
    /// attached ambient model's disturbance torques are added as in [`Plant::step`].
    pub fn step_with_torque<T: FnMut(&OrbitSample, &AttitudeState) -> Vector3<f64>>(
        &mut self,
        tau_wheels_nm: &[f64; MAX_WHEELS],
        mut torque_a_nm: T,
    ) {
        if !self.ensure_segment() {
            return;
        }
        let t0 = s_from_ns(self.t.as_ns());
        let dt = s_from_ns(self.att_step_ns);
        let seg = self.seg;
        let before = self.att;
        let env = self.ambient.as_deref().filter(|e| e.has_torques());
        self.body.step_with(
            &mut self.att,
            dt,
            |dt, s| {
                let t_s = t0 + dt;
                let (r, v) = seg.sample(t_s);
                let t_dst = env.map_or(Vector3::zeros(), |e| e.stage_torque_a(&s.q_a_i));
                t_dst
                    + torque_a_nm(
                        &OrbitSample {
                            t_s,
                            r_gcrf_m: r,
                            v_gcrf_mps: v,
                        },
                        s,
                    )
            },
            tau_wheels_nm,
        );
        self.finish_step(before, false, dt);
    }

    /// Orbit at the current time (interpolated inside the current segment).
    pub fn orbit_sample(&self) -> OrbitSample {
        let t_s = s_from_ns(self.t.as_ns());
        if self.t == self.seg_end {
            return OrbitSample {
                t_s,
                r_gcrf_m: self.seg.r1,
                v_gcrf_mps: self.seg.v1,
            };
        }
        let (r, v) = self.seg.sample(t_s);
        OrbitSample {
            t_s,
            r_gcrf_m: r,
            v_gcrf_mps: v,
        }
    }

    /// The full truth state now.
    pub fn truth(&self) -> Truth {
        let o = self.orbit_sample();
        Truth {
            t_ns: self.t.as_ns(),
            r_gcrf_m: o.r_gcrf_m,
            v_gcrf_mps: o.v_gcrf_mps,
            q_a_i: self.att.q_a_i,
            omega_a_radps: self.att.omega_a_radps,
            h_wheels_nms: self.att.h_wheels_nms,
        }
    }

    /// Nanoseconds since the scenario epoch.
    pub fn time_ns(&self) -> i64 {
        self.t.as_ns()
    }

    /// Simulation time now.
    pub fn time(&self) -> SimTime {
        self.t
    }

    /// Absolute epoch now.
    pub fn epoch(&self) -> Epoch {
        self.t.to_epoch(self.orbit.epoch0())
    }

    /// Attitude step, ns.
    pub fn attitude_step_ns(&self) -> i64 {
        self.att_step_ns
    }

    /// Attitude state.
    pub fn attitude(&self) -> &AttitudeState {
        &self.att
    }

    /// The rigid body model.
    pub fn body(&self) -> &RigidBody {
        &self.body
    }

    /// The orbit propagator (one orbit step ahead of the attitude).
    pub fn orbit(&self) -> &OrbitPropagator<E> {
        &self.orbit
    }
}
