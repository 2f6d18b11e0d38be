/* SPDX-License-Identifier: MIT */
/*
 * hal_bringup.h - what a board port shows without a debugger
 * (docs/bringup.md): a one-line boot report (serial console and a CAN boot
 * frame) and the drive state on a LED. Every port that links
 * firmware/app/mc_main.c implements hal_boot_report and hal_show_state
 * (stm32f4 fully; the template port with empty bodies to fill in).
 *
 * The boot frame is the MCU ports' own frame, sent before (or without) the
 * application, so its codec is the HAL's (hal_boot_frame_encode, library
 * hal_boot_frame): the drive's protocol (firmware/can/mc_can.h) reserves
 * its message code, lists it in mc_drive.dbc and decodes it for the host
 * tools; tests/can checks that the two agree.
 *   id (HAL_BOOT_MSG << 4) | node, dlc 8:
 *   [0] fw major  [1] fw minor  [2] fw patch
 *   [3] reset cause (bits 3:0) | clock source (bits 5:4) | DAC ok (bit 6)
 *   [4] init failure mask  [5] parameter source (bits 3:0)
 *   [6..7] DAC control register read back, little-endian
 */
#ifndef HAL_BRINGUP_H
#define HAL_BRINGUP_H

#include <stdint.h>
#include "hal.h"

/* MISRA-DEV-05: used by the ports that send the boot frame only (rule 2.5). */
// cppcheck-suppress misra-c2012-2.5
#define HAL_BOOT_MSG 0x13u          /* message code of the boot frame */
// cppcheck-suppress misra-c2012-2.5
#define HAL_BOOT_DLC 8u
// cppcheck-suppress misra-c2012-2.5
#define HAL_BOOT_NODE_DEFAULT 1u    /* node of a boot frame before the parameters are read */
// cppcheck-suppress misra-c2012-2.5
#define HAL_BOOT_PSRC_NONE 15u      /* parameter source not known (init failed) */

/* The boot frame's fields; each is masked to its width when encoded. */
typedef struct {
    uint8_t fw_major;
    uint8_t fw_minor;
    uint8_t fw_patch;
    uint8_t reset_cause;    /* 4 bits, the port's codes (stm32f4: F4_RESET_*) */
    uint8_t clk_src;        /* 2 bits, the port's codes (stm32f4: F4_CLK_*) */
    uint8_t dac_ok;         /* 1 bit: DAC control register read back as written */
    uint8_t init_fail;      /* bit mask: 1 clock, 2 DAC, 4 CAN */
    uint8_t param_src;      /* 4 bits: the application's code, or HAL_BOOT_PSRC_NONE */
    uint16_t dac_ctrl;      /* control register as read back (11 bits) */
} hal_boot_info_t;

/* Fill id, dlc and data of the boot frame of node (1..15, not checked:
 * masked to 4 bits). Cannot fail. */
void hal_boot_frame_encode(hal_can_frame_t *f, uint32_t node, const hal_boot_info_t *b);

/* After the parameters are loaded: print the boot report (firmware version,
 * reset cause, clock source, DAC read-back, parameter source: the
 * application's 4-bit code, named on the serial line for 0..3) and send
 * the CAN boot frame as node 'node'. */
void hal_boot_report(uint32_t node, uint32_t param_src);

/* The drive states a port can show (the application maps its own states
 * onto these). */
typedef enum {
    HAL_SHOW_DISABLED = 0,  /* amplifier off, nothing latched */
    HAL_SHOW_READY,         /* enabled, waiting for a command */
    HAL_SHOW_ENABLED,       /* running: the loop drives the motor */
    HAL_SHOW_RAMPING,       /* fault ramp to 0 V */
    HAL_SHOW_FAULT          /* fault latched, amplifier off */
} hal_show_t;

/* The drive state for the LED pattern; cheap, call often. */
void hal_show_state(hal_show_t state);

#endif /* HAL_BRINGUP_H */
