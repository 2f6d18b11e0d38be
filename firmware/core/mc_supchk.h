/* SPDX-License-Identifier: MIT */
/*
 * mc_supchk.h - the supervisor's numeric checks, float32 kernel: the
 * limits of mc_sup_limits_t converted once to rad, V and rad/s, applied to
 * what one tick measured and decided. Feeds mc_sup_check (mc_sup.h); the
 * fixed-point kernel is mcq_supchk.h.
 */
#ifndef MC_SUPCHK_H
#define MC_SUPCHK_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_status.h"
#include "mc_sup.h"

typedef struct {
    float following_limit_rad;  /* 0 disables */
    float stale_u_v;
    float overspeed_rad_s;
    float pos_min_rad;
    float pos_max_rad;
} mc_supchk_t;

/* Limits from lim (integer micro-units divided exactly: 2000000 urad is
 * 2.0f). MC_OK or the mc_sup_limits_check error. */
mc_status_t mc_supchk_init(mc_supchk_t *k, const mc_sup_limits_t *lim);

/* The checks on what one tick measured (theta, omega) and decided
 * (theta*, u_cmd before the clamp): faults among NONFINITE (NaN/inf or
 * |u| > 1000 V), FOLLOWING (while driving), OVERSPEED, POS_LIMIT;
 * *driven_hard = |u| >= the stale voltage. Scalars, not a struct, so
 * nothing is built on the tick stack. Cannot fail. */
uint16_t mc_supchk_step(const mc_supchk_t *k, float theta_meas_rad, float theta_ref_rad,
                        float omega_est_rad_s, float u_cmd_v, bool driving, bool *driven_hard);

#endif /* MC_SUPCHK_H */
