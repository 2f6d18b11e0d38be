/* SPDX-License-Identifier: MIT */
/* mc_rsmc.c - "robust" mode: tracking sliding-mode control on the model of eq. (2), a disturbance
 * observer, and an on-line estimate of the model's three parameters (inertia, viscous and Coulomb
 * friction) that keeps friction error out of the inertia estimate; contract in mc_rsmc.h. */
#include "mc_rsmc.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* Below this estimated speed the shaft counts as stuck: no estimation. */
#define MC_RSMC_ADAPT_MIN_RAD_S 0.02f
/* Projection bounds of the estimates (ratios to the configured model). The
 * friction ratios' bounds are the design range's: v, xi +/-50 % over k
 * +/-20 % give 0.42-1.875 (was 0.3-3.3: early in a heavy load's move f^
 * took the inertia's share of the residual up to 3.1, docs §7). */
#define MC_RSMC_JR_MIN 0.02f
#define MC_RSMC_JR_MAX 50.0f
#define MC_RSMC_FR_MIN 0.4f
#define MC_RSMC_FR_MAX 1.9f
/* Estimator shape (see mc_rsmc.h): the friction ratios adapt at this
 * fraction of the inertia rate; the inertia step is normalised by its own
 * regressor plus this fraction of the friction regressors; the observed
 * acceleration regressor is low-passed with this per-tick weight
 * (0.05: a 51 rad/s pole), which keeps the observer's noise out of it. */
#define MC_RSMC_FRIC_RATE 0.3f
#define MC_RSMC_JNORM_FRIC 0.1f
#define MC_RSMC_ACC_ALPHA 0.05f
/* Inertia step (see there): the plant's inertial voltage u_net_f replaces
 * the model's q1 beyond NDEAD q1 plus f^/32 (a shift in mcq_rsmc.c), by
 * its excess over (NDEAD - 1) q1 + f^/32, continuous at the edge. */
#define MC_RSMC_JPLANT_NDEAD 3.0f
#define MC_RSMC_JPLANT_FDEAD 0.03125f
/* Friction-direction smoothing in encoder counts of lambda e. */
#define MC_RSMC_EPS_COUNTS 1.5f
/* Gain guard (see mc_rsmc.h): reversals beyond 15 % of the limit, score
 * leak per tick, and the score that halves J^: two reversals beyond 1.5 V
 * within ~35 ms. */
#define MC_RSMC_GUARD_LEVEL 0.15f
#define MC_RSMC_GUARD_LEAK 0.98f
#define MC_RSMC_GUARD_TRIP 1.5f
/* Standstill integral (reference at rest, |e| beyond one count): a push
 * toward the target of HOLD_RATE f^ per second times (|e| - 1 count),
 * at most 1 (noise that just crosses the count adds little; at f^/2 as
 * the cap it had not mattered), clamped to HOLD_MAX f^, restarted from
 * zero when e changes sign and leaking within a count.
 * It is kept out of the observer's input, so while the shaft moves the
 * observer takes it as a disturbance and cancels it: it only acts on a
 * shaft that friction holds a few counts off (light loads on a fine
 * encoder, where m^'s share of the observer's integral effect is tiny).
 * The cap is 1.5 f^ so the push, f^ (sig + cap), still breaks away when
 * f^ is below the real friction: at f^/2 a shaft 3-4 counts off stayed
 * there for seconds with f^ = 0.77-0.87 f (sig ~0.6 at 90,000-360,000
 * counts/rev), beside a leftover observer d^ pushing the other way. */
#define MC_RSMC_HOLD_RATE 5.0f
#define MC_RSMC_HOLD_MAX 1.5f
#define MC_RSMC_HOLD_LEAK 0.99f
/* Observer bandwidth scheduling (see mc_rsmc.h, docs/robust_control.md
 * §2): after REST_TICKS with the reference at rest the observer runs at
 * WO_REST of the configured bandwidth and the friction direction's
 * smoothing at mc_rsmc_eps_rest_milli/1000 times its floor. */
#define MC_RSMC_WO_REST 0.6f
#define MC_RSMC_REST_TICKS 100u
/* Load-mode damping (mc_rsmc_damp): the motor's admittance to the
 * unexpected gear torque (rad/s per V), the offset's leak in motion and at
 * rest (1/s), the torque estimate's low-pass weight per tick (0.1: a
 * 105 rad/s pole), the inertia band over which the gain ramps in, from
 * J^ = 2 J_ref (a payload of one J_ref: with the catalogue stiffness its
 * mode is at ~44 rad/s, at the loop's 40 rad/s poles) to 4 J_ref
 * (~25 rad/s; with a compliant gear configured from 0 to 2 J_ref:
 * MC_RSMC_DAMP_J_LO_COMPLIANT), and the move's peak reference speed at
 * which it is whole.
 * Measured (docs/robust_control.md §8): a ramp from 1.2 J_ref settles more
 * realistic-plant runs (90 % instead of 86 %) but a friction error then
 * lifts J^ past it on light loads and small moves lag; without the speed
 * ramp 0.05 rad moves at 20 J lag (the friction error is the same for any
 * move, the load mode's excitation scales with the move). The offset is
 * bounded (a safety net: the gear's windup at full torque is ~0.2 rad). */
#define MC_RSMC_DAMP_GAIN 0.1f
#define MC_RSMC_DAMP_LEAK 3.0f
#define MC_RSMC_DAMP_LEAK_REST 30.0f
#define MC_RSMC_DAMP_ALPHA 0.1f
#define MC_RSMC_DAMP_J_LO 2.0f
#define MC_RSMC_DAMP_J_LO_COMPLIANT 0.0f
#define MC_RSMC_DAMP_J_SPAN 2.0f
#define MC_RSMC_DAMP_W_FULL_RAD_S 1.0f
#define MC_RSMC_DAMP_MAX_RAD 0.1f
/* The inertia the ramp sees is at least this share of the move's peak J^:
 * on a compliant heavy load J^ climbs early in a move, then the ringing
 * load's voltage reversals trip the gain guard and the mode no longer
 * correlates with the motor's acceleration, so J^ falls to a fraction of
 * the real inertia (Monte Carlo, realistic plant: 412 of 1,030 heavy runs
 * tripped the guard, 26 on the ideal plant) and the damping let go exactly
 * where it was needed. 0.7 stays below one halving, so a light plant's
 * breakaway burst (J^ briefly above 2 J_ref, then halved) does not hold it
 * on; 0.8 lost a range-grid run at 16,384 counts/rev (docs §8). */
#define MC_RSMC_DAMP_J_PEAK 0.7f
/* Compliant-gear feed-forward (mc_rsmc_ff): the payload behind the gear is
 * taken as MC_RSMC_DAMP_J_PEAK (0.7) of the move's peak J^ (damp_jpk) less
 * FF_J_LO J_ref (J^ overshoots the real inertia on some moves: with the
 * whole peak light plants that J^ overshot past 2 J_ref lagged, band 3's
 * E% p99 1.18 -> 1.65, above PID's); the lead's low-pass weight per tick
 * (0.1: a 105 rad/s pole, so a guard halving of J^ does not step the
 * reference); its bound is the damping's, 0.1 rad. Measured
 * (docs/robust_control.md §8): in the acceleration too (J^ not yet known
 * there) 14-35 runs in 2,000 fewer settled than in the deceleration only. */
#define MC_RSMC_FF_J_LO 2.0f
#define MC_RSMC_FF_ALPHA 0.1f

mc_status_t mc_rsmc_init(mc_rsmc_t *c, const mc_config_t *cfg)
{
    if (c == NULL) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mc_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    /* In motion the observer bandwidth follows the encoder: the noise a
     * count makes in radians, hence in u through m^ wo^2, shrinks as the
     * encoder gets finer (mc_rsmc_wo_scale_milli). */
    const float wo_cfg = cfg->rob_wo_rad_s;
    const float wo_m = (wo_cfg * (float)mc_rsmc_wo_scale_milli(cfg->enc_counts_per_rev)) / 1000.0f;
    const float wo = (wo_m < MC_RSMC_WO_MAX_RAD_S) ? wo_m : MC_RSMC_WO_MAX_RAD_S;
    const float wr = MC_RSMC_WO_REST * wo_cfg;
    c->lambda_rad_s = cfg->rob_lambda_rad_s;
    c->k_rad_s = cfg->rob_k_rad_s;
    c->l1_1_s = 3.0f * wo;
    c->l2_1_s2 = 3.0f * wo * wo;
    c->l3_1_s3 = wo * wo * wo;
    c->l1r_1_s = 3.0f * wr;
    c->l2r_1_s2 = 3.0f * wr * wr;
    c->l3r_1_s3 = wr * wr * wr;
    c->m_a_v_s2_rad = (cfg->design_j_kg_m2 * cfg->gear_ratio) / cfg->k_nm_per_v;
    c->c_a_v_s_rad = (cfg->v_nm_s * cfg->gear_ratio) / cfg->k_nm_per_v;
    c->f_a_v = cfg->xi_nm / cfg->k_nm_per_v;
    c->adapt_rate_1_s = cfg->rob_adapt_rate_1_s;
    c->adapt_u0_v = cfg->rob_adapt_u0_v;
    c->adapt_max_1_s = cfg->rob_adapt_max_1_s;
    c->j0_ratio = cfg->rob_j0_ratio;
    /* The friction direction w/(|w| + eps) must not flip on a count of
     * quantisation at standstill (lambda e of a count), yet must push a
     * shaft stuck two counts off: eps is at least lambda x 1.5 counts. */
    const float lambda_count_rad_s = (MC_RSMC_EPS_COUNTS * cfg->rob_lambda_rad_s * 6.2831853f) /
                                     (float)cfg->enc_counts_per_rev;
    c->fric_eps_rad_s = (cfg->rob_fric_eps_rad_s > lambda_count_rad_s) ? cfg->rob_fric_eps_rad_s
                                                                        : lambda_count_rad_s;
    c->fric_eps_rest_rad_s =
        (c->fric_eps_rad_s * (float)mc_rsmc_eps_rest_milli(cfg->enc_counts_per_rev)) / 1000.0f;
    c->ja_over_jref = cfg->design_j_kg_m2 / cfg->rob_j_ref_kg_m2;
    c->tau_per_j_s = cfg->rob_tau_per_j_s;
    c->tau_max_s = cfg->rob_tau_max_s;
    c->u_limit_v = cfg->u_limit_v;
    c->count_rad = 6.2831853f / (float)cfg->enc_counts_per_rev;
    c->m_m_v_s2_rad = (cfg->rob_j_ref_kg_m2 * cfg->gear_ratio) / cfg->k_nm_per_v;
    /* A gear configured compliant (its catalogue stiffness) damps from any
     * payload (mc_rsmc.h 7.); rigid (0, the default): from 2 J_ref. */
    c->damp_j_lo =
        (cfg->rob_gear_k_nm_rad > 0.0f) ? MC_RSMC_DAMP_J_LO_COMPLIANT : MC_RSMC_DAMP_J_LO;
    /* The spring's windup per volt of payload torque m_L theta*'' (m_L =
     * J_L n/k): n^2 J_L theta*''/K = (n k/K) m_L theta*''. 0 (rigid): off. */
    c->ff_rad_per_v = (cfg->rob_gear_k_nm_rad > 0.0f)
                          ? ((cfg->gear_ratio * cfg->k_nm_per_v) / cfg->rob_gear_k_nm_rad)
                          : 0.0f;
    mc_rsmc_reset(c);
    return MC_OK;
}

/* Where the feed-forward's payload ratio starts for a move that starts
 * at J^/J_ref = j (mc_rsmc_ff). */
static float ff_lo(float j)
{
    const float h = MC_RSMC_DAMP_J_PEAK * j;
    return (h > MC_RSMC_FF_J_LO) ? h : MC_RSMC_FF_J_LO;
}

void mc_rsmc_reset(mc_rsmc_t *c)
{
    c->res_rad = 0.0f;
    c->theta_prev_rad = 0.0f;
    c->omega_hat_rad_s = 0.0f;
    c->d_hat_rad_s2 = 0.0f;
    c->jr = c->j0_ratio;
    c->cr = 1.0f;
    c->fr = 1.0f;
    c->acc_f_rad_s2 = 0.0f;
    c->u_net_f_v = 0.0f;
    c->est_phase = 0u;
    c->u_filt_v = 0.0f;
    c->u_hold_v = 0.0f;
    c->u_prev_v = 0.0f;
    c->guard_score = 0.0f;
    c->guard_trips = 0u;
    c->rest_ticks = 0u;
    c->damp_tau_v = 0.0f;
    c->damp_pos_rad = 0.0f;
    c->damp_vel_rad_s = 0.0f;
    c->damp_wpk_rad_s = 0.0f;
    c->damp_jpk = 0.0f;
    c->ff_pos_rad = 0.0f;
    c->ff_j_lo = ff_lo(c->j0_ratio * c->ja_over_jref);
    c->primed = 0;
}

static float clampf(float x, float lo, float hi)
{
    return (x < lo) ? lo : ((x > hi) ? hi : x);
}

/* One normalised-gradient step of a ratio x whose term contributes q volts
 * to the observer residual r (volts): x (1 - clamp(gT r q/(base + q^2))),
 * base >= u0^2 (V^2), then projected onto [lo, hi]. */
static float adapt_ratio(float x, float g_t, float r, float q, float base, float lim, float lo,
                         float hi)
{
    const float step = clampf((g_t * r * q) / (base + (q * q)), -lim, lim);
    return clampf(x * (1.0f - step), lo, hi);
}

/* Load-mode damping. A heavy payload behind the gear's torsional
 * compliance rings at sqrt(K/J_L), 2-5 Hz, below the loop's poles; the
 * observer cancels the spring torque as a disturbance, so the motor holds
 * like a position source and the load keeps only the gear's hysteresis as
 * damping (docs/robust_control.md §8). The gear torque the model does not
 * expect is the voltage the motor spends beyond its own inertia and
 * friction, num_v - m_m a^ (num_v = u - c^ w^ - f^ sig, the observer's
 * drive), minus what the rest of the inertia needs to follow the
 * reference rigidly, (m^ - m_m) theta*''. The reference's acceleration,
 * not the motor's: with the motor's the offset feeds back on itself
 * through the load's inertia and grows. It moves the motor's reference by
 * delta, delta' = -g tau - leak delta: the motor yields to the spring
 * like a damper (zeta ~ g K/(2 w_a) for a stiff position loop). The gain
 * ramps in with J^ (at least 0.7 of its peak in this move, see
 * MC_RSMC_DAMP_J_PEAK) and with the move's peak reference speed (below it a
 * friction error, which also shows in tau, would make the move lag more
 * than its small excitation of the load mode is worth). Only while the
 * reference moves: at rest friction holds the motor and the torque is not
 * observable; there the faster leak returns delta to 0. Used from the
 * next tick. */
static void mc_rsmc_damp(mc_rsmc_t *c, float num_v, float m_hat, float acc_rad_s2,
                         const mc_ctrl_in_t *in, bool rest)
{
    const float jn = c->jr * c->ja_over_jref;
    c->damp_jpk = rest ? jn : ((jn > c->damp_jpk) ? jn : c->damp_jpk);
    const float jh = MC_RSMC_DAMP_J_PEAK * c->damp_jpk;
    const float jx = (jh > jn) ? jh : jn;
    const float wa = fabsf(in->omega_ref_rad_s);
    c->damp_wpk_rad_s = rest ? 0.0f : ((wa > c->damp_wpk_rad_s) ? wa : c->damp_wpk_rad_s);
    const float ramp = clampf((jx - c->damp_j_lo) / MC_RSMC_DAMP_J_SPAN, 0.0f, 1.0f) *
                       clampf(c->damp_wpk_rad_s / MC_RSMC_DAMP_W_FULL_RAD_S, 0.0f, 1.0f);
    const float m_l = (m_hat > c->m_m_v_s2_rad) ? (m_hat - c->m_m_v_s2_rad) : 0.0f;
    const float tau =
        (num_v - (c->m_m_v_s2_rad * acc_rad_s2)) - (m_l * in->alpha_ref_rad_s2);
    c->damp_tau_v += MC_RSMC_DAMP_ALPHA * (tau - c->damp_tau_v);
    const float g = rest ? 0.0f : (ramp * MC_RSMC_DAMP_GAIN);
    const float leak = rest ? MC_RSMC_DAMP_LEAK_REST : MC_RSMC_DAMP_LEAK;
    c->damp_vel_rad_s = -(g * c->damp_tau_v) - (leak * c->damp_pos_rad);
    const float pos = c->damp_pos_rad + (MC_TICK_S * c->damp_vel_rad_s);
    if (fabsf(pos) > MC_RSMC_DAMP_MAX_RAD) {
        c->damp_vel_rad_s = 0.0f; /* held at the bound */
    } else {
        c->damp_pos_rad = pos;
    }
}

/* Compliant-gear feed-forward (a configured gear stiffness only). The
 * payload J_L behind the spring K lags a motor that follows theta*: it
 * follows theta* if the motor leads it by the windup n^2 J_L theta*''/K
 * (the two-mass model's flat output is the load). J_L^ is 0.7 of the
 * move's peak J^ (damp_jpk, of the last step) less 2 J_ref, or less 0.7
 * of J^ at the move's start if that is more (a J_a configured high seeds
 * J^ high: --vary design, realistic, delta = 10-20 lagged 1.2-2.75 % with
 * the seed counted as payload, 0.20-0.29 % without the lead), and the lead is
 * taken only while the reference decelerates: every move starts from the
 * configured J_a, so J^ is least known early in it (docs §8). Low-passed
 * (MC_RSMC_FF_ALPHA), at most the damping's bound, and 0 at rest, where
 * it decays by the same low-pass. Only the position is shifted (with its
 * rate and acceleration too: no better, docs §8). */
static void mc_rsmc_ff(mc_rsmc_t *c, const mc_ctrl_in_t *in, bool rest)
{
    if (rest) {
        c->ff_j_lo = ff_lo(c->jr * c->ja_over_jref); /* where the next move starts */
    }
    const float jl = (MC_RSMC_DAMP_J_PEAK * c->damp_jpk) - c->ff_j_lo;
    const bool dec = (in->alpha_ref_rad_s2 * in->omega_ref_rad_s) < 0.0f;
    const float m_l = (jl > 0.0f) ? (jl * c->m_m_v_s2_rad) : 0.0f;
    const float lead =
        (rest || !dec) ? 0.0f : (c->ff_rad_per_v * (m_l * in->alpha_ref_rad_s2));
    const float target = clampf(lead, -MC_RSMC_DAMP_MAX_RAD, MC_RSMC_DAMP_MAX_RAD);
    c->ff_pos_rad += MC_RSMC_FF_ALPHA * (target - c->ff_pos_rad);
}

mc_ctrl_out_t mc_rsmc_step(mc_rsmc_t *c, const mc_ctrl_in_t *in)
{
    const float t_s = MC_TICK_S;
    if (c->primed == 0) {
        c->res_rad = 0.0f;
        c->theta_prev_rad = in->theta_meas_rad;
        c->primed = 1;
    }
    /* Model of eq. (2) with the present estimates, in volts. */
    const float m_hat = c->m_a_v_s2_rad * c->jr;
    const float c_hat = c->c_a_v_s_rad * c->cr;
    const float f_hat = c->f_a_v * c->fr;

    /* Observer correction with the new measurement. The angle estimate is
     * kept as its residual to the measurement (res = theta^ - theta_meas):
     * a float32 angle near 1 rad has a 1.2e-7 rad ulp, too coarse for the
     * observer's per-tick increments; the residual is a few counts. */
    /* At rest: below a count per second and per second squared (the fixed
     * path's reference is quantised: an exact zero test would disagree with
     * it at the end of a move). At rest within one count the loop holds
     * (e taken as 0): the error is below the encoder's resolution, and the
     * observer's integral effect would otherwise creep on for seconds. */
    const bool rest = (fabsf(in->omega_ref_rad_s) <= c->count_rad) &&
                      (fabsf(in->alpha_ref_rad_s2) <= c->count_rad);
    c->rest_ticks = rest ? ((c->rest_ticks < MC_RSMC_REST_TICKS) ? (c->rest_ticks + 1u)
                                                                  : c->rest_ticks)
                         : 0u;
    /* A settled rest needs no fast disturbance estimate (friction is
     * static there), and the fast one only feeds noise into u. */
    const bool slow = c->rest_ticks >= MC_RSMC_REST_TICKS;
    float res = c->res_rad - (in->theta_meas_rad - c->theta_prev_rad);
    const float ez = -res;
    res += t_s * (slow ? c->l1r_1_s : c->l1_1_s) * ez;
    c->omega_hat_rad_s += t_s * (slow ? c->l2r_1_s2 : c->l2_1_s2) * ez;
    c->d_hat_rad_s2 += t_s * (slow ? c->l3r_1_s3 : c->l3_1_s3) * ez;
    /* The motor's reference: the commanded one moved by the load-mode
     * damping's offset (mc_rsmc_damp). */
    if (c->ff_rad_per_v > 0.0f) {
        mc_rsmc_ff(c, in, rest);
    }
    const float theta_ref = (in->theta_ref_rad + c->damp_pos_rad) + c->ff_pos_rad;
    const float omega_ref = in->omega_ref_rad_s + c->damp_vel_rad_s;
    const float e_raw = (in->theta_meas_rad - theta_ref) + res;
    const bool inside = fabsf(e_raw) <= c->count_rad;
    const float e = (rest && inside) ? 0.0f : e_raw;

    /* Tracking sliding surface and equivalent control. */
    const float de = c->omega_hat_rad_s - omega_ref;
    mc_ctrl_out_t out;
    out.s_rad_s = de + (c->lambda_rad_s * e);
    const float a_cmd =
        (in->alpha_ref_rad_s2 - (c->lambda_rad_s * de)) - (c->k_rad_s * out.s_rad_s);
    const float w = omega_ref - (c->lambda_rad_s * e);
    /* At rest a wider smoothing: noise of a count or two then flips less
     * of f^ (it was a third of the rest chatter at 16,384 counts/rev). */
    const float sig =
        w / (fabsf(w) + (rest ? c->fric_eps_rest_rad_s : c->fric_eps_rad_s));
    /* Standstill integral (see MC_RSMC_HOLD_RATE). */
    if (rest) {
        if ((e_raw * c->u_hold_v) > 0.0f) {
            c->u_hold_v = 0.0f; /* e changed sign: the push overshot */
        }
        if (!inside) {
            const float beyond =
                clampf((fabsf(e_raw) / c->count_rad) - 1.0f, 0.0f, 1.0f);
            const float step = MC_RSMC_HOLD_RATE * t_s * f_hat * beyond;
            const float cap = MC_RSMC_HOLD_MAX * f_hat;
            c->u_hold_v = clampf(c->u_hold_v - ((e_raw > 0.0f) ? step : -step), -cap, cap);
        } else {
            c->u_hold_v *= MC_RSMC_HOLD_LEAK;
        }
    } else {
        c->u_hold_v = 0.0f;
    }
    const float u_raw =
        (((m_hat * (a_cmd - c->d_hat_rad_s2)) + (c_hat * c->omega_hat_rad_s)) + (f_hat * sig)) +
        c->u_hold_v;

    /* Output low-pass scheduled on J^ (heavy loads only), then clamp. */
    const float excess = (c->jr * c->ja_over_jref) - 1.0f;
    const float tau = clampf(c->tau_per_j_s * excess, 0.0f, c->tau_max_s);
    c->u_filt_v += (t_s / (t_s + tau)) * (u_raw - c->u_filt_v);
    c->u_filt_v = clampf(c->u_filt_v, -c->u_limit_v, c->u_limit_v);
    out.u_v = c->u_filt_v;
    /* u_net = u - c^ omega^ - f^ sigma: the voltage the model's input puts
     * into acceleration, low-passed as acc_f (the inertia step, below). */
    const float u_net =
        ((out.u_v - c->u_hold_v) - (c_hat * c->omega_hat_rad_s)) - (f_hat * sig);
    c->u_net_f_v += MC_RSMC_ACC_ALPHA * (u_net - c->u_net_f_v);

    /* Gain guard: large reversals score, the score leaks, past the
     * threshold J^ is halved. Harmless when the loop is healthy: it never
     * reverses at large amplitude. */
    const float big = MC_RSMC_GUARD_LEVEL * c->u_limit_v;
    if (((out.u_v > big) && (c->u_prev_v < -big)) || ((out.u_v < -big) && (c->u_prev_v > big))) {
        c->guard_score += 1.0f;
    }
    c->guard_score *= MC_RSMC_GUARD_LEAK;
    if (c->guard_score > MC_RSMC_GUARD_TRIP) {
        c->jr = clampf(0.5f * c->jr, MC_RSMC_JR_MIN, MC_RSMC_JR_MAX);
        c->guard_score = 0.0f;
        c->guard_trips++;
    }
    if (fabsf(out.u_v) > big) {
        c->u_prev_v = out.u_v;
    }

    /* Estimation (see header), gated on motion with the reference. */
    const bool moving = ((c->omega_hat_rad_s * in->omega_ref_rad_s) > 0.0f) &&
                        (fabsf(c->omega_hat_rad_s) > MC_RSMC_ADAPT_MIN_RAD_S);
    if (moving) {
        const float r = m_hat * c->d_hat_rad_s2;
        const float g_t = c->adapt_rate_1_s * t_s;
        const float u02 = c->adapt_u0_v * c->adapt_u0_v;
        const float lim = c->adapt_max_1_s * t_s;
        const float q1 = m_hat * c->acc_f_rad_s2;
        const float q2 = c_hat * in->omega_ref_rad_s;
        const float q3 = (in->omega_ref_rad_s > 0.0f) ? f_hat : -f_hat;
        const float qf2 = (q2 * q2) + (q3 * q3);
        /* One estimate per tick, in turn, with three times the step:
         * one normalisation (division) per tick instead of three. */
        const float base_f = u02 + (q1 * q1);
        /* The step's arguments by phase, one (inlined) adapt_ratio: flash. */
        float *x = &c->fr;
        float g = MC_RSMC_FRIC_RATE * g_t;
        float q = q3;
        float base = base_f + (q2 * q2);
        float lo = MC_RSMC_FR_MIN;
        float hi = MC_RSMC_FR_MAX;
        if (c->est_phase == 0u) {
            /* The regressor (docs/robust_control.md §7): q1 = m^ a_f is
             * m^/m times the true inertial voltage, so a J^ seeded 20x low
             * stepped 400x too slowly against the normaliser's friction
             * share. u_net_f is the true one whatever J^ is (plus the
             * friction error): where it exceeds 3 q1 + f^/32 with q1's
             * sign (xs q1 > 0), the step uses its excess over 2 q1 + f^/32
             * (xs + q1, continuous there); else q1, so friction error and
             * noise do not ratchet J^ up on light loads. Only while
             * J^ < J_ref: to climb from a low configured J_a; above J_ref
             * (a heavy load, where a compliant gear's lag inflates
             * u_net_f) J^ adapts on q1 alone, as it did. */
            const float fd = copysignf(MC_RSMC_JPLANT_FDEAD * f_hat, q1);
            const float xs = (c->u_net_f_v - (MC_RSMC_JPLANT_NDEAD * q1)) - fd;
            x = &c->jr;
            g = g_t;
            q = q1;
            if (((excess < 0.0f) && ((q1 * q3) > 0.0f)) && ((xs * q1) > 0.0f)) {
                q = xs + q1;
            }
            base = u02 + (MC_RSMC_JNORM_FRIC * qf2);
            lo = MC_RSMC_JR_MIN;
            hi = MC_RSMC_JR_MAX;
        } else if (c->est_phase == 1u) {
            x = &c->cr;
            q = q2;
            base = base_f + (q3 * q3);
        } else {
            /* f^: the defaults above. */
        }
        *x = adapt_ratio(*x, 3.0f * g, r, q, base, 3.0f * lim, lo, hi);
    }
    c->est_phase = (c->est_phase >= 2u) ? 0u : (c->est_phase + 1u);

    /* Observer prediction with the voltage actually applied, on the model
     * of this tick (b^ = 1/m^). */
    const float acc = (u_net / m_hat) + c->d_hat_rad_s2;
    mc_rsmc_damp(c, u_net, m_hat, acc, in, rest);
    c->res_rad = (res + (t_s * c->omega_hat_rad_s)) + (0.5f * t_s * t_s * acc);
    c->theta_prev_rad = in->theta_meas_rad;
    c->omega_hat_rad_s += t_s * acc;
    c->acc_f_rad_s2 += MC_RSMC_ACC_ALPHA * (acc - c->acc_f_rad_s2);

    /* A non-finite state (only from a broken input) restarts the observer.
     * x - x is +0 for a finite x, NaN for an infinite or NaN one, and the
     * sum carries a NaN: one ordered test instead of four isfinite. */
    const float nf = (((c->res_rad - c->res_rad) + (c->omega_hat_rad_s - c->omega_hat_rad_s)) +
                      (c->d_hat_rad_s2 - c->d_hat_rad_s2)) +
                     (out.u_v - out.u_v);
    if (!(nf <= 0.0f)) {
        mc_rsmc_reset(c);
        out.u_v = 0.0f;
    }
    return out;
}
