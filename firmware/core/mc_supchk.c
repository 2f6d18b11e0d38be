/* SPDX-License-Identifier: MIT */
/* mc_supchk.c - the supervisor's numeric checks, float32 kernel: the limits of mc_sup_limits_t
 * converted once to rad, V and rad/s, applied to what one tick measured and decided; contract in
 * mc_supchk.h. */
#include "mc_supchk.h"

#include <math.h>
#include <stddef.h>

mc_status_t mc_supchk_init(mc_supchk_t *k, const mc_sup_limits_t *lim)
{
    const mc_status_t st = mc_sup_limits_check(lim);
    if ((st != MC_OK) || (k == NULL)) {
        return (k == NULL) ? MC_ERR_NULL : st;
    }
    /* Division, not a multiply by 1e-6f: the round limits stay exact. */
    k->following_limit_rad = (float)lim->following_urad / 1.0e6f;
    k->stale_u_v = (float)lim->stale_mv / 1.0e3f;
    k->overspeed_rad_s = (float)lim->overspeed_urad_s / 1.0e6f;
    k->pos_min_rad = (float)lim->pos_min_urad / 1.0e6f;
    k->pos_max_rad = (float)lim->pos_max_urad / 1.0e6f;
    return MC_OK;
}

uint16_t mc_supchk_step(const mc_supchk_t *k, float theta_meas_rad, float theta_ref_rad,
                        float omega_est_rad_s, float u_cmd_v, bool driving, bool *driven_hard)
{
    uint16_t f = 0u;
    /* x - x is +0 for a finite x and NaN for an infinite or NaN one, and a
     * NaN propagates through the sum: one ordered test for three values
     * (isfinite on each cost three times as many instructions, every
     * tick). !(|u| <= 1e3) is true for an infinite or NaN u as well. */
    const float z = ((theta_meas_rad - theta_meas_rad) + (theta_ref_rad - theta_ref_rad)) +
                    (omega_est_rad_s - omega_est_rad_s);
    if (!(z <= 0.0f) || !(fabsf(u_cmd_v) <= 1.0e3f)) {
        f |= MC_FAULT_NONFINITE;
    }
    *driven_hard = fabsf(u_cmd_v) >= k->stale_u_v;
    if (driving && (k->following_limit_rad > 0.0f) &&
        (fabsf(theta_ref_rad - theta_meas_rad) > k->following_limit_rad)) {
        f |= MC_FAULT_FOLLOWING;
    }
    if (fabsf(omega_est_rad_s) > k->overspeed_rad_s) {
        f |= MC_FAULT_OVERSPEED;
    }
    if ((theta_meas_rad < k->pos_min_rad) || (theta_meas_rad > k->pos_max_rad)) {
        f |= MC_FAULT_POS_LIMIT;
    }
    return f;
}
