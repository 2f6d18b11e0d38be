/* SPDX-License-Identifier: MIT */
/* sim_drive.c - the application under test behind one interface for both
 * arithmetics, and the command generator the runs are scored against. */
#include <math.h>

#include "sim_internal.h"

mc_status_t sim_drive_init(sim_drive_t *d, sim_arith_t arith, const mc_config_t *cfg,
                           const mcq_config_t *qcfg)
{
    d->arith = arith;
    d->rad_per_count = 2.0 * SIM_PI / (double)cfg->enc_counts_per_rev;
    static mc_drive_cfg_t c; /* 300 bytes; one set-up at a time */
    c.arith = (arith == SIM_ARITH_FIXED) ? MC_ARITH_FIXED : MC_ARITH_FLOAT;
    c.f = *cfg;
    c.q = *qcfg;
    return mc_drive_init(&d->d, &c);
}

mc_status_t sim_drive_start(sim_drive_t *d)
{
    return mc_drive_start(&d->d);
}

void sim_drive_set_cmd_timeout(sim_drive_t *d, uint32_t ticks)
{
    mc_drive_set_cmd_timeout(&d->d, ticks);
}

/* A new move from where the reference stands (as a CAN move command
 * would start it), to target_rad in dur_s. */
void sim_drive_segment(sim_drive_t *d, uint32_t k, double target_rad, double dur_s)
{
    mc_kernel_t *kn = MC_DRIVE_KERNEL(&d->d);
    if (d->arith == SIM_ARITH_FIXED) {
        const int64_t from = (k == 0u) ? 0 : kn->q.tel.theta_ref_q16;
        const int64_t to = llround(target_rad / d->rad_per_count * 65536.0);
        (void)mcq_traj_start_q16(&kn->q.traj, MC_TRAJ_MOVE, from, to - from,
                                 (uint32_t)llround(dur_s * 1e3));
    } else {
        const float from = (k == 0u) ? 0.0f : kn->f.tel.theta_ref_rad;
        (void)mc_traj_start(&kn->f.traj, MC_TRAJ_MOVE, from, (float)target_rad - from,
                            (float)dur_s);
    }
}

mc_status_t sim_cmd_init(sim_cmd_t *c, const sim_drive_t *d, const mc_config_t *cfg,
                            const mcq_config_t *qcfg, int32_t counts0)
{
    c->arith = d->arith;
    c->rad_per_count = d->rad_per_count;
    c->last_rad = 0.0;
    c->last_q16 = 0;
    c->synced = false;
    c->lag = 0u;
    if (d->arith == SIM_ARITH_FIXED) {
        return mcq_traj_init(&c->q, qcfg, counts0);
    }
    /* mc_drive_start's theta0: counts times the kernel's float rad/count */
    return mc_traj_init(&c->f, cfg, (float)counts0 * MC_DRIVE_KERNEL(&d->d)->f.rad_per_count);
}


/* A move command from where the commanded reference stands (sim_drive_segment's
 * twin on the command side). */
void sim_cmd_segment(sim_cmd_t *c, uint32_t k, double target_rad, double dur_s)
{
    sim_cmd_catch_up(c);
    c->synced = false; /* compared again before the next tick */
    if (c->arith == SIM_ARITH_FIXED) {
        const int64_t from = (k == 0u) ? 0 : c->last_q16;
        const int64_t to = llround(target_rad / c->rad_per_count * 65536.0);
        (void)mcq_traj_start_q16(&c->q, MC_TRAJ_MOVE, from, to - from,
                                 (uint32_t)llround(dur_s * 1e3));
    } else {
        const float from = (k == 0u) ? 0.0f : (float)c->last_rad;
        (void)mc_traj_start(&c->f, MC_TRAJ_MOVE, from, (float)target_rad - from, (float)dur_s);
    }
}


void sim_cmd_catch_up(sim_cmd_t *c)
{
    for (; c->lag > 0u; --c->lag) {
        mc_traj_advance(&c->f);
    }
}

double sim_cmd_follow_rest(sim_cmd_t *c, const sim_drive_t *d, bool same_before)
{
    if (same_before) {
        const mc_kernel_t *k = MC_DRIVE_KERNEL(&d->d);
        if (c->arith == SIM_ARITH_FIXED) {
            mcq_traj_t next;
            memcpy(&next, &c->q, sizeof next); /* padding too: compared below */
            mcq_traj_advance(&next);
            if (memcmp(&next, &k->q.traj, sizeof next) == 0) {
                memcpy(&c->q, &next, sizeof next);
                c->synced = true;
                c->last_q16 = k->q.tel.theta_ref_q16;
                c->last_rad = (double)c->last_q16 / 65536.0 * c->rad_per_count;
                return c->last_rad;
            }
        } else {
            /* The float law's state is its parameters, its clock and the
             * sine's phase, all equal before the tick (same_before). The
             * tick one on (tick + 1) means mc_traj_advance ran once on that
             * state and nothing restarted it since: a restart sets tick 0
             * and one tick advances once at most, so from tick >= 1 the
             * tick alone proves it; from tick 0 a restart and one advance
             * would also give 1, so there the parameters and the period
             * are compared too. */
            /* The generator's state is not copied each tick: f lags the
             * drive's by c->lag advances (sim_cmd_catch_up replays them
             * when it is needed), and its tick is f's plus the lag (the
             * tick never saturated in between: vt != UINT32_MAX below).
             * Neither the parameters nor the period move with an advance,
             * so f's are the drive's. */
            const mc_traj_t *t = &k->f.traj;
            const uint32_t vt = c->f.clk.tick + c->lag;
            if (sim_cmd_f_one_on(c, t) ||
                ((vt == 0u) && (t->clk.tick == 1u) &&
                 (t->clk.duration_ticks == c->f.clk.duration_ticks) &&
                 (memcmp(&c->f, t, offsetof(mc_traj_t, clk)) == 0))) {
                c->lag++;
                c->synced = true;
                c->last_rad = (double)k->f.tel.theta_ref_rad;
                return c->last_rad;
            }
        }
    }
    if (c->lag != 0u) {
        sim_cmd_catch_up(c);
    }
    c->synced = false;
    return sim_cmd_step(c);
}

double sim_cmd_fast_rest(sim_cmd_t *c, sim_cmd_fast_t *s, const sim_drive_t *d,
                         bool same_before)
{
    sim_cmd_fast_store(c, s);
    const double r = sim_cmd_follow_rest(c, d, same_before);
    sim_cmd_fast_load(c, s);
    return r;
}
