/* SPDX-License-Identifier: MIT */
/* mc_config.c - the one configuration record of the drive; contract in mc_config.h. */
#include "mc_config.h"

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include "mcq_config.h"

const char *mc_status_name(mc_status_t st)
{
    switch (st) {
    case MC_OK:
        return "ok";
    case MC_ERR_NULL:
        return "null pointer";
    case MC_ERR_RANGE:
        return "out of range";
    case MC_ERR_NONFINITE:
        return "not finite";
    case MC_ERR_STATE:
        return "wrong state";
    default:
        return "unknown status";
    }
}

/* The float value of a schema number: fixed value / scale, folded at
 * compile time (both exact in float here, so correctly rounded). */
#define MC_CFG_FV_REAL(v, s) ((float)(v) / (float)(s))
#define MC_CFG_FV_SREAL(v, s) ((float)(v) / (float)(s))
#define MC_CFG_FV_UINT(v, s) (v)
#define MC_CFG_FV_CTRL(v, s) (v)
#define MC_CFG_FV_TRAJ(v, s) (v)

#define MC_CFG_DEF(k, f, q, s, d, lo, hi, live, unit, doc) .f = MC_CFG_FV_##k(d, s),
#define MC_CFG_DEF_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MC_CFG_DEF(k, f, q, s, d, lo, hi, live, unit, doc)

void mc_config_default(mc_config_t *cfg)
{
    static const mc_config_t defaults = {MC_CONFIG_TABLE(MC_CFG_DEF, MC_CFG_DEF_C)};
    if (cfg != NULL) {
        *cfg = defaults;
    }
}

static bool in_f(float x, float lo, float hi)
{
    return (x >= lo) && (x <= hi);
}

/* Finite check of a real field (0: fine), and its range check. */
#define MC_CFG_NF_REAL(x) (isfinite(x) ? 0u : 1u)
#define MC_CFG_NF_SREAL(x) (isfinite(x) ? 0u : 1u)
#define MC_CFG_NF_UINT(x) 0u
#define MC_CFG_NF_CTRL(x) 0u
#define MC_CFG_NF_TRAJ(x) 0u
#define MC_CFG_OK_REAL(x, s, lo, hi) in_f((x), MC_CFG_FV_REAL(lo, s), MC_CFG_FV_REAL(hi, s))
#define MC_CFG_OK_SREAL(x, s, lo, hi) in_f((x), MC_CFG_FV_SREAL(lo, s), MC_CFG_FV_SREAL(hi, s))
#define MC_CFG_OK_UINT(x, s, lo, hi) (mc_cfg_in_u32((x), (lo), (hi)) != 0)
#define MC_CFG_OK_CTRL(x, s, lo, hi) \
    (mc_cfg_in_u32((uint32_t)(x), (uint32_t)(lo), (uint32_t)(hi)) != 0)
#define MC_CFG_OK_TRAJ(x, s, lo, hi) MC_CFG_OK_CTRL(x, s, lo, hi)

#define MC_CFG_NF(k, f, q, s, d, lo, hi, live, unit, doc) nonfinite += MC_CFG_NF_##k(cfg->f);
#define MC_CFG_NF_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MC_CFG_NF(k, f, q, s, d, lo, hi, live, unit, doc)
#define MC_CFG_OK(k, f, q, s, d, lo, hi, live, unit, doc) \
    ok = ok && MC_CFG_OK_##k(cfg->f, s, lo, hi);
#define MC_CFG_OK_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MC_CFG_OK(k, f, q, s, d, lo, hi, live, unit, doc)

mc_status_t mc_config_validate(const mc_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    uint32_t nonfinite = 0u;
    MC_CONFIG_TABLE(MC_CFG_NF, MC_CFG_NF_C)
    if (nonfinite != 0u) {
        return MC_ERR_NONFINITE;
    }
    bool ok = true;
    MC_CONFIG_TABLE(MC_CFG_OK, MC_CFG_OK_C)
    return ok ? MC_OK : MC_ERR_RANGE;
}

/* round(x * scale) within [lo, hi]; x is in range (validated), so only
 * a float limit (the float nearest the decimal one, e.g. 0.1f) can round
 * one unit past it: that is the limit. */
static int64_t fx_round(float x, uint32_t scale, int64_t lo, int64_t hi)
{
    int64_t v = llround((double)x * (double)scale);
    if (v < lo) {
        v = lo;
    } else if (v > hi) {
        v = hi;
    } else {
        /* inside */
    }
    return v;
}

#define MC_CFG_FX_REAL(x, s, lo, hi) (uint32_t)fx_round((x), (s), (int64_t)(lo), (int64_t)(hi))
#define MC_CFG_FX_SREAL(x, s, lo, hi) (int32_t)fx_round((x), (s), (int64_t)(lo), (int64_t)(hi))
#define MC_CFG_FX_UINT(x, s, lo, hi) (x)
#define MC_CFG_FX_CTRL(x, s, lo, hi) (x)
#define MC_CFG_FX_TRAJ(x, s, lo, hi) (x)
#define MC_CFG_TOQ(k, f, q, s, d, lo, hi, live, unit, doc) \
    out->q = MC_CFG_FX_##k(in->f, s, lo, hi);
#define MC_CFG_TOQ_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MC_CFG_TOQ(k, f, q, s, d, lo, hi, live, unit, doc)

mc_status_t mc_config_to_fixed(const mc_config_t *f, struct mcq_config_s *q)
{
    if ((f == NULL) || (q == NULL)) {
        return MC_ERR_NULL;
    }
    const mc_status_t st = mc_config_validate(f);
    if (st != MC_OK) {
        return st;
    }
    const mc_config_t *in = f;
    mcq_config_t *out = q;
    MC_CONFIG_TABLE(MC_CFG_TOQ, MC_CFG_TOQ_C)
    return mcq_config_validate(out);
}
