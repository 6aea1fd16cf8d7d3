//! Every command of the iADCS-100 set (`iadcs_protocol::unit::Command`, SPEC §6) against the
//! emulated unit in process: the PicSat simulation and the unit's command handler, stepped as
//! the daemon's step thread steps them (`common::unit::Unit`). For each command its happy path
//! (the acknowledgement or the return data, and the effect on the unit and the plant) and each
//! error reply SPEC §2 and §6.4 allow for it: `OutOfRange` with the field's byte offset,
//! `NotAllowedInMode` with the mode, `Busy`, `DeviceFailure` with the device's HIL bit, and the
//! framing layer's `BadLength` and `UnknownCommand` (answered by the daemon's UDP receive path,
//! `link::udp::parse_datagram`, before the handler sees the request).
//!
//! `every_command_has_a_test_here` fails (and `test_of` stops compiling) when the crate gains a
//! command without a test in this file.

mod common;

use adcs_hil::devices::faults::{FaultKind, FaultTag};
use adcs_hil::devices::reaction_wheel::WheelCommand;
use adcs_hil::devices::DeviceId;
use common::unit::*;
use iadcs_protocol::unit::{
    self, control_status, hil, status, Accel, BdotGain, Command, Command as C, DateTime, Dipole,
    Dipoles, GyroRate, HilStatus, Interval32, Interval64, MagField, Member, MemberInterval,
    MemberSelect, ModeWindow, Op, OperationMode, PowerCycle, PowerSwitch, Quaternion, RelaxTime,
    Response, RwAccel, RwAccels, RwSleep, RwSpeed, RwSpeeds, RwTargetMode, SleepMode, StartStop,
    Subscription, SunActuator, SunPointing, SunSensorValue, SunSensors, TargetPointing,
};
use iadcs_protocol::{CommandId, ErrorCode, ErrorReply, Kind};

// ------------------------------------------------------------------------------- helpers

/// The scenario epoch 2018-01-22T00:00:00Z, ms since 1970 (the unit clock at power-up).
const EPOCH_MS: u64 = 1_516_579_200_000;

fn busy() -> ErrorReply {
    ErrorReply::new(ErrorCode::Busy, 0)
}

fn not_in(mode: OperationMode) -> ErrorReply {
    ErrorReply::new(ErrorCode::NotAllowedInMode, mode as u16)
}

fn device(bit: u32) -> ErrorReply {
    ErrorReply::new(ErrorCode::DeviceFailure, bit.trailing_zeros() as u16)
}

/// The request of a command without parameters.
fn cmd(op: Op) -> Command {
    assert_eq!(op.request().size(), 0, "{op:?} takes parameters");
    Command::decode(op.id(), &[]).unwrap()
}

fn window(start: StartStop, start_ms: u64, stop_ms: u64) -> ModeWindow {
    ModeWindow {
        start,
        start_ms,
        stop_ms,
    }
}

fn start_now() -> ModeWindow {
    window(StartStop::Start, 0, 0)
}

fn stop() -> ModeWindow {
    window(StartStop::Stop, 0, 0)
}

fn sun_pointing(start: StartStop) -> SunPointing {
    SunPointing {
        start,
        start_ms: 0,
        stop_ms: 0,
        actuator: SunActuator::Rw,
        target_sun_b: [0.0, 0.0, 1.0],
    }
}

const Q_HOLD: [f32; 4] = [0.5, 0.5, 0.5, 0.5];

fn target_pointing(start: StartStop) -> TargetPointing {
    TargetPointing {
        start,
        start_ms: 0,
        stop_ms: 0,
        q_start_i: Q_HOLD,
        q_stop_i: Q_HOLD,
    }
}

fn power(state: PowerSwitch, devices: u8) -> Command {
    C::PowerCycle(PowerCycle { state, devices })
}

fn dipoles(ma_m2: [i16; 3]) -> Command {
    C::SetDipoleAllMtqs(Dipoles { ma_m2 })
}

/// Every direct torquer command (refused in Safe and while a loop owns the torquers).
fn torquer_commands() -> Vec<Command> {
    let d = Dipole { ma_m2: 10 };
    vec![
        dipoles([10, 10, 10]),
        C::StopAllMtqs,
        C::SetMtqXDipole(d),
        C::SetMtqYDipole(d),
        C::SetMtqZDipole(d),
        C::StopMtqX,
        C::StopMtqY,
        C::StopMtqZ,
    ]
}

/// Suspend and resume (refused only in Safe).
fn suspend_commands() -> Vec<Command> {
    vec![
        C::SuspendAllMtqs,
        C::ResumeAllMtqs,
        C::SuspendMtqX,
        C::SuspendMtqY,
        C::SuspendMtqZ,
        C::ResumeMtqX,
        C::ResumeMtqY,
        C::ResumeMtqZ,
    ]
}

/// Every direct wheel command (refused in Safe and while a pointing loop owns the wheels).
fn wheel_commands() -> Vec<Command> {
    let sleep = RwSleep {
        mode: SleepMode::Coast,
    };
    let s = RwSpeed { rpm: 100 };
    let a = RwAccel { rpmps: 10 };
    vec![
        C::SetSpeedAllRws(RwSpeeds { rpm: [100; 3] }),
        C::SetAccAllRws(RwAccels { rpmps: [10; 3] }),
        C::SetSleepAllRws(sleep),
        C::SetRwXSpeed(s),
        C::SetRwYSpeed(s),
        C::SetRwZSpeed(s),
        C::SetRwXAccel(a),
        C::SetRwYAccel(a),
        C::SetRwZAccel(a),
        C::SetRwXSleep(sleep),
        C::SetRwYSleep(sleep),
        C::SetRwZSleep(sleep),
    ]
}

/// The telemetry reads served from the last step's device sample.
const SAMPLE_READS: &[Op] = &[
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
    Op::GetAccel,
    Op::GetSunPointingStatus,
    Op::GetTargetPointingStatus,
];

/// Steps for up to `max_s` until `f` holds; the simulation time it first held, ns.
fn step_until(u: &mut Unit, max_s: f64, mut f: impl FnMut(&mut Unit) -> bool) -> Option<i64> {
    let end = u.now_ns() + (max_s * 1e9) as i64;
    while u.now_ns() < end {
        u.step();
        if f(u) {
            return Some(u.now_ns());
        }
    }
    None
}

fn mode_of(u: &mut Unit) -> u32 {
    u.status() & status::MODE_MASK
}

/// The plant's rod command now (the last step's), A·m².
fn plant_mtq(u: &Unit) -> [f64; 3] {
    u.sim.last_sample().unwrap().mtq_cmd_am2
}

fn plant_wheels(u: &Unit) -> [WheelCommand; 3] {
    u.sim.last_sample().unwrap().wheel_cmd
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// Each element of `got` within `tol` of `want` (explicit comparisons: a NaN fails).
#[track_caller]
fn assert_all_close(got: &[f32], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len());
    for (g, w) in got.iter().zip(want) {
        assert!(close(f64::from(*g), *w, tol), "{got:?} vs {want:?}");
    }
}

// --------------------------------------------------------------------- coverage of the set

/// The test of each command (an exhaustive match: a new command does not compile until it has
/// a test here).
fn test_of(c: &Command) -> &'static str {
    match c {
        C::Identify => "identify_names_the_unit",
        C::SoftwareReset => "software_reset_answers_then_busy_for_the_boot_then_idle_actuators_off",
        C::InterfaceReset => "interface_reset_cancels_the_subscriptions_and_keeps_the_mode",
        C::SetDateTime(_) | C::GetDateTime => {
            "set_date_time_then_get_date_time_advances_with_sim_time"
        }
        C::PowerCycle(_) => "power_cycle_of_the_wheels_refuses_their_commands_until_booted",
        C::GetStandardTm => "get_standard_tm_reports_the_registers_time_and_temperatures",
        C::GetExtendedTm => "get_extended_tm_is_standard_sensor_actuator_and_attitude_tm",
        C::GetPowerStatus => "get_power_status_follows_what_is_switched_on_and_driven",
        C::GetSensorTm => "get_sensor_tm_reports_the_reported_sensors_in_wire_units",
        C::GetActuatorTm | C::SetDipoleAllMtqs(_) => {
            "set_dipole_all_mtqs_reaches_the_plant_and_the_telemetry"
        }
        C::GetAttitudeTm | C::GetExtAttitudeTm => {
            "attitude_telemetry_is_the_star_tracker_and_gyro_1_in_the_body_frame"
        }
        C::GetExtSensorTm | C::SetMemberUpdateInterval(_) | C::GetMemberUpdateInterval(_) => {
            "member_update_interval_of_the_magnetometer_latches_its_samples"
        }
        C::GetExtActuatorTm => "get_ext_actuator_tm_stamps_the_targets_and_the_wheel_sample",
        C::GetMagneticTm | C::GetMagField | C::HilSetMagField(_) => {
            "hil_set_mag_field_is_reported_until_its_bit_is_cleared"
        }
        C::ClearErrorRegister => "clear_error_register_clears_a_latched_fault_once_it_is_over",
        C::SetHilStatus(_) | C::GetHilStatus => "set_hil_status_then_get_hil_status",
        C::Subscribe(_) => "subscribe_pushes_at_its_interval_to_the_subscriber",
        C::UnsubscribeAll => "unsubscribe_all_stops_every_push",
        C::HilSetSunSensors(_) | C::GetSunSensors => {
            "hil_set_sun_sensors_is_read_back_and_without_it_there_are_none"
        }
        C::SetSpeedAllRws(_) | C::GetSpeedAllRws => {
            "set_speed_all_rws_spins_the_wheels_to_their_targets"
        }
        C::SetAccAllRws(_) => "set_acc_all_rws_ramps_the_wheels",
        C::SetSleepAllRws(_) => "set_sleep_all_rws_puts_every_wheel_to_sleep",
        C::GetDipoleAllMtqs
        | C::GetMtqXDipole
        | C::GetMtqYDipole
        | C::GetMtqZDipole
        | C::SetMtqXDipole(_)
        | C::SetMtqYDipole(_)
        | C::SetMtqZDipole(_) => "per_rod_dipoles_set_and_read_one_rod",
        C::SuspendAllMtqs | C::ResumeAllMtqs => {
            "suspend_all_mtqs_zeroes_the_rods_and_sets_status_bit_11"
        }
        C::SuspendMtqX
        | C::SuspendMtqY
        | C::SuspendMtqZ
        | C::ResumeMtqX
        | C::ResumeMtqY
        | C::ResumeMtqZ => "suspend_and_resume_one_rod",
        C::SetMtqRelaxTime(_) => "set_mtq_relax_time_delays_the_bdot_sample",
        C::StopAllMtqs | C::StopMtqX | C::StopMtqY | C::StopMtqZ => "stop_mtqs_zero_the_targets",
        C::SetRwXSpeed(_)
        | C::SetRwYSpeed(_)
        | C::SetRwZSpeed(_)
        | C::GetRwXSpeed
        | C::GetRwYSpeed
        | C::GetRwZSpeed => "per_wheel_speed_commands_one_wheel",
        C::SetRwXAccel(_) | C::SetRwYAccel(_) | C::SetRwZAccel(_) => {
            "per_wheel_acceleration_ramps_one_wheel"
        }
        C::SetRwXSleep(_) | C::SetRwYSleep(_) | C::SetRwZSleep(_) => {
            "per_wheel_sleep_puts_one_wheel_to_sleep"
        }
        C::GetRwXId | C::GetRwYId | C::GetRwZId => "wheel_ids_name_each_wheel",
        C::HilSetStQuaternion(_) => "hil_set_st_quaternion_is_the_solution_and_sets_status_bit_10",
        C::SetStUpdateInterval(_)
        | C::SetGyro1UpdateInterval(_)
        | C::SetGyro2UpdateInterval(_)
        | C::SetMagUpdateInterval(_) => "device_update_intervals_set_their_members",
        C::HilSetGyro1Rate(_) | C::GetGyro1Rate => {
            "hil_set_gyro1_rate_is_reported_in_the_gyro_frame"
        }
        C::HilSetGyro2Rate(_) | C::GetGyro2Rate => {
            "hil_set_gyro2_rate_is_reported_in_the_gyro_frame"
        }
        C::HilSetAccel(_) | C::GetAccel => "hil_set_accel_is_reported_at_the_accelerometer_update",
        C::SetBdotGain(_) | C::GetBdotGain => "set_bdot_gain_then_get_bdot_gain",
        C::ModeIdle => "mode_idle_switches_the_actuators_off",
        C::ModeSafe => "mode_safe_refuses_every_actuator_command_and_is_left_only_for_idle",
        C::ModeMeasurement => "mode_measurement_keeps_direct_control",
        C::ModeDetumbling(_) => "mode_detumbling_owns_the_torquers",
        C::ModeSunPointing(_) | C::GetSunPointingStatus => "mode_sun_pointing_owns_the_actuators",
        C::ModeTargetPointing(_) | C::GetTargetPointingStatus => {
            "mode_target_pointing_owns_the_actuators_and_waits_for_the_star_tracker"
        }
        C::ModeNadirPointing(_) => "mode_nadir_pointing_owns_the_actuators",
    }
}

#[test]
fn every_command_has_a_test_here() {
    let src = include_str!("unit_commands.rs");
    assert!(Op::ALL.len() >= 89, "the crate's command table");
    for &op in Op::ALL {
        let c = unit::Message::sample(Kind::Request, op.id(), 1).unwrap();
        let unit::Message::Request(c) = c else {
            panic!("{op:?}: not a request")
        };
        let name = test_of(&c);
        assert!(
            src.contains(&format!("fn {name}()")),
            "{op:?}: its test `{name}` is not in this file"
        );
    }
}

// --------------------------------------------------------------------------- framing layer

/// `BadLength` (detail = the command's length) for a payload one byte short or long, and
/// `UnknownCommand` for an ID outside the set: answered by the daemon's receive path
/// (`parse_datagram`, `refusal`) before the handler.
#[test]
fn bad_length_and_unknown_command_come_from_the_framing_layer() {
    for &op in Op::ALL {
        let n = op.request().size();
        let long = vec![0u8; n + 1];
        let bad = ErrorReply::new(ErrorCode::BadLength, n as u16);
        assert_eq!(raw(op.id(), &long), Err(bad), "{op:?} + 1 byte");
        if n > 0 {
            let short = vec![0u8; n - 1];
            assert_eq!(raw(op.id(), &short), Err(bad), "{op:?} - 1 byte");
        }
    }
    // SPEC §3: udp-1 (SetDateTime) with one payload byte fewer: BadLength, detail 6
    let p = payload(&C::SetDateTime(DateTime {
        seconds: 1_700_000_000,
        millis: 500,
    }));
    assert_eq!(
        raw(Op::SetDateTime.id(), &p[..5]),
        Err(ErrorReply::new(ErrorCode::BadLength, 6))
    );
    let unknown = ErrorReply::new(ErrorCode::UnknownCommand, 0);
    for id in [
        CommandId::new(0xAA, 0xFE),
        CommandId::new(0xAA, 0x04),
        CommandId::new(0xE0, 0x01), // a simulator-control ID on the unit's port
        CommandId::new(0xDA, 0x00),
        CommandId::new(0x00, 0x00),
    ] {
        assert_eq!(raw(id, &[]), Err(unknown), "{id:?}");
        assert_eq!(raw(id, &[1, 2, 3]), Err(unknown), "{id:?} with a payload");
    }
    // and a well-formed request passes the framing layer unchanged
    let c = dipoles([1, 2, 3]);
    assert_eq!(raw(c.id(), &payload(&c)), Ok(c));
}

// ----------------------------------------------------------------------- system commands

#[test]
fn identify_names_the_unit() {
    let mut u = Unit::new();
    // no sample needed: answered before the first step too
    assert_eq!(
        u.send(C::Identify),
        Ok(Response::Identify(unit::Identity { name: *b"iADCS100" }))
    );
    u.step();
    assert_eq!(get!(u, Identify).name, *b"iADCS100");
}

#[test]
fn telemetry_reads_are_busy_before_the_first_step_and_answer_after() {
    let mut u = Unit::new();
    for &op in SAMPLE_READS.iter().chain(&[Op::GetSunSensors]) {
        assert_eq!(u.send(cmd(op)), Err(busy()), "{op:?} before the first step");
    }
    u.step();
    for &op in SAMPLE_READS {
        match u.send(cmd(op)) {
            Ok(r) => {
                assert_eq!(r.id(), op.id(), "{op:?}");
                assert!(!matches!(r, Response::Ack(_)), "{op:?}: data, not an Ack");
            }
            e => panic!("{op:?} after a step: {e:?}"),
        }
    }
    // PicSat has no sun sensors: without HIL values, the device is absent
    assert_eq!(u.send(C::GetSunSensors), Err(device(hil::sun(0))));
}

/// A wheel speed read before the first step has no measurement to report; it must not report
/// a speed the wheel does not have.
#[test]
fn wheel_speed_reads_are_busy_before_the_first_step() {
    // wheel X spinning at start-up (1 mN·m·s = 1667 rpm)
    let mut u = Unit::with(|c| c.attitude.wheel_momentum_nms = vec![1e-3, 0.0, 0.0]);
    for op in [
        Op::GetSpeedAllRws,
        Op::GetRwXSpeed,
        Op::GetRwYSpeed,
        Op::GetRwZSpeed,
    ] {
        assert_eq!(u.send(cmd(op)), Err(busy()), "{op:?} before the first step");
    }
    u.step();
    let rpm = get!(u, GetSpeedAllRws).rpm;
    assert!(rpm[0] > 1600, "{rpm:?}");
}

#[test]
fn software_reset_answers_then_busy_for_the_boot_then_idle_actuators_off() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeMeasurement);
    u.ack(dipoles([100, -50, 30]));
    u.ack(C::SetSpeedAllRws(RwSpeeds {
        rpm: [1000, 0, -500],
    }));
    u.ack(C::SuspendMtqY);
    u.ack(C::HilSetGyro1Rate(GyroRate {
        radps: [0.01, 0.0, 0.0],
    }));
    u.ack(C::SetBdotGain(BdotGain { gain: 1234.0 }));
    u.ack(C::SetDateTime(DateTime {
        seconds: 1_700_000_000,
        millis: 0,
    }));
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetStandardTm.id(),
        interval_ms: 100,
    }));
    u.steps(3);
    let st = u.status();
    assert_eq!(st & status::MODE_MASK, OperationMode::Measurement as u32);
    assert_ne!(st & status::HIL_ACTIVE, 0);
    assert_ne!(st & status::TIME_SET, 0);
    assert_ne!(st & status::MTQ_SUSPENDED, 0);
    assert_ne!(plant_mtq(&u), [0.0; 3]);

    u.ack(C::SoftwareReset);
    let t_reset = u.now_ns();
    let boot_ns = (u.config.unit.power.unit_boot_s * 1e9).round() as i64;
    assert!(boot_ns > u.dt_ns(), "the boot spans steps");
    // Busy for every command, including those that need no sample, until the boot is over
    for op in [
        Op::Identify,
        Op::GetStandardTm,
        Op::GetDateTime,
        Op::ModeIdle,
    ] {
        assert_eq!(u.send(cmd(op)), Err(busy()), "{op:?} right after the reset");
    }
    let pushes = u.pushes.len();
    while u.now_ns() < t_reset + boot_ns {
        assert_eq!(u.send(C::Identify), Err(busy()), "at {} ns", u.now_ns());
        assert_eq!(u.send(dipoles([10, 0, 0])), Err(busy()));
        u.step();
    }
    assert_eq!(u.now_ns(), t_reset + boot_ns, "the boot ends on a step");
    assert!(u.send(C::Identify).is_ok(), "booted after unit_boot_s");
    assert_eq!(u.pushes.len(), pushes, "the subscriptions are gone");
    // power-up registers: Idle, no HIL, clock not set, nothing suspended, default gain
    let st = u.status();
    assert_eq!(st & status::MODE_MASK, OperationMode::Idle as u32);
    assert_eq!(
        st & (status::HIL_ACTIVE | status::TIME_SET | status::MTQ_SUSPENDED),
        0
    );
    assert_eq!(get!(u, GetHilStatus).mask, 0);
    assert_eq!(
        f64::from(get!(u, GetBdotGain).gain),
        u.config.unit.detumble.bdot_gain_am2s_per_t[0]
    );
    // actuators off: the plant's rods and wheels, and the telemetry's targets
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3]);
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [0; 3]);
    let a = get!(u, GetActuatorTm);
    assert_eq!(a.mtq_target_ma_m2, [0; 3]);
    assert!(a.wheels.iter().all(|w| w.mode == RwTargetMode::Sleep));
    u.steps(3);
    assert_eq!(u.pushes.len(), pushes, "no push after the reset");
}

#[test]
fn interface_reset_cancels_the_subscriptions_and_keeps_the_mode() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeMeasurement);
    u.ack(dipoles([50, 0, 0]));
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 100,
    }));
    u.steps(3);
    assert_eq!(u.pushes_of(Op::GetSensorTm).len(), 3);
    u.ack(C::InterfaceReset);
    u.steps(5);
    assert_eq!(u.pushes.len(), 3, "no push after the interface reset");
    assert_eq!(mode_of(&mut u), OperationMode::Measurement as u32);
    assert_eq!(plant_mtq(&u), [0.05, 0.0, 0.0]);
    assert!(u.send(C::Identify).is_ok(), "not a reboot: no Busy");
}

#[test]
fn set_date_time_then_get_date_time_advances_with_sim_time() {
    let mut u = Unit::new();
    // power-up: the scenario's UTC epoch, not set
    assert_eq!(u.clock_ms(), EPOCH_MS);
    u.step();
    assert_eq!(u.clock_ms(), EPOCH_MS + 100);
    assert_eq!(u.status() & status::TIME_SET, 0);

    let set = DateTime {
        seconds: 1_700_000_000,
        millis: 500,
    };
    u.ack(C::SetDateTime(set));
    assert_eq!(u.send(C::GetDateTime), Ok(Response::GetDateTime(set)));
    u.steps(10);
    assert_eq!(
        get!(u, GetDateTime),
        DateTime {
            seconds: 1_700_000_001,
            millis: 500
        },
        "1 s of simulation time later"
    );
    let s = u.standard();
    assert_eq!((s.epoch_s, s.epoch_ms), (1_700_000_001, 500));
    assert_ne!(s.status & status::TIME_SET, 0, "status bit 9");
    u.steps(3);
    assert_eq!(u.clock_ms(), 1_700_000_001_800);

    // millis ≥ 1000: OutOfRange at offset 4, the clock unchanged
    u.refused(
        C::SetDateTime(DateTime {
            seconds: 5,
            millis: 1000,
        }),
        ErrorCode::OutOfRange,
        4,
    );
    assert_eq!(u.clock_ms(), 1_700_000_001_800);
}

// ------------------------------------------------------------------------------ power

#[test]
fn power_cycle_of_the_wheels_refuses_their_commands_until_booted() {
    let mut u = Unit::new();
    let rw_bits = hil::RW[0] | hil::RW[1] | hil::RW[2];
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500, 0, 0] }));
    u.run_s(1.0);
    let s = u.standard();
    assert_eq!(s.livelihood & rw_bits, rw_bits, "the wheels answer");
    assert!(s.power.rw.power_mw > 0);

    u.ack(power(PowerSwitch::Off, 0b0001));
    u.step();
    for c in wheel_commands() {
        // The addressed wheel's bit (the all-wheel commands: the first, X).
        let name = format!("{c:?}");
        let bit = if name.starts_with("SetRwY") {
            hil::RW[1]
        } else if name.starts_with("SetRwZ") {
            hil::RW[2]
        } else {
            hil::RW[0]
        };
        assert_eq!(u.send(c), Err(device(bit)), "{c:?} with the wheels off");
    }
    // a pointing mode needs the wheels
    assert_eq!(
        u.send(C::ModeNadirPointing(start_now())),
        Err(device(hil::RW[0]))
    );
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    u.steps(3);
    let s = u.standard();
    assert_eq!(s.livelihood & rw_bits, 0, "switched off: not alive");
    assert_eq!(s.error & rw_bits, 0, "switched off: not in error");
    assert_eq!(s.power.rw.power_mw, 0);
    // the other devices are unaffected
    assert_ne!(s.livelihood & hil::GYRO1, 0);

    u.ack(power(PowerSwitch::On, 0b0001));
    let t_on = u.now_ns();
    let boot_ns = (u.config.unit.power.wheel_boot_s * 1e9).round() as i64;
    // booting: still refused, not alive, not in error
    while u.now_ns() < t_on + boot_ns {
        assert_eq!(
            u.send(C::SetSpeedAllRws(RwSpeeds { rpm: [100; 3] })),
            Err(device(hil::RW[0])),
            "booting at {} ns",
            u.now_ns() - t_on
        );
        let s = u.standard();
        assert_eq!(s.livelihood & rw_bits, 0);
        assert_eq!(s.error & rw_bits, 0, "booting at {} ns", u.now_ns() - t_on);
        u.step();
    }
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [300, 0, 0] }));
    u.steps(2);
    // (the step that ends the boot latches an error: power_cycle_latches_no_error_when_the_boot_ends)
    u.ack(C::ClearErrorRegister);
    let s = u.standard();
    assert_eq!(s.livelihood & rw_bits, rw_bits, "booted: alive");
    assert_eq!(s.error & rw_bits, 0, "booted: not in error");

    // undefined bits and switch values
    u.refused(power(PowerSwitch::On, 0x10), ErrorCode::OutOfRange, 1);
    u.refused(power(PowerSwitch::Off, 0xFF), ErrorCode::OutOfRange, 1);
    assert_eq!(with_byte(&power(PowerSwitch::On, 1), 0, 0x00), Err(oor(0)));
    assert_eq!(with_byte(&power(PowerSwitch::On, 1), 0, 0x56), Err(oor(0)));
}

/// The error register after the wheels' boot: a commanded power cycle is not a failure at any
/// step, including the one on which the boot ends.
#[test]
fn power_cycle_latches_no_error_when_the_boot_ends() {
    let rw_bits = hil::RW[0] | hil::RW[1] | hil::RW[2];
    let mut latched = Vec::new();
    for (switch, bits) in [(0b0001, rw_bits), (0b0010, hil::ST)] {
        let mut u = Unit::at_rest();
        u.step();
        u.ack(power(PowerSwitch::Off, switch));
        u.steps(3);
        u.ack(power(PowerSwitch::On, switch));
        let t_on = u.now_ns();
        for _ in 0..50 {
            u.step();
            let e = u.standard().error;
            if e & bits != 0 {
                latched.push((switch, e, u.now_ns() - t_on));
                break;
            }
        }
    }
    assert!(
        latched.is_empty(),
        "(switch, error register, ns after the switch-on): {latched:?}"
    );
}

#[test]
fn per_wheel_commands_with_the_wheels_off_name_the_addressed_wheel() {
    let mut u = Unit::new();
    u.step();
    u.ack(power(PowerSwitch::Off, 0b0001));
    u.step();
    let s = RwSpeed { rpm: 10 };
    let a = RwAccel { rpmps: 10 };
    let z = RwSleep {
        mode: SleepMode::Coast,
    };
    for (c, i) in [
        (C::SetRwYSpeed(s), 1),
        (C::SetRwZSpeed(s), 2),
        (C::SetRwYAccel(a), 1),
        (C::SetRwZAccel(a), 2),
        (C::SetRwYSleep(z), 1),
        (C::SetRwZSleep(z), 2),
    ] {
        assert_eq!(u.send(c), Err(device(hil::RW[i])), "{c:?}");
    }
}

/// SPEC §2.1: the livelihood register has a bit per device that answered in the last cycle.
#[test]
fn a_sensor_without_frames_is_not_alive() {
    let mut u = Unit::at_rest();
    u.run_s(12.0);
    let all = hil::GYRO1 | hil::GYRO2 | hil::MAG | hil::ST;
    assert_eq!(u.standard().livelihood & all, all, "every sensor answers");
    let (_, dev) = u.sim.fault_control();
    for d in [
        DeviceId::Gyro1,
        DeviceId::StarTracker,
        DeviceId::Magnetometer,
    ] {
        dev.inject(d, FaultKind::Dropout).unwrap();
    }
    u.run_s(2.0);
    let s = u.standard();
    let dead = hil::GYRO1 | hil::ST | hil::MAG;
    assert_eq!(s.error & dead, dead, "failed: in error");
    assert_eq!(
        s.livelihood & dead,
        0,
        "no frame for 2 s: not alive (livelihood {:#x})",
        s.livelihood
    );
    assert_ne!(s.livelihood & hil::GYRO2, 0, "gyro 2 still answers");
}

#[test]
fn power_cycle_of_the_star_tracker_reacquires_after_boot_and_acquisition() {
    let mut u = Unit::at_rest();
    let acq_s = u.config.devices.star_tracker.acquisition_time_s;
    let boot_s = u.config.unit.power.st_boot_s;
    let valid = |u: &mut Unit| u.status() & status::ST_VALID != 0;
    let t0 = step_until(&mut u, acq_s + 5.0, valid).expect("the tracker acquires at rest");
    assert!(t0 as f64 * 1e-9 >= acq_s, "lost in space for {acq_s} s");
    assert_ne!(u.standard().livelihood & hil::ST, 0);

    u.ack(power(PowerSwitch::Off, 0b0010));
    u.step();
    let s = u.standard();
    assert_eq!(s.status & status::ST_VALID, 0, "off: no solution");
    assert_eq!(s.livelihood & hil::ST, 0, "off: not alive");
    assert_eq!(s.error & hil::ST, 0, "off: not in error");
    assert_eq!(s.power.st200.power_mw, 0);
    u.run_s(2.0);
    assert_eq!(u.status() & status::ST_VALID, 0);

    u.ack(power(PowerSwitch::On, 0b0010));
    let t_on = u.now_ns();
    let t1 = step_until(&mut u, boot_s + acq_s + 5.0, valid).expect("re-acquires");
    let after_s = (t1 - t_on) as f64 * 1e-9;
    assert!(
        after_s >= boot_s + acq_s,
        "valid {after_s} s after the switch-on, before boot {boot_s} s + acquisition {acq_s} s"
    );
    assert!(
        after_s <= boot_s + acq_s + 1.0,
        "valid only {after_s} s later"
    );
    let s = u.standard();
    assert_ne!(s.livelihood & hil::ST, 0);
    assert!(s.power.st200.power_mw > 0);
}

#[test]
fn power_cycle_of_the_unit_reboots_it() {
    for state in [PowerSwitch::Off, PowerSwitch::On] {
        let mut u = Unit::new();
        u.step();
        u.ack(C::ModeDetumbling(start_now()));
        u.steps(2);
        let boot_ns = (u.config.unit.power.unit_boot_s * 1e9).round() as i64;
        u.ack(power(state, 0b1000));
        let t = u.now_ns();
        while u.now_ns() < t + boot_ns {
            assert_eq!(u.send(C::Identify), Err(busy()), "{state:?}: booting");
            u.step();
        }
        assert!(u.send(C::Identify).is_ok(), "{state:?}: booted");
        assert_eq!(mode_of(&mut u), OperationMode::Idle as u32, "{state:?}");
        assert_eq!(plant_mtq(&u), [0.0; 3]);
    }
}

#[test]
fn power_cycle_of_the_sun_sensors_changes_nothing_else() {
    // PicSat has no sun sensors: the switch is acknowledged and touches no other device
    let mut u = Unit::new();
    u.steps(5); // every device has answered
    let before = u.standard().livelihood;
    u.ack(power(PowerSwitch::Off, 0b0100));
    u.steps(2);
    assert_eq!(u.standard().livelihood, before);
    assert_eq!(u.standard().error, 0);
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [10; 3] }));
    u.ack(power(PowerSwitch::On, 0b0100));
    u.steps(2);
    assert_eq!(u.standard().error, 0);
}

#[test]
fn clear_error_register_clears_a_latched_fault_once_it_is_over() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(u.standard().error, 0);
    u.sim
        .fault_control()
        .1
        .inject(DeviceId::Gyro1, FaultKind::Dropout)
        .unwrap();
    u.steps(2);
    assert_eq!(u.standard().error, hil::GYRO1, "gyro 1 failed");
    // while the fault lasts, clearing does not hide it
    u.ack(C::ClearErrorRegister);
    assert_eq!(u.standard().error, hil::GYRO1);
    u.step();
    u.sim
        .fault_control()
        .1
        .clear(DeviceId::Gyro1, FaultTag::Dropout);
    u.steps(2);
    assert_eq!(
        u.standard().error,
        hil::GYRO1,
        "latched after the fault ended"
    );
    u.ack(C::ClearErrorRegister);
    assert_eq!(u.standard().error, 0);
    u.steps(2);
    assert_eq!(u.standard().error, 0, "stays clear");
}

// --------------------------------------------------------------------- telemetry content

#[test]
fn get_standard_tm_reports_the_registers_time_and_temperatures() {
    let mut u = Unit::new();
    u.steps(2); // the gyros' first frame comes with the second step
    let s = u.standard();
    assert_eq!(s.status, OperationMode::Idle as u32, "Idle, nothing else");
    assert_eq!((s.error, s.control_status, s.control_error), (0, 0, 0));
    let alive = hil::GYRO1 | hil::GYRO2 | hil::MAG | hil::MTQ[0] | hil::MTQ[1] | hil::MTQ[2];
    assert_eq!(s.livelihood & alive, alive, "{:#x}", s.livelihood);
    let ms = u.clock_ms();
    assert_eq!(u64::from(s.epoch_s) * 1000 + u64::from(s.epoch_ms), ms);
    for t in [
        s.temp_gyro1_c,
        s.temp_gyro2_c,
        s.temp_mtq_x_c,
        s.temp_mtq_y_c,
        s.temp_mtq_z_c,
        s.temp_cpu_c,
        s.temp_rw_x_c,
        s.temp_rw_y_c,
        s.temp_rw_z_c,
        s.temp_st200_c,
    ] {
        assert_eq!(t, 20, "temperatures are not modelled: 20 °C");
    }
    assert_eq!(s.power, get!(u, GetPowerStatus));
}

#[test]
fn get_extended_tm_is_standard_sensor_actuator_and_attitude_tm() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([20, -30, 40]));
    u.steps(3);
    let e = get!(u, GetExtendedTm);
    assert_eq!(e.standard, u.standard());
    assert_eq!(e.sensor, get!(u, GetSensorTm));
    assert_eq!(e.actuator, get!(u, GetActuatorTm));
    assert_eq!(e.attitude, get!(u, GetAttitudeTm));
    assert_eq!(e.actuator.mtq_target_ma_m2, [20, -30, 40]);
}

#[test]
fn get_power_status_follows_what_is_switched_on_and_driven() {
    let mut u = Unit::new();
    u.step();
    let p = u.config.unit.power.clone();
    let s = get!(u, GetPowerStatus);
    let mv = |v: f64| (v * 1e3).round() as u16;
    assert_eq!(s.mtq.voltage_mv, mv(p.rail_voltage_v[0]));
    assert_eq!(s.st200.voltage_mv, mv(p.rail_voltage_v[1]));
    assert_eq!(s.adcs_3v3.voltage_mv, mv(p.rail_voltage_v[2]));
    assert_eq!(s.rw.voltage_mv, mv(p.rail_voltage_v[3]));
    assert_eq!(s.adcs_3v3.power_mw, mv(p.logic_power_w));
    assert_eq!(s.st200.power_mw, mv(p.st_power_w));
    assert_eq!(s.mtq.power_mw, 0, "rods off");
    // idle wheels draw their idle power
    assert_eq!(s.rw.power_mw, mv(3.0 * p.wheel_idle_power_w));
    // current = power / voltage
    let ma = (p.logic_power_w / p.rail_voltage_v[2] * 1e3).round() as u16;
    assert_eq!(s.adcs_3v3.current_ma, ma);
    // half of every rod's maximum dipole: half the rods' power at maximum each
    u.ack(dipoles([100, -100, 50]));
    u.step();
    let s = get!(u, GetPowerStatus);
    assert_eq!(s.mtq.power_mw, mv(1.5 * p.mtq_power_at_max_w));
    assert_eq!(
        s.mtq.current_ma,
        (1.5 * p.mtq_power_at_max_w / p.rail_voltage_v[0] * 1e3).round() as u16
    );
}

#[test]
fn get_sensor_tm_reports_the_reported_sensors_in_wire_units() {
    let mut u = Unit::new();
    u.steps(5);
    let s = get!(u, GetSensorTm);
    let v = *u.sim.unit().view().unwrap();
    for i in 0..3 {
        assert_eq!(s.mag_ut[i], (v.magnetometer.value.b_m_t[i] * 1e6) as f32);
        let mdps = |w: f64| (w * 1e3_f64.to_degrees()) as f32;
        assert_eq!(s.gyro1_mdps[i], mdps(v.gyro1.value.omega_g_radps[i]));
        assert_eq!(s.gyro2_mdps[i], mdps(v.gyro2.value.omega_g_radps[i]));
    }
    assert_eq!(s.accel_mps2, [0.0; 3], "no accelerometer model: zeros");
    // the tumbling spacecraft's rate: 1.78 deg/s
    let w: f64 = s
        .gyro1_mdps
        .iter()
        .map(|x| f64::from(*x).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        close(w, 1780.0, 200.0),
        "|ω| = {w} mdeg/s (gyro biases ~100 mdeg/s)"
    );
    let b: f64 = s
        .mag_ut
        .iter()
        .map(|x| f64::from(*x).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((15.0..70.0).contains(&b), "|B| = {b} µT");
    let st_ms = u.clock_ms_at(v.star_tracker.t_meas.as_ns());
    assert_eq!(s.st_time_s * 1000 + u64::from(s.st_time_ms), st_ms);
}

#[test]
fn get_ext_actuator_tm_stamps_the_targets_and_the_wheel_sample() {
    let mut u = Unit::new();
    u.steps(2);
    let t_set = u.now_ns();
    let set_ms = u.clock_ms();
    u.ack(dipoles([10, 20, 30]));
    u.steps(4);
    let e = get!(u, GetExtActuatorTm);
    assert_eq!(e.actuator, get!(u, GetActuatorTm));
    assert_eq!(e.mtq_ms, [set_ms; 3], "each rod: when its target was set");
    let sample_t = u.sim.last_sample().unwrap().t.as_ns();
    assert!(sample_t > t_set);
    assert_eq!(e.rw_ms, u.clock_ms_at(sample_t), "the wheels' sample time");
    u.ack(C::SetMtqYDipole(Dipole { ma_m2: 5 }));
    let y_ms = u.clock_ms();
    u.step();
    assert_eq!(get!(u, GetExtActuatorTm).mtq_ms, [set_ms, y_ms, set_ms]);
}

#[test]
fn attitude_telemetry_is_the_star_tracker_and_gyro_1_in_the_body_frame() {
    let mut u = Unit::new();
    u.step();
    let q = [0.5f32, -0.5, 0.5, 0.5];
    let w = [0.02f32, -0.01, 0.005];
    u.ack(C::HilSetStQuaternion(Quaternion { q }));
    u.ack(C::HilSetGyro1Rate(GyroRate { radps: w }));
    u.steps(3);
    let a = get!(u, GetAttitudeTm);
    assert_all_close(&a.q, &q.map(f64::from), 1e-6);
    assert_all_close(&a.omega_radps, &w.map(f64::from), 1e-7);
    let e = get!(u, GetExtAttitudeTm);
    assert_eq!(e.attitude, a);
    let st = u.sim.unit().view().unwrap().star_tracker;
    assert_eq!(e.st_ms, u.clock_ms_at(st.t_meas.as_ns()));
}

// ------------------------------------------------------------------ member update intervals

#[test]
fn member_update_interval_of_the_magnetometer_latches_its_samples() {
    let mut u = Unit::new();
    u.steps(3);
    let get_member =
        |u: &mut Unit, member| match u.send(C::GetMemberUpdateInterval(MemberSelect { member })) {
            Ok(Response::GetMemberUpdateInterval(i)) => i.interval_ms,
            r => panic!("{member:?}: {r:?}"),
        };
    // power-up: the devices' sample periods, 1000 ms for the others
    assert_eq!(get_member(&mut u, Member::Gyro1), 100);
    assert_eq!(get_member(&mut u, Member::Gyro2), 100);
    assert_eq!(get_member(&mut u, Member::Magnetometer), 100);
    assert_eq!(get_member(&mut u, Member::St200), 200);
    assert_eq!(get_member(&mut u, Member::Power), 1000);
    // at the device period every sample is reported
    let mut stamps = Vec::new();
    for _ in 0..3 {
        u.step();
        stamps.push(get!(u, GetExtSensorTm).mag_ms);
    }
    assert!(stamps.windows(2).all(|w| w[1] == w[0] + 100), "{stamps:?}");

    u.ack(C::SetMemberUpdateInterval(MemberInterval {
        member: Member::Magnetometer,
        interval_ms: 500,
    }));
    assert_eq!(get_member(&mut u, Member::Magnetometer), 500);
    let t_set = u.now_ns();
    let mut seen = Vec::new();
    for _ in 0..30 {
        u.step();
        let raw = u.sim.last_sample().unwrap().magnetometer;
        let e = get!(u, GetExtSensorTm);
        seen.push((u.now_ns(), e, raw));
    }
    // the stamp changes only every 500 ms, and carries the value of that sample
    let mut updates = 0;
    for k in 0..seen.len() {
        let (_, e, raw) = seen[k];
        let sample_t = raw.t_meas.as_ns();
        let due = (sample_t - t_set) % 500_000_000 == 0;
        if due {
            updates += 1;
            assert_eq!(
                e.mag_ms,
                u.clock_ms_at(sample_t),
                "updated at {sample_t} ns"
            );
            for i in 0..3 {
                assert_eq!(e.sensor.mag_ut[i], (raw.value.b_m_t[i] * 1e6) as f32);
            }
        } else {
            let (_, prev, _) = seen[k - 1];
            assert_eq!(e.mag_ms, prev.mag_ms, "held between updates");
            assert_eq!(e.sensor.mag_ut, prev.sensor.mag_ut);
        }
    }
    assert_eq!(updates, 6, "3 s at 500 ms");
    let distinct: Vec<u64> = seen.iter().map(|(_, e, _)| e.mag_ms).collect();
    let mut d = distinct.clone();
    d.dedup();
    assert!(d.windows(2).all(|w| w[1] == w[0] + 500), "{d:?}");
    // the other sensors keep their own intervals
    let g: Vec<u64> = seen.iter().map(|(_, e, _)| e.gyro1_ms).collect();
    assert!(g.windows(2).all(|w| w[1] == w[0] + 100), "{g:?}");

    // errors: interval 0 or above an hour at offset 1, an undefined member at offset 0
    for ms in [0, 3_600_001] {
        u.refused(
            C::SetMemberUpdateInterval(MemberInterval {
                member: Member::Gyro1,
                interval_ms: ms,
            }),
            ErrorCode::OutOfRange,
            1,
        );
    }
    assert_eq!(get_member(&mut u, Member::Gyro1), 100, "unchanged");
    let c = C::SetMemberUpdateInterval(MemberInterval {
        member: Member::Gyro1,
        interval_ms: 100,
    });
    assert_eq!(with_byte(&c, 0, 14), Err(oor(0)));
    let g = C::GetMemberUpdateInterval(MemberSelect {
        member: Member::Gyro1,
    });
    assert_eq!(with_byte(&g, 0, 0xFF), Err(oor(0)));
}

/// Steps 3 s after an interval was set and checks that `stamp` (a sample time, unit ms)
/// changed only by `interval_ms` at a time.
fn assert_stamps_every(u: &mut Unit, interval_ms: u64, mut stamp: impl FnMut(&mut Unit) -> u64) {
    let mut v = Vec::new();
    for _ in 0..30 {
        u.step();
        v.push(stamp(u));
    }
    v.dedup();
    assert!(v.len() >= 3, "{v:?}");
    assert!(
        v.windows(2).all(|w| w[1] == w[0] + interval_ms),
        "every {interval_ms} ms: {v:?}"
    );
}

#[test]
fn device_update_intervals_set_their_members() {
    let mut u = Unit::at_rest();
    u.run_s(12.0); // the tracker acquired
    let member =
        |u: &mut Unit, member| match u.send(C::GetMemberUpdateInterval(MemberSelect { member })) {
            Ok(Response::GetMemberUpdateInterval(i)) => i.interval_ms,
            r => panic!("{r:?}"),
        };
    u.ack(C::SetGyro1UpdateInterval(Interval32 { interval_ms: 300 }));
    assert_eq!(member(&mut u, Member::Gyro1), 300);
    assert_stamps_every(&mut u, 300, |u| get!(u, GetGyro1Rate).time_ms);
    u.ack(C::SetGyro2UpdateInterval(Interval32 { interval_ms: 400 }));
    assert_eq!(member(&mut u, Member::Gyro2), 400);
    assert_stamps_every(&mut u, 400, |u| get!(u, GetGyro2Rate).time_ms);
    u.ack(C::SetMagUpdateInterval(Interval32 { interval_ms: 700 }));
    assert_eq!(member(&mut u, Member::Magnetometer), 700);
    assert_stamps_every(&mut u, 700, |u| get!(u, GetMagneticTm).time_ms);
    u.ack(C::SetStUpdateInterval(Interval64 { interval_ms: 600 }));
    assert_eq!(member(&mut u, Member::St200), 600);
    assert_stamps_every(&mut u, 600, |u| get!(u, GetExtAttitudeTm).st_ms);

    for c in [
        C::SetGyro1UpdateInterval(Interval32 { interval_ms: 0 }),
        C::SetGyro2UpdateInterval(Interval32 { interval_ms: 0 }),
        C::SetMagUpdateInterval(Interval32 {
            interval_ms: 3_600_001,
        }),
        C::SetStUpdateInterval(Interval64 { interval_ms: 0 }),
        C::SetStUpdateInterval(Interval64 {
            interval_ms: u64::MAX,
        }),
    ] {
        assert_eq!(u.send(c), Err(oor(0)), "{c:?}");
    }
    assert_eq!(member(&mut u, Member::Gyro1), 300, "unchanged");
}

// ----------------------------------------------------------------------------------- HIL

#[test]
fn set_hil_status_then_get_hil_status() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(get!(u, GetHilStatus).mask, 0);
    let mask = hil::MAG | hil::GYRO2 | hil::MTQ[1] | hil::ST;
    u.ack(C::SetHilStatus(HilStatus { mask }));
    assert_eq!(get!(u, GetHilStatus).mask, mask);
    u.step();
    assert_ne!(u.status() & status::HIL_ACTIVE, 0, "status bit 8");
    // every defined bit
    u.ack(C::SetHilStatus(HilStatus { mask: hil::ALL }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::ALL);
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.step();
    assert_eq!(u.status() & status::HIL_ACTIVE, 0);
    // bits outside the register: OutOfRange at offset 0, nothing changes
    for bad in [1, 1 << 3, 1 << 21, 1 << 31, hil::ALL | 1] {
        u.refused(
            C::SetHilStatus(HilStatus { mask: bad }),
            ErrorCode::OutOfRange,
            0,
        );
    }
    assert_eq!(get!(u, GetHilStatus).mask, 0);
}

#[test]
fn hil_set_gyro1_rate_is_reported_in_the_gyro_frame() {
    let mut u = Unit::new();
    u.step();
    let w = [0.01f32, -0.02, 0.03];
    u.ack(C::HilSetGyro1Rate(GyroRate { radps: w }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::GYRO1);
    u.step();
    let g = get!(u, GetGyro1Rate);
    assert_eq!(g.radps, w, "PicSat's gyro 1 is mounted along S");
    let t = u.sim.last_sample().unwrap().t.as_ns();
    assert_eq!(g.time_ms, u.clock_ms_at(t), "a fresh frame at the update");
    let s = get!(u, GetSensorTm);
    let mdps = w.map(|x| f64::from(x).to_degrees() * 1e3);
    assert_all_close(&s.gyro1_mdps, &mdps, 1e-3);
    assert_ne!(u.status() & status::HIL_ACTIVE, 0);
    assert_ne!(get!(u, GetGyro2Rate).radps, w, "gyro 2 is still simulated");
    // clearing the bit: the simulated gyro again
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.step();
    let g = get!(u, GetGyro1Rate);
    let raw = u.sim.last_sample().unwrap().gyro1.value.omega_g_radps;
    assert_eq!(g.radps, [0, 1, 2].map(|i| raw[i] as f32));
    assert_eq!(u.status() & status::HIL_ACTIVE, 0);
    // non-finite values: OutOfRange at the element's offset
    let c = C::HilSetGyro1Rate(GyroRate { radps: w });
    assert_eq!(with_f32(&c, 4, f32::NAN), Err(oor(4)));
    assert_eq!(with_f32(&c, 8, f32::INFINITY), Err(oor(8)));
}

#[test]
fn hil_set_gyro2_rate_is_reported_in_the_gyro_frame() {
    let mut u = Unit::new();
    u.step();
    let w = [-0.004f32, 0.5, -1.25];
    u.ack(C::HilSetGyro2Rate(GyroRate { radps: w }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::GYRO2);
    u.step();
    assert_eq!(get!(u, GetGyro2Rate).radps, w);
    let s = get!(u, GetSensorTm);
    let mdps = w.map(|x| f64::from(x).to_degrees() * 1e3);
    assert_all_close(&s.gyro2_mdps, &mdps, 1e-2);
    assert_ne!(u.status() & status::HIL_ACTIVE, 0);
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.step();
    let raw = u.sim.last_sample().unwrap().gyro2.value.omega_g_radps;
    assert_eq!(
        get!(u, GetGyro2Rate).radps,
        [0, 1, 2].map(|i| raw[i] as f32)
    );
    let c = C::HilSetGyro2Rate(GyroRate { radps: w });
    assert_eq!(with_f32(&c, 0, f32::NEG_INFINITY), Err(oor(0)));
}

#[test]
fn hil_set_mag_field_is_reported_until_its_bit_is_cleared() {
    let mut u = Unit::new();
    u.step();
    let b = [2.0e-5f32, -1.5e-5, 4.0e-5];
    u.ack(C::HilSetMagField(MagField { tesla: b }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::MAG);
    u.step();
    assert_eq!(get!(u, GetMagField).tesla, b);
    let m = get!(u, GetMagneticTm);
    let ut = b.map(|x| (f64::from(x) * 1e6) as f32);
    assert_eq!(m.measured_ut, ut);
    assert_eq!(m.final_ut, ut);
    let t = u.sim.last_sample().unwrap().t.as_ns();
    assert_eq!(m.time_ms, u.clock_ms_at(t));
    assert_eq!(get!(u, GetSensorTm).mag_ut, ut);
    assert_ne!(u.status() & status::HIL_ACTIVE, 0);
    // cleared: the simulated magnetometer
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.step();
    let raw = u.sim.last_sample().unwrap().magnetometer;
    assert_eq!(
        get!(u, GetMagField).tesla,
        [0, 1, 2].map(|i| raw.value.b_m_t[i] as f32)
    );
    assert_eq!(
        get!(u, GetMagneticTm).time_ms,
        u.clock_ms_at(raw.t_meas.as_ns())
    );
    assert_eq!(u.status() & status::HIL_ACTIVE, 0);
    let c = C::HilSetMagField(MagField { tesla: b });
    assert_eq!(with_f32(&c, 8, f32::NAN), Err(oor(8)));
}

#[test]
fn hil_set_accel_is_reported_at_the_accelerometer_update() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(get!(u, GetAccel).mps2, [0.0; 3], "not modelled: zeros");
    let a = [0.1f32, -9.81, 0.25];
    u.ack(C::HilSetAccel(Accel { mps2: a }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::ACCEL);
    u.run_s(1.0); // the accelerometer member updates once a second
    assert_eq!(get!(u, GetAccel).mps2, a);
    assert_eq!(get!(u, GetSensorTm).accel_mps2, a);
    assert_ne!(u.status() & status::HIL_ACTIVE, 0);
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.run_s(1.0);
    assert_eq!(get!(u, GetAccel).mps2, [0.0; 3]);
    let c = C::HilSetAccel(Accel { mps2: a });
    assert_eq!(with_f32(&c, 8, f32::NAN), Err(oor(8)));
}

#[test]
fn hil_set_st_quaternion_is_the_solution_and_sets_status_bit_10() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(u.status() & status::ST_VALID, 0, "tumbling: no solution");
    let q = [0.5f32, 0.5, -0.5, 0.5];
    u.ack(C::HilSetStQuaternion(Quaternion { q }));
    assert_eq!(get!(u, GetHilStatus).mask, hil::ST);
    u.steps(2);
    let s = get!(u, GetSensorTm);
    assert_all_close(&s.st_q, &q.map(f64::from), 1e-6);
    let st = u.status();
    assert_ne!(st & status::ST_VALID, 0, "status bit 10");
    assert_ne!(st & status::HIL_ACTIVE, 0);
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    u.steps(2);
    let raw = u.sim.last_sample().unwrap().star_tracker.value.q_st_i;
    let s = get!(u, GetSensorTm);
    assert_eq!(
        s.st_q,
        [raw.w as f32, raw.i as f32, raw.j as f32, raw.k as f32]
    );
    assert_eq!(u.status() & status::ST_VALID, 0);
    // not a unit quaternion, or not finite
    u.refused(
        C::HilSetStQuaternion(Quaternion {
            q: [1.0, 1.0, 0.0, 0.0],
        }),
        ErrorCode::OutOfRange,
        0,
    );
    u.refused(
        C::HilSetStQuaternion(Quaternion { q: [0.0; 4] }),
        ErrorCode::OutOfRange,
        0,
    );
    assert_eq!(get!(u, GetHilStatus).mask, 0, "nothing injected");
    let c = C::HilSetStQuaternion(Quaternion { q });
    assert_eq!(with_f32(&c, 12, f32::NAN), Err(oor(12)));
}

#[test]
fn hil_set_sun_sensors_is_read_back_and_without_it_there_are_none() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(u.send(C::GetSunSensors), Err(device(hil::sun(0))));
    let mut v = SunSensors {
        sensors: [SunSensorValue {
            vector: [0.0; 3],
            intensity: 0.0,
        }; 6],
    };
    v.sensors[0] = SunSensorValue {
        vector: [1.0, 0.0, 0.0],
        intensity: 0.8,
    };
    v.sensors[3] = SunSensorValue {
        vector: [0.0, 0.6, 0.8],
        intensity: 1.0,
    };
    u.ack(C::HilSetSunSensors(v));
    let all_sun = (0..6).fold(0, |m, i| m | hil::sun(i));
    assert_eq!(get!(u, GetHilStatus).mask, all_sun);
    u.step();
    assert_eq!(u.send(C::GetSunSensors), Ok(Response::GetSunSensors(v)));
    assert_ne!(u.status() & status::HIL_ACTIVE, 0);
    u.ack(C::SetHilStatus(HilStatus { mask: 0 }));
    assert_eq!(u.send(C::GetSunSensors), Err(device(hil::sun(0))));

    // intensity outside 0–1 at 16 i + 12; a non-unit vector where the intensity is above 0
    let mut bad = v;
    bad.sensors[2].intensity = 1.5;
    u.refused(C::HilSetSunSensors(bad), ErrorCode::OutOfRange, 44);
    let mut bad = v;
    bad.sensors[5].intensity = -0.1;
    u.refused(C::HilSetSunSensors(bad), ErrorCode::OutOfRange, 92);
    let mut bad = v;
    bad.sensors[1] = SunSensorValue {
        vector: [0.5, 0.0, 0.0],
        intensity: 0.3,
    };
    u.refused(C::HilSetSunSensors(bad), ErrorCode::OutOfRange, 16);
    assert_eq!(get!(u, GetHilStatus).mask, 0, "nothing injected");
    let c = C::HilSetSunSensors(v);
    assert_eq!(with_f32(&c, 20, f32::NAN), Err(oor(20)));
    assert_eq!(with_f32(&c, 92, f32::INFINITY), Err(oor(92)));
}

// ------------------------------------------------------------------------- subscriptions

#[test]
fn subscribe_pushes_at_its_interval_to_the_subscriber() {
    let mut u = Unit::new();
    u.step();
    let t0 = u.now_ns();
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 500,
    }));
    let mut polled = Vec::new();
    for _ in 0..20 {
        u.step();
        polled.push((u.now_ns(), get!(u, GetSensorTm)));
    }
    let p = u.pushes_of(Op::GetSensorTm);
    let times: Vec<i64> = p.iter().map(|p| p.t.as_ns() - t0).collect();
    assert_eq!(
        times,
        vec![500_000_000, 1_000_000_000, 1_500_000_000, 2_000_000_000],
        "at t0 + k·500 ms"
    );
    for push in &p {
        assert_eq!(push.peer, obc());
        let (_, tm) = polled.iter().find(|(t, _)| *t == push.t.as_ns()).unwrap();
        assert_eq!(
            push.resp,
            Response::GetSensorTm(*tm),
            "the step's telemetry"
        );
    }
    // a second Subscribe of the same ID replaces the interval
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 300,
    }));
    let t1 = u.now_ns();
    u.run_s(1.2);
    let n: Vec<i64> = u
        .pushes_of(Op::GetSensorTm)
        .iter()
        .map(|p| p.t.as_ns() - t1)
        .filter(|t| *t > 0)
        .collect();
    assert_eq!(
        n,
        vec![300_000_000, 600_000_000, 900_000_000, 1_200_000_000]
    );
    // an interval shorter than the step: once per step
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetDateTime.id(),
        interval_ms: 1,
    }));
    let before = u.pushes_of(Op::GetDateTime).len();
    u.steps(5);
    assert_eq!(u.pushes_of(Op::GetDateTime).len(), before + 5);
    // a Subscribe from another address moves every push there
    u.pushes.clear();
    u.send_from(
        other_obc(),
        C::Subscribe(Subscription {
            telemetry: Op::GetMagneticTm.id(),
            interval_ms: 100,
        }),
    )
    .unwrap();
    u.run_s(1.0);
    assert!(!u.pushes_of(Op::GetSensorTm).is_empty());
    assert!(u.pushes.iter().all(|p| p.peer == other_obc()));
    // interval 0 cancels that subscription only
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 0,
    }));
    u.pushes.clear();
    u.run_s(1.0);
    assert!(u.pushes_of(Op::GetSensorTm).is_empty());
    assert_eq!(u.pushes_of(Op::GetMagneticTm).len(), 10);
    // cancelling what is not subscribed is acknowledged
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetAttitudeTm.id(),
        interval_ms: 0,
    }));

    // IDs that cannot be subscribed, and push periods above an hour
    for id in [
        Op::SetDateTime.id(),
        Op::GetMemberUpdateInterval.id(),
        Op::ModeIdle.id(),
        CommandId::new(0xAA, 0xFE),
        CommandId::new(0xE0, 0x01),
    ] {
        u.refused(
            C::Subscribe(Subscription {
                telemetry: id,
                interval_ms: 100,
            }),
            ErrorCode::OutOfRange,
            0,
        );
    }
    u.refused(
        C::Subscribe(Subscription {
            telemetry: Op::GetSensorTm.id(),
            interval_ms: 3_600_001,
        }),
        ErrorCode::OutOfRange,
        2,
    );
}

/// The telemetry the handler serves as pushes today (each gets its own response).
const PUSHED: &[Op] = &[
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

#[test]
fn subscriptions_push_each_telemetry_as_its_own_response() {
    let mut u = Unit::new();
    u.step();
    for &op in PUSHED {
        u.ack(C::Subscribe(Subscription {
            telemetry: op.id(),
            interval_ms: 200,
        }));
    }
    u.steps(2);
    for &op in PUSHED {
        let p = u.pushes_of(op);
        assert_eq!(p.len(), 1, "{op:?}");
        // the push is what a poll answers at the same step
        assert_eq!(Ok(p[0].resp), u.send(cmd(op)), "{op:?}");
    }
}

/// SPEC §2: every `Get…` that returns data and takes no parameters can be subscribed (the
/// crate's `check::subscribable`, which also admits `Identify`).
#[test]
fn every_subscribable_command_can_be_subscribed() {
    let mut u = Unit::new();
    u.step();
    let subs: Vec<Op> = Op::ALL
        .iter()
        .copied()
        .filter(|op| unit::check::subscribable(*op))
        .collect();
    let mut refused = Vec::new();
    for &op in &subs {
        u.ack(C::UnsubscribeAll);
        let r = u.send(C::Subscribe(Subscription {
            telemetry: op.id(),
            interval_ms: 100,
        }));
        if r != Ok(Response::Ack(Op::Subscribe.id())) {
            refused.push((op, r));
            continue;
        }
        u.pushes.clear();
        u.step();
        let p = u.pushes_of(op);
        if op == Op::GetSunSensors {
            // PicSat has no sun sensors: without HIL values there is nothing to push.
            assert_eq!(p.len(), 0, "{op:?} pushed");
            continue;
        }
        assert_eq!(p.len(), 1, "{op:?} pushed");
    }
    assert!(refused.is_empty(), "refused: {refused:?}");
}

#[test]
fn a_17th_subscription_is_busy() {
    let mut u = Unit::new();
    u.step();
    for &op in PUSHED {
        u.ack(C::Subscribe(Subscription {
            telemetry: op.id(),
            interval_ms: 100,
        }));
    }
    assert_eq!(u.handler.subscriptions().count(), 16);
    // replacing one of the 16 is still accepted
    u.ack(C::Subscribe(Subscription {
        telemetry: Op::GetSensorTm.id(),
        interval_ms: 200,
    }));
    assert_eq!(
        u.send(C::Subscribe(Subscription {
            telemetry: Op::GetHilStatus.id(),
            interval_ms: 100,
        })),
        Err(busy()),
        "the 17th"
    );
}

#[test]
fn unsubscribe_all_stops_every_push() {
    let mut u = Unit::new();
    u.step();
    for op in [Op::GetStandardTm, Op::GetGyro1Rate, Op::GetDipoleAllMtqs] {
        u.ack(C::Subscribe(Subscription {
            telemetry: op.id(),
            interval_ms: 100,
        }));
    }
    u.steps(2);
    assert_eq!(u.pushes.len(), 6);
    u.ack(C::UnsubscribeAll);
    assert_eq!(u.handler.subscriptions().count(), 0);
    u.steps(5);
    assert_eq!(u.pushes.len(), 6);
    u.ack(C::UnsubscribeAll); // nothing to cancel: acknowledged
}

// ---------------------------------------------------------------------------- magnetorquers

#[test]
fn set_dipole_all_mtqs_reaches_the_plant_and_the_telemetry() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([150, -200, 100]));
    u.step();
    assert_eq!(get!(u, GetActuatorTm).mtq_target_ma_m2, [150, -200, 100]);
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [150, -200, 100]);
    assert_eq!(plant_mtq(&u), [0.15, -0.2, 0.1]);
    let m = u.sim.last_sample().unwrap().mtq;
    assert!(
        m.m_a_am2.norm() > 0.2,
        "the rods are driven: {:?}",
        m.m_a_am2
    );
    // the rods' limits: 200 mA·m² on X and Y, 100 on Z; OutOfRange at 2 i, nothing changes
    for (d, off) in [
        ([201, 0, 0], 0),
        ([-201, 0, 0], 0),
        ([0, 201, 0], 2),
        ([0, -32768, 0], 2),
        ([0, 0, 101], 4),
        ([0, 0, -101], 4),
        ([300, 300, 300], 0),
        ([0, 250, 101], 2),
    ] {
        u.refused(dipoles(d), ErrorCode::OutOfRange, off);
    }
    u.step();
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [150, -200, 100]);
    assert_eq!(plant_mtq(&u), [0.15, -0.2, 0.1]);
    u.ack(dipoles([-200, 200, -100]));
    u.step();
    assert_eq!(plant_mtq(&u), [-0.2, 0.2, -0.1]);
    let a = get!(u, GetActuatorTm);
    assert_eq!(a.mtq_target_ma_m2, [-200, 200, -100]);
}

#[test]
fn per_rod_dipoles_set_and_read_one_rod() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetMtqXDipole(Dipole { ma_m2: 120 }));
    u.ack(C::SetMtqYDipole(Dipole { ma_m2: -80 }));
    u.ack(C::SetMtqZDipole(Dipole { ma_m2: 60 }));
    u.step();
    assert_eq!(get!(u, GetMtqXDipole).ma_m2, 120);
    assert_eq!(get!(u, GetMtqYDipole).ma_m2, -80);
    assert_eq!(get!(u, GetMtqZDipole).ma_m2, 60);
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [120, -80, 60]);
    assert_eq!(plant_mtq(&u), [0.12, -0.08, 0.06]);
    u.ack(C::SetMtqYDipole(Dipole { ma_m2: 7 }));
    u.step();
    assert_eq!(plant_mtq(&u), [0.12, 0.007, 0.06], "only Y changed");
    for (c, off) in [
        (C::SetMtqXDipole(Dipole { ma_m2: 201 }), 0),
        (C::SetMtqYDipole(Dipole { ma_m2: -201 }), 0),
        (C::SetMtqZDipole(Dipole { ma_m2: 101 }), 0),
    ] {
        u.refused(c, ErrorCode::OutOfRange, off);
    }
    u.ack(C::SetMtqZDipole(Dipole { ma_m2: -100 }));
    u.step();
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [120, 7, -100]);
}

#[test]
fn direct_torquer_commands_are_refused_while_a_loop_owns_the_torquers() {
    let cases = [
        (C::ModeDetumbling(start_now()), OperationMode::Detumbling),
        (
            C::ModeTargetPointing(target_pointing(StartStop::Start)),
            OperationMode::TargetPointing,
        ),
        (
            C::ModeSunPointing(sun_pointing(StartStop::Start)),
            OperationMode::SunPointing,
        ),
        (
            C::ModeNadirPointing(start_now()),
            OperationMode::NadirPointing,
        ),
        (C::ModeSafe, OperationMode::Safe),
    ];
    for (enter, mode) in cases {
        let mut u = Unit::new();
        u.step();
        u.ack(enter);
        u.step();
        for c in torquer_commands() {
            assert_eq!(u.send(c), Err(not_in(mode)), "{c:?} in {mode:?}");
        }
        // armed (start ahead) is owned too
        if mode != OperationMode::Safe {
            u.ack(C::ModeIdle);
            let later = u.clock_ms() + 10_000;
            let armed = match enter {
                C::ModeDetumbling(_) => C::ModeDetumbling(window(StartStop::Start, later, 0)),
                C::ModeNadirPointing(_) => C::ModeNadirPointing(window(StartStop::Start, later, 0)),
                C::ModeSunPointing(p) => C::ModeSunPointing(SunPointing {
                    start_ms: later,
                    ..p
                }),
                C::ModeTargetPointing(p) => C::ModeTargetPointing(TargetPointing {
                    start_ms: later,
                    ..p
                }),
                _ => unreachable!(),
            };
            u.ack(armed);
            u.step();
            assert_eq!(
                u.send(dipoles([1, 1, 1])),
                Err(not_in(mode)),
                "armed {mode:?}"
            );
        }
    }
}

#[test]
fn suspend_all_mtqs_zeroes_the_rods_and_sets_status_bit_11() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([100, -100, 50]));
    u.step();
    u.ack(C::SuspendAllMtqs);
    u.step();
    assert_eq!(plant_mtq(&u), [0.0; 3], "suspended rods are off");
    assert_ne!(u.status() & status::MTQ_SUSPENDED, 0, "status bit 11");
    assert_eq!(
        get!(u, GetDipoleAllMtqs).ma_m2,
        [100, -100, 50],
        "the targets are kept"
    );
    // a new target while suspended stays off
    u.ack(dipoles([10, 20, 30]));
    u.step();
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    u.ack(C::ResumeAllMtqs);
    u.step();
    assert_eq!(plant_mtq(&u), [0.01, 0.02, 0.03], "resumed at the targets");
    assert_eq!(u.status() & status::MTQ_SUSPENDED, 0);
    // suspended within a loop: the loop's rods are zeroed
    u.ack(C::ModeDetumbling(start_now()));
    u.ack(C::SuspendAllMtqs);
    u.run_s(2.5); // mid-cycle, where the loop would actuate
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    assert_ne!(u.status() & status::MTQ_SUSPENDED, 0);
    u.ack(C::ResumeAllMtqs);
    // refused in Safe only
    u.ack(C::ModeSafe);
    for c in suspend_commands() {
        assert_eq!(u.send(c), Err(not_in(OperationMode::Safe)), "{c:?}");
    }
}

#[test]
fn suspend_and_resume_one_rod() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([100, -100, 50]));
    for (i, (s, r)) in [
        (C::SuspendMtqX, C::ResumeMtqX),
        (C::SuspendMtqY, C::ResumeMtqY),
        (C::SuspendMtqZ, C::ResumeMtqZ),
    ]
    .into_iter()
    .enumerate()
    {
        u.ack(s);
        u.step();
        let mut expect = [0.1, -0.1, 0.05];
        expect[i] = 0.0;
        assert_eq!(plant_mtq(&u), expect, "{s:?}");
        assert_ne!(u.status() & status::MTQ_SUSPENDED, 0);
        u.ack(r);
        u.step();
        assert_eq!(plant_mtq(&u), [0.1, -0.1, 0.05], "{r:?}");
        assert_eq!(u.status() & status::MTQ_SUSPENDED, 0);
    }
    // two suspended, one resumed: still suspended
    u.ack(C::SuspendMtqX);
    u.ack(C::SuspendMtqZ);
    u.ack(C::ResumeMtqX);
    u.step();
    assert_eq!(plant_mtq(&u), [0.1, -0.1, 0.0]);
    assert_ne!(u.status() & status::MTQ_SUSPENDED, 0);
    // resuming a rod that is not suspended changes nothing
    u.ack(C::ResumeMtqY);
    u.ack(C::ResumeMtqZ);
    u.step();
    assert_eq!(plant_mtq(&u), [0.1, -0.1, 0.05]);
}

#[test]
fn stop_mtqs_zero_the_targets() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([100, -100, 50]));
    u.ack(C::StopMtqY);
    u.step();
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [100, 0, 50]);
    assert_eq!(plant_mtq(&u), [0.1, 0.0, 0.05]);
    u.ack(C::StopMtqX);
    u.step();
    assert_eq!(plant_mtq(&u), [0.0, 0.0, 0.05]);
    u.ack(C::StopMtqZ);
    u.step();
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    u.ack(dipoles([100, -100, 50]));
    u.ack(C::StopAllMtqs);
    u.step();
    assert_eq!(get!(u, GetDipoleAllMtqs).ma_m2, [0; 3]);
    assert_eq!(plant_mtq(&u), [0.0; 3]);
}

#[test]
fn set_mtq_relax_time_delays_the_bdot_sample() {
    use adcs_hil::unit::DetumblePhase;
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetMtqRelaxTime(RelaxTime { ms: 500 }));
    u.ack(C::ModeDetumbling(start_now()));
    let t0 = u.now_ns();
    let mut actuated = false;
    // the torquers stay off for the relax time at the start of each 1 s cycle
    for _ in 0..25 {
        u.step();
        let t = u.sim.last_sample().unwrap().t.as_ns() - t0;
        let phase = u.sim.detumble().unwrap().phase();
        let in_cycle = t % 1_000_000_000;
        if in_cycle < 500_000_000 {
            assert_eq!(phase, DetumblePhase::Relax, "{t} ns");
            assert_eq!(plant_mtq(&u), [0.0; 3], "{t} ns");
        } else {
            assert_eq!(phase, DetumblePhase::Actuate, "sampled at {t} ns");
            actuated |= plant_mtq(&u).iter().any(|m| *m != 0.0);
        }
    }
    assert!(actuated, "the loop actuates");
    // shorter than the 1 s B-dot cycle; never negative
    u.ack(C::SetMtqRelaxTime(RelaxTime { ms: 999 }));
    u.ack(C::SetMtqRelaxTime(RelaxTime { ms: 0 }));
    for ms in [1000, 1001, i16::MAX] {
        u.refused(
            C::SetMtqRelaxTime(RelaxTime { ms }),
            ErrorCode::OutOfRange,
            0,
        );
    }
    for ms in [-1, i16::MIN] {
        u.refused(
            C::SetMtqRelaxTime(RelaxTime { ms }),
            ErrorCode::OutOfRange,
            0,
        );
    }
}

// ------------------------------------------------------------------------------- wheels

/// The wheels' limits in wire units (RW210.60: 10 000 rpm, 166 rpm/s).
fn wheel_limits(u: &Unit) -> (f64, f64) {
    let w = &u.config.devices.rw_x;
    let rpm = |radps: f64| radps * 60.0 / std::f64::consts::TAU;
    (
        rpm(w.max_momentum_nms / w.rotor_inertia_kgm2),
        rpm(w.max_torque_nm / w.rotor_inertia_kgm2),
    )
}

#[test]
fn set_speed_all_rws_spins_the_wheels_to_their_targets() {
    let mut u = Unit::new();
    let (max_rpm, _) = wheel_limits(&u);
    assert!((10_000.0..10_001.0).contains(&max_rpm), "{max_rpm}");
    u.step();
    let target = [1000i16, -1500, 500];
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: target }));
    u.step();
    let a = get!(u, GetActuatorTm);
    for ((w, t), c) in a.wheels.iter().zip(target).zip(plant_wheels(&u)) {
        assert_eq!((w.mode, w.target), (RwTargetMode::Speed, t));
        match c {
            WheelCommand::Speed { radps } => {
                assert!(close(
                    radps * 60.0 / std::f64::consts::TAU,
                    f64::from(t),
                    1e-9
                ))
            }
            c => panic!("{c:?}"),
        }
    }
    u.run_s(20.0);
    let rpm = get!(u, GetSpeedAllRws).rpm;
    for i in 0..3 {
        assert!(
            (i32::from(rpm[i]) - i32::from(target[i])).abs() <= 5,
            "{rpm:?} vs {target:?}"
        );
    }
    assert_eq!(get!(u, GetActuatorTm).wheels.map(|w| w.speed_rpm), rpm);
    // above the wheel's maximum: OutOfRange at 2 i, the command unchanged
    for (rpm, off) in [
        ([10_001, 0, 0], 0),
        ([-10_001, 0, 0], 0),
        ([0, 10_001, 0], 2),
        ([0, 0, -10_001], 4),
        ([i16::MAX, i16::MIN, 0], 0),
        ([9_999, -9_999, 10_001], 4),
    ] {
        u.refused(
            C::SetSpeedAllRws(RwSpeeds { rpm }),
            ErrorCode::OutOfRange,
            off,
        );
    }
    u.step();
    assert_eq!(get!(u, GetActuatorTm).wheels.map(|w| w.target), target);
    u.ack(C::SetSpeedAllRws(RwSpeeds {
        rpm: [9_999, -9_999, 0],
    }));
}

#[test]
fn set_acc_all_rws_ramps_the_wheels() {
    let mut u = Unit::new();
    let (_, max_rpmps) = wheel_limits(&u);
    assert!((166.0..167.0).contains(&max_rpmps), "{max_rpmps}");
    u.step();
    u.ack(C::SetAccAllRws(RwAccels {
        rpmps: [100, -100, 50],
    }));
    u.step();
    let a = get!(u, GetActuatorTm);
    assert!(a
        .wheels
        .iter()
        .all(|w| w.mode == RwTargetMode::Acceleration));
    assert_eq!(a.wheels.map(|w| w.target), [100, -100, 50]);
    u.run_s(2.0);
    let rpm = get!(u, GetSpeedAllRws).rpm;
    for (r, e) in rpm.iter().zip([200.0, -200.0, 100.0]) {
        assert!(close(f64::from(*r), e, 30.0), "{rpm:?} after 2 s");
    }
    for (rpmps, off) in [([167, 0, 0], 0), ([0, -167, 0], 2), ([0, 0, 1000], 4)] {
        u.refused(
            C::SetAccAllRws(RwAccels { rpmps }),
            ErrorCode::OutOfRange,
            off,
        );
    }
    u.ack(C::SetAccAllRws(RwAccels {
        rpmps: [166, -166, 0],
    }));
}

#[test]
fn set_sleep_all_rws_puts_every_wheel_to_sleep() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
    u.run_s(1.0);
    for mode in [SleepMode::Coast, SleepMode::PassiveBrake] {
        u.ack(C::SetSleepAllRws(RwSleep { mode }));
        u.step();
        let want = match mode {
            SleepMode::Coast => WheelCommand::Idle,
            SleepMode::PassiveBrake => WheelCommand::Brake,
        };
        assert_eq!(plant_wheels(&u), [want; 3], "{mode:?}");
        let a = get!(u, GetActuatorTm);
        assert!(a.wheels.iter().all(|w| w.mode == RwTargetMode::Sleep));
        assert_eq!(a.wheels.map(|w| w.target), [0; 3]);
    }
    let c = C::SetSleepAllRws(RwSleep {
        mode: SleepMode::Coast,
    });
    assert_eq!(with_byte(&c, 0, 2), Err(oor(0)));
    assert_eq!(with_byte(&c, 0, 0xFF), Err(oor(0)));
}

/// `SleepMode::PassiveBrake` (SPEC `SleepMode`) brakes the wheel; `Coast` lets it run down
/// under friction alone.
#[test]
fn passive_brake_stops_a_wheel_faster_than_coasting() {
    let mut speeds = Vec::new();
    for mode in [SleepMode::Coast, SleepMode::PassiveBrake] {
        let mut u = Unit::new();
        u.step();
        u.ack(C::SetRwXSpeed(RwSpeed { rpm: 3000 }));
        u.run_s(25.0);
        u.ack(C::SetRwXSleep(RwSleep { mode }));
        u.run_s(10.0);
        speeds.push(get!(u, GetRwXSpeed).rpm);
    }
    assert!(
        i32::from(speeds[1]).abs() < i32::from(speeds[0]).abs(),
        "after 10 s coasting {} rpm, braked {} rpm",
        speeds[0],
        speeds[1]
    );
}

#[test]
fn per_wheel_speed_commands_one_wheel() {
    let mut u = Unit::new();
    u.step();
    let speeds = [700i16, -800, 900];
    for (i, c) in [C::SetRwXSpeed, C::SetRwYSpeed, C::SetRwZSpeed]
        .into_iter()
        .enumerate()
    {
        u.ack(c(RwSpeed { rpm: speeds[i] }));
        u.step();
        let a = get!(u, GetActuatorTm);
        for (j, w) in a.wheels.iter().enumerate() {
            if j <= i {
                assert_eq!((w.mode, w.target), (RwTargetMode::Speed, speeds[j]), "{j}");
            } else {
                assert_eq!(w.mode, RwTargetMode::Sleep, "wheel {j} untouched");
            }
        }
    }
    u.run_s(15.0);
    let all = get!(u, GetSpeedAllRws).rpm;
    assert_eq!(
        [
            get!(u, GetRwXSpeed).rpm,
            get!(u, GetRwYSpeed).rpm,
            get!(u, GetRwZSpeed).rpm
        ],
        all
    );
    for i in 0..3 {
        assert!(
            (i32::from(all[i]) - i32::from(speeds[i])).abs() <= 5,
            "{all:?}"
        );
    }
    for c in [C::SetRwXSpeed, C::SetRwYSpeed, C::SetRwZSpeed] {
        u.refused(c(RwSpeed { rpm: 10_001 }), ErrorCode::OutOfRange, 0);
        u.refused(c(RwSpeed { rpm: -10_001 }), ErrorCode::OutOfRange, 0);
    }
}

#[test]
fn per_wheel_acceleration_ramps_one_wheel() {
    let mut u = Unit::new();
    u.step();
    for (i, c) in [C::SetRwXAccel, C::SetRwYAccel, C::SetRwZAccel]
        .into_iter()
        .enumerate()
    {
        u.ack(c(RwAccel { rpmps: 100 }));
        u.step();
        let a = get!(u, GetActuatorTm);
        assert_eq!(
            (a.wheels[i].mode, a.wheels[i].target),
            (RwTargetMode::Acceleration, 100)
        );
        u.run_s(1.0);
        let rpm = get!(u, GetSpeedAllRws).rpm;
        assert!(close(f64::from(rpm[i]), 100.0, 25.0), "{rpm:?}");
        u.ack(C::SetSleepAllRws(RwSleep {
            mode: SleepMode::PassiveBrake,
        }));
        u.refused(c(RwAccel { rpmps: 167 }), ErrorCode::OutOfRange, 0);
        u.refused(c(RwAccel { rpmps: i16::MIN }), ErrorCode::OutOfRange, 0);
    }
}

#[test]
fn per_wheel_sleep_puts_one_wheel_to_sleep() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [300; 3] }));
    let z = RwSleep {
        mode: SleepMode::Coast,
    };
    for (i, c) in [C::SetRwXSleep, C::SetRwYSleep, C::SetRwZSleep]
        .into_iter()
        .enumerate()
    {
        u.ack(c(z));
        u.step();
        let w = plant_wheels(&u);
        for (j, w) in w.iter().enumerate() {
            assert_eq!(
                *w == WheelCommand::Idle,
                j <= i,
                "after wheel {i}'s sleep: wheel {j}"
            );
        }
        assert_eq!(get!(u, GetActuatorTm).wheels[i].mode, RwTargetMode::Sleep);
        assert_eq!(with_byte(&c(z), 0, 3), Err(oor(0)));
    }
}

#[test]
fn wheel_ids_name_each_wheel() {
    let mut u = Unit::new();
    u.step();
    let ids = [
        get!(u, GetRwXId).id,
        get!(u, GetRwYId).id,
        get!(u, GetRwZId).id,
    ];
    assert_eq!(
        ids,
        [0x5257_0000, 0x5257_0001, 0x5257_0002],
        "\"RW\" and the axis"
    );
}

#[test]
fn direct_wheel_commands_are_refused_while_a_pointing_loop_owns_the_wheels() {
    for (enter, mode) in [
        (
            C::ModeTargetPointing(target_pointing(StartStop::Start)),
            OperationMode::TargetPointing,
        ),
        (
            C::ModeSunPointing(sun_pointing(StartStop::Start)),
            OperationMode::SunPointing,
        ),
        (
            C::ModeNadirPointing(start_now()),
            OperationMode::NadirPointing,
        ),
        (C::ModeSafe, OperationMode::Safe),
    ] {
        let mut u = Unit::new();
        u.step();
        u.ack(enter);
        u.step();
        for c in wheel_commands() {
            assert_eq!(u.send(c), Err(not_in(mode)), "{c:?} in {mode:?}");
        }
    }
    // Detumbling owns only the torquers: direct wheel commands are taken
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeDetumbling(start_now()));
    for c in wheel_commands() {
        u.ack(c);
    }
    for c in suspend_commands() {
        u.ack(c);
    }
}

// ----------------------------------------------------------------------------- B-dot gain

#[test]
fn set_bdot_gain_then_get_bdot_gain() {
    let mut u = Unit::new();
    assert_eq!(
        f64::from(get!(u, GetBdotGain).gain),
        u.config.unit.detumble.bdot_gain_am2s_per_t[0]
    );
    u.ack(C::SetBdotGain(BdotGain { gain: 12_345.5 }));
    assert_eq!(get!(u, GetBdotGain).gain, 12_345.5);
    u.ack(C::SetBdotGain(BdotGain { gain: 0.0 }));
    assert_eq!(get!(u, GetBdotGain).gain, 0.0);
    u.refused(
        C::SetBdotGain(BdotGain { gain: -1.0 }),
        ErrorCode::OutOfRange,
        0,
    );
    assert_eq!(get!(u, GetBdotGain).gain, 0.0, "unchanged");
    let c = C::SetBdotGain(BdotGain { gain: 1.0 });
    assert_eq!(with_f32(&c, 0, f32::NAN), Err(oor(0)));
    assert_eq!(with_f32(&c, 0, f32::INFINITY), Err(oor(0)));
    // the gain acts: zero gain, zero dipole in Detumbling
    u.step();
    u.ack(C::ModeDetumbling(start_now()));
    u.run_s(3.0);
    assert_eq!(plant_mtq(&u), [0.0; 3], "k = 0");
    u.ack(C::SetBdotGain(BdotGain { gain: 2e5 }));
    u.run_s(2.5);
    assert!(plant_mtq(&u).iter().any(|m| *m != 0.0));
}

// --------------------------------------------------------------------------------- modes

#[test]
fn mode_idle_switches_the_actuators_off() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeMeasurement);
    u.ack(dipoles([100, 100, 50]));
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
    u.step();
    assert_ne!(plant_mtq(&u), [0.0; 3]);
    u.ack(C::ModeIdle);
    assert_eq!(
        get!(u, GetDipoleAllMtqs).ma_m2,
        [0; 3],
        "targets off at once"
    );
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3]);
    // Idle takes direct commands
    u.ack(dipoles([10, 0, 0]));
    u.step();
    assert_eq!(plant_mtq(&u), [0.01, 0.0, 0.0]);
    // and is entered from Safe
    u.ack(C::ModeSafe);
    u.ack(C::ModeIdle);
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
}

#[test]
fn mode_safe_refuses_every_actuator_command_and_is_left_only_for_idle() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([100, 100, 50]));
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [500; 3] }));
    u.step();
    u.ack(C::ModeSafe);
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Safe as u32);
    assert_eq!(plant_mtq(&u), [0.0; 3], "actuators off");
    assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3]);
    let safe = not_in(OperationMode::Safe);
    for c in torquer_commands()
        .into_iter()
        .chain(suspend_commands())
        .chain(wheel_commands())
    {
        assert_eq!(u.send(c), Err(safe), "{c:?} in Safe");
    }
    for c in [
        C::ModeMeasurement,
        C::ModeDetumbling(start_now()),
        C::ModeSunPointing(sun_pointing(StartStop::Start)),
        C::ModeTargetPointing(target_pointing(StartStop::Start)),
        C::ModeNadirPointing(start_now()),
    ] {
        assert_eq!(u.send(c), Err(safe), "{c:?} from Safe");
    }
    // reads, settings and Safe itself are fine
    u.ack(C::ModeSafe);
    u.ack(C::SetBdotGain(BdotGain { gain: 1.0 }));
    assert!(u.send(C::GetSensorTm).is_ok());
    u.ack(C::ModeIdle);
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
}

#[test]
fn mode_measurement_keeps_direct_control() {
    let mut u = Unit::new();
    u.step();
    u.ack(dipoles([30, 0, 0]));
    u.ack(C::ModeMeasurement);
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Measurement as u32);
    assert_eq!(
        plant_mtq(&u),
        [0.03, 0.0, 0.0],
        "entering from Idle keeps the rods"
    );
    let st = u.standard();
    assert_eq!(st.status & status::CONTROL_ACTIVE, 0, "no loop");
    assert_eq!(st.control_status, 0);
    u.ack(dipoles([-30, 40, 50]));
    u.ack(C::SetRwXSpeed(RwSpeed { rpm: 200 }));
    u.step();
    assert_eq!(plant_mtq(&u), [-0.03, 0.04, 0.05]);
    // entered from a loop: the loop's actuators go off
    u.ack(C::ModeDetumbling(start_now()));
    u.run_s(2.5);
    assert_ne!(plant_mtq(&u), [0.0; 3], "the loop actuates");
    u.ack(C::ModeMeasurement);
    u.step();
    assert_eq!(plant_mtq(&u), [0.0; 3]);
}

#[test]
fn mode_detumbling_owns_the_torquers() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeDetumbling(start_now()));
    u.step();
    let st = u.standard();
    assert_eq!(
        st.status & status::MODE_MASK,
        OperationMode::Detumbling as u32
    );
    assert_ne!(st.status & status::CONTROL_ACTIVE, 0, "status bit 12");
    assert_ne!(st.control_status & control_status::DETUMBLE, 0);
    u.run_s(2.5); // mid-cycle: the second cycle's dipole
    let m = plant_mtq(&u);
    assert!(
        m.iter().any(|x| *x != 0.0),
        "B-dot acts on the tumble: {m:?}"
    );
    let reported = get!(u, GetDipoleAllMtqs).ma_m2;
    for i in 0..3 {
        assert_eq!(
            i32::from(reported[i]),
            (m[i] * 1e3).round() as i32,
            "{reported:?}"
        );
    }
    // Stop of another mode: refused with the current mode
    assert_eq!(
        u.send(C::ModeNadirPointing(stop())),
        Err(not_in(OperationMode::Detumbling))
    );
    u.ack(C::ModeDetumbling(stop()));
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    assert_eq!(plant_mtq(&u), [0.0; 3]);
    // Stop when it does not run
    assert_eq!(
        u.send(C::ModeDetumbling(stop())),
        Err(not_in(OperationMode::Idle))
    );
    // windows: a stop before the start (crate), a stop already past (unit): offset 9
    let now = u.clock_ms();
    for w in [
        window(StartStop::Start, now + 5000, now + 4000),
        window(StartStop::Start, now + 5000, now + 5000),
        window(StartStop::Start, 0, now - 1000),
        window(StartStop::Start, 0, now),
    ] {
        assert_eq!(u.send(C::ModeDetumbling(w)), Err(oor(9)), "{w:?}");
    }
    assert_eq!(
        mode_of(&mut u),
        OperationMode::Idle as u32,
        "nothing started"
    );
    assert_eq!(
        with_byte(&C::ModeDetumbling(start_now()), 0, 2),
        Err(oor(0))
    );
}

#[test]
fn mode_sun_pointing_owns_the_actuators() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::ModeSunPointing(sun_pointing(StartStop::Start)));
    u.step();
    let st = u.standard();
    assert_eq!(
        st.status & status::MODE_MASK,
        OperationMode::SunPointing as u32
    );
    assert_ne!(st.status & status::CONTROL_ACTIVE, 0);
    let s = get!(u, GetSunPointingStatus);
    let n: f64 = s.sun_b.iter().map(|x| f64::from(*x).powi(2)).sum();
    assert!(close(n, 1.0, 1e-4), "a unit Sun vector: {:?}", s.sun_b);
    assert!(s.valid <= 1);
    assert_eq!(
        s.actuator_rpm,
        get!(u, GetSpeedAllRws).rpm.map(f32::from),
        "the wheels' speeds"
    );
    assert_eq!(
        u.send(C::ModeTargetPointing(target_pointing(StartStop::Stop))),
        Err(not_in(OperationMode::SunPointing))
    );
    u.ack(C::ModeSunPointing(sun_pointing(StartStop::Stop)));
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    assert_eq!(
        u.send(C::ModeSunPointing(sun_pointing(StartStop::Stop))),
        Err(not_in(OperationMode::Idle))
    );
    // errors: a stop before the start, a target axis that is not a unit vector, an undefined
    // actuator or start byte
    let now = u.clock_ms();
    let p = sun_pointing(StartStop::Start);
    for (bad, off) in [
        (
            SunPointing {
                start_ms: now + 2000,
                stop_ms: now + 1000,
                ..p
            },
            9,
        ),
        (
            SunPointing {
                target_sun_b: [0.0, 0.0, 2.0],
                ..p
            },
            18,
        ),
        (
            SunPointing {
                target_sun_b: [0.0; 3],
                ..p
            },
            18,
        ),
    ] {
        assert_eq!(u.send(C::ModeSunPointing(bad)), Err(oor(off)), "{bad:?}");
    }
    let c = C::ModeSunPointing(p);
    assert_eq!(with_byte(&c, 17, 1), Err(oor(17)));
    assert_eq!(with_byte(&c, 0, 9), Err(oor(0)));
    assert_eq!(with_f32(&c, 22, f32::NAN), Err(oor(22)));
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
}

#[test]
fn mode_target_pointing_owns_the_actuators_and_waits_for_the_star_tracker() {
    let mut u = Unit::new();
    u.step();
    assert_eq!(
        get!(u, GetTargetPointingStatus).state,
        unit::PointingState::Off,
        "not commanded"
    );
    u.ack(C::ModeTargetPointing(target_pointing(StartStop::Start)));
    u.step();
    let st = u.standard();
    assert_eq!(
        st.status & status::MODE_MASK,
        OperationMode::TargetPointing as u32
    );
    assert_ne!(st.status & status::CONTROL_ACTIVE, 0);
    // tumbling: the tracker has no solution, the loop cannot engage (status bit 13)
    assert_ne!(st.status & status::WAITING_FOR_ST, 0);
    assert_ne!(st.control_error & unit::control_error::NO_ST_SOLUTION, 0);
    let s = get!(u, GetTargetPointingStatus);
    assert_eq!(s.state, unit::PointingState::WaitingForStarTracker);
    assert_eq!(s.error_rad, 0.0, "not engaged");
    assert_eq!(s.rw_rpm, get!(u, GetSpeedAllRws).rpm.map(f32::from));
    // re-commanding the running mode (a new segment) is accepted
    let now = u.clock_ms();
    u.ack(C::ModeTargetPointing(TargetPointing {
        stop_ms: now + 10_000,
        q_stop_i: [1.0, 0.0, 0.0, 0.0],
        ..target_pointing(StartStop::Start)
    }));
    u.ack(C::ModeTargetPointing(target_pointing(StartStop::Stop)));
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    assert_eq!(u.status() & status::WAITING_FOR_ST, 0);
    assert_eq!(
        u.send(C::ModeTargetPointing(target_pointing(StartStop::Stop))),
        Err(not_in(OperationMode::Idle))
    );
    // errors: quaternions that are not unit (17, 33), a slew without a stop time (33), a stop
    // before the start (9)
    let p = target_pointing(StartStop::Start);
    for (bad, off) in [
        (
            TargetPointing {
                q_start_i: [1.0, 1.0, 0.0, 0.0],
                ..p
            },
            17,
        ),
        (
            TargetPointing {
                q_stop_i: [0.0; 4],
                ..p
            },
            33,
        ),
        (
            TargetPointing {
                q_stop_i: [1.0, 0.0, 0.0, 0.0],
                ..p
            },
            33,
        ),
        (
            TargetPointing {
                start_ms: now + 5000,
                stop_ms: now + 10,
                ..p
            },
            9,
        ),
    ] {
        assert_eq!(u.send(C::ModeTargetPointing(bad)), Err(oor(off)), "{bad:?}");
    }
    let c = C::ModeTargetPointing(p);
    assert_eq!(with_f32(&c, 21, f32::NAN), Err(oor(21)));
    assert_eq!(with_f32(&c, 45, f32::INFINITY), Err(oor(45)));
    assert_eq!(with_byte(&c, 0, 7), Err(oor(0)));
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
}

#[test]
fn mode_nadir_pointing_owns_the_actuators() {
    let mut u = Unit::new();
    u.step();
    u.ack(C::SetSpeedAllRws(RwSpeeds { rpm: [400; 3] }));
    u.ack(C::ModeNadirPointing(start_now()));
    u.step();
    let st = u.standard();
    assert_eq!(
        st.status & status::MODE_MASK,
        OperationMode::NadirPointing as u32
    );
    assert_ne!(st.status & status::CONTROL_ACTIVE, 0);
    assert_ne!(
        st.status & status::WAITING_FOR_ST,
        0,
        "tumbling: no solution"
    );
    assert_eq!(
        u.send(C::ModeDetumbling(stop())),
        Err(not_in(OperationMode::NadirPointing))
    );
    u.ack(C::ModeNadirPointing(stop()));
    u.step();
    assert_eq!(mode_of(&mut u), OperationMode::Idle as u32);
    assert_eq!(plant_wheels(&u), [WheelCommand::Idle; 3]);
    assert_eq!(
        u.send(C::ModeNadirPointing(stop())),
        Err(not_in(OperationMode::Idle))
    );
    let now = u.clock_ms();
    assert_eq!(
        u.send(C::ModeNadirPointing(window(
            StartStop::Start,
            now + 9,
            now + 3
        ))),
        Err(oor(9))
    );
    assert_eq!(
        with_byte(&C::ModeNadirPointing(start_now()), 0, 0x80),
        Err(oor(0))
    );
}
