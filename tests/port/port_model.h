/* SPDX-License-Identifier: MIT */
/*
 * port_model.h - a register-level model of the STM32F446 peripherals the
 * hal/stm32f4 port uses, for host tests of the unchanged driver sources
 * (built with -DSTM32F4_PORT_MODEL: stm32f446_regs.h routes every REG32
 * access to port_model_reg()).
 *
 * How an access is seen: port_model_reg(addr) returns a pointer to a fresh
 * slot preloaded with what a read of the register returns now (status
 * bits answered from the model state). The driver reads and/or writes the
 * slot; the model commits it at the next access: a changed value is a
 * write; for write-only registers (IWDG_KR, FLASH_KEYR, USART_DR, CAN
 * mailboxes, NVIC set/clear, flash words) every access is a write. Each
 * access costs CPU time (4 cycles of SYSCLK: 22 ns at 180 MHz, 250 ns on
 * the HSI); the simulated clock drives TIM5/TIM6, the IWDG (LSI at a
 * chosen frequency, prescaler/reload taken over only after PVU/RVU clear)
 * and flash operations. After STRT or a flash word write the CPU stalls
 * (every fetch is from flash) until the operation ends: no interrupt runs,
 * nothing feeds the watchdog. An IWDG count reaching 0 is a reset: the
 * model sets IWDGRSTF and longjmps to pm_reset_env.
 *
 * Each scenario runs in a child process (pm_run), so every boot starts
 * with the drivers' static state zeroed, like the C start-up does. The
 * model state (pm) and the flash sector live in shared memory: the parent
 * inspects the log after the child exits, and the sector survives resets
 * and children.
 */
#ifndef PORT_MODEL_H
#define PORT_MODEL_H

#include <setjmp.h>
#include <stdbool.h>
#include <stdint.h>

#define PM_LOG_MAX 200000u
#define PM_TEXT_MAX 4096u
#define PM_CAN_MAX 64u
#define PM_SECTOR_BYTES 0x4000u
#define PM_FLASH_BYTES (2u * PM_SECTOR_BYTES) /* sectors 2 and 3 */

typedef struct {
    /* board */
    bool hse_present;       /* the ST-LINK's 8 MHz on PH0 */
    bool pll_locks;
    bool overdrive_ready;
    bool can_bus_idle;      /* bxCAN sees 11 recessive bits: leaves init */
    bool dac_present;       /* an AD5761R answers on SDO */
    uint32_t lsi_hz;        /* 17000 .. 47000 (DS10693) */
    uint32_t reset_flags;   /* RCC_CSR bits 24..31 at power-up */
    /* flash timing (DS10693 x32 max: erase 16 KiB 500 ms, word 100 us) */
    uint32_t erase_us;
    uint32_t prog_us;
    bool erase_from_start;  /* a cut erase leaves the low words erased first */
    /* cut a run: reset after this many register accesses (0 = never) */
    uint64_t reset_at_access;
    uint64_t reset_at_ns;   /* or at this simulated time (0 = never) */
    bool tick_at_unlock;    /* a TIM6 update right after every IWDG unlock (0x5555) */
} pm_config_t;

typedef struct {
    uint32_t addr;
    uint32_t value;         /* value written */
    uint32_t before;        /* value a read returned just before */
    uint64_t t_ns;
    uint64_t access;        /* number of the access that made it */
} pm_write_t;

typedef struct {
    uint32_t id;
    uint8_t dlc;
    uint8_t data[8];
} pm_can_frame_t;

typedef struct {
    pm_config_t cfg;
    uint64_t t_ns;
    uint64_t accesses;
    /* write log */
    pm_write_t log[PM_LOG_MAX];
    uint32_t n_log;
    /* UART text and CAN frames sent */
    char text[PM_TEXT_MAX];
    uint32_t n_text;
    pm_can_frame_t can[PM_CAN_MAX];
    uint32_t n_can;
    /* DAC (AD5761R) */
    uint32_t dac_ctrl;
    uint32_t dac_code;
    uint32_t dac_frames[256];   /* 24-bit frames as latched */
    uint32_t n_dac_frames;
    bool clear_low;
    /* IWDG */
    bool iwdg_running;
    uint32_t iwdg_count;
    uint32_t iwdg_pr;           /* in effect (LSI domain) */
    uint32_t iwdg_rlr;
    uint32_t iwdg_min_count;    /* lowest count seen since start */
    uint64_t iwdg_reloads;
    /* flash */
    uint64_t flash_busy_until;
    uint32_t flash_ops;
    uint64_t stalled_ns;        /* total CPU stall */
    /* ticks */
    uint64_t tim6_irqs;
    bool reset_happened;
    uint32_t reset_cause_flags;
    /* calls of cm_default_handler (the start-up's halt, modelled here) */
    uint32_t default_handler_calls;
    /* scenario results copied out of the child (shared with the parent) */
    _Alignas(8) uint8_t user[4096]; /* res() views it as a struct: keep it 8-aligned */
} pm_state_t;

extern pm_state_t *pm;
extern jmp_buf pm_reset_env;
/* The parameter sectors 2 and 3 (0x08008000), shared across children. */
extern uint8_t *pm_flash;

void pm_config_default(pm_config_t *cfg);
/* Power-on in this process: registers to reset values, time 0. */
void pm_power_on(const pm_config_t *cfg);
/* Let simulated time pass with the CPU idle (WFI): interrupts run. */
void pm_run_us(uint64_t us);
/* Commit the last access (before inspecting the log). */
void pm_sync(void);

/* A frame on the bus for bxCAN1 (child side): the model applies filter
 * bank 0 as RM0390 "Identifier filtering" defines it (FINIT, FACT0, FSC0
 * 16/32-bit scale, FBM0 mask/list mode, FFA0 FIFO assignment) and stores
 * an accepted frame in receive FIFO 0 (3 deep; a fourth overwrites the
 * last and sets FOVR0, RFLM = 0). True when the frame reached FIFO 0. */
bool pm_can_offer(uint32_t id, bool rtr, bool ide, uint8_t dlc, const uint8_t data[8]);
/* Frames waiting in FIFO 0 (FMP0). */
uint32_t pm_can_fifo0(void);

/* Fork, power on with cfg, run fn(arg) in the child; returns the child's
 * exit status (0 = all PM_CHECKs passed) or 100 + signal. */
int pm_run(const pm_config_t *cfg, void (*fn)(void *arg), void *arg);

/* Index of the first logged write to addr at or after index 'from' with
 * (value & mask) == (match & mask), or -1. */
int32_t pm_find_write(uint32_t addr, uint32_t mask, uint32_t match, uint32_t from);
/* Register value as the model holds it now (no side effects). */
uint32_t pm_peek(uint32_t addr);

/* Child-side check: prints and exits 1 on failure. */
#define PM_CHECK(cond, ...)                                                       \
    do {                                                                          \
        if (!(cond)) {                                                            \
            pm_fail(__FILE__, __LINE__, #cond, __VA_ARGS__);                      \
        }                                                                         \
    } while (0)
void pm_fail(const char *file, int line, const char *cond, const char *fmt, ...)
    __attribute__((noreturn, format(printf, 4, 5)));

#endif /* PORT_MODEL_H */
