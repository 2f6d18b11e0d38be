/* SPDX-License-Identifier: MIT */
/*
 * mc_traj.h - reference trajectory generated in the firmware at 1 ms.
 *
 * MOVE: quintic rest-to-rest move from theta0 to theta0 + A in D seconds,
 *       theta* = theta0 + A (10 r^3 - 15 r^4 + 6 r^5), r = t/D, then holds.
 *       Position, velocity and acceleration are continuous (zero velocity
 *       and acceleration at both ends); peak velocity 1.875 A/D, peak
 *       acceleration 5.774 A/D^2.
 * SINE: theta* = theta0 + A (1 - cos(2 pi t / D)) / 2: a sinusoid of
 *       period D between theta0 and theta0 + A that starts at rest.
 * HOLD: theta* = theta0.
 * Time is the integer tick count of mc_traj_clock.h (shared with the
 * fixed-point twin), so a long run does not accumulate rounding; the sine
 * phase is the clock's tick modulo the period, its sin and cos a rotation
 * by 2 pi / N per tick re-anchored on sinf/cosf every MC_TRAJ_ANCHOR_TICKS
 * ticks, periods under MC_TRAJ_ROTATE_MIN_TICKS on sinf/cosf every tick
 * (the rotation's increments are kept apart from the anchor: worst error
 * 1.3e-7 over N = 1 .. 4000 and up to 3.6e6, where sinf/cosf every tick
 * gave 1.5e-7; docs/fixed_point.md, "Float-path numerics").
 */
#ifndef MC_TRAJ_H
#define MC_TRAJ_H

#include <stdint.h>
#include "mc_config.h"
#include "mc_traj_clock.h"

typedef struct {
    float theta_rad;
    float omega_rad_s;
    float alpha_rad_s2;
} mc_ref_t;

typedef struct {
    mc_traj_kind_t kind;
    float theta0_rad;
    float amplitude_rad;
    float inv_duration_s;   /* 1/D */
    mc_traj_clock_t clk;    /* tick, shared with the fixed-point twin */
    /* SINE: sin and cos of the phase 2 pi phase_tick / N as an exact anchor
     * (sincos at the last multiple of MC_TRAJ_ANCHOR_TICKS) plus the
     * rotation's increments since; the rotation by 2 pi / N per tick is
     * rot_s = sin(2 pi / N) and rot_h = 1 - cos(2 pi / N). */
    float sin_a;
    float cos_a;
    float dsin;
    float dcos;
    float rot_s;
    float rot_h;
} mc_traj_t;

/* The sine's phase is re-anchored on sinf/cosf every this many ticks (a
 * power of two) and at every period's start; in between it rotates. */
#define MC_TRAJ_ANCHOR_TICKS 16u
/* Periods shorter than this take sinf/cosf every tick (mc_traj_advance). */
#define MC_TRAJ_ROTATE_MIN_TICKS 256u

/* Configure from cfg (kind, amplitude, duration) starting at theta0_rad. */
mc_status_t mc_traj_init(mc_traj_t *tr, const mc_config_t *cfg, float theta0_rad);
/* Start a new segment of the given kind at theta0 (used by commands and
 * multi-segment moves); duration_s as in mc_config_t. */
mc_status_t mc_traj_start(mc_traj_t *tr, mc_traj_kind_t kind, float theta0_rad,
                          float amplitude_rad, float duration_s);
void mc_traj_reset(mc_traj_t *tr);
/* Reference at the current tick, then advance one tick. Cannot fail. */
mc_ref_t mc_traj_step(mc_traj_t *tr);
/* Advance one tick (the clock and the sine's phase), without evaluating. */
void mc_traj_advance(mc_traj_t *tr);
/* Reference at the current tick, without advancing (where a new command
 * starts from). Cannot fail. */
mc_ref_t mc_traj_ref(const mc_traj_t *tr);
/* 1 once a MOVE has reached its end (always 0 for SINE, 1 for HOLD). */
int mc_traj_done(const mc_traj_t *tr);

#endif /* MC_TRAJ_H */
