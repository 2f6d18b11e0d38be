/* The application's CAN service on the host HAL port: commands, rejection
 * of malformed frames, command timeout, telemetry, heartbeat, persistence. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_app_can.h"
#include "mc_out.h"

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

static mc_app_t app;
static mc_app_can_t ac;

static void boot(const mc_store_t *st)
{
    hal_host_reset();
    (void)hal_init();
    mc_config_t cfg;
    mc_config_default(&cfg);
    assert_int_equal(mc_app_can_init(&ac, &app, &cfg, st), MC_OK);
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
        hal_host_set_encoder_counts((int32_t)lroundf(app.tel.theta_ref_rad / app.rad_per_count));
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
    mc_config_t cfg;
    mc_config_default(&cfg);
    assert_int_equal(mc_app_init(&app, &cfg), MC_OK);
    assert_int_equal(mc_app_start(&app), MC_OK);
    for (int k = 0; k < 300; ++k) {
        hal_host_set_encoder_counts(k * 7);
        mc_app_tick(&app);
        codes[k] = hal_host_dac_code();
    }
    /* Same application inside the CAN service, started the same way. */
    boot(NULL);
    assert_int_equal(mc_app_start(&app), MC_OK);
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
    assert_true(fabsf(app.tel.theta_ref_rad) < 1e-6f);

    hal_can_frame_t f;
    const mc_can_move_t m = {500000, 200u};
    mc_can_enc_move(&f, NODE, &m);
    inject(&f);
    expect_ack(MC_CAN_MSG_MOVE);
    run_following(99);
    assert_true(app.tel.theta_ref_rad > 0.2f && app.tel.theta_ref_rad < 0.3f); /* mid-move */
    run_following(150);
    assert_int_equal(ac.state, MC_CAN_STATE_ENABLED);
    assert_true(fabsf(app.tel.theta_ref_rad - 0.5f) < 1e-6f);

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
    assert_true(app.smc.rho_v == 2.4f);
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
    mc_sup_limits_t lim = app.sup.lim;
    lim.jump_counts = 30000;
    lim.overspeed_rad_s = 1.0e5f;
    assert_int_equal(mc_app_set_sup_limits(&app, &lim), MC_OK);
    hal_host_set_encoder_counts(-20000);
    run_ticks(10, MC_CAN_MSG_ACK, NULL);
    assert_true(app.tel.u_v > 5.0f);
    hal_can_frame_t hb;
    memset(&hb, 0, sizeof hb);
    run_ticks(40, MC_CAN_MSG_HEARTBEAT, &hb);
    assert_int_equal(ac.state, MC_CAN_STATE_RAMPING);
    assert_true(hal_host_amp_enabled());
    /* The ramp is monotone toward 0 and ends with the amplifier off. */
    float prev = app.tel.u_v;
    int ticks = 0;
    while (ac.state == MC_CAN_STATE_RAMPING && ticks < 200) {
        run_ticks(1, MC_CAN_MSG_HEARTBEAT, &hb);
        assert_true(app.tel.u_v <= prev);
        prev = app.tel.u_v;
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
    const mc_can_setpoint_t sp = {(int32_t)lroundf(app.tel.theta_ref_rad * 1.0e6f)};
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
}

static void test_save_and_load(void **s)
{
    (void)s;
    ram_store_t ram = {.len = 0};
    const mc_store_t st = {ram_read, ram_write, &ram};
    boot(&st);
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
    assert_true(app.cfg.lambda_rad_s == 40.0f);

    ram.buf[10] ^= 0x40u;
    boot(&st);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_traffic_matches_plain_tick),
        cmocka_unit_test(test_enable_move_disable),
        cmocka_unit_test(test_malformed_frames_change_nothing),
        cmocka_unit_test(test_command_timeout_ramps_and_faults),
        cmocka_unit_test(test_command_timeout_arms_on_streaming),
        cmocka_unit_test(test_heartbeat_and_telemetry_rates),
        cmocka_unit_test(test_save_and_load),
        cmocka_unit_test(test_rx_bounded_per_tick),
        cmocka_unit_test(test_dac_test_only_while_disabled),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
