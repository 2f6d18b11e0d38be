/* SPDX-License-Identifier: MIT */
/*
 * port_model.c - the STM32F446 peripheral model behind tests/port (see
 * port_model.h). Reset values and behaviour from RM0390 (RCC, PWR, FLASH,
 * GPIO, TIM2/5/6, SPI, USART, bxCAN, IWDG chapters) and DS10693 (LSI and
 * flash timing); the DAC from the AD5761R data sheet (24-bit frames,
 * commands, read-back on the next frame, SDO shifted out on SCLK rising).
 */
#define _DEFAULT_SOURCE
#include "port_model.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cm_startup.h"
#include "hal_stm32f4.h"
#include "stm32f446_regs.h"

pm_state_t *pm;
jmp_buf pm_reset_env;
uint8_t *pm_flash;

/* The start-up's fault handler (hal/cortex_m/cm_startup.c is not built
 * here): on the target the safe state and a halt; here counted, and it
 * returns, so a scenario can check what led to it. */
void cm_default_handler(void)
{
    pm->default_handler_calls++;
    cm_safe_state();
}

/* Register memory: APB/AHB1 peripherals and the Cortex-M private bus. */
#define PERIPH_BASE 0x40000000u
#define PERIPH_WORDS (0x80000u / 4u)
#define CORE_BASE 0xE0000000u
#define CORE_WORDS (0x100000u / 4u)
static uint32_t *periph;   /* shared with the parent, like pm */
static uint32_t *core;
static uint8_t core8[0x400];      /* NVIC_IPR bytes */

#define SLOTS 64u
static volatile uint32_t slot[SLOTS];
static uint32_t slot_addr[SLOTS];
static uint32_t slot_pre[SLOTS];
static uint32_t slot_next;
static int32_t pending = -1;
static bool in_isr;
static bool primask;

/* model-only state */
static uint32_t sws;                 /* RCC_CFGR.SWS */
static bool flash_unlocked;
static uint32_t key_stage;
static bool flash_erasing;
static uint64_t flash_op_start;
static int32_t prog_word = -1;
static uint32_t erase_base;          /* byte offset of the sector erasing */
static uint32_t prog_value;
static bool iwdg_unlocked;
static uint64_t pr_until, rlr_until;
static uint32_t pr_pend, rlr_pend;
static bool pr_pending, rlr_pending;
static uint64_t iwdg_next;
static bool tim6_on;
static uint64_t tim6_next;
static uint64_t tim5_t0;
static bool spi_rx_full;
static uint32_t spi_rx;
static uint32_t dac_in, dac_bits, dac_sdo, dac_readback_pending;
static bool dac_bad_mode;
static bool can_inak, can_slak;
/* bxCAN receive FIFO 0: the mailbox words as RM0390 lays them out. */
typedef struct {
    uint32_t rir, rdtr, rdlr, rdhr;
} can_rx_mb_t;
static can_rx_mb_t can_rx[3];
static uint32_t can_rx_n;
static bool can_rx_ovr;

void pm_fail(const char *file, int line, const char *cond, const char *fmt, ...)
{
    fprintf(stderr, "%s:%d: check failed: %s: ", file, line, cond);
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    fflush(stderr);
    _exit(1);
}

void pm_config_default(pm_config_t *cfg)
{
    memset(cfg, 0, sizeof(*cfg));
    cfg->hse_present = true;
    cfg->pll_locks = true;
    cfg->overdrive_ready = true;
    cfg->can_bus_idle = true;
    cfg->dac_present = true;
    cfg->lsi_hz = 32000u;
    cfg->reset_flags = RCC_CSR_PORRSTF | RCC_CSR_PINRSTF | RCC_CSR_BORRSTF;
    cfg->erase_us = 500000u;
    cfg->prog_us = 100u;
}

static uint32_t *mem(uint32_t addr)
{
    if ((addr >= PERIPH_BASE) && (addr < (PERIPH_BASE + (PERIPH_WORDS * 4u)))) {
        return &periph[(addr - PERIPH_BASE) / 4u];
    }
    if (addr >= CORE_BASE) {
        return &core[(addr - CORE_BASE) / 4u];
    }
    pm_fail(__FILE__, __LINE__, "mapped", "access to unmapped address 0x%08x", (unsigned)addr);
}

uint32_t pm_peek(uint32_t addr)
{
    if ((addr >= FLASH_PARAM_BASE) && (addr < (FLASH_PARAM_BASE + PM_FLASH_BYTES))) {
        uint32_t w;
        memcpy(&w, &pm_flash[addr - FLASH_PARAM_BASE], 4u);
        return w;
    }
    return *mem(addr);
}

/* ---- clocks ---------------------------------------------------------- */
static uint64_t sysclk_hz(void)
{
    if (sws != RCC_CFGR_SWS_PLLP) {
        return 16000000u;
    }
    const uint32_t p = pm_peek(RCC_BASE + 0x04u);
    const uint64_t src = ((p & RCC_PLLCFGR_SRC_HSE) != 0u) ? 8000000u : 16000000u;
    const uint64_t m = p & 0x3Fu;
    const uint64_t n = (p >> 6) & 0x1FFu;
    const uint64_t pdiv = 2u * (((p >> 16) & 3u) + 1u);
    return (m == 0u) ? 0u : (src / m) * n / pdiv;
}

static uint32_t apb_div(uint32_t bits)
{
    return ((bits & 4u) == 0u) ? 1u : (2u << (bits & 3u));
}

static uint64_t pclk1_hz(void)
{
    return sysclk_hz() / apb_div((pm_peek(RCC_BASE + 0x08u) >> 10) & 7u);
}

static uint64_t timclk1_hz(void)
{
    const uint32_t d = apb_div((pm_peek(RCC_BASE + 0x08u) >> 10) & 7u);
    return (d == 1u) ? pclk1_hz() : 2u * pclk1_hz();
}

static uint64_t cpu_ns(void)
{
    /* 4 cycles of SYSCLK per register access. */
    const uint64_t f = sysclk_hz();
    return (f == 0u) ? 250u : (4000000000ull / f);
}

/* ---- IWDG ------------------------------------------------------------ */
static uint64_t iwdg_period_ns(void)
{
    return ((uint64_t)(4u << pm->iwdg_pr) * 1000000000ull) / pm->cfg.lsi_hz;
}

static void do_reset(uint32_t flags) __attribute__((noreturn));
static void do_reset(uint32_t flags)
{
    if (flash_erasing) {
        /* A cut erase: part of the sector erased (RM0390 does not define the
         * contents; the model erases from one end). */
        const uint64_t dur = (uint64_t)pm->cfg.erase_us * 1000u;
        const uint64_t done = pm->t_ns - flash_op_start;
        const uint32_t words = PM_SECTOR_BYTES / 4u;
        const uint32_t n = (uint32_t)((done * words) / (dur ? dur : 1u));
        for (uint32_t i = 0u; (i < n) && (i < words); ++i) {
            const uint32_t w = pm->cfg.erase_from_start ? i : (words - 1u - i);
            memset(&pm_flash[erase_base + (4u * w)], 0xFF, 4u);
        }
    }
    if (prog_word >= 0) {
        /* A cut word program: only some of its zero bits made it. */
        uint32_t w;
        memcpy(&w, &pm_flash[4u * (uint32_t)prog_word], 4u);
        w &= (prog_value | 0x0F0F0F0Fu);
        memcpy(&pm_flash[4u * (uint32_t)prog_word], &w, 4u);
    }
    pm->reset_happened = true;
    pm->reset_cause_flags = flags;
    longjmp(pm_reset_env, 1);
}

/* ---- time ------------------------------------------------------------ */
static uint64_t tim6_period_ns(void)
{
    const uint64_t psc = pm_peek(TIM6_BASE + 0x28u) + 1u;
    const uint64_t arr = pm_peek(TIM6_BASE + 0x2Cu) + 1u;
    const uint64_t f = timclk1_hz();
    return (f == 0u) ? 1000000u : (psc * arr * 1000000000ull) / f;
}

static void flash_op_done(void)
{
    if (flash_erasing) {
        memset(&pm_flash[erase_base], 0xFF, PM_SECTOR_BYTES);
        flash_erasing = false;
    }
    if (prog_word >= 0) {
        uint32_t w;
        memcpy(&w, &pm_flash[4u * (uint32_t)prog_word], 4u);
        w &= prog_value; /* programming only clears bits */
        memcpy(&pm_flash[4u * (uint32_t)prog_word], &w, 4u);
        prog_word = -1;
    }
    *mem(FLASH_R_BASE + FLASH_SR_OFF) |= FLASH_SR_EOP;
}

static void advance_to(uint64_t t_end)
{
    while (pm->t_ns < t_end) {
        uint64_t next = t_end;
        const bool busy = pm->flash_busy_until > pm->t_ns;
        if (busy && (pm->flash_busy_until < next)) {
            next = pm->flash_busy_until;
        }
        if (pr_pending && (pr_until < next)) {
            next = pr_until;
        }
        if (rlr_pending && (rlr_until < next)) {
            next = rlr_until;
        }
        if (pm->iwdg_running && (iwdg_next < next)) {
            next = iwdg_next;
        }
        if (tim6_on && (tim6_next < next)) {
            next = tim6_next;
        }
        if ((pm->cfg.reset_at_ns != 0u) && (pm->cfg.reset_at_ns < next)) {
            next = pm->cfg.reset_at_ns;
        }
        pm->t_ns = next;
        if ((pm->cfg.reset_at_ns != 0u) && (pm->t_ns >= pm->cfg.reset_at_ns)) {
            do_reset(RCC_CSR_PINRSTF);
        }
        if (busy && (pm->flash_busy_until <= pm->t_ns)) {
            flash_op_done();
        }
        if (pr_pending && (pr_until <= pm->t_ns)) {
            pm->iwdg_pr = pr_pend;
            pr_pending = false;
        }
        if (rlr_pending && (rlr_until <= pm->t_ns)) {
            pm->iwdg_rlr = rlr_pend;
            rlr_pending = false;
        }
        if (pm->iwdg_running && (iwdg_next <= pm->t_ns)) {
            if (pm->iwdg_count > 0u) {
                pm->iwdg_count--;
            }
            if (pm->iwdg_count < pm->iwdg_min_count) {
                pm->iwdg_min_count = pm->iwdg_count;
            }
            if (pm->iwdg_count == 0u) {
                do_reset(RCC_CSR_IWDGRSTF | RCC_CSR_PINRSTF);
            }
            iwdg_next = pm->t_ns + iwdg_period_ns();
        }
        if (tim6_on && (tim6_next <= pm->t_ns)) {
            *mem(TIM6_BASE + 0x10u) |= TIM_SR_UIF;
            tim6_next = pm->t_ns + tim6_period_ns();
        }
    }
}

static bool nvic_enabled(uint32_t irq)
{
    return (pm_peek(0xE000E100u + (4u * (irq / 32u))) & (1u << (irq % 32u))) != 0u;
}

static void commit(void);

static void dispatch(void)
{
    if (in_isr || primask) {
        return;
    }
    if (((pm_peek(TIM6_BASE + 0x10u) & TIM_SR_UIF) != 0u) &&
        ((pm_peek(TIM6_BASE + 0x0Cu) & TIM_DIER_UIE) != 0u) && nvic_enabled(IRQN_TIM6_DAC)) {
        in_isr = true;
        pm->tim6_irqs++;
        TIM6_DAC_IRQHandler();
        commit();
        in_isr = false;
    }
}

/* ---- bxCAN acceptance (RM0390 "Identifier filtering", bank 0) ------------ */
/* The frame as a 16-bit filter word: STID[10:0] 15:5, RTR 4, IDE 3,
 * EXID[17:15] 2:0 (0 for a standard id). */
static uint32_t can_word16(uint32_t id, bool rtr, bool ide)
{
    return ((id & 0x7FFu) << 5) | (rtr ? 0x10u : 0u) | (ide ? 0x08u : 0u);
}

/* The frame as a 32-bit filter word: STID 31:21, EXID 20:3, IDE 2, RTR 1. */
static uint32_t can_word32(uint32_t id, bool rtr, bool ide)
{
    return ((id & 0x7FFu) << 21) | (ide ? 0x4u : 0u) | (rtr ? 0x2u : 0u);
}

static bool can_bank0_accepts(uint32_t id, bool rtr, bool ide)
{
    if (((pm_peek(CAN1_BASE + 0x200u) & 1u) != 0u) ||   /* FINIT: no reception */
        ((pm_peek(CAN1_BASE + 0x21Cu) & 1u) == 0u) ||   /* FACT0 clear */
        ((pm_peek(CAN1_BASE + 0x214u) & 1u) != 0u)) {   /* FFA0: FIFO 1 */
        return false;
    }
    const bool scale32 = (pm_peek(CAN1_BASE + 0x20Cu) & 1u) != 0u;  /* FSC0 */
    const bool list = (pm_peek(CAN1_BASE + 0x204u) & 1u) != 0u;     /* FBM0 */
    const uint32_t r1 = pm_peek(CAN1_BASE + 0x240u);
    const uint32_t r2 = pm_peek(CAN1_BASE + 0x244u);
    if (scale32) {
        const uint32_t w = can_word32(id, rtr, ide);
        return list ? ((w == r1) || (w == r2)) : ((w & r2) == (r1 & r2));
    }
    const uint32_t w = can_word16(id, rtr, ide);
    const uint32_t lo1 = r1 & 0xFFFFu, hi1 = r1 >> 16, lo2 = r2 & 0xFFFFu, hi2 = r2 >> 16;
    if (list) {
        return (w == lo1) || (w == hi1) || (w == lo2) || (w == hi2);
    }
    /* Mask mode: FxR1 = mask 0 (31:16) | id 0 (15:0), FxR2 likewise. */
    return ((w & hi1) == (lo1 & hi1)) || ((w & hi2) == (lo2 & hi2));
}

bool pm_can_offer(uint32_t id, bool rtr, bool ide, uint8_t dlc, const uint8_t data[8])
{
    commit(); /* the driver's last register write first */
    if (can_inak || !can_bank0_accepts(id, rtr, ide)) { /* offline in init mode */
        return false;
    }
    can_rx_mb_t mb;
    mb.rir = ((id & 0x7FFu) << 21) | (ide ? 0x4u : 0u) | (rtr ? 0x2u : 0u);
    mb.rdtr = dlc & 0xFu;
    mb.rdlr = (uint32_t)data[0] | ((uint32_t)data[1] << 8) | ((uint32_t)data[2] << 16) |
              ((uint32_t)data[3] << 24);
    mb.rdhr = (uint32_t)data[4] | ((uint32_t)data[5] << 8) | ((uint32_t)data[6] << 16) |
              ((uint32_t)data[7] << 24);
    if (can_rx_n == 3u) {
        can_rx[2] = mb; /* RFLM = 0: the newest overwrites the last */
        can_rx_ovr = true;
    } else {
        can_rx[can_rx_n++] = mb;
    }
    return true;
}

uint32_t pm_can_fifo0(void)
{
    commit();
    return can_rx_n;
}

/* ---- reads ------------------------------------------------------------ */
static bool is_flash_word(uint32_t a)
{
    return (a >= FLASH_PARAM_BASE) && (a < (FLASH_PARAM_BASE + PM_FLASH_BYTES));
}

static bool write_only(uint32_t a)
{
    return (a == (IWDG_BASE + 0x00u)) || (a == (FLASH_R_BASE + FLASH_KEYR_OFF)) ||
           (a == (USART2_BASE + 0x04u)) || ((a >= 0xE000E100u) && (a < 0xE000E300u)) ||
           (((a & 0xFFFFFC00u) >= GPIOA_BASE) && ((a & 0xFFFFFC00u) <= GPIOC_BASE) &&
            ((a & 0x3FFu) == 0x18u));
}

static uint32_t sentinel(uint32_t a)
{
    return is_flash_word(a) ? (0x7FC0DE01u ^ (uint32_t)(pm->accesses << 8)) : 0u;
}

static uint32_t read_value(uint32_t a)
{
    if (is_flash_word(a) || write_only(a)) {
        return sentinel(a);
    }
    uint32_t v = *mem(a);
    if (a == RCC_CR_ADDR) {
        v &= ~(RCC_CR_HSIRDY | RCC_CR_HSERDY | RCC_CR_PLLRDY);
        if ((v & RCC_CR_HSION) != 0u) {
            v |= RCC_CR_HSIRDY;
        }
        if (((v & RCC_CR_HSEON) != 0u) && pm->cfg.hse_present) {
            v |= RCC_CR_HSERDY;
        }
        const bool src_hse = (pm_peek(RCC_BASE + 0x04u) & RCC_PLLCFGR_SRC_HSE) != 0u;
        const bool src_ok = src_hse ? ((v & RCC_CR_HSERDY) != 0u) : true;
        if (((v & RCC_CR_PLLON) != 0u) && pm->cfg.pll_locks && src_ok) {
            v |= RCC_CR_PLLRDY;
        }
    } else if (a == RCC_CFGR_ADDR) {
        v = (v & ~RCC_CFGR_SWS_MASK) | sws;
    } else if (a == RCC_CSR_ADDR) {
        v &= ~RCC_CSR_LSIRDY;
        if (((v & RCC_CSR_LSION) != 0u) || pm->iwdg_running) {
            v |= RCC_CSR_LSIRDY;
        }
    } else if (a == PWR_CSR_ADDR) {
        const uint32_t cr = pm_peek(PWR_BASE);
        v = 0u;
        if (((cr & PWR_CR_ODEN) != 0u) && pm->cfg.overdrive_ready) {
            v |= PWR_CSR_ODRDY;
            if ((cr & PWR_CR_ODSWEN) != 0u) {
                v |= PWR_CSR_ODSWRDY;
            }
        }
    } else if (a == (FLASH_R_BASE + FLASH_SR_OFF)) {
        if (pm->flash_busy_until > pm->t_ns) {
            v |= FLASH_SR_BSY;
        }
    } else if (a == (SPI1_BASE + 0x08u)) {
        v = SPI_SR_TXE | (spi_rx_full ? SPI_SR_RXNE : 0u);
    } else if (a == (SPI1_BASE + 0x0Cu)) {
        v = 0xA5A50000u | spi_rx;
    } else if (a == (CAN1_BASE + 0x004u)) {
        v = (can_inak ? CAN_MSR_INAK : 0u) | (can_slak ? CAN_MSR_SLAK : 0u);
    } else if (a == (CAN1_BASE + 0x008u)) {
        v = CAN_TSR_TME_ANY; /* frames leave at once */
    } else if (a == (CAN1_BASE + 0x00Cu)) {
        /* RF0R: FMP0 1:0, FULL0 3, FOVR0 4 */
        v = can_rx_n | ((can_rx_n == 3u) ? 0x8u : 0u) | (can_rx_ovr ? CAN_RF0R_FOVR0 : 0u);
    } else if ((a >= (CAN1_BASE + 0x1B0u)) && (a <= (CAN1_BASE + 0x1BCu))) {
        /* Receive FIFO 0 mailbox: the oldest frame (undefined when empty: 0). */
        const can_rx_mb_t *mb = &can_rx[0];
        const uint32_t w[4] = {mb->rir, mb->rdtr, mb->rdlr, mb->rdhr};
        v = (can_rx_n > 0u) ? w[(a - (CAN1_BASE + 0x1B0u)) / 4u] : 0u;
    } else if (a == (TIM5_BASE + 0x24u)) {
        const uint64_t psc = pm_peek(TIM5_BASE + 0x28u) + 1u;
        const uint64_t f = timclk1_hz();
        v = ((pm_peek(TIM5_BASE) & TIM_CR1_CEN) == 0u)
                ? 0u
                : (uint32_t)(((pm->t_ns - tim5_t0) * (f / 1000u)) / (psc * 1000000u));
    } else if (a == (IWDG_BASE + 0x0Cu)) {
        v = (pr_pending ? 1u : 0u) | (rlr_pending ? 2u : 0u);
    } else if (a == (USART2_BASE + 0x00u)) {
        v = USART_SR_TXE | USART_SR_TC;
    } else if (a == (GPIOB_BASE + 0x10u)) {
        v = pm_peek(GPIOB_BASE + 0x14u) | (1u << 4); /* fault line high: no fault */
    } else {
        /* plain register */
    }
    return v;
}

/* ---- writes ----------------------------------------------------------- */
static void log_write(uint32_t a, uint32_t before, uint32_t v)
{
    if (pm->n_log < PM_LOG_MAX) {
        pm->log[pm->n_log] = (pm_write_t){a, v, before, pm->t_ns, pm->accesses};
        pm->n_log++;
    }
}

static void dac_latch(void)
{
    if ((dac_bits != 24u) || dac_bad_mode) {
        return;
    }
    if (pm->n_dac_frames < 256u) {
        pm->dac_frames[pm->n_dac_frames++] = dac_in & 0xFFFFFFu;
    }
    const uint32_t cmd = (dac_in >> 16) & 0xFu;
    const uint32_t data = dac_in & 0xFFFFu;
    switch (cmd) {
    case 0x3u:
        pm->dac_code = data;
        break;
    case 0x4u:
        pm->dac_ctrl = data & 0x7FFu;
        break;
    case 0xCu:
        dac_readback_pending = (0xCu << 16) | pm->dac_ctrl;
        break;
    case 0xFu:
        pm->dac_ctrl = 0u;
        pm->dac_code = 0x8000u;
        break;
    default:
        break;
    }
}

static void gpio_edge(uint32_t port, uint32_t pin, bool level)
{
    if ((port == GPIOB_BASE) && (pin == 6u)) { /* /SYNC */
        if (!level) {
            dac_in = 0u;
            dac_bits = 0u;
            dac_bad_mode = false;
            dac_sdo = dac_readback_pending;
            dac_readback_pending = 0u;
        } else {
            dac_latch();
        }
    } else if ((port == GPIOA_BASE) && (pin == 9u)) { /* /CLEAR */
        pm->clear_low = !level;
    } else if ((port == GPIOA_BASE) && (pin == 8u) && !level) { /* /RESET */
        pm->dac_ctrl = 0u;
    } else {
        /* other pins */
    }
}

static void gpio_bsrr(uint32_t port, uint32_t v)
{
    uint32_t *odr = mem(port + 0x14u);
    for (uint32_t pin = 0u; pin < 16u; ++pin) {
        const bool old = (*odr & (1u << pin)) != 0u;
        if ((v & (1u << (pin + 16u))) != 0u) {
            *odr &= ~(1u << pin);
        }
        if ((v & (1u << pin)) != 0u) {
            *odr |= (1u << pin);
        }
        const bool now = (*odr & (1u << pin)) != 0u;
        if (now != old) {
            gpio_edge(port, pin, now);
        }
    }
}

static void spi_transfer(uint32_t b)
{
    const uint32_t cr1 = pm_peek(SPI1_BASE);
    if ((cr1 & SPI_CR1_SPE) == 0u) {
        return;
    }
    const bool cpol = (cr1 & SPI_CR1_CPOL) != 0u;
    const bool cpha = (cr1 & SPI_CR1_CPHA) != 0u;
    /* The DAC samples SDIN on falling SCLK: a master that shifts MOSI on
     * rising edges (modes 1 and 2) is read correctly. */
    if (cpol == cpha) {
        dac_bad_mode = true;
    }
    /* SDO: bit k of the frame appears on the k-th rising edge. Mode 1
     * samples on the falling edge after it; mode 2 samples on the falling
     * edge before it, so it reads the frame one bit late. */
    const uint32_t byte_i = dac_bits / 8u;
    const uint32_t word = pm->cfg.dac_present ? dac_sdo : 0u;
    const uint32_t seen = (!cpol && cpha) ? word : (word >> 1);
    spi_rx = (seen >> (16u - (8u * byte_i))) & 0xFFu;
    spi_rx_full = true;
    dac_in = (dac_in << 8) | (b & 0xFFu);
    dac_bits += 8u;
}

static void flash_cr_write(uint32_t v)
{
    uint32_t *cr = mem(FLASH_R_BASE + FLASH_CR_OFF);
    if ((v & FLASH_CR_LOCK) != 0u) {
        *cr = FLASH_CR_LOCK;
        flash_unlocked = false;
        return;
    }
    if (!flash_unlocked) {
        return; /* write ignored while locked */
    }
    if (pm->flash_busy_until > pm->t_ns) {
        return;
    }
    *cr = v & ~FLASH_CR_STRT;
    if (((v & FLASH_CR_STRT) != 0u) && ((v & FLASH_CR_SER) != 0u)) {
        const uint32_t snb = (v & FLASH_CR_SNB_MASK) >> FLASH_CR_SNB_POS;
        if ((snb != FLASH_PARAM_SECTOR_A) && (snb != FLASH_PARAM_SECTOR_B)) {
            pm_fail(__FILE__, __LINE__, "snb", "erase of sector %u", (unsigned)snb);
        }
        erase_base = (snb - FLASH_PARAM_SECTOR_A) * PM_SECTOR_BYTES;
        flash_erasing = true;
        flash_op_start = pm->t_ns;
        pm->flash_busy_until = pm->t_ns + ((uint64_t)pm->cfg.erase_us * 1000u);
        pm->flash_ops++;
    }
}

static void flash_word_write(uint32_t a, uint32_t v)
{
    const uint32_t cr = pm_peek(FLASH_R_BASE + FLASH_CR_OFF);
    if (!flash_unlocked || ((cr & FLASH_CR_PG) == 0u) || (pm->flash_busy_until > pm->t_ns) ||
        ((a & 3u) != 0u)) {
        *mem(FLASH_R_BASE + FLASH_SR_OFF) |= FLASH_SR_PGSERR;
        return;
    }
    prog_word = (int32_t)((a - FLASH_PARAM_BASE) / 4u);
    prog_value = v;
    flash_op_start = pm->t_ns;
    pm->flash_busy_until = pm->t_ns + ((uint64_t)pm->cfg.prog_us * 1000u);
    pm->flash_ops++;
}

static void iwdg_kr(uint32_t v)
{
    switch (v) {
    case IWDG_KR_START:
        if (!pm->iwdg_running) {
            pm->iwdg_running = true;
            pm->iwdg_count = pm->iwdg_rlr;
            pm->iwdg_min_count = pm->iwdg_rlr;
            iwdg_next = pm->t_ns + iwdg_period_ns();
        }
        iwdg_unlocked = false;
        break;
    case IWDG_KR_RELOAD:
        pm->iwdg_count = pm->iwdg_rlr;
        pm->iwdg_reloads++;
        iwdg_unlocked = false;
        break;
    case IWDG_KR_UNLOCK:
        iwdg_unlocked = true;
        if (pm->cfg.tick_at_unlock && !in_isr && tim6_on) {
            /* The worst moment for the tick to come: right after the unlock. */
            *mem(TIM6_BASE + 0x10u) |= TIM_SR_UIF;
        }
        break;
    default:
        iwdg_unlocked = false;
        break;
    }
}

static void do_write(uint32_t a, uint32_t before, uint32_t v)
{
    log_write(a, before, v);
    if (is_flash_word(a)) {
        flash_word_write(a, v);
        return;
    }
    uint32_t *m = mem(a);
    const uint32_t gp = a & 0xFFFFFC00u;
    if (a == RCC_CR_ADDR) {
        *m = v & ~(RCC_CR_HSIRDY | RCC_CR_HSERDY | RCC_CR_PLLRDY);
    } else if (a == RCC_CFGR_ADDR) {
        *m = v & ~RCC_CFGR_SWS_MASK;
        const uint32_t sw = v & RCC_CFGR_SW_MASK;
        if ((sw == RCC_CFGR_SW_PLLP) && ((read_value(RCC_CR_ADDR) & RCC_CR_PLLRDY) != 0u)) {
            sws = RCC_CFGR_SWS_PLLP;
        } else if (sw == 0u) {
            sws = RCC_CFGR_SWS_HSI;
        } else {
            /* stays */
        }
    } else if (a == RCC_CSR_ADDR) {
        *m = (v & (RCC_CSR_LSION)) | (*m & 0xFF000000u);
        if ((v & RCC_CSR_RMVF) != 0u) {
            *m &= 0x00FFFFFFu;
        }
    } else if (a == PWR_CSR_ADDR) {
        /* read-only here */
    } else if (a == (FLASH_R_BASE + FLASH_KEYR_OFF)) {
        if ((key_stage == 0u) && (v == FLASH_KEY1)) {
            key_stage = 1u;
        } else if ((key_stage == 1u) && (v == FLASH_KEY2)) {
            key_stage = 0u;
            flash_unlocked = true;
            *mem(FLASH_R_BASE + FLASH_CR_OFF) &= ~FLASH_CR_LOCK;
        } else {
            key_stage = 0u; /* wrong sequence: locked until reset */
        }
    } else if (a == (FLASH_R_BASE + FLASH_CR_OFF)) {
        flash_cr_write(v);
    } else if (a == (FLASH_R_BASE + FLASH_SR_OFF)) {
        *m &= ~(v & (FLASH_SR_ERRORS | FLASH_SR_EOP)); /* rc_w1 */
    } else if (a == FLASH_R_BASE) {
        *m = v & ~FLASH_ACR_DCRST;
    } else if ((gp >= GPIOA_BASE) && (gp <= GPIOC_BASE) && ((a & 0x3FFu) == 0x18u)) {
        gpio_bsrr(gp, v);
    } else if (a == (SPI1_BASE + 0x0Cu)) {
        if ((v & 0xFFFF0000u) != 0xA5A50000u) {
            spi_transfer(v);
        }
    } else if (a == (USART2_BASE + 0x04u)) {
        if (((pm_peek(USART2_BASE + 0x0Cu) & (USART_CR1_UE | USART_CR1_TE)) ==
             (USART_CR1_UE | USART_CR1_TE)) &&
            (pm->n_text < (PM_TEXT_MAX - 1u))) {
            pm->text[pm->n_text++] = (char)(v & 0xFFu);
            pm->text[pm->n_text] = '\0';
        }
    } else if (a == (CAN1_BASE + 0x00Cu)) {
        /* RFOM0 releases the oldest frame; FOVR0 and FULL0 are rc_w1. */
        if (((v & CAN_RF0R_RFOM0) != 0u) && (can_rx_n > 0u)) {
            can_rx[0] = can_rx[1];
            can_rx[1] = can_rx[2];
            can_rx_n--;
        }
        if ((v & CAN_RF0R_FOVR0) != 0u) {
            can_rx_ovr = false;
        }
    } else if (a == (CAN1_BASE + 0x000u)) {
        *m = v;
        if ((v & CAN_MCR_INRQ) != 0u) {
            can_inak = true;
            can_slak = false;
        } else {
            can_inak = !pm->cfg.can_bus_idle;
        }
    } else if ((a >= (CAN1_BASE + 0x180u)) && (a < (CAN1_BASE + 0x1B0u)) && ((a & 0xFu) == 0u)) {
        *m = v;
        if (((v & CAN_TIR_TXRQ) != 0u) && !can_inak && (pm->n_can < PM_CAN_MAX)) {
            const uint32_t mb = (a - (CAN1_BASE + 0x180u)) / 0x10u;
            pm_can_frame_t *f = &pm->can[pm->n_can++];
            f->id = v >> 21;
            f->dlc = (uint8_t)(pm_peek(CAN1_BASE + 0x184u + (0x10u * mb)) & 0xFu);
            const uint32_t lo = pm_peek(CAN1_BASE + 0x188u + (0x10u * mb));
            const uint32_t hi = pm_peek(CAN1_BASE + 0x18Cu + (0x10u * mb));
            for (uint32_t i = 0u; i < 4u; ++i) {
                f->data[i] = (uint8_t)(lo >> (8u * i));
                f->data[4u + i] = (uint8_t)(hi >> (8u * i));
            }
            *m &= ~CAN_TIR_TXRQ;
        }
    } else if (a == (IWDG_BASE + 0x00u)) {
        iwdg_kr(v);
    } else if (a == (IWDG_BASE + 0x04u)) {
        if (iwdg_unlocked) {
            *m = v & 7u;
            pr_pend = v & 7u;
            pr_pending = true;
            /* RM0390 IWDG_SR: the update takes up to 5 RC (LSI) periods. */
            pr_until = pm->t_ns + (5000000000ull / pm->cfg.lsi_hz);
        }
    } else if (a == (IWDG_BASE + 0x08u)) {
        if (iwdg_unlocked) {
            *m = v & 0xFFFu;
            rlr_pend = v & 0xFFFu;
            rlr_pending = true;
            rlr_until = pm->t_ns + (5000000000ull / pm->cfg.lsi_hz);
        }
    } else if (a == (TIM6_BASE + 0x10u)) {
        *m &= v; /* rc_w0 */
    } else if (a == TIM6_BASE) {
        *m = v;
        const bool on = (v & TIM_CR1_CEN) != 0u;
        if (on && !tim6_on) {
            tim6_next = pm->t_ns + tim6_period_ns();
        }
        tim6_on = on;
    } else if (a == TIM5_BASE) {
        if (((v & TIM_CR1_CEN) != 0u) && ((*m & TIM_CR1_CEN) == 0u)) {
            tim5_t0 = pm->t_ns;
        }
        *m = v;
    } else if ((a >= 0xE000E100u) && (a < 0xE000E180u)) {
        *m |= v; /* ISER */
    } else if ((a >= 0xE000E180u) && (a < 0xE000E200u)) {
        *mem(a - 0x80u) &= ~v; /* ICER */
    } else if ((a >= 0xE000E200u) && (a < 0xE000E300u)) {
        /* ISPR/ICPR: no pending state kept */
    } else {
        *m = v;
    }
}

static void commit(void)
{
    if (pending < 0) {
        return;
    }
    const uint32_t i = (uint32_t)pending;
    pending = -1;
    const uint32_t a = slot_addr[i];
    const uint32_t v = slot[i];
    if (is_flash_word(a) || write_only(a)) {
        if (v != sentinel(a) || is_flash_word(a)) {
            if (is_flash_word(a) && (v == slot_pre[i])) {
                pm_fail(__FILE__, __LINE__, "write", "read of flash 0x%08x through REG32",
                        (unsigned)a);
            }
            do_write(a, slot_pre[i], v);
        }
        return;
    }
    if (v != slot_pre[i]) {
        do_write(a, slot_pre[i], v);
    } else if ((a == (SPI1_BASE + 0x0Cu)) && spi_rx_full) {
        spi_rx_full = false; /* a read of DR */
    } else {
        /* a read */
    }
}

void pm_sync(void)
{
    commit();
}

volatile uint32_t *port_model_reg(uint32_t addr)
{
    commit();
    uint64_t t = pm->t_ns + cpu_ns();
    if (pm->flash_busy_until > t) {
        /* The next instruction is fetched from flash: the CPU waits. */
        pm->stalled_ns += pm->flash_busy_until - t;
        t = pm->flash_busy_until;
    }
    advance_to(t);
    pm->accesses++;
    if ((pm->cfg.reset_at_access != 0u) && (pm->accesses >= pm->cfg.reset_at_access)) {
        do_reset(RCC_CSR_PINRSTF);
    }
    dispatch();
    const uint32_t i = slot_next;
    slot_next = (slot_next + 1u) % SLOTS;
    slot_addr[i] = addr;
    slot_pre[i] = read_value(addr);
    slot[i] = slot_pre[i];
    pending = (int32_t)i;
    return &slot[i];
}

uint32_t port_model_irq_lock(void)
{
    commit();
    const uint32_t was = primask ? 1u : 0u;
    primask = true;
    return was;
}

void port_model_irq_unlock(uint32_t was)
{
    commit();
    primask = (was != 0u);
    dispatch(); /* a pending interrupt runs now */
}

volatile uint8_t *port_model_reg8(uint32_t addr)
{
    commit();
    if ((addr < 0xE000E400u) || (addr >= (0xE000E400u + sizeof(core8)))) {
        pm_fail(__FILE__, __LINE__, "reg8", "byte access to 0x%08x", (unsigned)addr);
    }
    return (volatile uint8_t *)&core8[addr - 0xE000E400u];
}

const uint8_t *port_model_mem(uint32_t addr)
{
    if ((addr != FLASH_PARAM_BASE) && (addr != (FLASH_PARAM_BASE + PM_SECTOR_BYTES))) {
        pm_fail(__FILE__, __LINE__, "mem", "memory map of 0x%08x", (unsigned)addr);
    }
    return &pm_flash[addr - FLASH_PARAM_BASE];
}

/* WFI: sleep until the next TIM6 update (at most 10 ms) and run it. */
void port_model_wfi(void)
{
    commit();
    const uint64_t until = (tim6_on && (tim6_next < (pm->t_ns + 10000000u)))
                               ? tim6_next
                               : (pm->t_ns + 10000000u);
    advance_to(until);
    dispatch();
}

void pm_run_us(uint64_t us)
{
    commit();
    const uint64_t end = pm->t_ns + (us * 1000u);
    while (pm->t_ns < end) {
        const uint64_t step = (tim6_on && (tim6_next < end)) ? tim6_next : end;
        advance_to(step);
        dispatch();
    }
}

int32_t pm_find_write(uint32_t addr, uint32_t mask, uint32_t match, uint32_t from)
{
    for (uint32_t i = from; i < pm->n_log; ++i) {
        if ((pm->log[i].addr == addr) && ((pm->log[i].value & mask) == (match & mask))) {
            return (int32_t)i;
        }
    }
    return -1;
}

void pm_power_on(const pm_config_t *cfg)
{
    memset(periph, 0, PERIPH_WORDS * 4u);
    memset(core, 0, CORE_WORDS * 4u);
    memset(core8, 0, sizeof(core8));
    memset(pm, 0, sizeof(*pm));
    pm->cfg = *cfg;
    pending = -1;
    slot_next = 0u;
    in_isr = false;
    primask = false;
    sws = RCC_CFGR_SWS_HSI;
    flash_unlocked = false;
    key_stage = 0u;
    flash_erasing = false;
    prog_word = -1;
    iwdg_unlocked = false;
    pr_pending = rlr_pending = false;
    tim6_on = false;
    spi_rx_full = false;
    spi_rx = 0u;
    dac_in = dac_bits = dac_sdo = dac_readback_pending = 0u;
    can_inak = false;
    can_slak = true;
    memset(can_rx, 0, sizeof(can_rx));
    can_rx_n = 0u;
    can_rx_ovr = false;
    /* RM0390 reset values. */
    *mem(RCC_CR_ADDR) = RCC_CR_HSION | 0x80u;
    *mem(RCC_BASE + 0x04u) = 0x24003010u;
    *mem(RCC_CSR_ADDR) = cfg->reset_flags;
    *mem(PWR_BASE) = 0x0000C000u;
    *mem(FLASH_R_BASE + FLASH_CR_OFF) = FLASH_CR_LOCK;
    *mem(GPIOA_BASE) = 0xA8000000u;
    *mem(GPIOB_BASE) = 0x00000280u;
    *mem(CAN1_BASE) = 0x00010002u;
    *mem(IWDG_BASE + 0x08u) = 0xFFFu;
    pm->iwdg_rlr = 0xFFFu;
    pm->dac_code = 0x8000u;
}

int pm_run(const pm_config_t *cfg, void (*fn)(void *arg), void *arg)
{
    fflush(stdout);
    fflush(stderr);
    const pid_t pid = fork();
    if (pid < 0) {
        return 99;
    }
    if (pid == 0) {
        pm_power_on(cfg);
        fn(arg);
        fflush(stdout);
        _exit(0);
    }
    int st = 0;
    if (waitpid(pid, &st, 0) < 0) {
        return 98;
    }
    if (WIFEXITED(st)) {
        return WEXITSTATUS(st);
    }
    return 100 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

__attribute__((constructor)) static void pm_init(void)
{
    pm = mmap(NULL, sizeof(pm_state_t), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    pm_flash = mmap(NULL, PM_FLASH_BYTES, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1,
                    0);
    periph = mmap(NULL, PERIPH_WORDS * 4u, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1,
                  0);
    core = mmap(NULL, CORE_WORDS * 4u, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if ((pm == MAP_FAILED) || (pm_flash == MAP_FAILED) || (periph == MAP_FAILED) ||
        (core == MAP_FAILED)) {
        abort();
    }
    memset(pm_flash, 0xFF, PM_FLASH_BYTES);
}
