/* SPDX-License-Identifier: MIT */
/* mcq_rsmc.c - fixed-point twin of mc_rsmc: the robust mode (tracking sliding surface, third-order
 * ESO in the residual-angle form with the estimated input gain, three-parameter estimation of
 * inertia, viscous and Coulomb friction on the observer residual, friction feed-forward toward the
 * target, J^-scheduled output low-pass, gain guard); contract in mcq_rsmc.h. */
#include "mcq_rsmc.h"

#include <stddef.h>
#include "mc_rsmc.h" /* mc_rsmc_wo_scale_milli: the same bandwidth as the float path */
#include "mcq_math.h"

/* The constants of mc_rsmc.c in the fixed path's units. */
#define MCQ_RSMC_ADAPT_MIN_URAD_S 20000u  /* 0.02 rad/s */
#define MCQ_RSMC_FR_MIN_Q40 439804651110LL  /* round(0.4 2^40) */
#define MCQ_RSMC_FR_MAX_Q40 2089072092774LL /* round(1.9 2^40) */
#define MCQ_RSMC_EST_MAX_Q32 1099511627776LL /* 2^40: 256 V, beyond any useful term */
#define MCQ_RSMC_JNORM_FRIC_Q30 107374182   /* round(0.1 2^30) */
#define MCQ_RSMC_ACC_ALPHA_Q30 53687091     /* round(0.05 2^30) */
#define MCQ_RSMC_GUARD_LEAK_Q30 1052266988 /* round(0.98 2^30) */
#define MCQ_RSMC_GUARD_TRIP_Q30 1610612736LL /* 1.5 2^30 */
/* T and T^2/2 to 1e-16 relative: a coarser T biases the observer's
 * prediction by T omega^ x its error every tick, and d^ then drifts to
 * absorb it (2e-10 relative in Q40 made 3e-6 rad/s^2 within 30 ticks). */
#define MCQ_RSMC_T_Q60 1152921504606847LL      /* round(1e-3 2^60) */
#define MCQ_RSMC_HALF_T2_Q70 590295810358706LL /* round(0.5e-6 2^70) */
/* Powers of two as signed constants (a shift of a signed value is 10.1). */
#define MCQ_RSMC_ONE_Q40 1099511627776LL       /* 2^40 */
#define MCQ_RSMC_ONE_Q62 4611686018427387904LL /* 2^62 */
#define MCQ_RSMC_E_MAX_Q16 70368744177664LL    /* 2^46: 2^30 counts in Q16 */
/* Standstill integral (mc_rsmc.c): step 5 T f^ = 0.005 f^ per tick,
 * leak 0.99 per tick, one count in Q32. */
#define MCQ_RSMC_HOLD_STEP_Q30 5368709     /* round(0.005 2^30) */
#define MCQ_RSMC_HOLD_LEAK_Q30 1063004406  /* round(0.99 2^30) */
#define MCQ_RSMC_COUNT_Q32 4294967296LL    /* 2^32 */
#define MCQ_RSMC_TERM_MAX_Q32 288230376151711744LL /* 2^58 = 6.7e7 V: far beyond any limit */
/* Load-mode damping (mc_rsmc.c): torque low-pass 0.1 per tick, the ramp
 * from J^ = 2 J_ref over 2 J_ref (a halving in mcq_rsmc_damp), leak 3/s
 * in motion, 30/s at rest. */
#define MCQ_RSMC_DAMP_ALPHA_Q30 107374182  /* round(0.1 2^30) */
#define MCQ_RSMC_DAMP_J_LO_Q40 2199023255552LL /* 2 2^40 */
#define MCQ_RSMC_DAMP_LEAK_1_S 3
#define MCQ_RSMC_DAMP_LEAK_REST_1_S 30
#define MCQ_RSMC_DAMP_J_PEAK_Q30 751619277 /* round(0.7 2^30): the share of the move's peak J^ */
/* Compliant-gear feed-forward (mc_rsmc.c): the payload is 0.7 of the
 * move's peak J^ less 2 J_ref (Q40), the lead low-passed at the damping's
 * 0.1 per tick and bounded by its 0.1 rad. */
#define MCQ_RSMC_FF_J_LO_Q40 2199023255552LL /* 2 2^40 */

/* X n / k per count, Q48, for X = J_a (1e-9 kg m^2) or v (1e-9 N m s):
 * X_n n_m 2 pi 2^48 / (k_u cpr 1e6), in two exactly rounded steps (the
 * first keeps 1e6 times the result, so its rounding is 1e-6 LSB). */
static bool per_count_q48(uint64_t x_n, uint64_t n_m, uint64_t k_u, uint64_t cpr,
                          uint64_t *out)
{
    uint64_t t;
    return mcq_muldiv_u64(x_n * n_m, MCQ_TWO_PI_Q40 << 8, k_u * cpr, UINT64_MAX, &t) &&
           mcq_muldiv_u64(t, 1u, 1000000u, 1ULL << 62, out);
}

/* An angular rate in 1e-6 rad/s as counts/s Q16 (as mcq_smc's gamma_c). */
static bool urad_s_to_counts_q16(uint64_t urad_s, uint64_t cpr, uint64_t *out)
{
    return mcq_muldiv_u64(urad_s * cpr, 1ULL << 56, MCQ_TWO_PI_Q40 * 1000000u, 1ULL << 40,
                          out);
}

static uint32_t milli_to_q20(uint32_t m)
{
    /* m <= 2e6 (validated): < 2^31. */
    return (uint32_t)((((uint64_t)m << 20) + 500u) / 1000u);
}

mc_status_t mcq_rsmc_init(mcq_rsmc_t *c, const mcq_config_t *cfg)
{
    if (c == NULL) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mcq_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    mcq_rsmc_t g = {0};
    const uint64_t cpr = cfg->enc_counts_per_rev;
    /* Motion bandwidth from the encoder (mc_rsmc.h), at most 500 rad/s;
     * 0.6 wo at a settled rest. */
    const uint64_t wo_m =
        (((uint64_t)cfg->rob_wo_mrad_s * mc_rsmc_wo_scale_milli(cfg->enc_counts_per_rev)) +
         500u) / 1000u;
    const uint64_t wo = (wo_m < 500000u) ? wo_m : 500000u;
    const uint64_t wr = (((uint64_t)cfg->rob_wo_mrad_s * 600u) + 500u) / 1000u;
    const uint64_t jn = (uint64_t)cfg->design_j_nkgm2 * cfg->gear_ratio_milli;
    uint64_t kj;
    uint64_t kv;
    uint64_t kx;
    uint64_t y;
    uint64_t b;
    uint64_t a;
    uint64_t eps;
    uint64_t amin;
    uint64_t gt;
    uint64_t u02;
    uint64_t tu0;
    uint64_t tgm;
    uint64_t jr0;
    uint64_t jref;
    uint64_t l1;
    uint64_t l2;
    uint64_t l3;
    uint64_t l1r;
    uint64_t l2r;
    uint64_t l3r;
    uint64_t kjm;
    uint64_t dg;
    uint64_t dmax;
    uint64_t dwf;
    uint64_t dwi;
    bool ok =
        /* kj_a = J_a n/(k c), kv = v n/(k c). */
        per_count_q48(cfg->design_j_nkgm2, cfg->gear_ratio_milli, cfg->k_unm_per_v, cpr, &kj) &&
        per_count_q48(cfg->v_nnms, cfg->gear_ratio_milli, cfg->k_unm_per_v, cpr, &kv) &&
        mcq_muldiv_u64(cfg->xi_unm, 1ULL << 24, cfg->k_unm_per_v, 100ULL << 24, &kx) &&
        /* b_a = k c/(J_a n) = k_u cpr 1e6 / (2 pi J_n n_m): first 2 pi b_a
         * in Q16, then / 2 pi into Q32. */
        mcq_muldiv_u64((uint64_t)cfg->k_unm_per_v * cpr, 1000000ULL << 16, jn, 1ULL << 62,
                       &y) &&
        mcq_muldiv_u64(y, 1ULL << 56, MCQ_TWO_PI_Q40, 1ULL << 62, &b) &&
        mcq_muldiv_u64(cfg->v_nnms, 1ULL << 32, cfg->design_j_nkgm2, 1ULL << 62, &a) &&
        urad_s_to_counts_q16(cfg->rob_fric_eps_urad_s, cpr, &eps) && (eps > 0u) &&
        urad_s_to_counts_q16(MCQ_RSMC_ADAPT_MIN_URAD_S, cpr, &amin) &&
        /* G = rate T/(2 u0) per V, Q40: rate_m 2^40/(2000 u0_mv). */
        mcq_muldiv_u64(cfg->rob_adapt_rate_milli_1_s, 1ULL << 40,
                       2000ULL * cfg->rob_adapt_u0_mv, 1ULL << 62, &gt) &&
        /* Step limit max T in Q40: max_m 2^40/1e6. */
        mcq_muldiv_u64(cfg->rob_adapt_max_milli_1_s, 1ULL << 40, 1000000u, 1ULL << 40, &tgm) &&
        /* u0^2 (V^2 Q32) and 2 u0 (V Q32). */
        mcq_muldiv_u64((uint64_t)cfg->rob_adapt_u0_mv * cfg->rob_adapt_u0_mv, 1ULL << 32,
                       1000000u, 1ULL << 62, &u02) &&
        mcq_muldiv_u64(2ULL * cfg->rob_adapt_u0_mv, 1ULL << 32, 1000u, 1ULL << 62, &tu0) &&
        mcq_muldiv_u64(cfg->rob_j0_ratio_ppm, 1ULL << 40, 1000000u, 50ULL << 40, &jr0) &&
        mcq_muldiv_u64(cfg->design_j_nkgm2, 1ULL << 32, cfg->rob_j_ref_nkgm2, 1ULL << 62,
                       &jref) &&
        /* Observer gains times T: 3 wo T (Q30), 3 wo^2 T (Q20), wo^3 T (Q12). */
        mcq_muldiv_u64(3u * wo, 1ULL << 30, 1000000u, INT32_MAX, &l1) &&
        mcq_muldiv_u64(3u * wo * wo, 1ULL << 20, 1000000000u, INT32_MAX, &l2) &&
        mcq_muldiv_u64(wo * wo * wo, 1ULL << 12, 1000000000000ULL, INT32_MAX, &l3) &&
        mcq_muldiv_u64(3u * wr, 1ULL << 30, 1000000u, INT32_MAX, &l1r) &&
        mcq_muldiv_u64(3u * wr * wr, 1ULL << 20, 1000000000u, INT32_MAX, &l2r) &&
        mcq_muldiv_u64(wr * wr * wr, 1ULL << 12, 1000000000000ULL, INT32_MAX, &l3r) &&
        /* Load-mode damping: m_m = J_ref n/k per count (Q48); the gain
         * 0.1 rad/s per V as cpr 2^16/(10 2 pi) counts/s per V (Q16); the
         * bound 0.1 rad as cpr 2^32/(10 2 pi) counts (Q32). */
        per_count_q48(cfg->rob_j_ref_nkgm2, cfg->gear_ratio_milli, cfg->k_unm_per_v, cpr,
                      &kjm) &&
        mcq_muldiv_u64(cpr << 16, 1ULL << 40, 10u * MCQ_TWO_PI_Q40, 1ULL << 62, &dg) &&
        mcq_muldiv_u64(cpr << 32, 1ULL << 40, 10u * MCQ_TWO_PI_Q40, 1ULL << 62, &dmax) &&
        /* 1 rad/s as cpr 2^8/(2 pi) counts/s Q8 (>= 163 for cpr >= 4), and
         * its inverse 2^56/that (< 2^49). */
        mcq_muldiv_u64(cpr << 8, 1ULL << 40, MCQ_TWO_PI_Q40, 1ULL << 40, &dwf) && (dwf > 0u) &&
        mcq_muldiv_u64(1ULL << 56, 1u, dwf, 1ULL << 62, &dwi);
    if (!ok) {
        return MC_ERR_RANGE;
    }
    /* Compliant-gear feed-forward: n k c/K counts per V, Q16, as
     * n k cpr 2^16/K (gear_ratio_milli k_unm <= 1e14 and 1e6 K_mnm <= 1e14
     * fit; the quotient is below 3.5e18 for every schema value) over
     * 2 pi; 0 on a rigid gear (K = 0). */
    uint64_t ffn = 0u;
    uint64_t ffg = 0u;
    if ((cfg->rob_gear_k_mnm_rad > 0u) &&
        !(mcq_muldiv_u64((uint64_t)cfg->gear_ratio_milli * cfg->k_unm_per_v, cpr << 16,
                         1000000ULL * cfg->rob_gear_k_mnm_rad, 1ULL << 62, &ffn) &&
          mcq_muldiv_u64(ffn, 1ULL << 40, MCQ_TWO_PI_Q40, 1ULL << 62, &ffg))) {
        return MC_ERR_RANGE;
    }
    g.lambda_q20 = milli_to_q20(cfg->rob_lambda_mrad_s);
    g.k_q20 = milli_to_q20(cfg->rob_k_mrad_s);
    g.l1t_q30 = (int32_t)l1;
    g.l2t_q20 = (int32_t)l2;
    g.l3t_q12 = (int32_t)l3;
    g.l1r_q30 = (int32_t)l1r;
    g.l2r_q20 = (int32_t)l2r;
    g.l3r_q12 = (int32_t)l3r;
    g.kj_q48 = (int64_t)kj;
    g.kv_q48 = (int64_t)kv;
    g.kx_q24 = (int32_t)kx;
    g.b_q32 = (int64_t)b;
    g.a_q32 = (int64_t)a;
    /* eps >= lambda x 1.5 counts (mc_rsmc.c): lambda_m 1.5 2^16/1000 counts/s Q16. */
    const uint64_t eps_count = (((uint64_t)cfg->rob_lambda_mrad_s * 98304u) + 500u) / 1000u;
    g.eps_q16 = (int64_t)((eps > eps_count) ? eps : eps_count);
    /* At rest (mc_rsmc_eps_rest_milli): eps_q16 < 2^41, x <= 2000 fits. */
    const uint64_t eps_rest =
        (((uint64_t)g.eps_q16 * mc_rsmc_eps_rest_milli(cfg->enc_counts_per_rev)) + 500u) / 1000u;
    g.eps_rest_q16 = (int64_t)eps_rest;
    g.adapt_min_q16 = (int64_t)amin;
    g.g_q40 = (int64_t)gt;
    const uint64_t gf = ((gt * 3u) + 5u) / 10u; /* friction at 0.3 of the rate */
    g.gf_q40 = (int64_t)gf;
    g.step_max_q40 = (int64_t)tgm;
    g.u02_q32 = (int64_t)u02;
    g.two_u0_q32 = (int64_t)tu0;
    g.jr_min_q40 = 21990232556LL; /* round(2^40 / 50) */
    g.jr_max_q40 = 50LL * MCQ_RSMC_ONE_Q40;
    g.jr0_q40 = (int64_t)jr0;
    g.ja_over_jref_q32 = (int64_t)jref;
    g.tau_per_j_us = (int32_t)cfg->rob_tau_per_j_us;
    g.tau_max_q16 = (int64_t)cfg->rob_tau_max_us * 65536;
    g.u_limit_q24 = mcq_mv_to_q24(cfg->u_limit_mv);
    g.guard_q24 = (int32_t)((((int64_t)g.u_limit_q24 * 3) + 10) / 20); /* 0.15 limit */
    g.kjm_q48 = (int64_t)kjm;
    g.damp_g_q16 = (int64_t)dg;
    g.damp_max_q32 = (int64_t)dmax;
    g.damp_wfull_q8 = (int64_t)dwf;
    g.damp_winv_q56 = (int64_t)dwi;
    /* A compliant gear configured (mc_rsmc.c): the ramp from J^ = 0. */
    g.damp_jlo_q40 = (cfg->rob_gear_k_mnm_rad > 0u) ? 0 : MCQ_RSMC_DAMP_J_LO_Q40;
    g.ff_g_q16 = (int64_t)ffg;
    *c = g;
    mcq_rsmc_reset(c);
    return MC_OK;
}

static inline void mcq_rsmc_derive_inv(mcq_rsmc_t *c);
static inline void mcq_rsmc_derive_f(mcq_rsmc_t *c);

/* The feed-forward's payload origin for a move starting at J^/J_ref = j
 * (Q40): max(2, 0.7 j), the 0.7 Q30 product exactly rounded, saturating. */
static int64_t ff_lo(int64_t j_q40)
{
    const int64_t h = mcq_mul_s64_s32_rshift(j_q40, MCQ_RSMC_DAMP_J_PEAK_Q30, 30);
    return (h > MCQ_RSMC_FF_J_LO_Q40) ? h : MCQ_RSMC_FF_J_LO_Q40;
}

void mcq_rsmc_reset(mcq_rsmc_t *c)
{
    c->res_q32 = 0;
    c->theta_prev_counts = 0;
    c->omega_q16 = 0;
    c->d_q16 = 0;
    c->jr_q40 = c->jr0_q40;
    c->cr_q40 = MCQ_RSMC_ONE_Q40;
    c->fr_q40 = MCQ_RSMC_ONE_Q40;
    c->acc_f_q16 = 0;
    c->u_net_f_q32 = 0;
    c->est_phase = 0u;
    c->u_filt_q32 = 0;
    c->u_hold_q32 = 0;
    c->u_prev_q24 = 0;
    c->guard_score_q30 = 0;
    c->guard_trips = 0u;
    c->rest_ticks = 0u;
    c->damp_num_q32 = 0;
    c->damp_tau_q32 = 0;
    c->damp_pos_q32 = 0;
    c->damp_vel_q16 = 0;
    c->damp_wpk_q8 = 0;
    c->damp_jpk_q40 = 0;
    c->damp_acc_q16 = 0;
    c->damp_wref_q8 = 0;
    c->damp_aref_q4 = 0;
    c->damp_due = false;
    c->ff_pos_q32 = 0;
    c->ff_lo_q40 = ff_lo(mcq_mul_s64_s64_rshift(c->jr0_q40, c->ja_over_jref_q32, 32));
    c->primed = false;
    /* No ratio is 0: the first step derives the gains of jr and cr; those
     * the step derives at its end (1/jr, fr's) are formed here. */
    c->jr_done_q40 = 0;
    c->cr_done_q40 = 0;
    mcq_rsmc_derive_inv(c);
    mcq_rsmc_derive_f(c);
}

/* a + b saturated to +/-(2^63 - 1) (mcq_math.h: ADDS/ADCS and a branch
 * on the overflow flag on ARMv7-M, two comparisons elsewhere). */
static int64_t add_sat(int64_t a, int64_t b)
{
    return mcq_add_sat_s64(a, b);
}

static int64_t clamp64(int64_t x, int64_t lo, int64_t hi)
{
    return (x < lo) ? lo : ((x > hi) ? hi : x);
}

static uint64_t mag64(int64_t x)
{
    return (x < 0) ? ((uint64_t)(-(x + 1)) + 1u) : (uint64_t)x;
}

/* One normalised-gradient step of a ratio x (Q40) whose term contributes
 * q volts (Q32) to the observer residual r (V Q32), as mc_rsmc.c's
 * adapt_ratio: step = g r hn with hn = 2 u0 q/(base + q^2) in [-1, 1]
 * (Q30, mcq_div_q30: base >= u0^2, so 2 u0 |q| <= base + q^2) and
 * g = gain T/(2 u0) per V (Q40); step (Q40, so its rounding, 2^-41 per
 * tick, stays far below the double reference's) clamped to +/-max T;
 * x (1 - step) clamped to [lo, hi]. r and q are clamped to +/-256 V
 * first, so q^2 (V^2 Q32, < 2^48) and r g (< 2^57 in Q40) fit; qsq_q32
 * is sq_v2(q), formed by the caller (the other estimates' normalisations
 * need it too). */
/* Always inlined: as a call its 88 B frame stacked on the step's and the
 * 64-bit product's put the Cortex-M0 tick over its 512 B stack budget
 * (556 B, tools/check.d/20-mcu.sh); inlined the path is 104 B shorter. */
__attribute__((always_inline)) static inline int64_t adapt_ratio(
    const mcq_rsmc_t *c, int64_t x, int64_t g_q40, int64_t r, int64_t q, int64_t qsq_q32,
    int64_t base_q32, int64_t lo, int64_t hi)
{
    const int64_t lim = 3 * c->step_max_q40; /* one estimate per tick, in turn: 3 x the step */
    const int64_t em = MCQ_RSMC_EST_MAX_Q32;
    const int64_t qc = clamp64(q, -em, em);
    const int64_t rc = clamp64(r, -em, em);
    const uint64_t qm = mag64(qc);
    const uint64_t num = (uint64_t)mcq_mul_s64_s64b_rshift((int64_t)qm, c->two_u0_q32, 32);
    const uint64_t den = (uint64_t)base_q32 + (uint64_t)qsq_q32;
    const uint32_t hm = mcq_div_q30((num < den) ? num : den, den);
    const int32_t hn_q30 = (qc < 0) ? -(int32_t)hm : (int32_t)hm;
    const int64_t rg_q40 = mcq_mul_s64_s64b_rshift(g_q40, rc, 32);
    const int64_t step = clamp64(mcq_mul_s64_s32_rshift(rg_q40, hn_q30, 30), -lim, lim);
    return clamp64(x - mcq_mul_s64_s64b_rshift(x, step, 40), lo, hi);
}

/* q^2 in V^2 Q32 of a term clamped to +/-256 V (< 2^48). */
#if MCQ_ARM_UMULL_INLINE
__attribute__((always_inline)) static inline int64_t sq_v2(int64_t q)
#else
static int64_t sq_v2(int64_t q)
#endif
{
    const int64_t em = MCQ_RSMC_EST_MAX_Q32;
    const int64_t qc = clamp64(q, -em, em);
    return mcq_mul_s64_s64b_rshift(qc, qc, 32);
}

/* The quantities that depend on one ratio only, formed when it changed
 * (the estimator steps one ratio per moving tick, in turn; at rest none
 * changes): exactly the integers the step formed every tick before, so the
 * output is bit-identical. Always inlined at the top of the step, where
 * only c and in are live: as calls their frames would stack on the step's
 * in the Cortex-M0 tick stack (444 of 448 B, tools/check.d/20-mcu.sh). */

/* From jr, the observer's half: 1/jr for the model b^ = b_a/jr, a^ =
 * a_a/jr (mu^ = kx b^), to 2^-55: a 1/jr error eps biases the predicted
 * acceleration by eps b^ u, and d^ (which drives the adaptation) absorbs
 * it. jr = m 2^(bl-41) with m in [1, 2); x0 = 2^(bl-1)/jr_q40 in (1/2, 1]
 * by mcq_div_q30 (30 bits), then one Newton step x1 = x0 + x0 (1 - m x0)
 * in Q62 (60 bits); 1/jr = x1 2^(41-bl), kept in Q56. Formed at the end
 * of the step that changed jr (after its own prediction, which still needs the old 1/jr) and by reset: the
 * law's half (mcq_rsmc_derive_j) is then formed at the top of the next
 * step, so the two divisions of a change of J^ fall on two ticks. */
__attribute__((always_inline)) static inline void mcq_rsmc_derive_inv(mcq_rsmc_t *c)
{
    const int64_t jr = c->jr_q40;
    const unsigned bl = mcq_bit_length_u64((uint64_t)jr); /* 35..46 */
    const unsigned bl_m1 = bl - 1u;
    const unsigned up = 63u - bl;
    const uint32_t x0 = mcq_div_q30(1ULL << bl_m1, (uint64_t)jr);
    /* jr > 0: a shift, not a 64x64 multiply (a runtime call on ARMv6-M);
     * through a named uint64_t (MISRA 10.8) */
    const uint64_t m_u_q62 = (uint64_t)jr << up; /* [2^62, 2^63) */
    const int64_t m_q62 = (int64_t)m_u_q62;
    const int64_t x0_q62 = (int64_t)x0 * 4294967296LL;
    const int64_t err_q62 = MCQ_RSMC_ONE_Q62 - mcq_mul_s64_s32_rshift(m_q62, (int32_t)x0, 30);
    const int64_t x1_q62 = x0_q62 + mcq_mul_s64_s64_rshift(x0_q62, err_q62, 62);
    /* 1/jr = x1 2^(41-bl) in a fixed Q56 (<= 50 2^56 < 2^62; at jr = 50
     * still 50 bits): the prediction's product then has a constant shift
     * (a variable one cost the M3 about 50 instructions per tick). */
    const unsigned to_q56 = bl - 35u; /* 0..11 */
    c->inv_jr_q56 = (to_q56 == 0u) ? x1_q62 : mcq_rshift_round_s64(x1_q62, to_q56);
    c->jr_inv_done_q40 = jr;
}

/* From jr, the law's half: kj_a jr (Q48, saturating) and the output
 * filter's alpha = T/(T + tau), tau = tau_per_J (J^/J_ref - 1) clamped to
 * [0, tau_max] (us Q16; alpha Q30 by mcq_div_q30). */
__attribute__((always_inline)) static inline void mcq_rsmc_derive_j(mcq_rsmc_t *c)
{
    const int64_t jr = c->jr_q40;
    c->kjj_q48 = mcq_mul_s64_s64_rshift(c->kj_q48, jr, 40);
    c->jn_q40 = mcq_mul_s64_s64_rshift(jr, c->ja_over_jref_q32, 32); /* J^/J_ref */
    const int64_t excess = c->jn_q40 - MCQ_RSMC_ONE_Q40;
    const int64_t tau_q16 =
        (excess > 0) ? clamp64(mcq_mul_s64_s32_rshift(excess, c->tau_per_j_us, 24), 0,
                               c->tau_max_q16)
                     : 0;
    const uint64_t t_q16 = 1000ULL << 16;
    c->alpha_q30 = mcq_div_q30(t_q16, t_q16 + (uint64_t)tau_q16);
    c->j_low = (excess < 0);
    c->jr_done_q40 = jr;
}

/* From cr: c^ per count = cr kv (Q48) and a^ = cr a_a (Q32), saturating. */
__attribute__((always_inline)) static inline void mcq_rsmc_derive_c(mcq_rsmc_t *c)
{
    c->kvc_q48 = mcq_mul_s64_s64_rshift(c->kv_q48, c->cr_q40, 40);
    c->ac_q32 = mcq_mul_s64_s64_rshift(c->a_q32, c->cr_q40, 40);
    c->cr_done_q40 = c->cr_q40;
}

/* From fr: f^ = fr xi/k (V Q24; fr <= 1.9 and kx <= 100 V, so < 2^33) and
 * the square of the estimator's friction term q3 = +/-f^ (V Q32), which
 * does not depend on the sign. */
__attribute__((always_inline)) static inline void mcq_rsmc_derive_f(mcq_rsmc_t *c)
{
    c->kxf_q24 = mcq_mul_s64_s32_rshift(c->fr_q40, c->kx_q24, 40); /* kx is int32 */
    c->sq_f_q32 = sq_v2(c->kxf_q24 * 256);
    c->fr_done_q40 = c->fr_q40;
}

/* Load-mode damping, mc_rsmc.c's mc_rsmc_damp in counts: tau = num -
 * m_m a^ - (m^ - m_m) theta*'' (V Q32: kjm acc Q48+16-32, m_L alpha* Q4
 * Q48+4-20; clamped to +/-256 V), low-passed; the offset's rate
 * vel = -g ramp tau - leak pos (counts/s Q16: g Q16 tau Q32 >> 32, ramp
 * Q30, pos Q32 >> 16), pos += T vel (Q16 T Q60 >> 44 = Q32), held at the
 * bound (|pos| <= 0.1 rad < 2^43 counts Q32, so nothing here can
 * overflow). jx = J^/J_ref in Q40 (as the output filter's); the speed
 * ramp min(peak, 1 rad/s) 2^56/(1 rad/s) >> 26 is Q30 and <= 2^30,
 * without a division. */
/* It runs at the top of the next step on what the tail of this one kept
 * (the drive num, the predicted acceleration, the reference's speed and
 * acceleration; kjj_q48 and rest_ticks not yet updated there), where only
 * c and in are live: inlined at the tail it grew the step's frame by 16 B
 * (Cortex-M0 tick stack 460 of 448 B). Its offset is used from that next
 * step on, as in mc_rsmc.c. */
__attribute__((always_inline)) static inline void mcq_rsmc_damp(mcq_rsmc_t *c)
{
    const bool rest = c->rest_ticks > 0u;
    /* J^/J_ref (Q40): kept by mcq_rsmc_derive_j unless the last step moved
     * jr (derive_j runs after this), then formed here: the same integer. */
    const int64_t jn_q40 = (c->jr_q40 == c->jr_done_q40)
                               ? c->jn_q40
                               : mcq_mul_s64_s64_rshift(c->jr_q40, c->ja_over_jref_q32, 32);
    /* The unexpected torque, low-passed, runs in motion and at rest. Its
     * terms are skipped only where they are exactly 0: m_L = 0 (J^ at or
     * below the actuator's own) or theta*'' = 0. */
    const int64_t kjj_q48 = c->kjj_q48;
    const int64_t ml_q48 = (kjj_q48 > c->kjm_q48) ? (kjj_q48 - c->kjm_q48) : 0;
    const int64_t mla_q32 = ((ml_q48 == 0) || (c->damp_aref_q4 == 0))
                                ? 0
                                : mcq_mul_s64_s32_rshift(ml_q48, c->damp_aref_q4, 20);
    const int64_t em = MCQ_RSMC_EST_MAX_Q32;
    const int64_t tau = clamp64(
        (c->damp_num_q32 - mcq_mul_s64_s64b_rshift(c->damp_acc_q16, c->kjm_q48, 32)) - mla_q32,
        -em, em);
    c->damp_tau_q32 += mcq_mul_s64_s32_rshift(tau - c->damp_tau_q32, MCQ_RSMC_DAMP_ALPHA_Q30, 30);
    int64_t g_q16 = 0;
    if (rest) {
        /* At rest the gain is 0 (as in mc_rsmc.c: g = 0) and only the leak
         * acts: the ramp, the peak speed's ratio and g tau are skipped. */
        c->damp_wpk_q8 = 0;
        c->damp_jpk_q40 = jn_q40;
    } else {
        const int64_t wa = (c->damp_wref_q8 < 0) ? -(int64_t)c->damp_wref_q8 : c->damp_wref_q8;
        c->damp_wpk_q8 = (wa > c->damp_wpk_q8) ? wa : c->damp_wpk_q8;
        /* J^/J_ref, at least 0.7 of its peak in this move (mc_rsmc.c,
         * MC_RSMC_DAMP_J_PEAK); 0.7 Q30 times the peak is exact and below
         * it. */
        c->damp_jpk_q40 = (jn_q40 > c->damp_jpk_q40) ? jn_q40 : c->damp_jpk_q40;
        const int64_t jh_q40 =
            mcq_mul_s64_s32_rshift(c->damp_jpk_q40, MCQ_RSMC_DAMP_J_PEAK_Q30, 30);
        const int64_t jx_q40 = (jh_q40 > jn_q40) ? jh_q40 : jn_q40;
        /* The J^ ramp (jx - lo)/2 in [0, 1] (Q30), lo = damp_jlo (2 on a
         * rigid gear, 0 on a compliant one): 0 while jx <= lo, on a rigid
         * gear the usual case, and then the gain is exactly 0. round(x/2)
         * of the Q30 x is the former exact product by 2^29 >> 30. */
        if (jx_q40 > c->damp_jlo_q40) {
            const int64_t x_q30 = mcq_rshift_round_s64(jx_q40 - c->damp_jlo_q40, 10);
            const int64_t rj_q30 = clamp64(mcq_rshift_round_s64(x_q30, 1), 0, MCQ_ONE_Q30);
            /* The speed ramp min(peak, 1 rad/s)/(1 rad/s), Q30 in [0, 1]:
             * wc <= wfull < 2^25 (Q8 counts/s: cpr 2^8/(2 pi) with cpr
             * <= 524,288 by the schema), so the int32 cast is exact, times
             * 2^56/wfull (< 2^49), >> 26: a 64x32 product. */
            const int64_t wc =
                (c->damp_wpk_q8 < c->damp_wfull_q8) ? c->damp_wpk_q8 : c->damp_wfull_q8;
            const int64_t wr_q30 = clamp64(
                mcq_mul_s64_s32_rshift(c->damp_winv_q56, (int32_t)wc, 26), 0, MCQ_ONE_Q30);
            /* Both ramps Q30 <= 2^30: a 32x32 product. */
            const int64_t ramp_q30 =
                mcq_mul_s32_s32_rshift((int32_t)rj_q30, (int32_t)wr_q30, 30);
            g_q16 = mcq_mul_s64_s32_rshift(c->damp_g_q16, (int32_t)ramp_q30, 30);
        }
    }
    const int32_t leak =
        rest ? (int32_t)MCQ_RSMC_DAMP_LEAK_REST_1_S : (int32_t)MCQ_RSMC_DAMP_LEAK_1_S;
    const int64_t gt = (g_q16 == 0) ? 0 : mcq_mul_s64_s64_rshift(g_q16, c->damp_tau_q32, 32);
    c->damp_vel_q16 = -gt - mcq_mul_s64_s32_rshift(c->damp_pos_q32, leak, 16);
    /* A zero rate leaves the offset where it is (it is within its bound). */
    if (c->damp_vel_q16 != 0) {
        const int64_t pos =
            c->damp_pos_q32 + mcq_mul_s64_s64_rshift(c->damp_vel_q16, MCQ_RSMC_T_Q60, 44);
        if (mag64(pos) > (uint64_t)c->damp_max_q32) {
            c->damp_vel_q16 = 0; /* held at the bound */
        } else {
            c->damp_pos_q32 = pos;
        }
    }
}

/* Compliant-gear feed-forward, mc_rsmc.c's mc_rsmc_ff in counts (only
 * with a configured gear stiffness, ff_g > 0): while the reference
 * decelerates (theta*'' and theta*' of opposite signs, neither 0) and is
 * not at rest (the step's test, formed here from in), the lead is
 * ff_g m_L theta*'' with m_L = (0.7 peak J^/J_ref - 2) m_m. Formats: the
 * payload ratio Q40 (0.7 Q30 times the peak, as mcq_rsmc_damp's, minus
 * 2 Q40); m_L = that kjm (Q40 Q48 >> 40 = V per count/s^2 Q48);
 * m_L theta*'' (Q48 Q4 >> 20 = V Q32); the lead ff_g (Q16) times it
 * >> 16 = counts Q32. Overflow: the products are exactly rounded and
 * saturate at 2^63, and the lead is then clamped to the damping's bound
 * (0.1 rad < 2^43 counts Q32), so pos += 0.1 (target - pos) (Q30 weight)
 * stays within it. The payload ratio's origin ff_lo = max(2, 0.7 J^/J_ref)
 * is taken at rest (jn_q40). It runs at the top of the step, after
 * mcq_rsmc_damp has moved the peak J^ with the last step's and derive_j
 * has formed jn (as mc_rsmc.c's, which reads the peak its damping kept at
 * the end of the last step and J^ as that step left it). */
__attribute__((always_inline)) static inline void mcq_rsmc_ff(mcq_rsmc_t *c,
                                                              const mcq_ctrl_in_t *in)
{
    const bool rest = (in->omega_ref_q8 >= -256) && (in->omega_ref_q8 <= 256) &&
                      (in->alpha_ref_q4 >= -16) && (in->alpha_ref_q4 <= 16);
    const bool dec = (in->alpha_ref_q4 != 0) && (in->omega_ref_q8 != 0) &&
                     ((in->alpha_ref_q4 < 0) != (in->omega_ref_q8 < 0));
    int64_t target = 0;
    if (rest) {
        c->ff_lo_q40 = ff_lo(c->jn_q40); /* where the next move starts */
    }
    if (!rest && dec) {
        const int64_t jl_q40 =
            mcq_mul_s64_s32_rshift(c->damp_jpk_q40, MCQ_RSMC_DAMP_J_PEAK_Q30, 30) -
            c->ff_lo_q40;
        if (jl_q40 > 0) {
            const int64_t ml_q48 = mcq_mul_s64_s64_rshift(jl_q40, c->kjm_q48, 40);
            const int64_t mla_q32 = mcq_mul_s64_s32_rshift(ml_q48, in->alpha_ref_q4, 20);
            target = clamp64(mcq_mul_s64_s64_rshift(c->ff_g_q16, mla_q32, 16),
                             -c->damp_max_q32, c->damp_max_q32);
        }
    }
    c->ff_pos_q32 += mcq_mul_s64_s32_rshift(target - c->ff_pos_q32, MCQ_RSMC_DAMP_ALPHA_Q30, 30);
}

mcq_ctrl_out_t mcq_rsmc_step(mcq_rsmc_t *c, const mcq_ctrl_in_t *in)
{
    if (!c->primed) {
        c->res_q32 = 0;
        c->theta_prev_counts = in->theta_meas_counts;
        c->primed = true;
    }
    /* The load-mode damping of the last step (mcq_rsmc_damp), before its
     * J^ gains are re-derived. */
    if (c->damp_due) {
        mcq_rsmc_damp(c);
    }
    /* The law's gains of the ratios the last step changed (the guard's
     * halving of J^ included), before anything reads them (1/jr and fr's
     * gains were formed at the end of that step). */
    if (c->jr_q40 != c->jr_done_q40) {
        mcq_rsmc_derive_j(c);
    }
    if (c->cr_q40 != c->cr_done_q40) {
        mcq_rsmc_derive_c(c);
    }
    /* The compliant-gear feed-forward (after derive_j: it reads J^/J_ref). */
    if (c->ff_g_q16 != 0) {
        mcq_rsmc_ff(c, in);
    }

    /* Observer correction (residual form: res = theta^ - theta_meas). */
    const uint32_t dcu = (uint32_t)in->theta_meas_counts - (uint32_t)c->theta_prev_counts;
    int32_t dc = (int32_t)dcu;
    dc = (dc == INT32_MIN) ? -INT32_MAX : dc; /* keeps -dc 2^32 inside int64 */
    int64_t res = add_sat(c->res_q32, -((int64_t)dc * 4294967296LL));
    const int64_t ez = -res;
    /* At rest (<= 1 count/s, 1 count/s^2); after 100 ticks of it the
     * observer runs at 0.6 wo (mc_rsmc.c). */
    /* (rest is read back from rest_ticks > 0 below: a flag kept live
     * across the step cost the Cortex-M0 tick stack 8 B of its 512.) */
    if ((in->omega_ref_q8 >= -256) && (in->omega_ref_q8 <= 256) && (in->alpha_ref_q4 >= -16) &&
        (in->alpha_ref_q4 <= 16)) {
        c->rest_ticks = (c->rest_ticks < 100u) ? (c->rest_ticks + 1u) : c->rest_ticks;
    } else {
        c->rest_ticks = 0u;
    }
    if (c->rest_ticks >= 100u) {
        res = add_sat(res, mcq_mul_s64_s32_rshift(ez, c->l1r_q30, 30));
        c->omega_q16 = add_sat(c->omega_q16, mcq_mul_s64_s32_rshift(ez, c->l2r_q20, 36));
        c->d_q16 = add_sat(c->d_q16, mcq_mul_s64_s32_rshift(ez, c->l3r_q12, 28));
    } else {
        res = add_sat(res, mcq_mul_s64_s32_rshift(ez, c->l1t_q30, 30));
        c->omega_q16 = add_sat(c->omega_q16, mcq_mul_s64_s32_rshift(ez, c->l2t_q20, 36));
        c->d_q16 = add_sat(c->d_q16, mcq_mul_s64_s32_rshift(ez, c->l3t_q12, 28));
    }

    /* Tracking surface and equivalent control (counts, Q16). e only enters
     * as lambda e, formed from e in Q32 (the residual's resolution): near
     * w = 0 the friction term's slope kx/eps makes a Q16 e worth 1e-6 V.
     * |e| is clamped to 2^30 counts first, so e Q32 fits (the clamp only
     * acts on errors of thousands of turns). */
    const int64_t e16 = clamp64(((int64_t)in->theta_meas_counts * 65536) - in->theta_ref_q16,
                                -MCQ_RSMC_E_MAX_Q16, MCQ_RSMC_E_MAX_Q16);
    /* Against the motor's reference: the commanded one moved by the
     * load-mode damping's offset (mcq_rsmc_damp). */
    const int64_t e_raw = add_sat(add_sat(add_sat(e16 * 65536, res), -c->damp_pos_q32),
                                  -c->ff_pos_q32); /* counts Q32; minus the feed-forward's lead */
    /* At rest within one count the loop holds, e taken as 0 (mc_rsmc.c). */
    const bool rest = c->rest_ticks > 0u;
    const bool inside = mag64(e_raw) <= (uint64_t)MCQ_RSMC_COUNT_Q32;
    const int64_t e = (rest && inside) ? 0 : e_raw;
    const int64_t de = c->omega_q16 - (((int64_t)in->omega_ref_q8 * 256) + c->damp_vel_q16);
    const int64_t le = mcq_mul_s64_s32_rshift(e, (int32_t)c->lambda_q20, 36);
    const int64_t s = add_sat(de, le);
    const int64_t a_cmd =
        add_sat(add_sat((int64_t)in->alpha_ref_q4 * 4096,
                        -mcq_mul_s64_s32_rshift(de, (int32_t)c->lambda_q20, 20)),
                -mcq_mul_s64_s32_rshift(s, (int32_t)c->k_q20, 20));
    /* Friction feed-forward toward omega* - lambda e: r = w/(|w| + eps). */
    const int64_t w = add_sat(((int64_t)in->omega_ref_q8 * 256) + c->damp_vel_q16, -le);
    const uint64_t wm = mag64(w);
    /* A wider eps at rest on coarse encoders (mc_rsmc.c). */
    const uint32_t rm =
        mcq_div_q30(wm, wm + (uint64_t)(rest ? c->eps_rest_q16 : c->eps_q16));
    const int32_t r_q30 = (w < 0) ? -(int32_t)rm : (int32_t)rm;
    /* Friction and viscous gains of this tick (derived above): f^ = fr
     * xi/k (V Q24), c^ per count = cr kv (Q48), a^ = cr a_a (Q32). */
    const int64_t u_x = mcq_mul_s64_s32_rshift(c->kxf_q24, r_q30, 22); /* V Q32 */
    /* u = kj_a jr (a_cmd - d^) + kv omega^ + kx r, each term V Q32 (the
     * observer is driven with this resolution, the output rounded to Q24). */
    const int64_t u_j = mcq_mul_s64_s64b_rshift(add_sat(a_cmd, -c->d_q16), c->kjj_q48, 32);
    const int64_t u_v = mcq_mul_s64_s64b_rshift(c->kvc_q48, c->omega_q16, 32);
    /* Standstill integral (mc_rsmc.c): reference at rest, |e| beyond a
     * count; restarts on a sign change of e, leaks within a count. f^ Q32
     * < 2^39 (fr <= 1.9, xi/k <= 100 V), so the step and cap (1.5 f^ <
     * 2^40) fit. */
    if (rest) {
        if (((e_raw > 0) && (c->u_hold_q32 > 0)) || ((e_raw < 0) && (c->u_hold_q32 < 0))) {
            c->u_hold_q32 = 0;
        }
        if (!inside) {
            const int64_t f32 = c->kxf_q24 * 256;
            /* 0.005 (|e| - 1 count), Q30: |e| - 1 in (0, 1] (inside is
             * false) from e Q32 truncated to Q30 (2^-30 counts) */
            const uint64_t em = mag64(e_raw) >> 2;
            const uint64_t one_q30 = (uint64_t)MCQ_ONE_Q30;
            const int32_t beyond_q30 =
                (int32_t)((em >= (2u * one_q30)) ? one_q30 : (em - one_q30));
            const int32_t rate_q30 =
                (int32_t)mcq_mul_s32_s32_rshift(beyond_q30, MCQ_RSMC_HOLD_STEP_Q30, 30);
            const int64_t step = mcq_mul_s64_s32_rshift(f32, rate_q30, 30);
            const int64_t cap = f32 + (f32 / 2); /* 1.5 f^ (mc_rsmc.c) */
            c->u_hold_q32 = clamp64(c->u_hold_q32 + ((e_raw > 0) ? -step : step), -cap, cap);
        } else {
            c->u_hold_q32 = mcq_mul_s64_s32_rshift(c->u_hold_q32, MCQ_RSMC_HOLD_LEAK_Q30, 30);
        }
    } else {
        c->u_hold_q32 = 0;
    }
    const int64_t tm = MCQ_RSMC_TERM_MAX_Q32;
    const int64_t u_raw = clamp64(u_j, -tm, tm) + clamp64(u_v, -tm, tm) + u_x + c->u_hold_q32;

    /* Output low-pass scheduled on J^/J_ref (alpha derived above), then
     * clamp. */
    const int64_t lim = (int64_t)c->u_limit_q24 * 256;
    c->u_filt_q32 = clamp64(
        c->u_filt_q32 + mcq_mul_s64_s32_rshift(u_raw - c->u_filt_q32, (int32_t)c->alpha_q30, 30),
        -lim, lim);
    /* u_net = u - c^ omega^ - f^ sigma, V Q32 (saturating), low-passed as
     * acc_f: the voltage the model's input puts into acceleration, for the
     * inertia step below (mc_rsmc.c). Formed here, where u_v is still
     * live, so that the step's frame does not grow; kept unfiltered in
     * damp_num_q32 for the load-mode damping at the top of the next step. */
    c->damp_num_q32 = add_sat((c->u_filt_q32 - c->u_hold_q32) - u_x, -u_v);
    c->u_net_f_q32 =
        add_sat(c->u_net_f_q32, mcq_mul_s64_s32_rshift(add_sat(c->damp_num_q32, -c->u_net_f_q32),
                                                       MCQ_RSMC_ACC_ALPHA_Q30, 30));
    mcq_ctrl_out_t out;
    out.u_q24 = (int32_t)mcq_rshift_round_s64(c->u_filt_q32, 8);
    out.s_q16 = s;

    /* Gain guard (mc_rsmc.c): large-amplitude reversals score, the score
     * leaks, past the threshold J^ is halved. */
    const int32_t big = c->guard_q24;
    if (((out.u_q24 > big) && (c->u_prev_q24 < -big)) ||
        ((out.u_q24 < -big) && (c->u_prev_q24 > big))) {
        c->guard_score_q30 += MCQ_ONE_Q30;
    }
    c->guard_score_q30 = mcq_mul_s64_s32_rshift(c->guard_score_q30, MCQ_RSMC_GUARD_LEAK_Q30, 30);
    if (c->guard_score_q30 > MCQ_RSMC_GUARD_TRIP_Q30) {
        c->jr_q40 = clamp64(mcq_rshift_round_s64(c->jr_q40, 1), c->jr_min_q40, c->jr_max_q40);
        c->guard_score_q30 = 0;
        c->guard_trips++;
    }
    if ((out.u_q24 > big) || (out.u_q24 < -big)) {
        c->u_prev_q24 = out.u_q24;
    }

    /* Estimation (mc_rsmc.c), only while moving with the reference:
     * r = m^ d^, q = [m^ alpha*, c^ omega*, f^ sgn(omega*)], all V Q32,
     * from this tick's (pre-guard) gains. */
    const int64_t om = c->omega_q16;
    const int64_t wr = in->omega_ref_q8;
    const bool moving = (((om > 0) && (wr > 0)) || ((om < 0) && (wr < 0))) &&
                        (mag64(om) > (uint64_t)c->adapt_min_q16);
    if (moving) {
        const int64_t rv = mcq_mul_s64_s64b_rshift(c->d_q16, c->kjj_q48, 32);
        const int64_t q1 = mcq_mul_s64_s64b_rshift(c->acc_f_q16, c->kjj_q48, 32);
        const int64_t q2 = mcq_mul_s64_s32_rshift(c->kvc_q48, in->omega_ref_q8, 24);
        int64_t q3 = c->kxf_q24 * 256;
        if (wr < 0) {
            q3 = -q3;
        }
        /* One estimate per tick, in turn, with three times the gain and
         * step limit (mc_rsmc.c): one normalisation per tick, which needs
         * the squares of the other two terms (q3^2 depends on fr only:
         * derived). */
        const int64_t sq2 = sq_v2(q2);
        const int64_t sq3 = c->sq_f_q32;
        if (c->est_phase == 0u) {
            /* The plant's inertial voltage u_net_f beyond 3 |q1| plus
             * f^/32, by its excess over 2 |q1| + f^/32 (mc_rsmc.c). Both
             * clamped to +/-256 V (V Q32 <= 2^40) and f^/32 = kxf 2^3
             * (V Q32, f^ <= 1.9 x 100 V), so the sums fit in 2^43; f^/32
             * is exact, as in the float path. Only while J^ < J_ref
             * (j_low, derived with the filter's excess). */
            const int64_t em = MCQ_RSMC_EST_MAX_Q32;
            const int64_t q1c = clamp64(q1, -em, em);
            const int64_t q1p = clamp64(c->u_net_f_q32, -em, em);
            const int64_t q1m = (int64_t)mag64(q1c);
            const int64_t q1x = ((int64_t)mag64(q1p) - (2 * q1m)) - (c->kxf_q24 * 8);
            int64_t qj = q1c;
            if (c->j_low && ((q1c ^ q1p) >= 0) && ((q1c ^ q3) >= 0) && (q1c != 0) &&
                (q1x > q1m)) {
                qj = (q1c > 0) ? q1x : -q1x;
            }
            const int64_t base_j =
                c->u02_q32 + mcq_mul_s64_s32_rshift(sq2 + sq3, MCQ_RSMC_JNORM_FRIC_Q30, 30);
            c->jr_q40 = adapt_ratio(c, c->jr_q40, 3 * c->g_q40, rv, qj, sq_v2(qj), base_j,
                                    c->jr_min_q40, c->jr_max_q40);
        } else if (c->est_phase == 1u) {
            /* q1^2 only where a normalisation reads it (phases 1 and 2;
             * the inertia step's own term is qj). */
            const int64_t sq1 = sq_v2(q1);
            c->cr_q40 = adapt_ratio(c, c->cr_q40, 3 * c->gf_q40, rv, q2, sq2,
                                    c->u02_q32 + sq1 + sq3, MCQ_RSMC_FR_MIN_Q40,
                                    MCQ_RSMC_FR_MAX_Q40);
        } else {
            const int64_t sq1 = sq_v2(q1);
            c->fr_q40 = adapt_ratio(c, c->fr_q40, 3 * c->gf_q40, rv, q3, sq3,
                                    c->u02_q32 + sq1 + sq2, MCQ_RSMC_FR_MIN_Q40,
                                    MCQ_RSMC_FR_MAX_Q40);
        }
    }
    c->est_phase = (c->est_phase >= 2u) ? 0u : (c->est_phase + 1u);

    /* Observer prediction with the voltage actually applied:
     * acc = (b_a (u - fr kx r) - cr a_a omega^)/jr + d^. */
    const int64_t ub = (c->u_filt_q32 - c->u_hold_q32) - u_x; /* V Q32, |.| < 2^41 */
    const int64_t bu = mcq_mul_s64_s64_rshift(c->b_q32, ub, 48);
    const int64_t aw = mcq_mul_s64_s64b_rshift(c->ac_q32, c->omega_q16, 32);
    const int64_t acc = add_sat(
        mcq_mul_s64_s64_rshift(add_sat(bu, -aw), c->inv_jr_q56, 56), c->d_q16);
    /* For the load-mode damping at the top of the next step. */
    c->damp_acc_q16 = acc;
    c->damp_wref_q8 = in->omega_ref_q8;
    c->damp_aref_q4 = in->alpha_ref_q4;
    c->damp_due = true;
    res = add_sat(res, mcq_mul_s64_s64b_rshift(MCQ_RSMC_T_Q60, c->omega_q16, 44));
    c->res_q32 = add_sat(res, mcq_mul_s64_s64_rshift(acc, MCQ_RSMC_HALF_T2_Q70, 54));
    c->theta_prev_counts = in->theta_meas_counts;
    c->omega_q16 = add_sat(c->omega_q16, mcq_mul_s64_s64_rshift(acc, MCQ_RSMC_T_Q60, 60));
    c->acc_f_q16 = add_sat(c->acc_f_q16, mcq_mul_s64_s32_rshift(add_sat(acc, -c->acc_f_q16),
                                                                MCQ_RSMC_ACC_ALPHA_Q30, 30));
    /* 1/jr and the friction gains for the next step, if the estimator or
     * the guard changed jr or fr (the estimator changes one ratio per
     * tick: spread so, each tick forms at most about one ratio's worth). */
    if (c->jr_q40 != c->jr_inv_done_q40) {
        mcq_rsmc_derive_inv(c);
    }
    if (c->fr_q40 != c->fr_done_q40) {
        mcq_rsmc_derive_f(c);
    }
    return out;
}
