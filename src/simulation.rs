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
use crate::devices::star_tracker::{StOutput, StTruth};
use crate::devices::{DeviceError, DeviceId, Devices, SimTime};
use crate::dynamics::attitude::MAX_WHEELS;
use crate::dynamics::orbit::{EarthContext, OrbitFault};
use crate::dynamics::plant::{Plant, Truth};
use crate::dynamics::spacecraft::Spacecraft;
use crate::link::control::FaultControl;
use crate::scenario::{self, ScenarioError};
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
    #[error("the plant has no environment attached (the magnetometer and star tracker need it)")]
    NoAmbient,
    #[error("the plant stopped: {0}")]
    PlantStopped(OrbitFault),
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
    detumble: Option<Detumble>,
    mtq_cmd_am2: [f64; 3],
    wheel_cmd: [WheelCommand; N_WHEELS],
    sample: Option<DeviceSample>,
    schedule_errors: u64,
    rejected_commands: u64,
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
        let mode = controller.unwrap_or(c.controller.mode);
        let detumble =
            (mode == ControllerMode::Bdot).then(|| Detumble::new(&c.controller, &c.devices));
        Ok(Self {
            plant,
            spacecraft,
            devices,
            live: FaultControl::new(),
            detumble,
            mtq_cmd_am2: [0.0; 3],
            wheel_cmd: [WheelCommand::Idle; N_WHEELS],
            sample: None,
            schedule_errors: 0,
            rejected_commands: 0,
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

        let truth = self.plant.truth();
        let env = *self.plant.ambient().ok_or(SimulationError::NoAmbient)?;
        let d = &mut self.devices;
        let g = GyroTruth {
            omega_a_radps: truth.omega_a_radps,
        };
        let gyro1 = d.gyro1.sample(&g, t);
        let gyro2 = d.gyro2.sample(&g, t);
        let magnetometer = d.magnetometer.sample(
            &MagTruth {
                b_a_t: env.b_a_t,
                m_mtq_s_am2: d.mtq.dipole_s_am2(),
            },
            t,
        );
        let star_tracker = d.star_tracker.sample(
            &StTruth {
                q_a_i: truth.q_a_i,
                omega_a_radps: truth.omega_a_radps,
                r_sc_gcrf_m: truth.r_gcrf_m,
                sun_gcrf_m: env.sun_gcrf_m,
                moon_gcrf_m: env.moon_gcrf_m,
            },
            t,
        );

        if let Some(c) = &mut self.detumble {
            self.mtq_cmd_am2 = c.update(t, &magnetometer);
        }

        let mtq = d.mtq.step(&self.mtq_cmd_am2, &env.b_a_t, dt_ns);
        let mut wheels = [d.wheels[0].step(truth.h_wheels_nms[0], dt_ns); N_WHEELS];
        for (i, w) in wheels.iter_mut().enumerate().skip(1) {
            *w = d.wheels[i].step(truth.h_wheels_nms[i], dt_ns);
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
        Ok(sample)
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

    /// The in-process detumble controller, if it runs.
    pub fn detumble(&self) -> Option<&Detumble> {
        self.detumble.as_ref()
    }

    /// Commands the magnetorquers (rods X, Y, Z, A·m²) from the next step on (each rod
    /// clamps to its maximum dipole); false, counted in [`Self::rejected_commands`] and the
    /// previous command kept, if a value is not finite, and false while the in-process
    /// controller runs (it owns the torquers).
    pub fn set_mtq_command(&mut self, cmd_am2: [f64; 3]) -> bool {
        if cmd_am2.iter().any(|v| !v.is_finite()) {
            self.rejected_commands += 1;
            return false;
        }
        if self.detumble.is_some() {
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
