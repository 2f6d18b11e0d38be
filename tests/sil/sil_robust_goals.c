/* SPDX-License-Identifier: MIT */
/*
 * sil_robust_goals - the robust mode's goals (README "Beyond the paper"),
 * checked on every row of Tables 1-2 plus delta = 7 and 1/7, with one
 * configuration designed at J_a = J:
 *   stable; E% <= 1.0; final error <= 2 counts (moves);
 *   chatter <= 0.2 V and <= 1/5 of the paper mode's at the same case.
 * Cases where the goal is not met are listed in `known[]` with the bound
 * this design does reach and why; the test asserts that bound, so a
 * regression still fails. tests/sil/sil_robust_range.c covers off-model
 * plants and other moves.
 * usage: sil_robust_goals design|payload NOISE_COUNTS [move|sine|multi [float|fixed]]
 * (fixed: both the robust and the paper runs on the fixed-point path)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"

typedef struct {
    sim_vary_t vary;
    sim_traj_t traj;
    double delta_min;       /* applies to delta >= delta_min ... */
    double delta_max;       /* ... and <= delta_max */
    double noise_max;
    const char *what;       /* "final" or "chatter_ratio" or "E" */
    double bound;
    const char *why;
} known_t;

/* The one case this design does not meet (docs/robust_control.md, "Where it
 * falls short"): --vary design with J_a <= J/10, i.e. the estimate seeded
 * 10-20x below the real inertia on the sweep's friction-dominated move
 * (the real plant needs 0.57 V of Coulomb friction and 0.09 V for the
 * acceleration): J^ climbs from the seed at the estimator's rate while the
 * under-gained loop lags. The bound is what it reaches; a regression fails.
 * Noise-free J_a >= 15 J or a 20 J payload: the paper mode barely acts, so
 * the ratio to it is meaningless there; the absolute chatter (0.04-0.10 V)
 * meets the goal. */
static const known_t known[] = {
    {SIM_VARY_DESIGN, SIM_TRAJ_MOVE, 0.0, 0.11, 2.0, "E", 5.5,
     "J^ seeded 10-20x below J: grows at the estimator rate"},
    {SIM_VARY_DESIGN, SIM_TRAJ_SINE, 0.0, 0.11, 2.0, "E", 5.5,
     "J^ seeded 10-20x below J: grows at the estimator rate"},
    {SIM_VARY_DESIGN, SIM_TRAJ_MULTI, 0.0, 0.11, 2.0, "E", 5.5,
     "J^ seeded 10-20x below J: grows at the estimator rate"},
    {SIM_VARY_DESIGN, SIM_TRAJ_MOVE, 14.0, 21.0, 0.0, "chatter_ratio", 0.5,
     "noise-free, J_a >= 15 J: the paper mode hardly acts (ours < 0.2 V)"},
    {SIM_VARY_PAYLOAD, SIM_TRAJ_MOVE, 0.0, 0.06, 0.0, "chatter_ratio", 0.5,
     "noise-free 20 J payload: the paper mode hardly acts (ours 0.04 V)"},
};

static const known_t *find_known(sim_vary_t vary, sim_traj_t traj, double delta, double noise,
                                 const char *what)
{
    for (size_t i = 0; i < sizeof known / sizeof known[0]; ++i) {
        const known_t *k = &known[i];
        if (k->vary == vary && k->traj == traj && delta >= k->delta_min &&
            delta <= k->delta_max && noise <= k->noise_max && strcmp(k->what, what) == 0) {
            return k;
        }
    }
    return NULL;
}

static int check(const char *what, double value, double goal, sim_vary_t vary, sim_traj_t traj,
                 double delta, double noise)
{
    if (value <= goal) {
        return 0;
    }
    const known_t *k = find_known(vary, traj, delta, noise, what);
    if (k != NULL && value <= k->bound) {
        printf("    known: %s %.3f > goal %.3f (bound %.3f: %s)\n", what, value, goal, k->bound,
               k->why);
        return 0;
    }
    printf("    FAIL: %s %.3f > %.3f\n", what, value, k != NULL ? k->bound : goal);
    return 1;
}

int main(int argc, char **argv)
{
    if (argc < 3) {
        fprintf(stderr, "usage: %s design|payload NOISE [move|sine|multi]\n", argv[0]);
        return 2;
    }
    sim_opts_t base;
    sim_opts_default(&base);
    base.unchecked = true; /* the paper law's rows up to delta 20 are the reference */
    base.vary = strcmp(argv[1], "payload") == 0 ? SIM_VARY_PAYLOAD : SIM_VARY_DESIGN;
    base.noise_counts = atof(argv[2]);
    base.noise_seed = 11u;
    if (argc > 3 && strcmp(argv[3], "sine") == 0) {
        base.trajectory = SIM_TRAJ_SINE;
        base.move_s = 2.0;
    } else if (argc > 3 && strcmp(argv[3], "multi") == 0) {
        base.trajectory = SIM_TRAJ_MULTI;
    }
    if (argc > 4 && strcmp(argv[4], "fixed") == 0) {
        base.arith = SIM_ARITH_FIXED;
    }
    const double deltas[] = {20.0, 15.0, 10.0, 7.0, 5.0, 3.0, 2.0, 1.0,
                             1.0 / 2, 1.0 / 3, 1.0 / 5, 1.0 / 7, 1.0 / 10, 1.0 / 15, 1.0 / 20};
    int fails = 0;
    printf("robust mode, vary %s, noise %.1f counts, trajectory %s, arith %s\n",
           sim_vary_name(base.vary), base.noise_counts, sim_traj_name(base.trajectory),
           sim_arith_name(base.arith));
    for (size_t i = 0; i < sizeof deltas / sizeof deltas[0]; ++i) {
        sim_opts_t o = base;
        o.delta = deltas[i];
        sim_result_t rr;
        sim_result_t rp;
        char err[160];
        o.controller = 1; /* robust */
        if (sim_run(&o, &rr, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        o.controller = 0; /* paper, for the chatter comparison */
        if (sim_run(&o, &rp, NULL, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        const double ratio = rr.chatter_rms_v / rp.chatter_rms_v;
        printf("  delta %7.4f: E%% %.3f  final %.2f cnt  chatter %.3f V (paper %.3f, ratio "
               "%.2f)%s\n",
               o.delta, rr.max_error_pct, rr.final_error_counts, rr.chatter_rms_v,
               rp.chatter_rms_v, ratio, rr.stable ? "" : "  UNSTABLE");
        if (!rr.stable) {
            printf("    FAIL: not stable\n");
            fails++;
        }
        fails += check("E", rr.max_error_pct, 1.0, o.vary, o.trajectory, o.delta, o.noise_counts);
        if (o.trajectory != SIM_TRAJ_SINE) { /* a sine never comes to rest */
            fails += check("final", rr.final_error_counts, 2.0, o.vary, o.trajectory, o.delta,
                           o.noise_counts);
        }
        fails += check("chatter", rr.chatter_rms_v, 0.2, o.vary, o.trajectory, o.delta,
                       o.noise_counts);
        if (o.trajectory == SIM_TRAJ_MOVE) {
            fails += check("chatter_ratio", ratio, 0.2, o.vary, o.trajectory, o.delta,
                           o.noise_counts);
        }
    }
    printf("%s\n", fails == 0 ? "all goals met or within the documented bounds" : "FAILED");
    return fails == 0 ? 0 : 1;
}
