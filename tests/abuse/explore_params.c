/* SPDX-License-Identifier: MIT */
/* Exploration (not a test): outcome of the nominal move per parameter value.
 * usage: explore_params PARAM_ID v1 v2 ...   or   explore_params grid */
#include <stdio.h>
#include <stdlib.h>
#include "abuse_loop.h"

int main(int argc, char **argv)
{
    mc_params_t d;
    mc_params_default(&d);
    if (argc < 3) {
        return 2;
    }
    const int id = atoi(argv[1]);
    for (int i = 2; i < argc; ++i) {
        float v[6];
        for (int k = 0; k < 6; ++k) {
            v[k] = d.v[k];
        }
        /* extra "k=v" pairs override other params */
        v[id] = strtof(argv[i], NULL);
        for (int k = 0; k < 6; ++k) {
            const char *e = getenv(k == 0 ? "P0" : k == 1 ? "P1" : k == 2 ? "P2" : k == 3 ? "P3" : k == 4 ? "P4" : "P5");
            if (e != NULL && k != id) {
                v[k] = strtof(e, NULL);
            }
        }
        abuse_move_result_t r;
        abuse_nominal_move(v, NULL, 1.0f, 1.0f, 2.0f, &r);
        printf("p%d=%-10g %-9s err %+.5f rms %.3f peak %.2f flips %u faults 0x%x refused %u\n", id,
               (double)v[id], abuse_outcome_name(r.outcome), (double)r.final_err_rad,
               (double)r.hold_u_rms_v, (double)r.hold_u_peak_v, r.hold_sign_flips, r.faults,
               r.refused_id);
    }
    return 0;
}
