/* SPDX-License-Identifier: MIT */
/*
 * hal_template.c - every function of hal/include/hal.h, stubbed, for the
 * next MCU. Copy this directory to hal/<mcu>/, add the port to
 * hal/CMakeLists.txt, and fill in each function; the comments say what the
 * contract in hal.h asks of the hardware. CI builds this file for
 * Cortex-M0 (preset cortex-m0), so it stays in sync with hal.h.
 *
 * Shape that the STM32F4 port (hal/stm32f4) follows:
 *  - one file-level state struct: a port IS a singleton (one board), so
 *    unlike the control core it keeps its state at file level;
 *  - the tick interrupt at the highest application priority calls the
 *    registered function and counts overruns;
 *  - every fault path writes 0 V to the DAC and disables the amplifier.
 */
#include <stddef.h>

#include "cm_startup.h"
#include "hal.h"
#include "hal_bringup.h"
#include "hal_main.h"
#include "hal_store.h"

typedef struct {
    hal_tick_fn_t tick_fn;
    void *tick_ctx;
    volatile uint32_t overruns;
    volatile bool in_tick;
    uint16_t dac_code;
    bool amp_on;
    bool dac_test;          /* hal_dac_test_hold: dac_code held */
    hal_can_urgent_fn_t can_urgent; /* hal_can_set_urgent: for the receive interrupt */
} hal_template_state_t;

static hal_template_state_t hal_tpl;

hal_status_t hal_init(void)
{
    /* 1. Clock tree to the target frequency; flash wait states first.
     * 2. DAC: reset, configure the +/-10 V range, write the 0 V code.
     * 3. Amplifier enable pin: output, driven "off" before it is enabled.
     * 4. Amplifier fault pin: input (with pull-up if open-drain).
     * 5. Encoder: quadrature decoder counting both edges of both channels.
     * 6. Time base for hal_time_us(): a free-running 1 MHz counter.
     * 7. CAN controller at 1 Mbit/s, accept-all filter, receive interrupt.
     * Return HAL_ERR_HW if an oscillator or peripheral does not come up. */
    hal_tpl.dac_code = 0x8000u;
    hal_tpl.amp_on = false;
    return HAL_OK;
}

int32_t hal_enc_read_counts(void)
{
    /* With a 32-bit hardware counter: return (int32_t)COUNTER. With a
     * 16-bit one: extend in software, e.g. add the signed 16-bit difference
     * to an int32 on every read (called at least every 32767 counts). */
    return 0;
}

void hal_dac_write_code(uint16_t code)
{
    /* Latch code (offset binary, 0x8000 = 0 V) onto the DAC output. While
     * the amplifier is off or faulted, write 0x8000 instead. */
    if (!hal_tpl.dac_test) {
        hal_tpl.dac_code = hal_tpl.amp_on ? code : 0x8000u;
    }
}

hal_status_t hal_dac_test_hold(uint16_t code)
{
    /* Refuse while the amplifier is on; otherwise latch code and keep it
     * (ignore hal_dac_write_code) until hal_amp_enable or code 0x8000. */
    if (hal_tpl.amp_on) {
        return HAL_ERR_BUSY;
    }
    hal_tpl.dac_test = (code != 0x8000u);
    hal_tpl.dac_code = code;
    return HAL_OK;
}

void hal_boot_report(uint32_t node, uint32_t param_src)
{
    /* A real port prints the boot line and sends the CAN boot frame
     * (hal/stm32f4/hal_stm32f4.c); this template board has neither. */
    (void)node;
    (void)param_src;
}

void hal_show_state(hal_show_t state)
{
    /* A real port shows the drive state on a LED. */
    (void)state;
}

void hal_amp_enable(bool on)
{
    /* Drive the enable pin; when turning off, write 0 V to the DAC first.
     * Either way a held DAC test code ends. */
    hal_tpl.dac_test = false;
    if (!on) {
        hal_tpl.dac_code = 0x8000u;
    }
    hal_tpl.amp_on = on;
}

bool hal_amp_fault(void)
{
    /* Read the fault input (mind its polarity). */
    return false;
}

hal_status_t hal_tick_start(uint32_t period_us, hal_tick_fn_t fn, void *ctx)
{
    /* Reject a second registration and a period the timer cannot make;
     * program the timer, give its interrupt the highest application
     * priority, start the watchdog, enable the interrupt last. */
    if ((fn == NULL) || (period_us == 0u)) {
        return HAL_ERR_PARAM;
    }
    if (hal_tpl.tick_fn != NULL) {
        return HAL_ERR_BUSY;
    }
    hal_tpl.tick_ctx = ctx;
    hal_tpl.tick_fn = fn;
    return HAL_OK;
}

void hal_tick_stop(void)
{
    /* Disable the timer interrupt, then forget the function. */
    hal_tpl.tick_fn = NULL;
    hal_tpl.tick_ctx = NULL;
}

uint32_t hal_tick_overruns(void)
{
    return hal_tpl.overruns;
}

uint32_t hal_time_us(void)
{
    /* Read the free-running 1 MHz counter. */
    return 0u;
}

hal_status_t hal_can_send(const hal_can_frame_t *frame)
{
    /* Validate, then copy into a free transmit mailbox; HAL_ERR_BUSY when
     * none is free (never wait in the tick). */
    if ((frame == NULL) || (frame->id > 0x7FFu) || (frame->dlc > 8u)) {
        return HAL_ERR_PARAM;
    }
    return HAL_ERR_BUSY;
}

bool hal_can_recv(hal_can_frame_t *frame)
{
    /* Pop from the queue the receive interrupt fills (single producer,
     * single consumer, so no lock is needed). */
    (void)frame;
    return false;
}

/* The parameter store (hal_store.h): a port with flash keeps one record
 * in a sector (hal/stm32f4/flash_store.h shows how). The template stores
 * nothing: reads find no record (the drive boots on the schema defaults),
 * writes fail (SAVE is answered ERROR storage). */
/* buf is not const: the signature is hal_store_t's read. */
static int32_t tpl_store_read(void *ctx, uint8_t *buf, uint32_t len) /* NOLINT(readability-non-const-parameter) */
{
    (void)ctx;
    (void)buf;
    (void)len;
    return 0;
}

static int32_t tpl_store_write(void *ctx, const uint8_t *buf, uint32_t len)
{
    (void)ctx;
    (void)buf;
    (void)len;
    return -1;
}

const hal_store_t *hal_param_store(void)
{
    static const hal_store_t tpl_store = {tpl_store_read, tpl_store_write, NULL};
    return &tpl_store;
}

hal_status_t hal_can_set_filter(const hal_can_rule_t *rules, uint32_t n)
{
    /* Program the acceptance filters, one per rule (hal.h; the drive
     * passes two: its node and the broadcast disable); n = 0 closes them.
     * A controller with fewer filters than HAL_CAN_FILTER_MAX accepts more
     * and leaves the rest to the application. */
    return hal_can_rules_ok(rules, n, HAL_CAN_FILTER_MAX) ? HAL_OK : HAL_ERR_PARAM;
}

void hal_can_set_urgent(hal_can_urgent_fn_t is_urgent)
{
    /* The receive interrupt calls it to put urgent frames in a second
     * queue that hal_can_recv pops first (hal/stm32f4/bxcan.c); with one
     * queue, leave it unused. */
    hal_tpl.can_urgent = is_urgent;
}

uint32_t hal_can_rx_dropped(void)
{
    /* Frames lost to a full receive queue or a hardware overrun. */
    return 0u;
}

/* The tick interrupt handler: clear the timer flag, run the tick, feed the
 * watchdog, and count an overrun when the next period began meanwhile
 * (timer flag set again on exit). Placed in the vector table below. */
void hal_template_tick_irq_handler(void);
void hal_template_tick_irq_handler(void)
{
    /* TIMER->SR = ~UPDATE_FLAG; */
    if (hal_tpl.in_tick) {
        hal_tpl.overruns++;
        return;
    }
    hal_tpl.in_tick = true;
    if (hal_tpl.tick_fn != NULL) {
        hal_tpl.tick_fn(hal_tpl.tick_ctx);
    }
    /* WATCHDOG->KR = RELOAD_KEY;  if (TIMER->SR & UPDATE_FLAG) overruns++; */
    hal_tpl.in_tick = false;
}

/* Device interrupts start at exception 16; here IRQ 0 is the tick timer. */
extern const cm_vector_t hal_template_irq_vectors[1]; /* used by the linker script only */
CM_IRQ_VECTORS const cm_vector_t hal_template_irq_vectors[1] = {
    hal_template_tick_irq_handler,
};

/* Unexpected exception: 0 V and amplifier off before halting. */
/* MISRA-DEV-07: replaces the weak default of cm_startup.c (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
void cm_safe_state(void)
{
    hal_tpl.dac_code = 0x8000u;
    hal_tpl.amp_on = false;
}

void hal_idle(void)
{
    /* Sleep until the next interrupt. */
    __asm volatile("wfi");
}
