/* SPDX-License-Identifier: MIT */
/*
 * mc_pipe.h - the float32 arithmetic of the drive: one instance of each
 * stage (velocity estimate, reference, the three control laws, the
 * supervisor's numeric checks, output clamp, fault ramp and DAC coding),
 * every gain derived once from the configuration (the CMSIS-DSP way: an
 * instance struct per kernel, the _f32 twin of mcq_pipe.h). No HAL, no
 * state machine: the drive (firmware/app/mc_drive.h) runs it.
 */
#ifndef MC_PIPE_H
#define MC_PIPE_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_config.h"
#include "mc_pid.h"
#include "mc_rsmc.h"
#include "mc_smc.h"
#include "mc_sup.h"
#include "mc_supchk.h"
#include "mc_traj.h"
#include "mc_vel.h"

/* What the last tick saw and did, for telemetry and the host harness. */
typedef struct {
    int32_t enc_counts;
    float theta_meas_rad;
    float omega_est_rad_s;
    float theta_ref_rad;
    float omega_ref_rad_s;
    float u_cmd_v;          /* controller output before the clamp */
    float u_v;              /* clamped voltage sent to the DAC */
    uint16_t dac_code;
    float s_rad_s;
} mc_pipe_tel_t;

typedef struct {
    mc_vel_t vel;
    mc_traj_t traj;
    mc_smc_t smc;           /* paper mode */
    mc_rsmc_t rsmc;         /* robust mode */
    mc_pid_t pid;           /* PID baseline */
    mc_supchk_t chk;
    mc_ctrl_mode_t ctrl_mode;
    mc_traj_kind_t traj_kind;       /* the configured trajectory, run by start */
    float traj_amplitude_rad;
    float traj_duration_s;
    float rad_per_count;
    float u_limit_v;
    float ramp_v_per_tick;  /* fault ramp rate, > 0 */
    float ramp_u_v;
    mc_pipe_tel_t tel;
} mc_pipe_t;

/* Build every stage from a valid cfg (mc_config_validate) and lim. */
mc_status_t mc_pipe_init(mc_pipe_t *p, const mc_config_t *cfg, const mc_sup_limits_t *lim);
/* The configured trajectory from counts0, every stage with memory reset. */
mc_status_t mc_pipe_start(mc_pipe_t *p, int32_t counts0);
/* Estimate; if running, reference and control law; then the numeric
 * checks (faults returned, *driven_hard for the stale check). */
uint16_t mc_pipe_step(mc_pipe_t *p, int32_t counts, bool running, bool *driven_hard);
/* The output for the state after the checks: RUNNING the clamped command,
 * RAMPING one ramp step from the last output (ramp_begin: the ramp starts
 * this tick), otherwise 0 V. *ramp_done once the ramp reached 0 V.
 * Returns the DAC code. */
uint16_t mc_pipe_output(mc_pipe_t *p, mc_sup_state_t st, bool ramp_begin, bool *ramp_done);
/* The parameters that may change while running (mc_config_schema.h live
 * rows: the paper law's gains and the clamp, and the position window
 * of the checks), taken from src. */
void mc_pipe_take_live(mc_pipe_t *p, const mc_pipe_t *src);
/* Commands: a move to target from where the reference stands; hold at
 * theta; hold where the trajectory started. */
mc_status_t mc_pipe_move(mc_pipe_t *p, int32_t target_urad, uint32_t duration_ms);
mc_status_t mc_pipe_hold(mc_pipe_t *p, int32_t theta_urad);
void mc_pipe_hold_start(mc_pipe_t *p);

#endif /* MC_PIPE_H */
