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
#include "mc_config.h"

#define MC_PARAMS_MAGIC 0x5250434Du
#define MC_PARAMS_VERSION 1u
#define MC_PARAMS_RECORD_BYTES ((8u + (4u * (uint32_t)MC_CAN_P_COUNT)) + 4u)

typedef struct {
    float v[MC_CAN_P_COUNT];    /* indexed by mc_can_param_t */
} mc_params_t;

typedef struct {
    /* Read up to len bytes of the stored record into buf; returns the
     * number read (0 = nothing stored) or -1 on an I/O error. */
    int32_t (*read)(void *ctx, uint8_t *buf, uint32_t len);
    /* Replace the stored record; 0 on success, -1 on failure. */
    int32_t (*write)(void *ctx, const uint8_t *buf, uint32_t len);
    void *ctx;
} mc_store_t;

uint32_t mc_crc32(const uint8_t *buf, uint32_t len);

/* Defaults: the control values of mc_config_default, telemetry off, node
 * MC_CAN_NODE_DEFAULT, command timeout 500 ms, position limit 100 rad. */
void mc_params_default(mc_params_t *p);

/* MC_CAN_ERR_NONE if value may be given to parameter id: known id, finite,
 * within [min, max], whole where the parameter is an integer. */
mc_can_err_t mc_params_check(uint32_t id, float value);

/* Copy the control parameters into cfg (other cfg fields unchanged). */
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
