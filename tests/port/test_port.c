/* SPDX-License-Identifier: MIT */
/*
 * test_port.c - register-level tests of hal/stm32f4 on the host, against
 * the peripheral model (port_model.h). The drivers are the target sources,
 * built with -DSTM32F4_PORT_MODEL. Expected values: RM0390 (register
 * fields), ST's HAL sequences (HAL_RCC_OscConfig, HAL_PWREx_EnableOverDrive,
 * HAL_RCC_ClockConfig, HAL_IWDG_Init, HAL_CAN_Init), DS10693 (LSI 17-47 kHz,
 * flash erase/program maxima), the AD5761R data sheet (frames, commands).
 *
 * Every scenario runs in a forked child (pm_run): a fresh boot each time;
 * the parent checks the shared model state and the results the child left
 * in pm->user.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "ad5761r.h"
#include "cm_startup.h"
#include "hal.h"
#include "hal_bringup.h"
#include "hal_store.h"
#include "hal_stm32f4.h"
#include "mc_params.h"
#include "port_model.h"
#include "stm32f446_regs.h"

/* What a child leaves for the parent. */
typedef struct {
    f4_boot_t boot;
    int init_status;
    int tick_status;
    int32_t save_status;
    int load_src;
    mc_params_t loaded;
    uint64_t ticks;
    uint64_t ticks_after_save;
    uint64_t save_start_access;
    uint64_t save_end_access;
    uint64_t save_start_ns;
    uint64_t strt_ns;
    int32_t enc[4];
    uint32_t brr;
    bool done;
} result_t;

_Static_assert(sizeof(result_t) <= sizeof(((pm_state_t *)0)->user), "result fits");

static result_t *res(void)
{
    return (result_t *)(void *)pm->user;
}

static uint64_t ticks;

static void count_tick(void *ctx)
{
    (void)ctx;
    ticks++;
}

static void boot(void)
{
    res()->init_status = (int)hal_init();
    res()->boot = *f4_boot_info();
    pm_sync();
}

static void params_a(mc_params_t *p)
{
    mc_params_default(p);
    p->v[MC_CAN_P_LAMBDA] = 25.0f;
    p->v[MC_CAN_P_RHO] = 1.5f;
}

static void params_b(mc_params_t *p)
{
    mc_params_default(p);
    p->v[MC_CAN_P_LAMBDA] = 40.0f;
    p->v[MC_CAN_P_RHO] = 1.25f; /* every record in range: an out-of-range value reads corrupt */
    p->v[MC_CAN_P_TEL_RATE] = 100.0f;
}

static int32_t idx(uint32_t addr, uint32_t mask, uint32_t match)
{
    return pm_find_write(addr, mask, match, 0u);
}

static void sc_report(void *arg);

/* ---- clock tree ------------------------------------------------------- */
static void sc_boot(void *arg)
{
    (void)arg;
    boot();
    res()->done = true;
}

static void test_clock_tree_and_overdrive(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_boot, NULL), 0);
    const result_t *r = res();
    assert_true(r->done);
    assert_int_equal(r->init_status, HAL_OK);
    assert_int_equal(r->boot.clk_src, F4_CLK_HSE_PLL);
    assert_int_equal(r->boot.init_fail, 0);
    assert_int_equal(r->boot.sysclk_hz, 180000000u);
    assert_int_equal(r->boot.pclk1_hz, 45000000u);

    /* HSE: bypass set while HSE is off, then HSEON (RM0390 RCC_CR HSEBYP). */
    const int32_t byp = idx(RCC_CR_ADDR, RCC_CR_HSEBYP, RCC_CR_HSEBYP);
    const int32_t hse = idx(RCC_CR_ADDR, RCC_CR_HSEON, RCC_CR_HSEON);
    assert_true((byp >= 0) && (hse > byp));
    /* PLL: M = 4, N = 180, P = /2, HSE, Q = 8, R = 2 -> 8/4*180/2 = 180 MHz. */
    const int32_t pll = idx(RCC_BASE + 0x04u, 0u, 0u);
    assert_true(pll > hse);
    assert_int_equal(pm->log[pll].value,
                     4u | (180u << 6) | (0u << 16) | RCC_PLLCFGR_SRC_HSE | (8u << 24) | (2u << 28));
    /* Scale 1 before the PLL is on; over-drive: ODEN, then ODSWEN, after
     * PLLON (HAL_PWREx_EnableOverDrive). */
    const int32_t pllon = idx(RCC_CR_ADDR, RCC_CR_PLLON, RCC_CR_PLLON);
    const int32_t oden = idx(PWR_BASE, PWR_CR_ODEN, PWR_CR_ODEN);
    const int32_t odsw = idx(PWR_BASE, PWR_CR_ODSWEN, PWR_CR_ODSWEN);
    assert_true((pllon >= 0) && (pllon < oden) && (oden < odsw));
    /* VOS = scale 1 (its reset value, kept) with the over-drive writes. */
    assert_int_equal((pm->log[oden].value >> 14) & 3u, 3u);
    assert_int_equal(pm_find_write(PWR_BASE, 3u << 14, 0u, 0u), -1);
    /* No peripheral clock but PWR's during the over-drive switch. */
    const int32_t gpio_on = idx(RCC_BASE + 0x30u, 7u, 7u);
    assert_true(gpio_on > odsw);
    assert_int_equal(pm_find_write(RCC_BASE + 0x40u, ~RCC_APB1ENR_PWREN, 0xFFFFFFFFu, 0u), -1);
    for (uint32_t i = 0u; i < (uint32_t)odsw; ++i) {
        if (pm->log[i].addr == (RCC_BASE + 0x40u)) {
            assert_int_equal(pm->log[i].value, RCC_APB1ENR_PWREN);
        }
    }
    /* Flash: 5 wait states (150 < HCLK <= 180 MHz) before the switch. */
    const int32_t acr = idx(FLASH_R_BASE, FLASH_ACR_LATENCY_MASK, 5u);
    const int32_t sw = idx(RCC_CFGR_ADDR, RCC_CFGR_SW_MASK, RCC_CFGR_SW_PLLP);
    assert_true((acr > odsw) && (sw > acr));
    /* Bus prescalers (AHB /1, APB1 /4, APB2 /2) in place before the switch. */
    const int32_t pre = idx(RCC_CFGR_ADDR, (0xFu << 4) | (7u << 10) | (7u << 13),
                            RCC_CFGR_PPRE1_DIV4 | RCC_CFGR_PPRE2_DIV2);
    assert_true((pre >= 0) && (pre <= sw));
    /* Debugger freeze of IWDG, TIM6 and CAN1 (DBGMCU_APB1_FZ bits 12, 4, 25). */
    assert_int_equal(pm_peek(0xE0042008u), (1u << 12) | (1u << 4) | (1u << 25));
    /* Reset flags read and cleared (RMVF). */
    assert_int_equal(r->boot.reset_cause, F4_RESET_POWER_ON);
    assert_int_equal(pm_peek(RCC_CSR_ADDR) & 0xFF000000u, 0u);
}

static void test_hsi_fallback_without_hse(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.hse_present = false;
    assert_int_equal(pm_run(&cfg, sc_report, NULL), 0);
    const result_t *r = res();
    assert_int_equal(r->init_status, HAL_OK);
    assert_int_equal(r->boot.clk_src, F4_CLK_HSI_PLL);
    assert_int_equal(r->boot.sysclk_hz, 180000000u);
    /* HSE off first, then the bypass cleared (HSEBYP only with HSE off). */
    const int32_t on = idx(RCC_CR_ADDR, RCC_CR_HSEON, RCC_CR_HSEON);
    const int32_t off = pm_find_write(RCC_CR_ADDR, RCC_CR_HSEON | RCC_CR_HSEBYP, RCC_CR_HSEBYP,
                                      (uint32_t)on);
    const int32_t byp_off = pm_find_write(RCC_CR_ADDR, RCC_CR_HSEON | RCC_CR_HSEBYP, 0u,
                                          (uint32_t)off);
    assert_true((on > 0) && (off > on) && (byp_off > off));
    /* ST's HAL waits 100 ms for HSERDY: at least that much simulated time. */
    assert_true(pm->log[off].t_ns >= 100000000u);
    const int32_t pll = idx(RCC_BASE + 0x04u, 0u, 0u);
    assert_int_equal(pm->log[pll].value, 8u | (180u << 6) | (8u << 24) | (2u << 28));
    assert_non_null(strstr(pm->text, "clock=HSI+pll(no-HSE)"));
}

/* ---- init failure: still reports ------------------------------------- */
static void sc_boot_fail(void *arg)
{
    (void)arg;
    boot();
    res()->tick_status = (int)hal_tick_start(1000u, count_tick, NULL);
    hal_amp_enable(true);
    pm_run_us(12000000u); /* 12 s in the failure loop */
    res()->done = true;
}

/* LD2 (PA5) off -> on transitions, from the BSRR writes. */
static uint32_t led_edges(void)
{
    uint32_t n = 0u;
    bool on = false;
    for (uint32_t i = 0u; i < pm->n_log; ++i) {
        if (pm->log[i].addr == (GPIOA_BASE + 0x18u)) {
            const uint32_t v = pm->log[i].value;
            if ((v & (1u << (5u + 16u))) != 0u) {
                on = false;
            }
            if ((v & (1u << 5)) != 0u) {
                n += on ? 0u : 1u;
                on = true;
            }
        }
    }
    return n;
}

static void test_pll_failure_reports_on_hsi(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.pll_locks = false;
    assert_int_equal(pm_run(&cfg, sc_boot_fail, NULL), 0);
    const result_t *r = res();
    assert_true(r->done);
    assert_int_equal(r->init_status, HAL_ERR_HW);
    assert_int_equal(r->tick_status, HAL_ERR_HW);
    assert_int_equal(r->boot.init_fail, F4_INIT_CLOCK);
    assert_int_equal(r->boot.clk_src, F4_CLK_HSI);
    /* USART2 on the 16 MHz HSI: BRR = 16e6 / 115200 = 139. */
    assert_int_equal(pm_peek(USART2_BASE + 0x08u), 139u);
    assert_non_null(strstr(pm->text, "INIT FAILED: clock"));
    /* Reported again every 5 s; CAN boot frame each time, node 1. */
    assert_true(pm->n_can >= 3u);
    assert_int_equal(pm->can[0].id, (0x13u << 4) | 1u);
    assert_int_equal(pm->can[0].data[4], F4_INIT_CLOCK);
    /* LD2: one flash per 2.4 s cycle (code 1): about 5 in 12 s. */
    const uint32_t flashes = led_edges();
    assert_true((flashes >= 4u) && (flashes <= 6u));
    assert_int_equal(pm_peek(GPIOB_BASE + 0x14u) & (1u << 5), 0u); /* amplifier stays off */
    assert_false(pm->iwdg_running);
}

static void test_dac_missing_reports_and_holds_clear(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.dac_present = false;
    assert_int_equal(pm_run(&cfg, sc_boot_fail, NULL), 0);
    const result_t *r = res();
    assert_int_equal(r->init_status, HAL_ERR_HW);
    assert_int_equal(r->boot.init_fail, F4_INIT_DAC);
    assert_false(r->boot.dac_ok);
    assert_true(pm->clear_low); /* output held at the 0 V clear code */
    assert_non_null(strstr(pm->text, "dac=FAIL(0x000)"));
    assert_non_null(strstr(pm->text, "INIT FAILED: dac"));
    /* Two flashes per 2.8 s cycle: 5 cycles begin in 12 s. */
    const uint32_t flashes = led_edges();
    assert_true((flashes >= 9u) && (flashes <= 10u));
    assert_int_equal(pm_peek(GPIOB_BASE + 0x14u) & (1u << 5), 0u);
}

/* ---- DAC frames -------------------------------------------------------- */
static void sc_dac(void *arg)
{
    (void)arg;
    boot();
    hal_amp_enable(true);
    hal_dac_write_code(0xC000u);
    hal_amp_enable(false);
    hal_dac_write_code(0xFFFFu); /* disabled: 0 V instead */
    pm_sync();
    res()->done = true;
}

static void test_dac_frames_and_mode(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_dac, NULL), 0);
    const result_t *r = res();
    assert_true(r->boot.dac_ok);
    /* Mode 1 (CPOL 0, CPHA 1), master, software NSS, f_PCLK2 / 8. */
    const uint32_t cr1 = pm_peek(SPI1_BASE);
    assert_int_equal(cr1 & (SPI_CR1_CPOL | SPI_CR1_CPHA), SPI_CR1_CPHA);
    assert_int_equal((cr1 >> SPI_CR1_BR_POS) & 7u, 2u);
    assert_true((cr1 & (SPI_CR1_MSTR | SPI_CR1_SSM | SPI_CR1_SSI | SPI_CR1_SPE)) ==
                (SPI_CR1_MSTR | SPI_CR1_SSM | SPI_CR1_SSI | SPI_CR1_SPE));
    /* 24-bit frames: reset, control (+-10 V: RA 000, straight binary,
     * CV mid-scale, ETS, IRO, PV 0 V = 0x268), read-back, no-op, 0 V. */
    const uint32_t expect[] = {0x0F0000u, 0x040268u, 0x0C0000u, 0x000000u, 0x038000u,
                               0x03C000u, 0x038000u, 0x038000u};
    assert_int_equal(pm->n_dac_frames, sizeof(expect) / sizeof(expect[0]));
    for (uint32_t i = 0u; i < pm->n_dac_frames; ++i) {
        assert_int_equal(pm->dac_frames[i], expect[i]);
    }
    assert_int_equal(pm->dac_ctrl, AD5761R_CTRL_VALUE);
    assert_int_equal(r->boot.dac_readback, (0xCu << 16) | AD5761R_CTRL_VALUE);
    assert_int_equal(pm->dac_code, 0x8000u);
    /* SCK on PB3 AF5 (LD2 keeps PA5), MISO/MOSI on PA6/PA7 AF5. */
    assert_int_equal((pm_peek(GPIOB_BASE + 0x20u) >> 12) & 0xFu, 5u);
    assert_int_equal((pm_peek(GPIOA_BASE) >> 10) & 3u, 1u); /* PA5 output (LED) */
    assert_int_equal((pm_peek(GPIOA_BASE + 0x20u) >> 24) & 0xFFu, 0x55u);
}

/* ---- encoder, tick, watchdog ------------------------------------------ */
static void sc_encoder(void *arg)
{
    (void)arg;
    boot();
    *port_model_reg(TIM2_BASE + 0x24u) = 5u;
    res()->enc[0] = hal_enc_read_counts();
    *port_model_reg(TIM2_BASE + 0x24u) = 0xFFFFFFFEu;
    res()->enc[1] = hal_enc_read_counts();
    pm_sync();
}

static void test_tim2_encoder(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_encoder, NULL), 0);
    assert_int_equal(pm_peek(TIM2_BASE + 0x08u), 3u);        /* SMS = 011, x4 */
    assert_int_equal(pm_peek(TIM2_BASE + 0x18u), 0x3131u);   /* CC1S/CC2S = TI, filter N=8 */
    assert_int_equal(pm_peek(TIM2_BASE + 0x20u), 0u);        /* not inverted */
    assert_int_equal(pm_peek(TIM2_BASE + 0x2Cu), 0xFFFFFFFFu);
    assert_int_equal(pm_peek(TIM2_BASE) & TIM_CR1_CEN, TIM_CR1_CEN);
    assert_int_equal(pm_peek(GPIOA_BASE + 0x20u) & 0xFFu, 0x11u); /* PA0/PA1 AF1 */
    assert_int_equal(res()->enc[0], 5);
    assert_int_equal(res()->enc[1], -2);
}

typedef struct {
    uint32_t lsi_hz;
} wd_arg_t;

static void sc_tick_then_stop(void *arg)
{
    (void)arg;
    boot();
    res()->tick_status = (int)hal_tick_start(1000u, count_tick, NULL);
    pm_run_us(1000000u);
    res()->ticks = ticks;
    res()->done = true;
    pm_sync();
    res()->save_start_ns = pm->t_ns; /* time of the stop */
    if (setjmp(pm_reset_env) == 0) {
        hal_tick_stop();
        pm_run_us(100000u);
    }
}

static void test_tim6_tick_feeds_iwdg_over_lsi_range(void **state)
{
    (void)state;
    const uint32_t lsi[] = {17000u, 32000u, 47000u};
    for (uint32_t k = 0u; k < 3u; ++k) {
        pm_config_t cfg;
        pm_config_default(&cfg);
        cfg.lsi_hz = lsi[k];
        assert_int_equal(pm_run(&cfg, sc_tick_then_stop, NULL), 0);
        const result_t *r = res();
        assert_int_equal(r->tick_status, HAL_OK);
        /* TIM6: 90 MHz / 90 = 1 MHz, ARR 999 -> 1 ms; URS, UIE. */
        assert_int_equal(pm_peek(TIM6_BASE + 0x28u), 89u);
        assert_int_equal(pm_peek(TIM6_BASE + 0x2Cu), 999u);
        assert_int_equal(pm_peek(TIM6_BASE + 0x0Cu), TIM_DIER_UIE);
        /* 1 s of ticks with no reset. */
        assert_true((r->ticks >= 999u) && (r->ticks <= 1001u));
        assert_true(r->done);
        /* IWDG: start, unlock, PR /4, RLR 79, reload - in this order. */
        const int32_t start = idx(IWDG_BASE, 0xFFFFu, IWDG_KR_START);
        const int32_t unl = pm_find_write(IWDG_BASE, 0xFFFFu, IWDG_KR_UNLOCK, (uint32_t)start);
        const int32_t rlr = idx(IWDG_BASE + 0x08u, 0xFFFu, 79u);
        const int32_t rel = pm_find_write(IWDG_BASE, 0xFFFFu, IWDG_KR_RELOAD, (uint32_t)rlr);
        assert_true((start >= 0) && (unl > start) && (rlr > unl) && (rel > rlr));
        /* Stopping the tick: reset after 80 * 4 / f_LSI (6.8 .. 18.8 ms). */
        assert_true(pm->reset_happened);
        assert_int_equal(pm->reset_cause_flags & RCC_CSR_IWDGRSTF, RCC_CSR_IWDGRSTF);
        const double t_ms = (double)(pm->t_ns - r->save_start_ns) / 1e6;
        const double want_ms = 80.0 * 4.0 * 1000.0 / (double)lsi[k];
        assert_true((t_ms > (want_ms - 1.2)) && (t_ms < (want_ms + 0.2)));
    }
}

/* ---- CAN, UART, boot report -------------------------------------------- */
static void sc_report(void *arg)
{
    (void)arg;
    boot();
    hal_boot_report(1u, (uint32_t)MC_CAN_PSRC_STORED);
    pm_sync();
    res()->done = true;
}

static void test_bxcan_uart_and_boot_report(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.reset_flags = RCC_CSR_IWDGRSTF | RCC_CSR_PINRSTF;
    assert_int_equal(pm_run(&cfg, sc_report, NULL), 0);
    /* 1 Mbit/s at 45 MHz: BRP 3, 1 + 11 + 3 = 15 tq, SJW 3, sample 80 %. */
    const uint32_t btr = pm_peek(CAN1_BASE + 0x1Cu);
    const uint32_t brp = (btr & 0x3FFu) + 1u;
    const uint32_t bs1 = ((btr >> 16) & 0xFu) + 1u;
    const uint32_t bs2 = ((btr >> 20) & 7u) + 1u;
    const uint32_t sjw = ((btr >> 24) & 3u) + 1u;
    assert_int_equal(45000000u / (brp * (1u + bs1 + bs2)), 1000000u);
    assert_int_equal(bs2, 3u);
    assert_int_equal(sjw, 3u);
    assert_int_equal((100u * (1u + bs1)) / (1u + bs1 + bs2), 80u);
    /* Init mode requested, then left with ABOM | TXFP; FIFO 0 interrupt. */
    const int32_t inrq = idx(CAN1_BASE, CAN_MCR_INRQ | CAN_MCR_SLEEP, CAN_MCR_INRQ);
    const int32_t b = idx(CAN1_BASE + 0x1Cu, 0u, 0u);
    const int32_t leave = pm_find_write(CAN1_BASE, CAN_MCR_INRQ, 0u, (uint32_t)b);
    assert_true((inrq >= 0) && (b > inrq) && (leave > b));
    assert_int_equal(pm_peek(CAN1_BASE) & (CAN_MCR_ABOM | CAN_MCR_TXFP), CAN_MCR_ABOM | CAN_MCR_TXFP);
    assert_int_equal(pm_peek(CAN1_BASE + 0x14u), CAN_IER_FMPIE0);
    /* PB8/PB9 AF9, PB9 fast speed. */
    assert_int_equal(pm_peek(GPIOB_BASE + 0x24u) & 0xFFu, 0x99u);
    assert_int_equal((pm_peek(GPIOB_BASE + 0x08u) >> 18) & 3u, GPIO_SPEED_HIGH);
    /* USART2: PA2/PA3 AF7, 45 MHz / 115200 = 390.6 -> 391, TE | UE. */
    assert_int_equal(pm_peek(USART2_BASE + 0x08u), 391u);
    assert_int_equal(pm_peek(USART2_BASE + 0x0Cu), USART_CR1_UE | USART_CR1_TE);
    assert_int_equal((pm_peek(GPIOA_BASE + 0x20u) >> 8) & 0xFFu, 0x77u);
    /* One line: version, reset cause, clock, DAC, params, node. */
    assert_non_null(strstr(pm->text, "mc_drive " MC_FW_VERSION " boot: reset=iwdg"));
    assert_non_null(strstr(pm->text, "clock=hse-bypass-8MHz+pll sysclk=180MHz"));
    assert_non_null(strstr(pm->text, "dac=ok(0x268) can=ok params=stored node=1\r\n"));
    /* The CAN boot frame says the same. */
    assert_int_equal(pm->n_can, 1u);
    hal_can_frame_t f = {pm->can[0].id, pm->can[0].dlc, {0}};
    memcpy(f.data, pm->can[0].data, 8u);
    mc_can_boot_t bt;
    assert_int_equal(mc_can_dec_boot(&f, &bt), MC_CAN_ERR_NONE);
    assert_int_equal(f.id, (0x13u << 4) | 1u);
    assert_int_equal(bt.reset_cause, F4_RESET_IWDG);
    assert_int_equal(bt.clk_src, F4_CLK_HSE_PLL);
    assert_int_equal(bt.init_fail, 0);
    assert_int_equal(bt.dac_ok, 1);
    assert_int_equal(bt.dac_ctrl, AD5761R_CTRL_VALUE);
    assert_int_equal(bt.param_src, MC_CAN_PSRC_STORED);
}

/* ---- bxCAN receive path: filter bank 0 and the urgent ring -------------- */
#define PM_CAN_F0R1 (CAN1_BASE + 0x240u)
#define PM_CAN_F0R2 (CAN1_BASE + 0x244u)
#define PM_CAN_FA1R (CAN1_BASE + 0x21Cu)

/* Offer a data frame; when it reached FIFO 0, the receive interrupt must
 * hand exactly it to hal_can_recv. */
static bool offer_and_take(uint32_t id)
{
    static const uint8_t d[8] = {1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u};
    const bool in_fifo = pm_can_offer(id, false, false, 8u, d);
    CAN1_RX0_IRQHandler();
    hal_can_frame_t f;
    const bool got = hal_can_recv(&f);
    PM_CHECK(got == in_fifo, "id 0x%03x: fifo %d, received %d", (unsigned)id, in_fifo, got);
    PM_CHECK(!got || ((f.id == id) && (f.dlc == 8u) && (memcmp(f.data, d, 8u) == 0)),
             "id 0x%03x came out as 0x%03x", (unsigned)id, (unsigned)f.id);
    return got;
}

static void sc_can_filter(void *arg)
{
    (void)arg;
    boot();
    PM_CHECK(res()->init_status == (int)HAL_OK, "init %d", res()->init_status);
    /* Until the application sets its rules, bank 0 is inactive: nothing. */
    PM_CHECK(!offer_and_take(mc_can_id(MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST)), "closed");
    /* Bad tables are refused before any register changes. */
    const hal_can_rule_t bad_id[1] = {{0x800u, 0x7FFu}};
    const hal_can_rule_t bad_mask[1] = {{0x001u, 0x800u}};
    const hal_can_rule_t three[3] = {{1u, 0xFu}, {2u, 0xFu}, {3u, 0xFu}};
    pm_sync();
    const uint32_t r1 = pm_peek(PM_CAN_F0R1), r2 = pm_peek(PM_CAN_F0R2);
    const uint32_t fa = pm_peek(PM_CAN_FA1R);
    PM_CHECK(hal_can_set_filter(bad_id, 1u) == HAL_ERR_PARAM, "id above 0x7FF");
    PM_CHECK(hal_can_set_filter(bad_mask, 1u) == HAL_ERR_PARAM, "mask above 0x7FF");
    PM_CHECK(hal_can_set_filter(three, 3u) == HAL_ERR_PARAM, "more rules than filters");
    PM_CHECK(hal_can_set_filter(NULL, 1u) == HAL_ERR_PARAM, "NULL table");
    pm_sync();
    PM_CHECK((pm_peek(PM_CAN_F0R1) == r1) && (pm_peek(PM_CAN_F0R2) == r2) &&
                 (pm_peek(PM_CAN_FA1R) == fa), "registers changed by a refused table");
    /* The drive's rules for three nodes: the bank passes, as RM0390 reads
     * its registers, exactly the frames mc_can_rx_for_node takes; remote
     * and extended frames never. */
    static const uint32_t nodes[] = {1u, 3u, 15u};
    for (uint32_t k = 0u; k < 3u; ++k) {
        hal_can_rule_t rules[MC_CAN_NODE_RULES];
        mc_can_node_rules(nodes[k], rules);
        PM_CHECK(hal_can_set_filter(rules, MC_CAN_NODE_RULES) == HAL_OK, "node %u", nodes[k]);
        pm_sync();
        PM_CHECK((pm_peek(CAN1_BASE + 0x200u) & CAN_FMR_FINIT) == 0u, "FINIT left set");
        uint32_t taken = 0u;
        static const uint8_t z[8] = {0};
        for (uint32_t id = 0u; id <= 0x7FFu; ++id) {
            const bool got = offer_and_take(id);
            PM_CHECK(got == mc_can_rx_for_node(nodes[k], id), "node %u id 0x%03x: %d",
                     nodes[k], (unsigned)id, got);
            taken += got ? 1u : 0u;
            PM_CHECK(!pm_can_offer(id, true, false, 0u, z), "remote frame 0x%03x", (unsigned)id);
            PM_CHECK(!pm_can_offer(id, false, true, 0u, z), "extended frame 0x%03x", (unsigned)id);
        }
        /* 128 message codes of its own node, plus the broadcast disable. */
        PM_CHECK(taken == 129u, "node %u took %u ids", nodes[k], taken);
    }
    /* One rule fills both filters: exactly that id. */
    const hal_can_rule_t one[1] = {{0x123u, 0x7FFu}};
    PM_CHECK(hal_can_set_filter(one, 1u) == HAL_OK, "one rule");
    for (uint32_t id = 0u; id <= 0x7FFu; ++id) {
        PM_CHECK(offer_and_take(id) == (id == 0x123u), "one rule, id 0x%03x", (unsigned)id);
    }
    /* No rules: the bank is switched off. */
    PM_CHECK(hal_can_set_filter(NULL, 0u) == HAL_OK, "no rules");
    pm_sync();
    PM_CHECK((pm_peek(PM_CAN_FA1R) & 1u) == 0u, "FACT0 still set");
    PM_CHECK(!offer_and_take(0x123u), "closed again");
    pm_sync();
    res()->done = true;
}

static void test_bxcan_filter_bank(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_can_filter, NULL), 0);
    assert_true(res()->done);
    /* The bank as the last rule set left it, in RM0390 terms: 16-bit scale
     * (FSC0 = 0), mask mode (FBM0 = 0), FIFO 0 (FFA0 = 0), inactive. */
    assert_int_equal(pm_peek(CAN1_BASE + 0x20Cu) & 1u, 0u);
    assert_int_equal(pm_peek(CAN1_BASE + 0x204u) & 1u, 0u);
    assert_int_equal(pm_peek(CAN1_BASE + 0x214u) & 1u, 0u);
    assert_int_equal(pm_peek(PM_CAN_FA1R) & 1u, 0u);
    /* one = {0x123, 0x7FF} in both 16-bit filters: mask 0x7FF << 5 with
     * RTR (bit 4) and IDE (bit 3) set above the id 0x123 << 5. */
    const uint32_t want = (((0x7FFu << 5) | 0x18u) << 16) | (0x123u << 5);
    assert_int_equal(pm_peek(PM_CAN_F0R1), want);
    assert_int_equal(pm_peek(PM_CAN_F0R2), want);
}

/* Frames in, in this order, three per FIFO fill: the state commands come
 * out first when the application classifies them, in arrival order
 * otherwise. */
static void sc_can_urgent(void *arg)
{
    const bool classify = (arg != NULL);
    boot();
    if (classify) {
        hal_can_set_urgent(mc_can_id_is_urgent);
    }
    hal_can_rule_t rules[MC_CAN_NODE_RULES];
    mc_can_node_rules(3u, rules);
    PM_CHECK(hal_can_set_filter(rules, MC_CAN_NODE_RULES) == HAL_OK, "filter");
    const uint32_t in[6] = {
        mc_can_id(MC_CAN_MSG_SETPOINT, 3u), mc_can_id(MC_CAN_MSG_SETPOINT, 3u),
        mc_can_id(MC_CAN_MSG_HOST_HB, 3u),  mc_can_id(MC_CAN_MSG_DISABLE, MC_CAN_NODE_BROADCAST),
        mc_can_id(MC_CAN_MSG_ENABLE, 3u),   mc_can_id(MC_CAN_MSG_PARAM_GET, 3u),
    };
    static const uint8_t d[8] = {0};
    for (uint32_t i = 0u; i < 6u; ++i) {
        PM_CHECK(pm_can_offer(in[i], false, false, 0u, d), "frame %u filtered out", i);
        if ((i % 3u) == 2u) {
            CAN1_RX0_IRQHandler();
            PM_CHECK(pm_can_fifo0() == 0u, "FIFO 0 not drained");
        }
    }
    const uint32_t urgent[6] = {in[3], in[4], in[0], in[1], in[2], in[5]};
    const uint32_t *want = classify ? urgent : in;
    for (uint32_t i = 0u; i < 6u; ++i) {
        hal_can_frame_t f;
        PM_CHECK(hal_can_recv(&f), "frame %u missing", i);
        PM_CHECK(f.id == want[i], "frame %u: 0x%03x, want 0x%03x", i, (unsigned)f.id,
                 (unsigned)want[i]);
    }
    hal_can_frame_t f;
    PM_CHECK(!hal_can_recv(&f), "extra frame");
    PM_CHECK(hal_can_rx_dropped() == 0u, "dropped %u", (unsigned)hal_can_rx_dropped());
    res()->done = true;
}

static void test_bxcan_urgent_first(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    static int yes;
    assert_int_equal(pm_run(&cfg, sc_can_urgent, &yes), 0);
    assert_true(res()->done);
    assert_int_equal(pm_run(&cfg, sc_can_urgent, NULL), 0);
    assert_true(res()->done);
}

static void test_reset_cause_decoding(void **state)
{
    (void)state;
    /* RM0390 RCC_CSR: a power-on sets POR, BOR and PIN; every internal
     * reset also sets PIN. */
    assert_int_equal(f4_reset_cause(RCC_CSR_PORRSTF | RCC_CSR_BORRSTF | RCC_CSR_PINRSTF),
                     F4_RESET_POWER_ON);
    assert_int_equal(f4_reset_cause(RCC_CSR_BORRSTF | RCC_CSR_PINRSTF), F4_RESET_BROWN_OUT);
    assert_int_equal(f4_reset_cause(RCC_CSR_PINRSTF), F4_RESET_PIN);
    assert_int_equal(f4_reset_cause(RCC_CSR_SFTRSTF | RCC_CSR_PINRSTF), F4_RESET_SOFTWARE);
    assert_int_equal(f4_reset_cause(RCC_CSR_IWDGRSTF | RCC_CSR_PINRSTF), F4_RESET_IWDG);
    assert_int_equal(f4_reset_cause(RCC_CSR_WWDGRSTF | RCC_CSR_PINRSTF), F4_RESET_WWDG);
    assert_int_equal(f4_reset_cause(RCC_CSR_LPWRRSTF | RCC_CSR_PINRSTF), F4_RESET_LOW_POWER);
    assert_int_equal(f4_reset_cause(0u), F4_RESET_UNKNOWN);
    assert_int_equal(f4_uart_brr(45000000u, 115200u), 0x187u);
}

/* ---- the image id check at boot (hal_stm32f4.c cm_early_init) ---------- */
static void sc_unpatched_image(void *arg)
{
    (void)arg;
    /* Built for the host, the two image id words keep the compiler's 0:
     * an image that skipped tools/fw_image_id.py, which the boot must
     * refuse before anything else runs (then, on the target, halt). */
    cm_early_init();
    pm_sync();
    PM_CHECK(pm->default_handler_calls == 1u, "default handler called %u times",
             (unsigned)pm->default_handler_calls);
    /* Nothing driven: the GPIO clocks are still off (the safe state's
     * writes do not reach the pins, as on the chip), so the amplifier
     * enable PB5 stays an input (MODER reset value, held low by its
     * external pull-down) and no DAC frame went out. */
    PM_CHECK(((pm_peek(GPIOB_BASE + 0x00u) >> 10) & 3u) == 0u, "%s", "PB5 not an input");
    PM_CHECK(pm->n_dac_frames == 0u, "%u DAC frames", (unsigned)pm->n_dac_frames);
    res()->done = true;
}

static void test_unpatched_image_halts_at_boot(void **state)
{
    (void)state;
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_unpatched_image, NULL), 0);
    assert_true(res()->done);
}

/* ---- bring-up DAC test -------------------------------------------------- */
static void zero_tick(void *ctx)
{
    (void)ctx;
    ticks++;
    hal_dac_write_code(0x8000u); /* what the app writes every tick while disabled */
}

typedef struct {
    uint32_t code_held;
    uint32_t code_after_timeout;
    int busy_when_enabled;
    uint32_t code_after_enable;
} dac_test_res_t;

static void sc_dac_test(void *arg)
{
    (void)arg;
    dac_test_res_t *o = (dac_test_res_t *)(void *)&res()->loaded;
    boot();
    res()->tick_status = (int)hal_tick_start(1000u, zero_tick, NULL);
    res()->save_status = (int32_t)hal_dac_test_hold(0xA000u);
    pm_run_us(1000000u);
    o->code_held = pm->dac_code;
    pm_run_us(60000000u);
    o->code_after_timeout = pm->dac_code;
    (void)hal_dac_test_hold(0x6000u);
    hal_amp_enable(true);
    o->busy_when_enabled = (int)hal_dac_test_hold(0x7000u);
    pm_run_us(2000u);
    o->code_after_enable = pm->dac_code;
    hal_amp_enable(false);
    res()->done = true;
}

static void test_dac_test_hold_and_timeout(void **state)
{
    (void)state;
    _Static_assert(sizeof(dac_test_res_t) <= sizeof(mc_params_t), "fits");
    pm_config_t cfg;
    pm_config_default(&cfg);
    assert_int_equal(pm_run(&cfg, sc_dac_test, NULL), 0);
    const result_t *r = res();
    const dac_test_res_t *o = (const dac_test_res_t *)(const void *)&r->loaded;
    assert_true(r->done);
    assert_int_equal(r->save_status, HAL_OK);
    assert_int_equal(o->code_held, 0xA000u);           /* +2.5 V over 1000 ticks of 0 V writes */
    assert_int_equal(o->code_after_timeout, 0x8000u);  /* back to 0 V after 60 s */
    assert_int_equal(o->busy_when_enabled, HAL_ERR_BUSY);
    assert_int_equal(o->code_after_enable, 0x8000u);   /* enable ended the test */
    /* The amplifier enable stayed low during the test (only the final
     * hal_amp_enable(true) drove it). */
    const int32_t en = idx(GPIOB_BASE + 0x18u, 1u << 5, 1u << 5);
    const int32_t held = idx(SPI1_BASE + 0x0Cu, 0xFFu, 0xA0u);
    assert_true((held >= 0) && (en > held));
}

/* ---- SAVE under the watchdog ------------------------------------------ */
typedef struct {
    int which;              /* 0: params_a, 1: params_b, 2: params_c */
} save_arg_t;

static void params_c(mc_params_t *p)
{
    mc_params_default(p);
    p->v[MC_CAN_P_LAMBDA] = 15.0f;
}

static void sc_save(void *arg)
{
    const save_arg_t *a = (const save_arg_t *)arg;
    if (setjmp(pm_reset_env) != 0) {
        return; /* reset: the model's state tells what happened */
    }
    boot();
    res()->tick_status = (int)hal_tick_start(1000u, count_tick, NULL);
    pm_run_us(20000u);
    mc_params_t p;
    if (a->which == 1) {
        params_b(&p);
    } else if (a->which == 2) {
        params_c(&p);
    } else {
        params_a(&p);
    }
    pm_sync();
    res()->save_start_access = pm->accesses;
    res()->save_start_ns = pm->t_ns;
    const uint64_t before = ticks;
    (void)before;
    res()->save_status = mc_params_save(hal_param_store(), &p);
    pm_sync();
    res()->save_end_access = pm->accesses;
    res()->ticks = ticks;
    pm_run_us(100000u); /* the tick and the 10 ms window are back */
    res()->ticks_after_save = ticks - res()->ticks;
    res()->done = true;
}

static void sc_load(void *arg)
{
    (void)arg;
    boot();
    res()->load_src = (int)mc_params_load(hal_param_store(), &res()->loaded);
    res()->done = true;
}

static void test_save_worst_case_does_not_reset(void **state)
{
    (void)state;
    /* DS10693 x32 maxima: 16 KiB sector erase 500 ms, word 100 us; also
     * twice the erase maximum, over the LSI range (47 kHz = the shortest
     * watchdog window). */
    const uint32_t lsi[] = {17000u, 32000u, 47000u};
    const uint32_t erase_ms[] = {250u, 500u, 1000u};
    for (uint32_t i = 0u; i < 3u; ++i) {
        for (uint32_t j = 0u; j < 3u; ++j) {
            memset(pm_flash, 0xFF, PM_FLASH_BYTES);
            pm_config_t cfg;
            pm_config_default(&cfg);
            cfg.lsi_hz = lsi[i];
            cfg.erase_us = erase_ms[j] * 1000u;
            cfg.prog_us = 100u;
            const save_arg_t a = {0};
            assert_int_equal(pm_run(&cfg, sc_save, (void *)&a), 0);
            const result_t *r = res();
            if (pm->reset_happened || !r->done) {
                fail_msg("SAVE reset the MCU (LSI %u Hz, erase %u ms) at t = %.1f ms, %.1f ms "
                         "into the save",
                         (unsigned)lsi[i], (unsigned)erase_ms[j], (double)pm->t_ns / 1e6,
                         (double)(pm->t_ns - r->save_start_ns) / 1e6);
            }
            assert_int_equal(r->save_status, 0);
            /* The CPU really stalled for the erase and the programs. */
            assert_true(pm->stalled_ns >= (uint64_t)erase_ms[j] * 1000000u);
            /* Ticks resume and the 10 ms window is restored. */
            assert_true(r->ticks_after_save >= 99u);
            assert_int_equal(pm->iwdg_pr, 0u);
            assert_int_equal(pm->iwdg_rlr, 79u);
            /* Widened before STRT: the guard's reload precedes STRT. */
            const int32_t strt = idx(FLASH_R_BASE + FLASH_CR_OFF, FLASH_CR_STRT, FLASH_CR_STRT);
            const int32_t wide = idx(IWDG_BASE + 0x08u, 0xFFFu, 400u);
            assert_true((wide >= 0) && (wide < strt));
            const int32_t rel = pm_find_write(IWDG_BASE, 0xFFFFu, IWDG_KR_RELOAD, (uint32_t)wide);
            assert_true(rel < strt);
            /* And it loads back after a reboot. */
            pm_config_t c2;
            pm_config_default(&c2);
            assert_int_equal(pm_run(&c2, sc_load, NULL), 0);
            assert_int_equal(res()->load_src, MC_CAN_PSRC_STORED);
            mc_params_t want;
            params_a(&want);
            assert_memory_equal(&res()->loaded, &want, sizeof want);
        }
    }
}

/* The tick (which feeds the IWDG with 0xAAAA, re-protecting PR/RLR) comes
 * right after the guard's unlock: the guard must keep it out until PR and
 * RLR are written, or the erase runs in the 10 ms window. */
static void test_save_with_tick_at_the_unlock(void **state)
{
    (void)state;
    memset(pm_flash, 0xFF, PM_FLASH_BYTES);
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.lsi_hz = 47000u;
    cfg.tick_at_unlock = true;
    const save_arg_t a = {0};
    assert_int_equal(pm_run(&cfg, sc_save, (void *)&a), 0);
    assert_false(pm->reset_happened);
    assert_true(res()->done);
    assert_int_equal(res()->save_status, 0);
    assert_int_equal(pm->iwdg_rlr, 79u);
}

static void test_hung_erase_still_resets(void **state)
{
    (void)state;
    memset(pm_flash, 0xFF, PM_FLASH_BYTES);
    pm_config_t cfg;
    pm_config_default(&cfg);
    cfg.lsi_hz = 47000u;
    cfg.erase_us = 20000000u; /* a flash that does not finish */
    const save_arg_t a = {0};
    assert_int_equal(pm_run(&cfg, sc_save, (void *)&a), 0);
    assert_true(pm->reset_happened);
    assert_int_equal(pm->reset_cause_flags & RCC_CSR_IWDGRSTF, RCC_CSR_IWDGRSTF);
    const int32_t strt = idx(FLASH_R_BASE + FLASH_CR_OFF, FLASH_CR_STRT, FLASH_CR_STRT);
    assert_true(strt >= 0);
    /* 400 * 256 / 47 kHz = 2.18 s after the guard's reload. */
    const double dt = (double)(pm->t_ns - pm->log[strt].t_ns) / 1e9;
    assert_true((dt > 2.1) && (dt < 2.2));
}

typedef enum { OUT_NEW, OUT_OLD, OUT_CORRUPT, OUT_EMPTY, OUT_WRONG, OUT_COUNT } outcome_t;

static outcome_t load_outcome(void)
{
    pm_config_t c2;
    pm_config_default(&c2);
    assert_int_equal(pm_run(&c2, sc_load, NULL), 0);
    const result_t *r = res();
    mc_params_t a;
    mc_params_t b;
    params_a(&a);
    params_b(&b);
    if (r->load_src == (int)MC_CAN_PSRC_STORED) {
        if (memcmp(&r->loaded, &b, sizeof b) == 0) {
            return OUT_NEW;
        }
        if (memcmp(&r->loaded, &a, sizeof a) == 0) {
            return OUT_OLD;
        }
        for (uint32_t i = 0u; i < (uint32_t)MC_CAN_P_COUNT; ++i) {
            print_message("  p[%u] loaded %g, a %g, b %g\n", (unsigned)i, (double)r->loaded.v[i],
                          (double)a.v[i], (double)b.v[i]);
        }
        return OUT_WRONG;
    }
    if (r->load_src == (int)MC_CAN_PSRC_CORRUPT) {
        return OUT_CORRUPT;
    }
    if (r->load_src == (int)MC_CAN_PSRC_EMPTY) {
        return OUT_EMPTY;
    }
    return OUT_WRONG;
}

static void test_save_cut_at_every_step(void **state)
{
    (void)state;
    static uint8_t with_a[PM_FLASH_BYTES];
    /* C saved, then A (both sectors in use, A the newest). */
    memset(pm_flash, 0xFF, PM_FLASH_BYTES);
    pm_config_t cfg;
    pm_config_default(&cfg);
    const save_arg_t sc = {2};
    assert_int_equal(pm_run(&cfg, sc_save, (void *)&sc), 0);
    assert_int_equal(res()->save_status, 0);
    const save_arg_t sa = {0};
    assert_int_equal(pm_run(&cfg, sc_save, (void *)&sa), 0);
    assert_int_equal(res()->save_status, 0);
    memcpy(with_a, pm_flash, PM_FLASH_BYTES);
    assert_int_equal(load_outcome(), OUT_OLD);
    /* A full save of B (into C's sector), to learn its extent. */
    const save_arg_t sb = {1};
    assert_int_equal(pm_run(&cfg, sc_save, (void *)&sb), 0);
    assert_int_equal(res()->save_status, 0);
    const uint64_t a0 = res()->save_start_access;
    const uint64_t a1 = res()->save_end_access;
    const uint64_t t0 = res()->save_start_ns;
    static pm_write_t save_log[PM_LOG_MAX];
    const uint32_t n_save_log = pm->n_log;
    memcpy(save_log, pm->log, sizeof(pm_write_t) * n_save_log);
    assert_int_equal(load_outcome(), OUT_NEW);
    assert_true(a1 > a0);
    uint32_t count[OUT_COUNT] = {0};
    uint32_t cuts = 0u;
    /* Cut points: right after every register or flash write of the save
     * (between writes nothing changes but time, covered below)... */
    static uint64_t at[4096];
    uint32_t n_at = 0u;
    for (uint32_t i = 0u; (i < n_save_log) && (n_at < 4096u); ++i) {
        if ((save_log[i].access >= a0) && (save_log[i].access <= a1)) {
            at[n_at++] = save_log[i].access + 1u;
        }
    }
    /* ...and during every flash operation: 10 ms steps of the erase, and
     * the middle of every word program (both erase orders). */
    static uint64_t at_ns[4096];
    uint32_t n_ns = 0u;
    for (uint64_t t = t0; t < (t0 + 600000000u); t += 10000000u) {
        at_ns[n_ns++] = t;
    }
    for (uint32_t i = 0u; (i < n_save_log) && (n_ns < 4096u); ++i) {
        if ((save_log[i].addr >= FLASH_PARAM_BASE) &&
            (save_log[i].addr < (FLASH_PARAM_BASE + PM_FLASH_BYTES))) {
            at_ns[n_ns++] = save_log[i].t_ns + 50000u; /* mid-program */
        }
    }
    assert_true(n_at > 20u);
    for (uint32_t order = 0u; order < 2u; ++order) {
        for (uint32_t k = 0u; k < (n_at + n_ns); ++k) {
            memcpy(pm_flash, with_a, PM_FLASH_BYTES);
            pm_config_t c = cfg;
            c.erase_from_start = (order == 1u);
            if (k < n_at) {
                c.reset_at_access = at[k];
            } else {
                c.reset_at_ns = at_ns[k - n_at];
            }
            assert_int_equal(pm_run(&c, sc_save, (void *)&sb), 0);
            const outcome_t o = load_outcome();
            if ((o == OUT_WRONG) || (o == OUT_EMPTY)) {
                print_message("cut %s %llu (order %u): %s\n", (k < n_at) ? "after access" : "at ns",
                              (unsigned long long)((k < n_at) ? at[k] : at_ns[k - n_at]),
                              (unsigned)order, (o == OUT_WRONG) ? "WRONG" : "empty");
            }
            count[o]++;
            cuts++;
        }
    }
    print_message("SAVE cut at %u points: new %u, old %u, corrupt %u, empty %u, wrong %u\n",
                  (unsigned)cuts, (unsigned)count[OUT_NEW], (unsigned)count[OUT_OLD],
                  (unsigned)count[OUT_CORRUPT], (unsigned)count[OUT_EMPTY],
                  (unsigned)count[OUT_WRONG]);
    assert_int_equal(count[OUT_WRONG], 0u);
    /* Two sectors: the old record survives every cut until the new one is
     * committed, so nothing reads as empty or even corrupt. */
    assert_int_equal(count[OUT_EMPTY], 0u);
    assert_int_equal(count[OUT_CORRUPT], 0u);
    assert_true(count[OUT_NEW] > 0u);
    assert_true(count[OUT_OLD] > 0u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reset_cause_decoding),
        cmocka_unit_test(test_unpatched_image_halts_at_boot),
        cmocka_unit_test(test_clock_tree_and_overdrive),
        cmocka_unit_test(test_hsi_fallback_without_hse),
        cmocka_unit_test(test_pll_failure_reports_on_hsi),
        cmocka_unit_test(test_dac_missing_reports_and_holds_clear),
        cmocka_unit_test(test_dac_frames_and_mode),
        cmocka_unit_test(test_tim2_encoder),
        cmocka_unit_test(test_tim6_tick_feeds_iwdg_over_lsi_range),
        cmocka_unit_test(test_bxcan_uart_and_boot_report),
        cmocka_unit_test(test_bxcan_filter_bank),
        cmocka_unit_test(test_bxcan_urgent_first),
        cmocka_unit_test(test_dac_test_hold_and_timeout),
        cmocka_unit_test(test_save_worst_case_does_not_reset),
        cmocka_unit_test(test_save_with_tick_at_the_unlock),
        cmocka_unit_test(test_hung_erase_still_resets),
        cmocka_unit_test(test_save_cut_at_every_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
