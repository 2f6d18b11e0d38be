/* SPDX-License-Identifier: MIT */
/*
 * mcq_rsmc.h - fixed-point twin of mc_rsmc: the robust mode (tracking
 * sliding surface, third-order ESO in the residual-angle form with the
 * estimated input gain, three-parameter estimation of inertia, viscous and
 * Coulomb friction on the observer residual, friction feed-forward toward
 * the target, J^-scheduled output low-pass, gain guard). Same algorithm and
 * the same order of operations as mc_rsmc.c (see mc_rsmc.h and
 * docs/robust_control.md for the why), in encoder counts like mcq_smc,
 * with c = cpr / (2 pi) counts/rad.
 *
 * The estimates are kept as ratios to the configured model: jr = J^/J_a,
 * cr = c^/c_a, fr = f^/f_a. The law
 *     u = m^ (a_cmd - d^) + c^ omega^ + f^ r,   r = w/(|w| + eps_c)
 * is evaluated without dividing by b^, because m^ per count = jr kj_a,
 * c^ per count = cr kv and f^ = fr kx:
 *     u = kj_a jr (a_cmd - d^) + cr kv omega^ + fr kx r
 * The observer model needs b^ = b_a/jr, a^ = cr a_a/jr:
 *     acc = (1/jr) (b_a (u - fr kx r) - cr a_a omega^) + d^
 * with one bounded-cost division (mcq_div_q30) for 1/jr when jr changes.
 *
 * Formats (quantity, unit, Q, storage):
 *   res       theta^ - theta_meas, counts Q32, int64 (saturating)
 *   omega^    counts/s Q16, int64
 *   d^, acc, a_cmd, acc_f   counts/s^2 Q16, int64
 *   u_net_f   u - c^ omega^ - f^ sigma low-passed, V Q32, int64 (saturating)
 *   e         theta_meas - theta* + res, counts Q32, int64 (|e| clamped
 *             to 2^30 counts); it enters as lambda e only, rounded to Q16
 *   s, w      counts/s Q16, int64
 *   jr        J^/J_a Q40, int64, kept in [1/50, 50] (2^40/50 .. 50 2^40)
 *   cr, fr    c^/c_a, f^/f_a Q40, int64, kept in [0.4, 1.9]
 *   1/jr      Q56, int64: a 30-bit mcq_div_q30 quotient of the normalised
 *             jr refined by one Newton step (relative error ~2^-55 at jr
 *             <= 1, 2^-51 at jr = 50), see mcq_rsmc_derive_inv
 *   lambda, K 1/s Q20, uint32
 *   l1 T      3 wo T, Q30; l2 T = 3 wo^2 T, 1/s Q20; l3 T = wo^3 T, 1/s^2 Q12
 *   kj_a      J_a n/(k c), V per count/s^2, Q48, int64 (times jr: Q48)
 *   kv        v n/(k c), V per count/s, Q48, int64 (times cr: Q48)
 *   kx        xi/k, V Q24, int32 (<= 100 V; times fr: V Q24 int64)
 *   b_a       k c/(J_a n), counts/s^2 per V, Q32, int64
 *   a_a       v/J_a, 1/s Q32, int64 (times cr: Q32)
 *   eps_c     counts/s Q16: max(rob_fric_eps, lambda x 1.5 counts)
 *   adapt threshold   counts/s Q16
 *   estimator r = m^ d^, q = [m^ acc_f, c^ omega*, f^ sgn omega*]: V Q32,
 *             clamped to +/-256 V; q^2 and u0^2: V^2 Q32; 2 u0: V Q32
 *   g, gf     rate T/(2 u0) and 0.3 of it, per V, Q40
 *   step      hn g r, Q40 (hn = 2 u0 q/(base + q^2) in [-1, 1], Q30 by
 *             mcq_div_q30), clamped to +/-(max T)
 *   r, filter alpha   Q30 (mcq_div_q30; alpha = T/(T + tau))
 *   tau       us Q16; J^/J_ref Q40
 *   u terms, u_filt   V Q32, int64 (u_filt clamped to the limit; it also
 *             drives the observer); the output u and the guard level V Q24
 *   guard score   Q30, leak round(0.98 2^30), trip 1.5 2^30
 * Step (scaling, rounding, overflow): every product is an exactly rounded
 * mcq_mul_s64_s32_rshift / mcq_mul_s64_s64_rshift (half away from zero,
 * saturating at 2^63); sums of int64 terms are saturating; the three
 * voltage terms are clamped to +/-2^58 in Q32 (6.7e7 V) before they are added, so
 * u cannot wrap, and u_filt is clamped to the limit every tick. Where the
 * float path would produce a non-finite state the fixed path saturates
 * instead; nothing resets.
 * Budget against a double evaluation of the same inputs: the per-tick
 * rounding of every term is below 1e-5 V (0.03 DAC LSB); the states
 * (omega^, d^, the ratios) accumulate rounding of 2^-16 counts/s(^2) and,
 * per estimator step, mcq_div_q30's 2^-29 relative error plus 2^-41:
 * measured 1.4e-6 relative over 3 s (test_mcq_rsmc), far below the float
 * path's (float32 theta, 24-bit ratios).
 * Cost: the quantities that depend on one ratio only (1/jr, kj_a jr and
 * the filter's alpha; kv cr and a_a cr; f^ and its square) are kept in the
 * instance and formed when their ratio changed, the same integers as
 * forming them every tick. mcq_div_q30 per tick: r always; while moving
 * one estimate's normalisation (the three estimates step in turn, one per
 * tick, with 3x gain), and after a J^ step 1/jr (at the end of that tick)
 * and alpha (at the top of the next). No division helper. The load-mode
 * damping forms only the products that are not exactly 0: at rest (gain
 * 0) and while J^/J_ref <= 2 (ramp 0) neither the gain nor gain x torque,
 * and the offset's step only when its rate is not 0; bit-identical to
 * forming them all.
 */
#ifndef MCQ_RSMC_H
#define MCQ_RSMC_H

#include <stdbool.h>
#include <stdint.h>
#include "mcq_config.h"
#include "mcq_smc.h"

typedef struct {
    /* Fixed after init. */
    uint32_t lambda_q20;
    uint32_t k_q20;
    int32_t l1t_q30;
    int32_t l2t_q20;
    int32_t l3t_q12;
    int32_t l1r_q30;        /* the same at a settled rest (0.6 wo) */
    int32_t l2r_q20;
    int32_t l3r_q12;
    int64_t kj_q48;
    int64_t kv_q48;
    int32_t kx_q24;
    int64_t b_q32;
    int64_t a_q32;
    int64_t eps_q16;
    int64_t eps_rest_q16;   /* eps at rest (mc_rsmc_eps_rest_milli) */
    int64_t adapt_min_q16;
    int64_t g_q40;          /* rate T/(2 u0), per V */
    int64_t gf_q40;         /* 0.3 g: the friction ratios' gain */
    int64_t step_max_q40;   /* max T */
    int64_t u02_q32;        /* u0^2, V^2 */
    int64_t two_u0_q32;     /* 2 u0, V */
    int64_t jr_min_q40;
    int64_t jr_max_q40;
    int64_t jr0_q40;
    int64_t ja_over_jref_q32;
    int32_t tau_per_j_us;
    int64_t tau_max_q16;
    int32_t u_limit_q24;
    int32_t guard_q24;
    /* State. */
    int64_t res_q32;
    int32_t theta_prev_counts;
    int64_t omega_q16;
    int64_t d_q16;
    int64_t jr_q40;
    int64_t cr_q40;         /* c^/c_a */
    int64_t fr_q40;         /* f^/f_a */
    int64_t acc_f_q16;      /* observed acceleration, low-passed, counts/s^2 Q16 */
    int64_t u_net_f_q32;    /* u - c^ omega^ - f^ sigma, low-passed, V Q32 (saturating) */
    bool j_low;             /* J^ < J_ref (derived with alpha): the inertia step may use u_net_f */
    uint32_t est_phase;     /* which estimate steps this tick: 0 J, 1 c, 2 f */
    int64_t u_filt_q32;
    int64_t u_hold_q32;     /* standstill integral, V Q32, |.| <= 1.5 f^ */
    int32_t u_prev_q24;
    int64_t guard_score_q30;
    uint32_t guard_trips;
    uint32_t rest_ticks;    /* ticks with the reference at rest, saturating at 100 */
    /* Load-mode damping (mcq_rsmc.c, mcq_rsmc_damp; mc_rsmc.c's): fixed
     * after init ... */
    int64_t kjm_q48;        /* the actuator's own inertia J_ref n/k, V per count/s^2, Q48 */
    int64_t damp_g_q16;     /* the yield gain, counts/s per V, Q16 */
    int64_t damp_max_q32;   /* the offset's bound, counts Q32 */
    int64_t damp_wfull_q8;  /* the peak reference speed of a whole gain, counts/s Q8 */
    int64_t damp_winv_q56;  /* 2^56 / damp_wfull_q8 */
    int64_t damp_jlo_q40;   /* J^/J_ref where the gain ramp starts: 2, 0 with a compliant gear */
    /* ... and state, kept here (not in the step's frame: the Cortex-M0
     * tick stack has no margin). */
    int64_t damp_num_q32;   /* this tick's observer drive u - c^ w^ - f^ sig, V Q32 */
    int64_t damp_tau_q32;   /* unexpected gear torque, low-passed, V Q32 */
    int64_t damp_pos_q32;   /* the motor reference's offset, counts Q32 */
    int64_t damp_vel_q16;   /* its rate, counts/s Q16 */
    int64_t damp_wpk_q8;    /* the peak reference speed of this move, counts/s Q8 */
    int64_t damp_jpk_q40;   /* the peak J^/J_ref of this move, Q40 */
    int64_t damp_acc_q16;   /* the last step's predicted acceleration, counts/s^2 Q16 */
    int32_t damp_wref_q8;   /* the last step's reference speed, counts/s Q8 */
    int32_t damp_aref_q4;   /* the last step's reference acceleration, counts/s^2 Q4 */
    bool damp_due;          /* the damping of the last step is still to run */
    bool primed;
    /* Derived from one ratio each, formed only when that ratio changed
     * (mcq_rsmc_derive_inv/_j/_c/_f in mcq_rsmc.c): the same integers as
     * forming them every tick. *_done_q40 is the ratio they belong to;
     * jr_done and cr_done are 0 (no ratio is 0) after reset. */
    int64_t jr_inv_done_q40; /* 1/jr: formed at the end of the step that
                              * changed jr, and by reset */
    int64_t inv_jr_q56;     /* 1/jr, Q56 (in [1/50, 50]) */
    int64_t jr_done_q40;
    uint32_t alpha_q30;     /* output filter T/(T + tau(J^)) */
    int64_t kjj_q48;        /* kj_a jr */
    int64_t jn_q40;         /* J^/J_ref = jr J_a/J_ref, Q40 (the filter's and the damping's) */
    int64_t cr_done_q40;
    int64_t kvc_q48;        /* kv cr */
    int64_t ac_q32;         /* a_a cr */
    int64_t fr_done_q40;    /* formed at the end of the step that changed fr */
    int64_t kxf_q24;        /* fr kx, V Q24 */
    int64_t sq_f_q32;       /* (fr kx)^2 clamped, V^2 Q32: the estimator's q3^2 */
    /* Compliant-gear feed-forward (mcq_rsmc.c, mcq_rsmc_ff; mc_rsmc.c's
     * mc_rsmc_ff): fixed after init ... */
    int64_t ff_g_q16;       /* the gear's windup n k c/K, counts per V, Q16; 0: rigid, off */
    /* ... and state. */
    int64_t ff_pos_q32;     /* the motor reference's lead over theta*, counts Q32 */
    int64_t ff_lo_q40;      /* the payload ratio's origin max(2, 0.7 J^/J_ref at the move's start), Q40 */
} mcq_rsmc_t;

/* Derive the gains in integers (mcq_muldiv_u64, configuration time only).
 * MC_ERR_RANGE if cfg is invalid or a derived gain does not fit its
 * format (b_a above 2^30 counts/s^2 per V, kj_a or kv above 2^62 in Q48,
 * xi/k above 100 V, g above 2^62 in Q40, J_a/J_ref above 2^30); c is
 * untouched then. */
mc_status_t mcq_rsmc_init(mcq_rsmc_t *c, const mcq_config_t *cfg);
/* Forget the state (observer, J^ back to J^(0), filter, guard). */
void mcq_rsmc_reset(mcq_rsmc_t *c);
/* One step: uses theta_meas_counts and the reference (theta*, omega*,
 * alpha*); omega_est is not used. Output clamped to the limit, V Q24;
 * s in counts/s Q16. Cannot fail. */
mcq_ctrl_out_t mcq_rsmc_step(mcq_rsmc_t *c, const mcq_ctrl_in_t *in);

#endif /* MCQ_RSMC_H */
