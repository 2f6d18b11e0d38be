/* SPDX-License-Identifier: MIT */
/*
 * mc_can_dump - prints the C side of the protocol as JSON (message table,
 * error/state/parameter names, and frames produced by the real encoders
 * from fixed values) so tests/can/test_dbc.py can hold the DBC to it.
 */
#include <math.h>
#include <stdio.h>
#include "hal_can_hil_frame.h"
#include "mc_can.h"

static void frame(const char *name, const hal_can_frame_t *f, int last)
{
    printf("    {\"msg\": \"%s\", \"id\": %u, \"dlc\": %u, \"data\": [", name, (unsigned)f->id,
           (unsigned)f->dlc);
    for (unsigned i = 0; i < f->dlc; ++i) {
        printf("%s%u", i ? ", " : "", (unsigned)f->data[i]);
    }
    printf("]}%s\n", last ? "" : ",");
}

int main(void)
{
    printf("{\n  \"node_bits\": %u,\n  \"messages\": [\n", MC_CAN_NODE_BITS);
    for (uint32_t i = 0; i < mc_can_msg_table_len; ++i) {
        const mc_can_msg_desc_t *m = &mc_can_msg_table[i];
        printf("    {\"msg\": %u, \"name\": \"%s\", \"dlc\": %u, \"signals\": [", m->msg, m->name,
               m->dlc);
        for (uint32_t k = 0; k < m->n_signals; ++k) {
            const mc_can_signal_t *s = &m->signals[k];
            printf("%s{\"name\": \"%s\", \"start\": %u, \"length\": %u, \"signed\": %s, "
                   "\"float\": %s, \"scale\": %.7g, \"unit\": \"%s\"}",
                   k ? ", " : "", s->name, s->start_bit, s->length, s->is_signed ? "true" : "false",
                   s->is_float ? "true" : "false", (double)s->scale, s->unit);
        }
        printf("]}%s\n", i + 1u < mc_can_msg_table_len ? "," : "");
    }
    printf("  ],\n  \"errors\": {");
    for (uint32_t e = 0; e <= (uint32_t)MC_CAN_ERR_STORAGE; ++e) {
        printf("%s\"%u\": \"%s\"", e ? ", " : "", e, mc_can_err_name(e));
    }
    printf("},\n  \"faults\": {");
    for (uint32_t b = 0; b < MC_FAULT_COUNT; ++b) {
        printf("%s\"%u\": \"%s\"", b ? ", " : "", 1u << b, mc_sup_fault_name((uint16_t)(1u << b)));
    }
    printf("},\n  \"states\": {");
    for (uint32_t st = 0; st <= (uint32_t)MC_CAN_STATE_READY; ++st) {
        printf("%s\"%u\": \"%s\"", st ? ", " : "", st, mc_can_state_name(st));
    }
    printf("},\n  \"params\": [");
    for (uint32_t p = 0; p < (uint32_t)MC_CAN_P_COUNT; ++p) {
        const mc_can_param_info_t *pi = mc_can_param_info(p);
        printf("%s{\"id\": %u, \"name\": \"%s\", \"min\": %.9g, \"max\": %.9g, \"live\": %s}",
               p ? ", " : "", p, pi->name, (double)pi->min, (double)pi->max,
               pi->live ? "true" : "false");
    }
    /* Sample frames from the real encoders; the values are repeated in
     * test_dbc.py, which decodes the bytes with the DBC. */
    printf("],\n  \"samples\": [\n");
    hal_can_frame_t f, t3[3];
    /* Physical values through the drive's own conversions (unsaturated,
     * so a wrong scale shows; test_dbc.py decodes them with the DBC). */
    const mc_can_move_t mv = {mc_can_rad_to_urad(-1.5f), 2500u};
    mc_can_enc_move(&f, 3u, &mv);
    frame("move", &f, 0);
    const mc_can_setpoint_t sp = {mc_can_rad_to_urad(0.123456f)};
    mc_can_enc_setpoint(&f, 3u, &sp);
    frame("setpoint", &f, 0);
    const mc_can_param_val_t pv = {2u, 2.5f};
    mc_can_enc_param(&f, MC_CAN_MSG_PARAM_SET, 3u, &pv);
    frame("param_set", &f, 0);
    const mc_can_error_t er = {6u, 8u, 0u, 17u};
    mc_can_enc_error(&f, 3u, &er);
    frame("error", &f, 0);
    const mc_can_heartbeat_t hb = {3u, 0x0241u, 2u, 6u, 300u, 65535u};
    mc_can_enc_heartbeat(&f, 3u, &hb);
    frame("heartbeat", &f, 0);
    /* The boot frame's encoder is the HAL's (hal_bringup.h). */
    const hal_boot_info_t bt = {0u, 1u, 2u, 5u, 1u, 1u, 2u, 15u, 0x268u};
    hal_boot_frame_encode(&f, 3u, &bt);
    frame("boot", &f, 0);
    mc_can_enc_dac_test(&f, 3u, -2500);
    frame("dac_test", &f, 0);
    const mc_can_bus_status_t bs = {7u, 65535u, 300u, 21u, 255u};
    mc_can_enc_bus_status(&f, 3u, &bs);
    frame("bus_status", &f, 0);
    const hal_can_hil_enc_t he = {70000u, -45000};
    hal_can_hil_enc_encode(&f, 3u, &he);
    frame("hil_enc", &f, 0);
    const hal_can_hil_dac_t hd = {70000u, 0x7000u, 1u};
    hal_can_hil_dac_encode(&f, 3u, &hd);
    frame("hil_dac", &f, 0);
    const mc_can_tel_t tel = {4321u,
                              mc_can_rad_to_urad(-1.0f),
                              mc_can_v_to_mv(-2.5f),
                              mc_can_rad_to_urad(0.999f),
                              12u,
                              mc_can_to_i24_e4(-12.3456f),
                              mc_can_to_i24_e4(65.4321f)};
    mc_can_enc_tel(t3, 3u, &tel);
    frame("tel_ref", &t3[0], 0);
    frame("tel_meas", &t3[1], 0);
    frame("tel_est", &t3[2], 1);
    printf("  ]\n}\n");
    return 0;
}
