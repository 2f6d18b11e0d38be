/* SPDX-License-Identifier: MIT */
/*
 * mc_app_can.h - the drive's CAN service around the control tick, for
 * either arithmetic (it runs an mc_drive_t; mc_drive.h).
 *
 * Each 1 ms tick (mc_app_can_tick)
 *     1. takes at most MC_APP_CAN_RX_PER_TICK frames from hal_can_recv and
 *        dispatches them (mc_app_can_handle_frame),
 *     2. runs mc_drive_tick, whose supervisor checks every fault, the
 *        command timeout included (cmd_timeout; any accepted frame counts
 *        as the host being alive; armed only once the host streams
 *        HOST_HB or SETPOINT, until the drive is stopped and the stream
 *        quiet for cmd_timeout), and reacts in that tick: after a timeout
 *        the ramp to 0 V, otherwise 0 V and amplifier off,
 *     3. maps the drive state to the heartbeat's (RAMPING while the fault
 *        ramp runs),
 *     4. sends telemetry at the configured rate and the heartbeat on change
 *        and at least every MC_APP_CAN_HB_PERIOD_TICKS.
 * Without CAN traffic the control output is that of mc_drive_tick alone.
 *
 * Every frame addressed to this node is either accepted (ACK, PARAM_VALUE,
 * or silently for the streaming SETPOINT and HOST_HB) or rejected with an
 * ERROR frame and counted; a rejected frame changes nothing else.
 * Frames for other nodes and frames a drive or plant sends (heartbeat,
 * telemetry, HIL) are ignored, so two drives never answer each other.
 *
 * Nothing slow runs in the tick. PARAM_SET is checked against the schema
 * range there (mc_params_check: every in-range value builds a drive) and
 * answered at once; the drive itself is rebuilt by the main loop
 * (mc_app_can_background -> mc_drive_prepare) and taken at the next tick
 * boundary. An ENABLE that arrives while that rebuild is pending is held
 * and acknowledged by the tick that starts the drive (normally the next).
 * Saving writes flash: SAVE only sets a flag, the background does the
 * write and leaves the result, which the next tick answers (ACK or ERROR
 * storage), so frames are only ever sent from the tick (hal/stm32f4/bxcan.c:
 * one context). While a save is pending, SAVE, PARAM_SET and ENABLE are
 * refused (STATE): the record written is the acknowledged set, and flash
 * is never written while the drive runs.
 */
#ifndef MC_APP_CAN_H
#define MC_APP_CAN_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "mc_drive.h"
#include "mc_can.h"
#include "mc_params.h"

#define MC_APP_CAN_RX_PER_TICK 8u
#define MC_APP_CAN_HB_PERIOD_TICKS 100u
#define MC_APP_CAN_SAVE_NONE 0u
#define MC_APP_CAN_SAVE_OK 1u
#define MC_APP_CAN_SAVE_FAILED 2u

typedef struct {
    mc_drive_t *drive;
    const mc_store_t *store;
    mc_params_t params;         /* the acknowledged CAN set, as received */
    mc_drive_cfg_t cfg;         /* base configuration with params applied */
    mc_can_psrc_t param_src;
    uint32_t node;
    mc_can_state_t state;       /* derived from the drive after every change */
    uint16_t faults;            /* the drive's latched faults, as in the heartbeat */
    uint8_t last_error;
    uint16_t rx_errors;
    uint16_t rx_ok;
    uint32_t tick;
    uint32_t tel_div;           /* ticks per telemetry set, 0 = off */
    uint32_t tel_count;
    uint32_t hb_count;
    uint8_t hb_state;
    uint16_t hb_faults;
    int32_t pos_limit_urad;     /* |MOVE / SETPOINT target| limit */
    /* Shared with the main loop (mc_app_can_background): set by the tick,
     * cleared by the background once done. */
    volatile bool save_pending;
    volatile uint8_t save_result; /* MC_APP_CAN_SAVE_*: for the tick to answer */
    volatile uint32_t cfg_seq;  /* bumped by each accepted PARAM_SET (tick) */
    volatile uint32_t built_seq; /* the cfg_seq the background last prepared */
    bool enable_pending;        /* ENABLE held until that prepare is taken */
    uint32_t tx_dropped;        /* hal_can_send refused (queue full) */
    bool host_streaming;        /* a host streams HOST_HB/SETPOINT: timeout armed */
    uint32_t stream_quiet_ticks; /* ticks since the last HOST_HB/SETPOINT */
} mc_app_can_t;

/* Load parameters from store (NULL: defaults), apply them to *cfg and
 * initialise drive with the result (mc_drive_init). The drive starts
 * disabled, or in FAULT (param_record_corrupt) if the stored record was
 * corrupt: the host must see and clear that the defaults are in use
 * before enabling. Returns the mc_drive_init status. */
mc_status_t mc_app_can_init(mc_app_can_t *ac, mc_drive_t *drive, const mc_drive_cfg_t *cfg,
                            const mc_store_t *store);

/* Dispatch one received frame (normally called from mc_app_can_tick). */
void mc_app_can_handle_frame(mc_app_can_t *ac, const hal_can_frame_t *f);

/* The answer to a finished save, telemetry at the configured rate and the
 * heartbeat when due (normally
 * called from mc_app_can_tick; its own function so that its frames are not
 * on the stack while a received frame is dispatched). */
void mc_app_can_publish(mc_app_can_t *ac);

/* The tick with CAN service; ctx is the mc_app_can_t (hal_tick_fn_t). */
void mc_app_can_tick(void *ctx);

/* Main-loop work: rebuild the drive for changed parameters
 * (mc_drive_prepare), then a pending parameter save (may block: flash
 * erase). */
void mc_app_can_background(mc_app_can_t *ac);

#endif /* MC_APP_CAN_H */
