/* SPDX-License-Identifier: MIT */
/*
 * mcq_traj.h - fixed-point twin of mc_traj (same three kinds, same
 * formulas; see mc_traj.h), in encoder counts.
 *
 * Formats:
 *   theta*     counts in Q16, int64: multi-turn (|theta0| < 2^31 counts
 *              plus |A| < 2^27 counts) at 1/65536 count (1.1e-9 rad at
 *              90,000 counts/rev), so lambda * (theta* rounding) stays four
 *              orders below gamma.
 *   omega*     counts/s in Q8, int32 (the format of mcq_vel).
 *   x = t/D    Q32: round(tick * round(2^60/N) / 2^28), N = D in ticks,
 *              the product kept as an exact running sum; no division and
 *              no product in the tick (error < 2^-33 + N 2^-61).
 *   phase      turns in Q32 (uint32, wraps): round(k * round(2^60/N) / 2^28)
 *              with k = tick mod N kept as a wrapping counter (and k inv_n
 *              as a running sum reset with it).
 * MOVE:  second half mirrored (p(x) = 1 - p(1-x), as mc_traj); p, p', p''
 *        in factored form on 32-bit mantissas (w = x(1-x); p = x^3 (10 -
 *        9x - 6w), p' = 30 w^2, p'' = 60 w (1-2x)), one 32x32->64 product
 *        per factor, p and p' rounded to Q30: |p error| <= 0.5 LSB + 0.5
 *        LSB (factors) + p' * (x rounding 2^-33) < 1.5 LSB of Q30
 *        (measured 0.89 LSB over N = 1000 .. 3.6e6 ticks);
 *        theta* = theta0 + A p, omega* = (A/D) p'.
 * SINE:  theta* = theta0 + (A/2)(1 - cos), omega* = (A/2)(2 pi/D) sin, with
 *        mcq_sin_q30 (<= 8 LSB of Q30, 7.5e-9).
 * alpha* (used by the PID's feed-forward only): MOVE (A/D^2) p'' with p''
 *        in Q28 (mirrored: p''(x) = -p''(1-x)), SINE (A/2)(2 pi/D)^2 cos;
 *        counts/s^2 in Q4 (int32), saturated at +/-1.3e8 counts/s^2, where
 *        the feed-forward alone is far beyond the 10 V limit.
 * The output products are the exactly rounded mcq_mul_s64_s32_rshift; the gains
 * A (Q16 counts), A/D and pi A/D (Q16 counts/s) are derived once, in
 * integers, and rejected (MC_ERR_RANGE) if the peak omega* would not fit
 * omega's format or theta* could leave int64 Q16 with margin.
 */
#ifndef MCQ_TRAJ_H
#define MCQ_TRAJ_H

#include <stdbool.h>
#include <stdint.h>
#include "mc_traj_clock.h"
#include "mcq_config.h"

typedef struct {
    int64_t theta_q16;      /* counts, Q16 */
    int32_t omega_q8;       /* counts/s, Q8 */
    int32_t alpha_q4;       /* counts/s^2, Q4, saturated (PID feed-forward only) */
} mcq_ref_t;

typedef struct {
    mc_traj_kind_t kind;
    int64_t theta0_q16;
    int64_t amp_q16;        /* A in counts, Q16 */
    int64_t half_amp_q16;   /* A/2 */
    int64_t vel_gain_q16;   /* MOVE: A/D; SINE: (A/2)(2 pi / D); counts/s Q16 */
    int64_t acc_gain_q16;   /* MOVE: A/D^2; SINE: (A/2)(2 pi / D)^2; counts/s^2 Q16 */
    uint64_t inv_n_q60;     /* round(2^60 / N) */
    mc_traj_clock_t clk;    /* tick and tick mod N, shared with mc_traj */
    uint64_t x_acc_q60;     /* clk.tick inv_n while tick < N (running sum) */
    uint64_t ph_acc_q60;    /* clk.phase_tick inv_n (running sum) */
} mcq_traj_t;

/* Counts Q16 of an angle in micro-radians at cpr counts/rev:
 * round(urad 1e-6 cpr 2^16 / (2 pi)). MC_ERR_RANGE beyond 2^47. */
mc_status_t mcq_traj_urad_to_q16(int64_t urad, uint32_t cpr, int64_t *out_q16);

/* Configure from cfg (kind, amplitude, duration) starting at theta0. */
mc_status_t mcq_traj_init(mcq_traj_t *tr, const mcq_config_t *cfg, int32_t theta0_counts);
/* New segment: amplitude in urad, duration in ms (ranges of mcq_config_t). */
mc_status_t mcq_traj_start(mcq_traj_t *tr, mc_traj_kind_t kind, int32_t theta0_counts,
                           int32_t amplitude_urad, uint32_t duration_ms, uint32_t cpr);
/* The same with the start and amplitude as Q16 counts (a move command
 * from where the reference stands: |theta0|, |amp| < 2^47). */
mc_status_t mcq_traj_start_q16(mcq_traj_t *tr, mc_traj_kind_t kind, int64_t theta0_q16,
                               int64_t amp_q16, uint32_t duration_ms);
void mcq_traj_reset(mcq_traj_t *tr);
/* Reference at the current tick, then advance one tick. Cannot fail. */
mcq_ref_t mcq_traj_step(mcq_traj_t *tr);
/* Reference at the current tick, without advancing. Cannot fail. */
mcq_ref_t mcq_traj_ref(const mcq_traj_t *tr);
/* The same, with alpha* formed only if with_alpha (else alpha_q4 = 0):
 * theta* and omega* are bit-identical to mcq_traj_ref's. For the
 * controllers that do not read alpha* (the paper's law), it saves p'' and
 * its 64x32 product on every tick of a move or sine. Cannot fail. */
mcq_ref_t mcq_traj_ref_sel(const mcq_traj_t *tr, bool with_alpha);
/* One tick on: the clock and the running sums of x and the phase (call
 * this, never mc_traj_clock_advance on tr->clk alone). Cannot fail. */
void mcq_traj_advance(mcq_traj_t *tr);
int mcq_traj_done(const mcq_traj_t *tr);

#endif /* MCQ_TRAJ_H */
