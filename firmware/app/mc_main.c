/* SPDX-License-Identifier: MIT */
/*
 * mc_main.c - the firmware's main() on an MCU port, for either arithmetic
 * (MC_ARITH=float, e.g. stm32f4; MC_ARITH=fixed, e.g. the Cortex-M0
 * template port).
 *
 * The drive is commanded over CAN: hal_init -> mc_app_can_init
 * (parameters from the port's store, hal_store.h; defaults if it is
 * empty, FAULT param_record_corrupt if the record is bad) ->
 * hal_tick_start(1 ms, mc_app_can_tick) -> idle loop running
 * mc_app_can_background (a drive rebuilt for new parameters, a requested
 * parameter save). The drive starts disabled and moves only when the host
 * enables it and sends a MOVE or SETPOINT (docs/can.md). The port reports
 * the boot and shows the drive state on a LED (hal_bringup.h).
 *
 * All control work happens in the tick interrupt. Any start-up failure
 * keeps the drive in its safe state (0 V, amplifier off) and never starts
 * the tick, so the watchdog is never started either.
 */
#include "hal.h"
#include "hal_main.h"
#include "hal_bringup.h"
#include "hal_store.h"
#include "mc_app_can.h"
#include "mc_drive.h"

/* The heartbeat's state as the port's LED shows it (hal_bringup.h). */
static hal_show_t mc_main_show(mc_can_state_t st)
{
    hal_show_t s;
    switch (st) {
    case MC_CAN_STATE_ENABLED:
        s = HAL_SHOW_ENABLED;
        break;
    case MC_CAN_STATE_READY:
        s = HAL_SHOW_READY;
        break;
    case MC_CAN_STATE_RAMPING:
        s = HAL_SHOW_RAMPING;
        break;
    case MC_CAN_STATE_FAULT:
        s = HAL_SHOW_FAULT;
        break;
    case MC_CAN_STATE_DISABLED:
    default:
        s = HAL_SHOW_DISABLED;
        break;
    }
    return s;
}

static void mc_main_halt(void)
{
    hal_amp_enable(false);
    for (;;) {
        hal_idle();
    }
}

int main(void)
{
    /* Static storage: the tick uses them for ever. */
    static mc_drive_t mc_main_drive;
    static mc_app_can_t mc_main_can;
    static mc_drive_cfg_t mc_main_cfg;
    if (hal_init() != HAL_OK) {
        mc_main_halt();
    }
    mc_drive_cfg_default(&mc_main_cfg, (MC_HAVE_FLOAT != 0) ? MC_ARITH_FLOAT : MC_ARITH_FIXED);
    const mc_status_t st =
        mc_app_can_init(&mc_main_can, &mc_main_drive, &mc_main_cfg, hal_param_store());
    if (st == MC_OK) {
        /* Serial line and CAN boot frame (hal_bringup.h), before the tick. */
        hal_boot_report(mc_main_can.node, (uint32_t)mc_main_can.param_src);
    }
    if ((st != MC_OK) || (hal_tick_start(MC_TICK_US, mc_app_can_tick, &mc_main_can) != HAL_OK)) {
        mc_main_halt();
    }
    for (;;) {
        /* Requests come from the tick; a WFI wakes on every tick, so the
         * work starts within 1 ms. The tick never builds or writes flash. */
        mc_app_can_background(&mc_main_can);
        hal_show_state(mc_main_show(mc_main_can.state));
        hal_idle();
    }
}
