/* SPDX-License-Identifier: MIT */
/* The CAN-HIL HAL port on out-of-order and repeated encoder frames: a
 * repeat re-sends the last DAC frame without a tick, a frame up to
 * HAL_CAN_HIL_REORDER_WINDOW ticks older is dropped, a larger step back
 * (plant restart) is a new sample. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hal_can_hil.h"
#include "mc_can.h"

static int sent;
static int ticks;

static int bus_send(void *ctx, const hal_can_frame_t *f)
{
    (void)ctx;
    (void)f;
    sent++;
    return 0;
}

static uint32_t now_us;

static uint32_t bus_time(void *ctx)
{
    (void)ctx;
    return now_us;
}

static void tick(void *ctx)
{
    (void)ctx;
    ticks++;
}

static hal_can_hil_rx_t feed(uint32_t t, int32_t counts)
{
    const hal_can_hil_enc_t e = {t, counts};
    hal_can_frame_t f;
    hal_can_hil_enc_encode(&f, 1u, &e);
    const hal_can_hil_rx_t r = hal_can_hil_on_frame(&f);
    if (r == HAL_CAN_HIL_ENCODER) {
        (void)hal_can_hil_fire_tick();
    }
    return r;
}

static void test_reorder_and_repeat(void **s)
{
    (void)s;
    const hal_can_hil_bus_t bus = {bus_send, bus_time, NULL};
    hal_can_hil_setup(&bus, 1u);
    assert_int_equal(hal_tick_start(1000u, tick, NULL), HAL_OK);
    assert_int_equal(feed(100u, 5), HAL_CAN_HIL_ENCODER);
    assert_int_equal(feed(101u, 6), HAL_CAN_HIL_ENCODER);
    assert_int_equal(ticks, 2);
    assert_int_equal(feed(101u, 6), HAL_CAN_HIL_RESEND); /* duplicate */
    assert_int_equal(feed(100u, 5), HAL_CAN_HIL_DROPPED); /* reordered: older */
    assert_int_equal(hal_enc_read_counts(), 6);
    assert_int_equal(feed(101u - HAL_CAN_HIL_REORDER_WINDOW, 1), HAL_CAN_HIL_DROPPED);
    assert_int_equal(ticks, 2);
    hal_can_hil_stats_t st;
    hal_can_hil_stats(&st);
    assert_int_equal(st.enc_old, 2);
    assert_int_equal(st.last_tick, 101u);
    /* A plant restart (tick 0) is a new sample. */
    assert_int_equal(feed(0u, 0), HAL_CAN_HIL_ENCODER);
    assert_int_equal(ticks, 3);
    hal_tick_stop();
}

static hal_can_hil_stats_t stats(void)
{
    hal_can_hil_stats_t st;
    hal_can_hil_stats(&st);
    return st;
}

/* 16.5: a frame from the future is counted and dropped, the real ones go on. */
static void test_future_frame_dropped(void **s)
{
    (void)s;
    const hal_can_hil_bus_t bus = {bus_send, bus_time, NULL};
    hal_can_hil_setup(&bus, 1u);
    ticks = 0;
    now_us = 5000u;
    assert_int_equal(hal_tick_start(1000u, tick, NULL), HAL_OK);
    assert_int_equal(feed(100u, 5), HAL_CAN_HIL_ENCODER);
    now_us += 1000u;
    assert_int_equal(feed(101u, 6), HAL_CAN_HIL_ENCODER);
    now_us += 300u;
    assert_int_equal(feed(105u, 999), HAL_CAN_HIL_DROPPED); /* spoofed, 4 ahead */
    assert_int_equal(feed(40000u, 999), HAL_CAN_HIL_DROPPED);
    assert_int_equal(stats().enc_future, 2);
    assert_int_equal(hal_enc_read_counts(), 6);
    for (uint32_t k = 102u; k < 120u; ++k) { /* the real plant goes on */
        now_us += 1000u;
        assert_int_equal(feed(k, (int32_t)k), HAL_CAN_HIL_ENCODER);
    }
    assert_int_equal(ticks, 20);
    assert_int_equal(stats().last_tick, 119u);
    /* A free-running plant that lost frames: the gap is what the clock saw. */
    now_us += 3000u;
    assert_int_equal(feed(122u, 122), HAL_CAN_HIL_ENCODER);
    now_us += 1000u;
    assert_int_equal(feed(125u, 125), HAL_CAN_HIL_DROPPED); /* 3 ahead in 1 ms */
    assert_int_equal(feed(123u, 123), HAL_CAN_HIL_ENCODER);
    assert_int_equal(stats().enc_resync, 0);
    hal_tick_stop();
}

/* Recovery when the drive adopted a bad frame: the plant's re-sends
 * (lockstep) or its next frames (free-running) bring it back. */
static void test_recovery_after_bad_frame(void **s)
{
    (void)s;
    const hal_can_hil_bus_t bus = {bus_send, bus_time, NULL};
    hal_can_hil_setup(&bus, 1u);
    ticks = 0;
    now_us = 0u;
    assert_int_equal(hal_tick_start(1000u, tick, NULL), HAL_OK);
    assert_int_equal(feed(200u, 1), HAL_CAN_HIL_ENCODER);
    now_us += 1000u;
    /* A forged tick 2 ahead, 1 ms later: within the gap rule, adopted. */
    assert_int_equal(feed(202u, 1), HAL_CAN_HIL_ENCODER);
    /* Lockstep: the real 201 is "old"; the plant re-sends it every 20 ms. */
    assert_int_equal(feed(201u, 2), HAL_CAN_HIL_DROPPED);
    now_us += 20000u;
    assert_int_equal(feed(201u, 2), HAL_CAN_HIL_DROPPED);
    now_us += 20000u;
    assert_int_equal(feed(201u, 2), HAL_CAN_HIL_ENCODER); /* confirmed: followed */
    assert_int_equal(hal_enc_read_counts(), 2);
    now_us += 1000u;
    assert_int_equal(feed(202u, 3), HAL_CAN_HIL_ENCODER);
    assert_int_equal(stats().enc_resync, 1);
    /* A forged far-back tick reads as a plant restart and is taken; the real
     * plant's frames, consecutive, are confirmed after a few ticks. */
    now_us += 1000u;
    assert_int_equal(feed(5u, 3), HAL_CAN_HIL_ENCODER);
    now_us += 1000u;
    assert_int_equal(feed(203u, 4), HAL_CAN_HIL_DROPPED);
    now_us += 1000u;
    assert_int_equal(feed(204u, 5), HAL_CAN_HIL_DROPPED);
    now_us += 1000u;
    assert_int_equal(feed(205u, 6), HAL_CAN_HIL_ENCODER);
    now_us += 1000u;
    assert_int_equal(feed(206u, 7), HAL_CAN_HIL_ENCODER);
    assert_int_equal(stats().enc_resync, 2);
    assert_int_equal(stats().last_tick, 206u);
    /* The reorder fault (previous tick after this one, every tick) never
     * adds up to a resync. */
    for (uint32_t k = 207u; k < 300u; ++k) {
        now_us += 1000u;
        assert_int_equal(feed(k, (int32_t)k), HAL_CAN_HIL_ENCODER);
        assert_int_equal(feed(k - 1u, (int32_t)k - 1), HAL_CAN_HIL_DROPPED);
    }
    assert_int_equal(stats().enc_resync, 2);
    hal_tick_stop();
}

/* The port's HIL codec: round trip of both frames, the DLC check, and the
 * agreement with the drive protocol's reserved codes and its DBC table
 * (mc_can.h, mc_drive.dbc), which list these frames for bus tools. */
static void test_frame_codec(void **s)
{
    (void)s;
    hal_can_frame_t f;
    const hal_can_hil_dac_t dac = {123456u, 0x8001u, 1u};
    hal_can_hil_dac_encode(&f, 3u, &dac);
    assert_int_equal(f.id, ((uint32_t)MC_CAN_MSG_HIL_DAC << 4) | 3u);
    assert_int_equal(f.id, mc_can_id(MC_CAN_MSG_HIL_DAC, 3u));
    hal_can_hil_dac_t dd = {0u, 0u, 0u};
    assert_true(hal_can_hil_dac_decode(&f, &dd));
    assert_int_equal(dd.tick, 123456u);
    assert_int_equal(dd.dac_code, 0x8001u);
    assert_int_equal(dd.amp_on, 1u);
    const hal_can_hil_enc_t enc = {0xFFFFFFF0u, -90000};
    hal_can_hil_enc_encode(&f, 1u, &enc);
    assert_int_equal(f.id, mc_can_id(MC_CAN_MSG_HIL_ENC, 1u));
    hal_can_hil_enc_t de = {0u, 0};
    assert_true(hal_can_hil_enc_decode(&f, &de));
    assert_int_equal(de.tick, 0xFFFFFFF0u);
    assert_int_equal(de.counts, -90000);
    const hal_can_hil_enc_t lim = {1u, INT32_MIN};
    hal_can_hil_enc_encode(&f, 1u, &lim);
    assert_true(hal_can_hil_enc_decode(&f, &de));
    assert_int_equal(de.counts, INT32_MIN);
    for (uint8_t dlc = 0u; dlc <= 8u; ++dlc) {
        f.dlc = dlc;
        assert_int_equal(hal_can_hil_enc_decode(&f, &de), dlc == 8u);
        assert_int_equal(hal_can_hil_dac_decode(&f, &dd), dlc == 7u);
    }
    assert_int_equal(HAL_CAN_HIL_MSG_ENC, (uint32_t)MC_CAN_MSG_HIL_ENC);
    assert_int_equal(HAL_CAN_HIL_MSG_DAC, (uint32_t)MC_CAN_MSG_HIL_DAC);
    int seen = 0;
    for (uint32_t i = 0u; i < mc_can_msg_table_len; ++i) {
        const mc_can_msg_desc_t *m = &mc_can_msg_table[i];
        if (m->msg == HAL_CAN_HIL_MSG_ENC) {
            assert_int_equal(m->dlc, HAL_CAN_HIL_ENC_DLC);
            seen++;
        } else if (m->msg == HAL_CAN_HIL_MSG_DAC) {
            assert_int_equal(m->dlc, HAL_CAN_HIL_DAC_DLC);
            seen++;
        }
    }
    assert_int_equal(seen, 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frame_codec),
        cmocka_unit_test(test_reorder_and_repeat),
        cmocka_unit_test(test_future_frame_dropped),
        cmocka_unit_test(test_recovery_after_bad_frame),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
