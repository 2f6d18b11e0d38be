#include "hal_host.h"

#include <stddef.h>

/* The simulated hardware: one instance, as on a board. */
static struct {
    int32_t enc_counts;
    uint16_t dac_code;
    bool amp_on;
    bool amp_fault;
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    uint32_t tick_period_us;
    uint32_t now_us;
} hw;

static void reset_state(void)
{
    hw.enc_counts = 0;
    hw.dac_code = 0x8000u;
    hw.amp_on = false;
    hw.amp_fault = false;
    hw.tick_fn = NULL;
    hw.tick_ctx = NULL;
    hw.tick_period_us = 0u;
    hw.now_us = 0u;
}

void hal_host_reset(void)
{
    reset_state();
}

hal_status_t hal_init(void)
{
    reset_state();
    return HAL_OK;
}

int32_t hal_enc_read_counts(void)
{
    return hw.enc_counts;
}

void hal_dac_write_code(uint16_t code)
{
    hw.dac_code = code;
}

void hal_amp_enable(bool on)
{
    hw.amp_on = on;
    if (!on) {
        hw.dac_code = 0x8000u;
    }
}

bool hal_amp_fault(void)
{
    return hw.amp_fault;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    if (fn == NULL || period_us == 0u) {
        return HAL_ERR_PARAM;
    }
    if (hw.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hw.tick_fn = fn;
    hw.tick_ctx = ctx;
    hw.tick_period_us = period_us;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    hw.tick_fn = NULL;
    hw.tick_ctx = NULL;
    hw.tick_period_us = 0u;
}

uint32_t hal_time_us(void)
{
    return hw.now_us;
}

void hal_host_set_encoder_counts(int32_t counts)
{
    hw.enc_counts = counts;
}

void hal_host_set_amp_fault(bool fault)
{
    hw.amp_fault = fault;
}

bool hal_host_fire_tick(void)
{
    if (hw.tick_fn == NULL) {
        return false;
    }
    hw.tick_fn(hw.tick_ctx);
    return true;
}

void hal_host_advance_us(uint32_t dt_us)
{
    hw.now_us += dt_us;
}

uint16_t hal_host_dac_code(void)
{
    return hw.dac_code;
}

bool hal_host_amp_enabled(void)
{
    return hw.amp_on;
}

uint32_t hal_host_tick_period_us(void)
{
    return hw.tick_period_us;
}
