/* SPDX-License-Identifier: MIT */
/* STM32F446RE memory (RM0390 memory map and §3.3 "Flash module
 * organization"; data sheet DS10693):
 * 512 KiB main flash at 0x08000000 in sectors 0-3 of 16 KiB, 4 of 64 KiB
 * (0x08010000-0x0801FFFF), 5-7 of 128 KiB; 128 KiB SRAM (SRAM1 112 KiB +
 * SRAM2 16 KiB, contiguous) at 0x20000000. 2 KiB main stack for main + all
 * interrupts, at the bottom of RAM (cm_sections.ld; the whole-stack budget
 * in tools/check.d/20-mcu.sh).
 *
 * Sectors 2 and 3 are the two halves of the parameter store (flash_store.h,
 * FLASH_PARAM_* in stm32f446_regs.h) and no section may be placed in them.
 * The image therefore has two code regions:
 *   FLASH       sectors 0-1 (32 KiB): vector table, start-up and the tick
 *               path (the control law, the drive, the CAN service);
 *   FLASH_COLD  sector 4 (64 KiB): code that runs at boot, on a parameter
 *               write or a save, never in the plain per-tick path (the
 *               input-section list below).
 * One flash, one wait-state setting (FLASH_ACR LATENCY) and one ART
 * accelerator serve every sector, so where a function lies does not change
 * its speed. An image that outgrows either region fails to link instead of
 * being erased by a save. Sectors 5-7 are unused.
 *
 * This SECTIONS block comes before cm_sections.ld's: ld gives an input
 * section to the first rule that matches it, so these objects leave .text.
 * Moving an object here is a flash decision only (its -Os/-O2 flags are set
 * in the CMakeLists). */
MEMORY
{
    FLASH      (rx)  : ORIGIN = 0x08000000, LENGTH = 32K
    PARAMS     (r)   : ORIGIN = 0x08008000, LENGTH = 32K
    FLASH_COLD (rx)  : ORIGIN = 0x08010000, LENGTH = 64K
    RAM        (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
_stack_size = 2K;
ASSERT(ORIGIN(PARAMS) == 0x08008000 && LENGTH(PARAMS) == 32K,
       "parameter sectors must match FLASH_PARAM_BASE/BYTES (sectors 2 and 3)")
ASSERT(ORIGIN(FLASH) + LENGTH(FLASH) == ORIGIN(PARAMS)
       && ORIGIN(PARAMS) + LENGTH(PARAMS) == ORIGIN(FLASH_COLD)
       && ORIGIN(FLASH_COLD) == 0x08010000 && LENGTH(FLASH_COLD) == 64K,
       "FLASH_COLD must be exactly sector 4 (RM0390 flash module organization)")

SECTIONS
{
    /* Cold code and its constants (archive:member patterns):
     *   mc_config.c     configuration checks and conversions (boot, PARAM_SET)
     *   mc_params.c     the parameter record: CRC, load, save, check of a value
     *   flash_store*.c  the parameter store driver (SAVE and boot only)
     *   uart_stm32f4.c  the boot report's USART2 (boot only)
     *   hal_boot_frame  the boot frame (boot only)
     *   mc_main.c       main: start-up order and the idle loop
     *   libm kf_rem_pio2  __kernel_rem_pio2f, reached only for |x| > 2^7 pi/2
     *                   (the pruned edge of 20-mcu.sh; the tick's phases
     *                   are in [0, 2 pi)) */
    .text_cold : ALIGN(4)
    {
        /* The image id's cold copy first (f4_image_id_cold, hal_stm32f4.c;
         * tools/fw_image_id.py writes it after the link): the boot compares
         * it with the hot copy, so a sector 4 left from another build (or
         * erased) is caught before main, which lives here, runs. */
        KEEP(*(.cold_image_id))
        *:mc_config.c.obj(.text .text.* .rodata .rodata.*)
        *:mc_params.c.obj(.text .text.* .rodata .rodata.*)
        *:flash_store.c.obj(.text .text.* .rodata .rodata.*)
        *:flash_store_f446.c.obj(.text .text.* .rodata .rodata.*)
        *:uart_stm32f4.c.obj(.text .text.* .rodata .rodata.*)
        *:hal_boot_frame.c.obj(.text .text.* .rodata .rodata.*)
        *mc_main.c.obj(.text .text.* .rodata .rodata.*)
        *libm.a:lib_a-kf_rem_pio2.o(.text .text.* .rodata .rodata.*)
        . = ALIGN(4);
    } > FLASH_COLD
}
INCLUDE cm_sections.ld
