/* SPDX-License-Identifier: MIT */
/* cmd_plant.c - `host_sim plant`: the open-loop plant on a voltage profile. */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "commands.h"
#include "options.h"
#include "plant_csv.h"

int cmd_plant_main(int argc, char **argv)
{
    const char *in_path = NULL;
    const char *out_path = NULL;
    double ratio = 1.0;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char *val = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "--input") == 0 || strcmp(a, "--output") == 0) {
            if (options_path(a, val, a[2] == 'i' ? &in_path : &out_path) != 0) {
                return 2;
            }
            i++;
        } else if (strcmp(a, "--payload-ratio") == 0) {
            if (cli_parse_double(a, val, &ratio) != 0) {
                return 2;
            }
            if (!(ratio > 0.0)) {
                cli_error("--payload-ratio must be > 0");
                return 2;
            }
            i++;
        } else {
            return options_help_or_unknown("plant", a, host_sim_usage, "host_sim --help");
        }
    }
    if (in_path == NULL || out_path == NULL) {
        cli_error("plant needs --input IN.csv and --output OUT.csv");
        return 2;
    }
    char err[256];
    const int rc = plant_csv_run(in_path, out_path, ratio, err, sizeof err);
    if (rc != 0) {
        cli_error("%s", err);
    }
    return rc;
}

