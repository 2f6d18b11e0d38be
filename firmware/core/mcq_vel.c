/* SPDX-License-Identifier: MIT */
/* mcq_vel.c - fixed-point twin of mc_vel: backward count difference and a first-order low-pass,
 * alpha = T/(tau + T); contract in mcq_vel.h. */
#include "mcq_vel.h"

#include <stddef.h>
#include "mcq_math.h"

/* 1000 ticks per second in Q8, and the largest |counts per tick| whose
 * velocity fits int32 (constant expressions: no division in the tick). */
#define MCQ_VEL_TICKS_PER_S_Q8 (1000u << MCQ_OMEGA_FRAC_BITS)
#define MCQ_VEL_DC_MAX (0x7FFFFFFFu / MCQ_VEL_TICKS_PER_S_Q8)

mc_status_t mcq_vel_init(mcq_vel_t *vel, const mcq_config_t *cfg)
{
    if (vel == NULL) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mcq_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    /* Configuration time: one integer division, rounded to nearest. */
    const uint64_t den = (uint64_t)cfg->vel_tau_us + 1000u;
    const uint64_t alpha_q30 = (((uint64_t)1000u << 30) + (den / 2u)) / den;
    vel->alpha_q30 = (int32_t)alpha_q30;
    mcq_vel_reset(vel);
    return MC_OK;
}

void mcq_vel_reset(mcq_vel_t *vel)
{
    vel->prev_counts = 0;
    vel->primed = false;
    vel->omega_q8 = 0;
}

int32_t mcq_vel_step(mcq_vel_t *vel, int32_t counts)
{
    if (!vel->primed) {
        vel->prev_counts = counts;
        vel->primed = true;
        return vel->omega_q8;
    }
    /* Modular difference: correct across the int32 wrap of the counter. */
    const uint32_t dc_u = (uint32_t)counts - (uint32_t)vel->prev_counts;
    const int32_t dc = (int32_t)dc_u;
    vel->prev_counts = counts;
    /* raw = dc 1000 2^8 saturated to int32, in 32-bit arithmetic while
     * |dc| <= INT32_MAX / 256000 (8388 counts per tick, i.e. always but
     * for an encoder fault); beyond, the 64-bit product saturated. */
    const uint32_t tps_u = MCQ_VEL_TICKS_PER_S_Q8;
    const uint32_t dc_max_u = MCQ_VEL_DC_MAX;
    const int32_t ticks_per_s_q8 = (int32_t)tps_u;
    const int32_t dc_max = (int32_t)dc_max_u;
    int32_t raw_q8;
    if ((dc > dc_max) || (dc < -dc_max)) {
        raw_q8 = mcq_sat_s32((int64_t)dc * ticks_per_s_q8);
    } else {
        raw_q8 = dc * ticks_per_s_q8;
    }
    /* step = round(diff alpha / 2^30), half away from zero, exactly, in
     * 32-bit words: |diff| = |raw - omega| <= 2^32 - 1 is the modular
     * difference of the two int32 (no 64-bit negation), alpha <= 2^30,
     * so |step| <= |diff| fits uint32. The new omega lies between omega
     * and raw, both int32: it cannot overflow (no saturation needed). */
    const int32_t om = vel->omega_q8;
    const bool neg = raw_q8 < om;
    const uint32_t m =
        neg ? ((uint32_t)om - (uint32_t)raw_q8) : ((uint32_t)raw_q8 - (uint32_t)om);
    const uint32_t alpha_u = (uint32_t)vel->alpha_q30; /* (0, 2^30] */
    const uint32_t st = (uint32_t)((mcq_mul_u32_u32(m, alpha_u) + ((uint64_t)1u << 29)) >> 30);
    vel->omega_q8 = (int32_t)(neg ? ((int64_t)om - (int64_t)st) : ((int64_t)om + (int64_t)st));
    return vel->omega_q8;
}
