/* SPDX-License-Identifier: MIT */
/*
 * Abuse cases of the receive path, the parameters and the stores
 * (issue 16): floods at the bus's full rate and beyond, other nodes'
 * traffic, the broadcast disable, parameter extremes, damaged stores.
 * Judged in simulated ticks only.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "abuse_loop.h"
#include "hal_host.h"

static abuse_loop_t L;

static uint64_t rng = 88172645463325252ULL;
static uint32_t rnd(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* A frame of another node: any message code, node 2..15 or an id no node
 * owns, any DLC, random payload. */
static void foreign_frame(hal_can_frame_t *f)
{
    memset(f, 0, sizeof *f);
    const uint32_t node = 2u + (rnd() % 14u);
    f->id = ((rnd() % 0x7Fu) << 4) | node;
    if (f->id == 0x010u) {
        f->id = 0x012u; /* never the broadcast disable */
    }
    f->dlc = (uint8_t)(rnd() % 9u);
    for (uint32_t i = 0; i < 8u; ++i) {
        f->data[i] = (uint8_t)rnd();
    }
}

/* 10 foreign frames per 1 ms tick (above the 8-9 k frames/s of 8-byte
 * frames a 1 Mbit/s bus carries) plus the host's own traffic: a heartbeat
 * every tick, a param_get every 7, enable/disable every 50. Not one own
 * command may be lost, and the counters must say what happened. */
static void test_foreign_flood_loses_no_own_command(void **s)
{
    (void)s;
    abuse_loop_boot(&L, NULL);
    uint32_t sent_get = 0, sent_en = 0, sent_dis = 0, foreign = 0, own = 0;
    for (uint32_t k = 0; k < 5000u; ++k) {
        for (uint32_t i = 0; i < 10u; ++i) {
            hal_can_frame_t f;
            foreign_frame(&f);
            assert_true(abuse_loop_inject(&L, &f));
            foreign++;
            if (i == 4u) { /* own frames land in the middle of the flood */
                abuse_loop_cmd(&L, MC_CAN_MSG_HOST_HB);
                own++;
                if ((k % 7u) == 0u) {
                    hal_can_frame_t g;
                    mc_can_enc_param_get(&g, L.node, (uint8_t)MC_CAN_P_LAMBDA);
                    assert_true(abuse_loop_inject(&L, &g));
                    sent_get++;
                    own++;
                }
                if ((k % 50u) == 10u) {
                    abuse_loop_cmd(&L, ((k / 50u) % 2u) == 0u ? MC_CAN_MSG_ENABLE
                                                              : MC_CAN_MSG_DISABLE);
                    if (((k / 50u) % 2u) == 0u) {
                        sent_en++;
                    } else {
                        sent_dis++;
                    }
                    own++;
                }
            }
        }
        abuse_loop_tick(&L);
    }
    abuse_loop_tick(&L);
    assert_int_equal(L.param_values, sent_get);
    assert_int_equal(L.acks[MC_CAN_MSG_ENABLE], sent_en);
    assert_int_equal(L.acks[MC_CAN_MSG_DISABLE], sent_dis);
    assert_int_equal(L.ac.rx_ok, (uint16_t)own);
    assert_int_equal(L.ac.rx_errors, 0);
    assert_int_equal(hal_can_rx_dropped(), 0u);
    /* The host port has no hardware filter: the service saw and counted
     * every foreign frame, and the bus_status frame reports it. */
    assert_int_equal(L.ac.rx_foreign, (uint16_t)foreign);
    assert_true(L.bus_status > 0u);
    assert_int_equal(L.last_bus.rx_dropped, 0);
    assert_true(L.last_bus.rx_peak >= 11u);
    assert_int_equal(L.last_bus.rx_backlog, 0);
}

/* An own setpoint stream filling the queue: a disable behind 30 setpoints
 * still acts in that tick. */
static void test_own_stream_does_not_delay_disable(void **s)
{
    (void)s;
    abuse_loop_boot(&L, NULL);
    abuse_loop_cmd(&L, MC_CAN_MSG_ENABLE);
    abuse_loop_tick(&L);
    assert_int_equal(L.ac.state, MC_CAN_STATE_ENABLED);
    for (uint32_t i = 0; i < 30u; ++i) {
        hal_can_frame_t f;
        const mc_can_setpoint_t sp = {(int32_t)(i * 10u)};
        mc_can_enc_setpoint(&f, L.node, &sp);
        assert_true(abuse_loop_inject(&L, &f));
    }
    abuse_loop_cmd(&L, MC_CAN_MSG_DISABLE);
    abuse_loop_tick(&L);
    assert_int_equal(L.ac.state, MC_CAN_STATE_DISABLED);
    assert_int_equal(L.acks[MC_CAN_MSG_DISABLE], 1u);
    assert_false(hal_host_amp_enabled());
}

/* disable to node 0 stops every drive; no other message is taken from 0. */
static void test_broadcast_disable(void **s)
{
    (void)s;
    abuse_loop_boot(&L, NULL);
    abuse_loop_cmd(&L, MC_CAN_MSG_ENABLE);
    abuse_loop_tick(&L);
    hal_can_frame_t f;
    mc_can_enc_empty(&f, MC_CAN_MSG_ENABLE, MC_CAN_NODE_BROADCAST);
    assert_true(abuse_loop_inject(&L, &f)); /* foreign: ignored */
    mc_can_enc_empty(&f, MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST);
    assert_int_equal(f.id, 0x010u);
    assert_true(abuse_loop_inject(&L, &f));
    abuse_loop_tick(&L);
    assert_int_equal(L.ac.state, MC_CAN_STATE_DISABLED);
    assert_int_equal(L.acks[MC_CAN_MSG_DISABLE], 1u);
    assert_int_equal(L.ac.rx_foreign, 1);
    assert_true(mc_can_rx_for_node(3u, 0x010u));
    assert_false(mc_can_rx_for_node(3u, 0x060u));
    assert_false(mc_can_rx_for_node(3u, 0x064u));
    assert_true(mc_can_rx_for_node(3u, 0x063u));
    assert_false(mc_can_rx_for_node(3u, 0x800u | 0x013u));
}

static uint32_t set_and_reply(uint32_t id, float v)
{
    const uint32_t pv = L.param_values;
    abuse_loop_param(&L, id, v);
    abuse_loop_tick(&L);
    return L.param_values - pv;
}

/* The extremes the issue found, each refused up front with the limit. */
static void test_parameter_extremes_refused(void **s)
{
    (void)s;
    abuse_loop_boot(&L, NULL);
    const float lam = L.ac.params.v[MC_CAN_P_LAMBDA];
    assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, 1000.0f), 0u);
    assert_int_equal(L.last_error.code, MC_CAN_ERR_RANGE);
    assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, 2000.0f), 0u);
    assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, INFINITY), 0u);
    assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, NAN), 0u);
    assert_int_equal(L.last_error.code, MC_CAN_ERR_NONFINITE);
    assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 0.5f), 0u);
    assert_int_equal(L.last_error.code, MC_CAN_ERR_RANGE);
    assert_int_equal(L.last_error.param, MC_CAN_P_U_LIMIT);
    /* In range alone, refused together: u_limit below rho. */
    assert_int_equal(set_and_reply(MC_CAN_P_RHO, 2.0f), 1u);
    assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 1.9f), 0u);
    assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 2.0f), 1u);
    /* lambda 200: in range, but the hold band would be under a count. */
    assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, 200.0f), 0u);
    assert_true(L.ac.params.v[MC_CAN_P_LAMBDA] == lam);
    mc_config_t c = L.ac.cfg.f;
    c.lambda_rad_s = 200.0f;
    assert_int_equal(mc_config_combination_rule(&c, 1.5f), MC_CFG_COMBO_HOLD_HUNTS);
    /* The default set passes every rule. */
    mc_config_t d;
    mc_config_default(&d);
    assert_int_equal(mc_config_check_combination(&d, 1.5f), MC_OK);
}

/* pos_limit moves the supervisor's position fault with it. */
static void test_pos_limit_sets_supervisor(void **s)
{
    (void)s;
    abuse_loop_boot(&L, NULL);
    const mc_pipe_t *k = &MC_DRIVE_KERNEL(&L.drive)->f;
    assert_int_equal(L.drive.lim.pos_max_urad, 102000000);
    assert_true(fabsf(k->chk.pos_max_rad - 102.0f) < 1e-3f);
    assert_int_equal(set_and_reply(MC_CAN_P_POS_LIMIT, 2000.0f), 1u);
    abuse_loop_tick(&L); /* the rebuilt kernel goes in at this tick */
    k = &MC_DRIVE_KERNEL(&L.drive)->f;
    assert_true(fabsf(k->chk.pos_max_rad - 2002.0f) < 1e-3f);
    assert_true(fabsf(k->chk.pos_min_rad + 2002.0f) < 1e-3f);
    /* The shaft at 100.7 rad (the setpoint): no position fault. The
     * jump there is an encoder_jump (the checks run while disabled): clear it. */
    L.plant.theta_rad = 100.7;
    L.plant.theta_motor_rad = 100.7;
    for (uint32_t k = 0; k < 50u; ++k) { /* the velocity estimate settles */
        abuse_loop_tick(&L);
    }
    abuse_loop_cmd(&L, MC_CAN_MSG_CLEAR_FAULT);
    abuse_loop_tick(&L);
    assert_int_equal(mc_drive_latched(&L.drive), 0u);
    abuse_loop_cmd(&L, MC_CAN_MSG_ENABLE);
    for (uint32_t k = 0; k < 200u; ++k) {
        abuse_loop_tick(&L);
    }
    assert_int_equal(L.ac.state, MC_CAN_STATE_ENABLED);
    assert_int_equal(mc_drive_latched(&L.drive) & MC_FAULT_POS_LIMIT, 0u);
    /* A limit below where the shaft stands is refused, not a fault. */
    assert_int_equal(set_and_reply(MC_CAN_P_POS_LIMIT, 50.0f), 0u);
    assert_int_equal(L.last_error.code, MC_CAN_ERR_RANGE);
    /* Live: changed while enabled, the running kernel's window follows
     * (live hand-over of the rebuild), the drive keeps running. */
    assert_int_equal(set_and_reply(MC_CAN_P_POS_LIMIT, 1500.0f), 1u);
    abuse_loop_tick(&L);
    k = &MC_DRIVE_KERNEL(&L.drive)->f;
    assert_true(fabsf(k->chk.pos_max_rad - 1502.0f) < 1e-3f);
    assert_int_equal(L.ac.state, MC_CAN_STATE_ENABLED);
    /* A setpoint just inside the limit is taken; the shaft follows without
     * a position fault (the window is the following limit beyond). */
    hal_can_frame_t f;
    const mc_can_setpoint_t sp = {1000000000};
    mc_can_enc_setpoint(&f, L.node, &sp);
    assert_true(abuse_loop_inject(&L, &f));
    abuse_loop_tick(&L);
    assert_int_equal(L.errors[MC_CAN_MSG_SETPOINT], 0u);
}

/* A move the tuning cannot follow is refused, a feasible one completes. */
static void test_move_authority(void **s)
{
    (void)s;
    mc_config_t c;
    mc_config_default(&c);
    assert_int_equal(mc_config_check_move(&c, 1.0f, 1.0f, 2.0f), MC_OK);
    assert_int_equal(mc_config_check_move(&c, 1.0f, 0.05f, 2.0f), MC_ERR_RANGE);
    assert_int_equal(mc_config_check_move(&c, 0.0f, 0.05f, 2.0f), MC_OK);
    c.design_j_kg_m2 = 7.0e-4f; /* 10 J: the equivalent control brakes hard */
    assert_int_equal(mc_config_check_move(&c, 1.0f, 1.0f, 2.0f), MC_ERR_RANGE);
}

typedef struct {
    uint8_t buf[MC_PARAMS_RECORD_BYTES + 8u];
    uint32_t len;
    int fail_read;
} bad_store_t;
static int32_t bad_read(void *ctx, uint8_t *b, uint32_t len)
{
    bad_store_t *r = ctx;
    if (r->fail_read) {
        return -1;
    }
    const uint32_t n = r->len < len ? r->len : len;
    memcpy(b, r->buf, n);
    return (int32_t)n;
}
static int32_t bad_write(void *ctx, const uint8_t *b, uint32_t len)
{
    bad_store_t *r = ctx;
    memcpy(r->buf, b, len);
    r->len = len;
    return 0;
}

/* An unreadable store: fault, source "unreadable", SAVE refused until the
 * operator allows the overwrite. */
static void test_unreadable_store(void **s)
{
    (void)s;
    static bad_store_t bs;
    memset(&bs, 0, sizeof bs);
    bs.fail_read = 1;
    const mc_store_t st = {bad_read, bad_write, &bs};
    hal_host_reset();
    (void)hal_init();
    static mc_drive_t drive;
    static mc_app_can_t ac;
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, MC_ARITH_FLOAT);
    assert_int_equal(mc_app_can_init(&ac, &drive, &cfg, &st), MC_OK);
    assert_int_equal(ac.param_src, MC_CAN_PSRC_UNREADABLE);
    assert_int_equal(ac.state, MC_CAN_STATE_FAULT);
    assert_true((ac.faults & MC_FAULT_PARAM) != 0u);
    hal_can_frame_t f;
    mc_can_enc_empty(&f, MC_CAN_MSG_SAVE, ac.node);
    assert_true(hal_host_can_inject(&f));
    mc_app_can_tick(&ac);
    mc_app_can_background(&ac);
    mc_app_can_tick(&ac);
    assert_int_equal(bs.len, 0u); /* nothing overwritten */
    assert_int_equal(ac.last_error, MC_CAN_ERR_STORAGE);
    mc_app_can_allow_overwrite(&ac);
    assert_true(hal_host_can_inject(&f));
    mc_app_can_tick(&ac);
    mc_app_can_background(&ac);
    mc_app_can_tick(&ac);
    assert_int_equal(bs.len, MC_PARAMS_RECORD_BYTES);
    /* A damaged record (one bit) reads as corrupt, not unreadable. */
    bs.fail_read = 0;
    bs.buf[9] ^= 0x10u;
    mc_params_t p;
    assert_int_equal(mc_params_load(&st, &p), MC_CAN_PSRC_CORRUPT);
}

static int32_t rec_read(void *ctx, uint8_t *b, uint32_t len)
{
    const bad_store_t *r = ctx;
    const uint32_t n = r->len < len ? r->len : len;
    memcpy(b, r->buf, n);
    return (int32_t)n;
}

/* The combination and move rules on both arithmetics: the fixed drive (the
 * Cortex-M0 image's integer rules, mcq_config.h) refuses and accepts what
 * the float drive does, over CAN, and at boot from a stored record. */
static void test_rules_both_arithmetics(void **s)
{
    (void)s;
    static const mc_arith_t ar[2] = {MC_ARITH_FLOAT, MC_ARITH_FIXED};
    for (uint32_t k = 0; k < 2u; ++k) {
        abuse_loop_boot_ex(&L, NULL, ar[k], NULL);
        assert_int_equal(L.drive.arith, ar[k]);
        assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, 200.0f), 0u); /* hold band < a count */
        assert_int_equal(L.last_error.code, MC_CAN_ERR_RANGE);
        assert_int_equal(set_and_reply(MC_CAN_P_J_A, 20.0f * 6.87e-5f), 0u); /* velocity loop */
        assert_int_equal(set_and_reply(MC_CAN_P_RHO, 2.0f), 1u);
        assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 1.9f), 0u); /* below rho */
        assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 2.0f), 1u);
        assert_int_equal(set_and_reply(MC_CAN_P_GAMMA, 0.012f), 0u); /* rho / gamma > 130 */
        assert_int_equal(set_and_reply(MC_CAN_P_RHO, 2.5f), 0u);     /* now above u_limit */
        assert_int_equal(set_and_reply(MC_CAN_P_U_LIMIT, 10.0f), 1u);
        assert_int_equal(set_and_reply(MC_CAN_P_RHO, 2.5f), 1u);
        assert_int_equal(set_and_reply(MC_CAN_P_LAMBDA, 60.0f), 1u); /* valid alone and together */
        assert_true(L.ac.params.v[MC_CAN_P_LAMBDA] == 60.0f);
        /* MOVE: 1 rad in 50 ms is beyond the tuning, in 1 s it is not. */
        abuse_loop_tick(&L);
        abuse_loop_cmd(&L, MC_CAN_MSG_ENABLE);
        abuse_loop_tick(&L);
        abuse_loop_tick(&L);
        assert_int_equal(L.ac.state, MC_CAN_STATE_ENABLED);
        memset(L.errors, 0, sizeof L.errors);
        memset(L.acks, 0, sizeof L.acks);
        abuse_loop_move(&L, 1.0f, 0.05f);
        abuse_loop_tick(&L);
        assert_int_equal(L.errors[MC_CAN_MSG_MOVE], 1u);
        assert_int_equal(L.last_error.code, MC_CAN_ERR_RANGE);
        abuse_loop_move(&L, 1.0f, 1.0f);
        abuse_loop_tick(&L);
        assert_int_equal(L.acks[MC_CAN_MSG_MOVE], 1u);
        /* A stored record that breaks a rule (lambda 200, in range alone)
         * boots as corrupt: defaults and the parameter fault. */
        static bad_store_t bs;
        memset(&bs, 0, sizeof bs);
        mc_params_t p;
        mc_params_default(&p);
        p.v[MC_CAN_P_LAMBDA] = 200.0f;
        mc_params_pack(&p, bs.buf);
        bs.len = MC_PARAMS_RECORD_BYTES;
        const mc_store_t st = {rec_read, bad_write, &bs};
        abuse_loop_boot_ex(&L, NULL, ar[k], &st);
        assert_int_equal(L.ac.param_src, MC_CAN_PSRC_CORRUPT);
        assert_true((L.ac.faults & MC_FAULT_PARAM) != 0u);
        assert_true(L.ac.params.v[MC_CAN_P_LAMBDA] == 30.0f);
        p.v[MC_CAN_P_LAMBDA] = 60.0f; /* a valid record is taken */
        mc_params_pack(&p, bs.buf);
        abuse_loop_boot_ex(&L, NULL, ar[k], &st);
        assert_int_equal(L.ac.param_src, MC_CAN_PSRC_STORED);
        assert_true(L.ac.params.v[MC_CAN_P_LAMBDA] == 60.0f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_foreign_flood_loses_no_own_command),
        cmocka_unit_test(test_own_stream_does_not_delay_disable),
        cmocka_unit_test(test_broadcast_disable),
        cmocka_unit_test(test_parameter_extremes_refused),
        cmocka_unit_test(test_pos_limit_sets_supervisor),
        cmocka_unit_test(test_move_authority),
        cmocka_unit_test(test_unreadable_store),
        cmocka_unit_test(test_rules_both_arithmetics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
