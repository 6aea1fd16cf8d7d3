//! The unit's command handler: what an on-board computer that runs its own control gets from
//! the emulated iADCS-100 (protocol SPEC §6). Called on the step thread between steps, one
//! request at a time, so nothing here allocates or blocks.
//!
//! Handled here: identity, date-time (the unit clock, [`UnitClock`]), resets, standard /
//! extended / sensor / actuator / attitude / magnetic telemetry, each gyro and the
//! magnetometer read, member update intervals (stored and read back), the HIL status read,
//! subscriptions (pushed telemetry at their intervals, to the peer that subscribed), the
//! magnetorquer dipoles (all and per rod, suspend / resume / stop, relax time), the wheels
//! (speed, acceleration and sleep, all and per wheel, speed read, ID), the B-dot gain, and the
//! three modes without a control loop (Idle, Safe, Measurement).
//!
//! Range checks (SPEC §6): a dipole beyond the rod's maximum, a wheel speed beyond the wheel's
//! maximum (its momentum capacity over its rotor inertia) or an acceleration beyond its motor
//! torque over its rotor inertia, a negative relax time, a millisecond field ≥ 1000, an
//! interval of 0 where one is needed, a subscription to a command without return data: typed
//! `OutOfRange` with the byte offset of the field. Direct actuator commands are refused in
//! Safe (`NotAllowedInMode`, detail = the mode); a device that refuses a command (a wheel in
//! reset or switched off) is `DeviceFailure` with its HIL-register bit.
//!
//! Not emulated yet (the unit-emulation issue): the closed-loop modes (Detumbling, Sun, Target
//! and Nadir pointing), HIL value injection and the HIL register write, power switching, the
//! per-member update intervals' effect on sampling. They answer `UnknownCommand` with detail
//! [`NOT_EMULATED`], so an OBC can tell them from an ID the unit does not know (detail 0).

use super::tm::{self, Mounting, UnitClock, RPM_PER_RADPS};
use crate::devices::reaction_wheel::WheelCommand;
use crate::devices::{unit_quaternion_wxyz, DeviceId, SimTime};
use crate::link::Peer;
use crate::simulation::{DeviceSample, Simulation};
use iadcs_protocol::unit::{
    hil, status, BdotGain, Command, DateTime, Dipole, Dipoles, HilStatus, Identity, Interval64,
    MagField, Member, Op, OperationMode, Response, RwId, RwSpeed, RwSpeeds, StandardTm,
    Subscription,
};
use iadcs_protocol::{CommandId, ErrorCode, ErrorReply};

/// `UnknownCommand` detail of a command the protocol defines but this daemon does not emulate.
pub const NOT_EMULATED: u16 = 1;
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
    mode: OperationMode,
    clock: UnitClock,
    mounting: Mounting,
    /// Per rod: the target (mA·m²), when it was set, suspended.
    mtq_target_ma_m2: [i16; 3],
    mtq_target_t: [SimTime; 3],
    mtq_suspended: [bool; 3],
    relax_ms: i16,
    member_ms: [u64; MEMBERS],
    hil_mask: u32,
    bdot_gain: f32,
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
        let epoch_unix_ms = (sim.epoch()
            - hifitime::Duration::from_nanoseconds(sim.time().as_ns() as f64))
        .to_unix_milliseconds()
        .round() as i64;
        let d = sim.devices();
        let wheel = |i: usize| {
            let w = &d.wheels[i];
            let j = w.rotor_inertia_kgm2();
            (w.max_momentum_nms() / j, w.max_torque_nm() / j)
        };
        let rods = d.mtq.rods();
        Self {
            mode: OperationMode::Idle,
            clock: UnitClock::at_epoch(epoch_unix_ms),
            mounting: Mounting {
                q_st_a: *d.star_tracker.q_st_a(),
                q_a_s: sim.spacecraft().q_a_s,
                q_g1_s: unit_quaternion_wxyz(&c.devices.gyro1.mount_q_sensor_s),
            },
            mtq_target_ma_m2: [0; 3],
            mtq_target_t: [SimTime::from_ns(0); 3],
            mtq_suspended: [false; 3],
            relax_ms: 0,
            member_ms: default_member_ms(c),
            hil_mask: 0,
            bdot_gain: c.controller.bdot_gain_am2s_per_t[0] as f32,
            wheel_max_radps: [wheel(0).0, wheel(1).0, wheel(2).0],
            wheel_max_radps2: [wheel(0).1, wheel(1).1, wheel(2).1],
            mtq_max_am2: [0, 1, 2].map(|i| rods[i].max_dipole_am2()),
            subs: [None; MAX_SUBSCRIPTIONS],
            errors_by_code: [0; 8],
        }
    }

    pub fn mode(&self) -> OperationMode {
        self.mode
    }

    pub fn clock(&self) -> &UnitClock {
        &self.clock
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
        // The crate-checkable ranges first (SPEC §6.4), then the device limits here.
        let r = match cmd.check() {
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

    /// Direct actuator commands are refused while the unit is in Safe.
    fn actuators_free(&self) -> Result<(), ErrorReply> {
        match self.mode {
            OperationMode::Safe => Err(err(ErrorCode::NotAllowedInMode, self.mode as u16)),
            _ => Ok(()),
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
                if millis >= 1000 {
                    return Err(out_of_range(4));
                }
                self.clock
                    .set_to(u64::from(seconds) * 1000 + u64::from(millis), now);
                Self::ack(cmd)
            }
            C::GetDateTime => {
                let ms = self.clock.ms(now);
                Ok(Response::GetDateTime(DateTime {
                    seconds: u32::try_from(ms / 1000).unwrap_or(u32::MAX),
                    millis: (ms % 1000) as u16,
                }))
            }
            C::ClearErrorRegister => Self::ack(cmd),
            C::SetMemberUpdateInterval(m) => {
                if m.interval_ms == 0 {
                    return Err(out_of_range(1));
                }
                self.member_ms[m.member as usize] = m.interval_ms;
                Self::ack(cmd)
            }
            C::GetMemberUpdateInterval(m) => Ok(Response::GetMemberUpdateInterval(Interval64 {
                interval_ms: self.member_ms[m.member as usize],
            })),
            C::SetStUpdateInterval(i) => self.set_member(cmd, Member::St200, i.interval_ms),
            C::SetGyro1UpdateInterval(i) => {
                self.set_member(cmd, Member::Gyro1, u64::from(i.interval_ms))
            }
            C::SetGyro2UpdateInterval(i) => {
                self.set_member(cmd, Member::Gyro2, u64::from(i.interval_ms))
            }
            C::SetMagUpdateInterval(i) => {
                self.set_member(cmd, Member::Magnetometer, u64::from(i.interval_ms))
            }
            C::GetHilStatus => Ok(Response::GetHilStatus(HilStatus {
                mask: self.hil_mask,
            })),
            C::Subscribe(s) => self.subscribe(cmd, s, from, now),
            C::UnsubscribeAll => {
                self.subs = [None; MAX_SUBSCRIPTIONS];
                Self::ack(cmd)
            }
            C::GetSunSensors => Err(err(
                ErrorCode::DeviceFailure,
                hil::sun(0).trailing_zeros() as u16,
            )),
            // --- magnetorquers
            C::SetDipoleAllMtqs(Dipoles { ma_m2 }) => {
                self.actuators_free()?;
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
                ma_m2: self.mtq_target_ma_m2,
            })),
            C::SuspendAllMtqs => self.suspend(cmd, [true; 3], true, sim),
            C::ResumeAllMtqs => self.suspend(cmd, [true; 3], false, sim),
            C::StopAllMtqs => {
                self.actuators_free()?;
                for i in 0..3 {
                    self.set_rod(i, 0, now);
                }
                self.apply_mtq(sim);
                Self::ack(cmd)
            }
            C::SetMtqRelaxTime(r) => {
                if r.ms < 0 {
                    return Err(out_of_range(0));
                }
                self.relax_ms = r.ms;
                Self::ack(cmd)
            }
            C::SetMtqXDipole(d) => self.set_one_rod(cmd, 0, d, sim),
            C::SetMtqYDipole(d) => self.set_one_rod(cmd, 1, d, sim),
            C::SetMtqZDipole(d) => self.set_one_rod(cmd, 2, d, sim),
            C::GetMtqXDipole => Ok(Response::GetMtqXDipole(self.rod(0))),
            C::GetMtqYDipole => Ok(Response::GetMtqYDipole(self.rod(1))),
            C::GetMtqZDipole => Ok(Response::GetMtqZDipole(self.rod(2))),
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
                self.actuators_free()?;
                for (i, v) in rpm.iter().enumerate() {
                    self.check_speed(i, *v, 2 * i as u16)?;
                }
                self.wheels(sim, rpm.map(speed_cmd))?;
                Self::ack(cmd)
            }
            C::GetSpeedAllRws => Ok(Response::GetSpeedAllRws(RwSpeeds {
                rpm: self.last(sim).map_or([0; 3], tm::wheel_rpm),
            })),
            C::SetAccAllRws(a) => {
                self.actuators_free()?;
                for (i, v) in a.rpmps.iter().enumerate() {
                    self.check_accel(i, *v, 2 * i as u16)?;
                }
                self.wheels(sim, a.rpmps.map(accel_cmd))?;
                Self::ack(cmd)
            }
            C::SetSleepAllRws(_) => {
                self.actuators_free()?;
                self.wheels(sim, [WheelCommand::Idle; 3])?;
                Self::ack(cmd)
            }
            C::SetRwXSpeed(s) => self.set_wheel_speed(cmd, 0, s, sim),
            C::SetRwYSpeed(s) => self.set_wheel_speed(cmd, 1, s, sim),
            C::SetRwZSpeed(s) => self.set_wheel_speed(cmd, 2, s, sim),
            C::GetRwXSpeed => Ok(Response::GetRwXSpeed(self.wheel_speed(0, sim))),
            C::GetRwYSpeed => Ok(Response::GetRwYSpeed(self.wheel_speed(1, sim))),
            C::GetRwZSpeed => Ok(Response::GetRwZSpeed(self.wheel_speed(2, sim))),
            C::SetRwXAccel(a) => self.set_wheel_accel(cmd, 0, a.rpmps, sim),
            C::SetRwYAccel(a) => self.set_wheel_accel(cmd, 1, a.rpmps, sim),
            C::SetRwZAccel(a) => self.set_wheel_accel(cmd, 2, a.rpmps, sim),
            C::SetRwXSleep(_) => self.set_wheel(cmd, 0, WheelCommand::Idle, sim),
            C::SetRwYSleep(_) => self.set_wheel(cmd, 1, WheelCommand::Idle, sim),
            C::SetRwZSleep(_) => self.set_wheel(cmd, 2, WheelCommand::Idle, sim),
            C::GetRwXId => Ok(Response::GetRwXId(RwId { id: WHEEL_ID[0] })),
            C::GetRwYId => Ok(Response::GetRwYId(RwId { id: WHEEL_ID[1] })),
            C::GetRwZId => Ok(Response::GetRwZId(RwId { id: WHEEL_ID[2] })),
            // --- control settings and the modes without a control loop
            C::SetBdotGain(BdotGain { gain }) => {
                if !(gain.is_finite() && gain >= 0.0) {
                    return Err(out_of_range(0));
                }
                self.bdot_gain = gain;
                Self::ack(cmd)
            }
            C::GetBdotGain => Ok(Response::GetBdotGain(BdotGain {
                gain: self.bdot_gain,
            })),
            C::ModeIdle => {
                self.mode = OperationMode::Idle;
                Self::ack(cmd)
            }
            C::ModeMeasurement => {
                self.mode = OperationMode::Measurement;
                Self::ack(cmd)
            }
            C::ModeSafe => {
                self.mode = OperationMode::Safe;
                self.actuators_off(sim);
                Self::ack(cmd)
            }
            // --- telemetry reads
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
            | C::GetMagField => self.telemetry(cmd.op(), sim),
            C::GetAccel
            | C::HilSetAccel(_)
            | C::HilSetSunSensors(_)
            | C::HilSetStQuaternion(_)
            | C::HilSetGyro1Rate(_)
            | C::HilSetGyro2Rate(_)
            | C::HilSetMagField(_)
            | C::SetHilStatus(_)
            | C::PowerCycle(_)
            | C::ModeDetumbling(_)
            | C::ModeSunPointing(_)
            | C::GetSunPointingStatus
            | C::ModeTargetPointing(_)
            | C::GetTargetPointingStatus
            | C::ModeNadirPointing(_) => Err(err(ErrorCode::UnknownCommand, NOT_EMULATED)),
        }
    }

    fn last<'a>(&self, sim: &'a Simulation) -> Option<&'a DeviceSample> {
        sim.last_sample()
    }

    /// The return data of a telemetry read (`op` has response data), from the last step's
    /// device sample; `Busy` before the first step.
    pub fn telemetry(&self, op: Op, sim: &Simulation) -> Result<Response, ErrorReply> {
        let now = sim.time();
        let Some(s) = sim.last_sample() else {
            return Err(err(ErrorCode::Busy, 0));
        };
        let c = &self.clock;
        Ok(match op {
            Op::GetStandardTm => Response::GetStandardTm(self.standard_tm(s, now)),
            Op::GetExtendedTm => Response::GetExtendedTm(iadcs_protocol::unit::ExtendedTm {
                standard: self.standard_tm(s, now),
                sensor: tm::sensor_tm(s, c),
                actuator: tm::actuator_tm(s, self.mtq_target_ma_m2),
                attitude: tm::attitude_tm(s, &self.mounting),
            }),
            Op::GetPowerStatus => Response::GetPowerStatus(tm::power_status()),
            Op::GetSensorTm => Response::GetSensorTm(tm::sensor_tm(s, c)),
            Op::GetActuatorTm => Response::GetActuatorTm(tm::actuator_tm(s, self.mtq_target_ma_m2)),
            Op::GetAttitudeTm => Response::GetAttitudeTm(tm::attitude_tm(s, &self.mounting)),
            Op::GetExtSensorTm => Response::GetExtSensorTm(tm::ext_sensor_tm(s, c)),
            Op::GetExtActuatorTm => Response::GetExtActuatorTm(tm::ext_actuator_tm(
                s,
                self.mtq_target_ma_m2,
                self.mtq_target_t,
                c,
            )),
            Op::GetExtAttitudeTm => {
                Response::GetExtAttitudeTm(tm::ext_attitude_tm(s, &self.mounting, c))
            }
            Op::GetMagneticTm => Response::GetMagneticTm(tm::magnetic_tm(s, c)),
            Op::GetGyro1Rate => Response::GetGyro1Rate(tm::gyro_tm(&s.gyro1, c)),
            Op::GetGyro2Rate => Response::GetGyro2Rate(tm::gyro_tm(&s.gyro2, c)),
            Op::GetMagField => Response::GetMagField(MagField {
                tesla: [0, 1, 2].map(|i| s.magnetometer.value.b_m_t[i] as f32),
            }),
            Op::GetSpeedAllRws => Response::GetSpeedAllRws(RwSpeeds {
                rpm: tm::wheel_rpm(s),
            }),
            Op::GetDipoleAllMtqs => Response::GetDipoleAllMtqs(Dipoles {
                ma_m2: self.mtq_target_ma_m2,
            }),
            Op::GetDateTime => {
                let ms = c.ms(now);
                Response::GetDateTime(DateTime {
                    seconds: u32::try_from(ms / 1000).unwrap_or(u32::MAX),
                    millis: (ms % 1000) as u16,
                })
            }
            _ => return Err(out_of_range(0)),
        })
    }

    /// Standard telemetry: registers (SPEC §2.1), unit time, temperatures (not modelled:
    /// 20 °C), power (not modelled: zeros).
    fn standard_tm(&self, s: &DeviceSample, now: SimTime) -> StandardTm {
        let mut st = self.mode as u32 & status::MODE_MASK;
        if self.hil_mask != 0 {
            st |= status::HIL_ACTIVE;
        }
        if self.clock.set {
            st |= status::TIME_SET;
        }
        if s.star_tracker.valid {
            st |= status::ST_VALID;
        }
        if self.mtq_suspended.iter().any(|&b| b) {
            st |= status::MTQ_SUSPENDED;
        }
        let (error, livelihood) = registers(s);
        let ms = self.clock.ms(now);
        StandardTm {
            status: st,
            error,
            control_status: 0,
            control_error: 0,
            livelihood,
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
            power: tm::power_status(),
        }
    }

    fn set_member(&mut self, cmd: &Command, m: Member, ms: u64) -> Result<Response, ErrorReply> {
        if ms == 0 {
            return Err(out_of_range(0));
        }
        self.member_ms[m as usize] = ms;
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
        if !readable || !PUSHABLE.contains(&op) {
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
            None => Err(err(ErrorCode::Busy, MAX_SUBSCRIPTIONS as u16)),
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

    fn rod(&self, i: usize) -> Dipole {
        Dipole {
            ma_m2: self.mtq_target_ma_m2[i],
        }
    }

    /// Hands the rod targets (zero where suspended) to the plant.
    fn apply_mtq(&self, sim: &mut Simulation) {
        let m = [0, 1, 2].map(|i| {
            if self.mtq_suspended[i] {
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
        self.actuators_free()?;
        self.check_dipole(i, d.ma_m2, 0)?;
        self.set_rod(i, d.ma_m2, sim.time());
        self.apply_mtq(sim);
        Self::ack(cmd)
    }

    fn suspend(
        &mut self,
        cmd: &Command,
        rods: [bool; 3],
        suspend: bool,
        sim: &mut Simulation,
    ) -> Result<Response, ErrorReply> {
        self.actuators_free()?;
        for (s, r) in self.mtq_suspended.iter_mut().zip(rods) {
            if r {
                *s = suspend;
            }
        }
        self.apply_mtq(sim);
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
        self.actuators_free()?;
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
        self.actuators_free()?;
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
        self.actuators_free()?;
        self.check_accel(i, rpmps, 0)?;
        self.set_wheel(cmd, i, accel_cmd(rpmps), sim)
    }

    fn wheel_speed(&self, i: usize, sim: &Simulation) -> RwSpeed {
        RwSpeed {
            rpm: sim.last_sample().map_or(0, |s| tm::wheel_rpm(s)[i]),
        }
    }

    /// Actuators off: torquers to zero, wheels idle (Safe, a reset).
    fn actuators_off(&mut self, sim: &mut Simulation) {
        let now = sim.time();
        for i in 0..3 {
            self.set_rod(i, 0, now);
            sim.set_wheel_command(i, WheelCommand::Idle);
        }
        self.apply_mtq(sim);
    }

    /// Software reset: registers to their power-up values, actuators off, subscriptions gone.
    fn reset(&mut self, sim: &mut Simulation) {
        self.mode = OperationMode::Idle;
        self.mtq_suspended = [false; 3];
        self.relax_ms = 0;
        self.hil_mask = 0;
        self.subs = [None; MAX_SUBSCRIPTIONS];
        self.actuators_off(sim);
    }
}

/// The telemetry a subscription may push (reads without parameters, from the device sample).
const PUSHABLE: &[Op] = &[
    Op::GetStandardTm,
    Op::GetExtendedTm,
    Op::GetPowerStatus,
    Op::GetSensorTm,
    Op::GetActuatorTm,
    Op::GetAttitudeTm,
    Op::GetExtSensorTm,
    Op::GetExtActuatorTm,
    Op::GetExtAttitudeTm,
    Op::GetMagneticTm,
    Op::GetGyro1Rate,
    Op::GetGyro2Rate,
    Op::GetMagField,
    Op::GetSpeedAllRws,
    Op::GetDipoleAllMtqs,
    Op::GetDateTime,
];

/// The wheels' IDs (`GetRwXId`…): "RW" and the axis.
const WHEEL_ID: [u32; 3] = [0x5257_0000, 0x5257_0001, 0x5257_0002];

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

/// Error and livelihood registers (SPEC §2.1, HIL bit numbering) from a device sample: a
/// device is in error while it has an active fault, and alive while it produced a valid frame
/// (sensors) or is not switched off (actuators).
fn registers(s: &DeviceSample) -> (u32, u32) {
    let bit = |id: DeviceId| -> u32 {
        match id {
            DeviceId::Gyro1 => hil::GYRO1,
            DeviceId::Gyro2 => hil::GYRO2,
            DeviceId::Magnetometer => hil::MAG,
            DeviceId::StarTracker => hil::ST,
            DeviceId::MtqX => hil::MTQ[0],
            DeviceId::MtqY => hil::MTQ[1],
            DeviceId::MtqZ => hil::MTQ[2],
            DeviceId::RwX => hil::RW[0],
            DeviceId::RwY => hil::RW[1],
            DeviceId::RwZ => hil::RW[2],
            DeviceId::Unit => 0,
        }
    };
    let mut error = 0;
    for (f, id) in s.faults.iter().zip(DeviceId::DEVICES) {
        if *f != crate::devices::faults::FaultFlags::NONE {
            error |= bit(id);
        }
    }
    let mut alive = 0;
    for (ok, b) in [
        (s.gyro1.valid, hil::GYRO1),
        (s.gyro2.valid, hil::GYRO2),
        (s.magnetometer.valid, hil::MAG),
        (s.star_tracker.seq > 0, hil::ST),
    ] {
        if ok {
            alive |= b;
        }
    }
    for i in 0..3 {
        alive |= hil::MTQ[i];
        if s.wheels[i].mode != crate::devices::reaction_wheel::WheelMode::Off {
            alive |= hil::RW[i];
        }
    }
    (error, alive)
}
