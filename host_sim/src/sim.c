/* SPDX-License-Identifier: MIT */
/* sim.c - the closed-loop run: the drive ticks against the plant, scored by
 * metrics.h against the commanded trajectory (file map: sim_internal.h). */
#include "sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "encoder.h"
#include "hal_host.h"
#include "mc_out.h"
#include "metrics.h"
#include "sim_internal.h"

/* Gaussian counts for the noise-burst fault (xorshift64* + Box-Muller);
 * independent of the encoder's own noise stream. */
static double fault_gauss(uint64_t *st)
{
    double u[2];
    for (int i = 0; i < 2; ++i) {
        uint64_t x = *st;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        *st = x;
        u[i] = ((double)((x * 2685821657736338717ull) >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2.0 * log(u[0])) * cos(2.0 * SIM_PI * u[1]);
}

#if defined(__GNUC__)
#define SIM_ALWAYS_INLINE __attribute__((always_inline))
#else
#define SIM_ALWAYS_INLINE
#endif

/* The plain run's loop (no faults, lockstep, CSV, multi-segment command or
 * output delay: what bench, sweep and montecarlo run), without the per-tick
 * checks of those: the same steps in the same order as the general loop,
 * so the same bits (host_sim's cost, tools/bench_sim.sh). Specialised on
 * what is fixed for the run: an ideal one-sub-step plant (plant_step_ideal_tick
 * inline with its tick constants, and without its input clamp where the
 * saturation is at least the DAC's full scale), a noise-free encoder
 * (encoder_read_quant_rpc) and, with both, the float path (the arithmetic a
 * constant; the generator's state in registers, sim_cmd_fast_t). The harness's
 * clamp to u_sat_v is the plant's own here (clamping twice is clamping
 * once); the time base advances right after the tick, which nothing in
 * between reads. *est_nan collects omega_est - omega_est over the ticks:
 * +0 while every estimate is finite, NaN for good after one that is not. */
/* What a plain tick needs beyond the drive, generator, scoring and plant. */
typedef struct {
    double rpc;             /* the encoder's rad per count */
    double nan_acc;         /* omega_est - omega_est, summed */
    float nan_acc_f;        /* the same for the float path's float estimate */
    plant_ideal_tick_t pk;  /* ideal: the plant's tick constants */
} plain_acc_t;

/* k: the tick's index (metrics_tick_at). clamp: the plant's input clamp
 * is needed (ideal only; false when u_sat is at least the DAC's full
 * scale, where the DAC's volts are within it). */
SIM_ALWAYS_INLINE static inline void plain_tick(sim_drive_t *drive, sim_cmd_t *cmd,
                                                metrics_t *met, plant_t *plant, encoder_t *enc,
                                                plain_acc_t *acc, const mc_kernel_t *kern,
                                                sim_cmd_fast_t *cf, uint32_t k, bool ideal,
                                                bool quant, bool clamp, sim_arith_t arith,
                                                bool tail, bool full, bool periodic)
{
    const bool fl = arith == SIM_ARITH_FLOAT;
    /* ideal: the motor side is the load side (plant_step_ideal_tick leaves
     * the copy to the end of the loop) */
    const double theta_enc = ideal ? plant->theta_rad : plant->theta_motor_rad;
    const int32_t counts = quant ? encoder_read_quant_rpc(enc, acc->rpc, theta_enc)
                                 : encoder_read(enc, theta_enc);
    sim_drive_set_host_alive(drive, true);
    const bool cmd_same = fl ? sim_cmd_fast_same(cmd, cf, drive) : sim_cmd_same(cmd, drive);
    hal_host_tick_fire_fn(counts, MC_TICK_US, mc_drive_tick, &drive->d);
    const double theta = plant->theta_rad; /* the tick does not move the plant */
    sim_tel_t t;
    double ref;
    if (fl) {
        sim_drive_tel_core_fk(kern, &t);
        ref = sim_cmd_fast_follow(cmd, cf, kern, drive, cmd_same);
    } else {
        sim_drive_tel_core_as(drive, &t, arith);
        ref = sim_cmd_follow_as(cmd, drive, cmd_same, arith);
    }
    metrics_tick_at(met, k, ref, theta, (double)t.enc_counts * acc->rpc, plant->omega_rad_s,
                    t.u_v, tail, full, periodic);
    if (fl) {
        /* the float estimate's non-finite test in float (a float is
         * finite exactly when its double is) */
        acc->nan_acc_f += kern->f.tel.omega_est_rad_s - kern->f.tel.omega_est_rad_s;
    } else {
        acc->nan_acc += t.omega_est_rad_s - t.omega_est_rad_s;
    }
    uint16_t code;
    const double u = hal_host_tick_out(&code) ? sim_dac_volts(code) : 0.0;
    if (ideal) {
        plant_step_ideal_tick(plant, u, &acc->pk, clamp, false);
    } else {
        plant_step(plant, u, SIM_TICK_S);
    }
}

/* The n ticks in four stretches by what metrics_tick would test each tick
 * (metrics_tick_as): before the chatter window is full (k < 20) or not,
 * in the final window (k >= n - 100; metrics' c.ticks is n) or not.
 * What it may take once for the run (plain_loop_ok): the tick registered
 * is the drive's (hal_host_tick_io_fn), its kernel stays (no spare: see
 * sim_drive_tel_core_fk), the scoring starts at tick 0, and, ideal, the
 * plant's inertia stays (no payload step). */
SIM_ALWAYS_INLINE static inline void plain_loop(sim_drive_t *drive, sim_cmd_t *cmd,
                                                metrics_t *met, plant_t *plant, encoder_t *enc,
                                                uint32_t n, double *est_nan, bool ideal,
                                                bool quant, bool clamp, sim_arith_t arith,
                                                bool periodic)
{
    plain_acc_t acc;
    memset(&acc, 0, sizeof acc);
    acc.rpc = enc->rad_per_count;
    acc.nan_acc = 0.0;
    /* the drive's kernel (sim_drive_tel_core_fk) and, float, the
     * generator's state (sim_cmd_fast_t), in registers */
    const mc_kernel_t *kern = MC_DRIVE_KERNEL(&drive->d);
    sim_cmd_fast_t cf;
    sim_cmd_fast_load(cmd, &cf);
    if (ideal) {
        plant_ideal_tick_init(plant, SIM_TICK_S, &acc.pk);
    }
    const uint32_t w = n < METRICS_CHATTER_WIN - 1u ? n : METRICS_CHATTER_WIN - 1u;
    const uint32_t t0 = n > METRICS_FINAL_TICKS ? n - METRICS_FINAL_TICKS : 0u;
    uint32_t k = 0;
    for (; k < (w < t0 ? w : t0); ++k) {
        plain_tick(drive, cmd, met, plant, enc, &acc, kern, &cf, k, ideal, quant, clamp, arith, false,
                   false, periodic);
    }
    for (; k < w; ++k) {
        plain_tick(drive, cmd, met, plant, enc, &acc, kern, &cf, k, ideal, quant, clamp, arith, true, false,
                   periodic);
    }
    for (; k < t0; ++k) {
        plain_tick(drive, cmd, met, plant, enc, &acc, kern, &cf, k, ideal, quant, clamp, arith, false, true,
                   periodic);
    }
    for (; k < n; ++k) {
        plain_tick(drive, cmd, met, plant, enc, &acc, kern, &cf, k, ideal, quant, clamp, arith, true, true,
                   periodic);
    }
    met->k = n;
    if (arith == SIM_ARITH_FLOAT) {
        sim_cmd_fast_store(cmd, &cf);
    }
    if (ideal) {
        plant_sync_motor(plant);
    }
    *est_nan = acc.nan_acc + (double)acc.nan_acc_f;
}

/* What plain_loop takes once for the run holds (see there). */
static bool plain_loop_ok(const sim_drive_t *drive, const metrics_t *met)
{
    return hal_host_io_state.tick_fn == mc_drive_tick &&
           hal_host_io_state.tick_ctx == (const void *)&drive->d &&
           drive->d.spare == MC_DRIVE_SPARE_FREE && met->k == 0u;
}

/* Whether the ideal plant's input clamp can be left out: the DAC's volts
 * are within [-10, 10) V (sim_dac_volts of codes 0 .. 65535; 0 V with the
 * amplifier off) and never NaN, so a saturation of at least 10 V is
 * plant_clamp_u's identity. */
static bool plain_clamp_needed(const plant_t *plant)
{
    return !(plant->p.u_sat_v >= 10.0);
}

static void plain_loop_float_ideal_quant(sim_drive_t *drive, sim_cmd_t *cmd, metrics_t *met,
                                         plant_t *plant, encoder_t *enc, uint32_t n,
                                         double *est_nan)
{
    const bool periodic = met->c.sine_period_ticks > 0u;
    if (periodic && !plain_clamp_needed(plant)) {
        plain_loop(drive, cmd, met, plant, enc, n, est_nan, true, true, false, SIM_ARITH_FLOAT,
                   true);
    } else if (!plain_clamp_needed(plant)) {
        plain_loop(drive, cmd, met, plant, enc, n, est_nan, true, true, false, SIM_ARITH_FLOAT,
                   false);
    } else {
        plain_loop(drive, cmd, met, plant, enc, n, est_nan, true, true, true, SIM_ARITH_FLOAT,
                   periodic);
    }
}

static void plain_loop_ideal_quant(sim_drive_t *drive, sim_cmd_t *cmd, metrics_t *met,
                                   plant_t *plant, encoder_t *enc, uint32_t n, double *est_nan)
{
    plain_loop(drive, cmd, met, plant, enc, n, est_nan, true, true, plain_clamp_needed(plant),
               drive->arith, met->c.sine_period_ticks > 0u);
}

static void plain_loop_ideal_noise(sim_drive_t *drive, sim_cmd_t *cmd, metrics_t *met,
                                   plant_t *plant, encoder_t *enc, uint32_t n, double *est_nan)
{
    plain_loop(drive, cmd, met, plant, enc, n, est_nan, true, false, plain_clamp_needed(plant),
               drive->arith, met->c.sine_period_ticks > 0u);
}

static void plain_loop_general(sim_drive_t *drive, sim_cmd_t *cmd, metrics_t *met,
                               plant_t *plant, encoder_t *enc, uint32_t n, double *est_nan)
{
    plain_loop(drive, cmd, met, plant, enc, n, est_nan, false, false, true, drive->arith,
               met->c.sine_period_ticks > 0u);
}

/* The closed loop, optionally with a shadow pipeline in lockstep. */
static int run_loop(const sim_opts_t *o, sim_result_t *r, sim_lockstep_t *ls, FILE *csv,
                    char *err, size_t errlen)
{
    mc_config_t cfg;
    mcq_config_t qcfg;
    plant_params_t pp;
    const bool need_fixed = ls != NULL || o->arith == SIM_ARITH_FIXED;
    if (sim_make_config(o, need_fixed, &cfg, &qcfg, &pp, err, errlen) != 0) {
        return -1;
    }

    plant_t plant;
    encoder_t enc;
    if (plant_init(&plant, &pp) != 0) {
        sim_set_err(err, errlen, "invalid plant parameters");
        return -1;
    }
    if (encoder_init(&enc, o->counts_per_rev, o->noise_counts, o->noise_seed) != 0) {
        sim_set_err(err, errlen, "invalid encoder parameters");
        return -1;
    }

    const uint32_t n = (uint32_t)llround(o->duration_s / SIM_TICK_S);

    /* Large-ish; one simulated drive per process (the HAL port is too). */
    static sim_drive_t drive;
    static sim_drive_t shadow;
    static sim_dref_t dref;
    const sim_arith_t other = (o->arith == SIM_ARITH_FIXED) ? SIM_ARITH_FLOAT : SIM_ARITH_FIXED;
    hal_host_reset();
    (void)hal_init();
    mc_status_t st = sim_drive_init(&drive, o->arith, &cfg, &qcfg);
    if (st == MC_OK && ls != NULL) {
        st = sim_drive_init(&shadow, other, &cfg, &qcfg);
    }
    int32_t c0 = 0;
    if (st == MC_OK) {
        (void)hal_tick_start(MC_TICK_US, sim_drive_tick_fn(&drive), sim_drive_ctx(&drive));
        c0 = encoder_read(&enc, plant.theta_motor_rad);
        hal_host_set_encoder_counts(c0);
        if (ls != NULL) {
            st = sim_drive_start(&shadow);
            sim_dref_init(&dref, &qcfg, c0);
        }
        if (st == MC_OK) {
            st = sim_drive_start(&drive);
        }
    }
    if (st != MC_OK) {
        hal_tick_stop();
        sim_set_err(err, errlen, "application failed to start");
        return -1;
    }
    if (ls != NULL) {
        memset(ls, 0, sizeof *ls);
    }
    const fault_list_t *fl = (ls == NULL && o->faults != NULL && o->faults->n > 0u) ? o->faults
                                                                                    : NULL;
    int64_t inject_tick = -1;
    int64_t detect_tick = -1;
    int64_t fault_tick = -1;
    uint64_t fault_rng = o->noise_seed * 0x9E3779B97F4A7C15ull + 0x2545F4914F6CDD1Dull;
    fault_effects_t fe_prev;
    bool fe_have_prev = false;
    const double j_base = plant.p.j_kg_m2 + plant.p.j_load_kg_m2; /* total */
    double payload_now = 1.0;
    if (fl != NULL) {
        bool silence = false;
        for (size_t i = 0; i < fl->n; ++i) {
            if (inject_tick < 0 || (int64_t)fl->f[i].tick < inject_tick) {
                inject_tick = (int64_t)fl->f[i].tick;
            }
            silence = silence || fl->f[i].kind == FAULT_HOST_SILENCE;
        }
        if (silence) {
            sim_drive_set_cmd_timeout(&drive, SIM_CMD_TIMEOUT_TICKS);
        }
    }

    if (csv != NULL) {
        fputs("t_s,theta_ref_rad,theta_rad,theta_meas_rad,omega_est_rad_s,u_v,s\n", csv);
    }

    static sim_cmd_t cmd;
    (void)sim_cmd_init(&cmd, &drive, &cfg, &qcfg, c0);
    metrics_t met;
    const metrics_cfg_t mcfg = {o->amplitude_rad, enc.rad_per_count, n,
                                o->trajectory == SIM_TRAJ_SINE
                                    ? (uint32_t)llround(o->move_s / SIM_TICK_S)
                                    : 0u};
    metrics_init(&met, &mcfg);
    bool est_nonfinite = false;
    sim_plant_terms_t terms;
    sim_plant_resolve(o, &terms);
    const uint32_t delay = terms.delay_ticks;
    double delay_line[SIM_MAX_DELAY_TICKS] = {0.0};
    uint32_t delay_at = 0u;

    /* The plain run (no faults, lockstep, CSV, multi-segment command or
     * output delay: what bench, sweep and montecarlo run) has a loop of
     * its own without the per-tick checks of those: the same steps in the
     * same order, so the same bits (host_sim's cost, tools/bench_sim.sh).
     * The harness's clamp to u_sat_v is the plant's own here (clamping
     * twice is clamping once); the time base advances right after the
     * tick, which nothing in between reads. */
    const bool plain = ls == NULL && csv == NULL && fl == NULL && delay == 0u &&
                       o->trajectory != SIM_TRAJ_MULTI && plain_loop_ok(&drive, &met);
    if (plain) {
        const bool ideal = plant_is_ideal_step(&plant) != 0;
        const bool quant = !(enc.noise_rms_counts > 0.0);
        double est_nan = 0.0;
        if (ideal && quant && drive.arith == SIM_ARITH_FLOAT) {
            plain_loop_float_ideal_quant(&drive, &cmd, &met, &plant, &enc, n, &est_nan);
        } else if (ideal && quant) {
            plain_loop_ideal_quant(&drive, &cmd, &met, &plant, &enc, n, &est_nan);
        } else if (ideal) {
            plain_loop_ideal_noise(&drive, &cmd, &met, &plant, &enc, n, &est_nan);
        } else {
            plain_loop_general(&drive, &cmd, &met, &plant, &enc, n, &est_nan);
        }
        est_nonfinite = !(est_nan == 0.0);
    }

    size_t next_seg = 0u;
    for (uint32_t k = 0; !plain && k < n; ++k) {
        if (o->trajectory == SIM_TRAJ_MULTI &&
            next_seg < SIM_MULTI_SEGMENTS &&
            sim_multi_segments[next_seg].start_tick == k) {
            const sim_segment_t *sg = &sim_multi_segments[next_seg++];
            const double target_rad = sg->target * o->amplitude_rad;
            const double dur_s = sg->duration * o->move_s;
            sim_drive_segment(&drive, k, target_rad, dur_s);
            sim_cmd_segment(&cmd, k, target_rad, dur_s);
            if (ls != NULL) {
                sim_drive_segment(&shadow, k, target_rad, dur_s);
                sim_dref_segment(&dref, k, target_rad, dur_s);
            }
        }
        const double theta = plant.theta_rad; /* the load: what is scored */
        int32_t counts = encoder_read(&enc, plant.theta_motor_rad);
        double u_sat_v = plant.p.u_sat_v;
        if (fl != NULL) {
            fault_effects_t fe;
            fault_effects(fl, k, plant.p.u_sat_v, counts, fe_have_prev ? &fe_prev : NULL, &fe);
            fe_prev = fe;
            fe_have_prev = true;
            if (fe.enc_frozen) {
                counts = fe.enc_frozen_counts;
            }
            counts = (int32_t)((uint32_t)counts + (uint32_t)fe.enc_offset_counts);
            if (fe.enc_noise_rms > 0.0) {
                counts += (int32_t)llround(fe.enc_noise_rms * fault_gauss(&fault_rng));
            }
            u_sat_v = fe.u_sat_v;
            hal_host_set_amp_fault(fe.amp_fault_line);
            if (fe.payload_factor != payload_now) {
                payload_now = fe.payload_factor;
                (void)plant_set_inertia(&plant, j_base * payload_now);
            }
            sim_drive_set_host_alive(&drive, !fe.host_silent);
        } else {
            sim_drive_set_host_alive(&drive, true);
        }
        hal_host_set_encoder_counts(counts);
        const bool cmd_same = sim_cmd_same(&cmd, &drive);
        if (ls != NULL) {
            /* The shadow sees the same counts; the driver ticks last, so
             * its DAC code is the one the plant receives. */
            sim_drive_tick_fn(&shadow)(sim_drive_ctx(&shadow));
        }
        (void)hal_host_fire_tick();
        sim_tel_t t;
        if (ls != NULL || csv != NULL) {
            sim_drive_tel(&drive, &t);
        } else {
            sim_drive_tel_core(&drive, &t);
        }

        if (ls != NULL) {
            sim_tel_t sh;
            sim_drive_tel(&shadow, &sh);
            double u_ref;
            sim_dref_tick(&dref, t.enc_counts, &u_ref);
            const sim_tel_t *tf = (o->arith == SIM_ARITH_FIXED) ? &sh : &t;
            const sim_tel_t *tq = (o->arith == SIM_ARITH_FIXED) ? &t : &sh;
            const double du = fabs(tq->u_v - tf->u_v) / SIM_DAC_LSB_V;
            const double df = fabs(tf->u_v - u_ref) / SIM_DAC_LSB_V;
            const double dq = fabs(tq->u_v - u_ref) / SIM_DAC_LSB_V;
            const uint32_t dc = (uint32_t)abs((int)tq->dac_code - (int)tf->dac_code);
            ls->max_du_lsb = fmax(ls->max_du_lsb, du);
            ls->max_du_float_ref_lsb = fmax(ls->max_du_float_ref_lsb, df);
            ls->max_du_fixed_ref_lsb = fmax(ls->max_du_fixed_ref_lsb, dq);
            ls->max_dcode = dc > ls->max_dcode ? dc : ls->max_dcode;
            ls->max_ds_rad_s = fmax(ls->max_ds_rad_s, fabs(tq->s_rad_s - tf->s_rad_s));
            ls->max_domega_rad_s =
                fmax(ls->max_domega_rad_s, fabs(tq->omega_est_rad_s - tf->omega_est_rad_s));
            ls->max_dref_rad =
                fmax(ls->max_dref_rad, fabs(tq->theta_ref_rad - tf->theta_ref_rad));
            if (du > 2.0) {
                ls->ticks_over_2lsb++;
            }
            if (df > 2.0) {
                ls->ticks_float_ref_over_2lsb++;
            }
            if (dq > 2.0) {
                ls->ticks_fixed_ref_over_2lsb++;
            }
            ls->ticks++;
        }

        if (inject_tick >= 0 && (int64_t)k >= inject_tick) {
            if (detect_tick < 0 && sim_drive_latched(&drive) != 0u) {
                detect_tick = (int64_t)k;
            }
            if (fault_tick < 0 && (!hal_host_amp_enabled() || sim_drive_ramping(&drive))) {
                fault_tick = (int64_t)k;
            }
        }
        const double ref = sim_cmd_follow(&cmd, &drive, cmd_same);
        const double u = t.u_v;
        metrics_tick(&met, ref, theta, (double)t.enc_counts * enc.rad_per_count,
                     plant.omega_rad_s, u);
        est_nonfinite = est_nonfinite || !isfinite(t.omega_est_rad_s);
        if (csv != NULL) {
            fprintf(csv, "%.3f,%.9g,%.9g,%.9g,%.7g,%.7g,%.7g\n", (double)k * SIM_TICK_S,
                    ref, theta, t.theta_meas_rad, t.omega_est_rad_s, u, t.s_rad_s);
        }

        double u_applied =
            hal_host_amp_enabled() ? (double)mc_out_dac_volts(hal_host_dac_code()) : 0.0;
        /* Supply sag: the amplifier saturates lower (the plant also clamps
         * at its healthy u_sat_v). */
        u_applied = u_applied > u_sat_v ? u_sat_v : (u_applied < -u_sat_v ? -u_sat_v : u_applied);
        if (delay > 0u) {
            /* measurement-to-output delay: this tick's output acts `delay`
             * ticks later; until then the line holds 0 V */
            const double out = delay_line[delay_at];
            delay_line[delay_at] = u_applied;
            delay_at = (delay_at + 1u) % delay;
            u_applied = out;
        }
        plant_step(&plant, u_applied, SIM_TICK_S);
        hal_host_advance_us(MC_TICK_US);
    }
    hal_tick_stop();
    if (ls != NULL && ls->ticks > 0u) {
        ls->frac_within_2lsb = 1.0 - (double)ls->ticks_over_2lsb / (double)ls->ticks;
    }

    if (r != NULL) {
        metrics_result_t mr;
        metrics_finish(&met, &mr);
        memset(r, 0, sizeof *r);
        r->max_error_pct = mr.max_error_pct;
        r->final_error_counts = mr.final_error_counts;
        r->bounded = mr.bounded;
        r->settled = mr.settled;
        r->faults_latched = sim_drive_latched(&drive);
        r->fault = (uint16_t)(r->faults_latched & (uint16_t)(~r->faults_latched + 1u));
        r->stable = mr.bounded && mr.settled && r->fault == 0u;
        r->u_max_abs_v = mr.u_max_abs_v;
        r->chatter_rms_v = mr.chatter_rms_v;
        r->u_req_max_v = sim_u_req_max_v(o, &pp, n);
        r->feasible = r->u_req_max_v <= METRICS_FEASIBLE_FRAC * pp.u_sat_v;
        r->final_theta_rad = plant.theta_rad;
        r->ticks = n;
        r->inject_tick = inject_tick;
        r->detect_tick = detect_tick;
        r->fault_tick = fault_tick;
        r->max_abs_theta_rad = mr.max_abs_theta_rad;
        r->nonfinite = mr.nonfinite || est_nonfinite;
    }
    return 0;
}

int sim_run(const sim_opts_t *o, sim_result_t *r, FILE *csv, char *err, size_t errlen)
{
    return run_loop(o, r, NULL, csv, err, errlen);
}

int sim_lockstep(const sim_opts_t *o, sim_lockstep_t *ls, char *err, size_t errlen)
{
    return run_loop(o, NULL, ls, NULL, err, errlen);
}

