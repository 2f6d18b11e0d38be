/* SPDX-License-Identifier: MIT */
/*
 * hal_can_hil.h - HAL port for hardware-in-the-loop over CAN: the encoder
 * comes from HIL_ENC frames, the DAC command goes out as HIL_DAC frames
 * (hal_can_hil_frame.h). Portable C: on the MCU the bxCAN driver and the
 * timer ISR call in; on the host the virtual drive does (host_sim/can).
 *
 * Timing contract (docs/can.md, "HIL timing"):
 *  - hal_dac_write_code() only latches; hal_can_hil_fire_tick() runs the
 *    registered tick and then sends exactly one HIL_DAC frame carrying the
 *    tick number of the last encoder frame, the latched code and the
 *    amplifier state. The plant pairs it with its encoder frame by tick.
 *  - An encoder frame whose tick equals the last one seen is a plant
 *    retransmission: the port re-sends the last HIL_DAC frame instead of
 *    running the tick again (hal_can_hil_on_frame returns RESEND).
 *  - An encoder frame for a tick at most HAL_CAN_HIL_REORDER_WINDOW older
 *    than the last one arrived out of order: dropped (counted in enc_old),
 *    so a reordered bus never runs the tick on an older sample. A larger
 *    step back is a plant restart and is taken as a new sample.
 *  - An encoder frame more ticks ahead than the drive's clock saw pass
 *    since the last sample (+ HAL_CAN_HIL_GAP_SLACK) is from the future:
 *    dropped (enc_future), not adopted, so a spoofed frame a few ticks
 *    ahead cannot make the drive discard the real ones.
 *  - A dropped tick the plant keeps confirming (HAL_CAN_HIL_RESYNC re-sends
 *    of it, or for a future tick its successors) means the drive's own last
 *    tick was the bad one: it follows the plant again (enc_resync).
 *  - Frames other than HIL_ENC for this node queue for hal_can_recv
 *    (HAL_CAN_HIL_QUEUE deep; overflow drops the new frame and counts it).
 */
#ifndef HAL_CAN_HIL_H
#define HAL_CAN_HIL_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"
#include "hal_can_hil_frame.h"

#define HAL_CAN_HIL_QUEUE 64u
#define HAL_CAN_HIL_REORDER_WINDOW 16u
/* A gap ahead is accepted up to the ticks the drive's clock saw pass + this. */
#define HAL_CAN_HIL_GAP_SLACK 1u
/* Rejected frames the plant confirms (the same tick re-sent, or for a
 * future tick the next one) before the drive follows them: its own last
 * tick was the bad one. */
#define HAL_CAN_HIL_RESYNC 2u

typedef struct {
    /* Put a frame on the bus; 0 sent, non-zero dropped. */
    int (*send)(void *ctx, const hal_can_frame_t *f);
    /* Free-running microseconds. */
    uint32_t (*time_us)(void *ctx);
    void *ctx;
} hal_can_hil_bus_t;

typedef enum {
    HAL_CAN_HIL_QUEUED = 0,     /* an application frame, queued */
    HAL_CAN_HIL_ENCODER = 1,    /* new encoder sample: fire the tick now */
    HAL_CAN_HIL_RESEND = 2,     /* duplicate encoder sample: DAC re-sent */
    HAL_CAN_HIL_DROPPED = 3     /* queue full, or a malformed HIL frame */
} hal_can_hil_rx_t;

/* Reset the port and attach the bus; node is the HIL node id (1..15). */
void hal_can_hil_setup(const hal_can_hil_bus_t *bus, uint32_t node);

/* Feed one frame received from the bus. */
hal_can_hil_rx_t hal_can_hil_on_frame(const hal_can_frame_t *f);

/* Run the tick, then send the HIL_DAC frame; false if no tick registered. */
bool hal_can_hil_fire_tick(void);

void hal_can_hil_set_amp_fault(bool fault);
void hal_can_hil_note_overrun(void);

typedef struct {
    uint32_t enc_frames;
    uint32_t enc_resends;
    uint32_t enc_old;       /* out-of-order encoder samples dropped */
    uint32_t enc_future;    /* encoder frames from the future dropped */
    uint32_t enc_resync;    /* times the drive followed a confirmed future tick */
    uint32_t rx_dropped;
    uint32_t tx_dropped;
    uint32_t last_tick;
} hal_can_hil_stats_t;
void hal_can_hil_stats(hal_can_hil_stats_t *out);

#endif /* HAL_CAN_HIL_H */
