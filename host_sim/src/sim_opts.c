/* SPDX-License-Identifier: MIT */
/* sim_opts.c - defaults and names of the harness options, the multi-segment move. */
#include <math.h>
#include <stdio.h>

#include "metrics.h"
#include "sim_internal.h"

const sim_segment_t sim_multi_segments[SIM_MULTI_SEGMENTS] = {
    {0u, 1.0, 1.0},
    {2000u, -0.5, 1.5},
    {4500u, 0.25, 0.6},
    {5500u, 0.0, 0.4},
};

void sim_opts_default(sim_opts_t *o)
{
    o->delta = 1.0;
    o->vary = SIM_VARY_DESIGN;
    o->controller = (int)MC_CTRL_PAPER;
    o->trajectory = SIM_TRAJ_MOVE;
    o->amplitude_rad = 1.0;
    o->move_s = 1.0;
    o->duration_s = 8.0;
    o->noise_counts = 0.0;
    o->noise_seed = 1u;
    o->counts_per_rev = MC_ENC_COUNTS_PER_REV_DEFAULT;
    o->plant_substeps = 1u;
    o->arith = SIM_ARITH_FLOAT;
    o->plant_j_scale = 1.0;
    o->plant_v_scale = 1.0;
    o->plant_xi_scale = 1.0;
    o->plant_k_scale = 1.0;
    o->plant_model = SIM_PLANT_IDEAL;
    o->plant_terms.amp_tau_s = nan("");
    o->plant_terms.delay_ticks = UINT32_MAX;
    o->plant_terms.breakaway_scale = nan("");
    o->plant_terms.stribeck_rad_s = nan("");
    o->plant_terms.stiffness_scale = nan("");
    o->plant_terms.hysteresis_scale = nan("");
    o->gear_k_nm_rad = nan("");
    o->faults = NULL;
    o->param_mask = 0u;
    o->unchecked = false;
}

const char *sim_vary_name(sim_vary_t v)
{
    return (v == SIM_VARY_PAYLOAD) ? "payload" : "design";
}

const char *sim_traj_name(sim_traj_t t)
{
    return (t == SIM_TRAJ_SINE) ? "sine" : ((t == SIM_TRAJ_MULTI) ? "multi" : "move");
}

/* Index = mc_ctrl_mode_t value. */
const char *const sim_controller_names[SIM_CONTROLLERS] = {"paper", "robust", "pid"};
_Static_assert(MC_CTRL_PAPER == 0 && MC_CTRL_ROBUST == 1 && MC_CTRL_PID == 2,
               "sim_controller_names follows mc_ctrl_mode_t");

const char *sim_controller_name(int controller)
{
    return (controller >= 0 && controller < SIM_CONTROLLERS) ? sim_controller_names[controller]
                                                              : "unknown";
}

const char *sim_arith_name(sim_arith_t a)
{
    return (a == SIM_ARITH_FIXED) ? "fixed" : "float";
}

void sim_set_err(char *err, size_t errlen, const char *msg)
{
    if (err != NULL && errlen > 0u) {
        (void)snprintf(err, errlen, "%s", msg);
    }
}

double sim_chatter_rms_v(const double *u, uint32_t n)
{
    return metrics_chatter_rms_v(u, n);
}

