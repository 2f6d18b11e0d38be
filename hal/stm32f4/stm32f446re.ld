/* STM32F446RE memory (RM0390 memory map and flash
 * organisation; data sheet DS10693):
 * 512 KiB main flash at 0x08000000 in sectors 0-3 of 16 KiB, 4 of 64 KiB,
 * 5-7 of 128 KiB; 128 KiB SRAM (SRAM1 112 KiB + SRAM2 16 KiB, contiguous)
 * at 0x20000000. 2 KiB main stack for main + all interrupts (the tick path
 * needs < 512 B, tools/fw_budget.py).
 *
 * The image gets sectors 0-2 (48 KiB; its budget is 32 KiB); sector 3 is
 * the parameter store (flash_store_f446.c, FLASH_PARAM_* in
 * stm32f446_regs.h) and no section may be placed in it, so an image that
 * outgrows 48 KiB fails to link instead of being erased by a save.
 * Sectors 4-7 are unused. */
MEMORY
{
    FLASH  (rx)  : ORIGIN = 0x08000000, LENGTH = 48K
    PARAMS (r)   : ORIGIN = 0x0800C000, LENGTH = 16K
    RAM    (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
_stack_size = 2K;
ASSERT(ORIGIN(PARAMS) == 0x0800C000 && LENGTH(PARAMS) == 16K,
       "parameter sector must match FLASH_PARAM_BASE/BYTES (sector 3)")
INCLUDE cm_sections.ld
