#define _POSIX_C_SOURCE 200809L
/* Reads commands on stdin, one per line, and answers one line each on stdout:
 *   R <hex>                 a UART wire frame from Rust: deframe, unpack, print the values,
 *                           pack again, re-frame:        OK <hex frame> | <values>
 *   U <hex>                 the same for a UDP datagram (header kept)
 *   S <kind> <id> <seed>    C fills the payload struct from the sample hash, packs and frames it
 *   I <kind> <id> <node>    the CAN id of a single-frame message
 * Errors: ERR <code>. Values: integers in decimal, floats as their IEEE bits (0x%08X). */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../iadcs.h"
#include "harness.h"

static size_t unhex(const char *s, uint8_t *out, size_t cap) {
    size_t n = 0;
    while (*s && n < cap) {
        unsigned v;
        while (*s == ' ') s++;
        if (!*s || *s == '\n' || sscanf(s, "%2x", &v) != 1) break;
        out[n++] = (uint8_t)v;
        s += 2;
    }
    return n;
}

static void puthex(const uint8_t *b, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) printf("%02X", b[i]);
}

static int payload_roundtrip(uint8_t kind, uint16_t id, const uint8_t *p, size_t len, uint8_t *out, FILE *vals) {
    int size = iadcs_payload_size(kind, id);
    int type;
    if (size < 0) return size;
    if ((size_t)size != len) return IADCS_E_LENGTH;
    type = payload_type(kind, id);
    if (type == -1) return 0;
    return roundtrip(type, p, len, out, vals);
}

int main(void) {
    static char line[4096];
    static uint8_t in[2048], out[2048], frame[2048];
    static char vals[8192];
    while (fgets(line, sizeof line, stdin)) {
        FILE *v;
        vals[0] = 0;
        v = fmemopen(vals, sizeof vals, "w");
        int r = IADCS_E_UNKNOWN, n = 0;
        if (!v) return 2;
        if (line[0] == 'R') {
            size_t len = unhex(line + 2, in, sizeof in), i;
            iadcs_uart_rx_t rx;
            iadcs_frame_t f;
            iadcs_uart_rx_init(&rx);
            r = IADCS_E_TRUNCATED;
            for (i = 0; i < len; i++) {
                int x = iadcs_uart_rx_push(&rx, in[i], &f);
                if (x < 0) { r = x; break; }
                if (x == 1) {
                    r = payload_roundtrip(f.kind, f.id, f.payload, f.len, out, v);
                    if (r >= 0) r = n = iadcs_uart_encode(f.kind, f.id, out, (size_t)r, frame, sizeof frame);
                    break;
                }
            }
        } else if (line[0] == 'U') {
            size_t len = unhex(line + 2, in, sizeof in), plen;
            iadcs_udp_header_t h;
            const uint8_t *p;
            r = iadcs_udp_decode(in, len, &h, &p, &plen);
            if (r == IADCS_OK) {
                r = (h.flags & IADCS_UDP_FLAG_SIM) ? IADCS_E_FLAGS : payload_roundtrip(h.flags & 3u, h.id, p, plen, out, v);
                if (r >= 0) r = n = iadcs_udp_encode(&h, out, (size_t)r, frame, sizeof frame);
            }
        } else if (line[0] == 'S') {
            unsigned kind, id, seed;
            if (sscanf(line + 2, "%u %x %u", &kind, &id, &seed) == 3) {
                int type = payload_type((uint8_t)kind, (uint16_t)id), plen = 0;
                if (type >= 0) plen = sample(type, seed, out, v);
                r = (type == -2) ? IADCS_E_UNKNOWN : plen;
                if (r >= 0) r = n = iadcs_uart_encode((uint8_t)kind, (uint16_t)id, out, (size_t)plen, frame, sizeof frame);
            }
        } else if (line[0] == 'I') {
            unsigned kind, id, node;
            if (sscanf(line + 2, "%u %x %x", &kind, &id, &node) == 3) {
                fclose(v);
                printf("OK %08" PRIX32 "\n", iadcs_can_id((uint8_t)kind, (uint16_t)id, (uint8_t)node));
                continue;
            }
        }
        fclose(v);
        if (r < 0) {
            printf("ERR %d\n", r);
        } else {
            printf("OK ");
            puthex(frame, (size_t)n);
            printf(" |%s\n", vals);
        }
    }
    return 0;
}
