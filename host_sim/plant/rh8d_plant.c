#include "rh8d_plant.h"

#include <math.h>

void plant_params_default(plant_params_t *p)
{
    p->j_kg_m2 = 6.87e-5;
    p->v_nm_s = 1.041e-3;
    p->k_nm_per_v = 0.21;
    p->xi_nm = 0.119;
    p->gear_ratio = 50.0;
    p->u_sat_v = 10.0;
    p->substeps = 1u;
}

static int pos_finite(double x)
{
    return isfinite(x) && x > 0.0;
}

int plant_init(plant_t *pl, const plant_params_t *p)
{
    if (!pos_finite(p->j_kg_m2) || !pos_finite(p->v_nm_s) ||
        !pos_finite(p->k_nm_per_v) || !isfinite(p->xi_nm) || p->xi_nm < 0.0 ||
        !pos_finite(p->gear_ratio) || !pos_finite(p->u_sat_v) || p->substeps == 0u) {
        return -1;
    }
    pl->p = *p;
    pl->theta_rad = 0.0;
    pl->omega_rad_s = 0.0;
    return 0;
}

int plant_set_inertia(plant_t *pl, double j_kg_m2)
{
    if (!pos_finite(j_kg_m2)) {
        return -1;
    }
    pl->p.j_kg_m2 = j_kg_m2;
    return 0;
}

static double sgn(double x)
{
    return (x > 0.0) ? 1.0 : ((x < 0.0) ? -1.0 : 0.0);
}

/* Exact motion over h with w' = c - a w (a > 0): advances th, w. */
static void linear_segment(double *th, double *w, double a, double c, double h)
{
    const double w_inf = c / a;
    const double decay = -expm1(-a * h); /* 1 - e^{-ah}, accurate for small ah */
    *th += w_inf * h + (*w - w_inf) * decay / a;
    *w = w_inf + (*w - w_inf) * (1.0 - decay);
}

static void advance(plant_t *pl, double u_v, double dt_s)
{
    const double jn = pl->p.j_kg_m2 * pl->p.gear_ratio;
    const double a = pl->p.v_nm_s / pl->p.j_kg_m2;
    const double bu = pl->p.k_nm_per_v * u_v / jn;   /* drive acceleration */
    const double mu = pl->p.xi_nm / jn;              /* friction acceleration */
    double left = dt_s;

    /* At most: one moving segment ending at zero velocity, then one stick
     * or breakaway segment (a breakaway cannot reverse within constant u). */
    for (int seg = 0; seg < 3 && left > 0.0; ++seg) {
        double dir = sgn(pl->omega_rad_s);
        if (dir == 0.0) {
            if (fabs(bu) <= mu) {
                return; /* stuck: the drive torque does not exceed xi */
            }
            dir = sgn(bu);
        }
        const double c = bu - mu * dir;
        if (pl->omega_rad_s != 0.0 && c * dir < 0.0) {
            /* Decelerating: w(t) = w_inf + (w0 - w_inf) e^{-at} hits 0 at
             * t0 = log(1 - w0/w_inf)/a (w0, w_inf of opposite sign). */
            const double w_inf = c / a;
            const double t0 = log1p(-pl->omega_rad_s / w_inf) / a;
            if (t0 <= left) {
                double w = pl->omega_rad_s;
                linear_segment(&pl->theta_rad, &w, a, c, t0);
                pl->omega_rad_s = 0.0;
                left -= t0;
                continue;
            }
        }
        linear_segment(&pl->theta_rad, &pl->omega_rad_s, a, c, left);
        if (sgn(pl->omega_rad_s) == -dir) {
            pl->omega_rad_s = 0.0; /* rounding at t0 ~ left: no sign flip */
        }
        left = 0.0;
    }
}

void plant_step(plant_t *pl, double u_v, double dt_s)
{
    double u = u_v;
    if (isnan(u)) {
        u = 0.0;
    }
    if (u > pl->p.u_sat_v) {
        u = pl->p.u_sat_v;
    } else if (u < -pl->p.u_sat_v) {
        u = -pl->p.u_sat_v;
    }
    const double h = dt_s / (double)pl->p.substeps;
    for (uint32_t i = 0; i < pl->p.substeps; ++i) {
        advance(pl, u, h);
    }
}
