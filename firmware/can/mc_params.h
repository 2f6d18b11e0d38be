/* SPDX-License-Identifier: MIT */
/*
 * mc_params.h - the drive's CAN-settable parameters and their persistent,
 * versioned, CRC-checked record.
 *
 * Record layout (little-endian), MC_PARAMS_RECORD_BYTES long:
 *     u32 magic 'MCPR' (0x5250434D) | u16 version | u16 count
 *     | count x f32 value (mc_can_param_t order) | u32 CRC-32 of all before
 * CRC-32 is the IEEE 802.3 / zlib polynomial, reflected (0xEDB88320),
 * init 0xFFFFFFFF, final xor 0xFFFFFFFF: "123456789" -> 0xCBF43926.
 *
 * Storage goes through mc_store_t: a flash sector on the MCU (a port
 * supplies read/write), a file on the host (host_sim/can/store_file.c).
 */
#ifndef MC_PARAMS_H
#define MC_PARAMS_H

#include <stdint.h>
#include "mc_can.h"
#include "hal_store.h"
#include "mc_config.h"
#include "mcq_config.h"

#define MC_PARAMS_MAGIC 0x5250434Du
#define MC_PARAMS_VERSION 2u /* 2: v and xi added (ids 10, 11) */
#define MC_PARAMS_RECORD_BYTES ((8u + (4u * (uint32_t)MC_CAN_P_COUNT)) + 4u)

typedef struct {
    float v[MC_CAN_P_COUNT];    /* indexed by mc_can_param_t */
} mc_params_t;

/* The store is the HAL's (hal_store.h): a port keeps the bytes. */
typedef hal_store_t mc_store_t;

uint32_t mc_crc32(const uint8_t *buf, uint32_t len);

/* The schema defaults of the CAN parameters (mc_config_schema.h). */
void mc_params_default(mc_params_t *p);

/* MC_CAN_ERR_NONE if value may be given to parameter id: known id, finite,
 * within [min, max] once rounded to the fixed unit, whole where the
 * parameter is an integer. Integer only (the Cortex-M0 image runs it):
 * value is taken apart as its IEEE-754 bits. On success *fixed (may be
 * NULL) holds the value in the fixed unit. */
mc_can_err_t mc_params_check_fixed(uint32_t id, float value, int64_t *fixed);
mc_can_err_t mc_params_check(uint32_t id, float value);

/* Copy the CAN parameters, each rounded to its fixed unit (as checked),
 * into q; other fields unchanged. Integer only. Values must pass
 * mc_params_check. */
void mc_params_to_fixed(const mc_params_t *p, mcq_config_t *q);
/* The same into the float record: fixed value / scale, so both
 * arithmetics run the same parameter value. */
void mc_params_to_config(const mc_params_t *p, mc_config_t *cfg);

/* Serialise p into buf (MC_PARAMS_RECORD_BYTES). */
void mc_params_pack(const mc_params_t *p, uint8_t buf[MC_PARAMS_RECORD_BYTES]);

/* Parse a record of len bytes. On success fills p and returns
 * MC_CAN_PSRC_STORED; otherwise leaves p untouched and returns why
 * (EMPTY for len 0, OLD for a foreign version, CORRUPT for the rest,
 * including any value that fails mc_params_check). */
mc_can_psrc_t mc_params_unpack(const uint8_t *buf, uint32_t len, mc_params_t *p);

/* Load from storage, falling back to defaults; returns the source
 * (UNREADABLE when the store's read failed). */
mc_can_psrc_t mc_params_load(const mc_store_t *st, mc_params_t *p);
/* 0 on success, -1 if there is no storage or the write failed. */
int32_t mc_params_save(const mc_store_t *st, const mc_params_t *p);

#endif /* MC_PARAMS_H */
