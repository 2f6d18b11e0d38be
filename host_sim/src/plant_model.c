/* SPDX-License-Identifier: MIT */
/*
 * plant_model.c - the realistic-plant terms of host_sim: the documented
 * set behind --plant-model realistic, their Monte Carlo draws, and their
 * conversion into the plant's parameters (docs/montecarlo_identification.md,
 * "A more realistic plant", says where each figure comes from).
 */
#include <math.h>
#include <stdio.h>

#include "encoder.h"
#include "sim.h"

const char *const sim_plant_model_names[SIM_PLANT_MODELS] = {"ideal", "realistic"};

const char *sim_plant_model_name(sim_plant_model_t m)
{
    return (m == SIM_PLANT_REALISTIC) ? "realistic" : "ideal";
}

/* Harmonic Drive size 8 (CSF-8, the gear of the RH-8D), output side:
 * three-slope torsional stiffness K1..K3 with breakpoints T1, T2, and the
 * hysteresis loss; see the docs for the source and its caveat. */
#define HD8_T1_NM 0.29
#define HD8_T2_NM 0.75
#define HD8_K1_NM_RAD 340.0
#define HD8_K2_NM_RAD 440.0
#define HD8_K3_NM_RAD 540.0
#define HD8_HYST_RAD (2.0 / 60.0 * 3.14159265358979323846 / 180.0) /* 2.0 arc min */
/* Share of the actuator's own inertia on the load side of the gear (the
 * output flange and bearing): the rest, rotor and wave generator, is on
 * the motor side with the encoder. */
#define SIM_LOAD_SHARE 0.02

/* The documented realistic set (assumptions, not fitted to any result). */
#define SIM_REAL_AMP_TAU_S 2.0e-4    /* an ~800 Hz current loop */
#define SIM_REAL_DELAY_TICKS 1u      /* output one tick after the sample */
#define SIM_REAL_BREAKAWAY 1.3       /* static friction 30 % above Coulomb */
#define SIM_REAL_STRIBECK_RAD_S 0.1  /* 5 rad/s at the motor */

void sim_plant_model_terms(sim_plant_model_t m, sim_plant_terms_t *t)
{
    if (m == SIM_PLANT_REALISTIC) {
        t->amp_tau_s = SIM_REAL_AMP_TAU_S;
        t->delay_ticks = SIM_REAL_DELAY_TICKS;
        t->breakaway_scale = SIM_REAL_BREAKAWAY;
        t->stribeck_rad_s = SIM_REAL_STRIBECK_RAD_S;
        t->stiffness_scale = 1.0;
        t->hysteresis_scale = 1.0;
    } else {
        t->amp_tau_s = 0.0;
        t->delay_ticks = 0u;
        t->breakaway_scale = 1.0;
        t->stribeck_rad_s = SIM_REAL_STRIBECK_RAD_S;
        t->stiffness_scale = 0.0;
        t->hysteresis_scale = 1.0;
    }
}

void sim_plant_resolve(const sim_opts_t *o, sim_plant_terms_t *t)
{
    sim_plant_model_terms(o->plant_model, t);
    const sim_plant_terms_t *s = &o->plant_terms;
    if (!isnan(s->amp_tau_s)) {
        t->amp_tau_s = s->amp_tau_s;
    }
    if (s->delay_ticks != UINT32_MAX) {
        t->delay_ticks = s->delay_ticks;
    }
    if (!isnan(s->breakaway_scale)) {
        t->breakaway_scale = s->breakaway_scale;
    }
    if (!isnan(s->stribeck_rad_s)) {
        t->stribeck_rad_s = s->stribeck_rad_s;
    }
    if (!isnan(s->stiffness_scale)) {
        t->stiffness_scale = s->stiffness_scale;
    }
    if (!isnan(s->hysteresis_scale)) {
        t->hysteresis_scale = s->hysteresis_scale;
    }
}

static int term_err(char *err, size_t errlen, const char *msg)
{
    if (err != NULL && errlen > 0u) {
        (void)snprintf(err, errlen, "%s", msg);
    }
    return -1;
}

int sim_plant_apply(const sim_plant_terms_t *t, double j_nom_kg_m2, plant_params_t *pp,
                    char *err, size_t errlen)
{
    if (!(t->amp_tau_s >= 0.0 && t->amp_tau_s <= 0.01)) {
        return term_err(err, errlen, "amplifier lag must be between 0 and 0.01 s");
    }
    if (t->delay_ticks > SIM_MAX_DELAY_TICKS) {
        return term_err(err, errlen, "delay must be between 0 and 10 ticks");
    }
    if (!(t->breakaway_scale >= 1.0 && t->breakaway_scale <= 5.0)) {
        return term_err(err, errlen, "breakaway scale must be between 1 and 5 (x xi)");
    }
    if (!(t->stribeck_rad_s >= 1e-4 && t->stribeck_rad_s <= 100.0)) {
        return term_err(err, errlen, "Stribeck velocity must be between 1e-4 and 100 rad/s");
    }
    if (!(t->stiffness_scale == 0.0 || (t->stiffness_scale >= 0.01 && t->stiffness_scale <= 100.0))) {
        return term_err(err, errlen, "stiffness scale must be 0 (rigid) or between 0.01 and 100");
    }
    if (!(t->hysteresis_scale >= 0.0 && t->hysteresis_scale <= 100.0)) {
        return term_err(err, errlen, "hysteresis scale must be between 0 and 100");
    }
    pp->amp_tau_s = t->amp_tau_s;
    if (t->breakaway_scale > 1.0) {
        pp->xi_static_nm = pp->xi_nm * t->breakaway_scale;
        pp->stribeck_rad_s = t->stribeck_rad_s;
    }
    if (t->stiffness_scale > 0.0) {
        const double total = pp->j_kg_m2;
        const double motor = (1.0 - SIM_LOAD_SHARE) * fmin(total, j_nom_kg_m2);
        pp->j_kg_m2 = motor;
        pp->j_load_kg_m2 = total - motor;
        pp->gear_k_nm_rad[0] = HD8_K1_NM_RAD * t->stiffness_scale;
        pp->gear_k_nm_rad[1] = HD8_K2_NM_RAD * t->stiffness_scale;
        pp->gear_k_nm_rad[2] = HD8_K3_NM_RAD * t->stiffness_scale;
        pp->gear_t_nm[0] = HD8_T1_NM;
        pp->gear_t_nm[1] = HD8_T2_NM;
        pp->hysteresis_rad = HD8_HYST_RAD * t->hysteresis_scale;
    }
    return 0;
}

double sim_plant_gear_k_config(const sim_plant_terms_t *t)
{
    /* One number for the three-slope curve: K2, the middle slope (a heavy
     * move's torque mostly sits above T2, where the secant stiffness is
     * 440-540 N·m/rad; below T1 it is K1 = 340). */
    return (t->stiffness_scale > 0.0) ? HD8_K2_NM_RAD : 0.0;
}

void sim_plant_draw(sim_plant_model_t m, uint64_t *st, sim_opts_t *o)
{
    if (m != SIM_PLANT_REALISTIC) {
        return;
    }
    /* Around the documented set: lag 0.05..0.5 ms, the one-tick delay
     * always (it is structural), breakaway 1..1.6 x xi, Stribeck velocity
     * 0.05..0.2 rad/s, stiffness 0.7..1.3 x and hysteresis 0.5..1.5 x the
     * catalogue (its typical-value spread). */
    sim_plant_terms_t *t = &o->plant_terms;
    o->plant_model = SIM_PLANT_REALISTIC;
    t->amp_tau_s = 5e-5 + 4.5e-4 * sim_uniform(st);
    t->delay_ticks = SIM_REAL_DELAY_TICKS;
    t->breakaway_scale = 1.0 + 0.6 * sim_uniform(st);
    t->stribeck_rad_s = 0.05 + 0.15 * sim_uniform(st);
    t->stiffness_scale = 0.7 + 0.6 * sim_uniform(st);
    t->hysteresis_scale = 0.5 + sim_uniform(st);
}

void sim_plant_replay_args(FILE *f, const sim_opts_t *o)
{
    sim_plant_terms_t t;
    sim_plant_resolve(o, &t);
    sim_plant_terms_t ideal;
    sim_plant_model_terms(SIM_PLANT_IDEAL, &ideal);
    if (o->plant_model == SIM_PLANT_IDEAL && t.amp_tau_s == 0.0 && t.delay_ticks == 0u &&
        t.breakaway_scale == 1.0 && t.stiffness_scale == 0.0) {
        return;
    }
    fprintf(f,
            " --plant-model %s --plant-amp-tau %.17g --plant-delay-ticks %u "
            "--plant-breakaway %.17g --plant-stribeck %.17g --plant-stiffness-scale %.17g "
            "--plant-hysteresis-scale %.17g",
            sim_plant_model_name(o->plant_model), t.amp_tau_s, t.delay_ticks, t.breakaway_scale,
            t.stribeck_rad_s, t.stiffness_scale, t.hysteresis_scale);
}

void sim_plant_json(FILE *f, const sim_opts_t *o)
{
    sim_plant_terms_t t;
    sim_plant_resolve(o, &t);
    fprintf(f, ", \"plant_model\": \"%s\"", sim_plant_model_name(o->plant_model));
    if (t.amp_tau_s > 0.0 || t.delay_ticks > 0u || t.breakaway_scale > 1.0 ||
        t.stiffness_scale > 0.0) {
        fprintf(f,
                ", \"plant_terms\": {\"amp_tau_s\": %.17g, \"delay_ticks\": %u, "
                "\"breakaway_scale\": %.17g, \"stribeck_rad_s\": %.17g, "
                "\"stiffness_scale\": %.17g, \"hysteresis_scale\": %.17g}",
                t.amp_tau_s, t.delay_ticks, t.breakaway_scale, t.stribeck_rad_s,
                t.stiffness_scale, t.hysteresis_scale);
    }
}
