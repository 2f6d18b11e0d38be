/*
 * hal_stm32f4.c - hal.h on a NUCLEO-F446RE, register level (RM0390).
 *
 * Peripherals: clock tree 180 MHz from the 8 MHz HSE bypass input; TIM2
 * (32-bit) as quadrature decoder; TIM6 update interrupt as the 1 ms tick,
 * NVIC priority 0 (highest application priority); TIM5 (32-bit) at 1 MHz
 * for hal_time_us(); SPI1 to the AD5761R DAC (ad5761r.c); GPIO for the
 * amplifier enable/fault lines; the IWDG, fed at the end of every tick;
 * bxCAN1 in bxcan.c. Pins: nucleo_f446re.h and docs/mcu.md.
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
#include "hal_main.h"
#include "hal_stm32f4.h"
#include "nucleo_f446re.h"
#include "stm32f4_gpio.h"

#define DAC_CODE_ZERO 0x8000u
#define HSE_SPIN_LIMIT 1000000u  /* polls of a ready flag before giving up */
/* IWDG: LSI (32 kHz typ., 17-47 kHz, STM32F446 data sheet DS10693, LSI characteristics) / 4 = 8 kHz; 80
 * counts = 10 ms nominal (6.8 .. 18.8 ms over the LSI range): ten ticks. */
#define IWDG_PRESCALER_DIV4 0u
#define IWDG_RELOAD 80u
#define TICK_IRQ_PRIO 0u
#define CAN_IRQ_PRIO 4u

typedef struct {
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    volatile uint32_t overruns;
    volatile bool in_tick;
    bool amp_on;
    bool faulted;       /* latched on the fault input; cleared by reset only */
    uint32_t enc_zero;  /* CNT at hal_init, so counts start at 0 */
} hal_f4_state_t;

static hal_f4_state_t hal_f4;

static bool wait_set(const volatile uint32_t *reg, uint32_t mask, uint32_t value)
{
    for (uint32_t i = 0; i < HSE_SPIN_LIMIT; ++i) {
        if ((*reg & mask) == value) {
            return true;
        }
    }
    return false;
}

/* RM0390 RCC chapter and PWR "over-drive" entry sequence: HSE bypass -> PLL (M=4, N=180, P=2: 8/4*180/2 =
 * 180 MHz; VCO input 2 MHz, VCO 360 MHz), voltage scale 1 + over-drive
 * (required above 168 MHz), 5 flash wait states (RM0390 flash chapter,
 * wait states vs HCLK: 150 < HCLK <= 180 MHz at 2.7-3.6 V), AHB /1, APB1 /4 = 45 MHz
 * (max 45), APB2 /2 = 90 MHz (max 90), then switch SYSCLK to the PLL. */
static bool clock_init(void)
{
    RCC_CR |= RCC_CR_HSEBYP;
    RCC_CR |= RCC_CR_HSEON;
    if (!wait_set(&RCC_CR, RCC_CR_HSERDY, RCC_CR_HSERDY)) {
        return false;
    }
    RCC_APB1ENR |= RCC_APB1ENR_PWREN;
    (void)RCC_APB1ENR;
    PWR_CR = (PWR_CR & ~((uint32_t)3u << 14)) | PWR_CR_VOS_SCALE1;

    RCC_PLLCFGR = ((uint32_t)4u << RCC_PLLCFGR_M_POS) | ((uint32_t)180u << RCC_PLLCFGR_N_POS) |
                  ((uint32_t)0u << RCC_PLLCFGR_P_POS) | RCC_PLLCFGR_SRC_HSE |
                  ((uint32_t)8u << RCC_PLLCFGR_Q_POS) | ((uint32_t)2u << RCC_PLLCFGR_R_POS);
    RCC_CR |= RCC_CR_PLLON;
    if (!wait_set(&RCC_CR, RCC_CR_PLLRDY, RCC_CR_PLLRDY)) {
        return false;
    }
    PWR_CR |= PWR_CR_ODEN;
    if (!wait_set(&PWR_CSR, PWR_CSR_ODRDY, PWR_CSR_ODRDY)) {
        return false;
    }
    PWR_CR |= PWR_CR_ODSWEN;
    if (!wait_set(&PWR_CSR, PWR_CSR_ODSWRDY, PWR_CSR_ODSWRDY)) {
        return false;
    }
    FLASH_ACR = 5u | FLASH_ACR_PRFTEN | FLASH_ACR_ICEN | FLASH_ACR_DCEN;
    if ((FLASH_ACR & FLASH_ACR_LATENCY_MASK) != 5u) {
        return false;
    }
    RCC_CFGR = (RCC_CFGR & ~(((uint32_t)0xFu << 4) | ((uint32_t)7u << 10) | ((uint32_t)7u << 13))) | RCC_CFGR_HPRE_DIV1 |
               RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2;
    RCC_CFGR = (RCC_CFGR & ~RCC_CFGR_SW_MASK) | RCC_CFGR_SW_PLLP;
    return wait_set(&RCC_CFGR, RCC_CFGR_SWS_MASK, RCC_CFGR_SWS_PLLP);
}

/* Amplifier lines at their safe levels before anything else. */
static void amp_pins_init(void)
{
    gpio_output(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
    gpio_mode(PIN_AMP_FAULT_PORT, PIN_AMP_FAULT, GPIO_MODE_INPUT);
    gpio_pull(PIN_AMP_FAULT_PORT, PIN_AMP_FAULT, GPIO_PULL_UP);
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
    TIM_PSC(TIM5_BASE) = (BOARD_TIMCLK1_HZ / 1000000u) - 1u;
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
    __asm volatile("dsb\n\tisb" ::: "memory");
}

/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_early_init(void)
{
    /* FPU on (ARMv7-M ARM B3.2.20 CPACR) before any C code may use it. */
    SCB_CPACR |= SCB_CPACR_CP10_CP11_FULL;
    __asm volatile("dsb\n\tisb" ::: "memory");
}

/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_safe_state(void)
{
    /* No SPI, no RAM state needed: /CLEAR to the 0 V clear code, enable
     * off. The IWDG (if started) then resets the MCU. */
    ad5761r_clear();
    gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
}

static void enter_fault(void)
{
    hal_f4.faulted = true;
    hal_f4.amp_on = false;
    gpio_write(PIN_AMP_EN_PORT, PIN_AMP_EN, false);
    ad5761r_write_code(DAC_CODE_ZERO);
}

hal_status_t hal_init(void)
{
    SCB_VTOR = 0x08000000u; /* vector table at the start of main flash */
    RCC_AHB1ENR |= RCC_AHB1ENR_GPIOAEN | RCC_AHB1ENR_GPIOBEN | RCC_AHB1ENR_GPIOCEN;
    (void)RCC_AHB1ENR;
    amp_pins_init();
    hal_f4.amp_on = false;
    if (!clock_init()) {
        return HAL_ERR_HW;
    }
    if (!ad5761r_init()) {
        return HAL_ERR_HW;
    }
    encoder_init();
    time_base_init();
    if (!bxcan_init()) {
        return HAL_ERR_HW;
    }
    nvic_enable(IRQN_CAN1_RX0, CAN_IRQ_PRIO);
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
    ad5761r_write_code(hal_f4.amp_on ? code : (uint16_t)DAC_CODE_ZERO);
}

void hal_amp_enable(bool on)
{
    if (on && !hal_f4.faulted) {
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

static void iwdg_start(void)
{
    RCC_CSR |= RCC_CSR_LSION;
    (void)wait_set(&RCC_CSR, RCC_CSR_LSIRDY, RCC_CSR_LSIRDY);
    IWDG_KR = IWDG_KR_START;
    IWDG_KR = IWDG_KR_UNLOCK;
    IWDG_PR = IWDG_PRESCALER_DIV4;
    IWDG_RLR = IWDG_RELOAD - 1u;
    (void)wait_set(&IWDG_SR, 3u, 0u); /* PVU, RVU: values taken over */
    IWDG_KR = IWDG_KR_RELOAD;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    if ((fn == NULL) || (period_us < 10u) || (period_us > 65536u)) {
        return HAL_ERR_PARAM;
    }
    if (hal_f4.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hal_f4.tick_ctx = ctx;
    hal_f4.tick_fn = fn;

    /* TIM6: 90 MHz / 90 = 1 MHz, update every period_us (RM0390 basic timers). */
    RCC_APB1ENR |= RCC_APB1ENR_TIM6EN;
    (void)RCC_APB1ENR;
    TIM_CR1(TIM6_BASE) = TIM_CR1_URS; /* only overflow raises UIF */
    TIM_PSC(TIM6_BASE) = (BOARD_TIMCLK1_HZ / 1000000u) - 1u;
    TIM_ARR(TIM6_BASE) = period_us - 1u;
    TIM_EGR(TIM6_BASE) = TIM_EGR_UG;
    TIM_SR(TIM6_BASE) = ~TIM_SR_UIF;
    TIM_DIER(TIM6_BASE) = TIM_DIER_UIE;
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
    __asm volatile("wfi");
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
    }
    IWDG_KR = IWDG_KR_RELOAD;
    /* The next update already happened: this tick ran past its period. */
    if ((TIM_SR(TIM6_BASE) & TIM_SR_UIF) != 0u) {
        hal_f4.overruns++;
    }
    hal_f4.in_tick = false;
}
