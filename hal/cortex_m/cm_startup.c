/* SPDX-License-Identifier: MIT */
/*
 * cm_startup.c - reset handler and the Armv6-M/Armv7-M core vector table,
 * shared by every Cortex-M port.
 *
 * The table of core exceptions (ARMv7-M Architecture Reference Manual,
 * B1.5.2 "Exception number definition") goes into section .isr_vector.core;
 * a port puts its device interrupt vectors into .isr_vector.irq, which
 * cm_sections.ld places right behind it. Every handler is weak and defaults
 * to cm_default_handler, which calls the port's safe-state hook and halts
 * (the watchdog, where there is one, then resets the chip).
 */
#include <stdint.h>

#include "cm_startup.h"
#include "mc_assert.h"

/* Section bounds defined by cm_sections.ld; the leading underscore is the
 * GNU ld convention for linker-script symbols (reserved for the
 * implementation, which the toolchain here is). */
extern uint32_t _sidata; /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) .data load address in flash */
extern uint32_t _sdata;  /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) linker symbol */
extern uint32_t _edata;  /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) linker symbol */
extern uint32_t _sbss;   /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) linker symbol */
extern uint32_t _ebss;   /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) linker symbol */
extern uint32_t _estack; /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp) linker symbol */

int main(void);

/* Weak: a port without a safe state to enforce needs no hook. */
/* MISRA-DEV-07: a weak default that a port may replace (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
__attribute__((weak)) void cm_safe_state(void)
{
}

/* MISRA-DEV-07: a weak default that a port may replace (rule 8.6). */
// cppcheck-suppress misra-c2012-8.6
__attribute__((weak)) void cm_early_init(void)
{
}

void cm_default_handler(void)
{
    cm_safe_state();
    for (;;) {
        __asm volatile("" ::: "memory");
    }
}

/* A broken contract (MC_ASSERT, firmware/core/mc_assert.h) on a target:
 * the port's safe state (0 V, amplifier off), then halt; the watchdog, if
 * the port runs one, resets the MCU. */
void mc_assert_failed(const char *file, int line)
{
    (void)file;
    (void)line;
    cm_default_handler();
}


void NMI_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void HardFault_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void MemManage_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void BusFault_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void UsageFault_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void SVC_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void DebugMon_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void PendSV_Handler(void) __attribute__((weak, alias("cm_default_handler")));
void SysTick_Handler(void) __attribute__((weak, alias("cm_default_handler")));

__attribute__((section(".isr_vector.core"), used))
const cm_vector_t cm_core_vectors[16] = {
    (cm_vector_t)(uintptr_t)&_estack, /* 0: initial main stack pointer */
    Reset_Handler,                    /* 1 */
    NMI_Handler,                      /* 2 */
    HardFault_Handler,                /* 3 */
    MemManage_Handler,                /* 4 (reserved on Armv6-M) */
    BusFault_Handler,                 /* 5 (reserved on Armv6-M) */
    UsageFault_Handler,               /* 6 (reserved on Armv6-M) */
    0, 0, 0, 0,                       /* 7-10 reserved */
    SVC_Handler,                      /* 11 */
    DebugMon_Handler,                 /* 12 (reserved on Armv6-M) */
    0,                                /* 13 reserved */
    PendSV_Handler,                   /* 14 */
    SysTick_Handler,                  /* 15 */
};

/* Runs before .data/.bss exist: touches only registers and the section
 * symbols, and uses no floating point (the FPU may still be off). The
 * stores are volatile so that no compiler turns the loops into memcpy /
 * memset calls (gcc does at -O2: library code running before .data is set
 * up); tools/check.d/20-mcu.sh checks the linked image. A compiler flag
 * (-fno-tree-loop-distribute-patterns) would do for gcc only. */
void Reset_Handler(void)
{
    cm_early_init();
    /* MISRA-DEV-08: the bounds are linker symbols of one RAM region, not
     * distinct C objects (cppcheck comparePointers, rule 18.3). */
    const uint32_t *src = &_sidata;
    volatile uint32_t *dst = &_sdata;
    // cppcheck-suppress comparePointers
    while (dst < &_edata) {
        *dst = *src;
        ++dst;
        ++src;
    }
    dst = &_sbss;
    // cppcheck-suppress comparePointers
    while (dst < &_ebss) {
        *dst = 0u;
        ++dst;
    }
    (void)main();
    cm_default_handler();
}
