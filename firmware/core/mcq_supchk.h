/* SPDX-License-Identifier: MIT */
/*
 * mcq_supchk.h - the supervisor's numeric checks, fixed-point kernel: the
 * rules of mc_supchk.h with each limit converted once, at initialisation,
 * to the unit the tick already has. Integer only; the step has no
 * division (checked on Cortex-M0 code by tools/check.d/15-fixed-m0.sh).
 *   following  |theta*_q16 - counts<<16| > following_limit_counts<<16
 *   stale      driven hard: |u_cmd_q24| >= stale_u_q24
 *   overspeed  |omega_q8| > overspeed_q8 (counts/s Q8)
 *   position   counts outside [pos_min_counts, pos_max_counts]
 *   range      u_cmd_q24 on an int32 rail (the Q24 format saturated) or
 *              |theta*| beyond the int32 count range: the fixed path's
 *              "out-of-range internal value" (it has no NaN)
 */
#ifndef MCQ_SUPCHK_H
#define MCQ_SUPCHK_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_status.h"
#include "mc_sup.h"

typedef struct {
    int32_t following_limit_counts; /* 0 disables */
    int32_t stale_u_q24;            /* V Q24 */
    int32_t overspeed_q8;           /* counts/s Q8 */
    int32_t pos_min_counts;
    int32_t pos_max_counts;
} mcq_supchk_t;

/* Limits in counts of an encoder with counts_per_rev counts: conversions
 * round to nearest in 64 bits and saturate to int32 (they divide: call at
 * initialisation, not in the tick). MC_OK or the mc_sup_limits_check error. */
mc_status_t mcq_supchk_init(mcq_supchk_t *k, const mc_sup_limits_t *lim,
                            uint32_t counts_per_rev);

/* As mc_supchk_step on counts, theta* (counts Q16), omega (counts/s Q8)
 * and u_cmd (V Q24); all differences in 64 bits, so no input overflows. */
uint16_t mcq_supchk_step(const mcq_supchk_t *k, int32_t enc_counts, int64_t theta_ref_q16,
                         int32_t omega_est_q8, int32_t u_cmd_q24, bool driving,
                         bool *driven_hard);

#endif /* MCQ_SUPCHK_H */
