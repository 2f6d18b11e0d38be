/* SPDX-License-Identifier: MIT */
/*
 * Property test (issue 16.2): random parameter sets, each written over CAN
 * one value at a time (refused writes retried in another order), then the
 * nominal move (1 rad in 1 s, 2 s hold) on the nominal RH-8D. Each set must
 * be refused up front (a PARAM_SET, ENABLE or the MOVE answered with an
 * error) or complete: at rest within 1 mrad, no fault, no output chatter.
 * Never a silent stall or a +/-rho chatter. The judge itself is checked on
 * sets that bypass the drive's rules (lambda 300, rho 10 / gamma 0.05).
 * usage: test_abuse_params [N_SETS [SEED]]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "abuse_loop.h"

static double urand(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*s >> 11) / 9007199254740992.0;
}

static void draw(uint64_t *seed, float v[6])
{
    for (uint32_t k = 0; k < 6u; ++k) {
        const mc_can_param_info_t *in = mc_can_param_info(k);
        const double u = urand(seed);
        if (k == MC_CAN_P_J_A || k == MC_CAN_P_LAMBDA || k == MC_CAN_P_GAMMA) {
            v[k] = (float)exp(log((double)in->min) + u * (log((double)in->max) - log((double)in->min)));
        } else {
            v[k] = (float)((double)in->min + u * (double)(in->max - in->min));
        }
    }
}

static int accepted(const float v[6])
{
    mc_config_t c;
    mc_config_default(&c);
    mc_params_t p;
    mc_params_default(&p);
    for (uint32_t k = 0; k < 6u; ++k) {
        p.v[k] = v[k];
    }
    mc_params_to_config(&p, &c);
    return mc_config_check_combination(&c, 1.5f) == MC_OK;
}

static void show(const char *tag, const float v[6], const abuse_move_result_t *r)
{
    printf("%s %s: j_a %.3g lambda %.4g rho %.3g gamma %.3g u_limit %.3g vel_tau %.3g | err %+.5f "
           "rms %.2f V flips %u faults 0x%x\n",
           tag, abuse_outcome_name(r->outcome), (double)v[0], (double)v[1], (double)v[2],
           (double)v[3], (double)v[4], (double)v[5], (double)r->final_err_rad,
           (double)r->hold_u_rms_v, r->hold_sign_flips, (unsigned)r->faults);
}

int main(int argc, char **argv)
{
    const int n = (argc > 1) ? atoi(argv[1]) : 400;
    uint64_t seed = (argc > 2) ? strtoull(argv[2], NULL, 10) : 16u;
    int fails = 0;
    abuse_move_result_t r;

    /* The judge sees what the drive's rules exist for. */
    const float stall[6] = {6.87e-5f, 300.0f, 2.5f, 0.02f, 10.0f, 0.002f}; /* in range, not a valid set */
    abuse_nominal_move_ex(stall, NULL, 1.0f, 1.0f, 2.0f, true, &r);
    if (r.outcome == ABUSE_COMPLETED || r.outcome == ABUSE_REFUSED) {
        show("judge missed a stall", stall, &r);
        fails++;
    }
    const float chatter[6] = {6.87e-5f, 30.0f, 10.0f, 0.05f, 10.0f, 0.002f};
    abuse_nominal_move_ex(chatter, NULL, 1.0f, 1.0f, 2.0f, true, &r);
    if (r.outcome != ABUSE_CHATTER) {
        show("judge missed a chatter", chatter, &r);
        fails++;
    }

    int count[5] = {0};
    int count_acc[5] = {0};
    for (int i = 0; i < n; ++i) {
        float v[6];
        draw(&seed, v); /* every in-range set */
        abuse_nominal_move(v, NULL, 1.0f, 1.0f, 2.0f, &r);
        count[r.outcome]++;
        if (r.outcome != ABUSE_REFUSED && r.outcome != ABUSE_COMPLETED) {
            show("in-range set", v, &r);
            fails++;
        }
        do { /* and one set the drive's rules accept */
            draw(&seed, v);
        } while (!accepted(v));
        abuse_nominal_move(v, NULL, 1.0f, 1.0f, 2.0f, &r);
        count_acc[r.outcome]++;
        if (r.outcome != ABUSE_REFUSED && r.outcome != ABUSE_COMPLETED) {
            show("accepted set", v, &r);
            fails++;
        }
    }
    printf("in-range sets: %d refused, %d completed, %d stalled, %d chatter, %d faulted\n",
           count[0], count[1], count[2], count[3], count[4]);
    printf("accepted sets: %d refused (move), %d completed, %d stalled, %d chatter, %d faulted\n",
           count_acc[0], count_acc[1], count_acc[2], count_acc[3], count_acc[4]);
    /* The property is only worth something if sets do get through. */
    if (count_acc[ABUSE_COMPLETED] < n / 4) {
        printf("too few accepted sets completed (%d of %d)\n", count_acc[ABUSE_COMPLETED], n);
        fails++;
    }
    return fails == 0 ? 0 : 1;
}
