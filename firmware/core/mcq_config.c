/* SPDX-License-Identifier: MIT */
/* mcq_config.c - the drive configuration as scaled integers, the form it arrives in over CAN, for
 * the fixed-point control path (mcq_*); contract in mcq_config.h. */
#include "mcq_config.h"

#include <stdbool.h>
#include <stddef.h>

#define MCQ_CFG_DEF(k, f, q, s, d, lo, hi, live, unit, doc) .q = (d),
#define MCQ_CFG_DEF_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MCQ_CFG_DEF(k, f, q, s, d, lo, hi, live, unit, doc)

void mcq_config_default(mcq_config_t *cfg)
{
    static const mcq_config_t defaults = {MC_CONFIG_TABLE(MCQ_CFG_DEF, MCQ_CFG_DEF_C)};
    if (cfg != NULL) {
        *cfg = defaults;
    }
}

static bool in_i32(int32_t x, int32_t lo, int32_t hi)
{
    return (x >= lo) && (x <= hi);
}

#define MCQ_CFG_OK_REAL(x, lo, hi) (mc_cfg_in_u32((x), (lo), (hi)) != 0)
#define MCQ_CFG_OK_SREAL(x, lo, hi) in_i32((x), (lo), (hi))
#define MCQ_CFG_OK_UINT(x, lo, hi) MCQ_CFG_OK_REAL(x, lo, hi)
#define MCQ_CFG_OK_CTRL(x, lo, hi) \
    (mc_cfg_in_u32((uint32_t)(x), (uint32_t)(lo), (uint32_t)(hi)) != 0)
#define MCQ_CFG_OK_TRAJ(x, lo, hi) MCQ_CFG_OK_CTRL(x, lo, hi)
#define MCQ_CFG_OK(k, f, q, s, d, lo, hi, live, unit, doc) ok = ok && MCQ_CFG_OK_##k(cfg->q, lo, hi);
#define MCQ_CFG_OK_C(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    MCQ_CFG_OK(k, f, q, s, d, lo, hi, live, unit, doc)

mc_status_t mcq_config_validate(const mcq_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    bool ok = true;
    MC_CONFIG_TABLE(MCQ_CFG_OK, MCQ_CFG_OK_C)
    return ok ? MC_OK : MC_ERR_RANGE;
}
