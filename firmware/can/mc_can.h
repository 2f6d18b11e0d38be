/* SPDX-License-Identifier: MIT */
/*
 * mc_can.h - the drive's CAN protocol: identifiers, frame layouts, pure
 * encode/decode over hal_can_frame_t. No state, no allocation, no loops
 * whose bound depends on frame content.
 *
 * Identifier (classic, 11 bit):  id = (msg << 4) | node
 *     msg  : 7-bit message code (mc_can_msg_t), lower = higher bus priority
 *     node : 4-bit drive node id, 1..15 (0 is not a valid drive address)
 * Both directions carry the drive's node id: a command to drive 3 and the
 * heartbeat of drive 3 differ in msg only.
 *
 * All multi-byte fields are little-endian (Intel byte order in the DBC,
 * firmware/can/mc_drive.dbc). Scaled integers carry angles and voltages so
 * a DBC viewer shows them without float signals; parameter values are
 * IEEE-754 float32 (the DBC marks them SIG_VALTYPE_ 1).
 *
 * Decoders check the DLC exactly and return MC_CAN_ERR_DLC on any other
 * length; they check ranges only where the frame format itself bounds the
 * value (node ids, enum codes). Semantic limits (e.g. |target| <= limit)
 * belong to the application (firmware/app/mc_app_can.c).
 */
#ifndef MC_CAN_H
#define MC_CAN_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "hal_bringup.h"
#include "mc_config_schema.h"
#include "mc_supsm.h"

#define MC_CAN_NODE_BITS 4u
#define MC_CAN_NODE_MASK 0x00Fu
#define MC_CAN_MSG_MAX 0x7Fu
#define MC_CAN_NODE_DEFAULT 1u
/* Node 0 addresses every drive; only `disable` is defined for it (an
 * emergency stop of the whole bus). Each drive answers with its own ack. */
#define MC_CAN_NODE_BROADCAST 0u

/* Message codes (the 7 high bits of the identifier). Direction in the
 * comment: H = host tool, D = drive, P = HIL plant. */
typedef enum {
    MC_CAN_MSG_DISABLE = 0x01,      /* H->D dlc 0: amplifier off now */
    MC_CAN_MSG_HIL_ENC = 0x02,      /* P->D dlc 8: tick u32, counts i32 */
    MC_CAN_MSG_HIL_DAC = 0x03,      /* D->P dlc 7: tick u32, code u16, amp u8 */
    MC_CAN_MSG_ERROR = 0x04,        /* D->H dlc 4: code, msg, param, count */
    MC_CAN_MSG_HEARTBEAT = 0x05,    /* D->H dlc 8 */
    MC_CAN_MSG_ENABLE = 0x06,       /* H->D dlc 0: hold here, amplifier on */
    MC_CAN_MSG_CLEAR_FAULT = 0x07,  /* H->D dlc 0 */
    MC_CAN_MSG_MOVE = 0x08,         /* H->D dlc 6: target i32 urad, duration u16 ms */
    MC_CAN_MSG_SETPOINT = 0x09,     /* H->D dlc 4: theta* i32 urad, hold */
    MC_CAN_MSG_HOST_HB = 0x0A,      /* H->D dlc 0: keeps the command timeout alive */
    MC_CAN_MSG_PARAM_GET = 0x0B,    /* H->D dlc 1: param id */
    MC_CAN_MSG_PARAM_SET = 0x0C,    /* H->D dlc 5: param id, value f32 */
    MC_CAN_MSG_SAVE = 0x0D,         /* H->D dlc 0: store parameters */
    MC_CAN_MSG_ACK = 0x0E,          /* D->H dlc 1: msg code accepted */
    MC_CAN_MSG_PARAM_VALUE = 0x0F,  /* D->H dlc 5: param id, value f32 */
    MC_CAN_MSG_TEL_REF = 0x10,      /* D->H dlc 8: seq u16, theta* i32 urad, u i16 mV */
    MC_CAN_MSG_TEL_MEAS = 0x11,     /* D->H dlc 8: seq u16, theta i32 urad, overruns u16 */
    MC_CAN_MSG_TEL_EST = 0x12,      /* D->H dlc 8: seq u16, omega i24, s i24 (1e-4) */
    MC_CAN_MSG_BOOT = 0x13,         /* D->H dlc 8: version, reset cause, clock, init, DAC (MCU ports) */
    MC_CAN_MSG_DAC_TEST = 0x14,     /* H->D dlc 2: out i16 mV, DAC output with the amplifier disabled */
    MC_CAN_MSG_BUS_STATUS = 0x15    /* D->H dlc 8: receive-path counters, with the heartbeat */
} mc_can_msg_t;

/* Error codes sent in MC_CAN_MSG_ERROR (the tool prints them by name). */
typedef enum {
    MC_CAN_ERR_NONE = 0,
    MC_CAN_ERR_DLC = 1,         /* wrong data length for the message */
    MC_CAN_ERR_UNKNOWN_MSG = 2, /* not a command this drive accepts */
    MC_CAN_ERR_RANGE = 3,       /* value outside its documented range */
    MC_CAN_ERR_NONFINITE = 4,   /* NaN or infinity */
    MC_CAN_ERR_NOT_LIVE = 5,    /* parameter cannot change while enabled */
    MC_CAN_ERR_STATE = 6,       /* command not valid in the present state */
    MC_CAN_ERR_UNKNOWN_PARAM = 7,
    MC_CAN_ERR_STORAGE = 8      /* parameter record could not be written */
} mc_can_err_t;

/* Drive state reported in the heartbeat (4 bits): the supervisor's state
 * (mc_supsm.h) as seen over CAN. ENABLE goes DISABLED -> READY -> RUNNING
 * in one command, so READY is seen only if a tick falls in between. */
typedef enum {
    MC_CAN_STATE_DISABLED = 0,
    MC_CAN_STATE_ENABLED = 1,
    MC_CAN_STATE_RAMPING = 2,   /* fault ramp to 0 V before the amp turns off */
    MC_CAN_STATE_FAULT = 3,
    MC_CAN_STATE_READY = 4
} mc_can_state_t;

/* Fault bits (heartbeat bits 8..23): the supervisor's 16-bit mask
 * (MC_FAULT_* of mc_supsm.h) verbatim; named by mc_sup_fault_name and by
 * the VAL_ table of the DBC.
 * MISRA-DEV-06: names for CAN clients; the firmware uses MC_FAULT_* (rule 2.5). */
// cppcheck-suppress misra-c2012-2.5
#define MC_CAN_FAULT_TIMEOUT MC_FAULT_CMD_TIMEOUT /* host silent longer than cmd_timeout_ms */
// cppcheck-suppress misra-c2012-2.5
#define MC_CAN_FAULT_AMP MC_FAULT_AMP             /* amplifier fault line */

/* Where the parameters came from at boot (heartbeat byte 2). */
typedef enum {
    MC_CAN_PSRC_STORED = 0,     /* valid record loaded */
    MC_CAN_PSRC_EMPTY = 1,      /* no record: defaults */
    MC_CAN_PSRC_CORRUPT = 2,    /* bad magic/length/CRC: defaults */
    MC_CAN_PSRC_OLD = 3,        /* other record version: defaults */
    MC_CAN_PSRC_UNREADABLE = 4  /* the store could not be read: defaults,
                                 * fault, and SAVE refused (docs/can.md) */
} mc_can_psrc_t;

/* Parameter ids: the XC rows of mc_config_schema.h (MC_CAN_P_J_A = 0,
 * ...). Every value travels as float32.
 * MISRA-DEV-10: the constants are used (as uint32_t ids on the wire), the
 * type name documents them (rule 2.4 as cppcheck reports an unused type). */
#define MC_CAN_P_ENUM(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) MC_CAN_P_##sym = (id),
/* Counts rows: expands to "+1" per row inside (0 ...), so it cannot be parenthesised. */
#define MC_CAN_P_ONE(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) +1 /* NOLINT(bugprone-macro-parentheses) */
// cppcheck-suppress misra-c2012-2.4
typedef enum {
    MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_CAN_P_ENUM)
    MC_CAN_P_COUNT = (0 MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_CAN_P_ONE))
} mc_can_param_t;

/* Kinds of a parameter's value (mc_config_schema.h). */
#define MC_CAN_PK_REAL 0u  /* fixed = round(value * scale), unsigned */
#define MC_CAN_PK_SREAL 1u /* signed */
#define MC_CAN_PK_UINT 2u  /* a whole number */

typedef struct {
    const char *name;
    const char *unit;
    const char *doc;
    float min;
    float max;
    bool live;          /* may change while enabled */
    bool integer;       /* value must be a whole number */
    uint8_t kind;       /* MC_CAN_PK_* */
    uint32_t scale;     /* fixed unit = 1 / scale of the SI unit */
    int64_t qmin;       /* range and default in the fixed unit */
    int64_t qmax;
    int64_t qdef;
} mc_can_param_info_t;

/* Static description of a parameter, NULL for an unknown id. */
const mc_can_param_info_t *mc_can_param_info(uint32_t id);

/* --- identifiers --------------------------------------------------------- */
static inline uint32_t mc_can_id(mc_can_msg_t msg, uint32_t node)
{
    return (((uint32_t)msg & MC_CAN_MSG_MAX) << MC_CAN_NODE_BITS) | (node & MC_CAN_NODE_MASK);
}
static inline uint32_t mc_can_id_msg(uint32_t id)
{
    return (id >> MC_CAN_NODE_BITS) & MC_CAN_MSG_MAX;
}
static inline uint32_t mc_can_id_node(uint32_t id)
{
    return id & MC_CAN_NODE_MASK;
}

/* --- receive path ---------------------------------------------------------- */
/* True when drive `node` must take frame id: its own node id (any message
 * code: an unknown code is answered with an error), or the broadcast
 * `disable`. Everything else (other nodes, remote/extended ids) is foreign. */
bool mc_can_rx_for_node(uint32_t node, uint32_t id);
/* The same as acceptance rules for the port's filter (hal_can_set_filter):
 * rules[0] (id & 0x00F) == node, rules[1] exactly the broadcast disable.
 * A frame passes them (hal_can_rule_match) exactly when
 * mc_can_rx_for_node(node, id), for node 1..15 (tests/can). */
#define MC_CAN_NODE_RULES 2u
void mc_can_node_rules(uint32_t node, hal_can_rule_t rules[MC_CAN_NODE_RULES]);
/* True for an id (any node) of the commands that change the drive's
 * state: disable, enable, clear_fault, move, param_set, save, dac_test.
 * The application hands it to the port (hal_can_set_urgent), which queues
 * them apart from the streaming ones (setpoint, host_heartbeat, param_get)
 * so a stream never crowds them out. Pure: runs in the receive interrupt. */
bool mc_can_id_is_urgent(uint32_t id);

/* Fixed data length of a message code; -1 for a code we do not define. */
int mc_can_msg_dlc(uint32_t msg);
const char *mc_can_msg_name(uint32_t msg);
const char *mc_can_err_name(uint32_t err);
/* Heartbeat state name as in the DBC value table ("unknown" otherwise). */
const char *mc_can_state_name(uint32_t state);

/* --- payloads ------------------------------------------------------------ */
typedef struct { int32_t target_urad; uint16_t duration_ms; } mc_can_move_t;
typedef struct { int32_t theta_urad; } mc_can_setpoint_t;
typedef struct { uint8_t id; float value; } mc_can_param_val_t;
typedef struct { uint8_t code; uint8_t msg; uint8_t param; uint8_t count; } mc_can_error_t;
typedef struct {
    uint8_t state;          /* mc_can_state_t, 4 bits */
    uint16_t faults;        /* MC_FAULT_* mask */
    uint8_t param_src;      /* mc_can_psrc_t, 4 bits */
    uint8_t last_error;     /* mc_can_err_t of the last rejected frame */
    uint16_t rx_errors;     /* rejected frames, wraps */
    uint16_t rx_ok;         /* accepted commands, wraps */
} mc_can_heartbeat_t;
/* Receive-path counters (sent after every heartbeat; all wrap or saturate
 * as noted, so a host compares successive values). */
typedef struct {
    uint16_t rx_dropped;    /* frames the HAL queue dropped (hal_can_rx_dropped), wraps */
    uint16_t rx_foreign;    /* frames the service saw that were not for it, wraps */
    uint16_t tx_dropped;    /* frames the drive could not send, wraps */
    uint8_t rx_peak;        /* most frames taken in one tick, saturates at 255 */
    uint8_t rx_backlog;     /* ticks that left frames waiting, saturates at 255 */
} mc_can_bus_status_t;
typedef struct {
    uint16_t seq;           /* drive tick counter, low 16 bits */
    int32_t theta_ref_urad;
    int16_t u_mv;
    int32_t theta_urad;
    uint16_t overruns;
    int32_t omega_e4;       /* rad/s * 1e4, 24-bit signed */
    int32_t s_e4;           /* rad/s * 1e4, 24-bit signed */
} mc_can_tel_t;
/* Boot frame of an MCU port (hal/stm32f4: docs/bringup.md): sent once the
 * parameters are loaded, repeated every 10 s, and every 5 s while init
 * failed. The frame is the port's, sent before (or without) the drive:
 * its layout and encoder are the HAL's (hal_bringup.h,
 * hal_boot_frame_encode); the protocol reserves MC_CAN_MSG_BOOT for it
 * and decodes it (mc_can_dec_boot) for the host tools. Codes: reset_cause
 * and clk_src as the port's F4_RESET_* and F4_CLK_* (DBC value tables);
 * init_fail a bit mask (1 clock, 2 DAC, 4 CAN); param_src an
 * mc_can_psrc_t or HAL_BOOT_PSRC_NONE. */
typedef hal_boot_info_t mc_can_boot_t;
/* HIL_ENC / HIL_DAC are the HIL port's frames: their codec is
 * hal/can_hil/hal_can_hil_frame.h (tests/can checks codes and DLCs agree). */

/* Conversions used by the app and telemetry. Saturate to the field range;
 * NaN becomes 0 (callers reject non-finite values before this). */
int32_t mc_can_rad_to_urad(float rad);
int16_t mc_can_v_to_mv(float v);
int32_t mc_can_to_i24_e4(float x);

/* Encoders fill id, dlc and data; they cannot fail. */
void mc_can_enc_empty(hal_can_frame_t *f, mc_can_msg_t msg, uint32_t node);
void mc_can_enc_move(hal_can_frame_t *f, uint32_t node, const mc_can_move_t *m);
void mc_can_enc_setpoint(hal_can_frame_t *f, uint32_t node, const mc_can_setpoint_t *m);
void mc_can_enc_param_get(hal_can_frame_t *f, uint32_t node, uint8_t id);
void mc_can_enc_param(hal_can_frame_t *f, mc_can_msg_t msg, uint32_t node,
                      const mc_can_param_val_t *p);
void mc_can_enc_ack(hal_can_frame_t *f, uint32_t node, uint8_t msg);
void mc_can_enc_error(hal_can_frame_t *f, uint32_t node, const mc_can_error_t *e);
void mc_can_enc_heartbeat(hal_can_frame_t *f, uint32_t node, const mc_can_heartbeat_t *h);
void mc_can_enc_bus_status(hal_can_frame_t *f, uint32_t node, const mc_can_bus_status_t *b);
/* Telemetry takes three frames: out[0] TEL_REF, out[1] TEL_MEAS, out[2] TEL_EST. */
void mc_can_enc_tel(hal_can_frame_t out[3], uint32_t node, const mc_can_tel_t *t);
void mc_can_enc_dac_test(hal_can_frame_t *f, uint32_t node, int16_t out_mv);

/* Decoders: MC_CAN_ERR_NONE, or MC_CAN_ERR_DLC when f->dlc is not the
 * message's length (the output is then untouched). They do not check the
 * message code; the caller dispatched on it. */
mc_can_err_t mc_can_dec_move(const hal_can_frame_t *f, mc_can_move_t *m);
mc_can_err_t mc_can_dec_setpoint(const hal_can_frame_t *f, mc_can_setpoint_t *m);
mc_can_err_t mc_can_dec_param_get(const hal_can_frame_t *f, uint8_t *id);
mc_can_err_t mc_can_dec_param(const hal_can_frame_t *f, mc_can_param_val_t *p);
mc_can_err_t mc_can_dec_error(const hal_can_frame_t *f, mc_can_error_t *e);
mc_can_err_t mc_can_dec_heartbeat(const hal_can_frame_t *f, mc_can_heartbeat_t *h);
mc_can_err_t mc_can_dec_boot(const hal_can_frame_t *f, mc_can_boot_t *b);
mc_can_err_t mc_can_dec_dac_test(const hal_can_frame_t *f, int16_t *out_mv);
mc_can_err_t mc_can_dec_bus_status(const hal_can_frame_t *f, mc_can_bus_status_t *b);
/* One telemetry frame (any of the three) into the matching fields of t. */
mc_can_err_t mc_can_dec_tel(const hal_can_frame_t *f, mc_can_tel_t *t);

/* --- signal table (kept equal to mc_drive.dbc by tests/can) -------------- */
typedef struct {
    const char *name;
    uint8_t start_bit;      /* Intel bit numbering, as in the DBC */
    uint8_t length;
    bool is_signed;
    bool is_float;          /* IEEE float32 (SIG_VALTYPE_ 1) */
    float scale;
    const char *unit;
} mc_can_signal_t;

/* Field order follows the DBC message line (id, name, dlc, signals); the
 * padding costs a few bytes of flash per message. */
typedef struct { /* NOLINT(clang-analyzer-optin.performance.Padding) */
    uint8_t msg;
    const char *name;
    uint8_t dlc;
    uint8_t n_signals;
    const mc_can_signal_t *signals;
} mc_can_msg_desc_t;

/* MISRA-DEV-11: the size follows the initializer and is exported as
 * mc_can_msg_table_len, so an added message cannot disagree with a
 * hand-written bound (rule 8.11). */
// cppcheck-suppress misra-c2012-8.11
extern const mc_can_msg_desc_t mc_can_msg_table[];
extern const uint32_t mc_can_msg_table_len;

#endif /* MC_CAN_H */
