/* SPDX-License-Identifier: MIT */
/*
 * flash_store_f446.c - flash_store.c bound to the STM32F446: FLASH at
 * FLASH_R_BASE, sectors 2 and 3 (FLASH_PARAM_*, reserved in stm32f446re.ld).
 *
 * The code runs from flash. While a sector erases every fetch from flash
 * stalls, interrupt vectors and the tick handler included (RM0390, flash:
 * a read of the flash while it is being written or erased stalls the bus
 * until the operation completes; one bank, no read-while-write). So no
 * code at all runs between STRT and the end of the erase, and the tick
 * cannot feed the 10 ms IWDG. Widening the window after STRT (in the wait
 * loop) is too late: the IWDG fires 6.8-18.8 ms into the erase.
 *
 * Hence erase_guard(true), called right before STRT: IWDG prescaler /256
 * and reload F446_IWDG_ERASE_RELOAD, then wait until PVU and RVU clear
 * (RM0390 IWDG: PR and RLR reach the LSI domain only then; a reload before
 * that would restart the count from the old RLR), then reload so the count
 * starts from the wide value. The erase then has 400 * 256 / f_LSI: 2.18 s
 * at the fastest LSI (47 kHz, DS10693), against a 16 KiB sector erase of
 * at most 500 ms (DS10693 flash characteristics, x32). Nothing feeds the
 * watchdog during the erase, so a flash that never finishes still resets
 * the MCU, within 2.2-6.0 s. erase_guard(false) restores /4, reload 80 and
 * reloads. Whether the ART instruction cache would let a cached loop run
 * meanwhile does not matter: nothing depends on it.
 * Word programming stalls too, for at most 100 us per word (DS10693): far
 * inside the tick's window, so it needs no guard, and ticks run between
 * the words. Ticks are not queued while stalled (one late tick runs
 * afterwards); bxCAN keeps 3 received frames in its FIFO. The CAN service
 * saves only while the drive is not running (mc_app_can.c do_save): 0 V,
 * amplifier off.
 */
#include "flash_store.h"

#include <stdbool.h>
#include <stddef.h>

#include "hal_store.h"
#include "stm32f446_regs.h"

#define F446_IWDG_PR_DIV4 0u           /* the tick's window: hal_stm32f4.c */
#define F446_IWDG_RELOAD_TICK 79u      /* 80 counts */
#define F446_IWDG_PR_DIV256 6u
#define F446_IWDG_ERASE_RELOAD 400u    /* 400 * 256 / 47 kHz = 2.18 s (> 2 x 500 ms) */
#define F446_IWDG_SR_BUSY 3u           /* PVU | RVU: an update in progress */
/* PVU/RVU clear within 5 LSI periods (RM0390 IWDG status register), <= 300 us at
 * 17 kHz; 100000 polls take longer than that even at 180 MHz. */
#define F446_IWDG_SPIN_LIMIT 100000u
/* Backstop for the TIM5 timeout: the loop ends even if TIM5 were stopped. */
#define F446_WAIT_POLL_CAP 100000000u

_Static_assert(((F446_IWDG_ERASE_RELOAD * 256u * 1000u) / 47000u) > (2u * 500u),
               "erase window at the fastest LSI must exceed twice the worst-case erase");
_Static_assert(F446_IWDG_ERASE_RELOAD <= 0xFFFu, "IWDG_RLR is 12 bits");

static uint32_t f446_rd(void *hw, uint32_t addr)
{
    (void)hw;
    return REG32(addr);
}

static void f446_wr(void *hw, uint32_t addr, uint32_t value)
{
    (void)hw;
    REG32(addr) = value;
}

/* RM0390 flash chapter, ART data cache: reset it (only possible while it
 * is disabled) so no line of the sector's old contents is read back. */
static void f446_flush(void *hw)
{
    (void)hw;
    const uint32_t acr = FLASH_ACR;
    FLASH_ACR = acr & ~FLASH_ACR_DCEN;
    FLASH_ACR = (acr & ~FLASH_ACR_DCEN) | FLASH_ACR_DCRST;
    FLASH_ACR = acr & ~FLASH_ACR_DCRST;
}

static void f446_iwdg_settle(void)
{
    for (uint32_t i = 0u; ((IWDG_SR & F446_IWDG_SR_BUSY) != 0u) && (i < F446_IWDG_SPIN_LIMIT);
         ++i) {
    }
}

/* New IWDG prescaler and reload, taken over (PVU/RVU clear), then the count
 * restarted from them. Harmless before the IWDG is started: PR/RLR do not
 * start it. Interrupts are off from the unlock to the last write: a tick
 * feeding the watchdog in between (KR = 0xAAAA) would write-protect PR
 * and RLR again (RM0390 IWDG: any other key than 0x5555 restores the
 * protection), the writes would be lost and the erase would run in the
 * 10 ms window. */
static void f446_iwdg_window(uint32_t pr, uint32_t rlr)
{
    f446_iwdg_settle();
    const uint32_t primask = cm_irq_lock();
    IWDG_KR = IWDG_KR_UNLOCK;
    IWDG_PR = pr;
    IWDG_RLR = rlr;
    cm_irq_unlock(primask);
    f446_iwdg_settle();
    IWDG_KR = IWDG_KR_RELOAD;
}

static void f446_erase_guard(void *hw, bool begin)
{
    (void)hw;
    if (begin) {
        f446_iwdg_window(F446_IWDG_PR_DIV256, F446_IWDG_ERASE_RELOAD);
    } else {
        f446_iwdg_window(F446_IWDG_PR_DIV4, F446_IWDG_RELOAD_TICK);
    }
}

static uint32_t f446_wait(void *hw, uint32_t timeout_us)
{
    (void)hw;
    const uint32_t t0 = TIM_CNT(TIM5_BASE); /* 1 MHz, hal_stm32f4.c */
    uint32_t sr = REG32(FLASH_R_BASE + FLASH_SR_OFF);
    for (uint32_t i = 0u; ((sr & FLASH_SR_BSY) != 0u) && (i < F446_WAIT_POLL_CAP); ++i) {
        if ((TIM_CNT(TIM5_BASE) - t0) >= timeout_us) {
            break;
        }
        sr = REG32(FLASH_R_BASE + FLASH_SR_OFF);
    }
    return sr;
}

const hal_store_t *hal_param_store(void)
{
    static flash_store_t f446_fs;
    static hal_store_t f446_store;
    if (f446_store.read == NULL) {
        const flash_store_hw_t hw = {
            .rd = f446_rd,
            .wr = f446_wr,
            .wait = f446_wait,
            .flush = f446_flush,
            .erase_guard = f446_erase_guard,
            .hw = NULL,
            .regs = FLASH_R_BASE,
            .sector_addr = {FLASH_PARAM_BASE, FLASH_PARAM_BASE + FLASH_PARAM_BYTES},
            .map = {MEM8_PTR(FLASH_PARAM_BASE), MEM8_PTR(FLASH_PARAM_BASE + FLASH_PARAM_BYTES)},
            .sector_bytes = FLASH_PARAM_BYTES,
            .sector = {FLASH_PARAM_SECTOR_A, FLASH_PARAM_SECTOR_B},
        };
        flash_store_init(&f446_fs, &f446_store, &hw);
    }
    return &f446_store;
}
