/* SPDX-License-Identifier: MIT */
/*
 * mc_config.h - the one configuration record of the drive.
 *
 * Everything the drive is derived from: the design model of the motor
 * (paper Sec. 5), the sliding-mode tuning (eqs. 6-11), the velocity
 * estimator, the reference trajectory, the output stage, the robust and
 * PID modes and the CAN service. The fields, defaults and ranges are the
 * rows of mc_config_schema.h; this is the float32 view, mcq_config.h the
 * scaled-integer one.
 */
#ifndef MC_CONFIG_H
#define MC_CONFIG_H

#include <stdint.h>
#include "mc_status.h"
#include "mc_config_schema.h"

/* Control period: the 1 ms timer tick (paper Sec. 5: T = 1e-3 s). */
#define MC_TICK_US 1000u
#define MC_TICK_S 1.0e-3f

/* Nominal RH-8D-6006 parameters (paper Sec. 5), load side of the gear. */
#define MC_RH8D_GEAR_RATIO 50.0f          /* n */
#define MC_RH8D_K_NM_PER_V 0.21f          /* k, electromechanical constant */
#define MC_RH8D_J_KG_M2 6.87e-5f          /* J, nominal inertia */
#define MC_RH8D_V_NM_S 1.041e-3f          /* v, viscous friction */
#define MC_RH8D_XI_NM 0.119f              /* xi, Coulomb friction */

/* Encoder default: 90,000 counts per output revolution = 6.98e-5 rad,
 * the paper's 7e-5 rad precision. */
#define MC_ENC_COUNTS_PER_REV_DEFAULT 90000u

/* Servo-amplifier input range (paper Sec. 5: [-10, 10] V). */
#define MC_U_MAX_V 10.0f

#define MC_PI_F 3.14159265358979f
#define MC_TWO_PI_F 6.28318530717959f

typedef enum {
    MC_CTRL_PAPER = 0,  /* eqs. (10)-(11), literal reading (README) */
    MC_CTRL_ROBUST = 1, /* tracking SMC + disturbance observer + inertia adaptation */
    MC_CTRL_PID = 2     /* cascade position-velocity PID baseline */
} mc_ctrl_mode_t;

typedef enum {
    MC_TRAJ_MOVE = 0, /* quintic rest-to-rest move, then hold */
    MC_TRAJ_SINE = 1, /* theta* = theta0 + A (1 - cos(2 pi f t)) / 2 */
    MC_TRAJ_HOLD = 2  /* constant reference */
} mc_traj_kind_t;

/* Record field types by schema kind (mc_config_schema.h). */
#define MC_CFG_FT_REAL float
#define MC_CFG_FT_SREAL float
#define MC_CFG_FT_UINT uint32_t
#define MC_CFG_FT_CTRL mc_ctrl_mode_t
#define MC_CFG_FT_TRAJ mc_traj_kind_t
#define MC_CFG_FFIELD(k, f, q, s, d, lo, hi, live, unit, doc) MC_CFG_FT_##k f;
#define MC_CFG_FFIELD_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MC_CFG_FFIELD(k, f, q, s, d, lo, hi, live, unit, doc)

/* The configuration in float32 SI units, one field per schema row, in
 * table order (units in the names). */
typedef struct {
    MC_CONFIG_TABLE(MC_CFG_FFIELD, MC_CFG_FFIELD_C)
} mc_config_t;

/* Defaults of the schema: design at J_a = J, tuning of README
 * "Parameters and why". */
void mc_config_default(mc_config_t *cfg);

/* MC_OK, MC_ERR_NULL, MC_ERR_NONFINITE if any real field is NaN or
 * infinite, else MC_ERR_RANGE for the first field outside its schema
 * range. The boundary check: the control stages assume a valid record. */
mc_status_t mc_config_validate(const mc_config_t *cfg);

struct mcq_config_s;
/* The record in the fixed-point units of mcq_config_t: every real field
 * rounded to nearest (round(x * scale), in double), the others copied.
 * MC_OK, MC_ERR_NULL, or the mc_config_validate error, with *q then
 * unspecified. */
mc_status_t mc_config_to_fixed(const mc_config_t *f, struct mcq_config_s *q);

#endif /* MC_CONFIG_H */
