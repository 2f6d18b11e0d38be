/*
 * mc_main.c - the firmware's main() on an MCU port.
 *
 * hal_init -> mc_drive_init(defaults) -> mc_drive_start (the configured
 * move) -> hal_tick_start(1 ms, mc_drive_tick) -> idle. mc_drive is the
 * arithmetic the image was built with (MC_ARITH: float mc_app or fixed
 * mcq_app, firmware/app/mc_drive.h). All control work happens in the tick
 * interrupt; the idle loop only waits. Any start-up failure keeps the drive
 * in its safe state (0 V, amplifier off) and never starts the tick, so the
 * watchdog is never started either.
 */
#include "hal.h"
#include "hal_main.h"
#include "mc_drive.h"
#include "mcq_config.h"

int main(void)
{
    static mc_drive_t mc_main_drive; /* static storage: the tick uses it for ever */
    if (hal_init() != HAL_OK) {
        hal_amp_enable(false);
        for (;;) {
            hal_idle();
        }
    }
    mcq_config_t cfg;
    mcq_config_default(&cfg);
    mc_status_t st = mc_drive_init(&mc_main_drive, &cfg);
    if (st == MC_OK) {
        st = mc_drive_start(&mc_main_drive);
    }
    if ((st != MC_OK) || (hal_tick_start(MC_TICK_US, mc_drive_tick, &mc_main_drive) != HAL_OK)) {
        mc_drive_stop(&mc_main_drive);
        for (;;) {
            hal_idle();
        }
    }
    for (;;) {
        hal_idle();
    }
}
