/* SPDX-License-Identifier: MIT */
/* mcq_traj.c - fixed-point twin of mc_traj (same three kinds, same formulas; see mc_traj.h), in
 * encoder counts; contract in mcq_traj.h. */
#include "mcq_traj.h"

#include <stdbool.h>
#include <stddef.h>
#include "mcq_math.h"

#define MAX_AMP_Q16 140737488355328LL /* 2^47 */

static int64_t apply_sign(uint64_t m, bool neg)
{
    return neg ? -(int64_t)m : (int64_t)m;
}

mc_status_t mcq_traj_urad_to_q16(int64_t urad, uint32_t cpr, int64_t *out_q16)
{
    const bool neg = urad < 0;
    const uint64_t m = neg ? (uint64_t)(-urad) : (uint64_t)urad;
    if (m > 4000000000000ULL) { /* 4e6 rad: keeps m * cpr below 2^64 */
        return MC_ERR_RANGE;
    }
    uint64_t q;
    /* urad cpr 2^56 / (2 pi 2^40 1e6) = urad 1e-6 cpr 2^16 / (2 pi) */
    if (!mcq_muldiv_u64(m * cpr, 1ULL << 56, MCQ_TWO_PI_Q40 * 1000000u,
                        (uint64_t)MAX_AMP_Q16, &q)) {
        return MC_ERR_RANGE;
    }
    *out_q16 = apply_sign(q, neg);
    return MC_OK;
}

mc_status_t mcq_traj_start_q16(mcq_traj_t *tr, mc_traj_kind_t kind, int64_t theta0_q16,
                               int64_t amp_q16, uint32_t duration_ms)
{
    if (tr == NULL) {
        return MC_ERR_NULL;
    }
    if ((duration_ms < 1u) || (duration_ms > 3600000u) || (amp_q16 >= MAX_AMP_Q16) ||
        (amp_q16 <= -MAX_AMP_Q16) || (theta0_q16 >= MAX_AMP_Q16) ||
        (theta0_q16 <= -MAX_AMP_Q16)) {
        return MC_ERR_RANGE;
    }
    if ((kind != MC_TRAJ_MOVE) && (kind != MC_TRAJ_SINE) && (kind != MC_TRAJ_HOLD)) {
        return MC_ERR_RANGE;
    }
    const bool neg = amp_q16 < 0;
    const uint64_t amp_m = neg ? (uint64_t)(-amp_q16) : (uint64_t)amp_q16;
    const uint64_t n = duration_ms; /* 1 tick = 1 ms */
    /* Peak omega* must fit the Q8 velocity format with margin: 1.875 A/D
     * (MOVE) or pi A/D (SINE) below 2^22 counts/s, i.e. the gains below
     * 2^37 in Q16. */
    const uint64_t gain_max = 1ULL << 37;
    uint64_t vel_gain;
    bool ok;
    if (kind == MC_TRAJ_SINE) {
        /* (A/2)(2 pi / D) = A pi 1000 / N, in counts/s Q16. */
        ok = mcq_muldiv_u64(amp_m * 500u, MCQ_TWO_PI_Q40, n << 40, gain_max, &vel_gain);
    } else {
        ok = mcq_muldiv_u64(amp_m, 1000u, n, gain_max, &vel_gain);
    }
    uint64_t acc_gain = 0u;
    if (ok && (kind == MC_TRAJ_SINE)) {
        ok = mcq_muldiv_u64(vel_gain, MCQ_TWO_PI_Q40 * 1000u, n << 40, 1ULL << 62, &acc_gain);
    } else if (ok) {
        ok = mcq_muldiv_u64(amp_m, 1000000u, n * n, 1ULL << 62, &acc_gain);
    } else {
        /* the velocity gain is out of range: reported below */
    }
    if (!ok) {
        return MC_ERR_RANGE;
    }
    tr->kind = kind;
    tr->theta0_q16 = theta0_q16;
    tr->amp_q16 = amp_q16;
    tr->half_amp_q16 = apply_sign((amp_m + 1u) >> 1, neg);
    tr->vel_gain_q16 = apply_sign(vel_gain, neg);
    tr->acc_gain_q16 = apply_sign(acc_gain, neg);
    mc_traj_clock_start(&tr->clk, (uint32_t)n);
    tr->inv_n_q60 = ((1ULL << 60) + (n / 2u)) / n;
    tr->x_acc_q60 = 0u;
    tr->ph_acc_q60 = 0u;
    return MC_OK;
}

mc_status_t mcq_traj_start(mcq_traj_t *tr, mc_traj_kind_t kind, int32_t theta0_counts,
                           int32_t amplitude_urad, uint32_t duration_ms, uint32_t cpr)
{
    if (cpr < 4u) {
        return MC_ERR_RANGE;
    }
    int64_t amp_q16;
    const mc_status_t st = mcq_traj_urad_to_q16(amplitude_urad, cpr, &amp_q16);
    if (st != MC_OK) {
        return st;
    }
    return mcq_traj_start_q16(tr, kind, (int64_t)theta0_counts * 65536, amp_q16, duration_ms);
}

mc_status_t mcq_traj_init(mcq_traj_t *tr, const mcq_config_t *cfg, int32_t theta0_counts)
{
    const mc_status_t st = mcq_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    return mcq_traj_start(tr, cfg->traj_kind, theta0_counts, cfg->traj_amplitude_urad,
                          cfg->traj_duration_ms, cfg->enc_counts_per_rev);
}

void mcq_traj_reset(mcq_traj_t *tr)
{
    mc_traj_clock_reset(&tr->clk);
    tr->x_acc_q60 = 0u;
    tr->ph_acc_q60 = 0u;
}

/* round(a b / 2^30) for b a Q30 value that fits int32. */
static int64_t mul_q30(int64_t a, int64_t b_q30)
{
    return mcq_mul_s64_s32_rshift(a, (int32_t)b_q30, 30);
}

static mcq_ref_t quintic(const mcq_traj_t *tr, bool with_alpha)
{
    mcq_ref_t r;
    if (tr->clk.tick >= tr->clk.duration_ticks) {
        r.theta_q16 = tr->theta0_q16 + tr->amp_q16;
        r.omega_q8 = 0;
        r.alpha_q4 = 0;
        return r;
    }
    /* x = t/N in Q32 from tick inv_n (tick < N <= 3.6e6, inv_n <= 2^60),
     * kept exactly as a running sum (no product in the tick): rounding
     * 0.5 LSB plus tick 2^-61 from inv_n, so x < 1 - 2^-22 stays below
     * 2^32. */
    const uint32_t x_in = (uint32_t)((tr->x_acc_q60 + ((uint64_t)1u << 27)) >> 28);
    /* As mc_traj: the second half is evaluated at y = 1 - x with
     * p(x) = 1 - p(y), p'(x) = p'(y), where the powers are small. */
    const bool mirror = x_in > ((uint32_t)1u << 31);
    const uint32_t xq32 = (!mirror) ? x_in : (0u - x_in); /* <= 2^31 */
    /* The polynomials in factored form on 32-bit mantissas, every factor
     * non-negative for x in [0, 1/2] (X = x in Q32 <= 2^31), so each step
     * is one unsigned 32x32->64 product:
     *   w = x (1 - x)               Q34, from X (2^32 - X) exactly, 0.5 LSB
     *   x^2 = x - w, x^3 = x^2 x    Q34, Q35
     *   p   = x^3 (4 + h), h = 6 - 9x - 6w in [0, 6]   (= 10x^3 - 15x^4 + 6x^5)
     *   p'  = 30 w^2                                    (= 30x^2 (1 - x)^2)
     *   p'' = 60 w (1 - 2x)                             (= 60x - 180x^2 + 120x^3)
     * Error before the final rounding: p < 0.5 LSB of Q30 (x^3 to 2^-35
     * times 4 + h <= 10, h to 0.6 2^-29 times x^3 <= 1/8), p' < 0.5 LSB of
     * Q30 (60 w times w's 2^-35), p'' < 0.5 LSB of Q28; x's own rounding
     * (2^-33) adds p' 2^-33 < 0.25 LSB to p. At x = 1/2 exactly
     * w, x^2, x^3 reach 2^32 and are held at 2^32 - 1 (1 LSB of Q34/Q35). */
    const uint32_t top = UINT32_MAX;
    /* 0u - X is 2^32 - X (and 0 for X = 0, where w = 0 anyway). */
    const uint64_t w_r = (mcq_mul_u32_u32(xq32, 0u - xq32) + ((uint64_t)1u << 29)) >> 30;
    const uint32_t w = (w_r > top) ? top : (uint32_t)w_r;
    /* w <= 4X (1 - x) <= 4X, so x^2 = 4X - w >= 0. */
    const uint64_t x2_r = ((uint64_t)xq32 << 2) - w;
    const uint32_t x2 = (x2_r > top) ? top : (uint32_t)x2_r;
    const uint64_t x3_r = (mcq_mul_u32_u32(x2, xq32) + ((uint64_t)1u << 30)) >> 31;
    const uint32_t x3 = (x3_r > top) ? top : (uint32_t)x3_r;
    /* h in Q34 (9x = 36 X; the products by the constants are 32x16, so
     * that no 64x64 helper is called and, on ARMv6-M, two MULS each);
     * rounding can push it a few LSB below 0 near x = 1/2. */
    const uint64_t h_pos = ((uint64_t)6u << 34) - mcq_mul_u32_u16(xq32, 36u); /* 6 - 9x >= 1.5 */
    const uint64_t h_neg = mcq_mul_u32_u16(w, 6u);
    const int64_t h34 = (int64_t)h_pos - (int64_t)h_neg;
    const uint32_t h29 = (h34 <= 0) ? 0u : (uint32_t)(((uint64_t)h34 + 16u) >> 5);
    /* x^3 (4 + h) in Q64: x^3 h + 4 x^3 2^29; p <= 1/2 keeps it < 2^63. */
    const uint64_t p64 = mcq_mul_u32_u32(x3, h29) + ((uint64_t)x3 << 31);
    /* p <= 1/2 + rounding and p' <= 30/16: both fit 32-bit words, in
     * which the clamps below are done. */
    const uint32_t p_r = (uint32_t)((p64 + ((uint64_t)1u << 33)) >> 34);
    /* 30 w^2 = 15 (w^2 / 2^5) / 2^32 in Q30 from Q68; w^2 / 2^5 < 2^59. */
    const uint64_t w2 = (mcq_mul_u32_u32(w, w) + 16u) >> 5;
    const uint32_t dp = (uint32_t)((((w2 << 4) - w2) + ((uint64_t)1u << 31)) >> 32);
    const uint32_t one_q30 = (uint32_t)1u << 30;
    const uint32_t p_c = (p_r > one_q30) ? one_q30 : p_r;
    const uint32_t p = (!mirror) ? p_c : (one_q30 - p_c);
    r.theta_q16 = tr->theta0_q16 + mcq_mul_s64_s32_rshift(tr->amp_q16, (int32_t)p, 30);
    r.omega_q8 = mcq_sat_s32(mcq_mul_s64_s32_rshift(tr->vel_gain_q16, (int32_t)dp, 38));
    r.alpha_q4 = 0;
    if (with_alpha) {
        /* 60 w (1 - 2x) = 15 (w (1 - 2x) / 2^4) / 2^32 in Q28 from Q66;
         * 1 - 2x in Q32 is 0u - 2X (0 at x = 0, where w = 0). */
        const uint64_t wv = (mcq_mul_u32_u32(w, 0u - (xq32 << 1)) + 8u) >> 4;
        int64_t ddp = (int64_t)((((wv << 4) - wv) + ((uint64_t)1u << 31)) >> 32);
        ddp = mirror ? -ddp : ddp;
        r.alpha_q4 = mcq_sat_s32(mcq_mul_s64_s32_rshift(tr->acc_gain_q16, (int32_t)ddp, 40));
    }
    return r;
}

static mcq_ref_t raised_cosine(const mcq_traj_t *tr, bool with_alpha)
{
    mcq_ref_t r;
    /* phase_tick inv_n (the running sum, < 2^60 + N): the phase is below
     * 2^32 except when rounding reaches a full turn, which wraps to 0. */
    const uint32_t ph = (uint32_t)((tr->ph_acc_q60 + ((uint64_t)1u << 27)) >> 28);
    const int64_t c = mcq_cos_q30(ph);
    const int64_t s = mcq_sin_q30(ph);
    /* (A/2)(1 - c) = A/2 - (A/2) c: 1 - c reaches 2^31, beyond int32. */
    r.theta_q16 = tr->theta0_q16 + tr->half_amp_q16 - mul_q30(tr->half_amp_q16, c);
    r.omega_q8 = mcq_sat_s32(mcq_mul_s64_s32_rshift(tr->vel_gain_q16, (int32_t)s, 38));
    r.alpha_q4 = with_alpha
                     ? mcq_sat_s32(mcq_mul_s64_s32_rshift(tr->acc_gain_q16, (int32_t)c, 42))
                     : 0;
    return r;
}

mcq_ref_t mcq_traj_ref(const mcq_traj_t *tr)
{
    return mcq_traj_ref_sel(tr, true);
}

mcq_ref_t mcq_traj_ref_sel(const mcq_traj_t *tr, bool with_alpha)
{
    mcq_ref_t r;
    switch (tr->kind) {
    case MC_TRAJ_MOVE:
        r = quintic(tr, with_alpha);
        break;
    case MC_TRAJ_SINE:
        r = raised_cosine(tr, with_alpha);
        break;
    case MC_TRAJ_HOLD:
    default:
        r.theta_q16 = tr->theta0_q16;
        r.omega_q8 = 0;
        r.alpha_q4 = 0;
        break;
    }
    return r;
}

mcq_ref_t mcq_traj_step(mcq_traj_t *tr)
{
    const mcq_ref_t r = mcq_traj_ref(tr);
    mcq_traj_advance(tr);
    return r;
}

void mcq_traj_advance(mcq_traj_t *tr)
{
    mc_traj_clock_advance(&tr->clk);
    /* The running sums stay tick inv_n and phase_tick inv_n exactly
     * (x_acc is only read while tick < N). Only the kind's own sum is
     * kept: the quintic reads x_acc, the sine ph_acc, a hold neither, and
     * the kind changes only through mcq_traj_start_q16, which zeroes both. */
    if (tr->kind == MC_TRAJ_MOVE) {
        if (tr->clk.tick < tr->clk.duration_ticks) {
            tr->x_acc_q60 += tr->inv_n_q60;
        }
    } else if (tr->kind == MC_TRAJ_SINE) {
        if (tr->clk.phase_tick == 0u) {
            tr->ph_acc_q60 = 0u;
        } else {
            tr->ph_acc_q60 += tr->inv_n_q60;
        }
    } else {
        /* hold: no running sum is read */
    }
}

int mcq_traj_done(const mcq_traj_t *tr)
{
    return mc_traj_clock_done(&tr->clk, tr->kind);
}
