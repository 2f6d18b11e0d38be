#include "mc_app.h"

#include <stddef.h>
#include "hal.h"
#include "mc_out.h"

mc_status_t mc_app_init(mc_app_t *app, const mc_config_t *cfg)
{
    if (app == NULL) {
        return MC_ERR_NULL;
    }
    mc_status_t st = mc_config_validate(cfg);
    if (st != MC_OK) {
        return st;
    }
    mc_app_t fresh = {0};
    fresh.cfg = *cfg;
    st = mc_vel_init(&fresh.vel, cfg);
    if (st == MC_OK) {
        st = mc_traj_init(&fresh.traj, cfg, 0.0f);
    }
    if (st == MC_OK) {
        st = mc_smc_init(&fresh.smc, cfg);
    }
    if (st == MC_OK) {
        st = mc_rsmc_init(&fresh.rsmc, cfg);
    }
    if (st == MC_OK) {
        st = mc_pid_init(&fresh.pid, cfg);
    }
    if (st != MC_OK) {
        return st;
    }
    fresh.rad_per_count = MC_TWO_PI_F / (float)cfg->enc_counts_per_rev;
    fresh.tel.dac_code = (uint16_t)MC_DAC_CODE_ZERO;
    *app = fresh;
    return MC_OK;
}

mc_status_t mc_app_start(mc_app_t *app)
{
    if (app == NULL) {
        return MC_ERR_NULL;
    }
    const int32_t c = hal_enc_read_counts();
    const float theta0_rad = (float)c * app->rad_per_count;
    const mc_status_t st = mc_traj_init(&app->traj, &app->cfg, theta0_rad);
    if (st != MC_OK) {
        return st;
    }
    mc_vel_reset(&app->vel);
    mc_smc_reset(&app->smc);
    mc_rsmc_reset(&app->rsmc);
    mc_pid_reset(&app->pid);
    app->running = true;
    hal_amp_enable(true);
    return MC_OK;
}

void mc_app_stop(mc_app_t *app)
{
    if (app == NULL) {
        return;
    }
    app->running = false;
    hal_dac_write_code((uint16_t)MC_DAC_CODE_ZERO);
    hal_amp_enable(false);
}

void mc_app_tick(void *ctx)
{
    mc_app_t *app = (mc_app_t *)ctx;
    mc_app_telemetry_t *tel = &app->tel;

    tel->enc_counts = hal_enc_read_counts();
    tel->theta_meas_rad = (float)tel->enc_counts * app->rad_per_count;
    tel->omega_est_rad_s = mc_vel_step(&app->vel, tel->enc_counts);

    if (!app->running) {
        tel->u_cmd_v = 0.0f;
        tel->u_v = 0.0f;
        tel->s_rad_s = 0.0f;
        tel->dac_code = (uint16_t)MC_DAC_CODE_ZERO;
        hal_dac_write_code(tel->dac_code);
        app->ticks++;
        return;
    }

    const mc_ref_t ref = mc_traj_step(&app->traj);
    tel->theta_ref_rad = ref.theta_rad;
    tel->omega_ref_rad_s = ref.omega_rad_s;

    const mc_ctrl_in_t in = {
        .theta_ref_rad = ref.theta_rad,
        .omega_ref_rad_s = ref.omega_rad_s,
        .alpha_ref_rad_s2 = ref.alpha_rad_s2,
        .theta_meas_rad = tel->theta_meas_rad,
        .omega_est_rad_s = tel->omega_est_rad_s,
    };
    mc_ctrl_out_t out;
    switch (app->cfg.ctrl_mode) {
    case MC_CTRL_ROBUST:
        out = mc_rsmc_step(&app->rsmc, &in);
        break;
    case MC_CTRL_PID:
        out = mc_pid_step(&app->pid, &in);
        break;
    case MC_CTRL_PAPER:
    default:
        out = mc_smc_step(&app->smc, &in);
        break;
    }
    tel->u_cmd_v = out.u_v;
    tel->s_rad_s = out.s_rad_s;
    tel->u_v = mc_out_clamp_v(out.u_v, app->cfg.u_limit_v);
    tel->dac_code = mc_out_dac_code(tel->u_v);
    hal_dac_write_code(tel->dac_code);
    app->ticks++;
}
