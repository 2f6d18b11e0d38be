/* SPDX-License-Identifier: MIT */
/* hal_host.c - host port of hal.h, driven by the plant simulator; contract in hal_host.h. */
#include "hal_host.h"

#include <stddef.h>

typedef struct {
    hal_can_frame_t buf[HAL_HOST_CAN_QUEUE];
    uint32_t head;  /* next to pop */
    uint32_t count;
} can_queue_t;

/* The simulated hardware: one instance, as on a board. */
static struct {
    can_queue_t can_rx;     /* bus -> drive */
    can_queue_t can_tx;     /* drive -> bus */
    uint32_t overruns;
    bool amp_fault;
    bool dac_test;          /* hal_dac_test_hold: dac_code held */
    uint32_t tick_period_us;
    uint32_t can_rx_dropped;    /* injected frames the full rx queue refused */
} hw;

/* Encoder, DAC, amplifier, tick and time base (hal_host.h). */
hal_host_io_t hal_host_io_state;

static void reset_state(void)
{
    hw.can_rx.head = 0u;
    hw.can_rx.count = 0u;
    hw.can_rx_dropped = 0u;
    hw.can_tx.head = 0u;
    hw.can_tx.count = 0u;
    hw.overruns = 0u;
    hal_host_io_state.enc_counts = 0;
    hal_host_io_state.dac_code = 0x8000u;
    hal_host_io_state.amp_on = false;
    hw.amp_fault = false;
    hal_host_io_state.tick_fn = NULL;
    hal_host_io_state.tick_ctx = NULL;
    hw.tick_period_us = 0u;
    hal_host_io_state.now_us = 0u;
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
    return hal_host_io_state.enc_counts;
}

void hal_dac_write_code(uint16_t code)
{
    if (!hw.dac_test) {
        hal_host_io_state.dac_code = code;
    }
}

hal_status_t hal_dac_test_hold(uint16_t code)
{
    if (hal_host_io_state.amp_on) {
        return HAL_ERR_BUSY;
    }
    hw.dac_test = (code != 0x8000u);
    hal_host_io_state.dac_code = code;
    return HAL_OK;
}

void hal_amp_enable(bool on)
{
    hw.dac_test = false;
    hal_host_io_state.amp_on = on;
    if (!on) {
        hal_host_io_state.dac_code = 0x8000u;
    }
}

bool hal_amp_fault(void)
{
    return hw.amp_fault;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    if ((fn == NULL) || (period_us == 0u)) {
        return HAL_ERR_PARAM;
    }
    if (hal_host_io_state.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hal_host_io_state.tick_fn = fn;
    hal_host_io_state.tick_ctx = ctx;
    hw.tick_period_us = period_us;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    hal_host_io_state.tick_fn = NULL;
    hal_host_io_state.tick_ctx = NULL;
    hw.tick_period_us = 0u;
}

uint32_t hal_time_us(void)
{
    return hal_host_io_state.now_us;
}

void hal_host_set_encoder_counts(int32_t counts)
{
    hal_host_io_state.enc_counts = counts;
}

void hal_host_set_amp_fault(bool fault)
{
    hw.amp_fault = fault;
}

bool hal_host_fire_tick(void)
{
    if (hal_host_io_state.tick_fn == NULL) {
        return false;
    }
    hal_host_io_state.tick_fn(hal_host_io_state.tick_ctx);
    return true;
}

void hal_host_advance_us(uint32_t dt_us)
{
    hal_host_io_state.now_us += dt_us;
}

uint16_t hal_host_dac_code(void)
{
    return hal_host_io_state.dac_code;
}

bool hal_host_amp_enabled(void)
{
    return hal_host_io_state.amp_on;
}

uint32_t hal_host_tick_period_us(void)
{
    return hw.tick_period_us;
}

uint32_t hal_tick_overruns(void)
{
    return hw.overruns;
}

void hal_host_note_overrun(void)
{
    hw.overruns++;
}

static bool queue_push(can_queue_t *q, const hal_can_frame_t *f)
{
    if (q->count >= HAL_HOST_CAN_QUEUE) {
        return false;
    }
    q->buf[(q->head + q->count) % HAL_HOST_CAN_QUEUE] = *f;
    q->count++;
    return true;
}

static bool queue_pop(can_queue_t *q, hal_can_frame_t *f)
{
    if (q->count == 0u) {
        return false;
    }
    *f = q->buf[q->head];
    q->head = (q->head + 1u) % HAL_HOST_CAN_QUEUE;
    q->count--;
    return true;
}

hal_status_t hal_can_send(const hal_can_frame_t *frame)
{
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->dlc > 8u)) {
        return HAL_ERR_PARAM;
    }
    return queue_push(&hw.can_tx, frame) ? HAL_OK : HAL_ERR_BUSY;
}

bool hal_can_recv(hal_can_frame_t *frame)
{
    return (frame != NULL) && queue_pop(&hw.can_rx, frame);
}

bool hal_host_can_inject(const hal_can_frame_t *frame)
{
    if (frame == NULL) {
        return false;
    }
    if (!queue_push(&hw.can_rx, frame)) {
        hw.can_rx_dropped++;
        return false;
    }
    return true;
}

uint32_t hal_can_rx_dropped(void)
{
    return hw.can_rx_dropped;
}

bool hal_host_can_take(hal_can_frame_t *frame)
{
    return (frame != NULL) && queue_pop(&hw.can_tx, frame);
}

