/* The application tick on the host HAL port: the pipeline order, the DAC
 * coding it writes, and the safe output when stopped. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_app.h"
#include "mc_out.h"

static mc_app_t app;

static int setup(void **state)
{
    (void)state;
    hal_host_reset();
    mc_config_t c;
    mc_config_default(&c);
    assert_int_equal(mc_app_init(&app, &c), MC_OK);
    assert_int_equal(hal_tick_start(MC_TICK_US, mc_app_tick, &app), HAL_OK);
    return 0;
}

static void test_stopped_drive_outputs_zero(void **state)
{
    (void)state;
    hal_host_set_encoder_counts(5000);
    assert_true(hal_host_fire_tick());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_tick_start(MC_TICK_US, mc_app_tick, &app), HAL_ERR_BUSY);
}

static void test_tick_runs_pipeline(void **state)
{
    (void)state;
    hal_host_set_encoder_counts(0);
    assert_int_equal(mc_app_start(&app), MC_OK);
    assert_true(hal_host_amp_enabled());

    /* Reference the tick must use: a fresh copy of the same stages. */
    mc_smc_t smc;
    mc_traj_t tr;
    assert_int_equal(mc_smc_init(&smc, &app.cfg), MC_OK);
    assert_int_equal(mc_traj_init(&tr, &app.cfg, 0.0f), MC_OK);

    const float q = MC_TWO_PI_F / 90000.0f;
    for (int k = 0; k < 200; ++k) {
        const int32_t cnt = -3 * k; /* lagging and moving backwards */
        hal_host_set_encoder_counts(cnt);
        assert_true(hal_host_fire_tick());
        const mc_ref_t r = mc_traj_step(&tr);
        mc_ctrl_in_t in = {r.theta_rad, r.omega_rad_s, r.alpha_rad_s2, (float)cnt * q,
                           app.tel.omega_est_rad_s};
        const mc_ctrl_out_t out = mc_smc_step(&smc, &in);
        assert_float_equal(app.tel.theta_ref_rad, r.theta_rad, 0.0f);
        assert_float_equal(app.tel.u_cmd_v, out.u_v, 0.0f);
        assert_int_equal(hal_host_dac_code(), mc_out_dac_code(mc_out_clamp_v(out.u_v, 10.0f)));
        if (k > 0) {
            assert_true(hal_host_dac_code() > MC_DAC_CODE_ZERO); /* pushes forward */
        }
    }
    assert_int_equal(app.ticks, 200);
    mc_app_stop(&app);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
}

static void test_rejects_bad_config(void **state)
{
    (void)state;
    mc_config_t c;
    mc_config_default(&c);
    c.gamma_rad_s = 0.0f;
    mc_app_t other;
    assert_int_equal(mc_app_init(&other, &c), MC_ERR_RANGE);
    assert_int_equal(mc_app_init(NULL, &c), MC_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_stopped_drive_outputs_zero, setup),
        cmocka_unit_test_setup(test_tick_runs_pipeline, setup),
        cmocka_unit_test(test_rejects_bad_config),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
