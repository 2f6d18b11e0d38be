/* SPDX-License-Identifier: MIT */
/*
 * encoder.h - incremental encoder model: quantisation and seeded noise.
 *
 * counts = floor(theta / q + n), q = 2 pi / counts_per_rev, n ~ N(0, sigma)
 * in counts, drawn from a seeded generator so any run replays exactly.
 * With sigma = 0 the reading is the pure quantisation of theta.
 */
#ifndef ENCODER_H
#define ENCODER_H

#include <math.h>
#include <stdint.h>

typedef struct {
    uint32_t counts_per_rev;
    double rad_per_count;
    double noise_rms_counts;
    uint64_t rng;
} encoder_t;

/* 0 on success, -1 on counts_per_rev < 4 or a negative/non-finite sigma. */
int encoder_init(encoder_t *enc, uint32_t counts_per_rev, double noise_rms_counts,
                 uint64_t seed);

/* The general reading (noise, any range; NaN as floor gives it). */
int32_t encoder_read_any(encoder_t *enc, double theta_rad);

/* counts at theta_rad, saturated to the int32 range. Inline for the noise-
 * free reading inside the int32 range, the harness's every tick: there
 * the truncation towards zero fits int32 and one step down for negative
 * non-integers is floor exactly, so the value is encoder_read_any's. */
static inline int32_t encoder_read(encoder_t *enc, double theta_rad)
{
    const double c = theta_rad / enc->rad_per_count;
    if (!(enc->noise_rms_counts > 0.0) && fabs(c) < 2147483648.0) {
        const int32_t t = (int32_t)c; /* towards zero, |t| < 2^31 */
        return ((double)t > c) ? t - 1 : t;
    }
    return encoder_read_any(enc, theta_rad);
}

/* encoder_read for an encoder without noise (noise_rms_counts 0, fixed
 * for a run: the simulator's plain loop chooses it once). */
static inline int32_t encoder_read_quant(encoder_t *enc, double theta_rad)
{
    const double c = theta_rad / enc->rad_per_count;
    if (fabs(c) < 2147483648.0) {
        const int32_t t = (int32_t)c; /* towards zero, |t| < 2^31 */
        return ((double)t > c) ? t - 1 : t;
    }
    return encoder_read_any(enc, theta_rad);
}

/* encoder_read_quant with the encoder's rad_per_count given (it must be
 * enc->rad_per_count: a loop that keeps it at hand saves the load). */
static inline int32_t encoder_read_quant_rpc(encoder_t *enc, double rad_per_count,
                                             double theta_rad)
{
    const double c = theta_rad / rad_per_count;
    if (c > -2147483648.0 && c < 2147483648.0) { /* |c| < 2^31, two compares */
        const int32_t t = (int32_t)c; /* towards zero, |t| < 2^31 */
        return ((double)t > c) ? t - 1 : t;
    }
    return encoder_read_any(enc, theta_rad);
}

/* Standard normal deviate from the encoder's generator (exposed for tests
 * and for other seeded draws in the harness). */
double encoder_gauss(uint64_t *state);

/* Uniform in [0, 1) from a splitmix64 state. */
double sim_uniform(uint64_t *state);

#endif /* ENCODER_H */
