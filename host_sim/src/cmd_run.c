/* SPDX-License-Identifier: MIT */
/* cmd_run.c - `host_sim run`: one closed-loop experiment. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "fault.h"
#include "mc_supsm.h"
#include "options.h"
#include "outpath.h"
#include "sim.h"

int cmd_run_main(int argc, char **argv)
{
    sim_opts_t o;
    sim_opts_default(&o);
    static fault_list_t faults;
    faults.n = 0u;
    o.faults = &faults;
    const char *csv_path = NULL;
    bool json = false;
    bool move_time_set = false;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        const int c = options_parse(argc, argv, &i, &o, &move_time_set);
        if (c < 0) {
            return 2;
        }
        if (c > 0) {
            continue;
        }
        if (strcmp(a, "--delta") == 0) {
            if (cli_parse_double(a, val, &o.delta) != 0) {
                return 2;
            }
            if (!(o.delta > 0.0)) {
                cli_error("--delta must be > 0, not %s", val);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--csv") == 0) {
            if (options_path(a, val, &csv_path) != 0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--json") == 0) {
            json = true;
        } else if (strcmp(a, "--fault") == 0) {
            char ferr[200];
            if (fault_parse(&faults, val, ferr, sizeof ferr) != 0) {
                cli_error("%s", ferr);
                return 2;
            }
            if (fault_is_can(faults.f[faults.n - 1u].kind)) {
                cli_error("--fault %s: the can_* kinds act on the HIL transport (host_sim hil)",
                          val);
                return 2;
            }
            i++;
        } else {
            return options_help_or_unknown("run", a, host_sim_usage, "host_sim --help");
        }
    }
    options_finish(&o, move_time_set);
    FILE *csv = NULL;
    if (csv_path != NULL && (csv = outpath_open(csv_path)) == NULL) {
        return 1;
    }
    sim_result_t r;
    char err[256];
    const int rc = sim_run(&o, &r, csv, err, sizeof err);
    if (csv != NULL && outpath_close(csv, csv_path) != 0) {
        cli_error("writing '%s' failed", csv_path);
        return 1;
    }
    if (rc != 0) {
        cli_error("%s", err);
        return 2;
    }
    char fj[512];
    sim_fault_json(&r, fj, sizeof fj);
    if (json) {
        sim_print_json(stdout, &o, &r, fj);
        fputc('\n', stdout);
    } else {
        printf("controller %s, arith %s, delta %.6g (vary %s), trajectory %s\n",
               sim_controller_name(o.controller), sim_arith_name(o.arith), o.delta,
               sim_vary_name(o.vary),
               sim_traj_name(o.trajectory));
        printf("  max tracking error  E%% = %.3f %%\n", r.max_error_pct);
        printf("  final error         %.2f counts\n", r.final_error_counts);
        printf("  stable              %s\n", r.stable ? "yes" : "no");
        printf("  |u| max             %.3f V\n", r.u_max_abs_v);
        printf("  chatter RMS         %.4f V\n", r.chatter_rms_v);
        printf("  max |theta|         %.4f rad%s\n", r.max_abs_theta_rad,
               r.nonfinite ? " (non-finite values seen)" : "");
        if (r.faults_latched != 0u || r.inject_tick >= 0) {
            printf("  faults             ");
            for (uint32_t b = 0; b < 16u; ++b) {
                if ((r.faults_latched & (1u << b)) != 0u) {
                    printf(" %s", mc_sup_fault_name((uint16_t)(1u << b)));
                }
            }
            printf("%s\n  injected at tick %lld, detected %lld, reaction %lld\n",
                   r.faults_latched == 0u ? " none" : "", (long long)r.inject_tick,
                   (long long)r.detect_tick, (long long)r.fault_tick);
        }
    }
    return 0;
}

