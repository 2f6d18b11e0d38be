/* SPDX-License-Identifier: MIT */
/*
 * mcq_out.h - fixed-point twin of mc_out: clamp, then the 16-bit offset-
 * binary DAC code (0x8000 = 0 V, LSB = 20/65536 V; see mc_out.h).
 *
 * Volts are Q24 (int32). code = 32768 + round(u 65536 / 20) with
 * u 65536/20 = u_q24 / 5120, rounded half away from zero (as lroundf) and
 * saturated to [0, 65535]; the division by 5120 is a shift by 10 and an
 * exact multiply-shift by the reciprocal of 5 (52429 >> 18, exact below
 * 2^18, i.e. |u| < 256 V; beyond, the code saturates anyway), all in
 * 32-bit words, so no divide instruction or helper is used.
 */
#ifndef MCQ_OUT_H
#define MCQ_OUT_H

#include <stdint.h>

/* Clamp u to [-limit, +limit], limit >= 0. */
int32_t mcq_out_clamp_q24(int32_t u_q24, int32_t limit_q24);
uint16_t mcq_out_dac_code(int32_t u_q24);
/* The voltage a code produces, Q24 (exact: one LSB is 5120 in Q24). */
int32_t mcq_out_dac_q24(uint16_t code);

#endif /* MCQ_OUT_H */
