/* SPDX-License-Identifier: MIT */
/*
 * mcq_pipe.h - the fixed-point arithmetic of the drive: the integer twin
 * of mc_pipe.h (same stages, same order, same interface), built from the
 * mcq_* kernels for MCUs without an FPU. Integer only: no float type is
 * touched here or in what it calls (checked on Cortex-M0 object code by
 * tools/check.d/15-fixed-m0.sh); the step and output have no division.
 * Units and Q formats as in the mcq_* headers and docs/fixed_point.md;
 * the fault ramp is in V Q24 per tick.
 */
#ifndef MCQ_PIPE_H
#define MCQ_PIPE_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_sup.h"
#include "mc_tel.h"
#include "mcq_config.h"
#include "mcq_pid.h"
#include "mcq_rsmc.h"
#include "mcq_smc.h"
#include "mcq_supchk.h"
#include "mcq_traj.h"
#include "mcq_vel.h"

typedef struct {
    int32_t enc_counts;
    int32_t omega_est_q8;   /* counts/s Q8 */
    int64_t theta_ref_q16;  /* counts Q16 */
    int32_t omega_ref_q8;   /* counts/s Q8 */
    int32_t u_cmd_q24;      /* controller output before the clamp, V Q24 */
    int32_t u_q24;          /* clamped voltage sent to the DAC, V Q24 */
    uint16_t dac_code;
    int64_t s_q16;          /* counts/s Q16 */
} mcq_pipe_tel_t;

typedef struct {
    mcq_vel_t vel;
    mcq_traj_t traj;
    mcq_smc_t smc;          /* paper mode */
    mcq_pid_t pid;          /* PID baseline */
    mcq_rsmc_t rsmc;        /* robust mode */
    mcq_supchk_t chk;
    mc_ctrl_mode_t ctrl_mode;
    mc_traj_kind_t traj_kind;       /* the configured trajectory, run by start */
    int32_t traj_amplitude_urad;
    uint32_t traj_duration_ms;
    uint32_t cpr;
    int32_t u_limit_q24;
    int32_t ramp_q24_per_tick;
    int32_t ramp_u_q24;
    int64_t urad_per_count_q32;     /* telemetry: 2 pi 1e6 / cpr, Q32 */
    int64_t e4_per_count_q32;       /* telemetry: 2 pi 1e4 / cpr, Q32 */
    mcq_pipe_tel_t tel;
    mcq_ctrl_in_t law_in;   /* this tick's input to the law: here, not on the tick's stack */
} mcq_pipe_t;

/* As mc_pipe.h, on the scaled-integer configuration. */
mc_status_t mcq_pipe_init(mcq_pipe_t *p, const mcq_config_t *cfg, const mc_sup_limits_t *lim);
mc_status_t mcq_pipe_start(mcq_pipe_t *p, int32_t counts0);
uint16_t mcq_pipe_step(mcq_pipe_t *p, int32_t counts, bool running, bool *driven_hard);
uint16_t mcq_pipe_output(mcq_pipe_t *p, mc_sup_state_t st, bool ramp_begin, bool *ramp_done);
void mcq_pipe_take_live(mcq_pipe_t *p, const mcq_pipe_t *src);
mc_status_t mcq_pipe_move(mcq_pipe_t *p, int32_t target_urad, uint32_t duration_ms);
mc_status_t mcq_pipe_hold(mcq_pipe_t *p, int32_t theta_urad);
void mcq_pipe_hold_start(mcq_pipe_t *p);
/* The last tick in the CAN telemetry units, rounded to nearest and
 * saturated to each field's range (as mc_can_rad_to_urad and friends). */
void mcq_pipe_wire_tel(const mcq_pipe_t *p, mc_tel_wire_t *w);

#endif /* MCQ_PIPE_H */
