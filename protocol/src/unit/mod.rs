//! The iADCS-100 command and telemetry set (the unit's UART, CAN and UDP traffic).
//!
//! IDs follow ESA's public model (`PFineADCS.java` `commandIDs`). Where that model repeats an
//! ID we chose distinct ones: reaction wheel Z is group `0xA5` (ESA: `0xA4`, same as Y) and
//! gyro 2 is group `0xC1` (ESA: `0xC0`, same as gyro 1). `Subscribe`/`UnsubscribeAll`
//! (`AA 60`/`AA 61`) are ours: the pushed-telemetry service has no counterpart in the model.
//! Groups `0xDA`/`0xDB` are reserved (their CAN ids are the ISO-TP channel) and `0xE0` is the
//! simulator-control set ([`crate::sim`]), never valid here.
//!
//! The command table below generates (`message_set!`) this module's [`Op`] (one entry per
//! command: ID, name, payload layouts), [`Command`] (a request), [`Response`] (return data or
//! `Ack`) and [`Message`] (any of them with its kind), whose pages list every command.

pub mod check;
pub mod payloads;
pub mod telemetry;

pub use payloads::*;
pub use telemetry::*;

message_set! {
    // --- 0xAA: system and telemetry -------------------------------------------------------
    /// Identify the unit.
    (0xAA, 0x01) Identify -> Identity;
    /// Software reset of the unit.
    (0xAA, 0x02) SoftwareReset;
    /// Reset of the host interface.
    (0xAA, 0x03) InterfaceReset;
    /// Set the unit clock.
    (0xAA, 0x05) SetDateTime(DateTime);
    /// Read the unit clock.
    (0xAA, 0x06) GetDateTime -> DateTime;
    /// Switch devices on or off.
    (0xAA, 0x07) PowerCycle(PowerCycle);
    /// Standard telemetry.
    (0xAA, 0x31) GetStandardTm -> StandardTm;
    /// Extended telemetry.
    (0xAA, 0x32) GetExtendedTm -> ExtendedTm;
    /// Power status.
    (0xAA, 0x33) GetPowerStatus -> PowerStatus;
    /// Sensor telemetry.
    (0xAA, 0x35) GetSensorTm -> SensorTm;
    /// Actuator telemetry.
    (0xAA, 0x36) GetActuatorTm -> ActuatorTm;
    /// Attitude telemetry.
    (0xAA, 0x37) GetAttitudeTm -> AttitudeTm;
    /// Extended sensor telemetry (per-sensor time stamps).
    (0xAA, 0x38) GetExtSensorTm -> ExtSensorTm;
    /// Extended actuator telemetry.
    (0xAA, 0x39) GetExtActuatorTm -> ExtActuatorTm;
    /// Extended attitude telemetry.
    (0xAA, 0x3A) GetExtAttitudeTm -> ExtAttitudeTm;
    /// Magnetic telemetry.
    (0xAA, 0x3B) GetMagneticTm -> MagneticTm;
    /// Clear the error register.
    (0xAA, 0x41) ClearErrorRegister;
    /// Set a member's update interval.
    (0xAA, 0x45) SetMemberUpdateInterval(MemberInterval);
    /// Read a member's update interval.
    (0xAA, 0x46) GetMemberUpdateInterval(MemberSelect) -> Interval64;
    /// Set the HIL status register.
    (0xAA, 0x50) SetHilStatus(HilStatus);
    /// Read the HIL status register.
    (0xAA, 0x51) GetHilStatus -> HilStatus;
    /// Subscribe to (or cancel) pushed telemetry.
    (0xAA, 0x60) Subscribe(Subscription);
    /// Cancel every subscription.
    (0xAA, 0x61) UnsubscribeAll;
    /// HIL: set all six sun sensors.
    (0xAA, 0x81) HilSetSunSensors(SunSensors);
    /// Read all six sun sensors.
    (0xAA, 0x82) GetSunSensors -> SunSensors;
    /// Set the speed of all wheels.
    (0xAA, 0x89) SetSpeedAllRws(RwSpeeds);
    /// Read the speed of all wheels.
    (0xAA, 0x8A) GetSpeedAllRws -> RwSpeeds;
    /// Set the acceleration of all wheels.
    (0xAA, 0x8C) SetAccAllRws(RwAccels);
    /// Put all wheels to sleep.
    (0xAA, 0x8D) SetSleepAllRws(RwSleep);
    /// Set the dipole of all magnetorquers.
    (0xAA, 0x90) SetDipoleAllMtqs(Dipoles);
    /// Read the dipole of all magnetorquers.
    (0xAA, 0x91) GetDipoleAllMtqs -> Dipoles;
    /// Suspend all magnetorquers.
    (0xAA, 0x92) SuspendAllMtqs;
    /// Resume all magnetorquers.
    (0xAA, 0x93) ResumeAllMtqs;
    /// Set the magnetorquer relax time.
    (0xAA, 0x96) SetMtqRelaxTime(RelaxTime);
    /// Set all magnetorquer targets to zero.
    (0xAA, 0x97) StopAllMtqs;
    // --- 0xA0..0xA2: magnetorquers X, Y, Z ------------------------------------------------
    /// Set the dipole of MTQ X.
    (0xA0, 0x01) SetMtqXDipole(Dipole);
    /// Read the dipole of MTQ X.
    (0xA0, 0x02) GetMtqXDipole -> Dipole;
    /// Suspend MTQ X.
    (0xA0, 0x05) SuspendMtqX;
    /// Resume MTQ X.
    (0xA0, 0x06) ResumeMtqX;
    /// Stop MTQ X.
    (0xA0, 0x09) StopMtqX;
    /// Set the dipole of MTQ Y.
    (0xA1, 0x01) SetMtqYDipole(Dipole);
    /// Read the dipole of MTQ Y.
    (0xA1, 0x02) GetMtqYDipole -> Dipole;
    /// Suspend MTQ Y.
    (0xA1, 0x05) SuspendMtqY;
    /// Resume MTQ Y.
    (0xA1, 0x06) ResumeMtqY;
    /// Stop MTQ Y.
    (0xA1, 0x09) StopMtqY;
    /// Set the dipole of MTQ Z.
    (0xA2, 0x01) SetMtqZDipole(Dipole);
    /// Read the dipole of MTQ Z.
    (0xA2, 0x02) GetMtqZDipole -> Dipole;
    /// Suspend MTQ Z.
    (0xA2, 0x05) SuspendMtqZ;
    /// Resume MTQ Z.
    (0xA2, 0x06) ResumeMtqZ;
    /// Stop MTQ Z.
    (0xA2, 0x09) StopMtqZ;
    // --- 0xA3..0xA5: reaction wheels X, Y, Z (ESA repeats 0xA4 for Z; ours is 0xA5) -------
    /// Set the speed of RW X.
    (0xA3, 0x01) SetRwXSpeed(RwSpeed);
    /// Read the speed of RW X.
    (0xA3, 0x02) GetRwXSpeed -> RwSpeed;
    /// Set the acceleration of RW X.
    (0xA3, 0x03) SetRwXAccel(RwAccel);
    /// Put RW X to sleep.
    (0xA3, 0x08) SetRwXSleep(RwSleep);
    /// Read the ID of RW X.
    (0xA3, 0x20) GetRwXId -> RwId;
    /// Set the speed of RW Y.
    (0xA4, 0x01) SetRwYSpeed(RwSpeed);
    /// Read the speed of RW Y.
    (0xA4, 0x02) GetRwYSpeed -> RwSpeed;
    /// Set the acceleration of RW Y.
    (0xA4, 0x03) SetRwYAccel(RwAccel);
    /// Put RW Y to sleep.
    (0xA4, 0x08) SetRwYSleep(RwSleep);
    /// Read the ID of RW Y.
    (0xA4, 0x20) GetRwYId -> RwId;
    /// Set the speed of RW Z.
    (0xA5, 0x01) SetRwZSpeed(RwSpeed);
    /// Read the speed of RW Z.
    (0xA5, 0x02) GetRwZSpeed -> RwSpeed;
    /// Set the acceleration of RW Z.
    (0xA5, 0x03) SetRwZAccel(RwAccel);
    /// Put RW Z to sleep.
    (0xA5, 0x08) SetRwZSleep(RwSleep);
    /// Read the ID of RW Z.
    (0xA5, 0x20) GetRwZId -> RwId;
    // --- 0xAB: star tracker ---------------------------------------------------------------
    /// HIL: set the star tracker quaternion.
    (0xAB, 0x01) HilSetStQuaternion(Quaternion);
    /// Set the star tracker update interval.
    (0xAB, 0x10) SetStUpdateInterval(Interval64);
    // --- 0xC0/0xC1: gyros 1 and 2 (ESA repeats 0xC0 for gyro 2; ours is 0xC1) -------------
    /// HIL: set the gyro 1 rate.
    (0xC0, 0x01) HilSetGyro1Rate(GyroRate);
    /// Read gyro 1.
    (0xC0, 0x02) GetGyro1Rate -> GyroRateTm;
    /// Set the gyro 1 update interval.
    (0xC0, 0x10) SetGyro1UpdateInterval(Interval32);
    /// HIL: set the gyro 2 rate.
    (0xC1, 0x01) HilSetGyro2Rate(GyroRate);
    /// Read gyro 2.
    (0xC1, 0x02) GetGyro2Rate -> GyroRateTm;
    /// Set the gyro 2 update interval.
    (0xC1, 0x10) SetGyro2UpdateInterval(Interval32);
    // --- 0xC3: accelerometer, 0xC6: magnetometer -------------------------------------------
    /// HIL: set the accelerometer reading.
    (0xC3, 0x01) HilSetAccel(Accel);
    /// Read the accelerometer.
    (0xC3, 0x02) GetAccel -> Accel;
    /// HIL: set the magnetometer reading.
    (0xC6, 0x01) HilSetMagField(MagField);
    /// Read the magnetometer.
    (0xC6, 0x02) GetMagField -> MagField;
    /// Set the magnetometer update interval.
    (0xC6, 0x10) SetMagUpdateInterval(Interval32);
    // --- 0x31: control loops ----------------------------------------------------------------
    /// Set the B-dot gain.
    (0x31, 0x82) SetBdotGain(BdotGain);
    /// Read the B-dot gain.
    (0x31, 0x83) GetBdotGain -> BdotGain;
    // --- 0x36: operation modes ---------------------------------------------------------------
    /// Enter Idle mode.
    (0x36, 0x01) ModeIdle;
    /// Enter Safe mode.
    (0x36, 0x02) ModeSafe;
    /// Enter Measurement mode.
    (0x36, 0x03) ModeMeasurement;
    /// Start/stop Detumbling (B-dot).
    (0x36, 0x04) ModeDetumbling(ModeWindow);
    /// Start/stop Sun pointing.
    (0x36, 0x05) ModeSunPointing(SunPointing);
    /// Sun pointing status.
    (0x36, 0x06) GetSunPointingStatus -> SunPointingStatus;
    /// Start/stop Target pointing (inertial target quaternion).
    (0x36, 0x09) ModeTargetPointing(TargetPointing);
    /// Target pointing status.
    (0x36, 0x0A) GetTargetPointingStatus -> TargetPointingStatus;
    /// Start/stop Nadir pointing.
    (0x36, 0x0B) ModeNadirPointing(ModeWindow);
}
