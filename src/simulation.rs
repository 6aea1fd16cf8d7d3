//! A scenario as a running system: the plant, the iADCS-100's devices, the live fault table of
//! the simulator-control channel and (optionally) an in-process controller, advanced together
//! one attitude step at a time by [`Simulation::step`]. `adcs-hil simulate` drives it in batch;
//! the daemon (a later issue) will drive it from its clock.
//!
//! # One step, from t to t + Δ
//! 1. Faults due at t: the configured schedule ([`Devices::apply_schedule`]), then the live
//!    table ([`FaultControl::tick`]).
//! 2. Sensors sample the truth at t: gyros the body rate `omega_a`; the magnetometer the IGRF
//!    field in A (`AmbientSample::b_a_t`) plus the torquers' actual dipole now (interference); the
//!    star tracker `q_a_i`, `omega_a`, the spacecraft position and the Sun and Moon (GCRF).
//! 3. Commands: the controller's (if any) or the last ones set ([`Simulation::set_mtq_command`],
//!    [`Simulation::set_wheel_command`]); idle by default.
//! 4. Actuators step over Δ: the magnetorquers' mean dipole (RL lag, saturation, faults) gives
//!    m × B (eq. A13), evaluated in every RK4 stage with the stage attitude (B held in GCRF);
//!    each wheel gives its net rotor torque (motor + friction), which the plant integrates as
//!    dh_i/dt = τ_i with the reaction −Σ τ_i·axis_i on the body (eq. A15).
//! 5. The plant steps (adding the environment's disturbance torques, eq. 13).
//!
//! [`Simulation::step`] allocates nothing, locks nothing and does no I/O. It returns the
//! [`DeviceSample`] of the step (what a recorder writes).

use hifitime::Epoch;
use nalgebra::Vector3;
use std::path::Path;

use crate::config::Config;
use crate::devices::faults::FaultFlags;
use crate::devices::gyro::{GyroOutput, GyroTruth};
use crate::devices::magnetometer::{MagOutput, MagTruth};
use crate::devices::magnetorquer::MtqSetOutput;
use crate::devices::reaction_wheel::{WheelCommand, WheelOutput};
use crate::devices::sampling::SensorOutput;
use crate::devices::star_tracker::{StOutput, StTruth};
use crate::devices::{DeviceError, DeviceId, Devices, SimTime};
use crate::dynamics::attitude::MAX_WHEELS;
use crate::dynamics::orbit::{EarthContext, OrbitFault};
use crate::dynamics::plant::{Plant, Truth};
use crate::dynamics::spacecraft::Spacecraft;
use crate::link::control::FaultControl;
use crate::scenario::{self, ScenarioError};
use crate::unit::firmware::{Actuation, Firmware, Onboard, Sensed, Window};
use crate::unit::{ControllerMode, Detumble};

/// The unit's wheels (RW X, Y, Z = plant wheels 0, 1, 2).
pub const N_WHEELS: usize = 3;

/// Errors building or running a simulation.
#[derive(Debug, thiserror::Error)]
pub enum SimulationError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error(transparent)]
    Devices(#[from] DeviceError),
    /// The unit's controllers could not be built from the config.
    #[error("the unit's controllers: {0}")]
    Unit(String),
    #[error("the plant has no environment attached (the magnetometer and star tracker need it)")]
    NoAmbient,
    #[error("the plant stopped: {0}")]
    PlantStopped(OrbitFault),
    /// Too many attitude steps rejected (non-finite torque or state): the physics ran away.
    #[error("the run ran away at t = {t_s} s: {consecutive} consecutive attitude steps rejected ({total} of {steps} in all) for a non-finite torque or state; check the inertia, the gains and the actuator limits")]
    Runaway {
        t_s: f64,
        consecutive: u64,
        total: u64,
        steps: u64,
    },
    /// The truth holds a non-finite number (the plant never lets one in: a defect).
    #[error("the truth state became non-finite at t = {t_s} s")]
    NonFiniteTruth { t_s: f64 },
}

/// A run ends ([`SimulationError::Runaway`]) after this many consecutive rejected attitude
/// steps …
pub const MAX_CONSECUTIVE_REJECTED_STEPS: u64 = 10;
/// … or when more than this fraction of its steps so far were rejected (counted once at least
/// [`MAX_CONSECUTIVE_REJECTED_STEPS`] were).
pub const MAX_REJECTED_FRACTION: f64 = 0.01;

/// A sensor output whose reading is not finite: flagged invalid, its value replaced by `zero`
/// (never handed on as a number), counted.
fn sanitize<T: Copy>(o: &mut SensorOutput<T>, finite: bool, zero: T, count: &mut u64) {
    if !finite {
        o.valid = false;
        o.value = zero;
        *count += 1;
    }
}

/// The scenario epoch (simulation time 0) as Unix ms: the unit clock at power-up.
fn epoch_unix_ms(plant: &Plant<EarthContext>) -> i64 {
    (plant.epoch() - hifitime::Duration::from_nanoseconds(plant.time_ns() as f64))
        .to_unix_milliseconds()
        .round() as i64
}

/// Everything the devices produced in one step, and the commands they got (SI, sensor frames).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeviceSample {
    /// Step start: when the sensors sampled.
    pub t: SimTime,
    pub gyro1: GyroOutput,
    pub gyro2: GyroOutput,
    pub magnetometer: MagOutput,
    pub star_tracker: StOutput,
    /// Rod commands X, Y, Z, A·m².
    pub mtq_cmd_am2: [f64; 3],
    pub mtq: MtqSetOutput,
    pub wheel_cmd: [WheelCommand; N_WHEELS],
    pub wheels: [WheelOutput; N_WHEELS],
    /// Active faults of every device, in [`DeviceId::DEVICES`] order.
    pub faults: [FaultFlags; 10],
}

/// The running scenario.
pub struct Simulation {
    plant: Plant<EarthContext>,
    spacecraft: Spacecraft,
    devices: Devices,
    live: FaultControl,
    /// The unit's software: its modes and internal controllers (run in every step).
    unit: Firmware,
    mtq_cmd_am2: [f64; 3],
    wheel_cmd: [WheelCommand; N_WHEELS],
    sample: Option<DeviceSample>,
    schedule_errors: u64,
    rejected_commands: u64,
    /// Sensor readings (and wheel speed telemetry) that were not finite: flagged invalid.
    non_finite_readings: u64,
    steps: u64,
    consecutive_rejected: u64,
    last_rejected: u64,
}

impl Simulation {
    /// Builds the plant (with its environment) and the devices of a validated config;
    /// `controller` overrides `[controller].mode`.
    pub fn new(
        c: &Config,
        base_dir: &Path,
        duration_s: f64,
        controller: Option<ControllerMode>,
    ) -> Result<Self, SimulationError> {
        let (sc, plant) = scenario::build_plant_for(c, base_dir, duration_s)?;
        Self::from_parts(c, sc, plant, controller)
    }

    /// As [`Simulation::new`] from an already built plant (e.g. `scenario::build_loaded`, whose
    /// errors name the file and line).
    pub fn from_parts(
        c: &Config,
        spacecraft: Spacecraft,
        plant: Plant<EarthContext>,
        controller: Option<ControllerMode>,
    ) -> Result<Self, SimulationError> {
        if plant.ambient().is_none() {
            return Err(SimulationError::NoAmbient);
        }
        let devices = Devices::new(&c.devices, &spacecraft.q_a_s, c.scenario.seed)?;
        let last_rejected = plant.rejected_steps();
        let mode = controller.unwrap_or(c.controller.mode);
        let mut unit = Firmware::new(c, &devices, spacecraft.q_a_s, epoch_unix_ms(&plant))
            .map_err(SimulationError::Unit)?;
        if mode == ControllerMode::Bdot {
            // The in-process detumble is the unit's own Detumbling mode, from t = 0.
            unit.start_detumbling(Window::NOW)
                .expect("Idle accepts Detumbling");
        }
        Ok(Self {
            plant,
            spacecraft,
            devices,
            live: FaultControl::new(),
            unit,
            mtq_cmd_am2: [0.0; 3],
            wheel_cmd: [WheelCommand::Idle; N_WHEELS],
            sample: None,
            schedule_errors: 0,
            rejected_commands: 0,
            non_finite_readings: 0,
            steps: 0,
            consecutive_rejected: 0,
            last_rejected,
        })
    }

    /// One attitude step (see the module docs). Errors only when the plant stops (re-entry,
    /// non-finite orbit, atmosphere failure); the state then stays as it was.
    pub fn step(&mut self) -> Result<&DeviceSample, SimulationError> {
        if let Some(f) = self.plant.fault() {
            return Err(SimulationError::PlantStopped(f.clone()));
        }
        let t = SimTime::from_ns(self.plant.time_ns());
        let dt_ns = self.plant.attitude_step_ns();
        let (_, err) = self.devices.apply_schedule(t);
        if err.is_some() {
            // Unreachable for a validated config; counted, never silent.
            self.schedule_errors += 1;
        }
        self.live.tick(&mut self.devices, t);
        self.unit.tick_power(t, &mut self.devices);

        let truth = self.plant.truth();
        let env = *self.plant.ambient().ok_or(SimulationError::NoAmbient)?;
        let d = &mut self.devices;
        let g = GyroTruth {
            omega_a_radps: truth.omega_a_radps,
        };
        let mut gyro1 = d.gyro1.sample(&g, t);
        let mut gyro2 = d.gyro2.sample(&g, t);
        let mut magnetometer = d.magnetometer.sample(
            &MagTruth {
                b_a_t: env.b_a_t,
                m_mtq_s_am2: d.mtq.dipole_s_am2(),
            },
            t,
        );
        let mut star_tracker = d.star_tracker.sample(
            &StTruth {
                q_a_i: truth.q_a_i,
                omega_a_radps: truth.omega_a_radps,
                r_sc_gcrf_m: truth.r_gcrf_m,
                sun_gcrf_m: env.sun_gcrf_m,
                moon_gcrf_m: env.moon_gcrf_m,
            },
            t,
        );

        let n = &mut self.non_finite_readings;
        let g_ok = |o: &GyroOutput| o.value.omega_g_radps.iter().all(|x| x.is_finite());
        let (g1_ok, g2_ok) = (g_ok(&gyro1), g_ok(&gyro2));
        let zero_g = crate::devices::gyro::GyroReading {
            omega_g_radps: Vector3::zeros(),
        };
        sanitize(&mut gyro1, g1_ok, zero_g, n);
        sanitize(&mut gyro2, g2_ok, zero_g, n);
        let m_ok = magnetometer.value.b_m_t.iter().all(|x| x.is_finite());
        let zero_m = crate::devices::magnetometer::MagReading {
            b_m_t: Vector3::zeros(),
        };
        sanitize(&mut magnetometer, m_ok, zero_m, n);
        let s_ok = star_tracker
            .value
            .q_st_i
            .coords
            .iter()
            .all(|x| x.is_finite());
        let zero_s = crate::devices::star_tracker::StReading {
            q_st_i: nalgebra::UnitQuaternion::identity(),
            ..star_tracker.value
        };
        sanitize(&mut star_tracker, s_ok, zero_s, n);

        // 3. The unit's software: its reported sensors and the mode's loop.
        let act = self.unit.control(
            &Sensed {
                t,
                gyro1: &gyro1,
                gyro2: &gyro2,
                magnetometer: &magnetometer,
                star_tracker: &star_tracker,
                wheels_prev: self.sample.as_ref().map(|s| &s.wheels),
            },
            &Onboard {
                r_gcrf_m: truth.r_gcrf_m,
                v_gcrf_mps: truth.v_gcrf_mps,
                sun_gcrf_m: env.sun_gcrf_m,
                b_gcrf_t: env.b_gcrf_t,
            },
        );
        self.actuate(&act);
        self.unit
            .note_wheel_momentum(&truth.h_wheels_nms[..N_WHEELS]);
        let d = &mut self.devices;

        let mtq = d.mtq.step(&self.mtq_cmd_am2, &env.b_a_t, dt_ns);
        let mut wheels = [d.wheels[0].step(truth.h_wheels_nms[0], dt_ns); N_WHEELS];
        for (i, w) in wheels.iter_mut().enumerate().skip(1) {
            *w = d.wheels[i].step(truth.h_wheels_nms[i], dt_ns);
        }
        for w in wheels.iter_mut() {
            if !w.speed_meas_radps.is_finite() {
                w.speed_meas_radps = 0.0;
                self.non_finite_readings += 1;
            }
        }
        let mut tau_wheels_nm = [0.0; MAX_WHEELS];
        for (tau, w) in tau_wheels_nm.iter_mut().zip(wheels.iter()) {
            *tau = w.tau_nm;
        }
        let m_a = mtq.m_a_am2;
        let b_gcrf = env.b_gcrf_t;
        // eq. A13 with the stage attitude: T = m_a × (q_a_i B_gcrf).
        self.plant
            .step_with_torque(&tau_wheels_nm, |_, s| m_a.cross(&(s.q_a_i * b_gcrf)));

        let mut faults = [FaultFlags::NONE; 10];
        for (f, id) in faults.iter_mut().zip(DeviceId::DEVICES) {
            *f = self.devices.active_faults(id);
        }
        let sample = self.sample.insert(DeviceSample {
            t,
            gyro1,
            gyro2,
            magnetometer,
            star_tracker,
            mtq_cmd_am2: self.mtq_cmd_am2,
            mtq,
            wheel_cmd: self.wheel_cmd,
            wheels,
            faults,
        });
        if let Some(f) = self.plant.fault() {
            return Err(SimulationError::PlantStopped(f.clone()));
        }
        // Run-ending conditions: a runaway of rejected steps, a non-finite truth.
        self.steps += 1;
        let rejected = self.plant.rejected_steps();
        if rejected > self.last_rejected {
            self.consecutive_rejected += 1;
        } else {
            self.consecutive_rejected = 0;
        }
        self.last_rejected = rejected;
        let t_s = || crate::time::s_from_ns(self.plant.time_ns());
        if self.consecutive_rejected >= MAX_CONSECUTIVE_REJECTED_STEPS
            || (rejected >= MAX_CONSECUTIVE_REJECTED_STEPS
                && rejected as f64 > MAX_REJECTED_FRACTION * self.steps as f64)
        {
            return Err(SimulationError::Runaway {
                t_s: t_s(),
                consecutive: self.consecutive_rejected,
                total: rejected,
                steps: self.steps,
            });
        }
        let t = self.plant.truth();
        if !(t.r_gcrf_m.iter().all(|x| x.is_finite())
            && t.v_gcrf_mps.iter().all(|x| x.is_finite())
            && t.q_a_i.coords.iter().all(|x| x.is_finite())
            && t.omega_a_radps.iter().all(|x| x.is_finite())
            && t.h_wheels_nms.iter().all(|x| x.is_finite()))
        {
            return Err(SimulationError::NonFiniteTruth { t_s: t_s() });
        }
        Ok(sample)
    }

    /// Sensor readings (gyro, magnetometer, star tracker) and wheel speed telemetry that came
    /// out non-finite: each was flagged invalid and zeroed, never handed on as valid.
    pub fn non_finite_readings(&self) -> u64 {
        self.non_finite_readings
    }

    /// Attitude steps taken by [`Simulation::step`].
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The truth now (after the last step).
    pub fn truth(&self) -> Truth {
        self.plant.truth()
    }

    /// Simulation time now.
    pub fn time(&self) -> SimTime {
        SimTime::from_ns(self.plant.time_ns())
    }

    /// Absolute epoch now.
    pub fn epoch(&self) -> Epoch {
        self.plant.epoch()
    }

    pub fn plant(&self) -> &Plant<EarthContext> {
        &self.plant
    }

    pub fn spacecraft(&self) -> &Spacecraft {
        &self.spacecraft
    }

    pub fn devices(&self) -> &Devices {
        &self.devices
    }

    /// The devices and the live fault table together, for the control channel:
    /// `let (ctl, dev) = sim.fault_control(); ctl.handle(&msg, dev, now)`.
    pub fn fault_control(&mut self) -> (&mut FaultControl, &mut Devices) {
        (&mut self.live, &mut self.devices)
    }

    /// The last step's device sample.
    pub fn last_sample(&self) -> Option<&DeviceSample> {
        self.sample.as_ref()
    }

    /// The unit's Detumbling B-dot, while the unit is in Detumbling.
    pub fn detumble(&self) -> Option<&Detumble> {
        (self.unit.mode() == iadcs_protocol::unit::OperationMode::Detumbling)
            .then(|| self.unit.detumble())
    }

    /// The unit's software (modes, controllers, registers).
    pub fn unit(&self) -> &Firmware {
        &self.unit
    }

    pub fn unit_mut(&mut self) -> &mut Firmware {
        &mut self.unit
    }

    /// The unit as at power-up (a fresh firmware from the config, every device it had switched
    /// off switched on again at once): for tools that reuse one simulation across sessions.
    pub fn power_up_unit(&mut self, c: &Config) -> Result<(), SimulationError> {
        let epoch_ms = epoch_unix_ms(&self.plant);
        self.unit = Firmware::new(c, &self.devices, self.spacecraft.q_a_s, epoch_ms)
            .map_err(SimulationError::Unit)?;
        for &d in crate::unit::firmware::SWITCHED
            .iter()
            .flat_map(|ids| ids.iter())
        {
            self.devices
                .clear(d, crate::devices::faults::FaultTag::PowerCycle);
        }
        Ok(())
    }

    /// The unit and the devices together (power switching).
    pub fn unit_and_devices_mut(&mut self) -> (&mut Firmware, &mut Devices) {
        (&mut self.unit, &mut self.devices)
    }

    /// Applies the unit loop's commands for this step.
    fn actuate(&mut self, act: &Actuation) {
        if let Some(m) = act.mtq_am2 {
            if m.iter().all(|v| v.is_finite()) {
                self.mtq_cmd_am2 = m;
            } else {
                self.rejected_commands += 1;
            }
        }
        for (i, c) in act.wheels.iter().enumerate() {
            if let Some(c) = *c {
                if self.devices.wheels[i].command(c) {
                    self.wheel_cmd[i] = c;
                } else if c != WheelCommand::Idle {
                    self.unit.wheel_refused();
                }
            }
        }
    }

    /// Commands the magnetorquers (rods X, Y, Z, A·m²) from the next step on (each rod
    /// clamps to its maximum dipole); false, counted in [`Self::rejected_commands`] and the
    /// previous command kept, if a value is not finite, and false while the in-process
    /// unit's Detumbling or pointing loop owns the torquers.
    pub fn set_mtq_command(&mut self, cmd_am2: [f64; 3]) -> bool {
        if cmd_am2.iter().any(|v| !v.is_finite()) {
            self.rejected_commands += 1;
            return false;
        }
        if self.unit.owns_torquers() {
            return false;
        }
        self.mtq_cmd_am2 = cmd_am2;
        true
    }

    /// Actuator commands refused for a non-finite value (magnetorquer or wheel).
    pub fn rejected_commands(&self) -> u64 {
        self.rejected_commands
    }

    /// Commands wheel `i` (0, 1, 2 = X, Y, Z); false if the wheel refused it (drive off, in
    /// reset, or a non-finite value) or `i` is out of range.
    pub fn set_wheel_command(&mut self, i: usize, cmd: WheelCommand) -> bool {
        let accepted = self
            .devices
            .wheels
            .get_mut(i)
            .is_some_and(|w| w.command(cmd));
        if accepted {
            self.wheel_cmd[i] = cmd;
        } else if !cmd.is_finite() {
            self.rejected_commands += 1;
        }
        accepted
    }

    /// Scheduled fault actions the devices refused (0 for a validated config).
    pub fn schedule_errors(&self) -> u64 {
        self.schedule_errors
    }

    /// |ω| now, rad/s.
    pub fn rate_radps(&self) -> f64 {
        self.plant.attitude().omega_a_radps.norm()
    }

    /// The body rate now, A, rad/s.
    pub fn omega_a_radps(&self) -> Vector3<f64> {
        self.plant.attitude().omega_a_radps
    }
}

/// When the body rate settled below a limit (the detumble target: the star tracker's rate
/// limit, paper §6): fed |ω| each step, it knows the first time below and the time from which
/// it stayed below to the end. `simulate` prints it; a campaign run's detumble time is it.
#[derive(Debug, Clone)]
pub struct RateSettle {
    limit_radps: f64,
    /// First time |ω| was below the limit.
    pub first_below_s: Option<f64>,
    /// Last time |ω| was at or above the limit.
    last_above_s: Option<f64>,
    last_t_s: f64,
}

impl RateSettle {
    pub fn new(limit_radps: f64) -> Self {
        Self {
            limit_radps,
            first_below_s: None,
            last_above_s: None,
            last_t_s: 0.0,
        }
    }

    /// |ω| = `w_radps` at `t_s`.
    pub fn rate(&mut self, t_s: f64, w_radps: f64) {
        if w_radps < self.limit_radps {
            self.first_below_s.get_or_insert(t_s);
        } else {
            self.last_above_s = Some(t_s);
        }
        self.last_t_s = t_s;
    }

    /// From when on |ω| stayed below the limit to the end (`None` if it is above at the end).
    pub fn settled_s(&self, end_s: f64) -> Option<f64> {
        self.first_below_s?;
        match self.last_above_s {
            Some(t) if t >= end_s || t >= self.last_t_s => None,
            Some(t) => self
                .first_below_s
                .map(|first| if first > t { first } else { t }),
            None => self.first_below_s,
        }
    }
}

#[cfg(test)]
mod settle_tests {
    use super::RateSettle;

    #[test]
    fn settled_time() {
        let mut s = RateSettle::new(1.0);
        for (t, w) in [(0.0, 2.0), (1.0, 0.5), (2.0, 1.5), (3.0, 0.5), (4.0, 0.4)] {
            s.rate(t, w);
        }
        assert_eq!(s.first_below_s, Some(1.0));
        assert_eq!(s.settled_s(4.0), Some(2.0));
        s.rate(5.0, 1.2);
        assert_eq!(s.settled_s(5.0), None);
    }
}
