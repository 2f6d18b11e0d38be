/* SPDX-License-Identifier: MIT */
/* hal_qemu_mps2.c - the PIL port: hal.h on QEMU's mps2-an385 (Cortex-M3) and mps2-an386
 * (Cortex-M4F) boards, and unchanged on the microbit (Cortex-M0; its constants in
 * hal_qemu_microbit.h, its clock in the board the image plugs in), whose "hardware" is the RH-8D
 * plant model of host_sim/plant compiled into the image; contract in hal_qemu_mps2.h. */
#include "hal_qemu_mps2.h"

#include <stddef.h>

#include "cm_startup.h"
#include "hal_main.h"

/* ARMv7-M ARM B3.3 (SysTick) and B3.2.4 (ICSR); ARMv6-M has the same registers (word access,
 * as here). The nRF51 peripherals are not used: SysTick is part of the Cortex-M0 core. */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define SYST_CSR_ENABLE ((uint32_t)1u << 0)
#define SYST_CSR_TICKINT ((uint32_t)1u << 1)
#define SYST_CSR_CLKSOURCE_CPU ((uint32_t)1u << 2)
#define SCB_ICSR (*(volatile uint32_t *)0xE000ED04u)
#define SCB_ICSR_PENDSTSET ((uint32_t)1u << 26)
#define SCB_ICSR_PENDSTCLR ((uint32_t)1u << 25)
#define SCB_CPACR (*(volatile uint32_t *)0xE000ED88u)
#define SCB_SHPR3 (*(volatile uint32_t *)0xE000ED20u)

#define DAC_CODE_ZERO 0x8000u

typedef struct {
    const hal_qemu_board_t *board;
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    hal_tick_fn_t obs_fn;
    void *obs_ctx;
    uint32_t tick_limit;
    volatile uint32_t ticks;
    volatile uint32_t overruns;
    uint32_t reload;
    uint32_t time_us;
    int32_t counts;
    uint16_t dac_code;
    bool amp_on;
} hal_qemu_state_t;

static hal_qemu_state_t hal_q;

/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_early_init(void)
{
#if defined(__ARM_FP)
    SCB_CPACR |= (uint32_t)0xFu << 20; /* CP10/CP11 full access: FPU on (M4F) */
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
}

void hal_qemu_set_board(const hal_qemu_board_t *b)
{
    hal_q.board = b;
}

hal_status_t hal_init(void)
{
    hal_q.dac_code = DAC_CODE_ZERO;
    hal_q.amp_on = false;
    if ((hal_q.board == NULL) || (hal_q.board->encoder == NULL) ||
        (hal_q.board->apply == NULL)) {
        return HAL_ERR_PARAM;
    }
    hal_q.counts = hal_q.board->encoder(hal_q.board->ctx);
    return HAL_OK;
}

int32_t hal_enc_read_counts(void)
{
    return hal_q.counts;
}

void hal_dac_write_code(uint16_t code)
{
    hal_q.dac_code = hal_q.amp_on ? code : (uint16_t)DAC_CODE_ZERO;
}

hal_status_t hal_dac_test_hold(uint16_t code)
{
    /* The PIL plant only sees the drive's own output: no test output. */
    (void)code;
    return hal_q.amp_on ? HAL_ERR_BUSY : HAL_OK;
}

void hal_amp_enable(bool on)
{
    if (!on) {
        hal_q.dac_code = DAC_CODE_ZERO;
    }
    hal_q.amp_on = on;
}

bool hal_amp_fault(void)
{
    return false;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    const uint32_t clk_mhz = (hal_q.board != NULL) ? (hal_q.board->sysclk_hz / 1000000u) : 0u;
    /* SysTick's reload register has 24 bits (ARMv7-M / ARMv6-M ARM B3.3.3) */
    if ((fn == NULL) || (period_us == 0u) || (period_us > 600000u) || (clk_mhz == 0u) ||
        ((clk_mhz * period_us) > 0x1000000u)) {
        return HAL_ERR_PARAM;
    }
    if (hal_q.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hal_q.tick_ctx = ctx;
    hal_q.tick_fn = fn;
    hal_q.reload = clk_mhz * period_us;
    SCB_SHPR3 = (SCB_SHPR3 & 0x00FFFFFFu); /* SysTick priority 0 (highest) */
    SYST_RVR = hal_q.reload - 1u;
    SYST_CVR = 0u;
    SYST_CSR = SYST_CSR_CLKSOURCE_CPU | SYST_CSR_TICKINT | SYST_CSR_ENABLE;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    SYST_CSR = 0u;
    SCB_ICSR = SCB_ICSR_PENDSTCLR;
    hal_q.tick_fn = NULL;
    hal_q.tick_ctx = NULL;
}

uint32_t hal_tick_overruns(void)
{
    return hal_q.overruns;
}

uint32_t hal_time_us(void)
{
    return hal_q.time_us;
}

/* The PIL board has no CAN: nothing to send to, nothing received. */
hal_status_t hal_can_send(const hal_can_frame_t *frame)
{
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->dlc > 8u)) {
        return HAL_ERR_PARAM;
    }
    return HAL_ERR_BUSY;
}

bool hal_can_recv(hal_can_frame_t *frame)
{
    (void)frame;
    return false;
}

uint32_t hal_can_rx_dropped(void)
{
    return 0u;
}

void hal_idle(void)
{
    __asm volatile("wfi");
}

void hal_qemu_set_observer(hal_tick_fn_t fn, void *ctx)
{
    hal_q.obs_fn = fn;
    hal_q.obs_ctx = ctx;
}

void hal_qemu_set_tick_limit(uint32_t ticks)
{
    hal_q.tick_limit = ticks;
}

uint32_t hal_qemu_ticks(void)
{
    return hal_q.ticks;
}

int hal_qemu_done(void)
{
    return ((hal_q.tick_limit != 0u) && (hal_q.ticks >= hal_q.tick_limit)) ? 1 : 0;
}

uint32_t hal_qemu_systick_now(void)
{
    return SYST_CVR;
}

uint32_t hal_qemu_systick_elapsed(uint32_t earlier, uint32_t later)
{
    /* Down-counter over [0, reload - 1]: at most one wrap in between. */
    uint32_t d = earlier - later;
    if (earlier < later) {
        d += hal_q.reload; /* the counter reloaded in between */
    }
    return d;
}

void SysTick_Handler(void)
{
    if (hal_q.tick_fn == NULL) {
        return;
    }
    const hal_qemu_board_t *b = hal_q.board;
    hal_q.counts = b->encoder(b->ctx);
    hal_q.tick_fn(hal_q.tick_ctx);
    if (hal_q.obs_fn != NULL) {
        hal_q.obs_fn(hal_q.obs_ctx);
    }
    /* The simulated DAC: (code - 32768) * 20/65536 V, exact in float and
     * double alike, so identical to mc_out_dac_volts() on the host. */
    const double u_v =
        hal_q.amp_on ? ((double)hal_q.dac_code - 32768.0) * (20.0 / 65536.0) : 0.0;
    b->apply(b->ctx, u_v, 1.0e-3);
    hal_q.time_us += 1000u;
    hal_q.ticks++;
    if ((SCB_ICSR & SCB_ICSR_PENDSTSET) != 0u) {
        hal_q.overruns++; /* the next tick came due while this one ran */
    }
    if (hal_qemu_done() != 0) {
        SYST_CSR = 0u;
        SCB_ICSR = SCB_ICSR_PENDSTCLR;
    }
}
