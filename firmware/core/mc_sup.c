#include "mc_sup.h"

#include <math.h>
#include <stddef.h>

void mc_sup_limits_default(mc_sup_limits_t *lim)
{
    lim->following_limit_rad = 0.2f;
    lim->stale_u_v = 3.0f;
    lim->stale_ticks = 50u;
    lim->jump_counts = 900;
    lim->overspeed_rad_s = 40.0f;
    lim->pos_min_rad = -100.0f;
    lim->pos_max_rad = 100.0f;
    lim->cmd_timeout_ticks = 0u;
}

mc_status_t mc_sup_init(mc_sup_t *sup, const mc_sup_limits_t *lim)
{
    if ((sup == NULL) || (lim == NULL)) {
        return MC_ERR_NULL;
    }
    if (!isfinite(lim->following_limit_rad) || !isfinite(lim->stale_u_v) ||
        !isfinite(lim->overspeed_rad_s) || !isfinite(lim->pos_min_rad) ||
        !isfinite(lim->pos_max_rad)) {
        return MC_ERR_NONFINITE;
    }
    if ((lim->following_limit_rad < 0.0f) || !(lim->stale_u_v > 0.0f) ||
        (lim->stale_ticks == 0u) || (lim->jump_counts <= 0) || !(lim->overspeed_rad_s > 0.0f) ||
        !(lim->pos_min_rad < lim->pos_max_rad)) {
        return MC_ERR_RANGE;
    }
    mc_sup_t fresh = {0};
    fresh.lim = *lim;
    fresh.state = MC_SUP_DISABLED;
    *sup = fresh;
    return MC_OK;
}

static mc_status_t go(mc_sup_t *sup, mc_sup_state_t from, mc_sup_state_t to)
{
    if (sup->state != from) {
        return MC_ERR_STATE;
    }
    sup->state = to;
    return MC_OK;
}

mc_status_t mc_sup_enable(mc_sup_t *sup)
{
    return go(sup, MC_SUP_DISABLED, MC_SUP_READY);
}

mc_status_t mc_sup_start(mc_sup_t *sup)
{
    const mc_status_t st = go(sup, MC_SUP_READY, MC_SUP_RUNNING);
    if (st == MC_OK) {
        sup->host_silence = 0u;
        sup->stale_run = 0u;
    }
    return st;
}

mc_status_t mc_sup_stop(mc_sup_t *sup)
{
    return go(sup, MC_SUP_RUNNING, MC_SUP_READY);
}

mc_status_t mc_sup_disable(mc_sup_t *sup)
{
    if ((sup->state != MC_SUP_READY) && (sup->state != MC_SUP_RUNNING)) {
        return MC_ERR_STATE;
    }
    sup->state = MC_SUP_DISABLED;
    return MC_OK;
}

mc_status_t mc_sup_clear(mc_sup_t *sup)
{
    if ((sup->state != MC_SUP_FAULT) || (sup->present != 0u)) {
        return MC_ERR_STATE;
    }
    sup->latched = 0u;
    sup->state = MC_SUP_DISABLED;
    return MC_OK;
}

void mc_sup_raise(mc_sup_t *sup, uint16_t faults)
{
    if (faults != 0u) {
        sup->latched = (uint16_t)(sup->latched | faults);
        sup->state = MC_SUP_FAULT;
    }
}

uint16_t mc_sup_check(mc_sup_t *sup, const mc_sup_input_t *in)
{
    const mc_sup_limits_t *l = &sup->lim;
    uint16_t f = 0u;
    const bool driving = sup->state == MC_SUP_RUNNING;

    if (!isfinite(in->theta_meas_rad) || !isfinite(in->theta_ref_rad) ||
        !isfinite(in->omega_est_rad_s) || !isfinite(in->u_cmd_v) ||
        (fabsf(in->u_cmd_v) > 1.0e3f)) {
        f |= MC_FAULT_NONFINITE;
    }
    if (sup->primed) {
        /* Modular difference, as the estimator takes it. */
        const uint32_t dc_u = (uint32_t)in->enc_counts - (uint32_t)sup->prev_counts;
        const int32_t dc = (int32_t)dc_u;
        if ((dc > l->jump_counts) || (dc < -l->jump_counts)) {
            f |= MC_FAULT_ENC_JUMP;
        }
        if (driving && (fabsf(in->u_cmd_v) >= l->stale_u_v) && (dc == 0)) {
            if (sup->stale_run < UINT32_MAX) {
                sup->stale_run++;
            }
        } else {
            sup->stale_run = 0u;
        }
        if (sup->stale_run >= l->stale_ticks) {
            f |= MC_FAULT_ENC_STALE;
        }
    }
    sup->prev_counts = in->enc_counts;
    sup->primed = true;

    if (driving && (l->following_limit_rad > 0.0f) &&
        (fabsf(in->theta_ref_rad - in->theta_meas_rad) > l->following_limit_rad)) {
        f |= MC_FAULT_FOLLOWING;
    }
    if (fabsf(in->omega_est_rad_s) > l->overspeed_rad_s) {
        f |= MC_FAULT_OVERSPEED;
    }
    if ((in->theta_meas_rad < l->pos_min_rad) || (in->theta_meas_rad > l->pos_max_rad)) {
        f |= MC_FAULT_POS_LIMIT;
    }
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
        /* silence counter saturated */
    }
    if (driving && (l->cmd_timeout_ticks > 0u) && (sup->host_silence >= l->cmd_timeout_ticks)) {
        f |= MC_FAULT_CMD_TIMEOUT;
    }
    if (in->param_corrupt) {
        f |= MC_FAULT_PARAM;
    }
    /* A timeout, stale encoder or following error is "present" only while
     * running; once stopped in FAULT it can be cleared. */
    sup->present = (uint16_t)(f & (uint16_t)~(MC_FAULT_CMD_TIMEOUT | MC_FAULT_ENC_STALE |
                                             MC_FAULT_FOLLOWING | MC_FAULT_OVERRUN |
                                             MC_FAULT_ENC_JUMP | MC_FAULT_PARAM));
    mc_sup_raise(sup, f);
    return f;
}

bool mc_sup_amp_allowed(const mc_sup_t *sup)
{
    return sup->state == MC_SUP_RUNNING;
}

const char *mc_sup_state_name(mc_sup_state_t st)
{
    switch (st) {
    case MC_SUP_DISABLED:
        return "disabled";
    case MC_SUP_READY:
        return "ready";
    case MC_SUP_RUNNING:
        return "running";
    case MC_SUP_FAULT:
        return "fault";
    default:
        return "unknown";
    }
}

const char *mc_sup_fault_name(uint16_t fault_bit)
{
    switch (fault_bit) {
    case MC_FAULT_FOLLOWING:
        return "following_error";
    case MC_FAULT_ENC_STALE:
        return "encoder_stale";
    case MC_FAULT_ENC_JUMP:
        return "encoder_jump";
    case MC_FAULT_OVERSPEED:
        return "overspeed";
    case MC_FAULT_POS_LIMIT:
        return "position_limit";
    case MC_FAULT_AMP:
        return "amplifier_fault";
    case MC_FAULT_CMD_TIMEOUT:
        return "command_timeout";
    case MC_FAULT_OVERRUN:
        return "tick_overrun";
    case MC_FAULT_NONFINITE:
        return "nonfinite_value";
    case MC_FAULT_PARAM:
        return "param_record_corrupt";
    default:
        return "unknown";
    }
}
