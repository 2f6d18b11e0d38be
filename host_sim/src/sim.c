#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "encoder.h"
#include "hal_host.h"
#include "mc_app.h"
#include "mc_out.h"
#include "rh8d_plant.h"

#define SIM_TICK_S 1.0e-3
#define SIM_CHATTER_HALF 10     /* 21-sample centred window */
#define SIM_FINAL_TICKS 100     /* last 100 ms */

/* The multi-segment move: at each start tick the harness commands a new
 * move from where the reference stands (as a CAN move command would), so
 * moves start from rest, reverse, and differ in length and speed. Targets
 * are in units of the amplitude; durations in units of --move-time. */
typedef struct {
    uint32_t start_tick;
    double target;
    double duration;
} sim_segment_t;
static const sim_segment_t multi_segments[] = {
    {0u, 1.0, 1.0},
    {2000u, -0.5, 1.5},
    {4500u, 0.25, 0.6},
    {5500u, 0.0, 0.4},
};

void sim_opts_default(sim_opts_t *o)
{
    o->delta = 1.0;
    o->vary = SIM_VARY_DESIGN;
    o->controller = (int)MC_CTRL_PAPER;
    o->trajectory = SIM_TRAJ_MOVE;
    o->amplitude_rad = 1.0;
    o->move_s = 1.0;
    o->duration_s = 8.0;
    o->noise_counts = 0.0;
    o->noise_seed = 1u;
    o->counts_per_rev = MC_ENC_COUNTS_PER_REV_DEFAULT;
    o->plant_substeps = 1u;
    o->plant_j_scale = 1.0;
    o->plant_v_scale = 1.0;
    o->plant_xi_scale = 1.0;
    o->plant_k_scale = 1.0;
}

const char *sim_vary_name(sim_vary_t v)
{
    return (v == SIM_VARY_PAYLOAD) ? "payload" : "design";
}

const char *sim_traj_name(sim_traj_t t)
{
    return (t == SIM_TRAJ_SINE) ? "sine" : ((t == SIM_TRAJ_MULTI) ? "multi" : "move");
}

const char *sim_controller_name(int controller)
{
    switch (controller) {
    case (int)MC_CTRL_PAPER:
        return "paper";
    case (int)MC_CTRL_ROBUST:
        return "robust";
    case (int)MC_CTRL_PID:
        return "pid";
    default:
        return "unknown";
    }
}

static void set_err(char *err, size_t errlen, const char *msg)
{
    if (err != NULL && errlen > 0u) {
        (void)snprintf(err, errlen, "%s", msg);
    }
}

static double chatter_rms(const double *u, uint32_t n)
{
    const uint32_t w = 2u * SIM_CHATTER_HALF + 1u;
    if (n < w) {
        return 0.0;
    }
    double win = 0.0;
    for (uint32_t i = 0; i < w; ++i) {
        win += u[i];
    }
    double acc = 0.0;
    uint32_t cnt = 0;
    for (uint32_t c = SIM_CHATTER_HALF; c + SIM_CHATTER_HALF < n; ++c) {
        if (c > SIM_CHATTER_HALF) {
            win += u[c + SIM_CHATTER_HALF] - u[c - SIM_CHATTER_HALF - 1u];
        }
        const double d = u[c] - win / (double)w;
        acc += d * d;
        cnt++;
    }
    return sqrt(acc / (double)cnt);
}

int sim_run(const sim_opts_t *o, sim_result_t *r, FILE *csv, char *err, size_t errlen)
{
    if (!(isfinite(o->delta) && o->delta > 0.0)) {
        set_err(err, errlen, "delta must be a finite number > 0");
        return -1;
    }
    if (!(isfinite(o->duration_s) && o->duration_s >= 0.2 && o->duration_s <= 1.0e6)) {
        set_err(err, errlen, "duration must be between 0.2 s and 1e6 s");
        return -1;
    }
    if (!(isfinite(o->noise_counts) && o->noise_counts >= 0.0 && o->noise_counts <= 1.0e4)) {
        set_err(err, errlen, "noise must be a finite RMS count >= 0");
        return -1;
    }

    const double scales[4] = {o->plant_j_scale, o->plant_v_scale, o->plant_xi_scale,
                              o->plant_k_scale};
    for (int i = 0; i < 4; ++i) {
        if (!(isfinite(scales[i]) && scales[i] > 0.0 && scales[i] <= 1.0e3)) {
            set_err(err, errlen, "plant scales must be finite, > 0 and <= 1000");
            return -1;
        }
    }

    mc_config_t cfg;
    mc_config_default(&cfg);
    plant_params_t pp;
    plant_params_default(&pp);
    pp.substeps = o->plant_substeps;
    /* Applied before --vary so the design model stays the nominal J. */
    const double j_nominal = pp.j_kg_m2;
    pp.j_kg_m2 *= o->plant_j_scale;
    pp.v_nm_s *= o->plant_v_scale;
    pp.xi_nm *= o->plant_xi_scale;
    pp.k_nm_per_v *= o->plant_k_scale;
    if (o->vary == SIM_VARY_DESIGN) {
        cfg.design_j_kg_m2 = (float)(o->delta * j_nominal);
    } else {
        pp.j_kg_m2 = pp.j_kg_m2 / o->delta;
    }
    cfg.ctrl_mode = (mc_ctrl_mode_t)o->controller;
    cfg.traj_amplitude_rad = (float)o->amplitude_rad;
    cfg.traj_kind = (o->trajectory == SIM_TRAJ_SINE) ? MC_TRAJ_SINE : MC_TRAJ_MOVE;
    if (o->trajectory == SIM_TRAJ_MULTI) {
        cfg.traj_amplitude_rad = 0.0f; /* segments are commanded below */
    }
    cfg.traj_duration_s = (float)o->move_s;
    cfg.enc_counts_per_rev = o->counts_per_rev;

    mc_status_t st = mc_config_validate(&cfg);
    if (st != MC_OK) {
        char msg[96];
        (void)snprintf(msg, sizeof msg, "controller configuration rejected: %s",
                       mc_status_name(st));
        set_err(err, errlen, msg);
        return -1;
    }

    plant_t plant;
    encoder_t enc;
    if (plant_init(&plant, &pp) != 0) {
        set_err(err, errlen, "invalid plant parameters");
        return -1;
    }
    if (encoder_init(&enc, o->counts_per_rev, o->noise_counts, o->noise_seed) != 0) {
        set_err(err, errlen, "invalid encoder parameters");
        return -1;
    }

    const uint32_t n = (uint32_t)llround(o->duration_s / SIM_TICK_S);
    double *u_hist = malloc(sizeof(double) * n);
    if (u_hist == NULL) {
        set_err(err, errlen, "out of memory");
        return -1;
    }

    static mc_app_t app; /* large-ish; one simulated drive per process */
    hal_host_reset();
    (void)hal_init();
    st = mc_app_init(&app, &cfg);
    if (st == MC_OK) {
        (void)hal_tick_start(MC_TICK_US, mc_app_tick, &app);
        hal_host_set_encoder_counts(encoder_read(&enc, plant.theta_rad));
        st = mc_app_start(&app);
    }
    if (st != MC_OK) {
        free(u_hist);
        set_err(err, errlen, "application failed to start");
        return -1;
    }

    if (csv != NULL) {
        fputs("t_s,theta_ref_rad,theta_rad,theta_meas_rad,omega_est_rad_s,u_v,s\n", csv);
    }

    const double theta_amp = fabs(o->amplitude_rad) > 0.0 ? fabs(o->amplitude_rad) : 1.0;
    const double bound_rad = 10.0 * theta_amp + 1.0;
    double max_err = 0.0;
    double u_max = 0.0;
    double final_acc = 0.0;
    bool finite_bounded = true;
    double last_err = 0.0;

    size_t next_seg = 0u;
    for (uint32_t k = 0; k < n; ++k) {
        if (o->trajectory == SIM_TRAJ_MULTI &&
            next_seg < sizeof multi_segments / sizeof multi_segments[0] &&
            multi_segments[next_seg].start_tick == k) {
            const sim_segment_t *sg = &multi_segments[next_seg++];
            const float from = (k == 0u) ? 0.0f : app.tel.theta_ref_rad;
            (void)mc_traj_start(&app.traj, MC_TRAJ_MOVE, from,
                                (float)(sg->target * o->amplitude_rad) - from,
                                (float)(sg->duration * o->move_s));
        }
        const double theta = plant.theta_rad;
        hal_host_set_encoder_counts(encoder_read(&enc, theta));
        (void)hal_host_fire_tick();
        const mc_app_telemetry_t *t = &app.tel;

        const double ref = (double)t->theta_ref_rad;
        const double e = ref - theta;
        const double u = (double)t->u_v;
        if (!isfinite(theta) || !isfinite(u) || fabs(theta) > bound_rad) {
            finite_bounded = false;
        }
        if (fabs(e) > max_err) {
            max_err = fabs(e);
        }
        if (fabs(u) > u_max) {
            u_max = fabs(u);
        }
        if (k + SIM_FINAL_TICKS >= n) {
            final_acc += fabs(ref - (double)t->enc_counts * enc.rad_per_count);
        }
        last_err = e;
        u_hist[k] = u;
        if (csv != NULL) {
            fprintf(csv, "%.3f,%.9g,%.9g,%.9g,%.7g,%.7g,%.7g\n", (double)k * SIM_TICK_S,
                    ref, theta, (double)t->theta_meas_rad, (double)t->omega_est_rad_s, u,
                    (double)t->s_rad_s);
        }

        const double u_applied =
            hal_host_amp_enabled() ? (double)mc_out_dac_volts(hal_host_dac_code()) : 0.0;
        plant_step(&plant, u_applied, SIM_TICK_S);
        hal_host_advance_us(MC_TICK_US);
    }
    hal_tick_stop();

    const uint32_t nf = n < SIM_FINAL_TICKS ? n : SIM_FINAL_TICKS;
    memset(r, 0, sizeof *r);
    r->max_error_pct = 100.0 * max_err / theta_amp;
    r->final_error_counts = (final_acc / (double)nf) / enc.rad_per_count;
    r->stable = finite_bounded && fabs(last_err) < 0.05 * theta_amp;
    r->u_max_abs_v = u_max;
    r->chatter_rms_v = chatter_rms(u_hist, n);
    r->final_theta_rad = plant.theta_rad;
    r->ticks = n;
    free(u_hist);
    return 0;
}

void sim_print_json(FILE *f, const sim_opts_t *o, const sim_result_t *r, const char *extra)
{
    fprintf(f,
            "{\"controller\": \"%s\", \"arith\": \"float\", \"delta\": %.9g, "
            "\"vary\": \"%s\", \"trajectory\": \"%s\", \"duration_s\": %.6g, "
            "\"noise_counts\": %.6g, \"noise_seed\": %llu, \"counts_per_rev\": %u, "
            "\"max_error_pct\": %.6g, \"final_error_counts\": %.6g, "
            "\"stable\": %s, \"u_max_abs_v\": %.6g, \"chatter_rms_v\": %.6g%s}",
            sim_controller_name(o->controller), o->delta, sim_vary_name(o->vary),
            sim_traj_name(o->trajectory), o->duration_s, o->noise_counts,
            (unsigned long long)o->noise_seed, o->counts_per_rev, r->max_error_pct,
            r->final_error_counts, r->stable ? "true" : "false", r->u_max_abs_v,
            r->chatter_rms_v, extra != NULL ? extra : "");
}
