/* SPDX-License-Identifier: MIT */
/*
 * hal_qemu_mps2.h - the QEMU port: hal.h on QEMU's mps2-an385 (Cortex-M3)
 * and mps2-an386 (Cortex-M4F) boards. The boards have no motor, so the
 * port's encoder and amplifier are a "board" the image supplies
 * (hal_qemu_board_t): the PIL harness (tests/pil/target/pil_main.c) plugs
 * in the RH-8D plant library; the port itself knows no plant.
 *
 * Each SysTick interrupt (1 ms of the 25 MHz processor clock) runs one step
 * of the same loop as host_sim:
 *     encoder counts <- board encoder
 *     registered tick (the firmware's mc_drive_tick, or a wrapper)
 *     observer (metrics; sees the board before it moves)
 *     board moves 1 ms with the DAC voltage held (0 V if disabled)
 */
#ifndef HAL_QEMU_MPS2_H
#define HAL_QEMU_MPS2_H

#include <stdint.h>
#include "hal.h"

/* Processor clock of both boards in QEMU (hw/arm/mps2.c: 25 MHz). */
#if !defined(HAL_QEMU_SYSCLK_HZ) /* another board (hal_qemu_microbit.h) sets its own */
#define HAL_QEMU_SYSCLK_HZ 25000000u
#endif

/* The hardware behind the port's encoder and DAC. */
typedef struct {
    /* The encoder count now (read at hal_init and at each tick's start). */
    int32_t (*encoder)(void *ctx);
    /* The amplifier output u_v (0 when disabled) held for dt_s. */
    void (*apply)(void *ctx, double u_v, double dt_s);
    void *ctx;
    /* The processor clock SysTick counts (HAL_QEMU_SYSCLK_HZ of the board's
     * header), whole MHz; the one board-specific figure the port needs. */
    uint32_t sysclk_hz;
} hal_qemu_board_t;

/* Before hal_init; b must stay valid. */
void hal_qemu_set_board(const hal_qemu_board_t *b);

/* Called after every tick, before the plant step; NULL for none. */
void hal_qemu_set_observer(hal_tick_fn_t fn, void *ctx);

/* Stop the tick by itself after this many ticks (0 = run forever). */
void hal_qemu_set_tick_limit(uint32_t ticks);

/* Ticks run so far, and whether the tick limit has been reached. */
uint32_t hal_qemu_ticks(void);
int hal_qemu_done(void);


/* SysTick current value (counts down at HAL_QEMU_SYSCLK_HZ from the
 * reload value) and the elapsed processor clocks between two readings
 * taken less than one tick period apart. */
uint32_t hal_qemu_systick_now(void);
uint32_t hal_qemu_systick_elapsed(uint32_t earlier, uint32_t later);

#endif /* HAL_QEMU_MPS2_H */
