/* SPDX-License-Identifier: MIT */
/*
 * hal_qemu_microbit.h - the PIL port on QEMU's microbit machine (BBC
 * micro:bit, nRF51822: Cortex-M0, ARMv6-M, no FPU, no divide, 16 KiB RAM),
 * whose "hardware" is the board the image plugs in (hal_qemu_board_t: the
 * PIL harness's RH-8D plant library), exactly as on the mps2 boards
 * (hal_qemu_mps2.h has the loop). The test-bench functions are the same as
 * hal_qemu_mps2.h's, so the one harness (tests/pil/target/pil_main.c)
 * drives either board.
 */
#ifndef HAL_QEMU_MICROBIT_H
#define HAL_QEMU_MICROBIT_H

#include <stdint.h>
#include "hal.h"

/* SysTick counts the processor clock, 16 MHz on the nRF51 (nRF51822
 * Product Specification v3.1, 16 MHz HFCLK; QEMU hw/arm/nrf51_soc.c
 * HCLK_FRQ). */
#define HAL_QEMU_SYSCLK_HZ 16000000u

/* The bench histogram of pil_main.c in 16 KiB of RAM: 2048 bins of 4
 * instructions (4 KiB) cover ticks up to 8192 instructions; min and max
 * are kept exactly, the median to the bin. */
/* MISRA-DEV-05: these three are read by the PIL harness (tests/pil/target),
 * outside the analysed set. */
// cppcheck-suppress misra-c2012-2.5
#define HAL_QEMU_BENCH_HIST_BINS 2048u
// cppcheck-suppress misra-c2012-2.5
#define HAL_QEMU_BENCH_BIN_INSTR 4u
/* Repetitions per timed tick: one SysTick count is 62.5 instructions at
 * icount shift 0, so 64 repetitions resolve one instruction. */
// cppcheck-suppress misra-c2012-2.5
#define HAL_QEMU_BENCH_REPS 64u

/* The hardware behind the port's encoder and DAC (as hal_qemu_mps2.h). */
typedef struct {
    /* The encoder count now (read at hal_init and at each tick's start). */
    int32_t (*encoder)(void *ctx);
    /* The amplifier output u_v (0 when disabled) held for dt_s. */
    void (*apply)(void *ctx, double u_v, double dt_s);
    void *ctx;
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

#endif /* HAL_QEMU_MICROBIT_H */
