/* SPDX-License-Identifier: MIT */
/*
 * hal_bringup.h - what a board port shows without a debugger
 * (docs/bringup.md): a one-line boot report (serial console and a CAN boot
 * frame) and the drive state on a LED. Every port that links
 * firmware/app/mc_main.c implements it (stm32f4 fully; the template port
 * with empty bodies to fill in).
 */
#ifndef HAL_BRINGUP_H
#define HAL_BRINGUP_H

#include <stdint.h>

/* After the parameters are loaded: print the boot report (firmware version,
 * reset cause, clock source, DAC read-back, parameter source: an
 * mc_can_psrc_t) and send the CAN boot frame as node 'node'. */
void hal_boot_report(uint32_t node, uint32_t param_src);

/* The drive state (mc_can_state_t) for the LED pattern; cheap, call often. */
void hal_show_state(uint32_t state);

#endif /* HAL_BRINGUP_H */
