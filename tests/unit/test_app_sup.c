/* SPDX-License-Identifier: MIT */
/* The supervisor inside the one drive tick, for both arithmetics: the
 * amplifier is on only in RUNNING (and RAMPING), a fault found in a tick
 * is reacted to in that very tick (DAC 0 V, amplifier off, or the ramp for
 * a command timeout), telemetry keeps running, the fault latches until
 * cleared, and the fixed-point checks agree with the float ones. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "hal_host.h"
#include "mc_drive.h"
#include "mc_out.h"
#include "mcq_supchk.h"

static mc_drive_t drv;

static void boot(mc_arith_t arith)
{
    hal_host_reset();
    (void)hal_init();
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, arith);
    assert_int_equal(mc_drive_init(&drv, &cfg), MC_OK);
}

/* The clamped output of the last tick, in volts. */
static double u_v(void)
{
    return (drv.arith == MC_ARITH_FIXED) ? (double)MC_DRIVE_KERNEL(&drv)->q.tel.u_q24 / 16777216.0
                                         : (double)MC_DRIVE_KERNEL(&drv)->f.tel.u_v;
}

static int32_t tel_counts(void)
{
    return (drv.arith == MC_ARITH_FIXED) ? MC_DRIVE_KERNEL(&drv)->q.tel.enc_counts : MC_DRIVE_KERNEL(&drv)->f.tel.enc_counts;
}

static void amp_only_in_running(mc_arith_t a)
{
    boot(a);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_DISABLED);
    mc_drive_tick(&drv);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(mc_drive_start(&drv), MC_OK);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_RUNNING);
    assert_true(hal_host_amp_enabled());
    mc_drive_stop(&drv);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_DISABLED);
    assert_false(hal_host_amp_enabled());
}

static void test_amp_only_in_running(void **s)
{
    (void)s;
    amp_only_in_running(MC_ARITH_FLOAT);
    amp_only_in_running(MC_ARITH_FIXED);
}

/* Amplifier fault line: the tick that sees it writes 0 V and turns the
 * amplifier off; later ticks keep reading the encoder. */
static void same_tick_reaction(mc_arith_t a)
{
    boot(a);
    assert_int_equal(mc_drive_start(&drv), MC_OK);
    for (int k = 0; k < 300; ++k) {
        hal_host_set_encoder_counts(-k * 3); /* lagging: a non-zero output */
        mc_drive_tick(&drv);
    }
    assert_int_not_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    hal_host_set_amp_fault(true);
    mc_drive_tick(&drv);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
    assert_int_equal(drv.faults_new & MC_FAULT_AMP, MC_FAULT_AMP);
    assert_int_equal(drv.fault_tick, drv.ticks - 1u);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    /* Telemetry keeps running in FAULT. */
    hal_host_set_encoder_counts(1234);
    mc_drive_tick(&drv);
    assert_int_equal(tel_counts(), 1234);
    /* Latched: no restart, no clear while the line is asserted. */
    assert_int_equal(mc_drive_start(&drv), MC_ERR_STATE);
    assert_int_equal(mc_drive_clear_fault(&drv), MC_ERR_STATE);
    hal_host_set_amp_fault(false);
    mc_drive_tick(&drv);
    assert_int_equal(mc_drive_clear_fault(&drv), MC_OK);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_DISABLED);
    assert_int_equal(mc_drive_start(&drv), MC_OK);
}

static void test_same_tick_reaction(void **s)
{
    (void)s;
    same_tick_reaction(MC_ARITH_FLOAT);
    same_tick_reaction(MC_ARITH_FIXED);
}

/* A tick overrun (a tick was due while one still ran; not injectable in
 * the SIL fault matrix, whose simulated ticks never overrun): found by the
 * next tick's check, which writes 0 V and cuts the amplifier in that same
 * tick; a transient fault, so it clears after the stop. */
static void overrun_same_tick(mc_arith_t a)
{
    boot(a);
    assert_int_equal(mc_drive_start(&drv), MC_OK);
    for (int k = 0; k < 100; ++k) {
        hal_host_set_encoder_counts(-k * 3);
        mc_drive_tick(&drv);
    }
    assert_int_not_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    hal_host_note_overrun();
    mc_drive_tick(&drv);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
    assert_int_equal(mc_drive_latched(&drv), MC_FAULT_OVERRUN);
    assert_int_equal(drv.fault_tick, 100u);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    /* One overrun is one event: the next tick finds nothing new. */
    mc_drive_tick(&drv);
    assert_int_equal(drv.faults_new, 0u);
    assert_int_equal(mc_drive_clear_fault(&drv), MC_OK);
}

static void test_overrun_same_tick(void **s)
{
    (void)s;
    overrun_same_tick(MC_ARITH_FLOAT);
    overrun_same_tick(MC_ARITH_FIXED);
}

/* Command timeout: RAMPING at 0.1 V/tick from the last output, amplifier
 * off and FAULT when it reaches 0; a clear is refused during the ramp, a
 * stop ends it at once. */
static void timeout_ramp(mc_arith_t a, bool stop_midway)
{
    boot(a);
    mc_drive_set_cmd_timeout(&drv, 20u);
    assert_int_equal(mc_drive_start(&drv), MC_OK);
    uint32_t k = 0;
    for (; k < 200u; ++k) {
        hal_host_set_encoder_counts(-(int32_t)k * 3);
        drv.host_alive = true;
        mc_drive_tick(&drv);
    }
    const double u0 = u_v();
    assert_true(fabs(u0) > 0.5);
    int silent = 0;
    while (mc_drive_state(&drv) == MC_SUP_RUNNING && silent < 100) {
        hal_host_set_encoder_counts(-(int32_t)(k++) * 3);
        mc_drive_tick(&drv);
        silent++;
    }
    assert_int_equal(silent, 20);
    assert_int_equal(mc_drive_latched(&drv), MC_FAULT_CMD_TIMEOUT);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_RAMPING);
    assert_true(hal_host_amp_enabled());
    assert_int_equal(mc_drive_clear_fault(&drv), MC_ERR_STATE);
    assert_int_equal(mc_drive_start(&drv), MC_ERR_STATE);
    if (stop_midway) {
        mc_drive_stop(&drv);
        assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
        assert_false(hal_host_amp_enabled());
        assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
        mc_drive_tick(&drv);
        assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
        assert_int_equal(mc_drive_clear_fault(&drv), MC_OK);
        return;
    }
    double prev = fabs(u_v());
    int ramp = 0;
    while (mc_drive_state(&drv) == MC_SUP_RAMPING && ramp < 1000) {
        mc_drive_tick(&drv);
        assert_true(fabs(u_v()) <= prev);
        assert_true(prev - fabs(u_v()) <= 0.1 + 1e-6);
        prev = fabs(u_v());
        ramp++;
    }
    assert_true(ramp >= (int)(fabs(u0) / 0.1) - 2 && ramp <= (int)(fabs(u0) / 0.1) + 2);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    assert_int_equal(mc_drive_clear_fault(&drv), MC_OK);
}

static void test_timeout_ramp(void **s)
{
    (void)s;
    timeout_ramp(MC_ARITH_FLOAT, false);
    timeout_ramp(MC_ARITH_FIXED, false);
    timeout_ramp(MC_ARITH_FLOAT, true);
    timeout_ramp(MC_ARITH_FIXED, true);
}

/* A hard fault during the ramp cuts the amplifier in that tick. */
static void test_hard_fault_ends_ramp(void **s)
{
    (void)s;
    for (int a = 0; a < 2; ++a) {
        boot((mc_arith_t)a);
        mc_drive_set_cmd_timeout(&drv, 5u);
        assert_int_equal(mc_drive_start(&drv), MC_OK);
        for (int k = 0; k < 300 && mc_drive_state(&drv) == MC_SUP_RUNNING; ++k) {
            hal_host_set_encoder_counts(-k * 3);
            drv.host_alive = k < 250;
            mc_drive_tick(&drv);
        }
        assert_int_equal(mc_drive_state(&drv), MC_SUP_RAMPING);
        hal_host_set_amp_fault(true);
        mc_drive_tick(&drv);
        assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
        assert_false(hal_host_amp_enabled());
        assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
        hal_host_set_amp_fault(false);
    }
}

/* The integer checks trip where the float ones do (limits converted from
 * the same integer defaults). */
static void test_fixed_checks_match_float(void **s)
{
    (void)s;
    mc_sup_limits_t l;
    mc_sup_limits_default(&l, 90000u);
    assert_int_equal(l.jump_counts, 900);
    mcq_supchk_t q;
    assert_int_equal(mcq_supchk_init(&q, &l, 90000u), MC_OK);
    const double cpr_per_rad = 90000.0 / (2.0 * 3.14159265358979);
    assert_true(fabs((double)q.following_limit_counts - 2.0 * cpr_per_rad) <= 0.5);
    /* rounding (0.5) + the 2 pi approximation of mcq_supchk.c (5e-8 relative) */
    assert_true(fabs((double)q.pos_max_counts - 100.0 * cpr_per_rad) <= 0.6);
    assert_true(fabs((double)q.overspeed_q8 / 256.0 - 40.0 * cpr_per_rad) <= 0.05);
    assert_int_equal(q.stale_u_q24, 25165824); /* 1.5 V */

    bool hard = false;
    struct {
        int32_t enc_counts;
        int64_t theta_ref_q16;
        int32_t omega_est_q8;
        int32_t u_cmd_q24;
    } in = {0};
    /* Following: just inside, then just outside the limit. */
    in.theta_ref_q16 = (int64_t)q.following_limit_counts * 65536;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), 0);
    in.theta_ref_q16 += 1;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), MC_FAULT_FOLLOWING);
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, false, &hard), 0); /* only while driving */
    in.theta_ref_q16 = 0;
    /* Over-speed, saturated Q24 output (the "out of range" of the fixed path). */
    in.omega_est_q8 = q.overspeed_q8 + 1;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), MC_FAULT_OVERSPEED);
    /* On the magnitude: backwards too; the limit itself is allowed. */
    in.omega_est_q8 = -(q.overspeed_q8 + 1);
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), MC_FAULT_OVERSPEED);
    in.omega_est_q8 = -q.overspeed_q8;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), 0);
    in.omega_est_q8 = q.overspeed_q8;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard), 0);
    in.omega_est_q8 = 0;
    in.u_cmd_q24 = INT32_MAX;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard) & MC_FAULT_NONFINITE,
                     MC_FAULT_NONFINITE);
    /* Stale: driven hard at exactly 1.5 V, not below. */
    in.u_cmd_q24 = q.stale_u_q24;
    (void)mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard);
    assert_true(hard);
    in.u_cmd_q24 = q.stale_u_q24 - 1;
    (void)mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, true, &hard);
    assert_false(hard);
    /* Position window. */
    in.enc_counts = q.pos_max_counts + 1;
    assert_int_equal(mcq_supchk_step(&q, in.enc_counts, in.theta_ref_q16, in.omega_est_q8, in.u_cmd_q24, false, &hard), MC_FAULT_POS_LIMIT);
}

/* The float path's non-finite check: NaN, +inf and -inf in each of the
 * four values raise it (and only it among the numeric faults' own bit),
 * finite values however large do not (they raise their own faults), and
 * |u| = 1000 V is allowed, just above is not. */
static void test_float_nonfinite_each_input(void **s)
{
    (void)s;
    mc_sup_limits_t l;
    mc_sup_limits_default(&l, 90000u);
    mc_supchk_t k;
    assert_int_equal(mc_supchk_init(&k, &l), MC_OK);
    bool hard = false;
    const float bad[] = {NAN, INFINITY, -INFINITY};
    for (int which = 0; which < 4; ++which) {
        for (size_t b = 0; b < 3; ++b) {
            float v[4] = {0.5f, 0.5f, 1.0f, 2.0f};
            v[which] = bad[b];
            const uint16_t f = mc_supchk_step(&k, v[0], v[1], v[2], v[3], true, &hard);
            assert_int_equal(f & MC_FAULT_NONFINITE, MC_FAULT_NONFINITE);
        }
        float big[4] = {0.5f, 0.5f, 1.0f, 2.0f};
        big[which] = (which == 3) ? 1000.0f : 3.0e38f;
        const uint16_t f = mc_supchk_step(&k, big[0], big[1], big[2], big[3], true, &hard);
        assert_int_equal(f & MC_FAULT_NONFINITE, 0);
    }
    /* two huge finite values whose differences are finite: still finite */
    assert_int_equal(mc_supchk_step(&k, 3.0e38f, -3.0e38f, 3.0e38f, 0.0f, false, &hard) &
                         MC_FAULT_NONFINITE,
                     0);
    assert_int_equal(mc_supchk_step(&k, 0.0f, 0.0f, 0.0f, -1000.0f, false, &hard), 0);
    assert_int_equal(mc_supchk_step(&k, 0.0f, 0.0f, 0.0f, 1000.0001f, false, &hard),
                     MC_FAULT_NONFINITE);
    assert_int_equal(mc_supchk_step(&k, 0.0f, 0.0f, 0.0f, -1000.0001f, false, &hard),
                     MC_FAULT_NONFINITE);
}

/* The 32-bit form of the checks (mcq_supchk.c) against the rules written
 * out in 64 bits, on random inputs near and across every limit, also with
 * limits of either sign and INT32_MIN inputs. */
static int64_t ref_abs64(int64_t x)
{
    return (x < 0) ? -x : x;
}

static uint16_t ref_supchk(const mcq_supchk_t *k, int32_t c, int64_t ref, int32_t om, int32_t u,
                           bool driving, bool *hard)
{
    uint16_t f = 0u;
    if ((u == INT32_MAX) || (u <= -INT32_MAX) || (ref_abs64(ref) >= (1ll << 47))) {
        f |= MC_FAULT_NONFINITE;
    }
    *hard = ref_abs64((int64_t)u) >= (int64_t)k->stale_u_q24;
    if (driving && (k->following_limit_counts > 0) &&
        (ref_abs64(ref - (int64_t)c * 65536) > (int64_t)k->following_limit_counts * 65536)) {
        f |= MC_FAULT_FOLLOWING;
    }
    if (ref_abs64((int64_t)om) > (int64_t)k->overspeed_q8) {
        f |= MC_FAULT_OVERSPEED;
    }
    if ((c < k->pos_min_counts) || (c > k->pos_max_counts)) {
        f |= MC_FAULT_POS_LIMIT;
    }
    return f;
}

static uint64_t chk_rng = 0x243F6A8885A308D3ull;
static int64_t chk_rnd(void)
{
    chk_rng ^= chk_rng << 13;
    chk_rng ^= chk_rng >> 7;
    chk_rng ^= chk_rng << 17;
    return (int64_t)(chk_rng >> 1);
}

/* Near a value: exactly it, +/-1, or a random value of random size. */
static int64_t near(int64_t v)
{
    const int64_t r = chk_rnd();
    switch (r & 3) {
    case 0:
        return v;
    case 1:
        return v + 1;
    case 2:
        return v - 1;
    default:
        return ((r >> 2) >> (r % 62)) * (((r >> 9) & 1) ? -1 : 1);
    }
}

static int32_t near32(int64_t v)
{
    const int64_t x = near(v);
    return (x > INT32_MAX) ? INT32_MAX : ((x < INT32_MIN) ? INT32_MIN : (int32_t)x);
}

static void test_fixed_checks_32bit_form(void **s)
{
    (void)s;
    mc_sup_limits_t l;
    mc_sup_limits_default(&l, 90000u);
    mcq_supchk_t q0;
    assert_int_equal(mcq_supchk_init(&q0, &l, 90000u), MC_OK);
    for (int n = 0; n < 200000; ++n) {
        mcq_supchk_t q = q0;
        if ((n & 7) == 0) { /* limits of any sign and size, incl. disabled */
            q.following_limit_counts = near32(q0.following_limit_counts);
            q.stale_u_q24 = near32(q0.stale_u_q24);
            q.overspeed_q8 = near32(q0.overspeed_q8);
        }
        const int32_t c = near32(((n & 1) != 0) ? q.pos_max_counts : q.pos_min_counts);
        const int64_t lim = (int64_t)q.following_limit_counts * 65536;
        const int64_t sgn = ((n & 2) != 0) ? 1 : -1;
        int64_t ref = (int64_t)c * 65536 + near(sgn * lim);
        if ((n % 5) == 0) {
            ref = near(sgn * (1ll << 47));
        }
        const int32_t om = near32(sgn * (int64_t)q.overspeed_q8);
        int32_t u = near32(sgn * (int64_t)q.stale_u_q24);
        if ((n % 7) == 0) {
            u = ((n & 8) != 0) ? INT32_MIN : INT32_MAX;
        }
        const bool driving = (n & 4) == 0;
        bool hard = false;
        bool hard_ref = true;
        const uint16_t got = mcq_supchk_step(&q, c, ref, om, u, driving, &hard);
        const uint16_t want = ref_supchk(&q, c, ref, om, u, driving, &hard_ref);
        if ((got != want) || (hard != hard_ref)) {
            fail_msg("n=%d: c=%d ref=%lld om=%d u=%d: got %u/%d want %u/%d", n, c,
                     (long long)ref, om, u, got, hard, want, hard_ref);
        }
    }
}

/* The shared stale count: 50 driven-hard ticks without a count change. */
static void test_stale_after_50_ticks(void **s)
{
    (void)s;
    for (int a = 0; a < 2; ++a) {
        boot((mc_arith_t)a);
        mc_sup_limits_t l = drv.lim;
        l.following_urad = 0; /* the frozen shaft would trip it first */
        assert_int_equal(mc_drive_set_limits(&drv, &l), MC_OK);
        assert_int_equal(mc_drive_start(&drv), MC_OK);
        hal_host_set_encoder_counts(-20000); /* far behind: full output, no motion */
        int ticks = 0;
        while (mc_drive_state(&drv) == MC_SUP_RUNNING && ticks < 200) {
            drv.host_alive = true;
            mc_drive_tick(&drv);
            ticks++;
        }
        assert_int_equal(mc_drive_latched(&drv) & MC_FAULT_ENC_STALE, MC_FAULT_ENC_STALE);
        assert_true(ticks >= 50 && ticks <= 53);
    }
}

/* Over-speed through the whole drive tick, both arithmetics: the shaft
 * is made to turn at 50 rad/s (716 counts a tick, under the 900-count jump
 * limit, caught long before the 2 rad following limit), forwards and
 * backwards; the fault is found on the same tick in both directions,
 * within the few ticks the 2 ms velocity low-pass takes to pass 40 rad/s. */
static int overspeed_tick(mc_arith_t a, int32_t dir)
{
    boot(a);
    assert_int_equal(mc_drive_start(&drv), MC_OK);
    const int32_t step = 716 * dir; /* 50 rad/s at 90000 counts/rev, 1 ms */
    int k = 0;
    while (mc_drive_state(&drv) == MC_SUP_RUNNING && k < 100) {
        k++;
        hal_host_set_encoder_counts(step * k);
        drv.host_alive = true;
        mc_drive_tick(&drv);
    }
    assert_int_equal(mc_drive_latched(&drv), MC_FAULT_OVERSPEED);
    assert_int_equal(mc_drive_state(&drv), MC_SUP_FAULT);
    assert_false(hal_host_amp_enabled());
    assert_int_equal(hal_host_dac_code(), MC_DAC_CODE_ZERO);
    return k;
}

static void test_overspeed_both_directions(void **s)
{
    (void)s;
    for (int a = 0; a < 2; ++a) {
        const int fwd = overspeed_tick((mc_arith_t)a, 1);
        const int back = overspeed_tick((mc_arith_t)a, -1);
        assert_true(fwd >= 2 && fwd <= 10);
        assert_int_equal(back, fwd);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_amp_only_in_running),
        cmocka_unit_test(test_same_tick_reaction),
        cmocka_unit_test(test_overrun_same_tick),
        cmocka_unit_test(test_timeout_ramp),
        cmocka_unit_test(test_hard_fault_ends_ramp),
        cmocka_unit_test(test_fixed_checks_match_float),
        cmocka_unit_test(test_fixed_checks_32bit_form),
        cmocka_unit_test(test_stale_after_50_ticks),
        cmocka_unit_test(test_overspeed_both_directions),
        cmocka_unit_test(test_float_nonfinite_each_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
