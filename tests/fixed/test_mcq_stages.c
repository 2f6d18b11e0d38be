/* SPDX-License-Identifier: MIT */
/* mcq_config, mcq_smc gains, mcq_vel, mcq_traj against double arithmetic. */
#include <setjmp.h>
#include <stdlib.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <math.h>
#include <cmocka.h>

#define TEST_PI 3.14159265358979323846

#include "mc_vel.h"
#include "mcq_config.h"
#include "mcq_pid.h"
#include "mcq_smc.h"
#include "mcq_traj.h"
#include "mcq_vel.h"

static void test_config_ranges(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    assert_int_equal(mcq_config_validate(&c), MC_OK);
    assert_int_equal(mcq_config_validate(NULL), MC_ERR_NULL);
    /* One field at a time just outside its documented range. */
    struct {
        uint32_t *field;
        uint32_t bad;
    } cases[] = {
        {&c.design_j_nkgm2, 0u},         {&c.design_j_nkgm2, 100000001u},
        {&c.k_unm_per_v, 0u},            {&c.v_nnms, 1000000001u},
        {&c.gear_ratio_milli, 999u},     {&c.lambda_mrad_s, 2000001u},
        {&c.rho_mv, 100001u},            {&c.gamma_urad_s, 0u},
        {&c.vel_tau_us, 1000001u},       {&c.traj_duration_ms, 0u},
        {&c.enc_counts_per_rev, 524289u}, {&c.u_limit_mv, 10001u},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        mcq_config_default(&c);
        *cases[i].field = cases[i].bad;
        assert_int_equal(mcq_config_validate(&c), MC_ERR_RANGE);
    }
    mcq_config_default(&c);
    c.traj_amplitude_urad = -1000000001;
    assert_int_equal(mcq_config_validate(&c), MC_ERR_RANGE);
}

static void test_smc_gains(void **state)
{
    (void)state;
    const uint32_t js[] = {3435u, 68700u, 1374000u, 1500000u}; /* to the schema maximum, 1.5e-3 */
    const uint32_t lambdas[] = {10000u, 30000u, 500000u};      /* the schema's 10 .. 500 rad/s */
    const uint32_t cprs[] = {4096u, 90000u, 524288u};
    for (size_t a = 0; a < 4; ++a) {
        for (size_t b = 0; b < 3; ++b) {
            for (size_t d = 0; d < 3; ++d) {
                mcq_config_t c;
                mcq_config_default(&c);
                c.design_j_nkgm2 = js[a];
                c.lambda_mrad_s = lambdas[b];
                c.enc_counts_per_rev = cprs[d];
                mcq_smc_t g;
                assert_int_equal(mcq_smc_init(&g, &c), MC_OK);
                const double lam = c.lambda_mrad_s * 1e-3;
                const double keq = c.gear_ratio_milli * 1e-3 *
                                   (c.v_nnms * 1e-9 - lam * c.design_j_nkgm2 * 1e-9) /
                                   (c.k_unm_per_v * 1e-6);
                const double rpc = 2.0 * TEST_PI / c.enc_counts_per_rev;
                assert_true(fabs(g.lambda_q20 - lam * 1048576.0) <= 0.5);
                assert_true(fabs((double)g.gamma_q16 -
                                 c.gamma_urad_s * 1e-6 / rpc * 65536.0) <= 1.0);
                assert_true(fabs((double)g.k_eq_nv_s_rad - keq * 1e9) <= 1.0);
                /* kc: within 1 LSB of Q48 plus k_eq's 0.5e-9 rounding. */
                const double kc = keq * rpc * 281474976710656.0;
                assert_true(fabs((double)g.kc_q48 - kc) <= 1.0 + 1e-13 * fabs(kc) + 0.5e-9 * rpc * 2.9e14);
                assert_int_equal(g.rho_q24, (int32_t)llround(2.5 * 16777216.0));
            }
        }
    }
}

static void test_smc_rejects_overflow(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    /* The schema's extremes (n 1000, k 1 uN m/V, lambda 500 rad/s, J_a
     * 1.5e-3 kg m^2) keep k_eq = n (v - lambda J) / k = 7.5e17 nV s/rad below
     * 2^60: it fits. */
    c.gear_ratio_milli = 1000000u;
    c.k_unm_per_v = 1u;
    c.lambda_mrad_s = 500000u;
    c.design_j_nkgm2 = 1500000u;
    assert_int_equal(mcq_config_validate(&c), MC_OK);
    mcq_smc_t g = {0};
    g.rho_q24 = 12345;
    assert_int_equal(mcq_smc_init(&g, &c), MC_ERR_RANGE); /* kc, below, does not fit */
    assert_int_equal(g.rho_q24, 12345); /* untouched */
    /* k_eq fits but kc = k_eq 2 pi / cpr in Q48 does not, at 4 counts/rev. */
    mcq_config_default(&c);
    c.k_unm_per_v = 1u;
    c.enc_counts_per_rev = 4u;
    c.design_j_nkgm2 = 1500000u;
    c.lambda_mrad_s = 500000u;
    assert_int_equal(mcq_config_validate(&c), MC_OK);
    assert_int_equal(mcq_smc_init(&g, &c), MC_ERR_RANGE);
}

static void test_vel(void **state)
{
    (void)state;
    mcq_config_t qc;
    mcq_config_default(&qc);
    mcq_vel_t v;
    assert_int_equal(mcq_vel_init(&v, &qc), MC_OK);
    assert_int_equal(v.alpha_q30, (int32_t)llround(1073741824.0 / 3.0));
    /* Constant rate across the int32 wrap: converges to 14 * 1000 * 256. */
    int32_t c = INT32_MAX - 300;
    assert_int_equal(mcq_vel_step(&v, c), 0);
    for (int k = 0; k < 200; ++k) {
        c = (int32_t)((uint32_t)c + 14u);
        (void)mcq_vel_step(&v, c);
    }
    assert_true(c < 0); /* wrapped */
    assert_true(abs(v.omega_q8 - 14 * 1000 * 256) <= 2);
    /* Against a double filter on a ragged count sequence. */
    mcq_vel_reset(&v);
    double w = 0.0;
    int32_t prev = 0;
    double worst = 0.0;
    for (int k = 0; k < 5000; ++k) {
        const int32_t cnt = (int32_t)llround(3000.0 * sin(k * 0.01) + (k % 7) - 3);
        const int32_t q = mcq_vel_step(&v, cnt);
        if (k > 0) {
            w += (1.0 / 3.0) * ((cnt - prev) * 1000.0 - w);
        }
        prev = cnt;
        worst = fmax(worst, fabs(q / 256.0 - w));
    }
    print_message("vel: max |omega_fixed - omega_double| = %.4f counts/s\n", worst);
    assert_true(worst <= 1.5 / 256.0 * 3.0); /* 0.5/alpha LSB documented, x3 margin */
}

/* The filter step in 32-bit words against its 64-bit statement
 * (omega + round(diff alpha / 2^30), half away from zero, saturated), over
 * random count sequences with steps of every size up to the int32 wrap
 * and time constants from 0 (alpha = 1) to 0.1 s (the schema's range). */
static void test_vel_bit_exact(void **state)
{
    (void)state;
    uint64_t x = 0x2545F4914F6CDD1Dull;
    const uint32_t taus[] = {0u, 1u, 999u, 2000u, 12345u, 100000u}; /* the range: 0 .. 0.1 s */
    for (size_t i = 0; i < sizeof taus / sizeof taus[0]; ++i) {
        mcq_config_t c;
        mcq_config_default(&c);
        c.vel_tau_us = taus[i];
        mcq_vel_t v;
        assert_int_equal(mcq_vel_init(&v, &c), MC_OK);
        int32_t counts = 0;
        int32_t om = 0;
        (void)mcq_vel_step(&v, counts);
        for (int k = 0; k < 100000; ++k) {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            const int32_t dc = (int32_t)(uint32_t)(x >> 32) >> (unsigned)(x % 32u);
            const int32_t next = (int32_t)((uint32_t)counts + (uint32_t)dc);
            const int64_t raw = (int64_t)(int32_t)((uint32_t)next - (uint32_t)counts) * 256000;
            const int32_t raw32 = (raw > INT32_MAX) ? INT32_MAX : ((raw < INT32_MIN) ? INT32_MIN : (int32_t)raw);
            const __int128 d = (__int128)raw32 - om;
            const __int128 m = ((d < 0) ? -d : d) * v.alpha_q30 + ((__int128)1 << 29);
            const __int128 st = (d < 0) ? -(m >> 30) : (m >> 30);
            const __int128 want = om + st;
            om = (want > INT32_MAX) ? INT32_MAX : ((want < INT32_MIN) ? INT32_MIN : (int32_t)want);
            counts = next;
            const int32_t got = mcq_vel_step(&v, counts);
            if (got != om) {
                fail_msg("tau %u tick %d: got %d want %d", taus[i], k, got, om);
            }
        }
    }
}

static void test_traj_move(void **state)
{
    (void)state;
    mcq_traj_t t;
    const int32_t c0 = 2000000000; /* multi-turn start: 22,000 turns */
    assert_int_equal(mcq_traj_start(&t, MC_TRAJ_MOVE, c0, 1000000, 1000u, 90000u), MC_OK);
    const double a_counts = 1.0 / (2.0 * TEST_PI / 90000.0);
    double worst_th = 0.0, worst_w = 0.0, worst_a = 0.0;
    for (uint32_t k = 0; k <= 1100u; ++k) {
        const mcq_ref_t r = mcq_traj_step(&t);
        const double x = k >= 1000u ? 1.0 : k / 1000.0;
        const double p = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
        const double dp = x * x * (30.0 + x * (-60.0 + 30.0 * x));
        const double th = ((double)c0 + a_counts * p) * 65536.0;
        worst_th = fmax(worst_th, fabs((double)r.theta_q16 - th));
        worst_w = fmax(worst_w, fabs(r.omega_q8 - a_counts * dp * 256.0));
        const double ddp = k >= 1000u ? 0.0 : x * (60.0 + x * (-180.0 + 120.0 * x));
        worst_a = fmax(worst_a, fabs(r.alpha_q4 - a_counts * ddp * 16.0));
    }
    print_message("traj move: max alpha* err %.3f Q4 LSB\n", worst_a);
    assert_true(worst_a <= 1.0);
    print_message("traj move: max err %.3f Q16 LSB (theta*), %.3f Q8 LSB (omega*)\n", worst_th,
                  worst_w);
    /* documented |p error| < 1.5 LSB of Q30, plus 0.5 LSB rounding of A
     * (times p <= 1) and 0.5 LSB of the product */
    assert_true(worst_th <= 1.0 + a_counts * 65536.0 * 1.5 / 1073741824.0);
    assert_true(worst_w <= 1.0);
    assert_int_equal(mcq_traj_done(&t), 1);
    /* Rejected: 1000 rad in 1 ms needs omega* beyond the Q8 format. */
    assert_int_equal(mcq_traj_start(&t, MC_TRAJ_MOVE, 0, 1000000000, 1u, 90000u), MC_ERR_RANGE);
}

/* The documented p bound over the whole range of durations, where the
 * rounding of x and of round(2^k / N) matter most (long moves), at a
 * large amplitude (2^36 Q16 = 2^20 counts) so that p's error dominates. */
static void test_traj_move_long(void **state)
{
    (void)state;
    const uint32_t ns[] = {1000u, 1001u, 4096u, 65537u, 1000000u, 3600000u};
    const int64_t amp = 1ll << 36;
    const double lsb_q16_per_p_lsb = (double)amp / 1073741824.0;
    double worst_p = 0.0;
    for (size_t i = 0; i < sizeof ns / sizeof ns[0]; ++i) {
        mcq_traj_t t;
        assert_int_equal(mcq_traj_start_q16(&t, MC_TRAJ_MOVE, 0, amp, ns[i]), MC_OK);
        const uint32_t stride = ns[i] / 4000u + 1u;
        for (uint32_t k = 0; k <= ns[i]; ++k) {
            const mcq_ref_t r = mcq_traj_step(&t);
            if ((k % stride) != 0u && k != ns[i] / 2u && k + 1u != ns[i]) {
                continue;
            }
            const double x = (double)k / (double)ns[i];
            const double p = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
            const double e = fabs((double)r.theta_q16 - (double)amp * p) - 0.5; /* product rounding */
            worst_p = fmax(worst_p, e / lsb_q16_per_p_lsb);
        }
    }
    print_message("traj move, N up to 3.6e6: max p error %.3f LSB of Q30\n", worst_p);
    assert_true(worst_p < 1.5); /* documented in mcq_traj.h */
}

static void test_traj_start_q16(void **state)
{
    (void)state;
    mcq_traj_t t;
    const int64_t from = 809061; /* 12345.5 counts in Q16 (+ 29 LSB) */
    const int64_t amp = -65552401; /* -1000.25 counts */
    assert_int_equal(mcq_traj_start_q16(&t, MC_TRAJ_MOVE, from, amp, 400u), MC_OK);
    mcq_ref_t r = mcq_traj_step(&t);
    assert_true(r.theta_q16 == from);
    for (int k = 0; k < 400; ++k) {
        r = mcq_traj_step(&t);
    }
    assert_true(r.theta_q16 == from + amp);
    assert_int_equal(r.omega_q8, 0);
    assert_int_equal(mcq_traj_start_q16(&t, MC_TRAJ_MOVE, 0, 1ll << 47, 400u), MC_ERR_RANGE);
    assert_int_equal(mcq_traj_start_q16(&t, MC_TRAJ_MOVE, -(1ll << 47), 0, 400u), MC_ERR_RANGE);
    assert_int_equal(mcq_traj_start_q16(&t, MC_TRAJ_MOVE, 0, 0, 0u), MC_ERR_RANGE);
}

/* PID gains against double, and steps against a double mc_pid model. */
static void test_pid(void **state)
{
    (void)state;
    mcq_config_t c;
    mcq_config_default(&c);
    c.ctrl_mode = MC_CTRL_PID;
    c.design_j_nkgm2 = 687000u; /* delta = 10 */
    mcq_pid_t p;
    assert_int_equal(mcq_pid_init(&p, &c), MC_OK);
    const double rpc = 2.0 * TEST_PI / 90000.0;
    const double jnk = 687000e-9 * 50.0 / 0.21, vnk = 1.041e-3 * 50.0 / 0.21;
    const double kpv = 150.0 * jnk, kit = kpv * 1e-3 / 0.027;
    const double q48 = 281474976710656.0;
    /* Each gain is exactly rounded in 1e-9 units first (kp_vel and ki T
     * from already rounded ones: < 1 unit), then to Q48 (1 LSB). */
    const double tol = 1.0 + 1e-9 * rpc * q48;
    assert_true(fabs((double)p.kff_a_q48 - jnk * rpc * q48) <= tol);
    assert_true(fabs((double)p.kff_v_q48 - vnk * rpc * q48) <= tol);
    assert_true(fabs((double)p.kp_vel_q48 - kpv * rpc * q48) <= 150.0 * tol);
    assert_true(fabs((double)p.ki_t_q48 - kit * rpc * q48) <= 150.0 * tol);
    /* 3000 steps: a slow ramp of the reference against a sticking shaft,
     * through saturation and back (anti-windup), against double. */
    double integ = 0.0, worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
        const double thr = 0.002 * k * (k < 1500 ? 1.0 : -1.0) + (k < 1500 ? 0.0 : 6.0);
        const double wr = (k < 1500 ? 2.0 : -2.0), ar = 0.0;
        const int32_t meas = (int32_t)(k / 3);
        const int32_t w_q8 = (k % 7) * 256;
        mcq_ctrl_in_t in;
        in.theta_ref_q16 = llround(thr / rpc * 65536.0);
        in.omega_ref_q8 = (int32_t)llround(wr / rpc * 256.0);
        in.alpha_ref_q4 = 0;
        in.theta_meas_counts = meas;
        in.omega_est_q8 = w_q8;
        const mcq_ctrl_out_t o = mcq_pid_step(&p, &in);
        const double th = in.theta_ref_q16 / 65536.0 * rpc, wrq = in.omega_ref_q8 / 256.0 * rpc;
        const double ew = wrq + 30.0 * (th - meas * rpc) - w_q8 / 256.0 * rpc;
        const double pre = jnk * ar + vnk * wrq + kpv * ew;
        integ += kit * ew;
        const double hi = 10.0 - pre, lo = -10.0 - pre;
        if (integ > hi) {
            integ = hi > 0.0 ? hi : 0.0;
        } else if (integ < lo) {
            integ = lo < 0.0 ? lo : 0.0;
        }
        double u = pre + integ;
        u = u > 10.0 ? 10.0 : (u < -10.0 ? -10.0 : u);
        worst = fmax(worst, fabs(o.u_q24 / 16777216.0 - u));
    }
    print_message("pid: max |u_fixed - u_double| = %.3g V over 3000 steps\n", worst);
    assert_true(worst <= 0.05 * 20.0 / 65536.0); /* 0.05 DAC LSB */
}

/* Without alpha*: theta* and omega* bit-identical to the full reference,
 * alpha* 0; with it, everything identical (move and sine, both signs, a
 * short and a long duration, through the end of the move). */
static void test_traj_ref_sel(void **state)
{
    (void)state;
    const struct {
        mc_traj_kind_t kind;
        int32_t amp_urad;
        uint32_t dur_ms;
    } cases[] = {{MC_TRAJ_MOVE, 1000000, 1000u}, {MC_TRAJ_MOVE, -3000000, 37u},
                 {MC_TRAJ_SINE, -2000000, 2000u}, {MC_TRAJ_SINE, 500000, 333u},
                 {MC_TRAJ_HOLD, 0, 1u}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        mcq_traj_t t;
        assert_int_equal(mcq_traj_start(&t, cases[i].kind, 12345, cases[i].amp_urad,
                                        cases[i].dur_ms, 90000u),
                         MC_OK);
        int nonzero_alpha = 0;
        for (uint32_t k = 0; k < cases[i].dur_ms + 5u; ++k) {
            const mcq_ref_t full = mcq_traj_ref(&t);
            const mcq_ref_t with = mcq_traj_ref_sel(&t, true);
            const mcq_ref_t pv = mcq_traj_ref_sel(&t, false);
            assert_true(full.theta_q16 == pv.theta_q16);
            assert_int_equal(full.omega_q8, pv.omega_q8);
            assert_int_equal(pv.alpha_q4, 0);
            assert_true(full.theta_q16 == with.theta_q16);
            assert_int_equal(full.omega_q8, with.omega_q8);
            assert_int_equal(full.alpha_q4, with.alpha_q4);
            nonzero_alpha += (full.alpha_q4 != 0) ? 1 : 0;
            mcq_traj_advance(&t);
        }
        if (cases[i].kind != MC_TRAJ_HOLD) {
            assert_true(nonzero_alpha > 0); /* the comparison saw a real alpha* */
        }
    }
}

static void test_traj_sine(void **state)
{
    (void)state;
    mcq_traj_t t;
    assert_int_equal(mcq_traj_start(&t, MC_TRAJ_SINE, -5, -2000000, 2000u, 90000u), MC_OK);
    const double half = -1.0 / (2.0 * TEST_PI / 90000.0); /* A/2 in counts */
    double worst_th = 0.0, worst_w = 0.0;
    for (uint32_t k = 0; k < 5000u; ++k) {
        const mcq_ref_t r = mcq_traj_step(&t);
        const double ph = 2.0 * TEST_PI * (double)(k % 2000u) / 2000.0;
        const double th = (-5.0 + half * (1.0 - cos(ph))) * 65536.0;
        const double w = half * (2.0 * TEST_PI / 2.0) * sin(ph) * 256.0;
        const double acc = half * TEST_PI * TEST_PI * cos(ph) * 16.0;
        assert_true(fabs(r.alpha_q4 - acc) <= 1.0);
        worst_th = fmax(worst_th, fabs((double)r.theta_q16 - th));
        worst_w = fmax(worst_w, fabs(r.omega_q8 - w));
    }
    print_message("traj sine: max err %.3f Q16 LSB (theta*), %.3f Q8 LSB (omega*)\n", worst_th,
                  worst_w);
    /* sin/cos <= 8 LSB of Q30 times A/2, plus rounding */
    assert_true(worst_th <= 2.0 + fabs(half) * 65536.0 * 8.0 / 1073741824.0);
    assert_true(worst_w <= 1.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_config_ranges), cmocka_unit_test(test_smc_gains),
        cmocka_unit_test(test_smc_rejects_overflow), cmocka_unit_test(test_vel),
        cmocka_unit_test(test_traj_move), cmocka_unit_test(test_traj_move_long),
        cmocka_unit_test(test_traj_start_q16),
        cmocka_unit_test(test_traj_sine), cmocka_unit_test(test_pid),
        cmocka_unit_test(test_traj_ref_sel), cmocka_unit_test(test_vel_bit_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
