/* SPDX-License-Identifier: MIT */
/* mc_app_can.c - the drive's CAN service around the control tick; contract in mc_app_can.h. */
#include "mc_app_can.h"

#include <stddef.h>
#include <string.h>
#include "mc_assert.h"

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
    ac->drive->host_alive = true;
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

static uint32_t tel_div_for(uint32_t rate_hz)
{
    if (rate_hz == 0u) {
        return 0u;
    }
    /* round(1000 / R), R a whole number in [1, 1000] */
    const uint32_t d = (1000u + (rate_hz / 2u)) / rate_hz;
    return (d < 1u) ? 1u : d;
}

/* The heartbeat view of the drive state. */
static void sync_state(mc_app_can_t *ac)
{
    switch (mc_drive_state(ac->drive)) {
    case MC_SUP_RUNNING:
        ac->state = MC_CAN_STATE_ENABLED;
        break;
    case MC_SUP_READY:
        ac->state = MC_CAN_STATE_READY;
        break;
    case MC_SUP_RAMPING:
        ac->state = MC_CAN_STATE_RAMPING;
        break;
    case MC_SUP_FAULT:
        ac->state = MC_CAN_STATE_FAULT;
        break;
    case MC_SUP_DISABLED:
    default:
        ac->state = MC_CAN_STATE_DISABLED;
        break;
    }
    ac->faults = mc_drive_latched(ac->drive);
}

#if MC_HAVE_FLOAT
static void wire_tel_f(const mc_pipe_t *p, mc_tel_wire_t *w)
{
    const mc_pipe_tel_t *t = &p->tel;
    w->theta_ref_urad = mc_can_rad_to_urad(t->theta_ref_rad);
    w->theta_urad = mc_can_rad_to_urad(t->theta_meas_rad);
    w->u_mv = mc_can_v_to_mv(t->u_v);
    w->omega_e4 = mc_can_to_i24_e4(t->omega_est_rad_s);
    w->s_e4 = mc_can_to_i24_e4(t->s_rad_s);
}
#endif

/* The last tick in the telemetry frames' units. */
static void wire_tel(const mc_drive_t *d, mc_tel_wire_t *w)
{
    const mc_kernel_t *k = MC_DRIVE_KERNEL(d);
    MC_ARITH_CALL(d, wire_tel_f(&k->f, w), mcq_pipe_wire_tel(&k->q, w));
}

static bool is_running(const mc_app_can_t *ac)
{
    const mc_sup_state_t st = mc_drive_state(ac->drive);
    return (st == MC_SUP_RUNNING) || (st == MC_SUP_RAMPING);
}

/* The CAN parameters into the drive configuration (integer: the fixed
 * unit of each, which the float record gets as fixed / scale). */
static void apply_params(mc_app_can_t *ac)
{
#if MC_HAVE_FLOAT
    if (ac->cfg.arith == MC_ARITH_FLOAT) {
        mc_params_to_config(&ac->params, &ac->cfg.f);
    }
#endif
#if MC_HAVE_FIXED
    if (ac->cfg.arith == MC_ARITH_FIXED) {
        mc_params_to_fixed(&ac->params, &ac->cfg.q);
    }
#endif
}

/* A parameter of the set in its fixed unit (checked when it was taken). */
static uint32_t fixed_param(const mc_app_can_t *ac, uint32_t id)
{
    int64_t q = 0;
    const mc_can_err_t e = mc_params_check_fixed(id, ac->params.v[id], &q);
    MC_ASSERT(e == MC_CAN_ERR_NONE);
    return (uint32_t)q;
}

/* What the service itself takes from the set. The supervisor's position
 * window sits the following-error limit beyond pos_limit: a command within
 * pos_limit may be overshot by at most that before the following check
 * trips first. The window goes into the drive's limits here; the kernels
 * take it with the rebuild (mc_drive_prepare, then the live hand-over). */
static void apply_service(mc_app_can_t *ac)
{
    const uint32_t node = fixed_param(ac, MC_CAN_P_NODE_ID);
    if (node != ac->node) {
        ac->node = node;
        hal_can_rule_t rules[MC_CAN_NODE_RULES];
        mc_can_node_rules(node, rules); /* node 1..15 by the schema range */
        (void)hal_can_set_filter(rules, MC_CAN_NODE_RULES);
    }
    ac->tel_div = tel_div_for(fixed_param(ac, MC_CAN_P_TEL_RATE));
    ac->pos_limit_urad = (int32_t)fixed_param(ac, MC_CAN_P_POS_LIMIT);
    const int64_t w = (int64_t)ac->pos_limit_urad + (int64_t)ac->drive->lim.following_urad;
    const int32_t win = (w > (int64_t)INT32_MAX) ? INT32_MAX : (int32_t)w;
    ac->drive->lim.pos_min_urad = -win;
    ac->drive->lim.pos_max_urad = win;
    mc_drive_set_cmd_timeout(ac->drive,
                             fixed_param(ac, MC_CAN_P_CMD_TIMEOUT) * (1000u / MC_TICK_US));
}

#if MC_HAVE_FLOAT
/* The drive's float record with parameter set p, in ac->cand_cfg. */
static const mc_config_t *float_view(mc_app_can_t *ac, const mc_params_t *p)
{
    mc_config_t *c = &ac->cand_cfg;
    *c = ac->cfg.f;
    mc_params_to_config(p, c);
    return c;
}
#endif

#if MC_HAVE_FIXED
/* The drive's fixed record with parameter set p, in ac->cand_q. */
static const mcq_config_t *fixed_view(mc_app_can_t *ac, const mc_params_t *p)
{
    mcq_config_t *c = &ac->cand_q;
    *c = ac->cfg.q;
    mc_params_to_fixed(p, c);
    return c;
}
#endif

/* Does parameter set p, with the rest of the drive's configuration, pass
 * the combination rules (mc_config.h) in the drive's arithmetic? The
 * stale-encoder threshold is the drive supervisor's. Integer on a fixed
 * drive (mcq_config_combination_rule): the Cortex-M0 image has no float. */
static bool combination_ok(mc_app_can_t *ac, const mc_params_t *p)
{
    const int32_t st = ac->drive->lim.stale_mv;
    const uint32_t stale_mv = (st > 0) ? (uint32_t)st : 0u; /* <= 0: no threshold */
    return MC_ARITH_CALL(ac->drive,
                         mc_config_check_combination(float_view(ac, p),
                                                     (float)stale_mv / 1000.0f) == MC_OK,
                         mcq_config_check_combination(fixed_view(ac, p), stale_mv) == MC_OK);
}

mc_status_t mc_app_can_init(mc_app_can_t *ac, mc_drive_t *drive, const mc_drive_cfg_t *cfg,
                            const mc_store_t *store)
{
    if ((ac == NULL) || (drive == NULL) || (cfg == NULL)) {
        return MC_ERR_NULL;
    }
    /* Built in place: *ac is too large for a copy on the stack. */
    (void)memset(ac, 0, sizeof(*ac));
    ac->drive = drive;
    ac->store = store;
    ac->param_src = mc_params_load(store, &ac->params);
    ac->cfg = *cfg;
    apply_params(ac);
    mc_status_t st = mc_drive_init(drive, &ac->cfg);
    if ((st == MC_OK) && (ac->param_src == MC_CAN_PSRC_STORED) &&
        !combination_ok(ac, &ac->params)) {
        st = MC_ERR_RANGE; /* a record from before a rule tightened */
    }
    if ((st != MC_OK) && (ac->param_src == MC_CAN_PSRC_STORED)) {
        /* A stored set the core refuses (cannot happen with in-range values,
         * but the core's rules may tighten): fall back, and say so. */
        mc_params_default(&ac->params);
        ac->param_src = MC_CAN_PSRC_CORRUPT;
        ac->cfg = *cfg;
        apply_params(ac);
        st = mc_drive_init(drive, &ac->cfg);
    }
    if (st != MC_OK) {
        return st;
    }
    ac->hb_count = MC_APP_CAN_HB_PERIOD_TICKS; /* first heartbeat at once */
    /* The urgent class before the filter opens (hal.h). */
    hal_can_set_urgent(mc_can_id_is_urgent);
    apply_service(ac); /* node, receive filter, timeout, position window */
    /* The position window into the running kernel (not the tick: set-up). */
    const mc_sup_limits_t lim = drive->lim;
    st = mc_drive_set_limits(drive, &lim);
    if (st != MC_OK) {
        return st;
    }
    if ((ac->param_src == MC_CAN_PSRC_CORRUPT) || (ac->param_src == MC_CAN_PSRC_UNREADABLE)) {
        mc_drive_raise(drive, MC_FAULT_PARAM);
    }
    sync_state(ac);
    return MC_OK;
}

/* A parameter change the running kernel does not have yet. */
static bool rebuild_pending(const mc_app_can_t *ac)
{
    return (ac->cfg_seq != ac->built_seq) || mc_drive_busy(ac->drive) ||
           (ac->drive->spare == MC_DRIVE_SPARE_READY);
}

/* ENABLE once no rebuild is pending: start and hold where it is. */
static void finish_enable(mc_app_can_t *ac)
{
    ac->enable_pending = false;
    if ((ac->state != MC_CAN_STATE_DISABLED) || hal_amp_fault() || ac->save_pending ||
        (mc_drive_start(ac->drive) != MC_OK)) {
        reject(ac, MC_CAN_ERR_STATE, MC_CAN_MSG_ENABLE, 0u);
        return;
    }
    /* mc_drive_start runs the configured trajectory; over CAN the drive
     * holds where it is until a MOVE or SETPOINT arrives. */
    mc_drive_hold_start(ac->drive);
    sync_state(ac);
    accept(ac, MC_CAN_MSG_ENABLE, true);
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
    if (rebuild_pending(ac)) {
        ac->enable_pending = true; /* the tick that takes the rebuild starts it */
        return;
    }
    finish_enable(ac);
}

static void do_disable(mc_app_can_t *ac, uint32_t msg)
{
    ac->enable_pending = false;
    mc_drive_stop(ac->drive); /* ends a fault ramp too; a fault stays latched */
    sync_state(ac);
    accept(ac, msg, true);
}

static void do_clear(mc_app_can_t *ac, uint32_t msg)
{
    /* Not in FAULT there is nothing to clear: accepted as a no-op. */
    if (hal_amp_fault() || (mc_drive_state(ac->drive) == MC_SUP_RAMPING) ||
        ((mc_drive_state(ac->drive) == MC_SUP_FAULT) &&
         (mc_drive_clear_fault(ac->drive) != MC_OK))) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    sync_state(ac);
    accept(ac, msg, true);
}

/* The checks below are out of line: their locals are never on the stack
 * while a move starts (tools/fw_budget.py: the deepest tick path). */

/* Can the tuning follow a move to target_urad in duration_ms
 * (mc_config_check_move, or its integer form on a fixed drive)? It would
 * lag and stall or trip the following error otherwise. The distance is
 * formed exactly, in 64 bits, for both. */
__attribute__((noinline)) static bool move_feasible(mc_app_can_t *ac, int32_t target_urad,
                                                    uint16_t duration_ms)
{
    mc_tel_wire_t w;
    wire_tel(ac->drive, &w);
    const int32_t fl = ac->drive->lim.following_urad;
    const uint32_t foll_urad = (fl > 0) ? (uint32_t)fl : 0u; /* 0: not checked */
#if MC_HAVE_FLOAT
    /* The rule takes |delta|: the exact distance (< 2^32) in one rounding. */
    const int64_t diff = (int64_t)target_urad - (int64_t)w.theta_ref_urad;
    const uint32_t dist_urad = (uint32_t)((diff < 0) ? -diff : diff);
#endif
    return MC_ARITH_CALL(
        ac->drive,
        mc_config_check_move(float_view(ac, &ac->params), (float)dist_urad / 1.0e6f,
                             (float)duration_ms / 1000.0f, (float)foll_urad / 1.0e6f) == MC_OK,
        mcq_config_check_move(&ac->cfg.q, w.theta_ref_urad, target_urad, duration_ms,
                              foll_urad) == MC_OK);
}

/* PARAM_SET of an in-range value: a pos_limit the shaft is already beyond
 * would fault at once; and the set as a whole must pass the combination
 * rules (combination_ok). */
__attribute__((noinline)) static bool set_acceptable(mc_app_can_t *ac, uint32_t id, float value)
{
    if (id == (uint32_t)MC_CAN_P_POS_LIMIT) {
        int64_t lim_urad = 0;
        (void)mc_params_check_fixed(id, value, &lim_urad);
        mc_tel_wire_t w;
        wire_tel(ac->drive, &w);
        const int64_t th = w.theta_urad;
        if ((th > lim_urad) || (th < -lim_urad)) {
            return false;
        }
    }
    ac->cand_params = ac->params;
    ac->cand_params.v[id] = value;
    return combination_ok(ac, &ac->cand_params);
}

static void do_move(mc_app_can_t *ac, const hal_can_frame_t *f, uint32_t msg)
{
    mc_can_move_t m;
    if (mc_can_dec_move(f, &m) != MC_CAN_ERR_NONE) {
        reject(ac, MC_CAN_ERR_DLC, msg, 0u);
        return;
    }
    const int64_t t = m.target_urad;
    if ((t > ac->pos_limit_urad) || (t < -(int64_t)ac->pos_limit_urad) || (m.duration_ms == 0u)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (ac->state != MC_CAN_STATE_ENABLED) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    if (!move_feasible(ac, m.target_urad, m.duration_ms)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (mc_drive_move(ac->drive, m.target_urad, m.duration_ms) != MC_OK) {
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
    const int64_t t = m.theta_urad;
    if ((t > ac->pos_limit_urad) || (t < -(int64_t)ac->pos_limit_urad)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
    if (ac->state != MC_CAN_STATE_ENABLED) {
        reject(ac, MC_CAN_ERR_STATE, msg, 0u);
        return;
    }
    if (mc_drive_hold(ac->drive, m.theta_urad) != MC_OK) {
        reject(ac, MC_CAN_ERR_RANGE, msg, 0u);
        return;
    }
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
    if (!set_acceptable(ac, p.id, p.value)) {
        reject(ac, MC_CAN_ERR_RANGE, msg, p.id);
        return;
    }
    /* In range is enough: every in-range set builds (mc_config_schema.h);
     * the background rebuilds the drive, the next tick takes it. */
    ac->params.v[p.id] = p.value;
    apply_params(ac);
    apply_service(ac);
    ac->cfg_seq++;
    accept(ac, msg, false);
    reply_param(ac, p.id);
}

/* The DAC code of mv millivolts, |mv| <= 10000, integer (either image):
 * 32768 + round(mv 65536 / 20000) = 32768 + round(mv 2048 / 625), the
 * code mc_out_dac_code gives for mv / 1000 V (never a tie: 625 is odd),
 * saturated to 65535 at +10 V. */
static uint16_t dac_code_of_mv(int16_t mv)
{
    const int32_t n = (int32_t)mv * 2048;
    const int32_t mag = (n < 0) ? -n : n;
    const int32_t off = (mag + 312) / 625;
    const int32_t c = 32768 + ((n < 0) ? -off : off);
    return (c >= 65535) ? 65535u : (uint16_t)c;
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
        (hal_dac_test_hold(dac_code_of_mv(mv)) != HAL_OK)) {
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
    ac->drive->host_alive = true; /* ACK or ERROR follows once the background saved */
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
    if (ac->tel_div > 0u) {
        ac->tel_count++;
    }
    if ((ac->tel_div > 0u) && (ac->tel_count >= ac->tel_div)) {
        ac->tel_count = 0u;
        mc_tel_wire_t w;
        wire_tel(ac->drive, &w);
        const mc_can_tel_t m = {
            .seq = (uint16_t)(ac->tick & 0xFFFFu),
            .theta_ref_urad = w.theta_ref_urad,
            .u_mv = w.u_mv,
            .theta_urad = w.theta_urad,
            .overruns = (uint16_t)(hal_tick_overruns() & 0xFFFFu),
            .omega_e4 = w.omega_e4,
            .s_e4 = w.s_e4,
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
 * (disable, fault; not while it ramps) and the stream has been quiet for
 * cmd_timeout. Single commands, as a person types them seconds apart, do
 * not arm it: until then every tick counts as the host heard. */
static void host_watch(mc_app_can_t *ac)
{
    if (ac->stream_quiet_ticks < UINT32_MAX) {
        ac->stream_quiet_ticks++;
    }
    if (!is_running(ac)) {
        if (ac->stream_quiet_ticks > ac->drive->lim.cmd_timeout_ticks) {
            ac->host_streaming = false;
        }
    } else if (!ac->host_streaming) {
        ac->drive->host_alive = true;
    } else {
        /* armed: the supervisor counts the silence */
    }
}

/* Out of line, so that its frame buffer is not on the stack while the
 * drive ticks (tools/fw_budget.py measures the deepest path). */
__attribute__((noinline)) static void receive_frames(mc_app_can_t *ac)
{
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
}

void mc_app_can_tick(void *ctx)
{
    mc_app_can_t *ac = (mc_app_can_t *)ctx;
    MC_ASSERT(ac != NULL);
    receive_frames(ac);
    host_watch(ac);
    mc_drive_commit(ac->drive); /* a rebuilt drive goes in at the boundary */
    if (ac->enable_pending && !rebuild_pending(ac)) {
        finish_enable(ac);
    }
    mc_drive_tick(ac->drive);
    sync_state(ac);
    mc_app_can_publish(ac);
    ac->tick++;
}

void mc_app_can_background(mc_app_can_t *ac)
{
    const uint32_t seq = ac->cfg_seq;
    if (seq != ac->built_seq) {
        /* A PARAM_SET during the copy or the build bumps cfg_seq again, and
         * the next call rebuilds once more; each field is written whole, so
         * even a mixed copy is a set of in-range values. */
        const mc_drive_cfg_t cfg = ac->cfg;
        const mc_status_t st = mc_drive_prepare(ac->drive, &cfg);
        MC_ASSERT(st == MC_OK); /* every in-range set builds (mc_config_schema.h) */
        ac->built_seq = seq;
    }
    if (ac->save_pending && (ac->save_result == MC_APP_CAN_SAVE_NONE)) {
        /* ac->params cannot change meanwhile: PARAM_SET is refused. */
        const int32_t r = mc_params_save(ac->store, &ac->params);
        ac->save_result = (r == 0) ? (uint8_t)MC_APP_CAN_SAVE_OK : (uint8_t)MC_APP_CAN_SAVE_FAILED;
        ac->save_pending = false;
    }
}
