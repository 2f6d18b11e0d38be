/* SPDX-License-Identifier: MIT */
/* host_sim's inline copy of a firmware function (issue 14.3: the plain
 * loop's cost) gives the very values of the function it stands for. */
#include <math.h>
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

/* The plain loop leaves the ideal plant's input clamp out at u_sat >= 10 V
 * (plain_clamp_needed): every code's volts are finite, within [-10, 10),
 * and plant_clamp_u at u_sat = 10 V gives them back to the bit. */
static void test_dac_volts_within_saturation(void **state)
{
    (void)state;
    plant_params_t pp;
    plant_params_default(&pp);
    pp.u_sat_v = 10.0;
    plant_t pl;
    assert_int_equal(plant_init(&pl, &pp), 0);
    for (uint32_t c = 0; c <= 0xFFFFu; ++c) {
        const double v = sim_dac_volts((uint16_t)c);
        const double cl = plant_clamp_u(&pl, v);
        if (!(v >= -10.0 && v < 10.0) || memcmp(&v, &cl, sizeof v) != 0) {
            fail_msg("code %u: %.17g V, clamped %.17g V", (unsigned)c, v, cl);
        }
    }
    const double z = 0.0; /* the amplifier off */
    const double zc = plant_clamp_u(&pl, z);
    assert_memory_equal(&z, &zc, sizeof z);
}

/* plant_step_ideal_tick (the tick constants, no clamp, no motor copy) moves
 * the ideal plant to the bit as plant_step does, over inputs that
 * accelerate, decelerate to a stop within the tick, stick, break away and
 * reverse (xi from 0 to 50 x the paper's, so stops and sticking occur), and
 * the constants are the memo's values for (a, h). */
static void test_plant_tick_is_plant_step(void **state)
{
    (void)state;
    static const double xi_scale[] = {0.0, 1.0, 8.0, 50.0};
    uint64_t rng = 0x9E3779B97F4A7C15ull;
    uint32_t stops = 0u;
    uint32_t stuck = 0u;
    for (size_t i = 0; i < sizeof xi_scale / sizeof xi_scale[0]; ++i) {
        plant_params_t pp;
        plant_params_default(&pp);
        pp.xi_nm *= xi_scale[i];
        plant_t a;
        plant_t b;
        assert_int_equal(plant_init(&a, &pp), 0);
        assert_int_equal(plant_init(&b, &pp), 0);
        plant_ideal_tick_t pk;
        plant_ideal_tick_init(&b, SIM_TICK_S, &pk);
        double keep = 0.0;
        const double decay = plant_memo_decay_(&a, a.a_1_s, SIM_TICK_S, &keep);
        assert_memory_equal(&decay, &pk.decay, sizeof decay);
        assert_memory_equal(&keep, &pk.keep, sizeof keep);
        uint16_t code = 0x8000u;
        for (uint32_t k = 0; k < 20000u; ++k) {
            rng ^= rng >> 12;
            rng ^= rng << 25;
            rng ^= rng >> 27;
            const uint64_t r = rng * 2685821657736338717ull;
            if ((r >> 60) == 0u) {
                code = (uint16_t)(r >> 16); /* a jump anywhere */
            } else if ((r >> 60) < 3u) {
                code = 0x8000u; /* 0 V: coast to a stop */
            } else {
                code = (uint16_t)(code + (uint16_t)((r >> 20) & 0x3Fu) - 0x20u);
            }
            const double u = sim_dac_volts(code);
            const double w0 = a.omega_rad_s;
            plant_step(&a, u, SIM_TICK_S);
            plant_step_ideal_tick(&b, u, &pk, false, false);
            plant_sync_motor(&b);
            stops += (w0 != 0.0 && a.omega_rad_s == 0.0) ? 1u : 0u;
            stuck += (w0 == 0.0 && a.omega_rad_s == 0.0) ? 1u : 0u;
            if (memcmp(&a.theta_rad, &b.theta_rad, sizeof a.theta_rad) != 0 ||
                memcmp(&a.omega_rad_s, &b.omega_rad_s, sizeof a.omega_rad_s) != 0 ||
                memcmp(&a.theta_motor_rad, &b.theta_motor_rad, sizeof a.theta_motor_rad) != 0) {
                fail_msg("xi x%g, tick %u: theta %.17g / %.17g, omega %.17g / %.17g",
                         xi_scale[i], (unsigned)k, a.theta_rad, b.theta_rad, a.omega_rad_s,
                         b.omega_rad_s);
            }
        }
    }
    /* the cases the test is for did occur */
    assert_true(stops > 10u);
    assert_true(stuck > 10u);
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
        cmocka_unit_test(test_dac_volts_within_saturation),
        cmocka_unit_test(test_plant_tick_is_plant_step),
        cmocka_unit_test(test_cmd_catch_up_is_the_drive_state),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
