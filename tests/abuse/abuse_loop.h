/* SPDX-License-Identifier: MIT */
/*
 * abuse_loop.h - the drive's CAN service (mc_app_can on the host HAL port)
 * closed around the RH-8D plant, driven only by CAN frames: the harness of
 * the parameter-extreme and flood cases of tests/abuse.
 */
#ifndef ABUSE_LOOP_H
#define ABUSE_LOOP_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_app_can.h"
#include "rh8d_plant.h"
#include "encoder.h"

typedef struct {
    mc_drive_t drive;
    mc_app_can_t ac;
    plant_t plant;
    encoder_t enc;
    uint32_t node;
    /* replies seen since the last abuse_take_* call */
    uint32_t acks[0x80];
    uint32_t errors[0x80];      /* by rejected message code */
    uint32_t param_values;
    uint32_t heartbeats;
    uint32_t bus_status;
    mc_can_bus_status_t last_bus;
    mc_can_error_t last_error;
} abuse_loop_t;

/* Boot the drive (defaults, no store) on the nominal plant. */
void abuse_loop_boot(abuse_loop_t *l, const plant_params_t *pp);
/* The same with the drive's arithmetic (fixed: the integer combination
 * rules of the Cortex-M0 image) and a parameter store (NULL: none). */
void abuse_loop_boot_ex(abuse_loop_t *l, const plant_params_t *pp, mc_arith_t arith,
                        const mc_store_t *store);
/* One 1 ms tick: encoder from the plant, service tick, replies collected,
 * plant advanced with the DAC output (0 V when the amplifier is off), then
 * the main loop's work (mc_app_can_background: rebuilds, saves). */
void abuse_loop_tick(abuse_loop_t *l);
/* Put a frame on the drive's receive queue; false when the queue was full. */
bool abuse_loop_inject(abuse_loop_t *l, const hal_can_frame_t *f);
void abuse_loop_cmd(abuse_loop_t *l, mc_can_msg_t msg);
void abuse_loop_param(abuse_loop_t *l, uint32_t id, float value);
void abuse_loop_move(abuse_loop_t *l, float target_rad, float duration_s);

/* A move has completed when the shaft rests within this of the target:
 * 14 encoder counts, 70x the drive's default steady error (2.8 counts). */
#define ABUSE_TOL_RAD 1.0e-3f

/* Outcome of a nominal move with one parameter set. */
typedef enum {
    ABUSE_REFUSED = 0,      /* a PARAM_SET was refused (up front) */
    ABUSE_COMPLETED = 1,    /* reached the target, no fault, no chatter */
    ABUSE_STALLED = 2,      /* no fault, but the shaft is not at the target */
    ABUSE_CHATTER = 3,      /* full-scale output chatter in the hold */
    ABUSE_FAULTED = 4       /* a supervisor fault stopped the move */
} abuse_outcome_t;

#define ABUSE_REFUSED_MOVE 100u  /* refused_id when the MOVE (or ENABLE) was refused */

typedef struct {
    abuse_outcome_t outcome;
    uint32_t refused_id;    /* parameter refused, for ABUSE_REFUSED */
    float final_err_rad;
    float hold_u_rms_v;     /* output RMS over the last 0.5 s */
    float hold_u_peak_v;
    uint32_t hold_sign_flips; /* sign changes of u with |u| > 1 V in the hold */
    uint16_t faults;
} abuse_move_result_t;

/* Set the parameters (ids MC_CAN_P_J_A..MC_CAN_P_VEL_TAU, in that order,
 * over CAN), enable, move target_rad in duration_s, hold hold_s, judge. */
void abuse_nominal_move(const float v[6], const plant_params_t *pp, float target_rad,
                        float duration_s, float hold_s, abuse_move_result_t *r);

/* As abuse_nominal_move; bypass = true writes the set straight into the
 * drive (schema ranges only, no combination or move check) and starts the
 * move directly: the judge's own test that it sees stalls and chatter. */
void abuse_nominal_move_ex(const float v[6], const plant_params_t *pp, float target_rad,
                           float duration_s, float hold_s, bool bypass, abuse_move_result_t *r);

const char *abuse_outcome_name(abuse_outcome_t o);

#endif /* ABUSE_LOOP_H */
