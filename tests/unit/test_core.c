/* SPDX-License-Identifier: MIT */
/* Unit tests of the portable control core through its public API. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mc_config.h"
#include "mc_out.h"
#include "mc_smc.h"
#include "mc_traj.h"
#include "mc_vel.h"

static mc_config_t cfg_default(void)
{
    mc_config_t c;
    mc_config_default(&c);
    return c;
}

/* ---- configuration ---- */

static void test_config_default_is_valid(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    assert_int_equal(mc_config_validate(&c), MC_OK);
    assert_int_equal(mc_config_validate(NULL), MC_ERR_NULL);
}

static void test_config_rejects_bad_values(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    c.design_j_kg_m2 = 0.0f;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    c = cfg_default();
    c.lambda_rad_s = -1.0f;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    c = cfg_default();
    c.rho_v = NAN;
    assert_int_equal(mc_config_validate(&c), MC_ERR_NONFINITE);
    c = cfg_default();
    c.gamma_rad_s = INFINITY;
    assert_int_equal(mc_config_validate(&c), MC_ERR_NONFINITE);
    c = cfg_default();
    c.u_limit_v = 12.0f;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    c = cfg_default();
    c.enc_counts_per_rev = 2u;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    c = cfg_default();
    c.traj_duration_s = 0.0f;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    c = cfg_default();
    c.ctrl_mode = (mc_ctrl_mode_t)7;
    assert_int_equal(mc_config_validate(&c), MC_ERR_RANGE);
    mc_smc_t smc = {0};
    assert_int_equal(mc_smc_init(&smc, &c), MC_ERR_RANGE);
    assert_float_equal(smc.rho_v, 0.0f, 0.0f); /* untouched on failure */
}

/* ---- sliding surface and control law ---- */

static void test_smc_surface_design(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    mc_smc_t smc;
    assert_int_equal(mc_smc_init(&smc, &c), MC_OK);
    /* a = v/J = 1.041e-3/6.87e-5, b = k/(J n) = 0.21/(6.87e-5*50). */
    assert_float_equal(smc.a_1_s, 15.152838f, 1e-4f);
    assert_float_equal(smc.b_rad_s2_per_v, 61.135371f, 1e-3f);
    assert_float_equal(smc.m_rad_s, 30.0f, 0.0f);
    assert_float_equal(smc.s1_rad_s, 30.0f, 0.0f);
    assert_float_equal(smc.s2, 1.0f, 0.0f);
    /* k_eq = (a - lambda)/b = (15.152838 - 30)/61.135371 = -0.242857 V s/rad. */
    assert_float_equal(smc.k_eq_v_s_rad, -0.2428571f, 1e-5f);

    /* Design inertia scales b and a: J_a = 20 J gives k_eq = (v - lambda J_a) n / k. */
    c.design_j_kg_m2 = 20.0f * MC_RH8D_J_KG_M2;
    assert_int_equal(mc_smc_init(&smc, &c), MC_OK);
    const float k_eq = (1.041e-3f - 30.0f * 20.0f * 6.87e-5f) * 50.0f / 0.21f;
    assert_float_equal(smc.k_eq_v_s_rad, k_eq, 1e-4f);
}

static void test_smc_hand_computed_states(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    mc_smc_t smc;
    assert_int_equal(mc_smc_init(&smc, &c), MC_OK);

    /* At rest on the reference: no output. */
    mc_ctrl_in_t in = {0};
    mc_ctrl_out_t out = mc_smc_step(&smc, &in);
    assert_float_equal(out.u_v, 0.0f, 0.0f);
    assert_float_equal(out.s_rad_s, 0.0f, 0.0f);

    /* 1 mrad behind a resting reference: s = 30*(-1e-3) = -0.03 rad/s,
     * u_n = -2.5 * (-0.03)/(0.03 + 0.02) = +1.5 V, drives toward the reference. */
    in.theta_ref_rad = 1.0e-3f;
    out = mc_smc_step(&smc, &in);
    assert_float_equal(out.s_rad_s, -0.03f, 1e-6f);
    assert_float_equal(out.u_v, 1.5f, 1e-5f);

    /* Moving at the reference velocity 1 rad/s, on position: s = 0 and only
     * the equivalent control acts: u = k_eq * 1 = -0.242857 V. */
    in.theta_ref_rad = 0.5f;
    in.theta_meas_rad = 0.5f;
    in.omega_ref_rad_s = 1.0f;
    in.omega_est_rad_s = 1.0f;
    out = mc_smc_step(&smc, &in);
    assert_float_equal(out.s_rad_s, 0.0f, 1e-6f);
    assert_float_equal(out.u_v, -0.2428571f, 1e-5f);

    /* Far from the surface u_n tends to -rho sign(s). */
    in.theta_meas_rad = 0.5f + 1.0f;
    out = mc_smc_step(&smc, &in);
    assert_float_equal(out.s_rad_s, 30.0f, 1e-4f);
    assert_float_equal(out.u_v, -0.2428571f - 2.5f * 30.0f / 30.02f, 1e-4f);
}

/* ---- velocity estimator ---- */

static void test_vel_constant_rate_and_priming(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    mc_vel_t v;
    assert_int_equal(mc_vel_init(&v, &c), MC_OK);
    const float q = MC_TWO_PI_F / 90000.0f;
    /* First sample only primes: no velocity from an arbitrary start count. */
    assert_float_equal(mc_vel_step(&v, 123456), 0.0f, 0.0f);
    /* 10 counts per ms: raw rate 10 q / 1e-3; low-pass alpha = 1/3 converges. */
    float w = 0.0f;
    int32_t cnt = 123456;
    for (int i = 0; i < 60; ++i) {
        cnt += 10;
        w = mc_vel_step(&v, cnt);
    }
    assert_float_equal(w, 10.0f * q / 1.0e-3f, 1e-5f);
    /* One step response: alpha = T/(tau+T) = 1e-3/3e-3. */
    mc_vel_reset(&v);
    (void)mc_vel_step(&v, 0);
    w = mc_vel_step(&v, 3);
    assert_float_equal(w, (3.0f * q / 1.0e-3f) / 3.0f, 1e-5f);
}

static void test_vel_wraps_across_int32(void **state)
{
    (void)state;
    mc_config_t c = cfg_default();
    c.vel_tau_s = 0.0f; /* raw difference */
    mc_vel_t v;
    assert_int_equal(mc_vel_init(&v, &c), MC_OK);
    (void)mc_vel_step(&v, INT32_MAX - 2);
    const float w = mc_vel_step(&v, INT32_MIN + 2); /* +5 counts across the wrap */
    assert_float_equal(w, 5.0f * (MC_TWO_PI_F / 90000.0f) / 1.0e-3f, 1e-4f);
}

/* ---- trajectory ---- */

static void test_traj_move_endpoints_and_derivatives(void **state)
{
    (void)state;
    mc_traj_t tr;
    assert_int_equal(mc_traj_start(&tr, MC_TRAJ_MOVE, 0.25f, 1.0f, 1.0f), MC_OK);
    mc_ref_t prev = mc_traj_step(&tr);
    assert_float_equal(prev.theta_rad, 0.25f, 0.0f);
    assert_float_equal(prev.omega_rad_s, 0.0f, 0.0f);
    assert_float_equal(prev.alpha_rad_s2, 0.0f, 0.0f);
    float peak_w = 0.0f;
    float peak_a = 0.0f;
    for (int k = 1; k <= 1000; ++k) {
        const mc_ref_t r = mc_traj_step(&tr);
        /* Derivatives agree with differences of the previous quantity. */
        const float dth = (r.theta_rad - prev.theta_rad) / 1.0e-3f;
        const float mid_w = 0.5f * (r.omega_rad_s + prev.omega_rad_s);
        assert_float_equal(dth, mid_w, 2e-3f);
        const float dw = (r.omega_rad_s - prev.omega_rad_s) / 1.0e-3f;
        const float mid_a = 0.5f * (r.alpha_rad_s2 + prev.alpha_rad_s2);
        assert_float_equal(dw, mid_a, 2e-2f);
        peak_w = fmaxf(peak_w, r.omega_rad_s);
        peak_a = fmaxf(peak_a, fabsf(r.alpha_rad_s2));
        prev = r;
    }
    assert_float_equal(prev.theta_rad, 1.25f, 1e-6f);
    assert_float_equal(prev.omega_rad_s, 0.0f, 1e-6f);
    assert_true(mc_traj_done(&tr));
    assert_float_equal(peak_w, 1.875f, 1e-3f);
    assert_float_equal(peak_a, 5.7735f, 1e-2f);
    /* Holds after the move. */
    const mc_ref_t hold = mc_traj_step(&tr);
    assert_float_equal(hold.theta_rad, 1.25f, 0.0f);
}

static void test_traj_sine_and_rejects(void **state)
{
    (void)state;
    mc_traj_t tr;
    assert_int_equal(mc_traj_start(&tr, MC_TRAJ_SINE, 0.0f, 1.0f, 2.0f), MC_OK);
    const mc_ref_t r0 = mc_traj_step(&tr);
    assert_float_equal(r0.theta_rad, 0.0f, 1e-7f);
    assert_float_equal(r0.omega_rad_s, 0.0f, 1e-6f);
    for (int k = 1; k < 1000; ++k) {
        (void)mc_traj_step(&tr);
    }
    const mc_ref_t half = mc_traj_step(&tr); /* t = 1 s, half period: peak */
    assert_float_equal(half.theta_rad, 1.0f, 1e-6f);
    assert_float_equal(half.omega_rad_s, 0.0f, 1e-5f);
    assert_float_equal(half.alpha_rad_s2, -0.5f * MC_PI_F * MC_PI_F, 1e-4f);
    assert_false(mc_traj_done(&tr));
    assert_int_equal(mc_traj_start(&tr, MC_TRAJ_MOVE, 0.0f, 1.0f, 0.0f), MC_ERR_RANGE);
    assert_int_equal(mc_traj_start(&tr, MC_TRAJ_MOVE, NAN, 1.0f, 1.0f), MC_ERR_NONFINITE);
}

/* The sine's rotated phase against sin/cos in double of 2 pi k / N over
 * three periods of short, odd, the default and long periods: within
 * 2e-7 (measured 0.8-1.15e-7; sinf/cosf of the phase every tick, before
 * the rotation, reached 1.5e-7), theta*, omega*, alpha* within 4e-7 of
 * their scale, and every period starts exactly at sin 0, cos 1. */
/* Every period of 1 .. 520 ticks (the short periods, where 15 rotations
 * between anchors would cover up to half a turn, and both sides of
 * MC_TRAJ_ROTATE_MIN_TICKS), then a few long ones. */
static void test_traj_sine_rotation_precision(void **state)
{
    (void)state;
    const float long_s[] = {0.05f, 0.137f, 1.0f, 2.0f, 7.919f, 60.0f};
    const size_t n_short = 520u;
    for (size_t i = 0; i < n_short + sizeof long_s / sizeof long_s[0]; ++i) {
        const float d_s = (i < n_short) ? (float)(i + 1u) * 1e-3f : long_s[i - n_short];
        mc_traj_t tr;
        assert_int_equal(mc_traj_start(&tr, MC_TRAJ_SINE, 0.25f, 1.0f, d_s), MC_OK);
        const uint32_t n = tr.clk.duration_ticks;
        double worst = 0.0;
        for (uint32_t k = 0; k < 3u * n; ++k) {
            const uint32_t ph = k % n;
            const double a = 2.0 * 3.14159265358979323846 * (double)ph / (double)n;
            const double sn = (double)(tr.sin_a + tr.dsin);
            const double cs = (double)(tr.cos_a + tr.dcos);
            const double err = fmax(fabs(sn - sin(a)), fabs(cs - cos(a)));
            worst = fmax(worst, err);
            if (ph == 0u) {
                assert_true(tr.sin_a + tr.dsin == 0.0f);
                assert_true(tr.cos_a + tr.dcos == 1.0f);
            }
            const mc_ref_t r = mc_traj_step(&tr);
            const double w = 2.0 * 3.14159265358979323846 / ((double)n * 1e-3);
            assert_true(fabs((double)r.theta_rad - (0.25 + 0.5 * (1.0 - cos(a)))) < 4.0e-7);
            assert_true(fabs((double)r.omega_rad_s - 0.5 * w * sin(a)) < 4.0e-7 * 0.5 * w);
            assert_true(fabs((double)r.alpha_rad_s2 - 0.5 * w * w * cos(a)) <
                        4.0e-7 * 0.5 * w * w);
        }
        assert_true(worst < 2.0e-7);
    }
}

/* ---- output stage ---- */

static void test_out_clamp_and_dac_coding(void **state)
{
    (void)state;
    assert_float_equal(mc_out_clamp_v(12.0f, 10.0f), 10.0f, 0.0f);
    assert_float_equal(mc_out_clamp_v(-12.0f, 10.0f), -10.0f, 0.0f);
    assert_float_equal(mc_out_clamp_v(3.0f, 10.0f), 3.0f, 0.0f);
    assert_float_equal(mc_out_clamp_v(NAN, 10.0f), 0.0f, 0.0f);
    assert_int_equal(mc_out_dac_code(0.0f), 0x8000);
    assert_int_equal(mc_out_dac_code(-10.0f), 0x0000);
    assert_int_equal(mc_out_dac_code(10.0f), 0xFFFF);
    assert_int_equal(mc_out_dac_code(-20.0f), 0x0000);
    assert_int_equal(mc_out_dac_code(NAN), 0x8000);
    assert_int_equal(mc_out_dac_code(MC_DAC_LSB_V), 0x8001);
    assert_int_equal(mc_out_dac_code(-0.4f * MC_DAC_LSB_V), 0x8000); /* rounds */
    assert_int_equal(mc_out_dac_code(5.0f), 0x8000 + 16384);
    assert_float_equal(mc_out_dac_volts(0x8000), 0.0f, 0.0f);
    assert_float_equal(mc_out_dac_volts(0x0000), -10.0f, 0.0f);
    for (float u = -9.99f; u < 9.99f; u += 0.37f) {
        assert_float_equal(mc_out_dac_volts(mc_out_dac_code(u)), u, 0.5f * MC_DAC_LSB_V + 1e-6f);
    }
}

/* The DAC coding rounds as lroundf does (it no longer calls it): checked at
 * every code's half-way point and the few floats either side of it, where
 * a rounding shortcut would go wrong. */
static uint16_t dac_code_lroundf(float u_v)
{
    const float c = u_v * (65536.0f / 20.0f) + 32768.0f;
    if (isnan(c) || c <= 0.0f) {
        return isnan(c) ? 0x8000u : 0u;
    }
    return (c >= 65535.0f) ? 65535u : (uint16_t)lroundf(c);
}

static void test_out_dac_code_rounds_as_lroundf(void **state)
{
    (void)state;
    unsigned long checked = 0;
    for (uint32_t k = 0; k < 65535u; ++k) {
        float u = ((float)k + 0.5f - 32768.0f) / (65536.0f / 20.0f);
        for (int i = 0; i < 3; ++i) {
            u = nextafterf(u, -INFINITY);
        }
        for (int i = 0; i < 7; ++i) {
            assert_int_equal(mc_out_dac_code(u), dac_code_lroundf(u));
            u = nextafterf(u, INFINITY);
            checked++;
        }
    }
    assert_true(checked == 7ul * 65535ul);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_default_is_valid),
        cmocka_unit_test(test_config_rejects_bad_values),
        cmocka_unit_test(test_smc_surface_design),
        cmocka_unit_test(test_smc_hand_computed_states),
        cmocka_unit_test(test_vel_constant_rate_and_priming),
        cmocka_unit_test(test_vel_wraps_across_int32),
        cmocka_unit_test(test_traj_move_endpoints_and_derivatives),
        cmocka_unit_test(test_traj_sine_and_rejects),
        cmocka_unit_test(test_traj_sine_rotation_precision),
        cmocka_unit_test(test_out_clamp_and_dac_coding),
        cmocka_unit_test(test_out_dac_code_rounds_as_lroundf),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
