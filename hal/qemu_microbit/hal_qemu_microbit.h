/* SPDX-License-Identifier: MIT */
/*
 * hal_qemu_microbit.h - the PIL port on QEMU's microbit machine (BBC
 * micro:bit, nRF51822: Cortex-M0, ARMv6-M, no FPU, no divide, 16 KiB RAM),
 * whose "hardware" is the board the image plugs in (hal_qemu_board_t: the
 * PIL harness's RH-8D plant library), exactly as on the mps2 boards
 * (hal_qemu_mps2.h has the loop). Only the board's constants are its own;
 * the port's code and interface are hal_qemu_mps2's, so the one harness
 * (tests/pil/target/pil_main.c) drives either board.
 */
#ifndef HAL_QEMU_MICROBIT_H
#define HAL_QEMU_MICROBIT_H

/* SysTick counts the processor clock, 16 MHz on the nRF51 (nRF51822
 * Product Specification v3.1, 16 MHz HFCLK; QEMU hw/arm/nrf51_soc.c
 * HCLK_FRQ). */
#define HAL_QEMU_SYSCLK_HZ 16000000u

/* The bench histogram of pil_main.c in 16 KiB of RAM: 2048 bins of 4
 * instructions (4 KiB) cover ticks up to 8192 instructions; min and max
 * are kept exactly, the median to the bin. */
#define HAL_QEMU_BENCH_HIST_BINS 2048u
#define HAL_QEMU_BENCH_BIN_INSTR 4u
/* Repetitions per timed tick: one SysTick count is 62.5 instructions at
 * icount shift 0, so 64 repetitions resolve one instruction. */
#define HAL_QEMU_BENCH_REPS 64u

/* The port itself, board hook and test-bench functions: the mps2 one
 * (hal/qemu_mps2/hal_qemu_mps2.c, the same object code for ARMv6-M: it
 * takes the clock from the board, hal_qemu_board_t.sysclk_hz). */
#include "hal_qemu_mps2.h"

#endif /* HAL_QEMU_MICROBIT_H */
