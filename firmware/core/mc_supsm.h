/* SPDX-License-Identifier: MIT */
/*
 * mc_supsm.h - the drive supervisor's state machine and fault codes,
 * shared by both arithmetic paths. Integer only: the float checks
 * (mc_sup.h) and the fixed-point checks (mcq_sup.h) feed what they found
 * into this one machine, so both paths have the same states, transitions,
 * latching and fault names.
 *
 * States and the only transitions between them:
 *     DISABLED --enable--> READY --start--> RUNNING --stop--> READY
 *     READY/RUNNING --disable--> DISABLED
 *     any --fault found--> FAULT --clear (no condition present)--> DISABLED
 *     RUNNING --only rampable faults, ramp allowed--> RAMPING
 *     RAMPING --ramp at 0 V, or a hard fault, or disable--> FAULT
 * This is the drive's one state: the fault reaction (cut or ramp) is the
 * transition taken. The amplifier may be on only in RUNNING and RAMPING
 * (mc_supsm_amp_allowed). A fault latches: clearing succeeds only in
 * FAULT once no fault condition is present in the latest check, otherwise
 * it is refused (MC_ERR_STATE).
 */
#ifndef MC_SUPSM_H
#define MC_SUPSM_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_status.h"

typedef enum {
    MC_SUP_DISABLED = 0,
    MC_SUP_READY = 1,
    MC_SUP_RUNNING = 2,
    MC_SUP_FAULT = 3,
    MC_SUP_RAMPING = 4  /* fault latched, output ramping to 0 V, then FAULT */
} mc_sup_state_t;

/* Fault bits (uint16_t mask); mc_sup_fault_name() names each. The CAN
 * heartbeat carries this mask verbatim. */
#define MC_FAULT_FOLLOWING 0x0001u   /* |theta* - theta| beyond the limit */
#define MC_FAULT_ENC_STALE 0x0002u   /* no count change while driven hard */
#define MC_FAULT_ENC_JUMP 0x0004u    /* impossible step between two ticks */
#define MC_FAULT_OVERSPEED 0x0008u   /* |omega| beyond the limit */
#define MC_FAULT_POS_LIMIT 0x0010u   /* theta outside [min, max] */
#define MC_FAULT_AMP 0x0020u         /* amplifier fault line asserted */
#define MC_FAULT_CMD_TIMEOUT 0x0040u /* host silent too long while running */
#define MC_FAULT_OVERRUN 0x0080u     /* a tick was due while one still ran */
#define MC_FAULT_NONFINITE 0x0100u   /* NaN/inf or out-of-range internal value */
#define MC_FAULT_PARAM 0x0200u       /* parameter record corrupt (defaults used) */
#define MC_FAULT_COUNT 10u
#define MC_FAULT_ALL 0x03FFu

/* Conditions that exist only while the drive is driven (or are events,
 * not states): after the stop they are not "present", so a clear works. */
#define MC_FAULT_TRANSIENT                                                                 \
    (MC_FAULT_CMD_TIMEOUT | MC_FAULT_ENC_STALE | MC_FAULT_FOLLOWING | MC_FAULT_OVERRUN |   \
     MC_FAULT_ENC_JUMP | MC_FAULT_PARAM)

/* Faults whose reaction may be a ramp to 0 V instead of an immediate
 * amplifier cut: the drive and its measurement are healthy, only the host
 * is gone, so a controlled stop is safer than letting the load coast. */
#define MC_FAULT_RAMPABLE MC_FAULT_CMD_TIMEOUT

typedef struct {
    mc_sup_state_t state;
    uint16_t latched;   /* faults since the last clear */
    uint16_t present;   /* conditions present at the last check */
} mc_supsm_t;

/* DISABLED, nothing latched. Cannot fail. */
void mc_supsm_init(mc_supsm_t *sm);

/* Events. Each returns MC_OK if the transition happened, MC_ERR_STATE if
 * the event is not valid in the present state (nothing changes). */
mc_status_t mc_supsm_enable(mc_supsm_t *sm);
mc_status_t mc_supsm_start(mc_supsm_t *sm);
mc_status_t mc_supsm_stop(mc_supsm_t *sm);
mc_status_t mc_supsm_disable(mc_supsm_t *sm);
mc_status_t mc_supsm_clear(mc_supsm_t *sm);
/* Latch faults (0: nothing happens); any fault moves to FAULT. */
void mc_supsm_raise(mc_supsm_t *sm, uint16_t faults);
/* The result of one tick's checks: found latches, present is what a clear
 * must wait for (found minus the transient kinds). A fault found while
 * RUNNING goes to RAMPING if ramp_ok and every latched fault is rampable,
 * else to FAULT; a hard fault during the ramp goes to FAULT. */
void mc_supsm_update(mc_supsm_t *sm, uint16_t found, bool ramp_ok);
/* The fault ramp has reached 0 V: RAMPING -> FAULT (else nothing). */
void mc_supsm_ramp_done(mc_supsm_t *sm);

/* Inline: once per tick. */
static inline bool mc_supsm_amp_allowed(const mc_supsm_t *sm)
{
    return (sm->state == MC_SUP_RUNNING) || (sm->state == MC_SUP_RAMPING);
}
const char *mc_sup_state_name(mc_sup_state_t st);
/* Name of one fault bit, "unknown" for anything else. */
const char *mc_sup_fault_name(uint16_t fault_bit);

#endif /* MC_SUPSM_H */
