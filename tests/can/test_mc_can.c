/* SPDX-License-Identifier: MIT */
/* Protocol encode/decode and the parameter record. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mc_can.h"
#include "mc_params.h"

static void test_id_scheme(void **s)
{
    (void)s;
    assert_int_equal(mc_can_id(MC_CAN_MSG_MOVE, 3u), (0x08u << 4) | 3u);
    assert_int_equal(mc_can_id_msg(0x083u), MC_CAN_MSG_MOVE);
    assert_int_equal(mc_can_id_node(0x083u), 3u);
    /* Every defined message fits the 11-bit identifier with any node. */
    for (uint32_t i = 0; i < mc_can_msg_table_len; ++i) {
        assert_true(mc_can_id((mc_can_msg_t)mc_can_msg_table[i].msg, 15u) <= 0x7FFu);
        assert_int_equal(mc_can_msg_dlc(mc_can_msg_table[i].msg), mc_can_msg_table[i].dlc);
    }
    assert_int_equal(mc_can_msg_dlc(0x7Fu), -1);
}

static void test_move_roundtrip_and_dlc(void **s)
{
    (void)s;
    hal_can_frame_t f;
    const mc_can_move_t m = {-1234567, 1500u};
    mc_can_enc_move(&f, 2u, &m);
    assert_int_equal(f.id, mc_can_id(MC_CAN_MSG_MOVE, 2u));
    assert_int_equal(f.dlc, 6);
    /* little-endian on the wire */
    assert_int_equal(f.data[4], 1500u & 0xFFu);
    assert_int_equal(f.data[5], 1500u >> 8);
    mc_can_move_t d = {0, 0};
    assert_int_equal(mc_can_dec_move(&f, &d), MC_CAN_ERR_NONE);
    assert_int_equal(d.target_urad, -1234567);
    assert_int_equal(d.duration_ms, 1500);
    f.dlc = 5;
    d.target_urad = 42;
    assert_int_equal(mc_can_dec_move(&f, &d), MC_CAN_ERR_DLC);
    assert_int_equal(d.target_urad, 42);
}

static void test_tel_roundtrip(void **s)
{
    (void)s;
    const mc_can_tel_t t = {0xBEEFu, -2000000, -9876, 1999999, 7u, -8388608, 8388607};
    hal_can_frame_t fr[3];
    mc_can_enc_tel(fr, 5u, &t);
    mc_can_tel_t d;
    memset(&d, 0, sizeof d);
    for (int i = 0; i < 3; ++i) {
        assert_int_equal(fr[i].dlc, 8);
        assert_int_equal(mc_can_dec_tel(&fr[i], &d), MC_CAN_ERR_NONE);
    }
    assert_int_equal(d.seq, 0xBEEFu);
    assert_int_equal(d.theta_ref_urad, -2000000);
    assert_int_equal(d.u_mv, -9876);
    assert_int_equal(d.theta_urad, 1999999);
    assert_int_equal(d.overruns, 7);
    assert_int_equal(d.omega_e4, -8388608);
    assert_int_equal(d.s_e4, 8388607);
}

static void test_conversions_saturate(void **s)
{
    (void)s;
    assert_int_equal(mc_can_rad_to_urad(1.0f), 1000000);
    assert_true(mc_can_rad_to_urad(1.0e9f) > 2147000000);
    assert_true(mc_can_rad_to_urad(-1.0e9f) < -2147000000);
    assert_int_equal(mc_can_rad_to_urad(NAN), 0);
    /* Exact rounding against double (every float is exact in double,
     * and so is its product with 1e6 up to the 53-bit limit). */
    const float spot[] = {1.0e-6f, 4.9999997e-7f, 9.999999f, 3.1415927f, 1999.9999f, 2000.0f,
                          -2000.0001f, 2147.4834f, -2147.4836f, 0.5f, -0.0f, 1.4e-45f};
    for (size_t k = 0; k < sizeof spot / sizeof spot[0]; ++k) {
        assert_int_equal(mc_can_rad_to_urad(spot[k]), (int32_t)llround((double)spot[k] * 1e6));
    }
    uint32_t lcg = 12345u;
    for (int k = 0; k < 200000; ++k) {
        lcg = lcg * 1664525u + 1013904223u;
        /* uniform over [-2147, 2147] rad and, every other draw, log-uniform small */
        float x = ((float)(lcg >> 8) / 16777216.0f - 0.5f) * 4294.0f;
        if ((k & 1) != 0) {
            x = ldexpf(x / 4294.0f, -(int)(lcg % 40u));
        }
        assert_int_equal(mc_can_rad_to_urad(x), (int32_t)llround((double)x * 1e6));
    }
    assert_int_equal(mc_can_rad_to_urad(3000.0f), INT32_MAX);
    assert_int_equal(mc_can_rad_to_urad(-INFINITY), INT32_MIN);
    assert_int_equal(mc_can_v_to_mv(-10.0f), -10000);
    assert_int_equal(mc_can_v_to_mv(100.0f), 32767);
    assert_int_equal(mc_can_to_i24_e4(-1.0e6f), -8388608);
}

static void test_param_float_and_hil(void **s)
{
    (void)s;
    hal_can_frame_t f;
    const mc_can_param_val_t p = {MC_CAN_P_RHO, 2.5f};
    mc_can_enc_param(&f, MC_CAN_MSG_PARAM_SET, 1u, &p);
    mc_can_param_val_t d;
    assert_int_equal(mc_can_dec_param(&f, &d), MC_CAN_ERR_NONE);
    assert_int_equal(d.id, MC_CAN_P_RHO);
    assert_true(d.value == 2.5f);
    /* The HIL frames are the HIL port's (tests/can/test_hal_can_hil.c). */
}

static void test_crc32_check_value(void **s)
{
    (void)s;
    const uint8_t msg[] = "123456789";
    assert_int_equal(mc_crc32(msg, 9u), 0xCBF43926u);
    assert_int_equal(mc_crc32(msg, 0u), 0u);
}

static void test_param_check(void **s)
{
    (void)s;
    assert_int_equal(mc_params_check(MC_CAN_P_RHO, 2.0f), MC_CAN_ERR_NONE);
    assert_int_equal(mc_params_check(MC_CAN_P_RHO, NAN), MC_CAN_ERR_NONFINITE);
    assert_int_equal(mc_params_check(MC_CAN_P_RHO, 11.0f), MC_CAN_ERR_RANGE);
    assert_int_equal(mc_params_check(MC_CAN_P_NODE_ID, 2.5f), MC_CAN_ERR_RANGE);
    assert_int_equal(mc_params_check(MC_CAN_P_NODE_ID, 0.0f), MC_CAN_ERR_RANGE);
    assert_int_equal(mc_params_check(MC_CAN_P_COUNT, 1.0f), MC_CAN_ERR_UNKNOWN_PARAM);
    mc_params_t p;
    mc_params_default(&p);
    for (uint32_t i = 0; i < (uint32_t)MC_CAN_P_COUNT; ++i) {
        assert_int_equal(mc_params_check(i, p.v[i]), MC_CAN_ERR_NONE);
    }
}

static void test_record(void **s)
{
    (void)s;
    mc_params_t p, q;
    mc_params_default(&p);
    p.v[MC_CAN_P_LAMBDA] = 45.0f;
    uint8_t buf[MC_PARAMS_RECORD_BYTES];
    mc_params_pack(&p, buf);
    mc_params_default(&q);
    assert_int_equal(mc_params_unpack(buf, sizeof buf, &q), MC_CAN_PSRC_STORED);
    assert_memory_equal(&p, &q, sizeof p);

    mc_params_default(&q);
    assert_int_equal(mc_params_unpack(buf, 0u, &q), MC_CAN_PSRC_EMPTY);
    assert_int_equal(mc_params_unpack(buf, sizeof buf - 1u, &q), MC_CAN_PSRC_CORRUPT);
    /* Any single flipped bit is caught (by magic, length or CRC). */
    for (uint32_t bit = 0; bit < 8u * sizeof buf; ++bit) {
        uint8_t b2[MC_PARAMS_RECORD_BYTES];
        memcpy(b2, buf, sizeof b2);
        b2[bit / 8u] ^= (uint8_t)(1u << (bit % 8u));
        const mc_can_psrc_t src = mc_params_unpack(b2, sizeof b2, &q);
        assert_true(src == MC_CAN_PSRC_CORRUPT || src == MC_CAN_PSRC_OLD);
    }
    mc_params_t d;
    mc_params_default(&d);
    assert_memory_equal(&q, &d, sizeof q); /* untouched by failures */

    /* Another version, valid CRC: reported as old. */
    uint8_t b3[MC_PARAMS_RECORD_BYTES];
    memcpy(b3, buf, sizeof b3);
    b3[4] = (uint8_t)(MC_PARAMS_VERSION + 1u);
    const uint32_t n = MC_PARAMS_RECORD_BYTES - 4u;
    const uint32_t c = mc_crc32(b3, n);
    b3[n] = (uint8_t)c;
    b3[n + 1u] = (uint8_t)(c >> 8);
    b3[n + 2u] = (uint8_t)(c >> 16);
    b3[n + 3u] = (uint8_t)(c >> 24);
    assert_int_equal(mc_params_unpack(b3, sizeof b3, &q), MC_CAN_PSRC_OLD);
    /* The version is 16 bits: a record that differs from this one in the
     * version's high byte only (257 = 0x0101 for version 1) is another
     * version too, not this one read with a truncated mask. */
    memcpy(b3, buf, sizeof b3);
    b3[4] = (uint8_t)(MC_PARAMS_VERSION & 0xFFu);
    b3[5] = (uint8_t)(((MC_PARAMS_VERSION >> 8) & 0xFFu) ^ 0x01u);
    const uint32_t c2 = mc_crc32(b3, n);
    b3[n] = (uint8_t)c2;
    b3[n + 1u] = (uint8_t)(c2 >> 8);
    b3[n + 2u] = (uint8_t)(c2 >> 16);
    b3[n + 3u] = (uint8_t)(c2 >> 24);
    assert_int_equal(mc_params_unpack(b3, sizeof b3, &q), MC_CAN_PSRC_OLD);
    assert_memory_equal(&q, &d, sizeof q); /* an old record is not taken */

    /* In-CRC but out-of-range value: corrupt. */
    mc_params_t bad = p;
    bad.v[MC_CAN_P_RHO] = 1000.0f;
    mc_params_pack(&bad, buf);
    assert_int_equal(mc_params_unpack(buf, sizeof buf, &q), MC_CAN_PSRC_CORRUPT);
}

/* Every decoder takes exactly its DBC length: one byte short or one byte
 * long is a malformed frame (MC_CAN_ERR_DLC), not a truncated or padded
 * value. */
static void test_every_decoder_checks_dlc_exactly(void **state)
{
    (void)state;
    for (int dlc = 0; dlc <= 8; ++dlc) {
        hal_can_frame_t f;
        memset(&f, 0, sizeof f);
        f.dlc = (uint8_t)dlc;
        mc_can_move_t mv;
        mc_can_setpoint_t sp;
        uint8_t id;
        mc_can_param_val_t pv;
        mc_can_error_t er;
        mc_can_heartbeat_t hb;
        mc_can_tel_t t;
        f.id = mc_can_id(MC_CAN_MSG_MOVE, 1u);
        assert_int_equal(mc_can_dec_move(&f, &mv) == MC_CAN_ERR_DLC, dlc != 6);
        assert_int_equal(mc_can_dec_setpoint(&f, &sp) == MC_CAN_ERR_DLC, dlc != 4);
        assert_int_equal(mc_can_dec_param_get(&f, &id) == MC_CAN_ERR_DLC, dlc != 1);
        assert_int_equal(mc_can_dec_param(&f, &pv) == MC_CAN_ERR_DLC, dlc != 5);
        assert_int_equal(mc_can_dec_error(&f, &er) == MC_CAN_ERR_DLC, dlc != 4);
        assert_int_equal(mc_can_dec_heartbeat(&f, &hb) == MC_CAN_ERR_DLC, dlc != 8);
        f.id = mc_can_id(MC_CAN_MSG_TEL_EST, 1u);
        assert_int_equal(mc_can_dec_tel(&f, &t) == MC_CAN_ERR_DLC, dlc != 8);
    }
}

/* The port-facing side of the protocol: what the application hands a port
 * as plain numbers (hal.h, hal_bringup.h) says what mc_can says. */
static bool rules_pass(const hal_can_rule_t *r, uint32_t n, uint32_t id)
{
    /* hal.h: (frame id & mask) == (id & mask) for one of the rules. */
    for (uint32_t i = 0u; i < n; ++i) {
        if ((id & r[i].mask) == ((uint32_t)r[i].id & r[i].mask)) {
            return true;
        }
    }
    return false;
}

static void test_port_side_agrees(void **state)
{
    (void)state;
    /* The filter rules pass exactly the frames the drive takes, every node. */
    for (uint32_t node = 1u; node <= 15u; ++node) {
        hal_can_rule_t r[MC_CAN_NODE_RULES];
        mc_can_node_rules(node, r);
        for (uint32_t k = 0u; k < MC_CAN_NODE_RULES; ++k) {
            assert_true((r[k].id <= 0x7FFu) && (r[k].mask <= 0x7FFu));
        }
        assert_true(MC_CAN_NODE_RULES <= HAL_CAN_FILTER_MAX);
        for (uint32_t id = 0u; id <= 0x7FFu; ++id) {
            assert_int_equal(rules_pass(r, MC_CAN_NODE_RULES, id), mc_can_rx_for_node(node, id));
        }
    }
    /* Urgent: the seven state commands, for any node, nothing else. */
    static const uint32_t urgent[] = {MC_CAN_MSG_DISABLE, MC_CAN_MSG_ENABLE,
                                      MC_CAN_MSG_CLEAR_FAULT, MC_CAN_MSG_MOVE,
                                      MC_CAN_MSG_PARAM_SET, MC_CAN_MSG_SAVE,
                                      MC_CAN_MSG_DAC_TEST};
    for (uint32_t id = 0u; id <= 0x7FFu; ++id) {
        bool want = false;
        for (uint32_t k = 0u; k < 7u; ++k) {
            want = want || (mc_can_id_msg(id) == urgent[k]);
        }
        assert_int_equal(mc_can_id_is_urgent(id), want);
    }
    /* The boot frame: the HAL's codes are the protocol's, and the HAL's
     * encoder decodes to the same fields (every field at its widest). */
    assert_int_equal(HAL_BOOT_MSG, (uint32_t)MC_CAN_MSG_BOOT);
    assert_int_equal(HAL_BOOT_DLC, (uint32_t)mc_can_msg_dlc(MC_CAN_MSG_BOOT));
    assert_int_equal(HAL_BOOT_NODE_DEFAULT, MC_CAN_NODE_DEFAULT);
    assert_true(HAL_BOOT_PSRC_NONE > (uint32_t)MC_CAN_PSRC_UNREADABLE);
    assert_true(HAL_BOOT_PSRC_NONE <= 15u);
    const hal_boot_info_t cases[] = {
        {0u, 1u, 2u, 5u, 1u, 1u, 2u, 15u, 0x268u},
        {255u, 255u, 255u, 15u, 3u, 1u, 7u, 4u, 0x7FFu},
        {0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u},
    };
    for (uint32_t c = 0u; c < 3u; ++c) {
        hal_can_frame_t f;
        memset(&f, 0xA5, sizeof f);
        hal_boot_frame_encode(&f, 7u, &cases[c]);
        assert_int_equal(f.id, mc_can_id(MC_CAN_MSG_BOOT, 7u));
        mc_can_boot_t b;
        memset(&b, 0, sizeof b);
        assert_int_equal(mc_can_dec_boot(&f, &b), MC_CAN_ERR_NONE);
        assert_memory_equal(&b, &cases[c], sizeof b);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_id_scheme),
        cmocka_unit_test(test_move_roundtrip_and_dlc),
        cmocka_unit_test(test_tel_roundtrip),
        cmocka_unit_test(test_conversions_saturate),
        cmocka_unit_test(test_param_float_and_hil),
        cmocka_unit_test(test_crc32_check_value),
        cmocka_unit_test(test_param_check),
        cmocka_unit_test(test_record),
        cmocka_unit_test(test_every_decoder_checks_dlc_exactly),
        cmocka_unit_test(test_port_side_agrees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
