/* SPDX-License-Identifier: MIT */
/* hal_boot_frame.c - the MCU ports' CAN boot frame; layout and contract in hal_bringup.h. */
#include "hal_bringup.h"

void hal_boot_frame_encode(hal_can_frame_t *f, uint32_t node, const hal_boot_info_t *b)
{
    f->id = (HAL_BOOT_MSG << 4) | (node & 0x0Fu);
    f->dlc = (uint8_t)HAL_BOOT_DLC;
    f->data[0] = b->fw_major;
    f->data[1] = b->fw_minor;
    f->data[2] = b->fw_patch;
    f->data[3] = (uint8_t)((b->reset_cause & 0x0Fu) | (uint8_t)((b->clk_src & 0x03u) << 4) |
                           (uint8_t)((b->dac_ok & 0x01u) << 6));
    f->data[4] = b->init_fail;
    f->data[5] = (uint8_t)(b->param_src & 0x0Fu);
    f->data[6] = (uint8_t)(b->dac_ctrl & 0xFFu);
    f->data[7] = (uint8_t)(b->dac_ctrl >> 8);
}
