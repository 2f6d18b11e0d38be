/* SPDX-License-Identifier: MIT */
/*
 * sil_paper_row - one CTest case per row of the paper's Tables 1 and 2:
 * the firmware's paper-mode controller against the RH-8D plant must show
 * the paper's claims (Sec. 5.1):
 *   - stable for every delta, null steady-state error (final <= 5 counts);
 *   - delta <= 1: E% within 1 percentage point of the delta = 1 value;
 *   - 1 <= delta <= 20: E% non-decreasing (0.2 pp tolerance to the
 *     neighbour row below), and E%(20) >= 5 E%(1).
 * usage: sil_paper_row ROW(1..13) [design|payload] [float|fixed]
 * (payload only checks stability and the final error: the paper's shape
 * is a claim about the design-ratio experiment.)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim.h"
#include "sweep.h"

static int run_delta(const sim_opts_t *base, double delta, sim_result_t *r)
{
    sim_opts_t o = *base;
    o.delta = delta;
    char err[160];
    if (sim_run(&o, r, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "sim_run failed: %s\n", err);
        return -1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s ROW [design|payload] [float|fixed]\n", argv[0]);
        return 2;
    }
    const int row = atoi(argv[1]);
    if (row < 1 || row > SWEEP_ROWS) {
        fprintf(stderr, "row must be 1..%d\n", SWEEP_ROWS);
        return 2;
    }
    sim_opts_t o;
    sim_opts_default(&o);
    o.unchecked = true; /* the paper's rows, outside the drive's rules up to delta 20 */
    if (argc > 2 && strcmp(argv[2], "payload") == 0) {
        o.vary = SIM_VARY_PAYLOAD;
    }
    if (argc > 3 && strcmp(argv[3], "fixed") == 0) {
        o.arith = SIM_ARITH_FIXED;
    }
    const sweep_row_t *sr = &sweep_rows[row - 1];
    sim_result_t r;
    sim_result_t r1;
    if (run_delta(&o, sr->delta, &r) != 0 || run_delta(&o, 1.0, &r1) != 0) {
        return 1;
    }
    printf("row %d (table %d, delta %s, vary %s, arith %s): E%% = %.3f (paper %.2f), final "
           "%.2f counts, stable %s, E%%(1) = %.3f\n",
           row, sr->table, sr->label, sim_vary_name(o.vary), sim_arith_name(o.arith),
           r.max_error_pct, sr->paper_e_pct,
           r.final_error_counts, r.stable ? "yes" : "no", r1.max_error_pct);
    int fails = 0;
    if (!r.stable) {
        printf("FAIL: not stable\n");
        fails++;
    }
    if (!(r.final_error_counts <= 5.0)) {
        printf("FAIL: final error %.2f counts > 5\n", r.final_error_counts);
        fails++;
    }
    if (o.vary == SIM_VARY_DESIGN) {
        if (sr->delta <= 1.0 && !(r.max_error_pct <= r1.max_error_pct + 1.0 &&
                                  r.max_error_pct >= r1.max_error_pct - 1.0)) {
            printf("FAIL: E%% %.3f not within 1 pp of E%%(1) = %.3f\n", r.max_error_pct,
                   r1.max_error_pct);
            fails++;
        }
        if (sr->table == 1 && row > 1) {
            sim_result_t rp;
            if (run_delta(&o, sweep_rows[row - 2].delta, &rp) != 0) {
                return 1;
            }
            printf("  previous row delta %s: E%% = %.3f\n", sweep_rows[row - 2].label,
                   rp.max_error_pct);
            if (!(r.max_error_pct >= rp.max_error_pct - 0.2)) {
                printf("FAIL: E%% decreases from %.3f to %.3f by more than 0.2 pp\n",
                       rp.max_error_pct, r.max_error_pct);
                fails++;
            }
        }
        if (sr->delta == 20.0 && !(r.max_error_pct >= 5.0 * r1.max_error_pct)) {
            printf("FAIL: E%%(20) = %.3f < 5 x E%%(1) = %.3f\n", r.max_error_pct,
                   5.0 * r1.max_error_pct);
            fails++;
        }
    }
    return fails == 0 ? 0 : 1;
}
