/* SPDX-License-Identifier: MIT */
/*
 * hal_can_hil_frame.h - the HIL-over-CAN port's two frames, owned by the
 * port (the drive's application protocol, firmware/can/mc_can.h, reserves
 * their message codes and lists them in mc_drive.dbc; tests/can checks the
 * two agree). Pure encode/decode, no state, so the plant side (host_sim
 * hil) links it without the port itself.
 *
 * Identifier (11 bit): (msg << 4) | node, node 1..15, as mc_can.h.
 *   HIL_ENC (plant -> drive) dlc 8: tick u32, counts i32 (little-endian)
 *   HIL_DAC (drive -> plant) dlc 7: tick u32, DAC code u16, amplifier on u8
 */
#ifndef HAL_CAN_HIL_FRAME_H
#define HAL_CAN_HIL_FRAME_H

#include <stdbool.h>
#include <stdint.h>
#include "hal.h"

#define HAL_CAN_HIL_MSG_ENC 0x02u
#define HAL_CAN_HIL_MSG_DAC 0x03u
#define HAL_CAN_HIL_ENC_DLC 8u
#define HAL_CAN_HIL_DAC_DLC 7u

typedef struct {
    uint32_t tick;
    int32_t counts;
} hal_can_hil_enc_t;

typedef struct {
    uint32_t tick;
    uint16_t dac_code;
    uint8_t amp_on;
} hal_can_hil_dac_t;

/* Identifier of a HIL message (HAL_CAN_HIL_MSG_*) for node (1..15). */
uint32_t hal_can_hil_id(uint32_t msg, uint32_t node);

/* Encoders fill id, dlc and data (unused bytes 0); they cannot fail. */
void hal_can_hil_enc_encode(hal_can_frame_t *f, uint32_t node, const hal_can_hil_enc_t *e);
void hal_can_hil_dac_encode(hal_can_frame_t *f, uint32_t node, const hal_can_hil_dac_t *d);

/* Decoders: false (output untouched) when the DLC is not the message's;
 * the caller dispatched on the identifier. */
bool hal_can_hil_enc_decode(const hal_can_frame_t *f, hal_can_hil_enc_t *e);
bool hal_can_hil_dac_decode(const hal_can_frame_t *f, hal_can_hil_dac_t *d);

#endif /* HAL_CAN_HIL_FRAME_H */
