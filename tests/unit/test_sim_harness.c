/* SPDX-License-Identifier: MIT */
/* host_sim's inline copy of a firmware function (issue 14.3: the plain
 * loop's cost) gives the very values of the function it stands for. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "mc_config.h"
#include "mc_out.h"
#include "mc_traj.h"
#include "sim_internal.h"

/* sim_dac_volts is mc_out_dac_volts to the bit, for every code. */
static void test_dac_volts_every_code(void **state)
{
    (void)state;
    for (uint32_t c = 0; c <= 0xFFFFu; ++c) {
        const double a = sim_dac_volts((uint16_t)c);
        const double b = (double)mc_out_dac_volts((uint16_t)c);
        if (memcmp(&a, &b, sizeof a) != 0) {
            fail_msg("code %u: sim_dac_volts %.17g, mc_out_dac_volts %.17g", (unsigned)c, a, b);
        }
    }
}

/* sim_cmd_catch_up replays the advances the generator lags the drive by on
 * the very state, so it ends byte for byte where the drive's own trajectory
 * stands after the same advances (the plain loop keeps a lag instead of a
 * copy per tick; a replay that skipped or doubled one would move the
 * commanded reference only after a fault, which few runs reach). Sine
 * (rotation and anchors) and move, lags across anchor boundaries. */
static void test_cmd_catch_up_is_the_drive_state(void **state)
{
    (void)state;
    mc_config_t cfg;
    mc_config_default(&cfg);
    static const uint32_t lags[] = {1u, 15u, 16u, 17u, 300u, 1999u};
    for (int kind = 0; kind < 2; ++kind) {
        for (size_t i = 0; i < sizeof lags / sizeof lags[0]; ++i) {
            sim_cmd_t c;
            memset(&c, 0, sizeof c);
            c.arith = SIM_ARITH_FLOAT;
            assert_int_equal(mc_traj_init(&c.f, &cfg, 0.0f), MC_OK);
            assert_int_equal(mc_traj_start(&c.f, kind == 0 ? MC_TRAJ_SINE : MC_TRAJ_MOVE, 0.0f,
                                           0.7f, 2.0f),
                             MC_OK);
            for (uint32_t k = 0; k < 5u; ++k) { /* not from tick 0 only */
                mc_traj_advance(&c.f);
            }
            mc_traj_t drive;
            memcpy(&drive, &c.f, sizeof drive);
            for (uint32_t k = 0; k < lags[i]; ++k) {
                mc_traj_advance(&drive);
            }
            c.lag = lags[i];
            sim_cmd_catch_up(&c);
            assert_int_equal(c.lag, 0u);
            assert_memory_equal(&c.f, &drive, sizeof drive);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dac_volts_every_code),
        cmocka_unit_test(test_cmd_catch_up_is_the_drive_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
