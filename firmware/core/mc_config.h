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
#define MC_CFG_FFIELD(k, f, ...) MC_CFG_FT_##k f;

/* The configuration in float32 SI units, one field per schema row, in
 * table order (units in the names). */
typedef struct {
    MC_CONFIG_TABLE(MC_CFG_FFIELD, MC_CFG_FFIELD)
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

/* The float view of a fixed record: every field fixed / scale (exact for
 * the schema's integers below 2^24, correctly rounded above). */
void mc_config_from_fixed(const struct mcq_config_s *q, mc_config_t *f);

/* --- combinations the paper controller can run with (issue 16) ------------
 * The single-value ranges are the schema's (mc_config_schema.h); these are
 * the rules over several values. Checked on top of mc_config_validate by
 * the CAN service (PARAM_SET and the stored record at boot; images with
 * float arithmetic), so no parameter write can leave a drive that
 * stalls silently or chatters; docs/can.md "Parameter ranges" derives each
 * rule. With u_b = xi/k (breakaway voltage), q = one encoder count,
 * K = (lambda J_a - v) n / k (the equivalent control's velocity gain):
 *   hold band  e_b = gamma u_b / ((rho - u_b) lambda): the error below which
 *              the standing shaft stays stuck. e_b >= 0.75 q and e_b >= 1.5 x
 *              the shaft's travel in one tick under the full switching
 *              voltage, 0.5 b_min T^2 (rho - u_b) (the clamp u_limit does
 *              not help: measured, it chatters at +/-u_limit): a smaller
 *              band is overshot by each breakaway and the hold turns into
 *              a +/-rho limit cycle; e_b <= MC_CFG_HOLD_BAND_MAX_RAD, the
 *              precision a finished move promises;
 *   rho >= 1.5 u_b: the switching term beats stiction with margin;
 *   rho / gamma <= MC_CFG_LAYER_SLOPE_MAX: the boundary layer's slope; a
 *              steeper one turns the hold into a +/-rho limit cycle at 1 ms;
 *   K b_min T <= 0.5 with b_min = k / (J n) of the motor alone (the
 *              lightest plant): the velocity loop of u_eq stays stable;
 *   u_limit >= stale_u_v: the stale-encoder check (mc_sup) fires at
 *              |u| >= stale_u_v, so a clamp below it would hide a dead
 *              encoder, and a clamp below breakaway would look like one;
 *   u_limit >= rho: a clamp that cuts the switching term breaks the
 *              reaching condition (measured: it chatters at +/-u_limit).
 * In robust and PID mode only u_limit >= stale_u_v applies (the others are
 * the paper law's). MC_ERR_RANGE names no rule;
 * mc_config_combination_rule() says which. */
#define MC_CFG_HOLD_BAND_MIN_COUNTS 0.75f
#define MC_CFG_HOLD_KICK_RATIO 1.5f
#define MC_CFG_HOLD_BAND_MAX_RAD 7.0e-4f
#define MC_CFG_RHO_MIN_BREAKAWAY 1.5f
#define MC_CFG_LAYER_SLOPE_MAX 130.0f
#define MC_CFG_VEL_LOOP_GAIN_MAX 0.5f

typedef enum {
    MC_CFG_COMBO_OK = 0,
    MC_CFG_COMBO_HOLD_HUNTS = 1,    /* e_b below 0.75 count or 2 one-tick kicks */
    MC_CFG_COMBO_HOLD_LOOSE = 2,    /* e_b above MC_CFG_HOLD_BAND_MAX_RAD */
    MC_CFG_COMBO_RHO_WEAK = 3,      /* rho below 1.5 u_b */
    MC_CFG_COMBO_LAYER_STEEP = 4,   /* rho / gamma too large */
    MC_CFG_COMBO_VEL_LOOP = 5,      /* K b_min T too large */
    MC_CFG_COMBO_U_LIMIT = 6        /* u_limit below the stale threshold or rho */
} mc_cfg_combo_t;

/* Which rule cfg (already valid for mc_config_validate) breaks, if any. */
mc_cfg_combo_t mc_config_combination_rule(const mc_config_t *cfg, float stale_u_v);
/* MC_OK, or MC_ERR_RANGE when a rule above is broken. */
mc_status_t mc_config_check_combination(const mc_config_t *cfg, float stale_u_v);
/* Can the paper controller finish a quintic move of delta_rad in
 * duration_s? While sliding, the switching term (at most 0.9 rho, minus
 * breakaway u_b and the peak acceleration's share) must cover what the
 * equivalent control and viscosity take, lambda J_a n / k per rad/s: that
 * gives the speed w_max the tuning allows. Refused (MC_ERR_RANGE) when the
 * distance at w_max takes more than MC_CFG_MOVE_TIME_RATIO x duration, when
 * the reference would lead such a shaft by more than half the following
 * limit (0: not checked), or when the plant's peak voltage exceeds u_limit.
 * A slower shaft finishes late, never silently short. MC_OK in robust and
 * PID mode (the bound is the paper law's). */
#define MC_CFG_MOVE_TIME_RATIO 2.0f
mc_status_t mc_config_check_move(const mc_config_t *cfg, float delta_rad, float duration_s,
                                 float following_limit_rad);

#endif /* MC_CONFIG_H */
