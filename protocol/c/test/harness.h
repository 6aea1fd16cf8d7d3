/* Test harness of protocol/c (driven by protocol/tests/c_interop.rs). */
#ifndef HARNESS_H
#define HARNESS_H
#include <stdint.h>
#include <stdio.h>

/* The Rust crate's sample hash (layout::sample): same input -> same values. */
static inline uint32_t mix(uint32_t seed, uint32_t k) {
    uint32_t x = (seed * 0x9E3779B9u) ^ (k * 0x85EBCA6Bu);
    x ^= x >> 16;
    x *= 0x7FEB352Du;
    x ^= x >> 15;
    x *= 0x846CA68Bu;
    return x ^ (x >> 16);
}

/* generated (harness_gen.c) */
int payload_type(uint8_t kind, uint16_t id);
int roundtrip(int type, const uint8_t *in, size_t len, uint8_t *out, FILE *o);
int sample(int type, uint32_t seed, uint8_t *out, FILE *o);
#endif
