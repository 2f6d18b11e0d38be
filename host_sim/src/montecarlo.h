/*
 * montecarlo.h - `host_sim montecarlo`: many closed-loop runs on randomly
 * drawn plants and moves, spread over forked worker processes, summarised
 * as percentiles with a replay command for the worst runs.
 */
#ifndef MONTECARLO_H
#define MONTECARLO_H

#include <stdint.h>

#include "sim.h"

/* Draw run `index` of a Monte Carlo with master seed `seed` into o (which
 * must hold the defaults plus the controller). A pure function of
 * (seed, index): the same run is drawn whatever --jobs is. */
void montecarlo_draw(uint64_t seed, uint32_t index, sim_opts_t *o);

/* Entry point of the subcommand; argv excludes "montecarlo". Returns the
 * process exit status (0 ok, 1 runtime failure, 2 bad usage). */
int montecarlo_main(int argc, char **argv);

#endif /* MONTECARLO_H */
