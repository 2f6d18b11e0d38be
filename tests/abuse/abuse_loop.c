/* SPDX-License-Identifier: MIT */
/* abuse_loop.c - the CAN service closed around the plant; contract in abuse_loop.h. */
#include "abuse_loop.h"

#include <math.h>
#include <string.h>
#include "hal_host.h"
#include "mc_out.h"

void abuse_loop_boot(abuse_loop_t *l, const plant_params_t *pp)
{
    abuse_loop_boot_ex(l, pp, MC_ARITH_FLOAT, NULL);
}

void abuse_loop_boot_ex(abuse_loop_t *l, const plant_params_t *pp, mc_arith_t arith,
                        const mc_store_t *store)
{
    memset(l, 0, sizeof *l);
    hal_host_reset();
    (void)hal_init();
    static mc_drive_cfg_t cfg;
    mc_drive_cfg_default(&cfg, arith);
    (void)mc_app_can_init(&l->ac, &l->drive, &cfg, store);
    plant_params_t p;
    if (pp != NULL) {
        p = *pp;
    } else {
        plant_params_default(&p);
    }
    (void)plant_init(&l->plant, &p);
    (void)encoder_init(&l->enc, MC_ENC_COUNTS_PER_REV_DEFAULT, 0.0, 1u);
    l->node = l->ac.node;
}

bool abuse_loop_inject(abuse_loop_t *l, const hal_can_frame_t *f)
{
    (void)l;
    return hal_host_can_inject(f);
}

void abuse_loop_cmd(abuse_loop_t *l, mc_can_msg_t msg)
{
    hal_can_frame_t f;
    mc_can_enc_empty(&f, msg, l->node);
    (void)abuse_loop_inject(l, &f);
}

void abuse_loop_param(abuse_loop_t *l, uint32_t id, float value)
{
    hal_can_frame_t f;
    const mc_can_param_val_t p = {(uint8_t)id, value};
    mc_can_enc_param(&f, MC_CAN_MSG_PARAM_SET, l->node, &p);
    (void)abuse_loop_inject(l, &f);
}

void abuse_loop_move(abuse_loop_t *l, float target_rad, float duration_s)
{
    hal_can_frame_t f;
    const mc_can_move_t m = {mc_can_rad_to_urad(target_rad),
                             (uint16_t)lroundf(duration_s * 1000.0f)};
    mc_can_enc_move(&f, l->node, &m);
    (void)abuse_loop_inject(l, &f);
}

static void collect(abuse_loop_t *l)
{
    hal_can_frame_t f;
    while (hal_host_can_take(&f)) {
        const uint32_t msg = mc_can_id_msg(f.id);
        if (msg == (uint32_t)MC_CAN_MSG_ACK && f.dlc == 1u) {
            l->acks[f.data[0] & 0x7Fu]++;
        } else if (msg == (uint32_t)MC_CAN_MSG_ERROR) {
            mc_can_error_t e;
            if (mc_can_dec_error(&f, &e) == MC_CAN_ERR_NONE) {
                l->errors[e.msg & 0x7Fu]++;
                l->last_error = e;
            }
        } else if (msg == (uint32_t)MC_CAN_MSG_PARAM_VALUE) {
            l->param_values++;
        } else if (msg == (uint32_t)MC_CAN_MSG_HEARTBEAT) {
            l->heartbeats++;
        } else if (msg == (uint32_t)MC_CAN_MSG_BUS_STATUS) {
            l->bus_status++;
            (void)mc_can_dec_bus_status(&f, &l->last_bus);
        } else {
            /* telemetry: not needed here */
        }
    }
}

void abuse_loop_tick(abuse_loop_t *l)
{
    hal_host_set_encoder_counts(encoder_read(&l->enc, l->plant.theta_rad));
    mc_app_can_tick(&l->ac);
    collect(l);
    const double u = hal_host_amp_enabled() ? (double)mc_out_dac_volts(hal_host_dac_code()) : 0.0;
    plant_step(&l->plant, u, 1.0e-3);
    mc_app_can_background(&l->ac);
}

const char *abuse_outcome_name(abuse_outcome_t o)
{
    static const char *const n[] = {"refused", "completed", "stalled", "chatter", "faulted"};
    return ((unsigned)o < 5u) ? n[o] : "?";
}

void abuse_nominal_move(const float v[6], const plant_params_t *pp, float target_rad,
                        float duration_s, float hold_s, abuse_move_result_t *r)
{
    abuse_nominal_move_ex(v, pp, target_rad, duration_s, hold_s, false, r);
}

void abuse_nominal_move_ex(const float v[6], const plant_params_t *pp, float target_rad,
                           float duration_s, float hold_s, bool bypass, abuse_move_result_t *r)
{
    static abuse_loop_t l;
    memset(r, 0, sizeof *r);
    abuse_loop_boot(&l, pp);
    if (bypass) {
        /* The judge's own check: the set goes in without the drive's rules. */
        mc_params_t p = l.ac.params;
        for (uint32_t id = 0; id < 6u; ++id) {
            p.v[id] = v[id];
        }
        static mc_drive_cfg_t c;
        c = l.ac.cfg;
        mc_params_to_config(&p, &c.f);
        if ((mc_drive_prepare(&l.drive, &c) != MC_OK)) {
            r->outcome = ABUSE_REFUSED;
            return;
        }
        mc_drive_commit(&l.drive);
        l.ac.params = p;
        l.ac.cfg = c;
        abuse_loop_cmd(&l, MC_CAN_MSG_ENABLE);
        abuse_loop_tick(&l);
        (void)mc_drive_move(&l.drive, mc_can_rad_to_urad(target_rad),
                            (uint32_t)lroundf(duration_s * 1000.0f));
        goto run;
    }
    /* One write at a time, as a host does: a set that is valid as a whole
     * may need its writes in some order (each intermediate set is checked
     * too), so retry the refused ones until a pass makes no progress. */
    bool done[6] = {false, false, false, false, false, false};
    uint32_t left = 6u;
    for (uint32_t pass = 0; (pass < 6u) && (left > 0u); ++pass) {
        const uint32_t left_before = left;
        for (uint32_t id = 0; id < 6u; ++id) {
            if (done[id]) {
                continue;
            }
            const uint32_t before = l.param_values;
            abuse_loop_param(&l, id, v[id]);
            abuse_loop_tick(&l);
            if (l.param_values != before) {
                done[id] = true;
                left--;
            } else {
                r->refused_id = id;
            }
        }
        if (left == left_before) {
            break;
        }
    }
    if (left > 0u) {
        r->outcome = ABUSE_REFUSED;
        return;
    }
    abuse_loop_cmd(&l, MC_CAN_MSG_ENABLE);
    abuse_loop_tick(&l);
    abuse_loop_move(&l, target_rad, duration_s);
    abuse_loop_tick(&l);
    if (l.errors[MC_CAN_MSG_MOVE] > 0u || l.acks[MC_CAN_MSG_ENABLE] == 0u) {
        r->outcome = ABUSE_REFUSED;
        r->refused_id = ABUSE_REFUSED_MOVE;
        return;
    }
run:;
    const uint32_t n_move = (uint32_t)lroundf(duration_s * 1000.0f);
    const uint32_t n_hold = (uint32_t)lroundf(hold_s * 1000.0f);
    const uint32_t n_judge = 500u;
    double sum2 = 0.0;
    float prev_u = 0.0f;
    for (uint32_t k = 0; k < n_move + n_hold; ++k) {
        /* The host keeps the command timeout from firing. */
        if ((k % 50u) == 0u) {
            abuse_loop_cmd(&l, MC_CAN_MSG_HOST_HB);
        }
        abuse_loop_tick(&l);
        if (k + n_judge >= n_move + n_hold) {
            const float u = MC_DRIVE_KERNEL(&l.drive)->f.tel.u_v;
            sum2 += (double)u * (double)u;
            if (fabsf(u) > r->hold_u_peak_v) {
                r->hold_u_peak_v = fabsf(u);
            }
            if (fabsf(u) > 1.0f && fabsf(prev_u) > 1.0f && (u > 0.0f) != (prev_u > 0.0f)) {
                r->hold_sign_flips++;
            }
            if (fabsf(u) > 1.0f) {
                prev_u = u;
            }
        }
    }
    r->hold_u_rms_v = (float)sqrt(sum2 / (double)n_judge);
    r->final_err_rad = (float)(l.plant.theta_rad - (double)target_rad);
    r->faults = mc_drive_latched(&l.drive);
    if (r->faults != 0u) {
        r->outcome = ABUSE_FAULTED;
    } else if (r->hold_sign_flips > 10u) {
        r->outcome = ABUSE_CHATTER;
    } else if (fabsf(r->final_err_rad) > ABUSE_TOL_RAD) {
        r->outcome = ABUSE_STALLED;
    } else {
        r->outcome = ABUSE_COMPLETED;
    }
}
