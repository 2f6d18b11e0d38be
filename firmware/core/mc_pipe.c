/* SPDX-License-Identifier: MIT */
/* mc_pipe.c - the float32 arithmetic of the drive: one instance of each stage (velocity estimate,
 * reference, the three control laws, the supervisor's numeric checks, output clamp, fault ramp and
 * DAC coding), every gain derived once from the configuration (the CMSIS-DSP way: an instance
 * struct per kernel, the _f32 twin of mcq_pipe.h); contract in mc_pipe.h. */
#include "mc_pipe.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "mc_out.h"

mc_status_t mc_pipe_init(mc_pipe_t *p, const mc_config_t *cfg, const mc_sup_limits_t *lim)
{
    if ((p == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    (void)memset(p, 0, sizeof(*p));
    mc_status_t st = mc_vel_init(&p->vel, cfg);
    if (st == MC_OK) {
        st = mc_traj_start(&p->traj, cfg->traj_kind, 0.0f, cfg->traj_amplitude_rad,
                           cfg->traj_duration_s);
    }
    if (st == MC_OK) {
        st = mc_smc_init(&p->smc, cfg);
    }
    if (st == MC_OK) {
        st = mc_rsmc_init(&p->rsmc, cfg);
    }
    if (st == MC_OK) {
        st = mc_pid_init(&p->pid, cfg);
    }
    if (st == MC_OK) {
        st = mc_supchk_init(&p->chk, lim);
    }
    if (st != MC_OK) {
        return st;
    }
    p->ctrl_mode = cfg->ctrl_mode;
    p->traj_kind = cfg->traj_kind;
    p->traj_amplitude_rad = cfg->traj_amplitude_rad;
    p->traj_duration_s = cfg->traj_duration_s;
    p->rad_per_count = MC_TWO_PI_F / (float)cfg->enc_counts_per_rev;
    p->u_limit_v = cfg->u_limit_v;
    p->ramp_v_per_tick = cfg->fault_ramp_v_per_tick;
    p->tel.dac_code = (uint16_t)MC_DAC_CODE_ZERO;
    return MC_OK;
}

mc_status_t mc_pipe_start(mc_pipe_t *p, int32_t counts0)
{
    const float theta0_rad = (float)counts0 * p->rad_per_count;
    const mc_status_t st = mc_traj_start(&p->traj, p->traj_kind, theta0_rad,
                                         p->traj_amplitude_rad, p->traj_duration_s);
    if (st == MC_OK) {
        mc_vel_reset(&p->vel);
        mc_smc_reset(&p->smc);
        mc_rsmc_reset(&p->rsmc);
        mc_pid_reset(&p->pid);
    }
    return st;
}

uint16_t mc_pipe_step(mc_pipe_t *p, int32_t counts, bool running, bool *driven_hard)
{
    mc_pipe_tel_t *tel = &p->tel;
    tel->enc_counts = counts;
    tel->theta_meas_rad = (float)counts * p->rad_per_count;
    tel->omega_est_rad_s = mc_vel_step(&p->vel, counts);
    tel->u_cmd_v = 0.0f;
    tel->s_rad_s = 0.0f;
    if (running) {
        /* ref, then the clock (not mc_traj_step: one frame less on the tick stack) */
        const mc_ref_t ref = mc_traj_ref(&p->traj);
        mc_traj_advance(&p->traj);
        tel->theta_ref_rad = ref.theta_rad;
        tel->omega_ref_rad_s = ref.omega_rad_s;
        const mc_ctrl_in_t in = {
            .theta_ref_rad = ref.theta_rad,
            .omega_ref_rad_s = ref.omega_rad_s,
            .alpha_ref_rad_s2 = ref.alpha_rad_s2,
            .theta_meas_rad = tel->theta_meas_rad,
            .omega_est_rad_s = tel->omega_est_rad_s,
        };
        mc_ctrl_out_t out;
        switch (p->ctrl_mode) {
        case MC_CTRL_ROBUST:
            out = mc_rsmc_step(&p->rsmc, &in);
            break;
        case MC_CTRL_PID:
            out = mc_pid_step(&p->pid, &in);
            break;
        case MC_CTRL_PAPER:
        default:
            out = mc_smc_step(&p->smc, &in);
            break;
        }
        tel->u_cmd_v = out.u_v;
        tel->s_rad_s = out.s_rad_s;
    }
    return mc_supchk_step(&p->chk, tel->theta_meas_rad, tel->theta_ref_rad, tel->omega_est_rad_s,
                          tel->u_cmd_v, running, driven_hard);
}

/* One step of the fault ramp toward 0 V; true once it is there. */
static bool ramp_step(mc_pipe_t *p)
{
    const float u = p->ramp_u_v;
    const float d = p->ramp_v_per_tick;
    if (fabsf(u) <= d) {
        p->ramp_u_v = 0.0f;
    } else if (u > 0.0f) {
        p->ramp_u_v = u - d;
    } else {
        p->ramp_u_v = u + d;
    }
    if (!(fabsf(p->ramp_u_v) > 0.0f)) {
        p->ramp_u_v = 0.0f;
        return true;
    }
    return false;
}

uint16_t mc_pipe_output(mc_pipe_t *p, mc_sup_state_t st, bool ramp_begin, bool *ramp_done)
{
    mc_pipe_tel_t *tel = &p->tel;
    *ramp_done = false;
    if (st == MC_SUP_RUNNING) {
        tel->u_v = mc_out_clamp_v(tel->u_cmd_v, p->u_limit_v);
    } else if (st == MC_SUP_RAMPING) {
        if (ramp_begin) {
            p->ramp_u_v = tel->u_v; /* the last output: the ramp starts from there */
        }
        *ramp_done = ramp_step(p);
        tel->u_v = p->ramp_u_v;
    } else {
        tel->u_v = 0.0f;
    }
    tel->dac_code = mc_out_dac_code(tel->u_v);
    return tel->dac_code;
}

void mc_pipe_take_live(mc_pipe_t *p, const mc_pipe_t *src)
{
    /* The paper law is memoryless, so its new gains act from the next
     * tick; the stages with memory keep theirs until the next start. */
    p->smc = src->smc;
    p->u_limit_v = src->u_limit_v;
    /* pos_limit is live (CAN service): the supervisor's window follows it. */
    p->chk.pos_min_rad = src->chk.pos_min_rad;
    p->chk.pos_max_rad = src->chk.pos_max_rad;
}

mc_status_t mc_pipe_move(mc_pipe_t *p, int32_t target_urad, uint32_t duration_ms)
{
    /* Division, not a multiply by 1e-6f: 1000000 urad gives exactly 1 rad. */
    const float target_rad = (float)target_urad / 1.0e6f;
    const float dur_s = (float)duration_ms / 1000.0f;
    const float from_rad = mc_traj_ref(&p->traj).theta_rad; /* this tick's, not advanced */
    return mc_traj_start(&p->traj, MC_TRAJ_MOVE, from_rad, target_rad - from_rad, dur_s);
}

mc_status_t mc_pipe_hold(mc_pipe_t *p, int32_t theta_urad)
{
    const float theta_rad = (float)theta_urad / 1.0e6f;
    return mc_traj_start(&p->traj, MC_TRAJ_HOLD, theta_rad, 0.0f, MC_TICK_S);
}

void mc_pipe_hold_start(mc_pipe_t *p)
{
    (void)mc_traj_start(&p->traj, MC_TRAJ_HOLD, p->traj.theta0_rad, 0.0f, MC_TICK_S);
}
