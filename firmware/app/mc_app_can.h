/* SPDX-License-Identifier: MIT */
/*
 * mc_app_can.h - the drive's CAN service around the control tick, for
 * either arithmetic (it runs an mc_drive_t; mc_drive.h).
 *
 * Each 1 ms tick (mc_app_can_tick)
 *     1. takes at most MC_APP_CAN_RX_PER_TICK frames from hal_can_recv and
 *        dispatches them (mc_app_can_handle_frame); the bound is above what
 *        a 1 Mbit/s bus can carry in 1 ms, so the queue never grows while
 *        the tick runs, and the port's filter (hal_can_set_filter)
 *        keeps other nodes' traffic out of the queue altogether,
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
 * Frames for other nodes (counted in rx_foreign) and frames a drive or
 * plant sends (heartbeat, telemetry, HIL) are ignored, so two drives never
 * answer each other. `disable` to the broadcast node 0 is taken by every
 * drive. After each heartbeat a BUS_STATUS frame reports the receive-path
 * counters (frames the port dropped, foreign frames, send failures).
 *
 * An unreadable store (param_src UNREADABLE) latches the parameter fault,
 * and SAVE is refused (STORAGE) so the record that may still be there is
 * not overwritten, unless mc_app_can_allow_overwrite() was called (the
 * host's virtual drive: --force-overwrite).
 *
 * Parameters (images with float arithmetic): a PARAM_SET, and the stored
 * record at boot, must also pass mc_config_check_combination with the
 * drive's stale-encoder voltage, and a MOVE mc_config_check_move (a few
 * dozen float operations, bounded: the boundary check of a frame, not a
 * build). pos_limit also sets the supervisor's position window, at
 * +-(pos_limit + following limit): taken with the rebuild below.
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

/* A classic frame is at least 47 bits (44 + 3 intermission, dlc 0), so a
 * 1 Mbit/s bus carries at most 21.3 frames per 1 ms tick: 32 drains it. */
#define MC_APP_CAN_RX_PER_TICK 32u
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
    uint16_t rx_foreign;        /* frames seen that were not for this node */
    uint8_t rx_peak;            /* most frames taken in one tick */
    uint8_t rx_backlog;         /* ticks that hit MC_APP_CAN_RX_PER_TICK */
    bool overwrite_ok;          /* SAVE may replace an unreadable store */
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
    /* Scratch of the combination checks, here rather than on the tick stack:
     * the candidate parameter set, and the configuration it gives in the
     * drive's arithmetic (the float rules for a float drive, their integer
     * form, mcq_config.h, for a fixed one). */
    mc_params_t cand_params;
#if MC_HAVE_FLOAT
    mc_config_t cand_cfg;
#endif
#if MC_HAVE_FIXED
    mcq_config_t cand_q;
#endif
} mc_app_can_t;

/* Load parameters from store (NULL: defaults), apply them to *cfg and
 * initialise drive with the result (mc_drive_init). The drive starts
 * disabled, or in FAULT (param_record_corrupt) if the stored record was
 * corrupt: the host must see and clear that the defaults are in use
 * before enabling; also when the store could not be read (UNREADABLE) or
 * a stored set breaks a combination rule (then CORRUPT, defaults).
 * Sets the port's receive filter to the node. Returns the mc_drive_init
 * status. */
mc_status_t mc_app_can_init(mc_app_can_t *ac, mc_drive_t *drive, const mc_drive_cfg_t *cfg,
                            const mc_store_t *store);

/* Let SAVE replace a store that could not be read at boot (the operator
 * said so: virtual_drive --force-overwrite). */
void mc_app_can_allow_overwrite(mc_app_can_t *ac);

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
