/* SPDX-License-Identifier: MIT */
/*
 * sim_internal.h - the pieces of the closed-loop harness shared by its
 * files (not an interface for other programs; sim.h is):
 *   sim_opts.c    option defaults, names, the multi-segment move
 *   sim_config.c  options -> the float and fixed configurations and the plant
 *   sim_drive.c   the drive adapter (either arithmetic) and the command generator
 *   sim_dref.c    the double-precision reference pipeline (lockstep) and the
 *                 double trajectory (u_req_max_v)
 *   sim.c         the run loop
 *   sim_json.c    JSON output
 * The per-tick accessors are static inline here so the run loop stays one
 * straight pipeline without calls across files.
 */
#ifndef SIM_INTERNAL_H
#define SIM_INTERNAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "hal_host.h"
#include "mc_drive.h"
#include "rh8d_plant.h"
#include "rsmc_ref.h"
#include "sim.h"

#define SIM_TICK_S 1.0e-3
#define SIM_PI 3.14159265358979323846
#define SIM_DAC_LSB_V (20.0 / 65536.0)

/* The multi-segment move: at each start tick the harness commands a new
 * move from where the reference stands (as a CAN move command would), so
 * moves start from rest, reverse, and differ in length and speed. Targets
 * are in units of the amplitude; durations in units of --move-time. */
typedef struct {
    uint32_t start_tick;
    double target;
    double duration;
} sim_segment_t;
#define SIM_MULTI_SEGMENTS 4u
extern const sim_segment_t sim_multi_segments[SIM_MULTI_SEGMENTS];

/* Copy msg into err (if err is not NULL). */
void sim_set_err(char *err, size_t errlen, const char *msg);

/* Validate the options and build the configuration of both paths and the
 * plant's parameters (sim_config.c). */
int sim_make_config(const sim_opts_t *o, bool need_fixed, mc_config_t *cfg, mcq_config_t *qcfg,
                    plant_params_t *pp, char *err, size_t errlen);

/* The drive under test (firmware/app/mc_drive.h), either arithmetic. */
typedef struct {
    sim_arith_t arith;
    double rad_per_count;
    mc_drive_t d;
} sim_drive_t;

/* What a tick did, in SI units and doubles. */
typedef struct {
    int32_t enc_counts;
    double theta_ref_rad;
    double theta_meas_rad;
    double omega_est_rad_s;
    double u_v;             /* clamped, before DAC coding */
    double s_rad_s;
    uint16_t dac_code;
} sim_tel_t;

mc_status_t sim_drive_init(sim_drive_t *d, sim_arith_t arith, const mc_config_t *cfg,
                           const mcq_config_t *qcfg);
mc_status_t sim_drive_start(sim_drive_t *d);
void sim_drive_set_cmd_timeout(sim_drive_t *d, uint32_t ticks);
/* A new move from where the drive's reference stands, to target_rad in dur_s. */
void sim_drive_segment(sim_drive_t *d, uint32_t k, double target_rad, double dur_s);

static inline hal_tick_fn_t sim_drive_tick_fn(const sim_drive_t *d)
{
    (void)d;
    return mc_drive_tick;
}

static inline void *sim_drive_ctx(sim_drive_t *d)
{
    return &d->d;
}

/* The part of sim_drive_tel a plain run scores (counts, u, omega): the
 * others are converted only where a CSV or the lockstep reads them. */
static inline void sim_drive_tel_core_as(const sim_drive_t *d, sim_tel_t *t, sim_arith_t arith)
{
    const mc_kernel_t *k = MC_DRIVE_KERNEL(&d->d);
    if (arith == SIM_ARITH_FIXED) {
        const mcq_pipe_tel_t *q = &k->q.tel;
        t->enc_counts = q->enc_counts;
        t->omega_est_rad_s = (double)q->omega_est_q8 / 256.0 * d->rad_per_count;
        t->u_v = (double)q->u_q24 / 16777216.0;
    } else {
        const mc_pipe_tel_t *f = &k->f.tel;
        t->enc_counts = f->enc_counts;
        t->omega_est_rad_s = (double)f->omega_est_rad_s;
        t->u_v = (double)f->u_v;
    }
}

/* sim_drive_tel_core_as on the float path with the kernel given: the
 * drive's kbuf[active], which stays while no spare kernel is committed
 * (host_sim's plain loop takes it once: the host prepares no spare during
 * a plain run, and only a prepare, never the tick, makes one ready). */
static inline void sim_drive_tel_core_fk(const mc_kernel_t *k, sim_tel_t *t)
{
    const mc_pipe_tel_t *f = &k->f.tel;
    t->enc_counts = f->enc_counts;
    t->omega_est_rad_s = (double)f->omega_est_rad_s;
    t->u_v = (double)f->u_v;
}

/* sim_drive_tel_core_as for d's own arithmetic (the plain loop passes the
 * arithmetic as a constant where it is fixed for the run). */
static inline void sim_drive_tel_core(const sim_drive_t *d, sim_tel_t *t)
{
    sim_drive_tel_core_as(d, t, d->arith);
}

/* The voltage DAC code `code` produces: mc_out_dac_volts (firmware/core
 * /mc_out.c) to the bit, inline for the plain loop's every tick
 * (test_sim_dac_volts checks all 65,536 codes against it). Its float
 * arithmetic is exact ((code - 32768) 5 has at most 18 bits and 20/65536
 * is 5 2^-14), so the double product of the integer is the same value in
 * one conversion fewer. */
static inline double sim_dac_volts(uint16_t code)
{
    return (double)((int32_t)code - 32768) * (20.0 / 65536.0);
}

/* Everything the tick did (sim_drive_tel_core and the rest). */
static inline void sim_drive_tel(const sim_drive_t *d, sim_tel_t *t)
{
    sim_drive_tel_core(d, t);
    const mc_kernel_t *k = MC_DRIVE_KERNEL(&d->d);
    if (d->arith == SIM_ARITH_FIXED) {
        const mcq_pipe_tel_t *q = &k->q.tel;
        t->theta_ref_rad = (double)q->theta_ref_q16 / 65536.0 * d->rad_per_count;
        t->theta_meas_rad = (double)q->enc_counts * d->rad_per_count;
        t->s_rad_s = (double)q->s_q16 / 65536.0 * d->rad_per_count;
        t->dac_code = q->dac_code;
    } else {
        const mc_pipe_tel_t *f = &k->f.tel;
        t->theta_ref_rad = (double)f->theta_ref_rad;
        t->theta_meas_rad = (double)f->theta_meas_rad;
        t->s_rad_s = (double)f->s_rad_s;
        t->dac_code = f->dac_code;
    }
}

static inline void sim_drive_set_host_alive(sim_drive_t *d, bool alive)
{
    d->d.host_alive = alive;
}

static inline uint16_t sim_drive_latched(const sim_drive_t *d)
{
    return mc_drive_latched(&d->d);
}

static inline bool sim_drive_ramping(const sim_drive_t *d)
{
    return mc_drive_state(&d->d) == MC_SUP_RAMPING;
}

/* The commanded trajectory: what the host asked for, generated by its own
 * instance of the drive's trajectory law in the drive's arithmetic (so a
 * healthy run scores exactly as against the drive's reference), but not
 * stopped when the drive faults and freezes its own. */
typedef struct {
    sim_arith_t arith;
    double rad_per_count;
    mc_traj_t f;
    mcq_traj_t q;
    int64_t last_q16;
    double last_rad;
    bool synced;    /* the last sim_cmd_follow took the drive's value and no
                       segment was commanded since: still the drive's state */
    uint32_t lag;   /* float, synced: f is the drive's state before the tick
                       after this many mc_traj_advance (sim_cmd_catch_up) */
} sim_cmd_t;

/* Bring f up to the drive's state (the advances it lags by, on the very
 * state the drive advanced, so the same bits as a copy). */
void sim_cmd_catch_up(sim_cmd_t *c);

mc_status_t sim_cmd_init(sim_cmd_t *c, const sim_drive_t *d, const mc_config_t *cfg,
                         const mcq_config_t *qcfg, int32_t counts0);
/* A move command from where the commanded reference stands. */
void sim_cmd_segment(sim_cmd_t *c, uint32_t k, double target_rad, double dur_s);

/* This tick's commanded angle, then advance one tick. */
static inline double sim_cmd_step(sim_cmd_t *c)
{
    if (c->arith == SIM_ARITH_FIXED) {
        const mcq_ref_t r = mcq_traj_step(&c->q);
        c->last_q16 = r.theta_q16;
        c->last_rad = (double)r.theta_q16 / 65536.0 * c->rad_per_count;
        return c->last_rad;
    }
    const mc_ref_t r = mc_traj_step(&c->f);
    c->last_rad = (double)r.theta_rad;
    return c->last_rad;
}

/* Before the drive's tick: whether the command generator stands in the
 * very state of the drive's own trajectory (byte for byte). */
static inline bool sim_cmd_same(const sim_cmd_t *c, const sim_drive_t *d)
{
    if (c->synced) {
        return true;
    }
    /* not synced: lag is 0 (sim_cmd_follow catches up before it clears synced) */
    const mc_kernel_t *k = MC_DRIVE_KERNEL(&d->d);
    return (c->arith == SIM_ARITH_FIXED) ? memcmp(&c->q, &k->q.traj, sizeof c->q) == 0
                                         : memcmp(&c->f, &k->f.traj, sizeof c->f) == 0;
}

/* After the drive's tick: sim_cmd_step's value, taken from the drive where
 * that is exact. When the two stood in the same state before the tick
 * (same_before) and the drive's trajectory now stands where one clock tick
 * takes the generator, the drive evaluated the same law on the same state
 * this tick, so its reference is the commanded one; the generator only
 * advances its clock (the sine's sinf/cosf and the quintic not twice per
 * tick: host_sim's cost, tools/bench_sim.sh). Otherwise (a fault froze or
 * replaced the drive's trajectory) the generator evaluates its own. */
/* sim_cmd_follow's general case (sim_drive.c): the fixed path, the tick
 * from 0, a fault, a restart, the generator's own evaluation. */
double sim_cmd_follow_rest(sim_cmd_t *c, const sim_drive_t *d, bool same_before);

#if defined(__GNUC__)
#define SIM_CMD_INLINE __attribute__((always_inline))
#else
#define SIM_CMD_INLINE
#endif

/* Float, same state before the tick: the drive's trajectory stands one
 * clock tick past the generator's (its tick is f's plus the lag), from
 * tick 1 on, where the tick alone proves one advance and no restart
 * (sim_cmd_follow_rest explains tick 0). The one test both paths use. */
static inline bool sim_cmd_f_one_on(const sim_cmd_t *c, const mc_traj_t *t)
{
    const uint32_t vt = c->f.clk.tick + c->lag;
    return (vt - 1u < UINT32_MAX - 1u) && (t->clk.tick == vt + 1u); /* 1 <= vt < MAX */
}

/* The float path's every tick inline (sim_cmd_follow_rest's first case
 * from tick 1 on, the same test); the rest out of line. */
SIM_CMD_INLINE static inline double sim_cmd_follow_as(sim_cmd_t *c, const sim_drive_t *d,
                                                      bool same_before, sim_arith_t arith)
{
    if (same_before && arith != SIM_ARITH_FIXED) {
        const mc_kernel_t *k = MC_DRIVE_KERNEL(&d->d);
        if (sim_cmd_f_one_on(c, &k->f.traj)) {
            c->lag++;
            c->synced = true;
            c->last_rad = (double)k->f.tel.theta_ref_rad;
            return c->last_rad;
        }
    }
    return sim_cmd_follow_rest(c, d, same_before);
}

/* The float generator's per-tick state where a loop can keep it in
 * registers (host_sim's plain loop): vt = f.clk.tick + lag (f does not
 * move while it lags) and synced. sim_cmd_fast_store puts it back before
 * anything else reads c. */
typedef struct {
    uint32_t vt;
    bool synced;
} sim_cmd_fast_t;

static inline void sim_cmd_fast_load(const sim_cmd_t *c, sim_cmd_fast_t *s)
{
    s->vt = c->f.clk.tick + c->lag;
    s->synced = c->synced;
}

static inline void sim_cmd_fast_store(sim_cmd_t *c, const sim_cmd_fast_t *s)
{
    c->lag = s->vt - c->f.clk.tick;
    c->synced = s->synced;
}

/* sim_cmd_fast_follow's rare case out of line (sim_drive.c): store s,
 * sim_cmd_follow_rest, load s. */
double sim_cmd_fast_rest(sim_cmd_t *c, sim_cmd_fast_t *s, const sim_drive_t *d,
                         bool same_before);

/* sim_cmd_same and sim_cmd_follow_as (float) on that state, with the
 * drive's kernel k (sim_drive_tel_core_fk): the same tests in the same
 * order, the same result; the rare cases store it, run the out-of-line
 * code and load it again. */
SIM_CMD_INLINE static inline bool sim_cmd_fast_same(sim_cmd_t *c, const sim_cmd_fast_t *s,
                                                    const sim_drive_t *d)
{
    return s->synced || sim_cmd_same(c, d); /* not synced: c is stored (lag 0) */
}

SIM_CMD_INLINE static inline double sim_cmd_fast_follow(sim_cmd_t *c, sim_cmd_fast_t *s,
                                                        const mc_kernel_t *k,
                                                        const sim_drive_t *d, bool same_before)
{
    const uint32_t vt = s->vt;
    if (same_before && (vt - 1u < UINT32_MAX - 1u) && (k->f.traj.clk.tick == vt + 1u)) {
        s->vt = vt + 1u; /* sim_cmd_f_one_on: lag + 1 */
        s->synced = true;
        c->last_rad = (double)k->f.tel.theta_ref_rad;
        return c->last_rad;
    }
    return sim_cmd_fast_rest(c, s, d, same_before);
}

/* sim_cmd_follow_as for the generator's own arithmetic. */
SIM_CMD_INLINE static inline double sim_cmd_follow(sim_cmd_t *c, const sim_drive_t *d,
                                                   bool same_before)
{
    return sim_cmd_follow_as(c, d, same_before, c->arith);
}

/* Double-precision evaluation of the same pipeline (mc_vel, mc_traj,
 * mc_smc, clamp) from the configured physical values, for the lockstep
 * comparison: the reference both arithmetics are measured against. */
typedef struct {
    double rpc, alpha, omega, lambda, k_eq, rho, gamma, u_lim;
    double theta0, amp, dur_s;
    double last_ref_rad;
    bool pid;
    double kp_pos, kffa, kffv, kpvel, kit, integ;
    /* Robust mode (mc_rsmc.c in double). */
    bool rob;
    rsmc_ref_t robust;
    uint32_t n, tick;
    int32_t prev;
    bool primed;
    mc_traj_kind_t kind;
} sim_dref_t;

void sim_dref_init(sim_dref_t *r, const mcq_config_t *q, int32_t counts0);
void sim_dref_tick(sim_dref_t *r, int32_t counts, double *u_v);
void sim_dref_segment(sim_dref_t *r, uint32_t k, double target_rad, double dur_s);

/* Peak voltage the real plant pp needs to follow o's commanded trajectory
 * over n ticks (metrics_u_req_v at every tick, double trajectory). */
double sim_u_req_max_v(const sim_opts_t *o, const plant_params_t *pp, uint32_t n);

#endif /* SIM_INTERNAL_H */
