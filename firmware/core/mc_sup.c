/* SPDX-License-Identifier: MIT */
/* mc_sup.c - drive supervisor, float path: the fault checks on what one tick measured and decided
 * (float32 values), feeding the shared state machine of mc_supsm.h (states, transitions, latching,
 * fault names); contract in mc_sup.h. */
#include "mc_sup.h"

#include <stddef.h>

void mc_sup_limits_default(mc_sup_limits_t *lim, uint32_t counts_per_rev)
{
    lim->following_urad = 2000000;
    lim->stale_mv = 1500;
    lim->stale_ticks = 50u;
    const uint32_t jump = counts_per_rev / 100u;
    lim->jump_counts = (counts_per_rev >= 200u) ? (int32_t)jump : 2;
    lim->overspeed_urad_s = 40000000;
    lim->pos_min_urad = -100000000;
    lim->pos_max_urad = 100000000;
    lim->cmd_timeout_ticks = 0u;
}

mc_status_t mc_sup_limits_check(const mc_sup_limits_t *lim)
{
    if (lim == NULL) {
        return MC_ERR_NULL;
    }
    if ((lim->following_urad < 0) || (lim->stale_mv <= 0) || (lim->stale_ticks == 0u) ||
        (lim->jump_counts <= 0) || (lim->overspeed_urad_s <= 0) ||
        !(lim->pos_min_urad < lim->pos_max_urad)) {
        return MC_ERR_RANGE;
    }
    return MC_OK;
}

mc_status_t mc_sup_set_limits(mc_sup_t *sup, const mc_sup_limits_t *lim)
{
    const mc_status_t st = mc_sup_limits_check(lim);
    if ((st == MC_OK) && (sup != NULL)) {
        sup->stale_ticks = lim->stale_ticks;
        sup->jump_counts = lim->jump_counts;
        sup->cmd_timeout_ticks = lim->cmd_timeout_ticks;
    }
    return (sup == NULL) ? MC_ERR_NULL : st;
}

mc_status_t mc_sup_init(mc_sup_t *sup, const mc_sup_limits_t *lim)
{
    if (sup == NULL) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mc_sup_limits_check(lim);
    if (st != MC_OK) {
        return st;
    }
    const mc_sup_t fresh = {0};
    *sup = fresh;
    mc_supsm_init(&sup->sm);
    return mc_sup_set_limits(sup, lim);
}

mc_status_t mc_sup_start(mc_sup_t *sup)
{
    const mc_status_t st = mc_supsm_start(&sup->sm);
    if (st == MC_OK) {
        sup->host_silence = 0u;
        sup->stale_run = 0u;
    }
    return st;
}

uint16_t mc_sup_check(mc_sup_t *sup, const mc_sup_in_t *in)
{
    uint16_t f = in->numeric;
    const bool driving = sup->sm.state == MC_SUP_RUNNING;

    if (sup->primed) {
        /* Modular difference, as the estimator takes it. */
        const uint32_t dc_u = (uint32_t)in->enc_counts - (uint32_t)sup->prev_counts;
        const int32_t dc = (int32_t)dc_u;
        if ((dc > sup->jump_counts) || (dc < -sup->jump_counts)) {
            f |= MC_FAULT_ENC_JUMP;
        }
        if (driving && in->driven_hard && (dc == 0)) {
            if (sup->stale_run < UINT32_MAX) {
                sup->stale_run++;
            }
        } else {
            sup->stale_run = 0u;
        }
        if (sup->stale_run >= sup->stale_ticks) {
            f |= MC_FAULT_ENC_STALE;
        }
    }
    sup->prev_counts = in->enc_counts;
    sup->primed = true;

    if (in->amp_fault_line) {
        f |= MC_FAULT_AMP;
    }
    if (in->overruns != sup->overruns_seen) {
        sup->overruns_seen = in->overruns;
        f |= MC_FAULT_OVERRUN;
    }
    if (in->host_alive || !driving) {
        sup->host_silence = 0u;
    } else if (sup->host_silence < UINT32_MAX) {
        sup->host_silence++;
    } else {
        /* silent for ever: the count stays saturated */
    }
    if (driving && (sup->cmd_timeout_ticks > 0u) &&
        (sup->host_silence >= sup->cmd_timeout_ticks)) {
        f |= MC_FAULT_CMD_TIMEOUT;
    }
    if (in->param_corrupt) {
        f |= MC_FAULT_PARAM;
    }
    mc_supsm_update(&sup->sm, f, in->ramp_ok);
    return f;
}
