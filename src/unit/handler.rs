//! The unit's command handler: what an on-board computer that runs its own control gets from
//! the emulated iADCS-100 (protocol SPEC §6). Called on the step thread between steps, one
//! request at a time, so nothing here allocates or blocks.
//!
//! Every command of the unit's set is handled with the unit's semantics (SPEC §6): identity,
//! the unit clock ([`UnitClock`], in the firmware), resets, power switching, every telemetry
//! read (from the sensors as the unit reports them: member update intervals, HIL values),
//! subscriptions, the HIL register and set values, the magnetorquers and wheels (all and per
//! device), the B-dot gain and relax time, and the seven operation modes with their windows
//! (the loops themselves run in [`super::firmware`]).
//!
//! Errors (SPEC §2): the crate's range checks (§6.4) and the device limits here give
//! `OutOfRange` with the field's offset (a dipole beyond the rod's maximum, a wheel speed or
//! acceleration beyond the wheel's, a relax time not shorter than the B-dot cycle); direct
//! actuator commands while Safe or a loop owns the actuators, a mode change the mode table
//! refuses, a `Stop` of a mode that is not running: `NotAllowedInMode` with the mode; a device
//! that is switched off, booting, or refuses (a wheel in reset): `DeviceFailure` with its HIL
//! bit; during the unit's own boot after a reset or power cycle, every command: `Busy`.

use super::firmware::{PointingTarget, Refusal, Window};
use super::tm::{self, Mounting, RPM_PER_RADPS};
use crate::devices::reaction_wheel::WheelCommand;
use crate::devices::{unit_quaternion_wxyz, SimTime};
use crate::link::Peer;
use crate::simulation::{DeviceSample, Simulation};
use iadcs_protocol::unit::{
    hil, Accel, BdotGain, Command, DateTime, Dipole, Dipoles, HilStatus, Identity, Interval64,
    MagField, Member, ModeWindow, Op, OperationMode, PowerSwitch, Response, RwId, RwSpeed,
    RwSpeeds, StandardTm, StartStop, Subscription, SunPointingStatus, TargetPointingStatus,
};
use iadcs_protocol::{CommandId, ErrorCode, ErrorReply};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Subscriptions held at once.
pub const MAX_SUBSCRIPTIONS: usize = 16;
/// Shortest push interval, ms.
pub const MIN_SUBSCRIPTION_MS: u32 = 1;
/// The unit's name in `Identify`.
pub const IDENTITY: [u8; 8] = *b"iADCS100";
/// Members (SPEC `Member`) whose update interval is kept.
const MEMBERS: usize = 14;

/// An error reply.
fn err(code: ErrorCode, detail: u16) -> ErrorReply {
    ErrorReply::new(code, detail)
}

fn out_of_range(offset: u16) -> ErrorReply {
    err(ErrorCode::OutOfRange, offset)
}

/// A refusal of the firmware as an error reply.
fn refused(r: Refusal) -> ErrorReply {
    match r {
        Refusal::Mode(m) => err(ErrorCode::NotAllowedInMode, m as u16),
        Refusal::Device(bit) => err(ErrorCode::DeviceFailure, bit as u16),
    }
}

/// A wire quaternion (scalar first) as a unit quaternion; the crate checked its norm.
fn unit_q(q: [f32; 4]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(
        f64::from(q[0]),
        f64::from(q[1]),
        f64::from(q[2]),
        f64::from(q[3]),
    ))
}

fn v3(v: [f32; 3]) -> Vector3<f64> {
    Vector3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
}

/// One subscription: telemetry `id` pushed every `interval_ns` to `peer`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Subscribed {
    pub id: CommandId,
    pub peer: Peer,
    pub interval_ns: i64,
    pub next_ns: i64,
}

/// The unit's registers and settings.
pub struct UnitHandler {
    mounting: Mounting,
    /// Per rod: the direct target (mA·m²) and when it was set.
    mtq_target_ma_m2: [i16; 3],
    mtq_target_t: [SimTime; 3],
    relax_ms: i16,
    member_ms: [u64; MEMBERS],
    /// The error register (SPEC §2.1): device failures latched until `ClearErrorRegister`.
    error_latched: u32,
    /// Per wheel: max |speed| rad/s, max |acceleration| rad/s².
    wheel_max_radps: [f64; 3],
    wheel_max_radps2: [f64; 3],
    mtq_max_am2: [f64; 3],
    subs: [Option<Subscribed>; MAX_SUBSCRIPTIONS],
    /// Requests answered with an error, by code (index = code value).
    pub errors_by_code: [u64; 8],
}

/// The default member update intervals, ms (the devices' configured sample periods where the
/// member is a device; 1000 ms otherwise).
fn default_member_ms(c: &crate::config::Config) -> [u64; MEMBERS] {
    let ms = |s: f64| (s * 1e3).round().max(1.0) as u64;
    let d = &c.devices;
    let mut m = [1000; MEMBERS];
    m[Member::Gyro1 as usize] = ms(d.gyro1.sample_period_s);
    m[Member::Gyro2 as usize] = ms(d.gyro2.sample_period_s);
    m[Member::Magnetometer as usize] = ms(d.magnetometer.sample_period_s);
    m[Member::St200 as usize] = ms(d.star_tracker.sample_period_s);
    m
}

impl UnitHandler {
    /// The unit at power-up: Idle, clock at the scenario epoch (UTC), actuators idle.
    pub fn new(c: &crate::config::Config, sim: &Simulation) -> Self {
        let d = sim.devices();
        let wheel = |i: usize| {
            let w = &d.wheels[i];
            let j = w.rotor_inertia_kgm2();
            (w.max_momentum_nms() / j, w.max_torque_nm() / j)
        };
        let rods = d.mtq.rods();
        Self {
            mounting: Mounting {
                q_st_a: *d.star_tracker.q_st_a(),
                q_a_s: sim.spacecraft().q_a_s,
                q_g1_s: unit_quaternion_wxyz(&c.devices.gyro1.mount_q_sensor_s),
            },
            mtq_target_ma_m2: [0; 3],
            mtq_target_t: [SimTime::from_ns(0); 3],
            relax_ms: (c.unit.detumble.mtq_relax_time_s * 1e3).round() as i16,
            member_ms: default_member_ms(c),
            error_latched: 0,
            wheel_max_radps: [wheel(0).0, wheel(1).0, wheel(2).0],
            wheel_max_radps2: [wheel(0).1, wheel(1).1, wheel(2).1],
            mtq_max_am2: [0, 1, 2].map(|i| rods[i].max_dipole_am2()),
            subs: [None; MAX_SUBSCRIPTIONS],
            errors_by_code: [0; 8],
        }
    }

    /// Live subscriptions.
    pub fn subscriptions(&self) -> impl Iterator<Item = &Subscribed> {
        self.subs.iter().flatten()
    }

    /// Handles one request from `from`; the reply to send back.
    pub fn handle(
        &mut self,
        cmd: &Command,
        from: Peer,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        // The crate-checkable ranges first (SPEC §6.4), then the device limits here; while the
        // unit boots, nothing.
        let r = match cmd.check() {
            Ok(()) if sim.unit().busy(sim.time()) => Err(err(ErrorCode::Busy, 0)),
            Ok(()) => self.dispatch(cmd, from, sim),
            Err(e) => Err(e.reply()),
        };
        if let Err(e) = &r {
            self.errors_by_code[(e.code as usize).min(7)] += 1;
        }
        r
    }

    fn ack(cmd: &Command) -> Result<Response, ErrorReply> {
        Ok(Response::Ack(cmd.id()))
    }

    /// Direct torquer commands: refused in Safe and while a loop owns the torquers.
    fn torquers_free(sim: &Simulation) -> Result<(), ErrorReply> {
        sim.unit().torquers_free().map_err(refused)
    }

    /// Direct wheel commands: refused in Safe, while a loop owns the wheels, and while the
    /// wheels are off or booting.
    fn wheels_free(sim: &Simulation) -> Result<(), ErrorReply> {
        sim.unit().wheels_free(sim.time(), 0).map_err(refused)
    }

    /// As [`Self::wheels_free`] for wheel `i` (its own bit in a `DeviceFailure`).
    fn wheel_free(sim: &Simulation, i: usize) -> Result<(), ErrorReply> {
        sim.unit().wheels_free(sim.time(), i).map_err(refused)
    }

    /// A start/stop window on the unit clock as simulation time: 0 = now / never; a start in
    /// the past starts now; a stop at or before now is out of range (offset 9).
    fn window(sim: &Simulation, start_ms: u64, stop_ms: u64) -> Result<Window, ErrorReply> {
        let clock = sim.unit().clock();
        let now = sim.time().as_ns();
        let start_ns = if start_ms == 0 {
            i64::MIN
        } else {
            clock.sim_ns_at(start_ms).max(now)
        };
        let stop_ns = match stop_ms {
            0 => None,
            ms => {
                let t = clock.sim_ns_at(ms);
                if t <= now {
                    return Err(out_of_range(9));
                }
                Some(t)
            }
        };
        Ok(Window { start_ns, stop_ns })
    }

    /// A `Start`/`Stop` of a mode with a window.
    fn mode_window(
        &mut self,
        cmd: &Command,
        mode: OperationMode,
        w: &ModeWindow,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        if w.start == StartStop::Stop {
            sim.unit_mut().stop_mode(mode).map_err(refused)?;
            return Self::ack(cmd);
        }
        let window = Self::window(sim, w.start_ms, w.stop_ms)?;
        let now = sim.time();
        let axis = sim.unit().config().nadir_axis_s;
        let fw = sim.unit_mut();
        match mode {
            OperationMode::Detumbling => fw.start_detumbling(window),
            _ => fw.start_pointing(
                mode,
                window,
                PointingTarget::Nadir {
                    axis_s: Vector3::from(axis),
                },
                now,
            ),
        }
        .map_err(refused)?;
        self.loop_took_torquers(now);
        Self::ack(cmd)
    }

    /// A loop owns the torquers now: the direct targets are gone (they do not come back when
    /// the loop ends; the rods are then at 0).
    fn loop_took_torquers(&mut self, now: SimTime) {
        for i in 0..3 {
            self.set_rod(i, 0, now);
        }
    }

    fn dispatch(
        &mut self,
        cmd: &Command,
        from: Peer,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        use Command as C;
        let now = sim.time();
        match *cmd {
            C::Identify => Ok(Response::Identify(Identity { name: IDENTITY })),
            C::SoftwareReset => {
                self.reset(sim);
                Self::ack(cmd)
            }
            C::InterfaceReset => {
                self.subs = [None; MAX_SUBSCRIPTIONS];
                Self::ack(cmd)
            }
            C::SetDateTime(DateTime { seconds, millis }) => {
                sim.unit_mut()
                    .clock_mut()
                    .set_to(u64::from(seconds) * 1000 + u64::from(millis), now);
                Self::ack(cmd)
            }
            C::GetDateTime => {
                let ms = sim.unit().clock().ms(now);
                Ok(Response::GetDateTime(DateTime {
                    seconds: u32::try_from(ms / 1000).unwrap_or(u32::MAX),
                    millis: (ms % 1000) as u16,
                }))
            }
            C::PowerCycle(p) => {
                let on = p.state == PowerSwitch::On;
                if p.devices & super::firmware::power_bits::IADCS != 0 {
                    // The unit itself: a reboot (registers to power-up, then Busy while it boots).
                    self.reset(sim);
                }
                let (fw, devices) = sim.unit_and_devices_mut();
                fw.power_switch(on, p.devices, now, devices);
                Self::ack(cmd)
            }
            C::ClearErrorRegister => {
                self.error_latched = 0;
                Self::ack(cmd)
            }
            C::SetMemberUpdateInterval(m) => self.set_member(cmd, m.member, m.interval_ms, sim),
            C::GetMemberUpdateInterval(m) => Ok(Response::GetMemberUpdateInterval(Interval64 {
                interval_ms: self.member_ms[m.member as usize],
            })),
            C::SetStUpdateInterval(i) => self.set_member(cmd, Member::St200, i.interval_ms, sim),
            C::SetGyro1UpdateInterval(i) => {
                self.set_member(cmd, Member::Gyro1, u64::from(i.interval_ms), sim)
            }
            C::SetGyro2UpdateInterval(i) => {
                self.set_member(cmd, Member::Gyro2, u64::from(i.interval_ms), sim)
            }
            C::SetMagUpdateInterval(i) => {
                self.set_member(cmd, Member::Magnetometer, u64::from(i.interval_ms), sim)
            }
            C::SetHilStatus(HilStatus { mask }) => {
                sim.unit_mut().set_hil_mask(mask);
                Self::ack(cmd)
            }
            C::GetHilStatus => Ok(Response::GetHilStatus(HilStatus {
                mask: sim.unit().hil_mask(),
            })),
            C::Subscribe(s) => self.subscribe(cmd, s, from, now),
            C::UnsubscribeAll => {
                self.subs = [None; MAX_SUBSCRIPTIONS];
                Self::ack(cmd)
            }
            // --- HIL set values: the device goes to HIL and reports the value (SPEC §2.1)
            C::HilSetSunSensors(v) => {
                let bits = (0..6).fold(0, |m, i| m | hil::sun(i));
                sim.unit_mut().inject(bits, |h| h.sun = Some(v));
                Self::ack(cmd)
            }
            C::HilSetStQuaternion(q) => {
                let q = unit_q(q.q);
                sim.unit_mut().inject(hil::ST, |h| h.q_s_i = Some(q));
                Self::ack(cmd)
            }
            C::HilSetGyro1Rate(g) => {
                sim.unit_mut()
                    .inject(hil::GYRO1, |h| h.gyro1_s_radps = Some(v3(g.radps)));
                Self::ack(cmd)
            }
            C::HilSetGyro2Rate(g) => {
                sim.unit_mut()
                    .inject(hil::GYRO2, |h| h.gyro2_s_radps = Some(v3(g.radps)));
                Self::ack(cmd)
            }
            C::HilSetAccel(a) => {
                sim.unit_mut()
                    .inject(hil::ACCEL, |h| h.accel_s_mps2 = Some(a.mps2));
                Self::ack(cmd)
            }
            C::HilSetMagField(m) => {
                sim.unit_mut()
                    .inject(hil::MAG, |h| h.mag_s_t = Some(v3(m.tesla)));
                Self::ack(cmd)
            }
            C::GetSunSensors | C::GetAccel => self.telemetry(cmd.op(), sim),
            // --- magnetorquers
            C::SetDipoleAllMtqs(Dipoles { ma_m2 }) => {
                Self::torquers_free(sim)?;
                for (i, v) in ma_m2.iter().enumerate() {
                    self.check_dipole(i, *v, 2 * i as u16)?;
                }
                for (i, v) in ma_m2.iter().enumerate() {
                    self.set_rod(i, *v, now);
                }
                self.apply_mtq(sim);
                Self::ack(cmd)
            }
            C::GetDipoleAllMtqs => Ok(Response::GetDipoleAllMtqs(Dipoles {
                ma_m2: self.rod_targets(sim),
            })),
            C::SuspendAllMtqs => self.suspend(cmd, [true; 3], true, sim),
            C::ResumeAllMtqs => self.suspend(cmd, [true; 3], false, sim),
            C::StopAllMtqs => {
                Self::torquers_free(sim)?;
                for i in 0..3 {
                    self.set_rod(i, 0, now);
                }
                self.apply_mtq(sim);
                Self::ack(cmd)
            }
            C::SetMtqRelaxTime(r) => {
                // The relax window must leave the B-dot cycle time to sample and actuate.
                let period_ms = sim.unit().config().detumble.control_period_s * 1e3;
                if f64::from(r.ms) >= period_ms {
                    return Err(out_of_range(0));
                }
                self.relax_ms = r.ms;
                sim.unit_mut().set_relax_time(f64::from(r.ms) * 1e-3);
                Self::ack(cmd)
            }
            C::SetMtqXDipole(d) => self.set_one_rod(cmd, 0, d, sim),
            C::SetMtqYDipole(d) => self.set_one_rod(cmd, 1, d, sim),
            C::SetMtqZDipole(d) => self.set_one_rod(cmd, 2, d, sim),
            C::GetMtqXDipole => Ok(Response::GetMtqXDipole(self.rod(0, sim))),
            C::GetMtqYDipole => Ok(Response::GetMtqYDipole(self.rod(1, sim))),
            C::GetMtqZDipole => Ok(Response::GetMtqZDipole(self.rod(2, sim))),
            C::SuspendMtqX => self.suspend(cmd, [true, false, false], true, sim),
            C::SuspendMtqY => self.suspend(cmd, [false, true, false], true, sim),
            C::SuspendMtqZ => self.suspend(cmd, [false, false, true], true, sim),
            C::ResumeMtqX => self.suspend(cmd, [true, false, false], false, sim),
            C::ResumeMtqY => self.suspend(cmd, [false, true, false], false, sim),
            C::ResumeMtqZ => self.suspend(cmd, [false, false, true], false, sim),
            C::StopMtqX => self.set_one_rod(cmd, 0, Dipole { ma_m2: 0 }, sim),
            C::StopMtqY => self.set_one_rod(cmd, 1, Dipole { ma_m2: 0 }, sim),
            C::StopMtqZ => self.set_one_rod(cmd, 2, Dipole { ma_m2: 0 }, sim),
            // --- wheels
            C::SetSpeedAllRws(RwSpeeds { rpm }) => {
                Self::wheels_free(sim)?;
                for (i, v) in rpm.iter().enumerate() {
                    self.check_speed(i, *v, 2 * i as u16)?;
                }
                self.wheels(sim, rpm.map(speed_cmd))?;
                Self::ack(cmd)
            }
            C::GetSpeedAllRws => self.telemetry(cmd.op(), sim),
            C::SetAccAllRws(a) => {
                Self::wheels_free(sim)?;
                for (i, v) in a.rpmps.iter().enumerate() {
                    self.check_accel(i, *v, 2 * i as u16)?;
                }
                self.wheels(sim, a.rpmps.map(accel_cmd))?;
                Self::ack(cmd)
            }
            C::SetSleepAllRws(m) => {
                Self::wheels_free(sim)?;
                self.wheels(sim, [sleep_cmd(m.mode); 3])?;
                Self::ack(cmd)
            }
            C::SetRwXSpeed(s) => self.set_wheel_speed(cmd, 0, s, sim),
            C::SetRwYSpeed(s) => self.set_wheel_speed(cmd, 1, s, sim),
            C::SetRwZSpeed(s) => self.set_wheel_speed(cmd, 2, s, sim),
            C::GetRwXSpeed | C::GetRwYSpeed | C::GetRwZSpeed => self.telemetry(cmd.op(), sim),
            C::SetRwXAccel(a) => self.set_wheel_accel(cmd, 0, a.rpmps, sim),
            C::SetRwYAccel(a) => self.set_wheel_accel(cmd, 1, a.rpmps, sim),
            C::SetRwZAccel(a) => self.set_wheel_accel(cmd, 2, a.rpmps, sim),
            C::SetRwXSleep(m) => self.set_wheel(cmd, 0, sleep_cmd(m.mode), sim),
            C::SetRwYSleep(m) => self.set_wheel(cmd, 1, sleep_cmd(m.mode), sim),
            C::SetRwZSleep(m) => self.set_wheel(cmd, 2, sleep_cmd(m.mode), sim),
            C::GetRwXId => Ok(Response::GetRwXId(RwId { id: WHEEL_ID[0] })),
            C::GetRwYId => Ok(Response::GetRwYId(RwId { id: WHEEL_ID[1] })),
            C::GetRwZId => Ok(Response::GetRwZId(RwId { id: WHEEL_ID[2] })),
            // --- control settings
            C::SetBdotGain(BdotGain { gain }) => {
                sim.unit_mut().set_bdot_gain(f64::from(gain));
                Self::ack(cmd)
            }
            C::GetBdotGain => Ok(Response::GetBdotGain(BdotGain {
                gain: sim.unit().bdot_gain() as f32,
            })),
            // --- modes
            C::ModeIdle => self.plain_mode(cmd, OperationMode::Idle, sim),
            C::ModeMeasurement => self.plain_mode(cmd, OperationMode::Measurement, sim),
            C::ModeSafe => self.plain_mode(cmd, OperationMode::Safe, sim),
            C::ModeDetumbling(w) => self.mode_window(cmd, OperationMode::Detumbling, &w, sim),
            C::ModeNadirPointing(w) => self.mode_window(cmd, OperationMode::NadirPointing, &w, sim),
            C::ModeSunPointing(p) => {
                if p.start == StartStop::Stop {
                    sim.unit_mut()
                        .stop_mode(OperationMode::SunPointing)
                        .map_err(refused)?;
                    return Self::ack(cmd);
                }
                let window = Self::window(sim, p.start_ms, p.stop_ms)?;
                let axis_s = v3(p.target_sun_b);
                sim.unit_mut()
                    .start_pointing(
                        OperationMode::SunPointing,
                        window,
                        PointingTarget::Sun { axis_s },
                        now,
                    )
                    .map_err(refused)?;
                self.loop_took_torquers(now);
                Self::ack(cmd)
            }
            C::ModeTargetPointing(p) => {
                if p.start == StartStop::Stop {
                    sim.unit_mut()
                        .stop_mode(OperationMode::TargetPointing)
                        .map_err(refused)?;
                    return Self::ack(cmd);
                }
                let window = Self::window(sim, p.start_ms, p.stop_ms)?;
                let (q0, q1) = (unit_q(p.q_start_i), unit_q(p.q_stop_i));
                if window.stop_ns.is_none() && q0.angle_to(&q1) > 1e-6 {
                    // No stop time, no slew: the stop attitude must be the start's.
                    return Err(out_of_range(33));
                }
                sim.unit_mut()
                    .start_pointing(
                        OperationMode::TargetPointing,
                        window,
                        PointingTarget::Attitude {
                            q_start_s_i: q0,
                            q_stop_s_i: q1,
                        },
                        now,
                    )
                    .map_err(refused)?;
                self.loop_took_torquers(now);
                Self::ack(cmd)
            }
            C::GetStandardTm
            | C::GetExtendedTm
            | C::GetPowerStatus
            | C::GetSensorTm
            | C::GetActuatorTm
            | C::GetAttitudeTm
            | C::GetExtSensorTm
            | C::GetExtActuatorTm
            | C::GetExtAttitudeTm
            | C::GetMagneticTm
            | C::GetGyro1Rate
            | C::GetGyro2Rate
            | C::GetMagField
            | C::GetSunPointingStatus
            | C::GetTargetPointingStatus => self.telemetry(cmd.op(), sim),
        }
    }

    fn plain_mode(
        &mut self,
        cmd: &Command,
        mode: OperationMode,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        let had_loop = sim.unit().owns_torquers();
        sim.unit_mut().enter_plain(mode).map_err(refused)?;
        if had_loop || matches!(mode, OperationMode::Idle | OperationMode::Safe) {
            // Actuators off on entry (the firmware switches the plant's at the next step).
            let now = sim.time();
            for i in 0..3 {
                self.set_rod(i, 0, now);
            }
        }
        Self::ack(cmd)
    }

    /// The last step's sample with the sensors as the unit reports them (member intervals,
    /// HIL values); `None` before the first step.
    fn reported(sim: &Simulation) -> Option<DeviceSample> {
        let mut s = *sim.last_sample()?;
        if let Some(v) = sim.unit().view() {
            s.gyro1 = v.gyro1;
            s.gyro2 = v.gyro2;
            s.magnetometer = v.magnetometer;
            s.star_tracker = v.star_tracker;
        }
        Some(s)
    }

    /// The rods' targets as telemetry reports them: the loop's command while a loop owns the
    /// torquers, else the last direct targets (mA·m²).
    fn rod_targets(&self, sim: &Simulation) -> [i16; 3] {
        let fw = sim.unit();
        if fw.owns_torquers() {
            fw.loop_mtq_am2().map(|m| tm::sat_i16(m * 1e3))
        } else {
            self.mtq_target_ma_m2
        }
    }

    /// The return data of a telemetry read (`op` has response data), from the last step's
    /// sample as the unit reports it; `Busy` before the first step.
    pub fn telemetry(&self, op: Op, sim: &Simulation) -> Result<Response, ErrorReply> {
        let now = sim.time();
        let Some(s) = Self::reported(sim) else {
            return Err(err(ErrorCode::Busy, 0));
        };
        let s = &s;
        let fw = sim.unit();
        let c = fw.clock();
        let rods = self.rod_targets(sim);
        let view = fw.view();
        let accel = view.map_or([0.0; 3], |v| v.accel_s_mps2);
        Ok(match op {
            Op::GetStandardTm => Response::GetStandardTm(self.standard_tm(s, sim)),
            Op::GetExtendedTm => Response::GetExtendedTm(iadcs_protocol::unit::ExtendedTm {
                standard: self.standard_tm(s, sim),
                sensor: tm::sensor_tm(s, c, accel),
                actuator: tm::actuator_tm(s, rods),
                attitude: self.attitude_tm(s, sim),
            }),
            Op::GetPowerStatus => Response::GetPowerStatus(self.power(s, sim)),
            Op::GetSensorTm => Response::GetSensorTm(tm::sensor_tm(s, c, accel)),
            Op::GetActuatorTm => Response::GetActuatorTm(tm::actuator_tm(s, rods)),
            Op::GetAttitudeTm => Response::GetAttitudeTm(self.attitude_tm(s, sim)),
            Op::GetExtSensorTm => Response::GetExtSensorTm(tm::ext_sensor_tm(
                s,
                c,
                accel,
                view.map_or(SimTime::ZERO, |v| v.accel_t),
            )),
            Op::GetExtActuatorTm => {
                Response::GetExtActuatorTm(tm::ext_actuator_tm(s, rods, self.rod_times(sim), c))
            }
            Op::GetExtAttitudeTm => {
                Response::GetExtAttitudeTm(iadcs_protocol::unit::ExtAttitudeTm {
                    attitude: self.attitude_tm(s, sim),
                    st_ms: c.ms(s.star_tracker.t_meas),
                })
            }
            Op::GetMagneticTm => Response::GetMagneticTm(tm::magnetic_tm(s, c)),
            Op::GetGyro1Rate => Response::GetGyro1Rate(tm::gyro_tm(&s.gyro1, c)),
            Op::GetGyro2Rate => Response::GetGyro2Rate(tm::gyro_tm(&s.gyro2, c)),
            Op::GetMagField => Response::GetMagField(MagField {
                tesla: [0, 1, 2].map(|i| s.magnetometer.value.b_m_t[i] as f32),
            }),
            Op::GetAccel => Response::GetAccel(Accel { mps2: accel }),
            Op::GetSunSensors => {
                // PicSat has no sun sensors: only HIL values, else the device is absent.
                let sun_bits = (0..6).fold(0, |m, i| m | hil::sun(i));
                match fw.hil_values().sun {
                    Some(v) if fw.hil_mask() & sun_bits != 0 => Response::GetSunSensors(v),
                    _ => {
                        return Err(err(
                            ErrorCode::DeviceFailure,
                            hil::sun(0).trailing_zeros() as u16,
                        ))
                    }
                }
            }
            Op::GetSpeedAllRws => Response::GetSpeedAllRws(RwSpeeds {
                rpm: tm::wheel_rpm(s),
            }),
            Op::GetDipoleAllMtqs => Response::GetDipoleAllMtqs(Dipoles { ma_m2: rods }),
            Op::GetDateTime => {
                let ms = c.ms(now);
                Response::GetDateTime(DateTime {
                    seconds: u32::try_from(ms / 1000).unwrap_or(u32::MAX),
                    millis: (ms % 1000) as u16,
                })
            }
            Op::GetRwXSpeed => Response::GetRwXSpeed(RwSpeed {
                rpm: tm::wheel_rpm(s)[0],
            }),
            Op::GetRwYSpeed => Response::GetRwYSpeed(RwSpeed {
                rpm: tm::wheel_rpm(s)[1],
            }),
            Op::GetRwZSpeed => Response::GetRwZSpeed(RwSpeed {
                rpm: tm::wheel_rpm(s)[2],
            }),
            Op::GetMtqXDipole => Response::GetMtqXDipole(Dipole { ma_m2: rods[0] }),
            Op::GetMtqYDipole => Response::GetMtqYDipole(Dipole { ma_m2: rods[1] }),
            Op::GetMtqZDipole => Response::GetMtqZDipole(Dipole { ma_m2: rods[2] }),
            Op::GetRwXId => Response::GetRwXId(RwId { id: WHEEL_ID[0] }),
            Op::GetRwYId => Response::GetRwYId(RwId { id: WHEEL_ID[1] }),
            Op::GetRwZId => Response::GetRwZId(RwId { id: WHEEL_ID[2] }),
            Op::GetHilStatus => Response::GetHilStatus(HilStatus {
                mask: fw.hil_mask(),
            }),
            Op::GetBdotGain => Response::GetBdotGain(BdotGain {
                gain: fw.bdot_gain() as f32,
            }),
            Op::Identify => Response::Identify(Identity { name: IDENTITY }),
            Op::GetSunPointingStatus => Response::GetSunPointingStatus(self.sun_status(s, sim)),
            Op::GetTargetPointingStatus => {
                Response::GetTargetPointingStatus(self.target_status(s, sim))
            }
            _ => return Err(out_of_range(0)),
        })
    }

    /// When each rod's reported target was set: the step time while a loop commands them.
    fn rod_times(&self, sim: &Simulation) -> [SimTime; 3] {
        if sim.unit().owns_torquers() {
            [sim.last_sample().map_or(SimTime::ZERO, |s| s.t); 3]
        } else {
            self.mtq_target_t
        }
    }

    /// Attitude telemetry: the pointing loop's estimate while one is engaged, else the star
    /// tracker's last solution and gyro 1 (both as reported) in S.
    fn attitude_tm(&self, s: &DeviceSample, sim: &Simulation) -> iadcs_protocol::unit::AttitudeTm {
        let fw = sim.unit();
        if let Some((q_s_i, omega_s)) = fw.pointing_estimate() {
            return iadcs_protocol::unit::AttitudeTm {
                q: tm::wire_q(&q_s_i),
                omega_radps: [0, 1, 2].map(|i| omega_s[i] as f32),
            };
        }
        tm::attitude_tm(s, &self.mounting)
    }

    fn target_status(&self, s: &DeviceSample, sim: &Simulation) -> TargetPointingStatus {
        let fw = sim.unit();
        let att = self.attitude_tm(s, sim);
        let q_target = match (fw.mode(), fw.target()) {
            (OperationMode::TargetPointing, Some(PointingTarget::Attitude { .. })) => {
                fw.pointing_target().map_or([0.0; 4], |q| tm::wire_q(&q))
            }
            _ => [0.0; 4],
        };
        let state = if fw.mode() == OperationMode::TargetPointing {
            fw.pointing_state()
        } else {
            iadcs_protocol::unit::PointingState::Off
        };
        TargetPointingStatus {
            omega_radps: att.omega_radps,
            q: att.q,
            q_target,
            rw_rpm: tm::wheel_rpm(s).map(f32::from),
            state,
            error_rad: if state == iadcs_protocol::unit::PointingState::Off {
                0.0
            } else {
                fw.pointing_error_rad() as f32
            },
        }
    }

    /// Sun pointing status: the Sun's direction in S from the attitude (no sun sensors:
    /// PicSat's unit derives it from the star tracker and its Sun ephemeris).
    fn sun_status(&self, s: &DeviceSample, sim: &Simulation) -> SunPointingStatus {
        let att = self.attitude_tm(s, sim);
        let q = unit_q(att.q);
        let t = sim.truth();
        // The step's Sun (the environment sample), not a fresh ephemeris evaluation.
        let sun_gcrf = sim.plant().ambient().map_or(Vector3::x(), |a| a.sun_gcrf_m);
        let sun = sun_gcrf - t.r_gcrf_m;
        let valid = s.star_tracker.valid || sim.unit().pointing_estimate().is_some();
        let sun_s = q * sun.normalize();
        SunPointingStatus {
            sun_b: [0, 1, 2].map(|i| sun_s[i] as f32),
            valid: u8::from(valid),
            actuator_rpm: tm::wheel_rpm(s).map(f32::from),
        }
    }

    /// Standard telemetry: registers (SPEC §2.1), unit time, temperatures (not modelled:
    /// 20 °C), power.
    fn standard_tm(&self, s: &DeviceSample, sim: &Simulation) -> StandardTm {
        let fw = sim.unit();
        let now = sim.time();
        let ms = fw.clock().ms(now);
        StandardTm {
            status: fw.status_register(now),
            error: self.error_latched | fw.error_register(&s.faults, s.t),
            control_status: fw.control_status(),
            control_error: fw.control_error(),
            livelihood: livelihood(s, fw.sensors_alive(now), fw.unpowered_mask(now)),
            epoch_s: u32::try_from(ms / 1000).unwrap_or(u32::MAX),
            epoch_ms: (ms % 1000) as u16,
            temp_gyro1_c: 20,
            temp_gyro2_c: 20,
            temp_mtq_x_c: 20,
            temp_mtq_y_c: 20,
            temp_mtq_z_c: 20,
            temp_cpu_c: 20,
            temp_rw_x_c: 20,
            temp_rw_y_c: 20,
            temp_rw_z_c: 20,
            temp_st200_c: 20,
            power: self.power(s, sim),
        }
    }

    fn power(&self, s: &DeviceSample, sim: &Simulation) -> iadcs_protocol::unit::PowerStatus {
        let fw = sim.unit();
        tm::power_status(&fw.config().power, fw.power_on(), s, &self.mtq_max_am2)
    }

    /// Latches the error register after a step (device failures stay set until
    /// `ClearErrorRegister`).
    pub fn after_step(&mut self, sim: &Simulation) {
        if let Some(s) = sim.last_sample() {
            self.error_latched |= sim.unit().error_register(&s.faults, s.t);
        }
    }

    fn set_member(
        &mut self,
        cmd: &Command,
        m: Member,
        ms: u64,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        if ms == 0 {
            return Err(out_of_range(0));
        }
        self.member_ms[m as usize] = ms;
        let now = sim.time();
        sim.unit_mut().set_member_interval(m, ms, now);
        Self::ack(cmd)
    }

    fn subscribe(
        &mut self,
        cmd: &Command,
        s: Subscription,
        from: Peer,
        now: SimTime,
    ) -> Result<Response, ErrorReply> {
        let op = Op::from_id(s.telemetry).ok_or(out_of_range(0))?;
        let readable = op.has_response_data() && op.request().size() == 0;
        if !readable {
            return Err(out_of_range(0));
        }
        // One subscription per command ID; the unit pushes to one peer: a Subscribe from
        // another address moves every subscription there (SPEC §3).
        for x in self.subs.iter_mut().flatten() {
            x.peer = from;
        }
        let slot = self
            .subs
            .iter()
            .position(|x| x.is_some_and(|x| x.id == s.telemetry));
        if s.interval_ms == 0 {
            if let Some(i) = slot {
                self.subs[i] = None;
            }
            return Self::ack(cmd);
        }
        let interval_ns = i64::from(s.interval_ms.max(MIN_SUBSCRIPTION_MS)) * 1_000_000;
        // First push one interval after t₀ (SPEC: at the first step at or after t₀ + k·interval).
        let entry = Subscribed {
            id: s.telemetry,
            peer: from,
            interval_ns,
            next_ns: now.as_ns() + interval_ns,
        };
        let slot = slot.or_else(|| self.subs.iter().position(|x| x.is_none()));
        match slot {
            Some(i) => {
                self.subs[i] = Some(entry);
                Self::ack(cmd)
            }
            None => Err(err(ErrorCode::Busy, 0)),
        }
    }

    /// Calls `push(peer, telemetry)` for every subscription due at `now` (after a step), and
    /// schedules its next push. Pushes land on the steps at or after their due times; a push
    /// never repeats within one step.
    pub fn due_telemetry(&mut self, sim: &Simulation, mut push: impl FnMut(Peer, Response)) {
        let now = sim.time().as_ns();
        for i in 0..MAX_SUBSCRIPTIONS {
            let Some(mut s) = self.subs[i] else { continue };
            if now < s.next_ns {
                continue;
            }
            if let Some(op) = Op::from_id(s.id) {
                if let Ok(r) = self.telemetry(op, sim) {
                    push(s.peer, r);
                }
            }
            s.next_ns += s.interval_ns;
            if s.next_ns <= now {
                // Fell behind (a long step or a coarse interval): the next push one interval on.
                s.next_ns = now + s.interval_ns;
            }
            self.subs[i] = Some(s);
        }
    }

    fn check_dipole(&self, i: usize, ma_m2: i16, offset: u16) -> Result<(), ErrorReply> {
        if f64::from(ma_m2).abs() * 1e-3 > self.mtq_max_am2[i] + 1e-9 {
            return Err(out_of_range(offset));
        }
        Ok(())
    }

    fn check_speed(&self, i: usize, rpm: i16, offset: u16) -> Result<(), ErrorReply> {
        if f64::from(rpm).abs() / RPM_PER_RADPS > self.wheel_max_radps[i] {
            return Err(out_of_range(offset));
        }
        Ok(())
    }

    fn check_accel(&self, i: usize, rpmps: i16, offset: u16) -> Result<(), ErrorReply> {
        if f64::from(rpmps).abs() / RPM_PER_RADPS > self.wheel_max_radps2[i] {
            return Err(out_of_range(offset));
        }
        Ok(())
    }

    fn set_rod(&mut self, i: usize, ma_m2: i16, now: SimTime) {
        self.mtq_target_ma_m2[i] = ma_m2;
        self.mtq_target_t[i] = now;
    }

    fn rod(&self, i: usize, sim: &Simulation) -> Dipole {
        Dipole {
            ma_m2: self.rod_targets(sim)[i],
        }
    }

    /// Hands the direct rod targets (zero where suspended) to the plant.
    fn apply_mtq(&self, sim: &mut Simulation) {
        let sus = sim.unit().mtq_suspended();
        let m = [0, 1, 2].map(|i| {
            if sus[i] {
                0.0
            } else {
                f64::from(self.mtq_target_ma_m2[i]) * 1e-3
            }
        });
        sim.set_mtq_command(m);
    }

    fn set_one_rod(
        &mut self,
        cmd: &Command,
        i: usize,
        d: Dipole,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        Self::torquers_free(sim)?;
        self.check_dipole(i, d.ma_m2, 0)?;
        self.set_rod(i, d.ma_m2, sim.time());
        self.apply_mtq(sim);
        Self::ack(cmd)
    }

    /// Suspend / resume: allowed in every mode but Safe (a loop's rods are zeroed while
    /// suspended, status bit 11).
    fn suspend(
        &mut self,
        cmd: &Command,
        rods: [bool; 3],
        suspend: bool,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        if sim.unit().mode() == OperationMode::Safe {
            return Err(err(ErrorCode::NotAllowedInMode, OperationMode::Safe as u16));
        }
        sim.unit_mut().set_suspended(rods, suspend);
        if !sim.unit().owns_torquers() {
            self.apply_mtq(sim);
        }
        Self::ack(cmd)
    }

    /// Commands all three wheels; `DeviceFailure` (the first refusing wheel's HIL bit) if one
    /// refuses; the others keep what they accepted.
    fn wheels(&mut self, sim: &mut Simulation, cmds: [WheelCommand; 3]) -> Result<(), ErrorReply> {
        let mut refused = None;
        for (i, c) in cmds.into_iter().enumerate() {
            if !sim.set_wheel_command(i, c) && refused.is_none() {
                refused = Some(i);
            }
        }
        match refused {
            Some(i) => Err(err(
                ErrorCode::DeviceFailure,
                hil::RW[i].trailing_zeros() as u16,
            )),
            None => Ok(()),
        }
    }

    fn set_wheel(
        &mut self,
        cmd: &Command,
        i: usize,
        c: WheelCommand,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        Self::wheel_free(sim, i)?;
        if !sim.set_wheel_command(i, c) {
            return Err(err(
                ErrorCode::DeviceFailure,
                hil::RW[i].trailing_zeros() as u16,
            ));
        }
        Self::ack(cmd)
    }

    fn set_wheel_speed(
        &mut self,
        cmd: &Command,
        i: usize,
        s: RwSpeed,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        Self::wheel_free(sim, i)?;
        self.check_speed(i, s.rpm, 0)?;
        self.set_wheel(cmd, i, speed_cmd(s.rpm), sim)
    }

    fn set_wheel_accel(
        &mut self,
        cmd: &Command,
        i: usize,
        rpmps: i16,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        Self::wheel_free(sim, i)?;
        self.check_accel(i, rpmps, 0)?;
        self.set_wheel(cmd, i, accel_cmd(rpmps), sim)
    }

    /// Software reset: registers to their power-up values, actuators off, subscriptions gone,
    /// the unit `Busy` while it boots.
    fn reset(&mut self, sim: &mut Simulation) {
        let now = sim.time();
        sim.unit_mut().reset(now);
        self.relax_ms = (sim.unit().relax_time_s() * 1e3).round() as i16;
        self.subs = [None; MAX_SUBSCRIPTIONS];
        for i in 0..3 {
            self.set_rod(i, 0, now);
        }
        self.error_latched = 0;
    }
}

/// The wheels' IDs (`GetRwXId`…): "RW" and the axis.
const WHEEL_ID: [u32; 3] = [0x5257_0000, 0x5257_0001, 0x5257_0002];

/// A sleep mode as a wheel command: coast = motor off; passive brake = windings shorted.
fn sleep_cmd(m: iadcs_protocol::unit::SleepMode) -> WheelCommand {
    match m {
        iadcs_protocol::unit::SleepMode::Coast => WheelCommand::Idle,
        iadcs_protocol::unit::SleepMode::PassiveBrake => WheelCommand::Brake,
    }
}

fn speed_cmd(rpm: i16) -> WheelCommand {
    WheelCommand::Speed {
        radps: f64::from(rpm) / RPM_PER_RADPS,
    }
}

fn accel_cmd(rpmps: i16) -> WheelCommand {
    WheelCommand::Acceleration {
        radps2: f64::from(rpmps) / RPM_PER_RADPS,
    }
}

/// The livelihood register (SPEC §2.1, HIL bit numbering): a sensor is alive while it gives
/// valid, recent frames (`sensors`, from the firmware), an actuator while it is not off; a
/// device the unit switched off or that is still booting (`unpowered`) is not.
fn livelihood(s: &DeviceSample, sensors: u32, unpowered: u32) -> u32 {
    let mut alive = sensors;
    for i in 0..3 {
        alive |= hil::MTQ[i];
        if s.wheels[i].mode != crate::devices::reaction_wheel::WheelMode::Off {
            alive |= hil::RW[i];
        }
    }
    alive & !unpowered
}
