//! Command parameters and short return values of the iADCS-100 set, in the unit's own units
//! (ESA `IFineADCS.java`): dipole mA·m², wheel speed rpm, wheel acceleration rpm/s, HIL values
//! in SI (rad/s, T, m/s²), times in ms of the unit clock (ms since 1970-01-01 UTC).

use crate::id::CommandId;

wire_enum! {
    /// Operation modes (the value is the mode command's second ID byte, group `0x36`).
    pub enum OperationMode {
        /// Idle: sensors polled on demand, actuators off.
        Idle = 0x01,
        /// Safe: all sensor polling off, all actuators off, no control.
        Safe = 0x02,
        /// Measurement: all sensors polled, actuators off, no control.
        Measurement = 0x03,
        /// Detumbling: B-dot control with magnetometer and magnetorquers.
        Detumbling = 0x04,
        /// Sun pointing: wheels and sun sensors.
        SunPointing = 0x05,
        /// Target pointing: a (constant-velocity) inertial target quaternion, wheels + star tracker.
        TargetPointing = 0x09,
        /// Nadir pointing.
        NadirPointing = 0x0B,
    }
}

wire_enum! {
    /// Start or stop a mode's control loop.
    pub enum StartStop {
        /// Stop.
        Stop = 0,
        /// Start.
        Start = 1,
    }
}

wire_enum! {
    /// What a wheel's `target` is (actuator telemetry; ESA: "rpm, TBD, rpm/sec").
    pub enum RwTargetMode {
        /// Speed set-point, rpm.
        Speed = 0,
        /// No target: the wheel sleeps (coast or brake). ESA's "TBD".
        Sleep = 1,
        /// Acceleration set-point, rpm/s.
        Acceleration = 2,
    }
}

wire_enum! {
    /// Wheel sleep modes.
    pub enum SleepMode {
        /// Coast (motor off).
        Coast = 0,
        /// Passive brake.
        PassiveBrake = 1,
    }
}

wire_enum! {
    /// Power switch value of `PowerCycle`.
    pub enum PowerSwitch {
        /// On.
        On = 0x55,
        /// Off.
        Off = 0xAA,
    }
}

wire_enum! {
    /// Members whose update interval can be set (`SetMemberUpdateInterval`).
    pub enum Member {
        /// Gyro 1.
        Gyro1 = 0,
        /// Gyro 2.
        Gyro2 = 1,
        /// Magnetometer.
        Magnetometer = 2,
        /// Accelerometer.
        Accelerometer = 3,
        /// Star tracker.
        St200 = 4,
        /// Sun sensors.
        SunSensor = 5,
        /// Temperature sensors.
        Temperature = 6,
        /// Power sensors.
        Power = 7,
        /// Reaction wheels.
        Rws = 8,
        /// Magnetorquer relax time (MTQs off before the magnetometer samples).
        MtqRelax = 9,
        /// Orbit propagator.
        Orbit = 10,
        /// Attitude control system.
        Acs = 11,
        /// Control loop.
        Control = 12,
        /// High-level mode / target capture.
        HlMode = 13,
    }
}

wire_enum! {
    /// Actuators of sun pointing (ESA: "only 0 = RW").
    pub enum SunActuator {
        /// Reaction wheels.
        Rw = 0,
    }
}

/// Bits of the HIL status register (ESA `IFineADCS.java`, SetHILStatus): 1 = that device's
/// reading comes from the HIL set-value commands instead of the sensor.
pub mod hil {
    /// Magnetometer.
    pub const MAG: u32 = 1 << 4;
    /// Accelerometer.
    pub const ACCEL: u32 = 1 << 5;
    /// Gyro 1.
    pub const GYRO1: u32 = 1 << 6;
    /// Gyro 2.
    pub const GYRO2: u32 = 1 << 7;
    /// Sun sensor `i` (0–5): bits 8–13.
    pub const fn sun(i: u32) -> u32 {
        1 << (8 + i)
    }
    /// Magnetorquer X, Y, Z: bits 14–16.
    pub const MTQ: [u32; 3] = [1 << 14, 1 << 15, 1 << 16];
    /// Reaction wheel X, Y, Z: bits 17–19.
    pub const RW: [u32; 3] = [1 << 17, 1 << 18, 1 << 19];
    /// Star tracker.
    pub const ST: u32 = 1 << 20;
    /// Every defined bit.
    pub const ALL: u32 = 0x001F_FFF0;
}

wire_struct! {
    /// Identification string (8 bytes, ASCII, e.g. `iADCS100`).
    pub struct Identity {
        /// ASCII characters.
        name: [u8; 8] = "",
    }
}

wire_struct! {
    /// Date and time of the unit clock (6 bytes).
    pub struct DateTime {
        /// Whole seconds since 1970-01-01 00:00:00 UTC.
        seconds: u32 = "s",
        /// Milliseconds.
        millis: u16 = "ms",
    }
}

wire_struct! {
    /// Switch devices on or off (2 bytes).
    pub struct PowerCycle {
        /// On (0x55) or off (0xAA).
        state: PowerSwitch = "",
        /// Devices: bit 0 wheels, bit 1 star tracker, bit 2 sun sensors, bit 3 iADCS.
        devices: u8 = "",
    }
}

wire_struct! {
    /// Update interval of one member (9 bytes).
    pub struct MemberInterval {
        /// The member.
        member: Member = "",
        /// Interval.
        interval_ms: u64 = "ms",
    }
}

wire_struct! {
    /// Select a member (1 byte).
    pub struct MemberSelect {
        /// The member.
        member: Member = "",
    }
}

wire_struct! {
    /// A 64-bit interval (8 bytes).
    pub struct Interval64 {
        /// Interval.
        interval_ms: u64 = "ms",
    }
}

wire_struct! {
    /// A 32-bit interval (4 bytes).
    pub struct Interval32 {
        /// Interval.
        interval_ms: u32 = "ms",
    }
}

wire_struct! {
    /// HIL status register (4 bytes; bits in [`hil`]).
    pub struct HilStatus {
        /// Device bits.
        mask: u32 = "",
    }
}

wire_struct! {
    /// Subscribe to a telemetry frame (6 bytes): the unit pushes the response of `telemetry`
    /// as a `Telemetry` message every `interval_ms` of simulation time; 0 cancels that
    /// subscription. The push period is not the sample period of the values (each member's
    /// update interval): a push carries the latest samples with their own time stamps.
    pub struct Subscription {
        /// A Get… command with return data and no request parameters (not `GetMemberUpdateInterval`).
        telemetry: CommandId = "",
        /// Push period; 0 = stop, else 1–3600000.
        interval_ms: u32 = "ms",
    }
}

wire_struct! {
    /// Speeds of all wheels (6 bytes).
    pub struct RwSpeeds {
        /// X, Y, Z.
        rpm: [i16; 3] = "rpm",
    }
}

wire_struct! {
    /// Accelerations of all wheels (6 bytes).
    pub struct RwAccels {
        /// X, Y, Z.
        rpmps: [i16; 3] = "rpm/s",
    }
}

wire_struct! {
    /// Speed of one wheel (2 bytes).
    pub struct RwSpeed {
        /// Speed.
        rpm: i16 = "rpm",
    }
}

wire_struct! {
    /// Acceleration of one wheel (2 bytes).
    pub struct RwAccel {
        /// Acceleration.
        rpmps: i16 = "rpm/s",
    }
}

wire_struct! {
    /// Sleep mode of one or all wheels (1 byte).
    pub struct RwSleep {
        /// Sleep mode.
        mode: SleepMode = "",
    }
}

wire_struct! {
    /// Wheel identifier (4 bytes).
    pub struct RwId {
        /// Wheel ID.
        id: u32 = "",
    }
}

wire_struct! {
    /// Dipoles of all magnetorquers (6 bytes).
    pub struct Dipoles {
        /// X, Y, Z.
        ma_m2: [i16; 3] = "mA.m2",
    }
}

wire_struct! {
    /// Dipole of one magnetorquer (2 bytes).
    pub struct Dipole {
        /// Dipole.
        ma_m2: i16 = "mA.m2",
    }
}

wire_struct! {
    /// Magnetorquer relax time (2 bytes): the time an MTQ needs to build up or destroy its field; the magnetometer samples after the MTQs have been off this long. Negative: out of range.
    pub struct RelaxTime {
        /// Relax time.
        ms: i16 = "ms",
    }
}

wire_struct! {
    /// HIL: star tracker quaternion (16 bytes).
    pub struct Quaternion {
        /// q_b_i, scalar first.
        q: [f32; 4] = "",
    }
}

wire_struct! {
    /// HIL: gyro rate (12 bytes).
    pub struct GyroRate {
        /// Rate, body frame.
        radps: [f32; 3] = "rad/s",
    }
}

wire_struct! {
    /// Gyro reading with its time (20 bytes).
    pub struct GyroRateTm {
        /// Rate, body frame.
        radps: [f32; 3] = "rad/s",
        /// Sample time.
        time_ms: u64 = "ms",
    }
}

wire_struct! {
    /// HIL or reading: magnetic field (12 bytes).
    pub struct MagField {
        /// Field, body frame.
        tesla: [f32; 3] = "T",
    }
}

wire_struct! {
    /// HIL or reading: acceleration (12 bytes).
    pub struct Accel {
        /// Acceleration, body frame.
        mps2: [f32; 3] = "m/s2",
    }
}

wire_struct! {
    /// One sun sensor value (16 bytes).
    pub struct SunSensorValue {
        /// Sun unit vector, body frame.
        vector: [f32; 3] = "",
        /// Intensity, 0–1 (0: the Sun is not seen, the vector is then 0 or any).
        intensity: f32 = "",
    }
}

wire_struct! {
    /// HIL or reading: all six sun sensors (96 bytes).
    pub struct SunSensors {
        /// Sensors 1–6.
        sensors: [SunSensorValue; 6] = "",
    }
}

wire_struct! {
    /// Start/stop a mode in a time window (17 bytes): Detumbling, Nadir pointing.
    pub struct ModeWindow {
        /// Start or stop.
        start: StartStop = "",
        /// Start time (unit clock); 0 = now.
        start_ms: u64 = "ms",
        /// Stop time (unit clock); 0 = never.
        stop_ms: u64 = "ms",
    }
}

wire_struct! {
    /// Sun pointing parameters (30 bytes).
    pub struct SunPointing {
        /// Start or stop.
        start: StartStop = "",
        /// Start time; 0 = now.
        start_ms: u64 = "ms",
        /// Stop time; 0 = never.
        stop_ms: u64 = "ms",
        /// Actuators.
        actuator: SunActuator = "",
        /// Body axis to point at the Sun (unit vector).
        target_sun_b: [f32; 3] = "",
    }
}

wire_struct! {
    /// Sun pointing status (25 bytes).
    pub struct SunPointingStatus {
        /// Measured Sun vector, body frame.
        sun_b: [f32; 3] = "",
        /// Sun vector valid (0/1).
        valid: u8 = "",
        /// Actuator command, body frame (wheel speed).
        actuator_rpm: [f32; 3] = "rpm",
    }
}

wire_struct! {
    /// Target pointing parameters (49 bytes): slew from `q_start_i` at `start_ms` to `q_stop_i`
    /// at `stop_ms` at constant rate; `q_start_i == q_stop_i` holds an inertial target attitude.
    pub struct TargetPointing {
        /// Start or stop.
        start: StartStop = "",
        /// Start time; 0 = now.
        start_ms: u64 = "ms",
        /// Stop time; 0 = never.
        stop_ms: u64 = "ms",
        /// Target q_b_i at start, scalar first.
        q_start_i: [f32; 4] = "",
        /// Target q_b_i at stop, scalar first.
        q_stop_i: [f32; 4] = "",
    }
}

wire_enum! {
    /// Where a pointing mode's control loop is (`TargetPointingStatus.state`; ours: the
    /// vendor's status layout is not public).
    pub enum PointingState {
        /// The mode is not running (or its start time is not reached).
        Off = 0,
        /// Waiting for the star tracker's first valid solution (lost-in-space acquisition): the
        /// loop cannot engage; the wheels are not driven.
        WaitingForStarTracker = 1,
        /// Engaged, the estimate or the error not yet converged.
        Converging = 2,
        /// Engaged and holding the target.
        Holding = 3,
    }
}

wire_struct! {
    /// Target pointing status (61 bytes): ESA's four fields, then the loop's state and its own
    /// estimate of the boresight pointing error (ours).
    pub struct TargetPointingStatus {
        /// Body rate.
        omega_radps: [f32; 3] = "rad/s",
        /// Attitude q_b_i.
        q: [f32; 4] = "",
        /// Current target q_b_i.
        q_target: [f32; 4] = "",
        /// Wheel speeds.
        rw_rpm: [f32; 3] = "rpm",
        /// The control loop's state.
        state: PointingState = "",
        /// The unit's estimate of the boresight's angle from the target (from its attitude
        /// estimate, not the truth); 0 while not engaged.
        error_rad: f32 = "rad",
    }
}

wire_struct! {
    /// B-dot controller gain (4 bytes).
    pub struct BdotGain {
        /// Gain k in m = -k dB/dt.
        gain: f32 = "A.m2.s/T",
    }
}
