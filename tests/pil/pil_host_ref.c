/* SPDX-License-Identifier: MIT */
/*
 * pil_host_ref.c - the host side of a PIL comparison at full precision.
 *
 *   pil_host_ref DELTA design|payload DURATION_S move|sine
 *
 * Runs sim_run() exactly as `host_sim run --delta D --vary V --duration S --trajectory T`
 * does and prints max_error_pct and final_error_counts with 17 significant
 * digits (host_sim's JSON has 6), so tools/pil_run.py can report the true
 * x86-vs-Arm differences rather than print rounding.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "sim.h"

int main(int argc, char **argv)
{
    if (argc != 5) {
        fputs("usage: pil_host_ref DELTA design|payload DURATION_S move|sine\n", stderr);
        return 2;
    }
    sim_opts_t o;
    sim_opts_default(&o);
    o.unchecked = true; /* the PIL image runs its trajectory without the CAN service's rules */
    if (cli_parse_double("delta", argv[1], &o.delta) != 0 ||
        cli_parse_double("duration", argv[3], &o.duration_s) != 0) {
        return 2;
    }
    if (strcmp(argv[4], "sine") == 0) {
        o.trajectory = SIM_TRAJ_SINE;
        o.move_s = 2.0; /* host_sim's default sine period */
    }
    o.vary = strcmp(argv[2], "payload") == 0 ? SIM_VARY_PAYLOAD : SIM_VARY_DESIGN;
    sim_result_t r;
    char err[160];
    if (sim_run(&o, &r, NULL, err, sizeof err) != 0) {
        fprintf(stderr, "pil_host_ref: %s\n", err);
        return 2;
    }
    printf("{\"max_error_pct\": %.17g, \"final_error_counts\": %.17g, \"stable\": %s}\n",
           r.max_error_pct, r.final_error_counts, r.stable ? "true" : "false");
    return 0;
}
