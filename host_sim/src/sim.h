/* SPDX-License-Identifier: MIT */
/*
 * sim.h - one closed-loop experiment: the firmware application running on
 * the host HAL port against the RH-8D plant, with the paper's metrics.
 */
#ifndef SIM_H
#define SIM_H

#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "fault.h"
#include "mc_config.h"
#include "mcq_config.h"
#include "rh8d_plant.h"

typedef enum { SIM_VARY_DESIGN = 0, SIM_VARY_PAYLOAD = 1 } sim_vary_t;
typedef enum { SIM_TRAJ_MOVE = 0, SIM_TRAJ_SINE = 1, SIM_TRAJ_MULTI = 2 } sim_traj_t;
/* Which arithmetic the drive runs: float32 (mc_pipe) or integer (mcq_pipe). */
typedef enum { SIM_ARITH_FLOAT = 0, SIM_ARITH_FIXED = 1 } sim_arith_t;

#define SIM_PARAMS_MAX 16

/* Which plant terms a run uses by default (host_sim/src/plant_model.c):
 * ideal = the paper's eqs. (1)-(2), exact; realistic = the documented set
 * of amplifier lag, one tick of delay, breakaway/Stribeck friction and the
 * Harmonic Drive's compliance. Each term can also be set on its own. */
typedef enum { SIM_PLANT_IDEAL = 0, SIM_PLANT_REALISTIC = 1 } sim_plant_model_t;
#define SIM_PLANT_MODELS 2
extern const char *const sim_plant_model_names[SIM_PLANT_MODELS];
#define SIM_MAX_DELAY_TICKS 10u

/* The realistic terms of a run, resolved (0 / 1 = off as stated). */
typedef struct {
    double amp_tau_s;           /* amplifier current-loop lag; 0 off */
    uint32_t delay_ticks;       /* measurement-to-output delay; 0 off */
    double breakaway_scale;     /* xi_static / xi; 1 off */
    double stribeck_rad_s;      /* Stribeck velocity, output side */
    double stiffness_scale;     /* x Harmonic Drive size-8 K1..K3; 0 = rigid gear */
    double hysteresis_scale;    /* x the catalogue hysteresis loss */
} sim_plant_terms_t;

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
    /* --plant-model and the realistic terms: a NAN term (the default) takes
     * the model's value, a set one overrides it (sim_plant_resolve). */
    sim_plant_model_t plant_model;
    sim_plant_terms_t plant_terms;
    /* --gear-stiffness: the drive's configured gear stiffness
     * (rob_gear_k_nm_rad, N·m/rad output side); NAN (the default): the
     * catalogue value when the simulated gear is compliant, else 0 (rigid),
     * as a user configures a drive for the gear it has (not the unit's
     * drawn stiffness, which the drive cannot know). */
    double gear_k_nm_rad;
    sim_arith_t arith;
    /* Fault injection (--fault, host_sim/src/fault.h); NULL or empty: none.
     * With a host_silence fault the drive gets a command timeout of
     * SIM_CMD_TIMEOUT_TICKS; otherwise the harness is the host and counts
     * as alive every tick. */
    const fault_list_t *faults;
    /* --param NAME=VALUE: drive parameters (mc_can_param_t ids, bit id of
     * param_mask) set as a user sets them over CAN (PARAM_SET), applied
     * through mc_params_to_config over the configuration built above. */
    uint32_t param_mask;
    float param_v[SIM_PARAMS_MAX];
    /* --unchecked: run a configuration the drive would refuse. By default
     * the controller configuration must pass the drive's combination rules
     * (mc_config_combination_rule, or its integer form with --arith fixed,
     * as a PARAM_SET or a stored record must) and a move or multi-segment
     * trajectory the MOVE check (mc_config_check_move, following limit of
     * the default supervisor): sim_check refuses it with the rule's name.
     * The paper's experiment (--vary design up to 20) needs it. */
    bool unchecked;
} sim_opts_t;

#define SIM_CMD_TIMEOUT_TICKS 100u

/* Scores (host_sim/src/metrics.h): against the COMMANDED trajectory, so
 * a drive that faults and stops does not look on target. */
typedef struct {
    double max_error_pct;       /* 100 max|theta* - theta| / Theta, true theta */
    double final_error_counts;  /* mean |theta* - theta_meas| over last 100 ms */
    bool stable;                /* bounded && settled && fault == 0 */
    bool bounded;               /* finite, |theta| <= 10 Theta + 1 rad throughout */
    bool settled;               /* ended within the final tolerance (metrics.h) */
    uint16_t fault;             /* lowest MC_FAULT_* bit that stopped the move, 0: none */
    double u_req_max_v;         /* peak voltage the real plant needs for the command */
    bool feasible;              /* u_req_max_v <= 0.8 u_sat */
    double u_max_abs_v;
    double chatter_rms_v;       /* RMS of u minus its centred 21-sample mean */
    double final_theta_rad;
    uint32_t ticks;
    /* Supervisor and fault injection. */
    uint16_t faults_latched;    /* MC_FAULT_* latched at the end of the run */
    int64_t inject_tick;        /* first injected fault's tick, -1: none */
    int64_t detect_tick;        /* first tick >= inject_tick with a latched fault, -1 */
    int64_t fault_tick;         /* first tick >= inject_tick the HAL shows the reaction
                                   (amplifier off, or the fault ramp driving the DAC), -1 */
    double max_abs_theta_rad;   /* max |theta| of the plant */
    bool nonfinite;             /* any NaN/inf in theta, omega, u */
} sim_result_t;

/* The fault-related fields of r as JSON members (", \"faults\": [...], ...")
 * into buf; for sim_print_json's extra. */
void sim_fault_json(const sim_result_t *r, char *buf, size_t len);

/* Defaults: delta 1, design, paper, move of 1 rad in 1 s, 8 s run, no
 * noise, 90,000 counts/rev, one plant sub-step, plant scales 1, float
 * arithmetic. */
void sim_opts_default(sim_opts_t *o);

/* Controller names in mc_ctrl_mode_t order, for options and JSON. */
#define SIM_CONTROLLERS 3
extern const char *const sim_controller_names[SIM_CONTROLLERS];

/* chatter_rms_v of a run: RMS of u minus its centred 21-sample moving
 * average, over the samples that have a full window (0 if n < 21). */
double sim_chatter_rms_v(const double *u, uint32_t n);

/* The terms o runs with: each set term, else the model's. */
void sim_plant_resolve(const sim_opts_t *o, sim_plant_terms_t *t);
/* The model's own terms (ideal: all off). */
void sim_plant_model_terms(sim_plant_model_t m, sim_plant_terms_t *t);
/* Realistic plant parameters for the resolved terms on top of pp (whose
 * j_kg_m2 is the real total inertia; j_nom_kg_m2 the actuator's own): the
 * actuator's inertia stays on the motor side, a payload above it sits behind
 * the gear compliance. -1 with a message if a term is out of range. */
int sim_plant_apply(const sim_plant_terms_t *t, double j_nom_kg_m2, plant_params_t *pp,
                    char *err, size_t errlen);
/* Monte Carlo draw of the terms for a model (ideal: all off, the stream st
 * untouched). */
void sim_plant_draw(sim_plant_model_t m, uint64_t *st, sim_opts_t *o);
/* The gear stiffness a drive is configured with for the terms t: the
 * size-8 catalogue K2 (N·m/rad, output side) if the gear is compliant, else
 * 0 (rigid). */
double sim_plant_gear_k_config(const sim_plant_terms_t *t);
/* The replay options of the resolved terms (" --plant-amp-tau S ..."),
 * nothing for an ideal run. */
void sim_plant_replay_args(FILE *f, const sim_opts_t *o);
/* JSON members "plant_model" and, if any is on, "plant_terms" (", "-
 * terminated: "\"plant_model\": \"ideal\", "). */
void sim_plant_json(FILE *f, const sim_opts_t *o);
const char *sim_plant_model_name(sim_plant_model_t m);

/* Names for JSON and tables. */
const char *sim_vary_name(sim_vary_t v);
const char *sim_traj_name(sim_traj_t t);
const char *sim_controller_name(int controller);
const char *sim_arith_name(sim_arith_t a);

/* The float configuration in the scaled integers of the fixed path
 * (rounded to nearest); -1 if a value is outside mcq_config_t's ranges. */
int sim_config_to_fixed(const mc_config_t *f, mcq_config_t *q);

/* Lockstep comparison of the two arithmetics on one plant trajectory:
 * the o->arith pipeline drives the plant, the other one (and a double-
 * precision evaluation of the same equations) runs on the very same
 * encoder counts every tick. Voltages are the clamped controller output
 * before DAC coding; LSB = 20/65536 V. */
typedef struct {
    uint32_t ticks;
    double max_du_lsb;          /* max |u_fixed - u_float| */
    uint32_t ticks_over_2lsb;   /* ticks with |u_fixed - u_float| > 2 LSB */
    double frac_within_2lsb;    /* 1 - ticks_over_2lsb / ticks */
    uint32_t max_dcode;         /* max |DAC code difference| */
    double max_du_float_ref_lsb; /* max |u_float - u_double| */
    double max_du_fixed_ref_lsb; /* max |u_fixed - u_double| */
    double max_ds_rad_s;        /* max |s_fixed - s_float| */
    double max_domega_rad_s;    /* max |omega_fixed - omega_float| */
    double max_dref_rad;        /* max |theta*_fixed - theta*_float| */
    uint32_t ticks_float_ref_over_2lsb; /* |u_float - u_double| > 2 LSB */
    uint32_t ticks_fixed_ref_over_2lsb; /* |u_fixed - u_double| > 2 LSB */
} sim_lockstep_t;

int sim_lockstep(const sim_opts_t *o, sim_lockstep_t *ls, char *err, size_t errlen);

/* Run one experiment. If csv is not NULL, writes the time series (header
 * t_s,theta_ref_rad,theta_rad,theta_meas_rad,omega_est_rad_s,u_v,s).
 * Returns 0, or -1 with a message in err (size errlen) on invalid options. */
int sim_run(const sim_opts_t *o, sim_result_t *r, FILE *csv, char *err, size_t errlen);

/* The options' configuration and the drive's rules (see unchecked above),
 * without running: 0, or -1 with a one-line message in err naming the
 * range or the rule (sim_run calls it first). */
int sim_check(const sim_opts_t *o, char *err, size_t errlen);

/* Print a run as one JSON object (no trailing newline); extra, if not
 * NULL, is inserted verbatim before the closing brace (", \"k\": v"). */
void sim_print_json(FILE *f, const sim_opts_t *o, const sim_result_t *r, const char *extra);

#endif /* SIM_H */
