/* SPDX-License-Identifier: MIT */
/* mc_out.c - output stage: clamp to the servo-amplifier range, then code for a 16-bit bipolar DAC;
 * contract in mc_out.h. */
#include "mc_out.h"

#include <math.h>

float mc_out_clamp_v(float u_v, float limit_v)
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

uint16_t mc_out_dac_code(float u_v)
{
    /* (u + 10) * 65536 / 20 = u * 3276.8 + 32768; clamp before converting
     * so the float-to-int conversion is always in range (NaN in, NaN c). */
    const float c = u_v * (65536.0f / 20.0f) + 32768.0f;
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

float mc_out_dac_volts(uint16_t code)
{
    return ((float)code - 32768.0f) * MC_DAC_LSB_V;
}
