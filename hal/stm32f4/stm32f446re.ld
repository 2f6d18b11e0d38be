/* STM32F446RE memory (RM0390 memory map and flash
 * organisation; data sheet DS10693):
 * 512 KiB main flash at 0x08000000, 128 KiB SRAM (SRAM1 112 KiB + SRAM2
 * 16 KiB, contiguous) at 0x20000000. 2 KiB main stack for main + all
 * interrupts (the tick path needs < 512 B, tools/fw_budget.py). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 512K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
}
_stack_size = 2K;
INCLUDE cm_sections.ld
