/*
 * mc_rsmc.h - "robust" mode: tracking sliding-mode control with a
 * disturbance observer and on-line inertia adaptation.
 *
 * Why: the paper's law (mc_smc.h) evaluates the equivalent control on the
 * plant state and leaves the whole reference to the switching term, so it
 * lags by up to 80 % when J_a > J and chatters. This mode keeps the paper's
 * method - a sliding surface and an equivalent control, designed on the
 * model of eq. (2) - and changes three things:
 *
 * 1. Tracking form. With e = theta^ - theta*, the surface is
 *        s = e' + lambda e
 *    and the equivalent control makes s' = -K s on the model, including the
 *    reference feed-forward theta*'' and the friction of the model:
 *        a_cmd = theta*'' - lambda e' - K s
 *        u     = (a_cmd + a^ omega^ + mu^ w(omega*) - d^) / b^
 *    with a^ = v/J^, b^ = k/(J^ n), mu^ = xi/(J^ n), w(x) = x/(|x| + eps).
 * 2. Chattering reduction. The discontinuous term's job, rejecting the
 *    matched uncertainty, is done continuously by a third-order extended
 *    state observer (ESO) of [theta, omega, d] from the encoder, with all
 *    poles at -wo: d^ is the lumped unknown acceleration (friction error,
 *    inertia error, payload), and omega^ replaces the raw difference.
 * 3. Unknown inertia. J^ starts at rob_j0_ratio * J_a (below J_a, so the
 *    loop starts with less gain than designed: safe for any J up to 50 J_a
 *    above and J_a/5 below) and adapts while the reference accelerates:
 *        d ln J^/dt = clamp(-g d^ theta*'', +-rate_max)
 *    An inertia error leaves a d^ correlated with theta*'' (a heavier plant
 *    accelerates less than commanded: d^ theta*'' < 0, J^ grows). Using the
 *    reference acceleration, not a_cmd, as regressor keeps measurement
 *    noise out of the correlation; at standstill nothing adapts. J^ is kept
 *    in [J_a/50, 50 J_a].
 * Heavy payloads amplify encoder quantisation into volts (u scales with
 * J^), so the output passes a first-order low-pass whose time constant
 * grows with J^/J_ref (zero at and below J_ref). The observer is driven
 * with the filtered, clamped voltage actually applied.
 */
#ifndef MC_RSMC_H
#define MC_RSMC_H

#include <stdint.h>
#include "mc_config.h"
#include "mc_smc.h"

typedef struct {
    /* Fixed after init. */
    float lambda_rad_s;
    float k_rad_s;
    float l1_1_s;           /* observer gains 3 wo, 3 wo^2, wo^3 */
    float l2_1_s2;
    float l3_1_s3;
    float k_nm_per_v;
    float v_nm_s;
    float xi_nm;
    float gear_ratio;
    float adapt_gain;
    float adapt_max_1_s;
    float j_min_kg_m2;
    float j_max_kg_m2;
    float j0_kg_m2;
    float fric_eps_rad_s;
    float j_ref_kg_m2;
    float tau_per_j_s;
    float tau_max_s;
    float u_limit_v;
    /* State. */
    float res_rad;          /* theta^ - theta_meas of the previous tick */
    float theta_prev_rad;   /* previous measured angle */
    float omega_hat_rad_s;
    float d_hat_rad_s2;
    float j_hat_kg_m2;
    float u_filt_v;
    float u_prev_v;         /* last output beyond the guard level */
    float guard_score;
    uint32_t guard_trips;   /* times the gain guard halved J^ */
    int primed;
} mc_rsmc_t;

mc_status_t mc_rsmc_init(mc_rsmc_t *c, const mc_config_t *cfg);
/* Forget the state (observer, J^, filter); the next step re-primes the
 * observer on the measured angle. */
void mc_rsmc_reset(mc_rsmc_t *c);
/* One step. Uses in->theta_meas_rad and the reference; omega_est_rad_s is
 * not used (the observer estimates velocity). The output is already
 * clamped to u_limit. Cannot fail. */
mc_ctrl_out_t mc_rsmc_step(mc_rsmc_t *c, const mc_ctrl_in_t *in);

#endif /* MC_RSMC_H */
