#include "mc_params.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

uint32_t mc_crc32(const uint8_t *buf, uint32_t len)
{
    /* Bitwise: 52-byte records do not justify a 1 KiB table in flash. */
    uint32_t crc = 0xFFFFFFFFu;
    for (uint32_t i = 0; i < len; ++i) {
        crc ^= buf[i];
        for (uint32_t b = 0; b < 8u; ++b) {
            const uint32_t mask = 0u - (crc & 1u);
            crc = (crc >> 1) ^ (0xEDB88320u & mask);
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

void mc_params_default(mc_params_t *p)
{
    mc_config_t cfg;
    mc_config_default(&cfg);
    p->v[MC_CAN_P_J_A] = cfg.design_j_kg_m2;
    p->v[MC_CAN_P_LAMBDA] = cfg.lambda_rad_s;
    p->v[MC_CAN_P_RHO] = cfg.rho_v;
    p->v[MC_CAN_P_GAMMA] = cfg.gamma_rad_s;
    p->v[MC_CAN_P_U_LIMIT] = cfg.u_limit_v;
    p->v[MC_CAN_P_VEL_TAU] = cfg.vel_tau_s;
    p->v[MC_CAN_P_TEL_RATE] = 0.0f;
    p->v[MC_CAN_P_NODE_ID] = (float)MC_CAN_NODE_DEFAULT;
    p->v[MC_CAN_P_CMD_TIMEOUT] = 500.0f;
    p->v[MC_CAN_P_POS_LIMIT] = 100.0f;
}

mc_can_err_t mc_params_check(uint32_t id, float value)
{
    const mc_can_param_info_t *info = mc_can_param_info(id);
    if (info == NULL) {
        return MC_CAN_ERR_UNKNOWN_PARAM;
    }
    if (!isfinite(value)) {
        return MC_CAN_ERR_NONFINITE;
    }
    if ((value < info->min) || (value > info->max)) {
        return MC_CAN_ERR_RANGE;
    }
    if (info->integer && fabsf(value - floorf(value)) > 0.0f) {
        return MC_CAN_ERR_RANGE;
    }
    return MC_CAN_ERR_NONE;
}

void mc_params_to_config(const mc_params_t *p, mc_config_t *cfg)
{
    cfg->design_j_kg_m2 = p->v[MC_CAN_P_J_A];
    cfg->lambda_rad_s = p->v[MC_CAN_P_LAMBDA];
    cfg->rho_v = p->v[MC_CAN_P_RHO];
    cfg->gamma_rad_s = p->v[MC_CAN_P_GAMMA];
    cfg->u_limit_v = p->v[MC_CAN_P_U_LIMIT];
    cfg->vel_tau_s = p->v[MC_CAN_P_VEL_TAU];
}

static void put_u32(uint8_t *b, uint32_t v)
{
    b[0] = (uint8_t)(v & 0xFFu);
    b[1] = (uint8_t)((v >> 8) & 0xFFu);
    b[2] = (uint8_t)((v >> 16) & 0xFFu);
    b[3] = (uint8_t)(v >> 24);
}

static uint32_t get_u32(const uint8_t *b)
{
    return (uint32_t)b[0] | ((uint32_t)b[1] << 8) | ((uint32_t)b[2] << 16) |
           ((uint32_t)b[3] << 24);
}

void mc_params_pack(const mc_params_t *p, uint8_t buf[MC_PARAMS_RECORD_BYTES])
{
    put_u32(&buf[0], MC_PARAMS_MAGIC);
    put_u32(&buf[4], MC_PARAMS_VERSION | ((uint32_t)MC_CAN_P_COUNT << 16));
    for (uint32_t i = 0; i < (uint32_t)MC_CAN_P_COUNT; ++i) {
        uint32_t u;
        /* MISRA-DEV-12: IEEE-754 bit pattern of a float (rule 21.15). */
        // cppcheck-suppress misra-c2012-21.15
        (void)memcpy(&u, &p->v[i], sizeof u);
        put_u32(&buf[8u + (4u * i)], u);
    }
    const uint32_t n = MC_PARAMS_RECORD_BYTES - 4u;
    put_u32(&buf[n], mc_crc32(buf, n));
}

mc_can_psrc_t mc_params_unpack(const uint8_t *buf, uint32_t len, mc_params_t *p)
{
    if (len == 0u) {
        return MC_CAN_PSRC_EMPTY;
    }
    if ((len < 12u) || (get_u32(&buf[0]) != MC_PARAMS_MAGIC)) {
        return MC_CAN_PSRC_CORRUPT;
    }
    /* Every version ends with the CRC-32 of the bytes before it: check it
     * before the version, so a torn record (a save cut by a reset) reads
     * as corrupt, not as a record of another version. */
    if (mc_crc32(buf, len - 4u) != get_u32(&buf[len - 4u])) {
        return MC_CAN_PSRC_CORRUPT;
    }
    const uint32_t w = get_u32(&buf[4]);
    if ((w & 0xFFFFu) != MC_PARAMS_VERSION) {
        return MC_CAN_PSRC_OLD;
    }
    if (((w >> 16) != (uint32_t)MC_CAN_P_COUNT) || (len != MC_PARAMS_RECORD_BYTES)) {
        return MC_CAN_PSRC_CORRUPT;
    }
    const uint32_t n = MC_PARAMS_RECORD_BYTES - 4u;
    if (mc_crc32(buf, n) != get_u32(&buf[n])) {
        return MC_CAN_PSRC_CORRUPT;
    }
    mc_params_t tmp;
    for (uint32_t i = 0; i < (uint32_t)MC_CAN_P_COUNT; ++i) {
        const uint32_t u = get_u32(&buf[8u + (4u * i)]);
        /* MISRA-DEV-12: IEEE-754 bit pattern of a float (rule 21.15). */
        // cppcheck-suppress misra-c2012-21.15
        (void)memcpy(&tmp.v[i], &u, sizeof u);
        if (mc_params_check(i, tmp.v[i]) != MC_CAN_ERR_NONE) {
            return MC_CAN_PSRC_CORRUPT;
        }
    }
    *p = tmp;
    return MC_CAN_PSRC_STORED;
}

mc_can_psrc_t mc_params_load(const mc_store_t *st, mc_params_t *p)
{
    mc_params_default(p);
    if ((st == NULL) || (st->read == NULL)) {
        return MC_CAN_PSRC_EMPTY;
    }
    /* One spare byte so an over-long record is seen as corrupt. */
    uint8_t buf[MC_PARAMS_RECORD_BYTES + 1u];
    const int32_t n = st->read(st->ctx, buf, (uint32_t)sizeof buf);
    if (n < 0) {
        return MC_CAN_PSRC_UNREADABLE; /* a record may be there: never overwrite it unasked */
    }
    return mc_params_unpack(buf, (uint32_t)n, p);
}

int32_t mc_params_save(const mc_store_t *st, const mc_params_t *p)
{
    if ((st == NULL) || (st->write == NULL)) {
        return -1;
    }
    uint8_t buf[MC_PARAMS_RECORD_BYTES];
    mc_params_pack(p, buf);
    return (st->write(st->ctx, buf, MC_PARAMS_RECORD_BYTES) == 0) ? 0 : -1;
}
