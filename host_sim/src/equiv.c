#include "equiv.h"

#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sim.h"
#include "sweep.h"

/* Relative change of the real inertia that probes how well-conditioned a
 * row's closed loop is: 1 ppm, far below any identification accuracy. */
#define EQUIV_PROBE_DJ 1e-6

typedef struct {
    sim_result_t flt, fix;
    sim_result_t probe[2];             /* float at J (1 -/+ EQUIV_PROBE_DJ) */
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
    for (int k = 0; k < 2; ++k) {
        o.plant_j_scale = 1.0 + (k == 0 ? -EQUIV_PROBE_DJ : EQUIV_PROBE_DJ);
        if (sim_run(&o, &row->probe[k], NULL, err, sizeof err) != 0) {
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

/* A row is ill-conditioned when the float path itself moves by more than
 * a limit under the 1 ppm inertia probe: the closed loop is then at a
 * bifurcation (stick-slip hunting) and no two arithmetics can be held to
 * the limit. Such a row passes if the fixed result lies inside the float
 * results' envelope {J(1-p), J, J(1+p)} widened by the limit. */
static bool ill_conditioned(const equiv_row_t *r)
{
    for (int k = 0; k < 2; ++k) {
        if (r->probe[k].stable != r->flt.stable ||
            fabs(r->probe[k].max_error_pct - r->flt.max_error_pct) > EQUIV_MAX_DE_PCT ||
            fabs(r->probe[k].final_error_counts - r->flt.final_error_counts) >
                EQUIV_MAX_DFINAL_COUNTS) {
            return true;
        }
    }
    return false;
}

/* Distance of x from the interval spanned by a, b, c (0 inside). */
static double dist_envelope(double x, double a, double b, double c)
{
    const double lo = fmin(a, fmin(b, c)), hi = fmax(a, fmax(b, c));
    return x < lo ? lo - x : (x > hi ? x - hi : 0.0);
}

static void check_row(const char *vary, const char *label, const equiv_row_t *r,
                      equiv_sum_t *sum)
{
    const bool ill = ill_conditioned(r);
    const double de =
        ill ? dist_envelope(r->fix.max_error_pct, r->flt.max_error_pct,
                            r->probe[0].max_error_pct, r->probe[1].max_error_pct)
            : fabs(r->fix.max_error_pct - r->flt.max_error_pct);
    const double dfin =
        ill ? dist_envelope(r->fix.final_error_counts, r->flt.final_error_counts,
                            r->probe[0].final_error_counts, r->probe[1].final_error_counts)
            : fabs(r->fix.final_error_counts - r->flt.final_error_counts);
    if (ill) {
        sum->ill_conditioned++;
        printf("  note vary %s delta %s: ill-conditioned row, float under a 1 ppm inertia "
               "change: E%% %.4f / %.4f / %.4f, final %.2f / %.2f / %.2f counts; fixed "
               "checked against that envelope\n",
               vary, label, r->probe[0].max_error_pct, r->flt.max_error_pct,
               r->probe[1].max_error_pct, r->probe[0].final_error_counts,
               r->flt.final_error_counts, r->probe[1].final_error_counts);
    }
    const double du = fmax(r->by_float.max_du_lsb, r->by_fixed.max_du_lsb);
    const double frac = fmin(r->by_float.frac_within_2lsb, r->by_fixed.frac_within_2lsb);
    sum->max_de_pct = fmax(sum->max_de_pct, de);
    sum->max_dfinal = fmax(sum->max_dfinal, dfin);
    sum->max_du_lsb = fmax(sum->max_du_lsb, du);
    sum->min_frac = fmin(sum->min_frac, frac);
    sum->max_float_ref = fmax(sum->max_float_ref, r->by_float.max_du_float_ref_lsb);
    sum->max_fixed_ref = fmax(sum->max_fixed_ref, r->by_float.max_du_fixed_ref_lsb);
    const unsigned dc = r->by_float.max_dcode > r->by_fixed.max_dcode ? r->by_float.max_dcode
                                                                       : r->by_fixed.max_dcode;
    sum->max_dcode = dc > sum->max_dcode ? dc : sum->max_dcode;
    const char *what = NULL;
    if (r->fix.stable != r->flt.stable ||
        (ill && (r->fix.stable != r->probe[0].stable || r->fix.stable != r->probe[1].stable))) {
        what = "stable outcome differs";
    } else if (de > EQUIV_MAX_DE_PCT) {
        what = "|dE%| above 0.05 pp";
    } else if (dfin > EQUIV_MAX_DFINAL_COUNTS) {
        what = "final errors more than 1 count apart";
    } else if (frac < EQUIV_MIN_FRAC) {
        what = "|du| > 2 LSB on more than 0.1 % of ticks";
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
    bool vary_design = true, vary_payload = true;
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
        } else if (strcmp(a, "--noise-seed") == 0) {
            rc = cli_parse_u64(a, val, &o.noise_seed);
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            puts("usage: host_sim equiv [--vary design|payload|both] [--duration S]\n"
                 "                      [--noise-counts RMS] [--noise-seed N]\n"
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
        printf("\nequiv: controller %s, vary %s, arith float vs fixed, %.0f s per run%s\n",
               sim_controller_name(o.controller), vn, o.duration_s,
               o.noise_counts > 0.0 ? ", with encoder noise" : "");
        printf("  %-5s %8s %8s %7s %8s %8s %6s %5s | %8s %8s %6s | %8s %8s\n", "delta",
               "E%flt", "E%fix", "|dE%|", "fin flt", "fin fix", "|dfin|", "stab",
               "max|du|", ">2LSB %", "dcode", "flt-dbl", "fix-dbl");
        for (int k = 0; k < SWEEP_ROWS; ++k) {
            equiv_row_t r;
            if (run_row(&o, sweep_rows[k].delta, &r) != 0) {
                return 2;
            }
            const double over =
                100.0 * fmax(1.0 - r.by_float.frac_within_2lsb, 1.0 - r.by_fixed.frac_within_2lsb);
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
                   fmax(r.by_float.max_du_lsb, r.by_fixed.max_du_lsb), over, dc,
                   r.by_float.max_du_float_ref_lsb, r.by_float.max_du_fixed_ref_lsb);
            raw_de = fmax(raw_de, fabs(r.fix.max_error_pct - r.flt.max_error_pct));
            raw_dfin =
                fmax(raw_dfin, fabs(r.fix.final_error_counts - r.flt.final_error_counts));
            check_row(vn, sweep_rows[k].label, &r, &sum);
        }
    }
    printf("\nequiv summary: closed loop, every row: max |dE%%| = %.4f pp, max |d final| = "
           "%.3f counts\n",
           raw_de, raw_dfin);
    printf("equiv summary: checked (%d ill-conditioned row(s) against the float envelope): "
           "max |dE%%| = %.4f pp (limit %.2f), max |d final| = %.3f counts (limit %.0f)\n",
           sum.ill_conditioned, sum.max_de_pct, EQUIV_MAX_DE_PCT, sum.max_dfinal,
           EQUIV_MAX_DFINAL_COUNTS);
    printf("equiv summary: lockstep max |u_fixed - u_float| = %.3f DAC LSB, max DAC code "
           "difference %u, ticks within 2 LSB >= %.4f %% (limit %.1f %%)\n",
           sum.max_du_lsb, sum.max_dcode, 100.0 * sum.min_frac, 100.0 * EQUIV_MIN_FRAC);
    printf("equiv summary: against a double evaluation on the same counts: float max %.3f "
           "LSB, fixed max %.3f LSB\n",
           sum.max_float_ref, sum.max_fixed_ref);
    printf("equiv: %s\n", sum.failures == 0 ? "PASS" : "FAIL");
    return sum.failures == 0 ? 0 : 1;
}
