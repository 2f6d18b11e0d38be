/* SPDX-License-Identifier: MIT */
/* mc_config.c - the one configuration record of the drive; contract in mc_config.h. */
#include "mc_config.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include "mcq_config.h"

const char *mc_status_name(mc_status_t st)
{
    switch (st) {
    case MC_OK:
        return "ok";
    case MC_ERR_NULL:
        return "null pointer";
    case MC_ERR_RANGE:
        return "out of range";
    case MC_ERR_NONFINITE:
        return "not finite";
    case MC_ERR_STATE:
        return "wrong state";
    default:
        return "unknown status";
    }
}

/* The float value of a schema number: fixed value / scale, folded at
 * compile time (both exact in float here, so correctly rounded). */
#define MC_CFG_FV_REAL(v, s) ((float)(v) / (float)(s))
#define MC_CFG_FV_SREAL(v, s) ((float)(v) / (float)(s))
#define MC_CFG_FV_UINT(v, s) (v)
#define MC_CFG_FV_CTRL(v, s) (v)
#define MC_CFG_FV_TRAJ(v, s) (v)

#define MC_CFG_DEF(k, f, q, s, d, ...) .f = MC_CFG_FV_##k(d, s),

void mc_config_default(mc_config_t *cfg)
{
    static const mc_config_t defaults = {MC_CONFIG_TABLE(MC_CFG_DEF, MC_CFG_DEF)};
    if (cfg != NULL) {
        *cfg = defaults;
    }
}

static bool in_f(float x, float lo, float hi)
{
    return (x >= lo) && (x <= hi);
}

/* Finite check of a real field (0: fine), and its range check. */
#define MC_CFG_NF_REAL(x) (isfinite(x) ? 0u : 1u)
#define MC_CFG_NF_SREAL(x) (isfinite(x) ? 0u : 1u)
#define MC_CFG_NF_UINT(x) 0u
#define MC_CFG_NF_CTRL(x) 0u
#define MC_CFG_NF_TRAJ(x) 0u
#define MC_CFG_OK_REAL(x, s, lo, hi) in_f((x), MC_CFG_FV_REAL(lo, s), MC_CFG_FV_REAL(hi, s))
#define MC_CFG_OK_SREAL(x, s, lo, hi) in_f((x), MC_CFG_FV_SREAL(lo, s), MC_CFG_FV_SREAL(hi, s))
#define MC_CFG_OK_UINT(x, s, lo, hi) (mc_cfg_in_u32((x), (lo), (hi)) != 0)
#define MC_CFG_OK_CTRL(x, s, lo, hi) \
    (mc_cfg_in_u32((uint32_t)(x), (uint32_t)(lo), (uint32_t)(hi)) != 0)
#define MC_CFG_OK_TRAJ(x, s, lo, hi) MC_CFG_OK_CTRL(x, s, lo, hi)

#define MC_CFG_NF(k, f, ...) nonfinite += MC_CFG_NF_##k(cfg->f);
#define MC_CFG_OK(k, f, q, s, d, lo, hi, ...) \
    ok = ok && MC_CFG_OK_##k(cfg->f, s, lo, hi);

mc_status_t mc_config_validate(const mc_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    uint32_t nonfinite = 0u;
    MC_CONFIG_TABLE(MC_CFG_NF, MC_CFG_NF)
    if (nonfinite != 0u) {
        return MC_ERR_NONFINITE;
    }
    bool ok = true;
    MC_CONFIG_TABLE(MC_CFG_OK, MC_CFG_OK)
    return ok ? MC_OK : MC_ERR_RANGE;
}

/* round(x * scale) within [lo, hi]; x is in range (validated), so only
 * a float limit (the float nearest the decimal one, e.g. 0.1f) can round
 * one unit past it: that is the limit. */
static int64_t fx_round(float x, uint32_t scale, int64_t lo, int64_t hi)
{
    int64_t v = llround((double)x * (double)scale);
    if (v < lo) {
        v = lo;
    } else if (v > hi) {
        v = hi;
    } else {
        /* inside */
    }
    return v;
}

#define MC_CFG_FX_REAL(x, s, lo, hi) (uint32_t)fx_round((x), (s), (int64_t)(lo), (int64_t)(hi))
#define MC_CFG_FX_SREAL(x, s, lo, hi) (int32_t)fx_round((x), (s), (int64_t)(lo), (int64_t)(hi))
#define MC_CFG_FX_UINT(x, s, lo, hi) (x)
#define MC_CFG_FX_CTRL(x, s, lo, hi) (x)
#define MC_CFG_FX_TRAJ(x, s, lo, hi) (x)
#define MC_CFG_TOQ(k, f, q, s, d, lo, hi, ...) \
    out->q = MC_CFG_FX_##k(in->f, s, lo, hi);

mc_status_t mc_config_to_fixed(const mc_config_t *f, struct mcq_config_s *q)
{
    if ((f == NULL) || (q == NULL)) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mc_config_validate(f);
    if (st != MC_OK) {
        return st;
    }
    const mc_config_t *in = f;
    mcq_config_t *out = q;
    MC_CONFIG_TABLE(MC_CFG_TOQ, MC_CFG_TOQ)
    return mcq_config_validate(out);
}

#define MC_CFG_FF_REAL(x, s) ((float)(x) / (float)(s))
#define MC_CFG_FF_SREAL(x, s) ((float)(x) / (float)(s))
#define MC_CFG_FF_UINT(x, s) (x)
#define MC_CFG_FF_CTRL(x, s) (x)
#define MC_CFG_FF_TRAJ(x, s) (x)
#define MC_CFG_TOF(k, f, q, s, ...) out->f = MC_CFG_FF_##k(in->q, s);

void mc_config_from_fixed(const struct mcq_config_s *q, mc_config_t *f)
{
    const mcq_config_t *in = q;
    mc_config_t *out = f;
    MC_CONFIG_TABLE(MC_CFG_TOF, MC_CFG_TOF)
}

/* --- combinations the paper controller can run with (mc_config.h) -------- */
mc_cfg_combo_t mc_config_combination_rule(const mc_config_t *cfg, float stale_u_v)
{
    if (cfg->ctrl_mode != MC_CTRL_PAPER) {
        /* lambda, rho and gamma are the paper law's; the clamp rule holds for every law. */
        return (cfg->u_limit_v < stale_u_v) ? MC_CFG_COMBO_U_LIMIT : MC_CFG_COMBO_OK;
    }
    const float u_b_v = cfg->xi_nm / cfg->k_nm_per_v;
    const float q_rad = MC_TWO_PI_F / (float)cfg->enc_counts_per_rev;
    if (cfg->rho_v < (MC_CFG_RHO_MIN_BREAKAWAY * u_b_v)) {
        return MC_CFG_COMBO_RHO_WEAK;
    }
    /* rho > u_b here, so the band is finite and positive. */
    const float band_rad = (cfg->gamma_rad_s * u_b_v) / ((cfg->rho_v - u_b_v) * cfg->lambda_rad_s);
    /* The largest one-tick kick of the switching term on the lightest plant
     * moves the shaft 0.5 b_min T^2 (rho - u_b): the band must hold 1.5 of it. */
    const float b_min = cfg->k_nm_per_v / (MC_RH8D_J_KG_M2 * cfg->gear_ratio);
    const float kick_rad = 0.5f * b_min * MC_TICK_S * MC_TICK_S * (cfg->rho_v - u_b_v);
    if ((band_rad < (MC_CFG_HOLD_BAND_MIN_COUNTS * q_rad)) ||
        (band_rad < (MC_CFG_HOLD_KICK_RATIO * kick_rad))) {
        return MC_CFG_COMBO_HOLD_HUNTS;
    }
    if (band_rad > MC_CFG_HOLD_BAND_MAX_RAD) {
        return MC_CFG_COMBO_HOLD_LOOSE;
    }
    if (cfg->rho_v > (MC_CFG_LAYER_SLOPE_MAX * cfg->gamma_rad_s)) {
        return MC_CFG_COMBO_LAYER_STEEP;
    }
    const float k_v_s = ((cfg->lambda_rad_s * cfg->design_j_kg_m2) - cfg->v_nm_s) *
                        cfg->gear_ratio / cfg->k_nm_per_v;
    if ((fabsf(k_v_s) * b_min * MC_TICK_S) > MC_CFG_VEL_LOOP_GAIN_MAX) {
        return MC_CFG_COMBO_VEL_LOOP;
    }
    if ((cfg->u_limit_v < stale_u_v) || (cfg->u_limit_v < cfg->rho_v)) {
        return MC_CFG_COMBO_U_LIMIT;
    }
    return MC_CFG_COMBO_OK;
}

mc_status_t mc_config_check_combination(const mc_config_t *cfg, float stale_u_v)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    return (mc_config_combination_rule(cfg, stale_u_v) == MC_CFG_COMBO_OK) ? MC_OK : MC_ERR_RANGE;
}

mc_status_t mc_config_check_move(const mc_config_t *cfg, float delta_rad, float duration_s,
                                 float following_limit_rad)
{
    if ((cfg == NULL) || !(duration_s > 0.0f)) {
        return MC_ERR_RANGE;
    }
    if (cfg->ctrl_mode != MC_CTRL_PAPER) {
        return MC_OK; /* the speed bound below is the paper law's */
    }
    const float d = fabsf(delta_rad);
    if (!(d > 0.0f)) {
        return MC_OK;
    }
    const float a_rad_s2 = (5.774f * d) / (duration_s * duration_s);
    const float u_b_v = cfg->xi_nm / cfg->k_nm_per_v;
    const float acc_v = (cfg->design_j_kg_m2 * cfg->gear_ratio * a_rad_s2) / cfg->k_nm_per_v;
    const float visc_v_s = (cfg->v_nm_s * cfg->gear_ratio) / cfg->k_nm_per_v;
    /* K + v n / k = lambda J_a n / k > 0: what u_eq and viscosity take per rad/s. */
    const float drag_v_s = (cfg->lambda_rad_s * cfg->design_j_kg_m2 * cfg->gear_ratio) /
                           cfg->k_nm_per_v;
    /* Cruise authority; the acceleration's share counts only against u_limit
     * (peak speed and peak acceleration of a quintic do not coincide). */
    const float w_max_rad_s = ((0.9f * cfg->rho_v) - u_b_v) / drag_v_s;
    const float w_pk_rad_s = (1.875f * d) / duration_s;
    if (!(w_max_rad_s > 0.0f) ||
        ((u_b_v + (visc_v_s * w_pk_rad_s) + acc_v) > cfg->u_limit_v) ||
        ((d / w_max_rad_s) > (MC_CFG_MOVE_TIME_RATIO * duration_s))) {
        return MC_ERR_RANGE;
    }
    /* The reference's lead over a shaft limited to w_max, at 16 points of
     * the quintic 10x^3 - 15x^4 + 6x^5 (bounded loop). */
    if ((following_limit_rad > 0.0f) && (w_max_rad_s < w_pk_rad_s)) {
        for (uint32_t i = 1u; i <= 16u; ++i) {
            const float x = (float)i / 16.0f;
            const float x3 = x * x * x;
            const float ref = d * x3 * (10.0f + (x * (-15.0f + (6.0f * x))));
            if ((ref - (w_max_rad_s * x * duration_s)) > (0.5f * following_limit_rad)) {
                return MC_ERR_RANGE;
            }
        }
    }
    return MC_OK;
}
