/* SPDX-License-Identifier: MIT */
/*
 * mcq_config.h - the drive configuration as scaled integers, the form it
 * arrives in over CAN, for the fixed-point control path (mcq_*).
 *
 * Each field holds the physical quantity of the float mc_config_t in a
 * fixed decimal unit (the unit is in the name); the fields, defaults and
 * ranges are the rows of mc_config_schema.h, whose ranges keep every gain
 * the pipeline derives inside its Q format (docs/fixed_point.md, "Ranges").
 */
#ifndef MCQ_CONFIG_H
#define MCQ_CONFIG_H

#include <stdint.h>
#include "mc_config.h"
#include "mc_status.h"

/* The fixed path counts time in ticks and takes T = 1 ms literally
 * (velocity scaling, trajectory durations in ms). */
#if MC_TICK_US != 1000u
#error "mcq_* assumes a 1 ms tick"
#endif

/* Record field types by schema kind (mc_config_schema.h). */
#define MCQ_CFG_FT_REAL uint32_t
#define MCQ_CFG_FT_SREAL int32_t
#define MCQ_CFG_FT_UINT uint32_t
#define MCQ_CFG_FT_CTRL mc_ctrl_mode_t
#define MCQ_CFG_FT_TRAJ mc_traj_kind_t
#define MCQ_CFG_FIELD(k, f, q, ...) MCQ_CFG_FT_##k q;

/* One field per schema row, in the fixed unit its name carries. */
typedef struct mcq_config_s {
    MC_CONFIG_TABLE(MCQ_CFG_FIELD, MCQ_CFG_FIELD)
} mcq_config_t;

/* The schema defaults (the values of mc_config_default() in these units). */
void mcq_config_default(mcq_config_t *cfg);

/* MC_OK, MC_ERR_NULL, or MC_ERR_RANGE for a field outside its schema
 * range (or an unknown enum value). Integer only. */
mc_status_t mcq_config_validate(const mcq_config_t *cfg);

/* --- the combination rules in integers (issue 16) --------------------------
 * The rules of mc_config_combination_rule and mc_config_check_move
 * (mc_config.h, docs/can.md "Parameter ranges") for the images without
 * float arithmetic (the Cortex-M0 and Cortex-M3 fixed-point images): the
 * same decision on every parameter set, in integers only (32x32->64
 * products, no division, no float), cheap enough for the tick's PARAM_SET
 * and MOVE checks (figures: docs/fixed_point.md "Combination rules").
 *
 * Scaling: each rule is rewritten as a comparison of two exact products
 * of the fixed record's integers (e.g. the hold band e_b = G X / (D L)
 * rad with D = R K - 1000 X; the derivation is at each rule in
 * mcq_config.c); the products need up to 112 bits and are formed exactly
 * in 128-bit words. Constants are the float rule's decimal ones; pi is
 * ceil(pi 2^30) / 2^30.
 * Rounding margin: the float rule rounds (float32 values and operations,
 * a few tens of units of 2^-24 at most, plus the cancellation of
 * 0.9 rho - u_b and lambda J_a - v, which the integer rule bounds by
 * 2^-MCQ_CFG_MARGIN_SHIFT of the operands); the integer rule refuses every
 * pair of sides within 2^-MCQ_CFG_MARGIN_SHIFT (6.1e-5, relative) of
 * equality. So an integer accept is a float accept, always; the two differ
 * only for sets within that margin of a rule's boundary, and there the
 * integer rule refuses (tests/config: config.combo_fixed_vs_float).
 * Overflow: none for records that pass mcq_config_validate (every bound
 * is stated at its product; a carry out of 128 bits is an MC_ASSERT).
 * Rule codes: the first broken rule in the float rule's order; at a
 * boundary the integer rule may name an earlier one. */
#define MCQ_CFG_MARGIN_SHIFT 14u

/* Which rule q (valid for mcq_config_validate) breaks with the supervisor's
 * stale-encoder threshold stale_mv (mV), if any. */
mc_cfg_combo_t mcq_config_combination_rule(const mcq_config_t *q, uint32_t stale_mv);
/* MC_OK, MC_ERR_NULL, or MC_ERR_RANGE when a rule is broken. */
mc_status_t mcq_config_check_combination(const mcq_config_t *q, uint32_t stale_mv);
/* mc_config_check_move for a quintic move from from_urad to to_urad in
 * duration_ms (0: MC_ERR_RANGE), following-error limit following_urad
 * (0: not checked); the distance is exact (|to - from| < 2^32). MC_OK in
 * robust and PID mode. */
mc_status_t mcq_config_check_move(const mcq_config_t *q, int32_t from_urad, int32_t to_urad,
                                  uint16_t duration_ms, uint32_t following_urad);

#endif /* MCQ_CONFIG_H */
