//! Every command's two-byte ID, written out by hand: the tests' own copy, independent of the
//! crate's `message_set!` tables (which SPEC.md's command table is generated from), so an
//! accidental edit of an ID on either side fails `tests/ids.rs` and the golden tests.
//!
//! Origin of the unit's IDs: all but eleven are those of ESA's public model of the unit, the
//! `commandIDs` of `PFineADCS.java` (OPS-SAT NanoSat MO Framework simulator,
//! `opssat.simulator.peripherals`), cross-checked entry by entry when this table was written;
//! the ESA method name is given on each line. Ours (SPEC.md): reaction wheel Z is group
//! `0xA5` and gyro 2 is group `0xC1`, where ESA repeats `0xA4` (RW-Y) and `0xC0` (gyro 1);
//! `Subscribe` `0xAA 0x60` and `UnsubscribeAll` `0xAA 0x61` have no ESA counterpart. The
//! simulator-control set (group `0xE0`) is entirely ours.

/// `(Op name, group, cmd)` of every command of the unit's set.
pub const UNIT_IDS: &[(&str, u8, u8)] = &[
    // 0xAA: system and telemetry
    ("Identify", 0xAA, 0x01),                // ESA Identify
    ("SoftwareReset", 0xAA, 0x02),           // ESA SoftwareReset
    ("InterfaceReset", 0xAA, 0x03),          // ESA I2CReset
    ("SetDateTime", 0xAA, 0x05),             // ESA SetDateTime
    ("GetDateTime", 0xAA, 0x06),             // ESA GetDateTime
    ("PowerCycle", 0xAA, 0x07),              // ESA iADCSPowerCycle
    ("GetStandardTm", 0xAA, 0x31),           // ESA GetStandardTelemetry
    ("GetExtendedTm", 0xAA, 0x32),           // ESA GetExtendedTelemetry
    ("GetPowerStatus", 0xAA, 0x33),          // ESA GetPowerStatus
    ("GetSensorTm", 0xAA, 0x35),             // ESA GetSensorTelemetry
    ("GetActuatorTm", 0xAA, 0x36),           // ESA GetActuatorTelemetry
    ("GetAttitudeTm", 0xAA, 0x37),           // ESA GetAttitudeTelemetry
    ("GetExtSensorTm", 0xAA, 0x38),          // ESA GetExtendedSensorTelemetry
    ("GetExtActuatorTm", 0xAA, 0x39),        // ESA GetExtendedActuatorTelemetry
    ("GetExtAttitudeTm", 0xAA, 0x3A),        // ESA GetExtendedAttitudeTelemetry
    ("GetMagneticTm", 0xAA, 0x3B),           // ESA GetMagneticTelemetry
    ("ClearErrorRegister", 0xAA, 0x41),      // ESA ClearErrorRegister
    ("SetMemberUpdateInterval", 0xAA, 0x45), // ESA SetMemberUpdateInterval
    ("GetMemberUpdateInterval", 0xAA, 0x46), // ESA GetMemberUpdateInterval
    ("SetHilStatus", 0xAA, 0x50),            // ESA SetHILStatus
    ("GetHilStatus", 0xAA, 0x51),            // ESA GetHILStatus
    ("Subscribe", 0xAA, 0x60),               // ours: no ESA counterpart
    ("UnsubscribeAll", 0xAA, 0x61),          // ours: no ESA counterpart
    ("HilSetSunSensors", 0xAA, 0x81),        // ESA SetValuesToAllSensors
    ("GetSunSensors", 0xAA, 0x82),           // ESA GetValuesAllSensors
    ("SetSpeedAllRws", 0xAA, 0x89),          // ESA SetSpeedToAllRWs
    ("GetSpeedAllRws", 0xAA, 0x8A),          // ESA GetSpeedAllRWs
    ("SetAccAllRws", 0xAA, 0x8C),            // ESA SetAccAllRWs
    ("SetSleepAllRws", 0xAA, 0x8D),          // ESA SetSleepAllRWs
    ("SetDipoleAllMtqs", 0xAA, 0x90),        // ESA SetDipoleMomentAllMTQs
    ("GetDipoleAllMtqs", 0xAA, 0x91),        // ESA GetDipoleMomentAllMTQs
    ("SuspendAllMtqs", 0xAA, 0x92),          // ESA SuspendAllMTQs
    ("ResumeAllMtqs", 0xAA, 0x93),           // ESA ResumeAllMTQs
    ("SetMtqRelaxTime", 0xAA, 0x96),         // ESA SetMTQRelaxTime
    ("StopAllMtqs", 0xAA, 0x97),             // ESA StopAllMTQ
    // 0xA0..0xA2: magnetorquers X, Y, Z
    ("SetMtqXDipole", 0xA0, 0x01), // ESA MTQXSetDipoleMoment
    ("GetMtqXDipole", 0xA0, 0x02), // ESA MTQXGetDipoleMoment
    ("SuspendMtqX", 0xA0, 0x05),   // ESA MTQXSuspend
    ("ResumeMtqX", 0xA0, 0x06),    // ESA MTQXResume
    ("StopMtqX", 0xA0, 0x09),      // ESA MTQXStop
    ("SetMtqYDipole", 0xA1, 0x01), // ESA MTQYSetDipoleMoment
    ("GetMtqYDipole", 0xA1, 0x02), // ESA MTQYGetDipoleMoment
    ("SuspendMtqY", 0xA1, 0x05),   // ESA MTQYSuspend
    ("ResumeMtqY", 0xA1, 0x06),    // ESA MTQYResume
    ("StopMtqY", 0xA1, 0x09),      // ESA MTQYStop
    ("SetMtqZDipole", 0xA2, 0x01), // ESA MTQZSetDipoleMoment
    ("GetMtqZDipole", 0xA2, 0x02), // ESA MTQZGetDipoleMoment
    ("SuspendMtqZ", 0xA2, 0x05),   // ESA MTQZSuspend
    ("ResumeMtqZ", 0xA2, 0x06),    // ESA MTQZResume
    ("StopMtqZ", 0xA2, 0x09),      // ESA MTQZStop
    // 0xA3..0xA5: reaction wheels X, Y, Z
    ("SetRwXSpeed", 0xA3, 0x01), // ESA SetRWXSpeed
    ("GetRwXSpeed", 0xA3, 0x02), // ESA GetRWXSpeed
    ("SetRwXAccel", 0xA3, 0x03), // ESA SetRWXAcceleration
    ("SetRwXSleep", 0xA3, 0x08), // ESA SetRWXSleep
    ("GetRwXId", 0xA3, 0x20),    // ESA GetRWXID
    ("SetRwYSpeed", 0xA4, 0x01), // ESA SetRWYSpeed
    ("GetRwYSpeed", 0xA4, 0x02), // ESA GetRWYSpeed
    ("SetRwYAccel", 0xA4, 0x03), // ESA SetRWYAcceleration
    ("SetRwYSleep", 0xA4, 0x08), // ESA SetRWYSleep
    ("GetRwYId", 0xA4, 0x20),    // ESA GetRWYID
    ("SetRwZSpeed", 0xA5, 0x01), // ours: ESA SetRWZSpeed is 0xA4 0x01 (= RW-Y)
    ("GetRwZSpeed", 0xA5, 0x02), // ours: ESA GetRWZSpeed is 0xA4 0x02
    ("SetRwZAccel", 0xA5, 0x03), // ours: ESA SetRWZAcceleration is 0xA4 0x03
    ("SetRwZSleep", 0xA5, 0x08), // ours: ESA SetRWZSleep is 0xA4 0x08
    ("GetRwZId", 0xA5, 0x20),    // ours: ESA GetRWZID is 0xA4 0x20
    // 0xAB: star tracker
    ("HilSetStQuaternion", 0xAB, 0x01),  // ESA ST200SetQuaternion
    ("SetStUpdateInterval", 0xAB, 0x10), // ESA ST200UpdateInterval
    // 0xC0/0xC1: gyros 1 and 2
    ("HilSetGyro1Rate", 0xC0, 0x01),        // ESA Gyro1SetRate
    ("GetGyro1Rate", 0xC0, 0x02),           // ESA Gyro1GetRate
    ("SetGyro1UpdateInterval", 0xC0, 0x10), // ESA Gyro1SetUpdateInterval
    ("HilSetGyro2Rate", 0xC1, 0x01),        // ours: ESA Gyro2SetRate is 0xC0 0x01 (= gyro 1)
    ("GetGyro2Rate", 0xC1, 0x02),           // ours: ESA Gyro2GetRate is 0xC0 0x02
    ("SetGyro2UpdateInterval", 0xC1, 0x10), // ours: ESA Gyro2SetUpdateInterval is 0xC0 0x10
    // 0xC3: accelerometer, 0xC6: magnetometer
    ("HilSetAccel", 0xC3, 0x01),          // ESA accelerometerSetValues
    ("GetAccel", 0xC3, 0x02),             // ESA accelerometerGetValues
    ("HilSetMagField", 0xC6, 0x01),       // ESA magnetometerSetMagneticField
    ("GetMagField", 0xC6, 0x02),          // ESA magnetometerGetMagneticField
    ("SetMagUpdateInterval", 0xC6, 0x10), // ESA magnetometerSetUpdateInterval
    // 0x31: control loops
    ("SetBdotGain", 0x31, 0x82), // ESA bdotSetParameter
    ("GetBdotGain", 0x31, 0x83), // ESA bdotGetParameter
    // 0x36: operation modes
    ("ModeIdle", 0x36, 0x01),                // ESA opModeIdle
    ("ModeSafe", 0x36, 0x02),                // ESA opModeSafe
    ("ModeMeasurement", 0x36, 0x03),         // ESA opModeMeasure
    ("ModeDetumbling", 0x36, 0x04),          // ESA opModeDetumble
    ("ModeSunPointing", 0x36, 0x05),         // ESA opModeSunPointing
    ("GetSunPointingStatus", 0x36, 0x06),    // ESA opModeGetSunPointingStatus
    ("ModeTargetPointing", 0x36, 0x09),      // ESA opModeSetTargetTrackingCVelocity
    ("GetTargetPointingStatus", 0x36, 0x0A), // ESA opModeGetTargetTrackingCVelocityStatus
    ("ModeNadirPointing", 0x36, 0x0B),       // ESA opModeSetNadirTargetTracking
];

/// `(Op name, group, cmd)` of every command of the simulator-control set (ours).
pub const SIM_IDS: &[(&str, u8, u8)] = &[
    ("GetStatus", 0xE0, 0x01),
    ("Pause", 0xE0, 0x02),
    ("Resume", 0xE0, 0x03),
    ("Step", 0xE0, 0x04),
    ("RunUntil", 0xE0, 0x05),
    ("SetSpeed", 0xE0, 0x06),
    ("SetClockMode", 0xE0, 0x07),
    ("Stop", 0xE0, 0x08),
    ("GetTiming", 0xE0, 0x09),
    ("GetLinkCounters", 0xE0, 0x0A),
    ("GetActiveFaults", 0xE0, 0x0B),
    ("GetAdcs", 0xE0, 0x0C),
    ("InjectFault", 0xE0, 0x10),
    ("ClearFault", 0xE0, 0x11),
    ("Snapshot", 0xE0, 0x20),
];

/// The hand-written `[group, cmd]` of the command called `name` in `table`.
pub fn id_bytes(table: &[(&str, u8, u8)], name: &str) -> [u8; 2] {
    let &(_, g, c) = table
        .iter()
        .find(|(n, ..)| *n == name)
        .unwrap_or_else(|| panic!("{name} is not in the hand-written ID table"));
    [g, c]
}
