/* SPDX-License-Identifier: MIT */
/* Exploration (not a test): random parameter sets, accepted by the drive's
 * checks or not, and the outcome of the nominal move for each.
 * usage: explore_random N SEED [all]  (all: also run sets the drive refuses,
 * bypassing nothing: they show as refused) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "abuse_loop.h"

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

int main(int argc, char **argv)
{
    const int n = argc > 1 ? atoi(argv[1]) : 50;
    uint64_t seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 1u;
    int counts[5] = {0};
    for (int i = 0; i < n; ++i) {
        float v[6];
        for (int k = 0; k < 6; ++k) {
            const mc_can_param_info_t *in = mc_can_param_info((uint32_t)k);
            const double u = urand(&seed);
            if (k == 0 || k == 1 || k == 3) { /* log-uniform */
                v[k] = (float)exp(log(in->min) + u * (log(in->max) - log(in->min)));
            } else {
                v[k] = (float)(in->min + u * (in->max - in->min));
            }
        }
        if (argc > 3 && strcmp(argv[3], "accepted") == 0) {
            mc_config_t c;
            mc_config_default(&c);
            mc_params_t pp;
            mc_params_default(&pp);
            for (int k = 0; k < 6; ++k) {
                pp.v[k] = v[k];
            }
            mc_params_to_config(&pp, &c);
            if (mc_config_check_combination(&c, 1.5f) != MC_OK) {
                --i;
                continue;
            }
        }
        abuse_move_result_t r;
        abuse_nominal_move(v, NULL, 1.0f, 1.0f, 2.0f, &r);
        counts[r.outcome]++;
        if (getenv("SHOWALL") != NULL || (r.outcome != ABUSE_REFUSED && r.outcome != ABUSE_COMPLETED)) {
            printf("%-9s j_a %.3g lam %.4g rho %.3g gam %.3g ulim %.3g tau %.3g | err %+.5f "
                   "rms %.2f flips %u faults 0x%x ref %u\n",
                   abuse_outcome_name(r.outcome), (double)v[0], (double)v[1], (double)v[2],
                   (double)v[3], (double)v[4], (double)v[5], (double)r.final_err_rad,
                   (double)r.hold_u_rms_v, r.hold_sign_flips, r.faults, r.refused_id);
        }
    }
    printf("refused %d completed %d stalled %d chatter %d faulted %d\n", counts[0], counts[1],
           counts[2], counts[3], counts[4]);
    return 0;
}
