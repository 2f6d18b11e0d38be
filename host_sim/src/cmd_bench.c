/* SPDX-License-Identifier: MIT */
/* cmd_bench.c - `host_sim bench`: simulation speed. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"
#include "commands.h"
#include "sim.h"
#include "sweep.h"

static double now_s(void)
{
    struct timespec ts;
    (void)clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cmd_bench_main(int argc, char **argv)
{
    sim_opts_t o;
    sim_opts_default(&o);
    o.duration_s = 2000.0;
    for (int i = 0; i < argc; ++i) {
        if (strcmp(argv[i], "--duration") == 0) {
            if (cli_parse_double(argv[i], i + 1 < argc ? argv[i + 1] : NULL, &o.duration_s) != 0) {
                return 2;
            }
            if (!(o.duration_s >= 1.0 && o.duration_s <= 1.0e6)) {
                cli_error("--duration must be between 1 and 1e6 seconds");
                return 2;
            }
            i++;
        } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            host_sim_usage(stdout);
            return 0;
        } else {
            cli_error("bench: unknown option '%s'", argv[i]);
            return 2;
        }
    }
    sim_result_t r;
    char err[160];
    o.trajectory = SIM_TRAJ_SINE;
    o.move_s = 2.0;
    double t0 = now_s();
    if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
        cli_error("%s", err);
        return 2;
    }
    const double long_wall = now_s() - t0;
    printf("bench: closed-loop run, %.0f simulated s (sine, paper mode, delta 1) in %.3f s wall\n",
           o.duration_s, long_wall);
    printf("bench: speed %.0f x real time (simulated s per wall s, one core)\n",
           o.duration_s / long_wall);
    sim_opts_default(&o);
    o.unchecked = true; /* the paper's rows, up to delta 20 (sim.h) */
    t0 = now_s();
    for (int k = 0; k < SWEEP_ROWS; ++k) {
        o.delta = sweep_rows[k].delta;
        if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
            cli_error("%s", err);
            return 2;
        }
    }
    printf("bench: full 13-row sweep (%.0f s simulated per row) in %.3f s wall\n", o.duration_s,
           now_s() - t0);
    return 0;
}

