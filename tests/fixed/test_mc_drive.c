/* SPDX-License-Identifier: MIT */
/* mc_drive: the one drive over both arithmetics; built once per
 * arithmetic under test (TEST_ARITH: MC_ARITH_FLOAT or MC_ARITH_FIXED). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_drive.h"

static void test_rejects_bad_config(void **state)
{
    (void)state;
    static mc_drive_cfg_t c;
    mc_drive_cfg_default(&c, TEST_ARITH);
    c.q.lambda_mrad_s = 0u;
    c.f.lambda_rad_s = 0.0f;
    static mc_drive_t d;
    assert_int_equal(mc_drive_init(&d, &c), MC_ERR_RANGE);
    assert_int_equal(mc_drive_init(&d, NULL), MC_ERR_NULL);
    c.arith = (mc_arith_t)7;
    assert_int_equal(mc_drive_init(&d, &c), MC_ERR_RANGE);
}

/* Hold: the encoder sits 10 counts past the target, so the drive must push
 * back with u_n ~ -rho lambda e / (lambda |e| + gamma) = -1.71 V. */
static void test_hold_pushes_back(void **state)
{
    (void)state;
    static mc_drive_cfg_t c;
    mc_drive_cfg_default(&c, TEST_ARITH);
    c.q.traj_kind = MC_TRAJ_HOLD;
    c.f.traj_kind = MC_TRAJ_HOLD;
    static mc_drive_t d;
    hal_host_reset();
    assert_int_equal(hal_init(), HAL_OK);
    hal_host_set_encoder_counts(1000);
    assert_int_equal(mc_drive_init(&d, &c), MC_OK);
    assert_int_equal(mc_drive_start(&d), MC_OK);
    hal_host_set_encoder_counts(1010);
    for (int k = 0; k < 5; ++k) {
        mc_drive_tick(&d);
    }
    /* the first tick primes the velocity difference, so omega stays 0 */
    const double e = 10.0 * 6.283185307179586 / 90000.0;
    const double u = -2.5 * 30.0 * e / (30.0 * e + 0.02);
    const double code = 32768.0 + u * 3276.8;
    const int got = mc_drive_dac_code(&d);
    print_message("%s: code %d, expected ~%.0f\n", mc_arith_name(d.arith), got, code);
    assert_true(got > code - 2.0 && got < code + 2.0);
    assert_int_equal(hal_host_dac_code(), got);
    mc_drive_stop(&d);
    assert_int_equal(hal_host_dac_code(), 0x8000);
}

/* One sample in, one output out, without the HAL: a stopped drive gives
 * 0 V and the amplifier off whatever it reads. */
static void test_step_without_hal(void **state)
{
    (void)state;
    static mc_drive_cfg_t c;
    mc_drive_cfg_default(&c, TEST_ARITH);
    static mc_drive_t d;
    assert_int_equal(mc_drive_init(&d, &c), MC_OK);
    const mc_drive_in_t in = {123456, false, 0u, false};
    const mc_drive_out_t out = mc_drive_step(&d, &in);
    assert_int_equal(out.dac_code, 0x8000);
    assert_false(out.amp_on);
    const mc_drive_in_t amp = {0, true, 0u, false};
    (void)mc_drive_step(&d, &amp);
    assert_int_equal(mc_drive_state(&d), MC_SUP_FAULT);
    /* the step from 123456 counts to 0 is a jump (and an over-speed) */
    assert_int_equal(mc_drive_latched(&d) & (MC_FAULT_AMP | MC_FAULT_ENC_JUMP),
                     MC_FAULT_AMP | MC_FAULT_ENC_JUMP);
}

/* Commands from where the reference stands, in either arithmetic. */
static void test_move_and_hold(void **state)
{
    (void)state;
    static mc_drive_cfg_t c;
    mc_drive_cfg_default(&c, TEST_ARITH);
    static mc_drive_t d;
    hal_host_reset();
    assert_int_equal(hal_init(), HAL_OK);
    assert_int_equal(mc_drive_init(&d, &c), MC_OK);
    mc_sup_limits_t l = d.lim;
    l.stale_ticks = 100000u; /* no plant here: the shaft never moves */
    assert_int_equal(mc_drive_set_limits(&d, &l), MC_OK);
    assert_int_equal(mc_drive_start(&d), MC_OK);
    mc_drive_hold_start(&d);
    assert_int_equal(mc_drive_move(&d, 500000, 100u), MC_OK);
    for (int k = 0; k < 150; ++k) {
        mc_drive_tick(&d);
    }
    mc_tel_wire_t w;
    if (d.arith == MC_ARITH_FIXED) {
        mcq_pipe_wire_tel(&MC_DRIVE_KERNEL(&d)->q, &w);
        assert_true(w.theta_ref_urad >= 499999 && w.theta_ref_urad <= 500001);
    } else {
        assert_true(MC_DRIVE_KERNEL(&d)->f.tel.theta_ref_rad > 0.4999f && MC_DRIVE_KERNEL(&d)->f.tel.theta_ref_rad < 0.5001f);
    }
    assert_int_equal(mc_drive_hold(&d, -250000), MC_OK);
    mc_drive_tick(&d);
    if (d.arith == MC_ARITH_FIXED) {
        mcq_pipe_wire_tel(&MC_DRIVE_KERNEL(&d)->q, &w);
        assert_true(w.theta_ref_urad >= -250001 && w.theta_ref_urad <= -249999);
    } else {
        assert_true(MC_DRIVE_KERNEL(&d)->f.tel.theta_ref_rad > -0.2501f && MC_DRIVE_KERNEL(&d)->f.tel.theta_ref_rad < -0.2499f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rejects_bad_config),
        cmocka_unit_test(test_hold_pushes_back),
        cmocka_unit_test(test_step_without_hal),
        cmocka_unit_test(test_move_and_hold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
