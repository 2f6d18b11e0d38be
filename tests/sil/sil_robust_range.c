/* SPDX-License-Identifier: MIT */
/*
 * sil_robust_range - the robust mode off the model and off the sweep's one
 * move (issue 11): for every plant of a set (friction, viscous, gain and
 * inertia at the ends of their ranges, alone and combined) and every move
 * of a set (0.05, 1 and 3 rad in 0.3, 1 and 3 s, the multi-segment move
 * with reversals, a sine), on one encoder, with 1 count RMS noise, J_a = J:
 *   every run bounded and stable;
 *   goal: E% <= 1.0 (or max error <= 10 counts), final error <= 2 counts
 *   (the per-move goal; chatter is a Monte Carlo p90 and sweep
 *   goal, so here only its worst value is bounded),
 * over the feasible runs (the real plant needs <= 8 V for the move).
 * Every run is repeated on RANGE_SEEDS noise seeds and its worst figures
 * over them decide (a final error that holds on one seed only is noise
 * luck); every move is judged after 2 s at rest (run_duration_s).
 * Runs that miss the goal are printed; the test asserts the pass count and
 * worst figures this design reaches on that encoder (bounds[] below, with
 * docs/robust_control.md "Where it falls short"), so a regression fails
 * while the gap stays visible; the final error is asserted at the issue's
 * 2 counts on every seed of every run.
 * usage: sil_robust_range COUNTS_PER_REV [float|fixed] [SEEDS [SEED_BASE]]
 * (other seeds than the default 8 from 1000 sample seeds no test uses)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"

#define RANGE_PI 3.14159265358979323846
#define RANGE_J 6.87e-5
#define RANGE_V 1.041e-3
#define RANGE_K 0.21
#define RANGE_XI 0.119
#define RANGE_N 50.0
/* Noise seeds each run is repeated on (the goal must hold on all). */
#define RANGE_SEEDS 8u

typedef struct {
    const char *name;
    double j, v, xi, k;
} range_plant_t;

typedef struct {
    sim_traj_t traj;
    double amp_rad, time_s;
} range_move_t;

static const range_plant_t plants[] = {
    {"nominal", 1.0, 1.0, 1.0, 1.0},       {"xi x0.5", 1.0, 1.0, 0.5, 1.0},
    {"xi x1.5", 1.0, 1.0, 1.5, 1.0},       {"v x0.5", 1.0, 0.5, 1.0, 1.0},
    {"v x1.5", 1.0, 1.5, 1.0, 1.0},        {"k x0.8", 1.0, 1.0, 1.0, 0.8},
    {"k x1.2", 1.0, 1.0, 1.0, 1.2},        {"J/20", 0.05, 1.0, 1.0, 1.0},
    {"20 J", 20.0, 1.0, 1.0, 1.0},         {"J/20 xi1.5 v1.5 k0.8", 0.05, 1.5, 1.5, 0.8},
    {"J/20 xi0.5 v0.5 k1.2", 0.05, 0.5, 0.5, 1.2}, {"20J xi0.5 v0.5 k1.2", 20.0, 0.5, 0.5, 1.2},
    {"20J xi1.5 v1.5 k0.8", 20.0, 1.5, 1.5, 0.8},
};

static const range_move_t moves[] = {
    {SIM_TRAJ_MOVE, 0.05, 0.3}, {SIM_TRAJ_MOVE, 0.05, 1.0}, {SIM_TRAJ_MOVE, 0.05, 3.0},
    {SIM_TRAJ_MOVE, 1.0, 0.3},  {SIM_TRAJ_MOVE, 1.0, 1.0},  {SIM_TRAJ_MOVE, 1.0, 3.0},
    {SIM_TRAJ_MOVE, 3.0, 0.3},  {SIM_TRAJ_MOVE, 3.0, 1.0},  {SIM_TRAJ_MOVE, 3.0, 3.0},
    {SIM_TRAJ_MULTI, 1.0, 1.0}, {SIM_TRAJ_MULTI, 0.2, 0.5}, {SIM_TRAJ_SINE, 1.0, 2.0},
};

/* What this design reaches per encoder (measured; see the file comment):
 * minimum number of runs meeting the goal, worst E%, worst final error. */
typedef struct {
    unsigned cpr;
    unsigned min_pass;
    double max_e_pct;
    double max_final_counts;
    double max_chatter_v;
} bound_t;

/* Measured at commit time over the 8 noise seeds of every run (float and
 * fixed alike at 90,000): 115, 115 and 117 of 146 feasible runs meet the
 * goal on all 8 (with one seed per run, before: 123, 117, 117). The misses
 * are E% misses: J/20 with low friction and high gain (the loop starts
 * 24x over-gained with little Coulomb damping: a breakaway burst before
 * the guard and the estimator pull J^ down), 20 J on 0.05-0.2 rad moves
 * (too little excitation to lift J^ quickly) and the short multi-segment
 * move (0.2 rad in 0.5 s; at 16,384 counts/rev 10.5-25 counts against the
 * 10-count goal). The final error meets the 2 counts on every seed
 * (worst 1.56, 1.61 and 1.76 counts; on 5 x 8 other seeds per run 1 of
 * 5,840 runs at 360,000 counts/rev missed, 2.36 counts). Before the
 * standstill integral's cap of 1.5 f^ and the wider rest smoothing at
 * 360,000 counts/rev: 3.05 and 2.96 counts here, 16 counts of hunting on
 * other seeds. The E% and chatter bounds carry ~5-10 % margin for the
 * fixed path and the seeds. The load-mode damping (issue 11, realistic
 * plant: 80-84 -> 87-90 % of Monte Carlo runs settled) costs two rigid
 * 20 J (xi 1.5, v 1.5, k 0.8) runs at 90,000 counts/rev, multi and sine
 * 1 rad: E% 1.30-1.32 against the 1.0 goal (met without it), and
 * lifts that grid's worst chatter 0.59 -> 0.665 V: 116 -> 114 runs. */
#define RANGE_FINAL_MAX_COUNTS 2.0
static const bound_t bounds[] = {
    {16384u, 115u, 20.0, RANGE_FINAL_MAX_COUNTS, 0.66},
    {90000u, 114u, 15.0, RANGE_FINAL_MAX_COUNTS, 0.70},
    {360000u, 117u, 12.0, RANGE_FINAL_MAX_COUNTS, 0.64},
};

/* Peak of |J n a + v n w + xi sgn w| / k over a quintic of amp in t. */
static double seg_peak_v(double amp, double t, const range_plant_t *p)
{
    double peak = 0.0;
    for (int i = 1; i < 200; ++i) {
        const double x = (double)i / 200.0;
        const double w = fabs(amp) * x * x * (30.0 - 60.0 * x + 30.0 * x * x) / t;
        const double a = fabs(amp) * x * (60.0 - 180.0 * x + 120.0 * x * x) / (t * t);
        const double u = (RANGE_J * p->j * RANGE_N * a + RANGE_V * p->v * RANGE_N * w +
                          RANGE_XI * p->xi) / (RANGE_K * p->k);
        peak = fmax(peak, fabs(u));
    }
    return peak;
}

static double u_req_v(const range_move_t *m, const range_plant_t *p)
{
    if (m->traj == SIM_TRAJ_MOVE) {
        return seg_peak_v(m->amp_rad, m->time_s, p);
    }
    if (m->traj == SIM_TRAJ_SINE) {
        /* theta = A (1 - cos(2 pi t/P))/2: peaks of a and w. */
        const double wn = 2.0 * RANGE_PI / m->time_s;
        const double a = 0.5 * m->amp_rad * wn * wn;
        const double w = 0.5 * m->amp_rad * wn;
        return (RANGE_J * p->j * RANGE_N * a + RANGE_V * p->v * RANGE_N * w +
                RANGE_XI * p->xi) / (RANGE_K * p->k);
    }
    /* multi: 1, -0.5, 0.25, 0 x A in 1, 1.5, 0.6, 0.4 x T (sim.c). */
    const double tgt[] = {1.0, -0.5, 0.25, 0.0};
    const double dur[] = {1.0, 1.5, 0.6, 0.4};
    double prev = 0.0;
    double peak = 0.0;
    for (int i = 0; i < 4; ++i) {
        peak = fmax(peak, seg_peak_v((tgt[i] - prev) * m->amp_rad, dur[i] * m->time_s, p));
        prev = tgt[i];
    }
    return peak;
}

/* Every move is judged after the same 2 s at rest: a single move gets its
 * time plus 2 s; the multi-segment move (segments commanded at 0, 2, 4.5,
 * 5.5 s, sim.c) the end of its last segment plus 2 s. (6 T + 3 s, used
 * before, left 0.3 s after the last segment at T = 0.5 s and ended inside
 * the third segment's rest below T = 0.45 s: a heavy load was judged while
 * still settling.) A sine runs three periods. */
static double run_duration_s(const range_move_t *m)
{
    if (m->traj == SIM_TRAJ_SINE) {
        return 3.0 * m->time_s;
    }
    if (m->traj == SIM_TRAJ_MOVE) {
        return m->time_s + 2.0;
    }
    const double start[] = {0.0, 2.0, 4.5, 5.5};
    const double dur[] = {1.0, 1.5, 0.6, 0.4};
    double end = 0.0;
    for (int i = 0; i < 4; ++i) {
        end = fmax(end, start[i] + dur[i] * m->time_s);
    }
    return end + 2.0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s COUNTS_PER_REV [float|fixed] [SEEDS [SEED_BASE]]\n", argv[0]);
        return 2;
    }
    const unsigned cpr = (unsigned)strtoul(argv[1], NULL, 10);
    const bound_t *bd = NULL;
    for (size_t i = 0; i < sizeof bounds / sizeof bounds[0]; ++i) {
        if (bounds[i].cpr == cpr) {
            bd = &bounds[i];
        }
    }
    if (bd == NULL) {
        fprintf(stderr, "no bounds for %u counts/rev\n", cpr);
        return 2;
    }
    const double count_rad = 2.0 * RANGE_PI / (double)cpr;
    const sim_arith_t arith =
        (argc > 2 && strcmp(argv[2], "fixed") == 0) ? SIM_ARITH_FIXED : SIM_ARITH_FLOAT;
    /* Noise seeds per run (default RANGE_SEEDS) and the first seed: other
     * values sample seeds no test uses (the bounds are asserted anyway). */
    const unsigned nseeds = (argc > 3) ? (unsigned)strtoul(argv[3], NULL, 10) : RANGE_SEEDS;
    const uint64_t seed_base = (argc > 4) ? strtoull(argv[4], NULL, 10) : 1000u;
    if (nseeds == 0u || nseeds > 1000u) {
        fprintf(stderr, "SEEDS must be 1..1000\n");
        return 2;
    }
    unsigned feasible = 0u;
    unsigned pass = 0u;
    int fails = 0;
    double worst_e = 0.0;
    double worst_fin = 0.0;
    double worst_ch = 0.0;
    unsigned runs = 0u;
    unsigned fin_miss = 0u;
    printf("robust mode off the model, %u counts/rev, 1 count RMS noise, arith %s, %u noise "
           "seeds per run\n",
           cpr, sim_arith_name(arith), nseeds);
    for (size_t ip = 0; ip < sizeof plants / sizeof plants[0]; ++ip) {
        for (size_t im = 0; im < sizeof moves / sizeof moves[0]; ++im) {
            const range_plant_t *p = &plants[ip];
            const range_move_t *m = &moves[im];
            if (u_req_v(m, p) > 8.0) {
                continue;
            }
            feasible++;
            /* The run's goal must hold on every noise seed: its worst
             * figures over the seeds decide. */
            const bool sine = m->traj == SIM_TRAJ_SINE;
            double row_e = 0.0;
            double row_fin = 0.0;
            double row_ch = 0.0;
            double row_fin_lo = 1e9;
            bool bounded = true;
            for (unsigned ks = 0u; ks < nseeds; ++ks) {
                sim_opts_t o;
                sim_opts_default(&o);
                o.controller = 1; /* robust */
                o.arith = arith;
                o.trajectory = m->traj;
                o.amplitude_rad = m->amp_rad;
                o.move_s = m->time_s;
                o.duration_s = run_duration_s(m);
                o.counts_per_rev = cpr;
                o.noise_counts = 1.0;
                o.noise_seed = seed_base + 17u * ip + im + 7919u * ks;
                o.plant_j_scale = p->j;
                o.plant_v_scale = p->v;
                o.plant_xi_scale = p->xi;
                o.plant_k_scale = p->k;
                sim_result_t r;
                char err[160];
                if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
                    fprintf(stderr, "%s\n", err);
                    return 1;
                }
                row_e = fmax(row_e, r.max_error_pct);
                row_ch = fmax(row_ch, r.chatter_rms_v);
                runs++;
                if (!sine) {
                    fin_miss += (r.final_error_counts > 2.0) ? 1u : 0u;
                    row_fin = fmax(row_fin, r.final_error_counts);
                    row_fin_lo = fmin(row_fin_lo, r.final_error_counts);
                }
                bounded = bounded && (r.stable || (sine && !r.nonfinite));
            }
            const double max_counts = row_e / 100.0 * m->amp_rad / count_rad;
            const bool e_ok = row_e <= 1.0 || max_counts <= 10.0;
            const bool f_ok = sine || row_fin <= 2.0;
            worst_e = fmax(worst_e, row_e);
            worst_fin = fmax(worst_fin, row_fin);
            worst_ch = fmax(worst_ch, row_ch);
            if (!bounded) {
                fails++;
            }
            if (e_ok && f_ok && bounded) {
                pass++;
            } else {
                printf("  %-22s %-5s %.2f rad %.1f s: E%% %.3f (%.1f counts) final %.2f",
                       p->name, sim_traj_name(m->traj), m->amp_rad, m->time_s, row_e, max_counts,
                       row_fin);
                if (!sine) {
                    printf(" (best seed %.2f)", row_fin_lo);
                }
                printf(" chatter %.3f V%s\n", row_ch, bounded ? "" : "  NOT STABLE");
            }
        }
    }
    printf("final error above 2 counts in %u of %u runs (%u noise seeds each)\n", fin_miss, runs,
           nseeds);
    printf("goal met in %u of %u feasible runs; worst E%% %.3f, final %.2f counts, chatter "
           "%.3f V\n",
           pass, feasible, worst_e, worst_fin, worst_ch);
    if (pass < bd->min_pass || worst_e > bd->max_e_pct || worst_fin > bd->max_final_counts ||
        worst_ch > bd->max_chatter_v) {
        printf("FAIL: below this design's measured bounds (%u runs, E%% %.3f, final %.2f, "
               "chatter %.3f)\n",
               bd->min_pass, bd->max_e_pct, bd->max_final_counts, bd->max_chatter_v);
        fails++;
    }
    printf("%s\n", fails == 0 ? (pass == feasible ? "all goals met" : "within the measured bounds")
                              : "FAILED");
    return fails == 0 ? 0 : 1;
}
