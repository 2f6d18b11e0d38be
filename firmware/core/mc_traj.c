/* SPDX-License-Identifier: MIT */
/* mc_traj.c - reference trajectory generated in the firmware at 1 ms; contract in mc_traj.h. */
#include "mc_traj.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* sin and cos of 2 pi k / n for k < n: the quadrant, the remainder and
 * its side of the octant are found in integers, so sinf/cosf see an angle
 * of at most pi/4 with an error of ~1 ulp of it instead of ~1 ulp of
 * 2 pi; the float phase 2 pi k / n was worth ~3.6 DAC LSB through
 * eq. (11). The anchor of the sine's rotation (mc_traj_advance). */
static void sincos_turn(uint32_t k, uint32_t n, float *s, float *c)
{
    const uint32_t k4 = 4u * k; /* k < n <= 3.6e6: no wrap */
    const uint32_t q = k4 / n;
    const uint32_t rem = k4 - (q * n);
    /* Beyond half a quadrant the complement, so sinf/cosf see at most
     * pi/4, where newlib's need no argument reduction (__ieee754_rem_pio2f
     * was 68 of the ~170 instructions of the pair on the Cortex-M4F). */
    const bool upper = (2u * rem) > n;
    uint32_t r = rem;
    if (upper) {
        r = n - rem; /* as if: cppcheck 12.1 false positive on c ? (a - b) : d */
    }
    const float a = (0.5f * MC_PI_F) * ((float)r / (float)n);
    const float s0 = sinf(a);
    const float c0 = cosf(a);
    const float sa = upper ? c0 : s0;
    const float ca = upper ? s0 : c0;
    switch (q) {
    case 0u:
        *s = sa;
        *c = ca;
        break;
    case 1u:
        *s = ca;
        *c = -sa;
        break;
    case 2u:
        *s = -sa;
        *c = -ca;
        break;
    default:
        *s = -ca;
        *c = sa;
        break;
    }
}

/* The sine's phase at the period's start: the anchor sincos(0). */
static void sine_phase_zero(mc_traj_t *tr)
{
    tr->sin_a = 0.0f;
    tr->cos_a = 1.0f;
    tr->dsin = 0.0f;
    tr->dcos = 0.0f;
}

mc_status_t mc_traj_start(mc_traj_t *tr, mc_traj_kind_t kind, float theta0_rad,
                          float amplitude_rad, float duration_s)
{
    if (tr == NULL) {
        return MC_ERR_NULL;
    }
    if (!isfinite(theta0_rad) || !isfinite(amplitude_rad) || !isfinite(duration_s)) {
        return MC_ERR_NONFINITE;
    }
    if ((duration_s < MC_TICK_S) || (duration_s > 3600.0f)) {
        return MC_ERR_RANGE;
    }
    if ((kind != MC_TRAJ_MOVE) && (kind != MC_TRAJ_SINE) && (kind != MC_TRAJ_HOLD)) {
        return MC_ERR_RANGE;
    }
    tr->kind = kind;
    tr->theta0_rad = theta0_rad;
    tr->amplitude_rad = amplitude_rad;
    mc_traj_clock_start(&tr->clk, (uint32_t)lroundf(duration_s / MC_TICK_S));
    const uint32_t n = tr->clk.duration_ticks;
    tr->inv_duration_s = 1.0f / ((float)n * MC_TICK_S);
    /* The rotation by 2 pi / N: its 1 - cos as 2 sin^2(pi / N), which
     * keeps its digits (for N = 2000 it is 4.9e-6, 1 - cosf would keep 2).
     * pi / N is at most pi: sinf/cosf directly (sincos_turn's frame here
     * would put the CAN enable path over the tick stack budget). */
    tr->rot_h = 0.0f;
    tr->rot_s = 0.0f;
    if (kind == MC_TRAJ_SINE) { /* a move or hold (the fault path's) never rotates */
        const float a_half = MC_PI_F / (float)n;
        const float s_half = sinf(a_half);
        const float c_half = cosf(a_half);
        tr->rot_h = 2.0f * s_half * s_half;
        tr->rot_s = 2.0f * s_half * c_half;
    }
    sine_phase_zero(tr);
    return MC_OK;
}

mc_status_t mc_traj_init(mc_traj_t *tr, const mc_config_t *cfg, float theta0_rad)
{
    const mc_status_t st = mc_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    return mc_traj_start(tr, cfg->traj_kind, theta0_rad, cfg->traj_amplitude_rad,
                         cfg->traj_duration_s);
}

void mc_traj_reset(mc_traj_t *tr)
{
    mc_traj_clock_reset(&tr->clk);
    sine_phase_zero(tr);
}

static mc_ref_t quintic(const mc_traj_t *tr)
{
    mc_ref_t r;
    if (tr->clk.tick >= tr->clk.duration_ticks) {
        r.theta_rad = tr->theta0_rad + tr->amplitude_rad;
        r.omega_rad_s = 0.0f;
        r.alpha_rad_s2 = 0.0f;
        return r;
    }
    const float x_in = (float)tr->clk.tick / (float)tr->clk.duration_ticks;
    /* p(x) = 1 - p(1 - x), p'(x) = p'(1 - x), p''(x) = -p''(1 - x): in the
     * second half evaluate at y = 1 - x (exact in float), where the Horner
     * sums do not cancel. Near x = 1 the direct form loses ~15 ulp in p
     * and ~60 ulp in p', which the steep boundary layer of eq. (11) turns
     * into ~10 DAC LSB (docs/fixed_point.md). */
    const bool mirror = x_in > 0.5f;
    const float x = (!mirror) ? x_in : (1.0f - x_in);
    const float x2 = x * x;
    const float x3 = x2 * x;
    const float inv_d = tr->inv_duration_s;
    /* Horner forms of p, p', p'' with p = 10x^3 - 15x^4 + 6x^5. */
    const float p_x = x3 * (10.0f + (x * (-15.0f + (6.0f * x))));
    const float dp = x2 * (30.0f + (x * (-60.0f + (30.0f * x))));
    const float ddp_x = x * (60.0f + (x * (-180.0f + (120.0f * x))));
    const float p = (!mirror) ? p_x : (1.0f - p_x);
    const float ddp = mirror ? -ddp_x : ddp_x;
    r.theta_rad = tr->theta0_rad + (tr->amplitude_rad * p);
    r.omega_rad_s = tr->amplitude_rad * dp * inv_d;
    r.alpha_rad_s2 = tr->amplitude_rad * ddp * inv_d * inv_d;
    return r;
}

static mc_ref_t raised_cosine(const mc_traj_t *tr)
{
    mc_ref_t r;
    const float w_rad_s = MC_TWO_PI_F * tr->inv_duration_s;
    const float sn = tr->sin_a + tr->dsin; /* the phase tick mod N */
    const float cs = tr->cos_a + tr->dcos;
    const float half_a = 0.5f * tr->amplitude_rad;
    r.theta_rad = tr->theta0_rad + (half_a * (1.0f - cs));
    r.omega_rad_s = half_a * w_rad_s * sn;
    r.alpha_rad_s2 = half_a * w_rad_s * w_rad_s * cs;
    return r;
}

mc_ref_t mc_traj_ref(const mc_traj_t *tr)
{
    mc_ref_t r;
    switch (tr->kind) {
    case MC_TRAJ_MOVE:
        r = quintic(tr);
        break;
    case MC_TRAJ_SINE:
        r = raised_cosine(tr);
        break;
    case MC_TRAJ_HOLD:
    default:
        r.theta_rad = tr->theta0_rad;
        r.omega_rad_s = 0.0f;
        r.alpha_rad_s2 = 0.0f;
        break;
    }
    return r;
}

void mc_traj_advance(mc_traj_t *tr)
{
    mc_traj_clock_advance(&tr->clk);
    if (tr->kind != MC_TRAJ_SINE) {
        return;
    }
    /* The phase of the tick that was (the clock does not touch it). */
    const float sn = tr->sin_a + tr->dsin;
    const float cs = tr->cos_a + tr->dcos;
    /* Below MC_TRAJ_ROTATE_MIN_TICKS a period's 15 rotations between
     * anchors turn the phase by up to half a turn: the increments are then
     * as large as sin and cos and their rounding adds up (8e-7 at N = 11),
     * so a short period takes sinf/cosf every tick, as before the rotation. */
    if (((tr->clk.phase_tick & (MC_TRAJ_ANCHOR_TICKS - 1u)) == 0u) ||
        (tr->clk.duration_ticks < MC_TRAJ_ROTATE_MIN_TICKS)) {
        /* Anchor (and every period's start, phase 0): sinf/cosf. */
        sincos_turn(tr->clk.phase_tick, tr->clk.duration_ticks, &tr->sin_a, &tr->cos_a);
        tr->dsin = 0.0f;
        tr->dcos = 0.0f;
    } else {
        /* Rotation by 2 pi / N as increments to the anchor: sin' = sin +
         * (rot_s cos - rot_h sin), cos' = cos - (rot_h cos + rot_s sin).
         * With N >= MC_TRAJ_ROTATE_MIN_TICKS the increments stay below
         * 0.4, so their rounding is a fraction of an ulp of sin and cos;
         * the anchor's own digits are not touched. */
        tr->dsin += (tr->rot_s * cs) - (tr->rot_h * sn);
        tr->dcos -= (tr->rot_h * cs) + (tr->rot_s * sn);
    }
}

mc_ref_t mc_traj_step(mc_traj_t *tr)
{
    const mc_ref_t r = mc_traj_ref(tr);
    mc_traj_advance(tr);
    return r;
}

int mc_traj_done(const mc_traj_t *tr)
{
    return mc_traj_clock_done(&tr->clk, tr->kind);
}
