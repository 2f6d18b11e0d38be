/* SPDX-License-Identifier: MIT */
/* mcq_config.c - the drive configuration as scaled integers, the form it arrives in over CAN, for
 * the fixed-point control path (mcq_*); contract in mcq_config.h. */
#include "mcq_config.h"

#include <stdbool.h>
#include <stddef.h>
#include "mc_assert.h"
#include "mcq_math.h"

#define MCQ_CFG_DEF(k, f, q, s, d, ...) .q = (d),

void mcq_config_default(mcq_config_t *cfg)
{
    static const mcq_config_t defaults = {MC_CONFIG_TABLE(MCQ_CFG_DEF, MCQ_CFG_DEF)};
    if (cfg != NULL) {
        *cfg = defaults;
    }
}

#define MCQ_CFG_OK_REAL(x, lo, hi) (mc_cfg_in_u32((x), (lo), (hi)) != 0)
#define MCQ_CFG_OK_SREAL(x, lo, hi) (mc_cfg_in_i32((x), (lo), (hi)) != 0)
#define MCQ_CFG_OK_UINT(x, lo, hi) MCQ_CFG_OK_REAL(x, lo, hi)
#define MCQ_CFG_OK_CTRL(x, lo, hi) \
    (mc_cfg_in_u32((uint32_t)(x), (uint32_t)(lo), (uint32_t)(hi)) != 0)
#define MCQ_CFG_OK_TRAJ(x, lo, hi) MCQ_CFG_OK_CTRL(x, lo, hi)
#define MCQ_CFG_OK(k, f, q, s, d, lo, hi, ...) ok = ok && MCQ_CFG_OK_##k(cfg->q, lo, hi);

mc_status_t mcq_config_validate(const mcq_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    bool ok = true;
    MC_CONFIG_TABLE(MCQ_CFG_OK, MCQ_CFG_OK)
    return ok ? MC_OK : MC_ERR_RANGE;
}

/* --- the combination rules in integers (mcq_config.h) --------------------
 * Unsigned 128-bit words, four 32-bit limbs (w[0] least significant),
 * worked on in place through pointers (nothing large on the tick's stack,
 * no structure returned in registers): the rules compare exact products
 * of up to five schema values, up to 112 bits (the bound is given at each
 * product). Products are 32x32->64 (mcq_mul_u32_u32: four MULS on
 * ARMv6-M); no division anywhere. */
typedef struct {
    uint32_t w[4];
} mcq_u128_t;

/* *r = v m, exact (m = 1: the 64-bit v itself). */
static void w_set(mcq_u128_t *r, uint64_t v, uint32_t m)
{
    const uint64_t lo = mcq_mul_u32_u32((uint32_t)v, m);
    const uint64_t hi = mcq_mul_u32_u32((uint32_t)(v >> 32), m) + (lo >> 32);
    r->w[0] = (uint32_t)lo;
    r->w[1] = (uint32_t)hi;
    r->w[2] = (uint32_t)(hi >> 32);
    r->w[3] = 0u;
}

/* *r *= m, exact. Overflow: cannot happen for the bounds stated at each
 * call; a carry out of the top limb is a broken invariant (MC_ASSERT). */
static void w_mul(mcq_u128_t *r, uint32_t m)
{
    uint64_t carry = 0u;
    for (uint32_t i = 0u; i < 4u; ++i) {
        /* (2^32 - 1)^2 + (2^32 - 1) < 2^64: the sum cannot wrap. A zero
         * limb (the high ones, mostly) skips its product. */
        const uint64_t p = ((r->w[i] != 0u) ? mcq_mul_u32_u32(r->w[i], m) : 0u) + carry;
        r->w[i] = (uint32_t)p;
        carry = p >> 32;
    }
    MC_ASSERT(carry == 0u);
}

/* *r += *b, exact; a carry out is a broken invariant as in w_mul. */
static void w_add(mcq_u128_t *r, const mcq_u128_t *b)
{
    uint64_t carry = 0u;
    for (uint32_t i = 0u; i < 4u; ++i) {
        const uint64_t s = (uint64_t)r->w[i] + (uint64_t)b->w[i] + carry;
        r->w[i] = (uint32_t)s;
        carry = s >> 32;
    }
    MC_ASSERT(carry == 0u);
}

/* *r *= m for a 64-bit m: the high half of m a limb up. Overflow as w_mul. */
static void w_mul64(mcq_u128_t *r, uint64_t m)
{
    mcq_u128_t hi;
    hi = *r;
    w_mul(&hi, (uint32_t)(m >> 32));
    MC_ASSERT(hi.w[3] == 0u);
    hi.w[3] = hi.w[2];
    hi.w[2] = hi.w[1];
    hi.w[1] = hi.w[0];
    hi.w[0] = 0u;
    w_mul(r, (uint32_t)m);
    w_add(r, &hi);
}

/* *a > *b */
static bool w_gt(const mcq_u128_t *a, const mcq_u128_t *b)
{
    for (uint32_t i = 4u; i > 0u; --i) {
        if (a->w[i - 1u] != b->w[i - 1u]) {
            return a->w[i - 1u] > b->w[i - 1u];
        }
    }
    return false;
}

/* *g = *a + ceil(*a / 2^MCQ_CFG_MARGIN_SHIFT): grown by the rules' margin,
 * so *g >= *a (1 + 2^-MCQ_CFG_MARGIN_SHIFT), and *g > *a for *a > 0.
 * Overflow: none below 2^127 (every use is below 2^115). */
static void w_grown(mcq_u128_t *g, const mcq_u128_t *a)
{
    const unsigned sh = MCQ_CFG_MARGIN_SHIFT;
    const unsigned up = 32u - sh;
    const uint32_t low = a->w[0] & (((uint32_t)1u << sh) - 1u);
    uint32_t round_up = 0u;
    if (low != 0u) {
        round_up = 1u;
    }
    for (uint32_t i = 0u; i < 3u; ++i) {
        g->w[i] = (a->w[i] >> sh) | (a->w[i + 1u] << up);
    }
    g->w[3] = a->w[3] >> sh;
    g->w[0] += round_up; /* below 2^18 before: no carry */
    w_add(g, a);
}

/* The refusing side of "refuse if a < b" (below_m) and "refuse if a > b"
 * (above_m): a pair within the margin 2^-MCQ_CFG_MARGIN_SHIFT of equality
 * counts as refused. An accepted pair is then at least the margin from
 * the boundary, more than the float rule's rounding can move it
 * (mcq_config.h). */
static bool below_m(const mcq_u128_t *a, const mcq_u128_t *b)
{
    mcq_u128_t g;
    w_grown(&g, b);
    return w_gt(&g, a);
}

static bool above_m(const mcq_u128_t *a, const mcq_u128_t *b)
{
    mcq_u128_t g;
    w_grown(&g, a);
    return w_gt(&g, b);
}

/* below_m and above_m for sides below 2^63 (the grown side cannot wrap):
 * the rules whose products fit 64 bits, at a fraction of the cost. */
static uint64_t grown64(uint64_t a)
{
    const uint64_t sh = (uint64_t)MCQ_CFG_MARGIN_SHIFT;
    return a + (a >> sh) + (((a & ((1ULL << sh) - 1u)) != 0u) ? 1u : 0u);
}

static bool below64_m(uint64_t a, uint64_t b)
{
    MC_ASSERT(b < (1ULL << 63));
    return grown64(b) > a;
}

static bool above64_m(uint64_t a, uint64_t b)
{
    MC_ASSERT(a < (1ULL << 63));
    return grown64(a) > b;
}

/* a b, exact, where the caller's bound keeps it below 2^64. */
static uint64_t mul_u64_u32(uint64_t a, uint32_t b)
{
    const uint64_t hi = mcq_mul_u32_u32((uint32_t)(a >> 32), b);
    MC_ASSERT(hi <= 0xFFFFFFFFu);
    return mcq_mul_u32_u32((uint32_t)a, b) + (hi << 32);
}

/* ceil(pi 2^30): the rules' pi, rounded up (relative error 3e-10). */
#define MCQ_CFG_PI_Q30_UP 3373259427u

/* Each rule of mc_config_combination_rule, in its order, with the float
 * rule's quantities in the schema's fixed units: rho_mv R, xi_unm X,
 * k_unm_per_v K, gamma_urad_s G, lambda_mrad_s L, design_j_nkgm2 Jd,
 * v_nnms V, gear_ratio_milli Ng, counts N, u_limit_mv U. With
 * D = R K - 1000 X (> 0 once rho beats 1.5 u_b): rho - u_b = D / (1000 K)
 * V, and the hold band e_b = G X / (D L) rad exactly. */
mc_cfg_combo_t mcq_config_combination_rule(const mcq_config_t *q, uint32_t stale_mv)
{
    if (q->ctrl_mode != MC_CTRL_PAPER) {
        /* exact: u / 1000 keeps the order of whole millivolts in float */
        return (q->u_limit_mv < stale_mv) ? MC_CFG_COMBO_U_LIMIT : MC_CFG_COMBO_OK;
    }
    mcq_u128_t a;
    mcq_u128_t b;
    const uint64_t rk = mcq_mul_u32_u32(q->rho_mv, q->k_unm_per_v); /* <= 1e12 */
    const uint64_t x1000 = mcq_mul_u32_u32(q->xi_unm, 1000u);       /* <= 1.4e9 */
    /* rho < 1.5 xi / k  <=>  2 R K < 3000 X; both x 2^16 (2^57 at most) so
     * that the margin is never below one unit (here and in the layer rule). */
    if (below64_m((rk * 2u) << 16, (x1000 * 3u) << 16)) {
        return MC_CFG_COMBO_RHO_WEAK;
    }
    const uint64_t dd = rk - x1000;                                      /* (0, 1e12] */
    const uint64_t gx = mcq_mul_u32_u32(q->gamma_urad_s, q->xi_unm);     /* <= 1.12e13 */
    const uint64_t dl = mul_u64_u32(dd, q->lambda_mrad_s);               /* <= 5e17 */
    /* e_b < 0.75 (2 pi / N)  <=>  G X N 2^31 < 3 (pi 2^30) D L: 94 and 93 bits. */
    w_set(&a, gx, q->enc_counts_per_rev);
    w_mul(&a, 2147483648u); /* 2^31 */
    w_set(&b, dl, MCQ_CFG_PI_Q30_UP);
    w_mul(&b, 3u);
    bool hunts = below_m(&a, &b);
    /* e_b < 1.5 kick, kick = 0.5 b_min T^2 (rho - u_b), b_min = k / (J n):
     * kick = D / (137,400,000 Ng) rad, so G X Ng 91,600,000 < D^2 L: 91
     * and 99 bits. */
    w_set(&a, gx, q->gear_ratio_milli);
    w_mul(&a, 91600000u);
    w_set(&b, dl, 1u);
    w_mul64(&b, dd);
    hunts = hunts || below_m(&a, &b);
    if (hunts) {
        return MC_CFG_COMBO_HOLD_HUNTS;
    }
    /* e_b > 7e-4 rad  <=>  10,000 G X > 7 D L (57 and 62 bits). */
    if (above64_m(mul_u64_u32(gx, 10000u), mul_u64_u32(dl, 7u))) {
        return MC_CFG_COMBO_HOLD_LOOSE;
    }
    /* rho > 130 gamma  <=>  100 R > 13 G (x 2^16: 37 and 43 bits). */
    if (above64_m((uint64_t)(q->rho_mv * 100u) << 16, (uint64_t)(q->gamma_urad_s * 13u) << 16)) {
        return MC_CFG_COMBO_LAYER_STEEP;
    }
    /* |K| b_min T = |lambda J_a - v| n / k x k / (J n) x T = |E| / 6.87e10
     * with E = L Jd - 1000 V (n and k cancel): > 0.5  <=>  |E| > 3.435e10.
     * The float rule forms E by a subtraction, whose rounding is relative to
     * the operands, not to E: that slack (operands x 2^-14) is added to |E|. */
    const uint64_t lj = mcq_mul_u32_u32(q->lambda_mrad_s, q->design_j_nkgm2); /* <= 7.5e11 */
    const uint64_t v1000 = mcq_mul_u32_u32(q->v_nnms, 1000u);                 /* <= 2e10 */
    uint64_t e_mag = v1000 - lj;
    if (lj > v1000) {
        e_mag = lj - v1000;
    }
    if (above64_m(e_mag + ((lj + v1000) >> MCQ_CFG_MARGIN_SHIFT) + 1u, 34350000000ULL)) {
        return MC_CFG_COMBO_VEL_LOOP;
    }
    if ((q->u_limit_mv < stale_mv) || (q->u_limit_mv < q->rho_mv)) {
        return MC_CFG_COMBO_U_LIMIT;
    }
    return MC_CFG_COMBO_OK;
}

mc_status_t mcq_config_check_combination(const mcq_config_t *q, uint32_t stale_mv)
{
    if (q == NULL) {
        return MC_ERR_NULL;
    }
    return (mcq_config_combination_rule(q, stale_mv) == MC_CFG_COMBO_OK) ? MC_OK : MC_ERR_RANGE;
}

/* p_i = 2^20 (10 x^3 - 15 x^4 + 6 x^5) at x = i / 16: i^3 (2560 - 240 i + 6 i^2). */
static uint32_t quintic_q20(uint32_t i)
{
    return (i * i * i) * ((2560u + (6u * i * i)) - (240u * i));
}

/* A dp_i > S, exact (dp_i = p_{i+1} - p_i, 1 <= i <= 15): the lead grows
 * from point i to i + 1 (mcq_config_check_move). */
static bool rises(const mcq_u128_t *a, uint32_t i, const mcq_u128_t *s)
{
    mcq_u128_t g;
    g = *a;
    w_mul(&g, quintic_q20(i + 1u) - quintic_q20(i));
    return w_gt(&g, s);
}

/* L_c + A 2^6 + 1 > 0 at point c, i.e. A (p_c + 2^6) + 1 > C + c S, i.e.
 * not C + c S > A (p_c + 2^6) (integers) (mcq_config_check_move): the lead
 * at x = c / 16 within d 2^-14 of 0.5 F or beyond. a = A, s = S,
 * C = 2^19 F ljn. Two words on the stack: this is the deepest path of a
 * MOVE checked in the tick (tools/check.d/20-mcu.sh). */
static bool lead_over(const mcq_u128_t *a, const mcq_u128_t *s, uint32_t c, uint64_t ljn,
                      uint32_t following_urad)
{
    mcq_u128_t rhs;
    w_set(&rhs, ljn, following_urad);
    w_mul(&rhs, 524288u); /* 2^19 */
    mcq_u128_t x;
    x = *s;
    w_mul(&x, c);
    w_add(&rhs, &x);
    x = *a;
    w_mul(&x, quintic_q20(c) + 64u); /* p_c <= 2^20: no wrap */
    return !w_gt(&rhs, &x);
}

/* mc_config_check_move in integers. Distance Dl = |to - from| urad
 * (< 2^32), duration Dm ms, following limit F urad; names as in
 * mcq_config_combination_rule. With W = 9 R K - 10,000 X:
 * w_max = W 1e5 / (L Jd Ng) rad/s. The float rule's 0.9 rho - u_b is a
 * subtraction whose rounding is relative to its operands: W is lowered by
 * (9 R K + 10,000 X) 2^-14 before use (a smaller w_max refuses more). */
mc_status_t mcq_config_check_move(const mcq_config_t *q, int32_t from_urad, int32_t to_urad,
                                  uint16_t duration_ms, uint32_t following_urad)
{
    if ((q == NULL) || (duration_ms == 0u)) {
        return MC_ERR_RANGE;
    }
    const int64_t diff = (int64_t)to_urad - (int64_t)from_urad;
    const uint32_t dist = (uint32_t)((diff < 0) ? -diff : diff); /* <= 2^32 - 1 */
    if ((q->ctrl_mode != MC_CTRL_PAPER) || (dist == 0u)) {
        return MC_OK;
    }
    const uint32_t dm = duration_ms;
    const uint64_t rk9 = mcq_mul_u32_u32(q->rho_mv * 9u, q->k_unm_per_v); /* <= 9e12 */
    const uint64_t x1e4 = mcq_mul_u32_u32(q->xi_unm, 10000u);             /* <= 1.4e10 */
    const uint64_t w_slack = ((rk9 + x1e4) >> MCQ_CFG_MARGIN_SHIFT) + 1u;
    if (rk9 <= (x1e4 + w_slack)) {
        return MC_ERR_RANGE; /* w_max <= 0 (or within the margin of it) */
    }
    const uint64_t wd = mul_u64_u32(rk9 - x1e4 - w_slack, dm);          /* W Dm <= 5.9e17 */
    const uint64_t dm2 = mcq_mul_u32_u32(dm, dm);                         /* < 2^32 */
    const uint64_t jn = mcq_mul_u32_u32(q->design_j_nkgm2, q->gear_ratio_milli); /* <= 1.5e12 */
    mcq_u128_t a;
    mcq_u128_t b;
    mcq_u128_t t;
    /* u_b + visc w_pk + acc_v > u_limit, times 1e12 K Dm^2:
     * 1e12 X Dm^2 + 1875 V Ng Dl Dm + 5,774,000 Jd Ng Dl > 1e9 U K Dm^2
     * (93, 103, 95 and 102 bits). */
    w_set(&a, mcq_mul_u32_u32(q->xi_unm, 1000000u), 1000000u);
    w_mul64(&a, dm2);
    w_set(&t, mcq_mul_u32_u32(q->v_nnms, q->gear_ratio_milli), dist);
    w_mul(&t, dm);
    w_mul(&t, 1875u);
    w_add(&a, &t);
    w_set(&t, jn, dist);
    w_mul(&t, 5774000u);
    w_add(&a, &t);
    w_set(&b, mcq_mul_u32_u32(q->u_limit_mv, q->k_unm_per_v), 1000000000u);
    w_mul64(&b, dm2);
    if (above_m(&a, &b)) {
        return MC_ERR_RANGE;
    }
    /* d / w_max > 2 dt  <=>  Dl L Jd Ng > 2e8 Dm W (92 and 87 bits). */
    const uint64_t ljn = mul_u64_u32(jn, q->lambda_mrad_s); /* <= 7.5e17 */
    w_set(&a, ljn, dist);                                    /* Dl L Jd Ng <= 3.2e27 */
    w_set(&b, wd, 200000000u);
    if (above_m(&a, &b)) {
        return MC_ERR_RANGE;
    }
    /* w_max < w_pk  <=>  8e8 W Dm < 15 Dl L Jd Ng; within the margin the
     * points are checked too (they can only refuse more). */
    w_set(&b, wd, 800000000u);
    w_set(&t, ljn, dist);
    w_mul(&t, 15u);
    if ((following_urad == 0u) || !below_m(&b, &t)) {
        return MC_OK;
    }
    /* The float rule's 16 points x = i / 16: the lead over a shaft at w_max
     * beyond 0.5 F, times 2^20 1e6 L Jd Ng, is L_i = A p_i - (C + i S) with
     * A = Dl L Jd Ng (in a), C = 2^19 F L Jd Ng, S = 2^16 1e8 W Dm (112,
     * 111 and 102 bits). L_{i+1} - L_i = A dp_i - S, and dp_i = p_{i+1} - p_i
     * rises to i = 7, 8 and falls after: L falls, rises, falls, so its
     * largest point is i = 1 or the end of the rise. Only those two are
     * formed; the rise ends at the last i in 8..15 with A dp_i > S (dp
     * falls there: a bisection). Margin: d 2^-14 on the lead (A 2^6 + 1),
     * the float rule's rounding being relative to d. */
    w_set(&t, wd, 100000000u);
    w_mul(&t, 65536u); /* S */
    uint32_t peak = 1u;
    if (rises(&a, 8u, &t)) {
        uint32_t lo = 8u; /* rises */
        uint32_t hi = 16u; /* does not (16: past the last difference) */
        while ((hi - lo) > 1u) {
            const uint32_t mid = (lo + hi) / 2u;
            if (rises(&a, mid, &t)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        peak = lo + 1u;
    }
    if (lead_over(&a, &t, 1u, ljn, following_urad) ||
        ((peak > 1u) && lead_over(&a, &t, peak, ljn, following_urad))) {
        return MC_ERR_RANGE;
    }
    return MC_OK;
}
