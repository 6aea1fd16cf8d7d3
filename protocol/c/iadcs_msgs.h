/* GENERATED from the iadcs-protocol crate's layout tables by protocol/tests/common/gen.rs.
 * Do not edit: run `IADCS_BLESS=1 cargo test -p iadcs-protocol` to regenerate. Byte layouts:
 * protocol/SPEC.md. */
#ifndef IADCS_MSGS_H
#define IADCS_MSGS_H

#include <stddef.h>
#include <stdint.h>

/* ---- command IDs (group << 8 | cmd) ---- */
#define IADCS_CMD_IDENTIFY 0xAA01u /* Identify the unit. */
#define IADCS_CMD_SOFTWARE_RESET 0xAA02u /* Software reset of the unit. */
#define IADCS_CMD_INTERFACE_RESET 0xAA03u /* Reset of the host interface. */
#define IADCS_CMD_SET_DATE_TIME 0xAA05u /* Set the unit clock. */
#define IADCS_CMD_GET_DATE_TIME 0xAA06u /* Read the unit clock. */
#define IADCS_CMD_POWER_CYCLE 0xAA07u /* Switch devices on or off. */
#define IADCS_CMD_GET_STANDARD_TM 0xAA31u /* Standard telemetry. */
#define IADCS_CMD_GET_EXTENDED_TM 0xAA32u /* Extended telemetry. */
#define IADCS_CMD_GET_POWER_STATUS 0xAA33u /* Power status. */
#define IADCS_CMD_GET_SENSOR_TM 0xAA35u /* Sensor telemetry. */
#define IADCS_CMD_GET_ACTUATOR_TM 0xAA36u /* Actuator telemetry. */
#define IADCS_CMD_GET_ATTITUDE_TM 0xAA37u /* Attitude telemetry. */
#define IADCS_CMD_GET_EXT_SENSOR_TM 0xAA38u /* Extended sensor telemetry (per-sensor time stamps). */
#define IADCS_CMD_GET_EXT_ACTUATOR_TM 0xAA39u /* Extended actuator telemetry. */
#define IADCS_CMD_GET_EXT_ATTITUDE_TM 0xAA3Au /* Extended attitude telemetry. */
#define IADCS_CMD_GET_MAGNETIC_TM 0xAA3Bu /* Magnetic telemetry. */
#define IADCS_CMD_CLEAR_ERROR_REGISTER 0xAA41u /* Clear the error register. */
#define IADCS_CMD_SET_MEMBER_UPDATE_INTERVAL 0xAA45u /* Set a member's update interval. */
#define IADCS_CMD_GET_MEMBER_UPDATE_INTERVAL 0xAA46u /* Read a member's update interval. */
#define IADCS_CMD_SET_HIL_STATUS 0xAA50u /* Set the HIL status register. */
#define IADCS_CMD_GET_HIL_STATUS 0xAA51u /* Read the HIL status register. */
#define IADCS_CMD_SUBSCRIBE 0xAA60u /* Subscribe to (or cancel) pushed telemetry. */
#define IADCS_CMD_UNSUBSCRIBE_ALL 0xAA61u /* Cancel every subscription. */
#define IADCS_CMD_HIL_SET_SUN_SENSORS 0xAA81u /* HIL: set all six sun sensors. */
#define IADCS_CMD_GET_SUN_SENSORS 0xAA82u /* Read all six sun sensors. */
#define IADCS_CMD_SET_SPEED_ALL_RWS 0xAA89u /* Set the speed of all wheels. */
#define IADCS_CMD_GET_SPEED_ALL_RWS 0xAA8Au /* Read the speed of all wheels. */
#define IADCS_CMD_SET_ACC_ALL_RWS 0xAA8Cu /* Set the acceleration of all wheels. */
#define IADCS_CMD_SET_SLEEP_ALL_RWS 0xAA8Du /* Put all wheels to sleep. */
#define IADCS_CMD_SET_DIPOLE_ALL_MTQS 0xAA90u /* Set the dipole of all magnetorquers. */
#define IADCS_CMD_GET_DIPOLE_ALL_MTQS 0xAA91u /* Read the dipole of all magnetorquers. */
#define IADCS_CMD_SUSPEND_ALL_MTQS 0xAA92u /* Suspend all magnetorquers. */
#define IADCS_CMD_RESUME_ALL_MTQS 0xAA93u /* Resume all magnetorquers. */
#define IADCS_CMD_SET_MTQ_RELAX_TIME 0xAA96u /* Set the magnetorquer relax time. */
#define IADCS_CMD_STOP_ALL_MTQS 0xAA97u /* Set all magnetorquer targets to zero. */
#define IADCS_CMD_SET_MTQ_XDIPOLE 0xA001u /* Set the dipole of MTQ X. */
#define IADCS_CMD_GET_MTQ_XDIPOLE 0xA002u /* Read the dipole of MTQ X. */
#define IADCS_CMD_SUSPEND_MTQ_X 0xA005u /* Suspend MTQ X. */
#define IADCS_CMD_RESUME_MTQ_X 0xA006u /* Resume MTQ X. */
#define IADCS_CMD_STOP_MTQ_X 0xA009u /* Stop MTQ X. */
#define IADCS_CMD_SET_MTQ_YDIPOLE 0xA101u /* Set the dipole of MTQ Y. */
#define IADCS_CMD_GET_MTQ_YDIPOLE 0xA102u /* Read the dipole of MTQ Y. */
#define IADCS_CMD_SUSPEND_MTQ_Y 0xA105u /* Suspend MTQ Y. */
#define IADCS_CMD_RESUME_MTQ_Y 0xA106u /* Resume MTQ Y. */
#define IADCS_CMD_STOP_MTQ_Y 0xA109u /* Stop MTQ Y. */
#define IADCS_CMD_SET_MTQ_ZDIPOLE 0xA201u /* Set the dipole of MTQ Z. */
#define IADCS_CMD_GET_MTQ_ZDIPOLE 0xA202u /* Read the dipole of MTQ Z. */
#define IADCS_CMD_SUSPEND_MTQ_Z 0xA205u /* Suspend MTQ Z. */
#define IADCS_CMD_RESUME_MTQ_Z 0xA206u /* Resume MTQ Z. */
#define IADCS_CMD_STOP_MTQ_Z 0xA209u /* Stop MTQ Z. */
#define IADCS_CMD_SET_RW_XSPEED 0xA301u /* Set the speed of RW X. */
#define IADCS_CMD_GET_RW_XSPEED 0xA302u /* Read the speed of RW X. */
#define IADCS_CMD_SET_RW_XACCEL 0xA303u /* Set the acceleration of RW X. */
#define IADCS_CMD_SET_RW_XSLEEP 0xA308u /* Put RW X to sleep. */
#define IADCS_CMD_GET_RW_XID 0xA320u /* Read the ID of RW X. */
#define IADCS_CMD_SET_RW_YSPEED 0xA401u /* Set the speed of RW Y. */
#define IADCS_CMD_GET_RW_YSPEED 0xA402u /* Read the speed of RW Y. */
#define IADCS_CMD_SET_RW_YACCEL 0xA403u /* Set the acceleration of RW Y. */
#define IADCS_CMD_SET_RW_YSLEEP 0xA408u /* Put RW Y to sleep. */
#define IADCS_CMD_GET_RW_YID 0xA420u /* Read the ID of RW Y. */
#define IADCS_CMD_SET_RW_ZSPEED 0xA501u /* Set the speed of RW Z. */
#define IADCS_CMD_GET_RW_ZSPEED 0xA502u /* Read the speed of RW Z. */
#define IADCS_CMD_SET_RW_ZACCEL 0xA503u /* Set the acceleration of RW Z. */
#define IADCS_CMD_SET_RW_ZSLEEP 0xA508u /* Put RW Z to sleep. */
#define IADCS_CMD_GET_RW_ZID 0xA520u /* Read the ID of RW Z. */
#define IADCS_CMD_HIL_SET_ST_QUATERNION 0xAB01u /* HIL: set the star tracker quaternion. */
#define IADCS_CMD_SET_ST_UPDATE_INTERVAL 0xAB10u /* Set the star tracker update interval. */
#define IADCS_CMD_HIL_SET_GYRO1_RATE 0xC001u /* HIL: set the gyro 1 rate. */
#define IADCS_CMD_GET_GYRO1_RATE 0xC002u /* Read gyro 1. */
#define IADCS_CMD_SET_GYRO1_UPDATE_INTERVAL 0xC010u /* Set the gyro 1 update interval. */
#define IADCS_CMD_HIL_SET_GYRO2_RATE 0xC101u /* HIL: set the gyro 2 rate. */
#define IADCS_CMD_GET_GYRO2_RATE 0xC102u /* Read gyro 2. */
#define IADCS_CMD_SET_GYRO2_UPDATE_INTERVAL 0xC110u /* Set the gyro 2 update interval. */
#define IADCS_CMD_HIL_SET_ACCEL 0xC301u /* HIL: set the accelerometer reading. */
#define IADCS_CMD_GET_ACCEL 0xC302u /* Read the accelerometer. */
#define IADCS_CMD_HIL_SET_MAG_FIELD 0xC601u /* HIL: set the magnetometer reading. */
#define IADCS_CMD_GET_MAG_FIELD 0xC602u /* Read the magnetometer. */
#define IADCS_CMD_SET_MAG_UPDATE_INTERVAL 0xC610u /* Set the magnetometer update interval. */
#define IADCS_CMD_SET_BDOT_GAIN 0x3182u /* Set the B-dot gain. */
#define IADCS_CMD_GET_BDOT_GAIN 0x3183u /* Read the B-dot gain. */
#define IADCS_CMD_MODE_IDLE 0x3601u /* Enter Idle mode. */
#define IADCS_CMD_MODE_SAFE 0x3602u /* Enter Safe mode. */
#define IADCS_CMD_MODE_MEASUREMENT 0x3603u /* Enter Measurement mode. */
#define IADCS_CMD_MODE_DETUMBLING 0x3604u /* Start/stop Detumbling (B-dot). */
#define IADCS_CMD_MODE_SUN_POINTING 0x3605u /* Start/stop Sun pointing. */
#define IADCS_CMD_GET_SUN_POINTING_STATUS 0x3606u /* Sun pointing status. */
#define IADCS_CMD_MODE_TARGET_POINTING 0x3609u /* Start/stop Target pointing (inertial target quaternion). */
#define IADCS_CMD_GET_TARGET_POINTING_STATUS 0x360Au /* Target pointing status. */
#define IADCS_CMD_MODE_NADIR_POINTING 0x360Bu /* Start/stop Nadir pointing. */

/* ---- enumerations (one byte on the wire) ---- */
/* PowerSwitch: Power switch value of `PowerCycle`. */
#define IADCS_POWER_SWITCH_ON 0x55u
#define IADCS_POWER_SWITCH_OFF 0xAAu
int iadcs_power_switch_valid(uint8_t v);

/* RwTargetMode: What a wheel's `target` is (actuator telemetry; ESA: "rpm, TBD, rpm/sec"). */
#define IADCS_RW_TARGET_MODE_SPEED 0x00u
#define IADCS_RW_TARGET_MODE_SLEEP 0x01u
#define IADCS_RW_TARGET_MODE_ACCELERATION 0x02u
int iadcs_rw_target_mode_valid(uint8_t v);

/* Member: Members whose update interval can be set (`SetMemberUpdateInterval`). */
#define IADCS_MEMBER_GYRO1 0x00u
#define IADCS_MEMBER_GYRO2 0x01u
#define IADCS_MEMBER_MAGNETOMETER 0x02u
#define IADCS_MEMBER_ACCELEROMETER 0x03u
#define IADCS_MEMBER_ST200 0x04u
#define IADCS_MEMBER_SUN_SENSOR 0x05u
#define IADCS_MEMBER_TEMPERATURE 0x06u
#define IADCS_MEMBER_POWER 0x07u
#define IADCS_MEMBER_RWS 0x08u
#define IADCS_MEMBER_MTQ_RELAX 0x09u
#define IADCS_MEMBER_ORBIT 0x0Au
#define IADCS_MEMBER_ACS 0x0Bu
#define IADCS_MEMBER_CONTROL 0x0Cu
#define IADCS_MEMBER_HL_MODE 0x0Du
int iadcs_member_valid(uint8_t v);

/* SleepMode: Wheel sleep modes. */
#define IADCS_SLEEP_MODE_COAST 0x00u
#define IADCS_SLEEP_MODE_PASSIVE_BRAKE 0x01u
int iadcs_sleep_mode_valid(uint8_t v);

/* StartStop: Start or stop a mode's control loop. */
#define IADCS_START_STOP_STOP 0x00u
#define IADCS_START_STOP_START 0x01u
int iadcs_start_stop_valid(uint8_t v);

/* SunActuator: Actuators of sun pointing (ESA: "only 0 = RW"). */
#define IADCS_SUN_ACTUATOR_RW 0x00u
int iadcs_sun_actuator_valid(uint8_t v);

/* PointingState: Where a pointing mode's control loop is (`TargetPointingStatus.state`; ours: the vendor's status layout is not public). */
#define IADCS_POINTING_STATE_OFF 0x00u
#define IADCS_POINTING_STATE_WAITING_FOR_STAR_TRACKER 0x01u
#define IADCS_POINTING_STATE_CONVERGING 0x02u
#define IADCS_POINTING_STATE_HOLDING 0x03u
int iadcs_pointing_state_valid(uint8_t v);

/* ErrorCode: Why a command failed (first byte of every error reply). */
#define IADCS_ERROR_CODE_UNKNOWN_COMMAND 0x01u
#define IADCS_ERROR_CODE_BAD_LENGTH 0x02u
#define IADCS_ERROR_CODE_OUT_OF_RANGE 0x03u
#define IADCS_ERROR_CODE_NOT_ALLOWED_IN_MODE 0x04u
#define IADCS_ERROR_CODE_BUSY 0x05u
#define IADCS_ERROR_CODE_DEVICE_FAILURE 0x06u
int iadcs_error_code_valid(uint8_t v);

/* OperationMode: Operation modes (the value is the mode command's second ID byte, group `0x36`). */
#define IADCS_OPERATION_MODE_IDLE 0x01u
#define IADCS_OPERATION_MODE_SAFE 0x02u
#define IADCS_OPERATION_MODE_MEASUREMENT 0x03u
#define IADCS_OPERATION_MODE_DETUMBLING 0x04u
#define IADCS_OPERATION_MODE_SUN_POINTING 0x05u
#define IADCS_OPERATION_MODE_TARGET_POINTING 0x09u
#define IADCS_OPERATION_MODE_NADIR_POINTING 0x0Bu
int iadcs_operation_mode_valid(uint8_t v);

/* ---- payload structs ---- */
/* Identification string (8 bytes, ASCII, e.g. `iADCS100`). */
#define IADCS_IDENTITY_SIZE 8u
typedef struct {
    uint8_t name[8]; /* ASCII characters. */
} iadcs_identity_t;
/* Writes IADCS_IDENTITY_SIZE bytes; returns that size. */
size_t iadcs_pack_identity(const iadcs_identity_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_identity(const uint8_t *in, size_t len, iadcs_identity_t *v);

/* Date and time of the unit clock (6 bytes). */
#define IADCS_DATE_TIME_SIZE 6u
typedef struct {
    uint32_t seconds; /* Whole seconds since 1970-01-01 00:00:00 UTC. [s] */
    uint16_t millis; /* Milliseconds. [ms] */
} iadcs_date_time_t;
/* Writes IADCS_DATE_TIME_SIZE bytes; returns that size. */
size_t iadcs_pack_date_time(const iadcs_date_time_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_date_time(const uint8_t *in, size_t len, iadcs_date_time_t *v);

/* Switch devices on or off (2 bytes). */
#define IADCS_POWER_CYCLE_SIZE 2u
typedef struct {
    uint8_t state; /* On (0x55) or off (0xAA). */
    uint8_t devices; /* Devices: bit 0 wheels, bit 1 star tracker, bit 2 sun sensors, bit 3 iADCS. */
} iadcs_power_cycle_t;
/* Writes IADCS_POWER_CYCLE_SIZE bytes; returns that size. */
size_t iadcs_pack_power_cycle(const iadcs_power_cycle_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_power_cycle(const uint8_t *in, size_t len, iadcs_power_cycle_t *v);

/* One supply rail in the power status (6 bytes). */
#define IADCS_POWER_RAIL_SIZE 6u
typedef struct {
    uint16_t current_ma; /* Current. [mA] */
    uint16_t power_mw; /* Power. [mW] */
    uint16_t voltage_mv; /* Voltage. [mV] */
} iadcs_power_rail_t;
/* Writes IADCS_POWER_RAIL_SIZE bytes; returns that size. */
size_t iadcs_pack_power_rail(const iadcs_power_rail_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_power_rail(const uint8_t *in, size_t len, iadcs_power_rail_t *v);

/* Sensor telemetry (74 bytes): the latest reading of every sensor (`AA 35`). */
#define IADCS_SENSOR_TM_SIZE 74u
typedef struct {
    float mag_ut[3]; /* Magnetic field, body frame. [uT] */
    float accel_mps2[3]; /* Accelerometer, body frame. [m/s2] */
    float gyro1_mdps[3]; /* Gyro 1 rate, body frame. [mdeg/s] */
    float gyro2_mdps[3]; /* Gyro 2 rate, body frame. [mdeg/s] */
    uint64_t st_time_s; /* Star tracker solution time, whole seconds since 1970-01-01 UTC (unit clock). [s] */
    uint16_t st_time_ms; /* Star tracker solution time, milliseconds part. [ms] */
    float st_q[4]; /* Star tracker attitude quaternion q_b_i, scalar first. */
} iadcs_sensor_tm_t;
/* Writes IADCS_SENSOR_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_sensor_tm(const iadcs_sensor_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_sensor_tm(const uint8_t *in, size_t len, iadcs_sensor_tm_t *v);

/* One reaction wheel in the actuator telemetry (5 bytes). */
#define IADCS_WHEEL_TM_SIZE 5u
typedef struct {
    int16_t speed_rpm; /* Measured speed. [rpm] */
    int16_t target; /* Last target: rpm in speed mode, rpm/s in acceleration mode. */
    uint8_t mode; /* What `target` is. */
} iadcs_wheel_tm_t;
/* Writes IADCS_WHEEL_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_wheel_tm(const iadcs_wheel_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_wheel_tm(const uint8_t *in, size_t len, iadcs_wheel_tm_t *v);

/* Attitude telemetry (28 bytes): the unit's attitude estimate (`AA 37`). */
#define IADCS_ATTITUDE_TM_SIZE 28u
typedef struct {
    float q[4]; /* Estimated attitude q_b_i, scalar first. */
    float omega_radps[3]; /* Estimated body rate. [rad/s] */
} iadcs_attitude_tm_t;
/* Writes IADCS_ATTITUDE_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_attitude_tm(const iadcs_attitude_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_attitude_tm(const uint8_t *in, size_t len, iadcs_attitude_tm_t *v);

/* Magnetic telemetry (32 bytes): measured and final (possibly emulated) field (`AA 3B`). */
#define IADCS_MAGNETIC_TM_SIZE 32u
typedef struct {
    float measured_ut[3]; /* Field measured by the magnetometer, body frame. [uT] */
    float final_ut[3]; /* Field the controllers use (emulated from the model when rotating too fast). [uT] */
    uint64_t time_ms; /* Sample time. [ms] */
} iadcs_magnetic_tm_t;
/* Writes IADCS_MAGNETIC_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_magnetic_tm(const iadcs_magnetic_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_magnetic_tm(const uint8_t *in, size_t len, iadcs_magnetic_tm_t *v);

/* Update interval of one member (9 bytes). */
#define IADCS_MEMBER_INTERVAL_SIZE 9u
typedef struct {
    uint8_t member; /* The member. */
    uint64_t interval_ms; /* Interval. [ms] */
} iadcs_member_interval_t;
/* Writes IADCS_MEMBER_INTERVAL_SIZE bytes; returns that size. */
size_t iadcs_pack_member_interval(const iadcs_member_interval_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_member_interval(const uint8_t *in, size_t len, iadcs_member_interval_t *v);

/* Select a member (1 byte). */
#define IADCS_MEMBER_SELECT_SIZE 1u
typedef struct {
    uint8_t member; /* The member. */
} iadcs_member_select_t;
/* Writes IADCS_MEMBER_SELECT_SIZE bytes; returns that size. */
size_t iadcs_pack_member_select(const iadcs_member_select_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_member_select(const uint8_t *in, size_t len, iadcs_member_select_t *v);

/* A 64-bit interval (8 bytes). */
#define IADCS_INTERVAL64_SIZE 8u
typedef struct {
    uint64_t interval_ms; /* Interval. [ms] */
} iadcs_interval64_t;
/* Writes IADCS_INTERVAL64_SIZE bytes; returns that size. */
size_t iadcs_pack_interval64(const iadcs_interval64_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_interval64(const uint8_t *in, size_t len, iadcs_interval64_t *v);

/* HIL status register (4 bytes; bits in [`hil`]). */
#define IADCS_HIL_STATUS_SIZE 4u
typedef struct {
    uint32_t mask; /* Device bits. */
} iadcs_hil_status_t;
/* Writes IADCS_HIL_STATUS_SIZE bytes; returns that size. */
size_t iadcs_pack_hil_status(const iadcs_hil_status_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_hil_status(const uint8_t *in, size_t len, iadcs_hil_status_t *v);

/* A two-byte command ID (group, command). */
#define IADCS_COMMAND_ID_SIZE 2u
typedef struct {
    uint8_t group; /* command group */
    uint8_t cmd; /* command within the group */
} iadcs_command_id_t;
/* Writes IADCS_COMMAND_ID_SIZE bytes; returns that size. */
size_t iadcs_pack_command_id(const iadcs_command_id_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_command_id(const uint8_t *in, size_t len, iadcs_command_id_t *v);

/* One sun sensor value (16 bytes). */
#define IADCS_SUN_SENSOR_VALUE_SIZE 16u
typedef struct {
    float vector[3]; /* Sun unit vector, body frame. */
    float intensity; /* Intensity, 0–1 (0: the Sun is not seen, the vector is then 0 or any). */
} iadcs_sun_sensor_value_t;
/* Writes IADCS_SUN_SENSOR_VALUE_SIZE bytes; returns that size. */
size_t iadcs_pack_sun_sensor_value(const iadcs_sun_sensor_value_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_sun_sensor_value(const uint8_t *in, size_t len, iadcs_sun_sensor_value_t *v);

/* Speeds of all wheels (6 bytes). */
#define IADCS_RW_SPEEDS_SIZE 6u
typedef struct {
    int16_t rpm[3]; /* X, Y, Z. [rpm] */
} iadcs_rw_speeds_t;
/* Writes IADCS_RW_SPEEDS_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_speeds(const iadcs_rw_speeds_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_speeds(const uint8_t *in, size_t len, iadcs_rw_speeds_t *v);

/* Accelerations of all wheels (6 bytes). */
#define IADCS_RW_ACCELS_SIZE 6u
typedef struct {
    int16_t rpmps[3]; /* X, Y, Z. [rpm/s] */
} iadcs_rw_accels_t;
/* Writes IADCS_RW_ACCELS_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_accels(const iadcs_rw_accels_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_accels(const uint8_t *in, size_t len, iadcs_rw_accels_t *v);

/* Sleep mode of one or all wheels (1 byte). */
#define IADCS_RW_SLEEP_SIZE 1u
typedef struct {
    uint8_t mode; /* Sleep mode. */
} iadcs_rw_sleep_t;
/* Writes IADCS_RW_SLEEP_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_sleep(const iadcs_rw_sleep_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_sleep(const uint8_t *in, size_t len, iadcs_rw_sleep_t *v);

/* Dipoles of all magnetorquers (6 bytes). */
#define IADCS_DIPOLES_SIZE 6u
typedef struct {
    int16_t ma_m2[3]; /* X, Y, Z. [mA.m2] */
} iadcs_dipoles_t;
/* Writes IADCS_DIPOLES_SIZE bytes; returns that size. */
size_t iadcs_pack_dipoles(const iadcs_dipoles_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_dipoles(const uint8_t *in, size_t len, iadcs_dipoles_t *v);

/* Magnetorquer relax time (2 bytes): the time an MTQ needs to build up or destroy its field; the magnetometer samples after the MTQs have been off this long. Negative: out of range. */
#define IADCS_RELAX_TIME_SIZE 2u
typedef struct {
    int16_t ms; /* Relax time. [ms] */
} iadcs_relax_time_t;
/* Writes IADCS_RELAX_TIME_SIZE bytes; returns that size. */
size_t iadcs_pack_relax_time(const iadcs_relax_time_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_relax_time(const uint8_t *in, size_t len, iadcs_relax_time_t *v);

/* Dipole of one magnetorquer (2 bytes). */
#define IADCS_DIPOLE_SIZE 2u
typedef struct {
    int16_t ma_m2; /* Dipole. [mA.m2] */
} iadcs_dipole_t;
/* Writes IADCS_DIPOLE_SIZE bytes; returns that size. */
size_t iadcs_pack_dipole(const iadcs_dipole_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_dipole(const uint8_t *in, size_t len, iadcs_dipole_t *v);

/* Speed of one wheel (2 bytes). */
#define IADCS_RW_SPEED_SIZE 2u
typedef struct {
    int16_t rpm; /* Speed. [rpm] */
} iadcs_rw_speed_t;
/* Writes IADCS_RW_SPEED_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_speed(const iadcs_rw_speed_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_speed(const uint8_t *in, size_t len, iadcs_rw_speed_t *v);

/* Acceleration of one wheel (2 bytes). */
#define IADCS_RW_ACCEL_SIZE 2u
typedef struct {
    int16_t rpmps; /* Acceleration. [rpm/s] */
} iadcs_rw_accel_t;
/* Writes IADCS_RW_ACCEL_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_accel(const iadcs_rw_accel_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_accel(const uint8_t *in, size_t len, iadcs_rw_accel_t *v);

/* Wheel identifier (4 bytes). */
#define IADCS_RW_ID_SIZE 4u
typedef struct {
    uint32_t id; /* Wheel ID. */
} iadcs_rw_id_t;
/* Writes IADCS_RW_ID_SIZE bytes; returns that size. */
size_t iadcs_pack_rw_id(const iadcs_rw_id_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_rw_id(const uint8_t *in, size_t len, iadcs_rw_id_t *v);

/* HIL: star tracker quaternion (16 bytes). */
#define IADCS_QUATERNION_SIZE 16u
typedef struct {
    float q[4]; /* q_b_i, scalar first. */
} iadcs_quaternion_t;
/* Writes IADCS_QUATERNION_SIZE bytes; returns that size. */
size_t iadcs_pack_quaternion(const iadcs_quaternion_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_quaternion(const uint8_t *in, size_t len, iadcs_quaternion_t *v);

/* HIL: gyro rate (12 bytes). */
#define IADCS_GYRO_RATE_SIZE 12u
typedef struct {
    float radps[3]; /* Rate, body frame. [rad/s] */
} iadcs_gyro_rate_t;
/* Writes IADCS_GYRO_RATE_SIZE bytes; returns that size. */
size_t iadcs_pack_gyro_rate(const iadcs_gyro_rate_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_gyro_rate(const uint8_t *in, size_t len, iadcs_gyro_rate_t *v);

/* Gyro reading with its time (20 bytes). */
#define IADCS_GYRO_RATE_TM_SIZE 20u
typedef struct {
    float radps[3]; /* Rate, body frame. [rad/s] */
    uint64_t time_ms; /* Sample time. [ms] */
} iadcs_gyro_rate_tm_t;
/* Writes IADCS_GYRO_RATE_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_gyro_rate_tm(const iadcs_gyro_rate_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_gyro_rate_tm(const uint8_t *in, size_t len, iadcs_gyro_rate_tm_t *v);

/* A 32-bit interval (4 bytes). */
#define IADCS_INTERVAL32_SIZE 4u
typedef struct {
    uint32_t interval_ms; /* Interval. [ms] */
} iadcs_interval32_t;
/* Writes IADCS_INTERVAL32_SIZE bytes; returns that size. */
size_t iadcs_pack_interval32(const iadcs_interval32_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_interval32(const uint8_t *in, size_t len, iadcs_interval32_t *v);

/* HIL or reading: acceleration (12 bytes). */
#define IADCS_ACCEL_SIZE 12u
typedef struct {
    float mps2[3]; /* Acceleration, body frame. [m/s2] */
} iadcs_accel_t;
/* Writes IADCS_ACCEL_SIZE bytes; returns that size. */
size_t iadcs_pack_accel(const iadcs_accel_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_accel(const uint8_t *in, size_t len, iadcs_accel_t *v);

/* HIL or reading: magnetic field (12 bytes). */
#define IADCS_MAG_FIELD_SIZE 12u
typedef struct {
    float tesla[3]; /* Field, body frame. [T] */
} iadcs_mag_field_t;
/* Writes IADCS_MAG_FIELD_SIZE bytes; returns that size. */
size_t iadcs_pack_mag_field(const iadcs_mag_field_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_mag_field(const uint8_t *in, size_t len, iadcs_mag_field_t *v);

/* B-dot controller gain (4 bytes). */
#define IADCS_BDOT_GAIN_SIZE 4u
typedef struct {
    float gain; /* Gain k in m = -k dB/dt. [A.m2.s/T] */
} iadcs_bdot_gain_t;
/* Writes IADCS_BDOT_GAIN_SIZE bytes; returns that size. */
size_t iadcs_pack_bdot_gain(const iadcs_bdot_gain_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_bdot_gain(const uint8_t *in, size_t len, iadcs_bdot_gain_t *v);

/* Start/stop a mode in a time window (17 bytes): Detumbling, Nadir pointing. */
#define IADCS_MODE_WINDOW_SIZE 17u
typedef struct {
    uint8_t start; /* Start or stop. */
    uint64_t start_ms; /* Start time (unit clock); 0 = now. [ms] */
    uint64_t stop_ms; /* Stop time (unit clock); 0 = never. [ms] */
} iadcs_mode_window_t;
/* Writes IADCS_MODE_WINDOW_SIZE bytes; returns that size. */
size_t iadcs_pack_mode_window(const iadcs_mode_window_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_mode_window(const uint8_t *in, size_t len, iadcs_mode_window_t *v);

/* Sun pointing parameters (30 bytes). */
#define IADCS_SUN_POINTING_SIZE 30u
typedef struct {
    uint8_t start; /* Start or stop. */
    uint64_t start_ms; /* Start time; 0 = now. [ms] */
    uint64_t stop_ms; /* Stop time; 0 = never. [ms] */
    uint8_t actuator; /* Actuators. */
    float target_sun_b[3]; /* Body axis to point at the Sun (unit vector). */
} iadcs_sun_pointing_t;
/* Writes IADCS_SUN_POINTING_SIZE bytes; returns that size. */
size_t iadcs_pack_sun_pointing(const iadcs_sun_pointing_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_sun_pointing(const uint8_t *in, size_t len, iadcs_sun_pointing_t *v);

/* Sun pointing status (25 bytes). */
#define IADCS_SUN_POINTING_STATUS_SIZE 25u
typedef struct {
    float sun_b[3]; /* Measured Sun vector, body frame. */
    uint8_t valid; /* Sun vector valid (0/1). */
    float actuator_rpm[3]; /* Actuator command, body frame (wheel speed). [rpm] */
} iadcs_sun_pointing_status_t;
/* Writes IADCS_SUN_POINTING_STATUS_SIZE bytes; returns that size. */
size_t iadcs_pack_sun_pointing_status(const iadcs_sun_pointing_status_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_sun_pointing_status(const uint8_t *in, size_t len, iadcs_sun_pointing_status_t *v);

/* Target pointing parameters (49 bytes): slew from `q_start_i` at `start_ms` to `q_stop_i` at `stop_ms` at constant rate; `q_start_i == q_stop_i` holds an inertial target attitude. */
#define IADCS_TARGET_POINTING_SIZE 49u
typedef struct {
    uint8_t start; /* Start or stop. */
    uint64_t start_ms; /* Start time; 0 = now. [ms] */
    uint64_t stop_ms; /* Stop time; 0 = never. [ms] */
    float q_start_i[4]; /* Target q_b_i at start, scalar first. */
    float q_stop_i[4]; /* Target q_b_i at stop, scalar first. */
} iadcs_target_pointing_t;
/* Writes IADCS_TARGET_POINTING_SIZE bytes; returns that size. */
size_t iadcs_pack_target_pointing(const iadcs_target_pointing_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_target_pointing(const uint8_t *in, size_t len, iadcs_target_pointing_t *v);

/* Target pointing status (61 bytes): ESA's four fields, then the loop's state and its own estimate of the boresight pointing error (ours). */
#define IADCS_TARGET_POINTING_STATUS_SIZE 61u
typedef struct {
    float omega_radps[3]; /* Body rate. [rad/s] */
    float q[4]; /* Attitude q_b_i. */
    float q_target[4]; /* Current target q_b_i. */
    float rw_rpm[3]; /* Wheel speeds. [rpm] */
    uint8_t state; /* The control loop's state. */
    float error_rad; /* The unit's estimate of the boresight's angle from the target (from its attitude estimate, not the truth); 0 while not engaged. [rad] */
} iadcs_target_pointing_status_t;
/* Writes IADCS_TARGET_POINTING_STATUS_SIZE bytes; returns that size. */
size_t iadcs_pack_target_pointing_status(const iadcs_target_pointing_status_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_target_pointing_status(const uint8_t *in, size_t len, iadcs_target_pointing_status_t *v);

/* Error reply: the payload of every `Error` message. Its command ID is that of the failed command (for `UnknownCommand`, the unknown ID as received). */
#define IADCS_ERROR_REPLY_SIZE 3u
typedef struct {
    uint8_t code; /* Why the command failed. */
    uint16_t detail; /* Code-specific detail: expected length (BadLength), field byte offset (OutOfRange), current mode (NotAllowedInMode), else 0. */
} iadcs_error_reply_t;
/* Writes IADCS_ERROR_REPLY_SIZE bytes; returns that size. */
size_t iadcs_pack_error_reply(const iadcs_error_reply_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_error_reply(const uint8_t *in, size_t len, iadcs_error_reply_t *v);

/* Power status (24 bytes): four rails (`AA 33`). */
#define IADCS_POWER_STATUS_SIZE 24u
typedef struct {
    iadcs_power_rail_t mtq; /* Magnetorquer rail. */
    iadcs_power_rail_t st200; /* Star tracker rail. */
    iadcs_power_rail_t adcs_3v3; /* iADCS 3.3 V rail. */
    iadcs_power_rail_t rw; /* Reaction wheel rail. */
} iadcs_power_status_t;
/* Writes IADCS_POWER_STATUS_SIZE bytes; returns that size. */
size_t iadcs_pack_power_status(const iadcs_power_status_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_power_status(const uint8_t *in, size_t len, iadcs_power_status_t *v);

/* Actuator telemetry (21 bytes): wheels X, Y, Z and magnetorquer targets (`AA 36`). */
#define IADCS_ACTUATOR_TM_SIZE 21u
typedef struct {
    iadcs_wheel_tm_t wheels[3]; /* Reaction wheels X, Y, Z. */
    int16_t mtq_target_ma_m2[3]; /* Magnetorquer dipole targets X, Y, Z. [mA.m2] */
} iadcs_actuator_tm_t;
/* Writes IADCS_ACTUATOR_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_actuator_tm(const iadcs_actuator_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_actuator_tm(const uint8_t *in, size_t len, iadcs_actuator_tm_t *v);

/* Extended sensor telemetry (154 bytes): sensor telemetry + per-sensor time stamps (`AA 38`). */
#define IADCS_EXT_SENSOR_TM_SIZE 154u
typedef struct {
    iadcs_sensor_tm_t sensor; /* Sensor telemetry. */
    uint64_t mag_ms; /* Magnetometer sample time (unit clock, ms since 1970). [ms] */
    uint64_t accel_ms; /* Accelerometer sample time. [ms] */
    uint64_t gyro1_ms; /* Gyro 1 sample time. [ms] */
    uint64_t gyro2_ms; /* Gyro 2 sample time. [ms] */
    uint64_t sun_ms[6]; /* Sun sensors 1–6 sample times. [ms] */
} iadcs_ext_sensor_tm_t;
/* Writes IADCS_EXT_SENSOR_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_ext_sensor_tm(const iadcs_ext_sensor_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_ext_sensor_tm(const uint8_t *in, size_t len, iadcs_ext_sensor_tm_t *v);

/* Extended attitude telemetry (36 bytes): attitude telemetry + star tracker time (`AA 3A`). */
#define IADCS_EXT_ATTITUDE_TM_SIZE 36u
typedef struct {
    iadcs_attitude_tm_t attitude; /* Attitude telemetry. */
    uint64_t st_ms; /* Star tracker solution time. [ms] */
} iadcs_ext_attitude_tm_t;
/* Writes IADCS_EXT_ATTITUDE_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_ext_attitude_tm(const iadcs_ext_attitude_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_ext_attitude_tm(const uint8_t *in, size_t len, iadcs_ext_attitude_tm_t *v);

/* Subscribe to a telemetry frame (6 bytes): the unit pushes the response of `telemetry` as a `Telemetry` message every `interval_ms` of simulation time; 0 cancels that subscription. The push period is not the sample period of the values (each member's update interval): a push carries the latest samples with their own time stamps. */
#define IADCS_SUBSCRIPTION_SIZE 6u
typedef struct {
    iadcs_command_id_t telemetry; /* A Get… command with return data and no request parameters (not `GetMemberUpdateInterval`). */
    uint32_t interval_ms; /* Push period; 0 = stop, else 1–3600000. [ms] */
} iadcs_subscription_t;
/* Writes IADCS_SUBSCRIPTION_SIZE bytes; returns that size. */
size_t iadcs_pack_subscription(const iadcs_subscription_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_subscription(const uint8_t *in, size_t len, iadcs_subscription_t *v);

/* HIL or reading: all six sun sensors (96 bytes). */
#define IADCS_SUN_SENSORS_SIZE 96u
typedef struct {
    iadcs_sun_sensor_value_t sensors[6]; /* Sensors 1–6. */
} iadcs_sun_sensors_t;
/* Writes IADCS_SUN_SENSORS_SIZE bytes; returns that size. */
size_t iadcs_pack_sun_sensors(const iadcs_sun_sensors_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_sun_sensors(const uint8_t *in, size_t len, iadcs_sun_sensors_t *v);

/* Standard telemetry (60 bytes): registers, unit time, temperatures, power (`AA 31`). */
#define IADCS_STANDARD_TM_SIZE 60u
typedef struct {
    uint32_t status; /* Status register (bits in `status::`). */
    uint32_t error; /* Error register (device bits as the HIL mask). */
    uint32_t control_status; /* Control status register. */
    uint32_t control_error; /* Control error register. */
    uint32_t livelihood; /* Livelihood register: one bit per device that answered in the last cycle (HIL mask bits). */
    uint32_t epoch_s; /* Unit time, whole seconds since 1970-01-01 UTC. [s] */
    uint16_t epoch_ms; /* Unit time, milliseconds part. [ms] */
    int8_t temp_gyro1_c; /* Gyro 1 temperature. [degC] */
    int8_t temp_gyro2_c; /* Gyro 2 temperature. [degC] */
    int8_t temp_mtq_x_c; /* Magnetorquer X temperature. [degC] */
    int8_t temp_mtq_y_c; /* Magnetorquer Y temperature. [degC] */
    int8_t temp_mtq_z_c; /* Magnetorquer Z temperature. [degC] */
    int8_t temp_cpu_c; /* Control processor temperature. [degC] */
    int8_t temp_rw_x_c; /* Reaction wheel X temperature. [degC] */
    int8_t temp_rw_y_c; /* Reaction wheel Y temperature. [degC] */
    int8_t temp_rw_z_c; /* Reaction wheel Z temperature. [degC] */
    int8_t temp_st200_c; /* Star tracker temperature. [degC] */
    iadcs_power_status_t power; /* Power status. */
} iadcs_standard_tm_t;
/* Writes IADCS_STANDARD_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_standard_tm(const iadcs_standard_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_standard_tm(const uint8_t *in, size_t len, iadcs_standard_tm_t *v);

/* Extended actuator telemetry (53 bytes): actuator telemetry + time stamps (`AA 39`). */
#define IADCS_EXT_ACTUATOR_TM_SIZE 53u
typedef struct {
    iadcs_actuator_tm_t actuator; /* Actuator telemetry. */
    uint64_t rw_ms; /* Wheel speed measurement time. [ms] */
    uint64_t mtq_ms[3]; /* Magnetorquer X, Y, Z target times. [ms] */
} iadcs_ext_actuator_tm_t;
/* Writes IADCS_EXT_ACTUATOR_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_ext_actuator_tm(const iadcs_ext_actuator_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_ext_actuator_tm(const uint8_t *in, size_t len, iadcs_ext_actuator_tm_t *v);

/* Extended telemetry (183 bytes): standard + sensor + actuator + attitude (`AA 32`). */
#define IADCS_EXTENDED_TM_SIZE 183u
typedef struct {
    iadcs_standard_tm_t standard; /* Standard telemetry. */
    iadcs_sensor_tm_t sensor; /* Sensor telemetry. */
    iadcs_actuator_tm_t actuator; /* Actuator telemetry. */
    iadcs_attitude_tm_t attitude; /* Attitude telemetry. */
} iadcs_extended_tm_t;
/* Writes IADCS_EXTENDED_TM_SIZE bytes; returns that size. */
size_t iadcs_pack_extended_tm(const iadcs_extended_tm_t *v, uint8_t *out);
/* IADCS_OK, IADCS_E_LENGTH (len != size) or IADCS_E_RANGE (enum value, NaN/inf). */
int iadcs_unpack_extended_tm(const uint8_t *in, size_t len, iadcs_extended_tm_t *v);

/* ---- the command table ---- */
typedef struct {
    uint16_t id;
    const char *name;
    uint16_t request_size;  /* payload of a Request */
    uint16_t response_size; /* payload of a Response or Telemetry (0 = acknowledgement) */
} iadcs_op_t;

extern const iadcs_op_t iadcs_ops[];
extern const size_t iadcs_ops_count;
/* The entry of a command ID, or NULL. */
const iadcs_op_t *iadcs_find_op(uint16_t id);
/* Fixed payload size of a message (kind, id): >= 0, or IADCS_E_UNKNOWN. Errors may carry any
 * ID; telemetry exists only for commands with return data. */
int iadcs_payload_size(uint8_t kind, uint16_t id);

#endif /* IADCS_MSGS_H */
