/* SPDX-License-Identifier: MIT */
/* mcq_rsmc (robust mode, fixed point) against a double-precision
 * evaluation of mc_rsmc's equations on the same inputs, plus the 64x64
 * product helper and the robust configuration ranges. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <math.h>
#include <cmocka.h>

#include "mcq_config.h"
#include "mcq_math.h"
#include "mcq_rsmc.h"
#include "mcq_traj.h"
#include "rsmc_ref.h"

#define TEST_PI 3.14159265358979323846
#define TEST_LSB_V (20.0 / 65536.0)

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint64_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

/* Exact reference: round half away from zero of a*b/2^sh, saturated. */
static int64_t ref_mul(int64_t a, int64_t b, unsigned sh)
{
    const __int128 p = (__int128)a * b;
    const unsigned __int128 m = (unsigned __int128)(p < 0 ? -p : p);
    const unsigned __int128 r = (m + ((unsigned __int128)1 << (sh - 1u))) >> sh;
    const unsigned __int128 lim = (unsigned __int128)INT64_MAX;
    const int64_t v = (int64_t)(r > lim ? lim : r);
    return p < 0 ? -v : v;
}

static void test_mul_s64_s64(void **state)
{
    (void)state;
    const int64_t edge[] = {0, 1, -1, INT64_MAX, -INT64_MAX, INT64_MIN, 1ll << 40,
                            -(1ll << 62), 3037000499ll, 0x7FFFFFFFll, -0x80000000ll};
    const unsigned shs[] = {1u, 16u, 32u, 40u, 52u, 62u};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; ++i) {
        for (size_t j = 0; j < sizeof edge / sizeof edge[0]; ++j) {
            for (size_t k = 0; k < sizeof shs / sizeof shs[0]; ++k) {
                assert_true(mcq_mul_s64_s64_rshift(edge[i], edge[j], shs[k]) ==
                            ref_mul(edge[i], edge[j], shs[k]));
                /* the 64x32 path for a small b (taken in this build) */
                assert_true(mcq_mul_s64_s64b_rshift(edge[i], edge[j], shs[k]) ==
                            ref_mul(edge[i], edge[j], shs[k]));
            }
        }
    }
    for (int n = 0; n < 400000; ++n) {
        /* Random magnitudes of random bit lengths, both signs. */
        const int64_t a = (int64_t)(rng() >> (1u + rng() % 63u)) * ((rng() & 1u) ? -1 : 1);
        const int64_t b = (int64_t)(rng() >> (1u + rng() % 63u)) * ((rng() & 1u) ? -1 : 1);
        const unsigned sh = 1u + (unsigned)(rng() % 62u);
        assert_true(mcq_mul_s64_s64_rshift(a, b, sh) == ref_mul(a, b, sh));
        assert_true(mcq_mul_s64_s64b_rshift(a, b, sh) == ref_mul(a, b, sh));
    }
    /* Every shift, against the paths of the word form: operands below
     * 2^32 (products skipped), exact halves (the rounding bit on either
     * side of the word boundary at sh = 32, 33) and results at the
     * saturation edge 2^63 +/- a few. */
    for (unsigned sh = 1u; sh <= 62u; ++sh) {
        for (int n = 0; n < 2000; ++n) {
            const uint64_t r = rng();
            const int64_t a = (int64_t)(rng() >> (1u + (r % 63u))) * (((r >> 8) & 1u) ? -1 : 1);
            const int64_t b = (int64_t)(rng() >> (32u + ((r >> 9) % 32u))) *
                              (((r >> 16) & 1u) ? -1 : 1);
            assert_true(mcq_mul_s64_s64_rshift(a, b, sh) == ref_mul(a, b, sh));
            assert_true(mcq_mul_s64_s64_rshift(b, a, sh) == ref_mul(b, a, sh));
        }
        /* (2k + 1) 2^(sh-1): exactly half an LSB above k. */
        const int64_t odd = (int64_t)((rng() >> 40) | 1u);
        const int64_t half = (int64_t)1 << (sh - 1u);
        assert_true(mcq_mul_s64_s64_rshift(odd, half, sh) == ref_mul(odd, half, sh));
        assert_true(mcq_mul_s64_s64_rshift(-odd, half, sh) == ref_mul(-odd, half, sh));
        /* 2^(63 + sh) / b for b near 2^31 and 2^62: results at 2^63 - 1
         * and just above. */
        const int64_t bs[] = {0x7FFFFFFFll, 0x80000001ll, (1ll << 62) - 1};
        for (size_t k = 0; k < sizeof bs / sizeof bs[0]; ++k) {
            const unsigned __int128 t = ((unsigned __int128)1 << (63u + sh)) / (uint64_t)bs[k];
            if (t > (unsigned __int128)(INT64_MAX - 2)) {
                continue;
            }
            for (int64_t d = -2; d <= 2; ++d) {
                const int64_t a = (int64_t)t + d;
                assert_true(mcq_mul_s64_s64_rshift(a, bs[k], sh) == ref_mul(a, bs[k], sh));
                assert_true(mcq_mul_s64_s64_rshift(-a, bs[k], sh) == ref_mul(-a, bs[k], sh));
            }
        }
    }
}

static void test_config_robust_ranges(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    c.ctrl_mode = MC_CTRL_ROBUST;
    assert_int_equal(mcq_config_validate(&c), MC_OK);
    struct {
        uint32_t *field;
        uint32_t bad;
    } cases[] = {
        {&c.xi_unm, 100000001u},          {&c.rob_lambda_mrad_s, 0u},
        {&c.rob_lambda_mrad_s, 2000001u}, {&c.rob_k_mrad_s, 0u},
        {&c.rob_wo_mrad_s, 500001u},      {&c.rob_wo_mrad_s, 0u},
        {&c.rob_adapt_rate_milli_1_s, 1000001u}, {&c.rob_adapt_u0_mv, 0u},
        {&c.rob_adapt_u0_mv, 100001u},    {&c.rob_adapt_max_milli_1_s, 1000001u},
        {&c.rob_j0_ratio_ppm, 19999u},    {&c.rob_j0_ratio_ppm, 50000001u},
        {&c.rob_fric_eps_urad_s, 0u},     {&c.rob_j_ref_nkgm2, 0u},
        {&c.rob_tau_per_j_us, 1000001u},  {&c.rob_tau_max_us, 1000001u},
        {&c.rob_gear_k_mnm_rad, 100000001u},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        mcq_config_default(&c);
        c.ctrl_mode = MC_CTRL_ROBUST;
        *cases[i].field = cases[i].bad;
        assert_int_equal(mcq_config_validate(&c), MC_ERR_RANGE);
        mcq_rsmc_t r;
        assert_int_equal(mcq_rsmc_init(&r, &c), MC_ERR_RANGE);
    }
    /* A derived gain beyond its format: b_a = k c/(J_a n) above 2^30
     * counts/s^2 per V (huge k, tiny J and n, fine encoder). */
    mcq_config_default(&c);
    c.k_unm_per_v = 100000000u;
    c.design_j_nkgm2 = 1u;
    c.gear_ratio_milli = 1000u;
    c.enc_counts_per_rev = 524288u;
    mcq_rsmc_t r;
    r.kx_q24 = 12345;
    assert_int_equal(mcq_rsmc_init(&r, &c), MC_ERR_RANGE);
    assert_int_equal(r.kx_q24, 12345); /* untouched */
    assert_int_equal(mcq_rsmc_init(NULL, &c), MC_ERR_NULL);
}

/* The configured gains against double, over designs and encoders. */
static void test_rsmc_gains(void **state)
{
    (void)state;
    const uint32_t js[] = {3435u, 68700u, 1374000u};
    const uint32_t cprs[] = {4096u, 90000u, 524288u};
    for (size_t a = 0; a < 3; ++a) {
        for (size_t b = 0; b < 3; ++b) {
            mcq_config_t c;
            mcq_config_default(&c);
            c.design_j_nkgm2 = js[a];
            c.enc_counts_per_rev = cprs[b];
            mcq_rsmc_t r;
            assert_int_equal(mcq_rsmc_init(&r, &c), MC_OK);
            const double j = js[a] * 1e-9, n = 50.0, k = 0.21, v = 1.041e-3, xi = 0.119;
            const double cc = cprs[b] / (2.0 * TEST_PI);
            const double kj = j * n / (k * cc) * 0x1p48, kv = v * n / (k * cc) * 0x1p48;
            const double bb = k * cc / (j * n) * 0x1p32, aa = v / j * 0x1p32;
            /* Estimator: G = rate T/(2 u0) per V (Q40), u0^2 (V^2 Q32),
             * 2 u0 (V Q32), max T (Q30); rate 40 /s, u0 0.1 V, max 60 /s. */
            const double gg = 40.0 * 1e-3 / (2.0 * 0.1) * 0x1p40;
            assert_true(fabs((double)r.kj_q48 - kj) <= 1e-9 * kj + 1.0);
            assert_true(fabs((double)r.kv_q48 - kv) <= 1e-9 * kv + 1.0);
            assert_true(fabs((double)r.b_q32 - bb) <= 1e-9 * bb + 1.0);
            assert_true(fabs((double)r.a_q32 - aa) <= 1e-9 * aa + 1.0);
            assert_true(fabs((double)r.g_q40 - gg) <= 1e-9 * gg + 1.0);
            assert_true(fabs((double)r.gf_q40 - 0.3 * gg) <= 1e-9 * gg + 1.0);
            assert_true(fabs((double)r.u02_q32 - 0.01 * 0x1p32) <= 0.5);
            assert_true(fabs((double)r.two_u0_q32 - 0.2 * 0x1p32) <= 0.5);
            assert_true(fabs((double)r.step_max_q40 - 60e-3 * 0x1p40) <= 0.5);
            assert_true(fabs((double)r.kx_q24 - xi / k * 0x1p24) <= 0.5);
            /* eps = max(1e-6 rad/s, lambda x 1.5 counts) in counts/s. */
            const double eps_c = fmax(1e-6 * cc, 60.0);
            assert_true(fabs((double)r.eps_q16 - eps_c * 65536.0) <= 0.5);
            /* Observer: in motion 250 rad/s x 0.9 (<= 20,000 counts/rev) ..
             * 1.4 (>= 90,000), linear between; at a settled rest 150 rad/s. */
            const double cl = fmin(fmax((double)cprs[b], 20000.0), 90000.0);
            const double wm = 250.0 * (0.9 + 0.5 * (cl - 20000.0) / 70000.0);
            assert_true(fabs((double)r.l3t_q12 - wm * wm * wm * 1e-3 * 4096.0) <=
                        2e-3 * wm * wm * wm * 1e-3 * 4096.0);
            assert_true(fabs((double)r.l1t_q30 - 3.0 * wm * 1e-3 * 0x1p30) <=
                        2e-3 * 3.0 * wm * 1e-3 * 0x1p30);
            assert_true(fabs((double)r.l3r_q12 - 150.0 * 150.0 * 150.0 * 1e-3 * 4096.0) <= 0.5);
            assert_true(fabs((double)r.l1r_q30 - 3.0 * 150.0 * 1e-3 * 0x1p30) <= 0.5);
        }
    }
}

/* A move of 1 rad in 1 s and a hold, on a friction-free plant of inertia
 * j_scale J driven by the fixed output; the double model runs on the very
 * same counts and references (converted exactly). */
static void run_lockstep(double j_scale, uint32_t ticks, double *max_du_lsb, double *max_dj)
{
    mcq_config_t c;
    mcq_config_default(&c);
    c.ctrl_mode = MC_CTRL_ROBUST;
    mcq_rsmc_t r;
    mcq_traj_t tr;
    assert_int_equal(mcq_rsmc_init(&r, &c), MC_OK);
    assert_int_equal(mcq_traj_init(&tr, &c, 0), MC_OK);
    rsmc_ref_t m;
    rsmc_ref_init(&m, &c);
    const double rpc = 2.0 * TEST_PI / c.enc_counts_per_rev;
    const double jp = 6.87e-5 * j_scale, b = 0.21 / (jp * 50.0), a = 1.041e-3 / jp;
    double th = 0.0, om = 0.0;
    *max_du_lsb = 0.0;
    *max_dj = 0.0;
    for (uint32_t k = 0; k < ticks; ++k) {
        const int32_t counts = (int32_t)lround(th / rpc);
        const mcq_ref_t ref = mcq_traj_step(&tr);
        const mcq_ctrl_in_t in = {ref.theta_q16, ref.omega_q8, ref.alpha_q4, counts, 0};
        const mcq_ctrl_out_t out = mcq_rsmc_step(&r, &in);
        const double ud = rsmc_ref_step(&m, counts * rpc, (double)ref.theta_q16 / 65536.0 * rpc,
                                      ref.omega_q8 / 256.0 * rpc, ref.alpha_q4 / 16.0 * rpc);
        const double uq = out.u_q24 / 16777216.0;
        *max_du_lsb = fmax(*max_du_lsb, fabs(uq - ud) / TEST_LSB_V);
        const double jq = (double)r.jr_q40 / 0x1p40;
        *max_dj = fmax(*max_dj, fabs(jq - m.jr) / m.jr);
        *max_dj = fmax(*max_dj, fabs((double)r.cr_q40 / 0x1p40 - m.cr) / m.cr);
        *max_dj = fmax(*max_dj, fabs((double)r.fr_q40 / 0x1p40 - m.fr) / m.fr);
        assert_int_equal(r.guard_trips, m.trips);
        /* Plant: exact step of theta'' = b u - a omega over 1 ms. */
        const double ea = exp(-a * 1e-3), w_inf = b * uq / a;
        th += w_inf * 1e-3 + (om - w_inf) * (1.0 - ea) / a;
        om = w_inf + (om - w_inf) * ea;
    }
}

static void test_rsmc_vs_double(void **state)
{
    (void)state;
    const double scales[] = {1.0, 0.05, 5.0, 20.0};
    for (size_t i = 0; i < sizeof scales / sizeof scales[0]; ++i) {
        double du, dj;
        run_lockstep(scales[i], 3000u, &du, &dj);
        print_message("J x %g: max |u_fixed - u_double| = %.4f LSB, max |dJ^|/J^ = %.2e\n",
                      scales[i], du, dj);
        /* Budget: per-tick rounding of the terms below 0.03 LSB, plus the
         * states' accumulated rounding; the float path is not held to it. */
        assert_true(du < 0.25);
        /* The three ratios: each normalised step carries mcq_div_q30's
         * 2^-29 relative error and a 2^-41 rounding, over 3000 ticks. */
        assert_true(dj < 3e-6);
    }
}

/* Wild inputs (a 2^31 count jump, a far reference) saturate; the output
 * stays within the limit and nothing traps (run under UBSan too). */
static void test_rsmc_saturates(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    mcq_rsmc_t r;
    assert_int_equal(mcq_rsmc_init(&r, &c), MC_OK);
    const int32_t lim = mcq_mv_to_q24(c.u_limit_mv);
    const int32_t counts[] = {0, INT32_MAX, INT32_MIN, 0, INT32_MAX, -5, 7};
    for (int rep = 0; rep < 200; ++rep) {
        const int32_t cn = counts[(size_t)rep % (sizeof counts / sizeof counts[0])];
        const mcq_ctrl_in_t in = {(rep & 1) ? (1ll << 47) : -(1ll << 47),
                                  (rep & 2) ? INT32_MAX : INT32_MIN,
                                  (rep & 4) ? INT32_MAX : INT32_MIN, cn, 0};
        const mcq_ctrl_out_t out = mcq_rsmc_step(&r, &in);
        assert_true(out.u_q24 <= lim && out.u_q24 >= -lim);
        assert_true(r.jr_q40 >= r.jr_min_q40 && r.jr_q40 <= r.jr_max_q40);
    }
    mcq_rsmc_reset(&r);
    assert_true(r.jr_q40 == r.jr0_q40);
    assert_false(r.primed);
}

/* The ratio-dependent gains are kept in the instance and formed only when
 * their ratio changed (mcq_rsmc.c). Checks, tick by tick through a move on
 * a plant of 5 J (the estimator moves all three ratios) and then wild
 * inputs (saturation, guard trips): (1) a twin whose law gains are forced
 * to be formed afresh before every step gives the same output and state,
 * so no change of a ratio is missed; (2) after every step the gains formed
 * at its end belong to the current ratios: kv/kj/fr products exact, 1/jr
 * (Q56) within 2^-50 of the double value, alpha within its rounding. */
static void check_cached_gains(const mcq_rsmc_t *r)
{
    assert_true(r->jr_inv_done_q40 == r->jr_q40);
    assert_true(r->fr_done_q40 == r->fr_q40);
    const double inv = (double)r->inv_jr_q56 / 0x1p56;
    const double jr = (double)r->jr_q40 / 0x1p40;
    assert_true(fabs(inv * jr - 1.0) < 0x1p-50);
    assert_true(r->kxf_q24 == mcq_mul_s64_s32_rshift(r->fr_q40, r->kx_q24, 40));
    const int64_t q3 = r->kxf_q24 * 256;
    assert_true(r->sq_f_q32 == mcq_mul_s64_s64_rshift(q3, q3, 32)); /* |q3| < 2^40 */
    if (r->jr_done_q40 == 0) {
        return; /* before the first step: the law's gains are formed by it */
    }
    assert_true(r->kjj_q48 == mcq_mul_s64_s64_rshift(r->kj_q48, r->jr_done_q40, 40));
    assert_true(r->kvc_q48 == mcq_mul_s64_s64_rshift(r->kv_q48, r->cr_done_q40, 40));
    assert_true(r->ac_q32 == mcq_mul_s64_s64_rshift(r->a_q32, r->cr_done_q40, 40));
    assert_true(r->jn_q40 == mcq_mul_s64_s64_rshift(r->jr_done_q40, r->ja_over_jref_q32, 32));
    const double excess = (double)r->jr_done_q40 / 0x1p40 * (double)r->ja_over_jref_q32 / 0x1p32 - 1.0;
    const double tau = fmin(fmax(excess * r->tau_per_j_us, 0.0), (double)r->tau_max_q16 / 65536.0);
    /* mcq_div_q30 (2^-29) and tau's Q16 us (d alpha/d tau ~ 1e-3 per us) */
    assert_true(fabs((double)r->alpha_q30 / 0x1p30 - 1000.0 / (1000.0 + tau)) <
                0x1p-29 + 1e-3 * 0x1p-17);
}

static void test_rsmc_cached_gains(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    c.ctrl_mode = MC_CTRL_ROBUST;
    mcq_rsmc_t r;
    mcq_rsmc_t fresh;
    mcq_traj_t tr;
    assert_int_equal(mcq_rsmc_init(&r, &c), MC_OK);
    assert_int_equal(mcq_rsmc_init(&fresh, &c), MC_OK);
    assert_int_equal(mcq_traj_init(&tr, &c, 0), MC_OK);
    check_cached_gains(&r);
    const double rpc = 2.0 * TEST_PI / c.enc_counts_per_rev;
    const double jp = 6.87e-5 * 5.0, b = 0.21 / (jp * 50.0), a = 1.041e-3 / jp;
    double th = 0.0, om = 0.0;
    uint32_t moved[3] = {0u, 0u, 0u};
    const int32_t wild[] = {0, INT32_MAX, INT32_MIN, 0, INT32_MAX, -5, 7};
    for (uint32_t k = 0; k < 1700u; ++k) {
        mcq_ctrl_in_t in;
        if (k < 1500u) {
            const mcq_ref_t ref = mcq_traj_step(&tr);
            const mcq_ctrl_in_t mv = {ref.theta_q16, ref.omega_q8, ref.alpha_q4,
                                      (int32_t)lround(th / rpc), 0};
            in = mv;
        } else {
            const uint32_t w = k - 1500u;
            const mcq_ctrl_in_t wi = {(w & 1u) ? (1ll << 47) : -(1ll << 47),
                                      (w & 2u) ? INT32_MAX : INT32_MIN,
                                      (w & 4u) ? INT32_MAX : INT32_MIN,
                                      wild[w % (sizeof wild / sizeof wild[0])], 0};
            in = wi;
        }
        const int64_t jr0 = r.jr_q40, cr0 = r.cr_q40, fr0 = r.fr_q40;
        fresh.jr_done_q40 = 0; /* forces the law's gains to be formed afresh */
        fresh.cr_done_q40 = 0;
        const mcq_ctrl_out_t out = mcq_rsmc_step(&r, &in);
        const mcq_ctrl_out_t out_f = mcq_rsmc_step(&fresh, &in);
        assert_int_equal(out.u_q24, out_f.u_q24);
        assert_true(out.s_q16 == out_f.s_q16);
        assert_true(r.jr_q40 == fresh.jr_q40 && r.cr_q40 == fresh.cr_q40 &&
                    r.fr_q40 == fresh.fr_q40 && r.d_q16 == fresh.d_q16 &&
                    r.omega_q16 == fresh.omega_q16 && r.res_q32 == fresh.res_q32 &&
                    r.u_filt_q32 == fresh.u_filt_q32 && r.guard_trips == fresh.guard_trips);
        check_cached_gains(&r);
        moved[0] += (r.jr_q40 != jr0) ? 1u : 0u;
        moved[1] += (r.cr_q40 != cr0) ? 1u : 0u;
        moved[2] += (r.fr_q40 != fr0) ? 1u : 0u;
        const double uq = out.u_q24 / 16777216.0;
        const double ea = exp(-a * 1e-3), w_inf = b * uq / a;
        th += w_inf * 1e-3 + (om - w_inf) * (1.0 - ea) / a;
        om = w_inf + (om - w_inf) * ea;
    }
    print_message("ratio changes: jr %u, cr %u, fr %u; guard trips %u\n", moved[0], moved[1],
                  moved[2], r.guard_trips);
    /* the check means something only if every ratio moved */
    assert_true(moved[0] > 50u && moved[1] > 50u && moved[2] > 50u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mul_s64_s64),       cmocka_unit_test(test_config_robust_ranges),
        cmocka_unit_test(test_rsmc_gains),        cmocka_unit_test(test_rsmc_vs_double),
        cmocka_unit_test(test_rsmc_saturates),    cmocka_unit_test(test_rsmc_cached_gains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
