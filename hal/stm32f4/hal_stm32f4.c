/* SPDX-License-Identifier: MIT */
/*
 * hal_stm32f4.c - hal.h on a NUCLEO-F446RE, register level (RM0390).
 *
 * Peripherals: clock tree 180 MHz from the 8 MHz HSE bypass input (HSI
 * fallback); TIM2 (32-bit) as quadrature decoder; TIM6 update interrupt as
 * the 1 ms tick, NVIC priority 0 (highest application priority); TIM5
 * (32-bit) at 1 MHz for hal_time_us(); SPI1 to the AD5761R DAC
 * (ad5761r.c); GPIO for the amplifier enable/fault lines and LD2; the
 * IWDG, fed at the end of every tick; bxCAN1 in bxcan.c; USART2 (ST-LINK
 * virtual COM port) for the boot report in uart_stm32f4.c. Pins:
 * nucleo_f446re.h and docs/mcu.md; bring-up: docs/bringup.md.
 *
 * hal_init never halts silently: whatever fails (clock, DAC read-back,
 * CAN) is reported on the serial port and in the CAN boot frame, and LD2
 * blinks its code, from TIM6 without a tick function and without the
 * watchdog; hal_tick_start then refuses to start the drive.
 *
 * Safe state (0 V, amplifier off) at reset (external pull-down on the
 * enable line, DAC powers up clamped to 0 V), whenever the amplifier is
 * disabled, when the fault input asserts (latched until reset), and from
 * every unexpected exception (cm_safe_state, no SPI needed: /CLEAR).
 */
#include <stddef.h>

#include "ad5761r.h"
#include "cm_startup.h"
#include "hal.h"
#include "hal_bringup.h"
#include "hal_main.h"
#include "hal_stm32f4.h"
#include "nucleo_f446re.h"
#include "stm32f4_gpio.h"

#define DAC_CODE_ZERO 0x8000u
#define SPIN_LIMIT 1000000u      /* polls of a ready flag before giving up */
/* HSE start-up: ST's HAL allows 100 ms (HSE_STARTUP_TIMEOUT). At 16 MHz on
 * the HSI a poll takes >= 4 cycles, so 400000 polls are >= 100 ms. */
#define HSE_SPIN_LIMIT 400000u
#define HSI_HZ 16000000u
/* IWDG: LSI (32 kHz typ., 17-47 kHz, STM32F446 data sheet DS10693, LSI characteristics) / 4 = 8 kHz; 80
 * counts = 10 ms nominal (6.8 .. 18.8 ms over the LSI range): ten ticks. */
#define IWDG_PRESCALER_DIV4 0u
#define IWDG_RELOAD 80u
#define TICK_IRQ_PRIO 0u
#define CAN_IRQ_PRIO 4u
/* LD2 (user LED, green) on PA5, active high (UM1724). */
#define PIN_LED_PORT GPIOA_BASE
#define PIN_LED 5u
#define BOOT_FRAME_PERIOD_MS 10000u     /* repeated so a late host sees it */
#define FAIL_REPORT_PERIOD_MS 5000u     /* init failed: report again */
#define DAC_TEST_MAX_MS 60000u          /* a held DAC test code times out */

typedef struct {
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    volatile uint32_t overruns;
    volatile bool in_tick;
    bool amp_on;
    bool faulted;       /* latched on the fault input; cleared by reset only */
    bool dac_test;      /* hal_dac_test_hold: a test code is held */
    uint16_t dac_test_code;
    uint32_t dac_test_ms;   /* ms since the test code was set */
    uint32_t enc_zero;  /* CNT at hal_init, so counts start at 0 */
    volatile hal_show_t led_state;  /* from hal_show_state */
    uint32_t ms;        /* TIM6 interrupts since the tick timer started */
    bool can_up;
    bool reported;      /* hal_boot_report ran: node and psrc are valid */
    uint32_t node;
    uint32_t param_src;
    f4_boot_t boot;
} hal_f4_state_t;

static hal_f4_state_t hal_f4;

const f4_boot_t *f4_boot_info(void)
{
    return &hal_f4.boot;
}

/* Poll the register at addr (re-read through REG32 every time) until
 * (value & mask) == value, at most limit times. */
static bool wait_set(uint32_t addr, uint32_t mask, uint32_t value, uint32_t limit)
{
    for (uint32_t i = 0; i < limit; ++i) {
        if ((REG32(addr) & mask) == value) {
            return true;
        }
    }
    return false;
}

/* RM0390 RCC "Reset and clock control", RCC_CSR: flags survive every reset
 * but power-on; a power-on also sets PORRSTF, BORRSTF and PINRSTF, and every
 * internal reset drives NRST low, so PINRSTF accompanies the others. Most
 * specific first. */
uint8_t f4_reset_cause(uint32_t csr)
{
    uint8_t c;
    if ((csr & RCC_CSR_IWDGRSTF) != 0u) {
        c = (uint8_t)F4_RESET_IWDG;
    } else if ((csr & RCC_CSR_WWDGRSTF) != 0u) {
        c = (uint8_t)F4_RESET_WWDG;
    } else if ((csr & RCC_CSR_LPWRRSTF) != 0u) {
        c = (uint8_t)F4_RESET_LOW_POWER;
    } else if ((csr & RCC_CSR_SFTRSTF) != 0u) {
        c = (uint8_t)F4_RESET_SOFTWARE;
    } else if ((csr & RCC_CSR_PORRSTF) != 0u) {
        c = (uint8_t)F4_RESET_POWER_ON;
    } else if ((csr & RCC_CSR_BORRSTF) != 0u) {
        c = (uint8_t)F4_RESET_BROWN_OUT;
    } else if ((csr & RCC_CSR_PINRSTF) != 0u) {
        c = (uint8_t)F4_RESET_PIN;
    } else {
        c = (uint8_t)F4_RESET_UNKNOWN;
    }
    return c;
}

/* Back to the 16 MHz HSI with no PLL, all buses /1 (any failure of the
 * PLL path). Flash latency stays where it is: more wait states than needed
 * are always safe (RM0390 flash, wait states vs HCLK). */
static void clock_fallback_hsi(void)
{
    RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK);
    (void)wait_set(RCC_CFGR_ADDR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_HSI, SPIN_LIMIT);
    RCC_CFGR &= ~(((uint32_t)0xFu << 4) | ((uint32_t)7u << 10) | ((uint32_t)7u << 13));
    hal_f4.boot.clk_src = (uint8_t)F4_CLK_HSI;
    hal_f4.boot.sysclk_hz = HSI_HZ;
    hal_f4.boot.pclk1_hz = HSI_HZ;
    hal_f4.boot.pclk2_hz = HSI_HZ;
    hal_f4.boot.timclk1_hz = HSI_HZ;
}

/* RM0390 RCC chapter and PWR "over-drive" entry sequence, in the order of
 * ST's HAL (HAL_RCC_OscConfig, HAL_PWREx_EnableOverDrive,
 * HAL_RCC_ClockConfig): HSE bypass (the ST-LINK's 8 MHz MCO on PH0), or the
 * 16 MHz HSI if no HSE clock comes within 100 ms -> PLL (M = 4 for HSE, 8
 * for HSI: 2 MHz VCO input; N = 180: VCO 360 MHz; P = 2: 180 MHz), voltage
 * scale 1 + over-drive (required above 168 MHz; no peripheral clock but
 * PWR's may run during the over-drive switch, so this runs before any GPIO
 * clock is enabled), 5 flash wait states (RM0390 flash chapter, wait states
 * vs HCLK: 150 < HCLK <= 180 MHz at 2.7-3.6 V) set and read back before
 * the switch, AHB /1, APB1 /4 = 45 MHz (max 45), APB2 /2 = 90 MHz (max
 * 90), then SYSCLK to the PLL. False (running on the HSI, no PLL) if a
 * step never completes. */
static bool clock_init(void)
{
    uint32_t pll_m = 4u;
    uint32_t pll_src = RCC_PLLCFGR_SRC_HSE;
    hal_f4.boot.clk_src = (uint8_t)F4_CLK_HSE_PLL;
    RCC_CR |= RCC_CR_HSEBYP;
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_set(RCC_CR_ADDR, RCC_CR_HSERDY, RCC_CR_HSERDY, HSE_SPIN_LIMIT)) {
        /* No 8 MHz from the ST-LINK (solder bridges changed, ST-LINK cut
         * off, or its firmware not driving MCO): HSEBYP may only change
         * while HSE is off. */
        RCC_CR &= ~RCC_CR_HSEON;
        RCC_CR &= ~RCC_CR_HSEBYP;
        pll_m = 8u;
        pll_src = 0u;
        hal_f4.boot.clk_src = (uint8_t)F4_CLK_HSI_PLL;
    }
    RCC_APB1ENR |= RCC_APB1ENR_PWREN;
    (void)RCC_APB1ENR;
    PWR_CR = (PWR_CR & ~((uint32_t)3u << 14)) | PWR_CR_VOS_SCALE1;

    RCC_PLLCFGR = (pll_m << RCC_PLLCFGR_M_POS) | ((uint32_t)180u << RCC_PLLCFGR_N_POS) |
                  ((uint32_t)0u << RCC_PLLCFGR_P_POS) | pll_src |
                  ((uint32_t)8u << RCC_PLLCFGR_Q_POS) | ((uint32_t)2u << RCC_PLLCFGR_R_POS);
    RCC_CR |= RCC_CR_PLLON;
    bool ok = wait_set(RCC_CR_ADDR, RCC_CR_PLLRDY, RCC_CR_PLLRDY, SPIN_LIMIT);
    if (ok) {
        PWR_CR |= PWR_CR_ODEN;
        ok = wait_set(PWR_CSR_ADDR, PWR_CSR_ODRDY, PWR_CSR_ODRDY, SPIN_LIMIT);
    }
    if (ok) {
        PWR_CR |= PWR_CR_ODSWEN;
        ok = wait_set(PWR_CSR_ADDR, PWR_CSR_ODSWRDY, PWR_CSR_ODSWRDY, SPIN_LIMIT);
    }
    if (ok) {
        FLASH_ACR = 5u | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
        ok = ((FLASH_ACR & FLASH_ACR_LATENCY_MASK) == 5u);
    }
    if (ok) {
        RCC_CFGR = (RCC_CFGR & ~(((uint32_t)0xFu << 4) | ((uint32_t)7u << 10) | ((uint32_t)7u << 13))) |
                   RCC_CFGR_HPRE_DIV1 | RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
        RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLLP;
        ok = wait_set(RCC_CFGR_ADDR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLLP, SPIN_LIMIT);
    }
    if (ok) {
        hal_f4.boot.sysclk_hz = BOARD_SYSCLK_HZ;
        hal_f4.boot.pclk1_hz = BOARD_PCLK1_HZ;
        hal_f4.boot.pclk2_hz = BOARD_PCLK2_HZ;
        hal_f4.boot.timclk1_hz = BOARD_TIMCLK1_HZ;
    } else {
        clock_fallback_hsi();
    }
    return ok;
}
/* Amplifier lines at their safe levels first; LD2 off. */
static void amp_pins_init(void)
{
    gpio_output(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
    gpio_mode(PIN_AMP_FAULT_PORT, PIN_AMP_FAULT, GPIO_MODE_INPUT);
    gpio_pull(PIN_AMP_FAULT_PORT, PIN_AMP_FAULT, GPIO_PULL_UP);
    gpio_output(PIN_LED_PORT, PIN_LED, false);
}

/* RM0390 TIM2-TIM5 "Encoder interface mode": mode 3 counts every edge of TI1 and
 * TI2 (x4); TIM2 is 32 bits, so CNT itself is the multi-turn count modulo
 * 2^32 and needs no software overflow extension: (int32_t)(CNT - zero)
 * is exact until the shaft has moved 2^31 counts. */
static void encoder_init(void)
{
    RCC_APB1ENR |= RCC_APB1ENR_TIM2EN;
    (void)RCC_APB1ENR;
    gpio_af(PIN_ENC_A_PORT, PIN_ENC_A, AF_TIM2);
    gpio_af(PIN_ENC_B_PORT, PIN_ENC_B, AF_TIM2);
    gpio_pull(PIN_ENC_A_PORT, PIN_ENC_A, GPIO_PULL_UP);
    gpio_pull(PIN_ENC_B_PORT, PIN_ENC_B, GPIO_PULL_UP);
    TIM_CR1(TIM2_BASE) = 0u;
    /* IC1F = IC2F = 0011: f_CK_INT, N = 8 (89 ns at 90 MHz) glitch filter. */
    TIM_CCMR1(TIM2_BASE) = TIM_CCMR1_CC1S_TI1 | ((uint32_t)3u << TIM_CCMR1_IC1F_POS) |
                           TIM_CCMR1_CC2S_TI2 | ((uint32_t)3u << TIM_CCMR1_IC2F_POS);
    TIM_CCER(TIM2_BASE) = 0u; /* non-inverted inputs */
    TIM_SMCR(TIM2_BASE) = TIM_SMCR_SMS_ENC3;
    TIM_ARR(TIM2_BASE) = 0xFFFFFFFFu;
    TIM_CNT(TIM2_BASE) = 0u;
    TIM_CR1(TIM2_BASE) = TIM_CR1_CEN;
    hal_f4.enc_zero = TIM_CNT(TIM2_BASE);
}

/* TIM5 (32-bit) free-running at 1 MHz: 90 MHz / (89 + 1). */
static void time_base_init(void)
{
    RCC_APB1ENR |= RCC_APB1ENR_TIM5EN;
    (void)RCC_APB1ENR;
    TIM_CR1(TIM5_BASE) = 0u;
    TIM_PSC(TIM5_BASE) = (hal_f4.boot.timclk1_hz / 1000000u) - 1u;
    TIM_ARR(TIM5_BASE) = 0xFFFFFFFFu;
    TIM_EGR(TIM5_BASE) = TIM_EGR_UG; /* load PSC now */
    TIM_CR1(TIM5_BASE) = TIM_CR1_CEN;
}

static void nvic_enable(uint32_t irq, uint32_t prio)
{
    NVIC_IPR8(irq) = NVIC_PRIO(prio);
    NVIC_ICPR(irq / 32u) = (uint32_t)1u << (irq % 32u);
    NVIC_ISER(irq / 32u) = (uint32_t)1u << (irq % 32u);
}

static void nvic_disable(uint32_t irq)
{
    NVIC_ICER(irq / 32u) = (uint32_t)1u << (irq % 32u);
    CM_DSB_ISB();
}

/* TIM6 update every period_us (RM0390 basic timers): timclk1 / (PSC + 1)
 * = 1 MHz. */
static void tick_timer_start(uint32_t period_us)
{
    RCC_APB1ENR |= RCC_APB1ENR_TIM6EN;
    (void)RCC_APB1ENR;
    TIM_CR1(TIM6_BASE) = TIM_CR1_URS; /* only overflow raises UIF */
    TIM_PSC(TIM6_BASE) = (hal_f4.boot.timclk1_hz / 1000000u) - 1u;
    TIM_ARR(TIM6_BASE) = period_us - 1u;
    TIM_EGR(TIM6_BASE) = TIM_EGR_UG;
    TIM_SR(TIM6_BASE) = ~TIM_SR_UIF;
    TIM_DIER(TIM6_BASE) = TIM_DIER_UIE;
}

/* The image id, one copy in each flash region (stm32f446re.ld): sectors
 * 0-1 and sector 4 are programmed as two pieces (two .bin files, or a tool
 * that writes one of them), and a sector 4 from another build, or erased,
 * would run the new tick against old cold code (main, the parameter
 * record) or fault somewhere later. tools/fw_image_id.py writes the same
 * non-zero id (a CRC-32 of the whole image with both words zero) into both
 * after the link; 0 is what the compiler leaves, so an image that skipped
 * that step never runs either. */

/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_early_init(void)
{
    /* Block scope (MISRA 8.9); gcc names them f4_image_id_hot.N in the
     * symbol table, which fw_image_id.py accepts. Read through volatile
     * lvalues (the objects are not volatile: a volatile one would make gcc
     * mark the .rodata section writable). */
    static const uint32_t f4_image_id_hot
        __attribute__((section(".rodata.f4_image_id"), used)) = 0u;
    static const uint32_t f4_image_id_cold
        __attribute__((section(".cold_image_id"), used)) = 0u;
    const volatile uint32_t *const hot = &f4_image_id_hot;
    const volatile uint32_t *const cold = &f4_image_id_cold;
    /* The two regions belong to one build, or nothing else runs: halt in
     * the default handler (a debugger shows the PC there; docs/mcu.md
     * "Image id"). Before the clocks and pins are set up, so the
     * amplifier enable is still an input and the DAC has had no frame. */
    const uint32_t id = *hot;
    if ((id == 0u) || (id != *cold)) {
        cm_default_handler();
    }
    /* FPU on (ARMv7-M ARM B3.2.20 CPACR) before any C code may use it. */
    SCB_CPACR |= SCB_CPACR_CP10_CP11_FULL;
    CM_DSB_ISB();
}

/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_safe_state(void)
{
    /* No SPI, no RAM state needed: /CLEAR held low (output at the 0 V clear
     * code), enable off. The IWDG (if started) then resets the MCU. */
    ad5761r_clear();
    gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
}

static void enter_fault(void)
{
    hal_f4.dac_test = false;
    hal_f4.faulted = true;
    hal_f4.amp_on = false;
    gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
    ad5761r_write_code(DAC_CODE_ZERO);
}

/* ---- boot report: text without stdio --------------------------------- */
#define LINE_MAX 160u

typedef struct {
    char buf[LINE_MAX];
    uint32_t n;
} line_t;

static void line_str(line_t *l, const char *s)
{
    for (uint32_t i = 0u; (s[i] != '\0') && (l->n < (LINE_MAX - 1u)); ++i) {
        l->buf[l->n] = s[i];
        l->n++;
    }
    l->buf[l->n] = '\0';
}

static void line_dec(line_t *l, uint32_t v)
{
    char t[11];
    uint32_t k = 0u;
    uint32_t x = v;
    do {
        t[k] = "0123456789"[x % 10u];
        k++;
        x /= 10u;
    } while ((x != 0u) && (k < 10u));
    char out[11];
    for (uint32_t i = 0u; i < k; ++i) {
        out[i] = t[k - 1u - i];
    }
    out[k] = '\0';
    line_str(l, out);
}

static void line_hex(line_t *l, uint32_t v, uint32_t digits)
{
    static const char hex[] = "0123456789abcdef";
    char out[11];
    out[0] = '0';
    out[1] = 'x';
    const uint32_t d = (digits > 8u) ? 8u : digits;
    for (uint32_t i = 0u; i < d; ++i) {
        out[2u + i] = hex[(v >> (4u * (d - 1u - i))) & 0xFu];
    }
    out[2u + d] = '\0';
    line_str(l, out);
}

static const char *reset_name(uint32_t c)
{
    static const char *const names[] = {"unknown",  "power-on", "brown-out", "pin",
                                        "software", "iwdg",     "wwdg",      "low-power"};
    return (c < 8u) ? names[c] : "unknown";
}

static const char *clock_name(uint32_t c)
{
    static const char *const names[] = {"hse-bypass-8MHz+pll", "HSI+pll(no-HSE)",
                                        "HSI-16MHz(pll-failed)"};
    return (c < 3u) ? names[c] : "unknown";
}

static const char *psrc_name(uint32_t p)
{
    static const char *const names[] = {"stored", "empty(defaults)", "CORRUPT(defaults)",
                                        "old-version(defaults)"};
    return (p < 4u) ? names[p] : "-";
}

static void boot_line(line_t *l)
{
    const f4_boot_t *b = &hal_f4.boot;
    l->n = 0u;
    line_str(l, "mc_drive " MC_FW_VERSION " boot: reset=");
    line_str(l, reset_name(b->reset_cause));
    line_str(l, " csr=");
    line_hex(l, b->csr >> 24, 2u);
    line_str(l, " clock=");
    line_str(l, clock_name(b->clk_src));
    line_str(l, " sysclk=");
    line_dec(l, b->sysclk_hz / 1000000u);
    line_str(l, "MHz dac=");
    line_str(l, b->dac_ok ? "ok(" : "FAIL(");
    line_hex(l, b->dac_readback & AD5761R_CTRL_MASK, 3u);
    line_str(l, ") can=");
    line_str(l, ((b->init_fail & F4_INIT_CAN) != 0u) ? "FAIL" : "ok");
    if (hal_f4.reported) {
        line_str(l, " params=");
        line_str(l, psrc_name(hal_f4.param_src));
        line_str(l, " node=");
        line_dec(l, hal_f4.node);
    }
    if (b->init_fail != 0u) {
        line_str(l, " INIT FAILED:");
        if ((b->init_fail & F4_INIT_CLOCK) != 0u) {
            line_str(l, " clock");
        }
        if ((b->init_fail & F4_INIT_DAC) != 0u) {
            line_str(l, " dac");
        }
        if ((b->init_fail & F4_INIT_CAN) != 0u) {
            line_str(l, " can");
        }
        line_str(l, " (drive halted)");
    }
    line_str(l, "\r\n");
}

static void boot_frame_send(void)
{
    if (!hal_f4.can_up) {
        return;
    }
    const f4_boot_t *b = &hal_f4.boot;
    const hal_boot_info_t m = {
        .fw_major = (uint8_t)MC_FW_VERSION_MAJOR,
        .fw_minor = (uint8_t)MC_FW_VERSION_MINOR,
        .fw_patch = (uint8_t)MC_FW_VERSION_PATCH,
        .reset_cause = b->reset_cause,
        .clk_src = b->clk_src,
        .init_fail = b->init_fail,
        .param_src = hal_f4.reported ? (uint8_t)hal_f4.param_src : (uint8_t)HAL_BOOT_PSRC_NONE,
        .dac_ok = b->dac_ok ? 1u : 0u,
        .dac_ctrl = (uint16_t)(b->dac_readback & AD5761R_CTRL_MASK),
    };
    hal_can_frame_t f;
    hal_boot_frame_encode(&f, hal_f4.reported ? hal_f4.node : HAL_BOOT_NODE_DEFAULT, &m);
    (void)hal_can_send(&f);
}

static void boot_report_now(void)
{
    /* Static, not on the stack (it would sit on the tick's stack path).
     * Used by main (hal_boot_report, before the tick starts) or, once init
     * failed, by the TIM6 interrupt alone: never both. */
    static line_t boot_text;
    boot_line(&boot_text);
    f4_uart_puts(boot_text.buf);
    boot_frame_send();
}

/* MISRA-DEV-07: hal_bringup.h, implemented by this port only (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void hal_boot_report(uint32_t node, uint32_t param_src)
{
    hal_f4.node = node;
    hal_f4.param_src = param_src;
    hal_f4.reported = true;
    boot_report_now();
}

/* MISRA-DEV-07: hal_bringup.h, implemented by this port only (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void hal_show_state(hal_show_t state)
{
    hal_f4.led_state = state;
}

/* LD2 pattern, evaluated every ms (docs/bringup.md has the table):
 *   disabled      1 s on, 1 s off
 *   ready         4 Hz
 *   enabled       on
 *   ramping/fault 10 Hz
 *   init failed   n flashes (n = 1 clock, 2 DAC, 3 CAN), 2 s pause */
static bool led_on(uint32_t ms)
{
    bool on;
    const uint8_t fail = hal_f4.boot.init_fail;
    if (fail != 0u) {
        uint32_t n = 3u;
        if ((fail & F4_INIT_CLOCK) != 0u) {
            n = 1u;
        } else if ((fail & F4_INIT_DAC) != 0u) {
            n = 2u;
        } else {
            /* CAN: 3 */
        }
        const uint32_t t = ms % ((n * 400u) + 2000u);
        on = (t < (n * 400u)) && ((t % 400u) < 200u);
    } else {
        switch (hal_f4.led_state) {
        case HAL_SHOW_ENABLED:
            on = true;
            break;
        case HAL_SHOW_READY:
            on = (ms % 250u) < 125u;
            break;
        case HAL_SHOW_RAMPING:
        case HAL_SHOW_FAULT:
            on = (ms % 100u) < 50u;
            break;
        case HAL_SHOW_DISABLED:
        default:
            on = (ms % 2000u) < 1000u;
            break;
        }
    }
    return on;
}

/* The RCC_CSR reset flags, read once and cleared (RMVF) so the next boot
 * sees only its own cause. */
static void reset_cause_capture(void)
{
    hal_f4.boot.csr = RCC_CSR;
    hal_f4.boot.reset_cause = f4_reset_cause(hal_f4.boot.csr);
    RCC_CSR |= RCC_CSR_RMVF;
}

hal_status_t hal_init(void)
{
    SCB_VTOR = 0x08000000u; /* vector table at the start of main flash */
    /* A debugger halt stops the watchdog, the tick and CAN (RM0390 DBG,
     * DBGMCU_APB1_FZ), so a breakpoint does not end in a watchdog reset
     * or a bus-off. No effect without a debugger. */
    DBGMCU_APB1_FZ |= DBGMCU_APB1_FZ_IWDG | DBGMCU_APB1_FZ_TIM6 | DBGMCU_APB1_FZ_CAN1;
    reset_cause_capture();
    hal_f4.boot.init_fail = 0u;
    hal_f4.amp_on = false;
    /* Clocks before any GPIO clock (over-drive switch, see clock_init); the
     * amplifier enable line is an input meanwhile and the external
     * pull-down keeps the amplifier off. */
    if (!clock_init()) {
        hal_f4.boot.init_fail |= (uint8_t)F4_INIT_CLOCK;
    }
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN | RCC_AHB1ENR_GPIOBEN | RCC_AHB1ENR_GPIOCEN;
    (void)RCC_AHB1ENR;
    amp_pins_init();
    f4_uart_init(hal_f4.boot.pclk1_hz);
    hal_f4.boot.dac_ok = ad5761r_init(&hal_f4.boot.dac_readback);
    if (!hal_f4.boot.dac_ok) {
        hal_f4.boot.init_fail |= (uint8_t)F4_INIT_DAC;
    }
    encoder_init();
    time_base_init();
    hal_f4.can_up = bxcan_init(hal_f4.boot.pclk1_hz);
    if (!hal_f4.can_up) {
        hal_f4.boot.init_fail |= (uint8_t)F4_INIT_CAN;
    } else {
        nvic_enable(IRQN_CAN1_RX0, CAN_IRQ_PRIO);
    }
    if (hal_f4.boot.init_fail != 0u) {
        /* Say what failed, and keep saying it: report now, then TIM6 without
         * a tick function (no watchdog) blinks the failure code on LD2 and
         * repeats the report. The drive never starts. */
        boot_report_now();
        tick_timer_start(1000u);
        nvic_enable(IRQN_TIM6_DAC, TICK_IRQ_PRIO);
        TIM_CR1(TIM6_BASE) |= TIM_CR1_CEN;
        return HAL_ERR_HW;
    }
    return HAL_OK;
}

int32_t hal_enc_read_counts(void)
{
    /* Modular difference: the 32-bit counter wraps, the signed view of
     * the difference is the position. */
    const uint32_t d_u = TIM_CNT(TIM2_BASE) - hal_f4.enc_zero;
    return (int32_t)d_u;
}

void hal_dac_write_code(uint16_t code)
{
    if (hal_f4.dac_test) {
        return; /* the test code stays */
    }
    ad5761r_write_code(hal_f4.amp_on ? code : (uint16_t)DAC_CODE_ZERO);
}

hal_status_t hal_dac_test_hold(uint16_t code)
{
    if (hal_f4.amp_on || (hal_f4.boot.init_fail != 0u)) {
        return HAL_ERR_BUSY;
    }
    hal_f4.dac_test = (code != DAC_CODE_ZERO);
    hal_f4.dac_test_code = code;
    hal_f4.dac_test_ms = 0u;
    ad5761r_write_code(code);
    return HAL_OK;
}

void hal_amp_enable(bool on)
{
    hal_f4.dac_test = false;
    if (on && !hal_f4.faulted && (hal_f4.boot.init_fail == 0u)) {
        hal_f4.amp_on = true;
        gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, true);
    } else {
        hal_f4.amp_on = false;
        ad5761r_write_code(DAC_CODE_ZERO);
        gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
    }
}

bool hal_amp_fault(void)
{
    return !gpio_read(PIN_AMP_FAULT_PORT, PIN_AMP_FAULT); /* active low */
}

/* RM0390 IWDG: start (0xCCCC; also starts the LSI), unlock PR/RLR (0x5555),
 * write them, wait until PVU and RVU clear (the values reach the IWDG's
 * own clock domain), then reload (0xAAAA) so the count starts from RLR. */
static void iwdg_start(void)
{
    RCC_CSR |= RCC_CSR_LSION;
    (void)wait_set(RCC_CSR_ADDR, RCC_CSR_LSIRDY, RCC_CSR_LSIRDY, SPIN_LIMIT);
    IWDG_KR = IWDG_KR_START;
    IWDG_KR = IWDG_KR_UNLOCK;
    IWDG_PR = IWDG_PRESCALER_DIV4;
    IWDG_RLR = IWDG_RELOAD - 1u;
    (void)wait_set(IWDG_SR_ADDR, 3u, 0u, SPIN_LIMIT);
    IWDG_KR = IWDG_KR_RELOAD;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    if ((fn == NULL) || (period_us < 10u) || (period_us > 65536u)) {
        return HAL_ERR_PARAM;
    }
    if (hal_f4.boot.init_fail != 0u) {
        return HAL_ERR_HW; /* the failure report owns TIM6; never drive */
    }
    if (hal_f4.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hal_f4.tick_ctx = ctx;
    hal_f4.tick_fn = fn;
    tick_timer_start(period_us);
    iwdg_start(); /* from here on, a tick that stops resets the MCU */
    nvic_enable(IRQN_TIM6_DAC, TICK_IRQ_PRIO);
    TIM_CR1(TIM6_BASE) |= TIM_CR1_CEN;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    /* The IWDG cannot be stopped (RM0390 IWDG: only a reset stops it): stopping the tick means a
     * watchdog reset about 10 ms later, i.e. the safe state. */
    TIM_CR1(TIM6_BASE) &= ~TIM_CR1_CEN;
    nvic_disable(IRQN_TIM6_DAC);
    hal_f4.tick_fn = NULL;
    hal_f4.tick_ctx = NULL;
}

uint32_t hal_tick_overruns(void)
{
    return hal_f4.overruns;
}

uint32_t hal_time_us(void)
{
    return TIM_CNT(TIM5_BASE);
}

void hal_idle(void)
{
    CM_WFI();
}

/* Bring-up work of every TIM6 interrupt, after the tick (so its stack is
 * not added to the tick's): LD2 and the periodic reports. Counted in ms,
 * i.e. assuming the 1 ms tick. */
static void bringup_ms(void)
{
    hal_f4.ms++;
    /* A DAC test left alone ends by itself: back to 0 V after 60 s. */
    if (hal_f4.dac_test) {
        hal_f4.dac_test_ms++;
        if (hal_f4.dac_test_ms >= DAC_TEST_MAX_MS) {
            hal_f4.dac_test = false;
            ad5761r_write_code(DAC_CODE_ZERO);
        }
    }
    gpio_write(PIN_LED_PORT, PIN_LED, led_on(hal_f4.ms));
    if (hal_f4.boot.init_fail != 0u) {
        if ((hal_f4.ms % FAIL_REPORT_PERIOD_MS) == 0u) {
            boot_report_now(); /* no control loop and no watchdog here */
        }
    } else if ((hal_f4.ms % BOOT_FRAME_PERIOD_MS) == 0u) {
        boot_frame_send();
    } else {
        /* nothing due */
    }
}

/* The tick: priority 0, so nothing preempts it and it cannot nest. */
void TIM6_DAC_IRQHandler(void)
{
    TIM_SR(TIM6_BASE) = ~TIM_SR_UIF; /* rc_w0: writing 1 elsewhere is a no-op */
    if (hal_f4.in_tick) {
        hal_f4.overruns++;
        return;
    }
    hal_f4.in_tick = true;
    if (!hal_f4.faulted && hal_amp_fault()) {
        enter_fault();
    }
    if (hal_f4.tick_fn != NULL) {
        hal_f4.tick_fn(hal_f4.tick_ctx);
        IWDG_KR = IWDG_KR_RELOAD;
    }
    bringup_ms();
    /* The next update already happened: this tick ran past its period. */
    if ((TIM_SR(TIM6_BASE) & TIM_SR_UIF) != 0u) {
        hal_f4.overruns++;
    }
    hal_f4.in_tick = false;
}
