/* SPDX-License-Identifier: MIT */
/* equiv.c - "host_sim equiv": the fixed-point path against the float path over the paper's 13 rows
 * (docs/fixed_point.md, "Equivalence"); contract in equiv.h. */
#include "equiv.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "mc_config.h"
#include "sim.h"
#include "sweep.h"

/* Relative changes of the real inertia that probe how well-conditioned a
 * row's closed loop is: 1 and 10 ppm, far below any identification
 * accuracy and far below anything that would matter physically. */
#define EQUIV_PROBES 4
static const double equiv_probe_dj[EQUIV_PROBES] = {-1e-5, -1e-6, 1e-6, 1e-5};

typedef struct {
    sim_result_t flt, fix;
    sim_result_t probe[EQUIV_PROBES];  /* float at J (1 + equiv_probe_dj[k]) */
    sim_result_t probe_fix[EQUIV_PROBES]; /* the same for fixed */
    sim_lockstep_t by_float, by_fixed; /* which path drove the plant */
} equiv_row_t;

static int run_row(const sim_opts_t *base, double delta, equiv_row_t *row)
{
    char err[160];
    sim_opts_t o = *base;
    o.delta = delta;
    o.arith = SIM_ARITH_FLOAT;
    if (sim_run(&o, &row->flt, NULL, err, sizeof err) != 0 ||
        sim_lockstep(&o, &row->by_float, err, sizeof err) != 0) {
        cli_error("%s", err);
        return -1;
    }
    for (int k = 0; k < EQUIV_PROBES; ++k) {
        o.plant_j_scale = 1.0 + equiv_probe_dj[k];
        o.arith = SIM_ARITH_FLOAT;
        if (sim_run(&o, &row->probe[k], NULL, err, sizeof err) != 0) {
            cli_error("%s", err);
            return -1;
        }
        o.arith = SIM_ARITH_FIXED;
        if (sim_run(&o, &row->probe_fix[k], NULL, err, sizeof err) != 0) {
            cli_error("%s", err);
            return -1;
        }
    }
    o.plant_j_scale = 1.0;
    o.arith = SIM_ARITH_FIXED;
    if (sim_run(&o, &row->fix, NULL, err, sizeof err) != 0 ||
        sim_lockstep(&o, &row->by_fixed, err, sizeof err) != 0) {
        cli_error("%s", err);
        return -1;
    }
    return 0;
}

typedef struct {
    double max_de_pct, max_dfinal, max_du_lsb, min_frac, max_float_ref, max_fixed_ref;
    unsigned max_dcode;
    int failures;
    int ill_conditioned;
} equiv_sum_t;

/* A row is ill-conditioned when either path breaks a closed-loop limit
 * against itself under one of the inertia probes: the loop is then at a
 * bifurcation (stick-slip hunting, chattering with a light payload) and
 * no two arithmetics - nor float against float - can be held to the
 * limit. Such rows are reported with both paths' spreads; asserted there
 * are the stable outcome, the lockstep limit, and that the two spreads
 * overlap within the limits. */
static bool ill_conditioned(const equiv_row_t *r)
{
    for (int k = 0; k < EQUIV_PROBES; ++k) {
        if (r->probe[k].stable != r->flt.stable ||
            fabs(r->probe[k].max_error_pct - r->flt.max_error_pct) > EQUIV_MAX_DE_PCT ||
            fabs(r->probe[k].final_error_counts - r->flt.final_error_counts) >
                EQUIV_MAX_DFINAL_COUNTS) {
            return true;
        }
        /* The same test on the fixed path: its stick-slip bifurcations lie
         * elsewhere (robust mode, multi, payload delta 3: final 3.47 counts
         * at J, 2.00 at J (1 +/- 1e-6)). */
        if (r->probe_fix[k].stable != r->fix.stable ||
            fabs(r->probe_fix[k].max_error_pct - r->fix.max_error_pct) > EQUIV_MAX_DE_PCT ||
            fabs(r->probe_fix[k].final_error_counts - r->fix.final_error_counts) >
                EQUIV_MAX_DFINAL_COUNTS) {
            return true;
        }
    }
    return false;
}

/* Fraction of ticks within 2 LSB and the largest |du|, worst of both
 * lockstep runs: fixed against float, or (ref_double) fixed against the
 * double evaluation of the same equations. */
static double lockstep_frac(const equiv_row_t *r, bool ref_double)
{
    const sim_lockstep_t *a = &r->by_float, *b = &r->by_fixed;
    const uint32_t oa = ref_double ? a->ticks_fixed_ref_over_2lsb : a->ticks_over_2lsb;
    const uint32_t ob = ref_double ? b->ticks_fixed_ref_over_2lsb : b->ticks_over_2lsb;
    const double fa = a->ticks > 0u ? 1.0 - (double)oa / (double)a->ticks : 0.0;
    const double fb = b->ticks > 0u ? 1.0 - (double)ob / (double)b->ticks : 0.0;
    return fmin(fa, fb);
}

static double lockstep_max(const equiv_row_t *r, bool ref_double)
{
    return ref_double ? fmax(r->by_float.max_du_fixed_ref_lsb, r->by_fixed.max_du_fixed_ref_lsb)
                      : fmax(r->by_float.max_du_lsb, r->by_fixed.max_du_lsb);
}

static void check_row(const char *vary, const char *label, const equiv_row_t *r,
                      bool ref_double, bool lockstep_limit, equiv_sum_t *sum)
{
    const bool ill = ill_conditioned(r);
    bool spreads_apart = false;
    const double de = fabs(r->fix.max_error_pct - r->flt.max_error_pct);
    const double dfin = fabs(r->fix.final_error_counts - r->flt.final_error_counts);
    if (ill) {
        double e_lo = r->flt.max_error_pct, e_hi = e_lo;
        double f_lo = r->flt.final_error_counts, f_hi = f_lo;
        double qe_lo = r->fix.max_error_pct, qe_hi = qe_lo;
        double qf_lo = r->fix.final_error_counts, qf_hi = qf_lo;
        for (int k = 0; k < EQUIV_PROBES; ++k) {
            qe_lo = fmin(qe_lo, r->probe_fix[k].max_error_pct);
            qe_hi = fmax(qe_hi, r->probe_fix[k].max_error_pct);
            qf_lo = fmin(qf_lo, r->probe_fix[k].final_error_counts);
            qf_hi = fmax(qf_hi, r->probe_fix[k].final_error_counts);
            e_lo = fmin(e_lo, r->probe[k].max_error_pct);
            e_hi = fmax(e_hi, r->probe[k].max_error_pct);
            f_lo = fmin(f_lo, r->probe[k].final_error_counts);
            f_hi = fmax(f_hi, r->probe[k].final_error_counts);
        }
        sum->ill_conditioned++;
        /* The two paths' spreads must still overlap within the limits. */
        spreads_apart = qe_lo > e_hi + EQUIV_MAX_DE_PCT || e_lo > qe_hi + EQUIV_MAX_DE_PCT ||
                        qf_lo > f_hi + EQUIV_MAX_DFINAL_COUNTS ||
                        f_lo > qf_hi + EQUIV_MAX_DFINAL_COUNTS;
        printf("  note vary %s delta %s: ill-conditioned: with the real J changed by "
               "-10..+10 ppm, float spans E%% %.4f..%.4f, final %.2f..%.2f counts; fixed "
               "spans E%% %.4f..%.4f, final %.2f..%.2f\n",
               vary, label, e_lo, e_hi, f_lo, f_hi, qe_lo, qe_hi, qf_lo, qf_hi);
    } else {
        sum->max_de_pct = fmax(sum->max_de_pct, de);
        sum->max_dfinal = fmax(sum->max_dfinal, dfin);
    }
    const double du = lockstep_max(r, ref_double);
    const double frac = lockstep_frac(r, ref_double);
    sum->max_du_lsb = fmax(sum->max_du_lsb, du);
    sum->min_frac = fmin(sum->min_frac, frac);
    sum->max_float_ref = fmax(sum->max_float_ref, r->by_float.max_du_float_ref_lsb);
    sum->max_fixed_ref = fmax(sum->max_fixed_ref, r->by_float.max_du_fixed_ref_lsb);
    const unsigned dc = r->by_float.max_dcode > r->by_fixed.max_dcode ? r->by_float.max_dcode
                                                                       : r->by_fixed.max_dcode;
    sum->max_dcode = dc > sum->max_dcode ? dc : sum->max_dcode;
    const char *what = NULL;
    if (r->fix.stable != r->flt.stable) {
        what = "stable outcome differs";
    } else if (!ill && de > EQUIV_MAX_DE_PCT) {
        what = "|dE%| above 0.05 pp";
    } else if (spreads_apart) {
        what = "ill-conditioned row: fixed and float spreads do not overlap";
    } else if (!ill && dfin > EQUIV_MAX_DFINAL_COUNTS) {
        what = "final errors more than 1 count apart";
    } else if (lockstep_limit && frac < EQUIV_MIN_FRAC) {
        what = ref_double ? "|u_fixed - u_double| > 2 LSB on more than 0.1 % of ticks"
                          : "|du| > 2 LSB on more than 0.1 % of ticks";
    }
    if (what != NULL) {
        printf("  FAIL vary %s delta %s: %s\n", vary, label, what);
        sum->failures++;
    }
}

int equiv_main(int argc, char **argv)
{
    sim_opts_t o;
    sim_opts_default(&o);
    o.unchecked = true; /* the paper's rows, up to delta 20 (sim.h) */
    bool vary_design = true, vary_payload = true;
    bool ref_double = false;
    bool lockstep_limit = true;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        int rc = 0;
        if (strcmp(a, "--vary") == 0) {
            if (val != NULL && strcmp(val, "design") == 0) {
                vary_payload = false;
            } else if (val != NULL && strcmp(val, "payload") == 0) {
                vary_design = false;
            } else if (val == NULL || strcmp(val, "both") != 0) {
                cli_error("--vary takes design, payload or both");
                return 2;
            }
        } else if (strcmp(a, "--duration") == 0) {
            rc = cli_parse_double(a, val, &o.duration_s);
            if (rc == 0 && !(o.duration_s >= 0.2 && o.duration_s <= 1.0e4)) {
                cli_error("--duration must be between 0.2 and 1e4 seconds");
                rc = -1;
            }
        } else if (strcmp(a, "--noise-counts") == 0) {
            rc = cli_parse_double(a, val, &o.noise_counts);
            if (rc == 0 && !(o.noise_counts >= 0.0)) {
                cli_error("--noise-counts must be >= 0");
                rc = -1;
            }
        } else if (strcmp(a, "--lockstep-ref") == 0) {
            if (val != NULL && strcmp(val, "float") == 0) {
                ref_double = false;
            } else if (val != NULL && strcmp(val, "double") == 0) {
                ref_double = true;
            } else {
                cli_error("--lockstep-ref takes float or double");
                return 2;
            }
        } else if (strcmp(a, "--controller") == 0) {
            if (val != NULL && strcmp(val, "paper") == 0) {
                o.controller = (int)MC_CTRL_PAPER;
            } else if (val != NULL && strcmp(val, "pid") == 0) {
                o.controller = (int)MC_CTRL_PID;
            } else if (val != NULL && strcmp(val, "robust") == 0) {
                o.controller = (int)MC_CTRL_ROBUST;
            } else {
                cli_error("--controller takes paper, robust or pid");
                return 2;
            }
        } else if (strcmp(a, "--trajectory") == 0) {
            if (val != NULL && strcmp(val, "move") == 0) {
                o.trajectory = SIM_TRAJ_MOVE;
                o.move_s = 1.0;
            } else if (val != NULL && strcmp(val, "sine") == 0) {
                o.trajectory = SIM_TRAJ_SINE;
                o.move_s = 2.0; /* the period run uses for sine */
            } else if (val != NULL && strcmp(val, "multi") == 0) {
                o.trajectory = SIM_TRAJ_MULTI;
                o.move_s = 1.0;
            } else {
                cli_error("--trajectory takes move, sine or multi");
                return 2;
            }
        } else if (strcmp(a, "--no-lockstep-limit") == 0) {
            /* Report the lockstep figures but assert the closed-loop limits
             * only: for the robust mode on sine and multi-segment moves,
             * whose lockstep comparison is ill-conditioned even double
             * against double (docs/fixed_point.md). */
            lockstep_limit = false;
            continue;
        } else if (strcmp(a, "--noise-seed") == 0) {
            rc = cli_parse_u64(a, val, &o.noise_seed);
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            puts("usage: host_sim equiv [--vary design|payload|both] [--duration S]\n"
                 "                      [--controller paper|robust|pid] [--trajectory move|sine|multi]\n"
                 "                      [--lockstep-ref float|double] [--no-lockstep-limit]\n"
                 "                      [--noise-counts RMS]\n"
                 "                      [--noise-seed N]\n"
                 "see host_sim --help");
            return 0;
        } else {
            cli_error("equiv: unknown option '%s' (see host_sim --help)", a);
            return 2;
        }
        if (rc != 0) {
            return 2;
        }
        i++;
    }

    equiv_sum_t sum = {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0u, 0, 0};
    double raw_de = 0.0, raw_dfin = 0.0;
    for (int v = 0; v < 2; ++v) {
        if ((v == 0 && !vary_design) || (v == 1 && !vary_payload)) {
            continue;
        }
        o.vary = (v == 0) ? SIM_VARY_DESIGN : SIM_VARY_PAYLOAD;
        const char *vn = sim_vary_name(o.vary);
        printf("\nequiv: controller %s, vary %s, trajectory %s, arith float vs fixed, %.0f s "
               "per run%s\n",
               sim_controller_name(o.controller), vn, sim_traj_name(o.trajectory), o.duration_s,
               o.noise_counts > 0.0 ? ", with encoder noise" : "");
        printf("  %-5s %8s %8s %7s %8s %8s %6s %5s | %8s %8s %6s | %8s %8s\n", "delta",
               "E%flt", "E%fix", "|dE%|", "fin flt", "fin fix", "|dfin|", "stab",
               ref_double ? "|du|dbl" : "max|du|", ">2LSB %", "dcode", "flt-dbl", "fix-dbl");
        for (int k = 0; k < SWEEP_ROWS; ++k) {
            equiv_row_t r;
            if (run_row(&o, sweep_rows[k].delta, &r) != 0) {
                return 2;
            }
            const double over = 100.0 * (1.0 - lockstep_frac(&r, ref_double));
            const unsigned dc = r.by_float.max_dcode > r.by_fixed.max_dcode
                                    ? r.by_float.max_dcode
                                    : r.by_fixed.max_dcode;
            printf("  %-5s %8.3f %8.3f %7.4f %8.2f %8.2f %6.2f %2s/%-2s | %8.3f %8.4f %6u |"
                   " %8.3f %8.3f\n",
                   sweep_rows[k].label, r.flt.max_error_pct, r.fix.max_error_pct,
                   fabs(r.fix.max_error_pct - r.flt.max_error_pct), r.flt.final_error_counts,
                   r.fix.final_error_counts,
                   fabs(r.fix.final_error_counts - r.flt.final_error_counts),
                   r.flt.stable ? "y" : "n", r.fix.stable ? "y" : "n",
                   lockstep_max(&r, ref_double), over, dc,
                   r.by_float.max_du_float_ref_lsb, r.by_float.max_du_fixed_ref_lsb);
            raw_de = fmax(raw_de, fabs(r.fix.max_error_pct - r.flt.max_error_pct));
            raw_dfin =
                fmax(raw_dfin, fabs(r.fix.final_error_counts - r.flt.final_error_counts));
            check_row(vn, sweep_rows[k].label, &r, ref_double, lockstep_limit, &sum);
        }
    }
    printf("\nequiv summary: closed loop, every row: max |dE%%| = %.4f pp, max |d final| = "
           "%.3f counts\n",
           raw_de, raw_dfin);
    printf("equiv summary: well-conditioned rows (all but %d): max |dE%%| = %.4f pp (limit "
           "%.2f), max |d final| = %.3f counts (limit %.0f)\n",
           sum.ill_conditioned, sum.max_de_pct, EQUIV_MAX_DE_PCT, sum.max_dfinal,
           EQUIV_MAX_DFINAL_COUNTS);
    printf("equiv summary: lockstep max |u_fixed - u_%s| = %.3f DAC LSB, max DAC code "
           "difference (fixed vs float) %u, ticks within 2 LSB >= %.4f %% (limit %.1f %%)\n",
           ref_double ? "double" : "float", sum.max_du_lsb, sum.max_dcode, 100.0 * sum.min_frac, 100.0 * EQUIV_MIN_FRAC);
    printf("equiv summary: against a double evaluation on the same counts: float max %.3f "
           "LSB, fixed max %.3f LSB\n",
           sum.max_float_ref, sum.max_fixed_ref);
    if (!lockstep_limit) {
        printf("equiv: the lockstep limit is reported, not asserted (--no-lockstep-limit)\n");
    }
    printf("equiv: %s\n", sum.failures == 0 ? "PASS" : "FAIL");
    return sum.failures == 0 ? 0 : 1;
}
