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

static uint32_t bus_time(void *ctx)
{
    (void)ctx;
    return 0u;
}

static void tick(void *ctx)
{
    (void)ctx;
    ticks++;
}

static hal_can_hil_rx_t feed(uint32_t t, int32_t counts)
{
    const mc_can_hil_enc_t e = {t, counts};
    hal_can_frame_t f;
    mc_can_enc_hil_enc(&f, 1u, &e);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reorder_and_repeat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
