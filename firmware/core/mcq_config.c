/* SPDX-License-Identifier: MIT */
/* mcq_config.c - the drive configuration as scaled integers, the form it arrives in over CAN, for
 * the fixed-point control path (mcq_*); contract in mcq_config.h. */
#include "mcq_config.h"

#include <stdbool.h>
#include <stddef.h>

#define MCQ_CFG_DEF(k, f, q, s, d, ...) .q = (d),

void mcq_config_default(mcq_config_t *cfg)
{
    static const mcq_config_t defaults = {MC_CONFIG_TABLE(MCQ_CFG_DEF, MCQ_CFG_DEF)};
    if (cfg != NULL) {
        *cfg = defaults;
    }
}

#define MCQ_CFG_OK_REAL(x, lo, hi) (mc_cfg_in_u32((x), (lo), (hi)) != 0)
#define MCQ_CFG_OK_SREAL(x, lo, hi) (mc_cfg_in_i32((x), (lo), (hi)) != 0)
#define MCQ_CFG_OK_UINT(x, lo, hi) MCQ_CFG_OK_REAL(x, lo, hi)
#define MCQ_CFG_OK_CTRL(x, lo, hi) \
    (mc_cfg_in_u32((uint32_t)(x), (uint32_t)(lo), (uint32_t)(hi)) != 0)
#define MCQ_CFG_OK_TRAJ(x, lo, hi) MCQ_CFG_OK_CTRL(x, lo, hi)
#define MCQ_CFG_OK(k, f, q, s, d, lo, hi, ...) ok = ok && MCQ_CFG_OK_##k(cfg->q, lo, hi);

mc_status_t mcq_config_validate(const mcq_config_t *cfg)
{
    if (cfg == NULL) {
        return MC_ERR_NULL;
    }
    bool ok = true;
    MC_CONFIG_TABLE(MCQ_CFG_OK, MCQ_CFG_OK)
    return ok ? MC_OK : MC_ERR_RANGE;
}
