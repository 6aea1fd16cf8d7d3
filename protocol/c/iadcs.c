/* iadcs.c — CRCs, COBS and the UART/UDP/CAN framings of iadcs.h. */
#include "iadcs.h"

uint16_t iadcs_crc16(const uint8_t *data, size_t len) {
    uint16_t crc = 0xFFFFu;
    size_t i;
    int b;
    for (i = 0; i < len; i++) {
        crc ^= (uint16_t)((uint16_t)data[i] << 8);
        for (b = 0; b < 8; b++) {
            crc = (crc & 0x8000u) ? (uint16_t)((crc << 1) ^ 0x1021u) : (uint16_t)(crc << 1);
        }
    }
    return crc;
}

uint32_t iadcs_crc32c(const uint8_t *data, size_t len) {
    uint32_t crc = 0xFFFFFFFFu;
    size_t i;
    int b;
    for (i = 0; i < len; i++) {
        crc ^= data[i];
        for (b = 0; b < 8; b++) {
            crc = (crc & 1u) ? (crc >> 1) ^ 0x82F63B78u : crc >> 1;
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

int iadcs_cobs_encode(const uint8_t *src, size_t len, uint8_t *dst, size_t cap) {
    size_t code_at = 0, o = 1, i;
    uint8_t code = 1;
    if (cap < 1) return IADCS_E_BUFFER;
    for (i = 0; i < len; i++) {
        if (src[i] == 0) {
            dst[code_at] = code;
            code_at = o++;
            code = 1;
            if (code_at >= cap) return IADCS_E_BUFFER;
        } else {
            if (o >= cap) return IADCS_E_BUFFER;
            dst[o++] = src[i];
            if (++code == 0xFF) {
                dst[code_at] = code;
                code_at = o++;
                code = 1;
                if (code_at >= cap) return IADCS_E_BUFFER;
            }
        }
    }
    dst[code_at] = code;
    return (int)o;
}

int iadcs_cobs_decode(const uint8_t *src, size_t len, uint8_t *dst, size_t cap) {
    size_t i = 0, o = 0;
    while (i < len) {
        uint8_t code = src[i++];
        uint8_t k;
        if (code == 0) return IADCS_E_FRAMING;
        if (i + (size_t)(code - 1) > len) return IADCS_E_FRAMING;
        for (k = 1; k < code; k++) {
            if (o >= cap) return IADCS_E_BUFFER;
            dst[o++] = src[i++];
        }
        if (code != 0xFF && i < len) {
            if (o >= cap) return IADCS_E_BUFFER;
            dst[o++] = 0;
        }
    }
    return (int)o;
}

int iadcs_uart_encode(uint8_t kind, uint16_t id, const uint8_t *payload, size_t len, uint8_t *out, size_t cap) {
    uint8_t raw[IADCS_UART_MAX_RAW];
    uint16_t crc;
    int n;
    if (len > IADCS_MAX_PAYLOAD) return IADCS_E_OVERSIZE;
    if (cap < 2) return IADCS_E_BUFFER;
    raw[0] = (uint8_t)(kind & 3u);
    raw[1] = (uint8_t)(id >> 8);
    raw[2] = (uint8_t)id;
    if (len) memcpy(raw + 3, payload, len);
    crc = iadcs_crc16(raw, len + 3);
    iadcs_put_u16(raw + 3 + len, crc);
    out[0] = 0;
    n = iadcs_cobs_encode(raw, len + IADCS_UART_OVERHEAD, out + 1, cap - 2);
    if (n < 0) return n;
    out[n + 1] = 0;
    return n + 2;
}

void iadcs_uart_rx_init(iadcs_uart_rx_t *rx) {
    rx->len = 0;
    rx->overflow = 0;
}

int iadcs_uart_rx_push(iadcs_uart_rx_t *rx, uint8_t byte, iadcs_frame_t *out) {
    int m;
    size_t n;
    if (byte != 0) {
        if (rx->overflow) return 0;
        if (rx->len == sizeof rx->buf) {
            rx->overflow = 1;
            return 0;
        }
        rx->buf[rx->len++] = byte;
        return 0;
    }
    n = rx->len;
    rx->len = 0;
    if (rx->overflow) {
        rx->overflow = 0;
        return IADCS_E_OVERSIZE;
    }
    if (n == 0) return 0;
    m = iadcs_cobs_decode(rx->buf, n, rx->buf, sizeof rx->buf);
    if (m < 0) return IADCS_E_FRAMING;
    if ((size_t)m < IADCS_UART_OVERHEAD) return IADCS_E_TRUNCATED;
    if ((size_t)m > IADCS_UART_MAX_RAW) return IADCS_E_OVERSIZE;
    if (iadcs_crc16(rx->buf, (size_t)m - 2) != iadcs_get_u16(rx->buf + m - 2)) return IADCS_E_CRC;
    if (rx->buf[0] & 0xFCu) return IADCS_E_FLAGS;
    out->kind = rx->buf[0];
    out->id = iadcs_get_u16(rx->buf + 1);
    out->payload = rx->buf + 3;
    out->len = (size_t)m - IADCS_UART_OVERHEAD;
    return 1;
}

int iadcs_udp_encode(const iadcs_udp_header_t *h, const uint8_t *payload, size_t len, uint8_t *out, size_t cap) {
    size_t total = IADCS_UDP_HEADER + len + 4u;
    if (len > IADCS_MAX_PAYLOAD) return IADCS_E_OVERSIZE;
    if (cap < total) return IADCS_E_BUFFER;
    out[0] = IADCS_UDP_VERSION;
    out[1] = h->flags;
    iadcs_put_u16(out + 2, h->seq);
    iadcs_put_u64(out + 4, h->sim_time_ns);
    iadcs_put_u16(out + 12, h->id);
    iadcs_put_u16(out + 14, (uint16_t)len);
    if (len) memcpy(out + IADCS_UDP_HEADER, payload, len);
    iadcs_put_u32(out + IADCS_UDP_HEADER + len, iadcs_crc32c(out, IADCS_UDP_HEADER + len));
    return (int)total;
}

int iadcs_udp_decode(const uint8_t *d, size_t n, iadcs_udp_header_t *h, const uint8_t **payload, size_t *len) {
    size_t plen, total;
    if (n > IADCS_UDP_MAX_FRAME) return IADCS_E_OVERSIZE;
    if (n < IADCS_UDP_HEADER + 4u) return IADCS_E_TRUNCATED;
    plen = iadcs_get_u16(d + 14);
    if (plen > IADCS_MAX_PAYLOAD) return IADCS_E_OVERSIZE;
    total = IADCS_UDP_HEADER + plen + 4u;
    if (n < total) return IADCS_E_TRUNCATED;
    if (n > total) return IADCS_E_LENGTH;
    if (iadcs_crc32c(d, total - 4u) != iadcs_get_u32(d + total - 4u)) return IADCS_E_CRC;
    if (d[0] != IADCS_UDP_VERSION) return IADCS_E_VERSION;
    if (d[1] & 0xF8u) return IADCS_E_FLAGS;
    h->flags = d[1];
    h->seq = iadcs_get_u16(d + 2);
    h->sim_time_ns = iadcs_get_u64(d + 4);
    h->id = iadcs_get_u16(d + 12);
    *payload = d + IADCS_UDP_HEADER;
    *len = plen;
    return IADCS_OK;
}

uint32_t iadcs_can_id(uint8_t kind, uint16_t id, uint8_t node) {
    uint32_t prio = (kind == IADCS_KIND_ERROR) ? 2u : (kind == IADCS_KIND_TELEMETRY) ? 5u : 3u;
    return (prio << 26) | ((uint32_t)(kind & 3u) << 24) | ((uint32_t)id << 8) | node;
}
