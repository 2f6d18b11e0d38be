/*
 * rh8d_plant.h - double-precision model of the Harmonic Drive RH-8D-6006,
 * load side, eqs. (1)-(2) of the paper:
 *
 *     theta'' = -(v/J) theta' + (k/(J n)) u - (xi/(J n)) f(theta', u)
 *
 * Coulomb friction as the paper states it: f = sign(theta') while moving;
 * at zero velocity the shaft sticks while |k u| <= xi and otherwise breaks
 * away in the direction of u. The input u is held over each step (the
 * DAC's zero-order hold) after amplifier saturation at +/-u_sat.
 *
 * Integration is exact: between friction events the motion is linear with
 * constant input, solved in closed form; the time at which a decelerating
 * shaft reaches zero velocity is found analytically and the stick/slip
 * decision is taken there. So there is no chatter through zero velocity
 * and the result does not depend on the sub-step count except for rounding.
 */
#ifndef RH8D_PLANT_H
#define RH8D_PLANT_H

#include <stdint.h>

typedef struct {
    double j_kg_m2;         /* J: actual inertia (payload included) */
    double v_nm_s;          /* v: viscous friction */
    double k_nm_per_v;      /* k: electromechanical constant */
    double xi_nm;           /* xi: Coulomb friction */
    double gear_ratio;      /* n */
    double u_sat_v;         /* servo-amplifier saturation, volts */
    uint32_t substeps;      /* sub-steps per plant_step call, >= 1 */
} plant_params_t;

typedef struct {
    plant_params_t p;
    double theta_rad;
    double omega_rad_s;
} plant_t;

/* The paper's Sec. 5 values, u_sat = 10 V, one sub-step. */
void plant_params_default(plant_params_t *p);

/* 0 on success, -1 if a parameter is not finite or not positive
 * (xi may be 0). State starts at rest at theta = 0. */
int plant_init(plant_t *pl, const plant_params_t *p);

/* Change the inertia mid-run (payload step); -1 if not finite positive. */
int plant_set_inertia(plant_t *pl, double j_kg_m2);

/* Advance dt_s with input u_v held constant (after saturation). */
void plant_step(plant_t *pl, double u_v, double dt_s);

#endif /* RH8D_PLANT_H */
