#include "mc_config.h"

#include <math.h>
#include <stddef.h>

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

void mc_config_default(mc_config_t *cfg)
{
    if (cfg == NULL) {
        return;
    }
    cfg->design_j_kg_m2 = MC_RH8D_J_KG_M2;
    cfg->k_nm_per_v = MC_RH8D_K_NM_PER_V;
    cfg->v_nm_s = MC_RH8D_V_NM_S;
    cfg->gear_ratio = MC_RH8D_GEAR_RATIO;
    cfg->xi_nm = MC_RH8D_XI_NM;

    /* lambda: sliding-mode time constant 33 ms, well inside the 1 s move and
     * far from the sampling limit (lambda*T = 0.03). */
    cfg->lambda_rad_s = 30.0f;
    /* rho: about 4x the Coulomb friction seen at the amplifier input
     * (xi/k = 0.57 V) so the reaching condition holds with margin. */
    cfg->rho_v = 2.5f;
    /* gamma: at standstill u_n must beat stiction (0.57 V); this gamma does
     * so for |e| > 2.8 counts, the resolution the paper's "null steady-state
     * error" needs. */
    cfg->gamma_rad_s = 0.02f;

    /* 2 ms low-pass: cuts the 0.07 rad/s quantisation steps of the raw 1 ms
     * difference by ~3x while adding ~2 ms of lag, far below 1/lambda. */
    cfg->vel_tau_s = 0.002f;

    cfg->traj_kind = MC_TRAJ_MOVE;
    cfg->traj_amplitude_rad = 1.0f;
    cfg->traj_duration_s = 1.0f;

    cfg->enc_counts_per_rev = MC_ENC_COUNTS_PER_REV_DEFAULT;
    cfg->u_limit_v = MC_U_MAX_V;
    cfg->ctrl_mode = MC_CTRL_PAPER;

    /* Robust mode, designed at J_a = J (README "Beyond the paper"). */
    cfg->rob_lambda_rad_s = 40.0f;
    cfg->rob_k_rad_s = 40.0f;
    cfg->rob_wo_rad_s = 250.0f;
    cfg->rob_adapt_rate_1_s = 40.0f;
    cfg->rob_adapt_u0_v = 0.1f;
    cfg->rob_adapt_max_1_s = 60.0f;
    cfg->rob_j0_ratio = 1.0f;
    cfg->rob_fric_eps_rad_s = 1.0e-6f; /* floor only: lambda x one count rules */
    cfg->rob_j_ref_kg_m2 = MC_RH8D_J_KG_M2;
    cfg->rob_tau_per_j_s = 0.002f;
    cfg->rob_tau_max_s = 0.02f;

    /* PID baseline: 150 rad/s velocity loop, position loop 5x slower. */
    cfg->pid_pos_kp_1_s = 30.0f;
    cfg->pid_vel_bw_rad_s = 150.0f;
    cfg->pid_vel_ti_s = 0.027f;
}

static int is_pos_finite(float x)
{
    return isfinite(x) && (x > 0.0f);
}

mc_status_t mc_config_validate(const mc_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    const float all[] = {cfg->design_j_kg_m2, cfg->k_nm_per_v, cfg->v_nm_s,
                         cfg->gear_ratio, cfg->lambda_rad_s, cfg->rho_v,
                         cfg->gamma_rad_s, cfg->vel_tau_s,
                         cfg->traj_amplitude_rad, cfg->traj_duration_s,
                         cfg->u_limit_v, cfg->xi_nm, cfg->rob_lambda_rad_s,
                         cfg->rob_k_rad_s, cfg->rob_wo_rad_s, cfg->rob_adapt_rate_1_s, cfg->rob_adapt_u0_v,
                         cfg->rob_adapt_max_1_s, cfg->rob_j0_ratio, cfg->rob_fric_eps_rad_s,
                         cfg->rob_j_ref_kg_m2, cfg->rob_tau_per_j_s, cfg->rob_tau_max_s,
                         cfg->pid_pos_kp_1_s, cfg->pid_vel_bw_rad_s, cfg->pid_vel_ti_s};
    for (size_t i = 0; i < (sizeof(all) / sizeof(all[0])); ++i) {
        if (!isfinite(all[i])) {
            return MC_ERR_NONFINITE;
        }
    }
    if (!is_pos_finite(cfg->design_j_kg_m2) || !is_pos_finite(cfg->k_nm_per_v) ||
        !is_pos_finite(cfg->v_nm_s) || !is_pos_finite(cfg->gear_ratio) ||
        !is_pos_finite(cfg->lambda_rad_s) || !is_pos_finite(cfg->rho_v) ||
        !is_pos_finite(cfg->gamma_rad_s)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->vel_tau_s < 0.0f) || (cfg->vel_tau_s > 1.0f)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->traj_duration_s < MC_TICK_S) || (cfg->traj_duration_s > 3600.0f) ||
        (fabsf(cfg->traj_amplitude_rad) > 1000.0f)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->enc_counts_per_rev < 4u) || (cfg->enc_counts_per_rev > 100000000u)) {
        return MC_ERR_RANGE;
    }
    if (!(cfg->u_limit_v > 0.0f) || (cfg->u_limit_v > MC_U_MAX_V)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->ctrl_mode != MC_CTRL_PAPER) && (cfg->ctrl_mode != MC_CTRL_ROBUST) &&
        (cfg->ctrl_mode != MC_CTRL_PID)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->xi_nm < 0.0f) || !is_pos_finite(cfg->rob_lambda_rad_s) ||
        !is_pos_finite(cfg->rob_k_rad_s) || !is_pos_finite(cfg->rob_j_ref_kg_m2) ||
        !is_pos_finite(cfg->rob_fric_eps_rad_s) || (cfg->rob_adapt_rate_1_s < 0.0f) || !is_pos_finite(cfg->rob_adapt_u0_v) ||
        (cfg->rob_adapt_max_1_s < 0.0f) || (cfg->rob_tau_per_j_s < 0.0f) ||
        (cfg->rob_tau_max_s < 0.0f) || (cfg->rob_tau_max_s > 1.0f) ||
        !((cfg->rob_j0_ratio >= 0.02f) && (cfg->rob_j0_ratio <= 50.0f))) {
        return MC_ERR_RANGE;
    }
    /* The discrete observer needs wo T < 0.5 (its gains 3 wo T must stay < 1.5). */
    if (!((cfg->rob_wo_rad_s > 0.0f) && ((cfg->rob_wo_rad_s * MC_TICK_S) <= 0.5f))) {
        return MC_ERR_RANGE;
    }
    if (!is_pos_finite(cfg->pid_pos_kp_1_s) || !is_pos_finite(cfg->pid_vel_bw_rad_s) ||
        !is_pos_finite(cfg->pid_vel_ti_s) || ((cfg->pid_vel_bw_rad_s * MC_TICK_S) > 1.0f)) {
        return MC_ERR_RANGE;
    }
    if ((cfg->traj_kind != MC_TRAJ_MOVE) && (cfg->traj_kind != MC_TRAJ_SINE) &&
        (cfg->traj_kind != MC_TRAJ_HOLD)) {
        return MC_ERR_RANGE;
    }
    return MC_OK;
}

/* --- combinations the paper controller can run with (mc_config.h) -------- */
mc_cfg_combo_t mc_config_combination_rule(const mc_config_t *cfg, float stale_u_v)
{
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
