/*
 * sim.h - one closed-loop experiment: the firmware application running on
 * the host HAL port against the RH-8D plant, with the paper's metrics.
 */
#ifndef SIM_H
#define SIM_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

typedef enum { SIM_VARY_DESIGN = 0, SIM_VARY_PAYLOAD = 1 } sim_vary_t;
typedef enum { SIM_TRAJ_MOVE = 0, SIM_TRAJ_SINE = 1, SIM_TRAJ_MULTI = 2 } sim_traj_t;

typedef struct {
    double delta;               /* J_a / J */
    sim_vary_t vary;
    int controller;             /* mc_ctrl_mode_t */
    sim_traj_t trajectory;
    double amplitude_rad;       /* Theta */
    double move_s;              /* move duration or sine period */
    double duration_s;          /* whole run */
    double noise_counts;        /* encoder noise, RMS counts */
    uint64_t noise_seed;
    uint32_t counts_per_rev;
    uint32_t plant_substeps;
    /* Real-plant parameter multipliers on the paper's values (1 = nominal).
     * They change the simulated plant only; the controller's design model
     * stays nominal (J_a = delta*J as --vary says), as with a payload. */
    double plant_j_scale;
    double plant_v_scale;
    double plant_xi_scale;
    double plant_k_scale;
} sim_opts_t;

typedef struct {
    double max_error_pct;       /* 100 max|theta* - theta| / Theta, true theta */
    double final_error_counts;  /* mean |theta* - theta_meas| over last 100 ms */
    bool stable;
    double u_max_abs_v;
    double chatter_rms_v;       /* RMS of u minus its centred 21-sample mean */
    double final_theta_rad;
    uint32_t ticks;
} sim_result_t;

/* Defaults: delta 1, design, paper, move of 1 rad in 1 s, 8 s run, no
 * noise, 90,000 counts/rev, one plant sub-step, plant scales 1. */
void sim_opts_default(sim_opts_t *o);

/* Names for JSON and tables. */
const char *sim_vary_name(sim_vary_t v);
const char *sim_traj_name(sim_traj_t t);
const char *sim_controller_name(int controller);

/* Run one experiment. If csv is not NULL, writes the time series (header
 * t_s,theta_ref_rad,theta_rad,theta_meas_rad,omega_est_rad_s,u_v,s).
 * Returns 0, or -1 with a message in err (size errlen) on invalid options. */
int sim_run(const sim_opts_t *o, sim_result_t *r, FILE *csv, char *err, size_t errlen);

/* Print a run as one JSON object (no trailing newline); extra, if not
 * NULL, is inserted verbatim before the closing brace (", \"k\": v"). */
void sim_print_json(FILE *f, const sim_opts_t *o, const sim_result_t *r, const char *extra);

#endif /* SIM_H */
