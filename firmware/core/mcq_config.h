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

#endif /* MCQ_CONFIG_H */
