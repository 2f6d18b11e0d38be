#include "mcq_app.h"

#include <stddef.h>
#include "hal.h"
#include "mc_out.h"
#include "mcq_out.h"

mc_status_t mcq_app_init(mcq_app_t *app, const mcq_config_t *cfg)
{
    if (app == NULL) {
        return MC_ERR_NULL;
    }
    mc_status_t st = mcq_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    mcq_app_t fresh = {0};
    fresh.cfg = *cfg;
    st = mcq_vel_init(&fresh.vel, cfg);
    if (st == MC_OK) {
        st = mcq_traj_init(&fresh.traj, cfg, 0);
    }
    if (st == MC_OK) {
        st = mcq_smc_init(&fresh.smc, cfg);
    }
    if (st == MC_OK) {
        st = mcq_pid_init(&fresh.pid, cfg);
    }
    if (st == MC_OK) {
        st = mcq_rsmc_init(&fresh.rsmc, cfg);
    }
    if (st != MC_OK) {
        return st;
    }
    fresh.u_limit_q24 = mcq_mv_to_q24(cfg->u_limit_mv);
    fresh.tel.dac_code = (uint16_t)MC_DAC_CODE_ZERO;
    *app = fresh;
    return MC_OK;
}

mc_status_t mcq_app_start(mcq_app_t *app)
{
    if (app == NULL) {
        return MC_ERR_NULL;
    }
    const int32_t c = hal_enc_read_counts();
    const mc_status_t st = mcq_traj_init(&app->traj, &app->cfg, c);
    if (st != MC_OK) {
        return st;
    }
    mcq_vel_reset(&app->vel);
    mcq_smc_reset(&app->smc);
    mcq_pid_reset(&app->pid);
    mcq_rsmc_reset(&app->rsmc);
    app->running = true;
    hal_amp_enable(true);
    return MC_OK;
}

void mcq_app_stop(mcq_app_t *app)
{
    if (app == NULL) {
        return;
    }
    app->running = false;
    hal_dac_write_code((uint16_t)MC_DAC_CODE_ZERO);
    hal_amp_enable(false);
}

void mcq_app_tick(void *ctx)
{
    mcq_app_t *app = (mcq_app_t *)ctx;
    mcq_app_telemetry_t *tel = &app->tel;

    tel->enc_counts = hal_enc_read_counts();
    tel->omega_est_q8 = mcq_vel_step(&app->vel, tel->enc_counts);

    if (!app->running) {
        tel->u_cmd_q24 = 0;
        tel->u_q24 = 0;
        tel->s_q16 = 0;
        tel->dac_code = (uint16_t)MC_DAC_CODE_ZERO;
        hal_dac_write_code(tel->dac_code);
        app->ticks++;
        return;
    }

    const mcq_ref_t ref = mcq_traj_step(&app->traj);
    tel->theta_ref_q16 = ref.theta_q16;
    tel->omega_ref_q8 = ref.omega_q8;

    const mcq_ctrl_in_t in = {
        .theta_ref_q16 = ref.theta_q16,
        .omega_ref_q8 = ref.omega_q8,
        .alpha_ref_q4 = ref.alpha_q4,
        .theta_meas_counts = tel->enc_counts,
        .omega_est_q8 = tel->omega_est_q8,
    };
    mcq_ctrl_out_t out;
    switch (app->cfg.ctrl_mode) {
    case MC_CTRL_ROBUST:
        out = mcq_rsmc_step(&app->rsmc, &in);
        break;
    case MC_CTRL_PID:
        out = mcq_pid_step(&app->pid, &in);
        break;
    case MC_CTRL_PAPER:
    default:
        out = mcq_smc_step(&app->smc, &in);
        break;
    }
    tel->u_cmd_q24 = out.u_q24;
    tel->s_q16 = out.s_q16;
    tel->u_q24 = mcq_out_clamp_q24(out.u_q24, app->u_limit_q24);
    tel->dac_code = mcq_out_dac_code(tel->u_q24);
    hal_dac_write_code(tel->dac_code);
    app->ticks++;
}
