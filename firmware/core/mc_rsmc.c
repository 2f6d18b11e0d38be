#include "mc_rsmc.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* Below this estimated speed the shaft counts as stuck for adaptation. */
#define MC_RSMC_ADAPT_MIN_RAD_S 0.02f
/* Gain guard (see mc_rsmc_step): reversals beyond 30 % of the limit,
 * score leak per tick, and the score that halves J^. */
#define MC_RSMC_GUARD_LEVEL 0.3f
#define MC_RSMC_GUARD_LEAK 0.98f
#define MC_RSMC_GUARD_TRIP 3.0f

mc_status_t mc_rsmc_init(mc_rsmc_t *c, const mc_config_t *cfg)
{
    if (c == NULL) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mc_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    const float wo = cfg->rob_wo_rad_s;
    c->lambda_rad_s = cfg->rob_lambda_rad_s;
    c->k_rad_s = cfg->rob_k_rad_s;
    c->l1_1_s = 3.0f * wo;
    c->l2_1_s2 = 3.0f * wo * wo;
    c->l3_1_s3 = wo * wo * wo;
    c->k_nm_per_v = cfg->k_nm_per_v;
    c->v_nm_s = cfg->v_nm_s;
    c->xi_nm = cfg->xi_nm;
    c->gear_ratio = cfg->gear_ratio;
    c->adapt_gain = cfg->rob_adapt_s3_rad2;
    c->adapt_max_1_s = cfg->rob_adapt_max_1_s;
    c->j_min_kg_m2 = cfg->design_j_kg_m2 / 50.0f;
    c->j_max_kg_m2 = cfg->design_j_kg_m2 * 50.0f;
    c->j0_kg_m2 = cfg->design_j_kg_m2 * cfg->rob_j0_ratio;
    c->fric_eps_rad_s = cfg->rob_fric_eps_rad_s;
    c->j_ref_kg_m2 = cfg->rob_j_ref_kg_m2;
    c->tau_per_j_s = cfg->rob_tau_per_j_s;
    c->tau_max_s = cfg->rob_tau_max_s;
    c->u_limit_v = cfg->u_limit_v;
    mc_rsmc_reset(c);
    return MC_OK;
}

void mc_rsmc_reset(mc_rsmc_t *c)
{
    c->res_rad = 0.0f;
    c->theta_prev_rad = 0.0f;
    c->omega_hat_rad_s = 0.0f;
    c->d_hat_rad_s2 = 0.0f;
    c->j_hat_kg_m2 = c->j0_kg_m2;
    c->u_filt_v = 0.0f;
    c->u_prev_v = 0.0f;
    c->guard_score = 0.0f;
    c->guard_trips = 0u;
    c->primed = 0;
}

static float clampf(float x, float lo, float hi)
{
    return (x < lo) ? lo : ((x > hi) ? hi : x);
}

mc_ctrl_out_t mc_rsmc_step(mc_rsmc_t *c, const mc_ctrl_in_t *in)
{
    const float t_s = MC_TICK_S;
    if (c->primed == 0) {
        c->res_rad = 0.0f;
        c->theta_prev_rad = in->theta_meas_rad;
        c->primed = 1;
    }
    /* Model of eq. (2) with the present inertia estimate. */
    const float jn = c->j_hat_kg_m2 * c->gear_ratio;
    const float b_hat = c->k_nm_per_v / jn;
    const float a_hat = c->v_nm_s / c->j_hat_kg_m2;
    const float mu_hat = c->xi_nm / jn;

    /* Observer correction with the new measurement. The angle estimate is
     * kept as its residual to the measurement (res = theta^ - theta_meas):
     * a float32 angle near 1 rad has a 1.2e-7 rad ulp, too coarse for the
     * observer's per-tick increments; the residual is a few counts. */
    float res = c->res_rad - (in->theta_meas_rad - c->theta_prev_rad);
    const float ez = -res;
    res += t_s * c->l1_1_s * ez;
    c->omega_hat_rad_s += t_s * c->l2_1_s2 * ez;
    c->d_hat_rad_s2 += t_s * c->l3_1_s3 * ez;

    /* Tracking sliding surface and equivalent control. */
    const float e = (in->theta_meas_rad - in->theta_ref_rad) + res;
    const float de = c->omega_hat_rad_s - in->omega_ref_rad_s;
    mc_ctrl_out_t out;
    out.s_rad_s = de + (c->lambda_rad_s * e);
    const float a_cmd =
        (in->alpha_ref_rad_s2 - (c->lambda_rad_s * de)) - (c->k_rad_s * out.s_rad_s);
    /* Friction feed-forward in the direction the surface wants to move,
     * omega* - lambda e: the reference's while it moves, toward the target
     * at standstill, so a shaft stuck a few counts off breaks away. */
    const float w = in->omega_ref_rad_s - (c->lambda_rad_s * e);
    const float fric = mu_hat * w / (fabsf(w) + c->fric_eps_rad_s);
    const float u_raw =
        (((a_cmd + (a_hat * c->omega_hat_rad_s)) + fric) - c->d_hat_rad_s2) / b_hat;

    /* Output low-pass scheduled on J^ (heavy loads only), then clamp. */
    const float excess = (c->j_hat_kg_m2 / c->j_ref_kg_m2) - 1.0f;
    const float tau = clampf(c->tau_per_j_s * excess, 0.0f, c->tau_max_s);
    c->u_filt_v += (t_s / (t_s + tau)) * (u_raw - c->u_filt_v);
    c->u_filt_v = clampf(c->u_filt_v, -c->u_limit_v, c->u_limit_v);
    out.u_v = c->u_filt_v;

    /* Gain guard: a voltage that keeps reversing near full scale is the
     * signature of too much loop gain, i.e. J^ far above the real inertia
     * (a lighter load than estimated, or an estimate misled by friction).
     * Each such reversal scores; the score leaks away; past the threshold
     * J^ is halved. Harmless when the loop is healthy: it never reverses
     * at large amplitude. */
    const float big = MC_RSMC_GUARD_LEVEL * c->u_limit_v;
    if (((out.u_v > big) && (c->u_prev_v < -big)) || ((out.u_v < -big) && (c->u_prev_v > big))) {
        c->guard_score += 1.0f;
    }
    c->guard_score *= MC_RSMC_GUARD_LEAK;
    if (c->guard_score > MC_RSMC_GUARD_TRIP) {
        c->j_hat_kg_m2 = clampf(0.5f * c->j_hat_kg_m2, c->j_min_kg_m2, c->j_max_kg_m2);
        c->guard_score = 0.0f;
        c->guard_trips++;
    }
    if (fabsf(out.u_v) > big) {
        c->u_prev_v = out.u_v;
    }

    /* Inertia adaptation on the reference acceleration (see header), only
     * while the shaft moves the way the reference does: at standstill d^
     * holds the static friction, which says nothing about inertia. */
    const float g_raw = -c->adapt_gain * c->d_hat_rad_s2 * in->alpha_ref_rad_s2;
    const bool moving = ((c->omega_hat_rad_s * in->omega_ref_rad_s) > 0.0f) &&
                       (fabsf(c->omega_hat_rad_s) > MC_RSMC_ADAPT_MIN_RAD_S);
    const float g = moving ? clampf(g_raw, -c->adapt_max_1_s, c->adapt_max_1_s) : 0.0f;
    c->j_hat_kg_m2 =
        clampf(c->j_hat_kg_m2 * (1.0f + (t_s * g)), c->j_min_kg_m2, c->j_max_kg_m2);

    /* Observer prediction with the voltage actually applied. */
    const float acc =
        (((b_hat * out.u_v) - (a_hat * c->omega_hat_rad_s)) - fric) + c->d_hat_rad_s2;
    c->res_rad = (res + (t_s * c->omega_hat_rad_s)) + (0.5f * t_s * t_s * acc);
    c->theta_prev_rad = in->theta_meas_rad;
    c->omega_hat_rad_s += t_s * acc;

    /* A non-finite state (only from a broken input) restarts the observer. */
    if (!isfinite(c->res_rad) || !isfinite(c->omega_hat_rad_s) ||
        !isfinite(c->d_hat_rad_s2) || !isfinite(out.u_v)) {
        mc_rsmc_reset(c);
        out.u_v = 0.0f;
    }
    return out;
}
