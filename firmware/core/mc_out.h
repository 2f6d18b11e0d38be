/* SPDX-License-Identifier: MIT */
/*
 * mc_out.h - output stage: clamp to the servo-amplifier range, then code
 * for a 16-bit bipolar DAC.
 *
 * DAC coding: offset binary over [-10 V, +10 V): one LSB = 20/65536 V
 * (0.305 mV); code = round((u + 10) / LSB) saturated to [0, 65535], so
 * 0 V -> 0x8000, -10 V -> 0x0000 and +10 V saturates to 0xFFFF
 * (+9.99969 V). The AD5761R-class parts the MCU port drives use this
 * straight-binary bipolar format.
 */
#ifndef MC_OUT_H
#define MC_OUT_H

#include <math.h>
#include <stdint.h>

#define MC_DAC_CODE_ZERO 0x8000u
#define MC_DAC_FULL_SCALE_V 10.0f
#define MC_DAC_LSB_V (20.0f / 65536.0f)

/* The clamp and the coding run once per tick: inline (a call cost about
 * as much as their bodies, tools/bench_pil.sh). */

/* Clamp u to [-limit, +limit]. A NaN input gives 0 V (the safe output). */
static inline float mc_out_clamp_v(float u_v, float limit_v)
{
    if (isnan(u_v) != 0) {
        return 0.0f;
    }
    if (u_v > limit_v) {
        return limit_v;
    }
    if (u_v < -limit_v) {
        return -limit_v;
    }
    return u_v;
}

/* Volts to DAC code as documented above. NaN gives MC_DAC_CODE_ZERO. */
static inline uint16_t mc_out_dac_code(float u_v)
{
    /* (u + 10) * 65536 / 20 = u * 3276.8 + 32768; clamp before converting
     * so the float-to-int conversion is always in range (NaN in, NaN c). */
    const float c = (u_v * (65536.0f / 20.0f)) + 32768.0f;
    if (!(c >= 0.5f)) {
        return (c < 0.5f) ? 0u : (uint16_t)MC_DAC_CODE_ZERO;
    }
    if (c >= 65535.0f) {
        return 65535u;
    }
    /* lroundf(c) without the library call (once per tick): for 0.5 <= c <
     * 65535, c + 0.5 is exact or, crossing a power of two, rounds without
     * crossing an integer, so truncating it rounds half away from zero:
     * the same code as lroundf for every float (checked exhaustively;
     * test_out_dac_code_rounds_as_lroundf). Below 0.5 lroundf gives 0. */
    return (uint16_t)(uint32_t)(c + 0.5f);
}

/* Inverse of mc_out_dac_code: the voltage a code produces. */
float mc_out_dac_volts(uint16_t code);

#endif /* MC_OUT_H */
