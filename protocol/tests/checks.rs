//! SPEC §6.4 "Checked ranges": the range checks the crate can make without knowing the
//! spacecraft, each with the payload byte offset its `OutOfRange` reply carries.
mod common;

use common::golden::{self, sim_cases, unit_cases};
use iadcs_protocol::sim::{self, ClockMode, ClockSetting, SpeedFactor};
use iadcs_protocol::unit::check::{subscribable, MAX_INTERVAL_MS};
use iadcs_protocol::unit::*;
use iadcs_protocol::{Error, ErrorCode, ErrorReply, FieldError};

fn at(offset: u16) -> Result<(), FieldError> {
    Err(FieldError::at(offset))
}

#[test]
fn every_golden_request_is_in_range() {
    for (m, _) in unit_cases() {
        if let Message::Request(c) = m {
            assert_eq!(c.check(), Ok(()), "{c:?}");
        }
    }
    for (m, _) in sim_cases() {
        if let sim::Message::Request(c) = m {
            assert_eq!(c.check(), Ok(()), "{c:?}");
        }
    }
}

#[test]
fn unit_ranges() {
    let dt = |millis| DateTime { seconds: 1, millis };
    assert_eq!(dt(999).check(), Ok(()));
    assert_eq!(dt(1000).check(), at(4));
    assert_eq!(Command::SetDateTime(dt(1000)).check(), at(4));
    let pc = |devices| PowerCycle {
        state: PowerSwitch::On,
        devices,
    };
    assert_eq!(pc(0x0F).check(), Ok(()));
    assert_eq!(pc(0x10).check(), at(1));
    let mi = |interval_ms| MemberInterval {
        member: Member::Gyro1,
        interval_ms,
    };
    assert_eq!(mi(1).check(), Ok(()));
    assert_eq!(mi(MAX_INTERVAL_MS).check(), Ok(()));
    assert_eq!(mi(0).check(), at(1));
    assert_eq!(mi(MAX_INTERVAL_MS + 1).check(), at(1));
    assert_eq!(Interval32 { interval_ms: 0 }.check(), at(0));
    assert_eq!(Interval64 { interval_ms: 0 }.check(), at(0));
    assert_eq!(
        Command::SetGyro2UpdateInterval(Interval32 { interval_ms: 0 }).check(),
        at(0)
    );
    assert_eq!(HilStatus { mask: hil::ALL }.check(), Ok(()));
    assert_eq!(HilStatus { mask: 1 }.check(), at(0));
    assert_eq!(RelaxTime { ms: 0 }.check(), Ok(()));
    assert_eq!(RelaxTime { ms: -1 }.check(), at(0));
    assert_eq!(
        Command::SetMtqRelaxTime(RelaxTime { ms: -1 }).check(),
        at(0)
    );
    assert_eq!(BdotGain { gain: -1.0 }.check(), at(0));
    assert_eq!(
        Quaternion {
            q: [1.0, 0.0, 0.0, 0.0]
        }
        .check(),
        Ok(())
    );
    assert_eq!(
        Quaternion {
            q: [1.0, 1.0, 0.0, 0.0]
        }
        .check(),
        at(0)
    );
    assert_eq!(Quaternion { q: [0.0; 4] }.check(), at(0));
    // sun sensors: intensity 0–1 at 16 i + 12; the vector a unit vector when lit
    let mut s = golden::sun_sensors();
    assert_eq!(s.check(), Ok(()));
    s.sensors[5].intensity = 1.5;
    assert_eq!(s.check(), at(92));
    s.sensors[5].intensity = -0.1;
    assert_eq!(s.check(), at(92));
    let mut s = golden::sun_sensors();
    s.sensors[2].vector = [0.0, 0.0, 2.0];
    assert_eq!(s.check(), at(32));
    s.sensors[0].vector = [0.0; 3]; // intensity 0: the vector is not used
    s.sensors[2].vector = [0.0, 1.0, 0.0];
    assert_eq!(s.check(), Ok(()));
    // windows: stop 0 or after the start (offset 9)
    let mut w = golden::mode_window();
    assert_eq!(w.check(), Ok(()));
    w.stop_ms = w.start_ms;
    assert_eq!(w.check(), at(9));
    assert_eq!(Command::ModeNadirPointing(w).check(), at(9));
    w.stop_ms = 0;
    assert_eq!(w.check(), Ok(()));
    let sp = SunPointing {
        target_sun_b: [0.0, 0.5, 0.0],
        ..SunPointing::default()
    };
    assert_eq!(sp.check(), at(18));
    let tp = TargetPointing {
        q_start_i: [1.0, 0.0, 0.0, 0.0],
        q_stop_i: [0.0; 4],
        ..TargetPointing::default()
    };
    assert_eq!(tp.check(), at(33));
    assert_eq!(TargetPointing::default().check(), at(17));
}

#[test]
fn subscriptions() {
    let sub = |op: Op, interval_ms| Subscription {
        telemetry: op.id(),
        interval_ms,
    };
    assert_eq!(sub(Op::GetSensorTm, 100).check(), Ok(()));
    assert_eq!(sub(Op::GetSensorTm, 0).check(), Ok(()), "0 cancels");
    assert_eq!(sub(Op::GetSensorTm, 3_600_001).check(), at(2));
    // no return data, or a parameter the subscription cannot carry: offset 0
    assert_eq!(sub(Op::SetDateTime, 100).check(), at(0));
    assert_eq!(sub(Op::GetMemberUpdateInterval, 100).check(), at(0));
    let unknown = Subscription {
        telemetry: golden::UNKNOWN,
        interval_ms: 100,
    };
    assert_eq!(unknown.check(), at(0));
    // every Get… with return data and no parameters, and only those
    let subs: Vec<_> = Op::ALL.iter().filter(|op| subscribable(**op)).collect();
    assert!(subs.contains(&&Op::GetExtSensorTm));
    assert!(!subs.contains(&&Op::GetMemberUpdateInterval));
    assert!(subs
        .iter()
        .all(|op| op.name().starts_with("Get") || **op == Op::Identify));
}

#[test]
fn clock_settings() {
    assert_eq!(ClockSetting::scaled(10.0).check(), Ok(()));
    assert_eq!(ClockSetting::scaled(0.01).check(), Ok(()));
    assert_eq!(ClockSetting::scaled(1000.0).check(), Ok(()));
    assert_eq!(ClockSetting::scaled(0.009).check(), at(1));
    assert_eq!(ClockSetting::scaled(1000.5).check(), at(1));
    assert_eq!(ClockSetting::scaled(0.0).check(), at(1));
    // the other modes ignore the speed
    assert_eq!(ClockSetting::new(ClockMode::Fast, 5.0).check(), Ok(()));
    assert_eq!(
        sim::Command::SetClockMode(ClockSetting::scaled(-1.0)).check(),
        at(1)
    );
    assert_eq!(ClockSetting::REALTIME.factor(), 1.0);
    assert_eq!(ClockSetting::scaled(2.5).factor(), 2.5);
    assert_eq!(ClockSetting::FAST.factor(), 0.0);
    assert_eq!(ClockSetting::LOCKSTEP.factor(), 0.0);
    // SetSpeed(K): 0 fast, 1 realtime, else scaled K
    let k = |factor| SpeedFactor { factor }.clock_setting();
    assert_eq!(k(0.0), Ok(ClockSetting::FAST));
    assert_eq!(k(1.0), Ok(ClockSetting::REALTIME));
    assert_eq!(k(2.0), Ok(ClockSetting::scaled(2.0)));
    assert_eq!(k(0.005), Err(FieldError::at(0)));
    assert_eq!(k(-1.0), Err(FieldError::at(0)));
    assert_eq!(k(1001.0), Err(FieldError::at(0)));
    assert_eq!(
        sim::Command::SetSpeed(SpeedFactor { factor: -1.0 }).check(),
        at(0)
    );
}

#[test]
fn field_error_replies() {
    let e = FieldError::at(92);
    assert_eq!(e.reply(), ErrorReply::new(ErrorCode::OutOfRange, 92));
    assert_eq!(Error::from(e), Error::OutOfRange { offset: 92 });
    assert_eq!(
        ErrorReply::for_decode_error(&Error::from(e)),
        Some(e.reply())
    );
}
