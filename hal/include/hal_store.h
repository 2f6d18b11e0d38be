/* SPDX-License-Identifier: MIT */
/*
 * hal_store.h - the persistent parameter store an MCU port provides to the
 * firmware's main() (firmware/app/mc_main.c). The port only keeps the
 * bytes of one record (stm32f4: one flash sector, hal/stm32f4/flash_store.h;
 * the host: a file, host_sim/can/store_file.c); the record format is the
 * firmware's (firmware/can/mc_params.h).
 */
#ifndef HAL_STORE_H
#define HAL_STORE_H

#include <stdint.h>

typedef struct {
    /* Read up to len bytes of the stored record into buf; returns the
     * number read (0 = nothing stored) or -1 on an I/O error. */
    int32_t (*read)(void *ctx, uint8_t *buf, uint32_t len);
    /* Replace the stored record; 0 on success, -1 on failure. */
    int32_t (*write)(void *ctx, const uint8_t *buf, uint32_t len);
    void *ctx;
} hal_store_t;

/* The port's store; never NULL (a port without storage returns one whose
 * read finds nothing and whose write fails). Its write may block for a
 * long time (flash erase): call it from the main loop only, never from
 * the tick. */
const hal_store_t *hal_param_store(void);

#endif /* HAL_STORE_H */
