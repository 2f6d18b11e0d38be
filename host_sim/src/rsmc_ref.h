/* SPDX-License-Identifier: MIT */
/*
 * rsmc_ref.h - the robust controller (firmware/core/mc_rsmc.c) evaluated in
 * double precision with the same order of operations: the reference both
 * arithmetic paths are measured against (host_sim equiv, tests/fixed).
 * Keep it in step with mc_rsmc_step.
 */
#ifndef RSMC_REF_H
#define RSMC_REF_H

#include "mcq_config.h"

typedef struct {
    double lambda, kk, l1, l2, l3, l1r, l2r, l3r, ma, ca, fa, rate, u0, gmax, eps, jref, tpj, tmax, ulim, count, eps_rest;
    double res, prev, om, d, jr, cr, fr, af, unf, uf, up, score, hold;
    double mm;                  /* the actuator's own inertia J_ref n/k (load-mode damping) */
    double djlo;                /* J^/J_ref where the damping's ramp starts (2; 0 compliant gear) */
    double dtau, dpos, dvel, dwpk, djpk; /* load-mode damping: torque, offset, its rate, peak |w*| */
    double ffg, ffpos, fflo;    /* compliant-gear feed-forward: windup n k/K (rad/V; 0 rigid), lead,
                                   the payload ratio's origin max(2, 0.7 J^/J_ref at the move's start) */
    int primed;
    int phase;          /* which estimate steps this tick */
    unsigned trips;     /* gain-guard trips */
    unsigned rest_ticks; /* ticks with the reference at rest, saturating at 100 */
} rsmc_ref_t;

/* Parameters from the scaled-integer configuration (the one both paths
 * are built from); state at rest, J^ = rob_j0_ratio * J_a. */
void rsmc_ref_init(rsmc_ref_t *m, const mcq_config_t *q);

/* One step: measured angle, reference angle/velocity/acceleration (rad);
 * returns the clamped output voltage. */
double rsmc_ref_step(rsmc_ref_t *m, double theta, double th_ref, double w_ref, double a_ref);

#endif /* RSMC_REF_H */
