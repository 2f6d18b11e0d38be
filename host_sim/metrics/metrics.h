/* SPDX-License-Identifier: MIT */
/*
 * metrics.h - how a closed-loop run is scored, in one place for SIL
 * (sim_run), HIL (host_sim hil) and PIL.
 *
 * Every figure is taken against the COMMANDED trajectory, the one the host
 * asked for, never against the drive's internal reference (which freezes
 * when the supervisor faults): a drive that stops is not "on target".
 *
 *   max_error_pct       100 max_k |theta*_k - theta_k| / Theta, true angle
 *   final_error_counts  mean |theta*_k - theta_meas_k| over the last 100 ticks
 *   bounded             every theta, omega, u finite and |theta| <= 10 Theta + 1 rad
 *   settled             move/multi: max |theta* - theta| over the last 100 ticks
 *                       <= the final tolerance, max(10 counts, 0.5 % of Theta);
 *                       sine (no end position): the error does not grow, i.e.
 *                       the last period's max |e| <= 1.05 x the one before plus
 *                       the final tolerance (runs shorter than two periods: the
 *                       move rule on the last 100 ticks, tolerance 5 % of Theta)
 *   stable              bounded and settled and no fault stopped the move
 *   chatter_rms_v       RMS of u minus its centred 21-sample mean
 *   u_req_max_v         max over the commanded trajectory of
 *                       (J n a* + v n w* + xi sign(w*)) / k on the REAL plant
 *   feasible            u_req_max_v <= 0.8 u_sat
 *
 * The accumulator is streaming (a 32-sample ring for the chatter), so its
 * memory does not grow with the run length.
 */
#ifndef METRICS_H
#define METRICS_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#define METRICS_FINAL_TICKS 100u
#define METRICS_CHATTER_HALF 10u
#define METRICS_CHATTER_WIN (2u * METRICS_CHATTER_HALF + 1u)
#define METRICS_RING 32u    /* a power of two >= METRICS_CHATTER_WIN + 1 */
#define METRICS_RING_MASK (METRICS_RING - 1u)
#define METRICS_SETTLE_COUNTS 10.0
#define METRICS_SETTLE_FRAC 0.005
#define METRICS_FEASIBLE_FRAC 0.8

typedef struct {
    double amplitude_rad;   /* Theta (sign ignored; 0 counts as 1 rad) */
    double rad_per_count;   /* encoder resolution of the run */
    uint32_t ticks;         /* run length, ticks */
    uint32_t sine_period_ticks; /* > 0: a periodic reference (settled rule) */
} metrics_cfg_t;

typedef struct {
    metrics_cfg_t c;
    double theta_amp_rad;
    double bound_rad;
    double tol_rad;
    uint32_t k;
    double max_err_rad;
    double u_max_v;
    double final_acc_rad;
    uint32_t final_n;
    double final_max_true_rad;
    double max_abs_theta_rad;
    bool bounded;
    bool nonfinite;
    /* sine: max |e| of the current and the previous full period */
    double per_cur_rad, per_prev_rad, per_last_rad;
    uint32_t periods_done;
    /* chatter: ring of the last 32 u (index k mod 32), running window sum */
    double ring[METRICS_RING];
    uint32_t per_left;      /* sine: ticks left in the current period */
    double win_sum;
    double chat_acc;        /* its samples: one per tick from tick 20 (k - 20 of them) */
} metrics_t;

typedef struct {
    double max_error_pct;
    double final_error_counts;
    double u_max_abs_v;
    double chatter_rms_v;
    double max_abs_theta_rad;
    bool bounded;
    bool settled;
    bool nonfinite;
} metrics_result_t;

void metrics_init(metrics_t *m, const metrics_cfg_t *c);

/* One tick: commanded reference, true and measured angle, plant velocity,
 * controller output (volts). Inline (host_sim's cost per tick,
 * tools/bench_sim.sh), and with fewer instructions than the plain
 * statement of the rules, the same figures to the bit: a new |theta| peak
 * is the only tick at which the bound can newly be crossed; the chatter
 * ring holds the last 32 u (zeros at first, and x - 0.0 is x, so the
 * window sum needs no warm-up branch). */
#if defined(__GNUC__)
#define METRICS_ALWAYS_INLINE __attribute__((always_inline))
#else
#define METRICS_ALWAYS_INLINE
#endif

/* metrics_tick with the tick's three conditions given: tail = the tick is
 * in the final window (k + METRICS_FINAL_TICKS >= c.ticks), full = the
 * chatter window is full (k + 1 >= METRICS_CHATTER_WIN), periodic =
 * c.sine_period_ticks > 0. metrics_tick computes them; a caller that knows
 * them for a stretch of ticks (host_sim's plain loop) passes constants, and
 * the branches fold. They must be those values. metrics_tick_at: the
 * same with the tick's index k given (it must be m->k) and m->k not
 * advanced: a caller that counts the ticks itself (host_sim's plain loop)
 * sets m->k once at the end. */
METRICS_ALWAYS_INLINE static inline void metrics_tick_at(metrics_t *m, uint32_t k, double ref_rad,
                                                         double theta_rad, double theta_meas_rad,
                                                         double omega_rad_s, double u_v,
                                                         bool tail, bool full, bool periodic)
{
    const double e = fabs(ref_rad - theta_rad);
    const double at = fabs(theta_rad);
    if (!isfinite(theta_rad) || !isfinite(omega_rad_s) || !isfinite(u_v)) {
        m->nonfinite = true;
        m->bounded = false;
    }
    if (at > m->max_abs_theta_rad) {
        m->max_abs_theta_rad = at;
        if (at > m->bound_rad) {
            m->bounded = false;
        }
    }
    if (e > m->max_err_rad) {
        m->max_err_rad = e;
    }
    const double au = fabs(u_v);
    if (au > m->u_max_v) {
        m->u_max_v = au;
    }
    /* Counters instead of k mod N: the same ticks. */
    if (tail) {
        m->final_acc_rad += fabs(ref_rad - theta_meas_rad);
        m->final_n++;
        /* NaN compares false: a non-finite tail is caught by bounded */
        m->final_max_true_rad = e > m->final_max_true_rad ? e : m->final_max_true_rad;
    }
    if (periodic) {
        m->per_cur_rad = e > m->per_cur_rad ? e : m->per_cur_rad;
        if (--m->per_left == 0u) {
            m->per_left = m->c.sine_period_ticks;
            m->per_prev_rad = m->per_last_rad;
            m->per_last_rad = m->per_cur_rad;
            m->per_cur_rad = 0.0;
            m->periods_done++;
        }
    }
    /* Chatter, in the very order of metrics_chatter_rms_v's sums: u_{k-21}
     * leaves the window (still 0 while k < 21), u_{k-10} is its centre. */
    m->win_sum += u_v - m->ring[(k - METRICS_CHATTER_WIN) & METRICS_RING_MASK];
    m->ring[k & METRICS_RING_MASK] = u_v;
    if (full) {
        const double mid = m->ring[(k - METRICS_CHATTER_HALF) & METRICS_RING_MASK];
        const double d = mid - m->win_sum / (double)METRICS_CHATTER_WIN;
        m->chat_acc += d * d;
    }
}

METRICS_ALWAYS_INLINE static inline void metrics_tick_as(metrics_t *m, double ref_rad,
                                                         double theta_rad, double theta_meas_rad,
                                                         double omega_rad_s, double u_v,
                                                         bool tail, bool full, bool periodic)
{
    const uint32_t k = m->k;
    metrics_tick_at(m, k, ref_rad, theta_rad, theta_meas_rad, omega_rad_s, u_v, tail, full,
                    periodic);
    m->k = k + 1u;
}

static inline void metrics_tick(metrics_t *m, double ref_rad, double theta_rad,
                                double theta_meas_rad, double omega_rad_s, double u_v)
{
    const uint32_t k = m->k;
    metrics_tick_as(m, ref_rad, theta_rad, theta_meas_rad, omega_rad_s, u_v,
                    k + METRICS_FINAL_TICKS >= m->c.ticks, /* c.ticks may be set late (hil) */
                    k + 1u >= METRICS_CHATTER_WIN, m->c.sine_period_ticks > 0u);
}

/* Scores so far (normally after the last tick). */
void metrics_finish(const metrics_t *m, metrics_result_t *r);

/* Voltage the plant (J, v, xi, k, n) needs to follow a reference with
 * velocity w and acceleration a exactly: (J n a + v n w + xi sign(w)) / k. */
double metrics_u_req_v(double j_kg_m2, double v_nm_s, double xi_nm, double k_nm_per_v,
                       double gear_ratio, double w_rad_s, double a_rad_s2);

/* RMS of u minus its centred 21-sample moving average over the samples
 * with a full window (0 if n < 21); the same figure as the accumulator. */
double metrics_chatter_rms_v(const double *u, uint32_t n);

#endif /* METRICS_H */
