/* SPDX-License-Identifier: MIT */
/* Unit tests of the RH-8D plant model and the encoder model. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "mc_test.h"
#include "encoder.h"
#include "rh8d_plant.h"

static plant_t make_plant(double xi_nm, uint32_t substeps)
{
    plant_params_t p;
    plant_params_default(&p);
    p.xi_nm = xi_nm;
    p.substeps = substeps;
    plant_t pl;
    assert_int_equal(plant_init(&pl, &p), 0);
    return pl;
}

static void test_rejects_bad_params(void **state)
{
    (void)state;
    plant_params_t p;
    plant_params_default(&p);
    plant_t pl;
    p.j_kg_m2 = 0.0;
    assert_int_equal(plant_init(&pl, &p), -1);
    plant_params_default(&p);
    p.v_nm_s = NAN;
    assert_int_equal(plant_init(&pl, &p), -1);
    plant_params_default(&p);
    p.substeps = 0u;
    assert_int_equal(plant_init(&pl, &p), -1);
    plant_params_default(&p);
    assert_int_equal(plant_init(&pl, &p), 0);
    assert_int_equal(plant_set_inertia(&pl, -1.0), -1);
}

/* At rest the shaft sticks while |k u| <= xi (0.567 V) and breaks away in the
 * direction of u otherwise. */
static void test_stiction_and_breakaway(void **state)
{
    (void)state;
    plant_t pl = make_plant(0.119, 1u);
    for (int i = 0; i < 1000; ++i) {
        plant_step(&pl, 0.56, 1e-3);
    }
    assert_true(pl.theta_rad == 0.0 && pl.omega_rad_s == 0.0);
    for (int i = 0; i < 1000; ++i) {
        plant_step(&pl, -0.56, 1e-3);
    }
    assert_true(pl.theta_rad == 0.0 && pl.omega_rad_s == 0.0);
    plant_step(&pl, 0.6, 1e-3);
    assert_true(pl.omega_rad_s > 0.0 && pl.theta_rad > 0.0);
    pl = make_plant(0.119, 1u);
    plant_step(&pl, -0.6, 1e-3);
    assert_true(pl.omega_rad_s < 0.0 && pl.theta_rad < 0.0);
}

/* Friction-free, constant u: w(t) = w_inf (1 - e^{-at}), w_inf = b u / a,
 * theta(t) = w_inf (t - (1 - e^{-at})/a). */
static void test_friction_free_analytic(void **state)
{
    (void)state;
    plant_t pl = make_plant(0.0, 1u);
    const double a = 1.041e-3 / 6.87e-5;
    const double b = 0.21 / (6.87e-5 * 50.0);
    const double u = 3.0;
    for (int i = 0; i < 2000; ++i) {
        plant_step(&pl, u, 1e-3);
    }
    const double t = 2.0;
    const double w_inf = b * u / a;
    const double th = w_inf * (t - (1.0 - exp(-a * t)) / a);
    assert_double_near(pl.omega_rad_s, w_inf * (1.0 - exp(-a * t)), 1e-10);
    assert_double_near(pl.theta_rad, th, 1e-10);
}

/* Coasting from 1 rad/s with u = 0: stops exactly at t0 = ln(1 + a w0/mu)/a,
 * after (w0 - mu t0)/a, and then stays at rest: no chatter through zero. */
static void test_coast_to_stop_no_chatter(void **state)
{
    (void)state;
    plant_t pl = make_plant(0.119, 1u);
    pl.omega_rad_s = 1.0;
    const double a = 1.041e-3 / 6.87e-5;
    const double mu = 0.119 / (6.87e-5 * 50.0);
    const double t0 = log(1.0 + a * 1.0 / mu) / a;
    const double dist = (1.0 - mu * t0) / a;
    int sign_changes = 0;
    double prev_w = pl.omega_rad_s;
    for (int i = 0; i < 500; ++i) {
        plant_step(&pl, 0.0, 1e-3);
        if (pl.omega_rad_s * prev_w < 0.0) {
            sign_changes++;
        }
        if (pl.omega_rad_s != 0.0) {
            prev_w = pl.omega_rad_s;
        }
    }
    assert_int_equal(sign_changes, 0);
    assert_true(pl.omega_rad_s == 0.0);
    assert_double_near(pl.theta_rad, dist, 1e-12);
}

/* Reversal with a strong opposite input: one zero crossing, then motion in
 * the direction of u. */
static void test_reversal_breaks_away_once(void **state)
{
    (void)state;
    plant_t pl = make_plant(0.119, 1u);
    pl.omega_rad_s = 2.0;
    int sign_changes = 0;
    double prev_w = pl.omega_rad_s;
    for (int i = 0; i < 300; ++i) {
        plant_step(&pl, -5.0, 1e-3);
        if (pl.omega_rad_s * prev_w < 0.0) {
            sign_changes++;
        }
        if (pl.omega_rad_s != 0.0) {
            prev_w = pl.omega_rad_s;
        }
    }
    assert_int_equal(sign_changes, 1);
    assert_true(pl.omega_rad_s < 0.0);
}

static void test_amplifier_saturates(void **state)
{
    (void)state;
    plant_t p1 = make_plant(0.119, 1u);
    plant_t p2 = make_plant(0.119, 1u);
    for (int i = 0; i < 100; ++i) {
        plant_step(&p1, 10.0, 1e-3);
        plant_step(&p2, 25.0, 1e-3);
    }
    assert_true(p1.theta_rad == p2.theta_rad);
    /* The same on the negative side: -25 V is -10 V (not +10 V). */
    plant_t n1 = make_plant(0.119, 1u);
    plant_t n2 = make_plant(0.119, 1u);
    for (int i = 0; i < 100; ++i) {
        plant_step(&n1, -10.0, 1e-3);
        plant_step(&n2, -25.0, 1e-3);
    }
    assert_true(n1.theta_rad < 0.0);
    assert_true(n1.theta_rad == n2.theta_rad);
    plant_step(&p2, NAN, 1e-3); /* NaN input acts as 0 V, never propagates */
    assert_false(isnan(p2.theta_rad));
}

/* Halving (and quartering) the integration step changes the trajectory of a
 * stick-slip-rich voltage profile by less than 1e-6 rad. */
static void test_step_halving(void **state)
{
    (void)state;
    plant_t p1 = make_plant(0.119, 1u);
    plant_t p2 = make_plant(0.119, 2u);
    plant_t p8 = make_plant(0.119, 8u);
    double worst = 0.0;
    for (int i = 0; i < 4000; ++i) {
        const double t = 1e-3 * i;
        /* sine + square: many reversals, stops, stick phases and breakaways */
        const double u = 2.0 * sin(6.0 * t) + ((i / 250) % 2 == 0 ? 0.7 : -0.7);
        plant_step(&p1, u, 1e-3);
        plant_step(&p2, u, 1e-3);
        plant_step(&p8, u, 1e-3);
        worst = fmax(worst, fabs(p1.theta_rad - p2.theta_rad));
        worst = fmax(worst, fabs(p2.theta_rad - p8.theta_rad));
    }
    print_message("step halving: worst |dtheta| = %.3e rad\n", worst);
    assert_true(worst < 1e-6);
    assert_true(fabs(p1.theta_rad) > 0.01); /* the profile really moved it */
}

static void test_payload_inertia(void **state)
{
    (void)state;
    plant_t p1 = make_plant(0.0, 1u);
    plant_t p10 = make_plant(0.0, 1u);
    assert_int_equal(plant_set_inertia(&p10, 10.0 * 6.87e-5), 0);
    plant_step(&p1, 1.0, 1e-4);
    plant_step(&p10, 1.0, 1e-4);
    /* At t -> 0 the acceleration is b u, inversely proportional to J. */
    assert_double_near(p1.omega_rad_s / p10.omega_rad_s, 10.0, 0.01);
}

static void test_encoder_quantisation_and_noise(void **state)
{
    (void)state;
    encoder_t e;
    assert_int_equal(encoder_init(&e, 90000u, 0.0, 1u), 0);
    const double q = 6.283185307179586 / 90000.0;
    assert_int_equal(encoder_read(&e, 0.0), 0);
    assert_int_equal(encoder_read(&e, 0.99 * q), 0);
    assert_int_equal(encoder_read(&e, 1.01 * q), 1);
    assert_int_equal(encoder_read(&e, -0.01 * q), -1);
    assert_int_equal(encoder_read(&e, 1.0), (int32_t)floor(1.0 / q));
    /* The inline reading (|c| < 2^31) and the general one agree on both
     * sides of the int32 range, and both saturate beyond it. */
    const double rpc = e.rad_per_count;
    const double cs[] = {2147483646.5, 2147483647.25, -2147483647.5, -2147483646.75, -0.5, 3.0e9,
                         -3.0e9, 12345.999, -12345.001};
    for (unsigned i = 0; i < sizeof cs / sizeof cs[0]; ++i) {
        const double th = cs[i] * rpc;
        const double c = th / rpc;
        const double fl = floor(c);
        const int32_t want = fl > 2147483647.0    ? INT32_MAX
                             : fl < -2147483648.0 ? INT32_MIN
                                                  : (int32_t)fl;
        assert_int_equal(encoder_read(&e, th), want);
        assert_int_equal(encoder_read_any(&e, th), want);
    }
    assert_int_equal(encoder_init(&e, 2u, 0.0, 1u), -1);
    assert_int_equal(encoder_init(&e, 1000u, -1.0, 1u), -1);

    encoder_t n1;
    encoder_t n2;
    assert_int_equal(encoder_init(&n1, 90000u, 1.0, 42u), 0);
    assert_int_equal(encoder_init(&n2, 90000u, 1.0, 42u), 0);
    double acc = 0.0;
    double acc2 = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
        const double th = 0.5 * q + 100.0 * q; /* mid-count: noise only */
        const int32_t c1 = encoder_read(&n1, th);
        assert_int_equal(c1, encoder_read(&n2, th)); /* same seed, same draw */
        const double d = (double)c1 - 100.0;
        acc += d;
        acc2 += d * d;
    }
    const double mean = acc / n;
    const double rms = sqrt(acc2 / n - mean * mean);
    /* floor(0.5 + N(0,1)) has RMS sqrt(1 + 1/12) ~ 1.04 */
    assert_double_near(rms, 1.04, 0.05);
    assert_double_near(mean, 0.0, 0.05);

    /* The RMS is the configured one (at 1 count RMS a unit-variance draw
     * would pass unscaled): 5 counts RMS gives sqrt(25 + 1/12) ~ 5.01. */
    encoder_t n5;
    assert_int_equal(encoder_init(&n5, 90000u, 5.0, 7u), 0);
    acc = 0.0;
    acc2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const double d = (double)encoder_read(&n5, 100.5 * q) - 100.0;
        acc += d;
        acc2 += d * d;
    }
    const double mean5 = acc / n;
    assert_double_near(sqrt(acc2 / n - mean5 * mean5), 5.01, 0.15);
    assert_double_near(mean5, 0.0, 0.15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rejects_bad_params),
        cmocka_unit_test(test_stiction_and_breakaway),
        cmocka_unit_test(test_friction_free_analytic),
        cmocka_unit_test(test_coast_to_stop_no_chatter),
        cmocka_unit_test(test_reversal_breaks_away_once),
        cmocka_unit_test(test_amplifier_saturates),
        cmocka_unit_test(test_step_halving),
        cmocka_unit_test(test_payload_inertia),
        cmocka_unit_test(test_encoder_quantisation_and_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
