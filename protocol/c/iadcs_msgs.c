/* GENERATED from the iadcs-protocol crate's layout tables by protocol/tests/common/gen.rs.
 * Do not edit: run `IADCS_BLESS=1 cargo test -p iadcs-protocol` to regenerate. Byte layouts:
 * protocol/SPEC.md. */
#include "iadcs.h"

int iadcs_power_switch_valid(uint8_t v) {
    switch (v) {
    case 0x55u:
    case 0xAAu:
        return 1;
    default:
        return 0;
    }
}

int iadcs_rw_target_mode_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
    case 0x01u:
    case 0x02u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_member_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
    case 0x01u:
    case 0x02u:
    case 0x03u:
    case 0x04u:
    case 0x05u:
    case 0x06u:
    case 0x07u:
    case 0x08u:
    case 0x09u:
    case 0x0Au:
    case 0x0Bu:
    case 0x0Cu:
    case 0x0Du:
        return 1;
    default:
        return 0;
    }
}

int iadcs_sleep_mode_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
    case 0x01u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_start_stop_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
    case 0x01u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_sun_actuator_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_pointing_state_valid(uint8_t v) {
    switch (v) {
    case 0x00u:
    case 0x01u:
    case 0x02u:
    case 0x03u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_error_code_valid(uint8_t v) {
    switch (v) {
    case 0x01u:
    case 0x02u:
    case 0x03u:
    case 0x04u:
    case 0x05u:
    case 0x06u:
        return 1;
    default:
        return 0;
    }
}

int iadcs_operation_mode_valid(uint8_t v) {
    switch (v) {
    case 0x01u:
    case 0x02u:
    case 0x03u:
    case 0x04u:
    case 0x05u:
    case 0x09u:
    case 0x0Bu:
        return 1;
    default:
        return 0;
    }
}

size_t iadcs_pack_identity(const iadcs_identity_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->name[0]);
    iadcs_put_u8(out + 1, v->name[1]);
    iadcs_put_u8(out + 2, v->name[2]);
    iadcs_put_u8(out + 3, v->name[3]);
    iadcs_put_u8(out + 4, v->name[4]);
    iadcs_put_u8(out + 5, v->name[5]);
    iadcs_put_u8(out + 6, v->name[6]);
    iadcs_put_u8(out + 7, v->name[7]);
    return IADCS_IDENTITY_SIZE;
}

int iadcs_unpack_identity(const uint8_t *in, size_t len, iadcs_identity_t *v) {
    if (len != IADCS_IDENTITY_SIZE) return IADCS_E_LENGTH;
    v->name[0] = iadcs_get_u8(in + 0);
    v->name[1] = iadcs_get_u8(in + 1);
    v->name[2] = iadcs_get_u8(in + 2);
    v->name[3] = iadcs_get_u8(in + 3);
    v->name[4] = iadcs_get_u8(in + 4);
    v->name[5] = iadcs_get_u8(in + 5);
    v->name[6] = iadcs_get_u8(in + 6);
    v->name[7] = iadcs_get_u8(in + 7);
    return IADCS_OK;
}

size_t iadcs_pack_date_time(const iadcs_date_time_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->seconds);
    iadcs_put_u16(out + 4, v->millis);
    return IADCS_DATE_TIME_SIZE;
}

int iadcs_unpack_date_time(const uint8_t *in, size_t len, iadcs_date_time_t *v) {
    if (len != IADCS_DATE_TIME_SIZE) return IADCS_E_LENGTH;
    v->seconds = iadcs_get_u32(in + 0);
    v->millis = iadcs_get_u16(in + 4);
    return IADCS_OK;
}

size_t iadcs_pack_power_cycle(const iadcs_power_cycle_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->state);
    iadcs_put_u8(out + 1, v->devices);
    return IADCS_POWER_CYCLE_SIZE;
}

int iadcs_unpack_power_cycle(const uint8_t *in, size_t len, iadcs_power_cycle_t *v) {
    if (len != IADCS_POWER_CYCLE_SIZE) return IADCS_E_LENGTH;
    v->state = iadcs_get_u8(in + 0);
    if (!iadcs_power_switch_valid(v->state)) return IADCS_E_RANGE;
    v->devices = iadcs_get_u8(in + 1);
    return IADCS_OK;
}

size_t iadcs_pack_power_rail(const iadcs_power_rail_t *v, uint8_t *out) {
    iadcs_put_u16(out + 0, v->current_ma);
    iadcs_put_u16(out + 2, v->power_mw);
    iadcs_put_u16(out + 4, v->voltage_mv);
    return IADCS_POWER_RAIL_SIZE;
}

int iadcs_unpack_power_rail(const uint8_t *in, size_t len, iadcs_power_rail_t *v) {
    if (len != IADCS_POWER_RAIL_SIZE) return IADCS_E_LENGTH;
    v->current_ma = iadcs_get_u16(in + 0);
    v->power_mw = iadcs_get_u16(in + 2);
    v->voltage_mv = iadcs_get_u16(in + 4);
    return IADCS_OK;
}

size_t iadcs_pack_sensor_tm(const iadcs_sensor_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->mag_ut[0]);
    iadcs_put_f32(out + 4, v->mag_ut[1]);
    iadcs_put_f32(out + 8, v->mag_ut[2]);
    iadcs_put_f32(out + 12, v->accel_mps2[0]);
    iadcs_put_f32(out + 16, v->accel_mps2[1]);
    iadcs_put_f32(out + 20, v->accel_mps2[2]);
    iadcs_put_f32(out + 24, v->gyro1_mdps[0]);
    iadcs_put_f32(out + 28, v->gyro1_mdps[1]);
    iadcs_put_f32(out + 32, v->gyro1_mdps[2]);
    iadcs_put_f32(out + 36, v->gyro2_mdps[0]);
    iadcs_put_f32(out + 40, v->gyro2_mdps[1]);
    iadcs_put_f32(out + 44, v->gyro2_mdps[2]);
    iadcs_put_u64(out + 48, v->st_time_s);
    iadcs_put_u16(out + 56, v->st_time_ms);
    iadcs_put_f32(out + 58, v->st_q[0]);
    iadcs_put_f32(out + 62, v->st_q[1]);
    iadcs_put_f32(out + 66, v->st_q[2]);
    iadcs_put_f32(out + 70, v->st_q[3]);
    return IADCS_SENSOR_TM_SIZE;
}

int iadcs_unpack_sensor_tm(const uint8_t *in, size_t len, iadcs_sensor_tm_t *v) {
    if (len != IADCS_SENSOR_TM_SIZE) return IADCS_E_LENGTH;
    v->mag_ut[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->mag_ut[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->mag_ut[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->accel_mps2[0] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->accel_mps2[1] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->accel_mps2[2] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->gyro1_mdps[0] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    v->gyro1_mdps[1] = iadcs_get_f32(in + 28);
    if (!iadcs_f32_finite(in + 28)) return IADCS_E_RANGE;
    v->gyro1_mdps[2] = iadcs_get_f32(in + 32);
    if (!iadcs_f32_finite(in + 32)) return IADCS_E_RANGE;
    v->gyro2_mdps[0] = iadcs_get_f32(in + 36);
    if (!iadcs_f32_finite(in + 36)) return IADCS_E_RANGE;
    v->gyro2_mdps[1] = iadcs_get_f32(in + 40);
    if (!iadcs_f32_finite(in + 40)) return IADCS_E_RANGE;
    v->gyro2_mdps[2] = iadcs_get_f32(in + 44);
    if (!iadcs_f32_finite(in + 44)) return IADCS_E_RANGE;
    v->st_time_s = iadcs_get_u64(in + 48);
    v->st_time_ms = iadcs_get_u16(in + 56);
    v->st_q[0] = iadcs_get_f32(in + 58);
    if (!iadcs_f32_finite(in + 58)) return IADCS_E_RANGE;
    v->st_q[1] = iadcs_get_f32(in + 62);
    if (!iadcs_f32_finite(in + 62)) return IADCS_E_RANGE;
    v->st_q[2] = iadcs_get_f32(in + 66);
    if (!iadcs_f32_finite(in + 66)) return IADCS_E_RANGE;
    v->st_q[3] = iadcs_get_f32(in + 70);
    if (!iadcs_f32_finite(in + 70)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_wheel_tm(const iadcs_wheel_tm_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->speed_rpm);
    iadcs_put_i16(out + 2, v->target);
    iadcs_put_u8(out + 4, v->mode);
    return IADCS_WHEEL_TM_SIZE;
}

int iadcs_unpack_wheel_tm(const uint8_t *in, size_t len, iadcs_wheel_tm_t *v) {
    if (len != IADCS_WHEEL_TM_SIZE) return IADCS_E_LENGTH;
    v->speed_rpm = iadcs_get_i16(in + 0);
    v->target = iadcs_get_i16(in + 2);
    v->mode = iadcs_get_u8(in + 4);
    if (!iadcs_rw_target_mode_valid(v->mode)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_attitude_tm(const iadcs_attitude_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->q[0]);
    iadcs_put_f32(out + 4, v->q[1]);
    iadcs_put_f32(out + 8, v->q[2]);
    iadcs_put_f32(out + 12, v->q[3]);
    iadcs_put_f32(out + 16, v->omega_radps[0]);
    iadcs_put_f32(out + 20, v->omega_radps[1]);
    iadcs_put_f32(out + 24, v->omega_radps[2]);
    return IADCS_ATTITUDE_TM_SIZE;
}

int iadcs_unpack_attitude_tm(const uint8_t *in, size_t len, iadcs_attitude_tm_t *v) {
    if (len != IADCS_ATTITUDE_TM_SIZE) return IADCS_E_LENGTH;
    v->q[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->q[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->q[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->q[3] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->omega_radps[0] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->omega_radps[1] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->omega_radps[2] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_magnetic_tm(const iadcs_magnetic_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->measured_ut[0]);
    iadcs_put_f32(out + 4, v->measured_ut[1]);
    iadcs_put_f32(out + 8, v->measured_ut[2]);
    iadcs_put_f32(out + 12, v->final_ut[0]);
    iadcs_put_f32(out + 16, v->final_ut[1]);
    iadcs_put_f32(out + 20, v->final_ut[2]);
    iadcs_put_u64(out + 24, v->time_ms);
    return IADCS_MAGNETIC_TM_SIZE;
}

int iadcs_unpack_magnetic_tm(const uint8_t *in, size_t len, iadcs_magnetic_tm_t *v) {
    if (len != IADCS_MAGNETIC_TM_SIZE) return IADCS_E_LENGTH;
    v->measured_ut[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->measured_ut[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->measured_ut[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->final_ut[0] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->final_ut[1] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->final_ut[2] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->time_ms = iadcs_get_u64(in + 24);
    return IADCS_OK;
}

size_t iadcs_pack_member_interval(const iadcs_member_interval_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->member);
    iadcs_put_u64(out + 1, v->interval_ms);
    return IADCS_MEMBER_INTERVAL_SIZE;
}

int iadcs_unpack_member_interval(const uint8_t *in, size_t len, iadcs_member_interval_t *v) {
    if (len != IADCS_MEMBER_INTERVAL_SIZE) return IADCS_E_LENGTH;
    v->member = iadcs_get_u8(in + 0);
    if (!iadcs_member_valid(v->member)) return IADCS_E_RANGE;
    v->interval_ms = iadcs_get_u64(in + 1);
    return IADCS_OK;
}

size_t iadcs_pack_member_select(const iadcs_member_select_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->member);
    return IADCS_MEMBER_SELECT_SIZE;
}

int iadcs_unpack_member_select(const uint8_t *in, size_t len, iadcs_member_select_t *v) {
    if (len != IADCS_MEMBER_SELECT_SIZE) return IADCS_E_LENGTH;
    v->member = iadcs_get_u8(in + 0);
    if (!iadcs_member_valid(v->member)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_interval64(const iadcs_interval64_t *v, uint8_t *out) {
    iadcs_put_u64(out + 0, v->interval_ms);
    return IADCS_INTERVAL64_SIZE;
}

int iadcs_unpack_interval64(const uint8_t *in, size_t len, iadcs_interval64_t *v) {
    if (len != IADCS_INTERVAL64_SIZE) return IADCS_E_LENGTH;
    v->interval_ms = iadcs_get_u64(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_hil_status(const iadcs_hil_status_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->mask);
    return IADCS_HIL_STATUS_SIZE;
}

int iadcs_unpack_hil_status(const uint8_t *in, size_t len, iadcs_hil_status_t *v) {
    if (len != IADCS_HIL_STATUS_SIZE) return IADCS_E_LENGTH;
    v->mask = iadcs_get_u32(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_command_id(const iadcs_command_id_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->group);
    iadcs_put_u8(out + 1, v->cmd);
    return IADCS_COMMAND_ID_SIZE;
}

int iadcs_unpack_command_id(const uint8_t *in, size_t len, iadcs_command_id_t *v) {
    if (len != IADCS_COMMAND_ID_SIZE) return IADCS_E_LENGTH;
    v->group = iadcs_get_u8(in + 0);
    v->cmd = iadcs_get_u8(in + 1);
    return IADCS_OK;
}

size_t iadcs_pack_sun_sensor_value(const iadcs_sun_sensor_value_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->vector[0]);
    iadcs_put_f32(out + 4, v->vector[1]);
    iadcs_put_f32(out + 8, v->vector[2]);
    iadcs_put_f32(out + 12, v->intensity);
    return IADCS_SUN_SENSOR_VALUE_SIZE;
}

int iadcs_unpack_sun_sensor_value(const uint8_t *in, size_t len, iadcs_sun_sensor_value_t *v) {
    if (len != IADCS_SUN_SENSOR_VALUE_SIZE) return IADCS_E_LENGTH;
    v->vector[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->vector[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->vector[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->intensity = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_rw_speeds(const iadcs_rw_speeds_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->rpm[0]);
    iadcs_put_i16(out + 2, v->rpm[1]);
    iadcs_put_i16(out + 4, v->rpm[2]);
    return IADCS_RW_SPEEDS_SIZE;
}

int iadcs_unpack_rw_speeds(const uint8_t *in, size_t len, iadcs_rw_speeds_t *v) {
    if (len != IADCS_RW_SPEEDS_SIZE) return IADCS_E_LENGTH;
    v->rpm[0] = iadcs_get_i16(in + 0);
    v->rpm[1] = iadcs_get_i16(in + 2);
    v->rpm[2] = iadcs_get_i16(in + 4);
    return IADCS_OK;
}

size_t iadcs_pack_rw_accels(const iadcs_rw_accels_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->rpmps[0]);
    iadcs_put_i16(out + 2, v->rpmps[1]);
    iadcs_put_i16(out + 4, v->rpmps[2]);
    return IADCS_RW_ACCELS_SIZE;
}

int iadcs_unpack_rw_accels(const uint8_t *in, size_t len, iadcs_rw_accels_t *v) {
    if (len != IADCS_RW_ACCELS_SIZE) return IADCS_E_LENGTH;
    v->rpmps[0] = iadcs_get_i16(in + 0);
    v->rpmps[1] = iadcs_get_i16(in + 2);
    v->rpmps[2] = iadcs_get_i16(in + 4);
    return IADCS_OK;
}

size_t iadcs_pack_rw_sleep(const iadcs_rw_sleep_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->mode);
    return IADCS_RW_SLEEP_SIZE;
}

int iadcs_unpack_rw_sleep(const uint8_t *in, size_t len, iadcs_rw_sleep_t *v) {
    if (len != IADCS_RW_SLEEP_SIZE) return IADCS_E_LENGTH;
    v->mode = iadcs_get_u8(in + 0);
    if (!iadcs_sleep_mode_valid(v->mode)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_dipoles(const iadcs_dipoles_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->ma_m2[0]);
    iadcs_put_i16(out + 2, v->ma_m2[1]);
    iadcs_put_i16(out + 4, v->ma_m2[2]);
    return IADCS_DIPOLES_SIZE;
}

int iadcs_unpack_dipoles(const uint8_t *in, size_t len, iadcs_dipoles_t *v) {
    if (len != IADCS_DIPOLES_SIZE) return IADCS_E_LENGTH;
    v->ma_m2[0] = iadcs_get_i16(in + 0);
    v->ma_m2[1] = iadcs_get_i16(in + 2);
    v->ma_m2[2] = iadcs_get_i16(in + 4);
    return IADCS_OK;
}

size_t iadcs_pack_relax_time(const iadcs_relax_time_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->ms);
    return IADCS_RELAX_TIME_SIZE;
}

int iadcs_unpack_relax_time(const uint8_t *in, size_t len, iadcs_relax_time_t *v) {
    if (len != IADCS_RELAX_TIME_SIZE) return IADCS_E_LENGTH;
    v->ms = iadcs_get_i16(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_dipole(const iadcs_dipole_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->ma_m2);
    return IADCS_DIPOLE_SIZE;
}

int iadcs_unpack_dipole(const uint8_t *in, size_t len, iadcs_dipole_t *v) {
    if (len != IADCS_DIPOLE_SIZE) return IADCS_E_LENGTH;
    v->ma_m2 = iadcs_get_i16(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_rw_speed(const iadcs_rw_speed_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->rpm);
    return IADCS_RW_SPEED_SIZE;
}

int iadcs_unpack_rw_speed(const uint8_t *in, size_t len, iadcs_rw_speed_t *v) {
    if (len != IADCS_RW_SPEED_SIZE) return IADCS_E_LENGTH;
    v->rpm = iadcs_get_i16(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_rw_accel(const iadcs_rw_accel_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->rpmps);
    return IADCS_RW_ACCEL_SIZE;
}

int iadcs_unpack_rw_accel(const uint8_t *in, size_t len, iadcs_rw_accel_t *v) {
    if (len != IADCS_RW_ACCEL_SIZE) return IADCS_E_LENGTH;
    v->rpmps = iadcs_get_i16(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_rw_id(const iadcs_rw_id_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->id);
    return IADCS_RW_ID_SIZE;
}

int iadcs_unpack_rw_id(const uint8_t *in, size_t len, iadcs_rw_id_t *v) {
    if (len != IADCS_RW_ID_SIZE) return IADCS_E_LENGTH;
    v->id = iadcs_get_u32(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_quaternion(const iadcs_quaternion_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->q[0]);
    iadcs_put_f32(out + 4, v->q[1]);
    iadcs_put_f32(out + 8, v->q[2]);
    iadcs_put_f32(out + 12, v->q[3]);
    return IADCS_QUATERNION_SIZE;
}

int iadcs_unpack_quaternion(const uint8_t *in, size_t len, iadcs_quaternion_t *v) {
    if (len != IADCS_QUATERNION_SIZE) return IADCS_E_LENGTH;
    v->q[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->q[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->q[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->q[3] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_gyro_rate(const iadcs_gyro_rate_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->radps[0]);
    iadcs_put_f32(out + 4, v->radps[1]);
    iadcs_put_f32(out + 8, v->radps[2]);
    return IADCS_GYRO_RATE_SIZE;
}

int iadcs_unpack_gyro_rate(const uint8_t *in, size_t len, iadcs_gyro_rate_t *v) {
    if (len != IADCS_GYRO_RATE_SIZE) return IADCS_E_LENGTH;
    v->radps[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->radps[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->radps[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_gyro_rate_tm(const iadcs_gyro_rate_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->radps[0]);
    iadcs_put_f32(out + 4, v->radps[1]);
    iadcs_put_f32(out + 8, v->radps[2]);
    iadcs_put_u64(out + 12, v->time_ms);
    return IADCS_GYRO_RATE_TM_SIZE;
}

int iadcs_unpack_gyro_rate_tm(const uint8_t *in, size_t len, iadcs_gyro_rate_tm_t *v) {
    if (len != IADCS_GYRO_RATE_TM_SIZE) return IADCS_E_LENGTH;
    v->radps[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->radps[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->radps[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->time_ms = iadcs_get_u64(in + 12);
    return IADCS_OK;
}

size_t iadcs_pack_interval32(const iadcs_interval32_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->interval_ms);
    return IADCS_INTERVAL32_SIZE;
}

int iadcs_unpack_interval32(const uint8_t *in, size_t len, iadcs_interval32_t *v) {
    if (len != IADCS_INTERVAL32_SIZE) return IADCS_E_LENGTH;
    v->interval_ms = iadcs_get_u32(in + 0);
    return IADCS_OK;
}

size_t iadcs_pack_accel(const iadcs_accel_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->mps2[0]);
    iadcs_put_f32(out + 4, v->mps2[1]);
    iadcs_put_f32(out + 8, v->mps2[2]);
    return IADCS_ACCEL_SIZE;
}

int iadcs_unpack_accel(const uint8_t *in, size_t len, iadcs_accel_t *v) {
    if (len != IADCS_ACCEL_SIZE) return IADCS_E_LENGTH;
    v->mps2[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->mps2[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->mps2[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_mag_field(const iadcs_mag_field_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->tesla[0]);
    iadcs_put_f32(out + 4, v->tesla[1]);
    iadcs_put_f32(out + 8, v->tesla[2]);
    return IADCS_MAG_FIELD_SIZE;
}

int iadcs_unpack_mag_field(const uint8_t *in, size_t len, iadcs_mag_field_t *v) {
    if (len != IADCS_MAG_FIELD_SIZE) return IADCS_E_LENGTH;
    v->tesla[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->tesla[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->tesla[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_bdot_gain(const iadcs_bdot_gain_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->gain);
    return IADCS_BDOT_GAIN_SIZE;
}

int iadcs_unpack_bdot_gain(const uint8_t *in, size_t len, iadcs_bdot_gain_t *v) {
    if (len != IADCS_BDOT_GAIN_SIZE) return IADCS_E_LENGTH;
    v->gain = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_mode_window(const iadcs_mode_window_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->start);
    iadcs_put_u64(out + 1, v->start_ms);
    iadcs_put_u64(out + 9, v->stop_ms);
    return IADCS_MODE_WINDOW_SIZE;
}

int iadcs_unpack_mode_window(const uint8_t *in, size_t len, iadcs_mode_window_t *v) {
    if (len != IADCS_MODE_WINDOW_SIZE) return IADCS_E_LENGTH;
    v->start = iadcs_get_u8(in + 0);
    if (!iadcs_start_stop_valid(v->start)) return IADCS_E_RANGE;
    v->start_ms = iadcs_get_u64(in + 1);
    v->stop_ms = iadcs_get_u64(in + 9);
    return IADCS_OK;
}

size_t iadcs_pack_sun_pointing(const iadcs_sun_pointing_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->start);
    iadcs_put_u64(out + 1, v->start_ms);
    iadcs_put_u64(out + 9, v->stop_ms);
    iadcs_put_u8(out + 17, v->actuator);
    iadcs_put_f32(out + 18, v->target_sun_b[0]);
    iadcs_put_f32(out + 22, v->target_sun_b[1]);
    iadcs_put_f32(out + 26, v->target_sun_b[2]);
    return IADCS_SUN_POINTING_SIZE;
}

int iadcs_unpack_sun_pointing(const uint8_t *in, size_t len, iadcs_sun_pointing_t *v) {
    if (len != IADCS_SUN_POINTING_SIZE) return IADCS_E_LENGTH;
    v->start = iadcs_get_u8(in + 0);
    if (!iadcs_start_stop_valid(v->start)) return IADCS_E_RANGE;
    v->start_ms = iadcs_get_u64(in + 1);
    v->stop_ms = iadcs_get_u64(in + 9);
    v->actuator = iadcs_get_u8(in + 17);
    if (!iadcs_sun_actuator_valid(v->actuator)) return IADCS_E_RANGE;
    v->target_sun_b[0] = iadcs_get_f32(in + 18);
    if (!iadcs_f32_finite(in + 18)) return IADCS_E_RANGE;
    v->target_sun_b[1] = iadcs_get_f32(in + 22);
    if (!iadcs_f32_finite(in + 22)) return IADCS_E_RANGE;
    v->target_sun_b[2] = iadcs_get_f32(in + 26);
    if (!iadcs_f32_finite(in + 26)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_sun_pointing_status(const iadcs_sun_pointing_status_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->sun_b[0]);
    iadcs_put_f32(out + 4, v->sun_b[1]);
    iadcs_put_f32(out + 8, v->sun_b[2]);
    iadcs_put_u8(out + 12, v->valid);
    iadcs_put_f32(out + 13, v->actuator_rpm[0]);
    iadcs_put_f32(out + 17, v->actuator_rpm[1]);
    iadcs_put_f32(out + 21, v->actuator_rpm[2]);
    return IADCS_SUN_POINTING_STATUS_SIZE;
}

int iadcs_unpack_sun_pointing_status(const uint8_t *in, size_t len, iadcs_sun_pointing_status_t *v) {
    if (len != IADCS_SUN_POINTING_STATUS_SIZE) return IADCS_E_LENGTH;
    v->sun_b[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->sun_b[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->sun_b[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->valid = iadcs_get_u8(in + 12);
    v->actuator_rpm[0] = iadcs_get_f32(in + 13);
    if (!iadcs_f32_finite(in + 13)) return IADCS_E_RANGE;
    v->actuator_rpm[1] = iadcs_get_f32(in + 17);
    if (!iadcs_f32_finite(in + 17)) return IADCS_E_RANGE;
    v->actuator_rpm[2] = iadcs_get_f32(in + 21);
    if (!iadcs_f32_finite(in + 21)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_target_pointing(const iadcs_target_pointing_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->start);
    iadcs_put_u64(out + 1, v->start_ms);
    iadcs_put_u64(out + 9, v->stop_ms);
    iadcs_put_f32(out + 17, v->q_start_i[0]);
    iadcs_put_f32(out + 21, v->q_start_i[1]);
    iadcs_put_f32(out + 25, v->q_start_i[2]);
    iadcs_put_f32(out + 29, v->q_start_i[3]);
    iadcs_put_f32(out + 33, v->q_stop_i[0]);
    iadcs_put_f32(out + 37, v->q_stop_i[1]);
    iadcs_put_f32(out + 41, v->q_stop_i[2]);
    iadcs_put_f32(out + 45, v->q_stop_i[3]);
    return IADCS_TARGET_POINTING_SIZE;
}

int iadcs_unpack_target_pointing(const uint8_t *in, size_t len, iadcs_target_pointing_t *v) {
    if (len != IADCS_TARGET_POINTING_SIZE) return IADCS_E_LENGTH;
    v->start = iadcs_get_u8(in + 0);
    if (!iadcs_start_stop_valid(v->start)) return IADCS_E_RANGE;
    v->start_ms = iadcs_get_u64(in + 1);
    v->stop_ms = iadcs_get_u64(in + 9);
    v->q_start_i[0] = iadcs_get_f32(in + 17);
    if (!iadcs_f32_finite(in + 17)) return IADCS_E_RANGE;
    v->q_start_i[1] = iadcs_get_f32(in + 21);
    if (!iadcs_f32_finite(in + 21)) return IADCS_E_RANGE;
    v->q_start_i[2] = iadcs_get_f32(in + 25);
    if (!iadcs_f32_finite(in + 25)) return IADCS_E_RANGE;
    v->q_start_i[3] = iadcs_get_f32(in + 29);
    if (!iadcs_f32_finite(in + 29)) return IADCS_E_RANGE;
    v->q_stop_i[0] = iadcs_get_f32(in + 33);
    if (!iadcs_f32_finite(in + 33)) return IADCS_E_RANGE;
    v->q_stop_i[1] = iadcs_get_f32(in + 37);
    if (!iadcs_f32_finite(in + 37)) return IADCS_E_RANGE;
    v->q_stop_i[2] = iadcs_get_f32(in + 41);
    if (!iadcs_f32_finite(in + 41)) return IADCS_E_RANGE;
    v->q_stop_i[3] = iadcs_get_f32(in + 45);
    if (!iadcs_f32_finite(in + 45)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_target_pointing_status(const iadcs_target_pointing_status_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->omega_radps[0]);
    iadcs_put_f32(out + 4, v->omega_radps[1]);
    iadcs_put_f32(out + 8, v->omega_radps[2]);
    iadcs_put_f32(out + 12, v->q[0]);
    iadcs_put_f32(out + 16, v->q[1]);
    iadcs_put_f32(out + 20, v->q[2]);
    iadcs_put_f32(out + 24, v->q[3]);
    iadcs_put_f32(out + 28, v->q_target[0]);
    iadcs_put_f32(out + 32, v->q_target[1]);
    iadcs_put_f32(out + 36, v->q_target[2]);
    iadcs_put_f32(out + 40, v->q_target[3]);
    iadcs_put_f32(out + 44, v->rw_rpm[0]);
    iadcs_put_f32(out + 48, v->rw_rpm[1]);
    iadcs_put_f32(out + 52, v->rw_rpm[2]);
    iadcs_put_u8(out + 56, v->state);
    iadcs_put_f32(out + 57, v->error_rad);
    return IADCS_TARGET_POINTING_STATUS_SIZE;
}

int iadcs_unpack_target_pointing_status(const uint8_t *in, size_t len, iadcs_target_pointing_status_t *v) {
    if (len != IADCS_TARGET_POINTING_STATUS_SIZE) return IADCS_E_LENGTH;
    v->omega_radps[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->omega_radps[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->omega_radps[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->q[0] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->q[1] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->q[2] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->q[3] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    v->q_target[0] = iadcs_get_f32(in + 28);
    if (!iadcs_f32_finite(in + 28)) return IADCS_E_RANGE;
    v->q_target[1] = iadcs_get_f32(in + 32);
    if (!iadcs_f32_finite(in + 32)) return IADCS_E_RANGE;
    v->q_target[2] = iadcs_get_f32(in + 36);
    if (!iadcs_f32_finite(in + 36)) return IADCS_E_RANGE;
    v->q_target[3] = iadcs_get_f32(in + 40);
    if (!iadcs_f32_finite(in + 40)) return IADCS_E_RANGE;
    v->rw_rpm[0] = iadcs_get_f32(in + 44);
    if (!iadcs_f32_finite(in + 44)) return IADCS_E_RANGE;
    v->rw_rpm[1] = iadcs_get_f32(in + 48);
    if (!iadcs_f32_finite(in + 48)) return IADCS_E_RANGE;
    v->rw_rpm[2] = iadcs_get_f32(in + 52);
    if (!iadcs_f32_finite(in + 52)) return IADCS_E_RANGE;
    v->state = iadcs_get_u8(in + 56);
    if (!iadcs_pointing_state_valid(v->state)) return IADCS_E_RANGE;
    v->error_rad = iadcs_get_f32(in + 57);
    if (!iadcs_f32_finite(in + 57)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_error_reply(const iadcs_error_reply_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->code);
    iadcs_put_u16(out + 1, v->detail);
    return IADCS_ERROR_REPLY_SIZE;
}

int iadcs_unpack_error_reply(const uint8_t *in, size_t len, iadcs_error_reply_t *v) {
    if (len != IADCS_ERROR_REPLY_SIZE) return IADCS_E_LENGTH;
    v->code = iadcs_get_u8(in + 0);
    if (!iadcs_error_code_valid(v->code)) return IADCS_E_RANGE;
    v->detail = iadcs_get_u16(in + 1);
    return IADCS_OK;
}

size_t iadcs_pack_power_status(const iadcs_power_status_t *v, uint8_t *out) {
    iadcs_put_u16(out + 0, v->mtq.current_ma);
    iadcs_put_u16(out + 2, v->mtq.power_mw);
    iadcs_put_u16(out + 4, v->mtq.voltage_mv);
    iadcs_put_u16(out + 6, v->st200.current_ma);
    iadcs_put_u16(out + 8, v->st200.power_mw);
    iadcs_put_u16(out + 10, v->st200.voltage_mv);
    iadcs_put_u16(out + 12, v->adcs_3v3.current_ma);
    iadcs_put_u16(out + 14, v->adcs_3v3.power_mw);
    iadcs_put_u16(out + 16, v->adcs_3v3.voltage_mv);
    iadcs_put_u16(out + 18, v->rw.current_ma);
    iadcs_put_u16(out + 20, v->rw.power_mw);
    iadcs_put_u16(out + 22, v->rw.voltage_mv);
    return IADCS_POWER_STATUS_SIZE;
}

int iadcs_unpack_power_status(const uint8_t *in, size_t len, iadcs_power_status_t *v) {
    if (len != IADCS_POWER_STATUS_SIZE) return IADCS_E_LENGTH;
    v->mtq.current_ma = iadcs_get_u16(in + 0);
    v->mtq.power_mw = iadcs_get_u16(in + 2);
    v->mtq.voltage_mv = iadcs_get_u16(in + 4);
    v->st200.current_ma = iadcs_get_u16(in + 6);
    v->st200.power_mw = iadcs_get_u16(in + 8);
    v->st200.voltage_mv = iadcs_get_u16(in + 10);
    v->adcs_3v3.current_ma = iadcs_get_u16(in + 12);
    v->adcs_3v3.power_mw = iadcs_get_u16(in + 14);
    v->adcs_3v3.voltage_mv = iadcs_get_u16(in + 16);
    v->rw.current_ma = iadcs_get_u16(in + 18);
    v->rw.power_mw = iadcs_get_u16(in + 20);
    v->rw.voltage_mv = iadcs_get_u16(in + 22);
    return IADCS_OK;
}

size_t iadcs_pack_actuator_tm(const iadcs_actuator_tm_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->wheels[0].speed_rpm);
    iadcs_put_i16(out + 2, v->wheels[0].target);
    iadcs_put_u8(out + 4, v->wheels[0].mode);
    iadcs_put_i16(out + 5, v->wheels[1].speed_rpm);
    iadcs_put_i16(out + 7, v->wheels[1].target);
    iadcs_put_u8(out + 9, v->wheels[1].mode);
    iadcs_put_i16(out + 10, v->wheels[2].speed_rpm);
    iadcs_put_i16(out + 12, v->wheels[2].target);
    iadcs_put_u8(out + 14, v->wheels[2].mode);
    iadcs_put_i16(out + 15, v->mtq_target_ma_m2[0]);
    iadcs_put_i16(out + 17, v->mtq_target_ma_m2[1]);
    iadcs_put_i16(out + 19, v->mtq_target_ma_m2[2]);
    return IADCS_ACTUATOR_TM_SIZE;
}

int iadcs_unpack_actuator_tm(const uint8_t *in, size_t len, iadcs_actuator_tm_t *v) {
    if (len != IADCS_ACTUATOR_TM_SIZE) return IADCS_E_LENGTH;
    v->wheels[0].speed_rpm = iadcs_get_i16(in + 0);
    v->wheels[0].target = iadcs_get_i16(in + 2);
    v->wheels[0].mode = iadcs_get_u8(in + 4);
    if (!iadcs_rw_target_mode_valid(v->wheels[0].mode)) return IADCS_E_RANGE;
    v->wheels[1].speed_rpm = iadcs_get_i16(in + 5);
    v->wheels[1].target = iadcs_get_i16(in + 7);
    v->wheels[1].mode = iadcs_get_u8(in + 9);
    if (!iadcs_rw_target_mode_valid(v->wheels[1].mode)) return IADCS_E_RANGE;
    v->wheels[2].speed_rpm = iadcs_get_i16(in + 10);
    v->wheels[2].target = iadcs_get_i16(in + 12);
    v->wheels[2].mode = iadcs_get_u8(in + 14);
    if (!iadcs_rw_target_mode_valid(v->wheels[2].mode)) return IADCS_E_RANGE;
    v->mtq_target_ma_m2[0] = iadcs_get_i16(in + 15);
    v->mtq_target_ma_m2[1] = iadcs_get_i16(in + 17);
    v->mtq_target_ma_m2[2] = iadcs_get_i16(in + 19);
    return IADCS_OK;
}

size_t iadcs_pack_ext_sensor_tm(const iadcs_ext_sensor_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->sensor.mag_ut[0]);
    iadcs_put_f32(out + 4, v->sensor.mag_ut[1]);
    iadcs_put_f32(out + 8, v->sensor.mag_ut[2]);
    iadcs_put_f32(out + 12, v->sensor.accel_mps2[0]);
    iadcs_put_f32(out + 16, v->sensor.accel_mps2[1]);
    iadcs_put_f32(out + 20, v->sensor.accel_mps2[2]);
    iadcs_put_f32(out + 24, v->sensor.gyro1_mdps[0]);
    iadcs_put_f32(out + 28, v->sensor.gyro1_mdps[1]);
    iadcs_put_f32(out + 32, v->sensor.gyro1_mdps[2]);
    iadcs_put_f32(out + 36, v->sensor.gyro2_mdps[0]);
    iadcs_put_f32(out + 40, v->sensor.gyro2_mdps[1]);
    iadcs_put_f32(out + 44, v->sensor.gyro2_mdps[2]);
    iadcs_put_u64(out + 48, v->sensor.st_time_s);
    iadcs_put_u16(out + 56, v->sensor.st_time_ms);
    iadcs_put_f32(out + 58, v->sensor.st_q[0]);
    iadcs_put_f32(out + 62, v->sensor.st_q[1]);
    iadcs_put_f32(out + 66, v->sensor.st_q[2]);
    iadcs_put_f32(out + 70, v->sensor.st_q[3]);
    iadcs_put_u64(out + 74, v->mag_ms);
    iadcs_put_u64(out + 82, v->accel_ms);
    iadcs_put_u64(out + 90, v->gyro1_ms);
    iadcs_put_u64(out + 98, v->gyro2_ms);
    iadcs_put_u64(out + 106, v->sun_ms[0]);
    iadcs_put_u64(out + 114, v->sun_ms[1]);
    iadcs_put_u64(out + 122, v->sun_ms[2]);
    iadcs_put_u64(out + 130, v->sun_ms[3]);
    iadcs_put_u64(out + 138, v->sun_ms[4]);
    iadcs_put_u64(out + 146, v->sun_ms[5]);
    return IADCS_EXT_SENSOR_TM_SIZE;
}

int iadcs_unpack_ext_sensor_tm(const uint8_t *in, size_t len, iadcs_ext_sensor_tm_t *v) {
    if (len != IADCS_EXT_SENSOR_TM_SIZE) return IADCS_E_LENGTH;
    v->sensor.mag_ut[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->sensor.mag_ut[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->sensor.mag_ut[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[0] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[1] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[2] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[0] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[1] = iadcs_get_f32(in + 28);
    if (!iadcs_f32_finite(in + 28)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[2] = iadcs_get_f32(in + 32);
    if (!iadcs_f32_finite(in + 32)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[0] = iadcs_get_f32(in + 36);
    if (!iadcs_f32_finite(in + 36)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[1] = iadcs_get_f32(in + 40);
    if (!iadcs_f32_finite(in + 40)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[2] = iadcs_get_f32(in + 44);
    if (!iadcs_f32_finite(in + 44)) return IADCS_E_RANGE;
    v->sensor.st_time_s = iadcs_get_u64(in + 48);
    v->sensor.st_time_ms = iadcs_get_u16(in + 56);
    v->sensor.st_q[0] = iadcs_get_f32(in + 58);
    if (!iadcs_f32_finite(in + 58)) return IADCS_E_RANGE;
    v->sensor.st_q[1] = iadcs_get_f32(in + 62);
    if (!iadcs_f32_finite(in + 62)) return IADCS_E_RANGE;
    v->sensor.st_q[2] = iadcs_get_f32(in + 66);
    if (!iadcs_f32_finite(in + 66)) return IADCS_E_RANGE;
    v->sensor.st_q[3] = iadcs_get_f32(in + 70);
    if (!iadcs_f32_finite(in + 70)) return IADCS_E_RANGE;
    v->mag_ms = iadcs_get_u64(in + 74);
    v->accel_ms = iadcs_get_u64(in + 82);
    v->gyro1_ms = iadcs_get_u64(in + 90);
    v->gyro2_ms = iadcs_get_u64(in + 98);
    v->sun_ms[0] = iadcs_get_u64(in + 106);
    v->sun_ms[1] = iadcs_get_u64(in + 114);
    v->sun_ms[2] = iadcs_get_u64(in + 122);
    v->sun_ms[3] = iadcs_get_u64(in + 130);
    v->sun_ms[4] = iadcs_get_u64(in + 138);
    v->sun_ms[5] = iadcs_get_u64(in + 146);
    return IADCS_OK;
}

size_t iadcs_pack_ext_attitude_tm(const iadcs_ext_attitude_tm_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->attitude.q[0]);
    iadcs_put_f32(out + 4, v->attitude.q[1]);
    iadcs_put_f32(out + 8, v->attitude.q[2]);
    iadcs_put_f32(out + 12, v->attitude.q[3]);
    iadcs_put_f32(out + 16, v->attitude.omega_radps[0]);
    iadcs_put_f32(out + 20, v->attitude.omega_radps[1]);
    iadcs_put_f32(out + 24, v->attitude.omega_radps[2]);
    iadcs_put_u64(out + 28, v->st_ms);
    return IADCS_EXT_ATTITUDE_TM_SIZE;
}

int iadcs_unpack_ext_attitude_tm(const uint8_t *in, size_t len, iadcs_ext_attitude_tm_t *v) {
    if (len != IADCS_EXT_ATTITUDE_TM_SIZE) return IADCS_E_LENGTH;
    v->attitude.q[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->attitude.q[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->attitude.q[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->attitude.q[3] = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->attitude.omega_radps[0] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->attitude.omega_radps[1] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->attitude.omega_radps[2] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    v->st_ms = iadcs_get_u64(in + 28);
    return IADCS_OK;
}

size_t iadcs_pack_subscription(const iadcs_subscription_t *v, uint8_t *out) {
    iadcs_put_u8(out + 0, v->telemetry.group);
    iadcs_put_u8(out + 1, v->telemetry.cmd);
    iadcs_put_u32(out + 2, v->interval_ms);
    return IADCS_SUBSCRIPTION_SIZE;
}

int iadcs_unpack_subscription(const uint8_t *in, size_t len, iadcs_subscription_t *v) {
    if (len != IADCS_SUBSCRIPTION_SIZE) return IADCS_E_LENGTH;
    v->telemetry.group = iadcs_get_u8(in + 0);
    v->telemetry.cmd = iadcs_get_u8(in + 1);
    v->interval_ms = iadcs_get_u32(in + 2);
    return IADCS_OK;
}

size_t iadcs_pack_sun_sensors(const iadcs_sun_sensors_t *v, uint8_t *out) {
    iadcs_put_f32(out + 0, v->sensors[0].vector[0]);
    iadcs_put_f32(out + 4, v->sensors[0].vector[1]);
    iadcs_put_f32(out + 8, v->sensors[0].vector[2]);
    iadcs_put_f32(out + 12, v->sensors[0].intensity);
    iadcs_put_f32(out + 16, v->sensors[1].vector[0]);
    iadcs_put_f32(out + 20, v->sensors[1].vector[1]);
    iadcs_put_f32(out + 24, v->sensors[1].vector[2]);
    iadcs_put_f32(out + 28, v->sensors[1].intensity);
    iadcs_put_f32(out + 32, v->sensors[2].vector[0]);
    iadcs_put_f32(out + 36, v->sensors[2].vector[1]);
    iadcs_put_f32(out + 40, v->sensors[2].vector[2]);
    iadcs_put_f32(out + 44, v->sensors[2].intensity);
    iadcs_put_f32(out + 48, v->sensors[3].vector[0]);
    iadcs_put_f32(out + 52, v->sensors[3].vector[1]);
    iadcs_put_f32(out + 56, v->sensors[3].vector[2]);
    iadcs_put_f32(out + 60, v->sensors[3].intensity);
    iadcs_put_f32(out + 64, v->sensors[4].vector[0]);
    iadcs_put_f32(out + 68, v->sensors[4].vector[1]);
    iadcs_put_f32(out + 72, v->sensors[4].vector[2]);
    iadcs_put_f32(out + 76, v->sensors[4].intensity);
    iadcs_put_f32(out + 80, v->sensors[5].vector[0]);
    iadcs_put_f32(out + 84, v->sensors[5].vector[1]);
    iadcs_put_f32(out + 88, v->sensors[5].vector[2]);
    iadcs_put_f32(out + 92, v->sensors[5].intensity);
    return IADCS_SUN_SENSORS_SIZE;
}

int iadcs_unpack_sun_sensors(const uint8_t *in, size_t len, iadcs_sun_sensors_t *v) {
    if (len != IADCS_SUN_SENSORS_SIZE) return IADCS_E_LENGTH;
    v->sensors[0].vector[0] = iadcs_get_f32(in + 0);
    if (!iadcs_f32_finite(in + 0)) return IADCS_E_RANGE;
    v->sensors[0].vector[1] = iadcs_get_f32(in + 4);
    if (!iadcs_f32_finite(in + 4)) return IADCS_E_RANGE;
    v->sensors[0].vector[2] = iadcs_get_f32(in + 8);
    if (!iadcs_f32_finite(in + 8)) return IADCS_E_RANGE;
    v->sensors[0].intensity = iadcs_get_f32(in + 12);
    if (!iadcs_f32_finite(in + 12)) return IADCS_E_RANGE;
    v->sensors[1].vector[0] = iadcs_get_f32(in + 16);
    if (!iadcs_f32_finite(in + 16)) return IADCS_E_RANGE;
    v->sensors[1].vector[1] = iadcs_get_f32(in + 20);
    if (!iadcs_f32_finite(in + 20)) return IADCS_E_RANGE;
    v->sensors[1].vector[2] = iadcs_get_f32(in + 24);
    if (!iadcs_f32_finite(in + 24)) return IADCS_E_RANGE;
    v->sensors[1].intensity = iadcs_get_f32(in + 28);
    if (!iadcs_f32_finite(in + 28)) return IADCS_E_RANGE;
    v->sensors[2].vector[0] = iadcs_get_f32(in + 32);
    if (!iadcs_f32_finite(in + 32)) return IADCS_E_RANGE;
    v->sensors[2].vector[1] = iadcs_get_f32(in + 36);
    if (!iadcs_f32_finite(in + 36)) return IADCS_E_RANGE;
    v->sensors[2].vector[2] = iadcs_get_f32(in + 40);
    if (!iadcs_f32_finite(in + 40)) return IADCS_E_RANGE;
    v->sensors[2].intensity = iadcs_get_f32(in + 44);
    if (!iadcs_f32_finite(in + 44)) return IADCS_E_RANGE;
    v->sensors[3].vector[0] = iadcs_get_f32(in + 48);
    if (!iadcs_f32_finite(in + 48)) return IADCS_E_RANGE;
    v->sensors[3].vector[1] = iadcs_get_f32(in + 52);
    if (!iadcs_f32_finite(in + 52)) return IADCS_E_RANGE;
    v->sensors[3].vector[2] = iadcs_get_f32(in + 56);
    if (!iadcs_f32_finite(in + 56)) return IADCS_E_RANGE;
    v->sensors[3].intensity = iadcs_get_f32(in + 60);
    if (!iadcs_f32_finite(in + 60)) return IADCS_E_RANGE;
    v->sensors[4].vector[0] = iadcs_get_f32(in + 64);
    if (!iadcs_f32_finite(in + 64)) return IADCS_E_RANGE;
    v->sensors[4].vector[1] = iadcs_get_f32(in + 68);
    if (!iadcs_f32_finite(in + 68)) return IADCS_E_RANGE;
    v->sensors[4].vector[2] = iadcs_get_f32(in + 72);
    if (!iadcs_f32_finite(in + 72)) return IADCS_E_RANGE;
    v->sensors[4].intensity = iadcs_get_f32(in + 76);
    if (!iadcs_f32_finite(in + 76)) return IADCS_E_RANGE;
    v->sensors[5].vector[0] = iadcs_get_f32(in + 80);
    if (!iadcs_f32_finite(in + 80)) return IADCS_E_RANGE;
    v->sensors[5].vector[1] = iadcs_get_f32(in + 84);
    if (!iadcs_f32_finite(in + 84)) return IADCS_E_RANGE;
    v->sensors[5].vector[2] = iadcs_get_f32(in + 88);
    if (!iadcs_f32_finite(in + 88)) return IADCS_E_RANGE;
    v->sensors[5].intensity = iadcs_get_f32(in + 92);
    if (!iadcs_f32_finite(in + 92)) return IADCS_E_RANGE;
    return IADCS_OK;
}

size_t iadcs_pack_standard_tm(const iadcs_standard_tm_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->status);
    iadcs_put_u32(out + 4, v->error);
    iadcs_put_u32(out + 8, v->control_status);
    iadcs_put_u32(out + 12, v->control_error);
    iadcs_put_u32(out + 16, v->livelihood);
    iadcs_put_u32(out + 20, v->epoch_s);
    iadcs_put_u16(out + 24, v->epoch_ms);
    iadcs_put_i8(out + 26, v->temp_gyro1_c);
    iadcs_put_i8(out + 27, v->temp_gyro2_c);
    iadcs_put_i8(out + 28, v->temp_mtq_x_c);
    iadcs_put_i8(out + 29, v->temp_mtq_y_c);
    iadcs_put_i8(out + 30, v->temp_mtq_z_c);
    iadcs_put_i8(out + 31, v->temp_cpu_c);
    iadcs_put_i8(out + 32, v->temp_rw_x_c);
    iadcs_put_i8(out + 33, v->temp_rw_y_c);
    iadcs_put_i8(out + 34, v->temp_rw_z_c);
    iadcs_put_i8(out + 35, v->temp_st200_c);
    iadcs_put_u16(out + 36, v->power.mtq.current_ma);
    iadcs_put_u16(out + 38, v->power.mtq.power_mw);
    iadcs_put_u16(out + 40, v->power.mtq.voltage_mv);
    iadcs_put_u16(out + 42, v->power.st200.current_ma);
    iadcs_put_u16(out + 44, v->power.st200.power_mw);
    iadcs_put_u16(out + 46, v->power.st200.voltage_mv);
    iadcs_put_u16(out + 48, v->power.adcs_3v3.current_ma);
    iadcs_put_u16(out + 50, v->power.adcs_3v3.power_mw);
    iadcs_put_u16(out + 52, v->power.adcs_3v3.voltage_mv);
    iadcs_put_u16(out + 54, v->power.rw.current_ma);
    iadcs_put_u16(out + 56, v->power.rw.power_mw);
    iadcs_put_u16(out + 58, v->power.rw.voltage_mv);
    return IADCS_STANDARD_TM_SIZE;
}

int iadcs_unpack_standard_tm(const uint8_t *in, size_t len, iadcs_standard_tm_t *v) {
    if (len != IADCS_STANDARD_TM_SIZE) return IADCS_E_LENGTH;
    v->status = iadcs_get_u32(in + 0);
    v->error = iadcs_get_u32(in + 4);
    v->control_status = iadcs_get_u32(in + 8);
    v->control_error = iadcs_get_u32(in + 12);
    v->livelihood = iadcs_get_u32(in + 16);
    v->epoch_s = iadcs_get_u32(in + 20);
    v->epoch_ms = iadcs_get_u16(in + 24);
    v->temp_gyro1_c = iadcs_get_i8(in + 26);
    v->temp_gyro2_c = iadcs_get_i8(in + 27);
    v->temp_mtq_x_c = iadcs_get_i8(in + 28);
    v->temp_mtq_y_c = iadcs_get_i8(in + 29);
    v->temp_mtq_z_c = iadcs_get_i8(in + 30);
    v->temp_cpu_c = iadcs_get_i8(in + 31);
    v->temp_rw_x_c = iadcs_get_i8(in + 32);
    v->temp_rw_y_c = iadcs_get_i8(in + 33);
    v->temp_rw_z_c = iadcs_get_i8(in + 34);
    v->temp_st200_c = iadcs_get_i8(in + 35);
    v->power.mtq.current_ma = iadcs_get_u16(in + 36);
    v->power.mtq.power_mw = iadcs_get_u16(in + 38);
    v->power.mtq.voltage_mv = iadcs_get_u16(in + 40);
    v->power.st200.current_ma = iadcs_get_u16(in + 42);
    v->power.st200.power_mw = iadcs_get_u16(in + 44);
    v->power.st200.voltage_mv = iadcs_get_u16(in + 46);
    v->power.adcs_3v3.current_ma = iadcs_get_u16(in + 48);
    v->power.adcs_3v3.power_mw = iadcs_get_u16(in + 50);
    v->power.adcs_3v3.voltage_mv = iadcs_get_u16(in + 52);
    v->power.rw.current_ma = iadcs_get_u16(in + 54);
    v->power.rw.power_mw = iadcs_get_u16(in + 56);
    v->power.rw.voltage_mv = iadcs_get_u16(in + 58);
    return IADCS_OK;
}

size_t iadcs_pack_ext_actuator_tm(const iadcs_ext_actuator_tm_t *v, uint8_t *out) {
    iadcs_put_i16(out + 0, v->actuator.wheels[0].speed_rpm);
    iadcs_put_i16(out + 2, v->actuator.wheels[0].target);
    iadcs_put_u8(out + 4, v->actuator.wheels[0].mode);
    iadcs_put_i16(out + 5, v->actuator.wheels[1].speed_rpm);
    iadcs_put_i16(out + 7, v->actuator.wheels[1].target);
    iadcs_put_u8(out + 9, v->actuator.wheels[1].mode);
    iadcs_put_i16(out + 10, v->actuator.wheels[2].speed_rpm);
    iadcs_put_i16(out + 12, v->actuator.wheels[2].target);
    iadcs_put_u8(out + 14, v->actuator.wheels[2].mode);
    iadcs_put_i16(out + 15, v->actuator.mtq_target_ma_m2[0]);
    iadcs_put_i16(out + 17, v->actuator.mtq_target_ma_m2[1]);
    iadcs_put_i16(out + 19, v->actuator.mtq_target_ma_m2[2]);
    iadcs_put_u64(out + 21, v->rw_ms);
    iadcs_put_u64(out + 29, v->mtq_ms[0]);
    iadcs_put_u64(out + 37, v->mtq_ms[1]);
    iadcs_put_u64(out + 45, v->mtq_ms[2]);
    return IADCS_EXT_ACTUATOR_TM_SIZE;
}

int iadcs_unpack_ext_actuator_tm(const uint8_t *in, size_t len, iadcs_ext_actuator_tm_t *v) {
    if (len != IADCS_EXT_ACTUATOR_TM_SIZE) return IADCS_E_LENGTH;
    v->actuator.wheels[0].speed_rpm = iadcs_get_i16(in + 0);
    v->actuator.wheels[0].target = iadcs_get_i16(in + 2);
    v->actuator.wheels[0].mode = iadcs_get_u8(in + 4);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[0].mode)) return IADCS_E_RANGE;
    v->actuator.wheels[1].speed_rpm = iadcs_get_i16(in + 5);
    v->actuator.wheels[1].target = iadcs_get_i16(in + 7);
    v->actuator.wheels[1].mode = iadcs_get_u8(in + 9);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[1].mode)) return IADCS_E_RANGE;
    v->actuator.wheels[2].speed_rpm = iadcs_get_i16(in + 10);
    v->actuator.wheels[2].target = iadcs_get_i16(in + 12);
    v->actuator.wheels[2].mode = iadcs_get_u8(in + 14);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[2].mode)) return IADCS_E_RANGE;
    v->actuator.mtq_target_ma_m2[0] = iadcs_get_i16(in + 15);
    v->actuator.mtq_target_ma_m2[1] = iadcs_get_i16(in + 17);
    v->actuator.mtq_target_ma_m2[2] = iadcs_get_i16(in + 19);
    v->rw_ms = iadcs_get_u64(in + 21);
    v->mtq_ms[0] = iadcs_get_u64(in + 29);
    v->mtq_ms[1] = iadcs_get_u64(in + 37);
    v->mtq_ms[2] = iadcs_get_u64(in + 45);
    return IADCS_OK;
}

size_t iadcs_pack_extended_tm(const iadcs_extended_tm_t *v, uint8_t *out) {
    iadcs_put_u32(out + 0, v->standard.status);
    iadcs_put_u32(out + 4, v->standard.error);
    iadcs_put_u32(out + 8, v->standard.control_status);
    iadcs_put_u32(out + 12, v->standard.control_error);
    iadcs_put_u32(out + 16, v->standard.livelihood);
    iadcs_put_u32(out + 20, v->standard.epoch_s);
    iadcs_put_u16(out + 24, v->standard.epoch_ms);
    iadcs_put_i8(out + 26, v->standard.temp_gyro1_c);
    iadcs_put_i8(out + 27, v->standard.temp_gyro2_c);
    iadcs_put_i8(out + 28, v->standard.temp_mtq_x_c);
    iadcs_put_i8(out + 29, v->standard.temp_mtq_y_c);
    iadcs_put_i8(out + 30, v->standard.temp_mtq_z_c);
    iadcs_put_i8(out + 31, v->standard.temp_cpu_c);
    iadcs_put_i8(out + 32, v->standard.temp_rw_x_c);
    iadcs_put_i8(out + 33, v->standard.temp_rw_y_c);
    iadcs_put_i8(out + 34, v->standard.temp_rw_z_c);
    iadcs_put_i8(out + 35, v->standard.temp_st200_c);
    iadcs_put_u16(out + 36, v->standard.power.mtq.current_ma);
    iadcs_put_u16(out + 38, v->standard.power.mtq.power_mw);
    iadcs_put_u16(out + 40, v->standard.power.mtq.voltage_mv);
    iadcs_put_u16(out + 42, v->standard.power.st200.current_ma);
    iadcs_put_u16(out + 44, v->standard.power.st200.power_mw);
    iadcs_put_u16(out + 46, v->standard.power.st200.voltage_mv);
    iadcs_put_u16(out + 48, v->standard.power.adcs_3v3.current_ma);
    iadcs_put_u16(out + 50, v->standard.power.adcs_3v3.power_mw);
    iadcs_put_u16(out + 52, v->standard.power.adcs_3v3.voltage_mv);
    iadcs_put_u16(out + 54, v->standard.power.rw.current_ma);
    iadcs_put_u16(out + 56, v->standard.power.rw.power_mw);
    iadcs_put_u16(out + 58, v->standard.power.rw.voltage_mv);
    iadcs_put_f32(out + 60, v->sensor.mag_ut[0]);
    iadcs_put_f32(out + 64, v->sensor.mag_ut[1]);
    iadcs_put_f32(out + 68, v->sensor.mag_ut[2]);
    iadcs_put_f32(out + 72, v->sensor.accel_mps2[0]);
    iadcs_put_f32(out + 76, v->sensor.accel_mps2[1]);
    iadcs_put_f32(out + 80, v->sensor.accel_mps2[2]);
    iadcs_put_f32(out + 84, v->sensor.gyro1_mdps[0]);
    iadcs_put_f32(out + 88, v->sensor.gyro1_mdps[1]);
    iadcs_put_f32(out + 92, v->sensor.gyro1_mdps[2]);
    iadcs_put_f32(out + 96, v->sensor.gyro2_mdps[0]);
    iadcs_put_f32(out + 100, v->sensor.gyro2_mdps[1]);
    iadcs_put_f32(out + 104, v->sensor.gyro2_mdps[2]);
    iadcs_put_u64(out + 108, v->sensor.st_time_s);
    iadcs_put_u16(out + 116, v->sensor.st_time_ms);
    iadcs_put_f32(out + 118, v->sensor.st_q[0]);
    iadcs_put_f32(out + 122, v->sensor.st_q[1]);
    iadcs_put_f32(out + 126, v->sensor.st_q[2]);
    iadcs_put_f32(out + 130, v->sensor.st_q[3]);
    iadcs_put_i16(out + 134, v->actuator.wheels[0].speed_rpm);
    iadcs_put_i16(out + 136, v->actuator.wheels[0].target);
    iadcs_put_u8(out + 138, v->actuator.wheels[0].mode);
    iadcs_put_i16(out + 139, v->actuator.wheels[1].speed_rpm);
    iadcs_put_i16(out + 141, v->actuator.wheels[1].target);
    iadcs_put_u8(out + 143, v->actuator.wheels[1].mode);
    iadcs_put_i16(out + 144, v->actuator.wheels[2].speed_rpm);
    iadcs_put_i16(out + 146, v->actuator.wheels[2].target);
    iadcs_put_u8(out + 148, v->actuator.wheels[2].mode);
    iadcs_put_i16(out + 149, v->actuator.mtq_target_ma_m2[0]);
    iadcs_put_i16(out + 151, v->actuator.mtq_target_ma_m2[1]);
    iadcs_put_i16(out + 153, v->actuator.mtq_target_ma_m2[2]);
    iadcs_put_f32(out + 155, v->attitude.q[0]);
    iadcs_put_f32(out + 159, v->attitude.q[1]);
    iadcs_put_f32(out + 163, v->attitude.q[2]);
    iadcs_put_f32(out + 167, v->attitude.q[3]);
    iadcs_put_f32(out + 171, v->attitude.omega_radps[0]);
    iadcs_put_f32(out + 175, v->attitude.omega_radps[1]);
    iadcs_put_f32(out + 179, v->attitude.omega_radps[2]);
    return IADCS_EXTENDED_TM_SIZE;
}

int iadcs_unpack_extended_tm(const uint8_t *in, size_t len, iadcs_extended_tm_t *v) {
    if (len != IADCS_EXTENDED_TM_SIZE) return IADCS_E_LENGTH;
    v->standard.status = iadcs_get_u32(in + 0);
    v->standard.error = iadcs_get_u32(in + 4);
    v->standard.control_status = iadcs_get_u32(in + 8);
    v->standard.control_error = iadcs_get_u32(in + 12);
    v->standard.livelihood = iadcs_get_u32(in + 16);
    v->standard.epoch_s = iadcs_get_u32(in + 20);
    v->standard.epoch_ms = iadcs_get_u16(in + 24);
    v->standard.temp_gyro1_c = iadcs_get_i8(in + 26);
    v->standard.temp_gyro2_c = iadcs_get_i8(in + 27);
    v->standard.temp_mtq_x_c = iadcs_get_i8(in + 28);
    v->standard.temp_mtq_y_c = iadcs_get_i8(in + 29);
    v->standard.temp_mtq_z_c = iadcs_get_i8(in + 30);
    v->standard.temp_cpu_c = iadcs_get_i8(in + 31);
    v->standard.temp_rw_x_c = iadcs_get_i8(in + 32);
    v->standard.temp_rw_y_c = iadcs_get_i8(in + 33);
    v->standard.temp_rw_z_c = iadcs_get_i8(in + 34);
    v->standard.temp_st200_c = iadcs_get_i8(in + 35);
    v->standard.power.mtq.current_ma = iadcs_get_u16(in + 36);
    v->standard.power.mtq.power_mw = iadcs_get_u16(in + 38);
    v->standard.power.mtq.voltage_mv = iadcs_get_u16(in + 40);
    v->standard.power.st200.current_ma = iadcs_get_u16(in + 42);
    v->standard.power.st200.power_mw = iadcs_get_u16(in + 44);
    v->standard.power.st200.voltage_mv = iadcs_get_u16(in + 46);
    v->standard.power.adcs_3v3.current_ma = iadcs_get_u16(in + 48);
    v->standard.power.adcs_3v3.power_mw = iadcs_get_u16(in + 50);
    v->standard.power.adcs_3v3.voltage_mv = iadcs_get_u16(in + 52);
    v->standard.power.rw.current_ma = iadcs_get_u16(in + 54);
    v->standard.power.rw.power_mw = iadcs_get_u16(in + 56);
    v->standard.power.rw.voltage_mv = iadcs_get_u16(in + 58);
    v->sensor.mag_ut[0] = iadcs_get_f32(in + 60);
    if (!iadcs_f32_finite(in + 60)) return IADCS_E_RANGE;
    v->sensor.mag_ut[1] = iadcs_get_f32(in + 64);
    if (!iadcs_f32_finite(in + 64)) return IADCS_E_RANGE;
    v->sensor.mag_ut[2] = iadcs_get_f32(in + 68);
    if (!iadcs_f32_finite(in + 68)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[0] = iadcs_get_f32(in + 72);
    if (!iadcs_f32_finite(in + 72)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[1] = iadcs_get_f32(in + 76);
    if (!iadcs_f32_finite(in + 76)) return IADCS_E_RANGE;
    v->sensor.accel_mps2[2] = iadcs_get_f32(in + 80);
    if (!iadcs_f32_finite(in + 80)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[0] = iadcs_get_f32(in + 84);
    if (!iadcs_f32_finite(in + 84)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[1] = iadcs_get_f32(in + 88);
    if (!iadcs_f32_finite(in + 88)) return IADCS_E_RANGE;
    v->sensor.gyro1_mdps[2] = iadcs_get_f32(in + 92);
    if (!iadcs_f32_finite(in + 92)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[0] = iadcs_get_f32(in + 96);
    if (!iadcs_f32_finite(in + 96)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[1] = iadcs_get_f32(in + 100);
    if (!iadcs_f32_finite(in + 100)) return IADCS_E_RANGE;
    v->sensor.gyro2_mdps[2] = iadcs_get_f32(in + 104);
    if (!iadcs_f32_finite(in + 104)) return IADCS_E_RANGE;
    v->sensor.st_time_s = iadcs_get_u64(in + 108);
    v->sensor.st_time_ms = iadcs_get_u16(in + 116);
    v->sensor.st_q[0] = iadcs_get_f32(in + 118);
    if (!iadcs_f32_finite(in + 118)) return IADCS_E_RANGE;
    v->sensor.st_q[1] = iadcs_get_f32(in + 122);
    if (!iadcs_f32_finite(in + 122)) return IADCS_E_RANGE;
    v->sensor.st_q[2] = iadcs_get_f32(in + 126);
    if (!iadcs_f32_finite(in + 126)) return IADCS_E_RANGE;
    v->sensor.st_q[3] = iadcs_get_f32(in + 130);
    if (!iadcs_f32_finite(in + 130)) return IADCS_E_RANGE;
    v->actuator.wheels[0].speed_rpm = iadcs_get_i16(in + 134);
    v->actuator.wheels[0].target = iadcs_get_i16(in + 136);
    v->actuator.wheels[0].mode = iadcs_get_u8(in + 138);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[0].mode)) return IADCS_E_RANGE;
    v->actuator.wheels[1].speed_rpm = iadcs_get_i16(in + 139);
    v->actuator.wheels[1].target = iadcs_get_i16(in + 141);
    v->actuator.wheels[1].mode = iadcs_get_u8(in + 143);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[1].mode)) return IADCS_E_RANGE;
    v->actuator.wheels[2].speed_rpm = iadcs_get_i16(in + 144);
    v->actuator.wheels[2].target = iadcs_get_i16(in + 146);
    v->actuator.wheels[2].mode = iadcs_get_u8(in + 148);
    if (!iadcs_rw_target_mode_valid(v->actuator.wheels[2].mode)) return IADCS_E_RANGE;
    v->actuator.mtq_target_ma_m2[0] = iadcs_get_i16(in + 149);
    v->actuator.mtq_target_ma_m2[1] = iadcs_get_i16(in + 151);
    v->actuator.mtq_target_ma_m2[2] = iadcs_get_i16(in + 153);
    v->attitude.q[0] = iadcs_get_f32(in + 155);
    if (!iadcs_f32_finite(in + 155)) return IADCS_E_RANGE;
    v->attitude.q[1] = iadcs_get_f32(in + 159);
    if (!iadcs_f32_finite(in + 159)) return IADCS_E_RANGE;
    v->attitude.q[2] = iadcs_get_f32(in + 163);
    if (!iadcs_f32_finite(in + 163)) return IADCS_E_RANGE;
    v->attitude.q[3] = iadcs_get_f32(in + 167);
    if (!iadcs_f32_finite(in + 167)) return IADCS_E_RANGE;
    v->attitude.omega_radps[0] = iadcs_get_f32(in + 171);
    if (!iadcs_f32_finite(in + 171)) return IADCS_E_RANGE;
    v->attitude.omega_radps[1] = iadcs_get_f32(in + 175);
    if (!iadcs_f32_finite(in + 175)) return IADCS_E_RANGE;
    v->attitude.omega_radps[2] = iadcs_get_f32(in + 179);
    if (!iadcs_f32_finite(in + 179)) return IADCS_E_RANGE;
    return IADCS_OK;
}

const iadcs_op_t iadcs_ops[] = {
    {0xAA01u, "Identify", 0u, 8u},
    {0xAA02u, "SoftwareReset", 0u, 0u},
    {0xAA03u, "InterfaceReset", 0u, 0u},
    {0xAA05u, "SetDateTime", 6u, 0u},
    {0xAA06u, "GetDateTime", 0u, 6u},
    {0xAA07u, "PowerCycle", 2u, 0u},
    {0xAA31u, "GetStandardTm", 0u, 60u},
    {0xAA32u, "GetExtendedTm", 0u, 183u},
    {0xAA33u, "GetPowerStatus", 0u, 24u},
    {0xAA35u, "GetSensorTm", 0u, 74u},
    {0xAA36u, "GetActuatorTm", 0u, 21u},
    {0xAA37u, "GetAttitudeTm", 0u, 28u},
    {0xAA38u, "GetExtSensorTm", 0u, 154u},
    {0xAA39u, "GetExtActuatorTm", 0u, 53u},
    {0xAA3Au, "GetExtAttitudeTm", 0u, 36u},
    {0xAA3Bu, "GetMagneticTm", 0u, 32u},
    {0xAA41u, "ClearErrorRegister", 0u, 0u},
    {0xAA45u, "SetMemberUpdateInterval", 9u, 0u},
    {0xAA46u, "GetMemberUpdateInterval", 1u, 8u},
    {0xAA50u, "SetHilStatus", 4u, 0u},
    {0xAA51u, "GetHilStatus", 0u, 4u},
    {0xAA60u, "Subscribe", 6u, 0u},
    {0xAA61u, "UnsubscribeAll", 0u, 0u},
    {0xAA81u, "HilSetSunSensors", 96u, 0u},
    {0xAA82u, "GetSunSensors", 0u, 96u},
    {0xAA89u, "SetSpeedAllRws", 6u, 0u},
    {0xAA8Au, "GetSpeedAllRws", 0u, 6u},
    {0xAA8Cu, "SetAccAllRws", 6u, 0u},
    {0xAA8Du, "SetSleepAllRws", 1u, 0u},
    {0xAA90u, "SetDipoleAllMtqs", 6u, 0u},
    {0xAA91u, "GetDipoleAllMtqs", 0u, 6u},
    {0xAA92u, "SuspendAllMtqs", 0u, 0u},
    {0xAA93u, "ResumeAllMtqs", 0u, 0u},
    {0xAA96u, "SetMtqRelaxTime", 2u, 0u},
    {0xAA97u, "StopAllMtqs", 0u, 0u},
    {0xA001u, "SetMtqXDipole", 2u, 0u},
    {0xA002u, "GetMtqXDipole", 0u, 2u},
    {0xA005u, "SuspendMtqX", 0u, 0u},
    {0xA006u, "ResumeMtqX", 0u, 0u},
    {0xA009u, "StopMtqX", 0u, 0u},
    {0xA101u, "SetMtqYDipole", 2u, 0u},
    {0xA102u, "GetMtqYDipole", 0u, 2u},
    {0xA105u, "SuspendMtqY", 0u, 0u},
    {0xA106u, "ResumeMtqY", 0u, 0u},
    {0xA109u, "StopMtqY", 0u, 0u},
    {0xA201u, "SetMtqZDipole", 2u, 0u},
    {0xA202u, "GetMtqZDipole", 0u, 2u},
    {0xA205u, "SuspendMtqZ", 0u, 0u},
    {0xA206u, "ResumeMtqZ", 0u, 0u},
    {0xA209u, "StopMtqZ", 0u, 0u},
    {0xA301u, "SetRwXSpeed", 2u, 0u},
    {0xA302u, "GetRwXSpeed", 0u, 2u},
    {0xA303u, "SetRwXAccel", 2u, 0u},
    {0xA308u, "SetRwXSleep", 1u, 0u},
    {0xA320u, "GetRwXId", 0u, 4u},
    {0xA401u, "SetRwYSpeed", 2u, 0u},
    {0xA402u, "GetRwYSpeed", 0u, 2u},
    {0xA403u, "SetRwYAccel", 2u, 0u},
    {0xA408u, "SetRwYSleep", 1u, 0u},
    {0xA420u, "GetRwYId", 0u, 4u},
    {0xA501u, "SetRwZSpeed", 2u, 0u},
    {0xA502u, "GetRwZSpeed", 0u, 2u},
    {0xA503u, "SetRwZAccel", 2u, 0u},
    {0xA508u, "SetRwZSleep", 1u, 0u},
    {0xA520u, "GetRwZId", 0u, 4u},
    {0xAB01u, "HilSetStQuaternion", 16u, 0u},
    {0xAB10u, "SetStUpdateInterval", 8u, 0u},
    {0xC001u, "HilSetGyro1Rate", 12u, 0u},
    {0xC002u, "GetGyro1Rate", 0u, 20u},
    {0xC010u, "SetGyro1UpdateInterval", 4u, 0u},
    {0xC101u, "HilSetGyro2Rate", 12u, 0u},
    {0xC102u, "GetGyro2Rate", 0u, 20u},
    {0xC110u, "SetGyro2UpdateInterval", 4u, 0u},
    {0xC301u, "HilSetAccel", 12u, 0u},
    {0xC302u, "GetAccel", 0u, 12u},
    {0xC601u, "HilSetMagField", 12u, 0u},
    {0xC602u, "GetMagField", 0u, 12u},
    {0xC610u, "SetMagUpdateInterval", 4u, 0u},
    {0x3182u, "SetBdotGain", 4u, 0u},
    {0x3183u, "GetBdotGain", 0u, 4u},
    {0x3601u, "ModeIdle", 0u, 0u},
    {0x3602u, "ModeSafe", 0u, 0u},
    {0x3603u, "ModeMeasurement", 0u, 0u},
    {0x3604u, "ModeDetumbling", 17u, 0u},
    {0x3605u, "ModeSunPointing", 30u, 0u},
    {0x3606u, "GetSunPointingStatus", 0u, 25u},
    {0x3609u, "ModeTargetPointing", 49u, 0u},
    {0x360Au, "GetTargetPointingStatus", 0u, 61u},
    {0x360Bu, "ModeNadirPointing", 17u, 0u},
};
const size_t iadcs_ops_count = 89;

const iadcs_op_t *iadcs_find_op(uint16_t id) {
    size_t i;
    for (i = 0; i < iadcs_ops_count; i++) {
        if (iadcs_ops[i].id == id) return &iadcs_ops[i];
    }
    return NULL;
}

int iadcs_payload_size(uint8_t kind, uint16_t id) {
    const iadcs_op_t *op;
    if (kind == IADCS_KIND_ERROR) return (int)IADCS_ERROR_REPLY_SIZE;
    op = iadcs_find_op(id);
    if (!op) return IADCS_E_UNKNOWN;
    switch (kind) {
    case IADCS_KIND_REQUEST:
        return op->request_size;
    case IADCS_KIND_RESPONSE:
        return op->response_size;
    default:
        return op->response_size ? (int)op->response_size : IADCS_E_UNKNOWN;
    }
}
