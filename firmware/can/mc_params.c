/* SPDX-License-Identifier: MIT */
/* mc_params.c - the drive's CAN-settable parameters and their persistent, versioned, CRC-checked
 * record; contract in mc_params.h. */
#include "mc_params.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>
#include "mc_assert.h"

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

/* The schema's CAN rows (mc_config_schema.h), indexed by CAN id. */
#define MC_PV(v, s) ((float)(v) / (float)(s))
#define MC_PK_INT_REAL false
#define MC_PK_INT_SREAL false
#define MC_PK_INT_UINT true
#define MC_PARAM_INFO(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    [id] = {name, unit, doc, MC_PV(lo, s), MC_PV(hi, s), (live) != 0, MC_PK_INT_##k, \
            MC_CAN_PK_##k, (s), (int64_t)(lo), (int64_t)(hi), (int64_t)(d)},

const mc_can_param_info_t *mc_can_param_info(uint32_t id)
{
    static const mc_can_param_info_t param_info[MC_CAN_P_COUNT] = {
        MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_PARAM_INFO)};
    return (id < (uint32_t)MC_CAN_P_COUNT) ? &param_info[id] : NULL;
}

#define MC_PARAM_DEF(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) [id] = MC_PV(d, s),

void mc_params_default(mc_params_t *p)
{
    /* Folded at compile time: no float arithmetic at run time (the
     * Cortex-M0 image has none). */
    static const mc_params_t defaults = {{MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_PARAM_DEF)}};
    *p = defaults;
}

/* round(|value| * scale) from the IEEE-754 bits, and whether value * scale
 * has a fraction; false if it is beyond 2^40 (out of every range here). */
static bool scaled_magnitude(uint32_t bits, uint32_t scale, uint64_t *mag, bool *frac)
{
    const uint32_t exp = (bits >> 23) & 0xFFu;
    const uint32_t man = bits & 0x7FFFFFu;
    /* value = m 2^(e - 150), m < 2^24 */
    const uint64_t m = (exp == 0u) ? (uint64_t)man : ((uint64_t)man | 0x800000u);
    const int32_t e = (exp == 0u) ? -149 : ((int32_t)exp - 150);
    const uint64_t ms = m * (uint64_t)scale; /* < 2^24 2^30 */
    *frac = false;
    if (ms == 0u) {
        *mag = 0u;
        return true;
    }
    if (e >= 0) {
        if (e > 16) {
            return false;
        }
        *mag = ms << (uint32_t)e;
        return *mag < (1ULL << 40);
    }
    const uint32_t sh = (uint32_t)(-e);
    if (sh >= 63u) {
        *frac = true;
        *mag = 0u;
        return true;
    }
    const uint64_t rem = ms & ((1ULL << sh) - 1u);
    *frac = rem != 0u;
    const uint32_t sh1 = sh - 1u;
    const uint64_t half = (rem >> sh1) & 1ULL; /* half away from zero */
    *mag = (ms >> sh) + half;
    return *mag < (1ULL << 40);
}

mc_can_err_t mc_params_check_fixed(uint32_t id, float value, int64_t *fixed)
{
    const mc_can_param_info_t *info = mc_can_param_info(id);
    if (info == NULL) {
        return MC_CAN_ERR_UNKNOWN_PARAM;
    }
    uint32_t bits;
    /* MISRA-DEV-12: IEEE-754 bit pattern of a float (rule 21.15). */
    // cppcheck-suppress misra-c2012-21.15
    (void)memcpy(&bits, &value, sizeof bits);
    if (((bits >> 23) & 0xFFu) == 0xFFu) {
        return MC_CAN_ERR_NONFINITE;
    }
    uint64_t mag;
    bool frac;
    if (!scaled_magnitude(bits, info->scale, &mag, &frac)) {
        return MC_CAN_ERR_RANGE;
    }
    const int64_t q = ((bits >> 31) != 0u) ? -(int64_t)mag : (int64_t)mag;
    if ((q < info->qmin) || (q > info->qmax) || (info->integer && frac)) {
        return MC_CAN_ERR_RANGE;
    }
    if (fixed != NULL) {
        *fixed = q;
    }
    return MC_CAN_ERR_NONE;
}

mc_can_err_t mc_params_check(uint32_t id, float value)
{
    return mc_params_check_fixed(id, value, NULL);
}

/* The fixed value of a checked parameter (a failed check is a broken
 * contract: the caller keeps only checked values). */
static int64_t fixed_of(const mc_params_t *p, uint32_t id)
{
    int64_t q = 0;
    const mc_can_err_t e = mc_params_check_fixed(id, p->v[id], &q);
    MC_ASSERT(e == MC_CAN_ERR_NONE);
    return q;
}

#define MC_PQ_REAL(x) (uint32_t)(x)
#define MC_PQ_SREAL(x) (int32_t)(x)
#define MC_PQ_UINT(x) (uint32_t)(x)
#define MC_PARAM_TOQ(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    cfg->q = MC_PQ_##k(fixed_of(p, (id)));

void mc_params_to_fixed(const mc_params_t *p, mcq_config_t *cfg)
{
    MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_PARAM_TOQ)
}

/* Through int32_t: every schema value fits (|fixed| <= 2e9 < 2^31), and an
 * int32 converts in one VFP instruction where an int64 links soft-float helpers. */
#define MC_PF_REAL(x, s) ((float)(int32_t)(x) / (float)(s))
#define MC_PF_SREAL(x, s) ((float)(int32_t)(x) / (float)(s))
#define MC_PF_UINT(x, s) (uint32_t)(x)
#define MC_PARAM_TOF(k, f, q, s, d, lo, hi, live, unit, doc, id, sym, name) \
    cfg->f = MC_PF_##k(fixed_of(p, (id)), s);

void mc_params_to_config(const mc_params_t *p, mc_config_t *cfg)
{
    MC_CONFIG_TABLE(MC_CFG_NO_ROW, MC_PARAM_TOF)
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
