/* SPDX-License-Identifier: MIT */
/* rsmc_ref.c - the robust controller (firmware/core/mc_rsmc.c) evaluated in double precision with
 * the same order of operations: the reference both arithmetic paths are measured against (host_sim
 * equiv, tests/fixed); contract in rsmc_ref.h. */
#include "rsmc_ref.h"

#include <math.h>

#include "mc_rsmc.h"

void rsmc_ref_init(rsmc_ref_t *m, const mcq_config_t *q)
{
    const double ja = q->design_j_nkgm2 * 1e-9;
    const double wo_cfg = q->rob_wo_mrad_s * 1e-3;
    const double wo = fmin(wo_cfg * mc_rsmc_wo_scale_milli(q->enc_counts_per_rev) / 1000.0, 500.0);
    const double wr = 0.6 * wo_cfg;
    const double k = q->k_unm_per_v * 1e-6;
    const double n = q->gear_ratio_milli * 1e-3;
    *m = (rsmc_ref_t){0};
    m->lambda = q->rob_lambda_mrad_s * 1e-3;
    m->kk = q->rob_k_mrad_s * 1e-3;
    m->l1 = 3.0 * wo;
    m->l2 = 3.0 * wo * wo;
    m->l3 = wo * wo * wo;
    m->l1r = 3.0 * wr;
    m->l2r = 3.0 * wr * wr;
    m->l3r = wr * wr * wr;
    m->ma = ja * n / k;
    m->ca = q->v_nnms * 1e-9 * n / k;
    m->fa = q->xi_unm * 1e-6 / k;
    m->rate = q->rob_adapt_rate_milli_1_s * 1e-3;
    m->u0 = q->rob_adapt_u0_mv * 1e-3;
    m->gmax = q->rob_adapt_max_milli_1_s * 1e-3;
    m->jr = q->rob_j0_ratio_ppm * 1e-6;
    m->cr = 1.0;
    m->fr = 1.0;
    m->eps = fmax(q->rob_fric_eps_urad_s * 1e-6, 1.5 * m->lambda * 2.0 * 3.14159265358979 /
                                                       q->enc_counts_per_rev);
    m->eps_rest = m->eps * mc_rsmc_eps_rest_milli(q->enc_counts_per_rev) / 1000.0;
    m->jref = q->rob_j_ref_nkgm2 * 1e-9 / ja;
    m->tpj = q->rob_tau_per_j_us * 1e-6;
    m->tmax = q->rob_tau_max_us * 1e-6;
    m->ulim = q->u_limit_mv * 1e-3;
    m->count = 2.0 * 3.14159265358979 / q->enc_counts_per_rev;
    m->mm = q->rob_j_ref_nkgm2 * 1e-9 * n / k;
    m->djlo = q->rob_gear_k_mnm_rad > 0u ? 0.0 : 2.0; /* compliant gear: damp from any payload */
    m->ffg = q->rob_gear_k_mnm_rad > 0u ? n * k / (q->rob_gear_k_mnm_rad * 1e-3) : 0.0;
    m->fflo = fmax(0.7 * (m->jr / m->jref), 2.0);
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static double adapt(double x, double gt, double r, double q, double base, double lim, double lo,
                    double hi)
{
    return clampd(x * (1.0 - clampd(gt * r * q / (base + q * q), -lim, lim)), lo, hi);
}

double rsmc_ref_step(rsmc_ref_t *m, double theta, double th_ref, double w_ref, double a_ref)
{
    const double t = 1e-3;
    if (!m->primed) {
        m->res = 0.0;
        m->prev = theta;
        m->primed = 1;
    }
    const double mh = m->ma * m->jr, ch = m->ca * m->cr, fh = m->fa * m->fr;
    const int rest = fabs(w_ref) <= m->count && fabs(a_ref) <= m->count;
    m->rest_ticks = rest ? (m->rest_ticks < 100u ? m->rest_ticks + 1u : m->rest_ticks) : 0u;
    const int slow = m->rest_ticks >= 100u; /* settled rest: slower observer */
    double res = m->res - (theta - m->prev);
    const double ez = -res;
    res += t * (slow ? m->l1r : m->l1) * ez;
    m->om += t * (slow ? m->l2r : m->l2) * ez;
    m->d += t * (slow ? m->l3r : m->l3) * ez;
    if (m->ffg > 0.0) { /* compliant-gear feed-forward, as mc_rsmc.c's mc_rsmc_ff */
        if (rest) {
            m->fflo = fmax(0.7 * (m->jr / m->jref), 2.0);
        }
        const double ml = fmax(0.7 * m->djpk - m->fflo, 0.0) * m->mm;
        const double lead = (rest || !(a_ref * w_ref < 0.0)) ? 0.0 : m->ffg * ml * a_ref;
        m->ffpos += 0.1 * (clampd(lead, -0.1, 0.1) - m->ffpos);
    }
    const double e_raw = (theta - (th_ref + m->dpos + m->ffpos)) + res; /* moved by damping, lead */
    const int inside = fabs(e_raw) <= m->count;
    const double e = (rest && inside) ? 0.0 : e_raw; /* at rest within a count: hold */
    const double de = m->om - (w_ref + m->dvel);
    const double s = de + m->lambda * e;
    const double a_cmd = a_ref - m->lambda * de - m->kk * s;
    const double w = (w_ref + m->dvel) - m->lambda * e;
    const double sig = w / (fabs(w) + (rest ? m->eps_rest : m->eps));
    if (rest) { /* standstill integral, as mc_rsmc.c */
        if (e_raw * m->hold > 0.0) {
            m->hold = 0.0;
        }
        if (!inside) {
            const double st = 0.005 * fh * clampd(fabs(e_raw) / m->count - 1.0, 0.0, 1.0);
            m->hold = clampd(m->hold - (e_raw > 0.0 ? st : -st), -1.5 * fh, 1.5 * fh);
        } else {
            m->hold *= 0.99;
        }
    } else {
        m->hold = 0.0;
    }
    const double u_raw = mh * (a_cmd - m->d) + ch * m->om + fh * sig + m->hold;
    const double tau = clampd(m->tpj * (m->jr / m->jref - 1.0), 0.0, m->tmax);
    m->uf = clampd(m->uf + (t / (t + tau)) * (u_raw - m->uf), -m->ulim, m->ulim);
    const double u = m->uf, big = 0.15 * m->ulim;
    const double u_net = u - m->hold - ch * m->om - fh * sig; /* as mc_rsmc.c */
    m->unf += 0.05 * (u_net - m->unf);
    if ((u > big && m->up < -big) || (u < -big && m->up > big)) {
        m->score += 1.0;
    }
    m->score *= 0.98;
    if (m->score > 1.5) {
        m->jr = clampd(0.5 * m->jr, 0.02, 50.0);
        m->score = 0.0;
        m->trips++;
    }
    if (fabs(u) > big) {
        m->up = u;
    }
    if (m->om * w_ref > 0.0 && fabs(m->om) > 0.02) {
        const double r = mh * m->d, gt = m->rate * t, u02 = m->u0 * m->u0, lim = m->gmax * t;
        const double q1 = mh * m->af, q2 = ch * w_ref, q3 = w_ref > 0.0 ? fh : -fh;
        if (m->phase == 0) { /* the plant's inertial voltage beyond 3 |q1| + f^/32, as mc_rsmc.c */
            const double q1p = m->unf, q1x = fabs(q1p) - 2.0 * fabs(q1) - 0.03125 * fh;
            const double qj = (m->jr < m->jref && q1 * q3 > 0.0 && q1p * q1 > 0.0 && q1x > fabs(q1)) ? copysign(q1x, q1) : q1;
            m->jr = adapt(m->jr, 3.0 * gt, r, qj, u02 + 0.1 * (q2 * q2 + q3 * q3), 3.0 * lim,
                          0.02, 50.0);
        } else if (m->phase == 1) {
            m->cr = adapt(m->cr, 0.9 * gt, r, q2, u02 + q1 * q1 + q3 * q3, 3.0 * lim, 0.4, 1.9);
        } else {
            m->fr = adapt(m->fr, 0.9 * gt, r, q3, u02 + q1 * q1 + q2 * q2, 3.0 * lim, 0.4, 1.9);
        }
    }
    m->phase = m->phase >= 2 ? 0 : m->phase + 1;
    const double acc = u_net / mh + m->d;
    { /* load-mode damping, as mc_rsmc.c's mc_rsmc_damp */
        m->dwpk = rest ? 0.0 : fmax(m->dwpk, fabs(w_ref));
        const double jn = m->jr / m->jref;
        m->djpk = rest ? jn : fmax(m->djpk, jn);
        const double ramp = clampd((fmax(jn, 0.7 * m->djpk) - m->djlo) / 2.0, 0.0, 1.0) * fmin(m->dwpk, 1.0);
        const double ml = mh > m->mm ? mh - m->mm : 0.0;
        m->dtau += 0.1 * ((u_net - m->mm * acc - ml * a_ref) - m->dtau);
        m->dvel = -(rest ? 0.0 : 0.1 * ramp) * m->dtau - (rest ? 30.0 : 3.0) * m->dpos;
        const double pos = m->dpos + t * m->dvel;
        if (fabs(pos) > 0.1) {
            m->dvel = 0.0;
        } else {
            m->dpos = pos;
        }
    }
    m->res = res + t * m->om + 0.5 * t * t * acc;
    m->prev = theta;
    m->om += t * acc;
    m->af += 0.05 * (acc - m->af);
    return u;
}
