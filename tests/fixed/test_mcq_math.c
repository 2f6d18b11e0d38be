/* SPDX-License-Identifier: MIT */
/* mcq_math, mcq_out: every helper against exact 128-bit host arithmetic. */
#include <setjmp.h>
#include <stdlib.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#define TEST_PI 3.14159265358979323846

/* The ARMv6-M form of the 64x32 product (a zero high word's product
 * skipped) is the one tested here; test_mcq_rsmc and the stage tests run
 * the host's form. */
#define MCQ_MUL_U32_IS_SLOW 1
#include "mc_out.h"
#include "mcq_math.h"
#include "mcq_out.h"
#include "mcq_vel.h"

typedef __int128 i128;

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rnd(void)
{
    uint64_t z = (rng_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Exact round(x / 2^sh), half away from zero. */
static i128 round_shift(i128 x, unsigned sh)
{
    const i128 m = x < 0 ? -x : x;
    const i128 r = (m + ((i128)1 << (sh - 1))) >> sh;
    return x < 0 ? -r : r;
}

static int64_t sat64(i128 x)
{
    const i128 lim = (i128)INT64_MAX;
    return x > lim ? INT64_MAX : (x < -lim ? -INT64_MAX : (int64_t)x);
}

/* Saturation to int32 on both sides (every narrowing of the fixed path
 * goes through it: a wrap would flip the sign of a large output). */
static void test_sat_s32(void **state)
{
    (void)state;
    assert_int_equal(mcq_sat_s32(0), 0);
    assert_int_equal(mcq_sat_s32(-123456789), -123456789);
    assert_int_equal(mcq_sat_s32(INT32_MAX), INT32_MAX);
    assert_int_equal(mcq_sat_s32((int64_t)INT32_MAX + 1), INT32_MAX);
    assert_int_equal(mcq_sat_s32(INT64_MAX), INT32_MAX);
    assert_int_equal(mcq_sat_s32(INT32_MIN), INT32_MIN);
    assert_int_equal(mcq_sat_s32((int64_t)INT32_MIN - 1), INT32_MIN);
    assert_int_equal(mcq_sat_s32(INT64_MIN), INT32_MIN);
    /* A velocity step of -2^30 counts in one tick saturates negative. */
    mcq_config_t c;
    mcq_config_default(&c);
    mcq_vel_t v;
    assert_int_equal(mcq_vel_init(&v, &c), MC_OK);
    (void)mcq_vel_step(&v, 0);
    assert_true(mcq_vel_step(&v, -(1 << 30)) < 0);
}

/* The saturating 64-bit sum (mcq_add_sat_s64; on the host its portable
 * form, on ARMv7-M assembly checked by pil_m3_mul_check) against the
 * exact 128-bit sum clamped to +/-(2^63 - 1): the edges, where it
 * saturates, the exact sum -2^63 (gives the bound), and random pairs of
 * random magnitudes. The one input that returns -2^63 is a = -2^63 plus
 * b = 0 (a as it is, the contract of the step's former add_sat). */
static void test_add_sat(void **state)
{
    (void)state;
    static const int64_t edge[] = {0, 1, -1, 2, -2, INT64_MAX, -INT64_MAX, INT64_MIN,
                                   INT64_MAX - 1, INT64_MIN + 2, (int64_t)1 << 62,
                                   -((int64_t)1 << 62), INT32_MAX, INT32_MIN,
                                   (int64_t)UINT32_MAX, -(int64_t)UINT32_MAX - 1};
    const unsigned ne = (unsigned)(sizeof edge / sizeof edge[0]);
    unsigned sat_hi = 0u;
    unsigned sat_lo = 0u;
    for (unsigned i = 0u; i < ne; ++i) {
        for (unsigned j = 0u; j < ne; ++j) {
            const int64_t want = (edge[j] == 0) ? edge[i] : sat64((i128)edge[i] + edge[j]);
            assert_int_equal(mcq_add_sat_s64(edge[i], edge[j]), want);
            assert_int_equal(mcq_add_sat_s64_c(edge[i], edge[j]), want);
            sat_hi += (want == INT64_MAX) ? 1u : 0u;
            sat_lo += (want == -INT64_MAX) ? 1u : 0u;
        }
    }
    assert_int_equal(mcq_add_sat_s64(-INT64_MAX, -1), -INT64_MAX); /* exact -2^63 */
    assert_int_equal(mcq_add_sat_s64(INT64_MIN + 1, -1), -INT64_MAX);
    for (int i = 0; i < 400000; ++i) {
        const int64_t a = (int64_t)rnd() >> (rnd() % 64u);
        const int64_t b = (int64_t)rnd() >> (rnd() % 64u);
        assert_int_equal(mcq_add_sat_s64(a, b), (b == 0) ? a : sat64((i128)a + b));
    }
    assert_true((sat_hi > 0u) && (sat_lo > 0u));
}

static void test_rshift_round(void **state)
{
    (void)state;
    assert_int_equal(mcq_rshift_round_s64(3, 1), 2);   /* 1.5 -> 2 */
    assert_int_equal(mcq_rshift_round_s64(-3, 1), -2); /* -1.5 -> -2 */
    assert_int_equal(mcq_rshift_round_s64(-1, 2), 0);  /* -0.25 -> 0 */
    assert_int_equal(mcq_rshift_round_s64(INT64_MIN, 62), -2);
    for (int i = 0; i < 200000; ++i) {
        const int64_t x = (int64_t)rnd() >> (rnd() % 60u);
        const unsigned sh = 1u + (unsigned)(rnd() % 62u);
        assert_int_equal(mcq_rshift_round_s64(x, sh), sat64(round_shift(x, sh)));
    }
}

static void test_mul_s64_s32(void **state)
{
    (void)state;
    /* Saturation, both signs, and the extreme operands. */
    assert_int_equal(mcq_mul_s64_s32_rshift(INT64_MAX, INT32_MAX, 1), INT64_MAX);
    assert_int_equal(mcq_mul_s64_s32_rshift(INT64_MIN, INT32_MAX, 1), -INT64_MAX);
    assert_true(mcq_mul_u64_u32_rshift(UINT64_MAX, UINT32_MAX, 1) == (uint64_t)INT64_MAX);
    assert_true(mcq_mul_u64_u32_rshift(UINT64_MAX, UINT32_MAX, 63) == 0x1FFFFFFFEull);
    assert_true(mcq_mul_u64_u32_rshift(1ull << 62, 2u, 32) == (1ull << 31));
    assert_int_equal(mcq_mul_s64_s32_rshift(INT64_MIN, INT32_MIN, 62),
                     sat64(round_shift((i128)INT64_MIN * INT32_MIN, 62)));
    for (int i = 0; i < 400000; ++i) {
        const int64_t a = (int64_t)rnd() >> (rnd() % 63u);
        const int32_t b = (int32_t)(uint32_t)rnd() >> (rnd() % 31u);
        const unsigned sh = 1u + (unsigned)(rnd() % 62u);
        const uint64_t ua = rnd() >> (rnd() % 64u);
        const uint32_t ubv = (uint32_t)rnd() >> (rnd() % 32u);
        const unsigned ush = 1u + (unsigned)(rnd() % 63u);
        const unsigned __int128 uw = (((unsigned __int128)ua * ubv) +
                                      ((unsigned __int128)1 << (ush - 1u))) >> ush;
        const uint64_t uwant = uw > (unsigned __int128)INT64_MAX ? (uint64_t)INT64_MAX : (uint64_t)uw;
        if (mcq_mul_u64_u32_rshift(ua, ubv, ush) != uwant) {
            fail_msg("u64 a=%llu b=%u sh=%u", (unsigned long long)ua, ubv, ush);
        }
        const int64_t got = mcq_mul_s64_s32_rshift(a, b, sh);
        const int64_t want = sat64(round_shift((i128)a * b, sh));
        if (got != want) {
            fail_msg("a=%lld b=%d sh=%u: got %lld want %lld", (long long)a, b, sh,
                     (long long)got, (long long)want);
        }
    }
}

/* The 64x64 product in its ARMv6-M form (zero words' products skipped;
 * test_mcq_rsmc tests the other form), against exact 128-bit arithmetic,
 * operands of random bit lengths so that every skip combination occurs. */
static void test_mul_s64_s64_skips(void **state)
{
    (void)state;
    for (int i = 0; i < 400000; ++i) {
        const int64_t a = (int64_t)(rnd() >> (1u + rnd() % 63u)) * ((rnd() & 1u) ? -1 : 1);
        const int64_t b = (int64_t)(rnd() >> (1u + rnd() % 63u)) * ((rnd() & 1u) ? -1 : 1);
        const unsigned sh = 1u + (unsigned)(rnd() % 62u);
        const int64_t want = sat64(round_shift((i128)a * b, sh));
        if (mcq_mul_s64_s64_rshift(a, b, sh) != want) {
            fail_msg("a=%lld b=%lld sh=%u", (long long)a, (long long)b, sh);
        }
        /* the form that takes the 64x32 product for a small b: the same */
        if (mcq_mul_s64_s64b_rshift(a, b, sh) != want) {
            fail_msg("s64b a=%lld b=%lld sh=%u", (long long)a, (long long)b, sh);
        }
    }
}

/* The 32x16 product in its ARMv6-M form (two MULS; this file forces
 * MCQ_MUL_U32_IS_SLOW), against the native product. */
static void test_mul_u32_u16(void **state)
{
    (void)state;
    assert_true(mcq_mul_u32_u16(UINT32_MAX, 0xFFFFu) == (uint64_t)UINT32_MAX * 0xFFFFu);
    assert_true(mcq_mul_u32_u16(0u, 0xFFFFu) == 0u);
    for (int i = 0; i < 400000; ++i) {
        const uint32_t a = (uint32_t)rnd() >> (rnd() % 32u);
        const uint32_t b = (uint32_t)(rnd() & 0xFFFFu) >> (rnd() % 16u);
        if (mcq_mul_u32_u16(a, b) != (uint64_t)a * b) {
            fail_msg("a=%u b=%u", a, b);
        }
    }
}

static void test_div_q30(void **state)
{
    (void)state;
    assert_int_equal(mcq_div_q30(0u, 5u), 0u);
    assert_int_equal(mcq_div_q30(7u, 7u), 1u << 30);
    assert_int_equal(mcq_div_q30(1u, 2u), 1u << 29);
    assert_int_equal(mcq_div_q30(1u, 0u), 0u);
    assert_int_equal(mcq_div_q30(UINT64_MAX - 1u, UINT64_MAX), 1u << 30);
    uint64_t worst_small = 0u, worst_big = 0u;
    for (int i = 0; i < 600000; ++i) {
        uint64_t den, num;
        if ((i & 1) == 0) {
            den = 1u + (rnd() >> (1u + rnd() % 63u));
            num = (den > 1u) ? rnd() % den : 0u;
        } else {
            /* The reciprocal's worst cases: a normalised divisor just
             * above a seed interval's lower end (largest seed error),
             * numerator just below it (largest quotient). */
            const uint64_t seg = 256u + rnd() % 256u;
            den = ((seg << 23) + rnd() % 4096u) >> (rnd() % 32u);
            den = (den == 0u) ? 1u : den;
            num = (den > 1u) ? den - 1u - rnd() % ((den >> 4) + 1u) : 0u;
        }
        const uint32_t q = mcq_div_q30(num, den);
        /* exact round(2^30 num / den) */
        const unsigned __int128 exact =
            (((unsigned __int128)num << 31) / den + 1u) >> 1;
        const uint64_t err = (uint64_t)(q > exact ? q - exact : exact - q);
        if (den < (1ull << 32)) {
            worst_small = err > worst_small ? err : worst_small;
        } else {
            worst_big = err > worst_big ? err : worst_big;
        }
    }
    print_message("div_q30: max error %llu LSB (den < 2^32), %llu LSB (larger)\n",
                  (unsigned long long)worst_small, (unsigned long long)worst_big);
    assert_true(worst_small == 0u); /* exactly rounded */
    assert_true(worst_big <= 1u);   /* documented: <= 1 LSB */
}

static void test_mul_u32_clz(void **state)
{
    (void)state;
    /* The ARMv6-M product (16-bit halves) and the native one, exact. */
    const uint32_t edge[] = {0u, 1u, 0xFFFFu, 0x10000u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; ++i) {
        for (size_t j = 0; j < sizeof edge / sizeof edge[0]; ++j) {
            const uint64_t want = (uint64_t)edge[i] * edge[j];
            assert_true(mcq_mul_u32_u32_halves(edge[i], edge[j]) == want);
            assert_true(mcq_mul_u32_u32(edge[i], edge[j]) == want);
        }
    }
    for (int i = 0; i < 300000; ++i) {
        const uint32_t a = (uint32_t)rnd() >> (rnd() % 32u);
        const uint32_t b = (uint32_t)rnd();
        assert_true(mcq_mul_u32_u32_halves(a, b) == (uint64_t)a * b);
        const int32_t sa = (int32_t)a, sb = (int32_t)b >> (rnd() % 31u);
        const unsigned sh = 1u + (unsigned)(rnd() % 62u);
        assert_true(mcq_mul_s32_s32_rshift(sa, sb, sh) ==
                    (int64_t)round_shift((i128)sa * sb, sh));
    }
    assert_int_equal(mcq_mul_s32_s32_rshift(INT32_MIN, INT32_MIN, 1), 1ll << 61);
    assert_int_equal(mcq_mul_s32_s32_rshift(INT32_MIN, INT32_MAX, 62),
                     round_shift((i128)INT32_MIN * INT32_MAX, 62));
    /* clz and bit length, every power of two and its neighbours. */
    assert_int_equal(mcq_clz_u32(0u), 32u);
    assert_int_equal(mcq_bit_length_u64(0u), 0u);
    for (unsigned k = 0; k < 64u; ++k) {
        const uint64_t p = 1ull << k;
        assert_int_equal(mcq_bit_length_u64(p), k + 1u);
        assert_int_equal(mcq_bit_length_u64(p | (p - 1u)), k + 1u);
        if (k < 32u) {
            assert_int_equal(mcq_clz_u32((uint32_t)p), 31u - k);
            assert_int_equal(mcq_clz_u32((uint32_t)(p | (p - 1u))), 31u - k);
        }
    }
}

static void test_sin_cos(void **state)
{
    (void)state;
    double worst = 0.0;
    for (uint64_t p = 0; p < (1ull << 32); p += 4093u) {
        const double ph = 2.0 * TEST_PI * (double)p / 4294967296.0;
        const double es = fabs((double)mcq_sin_q30((uint32_t)p) - sin(ph) * 1073741824.0);
        const double ec = fabs((double)mcq_cos_q30((uint32_t)p) - cos(ph) * 1073741824.0);
        worst = fmax(worst, fmax(es, ec));
    }
    print_message("sin/cos q30: max error %.2f LSB\n", worst);
    assert_true(worst <= 8.0); /* documented bound: 8 LSB of Q30 */
    assert_int_equal(mcq_sin_q30(0u), 0);
    assert_int_equal(mcq_sin_q30(1u << 30), 1 << 30);
    assert_int_equal(mcq_sin_q30(3u << 30), -(1 << 30));
    assert_int_equal(mcq_cos_q30(0u), 1 << 30);
}

static void test_muldiv(void **state)
{
    (void)state;
    uint64_t q;
    assert_false(mcq_muldiv_u64(1u, 1u, 0u, UINT64_MAX, &q));
    assert_false(mcq_muldiv_u64(UINT64_MAX, UINT64_MAX, 1u, UINT64_MAX, &q));
    assert_false(mcq_muldiv_u64(1000u, 1000u, 1u, 999999u, &q)); /* above max */
    assert_true(mcq_muldiv_u64(7u, 3u, 2u, UINT64_MAX, &q));
    assert_int_equal(q, 11u); /* 10.5 rounds up */
    for (int i = 0; i < 100000; ++i) {
        const uint64_t a = rnd() >> (rnd() % 64u);
        const uint64_t b = rnd() >> (rnd() % 64u);
        const uint64_t c = 1u + (rnd() >> (rnd() % 64u));
        const unsigned __int128 exact = ((unsigned __int128)a * b + c / 2u) / c;
        const bool ok = mcq_muldiv_u64(a, b, c, UINT64_MAX, &q);
        if (exact > UINT64_MAX) {
            assert_false(ok);
        } else {
            assert_true(ok);
            assert_true(q == (uint64_t)exact);
        }
    }
}

static void test_dac_code(void **state)
{
    (void)state;
    assert_int_equal(mcq_out_dac_code(0), 0x8000);
    assert_int_equal(mcq_out_dac_code(10 << 24), 0xFFFF);
    assert_int_equal(mcq_out_dac_code(-(10 << 24)), 0x0000);
    assert_int_equal(mcq_out_dac_code(INT32_MAX), 0xFFFF);
    assert_int_equal(mcq_out_dac_code(INT32_MIN), 0x0000);
    assert_int_equal(mcq_out_dac_code(2560), 0x8001);  /* +0.5 LSB rounds away */
    assert_int_equal(mcq_out_dac_code(-2560), 0x7FFF);
    assert_int_equal(mcq_out_dac_code(2559), 0x8000);
    /* Exact integer reference over the whole +/-10.5 V range, every 37th
     * Q24 value, and agreement with the float coder within 1 code. */
    for (int64_t u = -(21ll << 23); u <= (21ll << 23); u += 37) {
        const int64_t m = u < 0 ? -u : u;
        const int64_t off = (m + 2560) / 5120;
        int64_t c = u < 0 ? 32768 - off : 32768 + off;
        c = c < 0 ? 0 : (c > 65535 ? 65535 : c);
        const uint16_t got = mcq_out_dac_code((int32_t)u);
        if (got != (uint16_t)c) {
            fail_msg("u_q24=%lld: got %u want %lld", (long long)u, got, (long long)c);
        }
        const int d = (int)got - (int)mc_out_dac_code((float)((double)u / 16777216.0));
        assert_true(d >= -1 && d <= 1);
    }
    /* The whole int32 range (every 4099th value, and around the 2^18
     * boundary of the reciprocal, |u| = 2^28 - 2560) against the same
     * exact reference. */
    for (int64_t u = INT32_MIN; u <= INT32_MAX; u += 4099) {
        for (int64_t v = u; v < u + 4099; v += (u > -(1ll << 28) - 8192 && u < -(1ll << 28) + 8192) ||
                                                      (u > (1ll << 28) - 8192 && u < (1ll << 28) + 8192)
                                                  ? 1
                                                  : 4099) {
            if (v > INT32_MAX) {
                break;
            }
            const int64_t m = v < 0 ? -v : v;
            const int64_t off = (m + 2560) / 5120;
            int64_t c = v < 0 ? 32768 - off : 32768 + off;
            c = c < 0 ? 0 : (c > 65535 ? 65535 : c);
            if (mcq_out_dac_code((int32_t)v) != (uint16_t)c) {
                fail_msg("u_q24=%lld: got %u want %lld", (long long)v,
                         mcq_out_dac_code((int32_t)v), (long long)c);
            }
        }
    }
    for (uint32_t c = 0; c <= 0xFFFFu; ++c) {
        assert_int_equal(mcq_out_dac_code(mcq_out_dac_q24((uint16_t)c)), c);
    }
    assert_int_equal(mcq_out_clamp_q24(11 << 24, 10 << 24), 10 << 24);
    assert_int_equal(mcq_out_clamp_q24(-(11 << 24), 10 << 24), -(10 << 24));
    assert_int_equal(mcq_out_clamp_q24(123, 10 << 24), 123);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sat_s32), cmocka_unit_test(test_add_sat), cmocka_unit_test(test_rshift_round), cmocka_unit_test(test_mul_s64_s32),
        cmocka_unit_test(test_mul_u32_u16),  cmocka_unit_test(test_mul_s64_s64_skips),  cmocka_unit_test(test_div_q30),      cmocka_unit_test(test_sin_cos),
        cmocka_unit_test(test_muldiv),       cmocka_unit_test(test_dac_code),
        cmocka_unit_test(test_mul_u32_clz),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
