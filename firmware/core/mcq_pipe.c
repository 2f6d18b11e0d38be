/* SPDX-License-Identifier: MIT */
/* mcq_pipe.c - the fixed-point arithmetic of the drive: the integer twin of mc_pipe.h (same
 * stages, same order, same interface), built from the mcq_* kernels for MCUs without an FPU.
 * Integer only: no float type is touched here or in what it calls (checked on Cortex-M0 object
 * code by tools/check.d/15-fixed-m0.sh); the step and output have no division; contract in
 * mcq_pipe.h. */
#include "mcq_pipe.h"

#include <stddef.h>
#include <string.h>
#include "mc_out.h"
#include "mcq_math.h"
#include "mcq_out.h"

#define MCQ_TWO_PI_E15 6283185307179586ULL /* 2 pi 1e15 */

mc_status_t mcq_pipe_init(mcq_pipe_t *p, const mcq_config_t *cfg, const mc_sup_limits_t *lim)
{
    if ((p == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    (void)memset(p, 0, sizeof(*p));
    mc_status_t st = mcq_vel_init(&p->vel, cfg);
    if (st == MC_OK) {
        st = mcq_traj_start(&p->traj, cfg->traj_kind, 0, cfg->traj_amplitude_urad,
                            cfg->traj_duration_ms, cfg->enc_counts_per_rev);
    }
    if (st == MC_OK) {
        st = mcq_smc_init(&p->smc, cfg);
    }
    if (st == MC_OK) {
        st = mcq_pid_init(&p->pid, cfg);
    }
    if (st == MC_OK) {
        st = mcq_rsmc_init(&p->rsmc, cfg);
    }
    if (st == MC_OK) {
        st = mcq_supchk_init(&p->chk, lim, cfg->enc_counts_per_rev);
    }
    uint64_t k_urad = 0u;
    uint64_t k_e4 = 0u;
    const uint64_t cpr = cfg->enc_counts_per_rev;
    if ((st == MC_OK) &&
        (!mcq_muldiv_u64(MCQ_TWO_PI_E15, 1ULL << 32, cpr * 1000000000ULL, 1ULL << 62, &k_urad) ||
         !mcq_muldiv_u64(MCQ_TWO_PI_E15, 1ULL << 32, cpr * 100000000000ULL, 1ULL << 62,
                         &k_e4))) {
        st = MC_ERR_RANGE;
    }
    if (st != MC_OK) {
        return st;
    }
    p->ctrl_mode = cfg->ctrl_mode;
    p->traj_kind = cfg->traj_kind;
    p->traj_amplitude_urad = cfg->traj_amplitude_urad;
    p->traj_duration_ms = cfg->traj_duration_ms;
    p->cpr = cfg->enc_counts_per_rev;
    p->u_limit_q24 = mcq_mv_to_q24(cfg->u_limit_mv);
    p->ramp_q24_per_tick = mcq_mv_to_q24(cfg->fault_ramp_mv_per_tick);
    p->urad_per_count_q32 = (int64_t)k_urad;
    p->e4_per_count_q32 = (int64_t)k_e4;
    p->tel.dac_code = (uint16_t)MC_DAC_CODE_ZERO;
    return MC_OK;
}

mc_status_t mcq_pipe_start(mcq_pipe_t *p, int32_t counts0)
{
    const mc_status_t st = mcq_traj_start(&p->traj, p->traj_kind, counts0,
                                          p->traj_amplitude_urad, p->traj_duration_ms, p->cpr);
    if (st == MC_OK) {
        mcq_vel_reset(&p->vel);
        mcq_smc_reset(&p->smc);
        mcq_pid_reset(&p->pid);
        mcq_rsmc_reset(&p->rsmc);
    }
    return st;
}

/* The reference of this tick into tel and the law's input (p->law_in).
 * The input is kept in the instance, so it does not sit on the stack
 * below the control law, the tick's deepest path; inline (16 B more of
 * mcq_pipe_step's frame than out of line: Cortex-M0 tick stack 444 of
 * 448 B, paper-mode move tick 22 instructions fewer, 1,480 of its 1,500;
 * tools/check.d/20-mcu.sh, tools/bench_pil.sh). */
static inline void pipe_input(mcq_pipe_t *p, int32_t counts)
{
    mcq_pipe_tel_t *tel = &p->tel;
    mcq_ctrl_in_t *in = &p->law_in;
    /* alpha* only for the laws that read it (the paper's does not) */
    const mcq_ref_t ref = mcq_traj_ref_sel(&p->traj, p->ctrl_mode != MC_CTRL_PAPER);
    mcq_traj_advance(&p->traj);
    tel->theta_ref_q16 = ref.theta_q16;
    tel->omega_ref_q8 = ref.omega_q8;
    in->theta_ref_q16 = ref.theta_q16;
    in->omega_ref_q8 = ref.omega_q8;
    in->alpha_ref_q4 = ref.alpha_q4;
    in->theta_meas_counts = counts;
    in->omega_est_q8 = tel->omega_est_q8;
}

uint16_t mcq_pipe_step(mcq_pipe_t *p, int32_t counts, bool running, bool *driven_hard)
{
    mcq_pipe_tel_t *tel = &p->tel;
    tel->enc_counts = counts;
    tel->omega_est_q8 = mcq_vel_step(&p->vel, counts);
    tel->u_cmd_q24 = 0;
    tel->s_q16 = 0;
    if (running) {
        pipe_input(p, counts);
        mcq_ctrl_out_t out;
        switch (p->ctrl_mode) {
        case MC_CTRL_ROBUST:
            out = mcq_rsmc_step(&p->rsmc, &p->law_in);
            break;
        case MC_CTRL_PID:
            out = mcq_pid_step(&p->pid, &p->law_in);
            break;
        case MC_CTRL_PAPER:
        default:
            out = mcq_smc_step(&p->smc, &p->law_in);
            break;
        }
        tel->u_cmd_q24 = out.u_q24;
        tel->s_q16 = out.s_q16;
    }
    return mcq_supchk_step(&p->chk, counts, tel->theta_ref_q16, tel->omega_est_q8, tel->u_cmd_q24,
                           running, driven_hard);
}

/* One ramp step toward 0 (|u| <= the clamp limit, so no overflow); true
 * once it is there. */
static bool ramp_step(mcq_pipe_t *p)
{
    const int32_t u = p->ramp_u_q24;
    const int32_t d = p->ramp_q24_per_tick;
    if ((u <= d) && (u >= -d)) {
        p->ramp_u_q24 = 0;
    } else if (u > 0) {
        p->ramp_u_q24 = u - d;
    } else {
        p->ramp_u_q24 = u + d;
    }
    return p->ramp_u_q24 == 0;
}

uint16_t mcq_pipe_output(mcq_pipe_t *p, mc_sup_state_t st, bool ramp_begin, bool *ramp_done)
{
    mcq_pipe_tel_t *tel = &p->tel;
    *ramp_done = false;
    if (st == MC_SUP_RUNNING) {
        tel->u_q24 = mcq_out_clamp_q24(tel->u_cmd_q24, p->u_limit_q24);
    } else if (st == MC_SUP_RAMPING) {
        if (ramp_begin) {
            p->ramp_u_q24 = tel->u_q24;
        }
        *ramp_done = ramp_step(p);
        tel->u_q24 = p->ramp_u_q24;
    } else {
        tel->u_q24 = 0;
    }
    tel->dac_code = mcq_out_dac_code(tel->u_q24);
    return tel->dac_code;
}

void mcq_pipe_take_live(mcq_pipe_t *p, const mcq_pipe_t *src)
{
    p->smc = src->smc;
    p->u_limit_q24 = src->u_limit_q24;
    /* pos_limit is live (CAN service): the supervisor's window follows it. */
    p->chk.pos_min_counts = src->chk.pos_min_counts;
    p->chk.pos_max_counts = src->chk.pos_max_counts;
}

mc_status_t mcq_pipe_move(mcq_pipe_t *p, int32_t target_urad, uint32_t duration_ms)
{
    int64_t to_q16;
    const mc_status_t st = mcq_traj_urad_to_q16(target_urad, p->cpr, &to_q16);
    if (st != MC_OK) {
        return st;
    }
    const int64_t from_q16 = mcq_traj_ref(&p->traj).theta_q16; /* this tick's, not advanced */
    return mcq_traj_start_q16(&p->traj, MC_TRAJ_MOVE, from_q16, to_q16 - from_q16, duration_ms);
}

mc_status_t mcq_pipe_hold(mcq_pipe_t *p, int32_t theta_urad)
{
    int64_t q16;
    const mc_status_t st = mcq_traj_urad_to_q16(theta_urad, p->cpr, &q16);
    return (st != MC_OK) ? st : mcq_traj_start_q16(&p->traj, MC_TRAJ_HOLD, q16, 0, 1u);
}

void mcq_pipe_hold_start(mcq_pipe_t *p)
{
    (void)mcq_traj_start_q16(&p->traj, MC_TRAJ_HOLD, p->traj.theta0_q16, 0, 1u);
}

static int32_t sat(int64_t x, int32_t lo, int32_t hi)
{
    int32_t r;
    if (x < (int64_t)lo) {
        r = lo;
    } else if (x > (int64_t)hi) {
        r = hi;
    } else {
        r = (int32_t)x;
    }
    return r;
}

void mcq_pipe_wire_tel(const mcq_pipe_t *p, mc_tel_wire_t *w)
{
    const mcq_pipe_tel_t *t = &p->tel;
    const int32_t urad_max = 2147483520;
    const int32_t e4_max = 8388607;
    w->theta_ref_urad =
        sat(mcq_mul_s64_s64_rshift(t->theta_ref_q16, p->urad_per_count_q32, 48u), -urad_max,
            urad_max);
    w->theta_urad = sat(mcq_mul_s64_s64_rshift((int64_t)t->enc_counts, p->urad_per_count_q32,
                                               32u),
                        -urad_max, urad_max);
    w->u_mv = (int16_t)sat(mcq_mul_s64_s32_rshift((int64_t)t->u_q24, 1000, 24u), -32768, 32767);
    w->omega_e4 = sat(mcq_mul_s64_s64_rshift((int64_t)t->omega_est_q8, p->e4_per_count_q32, 40u),
                      -e4_max - 1, e4_max);
    w->s_e4 = sat(mcq_mul_s64_s64_rshift(t->s_q16, p->e4_per_count_q32, 48u), -e4_max - 1,
                  e4_max);
}
