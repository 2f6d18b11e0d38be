/* SPDX-License-Identifier: MIT */
/* encoder.c - incremental encoder model: quantisation and seeded noise; contract in encoder.h. */
#include "encoder.h"

#include <math.h>

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double sim_uniform(uint64_t *state)
{
    return (double)(splitmix64(state) >> 11) * (1.0 / 9007199254740992.0);
}

double encoder_gauss(uint64_t *state)
{
    /* Box-Muller; u1 in (0, 1] keeps log finite. */
    const double u1 = 1.0 - sim_uniform(state);
    const double u2 = sim_uniform(state);
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

int encoder_init(encoder_t *enc, uint32_t counts_per_rev, double noise_rms_counts,
                 uint64_t seed)
{
    if (counts_per_rev < 4u || !isfinite(noise_rms_counts) || noise_rms_counts < 0.0) {
        return -1;
    }
    enc->counts_per_rev = counts_per_rev;
    enc->rad_per_count = 6.283185307179586 / (double)counts_per_rev;
    enc->noise_rms_counts = noise_rms_counts;
    enc->rng = seed;
    return 0;
}

int32_t encoder_read_any(encoder_t *enc, double theta_rad)
{
    double c = theta_rad / enc->rad_per_count;
    if (enc->noise_rms_counts > 0.0) {
        c += enc->noise_rms_counts * encoder_gauss(&enc->rng);
    }
    /* floor(c) through the integer conversion where that is exact (|c| < 2^62;
     * the generic x86-64 build has no rounding instruction, and this is
     * once per tick), the library's elsewhere (NaN included). */
    if (fabs(c) < 4.611686018427388e18) {
        const double t = (double)(int64_t)c; /* towards zero */
        c = (t > c) ? t - 1.0 : t;
    } else {
        c = floor(c);
    }
    if (c > 2147483647.0) {
        return INT32_MAX;
    }
    if (c < -2147483648.0) {
        return INT32_MIN;
    }
    return (int32_t)c;
}
