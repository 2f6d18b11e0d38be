/* SPDX-License-Identifier: MIT */
/* mc_traj_clock.c - the trajectory's clock, shared by both arithmetics (mc_traj.h float,
 * mcq_traj.h fixed point): time is an integer tick count, so a long run does not accumulate
 * rounding; contract in mc_traj_clock.h. */
#include "mc_traj_clock.h"

void mc_traj_clock_start(mc_traj_clock_t *c, uint32_t n)
{
    c->duration_ticks = n;
    c->tick = 0u;
    c->phase_tick = 0u;
}

void mc_traj_clock_reset(mc_traj_clock_t *c)
{
    c->tick = 0u;
    c->phase_tick = 0u;
}

int mc_traj_clock_done(const mc_traj_clock_t *c, mc_traj_kind_t kind)
{
    if (kind == MC_TRAJ_HOLD) {
        return 1;
    }
    if (kind == MC_TRAJ_MOVE) {
        return (c->tick >= c->duration_ticks) ? 1 : 0;
    }
    return 0;
}
