/* SPDX-License-Identifier: MIT */
/*
 * hal.h - the one hardware interface of the drive.
 *
 * The portable control core never includes this header; the application
 * (firmware/app) does, and exactly one port implements it, chosen by CMake
 * (MC_PORT): hal/host on the plant simulator, and MCU ports beside it.
 *
 * Contract common to all ports:
 *  - Every function here may be called from the tick ISR; none blocks.
 *  - hal_dac_write_code() takes a 16-bit offset-binary code for a bipolar
 *    +/-10 V DAC (0x8000 = 0 V, see firmware/core/mc_out.h for the coding).
 *  - At reset, and whenever the amplifier is disabled, the port drives the
 *    DAC to 0 V.
 */
#ifndef HAL_H
#define HAL_H

#include <stdbool.h>
#include <stdint.h>

typedef enum {
    HAL_OK = 0,
    HAL_ERR_PARAM = -1,     /* argument out of range */
    HAL_ERR_BUSY = -2,      /* resource already in use */
    HAL_ERR_HW = -3         /* the peripheral did not respond */
} hal_status_t;

typedef void (*hal_tick_fn_t)(void *ctx);

/* Board bring-up: clocks, pins, peripherals; DAC at 0 V, amplifier off. */
hal_status_t hal_init(void);

/* Multi-turn encoder position in counts, overflow-safe (wraps modulo 2^32
 * only after 2^31 counts, ~23,800 output turns at 90,000 counts/rev). */
int32_t hal_enc_read_counts(void);

/* Latch a DAC code onto the servo-amplifier input. */
void hal_dac_write_code(uint16_t code);

/* Amplifier enable output; disabling also drives the DAC to 0 V. */
void hal_amp_enable(bool on);

/* Bring-up DAC test (docs/bringup.md; CAN dac_test): only while the
 * amplifier is disabled, hold code on the DAC instead of 0 V so the output
 * can be measured while the amplifier cannot drive the motor. Held until
 * the next hal_amp_enable() (either way) or a call with 0x8000;
 * hal_dac_write_code() is ignored meanwhile. HAL_ERR_BUSY while the
 * amplifier is enabled. */
hal_status_t hal_dac_test_hold(uint16_t code);

/* True while the amplifier reports a fault on its fault line. */
bool hal_amp_fault(void);

/* Call fn(ctx) every period_us from the control-tick interrupt. Only one
 * tick may be registered: a second start returns HAL_ERR_BUSY. */
hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx);
void hal_tick_stop(void);

/* Ticks that were due while the previous tick was still running. */
uint32_t hal_tick_overruns(void);

/* Free-running time base in microseconds, wrapping modulo 2^32. */
uint32_t hal_time_us(void);

/* Classic CAN frame, 11-bit identifier, 0..8 data bytes. */
typedef struct {
    uint32_t id;
    uint8_t dlc;
    uint8_t data[8];
} hal_can_frame_t;

/* Queue a frame for transmission; HAL_ERR_BUSY when the transmit queue is
 * full, HAL_ERR_PARAM for an id above 0x7FF or a dlc above 8. */
hal_status_t hal_can_send(const hal_can_frame_t *frame);

/* One acceptance rule over 11-bit identifiers, plain numbers the
 * application chooses (the HAL knows no protocol): a frame passes when
 * (frame id & mask) == (id & mask); a mask bit 1 means "must match". Only
 * classic data frames with standard ids are ever received. */
typedef struct {
    uint16_t id;            /* 0..0x7FF; bits outside the mask are ignored */
    uint16_t mask;          /* 0..0x7FF */
} hal_can_rule_t;

/* Rules every port takes in hal_can_set_filter (bxCAN: one filter bank in
 * dual 16-bit mask mode holds two). */
#define HAL_CAN_FILTER_MAX 2u

/* The application's class of a received identifier: true for the frames
 * a port with two receive queues hands out first (hal_can_set_urgent).
 * Runs in the port's receive interrupt: pure and bounded, no HAL call. */
typedef bool (*hal_can_urgent_fn_t)(uint32_t id);

/* Pop the oldest received frame into *frame; false when none is waiting.
 * A port may hand out the frames the application calls urgent
 * (hal_can_set_urgent) ahead of frames that came earlier (bxCAN: a
 * separate ring). */
bool hal_can_recv(hal_can_frame_t *frame);

/* Receive only frames that pass one of rules[0..n-1]; n = 0 receives
 * nothing. Ports with acceptance filters program them (bxCAN: bank 0, so
 * other traffic costs no CPU); the others return HAL_OK and leave the
 * check to the application. HAL_ERR_PARAM, and nothing changed, for
 * rules == NULL with n > 0, n > HAL_CAN_FILTER_MAX, or an id or mask above
 * 0x7FF. */
hal_status_t hal_can_set_filter(const hal_can_rule_t *rules, uint32_t n);

/* Frames whose id is_urgent(id) calls urgent are handed out first by a
 * port with two receive queues, so a stream can never push out a command;
 * NULL (the state after hal_init): nothing is urgent. Set it before
 * hal_can_set_filter opens reception (the receive interrupt reads it, no
 * lock). Ports with one queue ignore it. */
void hal_can_set_urgent(hal_can_urgent_fn_t is_urgent);

/* Validity of a rule table for hal_can_set_filter (id and mask within 11
 * bits, rules != NULL when n > 0, n <= max): what every port checks
 * (hal/common/hal_can_rules.c, linked with hal_api). */
bool hal_can_rules_ok(const hal_can_rule_t *rules, uint32_t n, uint32_t max);

/* Received frames the port had to drop (receive queue full, hardware
 * overrun, unsupported frame), running count since hal_init. */
uint32_t hal_can_rx_dropped(void);

#endif /* HAL_H */
