/* SPDX-License-Identifier: MIT */
/*
 * Property test (issue 16): the integer combination and move rules
 * (mcq_config_combination_rule, mcq_config_check_move: the Cortex-M0 and
 * M3 images) against the float ones (mc_config_combination_rule,
 * mc_config_check_move) on random parameter sets: across the schema
 * ranges, around the defaults, and on each rule's boundary (found by
 * bisection on one field, then the neighbouring units). Asserted:
 *   1. the integer rule never accepts what the float rule refuses;
 *   2. where the two differ, and wherever the integer rule refuses, the
 *      set is within the stated margin of a boundary: the rule in long
 *      double with exact decimal constants, tightened by 2 x 2^-14
 *      (mcq_config.h MCQ_CFG_MARGIN_SHIFT), refuses it too;
 *   3. the draws exercise the boundaries (enough sets within the margin)
 *      and both outcomes.
 * usage: test_combo_fixed [N [SEED]]   (CTest: config.combo_fixed_vs_float)
 */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc_config.h"
#include "mcq_config.h"

typedef long double ld;

static uint64_t rng;

static uint64_t next_u64(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

static double urand(void)
{
    return (double)(next_u64() >> 11) / 9007199254740992.0;
}

/* An integer in [lo, hi], log-uniform (lo >= 1) or uniform. */
static uint32_t draw_u(uint32_t lo, uint32_t hi, bool logu)
{
    double v;
    if (logu && lo >= 1u) {
        v = exp(log((double)lo) + urand() * (log((double)hi) - log((double)lo)));
    } else {
        v = (double)lo + urand() * ((double)hi - (double)lo);
    }
    uint32_t r = (uint32_t)llround(v);
    return (r < lo) ? lo : ((r > hi) ? hi : r);
}

/* The fields the rules read, with their schema ranges. */
typedef struct {
    const char *name;
    size_t off;
    uint32_t lo, hi;
} field_t;

#define FLD(q, lo, hi) {#q, offsetof(mcq_config_t, q), (lo), (hi)}
static const field_t fields[] = {
    FLD(design_j_nkgm2, 3000u, 1500000u), FLD(k_unm_per_v, 1u, 100000000u),
    FLD(v_nnms, 1u, 20000000u),          FLD(gear_ratio_milli, 1000u, 1000000u),
    FLD(xi_unm, 0u, 1400000u),           FLD(lambda_mrad_s, 10000u, 500000u),
    FLD(rho_mv, 900u, 10000u),           FLD(gamma_urad_s, 6000u, 8000000u),
    FLD(enc_counts_per_rev, 4u, 524288u), FLD(u_limit_mv, 1500u, 10000u),
};
#define NFIELDS (sizeof fields / sizeof fields[0])

static uint32_t *fp(mcq_config_t *q, size_t k)
{
    return (uint32_t *)(void *)((char *)q + fields[k].off);
}

/* --- the rules in long double, from the SI values, exact constants -------
 * refuse-if a < b becomes a < b (1 + t), refuse-if a > b becomes
 * a (1 + t) > b, and each subtraction's result moves by t x its operands
 * toward refusing: t > 0 tightens, t = 0 is the exact rule. */
typedef struct {
    ld j, k, v, n, xi, lam, rho, gam, ulim;
    ld q_rad;
    int mode;
} si_t;

static si_t si_of(const mcq_config_t *q)
{
    si_t s;
    s.j = (ld)q->design_j_nkgm2 * 1e-9L;
    s.k = (ld)q->k_unm_per_v * 1e-6L;
    s.v = (ld)q->v_nnms * 1e-9L;
    s.n = (ld)q->gear_ratio_milli * 1e-3L;
    s.xi = (ld)q->xi_unm * 1e-6L;
    s.lam = (ld)q->lambda_mrad_s * 1e-3L;
    s.rho = (ld)q->rho_mv * 1e-3L;
    s.gam = (ld)q->gamma_urad_s * 1e-6L;
    s.ulim = (ld)q->u_limit_mv * 1e-3L;
    s.q_rad = 2.0L * 3.14159265358979323846264338327950288L / (ld)q->enc_counts_per_rev;
    s.mode = (int)q->ctrl_mode;
    return s;
}

static bool lt_t(ld a, ld b, ld t)
{
    return a < b * (1.0L + t);
}

static bool gt_t(ld a, ld b, ld t)
{
    return a * (1.0L + t) > b;
}

static bool ref_combo_refuses(const mcq_config_t *q, uint32_t stale_mv, ld t)
{
    const si_t s = si_of(q);
    const ld stale = (ld)stale_mv * 1e-3L;
    if (s.mode != (int)MC_CTRL_PAPER) {
        return q->u_limit_mv < stale_mv;
    }
    const ld ub = s.xi / s.k;
    if (lt_t(s.rho, 1.5L * ub, t)) {
        return true;
    }
    const ld band = s.gam * ub / ((s.rho - ub) * s.lam);
    const ld b_min = s.k / (6.87e-5L * s.n);
    const ld kick = 0.5L * b_min * 1e-6L * (s.rho - ub);
    if (lt_t(band, 0.75L * s.q_rad, t) || lt_t(band, 1.5L * kick, t) || gt_t(band, 7.0e-4L, t) ||
        gt_t(s.rho, 130.0L * s.gam, t)) {
        return true;
    }
    const ld kv = (fabsl(s.lam * s.j - s.v) + t * (s.lam * s.j + s.v)) * s.n / s.k;
    if (gt_t(kv * b_min * 1e-3L, 0.5L, t)) {
        return true;
    }
    return (s.ulim < stale) || (s.ulim < s.rho);
}

static bool ref_move_refuses(const mcq_config_t *q, int32_t from, int32_t to, uint16_t dur_ms,
                             uint32_t foll_urad, ld t)
{
    const si_t s = si_of(q);
    const ld d = fabsl((ld)to - (ld)from) * 1e-6L;
    const ld dt = (ld)dur_ms * 1e-3L;
    const ld f = (ld)foll_urad * 1e-6L;
    if (s.mode != (int)MC_CTRL_PAPER || !(d > 0.0L)) {
        return false;
    }
    const ld a = 5.774L * d / (dt * dt);
    const ld ub = s.xi / s.k;
    const ld acc = s.j * s.n * a / s.k;
    const ld visc = s.v * s.n / s.k;
    const ld drag = s.lam * s.j * s.n / s.k;
    const ld w_max = ((0.9L * s.rho - ub) - t * (0.9L * s.rho + ub)) / drag;
    const ld w_pk = 1.875L * d / dt;
    if (!(w_max > 0.0L) || gt_t(ub + visc * w_pk + acc, s.ulim, t) || gt_t(d / w_max, 2.0L * dt, t)) {
        return true;
    }
    if (f > 0.0L && lt_t(w_max, w_pk, t)) {
        for (int i = 1; i <= 16; ++i) {
            const ld x = (ld)i / 16.0L;
            const ld ref = d * x * x * x * (10.0L + x * (-15.0L + 6.0L * x));
            /* the lead's margin is relative to d (mcq_config_check_move) */
            if (ref - (w_max * x * dt + 0.5L * f) > -t * d) {
                return true;
            }
        }
    }
    return false;
}

/* --- the two implementations under test ---------------------------------- */
static bool float_combo_ok(const mcq_config_t *q, uint32_t stale_mv)
{
    mc_config_t c;
    mc_config_from_fixed(q, &c);
    return mc_config_combination_rule(&c, (float)stale_mv / 1000.0f) == MC_CFG_COMBO_OK;
}

static bool fixed_combo_ok(const mcq_config_t *q, uint32_t stale_mv)
{
    return mcq_config_combination_rule(q, stale_mv) == MC_CFG_COMBO_OK;
}

/* As firmware/app/mc_app_can.c move_feasible() calls the float rule. */
static bool float_move_ok(const mcq_config_t *q, int32_t from, int32_t to, uint16_t dur_ms,
                          uint32_t foll_urad)
{
    mc_config_t c;
    mc_config_from_fixed(q, &c);
    const int64_t diff = (int64_t)to - (int64_t)from;
    const float delta_rad = (float)(uint32_t)((diff < 0) ? -diff : diff) / 1.0e6f;
    return mc_config_check_move(&c, delta_rad, (float)dur_ms / 1000.0f,
                                (float)foll_urad / 1.0e6f) == MC_OK;
}

static bool fixed_move_ok(const mcq_config_t *q, int32_t from, int32_t to, uint16_t dur_ms,
                          uint32_t foll_urad)
{
    return mcq_config_check_move(q, from, to, dur_ms, foll_urad) == MC_OK;
}

/* --- draws ---------------------------------------------------------------- */
/* kind 0: across the schema ranges (log-uniform; k, n and counts at the
 * RH-8D's in 60 % of the draws); kind 1: every field within +/-50 % of
 * its default. */
static void draw_set(mcq_config_t *q, uint32_t *stale_mv, int kind)
{
    mcq_config_default(q);
    const bool nominal_model = urand() < 0.6;
    for (size_t k = 0; k < NFIELDS; ++k) {
        const bool model_field = strcmp(fields[k].name, "k_unm_per_v") == 0 ||
                                 strcmp(fields[k].name, "gear_ratio_milli") == 0 ||
                                 strcmp(fields[k].name, "enc_counts_per_rev") == 0;
        if (kind == 0 && !(nominal_model && model_field)) {
            *fp(q, k) = draw_u(fields[k].lo, fields[k].hi, true);
        } else if (kind == 1) {
            const double v = (double)*fp(q, k) * (0.5 + urand());
            uint32_t r = (uint32_t)llround(v);
            r = (r < fields[k].lo) ? fields[k].lo : ((r > fields[k].hi) ? fields[k].hi : r);
            *fp(q, k) = r;
        } else {
            /* the RH-8D's value */
        }
    }
    const double m = urand();
    q->ctrl_mode = (m < 0.9) ? MC_CTRL_PAPER : ((m < 0.95) ? MC_CTRL_ROBUST : MC_CTRL_PID);
    *stale_mv = (urand() < 0.8) ? 1500u : draw_u(0u, 10000u, false);
}

/* Bisect field k between its value and another until the float decision
 * flips between adjacent units; leave q at one of them plus a few units. */
static bool to_boundary(mcq_config_t *q, uint32_t stale_mv, size_t k)
{
    uint32_t *f = fp(q, k);
    uint32_t a = *f;
    uint32_t b = draw_u(fields[k].lo, fields[k].hi, true);
    *f = b;
    const bool ok_b = float_combo_ok(q, stale_mv);
    *f = a;
    if (float_combo_ok(q, stale_mv) == ok_b) {
        return false;
    }
    while ((a > b ? a - b : b - a) > 1u) {
        const uint32_t m = (uint32_t)(((uint64_t)a + b) / 2u);
        *f = m;
        if (float_combo_ok(q, stale_mv) == ok_b) {
            b = m;
        } else {
            a = m;
        }
    }
    /* mostly the last unit on either side, where the float rule's own
     * rounding decides, else a few units off */
    const uint64_t r = next_u64() % 10u;
    const int64_t off = (r < 4u) ? 0 : ((r < 8u) ? ((a < b) ? 1 : -1) : (int64_t)(r % 7u) - 3);
    int64_t v = (int64_t)a + off;
    v = (v < fields[k].lo) ? fields[k].lo : ((v > fields[k].hi) ? fields[k].hi : v);
    *f = (uint32_t)v;
    return true;
}

/* A set exactly on a boundary of a rule with a rational form (there the
 * float rule's rounding alone decides): rho / gamma = 130 (100 R = 13 G),
 * rho = 1.5 xi / k (2 R K = 3000 X), |lambda J_a - v| n/k b_min T = 0.5
 * (L Jd - 1000 V = 3.435e10). The other fields at their defaults. */
static void exact_boundary(mcq_config_t *q, uint32_t *stale_mv)
{
    mcq_config_default(q);
    *stale_mv = 1500u;
    const uint32_t which = (uint32_t)(next_u64() % 3u);
    if (which == 0u) {
        const uint32_t m = draw_u(70u, 769u, false);
        q->rho_mv = 13u * m;
        q->gamma_urad_s = 100u * m;
    } else if (which == 1u) {
        q->rho_mv = draw_u(900u, 10000u, false);
        q->xi_unm = 140u * q->rho_mv; /* k = 0.21: X = R K / 1500 */
    } else {
        const uint32_t t = draw_u(1u, 354999u, false);
        q->lambda_mrad_s = 30000u;
        q->design_j_nkgm2 = 1145000u + t;
        q->v_nnms = 30u * t;
    }
}

int main(int argc, char **argv)
{
    const long n = (argc > 1) ? atol(argv[1]) : 200000;
    rng = (argc > 2) ? strtoull(argv[2], NULL, 10) : 16u;
    rng = (rng == 0u) ? 1u : rng;
    /* twice the stated margin 2^-14 (mcq_config.h), fixed here: the test
     * must not follow a change of the header */
    const ld tight = 1.0L / 8192.0L;
    long fails = 0, both_ok = 0, both_no = 0, int_only_no = 0, near = 0, boundary_sets = 0;
    long mv_both_ok = 0, mv_both_no = 0, mv_int_only_no = 0, mv_near = 0;

    for (long i = 0; i < n; ++i) {
        mcq_config_t q;
        uint32_t stale = 1500u;
        draw_set(&q, &stale, (int)(i % 2));
        if ((i % 3) == 2) {
            /* from a set the float rule accepts (the defaults if the draw is
             * not one) to a boundary of one field */
            draw_set(&q, &stale, 1);
            if (!float_combo_ok(&q, stale)) {
                mcq_config_default(&q);
                stale = 1500u;
            }
            boundary_sets += to_boundary(&q, stale, (size_t)(next_u64() % NFIELDS)) ? 1 : 0;
        } else if ((i % 7) == 3) {
            exact_boundary(&q, &stale);
            boundary_sets++;
        }
        if (mcq_config_validate(&q) != MC_OK) {
            printf("draw outside the schema\n");
            return 1;
        }
        const bool fo = float_combo_ok(&q, stale);
        const bool io = fixed_combo_ok(&q, stale);
        const bool in_margin =
            ref_combo_refuses(&q, stale, tight) && !ref_combo_refuses(&q, stale, -tight);
        near += in_margin ? 1 : 0;
        if (io && !fo) {
            mc_config_t c;
            mc_config_from_fixed(&q, &c);
            printf("combo: integer accepts what float refuses (float rule %d), set %ld\n",
                   (int)mc_config_combination_rule(&c, (float)stale / 1000.0f), i);
            fails++;
        } else if (!io && !ref_combo_refuses(&q, stale, tight)) {
            printf("combo: integer refuses (rule %d) a set outside the margin, set %ld: j %u k %u "
                   "v %u n %u xi %u lam %u rho %u gam %u N %u ulim %u stale %u\n",
                   (int)mcq_config_combination_rule(&q, stale), i, q.design_j_nkgm2,
                   q.k_unm_per_v, q.v_nnms, q.gear_ratio_milli, q.xi_unm, q.lambda_mrad_s,
                   q.rho_mv, q.gamma_urad_s, q.enc_counts_per_rev, q.u_limit_mv, stale);
            fails++;
        } else if (!io && fo) {
            int_only_no++;
        } else {
            both_ok += io ? 1 : 0;
            both_no += io ? 0 : 1;
        }
        if (!io) {
            continue;
        }
        /* moves with this set (accepted by both): random and near its limits */
        for (int m = 0; m < 4; ++m) {
            const int32_t from = (urand() < 0.5) ? 0 : (int32_t)draw_u(0u, 2000000000u, true) *
                                                          ((urand() < 0.5) ? -1 : 1);
            const double dist = exp(log(1.0) + urand() * (log(4.0e9) - log(1.0)));
            int64_t to = (int64_t)from + (int64_t)llround(dist) * ((urand() < 0.5) ? -1 : 1);
            to = (to > INT32_MAX) ? INT32_MAX : ((to < INT32_MIN) ? INT32_MIN : to);
            uint16_t dur = (uint16_t)draw_u(1u, 65535u, true);
            const uint32_t foll = (urand() < 0.3) ? 0u
                                  : (urand() < 0.7) ? 2000000u
                                                    : draw_u(1u, 100000000u, true);
            if (urand() < 0.6) {
                /* bisect the duration to the float rule's boundary */
                uint16_t a = 1u, b = 65535u;
                const bool oa = float_move_ok(&q, from, (int32_t)to, a, foll);
                if (oa != float_move_ok(&q, from, (int32_t)to, b, foll)) {
                    while (b - a > 1) {
                        const uint16_t mid = (uint16_t)((a + b) / 2);
                        if (float_move_ok(&q, from, (int32_t)to, mid, foll) == oa) {
                            a = mid;
                        } else {
                            b = mid;
                        }
                    }
                    dur = (urand() < 0.5) ? a : b;
                }
            }
            const bool mf = float_move_ok(&q, from, (int32_t)to, dur, foll);
            const bool mi = fixed_move_ok(&q, from, (int32_t)to, dur, foll);
            const bool mnear = ref_move_refuses(&q, from, (int32_t)to, dur, foll, tight) &&
                               !ref_move_refuses(&q, from, (int32_t)to, dur, foll, -tight);
            mv_near += mnear ? 1 : 0;
            if (mi && !mf) {
                printf("move: integer accepts what float refuses: %d -> %lld in %u ms, F %u\n",
                       from, (long long)to, dur, foll);
                fails++;
            } else if (!mi && !ref_move_refuses(&q, from, (int32_t)to, dur, foll, tight)) {
                printf("move: integer refuses outside the margin: %d -> %lld in %u ms, F %u\n",
                       from, (long long)to, dur, foll);
                fails++;
            } else if (!mi && mf) {
                mv_int_only_no++;
            } else {
                mv_both_ok += mi ? 1 : 0;
                mv_both_no += mi ? 0 : 1;
            }
        }
    }
    printf("combination: %ld sets (%ld bisected to a boundary): both accept %ld, both refuse %ld, "
           "integer only refuses %ld (all within the margin), within 2^-13 of a boundary %ld\n",
           n, boundary_sets, both_ok, both_no, int_only_no, near);
    printf("move: both accept %ld, both refuse %ld, integer only refuses %ld, within 2^-13 of a "
           "boundary %ld\n",
           mv_both_ok, mv_both_no, mv_int_only_no, mv_near);
    /* The property is only worth something where the rules are close. */
    if (near < n / 20 || both_ok < n / 20 || both_no < n / 20 || mv_near < n / 50 ||
        mv_both_ok < n / 20 || mv_both_no < n / 20) {
        printf("too few sets near the boundaries or on either side\n");
        fails++;
    }
    printf("%s: %ld failure(s)\n", fails == 0 ? "PASS" : "FAIL", fails);
    return fails == 0 ? 0 : 1;
}
