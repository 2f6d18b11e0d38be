/* SPDX-License-Identifier: MIT */
/* mc_drive.c - the drive application behind one API for both arithmetics; contract in mc_drive.h. */
#include "mc_drive.h"

#include <stddef.h>
#include <string.h>
#include "hal.h"
#include "mc_assert.h"
#include "mc_out.h"

const char *mc_arith_name(mc_arith_t a)
{
    return (a == MC_ARITH_FIXED) ? "fixed" : "float";
}

static bool arith_ok(mc_arith_t a)
{
    return ((a == MC_ARITH_FLOAT) && (MC_HAVE_FLOAT != 0)) ||
           ((a == MC_ARITH_FIXED) && (MC_HAVE_FIXED != 0));
}

void mc_drive_cfg_default(mc_drive_cfg_t *cfg, mc_arith_t arith)
{
    cfg->arith = arith;
#if MC_HAVE_FLOAT
    mc_config_default(&cfg->f);
#endif
#if MC_HAVE_FIXED
    mcq_config_default(&cfg->q);
#endif
}

static uint32_t cfg_counts_per_rev(const mc_drive_cfg_t *cfg)
{
    return MC_ARITH_CALL(cfg, cfg->f.enc_counts_per_rev, cfg->q.enc_counts_per_rev);
}

/* The boundary check and every gain, into k. */
static mc_status_t build(mc_kernel_t *k, const mc_drive_cfg_t *cfg, const mc_sup_limits_t *lim)
{
    mc_status_t st = MC_ARITH_CALL(cfg, mc_config_validate(&cfg->f), mcq_config_validate(&cfg->q));
    if (st == MC_OK) {
        st = MC_ARITH_CALL(cfg, mc_pipe_init(&k->f, &cfg->f, lim),
                           mcq_pipe_init(&k->q, &cfg->q, lim));
    }
    return st;
}

static bool kernel_ramp_ok(const mc_drive_t *d, const mc_kernel_t *k)
{
    (void)d; /* read only where the build has both arithmetics */
    return MC_ARITH_CALL(d, k->f.ramp_v_per_tick > 0.0f, k->q.ramp_q24_per_tick > 0);
}

mc_status_t mc_drive_init(mc_drive_t *d, const mc_drive_cfg_t *cfg)
{
    if ((d == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    if (!arith_ok(cfg->arith)) {
        return MC_ERR_RANGE;
    }
    (void)memset(d, 0, sizeof(*d));
    d->arith = cfg->arith;
    mc_sup_limits_default(&d->lim, cfg_counts_per_rev(cfg));
    mc_status_t st = build(&d->kbuf[0], cfg, &d->lim);
    if (st == MC_OK) {
        st = mc_sup_init(&d->sup, &d->lim);
    }
    d->active = 0u;
    d->ramp_ok = kernel_ramp_ok(d, &d->kbuf[0]);
    d->out.dac_code = (uint16_t)MC_DAC_CODE_ZERO;
    return st;
}

mc_status_t mc_drive_prepare(mc_drive_t *d, const mc_drive_cfg_t *cfg)
{
    if ((d == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    if (cfg->arith != d->arith) {
        return MC_ERR_RANGE;
    }
    /* BUILDING first: from here on the tick leaves the spare (and
     * d->active) alone, so the spare found below is not the kernel it runs. */
    d->spare = MC_DRIVE_SPARE_BUILDING;
    mc_kernel_t *spare = &d->kbuf[(d->active == 0u) ? 1u : 0u];
    const mc_status_t st = build(spare, cfg, &d->lim);
    /* READY only after the spare is complete in memory: build() calls into
     * other translation units, so the compiler cannot sink its stores below
     * this volatile store (the images are built without LTO), and on one
     * core the tick runs between this function's instructions, never
     * beside them, so no hardware fence is needed. */
    d->spare = (st == MC_OK) ? MC_DRIVE_SPARE_READY : MC_DRIVE_SPARE_FREE;
    return st;
}

bool mc_drive_busy(const mc_drive_t *d)
{
    return d->spare == MC_DRIVE_SPARE_BUILDING;
}

static bool is_running(const mc_drive_t *d)
{
    return (d->sup.sm.state == MC_SUP_RUNNING) || (d->sup.sm.state == MC_SUP_RAMPING);
}

void mc_drive_commit(mc_drive_t *d)
{
    const uint8_t sp = d->spare;
    if ((sp != MC_DRIVE_SPARE_READY) && (sp != MC_DRIVE_SPARE_LIVE)) {
        return;
    }
    const uint8_t other = (d->active == 0u) ? 1u : 0u;
    mc_kernel_t *cur = MC_DRIVE_KERNEL(d);
    mc_kernel_t *spare = &d->kbuf[other];
    if (!is_running(d)) {
        d->active = other;
        d->ramp_ok = kernel_ramp_ok(d, spare);
        d->spare = MC_DRIVE_SPARE_FREE;
    } else if (sp == MC_DRIVE_SPARE_READY) {
        MC_ARITH_CALL(d, mc_pipe_take_live(&cur->f, &spare->f),
                      mcq_pipe_take_live(&cur->q, &spare->q));
        d->spare = MC_DRIVE_SPARE_LIVE;
    } else {
        /* live part already taken: the whole kernel at the next stop */
    }
}

mc_status_t mc_drive_set_limits(mc_drive_t *d, const mc_sup_limits_t *lim)
{
    if ((d == NULL) || (lim == NULL)) {
        return MC_ERR_NULL;
    }
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    const uint32_t cpr = MC_ARITH_CALL(d, 0u, k->q.cpr);
    (void)cpr;
    mc_status_t st = MC_ARITH_CALL(d, mc_supchk_init(&k->f.chk, lim),
                                   mcq_supchk_init(&k->q.chk, lim, cpr));
    if (st == MC_OK) {
        st = mc_sup_set_limits(&d->sup, lim);
        d->lim = *lim;
    }
    return st;
}

void mc_drive_set_cmd_timeout(mc_drive_t *d, uint32_t ticks)
{
    d->lim.cmd_timeout_ticks = ticks;
    d->sup.cmd_timeout_ticks = ticks;
}

mc_status_t mc_drive_start(mc_drive_t *d)
{
    if (d == NULL) {
        return MC_ERR_NULL;
    }
    if ((d->sup.sm.state == MC_SUP_FAULT) || (d->sup.sm.state == MC_SUP_RAMPING)) {
        return MC_ERR_STATE;
    }
    if (d->sup.sm.state != MC_SUP_RUNNING) {
        mc_drive_commit(d); /* stopped: a prepared kernel goes in now */
    }
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    const int32_t c = hal_enc_read_counts();
    const mc_status_t st = MC_ARITH_CALL(d, mc_pipe_start(&k->f, c), mcq_pipe_start(&k->q, c));
    if (st != MC_OK) {
        return st;
    }
    (void)mc_supsm_enable(&d->sup.sm); /* from DISABLED; already READY/RUNNING is fine */
    (void)mc_supsm_stop(&d->sup.sm);   /* a restart while RUNNING goes through READY */
    if (mc_sup_start(&d->sup) != MC_OK) {
        return MC_ERR_STATE;
    }
    d->amp_on = true;
    hal_amp_enable(true);
    return MC_OK;
}

void mc_drive_stop(mc_drive_t *d)
{
    if (d == NULL) {
        return;
    }
    (void)mc_supsm_disable(&d->sup.sm);
    d->amp_on = false;
    hal_dac_write_code((uint16_t)MC_DAC_CODE_ZERO);
    hal_amp_enable(false);
}

mc_status_t mc_drive_clear_fault(mc_drive_t *d)
{
    return (d == NULL) ? MC_ERR_NULL : mc_supsm_clear(&d->sup.sm);
}

void mc_drive_raise(mc_drive_t *d, uint16_t faults)
{
    mc_supsm_raise(&d->sup.sm, faults);
}

mc_status_t mc_drive_move(mc_drive_t *d, int32_t target_urad, uint32_t duration_ms)
{
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    return MC_ARITH_CALL(d, mc_pipe_move(&k->f, target_urad, duration_ms),
                         mcq_pipe_move(&k->q, target_urad, duration_ms));
}

mc_status_t mc_drive_hold(mc_drive_t *d, int32_t theta_urad)
{
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    return MC_ARITH_CALL(d, mc_pipe_hold(&k->f, theta_urad), mcq_pipe_hold(&k->q, theta_urad));
}

void mc_drive_hold_start(mc_drive_t *d)
{
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    MC_ARITH_CALL(d, mc_pipe_hold_start(&k->f), mcq_pipe_hold_start(&k->q));
}

/* The step's body, inlined into mc_drive_tick: one frame less on the
 * tick's stack path (tools/check.d/20-mcu.sh). */
/* The tick's four inputs (encoder, amplifier fault line, overruns, host
 * heard) are in d->sup_in already: the tick reads the HAL straight into it
 * (one copy less per tick, tools/bench_pil.sh). */
__attribute__((always_inline)) static inline mc_drive_out_t drive_step(mc_drive_t *d)
{
    mc_drive_commit(d);
    mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    mc_sup_in_t *s = &d->sup_in;
    const mc_sup_state_t before = d->sup.sm.state;
    const bool was_running = before == MC_SUP_RUNNING;
    bool driven_hard = false;
    const uint16_t numeric =
        MC_ARITH_CALL(d, mc_pipe_step(&k->f, s->enc_counts, was_running, &driven_hard),
                      mcq_pipe_step(&k->q, s->enc_counts, was_running, &driven_hard));
    s->param_corrupt = false; /* raised once at boot by whoever loads the record */
    s->numeric = numeric;
    s->driven_hard = driven_hard;
    s->ramp_ok = d->ramp_ok;
    d->faults_new = mc_sup_check(&d->sup, s);
    const mc_sup_state_t st = d->sup.sm.state;
    if (was_running && (st != MC_SUP_RUNNING)) {
        d->fault_tick = d->ticks;
    }
    const bool ramp_begin = (st == MC_SUP_RAMPING) && (before != MC_SUP_RAMPING);
    bool ramp_done = false;
    d->out.dac_code = MC_ARITH_CALL(d, mc_pipe_output(&k->f, st, ramp_begin, &ramp_done),
                                    mcq_pipe_output(&k->q, st, ramp_begin, &ramp_done));
    if (ramp_done) {
        mc_supsm_ramp_done(&d->sup.sm);
    }
    d->out.amp_on = d->amp_on && mc_supsm_amp_allowed(&d->sup.sm);
    d->ticks++;
    return d->out;
}

mc_drive_out_t mc_drive_step(mc_drive_t *d, const mc_drive_in_t *in)
{
    mc_sup_in_t *s = &d->sup_in;
    s->enc_counts = in->enc_counts;
    s->amp_fault_line = in->amp_fault_line;
    s->overruns = in->overruns;
    s->host_alive = in->host_alive;
    return drive_step(d);
}

void mc_drive_tick(void *ctx)
{
    mc_drive_t *d = (mc_drive_t *)ctx;
    MC_ASSERT(d != NULL);
    mc_sup_in_t *s = &d->sup_in;
    s->enc_counts = hal_enc_read_counts();
    s->amp_fault_line = hal_amp_fault();
    s->overruns = hal_tick_overruns();
    s->host_alive = d->host_alive;
    d->host_alive = false;
    const mc_drive_out_t out = drive_step(d);
    if (out.amp_on != d->amp_on) {
        /* off before the DAC is written, as the reaction requires */
        d->amp_on = out.amp_on;
        hal_amp_enable(out.amp_on);
    }
    hal_dac_write_code(out.dac_code);
}

mc_sup_state_t mc_drive_state(const mc_drive_t *d)
{
    return d->sup.sm.state;
}

uint16_t mc_drive_latched(const mc_drive_t *d)
{
    return d->sup.sm.latched;
}

uint16_t mc_drive_dac_code(const mc_drive_t *d)
{
    return d->out.dac_code;
}
