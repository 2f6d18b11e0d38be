/* SPDX-License-Identifier: MIT */
/* mcq_out.c - fixed-point twin of mc_out: clamp, then the 16-bit offset-binary DAC code (0x8000 =
 * 0 V, LSB = 20/65536 V; see mc_out.h); contract in mcq_out.h. */
#include "mcq_out.h"

#include <stdbool.h>
#include "mcq_math.h"

int32_t mcq_out_clamp_q24(int32_t u_q24, int32_t limit_q24)
{
    if (u_q24 > limit_q24) {
        return limit_q24;
    }
    if (u_q24 < -limit_q24) {
        return -limit_q24;
    }
    return u_q24;
}

uint16_t mcq_out_dac_code(int32_t u_q24)
{
    const bool neg = u_q24 < 0;
    const uint32_t m = neg ? (0u - (uint32_t)u_q24) : (uint32_t)u_q24; /* <= 2^31 */
    /* floor((m + 2560) / 5120) = floor(floor((m + 2560) / 1024) / 5), in
     * 32-bit words: m + 2560 < 2^32. */
    const uint32_t y = (m + 2560u) >> 10; /* < 2^22 */
    if (y >= 262144u) { /* 2^18 */
        return neg ? 0u : 65535u; /* |u| >= 256 V: off >= 52428, saturated */
    }
    /* floor(y / 5) = floor(y 52429 / 2^18) for y < 2^18: 52429 =
     * (2^18 + 1)/5, so the product is y/5 + y/(5 2^18) and the excess
     * stays below 1/5, the smallest gap to the next integer. One 32x16
     * product. */
    const uint32_t off = (uint32_t)(mcq_mul_u32_u16(y, 52429u) >> 18);
    if (neg) {
        return (off >= 32768u) ? 0u : (uint16_t)(32768u - off);
    }
    return (off >= 32767u) ? 65535u : (uint16_t)(32768u + off);
}

int32_t mcq_out_dac_q24(uint16_t code)
{
    return ((int32_t)code - 32768) * 5120;
}
