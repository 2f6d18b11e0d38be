/* SPDX-License-Identifier: MIT */
/* hal_can_hil_frame.c - the HIL-over-CAN port's two frames; contract in hal_can_hil_frame.h. */
#include "hal_can_hil_frame.h"

#include <string.h>

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

uint32_t hal_can_hil_id(uint32_t msg, uint32_t node)
{
    return ((msg & 0x7Fu) << 4) | (node & 0x0Fu);
}

void hal_can_hil_enc_encode(hal_can_frame_t *f, uint32_t node, const hal_can_hil_enc_t *e)
{
    (void)memset(f, 0, sizeof *f);
    f->id = hal_can_hil_id(HAL_CAN_HIL_MSG_ENC, node);
    f->dlc = (uint8_t)HAL_CAN_HIL_ENC_DLC;
    put_u32(&f->data[0], e->tick);
    put_u32(&f->data[4], (uint32_t)e->counts); /* two's complement on the wire */
}

void hal_can_hil_dac_encode(hal_can_frame_t *f, uint32_t node, const hal_can_hil_dac_t *d)
{
    (void)memset(f, 0, sizeof *f);
    f->id = hal_can_hil_id(HAL_CAN_HIL_MSG_DAC, node);
    f->dlc = (uint8_t)HAL_CAN_HIL_DAC_DLC;
    put_u32(&f->data[0], d->tick);
    f->data[4] = (uint8_t)(d->dac_code & 0xFFu);
    f->data[5] = (uint8_t)(d->dac_code >> 8);
    f->data[6] = d->amp_on;
}

bool hal_can_hil_enc_decode(const hal_can_frame_t *f, hal_can_hil_enc_t *e)
{
    if (f->dlc != HAL_CAN_HIL_ENC_DLC) {
        return false;
    }
    e->tick = get_u32(&f->data[0]);
    const uint32_t u = get_u32(&f->data[4]);
    const uint32_t inv = ~u;
    /* two's-complement reinterpretation without an implementation-defined cast */
    e->counts = (u <= 0x7FFFFFFFu) ? (int32_t)u : (-(int32_t)inv - 1);
    return true;
}

bool hal_can_hil_dac_decode(const hal_can_frame_t *f, hal_can_hil_dac_t *d)
{
    if (f->dlc != HAL_CAN_HIL_DAC_DLC) {
        return false;
    }
    d->tick = get_u32(&f->data[0]);
    d->dac_code = (uint16_t)((uint16_t)f->data[4] | (uint16_t)((uint16_t)f->data[5] << 8));
    d->amp_on = f->data[6];
    return true;
}
