#include "mcq_math.h"

int32_t mcq_sat_s32(int64_t x)
{
    if (x > INT32_MAX) {
        return INT32_MAX;
    }
    if (x < INT32_MIN) {
        return INT32_MIN;
    }
    return (int32_t)x;
}

/* |x| as unsigned, defined for INT64_MIN too. */
static uint64_t mag_s64(int64_t x)
{
    return (x < 0) ? ((uint64_t)(-(x + 1)) + 1u) : (uint64_t)x;
}

/* Apply a sign to a magnitude, saturating to +/-(2^63 - 1). */
static int64_t signed_sat(uint64_t m, bool neg)
{
    const uint64_t ms = (m > (uint64_t)INT64_MAX) ? (uint64_t)INT64_MAX : m;
    return neg ? -(int64_t)ms : (int64_t)ms;
}

int64_t mcq_rshift_round_s64(int64_t x, unsigned sh)
{
    const uint64_t m = mag_s64(x);
    /* m <= 2^63, so m + 2^(sh-1) <= 2^63 + 2^61 cannot wrap. */
    const unsigned sh_half = sh - 1u;
    const uint64_t half = (uint64_t)1u << sh_half;
    const uint64_t r = (m + half) >> sh;
    return signed_sat(r, x < 0);
}

int64_t mcq_mul_s64_s32_rshift(int64_t a, int32_t b, unsigned sh)
{
    const bool neg = (a < 0) != (b < 0);
    const uint64_t ua = mag_s64(a);
    const uint64_t ub = (b < 0) ? (uint64_t)(-(int64_t)b) : (uint64_t)b;
    const uint64_t ph = (ua >> 32) * ub;          /* <= 2^31 * 2^31 */
    const uint64_t pl = (ua & 0xFFFFFFFFULL) * ub; /* < 2^32 * 2^31 */
    uint64_t r;
    if (sh <= 32u) {
        const unsigned up = 32u - sh;
        if (ph > ((uint64_t)INT64_MAX >> up)) {
            return signed_sat(UINT64_MAX, neg);
        }
        const unsigned sh_half = sh - 1u;
        const uint64_t half = (uint64_t)1u << sh_half;
        r = (ph << up) + ((pl + half) >> sh);
    } else {
        /* p = T 2^32 + low with low < 2^32: the low word cannot change
         * floor((p + 2^(sh-1)) / 2^sh). */
        const uint64_t t = ph + (pl >> 32);
        const unsigned sh_t = sh - 32u;
        const unsigned sh_half = sh - 33u;
        const uint64_t half = (uint64_t)1u << sh_half;
        r = (t + half) >> sh_t;
    }
    return signed_sat(r, neg);
}

int64_t mcq_mul_s64_s64_rshift(int64_t a, int64_t b, unsigned sh)
{
    const bool neg = (a < 0) != (b < 0);
    const uint64_t ua = mag_s64(a);
    const uint64_t ub = mag_s64(b);
    const uint64_t a0 = ua & 0xFFFFFFFFULL;
    const uint64_t a1 = ua >> 32;
    const uint64_t b0 = ub & 0xFFFFFFFFULL;
    const uint64_t b1 = ub >> 32;
    const uint64_t p00 = a0 * b0;
    const uint64_t p01 = a0 * b1;
    const uint64_t p10 = a1 * b0;
    const uint64_t p11 = a1 * b1;
    /* 128-bit hi:lo; a1, b1 <= 2^31, so hi < 2^62 and nothing wraps. */
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFULL) + (p10 & 0xFFFFFFFFULL);
    uint64_t lo = (p00 & 0xFFFFFFFFULL) | (mid << 32);
    uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    const unsigned sh_half = sh - 1u;
    const uint64_t half = (uint64_t)1u << sh_half;
    lo += half;
    if (lo < half) {
        hi++;
    }
    if ((hi >> sh) != 0u) {
        return signed_sat(UINT64_MAX, neg);
    }
    const unsigned up = 64u - sh;
    const uint64_t r = (hi << up) | (lo >> sh);
    return signed_sat(r, neg);
}

unsigned mcq_bit_length_u64(uint64_t x_in)
{
    uint64_t x = x_in;
    unsigned n = 0u;
    if ((x >> 32) != 0u) {
        x >>= 32;
        n += 32u;
    }
    if ((x >> 16) != 0u) {
        x >>= 16;
        n += 16u;
    }
    if ((x >> 8) != 0u) {
        x >>= 8;
        n += 8u;
    }
    if ((x >> 4) != 0u) {
        x >>= 4;
        n += 4u;
    }
    if ((x >> 2) != 0u) {
        x >>= 2;
        n += 2u;
    }
    if ((x >> 1) != 0u) {
        x >>= 1;
        n += 1u;
    }
    return n + (unsigned)x;
}

uint32_t mcq_div_q30(uint64_t num, uint64_t den)
{
    if (den == 0u) {
        return 0u;
    }
    if (num >= den) {
        return (uint32_t)1u << 30;
    }
    /* Shift so the divisor is below 2^31: the remainder then fits 32 bits. */
    const unsigned k = mcq_bit_length_u64(den >> 31);
    const uint32_t d = (uint32_t)(den >> k);
    uint32_t r = (uint32_t)(num >> k);
    uint32_t q = 0u;
    for (unsigned i = 0u; i < 31u; ++i) {
        r <<= 1;
        q <<= 1;
        if (r >= d) {
            r -= d;
            q |= 1u;
        }
    }
    /* q = floor(2^31 num / den) < 2^31; halve with rounding. */
    return (q + 1u) >> 1;
}

/* sin(pi x / 2) for x = f / 2^30 in [0, 1], Q30 in and out. */
static int64_t sin_quarter_q30(int64_t f)
{
    /* c_k = round(2^30 (pi/2)^(2k+1) / (2k+1)!), k = 0..6. */
    static const int64_t sin_coef_q30[7] = {1686629713, 693598668, 85569306, 5026995,
                                            172272,     3864,      61};
    const int64_t x2 = mcq_rshift_round_s64(f * f, 30);
    int64_t y = sin_coef_q30[6];
    for (int k = 5; k >= 0; --k) {
        y = sin_coef_q30[k] - mcq_rshift_round_s64(y * x2, 30);
    }
    return mcq_rshift_round_s64(y * f, 30);
}

int32_t mcq_sin_q30(uint32_t phase_q32)
{
    const uint32_t quadrant = phase_q32 >> 30;
    const uint32_t f_u = phase_q32 & 0x3FFFFFFFu;
    int64_t f = (int64_t)f_u;
    if ((quadrant == 1u) || (quadrant == 3u)) {
        f = MCQ_ONE_Q30 - f; /* sin(pi/2 + y) = sin(pi/2 - y) */
    }
    int64_t s = sin_quarter_q30(f);
    /* The rounded coefficients overshoot 1 by one LSB at a quarter turn. */
    s = (s > MCQ_ONE_Q30) ? MCQ_ONE_Q30 : ((s < 0) ? 0 : s);
    return (int32_t)((quadrant >= 2u) ? -s : s);
}

int32_t mcq_cos_q30(uint32_t phase_q32)
{
    return mcq_sin_q30(phase_q32 + ((uint32_t)1u << 30)); /* wraps modulo 2^32 */
}

bool mcq_muldiv_u64(uint64_t a, uint64_t b, uint64_t c, uint64_t max, uint64_t *out)
{
    if (c == 0u) {
        return false;
    }
    const uint64_t a0 = a & 0xFFFFFFFFULL;
    const uint64_t a1 = a >> 32;
    const uint64_t b0 = b & 0xFFFFFFFFULL;
    const uint64_t b1 = b >> 32;
    const uint64_t p00 = a0 * b0;
    const uint64_t p01 = a0 * b1;
    const uint64_t p10 = a1 * b0;
    const uint64_t p11 = a1 * b1;
    /* 128-bit sum hi:lo of p11 2^64 + (p01 + p10) 2^32 + p00. */
    const uint64_t mid = (p00 >> 32) + (p01 & 0xFFFFFFFFULL) + (p10 & 0xFFFFFFFFULL);
    uint64_t lo = (p00 & 0xFFFFFFFFULL) | (mid << 32);
    uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    /* + c/2 for round-half-up. */
    const uint64_t half = c >> 1;
    lo += half;
    if (lo < half) {
        hi++;
    }
    if (hi >= c) {
        return false; /* quotient >= 2^64 */
    }
    uint64_t r = hi;
    uint64_t q = 0u;
    for (int i = 63; i >= 0; --i) {
        const bool carry = (r >> 63) != 0u;
        r = (r << 1) | (lo >> 63);
        lo <<= 1;
        q <<= 1;
        if (carry || (r >= c)) {
            r -= c;
            q |= 1u;
        }
    }
    if (q > max) {
        return false;
    }
    *out = q;
    return true;
}
