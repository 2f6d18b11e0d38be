/* SPDX-License-Identifier: MIT */
/* mc_can.c - the drive's CAN protocol: identifiers, frame layouts, pure encode/decode over
 * hal_can_frame_t; contract in mc_can.h. */
#include "mc_can.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* --- signal table -------------------------------------------------------- */
static const mc_can_signal_t sig_hil_enc[] = {
    {"tick", 0, 32, false, false, 1.0f, ""},
    {"counts", 32, 32, true, false, 1.0f, "count"},
};
static const mc_can_signal_t sig_hil_dac[] = {
    {"tick", 0, 32, false, false, 1.0f, ""},
    {"dac_code", 32, 16, false, false, 1.0f, ""},
    {"amp_on", 48, 8, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_error[] = {
    {"code", 0, 8, false, false, 1.0f, ""},
    {"msg", 8, 8, false, false, 1.0f, ""},
    {"param", 16, 8, false, false, 1.0f, ""},
    {"count", 24, 8, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_heartbeat[] = {
    {"state", 0, 4, false, false, 1.0f, ""},
    {"param_src", 4, 4, false, false, 1.0f, ""},
    {"faults", 8, 16, false, false, 1.0f, ""},
    {"last_error", 24, 8, false, false, 1.0f, ""},
    {"rx_errors", 32, 16, false, false, 1.0f, ""},
    {"rx_ok", 48, 16, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_bus_status[] = {
    {"rx_dropped", 0, 16, false, false, 1.0f, ""},
    {"rx_foreign", 16, 16, false, false, 1.0f, ""},
    {"tx_dropped", 32, 16, false, false, 1.0f, ""},
    {"rx_peak", 48, 8, false, false, 1.0f, ""},
    {"rx_backlog", 56, 8, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_move[] = {
    {"target", 0, 32, true, false, 1.0e-6f, "rad"},
    {"duration", 32, 16, false, false, 1.0e-3f, "s"},
};
static const mc_can_signal_t sig_setpoint[] = {
    {"theta_ref", 0, 32, true, false, 1.0e-6f, "rad"},
};
static const mc_can_signal_t sig_param_get[] = {
    {"param", 0, 8, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_param_val[] = {
    {"param", 0, 8, false, false, 1.0f, ""},
    {"value", 8, 32, false, true, 1.0f, ""},
};
static const mc_can_signal_t sig_ack[] = {
    {"msg", 0, 8, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_tel_ref[] = {
    {"seq", 0, 16, false, false, 1.0f, ""},
    {"theta_ref", 16, 32, true, false, 1.0e-6f, "rad"},
    {"u", 48, 16, true, false, 1.0e-3f, "V"},
};
static const mc_can_signal_t sig_tel_meas[] = {
    {"seq", 0, 16, false, false, 1.0f, ""},
    {"theta", 16, 32, true, false, 1.0e-6f, "rad"},
    {"overruns", 48, 16, false, false, 1.0f, ""},
};
static const mc_can_signal_t sig_tel_est[] = {
    {"seq", 0, 16, false, false, 1.0f, ""},
    {"omega", 16, 24, true, false, 1.0e-4f, "rad/s"},
    {"s", 40, 24, true, false, 1.0e-4f, "rad/s"},
};

static const mc_can_signal_t sig_boot[] = {
    {"fw_major", 0, 8, false, false, 1.0f, ""},
    {"fw_minor", 8, 8, false, false, 1.0f, ""},
    {"fw_patch", 16, 8, false, false, 1.0f, ""},
    {"reset_cause", 24, 4, false, false, 1.0f, ""},
    {"clk_src", 28, 2, false, false, 1.0f, ""},
    {"dac_ok", 30, 1, false, false, 1.0f, ""},
    {"init_fail", 32, 8, false, false, 1.0f, ""},
    {"param_src", 40, 4, false, false, 1.0f, ""},
    {"dac_ctrl", 48, 16, false, false, 1.0f, ""},
};

static const mc_can_signal_t sig_dac_test[] = {
    {"out", 0, 16, true, false, 1.0e-3f, "V"},
};

#define SIGS(a) (uint8_t)(sizeof(a) / sizeof((a)[0])), (a)
const mc_can_msg_desc_t mc_can_msg_table[] = {
    {MC_CAN_MSG_DISABLE, "disable", 0, 0, NULL},
    {MC_CAN_MSG_HIL_ENC, "hil_enc", 8, SIGS(sig_hil_enc)},
    {MC_CAN_MSG_HIL_DAC, "hil_dac", 7, SIGS(sig_hil_dac)},
    {MC_CAN_MSG_ERROR, "error", 4, SIGS(sig_error)},
    {MC_CAN_MSG_HEARTBEAT, "heartbeat", 8, SIGS(sig_heartbeat)},
    {MC_CAN_MSG_ENABLE, "enable", 0, 0, NULL},
    {MC_CAN_MSG_CLEAR_FAULT, "clear_fault", 0, 0, NULL},
    {MC_CAN_MSG_MOVE, "move", 6, SIGS(sig_move)},
    {MC_CAN_MSG_SETPOINT, "setpoint", 4, SIGS(sig_setpoint)},
    {MC_CAN_MSG_HOST_HB, "host_heartbeat", 0, 0, NULL},
    {MC_CAN_MSG_PARAM_GET, "param_get", 1, SIGS(sig_param_get)},
    {MC_CAN_MSG_PARAM_SET, "param_set", 5, SIGS(sig_param_val)},
    {MC_CAN_MSG_SAVE, "save", 0, 0, NULL},
    {MC_CAN_MSG_ACK, "ack", 1, SIGS(sig_ack)},
    {MC_CAN_MSG_PARAM_VALUE, "param_value", 5, SIGS(sig_param_val)},
    {MC_CAN_MSG_TEL_REF, "tel_ref", 8, SIGS(sig_tel_ref)},
    {MC_CAN_MSG_TEL_MEAS, "tel_meas", 8, SIGS(sig_tel_meas)},
    {MC_CAN_MSG_TEL_EST, "tel_est", 8, SIGS(sig_tel_est)},
    {MC_CAN_MSG_BOOT, "boot", 8, SIGS(sig_boot)},
    {MC_CAN_MSG_DAC_TEST, "dac_test", 2, SIGS(sig_dac_test)},
    {MC_CAN_MSG_BUS_STATUS, "bus_status", 8, SIGS(sig_bus_status)},
};
const uint32_t mc_can_msg_table_len =
    (uint32_t)(sizeof(mc_can_msg_table) / sizeof(mc_can_msg_table[0]));

static const mc_can_msg_desc_t *find_msg(uint32_t msg)
{
    for (uint32_t i = 0; i < mc_can_msg_table_len; ++i) {
        if (mc_can_msg_table[i].msg == msg) {
            return &mc_can_msg_table[i];
        }
    }
    return NULL;
}

bool mc_can_rx_for_node(uint32_t node, uint32_t id)
{
    if (id > 0x7FFu) {
        return false;
    }
    if (id == mc_can_id(MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST)) {
        return true;
    }
    return (node >= 1u) && (node <= MC_CAN_NODE_MASK) && (mc_can_id_node(id) == node);
}

void mc_can_node_rules(uint32_t node, hal_can_rule_t rules[MC_CAN_NODE_RULES])
{
    rules[0].id = (uint16_t)(node & MC_CAN_NODE_MASK);
    rules[0].mask = (uint16_t)MC_CAN_NODE_MASK;
    rules[1].id = (uint16_t)mc_can_id(MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST);
    rules[1].mask = 0x7FFu;
}

bool mc_can_id_is_urgent(uint32_t id)
{
    switch (mc_can_id_msg(id)) {
    case MC_CAN_MSG_DISABLE:
    case MC_CAN_MSG_ENABLE:
    case MC_CAN_MSG_CLEAR_FAULT:
    case MC_CAN_MSG_MOVE:
    case MC_CAN_MSG_PARAM_SET:
    case MC_CAN_MSG_SAVE:
    case MC_CAN_MSG_DAC_TEST: /* in order with DISABLE / ENABLE, which end it */
        return true;
    default:
        return false;
    }
}

const char *mc_can_state_name(uint32_t state)
{
    switch (state) {
    case MC_CAN_STATE_DISABLED:
        return "disabled";
    case MC_CAN_STATE_ENABLED:
        return "enabled";
    case MC_CAN_STATE_RAMPING:
        return "ramping";
    case MC_CAN_STATE_FAULT:
        return "fault";
    case MC_CAN_STATE_READY:
        return "ready";
    default:
        return "unknown";
    }
}

int mc_can_msg_dlc(uint32_t msg)
{
    const mc_can_msg_desc_t *d = find_msg(msg);
    return (d != NULL) ? (int)d->dlc : -1;
}

const char *mc_can_msg_name(uint32_t msg)
{
    const mc_can_msg_desc_t *d = find_msg(msg);
    return (d != NULL) ? d->name : "unknown";
}

const char *mc_can_err_name(uint32_t err)
{
    static const char *const names[] = {"none",         "bad_dlc",  "unknown_msg",
                                        "out_of_range", "nonfinite", "not_live_tunable",
                                        "wrong_state",  "unknown_param", "storage"};
    return err < (uint32_t)(sizeof(names) / sizeof(names[0])) ? names[err] : "unknown_error";
}

/* --- byte helpers (little-endian) ----------------------------------------- */
static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}
static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}
static void put_i24(uint8_t *p, int32_t v)
{
    const uint32_t u = (uint32_t)v;
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
    p[2] = (uint8_t)((u >> 16) & 0xFFu);
}
static uint16_t get_u16(const uint8_t *p)
{
    return (uint16_t)((uint16_t)p[0] | (uint16_t)((uint16_t)p[1] << 8));
}
static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}
/* Two's-complement reinterpretation without implementation-defined casts. */
static int32_t u32_to_i32(uint32_t u)
{
    const uint32_t inv = ~u;
    return (u <= 0x7FFFFFFFu) ? (int32_t)u : (-(int32_t)inv - 1);
}
static int32_t get_i24(const uint8_t *p)
{
    const uint32_t u = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
    return ((u & 0x800000u) == 0u) ? (int32_t)u : ((int32_t)u - 0x1000000);
}
static void put_f32(uint8_t *p, float v)
{
    uint32_t u;
    /* MISRA-DEV-12: IEEE-754 bit pattern of a float (rule 21.15). */
    // cppcheck-suppress misra-c2012-21.15
    (void)memcpy(&u, &v, sizeof u);
    put_u32(p, u);
}
static float get_f32(const uint8_t *p)
{
    const uint32_t u = get_u32(p);
    float v;
    /* MISRA-DEV-12: IEEE-754 bit pattern of a float (rule 21.15). */
    // cppcheck-suppress misra-c2012-21.15
    (void)memcpy(&v, &u, sizeof v);
    return v;
}

static void frame_init(hal_can_frame_t *f, mc_can_msg_t msg, uint32_t node, uint8_t dlc)
{
    (void)memset(f, 0, sizeof *f);
    f->id = mc_can_id(msg, node);
    f->dlc = dlc;
}

/* --- conversions ----------------------------------------------------------- */
static int32_t sat_round_i32(float x, float lo, float hi)
{
    if (isnan(x) != 0) { /* the safe zero */
        return 0;
    }
    if (x <= lo) {
        return (int32_t)lo;
    }
    if (x >= hi) {
        return (int32_t)hi;
    }
    return (int32_t)lroundf(x);
}

int32_t mc_can_rad_to_urad(float rad)
{
    /* Exact rounding (half away from zero), in integers: |rad| = m * 2^(e-24)
     * with m the 24-bit significand, so |rad| * 1e6 = m * 1e6 / 2^(24-e) and
     * m * 1e6 < 2^44 fits a uint64_t. The float product rad * 1.0e6f rounds
     * to 24 bits first: up to 1 urad off below 10 rad, 64 urad at 2000 rad.
     * Below 4096 rad, 24 - e >= 12 (no left shift); a shift of 45 or more
     * leaves less than 0.5 urad, i.e. 0. Saturates to the int32 field. */
    if (isnan(rad) != 0) { /* the safe zero */
        return 0;
    }
    const float a = fabsf(rad);
    if (!(a < 4096.0f)) { /* far outside: saturate (infinity too) */
        return (rad > 0.0f) ? INT32_MAX : INT32_MIN;
    }
    int e = 0;
    const float fr = frexpf(a, &e); /* a = fr * 2^e, fr in [0.5, 1) or 0 */
    /* fr 2^24 < 2^24 is a whole number: through uint32_t, one VFP convert
     * (a float-to-uint64 cast links the soft double helpers, ~2.5 KiB). */
    const uint64_t p = (uint64_t)(uint32_t)(fr * 16777216.0f) * 1000000u;
    const int sh = 24 - e;
    uint64_t q = 0u;
    if (sh < 45) {
        const uint64_t shu = (uint64_t)sh; /* 12 .. 44 here */
        const uint64_t half = 1ULL << (shu - 1ULL);
        q = (p + half) >> shu;
    }
    if (rad < 0.0f) {
        return (q >= 2147483648ULL) ? INT32_MIN : -(int32_t)q;
    }
    return (q >= 2147483647ULL) ? INT32_MAX : (int32_t)q;
}

int16_t mc_can_v_to_mv(float v)
{
    return (int16_t)sat_round_i32(v * 1000.0f, -32768.0f, 32767.0f);
}

int32_t mc_can_to_i24_e4(float x)
{
    return sat_round_i32(x * 1.0e4f, -8388608.0f, 8388607.0f);
}

/* --- encoders ---------------------------------------------------------------- */
void mc_can_enc_empty(hal_can_frame_t *f, mc_can_msg_t msg, uint32_t node)
{
    frame_init(f, msg, node, 0u);
}

void mc_can_enc_move(hal_can_frame_t *f, uint32_t node, const mc_can_move_t *m)
{
    frame_init(f, MC_CAN_MSG_MOVE, node, 6u);
    put_u32(&f->data[0], (uint32_t)m->target_urad);
    put_u16(&f->data[4], m->duration_ms);
}

void mc_can_enc_setpoint(hal_can_frame_t *f, uint32_t node, const mc_can_setpoint_t *m)
{
    frame_init(f, MC_CAN_MSG_SETPOINT, node, 4u);
    put_u32(&f->data[0], (uint32_t)m->theta_urad);
}

void mc_can_enc_param_get(hal_can_frame_t *f, uint32_t node, uint8_t id)
{
    frame_init(f, MC_CAN_MSG_PARAM_GET, node, 1u);
    f->data[0] = id;
}

void mc_can_enc_param(hal_can_frame_t *f, mc_can_msg_t msg, uint32_t node,
                      const mc_can_param_val_t *p)
{
    frame_init(f, msg, node, 5u);
    f->data[0] = p->id;
    put_f32(&f->data[1], p->value);
}

void mc_can_enc_ack(hal_can_frame_t *f, uint32_t node, uint8_t msg)
{
    frame_init(f, MC_CAN_MSG_ACK, node, 1u);
    f->data[0] = msg;
}

void mc_can_enc_error(hal_can_frame_t *f, uint32_t node, const mc_can_error_t *e)
{
    frame_init(f, MC_CAN_MSG_ERROR, node, 4u);
    f->data[0] = e->code;
    f->data[1] = e->msg;
    f->data[2] = e->param;
    f->data[3] = e->count;
}

void mc_can_enc_heartbeat(hal_can_frame_t *f, uint32_t node, const mc_can_heartbeat_t *h)
{
    frame_init(f, MC_CAN_MSG_HEARTBEAT, node, 8u);
    f->data[0] = (uint8_t)((h->state & 0x0Fu) | (uint8_t)((h->param_src & 0x0Fu) << 4));
    put_u16(&f->data[1], h->faults);
    f->data[3] = h->last_error;
    put_u16(&f->data[4], h->rx_errors);
    put_u16(&f->data[6], h->rx_ok);
}

void mc_can_enc_dac_test(hal_can_frame_t *f, uint32_t node, int16_t out_mv)
{
    frame_init(f, MC_CAN_MSG_DAC_TEST, node, 2u);
    put_u16(&f->data[0], (uint16_t)out_mv);
}

void mc_can_enc_bus_status(hal_can_frame_t *f, uint32_t node, const mc_can_bus_status_t *b)
{
    frame_init(f, MC_CAN_MSG_BUS_STATUS, node, 8u);
    put_u16(&f->data[0], b->rx_dropped);
    put_u16(&f->data[2], b->rx_foreign);
    put_u16(&f->data[4], b->tx_dropped);
    f->data[6] = b->rx_peak;
    f->data[7] = b->rx_backlog;
}

void mc_can_enc_tel(hal_can_frame_t out[3], uint32_t node, const mc_can_tel_t *t)
{
    frame_init(&out[0], MC_CAN_MSG_TEL_REF, node, 8u);
    put_u16(&out[0].data[0], t->seq);
    put_u32(&out[0].data[2], (uint32_t)t->theta_ref_urad);
    put_u16(&out[0].data[6], (uint16_t)t->u_mv);
    frame_init(&out[1], MC_CAN_MSG_TEL_MEAS, node, 8u);
    put_u16(&out[1].data[0], t->seq);
    put_u32(&out[1].data[2], (uint32_t)t->theta_urad);
    put_u16(&out[1].data[6], t->overruns);
    frame_init(&out[2], MC_CAN_MSG_TEL_EST, node, 8u);
    put_u16(&out[2].data[0], t->seq);
    put_i24(&out[2].data[2], t->omega_e4);
    put_i24(&out[2].data[5], t->s_e4);
}

/* --- decoders ---------------------------------------------------------------- */
mc_can_err_t mc_can_dec_move(const hal_can_frame_t *f, mc_can_move_t *m)
{
    if (f->dlc != 6u) {
        return MC_CAN_ERR_DLC;
    }
    m->target_urad = u32_to_i32(get_u32(&f->data[0]));
    m->duration_ms = get_u16(&f->data[4]);
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_setpoint(const hal_can_frame_t *f, mc_can_setpoint_t *m)
{
    if (f->dlc != 4u) {
        return MC_CAN_ERR_DLC;
    }
    m->theta_urad = u32_to_i32(get_u32(&f->data[0]));
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_param_get(const hal_can_frame_t *f, uint8_t *id)
{
    if (f->dlc != 1u) {
        return MC_CAN_ERR_DLC;
    }
    *id = f->data[0];
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_param(const hal_can_frame_t *f, mc_can_param_val_t *p)
{
    if (f->dlc != 5u) {
        return MC_CAN_ERR_DLC;
    }
    p->id = f->data[0];
    p->value = get_f32(&f->data[1]);
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_error(const hal_can_frame_t *f, mc_can_error_t *e)
{
    if (f->dlc != 4u) {
        return MC_CAN_ERR_DLC;
    }
    e->code = f->data[0];
    e->msg = f->data[1];
    e->param = f->data[2];
    e->count = f->data[3];
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_heartbeat(const hal_can_frame_t *f, mc_can_heartbeat_t *h)
{
    if (f->dlc != 8u) {
        return MC_CAN_ERR_DLC;
    }
    h->state = (uint8_t)(f->data[0] & 0x0Fu);
    h->param_src = (uint8_t)(f->data[0] >> 4);
    h->faults = get_u16(&f->data[1]);
    h->last_error = f->data[3];
    h->rx_errors = get_u16(&f->data[4]);
    h->rx_ok = get_u16(&f->data[6]);
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_boot(const hal_can_frame_t *f, mc_can_boot_t *b)
{
    if (f->dlc != 8u) {
        return MC_CAN_ERR_DLC;
    }
    b->fw_major = f->data[0];
    b->fw_minor = f->data[1];
    b->fw_patch = f->data[2];
    b->reset_cause = (uint8_t)(f->data[3] & 0x0Fu);
    b->clk_src = (uint8_t)((f->data[3] >> 4) & 0x03u);
    b->dac_ok = (uint8_t)((f->data[3] >> 6) & 0x01u);
    b->init_fail = f->data[4];
    b->param_src = (uint8_t)(f->data[5] & 0x0Fu);
    b->dac_ctrl = get_u16(&f->data[6]);
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_dac_test(const hal_can_frame_t *f, int16_t *out_mv)
{
    if (f->dlc != 2u) {
        return MC_CAN_ERR_DLC;
    }
    *out_mv = (int16_t)get_u16(&f->data[0]);
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_bus_status(const hal_can_frame_t *f, mc_can_bus_status_t *b)
{
    if (f->dlc != 8u) {
        return MC_CAN_ERR_DLC;
    }
    b->rx_dropped = get_u16(&f->data[0]);
    b->rx_foreign = get_u16(&f->data[2]);
    b->tx_dropped = get_u16(&f->data[4]);
    b->rx_peak = f->data[6];
    b->rx_backlog = f->data[7];
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_can_dec_tel(const hal_can_frame_t *f, mc_can_tel_t *t)
{
    if (f->dlc != 8u) {
        return MC_CAN_ERR_DLC;
    }
    const uint32_t msg = mc_can_id_msg(f->id);
    t->seq = get_u16(&f->data[0]);
    if (msg == (uint32_t)MC_CAN_MSG_TEL_REF) {
        t->theta_ref_urad = u32_to_i32(get_u32(&f->data[2]));
        const uint16_t u = get_u16(&f->data[6]);
        t->u_mv = (int16_t)((u <= 0x7FFFu) ? (int32_t)u : ((int32_t)u - 0x10000));
    } else if (msg == (uint32_t)MC_CAN_MSG_TEL_MEAS) {
        t->theta_urad = u32_to_i32(get_u32(&f->data[2]));
        t->overruns = get_u16(&f->data[6]);
    } else if (msg == (uint32_t)MC_CAN_MSG_TEL_EST) {
        t->omega_e4 = get_i24(&f->data[2]);
        t->s_e4 = get_i24(&f->data[5]);
    } else {
        return MC_CAN_ERR_UNKNOWN_MSG;
    }
    return MC_CAN_ERR_NONE;
}
