/* GENERATED from the iadcs-protocol crate's layout tables by protocol/tests/common/gen.rs.
 * Do not edit: run `IADCS_BLESS=1 cargo test -p iadcs-protocol` to regenerate. Byte layouts:
 * protocol/SPEC.md. */
#include <inttypes.h>
#include <stdio.h>

#include "../iadcs.h"
#include "harness.h"

int payload_type(uint8_t kind, uint16_t id) {
    if (kind == IADCS_KIND_ERROR) return 35;
    switch (id) {
    case 0xAA01u: return kind == IADCS_KIND_REQUEST ? -1 : 0;
    case 0xAA02u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA03u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA05u: return kind == IADCS_KIND_REQUEST ? 1 : -1;
    case 0xAA06u: return kind == IADCS_KIND_REQUEST ? -1 : 1;
    case 0xAA07u: return kind == IADCS_KIND_REQUEST ? 2 : -1;
    case 0xAA31u: return kind == IADCS_KIND_REQUEST ? -1 : 42;
    case 0xAA32u: return kind == IADCS_KIND_REQUEST ? -1 : 44;
    case 0xAA33u: return kind == IADCS_KIND_REQUEST ? -1 : 36;
    case 0xAA35u: return kind == IADCS_KIND_REQUEST ? -1 : 4;
    case 0xAA36u: return kind == IADCS_KIND_REQUEST ? -1 : 37;
    case 0xAA37u: return kind == IADCS_KIND_REQUEST ? -1 : 6;
    case 0xAA38u: return kind == IADCS_KIND_REQUEST ? -1 : 38;
    case 0xAA39u: return kind == IADCS_KIND_REQUEST ? -1 : 43;
    case 0xAA3Au: return kind == IADCS_KIND_REQUEST ? -1 : 39;
    case 0xAA3Bu: return kind == IADCS_KIND_REQUEST ? -1 : 7;
    case 0xAA41u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA45u: return kind == IADCS_KIND_REQUEST ? 8 : -1;
    case 0xAA46u: return kind == IADCS_KIND_REQUEST ? 9 : 10;
    case 0xAA50u: return kind == IADCS_KIND_REQUEST ? 11 : -1;
    case 0xAA51u: return kind == IADCS_KIND_REQUEST ? -1 : 11;
    case 0xAA60u: return kind == IADCS_KIND_REQUEST ? 40 : -1;
    case 0xAA61u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA81u: return kind == IADCS_KIND_REQUEST ? 41 : -1;
    case 0xAA82u: return kind == IADCS_KIND_REQUEST ? -1 : 41;
    case 0xAA89u: return kind == IADCS_KIND_REQUEST ? 14 : -1;
    case 0xAA8Au: return kind == IADCS_KIND_REQUEST ? -1 : 14;
    case 0xAA8Cu: return kind == IADCS_KIND_REQUEST ? 15 : -1;
    case 0xAA8Du: return kind == IADCS_KIND_REQUEST ? 16 : -1;
    case 0xAA90u: return kind == IADCS_KIND_REQUEST ? 17 : -1;
    case 0xAA91u: return kind == IADCS_KIND_REQUEST ? -1 : 17;
    case 0xAA92u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA93u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xAA96u: return kind == IADCS_KIND_REQUEST ? 18 : -1;
    case 0xAA97u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA001u: return kind == IADCS_KIND_REQUEST ? 19 : -1;
    case 0xA002u: return kind == IADCS_KIND_REQUEST ? -1 : 19;
    case 0xA005u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA006u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA009u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA101u: return kind == IADCS_KIND_REQUEST ? 19 : -1;
    case 0xA102u: return kind == IADCS_KIND_REQUEST ? -1 : 19;
    case 0xA105u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA106u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA109u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA201u: return kind == IADCS_KIND_REQUEST ? 19 : -1;
    case 0xA202u: return kind == IADCS_KIND_REQUEST ? -1 : 19;
    case 0xA205u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA206u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA209u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0xA301u: return kind == IADCS_KIND_REQUEST ? 20 : -1;
    case 0xA302u: return kind == IADCS_KIND_REQUEST ? -1 : 20;
    case 0xA303u: return kind == IADCS_KIND_REQUEST ? 21 : -1;
    case 0xA308u: return kind == IADCS_KIND_REQUEST ? 16 : -1;
    case 0xA320u: return kind == IADCS_KIND_REQUEST ? -1 : 22;
    case 0xA401u: return kind == IADCS_KIND_REQUEST ? 20 : -1;
    case 0xA402u: return kind == IADCS_KIND_REQUEST ? -1 : 20;
    case 0xA403u: return kind == IADCS_KIND_REQUEST ? 21 : -1;
    case 0xA408u: return kind == IADCS_KIND_REQUEST ? 16 : -1;
    case 0xA420u: return kind == IADCS_KIND_REQUEST ? -1 : 22;
    case 0xA501u: return kind == IADCS_KIND_REQUEST ? 20 : -1;
    case 0xA502u: return kind == IADCS_KIND_REQUEST ? -1 : 20;
    case 0xA503u: return kind == IADCS_KIND_REQUEST ? 21 : -1;
    case 0xA508u: return kind == IADCS_KIND_REQUEST ? 16 : -1;
    case 0xA520u: return kind == IADCS_KIND_REQUEST ? -1 : 22;
    case 0xAB01u: return kind == IADCS_KIND_REQUEST ? 23 : -1;
    case 0xAB10u: return kind == IADCS_KIND_REQUEST ? 10 : -1;
    case 0xC001u: return kind == IADCS_KIND_REQUEST ? 24 : -1;
    case 0xC002u: return kind == IADCS_KIND_REQUEST ? -1 : 25;
    case 0xC010u: return kind == IADCS_KIND_REQUEST ? 26 : -1;
    case 0xC101u: return kind == IADCS_KIND_REQUEST ? 24 : -1;
    case 0xC102u: return kind == IADCS_KIND_REQUEST ? -1 : 25;
    case 0xC110u: return kind == IADCS_KIND_REQUEST ? 26 : -1;
    case 0xC301u: return kind == IADCS_KIND_REQUEST ? 27 : -1;
    case 0xC302u: return kind == IADCS_KIND_REQUEST ? -1 : 27;
    case 0xC601u: return kind == IADCS_KIND_REQUEST ? 28 : -1;
    case 0xC602u: return kind == IADCS_KIND_REQUEST ? -1 : 28;
    case 0xC610u: return kind == IADCS_KIND_REQUEST ? 26 : -1;
    case 0x3182u: return kind == IADCS_KIND_REQUEST ? 29 : -1;
    case 0x3183u: return kind == IADCS_KIND_REQUEST ? -1 : 29;
    case 0x3601u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0x3602u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0x3603u: return kind == IADCS_KIND_REQUEST ? -1 : -1;
    case 0x3604u: return kind == IADCS_KIND_REQUEST ? 30 : -1;
    case 0x3605u: return kind == IADCS_KIND_REQUEST ? 31 : -1;
    case 0x3606u: return kind == IADCS_KIND_REQUEST ? -1 : 32;
    case 0x3609u: return kind == IADCS_KIND_REQUEST ? 33 : -1;
    case 0x360Au: return kind == IADCS_KIND_REQUEST ? -1 : 34;
    case 0x360Bu: return kind == IADCS_KIND_REQUEST ? 30 : -1;
    default: return -2;
    }
}

static void print_identity(const iadcs_identity_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->name[0]);
    fprintf(o, " %lu", (unsigned long)v->name[1]);
    fprintf(o, " %lu", (unsigned long)v->name[2]);
    fprintf(o, " %lu", (unsigned long)v->name[3]);
    fprintf(o, " %lu", (unsigned long)v->name[4]);
    fprintf(o, " %lu", (unsigned long)v->name[5]);
    fprintf(o, " %lu", (unsigned long)v->name[6]);
    fprintf(o, " %lu", (unsigned long)v->name[7]);
}

static void sample_identity(iadcs_identity_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->name[0] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[1] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[2] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[3] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[4] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[5] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[6] = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->name[7] = (uint8_t)h;
}

static void print_date_time(const iadcs_date_time_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->seconds);
    fprintf(o, " %lu", (unsigned long)v->millis);
}

static void sample_date_time(iadcs_date_time_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->seconds = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->millis = (uint16_t)h;
}

static void print_power_cycle(const iadcs_power_cycle_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->state);
    fprintf(o, " %lu", (unsigned long)v->devices);
}

static void sample_power_cycle(iadcs_power_cycle_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x55u, 0xAAu}; v->state = vals[h % 2u]; }
    h = mix(seed, *k); (*k)++;
    v->devices = (uint8_t)h;
}

static void print_power_rail(const iadcs_power_rail_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->current_ma);
    fprintf(o, " %lu", (unsigned long)v->power_mw);
    fprintf(o, " %lu", (unsigned long)v->voltage_mv);
}

static void sample_power_rail(iadcs_power_rail_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->voltage_mv = (uint16_t)h;
}

static void print_sensor_tm(const iadcs_sensor_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->mag_ut[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->mag_ut[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->mag_ut[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->accel_mps2[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->accel_mps2[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->accel_mps2[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro1_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro1_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro1_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro2_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro2_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->gyro2_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->st_time_s);
    fprintf(o, " %lu", (unsigned long)v->st_time_ms);
    { uint32_t u; memcpy(&u, &v->st_q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->st_q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->st_q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->st_q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_sensor_tm(iadcs_sensor_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->mag_ut[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->mag_ut[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->mag_ut[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->accel_mps2[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->accel_mps2[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->accel_mps2[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro1_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro1_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro1_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro2_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro2_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->gyro2_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->st_time_s = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->st_time_ms = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->st_q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->st_q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->st_q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->st_q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_wheel_tm(const iadcs_wheel_tm_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->speed_rpm);
    fprintf(o, " %ld", (long)v->target);
    fprintf(o, " %lu", (unsigned long)v->mode);
}

static void sample_wheel_tm(iadcs_wheel_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->mode = vals[h % 3u]; }
}

static void print_attitude_tm(const iadcs_attitude_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->omega_radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->omega_radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->omega_radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_attitude_tm(iadcs_attitude_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_magnetic_tm(const iadcs_magnetic_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->measured_ut[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->measured_ut[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->measured_ut[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->final_ut[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->final_ut[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->final_ut[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->time_ms);
}

static void sample_magnetic_tm(iadcs_magnetic_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->measured_ut[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->measured_ut[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->measured_ut[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->final_ut[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->final_ut[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->final_ut[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->time_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_member_interval(const iadcs_member_interval_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->member);
    fprintf(o, " %" PRIu64, v->interval_ms);
}

static void sample_member_interval(iadcs_member_interval_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u, 0x03u, 0x04u, 0x05u, 0x06u, 0x07u, 0x08u, 0x09u, 0x0Au, 0x0Bu, 0x0Cu, 0x0Du}; v->member = vals[h % 14u]; }
    h = mix(seed, *k); (*k)++;
    v->interval_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_member_select(const iadcs_member_select_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->member);
}

static void sample_member_select(iadcs_member_select_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u, 0x03u, 0x04u, 0x05u, 0x06u, 0x07u, 0x08u, 0x09u, 0x0Au, 0x0Bu, 0x0Cu, 0x0Du}; v->member = vals[h % 14u]; }
}

static void print_interval64(const iadcs_interval64_t *v, FILE *o) {
    fprintf(o, " %" PRIu64, v->interval_ms);
}

static void sample_interval64(iadcs_interval64_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->interval_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_hil_status(const iadcs_hil_status_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->mask);
}

static void sample_hil_status(iadcs_hil_status_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->mask = (uint32_t)h;
}

static void print_command_id(const iadcs_command_id_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->group);
    fprintf(o, " %lu", (unsigned long)v->cmd);
}

static void sample_command_id(iadcs_command_id_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->group = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->cmd = (uint8_t)h;
}

static void print_sun_sensor_value(const iadcs_sun_sensor_value_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_sun_sensor_value(iadcs_sun_sensor_value_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_rw_speeds(const iadcs_rw_speeds_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->rpm[0]);
    fprintf(o, " %ld", (long)v->rpm[1]);
    fprintf(o, " %ld", (long)v->rpm[2]);
}

static void sample_rw_speeds(iadcs_rw_speeds_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->rpm[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rpm[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rpm[2] = (int16_t)(uint16_t)h;
}

static void print_rw_accels(const iadcs_rw_accels_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->rpmps[0]);
    fprintf(o, " %ld", (long)v->rpmps[1]);
    fprintf(o, " %ld", (long)v->rpmps[2]);
}

static void sample_rw_accels(iadcs_rw_accels_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->rpmps[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rpmps[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rpmps[2] = (int16_t)(uint16_t)h;
}

static void print_rw_sleep(const iadcs_rw_sleep_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->mode);
}

static void sample_rw_sleep(iadcs_rw_sleep_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u}; v->mode = vals[h % 2u]; }
}

static void print_dipoles(const iadcs_dipoles_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->ma_m2[0]);
    fprintf(o, " %ld", (long)v->ma_m2[1]);
    fprintf(o, " %ld", (long)v->ma_m2[2]);
}

static void sample_dipoles(iadcs_dipoles_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->ma_m2[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->ma_m2[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->ma_m2[2] = (int16_t)(uint16_t)h;
}

static void print_relax_time(const iadcs_relax_time_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->ms);
}

static void sample_relax_time(iadcs_relax_time_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->ms = (int16_t)(uint16_t)h;
}

static void print_dipole(const iadcs_dipole_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->ma_m2);
}

static void sample_dipole(iadcs_dipole_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->ma_m2 = (int16_t)(uint16_t)h;
}

static void print_rw_speed(const iadcs_rw_speed_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->rpm);
}

static void sample_rw_speed(iadcs_rw_speed_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->rpm = (int16_t)(uint16_t)h;
}

static void print_rw_accel(const iadcs_rw_accel_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->rpmps);
}

static void sample_rw_accel(iadcs_rw_accel_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->rpmps = (int16_t)(uint16_t)h;
}

static void print_rw_id(const iadcs_rw_id_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->id);
}

static void sample_rw_id(iadcs_rw_id_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->id = (uint32_t)h;
}

static void print_quaternion(const iadcs_quaternion_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_quaternion(iadcs_quaternion_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_gyro_rate(const iadcs_gyro_rate_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_gyro_rate(iadcs_gyro_rate_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_gyro_rate_tm(const iadcs_gyro_rate_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->time_ms);
}

static void sample_gyro_rate_tm(iadcs_gyro_rate_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->time_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_interval32(const iadcs_interval32_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->interval_ms);
}

static void sample_interval32(iadcs_interval32_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->interval_ms = (uint32_t)h;
}

static void print_accel(const iadcs_accel_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->mps2[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->mps2[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->mps2[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_accel(iadcs_accel_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->mps2[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->mps2[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->mps2[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_mag_field(const iadcs_mag_field_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->tesla[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->tesla[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->tesla[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_mag_field(iadcs_mag_field_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->tesla[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->tesla[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->tesla[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_bdot_gain(const iadcs_bdot_gain_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->gain, 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_bdot_gain(iadcs_bdot_gain_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->gain = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_mode_window(const iadcs_mode_window_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->start);
    fprintf(o, " %" PRIu64, v->start_ms);
    fprintf(o, " %" PRIu64, v->stop_ms);
}

static void sample_mode_window(iadcs_mode_window_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u}; v->start = vals[h % 2u]; }
    h = mix(seed, *k); (*k)++;
    v->start_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->stop_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_sun_pointing(const iadcs_sun_pointing_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->start);
    fprintf(o, " %" PRIu64, v->start_ms);
    fprintf(o, " %" PRIu64, v->stop_ms);
    fprintf(o, " %lu", (unsigned long)v->actuator);
    { uint32_t u; memcpy(&u, &v->target_sun_b[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->target_sun_b[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->target_sun_b[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_sun_pointing(iadcs_sun_pointing_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u}; v->start = vals[h % 2u]; }
    h = mix(seed, *k); (*k)++;
    v->start_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->stop_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u}; v->actuator = vals[h % 1u]; }
    h = mix(seed, *k); (*k)++;
    v->target_sun_b[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->target_sun_b[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->target_sun_b[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_sun_pointing_status(const iadcs_sun_pointing_status_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->sun_b[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sun_b[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sun_b[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %lu", (unsigned long)v->valid);
    { uint32_t u; memcpy(&u, &v->actuator_rpm[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->actuator_rpm[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->actuator_rpm[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_sun_pointing_status(iadcs_sun_pointing_status_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->sun_b[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sun_b[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sun_b[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->valid = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator_rpm[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->actuator_rpm[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->actuator_rpm[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_target_pointing(const iadcs_target_pointing_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->start);
    fprintf(o, " %" PRIu64, v->start_ms);
    fprintf(o, " %" PRIu64, v->stop_ms);
    { uint32_t u; memcpy(&u, &v->q_start_i[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_start_i[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_start_i[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_start_i[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_stop_i[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_stop_i[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_stop_i[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_stop_i[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_target_pointing(iadcs_target_pointing_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u}; v->start = vals[h % 2u]; }
    h = mix(seed, *k); (*k)++;
    v->start_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->stop_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->q_start_i[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_start_i[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_start_i[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_start_i[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_stop_i[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_stop_i[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_stop_i[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_stop_i[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_target_pointing_status(const iadcs_target_pointing_status_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->omega_radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->omega_radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->omega_radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_target[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_target[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_target[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->q_target[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->rw_rpm[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->rw_rpm[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->rw_rpm[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %lu", (unsigned long)v->state);
    { uint32_t u; memcpy(&u, &v->error_rad, 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_target_pointing_status(iadcs_target_pointing_status_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->omega_radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_target[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_target[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_target[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->q_target[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->rw_rpm[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->rw_rpm[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->rw_rpm[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u, 0x03u}; v->state = vals[h % 4u]; }
    h = mix(seed, *k); (*k)++;
    v->error_rad = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_error_reply(const iadcs_error_reply_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->code);
    fprintf(o, " %lu", (unsigned long)v->detail);
}

static void sample_error_reply(iadcs_error_reply_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x01u, 0x02u, 0x03u, 0x04u, 0x05u, 0x06u}; v->code = vals[h % 6u]; }
    h = mix(seed, *k); (*k)++;
    v->detail = (uint16_t)h;
}

static void print_power_status(const iadcs_power_status_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->mtq.current_ma);
    fprintf(o, " %lu", (unsigned long)v->mtq.power_mw);
    fprintf(o, " %lu", (unsigned long)v->mtq.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->st200.current_ma);
    fprintf(o, " %lu", (unsigned long)v->st200.power_mw);
    fprintf(o, " %lu", (unsigned long)v->st200.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->adcs_3v3.current_ma);
    fprintf(o, " %lu", (unsigned long)v->adcs_3v3.power_mw);
    fprintf(o, " %lu", (unsigned long)v->adcs_3v3.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->rw.current_ma);
    fprintf(o, " %lu", (unsigned long)v->rw.power_mw);
    fprintf(o, " %lu", (unsigned long)v->rw.voltage_mv);
}

static void sample_power_status(iadcs_power_status_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->mtq.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->mtq.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->mtq.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->st200.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->st200.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->st200.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->adcs_3v3.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->adcs_3v3.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->adcs_3v3.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rw.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rw.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rw.voltage_mv = (uint16_t)h;
}

static void print_actuator_tm(const iadcs_actuator_tm_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->wheels[0].speed_rpm);
    fprintf(o, " %ld", (long)v->wheels[0].target);
    fprintf(o, " %lu", (unsigned long)v->wheels[0].mode);
    fprintf(o, " %ld", (long)v->wheels[1].speed_rpm);
    fprintf(o, " %ld", (long)v->wheels[1].target);
    fprintf(o, " %lu", (unsigned long)v->wheels[1].mode);
    fprintf(o, " %ld", (long)v->wheels[2].speed_rpm);
    fprintf(o, " %ld", (long)v->wheels[2].target);
    fprintf(o, " %lu", (unsigned long)v->wheels[2].mode);
    fprintf(o, " %ld", (long)v->mtq_target_ma_m2[0]);
    fprintf(o, " %ld", (long)v->mtq_target_ma_m2[1]);
    fprintf(o, " %ld", (long)v->mtq_target_ma_m2[2]);
}

static void sample_actuator_tm(iadcs_actuator_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->wheels[0].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->wheels[0].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->wheels[0].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->wheels[1].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->wheels[1].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->wheels[1].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->wheels[2].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->wheels[2].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->wheels[2].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->mtq_target_ma_m2[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->mtq_target_ma_m2[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->mtq_target_ma_m2[2] = (int16_t)(uint16_t)h;
}

static void print_ext_sensor_tm(const iadcs_ext_sensor_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->sensor.st_time_s);
    fprintf(o, " %lu", (unsigned long)v->sensor.st_time_ms);
    { uint32_t u; memcpy(&u, &v->sensor.st_q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->mag_ms);
    fprintf(o, " %" PRIu64, v->accel_ms);
    fprintf(o, " %" PRIu64, v->gyro1_ms);
    fprintf(o, " %" PRIu64, v->gyro2_ms);
    fprintf(o, " %" PRIu64, v->sun_ms[0]);
    fprintf(o, " %" PRIu64, v->sun_ms[1]);
    fprintf(o, " %" PRIu64, v->sun_ms[2]);
    fprintf(o, " %" PRIu64, v->sun_ms[3]);
    fprintf(o, " %" PRIu64, v->sun_ms[4]);
    fprintf(o, " %" PRIu64, v->sun_ms[5]);
}

static void sample_ext_sensor_tm(iadcs_ext_sensor_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_time_s = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sensor.st_time_ms = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->mag_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->accel_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->gyro1_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->gyro2_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[0] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[1] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[2] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[3] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[4] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sun_ms[5] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_ext_attitude_tm(const iadcs_ext_attitude_tm_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->attitude.q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->st_ms);
}

static void sample_ext_attitude_tm(iadcs_ext_attitude_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->st_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_subscription(const iadcs_subscription_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->telemetry.group);
    fprintf(o, " %lu", (unsigned long)v->telemetry.cmd);
    fprintf(o, " %lu", (unsigned long)v->interval_ms);
}

static void sample_subscription(iadcs_subscription_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->telemetry.group = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->telemetry.cmd = (uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->interval_ms = (uint32_t)h;
}

static void print_sun_sensors(const iadcs_sun_sensors_t *v, FILE *o) {
    { uint32_t u; memcpy(&u, &v->sensors[0].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[0].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[0].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[0].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[1].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[1].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[1].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[1].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[2].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[2].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[2].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[2].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[3].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[3].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[3].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[3].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[4].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[4].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[4].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[4].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[5].vector[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[5].vector[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[5].vector[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensors[5].intensity, 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_sun_sensors(iadcs_sun_sensors_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->sensors[0].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[0].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[0].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[0].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[1].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[1].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[1].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[1].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[2].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[2].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[2].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[2].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[3].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[3].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[3].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[3].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[4].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[4].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[4].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[4].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[5].vector[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[5].vector[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[5].vector[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensors[5].intensity = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

static void print_standard_tm(const iadcs_standard_tm_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->status);
    fprintf(o, " %lu", (unsigned long)v->error);
    fprintf(o, " %lu", (unsigned long)v->control_status);
    fprintf(o, " %lu", (unsigned long)v->control_error);
    fprintf(o, " %lu", (unsigned long)v->livelihood);
    fprintf(o, " %lu", (unsigned long)v->epoch_s);
    fprintf(o, " %lu", (unsigned long)v->epoch_ms);
    fprintf(o, " %ld", (long)v->temp_gyro1_c);
    fprintf(o, " %ld", (long)v->temp_gyro2_c);
    fprintf(o, " %ld", (long)v->temp_mtq_x_c);
    fprintf(o, " %ld", (long)v->temp_mtq_y_c);
    fprintf(o, " %ld", (long)v->temp_mtq_z_c);
    fprintf(o, " %ld", (long)v->temp_cpu_c);
    fprintf(o, " %ld", (long)v->temp_rw_x_c);
    fprintf(o, " %ld", (long)v->temp_rw_y_c);
    fprintf(o, " %ld", (long)v->temp_rw_z_c);
    fprintf(o, " %ld", (long)v->temp_st200_c);
    fprintf(o, " %lu", (unsigned long)v->power.mtq.current_ma);
    fprintf(o, " %lu", (unsigned long)v->power.mtq.power_mw);
    fprintf(o, " %lu", (unsigned long)v->power.mtq.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->power.st200.current_ma);
    fprintf(o, " %lu", (unsigned long)v->power.st200.power_mw);
    fprintf(o, " %lu", (unsigned long)v->power.st200.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->power.adcs_3v3.current_ma);
    fprintf(o, " %lu", (unsigned long)v->power.adcs_3v3.power_mw);
    fprintf(o, " %lu", (unsigned long)v->power.adcs_3v3.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->power.rw.current_ma);
    fprintf(o, " %lu", (unsigned long)v->power.rw.power_mw);
    fprintf(o, " %lu", (unsigned long)v->power.rw.voltage_mv);
}

static void sample_standard_tm(iadcs_standard_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->status = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->error = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->control_status = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->control_error = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->livelihood = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->epoch_s = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->epoch_ms = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_gyro1_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_gyro2_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_mtq_x_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_mtq_y_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_mtq_z_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_cpu_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_rw_x_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_rw_y_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_rw_z_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->temp_st200_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.mtq.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.mtq.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.mtq.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.st200.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.st200.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.st200.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.adcs_3v3.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.adcs_3v3.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.adcs_3v3.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.rw.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.rw.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->power.rw.voltage_mv = (uint16_t)h;
}

static void print_ext_actuator_tm(const iadcs_ext_actuator_tm_t *v, FILE *o) {
    fprintf(o, " %ld", (long)v->actuator.wheels[0].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[0].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[0].mode);
    fprintf(o, " %ld", (long)v->actuator.wheels[1].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[1].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[1].mode);
    fprintf(o, " %ld", (long)v->actuator.wheels[2].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[2].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[2].mode);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[0]);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[1]);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[2]);
    fprintf(o, " %" PRIu64, v->rw_ms);
    fprintf(o, " %" PRIu64, v->mtq_ms[0]);
    fprintf(o, " %" PRIu64, v->mtq_ms[1]);
    fprintf(o, " %" PRIu64, v->mtq_ms[2]);
}

static void sample_ext_actuator_tm(iadcs_ext_actuator_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[0].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[0].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[0].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[1].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[1].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[1].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[2].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[2].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[2].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[2] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->rw_ms = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->mtq_ms[0] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->mtq_ms[1] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->mtq_ms[2] = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
}

static void print_extended_tm(const iadcs_extended_tm_t *v, FILE *o) {
    fprintf(o, " %lu", (unsigned long)v->standard.status);
    fprintf(o, " %lu", (unsigned long)v->standard.error);
    fprintf(o, " %lu", (unsigned long)v->standard.control_status);
    fprintf(o, " %lu", (unsigned long)v->standard.control_error);
    fprintf(o, " %lu", (unsigned long)v->standard.livelihood);
    fprintf(o, " %lu", (unsigned long)v->standard.epoch_s);
    fprintf(o, " %lu", (unsigned long)v->standard.epoch_ms);
    fprintf(o, " %ld", (long)v->standard.temp_gyro1_c);
    fprintf(o, " %ld", (long)v->standard.temp_gyro2_c);
    fprintf(o, " %ld", (long)v->standard.temp_mtq_x_c);
    fprintf(o, " %ld", (long)v->standard.temp_mtq_y_c);
    fprintf(o, " %ld", (long)v->standard.temp_mtq_z_c);
    fprintf(o, " %ld", (long)v->standard.temp_cpu_c);
    fprintf(o, " %ld", (long)v->standard.temp_rw_x_c);
    fprintf(o, " %ld", (long)v->standard.temp_rw_y_c);
    fprintf(o, " %ld", (long)v->standard.temp_rw_z_c);
    fprintf(o, " %ld", (long)v->standard.temp_st200_c);
    fprintf(o, " %lu", (unsigned long)v->standard.power.mtq.current_ma);
    fprintf(o, " %lu", (unsigned long)v->standard.power.mtq.power_mw);
    fprintf(o, " %lu", (unsigned long)v->standard.power.mtq.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->standard.power.st200.current_ma);
    fprintf(o, " %lu", (unsigned long)v->standard.power.st200.power_mw);
    fprintf(o, " %lu", (unsigned long)v->standard.power.st200.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->standard.power.adcs_3v3.current_ma);
    fprintf(o, " %lu", (unsigned long)v->standard.power.adcs_3v3.power_mw);
    fprintf(o, " %lu", (unsigned long)v->standard.power.adcs_3v3.voltage_mv);
    fprintf(o, " %lu", (unsigned long)v->standard.power.rw.current_ma);
    fprintf(o, " %lu", (unsigned long)v->standard.power.rw.power_mw);
    fprintf(o, " %lu", (unsigned long)v->standard.power.rw.voltage_mv);
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.mag_ut[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.accel_mps2[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro1_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.gyro2_mdps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %" PRIu64, v->sensor.st_time_s);
    fprintf(o, " %lu", (unsigned long)v->sensor.st_time_ms);
    { uint32_t u; memcpy(&u, &v->sensor.st_q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->sensor.st_q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    fprintf(o, " %ld", (long)v->actuator.wheels[0].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[0].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[0].mode);
    fprintf(o, " %ld", (long)v->actuator.wheels[1].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[1].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[1].mode);
    fprintf(o, " %ld", (long)v->actuator.wheels[2].speed_rpm);
    fprintf(o, " %ld", (long)v->actuator.wheels[2].target);
    fprintf(o, " %lu", (unsigned long)v->actuator.wheels[2].mode);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[0]);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[1]);
    fprintf(o, " %ld", (long)v->actuator.mtq_target_ma_m2[2]);
    { uint32_t u; memcpy(&u, &v->attitude.q[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.q[3], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[0], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[1], 4); fprintf(o, " 0x%08" PRIX32, u); }
    { uint32_t u; memcpy(&u, &v->attitude.omega_radps[2], 4); fprintf(o, " 0x%08" PRIX32, u); }
}

static void sample_extended_tm(iadcs_extended_tm_t *v, uint32_t seed, uint32_t *k) {
    uint32_t h;
    h = mix(seed, *k); (*k)++;
    v->standard.status = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.error = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.control_status = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.control_error = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.livelihood = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.epoch_s = (uint32_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.epoch_ms = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_gyro1_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_gyro2_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_mtq_x_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_mtq_y_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_mtq_z_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_cpu_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_rw_x_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_rw_y_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_rw_z_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.temp_st200_c = (int8_t)(uint8_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.mtq.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.mtq.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.mtq.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.st200.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.st200.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.st200.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.adcs_3v3.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.adcs_3v3.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.adcs_3v3.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.rw.current_ma = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.rw.power_mw = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->standard.power.rw.voltage_mv = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.mag_ut[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.accel_mps2[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro1_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.gyro2_mdps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_time_s = ((uint64_t)h << 32) | mix(seed ^ 0x5555u, *k);
    h = mix(seed, *k); (*k)++;
    v->sensor.st_time_ms = (uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->sensor.st_q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[0].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[0].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[0].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[1].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[1].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[1].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[2].speed_rpm = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.wheels[2].target = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    { static const uint8_t vals[] = {0x00u, 0x01u, 0x02u}; v->actuator.wheels[2].mode = vals[h % 3u]; }
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[0] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[1] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->actuator.mtq_target_ma_m2[2] = (int16_t)(uint16_t)h;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.q[3] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[0] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[1] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
    h = mix(seed, *k); (*k)++;
    v->attitude.omega_radps[2] = ((float)(h % 20001u) - 10000.0f) / 8.0f;
}

int roundtrip(int type, const uint8_t *in, size_t len, uint8_t *out, FILE *o) {
    int r;
    switch (type) {
    case 0: { iadcs_identity_t v; r = iadcs_unpack_identity(in, len, &v); if (r) return r; print_identity(&v, o); return (int)iadcs_pack_identity(&v, out); }
    case 1: { iadcs_date_time_t v; r = iadcs_unpack_date_time(in, len, &v); if (r) return r; print_date_time(&v, o); return (int)iadcs_pack_date_time(&v, out); }
    case 2: { iadcs_power_cycle_t v; r = iadcs_unpack_power_cycle(in, len, &v); if (r) return r; print_power_cycle(&v, o); return (int)iadcs_pack_power_cycle(&v, out); }
    case 3: { iadcs_power_rail_t v; r = iadcs_unpack_power_rail(in, len, &v); if (r) return r; print_power_rail(&v, o); return (int)iadcs_pack_power_rail(&v, out); }
    case 4: { iadcs_sensor_tm_t v; r = iadcs_unpack_sensor_tm(in, len, &v); if (r) return r; print_sensor_tm(&v, o); return (int)iadcs_pack_sensor_tm(&v, out); }
    case 5: { iadcs_wheel_tm_t v; r = iadcs_unpack_wheel_tm(in, len, &v); if (r) return r; print_wheel_tm(&v, o); return (int)iadcs_pack_wheel_tm(&v, out); }
    case 6: { iadcs_attitude_tm_t v; r = iadcs_unpack_attitude_tm(in, len, &v); if (r) return r; print_attitude_tm(&v, o); return (int)iadcs_pack_attitude_tm(&v, out); }
    case 7: { iadcs_magnetic_tm_t v; r = iadcs_unpack_magnetic_tm(in, len, &v); if (r) return r; print_magnetic_tm(&v, o); return (int)iadcs_pack_magnetic_tm(&v, out); }
    case 8: { iadcs_member_interval_t v; r = iadcs_unpack_member_interval(in, len, &v); if (r) return r; print_member_interval(&v, o); return (int)iadcs_pack_member_interval(&v, out); }
    case 9: { iadcs_member_select_t v; r = iadcs_unpack_member_select(in, len, &v); if (r) return r; print_member_select(&v, o); return (int)iadcs_pack_member_select(&v, out); }
    case 10: { iadcs_interval64_t v; r = iadcs_unpack_interval64(in, len, &v); if (r) return r; print_interval64(&v, o); return (int)iadcs_pack_interval64(&v, out); }
    case 11: { iadcs_hil_status_t v; r = iadcs_unpack_hil_status(in, len, &v); if (r) return r; print_hil_status(&v, o); return (int)iadcs_pack_hil_status(&v, out); }
    case 12: { iadcs_command_id_t v; r = iadcs_unpack_command_id(in, len, &v); if (r) return r; print_command_id(&v, o); return (int)iadcs_pack_command_id(&v, out); }
    case 13: { iadcs_sun_sensor_value_t v; r = iadcs_unpack_sun_sensor_value(in, len, &v); if (r) return r; print_sun_sensor_value(&v, o); return (int)iadcs_pack_sun_sensor_value(&v, out); }
    case 14: { iadcs_rw_speeds_t v; r = iadcs_unpack_rw_speeds(in, len, &v); if (r) return r; print_rw_speeds(&v, o); return (int)iadcs_pack_rw_speeds(&v, out); }
    case 15: { iadcs_rw_accels_t v; r = iadcs_unpack_rw_accels(in, len, &v); if (r) return r; print_rw_accels(&v, o); return (int)iadcs_pack_rw_accels(&v, out); }
    case 16: { iadcs_rw_sleep_t v; r = iadcs_unpack_rw_sleep(in, len, &v); if (r) return r; print_rw_sleep(&v, o); return (int)iadcs_pack_rw_sleep(&v, out); }
    case 17: { iadcs_dipoles_t v; r = iadcs_unpack_dipoles(in, len, &v); if (r) return r; print_dipoles(&v, o); return (int)iadcs_pack_dipoles(&v, out); }
    case 18: { iadcs_relax_time_t v; r = iadcs_unpack_relax_time(in, len, &v); if (r) return r; print_relax_time(&v, o); return (int)iadcs_pack_relax_time(&v, out); }
    case 19: { iadcs_dipole_t v; r = iadcs_unpack_dipole(in, len, &v); if (r) return r; print_dipole(&v, o); return (int)iadcs_pack_dipole(&v, out); }
    case 20: { iadcs_rw_speed_t v; r = iadcs_unpack_rw_speed(in, len, &v); if (r) return r; print_rw_speed(&v, o); return (int)iadcs_pack_rw_speed(&v, out); }
    case 21: { iadcs_rw_accel_t v; r = iadcs_unpack_rw_accel(in, len, &v); if (r) return r; print_rw_accel(&v, o); return (int)iadcs_pack_rw_accel(&v, out); }
    case 22: { iadcs_rw_id_t v; r = iadcs_unpack_rw_id(in, len, &v); if (r) return r; print_rw_id(&v, o); return (int)iadcs_pack_rw_id(&v, out); }
    case 23: { iadcs_quaternion_t v; r = iadcs_unpack_quaternion(in, len, &v); if (r) return r; print_quaternion(&v, o); return (int)iadcs_pack_quaternion(&v, out); }
    case 24: { iadcs_gyro_rate_t v; r = iadcs_unpack_gyro_rate(in, len, &v); if (r) return r; print_gyro_rate(&v, o); return (int)iadcs_pack_gyro_rate(&v, out); }
    case 25: { iadcs_gyro_rate_tm_t v; r = iadcs_unpack_gyro_rate_tm(in, len, &v); if (r) return r; print_gyro_rate_tm(&v, o); return (int)iadcs_pack_gyro_rate_tm(&v, out); }
    case 26: { iadcs_interval32_t v; r = iadcs_unpack_interval32(in, len, &v); if (r) return r; print_interval32(&v, o); return (int)iadcs_pack_interval32(&v, out); }
    case 27: { iadcs_accel_t v; r = iadcs_unpack_accel(in, len, &v); if (r) return r; print_accel(&v, o); return (int)iadcs_pack_accel(&v, out); }
    case 28: { iadcs_mag_field_t v; r = iadcs_unpack_mag_field(in, len, &v); if (r) return r; print_mag_field(&v, o); return (int)iadcs_pack_mag_field(&v, out); }
    case 29: { iadcs_bdot_gain_t v; r = iadcs_unpack_bdot_gain(in, len, &v); if (r) return r; print_bdot_gain(&v, o); return (int)iadcs_pack_bdot_gain(&v, out); }
    case 30: { iadcs_mode_window_t v; r = iadcs_unpack_mode_window(in, len, &v); if (r) return r; print_mode_window(&v, o); return (int)iadcs_pack_mode_window(&v, out); }
    case 31: { iadcs_sun_pointing_t v; r = iadcs_unpack_sun_pointing(in, len, &v); if (r) return r; print_sun_pointing(&v, o); return (int)iadcs_pack_sun_pointing(&v, out); }
    case 32: { iadcs_sun_pointing_status_t v; r = iadcs_unpack_sun_pointing_status(in, len, &v); if (r) return r; print_sun_pointing_status(&v, o); return (int)iadcs_pack_sun_pointing_status(&v, out); }
    case 33: { iadcs_target_pointing_t v; r = iadcs_unpack_target_pointing(in, len, &v); if (r) return r; print_target_pointing(&v, o); return (int)iadcs_pack_target_pointing(&v, out); }
    case 34: { iadcs_target_pointing_status_t v; r = iadcs_unpack_target_pointing_status(in, len, &v); if (r) return r; print_target_pointing_status(&v, o); return (int)iadcs_pack_target_pointing_status(&v, out); }
    case 35: { iadcs_error_reply_t v; r = iadcs_unpack_error_reply(in, len, &v); if (r) return r; print_error_reply(&v, o); return (int)iadcs_pack_error_reply(&v, out); }
    case 36: { iadcs_power_status_t v; r = iadcs_unpack_power_status(in, len, &v); if (r) return r; print_power_status(&v, o); return (int)iadcs_pack_power_status(&v, out); }
    case 37: { iadcs_actuator_tm_t v; r = iadcs_unpack_actuator_tm(in, len, &v); if (r) return r; print_actuator_tm(&v, o); return (int)iadcs_pack_actuator_tm(&v, out); }
    case 38: { iadcs_ext_sensor_tm_t v; r = iadcs_unpack_ext_sensor_tm(in, len, &v); if (r) return r; print_ext_sensor_tm(&v, o); return (int)iadcs_pack_ext_sensor_tm(&v, out); }
    case 39: { iadcs_ext_attitude_tm_t v; r = iadcs_unpack_ext_attitude_tm(in, len, &v); if (r) return r; print_ext_attitude_tm(&v, o); return (int)iadcs_pack_ext_attitude_tm(&v, out); }
    case 40: { iadcs_subscription_t v; r = iadcs_unpack_subscription(in, len, &v); if (r) return r; print_subscription(&v, o); return (int)iadcs_pack_subscription(&v, out); }
    case 41: { iadcs_sun_sensors_t v; r = iadcs_unpack_sun_sensors(in, len, &v); if (r) return r; print_sun_sensors(&v, o); return (int)iadcs_pack_sun_sensors(&v, out); }
    case 42: { iadcs_standard_tm_t v; r = iadcs_unpack_standard_tm(in, len, &v); if (r) return r; print_standard_tm(&v, o); return (int)iadcs_pack_standard_tm(&v, out); }
    case 43: { iadcs_ext_actuator_tm_t v; r = iadcs_unpack_ext_actuator_tm(in, len, &v); if (r) return r; print_ext_actuator_tm(&v, o); return (int)iadcs_pack_ext_actuator_tm(&v, out); }
    case 44: { iadcs_extended_tm_t v; r = iadcs_unpack_extended_tm(in, len, &v); if (r) return r; print_extended_tm(&v, o); return (int)iadcs_pack_extended_tm(&v, out); }
    default: return IADCS_E_UNKNOWN;
    }
}

int sample(int type, uint32_t seed, uint8_t *out, FILE *o) {
    uint32_t k = 0;
    switch (type) {
    case 0: { iadcs_identity_t v; sample_identity(&v, seed, &k); print_identity(&v, o); return (int)iadcs_pack_identity(&v, out); }
    case 1: { iadcs_date_time_t v; sample_date_time(&v, seed, &k); print_date_time(&v, o); return (int)iadcs_pack_date_time(&v, out); }
    case 2: { iadcs_power_cycle_t v; sample_power_cycle(&v, seed, &k); print_power_cycle(&v, o); return (int)iadcs_pack_power_cycle(&v, out); }
    case 3: { iadcs_power_rail_t v; sample_power_rail(&v, seed, &k); print_power_rail(&v, o); return (int)iadcs_pack_power_rail(&v, out); }
    case 4: { iadcs_sensor_tm_t v; sample_sensor_tm(&v, seed, &k); print_sensor_tm(&v, o); return (int)iadcs_pack_sensor_tm(&v, out); }
    case 5: { iadcs_wheel_tm_t v; sample_wheel_tm(&v, seed, &k); print_wheel_tm(&v, o); return (int)iadcs_pack_wheel_tm(&v, out); }
    case 6: { iadcs_attitude_tm_t v; sample_attitude_tm(&v, seed, &k); print_attitude_tm(&v, o); return (int)iadcs_pack_attitude_tm(&v, out); }
    case 7: { iadcs_magnetic_tm_t v; sample_magnetic_tm(&v, seed, &k); print_magnetic_tm(&v, o); return (int)iadcs_pack_magnetic_tm(&v, out); }
    case 8: { iadcs_member_interval_t v; sample_member_interval(&v, seed, &k); print_member_interval(&v, o); return (int)iadcs_pack_member_interval(&v, out); }
    case 9: { iadcs_member_select_t v; sample_member_select(&v, seed, &k); print_member_select(&v, o); return (int)iadcs_pack_member_select(&v, out); }
    case 10: { iadcs_interval64_t v; sample_interval64(&v, seed, &k); print_interval64(&v, o); return (int)iadcs_pack_interval64(&v, out); }
    case 11: { iadcs_hil_status_t v; sample_hil_status(&v, seed, &k); print_hil_status(&v, o); return (int)iadcs_pack_hil_status(&v, out); }
    case 12: { iadcs_command_id_t v; sample_command_id(&v, seed, &k); print_command_id(&v, o); return (int)iadcs_pack_command_id(&v, out); }
    case 13: { iadcs_sun_sensor_value_t v; sample_sun_sensor_value(&v, seed, &k); print_sun_sensor_value(&v, o); return (int)iadcs_pack_sun_sensor_value(&v, out); }
    case 14: { iadcs_rw_speeds_t v; sample_rw_speeds(&v, seed, &k); print_rw_speeds(&v, o); return (int)iadcs_pack_rw_speeds(&v, out); }
    case 15: { iadcs_rw_accels_t v; sample_rw_accels(&v, seed, &k); print_rw_accels(&v, o); return (int)iadcs_pack_rw_accels(&v, out); }
    case 16: { iadcs_rw_sleep_t v; sample_rw_sleep(&v, seed, &k); print_rw_sleep(&v, o); return (int)iadcs_pack_rw_sleep(&v, out); }
    case 17: { iadcs_dipoles_t v; sample_dipoles(&v, seed, &k); print_dipoles(&v, o); return (int)iadcs_pack_dipoles(&v, out); }
    case 18: { iadcs_relax_time_t v; sample_relax_time(&v, seed, &k); print_relax_time(&v, o); return (int)iadcs_pack_relax_time(&v, out); }
    case 19: { iadcs_dipole_t v; sample_dipole(&v, seed, &k); print_dipole(&v, o); return (int)iadcs_pack_dipole(&v, out); }
    case 20: { iadcs_rw_speed_t v; sample_rw_speed(&v, seed, &k); print_rw_speed(&v, o); return (int)iadcs_pack_rw_speed(&v, out); }
    case 21: { iadcs_rw_accel_t v; sample_rw_accel(&v, seed, &k); print_rw_accel(&v, o); return (int)iadcs_pack_rw_accel(&v, out); }
    case 22: { iadcs_rw_id_t v; sample_rw_id(&v, seed, &k); print_rw_id(&v, o); return (int)iadcs_pack_rw_id(&v, out); }
    case 23: { iadcs_quaternion_t v; sample_quaternion(&v, seed, &k); print_quaternion(&v, o); return (int)iadcs_pack_quaternion(&v, out); }
    case 24: { iadcs_gyro_rate_t v; sample_gyro_rate(&v, seed, &k); print_gyro_rate(&v, o); return (int)iadcs_pack_gyro_rate(&v, out); }
    case 25: { iadcs_gyro_rate_tm_t v; sample_gyro_rate_tm(&v, seed, &k); print_gyro_rate_tm(&v, o); return (int)iadcs_pack_gyro_rate_tm(&v, out); }
    case 26: { iadcs_interval32_t v; sample_interval32(&v, seed, &k); print_interval32(&v, o); return (int)iadcs_pack_interval32(&v, out); }
    case 27: { iadcs_accel_t v; sample_accel(&v, seed, &k); print_accel(&v, o); return (int)iadcs_pack_accel(&v, out); }
    case 28: { iadcs_mag_field_t v; sample_mag_field(&v, seed, &k); print_mag_field(&v, o); return (int)iadcs_pack_mag_field(&v, out); }
    case 29: { iadcs_bdot_gain_t v; sample_bdot_gain(&v, seed, &k); print_bdot_gain(&v, o); return (int)iadcs_pack_bdot_gain(&v, out); }
    case 30: { iadcs_mode_window_t v; sample_mode_window(&v, seed, &k); print_mode_window(&v, o); return (int)iadcs_pack_mode_window(&v, out); }
    case 31: { iadcs_sun_pointing_t v; sample_sun_pointing(&v, seed, &k); print_sun_pointing(&v, o); return (int)iadcs_pack_sun_pointing(&v, out); }
    case 32: { iadcs_sun_pointing_status_t v; sample_sun_pointing_status(&v, seed, &k); print_sun_pointing_status(&v, o); return (int)iadcs_pack_sun_pointing_status(&v, out); }
    case 33: { iadcs_target_pointing_t v; sample_target_pointing(&v, seed, &k); print_target_pointing(&v, o); return (int)iadcs_pack_target_pointing(&v, out); }
    case 34: { iadcs_target_pointing_status_t v; sample_target_pointing_status(&v, seed, &k); print_target_pointing_status(&v, o); return (int)iadcs_pack_target_pointing_status(&v, out); }
    case 35: { iadcs_error_reply_t v; sample_error_reply(&v, seed, &k); print_error_reply(&v, o); return (int)iadcs_pack_error_reply(&v, out); }
    case 36: { iadcs_power_status_t v; sample_power_status(&v, seed, &k); print_power_status(&v, o); return (int)iadcs_pack_power_status(&v, out); }
    case 37: { iadcs_actuator_tm_t v; sample_actuator_tm(&v, seed, &k); print_actuator_tm(&v, o); return (int)iadcs_pack_actuator_tm(&v, out); }
    case 38: { iadcs_ext_sensor_tm_t v; sample_ext_sensor_tm(&v, seed, &k); print_ext_sensor_tm(&v, o); return (int)iadcs_pack_ext_sensor_tm(&v, out); }
    case 39: { iadcs_ext_attitude_tm_t v; sample_ext_attitude_tm(&v, seed, &k); print_ext_attitude_tm(&v, o); return (int)iadcs_pack_ext_attitude_tm(&v, out); }
    case 40: { iadcs_subscription_t v; sample_subscription(&v, seed, &k); print_subscription(&v, o); return (int)iadcs_pack_subscription(&v, out); }
    case 41: { iadcs_sun_sensors_t v; sample_sun_sensors(&v, seed, &k); print_sun_sensors(&v, o); return (int)iadcs_pack_sun_sensors(&v, out); }
    case 42: { iadcs_standard_tm_t v; sample_standard_tm(&v, seed, &k); print_standard_tm(&v, o); return (int)iadcs_pack_standard_tm(&v, out); }
    case 43: { iadcs_ext_actuator_tm_t v; sample_ext_actuator_tm(&v, seed, &k); print_ext_actuator_tm(&v, o); return (int)iadcs_pack_ext_actuator_tm(&v, out); }
    case 44: { iadcs_extended_tm_t v; sample_extended_tm(&v, seed, &k); print_extended_tm(&v, o); return (int)iadcs_pack_extended_tm(&v, out); }
    default: return IADCS_E_UNKNOWN;
    }
}
