/* SPDX-License-Identifier: MIT */
/* The application's CAN service on the host HAL port: commands, rejection
 * of malformed frames, command timeout, telemetry, heartbeat, persistence. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_app_can.h"
#include "mc_out.h"
#include "mcq_smc.h"

#define NODE 1u

typedef struct {
    uint8_t buf[MC_PARAMS_RECORD_BYTES + 8u];
    uint32_t len;
    int fail_write;
} ram_store_t;

static int32_t ram_read(void *ctx, uint8_t *b, uint32_t len)
{
    ram_store_t *r = ctx;
    const uint32_t n = r->len < len ? r->len : len;
    memcpy(b, r->buf, n);
    return (int32_t)n;
}

static int32_t ram_write(void *ctx, const uint8_t *b, uint32_t len)
{
    ram_store_t *r = ctx;
    if (r->fail_write || len > sizeof r->buf) {
        return -1;
    }
    memcpy(r->buf, b, len);
    r->len = len;
    return 0;
}

static mc_drive_t app;
static mc_app_can_t ac;
static mc_arith_t arith;   /* the arithmetic under test: every test runs for both */
static bool auto_bg;       /* run the main loop's work after every tick */

static void boot(const mc_store_t *st)
{
    hal_host_reset();
    (void)hal_init();
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, arith);
    assert_int_equal(mc_app_can_init(&ac, &app, &cfg, st), MC_OK);
    auto_bg = true;
}

static const float rad_per_count = 6.28318530717959f / 90000.0f;

/* The reference and the output of the last tick, in SI units. */
static float ref_rad(void)
{
    if (app.arith == MC_ARITH_FIXED) {
        return (float)((double)MC_DRIVE_KERNEL(&app)->q.tel.theta_ref_q16 / 65536.0 * (double)rad_per_count);
    }
    return MC_DRIVE_KERNEL(&app)->f.tel.theta_ref_rad;
}

static float u_v(void)
{
    if (app.arith == MC_ARITH_FIXED) {
        return (float)((double)MC_DRIVE_KERNEL(&app)->q.tel.u_q24 / 16777216.0);
    }
    return MC_DRIVE_KERNEL(&app)->f.tel.u_v;
}

/* The measured angle, velocity estimate and switching function of the
 * last tick, in SI units (the fixed path's Q formats converted in double). */
static float meas_rad(void)
{
    if (app.arith == MC_ARITH_FIXED) {
        return (float)((double)MC_DRIVE_KERNEL(&app)->q.tel.enc_counts * (double)rad_per_count);
    }
    return MC_DRIVE_KERNEL(&app)->f.tel.theta_meas_rad;
}

static float omega_rad_s(void)
{
    if (app.arith == MC_ARITH_FIXED) {
        return (float)((double)MC_DRIVE_KERNEL(&app)->q.tel.omega_est_q8 / 256.0 * (double)rad_per_count);
    }
    return MC_DRIVE_KERNEL(&app)->f.tel.omega_est_rad_s;
}

static float s_rad_s(void)
{
    if (app.arith == MC_ARITH_FIXED) {
        return (float)((double)MC_DRIVE_KERNEL(&app)->q.tel.s_q16 / 65536.0 * (double)rad_per_count);
    }
    return MC_DRIVE_KERNEL(&app)->f.tel.s_rad_s;
}

static int setup(void **s)
{
    arith = *(const mc_arith_t *)*s;
    return 0;
}

static void inject(const hal_can_frame_t *f)
{
    assert_true(hal_host_can_inject(f));
}

static void inject_empty(mc_can_msg_t m)
{
    hal_can_frame_t f;
    mc_can_enc_empty(&f, m, NODE);
    inject(&f);
}

/* Run n ticks, keep the last frame of message msg (if any) in *out;
 * returns how many such frames were sent. */
static int run_ticks(uint32_t n, mc_can_msg_t msg, hal_can_frame_t *out)
{
    int count = 0;
    for (uint32_t i = 0; i < n; ++i) {
        mc_app_can_tick(&ac);
        if (auto_bg) {
            mc_app_can_background(&ac); /* as the firmware's main loop after each tick */
        }
        hal_can_frame_t f;
        while (hal_host_can_take(&f)) {
            if (mc_can_id_msg(f.id) == (uint32_t)msg) {
                count++;
                if (out != NULL) {
                    *out = f;
                }
            }
        }
    }
    return count;
}

static mc_can_error_t expect_error(void)
{
    hal_can_frame_t f;
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ERROR, &f), 1);
    mc_can_error_t e;
    assert_int_equal(mc_can_dec_error(&f, &e), MC_CAN_ERR_NONE);
    return e;
}

static void expect_ack(mc_can_msg_t m)
{
    hal_can_frame_t f;
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, &f), 1);
    assert_int_equal(f.data[0], m);
}

static void set_param(mc_can_param_t id, float v)
{
    hal_can_frame_t f;
    const mc_can_param_val_t p = {(uint8_t)id, v};
    mc_can_enc_param(&f, MC_CAN_MSG_PARAM_SET, NODE, &p);
    inject(&f);
}

/* n ticks with an ideal plant: the encoder reads the last reference (no
 * plant here; a count that never moves while the drive pushes would be,
 * rightly, an encoder_stale fault). */
static void run_following(uint32_t n)
{
    for (uint32_t i = 0; i < n; ++i) {
        hal_host_set_encoder_counts((int32_t)lroundf(ref_rad() / rad_per_count));
        run_ticks(1, MC_CAN_MSG_ACK, NULL);
    }
}

static mc_can_heartbeat_t hb_decode(const hal_can_frame_t *f)
{
    mc_can_heartbeat_t h;
    assert_int_equal(mc_can_dec_heartbeat(f, &h), MC_CAN_ERR_NONE);
    return h;
}

static void test_no_traffic_matches_plain_tick(void **s)
{
    (void)s;
    uint16_t codes[300];
    /* Plain application. */
    hal_host_reset();
    (void)hal_init();
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, arith);
    assert_int_equal(mc_drive_init(&app, &cfg), MC_OK);
    assert_int_equal(mc_drive_start(&app), MC_OK);
    for (int k = 0; k < 300; ++k) {
        hal_host_set_encoder_counts(k * 7);
        mc_drive_tick(&app);
        codes[k] = hal_host_dac_code();
    }
    /* Same application inside the CAN service, started the same way. */
    boot(NULL);
    assert_int_equal(mc_drive_start(&app), MC_OK);
    for (int k = 0; k < 300; ++k) {
        hal_host_set_encoder_counts(k * 7);
        mc_app_can_tick(&ac);
        assert_int_equal(hal_host_dac_code(), codes[k]);
    }
    assert_int_not_equal(codes[299], MC_DAC_CODE_ZERO);
}

static void test_enable_move_disable(void **s)
{
    (void)s;
    boot(NULL);
    hal_can_frame_t hb;
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    assert_true(hal_host_amp_enabled());
    /* Enable holds: the configured 1 rad move does not start by itself. */
    run_ticks(50, MC_CAN_MSG_ACK, NULL);
    assert_true(fabsf(ref_rad()) < 1e-6f);

    hal_can_frame_t f;
    const mc_can_move_t m = {500000, 200u};
    mc_can_enc_move(&f, NODE, &m);
    inject(&f);
    expect_ack(MC_CAN_MSG_MOVE);
    run_following(99);
    assert_true(ref_rad() > 0.2f && ref_rad() < 0.3f); /* mid-move */
    run_following(150);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    assert_true(fabsf(ref_rad() - 0.5f) < 1e-6f);

    inject_empty(MC_CAN_MSG_DISABLE);
    assert_true(run_ticks(1, MC_CAN_MSG_HEARTBEAT, &hb) == 1); /* state change */
    assert_int_equal(hb_decode(&hb).state, MC_CAN_STATE_DISABLED);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
}

static void test_malformed_frames_change_nothing(void **s)
{
    (void)s;
    boot(NULL);
    hal_can_frame_t f;
    /* Wrong DLC on enable. */
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, NODE);
    f.dlc = 1;
    inject(&f);
    mc_can_error_t e = expect_error();
    assert_int_equal(e.code, MC_CAN_ERR_DLC);
    assert_int_equal(e.msg, MC_CAN_MSG_ENABLE);
    assert_int_equal(ac.state, MC_CAN_STATE_DISABLED);
    /* Unknown message. */
    f.id = mc_can_id((mc_can_msg_t)0x7E, NODE);
    f.dlc = 0;
    inject(&f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_UNKNOWN_MSG);
    /* Move while disabled. */
    const mc_can_move_t m = {100000, 100u};
    mc_can_enc_move(&f, NODE, &m);
    inject(&f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    /* Non-finite and out-of-range parameter values. */
    const mc_params_t before = ac.params;
    set_param(MC_CAN_P_RHO, NAN);
    assert_int_equal(expect_error().code, MC_CAN_ERR_NONFINITE);
    set_param(MC_CAN_P_RHO, INFINITY);
    assert_int_equal(expect_error().code, MC_CAN_ERR_NONFINITE);
    set_param(MC_CAN_P_LAMBDA, -1.0f);
    e = expect_error();
    assert_int_equal(e.code, MC_CAN_ERR_RANGE);
    assert_int_equal(e.param, MC_CAN_P_LAMBDA);
    set_param((mc_can_param_t)200, 1.0f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_UNKNOWN_PARAM);
    assert_memory_equal(&before, &ac.params, sizeof before);
    /* Not live-tunable while enabled. */
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    set_param(MC_CAN_P_VEL_TAU, 0.005f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_NOT_LIVE);
    set_param(MC_CAN_P_J_A, 1e-4f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_NOT_LIVE);
    assert_memory_equal(&before, &ac.params, sizeof before);
    /* Move target beyond the position limit. */
    const mc_can_move_t far = {200000000, 100u};
    mc_can_enc_move(&f, NODE, &far);
    inject(&f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_RANGE);
    assert_int_equal(ac.rx_errors, 10);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    /* Frames for another node: ignored, not counted, not answered. */
    mc_can_enc_empty(&f, MC_CAN_MSG_DISABLE, NODE + 1u);
    inject(&f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ERROR, NULL), 0);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, NULL), 0);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    /* A live parameter changes while enabled and is echoed. */
    set_param(MC_CAN_P_RHO, 2.4f);
    hal_can_frame_t pv;
    assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, &pv), 1);
    mc_can_param_val_t p;
    assert_int_equal(mc_can_dec_param(&pv, &p), MC_CAN_ERR_NONE);
    assert_true(p.value == 2.4f);
    /* Rebuilt by the main loop after that tick, taken at the next. */
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    if (arith == MC_ARITH_FIXED) {
        assert_int_equal(MC_DRIVE_KERNEL(&app)->q.smc.rho_q24, mcq_mv_to_q24(2400u));
    } else {
        assert_true(MC_DRIVE_KERNEL(&app)->f.smc.rho_v == 2.4f);
    }
}

/* Scale of a signal in the C message table (test_dbc.py proves it equal
 * to the DBC's). */
static float sig_scale(mc_can_msg_t msg, const char *name)
{
    for (uint32_t i = 0; i < mc_can_msg_table_len; ++i) {
        const mc_can_msg_desc_t *d = &mc_can_msg_table[i];
        if (d->msg != (uint32_t)msg) {
            continue;
        }
        for (uint32_t k = 0; k < d->n_signals; ++k) {
            if (strcmp(d->signals[k].name, name) == 0) {
                return d->signals[k].scale;
            }
        }
    }
    fail_msg("no signal %s", name);
    return 0.0f;
}

/* n ticks of a move whose encoder lags the reference by 10 % (a plant that
 * follows, imperfectly), the DAC code of each tick into codes. */
static void lagging_move(uint32_t n, uint16_t *codes)
{
    for (uint32_t i = 0; i < n; ++i) {
        hal_host_set_encoder_counts(
            (int32_t)lroundf(0.9f * ref_rad() / rad_per_count));
        run_ticks(1, MC_CAN_MSG_ACK, NULL);
        if (codes != NULL) {
            codes[i] = hal_host_dac_code();
        }
    }
}

static void enable_and_move(void)
{
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    hal_can_frame_t f;
    const mc_can_move_t m = {500000, 200u};
    mc_can_enc_move(&f, NODE, &m);
    inject(&f);
    expect_ack(MC_CAN_MSG_MOVE);
}

/* Telemetry carries the tick's values at the DBC scales: checked at
 * unsaturated, non-zero values of every signal (a x10 scale error would
 * pass a test at saturation only). */
static void test_telemetry_values_at_dbc_scale(void **s)
{
    (void)s;
    boot(NULL);
    set_param(MC_CAN_P_TEL_RATE, 1000.0f);
    run_ticks(1, MC_CAN_MSG_PARAM_VALUE, NULL);
    enable_and_move();
    lagging_move(60, NULL);
    for (int k = 0; k < 40; ++k) {
        hal_host_set_encoder_counts(
            (int32_t)lroundf(0.9f * ref_rad() / rad_per_count));
        mc_app_can_tick(&ac);
        hal_can_frame_t f;
        int seen = 0;
        while (hal_host_can_take(&f)) {
            const uint32_t msg = mc_can_id_msg(f.id);
            mc_can_tel_t t;
            if (msg != MC_CAN_MSG_TEL_REF && msg != MC_CAN_MSG_TEL_MEAS &&
                msg != MC_CAN_MSG_TEL_EST) {
                continue;
            }
            assert_int_equal(mc_can_dec_tel(&f, &t), MC_CAN_ERR_NONE);
            seen++;
            if (msg == MC_CAN_MSG_TEL_REF) {
                const float th = (float)t.theta_ref_urad * sig_scale(MC_CAN_MSG_TEL_REF, "theta_ref");
                const float u = (float)t.u_mv * sig_scale(MC_CAN_MSG_TEL_REF, "u");
                assert_true(ref_rad() > 0.01f);
                assert_float_equal(th, ref_rad(), 1.0e-6f);
                assert_true(fabsf(u_v()) > 0.01f && fabsf(u_v()) < 30.0f);
                assert_float_equal(u, u_v(), 0.6e-3f);
            } else if (msg == MC_CAN_MSG_TEL_MEAS) {
                const float th = (float)t.theta_urad * sig_scale(MC_CAN_MSG_TEL_MEAS, "theta");
                assert_true(meas_rad() > 0.01f);
                assert_float_equal(th, meas_rad(), 1.0e-6f);
            } else {
                const float w = (float)t.omega_e4 * sig_scale(MC_CAN_MSG_TEL_EST, "omega");
                const float sv = (float)t.s_e4 * sig_scale(MC_CAN_MSG_TEL_EST, "s");
                assert_true(fabsf(omega_rad_s()) > 0.01f &&
                            fabsf(omega_rad_s()) < 800.0f);
                assert_true(fabsf(s_rad_s()) > 0.01f && fabsf(s_rad_s()) < 800.0f);
                assert_float_equal(w, omega_rad_s(), 0.6e-4f);
                assert_float_equal(sv, s_rad_s(), 0.6e-4f);
            }
        }
        assert_int_equal(seen, 3);
    }
}

/* Every control parameter set over CAN (PARAM_SET, while disabled)
 * reaches the law: the same lagging move gives other DAC codes than with
 * the default. host_sim run --param checks the direction of each effect
 * on both arithmetics (tests/sil/param_effect.py). */
static void test_param_set_changes_output(void **s)
{
    (void)s;
    static const struct {
        mc_can_param_t id;
        float value;
    } cases[] = {
        /* Each in range, valid with the defaults (mc_config_check_combination)
         * and able to follow the move (mc_config_check_move). */
        {MC_CAN_P_J_A, 2.0f * 6.87e-5f}, {MC_CAN_P_LAMBDA, 10.0f}, {MC_CAN_P_RHO, 1.5f},
        {MC_CAN_P_GAMMA, 0.06f},         {MC_CAN_P_VEL_TAU, 0.02f},
    };
    uint16_t ref[150];
    uint16_t got[150];
    boot(NULL);
    enable_and_move();
    lagging_move(150, ref);
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; ++c) {
        boot(NULL);
        set_param(cases[c].id, cases[c].value);
        hal_can_frame_t pv;
        assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, &pv), 1);
        enable_and_move();
        lagging_move(150, got);
        int differ = 0;
        for (int k = 0; k < 150; ++k) {
            differ += got[k] != ref[k];
        }
        if (differ < 50) {
            fail_msg("parameter %u = %g: only %d of 150 DAC codes differ from the default",
                     (unsigned)cases[c].id, (double)cases[c].value, differ);
        }
    }
    /* u_limit: a move is accepted only if the plant's peak voltage fits
     * under it (mc_config_check_move), so the clamp is set live, at its
     * lowest (u_limit >= rho = 2.5 V), once the move runs: it reaches the
     * kernel and holds on the DAC (2.5 V = 8192 LSB). */
    boot(NULL);
    enable_and_move();
    set_param(MC_CAN_P_U_LIMIT, 2.5f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, NULL), 1);
    lagging_move(150, got);
    if (arith == MC_ARITH_FIXED) {
        assert_int_equal(MC_DRIVE_KERNEL(&app)->q.u_limit_q24, mcq_mv_to_q24(2500u));
    } else {
        assert_true(MC_DRIVE_KERNEL(&app)->f.u_limit_v == 2.5f);
    }
    for (int k = 0; k < 150; ++k) {
        assert_true(abs((int)got[k] - (int)MC_DAC_CODE_ZERO) <= 8192);
    }
}

/* node_id: the drive answers at its new node only; pos_limit bounds the
 * move target (the CAN-service parameters; tel_rate and cmd_timeout have
 * their own tests above). */
static void test_node_id_and_pos_limit(void **s)
{
    (void)s;
    boot(NULL);
    set_param(MC_CAN_P_NODE_ID, 5.0f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, NULL), 1);
    hal_can_frame_t f;
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, NODE);
    inject(&f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, NULL), 0);
    assert_int_equal(ac.state, MC_CAN_STATE_DISABLED);
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, 5u);
    inject(&f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, &f), 1);
    assert_int_equal(mc_can_id_node(f.id), 5u);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);

    boot(NULL);
    set_param(MC_CAN_P_POS_LIMIT, 0.3f);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, NULL), 1);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    const mc_can_move_t far = {310000, 100u};
    mc_can_enc_move(&f, NODE, &far);
    inject(&f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_RANGE);
    const mc_can_move_t near = {290000, 100u};
    mc_can_enc_move(&f, NODE, &near);
    inject(&f);
    expect_ack(MC_CAN_MSG_MOVE);
}

static void test_command_timeout_ramps_and_faults(void **s)
{
    (void)s;
    boot(NULL);
    set_param(MC_CAN_P_CMD_TIMEOUT, 50.0f);
    inject_empty(MC_CAN_MSG_ENABLE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    /* Host heartbeats keep it alive. */
    for (int i = 0; i < 20; ++i) {
        inject_empty(MC_CAN_MSG_HOST_HB);
        run_ticks(40, MC_CAN_MSG_ACK, NULL);
    }
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    /* Put a large output on the DAC: the encoder says we are far behind.
     * There is no plant here, so the count is teleported; the supervisor
     * would rightly call that an encoder jump and over-speed, which is not
     * this test (tests/fault covers them). */
    mc_sup_limits_t lim = app.lim;
    lim.jump_counts = 30000;
    lim.overspeed_urad_s = 2000000000;
    assert_int_equal(mc_drive_set_limits(&app, &lim), MC_OK);
    /* In 2000-count steps: the fixed path's Q8 velocity saturates (an
     * over-speed by design) at one 20000-count step. */
    for (int32_t c = -2000; c >= -20000; c -= 2000) {
        hal_host_set_encoder_counts(c);
        run_ticks(1, MC_CAN_MSG_ACK, NULL);
    }
    assert_true(u_v() > 5.0f);
    hal_can_frame_t hb;
    memset(&hb, 0, sizeof hb);
    run_ticks(40, MC_CAN_MSG_HEARTBEAT, &hb);
    assert_int_equal(ac.state, MC_CAN_STATE_RAMPING);
    assert_true(hal_host_amp_enabled());
    /* The ramp is monotone toward 0 and ends with the amplifier off. */
    float prev = u_v();
    int ticks = 0;
    while (ac.state == MC_CAN_STATE_RAMPING && ticks < 200) {
        run_ticks(1, MC_CAN_MSG_HEARTBEAT, &hb);
        assert_true(u_v() <= prev);
        prev = u_v();
        ticks++;
    }
    assert_true(ticks > 10 && ticks <= 101);
    assert_int_equal(ac.state, MC_CAN_STATE_FAULT);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    assert_int_equal(hb_decode(&hb).state, MC_CAN_STATE_FAULT);
    assert_int_equal(hb_decode(&hb).faults, MC_FAULT_CMD_TIMEOUT); /* and nothing else */
    /* Enable refused until the fault is cleared. */
    inject_empty(MC_CAN_MSG_ENABLE);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    inject_empty(MC_CAN_MSG_CLEAR_FAULT);
    expect_ack(MC_CAN_MSG_CLEAR_FAULT);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
}

/* A person types commands seconds apart: single commands do not arm the
 * timeout. A host that streams (HOST_HB or SETPOINT) arms it until the
 * drive next stops; then silence faults as before. */
static void test_command_timeout_arms_on_streaming(void **s)
{
    (void)s;
    boot(NULL);
    set_param(MC_CAN_P_CMD_TIMEOUT, 50.0f);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    run_following(3000); /* 3 s of silence after a typed enable */
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    hal_can_frame_t f;
    const mc_can_move_t mv = {500000, 500u};
    mc_can_enc_move(&f, NODE, &mv);
    inject(&f);
    expect_ack(MC_CAN_MSG_MOVE);
    run_following(2000); /* a typed move is no stream either */
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    assert_int_equal(ac.faults, 0);
    /* One heartbeat arms it: 50 silent ticks later the timeout fires. */
    inject_empty(MC_CAN_MSG_HOST_HB);
    run_following(49);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    run_following(2);
    assert_int_not_equal(ac.state, MC_CAN_STATE_ENABLED); /* ramping or already off */
    assert_int_equal(ac.faults, MC_FAULT_CMD_TIMEOUT);
    run_following(200);
    assert_int_equal(ac.state, MC_CAN_STATE_FAULT);
    /* A stop disarms it: after clear and enable, silence is fine again. */
    inject_empty(MC_CAN_MSG_CLEAR_FAULT);
    expect_ack(MC_CAN_MSG_CLEAR_FAULT);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    run_following(1000);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    /* A stream that stopped while disabled disarms after cmd_timeout; a
     * setpoint stream arms it as a heartbeat does. */
    inject_empty(MC_CAN_MSG_HOST_HB);
    run_following(10);
    inject_empty(MC_CAN_MSG_DISABLE);
    expect_ack(MC_CAN_MSG_DISABLE);
    run_following(60);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    run_following(1000);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    const mc_can_setpoint_t sp = {(int32_t)lroundf(ref_rad() * 1.0e6f)};
    mc_can_enc_setpoint(&f, NODE, &sp);
    inject(&f);
    run_following(50);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    run_following(2);
    assert_int_equal(ac.faults, MC_FAULT_CMD_TIMEOUT);
    /* A streaming host's heartbeats from before its ENABLE arm it: such a
     * host that dies right after the enable still stops the motor. */
    run_following(300);
    inject_empty(MC_CAN_MSG_CLEAR_FAULT);
    expect_ack(MC_CAN_MSG_CLEAR_FAULT);
    run_following(60);
    inject_empty(MC_CAN_MSG_HOST_HB);
    run_following(20);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    run_following(60);
    assert_int_equal(ac.faults, MC_FAULT_CMD_TIMEOUT);
}

static void test_heartbeat_and_telemetry_rates(void **s)
{
    (void)s;
    boot(NULL);
    /* At least every 100 ms, also with nothing changing. */
    assert_int_equal(run_ticks(1000, MC_CAN_MSG_HEARTBEAT, NULL), 10);
    assert_int_equal(run_ticks(100, MC_CAN_MSG_TEL_REF, NULL), 0);
    set_param(MC_CAN_P_TEL_RATE, 1000.0f);
    run_ticks(1, MC_CAN_MSG_TEL_REF, NULL);
    assert_int_equal(run_ticks(100, MC_CAN_MSG_TEL_EST, NULL), 100);
    set_param(MC_CAN_P_TEL_RATE, 250.0f);
    run_ticks(1, MC_CAN_MSG_TEL_REF, NULL);
    assert_int_equal(run_ticks(100, MC_CAN_MSG_TEL_MEAS, NULL), 25);
    /* The lower bound of the range, 1 Hz: one frame set per 1000 ticks
     * (the count carried over from 250 Hz is < 4 ticks, so 2500 ticks
     * hold exactly two), not "off". */
    set_param(MC_CAN_P_TEL_RATE, 1.0f);
    run_ticks(1, MC_CAN_MSG_TEL_REF, NULL);
    assert_int_equal(run_ticks(2500, MC_CAN_MSG_TEL_REF, NULL), 2);
    /* And from one frame to the next, exactly 1000 ticks. */
    int wait = 0;
    while (run_ticks(1, MC_CAN_MSG_TEL_REF, NULL) == 0 && wait < 2000) {
        wait++;
    }
    assert_true(wait < 1000);
    int gap = 1;
    while (run_ticks(1, MC_CAN_MSG_TEL_REF, NULL) == 0 && gap < 2000) {
        gap++;
    }
    assert_int_equal(gap, 1000);
}

static void test_save_and_load(void **s)
{
    (void)s;
    ram_store_t ram = {.len = 0};
    const mc_store_t st = {ram_read, ram_write, &ram};
    boot(&st);
    auto_bg = false; /* the main loop runs where the test says */
    assert_int_equal(ac.param_src, MC_CAN_PSRC_EMPTY);
    set_param(MC_CAN_P_LAMBDA, 40.0f);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    inject_empty(MC_CAN_MSG_SAVE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    /* While the save is pending: no second SAVE, no PARAM_SET, no ENABLE. */
    inject_empty(MC_CAN_MSG_SAVE);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    set_param(MC_CAN_P_LAMBDA, 41.0f);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    inject_empty(MC_CAN_MSG_ENABLE);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    assert_int_equal(ram.len, 0u);
    mc_app_can_background(&ac);
    hal_can_frame_t f;
    assert_false(hal_host_can_take(&f)); /* the main loop never sends */
    assert_int_equal(ram.len, MC_PARAMS_RECORD_BYTES);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, &f), 1); /* the next tick answers */
    assert_int_equal(f.data[0], MC_CAN_MSG_SAVE);

    boot(&st);
    assert_int_equal(ac.param_src, MC_CAN_PSRC_STORED);
    assert_true(ac.params.v[MC_CAN_P_LAMBDA] == 40.0f);
    if (arith == MC_ARITH_FIXED) {
        assert_int_equal(ac.cfg.q.lambda_mrad_s, 40000u);
    } else {
        assert_true(ac.cfg.f.lambda_rad_s == 40.0f);
    }

    ram.buf[10] ^= 0x40u;
    boot(&st);
    auto_bg = false;
    assert_int_equal(ac.param_src, MC_CAN_PSRC_CORRUPT);
    assert_true(ac.params.v[MC_CAN_P_LAMBDA] == 30.0f);
    hal_can_frame_t hb;
    run_ticks(1, MC_CAN_MSG_HEARTBEAT, &hb);
    assert_int_equal(hb_decode(&hb).param_src, MC_CAN_PSRC_CORRUPT);
    /* A corrupt record is a latched fault: defaults are in use, the host
     * must acknowledge (clear) before the drive enables. */
    assert_int_equal(hb_decode(&hb).state, MC_CAN_STATE_FAULT);
    assert_int_equal(hb_decode(&hb).faults, MC_FAULT_PARAM);
    inject_empty(MC_CAN_MSG_ENABLE);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
    inject_empty(MC_CAN_MSG_CLEAR_FAULT);
    expect_ack(MC_CAN_MSG_CLEAR_FAULT);
    assert_int_equal(ac.state, MC_CAN_STATE_DISABLED);

    ram.fail_write = 1;
    inject_empty(MC_CAN_MSG_SAVE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    mc_app_can_background(&ac);
    assert_false(hal_host_can_take(&f));
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ERROR, &f), 1);
    assert_int_equal(f.data[0], MC_CAN_ERR_STORAGE);

    /* Saving while enabled is refused (flash writes stall the tick). */
    inject_empty(MC_CAN_MSG_ENABLE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    inject_empty(MC_CAN_MSG_SAVE);
    assert_int_equal(expect_error().code, MC_CAN_ERR_STATE);
}

static void test_rx_bounded_per_tick(void **s)
{
    (void)s;
    boot(NULL);
    for (int i = 0; i < 40; ++i) {
        inject_empty(MC_CAN_MSG_HOST_HB);
    }
    mc_app_can_tick(&ac);
    assert_int_equal(ac.rx_ok, MC_APP_CAN_RX_PER_TICK);
}

static void inject_dac_test(int16_t mv)
{
    hal_can_frame_t f;
    mc_can_enc_dac_test(&f, NODE, mv);
    inject(&f);
}

/* Bring-up DAC test: disabled only; the code is held over ticks (which
 * write 0 V while disabled) until 0 V, ENABLE or DISABLE. */
static void test_dac_test_only_while_disabled(void **s)
{
    (void)s;
    boot(NULL);
    inject_dac_test(2500);
    expect_ack(MC_CAN_MSG_DAC_TEST);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), mc_out_dac_code(2.5f));
    run_ticks(50, MC_CAN_MSG_ACK, NULL);
    assert_int_equal(hal_host_dac_code(), mc_out_dac_code(2.5f));
    inject_dac_test(-10000);
    expect_ack(MC_CAN_MSG_DAC_TEST);
    assert_int_equal(hal_host_dac_code(), 0x0000u); /* -10 V */
    inject_dac_test(10000);
    expect_ack(MC_CAN_MSG_DAC_TEST);
    assert_int_equal(hal_host_dac_code(), 0xFFFFu); /* +10 V saturates to full scale */
    inject_dac_test(10001);
    mc_can_error_t e = expect_error();
    assert_int_equal(e.code, MC_CAN_ERR_RANGE);
    hal_can_frame_t bad;
    mc_can_enc_dac_test(&bad, NODE, 0);
    bad.dlc = 1u;
    inject(&bad);
    e = expect_error();
    assert_int_equal(e.code, MC_CAN_ERR_DLC);
    inject_dac_test(0);
    expect_ack(MC_CAN_MSG_DAC_TEST);
    run_ticks(2, MC_CAN_MSG_ACK, NULL);
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    /* Held code, then ENABLE: the test ends, the drive owns the DAC. */
    inject_dac_test(5000);
    expect_ack(MC_CAN_MSG_DAC_TEST);
    inject_empty(MC_CAN_MSG_ENABLE);
    expect_ack(MC_CAN_MSG_ENABLE);
    assert_true(hal_host_amp_enabled());
    inject_dac_test(1000);
    e = expect_error();
    assert_int_equal(e.code, MC_CAN_ERR_STATE);
    assert_true(hal_host_dac_code() != mc_out_dac_code(1.0f));
    inject_empty(MC_CAN_MSG_DISABLE);
    expect_ack(MC_CAN_MSG_DISABLE);
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
}

/* PARAM_SET then ENABLE in one tick: the enable waits for the rebuild
 * and starts the drive on the new parameters; nothing is built in the
 * tick. */
static void test_enable_waits_for_rebuild(void **s)
{
    (void)s;
    boot(NULL);
    auto_bg = false;
    set_param(MC_CAN_P_VEL_TAU, 0.005f);
    inject_empty(MC_CAN_MSG_ENABLE);
    assert_int_equal(run_ticks(1, MC_CAN_MSG_PARAM_VALUE, NULL), 1);
    assert_int_equal(ac.state, MC_CAN_STATE_DISABLED); /* held */
    assert_int_equal(run_ticks(3, MC_CAN_MSG_ACK, NULL), 0);
    mc_kernel_t *const old = MC_DRIVE_KERNEL(&app);
    mc_app_can_background(&ac);
    assert_ptr_equal(MC_DRIVE_KERNEL(&app), old); /* prepared, not taken */
    assert_int_equal(run_ticks(1, MC_CAN_MSG_ACK, NULL), 1);
    assert_ptr_not_equal(MC_DRIVE_KERNEL(&app), old);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    /* 5 ms low-pass: alpha = T / (tau + T) */
    if (arith == MC_ARITH_FLOAT) {
        assert_float_equal(MC_DRIVE_KERNEL(&app)->f.vel.alpha, 1.0f / 6.0f, 1e-6f);
    }
    /* DISABLE while an enable is held cancels it. */
    inject_empty(MC_CAN_MSG_DISABLE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    set_param(MC_CAN_P_VEL_TAU, 0.002f);
    inject_empty(MC_CAN_MSG_ENABLE);
    inject_empty(MC_CAN_MSG_DISABLE);
    run_ticks(1, MC_CAN_MSG_ACK, NULL);
    mc_app_can_background(&ac);
    assert_int_equal(run_ticks(2, MC_CAN_MSG_ACK, NULL), 0);
    assert_int_equal(ac.state, MC_CAN_STATE_DISABLED);
}

/* Telemetry in the frames' units from either arithmetic. */
static void test_telemetry_units(void **s)
{
    (void)s;
    boot(NULL);
    set_param(MC_CAN_P_TEL_RATE, 1000.0f);
    hal_can_frame_t f;
    mc_can_setpoint_t sp = {250000};
    inject_empty(MC_CAN_MSG_ENABLE);
    run_ticks(2, MC_CAN_MSG_ACK, NULL);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    mc_can_enc_setpoint(&f, NODE, &sp);
    inject(&f);
    hal_host_set_encoder_counts(3581); /* 0.25 rad = 3580.99 counts */
    hal_can_frame_t ref;
    hal_can_frame_t meas;
    run_ticks(3, MC_CAN_MSG_TEL_MEAS, &meas);
    run_ticks(1, MC_CAN_MSG_TEL_REF, &ref);
    mc_can_tel_t t;
    memset(&t, 0, sizeof t);
    assert_int_equal(mc_can_dec_tel(&ref, &t), MC_CAN_ERR_NONE);
    assert_int_equal(mc_can_dec_tel(&meas, &t), MC_CAN_ERR_NONE);
    assert_true(t.theta_ref_urad >= 249999 && t.theta_ref_urad <= 250001);
    const int32_t want = (int32_t)lround(3581.0 * 6283185.307179586 / 90000.0);
    assert_true(t.theta_urad >= want - 1 && t.theta_urad <= want + 1);
}

int main(void)
{
    static const mc_arith_t both[2] = {MC_ARITH_FLOAT, MC_ARITH_FIXED};
    int fails = 0;
    for (int a = 0; a < 2; ++a) {
        const struct CMUnitTest tests[] = {
            cmocka_unit_test_prestate_setup_teardown(test_no_traffic_matches_plain_tick, setup,
                                                     NULL, (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_enable_move_disable, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_malformed_frames_change_nothing, setup,
                                                     NULL, (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_command_timeout_ramps_and_faults, setup,
                                                     NULL, (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_command_timeout_arms_on_streaming, setup,
                                                     NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_dac_test_only_while_disabled, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_heartbeat_and_telemetry_rates, setup,
                                                     NULL, (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_save_and_load, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_rx_bounded_per_tick, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_enable_waits_for_rebuild, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_telemetry_units, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_telemetry_values_at_dbc_scale, setup,
                                                     NULL, (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_param_set_changes_output, setup, NULL,
                                                     (void *)&both[a]),
            cmocka_unit_test_prestate_setup_teardown(test_node_id_and_pos_limit, setup, NULL,
                                                     (void *)&both[a]),
        };
        fails += cmocka_run_group_tests_name(a == 0 ? "mc_app_can float" : "mc_app_can fixed",
                                             tests, NULL, NULL);
    }
    return fails;
}
