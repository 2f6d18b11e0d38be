/* SPDX-License-Identifier: MIT */
/*
 * mc_sup.h - the drive supervisor, shared by both arithmetics: the limits
 * (in integer physical units), the checks that need no arithmetic of the
 * control path (encoder jump and stale count, amplifier line, overrun,
 * command timeout, parameter record) and the state machine of mc_supsm.h.
 *
 * The checks on values of the control path (non-finite or out-of-range
 * values, following error, over-speed, position window, "driven hard")
 * are arithmetic kernels: mc_supchk.h (float32) and mcq_supchk.h (fixed
 * point), each built from these limits once, outside the tick. Their
 * result is an input of mc_sup_check, which runs once per tick and moves
 * the state in the same tick, so the caller applies the reaction (0 V and
 * the amplifier off, or the ramp of RAMPING) before the DAC is written.
 */
#ifndef MC_SUP_H
#define MC_SUP_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_status.h"
#include "mc_supsm.h"

typedef struct {
    int32_t following_urad;     /* |theta* - theta| limit; 0 disables */
    int32_t stale_mv;           /* |u| above which the shaft must move ... */
    uint32_t stale_ticks;       /* ... within this many ticks */
    int32_t jump_counts;        /* max |count step| per tick */
    int32_t overspeed_urad_s;   /* |omega| limit */
    int32_t pos_min_urad;       /* position window */
    int32_t pos_max_urad;
    uint32_t cmd_timeout_ticks; /* host silence while RUNNING; 0 disables */
} mc_sup_limits_t;

/* The defaults, once for both arithmetics (docs/safety.md): following
 * error 2 rad (generous: the paper controller lags 0.83 rad at
 * delta = 20), stale 1.5 V for 50 ms (above the breakaway voltage
 * xi/k = 0.57 V, 1.06 V on the worst Monte Carlo plant; below the paper
 * controller's rho = 2.5 V, so a dead encoder trips), jump 1 % of a
 * revolution per tick (62.8 rad/s, 1.7x the no-load speed at 10 V; 2
 * counts below 200 counts/rev), over-speed 40 rad/s, position +-100 rad,
 * command timeout off (the CAN service sets it). */
void mc_sup_limits_default(mc_sup_limits_t *lim, uint32_t counts_per_rev);

/* MC_OK, MC_ERR_NULL, or MC_ERR_RANGE for limits that make no sense
 * (negative following limit, stale voltage, stale ticks, jump or
 * over-speed not > 0, empty position window). */
mc_status_t mc_sup_limits_check(const mc_sup_limits_t *lim);

/* One tick's sample for the checks. */
typedef struct {
    int32_t enc_counts;
    bool amp_fault_line;
    uint32_t overruns;      /* running count from the HAL */
    bool host_alive;        /* a valid command or host heartbeat this tick */
    bool param_corrupt;
    uint16_t numeric;       /* faults found by the arithmetic's checks */
    bool driven_hard;       /* |u_cmd| >= the stale voltage (arithmetic's check) */
    bool ramp_ok;           /* a fault ramp is configured */
} mc_sup_in_t;

typedef struct {
    uint32_t stale_ticks;
    int32_t jump_counts;
    uint32_t cmd_timeout_ticks;
    mc_supsm_t sm;          /* state, latched and present faults */
    int32_t prev_counts;
    bool primed;
    uint32_t stale_run;     /* ticks driven hard without a count change */
    uint32_t host_silence;  /* ticks since the host was last heard */
    uint32_t overruns_seen;
} mc_sup_t;

/* DISABLED, nothing latched; MC_OK or the mc_sup_limits_check error. */
mc_status_t mc_sup_init(mc_sup_t *sup, const mc_sup_limits_t *lim);
/* Take new limits; state, latched faults and counters are kept. */
mc_status_t mc_sup_set_limits(mc_sup_t *sup, const mc_sup_limits_t *lim);

/* Start (READY -> RUNNING) also restarts the stale and silence counts;
 * the other events are those of mc_supsm. */
mc_status_t mc_sup_start(mc_sup_t *sup);

/* Run the shared checks, merge the arithmetic's, update the state; returns
 * the faults found this tick (0: none). Integer only, no division. */
uint16_t mc_sup_check(mc_sup_t *sup, const mc_sup_in_t *in);

#endif /* MC_SUP_H */
