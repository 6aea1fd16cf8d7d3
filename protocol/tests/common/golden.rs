//! Golden payloads, written by hand from SPEC.md: each value with the bytes SPEC.md gives
//! for it. Messages reuse the payload goldens of their types.

use iadcs_protocol::id::CommandId;
use iadcs_protocol::sim::{self, *};
use iadcs_protocol::unit::{self, *};
use iadcs_protocol::{ErrorCode, ErrorReply};

pub const IDENTITY: &str = "69 41 44 43 53 31 30 30";
pub const DATETIME: &str = "6553F100 01F4";
pub const POWERCYCLE: &str = "AA 0B";
pub const MEMBER_INTERVAL: &str = "09 00000000000000C8";
pub const MEMBER_SELECT: &str = "04";
pub const INTERVAL64: &str = "00000000000003E8";
pub const INTERVAL32: &str = "00000064";
pub const HILSTATUS: &str = "00100050";
pub const SUBSCRIPTION: &str = "AA35 000001F4";
pub const RWSPEEDS: &str = "03E8 F830 0000";
pub const RWACCELS: &str = "0064 FF9C 0032";
pub const RWSPEED: &str = "FA24";
pub const RWACCEL: &str = "00FA";
pub const RWSLEEP: &str = "01";
pub const RWID: &str = "12345678";
pub const DIPOLES: &str = "00C8 FF9C 0032";
pub const DIPOLE: &str = "FF38";
pub const RELAXTIME: &str = "0014";
pub const QUATERNION: &str = "3F000000 3F000000 BF000000 3F000000";
pub const GYRORATE: &str = "3E800000 BF000000 3F800000";
pub const GYRORATETM: &str = "3E800000 BF000000 3F800000 0000018BCFE569F4";
pub const MAGFIELD: &str = "37800000 B8000000 37000000";
pub const ACCEL: &str = "00000000 00000000 411C0000";
pub const SUNSENSORS: &str = "00000000 00000000 3F800000 00000000 \
                              00000000 00000000 3F800000 3E000000 \
                              00000000 00000000 3F800000 3E800000 \
                              00000000 00000000 3F800000 3F000000 \
                              00000000 00000000 3F800000 3F400000 \
                              00000000 00000000 3F800000 3F800000";
pub const MODEWINDOW: &str = "01 00000000000003E8 000000000000EE48";
pub const SUNPOINTING: &str = "01 0000000000000000 0000000000000000 00 00000000 00000000 3F800000";
pub const SUNPOINTINGSTATUS: &str = "00000000 3F800000 00000000 01 42C80000 C2C80000 00000000";
pub const TARGETPOINTING: &str = "01 00000000000003E8 000000000000EE48 \
                                  3F800000 00000000 00000000 00000000 \
                                  3F000000 3F000000 3F000000 3F000000";
pub const TARGETPOINTINGSTATUS: &str = "00000000 00000000 3E000000 \
                                        3F800000 00000000 00000000 00000000 \
                                        3F000000 3F000000 3F000000 3F000000 \
                                        447A0000 C47A0000 00000000 \
                                        03 3E800000";
pub const BDOTGAIN: &str = "47435000";
pub const SENSORTM: &str = "41A00000 C1200000 41F00000 \
                            00000000 00000000 00000000 \
                            42C80000 C2C80000 42480000 \
                            447A0000 00000000 C2480000 \
                            000000006553F100 00FA \
                            3F800000 00000000 00000000 00000000";
pub const ACTUATORTM: &str = "03E8 03E8 00 | F830 0064 02 | 0000 0000 01 | 00C8 FF9C 0032";
pub const ATTITUDETM: &str = "3F000000 3F000000 3F000000 3F000000 3E800000 00000000 BE000000";
pub const POWERSTATUS: &str = "0064 01F4 1388 | 0082 01AD 0CE4 | 003C 00C6 0CE4 | 00C8 03E8 1388";
pub const STANDARDTM_HEAD: &str = "00001204 00000000 00000001 00000000 001FFFF0 6553F100 03E7 \
                                   14 15 19 1A 1B 2D 1E 1F FB 0F";
pub const EXTSENSOR_TAIL: &str =
    "00000000000003E8 00000000000007D0 0000000000000BB8 0000000000000FA0 \
                                  0000000000001388 0000000000001770 0000000000001B58 \
                                  0000000000001F40 0000000000002328 0000000000002710";
pub const EXTACTUATOR_TAIL: &str =
    "00000000000003E8 000000000000044C 00000000000004B0 0000000000000514";
pub const EXTATTITUDE_TAIL: &str = "00000000000003E7";
pub const MAGNETICTM: &str =
    "41A00000 C1200000 41F00000 41A80000 C1200000 41F00000 00000000000003E8";
pub const ERRORREPLY: &str = "02 0006";

pub const SIMSTATUS: &str =
    "01 01 000000003B9ACA00 00000000000003E8 3F800000 00000002 0001 00000003";
pub const STEPCOUNT: &str = "0000000A";
pub const SIMTIME: &str = "000000012A05F200";
pub const SPEEDFACTOR: &str = "40000000";
pub const CLOCKSETTING: &str = "03 41200000";
pub const TIMING: &str = "000000003B9ACA00 00000000000003E8 00000000000005DC 0000000000004E20 000000000000C350 000000000001D4C0 00000001 00000002";
pub const LINKSELECT: &str = "02";
pub const LINKCOUNTERS: &str = "02 01 0000000000000001 0000000000000002 0000000000000003 0000000000000004 0000000000000005 0000000000000006 0000000000000007 0000000000000008 0000000000000009 000000000000000A 000000000000000B 000000000000000C 000000000000000D 000000000000000E 000000000000000F 0000000000000010";
pub const ACTIVEFAULTS: &str = "00000001 00000000 00000000 00000008 00000000 00000000 00000000 00000000 00000000 00010000 00000002";
/// Mode 0x09 (TargetPointing), |ω| 0.25 rad/s, error −0.5 rad (a sign the encoder must keep).
pub const ADCSSUMMARY: &str = "09 3E800000 BF000000";
pub const FAULTSPEC: &str =
    "01 01 03 0000000000000000 00000002540BE400 3E000000 00000000 BE000000 00000000";
pub const FAULTHANDLE: &str = "0007";
pub const SNAPSHOTREQUEST: &str = "0000CAFE";
pub const SNAPSHOTINFO: &str = "0000CAFE 000000003B9ACA00 00000000000003E8";

pub fn standard_tm_hex() -> String {
    format!("{STANDARDTM_HEAD} {POWERSTATUS}")
}
pub fn extended_tm_hex() -> String {
    format!("{} {SENSORTM} {ACTUATORTM} {ATTITUDETM}", standard_tm_hex())
}

pub fn identity() -> Identity {
    Identity { name: *b"iADCS100" }
}
pub fn datetime() -> DateTime {
    DateTime {
        seconds: 1_700_000_000,
        millis: 500,
    }
}
pub fn rw_speeds() -> RwSpeeds {
    RwSpeeds {
        rpm: [1000, -2000, 0],
    }
}
pub fn dipoles() -> Dipoles {
    Dipoles {
        ma_m2: [200, -100, 50],
    }
}
pub fn gyro_rate() -> GyroRate {
    GyroRate {
        radps: [0.25, -0.5, 1.0],
    }
}
pub fn sun_sensors() -> SunSensors {
    let i = [0.0, 0.125, 0.25, 0.5, 0.75, 1.0];
    SunSensors {
        sensors: i.map(|intensity| SunSensorValue {
            vector: [0.0, 0.0, 1.0],
            intensity,
        }),
    }
}
pub fn mode_window() -> ModeWindow {
    ModeWindow {
        start: StartStop::Start,
        start_ms: 1000,
        stop_ms: 61_000,
    }
}
pub fn sensor_tm() -> SensorTm {
    SensorTm {
        mag_ut: [20.0, -10.0, 30.0],
        accel_mps2: [0.0; 3],
        gyro1_mdps: [100.0, -100.0, 50.0],
        gyro2_mdps: [1000.0, 0.0, -50.0],
        st_time_s: 1_700_000_000,
        st_time_ms: 250,
        st_q: [1.0, 0.0, 0.0, 0.0],
    }
}
pub fn actuator_tm() -> ActuatorTm {
    ActuatorTm {
        wheels: [
            WheelTm {
                speed_rpm: 1000,
                target: 1000,
                mode: RwTargetMode::Speed,
            },
            WheelTm {
                speed_rpm: -2000,
                target: 100,
                mode: RwTargetMode::Acceleration,
            },
            WheelTm {
                speed_rpm: 0,
                target: 0,
                mode: RwTargetMode::Sleep,
            },
        ],
        mtq_target_ma_m2: [200, -100, 50],
    }
}
pub fn attitude_tm() -> AttitudeTm {
    AttitudeTm {
        q: [0.5; 4],
        omega_radps: [0.25, 0.0, -0.125],
    }
}
pub fn power_status() -> PowerStatus {
    let r = |current_ma, power_mw, voltage_mv| PowerRail {
        current_ma,
        power_mw,
        voltage_mv,
    };
    PowerStatus {
        mtq: r(100, 500, 5000),
        st200: r(130, 429, 3300),
        adcs_3v3: r(60, 198, 3300),
        rw: r(200, 1000, 5000),
    }
}
pub fn standard_tm() -> StandardTm {
    StandardTm {
        status: 0x1204,
        error: 0,
        control_status: 1,
        control_error: 0,
        livelihood: 0x001F_FFF0,
        epoch_s: 1_700_000_000,
        epoch_ms: 999,
        temp_gyro1_c: 20,
        temp_gyro2_c: 21,
        temp_mtq_x_c: 25,
        temp_mtq_y_c: 26,
        temp_mtq_z_c: 27,
        temp_cpu_c: 45,
        temp_rw_x_c: 30,
        temp_rw_y_c: 31,
        temp_rw_z_c: -5,
        temp_st200_c: 15,
        power: power_status(),
    }
}

/// (message, payload hex) for a request and the response of every unit command, plus one
/// error and one telemetry example per command that has them.
pub fn unit_cases() -> Vec<(unit::Message, String)> {
    use unit::Command as C;
    use unit::Message::{Request as Q, Response as P};
    use unit::Response as R;
    let ack = |c: C| (P(R::Ack(c.id())), String::new());
    let s = |h: &str| h.to_string();
    let dipole = Dipole { ma_m2: -200 };
    let rws = RwSpeed { rpm: -1500 };
    let rwa = RwAccel { rpmps: 250 };
    let sleep = RwSleep {
        mode: SleepMode::PassiveBrake,
    };
    let rwid = RwId { id: 0x1234_5678 };
    let i32_ = Interval32 { interval_ms: 100 };
    let i64_ = Interval64 { interval_ms: 1000 };
    let mut v: Vec<(unit::Message, String)> = vec![
        (Q(C::Identify), s("")),
        (P(R::Identify(identity())), s(IDENTITY)),
        (Q(C::SoftwareReset), s("")),
        ack(C::SoftwareReset),
        (Q(C::InterfaceReset), s("")),
        ack(C::InterfaceReset),
        (Q(C::SetDateTime(datetime())), s(DATETIME)),
        ack(C::SetDateTime(datetime())),
        (Q(C::GetDateTime), s("")),
        (P(R::GetDateTime(datetime())), s(DATETIME)),
        (
            Q(C::PowerCycle(PowerCycle {
                state: PowerSwitch::Off,
                devices: 0x0B,
            })),
            s(POWERCYCLE),
        ),
        ack(C::PowerCycle(PowerCycle::default())),
        (Q(C::GetStandardTm), s("")),
        (P(R::GetStandardTm(standard_tm())), standard_tm_hex()),
        (Q(C::GetExtendedTm), s("")),
        (
            P(R::GetExtendedTm(ExtendedTm {
                standard: standard_tm(),
                sensor: sensor_tm(),
                actuator: actuator_tm(),
                attitude: attitude_tm(),
            })),
            extended_tm_hex(),
        ),
        (Q(C::GetPowerStatus), s("")),
        (P(R::GetPowerStatus(power_status())), s(POWERSTATUS)),
        (Q(C::GetSensorTm), s("")),
        (P(R::GetSensorTm(sensor_tm())), s(SENSORTM)),
        (Q(C::GetActuatorTm), s("")),
        (P(R::GetActuatorTm(actuator_tm())), s(ACTUATORTM)),
        (Q(C::GetAttitudeTm), s("")),
        (P(R::GetAttitudeTm(attitude_tm())), s(ATTITUDETM)),
        (Q(C::GetExtSensorTm), s("")),
        (
            P(R::GetExtSensorTm(ExtSensorTm {
                sensor: sensor_tm(),
                mag_ms: 1000,
                accel_ms: 2000,
                gyro1_ms: 3000,
                gyro2_ms: 4000,
                sun_ms: [5000, 6000, 7000, 8000, 9000, 10_000],
            })),
            format!("{SENSORTM} {EXTSENSOR_TAIL}"),
        ),
        (Q(C::GetExtActuatorTm), s("")),
        (
            P(R::GetExtActuatorTm(ExtActuatorTm {
                actuator: actuator_tm(),
                rw_ms: 1000,
                mtq_ms: [1100, 1200, 1300],
            })),
            format!("{ACTUATORTM} {EXTACTUATOR_TAIL}"),
        ),
        (Q(C::GetExtAttitudeTm), s("")),
        (
            P(R::GetExtAttitudeTm(ExtAttitudeTm {
                attitude: attitude_tm(),
                st_ms: 999,
            })),
            format!("{ATTITUDETM} {EXTATTITUDE_TAIL}"),
        ),
        (Q(C::GetMagneticTm), s("")),
        (
            P(R::GetMagneticTm(MagneticTm {
                measured_ut: [20.0, -10.0, 30.0],
                final_ut: [21.0, -10.0, 30.0],
                time_ms: 1000,
            })),
            s(MAGNETICTM),
        ),
        (Q(C::ClearErrorRegister), s("")),
        ack(C::ClearErrorRegister),
        (
            Q(C::SetMemberUpdateInterval(MemberInterval {
                member: Member::MtqRelax,
                interval_ms: 200,
            })),
            s(MEMBER_INTERVAL),
        ),
        ack(C::SetMemberUpdateInterval(MemberInterval::default())),
        (
            Q(C::GetMemberUpdateInterval(MemberSelect {
                member: Member::St200,
            })),
            s(MEMBER_SELECT),
        ),
        (P(R::GetMemberUpdateInterval(i64_)), s(INTERVAL64)),
        (
            Q(C::SetHilStatus(HilStatus {
                mask: hil::GYRO1 | hil::MAG | hil::ST,
            })),
            s(HILSTATUS),
        ),
        ack(C::SetHilStatus(HilStatus::default())),
        (Q(C::GetHilStatus), s("")),
        (
            P(R::GetHilStatus(HilStatus { mask: 0x0010_0050 })),
            s(HILSTATUS),
        ),
        (
            Q(C::Subscribe(Subscription {
                telemetry: unit::Op::GetSensorTm.id(),
                interval_ms: 500,
            })),
            s(SUBSCRIPTION),
        ),
        ack(C::Subscribe(Subscription::default())),
        (Q(C::UnsubscribeAll), s("")),
        ack(C::UnsubscribeAll),
        (Q(C::HilSetSunSensors(sun_sensors())), s(SUNSENSORS)),
        ack(C::HilSetSunSensors(SunSensors::default())),
        (Q(C::GetSunSensors), s("")),
        (P(R::GetSunSensors(sun_sensors())), s(SUNSENSORS)),
        (Q(C::SetSpeedAllRws(rw_speeds())), s(RWSPEEDS)),
        ack(C::SetSpeedAllRws(rw_speeds())),
        (Q(C::GetSpeedAllRws), s("")),
        (P(R::GetSpeedAllRws(rw_speeds())), s(RWSPEEDS)),
        (
            Q(C::SetAccAllRws(RwAccels {
                rpmps: [100, -100, 50],
            })),
            s(RWACCELS),
        ),
        ack(C::SetAccAllRws(RwAccels::default())),
        (Q(C::SetSleepAllRws(sleep)), s(RWSLEEP)),
        ack(C::SetSleepAllRws(sleep)),
        (Q(C::SetDipoleAllMtqs(dipoles())), s(DIPOLES)),
        ack(C::SetDipoleAllMtqs(dipoles())),
        (Q(C::GetDipoleAllMtqs), s("")),
        (P(R::GetDipoleAllMtqs(dipoles())), s(DIPOLES)),
        (Q(C::SuspendAllMtqs), s("")),
        ack(C::SuspendAllMtqs),
        (Q(C::ResumeAllMtqs), s("")),
        ack(C::ResumeAllMtqs),
        (Q(C::SetMtqRelaxTime(RelaxTime { ms: 20 })), s(RELAXTIME)),
        ack(C::SetMtqRelaxTime(RelaxTime::default())),
        (Q(C::StopAllMtqs), s("")),
        ack(C::StopAllMtqs),
        (
            Q(C::HilSetStQuaternion(Quaternion {
                q: [0.5, 0.5, -0.5, 0.5],
            })),
            s(QUATERNION),
        ),
        ack(C::HilSetStQuaternion(Quaternion::default())),
        (Q(C::SetStUpdateInterval(i64_)), s(INTERVAL64)),
        ack(C::SetStUpdateInterval(i64_)),
        (
            Q(C::HilSetAccel(Accel {
                mps2: [0.0, 0.0, 9.75],
            })),
            s(ACCEL),
        ),
        ack(C::HilSetAccel(Accel::default())),
        (Q(C::GetAccel), s("")),
        (
            P(R::GetAccel(Accel {
                mps2: [0.0, 0.0, 9.75],
            })),
            s(ACCEL),
        ),
        (
            Q(C::HilSetMagField(MagField {
                tesla: [2f32.powi(-16), -(2f32.powi(-15)), 2f32.powi(-17)],
            })),
            s(MAGFIELD),
        ),
        ack(C::HilSetMagField(MagField::default())),
        (Q(C::GetMagField), s("")),
        (
            P(R::GetMagField(MagField {
                tesla: [2f32.powi(-16), -(2f32.powi(-15)), 2f32.powi(-17)],
            })),
            s(MAGFIELD),
        ),
        (Q(C::SetMagUpdateInterval(i32_)), s(INTERVAL32)),
        ack(C::SetMagUpdateInterval(i32_)),
        (Q(C::SetBdotGain(BdotGain { gain: 50_000.0 })), s(BDOTGAIN)),
        ack(C::SetBdotGain(BdotGain::default())),
        (Q(C::GetBdotGain), s("")),
        (P(R::GetBdotGain(BdotGain { gain: 50_000.0 })), s(BDOTGAIN)),
        (Q(C::ModeIdle), s("")),
        ack(C::ModeIdle),
        (Q(C::ModeSafe), s("")),
        ack(C::ModeSafe),
        (Q(C::ModeMeasurement), s("")),
        ack(C::ModeMeasurement),
        (Q(C::ModeDetumbling(mode_window())), s(MODEWINDOW)),
        ack(C::ModeDetumbling(mode_window())),
        (
            Q(C::ModeSunPointing(SunPointing {
                start: StartStop::Start,
                start_ms: 0,
                stop_ms: 0,
                actuator: SunActuator::Rw,
                target_sun_b: [0.0, 0.0, 1.0],
            })),
            s(SUNPOINTING),
        ),
        ack(C::ModeSunPointing(SunPointing::default())),
        (Q(C::GetSunPointingStatus), s("")),
        (
            P(R::GetSunPointingStatus(SunPointingStatus {
                sun_b: [0.0, 1.0, 0.0],
                valid: 1,
                actuator_rpm: [100.0, -100.0, 0.0],
            })),
            s(SUNPOINTINGSTATUS),
        ),
        (
            Q(C::ModeTargetPointing(TargetPointing {
                start: StartStop::Start,
                start_ms: 1000,
                stop_ms: 61_000,
                q_start_i: [1.0, 0.0, 0.0, 0.0],
                q_stop_i: [0.5; 4],
            })),
            s(TARGETPOINTING),
        ),
        ack(C::ModeTargetPointing(TargetPointing::default())),
        (Q(C::GetTargetPointingStatus), s("")),
        (
            P(R::GetTargetPointingStatus(TargetPointingStatus {
                omega_radps: [0.0, 0.0, 0.125],
                q: [1.0, 0.0, 0.0, 0.0],
                q_target: [0.5; 4],
                rw_rpm: [1000.0, -1000.0, 0.0],
                state: PointingState::Holding,
                error_rad: 0.25,
            })),
            s(TARGETPOINTINGSTATUS),
        ),
        (Q(C::ModeNadirPointing(mode_window())), s(MODEWINDOW)),
        ack(C::ModeNadirPointing(mode_window())),
    ];
    // Per-axis groups: the same payload goldens under each axis's ID.
    type Axis = (fn(Dipole) -> C, C, fn(Dipole) -> R, C, C, C);
    let mtq: [Axis; 3] = [
        (
            C::SetMtqXDipole,
            C::GetMtqXDipole,
            R::GetMtqXDipole,
            C::SuspendMtqX,
            C::ResumeMtqX,
            C::StopMtqX,
        ),
        (
            C::SetMtqYDipole,
            C::GetMtqYDipole,
            R::GetMtqYDipole,
            C::SuspendMtqY,
            C::ResumeMtqY,
            C::StopMtqY,
        ),
        (
            C::SetMtqZDipole,
            C::GetMtqZDipole,
            R::GetMtqZDipole,
            C::SuspendMtqZ,
            C::ResumeMtqZ,
            C::StopMtqZ,
        ),
    ];
    for (set, get, got, suspend, resume, stop) in mtq {
        v.push((Q(set(dipole)), s(DIPOLE)));
        v.push(ack(set(dipole)));
        v.push((Q(get), s("")));
        v.push((P(got(dipole)), s(DIPOLE)));
        for c in [suspend, resume, stop] {
            v.push((Q(c), s("")));
            v.push(ack(c));
        }
    }
    type Wheel = (
        fn(RwSpeed) -> C,
        C,
        fn(RwSpeed) -> R,
        fn(RwAccel) -> C,
        fn(RwSleep) -> C,
        C,
        fn(RwId) -> R,
    );
    let rw: [Wheel; 3] = [
        (
            C::SetRwXSpeed,
            C::GetRwXSpeed,
            R::GetRwXSpeed,
            C::SetRwXAccel,
            C::SetRwXSleep,
            C::GetRwXId,
            R::GetRwXId,
        ),
        (
            C::SetRwYSpeed,
            C::GetRwYSpeed,
            R::GetRwYSpeed,
            C::SetRwYAccel,
            C::SetRwYSleep,
            C::GetRwYId,
            R::GetRwYId,
        ),
        (
            C::SetRwZSpeed,
            C::GetRwZSpeed,
            R::GetRwZSpeed,
            C::SetRwZAccel,
            C::SetRwZSleep,
            C::GetRwZId,
            R::GetRwZId,
        ),
    ];
    for (set, get, got, acc, slp, getid, gotid) in rw {
        v.push((Q(set(rws)), s(RWSPEED)));
        v.push(ack(set(rws)));
        v.push((Q(get), s("")));
        v.push((P(got(rws)), s(RWSPEED)));
        v.push((Q(acc(rwa)), s(RWACCEL)));
        v.push(ack(acc(rwa)));
        v.push((Q(slp(sleep)), s(RWSLEEP)));
        v.push(ack(slp(sleep)));
        v.push((Q(getid), s("")));
        v.push((P(gotid(rwid)), s(RWID)));
    }
    type Gyro = (
        fn(GyroRate) -> C,
        C,
        fn(GyroRateTm) -> R,
        fn(Interval32) -> C,
    );
    let gyros: [Gyro; 2] = [
        (
            C::HilSetGyro1Rate,
            C::GetGyro1Rate,
            R::GetGyro1Rate,
            C::SetGyro1UpdateInterval,
        ),
        (
            C::HilSetGyro2Rate,
            C::GetGyro2Rate,
            R::GetGyro2Rate,
            C::SetGyro2UpdateInterval,
        ),
    ];
    for (set, get, got, interval) in gyros {
        v.push((Q(set(gyro_rate())), s(GYRORATE)));
        v.push(ack(set(gyro_rate())));
        v.push((Q(get), s("")));
        v.push((
            P(got(GyroRateTm {
                radps: gyro_rate().radps,
                time_ms: 1_700_000_000_500,
            })),
            s(GYRORATETM),
        ));
        v.push((Q(interval(i32_)), s(INTERVAL32)));
        v.push(ack(interval(i32_)));
    }
    // Errors and telemetry: the same for every command, so one golden each per command.
    let err = ErrorReply::new(ErrorCode::BadLength, 6);
    let mut extra = Vec::new();
    for (m, h) in &v {
        if let unit::Message::Response(r) = m {
            extra.push((unit::Message::Error(r.id(), err), s(ERRORREPLY)));
            if !matches!(r, R::Ack(_)) {
                extra.push((unit::Message::Telemetry(*r), h.clone()));
            }
        }
    }
    v.extend(extra);
    v
}

/// (message, payload hex) for the simulator-control set.
pub fn sim_cases() -> Vec<(sim::Message, String)> {
    use sim::Command as C;
    use sim::Message::{Request as Q, Response as P};
    use sim::Response as R;
    let s = |h: &str| h.to_string();
    let ack = |c: C| (P(R::Ack(c.id())), String::new());
    let fault = FaultSpec {
        device: DeviceKind::Gyro,
        index: 1,
        kind: FaultKind::BiasStep,
        start_ns: 0,
        duration_ns: 10_000_000_000,
        params: [0.125, 0.0, -0.125, 0.0],
    };
    let mut v = vec![
        (Q(C::GetStatus), s("")),
        (
            P(R::GetStatus(SimStatus {
                state: RunState::Paused,
                clock: ClockMode::Lockstep,
                t_ns: 1_000_000_000,
                steps: 1000,
                speed: 1.0,
                overruns: 2,
                active_faults: 1,
                link_errors: 3,
            })),
            s(SIMSTATUS),
        ),
        (Q(C::Pause), s("")),
        ack(C::Pause),
        (Q(C::Resume), s("")),
        ack(C::Resume),
        (Q(C::Step(StepCount { steps: 10 })), s(STEPCOUNT)),
        ack(C::Step(StepCount::default())),
        (
            Q(C::RunUntil(SimTime {
                t_ns: 5_000_000_000,
            })),
            s(SIMTIME),
        ),
        ack(C::RunUntil(SimTime::default())),
        (Q(C::SetSpeed(SpeedFactor { factor: 2.0 })), s(SPEEDFACTOR)),
        ack(C::SetSpeed(SpeedFactor::default())),
        (
            Q(C::SetClockMode(ClockSetting::scaled(10.0))),
            s(CLOCKSETTING),
        ),
        ack(C::SetClockMode(ClockSetting::default())),
        (Q(C::Stop), s("")),
        ack(C::Stop),
        (Q(C::GetTiming), s("")),
        (
            P(R::GetTiming(Timing {
                wall_ns: 1_000_000_000,
                samples: 1000,
                p50_ns: 1500,
                p99_ns: 20_000,
                p999_ns: 50_000,
                max_ns: 120_000,
                resyncs: 1,
                dropped: 2,
            })),
            s(TIMING),
        ),
        (Q(C::GetLinkCounters(LinkSelect { link: 2 })), s(LINKSELECT)),
        (
            P(R::GetLinkCounters(LinkCounters {
                link: 2,
                present: 1,
                frames_in: 1,
                bytes_in: 2,
                frames_out: 3,
                bytes_out: 4,
                crc_errors: 5,
                unknown_ids: 6,
                malformed: 7,
                bad_payload: 8,
                wrong_kind: 9,
                wrong_set: 10,
                queue_drops: 11,
                send_errors: 12,
                isotp_timeouts: 13,
                peers_seen: 14,
                link_down: 15,
                capture_drops: 16,
            })),
            s(LINKCOUNTERS),
        ),
        (Q(C::GetActiveFaults), s("")),
        (
            P(R::GetActiveFaults(ActiveFaults {
                flags: [1, 0, 0, 8, 0, 0, 0, 0, 0, 0x1_0000],
                live: 2,
            })),
            s(ACTIVEFAULTS),
        ),
        (Q(C::GetAdcs), s("")),
        (
            P(R::GetAdcs(AdcsSummary {
                mode: 0x09,
                omega_radps: 0.25,
                pointing_error_rad: -0.5,
            })),
            s(ADCSSUMMARY),
        ),
        (Q(C::InjectFault(fault)), s(FAULTSPEC)),
        (P(R::InjectFault(FaultHandle { id: 7 })), s(FAULTHANDLE)),
        (Q(C::ClearFault(FaultHandle { id: 7 })), s(FAULTHANDLE)),
        ack(C::ClearFault(FaultHandle::default())),
        (
            Q(C::Snapshot(SnapshotRequest { tag: 0xCAFE })),
            s(SNAPSHOTREQUEST),
        ),
        (
            P(R::Snapshot(SnapshotInfo {
                tag: 0xCAFE,
                t_ns: 1_000_000_000,
                steps: 1000,
            })),
            s(SNAPSHOTINFO),
        ),
    ];
    let err = ErrorReply::new(ErrorCode::BadLength, 6);
    let errs: Vec<_> = sim::Op::ALL
        .iter()
        .map(|op| (sim::Message::Error(op.id(), err), s(ERRORREPLY)))
        .collect();
    v.extend(errs);
    v
}

/// The unknown ID used in error examples.
pub const UNKNOWN: CommandId = CommandId::new(0xAA, 0xFE);
