/* SPDX-License-Identifier: MIT */
/*
 * mcq_mul_check.c - the fixed path's 32x32->64 product on the target ISA
 * (pil-m0: the ARMv6-M assembly of mcq_math.h; pil-m3: UMULL), run in
 * QEMU by CTest (pil_<tag>_mul_check, label pil). Every product is
 * compared with two independent forms: the C four-MULS form
 * (mcq_mul_u32_u32_halves) and the runtime's 64x64 multiply of the
 * zero-extended operands (__aeabi_lmul on ARMv6-M). Operands: all pairs
 * of 16 edge values (0, 1, half-word and word boundaries, carries of the
 * middle column) and 400,000 random pairs of random bit lengths; the
 * 64x32 and 64x64 products of mcq_math.h on 20,000 more against the same
 * runtime multiply where the result fits 64 bits; the 32x16 product and
 * mcq_div_q30 (exactly rounded below 2^32) on 20,000 more against the
 * runtime's multiply and divide; the saturating sum mcq_add_sat_s64
 * (assembly on ARMv7-M) against its portable form on 144 edge and 20,000
 * random pairs. Prints one line and
 * exits 0 (all equal) or 1 on the semihosting console.
 */
#include <stdint.h>
#include "mcq_math.h"
#include "semihost.h"

static uint64_t rng_state;

static uint64_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

/* A random word of random bit length (1..32 bits). */
static uint32_t rnd_word(void)
{
    const uint64_t r = rng();
    return (uint32_t)r >> ((uint32_t)(r >> 32) % 32u);
}

static void out_u32(uint32_t v)
{
    char buf[11];
    unsigned i = sizeof buf - 1u;
    uint32_t x = v;
    buf[i] = '\0';
    do {
        i--;
        buf[i] = (char)('0' + (char)(x % 10u));
        x /= 10u;
    } while ((x != 0u) && (i > 0u));
    semihost_write0(&buf[i]);
}

int main(void)
{
    static const uint32_t edge[16] = {0u,          1u,          2u,          0xFFFFu,
                                      0x10000u,    0x10001u,    0x7FFFFFFFu, 0x80000000u,
                                      0x80000001u, 0xFFFFFFFFu, 0xFFFEFFFFu, 0xFFFF0000u,
                                      0x0000FFFFu, 0x8000FFFFu, 0xFFFF8000u, 0x12345678u};
    uint32_t bad = 0u;
    uint32_t n = 0u;
    uint64_t seen = 0u; /* the products reach the top bit: the check is not of zeros */
    rng_state = 0x9E3779B97F4A7C15ull;
    for (unsigned i = 0u; i < 16u; i++) {
        for (unsigned j = 0u; j < 16u; j++) {
            const uint64_t p = mcq_mul_u32_u32(edge[i], edge[j]);
            bad += (p != mcq_mul_u32_u32_halves(edge[i], edge[j])) ? 1u : 0u;
            bad += (p != ((uint64_t)edge[i] * (uint64_t)edge[j])) ? 1u : 0u;
            seen |= p;
            n++;
        }
    }
    for (uint32_t k = 0u; k < 400000u; k++) {
        const uint32_t a = rnd_word();
        const uint32_t b = rnd_word();
        const uint64_t p = mcq_mul_u32_u32(a, b);
        bad += (p != mcq_mul_u32_u32_halves(a, b)) ? 1u : 0u;
        bad += (p != ((uint64_t)a * (uint64_t)b)) ? 1u : 0u;
        seen |= p;
        n++;
    }
    /* 64x32 and 64x64 with results below 2^64 (a below 2^32 times b, and
     * a 32-bit a times a 32-bit b in 64-bit operands), sh = 32. */
    for (uint32_t k = 0u; k < 20000u; k++) {
        const uint32_t a = rnd_word();
        const uint32_t b = rnd_word();
        const uint64_t p = (uint64_t)a * (uint64_t)b;
        const uint64_t want = (p >> 32) + ((p >> 31) & 1u);
        bad += (mcq_mul_u64_u32_rshift(a, b, 32u) != want) ? 1u : 0u;
        bad += (mcq_mul_s64_s64_rshift((int64_t)a, (int64_t)b, 32u) != (int64_t)want) ? 1u : 0u;
        bad += (mcq_mul_s64_s64_rshift(-(int64_t)a, (int64_t)b, 32u) != -(int64_t)want) ? 1u
                                                                                       : 0u;
        n++;
    }
    /* The 32x16 product (mcq_div_q30's first Newton step) and the
     * division itself, exactly rounded below 2^32: against the runtime's
     * 64-bit multiply and divide. */
    for (uint32_t k = 0u; k < 20000u; k++) {
        const uint32_t a = rnd_word();
        const uint32_t b16 = rnd_word() & 0xFFFFu;
        bad += (mcq_mul_u32_u16(a, b16) != ((uint64_t)a * (uint64_t)b16)) ? 1u : 0u;
        const uint32_t den = rnd_word() | 1u;
        const uint32_t num = (uint32_t)(rng() % den);
        const uint64_t want = ((((uint64_t)num << 31) / den) + 1u) >> 1;
        bad += (mcq_div_q30(num, den) != (uint32_t)want) ? 1u : 0u;
        n++;
    }
    /* The saturating 64-bit sum (ARMv7-M: assembly; ARMv6-M: the portable
     * form itself) against the portable form on the edges crossed with
     * each other and 20,000 random pairs of random magnitudes; a check of
     * the saturations themselves: INT64_MAX + 1, -(2^63 - 1) - 1, and the
     * exact -2^63. */
    static const int64_t sedge[12] = {0, 1, -1, INT64_MAX, -INT64_MAX, INT64_MIN + 1,
                                      INT64_MAX - 1, (int64_t)1 << 62, -((int64_t)1 << 62),
                                      INT32_MAX, INT32_MIN, -(int64_t)UINT32_MAX};
    for (unsigned i = 0u; i < 12u; i++) {
        for (unsigned j = 0u; j < 12u; j++) {
            bad += (mcq_add_sat_s64(sedge[i], sedge[j]) != mcq_add_sat_s64_c(sedge[i], sedge[j]))
                       ? 1u
                       : 0u;
            n++;
        }
    }
    bad += (mcq_add_sat_s64(INT64_MAX, 1) != INT64_MAX) ? 1u : 0u;
    bad += (mcq_add_sat_s64(-INT64_MAX, -2) != -INT64_MAX) ? 1u : 0u;
    bad += (mcq_add_sat_s64(-INT64_MAX, -1) != -INT64_MAX) ? 1u : 0u;
    for (uint32_t k = 0u; k < 20000u; k++) {
        const int64_t a = (int64_t)rng() >> (rng() % 64u);
        const int64_t b = (int64_t)rng() >> (rng() % 64u);
        bad += (mcq_add_sat_s64(a, b) != mcq_add_sat_s64_c(a, b)) ? 1u : 0u;
        n++;
    }
    const bool ok = (bad == 0u) && ((seen >> 63) != 0u);
    semihost_write0(ok ? "mul_check: OK, " : "mul_check: FAIL, ");
    out_u32(n);
    semihost_write0(" operand pairs, mismatches ");
    out_u32(bad);
    semihost_write0("\n");
    semihost_exit(ok ? 0 : 1);
}
