/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the drive's CAN service (mc_app_can_handle_frame and
 * the tick) fed arbitrary frames, and the parameter-record parser fed
 * arbitrary bytes. Input: records of 12 bytes
 *     id lo, id hi (11 bits used), dlc (0..15), 8 data bytes, ticks to run.
 * Invariants (abort on violation): a rejected frame changes neither state,
 * node nor parameters; parameters always pass mc_params_check; with the
 * drive not enabled the DAC reads 0 V or the amplifier is off; a record the
 * parser accepts holds only valid values. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal_host.h"
#include "mc_app_can.h"
#include "mc_out.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static mc_drive_t app;
static mc_app_can_t ac;

static void check_params(const mc_params_t *p)
{
    for (uint32_t i = 0; i < (uint32_t)MC_CAN_P_COUNT; ++i) {
        if (mc_params_check(i, p->v[i]) != MC_CAN_ERR_NONE) {
            abort();
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    mc_params_t rec;
    mc_params_default(&rec);
    if (mc_params_unpack(data, (uint32_t)(size > 4096u ? 4096u : size), &rec) ==
        MC_CAN_PSRC_STORED) {
        check_params(&rec);
    }

    hal_host_reset();
    (void)hal_init();
    static mc_drive_cfg_t cfg;
    /* Both arithmetics: the first input byte picks one. */
    mc_drive_cfg_default(&cfg, (size > 0u && (data[0] & 1u) != 0u) ? MC_ARITH_FIXED
                                                                 : MC_ARITH_FLOAT);
    if (mc_app_can_init(&ac, &app, &cfg, NULL) != MC_OK) {
        abort();
    }
    int32_t enc = 0;
    for (size_t off = 0; off + 12u <= size && off < 12u * 256u; off += 12u) {
        const uint8_t *r = &data[off];
        hal_can_frame_t f;
        f.id = ((uint32_t)r[0] | ((uint32_t)r[1] << 8)) & 0x7FFu;
        f.dlc = (uint8_t)(r[2] & 0x0Fu);
        if (f.dlc > 8u) {
            continue; /* the HAL never delivers these */
        }
        memcpy(f.data, &r[3], 8);
        const mc_params_t before = ac.params;
        const mc_can_state_t st = ac.state;
        const uint32_t node = ac.node;
        const uint16_t errs = ac.rx_errors;
        mc_app_can_handle_frame(&ac, &f);
        if (ac.rx_errors != errs &&
            (memcmp(&before, &ac.params, sizeof before) != 0 || st != ac.state || node != ac.node)) {
            abort();
        }
        check_params(&ac.params);
        const uint32_t ticks = r[11] % 8u;
        for (uint32_t t = 0; t < ticks; ++t) {
            enc += (int32_t)(r[3 + t] & 0x0Fu) - 8;
            hal_host_set_encoder_counts(enc);
            mc_app_can_tick(&ac);
            mc_app_can_background(&ac);
            hal_can_frame_t out;
            while (hal_host_can_take(&out)) {
            }
            const bool running = ac.state == MC_CAN_STATE_ENABLED || ac.state == MC_CAN_STATE_RAMPING;
            if (!running && hal_host_amp_enabled()) {
                abort();
            }
        }
    }
    return 0;
}
