/* SPDX-License-Identifier: MIT */
/*
 * mcq_math.h - integer helpers of the fixed-point control path.
 *
 * Everything here is pure integer C99: no float type, no division operator
 * in the functions the 1 ms tick calls (a Cortex-M0 has neither an FPU nor
 * a divide instruction), no signed overflow and no shift of a negative
 * value. Rounding is "half away from zero" throughout (the rounding of
 * lroundf, which the float path uses), done on magnitudes so it is
 * symmetric in sign. Every narrowing saturates.
 *
 * The helpers the tick calls are static inline: every call site passes a
 * constant shift, and only inlined does the compiler turn the variable
 * 64-bit shifts into fixed ones (on a Cortex-M3 a 64-bit shift by a
 * variable amount is about 10 instructions, by a constant 2 or 3). Their
 * products are 32x32->64 (mcq_mul_u32_u32): UMULL on ARMv7-M, four 16x16
 * MULS on ARMv6-M, never a 64x64 multiply helper.
 */
#ifndef MCQ_MATH_H
#define MCQ_MATH_H

#include <stdbool.h>
#include <stdint.h>

/* 2*pi in Q40: round(2 pi 2^40), relative error 4e-14. 43 bits, so
 * 2 pi 1e6 (Q40) still fits 64 bits for the configuration-time muldivs. */
#define MCQ_TWO_PI_Q40 6908435304715ULL
/* 1.0 in Q30 (2^30), signed 64-bit. */
#define MCQ_ONE_Q30 1073741824LL

/* a * b, exact, from four 16x16->32 products (portable C; the ARMv6-M
 * form of mcq_mul_u32_u32, and tested against it on the host). Cannot
 * overflow: each column sum below is under 2^32. */
static inline uint64_t mcq_mul_u32_u32_halves(uint32_t a, uint32_t b)
{
    const uint32_t a0 = a & 0xFFFFu;
    const uint32_t a1 = a >> 16;
    const uint32_t b0 = b & 0xFFFFu;
    const uint32_t b1 = b >> 16;
    const uint32_t p00 = a0 * b0;
    const uint32_t t = (a0 * b1) + (p00 >> 16);     /* <= (2^16 - 1)^2 + 2^16 - 1 */
    const uint32_t w = (t & 0xFFFFu) + (a1 * b0);   /* < 2^16 + (2^16 - 1)^2 */
    const uint32_t hi = (a1 * b1) + (t >> 16) + (w >> 16);
    const uint32_t lo = (w << 16) | (p00 & 0xFFFFu);
    return ((uint64_t)hi << 32) | lo;
}

/* 1 where mcq_mul_u32_u32 is the four-MULS form (ARMv6-M), so that a
 * product known to be 0 is worth a branch to skip. */
#ifndef MCQ_MUL_U32_IS_SLOW /* a test sets it to run the ARMv6-M branch on the host */
#if defined(__ARM_ARCH_6M__)
#define MCQ_MUL_U32_IS_SLOW 1
#else
#define MCQ_MUL_U32_IS_SLOW 0
#endif
#endif

#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
/* The four 16x16 products of mcq_mul_u32_u32_halves on ARMv6-M in 18
 * instructions, five low registers and no memory; gcc makes 24 of the C
 * form (each half split by two shifts, values moved through spare
 * registers), and the tick forms 25 (paper) to 120 (robust) of these
 * products. mid = a0 b1 + a1 b0 may carry out of 32 bits; that carry is
 * worth 2^48, i.e. 2^16 in the high word. The same column sums as the
 * C form; checked on the target by the PIL cases (tests/pil: the M0
 * image's sweep rows against host_sim's native products). */
static inline uint64_t mcq_mul_u32_u32_v6m(uint32_t a, uint32_t b)
{
    uint32_t ah = a;
    uint32_t bh = b;
    uint32_t al;
    uint32_t lo;
    uint32_t t;
    __asm__(".syntax unified\n\t"
            "uxth %[al], %[ah]\n\t"        /* al = a0 */
            "lsrs %[ah], %[ah], #16\n\t"   /* ah = a1 */
            "uxth %[lo], %[bh]\n\t"        /* lo = b0 */
            "lsrs %[bh], %[bh], #16\n\t"   /* bh = b1 */
            "movs %[t], %[lo]\n\t"         /* t = b0 */
            "muls %[lo], %[al]\n\t"        /* lo = a0 b0 */
            "muls %[al], %[bh]\n\t"        /* al = a0 b1 */
            "muls %[t], %[ah]\n\t"         /* t = a1 b0 */
            "muls %[bh], %[ah]\n\t"        /* bh = a1 b1 */
            "movs %[ah], #0\n\t"
            "adds %[al], %[al], %[t]\n\t"  /* al = mid mod 2^32, C = carry */
            "adcs %[ah], %[ah]\n\t"        /* ah = carry */
            "lsls %[ah], %[ah], #16\n\t"
            "lsls %[t], %[al], #16\n\t"    /* low half of mid, in place */
            "lsrs %[al], %[al], #16\n\t"
            "adds %[al], %[al], %[ah]\n\t" /* high part of mid, < 2^17 */
            "adds %[lo], %[lo], %[t]\n\t"
            "adcs %[bh], %[al]\n\t"        /* no carry out: a b < 2^64 */
            : [ah] "+&l"(ah), [bh] "+&l"(bh), [al] "=&l"(al), [lo] "=&l"(lo), [t] "=&l"(t)
            :
            : "cc");
    return ((uint64_t)bh << 32) | lo;
}
#endif

/* a * b, exact (the full 64-bit product of two 32-bit words). On ARMv6-M
 * (no 32x32->64 instruction) the four-MULS form, inline: cheaper than a
 * call of the runtime's general 64x64 __aeabi_lmul; elsewhere the
 * compiler's widening multiply (UMULL on ARMv7-M). Cannot overflow. */
static inline uint64_t mcq_mul_u32_u32(uint32_t a, uint32_t b)
{
#if defined(__ARM_ARCH_6M__) && defined(__GNUC__)
    return mcq_mul_u32_u32_v6m(a, b);
#elif defined(__ARM_ARCH_6M__)
    return mcq_mul_u32_u32_halves(a, b);
#else
    return (uint64_t)a * b;
#endif
}

/* a * b for b < 2^16, exact: two MULS where mcq_mul_u32_u32 is four
 * (the product of a's high half is shifted into place), the widening
 * multiply elsewhere. b >= 2^16 is a contract violation (the high half of
 * b would be lost). Cannot overflow: both partial products are below
 * 2^32 and their sum below 2^48. */
static inline uint64_t mcq_mul_u32_u16(uint32_t a, uint32_t b16)
{
#if MCQ_MUL_U32_IS_SLOW
    const uint32_t lo = (a & 0xFFFFu) * b16;
    const uint32_t hi = (a >> 16) * b16;
    return ((uint64_t)hi << 16) + lo;
#else
    return (uint64_t)a * b16;
#endif
}

/* Number of leading zero bits of x, x != 0 (32 for 0). CLZ where the
 * instruction exists, otherwise a fixed 5-step binary search, no loop. */
static inline unsigned mcq_clz_u32(uint32_t x_in)
{
#if defined(__GNUC__) && defined(__ARM_FEATURE_CLZ)
    return (x_in == 0u) ? 32u : (unsigned)__builtin_clz(x_in);
#else
    uint32_t x = x_in;
    unsigned n = 0u;
    if (x == 0u) {
        return 32u;
    }
    if ((x >> 16) == 0u) {
        n += 16u;
        x <<= 16;
    }
    if ((x >> 24) == 0u) {
        n += 8u;
        x <<= 8;
    }
    if ((x >> 28) == 0u) {
        n += 4u;
        x <<= 4;
    }
    /* The last two steps from the top nibble (non-zero here): a 16-byte
     * table instead of two more tests and shifts. */
    static const uint8_t clz_nibble[16] = {4u, 3u, 2u, 2u, 1u, 1u, 1u, 1u,
                                           0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u};
    return n + clz_nibble[x >> 28];
#endif
}

/* Saturate to int32. */
static inline int32_t mcq_sat_s32(int64_t x)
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
static inline uint64_t mcq_mag_s64(int64_t x)
{
    /* the conversion is modulo 2^64, so 0 - it is |x|, 2^63 for INT64_MIN */
    return (x < 0) ? (0u - (uint64_t)x) : (uint64_t)x;
}

/* A magnitude with a sign, saturated to +/-(2^63 - 1). */
static inline int64_t mcq_signed_sat(uint64_t m, bool neg)
{
    const uint64_t ms = (m > (uint64_t)INT64_MAX) ? (uint64_t)INT64_MAX : m;
    return neg ? -(int64_t)ms : (int64_t)ms;
}

/* a + b saturated to +/-(2^63 - 1): a sum beyond either bound, the
 * exact sum -2^63 included, gives the bound, so -2^63 is returned only
 * for a = -2^63 and b = 0 (a itself). Portable form, two comparisons: the
 * reference of mcq_add_sat_s64. */
static inline int64_t mcq_add_sat_s64_c(int64_t a, int64_t b)
{
    if ((b > 0) && (a > (INT64_MAX - b))) {
        return INT64_MAX;
    }
    if ((b < 0) && (a < (-INT64_MAX - b))) {
        return -INT64_MAX;
    }
    return a + b;
}

/* a + b saturated to +/-(2^63 - 1), the same integer as
 * mcq_add_sat_s64_c. On ARMv7-M (Thumb-2, GCC) the sum is ADDS/ADCS and
 * one branch on the overflow flag (the portable form's two 64-bit
 * comparisons cost about 12 instructions, this 5 to 8): a wrapped sum
 * becomes 2^63 - 1 or -2^63 by the sign of b (= a's), and -2^63 (wrapped,
 * or the exact sum with b < 0) becomes -(2^63 - 1). Not on ARMv6-M: there the
 * assembly's register constraints cost the robust tick more than the
 * comparisons (7,279 -> 7,354 instructions at the maximum). Tested
 * against the portable form and exact sums (test_mcq_math on the host,
 * pil_m3_mul_check on the target). */
static inline int64_t mcq_add_sat_s64(int64_t a, int64_t b)
{
#if defined(__GNUC__) && defined(__thumb2__)
    uint32_t lo = (uint32_t)(uint64_t)a;
    uint32_t hi = (uint32_t)((uint64_t)a >> 32);
    uint32_t t = (uint32_t)((uint64_t)b >> 32);
    __asm__(".syntax unified\n\t"
            "adds %[lo], %[lo], %[bl]\n\t"
            "adcs %[hi], %[hi], %[t]\n\t"
            "bvc 1f\n\t"
            "asrs %[t], %[t], #31\n\t"    /* 0 or -1: the sign of b */
            "mvns %[lo], %[t]\n\t"        /* 2^32 - 1 or 0 */
            "lsrs %[hi], %[lo], #1\n\t"
            "lsls %[t], %[t], #31\n\t"
            "eors %[hi], %[hi], %[t]\n\t" /* 0x7FFFFFFF or 0x80000000 */
            "1:\n\t"
            : [lo] "+&r"(lo), [hi] "+&r"(hi), [t] "+&r"(t)
            : [bl] "r"((uint32_t)(uint64_t)b)
            : "cc");
    if ((hi == 0x80000000u) && (lo == 0u) && (b != 0)) {
        lo = 1u; /* -2^63 -> -(2^63 - 1); a = -2^63 plus 0 stays a, as in the portable form */
    }
    /* below 2^63 as a magnitude or a two's-complement negative: GCC
     * converts modulo 2^64; through a named uint64_t (MISRA 10.8) */
    const uint64_t r = ((uint64_t)hi << 32) | lo;
    return (int64_t)r;
#else
    return mcq_add_sat_s64_c(a, b);
#endif
}

/* round(x / 2^sh), half away from zero, 1 <= sh <= 62. Exact; saturates
 * only for x = INT64_MIN with sh = 1 (2^62 fits, so never in practice).
 * m <= 2^63, so m + 2^(sh-1) <= 2^63 + 2^61 cannot wrap. */
static inline int64_t mcq_rshift_round_s64(int64_t x, unsigned sh)
{
    const uint64_t m = mcq_mag_s64(x);
    const unsigned sh_half = sh - 1u;
    const uint64_t half = (uint64_t)1u << sh_half;
    return mcq_signed_sat((m + half) >> sh, x < 0);
}

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62, for two
 * 32-bit operands. Scaling: the exact 62-bit product of the magnitudes
 * (one 32x32->64 product), so the result is exactly rounded; |result| <=
 * 2^62 / 2^sh always fits. Cannot overflow. */
static inline int64_t mcq_mul_s32_s32_rshift(int32_t a, int32_t b, unsigned sh)
{
    const uint32_t ua = (a < 0) ? (0u - (uint32_t)a) : (uint32_t)a; /* <= 2^31 */
    const uint32_t ub = (b < 0) ? (0u - (uint32_t)b) : (uint32_t)b;
    const unsigned sh_half = sh - 1u;
    const uint64_t half = (uint64_t)1u << sh_half;
    const uint64_t m = (mcq_mul_u32_u32(ua, ub) + half) >> sh;
    const int64_t r = (int64_t)m;
    return ((a < 0) != (b < 0)) ? -r : r;
}

/* 1 on an ARM core with UMULL (ARMv7-M) under GCC: there the 64-bit
 * products below are forced inline at every call site (MCQ_INLINE_FAST).
 * gcc kept out-of-line copies of some in the robust step; inlined, the
 * Cortex-M3 robust tick's maximum fell 2,641 -> 2,551 instructions (with
 * the step's sq_v2), its median rose 1,569 -> 1,615 (branch cost7). Not
 * on ARMv6-M, whose 32 KiB image has no room for it (a forced inline
 * 64x64 product would not fit), nor on the host. */
#if defined(__GNUC__) && defined(__arm__) && (MCQ_MUL_U32_IS_SLOW == 0)
#define MCQ_ARM_UMULL_INLINE 1
#define MCQ_INLINE_FAST __attribute__((always_inline)) static inline
#else
#define MCQ_ARM_UMULL_INLINE 0
#define MCQ_INLINE_FAST static inline
#endif

/* round(a * b / 2^sh), half up, for unsigned operands, 1 <= sh <= 63.
 * Scaling: the exact 96-bit product is formed from the two 32-bit halves
 * of a times b (two 32x32->64 products), so the result is exactly
 * rounded. Overflow: saturates to 2^63 - 1 when the rounded result does
 * not fit 63 bits (only possible for sh <= 32), so it always converts to
 * int64 as it is. */
MCQ_INLINE_FAST uint64_t mcq_mul_u64_u32_rshift(uint64_t a, uint32_t b, unsigned sh)
{
    const uint32_t ah = (uint32_t)(a >> 32);
    /* A zero high word has a zero product: skipped where a product is
     * four MULS (an operand below 2^32 then costs one product); on a
     * core with UMULL the test would cost more than it saves. */
    const uint64_t ph = ((MCQ_MUL_U32_IS_SLOW != 0) && (ah == 0u)) ? 0u : mcq_mul_u32_u32(ah, b); /* <= 2^64 - 2^33 + 1 */
    const uint64_t pl = mcq_mul_u32_u32((uint32_t)a, b);
    if (sh <= 32u) {
        const unsigned up = 32u - sh;
        if (ph > ((uint64_t)INT64_MAX >> up)) {
            return (uint64_t)INT64_MAX;
        }
        /* ph 2^up <= 2^63 - 2^up and the low part < 2^63: no wrap. */
        const unsigned sh_half = sh - 1u;
        const uint64_t half = (uint64_t)1u << sh_half;
        const uint64_t r = (ph << up) + ((pl + half) >> sh); /* pl + half cannot wrap */
        return (r > (uint64_t)INT64_MAX) ? (uint64_t)INT64_MAX : r;
    }
    /* p = T 2^32 + low with low < 2^32: the low word cannot change
     * floor((p + 2^(sh-1)) / 2^sh). T <= 2^64 - 2^32 and the half
     * <= 2^30, so the sum does not wrap and the result is below 2^63. */
    const uint64_t t = ph + (pl >> 32);
    const unsigned sh_t = sh - 32u;
    const unsigned sh_half = sh - 33u;
    const uint64_t half = (uint64_t)1u << sh_half;
    return (t + half) >> sh_t;
}

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62.
 * Scaling: the exact product of the magnitudes |a| |b| (|b| <= 2^31) by
 * mcq_mul_u64_u32_rshift, so the result is exactly rounded. Overflow:
 * saturates to [-(2^63-1), 2^63-1] when the rounded result does not
 * fit. */
MCQ_INLINE_FAST int64_t mcq_mul_s64_s32_rshift(int64_t a, int32_t b, unsigned sh)
{
    const uint32_t ub = (b < 0) ? (0u - (uint32_t)b) : (uint32_t)b;
    const int64_t m = (int64_t)mcq_mul_u64_u32_rshift(mcq_mag_s64(a), ub, sh);
    return ((a < 0) != (b < 0)) ? -m : m;
}

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62, for two
 * 64-bit operands (the robust controller's int64 gains times int64
 * states). Scaling: the full 126-bit product of the magnitudes is formed
 * in four 32-bit words w3:w2:w1:w0 from at most four 32x32->64 products;
 * a product whose high operand word is 0 is skipped (its value is 0), so
 * an operand below 2^32 costs two products and two such operands one.
 * Rounding: floor(|a b| / 2^sh) plus bit sh-1 of |a b|, which is exactly
 * floor((|a b| + 2^(sh-1)) / 2^sh), so the result is exactly rounded.
 * The shift works on 32-bit words (one instruction per word shift on
 * ARMv6-M/ARMv7-M, also for a variable sh, where a 64-bit variable shift
 * is a dozen). Overflow: saturates to +/-(2^63 - 1) when the rounded
 * result does not fit. */
MCQ_INLINE_FAST int64_t mcq_mul_s64_s64_rshift(int64_t a, int64_t b, unsigned sh)
{
    const bool neg = (a < 0) != (b < 0);
    const uint64_t ua = mcq_mag_s64(a);
    const uint64_t ub = mcq_mag_s64(b);
    const uint32_t a0 = (uint32_t)ua;
    const uint32_t a1 = (uint32_t)(ua >> 32);
    const uint32_t b0 = (uint32_t)ub;
    const uint32_t b1 = (uint32_t)(ub >> 32);
    const uint64_t p00 = mcq_mul_u32_u32(a0, b0);
    const uint32_t w0 = (uint32_t)p00;
    uint32_t w1 = (uint32_t)(p00 >> 32);
    uint32_t w2 = 0u;
    uint32_t w3 = 0u;
    /* The tests of zero words pay where a product is four MULS; with UMULL
     * the products are cheaper than the branches (and a zero word gives
     * the same words either way). */
    const bool any = (MCQ_MUL_U32_IS_SLOW == 0);
    if (any || (b1 != 0u)) {
        /* a0 b1 + w1 <= (2^32 - 1)^2 + 2^32 - 1 < 2^64 */
        const uint64_t t = mcq_mul_u32_u32(a0, b1) + w1;
        w1 = (uint32_t)t;
        w2 = (uint32_t)(t >> 32);
    }
    if (any || (a1 != 0u)) {
        const uint64_t t = mcq_mul_u32_u32(a1, b0) + w1; /* < 2^64 as above */
        w1 = (uint32_t)t;
        /* a1, b1 <= 2^31: a1 b1 <= 2^62, plus two words: no wrap */
        const uint64_t p11 = (any || (b1 != 0u)) ? mcq_mul_u32_u32(a1, b1) : 0u;
        const uint64_t u = p11 + w2 + (t >> 32);
        w2 = (uint32_t)u;
        w3 = (uint32_t)(u >> 32);
    }
    /* The words from bit 32 (sh >= 32) or bit 0 up, shifted by s in 0..31;
     * (x << 1) << (31 - s) is x << (32 - s), and 0 for s = 0. */
    const bool hi_half = (sh >= 32u);
    const uint32_t u0 = hi_half ? w1 : w0;
    const uint32_t u1 = hi_half ? w2 : w1;
    const uint32_t u2 = hi_half ? w3 : w2;
    const uint32_t over = hi_half ? 0u : w3;
    const unsigned s = sh & 31u;
    const unsigned s_up = 31u - s;
    const uint32_t q_lo = (u0 >> s) | ((u1 << 1) << s_up);
    const uint32_t q_hi = (u1 >> s) | ((u2 << 1) << s_up);
    if (((over | (u2 >> s)) != 0u) || (q_hi > 0x7FFFFFFFu)) {
        return mcq_signed_sat(UINT64_MAX, neg);
    }
    const bool rb_low = (sh <= 32u); /* bit sh-1 is in w0, else in w1 */
    const uint32_t rb_word = rb_low ? w0 : w1;
    const unsigned rb_sh = sh - (rb_low ? 1u : 33u);
    const uint32_t rb = (rb_word >> rb_sh) & 1u;
    /* q < 2^63, so q + 1 cannot wrap; 2^63 saturates */
    const uint64_t q = (((uint64_t)q_hi << 32) | q_lo) + rb;
    return mcq_signed_sat(q, neg);
}

/* round(a * b / 2^sh), half away from zero, 1 <= sh <= 62: the same
 * result as mcq_mul_s64_s64_rshift (both are exactly rounded and
 * saturate to +/-(2^63 - 1)). Where a 32x32 product is one instruction
 * (MCQ_MUL_U32_IS_SLOW 0: UMULL) it takes the 64x32 product (two UMULL)
 * when b is within +/-(2^31 - 1), the usual case for the callers' b (a
 * state or gain that is 64-bit for its range, not its typical value),
 * for one test of b's high word. On ARMv6-M it is mcq_mul_s64_s64_rshift,
 * which skips a zero high word's products itself (the test there made
 * the robust tick dearer: 7,313 -> 7,873 instructions at the maximum). */
MCQ_INLINE_FAST int64_t mcq_mul_s64_s64b_rshift(int64_t a, int64_t b, unsigned sh)
{
    if ((MCQ_MUL_U32_IS_SLOW == 0) && (b >= -(int64_t)INT32_MAX) && (b <= (int64_t)INT32_MAX)) {
        return mcq_mul_s64_s32_rshift(a, (int32_t)b, sh);
    }
    return mcq_mul_s64_s64_rshift(a, b, sh);
}

/* Number of significant bits of x (0 for 0): two mcq_clz_u32, no loop.
 * Out of line: a caller that knows x > 0 (the robust controller's J^)
 * shifts by the result minus one, and the static analyser, seeing the 0
 * case through an inline body, would take that for reachable. */
unsigned mcq_bit_length_u64(uint64_t x);

/* q = round(2^30 * num / den) for 0 <= num <= den, den > 0; q in
 * [0, 2^30]. Scaling: den (and num with it) is normalised to exactly 32
 * significant bits, d in [2^31, 2^32), by a shift (left below 2^32,
 * right above, truncating). floor(2^31 n / d) then comes from a
 * reciprocal x ~ 2^63 / d: a 256-entry table seed (8 bits) and two Newton
 * steps x' = x (2 - d x) in 32x32->64 products, every rounding downward so
 * x never exceeds 2^63 / d, then the quotient n x / 2^32 (at most 3 below
 * the true one) and at most 3 conditional remainder corrections: 7
 * products on a fixed path, no loop, no divide. Error: exactly rounded when
 * den < 2^32; above that the truncation of the normalisation adds at most
 * 1 LSB (2^-30 relative). Returns 0 for den == 0 (never in use: den = |s|
 * + gamma with gamma > 0). */
uint32_t mcq_div_q30(uint64_t num, uint64_t den);

/* sin(2 pi phase / 2^32) in Q30. Quadrant from the top two bits, then
 * the odd Taylor series of sin(pi x / 2) on x in [0, 1] through x^13
 * (truncation < 6.7e-10) in Horner form with Q30 coefficients, each step
 * a 32x32->64 product: total error <= 4 LSB of Q30 (3.7e-9) over the full
 * circle, checked on a fine grid by the unit tests. Fixed cost, no table. */
int32_t mcq_sin_q30(uint32_t phase_q32);
/* cos(2 pi phase / 2^32) = sin of the phase advanced a quarter turn. */
int32_t mcq_cos_q30(uint32_t phase_q32);

/* Configuration-time helper (not for the tick: ~128 iterations):
 * *out = round(a * b / c) with a 128-bit intermediate. Returns false,
 * leaving *out untouched, if c == 0 or the result exceeds max. */
bool mcq_muldiv_u64(uint64_t a, uint64_t b, uint64_t c, uint64_t max, uint64_t *out);

#endif /* MCQ_MATH_H */
