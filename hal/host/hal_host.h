/* SPDX-License-Identifier: MIT */
/*
 * hal_host.h - host port of hal.h, driven by the plant simulator.
 *
 * The simulator plays the hardware: before each tick it sets the encoder
 * count its plant produces, fires the tick (which calls the very function
 * a timer ISR would), then reads back the DAC code and amplifier enable to
 * drive its plant over the next period. Time advances only when the
 * simulator says so, so a run is deterministic and as fast as the CPU.
 *
 * The port is a singleton, like the hardware it stands for: one simulated
 * drive per process.
 */
#ifndef HAL_HOST_H
#define HAL_HOST_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "hal.h"

/* Return the port to its reset state (DAC 0 V, amp off, no tick, t = 0). */
void hal_host_reset(void);

void hal_host_set_encoder_counts(int32_t counts);
void hal_host_set_amp_fault(bool fault);

/* Run the registered tick once, as the timer interrupt would; returns
 * false if no tick is registered. */
bool hal_host_fire_tick(void);

/* Advance the time base; the simulator calls it once per period. */
void hal_host_advance_us(uint32_t dt_us);

/* The port's per-tick I/O (encoder, DAC, amplifier, the registered tick,
 * the time base), exported only so that hal_host_tick_io below can be
 * inline: read and written by this port's functions and by
 * hal_host_tick_io, never directly by anyone else. */
typedef struct {
    int32_t enc_counts;
    uint16_t dac_code;
    bool amp_on;
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    uint32_t now_us;
} hal_host_io_t;
extern hal_host_io_t hal_host_io_state;

/* One whole tick as the simulator's plain loop plays it (inline: its cost
 * per tick, tools/bench_sim.sh): the encoder reads counts, the tick fires,
 * the time base advances dt_us. Returns whether the amplifier is enabled
 * and, in *dac_code, the code the tick wrote. */
static inline bool hal_host_tick_io(int32_t counts, uint32_t dt_us, uint16_t *dac_code)
{
    hal_host_io_t *io = &hal_host_io_state;
    io->enc_counts = counts;
    if (io->tick_fn != NULL) {
        io->tick_fn(io->tick_ctx);
    }
    io->now_us += dt_us;
    *dac_code = io->dac_code;
    return io->amp_on;
}

/* hal_host_tick_io in two halves for a caller that registered fn(ctx)
 * as the tick itself and knows it still is the registered one (host_sim's
 * plain loop: registered before the loop, which nothing in it stops or
 * replaces): hal_host_tick_fire_fn does the encoder, the tick (fn called
 * directly instead of through the pointer) and the time base;
 * hal_host_tick_out returns what the tick left on the DAC and the
 * amplifier enable, read where the caller needs them. */
static inline void hal_host_tick_fire_fn(int32_t counts, uint32_t dt_us, hal_tick_fn_t fn,
                                         void *ctx)
{
    hal_host_io_t *io = &hal_host_io_state;
    io->enc_counts = counts;
    fn(ctx);
    io->now_us += dt_us;
}

static inline bool hal_host_tick_out(uint16_t *dac_code)
{
    const hal_host_io_t *io = &hal_host_io_state;
    *dac_code = io->dac_code;
    return io->amp_on;
}

/* Count a tick overrun, as a port's timer ISR would. */
void hal_host_note_overrun(void);

/* CAN: frames the simulated bus delivers to the drive, and frames the
 * drive sent. Queues hold HAL_HOST_CAN_QUEUE frames; inject returns false
 * when full, take returns false when empty. */
#define HAL_HOST_CAN_QUEUE 64u
bool hal_host_can_inject(const hal_can_frame_t *frame);
bool hal_host_can_take(hal_can_frame_t *frame);

uint16_t hal_host_dac_code(void);
bool hal_host_amp_enabled(void);
uint32_t hal_host_tick_period_us(void);

#endif /* HAL_HOST_H */
