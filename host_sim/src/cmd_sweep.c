/* SPDX-License-Identifier: MIT */
/* cmd_sweep.c - `host_sim sweep`: the 13 rows of the paper's Tables 1 and 2. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "commands.h"
#include "options.h"
#include "outpath.h"
#include "sim.h"
#include "sweep.h"

static void print_table(int table, const sim_opts_t *base, const sweep_row_t *rows,
                        const sim_result_t *res)
{
    printf("\nTable %d (%s): controller %s, arith %s, vary %s%s\n", table,
           table == 1 ? "1 <= delta <= 20" : "1/20 <= delta <= 1",
           sim_controller_name(base->controller), sim_arith_name(base->arith),
           sim_vary_name(base->vary),
           base->noise_counts > 0.0 ? ", with encoder noise" : "");
    printf("  %-6s %9s %9s %9s %13s %7s\n", "delta", "J/J_a %", "paper E%", "our E%",
           "final [cnt]", "stable");
    for (int k = 0; k < SWEEP_ROWS; ++k) {
        const bool in_table = rows[k].table == table || (table == 2 && rows[k].delta == 1.0);
        if (!in_table) {
            continue;
        }
        printf("  %-6s %8.2f%% %9.2f %9.2f %13.2f %7s\n", rows[k].label,
               100.0 / rows[k].delta, rows[k].paper_e_pct, res[k].max_error_pct,
               res[k].final_error_counts, res[k].stable ? "yes" : "no");
    }
}

int cmd_sweep_main(int argc, char **argv)
{
    sim_opts_t o;
    sim_opts_default(&o);
    const char *json_path = NULL;
    const char *csv_dir = NULL;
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
        if (strcmp(a, "--json") == 0 || strcmp(a, "--csv-dir") == 0) {
            if (options_path(a, val, a[2] == 'j' ? &json_path : &csv_dir) != 0) {
                return 2;
            }
            i++;
        } else {
            return options_help_or_unknown("sweep", a, host_sim_usage, "host_sim --help");
        }
    }
    options_finish(&o, move_time_set);
    /* Every row's configuration and the drive's rules, before any output
     * is opened or any row runs. */
    for (int k = 0; k < SWEEP_ROWS; ++k) {
        sim_opts_t ro = o;
        ro.delta = sweep_rows[k].delta;
        char err[256];
        if (sim_check(&ro, err, sizeof err) != 0) {
            cli_error("row delta %s (Table %d): %s", sweep_rows[k].label, sweep_rows[k].table,
                      err);
            return 2;
        }
    }
    if (csv_dir != NULL && options_ensure_dir(csv_dir) != 0) {
        return 1;
    }
    FILE *jf = NULL;
    if (json_path != NULL && (jf = outpath_open(json_path)) == NULL) {
        return 1;
    }
    const bool progress = isatty(STDERR_FILENO) != 0;
    sim_result_t res[SWEEP_ROWS];
    char csv_names[SWEEP_ROWS][512];
    for (int k = 0; k < SWEEP_ROWS; ++k) {
        sim_opts_t ro = o;
        ro.delta = sweep_rows[k].delta;
        FILE *csv = NULL;
        csv_names[k][0] = '\0';
        if (csv_dir != NULL) {
            (void)snprintf(csv_names[k], sizeof csv_names[k], "%s/%s_%s_%s_row%02d.csv",
                           csv_dir, sim_controller_name(o.controller), sim_arith_name(o.arith),
                           sim_vary_name(o.vary), k + 1);
            if ((csv = outpath_open(csv_names[k])) == NULL) {
                if (jf != NULL) {
                    fclose(jf);
                }
                return 1;
            }
        }
        if (progress) {
            fprintf(stderr, "\rsweep: row %2d/%d (delta %s)   ", k + 1, SWEEP_ROWS,
                    sweep_rows[k].label);
        }
        char err[256];
        const int rc = sim_run(&ro, &res[k], csv, err, sizeof err);
        if (csv != NULL && fclose(csv) != 0) {
            cli_error("writing '%s' failed", csv_names[k]);
            if (jf != NULL) {
                fclose(jf);
            }
            return 1;
        }
        if (rc != 0) {
            cli_error("%s", err);
            if (jf != NULL) {
                fclose(jf);
            }
            return 2;
        }
    }
    if (progress) {
        fputs("\rsweep: done                      \n", stderr);
    }
    print_table(1, &o, sweep_rows, res);
    print_table(2, &o, sweep_rows, res);
    if (jf != NULL) {
        fputs("{\"runs\": [\n", jf);
        for (int k = 0; k < SWEEP_ROWS; ++k) {
            sim_opts_t ro = o;
            ro.delta = sweep_rows[k].delta;
            char extra[sizeof csv_names[0] + 128u];
            (void)snprintf(extra, sizeof extra,
                           ", \"table\": %d, \"delta_label\": \"%s\", \"paper_e_pct\": %.2f, "
                           "\"csv\": \"%.511s\"",
                           sweep_rows[k].table, sweep_rows[k].label, sweep_rows[k].paper_e_pct,
                           csv_names[k]);
            fputs("  ", jf);
            sim_print_json(jf, &ro, &res[k], extra);
            fputs(k + 1 < SWEEP_ROWS ? ",\n" : "\n", jf);
        }
        fputs("]}\n", jf);
        if (fclose(jf) != 0) {
            cli_error("writing '%s' failed", json_path);
            return 1;
        }
    }
    return 0;
}

