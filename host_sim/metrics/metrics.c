/* SPDX-License-Identifier: MIT */
/* metrics.c - how a closed-loop run is scored, in one place for SIL (sim_run), HIL (host_sim hil)
 * and PIL; contract in metrics.h. */
#include "metrics.h"

#include <math.h>
#include <string.h>

void metrics_init(metrics_t *m, const metrics_cfg_t *c)
{
    memset(m, 0, sizeof *m);
    m->c = *c;
    m->theta_amp_rad = fabs(c->amplitude_rad) > 0.0 ? fabs(c->amplitude_rad) : 1.0;
    m->bound_rad = 10.0 * m->theta_amp_rad + 1.0;
    m->tol_rad = fmax(METRICS_SETTLE_COUNTS * c->rad_per_count,
                      METRICS_SETTLE_FRAC * m->theta_amp_rad);
    m->bounded = true;
    m->per_left = c->sine_period_ticks;
}

void metrics_finish(const metrics_t *m, metrics_result_t *r)
{
    memset(r, 0, sizeof *r);
    r->max_error_pct = 100.0 * m->max_err_rad / m->theta_amp_rad;
    const uint32_t nf = m->final_n > 0u ? m->final_n : 1u;
    r->final_error_counts = (m->final_acc_rad / (double)nf) / m->c.rad_per_count;
    r->u_max_abs_v = m->u_max_v;
    /* one chatter sample per tick with a full window: ticks 20, 21, ... */
    const uint32_t chat_n = m->k >= METRICS_CHATTER_WIN ? m->k - (METRICS_CHATTER_WIN - 1u) : 0u;
    r->chatter_rms_v = chat_n > 0u ? sqrt(m->chat_acc / (double)chat_n) : 0.0;
    r->max_abs_theta_rad = m->max_abs_theta_rad;
    r->bounded = m->bounded;
    r->nonfinite = m->nonfinite;
    bool settled;
    if (m->c.sine_period_ticks > 0u && m->periods_done >= 2u) {
        const double last = fmax(m->per_last_rad, m->per_cur_rad);
        settled = last <= 1.05 * m->per_prev_rad + m->tol_rad;
    } else if (m->c.sine_period_ticks > 0u) {
        settled = m->final_n > 0u && m->final_max_true_rad < 0.05 * m->theta_amp_rad;
    } else {
        settled = m->final_n > 0u && m->final_max_true_rad <= m->tol_rad;
    }
    r->settled = settled && m->bounded;
}

double metrics_u_req_v(double j_kg_m2, double v_nm_s, double xi_nm, double k_nm_per_v,
                       double gear_ratio, double w_rad_s, double a_rad_s2)
{
    const double sgn = (w_rad_s > 0.0) ? 1.0 : ((w_rad_s < 0.0) ? -1.0 : 0.0);
    return (j_kg_m2 * gear_ratio * a_rad_s2 + v_nm_s * gear_ratio * w_rad_s + xi_nm * sgn) /
           k_nm_per_v;
}

double metrics_chatter_rms_v(const double *u, uint32_t n)
{
    const uint32_t w = METRICS_CHATTER_WIN;
    if (n < w) {
        return 0.0;
    }
    double win = 0.0;
    for (uint32_t i = 0; i < w; ++i) {
        win += u[i];
    }
    double acc = 0.0;
    uint32_t cnt = 0;
    for (uint32_t c = METRICS_CHATTER_HALF; c + METRICS_CHATTER_HALF < n; ++c) {
        if (c > METRICS_CHATTER_HALF) {
            win += u[c + METRICS_CHATTER_HALF] - u[c - METRICS_CHATTER_HALF - 1u];
        }
        const double d = u[c] - win / (double)w;
        acc += d * d;
        cnt++;
    }
    return sqrt(acc / (double)cnt);
}
