/* SPDX-License-Identifier: MIT */
/* Robust mode and PID baseline through their public API. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mc_config.h"
#include "mc_pid.h"
#include "mc_rsmc.h"

static mc_config_t cfg(void)
{
    mc_config_t c;
    mc_config_default(&c);
    return c;
}

static void test_rsmc_rest_and_initial_inertia(void **state)
{
    (void)state;
    mc_config_t c = cfg();
    mc_rsmc_t r;
    assert_int_equal(mc_rsmc_init(&r, &c), MC_OK);
    /* The estimates start at the configured model: J^ = rob_j0_ratio J_a
     * (1 by default), friction as configured. */
    assert_float_equal(r.jr, c.rob_j0_ratio, 1e-7f);
    assert_float_equal(r.cr, 1.0f, 0.0f);
    assert_float_equal(r.fr, 1.0f, 0.0f);
    mc_ctrl_in_t in = {0};
    for (int k = 0; k < 100; ++k) {
        const mc_ctrl_out_t o = mc_rsmc_step(&r, &in);
        assert_float_equal(o.u_v, 0.0f, 0.0f);
    }
}

/* A shaft moving at a constant 1 rad/s, on a reference doing the same: the
 * observer's velocity converges to it and the output settles to what the
 * model needs to hold that speed (viscous + Coulomb, via d^). */
static void test_rsmc_observer_tracks_velocity(void **state)
{
    (void)state;
    mc_config_t c = cfg();
    mc_rsmc_t r;
    assert_int_equal(mc_rsmc_init(&r, &c), MC_OK);
    mc_ctrl_in_t in = {0};
    for (int k = 0; k < 400; ++k) {
        in.theta_ref_rad = 1.0e-3f * (float)k;
        in.omega_ref_rad_s = 1.0f;
        in.theta_meas_rad = 1.0e-3f * (float)k;
        (void)mc_rsmc_step(&r, &in);
    }
    assert_float_equal(r.omega_hat_rad_s, 1.0f, 1e-3f);
}

/* A broken input (NaN, +inf or -inf in the measurement or the reference
 * angle, a NaN reference acceleration) restarts the observer the same
 * tick: 0 V out, the estimates back to their start, and the next finite
 * samples are controlled again. (An infinite acceleration reference gives
 * a saturated, finite output that tick and is not caught here; the
 * firmware's own trajectory cannot produce one.) */
static void test_rsmc_nonfinite_restarts(void **state)
{
    (void)state;
    mc_config_t c = cfg();
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int field = 0; field < 3; ++field) {
        for (size_t b = 0; b < ((field == 2) ? 1u : 3u); ++b) {
            mc_rsmc_t r;
            assert_int_equal(mc_rsmc_init(&r, &c), MC_OK);
            mc_ctrl_in_t in = {0};
            for (int k = 0; k < 200; ++k) { /* moving: the state is not the start */
                in.theta_ref_rad = 1.0e-3f * (float)k;
                in.omega_ref_rad_s = 1.0f;
                in.theta_meas_rad = 0.9e-3f * (float)k;
                (void)mc_rsmc_step(&r, &in);
            }
            assert_true(fabsf(r.omega_hat_rad_s) > 0.1f);
            mc_ctrl_in_t broken = in;
            if (field == 0) {
                broken.theta_meas_rad = bad[b];
            } else if (field == 1) {
                broken.theta_ref_rad = bad[b];
            } else {
                broken.alpha_ref_rad_s2 = bad[b];
            }
            const mc_ctrl_out_t o = mc_rsmc_step(&r, &broken);
            assert_true(o.u_v == 0.0f);
            assert_true(r.omega_hat_rad_s == 0.0f && r.d_hat_rad_s2 == 0.0f);
            assert_true(r.jr == c.rob_j0_ratio && r.primed == 0);
            const mc_ctrl_out_t next = mc_rsmc_step(&r, &in);
            assert_true(isfinite(next.u_v) && isfinite(r.omega_hat_rad_s));
        }
    }
}

/* A measurement that flips the voltage between large opposite values
 * is what too much loop gain looks like: the guard halves J^. */
static void test_rsmc_gain_guard_halves_inertia(void **state)
{
    (void)state;
    mc_config_t c = cfg();
    mc_rsmc_t r;
    assert_int_equal(mc_rsmc_init(&r, &c), MC_OK);
    const float j0 = r.jr;
    mc_ctrl_in_t in = {0};
    for (int k = 0; k < 40 && r.guard_trips == 0u; ++k) {
        in.theta_meas_rad = ((k / 3) % 2 == 0) ? 0.05f : -0.05f; /* 6 ms period */
        (void)mc_rsmc_step(&r, &in);
    }
    assert_true(r.guard_trips >= 1u);
    assert_true(r.jr <= 0.5f * j0 * 1.0001f);
}

/* Closed loop on a rigid plant of eq. (2) whose Coulomb friction is
 * xi_scale x the model's (well outside the design range), a 1.5 s move at a
 * steady 0.5 rad/s after a 0.2 s ramp: the friction ratio f^/f_a climbs or
 * falls toward the plant's, and the projection holds it in the design
 * range's bounds [0.4, 1.9] (v, xi +/-50 % over k +/-20 %). Returns the
 * final f^/f_a; *fr_min, *fr_max get its extremes over the run. */
static float rsmc_fr_on_friction(float xi_scale, float *fr_min, float *fr_max)
{
    mc_config_t c = cfg();
    mc_rsmc_t r;
    assert_int_equal(mc_rsmc_init(&r, &c), MC_OK);
    const float m = (c.design_j_kg_m2 * c.gear_ratio) / c.k_nm_per_v;
    const float cv = (c.v_nm_s * c.gear_ratio) / c.k_nm_per_v;
    const float f = (xi_scale * c.xi_nm) / c.k_nm_per_v;
    float th = 0.0f;
    float om = 0.0f;
    float u = 0.0f;
    *fr_min = r.fr;
    *fr_max = r.fr;
    for (int k = 0; k < 1700; ++k) {
        const float t = 1.0e-3f * (float)k;
        mc_ctrl_in_t in = {0};
        in.omega_ref_rad_s = (t < 0.2f) ? (2.5f * t) : 0.5f;
        in.alpha_ref_rad_s2 = (t < 0.2f) ? 2.5f : 0.0f;
        in.theta_ref_rad = (t < 0.2f) ? (1.25f * t * t) : (0.05f + (0.5f * (t - 0.2f)));
        in.theta_meas_rad = th;
        u = mc_rsmc_step(&r, &in).u_v;
        *fr_min = fminf(*fr_min, r.fr);
        *fr_max = fmaxf(*fr_max, r.fr);
        for (int i = 0; i < 10; ++i) { /* the plant, 0.1 ms Euler steps */
            const float drive = u - (cv * om);
            float acc;
            if ((fabsf(om) < 1.0e-6f) && (fabsf(drive) <= f)) {
                acc = 0.0f; /* stuck */
                om = 0.0f;
            } else {
                const float dir = (fabsf(om) >= 1.0e-6f) ? ((om > 0.0f) ? 1.0f : -1.0f)
                                                          : ((drive > 0.0f) ? 1.0f : -1.0f);
                acc = (drive - (f * dir)) / m;
            }
            th += 1.0e-4f * om;
            om += 1.0e-4f * acc;
        }
    }
    /* The loop tracked (it is not a broken run that proves nothing). */
    assert_true(fabsf(th - (0.05f + (0.5f * 1.5f))) < 0.01f);
    return r.fr;
}

static void test_rsmc_friction_projection(void **state)
{
    (void)state;
    float lo;
    float hi;
    /* 3 x the model's friction: f^ rises to the upper bound, no further. */
    const float up = rsmc_fr_on_friction(3.0f, &lo, &hi);
    assert_true(hi <= 1.9f * 1.00001f);
    assert_true(up >= 1.85f);
    /* 0.2 x: f^ falls to the lower bound, no further. */
    const float dn = rsmc_fr_on_friction(0.2f, &lo, &hi);
    assert_true(lo >= 0.4f * 0.99999f);
    assert_true(dn <= 0.45f);
    /* On the model's own friction it stays near 1. */
    const float on = rsmc_fr_on_friction(1.0f, &lo, &hi);
    assert_true((on > 0.8f) && (on < 1.25f));
}

static void test_pid_feedforward_and_antiwindup(void **state)
{
    (void)state;
    mc_config_t c = cfg();
    mc_pid_t p;
    assert_int_equal(mc_pid_init(&p, &c), MC_OK);
    /* On the reference, feed-forward only: J n/k * alpha + v n/k * omega. */
    mc_ctrl_in_t in = {0.5f, 1.0f, 2.0f, 0.5f, 1.0f};
    mc_ctrl_out_t o = mc_pid_step(&p, &in);
    const float jn_k = 6.87e-5f * 50.0f / 0.21f;
    const float ff = jn_k * 2.0f + 1.041e-3f * 50.0f / 0.21f * 1.0f;
    assert_float_equal(o.u_v, ff, 1e-5f);
    /* Far behind for a long time: the output saturates and the integrator
     * does not wind up beyond what the limit leaves it. */
    mc_pid_reset(&p);
    mc_ctrl_in_t far = {10.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    for (int k = 0; k < 5000; ++k) {
        o = mc_pid_step(&p, &far);
    }
    assert_float_equal(o.u_v, 10.0f, 0.0f);
    assert_true(p.integ_v <= 10.0f);
    /* Back on target: the output leaves saturation within one tick. */
    mc_ctrl_in_t on = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    o = mc_pid_step(&p, &on);
    assert_true(o.u_v < 10.0f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rsmc_rest_and_initial_inertia),
        cmocka_unit_test(test_rsmc_observer_tracks_velocity),
        cmocka_unit_test(test_rsmc_nonfinite_restarts),
        cmocka_unit_test(test_rsmc_gain_guard_halves_inertia),
        cmocka_unit_test(test_rsmc_friction_projection),
        cmocka_unit_test(test_pid_feedforward_and_antiwindup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
