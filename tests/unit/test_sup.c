/* SPDX-License-Identifier: MIT */
/* The supervisor: transitions only through defined events, amplifier only
 * in RUNNING, each fault detected, latched and cleared only when gone. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mc_sup.h"
#include "mc_supchk.h"

/* The float checks and the shared supervisor together, as mc_drive runs
 * them each tick (no fault ramp here: tests/unit/test_app_sup.c has it). */
typedef struct {
    int32_t enc_counts;
    float theta_meas_rad;
    float theta_ref_rad;
    float omega_est_rad_s;
    float u_cmd_v;
    bool amp_fault_line;
    uint32_t overruns;
    bool host_alive;
    bool param_corrupt;
} sup_input_t;

static mc_sup_t sup;
static mc_supchk_t chk;

static uint16_t check(const sup_input_t *in)
{
    bool hard = false;
    const uint16_t numeric =
        mc_supchk_step(&chk, in->theta_meas_rad, in->theta_ref_rad, in->omega_est_rad_s,
                       in->u_cmd_v, sup.sm.state == MC_SUP_RUNNING, &hard);
    const mc_sup_in_t s = {in->enc_counts, in->amp_fault_line, in->overruns, in->host_alive,
                           in->param_corrupt, numeric, hard, false};
    return mc_sup_check(&sup, &s);
}

static int setup(void **state)
{
    (void)state;
    mc_sup_limits_t l;
    mc_sup_limits_default(&l, 90000u);
    l.cmd_timeout_ticks = 100u;
    l.following_urad = 200000;
    assert_int_equal(mc_sup_init(&sup, &l), MC_OK);
    assert_int_equal(mc_supchk_init(&chk, &l), MC_OK);
    return 0;
}

static sup_input_t quiet(void)
{
    sup_input_t in = {0};
    in.host_alive = true;
    return in;
}

static void run_to_running(void)
{
    assert_int_equal(mc_supsm_enable(&sup.sm), MC_OK);
    assert_int_equal(mc_sup_start(&sup), MC_OK);
    assert_true(mc_supsm_amp_allowed(&sup.sm));
}

static void test_transitions(void **state)
{
    (void)state;
    assert_int_equal(sup.sm.state, MC_SUP_DISABLED);
    assert_false(mc_supsm_amp_allowed(&sup.sm));
    assert_int_equal(mc_sup_start(&sup), MC_ERR_STATE); /* must enable first */
    assert_int_equal(mc_supsm_stop(&sup.sm), MC_ERR_STATE);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_ERR_STATE);
    assert_int_equal(mc_supsm_enable(&sup.sm), MC_OK);
    assert_false(mc_supsm_amp_allowed(&sup.sm)); /* READY: amplifier still off */
    assert_int_equal(mc_supsm_enable(&sup.sm), MC_ERR_STATE);
    assert_int_equal(mc_sup_start(&sup), MC_OK);
    assert_true(mc_supsm_amp_allowed(&sup.sm));
    assert_int_equal(mc_supsm_stop(&sup.sm), MC_OK);
    assert_int_equal(sup.sm.state, MC_SUP_READY);
    assert_int_equal(mc_supsm_disable(&sup.sm), MC_OK);
    assert_int_equal(sup.sm.state, MC_SUP_DISABLED);
    assert_string_equal(mc_sup_state_name(MC_SUP_FAULT), "fault");
}

static void test_following_error_latches(void **state)
{
    (void)state;
    run_to_running();
    sup_input_t in = quiet();
    in.theta_ref_rad = 0.1f;
    assert_int_equal(check(&in), 0);
    in.theta_ref_rad = 0.3f; /* 0.3 rad behind, limit 0.2 */
    assert_int_equal(check(&in), MC_FAULT_FOLLOWING);
    assert_int_equal(sup.sm.state, MC_SUP_FAULT);
    assert_false(mc_supsm_amp_allowed(&sup.sm));
    assert_int_equal(mc_sup_start(&sup), MC_ERR_STATE);
    /* Stopped in FAULT the following error is no longer a present condition. */
    assert_int_equal(check(&in), 0);
    assert_int_equal(sup.sm.latched, MC_FAULT_FOLLOWING);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
    assert_int_equal(sup.sm.state, MC_SUP_DISABLED);
    assert_int_equal(sup.sm.latched, 0);
}

static void test_amp_fault_clears_only_when_gone(void **state)
{
    (void)state;
    run_to_running();
    sup_input_t in = quiet();
    in.amp_fault_line = true;
    assert_int_equal(check(&in) & MC_FAULT_AMP, MC_FAULT_AMP);
    assert_int_equal(sup.sm.state, MC_SUP_FAULT);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_ERR_STATE); /* line still asserted */
    in.amp_fault_line = false;
    (void)check(&in);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
    assert_string_equal(mc_sup_fault_name(MC_FAULT_AMP), "amplifier_fault");
}

static void test_encoder_stale_and_jump(void **state)
{
    (void)state;
    run_to_running();
    sup_input_t in = quiet();
    in.u_cmd_v = 5.0f; /* driven hard, count never moves */
    uint16_t f = 0;
    int ticks = 0;
    while (f == 0 && ticks < 1000) {
        f = check(&in);
        ticks++;
    }
    assert_int_equal(f, MC_FAULT_ENC_STALE);
    assert_int_equal(ticks, 51); /* first tick primes, then 50 stale ticks */

    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
    run_to_running();
    in = quiet();
    in.enc_counts = 1000;
    (void)check(&in);
    in.enc_counts = 1000 + 901;
    assert_int_equal(check(&in), MC_FAULT_ENC_JUMP);
}

static void test_timeout_overspeed_limits_overrun_nonfinite(void **state)
{
    (void)state;
    run_to_running();
    sup_input_t in = quiet();
    in.host_alive = false;
    uint16_t f = 0;
    int ticks = 0;
    while (f == 0 && ticks < 1000) {
        f = check(&in);
        ticks++;
    }
    assert_int_equal(f, MC_FAULT_CMD_TIMEOUT);
    assert_int_equal(ticks, 100);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);

    sup_input_t a = quiet();
    a.omega_est_rad_s = 41.0f;
    run_to_running();
    assert_int_equal(check(&a), MC_FAULT_OVERSPEED);
    a.omega_est_rad_s = 0.0f;
    (void)check(&a);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
    /* The limit is on the magnitude: backwards too, and 40 rad/s itself
     * is still allowed in either direction. */
    a.omega_est_rad_s = -41.0f;
    run_to_running();
    assert_int_equal(check(&a), MC_FAULT_OVERSPEED);
    a.omega_est_rad_s = 0.0f;
    (void)check(&a);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
    run_to_running();
    a.omega_est_rad_s = -40.0f;
    assert_int_equal(check(&a), 0);
    a.omega_est_rad_s = 40.0f;
    assert_int_equal(check(&a), 0);
    a.omega_est_rad_s = 0.0f;
    assert_int_equal(sup.sm.state, MC_SUP_RUNNING);
    assert_int_equal(mc_supsm_disable(&sup.sm), MC_OK);

    a.theta_meas_rad = -100.5f;
    a.theta_ref_rad = -100.5f;
    run_to_running();
    assert_int_equal(check(&a), MC_FAULT_POS_LIMIT);
    a = quiet();
    (void)check(&a);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);

    run_to_running();
    a.overruns = 1u;
    assert_int_equal(check(&a), MC_FAULT_OVERRUN);
    assert_int_equal(check(&a), 0); /* counted once */
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);

    run_to_running();
    a.u_cmd_v = NAN;
    assert_int_equal(check(&a), MC_FAULT_NONFINITE);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_ERR_STATE);
    a.u_cmd_v = 0.0f;
    (void)check(&a);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);

    mc_supsm_raise(&sup.sm, MC_FAULT_PARAM);
    assert_int_equal(sup.sm.state, MC_SUP_FAULT);
    (void)check(&a);
    assert_int_equal(mc_supsm_clear(&sup.sm), MC_OK);
}

static void test_rejects_bad_limits(void **state)
{
    (void)state;
    mc_sup_limits_t l;
    mc_sup_limits_default(&l, 90000u);
    l.pos_min_urad = 5000000;
    l.pos_max_urad = -5000000;
    mc_sup_t s;
    assert_int_equal(mc_sup_init(&s, &l), MC_ERR_RANGE);
    mc_supchk_t k;
    assert_int_equal(mc_supchk_init(&k, &l), MC_ERR_RANGE);
    mc_sup_limits_default(&l, 90000u);
    l.overspeed_urad_s = 0;
    assert_int_equal(mc_sup_init(&s, &l), MC_ERR_RANGE);
    /* The jump limit is 1 % of a revolution, 2 counts for coarse encoders. */
    mc_sup_limits_default(&l, 90000u);
    assert_int_equal(l.jump_counts, 900);
    mc_sup_limits_default(&l, 100u);
    assert_int_equal(l.jump_counts, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_transitions, setup),
        cmocka_unit_test_setup(test_following_error_latches, setup),
        cmocka_unit_test_setup(test_amp_fault_clears_only_when_gone, setup),
        cmocka_unit_test_setup(test_encoder_stale_and_jump, setup),
        cmocka_unit_test_setup(test_timeout_overspeed_limits_overrun_nonfinite, setup),
        cmocka_unit_test(test_rejects_bad_limits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
