/*
 * mc_main.c - the firmware's main() on an MCU port.
 *
 * hal_init -> mc_app_init(defaults) -> mc_app_start (the configured move) ->
 * hal_tick_start(1 ms, mc_app_tick) -> idle. All control work happens in
 * the tick interrupt; the idle loop only waits. Any start-up failure keeps
 * the drive in its safe state (0 V, amplifier off) and never starts the
 * tick, so the watchdog is never started either.
 */
#include "hal.h"
#include "hal_main.h"
#include "mc_app.h"
#include "mc_config.h"

int main(void)
{
    static mc_app_t mc_main_app; /* static storage: the tick uses it for ever */
    if (hal_init() != HAL_OK) {
        hal_amp_enable(false);
        for (;;) {
            hal_idle();
        }
    }
    mc_config_t cfg;
    mc_config_default(&cfg);
    mc_status_t st = mc_app_init(&mc_main_app, &cfg);
    if (st == MC_OK) {
        st = mc_app_start(&mc_main_app);
    }
    if ((st != MC_OK) || (hal_tick_start(MC_TICK_US, mc_app_tick, &mc_main_app) != HAL_OK)) {
        mc_app_stop(&mc_main_app);
        for (;;) {
            hal_idle();
        }
    }
    for (;;) {
        hal_idle();
    }
}
