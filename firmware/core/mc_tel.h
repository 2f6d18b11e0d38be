/* SPDX-License-Identifier: MIT */
/*
 * mc_tel.h - what the last tick saw and did, in the integer units of the
 * CAN telemetry frames (docs/can.md), filled by either arithmetic's
 * pipeline (mc_pipe_wire_tel, mcq_pipe_wire_tel).
 */
#ifndef MC_TEL_H
#define MC_TEL_H

#include <stdint.h>

typedef struct {
    int32_t theta_ref_urad;
    int32_t theta_urad;
    int16_t u_mv;           /* clamped output */
    int32_t omega_e4;       /* rad/s, 1e-4, 24-bit signed range */
    int32_t s_e4;           /* switching function, 1e-4 rad/s, 24-bit signed range */
} mc_tel_wire_t;

#endif /* MC_TEL_H */
