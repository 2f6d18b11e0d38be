/* SPDX-License-Identifier: MIT */
/* mc_out.c - output stage: clamp to the servo-amplifier range, then code for a 16-bit bipolar DAC;
 * contract in mc_out.h. */
#include "mc_out.h"

float mc_out_dac_volts(uint16_t code)
{
    return ((float)code - 32768.0f) * MC_DAC_LSB_V;
}
