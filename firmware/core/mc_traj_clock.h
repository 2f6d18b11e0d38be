/* SPDX-License-Identifier: MIT */
/*
 * mc_traj_clock.h - the trajectory's clock, shared by both arithmetics
 * (mc_traj.h float, mcq_traj.h fixed point): time is an integer tick
 * count, so a long run does not accumulate rounding. Integer only.
 */
#ifndef MC_TRAJ_CLOCK_H
#define MC_TRAJ_CLOCK_H

#include <stdint.h>
#include "mc_config.h"

typedef struct {
    uint32_t duration_ticks; /* N: the move duration or sine period, >= 1 */
    uint32_t tick;           /* ticks since start, saturates */
    uint32_t phase_tick;     /* tick mod N, kept as a wrapping counter */
} mc_traj_clock_t;

/* Tick 0 of a segment of n >= 1 ticks. Cannot fail. */
void mc_traj_clock_start(mc_traj_clock_t *c, uint32_t n);
/* Back to tick 0 of the same segment. */
void mc_traj_clock_reset(mc_traj_clock_t *c);
/* One tick on: tick saturates at UINT32_MAX, phase wraps at N. Inline:
 * it runs every tick inside the trajectory's advance (a call cost as much
 * as its body). */
static inline void mc_traj_clock_advance(mc_traj_clock_t *c)
{
    if (c->tick < UINT32_MAX) {
        c->tick++;
    }
    c->phase_tick = ((c->phase_tick + 1u) >= c->duration_ticks) ? 0u : (c->phase_tick + 1u);
}
/* 1 once a MOVE has reached its end (always 0 for SINE, 1 for HOLD). */
int mc_traj_clock_done(const mc_traj_clock_t *c, mc_traj_kind_t kind);

#endif /* MC_TRAJ_CLOCK_H */
