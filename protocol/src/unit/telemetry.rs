//! Telemetry frames of the iADCS-100, laid out as in ESA's model (`IFineADCS.java`, commands
//! 1011–1021): sensor 74 B, actuator 21 B, attitude 28 B, power status 24 B, standard 60 B,
//! extended 183 B, and the extended (time-stamped) sensor/actuator/attitude frames.
//! Quaternions are scalar first (q0 = cos(θ/2)), rotating the inertial frame into the body
//! frame (`q_b_i`).

use super::payloads::RwTargetMode;

wire_struct! {
    /// Sensor telemetry (74 bytes): the latest reading of every sensor (`AA 35`).
    pub struct SensorTm {
        /// Magnetic field, body frame.
        mag_ut: [f32; 3] = "uT",
        /// Accelerometer, body frame.
        accel_mps2: [f32; 3] = "m/s2",
        /// Gyro 1 rate, body frame.
        gyro1_mdps: [f32; 3] = "mdeg/s",
        /// Gyro 2 rate, body frame.
        gyro2_mdps: [f32; 3] = "mdeg/s",
        /// Star tracker solution time, whole seconds since 1970-01-01 UTC (unit clock).
        st_time_s: u64 = "s",
        /// Star tracker solution time, milliseconds part.
        st_time_ms: u16 = "ms",
        /// Star tracker attitude quaternion q_b_i, scalar first.
        st_q: [f32; 4] = "",
    }
}

wire_struct! {
    /// One reaction wheel in the actuator telemetry (5 bytes).
    pub struct WheelTm {
        /// Measured speed.
        speed_rpm: i16 = "rpm",
        /// Last target: rpm in speed mode, rpm/s in acceleration mode.
        target: i16 = "",
        /// What `target` is.
        mode: RwTargetMode = "",
    }
}

wire_struct! {
    /// Actuator telemetry (21 bytes): wheels X, Y, Z and magnetorquer targets (`AA 36`).
    pub struct ActuatorTm {
        /// Reaction wheels X, Y, Z.
        wheels: [WheelTm; 3] = "",
        /// Magnetorquer dipole targets X, Y, Z.
        mtq_target_ma_m2: [i16; 3] = "mA.m2",
    }
}

wire_struct! {
    /// Attitude telemetry (28 bytes): the unit's attitude estimate (`AA 37`).
    pub struct AttitudeTm {
        /// Estimated attitude q_b_i, scalar first.
        q: [f32; 4] = "",
        /// Estimated body rate.
        omega_radps: [f32; 3] = "rad/s",
    }
}

wire_struct! {
    /// One supply rail in the power status (6 bytes).
    pub struct PowerRail {
        /// Current.
        current_ma: u16 = "mA",
        /// Power.
        power_mw: u16 = "mW",
        /// Voltage.
        voltage_mv: u16 = "mV",
    }
}

wire_struct! {
    /// Power status (24 bytes): four rails (`AA 33`).
    pub struct PowerStatus {
        /// Magnetorquer rail.
        mtq: PowerRail = "",
        /// Star tracker rail.
        st200: PowerRail = "",
        /// iADCS 3.3 V rail.
        adcs_3v3: PowerRail = "",
        /// Reaction wheel rail.
        rw: PowerRail = "",
    }
}

wire_struct! {
    /// Standard telemetry (60 bytes): registers, unit time, temperatures, power (`AA 31`).
    pub struct StandardTm {
        /// Status register (bits in `status::`).
        status: u32 = "",
        /// Error register (device bits as the HIL mask).
        error: u32 = "",
        /// Control status register.
        control_status: u32 = "",
        /// Control error register.
        control_error: u32 = "",
        /// Livelihood register: one bit per device that answered in the last cycle (HIL mask bits).
        livelihood: u32 = "",
        /// Unit time, whole seconds since 1970-01-01 UTC.
        epoch_s: u32 = "s",
        /// Unit time, milliseconds part.
        epoch_ms: u16 = "ms",
        /// Gyro 1 temperature.
        temp_gyro1_c: i8 = "degC",
        /// Gyro 2 temperature.
        temp_gyro2_c: i8 = "degC",
        /// Magnetorquer X temperature.
        temp_mtq_x_c: i8 = "degC",
        /// Magnetorquer Y temperature.
        temp_mtq_y_c: i8 = "degC",
        /// Magnetorquer Z temperature.
        temp_mtq_z_c: i8 = "degC",
        /// Control processor temperature.
        temp_cpu_c: i8 = "degC",
        /// Reaction wheel X temperature.
        temp_rw_x_c: i8 = "degC",
        /// Reaction wheel Y temperature.
        temp_rw_y_c: i8 = "degC",
        /// Reaction wheel Z temperature.
        temp_rw_z_c: i8 = "degC",
        /// Star tracker temperature.
        temp_st200_c: i8 = "degC",
        /// Power status.
        power: PowerStatus = "",
    }
}

wire_struct! {
    /// Extended telemetry (183 bytes): standard + sensor + actuator + attitude (`AA 32`).
    pub struct ExtendedTm {
        /// Standard telemetry.
        standard: StandardTm = "",
        /// Sensor telemetry.
        sensor: SensorTm = "",
        /// Actuator telemetry.
        actuator: ActuatorTm = "",
        /// Attitude telemetry.
        attitude: AttitudeTm = "",
    }
}

wire_struct! {
    /// Extended sensor telemetry (154 bytes): sensor telemetry + per-sensor time stamps (`AA 38`).
    pub struct ExtSensorTm {
        /// Sensor telemetry.
        sensor: SensorTm = "",
        /// Magnetometer sample time (unit clock, ms since 1970).
        mag_ms: u64 = "ms",
        /// Accelerometer sample time.
        accel_ms: u64 = "ms",
        /// Gyro 1 sample time.
        gyro1_ms: u64 = "ms",
        /// Gyro 2 sample time.
        gyro2_ms: u64 = "ms",
        /// Sun sensors 1–6 sample times.
        sun_ms: [u64; 6] = "ms",
    }
}

wire_struct! {
    /// Extended actuator telemetry (53 bytes): actuator telemetry + time stamps (`AA 39`).
    pub struct ExtActuatorTm {
        /// Actuator telemetry.
        actuator: ActuatorTm = "",
        /// Wheel speed measurement time.
        rw_ms: u64 = "ms",
        /// Magnetorquer X, Y, Z target times.
        mtq_ms: [u64; 3] = "ms",
    }
}

wire_struct! {
    /// Extended attitude telemetry (36 bytes): attitude telemetry + star tracker time (`AA 3A`).
    pub struct ExtAttitudeTm {
        /// Attitude telemetry.
        attitude: AttitudeTm = "",
        /// Star tracker solution time.
        st_ms: u64 = "ms",
    }
}

wire_struct! {
    /// Magnetic telemetry (32 bytes): measured and final (possibly emulated) field (`AA 3B`).
    pub struct MagneticTm {
        /// Field measured by the magnetometer, body frame.
        measured_ut: [f32; 3] = "uT",
        /// Field the controllers use (emulated from the model when rotating too fast).
        final_ut: [f32; 3] = "uT",
        /// Sample time.
        time_ms: u64 = "ms",
    }
}

/// Bits of [`StandardTm::status`] (our definition: the vendor's register map is not public).
pub mod status {
    /// Bits 0–7: the current operation mode ([`super::super::payloads::OperationMode`] value).
    pub const MODE_MASK: u32 = 0x0000_00FF;
    /// Bit 8: at least one device is in HIL mode.
    pub const HIL_ACTIVE: u32 = 1 << 8;
    /// Bit 9: the unit clock was set (`SetDateTime`) since power-up.
    pub const TIME_SET: u32 = 1 << 9;
    /// Bit 10: the star tracker has a valid solution.
    pub const ST_VALID: u32 = 1 << 10;
    /// Bit 11: the magnetorquers are suspended.
    pub const MTQ_SUSPENDED: u32 = 1 << 11;
    /// Bit 12: a mode's control loop is running (start time reached, stop time not).
    pub const CONTROL_ACTIVE: u32 = 1 << 12;
    /// Bit 13: a pointing mode was commanded but cannot engage: the star tracker has no valid
    /// solution yet (lost-in-space acquisition pending, or never succeeding).
    pub const WAITING_FOR_ST: u32 = 1 << 13;
}

/// Bits of [`StandardTm::control_status`] (ours): what the running mode's loop is doing.
pub mod control_status {
    /// Bit 0: the detumble (B-dot) loop is running.
    pub const DETUMBLE: u32 = 1 << 0;
    /// Bit 1: a pointing loop is engaged (estimator valid, wheels driven).
    pub const POINTING: u32 = 1 << 1;
    /// Bit 2: a pointing loop holds its target (converged).
    pub const HOLDING: u32 = 1 << 2;
    /// Bit 3: the torquers are dumping wheel momentum.
    pub const DUMPING: u32 = 1 << 3;
    /// Bit 4: a mode window is armed (start time in the future).
    pub const ARMED: u32 = 1 << 4;
}

/// Bits of [`StandardTm::control_error`] (ours): why a loop cannot run as commanded.
pub mod control_error {
    /// Bit 0: no valid star-tracker solution for a pointing mode (lost in space).
    pub const NO_ST_SOLUTION: u32 = 1 << 0;
    /// Bit 1: the magnetometer gives no valid field (detumble and dumping stop).
    pub const NO_MAG: u32 = 1 << 1;
    /// Bit 2: gyro 1 gives no valid rate (the estimator cannot propagate).
    pub const NO_GYRO: u32 = 1 << 2;
    /// Bit 3: a wheel refused its command (off, in reset or failed).
    pub const WHEEL_REFUSED: u32 = 1 << 3;
    /// Bit 4: a wheel is above 90 % of its momentum capacity.
    pub const WHEEL_SATURATED: u32 = 1 << 4;
}
