/* SPDX-License-Identifier: MIT */
/* flash_store.c - the parameter record (mc_store_t, firmware/can/mc_params.h) in two sectors of
 * the STM32F446's main flash, register level (RM0390 "Embedded flash memory interface"), so that a
 * save cut short by a reset never loses the record saved before it; contract in flash_store.h. */
#include "flash_store.h"

#include <stdbool.h>
#include <stddef.h>
#include <string.h>
#include "stm32f446_regs.h"

#define FS_ERASED_WORD 0xFFFFFFFFu

static uint32_t fs_get_u32(const uint8_t *b)
{
    return ((uint32_t)b[0]) | (((uint32_t)b[1]) << 8u) | (((uint32_t)b[2]) << 16u) |
           (((uint32_t)b[3]) << 24u);
}

/* Word i of the record as it is programmed: little-endian, 0xFF past len. */
static uint32_t fs_word(const uint8_t *buf, uint32_t len, uint32_t i)
{
    uint32_t w = 0u;
    for (uint32_t k = 0u; k < 4u; ++k) {
        const uint32_t at = (4u * i) + k;
        const uint32_t byte = (at < len) ? (uint32_t)buf[at] : 0xFFu;
        w |= byte << (8u * k);
    }
    return w;
}

static void fs_lock(const flash_store_hw_t *hw)
{
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, FLASH_CR_LOCK);
}

/* The result of one operation: true if the flash is idle without error. */
static bool fs_ok(flash_store_t *fs, uint32_t sr)
{
    bool ok;
    if (((sr & FLASH_SR_BSY) != 0u) || ((sr & FLASH_SR_ERRORS) != 0u)) {
        fs->last_sr = sr;
        ok = false;
    } else {
        ok = true;
    }
    return ok;
}

static bool fs_unlock(const flash_store_hw_t *hw)
{
    const uint32_t cr_addr = hw->regs + FLASH_CR_OFF;
    if ((hw->rd(hw->hw, cr_addr) & FLASH_CR_LOCK) != 0u) {
        hw->wr(hw->hw, hw->regs + FLASH_KEYR_OFF, FLASH_KEY1);
        hw->wr(hw->hw, hw->regs + FLASH_KEYR_OFF, FLASH_KEY2);
    }
    /* A wrong sequence locks FLASH_CR until the next reset. */
    return (hw->rd(hw->hw, cr_addr) & FLASH_CR_LOCK) == 0u;
}

/* The header of sector k: true if it holds a committed record. */
static bool fs_valid(const flash_store_hw_t *hw, uint32_t k, uint32_t *len, uint32_t *seq)
{
    const uint8_t *m = hw->map[k];
    const uint32_t l = fs_get_u32(&m[0]);
    const uint32_t s = fs_get_u32(&m[4]);
    const uint32_t ns = fs_get_u32(&m[8]);
    *len = l;
    *seq = s;
    return (l != FS_ERASED_WORD) && (l != 0u) &&
           (l <= (hw->sector_bytes - FLASH_STORE_HEADER_BYTES)) && (s == ~ns);
}

/* The sector with the newest record: 0 or 1, or -1 if neither has one. */
static int32_t fs_newest(const flash_store_hw_t *hw, uint32_t *seq)
{
    uint32_t l0;
    uint32_t l1;
    uint32_t s0;
    uint32_t s1;
    const bool v0 = fs_valid(hw, 0u, &l0, &s0);
    const bool v1 = fs_valid(hw, 1u, &l1, &s1);
    int32_t k;
    if (v0 && v1) {
        /* Modular: s1 is newer if it is ahead of s0 by less than half the
         * range, so a sequence number that wrapped is still newer. */
        const uint32_t ahead = s1 - s0;
        k = ((ahead != 0u) && (ahead < 0x80000000u)) ? (int32_t)1 : (int32_t)0;
    } else if (v0) {
        k = 0;
    } else if (v1) {
        k = 1;
    } else {
        k = -1;
    }
    *seq = (k == 1) ? s1 : s0;
    return k;
}

static bool fs_erase(flash_store_t *fs, uint32_t k)
{
    const flash_store_hw_t *hw = &fs->hw;
    const uint32_t cr = FLASH_CR_PSIZE_X32 | FLASH_CR_SER |
                        ((hw->sector[k] << FLASH_CR_SNB_POS) & FLASH_CR_SNB_MASK);
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, cr);
    /* Last chance to run code before the erase stalls every fetch. */
    hw->erase_guard(hw->hw, true);
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, cr | FLASH_CR_STRT);
    const bool ok = fs_ok(fs, hw->wait(hw->hw, FLASH_STORE_ERASE_TIMEOUT_US));
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, FLASH_CR_PSIZE_X32);
    return ok;
}

static bool fs_program(flash_store_t *fs, uint32_t k, uint32_t word_index, uint32_t value)
{
    const flash_store_hw_t *hw = &fs->hw;
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, FLASH_CR_PSIZE_X32 | FLASH_CR_PG);
    hw->wr(hw->hw, hw->sector_addr[k] + (4u * word_index), value);
    const bool ok = fs_ok(fs, hw->wait(hw->hw, FLASH_STORE_PROG_TIMEOUT_US));
    hw->wr(hw->hw, hw->regs + FLASH_CR_OFF, FLASH_CR_PSIZE_X32);
    return ok;
}

static int32_t fs_read(void *ctx, uint8_t *buf, uint32_t len)
{
    const flash_store_t *fs = (const flash_store_t *)ctx;
    const flash_store_hw_t *hw = &fs->hw;
    uint32_t seq;
    const int32_t k = fs_newest(hw, &seq);
    int32_t n;
    if (k < 0) {
        const bool blank0 = fs_get_u32(&hw->map[0][0]) == FS_ERASED_WORD;
        const bool blank1 = fs_get_u32(&hw->map[1][0]) == FS_ERASED_WORD;
        if (blank0 && blank1) {
            n = 0;
        } else {
            /* Neither header is a committed record but one sector is not
             * blank: a damaged record (or foreign bytes), not a read error
             * (the mapped sector always reads). Hand over len bytes, which
             * the record check rejects as corrupt (wrong length, CRC). -1
             * would mean "unreadable", and SAVE would then refuse forever
             * to replace the record. */
            const uint8_t *m = hw->map[blank0 ? 1u : 0u];
            const uint32_t room = hw->sector_bytes - FLASH_STORE_HEADER_BYTES;
            const uint32_t take = (len < room) ? len : room;
            (void)memcpy(buf, &m[FLASH_STORE_HEADER_BYTES], (size_t)take);
            n = (int32_t)take;
        }
    } else {
        const uint8_t *m = hw->map[(uint32_t)k];
        const uint32_t stored = fs_get_u32(&m[0]);
        const uint32_t take = (stored < len) ? stored : len;
        (void)memcpy(buf, &m[FLASH_STORE_HEADER_BYTES], (size_t)take);
        n = (int32_t)take;
    }
    return n;
}

static int32_t fs_write(void *ctx, const uint8_t *buf, uint32_t len)
{
    flash_store_t *fs = (flash_store_t *)ctx;
    const flash_store_hw_t *hw = &fs->hw;
    if ((len == 0u) || (len > (hw->sector_bytes - FLASH_STORE_HEADER_BYTES))) {
        return -1;
    }
    uint32_t seq = 0u;
    const int32_t newest = fs_newest(hw, &seq);
    const uint32_t k = (newest == 0) ? (uint32_t)1u : (uint32_t)0u; /* not the newest's sector */
    seq = (newest < 0) ? 1u : (seq + 1u);
    bool ok = fs_unlock(hw);
    bool guarded = false;
    if (ok) {
        /* Idle first; error flags left by an earlier failure do not count
         * and are cleared (rc_w1: writing 1 clears). */
        const uint32_t sr = hw->wait(hw->hw, FLASH_STORE_IDLE_TIMEOUT_US);
        ok = fs_ok(fs, sr & ~FLASH_SR_ERRORS);
    }
    if (ok) {
        hw->wr(hw->hw, hw->regs + FLASH_SR_OFF, FLASH_SR_ERRORS | FLASH_SR_EOP);
        guarded = true;
        ok = fs_erase(fs, k);
    }
    if (ok) {
        ok = fs_program(fs, k, 1u, seq);
    }
    if (ok) {
        ok = fs_program(fs, k, 2u, ~seq);
    }
    const uint32_t words = (len + 3u) / 4u;
    for (uint32_t i = 0u; ok && (i < words); ++i) {
        ok = fs_program(fs, k, 3u + i, fs_word(buf, len, i));
    }
    if (ok) {
        ok = fs_program(fs, k, 0u, len); /* commit */
    }
    /* The wide window lasts until the record is committed (programming
     * needs no more than the tick's window, but restoring it waits for
     * PVU/RVU: better after the record than between erase and record). */
    if (guarded) {
        hw->erase_guard(hw->hw, false);
    }
    fs_lock(hw);
    hw->flush(hw->hw);
    if (ok) {
        const uint8_t *m = hw->map[k];
        ok = (fs_get_u32(&m[0]) == len) && (fs_get_u32(&m[4]) == seq) &&
             (memcmp(&m[FLASH_STORE_HEADER_BYTES], buf, (size_t)len) == 0);
    }
    return ok ? 0 : -1;
}

void flash_store_init(flash_store_t *fs, hal_store_t *st, const flash_store_hw_t *hw)
{
    fs->hw = *hw;
    fs->last_sr = 0u;
    st->read = fs_read;
    st->write = fs_write;
    st->ctx = fs;
}
