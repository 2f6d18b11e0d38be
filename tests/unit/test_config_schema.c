/* SPDX-License-Identifier: MIT */
/* The configuration schema (firmware/core/mc_config_schema.h): the two
 * records agree, every range is enforced on both paths, the float-to-fixed
 * conversion rounds, the CAN table is the schema's, the integer-only CAN
 * value check agrees with a double reference, every in-range CAN set
 * builds a drive in both arithmetics (so the tick may accept a value
 * without building anything), and MC_ASSERT can be routed to the test. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_app_can.h"
#include "mc_drive.h"
#include "mc_params.h"

/* The defaults are the values README "Parameters and why" gives, and the
 * two records hold the same values. */
static void test_defaults_agree(void **s)
{
    (void)s;
    mc_config_t f;
    mc_config_default(&f);
    assert_true(f.design_j_kg_m2 == 6.87e-5f);
    assert_true(f.v_nm_s == 1.041e-3f);
    assert_true(f.k_nm_per_v == 0.21f);
    assert_true(f.xi_nm == 0.119f);
    assert_true(f.lambda_rad_s == 30.0f);
    assert_true(f.gamma_rad_s == 0.02f);
    assert_true(f.vel_tau_s == 0.002f);
    assert_true(f.pid_vel_ti_s == 0.027f);
    /* robust (main's defaults): rate 40 /s, floor 0.1 V, J^(0) = J_a, smoothing floor 1 urad/s */
    assert_true(f.rob_adapt_rate_1_s == 40.0f);
    assert_true(f.rob_adapt_u0_v == 0.1f);
    assert_true(f.rob_j0_ratio == 1.0f);
    assert_true(f.rob_fric_eps_rad_s == 1.0e-6f);
    assert_true(f.fault_ramp_v_per_tick == 0.1f);
    assert_int_equal(f.enc_counts_per_rev, 90000u);
    assert_int_equal(mc_config_validate(&f), MC_OK);
    mcq_config_t q;
    mcq_config_default(&q);
    assert_int_equal(mcq_config_validate(&q), MC_OK);
    mcq_config_t conv;
    assert_int_equal(mc_config_to_fixed(&f, &conv), MC_OK);
#define CMP(k, ff, qq, sc, d, lo, hi, live, unit, doc) \
    assert_int_equal((int64_t)conv.qq, (int64_t)q.qq);
#define CMP_C(k, ff, qq, sc, d, lo, hi, live, unit, doc, id, sym, name) \
    CMP(k, ff, qq, sc, d, lo, hi, live, unit, doc)
    MC_CONFIG_TABLE(CMP, CMP_C)
}

/* Each field just beyond its maximum is refused by both validators; the
 * maximum itself is accepted by both. */
static void test_every_range_enforced(void **s)
{
    (void)s;
    mc_config_t f;
    mcq_config_t q;
#define BEYOND_F_REAL(x, sc, hi) x = (float)(hi) / (float)(sc) * 1.001f + 1e-9f
#define BEYOND_F_SREAL(x, sc, hi) BEYOND_F_REAL(x, sc, hi)
#define BEYOND_F_UINT(x, sc, hi) x = (hi) + 1u
#define BEYOND_F_CTRL(x, sc, hi) x = (mc_ctrl_mode_t)((int)(hi) + 1)
#define BEYOND_F_TRAJ(x, sc, hi) x = (mc_traj_kind_t)((int)(hi) + 1)
#define AT_F_REAL(x, sc, hi) x = (float)(hi) / (float)(sc)
#define AT_F_SREAL(x, sc, hi) AT_F_REAL(x, sc, hi)
#define AT_F_UINT(x, sc, hi) x = (hi)
#define AT_F_CTRL(x, sc, hi) x = (hi)
#define AT_F_TRAJ(x, sc, hi) x = (hi)
#define RNG(k, ff, qq, sc, d, lo, hi, live, unit, doc)                          \
    mc_config_default(&f);                                                      \
    AT_F_##k(f.ff, sc, hi);                                                     \
    assert_int_equal(mc_config_validate(&f), MC_OK);                            \
    assert_int_equal(mc_config_to_fixed(&f, &q), MC_OK);                        \
    assert_int_equal((int64_t)q.qq, (int64_t)(hi));                             \
    mc_config_default(&f);                                                      \
    BEYOND_F_##k(f.ff, sc, hi);                                                 \
    assert_int_equal(mc_config_validate(&f), MC_ERR_RANGE);                     \
    mcq_config_default(&q);                                                     \
    q.qq = (__typeof__(q.qq))((int64_t)(hi) + 1);                               \
    assert_int_equal(mcq_config_validate(&q), MC_ERR_RANGE);
#define RNG_C(k, ff, qq, sc, d, lo, hi, live, unit, doc, id, sym, name) \
    RNG(k, ff, qq, sc, d, lo, hi, live, unit, doc)
    MC_CONFIG_TABLE(RNG, RNG_C)
    mc_config_default(&f);
    f.rho_v = NAN;
    assert_int_equal(mc_config_validate(&f), MC_ERR_NONFINITE);
    assert_int_equal(mc_config_to_fixed(&f, &q), MC_ERR_NONFINITE);
}

/* The CAN table is the schema's XC rows: ids 0..COUNT-1 once each; the
 * record of version 2 (v and xi appended as ids 10 and 11). */
static void test_can_table(void **s)
{
    (void)s;
    assert_int_equal(MC_CAN_P_COUNT, 12);
    assert_int_equal(MC_PARAMS_RECORD_BYTES, 60u);
    assert_int_equal(MC_PARAMS_VERSION, 2u);
    static const char *const names[12] = {"j_a",     "lambda",   "rho",         "gamma",
                                          "u_limit", "vel_tau",  "tel_rate",    "node_id",
                                          "cmd_timeout", "pos_limit", "v", "xi"};
    for (uint32_t id = 0; id < 12u; ++id) {
        const mc_can_param_info_t *p = mc_can_param_info(id);
        assert_non_null(p);
        assert_string_equal(p->name, names[id]);
        assert_true(p->min == (float)p->qmin / (float)p->scale);
        assert_int_equal(mc_params_check(id, p->min), MC_CAN_ERR_NONE);
        assert_int_equal(mc_params_check(id, p->max), MC_CAN_ERR_NONE);
        assert_int_equal(mc_params_check(id, p->max * 1.01f + 1.0f), MC_CAN_ERR_RANGE);
        assert_int_equal(mc_params_check(id, INFINITY), MC_CAN_ERR_NONFINITE);
        assert_int_equal(mc_params_check(id, NAN), MC_CAN_ERR_NONFINITE);
    }
    assert_null(mc_can_param_info(12u));
    assert_int_equal(mc_params_check(7u, 2.5f), MC_CAN_ERR_RANGE); /* node: whole */
    assert_int_equal(mc_params_check(1u, -30.0f), MC_CAN_ERR_RANGE);
    mc_params_t p;
    mc_params_default(&p);
    assert_true(p.v[MC_CAN_P_CMD_TIMEOUT] == 500.0f);
    assert_true(p.v[MC_CAN_P_POS_LIMIT] == 100.0f);
    assert_true(p.v[MC_CAN_P_J_A] == 6.87e-5f);
}

static uint64_t rng = 0x9E3779B97F4A7C15ULL;
static uint32_t next_u32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* The integer-only check (the Cortex-M0 runs it) against a double
 * reference, on values spread log-uniformly over and beyond each range. */
static void test_integer_check_matches_double(void **s)
{
    (void)s;
    for (uint32_t id = 0; id < (uint32_t)MC_CAN_P_COUNT; ++id) {
        const mc_can_param_info_t *p = mc_can_param_info(id);
        const double sc = (double)p->scale;
        const double hi = (double)p->qmax / sc;
        for (int i = 0; i < 20000; ++i) {
            const double u = (double)next_u32() / 4294967296.0;
            double v = hi * pow(10.0, -12.0 * u + 0.5);
            if ((next_u32() & 7u) == 0u) {
                v = -v;
            }
            if ((next_u32() & 3u) == 0u && p->integer) {
                v = floor(v);
            }
            const float x = (float)v;
            int64_t q = 0;
            const mc_can_err_t e = mc_params_check_fixed(id, x, &q);
            const double ref = (double)x * sc;
            const double r = (ref >= 0.0) ? floor(ref + 0.5) : -floor(-ref + 0.5);
            const bool whole = floor((double)x) == (double)x;
            const bool in = r >= (double)p->qmin && r <= (double)p->qmax;
            if (in && (!p->integer || whole)) {
                assert_int_equal(e, MC_CAN_ERR_NONE);
                assert_true((double)q == r);
            } else {
                assert_int_equal(e, MC_CAN_ERR_RANGE);
            }
        }
    }
}

/* Every corner of the CAN-settable control ranges builds a drive, in both
 * arithmetics: a value the tick accepts can always be built later. */
static void test_every_can_corner_builds(void **s)
{
    (void)s;
    static const uint32_t ids[6] = {MC_CAN_P_J_A,    MC_CAN_P_LAMBDA,  MC_CAN_P_RHO,
                                    MC_CAN_P_GAMMA,  MC_CAN_P_U_LIMIT, MC_CAN_P_VEL_TAU};
    static mc_drive_t d;
    static mc_drive_cfg_t c;
    hal_host_reset();
    for (int a = 0; a < 2; ++a) {
        for (uint32_t m = 0; m < 64u; ++m) {
            mc_params_t p;
            mc_params_default(&p);
            for (uint32_t b = 0; b < 6u; ++b) {
                const mc_can_param_info_t *info = mc_can_param_info(ids[b]);
                p.v[ids[b]] = ((m >> b) & 1u) ? info->max : info->min;
            }
            mc_drive_cfg_default(&c, (mc_arith_t)a);
            mc_params_to_config(&p, &c.f);
            mc_params_to_fixed(&p, &c.q);
            assert_int_equal(mc_drive_init(&d, &c), MC_OK);
            assert_int_equal(mc_drive_start(&d), MC_OK);
            for (int k = 0; k < 3; ++k) {
                mc_drive_tick(&d);
            }
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_agree),
        cmocka_unit_test(test_every_range_enforced),
        cmocka_unit_test(test_can_table),
        cmocka_unit_test(test_integer_check_matches_double),
        cmocka_unit_test(test_every_can_corner_builds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
