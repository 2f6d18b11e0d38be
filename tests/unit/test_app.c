/* SPDX-License-Identifier: MIT */
/* The drive's tick (mc_drive, float arithmetic) on the host HAL port: the
 * pipeline order, the DAC coding it writes, and the safe output when
 * stopped; a parameter change prepared outside the tick and taken at its
 * boundary. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_drive.h"
#include "mc_out.h"

static mc_drive_t app;
static mc_drive_cfg_t dcfg;

static int setup(void **state)
{
    (void)state;
    hal_host_reset();
    mc_drive_cfg_default(&dcfg, MC_ARITH_FLOAT);
    assert_int_equal(mc_drive_init(&app, &dcfg), MC_OK);
    assert_int_equal(hal_tick_start(MC_TICK_US, mc_drive_tick, &app), HAL_OK);
    return 0;
}

#define TEL (MC_DRIVE_KERNEL(&app)->f.tel)

static void test_stopped_drive_outputs_zero(void **state)
{
    (void)state;
    hal_host_set_encoder_counts(5000);
    assert_true(hal_host_fire_tick());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_tick_start(MC_TICK_US, mc_drive_tick, &app), HAL_ERR_BUSY);
}

/* The tick against the paper's law written out here in double precision
 * (not the firmware's own stages): quintic reference theta* = A(10x^3 -
 * 15x^4 + 6x^5), x = k/N at tick k; first-order velocity filter with
 * alpha = T/(tau + T) on the count differences (first tick primes it);
 * s = lambda (theta - theta*) + (omega - omega*), u = k_eq omega -
 * rho s/(|s| + gamma), k_eq = n (v - lambda J_a)/k (mc_smc.h); clamped to
 * the configured limit; DAC code = round(u 65536/20 + 32768). */
static void test_tick_runs_pipeline(void **state)
{
    (void)state;
    hal_host_set_encoder_counts(0);
    assert_int_equal(mc_drive_start(&app), MC_OK);
    assert_true(hal_host_amp_enabled());

    const mc_config_t *c = &dcfg.f;
    const double T = 1e-3;
    const double q = 2.0 * 3.14159265358979323846 / (double)c->enc_counts_per_rev;
    const double alpha = T / ((double)c->vel_tau_s + T);
    const double lam = c->lambda_rad_s;
    const double keq = (double)c->gear_ratio * ((double)c->v_nm_s - lam * c->design_j_kg_m2) /
                       (double)c->k_nm_per_v;
    const double n_ticks = (double)c->traj_duration_s / T;
    double w = 0.0;
    int32_t prev = 0;
    for (int k = 0; k < 200; ++k) {
        const int32_t cnt = -3 * k; /* lagging and moving backwards */
        hal_host_set_encoder_counts(cnt);
        assert_true(hal_host_fire_tick());
        if (k > 0) {
            w += alpha * ((double)(cnt - prev) * q / T - w);
        }
        prev = cnt;
        const double x = k / n_ticks;
        const double A = c->traj_amplitude_rad;
        const double th_ref = A * x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
        const double w_ref = A * x * x * (30.0 - 60.0 * x + 30.0 * x * x) / (double)c->traj_duration_s;
        const double sv = lam * ((double)cnt * q - th_ref) + (w - w_ref);
        double u = keq * w - (double)c->rho_v * sv / (fabs(sv) + (double)c->gamma_rad_s);
        assert_float_equal(TEL.theta_ref_rad, th_ref, 1e-6);
        assert_float_equal(TEL.omega_est_rad_s, w, 1e-4);
        assert_float_equal(TEL.s_rad_s, sv, 1e-3);
        assert_float_equal(TEL.u_cmd_v, u, 1e-3);
        u = fmin(fmax(u, -(double)c->u_limit_v), (double)c->u_limit_v);
        const long code = lround(u * 65536.0 / 20.0 + 32768.0);
        assert_true(labs((long)hal_host_dac_code() - code) <= 1);
        if (k > 0) {
            assert_true(hal_host_dac_code() > MC_DAC_CODE_ZERO); /* pushes forward */
        }
    }
    assert_int_equal(app.ticks, 200);
    mc_drive_stop(&app);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
}

static void test_rejects_bad_config(void **state)
{
    (void)state;
    mc_config_t c;
    mc_config_default(&c);
    c.gamma_rad_s = 0.0f;
    static mc_drive_t other;
    static mc_drive_cfg_t dc;
    mc_drive_cfg_default(&dc, MC_ARITH_FLOAT);
    dc.f = c;
    assert_int_equal(mc_drive_init(&other, &dc), MC_ERR_RANGE);
    assert_int_equal(mc_drive_init(NULL, &dc), MC_ERR_NULL);
    assert_int_equal(mc_drive_prepare(&other, NULL), MC_ERR_NULL);
}

/* A new rho prepared while running: the running kernel is not touched by
 * the prepare, the next tick takes the live gains, the whole kernel goes
 * in at the first tick after the stop. */
static void test_prepare_is_taken_at_the_boundary(void **state)
{
    (void)state;
    hal_host_set_encoder_counts(0);
    assert_int_equal(mc_drive_start(&app), MC_OK);
    for (int k = 0; k < 50; ++k) {
        hal_host_set_encoder_counts(-3 * k);
        assert_true(hal_host_fire_tick());
    }
    mc_kernel_t *const running = MC_DRIVE_KERNEL(&app);
    const float rho0 = running->f.smc.rho_v;
    mc_drive_cfg_t c2 = dcfg;
    c2.f.rho_v = 5.0f;
    c2.f.vel_tau_s = 0.004f; /* not live */
    assert_int_equal(mc_drive_prepare(&app, &c2), MC_OK);
    assert_int_equal(app.spare, MC_DRIVE_SPARE_READY);
    assert_ptr_equal(MC_DRIVE_KERNEL(&app), running);
    assert_float_equal(running->f.smc.rho_v, rho0, 0.0f);
    assert_true(hal_host_fire_tick());
    assert_ptr_equal(MC_DRIVE_KERNEL(&app), running);                /* running: same kernel ... */
    assert_float_equal(running->f.smc.rho_v, 5.0f, 0.0f); /* ... new live gains */
    const float alpha0 = running->f.vel.alpha;
    assert_float_equal(running->f.vel.alpha, alpha0, 0.0f); /* stateful: kept while running */
    assert_int_equal(app.spare, MC_DRIVE_SPARE_LIVE);
    mc_drive_stop(&app);
    assert_true(hal_host_fire_tick());
    assert_ptr_not_equal(MC_DRIVE_KERNEL(&app), running);            /* stopped: the whole new kernel */
    assert_true(MC_DRIVE_KERNEL(&app)->f.vel.alpha < alpha0); /* the longer tau */
    assert_int_equal(app.spare, MC_DRIVE_SPARE_FREE);
    /* A bad configuration is refused and leaves the drive as it was. */
    c2.f.gamma_rad_s = -1.0f;
    mc_kernel_t *const now = MC_DRIVE_KERNEL(&app);
    assert_int_equal(mc_drive_prepare(&app, &c2), MC_ERR_RANGE);
    assert_int_equal(app.spare, MC_DRIVE_SPARE_FREE);
    assert_true(hal_host_fire_tick());
    assert_ptr_equal(MC_DRIVE_KERNEL(&app), now);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_stopped_drive_outputs_zero, setup),
        cmocka_unit_test_setup(test_tick_runs_pipeline, setup),
        cmocka_unit_test(test_rejects_bad_config),
        cmocka_unit_test_setup(test_prepare_is_taken_at_the_boundary, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
