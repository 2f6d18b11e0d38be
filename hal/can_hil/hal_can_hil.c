/* SPDX-License-Identifier: MIT */
/* hal_can_hil.c - HAL port for hardware-in-the-loop over CAN: the encoder comes from HIL_ENC
 * frames, the DAC command goes out as HIL_DAC frames (hal_can_hil_frame.h); contract in
 * hal_can_hil.h. */
#include "hal_can_hil.h"

#include <stddef.h>
#include <string.h>
#include "hal_can_hil_frame.h"

/* The port is a singleton like the hardware it replaces. */
typedef struct {
    hal_can_hil_bus_t bus;
    uint32_t node;
    hal_can_frame_t rx[HAL_CAN_HIL_QUEUE];
    uint32_t rx_head;
    uint32_t rx_count;
    int32_t enc_counts;
    bool have_enc;
    uint16_t dac_code;
    bool amp_on;
    bool amp_fault;
    bool dac_test;          /* hal_dac_test_hold: dac_code held */
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    uint32_t overruns;
    hal_can_frame_t last_dac;
    bool have_dac;
    uint32_t last_enc_us;   /* hal_time_us when the last sample was adopted */
    uint32_t cand_tick;     /* the last future frame dropped */
    uint32_t cand_seen;     /* frames that confirmed it (same tick, or the next) */
    hal_can_hil_stats_t st;
} hil_hw_t;
static hil_hw_t hw;

void hal_can_hil_setup(const hal_can_hil_bus_t *bus, uint32_t node)
{
    const hal_can_hil_bus_t b = *bus;
    (void)memset(&hw, 0, sizeof hw);
    hw.bus = b;
    hw.node = node;
    hw.dac_code = 0x8000u;
}

hal_status_t hal_init(void)
{
    hw.dac_code = 0x8000u;
    hw.amp_on = false;
    hw.rx_count = 0u;
    return (hw.bus.send != NULL) ? HAL_OK : HAL_ERR_HW;
}

int32_t hal_enc_read_counts(void)
{
    return hw.enc_counts;
}

void hal_dac_write_code(uint16_t code)
{
    if (!hw.dac_test) {
        hw.dac_code = code;
    }
}

hal_status_t hal_dac_test_hold(uint16_t code)
{
    if (hw.amp_on) {
        return HAL_ERR_BUSY;
    }
    hw.dac_test = (code != 0x8000u);
    hw.dac_code = code;
    return HAL_OK;
}

void hal_amp_enable(bool on)
{
    hw.dac_test = false;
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
    if ((fn == NULL) || (period_us == 0u)) {
        return HAL_ERR_PARAM;
    }
    if (hw.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hw.tick_fn = fn;
    hw.tick_ctx = ctx;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    hw.tick_fn = NULL;
    hw.tick_ctx = NULL;
}

uint32_t hal_tick_overruns(void)
{
    return hw.overruns;
}

uint32_t hal_time_us(void)
{
    return (hw.bus.time_us != NULL) ? hw.bus.time_us(hw.bus.ctx) : 0u;
}

hal_status_t hal_can_send(const hal_can_frame_t *frame)
{
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->dlc > 8u)) {
        return HAL_ERR_PARAM;
    }
    if ((hw.bus.send == NULL) || (hw.bus.send(hw.bus.ctx, frame) != 0)) {
        hw.st.tx_dropped++;
        return HAL_ERR_BUSY;
    }
    return HAL_OK;
}

bool hal_can_recv(hal_can_frame_t *frame)
{
    if ((frame == NULL) || (hw.rx_count == 0u)) {
        return false;
    }
    *frame = hw.rx[hw.rx_head];
    hw.rx_head = (hw.rx_head + 1u) % HAL_CAN_HIL_QUEUE;
    hw.rx_count--;
    return true;
}

/* A rejected encoder frame (old or from the future) that the plant keeps
 * confirming: the drive's own last tick is the wrong one (it came from a
 * bad frame), so after HAL_CAN_HIL_RESYNC confirmations it follows the
 * plant again. A re-send of the same tick confirms (lockstep re-sends it
 * every 20 ms); for a future tick the next one does too (free-running). */
static bool confirmed(uint32_t tick, bool future)
{
    const uint32_t d = tick - hw.cand_tick;
    const bool same = (hw.cand_seen > 0u) && ((d == 0u) || (future && (d == 1u)));
    hw.cand_seen = same ? (hw.cand_seen + 1u) : 1u;
    hw.cand_tick = tick;
    if (hw.cand_seen > HAL_CAN_HIL_RESYNC) {
        hw.st.enc_resync++;
        return true;
    }
    return false;
}

/* Ahead of the next tick by more than the drive's own clock allows since
 * the last sample: a plant running free loses frames, and gaps as long as
 * the time that passed (+ HAL_CAN_HIL_GAP_SLACK) are real; more is a frame
 * from the future, dropped, so one spoofed frame cannot make the drive
 * discard every real one. */
static bool is_future(uint32_t ahead)
{
    if (ahead == 1u) {
        return false;
    }
    const uint32_t elapsed_ticks = (hal_time_us() - hw.last_enc_us) / 1000u;
    return ahead > (elapsed_ticks + HAL_CAN_HIL_GAP_SLACK);
}

uint32_t hal_can_rx_dropped(void)
{
    return hw.st.rx_dropped;
}

hal_can_hil_rx_t hal_can_hil_on_frame(const hal_can_frame_t *f)
{
    if (hal_can_hil_id(HAL_CAN_HIL_MSG_ENC, hw.node) == f->id) {
        hal_can_hil_enc_t e;
        if (!hal_can_hil_enc_decode(f, &e)) {
            hw.st.rx_dropped++;
            return HAL_CAN_HIL_DROPPED;
        }
        if (hw.have_enc && (e.tick == hw.st.last_tick)) {
            hw.st.enc_resends++;
            if (hw.have_dac) {
                (void)hal_can_send(&hw.last_dac);
            }
            return HAL_CAN_HIL_RESEND;
        }
        const uint32_t back = hw.st.last_tick - e.tick; /* modular: ticks wrap */
        const uint32_t ahead = e.tick - hw.st.last_tick;
        if (hw.have_enc && (back >= 1u) && (back <= HAL_CAN_HIL_REORDER_WINDOW) &&
            !confirmed(e.tick, false)) {
            hw.st.enc_old++;
            return HAL_CAN_HIL_DROPPED;
        }
        if (hw.have_enc && (ahead < 0x80000000u) && is_future(ahead) &&
            !confirmed(e.tick, true)) {
            hw.st.enc_future++;
            return HAL_CAN_HIL_DROPPED;
        }
        hw.enc_counts = e.counts;
        hw.st.last_tick = e.tick;
        hw.have_enc = true;
        hw.last_enc_us = hal_time_us();
        hw.cand_seen = 0u;
        hw.st.enc_frames++;
        return HAL_CAN_HIL_ENCODER;
    }
    if (hw.rx_count >= HAL_CAN_HIL_QUEUE) {
        hw.st.rx_dropped++;
        return HAL_CAN_HIL_DROPPED;
    }
    hw.rx[(hw.rx_head + hw.rx_count) % HAL_CAN_HIL_QUEUE] = *f;
    hw.rx_count++;
    return HAL_CAN_HIL_QUEUED;
}

bool hal_can_hil_fire_tick(void)
{
    if (hw.tick_fn == NULL) {
        return false;
    }
    hw.tick_fn(hw.tick_ctx);
    /* The DAC output as the hardware would show it: 0 V with the amplifier
     * off, except a bring-up test code (hal_dac_test_hold). */
    const uint16_t code = (hw.amp_on || hw.dac_test) ? hw.dac_code : 0x8000u;
    const hal_can_hil_dac_t d = {hw.st.last_tick, code, hw.amp_on ? 1u : 0u};
    hal_can_hil_dac_encode(&hw.last_dac, hw.node, &d);
    hw.have_dac = true;
    (void)hal_can_send(&hw.last_dac);
    return true;
}

void hal_can_hil_set_amp_fault(bool fault)
{
    hw.amp_fault = fault;
}

void hal_can_hil_note_overrun(void)
{
    hw.overruns++;
}

void hal_can_hil_stats(hal_can_hil_stats_t *out)
{
    *out = hw.st;
}
