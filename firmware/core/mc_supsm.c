/* SPDX-License-Identifier: MIT */
/* mc_supsm.c - the drive supervisor's state machine and fault codes, shared by both arithmetic
 * paths; contract in mc_supsm.h. */
#include "mc_supsm.h"

void mc_supsm_init(mc_supsm_t *sm)
{
    sm->state = MC_SUP_DISABLED;
    sm->latched = 0u;
    sm->present = 0u;
}

static mc_status_t go(mc_supsm_t *sm, mc_sup_state_t from, mc_sup_state_t to)
{
    if (sm->state != from) {
        return MC_ERR_STATE;
    }
    sm->state = to;
    return MC_OK;
}

mc_status_t mc_supsm_enable(mc_supsm_t *sm)
{
    return go(sm, MC_SUP_DISABLED, MC_SUP_READY);
}

mc_status_t mc_supsm_start(mc_supsm_t *sm)
{
    return go(sm, MC_SUP_READY, MC_SUP_RUNNING);
}

mc_status_t mc_supsm_stop(mc_supsm_t *sm)
{
    return go(sm, MC_SUP_RUNNING, MC_SUP_READY);
}

mc_status_t mc_supsm_disable(mc_supsm_t *sm)
{
    if (sm->state == MC_SUP_RAMPING) {
        sm->state = MC_SUP_FAULT; /* the ramp ends at once; the fault stays latched */
        return MC_OK;
    }
    if ((sm->state != MC_SUP_READY) && (sm->state != MC_SUP_RUNNING)) {
        return MC_ERR_STATE;
    }
    sm->state = MC_SUP_DISABLED;
    return MC_OK;
}

mc_status_t mc_supsm_clear(mc_supsm_t *sm)
{
    if ((sm->state != MC_SUP_FAULT) || (sm->present != 0u)) {
        return MC_ERR_STATE;
    }
    sm->latched = 0u;
    sm->state = MC_SUP_DISABLED;
    return MC_OK;
}

void mc_supsm_raise(mc_supsm_t *sm, uint16_t faults)
{
    if (faults != 0u) {
        sm->latched = (uint16_t)(sm->latched | faults);
        sm->state = MC_SUP_FAULT;
    }
}

void mc_supsm_update(mc_supsm_t *sm, uint16_t found, bool ramp_ok)
{
    const uint16_t rampable = MC_FAULT_RAMPABLE;
    const uint16_t hard = (uint16_t)~rampable;
    sm->present = (uint16_t)(found & (uint16_t)~MC_FAULT_TRANSIENT);
    if (found == 0u) {
        return;
    }
    const mc_sup_state_t was = sm->state;
    mc_supsm_raise(sm, found);
    /* A rampable fault alone starts the ramp from RUNNING, and a ramp under
     * way goes on while no hard fault joins; anything else stays FAULT, as
     * mc_supsm_raise left it. */
    const bool ramp_starts = (was == MC_SUP_RUNNING) && ramp_ok && ((sm->latched & hard) == 0u);
    const bool ramp_goes_on = (was == MC_SUP_RAMPING) && ((found & hard) == 0u);
    if (ramp_starts || ramp_goes_on) {
        sm->state = MC_SUP_RAMPING;
    }
}

void mc_supsm_ramp_done(mc_supsm_t *sm)
{
    if (sm->state == MC_SUP_RAMPING) {
        sm->state = MC_SUP_FAULT;
    }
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
    case MC_SUP_RAMPING:
        return "ramping";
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
