#include "mc_app_can.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include "mc_out.h"

static void send(mc_app_can_t *ac, const hal_can_frame_t *f)
{
    if (hal_can_send(f) != HAL_OK) {
        ac->tx_dropped++;
    }
}

static void reject(mc_app_can_t *ac, mc_can_err_t code, uint32_t msg, uint32_t param)
{
    ac->rx_errors++;
    ac->last_error = (uint8_t)code;
    const mc_can_error_t e = {(uint8_t)code, (uint8_t)msg, (uint8_t)param,
                              (uint8_t)(ac->rx_errors & 0xFFu)};
    hal_can_frame_t f;
    mc_can_enc_error(&f, ac->node, &e);
    send(ac, &f);
}

static void accept(mc_app_can_t *ac, uint32_t msg, bool ack)
{
    ac->rx_ok++;
    ac->app->host_alive = true;
    if ((msg == (uint32_t)MC_CAN_MSG_HOST_HB) || (msg == (uint32_t)MC_CAN_MSG_SETPOINT)) {
        ac->host_streaming = true; /* arms the command timeout: host_watch() */
        ac->stream_quiet_ticks = 0u;
    }
    if (ack) {
        hal_can_frame_t f;
        mc_can_enc_ack(&f, ac->node, (uint8_t)msg);
        send(ac, &f);
    }
}

static uint32_t tel_div_for(float rate_hz)
{
    if (!(rate_hz >= 1.0f)) {
        return 0u;
    }
    const long d = lroundf(1000.0f / rate_hz);
    return (d < 1) ? 1u : (uint32_t)d;
}

/* The heartbeat view of the supervisor. */
static void sync_state(mc_app_can_t *ac)
{
    const mc_app_t *app = ac->app;
    switch (app->sup.sm.state) {
    case MC_SUP_RUNNING:
        ac->state = MC_CAN_STATE_ENABLED;
        break;
    case MC_SUP_READY:
        ac->state = MC_CAN_STATE_READY;
        break;
    case MC_SUP_FAULT:
        ac->state = app->ramping ? MC_CAN_STATE_RAMPING : MC_CAN_STATE_FAULT;
        break;
    case MC_SUP_DISABLED:
    default:
        ac->state = MC_CAN_STATE_DISABLED;
        break;
    }
    ac->faults = app->sup.sm.latched;
}

static bool is_running(const mc_app_can_t *ac)
{
    return (ac->app->sup.sm.state == MC_SUP_RUNNING) || ac->app->ramping;
}

/* The parameters the supervisor takes from the CAN set. The position
 * fault sits the following-error limit beyond pos_limit: a command within
 * pos_limit may be overshot by at most that before the following check
 * trips first. */
static void apply_sup_params(mc_app_can_t *ac, const mc_params_t *p)
{
    mc_sup_limits_t lim = ac->app->sup.lim;
    lim.cmd_timeout_ticks = (uint32_t)p->v[MC_CAN_P_CMD_TIMEOUT] * (1000u / MC_TICK_US);
    const float pos_rad = p->v[MC_CAN_P_POS_LIMIT] + lim.following_limit_rad;
    lim.pos_min_rad = -pos_rad;
    lim.pos_max_rad = pos_rad;
    (void)mc_app_set_sup_limits(ac->app, &lim);
    ac->app->ramp_v_per_tick = MC_APP_CAN_RAMP_V_PER_TICK;
}

/* mc_app_init for new parameters, keeping the supervisor (state, latched
 * faults, limits): a parameter write must not clear a fault. */
static mc_status_t rebuild(mc_app_can_t *ac, const mc_config_t *cfg)
{
    const mc_status_t st = mc_app_build(&ac->scratch, cfg);
    if (st == MC_OK) {
        ac->scratch.sup = ac->app->sup;
        *ac->app = ac->scratch;
    }
    return st;
}

mc_status_t mc_app_can_init(mc_app_can_t *ac, mc_app_t *app, const mc_config_t *cfg,
                            const mc_store_t *store)
{
    if ((ac == NULL) || (app == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    /* Built in place: *ac is too large for a copy on the stack. */
    (void)memset(ac, 0, sizeof(*ac));
    ac->app = app;
    ac->store = store;
    ac->param_src = mc_params_load(store, &ac->params);
    ac->cand_cfg = *cfg;
    mc_params_to_config(&ac->params, &ac->cand_cfg);
    mc_status_t st = mc_app_build(&ac->scratch, &ac->cand_cfg);
    if (st == MC_OK) {
        st = mc_config_check_combination(&ac->cand_cfg, ac->scratch.sup.lim.stale_u_v);
    }
    if ((st != MC_OK) && (ac->param_src == MC_CAN_PSRC_STORED)) {
        /* A stored set the core refuses (cannot happen with in-range values,
         * but the core's rules may tighten): fall back, and say so. */
        mc_params_default(&ac->params);
        ac->param_src = MC_CAN_PSRC_CORRUPT;
        ac->cand_cfg = *cfg;
        mc_params_to_config(&ac->params, &ac->cand_cfg);
        st = mc_app_build(&ac->scratch, &ac->cand_cfg);
    }
    if (st != MC_OK) {
        return st;
    }
    *app = ac->scratch;
    ac->node = (uint32_t)ac->params.v[MC_CAN_P_NODE_ID];
    ac->tel_div = tel_div_for(ac->params.v[MC_CAN_P_TEL_RATE]);
    ac->hb_count = MC_APP_CAN_HB_PERIOD_TICKS; /* first heartbeat at once */
    apply_sup_params(ac, &ac->params);
    (void)hal_can_set_node_filter(ac->node);
    if ((ac->param_src == MC_CAN_PSRC_CORRUPT) || (ac->param_src == MC_CAN_PSRC_UNREADABLE)) {
        mc_sup_raise(&app->sup, MC_FAULT_PARAM);
    }
    sync_state(ac);
    return MC_OK;
}

/* The reference the trajectory would give this tick, without advancing it. */
static float current_ref_rad(const mc_app_t *app)
{
    mc_traj_t copy = app->traj;
    return mc_traj_step(&copy).theta_rad;
}

static void do_enable(mc_app_can_t *ac, uint32_t msg)
{
    if (ac->state == MC_CAN_STATE_ENABLED) {
        accept(ac, msg, true);
        return;
    }
    if ((ac->state != MC_CAN_STATE_DISABLED) || hal_amp_fault() || ac->save_pending) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    if (ac->rebuild_pending) {
        /* rebuild builds in ac->scratch, so app's own cfg may be its input. */
        if (rebuild(ac, &ac->app->cfg) != MC_OK) {
            reject(ac, MC_CAN_ERR_STATE, msg, 0u);
            return;
        }
        ac->rebuild_pending = false;
    }
    if (mc_app_start(ac->app) != MC_OK) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    /* mc_app_start runs the configured trajectory; over CAN the drive holds
     * where it is until a MOVE or SETPOINT arrives. */
    (void)mc_traj_start(&ac->app->traj, MC_TRAJ_HOLD, ac->app->traj.theta0_rad, 0.0f, MC_TICK_S);
    sync_state(ac);
    accept(ac, msg, true);
}

static void do_disable(mc_app_can_t *ac, uint32_t msg)
{
    mc_app_stop(ac->app); /* ends a fault ramp too; a fault stays latched */
    sync_state(ac);
    accept(ac, msg, true);
}

static void do_clear(mc_app_can_t *ac, uint32_t msg)
{
    /* Not in FAULT there is nothing to clear: accepted as a no-op. */
    if (hal_amp_fault() ||
        ((ac->app->sup.sm.state == MC_SUP_FAULT) && (mc_app_clear_fault(ac->app) != MC_OK))) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    sync_state(ac);
    accept(ac, msg, true);
}

static void do_move(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    mc_can_move_t m;
    if (mc_can_dec_move(f, &m) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    /* Division, not a multiply by 1e-6f: 1000000 urad gives exactly 1 rad. */
    const float target_rad = (float)m.target_urad / 1.0e6f;
    const float dur_s = (float)m.duration_ms / 1000.0f;
    if ((fabsf(target_rad) > ac->params.v[MC_CAN_P_POS_LIMIT]) || (m.duration_ms == 0u)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (ac->state != MC_CAN_STATE_ENABLED) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    const float from_rad = current_ref_rad(ac->app);
    /* Refused up front when the tuning cannot follow it (it would lag and
     * stall or trip the following error). */
    if (mc_config_check_move(&ac->app->cfg, target_rad - from_rad, dur_s,
                             ac->app->sup.lim.following_limit_rad) != MC_OK) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (mc_traj_start(&ac->app->traj, MC_TRAJ_MOVE, from_rad, target_rad - from_rad, dur_s) !=
        MC_OK) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    accept(ac, msg, true);
}

static void do_setpoint(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    mc_can_setpoint_t m;
    if (mc_can_dec_setpoint(f, &m) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    const float theta_rad = (float)m.theta_urad / 1.0e6f;
    if (fabsf(theta_rad) > ac->params.v[MC_CAN_P_POS_LIMIT]) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (ac->state != MC_CAN_STATE_ENABLED) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    (void)mc_traj_start(&ac->app->traj, MC_TRAJ_HOLD, theta_rad, 0.0f, MC_TICK_S);
    accept(ac, msg, false);
}

static void reply_param(mc_app_can_t *ac, uint32_t id)
{
    const mc_can_param_val_t p = {(uint8_t)id, ac->params.v[id]};
    hal_can_frame_t f;
    mc_can_enc_param(&f, MC_CAN_MSG_PARAM_VALUE, ac->node, &p);
    send(ac, &f);
}

static void do_param_get(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    uint8_t id;
    if (mc_can_dec_param_get(f, &id) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    if (mc_can_param_info(id) == NULL) {
        reject(ac, MC_CAN_ERR_UNKNOWN_PARAM, msg, id);
        return;
    }
    accept(ac, msg, false);
    reply_param(ac, id);
}

static void do_param_set(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    mc_can_param_val_t p;
    if (mc_can_dec_param(f, &p) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    if (ac->save_pending) {
        reject(ac, MC_CAN_ERR_STATE, msg, p.id);
        return;
    }
    const mc_can_err_t chk = mc_params_check(p.id, p.value);
    if (chk != MC_CAN_ERR_NONE) {
        reject(ac, chk, msg, p.id);
        return;
    }
    if (is_running(ac) && !mc_can_param_info(p.id)->live) {
        reject(ac, MC_CAN_ERR_NOT_LIVE, msg, p.id);
        return;
    }
    mc_params_t *np = &ac->cand_params;
    *np = ac->params;
    np->v[p.id] = p.value;
    mc_config_t *cfg = &ac->cand_cfg;
    *cfg = ac->app->cfg;
    mc_params_to_config(np, cfg);
    mc_smc_t *smc = &ac->scratch.smc;
    if ((mc_config_validate(cfg) != MC_OK) ||
        (mc_config_check_combination(cfg, ac->app->sup.lim.stale_u_v) != MC_OK) ||
        (mc_smc_init(smc, cfg) != MC_OK)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, p.id);
        return;
    }
    /* A position limit the shaft is already beyond would fault at once. */
    if ((p.id == (uint8_t)MC_CAN_P_POS_LIMIT) && (fabsf(ac->app->tel.theta_meas_rad) > p.value)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, p.id);
        return;
    }
    if (is_running(ac)) {
        /* Live: the paper controller is memoryless, so its new gains act
         * from the next tick; the clamp reads cfg every tick. Stages with
         * state are rebuilt from cfg at the next enable. */
        ac->app->cfg = *cfg;
        ac->app->smc = *smc;
        ac->rebuild_pending = true;
    } else if (rebuild(ac, cfg) != MC_OK) {
        reject(ac, MC_CAN_ERR_RANGE, msg, p.id);
        return;
    } else {
        /* stopped: the new configuration is in place */
    }
    ac->params = *np;
    apply_sup_params(ac, np);
    if (ac->node != (uint32_t)np->v[MC_CAN_P_NODE_ID]) {
        ac->node = (uint32_t)np->v[MC_CAN_P_NODE_ID];
        (void)hal_can_set_node_filter(ac->node);
    }
    ac->tel_div = tel_div_for(np->v[MC_CAN_P_TEL_RATE]);
    accept(ac, msg, false);
    reply_param(ac, p.id);
}

/* Bring-up: a DAC voltage with the amplifier disabled (docs/bringup.md).
 * Disabled only (not enabled, ramping, in FAULT or saving); 0 V ends it,
 * so does ENABLE or any disable. */
static void do_dac_test(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    int16_t mv;
    if (mc_can_dec_dac_test(f, &mv) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    if ((mv > 10000) || (mv < -10000)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if ((ac->state != MC_CAN_STATE_DISABLED) || ac->save_pending ||
        (hal_dac_test_hold(mc_out_dac_code((float)mv / 1000.0f)) != HAL_OK)) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    accept(ac, msg, true);
}

void mc_app_can_allow_overwrite(mc_app_can_t *ac)
{
    ac->overwrite_ok = true;
}

static void do_save(mc_app_can_t *ac, uint32_t msg)
{
    if (is_running(ac) || ac->save_pending) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    if ((ac->param_src == MC_CAN_PSRC_UNREADABLE) && !ac->overwrite_ok) {
        reject(ac, MC_CAN_ERR_STORAGE, msg, 0u);
        return;
    }
    ac->save_pending = true;
    ac->app->host_alive = true; /* ACK or ERROR follows once the background saved */
}

void mc_app_can_handle_frame(mc_app_can_t *ac, const hal_can_frame_t *f)
{
    if (!mc_can_rx_for_node(ac->node, f->id)) {
        ac->rx_foreign++;
        return;
    }
    const uint32_t msg = mc_can_id_msg(f->id);
    const int dlc = mc_can_msg_dlc(msg);
    switch (msg) {
    case MC_CAN_MSG_ENABLE:
    case MC_CAN_MSG_DISABLE:
    case MC_CAN_MSG_CLEAR_FAULT:
    case MC_CAN_MSG_HOST_HB:
    case MC_CAN_MSG_SAVE:
        if ((int)f->dlc != dlc) {
            reject(ac, MC_CAN_ERR_DLC, msg, 0u);
            return;
        }
        break;
    default:
        break;
    }
    switch (msg) {
    case MC_CAN_MSG_ENABLE:
        do_enable(ac, msg);
        break;
    case MC_CAN_MSG_DISABLE:
        do_disable(ac, msg);
        break;
    case MC_CAN_MSG_CLEAR_FAULT:
        do_clear(ac, msg);
        break;
    case MC_CAN_MSG_HOST_HB:
        accept(ac, msg, false);
        break;
    case MC_CAN_MSG_SAVE:
        do_save(ac, msg);
        break;
    case MC_CAN_MSG_MOVE:
        do_move(ac, f, msg);
        break;
    case MC_CAN_MSG_SETPOINT:
        do_setpoint(ac, f, msg);
        break;
    case MC_CAN_MSG_PARAM_GET:
        do_param_get(ac, f, msg);
        break;
    case MC_CAN_MSG_PARAM_SET:
        do_param_set(ac, f, msg);
        break;
    case MC_CAN_MSG_DAC_TEST:
        do_dac_test(ac, f, msg);
        break;
    case MC_CAN_MSG_HIL_ENC:
    case MC_CAN_MSG_HIL_DAC:
    case MC_CAN_MSG_ERROR:
    case MC_CAN_MSG_HEARTBEAT:
    case MC_CAN_MSG_ACK:
    case MC_CAN_MSG_PARAM_VALUE:
    case MC_CAN_MSG_TEL_REF:
    case MC_CAN_MSG_TEL_MEAS:
    case MC_CAN_MSG_TEL_EST:
    case MC_CAN_MSG_BOOT:
    case MC_CAN_MSG_BUS_STATUS:
        break; /* sent by drives and plants, not commands: never answered */
    default:
        reject(ac, MC_CAN_ERR_UNKNOWN_MSG, msg, 0u);
        break;
    }
}

/* The answer to a save the background has finished. */
static void answer_save(mc_app_can_t *ac)
{
    const uint8_t r = ac->save_result;
    if (r == MC_APP_CAN_SAVE_OK) {
        accept(ac, MC_CAN_MSG_SAVE, true);
    } else if (r == MC_APP_CAN_SAVE_FAILED) {
        reject(ac, MC_CAN_ERR_STORAGE, MC_CAN_MSG_SAVE, 0u);
    } else {
        /* nothing finished */
    }
    ac->save_result = MC_APP_CAN_SAVE_NONE;
}

void mc_app_can_publish(mc_app_can_t *ac)
{
    if (ac->save_result != MC_APP_CAN_SAVE_NONE) {
        answer_save(ac); /* here, off the frame-dispatch path of the tick stack */
    }
    const mc_app_telemetry_t *t = &ac->app->tel;
    if (ac->tel_div > 0u) {
        ac->tel_count++;
    }
    if ((ac->tel_div > 0u) && (ac->tel_count >= ac->tel_div)) {
        ac->tel_count = 0u;
        const mc_can_tel_t m = {
            .seq = (uint16_t)(ac->tick & 0xFFFFu),
            .theta_ref_urad = mc_can_rad_to_urad(t->theta_ref_rad),
            .u_mv = mc_can_v_to_mv(t->u_v),
            .theta_urad = mc_can_rad_to_urad(t->theta_meas_rad),
            .overruns = (uint16_t)(hal_tick_overruns() & 0xFFFFu),
            .omega_e4 = mc_can_to_i24_e4(t->omega_est_rad_s),
            .s_e4 = mc_can_to_i24_e4(t->s_rad_s),
        };
        hal_can_frame_t fr[3];
        mc_can_enc_tel(fr, ac->node, &m);
        for (uint32_t i = 0; i < 3u; ++i) {
            send(ac, &fr[i]);
        }
    }
    ac->hb_count++;
    if ((ac->hb_count >= MC_APP_CAN_HB_PERIOD_TICKS) || (ac->hb_state != (uint8_t)ac->state) ||
        (ac->hb_faults != ac->faults)) {
        ac->hb_count = 0u;
        ac->hb_state = (uint8_t)ac->state;
        ac->hb_faults = ac->faults;
        const mc_can_heartbeat_t h = {(uint8_t)ac->state, ac->faults, (uint8_t)ac->param_src,
                                      ac->last_error,     ac->rx_errors, ac->rx_ok};
        hal_can_frame_t f;
        mc_can_enc_heartbeat(&f, ac->node, &h);
        send(ac, &f);
        const mc_can_bus_status_t b = {(uint16_t)(hal_can_rx_dropped() & 0xFFFFu), ac->rx_foreign,
                                       (uint16_t)(ac->tx_dropped & 0xFFFFu), ac->rx_peak,
                                       ac->rx_backlog};
        mc_can_enc_bus_status(&f, ac->node, &b);
        send(ac, &f);
    }
}

/* The command timeout watches a host that streams (docs/safety.md): a
 * HOST_HB or SETPOINT arms it, so a streaming host that dies still stops
 * the motor, also one that dies right after its ENABLE (its heartbeats
 * from before the enable count). It disarms once the drive is stopped
 * (disable, fault) and the stream has been quiet for cmd_timeout. Single
 * commands, as a person types them seconds apart, do not arm it: until
 * then every tick counts as the host heard. */
static void host_watch(mc_app_can_t *ac)
{
    if (ac->stream_quiet_ticks < UINT32_MAX) {
        ac->stream_quiet_ticks++;
    }
    if (!is_running(ac)) {
        if (ac->stream_quiet_ticks > ac->app->sup.lim.cmd_timeout_ticks) {
            ac->host_streaming = false;
        }
    } else if (!ac->host_streaming) {
        ac->app->host_alive = true;
    } else {
        /* armed: the supervisor counts the silence */
    }
}

void mc_app_can_tick(void *ctx)
{
    mc_app_can_t *ac = (mc_app_can_t *)ctx;
    hal_can_frame_t f;
    uint32_t n = 0u;
    while ((n < MC_APP_CAN_RX_PER_TICK) && hal_can_recv(&f)) {
        mc_app_can_handle_frame(ac, &f);
        n++;
    }
    if (n > (uint32_t)ac->rx_peak) {
        ac->rx_peak = (n > 255u) ? 255u : (uint8_t)n;
    }
    if ((n == MC_APP_CAN_RX_PER_TICK) && (ac->rx_backlog < 255u)) {
        ac->rx_backlog++; /* the bound was hit: frames may be waiting */
    }
    host_watch(ac);
    mc_app_tick(ac->app);
    sync_state(ac);
    mc_app_can_publish(ac);
    ac->tick++;
}

void mc_app_can_background(mc_app_can_t *ac)
{
    if (ac->save_pending && (ac->save_result == MC_APP_CAN_SAVE_NONE)) {
        /* ac->params cannot change meanwhile: PARAM_SET is refused. */
        const int32_t r = mc_params_save(ac->store, &ac->params);
        ac->save_result = (r == 0) ? (uint8_t)MC_APP_CAN_SAVE_OK : (uint8_t)MC_APP_CAN_SAVE_FAILED;
        ac->save_pending = false;
    }
}
