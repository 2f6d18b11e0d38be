/* SPDX-License-Identifier: MIT */
/*
 * flash_store.h - the parameter record store (hal_store_t, hal/include/hal_store.h)
 * in two sectors of the STM32F446's main flash, register level (RM0390
 * "Embedded flash memory interface"), so that a save cut short by a reset
 * never loses the record saved before it.
 *
 * Sector layout (32-bit words): word 0 = record length in bytes (the
 * commit word, programmed last), word 1 = sequence number s, word 2 = ~s,
 * then the record, the last word padded with 0xFF. A sector holds a record
 * when its length is not 0xFFFFFFFF, fits the sector, and words 1 and 2
 * are complements. Programming only clears bits and a cut erase only sets
 * them, so a torn header never passes the complement check with a changed
 * sequence number.
 *
 * Read: the record of the sector with the newer sequence number (modular
 * comparison); none: "nothing stored" if both length words are erased,
 * else an I/O error (mc_params_load: corrupt), e.g. foreign bytes left by
 * another program.
 *
 * Write: into the other sector (the one not holding the newest record):
 * unlock (FLASH_KEYR key sequence), wait until idle, clear stale error
 * flags, erase_guard(true) (the watchdog outlasts the erase: nothing runs
 * while it erases), erase (SER + SNB, STRT), program s, ~s and the record
 * word by word (PG, x32), then the length word, erase_guard(false), lock
 * again (also on every failure), flush the data cache, then compare the
 * sector with the record. A save cut anywhere leaves the previous record
 * the newest valid one (it loads); the new one counts only once its
 * length word is programmed.
 *
 * The sequencing talks to the hardware only through flash_store_hw_t, so it
 * is tested on the host against a fake flash (tests/flash) and, bound to
 * the register model, in tests/port (a reset at every step of a save).
 *
 * Never call write from the tick: a sector erase takes up to 0.5 s.
 */
#ifndef FLASH_STORE_H
#define FLASH_STORE_H

#include <stdbool.h>
#include <stdint.h>
#include "hal_store.h"

/* STM32F446 data sheet DS10693, flash programming characteristics, x32:
 * word program max 100 us, 16 KiB sector erase max 500 ms. Twice that. */
#define FLASH_STORE_PROG_TIMEOUT_US 200u
#define FLASH_STORE_ERASE_TIMEOUT_US 1000000u
#define FLASH_STORE_IDLE_TIMEOUT_US 1000u
#define FLASH_STORE_HEADER_BYTES 12u

typedef struct {
    /* 32-bit read/write of a FLASH register or (wr only) a flash word
     * being programmed; addr is the bus address. */
    uint32_t (*rd)(void *hw, uint32_t addr);
    void (*wr)(void *hw, uint32_t addr, uint32_t value);
    /* Poll FLASH_SR until BSY clears or timeout_us pass; returns the last
     * FLASH_SR value (BSY still set = timed out). */
    uint32_t (*wait)(void *hw, uint32_t timeout_us);
    /* After a write, before the read-back: drop cached copies of the
     * sector (the ART data cache may still hold the old record). */
    void (*flush)(void *hw);
    /* begin = true: make the watchdog outlast the longest erase (called
     * with the CPU still running, right before STRT); false: back to the
     * normal window (after the record is written, also after a failure). */
    void (*erase_guard)(void *hw, bool begin);
    void *hw;
    uint32_t regs;              /* FLASH interface base (FLASH_R_BASE) */
    uint32_t sector_addr[2];    /* bus addresses of the two sectors */
    const uint8_t *map[2];      /* the sectors as readable memory */
    uint32_t sector_bytes;      /* of each */
    uint32_t sector[2];         /* SNB, 0..7 */
} flash_store_hw_t;

typedef struct {
    flash_store_hw_t hw;
    uint32_t last_sr;       /* FLASH_SR of the last failure (0 = none yet) */
} flash_store_t;

/* Bind fs to hw and fill st with read/write on it (st->ctx = fs). */
void flash_store_init(flash_store_t *fs, hal_store_t *st, const flash_store_hw_t *hw);

#endif /* FLASH_STORE_H */
