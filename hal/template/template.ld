/* SPDX-License-Identifier: MIT */
/* Template image memory: a small Cortex-M0 part (64 KiB flash, 16 KiB RAM);
 * replace with the MCU's memory map. The budgets (32 KiB flash, 8 KiB RAM
 * incl. this stack) are checked by tools/fw_budget.py, not by these
 * lengths.
 *
 * Main stack 2.5 KiB (was 2 KiB): main and every interrupt share it, and
 * tools/check.d/20-mcu.sh checks that the budgets of main (1,664 B; its
 * worst path is the rebuild in mc_app_can_background, mcq_rsmc_init's
 * frame alone is 968 B), the tick (640 B), two nested fault entries and a
 * 64 B margin sum to no more than it (2,496 of 2,560 B). */
MEMORY
{
    FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 64K
    RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 16K
}
_stack_size = 2560;
INCLUDE cm_sections.ld
