/*
 * iadcs.h — iADCS-100 host protocol for on-board computer firmware (C99, no allocation).
 *
 * The byte layout of everything here is protocol/SPEC.md. This header holds the framings
 * (UART: COBS + CRC-16/CCITT-FALSE; UDP: header + CRC-32C; CAN: 29-bit identifiers), the
 * CRCs and big-endian field helpers; iadcs_msgs.h (generated from the Rust crate's layout
 * tables, checked by its tests) holds the message structs and their packers/unpackers.
 * ISO-TP is not part of this C code: use the Rust crate, the Linux kernel's can-isotp, or
 * your CAN stack's ISO-TP (SPEC.md §5.2 gives the identifiers and options).
 */
#ifndef IADCS_H
#define IADCS_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- results -------------------------------------------------------------------------- */
#define IADCS_OK 0
#define IADCS_E_TRUNCATED (-1) /* fewer bytes than the frame needs */
#define IADCS_E_CRC (-2)       /* CRC mismatch */
#define IADCS_E_UNKNOWN (-3)   /* command ID not in the set */
#define IADCS_E_LENGTH (-4)    /* payload length is not the message's */
#define IADCS_E_RANGE (-5)     /* undefined enum value or non-finite float */
#define IADCS_E_OVERSIZE (-6)  /* longer than accepted */
#define IADCS_E_VERSION (-7)   /* UDP version */
#define IADCS_E_FLAGS (-8)     /* reserved flag bits */
#define IADCS_E_FRAMING (-9)   /* invalid COBS stuffing */
#define IADCS_E_BUFFER (-10)   /* output buffer too small */

/* ---- message kinds (SPEC.md §2) --------------------------------------------------------- */
#define IADCS_KIND_REQUEST 0u
#define IADCS_KIND_RESPONSE 1u
#define IADCS_KIND_ERROR 2u
#define IADCS_KIND_TELEMETRY 3u

#define IADCS_MAX_PAYLOAD 256u
#define IADCS_ERROR_REPLY_SIZE 3u

/* ---- big-endian field access ------------------------------------------------------------ */
static inline void iadcs_put_u8(uint8_t *p, uint8_t v) { p[0] = v; }
static inline void iadcs_put_i8(uint8_t *p, int8_t v) { p[0] = (uint8_t)v; }
static inline void iadcs_put_u16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)(v >> 8); p[1] = (uint8_t)v; }
static inline void iadcs_put_i16(uint8_t *p, int16_t v) { iadcs_put_u16(p, (uint16_t)v); }
static inline void iadcs_put_u32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)(v >> 24); p[1] = (uint8_t)(v >> 16); p[2] = (uint8_t)(v >> 8); p[3] = (uint8_t)v;
}
static inline void iadcs_put_i32(uint8_t *p, int32_t v) { iadcs_put_u32(p, (uint32_t)v); }
static inline void iadcs_put_u64(uint8_t *p, uint64_t v) {
    iadcs_put_u32(p, (uint32_t)(v >> 32)); iadcs_put_u32(p + 4, (uint32_t)v);
}
static inline void iadcs_put_f32(uint8_t *p, float v) { uint32_t u; memcpy(&u, &v, 4); iadcs_put_u32(p, u); }
static inline uint8_t iadcs_get_u8(const uint8_t *p) { return p[0]; }
static inline int8_t iadcs_get_i8(const uint8_t *p) { return (int8_t)p[0]; }
static inline uint16_t iadcs_get_u16(const uint8_t *p) { return (uint16_t)((p[0] << 8) | p[1]); }
static inline int16_t iadcs_get_i16(const uint8_t *p) { return (int16_t)iadcs_get_u16(p); }
static inline uint32_t iadcs_get_u32(const uint8_t *p) {
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}
static inline int32_t iadcs_get_i32(const uint8_t *p) { return (int32_t)iadcs_get_u32(p); }
static inline uint64_t iadcs_get_u64(const uint8_t *p) {
    return ((uint64_t)iadcs_get_u32(p) << 32) | (uint64_t)iadcs_get_u32(p + 4);
}
static inline float iadcs_get_f32(const uint8_t *p) { uint32_t u = iadcs_get_u32(p); float v; memcpy(&v, &u, 4); return v; }
/* finite: exponent not all ones (rejects NaN and infinities without <math.h>) */
static inline int iadcs_f32_finite(const uint8_t *p) { return (p[0] & 0x7Fu) != 0x7Fu || (p[1] & 0x80u) == 0; }

/* ---- CRCs ------------------------------------------------------------------------------- */
/* CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, not reflected, xorout 0 ("123456789" -> 0x29B1). */
uint16_t iadcs_crc16(const uint8_t *data, size_t len);
/* CRC-32C (Castagnoli), reflected, init/xorout 0xFFFFFFFF ("123456789" -> 0xE3069283). */
uint32_t iadcs_crc32c(const uint8_t *data, size_t len);

/* ---- COBS ------------------------------------------------------------------------------- */
/* Encode `len` bytes; writes at most len + len/254 + 1 bytes, no delimiters. Returns the
 * length, or IADCS_E_BUFFER. */
int iadcs_cobs_encode(const uint8_t *src, size_t len, uint8_t *dst, size_t cap);
/* Decode `len` stuffed bytes (no delimiter) into dst (may equal src). Returns the decoded
 * length, or IADCS_E_FRAMING / IADCS_E_BUFFER. */
int iadcs_cobs_decode(const uint8_t *src, size_t len, uint8_t *dst, size_t cap);

/* ---- UART framing (SPEC.md §4) ---------------------------------------------------------- */
#define IADCS_UART_OVERHEAD 5u /* flags, group, cmd, CRC-16 */
#define IADCS_UART_MAX_RAW (IADCS_MAX_PAYLOAD + IADCS_UART_OVERHEAD)
#define IADCS_UART_MAX_WIRE (IADCS_UART_MAX_RAW + IADCS_UART_MAX_RAW / 254u + 1u + 2u)

/* Encode one frame `00 COBS(flags group cmd payload crc16) 00` into out. Returns its length
 * or a negative IADCS_E_*. */
int iadcs_uart_encode(uint8_t kind, uint16_t id, const uint8_t *payload, size_t len, uint8_t *out, size_t cap);

typedef struct {
    uint8_t buf[IADCS_UART_MAX_WIRE];
    size_t len;
    int overflow;
} iadcs_uart_rx_t;

typedef struct {
    uint8_t kind;
    uint16_t id;            /* group << 8 | cmd */
    const uint8_t *payload; /* points into the receiver's buffer */
    size_t len;
} iadcs_frame_t;

void iadcs_uart_rx_init(iadcs_uart_rx_t *rx);
/* Feed one byte. Returns 0 while no frame closed (or for an empty frame), 1 when a valid
 * frame closed (*out filled), or a negative IADCS_E_* for a damaged one. */
int iadcs_uart_rx_push(iadcs_uart_rx_t *rx, uint8_t byte, iadcs_frame_t *out);

/* ---- UDP framing (SPEC.md §3) ----------------------------------------------------------- */
#define IADCS_UDP_VERSION 1u
#define IADCS_UDP_FLAG_SIM 0x04u
#define IADCS_UDP_HEADER 16u
#define IADCS_UDP_MAX_FRAME (IADCS_UDP_HEADER + IADCS_MAX_PAYLOAD + 4u)

typedef struct {
    uint8_t flags; /* kind in bits 0-1, IADCS_UDP_FLAG_SIM */
    uint16_t seq;
    uint64_t sim_time_ns;
    uint16_t id;
} iadcs_udp_header_t;

int iadcs_udp_encode(const iadcs_udp_header_t *h, const uint8_t *payload, size_t len, uint8_t *out, size_t cap);
/* Check and parse one datagram; the payload pointer and length point into `d`. */
int iadcs_udp_decode(const uint8_t *dgram, size_t n, iadcs_udp_header_t *h, const uint8_t **payload, size_t *len);

/* ---- CAN (SPEC.md §5) --------------------------------------------------------------------- */
#define IADCS_CAN_UNIT_ADDRESS 0x30u
#define IADCS_CAN_OBC_ADDRESS 0xF1u
/* 29-bit id of a single-frame message (priority from the kind, as the Rust crate). */
uint32_t iadcs_can_id(uint8_t kind, uint16_t id, uint8_t node);
/* ISO-TP id from `source` to `target`: 0x18DA<target><source>. */
static inline uint32_t iadcs_isotp_id(uint8_t target, uint8_t source) {
    return 0x18DA0000u | ((uint32_t)target << 8) | source;
}

#include "iadcs_msgs.h"

#ifdef __cplusplus
}
#endif

#endif /* IADCS_H */
