/*
 * mc_app.h - the drive application: the 1 ms control tick.
 *
 * The application owns one instance of each pipeline stage and runs them
 * in a fixed order from the timer ISR:
 *     encoder (HAL) -> velocity estimate -> reference -> controller
 *     -> clamp to the amplifier range -> DAC code (HAL)
 * No heap, no stdio, no loops whose bound depends on data: the tick is
 * deterministic. All state lives in mc_app_t, so tests may run several.
 */
#ifndef MC_APP_H
#define MC_APP_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_config.h"
#include "mc_pid.h"
#include "mc_rsmc.h"
#include "mc_smc.h"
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
} mc_app_telemetry_t;

typedef struct {
    mc_config_t cfg;
    mc_vel_t vel;
    mc_traj_t traj;
    mc_smc_t smc;       /* paper mode */
    mc_rsmc_t rsmc;     /* robust mode */
    mc_pid_t pid;       /* PID baseline */
    float rad_per_count;
    bool running;
    uint32_t ticks;
    mc_app_telemetry_t tel;
} mc_app_t;

/* Validate cfg and build every stage; the drive starts stopped (0 V). */
mc_status_t mc_app_init(mc_app_t *app, const mc_config_t *cfg);

/* Start the configured trajectory from the present encoder position and
 * enable the amplifier. */
mc_status_t mc_app_start(mc_app_t *app);

/* Disable the amplifier and hold 0 V. */
void mc_app_stop(mc_app_t *app);

/* The control tick; ctx is the mc_app_t. Signature of hal_tick_fn_t so a
 * port's timer ISR calls it directly. */
void mc_app_tick(void *ctx);

#endif /* MC_APP_H */
