/* SPDX-License-Identifier: MIT */
/*
 * mc_rsmc.h - "robust" mode: tracking sliding-mode control on the model of
 * eq. (2), a disturbance observer, and an on-line estimate of the model's
 * three parameters (inertia, viscous and Coulomb friction) that keeps
 * friction error out of the inertia estimate. docs/robust_control.md has
 * the derivation, the ideas taken from the literature, and the figures.
 *
 * Model, in volts: m theta'' + c theta' + f sgn(theta') = u, with
 * m = J n/k, c = v n/k, f = xi/k (k is not separable from the others, so
 * its +/-20 % lands in all three). The estimates are ratios to the
 * configured model: m^ = jr m_a, c^ = cr c_a, f^ = fr f_a.
 *
 * 1. Tracking surface and equivalent control. e = theta^ - theta*,
 *        s = e' + lambda e,   a_cmd = theta*'' - lambda e' - K s
 *        u = m^ (a_cmd - d^) + c^ omega^ + f^ w/(|w| + eps),
 *    w = omega* - lambda e (the direction the surface wants; toward the
 *    target at standstill, so a shaft stuck a few counts off breaks away).
 *    On the model s' = -K s: a continuous reaching law, no switching term.
 * 2. Extended state observer of [theta, omega, d] from the encoder, all
 *    poles at -wo, input gain 1/m^ (Gao's ADRC with the estimated gain):
 *    d^ is the lumped acceleration the model does not explain.
 * 3. Estimation (composite of Slotine-Li's parameter adaptation and the
 *    observer's prediction error): the observer residual in volts,
 *    r = m^ d^, is linear in the parameter errors,
 *        r = (m^-m) theta'' + (c^-c) theta' + (f^-f) sgn(theta').
 *    Each ratio follows a normalised gradient on the voltage its term
 *    contributes, q = [m^ a_f, c^ omega*, f^ sgn(omega*)]:
 *        x_i <- x_i (1 - clamp(g_i T r q_i/(base_i + q_i^2), +-max T))
 *    with projection onto physical bounds (jr in [1/50, 50], cr and fr in
 *    [0.4, 1.9]). a_f is the observer's own acceleration estimate,
 *    low-passed at 51 rad/s: with it the inertia estimate also learns
 *    from a sluggish or oscillating loop (the reference acceleration of
 *    a slow move is too small to, and a lagging loop does not follow it).
 *    The friction terms use the noise-free reference (desired
 *    compensation, Sadegh-Horowitz). Friction adapts at 0.3 of the
 *    inertia rate and the friction steps are normalised by all three
 *    regressors, the inertia step by its own plus 0.1 of the friction
 *    ones: early in a move the three regressors are all of one sign, and
 *    this split keeps a friction error from driving J^ far up and an
 *    inertia error from hiding in the friction. It runs only while the
 *    shaft moves with the reference (excitation gate: at standstill d^
 *    holds static friction, which says nothing about the parameters).
 *    The three estimates step in turn, one per tick, with three times the
 *    gain and step limit: one normalisation per tick.
 * 4. Gain guard: a voltage that keeps reversing near full scale means too
 *    much loop gain (m^ above the real m); past a score J^ is halved.
 * 5. Heavy loads amplify encoder quantisation by m^: the output passes a
 *    first-order low-pass whose time constant grows with J^/J_ref.
 * 2b. Observer bandwidth: in motion it follows the encoder (0.9 wo at
 *    20,000 counts/rev or coarser, 1.4 wo at 90,000 or finer); after
 *    100 ms with the reference at rest 0.6 wo, and the friction direction
 *    smoothed twice as wide at rest (chatter, docs §2).
 * 6. At rest (reference below a count per second and per second squared):
 *    within one count e is taken as 0 (below the encoder's resolution);
 *    beyond it a bounded volts integral (|.| <= 1.5 f^, growing with
 *    |e| - 1 count up to 2 counts, restarted when e
 *    changes sign, kept out of the observer's input) pushes a shaft that
 *    friction holds a few counts off.
 * 7. Load-mode damping: a payload behind the gear's torsional compliance
 *    rings at 2-5 Hz under the loop, which (through the observer) holds
 *    the motor like a position source. The gear torque the model does not
 *    expect, tau = (u - c^ w^ - f^ sig - m_m a^) - (m^ - m_m) theta*'',
 *    moves the motor's reference by delta, delta' = -g tau - leak delta:
 *    the motor yields to the spring like a damper. Ramped in with J^
 *    and with the move's peak speed (a friction error also shows in tau
 *    and would make a small move lag); at rest delta returns to 0.
 *    With a compliant gear configured (rob_gear_k_nm_rad > 0, its
 *    catalogue stiffness) the J^ ramp starts at 0 instead of 2 J_ref:
 *    every payload then sits behind the spring, and J^ of a ringing load
 *    is too unreliable to gate on (docs/robust_control.md §8).
 * 8. Compliant-gear feed-forward (only with rob_gear_k_nm_rad > 0): while
 *    the reference decelerates the motor's reference leads theta* by the
 *    spring's windup, (n^2 J_L^/K) theta*'' (a flatness shift of the
 *    two-mass model: the load then follows theta* through the spring),
 *    J_L^ = 0.7 of the move's peak J^ less 2 J_ref (less 0.7 of J^ at the
 *    move's start if that is more: a J^ seeded high is not a payload the
 *    move has shown), low-passed, bounded.
 *    Deceleration only: J^ starts each move at the configured J_a and is
 *    best by mid-move; in the acceleration it lifted the ring (§8).
 * Everything is a fixed number of operations per tick.
 */
#ifndef MC_RSMC_H
#define MC_RSMC_H

#include <stdint.h>
#include "mc_config.h"
#include "mc_smc.h"

typedef struct {
    /* Fixed after init. */
    float lambda_rad_s;
    float k_rad_s;
    float l1_1_s;           /* observer gains 3 wo, 3 wo^2, wo^3 */
    float l2_1_s2;
    float l3_1_s3;
    float l1r_1_s;          /* the same at a settled rest (0.6 wo) */
    float l2r_1_s2;
    float l3r_1_s3;
    float m_a_v_s2_rad;     /* J_a n/k */
    float c_a_v_s_rad;      /* v n/k */
    float f_a_v;            /* xi/k */
    float adapt_rate_1_s;
    float adapt_u0_v;
    float adapt_max_1_s;
    float j0_ratio;
    float fric_eps_rad_s;
    float fric_eps_rest_rad_s; /* the same at rest, see mc_rsmc_eps_rest_milli */
    float ja_over_jref;     /* J_a/J_ref: J^/J_ref = jr J_a/J_ref */
    float tau_per_j_s;
    float tau_max_s;
    float u_limit_v;
    float count_rad;        /* one encoder count */
    /* State. */
    float res_rad;          /* theta^ - theta_meas of the previous tick */
    float theta_prev_rad;   /* previous measured angle */
    float omega_hat_rad_s;
    float d_hat_rad_s2;
    float jr;               /* m^/m_a = J^/J_a */
    float cr;               /* c^/c_a */
    float fr;               /* f^/f_a */
    float acc_f_rad_s2;     /* observed acceleration, low-passed */
    float u_net_f_v;        /* u - c^ omega^ - f^ sigma (the model's input to m^ acc), low-passed */
    uint32_t est_phase;     /* which estimate steps this tick: 0 J, 1 c, 2 f */
    float u_filt_v;
    float u_hold_v;         /* standstill integral (volts), see mc_rsmc.c */
    float u_prev_v;         /* last output beyond the guard level */
    float guard_score;
    uint32_t guard_trips;   /* times the gain guard halved J^ */
    uint32_t rest_ticks;    /* ticks with the reference at rest, saturating */
    /* Load-mode damping (mc_rsmc.c, mc_rsmc_damp): fixed after init ... */
    float m_m_v_s2_rad;     /* the actuator's own inertia J_ref n/k */
    float damp_j_lo;        /* J^/J_ref where the gain ramp starts: 2, 0 with a compliant gear */
    /* ... and state. */
    float damp_tau_v;       /* unexpected gear torque, low-passed */
    float damp_wpk_rad_s;   /* the peak reference speed of this move */
    float damp_jpk;         /* the peak J^/J_ref of this move */
    float damp_pos_rad;     /* the motor reference's offset delta */
    float damp_vel_rad_s;   /* its rate */
    /* Compliant-gear feed-forward (mc_rsmc.c, mc_rsmc_ff): fixed after init ... */
    float ff_rad_per_v;     /* the gear's windup n k/K, rad per V of payload torque; 0: rigid, off */
    /* ... and state. */
    float ff_pos_rad;       /* the motor reference's lead over theta* */
    float ff_j_lo;          /* J^/J_ref the lead's payload is counted from: max(2, 0.7 J^ at the move's start) */
    int primed;
} mc_rsmc_t;

/* Observer bandwidth in motion: the configured wo times
 * mc_rsmc_wo_scale_milli(cpr)/1000, at most 500 rad/s (wo T <= 0.5). The
 * scale is 0.9 up to 20,000 counts/rev, 1.4 from 90,000, linear between:
 * encoder noise in radians, amplified by m^ wo^2 into u, shrinks with
 * the count, so a finer encoder affords a faster observer. Integer, so
 * both arithmetics derive the same bandwidth. */
#define MC_RSMC_WO_MAX_RAD_S 500.0f
static inline uint32_t mc_rsmc_wo_scale_milli(uint32_t cpr)
{
    const uint32_t lo = 20000u;
    const uint32_t hi = 90000u;
    const uint32_t x = (cpr < lo) ? lo : ((cpr > hi) ? hi : cpr);
    return 900u + (((x - lo) * 500u) / (hi - lo));
}

/* Friction-direction smoothing at rest, per mille of eps: 2000 (twice as
 * wide) up to 20,000 counts/rev, 1000 at 90,000, linear between, and
 * back up to 2000 at 360,000 counts/rev and finer. On a coarse encoder a
 * count of noise flipping f^ is a large share of the chatter; at 90,000
 * the chatter is small anyway and the narrower smoothing pushes a shaft
 * stuck a few counts off harder. Finer, eps (1.5 counts of lambda e) is so
 * narrow in radians that an f^ above the real friction is a relay the
 * loop's linear terms cannot hold: shafts hunted +-20-40 counts at rest
 * (f^ 1.3-3 x the real friction, 360,000 counts/rev); twice as wide stops
 * that, and the standstill integral pushes a shaft stuck a few counts off. */
static inline uint32_t mc_rsmc_eps_rest_milli(uint32_t cpr)
{
    const uint32_t fine = (cpr < 90000u) ? 90000u : ((cpr > 360000u) ? 360000u : cpr);
    return (2000u - ((mc_rsmc_wo_scale_milli(cpr) - 900u) * 2u)) +
           ((fine - 90000u) / 270u);
}

mc_status_t mc_rsmc_init(mc_rsmc_t *c, const mc_config_t *cfg);
/* Forget the state (observer, estimates back to J^(0) and the model's
 * friction, filter, guard); the next step re-primes the observer. */
void mc_rsmc_reset(mc_rsmc_t *c);
/* One step. Uses in->theta_meas_rad and the reference; omega_est_rad_s is
 * not used (the observer estimates velocity). The output is already
 * clamped to u_limit. Cannot fail. */
mc_ctrl_out_t mc_rsmc_step(mc_rsmc_t *c, const mc_ctrl_in_t *in);

#endif /* MC_RSMC_H */
