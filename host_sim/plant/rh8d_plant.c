/* SPDX-License-Identifier: MIT */
/* rh8d_plant.c - double-precision model of the Harmonic Drive RH-8D-6006, load side, eqs. (1)-(2)
 * of the paper; contract in rh8d_plant.h. */
#include "rh8d_plant.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>

/* Kept out of line: the rare paths inlined into plant_step would make the
 * ideal step save and restore registers it does not use. */
#if defined(__GNUC__)
#define PLANT_COLD __attribute__((noinline, cold))
#else
#define PLANT_COLD
#endif

void plant_params_default(plant_params_t *p)
{
    p->j_kg_m2 = 6.87e-5;
    p->v_nm_s = 1.041e-3;
    p->k_nm_per_v = 0.21;
    p->xi_nm = 0.119;
    p->gear_ratio = 50.0;
    p->u_sat_v = 10.0;
    p->substeps = 1u;
    p->amp_tau_s = 0.0;
    p->xi_static_nm = 0.0;
    p->stribeck_rad_s = 0.0;
    p->j_load_kg_m2 = 0.0;
    p->gear_k_nm_rad[0] = 0.0;
    p->gear_k_nm_rad[1] = 0.0;
    p->gear_k_nm_rad[2] = 0.0;
    p->gear_t_nm[0] = 0.0;
    p->gear_t_nm[1] = 0.0;
    p->hysteresis_rad = 0.0;
}

int plant_is_realistic(const plant_params_t *p)
{
    return p->amp_tau_s > 0.0 || p->xi_static_nm > p->xi_nm || p->j_load_kg_m2 > 0.0;
}

static int pos_finite(double x)
{
    return isfinite(x) && x > 0.0;
}

/* The per-step constants of plant_t (see rh8d_plant.h). */
static void derive(plant_t *pl)
{
    pl->jn = pl->p.j_kg_m2 * pl->p.gear_ratio;
    pl->a_1_s = pl->p.v_nm_s / pl->p.j_kg_m2;
    pl->mu_rad_s2 = pl->p.xi_nm / pl->jn;
    pl->realistic = plant_is_realistic(&pl->p);
}

int plant_init(plant_t *pl, const plant_params_t *p)
{
    if (!pos_finite(p->j_kg_m2) || !pos_finite(p->v_nm_s) ||
        !pos_finite(p->k_nm_per_v) || !isfinite(p->xi_nm) || p->xi_nm < 0.0 ||
        !pos_finite(p->gear_ratio) || !pos_finite(p->u_sat_v) || p->substeps == 0u) {
        return -1;
    }
    const double nonneg[] = {p->amp_tau_s, p->xi_static_nm, p->stribeck_rad_s, p->j_load_kg_m2,
                             p->hysteresis_rad};
    for (unsigned i = 0; i < sizeof nonneg / sizeof nonneg[0]; ++i) {
        if (!isfinite(nonneg[i]) || nonneg[i] < 0.0) {
            return -1;
        }
    }
    if (p->xi_static_nm > p->xi_nm && !pos_finite(p->stribeck_rad_s)) {
        return -1;
    }
    if (p->j_load_kg_m2 > 0.0 &&
        (!pos_finite(p->gear_k_nm_rad[0]) || !pos_finite(p->gear_k_nm_rad[1]) ||
         !pos_finite(p->gear_k_nm_rad[2]) || !pos_finite(p->gear_t_nm[0]) ||
         !(isfinite(p->gear_t_nm[1]) && p->gear_t_nm[1] >= p->gear_t_nm[0]))) {
        return -1;
    }
    pl->p = *p;
    pl->theta_rad = 0.0;
    pl->omega_rad_s = 0.0;
    pl->theta_motor_rad = 0.0;
    pl->omega_motor_rad_s = 0.0;
    pl->u_lag_v = 0.0;
    pl->slip_rad = 0.0;
    pl->memo_a = 0.0; /* a > 0 always: the first call fills the memo */
    pl->memo_h = 0.0;
    pl->memo_decay = 0.0;
    pl->memo_keep = 1.0;
    derive(pl);
    return 0;
}

int plant_set_inertia(plant_t *pl, double j_kg_m2)
{
    if (!pos_finite(j_kg_m2)) {
        return -1;
    }
    if (pl->p.j_load_kg_m2 > 0.0) {
        /* A payload change is a change of the load behind the gear. */
        pl->p.j_load_kg_m2 = fmax(j_kg_m2 - pl->p.j_kg_m2, 1e-3 * pl->p.j_kg_m2);
        derive(pl);
        return 0;
    }
    pl->p.j_kg_m2 = j_kg_m2;
    derive(pl);
    return 0;
}

static double sgn(double x)
{
    return (x > 0.0) ? 1.0 : ((x < 0.0) ? -1.0 : 0.0);
}

/* Exact motion over h with w' = c - a w (a > 0): advances th, w. With
 * pl, 1 - e^{-ah} comes from (and refreshes) pl's memo; the key is the
 * exact pair (a, h), so the value is the one expm1 would return. */
static void linear_segment(double *th, double *w, double a, double c, double h, plant_t *pl)
{
    const double w_inf = c / a;
    double decay;
    if (pl != NULL && a == pl->memo_a && h == pl->memo_h) {
        decay = pl->memo_decay;
    } else {
        decay = -expm1(-a * h); /* 1 - e^{-ah}, accurate for small ah */
        if (pl != NULL) {
            pl->memo_a = a;
            pl->memo_h = h;
            pl->memo_decay = decay;
            pl->memo_keep = 1.0 - decay;
        }
    }
    *th += w_inf * h + (*w - w_inf) * decay / a;
    *w = w_inf + (*w - w_inf) * (1.0 - decay);
}

/* Exact motion of (th, w) over dt_s with w' = bu - a w - mu f: mu_move while
 * moving, sticking at rest while |bu| <= mu_stick. */
static void advance_fr(double *th, double *wp, double a, double bu, double mu_move,
                       double mu_stick, double dt_s, plant_t *pl)
{
    double left = dt_s;

    /* At most: one moving segment ending at zero velocity, then one stick
     * or breakaway segment (a breakaway cannot reverse within constant u). */
    for (int seg = 0; seg < 3 && left > 0.0; ++seg) {
        double dir = sgn(*wp);
        double mu = mu_move;
        if (dir == 0.0) {
            if (fabs(bu) <= mu_stick) {
                return; /* stuck: the drive torque does not exceed xi */
            }
            dir = sgn(bu);
        }
        const double c = bu - mu * dir;
        if (*wp != 0.0 && c * dir < 0.0) {
            /* Decelerating: w(t) = w_inf + (w0 - w_inf) e^{-at} hits 0 at
             * t0 = log(1 - w0/w_inf)/a (w0, w_inf of opposite sign). */
            const double w_inf = c / a;
            const double x = -*wp / w_inf; /* > 0 */
            /* log1p(x) >= x / (1 + x): when that bound already puts t0 past
             * the step (with a 1e-6 margin for every rounding involved), the
             * shaft does not stop within it and log1p is not needed; the
             * branch taken is the one log1p would have chosen. */
            const bool stops_later = x / (1.0 + x) > a * left * (1.0 + 1.0e-6);
            const double t0 = stops_later ? left : log1p(x) / a;
            if (!stops_later && t0 <= left) {
                double w = *wp;
                linear_segment(th, &w, a, c, t0, NULL);
                *wp = 0.0;
                left -= t0;
                continue;
            }
        }
        linear_segment(th, wp, a, c, left, pl);
        if (sgn(*wp) == -dir) {
            *wp = 0.0; /* rounding at t0 ~ left: no sign flip */
        }
        left = 0.0;
    }
}

double plant_friction_nm(const plant_params_t *p, double w_rad_s)
{
    if (!(p->xi_static_nm > p->xi_nm)) {
        return p->xi_nm;
    }
    const double r = w_rad_s / p->stribeck_rad_s;
    return p->xi_nm + (p->xi_static_nm - p->xi_nm) * exp(-r * r);
}

/* Elastic torque of the three-slope spring at deflection d (odd in d). */
static double spring_nm(const plant_params_t *p, double d)
{
    const double k1 = p->gear_k_nm_rad[0], k2 = p->gear_k_nm_rad[1], k3 = p->gear_k_nm_rad[2];
    const double t1 = p->gear_t_nm[0], t2 = p->gear_t_nm[1];
    const double phi1 = t1 / k1;
    const double phi2 = phi1 + (t2 - t1) / k2;
    const double x = fabs(d);
    double t;
    if (x <= phi1) {
        t = k1 * x;
    } else if (x <= phi2) {
        t = t1 + k2 * (x - phi1);
    } else {
        t = t2 + k3 * (x - phi2);
    }
    return d < 0.0 ? -t : t;
}

double plant_gear_torque_nm(const plant_params_t *p, double d_rad, double *slip_rad)
{
    if (!(p->j_load_kg_m2 > 0.0)) {
        return 0.0;
    }
    double th = 0.0;
    if (p->hysteresis_rad > 0.0) {
        const double k1 = p->gear_k_nm_rad[0];
        const double lim = 0.5 * k1 * p->hysteresis_rad;
        th = k1 * (d_rad - *slip_rad);
        if (th > lim) {
            *slip_rad = d_rad - lim / k1;
            th = lim;
        } else if (th < -lim) {
            *slip_rad = d_rad + lim / k1;
            th = -lim;
        }
    }
    return spring_nm(p, d_rad) + th;
}

/* One sub-step h of the realistic plant with the lag's mean input; e is
 * e^{-h/tau} (computed once per plant_step). */
static void advance_real(plant_t *pl, double u_v, double h, double e)
{
    const plant_params_t *p = &pl->p;
    double u = u_v;
    if (p->amp_tau_s > 0.0) {
        const double u0 = pl->u_lag_v;
        /* mean of u + (u0 - u) e^{-t/tau} over [0, h] */
        u = u_v + (u0 - u_v) * p->amp_tau_s / h * (1.0 - e);
        pl->u_lag_v = u_v + (u0 - u_v) * e;
    }
    const double n = p->gear_ratio;
    const double jn = p->j_kg_m2 * n;
    const bool rigid = !(p->j_load_kg_m2 > 0.0);
    /* The gear torque at the sub-step's midpoint deflection (predicted from
     * the velocities), held over it: a midpoint rule, second order. */
    const double tau_gear =
        rigid ? 0.0
              : plant_gear_torque_nm(p,
                                     pl->theta_motor_rad - pl->theta_rad +
                                         0.5 * h * (pl->omega_motor_rad_s - pl->omega_rad_s),
                                     &pl->slip_rad);
    const double a = p->v_nm_s / p->j_kg_m2;
    const double bu = (p->k_nm_per_v * u - tau_gear / n) / jn;
    const double xi_s = p->xi_static_nm > p->xi_nm ? p->xi_static_nm : p->xi_nm;
    const double mu_move = plant_friction_nm(p, pl->omega_motor_rad_s) / jn;
    advance_fr(&pl->theta_motor_rad, &pl->omega_motor_rad_s, a, bu, mu_move, xi_s / jn, h, pl);
    if (rigid) {
        pl->theta_rad = pl->theta_motor_rad;
        pl->omega_rad_s = pl->omega_motor_rad_s;
    } else {
        /* load: J_L n^2 theta_l'' = tau_gear (output side), exact for the
         * held torque */
        const double acc = tau_gear / (p->j_load_kg_m2 * n * n);
        pl->theta_rad += h * pl->omega_rad_s + 0.5 * h * h * acc;
        pl->omega_rad_s += h * acc;
    }
}

/* The realistic plant's sub-steps (out of line: the ideal step stays short). */
PLANT_COLD static void step_realistic(plant_t *pl, double u, double dt_s)
{
    uint32_t ns = (uint32_t)ceil(dt_s / PLANT_REAL_STEP_S);
    ns = ns > pl->p.substeps ? ns : pl->p.substeps;
    ns = ns > 0u ? ns : 1u;
    const double hr = dt_s / (double)ns;
    const double e = pl->p.amp_tau_s > 0.0 ? exp(-hr / pl->p.amp_tau_s) : 0.0;
    for (uint32_t i = 0; i < ns; ++i) {
        advance_real(pl, u, hr, e);
    }
}

/* The ideal plant in several sub-steps (out of line, as above). */
PLANT_COLD static void step_substeps(plant_t *pl, double u, double dt_s)
{
    const double h = dt_s / (double)pl->p.substeps;
    for (uint32_t i = 0; i < pl->p.substeps; ++i) {
        plant_advance_ideal(pl, u, h);
    }
}

void plant_step(plant_t *pl, double u_v, double dt_s)
{
    if (pl->realistic) {
        step_realistic(pl, plant_clamp_u(pl, u_v), dt_s);
        return;
    }
    if (pl->p.substeps == 1u) {
        plant_step_ideal(pl, u_v, dt_s); /* dt_s / 1 is dt_s: the same step, no division */
        return;
    }
    step_substeps(pl, plant_clamp_u(pl, u_v), dt_s);
    pl->theta_motor_rad = pl->theta_rad;
    pl->omega_motor_rad_s = pl->omega_rad_s;
}
