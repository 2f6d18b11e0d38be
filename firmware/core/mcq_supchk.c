/* SPDX-License-Identifier: MIT */
/* mcq_supchk.c - the supervisor's numeric checks, fixed-point kernel: the rules of mc_supchk.h
 * with each limit converted once, at initialisation, to the unit the tick already has; contract in
 * mcq_supchk.h. */
#include "mcq_supchk.h"

#include <stddef.h>

#define MCQ_SUP_REF_MAX_Q16 140737488355328LL /* 2^47: |theta*| < 2^31 counts */

/* urad * counts_per_rev / (2 pi urad), rounded, then shifted left by q;
 * 2 pi = 6283185.307 urad, taken as 6283185 (error 5e-8, far below a
 * count for any limit here). Saturates to int32. */
static int32_t urad_to_counts(int64_t urad, uint32_t counts_per_rev, uint32_t q)
{
    const uint64_t scale_u = (uint64_t)1u << q;
    const int64_t scale = (int64_t)scale_u;
    const int64_t num = urad * (int64_t)counts_per_rev * scale;
    const int64_t den = 6283185;
    int64_t v;
    if (num >= 0) {
        v = (num + (den / 2)) / den;
    } else {
        v = -((-num + (den / 2)) / den);
    }
    if (v > INT32_MAX) {
        v = INT32_MAX;
    } else if (v < -INT32_MAX) {
        v = -INT32_MAX;
    } else {
        /* in range */
    }
    return (int32_t)v;
}

mc_status_t mcq_supchk_init(mcq_supchk_t *k, const mc_sup_limits_t *lim,
                            uint32_t counts_per_rev)
{
    const mc_status_t st = mc_sup_limits_check(lim);
    if ((st != MC_OK) || (k == NULL)) {
        return (k == NULL) ? MC_ERR_NULL : st;
    }
    k->following_limit_counts = urad_to_counts(lim->following_urad, counts_per_rev, 0u);
    /* mV -> V Q24: mV 2^24 / 1000, rounded; |stale| <= 2^31 / 2^24 V fits. */
    const int64_t mv = lim->stale_mv;
    k->stale_u_q24 = (int32_t)(((mv * 16777216) + 500) / 1000);
    k->overspeed_q8 = urad_to_counts(lim->overspeed_urad_s, counts_per_rev, 8u);
    k->pos_min_counts = urad_to_counts(lim->pos_min_urad, counts_per_rev, 0u);
    k->pos_max_counts = urad_to_counts(lim->pos_max_urad, counts_per_rev, 0u);
    return MC_OK;
}

/* |x| of an int32 as uint32 (2^31 for INT32_MIN): the checks on int32
 * inputs compare magnitudes in 32 bits, the Cortex-M0's word. */
static uint32_t mag32(int32_t x)
{
    return (x < 0) ? (0u - (uint32_t)x) : (uint32_t)x;
}

uint16_t mcq_supchk_step(const mcq_supchk_t *k, int32_t enc_counts, int64_t theta_ref_q16,
                         int32_t omega_est_q8, int32_t u_cmd_q24, bool driving,
                         bool *driven_hard)
{
    uint16_t f = 0u;
    /* |theta*| < 2^31 counts keeps every later difference in range. */
    if ((u_cmd_q24 == INT32_MAX) || (u_cmd_q24 <= -INT32_MAX) ||
        (theta_ref_q16 >= MCQ_SUP_REF_MAX_Q16) || (theta_ref_q16 <= -MCQ_SUP_REF_MAX_Q16)) {
        f |= MC_FAULT_NONFINITE;
    }
    /* |u| >= stale (a limit <= 0 is always reached, as in 64 bits). */
    *driven_hard = (k->stale_u_q24 <= 0) || (mag32(u_cmd_q24) >= (uint32_t)k->stale_u_q24);
    if (driving && (k->following_limit_counts > 0)) {
        /* |d| > limit as two comparisons: no 64-bit negation. */
        const int64_t d = theta_ref_q16 - ((int64_t)enc_counts * 65536);
        const int64_t lim_q16 = (int64_t)k->following_limit_counts * 65536;
        if ((d > lim_q16) || (d < -lim_q16)) {
            f |= MC_FAULT_FOLLOWING;
        }
    }
    if ((k->overspeed_q8 < 0) || (mag32(omega_est_q8) > (uint32_t)k->overspeed_q8)) {
        f |= MC_FAULT_OVERSPEED;
    }
    if ((enc_counts < k->pos_min_counts) || (enc_counts > k->pos_max_counts)) {
        f |= MC_FAULT_POS_LIMIT;
    }
    return f;
}
