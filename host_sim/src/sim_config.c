/* SPDX-License-Identifier: MIT */
/* sim_config.c - the harness options as the drive's float and fixed
 * configurations and the plant's parameters. */
#include <math.h>
#include <stdio.h>

#include "mc_params.h"
#include "mc_status.h"
#include "mc_sup.h"
#include "sim_internal.h"

/* The rules' names and what each protects against (mc_config.h). */
static const char *rule_text(mc_cfg_combo_t r)
{
    switch (r) {
    case MC_CFG_COMBO_HOLD_HUNTS:
        return "hold_hunts (hold band under 0.75 count or 1.5 one-tick kicks: the hold hunts)";
    case MC_CFG_COMBO_HOLD_LOOSE:
        return "hold_loose (hold band over 0.7 mrad)";
    case MC_CFG_COMBO_RHO_WEAK:
        return "rho_weak (rho under 1.5 x the breakaway voltage xi/k)";
    case MC_CFG_COMBO_LAYER_STEEP:
        return "layer_steep (rho / gamma over 130)";
    case MC_CFG_COMBO_VEL_LOOP:
        return "vel_loop ((lambda J_a - v) n/k b_min T over 0.5: u_eq unstable at 1 ms)";
    case MC_CFG_COMBO_U_LIMIT:
        return "u_limit (u_limit under rho or the 1.5 V stale-encoder threshold)";
    case MC_CFG_COMBO_OK:
    default:
        return "none";
    }
}

/* A move the drive's MOVE check takes, in the drive's arithmetic (the
 * integer form takes whole milliseconds up to the frame's 65,535; longer
 * moves, which only host_sim can command, get the float rule). */
static bool move_ok(const sim_opts_t *o, const mc_config_t *cfg, const mcq_config_t *q,
                    double from_rad, double to_rad, double dur_s, uint32_t foll_urad)
{
    const double ms = dur_s * 1000.0;
    if (o->arith == SIM_ARITH_FIXED && ms >= 0.5 && ms < 65535.5) {
        return mcq_config_check_move(q, (int32_t)llround(from_rad * 1e6),
                                     (int32_t)llround(to_rad * 1e6), (uint16_t)llround(ms),
                                     foll_urad) == MC_OK;
    }
    return mc_config_check_move(cfg, (float)fabs(to_rad - from_rad), (float)dur_s,
                                (float)foll_urad / 1.0e6f) == MC_OK;
}

/* The drive's rules on the configuration and its moves (sim.h: unchecked). */
static int check_rules(const sim_opts_t *o, const mc_config_t *cfg, const mcq_config_t *q,
                       char *err, size_t errlen)
{
    mc_sup_limits_t lim;
    mc_sup_limits_default(&lim, o->counts_per_rev);
    const uint32_t stale_mv = (uint32_t)lim.stale_mv;
    const mc_cfg_combo_t r = (o->arith == SIM_ARITH_FIXED)
                                 ? mcq_config_combination_rule(q, stale_mv)
                                 : mc_config_combination_rule(cfg, (float)stale_mv / 1000.0f);
    char msg[200];
    if (r != MC_CFG_COMBO_OK) {
        (void)snprintf(msg, sizeof msg, "the drive refuses this set: rule %s; --unchecked runs it",
                       rule_text(r));
        sim_set_err(err, errlen, msg);
        return -1;
    }
    const uint32_t foll = (uint32_t)lim.following_urad;
    if (o->trajectory == SIM_TRAJ_MOVE &&
        !move_ok(o, cfg, q, 0.0, o->amplitude_rad, o->move_s, foll)) {
        (void)snprintf(msg, sizeof msg,
                       "the drive refuses this move (%.6g rad in %.6g s is beyond the tuning, "
                       "mc_config_check_move); --unchecked runs it", o->amplitude_rad, o->move_s);
        sim_set_err(err, errlen, msg);
        return -1;
    }
    if (o->trajectory == SIM_TRAJ_MULTI) {
        double from = 0.0;
        for (uint32_t i = 0u; i < SIM_MULTI_SEGMENTS; ++i) {
            const double to = sim_multi_segments[i].target * o->amplitude_rad;
            const double dur = sim_multi_segments[i].duration * o->move_s;
            if (!move_ok(o, cfg, q, from, to, dur, foll)) {
                (void)snprintf(msg, sizeof msg,
                               "the drive refuses segment %u of the multi move (%.6g rad in "
                               "%.6g s, mc_config_check_move); --unchecked runs it",
                               i + 1u, to - from, dur);
                sim_set_err(err, errlen, msg);
                return -1;
            }
            from = to;
        }
    }
    return 0;
}

int sim_config_to_fixed(const mc_config_t *f, mcq_config_t *q)
{
    /* The schema's conversion (mc_config_schema.h): round to nearest. */
    return (mc_config_to_fixed(f, q) == MC_OK) ? 0 : -1;
}

/* Validate the options and build the configuration of both paths. */
int sim_make_config(const sim_opts_t *o, bool need_fixed, mc_config_t *cfg,
                       mcq_config_t *qcfg, plant_params_t *pp, char *err, size_t errlen)
{
    if (!(isfinite(o->delta) && o->delta > 0.0)) {
        sim_set_err(err, errlen, "delta must be a finite number > 0");
        return -1;
    }
    if (!(isfinite(o->duration_s) && o->duration_s >= 0.2 && o->duration_s <= 1.0e6)) {
        sim_set_err(err, errlen, "duration must be between 0.2 s and 1e6 s");
        return -1;
    }
    if (!(isfinite(o->noise_counts) && o->noise_counts >= 0.0 && o->noise_counts <= 1.0e4)) {
        sim_set_err(err, errlen, "noise must be a finite RMS count >= 0");
        return -1;
    }

    const double scales[4] = {o->plant_j_scale, o->plant_v_scale, o->plant_xi_scale,
                              o->plant_k_scale};
    for (int i = 0; i < 4; ++i) {
        if (!(isfinite(scales[i]) && scales[i] > 0.0 && scales[i] <= 1.0e3)) {
            sim_set_err(err, errlen, "plant scales must be finite, > 0 and <= 1000");
            return -1;
        }
    }

    mc_config_default(cfg);
    plant_params_default(pp);
    pp->substeps = o->plant_substeps;
    /* Applied before --vary so the design model stays the nominal J. */
    const double j_nom = pp->j_kg_m2;
    pp->j_kg_m2 *= o->plant_j_scale;
    pp->v_nm_s *= o->plant_v_scale;
    pp->xi_nm *= o->plant_xi_scale;
    pp->k_nm_per_v *= o->plant_k_scale;
    if (o->vary == SIM_VARY_DESIGN) {
        cfg->design_j_kg_m2 = (float)(o->delta * j_nom);
    } else {
        pp->j_kg_m2 = pp->j_kg_m2 / o->delta;
    }
    sim_plant_terms_t terms;
    sim_plant_resolve(o, &terms);
    if (sim_plant_apply(&terms, j_nom, pp, err, errlen) != 0) {
        return -1;
    }
    cfg->rob_gear_k_nm_rad =
        (float)(isnan(o->gear_k_nm_rad) ? sim_plant_gear_k_config(&terms) : o->gear_k_nm_rad);
    cfg->ctrl_mode = (mc_ctrl_mode_t)o->controller;
    cfg->traj_amplitude_rad = (float)o->amplitude_rad;
    cfg->traj_kind = (o->trajectory == SIM_TRAJ_SINE) ? MC_TRAJ_SINE : MC_TRAJ_MOVE;
    if (o->trajectory == SIM_TRAJ_MULTI) {
        cfg->traj_amplitude_rad = 0.0f; /* segments are commanded below */
    }
    cfg->traj_duration_s = (float)o->move_s;
    cfg->enc_counts_per_rev = o->counts_per_rev;
    if (o->param_mask != 0u) {
        /* The CAN parameter set of this configuration, the --param values
         * over it, back through the drive's own mapping. */
        _Static_assert((int)MC_CAN_P_COUNT <= SIM_PARAMS_MAX, "param_v too small");
        mc_params_t p;
        mc_params_default(&p);
        p.v[MC_CAN_P_J_A] = cfg->design_j_kg_m2;
        p.v[MC_CAN_P_LAMBDA] = cfg->lambda_rad_s;
        p.v[MC_CAN_P_RHO] = cfg->rho_v;
        p.v[MC_CAN_P_GAMMA] = cfg->gamma_rad_s;
        p.v[MC_CAN_P_U_LIMIT] = cfg->u_limit_v;
        p.v[MC_CAN_P_VEL_TAU] = cfg->vel_tau_s;
        for (uint32_t id = 0u; id < (uint32_t)MC_CAN_P_COUNT; ++id) {
            if ((o->param_mask & (1u << id)) != 0u) {
                p.v[id] = o->param_v[id];
            }
        }
        mc_params_to_config(&p, cfg);
    }

    mc_status_t st = mc_config_validate(cfg);
    if (st != MC_OK) {
        char msg[96];
        (void)snprintf(msg, sizeof msg, "controller configuration rejected: %s",
                       mc_status_name(st));
        sim_set_err(err, errlen, msg);
        return -1;
    }
    if (!need_fixed) {
        mcq_config_default(qcfg); /* unused */
        return o->unchecked ? 0 : check_rules(o, cfg, qcfg, err, errlen);
    }
    if (sim_config_to_fixed(cfg, qcfg) != 0) {
        sim_set_err(err, errlen,
                "configuration outside the fixed-point ranges (docs/fixed_point.md)");
        return -1;
    }
    if (o->vary == SIM_VARY_DESIGN && (o->param_mask & (1u << MC_CAN_P_J_A)) == 0u) {
        /* The exact design inertia, not its float32 rounding (unless
         * --param j_a gave it: then the float value, as over CAN). */
        const double jn = o->delta * j_nom * 1e9;
        if (!(jn >= 0.5 && jn <= 1e8)) {
            sim_set_err(err, errlen, "design inertia outside the fixed-point range");
            return -1;
        }
        qcfg->design_j_nkgm2 = (uint32_t)llround(jn);
    }
    return o->unchecked ? 0 : check_rules(o, cfg, qcfg, err, errlen);
}

int sim_check(const sim_opts_t *o, char *err, size_t errlen)
{
    mc_config_t cfg;
    mcq_config_t qcfg;
    plant_params_t pp;
    return sim_make_config(o, o->arith == SIM_ARITH_FIXED, &cfg, &qcfg, &pp, err, errlen);
}

