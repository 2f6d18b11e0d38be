/* SPDX-License-Identifier: MIT */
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
 *
 * Realistic terms (docs/montecarlo_identification.md, "A more realistic
 * plant"), each off at its default; with all of them off the plant is the
 * exact model above, bit for bit:
 *   - amplifier current-loop lag: the torque follows k u through a first-
 *     order lag of time constant amp_tau_s;
 *   - breakaway friction xi_static_nm > xi_nm with a Stribeck curve: at rest
 *     the shaft sticks while |k u - tau_gear/n| <= xi_s; moving, the friction
 *     is xi + (xi_s - xi) exp(-(w/w_s)^2);
 *   - torsional compliance of the Harmonic Drive between the motor (and its
 *     encoder) and the load: a load inertia j_load_kg_m2 (motor-side
 *     equivalent, J_L/n^2) behind a three-slope spring (K1, K2, K3 with the
 *     torque breakpoints T1, T2, output side, as Harmonic Drive specifies its
 *     gears) in parallel with an elastic-plastic element of stiffness K1
 *     that slips at K1 * hysteresis_rad / 2, which gives a loop of width
 *     hysteresis_rad at zero torque (the catalogue's "hysteresis loss").
 * With any of them on, each plant_step is integrated in sub-steps of at most
 * PLANT_REAL_STEP_S: the lag's exact mean over the sub-step is held, friction
 * is taken at the sub-step's start velocity (stick/slip still decided
 * analytically within it), and motor and load are coupled by a symplectic
 * split (first order in the sub-step; tests/eigen bounds the error).
 */
#ifndef RH8D_PLANT_H
#define RH8D_PLANT_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

typedef struct {
    double j_kg_m2;         /* J: actual inertia (payload included) */
    double v_nm_s;          /* v: viscous friction */
    double k_nm_per_v;      /* k: electromechanical constant */
    double xi_nm;           /* xi: Coulomb friction */
    double gear_ratio;      /* n */
    double u_sat_v;         /* servo-amplifier saturation, volts */
    uint32_t substeps;      /* sub-steps per plant_step call, >= 1 */
    /* Realistic terms (0 = off). */
    double amp_tau_s;       /* current-loop lag time constant */
    double xi_static_nm;    /* breakaway friction (> xi_nm to take effect) */
    double stribeck_rad_s;  /* Stribeck velocity, output side (> 0 with xi_static) */
    double j_load_kg_m2;    /* load behind the gear compliance, motor-side equivalent;
                               0: rigid gear (the fields below unused) */
    double gear_k_nm_rad[3]; /* K1, K2, K3, output side */
    double gear_t_nm[2];    /* T1, T2: torque breakpoints, output side */
    double hysteresis_rad;  /* loop width at zero torque, output side */
} plant_params_t;

#define PLANT_REAL_STEP_S 2.0e-5

typedef struct {
    plant_params_t p;
    double theta_rad;       /* load (output) angle: what the user positions */
    double omega_rad_s;
    /* Motor side (output-referred, theta_m = motor angle / n): what the
     * encoder sees. Equal to theta/omega while the gear is rigid. */
    double theta_motor_rad;
    double omega_motor_rad_s;
    double u_lag_v;         /* amplifier lag state */
    double slip_rad;        /* hysteresis element's slip z */
    /* Memo of 1 - e^{-a h} for the last (a, h) of a whole-step segment:
     * the same a and tick length recur every tick (an expm1 saved, the
     * value bit-identical). Set by plant_init. */
    double memo_a;
    double memo_h;
    double memo_decay;
    double memo_keep;       /* 1 - memo_decay */
    /* The ideal plant's per-step constants, derived from p by plant_init
     * and plant_set_inertia with the very operations plant_step used to
     * do each step (so the values, and the trajectories, are the same to
     * the bit): J n, v/J, xi/(J n), and whether a realistic term is on. */
    double jn;
    double a_1_s;
    double mu_rad_s2;
    int realistic;
} plant_t;

/* The paper's Sec. 5 values, u_sat = 10 V, one sub-step. */
void plant_params_default(plant_params_t *p);

/* 0 on success, -1 if a parameter is not finite or not positive
 * (xi may be 0). State starts at rest at theta = 0. */
int plant_init(plant_t *pl, const plant_params_t *p);

/* Change the inertia mid-run (payload step) to a total of j_kg_m2; with a
 * compliant gear the load behind it changes (at least 1e-3 of the motor
 * side's). -1 if not finite positive. */
int plant_set_inertia(plant_t *pl, double j_kg_m2);

/* Advance dt_s with input u_v held constant (after saturation). */
void plant_step(plant_t *pl, double u_v, double dt_s);

/* 1 if any realistic term is on. */
int plant_is_realistic(const plant_params_t *p);

/* The gear's output torque at deflection d = theta_motor - theta_load with
 * hysteresis slip *slip_rad (updated: the elastic-plastic element slips when
 * its torque would exceed K1 * hysteresis / 2). Rigid gear: 0. */
double plant_gear_torque_nm(const plant_params_t *p, double d_rad, double *slip_rad);

/* Friction magnitude (N m, motor side) while moving at w (output side):
 * xi + (xi_s - xi) exp(-(w/w_s)^2), or xi without the Stribeck term. */
double plant_friction_nm(const plant_params_t *p, double w_rad_s);


/* The ideal plant's step, inline (the simulator's plain loop runs it every
 * tick: host_sim's cost, tools/bench_sim.sh); plant_step runs the same
 * code, so the bits are the same either way. */
#if defined(__GNUC__)
#define PLANT_ALWAYS_INLINE __attribute__((always_inline))
#else
#define PLANT_ALWAYS_INLINE
#endif

/* The inline step compares doubles exactly on purpose (the memo's key, a
 * velocity of exactly 0): included by code built with -Wfloat-equal (the
 * PIL image), it says so here once. */
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wfloat-equal"
#endif

/* The input plant_step applies: NaN as 0 V, then the amplifier's
 * saturation at +/-u_sat. */
static inline double plant_clamp_u(const plant_t *pl, double u_v)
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
    return u;
}

/* 1 - e^{-ah} from pl's memo (the key is the exact pair (a, h), so the
 * value is the one expm1 returns), and its complement. */
static inline double plant_memo_decay_(plant_t *pl, double a, double h, double *keep)
{
    if (!(a == pl->memo_a && h == pl->memo_h)) {
        pl->memo_a = a;
        pl->memo_h = h;
        pl->memo_decay = -expm1(-a * h);
        pl->memo_keep = 1.0 - pl->memo_decay;
    }
    *keep = pl->memo_keep;
    return pl->memo_decay;
}

/* What a caller stepping the ideal plant by one fixed h with a fixed
 * inertia (host_sim's plain loop: SIM_TICK_S, and no payload step, so
 * a_1_s does not move) can take once instead of every step: 1 - e^{-ah}
 * and its complement (the memo's values for the key (a, h), so the same
 * bits) and the stop test's bound a h (1 + 1e-6), the very expression the
 * step evaluates. plant_ideal_tick_init fills it (and the memo). */
typedef struct {
    double h;
    double decay;           /* 1 - e^{-a h} */
    double keep;            /* 1 - decay */
    double stop_bound;      /* a h (1 + 1e-6) */
} plant_ideal_tick_t;

/* The ideal step's last segment, over left from (th, w) with c = bu - mu
 * dir, for the direction pos (dir = +1 if pos, else -1; a constant where
 * it is inlined). whole: the segment spans pre's h (then its decay is
 * pre's, the memo's value for the key (a, h)). */
PLANT_ALWAYS_INLINE static inline void plant_ideal_last_(plant_t *pl, double a, double th,
                                                        double w, double c, double left,
                                                        const plant_ideal_tick_t *pre,
                                                        bool whole, bool pos)
{
    double keep;
    double decay;
    if (pre != NULL && whole) {
        keep = pre->keep;
        decay = pre->decay;
    } else {
        decay = plant_memo_decay_(pl, a, left, &keep);
    }
    const double w_inf = c / a;
    th += w_inf * left + (w - w_inf) * decay / a;
    w = w_inf + (w - w_inf) * keep;
    if (pos ? w < 0.0 : w > 0.0) { /* w dir < 0 */
        w = 0.0; /* rounding at t0 ~ left: no sign flip */
    }
    pl->theta_rad = th;
    pl->omega_rad_s = w;
}

/* The ideal step once the direction pos is known (see plant_advance_ideal_). */
PLANT_ALWAYS_INLINE static inline void plant_ideal_dir_(plant_t *pl, double a, double mu,
                                                       double bu, double th, double w,
                                                       double left,
                                                       const plant_ideal_tick_t *pre, bool pos)
{
    const double c = pos ? bu - mu : bu + mu; /* bu - mu dir */
    if (w != 0.0 && (pos ? c < 0.0 : c > 0.0)) { /* c dir < 0 */
        /* decelerating: advance_fr's zero-velocity time and log1p bound */
        const double w_inf = c / a;
        const double x = -w / w_inf; /* > 0 */
        const double bound = (pre != NULL) ? pre->stop_bound : a * left * (1.0 + 1.0e-6);
        const bool stops_later = x / (1.0 + x) > bound;
        const double t0 = stops_later ? left : log1p(x) / a;
        if (!stops_later && t0 <= left) {
            /* linear_segment over t0 (no memo; the velocity is 0 after it) */
            const double w_inf0 = c / a;
            const double decay0 = -expm1(-a * t0);
            th += w_inf0 * t0 + (w - w_inf0) * decay0 / a;
            w = 0.0;
            left -= t0;
            if (!(left > 0.0) || fabs(bu) <= mu) {
                pl->theta_rad = th; /* stopped, and stuck for the rest */
                pl->omega_rad_s = w;
                return;
            }
            /* a breakaway in the direction of u (it cannot reverse within u) */
            if (bu > 0.0) {
                plant_ideal_last_(pl, a, th, w, bu - mu, left, pre, false, true);
            } else {
                plant_ideal_last_(pl, a, th, w, bu + mu, left, pre, false, false);
            }
            return;
        }
    }
    plant_ideal_last_(pl, a, th, w, c, left, pre, true, pos);
}

/* advance_fr for the ideal plant (mu_move = mu_stick = xi/(J n)), written
 * out for its one friction level with the state in registers: the same
 * operations on the same values in the same order as advance_fr and
 * linear_segment, so the same bits at a fraction of the instructions
 * (host_sim's cost, tools/bench_sim.sh). The direction dir = +/-1 is a
 * constant of each branch (pos: dir > 0) and its products are written as
 * what they are exactly: mu dir is +/-mu, so bu - mu dir is bu - mu or
 * bu + mu (x - (-y) is x + y by IEEE 754's definition, signed zeros
 * included); c dir < 0 is c < 0 or c > 0 (-c < 0 exactly when c > 0, NaN
 * false both ways), and w dir < 0 likewise. pre: NULL, or the tick
 * constants for this pl with h == pre->h (then the whole-step segment
 * takes its decay from pre and the stop test its bound: the values the
 * memo and the expression give). */
PLANT_ALWAYS_INLINE static inline void plant_advance_ideal_(plant_t *pl, double u_v, double h,
                                                           const plant_ideal_tick_t *pre)
{
    const double a = pl->a_1_s;
    const double mu = pl->mu_rad_s2;
    const double bu = pl->p.k_nm_per_v * u_v / pl->jn; /* drive acceleration */
    const double th = pl->theta_rad;
    const double w = pl->omega_rad_s;
    if (!(h > 0.0)) {
        return; /* advance_fr does nothing either */
    }
    if (w > 0.0) {
        plant_ideal_dir_(pl, a, mu, bu, th, w, h, pre, true);
    } else if (w < 0.0) {
        plant_ideal_dir_(pl, a, mu, bu, th, w, h, pre, false);
    } else if (!(fabs(bu) <= mu)) {
        /* at rest (NaN too, as sgn makes it) and the drive torque exceeds
         * xi: a breakaway in the direction of u (else stuck) */
        if (bu > 0.0) {
            plant_ideal_dir_(pl, a, mu, bu, th, w, h, pre, true);
        } else {
            plant_ideal_dir_(pl, a, mu, bu, th, w, h, pre, false);
        }
    }
}

/* plant_advance_ideal_ without tick constants (plant_step's sub-steps). */
PLANT_ALWAYS_INLINE static inline void plant_advance_ideal(plant_t *pl, double u_v, double h)
{
    plant_advance_ideal_(pl, u_v, h, NULL);
}

/* plant_step for a plant that is neither realistic nor sub-stepped
 * (plant_is_ideal_step): the same operations, inline. */
PLANT_ALWAYS_INLINE static inline void plant_step_ideal(plant_t *pl, double u_v, double dt_s)
{
    plant_advance_ideal(pl, plant_clamp_u(pl, u_v), dt_s);
    pl->theta_motor_rad = pl->theta_rad;
    pl->omega_motor_rad_s = pl->omega_rad_s;
}

/* The tick constants of pl for steps of h (valid while its inertia, so
 * a_1_s, stays: plant_set_inertia invalidates them). */
static inline void plant_ideal_tick_init(plant_t *pl, double h, plant_ideal_tick_t *t)
{
    t->h = h;
    t->decay = plant_memo_decay_(pl, pl->a_1_s, h, &t->keep);
    t->stop_bound = pl->a_1_s * h * (1.0 + 1.0e-6);
}

/* plant_step_ideal(pl, u_v, pre->h) with pre's constants. clamp false: the
 * caller knows u_v is neither NaN nor beyond +/-u_sat (a DAC's output
 * within the saturation), where plant_clamp_u returns u_v itself. The
 * motor side's copy of the state is left to the caller when motor is
 * false (plant_sync_motor: the plain loop reads theta_rad while the gear
 * is rigid and copies once at the end). */
PLANT_ALWAYS_INLINE static inline void plant_step_ideal_tick(plant_t *pl, double u_v,
                                                             const plant_ideal_tick_t *pre,
                                                             bool clamp, bool motor)
{
    plant_advance_ideal_(pl, clamp ? plant_clamp_u(pl, u_v) : u_v, pre->h, pre);
    if (motor) {
        pl->theta_motor_rad = pl->theta_rad;
        pl->omega_motor_rad_s = pl->omega_rad_s;
    }
}

/* The ideal plant's motor side is its load side (rigid gear). */
static inline void plant_sync_motor(plant_t *pl)
{
    pl->theta_motor_rad = pl->theta_rad;
    pl->omega_motor_rad_s = pl->omega_rad_s;
}

#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

/* 1 if plant_step is plant_step_ideal for pl: no realistic term, one
 * sub-step (fixed for a run: plant_set_inertia keeps both). */
static inline int plant_is_ideal_step(const plant_t *pl)
{
    return !pl->realistic && pl->p.substeps == 1u;
}

#endif /* RH8D_PLANT_H */
